#!/usr/bin/env bash
# Opens results/index.html in headless Chromium and fails if an image is broken, a figure is
# missing, or a script error occurred; saves a screenshot. Usage: tests/browser_check.sh [DIR]
set -euo pipefail
dir="${1:-results}"
page="$(cd "$dir" && pwd)/index.html"
[[ -f "$page" ]] || { echo "browser check: $page not found (run vdyn report)"; exit 1; }
browser="$(command -v chromium || command -v chromium-browser || true)"
[[ -n "$browser" ]] || { echo "browser check: chromium not installed (.ci/run installs it)"; exit 1; }
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
flags=(--headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking
  --disable-component-update --disable-sync --disable-quic --user-data-dir="$profile"
  --allow-file-access-from-files --virtual-time-budget=10000)
dom="$("$browser" "${flags[@]}" --dump-dom "file://$page" 2>"$profile/stderr.log" || true)"
check="$(printf '%s' "$dom" | grep -o 'VDYN-CHECK-[A-Z]* images=[0-9]* broken=[^<]*' || true)"
echo "browser check: ${check:-no verdict}"
# Every figure the HTML names must exist on disk as well.
missing=0
while read -r src; do
  [[ -f "$dir/$src" ]] || { echo "missing figure: $src"; missing=1; }
done < <(grep -o '<img src="[^"]*"' "$page" | sed 's/<img src="//; s/"$//')
if grep -q 'CONSOLE.*\(Uncaught\|Error\)' "$profile/stderr.log"; then
  echo "console errors:"; grep 'CONSOLE' "$profile/stderr.log"; exit 1
fi
"$browser" "${flags[@]}" --window-size=1280,2400 --screenshot="$dir/screenshot.png" "file://$page" >/dev/null 2>&1 || true
[[ $missing -eq 0 && "$check" == VDYN-CHECK-OK* ]] || exit 1
echo "browser check passed; screenshot $dir/screenshot.png"

#!/usr/bin/env bash
# Opens results/index.html in headless Chromium and fails if a figure renders with zero
# size, the page requests any other file, or a script error occurred; saves a screenshot.
# Usage: tests/browser_check.sh [DIR]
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
  --virtual-time-budget=10000)
dom="$("$browser" "${flags[@]}" --dump-dom "file://$page" 2>"$profile/stderr.log" || true)"
check="$(printf '%s' "$dom" | grep -o 'VDYN-CHECK-[A-Z]* figures=[0-9]* [^<]*' || true)"
echo "browser check: ${check:-no verdict}"
if grep -q 'CONSOLE.*\(Uncaught\|Error\)' "$profile/stderr.log"; then
  echo "console errors:"; grep 'CONSOLE' "$profile/stderr.log"; exit 1
fi
"$browser" "${flags[@]}" --window-size=1280,2400 --screenshot="$dir/screenshot.png" "file://$page" >/dev/null 2>&1 || true
[[ "$check" == VDYN-CHECK-OK* ]] || exit 1
echo "browser check passed; screenshot $dir/screenshot.png"

#!/usr/bin/env bash
# Opens results/index.html in headless Chromium and fails if a figure renders with zero
# size, a table is wider than the page's column (the page's check writes wide=...), the page
# requests any other file, or a script error occurred; saves a screenshot. The window is
# 1280 px wide, so the page's column has its full 1000 px.
# The page's sort check runs only when asked (#vdyn-check); a plain load, as a reader opens
# the page, must leave the sortable table's rows in the order the file wrote them.
# Usage: tests/browser_check.sh [DIR]
set -euo pipefail
dir="${1:-results}"
page="$(cd "$dir" && pwd)/index.html"
[[ -f "$page" ]] || { echo "browser check: $page not found (run vdyn report)"; exit 1; }
browser="$(command -v chromium || command -v chromium-browser || true)"
[[ -n "$browser" ]] || { echo "browser check: chromium not installed (.ci/run installs it)"; exit 1; }
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
mkdir "$profile/check" "$profile/plain"
flags=(--headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking
  --disable-component-update --disable-sync --disable-quic
  --virtual-time-budget=10000 --window-size=1280,2400)
# Two loads side by side (each browser in its own profile): the check's, and a reader's plain
# load, which also takes the screenshot.
"$browser" "${flags[@]}" --user-data-dir="$profile/check" --dump-dom "file://$page#vdyn-check" \
  >"$profile/check.html" 2>"$profile/stderr.log" &
check_pid=$!
"$browser" "${flags[@]}" --user-data-dir="$profile/plain" --screenshot="$dir/screenshot.png" \
  --dump-dom "file://$page" >"$profile/plain.html" 2>/dev/null || true
wait "$check_pid" || true
dom="$(cat "$profile/check.html")"
check="$(printf '%s' "$dom" | grep -o 'VDYN-CHECK-[A-Z]* figures=[0-9]* [^<]*' || true)"
echo "browser check: ${check:-no verdict}"
[[ "$check" != *sorted=not-asked* ]] || { echo "browser check: the page ignored #vdyn-check"; exit 1; }
if grep -q 'CONSOLE.*\(Uncaught\|Error\)' "$profile/stderr.log"; then
  echo "console errors:"; grep 'CONSOLE' "$profile/stderr.log"; exit 1
fi
# First cell of each row of each sortable table, one a line; a line "|" ends a table.
rows() { perl -0777 -ne 'while (/<table class="sortable">(.*?)<\/table>/gs) { my $t = $1; while ($t =~ /<tr><td[^>]*>(.*?)<\/td>/gs) { (my $c = $1) =~ s/<[^>]*>//g; print "$c\n" } print "|\n" }'; }
plain="$(cat "$profile/plain.html")"
written="$(rows <"$page")"
shown="$(printf '%s' "$plain" | rows)"
if [[ "$written" != "$shown" ]]; then
  echo "browser check: a plain load reorders the sortable table: written [${written//$'\n'/ }], shown [${shown//$'\n'/ }]"; exit 1
fi
# Every sortable table lists the cases in one order, the file's (vehicle.toml's).
same_order() { perl -ne 'chomp; if ($_ eq "|") { push @t, join(" ", @r); @r = () } else { push @r, $_ } END { my %u = map { $_ => 1 } @t; exit(keys(%u) <= 1 ? 0 : 1) }'; }
if ! printf '%s\n' "$written" | same_order; then
  echo "browser check: the sortable tables list the cases in different orders: ${written//$'\n'/ }"; exit 1
fi
echo "browser check: sortable tables as written after load: ${shown//$'\n'/ }"
[[ "$check" == VDYN-CHECK-OK* ]] || exit 1
echo "browser check passed; screenshot $dir/screenshot.png"

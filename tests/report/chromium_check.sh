#!/usr/bin/env bash
# Opens a real report in headless Chromium and checks that it loads with its plots present.
# usage: chromium_check.sh <flightid> <source dir>; exit 77 (skipped) without Chromium.
set -euo pipefail
flightid=$1; src=$2
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  echo "SKIPPED: no chromium on this machine (make test installs Debian's chromium where it can)"
  exit 77
fi
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cd "$src"
"$flightid" fit datasets/experiments/nt33a-lateral/experiment.yaml --out="$work/fit" --quiet > /dev/null
"$flightid" validate --estimates="$work/fit" --reference=datasets/aircraft/nt33a/derivatives.csv > /dev/null
"$flightid" report "$work/fit" > /dev/null
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --user-data-dir="$work/profile")
timeout 120 "$browser" "${flags[@]}" --dump-dom "file://$work/fit/report.html" > "$work/dom.html" 2> "$work/err.log" || {
  echo "chromium failed:"; cat "$work/err.log"; exit 1; }
svgs=$(grep -o '<svg ' "$work/dom.html" | wc -l)
grep -q '<h1>Identification report' "$work/dom.html" || { echo "report title missing in the DOM"; exit 1; }
[ "$svgs" -eq 16 ] || { echo "expected 16 plots in the DOM, found $svgs"; exit 1; }
timeout 120 "$browser" "${flags[@]}" --screenshot="$work/shot.png" --window-size=1200,2000 "file://$work/fit/report.html" \
  > /dev/null 2>&1 || { echo "screenshot failed"; exit 1; }
[ -s "$work/shot.png" ] || { echo "empty screenshot"; exit 1; }
echo "report loaded in $(basename "$browser"): 16 plots in the DOM, screenshot $(stat -c %s "$work/shot.png") bytes"

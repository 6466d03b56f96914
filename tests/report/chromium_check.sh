#!/usr/bin/env bash
# Opens a real report in headless Chromium and checks that it loads with its plots present, that
# a screenshot shows them (the model's red curves, tests/report/png_check.py), and that printing
# gives the one-page summary a reviewer signs (A4, one page, with the estimates, the modes, the
# SHA-256 of the inputs and the signature line; pdfinfo/pdftotext of poppler-utils).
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
# The screenshot is the window's size, and its first 2000 px show the summary for review, the
# warnings and the data section. Measured on the NT-33A demo (1200x2000): 22 % painted; 66102
# pixels of the warning background #fff4e0 (two boxes of about 1100 x 30 px: at least one must
# show); 1174 of the verdict green #176c17 ("Converged" and 12 "pass", 60-90 exact pixels each: at
# least 500 is half of them); 186 of #d62728, the rudder doublet of the input plot (a 2-px line:
# at least 100).
shot=$(python3 "$src/tests/report/png_check.py" "$work/shot.png" --size=1200x2000 --min-ink=0.10 \
       --color=fff4e0:30000 --color=176c17:500 --color=d62728:100) ||
  { echo "screenshot check failed: $shot"; exit 1; }
# Printed: the print style sheet keeps only the summary block, on one A4 page.
timeout 120 "$browser" "${flags[@]}" --no-pdf-header-footer --print-to-pdf="$work/summary.pdf" \
  "file://$work/fit/report.html" > /dev/null 2>&1 || { echo "print to PDF failed"; exit 1; }
[ -s "$work/summary.pdf" ] || { echo "empty PDF"; exit 1; }
if command -v pdfinfo > /dev/null && command -v pdftotext > /dev/null; then
  pages=$(pdfinfo "$work/summary.pdf" | awk '/^Pages:/ {print $2}')
  size=$(pdfinfo "$work/summary.pdf" | awk '/^Page size:/ {print $3 "x" $5}')
  [ "$pages" = 1 ] || { echo "the printed summary has $pages pages, expected 1"; exit 1; }
  # A4 is 595.28 x 841.89 pt (ISO 216); Chromium rounds the page to whole device pixels
  # (594.96 x 841.92 measured), so 1 pt either way.
  echo "$size" | awk -Fx '{exit !($1 > 594.28 && $1 < 596.28 && $2 > 840.89 && $2 < 842.89)}' ||
    { echo "printed page is $size pt, expected A4"; exit 1; }
  pdftotext -layout "$work/summary.pdf" "$work/summary.txt"
  for text in "Summary for review" "Lp_prime" "Dutch roll" "SHA-256" "Reviewed by" "flightid fit"; do
    grep -q "$text" "$work/summary.txt" || { echo "the printed page lacks '$text':"; cat "$work/summary.txt"; exit 1; }
  done
  # The time-history plots are not printed (they are the screen's).
  if grep -q "residual" "$work/summary.txt"; then echo "the printed page shows more than the summary"; exit 1; fi
  printed="1 A4 page ($size pt) with the summary"
else
  pages=$(grep -a -c '/Type /Page\b' "$work/summary.pdf" || true)
  [ "$pages" = 1 ] || { echo "the printed summary has $pages pages, expected 1"; exit 1; }
  printed="1 page (pdfinfo absent: page size and text not checked)"
fi
echo "report loaded in $(basename "$browser"): 16 plots in the DOM; $shot; printed: $printed"

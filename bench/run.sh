#!/usr/bin/env bash
# Runs every benchmark of a Release build and the Python peer comparison (bench/peer), and
# writes bench/RESULTS.md with the machine.
#   bench/run.sh [build dir]     (default: build)
# The peer comparison needs Debian's python3-numpy and python3-scipy
# (bash cmake/install_dependencies.sh test installs them).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
cmake --build "$build" -j "$(nproc)" >/dev/null
out=bench/RESULTS.md
tmp=$(mktemp)
{
  echo "# Benchmark results"
  echo
  echo "Produced by \`bench/run.sh\` on $(date -u +%Y-%m-%d)."
  echo "Machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'),"
  echo "$(free -g | awk '/Mem:/{print $2}') GiB; build type: $(grep CMAKE_BUILD_TYPE: "$build/CMakeCache.txt" | cut -d= -f2);"
  echo "compiler: $(c++ --version | head -1)."
  echo
  echo "Peak memory of loading a 10^6-row, 40-column log (454 MB of text, 320 MB of numbers), measured"
  echo "with \`/usr/bin/time -v flightid check\` on such a file: see the closing note of issue #4."
  echo
  echo "The machine is a shared virtual machine: single runs of the same fit vary by up to 15 %,"
  echo "and whole runs of this script days apart by up to 70 % on code that did not change (the"
  echo "CSV parser, modal analysis), and its speed drifts in stretches of minutes (on December 18,"
  echo "one build's hard start took 9.5 and 12.4 ms, its ATTAS fit 2.4 and 3.5 ms, a quarter of an"
  echo "hour apart). The headline fits and the batch are therefore also run 7 times each, the runs of"
  echo "all the cases interleaved in random order (Google Benchmark's random interleaving), so that a"
  echo "slow stretch falls on every case alike rather than on the cases it happens to meet; their"
  echo "medians are in the table of the headline fits. To compare two builds, count instructions"
  echo "instead, which do not depend on the machine's speed: valgrind --tool=callgrind build/apps/flightid fit ..."
  echo
  echo "## Peer comparison (headline)"
  echo
  echo "Three output-error fits by flightid and by the same fit written in Python with Debian's"
  echo "numpy/scipy (bench/peer/output_error_peers.py): two NT-33A linear longitudinal ones (10"
  echo "derivatives, bench/peer/nt33a_longitudinal.py) and the nonlinear point mass from the hard"
  echo "start of issue #20 (11 coefficients, bench/peer/point_mass.py), timed in this run by"
  echo "\`bench/peer/compare.py $build/apps/flightid\`. The Python times exclude loading the data; the"
  echo "flightid command time includes process start, CSV import and writing its three files."
  echo
  /usr/bin/python3 bench/peer/compare.py "$build/apps/flightid" ||
    echo "(peer comparison not run: see the message above)"
  echo
  echo "## Headline fits and batch (median of 7 runs, interleaved)"
  echo
  echo "The batch speed-up of issue #20 is the ratio of the BM_Batch/1 and BM_Batch/2 medians."
  echo
  echo '```'
  headline=$("$build"/bench/identify_benchmark \
    --benchmark_filter='Longitudinal6000|Nonlinear600|NonlinearHardStart|Attas|LateralPrBetaInput|BM_Batch' \
    --benchmark_repetitions=7 --benchmark_enable_random_interleaving=true \
    --benchmark_report_aggregates_only=true 2>/dev/null)
  # The medians sorted by name (interleaving reports them in its random order).
  grep -E 'Benchmark|---' <<<"$headline" || true
  grep -E 'median' <<<"$headline" | LC_ALL=C sort || true
  echo '```'
  echo
  echo "## Whole commands (process start to exit)"
  echo
  echo "\`bench/whole_commands.py $build/apps/flightid\`: each command as a whole process, start-up,"
  echo "reading its files and writing its output folder included (issue #20)."
  echo
  /usr/bin/python3 bench/whole_commands.py "$build/apps/flightid" ||
    echo "(whole commands not timed: see the message above)"
  echo
  echo "## Instruction counts of the headline fits (callgrind)"
  echo
  echo "Instructions executed per fit (Ir), counted by \`valgrind --tool=callgrind\` inside five"
  echo "fits of each case (BM_Instructions in bench/identify_benchmark.cc): independent of the load"
  echo "of the machine, unlike the wall times."
  echo
  if command -v valgrind >/dev/null; then
    cg=$(mktemp -d)
    echo "| case | instructions per fit |"
    echo "|---|---:|"
    for c in "0 point-mass, hard start" "1 ATTAS short period" "2 lateral p-r, beta input"; do
      arg=${c%% *}
      valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$cg/out" \
        "$build"/bench/identify_benchmark --benchmark_filter="BM_Instructions/$arg/" \
        >/dev/null 2>&1 || true
      ir=$(awk '/^(summary|totals):/{print $2; exit}' "$cg/out" 2>/dev/null || true)
      if [ -n "$ir" ]; then
        echo "| ${c#* } | $(awk -v n="$ir" 'BEGIN{printf "%.4g", n / 5}') |"
      else
        echo "| ${c#* } | (not measured) |"
      fi
    done
    rm -rf "$cg"
  else
    echo "(valgrind is not installed)"
  fi
  for b in "$build"/bench/*_benchmark; do
    echo
    echo "## $(basename "$b")"
    echo
    echo '```'
    "$b" --benchmark_min_time=0.2 2>/dev/null
    echo '```'
  done
} > "$tmp"
mv "$tmp" "$out"
echo "wrote $out"

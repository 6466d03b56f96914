#!/usr/bin/env bash
# Runs libFuzzer targets of build-fuzz/ for SECONDS each, JOBS at a time (make fuzz):
#   cmake/run_fuzzers.sh SECONDS JOBS target...
# Each target starts from its corpus in build-fuzz/corpus/ (what earlier runs found) and the
# seeds in tests/fuzz/corpus/. A target that crashes fails the run, with the end of its log.
set -u
seconds=$1
jobs=$2
shift 2
run() {
  local f=$1
  mkdir -p "build-fuzz/corpus/$f"
  "build-fuzz/tests/fuzz/${f}_fuzzer" -max_total_time="$seconds" -max_len=4096 -timeout=10 \
    "build-fuzz/corpus/$f" "tests/fuzz/corpus/$f" > "build-fuzz/$f.log" 2>&1
  echo $? > "build-fuzz/$f.status"
}
for f in "$@"; do
  run "$f" &
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n; done
done
wait
failed=0
for f in "$@"; do
  echo "$f: $(grep -E '^Done|DONE' "build-fuzz/$f.log" | tail -1)"
  if [ "$(cat "build-fuzz/$f.status")" -ne 0 ]; then
    tail -40 "build-fuzz/$f.log"
    echo "fuzzer $f failed: the input is the crash-* file above; add it to tests/fuzz/corpus/$f"
    failed=1
  fi
done
exit $failed

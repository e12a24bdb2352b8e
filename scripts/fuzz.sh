#!/usr/bin/env bash
# Builds the libFuzzer harnesses of the readers (clang, fuzz/CMakeLists.txt) in a configured build folder
# and runs each for a bounded time: the suite's Fuzz.<harness>.BoundedRun tests (label fuzz) with
# FUZZ_SECONDS, on the seed corpora from data/ and fuzz/corpus/ (new inputs go to
# <build>/fuzz/runs/<harness>/corpus/). Prints the executions per harness; exits non-zero on any crash,
# leak or hang.
#   scripts/fuzz.sh [build folder, default build] [seconds per harness, default 30]
set -euo pipefail
build=${1:-build}
seconds=${2:-30}
if ! cmake --build "$build" -j "${JOBS:-$(nproc)}" --target fuzzers; then
  echo "fuzz: no fuzzers in $build (the configuration's note says why: clang++ with libFuzzer missing," \
    "or another vector extension set than the project's compiler)" >&2
  exit 1
fi
status=0
FUZZ_SECONDS=$seconds ctest --test-dir "$build" -L fuzz --output-on-failure -j "${JOBS:-$(nproc)}" \
  --timeout $((seconds + 300)) || status=$?
total=0
printf '%-14s %12s %8s\n' harness executions failed
for log in "$build"/fuzz/runs/*/fuzz.log; do
  harness=$(basename "$(dirname "$log")")
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  failed=0
  if [ "$(cat "$build/fuzz/runs/$harness/status" 2> /dev/null)" != 0 ]; then failed=1; fi
  total=$((total + runs))
  printf '%-14s %12s %8s\n' "$harness" "$runs" "$failed"
done
printf '%-14s %12s\n' total "$total"
exit $status

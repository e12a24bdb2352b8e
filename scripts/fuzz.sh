#!/usr/bin/env bash
# Builds the libFuzzer harnesses of the readers with clang (AddressSanitizer, UBSan) in their own build
# folder and runs each for a bounded time on its seed corpus from data/ (new inputs go to
# <build>/corpus/<harness>/). Prints the executions and exits non-zero on any crash, leak or hang.
#   scripts/fuzz.sh [build folder, default build-fuzz] [seconds per harness, default 6]
set -euo pipefail
build=${1:-build-fuzz}
seconds=${2:-6}
root=$(cd "$(dirname "$0")/.." && pwd)
clang=$(command -v clang++ || command -v clang++-14 || true)
if [ -z "$clang" ]; then
  echo "fuzz: clang++ not found (Debian: apt-get install clang libclang-rt-14-dev; scripts/install-deps.sh)" >&2
  exit 1
fi
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
  -DCMAKE_CXX_COMPILER="$clang" \
  -DSEMIACTIVE_FUZZ=ON -DSEMIACTIVE_BUILD_TESTS=OFF -DSEMIACTIVE_BUILD_BENCHMARKS=OFF "${launcher[@]}" > /dev/null
cmake --build "$build" -j "${JOBS:-$(nproc)}" --target fuzzers

declare -A seeds=(
  [vehicle_file]="data/vehicles" [scenario]="data/scenarios data/study" [ocp_qp]="data/qp"
  [gain_file]="data/observers" [csv_road]="data/roads")
status=0
total=0
printf '%-14s %12s %8s\n' harness executions crashes
for harness in vehicle_file scenario ocp_qp gain_file csv_road; do
  corpus="$build/corpus/$harness"
  mkdir -p "$corpus" "$build/artifacts/$harness"
  dirs=("$corpus")
  for d in ${seeds[$harness]}; do dirs+=("$root/$d"); done
  [ -d "$root/fuzz/corpus/$harness" ] && dirs+=("$root/fuzz/corpus/$harness")
  log="$build/artifacts/$harness/fuzz.log"
  set +e
  SEMIACTIVE_DATA_DIR="$root/data" "$build/fuzz/${harness}_fuzzer" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 -artifact_prefix="$build/artifacts/$harness/" \
    "${dirs[@]}" > "$log" 2>&1
  rc=$?
  set -e
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  crashes=0
  if [ $rc -ne 0 ]; then crashes=1; status=1; fi
  total=$((total + runs))
  printf '%-14s %12s %8s\n' "$harness" "$runs" "$crashes"
  if [ $rc -ne 0 ]; then tail -40 "$log" >&2; fi
done
printf '%-14s %12s\n' total "$total"
exit $status

#!/usr/bin/env bash
# Runs every Google Benchmark program of the build (Release), one after the other, and writes their
# JSON results to out/bench/ for BENCHMARKS.md. Timings mean something only on an otherwise idle
# machine: the script prints the CPU and the load average first.
#
#   scripts/run-benchmarks.sh [BUILD_DIR]      (default build)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
out="$root/out/bench"
mkdir -p "$out"
echo "CPU: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; load average: $(cut -d' ' -f1-3 /proc/loadavg)"
for name in fmpc_solver_bench lpv_mpc_step_bench observer_update_bench simulator_bench capi_step_bench limit_bench; do
  program="$build/bench/$name"
  if [[ ! -x "$program" ]]; then
    echo "run-benchmarks: $program is missing (build the target $name)" >&2
    exit 1
  fi
  echo "== $name"
  "$program" --benchmark_out="$out/$name.json" --benchmark_out_format=json
done
echo "run-benchmarks: results in $out"

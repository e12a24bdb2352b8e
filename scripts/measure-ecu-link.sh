#!/usr/bin/env bash
# The ECU link on loopback (BENCHMARKS.md, "ECU link on loopback"): `semiactive ecu` with lpv-mpc and
# `semiactive hil` in real time over 60 s of the class C road (data/scenarios/hil-iso-c-50kmh.toml),
#   1. idle,
#   2. under a competing CPU load: the tests' helper semiactive_cpu_load spinning one thread per core,
#   3. the same load with neither end asking for SCHED_FIFO / mlockall,
# then the watchdog's reaction when the link is cut (a 10 s run, cut at 5 s). Figures in out/ecu-link/.
#
#   scripts/measure-ecu-link.sh [BUILD_DIR]      (default build; targets semiactive_cli, semiactive_cpu_load)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
cli="$build/bin/semiactive"
load="$build/tests/semiactive_cpu_load"
out="$root/out/ecu-link"
scenario="$root/data/scenarios/hil-iso-c-50kmh.toml"
port=47191
mkdir -p "$out"
for program in "$cli" "$load"; do
  [[ -x "$program" ]] || { echo "measure-ecu-link: $program is missing" >&2; exit 1; }
done
echo "CPU: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; load average: $(cut -d' ' -f1-3 /proc/loadavg)"

# run NAME SCENARIO [extra options for both ends] [-- extra options for hil]
run() {
  local name="$1" file="$2" realtime="$3" hil_extra="$4"
  "$cli" ecu --scenario "$file" --controller lpv-mpc --listen "127.0.0.1:$port" --idle-exit 10 $realtime \
    --stats "$out/$name-ecu.json" >"$out/$name-ecu.log" 2>&1 &
  local ecu_pid=$!
  sleep 2
  "$cli" hil --scenario "$file" --ecu "127.0.0.1:$port" --controller lpv-mpc --out "$out/$name" $realtime $hil_extra \
    >"$out/$name-hil.log" 2>&1
  wait "$ecu_pid"
  echo "== $name (load average $(cut -d' ' -f1 /proc/loadavg))"
  tail -1 "$out/$name-hil.log"
}

run idle "$scenario" "" ""
"$load" 75 "$(nproc)" &
load_pid=$!
sleep 1
run loaded "$scenario" "" ""
kill "$load_pid" 2>/dev/null || true
wait "$load_pid" 2>/dev/null || true
"$load" 75 "$(nproc)" &
load_pid=$!
sleep 1
run loaded-no-realtime "$scenario" "--no-realtime" ""
kill "$load_pid" 2>/dev/null || true
wait "$load_pid" 2>/dev/null || true

short="$out/hil-iso-c-10s.toml"
sed -e 's/^duration = 60.0 .*/duration = 10.0/' -e "s#\"../vehicles/#\"$root/data/vehicles/#" "$scenario" >"$short"
run cut "$short" "" "--cut-link-at 5.0"
echo "watchdog reaction: $(grep -o '"watchdog_reaction_ms": [0-9.]*' "$out/cut/hil.json")"
echo "measure-ecu-link: figures in $out/*/hil.json"

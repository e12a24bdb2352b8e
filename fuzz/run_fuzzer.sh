#!/bin/sh
# One bounded libFuzzer run of a harness (a test of the suite, label fuzz): new inputs go to
# <work>/corpus, a failing input to <work>/; the log is <work>/fuzz.log (its last lines printed), the
# exit status <work>/status.
# Exits non-zero on a crash, a leak, a hang (an input over 10 s) or an abort of the harness's checks.
#   run_fuzzer.sh <fuzzer> <work folder> <seconds> <seed folder...>
# FUZZ_SECONDS in the environment overrides <seconds> (make fuzz).
set -u
fuzzer=$1
work=$2
seconds=${FUZZ_SECONDS:-$3}
shift 3
mkdir -p "$work/corpus"
"$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
  -artifact_prefix="$work/" "$work/corpus" "$@" > "$work/fuzz.log" 2>&1
status=$?
echo $status > "$work/status"
tail -n 12 "$work/fuzz.log"
exit $status

#!/usr/bin/env bash
# The main job of `make demo`: runs the reference study (data/study/study.toml) with the defaults.
# `semiactive study` shows its progress on stderr, then prints the summary table and the path of
# report.html. Usage: scripts/demo.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
build_dir=${1:-build}
out_dir=${2:-out/study}
bin="$build_dir/bin/semiactive"
start=$(date +%s)
"$bin" study --out "$out_dir"
echo "demo: done in $(( $(date +%s) - start )) s; figures in $out_dir/figures/, report $out_dir/report.html"

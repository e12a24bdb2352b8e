#!/usr/bin/env bash
# The main job of `make demo`: runs the reference study with the defaults and says where the report went.
# Until the study exists it prints the model summary of the default car.
set -euo pipefail
build_dir=${1:-build}
out_dir=${2:-out/study}
bin="$build_dir/bin/semiactive"
if "$bin" --help 2>/dev/null | grep -qE '^\s+study\b'; then
  "$bin" study --out "$out_dir"
else
  "$bin" model --vehicle data/vehicles/sedan.toml
fi

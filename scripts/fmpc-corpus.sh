#!/usr/bin/env bash
# Runs FMPC against IPOPT on the whole generated corpus of OCP QPs (tests/solver/ocp_qp_corpus.hpp) and
# prints the figures: problems, statuses by kind, worst objective gap, false `solved` (must be 0).
# The ctest fmpc_corpus_test runs only the first problems; this runs COUNT (default 1200).
#
#   scripts/fmpc-corpus.sh [COUNT] [BUILD_DIR]      (build the target fmpc_corpus_test first)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
count="${1:-1200}"
build="${2:-$root/build}"
program="$build/tests/solver/fmpc_corpus_test"
if [[ ! -x "$program" ]]; then
  echo "fmpc-corpus: $program is missing (build the target fmpc_corpus_test)" >&2
  exit 1
fi
SEMIACTIVE_QP_CORPUS="$count" "$program"

#!/usr/bin/env bash
# Regenerates docs/architecture.svg, the libraries of semiactive and what each links, from CMake's
# --graphviz output (configured in a scratch folder, libraries only) laid out by Graphviz's dot (Debian
# graphviz). Usage: scripts/architecture-graph.sh [output.svg or .png]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/architecture.svg}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Libraries and the external packages they link; no programs, tests, benchmarks or the Python module.
cat > "$work/CMakeGraphVizOptions.cmake" <<'CMAKE'
set(GRAPHVIZ_GRAPH_NAME "semiactive")
set(GRAPHVIZ_EXECUTABLES FALSE)
set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)
set(GRAPHVIZ_GENERATE_DEPENDERS FALSE)
# Eigen (linked by every library), the libraries IPOPT brings and the fuzz harnesses' instrumented copies
# of the readers are left out: the picture is of layers.
set(GRAPHVIZ_IGNORE_TARGETS "^semiactive$" "^semiactive_options$" "^Eigen3::Eigen$" "^CLI11::CLI11$" "^fuzz_readers_"
    "/libm[.]" "/libdl[.]" "dmumps" "gfortran" "quadmath" "libipopt" "libblas")
CMAKE
cmake -S . -B "$work" -DSEMIACTIVE_BUILD_TESTS=OFF -DSEMIACTIVE_BUILD_BENCHMARKS=OFF \
  -DSEMIACTIVE_BUILD_PYTHON=OFF --graphviz="$work/semiactive.dot" > "$work/configure.log"

# Short names (the components without the semiactive_ prefix, external libraries by file name), no
# legend, and one colour per layer: real-time core green, configuration blue, set-up and offline tools
# yellow, simulator orange, applications grey.
layer() {  # layer <colour> <component>...
  local colour=$1
  shift
  for c in "$@"; do
    echo "s/label = \"$c\", shape = octagon/label = \"$c\", shape = box, style = filled, fillcolor = \"$colour\"/"
  done
}
{
  layer "#c8e6c9" model solver control observer ecu ecu_link
  layer "#bbdefb" files ocp_qp_io io realtime_catalogue
  layer "#fff59d" optimal observer_design control_setup catalogue metrics
  layer "#ffe0b2" road damper plant sim
  layer "#e0e0e0" run sweep study hil capi
} > "$work/layers.sed"
sed -E -e '/^subgraph clusterLegend \{/,/^\}/d' -e 's/"semiactive_([a-z_]+)"/"\1"/g' \
  -e 's#"/[^"]*/lib([A-Za-z0-9_]+)\.(so|a)[^"]*"#"\1"#g' "$work/semiactive.dot" |
  sed -f "$work/layers.sed" > "$work/graph.dot"
dot -T"${out##*.}" "$work/graph.dot" -o "$out"  # the format of the file name: svg, png
echo "wrote $out"

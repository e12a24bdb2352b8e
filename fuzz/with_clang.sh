#!/bin/sh
# Compile and link launcher of the fuzz targets (RULE_LAUNCH_COMPILE / RULE_LAUNCH_LINK, fuzz/CMakeLists.txt):
# runs the command CMake wrote for the project's compiler with clang++ instead, so that the harnesses and
# the readers' instrumented sources are built by clang (libFuzzer) with the project's own flags, and linked
# with the libraries the project's compiler built.
#   with_clang.sh <project's compiler> <clang++> <command...>
compiler=$1
clang=$2
shift 2
for argument in "$@"; do
  shift
  if [ "$argument" = "$compiler" ]; then set -- "$@" "$clang"; else set -- "$@" "$argument"; fi
done
exec "$@"

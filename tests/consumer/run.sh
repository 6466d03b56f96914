#!/usr/bin/env bash
# usage: run.sh <flightid build dir> <consumer project dir>
set -euo pipefail
build=$1; project=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
# The consumer is built like the libraries it links: a Sanitize build's need the sanitizer
# runtimes (CMakeLists.txt defines that build type's flags).
flags=()
if grep -q '^CMAKE_BUILD_TYPE:STRING=Sanitize$' "$build/CMakeCache.txt"; then
  flags=("-DCMAKE_CXX_FLAGS=$(sed -n 's/^CMAKE_CXX_FLAGS_SANITIZE:STRING=//p' "$build/CMakeCache.txt")"
         "-DCMAKE_EXE_LINKER_FLAGS=$(sed -n 's/^CMAKE_EXE_LINKER_FLAGS_SANITIZE:STRING=//p' "$build/CMakeCache.txt")")
fi
cmake -S "$project" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  "${flags[@]}" > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/build/consumer"

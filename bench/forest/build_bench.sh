#!/usr/bin/env bash
# Builds the benchmark driver against the library of a build folder: build_bench.sh [BUILD_DIR] -> BUILD_DIR/bench/forest_bench
# (bench/ is outside the CMake globs on purpose: benchmarks are not part of the product).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-$root/build}
cmake --build "$build" --target rfcorr_common -j2 >/dev/null
mkdir -p "$build/bench"
# The library's -march must be used here too: Eigen's allocations differ with the instruction set.
arch=$(sed -n 's/^RFCORR_ARCH:STRING=//p' "$build/CMakeCache.txt")
c++ -O2 -DNDEBUG -std=c++17 -fopenmp ${arch:+-march=$arch} -DRFCORR_VERSION=\"bench\" -I"$root/common" -isystem /usr/include/eigen3 \
  -I/usr/include/hdf5/serial "$here/forest_bench.cpp" "$build/librfcorr_common.a" \
  -L/usr/lib/x86_64-linux-gnu/hdf5/serial -lhdf5 -o "$build/bench/forest_bench"
echo "$build/bench/forest_bench"

#!/usr/bin/env bash
# The measurements behind the WKS table (bench/spectrum/README.md): how much of the family p(x; e, k) a k grid
# keeps (wks_k_grid.py on spectrum artifacts) and how fast the forest reads features in each layout
# (wks_access.cpp, compiled here).
#
# usage: bench/spectrum/run-wks.sh OUT_DIR SPECTRUM.h5 [SPECTRUM.h5 ...]
set -euo pipefail
out=$1
shift
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
exec > >(tee "$out/wks-summary.txt") 2>&1
echo "# load average: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 "$here/wks_k_grid.py" "$@"
g++ -O2 -DNDEBUG -std=c++17 "$here/wks_access.cpp" -o "$out/wks_access"
# 10 KIDS-sized shapes (half a forest's training set), the default 600 features.
"$out/wks_access" 10 59727 600 100

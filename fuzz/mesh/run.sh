#!/usr/bin/env bash
# Builds the mesh-parser fuzzer with clang (libFuzzer, AddressSanitizer, UBSan) and runs it for a while:
#   fuzz/mesh/run.sh [SECONDS=120] [WORKDIR=build-fuzz]
# Seeds: the small files the unit tests write (build/test-tmp, if the tests ran) and the demo wolf.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
seconds=${1:-120}
work=${2:-$root/build-fuzz}
mkdir -p "$work/corpus" "$work/artifacts"
clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I "$root/common" -I /usr/include/eigen3 \
  "$here/fuzz_mesh.cpp" "$root"/common/mesh/{parse_util,read_off,read_ply,read_obj}.cpp "$root/common/util/log.cpp" \
  -o "$work/fuzz_mesh"
# Seed files get the selector byte of their parser in front (0 OFF, 1 PLY, 2 OBJ).
seed() {
  local sel=$1 file=$2
  { printf "\\x$(printf %02x "$sel")"; cat "$file"; } > "$work/corpus/seed-$sel-$(basename "$file")"
}
for f in "$root"/build/test-tmp/*/*.off; do [ -f "$f" ] && seed 0 "$f"; done
for f in "$root"/build/test-tmp/*/*.ply; do [ -f "$f" ] && seed 1 "$f"; done
for f in "$root"/build/test-tmp/*/*.obj; do [ -f "$f" ] && seed 2 "$f"; done
head -c 4000 "$root/data/demo/wolf0.off" > "$work/wolf_head.off" && seed 0 "$work/wolf_head.off"
"$work/fuzz_mesh" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$work/artifacts/" "$work/corpus"

#!/usr/bin/env bash
# One experiment of Makefile.experiments from raw meshes, every stage call timed: wall time of the whole run,
# and per stage the number of calls, wall and CPU seconds (user + system) and the largest peak memory.
#   bench/pipeline/run.sh EXPERIMENT DATA OUT [make variables...]
#   e.g. bench/pipeline/run.sh tosca-quick /work/data /tmp/bench-tq
#        bench/pipeline/run.sh tosca-quick /work/data /tmp/bench-tq2 THREADS=     (every stage on all cores)
# The stages run from a copy of build/bin behind timing wrappers (OUT/bin), so that rebuilding meanwhile does
# not change the binaries under a running experiment. OUT/times.log keeps one line per call.
set -euo pipefail
EXPERIMENT=$1 DATA=$2 OUT=$3
shift 3
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${BUILD:-$ROOT/build}
cmake --build "$BUILD" -j2 > /dev/null
rm -rf "$OUT"
mkdir -p "$OUT/real" "$OUT/bin"
cp "$BUILD"/bin/rfcorr-* "$OUT/real/"
for stage in "$OUT"/real/rfcorr-*; do
  name=$(basename "$stage")
  printf '#!/bin/bash\nexec /usr/bin/time -a -o %q -f "%%e %%U %%S %%M %s" %q "$@"\n' "$OUT/times.log" "$name" "$stage" > "$OUT/bin/$name"
  chmod +x "$OUT/bin/$name"
done
echo "$EXPERIMENT on $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) before, $(date -u +%FT%TZ)"
start=$(date +%s.%N)
make -C "$ROOT" -f Makefile.experiments "$EXPERIMENT" BIN="$OUT/bin" DATA="$DATA" OUT="$OUT/results" "$@" > "$OUT/make.log" 2>&1
end=$(date +%s.%N)
echo "wall time of the whole run: $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }') s; load average $(cut -d' ' -f1-3 /proc/loadavg) after"
awk '{ n = $5; calls[n]++; wall[n] += $1; cpu[n] += $2 + $3; if ($4 > peak[n]) peak[n] = $4; total += $2 + $3 }
     END {
       printf "%-18s %6s %9s %9s %8s\n", "stage", "calls", "wall s", "CPU s", "peak MB";
       for (n in calls) printf "%-18s %6d %9.1f %9.1f %8.0f\n", n, calls[n], wall[n], cpu[n], peak[n] / 1024;
       printf "%-18s %6s %9s %9.1f\n", "all stages", "", "", total;
     }' "$OUT/times.log"

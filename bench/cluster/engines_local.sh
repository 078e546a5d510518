#!/usr/bin/env bash
# One experiment through both local engines, one after the other: `make -f Makefile.experiments NAME` with
# ENGINE=make, then with ENGINE=snakemake (Snakemake with JOBS cores on the plan's Snakefile), each into a
# fresh folder. Prints each engine's wall time and the load average, and whether summary.md, table.csv and
# curves.csv are the same bytes (issue 16's target: the summaries equal make's). Not side by side: the two
# would share the cores and neither time would mean anything.
#
#   bench/cluster/engines_local.sh NAME [OUT]      (DATA=... for the datasets; OUT default build/engines)
#
# Exit status 1 when a file differs. Measured figures: docs/cluster.md.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
NAME=${1:?usage: bench/cluster/engines_local.sh NAME [OUT]}
OUT=$(realpath -m "${2:-build/engines}")
DATA=${DATA:-data/demo}
command -v snakemake > /dev/null || { echo "engines_local: snakemake not found (scripts/install-deps.sh)" >&2; exit 2; }
mkdir -p "$OUT"
declare -A seconds
for engine in make snakemake; do
  rm -rf "${OUT:?}/$engine"
  echo "engines_local: $NAME with ENGINE=$engine (load average $(cut -d' ' -f1-3 /proc/loadavg)) ..." >&2
  start=$(date +%s)
  if ! make -f Makefile.experiments "$NAME" DATA="$DATA" OUT="$OUT/$engine" ENGINE="$engine" > "$OUT/$engine.log" 2>&1; then
    echo "engines_local: ENGINE=$engine failed; the end of $OUT/$engine.log:" >&2
    tail -20 "$OUT/$engine.log" >&2
    exit 3
  fi
  seconds[$engine]=$(( $(date +%s) - start ))
  printf 'engines_local: ENGINE=%s: %d s (load average after: %s)\n' "$engine" "${seconds[$engine]}" \
    "$(cut -d' ' -f1-3 /proc/loadavg)" >&2
done
status=0
for f in summary.md table.csv curves.csv; do
  if cmp -s "$OUT/make/$NAME/$f" "$OUT/snakemake/$NAME/$f"; then
    echo "engines_local: $NAME/$f identical" >&2
  else
    echo "engines_local: $NAME/$f differs between the engines:" >&2
    diff "$OUT/make/$NAME/$f" "$OUT/snakemake/$NAME/$f" >&2 || true
    status=1
  fi
done
printf '%s: make %d s, snakemake %d s\n' "$NAME" "${seconds[make]}" "${seconds[snakemake]}"
exit $status

#!/usr/bin/env bash
# Runs rfcorr-spectrum then rfcorr-wks on every TOSCA shape (DATA_DIR/tosca/*.off, 76) and every KIDS shape
# (DATA_DIR/kids/*.off, 32), with the default configuration, and reports the time per shape and in total.
# Outputs: OUT_DIR/<dataset>/<shape>.spectrum.h5 and .wks.h5, OUT_DIR/timings.tsv, the logs in OUT_DIR/logs.
# Exits non-zero if any shape fails (and names it); the others are still processed.
#
# usage: scripts/run-spectrum-wks-all.sh DATA_DIR OUT_DIR
# environment: RFCORR_BIN (default: build/bin beside this script), RFCORR_THREADS (default: all cores),
#              RFCORR_CONFIG (a config file passed to both stages)
set -uo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 DATA_DIR OUT_DIR" >&2
  exit 1
fi
data=$1 out=$2
here=$(cd "$(dirname "$0")" && pwd)
bin=${RFCORR_BIN:-$here/../build/bin}
common=()
[ -n "${RFCORR_THREADS:-}" ] && common+=(--threads "$RFCORR_THREADS")
[ -n "${RFCORR_CONFIG:-}" ] && common+=(--config "$RFCORR_CONFIG")
for stage in spectrum wks; do
  if [ ! -x "$bin/rfcorr-$stage" ]; then
    echo "$0: $bin/rfcorr-$stage not found (build first, or set RFCORR_BIN)" >&2
    exit 1
  fi
done
shopt -s nullglob
meshes=("$data"/tosca/*.off "$data"/kids/*.off)
if [ ${#meshes[@]} -eq 0 ]; then
  echo "$0: no meshes in $data/tosca or $data/kids" >&2
  exit 1
fi
mkdir -p "$out/logs"
now() { date +%s.%N; }
timings=$out/timings.tsv
printf "dataset\tshape\tvertices\tspectrum_s\twks_s\ttotal_s\tstatus\n" > "$timings"
printf "%-8s %-22s %8s %11s %7s %8s  %s\n" dataset shape vertices spectrum_s wks_s total_s status
failed=()
start_all=$(now)
for mesh in "${meshes[@]}"; do
  dataset=$(basename "$(dirname "$mesh")")
  shape=$(basename "$mesh" .off)
  mkdir -p "$out/$dataset"
  spectrum=$out/$dataset/$shape.spectrum.h5 wks=$out/$dataset/$shape.wks.h5 log=$out/logs/$dataset.$shape.log
  status=ok wks_s=-
  t0=$(now)
  if "$bin/rfcorr-spectrum" "${common[@]}" --mesh "$mesh" --out "$spectrum" > "$log" 2>&1; then
    t1=$(now)
    if "$bin/rfcorr-wks" "${common[@]}" --spectrum "$spectrum" --out "$wks" >> "$log" 2>&1; then
      t2=$(now)
      wks_s=$(echo "$t2 - $t1" | bc)
    else
      t2=$(now) status="wks failed (exit $?)"
    fi
  else
    t1=$(now) t2=$t1 status="spectrum failed (exit $?)"
  fi
  spectrum_s=$(echo "$t1 - $t0" | bc) total_s=$(echo "$t2 - $t0" | bc)
  vertices=$(grep -o -m1 '[0-9]* vertices, [0-9]* eigenpairs' "$log" | cut -d' ' -f1)
  [ "$status" = ok ] || failed+=("$mesh: $status (see $log)")
  printf "%s\t%s\t%s\t%.2f\t%s\t%.2f\t%s\n" "$dataset" "$shape" "$vertices" "$spectrum_s" "$wks_s" "$total_s" "$status" >> "$timings"
  printf "%-8s %-22s %8s %11.2f %7s %8.2f  %s\n" "$dataset" "$shape" "$vertices" "$spectrum_s" \
    "$( [ "$wks_s" = - ] && echo - || printf %.2f "$wks_s")" "$total_s" "$status"
done
total=$(echo "$(now) - $start_all" | bc)
echo
awk -F'\t' 'NR > 1 {n[$1]++; s[$1] += $4; w[$1] += $5; t[$1] += $6}
  END {for (d in n) printf "%-8s %3d shapes: spectrum %7.1f s, wks %6.1f s, total %7.1f s (%.2f s per shape)\n", d, n[d], s[d], w[d], t[d], t[d] / n[d]}' "$timings"
printf "all      %3d shapes in %.1f s wall; outputs %s in %s\n" "${#meshes[@]}" "$total" "$(du -sh "$out" | cut -f1)" "$out"
if [ ${#failed[@]} -gt 0 ]; then
  echo "${#failed[@]} failed:"
  printf '  %s\n' "${failed[@]}"
  exit 1
fi
echo "no errors"

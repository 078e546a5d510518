#!/usr/bin/env bash
# The paper's timing table (Sec. 4.4) at KIDS scale, through the project's stages with their default config:
# 15 trees trained on 20 shapes (0001.isometry.1-10, 0002.isometry.1-10; 59,727 vertices each), 10 shapes
# predicted (0001.isometry.11-15, 0002.isometry.11-15) and each regularised against the reference
# 0001.isometry.1 (rfcorr-fps, rfcorr-gtmatch, rfcorr-fmap), plus the ZoomOut refinement (rfcorr-refine) as a
# line of its own. Every stage is timed with /usr/bin/time (wall, peak RSS); the breakdown comes from the
# artifacts' own timing attributes.
#
#   bench/perf/run.sh BIN DATA OUT        (make -f Makefile.experiments perf DATA=... calls it)
#
# DATA: a folder holding kids/*.off (e.g. /work/data), the KIDS meshes themselves, or the compressed shared
# datasets with their `unpack` script (../shared/data): then KIDS is unpacked into OUT/../data, the folder
# rfcorr-plan unpacks into, so the kids experiment and this share it. Spectra and WKS tables are made once in
# OUT/tables (bench/forest/stage_tables.sh) and reused by later runs; everything else is measured again.
# Writes OUT/summary.md (the table beside the paper's figures) and OUT/perf.json.
set -euo pipefail
[ $# -eq 3 ] || { echo "usage: $0 BIN DATA OUT" >&2; exit 1; }
bin=$1 data=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd)
for stage in spectrum wks train predict fps gtmatch fmap refine; do
  [ -x "$bin/rfcorr-$stage" ] || { echo "perf: $bin/rfcorr-$stage is missing (build first)" >&2; exit 1; }
done
mkdir -p "$out/times" "$out/maps"

if compgen -G "$data/kids/*.off" > /dev/null; then
  kids=$data/kids
elif [ -f "$data/0001.isometry.1.off" ]; then
  kids=$data
elif [ -x "$data/unpack" ]; then
  dest=$(cd "$out/.." && pwd)/data
  "$data/unpack" "$dest" kids
  kids=$dest/kids
else
  echo "perf: no KIDS meshes in $data (expected $data/kids/*.off or an unpack script; e.g. DATA=../shared/data)" >&2
  exit 2
fi

reference=0001.isometry.1
train=() tests=() meshes=()
for i in $(seq 1 10); do train+=("0001.isometry.$i" "0002.isometry.$i"); done
for i in $(seq 11 15); do tests+=("0001.isometry.$i"); done
for i in $(seq 11 15); do tests+=("0002.isometry.$i"); done
for s in "${train[@]}" "${tests[@]}"; do
  [ -f "$kids/$s.off" ] || { echo "perf: $kids/$s.off is missing" >&2; exit 2; }
  meshes+=("$kids/$s.off")
done

measure() {  # measure NAME CMD...: wall seconds and peak RSS (KB) of a command, into OUT/times/NAME.time
  local name=$1
  shift
  /usr/bin/time -f "%e %M" -o "$out/times/$name.time" "$@"
}
log() { echo "perf: $(date +%T) $*" >&2; }
uptime > "$out/load_before.txt"

# One spectrum and WKS table measured on their own (not part of the paper's table), then all the tables.
log "spectrum and WKS of $reference (measured)"
measure spectrum "$bin/rfcorr-spectrum" --quiet --mesh "$kids/$reference.off" --out "$out/maps/probe.spectrum.h5"
measure wks "$bin/rfcorr-wks" --quiet --spectrum "$out/maps/probe.spectrum.h5" --out "$out/maps/probe.wks.h5"
log "spectra and WKS tables of ${#meshes[@]} shapes (cached in $out/tables)"
"$here/../forest/stage_tables.sh" "$bin" "$out/tables" "${meshes[@]}"
T=$out/tables

train_wks=()
for s in "${train[@]}"; do train_wks+=("$T/$s.wks.h5"); done
log "training 15 trees on ${#train[@]} shapes"
measure train "$bin/rfcorr-train" --quiet --wks "${train_wks[@]}" --set train.num_trees=15 --out "$out/maps/forest.h5"

R=$T/$reference.spectrum.h5
for s in "${tests[@]}"; do
  M=$T/$s.spectrum.h5 m=$out/maps/$s
  log "$s: predict, fps, gtmatch, fmap, refine"
  measure "$s.predict" "$bin/rfcorr-predict" --quiet --forest "$out/maps/forest.h5" --wks "$T/$s.wks.h5" --out "$m.pred.h5"
  measure "$s.fps" "$bin/rfcorr-fps" --quiet --mesh "$M" --out "$m.fps.h5"
  measure "$s.gtmatch" "$bin/rfcorr-gtmatch" --quiet --test "$M" --reference "$R" --prediction "$m.pred.h5" \
    --samples "$m.fps.h5" --out "$m.matches.h5"
  measure "$s.fmap" "$bin/rfcorr-fmap" --quiet --test "$M" --reference "$R" --prediction "$m.pred.h5" \
    --matches "$m.matches.h5" --out "$m.fmap.h5"
  measure "$s.refine" "$bin/rfcorr-refine" --quiet --test "$M" --reference "$R" --map "$m.fmap.h5" --out "$m.zoomout.h5"
done
uptime > "$out/load_after.txt"

sym=-
[ -f "$kids/sym.txt" ] && sym=$kids/sym.txt
/usr/bin/python3 "$here/report.py" "$out" "$reference" "$sym" "${tests[@]}"
cat "$out/summary.md"

#!/usr/bin/env bash
# WKS tables of meshes through the project's own stages: stage_tables.sh BIN_DIR OUT_DIR MESH... writes
# OUT_DIR/<stem>.spectrum.h5 and OUT_DIR/<stem>.wks.h5 (default configs), skipping files already there.
set -euo pipefail
bin=$1 out=$2
shift 2
mkdir -p "$out"
for mesh in "$@"; do
  stem=$(basename "${mesh%.*}")
  [ -f "$out/$stem.wks.h5" ] && continue
  [ -f "$out/$stem.spectrum.h5" ] || "$bin/rfcorr-spectrum" --quiet --mesh "$mesh" --out "$out/$stem.spectrum.h5"
  "$bin/rfcorr-wks" --quiet --spectrum "$out/$stem.spectrum.h5" --out "$out/$stem.wks.h5"
  echo "$stem" >&2
done

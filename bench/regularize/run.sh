#!/usr/bin/env bash
# The whole regularisation of one test shape against a reference (paper Sec. 4.4's 22 s for 80K): farthest
# point sampling, the distances the game needs, the game, the distance maps and the least squares, and the
# point-map conversion, with the heat method (default) and with exact geodesics, timed step by step from the
# artifacts' own timing attributes, plus wall time and peak memory of each stage.
#   [METHODS="heat exact"] [SAMPLES=50] [CANDIDATES=10] bench/regularize/run.sh BIN DATA OUT [TEST] [REFERENCE]
#   e.g. bench/regularize/run.sh build/bin /work/data/tosca /tmp/reg michael1 michael0
# The prediction is the WKS-affinity baseline (15 candidates per vertex, capped at 10 per sample like the
# forest's), so that the benchmark needs no forest; the regularisation's cost depends on the candidate count,
# not on where the candidates come from.
set -euo pipefail
BIN=$1 DATA=$2 OUT=$3 TEST=${4:-michael1} REF=${5:-michael0}
mkdir -p "$OUT"
t() { /usr/bin/time -f "%e %M" -o "$OUT/time.txt" "$@"; read -r wall rss < "$OUT/time.txt"; echo "$wall s, $((rss / 1024)) MB"; }
for s in "$TEST" "$REF"; do
  [ -f "$OUT/$s.spectrum.h5" ] || "$BIN/rfcorr-spectrum" --quiet --mesh "$DATA/$s.off" --out "$OUT/$s.spectrum.h5"
  [ -f "$OUT/$s.wks.h5" ] || "$BIN/rfcorr-wks" --quiet --spectrum "$OUT/$s.spectrum.h5" --out "$OUT/$s.wks.h5"
done
"$BIN/rfcorr-affinity" --quiet --test "$OUT/$TEST.wks.h5" --reference "$OUT/$REF.wks.h5" --out "$OUT/$TEST.pred.h5"
attr() { /usr/bin/python3 -c "import h5py,sys; print('%.2f' % h5py.File(sys.argv[1]).attrs[sys.argv[2]])" "$1" "$2"; }
echo "regularisation of $TEST against $REF ($(nproc) cores, $(date -u +%F)), ${SAMPLES:-50} samples, ${CANDIDATES:-10} candidates each"
for method in ${METHODS:-heat exact}; do
  echo "== geodesics.method = $method"
  echo "fps:     $(t "$BIN/rfcorr-fps" --quiet --set fps.num_samples=${SAMPLES:-50} --mesh "$OUT/$TEST.spectrum.h5" --out "$OUT/$TEST.fps.h5")"
  echo "gtmatch: $(t "$BIN/rfcorr-gtmatch" --quiet --set geodesics.method=$method --set gtmatch.max_candidates_per_sample=${CANDIDATES:-10} --test "$OUT/$TEST.spectrum.h5" \
      --reference "$OUT/$REF.spectrum.h5" --prediction "$OUT/$TEST.pred.h5" --samples "$OUT/$TEST.fps.h5" --out "$OUT/$method.matches.h5")"
  m=$OUT/$method.matches.h5
  echo "  solver set-up $(attr $m seconds_solver_setup) s, distances among samples and candidates $(attr $m seconds_distances) s, game $(attr $m seconds_game) s"
  echo "fmap:    $(t "$BIN/rfcorr-fmap" --quiet --set geodesics.method=$method --test "$OUT/$TEST.spectrum.h5" \
      --reference "$OUT/$REF.spectrum.h5" --prediction "$OUT/$TEST.pred.h5" --matches "$m" --out "$OUT/$method.fmap.h5")"
  f=$OUT/$method.fmap.h5
  echo "  solver set-up $(attr $f seconds_solver_setup) s, distance maps $(attr $f seconds_distance_maps) s, least squares $(attr $f seconds_solve) s, point map of C $(attr $f seconds_conversion) s (of C_pred, for the before curve: $(attr $f seconds_conversion_pred) s)"
done

#!/usr/bin/env bash
# Spectrum benchmark: rfcorr-spectrum beside scipy's eigsh(W, k=100, M=A, sigma=-0.01) (the call pyFM makes),
# both on the identical W and A (exported by rfcorr-spectrum --operators), in one run, on TOSCA david0 and cat0.
# Prints both times, the ratio, peak memory (/usr/bin/time -v) and the eigenvalue agreement, then our time
# breakdown and the factorisation comparison. Results in OUT_DIR/summary.txt.
#
# usage: bench/spectrum/run.sh TOSCA_DIR OUT_DIR [REPEATS]     (run from a configured build: build/bin)
set -euo pipefail
tosca=$1 out=$2 repeats=${3:-3}
here=$(cd "$(dirname "$0")" && pwd)
bin=${RFCORR_BIN:-$here/../../build/bin}
python=/usr/bin/python3
mkdir -p "$out"
exec > >(tee "$out/summary.txt") 2>&1

echo "# machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); load before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# scipy $($python -c 'import scipy; print(scipy.__version__)'), BLAS: $(readlink -f /usr/lib/x86_64-linux-gnu/libblas.so.3)"

peak_mb() { awk -F: '/Maximum resident set size/ {printf "%.0f", $2 / 1024}' "$1"; }
wall_s() { awk '/Elapsed \(wall clock\)/ {n = split($NF, t, ":"); s = 0; for (i = 1; i <= n; ++i) s = s * 60 + t[i]; printf "%.2f", s}' "$1"; }

for shape in david0 cat0; do
  mesh=$tosca/$shape.off
  spec=$out/$shape.spectrum.h5 ops=$out/$shape.operators.h5
  "$bin/rfcorr-spectrum" --quiet --mesh "$mesh" --out "$spec" --operators "$ops"
  echo
  echo "## $shape ($mesh)"
  printf "%-4s %-28s %10s %10s %9s %10s\n" run solver solve_s process_s peak_MB agreement
  for r in $(seq 1 "$repeats"); do
    for threads in 2 1; do
      /usr/bin/time -v "$bin/rfcorr-spectrum" --quiet --threads $threads --mesh "$mesh" --out "$out/$shape.t$threads.h5" \
        2> "$out/time.txt"
      solve=$($python -c "import h5py, json, sys; s = json.loads(h5py.File(sys.argv[1], 'r').attrs['solver_stats']); print('%.2f' % (s['factorize_seconds'] + s['lanczos_seconds'] + s['eigenvector_seconds']))" "$out/$shape.t$threads.h5")
      printf "%-4s %-28s %10s %10s %9s %10s\n" "$r" "rfcorr ($threads threads)" "$solve" "$(wall_s "$out/time.txt")" "$(peak_mb "$out/time.txt")" "-"
    done
    /usr/bin/time -v $python "$here/scipy_eigsh.py" "$ops" "$spec" > "$out/scipy.txt" 2> "$out/time.txt"
    printf "%-4s %-28s %10s %10s %9s %10s\n" "$r" "scipy eigsh (OpenBLAS)" "$(awk '/scipy_seconds/ {print $2}' "$out/scipy.txt")" \
      "$(wall_s "$out/time.txt")" "$(peak_mb "$out/time.txt")" "$(awk '/max_relative_difference/ {print $2}' "$out/scipy.txt")"
  done
  echo "breakdown (rfcorr, 2 threads, last run):"
  $python - "$out/$shape.t2.h5" <<'PY'
import h5py, json, sys
s = json.loads(h5py.File(sys.argv[1], "r").attrs["solver_stats"])
other = s["lanczos_seconds"] - s["solve_seconds"] - s["orthogonalize_seconds"] - s["compress_seconds"]
print("  factorise %.3f s (L: %d nonzeros) | %d solves %.3f s | %d orthogonalisation passes %.3f s | restarts: %d, "
      "basis compression %.3f s | other Lanczos (Ritz values, shifts) %.3f s | eigenvectors %.3f s | ncv %d"
      % (s["factorize_seconds"], s["factor_nonzeros"], s["solves"], s["solve_seconds"], s["orthogonalization_passes"],
         s["orthogonalize_seconds"], s["restarts"], s["compress_seconds"], other, s["eigenvector_seconds"], s["ncv"]))
PY
  echo "factorisations (2 threads, one run each):"
  for f in cholmod-simplicial cholmod-supernodal eigen-ldlt; do
    "$bin/rfcorr-spectrum" --quiet --mesh "$mesh" --out "$out/$shape.$f.h5" --set spectrum.factorization=$f
    $python - "$out/$shape.$f.h5" "$f" <<'PY'
import h5py, json, sys
s = json.loads(h5py.File(sys.argv[1], "r").attrs["solver_stats"])
print("  %-20s factorise %.3f s, %d solves %.3f s (%.2f ms each), L nonzeros %d"
      % (sys.argv[2], s["factorize_seconds"], s["solves"], s["solve_seconds"], 1e3 * s["solve_seconds"] / s["solves"], s["factor_nonzeros"]))
PY
  done
done
echo
echo "# load after: $(cut -d' ' -f1-3 /proc/loadavg)"

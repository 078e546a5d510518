#!/usr/bin/env bash
# Spectrum benchmark: rfcorr-spectrum beside scipy's eigsh(W, k=100, M=A, sigma=-0.01) (the call pyFM makes),
# both on the identical W and A (exported by rfcorr-spectrum --operators), interleaved in one run, on TOSCA
# david0 and cat0. Prints both times, the ratio, peak memory (/usr/bin/time -v) and the eigenvalue agreement,
# then our time breakdown and the factorisation comparison. Everything also goes to OUT_DIR/summary.txt.
#
#   solve_s    rfcorr: factorisation + Lanczos + eigenvectors (its solver_stats); scipy: the eigsh call
#   cpu_s      CPU seconds of the same (all threads): rfcorr's whole process, scipy's eigsh call
#   process_s  wall time of the whole process (reading the mesh / the operators, writing, imports)
#   peak_MB    maximum resident set size of the whole process
# scipy runs twice per round: with OpenBLAS's default threads (what users have) and with one thread.
# The machine is shared: the load average is printed, and the ratios use medians over the rounds.
#
# usage: bench/spectrum/run.sh TOSCA_DIR OUT_DIR [ROUNDS]
# environment: RFCORR_BIN (default build/bin beside the repository)
set -euo pipefail
tosca=$1 out=$2 rounds=${3:-5}
here=$(cd "$(dirname "$0")" && pwd)
bin=${RFCORR_BIN:-$here/../../build/bin}
python=/usr/bin/python3
mkdir -p "$out"
exec > >(tee "$out/summary.txt") 2>&1

echo "# $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# scipy $($python -c 'import scipy; print(scipy.__version__)'), BLAS $(readlink -f /usr/lib/x86_64-linux-gnu/libblas.so.3)"

field() { awk -v k="$1" -F': *' '$1 ~ k {print $2; exit}' "$2"; }
peak_mb() { awk -F: '/Maximum resident set size/ {printf "%.0f", $2 / 1024}' "$1"; }
cpu_s() { awk -F: '/User time|System time/ {s += $2} END {printf "%.2f", s}' "$1"; }
wall_s() { awk '/Elapsed \(wall clock\)/ {n = split($NF, t, ":"); s = 0; for (i = 1; i <= n; ++i) s = s * 60 + t[i]; printf "%.2f", s}' "$1"; }
stats() { $python -c "import h5py, json, sys; s = json.loads(h5py.File(sys.argv[1], 'r').attrs['solver_stats']); print('%.3f' % (s['factorize_seconds'] + s['lanczos_seconds'] + s['eigenvector_seconds']))" "$1"; }

for shape in david0 cat0; do
  mesh=$tosca/$shape.off spec=$out/$shape.spectrum.h5 ops=$out/$shape.operators.h5 rows=$out/$shape.rows.tsv
  "$bin/rfcorr-spectrum" --quiet --mesh "$mesh" --out "$spec" --operators "$ops"
  echo
  echo "## $shape ($mesh, $($python -c "import h5py, sys; print(h5py.File(sys.argv[1], 'r')['mass'].shape[0])" "$ops") vertices, k = 100)"
  printf "%-5s %-26s %8s %8s %10s %8s %10s\n" round solver solve_s cpu_s process_s peak_MB agreement
  : > "$rows"
  for r in $(seq 1 "$rounds"); do
    for threads in 2 1; do
      /usr/bin/time -v "$bin/rfcorr-spectrum" --quiet --threads $threads --mesh "$mesh" --out "$out/$shape.t$threads.h5" \
        2> "$out/time.txt"
      row=$(printf "%-5s %-26s %8s %8s %10s %8s %10s" "$r" "rfcorr, $threads thread(s)" "$(stats "$out/$shape.t$threads.h5")" \
        "$(cpu_s "$out/time.txt")" "$(wall_s "$out/time.txt")" "$(peak_mb "$out/time.txt")" "-")
      echo "$row" | tee -a "$rows"
    done
    for blas in default 1; do
      if [ $blas = 1 ]; then export OPENBLAS_NUM_THREADS=1; fi
      /usr/bin/time -v $python "$here/scipy_eigsh.py" "$ops" "$spec" > "$out/scipy.txt" 2> "$out/time.txt"
      unset OPENBLAS_NUM_THREADS
      row=$(printf "%-5s %-26s %8s %8s %10s %8s %10s" "$r" "scipy, BLAS threads $blas" "$(field scipy_seconds "$out/scipy.txt")" \
        "$(field scipy_cpu_seconds "$out/scipy.txt")" "$(wall_s "$out/time.txt")" "$(peak_mb "$out/time.txt")" \
        "$(field max_relative_difference "$out/scipy.txt")")
      echo "$row" | tee -a "$rows"
    done
  done
  $python - "$rows" <<'PY'
import collections, statistics, sys
cols = collections.defaultdict(list)
for line in open(sys.argv[1]):
    parts = line.split()
    name = " ".join(parts[1:-5])
    cols[name].append([float(x) if x != "-" else 0.0 for x in parts[-5:]])
print("median over rounds (min in brackets):")
for name, rows in cols.items():
    med = [statistics.median(c) for c in zip(*rows)]
    low = [min(c) for c in zip(*rows)]
    print("  %-26s solve %6.2f s (%5.2f)  cpu %6.2f s  process %6.2f s  peak %5.0f MB%s" % (
        name, med[0], low[0], med[1], med[2], med[3], "  eigenvalues: max relative difference %.1e" % max(r[4] for r in rows) if med[4] else ""))
ours = statistics.median(r[0] for r in cols["rfcorr, 2 thread(s)"])
ours_min = min(r[0] for r in cols["rfcorr, 2 thread(s)"])
for name in ("scipy, BLAS threads default", "scipy, BLAS threads 1"):
    peer = statistics.median(r[0] for r in cols[name])
    print("  ratio %-26s / rfcorr (2 threads): %.2fx on medians, %.2fx on minima" % (name, peer / ours, min(r[0] for r in cols[name]) / ours_min))
PY
  echo "breakdown (rfcorr, 2 threads, last round):"
  $python - "$out/$shape.t2.h5" <<'PY'
import h5py, json, sys
s = json.loads(h5py.File(sys.argv[1], "r").attrs["solver_stats"])
other = s["lanczos_seconds"] - s["solve_seconds"] - s["orthogonalize_seconds"] - s["compress_seconds"]
total = s["factorize_seconds"] + s["lanczos_seconds"] + s["eigenvector_seconds"]
for name, t, extra in [("factorise (CHOLMOD simplicial LDL^T, AMD)", s["factorize_seconds"], "%d nonzeros in L" % s["factor_nonzeros"]),
                       ("triangular solves", s["solve_seconds"], "%d solves, %.2f ms each" % (s["solves"], 1e3 * s["solve_seconds"] / s["solves"])),
                       ("re-orthogonalisation", s["orthogonalize_seconds"], "%d full passes, ncv %d" % (s["orthogonalization_passes"], s["ncv"])),
                       ("restart basis compression", s["compress_seconds"], "%d Spectra iterations" % s["restarts"]),
                       ("rest of Lanczos (Ritz values, shifts)", other, ""),
                       ("eigenvectors", s["eigenvector_seconds"], "")]:
    print("  %-40s %6.3f s %4.0f%%  %s" % (name, t, 100 * t / total, extra))
PY
  echo "factorisations (2 threads, one run each; the solve time is what differs):"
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
echo "# load average after: $(cut -d' ' -f1-3 /proc/loadavg)"

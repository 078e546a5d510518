#!/usr/bin/env bash
# Geodesic distance maps: per-source time and peak memory of the exact method (CGAL Surface_mesh_shortest_path)
# and the heat method (ours over CHOLMOD, on the intrinsic Delaunay triangulation) beside CGAL's Heat_method_3
# (direct and intrinsic Delaunay), and the heat methods' error against exact relative to the shape's diameter.
#
#   bench/geodesic/bench_geodesics.sh DATA_DIR [OUT_DIR] [SHAPES...]
#
# DATA_DIR holds tosca/*.off (e.g. build/data, where the tests unpack the shared datasets). Defaults:
# OUT_DIR = bench/out/geodesic, SHAPES = cat0 david0.
# Sources: 50 Euclidean farthest point samples (the regularisation's use); the exact method runs on the first
# EXACT_SOURCES of them (default 4: ~10 s per source at 28K vertices, ~30 s at 52K), and all errors are measured
# on those. The diameter is the largest exact eccentricity among them (farthest point samples include the
# extremities, so this is the diameter up to a few percent). Threads: THREADS (default: all cores).
set -euo pipefail
data=${1:?usage: bench_geodesics.sh DATA_DIR [OUT_DIR] [SHAPES...]}
out=${2:-$(dirname "$0")/../out/geodesic}
shift $(( $# >= 2 ? 2 : $# ))
shapes=("$@")
[ ${#shapes[@]} -eq 0 ] && shapes=(cat0 david0)
bin=$(cd "$(dirname "$0")/../.." && pwd)/build/bin
exact_sources=${EXACT_SOURCES:-4}
threads=${THREADS:-$(nproc)}
mkdir -p "$out"
report="$out/geodesics.md"
: > "$out/rows.tsv"

# run NAME METHOD SOURCES_FILE MESH [extra --set ...]: one timed stage run; appends "shape method sources setup query rss".
run() {
  local shape=$1 label=$2 method=$3 sources=$4 mesh=$5; shift 5
  local log="$out/$shape.$label.log"
  /usr/bin/time -v "$bin/rfcorr-geodesics" --threads "$threads" --mesh "$mesh" --sources "$sources" \
    --out "$out/$shape.$label.h5" --set geodesics.method="$method" "$@" > "$log" 2>&1
  local line rss
  line=$(grep -o 'set-up [0-9.]* s, [0-9]* sources in [0-9.]* s' "$log")
  rss=$(grep 'Maximum resident set size' "$log" | awk '{print $NF}')
  echo "$line" | awk -v s="$shape" -v m="$label" -v r="$rss" '{print s"\t"m"\t"$4"\t"$2"\t"$7"\t"r}' >> "$out/rows.tsv"
  echo "  $label: $line, max RSS $((rss / 1024)) MB"
}

for shape in "${shapes[@]}"; do
  mesh="$data/tosca/$shape.off"
  echo "$shape ($(sed -n 2p "$mesh" | awk '{print $1}') vertices)"
  "$bin/rfcorr-fps" --quiet --mesh "$mesh" --out "$out/$shape.fps.h5" --set fps.num_samples=50
  /usr/bin/python3 -c "import h5py,sys; [print(v) for v in h5py.File(sys.argv[1])['samples'][:]]" "$out/$shape.fps.h5" > "$out/$shape.sources50.txt"
  head -n "$exact_sources" "$out/$shape.sources50.txt" > "$out/$shape.sources_exact.txt"
  run "$shape" heat heat "$out/$shape.sources50.txt" "$mesh"
  run "$shape" heat-direct heat "$out/$shape.sources50.txt" "$mesh" --set geodesics.heat_intrinsic_delaunay=false
  run "$shape" heat-cgal heat-cgal "$out/$shape.sources50.txt" "$mesh"
  run "$shape" heat-cgal-idt heat-cgal-idt "$out/$shape.sources50.txt" "$mesh"
  run "$shape" exact exact "$out/$shape.sources_exact.txt" "$mesh"
done

/usr/bin/python3 - "$out" "$data" "${shapes[@]}" > "$report" <<'PY'
import sys, h5py, numpy as np
out, data, shapes = sys.argv[1], sys.argv[2], sys.argv[3:]
rows = [l.split('\t') for l in open(out + '/rows.tsv').read().strip().split('\n')]
def area(shape):
    L = open(f'{data}/tosca/{shape}.off').read().split(); n, m = int(L[1]), int(L[2])
    V = np.array(L[4:4+3*n], float).reshape(n, 3); F = np.array(L[4+3*n:4+3*n+4*m], int).reshape(m, 4)[:, 1:]
    return n, np.linalg.norm(np.cross(V[F[:,1]]-V[F[:,0]], V[F[:,2]]-V[F[:,0]]), axis=1).sum() / 2
print('| shape | method | sources | set-up s | per source ms | 50 sources total s | max RSS MB | mean err / diam | max err / diam | mean err d<0.25 (sqrt A) | max err d<0.25 (sqrt A) |')
print('|---|---|---|---|---|---|---|---|---|---|---|')
for shape in shapes:
    n, A = area(shape); sa = np.sqrt(A)
    ex = h5py.File(f'{out}/{shape}.exact.h5')['distances'][:].astype(float)
    k = ex.shape[0]; diam = ex.max()
    for s, method, S, setup, query, rss in [r for r in rows if r[0] == shape]:
        S, setup, query = int(S), float(setup), float(query)
        per = 1e3 * query / S
        total = setup + 50 * query / S
        if method == 'exact':
            err = '—'
            cells = ['—'] * 4
        else:
            d = h5py.File(f'{out}/{shape}.{method}.h5')['distances'][:k].astype(float)
            e = np.abs(d - ex); near = ex < 0.25 * sa
            cells = [f'{e.mean()/diam:.4f}', f'{e.max()/diam:.4f}', f'{e[near].mean()/sa:.4f}', f'{e[near].max()/sa:.4f}']
        print(f'| {shape} ({n}) | {method} | {S} | {setup:.2f} | {per:.1f} | {total:.2f} | {int(rss)//1024} | ' + ' | '.join(cells) + ' |')
print()
print(f'Errors over the {k} exact sources per shape; diameter = largest exact eccentricity among them.')
PY
cat "$report"

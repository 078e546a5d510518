#!/usr/bin/env bash
# rfcorr-eval: time of the exact evaluation (bounded exact geodesics) against the heat-only one, and what the
# heat method's error does to the figures, on a synthetic map with realistic errors.
#
#   bench/geodesic/bench_eval.sh DATA_DIR [OUT_DIR] [SHAPE]
#
# The map sends every vertex of SHAPE (default david0) to the vertex nearest to a point displaced in a random
# direction by an exponentially distributed distance of mean 0.03 sqrt(area) (seed 0), i.e. most errors
# below 0.05 and a tail past 0.25, like a decent matcher's. 1,000 sampled vertices (the default).
set -euo pipefail
data=${1:?usage: bench_eval.sh DATA_DIR [OUT_DIR] [SHAPE]}
out=${2:-$(dirname "$0")/../out/eval}
shape=${3:-david0}
bin=$(cd "$(dirname "$0")/../.." && pwd)/build/bin
mesh="$data/tosca/$shape.off"
mkdir -p "$out"
/usr/bin/python3 - "$mesh" "$out/$shape.noisy.txt" <<'PY'
import sys, numpy as np
from scipy.spatial import cKDTree
L = open(sys.argv[1]).read().split(); n, m = int(L[1]), int(L[2])
V = np.array(L[4:4+3*n], float).reshape(n, 3); F = np.array(L[4+3*n:4+3*n+4*m], int).reshape(m, 4)[:, 1:]
sa = np.sqrt(np.linalg.norm(np.cross(V[F[:,1]]-V[F[:,0]], V[F[:,2]]-V[F[:,0]]), axis=1).sum() / 2)
rng = np.random.default_rng(0)
r = rng.exponential(0.03, n) * sa
d = rng.normal(size=(n, 3)); d /= np.linalg.norm(d, axis=1)[:, None]
np.savetxt(sys.argv[2], cKDTree(V).query(V + d * r[:, None])[1], fmt='%d')
PY
for method in exact heat; do
  /usr/bin/time -v "$bin/rfcorr-eval" --quiet --map "$out/$shape.noisy.txt" --target "$mesh" \
    --out "$out/$shape.$method.h5" --set eval.method=$method 2> "$out/$shape.$method.log"
  echo "$method: $(grep -E 'Elapsed' "$out/$shape.$method.log" | awk '{print $NF}') wall, max RSS $(( $(grep 'Maximum resident' "$out/$shape.$method.log" | awk '{print $NF}') / 1024 )) MB"
done
/usr/bin/python3 - "$out/$shape.exact.h5" "$out/$shape.heat.h5" <<'PY'
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
for k in ['mean', 'within_005', 'within_010', 'auc']:
    print(f'{k:>12}: exact {a.attrs[k]:.5f}  heat {b.attrs[k]:.5f}')
ex = a['source'][:] == 0
d = b['error'][:][ex] - a['error'][:][ex]
print(f'pairs solved exactly: {ex.sum()}; heat - exact on them: mean {d.mean():+.5f}, mean abs {np.abs(d).mean():.5f}, '
      f'95th pct abs {np.percentile(np.abs(d), 95):.5f}, max abs {np.abs(d).max():.5f} (sqrt area)')
print('exact run: ' + ', '.join(f'{k} {int(a.attrs[k])}' for k in ['num_exact', 'num_heat_beyond', 'num_heat_large_piece']))
PY

#!/usr/bin/env bash
# The paper's scale (Sec. 4.4): forests on 20 KIDS shapes (59,727 vertices each: 1.19M samples, 59,727 classes).
#
#   bench/forest/run_kids.sh BIN KIDS_DIR OUT [TREES]
#
# KIDS_DIR holds the meshes (0001.isometry.1.off ...); their spectra and WKS tables are made in OUT/tables with
# the project's stages once. Trains one tree (time per tree, peak memory, size on disk), then a forest of TREES
# (default 15) trees, and predicts 0001.null.0 (not a training shape) with it: the prediction time, the hit
# ratio and the support. Prints a JSON summary (also OUT/kids.json). Targets: <= 60 s and < 8 GB per tree,
# < 1 s per 60K-vertex prediction with 15 trees.
set -euo pipefail
bin=$1 kids=$2 out=$3 trees=${4:-15}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
train=()
meshes=("$kids/0001.null.0.off")
for i in $(seq 1 10); do
  train+=("$out/tables/0001.isometry.$i.wks.h5" "$out/tables/0002.isometry.$i.wks.h5")
  meshes+=("$kids/0001.isometry.$i.off" "$kids/0002.isometry.$i.off")
done
"$here/stage_tables.sh" "$bin" "$out/tables" "${meshes[@]}"

measure() {  # measure NAME CMD...: wall seconds and peak RSS (KB) of a command, into OUT/NAME.time
  local name=$1
  shift
  /usr/bin/time -f "%e %M" -o "$out/$name.time" "$@"
}
measure train1 "$bin/rfcorr-train" --quiet --wks "${train[@]}" --set train.num_trees=1 --out "$out/forest1.h5"
measure train "$bin/rfcorr-train" --quiet --wks "${train[@]}" --set "train.num_trees=$trees" --out "$out/forest.h5"
measure predict "$bin/rfcorr-predict" --quiet --forest "$out/forest.h5" --wks "$out/tables/0001.null.0.wks.h5" \
  --out "$out/0001.null.0.pred.h5"

/usr/bin/python3 - "$out" "$trees" <<'EOF'
import json, os, sys
import h5py, numpy as np, scipy.sparse as sp
out, trees = sys.argv[1], int(sys.argv[2])
def timing(name):
    wall, kb = open(os.path.join(out, name + '.time')).read().split()[-2:]
    return float(wall), int(kb) / 1024 ** 2
def tree_stats(path):
    with h5py.File(path, 'r') as h:
        return [{k: float(h['trees'][t].attrs[k]) for k in ('train_seconds', 'depth', 'num_samples')}
                for t in sorted(h['trees'], key=int)]
w1, gb1 = timing('train1')
wt, gbt = timing('train')
wp, gbp = timing('predict')
with h5py.File(os.path.join(out, '0001.null.0.pred.h5'), 'r') as h:
    g = h['X']
    X = sp.csr_matrix((g['data'][:], g['indices'][:], g['indptr'][:]), shape=tuple(g.attrs['shape']))
    inside = float(h.attrs['seconds_predict'])
support = np.diff(X.tocsc().indptr)
per_tree = [t['train_seconds'] for t in tree_stats(os.path.join(out, 'forest.h5'))]
report = {
    'one_tree': {'stage_wall_seconds': w1, 'tree_seconds': tree_stats(os.path.join(out, 'forest1.h5'))[0]['train_seconds'],
                 'peak_rss_gb': gb1, 'forest_mb': os.path.getsize(os.path.join(out, 'forest1.h5')) / 1e6,
                 'depth': tree_stats(os.path.join(out, 'forest1.h5'))[0]['depth']},
    'forest': {'trees': trees, 'stage_wall_seconds': wt, 'tree_seconds_mean': float(np.mean(per_tree)),
               'tree_seconds_max': float(np.max(per_tree)), 'peak_rss_gb': gbt,
               'forest_mb': os.path.getsize(os.path.join(out, 'forest.h5')) / 1e6},
    'predict': {'vertices': X.shape[1], 'seconds_predict': inside, 'stage_wall_seconds': wp, 'peak_rss_gb': gbp,
                'hit_ratio': float((X.diagonal() > 0).mean()), 'max_support': int(support.max()),
                'mean_support': float(support.mean())},
}
json.dump(report, open(os.path.join(out, 'kids.json'), 'w'), indent=2)
print(json.dumps(report, indent=2))
EOF

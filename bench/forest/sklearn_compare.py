#!/usr/bin/python3
"""rfcorr's forest against scikit-learn's RandomForestClassifier on the same WKS features, in one run.

Both are trained on the WKS tables of 9 TOSCA cats restricted to L vertices sampled from cat0's (L classes,
9 samples each) and predict the same vertices of the tenth cat. Same forest parameters where they mean the
same: 15 trees, entropy criterion, features_per_node = max_features, min_samples_split, no bootstrap. Reported
for both: training time, prediction time, hit ratio (true label in the support), largest support, peak memory
(each side runs in its own process), and for scikit-learn the memory of the fitted trees, whose value array
holds nodes x classes doubles per tree; the full problems (all 27,894 cat vertices; 20 KIDS shapes of 59,727)
are then extrapolated from the measured nodes per sample.

usage: sklearn_compare.py BIN WKS_DIR OUT [--labels 2000] [--trees 15]
  BIN      folder of rfcorr-train / rfcorr-predict
  WKS_DIR  WKS artifacts cat0.wks.h5 ... cat9.wks.h5 (bench/forest/stage_tables.sh)
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import time

import h5py
import numpy as np
import scipy.sparse as sp

TRAIN = [f'cat{i}' for i in range(9)]
TEST = 'cat9'


def write_subset(src, dst, columns):
    with h5py.File(src, 'r') as s, h5py.File(dst, 'w') as d:
        for k, v in s.attrs.items():
            d.attrs[k] = v
        for name in ('energies', 'k_values'):
            d[name] = s[name][:]
        d['values'] = s['values'][:, columns]


def features(path):
    with h5py.File(path, 'r') as h:
        return h['values'][:].T  # samples x features, float32


def timed(cmd):
    """Wall time and peak RSS (MB) of a command, through /usr/bin/time."""
    t = time.time()
    r = subprocess.run(['/usr/bin/time', '-f', '%M'] + cmd, stderr=subprocess.PIPE, text=True, check=True)
    return time.time() - t, int(r.stderr.strip().splitlines()[-1]) / 1024


def sklearn_side(args):
    """Runs in its own process: fit, predict, report (JSON on stdout)."""
    from sklearn.ensemble import RandomForestClassifier
    X = np.concatenate([features(os.path.join(args.subset, n + '.wks.h5')) for n in TRAIN])
    y = np.tile(np.arange(args.labels), len(TRAIN))
    Xt = features(os.path.join(args.subset, TEST + '.wks.h5'))
    clf = RandomForestClassifier(n_estimators=args.trees, criterion='entropy', max_features=args.features,
                                 min_samples_split=args.min_split, bootstrap=False, n_jobs=2, random_state=0)
    t = time.time()
    clf.fit(X, y)
    fit = time.time() - t
    t = time.time()
    proba = clf.predict_proba(Xt)
    pred = time.time() - t
    nodes = [e.tree_.node_count for e in clf.estimators_]
    value_bytes = sum(e.tree_.value.nbytes for e in clf.estimators_)
    print(json.dumps({
        'fit_seconds': fit, 'predict_seconds': pred,
        'hit_ratio': float((proba[np.arange(args.labels), np.arange(args.labels)] > 0).mean()),
        'max_support': int((proba > 0).sum(1).max()), 'mean_support': float((proba > 0).sum(1).mean()),
        'nodes_per_tree': float(np.mean(nodes)), 'value_bytes': value_bytes,
        'peak_rss_mb': resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('bin')
    ap.add_argument('wks_dir')
    ap.add_argument('out')
    ap.add_argument('--labels', type=int, default=2000)
    ap.add_argument('--trees', type=int, default=15)
    ap.add_argument('--features', type=int, default=30)
    ap.add_argument('--min-split', type=int, default=4)
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--sklearn-side', metavar='SUBSET_DIR', dest='subset')
    args = ap.parse_args()
    if args.subset:
        return sklearn_side(args)

    os.makedirs(args.out, exist_ok=True)
    with h5py.File(os.path.join(args.wks_dir, 'cat0.wks.h5'), 'r') as h:
        n = h['values'].shape[1]
    columns = np.sort(np.random.default_rng(args.seed).choice(n, args.labels, replace=False))
    subset = os.path.join(args.out, f'subset{args.labels}')
    os.makedirs(subset, exist_ok=True)
    for name in TRAIN + [TEST]:
        write_subset(os.path.join(args.wks_dir, name + '.wks.h5'), os.path.join(subset, name + '.wks.h5'), columns)

    # rfcorr: the stages as a user runs them (file I/O included, it is small here).
    forest, pred = os.path.join(args.out, 'forest.h5'), os.path.join(args.out, 'pred.h5')
    sets = ['--set', f'train.num_trees={args.trees}', '--set', f'train.features_per_node={args.features}',
            '--set', f'train.min_samples_split={args.min_split}']
    fit, fit_mb = timed([os.path.join(args.bin, 'rfcorr-train'), '--quiet', '--wks'] +
                        [os.path.join(subset, n + '.wks.h5') for n in TRAIN] + sets + ['--out', forest])
    prd, prd_mb = timed([os.path.join(args.bin, 'rfcorr-predict'), '--quiet', '--forest', forest, '--wks',
                         os.path.join(subset, TEST + '.wks.h5'), '--out', pred])
    with h5py.File(pred, 'r') as h:
        g = h['X']
        X = sp.csr_matrix((g['data'][:], g['indices'][:], g['indptr'][:]), shape=tuple(g.attrs['shape']))
        predict_inside = float(h.attrs['seconds_predict'])
    with h5py.File(forest, 'r') as h:
        train_inside = sum(float(h['trees'][t].attrs['train_seconds']) for t in h['trees'])
    support = np.diff(X.tocsc().indptr)
    ours = {'fit_seconds': fit, 'predict_seconds': prd, 'fit_seconds_trees': train_inside,
            'predict_seconds_inside': predict_inside, 'hit_ratio': float((X.diagonal() > 0).mean()),
            'max_support': int(support.max()), 'mean_support': float(support.mean()),
            'peak_rss_mb': max(fit_mb, prd_mb), 'forest_bytes': os.path.getsize(forest)}

    t = time.time()
    r = subprocess.run(['/usr/bin/time', '-f', '%M', sys.executable, __file__, args.bin, args.wks_dir, args.out,
                        '--labels', str(args.labels), '--trees', str(args.trees), '--features', str(args.features),
                        '--min-split', str(args.min_split), '--sklearn-side', subset],
                       capture_output=True, text=True, check=True)
    theirs = json.loads(r.stdout.strip().splitlines()[-1])
    theirs['process_peak_rss_mb'] = int(r.stderr.strip().splitlines()[-1]) / 1024

    # Extrapolation of scikit-learn's value array (nodes x classes x 8 bytes per tree) to the full problems,
    # from its measured nodes per training sample.
    samples = len(TRAIN) * args.labels
    nodes_per_sample = theirs['nodes_per_tree'] / samples
    full = {}
    for name, m, nv in (('tosca_cats_9x27894', 9, 27894), ('kids_20x59727', 20, 59727)):
        nodes = nodes_per_sample * m * nv
        full[name] = {'nodes_per_tree': nodes, 'value_gb_per_tree': nodes * nv * 8 / 1e9,
                      'value_gb_15_trees': 15 * nodes * nv * 8 / 1e9}
    report = {'labels': args.labels, 'train_samples': samples, 'trees': args.trees, 'rfcorr': ours,
              'sklearn': theirs, 'speedup_fit': theirs['fit_seconds'] / ours['fit_seconds'],
              'speedup_predict': theirs['predict_seconds'] / ours['predict_seconds'],
              'sklearn_full_scale_estimate': full}
    with open(os.path.join(args.out, f'sklearn_compare_{args.labels}.json'), 'w') as f:
        json.dump(report, f, indent=2)
    print(json.dumps(report, indent=2))


if __name__ == '__main__':
    main()

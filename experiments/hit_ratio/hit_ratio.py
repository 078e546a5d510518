#!/usr/bin/python3
"""Paper Fig. 5 (left): hit ratio of the forest against k nearest neighbours in WKS space, per forest size.

Trains one forest on 9 TOSCA cats and predicts the tenth with its first 1..15 trees (tree t depends only on
(seed, t), so these are the forests of 1..15 trees; predict.num_trees selects them). For each forest size:

  hit ratio       fraction of test vertices whose true label (identity: same vertex index) is in the support
                  of their column of X_M
  max support     the largest support size over the test vertices (the paper's x axis)
  kNN hit ratio   the same for the k nearest neighbours in WKS space (Euclidean), k = max support:
                  "ref" = the k nearest vertices of one training shape in the table's rows of the largest k (all
                  eigenpairs, every energy: the standard WKS in the form the forest reads), averaged over the 9
                  training shapes as reference; "aubry" = the same in Aubry's own WKS descriptor (rfcorr-wks with
                  his recipe: 100 energies from log lambda_1 to log lambda_max / 1.02 per shape, variance 6,
                  normalised per energy), the descriptor the paper compares with; "union" = the k nearest samples among all 9
                  training shapes in the table's rows (their labels).

Writes OUT/hit_ratio.csv, OUT/hit_ratio.png (gnuplot) and OUT/summary.md.

usage: hit_ratio.py BIN DATA OUT [--train cat0,...,cat8] [--test cat9] [--trees 15] [--set train.key=value ...]
                   [--wks-set wks.key=value ...]
  BIN   folder of the rfcorr-* executables (build/bin)
  DATA  folder with the TOSCA meshes (DATA/tosca/cat0.off or DATA/cat0.off), or the compressed datasets with
        their unpack script (../shared/data), then unpacked into OUT/data
"""
import argparse
import csv
import os
import subprocess
import sys
import time

import h5py
import numpy as np
import scipy.sparse as sp


def find_meshes(data, out, names):
    for folder in (os.path.join(data, 'tosca'), data):
        if all(os.path.exists(os.path.join(folder, n + '.off')) for n in names):
            return folder
    unpack = os.path.join(data, 'unpack')
    if os.access(unpack, os.X_OK):
        dest = os.path.join(out, 'data')
        subprocess.run([unpack, dest, 'tosca'], check=True)
        return os.path.join(dest, 'tosca')
    sys.exit(f'hit_ratio: no {names[0]}.off under {data} (nor {data}/tosca, nor an unpack script)')


def run(cmd):
    t = time.time()
    subprocess.run(cmd, check=True)
    return time.time() - t


def read_prediction(path):
    with h5py.File(path, 'r') as h:
        g = h['X']
        return sp.csr_matrix((g['data'][:], g['indices'][:], g['indptr'][:]), shape=tuple(g.attrs['shape']))


def standard_wks(path):
    """The table's rows of the largest k (the standard WKS over all energies), vertices x energies."""
    with h5py.File(path, 'r') as h:
        n_e = len(h['energies'])
        n_k = len(h['k_values'])
        return h['values'][(n_k - 1) * n_e:n_k * n_e, :].T.astype(np.float64)


def knn_ranks(reference, queries, kmax, labels=None):
    """For each query, its first kmax neighbours' labels in increasing distance (labels[index] or index)."""
    rn = (reference ** 2).sum(1)
    block = max(1, int(2e7 // len(reference)))  # distance blocks of ~160 MB
    out = np.empty((len(queries), kmax), dtype=np.int64)
    for s in range(0, len(queries), block):
        q = queries[s:s + block]
        d = rn[None, :] - 2 * q @ reference.T  # + |q|^2, the same for a row
        idx = np.argpartition(d, kmax - 1, axis=1)[:, :kmax]
        order = np.argsort(np.take_along_axis(d, idx, 1), axis=1, kind='stable')
        idx = np.take_along_axis(idx, order, 1)
        out[s:s + block] = idx if labels is None else labels[idx]
    return out


def knn_hit(ranked, k):
    truth = np.arange(len(ranked))[:, None]
    return float((ranked[:, :k] == truth).any(1).mean())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('bin')
    ap.add_argument('data')
    ap.add_argument('out')
    ap.add_argument('--train', default=','.join(f'cat{i}' for i in range(9)))
    ap.add_argument('--test', default='cat9')
    ap.add_argument('--trees', type=int, default=15)
    ap.add_argument('--set', action='append', default=[], help='config override for rfcorr-train')
    ap.add_argument('--wks-set', action='append', default=[], help='config override for rfcorr-wks')
    a = ap.parse_args()
    train, test = a.train.split(','), a.test
    os.makedirs(a.out, exist_ok=True)
    work = os.path.join(a.out, 'work')
    os.makedirs(work, exist_ok=True)
    meshes = find_meshes(a.data, a.out, train + [test])
    stage = lambda name: os.path.join(a.bin, 'rfcorr-' + name)

    for name in train + [test]:
        spectrum, wks = (os.path.join(work, f'{name}.{x}.h5') for x in ('spectrum', 'wks'))
        if not os.path.exists(spectrum):
            run([stage('spectrum'), '--quiet', '--mesh', os.path.join(meshes, name + '.off'), '--out', spectrum])
        if not os.path.exists(wks):
            run([stage('wks'), '--quiet', '--spectrum', spectrum, '--out', wks] +
                sum((['--set', x] for x in a.wks_set), []))
        aubry = os.path.join(work, f'{name}.aubry.wks.h5')
        if not os.path.exists(aubry):  # Aubry's own recipe: per-shape energy grid, per-energy normalisation
            run([stage('wks'), '--quiet', '--spectrum', spectrum, '--set', 'wks.log_energy_range=[]',
                 '--set', 'wks.normalisation=per_energy', '--set', 'wks.k_values=[]', '--out', aubry])
    forest = os.path.join(work, 'forest.h5')
    sets = sum((['--set', s] for s in a.set), [])
    train_seconds = run([stage('train'), '--quiet', '--wks'] + [os.path.join(work, n + '.wks.h5') for n in train] +
                        ['--set', f'train.num_trees={a.trees}'] + sets + ['--out', forest])

    rows = []
    for t in range(1, a.trees + 1):
        pred = os.path.join(work, f'{test}.pred{t}.h5')
        run([stage('predict'), '--quiet', '--forest', forest, '--wks', os.path.join(work, test + '.wks.h5'),
             '--set', f'predict.num_trees={t}', '--out', pred])
        X = read_prediction(pred)
        support = np.diff(X.tocsc().indptr)
        hit = float((X.diagonal() > 0).mean())
        rows.append({'trees': t, 'hit_ratio': hit, 'max_support': int(support.max()),
                     'mean_support': float(support.mean())})

    kmax = max(r['max_support'] for r in rows)
    q = standard_wks(os.path.join(work, test + '.wks.h5'))
    refs = [standard_wks(os.path.join(work, n + '.wks.h5')) for n in train]
    per_ref = [knn_ranks(r, q, kmax) for r in refs]
    qa = standard_wks(os.path.join(work, test + '.aubry.wks.h5'))
    per_ref_aubry = [knn_ranks(standard_wks(os.path.join(work, n + '.aubry.wks.h5')), qa, kmax) for n in train]
    union = knn_ranks(np.concatenate(refs), q, kmax, labels=np.tile(np.arange(len(q)), len(refs)))
    for r in rows:
        k = r['max_support']
        r['knn_ref'] = float(np.mean([knn_hit(p, k) for p in per_ref]))
        r['knn_aubry'] = float(np.mean([knn_hit(p, k) for p in per_ref_aubry]))
        r['knn_union'] = knn_hit(union, k)
        r['ratio_ref'] = r['hit_ratio'] / r['knn_ref'] if r['knn_ref'] > 0 else float('inf')
        r['ratio_aubry'] = r['hit_ratio'] / r['knn_aubry'] if r['knn_aubry'] > 0 else float('inf')
        r['ratio_union'] = r['hit_ratio'] / r['knn_union'] if r['knn_union'] > 0 else float('inf')

    csv_path = os.path.join(a.out, 'hit_ratio.csv')
    with open(csv_path, 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f'{v:.4f}' if isinstance(v, float) else v) for k, v in r.items()})

    png = os.path.join(a.out, 'hit_ratio.png')
    data = os.path.join(a.out, 'hit_ratio.dat')
    with open(data, 'w') as f:
        for r in rows:
            f.write(f"{r['trees']} {r['max_support']} {r['hit_ratio']} {r['knn_ref']} {r['knn_aubry']} "
                    f"{r['knn_union']}\n")
    script = f"""set terminal pngcairo size 900,520 noenhanced
set output '{png}'
set title 'Hit ratio, {len(train)} training cats, test {test} (paper Fig. 5 left)'
set xlabel 'trees (max support size)'
set xtics font ',9'
set ylabel 'hit ratio'
set yrange [0:1]
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set key left top
plot '{data}' using 3:xtic(sprintf('%d (%d)', $1, $2)) title 'forest', \\
     '' using 4 title 'WKS kNN, k = max support (one reference, the table)', \\
     '' using 5 title 'WKS kNN (one reference, Aubry WKS)', \\
     '' using 6 title 'WKS kNN, k = max support samples of all training shapes'
"""
    subprocess.run(['gnuplot'], input=script.encode(), check=True)

    last = rows[-1]
    with open(os.path.join(a.out, 'summary.md'), 'w') as f:
        f.write(f"# Hit ratio (paper Fig. 5 left)\n\nTrain: {', '.join(train)}; test: {test}; forest trained in "
                f"{train_seconds:.1f} s ({a.trees} trees{', ' + ' '.join(a.set + a.wks_set) if a.set or a.wks_set else ''}).\n\n")
        f.write('| trees | max support | mean support | forest hit | kNN hit (ref) | kNN hit (Aubry) | '
                'kNN hit (union) | ratio (ref) | ratio (Aubry) |\n')
        f.write('|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n')
        for r in rows:
            f.write(f"| {r['trees']} | {r['max_support']} | {r['mean_support']:.1f} | {r['hit_ratio']:.3f} | "
                    f"{r['knn_ref']:.3f} | {r['knn_aubry']:.3f} | {r['knn_union']:.3f} | {r['ratio_ref']:.2f} | "
                    f"{r['ratio_aubry']:.2f} |\n")
        f.write(f"\nWith {last['trees']} trees: {last['hit_ratio']:.1%} of the vertices hit "
                f"(target >= 45%, paper: about half), {last['ratio_ref']:.2f}x the WKS kNN hit ratio at equal "
                f"support in the table's form, {last['ratio_aubry']:.2f}x in Aubry's (target >= 2x).\n")
    print(open(os.path.join(a.out, 'summary.md')).read())


if __name__ == '__main__':
    main()

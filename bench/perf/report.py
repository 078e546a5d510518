#!/usr/bin/python3
# The timing table of bench/perf/run.sh: reads OUT/times/*.time (wall seconds, peak KB of each stage run) and
# the artifacts' timing attributes, writes OUT/perf.json and OUT/summary.md (the paper's Sec. 4.4 beside).
#   report.py OUT REFERENCE SYM TEST...    (SYM: KIDS sym.txt for the symmetric accuracy, or - for none)
import json
import os
import platform
import sys

import h5py
import numpy as np

out, reference, sym_file, tests = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
maps = os.path.join(out, 'maps')

# The paper (Core i7, 8 GB): 20 training shapes and 10 test shapes of 80K points each.
PAPER = {'tree_seconds': 35 * 60, 'predict_seconds': 4.30, 'regularize_seconds': 22.0,
         'shares': {'fps': 0.05, 'geodesics': 0.85, 'game': 0.05, 'least_squares': 0.05}}


def timing(name):
    wall, kb = open(os.path.join(out, 'times', name + '.time')).read().split()[-2:]
    return {'wall_seconds': float(wall), 'peak_mb': int(kb) / 1024}


def attrs(path, *names):
    with h5py.File(path, 'r') as h:
        return {n: float(h.attrs[n]) for n in names}


def stats(values):
    v = np.asarray(values, dtype=float)
    return {'mean': float(v.mean()), 'min': float(v.min()), 'max': float(v.max())}


def load(path):
    return open(path).read().strip() if os.path.exists(path) else ''


# Training: the forest's per-tree attributes.
with h5py.File(os.path.join(maps, 'forest.h5'), 'r') as h:
    trees = [{k: float(h['trees'][t].attrs[k]) for k in ('train_seconds', 'depth', 'num_samples')}
             for t in sorted(h['trees'], key=int)]
    training = json.loads(h.attrs['training_shapes'])
train = {'trees': len(trees), 'shapes': len(training), 'samples': int(trees[0]['num_samples']),
         'tree_seconds': stats([t['train_seconds'] for t in trees]),
         'depth': stats([t['depth'] for t in trees]), 'stage': timing('train'),
         'forest_mb': os.path.getsize(os.path.join(maps, 'forest.h5')) / 1e6}

with h5py.File(os.path.join(out, 'tables', reference + '.spectrum.h5'), 'r') as h:
    VR = h['mesh/vertices'][:]  # unit area: Euclidean distances are already divided by sqrt(area)
# KIDS sym.txt: one line of 1-based indices (as floats), the left/right mirror of each vertex.
sym = np.loadtxt(sym_file).astype(int).ravel() - 1 if sym_file != '-' else None


def euclidean_error(path, dataset):
    """Plain Euclidean distance on the unit-area reference from f(m) to the truth (identity: KIDS shares one
    connectivity); a lower bound of the geodesic error the pipeline's evaluation reports."""
    with h5py.File(path, 'r') as h:
        f = h[dataset][:]
    truth = np.arange(len(f))
    e = np.linalg.norm(VR[f] - VR[truth], axis=1)
    result = {'mean': float(e.mean()), 'within_005': float((e <= 0.05).mean())}
    if sym is not None:
        es = np.minimum(e, np.linalg.norm(VR[f] - VR[sym[truth]], axis=1))
        result.update({'mean_sym': float(es.mean()), 'within_005_sym': float((es <= 0.05).mean())})
    return result


per_shape = []
for s in tests:
    m = os.path.join(maps, s)
    row = {'shape': s}
    for stage in ('predict', 'fps', 'gtmatch', 'fmap', 'refine'):
        row[stage] = timing(s + '.' + stage)
    row['predict'].update(attrs(m + '.pred.h5', 'seconds_predict'))
    row['gtmatch'].update(attrs(m + '.matches.h5', 'seconds_solver_setup', 'seconds_distances', 'seconds_game',
                                'seconds_total'))
    row['fmap'].update(attrs(m + '.fmap.h5', 'seconds_solver_setup', 'seconds_distance_maps', 'seconds_solve',
                             'seconds_conversion', 'seconds_total'))
    row['refine'].update(attrs(m + '.zoomout.h5', 'seconds_total'))
    with h5py.File(m + '.pred.h5', 'r') as h:
        row['vertices'] = int(h['label'].shape[0])
    g, f = row['gtmatch'], row['fmap']
    walls = row['fps']['wall_seconds'] + g['wall_seconds'] + f['wall_seconds']
    parts = {
        'fps': row['fps']['wall_seconds'],
        'geodesics': g['seconds_solver_setup'] + g['seconds_distances'] + f['seconds_solver_setup'] +
                     f['seconds_distance_maps'],
        'game': g['seconds_game'],
        'least_squares': f['seconds_solve'],
        'point_maps': f['seconds_conversion'],
    }
    parts['other'] = walls - sum(parts.values())
    row['regularize'] = {'wall_seconds': walls, 'parts': parts,
                         'peak_mb': max(row[k]['peak_mb'] for k in ('fps', 'gtmatch', 'fmap'))}
    row['accuracy_euclidean'] = {'forest': euclidean_error(m + '.fmap.h5', 'map_forest'),
                                 'regularized': euclidean_error(m + '.fmap.h5', 'map'),
                                 'zoomout': euclidean_error(m + '.zoomout.h5', 'map')}
    per_shape.append(row)


def over(fn):
    return stats([fn(r) for r in per_shape])


reg_total = over(lambda r: r['regularize']['wall_seconds'])
shares = {k: over(lambda r, k=k: r['regularize']['parts'][k])['mean'] / reg_total['mean']
          for k in per_shape[0]['regularize']['parts']}
report = {
    'machine': {'cores': os.cpu_count(), 'cpu': platform.processor() or platform.machine(),
                'load_before': load(os.path.join(out, 'load_before.txt')),
                'load_after': load(os.path.join(out, 'load_after.txt'))},
    'config': 'configs/default.json (the stages\' defaults)',
    'spectrum': timing('spectrum'), 'wks': timing('wks'),
    'train': train,
    'predict': {'seconds_predict': over(lambda r: r['predict']['seconds_predict']),
                'stage_wall_seconds': over(lambda r: r['predict']['wall_seconds']),
                'peak_mb': max(r['predict']['peak_mb'] for r in per_shape)},
    'regularize': {'wall_seconds': reg_total,
                   'parts_seconds': {k: over(lambda r, k=k: r['regularize']['parts'][k])
                                     for k in per_shape[0]['regularize']['parts']},
                   'shares': shares,
                   'peak_mb': {k: max(r[k]['peak_mb'] for r in per_shape) for k in ('fps', 'gtmatch', 'fmap')}},
    'refine': {'wall_seconds': over(lambda r: r['refine']['wall_seconds']),
               'seconds_total': over(lambda r: r['refine']['seconds_total']),
               'peak_mb': max(r['refine']['peak_mb'] for r in per_shape)},
    'paper': PAPER,
    'per_shape': per_shape,
}
json.dump(report, open(os.path.join(out, 'perf.json'), 'w'), indent=2)


def s_(x):
    if x < 0.1:
        return f'{1000 * x:.1f} ms'
    return f'{x:.2f} s' if x < 10 else f'{x:.1f} s' if x < 100 else f'{x:.0f} s'


def rng(st):
    return f"{s_(st['mean'])} ({s_(st['min'])} - {s_(st['max'])})"


def mb(x):
    return f'{x / 1024:.2f} GB' if x >= 1024 else f'{x:.0f} MB'


n = per_shape[0]['vertices']
rp = report['regularize']
md = [
    '# Performance (paper Sec. 4.4) on KIDS',
    '',
    f"{train['trees']} trees trained on {train['shapes']} KIDS shapes ({train['samples']:,} samples, "
    f"{n:,} vertices each), {len(tests)} shapes predicted and regularised against {reference} "
    f"(`bench/perf/run.sh`, default config: heat-method geodesics, 50 farthest point samples). "
    f"{report['machine']['cores']} cores; load before: `{report['machine']['load_before']}`, after: "
    f"`{report['machine']['load_after']}`. Times are mean (min - max) over the trees or the shapes; memory is "
    'the largest peak RSS of the stage runs.',
    '',
    '| step | rfcorr | peak memory | paper (Core i7, 8 GB; 80K points) |',
    '|---|---|---:|---|',
    f"| training, per tree | {rng(train['tree_seconds'])}; the stage {s_(train['stage']['wall_seconds'])} for "
    f"{train['trees']} trees | {mb(train['stage']['peak_mb'])} | ~35 min |",
    f"| prediction, per shape ({train['trees']} trees) | {rng(report['predict']['seconds_predict'])}; the stage "
    f"{rng(report['predict']['stage_wall_seconds'])} | {mb(report['predict']['peak_mb'])} | 4.30 s |",
    f"| regularisation, per shape (fps + gtmatch + fmap) | {rng(rp['wall_seconds'])} | "
    + ' / '.join(f"{k} {mb(v)}" for k, v in rp['peak_mb'].items()) + ' | 22 s |',
]
labels = [('fps', 'farthest point sampling (the fps stage\'s wall)', '5%'),
          ('geodesics', 'geodesics: solver set-up and distances (gtmatch + fmap)', '85% (exact geodesics)'),
          ('game', 'metric distortion: the game (Eq. 10)', '5%'),
          ('least_squares', 'least squares (Eq. 16)', '5%'),
          ('point_maps', 'point maps from the functional maps', '-'),
          ('other', 'other: reading artifacts, candidates, process start', '-')]
for key, text, paper in labels:
    st = rp['parts_seconds'][key]
    md.append(f"| - {text} | {s_(st['mean'])} ({100 * shares[key]:.1f}%) | | {paper} |")
md += [
    f"| ZoomOut refinement, per shape (not in the paper) | {rng(report['refine']['wall_seconds'])} | "
    f"{mb(report['refine']['peak_mb'])} | - |",
    f"| spectrum (100 eigenpairs) / WKS table, one shape (not in the paper's table) | "
    f"{s_(report['spectrum']['wall_seconds'])} / {s_(report['wks']['wall_seconds'])} | "
    f"{mb(report['spectrum']['peak_mb'])} / {mb(report['wks']['peak_mb'])} | - |",
    '',
    'Breakdown from the artifacts: gtmatch `seconds_solver_setup`, `seconds_distances`, `seconds_game`; fmap '
    '`seconds_solver_setup`, `seconds_distance_maps`, `seconds_solve`, `seconds_conversion`; "other" is the three '
    'stage walls minus these. Per shape (seconds, stage walls; accuracy: fraction of vertices whose image lies '
    'within 0.05 of the truth in Euclidean distance on the unit-area reference, a lower bound of the geodesic '
    'error; plain, and symmetric where a match to the mirror of the truth counts as correct, as the paper '
    'counts):',
    '',
    '| shape | predict | fps | gtmatch | fmap | regularisation | refine | within 0.05, plain: forest / regularised / '
    'ZoomOut | symmetric: forest / regularised / ZoomOut |',
    '|---|---:|---:|---:|---:|---:|---:|---|---|',
]
for r in per_shape:
    a = r['accuracy_euclidean']
    def acc(key):
        return ' / '.join(f"{100 * a[m][key]:.1f}%" for m in ('forest', 'regularized', 'zoomout')) if key in a['forest'] else '-'
    md.append(f"| {r['shape']} | {r['predict']['wall_seconds']:.1f} | {r['fps']['wall_seconds']:.1f} | "
              f"{r['gtmatch']['wall_seconds']:.1f} | {r['fmap']['wall_seconds']:.1f} | "
              f"{r['regularize']['wall_seconds']:.1f} | {r['refine']['wall_seconds']:.1f} | "
              f"{acc('within_005')} | {acc('within_005_sym')} |")
md.append('')
open(os.path.join(out, 'summary.md'), 'w').write('\n'.join(md))

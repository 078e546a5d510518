#!/usr/bin/python3
"""Stand-in WKS tables for the forest benchmarks, until the spectrum and WKS stages exist.

Self-contained (numpy/scipy): cotangent Laplacian with lumped barycentric mass on the unit-area mesh,
k = 100 eigenpairs by shift-invert (the pyFM call), and the table p(x; e, k) of paper Eq. 5 on a grid of
k values x energies. The energy grid (Aubry's recipe, REFERENCE.md Sec. 2) is computed from the FIRST mesh
given and shared by all, so that row f means the same (e, k) on every shape, as the forest requires.
Weights are f_e(lambda)^2 = exp(-(log e - log lambda)^2 / sigma^2) (the square of Eq. 4's f_e).

usage: wks_tables.py [--per-shape-grid] OUT_DIR MESH.off [MESH.off ...]
  --per-shape-grid: each shape gets the grid of its own eigenvalues (Aubry's recipe per shape); the tables then
  record the first shape's energies so that the forest accepts them (row f = energy index ie relative to each
  shape's own spectrum).   (writes OUT_DIR/<stem>.h5: values, energies, k_values, sigma)
"""
import os
import sys
import time

import h5py
import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh

NUM_EIGS = 100
NUM_ENERGIES = 100
WKS_VARIANCE = 6.0
K_VALUES = np.array([10, 20, 30, 40, 50, 60, 70, 80, 90, 99], dtype=np.int32)


def read_off(path):
    with open(path) as f:
        tokens = [t for line in f for t in line.split('#')[0].split()]
    pos = 1 if tokens[0].upper() == 'OFF' else 0
    if tokens[0].upper().startswith('OFF') and len(tokens[0]) > 3:
        pos = 1
    nv, nf = int(tokens[pos]), int(tokens[pos + 1])
    pos += 3
    v = np.array(tokens[pos:pos + 3 * nv], dtype=np.float64).reshape(nv, 3)
    pos += 3 * nv
    faces = []
    for _ in range(nf):
        n = int(tokens[pos])
        idx = [int(t) for t in tokens[pos + 1:pos + 1 + n]]
        for j in range(1, n - 1):
            faces.append((idx[0], idx[j], idx[j + 1]))
        pos += 1 + n
    return v, np.array(faces, dtype=np.int64)


def laplacian(v, f):
    """Cotangent stiffness W (PSD) and lumped barycentric mass (diagonal)."""
    n = len(v)
    w_rows, w_cols, w_vals = [], [], []
    area = 0.5 * np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1)
    for a in range(3):
        i, j, k = f[:, a], f[:, (a + 1) % 3], f[:, (a + 2) % 3]
        e1, e2 = v[j] - v[i], v[k] - v[i]
        cross = np.linalg.norm(np.cross(e1, e2), axis=1)
        cot = np.einsum('ij,ij->i', e1, e2) / np.maximum(cross, 1e-30)  # angle at i, opposite edge jk
        w_rows += [j, k]
        w_cols += [k, j]
        w_vals += [-0.5 * cot, -0.5 * cot]
    W = sp.csr_matrix((np.concatenate(w_vals), (np.concatenate(w_rows), np.concatenate(w_cols))), shape=(n, n))
    W = W - sp.diags(np.asarray(W.sum(axis=1)).ravel())
    mass = np.zeros(n)
    for a in range(3):
        np.add.at(mass, f[:, a], area / 3.0)
    return W, mass


def spectrum(path):
    v, f = read_off(path)
    _, mass = laplacian(v, f)
    v = v / np.sqrt(mass.sum())  # unit area
    W, mass = laplacian(v, f)
    evals, evecs = eigsh(W, k=NUM_EIGS, M=sp.diags(mass), sigma=-0.01, which='LM')
    order = np.argsort(evals)
    return evals[order], evecs[:, order]


def energy_grid(evals):
    log_e = np.log(np.maximum(evals[1:], 1e-6))
    energies = np.linspace(log_e[0], log_e[-1] / 1.02, NUM_ENERGIES)
    sigma = WKS_VARIANCE * (energies[1] - energies[0])
    return np.exp(energies), sigma


def wks_table(evals, evecs, energies, sigma):
    lam = np.maximum(evals[1:], 1e-12)
    phi2 = evecs[:, 1:] ** 2
    weights = np.exp(-((np.log(energies)[None, :] - np.log(lam)[:, None]) ** 2) / sigma ** 2)  # (eig, energy)
    rows = []
    for k in K_VALUES:
        p = phi2[:, :k] @ weights[:k, :]                      # (n, energies)
        p /= np.maximum(weights[:k, :].sum(axis=0), 1e-300)[None, :]
        rows.append(p.T)                                      # (energies, n)
    return np.concatenate(rows, axis=0).astype(np.float32)    # row ik * n_e + ie


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    args = sys.argv[1:]
    per_shape = args[0] == '--per-shape-grid'
    if per_shape:
        args = args[1:]
    out_dir, meshes = args[0], args[1:]
    os.makedirs(out_dir, exist_ok=True)
    energies = sigma = None
    for path in meshes:
        t0 = time.time()
        evals, evecs = spectrum(path)
        if energies is None:
            energies, sigma = energy_grid(evals)
        own_energies, own_sigma = energy_grid(evals) if per_shape else (energies, sigma)
        table = wks_table(evals, evecs, own_energies, own_sigma)
        stem = os.path.splitext(os.path.basename(path))[0]
        with h5py.File(os.path.join(out_dir, stem + '.h5'), 'w') as h:
            h['values'] = table
            h['energies'] = energies
            h['k_values'] = K_VALUES
            h['eigenvalues'] = evals
            h.attrs['sigma'] = sigma
            h.attrs['source'] = path
        print(f'{stem}: {table.shape[1]} vertices, {table.shape[0]} features, {time.time() - t0:.1f} s',
              file=sys.stderr)


if __name__ == '__main__':
    main()

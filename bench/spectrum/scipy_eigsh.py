#!/usr/bin/python3
"""The peer: scipy's eigsh(W, k, M=A, sigma, which='LM') (the call pyFM makes) on the operators rfcorr-spectrum
exported with --operators, so that both solve the identical problem.

usage: scipy_eigsh.py OPERATORS.h5 SPECTRUM.h5 [--k 100] [--sigma -0.01]
Prints the eigsh time and the agreement of its eigenvalues with SPECTRUM.h5's, one 'key: value' per line.
"""
import argparse
import time

import h5py
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("operators")
    ap.add_argument("spectrum")
    ap.add_argument("--k", type=int, default=100)
    ap.add_argument("--sigma", type=float, default=-0.01)
    args = ap.parse_args()
    with h5py.File(args.operators, "r") as f:
        g = f["stiffness"]
        n = int(g.attrs["shape"][0])
        W = sp.csr_matrix((g["data"][()], g["indices"][()], g["indptr"][()]), shape=(n, n))
        a = f["mass"][()]
    A = sp.diags(a).tocsr()
    t, c = time.perf_counter(), time.process_time()
    values, vectors = sla.eigsh(W, k=args.k, M=A, sigma=args.sigma, which="LM")
    seconds, cpu = time.perf_counter() - t, time.process_time() - c
    order = np.argsort(values)
    values, vectors = values[order], vectors[:, order]
    with h5py.File(args.spectrum, "r") as f:
        ours = f["eigenvalues"][()]
    rel = np.abs(values[1:] - ours[1:]) / np.abs(values[1:])
    print("scipy_seconds: %.3f" % seconds)
    print("scipy_cpu_seconds: %.3f" % cpu)
    print("vertices: %d" % n)
    print("max_relative_difference: %.3e" % rel.max())
    print("lambda0_scipy: %.3e" % values[0])
    print("lambda0_ours: %.3e" % ours[0])
    orth = vectors.T @ (a[:, None] * vectors) - np.eye(args.k)
    print("scipy_orthonormality_error: %.3e" % np.abs(orth).max())


if __name__ == "__main__":
    main()

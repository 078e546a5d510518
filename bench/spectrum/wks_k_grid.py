#!/usr/bin/python3
"""How much of the WKS family p(x; e, k), k = 1..K-1, a grid of k values keeps (the measurement behind the
default wks.k_values; bench/spectrum/README.md).

For every k not in the grid and every energy e <= lambda_k of Aubry's grid, the feature the forest cannot
draw, p(.; e, k), is compared with the closest feature it can, p(.; e, k') over the grid values k' with
lambda_k' >= e; the error is the A-weighted L2 distance relative to the feature's own variation around its
mean of 1:
    err(e, k) = min_k' ||p_k - p_k'||_A / ||p_k - 1||_A.
Energies above lambda_k are left out: there the filter is past the last eigenvalue and p(.; e, k) tends to
phi_k^2 alone, one eigenfunction, which differs for every k whatever the grid (and is not a stable feature
across shapes). Prints, per candidate grid, the table size per vertex, the mean, the 95th percentile and the
fraction of (e, k) with err > 0.1.

usage: wks_k_grid.py SPECTRUM.h5 [SPECTRUM.h5 ...]
"""
import sys

import h5py
import numpy as np

N_ENERGIES, VARIANCE = 100, 6.0


def family(evals, evecs, c):
    """p[k] (#V x N_ENERGIES) for k = c..K-1, Aubry's energy grid, weights exp(-(log e - log l)^2 / (2 s^2))."""
    log_l = np.log(np.maximum(evals, 1e-6))
    log_e = np.linspace(log_l[c], log_l[-1] / 1.02, N_ENERGIES)
    family.log_e = log_e
    sigma = VARIANCE * (log_e[1] - log_e[0])
    w = np.exp(-((log_e[None, :] - log_l[:, None]) ** 2) / (2 * sigma**2))  # K x E
    sq = evecs**2
    s = np.zeros((evecs.shape[0], N_ENERGIES))
    total = np.zeros(N_ENERGIES)
    out = {}
    for k in range(c, len(evals)):
        s += sq[:, k : k + 1] * w[k][None, :]
        total += w[k]
        out[k] = s / total
    return out


def grids(K):
    kmax = K - 1
    yield "all %d" % kmax, list(range(1, K))
    for start in (1, 5):
        for n in (4, 6, 8, 10, 12, 16):
            g = sorted(set(int(round(x)) for x in np.geomspace(start, kmax, n)))
            yield "%d log from %d" % (len(g), start), g
    yield "10 linear", sorted(set(int(round(x)) for x in np.linspace(10, kmax, 10)))


def main():
    for path in sys.argv[1:]:
        with h5py.File(path, "r") as f:
            evals = f["eigenvalues"][()]
            evecs = f["eigenvectors"][()].astype(np.float64)
            mass = f["mass"][()]
            c = int(f.attrs["num_components"])
        K = len(evals)
        p = family(evals, evecs, c)
        print("%s: %d vertices, K = %d" % (path, evecs.shape[0], K))
        log_l = np.log(np.maximum(evals, 1e-6))
        log_e = family.log_e
        print("  %-16s %-50s %9s %7s %7s %7s" % ("grid", "k values", "floats/v", "mean", "p95", ">0.1"))
        for name, g in grids(K):
            g = [k for k in g if k >= c]
            errs = []
            for k in range(c, K):
                if k in g:
                    continue
                usable = log_e <= log_l[k]
                v = np.sqrt((mass[:, None] * (p[k] - 1) ** 2).sum(0))
                best = np.full(N_ENERGIES, np.inf)
                for kk in g:
                    d = np.sqrt((mass[:, None] * (p[k] - p[kk]) ** 2).sum(0)) / v
                    d[log_e > log_l[kk]] = np.inf
                    best = np.minimum(best, d)
                errs.append(best[usable])
            e = np.concatenate(errs) if errs else np.zeros(1)
            ks = ",".join(str(k) for k in g) if len(g) <= 16 else "1..%d" % g[-1]
            print("  %-16s %-50s %9d %7.3f %7.3f %7.3f" % (name, ks, len(g) * N_ENERGIES, e.mean(),
                                                           np.percentile(e, 95), (e > 0.1).mean()))


if __name__ == "__main__":
    main()

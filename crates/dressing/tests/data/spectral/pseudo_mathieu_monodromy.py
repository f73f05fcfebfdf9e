#!/usr/bin/env python3
"""Reference monodromies of the pseudo-Mathieu potential (A) at 40 significant digits.

With phi = R(x) psi the equation -psi'' + U psi = lambda psi becomes the constant-coefficient
system (mat); hence M(lambda) = G(pi) exp(pi K) G(0)^{-1} (see PseudoMathieu::monodromy_closed_form
in crates/dressing/src/spectral/potential.rs). Here everything is evaluated in mpmath with 40
digits, so the rounded entries and multipliers are correct to the last bit of a double; the
multipliers are -exp(pi kappa) for the eigenvalues kappa of K (G(pi) = -G(0)).

The lambda points: COUNT points in [LO, HI] at the golden offset (k + 0.618...)/COUNT, which
keeps them off band edges and closed gaps; the same points as bench/monodromy_peers.py.

Usage: python3 pseudo_mathieu_monodromy.py  (writes pseudo_mathieu_monodromy.json beside it)
"""
import json
import os

import mpmath as mp

mp.mp.dps = 40
GOLDEN = 0.6180339887498948
SETS = [(3.0, -3.0, 30.0, 100), (1.0, -1.0, 20.0, 40), (2.0, 1e6 + 500.0, 1e6 + 502.0, 5)]


def kmat(a, lam):
    k = mp.zeros(4, 4)
    k[0, 2] = k[1, 3] = 1
    k[2, 0] = a - (lam - 1)
    k[3, 1] = -a - (lam - 1)
    k[2, 3] = 2
    k[3, 2] = -2
    return k


def gmat(x):
    s, c = mp.sin(x), mp.cos(x)
    g = mp.zeros(4, 4)
    rt = [[c, -s], [s, c]]
    drt = [[-s, -c], [c, -s]]
    for i in range(2):
        for j in range(2):
            g[i, j] = rt[i][j]
            g[2 + i, j] = drt[i][j]
            g[2 + i, 2 + j] = rt[i][j]
    return g


def main():
    out = []
    for a, lo, hi, count in SETS:
        for k in range(count):
            lam_f = lo + (hi - lo) * (k + GOLDEN) / count  # the double the programs use
            lam = mp.mpf(lam_f)
            kk = kmat(mp.mpf(a), lam)
            m = gmat(mp.pi) * mp.expm(mp.pi * kk) * mp.inverse(gmat(0))
            ev, _ = mp.eig(kk)
            taus = [-mp.exp(mp.pi * e) for e in ev]
            out.append({
                "a": a,
                "lambda": lam_f,
                "matrix": [[float(m[i, j]) for j in range(4)] for i in range(4)],
                "multipliers": [[float(mp.re(t)), float(mp.im(t))] for t in taus],
            })
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "pseudo_mathieu_monodromy.json")
    with open(path, "w") as f:
        f.write('{"source": "pseudo_mathieu_monodromy.py (mpmath, 40 digits)",\n"points": [\n')
        f.write(",\n".join(json.dumps(p) for p in out))
        f.write("\n]}\n")


if __name__ == "__main__":
    main()

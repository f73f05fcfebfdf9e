#!/usr/bin/env python3
"""Monodromy throughput for the 2x2 pseudo-Mathieu potential (A), A = 3, over one period pi,
at the same lambda points, side by side in one run:

- dressing (Magnus 4 and 6 with precomputed lambda-polynomial exponents; the Rust example
  crates/dressing/examples/monodromy_throughput.rs),
- pyslise (PyPI; Matslise 3's matrix propagator `Pyscs`),
- SciPy solve_ivp(method="DOP853", rtol=1e-12) on the 16 real equations Psi' = A Psi.

Every method is scored against the closed-form monodromy of (A) (phi = R psi turns (A) into the
constant-coefficient system (mat)). Errors: the largest relative matrix error and the largest
multiplier error (relative to max(1, |tau|)) over the lambda points, which avoid band edges
and closed gaps (there multipliers collide and are ill-conditioned for every method).

Usage: python3 bench/monodromy_peers.py   (installs numpy, scipy and pyslise if missing)
"""
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def ensure(mods):
    missing = []
    for mod, pkg in mods:
        try:
            __import__(mod)
        except ImportError:
            missing.append(pkg)
    if missing:
        subprocess.check_call([sys.executable, "-m", "pip", "install", "--quiet", *missing])


ensure([("numpy", "numpy"), ("scipy", "scipy"), ("pyslise", "pyslise")])
import numpy as np  # noqa: E402
import pyslise  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402
from scipy.linalg import expm  # noqa: E402

A = 3.0
LO, HI, COUNT = -3.0, 30.0, 100
GOLDEN = 0.6180339887498948
LAMBDAS = [LO + (HI - LO) * (k + GOLDEN) / COUNT for k in range(COUNT)]


def U(x):
    c, s = np.cos(2 * x), np.sin(2 * x)
    return A * np.array([[c, s], [s, -c]])


def exact(lam):
    k = np.zeros((4, 4))
    k[0, 2] = k[1, 3] = 1.0
    k[2, 0] = A - (lam - 1.0)
    k[3, 1] = -A - (lam - 1.0)
    k[2, 3] = 2.0
    k[3, 2] = -2.0

    def g(x):
        s, c = np.sin(x), np.cos(x)
        rt = np.array([[c, -s], [s, c]])
        drt = np.array([[-s, -c], [c, -s]])
        out = np.zeros((4, 4))
        out[:2, :2] = rt
        out[2:, :2] = drt
        out[2:, 2:] = rt
        return out

    return g(np.pi) @ expm(np.pi * k) @ np.linalg.inv(g(0.0))


EXACT = [exact(l) for l in LAMBDAS]


def errors(mats):
    me = max(np.linalg.norm(m - e) / np.linalg.norm(e) for m, e in zip(mats, EXACT))
    te = 0.0
    for m, e in zip(mats, EXACT):
        a = np.linalg.eigvals(m)
        b = np.linalg.eigvals(e)
        te = max(te, max(min(abs(x - y) / max(1.0, abs(y)) for y in b) for x in a))
    return me, te


def run_pyslise(tol):
    t0 = time.perf_counter()
    p = pyslise.Pyscs(U, 2, 0.0, np.pi, tolerance=tol)
    setup = time.perf_counter() - t0
    z, i2 = np.zeros((2, 2)), np.eye(2)
    mats = []
    t0 = time.perf_counter()
    for lam in LAMBDAS:
        (y1, dy1), _ = p.propagate(lam, (i2, z), 0.0, np.pi)
        (y2, dy2), _ = p.propagate(lam, (z, i2), 0.0, np.pi)
        m = np.zeros((4, 4))
        m[:2, :2], m[2:, :2] = y1, dy1
        m[:2, 2:], m[2:, 2:] = y2, dy2
        mats.append(m)
    per = (time.perf_counter() - t0) / len(LAMBDAS)
    return per, setup, errors(mats)


def run_scipy(rtol):
    mats = []
    t0 = time.perf_counter()
    for lam in LAMBDAS:
        def rhs(x, y):
            m = y.reshape(4, 4)
            a = np.zeros((4, 4))
            a[:2, 2:] = np.eye(2)
            a[2:, :2] = U(x) - lam * np.eye(2)
            return (a @ m).ravel()

        sol = solve_ivp(rhs, (0.0, np.pi), np.eye(4).ravel(), method="DOP853", rtol=rtol, atol=rtol * 1e-2)
        mats.append(sol.y[:, -1].reshape(4, 4))
    per = (time.perf_counter() - t0) / len(LAMBDAS)
    return per, errors(mats)


def main():
    out = subprocess.check_output(
        ["cargo", "run", "--release", "-q", "-p", "dressing", "--example", "monodromy_throughput",
         "--", str(A), str(LO), str(HI), str(COUNT)], cwd=ROOT)
    ours = [json.loads(l) for l in out.decode().splitlines() if l.startswith("{")]
    rows = []
    for r in ours:
        rows.append((r["method"] + f", {r['steps']} steps", r["us_per_lambda"] * 1e-6,
                     r["max_matrix_error"], r["max_multiplier_error"]))
    for tol in [1e-10, 1e-12, 1e-14]:
        per, setup, (me, te) = run_pyslise(tol)
        rows.append((f"pyslise Pyscs, tolerance {tol:g} (setup {setup * 1e3:.1f} ms)", per, me, te))
    per, (me, te) = run_scipy(1e-12)
    rows.append(("SciPy DOP853, rtol 1e-12", per, me, te))
    print(f"pseudo-Mathieu (A), A = {A:g}, {COUNT} lambda in [{LO:g}, {HI:g}], one core")
    print()
    print("| method | time per λ | λ per second | max matrix error | max multiplier error |")
    print("|---|---|---|---|---|")
    for name, per, me, te in rows:
        print(f"| {name} | {per * 1e6:.1f} µs | {1 / per:.0f} | {me:.1e} | {te:.1e} |")
    # ratios at equal or better error (multiplier error <= 1e-12)
    def best(pred):
        c = [r for r in rows if pred(r[0]) and r[3] <= 1e-12]
        return min(c, key=lambda r: r[1]) if c else None
    ours_b = best(lambda n: n.startswith("dressing"))
    py_b = best(lambda n: n.startswith("pyslise"))
    sp = [r for r in rows if r[0].startswith("SciPy")][0]
    print()
    if ours_b and py_b:
        print(f"at multiplier error <= 1e-12: dressing {1 / ours_b[1]:.0f} λ/s ({ours_b[0]}), "
              f"pyslise {1 / py_b[1]:.0f} λ/s ({py_b[0]}): ratio {py_b[1] / ours_b[1]:.2f}")
    if ours_b:
        print(f"SciPy DOP853 rtol 1e-12: {1 / sp[1]:.0f} λ/s (error {sp[3]:.1e}): ratio {sp[1] / ours_b[1]:.1f}")


if __name__ == "__main__":
    main()

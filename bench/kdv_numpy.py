#!/usr/bin/env python3
"""Side-by-side benchmark: one ETDRK4 step of the matrix KdV flow t2,
U_t = U_xxx - 3(U U_x + U_x U), in U-form with 2/3 dealiasing, by `dressing::kdv::KdvSolver`
(the Rust bench `cargo bench -p dressing --bench kdv`) and by the same scheme in NumPy:
Cox-Matthews ETDRK4, the phi-functions as means over 32 points on the unit circle around
h*L (Kassam-Trefethen), L = (i kappa)^3 on every entry, the nonlinear part
N(U) = 2 i kappa FFT(-6 (U/2)^2) with the modes |m| > n/3 zeroed, vectorised over the d^2
entries on arrays of shape (d, d, n).

First checks that both give the same coefficients after 10 steps, then times both,
interleaved (rounds of all cases in Rust, then all in NumPy), keeping the minimum per step
over the rounds. Prints a Markdown table for BENCHMARKS.md.

Usage: python3 bench/kdv_numpy.py [--rounds 5] [--cases 2x256,3x256]
Installs numpy from PyPI if it is missing.
"""
import argparse
import json
import os
import subprocess
import time

from _common import ROOT, ensure  # noqa: E402

ensure(["numpy"])
import numpy as np  # noqa: E402

H = 1e-4  # the fixed step of the Rust bench
CONTOUR_POINTS = 32
CASES = [(d, n) for d in (2, 3) for n in (128, 256, 512)]


def u0(d, x):
    """The initial U on the grid x, shape (d, d, n): the same formulas as benches/kdv.rs."""
    c, s = np.cos, np.sin
    e = {
        (0, 0): 0.8 * c(x) + 0.3 * c(2 * x),
        (0, 1): 0.4 * s(x),
        (1, 1): -0.6 * c(x) + 0.2 * s(2 * x),
        (0, 2): 0.2 * c(x),
        (1, 2): 0.3 * s(2 * x),
        (2, 2): 0.5 * c(x) - 0.1 * c(3 * x),
    }
    u = np.empty((d, d, x.size), dtype=complex)
    for i in range(d):
        for j in range(d):
            u[i, j] = e[(min(i, j), max(i, j))]
    return u


class Etdrk4:
    """ETDRK4 for t2 on n points of period 2*pi, d x d entries."""

    def __init__(self, d, n, h):
        self.d, self.n = d, n
        m = np.fft.fftfreq(n, 1.0 / n)
        m[n // 2] = 0.0  # the Nyquist mode gets kappa = 0, as in dressing::kdv::Grid
        kappa = m  # 2*pi*m/T with T = 2*pi
        lin = (1j * kappa) ** 3
        r = np.exp(2j * np.pi * (np.arange(CONTOUR_POINTS) + 0.5) / CONTOUR_POINTS)
        w = h * lin[:, None] + r[None, :]
        ew = np.exp(w)
        w3 = w ** 3
        self.e = np.exp(h * lin)
        self.e2 = np.exp(h * lin / 2)
        self.q = h * np.mean((np.exp(w / 2) - 1) / w, axis=1)
        self.f1 = h * np.mean((-4 - w + ew * (4 - 3 * w + w * w)) / w3, axis=1)
        self.f2 = 2 * h * np.mean((2 + w + ew * (w - 2)) / w3, axis=1)
        self.f3 = h * np.mean((-4 - 3 * w - w * w + ew * (4 - w)) / w3, axis=1)
        # 2 i kappa on the modes |m| <= n/3, 0 beyond (derivative, factor 2, dealiasing)
        keep = np.abs(np.fft.fftfreq(n, 1.0 / n)) <= n // 3
        self.dx2 = np.where(keep, 2j * kappa, 0.0)

    def nonlinear(self, v):
        w = 0.5 * np.fft.ifft(v, norm="forward")  # U/2 at the grid points
        # the pointwise matrix square, summed over the inner index (d terms of shape (d, d, n))
        p = w[:, 0, None, :] * w[None, 0, :, :]
        for k in range(1, self.d):
            p += w[:, k, None, :] * w[None, k, :, :]
        return self.dx2 * np.fft.fft(-6.0 * p, norm="forward")

    def step(self, v):
        nv = self.nonlinear(v)
        a = self.e2 * v + self.q * nv
        na = self.nonlinear(a)
        b = self.e2 * v + self.q * na
        nb = self.nonlinear(b)
        c = self.e2 * a + self.q * (2 * nb - nv)
        nc = self.nonlinear(c)
        return self.e * v + self.f1 * nv + self.f2 * (na + nb) + self.f3 * nc


class Etdrk4Real(Etdrk4):
    """The same scheme on the half spectra of a real U (np.fft.rfft / irfft): the modes
    0..n/2 of each entry, which is all a real field needs."""

    def __init__(self, d, n, h):
        super().__init__(d, n, h)
        m = n // 2 + 1
        for name in ("e", "e2", "q", "f1", "f2", "f3", "dx2"):
            setattr(self, name, getattr(self, name)[:m].copy())
        self.dx2[-1] = 0.0  # the Nyquist mode: kappa = 0 and beyond n/3

    def nonlinear(self, v):
        w = 0.5 * np.fft.irfft(v, n=self.n, norm="forward")
        p = w[:, 0, None, :] * w[None, 0, :, :]
        for k in range(1, self.d):
            p += w[:, k, None, :] * w[None, k, :, :]
        return self.dx2 * np.fft.rfft(-6.0 * p, norm="forward")


def initial(d, n):
    x = 2 * np.pi * np.arange(n) / n
    return np.fft.fft(u0(d, x), norm="forward")


def numpy_time(d, n, real=False, batches=20, min_seconds=0.002):
    """Seconds per step (each from U(0)): the minimum over `batches` batches of about
    min_seconds each, as in the Rust bench (short batches, some of which run without being
    preempted on a shared machine). `real`: the rfft variant on half spectra."""
    s = (Etdrk4Real if real else Etdrk4)(d, n, H)
    v0 = initial(d, n)
    if real:
        v0 = v0[..., : n // 2 + 1].copy()
    s.step(v0)
    reps = 1
    while True:
        t = time.perf_counter()
        for _ in range(reps):
            s.step(v0)
        if time.perf_counter() - t >= min_seconds:
            break
        reps *= 2
    best = np.inf
    for _ in range(batches):
        t = time.perf_counter()
        for _ in range(reps):
            s.step(v0)
        best = min(best, (time.perf_counter() - t) / reps)
    return best


def rust_bench():
    """Build the Rust bench and return the path of its executable."""
    out = subprocess.check_output(
        ["cargo", "bench", "-q", "-p", "dressing", "--bench", "kdv", "--no-run",
         "--message-format=json"], cwd=ROOT, text=True)
    for line in out.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg.get("executable") \
                and msg["target"]["name"] == "kdv":
            return msg["executable"]
    raise RuntimeError("no executable for the kdv bench")


def rust_times(exe, cases):
    """Per case: {label: seconds}, for the labels kdv-step (real field, paired layout),
    kdv-step-complex (the same field marked complex: full layout), kdv-fft and kdv-fft-complex
    (the FFTs alone that those steps make), and 'allocs' per step."""
    args = [exe]
    for d, n in cases:
        args += ["--case", str(d), str(n)]
    out = subprocess.check_output(args, text=True)
    res = {}
    for line in out.splitlines():
        label, *fields = line.split()
        f = dict(kv.split("=") for kv in fields)
        r = res.setdefault((int(f["d"]), int(f["n"])), {})
        r[label] = float(f["us"]) * 1e-6
        if "allocs" in f:
            r["allocs"] = float(f["allocs"])
    return res


def agreement(exe, d, n, steps=10):
    """Largest coefficient difference after `steps` steps, over the largest coefficient."""
    out = subprocess.check_output([exe, "--dump", str(d), str(n), str(steps)], text=True)
    lines = out.split("\n")
    assert int(lines[0]) == steps
    ours = np.array([complex(float(a), float(b)) for a, b in
                     (ln.split() for ln in lines[1:] if ln.strip())]).reshape(d, d, n)
    s = Etdrk4(d, n, H)
    v = initial(d, n)
    for _ in range(steps):
        v = s.step(v)
    return np.abs(ours - v).max() / np.abs(v).max()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--cases", default=",".join(f"{d}x{n}" for d, n in CASES))
    a = ap.parse_args()
    cases = [tuple(int(v) for v in c.split("x")) for c in a.cases.split(",")]

    exe = rust_bench()
    agree = {c: agreement(exe, *c) for c in cases}
    for c, err in agree.items():
        # both sides round differently in every FFT and product: a few hundred ulps at most
        assert err < 1e-12, f"d={c[0]} n={c[1]}: Rust and NumPy differ by {err:.2e}"

    # the rfft variant takes the same steps (checked on its half spectra)
    for d, n in cases:
        full, half = Etdrk4(d, n, H), Etdrk4Real(d, n, H)
        v = initial(d, n)
        w = v[..., : n // 2 + 1].copy()
        for _ in range(10):
            v, w = full.step(v), half.step(w)
        err = np.abs(v[..., : n // 2 + 1] - w).max() / np.abs(v).max()
        assert err < 1e-12, f"d={d} n={n}: rfft and fft variants differ by {err:.2e}"

    labels = ("kdv-step", "kdv-step-complex", "kdv-fft", "kdv-fft-complex")
    best_rust = {c: {k: np.inf for k in labels} for c in cases}
    allocs = {c: 0.0 for c in cases}
    best_np = {c: {False: np.inf, True: np.inf} for c in cases}
    for _ in range(a.rounds):
        for c, r in rust_times(exe, cases).items():
            for k in labels:
                best_rust[c][k] = min(best_rust[c][k], r[k])
            allocs[c] = max(allocs[c], r["allocs"])
        for c in cases:
            for real in (False, True):
                best_np[c][real] = min(best_np[c][real], numpy_time(*c, real=real))

    us = 1e6
    print(f"ETDRK4 step of t2, h = {H:g}, minimum over {a.rounds} interleaved rounds")
    print()
    print("| d | N | Rust µs/step | NumPy fft µs/step | NumPy rfft µs/step | NumPy fft / Rust "
          "| NumPy rfft / Rust | Rust, field marked complex | the step's FFTs alone "
          "| allocations per step | rel. difference after 10 steps |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for c in cases:
        r, nf, nr = best_rust[c], best_np[c][False], best_np[c][True]
        t = r["kdv-step"]
        print(f"| {c[0]} | {c[1]} | {t * us:.1f} | {nf * us:.1f} | {nr * us:.1f} "
              f"| {nf / t:.1f}× | {nr / t:.1f}× | {r['kdv-step-complex'] * us:.1f} "
              f"| {r['kdv-fft'] * us:.1f} | {allocs[c]:.0f} | {agree[c]:.1e} |")


if __name__ == "__main__":
    main()

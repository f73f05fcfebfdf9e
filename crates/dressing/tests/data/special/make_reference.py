#!/usr/bin/env python3
"""Reference values for the `dressing::special` tests (tests/special*.rs).

Run from anywhere:  python3 make_reference.py   (needs mpmath >= 1.3, no network).
Writes, next to this script:
  jacobi_grid.csv    sn, cn, dn, am on a grid of (m, u)            (DLMF 22)
  jacobi_random.csv  the same at 400 seeded random (u, m) pairs
  ellipke.csv        K(m), E(m) for m < 1                            (DLMF 19.2.8)
  hermite.csv        normalised Hermite functions psi_n(x)          (DLMF 18.3, 18.9)
  phieq.csv          even/odd solutions of (phieq) and derivatives   (DLMF 13.2)

Every input is an IEEE double written with repr() (so the Rust side reads back the very
same number) and converted to mpmath exactly (mpf(float) is exact).  Every value is computed
at 40 significant digits and recomputed at 60; the script aborts if the two disagree beyond
1e-30 (relative to max(1, |value|)), so each printed value (20 significant digits) is
correctly rounded to double precision far beyond what the tests need.
"""
import csv
import os
import random

import mpmath as mp

HERE = os.path.dirname(os.path.abspath(__file__))


def twice(f):
    """Evaluate f() at 40 and at 60 digits; check agreement; return the 60-digit value."""
    with mp.workdps(40):
        a = f()
    with mp.workdps(60):
        b = f()
    if not isinstance(a, (tuple, list)):
        a, b = [a], [b]
    for x, y in zip(a, b):
        if abs(x - y) > mp.mpf("1e-30") * max(1, abs(y)):
            raise RuntimeError(f"precision check failed: {x} vs {y}")
    return b if len(b) > 1 else b[0]


def s(x):
    """20 significant digits, enough to pin down a double."""
    return mp.nstr(mp.mpf(x), 20, min_fixed=1, max_fixed=0) if x != 0 else "0"


# ------------------------------------------------------------------------------------------
# Jacobi elliptic functions.  mpmath.ellipfun handles any real m (for m > 1 it returns a
# complex number with a ~1e-44 imaginary rounding residue; we take the real part and also
# check it against the reciprocal-modulus and imaginary-modulus transformations, DLMF 22.17).
# am is the continuous branch of atan2(sn, cn) with am(0) = 0 (DLMF 22.16.1).  For m < 1 the
# branch is fixed by the linear part pi u / (2K) (am(u) - pi u/(2K) is periodic and smaller
# than pi/2 in size: the Fourier series of DLMF 22.16(i)), then verified with F(am | m) = u (DLMF 19.2.4).  For
# m > 1, |am| <= asin(1/sqrt m) < pi/2, so am = asin(sn).
# ------------------------------------------------------------------------------------------
def jac(u, m):
    u = mp.mpf(u)
    m = mp.mpf(m)
    if u == 0:
        # Exact; mpmath's theta quotients leave a ~1e-68 residue in sn(0).
        return mp.mpf(0), mp.mpf(1), mp.mpf(1), mp.mpf(0)
    sn = mp.re(mp.ellipfun("sn", u, m))
    cn = mp.re(mp.ellipfun("cn", u, m))
    dn = mp.re(mp.ellipfun("dn", u, m))
    if m > 1:
        k = mp.sqrt(m)
        sn2 = mp.re(mp.ellipfun("sn", k * u, 1 / m)) / k
        assert abs(sn - sn2) < mp.mpf(10) ** (-mp.mp.dps + 8), (u, m)
        am = mp.asin(sn)
    elif m == 1:
        am = 2 * mp.atan(mp.tanh(u / 2))
    else:
        if m < 0:
            mu = -m / (1 - m)
            v = u * mp.sqrt(1 - m)
            d = mp.ellipfun("dn", v, mu)
            sn2 = mp.ellipfun("sn", v, mu) / d / mp.sqrt(1 - m)
            assert abs(sn - sn2) < mp.mpf(10) ** (-mp.mp.dps + 8), (u, m)
        K = mp.ellipk(m)
        base = mp.atan2(sn, cn)
        lin = mp.pi * u / (2 * K)
        j = mp.nint((lin - base) / (2 * mp.pi))
        am = base + 2 * mp.pi * j
        if abs(u) > 0:
            back = mp.ellipf(am, m)
            assert abs(back - u) < mp.mpf(10) ** (-mp.mp.dps + 8) * max(1, abs(u)), (u, m, back)
    return sn, cn, dn, am


def write_jacobi():
    ms = [0.0, 1e-10, 0.1, 0.5, 0.9, 0.99, 1 - 1e-6, 1 - 1e-12, 1.0, 1.5, 4.0, -0.5, -3.0]
    us = [0.0, 1e-8, 0.1, 0.5, 1.0, 2.5, 5.0, 10.0, 20.0, 30.0, 50.0, 60.0, 75.3, 100.0]
    us = us + [-x for x in us if x != 0]
    rows = []
    for m in ms:
        grid = list(us)
        if m < 1:
            # Doubles next to multiples of the quarter period, where sn or cn vanish: the
            # relative accuracy there tests the extended-precision argument reduction.
            with mp.workdps(60):
                K = mp.ellipk(mp.mpf(m))
                for j in [1, 2, 3, 4, 7, 40]:
                    if float(j * K) <= 100:
                        grid.append(float(j * K))
                        grid.append(-float(j * K))
                grid.append(float(2 * K) + 1e-9)
        for u in grid:
            sn, cn, dn, am = twice(lambda: jac(u, m))
            rows.append([repr(m), repr(u), s(sn), s(cn), s(dn), s(am)])
    with open(os.path.join(HERE, "jacobi_grid.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["m", "u", "sn", "cn", "dn", "am"])
        w.writerows(rows)

    rng = random.Random(20240611)
    rows = []
    for i in range(400):
        kind = i % 5
        if kind == 0:
            m = rng.uniform(0.0, 1.0)
        elif kind == 1:
            m = 1.0 - 10.0 ** (-rng.uniform(1.0, 15.5))
        elif kind == 2:
            m = 10.0 ** (-rng.uniform(0.5, 15.0))
        elif kind == 3:
            m = rng.uniform(1.0, 10.0)
        else:
            m = -rng.uniform(0.0, 10.0)
        u = rng.uniform(-100.0, 100.0)
        sn, cn, dn, am = twice(lambda: jac(u, m))
        rows.append([repr(m), repr(u), s(sn), s(cn), s(dn), s(am)])
    with open(os.path.join(HERE, "jacobi_random.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["m", "u", "sn", "cn", "dn", "am"])
        w.writerows(rows)


def write_ellipke():
    ms = [-1e6, -3.0, -0.5, -1e-10, 0.0, 1e-10, 0.1, 0.5, 0.9, 0.99, 1 - 1e-6, 1 - 1e-12,
          1 - 2.0 ** -52, 0.25, 0.75, 0.999]
    rows = []
    for m in ms:
        K, E = twice(lambda: (mp.ellipk(mp.mpf(m)), mp.ellipe(mp.mpf(m))))
        rows.append([repr(m), s(K), s(E)])
    with open(os.path.join(HERE, "ellipke.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["m", "K", "E"])
        w.writerows(rows)


# ------------------------------------------------------------------------------------------
# Normalised Hermite functions psi_n(x) = H_n(x) exp(-x^2/2) / sqrt(2^n n! sqrt(pi)).
# ------------------------------------------------------------------------------------------
def psi(n, x):
    x = mp.mpf(x)
    return mp.hermite(n, x) * mp.exp(-x * x / 2) / mp.sqrt(mp.mpf(2) ** n * mp.factorial(n) * mp.sqrt(mp.pi))


def write_hermite():
    ns = [0, 1, 2, 3, 5, 10, 50, 100, 200, 300, 499, 500]
    xs = [0.0, 0.3, 1.0, -2.5, 5.0, 7.77, 10.0, 20.0, 31.0, 31.6, 32.0, 35.0, 40.0, -40.0]
    rows = []
    for n in ns:
        for x in xs:
            v = twice(lambda: psi(n, x))
            rows.append([n, repr(x), s(v)])
    with open(os.path.join(HERE, "hermite.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["n", "x", "psi"])
        w.writerows(rows)


# ------------------------------------------------------------------------------------------
# (phieq): phi'' - 2 i gamma x phi' - k^2 phi = 0.  With zeta = i gamma x^2 and nu = i k^2/(2 gamma)
#   even solution  e(x) = M(-nu/2, 1/2, zeta)              e(0) = 1, e'(0) = 0
#   odd solution   o(x) = x M((1-nu)/2, 3/2, zeta)        o(0) = 0, o'(0) = 1
# (Kummer's M, DLMF 13.2.2; derivative DLMF 13.3.15: dM(a,b,z)/dz = (a/b) M(a+1,b+1,z)).
# ------------------------------------------------------------------------------------------
def phieq(k, g, x):
    k = mp.mpf(k)
    g = mp.mpf(g)
    x = mp.mpf(x)
    nu = 1j * k * k / (2 * g)
    z = 1j * g * x * x
    a = -nu / 2
    e = mp.hyp1f1(a, 0.5, z)
    de = 2j * g * x * (a / mp.mpf(0.5)) * mp.hyp1f1(a + 1, 1.5, z)
    b = (1 - nu) / 2
    o = x * mp.hyp1f1(b, 1.5, z)
    do = mp.hyp1f1(b, 1.5, z) + x * 2j * g * x * (b / mp.mpf(1.5)) * mp.hyp1f1(b + 1, 2.5, z)
    return e, de, o, do


def write_phieq():
    cases = [
        (0.5, 0.05, [0.0, 0.5, 1.0, 2.0, 3.7, 5.0, 8.0, 10.0, 15.0, 20.0, 25.0, 28.0, 29.0,
                     30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0, -7.0, -33.0, -60.0, 100.0, 300.0]),
        (1.3, 0.7, [0.0, 0.25, 1.0, 2.0, 4.0, 6.0, 7.5, 9.0, 12.0, 20.0, -5.0, 50.0]),
        (2.0, 0.1, [0.0, 1.0, 3.0, 6.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0, 60.0, -18.0]),
        (0.0, 0.3, [0.0, 1.0, 5.0, 11.0, 20.0]),
    ]
    rows = []
    for k, g, xs in cases:
        for x in xs:
            e, de, o, do = twice(lambda: phieq(k, g, x))
            row = [repr(k), repr(g), repr(x)]
            for v in (e, de, o, do):
                row += [s(mp.re(v)), s(mp.im(v))]
            rows.append(row)
    with open(os.path.join(HERE, "phieq.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["k", "gamma", "x", "e_re", "e_im", "de_re", "de_im", "o_re", "o_im",
                    "do_re", "do_im"])
        w.writerows(rows)


if __name__ == "__main__":
    write_ellipke()
    write_hermite()
    write_phieq()
    write_jacobi()

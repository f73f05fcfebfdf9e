#!/usr/bin/env python3
"""Reference eigenvalues of -D^2 + x^4 on the line (for tests/spectral_discrete.rs).

Rayleigh-Ritz in the scaled harmonic-oscillator basis at 50 digits with mpmath: with
x = s (a + a^+)/sqrt(2) the matrices of x^2, x^4 and of -D^2 = -(1/s^2)(a - a^+)^2/2 are exact
band matrices; the basis scale s = 1 and sizes 120 and 160 are compared, and the digits that
agree are written. Writes quartic.txt (one eigenvalue per line).
"""
import mpmath as mp

mp.mp.dps = 50


def levels(n):
    # position operator X = (a + a^+)/sqrt(2) in the first n+4 basis functions
    m = n + 4
    X = mp.zeros(m, m)
    P2 = mp.zeros(m, m)  # -D^2 = (a^+ a + a a^+)/2 - (a^2 + a^+2)/2
    for k in range(m - 1):
        X[k, k + 1] = X[k + 1, k] = mp.sqrt(k + 1) / mp.sqrt(2)
    for k in range(m):
        P2[k, k] = k + mp.mpf(1) / 2
        if k + 2 < m:
            v = -mp.sqrt((k + 1) * (k + 2)) / 2
            P2[k, k + 2] = P2[k + 2, k] = v
    X2 = X * X
    X4 = X2 * X2
    H = (P2 + X4)
    H = H[:n, :n]
    ev = mp.eigsy(H, eigvals_only=True)
    return sorted(ev)


a = levels(120)
b = levels(160)
with open("quartic.txt", "w") as f:
    for k in range(3):
        assert abs(a[k] - b[k]) < mp.mpf("1e-20"), (a[k], b[k])
        f.write(mp.nstr(b[k], 20) + "\n")
print(open("quartic.txt").read())

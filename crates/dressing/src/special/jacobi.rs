//! Jacobi elliptic functions `sn`, `cn`, `dn`, the amplitude `am`, and the complete elliptic
//! integrals `K`, `E`, for real argument `u` and **any** real parameter `m = k²`.
//!
//! These are the functions of the paper's explicit solutions: the angular velocity of the
//! 2-D top, (omega) `ω(t) = A dn(At − t₀, k)` (for librations `k² > 1`, erratum E5:
//! `dn(z | m) = cn(√m z | 1/m)`, which is exactly how [`jacobi`] evaluates `m > 1`), and the
//! potential (e3:u) of Example 3 built on `s = sn(x, k)`.
//!
//! Notation: the *parameter* `m = k²` (DLMF §22.1 writes the modulus `k`; Abramowitz & Stegun
//! ch. 16 use `m`). `K = K(m)`, `K' = K(1 − m)`, `k' = √(1 − m)`.
//!
//! # Method
//!
//! For `0 < m < 1`:
//! 1. `K` and `K'` by the arithmetic–geometric mean in double-double arithmetic,
//!    `K(m) = π / (2 AGM(1, √(1 − m)))` (DLMF 19.8.5), good to ~1e-31.
//! 2. Argument reduction `u = jK + t`, `|t| ≤ K/2`, in double-double, so that the phase is
//!    not spoiled by the rounding of `K` at large `|u|`, and zeros of `sn`, `cn` near `jK`
//!    keep their relative accuracy. The quarter-period shift `u → u + K` (DLMF Table 22.4.3:
//!    `sn(t + K) = cd t`, `cn(t + K) = −k' sd t`, `dn(t + K) = k' nd t`) brings it back.
//! 3. For `m ≤ 1/2`, the theta-function quotients with nome `q = e^{−πK'/K}` (DLMF 22.2.4,
//!    20.2.1–4) at `ζ = πt/(2K)`, `|ζ| ≤ π/4`; for `m > 1/2`, the same after Jacobi's
//!    imaginary transformation (DLMF §22.6(iv), §20.7(viii)), which turns them into
//!    *hyperbolic* series with the complementary nome `q₁ = e^{−πK/K'}`:
//!    `sn = (θ₃/θ₄)·Σ(−1)ⁿq₁^{n(n+1)} sinh((2n+1)y) / Σ q₁^{n(n+1)} cosh((2n+1)y)`, etc.,
//!    `y = πt/(2K')`. Either way the nome is at most `e^{−π} ≈ 0.0432` (computed as
//!    `e^{−πK'/K}` from the double-double `K`, `K'`), five terms give full precision,
//!    and there is no cancellation because `|t| ≤ K/2`. This is what makes the code robust
//!    as `m → 1` at large `|u|` (m = 1 − 1e-12, u = 60), where the descending-Landen /
//!    AGM recursion of A&S 16.4 (Cephes `ellpj`) loses most digits of `cn` and `dn`.
//! 4. Everything from the reduced argument on — `ζ` (or `y`), its sine and cosine (or
//!    `sinh`, `cosh`), the series, the prefactors, the quotients, the quarter-period shift and
//!    the reciprocal/imaginary-modulus transformations below — is done in double-double, so
//!    `sn`, `cn`, `dn` see a single final rounding to a double (about 5× the cost of the
//!    same evaluation in doubles, ~0.65 µs a point).
//!
//! Other parameters are mapped into `(0, 1)`, with the transformed argument and parameter
//! carried in double-double:
//! - `m = 0`: `sin`, `cos`, `1`, `am = u`; `m = 1`: `tanh`, `sech`, `sech` (DLMF §22.5(ii)),
//!   `am = gd u = atan(sinh u)` (the Gudermannian, DLMF 4.23.39);
//! - `m > 1`: reciprocal-modulus transformation (DLMF §22.17(i), A&S 16.11):
//!   `sn(u|m) = sn(√m u | 1/m)/√m`, `cn(u|m) = dn(√m u | 1/m)`, `dn(u|m) = cn(√m u | 1/m)`;
//! - `m < 0`: imaginary-modulus transformation (DLMF §22.17(i), A&S 16.10), with
//!   `μ = −m/(1 − m)`, `v = u√(1 − m)`: `sn(u|m) = sd(v|μ)/√(1 − m)`, `cn(u|m) = cd(v|μ)`,
//!   `dn(u|m) = nd(v|μ)`.
//!
//! The amplitude is the continuous branch with `am(0) = 0`, `d am/du = dn` (DLMF 22.16.1),
//! assembled as `j·π/2 + δ` from the quarter-period count `j`, so `am(u + 2K) = am(u) + π`
//! holds to rounding for `m < 1`; for `m > 1` it is bounded, `|am| ≤ asin(1/√m)`.
//!
//! # Accuracy
//!
//! Measured against mpmath at 40 and 60 digits (tests/data/special: the grid of
//! m ∈ {0, 1e-10, 0.1, 0.5, 0.9, 0.99, 1−1e-6, 1−1e-12, 1, 1.5, 4, −0.5, −3} × |u| ≤ 100 and
//! 400 random pairs; the test `jacobi_grid_against_mpmath` prints the table by region):
//! `sn`, `cn`, `dn` equal the correctly rounded reference (0 ulp) at every point away from
//! their zeros, in every region of `m` and for `|u| ≤ 100` (`m = 1` uses libm's `tanh`,
//! `1/cosh`: ≤ 1 ulp), so their absolute error is ≤ 1.1e-16; `am` is ≤ 1 ulp (it grows
//! with `u`). Next to a zero of `sn` or `cn` (`u` the double nearest `jK`) the value is
//! `(u − jK)·(derivative)` and its error is absolute, about `|u|·1e-32` times the derivative
//! (the precision of the double-double `K`): measured ≤ 8e-31 at the grid's zeros
//! (`|u| ≤ 100`), which is up to 24 ulp of the smallest values (6e-37 on 1.3e-22 for
//! `cn` at m = 1 − 1e-12, u ≈ 45.6, where `cn' = −sn dn ≈ −k' = −1e-6`). The
//! reduction error grows like `|u|·√max(1, |m|)·1e-32` (sn is intrinsically that sensitive
//! to its argument), so digits are lost only beyond `|u| ≈ 1e16`. NaN or infinite `u` or `m`
//! gives NaN in every field (no panic).

use crate::dd::{Dd, HALF_PI};

/// The four Jacobi functions at one point, computed in one pass by [`jacobi`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jacobi {
    /// `sn(u | m)`.
    pub sn: f64,
    /// `cn(u | m)`.
    pub cn: f64,
    /// `dn(u | m)`; the paper's `dn(z, k)` in (omega) is `dn(z | k²)`.
    pub dn: f64,
    /// The amplitude `am(u | m)`: `sn = sin am`, `cn = cos am`, `d am/du = dn`, `am(0) = 0`.
    pub am: f64,
}

impl Jacobi {
    const NAN: Jacobi = Jacobi {
        sn: f64::NAN,
        cn: f64::NAN,
        dn: f64::NAN,
        am: f64::NAN,
    };
}

/// The complete elliptic integral of the first kind `K(m) = ∫₀^{π/2} dθ/√(1 − m sin²θ)`
/// (DLMF 19.2.8), from the `ellip` crate (≈ 4e-16 relative).
///
/// Domain: `m ≤ 1` (any negative `m`); `K(1) = +∞`. Returns NaN for `m > 1` or NaN `m`.
/// For the real quarter period at any `m` see [`quarter_period`]. In (omega) the rotation
/// period of the 2-D top is `2K(k²)/A` (erratum E5).
pub fn ellip_k(m: f64) -> f64 {
    ellip::ellipk(m).unwrap_or(f64::NAN)
}

/// The complete elliptic integral of the second kind `E(m) = ∫₀^{π/2} √(1 − m sin²θ) dθ`
/// (DLMF 19.2.8), from the `ellip` crate (≈ 4e-16 relative).
///
/// Domain: `m ≤ 1`; `E(1) = 1`. Returns NaN for `m > 1` or NaN `m`.
pub fn ellip_e(m: f64) -> f64 {
    ellip::ellipe(m).unwrap_or(f64::NAN)
}

/// The real quarter period `T(m)` of the Jacobi functions for any real `m`:
/// `sn(u + 2T) = −sn u`, `cn(u + 4T) = cn u`, `dn(u + 2T) = dn u` for `m < 1` and, for
/// `m > 1`, `sn(u + 2T) = −sn u`, `dn(u + 4T) = dn u`, `cn(u + 2T) = cn u`.
///
/// `T = K(m)` for `m < 1` (including `m < 0`, where `K(m) = K(μ)/√(1 − m)`, `μ = −m/(1 − m)`,
/// DLMF §19.7(ii)), `T = K(1/m)/√m` for `m > 1` (from the reciprocal-modulus transformation
/// of the functions, DLMF §22.17(i); the libration period `4K(κ²)/√(2|β|R)` of
/// erratum E5 is `4T` in the original time scale), `+∞` at `m = 1`, NaN for NaN `m`.
/// Uses [`ellip_k`].
pub fn quarter_period(m: f64) -> f64 {
    if m > 1.0 {
        ellip_k(1.0 / m) / m.sqrt()
    } else {
        ellip_k(m)
    }
}

/// All of `sn`, `cn`, `dn`, `am` at `(u, m)` in one pass; any finite real `u` and `m`.
///
/// See the [module documentation](self) for the method and accuracy. For many arguments at
/// one parameter, [`JacobiParam`] avoids recomputing `K`, `K'` and the nome each time.
///
/// ```
/// use dressing::special::jacobi::jacobi;
/// let j = jacobi(0.7, 0.3);
/// assert!((j.sn * j.sn + j.cn * j.cn - 1.0).abs() < 1e-15);
/// assert!((j.dn * j.dn + 0.3 * j.sn * j.sn - 1.0).abs() < 1e-15);
/// ```
pub fn jacobi(u: f64, m: f64) -> Jacobi {
    JacobiParam::new(m).eval(u)
}

/// `sn(u | m)` (see [`jacobi`]).
pub fn sn(u: f64, m: f64) -> f64 {
    jacobi(u, m).sn
}

/// `cn(u | m)` (see [`jacobi`]).
pub fn cn(u: f64, m: f64) -> f64 {
    jacobi(u, m).cn
}

/// `dn(u | m)` (see [`jacobi`]); (omega) is `ω(t) = A·dn(At − t₀ | k²)`.
pub fn dn(u: f64, m: f64) -> f64 {
    jacobi(u, m).dn
}

/// The amplitude `am(u | m)` (see [`jacobi`]).
pub fn am(u: f64, m: f64) -> f64 {
    jacobi(u, m).am
}

/// Precomputed constants for one parameter `m`: evaluate [`JacobiParam::eval`] at many `u`
/// (e.g. along a trajectory of (omega)) for the cost of the theta series only.
#[derive(Clone, Debug)]
pub struct JacobiParam {
    m: f64,
    kind: Kind,
}

#[derive(Clone, Debug)]
enum Kind {
    Nan,
    Circular,
    Hyperbolic,
    Core(Core),
    /// `m > 1`: `v = k u` with `k = √m`; `core` is for `1/m`; `inv_k = 1/√m`.
    Reciprocal {
        core: Core,
        k: Dd,
        inv_k: Dd,
    },
    /// `m < 0`: `v = s u`, `s = √(1 − m)`; `core` is for `μ = −m/(1 − m)`.
    Imaginary {
        core: Core,
        s: Dd,
    },
}

/// The data of a parameter `0 < m < 1`, given as double-doubles `m` and `m₁ = 1 − m`.
#[derive(Clone, Debug)]
struct Core {
    /// `k' = √(1 − m)`.
    kp: Dd,
    /// `K(m)`.
    kk: Dd,
    /// `K'(m) = K(1 − m)`.
    kkp: Dd,
    /// `m > 1/2`: use the hyperbolic (complementary-nome) series.
    hyperbolic: bool,
    /// `q^{n²}`, `n = 1..=4`.
    qe: [Dd; 4],
    /// `q^{n(n+1)}`, `n = 1..=4`.
    qo: [Dd; 4],
    /// Prefactors of the sn, cn, dn quotients.
    c_sn: Dd,
    c_cn: Dd,
    c_dn: Dd,
}

/// `π / (2 AGM(1, b))` in double-double (DLMF 19.8.5), `0 < b ≤ 1`.
fn agm_quarter_period(b0: Dd) -> Dd {
    let mut a = Dd::from_f64(1.0);
    let mut b = b0;
    for _ in 0..64 {
        if (a - b).abs().hi <= 1e-31 * a.hi {
            break;
        }
        let an = (a + b).scale(0.5);
        b = (a * b).sqrt();
        a = an;
    }
    HALF_PI / a
}

/// The nome `q(p) = e^{−πK(1−p)/K(p)}` for `0 ≤ p ≤ 1/2` from `p` and `pc = 1 − p`, by
/// A&S 17.3.21: `q = ε + 2ε⁵ + 15ε⁹ + 150ε¹³ + 1707ε¹⁷ + …`, `ε = (1 − √k')/(2(1 + √k'))`,
/// written as `ε = p / (2(1 + k')(1 + √k')²)` to avoid cancellation; relative truncation
/// error < 1e-22 at `p = 1/2`, where `q = 0.0432`. In double precision: only used as the
/// fallback for nomes too small for `Dd::exp` (where `q` is negligible next to 1).
fn nome(p: f64, pc: f64) -> f64 {
    let kp = pc.sqrt();
    let skp = kp.sqrt();
    let e = p / (2.0 * (1.0 + kp) * (1.0 + skp) * (1.0 + skp));
    let e4 = (e * e) * (e * e);
    e * (1.0 + e4 * (2.0 + e4 * (15.0 + e4 * (150.0 + e4 * 1707.0))))
}

/// `(sinh y, cosh y)` in double-double, relative accuracy ~1e-31 for `|y| ≲ 700`: Taylor
/// series for `|y| < 1` (no cancellation), `(e^y ∓ e^{−y})/2` otherwise.
fn sinh_cosh(y: Dd) -> (Dd, Dd) {
    let one = Dd::from_f64(1.0);
    if y.hi.abs() < 1.0 {
        // sinh y = y Σ y^{2j}/(2j+1)!; 1/31! < 1e-33.
        let y2 = y * y;
        let mut term = y;
        let mut sh = y;
        for j in 1..=15 {
            let jf = j as f64;
            term = (term * y2).div_f64((2.0 * jf) * (2.0 * jf + 1.0));
            sh = sh + term;
        }
        (sh, (one + sh * sh).sqrt())
    } else {
        let e = y.abs().exp();
        let ei = one / e;
        let sh = (e - ei).scale(0.5);
        let ch = (e + ei).scale(0.5);
        (if y.hi < 0.0 { -sh } else { sh }, ch)
    }
}

impl Core {
    fn new(m: Dd, m1: Dd) -> Core {
        let kp = m1.sqrt();
        let kk = agm_quarter_period(kp);
        let kkp = agm_quarter_period(m.sqrt());
        let hyperbolic = m.hi > 0.5;
        // The nome from the double-double K, K' (q = e^{−πK'/K}, or q₁ = e^{−πK/K'}).
        let (q0, ratio) = if hyperbolic {
            (nome(m1.to_f64(), m.to_f64()), kk / kkp)
        } else {
            (nome(m.to_f64(), m1.to_f64()), kkp / kk)
        };
        let q = if q0 > 1e-250 {
            (-(ratio * HALF_PI.scale(2.0))).exp()
        } else {
            Dd::from_f64(q0)
        };
        let mut qe = [Dd::default(); 4];
        let mut qo = [Dd::default(); 4];
        let q2 = q * q;
        let (mut pe, mut po) = (q, q2);
        // q^{(n+1)²} = q^{n²}·q^{2n+1}, q^{(n+1)(n+2)} = q^{n(n+1)}·q^{2n+2}.
        let mut step_e = q * q2;
        let mut step_o = q2 * q2;
        for n in 0..4 {
            qe[n] = pe;
            qo[n] = po;
            pe = pe * step_e;
            po = po * step_o;
            step_e = step_e * q2;
            step_o = step_o * q2;
        }
        // θ₃(0), θ₄(0) and θ₂(0)/(2q^{1/4}) (DLMF 20.2.2–4 at z = 0).
        let one = Dd::from_f64(1.0);
        let t3 = one + (qe[0] + qe[1] + qe[2] + qe[3]).scale(2.0);
        let t4 = one + (qe[1] + qe[3] - qe[0] - qe[2]).scale(2.0);
        let a2 = one + qo[0] + qo[1] + qo[2] + qo[3];
        let (c_sn, c_cn, c_dn) = if hyperbolic {
            (t3 / t4, a2 / t4, a2 / t3)
        } else {
            (t3 / a2, t4 / a2, t4 / t3)
        };
        Core {
            kp,
            kk,
            kkp,
            hyperbolic,
            qe,
            qo,
            c_sn,
            c_cn,
            c_dn,
        }
    }

    /// Reduce `w = jK + t` and return `(sn t, cn t, dn t, j, j mod 4)`.
    fn reduced(&self, w: Dd) -> (Dd, Dd, Dd, f64, i64) {
        let mut t = w;
        let mut jtot = 0.0;
        let mut r = 0i64;
        // One pass suffices for |w| < 2^52 K; each further pass gains 53 bits.
        for _ in 0..24 {
            let j = (t.hi / self.kk.hi).round();
            if j == 0.0 || !j.is_finite() {
                break;
            }
            t = t - self.kk.mul_f64(j);
            jtot += j;
            r = (r + (j % 4.0) as i64).rem_euclid(4);
        }
        let (s, c, d) = self.theta(t);
        (s, c, d, jtot, r)
    }

    /// sn, cn, dn at a reduced argument `|t| ≲ K/2` by the theta quotients, all in
    /// double-double (the reduced variable `ζ` or `y` is not rounded to a double).
    fn theta(&self, t: Dd) -> (Dd, Dd, Dd) {
        let one = Dd::from_f64(1.0);
        // Non-hyperbolic: ζ = πt/(2K) (DLMF 22.2.4) with (s, c) = (sin ζ, cos ζ);
        // hyperbolic: y = πt/(2K'), the theta functions of nome q₁ at imaginary argument iy,
        // with (s, c) = (sinh y, cosh y).
        let (s, c, c2) = if !self.hyperbolic {
            let (s, c) = ((t * HALF_PI) / self.kk).sin_cos();
            (s, c, one - (s * s).scale(2.0)) // cos 2ζ
        } else {
            let (s, c) = sinh_cosh((t * HALF_PI) / self.kkp);
            (s, c, one + (s * s).scale(2.0)) // cosh 2y
        };
        let tc2 = c2.scale(2.0);
        // sin((2n+1)ζ), cos((2n+1)ζ), cos(2nζ) (or the hyperbolic ones) by the Chebyshev
        // recurrence in 2cos 2ζ.
        let (mut sp, mut sc) = (s, s * (tc2 + one));
        let (mut cp, mut cc) = (c, c * (tc2 - one));
        let (mut dp, mut dc) = (one, c2);
        let (mut snum, mut cnum, mut d4, mut d3) = (s, c, Dd::default(), Dd::default());
        let mut sign = -1.0;
        for n in 0..4 {
            if self.qe[n].hi < 1e-40 {
                break;
            }
            snum = snum + (self.qo[n] * sc).scale(sign);
            cnum = cnum + self.qo[n] * cc;
            d4 = d4 + (self.qe[n] * dc).scale(sign);
            d3 = d3 + self.qe[n] * dc;
            sign = -sign;
            (sp, sc) = (sc, tc2 * sc - sp);
            (cp, cc) = (cc, tc2 * cc - cp);
            (dp, dc) = (dc, tc2 * dc - dp);
        }
        let _ = (sp, cp, dp);
        let d4 = one + d4.scale(2.0);
        let d3 = one + d3.scale(2.0);
        if !self.hyperbolic {
            (
                self.c_sn * snum / d4,
                self.c_cn * cnum / d4,
                self.c_dn * d3 / d4,
            )
        } else {
            // Here cnum = Σ q₁^{n(n+1)} cosh((2n+1)y) is the common denominator.
            (
                self.c_sn * snum / cnum,
                self.c_cn * d4 / cnum,
                self.c_dn * d3 / cnum,
            )
        }
    }

    /// sn, cn, dn (double-double) at `w = jK + t` (quarter-period shift) and the amplitude.
    fn eval_dd(&self, w: Dd) -> (Dd, Dd, Dd, f64) {
        let (s, c, d, j, r) = self.reduced(w);
        let kp = self.kp;
        let (sn, cn, dn) = match r {
            0 => (s, c, d),
            1 => (c / d, -(kp * s) / d, kp / d),
            2 => (-s, -c, d),
            _ => (-c / d, (kp * s) / d, kp / d),
        };
        // am(jK + t) = jπ/2 + δ, δ = am(t) for even j, atan(k' sc t) for odd j.
        let (sf, cf) = (s.to_f64(), c.to_f64());
        let delta = if r % 2 == 0 {
            sf.atan2(cf)
        } else {
            (kp * s).to_f64().atan2(cf)
        };
        let am = (HALF_PI.mul_f64(j) + Dd::from_f64(delta)).to_f64();
        (sn, cn, dn, am)
    }

    fn eval(&self, w: Dd) -> Jacobi {
        let (sn, cn, dn, am) = self.eval_dd(w);
        Jacobi {
            sn: sn.to_f64(),
            cn: cn.to_f64(),
            dn: dn.to_f64(),
            am,
        }
    }
}

impl JacobiParam {
    /// Precompute the constants for parameter `m` (any real; NaN/∞ give NaN results).
    pub fn new(m: f64) -> JacobiParam {
        let kind = if !m.is_finite() {
            Kind::Nan
        } else if m == 0.0 {
            Kind::Circular
        } else if m == 1.0 {
            Kind::Hyperbolic
        } else if m < 1.0 && m > 0.0 {
            Kind::Core(Core::new(Dd::from_f64(m), Dd::sum(1.0, -m)))
        } else if m > 1.0 {
            let mu = Dd::from_f64(1.0) / Dd::from_f64(m);
            let m1 = Dd::from_f64(1.0) - mu;
            let k = Dd::from_f64(m).sqrt();
            Kind::Reciprocal {
                core: Core::new(mu, m1),
                k,
                inv_k: mu.sqrt(),
            }
        } else {
            // m < 0: μ = −m/(1 − m), 1 − μ = 1/(1 − m).
            let one_m = Dd::sum(1.0, -m);
            let mu = Dd::from_f64(-m) / one_m;
            let m1 = Dd::from_f64(1.0) / one_m;
            Kind::Imaginary {
                core: Core::new(mu, m1),
                s: one_m.sqrt(),
            }
        };
        JacobiParam { m, kind }
    }

    /// The parameter `m`.
    pub fn m(&self) -> f64 {
        self.m
    }

    /// The real quarter period (as in [`quarter_period`]) from this module's own
    /// double-double AGM (DLMF 19.8.5), correctly rounded in practice.
    pub fn quarter_period(&self) -> f64 {
        match &self.kind {
            Kind::Nan => f64::NAN,
            Kind::Circular => std::f64::consts::FRAC_PI_2,
            Kind::Hyperbolic => f64::INFINITY,
            Kind::Core(c) => c.kk.to_f64(),
            Kind::Reciprocal { core, k, .. } => (core.kk / *k).to_f64(),
            Kind::Imaginary { core, s } => (core.kk / *s).to_f64(),
        }
    }

    /// `sn`, `cn`, `dn`, `am` at `u` (NaN for non-finite `u`).
    pub fn eval(&self, u: f64) -> Jacobi {
        if !u.is_finite() {
            return Jacobi::NAN;
        }
        match &self.kind {
            Kind::Nan => Jacobi::NAN,
            Kind::Circular => {
                let (s, c) = u.sin_cos();
                Jacobi {
                    sn: s,
                    cn: c,
                    dn: 1.0,
                    am: u,
                }
            }
            Kind::Hyperbolic => {
                // DLMF §22.5(ii) (k = 1) and am(u|1) = gd u = atan(sinh u).
                let sech = 1.0 / u.cosh();
                Jacobi {
                    sn: u.tanh(),
                    cn: sech,
                    dn: sech,
                    am: u.sinh().atan(),
                }
            }
            Kind::Core(c) => c.eval(Dd::from_f64(u)),
            Kind::Reciprocal { core, k, inv_k } => {
                let v = k.mul_f64(u);
                let (s, c, d, _) = core.eval_dd(v);
                let sn = (*inv_k * s).to_f64();
                let dn_mu = d.to_f64();
                Jacobi {
                    sn,
                    cn: dn_mu,
                    dn: c.to_f64(),
                    am: sn.atan2(dn_mu),
                }
            }
            Kind::Imaginary { core, s } => {
                let v = s.mul_f64(u);
                let (sr, cr, dr, jq, r) = core.reduced(v);
                let kp = core.kp; // = 1/√(1 − m)
                let one = Dd::from_f64(1.0);
                let (sn, cn, dn) = match r {
                    0 => ((kp * sr) / dr, cr / dr, one / dr),
                    1 => (cr, -sr, dr / kp),
                    2 => (-(kp * sr) / dr, -cr / dr, one / dr),
                    _ => (-cr, sr, dr / kp),
                };
                let (sn, cn, dn) = (sn.to_f64(), cn.to_f64(), dn.to_f64());
                let (sf, cf) = (sr.to_f64(), cr.to_f64());
                let delta = if r % 2 == 0 {
                    (kp * sr).to_f64().atan2(cf)
                } else {
                    sf.atan2(cf)
                };
                let am = (HALF_PI.mul_f64(jq) + Dd::from_f64(delta)).to_f64();
                Jacobi { sn, cn, dn, am }
            }
        }
    }
}

//! Solutions of the paper's equation (phieq),
//!
//! ```text
//! φ'' − 2iγx φ' − k² φ = 0,        x ∈ ℝ,
//! ```
//!
//! to which the paper reduces the ground-state equation `Aψ = 0` of the exotic matrix
//! harmonic oscillators (pot2) of Example 2 (substitution `ψ₁ + iψ₂ = e^{−αx²/2}φ`, with
//! `L²` eigenfunctions because every `φ` is bounded). With `z = √(iγ)·x`, `φ(x) = y(z)`
//! it is the Hermite equation `y'' − 2zy' + 2νy = 0`, `ν = ik²/(2γ)` (Weber / parabolic
//! cylinder functions, DLMF ch. 12; Whittaker & Watson ch. 16). Its even and odd solutions
//! are Kummer functions of the *imaginary* argument `iγx²` (DLMF 13.2.2):
//!
//! ```text
//! e(x) = M(−ν/2, 1/2, iγx²),        e(0) = 1, e'(0) = 0,
//! o(x) = x M((1 − ν)/2, 3/2, iγx²), o(0) = 0, o'(0) = 1,
//! ```
//!
//! and every solution is `φ = φ(0)·e + φ'(0)·o`.
//!
//! # Behaviour at large |x| (erratum E12)
//!
//! Substituting the two formal series (derived here directly from (phieq))
//!
//! ```text
//! φ₁(x) = x^ν Σₘ αₘ x^{−2m},            αₘ = αₘ₋₁ · i(ν − 2m + 2)(ν − 2m + 1)/(4γm),
//! φ₂(x) = e^{iγx²} x^{−ν−1} Σₘ βₘ x^{−2m}, βₘ = −βₘ₋₁ · i(μ − 2m + 2)(μ − 2m + 1)/(4γm),
//! ```
//!
//! (`α₀ = β₀ = 1`, `μ = −ν − 1`) gives two asymptotic solutions for `x → +∞` (cf. DLMF
//! 12.9.1–2 and 13.7.2). Because `ν` is purely imaginary, `|x^ν| = 1`: a generic solution
//! tends to a **nonzero constant modulus** `|a|` where `φ ≈ a x^ν + b e^{iγx²}x^{−ν−1}`, and
//! the one solution with `a = 0` decays like `1/|x|` — not like `|x|^{−1/2}` as the paper
//! states. For `k = 0.5`, `γ = 0.05`: `lim |e| = 35.90`, `lim |o| = 71.77` (closed forms
//! `lim|e| = e^{πc/2}√(cosh πc)`, `lim|o| = e^{πc/2}√(sinh(πc)/c)/(2√γ)`, `c = k²/(4γ)`, from
//! DLMF 13.7.2 and 5.4.3–4).
//!
//! # Method
//!
//! - `|x| ≤ x_m`: Taylor-series stepping of (phieq) in double-double arithmetic. About the
//!   point `x₀` the Taylor coefficients obey the exact recurrence
//!   `(j+2)(j+1)c_{j+2} = 2iγx₀(j+1)c_{j+1} + (k² + 2iγj)c_j` (from `x₀ = 0` this *is* the
//!   Kummer series). Steps `h = 4/(2γ|x₀| + |k| + 2√γ)` keep the growth of the terms (and so
//!   the cancellation, which for the plain Kummer series is `e^{γx²}`) bounded by `≈ e⁸`,
//!   far inside the 32 digits of double-double. [`PhiEq::new`] stores `e, e', o, o'` at the
//!   checkpoints; an evaluation takes one Taylor step from the nearest checkpoint below `|x|`.
//! - `|x| > x_m`: the asymptotic series above, with the connection coefficients of `e` and
//!   `o` found by matching values and derivatives at `x_m`, the smallest point (searched by
//!   [`PhiEq::new`]) where both optimally truncated series are good to `2⁻⁶⁰` relative with no
//!   cancellation (`x_m ≈ 30.1` for the paper's `k = 0.5`, `γ = 0.05`). Sums, connection and
//!   the phases `κ ln x` (`κ = k²/(2γ)`) and `γx²`, reduced mod 2π, are all double-double.
//! - `x < 0`: parity (`e` even, `o` odd). `γ < 0`: `φ ↦ φ̄` maps (phieq) with `γ` to `−γ`.
//!   `γ = 0`: `φ = φ(0) cosh kx + φ'(0) sinh(kx)/k`.
//!
//! # Accuracy
//!
//! Against mpmath (tests/data/special/phieq.csv: `k = 0.5, γ = 0.05` at `|x| ≤ 300`;
//! `k = 1.3, γ = 0.7`; `k = 2, γ = 0.1`; `k = 0, γ = 0.3`): `e, e', o, o'` agree with the
//! correctly rounded reference, both below and above `x_m` (largest difference 4.6e-18
//! relative to the size of the basis). Where the solutions grow first (large `κ`: `|φ|` reaches `~e^{πκ/2}` before
//! the oscillatory regime) a combination `φ(0)e + φ'(0)o` that is small there is only
//! accurate relative to that size — the conditioning of the initial-value problem itself.
//! Cost (k = 0.5, γ = 0.05): [`PhiEq::new`] ≈ 0.3 ms, one [`PhiEq::basis`] ≈ 10 µs.

use num_complex::Complex64;

use super::SpecialError;
use crate::dd::{Cdd, Dd, TWO_PI};

/// Most checkpoints [`PhiEq::new`] is willing to tabulate (≈ 13 MB). In practice the
/// solutions overflow the double range (`κ = k²/(2|γ|) ≳ 450`) before this limit is met.
pub const MAX_CHECKPOINTS: usize = 100_000;

/// Relative accuracy demanded of the asymptotic series at the matching point.
const ASYM_TOL: f64 = 8.673617379884035e-19; // 2^-60

/// The fundamental solutions of (phieq) and their derivatives at one `x`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhiBasis {
    /// The even solution `e(x)`, `e(0) = 1`, `e'(0) = 0`.
    pub e: Complex64,
    /// `e'(x)`.
    pub de: Complex64,
    /// The odd solution `o(x)`, `o(0) = 0`, `o'(0) = 1`.
    pub o: Complex64,
    /// `o'(x)`.
    pub d_o: Complex64,
}

/// Asymptotic amplitudes of a solution of (phieq) with `γ ≠ 0`:
///
/// ```text
/// φ(x) = a± |x|^ν (1 + O(x⁻²)) + b± e^{iγx²} |x|^{−ν−1} (1 + O(x⁻²)),   x → ±∞,
/// ```
///
/// `ν = ik²/(2γ)`, `|x|^ν = e^{ν ln|x|}`. Hence `|φ(x)| → |a±|` (erratum E12) and
/// `|φ'(x)| − 2|γ||b±| → 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhiAsymptotics {
    /// `a₊`, the coefficient of `x^ν` as `x → +∞`.
    pub a_plus: Complex64,
    /// `b₊`, the coefficient of the decaying solution `e^{iγx²}x^{−ν−1}` as `x → +∞`.
    pub b_plus: Complex64,
    /// `a₋`, the coefficient of `|x|^ν` as `x → −∞`.
    pub a_minus: Complex64,
    /// `b₋`, the coefficient of `e^{iγx²}|x|^{−ν−1}` as `x → −∞`.
    pub b_minus: Complex64,
}

/// The quantities of erratum E11 for a solution of (phieq) at one point (`k ≠ 0`):
/// `r = (|φ|² + |φ'|²/k²)/2`, `w = i(φφ̄' − φ'φ̄)`, `r' = 2 Re(φ̄φ')` and the conserved
/// `I = r'² + w² − 4k²r²` (the system `w' = 2γxr'`, `r'' + 2γxw − 4k²r = 0`).
///
/// Algebraically `I = −(k²|φ|² − |φ'|²)²/k² ≤ 0`: the conservation of `I` is that of
/// `k²|φ|² − |φ'|²`, whose derivative is `2 Re(φ̄'(k²φ − φ'')) = −2 Re(2iγx|φ'|²) = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RwQuantities {
    /// `r = (|φ|² + |φ'|²/k²)/2`.
    pub r: f64,
    /// `w = i(φφ̄' − φ'φ̄) = 2 Im(φ'φ̄)`.
    pub w: f64,
    /// `r' = 2 Re(φ̄φ')` (using (phieq) for `φ''`).
    pub dr: f64,
    /// `I = r'² + w² − 4k²r²`, conserved along solutions.
    pub invariant: f64,
}

/// [`RwQuantities`] from `k` and the values `(φ, φ')` at one point. `k = 0` gives
/// non-finite `r` and `I` (the definition divides by `k²`).
pub fn rw_quantities(k: f64, phi: Complex64, dphi: Complex64) -> RwQuantities {
    let k2 = k * k;
    let r = 0.5 * (phi.norm_sqr() + dphi.norm_sqr() / k2);
    let w = 2.0 * (dphi * phi.conj()).im;
    let dr = 2.0 * (phi.conj() * dphi).re;
    RwQuantities {
        r,
        w,
        dr,
        invariant: dr * dr + w * w - 4.0 * k2 * r * r,
    }
}

/// The equation (phieq) `φ'' − 2iγxφ' − k²φ = 0` for fixed real `k`, `γ`, with its
/// solutions tabulated for fast accurate evaluation at any real `x` (see the
/// [module documentation](self)).
#[derive(Clone, Debug)]
pub struct PhiEq {
    k: f64,
    gamma: f64,
    kind: Kind,
}

#[derive(Clone, Debug)]
enum Kind {
    /// `γ = 0`.
    Elementary,
    /// `γ ≠ 0`; the data are for `|γ|`, conjugated when `γ < 0`.
    Weber(Box<Weber>),
}

#[derive(Clone, Debug)]
struct Weber {
    conj: bool,
    /// `|γ|`.
    g: f64,
    /// `k²` and `|γ|` in double-double.
    k2: Dd,
    gdd: Dd,
    /// `ν = iκ`, `κ = k²/(2|γ|)`.
    nu: Complex64,
    kappa: Dd,
    /// Checkpoints `0 = x₀ < x₁ < … = x_m` and `[e, e', o, o']` there.
    xs: Vec<f64>,
    states: Vec<[Cdd; 4]>,
    x_match: f64,
    /// Most asymptotic terms needed at `x_m` (fewer suffice beyond).
    m_max: usize,
    /// `(a, b)` of `e` and of `o` at `+∞`.
    amp_e: (Cdd, Cdd),
    amp_o: (Cdd, Cdd),
}

/// How many terms the two asymptotic series (of `φ₁` and of `φ₂`) need at `x > 0` to reach
/// `tol` relative, or `None` when one of them does not reach it within `m_cap` terms, passes
/// its smallest term first, or has terms larger than `1e3·|sum|` (cancellation). A
/// double-precision scan; the sums themselves are formed by [`Weber::asym`].
fn asym_terms(nu: Complex64, g: f64, x: f64, tol: f64, m_cap: usize) -> Option<[usize; 2]> {
    let i = Complex64::i();
    let mu = -nu - 1.0;
    let x2 = x * x;
    let kappa = nu.im;
    let mut out = [0usize; 2];
    for (which, lead) in [(0usize, nu), (1usize, mu)] {
        let mut term = Complex64::new(1.0, 0.0);
        let mut s = term;
        let mut prev = 1.0f64;
        let mut ok = false;
        for m in 1..=m_cap {
            let mf = m as f64;
            let f = (lead - (2.0 * mf - 2.0)) * (lead - (2.0 * mf - 1.0)) / (4.0 * g * mf * x2);
            term *= if which == 0 { i * f } else { -i * f };
            let a = term.norm();
            if !a.is_finite() || a > 1e3 * s.norm().max(1.0) {
                return None;
            }
            s += term;
            if a <= tol * s.norm() {
                out[which] = m;
                ok = true;
                break;
            }
            // Past the smallest term without reaching tol: not good enough here.
            if a >= prev && mf >= 0.5 * kappa.abs() {
                return None;
            }
            prev = a;
        }
        if !ok {
            return None;
        }
    }
    Some(out)
}

/// `e^{ip}` for a double-double phase `p`, reduced mod 2π, in double-double.
fn cis_dd(p: Dd) -> Cdd {
    let n = (p.hi / TWO_PI.hi).round();
    let (s, c) = (p - TWO_PI.mul_f64(n)).sin_cos();
    Cdd::new(c, s)
}

impl Weber {
    /// The asymptotic solutions `(φ₁, φ₁', φ₂, φ₂')` at `x ≥ x_m`, in double-double: the
    /// term counts from [`asym_terms`] (to 2⁻⁶⁶ where reachable, else to 2⁻⁶⁰, which holds
    /// for all `x ≥ x_m`), the sums, phases and products in double-double.
    fn asym(&self, x: f64) -> [Cdd; 4] {
        let counts = asym_terms(self.nu, self.g, x, ASYM_TOL / 64.0, self.m_max)
            .or_else(|| asym_terms(self.nu, self.g, x, ASYM_TOL, 2 * self.m_max.max(4)));
        let Some(counts) = counts else {
            let n = Cdd::from_c64(Complex64::new(f64::NAN, f64::NAN));
            return [n; 4];
        };
        let x2 = Dd::prod(x, x);
        let xd = Dd::from_f64(x);
        let real = |v: f64| Cdd::new(Dd::from_f64(v), Dd::default());
        let nu = Cdd::new(Dd::default(), self.kappa);
        let mu = Cdd::new(Dd::from_f64(-1.0), -self.kappa);
        let g4x2 = self.gdd.scale(4.0) * x2;
        let mut sums = [Cdd::default(); 4];
        for (which, lead) in [(0usize, nu), (1usize, mu)] {
            let mut term = real(1.0);
            let mut s = term;
            let mut sd = lead;
            for m in 1..=counts[which] {
                let mf = m as f64;
                let a = lead - real(2.0 * mf - 2.0);
                let b = lead - real(2.0 * mf - 1.0);
                let f = (a * b).div_dd(g4x2.mul_f64(mf)).mul_i();
                term = term * if which == 0 { f } else { real(0.0) - f };
                s = s + term;
                sd = sd + term * (lead - real(2.0 * mf));
            }
            sums[2 * which] = s;
            sums[2 * which + 1] = sd;
        }
        let [s1, s1d, t, td] = sums;
        let l = self.kappa * xd.ln();
        let p1 = cis_dd(l);
        let p2 = cis_dd(self.gdd * x2 - l).div_dd(xd);
        let two_gx = self.gdd.scale(2.0).mul_f64(x);
        [
            p1 * s1,
            (p1 * s1d).div_dd(xd),
            p2 * t,
            p2 * (td.div_dd(xd) + t.mul_dd(two_gx).mul_i()),
        ]
    }

    /// One Taylor step of length `h` from `x0` for both solutions in `y = [e, e', o, o']`.
    fn step(&self, x0: f64, h: Dd, y: &[Cdd; 4], tol: f64) -> [Cdd; 4] {
        if h.hi == 0.0 {
            return *y;
        }
        let p = self.gdd.mul_f64(2.0 * x0) * h; // 2γx₀h
        let hh = h * h;
        let kq = self.k2 * hh; // k²h²
        let gq = self.gdd.scale(2.0) * hh; // 2γh²
                                           // d_j = c_j h^j for the two solutions.
        let mut d = [[y[0], y[1].mul_dd(h)], [y[2], y[3].mul_dd(h)]];
        let mut f = [d[0][0] + d[0][1], d[1][0] + d[1][1]];
        let mut fd = [d[0][1], d[1][1]];
        let mut scale = d[0][0].l1() + d[0][1].l1() + d[1][0].l1() + d[1][1].l1();
        let mut small_run = 0;
        for j in 0..600usize {
            let jf = j as f64;
            let denom = (jf + 2.0) * (jf + 1.0);
            let gqj = gq.mul_f64(jf);
            let mut mag = 0.0;
            for s in 0..2 {
                let [dj, dj1] = d[s];
                let t1 = dj1.mul_dd(p.mul_f64(jf + 1.0)).mul_i();
                let t2 = dj.mul_dd(kq) + dj.mul_dd(gqj).mul_i();
                let dn = (t1 + t2).div_f64(denom);
                f[s] = f[s] + dn;
                fd[s] = fd[s]
                    + Cdd {
                        re: dn.re.mul_f64(jf + 2.0),
                        im: dn.im.mul_f64(jf + 2.0),
                    };
                d[s] = [dj1, dn];
                mag += dn.l1();
            }
            scale = scale.max(mag);
            if mag <= tol * scale {
                small_run += 1;
                if small_run >= 2 && j >= 4 {
                    break;
                }
            } else {
                small_run = 0;
            }
        }
        [f[0], fd[0].div_dd(h), f[1], fd[1].div_dd(h)]
    }

    /// `[e, e', o, o']` at `x ≥ 0`, for `|γ|`.
    fn basis_pos(&self, x: f64) -> [Complex64; 4] {
        if x <= self.x_match {
            let idx = self.xs.partition_point(|&c| c <= x).saturating_sub(1);
            let x0 = self.xs[idx];
            let y = self.step(x0, Dd::sum(x, -x0), &self.states[idx], 1e-21);
            [y[0].to_c64(), y[1].to_c64(), y[2].to_c64(), y[3].to_c64()]
        } else {
            let [p1, dp1, p2, dp2] = self.asym(x);
            let (ae, be) = self.amp_e;
            let (ao, bo) = self.amp_o;
            [
                ae * p1 + be * p2,
                ae * dp1 + be * dp2,
                ao * p1 + bo * p2,
                ao * dp1 + bo * dp2,
            ]
            .map(Cdd::to_c64)
        }
    }
}

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

impl PhiEq {
    /// Set up (phieq) for the given `k` and `γ` (any finite reals; only `k²` matters).
    ///
    /// For `γ ≠ 0` this tabulates the basis at about `(γx_m² + (|k| + 2√|γ|)x_m)/4`
    /// checkpoints (≈ 17 for the paper's `k = 0.5, γ = 0.05`; cost well under a millisecond
    /// there) and finds the connection to the asymptotic solutions.
    ///
    /// # Errors
    /// [`SpecialError::NonFinite`] for NaN/∞ `k` or `γ`; [`SpecialError::TooManySteps`] when
    /// `κ = k²/(2|γ|)` is so large that more than [`MAX_CHECKPOINTS`] checkpoints would be
    /// needed; [`SpecialError::Overflow`] when the solutions outgrow the double range (they
    /// reach `~e^{πκ/2}` before oscillating, so this happens for `κ ≳ 450`).
    pub fn new(k: f64, gamma: f64) -> Result<PhiEq, SpecialError> {
        if !k.is_finite() {
            return Err(SpecialError::NonFinite {
                name: "k",
                value: k,
            });
        }
        if !gamma.is_finite() {
            return Err(SpecialError::NonFinite {
                name: "gamma",
                value: gamma,
            });
        }
        if gamma == 0.0 {
            return Ok(PhiEq {
                k,
                gamma,
                kind: Kind::Elementary,
            });
        }
        let g = gamma.abs();
        let kabs = k.abs();
        let k2 = Dd::prod(k, k);
        let gdd = Dd::from_f64(g);
        let kappa = k2 / gdd.scale(2.0);
        let nu = c(0.0, kappa.to_f64());
        if !nu.im.is_finite() {
            return Err(SpecialError::TooManySteps {
                k,
                gamma,
                steps: usize::MAX,
                limit: MAX_CHECKPOINTS,
            });
        }
        // The matching point: smallest x (on a 1.5 % grid) where both asymptotic series
        // converge to 2^-60 without cancellation.
        let mut x_match = (38.0 / g).sqrt();
        let mut m_max = 0;
        let mut found = false;
        for _ in 0..4000 {
            let cap = (4.0 * g * x_match * x_match + 2.0 * nu.im + 64.0).min(1e6) as usize;
            if let Some(used) = asym_terms(nu, g, x_match, ASYM_TOL, cap) {
                m_max = used[0].max(used[1]) + 8;
                found = true;
                break;
            }
            x_match *= 1.015;
        }
        let est_steps = (g * x_match * x_match + (kabs + 2.0 * g.sqrt()) * x_match) / 4.0;
        if !found || est_steps.is_nan() || est_steps >= MAX_CHECKPOINTS as f64 {
            let steps = if est_steps.is_finite() {
                est_steps as usize
            } else {
                usize::MAX
            };
            return Err(SpecialError::TooManySteps {
                k,
                gamma,
                steps,
                limit: MAX_CHECKPOINTS,
            });
        }
        let mut w = Weber {
            conj: gamma < 0.0,
            g,
            k2,
            gdd,
            nu,
            kappa,
            xs: Vec::new(),
            states: Vec::new(),
            x_match,
            m_max,
            amp_e: (Cdd::default(), Cdd::default()),
            amp_o: (Cdd::default(), Cdd::default()),
        };
        // Checkpoints by Taylor stepping in double-double.
        let one = Cdd::from_c64(c(1.0, 0.0));
        let zero = Cdd::default();
        let mut y = [one, zero, zero, one];
        let mut x = 0.0f64;
        w.xs.push(x);
        w.states.push(y);
        let sg = 2.0 * g.sqrt();
        while x < x_match {
            let h = 4.0 / (2.0 * g * x + kabs + sg);
            let xn = if x + 1.5 * h >= x_match {
                x_match
            } else {
                x + h
            };
            y = w.step(x, Dd::sum(xn, -x), &y, 1e-34);
            if !y.iter().all(|v| v.l1().is_finite()) {
                return Err(SpecialError::Overflow { k, gamma, x });
            }
            x = xn;
            w.xs.push(x);
            w.states.push(y);
        }
        // Connection coefficients: [φ₁ φ₂; φ₁' φ₂'] (a, b)ᵀ = (f, f')ᵀ at x_m.
        let [p1, dp1, p2, dp2] = w.asym(x_match);
        let wr = p1 * dp2 - p2 * dp1;
        let solve = |f: Cdd, df: Cdd| ((f * dp2 - p2 * df) / wr, (p1 * df - dp1 * f) / wr);
        w.amp_e = solve(y[0], y[1]);
        w.amp_o = solve(y[2], y[3]);
        let amps = [w.amp_e.0, w.amp_e.1, w.amp_o.0, w.amp_o.1];
        if !amps.iter().all(|v| v.l1().is_finite()) {
            return Err(SpecialError::Overflow {
                k,
                gamma,
                x: x_match,
            });
        }
        Ok(PhiEq {
            k,
            gamma,
            kind: Kind::Weber(Box::new(w)),
        })
    }

    /// The parameter `k` as given.
    pub fn k(&self) -> f64 {
        self.k
    }

    /// The parameter `γ` as given.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// The Hermite-equation index `ν = ik²/(2γ)` of the reduction `z = √(iγ)x` (`None` for
    /// `γ = 0`).
    pub fn nu(&self) -> Option<Complex64> {
        match self.kind {
            Kind::Elementary => None,
            _ => Some(c(0.0, self.k * self.k / (2.0 * self.gamma))),
        }
    }

    /// The matching point `x_m` beyond which the asymptotic expansions are used (`None` for
    /// `γ = 0`).
    pub fn matching_point(&self) -> Option<f64> {
        match &self.kind {
            Kind::Elementary => None,
            Kind::Weber(w) => Some(w.x_match),
        }
    }

    /// The even and odd fundamental solutions `e`, `o` and their derivatives at `x`
    /// (NaN for non-finite `x`). For `γ = 0`: `e = cosh kx`, `o = sinh(kx)/k` (`x` at `k = 0`).
    pub fn basis(&self, x: f64) -> PhiBasis {
        if !x.is_finite() {
            let n = c(f64::NAN, f64::NAN);
            return PhiBasis {
                e: n,
                de: n,
                o: n,
                d_o: n,
            };
        }
        match &self.kind {
            Kind::Elementary => {
                let ka = self.k.abs();
                let (e, de, o, d_o) = if ka == 0.0 {
                    (1.0, 0.0, x, 1.0)
                } else {
                    let (s, ch) = ((ka * x).sinh(), (ka * x).cosh());
                    (ch, ka * s, s / ka, ch)
                };
                PhiBasis {
                    e: c(e, 0.0),
                    de: c(de, 0.0),
                    o: c(o, 0.0),
                    d_o: c(d_o, 0.0),
                }
            }
            Kind::Weber(w) => {
                let [mut e, mut de, mut o, mut d_o] = w.basis_pos(x.abs());
                if x < 0.0 {
                    de = -de;
                    o = -o;
                }
                if w.conj {
                    e = e.conj();
                    de = de.conj();
                    o = o.conj();
                    d_o = d_o.conj();
                }
                PhiBasis { e, de, o, d_o }
            }
        }
    }

    /// The solution with initial data `φ(0) = phi0`, `φ'(0) = dphi0`, at `x`: returns
    /// `(φ(x), φ'(x))`. The paper's figure uses `k = 0.5`, `γ = 0.05` and the data `(1, 0)`,
    /// `(0, 1)`, `(i, 0)`, `(0, i)`.
    pub fn solution(&self, phi0: Complex64, dphi0: Complex64, x: f64) -> (Complex64, Complex64) {
        let b = self.basis(x);
        (phi0 * b.e + dphi0 * b.o, phi0 * b.de + dphi0 * b.d_o)
    }

    /// The amplitudes of [`PhiAsymptotics`] for the solution with data `(phi0, dphi0)`
    /// (`None` for `γ = 0`, where solutions grow like `e^{|k||x|}`).
    pub fn asymptotics(&self, phi0: Complex64, dphi0: Complex64) -> Option<PhiAsymptotics> {
        let Kind::Weber(w) = &self.kind else {
            return None;
        };
        let (mut ae, mut be) = (w.amp_e.0.to_c64(), w.amp_e.1.to_c64());
        let (mut ao, mut bo) = (w.amp_o.0.to_c64(), w.amp_o.1.to_c64());
        if w.conj {
            ae = ae.conj();
            be = be.conj();
            ao = ao.conj();
            bo = bo.conj();
        }
        Some(PhiAsymptotics {
            a_plus: phi0 * ae + dphi0 * ao,
            b_plus: phi0 * be + dphi0 * bo,
            a_minus: phi0 * ae - dphi0 * ao,
            b_minus: phi0 * be - dphi0 * bo,
        })
    }

    /// Initial data `(φ(0), φ'(0))`, of unit Euclidean norm, of the solution that decays
    /// like `1/|x|` as `x → +∞` (`plus = true`) or `x → −∞` (`plus = false`): the one with
    /// `a± = 0` (erratum E12). It is unique up to a factor, and it does not decay at the
    /// other end (its `a∓ = ∓2a_e a_o/‖·‖ ≠ 0`). `None` for `γ = 0`.
    pub fn decaying_data(&self, plus: bool) -> Option<(Complex64, Complex64)> {
        let a1 = self.asymptotics(c(1.0, 0.0), c(0.0, 0.0))?.a_plus; // a of e
        let a2 = self.asymptotics(c(0.0, 0.0), c(1.0, 0.0))?.a_plus; // a of o
                                                                     // a₊ = φ0 a_e + φ0' a_o = 0, a₋ = φ0 a_e − φ0' a_o = 0.
        let (p, dp) = if plus { (a2, -a1) } else { (a2, a1) };
        let n = (p.norm_sqr() + dp.norm_sqr()).sqrt();
        Some((p / n, dp / n))
    }
}

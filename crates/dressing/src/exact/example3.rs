//! Example 3 of the paper: the symmetric reduction (symv) of (vxx) and the special solutions
//! (FB) of (fbtop) with α = 0, for `C⁻¹ = diag(1, γ)`, `V = [[f, g], [g, h]]`.
//!
//! With this C, (vxx) `V''C⁻¹ + C⁻¹V'' = 2[V', [V, C⁻¹]]` is the system
//! `f'' = 2(1 − γ)gg'`, `h'' = 2(1 − γ⁻¹)gg'`, `g'' = 2(1 − γ)/(1 + γ)·g(h' − f')`.
//!
//! - [`SnPotential`]: the elliptic solution and its potential (e3:u) `U = 2V'`, with
//!   `g = √(−γ) k sn(x)/(1 − γ)`, `f = −γ(x − Ɛ(x))/(1 − γ)`,
//!   `h = (x − Ɛ(x) − (1 + k²)(1 + γ)x/2)/(1 − γ)` (`Ɛ(x) = ∫₀ˣ dn²`, so that `k²∫sn² = x − Ɛ`),
//!   the state (F, B) of (FB), the printed curve `R(λ, μ)` and the ψ₁ formula. Real for γ < 0
//!   (erratum E13); for γ > 0 the off-diagonal entries are imaginary.
//! - [`Soliton`]: the printed "k = 1" soliton-like potential (real for γ > 0), its own (vxx)
//!   solution `g = √γ sech x/(1 − γ)`, `V' = U/2` with the same C (so its (F, B) come from (FB)
//!   too), the reducible curve and the two explicit ψ. By erratum E13 it is the k → 0 limit
//!   of `−U(ix + K + iK')` of (e3:u), conjugated by `diag(1, −1)`.
//!
//! Named problems (see [`problems`]): `"sn-potential"` and `"soliton"` build
//! [`NamedSystem::Potential`]; `"sn-chain"` and `"soliton-chain"` build [`NamedSystem::Chain`]
//! with the state (FB) at x = `x0`.

use super::{param, ExactError, NamedProblem, NamedSystem, Param};
use crate::chain::{Chain, ChainState};
use crate::linalg::CMat;
use crate::special::{am, quarter_period, JacobiParam};
use crate::spectral::Potential;
use num_complex::Complex64;
use std::collections::BTreeMap;
use std::ops::{Add, Div, Mul, Neg, Sub};
use std::sync::Arc;

type C64 = Complex64;

fn c(re: f64) -> C64 {
    C64::new(re, 0.0)
}

/// A value with its first two derivatives in x (exact second-order forward differentiation).
#[derive(Debug, Clone, Copy)]
struct Jet {
    v: C64,
    d: C64,
    dd: C64,
}

impl Jet {
    fn cst(v: C64) -> Jet {
        Jet {
            v,
            d: c(0.0),
            dd: c(0.0),
        }
    }
    fn scale(self, a: C64) -> Jet {
        Jet {
            v: self.v * a,
            d: self.d * a,
            dd: self.dd * a,
        }
    }
    fn exp(self) -> Jet {
        let e = self.v.exp();
        Jet {
            v: e,
            d: e * self.d,
            dd: e * (self.dd + self.d * self.d),
        }
    }
}

impl Add for Jet {
    type Output = Jet;
    fn add(self, o: Jet) -> Jet {
        Jet {
            v: self.v + o.v,
            d: self.d + o.d,
            dd: self.dd + o.dd,
        }
    }
}
impl Sub for Jet {
    type Output = Jet;
    fn sub(self, o: Jet) -> Jet {
        Jet {
            v: self.v - o.v,
            d: self.d - o.d,
            dd: self.dd - o.dd,
        }
    }
}
impl Neg for Jet {
    type Output = Jet;
    fn neg(self) -> Jet {
        self.scale(c(-1.0))
    }
}
impl Mul for Jet {
    type Output = Jet;
    fn mul(self, o: Jet) -> Jet {
        Jet {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
            dd: self.dd * o.v + self.d * o.d * 2.0 + self.v * o.dd,
        }
    }
}
impl Div for Jet {
    type Output = Jet;
    fn div(self, o: Jet) -> Jet {
        let q = self.v / o.v;
        let qd = (self.d - q * o.d) / o.v;
        let qdd = (self.dd - qd * o.d * 2.0 - q * o.dd) / o.v;
        Jet {
            v: q,
            d: qd,
            dd: qdd,
        }
    }
}

/// The quantities of (FB) for a solution of (vxx) with `C⁻¹ = diag(1, γ)`, V symmetric, given
/// the jets of g and of V' (only these enter F and B).
struct FbJets {
    /// F12, F21.
    f12: Jet,
    f21: Jet,
    /// B as 2×2 jets.
    b: [[Jet; 2]; 2],
}

fn fb_jets(gamma: f64, g: Jet, vp: [[Jet; 2]; 2]) -> FbJets {
    // C = diag(1, 1/γ): (CVC⁻¹)_12 = γ g, (CVC⁻¹)_21 = g/γ; the diagonal cancels in F.
    let f12 = g.scale(c(gamma - 1.0));
    let f21 = g.scale(c(1.0 / gamma - 1.0));
    let ff = f12 * f21; // F² = ff·I
    let b = [
        [vp[0][0].scale(c(2.0)) - ff, vp[0][1].scale(c(gamma + 1.0))],
        [
            vp[1][0].scale(c(1.0 / gamma + 1.0)),
            vp[1][1].scale(c(2.0)) - ff,
        ],
    ];
    FbJets { f12, f21, b }
}

fn jets_to_state(j: &FbJets, deriv: bool) -> ChainState {
    let pick = |x: Jet| if deriv { x.d } else { x.v };
    let f = CMat::from_row_slice(2, 2, &[c(0.0), pick(j.f12), pick(j.f21), c(0.0)]);
    let b = CMat::from_fn(2, 2, |i, k| pick(j.b[i][k]));
    ChainState { f, b }
}

/// 𝓛 + λ and 𝓐 entries needed for the kernel vector: returns (𝓛11 + λ, 𝓛12, 𝓐11, 𝓐12) as jets,
/// with 𝓛 = μ²C² − μ(CF + FC) − B and 𝓐 = F − μC (lax), C = diag(1, 1/γ).
fn lax_entries(gamma: f64, j: &FbJets, lambda: C64, mu: C64) -> (Jet, Jet, Jet, Jet) {
    let l11 = Jet::cst(mu * mu + lambda) - j.b[0][0];
    let l12 = j.f12.scale(-mu * (1.0 + 1.0 / gamma)) - j.b[0][1];
    let a11 = Jet::cst(-mu);
    let a12 = j.f12;
    (l11, l12, a11, a12)
}

/// The ratio r = ψ₂/ψ₁ of the kernel vector of 𝓛(μ) + λI, as a jet: from the first row,
/// `r = −(𝓛₁₁ + λ)/𝓛₁₂` (as printed), or, where that row is small (both entries nearly
/// vanish and the quotient loses digits), from the second, `r = −𝓛₂₁/(𝓛₂₂ + λ)`; on the curve
/// the two agree.
fn kernel_ratio(gamma: f64, j: &FbJets, lambda: C64, mu: C64) -> Jet {
    let (l11, l12, _, _) = lax_entries(gamma, j, lambda, mu);
    let l21 = j.f21.scale(-mu * (1.0 + 1.0 / gamma)) - j.b[1][0];
    let l22 = Jet::cst(mu * mu / (gamma * gamma) + lambda) - j.b[1][1];
    if l11.v.norm() + l12.v.norm() >= l21.v.norm() + l22.v.norm() {
        -(l11 / l12)
    } else {
        -(l21 / l22)
    }
}

/// ψ/ψ₁ = (1, r) and w = ψ₁'/ψ₁ from 𝓛, 𝓐 (lax), and the residual of
/// `v'' + 2wv' + (w' + w²)v − (U − λ)v` (that is, of −ψ'' + Uψ − λψ divided by ψ₁).
fn psi_residual(gamma: f64, j: &FbJets, u: [[Jet; 2]; 2], lambda: C64, mu: C64) -> f64 {
    let (_, _, a11, a12) = lax_entries(gamma, j, lambda, mu);
    let r = kernel_ratio(gamma, j, lambda, mu);
    let w = -(a11 + a12 * r);
    let v = [Jet::cst(c(1.0)), r];
    let mut res = 0.0f64;
    let mut scale = 0.0f64;
    for i in 0..2 {
        let uv = u[i][0].v * v[0].v + u[i][1].v * v[1].v;
        let lhs = v[i].dd + w.v * v[i].d * 2.0 + (w.d + w.v * w.v) * v[i].v;
        let rhs = uv - lambda * v[i].v;
        res = res.max((lhs - rhs).norm());
        scale = scale
            .max(v[i].dd.norm())
            .max((w.v * v[i].d).norm())
            .max(((w.d + w.v * w.v) * v[i].v).norm())
            .max((u[i][0].v * v[0].v).norm() + (u[i][1].v * v[1].v).norm())
            .max((lambda * v[i].v).norm());
    }
    res / scale.max(f64::MIN_POSITIVE)
}

fn check_gamma(gamma: f64) -> Result<(), ExactError> {
    if !gamma.is_finite() || gamma == 0.0 || gamma == 1.0 || gamma == -1.0 {
        return Err(ExactError::Parameter {
            name: "gamma",
            value: gamma,
            reason: "γ must be finite and ≠ 0, ±1 (C⁻¹ = diag(1, γ) must exist and satisfy \
                     (nondeg))"
                .to_string(),
        });
    }
    Ok(())
}

fn diag_c(gamma: f64) -> CMat {
    CMat::from_row_slice(2, 2, &[c(1.0), c(0.0), c(0.0), c(1.0 / gamma)])
}

fn make_chain(gamma: f64) -> Result<Chain, ExactError> {
    Chain::new(diag_c(gamma), c(0.0)).map_err(|e| ExactError::Other(e.to_string()))
}

/// The elliptic solution of (vxx) with `C⁻¹ = diag(1, γ)` and its potential (e3:u)
/// `U = (1/(1 − γ)) [[−2γk²s², 2√(−γ)ks'], [2√(−γ)ks', 2k²s² − (1 + k²)(1 + γ)]]`,
/// `s = sn(x, k)` (parameter m = k²).
#[derive(Debug, Clone)]
pub struct SnPotential {
    k: f64,
    gamma: f64,
    jp: JacobiParam,
}

impl SnPotential {
    /// The potential (e3:u) for modulus k ≥ 0 (any finite k; k = 1 gives the tanh kink) and
    /// γ ≠ 0, ±1. Real for γ < 0 (erratum E13).
    pub fn new(k: f64, gamma: f64) -> Result<Self, ExactError> {
        if !(k.is_finite() && k >= 0.0) {
            return Err(ExactError::Parameter {
                name: "k",
                value: k,
                reason: "the modulus k of sn(x, k) in (e3:u) must be finite and ≥ 0".to_string(),
            });
        }
        check_gamma(gamma)?;
        Ok(SnPotential {
            k,
            gamma,
            jp: JacobiParam::new(k * k),
        })
    }

    /// The modulus k of (e3:u).
    pub fn k(&self) -> f64 {
        self.k
    }

    /// The parameter γ of `C⁻¹ = diag(1, γ)` (Example 3).
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// `√(−γ)` of (e3:u) (principal branch; imaginary for γ > 0).
    pub fn sqrt_minus_gamma(&self) -> C64 {
        c(-self.gamma).sqrt()
    }

    /// The matrix `C = diag(1, 1/γ)` of Example 3.
    pub fn c(&self) -> CMat {
        diag_c(self.gamma)
    }

    /// The chain (fbtop) with this C and α = 0, of which [`SnPotential::chain_state`] is a
    /// solution.
    pub fn chain(&self) -> Result<Chain, ExactError> {
        make_chain(self.gamma)
    }

    /// `(s, s', s'')` with `s = sn(x, k)`, `s'' = −(1 + k²)s + 2k²s³`.
    fn s_jet(&self, x: f64) -> Jet {
        let j = self.jp.eval(x);
        let k2 = self.k * self.k;
        Jet {
            v: c(j.sn),
            d: c(j.cn * j.dn),
            dd: c(-(1.0 + k2) * j.sn + 2.0 * k2 * j.sn.powi(3)),
        }
    }

    fn g_and_vp(&self, x: f64) -> (Jet, [[Jet; 2]; 2], Jet) {
        let s = self.s_jet(x);
        let k = self.k;
        let gm = self.gamma;
        let inv = 1.0 / (1.0 - gm);
        let g = s.scale(self.sqrt_minus_gamma() * (k * inv));
        let s2 = s * s;
        // V' = U/2 and its derivative: V'_11 = −γk²s²/(1−γ), V'_12 = g',
        // V'_22 = (k²s² − (1+k²)(1+γ)/2)/(1−γ).
        let v11 = s2.scale(c(-gm * k * k * inv));
        let v22 = s2.scale(c(k * k * inv)) - Jet::cst(c((1.0 + k * k) * (1.0 + gm) * 0.5 * inv));
        // derivative jets of g (shifted by one order): g' = (g.d, g.dd, g''').
        let s3 = -(1.0 + k * k) * s.d + 6.0 * k * k * s.v * s.v * s.d;
        let gp = Jet {
            v: g.d,
            d: g.dd,
            dd: s3 * self.sqrt_minus_gamma() * (k * inv),
        };
        (g, [[v11, gp], [gp, v22]], s)
    }

    /// The matrix V of (vxx) at x: `f = −γ(x − Ɛ(x))/(1 − γ)`, `g = √(−γ)k sn x/(1 − γ)`,
    /// `h = (x − Ɛ(x) − (1 + k²)(1 + γ)x/2)/(1 − γ)`, with `Ɛ(x) = E(am x | k²)` the Jacobi
    /// epsilon function; normalised by `f(0) = h(0) = 0` (the diagonal constants drop out of
    /// (vxx) and (FB)). `V' = U/2`. Errors if the elliptic integral cannot be evaluated.
    pub fn v(&self, x: f64) -> Result<CMat, ExactError> {
        let m = self.k * self.k;
        let eps = if m == 0.0 {
            x
        } else {
            ellip::ellipeinc(am(x, m), m).map_err(|e| {
                ExactError::Other(format!("Jacobi epsilon at x = {x}, m = {m}: {e:?}"))
            })?
        };
        let gm = self.gamma;
        let inv = 1.0 / (1.0 - gm);
        let f = -gm * (x - eps) * inv;
        let h = (x - eps - (1.0 + m) * (1.0 + gm) * x * 0.5) * inv;
        let g = self.sqrt_minus_gamma() * (self.k * self.jp.eval(x).sn * inv);
        Ok(CMat::from_row_slice(2, 2, &[c(f), g, g, c(h)]))
    }

    /// `V'(x) = U(x)/2` (e3:u).
    pub fn v_prime(&self, x: f64) -> CMat {
        self.eval(x) * c(0.5)
    }

    /// `V''(x) = U'(x)/2`.
    pub fn v_second(&self, x: f64) -> CMat {
        let (_, vp, _) = self.g_and_vp(x);
        CMat::from_fn(2, 2, |i, j| vp[i][j].d)
    }

    /// The state (FB) `F = CVC⁻¹ − V`, `B = CV'C⁻¹ + V' − F²` at x, a solution of (fbtop)
    /// with α = 0 whose potential `F² − F' + B` is `U = 2V'` (e3:u).
    pub fn chain_state(&self, x: f64) -> ChainState {
        let (g, vp, _) = self.g_and_vp(x);
        jets_to_state(&fb_jets(self.gamma, g, vp), false)
    }

    /// The exact x-derivative (F', B') of [`SnPotential::chain_state`].
    pub fn chain_state_derivative(&self, x: f64) -> ChainState {
        let (g, vp, _) = self.g_and_vp(x);
        jets_to_state(&fb_jets(self.gamma, g, vp), true)
    }

    /// The printed spectral curve of Example 3,
    /// `R = (1−γ)²(γ²λ² + μ⁴) + (1+k²)(1−γ²)γ²(λ + μ²) + (1−γ)(1−γ+γ²−γ³)λμ² + k²γ²(1+γ)²`;
    /// it equals `γ²(1 − γ)² det(𝓛(μ) + λI)` (specC) for the state (FB).
    pub fn curve_printed(&self, lambda: C64, mu: C64) -> C64 {
        let g = self.gamma;
        let k2 = self.k * self.k;
        let m2 = mu * mu;
        (g * g * lambda * lambda + m2 * m2) * (1.0 - g).powi(2)
            + (lambda + m2) * ((1.0 + k2) * (1.0 - g * g) * g * g)
            + lambda * m2 * ((1.0 - g) * (1.0 - g + g * g - g * g * g))
            + c(k2 * g * g * (1.0 + g).powi(2))
    }

    /// The four μ with `R(λ, μ) = 0` for the given λ (R is a quadratic in μ²).
    pub fn mu_on_curve(&self, lambda: C64) -> [C64; 4] {
        let g = self.gamma;
        let k2 = self.k * self.k;
        let a = c((1.0 - g).powi(2));
        let b = lambda * ((1.0 - g) * (1.0 - g + g * g - g * g * g))
            + c((1.0 + k2) * (1.0 - g * g) * g * g);
        let cc = lambda * lambda * ((1.0 - g).powi(2) * g * g)
            + lambda * ((1.0 + k2) * (1.0 - g * g) * g * g)
            + c(k2 * g * g * (1.0 + g).powi(2));
        // Stable quadratic formula in z = μ², then two Newton steps on R(λ, μ) in μ.
        let disc = (b * b - a * cc * 4.0).sqrt();
        let q = if (b.conj() * disc).re >= 0.0 {
            (b + disc) * -0.5
        } else {
            (b - disc) * -0.5
        };
        let z1 = q / a;
        let z2 = if q.norm() > 0.0 { cc / q } else { c(0.0) };
        let newton = |z: C64| {
            let mut m = z.sqrt();
            for _ in 0..2 {
                let m2 = m * m;
                let f = a * m2 * m2 + b * m2 + cc;
                let df = (a * m2 * 4.0 + b * 2.0) * m;
                if df.norm() > 0.0 {
                    m -= f / df;
                }
            }
            m
        };
        let (m1, m2) = (newton(z1), newton(z2));
        [m1, -m1, m2, -m2]
    }

    /// The printed ψ₁ equation of Example 3:
    /// `ψ₁'/ψ₁ = (γμs' + k²γs³ + (1−γ)/(1+γ)(γλ − μ²)s) / (γs' + (γ−1)μs)` at (λ, μ) on the
    /// curve.
    pub fn psi1_log_derivative(&self, x: f64, lambda: C64, mu: C64) -> C64 {
        let s = self.s_jet(x);
        let g = self.gamma;
        let k2 = self.k * self.k;
        let num = mu * g * s.d.re
            + c(k2 * g * s.v.re.powi(3))
            + (lambda * g - mu * mu) * ((1.0 - g) / (1.0 + g) * s.v.re);
        let den = c(g * s.d.re) + mu * ((g - 1.0) * s.v.re);
        num / den
    }

    /// `ψ₁'/ψ₁ = −(𝓐₁₁ − 𝓐₁₂(𝓛₁₁ + λ)/𝓛₁₂)` computed from the Lax matrices (lax) of the
    /// state (FB) (the general form of the printed formula).
    pub fn psi1_log_derivative_lax(&self, x: f64, lambda: C64, mu: C64) -> C64 {
        let (g, vp, _) = self.g_and_vp(x);
        let j = fb_jets(self.gamma, g, vp);
        let (l11, l12, a11, a12) = lax_entries(self.gamma, &j, lambda, mu);
        -(a11.v - a12.v * l11.v / l12.v)
    }

    /// The kernel vector `(1, −(𝓛₁₁ + λ)/𝓛₁₂)` of `𝓛(μ) + λI` at x, so that
    /// `ψ = ψ₁(x)·kernel_vector(x)` (Example 3); where the first row of `𝓛 + λ` nearly
    /// vanishes the same ratio is taken from the second row, `−𝓛₂₁/(𝓛₂₂ + λ)`.
    pub fn kernel_vector(&self, x: f64, lambda: C64, mu: C64) -> [C64; 2] {
        let (g, vp, _) = self.g_and_vp(x);
        let j = fb_jets(self.gamma, g, vp);
        [c(1.0), kernel_ratio(self.gamma, &j, lambda, mu).v]
    }

    /// Relative residual at x of `−ψ'' + Uψ = λψ` for `ψ = ψ₁(1, r)` ([`SnPotential::kernel_vector`]) with
    /// `ψ₁'/ψ₁ = −(𝓐₁₁ + 𝓐₁₂r)` from (lax), computed with exact derivatives (divided by ψ₁, so no quadrature
    /// is needed).
    pub fn psi_residual(&self, x: f64, lambda: C64, mu: C64) -> f64 {
        let (g, vp, _) = self.g_and_vp(x);
        let j = fb_jets(self.gamma, g, vp);
        let u = [
            [vp[0][0].scale(c(2.0)), vp[0][1].scale(c(2.0))],
            [vp[1][0].scale(c(2.0)), vp[1][1].scale(c(2.0))],
        ];
        psi_residual(self.gamma, &j, u, lambda, mu)
    }
}

impl Potential for SnPotential {
    fn dim(&self) -> usize {
        2
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        let (_, vp, _) = self.g_and_vp(x);
        for i in 0..2 {
            for j in 0..2 {
                out[(i, j)] = vp[i][j].v * 2.0;
            }
        }
    }
    /// `4K(k²)` (s' = cn·dn has period 4K), none at k = 1.
    fn period(&self) -> Option<f64> {
        let t = quarter_period(self.k * self.k);
        if t.is_finite() {
            Some(4.0 * t)
        } else {
            None
        }
    }
    fn is_real(&self) -> bool {
        self.gamma < 0.0 || self.k == 0.0
    }
    fn is_symmetric(&self) -> bool {
        true
    }
}

/// Which of the two printed ψ of the soliton-like potential (Example 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolitonBranch {
    /// `ψ = e^{νx}((γ−1)ν − γ tanh x, −√γ sech x)`, `ν² = −λ` (the factor μ² + λ of the
    /// curve).
    First,
    /// `ψ = e^{νx}(sech x, (γ² + (1−γ)²λ − sech²x)/(√γ((γ−1)ν − tanh x)))`,
    /// `ν² = (1+γ)/(1−γ) − λ`.
    Second,
}

/// The soliton-like potential of Example 3 (printed "k = 1" case),
/// `U = (1/((1 − γ)cosh²x)) [[2γ, −2√γ sinh x], [−2√γ sinh x, (1 + γ)cosh²x − 2]]`, real for
/// γ > 0. It is `U = 2V'` for the (vxx) solution `g = √γ sech x/(1 − γ)` with the same
/// `C⁻¹ = diag(1, γ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Soliton {
    gamma: f64,
}

impl Soliton {
    /// The soliton-like potential for γ > 0, γ ≠ 1 (erratum E13: γ < 0 makes √γ
    /// imaginary).
    pub fn new(gamma: f64) -> Result<Self, ExactError> {
        check_gamma(gamma)?;
        if gamma < 0.0 {
            return Err(ExactError::Parameter {
                name: "gamma",
                value: gamma,
                reason: "the soliton-like potential of Example 3 is real only for γ > 0 \
                         (erratum E13)"
                    .to_string(),
            });
        }
        Ok(Soliton { gamma })
    }

    /// γ.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// `C = diag(1, 1/γ)`.
    pub fn c(&self) -> CMat {
        diag_c(self.gamma)
    }

    /// The chain (fbtop) with α = 0 solved by [`Soliton::chain_state`].
    pub fn chain(&self) -> Result<Chain, ExactError> {
        make_chain(self.gamma)
    }

    /// Jets of (tanh x, sech x).
    fn th_sech(x: f64) -> (Jet, Jet) {
        let t = x.tanh();
        let s = 1.0 / x.cosh();
        let th = Jet {
            v: c(t),
            d: c(s * s),
            dd: c(-2.0 * s * s * t),
        };
        let se = Jet {
            v: c(s),
            d: c(-s * t),
            dd: c(s * t * t - s * s * s),
        };
        (th, se)
    }

    fn g_and_vp(&self, x: f64) -> (Jet, [[Jet; 2]; 2]) {
        let gm = self.gamma;
        let inv = 1.0 / (1.0 - gm);
        let (th, se) = Self::th_sech(x);
        let sq = gm.sqrt();
        let g = se.scale(c(sq * inv));
        let se2 = se * se;
        let v11 = se2.scale(c(gm * inv));
        let v12 = -(th * se).scale(c(sq * inv));
        let v22 = Jet::cst(c((1.0 + gm) * 0.5 * inv)) - se2.scale(c(inv));
        (g, [[v11, v12], [v12, v22]])
    }

    /// The state (FB) at x for `g = √γ sech x/(1 − γ)`, `V' = U/2`: a solution of (fbtop)
    /// with α = 0 whose potential is this U.
    pub fn chain_state(&self, x: f64) -> ChainState {
        let (g, vp) = self.g_and_vp(x);
        jets_to_state(&fb_jets(self.gamma, g, vp), false)
    }

    /// The exact derivative (F', B') of [`Soliton::chain_state`].
    pub fn chain_state_derivative(&self, x: f64) -> ChainState {
        let (g, vp) = self.g_and_vp(x);
        jets_to_state(&fb_jets(self.gamma, g, vp), true)
    }

    /// The printed reducible curve `(μ² + λ)(μ² + γ²(λ − (1+γ)/(1−γ)))`; it equals
    /// `γ² det(𝓛(μ) + λI)` (specC) for the state (FB).
    pub fn curve_printed(&self, lambda: C64, mu: C64) -> C64 {
        let g = self.gamma;
        (mu * mu + lambda) * (mu * mu + (lambda - (1.0 + g) / (1.0 - g)) * (g * g))
    }

    /// The ν of a branch: `ν² = −λ` (first) or `ν² = (1+γ)/(1−γ) − λ` (second), principal
    /// root; `−ν` works as well.
    pub fn nu(&self, lambda: C64, branch: SolitonBranch) -> C64 {
        match branch {
            SolitonBranch::First => (-lambda).sqrt(),
            SolitonBranch::Second => (c((1.0 + self.gamma) / (1.0 - self.gamma)) - lambda).sqrt(),
        }
    }

    /// The spectral parameter μ of the branch's ψ as a Baker–Akhiezer vector of the state
    /// (FB): `μ = ν` (first, on `μ² + λ = 0`) or `μ = γν` (second, on
    /// `μ² + γ²(λ − (1+γ)/(1−γ)) = 0`); then `(𝓛(μ) + λ)ψ = 0` and `ψ' = −𝓐ψ` (lax).
    pub fn mu(&self, nu: C64, branch: SolitonBranch) -> C64 {
        match branch {
            SolitonBranch::First => nu,
            SolitonBranch::Second => nu * self.gamma,
        }
    }

    fn psi_jets(&self, x: f64, lambda: C64, nu: C64, branch: SolitonBranch) -> [Jet; 2] {
        let gm = self.gamma;
        let sq = gm.sqrt();
        let (th, se) = Self::th_sech(x);
        let e = Jet {
            v: nu * x,
            d: nu,
            dd: c(0.0),
        }
        .exp();
        match branch {
            SolitonBranch::First => [
                e * (Jet::cst(nu * (gm - 1.0)) - th.scale(c(gm))),
                e * se.scale(c(-sq)),
            ],
            SolitonBranch::Second => {
                let num = Jet::cst(lambda * (1.0 - gm).powi(2) + gm * gm) - se * se;
                let den = (Jet::cst(nu * (gm - 1.0)) - th).scale(c(sq));
                [e * se, e * (num / den)]
            }
        }
    }

    /// The printed ψ of the branch at x with its exact first and second derivatives:
    /// `[ψ, ψ', ψ'']`. Any ν with the branch's ν² (see [`Soliton::nu`]). Errors where the
    /// second branch's denominator `(γ − 1)ν − tanh x` vanishes or the result is not finite.
    pub fn psi(
        &self,
        x: f64,
        lambda: C64,
        nu: C64,
        branch: SolitonBranch,
    ) -> Result<[[C64; 2]; 3], ExactError> {
        let p = self.psi_jets(x, lambda, nu, branch);
        let out = [[p[0].v, p[1].v], [p[0].d, p[1].d], [p[0].dd, p[1].dd]];
        if out
            .iter()
            .flatten()
            .all(|z| z.re.is_finite() && z.im.is_finite())
        {
            Ok(out)
        } else {
            Err(ExactError::Other(format!(
                "soliton ψ ({branch:?}) is not finite at x = {x}, λ = {lambda}, ν = {nu}"
            )))
        }
    }

    /// Relative residual `|−ψ'' + Uψ − λψ| / scale` of the printed ψ at x (exact derivatives;
    /// the scale is the largest of |ψ''|, Σ_j|U_ij ψ_j|, |λψ|).
    pub fn psi_residual(
        &self,
        x: f64,
        lambda: C64,
        nu: C64,
        branch: SolitonBranch,
    ) -> Result<f64, ExactError> {
        let p = self.psi(x, lambda, nu, branch)?;
        let u = self.eval(x);
        let mut res = 0.0f64;
        let mut scale = 0.0f64;
        for i in 0..2 {
            let up = u[(i, 0)] * p[0][0] + u[(i, 1)] * p[0][1];
            res = res.max((-p[2][i] + up - lambda * p[0][i]).norm());
            scale = scale
                .max(p[2][i].norm())
                .max((u[(i, 0)] * p[0][0]).norm() + (u[(i, 1)] * p[0][1]).norm())
                .max((lambda * p[0][i]).norm());
        }
        Ok(res / scale.max(f64::MIN_POSITIVE))
    }
}

impl Potential for Soliton {
    fn dim(&self) -> usize {
        2
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        let (_, vp) = self.g_and_vp(x);
        for i in 0..2 {
            for j in 0..2 {
                out[(i, j)] = vp[i][j].v * 2.0;
            }
        }
    }
    fn period(&self) -> Option<f64> {
        None
    }
    fn is_real(&self) -> bool {
        true
    }
    fn is_symmetric(&self) -> bool {
        true
    }
}

const SN_PARAMS: &[Param] = &[
    Param {
        name: "k",
        default: 0.5,
        doc: "modulus k of s = sn(x, k) in (e3:u), k ≥ 0",
    },
    Param {
        name: "gamma",
        default: -0.5,
        doc: "γ of C⁻¹ = diag(1, γ); γ < 0 for a real potential (erratum E13), γ ≠ −1",
    },
];

const SN_CHAIN_PARAMS: &[Param] = &[
    Param {
        name: "k",
        default: 0.5,
        doc: "modulus k of s = sn(x, k) in (e3:u), k ≥ 0",
    },
    Param {
        name: "gamma",
        default: -0.5,
        doc: "γ of C⁻¹ = diag(1, γ); γ < 0 for a real state (erratum E13), γ ≠ −1",
    },
    Param {
        name: "x0",
        default: 0.0,
        doc: "the point x where the state (FB) is taken",
    },
];

const SOLITON_PARAMS: &[Param] = &[Param {
    name: "gamma",
    default: 0.5,
    doc: "γ > 0, γ ≠ 1, of C⁻¹ = diag(1, γ) (erratum E13)",
}];

const SOLITON_CHAIN_PARAMS: &[Param] = &[
    Param {
        name: "gamma",
        default: 0.5,
        doc: "γ > 0, γ ≠ 1, of C⁻¹ = diag(1, γ) (erratum E13)",
    },
    Param {
        name: "x0",
        default: 0.0,
        doc: "the point x where the state (FB) is taken",
    },
];

fn real_sn(given: &BTreeMap<String, f64>, params: &[Param]) -> Result<SnPotential, ExactError> {
    let k = param(given, params, "k");
    let gamma = param(given, params, "gamma");
    if gamma >= 0.0 {
        return Err(ExactError::Parameter {
            name: "gamma",
            value: gamma,
            reason: "(e3:u) is real only for γ < 0 (erratum E13); use \"soliton\" for γ > 0"
                .to_string(),
        });
    }
    SnPotential::new(k, gamma)
}

fn finite_x0(given: &BTreeMap<String, f64>, params: &[Param]) -> Result<f64, ExactError> {
    let x0 = param(given, params, "x0");
    if x0.is_finite() {
        Ok(x0)
    } else {
        Err(ExactError::Parameter {
            name: "x0",
            value: x0,
            reason: "must be finite".to_string(),
        })
    }
}

fn build_sn(given: &BTreeMap<String, f64>) -> Result<NamedSystem, ExactError> {
    Ok(NamedSystem::Potential(Arc::new(real_sn(given, SN_PARAMS)?)))
}

fn build_sn_chain(given: &BTreeMap<String, f64>) -> Result<NamedSystem, ExactError> {
    let p = real_sn(given, SN_CHAIN_PARAMS)?;
    let x0 = finite_x0(given, SN_CHAIN_PARAMS)?;
    Ok(NamedSystem::Chain(p.chain()?, p.chain_state(x0)))
}

fn build_soliton(given: &BTreeMap<String, f64>) -> Result<NamedSystem, ExactError> {
    let s = Soliton::new(param(given, SOLITON_PARAMS, "gamma"))?;
    Ok(NamedSystem::Potential(Arc::new(s)))
}

fn build_soliton_chain(given: &BTreeMap<String, f64>) -> Result<NamedSystem, ExactError> {
    let s = Soliton::new(param(given, SOLITON_CHAIN_PARAMS, "gamma"))?;
    let x0 = finite_x0(given, SOLITON_CHAIN_PARAMS)?;
    Ok(NamedSystem::Chain(s.chain()?, s.chain_state(x0)))
}

/// The named problems of Example 3: `"sn-potential"` (e3:u) and `"soliton"` as potentials,
/// `"sn-chain"` (FB) and `"soliton-chain"` (vxx) as chains (fbtop) with α = 0.
pub fn problems() -> Vec<NamedProblem> {
    vec![
        NamedProblem {
            name: "sn-potential",
            label: "(e3:u)",
            summary: "Example 3: the sn-potential U = 2V' of the reduction (symv), real for γ < 0",
            params: SN_PARAMS,
            build: build_sn,
        },
        NamedProblem {
            name: "sn-chain",
            label: "(FB)",
            summary: "Example 3: the state (FB) of (fbtop), α = 0, C = diag(1, 1/γ), giving (e3:u)",
            params: SN_CHAIN_PARAMS,
            build: build_sn_chain,
        },
        NamedProblem {
            name: "soliton",
            label: "(vxx)",
            summary: "Example 3: the soliton-like potential with reducible curve, real for γ > 0",
            params: SOLITON_PARAMS,
            build: build_soliton,
        },
        NamedProblem {
            name: "soliton-chain",
            label: "(vxx)",
            summary: "Example 3: the state (FB) of (fbtop) whose potential is the soliton",
            params: SOLITON_CHAIN_PARAMS,
            build: build_soliton_chain,
        },
    ]
}

//! Lax data of the chain and the top: the Lax matrix (lax), the spectral-curve polynomial
//! (specC), and the first integrals.
//!
//! For the period-one chain (fbtop), `𝓛(μ) = μ²C² − μ(CF + FC) − B` and `𝓐 = F − μC` satisfy
//! `𝓛' = [𝓛, 𝓐] − 2μαC` (PQfb, with the sign of erratum E10). The spectral curve (specC) is
//! `det(𝓛(μ) + λI) = 0`; as a polynomial it is `Σ c_ab μ^a λ^b` with `a ≤ 2(d − b)`, and the
//! top coefficients `c_{2(d−b), b}` (including `c_{0,d} = 1`) depend on C only.
//!
//! **Which quantities are invariant.**
//! - α = 0: every coefficient `c_ab` (𝓛 evolves by conjugation), and the linear integrals
//!   `tr(C^k F)`.
//! - any α: `B' = [B, F]` is isospectral, so the coefficients `c_{0,b}` (the characteristic
//!   polynomial of B) are invariant; and from (fbtop), `tr(C^k F') = α tr(C^k)` for every
//!   integer k, so `tr(C^k F) − αx tr(C^k)` is invariant (k = 0: `tr F − αd·x`, which is the
//!   paper's `tr F − 2αx` for d = 2; k = 1: `tr CF − αx tr C`). The other coefficients
//!   change: `d/dx det(𝓛 + λ) = −2αμ tr(adj(𝓛 + λ) C)`; in particular `c_{1,d−1} = −2 tr CF`
//!   and `c_{2d−1,0} = −2 det(C²) tr(C⁻¹F)` grow linearly in x.
//! - the top (Bog2), via (redtop): the Hamiltonian `H = ½ tr MΩ − tr PJ`, the Casimirs
//!   `tr P^k`, and the coefficients `c_ab`; those with odd a vanish identically (for the top
//!   `det 𝓛(−μ) = det 𝓛(μ)ᵀ`) and are not listed.
//!
//! **Relative drift.** Each [`Invariant`] carries a `scale`: the size of the terms whose sum
//! forms it (for curve coefficients, the Cauchy bound `max|det| / (r_μ^a r_λ^b)` on the
//! interpolation torus). The drift of an invariant is `|I(x) − I(x₀)| / |I(x₀)|`, except when
//! `|I(x₀)|` is below `1e-13 · scale`, that is zero to round-off, when it is measured against
//! the scale.

use crate::chain::{Chain, ChainState};
use crate::linalg::CMat;
use crate::satellite::{Satellite, SatelliteState};
use crate::top::{Top, TopState};
use num_complex::Complex64;
use std::f64::consts::PI;

/// The Lax matrix (lax) `𝓛(μ) = μ²C² − μ(CF + FC) − B`, stored by its three coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct LaxMatrix {
    /// `C²`, the coefficient of μ².
    pub c2: CMat,
    /// `−(CF + FC)`, the coefficient of μ.
    pub c1: CMat,
    /// `−B`, the constant term.
    pub c0: CMat,
}

impl LaxMatrix {
    /// Build 𝓛(μ) of (lax) from C, F and B.
    pub fn new(c: &CMat, f: &CMat, b: &CMat) -> Self {
        LaxMatrix {
            c2: c * c,
            c1: -(c * f + f * c),
            c0: -b.clone(),
        }
    }

    /// Dimension d.
    pub fn dim(&self) -> usize {
        self.c2.nrows()
    }

    /// 𝓛(μ).
    pub fn eval(&self, mu: Complex64) -> CMat {
        &self.c2 * (mu * mu) + &self.c1 * mu + &self.c0
    }

    /// The 2d roots μ of the curve (specC) `det(𝓛(μ) + λI) = 0` at a given λ, as the
    /// eigenvalues of the companion linearisation `[[0, I], [−C⁻²(c₀ + λ), −C⁻²c₁]]` of the
    /// quadratic eigenproblem (C invertible; a singular C is reported as degenerate).
    pub fn mu_roots(
        &self,
        lambda: Complex64,
    ) -> Result<Vec<Complex64>, crate::linalg::LinalgError> {
        let d = self.dim();
        let c2inv =
            self.c2
                .clone()
                .try_inverse()
                .ok_or(crate::linalg::LinalgError::Degenerate {
                    i: 1,
                    j: 1,
                    ci: Complex64::new(0.0, 0.0),
                    cj: Complex64::new(0.0, 0.0),
                    tol: 0.0,
                })?;
        let right = -(&c2inv * &self.c1);
        let mut c0 = self.c0.clone();
        for i in 0..d {
            c0[(i, i)] += lambda;
        }
        let lower = -(&c2inv * &c0);
        let mut k = CMat::zeros(2 * d, 2 * d);
        for i in 0..d {
            k[(i, d + i)] = Complex64::new(1.0, 0.0);
            for j in 0..d {
                k[(d + i, j)] = lower[(i, j)];
                k[(d + i, d + j)] = right[(i, j)];
            }
        }
        crate::linalg::eigenvalues(&k)
    }
}

/// The d×d potential (ufb) `U = F² − F' + B` of the Schrödinger operator `L = −D² + U` of a
/// chain state, given F' (for (fbtop), [`crate::chain::Chain::derivative`]).
pub fn chain_potential(f: &CMat, df: &CMat, b: &CMat) -> CMat {
    f * f - df + b
}

/// A complex column vector.
pub type CVec = nalgebra::DVector<Complex64>;

/// The block Lax pair (UFf1) of (fbtop) at λ, from the period-one form of (UFf):
/// `Û = [[0, I], [U − λ, 0]]` and `L̂ = [[C⁻¹F, C⁻¹], [C⁻¹(F² + B − λ), C⁻¹F]]` (2d×2d), with
/// U of (ufb) (C⁻¹ exists under (nondeg)). For α = 0 they satisfy `L̂' = [Û, L̂]`, the commutativity (dub1)
/// `[D − Û, L̂] = 0`; [`BlockLax::derivative`] gives L̂' from (fbtop) to compare. And
/// `det(L̂ − μ) = det(𝓛(μ) + λ) / det(C)²` for every μ and λ ([`BlockLax::char_det`]): the
/// curve of (dub1) is the spectral curve (specC).
#[derive(Debug, Clone, PartialEq)]
pub struct BlockLax {
    /// `Û` of (UFf1).
    pub u_hat: CMat,
    /// `L̂` of (UFf1).
    pub l_hat: CMat,
    /// `C⁻¹`.
    c_inv: CMat,
    lambda: Complex64,
}

fn blocks(tl: &CMat, tr: &CMat, bl: &CMat, br: &CMat) -> CMat {
    let d = tl.nrows();
    let mut m = CMat::zeros(2 * d, 2 * d);
    m.view_mut((0, 0), (d, d)).copy_from(tl);
    m.view_mut((0, d), (d, d)).copy_from(tr);
    m.view_mut((d, 0), (d, d)).copy_from(bl);
    m.view_mut((d, d), (d, d)).copy_from(br);
    m
}

impl BlockLax {
    /// Û and L̂ of (UFf1) for the chain's C, a state (F, B) and λ (F' from (fbtop)).
    pub fn new(chain: &mut Chain, s: &ChainState, lambda: Complex64) -> Self {
        let d = chain.dim();
        let c_inv = chain.c_inverse();
        let df = chain.derivative(s).f;
        let id = CMat::identity(d, d);
        let lam = &id * lambda;
        let u = chain_potential(&s.f, &df, &s.b);
        let u_hat = blocks(&CMat::zeros(d, d), &id, &(&u - &lam), &CMat::zeros(d, d));
        let cf = &c_inv * &s.f;
        let low = &c_inv * (&s.f * &s.f + &s.b - &lam);
        let l_hat = blocks(&cf, &c_inv, &low, &cf);
        BlockLax {
            u_hat,
            l_hat,
            c_inv,
            lambda,
        }
    }

    /// `L̂'` along a solution of (fbtop): `[[C⁻¹F', 0], [C⁻¹(F'F + FF' + B'), C⁻¹F']]` from
    /// the state and its derivative (F', B').
    pub fn derivative(&self, s: &ChainState, ds: &ChainState) -> CMat {
        let d = s.f.nrows();
        let cf = &self.c_inv * &ds.f;
        let low = &self.c_inv * (&ds.f * &s.f + &s.f * &ds.f + &ds.b);
        blocks(&cf, &CMat::zeros(d, d), &low, &cf)
    }

    /// The commutator `[Û, L̂]` of (UFf1), which L̂' equals for α = 0.
    pub fn commutator(&self) -> CMat {
        &self.u_hat * &self.l_hat - &self.l_hat * &self.u_hat
    }

    /// `det(L̂ − μI)`.
    pub fn char_det(&self, mu: Complex64) -> Complex64 {
        let n = self.l_hat.nrows();
        (&self.l_hat - CMat::identity(n, n) * mu).determinant()
    }

    /// The λ these matrices were built at.
    pub fn lambda(&self) -> Complex64 {
        self.lambda
    }
}

/// The commutator of `L = −D² + U` (U of (ufb)) with `A = C⁻¹(D + F)` of (Nov2) (Lemma 1 for
/// the top, where C = J and F = Ω) is the first-order operator `[L, A] = K₁D + K₀` with
/// `K₁ = UC⁻¹ − C⁻¹U − 2C⁻¹F'` and `K₀ = UC⁻¹F − C⁻¹FU − C⁻¹(F'' + U')`,
/// `U' = F'F + FF' − F'' + B'`. Along (fbtop), `K₁ = −2αC⁻¹`; for α = 0 both vanish: the
/// chain is the Novikov equation `[L, A] = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct NovikovCommutator {
    /// The coefficient of D.
    pub k1: CMat,
    /// The coefficient of the identity.
    pub k0: CMat,
    /// The size of the terms that form K₁ and K₀ (for relative residuals).
    pub scale: f64,
}

impl NovikovCommutator {
    /// `[L, A]` at a state of (fbtop), with the derivatives from (fbtop)
    /// ([`Chain::derivative`], [`Chain::second_derivative`]).
    pub fn new(chain: &mut Chain, s: &ChainState) -> Self {
        let c_inv = chain.c_inverse();
        let ds = chain.derivative(s);
        let dds = chain.second_derivative(s);
        let u = chain_potential(&s.f, &ds.f, &s.b);
        let du = &ds.f * &s.f + &s.f * &ds.f - &dds.f + &ds.b;
        let uc = &u * &c_inv;
        let cu = &c_inv * &u;
        let cdf = &c_inv * &ds.f * Complex64::new(2.0, 0.0);
        let k1 = &uc - &cu - &cdf;
        let ucf = &uc * &s.f;
        let cfu = &c_inv * &s.f * &u;
        let rest = &c_inv * (&dds.f + &du);
        let k0 = &ucf - &cfu - &rest;
        let scale = [&uc, &cu, &cdf, &ucf, &cfu, &rest]
            .iter()
            .map(|m| m.norm())
            .fold(0.0, f64::max);
        NovikovCommutator { k1, k0, scale }
    }

    /// `[L, A]ψ = K₁ψ' + K₀ψ` for a vector function given by its value and derivative.
    pub fn apply(&self, psi: &CVec, dpsi: &CVec) -> CVec {
        &self.k1 * dpsi + &self.k0 * psi
    }

    /// `max(‖K₁‖, ‖K₀‖) / scale` (Frobenius norms): rounding level where (Nov2) holds.
    pub fn relative_residual(&self) -> f64 {
        self.k1.norm().max(self.k0.norm()) / self.scale.max(f64::MIN_POSITIVE)
    }
}

/// The polynomial `det(𝓛(μ) + λI)` of the spectral curve (specC), with exact degrees:
/// degree 2d in μ and d in λ, and `c_ab = 0` for `a > 2(d − b)`.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralCurve {
    d: usize,
    /// `coeffs[b][a]` is the coefficient of `μ^a λ^b`, `a ≤ 2(d − b)`.
    coeffs: Vec<Vec<Complex64>>,
    bound: f64,
    r_mu: f64,
    r_lambda: f64,
}

impl SpectralCurve {
    /// Compute the coefficients by evaluating the determinant on a torus of
    /// (2d+1)×(d+1) points `μ = r_μ e^{2πi p/(2d+1)}`, `λ = r_λ e^{2πi q/(d+1)}` and
    /// inverting the discrete Fourier transform; exact for these degrees up to round-off.
    /// The radii are set from the sizes of C², CF + FC and B so that the terms of the
    /// polynomial are of comparable size on the torus.
    pub fn new(l: &LaxMatrix) -> Self {
        let d = l.dim();
        let n2 = l.c2.norm().max(f64::MIN_POSITIVE);
        let n1 = l.c1.norm();
        let n0 = l.c0.norm();
        // λ-scale: the larger of ‖B‖ and the λ at which the μ-terms balance; μ-scale from
        // μ²‖C²‖ ~ λ. Both fall back to 1 for a zero matrix.
        let r_lambda = n0.max(n1 * n1 / (4.0 * n2));
        let r_lambda = if r_lambda.is_finite() && r_lambda > 1e-150 {
            r_lambda
        } else {
            1.0
        };
        let r_mu = (r_lambda / n2).sqrt();
        let r_mu = if r_mu.is_finite() && r_mu > 1e-150 {
            r_mu
        } else {
            1.0
        };
        let nm = 2 * d + 1;
        let nl = d + 1;
        let mut vals = vec![vec![Complex64::new(0.0, 0.0); nl]; nm];
        let mut bound = 0.0f64;
        for (p, row) in vals.iter_mut().enumerate() {
            let mu = Complex64::from_polar(r_mu, 2.0 * PI * p as f64 / nm as f64);
            let lm = l.eval(mu);
            for (q, v) in row.iter_mut().enumerate() {
                let lambda = Complex64::from_polar(r_lambda, 2.0 * PI * q as f64 / nl as f64);
                let mut m = lm.clone();
                for i in 0..d {
                    m[(i, i)] += lambda;
                }
                *v = m.determinant();
                bound = bound.max(v.norm());
            }
        }
        let mut coeffs = vec![Vec::new(); nl];
        for (b, cb) in coeffs.iter_mut().enumerate() {
            for a in 0..=2 * (d - b) {
                let mut s = Complex64::new(0.0, 0.0);
                for (p, row) in vals.iter().enumerate() {
                    for (q, v) in row.iter().enumerate() {
                        let phase =
                            -2.0 * PI * ((p * a) as f64 / nm as f64 + (q * b) as f64 / nl as f64);
                        s += v * Complex64::from_polar(1.0, phase);
                    }
                }
                let scale = (nm * nl) as f64 * r_mu.powi(a as i32) * r_lambda.powi(b as i32);
                cb.push(s / scale);
            }
        }
        SpectralCurve {
            d,
            coeffs,
            bound,
            r_mu,
            r_lambda,
        }
    }

    /// The curve of the chain state (F, B) with matrix C.
    pub fn of_chain(c: &CMat, s: &ChainState) -> Self {
        Self::new(&LaxMatrix::new(c, &s.f, &s.b))
    }

    /// Dimension d.
    pub fn dim(&self) -> usize {
        self.d
    }

    /// The coefficient of `μ^a λ^b` (zero outside the support `a ≤ 2(d − b)`).
    pub fn coeff(&self, a: usize, b: usize) -> Complex64 {
        if b > self.d || a > 2 * (self.d - b) {
            Complex64::new(0.0, 0.0)
        } else {
            self.coeffs[b][a]
        }
    }

    /// The Cauchy bound `max|det| / (r_μ^a r_λ^b)` for the coefficient of `μ^a λ^b`: the scale
    /// of its round-off.
    pub fn coeff_scale(&self, a: usize, b: usize) -> f64 {
        self.bound / (self.r_mu.powi(a as i32) * self.r_lambda.powi(b as i32))
    }

    /// Whether `c_ab` depends on C only (`a = 2(d − b)`).
    pub fn depends_on_c_only(&self, a: usize, b: usize) -> bool {
        a == 2 * (self.d - b)
    }

    /// Evaluate the polynomial at (μ, λ).
    pub fn eval(&self, mu: Complex64, lambda: Complex64) -> Complex64 {
        let mut s = Complex64::new(0.0, 0.0);
        let mut lb = Complex64::new(1.0, 0.0);
        for cb in &self.coeffs {
            let mut t = Complex64::new(0.0, 0.0);
            for c in cb.iter().rev() {
                t = t * mu + c;
            }
            s += t * lb;
            lb *= lambda;
        }
        s
    }
}

/// A named first integral with its value and the scale of its round-off.
#[derive(Debug, Clone, PartialEq)]
pub struct Invariant {
    /// Name, e.g. `"tr(C F) - alpha*x*tr(C)"` or `"c[mu^2 lambda^1]"`.
    pub name: String,
    /// Value (complex for the chain, real for the top and satellite).
    pub value: Complex64,
    /// Size of the terms whose sum forms the value.
    pub scale: f64,
}

impl Invariant {
    fn new(name: impl Into<String>, value: Complex64, scale: f64) -> Self {
        Invariant {
            name: name.into(),
            value,
            scale,
        }
    }

    /// The denominator of the relative drift: `|value|`, or `scale` when the value is zero to
    /// round-off (below `1e-13 · scale`); 1 if both vanish.
    pub fn drift_denominator(&self) -> f64 {
        let v = self.value.norm();
        let den = if v > 1e-13 * self.scale {
            v
        } else {
            self.scale
        };
        if den > 0.0 && den.is_finite() {
            den
        } else {
            1.0
        }
    }

    /// Change from this (initial) value to `now` relative to the size of the terms that form
    /// the invariant, `max(|I(x₀)|, scale)`: the measure against which an integrator's error is
    /// judged (an invariant small by cancellation would inflate [`Invariant::rel_change`]).
    pub fn change_vs_size(&self, now: Complex64) -> f64 {
        (now - self.value).norm() / self.value.norm().max(self.scale).max(f64::MIN_POSITIVE)
    }

    /// Relative change from this (initial) value to `now` (see the module docs).
    pub fn rel_change(&self, now: Complex64) -> f64 {
        (now - self.value).norm() / self.drift_denominator()
    }
}

fn curve_name(a: usize, b: usize) -> String {
    format!("c[mu^{a} lambda^{b}]")
}

/// Largest dimension for which the spectral-curve coefficients are listed among the
/// invariants by default ((2d+1)(d+1) determinants per evaluation).
pub const CURVE_MAX_DIM: usize = 8;

/// First integrals of the chain (fbtop) at the point x (see the module docs for which hold):
/// the linear integrals `tr(C^k F) − αx tr(C^k)` (k = 0..d−1), and the curve coefficients —
/// all state-dependent ones when α = 0, those of μ⁰ (spec B) otherwise — if `with_curve`.
pub fn chain_invariants(
    c: &CMat,
    alpha: Complex64,
    x: f64,
    s: &ChainState,
    with_curve: bool,
) -> Vec<Invariant> {
    let d = c.nrows();
    let mut out = Vec::new();
    let mut ck = CMat::identity(d, d);
    for k in 0..d {
        let t = (&ck * &s.f).trace();
        let trc = ck.trace();
        let shift = alpha * x * trc;
        let name = match k {
            0 => "tr(F) - alpha*d*x".to_string(),
            1 => "tr(C F) - alpha*x*tr(C)".to_string(),
            _ => format!("tr(C^{k} F) - alpha*x*tr(C^{k})"),
        };
        out.push(Invariant::new(
            name,
            t - shift,
            ck.norm() * s.f.norm() + shift.norm(),
        ));
        ck = &ck * c;
    }
    if with_curve {
        let curve = SpectralCurve::of_chain(c, s);
        let zero_alpha = alpha == Complex64::new(0.0, 0.0);
        for b in 0..d {
            for a in 0..2 * (d - b) {
                if zero_alpha || a == 0 {
                    out.push(Invariant::new(
                        curve_name(a, b),
                        curve.coeff(a, b),
                        curve.coeff_scale(a, b),
                    ));
                }
            }
        }
    }
    out
}

/// First integrals of the top (Bog2): H, the Casimirs `tr P^k`, and, if `with_curve`, the
/// nonzero state-dependent curve coefficients `c_ab` with a > 0 even (via (redtop));
/// when the frame g is carried (`g' = gΩ`), the orthogonality defect ‖gᵀg − I‖ (value 0
/// ideally) and the entries `(gPgᵀ)_ij`, i ≤ j, of P in the space frame, which are constant
/// (P is carried by the body: `(gPgᵀ)' = g(ΩP + P' − PΩ)gᵀ = 0` by (Bog2)).
pub fn top_invariants(top: &Top, s: &TopState, with_curve: bool) -> Vec<Invariant> {
    let d = top.dim();
    let mut out = vec![Invariant::new(
        "H",
        Complex64::new(top.hamiltonian(s), 0.0),
        top.hamiltonian_scale(s),
    )];
    let pn = s.p.norm();
    for (k, v) in top.casimirs(s).into_iter().enumerate() {
        out.push(Invariant::new(
            format!("tr(P^{})", k + 1),
            Complex64::new(v, 0.0),
            pn.powi(k as i32 + 1),
        ));
    }
    if with_curve {
        let (c, cs) = top.to_chain(s);
        let curve = SpectralCurve::of_chain(&c, &cs);
        for b in 0..d {
            for a in (2..2 * (d - b)).step_by(2) {
                let v = curve.coeff(a, b);
                // real for the top: the imaginary part is round-off
                out.push(Invariant::new(
                    curve_name(a, b),
                    Complex64::new(v.re, 0.0),
                    curve.coeff_scale(a, b),
                ));
            }
        }
    }
    if let Some(g) = &s.g {
        out.push(Invariant::new(
            "|g^T g - I|",
            Complex64::new(Top::frame_defect(g), 0.0),
            1.0,
        ));
        let space = g * &s.p * g.transpose();
        for i in 0..d {
            for k in i..d {
                out.push(Invariant::new(
                    format!("(g P g^T)_{}_{}", i + 1, k + 1),
                    Complex64::new(space[(i, k)], 0.0),
                    pn.max(f64::MIN_POSITIVE),
                ));
            }
        }
    }
    out
}

/// First integrals of the satellite (Bel): `|p_a|²` for each point mass, then those of its
/// matrix form (Bog2) (see [`top_invariants`]).
pub fn satellite_invariants(
    sat: &Satellite,
    s: &SatelliteState,
    with_curve: bool,
) -> Vec<Invariant> {
    let mut out: Vec<Invariant> =
        s.p.iter()
            .enumerate()
            .map(|(a, p)| {
                let v = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
                Invariant::new(format!("|p_{}|^2", a + 1), Complex64::new(v, 0.0), v)
            })
            .collect();
    let (top, ts) = sat.to_top(s);
    out.extend(top_invariants(&top, &ts, with_curve));
    out
}

/// The genus of the spectral curve (specC) `det(𝓛(μ) + λI) = 0` with its finite branch points,
/// by Riemann–Hurwitz for the 2d-sheeted projection to the λ-plane:
/// `g = 1 − 2d + (B_fin + B_∞)/2`.
///
/// `B_fin` is the number of zeros of the discriminant `D(λ) = Π_{i<j} (μ_i(λ) − μ_j(λ))²` of
/// the roots μ, counted by the argument principle (the winding number of D on a circle far
/// outside them, sampled at `steps` points); the roots come from the linearisation of the
/// quadratic eigenproblem (C invertible). `B_∞ = d`: for λ → ∞ the roots pair as
/// μ ≈ ±i√λ/c_k, each pair ramified once at infinity (for distinct eigenvalues c_k of C).
/// For generic data the zeros of D are simple branch points and the count gives the genus,
/// which the paper states is (d − 1)² (after (specC)). Returns `(genus, B_fin)`.
pub fn curve_genus(
    l: &LaxMatrix,
    steps: usize,
) -> Result<(f64, usize), crate::linalg::LinalgError> {
    let d = l.dim();
    let n = 2 * d;
    let disc = |lambda: Complex64| -> Result<Complex64, crate::linalg::LinalgError> {
        let mu = l.mu_roots(lambda)?;
        let mut p = Complex64::new(1.0, 0.0);
        for i in 0..n {
            for j in i + 1..n {
                p *= (mu[i] - mu[j]) * (mu[i] - mu[j]);
            }
        }
        Ok(p)
    };
    // a circle far outside the branch points: their size is set by ‖B‖ and ‖CF + FC‖²/‖C²‖,
    // and grows with d (a factor 50 d² covers every case tried up to d = 4; a larger circle
    // only needs the phase of D, which winds ~2d² times, to be resolved by the samples)
    let radius =
        50.0 * (1.0 + l.c0.norm() + l.c1.norm().powi(2) / l.c2.norm()) * (d as f64).powi(2);
    let steps = steps.max(1000);
    let mut winding = 0.0;
    let mut prev = disc(Complex64::new(radius, 0.0))?;
    for k in 1..=steps {
        let th = 2.0 * PI * k as f64 / steps as f64;
        let cur = disc(Complex64::from_polar(radius, th))?;
        winding += (cur / prev).arg();
        prev = cur;
    }
    let b_fin = (winding / (2.0 * PI)).round().max(0.0) as usize;
    let genus = 1.0 - n as f64 + (b_fin + d) as f64 / 2.0;
    Ok((genus, b_fin))
}

/// The rank of the differentials of the first integrals of the top (Bog2) at a state: the
/// Jacobian of [`top_invariants`] (H, the Casimirs `tr P^k`, the curve coefficients) with
/// respect to the d² coordinates `Ω_ij` (i < j) and `P_ij` (i ≤ j), by central differences
/// with steps `1e-5 (1 + |coordinate|)` (the integrals are polynomials, so the error is
/// ~1e-10 of the largest derivative), and its singular values in decreasing order. The
/// common level sets near a point of rank r have dimension `d² − r`; for an integrable top
/// on so(d) ⋉ Sym(d) r = d + (d² − d)/2 (d Casimirs and half the leaf dimension), leaving
/// Liouville tori of dimension (d² − d)/2.
pub fn invariant_rank(top: &Top, s: &TopState) -> (usize, Vec<f64>) {
    let d = top.dim();
    let mut coords: Vec<(bool, usize, usize)> = Vec::new();
    for i in 0..d {
        for j in (i + 1)..d {
            coords.push((true, i, j));
        }
    }
    for i in 0..d {
        for j in i..d {
            coords.push((false, i, j));
        }
    }
    let values = |st: &TopState| -> Vec<f64> {
        top_invariants(top, st, true)
            .iter()
            .map(|v| v.value.re)
            .collect()
    };
    let n_inv = values(s).len();
    let mut jac = nalgebra::DMatrix::<f64>::zeros(n_inv, coords.len());
    for (col, &(is_omega, i, j)) in coords.iter().enumerate() {
        let shifted = |delta: f64| {
            let mut st = s.clone();
            let m = if is_omega { &mut st.omega } else { &mut st.p };
            m[(i, j)] += delta;
            if i != j {
                m[(j, i)] += if is_omega { -delta } else { delta };
            }
            st
        };
        let x = if is_omega {
            s.omega[(i, j)]
        } else {
            s.p[(i, j)]
        };
        let h = 1e-5 * (1.0 + x.abs());
        let (vp, vm) = (values(&shifted(h)), values(&shifted(-h)));
        for r in 0..n_inv {
            jac[(r, col)] = (vp[r] - vm[r]) / (2.0 * h);
        }
    }
    // each row scaled to unit size, so that integrals of high degree do not dominate
    for mut row in jac.row_iter_mut() {
        let n = row.norm();
        if n > 0.0 {
            row /= n;
        }
    }
    let mut sv: Vec<f64> = jac.singular_values().iter().copied().collect();
    sv.sort_by(|a, b| b.total_cmp(a));
    let top_sv = sv.first().copied().unwrap_or(0.0);
    let rank = sv.iter().filter(|&&x| x > 1e-7 * top_sv).count();
    (rank, sv)
}

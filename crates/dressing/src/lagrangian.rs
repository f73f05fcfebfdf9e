//! The Lagrangian structures of the paper and their Euler–Lagrange equations, checked by the
//! first variation of the action computed numerically.
//!
//! - [`FrameLagrangian`]: (Lagran) on SO(d), `½ tr J(Q⁻¹Q̇)² ∓ ½ tr JQ⁻¹AQ`, written in the
//!   body variables `Ω = Q⁻¹Q̇`, `P = Q⁻¹AQ` of (Bog2). A variation `Q → Q e^{εs(x)K}` with
//!   K ∈ so(d) and `s` vanishing at the ends changes them to `e^{−εsK}Ωe^{εsK} + εs'K` and
//!   `e^{−εsK}Pe^{εsK}`, so the action of a path of the frame is a function of the body
//!   variables alone. The sign of the potential term as printed (minus) gives the equations
//!   with the torque reversed; the motion (Bog2) is the Euler–Lagrange equation with a plus
//!   (see `docs/errata.md`), which [`FrameLagrangian::new`] uses.
//! - [`VLagrangian`]: `tr C⁻¹(V'² + 2VV'V)`, whose Euler–Lagrange equation is (vxx).
//! - [`PhiLagrangian`]: `tr C((φ'φ⁻¹)² + φΛφ⁻¹)`, whose Euler–Lagrange equation is the
//!   φ-form of (fbtop) with α = 0 under the substitution (phiB).
//!
//! The check ([`first_variation`]) needs no formula for the Euler–Lagrange equations: the
//! action `S(ε) = ∫ L(path + ε s K)` is evaluated by composite Gauss–Legendre quadrature on
//! a sampled solution ([`Path`]) and differentiated in ε at 0 by Cauchy's integral on a
//! circle of complex ε (the action is holomorphic in ε), separately for the kinetic and the
//! potential part. Along a solution the two variations cancel; their sum relative to
//! their sizes ([`worst_defect`]) measures how far the path is from stationary.

use crate::linalg::CMat;
use crate::ode::magnus::expm;
use crate::ode::DenseSolution;
use crate::quadrature::GaussLegendre;
use num_complex::Complex64;

/// A sample of a path at a quadrature node: the position `x`, the weight `w`, and the two
/// matrices the Lagrangian reads (for [`FrameLagrangian`] Ω and P; for [`VLagrangian`] V
/// and V'; for [`PhiLagrangian`] φ and φ').
#[derive(Debug, Clone)]
pub struct PathSample {
    /// The position.
    pub x: f64,
    /// The quadrature weight.
    pub w: f64,
    /// The first matrix (Ω, V or φ).
    pub a: CMat,
    /// The second matrix (P, V' or φ').
    pub b: CMat,
}

/// A path on `[x0, x1]` sampled at the nodes of a composite Gauss–Legendre rule.
#[derive(Debug, Clone)]
pub struct Path {
    /// Start of the interval (where the variations vanish).
    pub x0: f64,
    /// End of the interval (where the variations vanish).
    pub x1: f64,
    /// The samples, in increasing x.
    pub samples: Vec<PathSample>,
}

impl Path {
    /// Sample a dense solution on `[x0, x1]` with `panels` panels of an `n`-point rule;
    /// `read` maps the state vector at a node to the two matrices. `None` when the dense
    /// solution does not cover the interval.
    pub fn from_dense(
        dense: &DenseSolution,
        x0: f64,
        x1: f64,
        panels: usize,
        n: usize,
        mut read: impl FnMut(&[f64]) -> (CMat, CMat),
    ) -> Option<Self> {
        let mut y = vec![0.0; dense.dim()];
        let mut samples = Vec::new();
        for (x, w) in GaussLegendre::new(n).composite(x0, x1, panels) {
            dense.eval(x, &mut y)?;
            let (a, b) = read(&y);
            samples.push(PathSample { x, w, a, b });
        }
        Some(Path { x0, x1, samples })
    }
}

/// A Lagrangian in two parts (kinetic, potential) and how a variation acts on a sample.
pub trait Lagrangian {
    /// The kinetic and the potential part at a sample; the Lagrangian is their sum.
    fn parts(&self, a: &CMat, b: &CMat) -> (Complex64, Complex64);
    /// The sample after the variation `ε s(x) K` (`ds = s'(x)`); by default the shift
    /// `a → a + εsK`, `b → b + εs'K` of a path and its derivative.
    fn perturb(
        &self,
        a: &CMat,
        b: &CMat,
        k: &CMat,
        s: f64,
        ds: f64,
        eps: Complex64,
    ) -> (CMat, CMat) {
        (a + k * (eps * s), b + k * (eps * ds))
    }
}

/// (Lagran) in the body variables Ω = Q⁻¹Q̇, P = Q⁻¹AQ: kinetic `½ tr JΩ²`, potential
/// `σ · ½ tr JP` with σ = +1 for the motion (Bog2) and σ = −1 as printed.
#[derive(Debug, Clone)]
pub struct FrameLagrangian {
    j: CMat,
    sign: f64,
}

impl FrameLagrangian {
    /// The Lagrangian whose Euler–Lagrange equations are (Bog2): `½ tr JΩ² + ½ tr JP`.
    pub fn new(j: &[f64]) -> Self {
        Self::with_sign(j, 1.0)
    }

    /// (Lagran) as printed, `½ tr JΩ² − ½ tr JP` (its equations have the torque reversed).
    pub fn as_printed(j: &[f64]) -> Self {
        Self::with_sign(j, -1.0)
    }

    fn with_sign(j: &[f64], sign: f64) -> Self {
        let v =
            nalgebra::DVector::from_iterator(j.len(), j.iter().map(|&x| Complex64::new(x, 0.0)));
        FrameLagrangian {
            j: CMat::from_diagonal(&v),
            sign,
        }
    }
}

impl Lagrangian for FrameLagrangian {
    fn parts(&self, omega: &CMat, p: &CMat) -> (Complex64, Complex64) {
        let kinetic = (&self.j * omega * omega).trace() * 0.5;
        let potential = (&self.j * p).trace() * (0.5 * self.sign);
        (kinetic, potential)
    }

    fn perturb(
        &self,
        omega: &CMat,
        p: &CMat,
        k: &CMat,
        s: f64,
        ds: f64,
        eps: Complex64,
    ) -> (CMat, CMat) {
        let e = eps * s;
        let r = expm(&(k * e));
        let r_inv = expm(&(k * -e));
        let omega_e = &r_inv * omega * &r + k * (eps * ds);
        let p_e = &r_inv * p * &r;
        (omega_e, p_e)
    }
}

/// The Lagrangian `tr C⁻¹(V'² + 2VV'V)` of (vxx): kinetic `tr C⁻¹V'²`, potential
/// `2 tr C⁻¹VV'V`; the variation is `V → V + εsK`.
#[derive(Debug, Clone)]
pub struct VLagrangian {
    c_inv: CMat,
}

impl VLagrangian {
    /// The Lagrangian for the matrix C; `None` when C is singular.
    pub fn new(c: &CMat) -> Option<Self> {
        Some(VLagrangian {
            c_inv: c.clone().try_inverse()?,
        })
    }
}

impl Lagrangian for VLagrangian {
    fn parts(&self, v: &CMat, dv: &CMat) -> (Complex64, Complex64) {
        let kinetic = (&self.c_inv * dv * dv).trace();
        let potential = (&self.c_inv * v * dv * v).trace() * 2.0;
        (kinetic, potential)
    }
}

/// The Lagrangian `tr C((φ'φ⁻¹)² + φΛφ⁻¹)` of the φ-form of (fbtop) with α = 0, where (phiB)
/// `F = −φ'φ⁻¹`, `B = φΛφ⁻¹`: kinetic `tr C(φ'φ⁻¹)²`, potential `tr CφΛφ⁻¹`; the variation
/// is `φ → φ + εsK`.
#[derive(Debug, Clone)]
pub struct PhiLagrangian {
    c: CMat,
    lambda: CMat,
}

impl PhiLagrangian {
    /// The Lagrangian for C and the constant matrix Λ of (phiB).
    pub fn new(c: CMat, lambda: CMat) -> Self {
        PhiLagrangian { c, lambda }
    }
}

impl Lagrangian for PhiLagrangian {
    fn parts(&self, phi: &CMat, dphi: &CMat) -> (Complex64, Complex64) {
        let nan = Complex64::new(f64::NAN, f64::NAN);
        let Some(inv) = phi.clone().try_inverse() else {
            return (nan, nan);
        };
        let w = dphi * &inv;
        let kinetic = (&self.c * &w * &w).trace();
        let potential = (&self.c * phi * &self.lambda * &inv).trace();
        (kinetic, potential)
    }
}

/// The number of points on the circle in [`first_variation`].
pub const VARIATION_POINTS: usize = 32;

/// The first variation of the two parts of an action in one direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variation {
    /// d/dε of the kinetic part of the action.
    pub kinetic: Complex64,
    /// d/dε of the potential part of the action.
    pub potential: Complex64,
}

impl Variation {
    /// `|δT| + |δV|`, the size the defect is relative to.
    pub fn scale(&self) -> f64 {
        self.kinetic.norm() + self.potential.norm()
    }
}

/// The first variation of the action of `lag` along `path` in the direction `s(x) K` with
/// `s(x) = sin(mode · π (x − x0)/(x1 − x0))`. The action is holomorphic in ε near 0 (entire
/// for [`FrameLagrangian`] and [`VLagrangian`], rational for [`PhiLagrangian`]), so
/// `S'(0) = (1/2πi)∮ S(ε)ε⁻² dε`, evaluated on the circle `|ε| = radius` by the trapezoidal
/// rule with [`VARIATION_POINTS`] points (Lyness–Moler): the error is that of the Taylor
/// coefficients it aliases, `~|S₃₃| radius³²`, exact for polynomials of degree < 33 such as
/// the cubic action of [`VLagrangian`], and rounding adds only `~ε_mach·max|S|/radius`.
pub fn first_variation<L: Lagrangian>(
    lag: &L,
    path: &Path,
    k: &CMat,
    mode: u32,
    radius: f64,
) -> Variation {
    let len = path.x1 - path.x0;
    let freq = f64::from(mode) * std::f64::consts::PI / len;
    let action = |eps: Complex64| {
        let mut t = Complex64::new(0.0, 0.0);
        let mut v = Complex64::new(0.0, 0.0);
        for smp in &path.samples {
            let arg = freq * (smp.x - path.x0);
            let (a, b) = lag.perturb(&smp.a, &smp.b, k, arg.sin(), freq * arg.cos(), eps);
            let (ti, vi) = lag.parts(&a, &b);
            t += ti * smp.w;
            v += vi * smp.w;
        }
        (t, v)
    };
    // S'(0) = (1/2πi) ∮ S(ε) ε⁻² dε on |ε| = r by the trapezoidal rule
    let (mut dt, mut dv) = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
    for j in 0..VARIATION_POINTS {
        let w = Complex64::from_polar(
            1.0,
            std::f64::consts::TAU * j as f64 / VARIATION_POINTS as f64,
        );
        let (t, v) = action(w * radius);
        dt += t / w;
        dv += v / w;
    }
    let n = (VARIATION_POINTS as f64) * radius;
    Variation {
        kinetic: dt / n,
        potential: dv / n,
    }
}

/// The Euler–Lagrange residual over the directions `ks` and the modes `1..=modes`: the
/// largest `|δT + δV|` relative to the largest `|δT| + |δV|` (the size of the terms of the
/// first variation), with that size. Relative to the largest term rather than direction by
/// direction, so that a direction that moves the action little does not turn rounding into
/// a defect.
pub fn worst_defect<L: Lagrangian>(
    lag: &L,
    path: &Path,
    ks: &[CMat],
    modes: u32,
    radius: f64,
) -> (f64, f64) {
    let vars: Vec<Variation> = ks
        .iter()
        .flat_map(|k| (1..=modes).map(move |m| (k, m)))
        .map(|(k, m)| first_variation(lag, path, k, m, radius))
        .collect();
    let top = vars
        .iter()
        .map(Variation::scale)
        .fold(0.0, crate::linalg::nan_max);
    let worst = vars
        .iter()
        .map(|v| (v.kinetic + v.potential).norm())
        .fold(0.0, crate::linalg::nan_max);
    (worst / top, top)
}

/// A basis of so(d): `E_ij − E_ji`, i < j (the directions of variations of the frame).
pub fn so_basis(d: usize) -> Vec<CMat> {
    let mut out = Vec::new();
    for i in 0..d {
        for j in (i + 1)..d {
            let mut k = CMat::zeros(d, d);
            k[(i, j)] = Complex64::new(1.0, 0.0);
            k[(j, i)] = Complex64::new(-1.0, 0.0);
            out.push(k);
        }
    }
    out
}

/// A basis of gl(d, ℂ) over ℝ: `E_ij` and `iE_ij` (the directions of variations of V or φ).
pub fn gl_basis(d: usize) -> Vec<CMat> {
    let mut out = Vec::new();
    for i in 0..d {
        for j in 0..d {
            for z in [Complex64::new(1.0, 0.0), Complex64::new(0.0, 1.0)] {
                let mut k = CMat::zeros(d, d);
                k[(i, j)] = z;
                out.push(k);
            }
        }
    }
    out
}

/// The chain (fbtop) with the frame φ of (phiB) carried along, `φ' = −Fφ`: the state is
/// (F, B, φ) packed as [`crate::chain::ChainState::pack`] followed by φ. Along it
/// `B = φΛφ⁻¹` with the constant `Λ = φ(0)⁻¹B(0)φ(0)`, so it gives the paths of
/// [`PhiLagrangian`].
#[derive(Debug)]
pub struct PhiChain {
    chain: crate::chain::Chain,
}

impl PhiChain {
    /// The chain with its frame.
    pub fn new(chain: crate::chain::Chain) -> Self {
        PhiChain { chain }
    }

    /// The size d.
    pub fn size(&self) -> usize {
        self.chain.c().nrows()
    }

    /// The packed state of (F, B) and φ.
    pub fn pack(s: &crate::chain::ChainState, phi: &CMat) -> Vec<f64> {
        let mut y = s.pack();
        crate::chain::pack_matrix(phi, &mut y);
        y
    }

    /// φ and φ' = −Fφ from a packed state of length [`crate::ode::OdeSystem::dim`]
    /// ([`crate::chain::ChainError::PackedLength`] otherwise).
    pub fn try_phi_and_derivative(
        &self,
        y: &[f64],
    ) -> Result<(CMat, CMat), crate::chain::ChainError> {
        crate::eigenfunction::check_len(crate::ode::OdeSystem::dim(self), y)?;
        Ok(self.phi_and_derivative(y))
    }

    /// [`PhiChain::try_phi_and_derivative`] for a state of the right length.
    pub(crate) fn phi_and_derivative(&self, y: &[f64]) -> (CMat, CMat) {
        let d = self.size();
        let n = 2 * d * d;
        let f = crate::chain::unpack_matrix(d, &y[..n]);
        let phi = crate::chain::unpack_matrix(d, &y[2 * n..3 * n]);
        let dphi = -(&f * &phi);
        (phi, dphi)
    }
}

impl crate::ode::OdeSystem for PhiChain {
    fn dim(&self) -> usize {
        6 * self.size() * self.size()
    }

    fn rhs(&mut self, _x: f64, y: &[f64], dy: &mut [f64]) {
        let d = self.size();
        let n = 2 * d * d;
        let s = crate::chain::ChainState::unpack(d, &y[..2 * n]);
        let (_, dphi) = self.phi_and_derivative(y);
        let ds = self.chain.derivative(&s);
        crate::chain::pack_into(&ds.f, &mut dy[..n]);
        crate::chain::pack_into(&ds.b, &mut dy[n..2 * n]);
        crate::chain::pack_into(&dphi, &mut dy[2 * n..3 * n]);
    }
}

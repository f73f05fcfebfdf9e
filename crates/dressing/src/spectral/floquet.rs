//! Monodromy and Floquet analysis of `−ψ'' + U(x)ψ = λψ` for periodic d×d potentials.
//!
//! Written as `Ψ' = A(x; λ)Ψ` with `A = [[0, I], [U − λ, 0]]` (2d×2d), the monodromy
//! `M(λ) = Ψ(T)` (Ψ(0) = I) is computed by Magnus 4 or 6 ([`crate::ode::magnus`]). The
//! potential is sampled once at the Gauss nodes of every step, and since A is affine in λ the
//! Magnus exponent of every step is a polynomial in λ (degree 1 for order 4, 3 for order 6)
//! whose matrix coefficients are computed once: each further λ costs one 2d×2d exponential
//! and one product per step. The exponentials and products are taken in the balanced
//! variables (ψ, ψ'/s), s ≈ √|λ| a power of two ([`scale_blocks`]).
//!
//! For real symmetric U and real λ the monodromy is real symplectic,
//! `M⁻¹ = −𝕁Mᵀ𝕁` with `𝕁 = [[0, I], [−I, 0]]`. Its multipliers come in pairs τ, 1/τ, and the
//! Lyapunov matrix `Δ = (M + M⁻¹)/2` has d eigenvalues `Δ_k = (τ_k + 1/τ_k)/2`, each double.
//! The *reduced Lyapunov polynomial* `D(y) = Π_k (y − Δ_k)` (degree d, real coefficients,
//! from the power sums `tr Δ^j / 2` by Newton's identities) carries everything: the
//! multiplicity of the spectrum at λ is `2·#{k : Δ_k real, |Δ_k| ≤ 1}` (counted by a Sturm
//! sequence on [−1, 1], no threshold), periodic edges are sign changes of D(1), antiperiodic
//! ones of D(−1), resonances (multipliers meeting on the unit circle away from ±1) sign
//! changes of the discriminant of D. (A band scan on these functions samples λ; the band
//! structure of [`crate::spectral::bands`] does not, see there.)

use crate::linalg::{self, CMat};
use crate::ode::magnus::{expm, expm_fixed, expm_real, MagnusOrder};
use crate::poly;
use crate::spectral::Potential;
use num_complex::Complex64;

/// Errors of the Floquet analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FloquetError {
    /// The potential has no period.
    #[error("the potential is not periodic: Floquet theory needs a period T (give `period`)")]
    NotPeriodic,
    /// The period is not a finite number in [`crate::limits::MIN_PERIOD`],
    /// [`crate::limits::MAX_PERIOD`].
    #[error("{}", crate::spectral::potential::PeriodRangeError(*.0))]
    BadPeriod(f64),
    /// The potential gave a non-finite value.
    #[error("the potential is not finite at x = {0}")]
    NonFinite(f64),
    /// No step count reached the accuracy asked for.
    #[error(
        "the monodromy did not converge to {tol:e} with up to {steps} Magnus steps per period \
         ({})",
        last_change(*.change)
    )]
    NoConvergence {
        /// Requested relative accuracy.
        tol: f64,
        /// Largest step count tried.
        steps: usize,
        /// Last relative change.
        change: f64,
    },
    /// Block propagators need a real potential and a block count dividing the step count.
    #[error(
        "block propagators need a real potential and a block count dividing the {steps} \
         steps (got {blocks} blocks)"
    )]
    BadBlocks {
        /// Blocks asked for.
        blocks: usize,
        /// Magnus steps per period.
        steps: usize,
    },
    /// A λ-window must have finite ends with min < max.
    #[error("the λ-window [{lo:?}, {hi:?}] must have finite ends with min < max")]
    BadWindow {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// λ outside the window an interpolated monodromy was built for.
    #[error("λ = {lambda:?} is outside the window [{lo:?}, {hi:?}] of the interpolated monodromy")]
    OutsideWindow {
        /// The λ asked for.
        lambda: f64,
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// The window needs more blocks than the interpolated monodromy allows.
    #[error(
        "the λ-window [{lo:?}, {hi:?}] needs more than {blocks} blocks per period for the \
         interpolated monodromy"
    )]
    WindowTooWide {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
        /// The limit on blocks.
        blocks: usize,
    },
    /// The interpolated monodromy needs a real potential.
    #[error("the interpolated monodromy needs a real potential")]
    NotReal,
    /// An eigenvalue computation failed.
    #[error("{0}")]
    Linalg(#[from] linalg::LinalgError),
    /// The potential does not have the period it declares.
    #[error("{0}")]
    Period(#[from] crate::spectral::potential::PeriodError),
}

/// The tail of [`FloquetError::NoConvergence`]: the last change, or that M overflowed.
fn last_change(change: f64) -> String {
    if change.is_finite() {
        format!("last change {change:e}")
    } else {
        "the monodromy is not finite: |λ| too large for the step counts tried".to_string()
    }
}

/// A matrix polynomial in λ: `coeffs[p]` multiplies λ^p.
#[derive(Debug, Clone)]
struct PolyMat {
    coeffs: Vec<CMat>,
}

impl PolyMat {
    fn linear(a0: CMat, a1: CMat) -> Self {
        PolyMat {
            coeffs: vec![a0, a1],
        }
    }
    fn n(&self) -> usize {
        self.coeffs[0].nrows()
    }
    fn scale(&self, s: f64) -> Self {
        PolyMat {
            coeffs: self
                .coeffs
                .iter()
                .map(|c| c * Complex64::new(s, 0.0))
                .collect(),
        }
    }
    fn add(&self, o: &PolyMat) -> Self {
        let n = self.n();
        let deg = self.coeffs.len().max(o.coeffs.len());
        let coeffs = (0..deg)
            .map(|p| {
                let mut m = CMat::zeros(n, n);
                if let Some(a) = self.coeffs.get(p) {
                    m += a;
                }
                if let Some(b) = o.coeffs.get(p) {
                    m += b;
                }
                m
            })
            .collect();
        PolyMat { coeffs }
    }
    fn sub(&self, o: &PolyMat) -> Self {
        self.add(&o.scale(-1.0))
    }
    /// The commutator [self, o] as a polynomial (degrees add).
    fn commutator(&self, o: &PolyMat) -> Self {
        let n = self.n();
        let deg = self.coeffs.len() + o.coeffs.len() - 1;
        let mut coeffs = vec![CMat::zeros(n, n); deg];
        for (p, a) in self.coeffs.iter().enumerate() {
            for (q, b) in o.coeffs.iter().enumerate() {
                coeffs[p + q] += a * b - b * a;
            }
        }
        PolyMat { coeffs }
    }
    fn eval_into(&self, lambda: Complex64, out: &mut CMat) {
        out.copy_from(&self.coeffs[self.coeffs.len() - 1]);
        for c in self.coeffs.iter().rev().skip(1) {
            *out *= lambda;
            *out += c;
        }
    }
}

/// `A(x; λ) = [[0, I], [U − λ, 0]]` as a polynomial in λ.
fn a_of(u: &CMat) -> PolyMat {
    let d = u.nrows();
    let mut a0 = CMat::zeros(2 * d, 2 * d);
    let mut a1 = CMat::zeros(2 * d, 2 * d);
    for i in 0..d {
        a0[(i, d + i)] = Complex64::new(1.0, 0.0);
        a1[(d + i, i)] = Complex64::new(-1.0, 0.0);
        for j in 0..d {
            a0[(d + i, j)] = u[(i, j)];
        }
    }
    PolyMat::linear(a0, a1)
}

/// The Magnus exponent of one step as a polynomial in λ (the formulas of
/// [`crate::ode::magnus::magnus_exponent`], applied to matrix polynomials).
fn exponent_poly(order: MagnusOrder, h: f64, samples: &[PolyMat]) -> PolyMat {
    match order {
        MagnusOrder::Four => {
            let (a1, a2) = (&samples[0], &samples[1]);
            a1.add(a2)
                .scale(0.5 * h)
                .add(&a2.commutator(a1).scale(3f64.sqrt() / 12.0 * h * h))
        }
        MagnusOrder::Six => {
            let (a1, a2, a3) = (&samples[0], &samples[1], &samples[2]);
            let alpha1 = a2.scale(h);
            let alpha2 = a3.sub(a1).scale(15f64.sqrt() * h / 3.0);
            let alpha3 = a3.sub(&a2.scale(2.0)).add(a1).scale(10.0 * h / 3.0);
            let c1 = alpha1.commutator(&alpha2);
            let c2 = alpha1
                .commutator(&alpha3.scale(2.0).add(&c1))
                .scale(-1.0 / 60.0);
            let left = alpha1.scale(-20.0).sub(&alpha3).add(&c1);
            let right = alpha2.add(&c2);
            alpha1
                .add(&alpha3.scale(1.0 / 12.0))
                .add(&left.commutator(&right).scale(1.0 / 240.0))
        }
    }
}

/// The monodromy map λ ↦ M(λ) of a periodic potential, with the Magnus exponents of its
/// steps precomputed as polynomials in λ.
#[derive(Debug, Clone)]
pub struct Monodromy {
    d: usize,
    period: f64,
    order: MagnusOrder,
    steps: Vec<PolyMat>,
    /// The real parts of the exponent coefficients, for real potentials (real λ then
    /// stays in real arithmetic).
    real_steps: Vec<Vec<nalgebra::DMatrix<f64>>>,
    real: bool,
    symmetric: bool,
}

impl Monodromy {
    /// Sample `u` over one period with `n_steps` Magnus steps of the given order.
    pub fn new(
        u: &dyn Potential,
        order: MagnusOrder,
        n_steps: usize,
    ) -> Result<Self, FloquetError> {
        let period = u.period().ok_or(FloquetError::NotPeriodic)?;
        if !crate::spectral::potential::period_in_range(period) {
            return Err(FloquetError::BadPeriod(period));
        }
        let n_steps = n_steps.max(1);
        let h = period / n_steps as f64;
        let d = u.dim();
        let mut buf = CMat::zeros(d, d);
        let mut steps = Vec::with_capacity(n_steps);
        for k in 0..n_steps {
            let x0 = k as f64 * h;
            let mut samples = Vec::new();
            for c in order.gauss_nodes() {
                let x = x0 + c * h;
                u.eval_into(x, &mut buf);
                if buf.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
                    return Err(FloquetError::NonFinite(x));
                }
                samples.push(a_of(&buf));
            }
            steps.push(exponent_poly(order, h, &samples));
        }
        let real = u.is_real();
        let real_steps = if real {
            steps
                .iter()
                .map(|p| p.coeffs.iter().map(|c| c.map(|z| z.re)).collect())
                .collect()
        } else {
            Vec::new()
        };
        Ok(Monodromy {
            d,
            period,
            order,
            steps,
            real_steps,
            real,
            symmetric: u.is_symmetric(),
        })
    }

    /// Choose the number of steps: double from `start` until the monodromy at each of the
    /// `probe` values of λ changes by less than `tol` relative (the change between N and 2N
    /// steps estimates the error of the coarser one; the finer one is kept).
    pub fn converged(
        u: &dyn Potential,
        order: MagnusOrder,
        probes: &[f64],
        tol: f64,
    ) -> Result<(Self, f64), FloquetError> {
        let mut n = 16;
        let mut coarse = Monodromy::new(u, order, n)?;
        let mut change = f64::INFINITY;
        while n <= 1 << 14 {
            let fine = Monodromy::new(u, order, 2 * n)?;
            change = probes
                .iter()
                .map(|&l| {
                    let a = coarse.matrix(Complex64::new(l, 0.0));
                    let b = fine.matrix(Complex64::new(l, 0.0));
                    (a - &b).norm() / b.norm()
                })
                .fold(0.0, crate::linalg::nan_max);
            // the error of the finer run is 2^-p of the change (order p)
            let est = change / (1u64 << order.order()) as f64;
            if est < tol {
                return Ok((fine, est));
            }
            coarse = fine;
            n *= 2;
        }
        Err(FloquetError::NoConvergence {
            tol,
            steps: n,
            change,
        })
    }

    /// The dimension d of the potential (the monodromy is 2d×2d).
    pub fn dim(&self) -> usize {
        self.d
    }

    /// The period T.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Number of Magnus steps per period.
    pub fn n_steps(&self) -> usize {
        self.steps.len()
    }

    /// The Magnus order.
    pub fn order(&self) -> MagnusOrder {
        self.order
    }

    /// Whether the potential is real symmetric (self-adjoint Floquet theory applies).
    pub fn is_real_symmetric(&self) -> bool {
        self.real && self.symmetric
    }

    /// The monodromy matrix M(λ) = Ψ(T), Ψ(0) = I.
    pub fn matrix(&self, lambda: Complex64) -> CMat {
        let n = 2 * self.d;
        if self.real && lambda.im == 0.0 && n == 4 {
            return self.matrix_fixed::<4>(lambda.re);
        }
        if self.real && lambda.im == 0.0 && n == 6 {
            return self.matrix_fixed::<6>(lambda.re);
        }
        if self.real && lambda.im == 0.0 {
            return block_dyn(&self.real_steps, lambda.re, n).map(|v| Complex64::new(v, 0.0));
        }
        let mut m = CMat::identity(n, n);
        let mut om = CMat::zeros(n, n);
        for s in &self.steps {
            s.eval_into(lambda, &mut om);
            m = expm(&om) * m;
        }
        m
    }

    /// The propagators over `blocks` equal consecutive parts of the period at a real λ, for a
    /// real potential: block b is the product of the steps `b·n/blocks .. (b+1)·n/blocks`
    /// (n = [`Monodromy::n_steps`], which `blocks` must divide), so that
    /// `M(λ) = S_{blocks−1} ⋯ S_1 S_0`. Used to build [`crate::spectral::window`].
    pub fn block_propagators(
        &self,
        lambda: f64,
        blocks: usize,
    ) -> Result<Vec<nalgebra::DMatrix<f64>>, FloquetError> {
        if !self.real || blocks == 0 || !self.steps.len().is_multiple_of(blocks) {
            return Err(FloquetError::BadBlocks {
                blocks,
                steps: self.steps.len(),
            });
        }
        let per = self.steps.len() / blocks;
        let n = 2 * self.d;
        let chunks = self.real_steps.chunks(per);
        let out = match n {
            4 => chunks
                .map(|c| dyn_of(&block_fixed::<4>(c, lambda)))
                .collect(),
            6 => chunks
                .map(|c| dyn_of(&block_fixed::<6>(c, lambda)))
                .collect(),
            _ => chunks.map(|c| block_dyn(c, lambda, n)).collect(),
        };
        Ok(out)
    }

    /// The real monodromy in fixed-size arithmetic (N = 2d = 4 or 6): no heap allocation in
    /// the loop over steps.
    fn matrix_fixed<const N: usize>(&self, l: f64) -> CMat {
        let m = block_fixed::<N>(&self.real_steps, l);
        CMat::from_fn(N, N, |i, j| Complex64::new(m[(i, j)], 0.0))
    }

    /// Floquet data at a real λ.
    pub fn analyse(&self, lambda: f64) -> Result<FloquetPoint, FloquetError> {
        analyse(
            &self.matrix(Complex64::new(lambda, 0.0)),
            self.d,
            lambda,
            self.is_real_symmetric(),
        )
    }
}

/// A map λ ↦ M(λ), the monodromy of (schper), that Floquet analyses and band scans can sample: [`Monodromy`] (any λ) or
/// [`crate::spectral::window::WindowMonodromy`] (real λ in its window).
pub trait FloquetMap: Send + Sync {
    /// The period T.
    fn period(&self) -> f64;
    /// Whether the potential is real symmetric (self-adjoint Floquet theory applies).
    fn is_real_symmetric(&self) -> bool;
    /// Floquet data at a real λ.
    fn analyse(&self, lambda: f64) -> Result<FloquetPoint, FloquetError>;
}

impl FloquetMap for Monodromy {
    fn period(&self) -> f64 {
        Monodromy::period(self)
    }
    fn is_real_symmetric(&self) -> bool {
        Monodromy::is_real_symmetric(self)
    }
    fn analyse(&self, lambda: f64) -> Result<FloquetPoint, FloquetError> {
        Monodromy::analyse(self, lambda)
    }
}

/// The product of the step exponentials of `steps` (real λ-polynomial exponents) at λ.
fn block_fixed<const N: usize>(
    steps: &[Vec<nalgebra::DMatrix<f64>>],
    lambda: f64,
) -> nalgebra::SMatrix<f64, N, N> {
    type M<const N: usize> = nalgebra::SMatrix<f64, N, N>;
    let s = balance(lambda);
    let mut m = M::<N>::identity();
    let mut om = M::<N>::zeros();
    for st in steps {
        om.copy_from(&st[st.len() - 1]);
        for c in st.iter().rev().skip(1) {
            om *= lambda;
            om += c;
        }
        scale_blocks(&mut om, N / 2, s);
        m = expm_fixed(&om) * m;
    }
    scale_blocks(&mut m, N / 2, 1.0 / s);
    m
}

/// [`block_fixed`] for any size 2d = n (heap matrices).
fn block_dyn(
    steps: &[Vec<nalgebra::DMatrix<f64>>],
    lambda: f64,
    n: usize,
) -> nalgebra::DMatrix<f64> {
    let s = balance(lambda);
    let mut m = nalgebra::DMatrix::<f64>::identity(n, n);
    let mut om = nalgebra::DMatrix::<f64>::zeros(n, n);
    for st in steps {
        om.copy_from(&st[st.len() - 1]);
        for c in st.iter().rev().skip(1) {
            om *= lambda;
            om += c;
        }
        scale_blocks(&mut om, n / 2, s);
        m = expm_real(&om) * m;
    }
    scale_blocks(&mut m, n / 2, 1.0 / s);
    m
}

/// The balancing factor for λ: the power of two nearest `√max(1, |λ|)`, the ratio of the
/// scales of ψ' and ψ (ψ ~ e^{±i√λ x}).
pub fn balance(lambda: f64) -> f64 {
    let l = lambda.abs().max(1.0);
    if !l.is_finite() {
        return 1.0;
    }
    2f64.powi((0.5 * l.log2()).round() as i32)
}

/// The similarity `X ↦ T⁻¹XT`, `T = diag(I, sI)` (d×d blocks): the top-right block times s,
/// the bottom-left one over s. In the variables (ψ, ψ'/s) with s ≈ √|λ| the entries of the
/// propagators have comparable sizes, so rounding stays relative to each entry instead of
/// growing like λ in the small ones (for |λ| = 2.5e5 the unbalanced products lost 9e-8 of
/// M against a 40-digit reference). s is a power of two: the scaling is exact.
pub fn scale_blocks<R, C, S>(m: &mut nalgebra::Matrix<f64, R, C, S>, d: usize, s: f64)
where
    R: nalgebra::Dim,
    C: nalgebra::Dim,
    S: nalgebra::StorageMut<f64, R, C>,
{
    if s == 1.0 {
        return;
    }
    for i in 0..d {
        for j in 0..d {
            m[(i, d + j)] *= s;
            m[(d + i, j)] /= s;
        }
    }
}

/// A fixed-size matrix as a dynamic one.
pub(crate) fn dyn_of<const N: usize>(m: &nalgebra::SMatrix<f64, N, N>) -> nalgebra::DMatrix<f64> {
    nalgebra::DMatrix::from_fn(N, N, |i, j| m[(i, j)])
}

/// Floquet data at one λ.
#[derive(Debug, Clone, PartialEq)]
pub struct FloquetPoint {
    /// The spectral parameter.
    pub lambda: f64,
    /// The 2d multipliers (eigenvalues of M).
    pub multipliers: Vec<Complex64>,
    /// Coefficients of the reduced Lyapunov polynomial `D(y) = Σ coeffs[k] y^k` (monic, degree d);
    /// empty unless U is real symmetric.
    pub lyapunov: Vec<f64>,
    /// Multiplicity of the spectrum at λ (number of bounded Floquet solutions, 0..=2d).
    pub multiplicity: usize,
    /// How the multiplicity was obtained.
    pub method: MultiplicityMethod,
    /// Symplectic defect ‖MᵀJM − J‖ / ‖M‖² (real symmetric U only; 0 otherwise).
    pub symplectic_defect: f64,
}

/// How a multiplicity was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MultiplicityMethod {
    /// `2·#{Δ_k real in [−1, 1]}` from the reduced Lyapunov polynomial (self-adjoint case).
    Lyapunov,
    /// `#{τ : |log|τ|| < tol}` (non-symmetric or complex U): a threshold, labelled as such.
    UnitCircleThreshold,
}

impl MultiplicityMethod {
    /// A short name for reports.
    pub fn name(&self) -> &'static str {
        match self {
            MultiplicityMethod::Lyapunov => "lyapunov",
            MultiplicityMethod::UnitCircleThreshold => "unit-circle threshold |log|tau|| < 1e-8",
        }
    }
}

/// `M⁻¹ = −𝕁Mᵀ𝕁` for a symplectic M.
fn symplectic_inverse(m: &CMat, d: usize) -> CMat {
    // for X = [[a, b], [c, e]] in d×d blocks, −𝕁X𝕁 = [[e, −c], [−b, a]]; here X = Mᵀ
    let mt = m.transpose();
    let mut inv = CMat::zeros(2 * d, 2 * d);
    for i in 0..d {
        for j in 0..d {
            inv[(i, j)] = mt[(d + i, d + j)];
            inv[(i, d + j)] = -mt[(d + i, j)];
            inv[(d + i, j)] = -mt[(i, d + j)];
            inv[(d + i, d + j)] = mt[(i, j)];
        }
    }
    inv
}

/// The reduced Lyapunov polynomial of a real symplectic monodromy: coefficients (ascending,
/// monic, degree d) of `D(y) = Π (y − Δ_k)`.
pub fn lyapunov_polynomial(m: &CMat, d: usize) -> Vec<f64> {
    let inv = symplectic_inverse(m, d);
    let delta = (m + inv).map(|z| z.re * 0.5);
    // power sums s_j = tr(Δ^j)/2
    let mut s = vec![0.0; d + 1];
    let mut pw = delta.clone();
    for (j, sj) in s.iter_mut().enumerate().skip(1) {
        if j > 1 {
            pw = &pw * &delta;
        }
        *sj = 0.5 * pw.trace();
    }
    // Newton's identities: k e_k = Σ_{i=1}^k (−1)^{i−1} e_{k−i} s_i
    let mut e = vec![0.0; d + 1];
    e[0] = 1.0;
    for k in 1..=d {
        let mut acc = 0.0;
        for i in 1..=k {
            let sign = if i % 2 == 1 { 1.0 } else { -1.0 };
            acc += sign * e[k - i] * s[i];
        }
        e[k] = acc / k as f64;
    }
    // D(y) = Σ_k (−1)^k e_k y^{d−k}
    let mut coeffs = vec![0.0; d + 1];
    for (k, ek) in e.iter().enumerate() {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        coeffs[d - k] = sign * ek;
    }
    coeffs
}

/// Floquet data of a monodromy matrix M (2d×2d) at λ.
pub fn analyse(
    m: &CMat,
    d: usize,
    lambda: f64,
    real_symmetric: bool,
) -> Result<FloquetPoint, FloquetError> {
    let mut multipliers = linalg::eigenvalues(m)?;
    if real_symmetric {
        pair_multipliers(&mut multipliers);
        let lyap = lyapunov_polynomial(m, d);
        let count = poly::sturm_count(&lyap, -1.0 - 1e-300, 1.0);
        let j = symplectic_defect(m, d);
        Ok(FloquetPoint {
            lambda,
            multipliers,
            lyapunov: lyap,
            multiplicity: 2 * count,
            method: MultiplicityMethod::Lyapunov,
            symplectic_defect: j,
        })
    } else {
        let count = multipliers
            .iter()
            .filter(|t| t.norm().ln().abs() < 1e-8)
            .count();
        Ok(FloquetPoint {
            lambda,
            multipliers,
            lyapunov: Vec::new(),
            multiplicity: count,
            method: MultiplicityMethod::UnitCircleThreshold,
            symplectic_defect: 0.0,
        })
    }
}

/// For a real symplectic monodromy the multipliers come in pairs τ, 1/τ (the symmetry stated
/// after (schper)). A small multiplier |τ| < 1 computed directly carries the absolute error
/// ε‖M‖ of the large ones, which can exceed |τ| itself (deep in a gap ‖M‖ ~ 1e16, and the
/// small multipliers computed from M are noise). So the multipliers off the unit circle
/// (|ln|τ|| > 1e-6) are sorted by modulus, the larger half is kept, and each of the smaller
/// half is replaced by 1/τ_b for the kept τ_b whose inverse is nearest (each used once); a
/// kept one is as accurate relative to itself as its partner. Multipliers within 1e-6 of the
/// unit circle are left as computed.
pub fn pair_multipliers(taus: &mut [Complex64]) {
    let mut off: Vec<usize> = (0..taus.len())
        .filter(|&i| taus[i].norm().ln().abs() > 1e-6)
        .collect();
    if off.len() < 2 || off.len() % 2 == 1 {
        return;
    }
    off.sort_by(|&a, &b| taus[b].norm().total_cmp(&taus[a].norm()));
    let k = off.len() / 2;
    let large: Vec<Complex64> = off[..k].iter().map(|&i| taus[i]).collect();
    let mut used = vec![false; k];
    for &i in &off[k..] {
        let t = taus[i];
        let best = (0..k)
            .filter(|&b| !used[b])
            .min_by(|&a, &b| {
                (large[a].inv() - t)
                    .norm()
                    .total_cmp(&(large[b].inv() - t).norm())
            })
            .expect("as many large as small");
        used[best] = true;
        taus[i] = large[best].inv();
    }
}

/// The multipliers of a monodromy counted on, near and off the unit circle against the
/// monodromy's error.
///
/// With η = err·max(1, ‖M‖) the absolute error of M, a simple multiplier τ moves by about
/// κη (κ its condition number), i.e. `ln|τ|` by about κη/|τ|; for a real symplectic M each
/// small multiplier is taken as 1/τ of its partner ([`pair_multipliers`]) and is as accurate
/// relative to itself as the partner, so the tolerance in `ln|τ|` is
/// `δ = 100η/max(|τ|, 1/|τ|)`. A multiplier within δ of the circle is *on* it; coinciding
/// multipliers that are semisimple (two pairs crossing inside a band) stay within about η of
/// each other and count as on. At a collision that is not semisimple (a band edge: a Jordan
/// block at ±1 or at a resonance) the computed multipliers split by about √η, along the
/// circle or across it; two multipliers closer than `3√(η/|τ|)` (relative) but farther apart
/// than `1000δ`, or one that close to another and within `3√(η/|τ|)` of the circle, are
/// *near*: the point lies at a band edge
/// within the monodromy's error. So is a multiplier within δ of the circle when δ itself is
/// above 1e-6 (the monodromy cannot tell). The count does not guess which side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircleCount {
    /// Multipliers on the unit circle within the tolerance.
    pub on: usize,
    /// Multipliers within error of the circle that cannot be told on or off it.
    pub near: usize,
    /// The others.
    pub off: usize,
    /// The absolute error η of the monodromy used.
    pub eta: f64,
}

impl CircleCount {
    /// The multiplicity: multipliers on the circle, counting those at an edge within error
    /// (the spectrum is closed: an edge belongs to it).
    pub fn multiplicity(&self) -> usize {
        self.on + self.near
    }
}

/// Count the multipliers `taus` of a monodromy with Frobenius norm `m_norm` and relative
/// error `err` on, near and off the unit circle ([`CircleCount`]).
pub fn count_on_circle(taus: &[Complex64], m_norm: f64, err: f64) -> CircleCount {
    let eta = err.max(f64::EPSILON) * m_norm.max(1.0);
    let mut c = CircleCount {
        on: 0,
        near: 0,
        off: 0,
        eta,
    };
    for (i, t) in taus.iter().enumerate() {
        let size = t.norm();
        let delta = size.ln().abs();
        let scale = size.max(1.0 / size);
        let strict = 100.0 * eta / scale;
        // a collision of multipliers of this size splits by about √(η/|τ|) relative
        let split = 3.0 * (eta / scale).sqrt();
        let nearest = taus
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != i)
            .map(|(_, o)| (o - t).norm() / size.max(1.0))
            .fold(f64::INFINITY, f64::min);
        let split_pair = nearest <= split && nearest > 1e3 * strict;
        if delta <= strict {
            if strict <= 1e-6 && !split_pair {
                c.on += 1;
            } else {
                c.near += 1;
            }
        } else if nearest <= split && delta <= split {
            c.near += 1;
        } else {
            c.off += 1;
        }
    }
    c
}

/// ‖MᵀJM − J‖_F / max(1, ‖M‖_F²) for 𝕁 = [[0, I], [−I, 0]].
pub fn symplectic_defect(m: &CMat, d: usize) -> f64 {
    let mut j = CMat::zeros(2 * d, 2 * d);
    for i in 0..d {
        j[(i, d + i)] = Complex64::new(1.0, 0.0);
        j[(d + i, i)] = Complex64::new(-1.0, 0.0);
    }
    let defect = (m.transpose() * &j * m - &j).norm();
    defect / m.norm_squared().max(1.0)
}

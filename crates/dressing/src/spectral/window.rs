//! The monodromy M(λ) of the periodic operator (schper), `L = −D² + U(x)` with a real
//! potential, on a λ-window, by Chebyshev-interpolated block propagators: the fast path of
//! band scans.
//!
//! Split the period into B equal blocks. The propagator `S_b(λ)` of
//! `Ψ' = [[0, I], [U − λ, 0]]Ψ` over block b is an entire function of λ (the coefficient is
//! affine in λ), so on a window `[λmin, λmax]` its Chebyshev interpolant converges faster
//! than geometrically in the number P of points; with B chosen so that the phase
//! `(T/B)·√Λ` of a block stays near 2.5 (Λ bounds `|λ − U|` on the window), P ≈ 16–32
//! reaches rounding level. Then `M(λ) = S_{B−1}(λ) ⋯ S_0(λ)` costs, per λ, B Clenshaw sums
//! and B − 1 products of 2d×2d matrices and no exponential: for the 2×2 pseudo-Mathieu
//! potential 0.55 µs after a 3.9 ms setup, with relative matrix error 2.0e-14 against a
//! 40-digit reference (BENCHMARKS.md), against one 4×4 exponential per Magnus step in
//! [`crate::spectral::floquet::Monodromy`].
//!
//! Setup (once per window): at every Chebyshev point the block propagators are computed by
//! Magnus 6 with m and 2m substeps per block (for 2d = 4, 6 in fixed-size arithmetic with the
//! λ-free parts of the exponent kept; otherwise by
//! [`crate::spectral::floquet::Monodromy::block_propagators`]) and combined by Richardson
//! extrapolation, `(64 S_{2m} − S_m)/63` (Magnus 6 is symmetric, so its error expands in h⁶,
//! h⁸, …); m is doubled until the extrapolants from (m/2, m) and (m, 2m) substeps agree to
//! 1e-14 at both ends of the window, so the one used is accurate to about 1e-14/255 (or
//! until the agreement stops improving, below 1e-9: the rounding floor of long products
//! at large |λ|, 1.5e-11 at λ ~ 1e6, reported by [`WindowMonodromy::substep_change`]). P is
//! doubled from 16 until the last Chebyshev coefficients of every block are at the level of
//! the samples' errors (below 2e-15 of the largest, or 4 times the substep change, or no
//! longer shrinking under doubling while below 1e-13 or 100 times the substep change), else B
//! is doubled.
//!
//! Everything is computed in the balanced variables (ψ, ψ'/s), s the power of two nearest
//! √Λ, where the entries of the propagators have comparable sizes; M is scaled back exactly at
//! the end. Unbalanced, the rounding of the small entries grows like λ (1.2e-8 of M at
//! λ = 1e6, against 9.1e-13 balanced; tests/spectral_window.rs).
//!
//! Real potentials and real λ only: the monodromy is then real, and the Floquet analysis of
//! [`crate::spectral::floquet::analyse`] applies unchanged.

use crate::linalg::CMat;
use crate::ode::magnus::{expm_fixed, MagnusOrder};
use crate::spectral::floquet::{
    self, dyn_of, scale_blocks, FloquetError, FloquetMap, FloquetPoint, Monodromy,
};
use crate::spectral::Potential;
use nalgebra::{DMatrix, SMatrix};
use num_complex::Complex64;

/// The most Magnus steps per period in one setup run (their λ-free parts are kept: about
/// 400 bytes a step for 2d = 4).
const MAX_STEPS: usize = 1 << 19;
/// The most blocks per period (|λ| up to about 4e7 for a period π).
const MAX_BLOCKS: usize = 1 << 13;
/// Target phase `(T/B)·√Λ` of one block.
const BLOCK_PHASE: f64 = 2.5;
/// Relative size of the last Chebyshev coefficients accepted as rounding level.
const TAIL_TOL: f64 = 2e-15;
/// The largest tail (or substep change) accepted as a rounding plateau (P or m doubled without
/// improvement).
const PLATEAU_MAX: f64 = 1e-13;
/// The largest substep change accepted as a rounding plateau (the floor of a Magnus product
/// over a period: a few 1e-13 at λ ~ 1e4, 1.5e-11 at λ ~ 1e6).
const SUBSTEP_PLATEAU_MAX: f64 = 1e-9;
/// Agreement of successive Richardson extrapolants that stops the refinement of substeps.
const SUBSTEP_TOL: f64 = 1e-14;

/// Chebyshev coefficients of the block propagators (`coeffs[b·P + k]`, the constant term
/// halved), in fixed-size storage for 2d = 4 and 6.
#[derive(Debug, Clone)]
enum Coeffs {
    Four(Vec<SMatrix<f64, 4, 4>>),
    Six(Vec<SMatrix<f64, 6, 6>>),
    Dyn(Vec<DMatrix<f64>>),
}

/// The monodromy λ ↦ M(λ) of (schper) for a real periodic potential on a window `[lo, hi]`,
/// from Chebyshev interpolants of the block propagators (module documentation).
#[derive(Debug, Clone)]
pub struct WindowMonodromy {
    d: usize,
    period: f64,
    lo: f64,
    hi: f64,
    blocks: usize,
    points: usize,
    substeps: usize,
    symmetric: bool,
    coeffs: Coeffs,
    tail: f64,
    substep_change: f64,
    /// The balancing power of two: blocks are stored for (ψ, ψ'/scale).
    scale: f64,
}

impl WindowMonodromy {
    /// Build the interpolants for `λ ∈ [lo, hi]`. Errors: a non-periodic or complex
    /// potential, an empty or non-finite window, non-finite samples, no convergence.
    pub fn new(u: &dyn Potential, lo: f64, hi: f64) -> Result<Self, FloquetError> {
        let period = u.period().ok_or(FloquetError::NotPeriodic)?;
        if !crate::spectral::potential::period_in_range(period) {
            return Err(FloquetError::BadPeriod(period));
        }
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(FloquetError::BadWindow { lo, hi });
        }
        if !u.is_real() {
            return Err(FloquetError::NotReal);
        }
        let d = u.dim();
        // Λ: a bound of |λ − U(x)| over the window (Frobenius norm of U on 64 samples)
        let mut buf = CMat::zeros(d, d);
        let mut umax = 0.0f64;
        for k in 0..64 {
            let x = period * k as f64 / 64.0;
            u.eval_into(x, &mut buf);
            if buf.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
                return Err(FloquetError::NonFinite(x));
            }
            umax = umax.max(buf.norm());
        }
        let big_lambda = lo.abs().max(hi.abs()) + umax + 1.0;
        // everything is computed in the balanced variables (ψ, ψ'/scale), scale ≈ √Λ
        let scale = floquet::balance(big_lambda);
        let blocks_needed = (period * big_lambda.sqrt() / BLOCK_PHASE).ceil();
        // (NaN cannot happen: Λ ≥ 1 and T > 0 are finite)
        if blocks_needed > MAX_BLOCKS as f64 {
            return Err(FloquetError::WindowTooWide {
                lo,
                hi,
                blocks: MAX_BLOCKS,
            });
        }
        let mut blocks = (blocks_needed as usize).max(1);
        // substeps per block: start from a Magnus step with phase ≤ 0.1 and double until the
        // Richardson extrapolants agree at both window ends
        let mut m = ((period * big_lambda.sqrt() / (0.1 * blocks as f64)).ceil() as usize)
            .next_power_of_two()
            .clamp(4, 1 << 12);
        let mut half = Steps::new(u, period, blocks * m / 2)?;
        let mut one = Steps::new(u, period, blocks * m)?;
        let mut previous_change: Option<f64> = None;
        let (mut substeps, substep_change, mut setup) = loop {
            let two = Steps::new(u, period, blocks * 2 * m)?;
            let mut change = 0.0f64;
            for l in [lo, hi] {
                let (s_half, s_one, s_two) = (
                    half.blocks(l, blocks, scale)?,
                    one.blocks(l, blocks, scale)?,
                    two.blocks(l, blocks, scale)?,
                );
                change = crate::linalg::nan_max(
                    change,
                    relative_change(&richardson(&s_one, &s_half), &richardson(&s_two, &s_one)),
                );
            }
            // converged, or at the rounding floor: the change no longer shrinks (the h⁸
            // error of the extrapolants would fall by 256 per doubling)
            let plateau = previous_change.is_some_and(|p: f64| change > p / 4.0);
            if change <= SUBSTEP_TOL || (plateau && change <= SUBSTEP_PLATEAU_MAX) {
                let e = Extrapolation {
                    coarse: one,
                    fine: two,
                    blocks,
                    scale,
                };
                break (2 * m, change, e);
            }
            // (a NaN change: the propagators overflow, and finer steps will not help)
            if m >= 1 << 12 || 4 * m * blocks > MAX_STEPS || change.is_nan() {
                return Err(FloquetError::NoConvergence {
                    tol: SUBSTEP_TOL,
                    steps: 2 * m * blocks,
                    change,
                });
            }
            half = one;
            one = two;
            m *= 2;
            previous_change = Some(change);
        };
        let center = 0.5 * (lo + hi);
        let radius = 0.5 * (hi - lo);
        let mut last_tail = f64::INFINITY;
        // the samples carry the setup's error: the tail cannot fall below it
        let tail_tol = TAIL_TOL.max(4.0 * substep_change);
        let plateau_max = PLATEAU_MAX.max(100.0 * substep_change);
        loop {
            let mut points = 16;
            // the previous (coarser) interpolant: accepted when doubling P no longer
            // shrinks the tail (it is the rounding noise of the samples, not truncation)
            let mut previous: Option<(usize, Vec<DMatrix<f64>>, f64)> = None;
            while points <= 128 {
                let nodes: Vec<f64> = (0..points)
                    .map(|j| {
                        center
                            + radius
                                * (std::f64::consts::PI * (j as f64 + 0.5) / points as f64).cos()
                    })
                    .collect();
                let values = nodes
                    .iter()
                    .map(|&l| setup.at(l))
                    .collect::<Result<Vec<_>, _>>()?;
                let coeffs = chebyshev_coefficients(&values, blocks, points);
                let tail = tail_size(&coeffs, blocks, points);
                last_tail = tail;
                if tail.is_nan() {
                    return Err(FloquetError::NoConvergence {
                        tol: TAIL_TOL,
                        steps: blocks * substeps,
                        change: tail,
                    });
                }
                let accepted = if tail <= tail_tol {
                    Some((points, coeffs, tail))
                } else {
                    let plateau = previous
                        .as_ref()
                        .is_some_and(|prev| prev.2 <= plateau_max && tail > prev.2 / 4.0);
                    if plateau {
                        previous.take()
                    } else {
                        previous = Some((points, coeffs, tail));
                        None
                    }
                };
                if let Some((points, coeffs, tail)) = accepted {
                    return Ok(WindowMonodromy {
                        d,
                        period,
                        lo,
                        hi,
                        blocks,
                        points,
                        substeps,
                        symmetric: u.is_symmetric(),
                        coeffs: pack(coeffs, 2 * d),
                        tail,
                        substep_change,
                        scale,
                    });
                }
                points *= 2;
            }
            if blocks >= MAX_BLOCKS {
                return Err(FloquetError::NoConvergence {
                    tol: TAIL_TOL,
                    steps: blocks * substeps,
                    change: last_tail,
                });
            }
            blocks *= 2;
            // the same Magnus step length: half the substeps per block
            substeps = (substeps / 2).max(2);
            if blocks * substeps > MAX_STEPS {
                return Err(FloquetError::NoConvergence {
                    tol: TAIL_TOL,
                    steps: blocks * substeps,
                    change: last_tail,
                });
            }
            setup = Extrapolation {
                coarse: Steps::new(u, period, blocks * substeps / 2)?,
                fine: Steps::new(u, period, blocks * substeps)?,
                blocks,
                scale,
            };
        }
    }

    /// The dimension d of the potential.
    pub fn dim(&self) -> usize {
        self.d
    }

    /// The window `(lo, hi)`.
    pub fn window(&self) -> (f64, f64) {
        (self.lo, self.hi)
    }

    /// Number of blocks B the period is split into.
    pub fn blocks(&self) -> usize {
        self.blocks
    }

    /// Number of Chebyshev points P (the interpolants have degree P − 1).
    pub fn points(&self) -> usize {
        self.points
    }

    /// Magnus 6 substeps per block of the finer of the two extrapolated runs.
    pub fn substeps(&self) -> usize {
        self.substeps
    }

    /// The largest of the last two Chebyshev coefficients of the blocks, relative to the
    /// largest coefficient: the interpolation error level.
    pub fn interpolation_tail(&self) -> f64 {
        self.tail
    }

    /// The relative change between the last two Richardson extrapolants of the setup.
    pub fn substep_change(&self) -> f64 {
        self.substep_change
    }

    /// A bound of the relative error of M(λ) on the window: the interpolation tail (×10),
    /// the setup's substep change (×2), or the rounding of the product of the blocks
    /// (8εB), whichever is largest.
    pub fn error_estimate(&self) -> f64 {
        (10.0 * self.tail)
            .max(2.0 * self.substep_change)
            .max(8.0 * f64::EPSILON * self.blocks as f64)
    }

    /// The period T.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Whether the potential is symmetric (with real λ the self-adjoint Floquet theory
    /// applies).
    pub fn is_real_symmetric(&self) -> bool {
        self.symmetric
    }

    fn check(&self, lambda: f64) -> Result<f64, FloquetError> {
        if !(lambda >= self.lo && lambda <= self.hi) {
            return Err(FloquetError::OutsideWindow {
                lambda,
                lo: self.lo,
                hi: self.hi,
            });
        }
        Ok((2.0 * lambda - self.lo - self.hi) / (self.hi - self.lo))
    }

    /// The real monodromy M(λ), λ in the window.
    pub fn matrix_real(&self, lambda: f64) -> Result<DMatrix<f64>, FloquetError> {
        let t = self.check(lambda)?.clamp(-1.0, 1.0);
        // the blocks are stored balanced for the window's scale; the product is taken
        // balanced for λ (exact rescaling by a power of two)
        let s_lambda = floquet::balance(lambda);
        let rho = s_lambda / self.scale;
        let mut m = match &self.coeffs {
            Coeffs::Four(c) => dyn_of(&product_fixed::<4>(c, self.points, t, rho)),
            Coeffs::Six(c) => dyn_of(&product_fixed::<6>(c, self.points, t, rho)),
            Coeffs::Dyn(c) => {
                let mut m: Option<DMatrix<f64>> = None;
                for block in c.chunks(self.points) {
                    let mut s = clenshaw_dyn(block, t);
                    scale_blocks(&mut s, self.d, rho);
                    m = Some(match m {
                        None => s,
                        Some(acc) => s * acc,
                    });
                }
                m.expect("at least one block")
            }
        };
        scale_blocks(&mut m, self.d, 1.0 / s_lambda);
        Ok(m)
    }

    /// The multipliers (eigenvalues of M(λ)) and the Frobenius norm of M(λ), λ in the window;
    /// for 2d = 4, 6 without a heap matrix (the real Schur form of the fixed-size product).
    pub fn multipliers(&self, lambda: f64) -> Result<(Vec<Complex64>, f64), FloquetError> {
        let t = self.check(lambda)?.clamp(-1.0, 1.0);
        let s_lambda = floquet::balance(lambda);
        let rho = s_lambda / self.scale;
        match &self.coeffs {
            Coeffs::Four(c) => {
                let mut m = product_fixed::<4>(c, self.points, t, rho);
                scale_blocks(&mut m, 2, 1.0 / s_lambda);
                eigen_fixed4(m)
            }
            Coeffs::Six(c) => {
                let mut m = product_fixed::<6>(c, self.points, t, rho);
                scale_blocks(&mut m, 3, 1.0 / s_lambda);
                eigen_fixed6(m)
            }
            Coeffs::Dyn(_) => {
                let m = self.matrix(lambda)?;
                let norm = crate::linalg::frobenius(&m);
                Ok((crate::linalg::eigenvalues(&m)?, norm))
            }
        }
    }

    /// The monodromy M(λ) as a complex matrix, λ in the window.
    pub fn matrix(&self, lambda: f64) -> Result<CMat, FloquetError> {
        Ok(self.matrix_real(lambda)?.map(|v| Complex64::new(v, 0.0)))
    }

    /// Floquet data at λ in the window ([`floquet::analyse`]).
    pub fn analyse(&self, lambda: f64) -> Result<FloquetPoint, FloquetError> {
        floquet::analyse(&self.matrix(lambda)?, self.d, lambda, self.symmetric)
    }
}

impl FloquetMap for WindowMonodromy {
    fn period(&self) -> f64 {
        self.period
    }
    fn is_real_symmetric(&self) -> bool {
        self.symmetric
    }
    fn analyse(&self, lambda: f64) -> Result<FloquetPoint, FloquetError> {
        WindowMonodromy::analyse(self, lambda)
    }
}

/// Magnus 6 steps of one length in fixed-size real arithmetic (2d = N). With
/// `A_i = A(x + c_i h; λ) = A⁰_i − λE`, `E = [[0, 0], [I, 0]]`, the parts α₂ = √15h/3 (A₃ − A₁)
/// and α₃ = 10h/3 (A₃ − 2A₂ + A₁) of the exponent ([`crate::ode::magnus::magnus_exponent`])
/// do not depend on λ and are kept; α₁ = h(A⁰₂ − λE).
struct FixedSteps<const N: usize> {
    h: f64,
    a_mid: Vec<SMatrix<f64, N, N>>,
    alpha2: Vec<SMatrix<f64, N, N>>,
    alpha3: Vec<SMatrix<f64, N, N>>,
}

impl<const N: usize> FixedSteps<N> {
    fn new(u: &dyn Potential, period: f64, n_steps: usize) -> Result<Self, FloquetError> {
        let d = N / 2;
        let h = period / n_steps as f64;
        let mut buf = CMat::zeros(d, d);
        let mut sample = |x: f64| -> Result<SMatrix<f64, N, N>, FloquetError> {
            u.eval_into(x, &mut buf);
            let mut a = SMatrix::<f64, N, N>::zeros();
            for i in 0..d {
                a[(i, d + i)] = 1.0;
                for j in 0..d {
                    let v = buf[(i, j)].re;
                    if !v.is_finite() {
                        return Err(FloquetError::NonFinite(x));
                    }
                    a[(d + i, j)] = v;
                }
            }
            Ok(a)
        };
        let nodes = MagnusOrder::Six.gauss_nodes();
        let (mut a_mid, mut alpha2, mut alpha3) = (Vec::new(), Vec::new(), Vec::new());
        for k in 0..n_steps {
            let x0 = k as f64 * h;
            let a1 = sample(x0 + nodes[0] * h)?;
            let a2 = sample(x0 + nodes[1] * h)?;
            let a3 = sample(x0 + nodes[2] * h)?;
            alpha2.push((a3 - a1) * (15f64.sqrt() * h / 3.0));
            alpha3.push((a3 - a2 * 2.0 + a1) * (10.0 * h / 3.0));
            a_mid.push(a2);
        }
        Ok(FixedSteps {
            h,
            a_mid,
            alpha2,
            alpha3,
        })
    }

    /// The block propagators at λ in the balanced variables (ψ, ψ'/scale).
    fn blocks(&self, lambda: f64, blocks: usize, scale: f64) -> Vec<DMatrix<f64>> {
        let d = N / 2;
        let per = self.a_mid.len() / blocks;
        let comm = |a: &SMatrix<f64, N, N>, b: &SMatrix<f64, N, N>| a * b - b * a;
        (0..blocks)
            .map(|b| {
                let mut m = SMatrix::<f64, N, N>::identity();
                for k in b * per..(b + 1) * per {
                    let mut alpha1 = self.a_mid[k];
                    for i in 0..d {
                        alpha1[(d + i, i)] -= lambda;
                    }
                    alpha1 *= self.h;
                    let (alpha2, alpha3) = (&self.alpha2[k], &self.alpha3[k]);
                    let c1 = comm(&alpha1, alpha2);
                    let c2 = comm(&alpha1, &(alpha3 * 2.0 + c1)) * (-1.0 / 60.0);
                    let left = alpha1 * -20.0 - alpha3 + c1;
                    let mut omega =
                        alpha1 + alpha3 / 12.0 + comm(&left, &(alpha2 + c2)) * (1.0 / 240.0);
                    scale_blocks(&mut omega, d, scale);
                    m = expm_fixed(&omega) * m;
                }
                dyn_of(&m)
            })
            .collect()
    }
}

/// Magnus 6 steps over the period: fixed-size for 2d = 4, 6, else the λ-polynomial
/// exponents of [`Monodromy`].
enum Steps {
    Four(FixedSteps<4>),
    Six(FixedSteps<6>),
    Dyn(Monodromy),
}

impl Steps {
    fn new(u: &dyn Potential, period: f64, n_steps: usize) -> Result<Self, FloquetError> {
        Ok(match 2 * u.dim() {
            4 => Steps::Four(FixedSteps::new(u, period, n_steps)?),
            6 => Steps::Six(FixedSteps::new(u, period, n_steps)?),
            _ => Steps::Dyn(Monodromy::new(u, MagnusOrder::Six, n_steps)?),
        })
    }

    /// The propagators of `blocks` equal consecutive parts of the period at λ, in the
    /// balanced variables (ψ, ψ'/scale).
    fn blocks(
        &self,
        lambda: f64,
        blocks: usize,
        scale: f64,
    ) -> Result<Vec<DMatrix<f64>>, FloquetError> {
        match self {
            Steps::Four(s) => Ok(s.blocks(lambda, blocks, scale)),
            Steps::Six(s) => Ok(s.blocks(lambda, blocks, scale)),
            Steps::Dyn(m) => {
                let mut b = m.block_propagators(lambda, blocks)?;
                for x in &mut b {
                    scale_blocks(x, m.dim(), scale);
                }
                Ok(b)
            }
        }
    }
}

/// `(64 S_fine − S_coarse)/63` blockwise (Magnus 6 with steps h and 2h).
fn richardson(fine: &[DMatrix<f64>], coarse: &[DMatrix<f64>]) -> Vec<DMatrix<f64>> {
    fine.iter()
        .zip(coarse)
        .map(|(f, c)| (f * 64.0 - c) / 63.0)
        .collect()
}

/// Magnus 6 over the period with B·m/2 and B·m steps: the two runs whose block propagators
/// are combined by Richardson extrapolation.
struct Extrapolation {
    coarse: Steps,
    fine: Steps,
    blocks: usize,
    scale: f64,
}

impl Extrapolation {
    fn at(&self, lambda: f64) -> Result<Vec<DMatrix<f64>>, FloquetError> {
        Ok(richardson(
            &self.fine.blocks(lambda, self.blocks, self.scale)?,
            &self.coarse.blocks(lambda, self.blocks, self.scale)?,
        ))
    }
}

fn relative_change(a: &[DMatrix<f64>], b: &[DMatrix<f64>]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm() / y.norm())
        .fold(0.0, crate::linalg::nan_max)
}

/// Chebyshev coefficients (first-kind points, constant term halved) of every block:
/// `out[b·P + k]`.
fn chebyshev_coefficients(
    values: &[Vec<DMatrix<f64>>],
    blocks: usize,
    points: usize,
) -> Vec<DMatrix<f64>> {
    let n = values[0][0].nrows();
    let mut out = vec![DMatrix::<f64>::zeros(n, n); blocks * points];
    for b in 0..blocks {
        for k in 0..points {
            let c = &mut out[b * points + k];
            for (j, v) in values.iter().enumerate() {
                let w = (std::f64::consts::PI * k as f64 * (j as f64 + 0.5) / points as f64).cos();
                *c += &v[b] * w;
            }
            *c *= if k == 0 { 1.0 } else { 2.0 } / points as f64;
        }
    }
    out
}

/// Largest of the last two coefficients of any block relative to that block's largest.
fn tail_size(coeffs: &[DMatrix<f64>], blocks: usize, points: usize) -> f64 {
    (0..blocks)
        .map(|b| {
            let block = &coeffs[b * points..(b + 1) * points];
            let scale = block.iter().map(|c| c.amax()).fold(0.0, f64::max);
            let tail = block[points - 2].amax().max(block[points - 1].amax());
            tail / scale.max(f64::MIN_POSITIVE)
        })
        .fold(0.0, crate::linalg::nan_max)
}

fn pack(coeffs: Vec<DMatrix<f64>>, n: usize) -> Coeffs {
    match n {
        4 => Coeffs::Four(coeffs.iter().map(fixed_of::<4>).collect()),
        6 => Coeffs::Six(coeffs.iter().map(fixed_of::<6>).collect()),
        _ => Coeffs::Dyn(coeffs),
    }
}

fn fixed_of<const N: usize>(m: &DMatrix<f64>) -> SMatrix<f64, N, N> {
    SMatrix::<f64, N, N>::from_fn(|i, j| m[(i, j)])
}

/// Eigenvalues and Frobenius norm of a fixed-size real matrix (real Schur form; the complex
/// Schur form of [`crate::linalg::eigenvalues`] if that does not converge).
macro_rules! eigen_fixed {
    ($name:ident, $n:literal) => {
        fn $name(m: SMatrix<f64, $n, $n>) -> Result<(Vec<Complex64>, f64), FloquetError> {
            let norm = m.norm();
            match nalgebra::linalg::Schur::try_new(m, f64::EPSILON, 10_000) {
                Some(s) => Ok((s.complex_eigenvalues().iter().copied().collect(), norm)),
                None => {
                    let c = CMat::from_fn($n, $n, |i, j| Complex64::new(m[(i, j)], 0.0));
                    Ok((crate::linalg::eigenvalues(&c)?, norm))
                }
            }
        }
    };
}
eigen_fixed!(eigen_fixed4, 4);
eigen_fixed!(eigen_fixed6, 6);

/// Clenshaw's recurrence `b_k = c_k + 2t b_{k+1} − b_{k+2}`, `f = c_0 + t b_1 − b_2`.
fn clenshaw_fixed<const N: usize>(c: &[SMatrix<f64, N, N>], t: f64) -> SMatrix<f64, N, N> {
    let mut b1 = SMatrix::<f64, N, N>::zeros();
    let mut b2 = SMatrix::<f64, N, N>::zeros();
    let t2 = 2.0 * t;
    for ck in c[1..].iter().rev() {
        let b0 = ck + b1 * t2 - b2;
        b2 = b1;
        b1 = b0;
    }
    c[0] + b1 * t - b2
}

/// The product of the blocks at t, each first rebalanced by the exact power of two `rho`
/// (from the window's scale to the one of λ).
fn product_fixed<const N: usize>(
    c: &[SMatrix<f64, N, N>],
    points: usize,
    t: f64,
    rho: f64,
) -> SMatrix<f64, N, N> {
    let block = |b: &[SMatrix<f64, N, N>]| {
        let mut s = clenshaw_fixed(b, t);
        scale_blocks(&mut s, N / 2, rho);
        s
    };
    let mut blocks = c.chunks(points);
    let mut m = block(blocks.next().expect("at least one block"));
    for b in blocks {
        m = block(b) * m;
    }
    m
}

fn clenshaw_dyn(c: &[DMatrix<f64>], t: f64) -> DMatrix<f64> {
    let n = c[0].nrows();
    let mut b1 = DMatrix::<f64>::zeros(n, n);
    let mut b2 = DMatrix::<f64>::zeros(n, n);
    for ck in c[1..].iter().rev() {
        let b0 = ck + &b1 * (2.0 * t) - &b2;
        b2 = b1;
        b1 = b0;
    }
    &c[0] + b1 * t - b2
}

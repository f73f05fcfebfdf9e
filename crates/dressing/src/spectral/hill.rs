//! Hill's method: the Floquet–Bloch operators of the periodic operator (schper) as Hermitian
//! matrices, with a convergence check on the number of Fourier modes.
//!
//! For a T-periodic real symmetric potential U and a quasi-momentum θ, the Floquet–Bloch
//! operator `L(θ) = −(D + iθ/T)² + U` on functions of period T is self-adjoint with compact
//! resolvent; its eigenvalues are the λ at which `e^{iθ}` is a Floquet multiplier of
//! `−ψ'' + Uψ = λψ`. In the Fourier basis `e^{i(2πm + θ)x/T} ⊗ e_j`, `|m| ≤ N`, it is the
//! Hermitian *Hill matrix*
//!
//! ```text
//! H(θ)_{mn} = k_m(θ)² δ_{mn} I + Û_{m−n},     k_m(θ) = (2πm + θ)/T,
//! ```
//!
//! where `Û_k = (1/T)∫₀ᵀ U(x) e^{−2πikx/T} dx`. θ = 0 gives the periodic eigenvalues
//! (multiplier 1), θ = π the antiperiodic ones (multiplier −1), each with its multiplicity.
//!
//! Truncation to |m| ≤ N is a Rayleigh–Ritz projection, so the j-th eigenvalue of the
//! truncated matrix is an upper bound of the j-th true eigenvalue (min-max) and decreases to
//! it as N grows; [`HillOperator::converged`] increases N until the eigenvalues below a cut
//! no longer move. H depends on θ only through its diagonal, `H'(θ) = diag(2k_m(θ)/T)` and
//! `H'' = (2/T²) I`, which is what the band-function analysis of [`crate::spectral::bloch`]
//! uses (Hellmann–Feynman slopes and curvatures).

use crate::linalg::CMat;
use crate::spectral::Potential;
use faer::c64;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::{Mat, Par};
use num_complex::Complex64;
use std::f64::consts::PI;

/// The largest Hill matrix (rows) the methods of this module build: a dense Hermitian
/// eigenproblem of this size takes about a second.
pub const MAX_MATRIX: usize = 2400;

/// Which boundary condition over one period.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// ψ(x + T) = ψ(x): θ = 0.
    Periodic,
    /// ψ(x + T) = −ψ(x): θ = π.
    Antiperiodic,
}

impl Boundary {
    /// The quasi-momentum θ of the boundary condition.
    pub fn theta(&self) -> f64 {
        match self {
            Boundary::Periodic => 0.0,
            Boundary::Antiperiodic => PI,
        }
    }
}

/// Errors of Hill's method.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HillError {
    /// The potential has no period.
    #[error("the potential is not periodic: Hill's method needs a period T (give `period`)")]
    NotPeriodic,
    /// The period is not a finite number in [`crate::limits::MIN_PERIOD`],
    /// [`crate::limits::MAX_PERIOD`].
    #[error("{}", crate::spectral::potential::PeriodRangeError(*.0))]
    BadPeriod(f64),
    /// The potential gave a non-finite value.
    #[error("the potential is not finite at x = {0}")]
    NonFinite(f64),
    /// Hill matrices need a real symmetric (self-adjoint) potential.
    #[error(
        "Hill's method here needs a real symmetric (self-adjoint) potential; for a complex or \
         non-symmetric one, ask for Floquet multipliers at given λ"
    )]
    NotSelfAdjoint,
    /// The window needs a larger Hill matrix than the limit.
    #[error(
        "the Hill matrices for the window up to λ = {lambda_max:e} need {size} rows (more than \
         {limit}): split the window into narrower ones (the rows grow with the width of the \
         window in √λ)"
    )]
    TooLarge {
        /// The cut the eigenvalues were needed up to.
        lambda_max: f64,
        /// Rows needed.
        size: usize,
        /// The limit [`MAX_MATRIX`].
        limit: usize,
    },
    /// A coupled potential on a wide window: the certified θ-sweep would need many
    /// eigen-decompositions of large Hill matrices.
    #[error(
        "the window needs Hill matrices with {size} rows, and the certified θ-sweep of a coupled \
         potential is limited to {limit} rows (hundreds of eigen-decompositions of that size); \
         split the window into narrower ones (a window high up the spectrum needs few rows)"
    )]
    SweepTooLarge {
        /// Rows needed.
        size: usize,
        /// The limit.
        limit: usize,
    },
    /// The eigenvalues did not settle as the number of Fourier modes grew.
    #[error(
        "the Hill eigenvalues up to λ = {lambda_max:e} did not converge with up to {modes} \
         Fourier modes (last change {change:e}): the potential is not smooth enough for Hill's \
         method at this accuracy"
    )]
    NoConvergence {
        /// The cut.
        lambda_max: f64,
        /// The largest mode count tried.
        modes: usize,
        /// The last relative change of the eigenvalues.
        change: f64,
    },
    /// The dense eigensolver failed.
    #[error("the Hermitian eigensolver did not converge on a Hill matrix")]
    Eigen,
}

/// The Fourier series `U(x) = Σ Û_k e^{2πikx/T}` of a T-periodic potential, resolved to
/// rounding: the number of samples M is doubled from 64 until the coefficients from M and 2M
/// samples agree (aliasing would make them differ) and the upper half of the 2M set is at the
/// rounding noise of the sums (100 × 4ε max‖U‖ √(2M)); the coefficients beyond the last one
/// above the noise are dropped. What is dropped (and, for a potential not resolved with 8192
/// samples, the whole upper half) is the aliasing estimate: its sum bounds the change of the
/// Hill eigenvalues by Weyl's inequality when the coefficients decay.
#[derive(Debug, Clone)]
pub struct FourierSeries {
    d: usize,
    period: f64,
    /// Û_k for k = −K..=K at index k + K.
    coeffs: Vec<CMat>,
    u_norm: f64,
    u_min: f64,
    aliasing: f64,
}

/// The largest number of samples per period of a Fourier series.
const MAX_SAMPLES: usize = 8192;

impl FourierSeries {
    /// The Fourier series of `u` (see the type's documentation).
    pub fn new(u: &dyn Potential) -> Result<Self, HillError> {
        let period = u.period().ok_or(HillError::NotPeriodic)?;
        if !crate::spectral::potential::period_in_range(period) {
            return Err(HillError::BadPeriod(period));
        }
        let mut m = 64;
        let mut prev = Self::sampled(u, period, m)?;
        loop {
            let next = Self::sampled(u, period, 2 * m)?;
            let scale = next.u_norm.max(1.0);
            // the rounding noise of a coefficient summed from 2m samples
            let noise = 4.0 * f64::EPSILON * scale * ((2 * m) as f64).sqrt();
            let half = m as i64 / 2;
            let agree = (-half + 1..half)
                .all(|k| crate::linalg::frobenius(&(prev.coef(k) - next.coef(k))) <= 100.0 * noise);
            let upper = |s: &FourierSeries, k: i64| {
                crate::linalg::frobenius(&s.coef(k)) + crate::linalg::frobenius(&s.coef(-k))
            };
            let tail_max = (half..m as i64)
                .map(|k| upper(&next, k))
                .fold(0.0, f64::max);
            let resolved = agree && tail_max <= 100.0 * noise;
            if resolved || 2 * m >= MAX_SAMPLES {
                let mut out = next;
                // drop the end of the series below the rounding noise (its sum joins the
                // aliasing estimate)
                let kk = (out.coeffs.len() - 1) as i64 / 2;
                let upper_half: f64 = (half..m as i64).map(|k| upper(&out, k)).sum();
                let keep = (0..=kk)
                    .rev()
                    .find(|&k| upper(&out, k) > noise)
                    .unwrap_or(0)
                    .max(1);
                let dropped: f64 = (keep + 1..=kk).map(|k| upper(&out, k)).sum();
                out.coeffs = out.coeffs[(kk - keep) as usize..=(kk + keep) as usize].to_vec();
                out.aliasing = dropped
                    + if resolved {
                        0.0
                    } else {
                        // not resolved within the sampling limit: all of the upper half
                        upper_half
                    };
                // between the samples the trigonometric interpolant can dip below the
                // sampled minimum by at most ‖U''‖Δx²/8 ≤ 0.31 max‖U‖ for content up to a
                // quarter of the sampling rate
                out.u_min -= 0.31 * out.u_norm + out.aliasing;
                return Ok(out);
            }
            prev = next;
            m *= 2;
        }
    }

    /// Coefficients |k| < m/2 from m samples, with the sampled max‖U‖ and min λ_min(U).
    fn sampled(u: &dyn Potential, period: f64, m: usize) -> Result<Self, HillError> {
        let d = u.dim();
        let mut samples = Vec::with_capacity(m);
        let mut buf = CMat::zeros(d, d);
        let mut u_norm = 0.0f64;
        let mut u_min = f64::INFINITY;
        for s in 0..m {
            let x = period * s as f64 / m as f64;
            u.eval_into(x, &mut buf);
            if buf.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
                return Err(HillError::NonFinite(x));
            }
            u_norm = u_norm.max(crate::linalg::frobenius(&buf));
            let herm = (&buf + buf.adjoint()) * Complex64::new(0.5, 0.0);
            let low = nalgebra::linalg::SymmetricEigen::new(herm)
                .eigenvalues
                .iter()
                .fold(f64::INFINITY, |a, &b| a.min(b));
            u_min = u_min.min(low);
            samples.push(buf.clone());
        }
        let tw: Vec<Complex64> = (0..m)
            .map(|s| Complex64::from_polar(1.0, -2.0 * PI * s as f64 / m as f64))
            .collect();
        let kk = (m / 2 - 1) as i64;
        let coeffs = (-kk..=kk)
            .map(|k| {
                let mut acc = CMat::zeros(d, d);
                for (s, ux) in samples.iter().enumerate() {
                    let idx = (k * s as i64).rem_euclid(m as i64) as usize;
                    acc += ux * tw[idx];
                }
                acc / Complex64::new(m as f64, 0.0)
            })
            .collect();
        Ok(FourierSeries {
            d,
            period,
            coeffs,
            u_norm,
            u_min,
            aliasing: 0.0,
        })
    }

    /// A series from its coefficients Û_k, k = −K..=K (the components of a decoupled
    /// potential), with the bounds of the original.
    pub(crate) fn from_coefficients(like: &FourierSeries, coeffs: Vec<CMat>) -> Self {
        FourierSeries {
            d: coeffs[0].nrows(),
            period: like.period,
            coeffs,
            u_norm: like.u_norm,
            u_min: like.u_min,
            aliasing: like.aliasing,
        }
    }

    /// The coefficient Û_k (zero beyond the series).
    pub fn coef(&self, k: i64) -> CMat {
        let kk = ((self.coeffs.len() - 1) / 2) as i64;
        if k.abs() > kk {
            CMat::zeros(self.d, self.d)
        } else {
            self.coeffs[(k + kk) as usize].clone()
        }
    }

    /// The coefficients Û_k, k = −K..=K (index k + K).
    pub fn coefficients(&self) -> &[CMat] {
        &self.coeffs
    }

    /// The dimension d.
    pub fn dim(&self) -> usize {
        self.d
    }

    /// The period T.
    pub fn period(&self) -> f64 {
        self.period
    }
}

/// The Hill matrices H(θ) of a T-periodic potential in the basis of the Fourier modes
/// `m ∈ modes`: all |m| ≤ N, or, for a window far above the bottom of the spectrum, the two
/// clusters of modes whose kinetic energy `k_m(θ)²` lies near the window (a *local* basis; the
/// modes left out have kinetic energies far from the window and couple to its eigenvectors
/// only through their exponentially small tails, which [`HillOperator::converged`] checks by
/// widening the clusters).
#[derive(Debug, Clone)]
pub struct HillOperator {
    series: FourierSeries,
    modes: Vec<i64>,
    real_symmetric: bool,
}

/// Eigenvalues of H(θ) with all eigenvectors (columns, in the order of the values).
#[derive(Debug, Clone)]
pub struct BlochEigen {
    /// The quasi-momentum.
    pub theta: f64,
    /// All eigenvalues, ascending.
    pub values: Vec<f64>,
    /// The orthonormal eigenvectors, column j for `values[j]`.
    pub vectors: Mat<c64>,
}

/// The modes of a basis for eigenvalues in [lo, hi]: those whose kinetic energy k_m(θ)² for
/// some θ ∈ [0, π] lies in `[lo − Δ, hi + Δ]`, `Δ = 2 max‖U‖ + 1`, widened by `w` modes on each
/// side of each cluster; all |m| ≤ N when the clusters meet at m = 0. More than `max_modes`
/// modes (counted before any is listed: a potential of size 1e19 would ask for billions) is
/// `Err` with the count.
fn window_modes(
    period: f64,
    unorm: f64,
    lo: f64,
    hi: f64,
    w: usize,
    max_modes: usize,
) -> Result<Vec<i64>, f64> {
    let delta = 2.0 * unorm + 1.0;
    let k_top = (hi + delta).max(0.0).sqrt();
    let k_bot = (lo - delta).max(0.0).sqrt();
    // k_m(θ) = (2πm + θ)/T covers [2πm/T, (2πm + π)/T] for m ≥ 0 and the mirror for m < 0
    let top = (k_top * period / (2.0 * PI)).floor() + w as f64;
    let bot = ((k_bot * period - PI) / (2.0 * PI)).ceil() - w as f64;
    let count = if bot <= 1.0 {
        2.0 * top + 1.0
    } else {
        2.0 * (top - bot + 1.0)
    };
    // (a NaN count, from a NaN norm, is refused too)
    if count.is_nan() || count > max_modes as f64 {
        return Err(count);
    }
    let (top, bot) = (top as i64, bot as i64);
    if bot <= 1 {
        return Ok((-top..=top).collect());
    }
    let mut m: Vec<i64> = (-top..=-bot).collect();
    m.extend(bot..=top);
    Ok(m)
}

/// Refuse, before any sampling, a window whose Hill matrices would exceed `max_rows` (an
/// estimate of the modes near it: the clusters of k ∈ [√lo, √hi] and a margin).
fn check_rows(period: f64, d: usize, lo: f64, hi: f64, max_rows: usize) -> Result<(), HillError> {
    let rows = if lo.is_finite() && hi.is_finite() {
        let kt = (hi.max(0.0) + 1.0).sqrt() * period / PI;
        let kb = lo.max(0.0).sqrt() * period / PI;
        (2.0 * (kt - kb) + 10.0) * d as f64
    } else {
        f64::INFINITY
    };
    if rows <= max_rows as f64 {
        Ok(())
    } else {
        Err(HillError::TooLarge {
            lambda_max: hi,
            size: rows.min(usize::MAX as f64) as usize,
            limit: max_rows,
        })
    }
}

impl HillOperator {
    /// The Hill operator of a Fourier series on the given modes.
    pub fn with_modes(series: FourierSeries, modes: Vec<i64>, real_symmetric: bool) -> Self {
        HillOperator {
            series,
            modes,
            real_symmetric,
        }
    }

    /// The same operator for another potential's series (a component of a decoupled one).
    pub(crate) fn with_series(&self, series: FourierSeries) -> Self {
        HillOperator {
            series,
            modes: self.modes.clone(),
            real_symmetric: true,
        }
    }

    /// Choose the basis so that every eigenvalue of H(0) and H(π) in [lo, hi] is converged:
    /// the modes near the window (a local basis) widened by w modes, w grown by a quarter
    /// (at least 2) from 4 until the eigenvalues in [lo − δ, hi + δ] (δ = a tenth of the level
    /// spacing) are as many and change by less than 1e-13 relative, or by less than the
    /// rounding of the eigensolver, `8ε‖H‖` for both matrices. (A dense Hermitian
    /// eigensolver is accurate to about ε‖H‖ in absolute terms, which is why the basis is not
    /// made larger than needed; for the basis of all |m| ≤ N, Rayleigh–Ritz values decrease
    /// to the true ones, and the change bounds the error of the coarser basis.) Returns the
    /// finer operator and the estimated absolute error of its eigenvalues: the last change,
    /// the rounding (4ε‖H‖) or the aliasing estimate of the Fourier series, whichever is
    /// largest.
    pub fn converged(u: &dyn Potential, lo: f64, hi: f64) -> Result<(Self, f64), HillError> {
        if !(u.is_real() && u.is_symmetric()) {
            return Err(HillError::NotSelfAdjoint);
        }
        let period = u.period().ok_or(HillError::NotPeriodic)?;
        if !crate::spectral::potential::period_in_range(period) {
            return Err(HillError::BadPeriod(period));
        }
        check_rows(period, u.dim(), lo, hi, MAX_MATRIX)?;
        Self::converged_with(&FourierSeries::new(u)?, lo, hi, MAX_MATRIX)
    }

    /// [`HillOperator::converged`] for a Fourier series already computed, with Hill matrices
    /// of at most `max_rows` rows.
    pub fn converged_with(
        series: &FourierSeries,
        lo: f64,
        hi: f64,
        max_rows: usize,
    ) -> Result<(Self, f64), HillError> {
        let (period, d) = (series.period, series.d);
        check_rows(period, d, lo, hi, max_rows)?;
        let series = series.clone();
        let unorm = series.u_norm;
        let real_symmetric = true;
        let spacing = 2.0 * PI / period * (2.0 * hi.max(0.0).sqrt() + 2.0 * PI / period);
        let (clo, chi) = (lo - 0.1 * spacing, hi + 0.1 * spacing);
        let build = |w: usize| -> Result<HillOperator, HillError> {
            let modes =
                window_modes(period, unorm, clo, chi, w, max_rows / d.max(1)).map_err(|count| {
                    HillError::TooLarge {
                        lambda_max: hi,
                        size: (count * d as f64).min(usize::MAX as f64) as usize,
                        limit: max_rows,
                    }
                })?;
            let size = modes.len() * d;
            if size > max_rows {
                return Err(HillError::TooLarge {
                    lambda_max: hi,
                    size,
                    limit: max_rows,
                });
            }
            Ok(HillOperator::with_modes(
                series.clone(),
                modes,
                real_symmetric,
            ))
        };
        let in_window = |v: Vec<f64>| -> Vec<f64> {
            v.into_iter().filter(|l| *l >= clo && *l <= chi).collect()
        };
        let mut w = 4;
        let mut coarse = build(w)?;
        let mut change = f64::INFINITY;
        loop {
            let next_w = w + (w / 4).max(2);
            let fine = match build(next_w) {
                Ok(f) => f,
                Err(HillError::TooLarge { .. }) => {
                    return Err(HillError::NoConvergence {
                        lambda_max: hi,
                        modes: coarse.modes.len(),
                        change,
                    })
                }
                Err(e) => return Err(e),
            };
            let noise = 8.0 * f64::EPSILON * (coarse.norm_bound() + fine.norm_bound());
            change = 0.0;
            let mut abs_change = 0.0f64;
            let mut settled = true;
            for th in [0.0, PI] {
                let a = in_window(coarse.eigenvalues(th)?);
                let b = in_window(fine.eigenvalues(th)?);
                if a.len() != b.len() {
                    settled = false;
                    change = f64::INFINITY;
                    continue;
                }
                for (x, y) in a.iter().zip(&b) {
                    let c = (x - y).abs();
                    abs_change = crate::linalg::nan_max(abs_change, c);
                    change = crate::linalg::nan_max(change, c / x.abs().max(1.0));
                    settled &= c <= 1e-13 * x.abs().max(1.0) || c <= noise;
                }
            }
            if settled {
                let rounding = 4.0 * f64::EPSILON * fine.norm_bound();
                let err = abs_change.max(rounding).max(fine.series.aliasing);
                return Ok((fine, err));
            }
            coarse = fine;
            w = next_w;
        }
    }

    /// The dimension d of the potential.
    pub fn dim(&self) -> usize {
        self.series.d
    }

    /// The period T.
    pub fn period(&self) -> f64 {
        self.series.period
    }

    /// The number of Fourier modes in the basis.
    pub fn modes(&self) -> usize {
        self.modes.len()
    }

    /// Whether the basis leaves out the lowest modes (a local basis for a high window).
    pub fn is_local(&self) -> bool {
        let n = self.modes.len() as i64;
        self.modes.first().is_some_and(|&m| m != -(n - 1) / 2)
    }

    /// The number of rows of the Hill matrices, (number of modes)·d.
    pub fn size(&self) -> usize {
        self.modes.len() * self.series.d
    }

    /// An upper bound of max‖U(x)‖ (Frobenius norm over the samples).
    pub fn u_norm(&self) -> f64 {
        self.series.u_norm
    }

    /// A lower bound of the lowest eigenvalue of U(x) (of its trigonometric interpolant).
    pub fn u_min(&self) -> f64 {
        self.series.u_min
    }

    /// The aliasing estimate of the Fourier series.
    pub fn aliasing(&self) -> f64 {
        self.series.aliasing
    }

    /// Whether the potential was real symmetric.
    pub fn is_real_symmetric(&self) -> bool {
        self.real_symmetric
    }

    /// The Fourier series.
    pub fn series(&self) -> &FourierSeries {
        &self.series
    }

    /// A bound of ‖H(θ)‖ over θ ∈ [0, π]: the largest kinetic energy plus max‖U‖.
    pub fn norm_bound(&self) -> f64 {
        let m = self.modes.iter().map(|m| m.abs()).max().unwrap_or(0) as f64;
        let k = (2.0 * PI * m + PI) / self.series.period;
        k * k + self.series.u_norm
    }

    /// The diagonal of `H'(θ)`: `2k_m(θ)/T` repeated d times per mode m.
    pub fn slope_diagonal(&self, theta: f64) -> Vec<f64> {
        let t = self.series.period;
        let mut out = Vec::with_capacity(self.size());
        for &m in &self.modes {
            let k = (2.0 * PI * m as f64 + theta) / t;
            for _ in 0..self.series.d {
                out.push(2.0 * k / t);
            }
        }
        out
    }

    /// The Hill matrix H(θ) (lower triangle and diagonal filled; the eigensolver reads only
    /// those).
    pub fn matrix(&self, theta: f64) -> Mat<c64> {
        let d = self.series.d;
        let size = self.size();
        let kk = ((self.series.coeffs.len() - 1) / 2) as i64;
        let mut h = Mat::<c64>::zeros(size, size);
        for (ia, &a) in self.modes.iter().enumerate() {
            let ra = ia * d;
            for (ib, &b) in self.modes.iter().enumerate().take(ia + 1) {
                let diff = a - b;
                if diff.abs() > kk {
                    continue;
                }
                let rb = ib * d;
                let blk = &self.series.coeffs[(diff + kk) as usize];
                for i in 0..d {
                    for j in 0..d {
                        let z = blk[(i, j)];
                        h[(ra + i, rb + j)] = c64::new(z.re, z.im);
                    }
                }
            }
            let k = (2.0 * PI * a as f64 + theta) / self.series.period;
            for i in 0..d {
                // the Hermitian part of the diagonal block (U real symmetric makes it real)
                let z = self.series.coeffs[kk as usize][(i, i)];
                h[(ra + i, ra + i)] = c64::new(k * k + z.re, 0.0);
            }
        }
        h
    }

    fn evd(&self, theta: f64, vectors: bool) -> Result<(Vec<f64>, Option<Mat<c64>>), HillError> {
        let h = self.matrix(theta);
        let size = self.size();
        let mut s = faer::diag::Diag::<c64>::zeros(size);
        let mut u = vectors.then(|| Mat::<c64>::zeros(size, size));
        let compute = if vectors {
            faer::linalg::evd::ComputeEigenvectors::Yes
        } else {
            faer::linalg::evd::ComputeEigenvectors::No
        };
        let req = faer::linalg::evd::self_adjoint_evd_scratch::<c64>(
            size,
            compute,
            Par::Seq,
            Default::default(),
        );
        let mut mem = MemBuffer::new(req);
        faer::linalg::evd::self_adjoint_evd(
            h.as_ref(),
            s.as_mut(),
            u.as_mut().map(|m| m.as_mut()),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .map_err(|_| HillError::Eigen)?;
        let values: Vec<f64> = (0..size).map(|i| s[i].re).collect();
        if values.iter().any(|v| !v.is_finite()) {
            return Err(HillError::Eigen);
        }
        Ok((values, u))
    }

    /// All eigenvalues of H(θ), ascending.
    pub fn eigenvalues(&self, theta: f64) -> Result<Vec<f64>, HillError> {
        Ok(self.evd(theta, false)?.0)
    }

    /// All eigenvalues and eigenvectors of H(θ).
    pub fn eigen(&self, theta: f64) -> Result<BlochEigen, HillError> {
        let (values, vectors) = self.evd(theta, true)?;
        Ok(BlochEigen {
            theta,
            values,
            vectors: vectors.expect("requested"),
        })
    }
}

/// The eigenvalues below `lambda_max` of L with the given boundary condition (ascending,
/// with multiplicity), by Hill's method converged in the number of Fourier modes
/// ([`HillOperator::converged`]).
pub fn eigenvalues(
    u: &dyn Potential,
    boundary: Boundary,
    lambda_max: f64,
) -> Result<Vec<f64>, HillError> {
    // (a lower end far below the spectrum: the basis of all |m| ≤ N)
    let (h, _) = HillOperator::converged(u, -1e300, lambda_max)?;
    let mut v = h.eigenvalues(boundary.theta())?;
    v.retain(|l| *l <= lambda_max);
    Ok(v)
}

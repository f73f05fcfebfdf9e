//! Matrix potentials U(x) of `L = −D² + U(x)`.

use crate::linalg::CMat;
use num_complex::Complex64;

/// A d×d complex matrix potential `U(x)` on the real line.
///
/// Implementations evaluate U at real x into a preallocated matrix; they tell whether U is
/// periodic (and with which period), real, and symmetric (`U = Uᵀ`), which decides which
/// spectral methods apply (self-adjoint Floquet theory needs real symmetric U).
pub trait Potential: Send + Sync {
    /// The dimension d.
    fn dim(&self) -> usize;
    /// Write `U(x)` into `out` (d×d).
    fn eval_into(&self, x: f64, out: &mut CMat);
    /// The period T if `U(x + T) = U(x)`.
    fn period(&self) -> Option<f64>;
    /// Whether `U(x)` is real for every real x.
    fn is_real(&self) -> bool;
    /// Whether `U(x) = U(x)ᵀ` for every real x.
    fn is_symmetric(&self) -> bool;
    /// `U(x)` as a new matrix.
    fn eval(&self, x: f64) -> CMat {
        let d = self.dim();
        let mut out = CMat::zeros(d, d);
        self.eval_into(x, &mut out);
        out
    }
}

/// A potential that does not repeat with the period it declares (schper needs U(x + T) = U(x)).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "the potential is not periodic with period T = {period}: entry U[{row}][{col}] changes by \
     {mismatch:.3e} between x = {x:.6e} and x + T (its entries are up to {scale:.3e} in size); \
     give the period of the potential"
)]
pub struct PeriodError {
    /// The declared period.
    pub period: f64,
    /// Row of the entry (1-based).
    pub row: usize,
    /// Column of the entry (1-based).
    pub col: usize,
    /// Where the mismatch is largest.
    pub x: f64,
    /// |U(x + T) − U(x)| there.
    pub mismatch: f64,
    /// The largest |U_ij| on the samples.
    pub scale: f64,
}

/// Whether a period is one the spectral methods take: finite, between
/// [`crate::limits::MIN_PERIOD`] and [`crate::limits::MAX_PERIOD`].
pub fn period_in_range(t: f64) -> bool {
    (crate::limits::MIN_PERIOD..=crate::limits::MAX_PERIOD).contains(&t)
}

/// A period outside the range of [`period_in_range`].
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error(
    "the period {0:e} is outside the range {min:e} to {max:e} that the spectral methods take \
     (a shorter period makes the multipliers of bands and gaps agree to within rounding, a \
     longer one needs Hill matrices too large for any window); rescale x",
    min = crate::limits::MIN_PERIOD,
    max = crate::limits::MAX_PERIOD
)]
pub struct PeriodRangeError(pub f64);

/// Check a period against [`period_in_range`].
pub fn check_period_range(t: f64) -> Result<(), PeriodRangeError> {
    if period_in_range(t) {
        Ok(())
    } else {
        Err(PeriodRangeError(t))
    }
}

/// A potential too large for the band structure or the discrete levels.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error(
    "the potential is {d}×{d}, above the limit {limit}×{limit} of the band structure and the \
     discrete levels (their matrices have d times the rows of a scalar problem and the \
     certified sweep needs hundreds of their eigen-decompositions: about 3 s at d = 8, 20 s \
     at d = 12)"
)]
pub struct DimensionError {
    /// The dimension of the potential.
    pub d: usize,
    /// The limit [`crate::limits::MAX_POTENTIAL_DIM`].
    pub limit: usize,
}

/// Check the dimension of a potential against [`crate::limits::MAX_POTENTIAL_DIM`].
pub fn check_dimension(u: &dyn Potential) -> Result<(), DimensionError> {
    let (d, limit) = (u.dim(), crate::limits::MAX_POTENTIAL_DIM);
    if d > limit {
        Err(DimensionError { d, limit })
    } else {
        Ok(())
    }
}

/// Check that a potential repeats with its declared period: U is evaluated at 16 points x
/// of one period and at x + T; a difference beyond rounding (1e-10 of max(1, max|U_ij|)) is
/// an error naming the entry and the size of the mismatch. A potential without a period
/// passes.
pub fn check_period(u: &dyn Potential) -> Result<(), PeriodError> {
    let Some(t) = u.period() else {
        return Ok(());
    };
    if !(t.is_finite() && t > 0.0) {
        return Ok(());
    }
    let d = u.dim();
    let (mut a, mut b) = (CMat::zeros(d, d), CMat::zeros(d, d));
    let mut scale = 0.0f64;
    let mut worst: Option<(usize, usize, f64, f64)> = None;
    for k in 0..16 {
        // an irrational offset keeps the points off special positions
        let x = t * (k as f64 + 0.381_966_011_250_105) / 16.0;
        u.eval_into(x, &mut a);
        u.eval_into(x + t, &mut b);
        for i in 0..d {
            for j in 0..d {
                scale = scale.max(a[(i, j)].norm());
                let m = (a[(i, j)] - b[(i, j)]).norm();
                if worst.is_none_or(|w| m > w.3 || (m.is_nan() && !w.3.is_nan())) {
                    worst = Some((i, j, x, m));
                }
            }
        }
    }
    match worst {
        Some((i, j, x, m)) if m.is_finite() && m > 1e-10 * scale.max(1.0) => Err(PeriodError {
            period: t,
            row: i + 1,
            col: j + 1,
            x,
            mismatch: m,
            scale,
        }),
        _ => Ok(()),
    }
}

fn reflection(chi: f64) -> [[f64; 2]; 2] {
    let (s, c) = chi.sin_cos();
    [[c, s], [s, -c]]
}

/// The pseudo-Mathieu potential (A): `U = A [[cos 2x, sin 2x], [sin 2x, −cos 2x]]`, π-periodic,
/// real symmetric (Example 2, case α = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PseudoMathieu {
    /// The amplitude A.
    pub a: f64,
}

impl PseudoMathieu {
    /// The monodromy over one period π in closed form (proof of the pseudo-Mathieu
    /// proposition): with φ = R(x)ψ, R = [[cos x, sin x], [−sin x, cos x]], the equation
    /// becomes (mat), `φ'' = −2Ωφ' + (AJ − (λ − 1))φ`, with constant coefficients, so
    /// `Φ = (φ, φ')` is `e^{xK}Φ(0)`; with ψ = Rᵀφ and ψ' = (Rᵀ)'φ + Rᵀφ',
    /// `M(λ) = G(π) e^{πK} G(0)⁻¹`. An independent check of the numerical monodromy.
    pub fn monodromy_closed_form(&self, lambda: f64) -> CMat {
        let c = |v: f64| Complex64::new(v, 0.0);
        let mut k = CMat::zeros(4, 4);
        k[(0, 2)] = c(1.0);
        k[(1, 3)] = c(1.0);
        // AJ − (λ − 1) with J = diag(1, −1); −2Ω with Ω = [[0, −1], [1, 0]]
        k[(2, 0)] = c(self.a - (lambda - 1.0));
        k[(3, 1)] = c(-self.a - (lambda - 1.0));
        k[(2, 3)] = c(2.0);
        k[(3, 2)] = c(-2.0);
        let g = |x: f64| {
            let (s, co) = x.sin_cos();
            let rt = [[co, -s], [s, co]];
            let drt = [[-s, -co], [co, -s]];
            let mut g = CMat::zeros(4, 4);
            for i in 0..2 {
                for j in 0..2 {
                    g[(i, j)] = c(rt[i][j]);
                    g[(2 + i, j)] = c(drt[i][j]);
                    g[(2 + i, 2 + j)] = c(rt[i][j]);
                }
            }
            g
        };
        let pi = std::f64::consts::PI;
        // G(0) = [[I, 0], [D, I]] with D = (Rᵀ)'(0) is unit block triangular: its inverse
        // is [[I, 0], [−D, I]]
        let mut g0_inv = g(0.0);
        for i in 0..2 {
            for j in 0..2 {
                g0_inv[(2 + i, j)] = -g0_inv[(2 + i, j)];
            }
        }
        g(pi) * crate::ode::magnus::expm(&(k * c(pi))) * g0_inv
    }
}

impl Potential for PseudoMathieu {
    fn dim(&self) -> usize {
        2
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        let r = reflection(2.0 * x);
        for i in 0..2 {
            for j in 0..2 {
                out[(i, j)] = Complex64::new(self.a * r[i][j], 0.0);
            }
        }
    }
    fn period(&self) -> Option<f64> {
        Some(std::f64::consts::PI)
    }
    fn is_real(&self) -> bool {
        true
    }
    fn is_symmetric(&self) -> bool {
        true
    }
}

/// The exotic matrix harmonic oscillator (pot2) of Example 2, α ≠ 0:
/// `U = (α²x² + k² − α) I + (2αkx / cos ω₀) R(χ)`, `R(χ) = [[cos χ, sin χ], [sin χ, −cos χ]]`,
/// `χ = γx² + ω₁ − ω₀`, `γ = α tan ω₀`. Real symmetric and confining; its spectrum is
/// `{2nα : n ≥ 0}`, each level double (disc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExoticOscillator {
    /// α > 0.
    pub alpha: f64,
    /// k.
    pub k: f64,
    /// ω₀ (|ω₀| < π/2), which fixes γ = α tan ω₀.
    pub omega0: f64,
    /// ω₁.
    pub omega1: f64,
}

impl ExoticOscillator {
    /// γ = α tan ω₀ of (pot2).
    pub fn gamma(&self) -> f64 {
        self.alpha * self.omega0.tan()
    }
}

impl Potential for ExoticOscillator {
    fn dim(&self) -> usize {
        2
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        let (a, k) = (self.alpha, self.k);
        let chi = self.gamma() * x * x + self.omega1 - self.omega0;
        let r = reflection(chi);
        let s = 2.0 * a * k * x / self.omega0.cos();
        let diag = a * a * x * x + k * k - a;
        for i in 0..2 {
            for j in 0..2 {
                let id = if i == j { diag } else { 0.0 };
                out[(i, j)] = Complex64::new(id + s * r[i][j], 0.0);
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

/// A potential given by samples on a uniform grid, `U(x_start + k·step)`, evaluated by local
/// Lagrange interpolation on 8 points (error O(step⁸) for smooth U). With a period T the table
/// holds one period (`T = n·step`) and is extended periodically; otherwise it covers
/// `[x_start, x_start + (n − 1)·step]` and is not finite outside (so that callers that sample
/// beyond the table, e.g. the confinement check of the discrete solver, refuse it clearly).
/// Used for potentials that have no closed form, such as Darboux transforms (u1) written by
/// `dressing darboux`.
#[derive(Debug, Clone, PartialEq)]
pub struct Tabulated {
    d: usize,
    x_start: f64,
    step: f64,
    period: Option<f64>,
    samples: Vec<CMat>,
    real: bool,
    symmetric: bool,
}

/// Errors of a tabulated potential.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TableError {
    /// Too few samples.
    #[error("a table needs at least 8 samples, found {0}")]
    TooShort(usize),
    /// The step is not positive or not finite.
    #[error("the step {0:e} must be a positive finite number")]
    Step(f64),
    /// Samples of different sizes.
    #[error("sample {0} has size {1}×{2}, but the first is {3}×{3}")]
    Shape(usize, usize, usize, usize),
    /// A non-finite sample.
    #[error("sample {0} has an entry that is not finite")]
    NonFinite(usize),
    /// The period n·step of a periodic table is outside [`period_in_range`].
    #[error(transparent)]
    Period(#[from] PeriodRangeError),
    /// A periodic table whose end does not join its start smoothly.
    #[error(
        "the table does not close up over its period {period:e}: extrapolated across the end, \
         entry U[{row}][{col}] misses the first sample by {mismatch:.3e}, while the same \
         extrapolation inside the table is good to {interior:.3e}; a periodic table holds \
         exactly one period (the sample at x_start + period is not repeated)"
    )]
    DoesNotClose {
        /// The period n·step.
        period: f64,
        /// Row of the entry (1-based).
        row: usize,
        /// Column of the entry (1-based).
        col: usize,
        /// The mismatch across the end.
        mismatch: f64,
        /// The largest error of the same extrapolation between interior samples.
        interior: f64,
    },
}

impl Tabulated {
    /// Build from samples at `x_start + k·step`; with `periodic` the period is `n·step`.
    pub fn new(
        x_start: f64,
        step: f64,
        periodic: bool,
        samples: Vec<CMat>,
    ) -> Result<Self, TableError> {
        if samples.len() < 8 {
            return Err(TableError::TooShort(samples.len()));
        }
        if !(step.is_finite() && step > 0.0 && x_start.is_finite()) {
            return Err(TableError::Step(step));
        }
        let d = samples[0].nrows();
        for (k, m) in samples.iter().enumerate() {
            if m.nrows() != d || m.ncols() != d {
                return Err(TableError::Shape(k, m.nrows(), m.ncols(), d));
            }
            if m.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
                return Err(TableError::NonFinite(k));
            }
        }
        let real = samples.iter().all(|m| m.iter().all(|z| z.im == 0.0));
        let symmetric = samples
            .iter()
            .all(|m| (m - m.transpose()).norm() <= 1e-14 * m.norm());
        let period = periodic.then_some(step * samples.len() as f64);
        if let Some(p) = period {
            check_period_range(p)?;
            check_closing(&samples, p)?;
        }
        Ok(Tabulated {
            d,
            x_start,
            step,
            period,
            samples,
            real,
            symmetric,
        })
    }

    /// The samples.
    pub fn samples(&self) -> &[CMat] {
        &self.samples
    }
}

/// Degree-7 extrapolation of 8 consecutive samples to the next one (weights of the Lagrange
/// polynomial through nodes 0..7 at 8: (−1)^{j+1} C(8, j)).
fn extrapolate(w: &[&CMat]) -> CMat {
    const WEIGHTS: [f64; 8] = [-1.0, 8.0, -28.0, 56.0, -70.0, 56.0, -28.0, 8.0];
    let mut out = CMat::zeros(w[0].nrows(), w[0].ncols());
    for (s, c) in w.iter().zip(WEIGHTS) {
        out += *s * Complex64::new(c, 0.0);
    }
    out
}

/// A periodic table must join its start smoothly: the sample after the last one, predicted
/// by degree-7 extrapolation from the last eight, must match the first sample about as well
/// as the same prediction matches interior samples (and the same backwards).
fn check_closing(samples: &[CMat], period: f64) -> Result<(), TableError> {
    let n = samples.len();
    let d = samples[0].nrows();
    let at = |k: i64| &samples[k.rem_euclid(n as i64) as usize];
    let scale = samples
        .iter()
        .flat_map(|m| m.iter().map(|z| z.norm()))
        .fold(0.0f64, f64::max)
        .max(1.0);
    // interior error of the forward prediction
    let mut interior = 0.0f64;
    for k in 0..n.saturating_sub(8) {
        let w: Vec<&CMat> = (0..8).map(|j| &samples[k + j]).collect();
        interior = interior.max(
            (extrapolate(&w) - &samples[k + 8])
                .iter()
                .fold(0.0f64, |m, z| m.max(z.norm())),
        );
    }
    let mut worst = (0, 0, 0.0f64);
    for start in [n as i64 - 8, n as i64 - 7] {
        // predict sample `start + 8` (0, then 1) across the end
        let w: Vec<&CMat> = (0..8).map(|j| at(start + j)).collect();
        let diff = extrapolate(&w) - at(start + 8);
        for i in 0..d {
            for j in 0..d {
                if diff[(i, j)].norm() > worst.2 {
                    worst = (i, j, diff[(i, j)].norm());
                }
            }
        }
    }
    if worst.2 > 10.0 * interior + 1e-10 * scale {
        return Err(TableError::DoesNotClose {
            period,
            row: worst.0 + 1,
            col: worst.1 + 1,
            mismatch: worst.2,
            interior,
        });
    }
    Ok(())
}

impl Potential for Tabulated {
    fn dim(&self) -> usize {
        self.d
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        let n = self.samples.len();
        let t = (x - self.x_start) / self.step;
        let (base, t_local) = match self.period {
            Some(_) => {
                let tw = t.rem_euclid(n as f64);
                let b = tw.floor() as i64 - 3;
                (b, tw - b as f64)
            }
            None => {
                if !(t >= -1e-9 && t <= (n - 1) as f64 + 1e-9) {
                    out.fill(Complex64::new(f64::NAN, f64::NAN));
                    return;
                }
                let b = (t.floor() as i64 - 3).clamp(0, n as i64 - 8);
                (b, t - b as f64)
            }
        };
        out.fill(Complex64::new(0.0, 0.0));
        for j in 0..8i64 {
            // Lagrange weight of node j at t_local (nodes 0..7)
            let mut w = 1.0;
            for m in 0..8i64 {
                if m != j {
                    w *= (t_local - m as f64) / (j - m) as f64;
                }
            }
            let idx = (base + j).rem_euclid(n as i64) as usize;
            *out += &self.samples[idx] * Complex64::new(w, 0.0);
        }
    }
    fn period(&self) -> Option<f64> {
        self.period
    }
    fn is_real(&self) -> bool {
        self.real
    }
    fn is_symmetric(&self) -> bool {
        self.symmetric
    }
}

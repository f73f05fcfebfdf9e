//! The matrix KdV hierarchy of section 8 ("Matrix KdV hierarchy and Novikov equation"): its
//! flows (vt), the commutator and nonlocal flows, their isospectrality, and the Novikov
//! equations (Nov) of the closed chains.
//!
//! - [`symbolic`]: the recursion operator R and the flows (vt), exactly, as noncommutative
//!   differential polynomials.
//! - [`field`]: periodic d×d fields on a uniform grid, by their Fourier coefficients.
//! - [`flow`]: the flows as `y_t = 𝓛y + 𝓝(y)` with a diagonal stiff part.
//! - [`etdrk4`]: the time stepper (ETDRK4 with contour-integral φ-functions).
//! - [`mod@evolve`]: a run from a problem, with its spectral and conserved checks.
//! - [`novikov`]: the commutator `[A, L_n]` of (Nov) along the period-N chain (perN).
//!
//! The flows keep the spectrum of `L = −D² + U`: [`conserved`] gives the trace integrals,
//! [`periodic_eigenvalues`] and [`floquet_invariants`] the spectral data that a run should
//! keep fixed.

pub mod etdrk4;
pub mod evolve;
pub mod field;
pub mod flow;
mod kernels;
pub mod novikov;
pub mod symbolic;

pub use etdrk4::{KdvOptions, KdvRun, KdvSolver, Snapshot};
pub use evolve::{choose_grid, evolve, evolve_from, flow_by_name, KdvReport, SpectralCheck};
pub use field::{FieldKind, Grid, PeriodicField, TrigPotential};
pub use flow::Flow;

use crate::linalg::CMat;
use crate::spectral::hill::Boundary;
use num_complex::Complex64;

/// Errors of the KdV flows.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KdvError {
    /// A grid size outside the range the solver takes.
    #[error(
        "the grid needs an even number of points from 16 to {max}, not {0}",
        max = crate::limits::MAX_KDV_POINTS
    )]
    Points(usize),
    /// A period outside the range of the spectral methods.
    #[error("{}", crate::spectral::potential::PeriodRangeError(*.0))]
    Period(f64),
    /// A dimension outside 1..=[`crate::limits::MAX_KDV_DIM`].
    #[error(
        "the matrices are {0}×{0}; the KdV solver takes 1×1 to {max}×{max}",
        max = crate::limits::MAX_KDV_DIM
    )]
    Dimension(usize),
    /// An initial value that is not finite.
    #[error("the initial field is not finite at x = {x} (entry [{row}][{col}])")]
    NonFinite {
        /// Where.
        x: f64,
        /// Row (1-based).
        row: usize,
        /// Column (1-based).
        col: usize,
    },
    /// A Fourier coefficient that is not finite (its index in the coefficient array).
    #[error("the Fourier coefficient at index {0} of the field is not finite")]
    NonFiniteCoefficient(usize),
    /// A constant matrix of a flow with non-finite entries.
    #[error("the matrix {0} of the flow has entries that are not finite")]
    NonFiniteInput(&'static str),
    /// A matrix of the wrong shape.
    #[error("{what} must be {d}×{d} like the field, but is {rows}×{cols}")]
    Shape {
        /// Which matrix.
        what: &'static str,
        /// The field's dimension.
        d: usize,
        /// Rows given.
        rows: usize,
        /// Columns given.
        cols: usize,
    },
    /// A coefficient array of the wrong length.
    #[error("the coefficient array has {got} entries where d²n = {expected} are needed")]
    Length {
        /// d²n.
        expected: usize,
        /// Given.
        got: usize,
    },
    /// A flow order outside the range.
    #[error(
        "the flow t{0} is not available: the local flows are t1 to t{max} (t0 moves V by a \
         constant and leaves U fixed)",
        max = crate::limits::MAX_KDV_FLOW
    )]
    FlowOrder(usize),
    /// A complex field given to a solver built for real ones.
    #[error(
        "the solver was built for real fields (it steps pairs of real entries as one complex \
         function) and this field is complex: build the solver from a complex field"
    )]
    ComplexField,
    /// The nonlocal flow needs V, not only U.
    #[error(
        "the nonlocal flow V_t = {{V_x, C}} − [V, [V, C]] + [W, C] depends on V itself, not only on \
         U = 2V_x: give V (and its integration constant) instead of U"
    )]
    NeedsV,
    /// The nonlocal flow would leave the periodic functions.
    #[error(
        "the nonlocal flow leaves the periodic functions: W = ∫[V, V_x] grows by a period mean \
         whose commutator with C has size {drift:.3e} (the terms are of size {size:.3e}); it \
         stays periodic only while the mean of [V, V_x] commutes with C"
    )]
    LeavesPeriodicClass {
        /// ‖[⟨[V, V_x]⟩, C]‖.
        drift: f64,
        /// max|[V, V_x]|·‖C‖.
        size: f64,
    },
    /// The field is not resolved by the grid.
    #[error(
        "the grid of {points} points does not resolve the field at t = {t}: its Fourier \
         coefficients above a quarter of the grid reach {tail:.3e} of the largest; use more \
         points (at least {twice})",
        twice = 2 * .points
    )]
    Unresolved {
        /// When.
        t: f64,
        /// The relative tail.
        tail: f64,
        /// Points per period.
        points: usize,
    },
    /// The solution blew up (non-finite values, growth by 10¹², or a step size below 10⁻¹⁴ of
    /// the time span).
    #[error(
        "the solution blows up: its size grew beyond 10^12 times the initial one, or the step \
         size control could not keep the local error below the tolerance"
    )]
    BlowUp,
    /// The step limit was reached.
    #[error(
        "the run reached the limit of {limit} steps at t = {t}; raise the limit or shorten the run"
    )]
    MaxSteps {
        /// The limit.
        limit: usize,
        /// Where the run stopped.
        t: f64,
    },
    /// Invalid output times.
    #[error("the output times must be finite, positive and increasing")]
    Times,
    /// A step size that is not a positive finite number.
    #[error("the time step {0} is not a positive finite number")]
    Step(f64),
    /// The potential has no period.
    #[error("the KdV flows act on periodic potentials: give `period`")]
    NotPeriodic,
    /// The commutator and nonlocal flows need C.
    #[error("the commutator and nonlocal flows need the matrix C: give `C` in the [kdv] table")]
    NeedsC,
    /// An unknown flow name.
    #[error("unknown flow \"{0}\": the flows are t1, t2, t3 (up to t4), commutator and nonlocal")]
    FlowName(String),
    /// A tolerance that is not a positive finite number.
    #[error("the tolerance {0} is not a positive finite number")]
    Tolerance(f64),
    /// The symbolic recursion failed.
    #[error(transparent)]
    Symbolic(#[from] symbolic::SymbolicError),
    /// A spectral check failed.
    #[error("the spectral check failed: {0}")]
    Spectral(String),
    /// The chain of (Nov) could not be set up.
    #[error(transparent)]
    Chain(#[from] crate::chain::ChainError),
}

/// The conserved trace integrals of the hierarchy (the first terms of the trace formulas of
/// `L = −D² + U`), with their names.
pub const CONSERVED_NAMES: [&str; 3] = ["tr ∫U", "tr ∫U²", "tr ∫(U³ + U_x²/2)"];

/// `tr ∫U dx`, `tr ∫U² dx` and `tr ∫(U³ + ½U_x²) dx` over one period, by the trapezoidal rule
/// on the grid (exact for the trigonometric polynomial while its content above a quarter of
/// the grid is below rounding, [`PeriodicField::tail`]). Kept by every flow of the hierarchy
/// (t₂: a total derivative by cyclicity of the trace).
pub fn conserved(field: &PeriodicField) -> [Complex64; 3] {
    let u = field.potential();
    let ux = u.derivative(1);
    let (us, uxs) = (u.samples(), ux.samples());
    let n = us.len();
    let t = u.grid().period();
    let mut acc = [Complex64::new(0.0, 0.0); 3];
    for (a, b) in us.iter().zip(&uxs) {
        let a2 = a * a;
        acc[0] += a.trace();
        acc[1] += a2.trace();
        acc[2] += (&a2 * a).trace() + 0.5 * (b * b).trace();
    }
    acc.map(|z| z * (t / n as f64))
}

/// The periodic and the antiperiodic eigenvalues of `L = −D² + U` up to `lambda_max`
/// (ascending, with multiplicity) by Hill's method converged in the Fourier modes, for a real
/// symmetric or Hermitian field.
pub fn periodic_eigenvalues(
    field: &PeriodicField,
    lambda_max: f64,
) -> Result<(Vec<f64>, Vec<f64>), KdvError> {
    let u = field.trig_potential();
    let per = crate::spectral::hill::eigenvalues(&u, Boundary::Periodic, lambda_max)
        .map_err(|e| KdvError::Spectral(e.to_string()))?;
    let anti = crate::spectral::hill::eigenvalues(&u, Boundary::Antiperiodic, lambda_max)
        .map_err(|e| KdvError::Spectral(e.to_string()))?;
    Ok((per, anti))
}

/// The coefficients of the characteristic polynomial of the monodromy M(λ) of
/// `ψ'' = (U − λ)ψ` at each λ (similarity invariants of M: the Floquet multipliers with their
/// multiplicities), from a Magnus-6 monodromy converged to 1e-13, for any complex field.
pub fn floquet_invariants(
    field: &PeriodicField,
    lambdas: &[f64],
) -> Result<Vec<Vec<Complex64>>, KdvError> {
    let u = field.trig_potential();
    let (mono, _) = crate::spectral::floquet::Monodromy::converged(
        &u,
        crate::ode::magnus::MagnusOrder::Six,
        lambdas,
        1e-13,
    )
    .map_err(|e| KdvError::Spectral(e.to_string()))?;
    Ok(lambdas
        .iter()
        .map(|&l| characteristic(&mono.matrix(Complex64::new(l, 0.0))))
        .collect())
}

/// The coefficients c_1..c_n of `det(zI − M) = z^n + c_1 z^{n−1} + … + c_n` by the
/// Faddeev–LeVerrier recursion (exact in exact arithmetic; n = 2d is small).
fn characteristic(m: &CMat) -> Vec<Complex64> {
    let n = m.nrows();
    let mut out = Vec::with_capacity(n);
    let mut mk = CMat::identity(n, n);
    let mut c = Complex64::new(0.0, 0.0);
    for k in 1..=n {
        mk = m * (&mk + CMat::identity(n, n) * c);
        c = -mk.trace() / k as f64;
        out.push(c);
    }
    out
}

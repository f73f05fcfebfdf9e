//! Our own ODE integrators.
//!
//! - [`dop853`]: the explicit Runge–Kutta pair DOP853 of Dormand & Prince (order 8 with an
//!   embedded 5th/3rd-order error estimate), adaptive step size control, Hairer's
//!   7th-order dense output and event location on that interpolant.
//! - [`rk4`]: the classical fixed-step Runge–Kutta method of order 4 (a cheap reference).
//! - [`magnus`]: Magnus integrators of order 4 and 6 for linear systems `Ψ' = A(x) Ψ`,
//!   which keep `Ψ` in the Lie group of `A` (e.g. symplectic for Hamiltonian `A`).
//!
//! All integrators share the [`OdeSystem`] trait, the [`Outcome`] of a run and the typed
//! [`OdeError`]s: bad input never panics, it is reported.

pub mod dop853;
pub mod magnus;
pub mod rk4;

pub use dop853::{DenseSolution, DenseStep, Dop853, Dop853Options, OwnedDenseStep};

/// Default for the blow-up limit on the max-norm of the state (see [`OdeError::BlowUp`]).
pub const DEFAULT_BLOWUP_NORM: f64 = 1e14;

/// A first-order system `y' = f(x, y)` on `R^n` (complex systems pack their real and
/// imaginary parts into the real state vector).
pub trait OdeSystem {
    /// The dimension `n` of the state vector.
    fn dim(&self) -> usize;
    /// Writes `f(x, y)` into `dy`; both slices have length [`OdeSystem::dim`].
    ///
    /// # Panics
    /// The systems of the library may panic on slices of another length. The solvers
    /// ([`Dop853`], [`rk4::rk4`], the splittings and [`crate::trajectory::run`]) check the
    /// length of the initial state before the first call ([`OdeError::InvalidOption`]), so
    /// only a direct call can pass other lengths.
    fn rhs(&mut self, x: f64, y: &[f64], dy: &mut [f64]);
}

impl<S: OdeSystem + ?Sized> OdeSystem for &mut S {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn rhs(&mut self, x: f64, y: &[f64], dy: &mut [f64]) {
        (**self).rhs(x, y, dy)
    }
}

/// An [`OdeSystem`] made of a dimension and a closure `f(x, y, dy)`; see [`from_fn`].
#[derive(Debug, Clone)]
pub struct FnSystem<F> {
    /// The dimension of the state vector.
    pub dim: usize,
    /// The right-hand side: writes `f(x, y)` into its third argument.
    pub f: F,
}

impl<F: FnMut(f64, &[f64], &mut [f64])> OdeSystem for FnSystem<F> {
    fn dim(&self) -> usize {
        self.dim
    }
    fn rhs(&mut self, x: f64, y: &[f64], dy: &mut [f64]) {
        (self.f)(x, y, dy)
    }
}

/// Wraps a closure `f(x, y, dy)` as an [`OdeSystem`] of dimension `dim`.
pub fn from_fn<F: FnMut(f64, &[f64], &mut [f64])>(dim: usize, f: F) -> FnSystem<F> {
    FnSystem { dim, f }
}

/// What an observer tells the integrator after each accepted step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Go on integrating.
    Continue,
    /// End the run now, normally, with [`StopReason::Observer`].
    Stop,
}

/// Why an integration failed. Every variant carries the `x` where the run stopped; all
/// accepted steps up to there have already been passed to the observer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OdeError {
    /// The adaptive step size fell below about `10 ε |x|` (or a fixed step `h` was so small
    /// that `x + h == x`).
    #[error(
        "the step size underflowed at x = {x} (h = {h:e}): the solution probably has a \
         singularity there"
    )]
    StepSizeUnderflow {
        /// Where the integration stopped.
        x: f64,
        /// The step size that was too small.
        h: f64,
    },
    /// The right-hand side or the state became non-finite (NaN or infinite) near `x`.
    #[error(
        "the right-hand side or the solution became non-finite near x = {x}: the solution \
         probably blows up there"
    )]
    NonFinite {
        /// The last `x` where everything was finite.
        x: f64,
    },
    /// The max-norm of the state exceeded the blow-up limit.
    #[error(
        "the solution's max-norm {norm:e} exceeded the blow-up limit {limit:e} at x = {x}: \
         the solution probably blows up near there"
    )]
    BlowUp {
        /// Where the limit was exceeded.
        x: f64,
        /// The max-norm of the state there.
        norm: f64,
        /// The limit (`blowup_norm`).
        limit: f64,
    },
    /// The maximal number of steps (accepted and rejected) was used up.
    #[error("the integration stopped at x = {x} after the maximum number of {max_steps} steps")]
    TooManySteps {
        /// Where the integration stopped.
        x: f64,
        /// The step limit that was reached.
        max_steps: usize,
    },
    /// An option or an argument is invalid (the message says which and why).
    #[error("invalid input: {0}")]
    InvalidOption(String),
    /// A first integral of the sampled solution is no longer a finite number (the state grew
    /// until a power of it in the invariant overflowed); the point is not recorded.
    #[error(
        "the invariant {name} overflowed double precision at x = {x} (the state grew too \
         large for it); the run stops before that point"
    )]
    InvariantOverflow {
        /// Where it happened.
        x: f64,
        /// The invariant.
        name: String,
    },
}

/// Work counters of one run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Number of evaluations of the right-hand side.
    pub n_rhs: usize,
    /// Number of accepted steps.
    pub n_accepted: usize,
    /// Number of rejected steps (error too large, or a non-finite trial step).
    pub n_rejected: usize,
}

/// Why an integration ended normally.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// `x_end` was reached.
    Reached,
    /// The terminal event with this index (into the `events` slice) fired.
    Event(usize),
    /// The observer returned [`Control::Stop`].
    Observer,
}

/// One located root of an event function.
#[derive(Debug, Clone, PartialEq)]
pub struct EventHit {
    /// Index of the event in the `events` slice given to the integrator.
    pub index: usize,
    /// Where `g` vanishes.
    pub x: f64,
    /// The state there (from the dense-output interpolant).
    pub y: Vec<f64>,
}

/// The result of a successful run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Where the run ended (`x_end`, a terminal event, or the end of the step where the
    /// observer stopped it).
    pub x: f64,
    /// The state at `x`.
    pub y: Vec<f64>,
    /// Work counters.
    pub stats: Stats,
    /// Why the run ended.
    pub reason: StopReason,
    /// All event roots found, in integration order (a terminal one, if any, is last).
    pub events: Vec<EventHit>,
}

/// Which zero crossings of an event function count, seen in the direction of integration
/// (for a forward run: as `x` increases).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// `g` goes from negative to non-negative.
    Rising,
    /// `g` goes from positive to non-positive.
    Falling,
    /// Either.
    Both,
}

/// Event function `g(x, y)`; a sign change of `g` between the ends of an accepted step is
/// located on the dense-output interpolant to about `1e-14` relative in `x` (the accuracy
/// of the root is then limited by that of the interpolant, i.e. by the tolerances).
#[allow(clippy::type_complexity)]
pub struct Event<'a> {
    /// The event function.
    pub g: Box<dyn FnMut(f64, &[f64]) -> f64 + 'a>,
    /// Which crossings count.
    pub direction: Direction,
    /// Whether the run stops at the first counted root.
    pub terminal: bool,
}

impl<'a> Event<'a> {
    /// Builds an event from a closure.
    pub fn new(
        g: impl FnMut(f64, &[f64]) -> f64 + 'a,
        direction: Direction,
        terminal: bool,
    ) -> Self {
        Event {
            g: Box::new(g),
            direction,
            terminal,
        }
    }
}

impl std::fmt::Debug for Event<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Event")
            .field("direction", &self.direction)
            .field("terminal", &self.terminal)
            .finish_non_exhaustive()
    }
}

/// Max-norm of a slice (NaN if an entry is NaN).
pub(crate) fn max_norm(y: &[f64]) -> f64 {
    let mut m = 0.0_f64;
    for &v in y {
        let a = v.abs();
        if a.is_nan() {
            return f64::NAN;
        }
        if a > m {
            m = a;
        }
    }
    m
}

/// Whether all entries are finite.
pub(crate) fn all_finite(y: &[f64]) -> bool {
    y.iter().all(|v| v.is_finite())
}

/// Checks shared by all integrators: finite interval ends and initial data of the right
/// length, finite and within the blow-up limit.
pub(crate) fn check_common(
    dim: usize,
    x0: f64,
    y0: &[f64],
    x_end: f64,
    blowup_norm: f64,
) -> Result<(), OdeError> {
    if dim == 0 {
        return Err(OdeError::InvalidOption(
            "the system has dimension 0".to_string(),
        ));
    }
    if !x0.is_finite() {
        return Err(OdeError::InvalidOption(format!("x0 = {x0} is not finite")));
    }
    if !x_end.is_finite() {
        return Err(OdeError::InvalidOption(format!(
            "x_end = {x_end} is not finite"
        )));
    }
    if y0.len() != dim {
        return Err(OdeError::InvalidOption(format!(
            "y0 has length {} but the system has dimension {dim}",
            y0.len()
        )));
    }
    if !all_finite(y0) {
        return Err(OdeError::InvalidOption(
            "y0 contains a non-finite value".to_string(),
        ));
    }
    if blowup_norm.is_nan() || blowup_norm <= 0.0 {
        return Err(OdeError::InvalidOption(format!(
            "blowup_norm = {blowup_norm} must be positive"
        )));
    }
    let norm = max_norm(y0);
    if norm > blowup_norm {
        return Err(OdeError::BlowUp {
            x: x0,
            norm,
            limit: blowup_norm,
        });
    }
    Ok(())
}

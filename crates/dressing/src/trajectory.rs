//! Sampled solutions: run an integrator over an interval, record the state at evenly spaced
//! output points, and follow the first integrals of [`crate::lax`] along the way.
//!
//! This is the *solution → analysis* stage shared by every system: a [`Dynamics`] is an
//! [`OdeSystem`] that can name its coordinates and evaluate its invariants. [`run`] never
//! throws away what was computed: if the integrator stops early (a pole of an α ≠ 0 solution,
//! a step-size underflow) the [`Trajectory`] keeps every output point reached, the last
//! accepted state, and the reason in [`Trajectory::stop`].

use crate::chain::{Chain, ChainState, PeriodicChain};
use crate::lax::{self, Invariant, CURVE_MAX_DIM};
use crate::ode::{rk4::rk4, Control, DenseStep, Dop853, Dop853Options, OdeError, OdeSystem};
use crate::satellite::Satellite;
use crate::top::Top;
use num_complex::Complex64;

/// A system that can be sampled by [`run`]: names of the packed coordinates and invariants.
pub trait Dynamics: OdeSystem {
    /// Names of the packed coordinates, in order.
    fn coordinate_names(&self) -> Vec<String>;
    /// The first integrals at (x, y) (see [`crate::lax`] for which hold).
    fn invariants(&self, x: f64, y: &[f64]) -> Vec<Invariant>;
    /// A short name of the system ("chain", "top", …).
    fn kind(&self) -> &'static str;
}

/// The integration method of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Adaptive DOP853 with relative and absolute tolerances.
    Dop853 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
    /// Classical RK4 with a fixed step (shortened so that it divides the interval).
    Rk4 {
        /// The step length.
        step: f64,
    },
    /// The Lie–Poisson splitting of the top (Bog2) of [`crate::splitting::TopSplitting`]
    /// (order 2, 4, 6 or 8), fixed step; run with [`run_stepper`].
    Splitting {
        /// Order of the composition.
        order: usize,
        /// The step length.
        step: f64,
    },
    /// The isospectral method of the chain (fbtop) with α = 0 of
    /// [`crate::splitting::ChainIsospectral`] (order 4 or 8), fixed step; run with
    /// [`run_stepper`].
    Isospectral {
        /// Order of the method.
        order: usize,
        /// The step length.
        step: f64,
    },
}

impl Method {
    /// The fixed step of a fixed-step method.
    pub fn fixed_step(&self) -> Option<f64> {
        match *self {
            Method::Dop853 { .. } => None,
            Method::Rk4 { step }
            | Method::Splitting { step, .. }
            | Method::Isospectral { step, .. } => Some(step),
        }
    }
}

/// What to integrate: the interval, the method and the output spacing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSpec {
    /// Start of the interval.
    pub x_start: f64,
    /// End of the interval (may be below `x_start`: integration backwards).
    pub x_end: f64,
    /// The integrator.
    pub method: Method,
    /// Spacing of the output points (positive).
    pub output_step: f64,
    /// The largest number of steps (DOP853: accepted and rejected; the fixed-step methods
    /// are refused up front when they would need more); [`crate::limits::default_max_steps`]
    /// gives a default that ends in seconds.
    pub max_steps: usize,
}

/// Problems with a [`RunSpec`] found before integrating.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RunSpecError {
    /// A number is not finite.
    #[error("{0} is not a finite number")]
    NonFinite(&'static str),
    /// The interval is empty.
    #[error("the interval is empty: x_start = x_end = {0}")]
    EmptyInterval(f64),
    /// A tolerance is out of range (rtol: at least 10 ε; atol: non-negative).
    #[error(
        "the tolerance {name} = {value:e} must be finite, with rtol ≥ 10 ε = 2.2e-15 (the \
         integrator cannot do better than rounding) and atol ≥ 0"
    )]
    Tolerance {
        /// Which tolerance.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The RK4 step is not positive or too small to advance x.
    #[error(
        "the step h = {step:e} underflows: it must be positive and large enough that x + h ≠ x \
         over the interval (|x| up to {x}), with at most {max} steps"
    )]
    StepUnderflow {
        /// The step.
        step: f64,
        /// Largest |x| of the interval.
        x: f64,
        /// Largest number of steps allowed.
        max: usize,
    },
    /// The output spacing is not positive or gives too many points.
    #[error("the output spacing {0:e} must be positive and give at most 10,000,000 points")]
    OutputStep(f64),
    /// The initial state has the wrong number of entries for the system.
    #[error("the initial state has {got} entries; the system's state has {expected}")]
    StateLength {
        /// The system's packed state size.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// The initial state has an entry that is not finite.
    #[error("entry {0} of the initial state is not a finite number")]
    StateNonFinite(usize),
    /// The step limit is zero.
    #[error("the largest number of steps max_steps must be at least 1")]
    MaxStepsZero,
    /// A fixed-step run needs more steps than the limit.
    #[error(
        "the step h = {step:e} needs {needed} steps over the interval, more than the limit \
         max_steps = {max} (a limit that keeps a run to seconds); take a larger step or raise \
         max_steps"
    )]
    TooManySteps {
        /// The step.
        step: f64,
        /// Steps needed.
        needed: usize,
        /// The limit.
        max: usize,
    },
    /// An invariant of the initial state is not a finite number.
    #[error(
        "the invariant {name} of the initial state is not a finite number in double \
         precision: the state is too large for it (a power of the state overflows); rescale \
         the state"
    )]
    InvariantOverflow {
        /// The invariant.
        name: String,
        /// Its value as computed (infinite or NaN; not in the message).
        value: String,
    },
}

/// Check that `spec` is valid and that `y0` is a state of `sys` a run can start from: of
/// the system's size, finite, with finite invariants (what [`run`] checks first).
pub fn check_state<D: Dynamics>(sys: &D, y0: &[f64], spec: &RunSpec) -> Result<(), RunSpecError> {
    check_run(sys, y0, spec)
}

/// Check that `y0` is a finite state of `sys` and that `spec` is valid.
fn check_run<D: Dynamics>(sys: &D, y0: &[f64], spec: &RunSpec) -> Result<(), RunSpecError> {
    spec.validate()?;
    let expected = OdeSystem::dim(sys);
    if y0.len() != expected {
        return Err(RunSpecError::StateLength {
            expected,
            got: y0.len(),
        });
    }
    if let Some(k) = y0.iter().position(|v| !v.is_finite()) {
        return Err(RunSpecError::StateNonFinite(k));
    }
    if let Some(i) = sys
        .invariants(spec.x_start, y0)
        .into_iter()
        .find(|i| !(i.value.re.is_finite() && i.value.im.is_finite()))
    {
        return Err(RunSpecError::InvariantOverflow {
            name: i.name,
            value: if i.value.im == 0.0 {
                format!("{}", i.value.re)
            } else {
                format!("{}", i.value)
            },
        });
    }
    Ok(())
}

/// The first invariant that is not a finite number, if any.
fn overflowed(inv: &[Invariant]) -> Option<&Invariant> {
    inv.iter()
        .find(|i| !(i.value.re.is_finite() && i.value.im.is_finite()))
}

/// Largest number of RK4 steps of one run.
pub const MAX_FIXED_STEPS: usize = 2_000_000_000;

impl RunSpec {
    /// Check the numbers of the spec.
    pub fn validate(&self) -> Result<(), RunSpecError> {
        if !self.x_start.is_finite() {
            return Err(RunSpecError::NonFinite("x_start"));
        }
        if !self.x_end.is_finite() {
            return Err(RunSpecError::NonFinite("x_end"));
        }
        if self.x_start == self.x_end {
            return Err(RunSpecError::EmptyInterval(self.x_start));
        }
        let len = (self.x_end - self.x_start).abs();
        match self.method {
            Method::Dop853 { rtol, atol } => {
                if !(rtol.is_finite() && rtol >= 10.0 * f64::EPSILON) {
                    return Err(RunSpecError::Tolerance {
                        name: "rtol",
                        value: rtol,
                    });
                }
                if !(atol.is_finite() && atol >= 0.0) {
                    return Err(RunSpecError::Tolerance {
                        name: "atol",
                        value: atol,
                    });
                }
            }
            Method::Rk4 { step }
            | Method::Splitting { step, .. }
            | Method::Isospectral { step, .. } => {
                let xmax = self.x_start.abs().max(self.x_end.abs());
                let bad = !(step.is_finite() && step > 0.0)
                    || xmax + step == xmax
                    || len / step > MAX_FIXED_STEPS as f64;
                if bad {
                    return Err(RunSpecError::StepUnderflow {
                        step,
                        x: xmax,
                        max: MAX_FIXED_STEPS,
                    });
                }
                let needed = ((len / step) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
                if needed > self.max_steps {
                    return Err(RunSpecError::TooManySteps {
                        step,
                        needed,
                        max: self.max_steps,
                    });
                }
            }
        }
        if self.max_steps == 0 {
            return Err(RunSpecError::MaxStepsZero);
        }
        let o = self.output_step;
        if !(o.is_finite() && o > 0.0) || len / o > 1e7 {
            return Err(RunSpecError::OutputStep(o));
        }
        Ok(())
    }

    /// The output points: `x_start + k·Δ` inside the interval, and `x_end` itself.
    pub fn output_points(&self) -> Vec<f64> {
        let len = (self.x_end - self.x_start).abs();
        let sign = (self.x_end - self.x_start).signum();
        let n = (len / self.output_step * (1.0 - 1e-12)).ceil() as usize;
        let mut xs: Vec<f64> = (0..n)
            .map(|k| self.x_start + sign * k as f64 * self.output_step)
            .collect();
        xs.push(self.x_end);
        xs
    }
}

/// Work counters of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunStats {
    /// Accepted steps.
    pub steps: usize,
    /// Right-hand-side evaluations (DOP853: from the integrator; RK4: 4 per step).
    pub rhs_evals: usize,
    /// Rejected steps (DOP853).
    pub rejected: usize,
}

/// A sampled solution with its invariants.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Names of the packed coordinates.
    pub coordinate_names: Vec<String>,
    /// The invariants at the start (names, values and scales).
    pub initial: Vec<Invariant>,
    /// Output abscissae.
    pub xs: Vec<f64>,
    /// States at the output points.
    pub states: Vec<Vec<f64>>,
    /// Invariant values at the output points.
    pub invariants: Vec<Vec<Complex64>>,
    /// Largest relative change of each invariant over the output points.
    pub max_drift_each: Vec<f64>,
    /// Largest change of each invariant relative to the size of the terms forming it at the
    /// point, `|I(x) − I(x₀)| / max(|I(x₀)|, scale(x₀), scale(x))`: what an integrator's
    /// error is judged by where the state grows (near a pole the terms of det B are large
    /// and its value loses digits by cancellation, however accurate the state).
    pub max_drift_vs_terms_each: Vec<f64>,
    /// The last accepted x and state (equal to the last output point unless stopped).
    pub x_reached: f64,
    /// Why the run stopped early, if it did.
    pub stop: Option<OdeError>,
    /// Work counters.
    pub stats: RunStats,
}

impl Trajectory {
    /// An empty trajectory of `sys` starting at (x0, y0), with the initial invariants.
    fn start<D: Dynamics>(sys: &D, x0: f64, y0: &[f64]) -> Self {
        let initial = sys.invariants(x0, y0);
        let n_inv = initial.len();
        Trajectory {
            coordinate_names: sys.coordinate_names(),
            initial,
            xs: Vec::new(),
            states: Vec::new(),
            invariants: Vec::new(),
            max_drift_each: vec![0.0; n_inv],
            max_drift_vs_terms_each: vec![0.0; n_inv],
            x_reached: x0,
            stop: None,
            stats: RunStats::default(),
        }
    }

    /// Update the largest drifts with the invariants at one point (a NaN drift is kept, so
    /// that a non-finite state shows).
    fn track_drift(&mut self, inv: &[Invariant]) {
        for (k, (i0, v)) in self.initial.iter().zip(inv).enumerate() {
            let drift = i0.rel_change(v.value);
            if drift > self.max_drift_each[k] || drift.is_nan() {
                self.max_drift_each[k] = drift;
            }
            let size = i0.value.norm().max(i0.scale).max(v.scale);
            let vs_terms = (v.value - i0.value).norm() / size.max(f64::MIN_POSITIVE);
            if vs_terms > self.max_drift_vs_terms_each[k] || vs_terms.is_nan() {
                self.max_drift_vs_terms_each[k] = vs_terms;
            }
        }
    }

    /// Append the last state reached by a run that stopped early, unless it is already the
    /// last output point.
    fn push_last<D: Dynamics>(&mut self, sys: &D, x: f64, y: Vec<f64>) {
        if self.xs.last() == Some(&x) {
            return;
        }
        let inv = sys.invariants(x, &y);
        if overflowed(&inv).is_some() {
            // no point with an invariant that is not a number
            return;
        }
        self.track_drift(&inv);
        self.xs.push(x);
        self.states.push(y);
        self.invariants
            .push(inv.into_iter().map(|i| i.value).collect());
    }

    /// Largest relative change of any invariant over the run (0 if there are none).
    pub fn max_rel_drift(&self) -> f64 {
        self.max_drift_each
            .iter()
            .cloned()
            .fold(0.0, crate::linalg::nan_max)
    }

    /// The invariant values at the last output point.
    pub fn final_invariants(&self) -> &[Complex64] {
        self.invariants.last().map(|v| v.as_slice()).unwrap_or(&[])
    }
}

/// An [`OdeSystem`] counting its right-hand-side evaluations.
struct Counting<'a, S: OdeSystem> {
    inner: &'a mut S,
    evals: usize,
}

impl<S: OdeSystem> OdeSystem for Counting<'_, S> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn rhs(&mut self, x: f64, y: &[f64], dy: &mut [f64]) {
        self.evals += 1;
        self.inner.rhs(x, y, dy)
    }
}

struct Recorder<'a, D: Dynamics> {
    sys: &'a D,
    traj: Trajectory,
    grid: Vec<f64>,
    next: usize,
}

impl<D: Dynamics> Recorder<'_, D> {
    /// Record the point, unless an invariant has overflowed there: then nothing is recorded
    /// and the error says which ([`OdeError::InvariantOverflow`]).
    fn record(&mut self, x: f64, y: &[f64]) -> Result<(), OdeError> {
        let inv = self.sys.invariants(x, y);
        if let Some(i) = overflowed(&inv) {
            return Err(OdeError::InvariantOverflow {
                x,
                name: i.name.clone(),
            });
        }
        self.traj.track_drift(&inv);
        self.traj.xs.push(x);
        self.traj.states.push(y.to_vec());
        self.traj
            .invariants
            .push(inv.into_iter().map(|i| i.value).collect());
        Ok(())
    }
}

/// Integrate `sys` from `y0` as `spec` says, sampling at the output points.
///
/// An invalid spec ([`RunSpec::validate`]), an initial state of the wrong size or with a
/// non-finite entry, or one whose invariants overflow, is an error; an early stop of the
/// integrator (a blow-up, [`RunSpec::max_steps`] used up, an invariant that overflows on the
/// way) is reported in [`Trajectory::stop`] with everything computed until then.
pub fn run<D: Dynamics + Clone>(
    sys: &mut D,
    y0: &[f64],
    spec: &RunSpec,
) -> Result<Trajectory, RunSpecError> {
    run_with_progress(sys, y0, spec, &mut |_| {})
}

/// [`run`], calling `progress` with the fraction of the interval done (from 0 to 1) after
/// every step.
pub fn run_with_progress<D: Dynamics + Clone>(
    sys: &mut D,
    y0: &[f64],
    spec: &RunSpec,
    progress: &mut dyn FnMut(f64),
) -> Result<Trajectory, RunSpecError> {
    check_run(&*sys, y0, spec)?;
    let observer_sys = sys.clone();
    let mut rec = Recorder {
        sys: &observer_sys,
        traj: Trajectory::start(&observer_sys, spec.x_start, y0),
        grid: spec.output_points(),
        next: 1,
    };
    rec.record(spec.x_start, y0)
        .expect("the initial invariants are checked to be finite");
    let forward = spec.x_end > spec.x_start;
    let len = spec.x_end - spec.x_start;
    let mut last_y = y0.to_vec();
    // an invariant that overflowed at an output point: the run stops there
    let mut overflow: Option<OdeError> = None;
    let result = match spec.method {
        Method::Dop853 { rtol, atol } => {
            let opts = Dop853Options {
                rtol,
                atol,
                max_steps: spec.max_steps,
                ..Dop853Options::default()
            };
            let mut integ = Dop853::new(opts);
            let mut buf = vec![0.0; y0.len()];
            // count right-hand sides here: an early stop returns no statistics
            let mut counted = Counting {
                inner: &mut *sys,
                evals: 0,
            };
            let out = integ.solve(
                &mut counted,
                spec.x_start,
                y0,
                spec.x_end,
                &mut [],
                |st: &DenseStep| {
                    rec.traj.stats.steps += 1;
                    let xn = st.x_new();
                    while rec.next < rec.grid.len() {
                        let xg = rec.grid[rec.next];
                        let inside = if forward { xg <= xn } else { xg >= xn };
                        if !inside {
                            break;
                        }
                        if rec.next == rec.grid.len() - 1 || xg == xn {
                            buf.copy_from_slice(st.y_new());
                        } else {
                            st.eval(xg, &mut buf);
                        }
                        if let Err(e) = rec.record(xg, &buf) {
                            overflow = Some(e);
                            return Control::Stop;
                        }
                        rec.next += 1;
                    }
                    rec.traj.x_reached = xn;
                    last_y.copy_from_slice(st.y_new());
                    progress((xn - spec.x_start) / len);
                    Control::Continue
                },
            );
            rec.traj.stats.rhs_evals = counted.evals;
            out.map(|o| {
                rec.traj.stats.rejected = o.stats.n_rejected;
            })
        }
        Method::Rk4 { step } => {
            let n = ((len.abs() / step) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
            let h = len.abs() / n as f64;
            let every = ((spec.output_step / h).round() as usize).max(1);
            let mut k = 0usize;
            let out = rk4(sys, spec.x_start, y0, spec.x_end, n, |x, y| {
                k += 1;
                if k.is_multiple_of(every) || k == n {
                    if let Err(e) = rec.record(x, y) {
                        overflow = Some(e);
                        return Control::Stop;
                    }
                }
                rec.traj.stats.steps += 1;
                rec.traj.x_reached = x;
                last_y.copy_from_slice(y);
                progress(k as f64 / n as f64);
                Control::Continue
            });
            rec.traj.stats.rhs_evals = 4 * rec.traj.stats.steps;
            out.map(|_| ())
        }
        Method::Splitting { .. } | Method::Isospectral { .. } => Err(OdeError::InvalidOption(
            "the structure-preserving methods are run by trajectory::run_stepper with their \
             own integrator"
                .to_string(),
        )),
    };
    let result = match overflow {
        Some(e) => Err(e),
        None => result,
    };
    let mut traj = rec.traj;
    if let Err(e) = result {
        // keep the last accepted state, the closest one to where the run stopped
        traj.push_last(&observer_sys, traj.x_reached, last_y);
        traj.stop = Some(e);
    }
    Ok(traj)
}

fn matrix_names(prefix: &str, d: usize, out: &mut Vec<String>) {
    for i in 1..=d {
        for j in 1..=d {
            out.push(format!("re_{prefix}_{i}_{j}"));
            out.push(format!("im_{prefix}_{i}_{j}"));
        }
    }
}

impl Dynamics for Chain {
    fn coordinate_names(&self) -> Vec<String> {
        let mut v = Vec::new();
        matrix_names("F", self.dim(), &mut v);
        matrix_names("B", self.dim(), &mut v);
        v
    }

    fn invariants(&self, x: f64, y: &[f64]) -> Vec<Invariant> {
        let d = self.dim();
        let s = ChainState::unpack(d, y);
        lax::chain_invariants(self.c(), self.alpha(), x, &s, d <= CURVE_MAX_DIM)
    }

    fn kind(&self) -> &'static str {
        "chain"
    }
}

impl Dynamics for PeriodicChain {
    fn coordinate_names(&self) -> Vec<String> {
        let mut v = Vec::new();
        for n in 1..=self.period() {
            matrix_names(&format!("F{n}"), self.dim(), &mut v);
        }
        for n in 1..=self.period() {
            matrix_names(&format!("B{n}"), self.dim(), &mut v);
        }
        v
    }

    /// The invariants of the equivalent block chain of dimension Nd.
    fn invariants(&self, x: f64, y: &[f64]) -> Vec<Invariant> {
        let (fs, bs) = self.unpack(y);
        let s = self.block_state(&fs, &bs);
        match self.block_reduction() {
            Ok(block) => {
                let nd = block.dim();
                lax::chain_invariants(block.c(), block.alpha(), x, &s, nd <= CURVE_MAX_DIM)
            }
            Err(_) => Vec::new(),
        }
    }

    fn kind(&self) -> &'static str {
        "periodic chain"
    }
}

impl Dynamics for Top {
    fn coordinate_names(&self) -> Vec<String> {
        let d = self.dim();
        let mut v = Vec::new();
        for i in 1..=d {
            for j in i + 1..=d {
                v.push(format!("Omega_{i}_{j}"));
            }
        }
        for i in 1..=d {
            for j in i..=d {
                v.push(format!("P_{i}_{j}"));
            }
        }
        if self.with_frame() {
            for i in 1..=d {
                for j in 1..=d {
                    v.push(format!("g_{i}_{j}"));
                }
            }
        }
        v
    }

    fn invariants(&self, _x: f64, y: &[f64]) -> Vec<Invariant> {
        let s = self.unpack(y);
        lax::top_invariants(self, &s, self.dim() <= CURVE_MAX_DIM)
    }

    fn kind(&self) -> &'static str {
        "top"
    }
}

impl Dynamics for Satellite {
    fn coordinate_names(&self) -> Vec<String> {
        let mut v: Vec<String> = (1..=3).map(|i| format!("omega_{i}")).collect();
        for a in 1..=self.n_masses() {
            for i in 1..=3 {
                v.push(format!("p{a}_{i}"));
            }
        }
        v
    }

    fn invariants(&self, _x: f64, y: &[f64]) -> Vec<Invariant> {
        lax::satellite_invariants(self, &self.unpack(y), true)
    }

    fn kind(&self) -> &'static str {
        "satellite"
    }
}

/// The signature of a fixed-step integrator for [`run_stepper`]:
/// `integrate(y0, x0, h, n_steps, every, observer)` calling `observer(n, x, y)` after every
/// `every`-th step and the last, returning the final state.
pub type Stepper<'a> = dyn FnMut(
        &[f64],
        f64,
        f64,
        usize,
        usize,
        &mut dyn FnMut(usize, f64, &[f64]) -> Control,
    ) -> Result<Vec<f64>, crate::splitting::SplittingError>
    + 'a;

/// Run a fixed-step structure-preserving integrator ([`crate::splitting`]) over `spec`,
/// sampling like [`run`]: the step is shortened so that it divides the interval, and the
/// output points are every `round(output_step / h)` steps. The spec and the initial state
/// are checked as in [`run`].
pub fn run_stepper<D: Dynamics + Clone>(
    sys: &D,
    y0: &[f64],
    spec: &RunSpec,
    integrate: &mut Stepper<'_>,
) -> Result<Trajectory, RunSpecError> {
    run_stepper_with_progress(sys, y0, spec, integrate, &mut |_| {})
}

/// [`run_stepper`], calling `progress` with the fraction of the interval done (from 0 to 1)
/// at every output point.
pub fn run_stepper_with_progress<D: Dynamics + Clone>(
    sys: &D,
    y0: &[f64],
    spec: &RunSpec,
    integrate: &mut Stepper<'_>,
    progress: &mut dyn FnMut(f64),
) -> Result<Trajectory, RunSpecError> {
    check_run(sys, y0, spec)?;
    let mut rec = Recorder {
        sys,
        traj: Trajectory::start(sys, spec.x_start, y0),
        grid: Vec::new(),
        next: 0,
    };
    rec.record(spec.x_start, y0)
        .expect("the initial invariants are checked to be finite");
    let step = spec.method.fixed_step().unwrap_or(spec.output_step);
    let len = spec.x_end - spec.x_start;
    let n = ((len.abs() / step) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
    let h = len / n as f64;
    let every = ((spec.output_step / h.abs()).round() as usize).max(1);
    let mut x_last = spec.x_start;
    let mut overflow: Option<OdeError> = None;
    let result = integrate(y0, spec.x_start, h, n, every, &mut |k, x, y| {
        if let Err(e) = rec.record(if k == n { spec.x_end } else { x }, y) {
            overflow = Some(e);
            return Control::Stop;
        }
        rec.traj.stats.steps = k;
        rec.traj.x_reached = x;
        x_last = x;
        progress(k as f64 / n as f64);
        Control::Continue
    });
    let mut traj = rec.traj;
    traj.stats.steps = n;
    let result = match (result, overflow) {
        (_, Some(e)) => Err(e),
        (Err(crate::splitting::SplittingError::Diverged { x, .. }), None) => {
            Err(OdeError::NonFinite { x })
        }
        (Err(other), None) => Err(OdeError::InvalidOption(other.to_string())),
        (Ok(_), None) => Ok(()),
    };
    if let Err(err) = result {
        traj.stats.steps = traj.xs.len().saturating_sub(1) * every;
        traj.x_reached = x_last;
        traj.stop = Some(err);
    } else {
        traj.x_reached = spec.x_end;
    }
    Ok(traj)
}

/// Integrate a chain (fbtop) like [`run`] with DOP853, continuing past real poles by
/// semicircular detours in the complex x-plane ([`crate::painleve::continue_past_poles_partial`]):
/// the α ≠ 0 solutions are meromorphic (Painlevé property), so the continuation along the
/// real line is single-valued and the first integrals of (fbtop) hold on every stretch.
///
/// The output points are sampled from the dense output of the real stretches; those inside
/// a detour (`|x − p| < ρ`) have no real-line value computed and are left out. Returns the
/// trajectory and the continuation (poles crossed, [`crate::painleve::Continuation::stop`]
/// if it failed on the way; the trajectory keeps everything computed until then).
/// `spec.method` must be DOP853 and `spec.x_end > spec.x_start`; other specs give an
/// [`crate::painleve::PainleveError::InvalidInput`].
pub fn run_past_poles(
    chain: &mut Chain,
    y0: &[f64],
    spec: &RunSpec,
) -> Result<(Trajectory, crate::painleve::Continuation), crate::painleve::PainleveError> {
    use crate::painleve::{continue_past_poles_partial, ContinuationOptions, PainleveError};
    let Method::Dop853 { rtol, atol } = spec.method else {
        return Err(PainleveError::InvalidInput(
            "continuation past poles integrates with dop853".to_string(),
        ));
    };
    check_run(&*chain, y0, spec).map_err(|e| PainleveError::InvalidInput(e.to_string()))?;
    let mut opts = ContinuationOptions::default();
    opts.ode.rtol = rtol;
    opts.ode.atol = atol;
    opts.ode.max_steps = spec.max_steps;
    // (Chain::dim, the matrix size: `chain.dim()` on `&mut Chain` finds the packed size of
    // the blanket `OdeSystem for &mut T` first)
    let d = Chain::dim(chain);
    let state = ChainState::unpack(d, y0);
    let cont = continue_past_poles_partial(chain, &state, spec.x_start, spec.x_end, &opts)?;
    let observer_sys = chain.clone();
    let mut rec = Recorder {
        sys: &observer_sys,
        traj: Trajectory::start(&observer_sys, spec.x_start, y0),
        grid: Vec::new(),
        next: 0,
    };
    rec.record(spec.x_start, y0)
        .expect("the initial invariants are checked to be finite");
    let mut buf = vec![0.0; y0.len()];
    for &x in spec.output_points().iter().skip(1) {
        if x > cont.x {
            break;
        }
        // inside a detour: the real line near the pole is not part of the continuation
        if cont.poles.iter().any(|p| (x - p.center).abs() < p.radius) {
            continue;
        }
        if let Some(seg) = cont.segments.iter().find(|s| {
            let (a, b) = s.x_range();
            s.n_steps() > 0 && x >= a && x <= b
        }) {
            if seg.eval(x, &mut buf).is_some() && rec.record(x, &buf).is_err() {
                // (an invariant overflowed: the points after it are left out too)
                break;
            }
        }
    }
    let mut traj = rec.traj;
    traj.stats.steps = cont.segments.iter().map(|s| s.n_steps()).sum();
    traj.x_reached = cont.x;
    if cont.stop.is_some() {
        // the last state reached, as in `run`
        traj.push_last(&observer_sys, cont.x, cont.end.pack());
    }
    Ok((traj, cont))
}

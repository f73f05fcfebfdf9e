//! The explicit Runge–Kutta method DOP853 (Dormand & Prince, order 8) with adaptive step
//! size control, Hairer's 7th-order dense output and event location.
//!
//! The algorithm follows E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary
//! Differential Equations I* (2nd ed., Springer 1993), Sections II.4–II.6, and the
//! structure of Hairer's Fortran code `dop853.f`:
//!
//! - error estimate: the 5th-order error `err5` (weights `ER`) combined with the 3rd-order
//!   one `err3` (weights `B − BHH`) as `err = |h| err5² / sqrt(n (err5² + 0.01 err3²))`, all
//!   measured in the scaled norm with `sk = atol + rtol max(|y|, |y_new|)`;
//! - step size: `h_new = h / clamp(err^(1/8) / 0.9, 1/6, 1/0.333)`, no growth right
//!   after a rejection, `|h| ≤ h_max`;
//! - initial step: Hairer's `hinit` (an explicit Euler trial step);
//! - dense output: `contd8`, the continuous extension of order 7 using three extra stages,
//!   computed only for the steps whose dense output is asked for (an evaluation by the
//!   observer, an event crossing, a copy kept in a [`DenseSolution`]), as `dop853.f` computes
//!   them only where an output point falls: a run that only looks at step ends costs 12
//!   right-hand sides per accepted step instead of 15.
//!
//! Stiffness detection is not implemented. A trial step that produces non-finite values is
//! rejected and retried with a ten times smaller step; if that leads to an underflowing
//! step size, [`OdeError::NonFinite`] is returned.

mod coef;

use coef::{A, B, BHH, C, D, D_STAGES, ER};

use super::{
    all_finite, check_common, max_norm, Control, Direction, Event, EventHit, OdeError, OdeSystem,
    Outcome, Stats, StopReason, DEFAULT_BLOWUP_NORM,
};

/// Number of stages including the FSAL stage and the three dense-output stages.
const N_STAGES: usize = 16;
/// Index of the stage `f(x + h, y_new)`.
const FSAL: usize = 12;
/// Number of dense-output coefficient vectors.
const N_CONT: usize = 8;

/// Options of [`Dop853`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dop853Options {
    /// Relative tolerance (must be ≥ 10 ε ≈ 2.2e-15 and finite).
    pub rtol: f64,
    /// Absolute tolerance (must be ≥ 0 and finite).
    pub atol: f64,
    /// Magnitude of the first trial step; `None`: Hairer's `hinit` estimate.
    pub h_init: Option<f64>,
    /// Largest step magnitude; `None`: the length of the interval.
    pub h_max: Option<f64>,
    /// Largest number of attempted (accepted and rejected) steps.
    pub max_steps: usize,
    /// The run fails with [`OdeError::BlowUp`] when the max-norm of `y` exceeds this
    /// (use `f64::INFINITY` to disable).
    pub blowup_norm: f64,
}

impl Default for Dop853Options {
    /// `rtol = 1e-10`, `atol = 1e-12`, `h_init = None`, `h_max = None`,
    /// `max_steps = 10_000_000`, `blowup_norm = 1e14`.
    fn default() -> Self {
        Dop853Options {
            rtol: 1e-10,
            atol: 1e-12,
            h_init: None,
            h_max: None,
            max_steps: 10_000_000,
            blowup_norm: DEFAULT_BLOWUP_NORM,
        }
    }
}

impl Dop853Options {
    /// Checks the options, returning [`OdeError::InvalidOption`] for the first bad one.
    pub fn validate(&self) -> Result<(), OdeError> {
        let bad = |s: String| Err(OdeError::InvalidOption(s));
        if !(self.rtol.is_finite() && self.rtol >= 10.0 * f64::EPSILON) {
            return bad(format!(
                "rtol = {:e} must be finite and at least 10 eps = {:e}",
                self.rtol,
                10.0 * f64::EPSILON
            ));
        }
        if !(self.atol.is_finite() && self.atol >= 0.0) {
            return bad(format!(
                "atol = {:e} must be finite and non-negative",
                self.atol
            ));
        }
        if let Some(h) = self.h_init {
            if !(h.is_finite() && h > 0.0) {
                return bad(format!(
                    "h_init = {h:e} must be finite and positive (it is a magnitude)"
                ));
            }
        }
        if let Some(h) = self.h_max {
            if h.is_nan() || h <= 0.0 {
                return bad(format!("h_max = {h:e} must be positive"));
            }
        }
        if self.max_steps == 0 {
            return bad("max_steps must be positive".to_string());
        }
        if self.blowup_norm.is_nan() || self.blowup_norm <= 0.0 {
            return bad(format!(
                "blowup_norm = {} must be positive",
                self.blowup_norm
            ));
        }
        Ok(())
    }
}

/// How the steps are chosen.
#[derive(Debug, Clone, Copy)]
enum Mode {
    Adaptive,
    Fixed(usize),
}

/// What the step post-processing decided.
/// What follows an accepted step.
enum Next {
    /// Go on from this `x`.
    Go(f64),
    /// The run ends here.
    Done(StopReason, f64),
}

enum StepEnd {
    Continue,
    /// The dense output asked for at this step was not finite.
    NonFinite(f64),
    /// Stop at this `x`; the state is in `Dop853::y_evt`.
    Stop(StopReason, f64),
}

/// The DOP853 integrator: options plus preallocated work vectors (stages, dense-output
/// coefficients), so that no allocation happens per step (except for recorded event hits).
#[derive(Debug, Clone)]
pub struct Dop853 {
    opts: Dop853Options,
    n: usize,
    /// Stage derivatives, stage `s` at `k[s n .. (s + 1) n]`.
    k: Vec<f64>,
    y: Vec<f64>,
    y_new: Vec<f64>,
    y_stage: Vec<f64>,
    /// Σ b_j k_j of the step just computed, then its 3rd-order error estimate.
    err3: Vec<f64>,
    /// Dense-output coefficients, vector `r` at `cont[r n .. (r + 1) n]`.
    cont: Vec<f64>,
    /// Interpolated state for events, and the final state of a stopped run.
    y_evt: Vec<f64>,
    g_old: Vec<f64>,
    g_new: Vec<f64>,
    found: Vec<(f64, usize)>,
}

impl Dop853 {
    /// A new integrator with these options (they are validated by each `solve`).
    pub fn new(opts: Dop853Options) -> Self {
        Dop853 {
            opts,
            n: 0,
            k: Vec::new(),
            y: Vec::new(),
            y_new: Vec::new(),
            y_stage: Vec::new(),
            err3: Vec::new(),
            cont: Vec::new(),
            y_evt: Vec::new(),
            g_old: Vec::new(),
            g_new: Vec::new(),
            found: Vec::new(),
        }
    }

    /// The options.
    pub fn options(&self) -> &Dop853Options {
        &self.opts
    }

    /// Replaces the options.
    pub fn set_options(&mut self, opts: Dop853Options) {
        self.opts = opts;
    }

    /// Integrate from `x0` to `x_end` (forwards or backwards), calling `observer` after every
    /// accepted step with that step's dense output.
    ///
    /// Events: after each accepted step, every event function is evaluated at the step end;
    /// a sign change (in the event's [`Direction`]) is located on the interpolant. The hits
    /// of a step are recorded in `x` order; at the first terminal one the step is truncated
    /// there (the observer sees a [`DenseStep`] ending at the event) and the run stops with
    /// [`StopReason::Event`]. Roots exactly at `x0` are not reported.
    ///
    /// Errors: invalid options or input ([`OdeError::InvalidOption`]); a non-finite
    /// right-hand side ([`OdeError::NonFinite`]); step size underflow, blow-up and too many
    /// steps. Every accepted step is passed to the observer before an error is returned.
    pub fn solve<S: OdeSystem, O: FnMut(&DenseStep) -> Control>(
        &mut self,
        sys: &mut S,
        x0: f64,
        y0: &[f64],
        x_end: f64,
        events: &mut [Event],
        observer: O,
    ) -> Result<Outcome, OdeError> {
        self.run(sys, x0, y0, x_end, events, observer, Mode::Adaptive)
    }

    /// Like [`Dop853::solve`] but with `n_steps` equal steps and no error control (the
    /// tolerances are ignored): for convergence studies, or where a step sequence must be
    /// reproducible. Dense output, events and the error checks work as in `solve`; a
    /// non-finite trial step gives [`OdeError::NonFinite`] at once, and a step so small that
    /// `x + h == x` gives [`OdeError::StepSizeUnderflow`].
    #[allow(clippy::too_many_arguments)]
    pub fn solve_fixed<S: OdeSystem, O: FnMut(&DenseStep) -> Control>(
        &mut self,
        sys: &mut S,
        x0: f64,
        y0: &[f64],
        x_end: f64,
        n_steps: usize,
        events: &mut [Event],
        observer: O,
    ) -> Result<Outcome, OdeError> {
        if n_steps == 0 {
            return Err(OdeError::InvalidOption(
                "n_steps must be positive".to_string(),
            ));
        }
        self.run(sys, x0, y0, x_end, events, observer, Mode::Fixed(n_steps))
    }

    #[allow(clippy::too_many_arguments)]
    fn run<S: OdeSystem, O: FnMut(&DenseStep) -> Control>(
        &mut self,
        sys: &mut S,
        x0: f64,
        y0: &[f64],
        x_end: f64,
        events: &mut [Event],
        mut observer: O,
        mode: Mode,
    ) -> Result<Outcome, OdeError> {
        self.opts.validate()?;
        let n = sys.dim();
        check_common(n, x0, y0, x_end, self.opts.blowup_norm)?;
        self.allocate(n, events.len());
        self.y.copy_from_slice(y0);
        let mut stats = Stats::default();
        let mut hits = Vec::new();
        if x_end == x0 {
            return Ok(Outcome {
                x: x0,
                y: y0.to_vec(),
                stats,
                reason: StopReason::Reached,
                events: hits,
            });
        }
        let dir = (x_end - x0).signum();

        sys.rhs(x0, &self.y, &mut self.k[..n]);
        stats.n_rhs += 1;
        if !all_finite(&self.k[..n]) {
            return Err(OdeError::NonFinite { x: x0 });
        }
        for (g, ev) in self.g_old.iter_mut().zip(events.iter_mut()) {
            *g = (ev.g)(x0, y0);
        }

        let mut x = x0;
        match mode {
            Mode::Fixed(n_steps) => {
                for i in 0..n_steps {
                    let x_new = if i + 1 == n_steps {
                        x_end
                    } else {
                        x0 + (x_end - x0) * ((i + 1) as f64 / n_steps as f64)
                    };
                    let h = x_new - x;
                    if h == 0.0 || x + h == x {
                        return Err(OdeError::StepSizeUnderflow { x, h });
                    }
                    if !self.stages(sys, x, h, x_new, &mut stats)
                        || !self.finish_step(sys, x_new, &mut stats)
                    {
                        return Err(OdeError::NonFinite { x });
                    }
                    match self.accept(
                        sys,
                        x,
                        h,
                        x_new,
                        events,
                        &mut observer,
                        &mut hits,
                        &mut stats,
                    )? {
                        Next::Done(reason, xs) => return Ok(self.outcome(xs, stats, reason, hits)),
                        Next::Go(xn) => x = xn,
                    }
                }
                Ok(self.outcome(x, stats, StopReason::Reached, hits))
            }
            Mode::Adaptive => {
                // Step size control constants of dop853.f (SAFE, FAC1, FAC2; BETA = 0).
                const SAFE: f64 = 0.9;
                const FACC1: f64 = 1.0 / 0.333;
                const FACC2: f64 = 1.0 / 6.0;
                const EXPO1: f64 = 1.0 / 8.0;
                let h_max = self
                    .opts
                    .h_max
                    .unwrap_or(f64::INFINITY)
                    .min((x_end - x0).abs());
                let mut h = match self.opts.h_init {
                    Some(h) => h.min(h_max),
                    None => self.hinit(sys, x0, dir, h_max, &mut stats),
                } * dir;
                let mut reject = false;
                let mut nonfinite = false;
                let mut attempts = 0usize;
                loop {
                    if attempts >= self.opts.max_steps {
                        return Err(OdeError::TooManySteps {
                            x,
                            max_steps: self.opts.max_steps,
                        });
                    }
                    if 0.1 * h.abs() <= x.abs() * f64::EPSILON || x + h == x {
                        return Err(if nonfinite {
                            OdeError::NonFinite { x }
                        } else {
                            OdeError::StepSizeUnderflow { x, h }
                        });
                    }
                    let mut last = false;
                    if (x + 1.01 * h - x_end) * dir > 0.0 {
                        h = x_end - x;
                        last = true;
                    }
                    let x_new = if last { x_end } else { x + h };
                    attempts += 1;
                    let err = if self.stages(sys, x, h, x_new, &mut stats) {
                        self.error_norm(h)
                    } else {
                        f64::NAN
                    };
                    if !err.is_finite() {
                        nonfinite = true;
                        reject = true;
                        stats.n_rejected += 1;
                        h *= 0.1;
                        continue;
                    }
                    let fac11 = err.powf(EXPO1);
                    if err <= 1.0 {
                        if !self.finish_step(sys, x_new, &mut stats) {
                            nonfinite = true;
                            reject = true;
                            stats.n_rejected += 1;
                            h *= 0.1;
                            continue;
                        }
                        nonfinite = false;
                        match self.accept(
                            sys,
                            x,
                            h,
                            x_new,
                            events,
                            &mut observer,
                            &mut hits,
                            &mut stats,
                        )? {
                            Next::Done(reason, xs) => {
                                return Ok(self.outcome(xs, stats, reason, hits))
                            }
                            Next::Go(xn) => x = xn,
                        }
                        if last {
                            return Ok(self.outcome(x, stats, StopReason::Reached, hits));
                        }
                        let fac = FACC2.max(FACC1.min(fac11 / SAFE));
                        let mut h_new = (h / fac).abs().min(h_max);
                        if reject {
                            h_new = h_new.min(h.abs());
                        }
                        reject = false;
                        h = h_new * dir;
                    } else {
                        h /= FACC1.min(fac11 / SAFE);
                        reject = true;
                        stats.n_rejected += 1;
                    }
                }
            }
        }
    }

    /// An accepted step: events, the observer, the move to `x_new` and the blow-up check.
    #[allow(clippy::too_many_arguments)]
    fn accept<S: OdeSystem, O: FnMut(&DenseStep) -> Control>(
        &mut self,
        sys: &mut S,
        x: f64,
        h: f64,
        x_new: f64,
        events: &mut [Event],
        observer: &mut O,
        hits: &mut Vec<EventHit>,
        stats: &mut Stats,
    ) -> Result<Next, OdeError> {
        stats.n_accepted += 1;
        let end = self.after_step(sys, x, h, x_new, events, observer, hits, stats);
        let x = self.advance(x_new);
        match end {
            StepEnd::Stop(reason, xs) => Ok(Next::Done(reason, xs)),
            StepEnd::NonFinite(xs) => Err(OdeError::NonFinite { x: xs }),
            StepEnd::Continue => {
                self.check_blowup(x)?;
                Ok(Next::Go(x))
            }
        }
    }

    fn allocate(&mut self, n: usize, n_events: usize) {
        self.n = n;
        self.k.resize(N_STAGES * n, 0.0);
        self.y.resize(n, 0.0);
        self.y_new.resize(n, 0.0);
        self.y_stage.resize(n, 0.0);
        self.err3.resize(n, 0.0);
        self.cont.resize(N_CONT * n, 0.0);
        self.y_evt.resize(n, 0.0);
        self.g_old.resize(n_events, 0.0);
        self.g_new.resize(n_events, 0.0);
        self.found.clear();
    }

    fn outcome(&self, x: f64, stats: Stats, reason: StopReason, events: Vec<EventHit>) -> Outcome {
        let y = match reason {
            StopReason::Reached => self.y.clone(),
            _ => self.y_evt.clone(),
        };
        Outcome {
            x,
            y,
            stats,
            reason,
            events,
        }
    }

    /// Moves the accepted step's end into the current state; returns the new `x`.
    fn advance(&mut self, x_new: f64) -> f64 {
        let n = self.n;
        std::mem::swap(&mut self.y, &mut self.y_new);
        self.k.copy_within(FSAL * n..(FSAL + 1) * n, 0);
        std::mem::swap(&mut self.g_old, &mut self.g_new);
        x_new
    }

    fn check_blowup(&self, x: f64) -> Result<(), OdeError> {
        let norm = max_norm(&self.y);
        if norm > self.opts.blowup_norm {
            return Err(OdeError::BlowUp {
                x,
                norm,
                limit: self.opts.blowup_norm,
            });
        }
        Ok(())
    }

    /// Computes stage `s` from stages `0..s`.
    fn stage<S: OdeSystem>(&mut self, sys: &mut S, s: usize, x: f64, h: f64, x_new: f64) {
        stage_into(sys, &mut self.k, &self.y, &mut self.y_stage, s, x, h, x_new);
    }

    /// Stages 1..=11 and `y_new`; returns whether `y_new` is finite.
    fn stages<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        x: f64,
        h: f64,
        x_new: f64,
        stats: &mut Stats,
    ) -> bool {
        for s in 1..FSAL {
            self.stage(sys, s, x, h, x_new);
        }
        stats.n_rhs += FSAL - 1;
        // Σ b_j k_j is kept in err3: the error estimate of error_norm starts from it
        stage_sum(&mut self.err3, &self.k, &B, None);
        for ((yn, &y), &acc) in self.y_new.iter_mut().zip(&self.y).zip(&self.err3) {
            *yn = y + h * acc;
        }
        all_finite(&self.y_new)
    }

    /// Hairer's error norm of the step just computed by [`Dop853::stages`] (≤ 1: accept);
    /// NaN or ∞ if something is not finite. Uses `y_stage` as scratch for the 5th-order
    /// estimate.
    fn error_norm(&mut self, h: f64) -> f64 {
        let n = self.n;
        let (rtol, atol) = (self.opts.rtol, self.opts.atol);
        for &(j, b) in &BHH {
            for (e, &kv) in self.err3.iter_mut().zip(&self.k[j * n..(j + 1) * n]) {
                *e -= b * kv;
            }
        }
        stage_sum(&mut self.y_stage, &self.k, &ER, None);
        let mut err5 = 0.0;
        let mut err3 = 0.0;
        for (((&y, &yn), &e3), &e5) in self
            .y
            .iter()
            .zip(&self.y_new)
            .zip(&self.err3)
            .zip(&self.y_stage)
        {
            // y and y_new are finite here, so sk is finite and ≥ 0.
            let mut sk = atol + rtol * y.abs().max(yn.abs());
            if sk <= 0.0 {
                sk = f64::MIN_POSITIVE;
            }
            err3 += (e3 / sk) * (e3 / sk);
            err5 += (e5 / sk) * (e5 / sk);
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        h.abs() * err5 * (1.0 / (n as f64 * deno)).sqrt()
    }

    /// For an accepted step: the FSAL stage `f(x_new, y_new)`. Returns whether it is finite.
    /// The dense-output stages are left to [`DenseWork`], on demand.
    fn finish_step<S: OdeSystem>(&mut self, sys: &mut S, x_new: f64, stats: &mut Stats) -> bool {
        let n = self.n;
        sys.rhs(x_new, &self.y_new, &mut self.k[FSAL * n..(FSAL + 1) * n]);
        stats.n_rhs += 1;
        all_finite(&self.k[FSAL * n..(FSAL + 1) * n])
    }

    /// Event location and the observer call for an accepted step `x → x_new`; the dense
    /// output is computed only if an event crossing or the observer asks for it.
    #[allow(clippy::too_many_arguments)]
    fn after_step<S: OdeSystem, O: FnMut(&DenseStep) -> Control>(
        &mut self,
        sys: &mut S,
        x: f64,
        h: f64,
        x_new: f64,
        events: &mut [Event],
        observer: &mut O,
        hits: &mut Vec<EventHit>,
        stats: &mut Stats,
    ) -> StepEnd {
        let n = self.n;
        let Dop853 {
            k,
            y,
            y_new,
            y_stage,
            cont,
            y_evt,
            g_old,
            g_new,
            found,
            ..
        } = self;
        let work = std::cell::RefCell::new(DenseWork {
            sys,
            k,
            y,
            y_new,
            y_stage,
            cont,
            x,
            h,
            x_new,
            n,
            state: DenseState::Pending,
            n_rhs: 0,
        });
        found.clear();
        for (e, ev) in events.iter_mut().enumerate() {
            let gn = (ev.g)(x_new, y_new);
            g_new[e] = gn;
            let go = g_old[e];
            let rising = go < 0.0 && gn >= 0.0;
            let falling = go > 0.0 && gn <= 0.0;
            let crossing = match ev.direction {
                Direction::Rising => rising,
                Direction::Falling => falling,
                Direction::Both => rising || falling,
            };
            if !crossing {
                continue;
            }
            let root = if gn == 0.0 {
                x_new
            } else {
                let mut w = work.borrow_mut();
                let c = w.coefficients();
                let g = &mut ev.g;
                brent_root(
                    |xx| {
                        eval_cont(c, n, x, h, xx, y_evt);
                        g(xx, y_evt)
                    },
                    x,
                    x_new,
                    go,
                    gn,
                    f64::EPSILON * h.abs(),
                )
            };
            found.push((root, e));
        }
        // Hits in integration order (stable: ties keep the event order).
        let dir = h.signum();
        found.sort_by(|a, b| ((a.0 - x) * dir).total_cmp(&((b.0 - x) * dir)));
        let mut stop: Option<(usize, f64)> = None;
        for &(xr, e) in found.iter() {
            if xr == x_new {
                y_evt.copy_from_slice(y_new);
            } else {
                let mut w = work.borrow_mut();
                eval_cont(w.coefficients(), n, x, h, xr, y_evt);
            }
            hits.push(EventHit {
                index: e,
                x: xr,
                y: y_evt.clone(),
            });
            if events[e].terminal {
                stop = Some((e, xr));
                break;
            }
        }
        let (x_stop, y_stop) = match stop {
            Some((_, xr)) => (xr, &y_evt[..]),
            None => (x_new, &y_new[..]),
        };
        let step = DenseStep {
            x_old: x,
            h,
            x_new: x_stop,
            y_new: y_stop,
            cont: Coefficients::Lazy(&work),
        };
        let control = observer(&step);
        let w = work.into_inner();
        stats.n_rhs += w.n_rhs;
        if w.state == DenseState::NonFinite {
            return StepEnd::NonFinite(x);
        }
        if let Some((e, xr)) = stop {
            return StepEnd::Stop(StopReason::Event(e), xr);
        }
        if control == Control::Stop {
            y_evt.copy_from_slice(y_new);
            return StepEnd::Stop(StopReason::Observer, x_new);
        }
        StepEnd::Continue
    }

    /// Hairer's `hinit`: a first step size of magnitude ≤ `h_max` from an explicit Euler
    /// trial step, such that `h^8 max(‖f‖, ‖y''‖) ≈ 0.01` in the scaled norm.
    fn hinit<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        x: f64,
        dir: f64,
        h_max: f64,
        stats: &mut Stats,
    ) -> f64 {
        let n = self.n;
        let (rtol, atol) = (self.opts.rtol, self.opts.atol);
        let sk = |y: f64| {
            let s = atol + rtol * y.abs();
            if s > 0.0 {
                s
            } else {
                f64::MIN_POSITIVE
            }
        };
        let (mut dnf, mut dny) = (0.0, 0.0);
        for i in 0..n {
            let s = sk(self.y[i]);
            dnf += (self.k[i] / s) * (self.k[i] / s);
            dny += (self.y[i] / s) * (self.y[i] / s);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        if !(h.is_finite() && h > 0.0) {
            h = 1e-6;
        }
        h = h.min(h_max);
        for i in 0..n {
            self.y_stage[i] = self.y[i] + dir * h * self.k[i];
        }
        sys.rhs(x + dir * h, &self.y_stage, &mut self.k[n..2 * n]);
        stats.n_rhs += 1;
        let mut der2 = 0.0;
        for i in 0..n {
            let d = (self.k[n + i] - self.k[i]) / sk(self.y[i]);
            der2 += d * d;
        }
        let der2 = der2.sqrt() / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(1.0 / 8.0)
        };
        let h = (100.0 * h).min(h1).min(h_max);
        if h.is_finite() && h > 0.0 {
            h
        } else {
            1e-6_f64.min(h_max)
        }
    }
}

/// Stage `s` of the step `x → x + h` from stages `0..s`: `k_s = f(x + c_s h, y + h Σ a_sj k_j)`.
#[allow(clippy::too_many_arguments)]
#[inline]
fn stage_into<S: OdeSystem + ?Sized>(
    sys: &mut S,
    k: &mut [f64],
    y: &[f64],
    y_stage: &mut [f64],
    s: usize,
    x: f64,
    h: f64,
    x_new: f64,
) {
    let n = y.len();
    stage_sum(y_stage, k, A[s], Some((y, h)));
    let xs = if C[s] == 1.0 { x_new } else { x + C[s] * h };
    sys.rhs(xs, y_stage, &mut k[s * n..(s + 1) * n]);
}

/// `out = Σ c_j k_j` over the pairs `(j, c)` of `coef` (k_j the j-th row of `k`, of length
/// `out.len()`), or `out = y + h Σ c_j k_j` with `base = Some((y, h))`. Each component sees
/// the operations `0.0 + c_0 k_0 + c_1 k_1 + …` in that order (the bits of a plain
/// componentwise sum). The common lengths of `coef` (all of DOP853's) run as one fused loop
/// over the components with the number of terms known at compile time ([`stage_sum_fixed`]).
#[inline]
fn stage_sum(out: &mut [f64], k: &[f64], coef: &[(usize, f64)], base: Option<(&[f64], f64)>) {
    match coef.len() {
        1 => stage_sum_fixed::<1>(out, k, coef, base),
        2 => stage_sum_fixed::<2>(out, k, coef, base),
        3 => stage_sum_fixed::<3>(out, k, coef, base),
        4 => stage_sum_fixed::<4>(out, k, coef, base),
        5 => stage_sum_fixed::<5>(out, k, coef, base),
        6 => stage_sum_fixed::<6>(out, k, coef, base),
        7 => stage_sum_fixed::<7>(out, k, coef, base),
        8 => stage_sum_fixed::<8>(out, k, coef, base),
        9 => stage_sum_fixed::<9>(out, k, coef, base),
        10 => stage_sum_fixed::<10>(out, k, coef, base),
        _ => {
            let n = out.len();
            out.fill(0.0);
            for &(j, c) in coef {
                for (o, &kv) in out.iter_mut().zip(&k[j * n..(j + 1) * n]) {
                    *o += c * kv;
                }
            }
            if let Some((y, h)) = base {
                for (o, &yv) in out.iter_mut().zip(y) {
                    *o = yv + h * *o;
                }
            }
        }
    }
}

/// [`stage_sum`] for `M` terms: the rows are sliced to the common length first, so the loop
/// over the components carries no bounds checks and the `M` terms are unrolled.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // index loops over equal-length rows, checks hoisted
fn stage_sum_fixed<const M: usize>(
    out: &mut [f64],
    k: &[f64],
    coef: &[(usize, f64)],
    base: Option<(&[f64], f64)>,
) {
    let n = out.len();
    let c: [f64; M] = std::array::from_fn(|m| coef[m].1);
    let rows: [&[f64]; M] = std::array::from_fn(|m| &k[coef[m].0 * n..][..n]);
    let sum = |i: usize| {
        let mut acc = 0.0;
        for m in 0..M {
            acc += c[m] * rows[m][i];
        }
        acc
    };
    match base {
        Some((y, h)) => {
            let y = &y[..n];
            for i in 0..n {
                out[i] = y[i] + h * sum(i);
            }
        }
        None => {
            for i in 0..n {
                out[i] = sum(i);
            }
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum DenseState {
    Pending,
    Ready,
    NonFinite,
}

/// The dense output of one accepted step, computed on first use: the three extra stages
/// and the `contd8` coefficients.
struct DenseWork<'a> {
    sys: &'a mut dyn OdeSystem,
    k: &'a mut [f64],
    y: &'a [f64],
    y_new: &'a [f64],
    y_stage: &'a mut [f64],
    cont: &'a mut [f64],
    x: f64,
    h: f64,
    x_new: f64,
    n: usize,
    state: DenseState,
    n_rhs: usize,
}

impl DenseWork<'_> {
    /// The coefficients, computing them the first time.
    fn coefficients(&mut self) -> &[f64] {
        if self.state == DenseState::Pending {
            let (n, x, h, x_new) = (self.n, self.x, self.h, self.x_new);
            for s in FSAL + 1..N_STAGES {
                stage_into(&mut *self.sys, self.k, self.y, self.y_stage, s, x, h, x_new);
            }
            self.n_rhs += N_STAGES - FSAL - 1;
            let (k, cont) = (&*self.k, &mut *self.cont);
            for i in 0..n {
                let y0 = self.y[i];
                let ydiff = self.y_new[i] - y0;
                let bspl = h * k[i] - ydiff;
                cont[i] = y0;
                cont[n + i] = ydiff;
                cont[2 * n + i] = bspl;
                cont[3 * n + i] = ydiff - h * k[FSAL * n + i] - bspl;
                for (r, row) in D.iter().enumerate() {
                    let mut acc = 0.0;
                    for (&s, &d) in D_STAGES.iter().zip(row.iter()) {
                        acc += d * k[s * n + i];
                    }
                    cont[(4 + r) * n + i] = h * acc;
                }
            }
            self.state = if all_finite(&k[(FSAL + 1) * n..]) && all_finite(cont) {
                DenseState::Ready
            } else {
                DenseState::NonFinite
            };
        }
        self.cont
    }
}

/// The dense coefficients of a step computed on demand (the observer's view of a
/// [`DenseWork`]; a trait object so that a [`DenseStep`] does not carry its lifetimes).
trait LazyCoefficients {
    fn with_coefficients(&self, f: &mut dyn FnMut(&[f64]));
}

impl LazyCoefficients for std::cell::RefCell<DenseWork<'_>> {
    fn with_coefficients(&self, f: &mut dyn FnMut(&[f64])) {
        let mut w = self.borrow_mut();
        f(w.coefficients());
    }
}

/// Where a [`DenseStep`] takes its coefficients from.
#[derive(Clone, Copy)]
enum Coefficients<'a> {
    /// Computed already (an owned copy).
    Ready(&'a [f64]),
    /// Computed on first use during the observer call.
    Lazy(&'a dyn LazyCoefficients),
}

impl std::fmt::Debug for Coefficients<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Coefficients::Ready(c) => f.debug_tuple("Ready").field(c).finish(),
            Coefficients::Lazy(_) => f.write_str("Lazy"),
        }
    }
}

impl Coefficients<'_> {
    fn with<R>(&self, f: impl FnOnce(&[f64]) -> R) -> R {
        match self {
            Coefficients::Ready(c) => f(c),
            Coefficients::Lazy(l) => {
                let mut f = Some(f);
                let mut out = None;
                l.with_coefficients(&mut |c| {
                    if let Some(g) = f.take() {
                        out = Some(g(c));
                    }
                });
                out.expect("with_coefficients calls its closure exactly once")
            }
        }
    }
}

/// Evaluates the dense output (`contd8` of `dop853.f`) of the step `[x_old, x_old + h]`
/// with coefficients `cont` (8 vectors of length `n`) at `x`.
#[inline]
fn eval_cont(cont: &[f64], n: usize, x_old: f64, h: f64, x: f64, out: &mut [f64]) {
    let s = (x - x_old) / h;
    let s1 = 1.0 - s;
    for (i, o) in out.iter_mut().enumerate().take(n) {
        *o = eval_cont_component(cont, n, s, s1, i);
    }
}

#[inline]
fn eval_cont_component(cont: &[f64], n: usize, s: f64, s1: f64, i: usize) -> f64 {
    let c = |r: usize| cont[r * n + i];
    let conp = c(4) + s * (c(5) + s1 * (c(6) + s * c(7)));
    c(0) + s * (c(1) + s1 * (c(2) + s * (c(3) + s1 * conp)))
}

/// Brent's root finder (R. P. Brent, *Algorithms for Minimization without Derivatives*,
/// 1973, ch. 4): inverse quadratic interpolation and secant steps safeguarded by bisection,
/// on a bracket `[a, b]` with `f(a) f(b) < 0`. Stops when the bracket is below
/// `4 ε |b| + xtol`; the result is clamped to the initial bracket.
fn brent_root(
    mut f: impl FnMut(f64) -> f64,
    a0: f64,
    b0: f64,
    fa0: f64,
    fb0: f64,
    xtol: f64,
) -> f64 {
    let (lo, hi) = (a0.min(b0), a0.max(b0));
    let (mut a, mut b, mut fa, mut fb) = (a0, b0, fa0, fb0);
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            // Keep the root between b and c.
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            // b is the best estimate so far.
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            break;
        }
        if e.abs() < tol || fa.abs() <= fb.abs() {
            d = m;
            e = m;
        } else {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
    }
    if b.is_nan() {
        return 0.5 * (lo + hi);
    }
    b.clamp(lo, hi)
}

/// Dense output of one accepted step (Hairer's 7th-order continuous extension, `contd8`).
///
/// It interpolates on `[x_old, x_old + h]`; [`DenseStep::x_new`] is the end of the step as
/// the run saw it (before `x_old + h` when a terminal event truncated the step).
/// Evaluation outside the step extrapolates the polynomial.
#[derive(Debug, Clone, Copy)]
pub struct DenseStep<'a> {
    x_old: f64,
    h: f64,
    x_new: f64,
    y_new: &'a [f64],
    cont: Coefficients<'a>,
}

impl DenseStep<'_> {
    /// Start of the step.
    pub fn x_old(&self) -> f64 {
        self.x_old
    }
    /// End of the step (the event location for a step truncated by a terminal event).
    pub fn x_new(&self) -> f64 {
        self.x_new
    }
    /// Length (signed) of the underlying Runge–Kutta step.
    pub fn h(&self) -> f64 {
        self.h
    }
    /// Dimension of the state.
    pub fn dim(&self) -> usize {
        self.y_new.len()
    }
    /// The state at [`DenseStep::x_new`].
    pub fn y_new(&self) -> &[f64] {
        self.y_new
    }
    /// Writes the interpolated state at `x` into `out` (the first `min(out.len(), dim)`
    /// components).
    pub fn eval(&self, x: f64, out: &mut [f64]) {
        let n = self.y_new.len();
        self.cont
            .with(|c| eval_cont(c, n, self.x_old, self.h, x, out));
    }
    /// Component `i` of the interpolated state at `x` (NaN if `i >= dim`).
    pub fn eval_component(&self, i: usize, x: f64) -> f64 {
        let n = self.y_new.len();
        if i >= n {
            return f64::NAN;
        }
        let s = (x - self.x_old) / self.h;
        self.cont.with(|c| eval_cont_component(c, n, s, 1.0 - s, i))
    }
    /// An owned copy, to keep after the observer returns.
    pub fn to_owned(&self) -> OwnedDenseStep {
        OwnedDenseStep {
            x_old: self.x_old,
            h: self.h,
            x_new: self.x_new,
            y_new: self.y_new.to_vec(),
            cont: self.cont.with(|c| c.to_vec()),
        }
    }
}

/// An owned copy of a [`DenseStep`] (see there).
#[derive(Debug, Clone, PartialEq)]
pub struct OwnedDenseStep {
    x_old: f64,
    h: f64,
    x_new: f64,
    y_new: Vec<f64>,
    cont: Vec<f64>,
}

impl OwnedDenseStep {
    /// Borrows it as a [`DenseStep`].
    pub fn as_step(&self) -> DenseStep<'_> {
        DenseStep {
            x_old: self.x_old,
            h: self.h,
            x_new: self.x_new,
            y_new: &self.y_new,
            cont: Coefficients::Ready(&self.cont),
        }
    }
    /// Start of the step.
    pub fn x_old(&self) -> f64 {
        self.x_old
    }
    /// End of the step.
    pub fn x_new(&self) -> f64 {
        self.x_new
    }
    /// The state at the end of the step.
    pub fn y_new(&self) -> &[f64] {
        &self.y_new
    }
    /// See [`DenseStep::eval`].
    pub fn eval(&self, x: f64, out: &mut [f64]) {
        self.as_step().eval(x, out)
    }
    /// See [`DenseStep::eval_component`].
    pub fn eval_component(&self, i: usize, x: f64) -> f64 {
        self.as_step().eval_component(i, x)
    }
}

/// All steps of a run, evaluable anywhere in the integrated interval (binary search over
/// steps). Steps must be pushed in integration order, each starting where the previous one
/// ended, all of the same dimension and direction.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DenseSolution {
    n: usize,
    x_old: Vec<f64>,
    h: Vec<f64>,
    x_new: Vec<f64>,
    cont: Vec<f64>,
}

impl DenseSolution {
    /// An empty solution.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a step; a step that does not fit (see [`DenseSolution::try_push`]) is
    /// ignored.
    pub fn push(&mut self, s: &DenseStep) {
        let _ = self.try_push(s);
    }

    /// Appends a step, or says why it does not fit: another dimension, another direction,
    /// or not starting exactly where the last step ended.
    pub fn try_push(&mut self, s: &DenseStep) -> Result<(), OdeError> {
        let n = s.dim();
        if n == 0 || s.cont.with(|c| c.len()) != N_CONT * n {
            return Err(OdeError::InvalidOption(
                "the dense step is empty".to_string(),
            ));
        }
        if let (Some(&last_x), Some(&last_h)) = (self.x_new.last(), self.h.last()) {
            if n != self.n {
                return Err(OdeError::InvalidOption(format!(
                    "the step has dimension {n}, the solution {}",
                    self.n
                )));
            }
            if s.h.signum() != last_h.signum() {
                return Err(OdeError::InvalidOption(
                    "the step goes in the other direction".to_string(),
                ));
            }
            if s.x_old != last_x {
                return Err(OdeError::InvalidOption(format!(
                    "the step starts at x = {} but the solution ends at x = {last_x}",
                    s.x_old
                )));
            }
        }
        self.n = n;
        self.x_old.push(s.x_old);
        self.h.push(s.h);
        self.x_new.push(s.x_new);
        s.cont.with(|c| self.cont.extend_from_slice(c));
        Ok(())
    }

    /// Index of the step containing `x`, if any.
    fn locate(&self, x: f64) -> Option<usize> {
        let (lo, hi) = self.x_range();
        if !(x >= lo && x <= hi) {
            return None;
        }
        let dir = self.h[0].signum();
        let k = self.x_new.partition_point(|&xn| (xn - x) * dir < 0.0);
        (k < self.x_new.len()).then_some(k)
    }

    /// Writes the state at `x` into `out`; `None` if `x` is outside [`DenseSolution::x_range`]
    /// or `out.len()` is not the dimension.
    pub fn eval(&self, x: f64, out: &mut [f64]) -> Option<()> {
        if out.len() != self.n {
            return None;
        }
        let k = self.locate(x)?;
        let n = self.n;
        eval_cont(
            &self.cont[k * N_CONT * n..(k + 1) * N_CONT * n],
            n,
            self.x_old[k],
            self.h[k],
            x,
            out,
        );
        Some(())
    }

    /// Component `i` of the state at `x`; `None` outside the range or for `i >= dim`.
    pub fn eval_component(&self, i: usize, x: f64) -> Option<f64> {
        if i >= self.n {
            return None;
        }
        let k = self.locate(x)?;
        let n = self.n;
        let s = (x - self.x_old[k]) / self.h[k];
        Some(eval_cont_component(
            &self.cont[k * N_CONT * n..(k + 1) * N_CONT * n],
            n,
            s,
            1.0 - s,
            i,
        ))
    }

    /// `(min, max)` of the covered interval (whatever the direction of integration);
    /// `(NaN, NaN)` when empty.
    pub fn x_range(&self) -> (f64, f64) {
        match (self.x_old.first(), self.x_new.last()) {
            (Some(&a), Some(&b)) => (a.min(b), a.max(b)),
            _ => (f64::NAN, f64::NAN),
        }
    }

    /// Number of steps stored.
    pub fn n_steps(&self) -> usize {
        self.x_old.len()
    }

    /// Dimension of the state (0 when empty).
    pub fn dim(&self) -> usize {
        self.n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brent on a smooth function with a simple root: converges to the root within a few
    /// ulps (tolerance 4 ε |x| + xtol with xtol = ε).
    #[test]
    fn brent_finds_roots() {
        let mut calls = 0;
        let r = brent_root(
            |x| {
                calls += 1;
                x.cos()
            },
            0.0,
            3.0,
            1.0,
            3.0_f64.cos(),
            f64::EPSILON,
        );
        assert!((r - std::f64::consts::FRAC_PI_2).abs() < 1e-15, "{r}");
        assert!(calls < 20, "{calls} evaluations");
        // A steep, badly scaled function, reversed bracket.
        let f = |x: f64| (x - 0.3).powi(3) * 1e6;
        let r = brent_root(f, 1.0, -1.0, f(1.0), f(-1.0), f64::EPSILON);
        // Triple root: |f| below rounding within ~1e-7 of the root, but the bracket still
        // shrinks to ulps around a sign change of the computed f.
        assert!((r - 0.3).abs() < 1e-6, "{r}");
    }

    /// The interpolant of a step reproduces the step's ends: s = 0 exactly, s = 1 up to the
    /// rounding of y + (y_new − y).
    #[test]
    fn dense_step_ends() {
        let mut sys = super::super::from_fn(2, |_x, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -y[0];
        });
        let mut solver = Dop853::new(Dop853Options::default());
        let mut worst: f64 = 0.0;
        solver
            .solve(&mut sys, 0.0, &[1.0, 0.0], 3.0, &mut [], |st| {
                let mut a = [0.0; 2];
                st.eval(st.x_new(), &mut a);
                worst = worst.max((a[0] - st.y_new()[0]).abs());
                worst = worst.max((a[1] - st.y_new()[1]).abs());
                Control::Continue
            })
            .unwrap();
        assert!(worst < 1e-15, "{worst}");
    }
}

//! Runs of a problem: the integrator chosen and set up from a problem's `[integrate]`
//! defaults and the options given, the trajectory sampled with its invariants.
//!
//! [`simulate`] integrates a chain (fbtop), a period-N chain (fbx)/(perN), a top (Bog2) or a
//! satellite (Bel) with DOP853 (adaptive), RK4 (fixed step), the Lie–Poisson splittings of a
//! top (orders 2, 4, 6, 8) or the isospectral methods of a chain with α = 0 (orders 4, 8), and
//! continues a chain past real poles on request ([`crate::painleve`]).
//!
//! ```
//! use dressing::{simulate, RunSettings};
//! let p = dressing::problem::from_toml(
//!     "[top]\nJ = [1, 0.5]\nOmega = [[0, 1], [-1, 0]]\nP = [[-1, 0], [0, 1]]\n",
//! ).unwrap();
//! let run = simulate(&p, &RunSettings { x_end: Some(2.0), ..Default::default() }).unwrap();
//! assert!(run.trajectory.stop.is_none());
//! assert!(run.trajectory.max_rel_drift() < 1e-9);
//! ```

use crate::painleve::Continuation;
use crate::splitting::{ChainIsospectral, IsospectralOrder, SplittingOrder, TopSplitting};
use crate::system::{Problem, RunSettings, System};
use crate::trajectory::{
    run_past_poles, run_stepper_with_progress, run_with_progress, Method, RunSpec, RunSpecError,
    Trajectory,
};
use num_complex::Complex64;

/// Where a setting came from: the options of the run, or the problem's `[integrate]` table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Origin {
    /// [`RunSettings`].
    Options,
    /// The problem's `[integrate]` defaults.
    Problem,
}

/// Errors of [`simulate`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimulateError {
    /// A setting (`name` as in [`RunSettings`]) that cannot be used.
    #[error("{message}")]
    Setting {
        /// Which setting.
        name: &'static str,
        /// Where it came from.
        origin: Origin,
        /// What is wrong.
        message: String,
    },
    /// The system cannot be set up for the method (`field` names the problem's field).
    #[error("{message}")]
    System {
        /// The field of the problem concerned.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
    /// A potential is not a system to integrate.
    #[error(
        "simulate integrates a [chain], [top] or [satellite]; a [potential] table describes an \
         operator: compute its spectrum or its discrete levels instead"
    )]
    NotASystem,
    /// The continuation past poles could not start.
    #[error("{0}")]
    Continuation(String),
    /// The run could not start (an initial state that does not fit the system).
    #[error(transparent)]
    Run(#[from] crate::trajectory::RunSpecError),
}

/// A run: the sampled trajectory with its invariants, and what it was.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The trajectory (states and invariants at the output points; an early stop keeps what
    /// was computed and says why in `trajectory.stop`).
    pub trajectory: Trajectory,
    /// The run as done (interval, method, output spacing).
    pub spec: RunSpec,
    /// The system, in words.
    pub system: &'static str,
    /// The dimension d.
    pub dim: usize,
    /// Whether the state is complex (columns are re/im pairs).
    pub complex: bool,
    /// The poles crossed, for a chain continued past them.
    pub continuation: Option<Continuation>,
}

impl Simulation {
    /// Why the run stopped before x_end, if it did (the integration, or the continuation).
    pub fn stop_message(&self) -> Option<String> {
        match (
            &self.trajectory.stop,
            self.continuation.as_ref().and_then(|c| c.stop.as_ref()),
        ) {
            (Some(e), _) => Some(e.to_string()),
            (None, Some(e)) => Some(e.to_string()),
            _ => None,
        }
    }

    /// The method in words.
    pub fn method_name(&self) -> String {
        match self.spec.method {
            Method::Dop853 { rtol, atol } => format!("dop853 (rtol {rtol:e}, atol {atol:e})"),
            Method::Rk4 { step } => format!("rk4 (step {step:e})"),
            Method::Splitting { order, step } => {
                format!("Lie–Poisson splitting of order {order} (step {step:e})")
            }
            Method::Isospectral { order, step } => {
                format!("isospectral method of order {order} (step {step:e})")
            }
        }
    }
}

/// The value of a setting and where it came from.
fn pick<T: Clone>(given: &Option<T>, default: &Option<T>) -> (Option<T>, Origin) {
    match (given, default) {
        (Some(v), _) => (Some(v.clone()), Origin::Options),
        (None, d) => (d.clone(), Origin::Problem),
    }
}

/// The run spec from the options over the problem's defaults (method, tolerances, steps,
/// interval, output spacing), validated.
pub fn run_spec(problem: &Problem, opts: &RunSettings) -> Result<RunSpec, SimulateError> {
    let it = &problem.integrate;
    let x_start = opts.x_start.or(it.x_start).unwrap_or(0.0);
    let x_end = opts.x_end.or(it.x_end).unwrap_or(10.0);
    let (method_name, method_origin) = pick(&opts.method, &it.method);
    let method_name = method_name.unwrap_or_else(|| "dop853".into());
    let step = opts.step.or(it.step);
    let lower = method_name.to_ascii_lowercase();
    let method = match lower.as_str() {
        "dop853" => Method::Dop853 {
            rtol: opts.rtol.or(it.rtol).unwrap_or(1e-12),
            atol: opts.atol.or(it.atol).unwrap_or(1e-14),
        },
        "rk4" => Method::Rk4 {
            step: step.unwrap_or(1e-3),
        },
        "strang" | "split2" | "split4" | "split6" | "split8" => Method::Splitting {
            order: if lower == "strang" {
                2
            } else {
                lower[5..].parse().expect("one digit")
            },
            step: step.unwrap_or(1e-2),
        },
        "isospectral4" | "isospectral8" => Method::Isospectral {
            order: lower[11..].parse().expect("one digit"),
            step: step.unwrap_or(1e-2),
        },
        other => {
            return Err(SimulateError::Setting {
                name: "method",
                origin: method_origin,
                message: format!(
                    "unknown method \"{other}\"; the methods are dop853, rk4, the Lie–Poisson \
                     splittings of the top strang (= split2), split4, split6, split8, and the \
                     isospectral methods of the chain with alpha = 0 isospectral4, isospectral8"
                ),
            })
        }
    };
    let output_step = opts
        .output_step
        .or(it.output_step)
        .unwrap_or((x_end - x_start).abs() / 100.0);
    let (given_steps, _) = pick(&opts.max_steps, &it.max_steps);
    let max_steps = given_steps.unwrap_or_else(|| default_max_steps(&problem.system));
    let spec = RunSpec {
        x_start,
        x_end,
        method,
        output_step,
        max_steps,
    };
    spec.validate().map_err(|e| {
        // name the setting the offending number came from
        let (given, name) = match e {
            RunSpecError::NonFinite("x_start") => (opts.x_start.is_some(), "x_start"),
            RunSpecError::NonFinite(_) | RunSpecError::EmptyInterval(_) => {
                (opts.x_end.is_some(), "x_end")
            }
            RunSpecError::Tolerance { name: "rtol", .. } => (opts.rtol.is_some(), "rtol"),
            RunSpecError::Tolerance { .. } => (opts.atol.is_some(), "atol"),
            RunSpecError::StepUnderflow { .. } => (opts.step.is_some(), "step"),
            RunSpecError::OutputStep(_) => (opts.output_step.is_some(), "output_step"),
            RunSpecError::MaxStepsZero => (opts.max_steps.is_some(), "max_steps"),
            // a fixed step that needs more steps than the limit: the step is what to change
            // unless the limit was given
            RunSpecError::TooManySteps { .. } => {
                if opts.max_steps.or(it.max_steps).is_some() {
                    (opts.max_steps.is_some(), "max_steps")
                } else {
                    (opts.step.is_some(), "step")
                }
            }
            // (validate checks the numbers of the spec only, never a state)
            _ => return SimulateError::Run(e),
        };
        SimulateError::Setting {
            name,
            origin: if given {
                Origin::Options
            } else {
                Origin::Problem
            },
            message: e.to_string(),
        }
    })?;
    Ok(spec)
}

/// The default step limit of a problem's system: [`crate::limits::default_max_steps`] of its
/// dimension (for a period-N chain, N·d).
pub fn default_max_steps(system: &System) -> usize {
    let d = match system {
        System::Periodic(c, ..) => c.period() * c.dim(),
        s => s.dim(),
    };
    crate::limits::default_max_steps(d)
}

fn is_complex_chain(c: &[Complex64], alpha: Complex64, y0: &[f64]) -> bool {
    alpha.im != 0.0
        || c.iter().any(|z| z.im != 0.0)
        || y0.iter().skip(1).step_by(2).any(|v| *v != 0.0)
}

/// Integrate the problem (module documentation). An early stop (a blow-up, a step-size
/// underflow) is not an error: the trajectory keeps what was computed and says why
/// ([`Simulation::stop_message`]).
pub fn simulate(problem: &Problem, opts: &RunSettings) -> Result<Simulation, SimulateError> {
    simulate_with_progress(problem, opts, &mut |_| {})
}

/// [`simulate`], calling `progress` with the fraction of the interval done (0 to 1) as the
/// run goes (after every step of DOP853 and RK4, at every output point of the fixed-step
/// structure-preserving methods; a continuation past poles reports only its end).
pub fn simulate_with_progress(
    problem: &Problem,
    opts: &RunSettings,
    progress: &mut dyn FnMut(f64),
) -> Result<Simulation, SimulateError> {
    let spec = run_spec(problem, opts)?;
    let (pp, pp_origin) = pick(&opts.past_poles, &problem.integrate.past_poles);
    let past_poles = pp.unwrap_or(false);
    let (_, method_origin) = pick(&opts.method, &problem.integrate.method);
    let method_error = |message: &str| SimulateError::Setting {
        name: "method",
        origin: method_origin,
        message: message.to_string(),
    };
    if past_poles {
        let err = |what: &str| SimulateError::Setting {
            name: "past_poles",
            origin: pp_origin,
            message: format!("continuing past poles {what}"),
        };
        if !matches!(problem.system, System::Chain(..)) {
            return Err(err(
                "applies to a period-one [chain] (its α ≠ 0 solutions are meromorphic)",
            ));
        }
        if !matches!(spec.method, Method::Dop853 { .. }) || spec.x_end <= spec.x_start {
            return Err(err(
                "integrates with dop853 from x_start forward to x_end > x_start",
            ));
        }
    }
    let kind = problem.system.kind();
    let dim = problem.system.dim();
    let mut continuation = None;
    let (trajectory, complex) =
        match problem.system.clone() {
            System::Chain(ch, s) if matches!(spec.method, Method::Isospectral { .. }) => {
                let Method::Isospectral { order, .. } = spec.method else {
                    unreachable!("matched above")
                };
                if ch.alpha() != Complex64::new(0.0, 0.0) {
                    return Err(method_error(
                    "the isospectral methods need alpha = 0 (B' = [B, F] with the Lax form (lax2))",
                ));
                }
                let y0 = s.pack();
                let complex =
                    is_complex_chain(&ch.c().iter().copied().collect::<Vec<_>>(), ch.alpha(), &y0);
                let ord = IsospectralOrder::from_order(order)
                    .map_err(|e| method_error(&e.to_string()))?;
                let mut stepper =
                    ChainIsospectral::new(ch.c().clone(), ch.alpha(), ord).map_err(|e| {
                        SimulateError::System {
                            field: "chain.C",
                            message: e.to_string(),
                        }
                    })?;
                let traj = run_stepper_with_progress(
                    &ch,
                    &y0,
                    &spec,
                    &mut |y, x0, h, n, every, obs| stepper.integrate_every(y, x0, h, n, every, obs),
                    progress,
                )?;
                (traj, complex)
            }
            System::Top(top, s) if matches!(spec.method, Method::Splitting { .. }) => {
                let Method::Splitting { order, .. } = spec.method else {
                    unreachable!("matched above")
                };
                let ord =
                    SplittingOrder::from_order(order).map_err(|e| method_error(&e.to_string()))?;
                let mut stepper = TopSplitting::new(top.j().to_vec(), ord, top.with_frame())
                    .map_err(|e| SimulateError::System {
                        field: "top.J",
                        message: e.to_string(),
                    })?;
                let y0 = top.pack(&s);
                let traj = run_stepper_with_progress(
                    &top,
                    &y0,
                    &spec,
                    &mut |y, x0, h, n, every, obs| stepper.integrate_every(y, x0, h, n, every, obs),
                    progress,
                )?;
                (traj, false)
            }
            _ if matches!(
                spec.method,
                Method::Splitting { .. } | Method::Isospectral { .. }
            ) =>
            {
                return Err(method_error(
                    "the splitting methods (strang, split4/6/8) apply to a [top], the isospectral \
                 methods (isospectral4/8) to a [chain] with alpha = 0",
                ));
            }
            System::Chain(mut ch, s) if past_poles => {
                let y0 = s.pack();
                let complex =
                    is_complex_chain(&ch.c().iter().copied().collect::<Vec<_>>(), ch.alpha(), &y0);
                // (the state checked as for the other runs, with the same errors)
                crate::trajectory::check_state(&ch, &y0, &spec)?;
                let (traj, cont) = run_past_poles(&mut ch, &y0, &spec)
                    .map_err(|e| SimulateError::Continuation(e.to_string()))?;
                continuation = Some(cont);
                (traj, complex)
            }
            System::Chain(mut ch, s) => {
                let y0 = s.pack();
                let complex =
                    is_complex_chain(&ch.c().iter().copied().collect::<Vec<_>>(), ch.alpha(), &y0);
                (run_with_progress(&mut ch, &y0, &spec, progress)?, complex)
            }
            System::Periodic(mut ch, fs, bs) => {
                let y0 = ch.pack(&fs, &bs);
                let c: Vec<Complex64> = ch.c().iter().copied().collect();
                let complex = is_complex_chain(&c, ch.alpha(), &y0);
                (run_with_progress(&mut ch, &y0, &spec, progress)?, complex)
            }
            System::Top(mut top, s) => {
                let y0 = top.pack(&s);
                (run_with_progress(&mut top, &y0, &spec, progress)?, false)
            }
            System::Satellite(mut sat, s) => {
                let y0 = sat.pack(&s);
                (run_with_progress(&mut sat, &y0, &spec, progress)?, false)
            }
            System::Potential(_) => return Err(SimulateError::NotASystem),
        };
    Ok(Simulation {
        trajectory,
        spec,
        system: kind,
        dim,
        complex,
        continuation,
    })
}

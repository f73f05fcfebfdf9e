//! `dressing simulate PROBLEM.toml`: integrate a chain, a top or a satellite.

use crate::error::UserError;
use crate::figures::write_picture;
use crate::load;
use crate::output::{csv_num, json_num, write_atomic};
use dressing::pictures::RunPicture;
use dressing::simulate::{Origin, SimulateError, Simulation};
use dressing::trajectory::{RunSpec, Trajectory};
use dressing::RunSettings;
use num_complex::Complex64;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

/// Options of `simulate` from the command line (each overrides the file's `[integrate]`).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct SimulateArgs {
    /// The problem file (TOML).
    pub problem: PathBuf,
    /// Write the trajectory as CSV to this file.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the summary as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Start of the interval [default: 0].
    #[arg(long, allow_hyphen_values = true)]
    pub x_start: Option<f64>,
    /// End of the interval [default: 10].
    #[arg(long, allow_hyphen_values = true)]
    pub x_end: Option<f64>,
    /// Integrator: dop853 (adaptive), rk4 (fixed step), the Lie–Poisson splittings of a top
    /// strang (= split2), split4, split6, split8, or the isospectral methods of a chain with
    /// alpha = 0 isospectral4, isospectral8 [default: dop853].
    #[arg(long)]
    pub method: Option<String>,
    /// Relative tolerance of dop853 [default: 1e-12].
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Absolute tolerance of dop853 [default: 1e-14].
    #[arg(long)]
    pub atol: Option<f64>,
    /// Step of rk4 [default: 1e-3].
    #[arg(long)]
    pub step: Option<f64>,
    /// Spacing of output points [default: (x_end - x_start)/100].
    #[arg(long)]
    pub dx: Option<f64>,
    /// Continue a [chain] past real poles (α ≠ 0, Painlevé reductions) by semicircular
    /// detours in the complex x-plane, instead of stopping at the first one (dop853, forward
    /// runs only).
    #[arg(long)]
    pub past_poles: bool,
    /// Draw the state components against x and the relative drift of every invariant (log
    /// scale) into this file (.svg, or .png at twice the resolution); poles crossed are marked
    /// and the lines broken there.
    #[arg(long, value_name = "FILE.svg|png")]
    pub plot: Option<PathBuf>,
    /// Largest number of steps [default: 8e6/d³ between 1e4 and 1e6, a few seconds of work
    /// for a system of dimension d]; a run that needs more stops there and says so.
    #[arg(long)]
    pub max_steps: Option<usize>,
}

impl SimulateArgs {
    /// The settings given on the command line.
    fn options(&self) -> RunSettings {
        RunSettings {
            x_start: self.x_start,
            x_end: self.x_end,
            method: self.method.clone(),
            rtol: self.rtol,
            atol: self.atol,
            step: self.step,
            output_step: self.dx,
            past_poles: self.past_poles.then_some(true),
            max_steps: self.max_steps,
        }
    }
}

/// A library error as a paragraph naming the command-line option or the file's field.
fn user_error(args: &SimulateArgs, e: SimulateError) -> UserError {
    match e {
        SimulateError::Setting {
            name,
            origin,
            message,
        } => match origin {
            Origin::Options => {
                let flag = match name {
                    "output_step" => "--dx".to_string(),
                    n => format!("--{}", n.replace('_', "-")),
                };
                if name == "past_poles" {
                    // "--past-poles applies to …", as a sentence about the flag
                    UserError::usage(message.replacen("continuing past poles", "--past-poles", 1))
                } else {
                    UserError {
                        file: None,
                        field: Some(flag),
                        // (the library names the setting; here it is an option)
                        message: message.replace("raise max_steps", "raise --max-steps"),
                    }
                }
            }
            Origin::Problem => {
                UserError::field(&args.problem, &format!("integrate.{name}"), message)
            }
        },
        SimulateError::System { field, message } => UserError::field(&args.problem, field, message),
        e => UserError::file(&args.problem, e),
    }
}

/// Run the command; returns the text for stdout, or an error paragraph (exit status 2).
pub fn simulate(args: &SimulateArgs) -> Result<String, UserError> {
    if let Some(out) = &args.out {
        crate::output::check_not_input(out, &[&args.problem])?;
    }
    let prob = load::load(&args.problem)?;
    let t0 = Instant::now();
    let bar = crate::progress::Bar::new("simulate");
    let mut shown = 0usize;
    let run = dressing::simulate::simulate_with_progress(&prob, &args.options(), &mut |f| {
        // (the bar in permille, redrawn only when that changes)
        let permille = (f.clamp(0.0, 1.0) * 1000.0) as usize;
        if permille != shown {
            shown = permille;
            bar.set(permille, 1000);
        }
    });
    bar.finish();
    let run = run.map_err(|e| user_error(args, e))?;
    let elapsed = t0.elapsed().as_secs_f64();
    let (traj, spec, complex) = (&run.trajectory, &run.spec, run.complex);
    let (kind, dim) = (run.system, run.dim);
    let pic = dressing::pictures::run_picture(&run);
    if let Some(out) = &args.out {
        write_atomic(out, csv(traj, complex, &pic).as_bytes())?;
    }
    if let Some(path) = &args.plot {
        let title = prob.title.clone().unwrap_or_else(|| kind.to_string());
        write_picture(path, &crate::plot::run_figure(&title, &run, &pic))?;
    }
    let summary = if args.json {
        let mut v = summary_json(&run, elapsed, args);
        v["title"] = json!(prob.title);
        if let Some(c) = &run.continuation {
            v["poles"] = json!(c
                .poles
                .iter()
                .map(
                    |p| json!({"x": json_num(p.pole), "order": json_num(p.order),
                                "detour_center": json_num(p.center),
                                "radius": json_num(p.radius),
                                "detour": if p.upper { "upper" } else { "lower" }})
                )
                .collect::<Vec<_>>());
        }
        serde_json::to_string(&v).expect("JSON of plain values") + "\n"
    } else {
        let head = prob
            .title
            .as_ref()
            .map(|t| format!("{t}\n"))
            .unwrap_or_default();
        let mut text = head
            + &summary_text(
                traj,
                kind,
                dim,
                &run.method_name(),
                spec,
                complex,
                elapsed,
                args,
            );
        if let Some(c) = &run.continuation {
            text += &format!(
                "poles crossed by semicircular detours in the complex x-plane: {}\n",
                c.poles.len()
            );
            for p in &c.poles {
                text += &format!(
                    "  pole at x ≈ {:.6} (order ≈ {:.2}, from the growth before it): detour of \
                     radius {} about {:.6}, {} half-plane\n",
                    p.pole,
                    p.order,
                    p.radius,
                    p.center,
                    if p.upper { "upper" } else { "lower" }
                );
            }
        }
        text
    };
    if let Some(e) = run.stop_message() {
        let kept = match &args.out {
            Some(p) => format!(
                "The {} output points computed before that were written to {}.",
                traj.xs.len(),
                p.display()
            ),
            None => format!(
                "{} output points were computed before that (use --out FILE to keep them).",
                traj.xs.len()
            ),
        };
        // the summary of what was computed still goes to stdout, before the error paragraph
        print!("{summary}");
        let hint = if stopped_by_step_limit(&run) {
            let given = args.max_steps.is_some() || prob.integrate.max_steps.is_some();
            format!(
                " The limit was {} steps ({}); raise it with --max-steps N (or max_steps = N \
                 in [integrate]), or shorten the interval.",
                run.spec.max_steps,
                if given {
                    "as given"
                } else {
                    "the default for this dimension, a few seconds of work"
                }
            )
        } else {
            String::new()
        };
        return Err(UserError {
            file: Some(args.problem.clone()),
            field: None,
            message: format!("the integration stopped early: {e}. {kept}{hint}"),
        });
    }
    Ok(summary)
}

/// Whether the run (or its continuation past poles) stopped at the step limit.
fn stopped_by_step_limit(run: &Simulation) -> bool {
    use dressing::ode::OdeError;
    matches!(run.trajectory.stop, Some(OdeError::TooManySteps { .. }))
        || matches!(
            run.continuation.as_ref().and_then(|c| c.stop.as_ref()),
            Some(dressing::painleve::PainleveError::Ode(
                OdeError::TooManySteps { .. }
            ))
        )
}

/// Names of the invariant columns: real systems one per invariant, complex ones re/im pairs.
fn invariant_names(traj: &Trajectory, complex: bool) -> Vec<String> {
    let mut v = Vec::new();
    for i in &traj.initial {
        if complex {
            v.push(format!("Re {}", i.name));
            v.push(format!("Im {}", i.name));
        } else {
            v.push(i.name.clone());
        }
    }
    v
}

fn invariant_values(vals: &[Complex64], complex: bool) -> Vec<f64> {
    let mut v = Vec::new();
    for z in vals {
        v.push(z.re);
        if complex {
            v.push(z.im);
        }
    }
    v
}

/// The trajectory as CSV; a pole crossed is a row with its position x and every other field
/// empty (the solution is infinite there: plotting programs break the lines at it).
fn csv(traj: &Trajectory, complex: bool, pic: &RunPicture) -> String {
    let mut s = String::from("x");
    for n in traj
        .coordinate_names
        .iter()
        .chain(&invariant_names(traj, complex))
    {
        s.push(',');
        s.push_str(n);
    }
    s.push('\n');
    let columns = traj.coordinate_names.len() + invariant_names(traj, complex).len();
    let mut breaks = pic
        .stretches
        .iter()
        .skip(1)
        .map(|r| r.start)
        .zip(&pic.poles)
        .peekable();
    for (i, ((x, y), inv)) in traj
        .xs
        .iter()
        .zip(&traj.states)
        .zip(&traj.invariants)
        .enumerate()
    {
        if let Some((_, pole)) = breaks.next_if(|(start, _)| *start == i) {
            s.push_str(&csv_num(*pole));
            s.push_str(&",".repeat(columns));
            s.push('\n');
        }
        s.push_str(&csv_num(*x));
        for v in y.iter().chain(&invariant_values(inv, complex)) {
            s.push(',');
            s.push_str(&csv_num(*v));
        }
        s.push('\n');
    }
    s
}

fn summary_json(run: &Simulation, elapsed: f64, args: &SimulateArgs) -> serde_json::Value {
    let (traj, spec, complex) = (&run.trajectory, &run.spec, run.complex);
    let nums = |v: Vec<f64>| v.into_iter().map(json_num).collect::<Vec<_>>();
    let init: Vec<Complex64> = traj.initial.iter().map(|i| i.value).collect();
    json!({
        "problem": args.problem.display().to_string(),
        "system": run.system,
        "dimension": run.dim,
        "method": run.method_name(),
        "x_start": json_num(spec.x_start),
        "x_end": json_num(spec.x_end),
        "x_reached": json_num(traj.x_reached),
        "status": if traj.stop.is_some() { "stopped" } else { "completed" },
        "stop_reason": traj.stop.as_ref().map(|e| e.to_string()),
        "steps": traj.stats.steps,
        "rhs_evaluations": (traj.stats.rhs_evals > 0).then_some(traj.stats.rhs_evals),
        "rejected_steps": traj.stats.rejected,
        "output_points": traj.xs.len(),
        "output": args.out.as_ref().map(|p| p.display().to_string()),
        "plot": args.plot.as_ref().map(|p| p.display().to_string()),
        "elapsed_s": json_num(elapsed),
        // the state at the last output point (x_reached), every digit, named as the CSV columns
        "final_state": {
            "x": traj.xs.last().copied().map(json_num),
            "names": traj.coordinate_names,
            "values": traj.states.last().map(|y| nums(y.clone())),
        },
        "invariants": {
            "names": invariant_names(traj, complex),
            "initial": nums(invariant_values(&init, complex)),
            "final": nums(invariant_values(traj.final_invariants(), complex)),
            "max_rel_drift": nums(
                traj.max_drift_each.iter().flat_map(|d| if complex { vec![*d, *d] } else { vec![*d] }).collect()
            ),
            "max_drift_vs_terms": nums(
                traj.max_drift_vs_terms_each.iter().flat_map(|d| if complex { vec![*d, *d] } else { vec![*d] }).collect()
            ),
        },
        "max_rel_drift": json_num(traj.max_rel_drift()),
    })
}

/// A number for the text summary: 13 significant digits, which the computed invariants carry
/// (their round-off is ~1e-14 of their scale); the JSON summary has every digit.
fn fmt_num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.12e}")
    } else {
        "not finite".into()
    }
}

#[allow(clippy::too_many_arguments)]
fn summary_text(
    traj: &Trajectory,
    kind: &str,
    dim: usize,
    method: &str,
    spec: &RunSpec,
    complex: bool,
    elapsed: f64,
    args: &SimulateArgs,
) -> String {
    let mut s = String::new();
    s += &format!("{kind}, d = {dim}, {method}\n");
    // (a continuation past poles does not count right-hand sides)
    let rhs = if traj.stats.rhs_evals > 0 {
        format!(", {} right-hand sides", traj.stats.rhs_evals)
    } else {
        String::new()
    };
    s += &format!(
        "x from {} to {}{}: {} steps{rhs}, {:.3} s\n",
        spec.x_start,
        traj.x_reached,
        if traj.stop.is_some() {
            " (stopped early)"
        } else {
            ""
        },
        traj.stats.steps,
        elapsed
    );
    if let Some(p) = &args.out {
        s += &format!(
            "trajectory: {} points written to {}\n",
            traj.xs.len(),
            p.display()
        );
    }
    if let Some(p) = &args.plot {
        s += &format!("states and drifts drawn in {}\n", p.display());
    }
    let names = invariant_names(traj, complex);
    let init: Vec<Complex64> = traj.initial.iter().map(|i| i.value).collect();
    let a = invariant_values(&init, complex);
    let b = invariant_values(traj.final_invariants(), complex);
    let w = names
        .iter()
        .map(|n| n.chars().count())
        .max()
        .unwrap_or(9)
        .max(9);
    s += &format!(
        "{:<w$}  {:>22}  {:>22}  {:>9}  {:>9}\n",
        "invariant", "initial", "final", "max drift", "vs terms"
    );
    for (k, n) in names.iter().enumerate() {
        let i = if complex { k / 2 } else { k };
        s += &format!(
            "{n:<w$}  {:>22}  {:>22}  {:>9.2e}  {:>9.2e}\n",
            fmt_num(a[k]),
            fmt_num(b[k]),
            traj.max_drift_each[i],
            traj.max_drift_vs_terms_each[i]
        );
    }
    s += &format!(
        "largest relative drift of any invariant: {:.2e} (relative to the size of its terms: \
         {:.2e})\n",
        traj.max_rel_drift(),
        traj.max_drift_vs_terms_each
            .iter()
            .cloned()
            .fold(0.0, dressing::linalg::nan_max)
    );
    s
}

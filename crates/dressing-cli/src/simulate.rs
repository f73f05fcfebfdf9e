//! `dressing simulate PROBLEM.toml`: integrate a chain, a top or a satellite.

use crate::error::UserError;
use crate::load::{self, System};
use crate::output::{csv_num, json_num, write_atomic};
use dressing::painleve::Continuation;
use dressing::splitting::{ChainIsospectral, IsospectralOrder, SplittingOrder, TopSplitting};
use dressing::trajectory::{run, run_past_poles, run_stepper, Method, RunSpec, Trajectory};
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
}

fn spec_from(args: &SimulateArgs, prob: &load::Problem) -> Result<RunSpec, UserError> {
    let it = &prob.integrate;
    let file = &args.problem;
    let x_start = args.x_start.or(it.x_start).unwrap_or(0.0);
    let x_end = args.x_end.or(it.x_end).unwrap_or(10.0);
    let method_name = args
        .method
        .clone()
        .or(it.method.clone())
        .unwrap_or_else(|| "dop853".into());
    let step = args.step.or(it.step);
    let lower = method_name.to_ascii_lowercase();
    let method = match lower.as_str() {
        "dop853" => Method::Dop853 {
            rtol: args.rtol.or(it.rtol).unwrap_or(1e-12),
            atol: args.atol.or(it.atol).unwrap_or(1e-14),
        },
        "rk4" => Method::Rk4 {
            step: step.unwrap_or(1e-3),
        },
        "strang" | "split2" | "split4" | "split6" | "split8" => Method::Splitting {
            order: if lower == "strang" {
                2
            } else {
                lower[5..].parse().expect("digit")
            },
            step: step.unwrap_or(1e-2),
        },
        "isospectral4" | "isospectral8" => Method::Isospectral {
            order: lower[11..].parse().expect("digit"),
            step: step.unwrap_or(1e-2),
        },
        other => {
            let e = format!(
                "unknown method \"{other}\"; the methods are dop853, rk4, the Lie–Poisson \
                 splittings of the top strang (= split2), split4, split6, split8, and the \
                 isospectral methods of the chain with alpha = 0 isospectral4, isospectral8"
            );
            return Err(if args.method.is_some() {
                UserError::usage(e)
            } else {
                UserError::field(file, "integrate.method", e)
            });
        }
    };
    let output_step = args
        .dx
        .or(it.output_step)
        .unwrap_or((x_end - x_start).abs() / 100.0);
    let spec = RunSpec {
        x_start,
        x_end,
        method,
        output_step,
    };
    spec.validate().map_err(|e| {
        use dressing::trajectory::RunSpecError as E;
        // name the option where the offending number came from: the command line or the file
        let (cli_given, name) = match e {
            E::NonFinite("x_start") => (args.x_start.is_some(), "x_start"),
            E::NonFinite(_) | E::EmptyInterval(_) => (args.x_end.is_some(), "x_end"),
            E::Tolerance { name: "rtol", .. } => (args.rtol.is_some(), "rtol"),
            E::Tolerance { .. } => (args.atol.is_some(), "atol"),
            E::StepUnderflow { .. } => (args.step.is_some(), "step"),
            E::OutputStep(_) => (args.dx.is_some(), "output_step"),
        };
        if cli_given {
            let flag = match name {
                "output_step" => "--dx".to_string(),
                n => format!("--{}", n.replace('_', "-")),
            };
            UserError {
                file: None,
                field: Some(flag),
                message: e.to_string(),
            }
        } else {
            UserError::field(file, &format!("integrate.{name}"), e)
        }
    })?;
    Ok(spec)
}

/// Run the command; returns the text for stdout, or an error paragraph (exit status 2).
pub fn simulate(args: &SimulateArgs) -> Result<String, UserError> {
    let prob = load::load(&args.problem)?;
    let spec = spec_from(args, &prob)?;
    let t0 = Instant::now();
    let mut continuation: Option<Continuation> = None;
    let past_poles = args.past_poles || prob.integrate.past_poles.unwrap_or(false);
    if past_poles {
        if !matches!(prob.system, System::Chain(..)) {
            return Err(past_poles_error(
                args,
                "applies to a period-one [chain] (its α ≠ 0 solutions are meromorphic)",
            ));
        }
        if !matches!(spec.method, Method::Dop853 { .. }) || spec.x_end <= spec.x_start {
            return Err(past_poles_error(
                args,
                "integrates with dop853 from x_start forward to x_end > x_start",
            ));
        }
    }
    let (traj, kind, dim, complex) = match prob.system.clone() {
        System::Chain(ch, s) if matches!(spec.method, Method::Isospectral { .. }) => {
            let Method::Isospectral { order, .. } = spec.method else {
                unreachable!()
            };
            if ch.alpha() != Complex64::new(0.0, 0.0) {
                return Err(method_error(
                    args,
                    "the isospectral methods need alpha = 0 (B' = [B, F] with the Lax form (lax2))",
                ));
            }
            let y0 = s.pack();
            let complex =
                is_complex_chain(&ch.c().iter().copied().collect::<Vec<_>>(), ch.alpha(), &y0);
            let ord = IsospectralOrder::from_order(order)
                .map_err(|e| method_error(args, &e.to_string()))?;
            let mut stepper = ChainIsospectral::new(ch.c().clone(), ch.alpha(), ord)
                .map_err(|e| UserError::field(&args.problem, "chain.C", e))?;
            let d = ch.dim();
            let traj = run_stepper(&ch, &y0, &spec, &mut |y, x0, h, n, every, obs| {
                stepper.integrate_every(y, x0, h, n, every, obs)
            });
            (traj, "chain (fbtop)", d, complex)
        }
        System::Top(top, s) if matches!(spec.method, Method::Splitting { .. }) => {
            let Method::Splitting { order, .. } = spec.method else {
                unreachable!()
            };
            let ord = SplittingOrder::from_order(order)
                .map_err(|e| method_error(args, &e.to_string()))?;
            let mut stepper = TopSplitting::new(top.j().to_vec(), ord, top.with_frame())
                .map_err(|e| UserError::field(&args.problem, "top.J", e))?;
            let y0 = top.pack(&s);
            let d = top.dim();
            let traj = run_stepper(&top, &y0, &spec, &mut |y, x0, h, n, every, obs| {
                stepper.integrate_every(y, x0, h, n, every, obs)
            });
            (traj, "top (Bog2)", d, false)
        }
        _ if matches!(
            spec.method,
            Method::Splitting { .. } | Method::Isospectral { .. }
        ) =>
        {
            return Err(method_error(
                args,
                "the splitting methods (strang, split4/6/8) apply to a [top], the isospectral \
                 methods (isospectral4/8) to a [chain] with alpha = 0",
            ));
        }
        System::Chain(mut ch, s) if past_poles => {
            let y0 = s.pack();
            let complex =
                is_complex_chain(&ch.c().iter().copied().collect::<Vec<_>>(), ch.alpha(), &y0);
            let d = ch.dim();
            let (traj, cont) = run_past_poles(&mut ch, &y0, &spec)
                .map_err(|e| UserError::file(&args.problem, e))?;
            continuation = Some(cont);
            (traj, "chain (fbtop)", d, complex)
        }
        System::Chain(mut ch, s) => {
            let y0 = s.pack();
            let complex =
                is_complex_chain(&ch.c().iter().copied().collect::<Vec<_>>(), ch.alpha(), &y0);
            let d = ch.dim();
            (run(&mut ch, &y0, &spec), "chain (fbtop)", d, complex)
        }
        System::Periodic(mut ch, fs, bs) => {
            let y0 = ch.pack(&fs, &bs);
            let c: Vec<Complex64> = ch.c().iter().copied().collect();
            let complex = is_complex_chain(&c, ch.alpha(), &y0);
            let d = ch.dim();
            (
                run(&mut ch, &y0, &spec),
                "periodic chain (fbx), (perN)",
                d,
                complex,
            )
        }
        System::Top(mut top, s) => {
            let y0 = top.pack(&s);
            let d = top.dim();
            (run(&mut top, &y0, &spec), "top (Bog2)", d, false)
        }
        System::Satellite(mut sat, s) => {
            let y0 = sat.pack(&s);
            (run(&mut sat, &y0, &spec), "satellite (Bel)", 3, false)
        }
        System::Potential(_) => {
            return Err(UserError::file(
                &args.problem,
                "simulate integrates a [chain], [top] or [satellite]; a [potential] table \
                 describes an operator: use `dressing spectrum` or `dressing eigen` on it",
            ))
        }
    };
    let elapsed = t0.elapsed().as_secs_f64();
    if let Some(out) = &args.out {
        write_atomic(out, csv(&traj, complex).as_bytes())?;
    }
    let summary = if args.json {
        let mut v = summary_json(&traj, kind, dim, &spec, complex, elapsed, args);
        v["title"] = json!(prob.title);
        if let Some(c) = &continuation {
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
        let mut text = head + &summary_text(&traj, kind, dim, &spec, complex, elapsed, args);
        if let Some(c) = &continuation {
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
    // a continuation that failed on the way: report it like an early stop
    let stop_message = match (
        &traj.stop,
        continuation.as_ref().and_then(|c| c.stop.as_ref()),
    ) {
        (Some(e), _) => Some(e.to_string()),
        (None, Some(e)) => Some(e.to_string()),
        _ => None,
    };
    if let Some(e) = stop_message {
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
        return Err(UserError {
            file: Some(args.problem.clone()),
            field: None,
            message: format!("the integration stopped early: {e}. {kept}"),
        });
    }
    Ok(summary)
}

/// An error about continuing past poles, named after where it was asked for.
fn past_poles_error(args: &SimulateArgs, what: &str) -> UserError {
    if args.past_poles {
        UserError::usage(format!("--past-poles {what}"))
    } else {
        UserError::field(
            &args.problem,
            "integrate.past_poles",
            format!("continuing past poles {what}"),
        )
    }
}

/// An error about the integration method (from the command line or the file).
fn method_error(args: &SimulateArgs, msg: &str) -> UserError {
    if args.method.is_some() {
        UserError {
            file: None,
            field: Some("--method".into()),
            message: msg.to_string(),
        }
    } else {
        UserError::field(&args.problem, "integrate.method", msg)
    }
}

fn is_complex_chain(c: &[Complex64], alpha: Complex64, y0: &[f64]) -> bool {
    alpha.im != 0.0
        || c.iter().any(|z| z.im != 0.0)
        || y0.iter().skip(1).step_by(2).any(|v| *v != 0.0)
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

fn csv(traj: &Trajectory, complex: bool) -> String {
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
    for ((x, y), inv) in traj.xs.iter().zip(&traj.states).zip(&traj.invariants) {
        s.push_str(&csv_num(*x));
        for v in y.iter().chain(&invariant_values(inv, complex)) {
            s.push(',');
            s.push_str(&csv_num(*v));
        }
        s.push('\n');
    }
    s
}

fn method_name(spec: &RunSpec) -> String {
    match spec.method {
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

fn summary_json(
    traj: &Trajectory,
    kind: &str,
    dim: usize,
    spec: &RunSpec,
    complex: bool,
    elapsed: f64,
    args: &SimulateArgs,
) -> serde_json::Value {
    let nums = |v: Vec<f64>| v.into_iter().map(json_num).collect::<Vec<_>>();
    let init: Vec<Complex64> = traj.initial.iter().map(|i| i.value).collect();
    json!({
        "problem": args.problem.display().to_string(),
        "system": kind,
        "dimension": dim,
        "method": method_name(spec),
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
        "elapsed_s": json_num(elapsed),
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

fn summary_text(
    traj: &Trajectory,
    kind: &str,
    dim: usize,
    spec: &RunSpec,
    complex: bool,
    elapsed: f64,
    args: &SimulateArgs,
) -> String {
    let mut s = String::new();
    s += &format!("{kind}, d = {dim}, {}\n", method_name(spec));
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

//! `dressing kdv PROBLEM.toml --flow t1|t2|t3|commutator|nonlocal --t-end T`: a flow of the
//! matrix KdV hierarchy of section 8 on a periodic potential, with its isospectrality check.

use crate::error::UserError;
use crate::figures::{Figure, Panel};
use crate::output::{check_not_input, csv_num, json_num, write_atomic};
use dressing::kdv::{self, KdvError, KdvOptions, KdvReport, SpectralCheck};
use serde_json::json;
use std::path::PathBuf;

/// Options of `kdv`.
#[derive(Debug, Clone, clap::Args)]
pub struct KdvArgs {
    /// The problem file: a periodic [potential] (U) or a [kdv] table (V with U = 2V_x, and
    /// the matrix C of the commutator and nonlocal flows).
    pub problem: PathBuf,
    /// The flow: t1 (V_t = V_x), t2 (matrix KdV), t3 (fifth order), commutator
    /// (V_t = [V, C]) or nonlocal (V_t = {V_x, C} − [V, [V, C]] + [W, C]).
    #[arg(long, default_value = "t2")]
    pub flow: String,
    /// The final time T.
    #[arg(long, allow_hyphen_values = true)]
    pub t_end: f64,
    /// Snapshots after t = 0, equally spaced, the last at T.
    #[arg(long, default_value_t = 4)]
    pub snapshots: usize,
    /// Grid points per period (default: the smallest power of two from 64 to 4096 that
    /// resolves the initial data to 1e-13).
    #[arg(long)]
    pub points: Option<usize>,
    /// Local relative tolerance of the step-size control.
    #[arg(long, default_value_t = 1e-11)]
    pub rtol: f64,
    /// A fixed time step instead of the step-size control.
    #[arg(long)]
    pub dt: Option<f64>,
    /// The largest number of step attempts.
    #[arg(long, default_value_t = 200_000)]
    pub max_steps: usize,
    /// Write U at every snapshot as CSV: t, x, U_i_j (or re_U_i_j, im_U_i_j).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Draw U's entries against x at the snapshots (SVG or PNG).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

fn csv(report: &KdvReport) -> String {
    let first = &report.run.snapshots[0].field;
    let d = first.dim();
    let real = first.is_real();
    let mut head = vec!["t".to_string(), "x".to_string()];
    for i in 1..=d {
        for j in 1..=d {
            if real {
                head.push(format!("U_{i}_{j}"));
            } else {
                head.push(format!("re_U_{i}_{j}"));
                head.push(format!("im_U_{i}_{j}"));
            }
        }
    }
    let mut s = head.join(",") + "\n";
    for snap in &report.run.snapshots {
        let u = snap.field.potential();
        for (p, m) in u.samples().iter().enumerate() {
            let mut row = vec![csv_num(snap.t), csv_num(u.grid().x(p))];
            for i in 0..d {
                for j in 0..d {
                    row.push(csv_num(m[(i, j)].re));
                    if !real {
                        row.push(csv_num(m[(i, j)].im));
                    }
                }
            }
            s += &row.join(",");
            s.push('\n');
        }
    }
    s
}

fn figure(title: &str, report: &KdvReport) -> Figure {
    let first = &report.run.snapshots[0].field;
    let d = first.dim();
    let symmetric = dressing::spectral::Potential::is_symmetric(&first.trig_potential());
    let entries: Vec<(usize, usize)> = (0..d)
        .flat_map(|i| (0..d).map(move |j| (i, j)))
        .filter(|&(i, j)| !symmetric || j >= i)
        .take(6)
        .collect();
    let samples: Vec<(f64, Vec<dressing::linalg::CMat>, Vec<f64>)> = report
        .run
        .snapshots
        .iter()
        .map(|s| {
            let u = s.field.potential();
            let xs = (0..u.grid().points()).map(|p| u.grid().x(p)).collect();
            (s.t, u.samples(), xs)
        })
        .collect();
    let period = first.grid().period();
    let mut panels = Vec::new();
    for &(i, j) in &entries {
        let vals = samples
            .iter()
            .flat_map(|(_, m, _)| m.iter().map(|m| m[(i, j)].re));
        let (mut lo, mut hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        if hi - lo < 1e-12 {
            lo -= 0.5;
            hi += 0.5;
        }
        let pad = 0.06 * (hi - lo);
        let mut p = Panel::new(
            format!(
                "{title}: Re U{}{} under {}",
                crate::plot::sub(i + 1),
                crate::plot::sub(j + 1),
                report.run.flow.name()
            ),
            "x",
            "U",
            (0.0, period),
            (lo - pad, hi + pad),
        );
        for (k, (t, m, xs)) in samples.iter().enumerate() {
            let mut pts: Vec<(f64, f64)> =
                xs.iter().zip(m).map(|(x, m)| (*x, m[(i, j)].re)).collect();
            // close the period
            if let Some(&(_, y0)) = pts.first() {
                pts.push((period, y0));
            }
            p.curve(Some(format!("t = {t}")), crate::plot::colour(k), &pts);
        }
        panels.push(p);
    }
    let rows = panels.len();
    Figure {
        name: "kdv",
        rows,
        cols: 1,
        size: (1000, 300 * rows as u32 + 60),
        panels,
        csv_header: "",
        csv_rows: Vec::new(),
    }
}

fn spectral_json(s: &SpectralCheck) -> serde_json::Value {
    match s {
        SpectralCheck::Edges {
            lambda_max,
            initial,
            final_,
            max_drift,
        } => json!({
            "spectral_check": "periodic and antiperiodic eigenvalues (Hill's method)",
            "lambda_max": json_num(*lambda_max),
            "edges_initial": initial.iter().map(|v| json_num(*v)).collect::<Vec<_>>(),
            "edges_final": final_.iter().map(|v| json_num(*v)).collect::<Vec<_>>(),
            "max_edge_drift": json_num(*max_drift),
        }),
        SpectralCheck::Floquet { lambdas, max_drift } => json!({
            "spectral_check": "characteristic polynomial of the monodromy at fixed λ",
            "lambdas": lambdas.iter().map(|v| json_num(*v)).collect::<Vec<_>>(),
            "max_floquet_drift": json_num(*max_drift),
        }),
    }
}

fn complex_json(z: num_complex::Complex64) -> serde_json::Value {
    if z.im == 0.0 {
        json_num(z.re)
    } else {
        json!([json_num(z.re), json_num(z.im)])
    }
}

/// Run `kdv`.
pub fn kdv(args: &KdvArgs) -> Result<String, UserError> {
    let file = &args.problem;
    for out in args.out.iter().chain(&args.plot) {
        check_not_input(out, &[file])?;
    }
    let text = crate::load::read(file)?;
    let input = dressing::problem::kdv_from_toml(&text).map_err(|e| UserError {
        file: Some(file.clone()),
        field: e.field,
        message: e.message,
    })?;
    let in_file = |e: KdvError| UserError::file(file, e);
    let flow = kdv::flow_by_name(&args.flow, input.c.as_ref()).map_err(|e| match e {
        KdvError::FlowName(_) | KdvError::FlowOrder(_) => UserError {
            file: None,
            field: Some("--flow".into()),
            message: e.to_string(),
        },
        e => in_file(e),
    })?;
    if !(args.t_end.is_finite() && args.t_end > 0.0) {
        return Err(UserError::usage(format!(
            "--t-end must be a positive finite number, found {}",
            args.t_end
        )));
    }
    if !(1..=10_000).contains(&args.snapshots) {
        return Err(UserError::usage("--snapshots must be between 1 and 10000"));
    }
    let opts = KdvOptions {
        rtol: args.rtol,
        fixed_step: args.dt,
        max_steps: args.max_steps,
        ..Default::default()
    };
    let bar = crate::progress::Bar::new(&format!("kdv {}", flow.name()));
    let mut shown = 0;
    let t_end = args.t_end;
    let report = kdv::evolve_from(
        input.field.as_ref(),
        input.kind,
        args.points,
        &flow,
        t_end,
        args.snapshots,
        &opts,
        &mut |t| {
            let permille = ((t / t_end) * 1000.0) as usize;
            if permille > shown {
                shown = permille;
                bar.set(permille, 1000);
            }
        },
    );
    bar.finish();
    let report = report.map_err(|e| match e {
        KdvError::Tolerance(_) => UserError {
            file: None,
            field: Some("--rtol".into()),
            message: e.to_string(),
        },
        KdvError::Step(_) => UserError {
            file: None,
            field: Some("--dt".into()),
            message: e.to_string(),
        },
        KdvError::Points(_) => UserError {
            file: None,
            field: Some("--points".into()),
            message: e.to_string(),
        },
        e => in_file(e),
    })?;
    // what was computed is written before a stop is reported
    if let Some(out) = &args.out {
        write_atomic(out, csv(&report).as_bytes())?;
    }
    if let Some(path) = &args.plot {
        let title = input
            .title
            .clone()
            .unwrap_or_else(|| input.description.clone());
        crate::figures::write_picture(path, &figure(&title, &report))?;
    }
    let run = &report.run;
    let reached = run.snapshots.last().map_or(0.0, |s| s.t);
    if let Some(e) = &run.stopped {
        return Err(UserError::file(
            file,
            format!(
                "the {} flow stopped after {} snapshots (the last at t = {}): {e}{}",
                flow.name(),
                run.snapshots.len(),
                reached,
                if args.out.is_some() || args.plot.is_some() {
                    "; the snapshots computed were written"
                } else {
                    ""
                }
            ),
        ));
    }
    let points = run.snapshots[0].field.grid().points();
    if args.json {
        let mut v = json!({
            "flow": flow.name(),
            "t_end": json_num(t_end),
            "steps": run.steps,
            "rejected": run.rejected,
            "points": points,
            "conserved": {
                "names": kdv::CONSERVED_NAMES,
                "initial": report.conserved_initial.iter().map(|z| complex_json(*z)).collect::<Vec<_>>(),
                "final": report.conserved_final.iter().map(|z| complex_json(*z)).collect::<Vec<_>>(),
            },
        });
        if let (Some(obj), serde_json::Value::Object(extra)) =
            (v.as_object_mut(), spectral_json(&report.spectral))
        {
            obj.extend(extra);
        }
        return Ok(v.to_string() + "\n");
    }
    let mut s = format!(
        "{} under the flow {} to t = {} on {points} points per period: {} steps ({} rejected)\n",
        input.description,
        flow.name(),
        csv_num(t_end),
        run.steps,
        run.rejected
    );
    match &report.spectral {
        SpectralCheck::Edges {
            lambda_max,
            initial,
            max_drift,
            ..
        } => {
            s += &format!(
                "  isospectrality: the {} periodic and antiperiodic eigenvalues up to λ = {:.4} moved by at most {:.2e}\n",
                initial.len(),
                lambda_max,
                max_drift
            )
        }
        SpectralCheck::Floquet { lambdas, max_drift } => {
            s += &format!(
                "  isospectrality: the characteristic polynomial of the monodromy at λ = {} moved by at most {:.2e} (relative)\n",
                lambdas.iter().map(|l| format!("{l:.4}")).collect::<Vec<_>>().join(", "),
                max_drift
            )
        }
    }
    for (k, name) in kdv::CONSERVED_NAMES.iter().enumerate() {
        let (a, b) = (report.conserved_initial[k], report.conserved_final[k]);
        s += &format!(
            "  {name}: {:.12e} → {:.12e} (change {:.2e})\n",
            a.re,
            b.re,
            (a - b).norm()
        );
    }
    if let Some(out) = &args.out {
        s += &format!(
            "wrote {} ({} snapshots)\n",
            out.display(),
            run.snapshots.len()
        );
    }
    Ok(s)
}

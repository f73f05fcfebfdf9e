//! `dressing spectrum` and `dressing eigen`: band structures, Floquet data at given λ, and
//! discrete levels of `L = −D² + U(x)`.

use crate::error::UserError;
use crate::load::{self, System};
use crate::output::json_num;
use dressing::ode::magnus::MagnusOrder;
use dressing::spectral::algebraic::AlgebraicSpectrum;
use dressing::spectral::bands::{band_structure_with_progress, BandOptions, BandStructure};
use dressing::spectral::discrete::{galerkin_levels, oscillator_levels, GalerkinOptions, Level};
use dressing::spectral::floquet::{point_multiplicity, FloquetMap, Monodromy};
use dressing::spectral::solution::SolutionPotential;
use dressing::spectral::window::WindowMonodromy;
use dressing::spectral::Potential;
use dressing::top::{Top, TopState};
use serde_json::{json, Value};
use std::path::PathBuf;
use std::sync::Arc;

/// Options of `spectrum`.
#[derive(Debug, Clone, clap::Args)]
pub struct SpectrumArgs {
    /// The problem file: a [potential], or a [top], [chain] or [satellite] whose solution
    /// gives the potential (ufb), (schbog).
    pub problem: PathBuf,
    /// The window MIN:MAX of λ for the band structure.
    #[arg(long, allow_hyphen_values = true)]
    pub lambda: Option<String>,
    /// Floquet data at these λ, comma-separated.
    #[arg(long, allow_hyphen_values = true)]
    pub at: Option<String>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Route: floquet (monodromy) or algebraic (Theorem 3, tops only) [default: floquet where
    /// the potential is periodic, algebraic for tops of dimension ≥ 3].
    #[arg(long)]
    pub method: Option<String>,
    /// Run both routes (tops of dimension 2) and report the largest disagreement.
    #[arg(long)]
    pub check: bool,
    /// Magnus order of the monodromy: 4 or 6.
    #[arg(long, default_value_t = 6)]
    pub order: usize,
    /// Target relative accuracy of the monodromy [default: 1e-13].
    #[arg(long, default_value_t = 1e-13, hide_default_value = true)]
    pub tol: f64,
    /// Monodromy used for a real potential (the band scan of a symmetric one, and the points
    /// of --at): window (Chebyshev interpolants of block propagators on the window or the
    /// points' range, about 1e-14 relative; used when --tol ≥ 1e-13) or magnus (one
    /// exponential per Magnus step and λ).
    #[arg(long, default_value = "window")]
    pub scan: String,
}

/// Options of `eigen`.
#[derive(Debug, Clone, clap::Args)]
pub struct EigenArgs {
    /// The problem file with a confining [potential].
    pub problem: PathBuf,
    /// Number of levels: distinct eigenvalues, each reported with its multiplicity.
    #[arg(long, default_value_t = 10)]
    pub count: usize,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

enum Source {
    Potential(Arc<dyn Potential>, String),
    Top(Top, TopState),
    Chain(dressing::chain::Chain, dressing::chain::ChainState),
}

fn source(prob: &load::Problem) -> Source {
    match &prob.system {
        System::Potential(p) => Source::Potential(p.potential.clone(), p.description.clone()),
        System::Top(t, s) => Source::Top(t.clone(), s.clone()),
        System::Satellite(sat, s) => {
            let (t, ts) = sat.to_top(s);
            Source::Top(t, ts)
        }
        System::Chain(c, s) => Source::Chain(c.clone(), s.clone()),
        System::Periodic(..) => unreachable!("checked by the caller"),
    }
}

fn parse_window(s: &str) -> Result<(f64, f64), UserError> {
    let bad = || UserError {
        file: None,
        field: Some("--lambda".into()),
        message: format!("\"{s}\" is not a window MIN:MAX of two numbers with MIN < MAX"),
    };
    let (a, b) = s.split_once(':').ok_or_else(bad)?;
    let lo: f64 = a.trim().parse().map_err(|_| bad())?;
    let hi: f64 = b.trim().parse().map_err(|_| bad())?;
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(bad());
    }
    Ok((lo, hi))
}

fn parse_points(s: &str) -> Result<Vec<f64>, UserError> {
    s.split(',')
        .map(|t| {
            t.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| UserError {
                    file: None,
                    field: Some("--at".into()),
                    message: format!("\"{}\" is not a finite number", t.trim()),
                })
        })
        .collect()
}

fn edges_json(bs: &BandStructure) -> Value {
    json!(bs
        .edges
        .iter()
        .map(
            |e| json!({"lambda": json_num(e.lambda), "kind": e.kind.name(),
            "mult_below": e.mult_below, "mult_above": e.mult_above, "error": json_num(e.error)})
        )
        .collect::<Vec<_>>())
}

fn bands_json(bands: impl Iterator<Item = (f64, f64, usize)>) -> Value {
    json!(bands
        .map(|(lo, hi, m)| json!({"lo": json_num(lo), "hi": json_num(hi), "multiplicity": m}))
        .collect::<Vec<_>>())
}

/// The Floquet route on a periodic potential.
struct FloquetRun {
    mono: Monodromy,
    est: f64,
}

fn floquet(
    pot: &dyn Potential,
    order: usize,
    probes: &[f64],
    tol: f64,
    file: &std::path::Path,
) -> Result<FloquetRun, UserError> {
    let order = match order {
        4 => MagnusOrder::Four,
        6 => MagnusOrder::Six,
        o => {
            return Err(UserError {
                file: None,
                field: Some("--order".into()),
                message: format!("the Magnus order must be 4 or 6, found {o}"),
            })
        }
    };
    let (mono, est) =
        Monodromy::converged(pot, order, probes, tol).map_err(|e| UserError::file(file, e))?;
    Ok(FloquetRun { mono, est })
}

/// Run `spectrum`.
pub fn spectrum(args: &SpectrumArgs) -> Result<String, UserError> {
    let file = &args.problem;
    let prob = load::load(file)?;
    if matches!(prob.system, System::Periodic(..)) {
        return Err(UserError::file(
            file,
            "spectrum of a period-N chain is not supported; use its block reduction as a \
             period-one [chain]",
        ));
    }
    let window = args.lambda.as_deref().map(parse_window).transpose()?;
    let points = args.at.as_deref().map(parse_points).transpose()?;
    if window.is_none() && points.is_none() {
        return Err(UserError::usage(
            "give a window with --lambda MIN:MAX or points with --at L1,L2,...",
        ));
    }
    let probes: Vec<f64> = match (&window, &points) {
        (Some((lo, hi)), _) => vec![*lo, *hi],
        (None, Some(p)) => p.clone(),
        _ => unreachable!(),
    };
    let src = source(&prob);
    let method = args.method.clone().map(|m| m.to_ascii_lowercase());
    if let Some(m) = &method {
        if m != "floquet" && m != "algebraic" {
            return Err(UserError {
                file: None,
                field: Some("--method".into()),
                message: format!("unknown method \"{m}\"; the methods are floquet and algebraic"),
            });
        }
    }
    let mut out = serde_json::Map::new();
    out.insert("problem".into(), json!(file.display().to_string()));
    let mut text = String::new();

    // the algebraic route for tops
    let algebraic = match &src {
        Source::Top(t, s) => {
            let want = method.as_deref() == Some("algebraic")
                || (method.is_none() && t.dim() >= 3)
                || args.check;
            if want {
                Some(AlgebraicSpectrum::from_top(t, s).map_err(|e| UserError::file(file, e))?)
            } else {
                None
            }
        }
        _ => {
            if method.as_deref() == Some("algebraic") || args.check {
                return Err(UserError::file(
                    file,
                    "the algebraic route (Theorem 3) and --check need a [top] or [satellite]",
                ));
            }
            None
        }
    };
    let use_floquet = method.as_deref() != Some("algebraic")
        && !(algebraic.is_some() && !args.check && method.is_none());

    let mut floquet_bands: Option<BandStructure> = None;
    if use_floquet {
        let (pot, desc): (Arc<dyn Potential>, String) = match &src {
            Source::Potential(p, d) => (p.clone(), d.clone()),
            Source::Top(t, s) => {
                if t.dim() != 2 {
                    return Err(UserError::file(
                        file,
                        format!(
                            "the potential of a {d}-dimensional top is only quasi-periodic, so \
                             the Floquet route does not apply; use --method algebraic",
                            d = t.dim()
                        ),
                    ));
                }
                let sp = SolutionPotential::from_top(t, s, 1e4).map_err(|e| {
                    UserError::file(
                        file,
                        format!("while looking for the period of the solution: {e}"),
                    )
                })?;
                let d = format!(
                    "potential S(Ω² − Ω' + P)S⁻¹ of the top (schbog), (Utoptil), period {} found by event location",
                    sp.found_period().map(|t| t.to_string()).unwrap_or_default()
                );
                (Arc::new(sp), d)
            }
            Source::Chain(c, s) => {
                let sp = SolutionPotential::from_chain(c, s, 1e3).map_err(|e| {
                    UserError::file(
                        file,
                        format!("while looking for the period of the solution: {e}"),
                    )
                })?;
                let d = match sp.found_period() {
                    Some(t) => format!("potential −F' + F² + B (ufb) of the chain, period {t} found by event location"),
                    None => "potential −F' + F² + B (ufb) of the chain".to_string(),
                };
                (Arc::new(sp), d)
            }
        };
        if pot.period().is_none() {
            return Err(UserError::file(
                file,
                "the potential is not periodic (no `period`, or no period of the solution \
                 found) and no algebraic route applies: Floquet theory needs a periodic \
                 potential (for the discrete levels of a confining one, use `dressing eigen`)",
            ));
        }
        let scan = args.scan.to_ascii_lowercase();
        if scan != "window" && scan != "magnus" {
            return Err(UserError {
                file: None,
                field: Some("--scan".into()),
                message: format!(
                    "unknown scan monodromy \"{}\"; the choices are window and magnus",
                    args.scan
                ),
            });
        }
        // the window monodromy for a band scan where it applies (real symmetric potential,
        // accuracy asked for not below its ~1e-14); Magnus otherwise, and for --at points
        let win = window
            .filter(|_| {
                scan == "window" && args.tol >= 1e-13 && pot.is_real() && pot.is_symmetric()
            })
            .map(|(lo, hi)| WindowMonodromy::new(pot.as_ref(), lo, hi));
        let (win, win_err) = match win {
            Some(Ok(w)) => (Some(w), None),
            Some(Err(e)) => (None, Some(e)),
            None => (None, None),
        };
        out.insert("potential".into(), json!(desc));
        out.insert("period".into(), json_num(pot.period().unwrap_or(f64::NAN)));
        text += &format!("{desc}\n");
        // Floquet data at points: a window monodromy around each point where it applies
        // (it reaches |λ| ~ 1e6 and beyond, where Magnus at 1e-13 runs out of steps; one
        // window per point keeps each as accurate as a narrow window is)
        let pts_win: Option<Vec<WindowMonodromy>> = points
            .as_ref()
            .filter(|_| scan == "window" && args.tol >= 1e-13 && pot.is_real())
            .and_then(|p| {
                p.iter()
                    .map(|&l| {
                        let pad = 1e-6 * l.abs().max(1.0);
                        WindowMonodromy::new(pot.as_ref(), l - pad, l + pad).ok()
                    })
                    .collect()
            });
        let need_magnus =
            (points.is_some() && pts_win.is_none()) || (window.is_some() && win.is_none());
        let run = if need_magnus {
            let run = floquet(pot.as_ref(), args.order, &probes, args.tol, file).map_err(|e| {
                match &win_err {
                    Some(w) => UserError {
                        message: format!(
                            "{}; the window monodromy could not be built either: {w}",
                            e.message
                        ),
                        ..e
                    },
                    None => e,
                }
            })?;
            out.insert(
                "monodromy".into(),
                json!({"magnus_order": run.mono.order().order(), "steps_per_period": run.mono.n_steps(),
                       "relative_error_estimate": json_num(run.est)}),
            );
            text += &format!(
                "monodromy: Magnus {} with {} steps per period (error estimate {:.1e})\n",
                run.mono.order().order(),
                run.mono.n_steps(),
                run.est
            );
            Some(run)
        } else {
            None
        };
        if let Some((lo, hi)) = window {
            let map: &dyn FloquetMap = match (&win, &run) {
                (Some(w), _) => {
                    out.insert(
                        "scan".into(),
                        json!({"monodromy": "window", "blocks": w.blocks(),
                               "chebyshev_points": w.points(), "magnus6_substeps": w.substeps(),
                               "interpolation_tail": json_num(w.interpolation_tail())}),
                    );
                    text += &format!(
                        "scan: window monodromy ({} blocks × {} Chebyshev points, tail {:.1e})\n",
                        w.blocks(),
                        w.points(),
                        w.interpolation_tail()
                    );
                    w
                }
                (None, Some(r)) => {
                    out.insert("scan".into(), json!({"monodromy": "magnus"}));
                    &r.mono
                }
                (None, None) => unreachable!("Magnus is run when there is no window monodromy"),
            };
            let bar = crate::progress::Bar::new("scanning λ");
            let bs = band_structure_with_progress(
                map,
                Some(pot.as_ref()),
                lo,
                hi,
                &BandOptions::default(),
                &|n, total| bar.set(n, total),
            )
            .map_err(|e| UserError::file(file, e))?;
            bar.finish();
            text += &format!("bands on [{lo}, {hi}]:\n");
            for b in &bs.bands {
                text += &format!(
                    "  [{:.10}, {:.10}]  multiplicity {}\n",
                    b.lo, b.hi, b.multiplicity
                );
            }
            text += "edges:\n";
            for e in &bs.edges {
                text += &format!(
                    "  {:.10}  {:<12}  {} -> {}\n",
                    e.lambda,
                    e.kind.name(),
                    e.mult_below,
                    e.mult_above
                );
            }
            if !bs.closed_gaps.is_empty() {
                text += "closed gaps:\n";
                for g in &bs.closed_gaps {
                    text += &format!(
                        "  {:.10}  {}  (inside a band of multiplicity {})\n",
                        g.lambda,
                        g.kind.name(),
                        g.multiplicity
                    );
                }
            }
            floquet_bands = Some(bs);
        }
        if let Some(pts) = &points {
            let mut arr = Vec::new();
            if let Some(w) = &pts_win {
                text += &format!(
                    "points: window monodromies about each λ ({} blocks at most)\n",
                    w.iter().map(|w| w.blocks()).max().unwrap_or(0)
                );
            } else {
                text += "points:\n";
            }
            for (k, &l) in pts.iter().enumerate() {
                let map: &dyn FloquetMap = match (&pts_win, &run) {
                    (Some(w), _) => &w[k],
                    (None, Some(r)) => &r.mono,
                    (None, None) => unreachable!("Magnus is run when there is no window"),
                };
                let mut p = map.analyse(l).map_err(|e| UserError::file(file, e))?;
                // at a single point, a Lyapunov value touching ±1 (an edge or a closed gap)
                // counts as in the band
                p.multiplicity = point_multiplicity(&p);
                let taus: Vec<String> = p
                    .multipliers
                    .iter()
                    .map(|z| {
                        let sign = if z.im < 0.0 { '-' } else { '+' };
                        format!("{:.12} {sign} {:.12}i", z.re, z.im.abs())
                    })
                    .collect();
                text += &format!(
                    "  λ = {l}: multiplicity {} ({})\n    multipliers {}\n",
                    p.multiplicity,
                    p.method.name(),
                    taus.join(", ")
                );
                arr.push(json!({
                    "lambda": json_num(l),
                    "multiplicity": p.multiplicity,
                    "multiplicity_method": p.method.name(),
                    "multipliers": p.multipliers.iter().map(|z| json!([json_num(z.re), json_num(z.im)])).collect::<Vec<_>>(),
                }));
            }
            out.insert("points".into(), json!(arr));
            out.insert(
                "points_monodromy".into(),
                json!(if pts_win.is_some() {
                    "window"
                } else {
                    "magnus"
                }),
            );
        }
    }

    if let Some(alg) = &algebraic {
        let mut alg_json = serde_json::Map::new();
        if let Some((lo, hi)) = window {
            let bands = alg.bands(lo, hi);
            let edges: Vec<_> = alg
                .edges(lo, hi)
                .into_iter()
                .filter(|e| e.is_edge())
                .collect();
            alg_json.insert(
                "bands".into(),
                bands_json(bands.iter().map(|b| (b.lo, b.hi, b.multiplicity))),
            );
            alg_json.insert("edges".into(), json!(edges.iter().map(|e| json!({
                "lambda": json_num(e.lambda),
                "kind": match e.kind { dressing::spectral::algebraic::EdgeKind::EigenvalueOfP => "eigenvalue of P", _ => "collision" },
                "mult_below": e.mult_below, "mult_above": e.mult_above})).collect::<Vec<_>>()));
            if floquet_bands.is_none() {
                text += &format!("bands on [{lo}, {hi}] (algebraic route, Theorem 3):\n");
                for b in &bands {
                    text += &format!(
                        "  [{:.10}, {:.10}]  multiplicity {}\n",
                        b.lo, b.hi, b.multiplicity
                    );
                }
            }
            if let Some(fb) = &floquet_bands {
                // --check: compare the two routes' edges and multiplicities
                let mut worst: f64 = 0.0;
                let mut agree = edges.len() == fb.edges.len();
                for (a, f) in edges.iter().zip(&fb.edges) {
                    worst = worst.max((a.lambda - f.lambda).abs());
                    agree &= a.mult_below == f.mult_below && a.mult_above == f.mult_above;
                }
                out.insert(
                    "check".into(),
                    json!({"edges_agree": agree, "max_edge_difference": json_num(worst)}),
                );
                text += &format!("check (Floquet vs algebraic): multiplicities {}, largest edge difference {:.2e}\n",
                    if agree { "agree" } else { "DISAGREE" }, worst);
                if !agree {
                    return Err(UserError::file(file, format!(
                        "--check: the Floquet and algebraic routes disagree ({} vs {} edges); please report this",
                        fb.edges.len(), edges.len())));
                }
            }
        }
        if let Some(pts) = &points {
            alg_json.insert(
                "points".into(),
                json!(pts
                    .iter()
                    .map(|&l| json!({"lambda": json_num(l), "multiplicity": alg.multiplicity(l)}))
                    .collect::<Vec<_>>()),
            );
            if !use_floquet {
                text += "points (algebraic route):\n";
                for &l in pts {
                    text += &format!("  λ = {l}: multiplicity {}\n", alg.multiplicity(l));
                }
            }
        }
        if !use_floquet {
            // the algebraic route is the answer: put its fields at the top level
            for (k, v) in alg_json.clone() {
                out.insert(k, v);
            }
            out.insert(
                "method".into(),
                json!("algebraic (Theorem 3: purely imaginary roots of (spectop))"),
            );
        }
        out.insert("algebraic".into(), Value::Object(alg_json));
    }
    if let Some(bs) = &floquet_bands {
        out.insert(
            "method".into(),
            json!("floquet (Magnus monodromy, reduced Lyapunov polynomial)"),
        );
        out.insert(
            "window".into(),
            json!([json_num(bs.window.0), json_num(bs.window.1)]),
        );
        out.insert(
            "bands".into(),
            bands_json(bs.bands.iter().map(|b| (b.lo, b.hi, b.multiplicity))),
        );
        out.insert("edges".into(), edges_json(bs));
        out.insert(
            "closed_gaps".into(),
            json!(bs
                .closed_gaps
                .iter()
                .map(|g| json!({
            "lambda": json_num(g.lambda), "kind": g.kind.name(), "multiplicity": g.multiplicity}))
                .collect::<Vec<_>>()),
        );
        out.insert("evaluations".into(), json!(bs.evaluations));
    } else if use_floquet {
        out.insert("method".into(), json!("floquet (Magnus monodromy)"));
    }
    if args.json {
        Ok(serde_json::to_string(&Value::Object(out)).expect("plain JSON") + "\n")
    } else {
        Ok(text)
    }
}

fn levels_json(levels: &[Level]) -> Value {
    json!(levels
        .iter()
        .map(|l| json!({"lambda": json_num(l.lambda), "multiplicity": l.multiplicity, "error": json_num(l.error)}))
        .collect::<Vec<_>>())
}

/// Run `eigen`.
pub fn eigen(args: &EigenArgs) -> Result<String, UserError> {
    let file = &args.problem;
    let prob = load::load(file)?;
    let spec = match &prob.system {
        System::Potential(p) => p.clone(),
        _ => {
            return Err(UserError::file(
                file,
                "eigen computes discrete levels of a confining [potential]; this file has none",
            ))
        }
    };
    if args.count == 0 {
        return Err(UserError {
            file: None,
            field: Some("--count".into()),
            message: "must be at least 1".into(),
        });
    }
    let (levels, method) = match &spec.oscillator {
        Some(osc) => (
            oscillator_levels(osc, args.count).map_err(|e| UserError::file(file, e))?,
            "Hermite–Galerkin in the rotated frame (exact banded matrix)",
        ),
        None => (
            galerkin_levels(
                spec.potential.as_ref(),
                args.count,
                &GalerkinOptions::default(),
            )
            .map_err(|e| UserError::file(file, e))?,
            "Hermite–Galerkin with Gauss–Hermite quadrature",
        ),
    };
    if args.json {
        Ok(serde_json::to_string(&json!({
            "problem": file.display().to_string(),
            "potential": spec.description,
            "method": method,
            "levels": levels_json(&levels),
        }))
        .expect("plain JSON")
            + "\n")
    } else {
        let mut s = format!("{}\n{method}\n", spec.description);
        for l in &levels {
            s += &format!(
                "  λ = {:.12}  multiplicity {}  (error ≤ {:.1e})\n",
                l.lambda, l.multiplicity, l.error
            );
        }
        Ok(s)
    }
}

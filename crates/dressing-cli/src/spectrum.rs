//! `dressing spectrum` and `dressing eigen`: band structures, Floquet data at given λ, and
//! discrete levels of `L = −D² + U(x)`.

use crate::error::UserError;
use crate::figures::write_picture;
use crate::load::{self, System};
use crate::output::json_num;
use dressing::ode::magnus::MagnusOrder;
use dressing::spectral::bands::{BandOptions, BandStructure, Certificate};
use dressing::spectral::bloch::Structure;
use dressing::spectral::discrete::Level;
use dressing::spectral::points::{PointOptions, PointsMonodromy, PointsReport};
use dressing::spectral::spectrum::{Route, SpectrumError, SpectrumOptions};
use serde_json::{json, Value};
use std::path::PathBuf;

/// Values of λ at which a band diagram evaluates the exponents (about 0.05 s for a window
/// monodromy).
const PLOT_SAMPLES: usize = 1601;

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
    /// Floquet data at the λ listed in this file (separated by commas, spaces or newlines;
    /// for lists too long for the command line).
    #[arg(long, value_name = "FILE")]
    pub at_file: Option<PathBuf>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Route: floquet (monodromy) or algebraic (Theorem 4, tops only) [default: floquet where
    /// the potential is periodic, algebraic for tops of dimension ≥ 3].
    #[arg(long)]
    pub method: Option<String>,
    /// Run both routes (tops of dimension 2) and report the largest disagreement.
    #[arg(long)]
    pub check: bool,
    /// Magnus order of a Magnus monodromy (points of complex potentials, or --scan magnus):
    /// 4 or 6 [default: 6]; refused where no Magnus monodromy is used.
    #[arg(long)]
    pub order: Option<usize>,
    /// Target relative accuracy of the monodromy of the points [default: 1e-13]; below 1e-13
    /// a Magnus monodromy serves them; refused where the points are not computed.
    #[arg(long)]
    pub tol: Option<f64>,
    /// Monodromy for the points of --at with a real potential: window (Chebyshev
    /// interpolants of block propagators, the points grouped into shared windows, about
    /// 1e-14 relative) or magnus (one exponential per Magnus step and λ).
    #[arg(long, default_value = "window")]
    pub scan: String,
    /// Draw the band diagram of the --lambda window into this file (.svg, or .png at twice
    /// the resolution): the exponents of the bounded solutions against λ over the bands
    /// shaded by multiplicity (edges marked by kind, closed gaps circled), the growth rates,
    /// and the entries of U over one period.
    #[arg(long, value_name = "FILE.svg|png")]
    pub plot: Option<PathBuf>,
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
    /// Draw the levels in the wells of U(x) and the eigenfunctions of the first three levels
    /// into this file (.svg, or .png at twice the resolution).
    #[arg(long, value_name = "FILE.svg|png")]
    pub plot: Option<PathBuf>,
}

/// The title of a picture: the problem's title, or its file name.
fn picture_title(title: &Option<String>, file: &std::path::Path) -> String {
    title.clone().unwrap_or_else(|| {
        file.file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default()
    })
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

fn parse_points(
    s: &str,
    field: &str,
    file: Option<&std::path::Path>,
) -> Result<Vec<f64>, UserError> {
    let pts: Vec<f64> = s
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(|t| {
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| UserError {
                    file: file.map(|f| f.to_path_buf()),
                    field: Some(field.into()),
                    message: format!("\"{t}\" is not a finite number"),
                })
        })
        .collect::<Result<_, _>>()?;
    if pts.is_empty() {
        return Err(UserError {
            file: file.map(|f| f.to_path_buf()),
            field: Some(field.into()),
            message: "no points given".into(),
        });
    }
    Ok(pts)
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

/// Run `spectrum`.
pub fn spectrum(args: &SpectrumArgs) -> Result<String, UserError> {
    let file = &args.problem;
    let prob = load::load(file)?;
    let window = args.lambda.as_deref().map(parse_window).transpose()?;
    let mut points = args
        .at
        .as_deref()
        .map(|s| parse_points(s, "--at", None))
        .transpose()?;
    if let Some(f) = &args.at_file {
        let text = std::fs::read_to_string(f).map_err(|e| UserError {
            file: Some(f.clone()),
            field: Some("--at-file".into()),
            message: format!("cannot be read: {e}"),
        })?;
        let more = parse_points(&text, "--at-file", Some(f))?;
        points.get_or_insert_with(Vec::new).extend(more);
    }
    if args.plot.is_some() && window.is_none() {
        return Err(UserError {
            file: None,
            field: Some("--plot".into()),
            message: "draws the band diagram of a window: give --lambda MIN:MAX".into(),
        });
    }
    if window.is_none() && points.is_none() {
        return Err(UserError::usage(
            "give a window with --lambda MIN:MAX or points with --at L1,L2,... (or --at-file FILE)",
        ));
    }
    let route = match args.method.as_deref().map(|m| m.to_ascii_lowercase()) {
        None => None,
        Some(m) if m == "floquet" => Some(Route::Floquet),
        Some(m) if m == "algebraic" => Some(Route::Algebraic),
        Some(m) => {
            return Err(UserError {
                file: None,
                field: Some("--method".into()),
                message: format!("unknown method \"{m}\"; the methods are floquet and algebraic"),
            })
        }
    };
    let scan = args.scan.to_ascii_lowercase();
    if scan != "window" && scan != "magnus" {
        return Err(UserError {
            file: None,
            field: Some("--scan".into()),
            message: format!(
                "unknown monodromy \"{}\"; the choices are window and magnus",
                args.scan
            ),
        });
    }
    if args.tol.is_some() && points.is_none() {
        return Err(UserError {
            file: None,
            field: Some("--tol".into()),
            message: "sets the accuracy of the monodromy of the points of --at; the band \
                      structure of --lambda has its own certified error"
                .into(),
        });
    }
    let order = match args.order.unwrap_or(6) {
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
    let opts = SpectrumOptions {
        route,
        check: args.check,
        bands: BandOptions::default(),
        points: PointOptions {
            window: scan == "window",
            order,
            tol: args.tol.unwrap_or(1e-13),
        },
    };
    let rep =
        dressing::spectral::spectrum::spectrum(&prob.system, window, points.as_deref(), &opts)
            .map_err(|e| {
                // the library's words, with the command line's names for what to do instead
                let msg = match &e {
                    SpectrumError::RoutesDisagree { .. } => format!("--check: {e}"),
                    SpectrumError::NotPeriodic => e
                        .to_string()
                        .replace("compute its levels", "use `dressing eigen`"),
                    SpectrumError::QuasiPeriodic(_) => e
                        .to_string()
                        .replace("use the algebraic route", "use --method algebraic"),
                    SpectrumError::NeedsTop => e.to_string().replace("the check", "--check"),
                    _ => e.to_string(),
                };
                UserError::file(file, msg)
            })?;
    // an order given for a computation that used no Magnus monodromy would be ignored
    let magnus_used = rep
        .points
        .as_ref()
        .is_some_and(|p| matches!(p.monodromy, PointsMonodromy::Magnus { .. }));
    if args.order.is_some() && !magnus_used {
        return Err(UserError {
            file: None,
            field: Some("--order".into()),
            message: "applies to a Magnus monodromy, and none was used here (the points of a \
                      real potential use the window monodromy unless --scan magnus or a --tol \
                      below 1e-13 is given; the band structure uses Hill matrices)"
                .into(),
        });
    }
    let mut out = serde_json::Map::new();
    out.insert("problem".into(), json!(file.display().to_string()));
    let mut text = String::new();
    if let (Some(path), Some(w)) = (&args.plot, window) {
        let pic = dressing::pictures::spectrum_picture(&prob.system, &rep, w, PLOT_SAMPLES)
            .map_err(|e| UserError::file(file, e))?;
        let title = picture_title(&prob.title, file);
        write_picture(path, &crate::plot::spectrum_figure(&title, &pic))?;
        out.insert("plot".into(), json!(path.display().to_string()));
    }
    let mut points_raw: Option<String> = None;
    if let Some(desc) = &rep.potential {
        out.insert("potential".into(), json!(desc));
        out.insert("period".into(), json_num(rep.period.unwrap_or(f64::NAN)));
        text += &format!("{desc}\n");
    }
    if let Some(bs) = &rep.bands {
        text += &band_text(bs);
    }
    if let Some(pr) = &rep.points {
        // (only the form that is printed: a list of points can be long)
        if args.json {
            let (pj, mj) = points_json(pr);
            points_raw = Some(pj);
            out.insert("points_monodromy".into(), mj);
            out.insert("points_certified".into(), json!(pr.self_adjoint));
        } else {
            text += &points_text(pr);
        }
    }
    let use_floquet = rep.route == Route::Floquet;
    if let Some(alg) = &rep.algebraic {
        let mut alg_json = serde_json::Map::new();
        if let Some((lo, hi)) = window {
            alg_json.insert(
                "bands".into(),
                bands_json(alg.bands.iter().map(|b| (b.lo, b.hi, b.multiplicity))),
            );
            alg_json.insert("edges".into(), json!(alg.edges.iter().map(|e| json!({
                "lambda": json_num(e.lambda),
                "kind": match e.kind { dressing::spectral::algebraic::CriticalKind::EigenvalueOfP => "eigenvalue of P", _ => "collision" },
                "mult_below": e.mult_below, "mult_above": e.mult_above})).collect::<Vec<_>>()));
            if rep.bands.is_none() {
                text += &format!("bands on [{lo}, {hi}] (algebraic route, Theorem 4):\n");
                for b in &alg.bands {
                    text += &format!(
                        "  [{:.10}, {:.10}]  multiplicity {}\n",
                        b.lo, b.hi, b.multiplicity
                    );
                }
            }
        }
        if let Some(c) = &rep.check {
            out.insert(
                "check".into(),
                json!({"edges_agree": c.edges_agree, "max_edge_difference": json_num(c.max_edge_difference)}),
            );
            text += &format!(
                "check (Floquet vs algebraic): multiplicities agree, largest edge difference {:.2e}\n",
                c.max_edge_difference
            );
        }
        if points.is_some() {
            alg_json.insert(
                "points".into(),
                json!(alg
                    .points
                    .iter()
                    .map(|&(l, m)| json!({"lambda": json_num(l), "multiplicity": m}))
                    .collect::<Vec<_>>()),
            );
            if !use_floquet {
                text += "points (algebraic route):\n";
                for &(l, m) in &alg.points {
                    text += &format!("  λ = {l}: multiplicity {m}\n");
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
                json!("algebraic (Theorem 4: purely imaginary roots of (spectop))"),
            );
        }
        out.insert("algebraic".into(), Value::Object(alg_json));
    }
    if let Some(bs) = &rep.bands {
        out.insert(
            "method".into(),
            json!("band functions of the Floquet–Bloch operators (Hill's method), multiplicities confirmed on the monodromy"),
        );
        band_json(bs, &mut out);
    } else if use_floquet {
        out.insert("method".into(), json!("floquet (monodromy at points)"));
    }
    if let Some(path) = &args.plot {
        text += &format!("band diagram drawn in {}\n", path.display());
    }
    if args.json {
        let mut s = serde_json::to_string(&Value::Object(out)).expect("plain JSON");
        // the points, serialised directly (a list of 10⁴ points as a JSON tree would cost
        // more than computing it)
        if let Some(p) = points_raw {
            s.pop();
            if s.len() > 1 {
                s.push(',');
            }
            s += "\"points\":";
            s += &p;
            s.push('}');
        }
        Ok(s + "\n")
    } else {
        Ok(text)
    }
}

fn structure_name(s: Structure) -> String {
    match s {
        Structure::Scalar => "scalar: band functions monotone on (0, π) (a theorem)".into(),
        Structure::Decoupled(n) => format!(
            "decoupled into {n} scalar operators by a constant rotation: band functions monotone (a theorem)"
        ),
        Structure::Coupled => "coupled: band functions certified monotone between located extrema".into(),
    }
}

/// What the band structure guarantees, in one paragraph.
fn guarantee_text(bs: &BandStructure, c: &Certificate) -> String {
    let mut g = format!(
        "guarantee: every periodic and antiperiodic eigenvalue in the window is an eigenvalue of a \
         Hill matrix ({} Fourier modes{}, {}×{}, eigenvalue error {:.1e}), found with its \
         multiplicity; {} ({} θ-evaluations, {} interior extrema, {} crossings); gaps \
         narrower than the resolution r(λ) = max({:.0e}·|λ|, {:.1e}) ({:.1e} at the top of the \
         window) are reported as closed within r",
        c.hill_modes,
        if c.hill_local {
            " near the window"
        } else {
            ""
        },
        c.hill_size,
        c.hill_size,
        c.eigenvalue_error,
        structure_name(c.structure),
        c.theta_evaluations,
        c.extrema,
        c.crossings,
        bs.resolution_relative,
        bs.resolution_floor,
        bs.resolution
    );
    g += &format!(
        "; multiplicities confirmed on the monodromy on {} of {} bands and gaps{}",
        c.monodromy_confirmed,
        c.monodromy_confirmed + c.monodromy_skipped,
        if c.monodromy_skipped > 0 {
            format!(
                " (the others narrower than {:.0e} or at an edge within the monodromy's error)",
                dressing::spectral::bands::CONFIRM_MIN_WIDTH
            )
        } else {
            String::new()
        }
    );
    if !c.uncertain.is_empty() {
        g += &format!(
            "; NOT certified: {} places where a band function could not be resolved: {}",
            c.uncertain.len(),
            c.uncertain
                .iter()
                .map(|u| format!(
                    "band {} near λ ∈ [{:.10}, {:.10}]",
                    u.band, u.lambda.0, u.lambda.1
                ))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    g + "\n"
}

fn band_text(bs: &BandStructure) -> String {
    let (lo, hi) = bs.window;
    let mut text = String::new();
    if let Some(c) = &bs.certificate {
        text += &guarantee_text(bs, c);
    }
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
            "  {:.10}  {:<12}  {} -> {}  (± {:.0e})\n",
            e.lambda,
            e.kind.name(),
            e.mult_below,
            e.mult_above,
            e.error
        );
    }
    if !bs.closed_gaps.is_empty() {
        text += "closed gaps (closed within the resolution r(λ)):\n";
        for g in &bs.closed_gaps {
            text += &format!(
                "  {:.10}  {}  (inside a band of multiplicity {})\n",
                g.lambda,
                g.kind.name(),
                g.multiplicity
            );
        }
    }
    text
}

fn band_json(bs: &BandStructure, out: &mut serde_json::Map<String, Value>) {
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
            .map(
                |g| json!({"lambda": json_num(g.lambda), "kind": g.kind.name(),
                "multiplicity": g.multiplicity, "width": json_num(g.width)})
            )
            .collect::<Vec<_>>()),
    );
    out.insert("resolution".into(), json_num(bs.resolution));
    out.insert(
        "resolution_relative".into(),
        json_num(bs.resolution_relative),
    );
    out.insert("resolution_floor".into(), json_num(bs.resolution_floor));
    out.insert("evaluations".into(), json!(bs.evaluations));
    if let Some(c) = &bs.certificate {
        out.insert(
            "certificate".into(),
            json!({
                "structure": match c.structure { Structure::Scalar => "scalar".to_string(),
                    Structure::Decoupled(n) => format!("decoupled({n})"), Structure::Coupled => "coupled".to_string() },
                "hill_modes": c.hill_modes,
                "hill_size": c.hill_size,
                "hill_local_basis": c.hill_local,
                "eigenvalue_error": json_num(c.eigenvalue_error),
                "theta_evaluations": c.theta_evaluations,
                "extrema": c.extrema,
                "crossings": c.crossings,
                "uncertain": c.uncertain.iter().map(|u| json!({"band": u.band,
                    "theta": [json_num(u.theta.0), json_num(u.theta.1)],
                    "lambda": [json_num(u.lambda.0), json_num(u.lambda.1)]})).collect::<Vec<_>>(),
                "monodromy_confirmed": c.monodromy_confirmed,
                "monodromy_skipped": c.monodromy_skipped,
            }),
        );
        out.insert("guarantee".into(), json!(guarantee_text(bs, c).trim_end()));
    }
}

fn complex_str(z: &num_complex::Complex64) -> String {
    let sign = if z.im < 0.0 { '-' } else { '+' };
    format!("{:.12} {sign} {:.12}i", z.re, z.im.abs())
}

fn points_text(rep: &PointsReport) -> String {
    let mut text = match rep.monodromy {
        PointsMonodromy::Window { windows, max_blocks } => format!(
            "points: window monodromies ({windows} shared window{}, {max_blocks} blocks at most)\n",
            if windows == 1 { "" } else { "s" }
        ),
        PointsMonodromy::Magnus { order, steps, error_estimate } => format!(
            "points: Magnus {order} monodromy with {steps} steps per period (error estimate {error_estimate:.1e})\n"
        ),
    };
    if !rep.self_adjoint {
        text += "note: the potential is not real symmetric (not self-adjoint): the multipliers are \
                 accurate to the monodromy's error, but the spectrum is not a union of real bands and \
                 the multiplicity (multipliers with |τ| = 1 within the tolerance) is not certified\n";
    }
    for p in &rep.points {
        let c = &p.count;
        let detail = if c.near > 0 {
            format!(
                "{} on the unit circle and {} within error of it: at a band edge (or a collision of \
                 multipliers) within the monodromy's error {:.0e}",
                c.on, c.near, p.error
            )
        } else {
            format!(
                "{} of {} multipliers on the unit circle",
                c.on,
                p.multipliers.len()
            )
        };
        text += &format!(
            "  λ = {}: multiplicity {} ({detail})\n    multipliers {}\n",
            p.lambda,
            p.multiplicity(),
            p.multipliers
                .iter()
                .map(complex_str)
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    text
}

/// One point of `--at` in the JSON output.
#[derive(serde::Serialize)]
struct PointJson {
    lambda: f64,
    multiplicity: usize,
    on_circle: usize,
    within_error_of_circle: usize,
    at_edge_within_error: bool,
    error_estimate: f64,
    multipliers: Vec<[f64; 2]>,
}

/// The points as a JSON array (non-finite numbers become null), and the monodromy used.
fn points_json(rep: &PointsReport) -> (String, Value) {
    let pts: Vec<PointJson> = rep
        .points
        .iter()
        .map(|p| PointJson {
            lambda: p.lambda,
            multiplicity: p.multiplicity(),
            on_circle: p.count.on,
            within_error_of_circle: p.count.near,
            at_edge_within_error: p.at_edge_within_error(),
            error_estimate: p.error,
            multipliers: p.multipliers.iter().map(|z| [z.re, z.im]).collect(),
        })
        .collect();
    let pts = serde_json::to_string(&pts).expect("plain JSON");
    let m = match rep.monodromy {
        PointsMonodromy::Window {
            windows,
            max_blocks,
        } => {
            json!({"monodromy": "window", "windows": windows, "max_blocks": max_blocks})
        }
        PointsMonodromy::Magnus {
            order,
            steps,
            error_estimate,
        } => json!({"monodromy": "magnus",
            "magnus_order": order, "steps_per_period": steps, "relative_error_estimate": json_num(error_estimate)}),
    };
    (pts, m)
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
    let (levels, method) = match &args.plot {
        Some(path) => {
            // the first levels' eigenfunctions: at most d per level
            let funcs = crate::plot::LEVEL_PANELS * spec.potential.dim();
            let pic = dressing::pictures::levels_picture(&spec, args.count, funcs, 801)
                .map_err(|e| UserError::file(file, e))?;
            let title = picture_title(&prob.title, file);
            write_picture(path, &crate::plot::levels_figure(&title, &pic))?;
            (pic.levels.levels, pic.method)
        }
        None => dressing::spectral::discrete::levels(&spec, args.count)
            .map_err(|e| UserError::file(file, e))?,
    };
    if args.json {
        Ok(serde_json::to_string(&json!({
            "problem": file.display().to_string(),
            "potential": spec.description,
            "method": method,
            "levels": levels_json(&levels),
            "plot": args.plot.as_ref().map(|p| p.display().to_string()),
        }))
        .expect("plain JSON")
            + "\n")
    } else {
        let mut s = format!("{}\n{method}\n", spec.description);
        if let Some(p) = &args.plot {
            s += &format!("levels and eigenfunctions drawn in {}\n", p.display());
        }
        for l in &levels {
            // fixed-point digits for levels of ordinary size, scientific for tiny or huge ones
            let lambda = if l.lambda == 0.0 || (1e-3..1e9).contains(&l.lambda.abs()) {
                format!("{:.12}", l.lambda + 0.0)
            } else {
                format!("{:.12e}", l.lambda)
            };
            s += &format!(
                "  λ = {lambda}  multiplicity {}  (error ≤ {:.1e})\n",
                l.multiplicity, l.error
            );
        }
        Ok(s)
    }
}

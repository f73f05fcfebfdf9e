//! `--plot FILE.svg|png` of `spectrum`, `simulate` and `eigen`: the pictures of one's own
//! problem, in the house style of the paper's figures (the renderer of [`crate::figures`]).
//!
//! Presentation only: every number drawn comes from `dressing::pictures` (the exponents and
//! their curves, the bands, edges and closed gaps, the potential's samples, the breaks and
//! drifts of a run, the levels, wells and eigenfunctions). Here they are laid out in panels.

use crate::figures::{
    superscript, Figure, Panel, Rect, Shape, Swatch, VLine, BLUE, GREEN, GREY_DARK, GREY_MID,
    ORANGE, PURPLE, RED,
};
use dressing::pictures::{LevelsPicture, PotentialSamples, RunPicture, SpectrumPicture};
use dressing::spectral::spectrum::Route;
use dressing::{EdgeKind, Simulation};
use plotters::style::RGBColor;

/// Curve colours, in order (entries of U, state components, invariants, eigenfunctions).
const PALETTE: [RGBColor; 10] = [
    BLUE,
    ORANGE,
    GREEN,
    PURPLE,
    RED,
    RGBColor(140, 86, 75),
    RGBColor(23, 160, 180),
    RGBColor(188, 160, 20),
    RGBColor(220, 90, 170),
    RGBColor(90, 90, 90),
];

/// Curves with a legend entry each only up to this many in a panel (more would fill the
/// picture with legend).
const MAX_LABELLED: usize = 12;

pub(crate) fn colour(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}

/// A grey for a band of multiplicity `m` out of at most `max`: darker for larger m.
fn band_grey(m: usize, max: usize) -> RGBColor {
    let t = m as f64 / max.max(1) as f64;
    let v = (215.0 - 195.0 * t).round() as u8;
    RGBColor(v, v, v)
}

/// Subscript digits, for the indices of Uᵢⱼ.
pub(crate) fn sub(n: usize) -> String {
    n.to_string()
        .chars()
        .map(|c| ['₀', '₁', '₂', '₃', '₄', '₅', '₆', '₇', '₈', '₉'][c as usize - '0' as usize])
        .collect()
}

/// A range (lo, hi) around the finite values, widened by 5% (and to a unit range when
/// they are all equal).
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    if hi - lo < 1e-12 * (1.0 + lo.abs()) {
        return (lo - 0.5, hi + 0.5);
    }
    let m = 0.05 * (hi - lo);
    (lo - m, hi + m)
}

/// A range for values that may blow up (a run near a pole): the 2nd to 98th percentile,
/// widened by half its width on each side, unless all values fit in twice that.
fn robust_range(values: &[f64]) -> (f64, f64) {
    let mut v: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    if v.is_empty() {
        return (-1.0, 1.0);
    }
    v.sort_by(f64::total_cmp);
    let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
    let (a, b) = (q(0.02), q(0.98));
    let w = (b - a).max(1e-12 * (1.0 + a.abs()));
    let (lo, hi) = (v[0], v[v.len() - 1]);
    if hi - lo <= 3.0 * w {
        range(v.into_iter())
    } else {
        (a - 0.5 * w, b + 0.5 * w)
    }
}

fn edge_style(kind: EdgeKind) -> (Shape, RGBColor, &'static str) {
    match kind {
        EdgeKind::Periodic => (Shape::Triangle, BLUE, "periodic edge (τ = 1)"),
        EdgeKind::Antiperiodic => (Shape::Square, GREEN, "antiperiodic edge (τ = −1)"),
        EdgeKind::Resonance => (
            Shape::Cross,
            PURPLE,
            "resonance edge (multipliers meet off ±1)",
        ),
        EdgeKind::RealMultiplier => (Shape::Dot, GREY_DARK, "edge at τ = ±1"),
        _ => (Shape::Cross, GREY_MID, "edge of unknown kind"),
    }
}

/// The band diagram: exponents of the bounded solutions with the band strip, growth rates,
/// and the potential's entries.
pub fn spectrum_figure(title: &str, pic: &SpectrumPicture) -> Figure {
    let (lo, hi) = pic.window;
    let algebraic = pic.route == Route::Algebraic;
    let (im_name, re_name) = if algebraic {
        ("Im μ", "Re μ")
    } else {
        ("Im κ", "Re κ")
    };
    // 1. the quasi-momenta, the band strip under them
    let (ylo, yhi) = match pic.potential.period {
        Some(t) if !algebraic => {
            let q = std::f64::consts::PI / t;
            (-1.05 * q, 1.05 * q)
        }
        _ => range(pic.quasi_momenta.iter().flatten().map(|p| p.1)),
    };
    let span = yhi - ylo;
    let y_lo = ylo - 0.2 * span;
    let (s0, s1) = (y_lo + 0.03 * span, y_lo + 0.1 * span);
    let mid = 0.5 * (s0 + s1);
    let what = if algebraic {
        format!("{title}: imaginary roots μ of (spectop)")
    } else {
        format!("{title}: Floquet exponents κ = ln τ / T")
    };
    let mut p1 = Panel::new(what, "λ", im_name, (lo, hi), (y_lo, yhi));
    p1.y_ticks_from = ylo;
    let label = if algebraic {
        "Im μ, μ a root of (spectop)"
    } else {
        "Im κ (quasi-momentum), |τ| = 1"
    };
    for (k, piece) in pic.quasi_momenta.iter().enumerate() {
        p1.curve((k == 0).then(|| label.to_string()), BLUE, piece);
    }
    let max_m = 2 * pic.potential.entries.iter().map(|e| e.i).max().unwrap_or(1);
    let mut seen: Vec<usize> = pic.bands.iter().map(|b| b.multiplicity).collect();
    seen.sort_unstable();
    seen.dedup();
    for m in seen.iter().rev() {
        p1.swatches.push(Swatch {
            label: format!("band, multiplicity {m}"),
            color: band_grey(*m, max_m),
        });
    }
    for b in &pic.bands {
        let (x0, x1) = (b.lo.max(lo), b.hi.min(hi));
        p1.rects.push(Rect {
            x0,
            x1,
            y0: s0,
            y1: s1,
            color: band_grey(b.multiplicity, max_m),
        });
        if x1 - x0 > 0.035 * (hi - lo) {
            p1.texts.push((
                0.5 * (x0 + x1) - 0.006 * (hi - lo),
                s1 + 0.075 * span,
                b.multiplicity.to_string(),
            ));
        }
    }
    let mut kinds: Vec<EdgeKind> = Vec::new();
    for e in &pic.edges {
        if !kinds.contains(&e.kind) {
            kinds.push(e.kind);
        }
    }
    for kind in kinds {
        let (shape, c, name) = edge_style(kind);
        let pts = pic
            .edges
            .iter()
            .filter(|e| e.kind == kind)
            .map(|e| (e.lambda, mid))
            .collect();
        p1.mark(shape, c, Some(name.to_string()), pts);
    }
    if !pic.closed_gaps.is_empty() {
        let pts = pic.closed_gaps.iter().map(|g| (g.lambda, mid)).collect();
        p1.mark(Shape::Ring, RED, Some("closed gap".into()), pts);
    }
    // 2. the growth rates
    let (glo, ghi) = range(pic.growth_rates.iter().flatten().map(|p| p.1));
    let mut p2 = Panel::new(
        format!(
            "growth rates {re_name} of all {} exponents",
            2 * (max_m / 2)
        ),
        "λ",
        re_name,
        (lo, hi),
        (glo, ghi),
    );
    for (k, piece) in pic.growth_rates.iter().enumerate() {
        p2.curve(
            (k == 0).then(|| format!("{re_name} (growth rate)")),
            ORANGE,
            piece,
        );
    }
    // 3. the potential
    let p3 = potential_panel(&pic.potential);
    Figure {
        name: "spectrum",
        rows: 3,
        cols: 1,
        size: (1000, 1060),
        panels: vec![p1, p2, p3],
        csv_header: "",
        csv_rows: Vec::new(),
    }
}

fn potential_panel(pot: &PotentialSamples) -> Panel {
    let xs = &pot.xs;
    let (x0, x1) = (xs[0], xs[xs.len() - 1]);
    let all = pot
        .entries
        .iter()
        .flat_map(|e| e.re.iter().chain(e.im.iter().flatten()))
        .copied();
    let title = match pot.period {
        Some(t) => format!("entries of U(x) over one period T = {}", short(t)),
        None => format!(
            "entries of U(x) on [{}, {}] (quasi-periodic: no period)",
            short(x0),
            short(x1)
        ),
    };
    let mut p = Panel::new(title, "x", "U(x)", (x0, x1), range(all));
    let labelled = pot.entries.len() <= MAX_LABELLED;
    for (k, e) in pot.entries.iter().enumerate() {
        let name = format!("U{}{}", sub(e.i), sub(e.j));
        let pts: Vec<(f64, f64)> = xs.iter().copied().zip(e.re.iter().copied()).collect();
        let re_label = if e.im.is_some() {
            format!("Re {name}")
        } else {
            name.clone()
        };
        p.curve(labelled.then_some(re_label), colour(k + 2), &pts);
        if let Some(im) = &e.im {
            let pts: Vec<(f64, f64)> = xs.iter().copied().zip(im.iter().copied()).collect();
            p.curve(labelled.then(|| format!("Im {name}")), colour(k + 2), &pts);
            if let Some(c) = p.curves.last_mut() {
                c.dashed = true;
            }
        }
    }
    p
}

/// A number for a title: up to 6 significant digits.
fn short(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// The run: state components against x and the drift of each invariant (log scale), the
/// lines broken at poles.
pub fn run_figure(title: &str, run: &Simulation, pic: &RunPicture) -> Figure {
    let traj = &run.trajectory;
    let xs = &traj.xs;
    let (x0, x1) = (run.spec.x_start, run.spec.x_end);
    let (xa, xb) = (x0.min(x1), x0.max(x1));
    let n = traj.coordinate_names.len();
    let all: Vec<f64> = traj.states.iter().flatten().copied().collect();
    let mut p1 = Panel::new(
        format!("{title}: the {n} state components"),
        "x",
        "state",
        (xa, xb),
        robust_range(&all),
    );
    let labelled = n <= MAX_LABELLED;
    for (c, name) in traj.coordinate_names.iter().enumerate() {
        for (k, s) in pic.stretches.iter().enumerate() {
            let pts: Vec<(f64, f64)> = s.clone().map(|i| (xs[i], traj.states[i][c])).collect();
            p1.curve((labelled && k == 0).then(|| name.clone()), colour(c), &pts);
        }
    }
    let mut lines = Vec::new();
    for (k, &x) in pic.poles.iter().enumerate() {
        lines.push(VLine {
            x,
            color: RED,
            label: (k == 0).then(|| "pole (crossed in the complex plane)".to_string()),
        });
    }
    if let Some(x) = pic.stopped_at {
        lines.push(VLine {
            x,
            color: GREY_DARK,
            label: Some("the run stopped here".into()),
        });
    }
    // the drifts, as decimal logarithms (zero drifts are left out)
    let logs: Vec<Vec<f64>> = pic
        .drift
        .iter()
        .map(|d| {
            d.iter()
                .map(|v| if *v > 0.0 { v.log10() } else { f64::NAN })
                .collect()
        })
        .collect();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in logs.iter().flatten().filter(|v| v.is_finite()) {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    let (lo, hi) = if lo.is_finite() {
        let (a, b) = (lo.floor().max(-18.0), hi.ceil());
        (a, if b - a < 2.0 { a + 2.0 } else { b })
    } else {
        (-17.0, -15.0)
    };
    let mut p2 = Panel::new(
        "relative drift of each invariant, |I(x) − I(x₀)| / |I(x₀)|".into(),
        "x",
        "relative drift",
        (xa, xb),
        (lo, hi),
    );
    p2.y_log = true;
    let names: Vec<&str> = traj.initial.iter().map(|i| i.name.as_str()).collect();
    let labelled = names.len() <= MAX_LABELLED;
    for (k, l) in logs.iter().enumerate() {
        for (j, s) in pic.stretches.iter().enumerate() {
            // pieces of finite values inside each stretch
            let mut piece: Vec<(f64, f64)> = Vec::new();
            let mut first = true;
            for i in s.clone().chain(std::iter::once(usize::MAX)) {
                let v = if i == usize::MAX { f64::NAN } else { l[i] };
                if v.is_finite() {
                    piece.push((xs[i], v));
                } else if !piece.is_empty() {
                    let label = (labelled && j == 0 && first).then(|| names[k].to_string());
                    if piece.len() == 1 {
                        let (x, y) = piece[0];
                        piece.push((x, y));
                    }
                    p2.curve(label, colour(k), &piece);
                    first = false;
                    piece.clear();
                }
            }
        }
    }
    p1.vlines = lines;
    p2.vlines = pic
        .poles
        .iter()
        .map(|&x| VLine {
            x,
            color: RED,
            label: None,
        })
        .chain(pic.stopped_at.map(|x| VLine {
            x,
            color: GREY_DARK,
            label: None,
        }))
        .collect();
    Figure {
        name: "run",
        rows: 2,
        cols: 1,
        size: (1000, 860),
        panels: vec![p1, p2],
        csv_header: "",
        csv_rows: Vec::new(),
    }
}

/// How many levels get a panel of eigenfunctions.
pub const LEVEL_PANELS: usize = 3;

/// The levels in their wells, and the eigenfunctions of the first [`LEVEL_PANELS`] levels.
pub fn levels_figure(title: &str, pic: &LevelsPicture) -> Figure {
    let ef = &pic.levels;
    let xs = &ef.xs;
    let (x0, x1) = (xs[0], xs[xs.len() - 1]);
    let levels = &ef.levels;
    let top = levels.last().map_or(1.0, |l| l.lambda);
    let bottom = pic.wells[0].iter().copied().fold(f64::INFINITY, f64::min);
    let bottom = bottom.min(levels.first().map_or(0.0, |l| l.lambda));
    let h = (top - bottom).max(1.0);
    let mut p1 = Panel::new(
        format!("{title}: {} levels in the wells of U(x)", levels.len()),
        "x",
        "λ",
        (x0, x1),
        (bottom - 0.08 * h, top + 0.12 * h),
    );
    let d = pic.wells.len();
    for (k, w) in pic.wells.iter().enumerate() {
        let pts: Vec<(f64, f64)> = xs.iter().copied().zip(w.iter().copied()).collect();
        let label = if d == 1 {
            "U(x)".to_string()
        } else {
            format!("eigenvalue {} of U(x)", k + 1)
        };
        p1.curve(Some(label), if k == 0 { GREY_DARK } else { GREY_MID }, &pts);
    }
    for (k, l) in levels.iter().enumerate() {
        let label = (k == 0).then(|| "level (multiplicity written at its right)".to_string());
        p1.curve(label, PURPLE, &[(x0, l.lambda), (x1, l.lambda)]);
        p1.texts.push((
            x1 - 0.1 * (x1 - x0),
            l.lambda + 0.012 * h,
            format!("×{}", l.multiplicity),
        ));
    }
    let mut panels = vec![p1];
    for (lev, l) in levels.iter().enumerate().take(LEVEL_PANELS) {
        let funcs: Vec<_> = ef.functions.iter().filter(|f| f.level == lev).collect();
        if funcs.is_empty() {
            continue;
        }
        let all = funcs
            .iter()
            .flat_map(|f| f.components.iter().flatten())
            .copied();
        let mut p = Panel::new(
            format!(
                "level {}: λ = {}, multiplicity {}",
                lev + 1,
                short(l.lambda),
                l.multiplicity
            ),
            "x",
            "ψ(x)",
            (x0, x1),
            range(all),
        );
        for (j, f) in funcs.iter().enumerate() {
            for (c, comp) in f.components.iter().enumerate() {
                let pts: Vec<(f64, f64)> = xs.iter().copied().zip(comp.iter().copied()).collect();
                let name = if funcs.len() > 1 {
                    format!("ψ{}{}", superscript(&(j + 1).to_string()), sub(c + 1))
                } else {
                    format!("ψ{}", sub(c + 1))
                };
                p.curve(Some(name), colour(c), &pts);
                if j > 0 {
                    if let Some(cv) = p.curves.last_mut() {
                        cv.dashed = true;
                    }
                }
            }
        }
        panels.push(p);
    }
    let n = panels.len();
    let (rows, cols) = if n <= 2 { (n, 1) } else { (n.div_ceil(2), 2) };
    Figure {
        name: "levels",
        rows,
        cols,
        size: (
            1000,
            if rows == 1 {
                480
            } else {
                380 * rows as u32 + 60
            },
        ),
        panels,
        csv_header: "",
        csv_rows: Vec::new(),
    }
}

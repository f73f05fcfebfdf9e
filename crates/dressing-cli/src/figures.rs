//! `dressing figures`: the paper's figures as SVG, PNG (2× resolution) and CSV.
//!
//! Presentation only: the data of every figure comes from `dressing::paper::figures` (the
//! curves as branches over the vertical variable, the bands, the markers). Here each figure
//! is laid out ([`Figure`]: panels, curves, band strips, markers, titles), drawn by one
//! renderer on the SVG and the bitmap backend of plotters, and its data written as CSV.

use crate::error::UserError;
use crate::output::{csv_num, write_atomic};
use dressing::paper::figures::{self, grid};
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};

/// The embedded font (DejaVu Sans, licence in `assets/DejaVuSans-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

/// Arguments of `dressing figures`.
#[derive(Debug, clap::Args)]
pub struct FiguresArgs {
    /// Output folder: writes OUT/figures/NAME.svg, OUT/figures/NAME.png and OUT/data/NAME.csv.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

pub(crate) const BLUE: RGBColor = RGBColor(31, 90, 170);
pub(crate) const ORANGE: RGBColor = RGBColor(214, 110, 20);
pub(crate) const GREEN: RGBColor = RGBColor(30, 140, 70);
pub(crate) const PURPLE: RGBColor = RGBColor(130, 60, 160);
pub(crate) const RED: RGBColor = RGBColor(200, 30, 30);
pub(crate) const GREY_DARK: RGBColor = RGBColor(20, 20, 20);
pub(crate) const GREY_MID: RGBColor = RGBColor(110, 110, 110);
pub(crate) const GREY_LIGHT: RGBColor = RGBColor(185, 185, 185);

/// A polyline made of pieces (clipped to the panel window).
pub(crate) struct Curve {
    pub label: Option<String>,
    pub color: RGBColor,
    pub dashed: bool,
    pub pieces: Vec<Vec<(f64, f64)>>,
}

/// A filled rectangle in data coordinates.
pub(crate) struct Rect {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
    pub color: RGBColor,
}

/// A legend entry for rectangles (bands).
pub(crate) struct Swatch {
    pub label: String,
    pub color: RGBColor,
}

/// The shape of a point marker.
#[derive(Clone, Copy, PartialEq)]
pub(crate) enum Shape {
    /// An open circle (closed gaps, λ₀).
    Ring,
    /// A filled triangle.
    Triangle,
    /// A filled square.
    Square,
    /// A cross.
    Cross,
    /// A filled disc.
    Dot,
}

/// Point markers of one kind, with a legend label.
pub(crate) struct Marks {
    pub shape: Shape,
    pub color: RGBColor,
    pub label: Option<String>,
    pub points: Vec<(f64, f64)>,
}

/// A dashed vertical line across the panel (a pole, the end of a run).
pub(crate) struct VLine {
    pub x: f64,
    pub color: RGBColor,
    pub label: Option<String>,
}

pub(crate) struct Panel {
    pub title: String,
    pub x_desc: String,
    pub y_desc: String,
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub curves: Vec<Curve>,
    pub rects: Vec<Rect>,
    pub swatches: Vec<Swatch>,
    pub marks: Vec<Marks>,
    pub vlines: Vec<VLine>,
    /// Free text at data coordinates.
    pub texts: Vec<(f64, f64, String)>,
    /// No y tick labels below this value (the strip area under the curves).
    pub y_ticks_from: f64,
    /// The y values are decimal logarithms: ticks read 10ⁿ.
    pub y_log: bool,
    /// How many x tick labels at most.
    pub x_labels: usize,
}

impl Panel {
    pub fn new(title: String, x_desc: &str, y_desc: &str, x: (f64, f64), y: (f64, f64)) -> Self {
        Panel {
            title,
            x_desc: x_desc.to_string(),
            y_desc: y_desc.to_string(),
            x,
            y,
            curves: Vec::new(),
            rects: Vec::new(),
            swatches: Vec::new(),
            marks: Vec::new(),
            vlines: Vec::new(),
            texts: Vec::new(),
            y_ticks_from: f64::NEG_INFINITY,
            y_log: false,
            x_labels: 9,
        }
    }

    /// Adds a curve, clipping the polyline to the window (pieces split where it leaves).
    pub fn curve(&mut self, label: Option<String>, color: RGBColor, pts: &[(f64, f64)]) {
        let pieces = clip_polyline(pts, self.x, self.y);
        self.curves.push(Curve {
            label,
            color,
            dashed: false,
            pieces,
        });
    }

    /// Adds markers of one shape.
    pub fn mark(
        &mut self,
        shape: Shape,
        color: RGBColor,
        label: Option<String>,
        points: Vec<(f64, f64)>,
    ) {
        self.marks.push(Marks {
            shape,
            color,
            label,
            points,
        });
    }
}

pub(crate) struct Figure {
    pub name: &'static str,
    pub rows: usize,
    pub cols: usize,
    pub size: (u32, u32),
    pub panels: Vec<Panel>,
    pub csv_header: &'static str,
    pub csv_rows: Vec<Vec<f64>>,
}

// ---------------------------------------------------------------------------------------------
// Geometry helpers
// ---------------------------------------------------------------------------------------------

/// Liang–Barsky clipping of the segment p–q to the box; `None` if it misses.
fn clip_segment(
    p: (f64, f64),
    q: (f64, f64),
    x: (f64, f64),
    y: (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (pk, qk) in [
        (-dx, p.0 - x.0),
        (dx, x.1 - p.0),
        (-dy, p.1 - y.0),
        (dy, y.1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let t = qk / pk;
            if pk < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then_some((
        (p.0 + t0 * dx, p.1 + t0 * dy),
        (p.0 + t1 * dx, p.1 + t1 * dy),
    ))
}

pub(crate) fn clip_polyline(
    pts: &[(f64, f64)],
    x: (f64, f64),
    y: (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for w in pts.windows(2) {
        let ok = w[0].0.is_finite() && w[0].1.is_finite() && w[1].0.is_finite();
        match clip_segment(w[0], w[1], x, y).filter(|_| ok && w[1].1.is_finite()) {
            Some((a, b)) => {
                if cur.last() != Some(&a) {
                    if cur.len() > 1 {
                        out.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                    cur.push(a);
                }
                cur.push(b);
            }
            None => {
                if cur.len() > 1 {
                    out.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
        }
    }
    if cur.len() > 1 {
        out.push(cur);
    }
    out
}

fn lib_err(e: dressing::paper::PaperError) -> UserError {
    UserError::usage(format!("cannot compute {}: {}", e.step, e.message))
}

fn band_color(m: usize, max: usize) -> RGBColor {
    if m >= max {
        GREY_DARK
    } else if max > 4 && m + 2 == max {
        GREY_MID
    } else {
        GREY_LIGHT
    }
}

// ---------------------------------------------------------------------------------------------
// The figures
// ---------------------------------------------------------------------------------------------

fn pseudo_mathieu() -> Result<Figure, UserError> {
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    let (lx, ly) = ((-3.0, 16.0), (-3.5, 3.5));
    let rhos = grid(ly.0, ly.1, 1400);
    for (pi, a) in [1.0_f64, 2.0, 3.0].into_iter().enumerate() {
        let data = figures::pseudo_mathieu(a, &rhos, 4).map_err(lib_err)?;
        debug_assert!(data.residual < 1e-6);
        let mut p = Panel::new(format!("A = {a}"), "λ", "ρ", lx, ly);
        for (bi, pts) in data.branches.iter().enumerate() {
            rows.extend(
                pts.iter()
                    .map(|&(l, r)| vec![pi as f64, 0.0, bi as f64, l, r]),
            );
            let label = (pi == 0).then(|| {
                if bi == 0 {
                    "λ₋(ρ) = 1 + ρ² − √(4ρ² + A²)".to_string()
                } else {
                    "λ₊(ρ) = 1 + ρ² + √(4ρ² + A²)".to_string()
                }
            });
            p.curve(label, if bi == 0 { BLUE } else { ORANGE }, pts);
        }
        let th = 0.12;
        for b in &data.bands {
            let hi = b.hi.min(lx.1);
            rows.push(vec![pi as f64, 1.0, b.multiplicity as f64, b.lo, hi]);
            p.rects.push(Rect {
                x0: b.lo,
                x1: hi,
                y0: -th,
                y1: th,
                color: band_color(b.multiplicity, 4),
            });
        }
        if pi == 0 {
            p.swatches.push(Swatch {
                label: "band, multiplicity 4".into(),
                color: GREY_DARK,
            });
            p.swatches.push(Swatch {
                label: "band, multiplicity 2".into(),
                color: GREY_LIGHT,
            });
        }
        let mut gaps = Vec::new();
        for g in data
            .closed_gaps
            .iter()
            .filter(|g| g.lambda > lx.0 && g.lambda < lx.1)
        {
            rows.push(vec![pi as f64, 2.0, g.multiplicity as f64, g.lambda, 0.0]);
            gaps.push((g.lambda, 0.0));
        }
        p.mark(Shape::Ring, RED, Some("closed gap (ρ ∈ ℤ)".into()), gaps);
        p.x_labels = 6;
        panels.push(p);
    }
    Ok(Figure {
        name: "pseudo-mathieu",
        rows: 1,
        cols: 3,
        size: (1000, 470),
        panels,
        csv_header: "panel,kind,index,x,y",
        csv_rows: rows,
    })
}

/// The 2-D top's potential under the matrix KdV flow t₂ (section 8, not a figure of the
/// paper): U₁₁, U₁₂, U₂₂ at t = 0, 0.25, 0.5.
fn kdv_top2d() -> Result<Figure, UserError> {
    let fig = figures::kdv_top2d(&[0.25, 0.5]).map_err(lib_err)?;
    let (snaps, drift, period) = (&fig.snapshots, fig.edge_drift, fig.period);
    let names = ["U₁₁", "U₁₂", "U₂₂"];
    let mut rows = Vec::new();
    let mut panels = Vec::new();
    for (e, name) in names.iter().enumerate() {
        let all = snaps.iter().flat_map(|s| s.2[e].iter().copied());
        let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        let pad = 0.08 * (hi - lo).max(1e-9);
        let title = if e == 0 {
            format!("The 2-D top's potential (Utoptil) under the matrix KdV flow t₂: {name} (edges moved by {drift:.0e})")
        } else {
            name.to_string()
        };
        let mut p = Panel::new(title, "x", name, (0.0, period), (lo - pad, hi + pad));
        for (k, (t, xs, u)) in snaps.iter().enumerate() {
            let mut pts: Vec<(f64, f64)> = xs.iter().copied().zip(u[e].iter().copied()).collect();
            if let Some(&(_, y0)) = pts.first() {
                pts.push((period, y0));
            }
            for &(x, y) in &pts {
                rows.push(vec![*t, e as f64, x, y]);
            }
            let colour = [BLUE, ORANGE, GREEN][k % 3];
            p.curve((e == 0).then(|| format!("t = {t}")), colour, &pts);
        }
        panels.push(p);
    }
    Ok(Figure {
        name: "kdv-top2d",
        rows: 3,
        cols: 1,
        size: (1000, 900),
        panels,
        csv_header: "t,entry,x,u",
        csv_rows: rows,
    })
}

fn oscillator_potential() -> Result<Figure, UserError> {
    let xs = grid(-15.0, 15.0, 3000);
    let [u11, u12, u22] = figures::oscillator_potential(&xs).map_err(lib_err)?;
    let rows: Vec<Vec<f64>> = (0..xs.len())
        .map(|i| vec![xs[i], u11[i], u12[i], u22[i]])
        .collect();
    let pts =
        |v: &[f64]| -> Vec<(f64, f64)> { xs.iter().copied().zip(v.iter().copied()).collect() };
    let ymax11 = u11.iter().chain(&u22).fold(0.0_f64, |m, v| m.max(*v));
    let ymin11 = u11.iter().chain(&u22).fold(0.0_f64, |m, v| m.min(*v));
    let ymax12 = u12.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let (alpha, k, gamma, phase) = figures::OSCILLATOR_PARAMETERS;
    let title = format!("α = {alpha}, k = {k}, γ = {gamma}, ω₁ − ω₀ = {phase}");
    let mut p1 = Panel::new(
        format!("diagonal of (pot2), {title}"),
        "x",
        "U₁₁, U₂₂",
        (-15.0, 15.0),
        (ymin11 - 0.05 * ymax11, 1.05 * ymax11),
    );
    p1.curve(Some("U₁₁(x)".into()), BLUE, &pts(&u11));
    p1.curve(
        Some("U₂₂(x) (for comparison)".into()),
        GREY_LIGHT,
        &pts(&u22),
    );
    let mut p2 = Panel::new(
        format!("U₁₂ of (pot2), {title}"),
        "x",
        "U₁₂",
        (-15.0, 15.0),
        (-1.08 * ymax12, 1.08 * ymax12),
    );
    p2.curve(Some("U₁₂(x)".into()), ORANGE, &pts(&u12));
    Ok(Figure {
        name: "oscillator-potential",
        rows: 2,
        cols: 1,
        size: (1000, 780),
        panels: vec![p1, p2],
        csv_header: "x,U11,U12,U22",
        csv_rows: rows,
    })
}

fn oscillator_phieq() -> Result<Figure, UserError> {
    let xs = grid(-60.0, 60.0, 12000);
    let sols = figures::oscillator_phieq(&xs).map_err(lib_err)?;
    let rows: Vec<Vec<f64>> = xs
        .iter()
        .enumerate()
        .map(|(i, &x)| vec![x, sols[0][i], sols[1][i], sols[2][i], sols[3][i]])
        .collect();
    let labels = [
        "(φ(0), φ′(0)) = (1, 0)",
        "(φ(0), φ′(0)) = (0, 1)",
        "(φ(0), φ′(0)) = (i, 0)",
        "(φ(0), φ′(0)) = (0, i)",
    ];
    let colors = [BLUE, ORANGE, GREEN, PURPLE];
    let mut panels = Vec::new();
    for (pi, pair) in [[0usize, 1], [2, 3]].into_iter().enumerate() {
        let m = pair
            .iter()
            .flat_map(|&s| sols[s].iter())
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        let mut p = Panel::new(
            format!(
                "Re φ, solutions of (phieq), k = 0.5, γ = 0.05 ({})",
                if pi == 0 {
                    "real data"
                } else {
                    "imaginary data"
                }
            ),
            "x",
            "Re φ",
            (-60.0, 60.0),
            (-1.1 * m, 1.1 * m),
        );
        for &s in &pair {
            let pts: Vec<(f64, f64)> = xs.iter().copied().zip(sols[s].iter().copied()).collect();
            p.curve(Some(labels[s].into()), colors[s], &pts);
        }
        panels.push(p);
    }
    Ok(Figure {
        name: "oscillator-phieq",
        rows: 2,
        cols: 1,
        size: (1000, 780),
        panels,
        csv_header: "x,re_phi_1_0,re_phi_0_1,re_phi_i_0,re_phi_0_i",
        csv_rows: rows,
    })
}

fn top2d_curves() -> Result<Figure, UserError> {
    let (delta, r) = (0.5, 10.0);
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    for (pi, (h, lx, ly)) in [
        (10.0, (-30.0, 40.0), (-9.0, 9.0)),
        (100.0, (-40.0, 40.0), (-15.0, 15.0)),
    ]
    .into_iter()
    .enumerate()
    {
        let lams = grid(lx.0, lx.1, 1400);
        let data =
            figures::top2d_curves(delta, r, h, &grid(ly.0, ly.1, 1600), &lams).map_err(lib_err)?;
        debug_assert!(data.residual < 1e-6);
        let span = ly.1 - ly.0;
        let y_lo = ly.0 - 0.13 * span;
        let strip_lo = y_lo + 0.025 * span;
        let strip_hi = y_lo + 0.06 * span;
        let mut p = Panel::new(
            format!("(Spectop), δ = 1/2, R = 10, h = {h}"),
            "λ",
            "ρ (real)",
            lx,
            (y_lo, ly.1),
        );
        p.y_ticks_from = ly.0;
        for (bi, pts) in data.branches.iter().enumerate() {
            rows.extend(
                pts.iter()
                    .map(|&(l, q)| vec![pi as f64, 0.0, bi as f64, l, q]),
            );
            let label =
                (pi == 0).then(|| format!("branch λ{} (ρ)", if bi == 0 { "₋" } else { "₊" }));
            p.curve(label, if bi == 0 { BLUE } else { ORANGE }, pts);
        }
        let th = 0.012 * (ly.1 - ly.0);
        for b in &data.bands {
            let hi = b.hi.min(lx.1);
            rows.push(vec![pi as f64, 1.0, b.multiplicity as f64, b.lo, hi]);
            p.rects.push(Rect {
                x0: b.lo,
                x1: hi,
                y0: -th,
                y1: th,
                color: band_color(b.multiplicity, 4),
            });
        }
        // The independent strip: the algebraic route's Sturm count on a λ grid.
        let step = (lx.1 - lx.0) / 1400.0;
        for &(l, m) in &data.strip {
            rows.push(vec![pi as f64, 3.0, m as f64, l, 0.0]);
            if m > 0 {
                p.rects.push(Rect {
                    x0: l - 0.5 * step,
                    x1: l + 0.5 * step,
                    y0: strip_lo,
                    y1: strip_hi,
                    color: band_color(m, 4),
                });
            }
        }
        p.texts.push((
            lx.0 + 0.02 * (lx.1 - lx.0),
            strip_hi + 0.035 * span,
            "multiplicity counted independently (roots μ of (spectop))".into(),
        ));
        if let Some(l0) = data.lambda0 {
            p.texts
                .push((l0 + 1.0, 0.0 + 7.0 * th, format!("λ₀ = {l0:.4}")));
            p.mark(
                Shape::Ring,
                RED,
                Some("λ₀ (lowest edge)".into()),
                vec![(l0, 0.0)],
            );
        }
        if pi == 0 {
            p.swatches.push(Swatch {
                label: "multiplicity 4".into(),
                color: GREY_DARK,
            });
            p.swatches.push(Swatch {
                label: "multiplicity 2".into(),
                color: GREY_LIGHT,
            });
        }
        panels.push(p);
    }
    Ok(Figure {
        name: "top2d-curves",
        rows: 1,
        cols: 2,
        size: (1000, 560),
        panels,
        csv_header: "panel,kind,index,x,y",
        csv_rows: rows,
    })
}

fn top3d_curves() -> Result<Figure, UserError> {
    let windows = [(-15.0, 50.0), (-35.0, 50.0), (-15.0, 45.0), (-35.0, 70.0)];
    let ymax = 11.0;
    let colors = [BLUE, ORANGE, GREEN];
    let mut panels = Vec::new();
    let mut rows = Vec::new();
    let ys = grid(-ymax, ymax, 1400);
    for (n, lx) in windows.into_iter().enumerate() {
        let data = figures::top3d_curves(n + 1, &ys, lx).map_err(lib_err)?;
        let ly = (-ymax, ymax);
        let set = &data.set;
        let g = |v: &[f64]| v.iter().map(|x| tick(*x)).collect::<Vec<_>>().join(",");
        let title = format!(
            "set {}: J = ({}), u = ({}), v = ({}), ω = ({})",
            n + 1,
            g(&set.j),
            g(&set.u),
            g(&set.v),
            g(&set.omega)
        );
        let mut p = Panel::new(title, "λ", "y = Im μ  (μ = iy)", lx, ly);
        // the CSV lists the points y by y, the branches in order at each
        for i in 0..ys.len() {
            for (k, b) in data.branches.iter().enumerate() {
                if let Some(&(l, y)) = b.get(i) {
                    rows.push(vec![n as f64 + 1.0, 0.0, k as f64, l, y]);
                }
            }
        }
        for (k, b) in data.branches.iter().enumerate() {
            let label = (n == 0).then(|| format!("branch {}", k + 1));
            p.curve(label, colors[k % 3], b);
        }
        let th = 0.012 * (ly.1 - ly.0);
        for b in &data.bands {
            rows.push(vec![n as f64 + 1.0, 1.0, b.multiplicity as f64, b.lo, b.hi]);
            p.rects.push(Rect {
                x0: b.lo,
                x1: b.hi,
                y0: -th,
                y1: th,
                color: band_color(b.multiplicity, 2 * data.dim),
            });
        }
        if n == 0 {
            for (m, c) in [(6, GREY_DARK), (4, GREY_MID), (2, GREY_LIGHT)] {
                p.swatches.push(Swatch {
                    label: format!("multiplicity {m}"),
                    color: c,
                });
            }
        }
        panels.push(p);
    }
    Ok(Figure {
        name: "top3d-curves",
        rows: 2,
        cols: 2,
        size: (1000, 860),
        panels,
        csv_header: "set,kind,index,x,y",
        csv_rows: rows,
    })
}

// ---------------------------------------------------------------------------------------------
// Rendering
// ---------------------------------------------------------------------------------------------

type DynErr = Box<dyn std::error::Error>;

fn font(size: f64, s: f64) -> TextStyle<'static> {
    (FAMILY, size * s).into_font().into()
}

/// Font sizes at scale 1, in plotters' units (the SVG's font-size is this over 1.24): tick
/// labels, axis descriptions, panel titles, legend, free text. The figures are at most 1000
/// px wide and the report's column is that wide, so at 100% zoom no text is below 12 px.
const TICK_PX: f64 = 16.0;
const DESC_PX: f64 = 17.0;
const TITLE_PX: f64 = 18.0;
const LEGEND_PX: f64 = 16.0;
const TEXT_PX: f64 = 15.0;

/// A tick label of a decimal-logarithm axis: 10ⁿ at integers, nothing elsewhere.
fn log_tick(v: f64) -> String {
    if (v - v.round()).abs() > 1e-9 {
        return String::new();
    }
    format!("10{}", superscript(&(v.round() as i64).to_string()))
}

/// Digits and minus signs as superscripts.
pub(crate) fn superscript(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'][d as usize - '0' as usize],
        })
        .collect()
}

/// Draws one marker at `at` (data or pixel coordinates of `area`).
fn draw_mark<DB: DrawingBackend, CT: CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    at: CT::From,
    shape: Shape,
    color: RGBColor,
    s: f64,
) -> Result<(), DynErr>
where
    DB::ErrorType: 'static,
{
    let r = (5.0 * s).round() as i32;
    let w = (2.0 * s).round() as u32;
    let e = EmptyElement::at(at);
    match shape {
        Shape::Ring => area.draw(&(e + Circle::new((0, 0), r as u32, color.stroke_width(w))))?,
        Shape::Dot => area.draw(&(e + Circle::new((0, 0), r as u32, color.filled())))?,
        Shape::Triangle => {
            area.draw(&(e + TriangleMarker::new((0, 0), r + r / 3, color.filled())))?
        }
        Shape::Square => {
            area.draw(&(e + Rectangle::new([(-r + 1, -r + 1), (r - 1, r - 1)], color.filled())))?
        }
        Shape::Cross => area.draw(&(e + Cross::new((0, 0), r, color.stroke_width(w))))?,
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    s: f64,
) -> Result<(), DynErr>
where
    DB::ErrorType: 'static,
{
    let si = |v: f64| (v * s).round() as u32;
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, font(TITLE_PX, s))
        .margin(si(10.0))
        .x_label_area_size(si(44.0))
        .y_label_area_size(si(62.0))
        .build_cartesian_2d(p.x.0..p.x.1, p.y.0..p.y.1)?;
    chart
        .configure_mesh()
        .x_desc(p.x_desc.as_str())
        .y_desc(p.y_desc.as_str())
        .label_style(font(TICK_PX, s))
        .axis_desc_style(font(DESC_PX, s))
        .x_labels(p.x_labels)
        .y_labels(if p.y_log { 12 } else { 7 })
        .bold_line_style(RGBColor(225, 225, 225).stroke_width(si(1.0)))
        .light_line_style(RGBColor(243, 243, 243).stroke_width(si(1.0)))
        .axis_style(BLACK.stroke_width(si(1.0)))
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| {
            if *v < p.y_ticks_from - 1e-9 {
                String::new()
            } else if p.y_log {
                log_tick(*v)
            } else {
                tick(*v)
            }
        })
        .draw()?;
    // the axis line y = 0 when inside
    if p.y.0 < 0.0 && p.y.1 > 0.0 && !p.y_log {
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(p.x.0, 0.0), (p.x.1, 0.0)],
            RGBColor(150, 150, 150).stroke_width(si(1.0)),
        )))?;
    }
    chart.draw_series(
        p.rects
            .iter()
            .map(|r| Rectangle::new([(r.x0, r.y0), (r.x1, r.y1)], r.color.filled())),
    )?;
    for v in &p.vlines {
        chart.draw_series(DashedLineSeries::new(
            vec![(v.x, p.y.0), (v.x, p.y.1)],
            si(6.0),
            si(4.0),
            v.color.stroke_width(si(1.5)),
        ))?;
    }
    for c in &p.curves {
        let style = c.color.stroke_width(si(2.0));
        for piece in &c.pieces {
            if c.dashed {
                chart.draw_series(DashedLineSeries::new(
                    piece.iter().copied(),
                    si(7.0),
                    si(4.0),
                    style,
                ))?;
            } else {
                chart.draw_series(LineSeries::new(piece.iter().copied(), style))?;
            }
        }
    }
    let plot = chart.plotting_area();
    for m in &p.marks {
        for &pt in &m.points {
            draw_mark(plot, pt, m.shape, m.color, s)?;
        }
    }
    for (x, y, t) in &p.texts {
        chart.draw_series(std::iter::once(Text::new(
            t.clone(),
            (*x, *y),
            font(TEXT_PX, s),
        )))?;
    }
    Ok(())
}

/// Height of one row of the shared legend under the panels (at scale 1).
const LEGEND_ROW: f64 = 28.0;

enum LegendItem {
    Line(RGBColor, bool, String),
    Band(RGBColor, String),
    Mark(Shape, RGBColor, String),
}

impl LegendItem {
    fn label(&self) -> &str {
        match self {
            LegendItem::Line(_, _, l) | LegendItem::Band(_, l) | LegendItem::Mark(_, _, l) => l,
        }
    }
}

/// The legend entries of all panels, in order (curves, bands, lines, markers), without
/// repeats.
fn legend_items(f: &Figure) -> Vec<LegendItem> {
    let mut v: Vec<LegendItem> = Vec::new();
    for p in &f.panels {
        for c in &p.curves {
            if let Some(l) = &c.label {
                v.push(LegendItem::Line(c.color, c.dashed, l.clone()));
            }
        }
    }
    for p in &f.panels {
        for sw in &p.swatches {
            v.push(LegendItem::Band(sw.color, sw.label.clone()));
        }
    }
    for p in &f.panels {
        for l in &p.vlines {
            if let Some(t) = &l.label {
                v.push(LegendItem::Line(l.color, true, t.clone()));
            }
        }
    }
    for p in &f.panels {
        for m in &p.marks {
            if let Some(l) = &m.label {
                v.push(LegendItem::Mark(m.shape, m.color, l.clone()));
            }
        }
    }
    let mut out: Vec<LegendItem> = Vec::new();
    for it in v {
        if !out.iter().any(|o| o.label() == it.label()) {
            out.push(it);
        }
    }
    out
}

/// The legend laid out in centred rows that fit the width: for each row, the items with
/// the width of their label.
fn legend_rows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    items: Vec<LegendItem>,
    s: f64,
) -> Result<Vec<Vec<(LegendItem, i32)>>, DynErr>
where
    DB::ErrorType: 'static,
{
    let style = font(LEGEND_PX, s);
    let (key, gap, sep) = (26.0 * s, 8.0 * s, 26.0 * s);
    let (aw, _) = area.dim_in_pixel();
    let room = aw as f64 - 16.0 * s;
    let mut rows: Vec<Vec<(LegendItem, i32)>> = Vec::new();
    let mut used = 0.0;
    for it in items {
        let (w, _) = area.estimate_text_size(it.label(), &style)?;
        let need = key + gap + w as f64;
        if rows.is_empty() || used + sep + need > room {
            rows.push(Vec::new());
            used = need;
        } else {
            used += sep + need;
        }
        rows.last_mut().expect("a row").push((it, w as i32));
    }
    Ok(rows)
}

/// The rows of the legend, each centred, keys (line, band swatch or marker) and labels.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    rows: &[Vec<(LegendItem, i32)>],
    s: f64,
) -> Result<(), DynErr>
where
    DB::ErrorType: 'static,
{
    let si = |v: f64| (v * s).round() as i32;
    let style = font(LEGEND_PX, s).pos(Pos::new(HPos::Left, VPos::Center));
    let (key, gap, sep) = (si(26.0), si(8.0), si(26.0));
    let (aw, _) = area.dim_in_pixel();
    for (r, row) in rows.iter().enumerate() {
        let total: i32 =
            row.iter().map(|(_, w)| key + gap + w).sum::<i32>() + sep * (row.len() as i32 - 1);
        let mut x = ((aw as i32 - total) / 2).max(si(4.0));
        let y = si(LEGEND_ROW * (r as f64 + 0.5) + 4.0);
        for (it, w) in row {
            match it {
                LegendItem::Line(c, dashed, _) => {
                    let st = c.stroke_width(si(2.5) as u32);
                    if *dashed {
                        for k in 0..3 {
                            let x0 = x + k * key / 3;
                            area.draw(&PathElement::new(vec![(x0, y), (x0 + key / 5, y)], st))?;
                        }
                    } else {
                        area.draw(&PathElement::new(vec![(x, y), (x + key, y)], st))?;
                    }
                }
                LegendItem::Band(c, _) => {
                    area.draw(&Rectangle::new(
                        [(x, y - si(6.0)), (x + key, y + si(6.0))],
                        c.filled(),
                    ))?;
                }
                LegendItem::Mark(shape, c, _) => {
                    draw_mark(area, (x + key / 2, y), *shape, *c, s)?;
                }
            }
            area.draw(&Text::new(
                it.label().to_string(),
                (x + key + gap, y),
                style.clone(),
            ))?;
            x += key + gap + w + sep;
        }
    }
    Ok(())
}

/// A tick label: integers without decimals, otherwise the shortest of a few decimals.
fn tick(v: f64) -> String {
    let v = if v.abs() < 1e-9 { 0.0 } else { v };
    if (v - v.round()).abs() < 1e-9 {
        format!("{}", v.round() as i64)
    } else {
        let s = format!("{v:.2}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

fn draw_figure<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    f: &Figure,
    s: f64,
) -> Result<(), DynErr>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (_, h) = root.dim_in_pixel();
    let rows = legend_rows(&root, legend_items(f), s)?;
    let legend_h = if rows.is_empty() {
        0.0
    } else {
        LEGEND_ROW * rows.len() as f64 + 8.0
    };
    let (main, bottom) = root.split_vertically(h - (legend_h * s) as u32);
    let areas = main.split_evenly((f.rows, f.cols));
    for (a, p) in areas.iter().zip(&f.panels) {
        draw_panel(a, p, s)?;
    }
    draw_legend(&bottom, &rows, s)?;
    root.present()?;
    Ok(())
}

fn render_svg(f: &Figure) -> Result<String, DynErr> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, f.size).into_drawing_area();
        draw_figure(root, f, 1.0)?;
    }
    Ok(buf)
}

fn render_png(f: &Figure, path: &Path) -> Result<(), DynErr> {
    let root = BitMapBackend::new(path, (2 * f.size.0, 2 * f.size.1)).into_drawing_area();
    draw_figure(root, f, 2.0)
}

fn csv_text(f: &Figure) -> String {
    let mut s = String::new();
    s += f.csv_header;
    s.push('\n');
    for r in &f.csv_rows {
        let line: Vec<String> = r.iter().map(|&v| csv_num(v)).collect();
        s += &line.join(",");
        s.push('\n');
    }
    s
}

/// Registers the embedded font (once per process is enough; repeating it is harmless).
pub(crate) fn use_font() -> Result<(), UserError> {
    plotters::style::register_font(FAMILY, FontStyle::Normal, FONT)
        .map_err(|_| UserError::usage("the embedded font cannot be loaded"))
}

/// Writes the figure as SVG (scale 1) or PNG (2× resolution), chosen by the file's
/// extension; the PNG is drawn into a temporary file in the same folder, then renamed.
pub(crate) fn write_picture(path: &Path, f: &Figure) -> Result<(), UserError> {
    use_font()?;
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "svg" => {
            let svg = render_svg(f)
                .map_err(|e| UserError::file(path, format!("cannot draw the figure: {e}")))?;
            write_atomic(path, svg.as_bytes())
        }
        "png" => {
            let dir = match path.parent() {
                Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
                _ => PathBuf::from("."),
            };
            let name = path
                .file_name()
                .map(|n| n.to_string_lossy().to_string())
                .unwrap_or_else(|| "figure".into());
            let tmp = dir.join(format!(".{name}.{}.tmp.png", std::process::id()));
            render_png(f, &tmp).map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                UserError::file(path, format!("cannot draw the figure: {e}"))
            })?;
            std::fs::rename(&tmp, path).map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                UserError::file(path, format!("cannot write the output file: {e}"))
            })
        }
        _ => Err(UserError {
            file: None,
            field: Some("--plot".into()),
            message: format!(
                "\"{}\" must end in .svg or .png (the format is taken from the extension)",
                path.display()
            ),
        }),
    }
}

fn write_figure(out: &Path, f: &Figure) -> Result<(), UserError> {
    let fig_dir = out.join("figures");
    write_picture(&fig_dir.join(format!("{}.svg", f.name)), f)?;
    write_picture(&fig_dir.join(format!("{}.png", f.name)), f)?;
    let csv_path = out.join("data").join(format!("{}.csv", f.name));
    write_atomic(&csv_path, csv_text(f).as_bytes())
}

/// `dressing figures --out DIR`.
pub fn figures(args: &FiguresArgs) -> Result<String, UserError> {
    use_font()?;
    for sub in ["figures", "data"] {
        let d = args.out.join(sub);
        std::fs::create_dir_all(&d)
            .map_err(|e| UserError::file(&d, format!("cannot create the output folder: {e}")))?;
    }
    let builders: [fn() -> Result<Figure, UserError>; 6] = [
        pseudo_mathieu,
        oscillator_potential,
        oscillator_phieq,
        top2d_curves,
        top3d_curves,
        kdv_top2d,
    ];
    let mut report = String::new();
    for b in builders {
        let f = b()?;
        write_figure(&args.out, &f)?;
        report += &format!(
            "{0}: figures/{0}.svg, figures/{0}.png, data/{0}.csv\n",
            f.name
        );
    }
    Ok(report)
}

//! The data of the pictures of one's own problem, as arrays: what `dressing spectrum --plot`,
//! `dressing simulate --plot` and `dressing eigen --plot` draw. A renderer only lays them out.
//!
//! - [`spectrum_picture`]: the exponents of the Bloch solutions against λ, the way the paper
//!   draws its spectral curves (Figures 1–3): for a periodic potential the Floquet exponents
//!   `κ = ln τ / T` of the multipliers τ (their imaginary parts, the quasi-momenta of the
//!   bounded solutions, and their real parts, the growth rates), for a top of dimension
//!   d ≥ 3 the roots μ of (spectop) (Theorem 4); the bands with their multiplicities, the
//!   edges with their kinds and the closed gaps from the spectrum already computed; and the
//!   entries of the potential over one period.
//! - [`run_picture`]: where the lines of a trajectory break (the poles of a run continued
//!   past them, the place where a run stopped) and the relative drift of every invariant at
//!   every output point.
//! - [`levels_picture`]: the discrete levels, the eigenvalues of U(x) (the wells they sit
//!   in) and the eigenfunctions of the lowest levels.
//!
//! Curves are [`Piece`]s: polylines that are continuous, broken where the number of values
//! changes (a band edge) or a value jumps.

use crate::linalg::LinalgError;
use crate::spectral::algebraic::{AlgebraicError, AlgebraicSpectrum};
use crate::spectral::bands::ClosedGap;
use crate::spectral::discrete::{self, DiscreteError, Eigenfunctions, Level};
use crate::spectral::floquet::FloquetError;
use crate::spectral::points::{floquet_at, PointOptions};
use crate::spectral::spectrum::{floquet_potential, top_of, Route, SpectrumError, SpectrumReport};
use crate::spectral::{Band, EdgeKind, Potential};
use crate::system::{PotentialSpec, System};
use crate::top::{Top, TopState};
use crate::trajectory::{Method, RunSpec, RunSpecError};
use crate::Simulation;
use num_complex::Complex64;

/// A polyline: points `(x, y)` in order of x, continuous between them.
pub type Piece = Vec<(f64, f64)>;

/// Why a picture could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PictureError {
    /// The window is not two finite numbers lo < hi, or too few samples were asked for.
    #[error("the window [{lo}, {hi}] with {samples} samples cannot be drawn: give finite lo < hi and at least 2 samples")]
    BadWindow {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
        /// Samples asked for.
        samples: usize,
    },
    /// The spectrum report has no bands on a window.
    #[error("the spectrum has no band structure on a window to draw")]
    NoBands,
    /// The potential of the problem.
    #[error("{0}")]
    Spectrum(#[from] SpectrumError),
    /// The Floquet multipliers on the grid.
    #[error("{0}")]
    Floquet(#[from] FloquetError),
    /// The algebraic route of Theorem 4.
    #[error("{0}")]
    Algebraic(#[from] AlgebraicError),
    /// The roots of (spectop).
    #[error("{0}")]
    Linalg(#[from] LinalgError),
    /// The run sampling the potential of a quasi-periodic top.
    #[error("{0}")]
    Run(#[from] RunSpecError),
    /// The discrete levels and eigenfunctions.
    #[error("{0}")]
    Discrete(#[from] DiscreteError),
    /// The eigenfunctions asked for are not a positive number.
    #[error("the number of eigenfunctions to draw must be at least 1")]
    NoFunctions,
}

/// A band edge as drawn: where, of which kind, and the multiplicities on either side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeMark {
    /// Position.
    pub lambda: f64,
    /// Its kind (periodic, antiperiodic, resonance, or ±1 without the sign on the algebraic
    /// route).
    pub kind: EdgeKind,
    /// Multiplicity just below.
    pub mult_below: usize,
    /// Multiplicity just above.
    pub mult_above: usize,
}

/// One entry `U_ij` (i ≤ j, from 1) of a potential sampled on [`PotentialSamples::xs`].
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Row, from 1.
    pub i: usize,
    /// Column, from 1.
    pub j: usize,
    /// Real part at every sample.
    pub re: Vec<f64>,
    /// Imaginary part at every sample, for a complex potential.
    pub im: Option<Vec<f64>>,
}

/// The entries on and above the diagonal of a potential over an interval.
#[derive(Debug, Clone, PartialEq)]
pub struct PotentialSamples {
    /// The sample points (one period `[0, T]`, or `[0, X]` for a quasi-periodic potential).
    pub xs: Vec<f64>,
    /// The period, when the potential has one.
    pub period: Option<f64>,
    /// The entries `U_ij`, i ≤ j, row by row.
    pub entries: Vec<Entry>,
}

/// The band diagram of a problem on a window ([`spectrum_picture`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumPicture {
    /// The window of λ.
    pub window: (f64, f64),
    /// The route: Floquet exponents κ = ln τ / T, or the roots μ of (spectop).
    pub route: Route,
    /// The λ grid of the exponents.
    pub lambdas: Vec<f64>,
    /// The multiplicity at every λ of the grid (bounded solutions: multipliers on the unit
    /// circle, or purely imaginary μ).
    pub multiplicity: Vec<usize>,
    /// The exponents at every λ of the grid (2d of them; κ in the strip |Im κ| ≤ π/T).
    pub exponents: Vec<Vec<Complex64>>,
    /// The imaginary parts of the exponents of the bounded solutions (the quasi-momenta),
    /// as curves `(λ, Im)` over the bands.
    pub quasi_momenta: Vec<Piece>,
    /// The real parts of all exponents (the growth rates), as curves `(λ, Re)`.
    pub growth_rates: Vec<Piece>,
    /// The bands of the spectrum computed (certified band structure or algebraic route).
    pub bands: Vec<Band>,
    /// The band edges with their kinds.
    pub edges: Vec<EdgeMark>,
    /// The closed gaps (Floquet route only: the algebraic route does not see them).
    pub closed_gaps: Vec<ClosedGap>,
    /// The potential's entries over one period (or over `[0, 10]` for a top of dimension
    /// d ≥ 3, whose potential is only quasi-periodic).
    pub potential: PotentialSamples,
}

/// Length of the interval over which the quasi-periodic potential of a top of dimension
/// d ≥ 3 is drawn.
pub const QUASI_PERIODIC_SPAN: f64 = 10.0;

/// Samples of the potential drawn under a band diagram.
pub const POTENTIAL_SAMPLES: usize = 400;

/// The band diagram of `system` on `window`: exponents on a grid of `samples` values of λ,
/// and the bands, edges and closed gaps of `report` (the result of
/// [`crate::spectral::spectrum::spectrum`] on the same window).
///
/// The curves are the sorted values at each λ joined between neighbouring grid points with
/// the same number of values (sorted values of continuous functions are continuous); a curve
/// also breaks where a value jumps by more than a quarter of the panel's range.
pub fn spectrum_picture(
    system: &System,
    report: &SpectrumReport,
    window: (f64, f64),
    samples: usize,
) -> Result<SpectrumPicture, PictureError> {
    let (lo, hi) = window;
    if !(lo.is_finite() && hi.is_finite() && lo < hi && samples >= 2) {
        return Err(PictureError::BadWindow { lo, hi, samples });
    }
    let lambdas: Vec<f64> = (0..samples)
        .map(|i| lo + (hi - lo) * i as f64 / (samples - 1) as f64)
        .collect();
    let (exponents, multiplicity, potential) = match report.route {
        Route::Floquet => {
            let (pot, _) = floquet_potential(system)?;
            let period = pot.period().ok_or(FloquetError::NotPeriodic)?;
            let pts = floquet_at(pot.as_ref(), &lambdas, &PointOptions::default())?;
            let exps = pts
                .points
                .iter()
                .map(|p| p.multipliers.iter().map(|t| t.ln() / period).collect())
                .collect();
            let mult = pts.points.iter().map(|p| p.multiplicity()).collect();
            (exps, mult, sample_periodic(pot.as_ref(), period))
        }
        Route::Algebraic => {
            let (top, state) = top_of(system).ok_or(SpectrumError::NeedsTop)?;
            let alg = AlgebraicSpectrum::from_top(&top, &state)?;
            let mut exps = Vec::with_capacity(samples);
            for &l in &lambdas {
                exps.push(spectop_exponents(&alg, l)?);
            }
            let mult = lambdas.iter().map(|&l| alg.multiplicity(l)).collect();
            (exps, mult, sample_top(&top, &state)?)
        }
    };
    let (bands, edges, closed_gaps) = match (&report.bands, &report.algebraic) {
        (Some(bs), _) => (
            bs.bands.clone(),
            bs.edges
                .iter()
                .map(|e| EdgeMark {
                    lambda: e.lambda,
                    kind: e.kind,
                    mult_below: e.mult_below,
                    mult_above: e.mult_above,
                })
                .collect(),
            bs.closed_gaps.clone(),
        ),
        (None, Some(alg)) => (
            alg.bands.clone(),
            alg.edges
                .iter()
                .filter_map(|e| {
                    e.edge_kind().map(|kind| EdgeMark {
                        lambda: e.lambda,
                        kind,
                        mult_below: e.mult_below,
                        mult_above: e.mult_above,
                    })
                })
                .collect(),
            Vec::new(),
        ),
        (None, None) => return Err(PictureError::NoBands),
    };
    let on_spectrum: Vec<Vec<f64>> = exponents
        .iter()
        .zip(&multiplicity)
        .map(|(ex, &m)| bounded_parts(ex, m))
        .collect();
    let re: Vec<Vec<f64>> = exponents
        .iter()
        .map(|ex: &Vec<Complex64>| sorted(ex.iter().map(|z| z.re)))
        .collect();
    Ok(SpectrumPicture {
        window,
        route: report.route,
        quasi_momenta: join_sorted(&lambdas, &on_spectrum),
        growth_rates: join_sorted(&lambdas, &re),
        lambdas,
        multiplicity,
        exponents,
        bands,
        edges,
        closed_gaps,
        potential,
    })
}

/// The imaginary parts, sorted, of the `m` exponents nearest the imaginary axis (those of
/// the bounded solutions: the multiplicity counts them).
fn bounded_parts(ex: &[Complex64], m: usize) -> Vec<f64> {
    let mut by_re: Vec<&Complex64> = ex.iter().collect();
    by_re.sort_by(|a, b| a.re.abs().total_cmp(&b.re.abs()));
    sorted(by_re.iter().take(m).map(|z| z.im))
}

fn sorted(it: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = it.filter(|v| v.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v
}

/// Curves through sorted values over `xs` (see [`spectrum_picture`]).
pub fn join_sorted(xs: &[f64], values: &[Vec<f64>]) -> Vec<Piece> {
    let (mut vmin, mut vmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.iter().flatten() {
        vmin = vmin.min(*v);
        vmax = vmax.max(*v);
    }
    let jump = 0.25 * (vmax - vmin);
    let mut out: Vec<Piece> = Vec::new();
    let mut open: Vec<Piece> = Vec::new();
    for (i, (&x, v)) in xs.iter().zip(values).enumerate() {
        let continues = i > 0
            && values[i - 1].len() == v.len()
            && values[i - 1]
                .iter()
                .zip(v)
                .all(|(a, b)| (a - b).abs() <= jump);
        if !continues {
            out.extend(open.drain(..).filter(|p| p.len() > 1));
            open = v.iter().map(|_| Vec::new()).collect();
        }
        for (p, &y) in open.iter_mut().zip(v) {
            p.push((x, y));
        }
    }
    out.extend(open.into_iter().filter(|p| p.len() > 1));
    out
}

/// The 2d roots μ of (spectop) at λ: with `z = y²`, `μ = iy`, the roots z of `r(z; λ)` give
/// `μ = ±i√z`.
fn spectop_exponents(alg: &AlgebraicSpectrum, lambda: f64) -> Result<Vec<Complex64>, LinalgError> {
    let zs = crate::poly::roots_real(&alg.r_coefficients(lambda))?;
    let i = Complex64::new(0.0, 1.0);
    Ok(zs
        .iter()
        .flat_map(|z| {
            let m = i * z.sqrt();
            [m, -m]
        })
        .collect())
}

/// The entries of a periodic potential at [`POTENTIAL_SAMPLES`] points of `[0, T]`.
fn sample_periodic(u: &dyn Potential, period: f64) -> PotentialSamples {
    let n = POTENTIAL_SAMPLES;
    let xs: Vec<f64> = (0..=n).map(|k| period * k as f64 / n as f64).collect();
    let d = u.dim();
    let mut buf = crate::linalg::CMat::zeros(d, d);
    let values: Vec<_> = xs
        .iter()
        .map(|&x| {
            u.eval_into(x, &mut buf);
            buf.clone()
        })
        .collect();
    entries(xs, Some(period), d, !u.is_real(), |k, i, j| {
        values[k][(i, j)]
    })
}

fn sample_top(top: &Top, state: &TopState) -> Result<PotentialSamples, PictureError> {
    top_potential(top, state, QUASI_PERIODIC_SPAN, POTENTIAL_SAMPLES)
}

/// The potential `S(Ω² − Ω' + P)S⁻¹` (schbog), S = J^{1/2}, of a top along its solution at
/// `samples + 1` points of `[0, span]` (DOP853, rtol 1e-12); no period is assumed.
pub fn top_potential(
    top: &Top,
    state: &TopState,
    span: f64,
    samples: usize,
) -> Result<PotentialSamples, PictureError> {
    let mut t = Top::new(top.j().to_vec(), false).map_err(|_| SpectrumError::NeedsTop)?;
    let st = TopState {
        omega: state.omega.clone(),
        p: state.p.clone(),
        g: None,
    };
    let y0 = t.pack(&st);
    let spec = RunSpec {
        x_start: 0.0,
        x_end: span,
        method: Method::Dop853 {
            rtol: 1e-12,
            atol: 1e-14,
        },
        output_step: span / samples.max(1) as f64,
        max_steps: crate::limits::default_max_steps(top.dim()),
    };
    let traj = crate::trajectory::run(&mut t, &y0, &spec)?;
    let sj: Vec<f64> = top.j().iter().map(|v| v.sqrt()).collect();
    let d = top.dim();
    let values: Vec<_> = traj
        .states
        .iter()
        .map(|y| {
            let s = t.unpack(y);
            let ds = t.derivative(&s);
            let u = &s.omega * &s.omega - &ds.omega + &s.p;
            nalgebra::DMatrix::<f64>::from_fn(d, d, |i, j| u[(i, j)] * sj[i] / sj[j])
        })
        .collect();
    // S U S⁻¹ is symmetric on solutions (Theorem 4): the mean of the two triangles
    Ok(entries(traj.xs.clone(), None, d, false, |k, i, j| {
        Complex64::new(0.5 * (values[k][(i, j)] + values[k][(j, i)]), 0.0)
    }))
}

fn entries(
    xs: Vec<f64>,
    period: Option<f64>,
    d: usize,
    complex: bool,
    at: impl Fn(usize, usize, usize) -> Complex64,
) -> PotentialSamples {
    let mut out = Vec::new();
    for i in 0..d {
        for j in i..d {
            let vals: Vec<Complex64> = (0..xs.len()).map(|k| at(k, i, j)).collect();
            out.push(Entry {
                i: i + 1,
                j: j + 1,
                re: vals.iter().map(|z| z.re).collect(),
                im: complex.then(|| vals.iter().map(|z| z.im).collect()),
            });
        }
    }
    PotentialSamples {
        xs,
        period,
        entries: out,
    }
}

/// Where a trajectory's lines break, and the drift of its invariants ([`run_picture`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RunPicture {
    /// The output points split into stretches without a pole inside: index ranges into
    /// [`crate::Trajectory::xs`], in order, covering every output point once.
    pub stretches: Vec<std::ops::Range<usize>>,
    /// The poles crossed (the estimated positions, from the growth before each), one between
    /// each two consecutive stretches.
    pub poles: Vec<f64>,
    /// Where a run that stopped early stopped, if it did.
    pub stopped_at: Option<f64>,
    /// `drift[k][i]`: the relative change `|I_k(x_i) − I_k(x₀)| / |I_k(x₀)|` of invariant k
    /// at the i-th output point (relative to the size of its terms when `I_k(x₀)` is about
    /// zero, as [`crate::lax::Invariant::rel_change`]).
    pub drift: Vec<Vec<f64>>,
}

/// The breaks and drifts of a run: a stretch ends before each pole the continuation crossed
/// (the output points inside a detour are left out of the trajectory, so the first point
/// after the pole starts a new stretch).
pub fn run_picture(run: &Simulation) -> RunPicture {
    let traj = &run.trajectory;
    let poles: Vec<f64> = run
        .continuation
        .as_ref()
        .map(|c| c.poles.iter().map(|p| p.pole).collect())
        .unwrap_or_default();
    let centers: Vec<(f64, f64)> = run
        .continuation
        .as_ref()
        .map(|c| c.poles.iter().map(|p| (p.center, p.radius)).collect())
        .unwrap_or_default();
    let mut stretches = Vec::new();
    let mut start = 0;
    for i in 1..traj.xs.len() {
        let (a, b) = (traj.xs[i - 1], traj.xs[i]);
        if centers
            .iter()
            .any(|&(c, r)| (a.min(b) < c + r) && (c - r < a.max(b)))
        {
            stretches.push(start..i);
            start = i;
        }
    }
    if !traj.xs.is_empty() {
        stretches.push(start..traj.xs.len());
    }
    let drift = traj
        .initial
        .iter()
        .enumerate()
        .map(|(k, i0)| {
            traj.invariants
                .iter()
                .map(|v| i0.rel_change(v[k]))
                .collect()
        })
        .collect();
    let stopped =
        traj.stop.is_some() || run.continuation.as_ref().is_some_and(|c| c.stop.is_some());
    RunPicture {
        stretches,
        poles,
        stopped_at: stopped.then_some(traj.x_reached),
        drift,
    }
}

/// The levels of a confining potential with the wells and the eigenfunctions
/// ([`levels_picture`]).
#[derive(Debug, Clone, PartialEq)]
pub struct LevelsPicture {
    /// The levels, with the eigenfunctions of the first ones at [`Eigenfunctions::xs`].
    pub levels: Eigenfunctions,
    /// The eigenvalues of U(x) at the sample points, ascending: `wells[k][i]` is the k-th at
    /// `xs[i]` (the classically allowed region of a level λ is where one of them is below λ).
    pub wells: Vec<Vec<f64>>,
    /// The method of the levels, in words.
    pub method: &'static str,
}

/// The lowest `count` levels of `spec` (as [`crate::spectral::discrete::levels`]), with the
/// first `functions` eigenfunctions (counted with multiplicity) sampled on `samples` points
/// of the region where they live: the interval where the lowest eigenvalue of U(x) is below
/// the highest level, widened by half its length on each side (the eigenfunctions decay
/// exponentially outside the classically allowed region).
pub fn levels_picture(
    spec: &PotentialSpec,
    count: usize,
    functions: usize,
    samples: usize,
) -> Result<LevelsPicture, PictureError> {
    if functions == 0 {
        return Err(PictureError::NoFunctions);
    }
    if samples < 2 {
        return Err(PictureError::BadWindow {
            lo: f64::NAN,
            hi: f64::NAN,
            samples,
        });
    }
    let (levels, method) = discrete::levels(spec, count)?;
    let top = levels.last().map_or(0.0, |l: &Level| l.lambda);
    let u = spec.potential.as_ref();
    // the allowed region of the highest level: walk out from 0 (steps from 1/64, growing by
    // 1% each) to the last point where λ_min(U) is below it, until twice as far plus one
    // (a confining potential grows past every level)
    let reach = |dir: f64| -> Result<f64, PictureError> {
        let (mut x, mut last) = (0.0f64, 0.0f64);
        let mut step = 1.0 / 64.0;
        for _ in 0..4096 {
            if discrete::lambda_min(u, dir * x)? <= top {
                last = x;
            } else if x > 2.0 * last + 1.0 {
                break;
            }
            x += step;
            step *= 1.01;
        }
        Ok(dir * last)
    };
    let (a, b) = (reach(-1.0)?, reach(1.0)?);
    let half = 0.5 * (b - a).max(1.0);
    let (lo, hi) = (a - half, b + half);
    let xs: Vec<f64> = (0..samples)
        .map(|i| lo + (hi - lo) * i as f64 / (samples - 1) as f64)
        .collect();
    let mut ef = discrete::eigenfunctions(spec, count, &xs)?;
    ef.functions.truncate(functions);
    let d = u.dim();
    let mut wells = vec![Vec::with_capacity(samples); d];
    let mut buf = crate::linalg::CMat::zeros(d, d);
    for &x in &xs {
        u.eval_into(x, &mut buf);
        let h =
            nalgebra::DMatrix::<f64>::from_fn(d, d, |i, j| 0.5 * (buf[(i, j)].re + buf[(j, i)].re));
        let mut e: Vec<f64> = nalgebra::linalg::SymmetricEigen::new(h)
            .eigenvalues
            .iter()
            .copied()
            .collect();
        e.sort_by(f64::total_cmp);
        for (w, v) in wells.iter_mut().zip(e) {
            w.push(v);
        }
    }
    Ok(LevelsPicture {
        levels: ef,
        wells,
        method,
    })
}

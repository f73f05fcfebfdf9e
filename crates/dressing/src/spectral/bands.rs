//! Band structure of a periodic self-adjoint matrix Schrödinger operator (schper) on a window
//! [λmin, λmax]: every band with its multiplicity, every edge with its kind, and the closed
//! gaps, with a statement of what is guaranteed (section "Spectral properties of the matrix
//! Schrödinger operators"; Theorem 4 for the top's operator).
//!
//! [`band_structure`] does not sample λ. It enumerates the band functions λ_j(θ) of the
//! Floquet–Bloch operators ([`crate::spectral::hill`], converged in the number of Fourier
//! modes) and splits each into monotone stretches at its extrema
//! ([`crate::spectral::bloch`]); the multiplicity at λ is twice the number of stretches whose
//! range contains λ, so it is known everywhere at once, and it can change only at a stretch
//! end: a periodic eigenvalue (θ = 0, multiplier 1), an antiperiodic one (θ = π, multiplier
//! −1), or an interior extremum (two multipliers meet on the unit circle and leave it: a
//! resonance). Ends closer than the resolution r are taken together: where the multiplicity
//! differs on the two sides they are one edge, where it does not they are a closed gap
//! ("closed within r"; a gap wider than r is reported as an open gap with its two edges).
//!
//! **Guaranteed** (up to the convergence of Hill's method, checked by enlarging the basis):
//! every periodic and antiperiodic eigenvalue in the window is found with its multiplicity
//! (they are eigenvalues of Hermitian matrices, not sign changes on a grid); for scalar and
//! decoupled potentials the band functions are monotone (a theorem), so the band structure is
//! exact; for coupled potentials every θ-interval is certified monotone by bounds on the
//! third derivative of the band functions, or described by a validated two-band model
//! (module [`crate::spectral::bloch`]); places that could not be certified are listed in
//! [`Certificate::uncertain`]. Edge positions carry the eigenvalue error; the multiplicity of
//! every band and gap wider than 1e-6 is confirmed on the monodromy (an independent
//! computation, [`crate::spectral::window`]), and a disagreement is an error, not an answer.
//! **Not guaranteed**: gaps narrower than r (reported as closed within r) and features of
//! the potential beyond its sampled Fourier content (reported as the aliasing estimate).
//!
//! The older sampling scan on the reduced Lyapunov polynomial is kept as
//! [`crate::spectral::scan::lyapunov_scan`], an independent cross-check that can miss narrow
//! gaps.

use crate::spectral::bloch::{self, BandFunctions, Location, Stretch, Structure, Uncertain};
use crate::spectral::floquet::FloquetError;
use crate::spectral::hill::{FourierSeries, HillError, HillOperator};
use crate::spectral::potential::{check_period, PeriodError};
use crate::spectral::window::WindowMonodromy;
use crate::spectral::Potential;

pub use super::{Band, EdgeKind};

/// A band edge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// Position.
    pub lambda: f64,
    /// Its kind.
    pub kind: EdgeKind,
    /// Multiplicity just below.
    pub mult_below: usize,
    /// Multiplicity just above.
    pub mult_above: usize,
    /// Error bound of the position.
    pub error: f64,
}

/// A closed gap: periodic or antiperiodic eigenvalues coinciding within the resolution
/// inside a band (the multiplicity is the same on both sides).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedGap {
    /// Position.
    pub lambda: f64,
    /// Periodic (θ = 0) or antiperiodic (θ = π).
    pub kind: EdgeKind,
    /// Multiplicity of the band around it.
    pub multiplicity: usize,
    /// The distance of the coinciding eigenvalues (at most the resolution).
    pub width: f64,
}

/// What a certified band structure rests on.
#[derive(Debug, Clone, PartialEq)]
pub struct Certificate {
    /// How the band functions were obtained (scalar, decoupled, coupled sweep).
    pub structure: Structure,
    /// Fourier modes in the basis of the Hill matrices (all |m| ≤ N, or the modes near a
    /// high window).
    pub hill_modes: usize,
    /// Rows of the Hill matrices.
    pub hill_size: usize,
    /// Whether the basis is local (the modes near a high window, not all |m| ≤ N).
    pub hill_local: bool,
    /// Estimated absolute error of the Hill eigenvalues (convergence, rounding, aliasing).
    pub eigenvalue_error: f64,
    /// Eigen-decompositions of Hill matrices spent on the band functions.
    pub theta_evaluations: usize,
    /// Interior extrema of band functions located.
    pub extrema: usize,
    /// Crossings of band functions (kinks that cancel).
    pub crossings: usize,
    /// Places the sweep could not certify.
    pub uncertain: Vec<Uncertain>,
    /// Bands and gaps whose multiplicity was confirmed on the monodromy.
    pub monodromy_confirmed: usize,
    /// Bands and gaps too narrow (or too close to an edge) for the monodromy to confirm.
    pub monodromy_skipped: usize,
}

/// The band structure on a window.
#[derive(Debug, Clone, PartialEq)]
pub struct BandStructure {
    /// The window.
    pub window: (f64, f64),
    /// Bands of nonzero multiplicity, in increasing order.
    pub bands: Vec<Band>,
    /// Edges inside the window, in increasing order.
    pub edges: Vec<Edge>,
    /// Closed gaps inside bands.
    pub closed_gaps: Vec<ClosedGap>,
    /// The resolution r at the top of the window (absolute; see
    /// [`BandStructure::resolution_at`]): ends of band functions closer than r are taken
    /// together, so a gap narrower than r is reported as closed within r.
    pub resolution: f64,
    /// The relative part of the resolution: r(λ) = max(relative·max(1, |λ|), floor).
    pub resolution_relative: f64,
    /// The absolute floor of the resolution (20 times the eigenvalue error).
    pub resolution_floor: f64,
    /// Number of monodromy (or Hill matrix) evaluations spent.
    pub evaluations: usize,
    /// What the result rests on ([`band_structure`]; `None` for the sampling scan).
    pub certificate: Option<Certificate>,
}

impl BandStructure {
    /// The resolution at λ: `max(relative·max(1, |λ|), floor)`. It depends on λ, not on the
    /// window (except through the eigenvalue error), so that the edges of a window and of a
    /// sub-window containing them agree.
    pub fn resolution_at(&self, lambda: f64) -> f64 {
        (self.resolution_relative * lambda.abs().max(1.0)).max(self.resolution_floor)
    }
}

/// Options of the band structure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandOptions {
    /// The resolution relative to max(1, |λ|) (with a floor of 20 times the eigenvalue
    /// error).
    pub resolution: f64,
    /// Confirm the multiplicity of every band and gap on the window monodromy.
    pub confirm_on_monodromy: bool,
    /// Run the certified θ-sweep even where a theorem makes it unnecessary (scalar and
    /// decoupled potentials, whose band functions are monotone): slower; it tests the sweep
    /// against exactly known answers.
    pub sweep_always: bool,
    /// (Sampling scan) target accuracy of edge positions, relative to max(1, |λ|).
    pub edge_tol: f64,
    /// (Sampling scan) least number of grid intervals on the window.
    pub min_intervals: usize,
    /// (Sampling scan) points per half-wave of cos(T√λ).
    pub points_per_wave: f64,
    /// (Sampling scan) crossings of D(±1) closer than this (relative) with the
    /// multiplicity returning to its value are one closed gap.
    pub closed_gap_width: f64,
}

impl Default for BandOptions {
    fn default() -> Self {
        BandOptions {
            resolution: 1e-12,
            confirm_on_monodromy: true,
            sweep_always: false,
            edge_tol: 1e-12,
            min_intervals: 128,
            points_per_wave: 16.0,
            closed_gap_width: 1e-6,
        }
    }
}

/// Errors of the band structure.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BandError {
    /// The potential is larger than [`crate::limits::MAX_POTENTIAL_DIM`].
    #[error(transparent)]
    Dimension(#[from] crate::spectral::potential::DimensionError),
    /// The window is empty or not finite.
    #[error("the window [{0:?}, {1:?}] is not valid: it needs finite λmin < λmax")]
    Window(f64, f64),
    /// The window is narrower than the resolution of λ.
    #[error(
        "the window [{0:?}, {1:?}] is narrower than the resolution of λ (1e-9 of max(1, |λ|)); \
         widen it, or ask for Floquet data at points"
    )]
    WindowTooNarrow(f64, f64),
    /// The window needs more grid points than a scan can hold (sampling scan).
    #[error(
        "the window [{lo:?}, {hi:?}] needs more than {points} grid points to resolve the \
         oscillation of the Lyapunov function (≈ cos(T√λ)); scan a smaller window"
    )]
    WindowTooLarge {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
        /// The limit on grid points.
        points: usize,
    },
    /// The potential is not real symmetric.
    #[error(
        "the band structure needs a real symmetric (self-adjoint) potential; for a complex \
         or non-symmetric one, ask for multipliers at given λ instead"
    )]
    NotSelfAdjoint,
    /// The potential does not have the period it declares.
    #[error("{0}")]
    Period(#[from] PeriodError),
    /// Hill's method failed.
    #[error("{0}")]
    Hill(#[from] HillError),
    /// A Floquet computation failed.
    #[error("{0}")]
    Floquet(#[from] FloquetError),
    /// The monodromy counts a different multiplicity than the band functions.
    #[error(
        "the multiplicity at λ = {lambda} is {hill} from the band functions but {monodromy} \
         from the monodromy; the result is not trustworthy (please report this potential)"
    )]
    Disagreement {
        /// Where.
        lambda: f64,
        /// The band-function count.
        hill: usize,
        /// The monodromy count.
        monodromy: usize,
    },
}

/// The certified band structure of a real symmetric periodic potential on [lo, hi]
/// (module documentation).
///
/// ```
/// use dressing::spectral::bands::{band_structure, BandOptions};
/// use dressing::spectral::potential::PseudoMathieu;
/// // (A) with A = 3: multiplicity 2 on (−2, 4), 4 above (chareq)
/// let bs = band_structure(&PseudoMathieu { a: 3.0 }, -3.0, 6.0, &BandOptions::default()).unwrap();
/// let mults: Vec<usize> = bs.bands.iter().map(|b| b.multiplicity).collect();
/// assert_eq!(mults, vec![2, 4]);
/// assert!((bs.edges[0].lambda + 2.0).abs() < 1e-11);
/// ```
pub fn band_structure(
    u: &dyn Potential,
    lo: f64,
    hi: f64,
    opts: &BandOptions,
) -> Result<BandStructure, BandError> {
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(BandError::Window(lo, hi));
    }
    if hi - lo < 1e-9 * lo.abs().max(hi.abs()).max(1.0) {
        return Err(BandError::WindowTooNarrow(lo, hi));
    }
    crate::spectral::potential::check_dimension(u)?;
    if !(u.is_real() && u.is_symmetric()) {
        return Err(BandError::NotSelfAdjoint);
    }
    check_period(u)?;
    let t = u.period().ok_or(HillError::NotPeriodic)?;
    // eigenvalues converged over the window and half a level spacing above it
    let spacing = 2.0 * std::f64::consts::PI / t
        * (2.0 * hi.max(0.0).sqrt() + 2.0 * std::f64::consts::PI / t);
    // a coupled potential is swept in θ, which limits the size of its Hill matrices
    let series = FourierSeries::new(u)?;
    let coupled = opts.sweep_always
        || !bloch::decouples(
            &series,
            0.1 * opts.resolution * lo.abs().min(hi.abs()).max(1.0),
        );
    let max_rows = if coupled {
        bloch::MAX_SWEEP_ROWS
    } else {
        crate::spectral::hill::MAX_MATRIX
    };
    let (hill, eig_err) =
        HillOperator::converged_with(&series, lo, hi + 0.5 * spacing + 1.0, max_rows)?;
    let floor = 20.0 * eig_err;
    let r_at = |l: f64| (opts.resolution * l.abs().max(1.0)).max(floor);
    // the smallest resolution in the window, for the sweep's thresholds
    let r_min = r_at(if lo <= 0.0 && hi >= 0.0 {
        0.0
    } else {
        lo.abs().min(hi.abs())
    });
    let resolution = r_at(lo).max(r_at(hi));
    let bf = if opts.sweep_always {
        bloch::swept_band_functions(&hill, lo, hi, r_min)?
    } else {
        bloch::band_functions(&hill, lo, hi, r_min)?
    };
    let mut bs = assemble(&bf, lo, hi, opts.resolution, floor, eig_err);
    bs.resolution = resolution;
    let mut cert = Certificate {
        structure: bf.structure,
        hill_modes: hill.modes(),
        hill_size: hill.size(),
        hill_local: hill.is_local(),
        eigenvalue_error: eig_err,
        theta_evaluations: bf.evaluations,
        extrema: bf.extrema,
        crossings: bf.crossings,
        uncertain: bf.uncertain.clone(),
        monodromy_confirmed: 0,
        monodromy_skipped: 0,
    };
    if opts.confirm_on_monodromy {
        confirm(u, &bf, &mut bs, &mut cert)?;
    }
    bs.evaluations = bf.evaluations;
    bs.certificate = Some(cert);
    Ok(bs)
}

/// The multiplicity just below (`above = false`) or just above x: twice the number of
/// stretches whose open range reaches past x on that side.
fn count(stretches: &[Stretch], x: f64, above: bool) -> usize {
    2 * stretches
        .iter()
        .filter(|s| {
            let (u, v) = s.range();
            if above {
                u <= x && x < v
            } else {
                u < x && x <= v
            }
        })
        .count()
}

/// Multiplicity at a point strictly inside a stretch-end-free interval.
pub(crate) fn count_at(stretches: &[Stretch], x: f64) -> usize {
    2 * stretches
        .iter()
        .filter(|s| {
            let (u, v) = s.range();
            u < x && x < v
        })
        .count()
}

fn kind_of(location: Location) -> EdgeKind {
    match location {
        Location::Periodic => EdgeKind::Periodic,
        Location::Antiperiodic => EdgeKind::Antiperiodic,
        _ => EdgeKind::Resonance,
    }
}

/// Edges, closed gaps and bands from the stretches.
fn assemble(
    bf: &BandFunctions,
    lo: f64,
    hi: f64,
    rel: f64,
    floor: f64,
    eig_err: f64,
) -> BandStructure {
    let r_at = |l: f64| (rel * l.abs().max(1.0)).max(floor);
    let r = r_at(lo).max(r_at(hi));
    // every stretch end in the window, with the change it makes to the multiplicity when
    // λ passes it upwards (+2 at a lower end, −2 at an upper end)
    let mut ends: Vec<(f64, Location, i64)> = Vec::new();
    for s in &bf.stretches {
        let (a, b) = (s.start, s.end);
        let (low, high) = if a.lambda <= b.lambda { (a, b) } else { (b, a) };
        if low.lambda == high.lambda {
            continue;
        }
        for (e, sign) in [(low, 2i64), (high, -2i64)] {
            if e.location != Location::Outside && e.lambda >= lo - r && e.lambda <= hi + r {
                ends.push((e.lambda, e.location, sign));
            }
        }
    }
    ends.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut edges = Vec::new();
    let mut closed = Vec::new();
    let mut k = 0;
    while k < ends.len() {
        let mut m = k;
        while m + 1 < ends.len() && ends[m + 1].0 - ends[m].0 <= r_at(ends[m].0) {
            m += 1;
        }
        let group = &ends[k..=m];
        k = m + 1;
        let (g0, g1) = (group[0].0, group[group.len() - 1].0);
        let lambda = group.iter().map(|e| e.0).sum::<f64>() / group.len() as f64;
        if !(lambda > lo && lambda < hi) {
            continue;
        }
        let below = count(&bf.stretches, g0, false);
        let above = count(&bf.stretches, g1, true);
        // the net change carried by each kind of end
        let mut net = [0i64; 3];
        let mut present = [false; 3];
        for e in group.iter().filter(|e| e.1 != Location::Flat) {
            let i = match kind_of(e.1) {
                EdgeKind::Periodic => 0,
                EdgeKind::Antiperiodic => 1,
                _ => 2,
            };
            net[i] += e.2;
            present[i] = true;
        }
        if below != above {
            let kinds = [
                EdgeKind::Periodic,
                EdgeKind::Antiperiodic,
                EdgeKind::Resonance,
            ];
            let (i, n) = net
                .iter()
                .enumerate()
                .max_by_key(|(i, n)| (n.abs(), 3 - *i))
                .expect("three kinds");
            // ends of flat stretches alone (an extremum inside a θ-interval on which the band
            // function is constant within the resolution) make an interior edge
            let kind = if *n == 0 {
                EdgeKind::Resonance
            } else {
                kinds[i]
            };
            edges.push(Edge {
                lambda,
                kind,
                mult_below: below,
                mult_above: above,
                error: eig_err.max(0.5 * (g1 - g0)),
            });
        } else if below > 0 && (present[0] || present[1]) {
            closed.push(ClosedGap {
                lambda,
                kind: if present[0] {
                    EdgeKind::Periodic
                } else {
                    EdgeKind::Antiperiodic
                },
                multiplicity: below,
                width: g1 - g0,
            });
        }
    }
    let mut cuts = vec![lo];
    cuts.extend(edges.iter().map(|e: &Edge| e.lambda));
    cuts.push(hi);
    let mut bands: Vec<Band> = Vec::new();
    for (n, w) in cuts.windows(2).enumerate() {
        let mult = if n == 0 {
            edges
                .first()
                .map(|e| e.mult_below)
                .unwrap_or_else(|| count(&bf.stretches, lo, true))
        } else {
            edges[n - 1].mult_above
        };
        if mult > 0 {
            match bands.last_mut() {
                Some(b) if b.hi == w[0] && b.multiplicity == mult => b.hi = w[1],
                _ => bands.push(Band {
                    lo: w[0],
                    hi: w[1],
                    multiplicity: mult,
                }),
            }
        }
    }
    BandStructure {
        window: (lo, hi),
        bands,
        edges,
        closed_gaps: closed,
        resolution: r,
        resolution_relative: rel,
        resolution_floor: floor,
        evaluations: 0,
        certificate: None,
    }
}

/// Bands and gaps narrower than this (relative to max(|λ|, 1)) are not confirmed on the
/// monodromy: a point inside them is too close to an edge for the monodromy's error.
pub const CONFIRM_MIN_WIDTH: f64 = 1e-6;

/// Confirm the multiplicity of every band and gap wider than [`CONFIRM_MIN_WIDTH`] on the
/// window monodromy, at a point away from every stretch end.
fn confirm(
    u: &dyn Potential,
    bf: &BandFunctions,
    bs: &mut BandStructure,
    cert: &mut Certificate,
) -> Result<(), BandError> {
    let (lo, hi) = bs.window;
    let Ok(win) = WindowMonodromy::new(u, lo, hi) else {
        // too wide a window for the interpolated monodromy: nothing confirmed
        cert.monodromy_skipped = bs.edges.len() + 1;
        return Ok(());
    };
    let err = win.error_estimate();
    let mut ends: Vec<f64> = bf
        .stretches
        .iter()
        .flat_map(|s| [s.start, s.end])
        .filter(|e| e.location != Location::Outside)
        .map(|e| e.lambda)
        .filter(|l| *l > lo && *l < hi)
        .collect();
    ends.push(lo);
    ends.push(hi);
    ends.sort_by(|a, b| a.total_cmp(b));
    let mut cuts = vec![lo];
    cuts.extend(bs.edges.iter().map(|e| e.lambda));
    cuts.push(hi);
    for w in cuts.windows(2) {
        let width = w[1] - w[0];
        if width <= CONFIRM_MIN_WIDTH * w[0].abs().max(w[1].abs()).max(1.0) {
            cert.monodromy_skipped += 1;
            continue;
        }
        // the middle of the widest stretch-end-free part of the piece
        let inner: Vec<f64> = std::iter::once(w[0])
            .chain(ends.iter().copied().filter(|l| *l > w[0] && *l < w[1]))
            .chain(std::iter::once(w[1]))
            .collect();
        let (x, _) = inner
            .windows(2)
            .map(|p| (0.5 * (p[0] + p[1]), p[1] - p[0]))
            .fold((0.5 * (w[0] + w[1]), 0.0), |acc, c| {
                if c.1 > acc.1 {
                    c
                } else {
                    acc
                }
            });
        let hill = count_at(&bf.stretches, x);
        let m = win.matrix(x)?;
        let taus = crate::linalg::eigenvalues(&m).map_err(FloquetError::from)?;
        let c = crate::spectral::floquet::count_on_circle(&taus, crate::linalg::frobenius(&m), err);
        if c.near > 0 {
            cert.monodromy_skipped += 1;
            continue;
        }
        if c.on != hill {
            return Err(BandError::Disagreement {
                lambda: x,
                hill,
                monodromy: c.on,
            });
        }
        cert.monodromy_confirmed += 1;
    }
    Ok(())
}

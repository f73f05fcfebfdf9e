//! Floquet multipliers and multiplicities of (schper) at given λ, for a list of points.
//!
//! For a real potential the points are sorted and grouped into shared windows of the window
//! monodromy ([`crate::spectral::window::WindowMonodromy`]): a group grows while
//! `√Λ ≤ 2√Λ₀ + 4` (Λ = |λ| + max‖U‖ + 1, Λ₀ its value at the group's first point), so the
//! blocks of a window are sized for its points to within a factor of about two and each
//! point is as accurate as in a window of its own; one setup then serves every point of the
//! group at about half a microsecond each. A complex potential uses one converged Magnus
//! monodromy ([`crate::spectral::floquet::Monodromy`]) for all points.
//!
//! The multiplicity at a point counts the multipliers on the unit circle directly against
//! the monodromy's error ([`crate::spectral::floquet::count_on_circle`]): coincident
//! multipliers inside a band are counted, any |τ| is handled, and a point within error of a
//! band edge is marked as such instead of being assigned to one side.
//!
//! What is certified: for a real symmetric potential, a point whose multipliers are all
//! clear of the unit circle or on it within rounding has the multiplicity given, to the
//! monodromy's error. For a complex (non-self-adjoint) potential the multipliers are as
//! accurate as the Magnus error estimate, but the spectrum is not a union of real bands and
//! the count is that of multipliers with |τ| = 1 within the tolerance; it is not certified.

use crate::linalg::CMat;
use crate::ode::magnus::MagnusOrder;
use crate::spectral::floquet::{
    count_on_circle, pair_multipliers, CircleCount, FloquetError, Monodromy,
};
use crate::spectral::potential::check_period;
use crate::spectral::window::WindowMonodromy;
use crate::spectral::Potential;
use num_complex::Complex64;
use rayon::prelude::*;

/// Floquet data at one λ.
#[derive(Debug, Clone, PartialEq)]
pub struct PointFloquet {
    /// The spectral parameter.
    pub lambda: f64,
    /// The 2d multipliers (for a real symmetric potential each small one is 1/τ of its
    /// partner, [`pair_multipliers`]).
    pub multipliers: Vec<Complex64>,
    /// The count on, near and off the unit circle.
    pub count: CircleCount,
    /// The relative error estimate of the monodromy used.
    pub error: f64,
}

impl PointFloquet {
    /// The multiplicity of the spectrum at λ (number of multipliers on the unit circle,
    /// including those at a band edge within error).
    pub fn multiplicity(&self) -> usize {
        self.count.multiplicity()
    }

    /// Whether λ lies at a band edge (or a non-semisimple collision) within the error.
    pub fn at_edge_within_error(&self) -> bool {
        self.count.near > 0
    }
}

/// Which monodromy served the points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PointsMonodromy {
    /// Window monodromies shared by groups of points.
    Window {
        /// Number of windows.
        windows: usize,
        /// The most blocks per period in one of them.
        max_blocks: usize,
    },
    /// One Magnus monodromy for every point.
    Magnus {
        /// Magnus order.
        order: usize,
        /// Steps per period.
        steps: usize,
        /// Its relative error estimate.
        error_estimate: f64,
    },
}

/// Floquet data at a list of points.
#[derive(Debug, Clone, PartialEq)]
pub struct PointsReport {
    /// The points, in the order given.
    pub points: Vec<PointFloquet>,
    /// The monodromy used.
    pub monodromy: PointsMonodromy,
    /// Whether the potential is real symmetric (self-adjoint Floquet theory applies).
    pub self_adjoint: bool,
}

/// The tightest target accuracy the window monodromy serves: its propagators are converged
/// to a plateau near 1e-13 ([`crate::spectral::window`]), so a tighter `tol` is met by a
/// Magnus monodromy instead.
pub const WINDOW_TOLERANCE: f64 = 1e-13;

/// How the monodromy for points is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointOptions {
    /// Use the window monodromy for real potentials when `tol` ≥ [`WINDOW_TOLERANCE`] (else
    /// Magnus for every potential).
    pub window: bool,
    /// Magnus order (4 or 6).
    pub order: MagnusOrder,
    /// Target relative accuracy of a Magnus monodromy.
    pub tol: f64,
}

impl Default for PointOptions {
    fn default() -> Self {
        PointOptions {
            window: true,
            order: MagnusOrder::Six,
            tol: 1e-13,
        }
    }
}

/// Group sorted λ into windows: `(start, end)` index ranges into `sorted`.
fn groups(sorted: &[f64], unorm: f64) -> Vec<(usize, usize)> {
    let cap = |l: f64| (l.abs() + unorm + 1.0).sqrt();
    let mut out = Vec::new();
    let mut start = 0;
    while start < sorted.len() {
        let limit = 2.0 * cap(sorted[start]) + 4.0;
        let mut end = start + 1;
        while end < sorted.len() && cap(sorted[end]) <= limit {
            end += 1;
        }
        out.push((start, end));
        start = end;
    }
    out
}

/// Floquet data of `u` at `lambdas` (module documentation).
///
/// ```
/// use dressing::spectral::points::{floquet_at, PointOptions};
/// use dressing::spectral::potential::PseudoMathieu;
/// // (A) with A = 3: two pairs of multipliers meet on the unit circle at λ = 4.75
/// // (ρ₁ + ρ₂ = 4 in (chareq)) inside the band of multiplicity 4
/// let r = floquet_at(&PseudoMathieu { a: 3.0 }, &[4.7, 4.75, 4.8], &PointOptions::default()).unwrap();
/// let m: Vec<usize> = r.points.iter().map(|p| p.multiplicity()).collect();
/// assert_eq!(m, vec![4, 4, 4]);
/// ```
pub fn floquet_at(
    u: &dyn Potential,
    lambdas: &[f64],
    opts: &PointOptions,
) -> Result<PointsReport, FloquetError> {
    let period = u.period().ok_or(FloquetError::NotPeriodic)?;
    if !crate::spectral::potential::period_in_range(period) {
        return Err(FloquetError::BadPeriod(period));
    }
    if let Some(&bad) = lambdas.iter().find(|l| !l.is_finite()) {
        return Err(FloquetError::BadWindow { lo: bad, hi: bad });
    }
    check_period(u)?;
    let self_adjoint = u.is_real() && u.is_symmetric();
    let d = u.dim();
    if lambdas.is_empty() {
        return Ok(PointsReport {
            points: Vec::new(),
            monodromy: PointsMonodromy::Window {
                windows: 0,
                max_blocks: 0,
            },
            self_adjoint,
        });
    }
    let finish = |lambda: f64,
                  mut taus: Vec<Complex64>,
                  norm: f64,
                  err: f64|
     -> Result<PointFloquet, FloquetError> {
        if self_adjoint {
            pair_multipliers(&mut taus);
        }
        let count = count_on_circle(&taus, norm, err);
        Ok(PointFloquet {
            lambda,
            multipliers: taus,
            count,
            error: err,
        })
    };
    if opts.window && u.is_real() && opts.tol >= WINDOW_TOLERANCE {
        let mut order: Vec<usize> = (0..lambdas.len()).collect();
        order.sort_by(|&a, &b| lambdas[a].total_cmp(&lambdas[b]));
        let sorted: Vec<f64> = order.iter().map(|&i| lambdas[i]).collect();
        let mut buf = CMat::zeros(d, d);
        let mut unorm = 0.0f64;
        for k in 0..64 {
            u.eval_into(period * k as f64 / 64.0, &mut buf);
            unorm = unorm.max(crate::linalg::frobenius(&buf));
        }
        let gs = groups(&sorted, unorm);
        let windows: Vec<WindowMonodromy> = gs
            .par_iter()
            .map(|&(a, b)| {
                let (lo, hi) = (sorted[a], sorted[b - 1]);
                let pad = 1e-6 * lo.abs().max(hi.abs()).max(1.0);
                WindowMonodromy::new(u, lo - pad, hi + pad)
            })
            .collect::<Result<_, _>>()?;
        let max_blocks = windows.iter().map(|w| w.blocks()).max().unwrap_or(0);
        let mut out: Vec<Option<PointFloquet>> = vec![None; lambdas.len()];
        let computed: Vec<(usize, PointFloquet)> = gs
            .par_iter()
            .zip(&windows)
            .flat_map_iter(|(&(a, b), w)| {
                let err = w.error_estimate();
                (a..b).map(move |k| (k, w, err))
            })
            .map(|(k, w, err)| {
                let l = sorted[k];
                let (taus, norm) = w.multipliers(l)?;
                Ok((order[k], finish(l, taus, norm, err)?))
            })
            .collect::<Result<_, FloquetError>>()?;
        for (i, p) in computed {
            out[i] = Some(p);
        }
        return Ok(PointsReport {
            points: out.into_iter().map(|p| p.expect("every point")).collect(),
            monodromy: PointsMonodromy::Window {
                windows: windows.len(),
                max_blocks,
            },
            self_adjoint,
        });
    }
    // Magnus for every point, converged at the extreme and middle points
    let mut probes: Vec<f64> = lambdas.to_vec();
    probes.sort_by(|a, b| a.total_cmp(b));
    let probes = vec![
        probes[0],
        probes[probes.len() / 2],
        probes[probes.len() - 1],
    ];
    let (mono, est) = Monodromy::converged(u, opts.order, &probes, opts.tol)?;
    let err = est.max(8.0 * f64::EPSILON * mono.n_steps() as f64);
    let points = lambdas
        .par_iter()
        .map(|&l| {
            let m = mono.matrix(Complex64::new(l, 0.0));
            finish(
                l,
                crate::linalg::eigenvalues(&m)?,
                crate::linalg::frobenius(&m),
                err,
            )
        })
        .collect::<Result<_, _>>()?;
    Ok(PointsReport {
        points,
        monodromy: PointsMonodromy::Magnus {
            order: mono.order().order(),
            steps: mono.n_steps(),
            error_estimate: est,
        },
        self_adjoint,
    })
}

//! A KdV run from a problem: the grid chosen from the data, the flow integrated, and the
//! spectral data and conserved integrals compared at both ends.

use super::etdrk4::{KdvOptions, KdvRun, KdvSolver};
use super::field::{FieldKind, Grid, PeriodicField};
use super::flow::Flow;
use super::{conserved, floquet_invariants, periodic_eigenvalues, KdvError};
use crate::linalg::CMat;
use crate::spectral::Potential;
use num_complex::Complex64;

/// The largest grid chosen automatically (more points must be asked for).
pub const MAX_AUTO_POINTS: usize = 4096;

/// The relative Fourier tail below which a grid resolves the initial data.
pub const RESOLVED_TAIL: f64 = 1e-13;

/// The grid for `u`: `points` if given, else twice the smallest power of two from 64 on which
/// the coefficients above a quarter of the grid are below [`RESOLVED_TAIL`] of the largest
/// (at most [`MAX_AUTO_POINTS`]), so that the dealiased band holds the data four times over.
pub fn choose_grid(
    u: &dyn Potential,
    kind: FieldKind,
    points: Option<usize>,
) -> Result<PeriodicField, KdvError> {
    let sample = |n: usize| sample_on(u, kind, n);
    if let Some(n) = points {
        return sample(n);
    }
    let mut n = 64;
    loop {
        let f = sample(n)?;
        if f.tail() <= RESOLVED_TAIL {
            // twice the resolving grid: room for the higher modes the flows create
            return if 2 * n <= MAX_AUTO_POINTS {
                sample(2 * n)
            } else {
                Ok(f)
            };
        }
        if n >= MAX_AUTO_POINTS {
            return Err(KdvError::Unresolved {
                t: 0.0,
                tail: f.tail(),
                points: n,
            });
        }
        n *= 2;
    }
}

/// `u` (U or V by `kind`) at the `n` points of a grid over its period.
pub fn sample_on(u: &dyn Potential, kind: FieldKind, n: usize) -> Result<PeriodicField, KdvError> {
    let grid = Grid::new(n, u.period().ok_or(KdvError::NotPeriodic)?)?;
    PeriodicField::from_fn(grid, u.dim(), kind, |x, out| u.eval_into(x, out))
}

/// [`evolve`] from the potential `u` (U or V by `kind`) on the grid of [`choose_grid`];
/// without a given `points`, a run stopped as unresolved is repeated on twice the grid (up
/// to [`MAX_AUTO_POINTS`]).
#[allow(clippy::too_many_arguments)]
pub fn evolve_from(
    u: &dyn Potential,
    kind: FieldKind,
    points: Option<usize>,
    flow: &Flow,
    t_end: f64,
    snapshots: usize,
    opts: &KdvOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<KdvReport, KdvError> {
    let mut field = choose_grid(u, kind, points)?;
    loop {
        let report = evolve(&field, flow, t_end, snapshots, opts, progress)?;
        let n = field.grid().points();
        match report.run.stopped {
            Some(KdvError::Unresolved { .. }) if points.is_none() && 2 * n <= MAX_AUTO_POINTS => {
                field = sample_on(u, kind, 2 * n)?;
            }
            _ => return Ok(report),
        }
    }
}

/// How the spectrum was compared between the ends of a run.
#[derive(Debug, Clone, PartialEq)]
pub enum SpectralCheck {
    /// A self-adjoint U: the periodic and antiperiodic eigenvalues up to `lambda_max`
    /// (merged, ascending), by Hill's method.
    Edges {
        /// The cut.
        lambda_max: f64,
        /// At t = 0.
        initial: Vec<f64>,
        /// At the last snapshot.
        final_: Vec<f64>,
        /// The largest change of an edge.
        max_drift: f64,
    },
    /// Any other U: the characteristic polynomial of the monodromy M(λ) at these λ.
    Floquet {
        /// The λ.
        lambdas: Vec<f64>,
        /// The largest change of a coefficient, relative to (1 + |tr M|)^k.
        max_drift: f64,
    },
}

impl SpectralCheck {
    /// The largest drift.
    pub fn max_drift(&self) -> f64 {
        match self {
            SpectralCheck::Edges { max_drift, .. } | SpectralCheck::Floquet { max_drift, .. } => {
                *max_drift
            }
        }
    }
}

/// A run with its checks.
#[derive(Debug, Clone)]
pub struct KdvReport {
    /// The run (snapshots, steps, and why it stopped early if it did).
    pub run: KdvRun,
    /// The spectral data compared between t = 0 and the last snapshot.
    pub spectral: SpectralCheck,
    /// [`conserved`] at t = 0.
    pub conserved_initial: [Complex64; 3],
    /// [`conserved`] at the last snapshot.
    pub conserved_final: [Complex64; 3],
}

/// Integrate `flow` from `initial` to `t_end` with `snapshots` equally spaced snapshots after
/// t = 0 (the last at t_end), then compare the spectral data and the conserved integrals.
pub fn evolve(
    initial: &PeriodicField,
    flow: &Flow,
    t_end: f64,
    snapshots: usize,
    opts: &KdvOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<KdvReport, KdvError> {
    if !(t_end.is_finite() && t_end > 0.0) || snapshots == 0 || snapshots > 10_000 {
        return Err(KdvError::Times);
    }
    let times: Vec<f64> = (1..=snapshots)
        .map(|k| {
            if k == snapshots {
                t_end
            } else {
                t_end * k as f64 / snapshots as f64
            }
        })
        .collect();
    let mut solver = KdvSolver::new(initial, flow)?;
    let run = solver.run(initial, &times, opts, progress)?;
    let last = &run.snapshots.last().expect("t = 0 at least").field;
    let spectral = spectral_check(initial, last)?;
    Ok(KdvReport {
        conserved_initial: conserved(initial),
        conserved_final: conserved(last),
        spectral,
        run,
    })
}

/// Compare the spectral data of two fields ([`SpectralCheck`]).
pub fn spectral_check(a: &PeriodicField, b: &PeriodicField) -> Result<SpectralCheck, KdvError> {
    let (ua, ub) = (a.trig_potential(), b.trig_potential());
    let t = a.grid().period();
    let samples = a.potential().samples();
    let top = samples
        .iter()
        .map(|m| m.iter().map(|z| z.norm()).sum::<f64>())
        .fold(0.0, f64::max);
    let k = 2.0 * std::f64::consts::PI / t;
    if ua.is_real() && ua.is_symmetric() && ub.is_real() && ub.is_symmetric() {
        // the edges up to about the fourth Fourier level above the potential
        let lambda_max = top + 9.0 * k * k;
        let (pa, aa) = periodic_eigenvalues(a, lambda_max + 1.0)?;
        let (pb, ab) = periodic_eigenvalues(b, lambda_max + 1.0)?;
        let merge = |p: Vec<f64>, q: Vec<f64>| {
            let mut v: Vec<f64> = p.into_iter().chain(q).collect();
            v.sort_by(f64::total_cmp);
            v
        };
        let (mut ea, mut eb) = (merge(pa, aa), merge(pb, ab));
        let keep = ea.iter().filter(|&&l| l <= lambda_max).count();
        ea.truncate(keep);
        let max_drift = ea
            .iter()
            .enumerate()
            .map(|(i, l)| eb.get(i).map_or(f64::INFINITY, |m| (l - m).abs()))
            .fold(0.0, f64::max);
        eb.truncate(keep);
        Ok(SpectralCheck::Edges {
            lambda_max,
            initial: ea,
            final_: eb,
            max_drift,
        })
    } else {
        let lambdas = vec![0.37 * top + 0.5 * k * k, top + 2.2 * k * k];
        let fa = floquet_invariants(a, &lambdas)?;
        let fb = floquet_invariants(b, &lambdas)?;
        let mut max_drift = 0.0f64;
        for (x, y) in fa.iter().zip(&fb) {
            let m = 1.0 + x[0].norm();
            for (j, (p, q)) in x.iter().zip(y).enumerate() {
                max_drift = max_drift.max((p - q).norm() / m.powi(j as i32 + 1));
            }
        }
        Ok(SpectralCheck::Floquet { lambdas, max_drift })
    }
}

/// The flow named `name` (`t1` … `t4`, `commutator`, `nonlocal`), with the matrix C where it
/// needs one.
pub fn flow_by_name(name: &str, c: Option<&CMat>) -> Result<Flow, KdvError> {
    let need_c = || c.cloned().ok_or(KdvError::NeedsC);
    match name {
        "commutator" => Ok(Flow::Commutator(need_c()?)),
        "nonlocal" => Ok(Flow::Nonlocal(need_c()?)),
        t if t.starts_with('t') => match t[1..].parse::<usize>() {
            Ok(k) if (1..=crate::limits::MAX_KDV_FLOW).contains(&k) => Ok(Flow::Hierarchy(k)),
            Ok(k) => Err(KdvError::FlowOrder(k)),
            Err(_) => Err(KdvError::FlowName(name.to_string())),
        },
        _ => Err(KdvError::FlowName(name.to_string())),
    }
}

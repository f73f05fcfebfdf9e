//! The spectrum of a problem: which route serves it, and both routes compared on request.
//!
//! For a [`System`] the operator is L = −D² + U with U given directly (`[potential]`), or the
//! potential of a solution: S(Ω² − Ω' + P)S⁻¹ of (schbog) for a top or a satellite (through
//! its matrix form), (ufb) for a chain, over the period of the solution found by event
//! location. The **Floquet route** (the certified band structure of
//! [`crate::spectral::bands`] on a window, Floquet data of [`crate::spectral::points`] at
//! points) needs a periodic potential; tops of dimension d ≥ 3 have quasi-periodic
//! potentials and use the **algebraic route** of Theorem 4 ([`crate::spectral::algebraic`]).
//! For a 2-D top both apply, and `check` runs both and compares their edges and
//! multiplicities; a disagreement is an error.
//!
//! ```
//! use dressing::spectral::spectrum::{spectrum, SpectrumOptions};
//! let p = dressing::problem::from_toml("[potential]\nname = \"pseudo-mathieu\"\nA = 3\n").unwrap();
//! let r = spectrum(&p.system, Some((-3.0, 6.0)), None, &SpectrumOptions::default()).unwrap();
//! let bands = r.bands.unwrap();
//! assert_eq!(bands.bands.len(), 2);
//! ```

use crate::spectral::algebraic::{self, AlgebraicError, AlgebraicSpectrum};
use crate::spectral::bands::{band_structure, BandError, BandOptions, BandStructure};
use crate::spectral::floquet::FloquetError;
use crate::spectral::points::{floquet_at, PointOptions, PointsReport};
use crate::spectral::solution::SolutionPotential;
use crate::spectral::Potential;
use crate::system::System;
use crate::top::{Top, TopState};
use std::sync::Arc;

/// The route to the spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Route {
    /// Floquet theory of the periodic potential.
    Floquet,
    /// The algebraic route of Theorem 4 (tops only).
    Algebraic,
}

/// Options of [`spectrum`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpectrumOptions {
    /// The route; `None`: Floquet where the potential is periodic, algebraic for tops of
    /// dimension ≥ 3.
    pub route: Option<Route>,
    /// Run both routes (a 2-D top) and compare them.
    pub check: bool,
    /// Options of the band structure.
    pub bands: BandOptions,
    /// Options of the points.
    pub points: PointOptions,
}

/// What the algebraic route gives.
#[derive(Debug, Clone, PartialEq)]
pub struct AlgebraicReport {
    /// Bands on the window.
    pub bands: Vec<algebraic::Band>,
    /// Edges on the window (changes of multiplicity only).
    pub edges: Vec<algebraic::AlgebraicEdge>,
    /// Multiplicities at the points.
    pub points: Vec<(f64, usize)>,
}

/// The two routes compared (a 2-D top).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RouteCheck {
    /// Same number of edges with the same multiplicities on both sides.
    pub edges_agree: bool,
    /// The largest distance of corresponding edges.
    pub max_edge_difference: f64,
}

/// The spectrum of a problem.
#[derive(Debug, Clone)]
pub struct SpectrumReport {
    /// The route whose results are the answer.
    pub route: Route,
    /// The potential, in words (Floquet route).
    pub potential: Option<String>,
    /// Its period (Floquet route).
    pub period: Option<f64>,
    /// The band structure on the window (Floquet route).
    pub bands: Option<BandStructure>,
    /// Floquet data at the points (Floquet route).
    pub points: Option<PointsReport>,
    /// The algebraic route's results (tops).
    pub algebraic: Option<AlgebraicReport>,
    /// Both routes compared.
    pub check: Option<RouteCheck>,
}

/// Errors of [`spectrum`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SpectrumError {
    /// Neither a window nor points.
    #[error("give a window of λ or points at which to compute")]
    Nothing,
    /// A period-N chain.
    #[error(
        "spectrum of a period-N chain is not supported; use its block reduction as a period-one \
         [chain]"
    )]
    PeriodicChain,
    /// The algebraic route or the check asked for a system that is not a top.
    #[error("the algebraic route (Theorem 4) and the check need a [top] or [satellite]")]
    NeedsTop,
    /// A top of dimension d ≥ 3 on the Floquet route.
    #[error(
        "the potential of a {0}-dimensional top is only quasi-periodic, so the Floquet route does \
         not apply; use the algebraic route"
    )]
    QuasiPeriodic(usize),
    /// The period of a solution was not found.
    #[error("while looking for the period of the solution: {0}")]
    Period(String),
    /// No period and no algebraic route.
    #[error(
        "the potential is not periodic (no `period`, or no period of the solution found) and no \
         algebraic route applies: Floquet theory needs a periodic potential (for the discrete \
         levels of a confining one, compute its levels)"
    )]
    NotPeriodic,
    /// The band structure failed.
    #[error("{0}")]
    Bands(#[from] BandError),
    /// The Floquet data at points failed.
    #[error("{0}")]
    Points(#[from] FloquetError),
    /// The algebraic route failed.
    #[error("{0}")]
    Algebraic(#[from] AlgebraicError),
    /// The two routes disagree.
    #[error(
        "the Floquet and algebraic routes disagree ({floquet} vs {algebraic} edges); please \
         report this"
    )]
    RoutesDisagree {
        /// Edges of the Floquet route.
        floquet: usize,
        /// Edges of the algebraic route.
        algebraic: usize,
    },
}

/// The top behind a system, if it is one (a satellite through its matrix form).
pub(crate) fn top_of(system: &System) -> Option<(Top, TopState)> {
    match system {
        System::Top(t, s) => Some((t.clone(), s.clone())),
        System::Satellite(sat, s) => Some(sat.to_top(s)),
        _ => None,
    }
}

/// The potential of the Floquet route, with its description.
pub fn floquet_potential(system: &System) -> Result<(Arc<dyn Potential>, String), SpectrumError> {
    match system {
        System::Potential(p) => Ok((p.potential.clone(), p.description.clone())),
        System::Periodic(..) => Err(SpectrumError::PeriodicChain),
        System::Chain(c, s) => {
            let sp = SolutionPotential::from_chain(c, s, 1e3)
                .map_err(|e| SpectrumError::Period(e.to_string()))?;
            let d = match sp.found_period() {
                Some(t) => format!(
                    "potential −F' + F² + B (ufb) of the chain, period {t} found by event location"
                ),
                None => "potential −F' + F² + B (ufb) of the chain".to_string(),
            };
            Ok((Arc::new(sp), d))
        }
        _ => {
            let (t, s) = top_of(system).expect("a top or a satellite");
            if t.dim() != 2 {
                return Err(SpectrumError::QuasiPeriodic(t.dim()));
            }
            let sp = SolutionPotential::from_top(&t, &s, 1e4)
                .map_err(|e| SpectrumError::Period(e.to_string()))?;
            let d = format!(
                "potential S(Ω² − Ω' + P)S⁻¹ of the top (schbog), (Utoptil), period {} found by \
                 event location",
                sp.found_period().map(|t| t.to_string()).unwrap_or_default()
            );
            Ok((Arc::new(sp), d))
        }
    }
}

/// The spectrum of `system` on `window` and/or at `points` (module documentation).
pub fn spectrum(
    system: &System,
    window: Option<(f64, f64)>,
    points: Option<&[f64]>,
    opts: &SpectrumOptions,
) -> Result<SpectrumReport, SpectrumError> {
    if window.is_none() && points.is_none() {
        return Err(SpectrumError::Nothing);
    }
    if matches!(system, System::Periodic(..)) {
        return Err(SpectrumError::PeriodicChain);
    }
    let top = top_of(system);
    // the band structure (either route) of a potential larger than the limit
    let (d, limit) = (system.dim(), crate::limits::MAX_POTENTIAL_DIM);
    if d > limit && (window.is_some() || top.as_ref().is_some_and(|(t, _)| t.dim() >= 3)) {
        return Err(SpectrumError::Bands(BandError::Dimension(
            crate::spectral::potential::DimensionError { d, limit },
        )));
    }
    let wants_algebraic = opts.route == Some(Route::Algebraic) || opts.check;
    if wants_algebraic && top.is_none() {
        return Err(SpectrumError::NeedsTop);
    }
    let algebraic_route = match &top {
        Some((t, s)) if wants_algebraic || (opts.route.is_none() && t.dim() >= 3) => {
            Some(AlgebraicSpectrum::from_top(t, s)?)
        }
        _ => None,
    };
    let use_floquet = opts.route != Some(Route::Algebraic)
        && !(algebraic_route.is_some() && !opts.check && opts.route.is_none());
    let mut report = SpectrumReport {
        route: if use_floquet {
            Route::Floquet
        } else {
            Route::Algebraic
        },
        potential: None,
        period: None,
        bands: None,
        points: None,
        algebraic: None,
        check: None,
    };
    if use_floquet {
        let (pot, desc) = floquet_potential(system)?;
        if pot.period().is_none() {
            return Err(SpectrumError::NotPeriodic);
        }
        report.potential = Some(desc);
        report.period = pot.period();
        if let Some((lo, hi)) = window {
            report.bands = Some(band_structure(pot.as_ref(), lo, hi, &opts.bands)?);
        }
        if let Some(pts) = points {
            report.points = Some(floquet_at(pot.as_ref(), pts, &opts.points)?);
        }
    }
    if let Some(alg) = &algebraic_route {
        let (bands, edges) = match window {
            Some((lo, hi)) => (
                alg.bands(lo, hi),
                alg.edges(lo, hi)
                    .into_iter()
                    .filter(|e| e.is_edge())
                    .collect(),
            ),
            None => (Vec::new(), Vec::new()),
        };
        let pts = points
            .map(|p| p.iter().map(|&l| (l, alg.multiplicity(l))).collect())
            .unwrap_or_default();
        if let Some(fb) = &report.bands {
            let mut worst = 0.0f64;
            let mut agree = edges.len() == fb.edges.len();
            for (a, f) in edges.iter().zip(&fb.edges) {
                worst = worst.max((a.lambda - f.lambda).abs());
                agree &= a.mult_below == f.mult_below && a.mult_above == f.mult_above;
            }
            if !agree {
                return Err(SpectrumError::RoutesDisagree {
                    floquet: fb.edges.len(),
                    algebraic: edges.len(),
                });
            }
            report.check = Some(RouteCheck {
                edges_agree: agree,
                max_edge_difference: worst,
            });
        }
        report.algebraic = Some(AlgebraicReport {
            bands,
            edges,
            points: pts,
        });
    }
    Ok(report)
}

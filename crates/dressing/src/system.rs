//! A problem of `dressing`: one of the paper's systems with its initial data, or a potential,
//! with the defaults of a run. The [`crate::problem`] module (feature `serde`) reads them
//! from TOML; everything that computes with them takes them as plain values.

use crate::chain::{Chain, ChainState, PeriodicChain};
use crate::linalg::CMat;
use crate::satellite::{Satellite, SatelliteState};
use crate::spectral::potential::ExoticOscillator;
use crate::spectral::Potential;
use crate::top::{Top, TopState};
use std::sync::Arc;

/// A system with its initial state, or a potential.
#[derive(Debug, Clone)]
// (built once per problem and matched everywhere: boxing the chain would buy nothing)
#[allow(clippy::large_enum_variant)]
pub enum System {
    /// The period-one dressing chain (fbtop).
    Chain(Chain, ChainState),
    /// The dressing chain (fbx) with the closure (perN): the chain and N initial F and B.
    Periodic(PeriodicChain, Vec<CMat>, Vec<CMat>),
    /// The top (Bog2).
    Top(Top, TopState),
    /// The satellite (Bel).
    Satellite(Satellite, SatelliteState),
    /// A potential of L = −D² + U given directly.
    Potential(PotentialSpec),
}

impl System {
    /// A short name for summaries.
    pub fn kind(&self) -> &'static str {
        match self {
            System::Chain(..) => "chain (fbtop)",
            System::Periodic(..) => "periodic chain (fbx), (perN)",
            System::Top(..) => "top (Bog2)",
            System::Satellite(..) => "satellite (Bel)",
            System::Potential(..) => "potential",
        }
    }

    /// The dimension d.
    pub fn dim(&self) -> usize {
        match self {
            System::Chain(c, _) => c.dim(),
            System::Periodic(c, ..) => c.dim(),
            System::Top(t, _) => t.dim(),
            System::Satellite(..) => 3,
            System::Potential(p) => p.potential.dim(),
        }
    }
}

/// A potential with a one-line description.
#[derive(Clone)]
pub struct PotentialSpec {
    /// The potential.
    pub potential: Arc<dyn Potential>,
    /// What it is, for reports.
    pub description: String,
    /// The closed-form oscillator (pot2), when it is one (its levels have a dedicated method).
    pub oscillator: Option<ExoticOscillator>,
}

impl std::fmt::Debug for PotentialSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PotentialSpec({})", self.description)
    }
}

/// The settings of a run: a problem's `[integrate]` table holds its defaults, and the same
/// type passed to [`crate::simulate::simulate`] overrides them one by one (a setting given
/// there wins; [`crate::simulate::Origin`] says where each came from).
#[derive(Debug, Clone, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct RunSettings {
    /// Start of the interval [default 0].
    pub x_start: Option<f64>,
    /// End of the interval [default 10].
    pub x_end: Option<f64>,
    /// dop853 (default), rk4, strang (= split2), split4, split6, split8, isospectral4,
    /// isospectral8.
    pub method: Option<String>,
    /// Relative tolerance of dop853 [default 1e-12].
    pub rtol: Option<f64>,
    /// Absolute tolerance of dop853 [default 1e-14].
    pub atol: Option<f64>,
    /// Fixed step [default 1e-3 for rk4, 1e-2 for the splittings and isospectral methods].
    pub step: Option<f64>,
    /// Spacing of the output points [default (x_end − x_start)/100].
    pub output_step: Option<f64>,
    /// Continue a chain past real poles [default false].
    pub past_poles: Option<bool>,
    /// The largest number of steps [default [`crate::limits::default_max_steps`] of the
    /// system's dimension, a few seconds of work].
    pub max_steps: Option<usize>,
}

/// A problem: an optional title, the system, and the defaults of a run.
#[derive(Debug, Clone)]
pub struct Problem {
    /// Optional title.
    pub title: Option<String>,
    /// The system.
    pub system: System,
    /// The `[integrate]` defaults.
    pub integrate: RunSettings,
}

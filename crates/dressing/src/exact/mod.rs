//! The paper's explicit solutions ("Solutions of 1-periodic dressing chain in 2×2 matrix case"
//! and "Explicit examples in 2×2-matrix case"), each next to the numerics that check it, and
//! the registry of *named problems* built from them.
//!
//! - [`example1`]: the 2-D top (2dtop): ω(t), u, v, the period, (Utop), (Utoptil), (Spectop),
//!   the case A/B bands with λ0; and the four parameter sets of the 3-D figure.
//! - [`example2`]: the self-adjoint reduction (symf): the solution of (sys3), (e1:u), the
//!   pseudo-Mathieu family (A) with (chareq); and, for α ≠ 0, (pot2), its ground states from
//!   Aψ = 0, the raising operator ĀC and the levels (disc).
//! - [`example3`]: the reduction (vxx), (FB) with C⁻¹ = diag(1, γ): the sn-potential (e3:u)
//!   and the soliton-like potential with its explicit ψ.
//! - [`scalar`]: the scalar case C = cI of the 2×2 theorem.

use crate::chain::{Chain, ChainState};
use crate::spectral::Potential;
use crate::top::{Top, TopState};
use std::collections::BTreeMap;
use std::sync::Arc;

pub mod example1;
pub mod example2;
pub mod example3;
pub mod scalar;

/// Errors in building a named problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ExactError {
    /// A parameter is out of its domain.
    #[error("parameter `{name}` = {value} is not allowed: {reason}")]
    Parameter {
        /// Its name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why.
        reason: String,
    },
    /// Something else is wrong (described).
    #[error("{0}")]
    Other(String),
}

/// A parameter of a named problem, with its default and a one-line description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Param {
    /// Name as written in problem files.
    pub name: &'static str,
    /// Default value.
    pub default: f64,
    /// What it is.
    pub doc: &'static str,
}

/// What a named problem builds.
#[derive(Clone)]
// (built once per problem and matched everywhere: boxing the chain would buy nothing)
#[allow(clippy::large_enum_variant)]
pub enum NamedSystem {
    /// A chain (fbtop) with its initial state.
    Chain(Chain, ChainState),
    /// A top (Bog2) with its initial state.
    Top(Top, TopState),
    /// A potential of L = −D² + U.
    Potential(Arc<dyn Potential>),
}

/// A named problem: an explicit case of the paper, usable by `simulate`, `spectrum` and
/// `eigen`, listed by `dressing examples`.
#[derive(Clone)]
pub struct NamedProblem {
    /// Name used in problem files (`name = "..."`).
    pub name: &'static str,
    /// The paper's equation label it comes from, e.g. "(2dtop)".
    pub label: &'static str,
    /// One line on what it is.
    pub summary: &'static str,
    /// Its parameters.
    pub params: &'static [Param],
    /// Build it from parameter values (missing ones take their defaults).
    pub build: fn(&BTreeMap<String, f64>) -> Result<NamedSystem, ExactError>,
}

impl NamedProblem {
    /// The value of parameter `name`: given, or its default.
    pub fn value(&self, given: &BTreeMap<String, f64>, name: &str) -> f64 {
        given.get(name).copied().unwrap_or_else(|| {
            self.params
                .iter()
                .find(|p| p.name == name)
                .map(|p| p.default)
                .unwrap_or(f64::NAN)
        })
    }
}

/// Parameter value with its default, for the `build` functions.
pub fn param(given: &BTreeMap<String, f64>, params: &[Param], name: &str) -> f64 {
    given.get(name).copied().unwrap_or_else(|| {
        params
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.default)
            .expect("parameter declared in the problem's list")
    })
}

/// Every named problem.
pub fn all() -> Vec<NamedProblem> {
    let mut v = Vec::new();
    v.extend(example1::problems());
    v.extend(example2::problems());
    v.extend(example3::problems());
    v.extend(scalar::problems());
    v
}

/// The named problem called `name`.
pub fn find(name: &str) -> Option<NamedProblem> {
    all().into_iter().find(|p| p.name == name)
}

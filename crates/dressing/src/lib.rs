//! # dressing
//!
//! The mathematics of V. E. Adler and A. P. Veselov, *Spinning top in quadratic potential and
//! matrix dressing chain*, made computable. Equation labels in the documentation, such as
//! (fbtop), are the `\label`s of the paper's LaTeX source.
//!
//! The crate is a pure library: it knows nothing of files, terminals or command lines.
//! Data flows one way: a *system* with initial data → a *solution* produced by the [`ode`]
//! integrators → an *analysis* ([`lax`] invariants, spectral curves).
//!
//! Modules, one concept each:
//! - [`linalg`]: commutators, the Sylvester solve `CX + XC = R` behind (fbtop), (nondeg).
//! - [`ode`]: our own integrators (DOP853 with dense output and events, RK4, Magnus 4/6).
//! - [`chain`]: the period-one dressing chain (fbtop) and the period-N chain (fbx), (perN).
//! - [`reduction`]: the symmetric and Hermitian reductions (symf), (symherm) and the
//!   second-order form (vxx), (FB), (symv) of the chain.
//! - [`eigenfunction`]: the Baker–Akhiezer function ψ' = (μC − F)ψ of the curve (specC) and the
//!   Schrödinger equation along a chain, (egfnorm).
//! - [`lattice`]: the chain (fbx) as a lattice of Darboux transformations: (DLA), (TLA), the
//!   zero-curvature form (FU) with (UFf) and (UFv), and (vbx).
//! - [`lagrangian`]: the Lagrangians (Lagran), of (vxx) and of the φ-form of (fbtop), checked
//!   by the first variation of the action.
//! - [`quadrature`]: Gauss–Legendre rules.
//! - [`top`]: the rigid body in a quadratic potential (Bog2) on so(d) ⋉ Sym(d), with its
//!   reduction (redtop) to the chain and the body frame on SO(d).
//! - [`satellite`]: the 3-D satellite equations (Bel) in vector form.
//! - [`poly`]: polynomials: evaluation, discriminants, roots, Sturm counts.
//! - [`lax`]: the Lax matrix (lax), the spectral-curve polynomial (specC) and invariants.
//! - [`trajectory`]: sampled runs of any of the systems with their invariants followed.
//! - [`exact`]: the paper's explicit solutions and the named problems built from them.
//! - [`special`]: Jacobi elliptic functions, Weber (parabolic cylinder) and Hermite functions.
//! - [`spectral`]: spectra of L = −D² + U(x): potentials, Floquet bands, discrete levels.
//! - [`pictures`]: the data of the pictures of one's own problem (band diagrams, runs,
//!   levels and eigenfunctions).
//! - [`splitting`]: structure-preserving integrators (Lie–Poisson splitting of the top,
//!   isospectral steps of the chain).

//!
//! The core types are re-exported here; every function returns its module's error, and
//! [`Error`] wraps them all, so that `?` works across modules:
//!
//! ```
//! # #[cfg(feature = "serde")]
//! # fn main() -> dressing::Result<()> {
//! use dressing::{simulate, spectrum, RunSettings, SpectrumOptions};
//! // a 3-D top (Bog2): integrate it, then the bands of its operator (schbog) by Theorem 4
//! let top = dressing::problem::from_toml(
//!     "[top]\nJ = [1, 2, 3]\n\
//!      Omega = [[0, 0.5, 0], [-0.5, 0, 1], [0, -1, 0]]\n\
//!      P = [[8, 1, 2], [1, 0, 1], [2, 1, -4]]\n",
//! )?;
//! let run = simulate(&top, &RunSettings { x_end: Some(5.0), ..Default::default() })?;
//! assert!(run.trajectory.max_rel_drift() < 1e-9);
//! let report = spectrum(&top.system, Some((-20.0, 20.0)), None, &SpectrumOptions::default())?;
//! let bands = report.algebraic.expect("a 3-D top takes the algebraic route").bands;
//! // above the largest eigenvalue of P every one of the 2d = 6 exponents is imaginary
//! assert_eq!(bands.last().unwrap().multiplicity, 6);
//! # Ok(())
//! # }
//! # #[cfg(not(feature = "serde"))]
//! # fn main() {}
//! ```

#![warn(missing_docs)]

pub use chain::{Chain, ChainState, PeriodicChain};
pub use darboux::DarbouxTransform;
pub use error::{Error, Result};
pub use paper::{claims, Claim, ClaimValue};
pub use satellite::{Satellite, SatelliteState};
pub use simulate::{simulate, Simulation};
pub use spectral::bands::{band_structure, BandOptions, BandStructure};
pub use spectral::discrete::levels;
pub use spectral::points::{floquet_at, PointOptions, PointsReport};
pub use spectral::spectrum::{spectrum, SpectrumOptions, SpectrumReport};
pub use spectral::{Band, EdgeKind, Potential};
pub use system::{PotentialSpec, Problem, RunSettings, System};
pub use top::{Top, TopState};
pub use trajectory::{Method, RunSpec, Trajectory};

pub mod chain;
pub mod darboux;
mod dd;
pub mod eigenfunction;
pub mod error;
pub mod exact;
pub mod kdv;
pub mod lagrangian;
pub mod lattice;
pub mod lax;
pub mod limits;
pub mod linalg;
pub mod ode;
pub mod painleve;
pub mod paper;
pub mod pictures;
pub mod poly;
#[cfg(feature = "serde")]
pub mod problem;
pub mod quadrature;
pub mod reduction;
pub mod satellite;
pub mod simulate;
pub mod special;
pub mod spectral;
pub mod splitting;
pub mod system;
pub mod top;
pub mod trajectory;

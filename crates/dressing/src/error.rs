//! One error type for the whole library: [`Error`] wraps the error of every module, so that
//! code calling several of them (bindings, scripts) can use `Result<T, dressing::Error>` and
//! `?` throughout, and still match on the module's own error for the details.
//!
//! Every module keeps its own `#[non_exhaustive]` error enum, named after its mathematics
//! (a [`crate::chain::ChainError`] says which matrix of (fbtop) is wrong, a
//! [`crate::spectral::bands::BandError`] why a band structure of (schper) could not be
//! certified); the message of an [`Error`] is the message of the error it wraps.

/// Any error of the library; each variant wraps one module's error (its `Display` is that
/// error's message, and [`std::error::Error::source`] is that error's source).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A problem description that cannot be read ([`crate::problem`], feature `serde`).
    #[cfg(feature = "serde")]
    #[error(transparent)]
    Problem(#[from] crate::problem::ProblemError),
    /// A run that cannot be set up ([`mod@crate::simulate`]).
    #[error(transparent)]
    Simulate(#[from] crate::simulate::SimulateError),
    /// An invalid run specification or initial state ([`crate::trajectory`]).
    #[error(transparent)]
    Run(#[from] crate::trajectory::RunSpecError),
    /// An integrator failure ([`crate::ode`]).
    #[error(transparent)]
    Ode(#[from] crate::ode::OdeError),
    /// The chain (fbtop), (fbx) ([`crate::chain`]).
    #[error(transparent)]
    Chain(#[from] crate::chain::ChainError),
    /// The top (Bog2) ([`crate::top`]).
    #[error(transparent)]
    Top(#[from] crate::top::TopError),
    /// The satellite (Bel) ([`crate::satellite`]).
    #[error(transparent)]
    Satellite(#[from] crate::satellite::SatelliteError),
    /// Linear algebra: the Sylvester solve of (fbtop), (nondeg) ([`crate::linalg`]).
    #[error(transparent)]
    Linalg(#[from] crate::linalg::LinalgError),
    /// The reductions (symf), (symherm), (vxx) ([`crate::reduction`]).
    #[error(transparent)]
    Reduction(#[from] crate::reduction::ReductionError),
    /// The structure-preserving integrators ([`crate::splitting`]).
    #[error(transparent)]
    Splitting(#[from] crate::splitting::SplittingError),
    /// The Painlevé reductions and the continuation past poles ([`crate::painleve`]).
    #[error(transparent)]
    Painleve(#[from] crate::painleve::PainleveError),
    /// Darboux transformations (u1)–(phiU2) ([`crate::darboux`]).
    #[error(transparent)]
    Darboux(#[from] crate::darboux::DarbouxError),
    /// The paper's explicit solutions ([`crate::exact`]).
    #[error(transparent)]
    Exact(#[from] crate::exact::ExactError),
    /// Special functions ([`crate::special`]).
    #[error(transparent)]
    Special(#[from] crate::special::SpecialError),
    /// A claim of the paper that could not be recomputed ([`crate::paper`]).
    #[error(transparent)]
    Paper(#[from] crate::paper::PaperError),
    /// The data of a picture of a problem ([`crate::pictures`]).
    #[error(transparent)]
    Picture(#[from] crate::pictures::PictureError),
    /// The KdV flows of section 8 ([`crate::kdv`]).
    #[error(transparent)]
    Kdv(#[from] crate::kdv::KdvError),
    /// The spectrum of a problem ([`crate::spectral::spectrum`]).
    #[error(transparent)]
    Spectrum(#[from] crate::spectral::spectrum::SpectrumError),
    /// A certified band structure ([`crate::spectral::bands`]).
    #[error(transparent)]
    Bands(#[from] crate::spectral::bands::BandError),
    /// The Hill matrix of a periodic potential ([`crate::spectral::hill`]).
    #[error(transparent)]
    Hill(#[from] crate::spectral::hill::HillError),
    /// Floquet multipliers and the monodromy ([`crate::spectral::floquet`]).
    #[error(transparent)]
    Floquet(#[from] crate::spectral::floquet::FloquetError),
    /// The algebraic route of Theorem 4 ([`crate::spectral::algebraic`]).
    #[error(transparent)]
    Algebraic(#[from] crate::spectral::algebraic::AlgebraicError),
    /// Discrete levels ([`crate::spectral::discrete`]).
    #[error(transparent)]
    Discrete(#[from] crate::spectral::discrete::DiscreteError),
    /// A tabulated potential ([`crate::spectral::potential`]).
    #[error(transparent)]
    Table(#[from] crate::spectral::potential::TableError),
    /// A potential that does not have its declared period ([`crate::spectral::potential`]).
    #[error(transparent)]
    Period(#[from] crate::spectral::potential::PeriodError),
    /// Potentials from a chain or top solution ([`crate::spectral::solution`]).
    #[error(transparent)]
    Solution(#[from] crate::spectral::solution::SolutionError),
}

/// `Result` with the library's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

//! Spectral theory of matrix Schrödinger operators `L = −D² + U(x)` with d×d potentials
//! (section "Spectral properties of the matrix Schrödinger operators", Theorem 3).
//!
//! - [`potential`]: the [`Potential`] trait and the paper's closed-form potentials.
//! - [`floquet`]: monodromy by Magnus 4/6, multipliers, the reduced Lyapunov polynomial.
//! - [`bands`]: band structure on a window: bands with multiplicities, edges, closed gaps.
//! - [`hill`]: periodic and antiperiodic eigenvalues by Hill's method (closed gaps).
//! - [`solution`]: potentials (ufb), (schbog) from solutions, with the period found by events.
//! - [`algebraic`]: the algebraic route of Theorem 3 for tops: multiplicities from the
//!   purely imaginary roots μ of (spectop), band edges from a discriminant and spec P.
//! - [`window`]: the monodromy on a λ-window from Chebyshev-interpolated block propagators
//!   (the fast path of band scans).
//! - [`discrete`]: discrete spectra of confining potentials by a Hermite–Galerkin method.

pub mod algebraic;
pub mod bands;
pub mod discrete;
pub mod floquet;
pub mod hill;
pub mod potential;
pub mod solution;
pub mod window;

pub use potential::Potential;

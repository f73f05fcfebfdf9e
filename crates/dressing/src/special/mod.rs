//! Special functions for the paper's explicit solutions (section "Explicit examples in
//! 2×2-matrix case").
//!
//! - [`jacobi`](mod@jacobi): Jacobi elliptic functions `sn`, `cn`, `dn`, `am` for real argument and any
//!   real parameter `m = k²`, and the complete integrals `K`, `E` — the angular velocity
//!   (omega) `ω = A dn(At − t₀, k)` of the 2-D top (Example 1; librations through
//!   `dn(z | m) = cn(√m z | 1/m)`, erratum E5) and the potential (e3:u) of Example 3.
//! - [`hermite`]: normalised Hermite functions `ψₙ`, the basis for Hermite–Galerkin
//!   eigenvalue computations of the oscillators (pot2), spectrum (disc).
//! - [`weber`]: the solutions of (phieq) `φ'' − 2iγxφ' − k²φ = 0` (Weber / parabolic
//!   cylinder functions), their limits at `|x| → ∞` (erratum E12) and the `r, w` invariant
//!   of erratum E11.
//!
//! - [`weierstrass`]: ℘ for real invariants through the Jacobi functions, and the solution of
//!   `y'² = f(y)` for a quartic f (the elliptic solutions of Theorem 3 with α = 0).
//!
//! Everything is `f64`/[`num_complex::Complex64`] in and out; a small double-double
//! arithmetic is used inside where double-precision intermediates would lose accuracy.

pub mod hermite;
pub mod jacobi;
pub mod weber;
pub mod weierstrass;

pub use hermite::{
    hermite_function, hermite_functions, hermite_functions_vec, hermite_functions_with_derivatives,
};
pub use jacobi::{am, cn, dn, ellip_e, ellip_k, jacobi, quarter_period, sn, Jacobi, JacobiParam};
pub use weber::{rw_quantities, PhiAsymptotics, PhiBasis, PhiEq, RwQuantities};
pub use weierstrass::{QuarticFlow, Weierstrass};

/// Why a special-function object could not be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SpecialError {
    /// The invariants of ℘ have a zero discriminant `g₂³ − 27g₃²` (the elliptic function
    /// degenerates to an elementary one, which [`weierstrass`] does not cover).
    #[error("the invariants g2 = {g2:?}, g3 = {g3:?} have zero discriminant g2^3 - 27 g3^2: the curve is degenerate")]
    Degenerate {
        /// g₂.
        g2: f64,
        /// g₃.
        g3: f64,
    },
    /// A parameter is NaN or infinite.
    #[error("parameter {name} = {value:?} must be finite")]
    NonFinite {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The solutions of (phieq) exceed the largest double (near `x`); they grow like
    /// `e^{πκ/2}`, `κ = k²/(2|γ|)`, before the oscillatory regime.
    #[error("(phieq) with k = {k:?}, gamma = {gamma:?}: the solutions overflow the double range near x = {x:?}")]
    Overflow {
        /// The `k` asked for.
        k: f64,
        /// The `γ` asked for.
        gamma: f64,
        /// Where the overflow was detected.
        x: f64,
    },
    /// (phieq) with `κ = k²/(2|γ|)` so large that the tabulation would need more than
    /// `limit` Taylor checkpoints.
    #[error("(phieq) with k = {k:?}, gamma = {gamma:?} needs ~{steps} Taylor checkpoints (limit {limit}); k²/(2|gamma|) is too large")]
    TooManySteps {
        /// The `k` asked for.
        k: f64,
        /// The `γ` asked for.
        gamma: f64,
        /// Estimated number of checkpoints.
        steps: usize,
        /// [`weber::MAX_CHECKPOINTS`].
        limit: usize,
    },
}

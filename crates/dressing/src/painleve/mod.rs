//! The 2×2 Painlevé reductions of the period-one dressing chain (fbtop) (section 5 of the
//! paper), and the continuation of its solutions past real poles through the complex x-plane.
//!
//! **Case (a)**, `C = diag(1+γ, 1−γ)`, γ ≠ 0, ±1. With `F = [[f1, f2], [f3, f4]]` and
//! `B = [[b1, b2], [b3, −b1]]` one has `f1 + f4 = 2(αx + c1)`, `f1 − f4 = 2c2`, and
//! `h = f2 f3`, `g2 = b2/f2`, `g3 = b3/f3` satisfy (sys1)
//!
//! ```text
//! g2' = −2X g2 − γ g2² + 2b1,  g3' = 2X g3 + γ g3² − 2b1,  b1' = (g2 − g3)h,  h' = γ(g2 − g3)h,
//! ```
//!
//! `X = αγx + γc1 + c2`, with first integrals `c3 = h − γ b1`, `c4 = b1² + g2 g3 h`. For α ≠ 0,
//! `y = (γ/α)^{1/2} g2`, `z = (αγ)^{−1/2} X` solve Painlevé IV
//! `y'' = y'²/(2y) + (3/2)y³ + 4zy² + 2(z² + c3/(αγ) − 1)y − 2c4/(α²y)`; for α = 0,
//! `(g2')² = P(g2)` with the quartic of [`CaseA::quadrature_poly`].
//!
//! **Case (b)**, `C = [[1, 1], [0, 1]]`: `f1 = X + g`, `f4 = X − g`, `f3 = c2`, `X = αx + c1`,
//! and (sys2) holds with the first integrals c3, c4, c5; `y = α^{1/3}(2c2)^{−2/3}c3^{−1/2} b3`,
//! `z = −(2αc2)^{−2/3}(2c2X + c4)` solve Painlevé XXXIV (Pain)
//! `y'' = (y'² − 1)/(2y) + 2(√c3/α)y² − zy`; for α = 0, `(b3')² = P(b3)` with the cubic of
//! [`CaseB::quadrature_poly`].
//!
//! All formulas of the paper's proof were checked (symbolically and along numerical solutions of
//! (fbtop)) and hold as printed, once the fractional powers are read with consistent branches:
//! in case (a) `(αγ)^{1/2} = α (γ/α)^{1/2}`, in case (b) `α^{1/3}(2c2)^{1/3} = κ` with
//! `κ³ = 2αc2` and `(2αc2)^{2/3} = κ²`. This module uses the principal branches of `(γ/α)^{1/2}`,
//! `κ = (2αc2)^{1/3}` and `√c3` and defines the other powers from them.
//!
//! [`theorem3`] goes both ways: any 2×2 C to the forms (a), (b) or the scalar case
//! ([`NormalForm`]), and the chain rebuilt from a Painlevé IV or XXXIV solution
//! ([`PivFlow`], [`P34Flow`], `CaseA::rebuild`, `CaseB::rebuild`).
//!
//! The trace of B drops out of (fbtop) (the identity commutes with C and F), so `b1` is taken
//! as `(B11 − B22)/2` and B need not be traceless.

pub mod theorem3;
pub use theorem3::{scalar_solution, traceless, NormalCase, NormalForm, P34Flow, PivFlow};

use crate::chain::{Chain, ChainError, ChainState};
use crate::linalg::CMat;
use crate::ode::{Control, DenseSolution, Dop853, Dop853Options, OdeError, OdeSystem};
use num_complex::Complex64;

type C64 = Complex64;

/// Errors of the Painlevé reductions and of the pole continuation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PainleveError {
    /// A matrix is not 2×2.
    #[error("{name} is {rows}×{cols}; the reductions of section 5 need 2×2 matrices")]
    NotTwoByTwo {
        /// Name of the matrix.
        name: &'static str,
        /// Its number of rows.
        rows: usize,
        /// Its number of columns.
        cols: usize,
    },
    /// A parameter or an entry is not finite.
    #[error("{0} is not finite")]
    NonFinite(&'static str),
    /// γ is 0 or ±1 (case (a) needs γ ≠ 0, ±1, else C is scalar or violates (nondeg)).
    #[error("gamma = {0} is not allowed in case (a): it must differ from 0, 1 and -1")]
    BadGamma(C64),
    /// The map to the Painlevé variables needs α ≠ 0.
    #[error("the Painlevé map needs alpha != 0 (for alpha = 0 use the quadrature)")]
    AlphaZero,
    /// The map needs α = 0 (the autonomous quadrature).
    #[error("the quadrature (g2')² = P(g2) / (b3')² = P(b3) holds only for alpha = 0")]
    AlphaNonZero,
    /// A quantity that the reduction divides by vanishes at this state.
    #[error("{0} vanishes at this state, so the reduced variables are not defined")]
    Degenerate(&'static str),
    /// Setting up the chain failed.
    #[error("{0}")]
    Chain(#[from] ChainError),
    /// The integration failed.
    #[error("{0}")]
    Ode(#[from] OdeError),
    /// The continuation arguments are invalid.
    #[error("invalid input: {0}")]
    InvalidInput(String),
    /// The dense output kept to sample the run would pass
    /// [`crate::limits::MAX_DENSE_BYTES`].
    #[error(
        "the continuation stopped at x = {x} after {steps} steps: their dense output would \
         take more than {limit_mib} MiB (a state this stiff needs a shorter interval)"
    )]
    DenseOutputLimit {
        /// Where the run stopped.
        x: f64,
        /// The steps kept.
        steps: usize,
        /// The limit in MiB.
        limit_mib: usize,
    },
    /// A detour around a pole failed for every radius tried.
    #[error("the detour around the pole near x = {pole} failed: {source}")]
    DetourFailed {
        /// The estimated pole.
        pole: f64,
        /// The last integration error on the detour.
        source: OdeError,
    },
}

fn check2(a: &CMat, name: &'static str) -> Result<(), PainleveError> {
    if a.nrows() != 2 || a.ncols() != 2 {
        return Err(PainleveError::NotTwoByTwo {
            name,
            rows: a.nrows(),
            cols: a.ncols(),
        });
    }
    if a.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
        Ok(())
    } else {
        Err(PainleveError::NonFinite(name))
    }
}

fn check_state(s: &ChainState) -> Result<(), PainleveError> {
    check2(&s.f, "F")?;
    check2(&s.b, "B")
}

fn finite(z: C64, name: &'static str) -> Result<C64, PainleveError> {
    if z.re.is_finite() && z.im.is_finite() {
        Ok(z)
    } else {
        Err(PainleveError::NonFinite(name))
    }
}

fn nonzero(z: C64, name: &'static str) -> Result<C64, PainleveError> {
    if z == C64::new(0.0, 0.0) {
        Err(PainleveError::Degenerate(name))
    } else {
        Ok(z)
    }
}

/// A point of a Painlevé transcendent: the independent variable z, y(z), dy/dz and d²y/dz².
///
/// `d2y` is computed from the chain's state through the reduced systems (sys1) or (sys2), i.e.
/// from the right-hand side of (fbtop); no numerical differentiation is involved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PainlevePoint {
    /// The independent variable z.
    pub z: C64,
    /// y(z).
    pub y: C64,
    /// dy/dz.
    pub dy: C64,
    /// d²y/dz².
    pub d2y: C64,
}

/// The right-hand side of Painlevé IV in the form of section 5:
/// `y'²/(2y) + (3/2)y³ + 4zy² + 2(z² + c3/(αγ) − 1)y − 2c4/(α²y)`.
pub fn piv_rhs(z: C64, y: C64, dy: C64, alpha: C64, gamma: C64, c3: C64, c4: C64) -> C64 {
    dy * dy / (2.0 * y)
        + 1.5 * y * y * y
        + 4.0 * z * y * y
        + 2.0 * (z * z + c3 / (alpha * gamma) - 1.0) * y
        - 2.0 * c4 / (alpha * alpha * y)
}

/// The right-hand side of Painlevé XXXIV (Pain): `(y'² − 1)/(2y) + 2(√c3/α)y² − zy`, with the
/// branch `sqrt_c3` of √c3 that was used in the map ([`CaseB::painleve_point`]).
pub fn p34_rhs(z: C64, y: C64, dy: C64, alpha: C64, sqrt_c3: C64) -> C64 {
    (dy * dy - 1.0) / (2.0 * y) + 2.0 * sqrt_c3 / alpha * y * y - z * y
}

/// The reduced variables of case (a) at one state: those of (sys1) and the constants c1, c2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sys1Vars {
    /// `g2 = b2/f2`.
    pub g2: C64,
    /// `g3 = b3/f3`.
    pub g3: C64,
    /// `b1 = (B11 − B22)/2`.
    pub b1: C64,
    /// `h = f2 f3`.
    pub h: C64,
    /// `X = αγx + γc1 + c2 = γ(f1 + f4)/2 + (f1 − f4)/2`.
    pub x_var: C64,
    /// `f2` (for the remaining quadrature `f2' = γ(2(αx + c1) + g2) f2`).
    pub f2: C64,
    /// `αx + c1 = (f1 + f4)/2`.
    pub ax_c1: C64,
    /// `c2 = (f1 − f4)/2`.
    pub c2: C64,
}

/// The first integrals of (sys1): `c3 = h − γ b1`, `c4 = b1² + g2 g3 h`, and `c2 = (f1 − f4)/2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseAIntegrals {
    /// `c2 = (f1 − f4)/2` (constant for every α).
    pub c2: C64,
    /// `c3 = h − γ b1`.
    pub c3: C64,
    /// `c4 = b1² + g2 g3 h`.
    pub c4: C64,
}

/// Case (a) of section 5: `C = diag(1+γ, 1−γ)`, with (sys1) and the map to Painlevé IV.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseA {
    gamma: C64,
    alpha: C64,
}

impl CaseA {
    /// Case (a) with the parameters γ (≠ 0, ±1) and α of (fbtop).
    pub fn new(gamma: C64, alpha: C64) -> Result<Self, PainleveError> {
        finite(gamma, "gamma")?;
        finite(alpha, "alpha")?;
        let one = C64::new(1.0, 0.0);
        if gamma == C64::new(0.0, 0.0) || gamma == one || gamma == -one {
            return Err(PainleveError::BadGamma(gamma));
        }
        Ok(CaseA { gamma, alpha })
    }

    /// γ.
    pub fn gamma(&self) -> C64 {
        self.gamma
    }

    /// α.
    pub fn alpha(&self) -> C64 {
        self.alpha
    }

    /// The matrix `C = diag(1+γ, 1−γ)`.
    pub fn c_matrix(&self) -> CMat {
        let mut c = CMat::zeros(2, 2);
        c[(0, 0)] = 1.0 + self.gamma;
        c[(1, 1)] = 1.0 - self.gamma;
        c
    }

    /// The chain (fbtop) with this C and α.
    pub fn chain(&self) -> Result<Chain, PainleveError> {
        Ok(Chain::new(self.c_matrix(), self.alpha)?)
    }

    /// The reduced variables of (sys1) at a state; needs `f2 f3 ≠ 0`.
    pub fn reduce(&self, s: &ChainState) -> Result<Sys1Vars, PainleveError> {
        check_state(s)?;
        let (f, b) = (&s.f, &s.b);
        let f2 = nonzero(f[(0, 1)], "f2")?;
        let f3 = nonzero(f[(1, 0)], "f3")?;
        let ax_c1 = (f[(0, 0)] + f[(1, 1)]) / 2.0;
        let c2 = (f[(0, 0)] - f[(1, 1)]) / 2.0;
        Ok(Sys1Vars {
            g2: b[(0, 1)] / f2,
            g3: b[(1, 0)] / f3,
            b1: (b[(0, 0)] - b[(1, 1)]) / 2.0,
            h: f2 * f3,
            x_var: self.gamma * ax_c1 + c2,
            f2,
            ax_c1,
            c2,
        })
    }

    /// The right-hand side `(g2', g3', b1', h')` of (sys1).
    pub fn sys1_rhs(&self, v: &Sys1Vars) -> [C64; 4] {
        let (g, x) = (self.gamma, v.x_var);
        let d = v.g2 - v.g3;
        [
            -2.0 * x * v.g2 - g * v.g2 * v.g2 + 2.0 * v.b1,
            2.0 * x * v.g3 + g * v.g3 * v.g3 - 2.0 * v.b1,
            d * v.h,
            g * d * v.h,
        ]
    }

    /// The first integrals c2, c3, c4 of (sys1) at a state.
    pub fn integrals(&self, s: &ChainState) -> Result<CaseAIntegrals, PainleveError> {
        let v = self.reduce(s)?;
        Ok(CaseAIntegrals {
            c2: v.c2,
            c3: v.h - self.gamma * v.b1,
            c4: v.b1 * v.b1 + v.g2 * v.g3 * v.h,
        })
    }

    /// The extra first integral `k = h(g2 + g3) + 2X b1` of (sys1) for α = 0 (for α ≠ 0,
    /// `k' = 2αγ b1`); it gives the linear coefficient of [`CaseA::quadrature_poly`].
    pub fn k_integral(&self, s: &ChainState) -> Result<C64, PainleveError> {
        let v = self.reduce(s)?;
        Ok(v.h * (v.g2 + v.g3) + 2.0 * v.x_var * v.b1)
    }

    /// The coefficients `[p0, p1, p2, p3, p4]` of the quartic P with `(g2')² = P(g2)` for
    /// α = 0: `P = γ²g⁴ + 4γX g³ + 4(X² + c3)g² − 4k g + 4c4` (X constant, k of
    /// [`CaseA::k_integral`]). Derived from `2g2g2'' − g2'² = 3γ²g2⁴ + 8γXg2³ + 4(X² + c3)g2²
    /// − 4c4` (no linear term, as the paper says).
    pub fn quadrature_poly(&self, s: &ChainState) -> Result<[C64; 5], PainleveError> {
        if self.alpha != C64::new(0.0, 0.0) {
            return Err(PainleveError::AlphaNonZero);
        }
        let v = self.reduce(s)?;
        let i = self.integrals(s)?;
        let k = self.k_integral(s)?;
        let (g, x) = (self.gamma, v.x_var);
        Ok([
            4.0 * i.c4,
            -4.0 * k,
            4.0 * (x * x + i.c3),
            4.0 * g * x,
            g * g,
        ])
    }

    /// The right-hand side of the second-order equation for g2 that (sys1) and the integrals
    /// c3, c4 give, for any α: `2g2g2'' − (g2')² = 3γ²g2⁴ + 8γX g2³ + 4(X² + c3 − αγ)g2²
    /// − 4c4`. Its coefficients are constant (the paper's `k4, k3, k2, k0`) only for α = 0,
    /// since X = αγx + γc1 + c2.
    pub fn g2_equation_rhs(&self, g2: C64, x_var: C64, c3: C64, c4: C64) -> C64 {
        let (g, a, x) = (self.gamma, self.alpha, x_var);
        let g2s = g2 * g2;
        3.0 * g * g * g2s * g2s + 8.0 * g * x * g2s * g2 + 4.0 * (x * x + c3 - a * g) * g2s
            - 4.0 * c4
    }

    /// `(g2, g2')` at a state, with g2' from (sys1).
    pub fn g2_and_derivative(&self, s: &ChainState) -> Result<(C64, C64), PainleveError> {
        let v = self.reduce(s)?;
        Ok((v.g2, self.sys1_rhs(&v)[0]))
    }

    /// The Painlevé IV point `(z, y, y', y'')` of a state: `y = (γ/α)^{1/2} g2`,
    /// `z = X/(α(γ/α)^{1/2})` (= `(αγ)^{−1/2}X` on the consistent branch), with
    /// `y' = g2'/α` and `y'' = g2''/(α²(γ/α)^{1/2})`, g2' and g2'' from (sys1). Needs α ≠ 0.
    pub fn painleve_point(&self, s: &ChainState) -> Result<PainlevePoint, PainleveError> {
        let a = nonzero(self.alpha, "alpha").map_err(|_| PainleveError::AlphaZero)?;
        let v = self.reduce(s)?;
        let g = self.gamma;
        let [dg2, _, db1, _] = self.sys1_rhs(&v);
        // X' = αγ.
        let d2g2 = -2.0 * a * g * v.g2 - 2.0 * v.x_var * dg2 - 2.0 * g * v.g2 * dg2 + 2.0 * db1;
        let sg = (g / a).sqrt();
        let r = a * sg; // (αγ)^{1/2} = dz/dx
        Ok(PainlevePoint {
            z: v.x_var / r,
            y: sg * v.g2,
            dy: dg2 / a,
            d2y: d2g2 / (a * r),
        })
    }

    /// The Painlevé IV residual `y'' − RHS` at a point, for the integrals c3, c4.
    pub fn piv_residual(&self, p: &PainlevePoint, c3: C64, c4: C64) -> C64 {
        p.d2y - piv_rhs(p.z, p.y, p.dy, self.alpha, self.gamma, c3, c4)
    }
}

/// The reduced variables of case (b), those of (sys2) and the constant c2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sys2Vars {
    /// `X = αx + c1 = (f1 + f4)/2`.
    pub x_var: C64,
    /// `g = (f1 − f4)/2`.
    pub g: C64,
    /// `f2`.
    pub f2: C64,
    /// `c2 = f3` (constant).
    pub c2: C64,
    /// `b1 = (B11 − B22)/2`.
    pub b1: C64,
    /// `b2 = B12`.
    pub b2: C64,
    /// `b3 = B21`.
    pub b3: C64,
}

/// The first integrals of (sys2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseBIntegrals {
    /// `c2 = f3`.
    pub c2: C64,
    /// `c3 = b2 b3 + b1²`.
    pub c3: C64,
    /// `c4 = 2c2 f2 − b3 + 2g²`.
    pub c4: C64,
    /// `c5 = c2X² + c2b2 + (X + f2)b3 + 2(b1 − α)g`.
    pub c5: C64,
}

/// Case (b) of section 5: `C = [[1, 1], [0, 1]]`, with (sys2) and the map to (Pain).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseB {
    alpha: C64,
}

impl CaseB {
    /// Case (b) with the parameter α of (fbtop).
    pub fn new(alpha: C64) -> Result<Self, PainleveError> {
        finite(alpha, "alpha")?;
        Ok(CaseB { alpha })
    }

    /// α.
    pub fn alpha(&self) -> C64 {
        self.alpha
    }

    /// The matrix `C = [[1, 1], [0, 1]]`.
    pub fn c_matrix(&self) -> CMat {
        let mut c = CMat::zeros(2, 2);
        c[(0, 0)] = C64::new(1.0, 0.0);
        c[(0, 1)] = C64::new(1.0, 0.0);
        c[(1, 1)] = C64::new(1.0, 0.0);
        c
    }

    /// The chain (fbtop) with this C and α.
    pub fn chain(&self) -> Result<Chain, PainleveError> {
        Ok(Chain::new(self.c_matrix(), self.alpha)?)
    }

    /// The variables of (sys2) at a state.
    pub fn reduce(&self, s: &ChainState) -> Result<Sys2Vars, PainleveError> {
        check_state(s)?;
        let (f, b) = (&s.f, &s.b);
        Ok(Sys2Vars {
            x_var: (f[(0, 0)] + f[(1, 1)]) / 2.0,
            g: (f[(0, 0)] - f[(1, 1)]) / 2.0,
            f2: f[(0, 1)],
            c2: f[(1, 0)],
            b1: (b[(0, 0)] - b[(1, 1)]) / 2.0,
            b2: b[(0, 1)],
            b3: b[(1, 0)],
        })
    }

    /// The right-hand side `(X', f2', g', b1', b2', b3')` of (sys2).
    pub fn sys2_rhs(&self, v: &Sys2Vars) -> [C64; 6] {
        [
            self.alpha,
            -2.0 * v.x_var * v.g - v.b1,
            v.c2 * v.x_var + v.b3 / 2.0,
            v.c2 * v.b2 - v.f2 * v.b3,
            2.0 * v.f2 * v.b1 - 2.0 * v.g * v.b2,
            2.0 * v.g * v.b3 - 2.0 * v.c2 * v.b1,
        ]
    }

    /// The first integrals c2, c3, c4, c5 of (sys2) at a state.
    pub fn integrals(&self, s: &ChainState) -> Result<CaseBIntegrals, PainleveError> {
        let v = self.reduce(s)?;
        let x = v.x_var;
        Ok(CaseBIntegrals {
            c2: v.c2,
            c3: v.b2 * v.b3 + v.b1 * v.b1,
            c4: 2.0 * v.c2 * v.f2 - v.b3 + 2.0 * v.g * v.g,
            c5: v.c2 * x * x + v.c2 * v.b2 + (x + v.f2) * v.b3 + 2.0 * (v.b1 - self.alpha) * v.g,
        })
    }

    /// The coefficients `[p0, p1, p2, p3]` of the cubic P with `(b3')² = P(b3)` for α = 0:
    /// `P = 2b3³ + 2(2c2X + c4)b3² − 4c2(c5 − c2X²) b3 + 4c2²c3` (X constant). Derived from
    /// `2b3b3'' − b3'² = 4b3³ + 2(2c2X + c4)b3² − 4c2²c3`; the linear coefficient, an
    /// integration constant there, is given by c5.
    pub fn quadrature_poly(&self, s: &ChainState) -> Result<[C64; 4], PainleveError> {
        if self.alpha != C64::new(0.0, 0.0) {
            return Err(PainleveError::AlphaNonZero);
        }
        let v = self.reduce(s)?;
        let i = self.integrals(s)?;
        let x = v.x_var;
        Ok([
            4.0 * i.c2 * i.c2 * i.c3,
            -4.0 * i.c2 * (i.c5 - i.c2 * x * x),
            2.0 * (2.0 * i.c2 * x + i.c4),
            C64::new(2.0, 0.0),
        ])
    }

    /// `(b3, b3')` at a state, with b3' from (sys2).
    pub fn b3_and_derivative(&self, s: &ChainState) -> Result<(C64, C64), PainleveError> {
        let v = self.reduce(s)?;
        Ok((v.b3, self.sys2_rhs(&v)[5]))
    }

    /// The (Pain) point `(z, y, y', y'')` of a state, and the branch of √c3 used.
    ///
    /// With `κ = (2αc2)^{1/3}` (principal) and `s = √c3` (principal): `y = α/(sκ²) · b3`
    /// (= `α^{1/3}(2c2)^{−2/3}c3^{−1/2} b3`), `z = −(2c2X + c4)/κ²`, `dz/dx = −2αc2/κ²`;
    /// b3' and b3'' come from (sys2). Needs α ≠ 0, c2 ≠ 0 and c3 ≠ 0.
    pub fn painleve_point(&self, s: &ChainState) -> Result<(PainlevePoint, C64), PainleveError> {
        let a = nonzero(self.alpha, "alpha").map_err(|_| PainleveError::AlphaZero)?;
        let v = self.reduce(s)?;
        let i = self.integrals(s)?;
        nonzero(v.c2, "c2 = f3")?;
        let sq = nonzero(i.c3, "c3")?.sqrt();
        let d = self.sys2_rhs(&v);
        let (dg, db1, db3) = (d[2], d[3], d[5]);
        let d2b3 = 2.0 * dg * v.b3 + 2.0 * v.g * db3 - 2.0 * v.c2 * db1;
        let kappa = (2.0 * a * v.c2).powf(1.0 / 3.0);
        let k2 = kappa * kappa;
        let amp = a / (sq * k2);
        let dz = -2.0 * a * v.c2 / k2;
        Ok((
            PainlevePoint {
                z: -(2.0 * v.c2 * v.x_var + i.c4) / k2,
                y: amp * v.b3,
                dy: amp * db3 / dz,
                d2y: amp * d2b3 / (dz * dz),
            },
            sq,
        ))
    }

    /// The (Pain) residual `y'' − RHS` at a point, with the branch `sqrt_c3` of the map.
    pub fn p34_residual(&self, p: &PainlevePoint, sqrt_c3: C64) -> C64 {
        p.d2y - p34_rhs(p.z, p.y, p.dy, self.alpha, sqrt_c3)
    }
}

// ---------------------------------------------------------------------------------------------
// Complex paths and poles.

/// Where an integration of (fbtop) on the real line stopped at a singularity, read off the
/// error ([`OdeError::BlowUp`], [`OdeError::StepSizeUnderflow`] or [`OdeError::NonFinite`]);
/// `None` for other errors.
pub fn pole_from_error(e: &OdeError) -> Option<f64> {
    match e {
        OdeError::BlowUp { x, .. } | OdeError::StepSizeUnderflow { x, .. } => Some(*x),
        OdeError::NonFinite { x } => Some(*x),
        _ => None,
    }
}

/// The chain (fbtop) along a path `x = x(t)` in the complex plane: since (fbtop) is analytic
/// and autonomous, `dS/dt = x'(t) · RHS(S)` with complex multiplication. The packed state is
/// that of [`ChainState::pack`]; `path(t)` returns `(x(t), x'(t))`.
pub struct PathChain<'a, P: Fn(f64) -> (C64, C64)> {
    chain: &'a mut Chain,
    path: P,
}

impl<'a, P: Fn(f64) -> (C64, C64)> PathChain<'a, P> {
    /// The chain along `path`.
    pub fn new(chain: &'a mut Chain, path: P) -> Self {
        PathChain { chain, path }
    }
}

impl<P: Fn(f64) -> (C64, C64)> OdeSystem for PathChain<'_, P> {
    fn dim(&self) -> usize {
        self.chain.dim_packed()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let (_, dx) = (self.path)(t);
        self.chain.rhs(t, y, dy);
        for k in (0..dy.len()).step_by(2) {
            let w = dx * C64::new(dy[k], dy[k + 1]);
            dy[k] = w.re;
            dy[k + 1] = w.im;
        }
    }
}

fn max_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

trait PackedDim {
    fn dim_packed(&self) -> usize;
}

impl PackedDim for Chain {
    fn dim_packed(&self) -> usize {
        OdeSystem::dim(self)
    }
}

/// Integrates (fbtop) from `state` at `x(t0)` along the semicircle in the upper half-plane
/// `x(t) = center − radius·e^{−it}`, t ∈ [0, π], from `center − radius` to `center + radius`
/// (through `center + i·radius`), and returns the state at `center + radius`.
pub fn semicircle_detour(
    chain: &mut Chain,
    state: &ChainState,
    center: f64,
    radius: f64,
    opts: Dop853Options,
) -> Result<ChainState, PainleveError> {
    detour(chain, state, center, radius, opts, 1.0)
}

/// As [`semicircle_detour`], through the lower half-plane (`x(t) = center − radius·e^{it}`).
pub fn semicircle_detour_lower(
    chain: &mut Chain,
    state: &ChainState,
    center: f64,
    radius: f64,
    opts: Dop853Options,
) -> Result<ChainState, PainleveError> {
    detour(chain, state, center, radius, opts, -1.0)
}

fn detour(
    chain: &mut Chain,
    state: &ChainState,
    center: f64,
    radius: f64,
    opts: Dop853Options,
    side: f64,
) -> Result<ChainState, PainleveError> {
    if !(radius.is_finite() && radius > 0.0 && center.is_finite()) {
        return Err(PainleveError::InvalidInput(format!(
            "the detour needs a finite center and a positive radius (center {center}, radius \
             {radius})"
        )));
    }
    chain.check_state(state)?;
    let d = Chain::dim(chain);
    let path = move |t: f64| {
        let e = C64::from_polar(1.0, -side * t);
        (center - radius * e, C64::new(0.0, side) * radius * e)
    };
    let mut sys = PathChain::new(chain, path);
    let out = Dop853::new(opts).solve(
        &mut sys,
        0.0,
        &state.pack(),
        std::f64::consts::PI,
        &mut [],
        |_| Control::Continue,
    )?;
    Ok(ChainState::unpack(d, &out.y))
}

/// Options of [`continue_past_poles`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuationOptions {
    /// Integrator options (on the real line their `blowup_norm` is replaced by the
    /// `detect_norm` criterion; the detours use them as they are). Their `max_steps` bounds
    /// the steps of the whole continuation on the real line, all stretches together.
    pub ode: Dop853Options,
    /// A run on the real line stops at a suspected pole when the state's max-norm exceeds
    /// this times `max(1, max-norm at the start of the real segment)`.
    pub detect_norm: f64,
    /// Radius of the semicircular detours (halved, up to 6 times, when a detour through both
    /// half-planes fails or when the previous real segment is too short).
    pub radius: f64,
    /// Stop with an error after this many poles.
    pub max_poles: usize,
    /// A stop counts as a pole only if `‖S‖∞/‖S'‖∞` (about the distance to a pole, up to its
    /// order) is below this; otherwise the state merely grew fast and the run goes on with
    /// the threshold `detect_norm` taken relative to the new starting norm.
    pub pole_distance: f64,
}

impl Default for ContinuationOptions {
    /// rtol 1e-13, atol 1e-14, detect_norm 1e6, radius 0.25, max_poles 1000,
    /// pole_distance 1e-2.
    fn default() -> Self {
        ContinuationOptions {
            ode: Dop853Options {
                rtol: 1e-13,
                atol: 1e-14,
                ..Dop853Options::default()
            },
            detect_norm: 1e6,
            radius: 0.25,
            max_poles: 1000,
            pole_distance: 1e-2,
        }
    }
}

/// One pole crossed by [`continue_past_poles`].
#[derive(Debug, Clone, PartialEq)]
pub struct PoleCrossing {
    /// Where the run on the real line stopped (from the integrator's error).
    pub x_stop: f64,
    /// The detour's center: the pole estimate `x_stop` (the pole lies within about
    /// `|residue|/detect_norm` of it).
    pub center: f64,
    /// `‖S‖∞/‖S'‖∞` at the stop: the distance to a pole of order m is about m times this.
    pub distance_estimate: f64,
    /// The pole's position, from the growth of `|S|` on the real line before the stop: with
    /// `|S|² ≈ c (p − x)^{−2m}` the logarithmic derivative is `g = 2m/(p − x)`, and `g` at two
    /// points gives m and p (see [`pole_from_growth`]).
    pub pole: f64,
    /// The order m of the pole from the same fit (close to an integer for a genuine pole).
    pub order: f64,
    /// The detour's radius.
    pub radius: f64,
    /// Whether the detour went through the upper half-plane (else the lower one, tried when
    /// the upper one meets another singularity).
    pub upper: bool,
    /// The state at `center − radius`.
    pub before: ChainState,
    /// The state at `center + radius`, after the detour.
    pub after: ChainState,
}

/// The result of [`continue_past_poles`].
#[derive(Debug, Clone, PartialEq)]
pub struct Continuation {
    /// Where the run ended: `x_end`, or `p + ρ` when the last detour overshot `x_end`.
    pub x: f64,
    /// The state at [`Continuation::x`].
    pub end: ChainState,
    /// The poles crossed, in order.
    pub poles: Vec<PoleCrossing>,
    /// The real stretches integrated, as dense solutions (between the detours).
    pub segments: Vec<DenseSolution>,
    /// Why the run stopped before `x_end`, if it did ([`continue_past_poles_partial`]);
    /// everything above is what was computed until then.
    pub stop: Option<PainleveError>,
}

/// Position and order of a pole of an (fbtop) solution just beyond `x2` (the end of the real
/// stretch `dense`), from the logarithmic derivative `g(x) = (|S|²)'/|S|² = 2 S·S'/|S|²` at
/// `x1 = x2 − dist/2` and `x2`: for `|S|² ≈ c (p − x)^{−2m}`, `p − x = 2m/g`, so `m = (x2 − x1)/(2(1/g1 − 1/g2))` and
/// `p = x2 + 2m/g2`. Returns `(x2 + dist, 1)` (a simple pole at the distance estimate) when
/// the fit is not usable.
pub fn pole_from_growth(
    chain: &mut Chain,
    dense: &DenseSolution,
    x2: f64,
    dist: f64,
) -> (f64, f64) {
    let n = chain.dim_packed();
    let (a, _) = dense.x_range();
    let x1 = (x2 - 0.5 * dist).max(a);
    let mut y = vec![0.0; n];
    let mut dy = vec![0.0; n];
    let mut g = |x: f64| -> Option<f64> {
        dense.eval(x, &mut y)?;
        chain.rhs(x, &y, &mut dy);
        let nn: f64 = y.iter().map(|v| v * v).sum();
        let sd: f64 = y.iter().zip(&dy).map(|(u, v)| u * v).sum();
        let g = 2.0 * sd / nn;
        (g.is_finite() && g > 0.0).then_some(g)
    };
    let fallback = (x2 + dist, 1.0);
    let (Some(g1), Some(g2)) = (g(x1), g(x2)) else {
        return fallback;
    };
    let m = (x2 - x1) / (2.0 * (1.0 / g1 - 1.0 / g2));
    let p = x2 + 2.0 * m / g2;
    if m.is_finite() && m > 0.0 && p.is_finite() && p >= x2 {
        (p, m)
    } else {
        fallback
    }
}

/// Integrates (fbtop) from `x0` to `x_end > x0` along the real line, continuing past real
/// poles: each time the run stops at a singularity ([`pole_from_error`]), the state at
/// `p − ρ` is read off the dense output, carried around the pole along a semicircle in the upper
/// half-plane ([`semicircle_detour`]) to `p + ρ`, and the real run resumes there. The solution
/// obtained is the analytic continuation along that path (for meromorphic solutions, such as
/// the Painlevé ones, it does not depend on the side of the detour).
pub fn continue_past_poles(
    chain: &mut Chain,
    state: &ChainState,
    x0: f64,
    x_end: f64,
    opts: &ContinuationOptions,
) -> Result<Continuation, PainleveError> {
    let mut c = continue_past_poles_partial(chain, state, x0, x_end, opts)?;
    match c.stop.take() {
        Some(e) => Err(e),
        None => Ok(c),
    }
}

/// [`continue_past_poles`] for (fbtop), keeping what was computed when the run fails on the way (a
/// detour that fails on both sides, too many poles, an integrator error that is not a
/// pole): the result then has [`Continuation::stop`] set, with the poles crossed and the
/// real stretches integrated until then. Invalid input is still an error.
pub fn continue_past_poles_partial(
    chain: &mut Chain,
    state: &ChainState,
    x0: f64,
    x_end: f64,
    opts: &ContinuationOptions,
) -> Result<Continuation, PainleveError> {
    if !(x0.is_finite() && x_end.is_finite() && x_end > x0) {
        return Err(PainleveError::InvalidInput(format!(
            "need finite x0 < x_end (got {x0}, {x_end})"
        )));
    }
    if !(opts.radius.is_finite() && opts.radius > 0.0 && opts.detect_norm > 0.0) {
        return Err(PainleveError::InvalidInput(
            "radius and detect_norm must be positive".to_string(),
        ));
    }
    chain.check_state(state)?;
    let d = Chain::dim(chain);
    let mut ode = opts.ode;
    let mut x = x0;
    let mut s = state.clone();
    let mut poles = Vec::new();
    let mut segments = Vec::new();
    let mut restarts = 0usize;
    let n = chain.dim_packed();
    // The dense output of the current real stretch (since the last detour); a restart after
    // mere growth continues it.
    let mut dense = DenseSolution::new();
    let mut stretch_start = x0;
    // a failure on the way: return what was computed, with the reason
    macro_rules! stop {
        ($e:expr) => {{
            let e = $e;
            let (mut end_x, mut end) = (x, s.clone());
            if dense.n_steps() > 0 {
                let (_, b) = dense.x_range();
                let mut y = vec![0.0; n];
                if dense.eval(b, &mut y).is_some() {
                    end_x = b;
                    end = ChainState::unpack(d, &y);
                }
                segments.push(std::mem::take(&mut dense));
            }
            return Ok(Continuation {
                x: end_x,
                end,
                poles,
                segments,
                stop: Some(e),
            });
        }};
    }
    // the step budget of the whole continuation, and the memory of the dense output kept
    let budget = opts.ode.max_steps;
    let mut used = 0usize;
    let bytes_per_step = 8 * (8 * n + 3);
    let max_kept = (crate::limits::MAX_DENSE_BYTES / bytes_per_step).max(1);
    let mut kept = 0usize;
    loop {
        if used >= budget {
            stop!(PainleveError::Ode(OdeError::TooManySteps {
                x,
                max_steps: budget,
            }))
        }
        let y0 = s.pack();
        ode.blowup_norm = opts.detect_norm * max_norm(&y0).max(1.0);
        ode.max_steps = budget - used;
        let mut full = false;
        let res = Dop853::new(ode).solve(chain, x, &y0, x_end, &mut [], |st| {
            used += 1;
            kept += 1;
            if kept > max_kept {
                full = true;
                return Control::Stop;
            }
            dense.push(st);
            Control::Continue
        });
        if full {
            let at = if dense.n_steps() > 0 {
                dense.x_range().1
            } else {
                x
            };
            stop!(PainleveError::DenseOutputLimit {
                x: at,
                steps: kept - 1,
                limit_mib: crate::limits::MAX_DENSE_BYTES >> 20,
            })
        }
        let res = res.map_err(|e| match e {
            // the budget is that of the whole continuation
            OdeError::TooManySteps { x, .. } => OdeError::TooManySteps {
                x,
                max_steps: budget,
            },
            e => e,
        });
        let err = match res {
            Ok(out) => {
                segments.push(std::mem::take(&mut dense));
                return Ok(Continuation {
                    x: out.x,
                    end: ChainState::unpack(d, &out.y),
                    poles,
                    segments,
                    stop: None,
                });
            }
            Err(e) => e,
        };
        let Some(p) = pole_from_error(&err) else {
            stop!(PainleveError::Ode(err))
        };
        if dense.n_steps() == 0 {
            stop!(PainleveError::Ode(err))
        }
        let (_, seg_end) = dense.x_range();
        // Is it a pole? The distance to a pole of order m is about m‖S‖/‖S'‖; mere fast
        // growth (as of f2 in case (a)) has ‖S‖/‖S'‖ of order one: then go on from there.
        let mut y_end = vec![0.0; n];
        let mut dy_end = vec![0.0; n];
        dense.eval(seg_end, &mut y_end);
        chain.rhs(seg_end, &y_end, &mut dy_end);
        let dist = max_norm(&y_end) / max_norm(&dy_end);
        let (pole_est, order_est) = pole_from_growth(chain, &dense, seg_end, dist);
        if matches!(err, OdeError::BlowUp { .. }) && dist > opts.pole_distance {
            restarts += 1;
            if restarts > 1000 {
                stop!(PainleveError::Ode(err))
            }
            x = seg_end;
            s = ChainState::unpack(d, &y_end);
            continue;
        }
        if poles.len() >= opts.max_poles {
            stop!(PainleveError::InvalidInput(format!(
                "more than {} poles before x_end",
                opts.max_poles
            )))
        }
        let mut rho = opts.radius;
        let mut last = err.clone();
        let mut done = None;
        for _ in 0..7 {
            if p - rho > stretch_start && p - rho < seg_end {
                let mut y = vec![0.0; chain.dim_packed()];
                if dense.eval(p - rho, &mut y).is_some() {
                    let before = ChainState::unpack(d, &y);
                    for side in [1.0, -1.0] {
                        match detour(chain, &before, p, rho, opts.ode, side) {
                            Ok(after) => {
                                done = Some((rho, side, before.clone(), after));
                                break;
                            }
                            Err(PainleveError::Ode(e)) => last = e,
                            Err(e) => stop!(e),
                        }
                    }
                    if done.is_some() {
                        break;
                    }
                }
            }
            rho /= 2.0;
        }
        let Some((rho, side, before, after)) = done else {
            stop!(PainleveError::DetourFailed {
                pole: p,
                source: last,
            })
        };
        segments.push(std::mem::take(&mut dense));
        x = p + rho;
        stretch_start = x;
        s = after.clone();
        poles.push(PoleCrossing {
            x_stop: p,
            center: p,
            distance_estimate: dist,
            pole: pole_est,
            order: order_est,
            radius: rho,
            upper: side > 0.0,
            before,
            after,
        });
        if x >= x_end {
            return Ok(Continuation {
                x,
                end: s,
                poles,
                segments,
                stop: None,
            });
        }
    }
}

//! The scalar case `C = cI` (c ≠ 0) of the 2×2 theorem ("Solutions of 1-periodic dressing
//! chain in 2×2 matrix case").
//!
//! With `C = cI`, (fbtop) reads `2cF' = 2αcI`, so `F' = αI`, `F = αxI + F₀`; then
//! `B' = [B, F] = [B, F₀]` gives `B(x) = e^{−F₀x} B₀ e^{F₀x}`, and the potential is
//! `U = F² − F' + B = (αx + F₀)² − αI + e^{−F₀x}B₀e^{F₀x}` (erratum E3 for the sign of F').
//!
//! **Reducibility.** If `F₀ = diag(f₁, f₂)` and `B₀ = diag(β₁, β₂)` (the case `[F₀, B₀] = 0`
//! after a constant conjugation, which (fbtop) allows for `C = cI`), B is constant and
//! `U = diag(α²(x − a₁)² + b₁, α²(x − a₂)² + b₂)` with
//! `a_i = −f_i/α`, `b_i = β_i − α`, as printed. For `[F₀, B₀] ≠ 0` the potential is not
//! diagonal (nor simultaneously diagonalisable in x), but still isospectral to such a one:
//! conjugating by `e^{F₀x}` turns `L = ĀA + B` (factorization) into `a⁺a + 2F₀a + B₀` with the
//! scalar oscillator `a = D + αx`, which is triangular on the Hermite levels; the levels are
//! `β + 2nα`, β an eigenvalue of B₀, and `ψ₀ = e^{−αx²/2}e^{−F₀x}v`, `B₀v = βv`, solves
//! `Lψ₀ = βψ₀` exactly ([`ScalarCase::ground_state`]).

use super::{param, ExactError, NamedProblem, NamedSystem, Param};
use crate::chain::{Chain, ChainState};
use crate::linalg::CMat;
use crate::spectral::Potential;
use num_complex::Complex64;
use std::collections::BTreeMap;
use std::sync::Arc;

type C64 = Complex64;

fn c(re: f64) -> C64 {
    C64::new(re, 0.0)
}

fn finite(name: &'static str, v: f64) -> Result<f64, ExactError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ExactError::Parameter {
            name,
            value: v,
            reason: "must be finite".to_string(),
        })
    }
}

/// The closed-form solution of (fbtop) with `C = cI`: `F = αxI + F₀`,
/// `B = e^{−F₀x}B₀e^{F₀x}` (2×2 theorem, scalar case).
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarCase {
    c: f64,
    alpha: f64,
    f0: CMat,
    b0: CMat,
}

impl ScalarCase {
    /// The solution with `F(0) = F₀`, `B(0) = B₀` for `C = cI`, c ≠ 0, real α; F₀ and B₀ square
    /// of one size with finite entries.
    pub fn new(c: f64, alpha: f64, f0: CMat, b0: CMat) -> Result<Self, ExactError> {
        finite("c", c)?;
        finite("alpha", alpha)?;
        if c == 0.0 {
            return Err(ExactError::Parameter {
                name: "c",
                value: c,
                reason: "C = cI needs c ≠ 0 (nondeg)".to_string(),
            });
        }
        let d = f0.nrows();
        if d == 0 || f0.ncols() != d || b0.nrows() != d || b0.ncols() != d {
            return Err(ExactError::Other(format!(
                "F₀ is {}×{} and B₀ is {}×{}: both must be d×d, d ≥ 1",
                f0.nrows(),
                f0.ncols(),
                b0.nrows(),
                b0.ncols()
            )));
        }
        if f0
            .iter()
            .chain(b0.iter())
            .any(|z| !(z.re.is_finite() && z.im.is_finite()))
        {
            return Err(ExactError::Other(
                "F₀ or B₀ has a non-finite entry".to_string(),
            ));
        }
        Ok(ScalarCase { c, alpha, f0, b0 })
    }

    /// The dimension d.
    pub fn dim(&self) -> usize {
        self.f0.nrows()
    }

    /// `C = cI`.
    pub fn c(&self) -> CMat {
        CMat::identity(self.dim(), self.dim()) * c(self.c)
    }

    /// α of (fbtop).
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// The chain (fbtop) with `C = cI` and this α.
    pub fn chain(&self) -> Result<Chain, ExactError> {
        Chain::new(self.c(), c(self.alpha)).map_err(|e| ExactError::Other(e.to_string()))
    }

    /// The state at x: `F = αxI + F₀`, `B = e^{−F₀x}B₀e^{F₀x}`.
    pub fn state(&self, x: f64) -> ChainState {
        let d = self.dim();
        let f = CMat::identity(d, d) * c(self.alpha * x) + &self.f0;
        let e_plus = (&self.f0 * c(x)).exp();
        let e_minus = (&self.f0 * c(-x)).exp();
        let b = e_minus * &self.b0 * e_plus;
        ChainState { f, b }
    }

    /// The potential `U = F² − F' + B = (αx + F₀)² − αI + B(x)` at x ((ufb), (Nov2) with
    /// erratum E3).
    pub fn potential(&self, x: f64) -> CMat {
        let s = self.state(x);
        let d = self.dim();
        &s.f * &s.f - CMat::identity(d, d) * c(self.alpha) + s.b
    }

    /// `ψ₀(x) = e^{−αx²/2} e^{−F₀x} v` and its exact derivatives `[ψ₀, ψ₀', ψ₀'']`
    /// (`ψ₀' = −(αx + F₀)ψ₀`); for `B₀v = βv`, `−ψ₀'' + Uψ₀ = βψ₀` (`Aψ₀ = 0` with
    /// `A = D + F`, factorization). Errors if v has the wrong length.
    pub fn ground_state(&self, x: f64, v: &[C64]) -> Result<[Vec<C64>; 3], ExactError> {
        let d = self.dim();
        if v.len() != d {
            return Err(ExactError::Other(format!(
                "v has length {}, expected {d}",
                v.len()
            )));
        }
        let vv = nalgebra::DVector::from_column_slice(v);
        let p = (&self.f0 * c(-x)).exp() * vv * c((-0.5 * self.alpha * x * x).exp());
        let f = CMat::identity(d, d) * c(self.alpha * x) + &self.f0;
        let p1 = -(&f * &p);
        let p2 = -(&p * c(self.alpha)) - &f * &p1;
        Ok([
            p.iter().copied().collect(),
            p1.iter().copied().collect(),
            p2.iter().copied().collect(),
        ])
    }

    /// The reducible form: if F₀ and B₀ are diagonal (2×2) and α ≠ 0, the oscillator
    /// `diag(α²(x − a_i)² + b_i)` with `a_i = −f_i/α`, `b_i = β_i − α` (requires real
    /// `f_i`, `β_i`). Errors otherwise (for `[F₀, B₀] ≠ 0` U is not diagonalisable by a
    /// constant matrix; see the module documentation).
    pub fn oscillator(&self) -> Result<ScalarOscillator, ExactError> {
        if self.dim() != 2 {
            return Err(ExactError::Other(
                "the reduction is for 2×2 matrices".to_string(),
            ));
        }
        let tiny = 1e-14 * (1.0 + self.f0.norm() + self.b0.norm());
        let off = [
            self.f0[(0, 1)],
            self.f0[(1, 0)],
            self.b0[(0, 1)],
            self.b0[(1, 0)],
        ];
        if off.iter().any(|z| z.norm() > tiny) {
            return Err(ExactError::Other(
                "F₀ and B₀ must be diagonal for the reducible form (conjugate them first)"
                    .to_string(),
            ));
        }
        let dg = [
            self.f0[(0, 0)],
            self.f0[(1, 1)],
            self.b0[(0, 0)],
            self.b0[(1, 1)],
        ];
        if dg.iter().any(|z| z.im.abs() > tiny) {
            return Err(ExactError::Other(
                "the diagonal entries of F₀, B₀ must be real".to_string(),
            ));
        }
        let a = [-dg[0].re / self.alpha, -dg[1].re / self.alpha];
        let b = [dg[2].re - self.alpha, dg[3].re - self.alpha];
        ScalarOscillator::new(self.alpha, a, b)
    }
}

/// The reducible potential of the scalar case,
/// `U = diag(α²(x − a₁)² + b₁, α²(x − a₂)² + b₂)` (2×2 theorem, C = cI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScalarOscillator {
    /// α ≠ 0.
    pub alpha: f64,
    /// The centres a₁, a₂.
    pub a: [f64; 2],
    /// The shifts b₁, b₂.
    pub b: [f64; 2],
}

impl ScalarOscillator {
    /// The diagonal oscillator; α ≠ 0 and all entries finite.
    pub fn new(alpha: f64, a: [f64; 2], b: [f64; 2]) -> Result<Self, ExactError> {
        finite("alpha", alpha)?;
        if alpha == 0.0 {
            return Err(ExactError::Parameter {
                name: "alpha",
                value: alpha,
                reason: "the oscillator needs α ≠ 0".to_string(),
            });
        }
        for (n, v) in [("a1", a[0]), ("a2", a[1]), ("b1", b[0]), ("b2", b[1])] {
            finite(n, v)?;
        }
        Ok(ScalarOscillator { alpha, a, b })
    }

    /// A chain state giving this potential: `C = cI`, `F₀ = diag(−αa₁, −αa₂)`,
    /// `B₀ = diag(b₁ + α, b₂ + α)`.
    pub fn scalar_case(&self, c_: f64) -> Result<ScalarCase, ExactError> {
        let al = self.alpha;
        let f0 = CMat::from_row_slice(
            2,
            2,
            &[c(-al * self.a[0]), c(0.0), c(0.0), c(-al * self.a[1])],
        );
        let b0 = CMat::from_row_slice(
            2,
            2,
            &[c(self.b[0] + al), c(0.0), c(0.0), c(self.b[1] + al)],
        );
        ScalarCase::new(c_, al, f0, b0)
    }

    /// The eigenvalues `b_i + |α|(2n + 1)`, n = 0, 1, … of each diagonal oscillator, sorted,
    /// the first `count`.
    pub fn levels(&self, count: usize) -> Vec<f64> {
        let w = self.alpha.abs();
        let mut v: Vec<f64> = (0..count)
            .flat_map(|n| self.b.map(|b| b + w * (2 * n + 1) as f64))
            .collect();
        v.sort_by(|x, y| x.total_cmp(y));
        v.truncate(count);
        v
    }
}

impl Potential for ScalarOscillator {
    fn dim(&self) -> usize {
        2
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        let a2 = self.alpha * self.alpha;
        out.fill(c(0.0));
        for i in 0..2 {
            out[(i, i)] = c(a2 * (x - self.a[i]).powi(2) + self.b[i]);
        }
    }
    fn period(&self) -> Option<f64> {
        None
    }
    fn is_real(&self) -> bool {
        true
    }
    fn is_symmetric(&self) -> bool {
        true
    }
}

const CHAIN_PARAMS: &[Param] = &[
    Param {
        name: "c",
        default: 1.0,
        doc: "C = cI, c ≠ 0",
    },
    Param {
        name: "alpha",
        default: 1.0,
        doc: "α of (fbtop), F' = αI",
    },
    Param {
        name: "f1",
        default: 0.5,
        doc: "F₀[0][0]",
    },
    Param {
        name: "f2",
        default: -0.3,
        doc: "F₀[1][1]",
    },
    Param {
        name: "f12",
        default: 0.0,
        doc: "F₀[0][1]",
    },
    Param {
        name: "f21",
        default: 0.0,
        doc: "F₀[1][0]",
    },
    Param {
        name: "beta1",
        default: 1.0,
        doc: "B₀[0][0]",
    },
    Param {
        name: "beta2",
        default: 2.0,
        doc: "B₀[1][1]",
    },
    Param {
        name: "b12",
        default: 0.0,
        doc: "B₀[0][1]",
    },
    Param {
        name: "b21",
        default: 0.0,
        doc: "B₀[1][0]",
    },
];

const POT_PARAMS: &[Param] = &[
    Param {
        name: "alpha",
        default: 1.0,
        doc: "α ≠ 0",
    },
    Param {
        name: "a1",
        default: -0.5,
        doc: "centre a₁",
    },
    Param {
        name: "a2",
        default: 0.3,
        doc: "centre a₂",
    },
    Param {
        name: "b1",
        default: 0.0,
        doc: "shift b₁",
    },
    Param {
        name: "b2",
        default: 1.0,
        doc: "shift b₂",
    },
];

fn build_chain(given: &BTreeMap<String, f64>) -> Result<NamedSystem, ExactError> {
    let p = |n: &str| param(given, CHAIN_PARAMS, n);
    let f0 = CMat::from_row_slice(2, 2, &[c(p("f1")), c(p("f12")), c(p("f21")), c(p("f2"))]);
    let b0 = CMat::from_row_slice(
        2,
        2,
        &[c(p("beta1")), c(p("b12")), c(p("b21")), c(p("beta2"))],
    );
    let alpha = p("alpha");
    if alpha == 0.0 {
        return Err(ExactError::Parameter {
            name: "alpha",
            value: alpha,
            reason: "the scalar oscillator needs α ≠ 0".to_string(),
        });
    }
    let s = ScalarCase::new(p("c"), alpha, f0, b0)?;
    Ok(NamedSystem::Chain(s.chain()?, s.state(0.0)))
}

fn build_pot(given: &BTreeMap<String, f64>) -> Result<NamedSystem, ExactError> {
    let p = |n: &str| param(given, POT_PARAMS, n);
    let o = ScalarOscillator::new(p("alpha"), [p("a1"), p("a2")], [p("b1"), p("b2")])?;
    Ok(NamedSystem::Potential(Arc::new(o)))
}

/// The named problems of the scalar case: `"scalar-oscillator"` (the chain (fbtop) with
/// C = cI, α ≠ 0, state F₀, B₀ at x = 0) and `"scalar-oscillator-potential"` (the reducible
/// potential `diag(α²(x − a_i)² + b_i)`).
pub fn problems() -> Vec<NamedProblem> {
    vec![
        NamedProblem {
            name: "scalar-oscillator",
            label: "(fbtop)",
            summary: "2×2 theorem, C = cI: F = αxI + F₀, B = e^{−F₀x}B₀e^{F₀x}",
            params: CHAIN_PARAMS,
            build: build_chain,
        },
        NamedProblem {
            name: "scalar-oscillator-potential",
            label: "(fbtop)",
            summary: "2×2 theorem, C = cI: U = diag(α²(x − a_i)² + b_i), two oscillators",
            params: POT_PARAMS,
            build: build_pot,
        },
    ]
}

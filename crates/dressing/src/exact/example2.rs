//! Example 2 of the paper: the self-adjoint reduction (symf) with `B = 0` and `C` the rotation
//! by ω₀ (sym2). The chain (fbtop) becomes (sys3) for `F = [[f, g], [g, h]]`, solved in
//! elementary functions.
//!
//! Notation: `R(χ) = [[cos χ, sin χ], [sin χ, −cos χ]]` (a reflection), `Ω = [[0, −1], [1, 0]]`,
//! `C = cos ω₀ I + sin ω₀ Ω`, `ϰ = tan ω₀`. The identities behind every closed form here are
//! `ΩR(χ) + R(χ)Ω = 0`, `[Ω, R(χ)] = 2R'(χ)`, `R'(χ) = R(χ + π/2)` and
//! `cos ω₀ R(χ) − sin ω₀ R'(χ) = R(χ − ω₀)`.
//!
//! - Case α = 0 ([`PseudoMathieuChain`]): `F = k₁I + k₂R(χ₁)`, `χ₁ = 2ϰk₁x + ω₁`, and (e1:u)
//!   `U = F² − F' = k²I + 2βR(χ)`, `χ = 2γx + δ`. The family (A) `U = A R(2x)`:
//!   (chareq) [`chareq`], its eigenvector [`eigenvector`] (with the fix of erratum E16 at
//!   `ρ = 0`), the Bloch solutions [`bloch_solution`], the bands [`bands`], their edges
//!   [`edges`] and the closed gaps [`closed_gaps`]; the remark's change of variables
//!   [`PseudoMathieuChain::remark_map`], [`PseudoMathieuChain::chain_curve`].
//! - Case α ≠ 0 ([`OscillatorChain`]): `F = αxI + kR(χ₁)`, `χ₁ = γx² + ω₁`, `γ = α tan ω₀`,
//!   (pot2); the ground states (`Aψ = 0`) from (phieq) ([`GroundStates`]), the raising
//!   operator `ĀC` (erratum E8), the levels (disc) [`disc_levels`]; the data of the figure of
//!   (phieq) solutions [`phieq_figure`].
//! - [`problems`]: the named problems "pseudo-mathieu", "pseudo-mathieu-chain",
//!   "exotic-oscillator", "oscillator-chain".

use super::{param, ExactError, NamedProblem, NamedSystem, Param};
use crate::chain::{Chain, ChainState};
use crate::linalg::CMat;
use crate::special::weber::PhiEq;
use crate::spectral::bands::{Band, ClosedGap, EdgeKind};
use crate::spectral::potential::{ExoticOscillator, PseudoMathieu};
use nalgebra::{Matrix2, Vector2};
use num_complex::Complex64;
use std::collections::BTreeMap;
use std::sync::Arc;

// ---------------------------------------------------------------------------------------------
// Small matrices
// ---------------------------------------------------------------------------------------------

/// The reflection `R(χ) = [[cos χ, sin χ], [sin χ, −cos χ]]` of (sym2) and (e1:u).
pub fn reflection(chi: f64) -> Matrix2<f64> {
    let (s, c) = chi.sin_cos();
    Matrix2::new(c, s, s, -c)
}

/// The rotation `C = [[cos ω₀, −sin ω₀], [sin ω₀, cos ω₀]]` of (sym2).
pub fn rotation(omega0: f64) -> Matrix2<f64> {
    let (s, c) = omega0.sin_cos();
    Matrix2::new(c, -s, s, c)
}

/// `Ω = [[0, −1], [1, 0]]` of (mat).
pub fn omega_matrix() -> Matrix2<f64> {
    Matrix2::new(0.0, -1.0, 1.0, 0.0)
}

/// A real 2×2 matrix as a complex [`CMat`] (the type of [`Chain`] states).
pub fn to_cmat(m: &Matrix2<f64>) -> CMat {
    CMat::from_fn(2, 2, |i, j| Complex64::new(m[(i, j)], 0.0))
}

fn check_finite(name: &'static str, value: f64) -> Result<(), ExactError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ExactError::Parameter {
            name,
            value,
            reason: "must be a finite number".to_string(),
        })
    }
}

/// ω₀ with cos ω₀ ≠ 0: (nondeg) for the rotation C (its eigenvalues e^{±iω₀} sum to 2cos ω₀)
/// and ϰ = tan ω₀ finite.
fn check_omega0(omega0: f64) -> Result<(), ExactError> {
    check_finite("omega0", omega0)?;
    if omega0.cos().abs() < 1e-12 {
        return Err(ExactError::Parameter {
            name: "omega0",
            value: omega0,
            reason: "cos ω₀ = 0: C violates (nondeg) and ϰ = tan ω₀ is infinite".to_string(),
        });
    }
    Ok(())
}

fn chain_error(e: crate::chain::ChainError) -> ExactError {
    ExactError::Other(format!("setting up (fbtop): {e}"))
}

// ---------------------------------------------------------------------------------------------
// Case α = 0: the chain (sys3) and the potential (e1:u)
// ---------------------------------------------------------------------------------------------

/// The α = 0 solution of (sys3) (C = rotation by ω₀ (sym2), B = 0):
/// `F = k₁I + k₂R(χ₁)`, `χ₁ = 2ϰk₁x + ω₁`, `ϰ = tan ω₀`, and its potential (e1:u)
/// `U = F² − F' = k²I + 2βR(χ)`, `χ = 2γx + δ`, `k² = k₁² + k₂²`, `β = k₁k₂/cos ω₀`,
/// `γ = ϰk₁`, `δ = ω₁ − ω₀`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PseudoMathieuChain {
    /// k₁ (so that f + h = 2k₁, the first integral I₁ of (sys3)).
    pub k1: f64,
    /// k₂ (I₂ = (f − h)² + 4g² = 4k₂²).
    pub k2: f64,
    /// ω₀, the angle of C (cos ω₀ ≠ 0).
    pub omega0: f64,
    /// ω₁, the phase of χ₁ at x = 0.
    pub omega1: f64,
}

impl PseudoMathieuChain {
    /// Checked constructor: all finite, cos ω₀ ≠ 0.
    pub fn new(k1: f64, k2: f64, omega0: f64, omega1: f64) -> Result<Self, ExactError> {
        check_finite("k1", k1)?;
        check_finite("k2", k2)?;
        check_finite("omega1", omega1)?;
        check_omega0(omega0)?;
        Ok(PseudoMathieuChain {
            k1,
            k2,
            omega0,
            omega1,
        })
    }

    /// ϰ = tan ω₀ of (sym2).
    pub fn kappa(&self) -> f64 {
        self.omega0.tan()
    }

    /// χ₁ = 2ϰk₁x + ω₁.
    pub fn chi1(&self, x: f64) -> f64 {
        2.0 * self.kappa() * self.k1 * x + self.omega1
    }

    /// F(x) = k₁I + k₂R(χ₁), the solution of (sys3) with α = 0.
    pub fn f(&self, x: f64) -> Matrix2<f64> {
        Matrix2::identity() * self.k1 + reflection(self.chi1(x)) * self.k2
    }

    /// F'(x) = 2ϰk₁k₂ R'(χ₁) = 2ϰk₁k₂ R(χ₁ + π/2).
    pub fn df(&self, x: f64) -> Matrix2<f64> {
        reflection(self.chi1(x) + std::f64::consts::FRAC_PI_2)
            * (2.0 * self.kappa() * self.k1 * self.k2)
    }

    /// The entries (f, g, h) of F, as in (sym2).
    pub fn fgh(&self, x: f64) -> (f64, f64, f64) {
        let m = self.f(x);
        (m[(0, 0)], m[(0, 1)], m[(1, 1)])
    }

    /// k² = k₁² + k₂² of (e1:u).
    pub fn k_squared(&self) -> f64 {
        self.k1 * self.k1 + self.k2 * self.k2
    }

    /// β = k₁k₂/cos ω₀ of (e1:u).
    pub fn beta(&self) -> f64 {
        self.k1 * self.k2 / self.omega0.cos()
    }

    /// γ = ϰk₁ of (e1:u).
    pub fn gamma(&self) -> f64 {
        self.kappa() * self.k1
    }

    /// δ = ω₁ − ω₀ of (e1:u).
    pub fn delta(&self) -> f64 {
        self.omega1 - self.omega0
    }

    /// The potential (e1:u) in closed form: `U = k²I + 2βR(2γx + δ)`.
    pub fn potential(&self, x: f64) -> Matrix2<f64> {
        Matrix2::identity() * self.k_squared()
            + reflection(2.0 * self.gamma() * x + self.delta()) * (2.0 * self.beta())
    }

    /// The period π/|γ| of (e1:u) (and of F), `None` when γ = 0 (then U is constant).
    pub fn period(&self) -> Option<f64> {
        let g = self.gamma().abs();
        (g > 0.0).then(|| std::f64::consts::PI / g)
    }

    /// The amplitude of (A) after rescaling (e1:u): with `y = γx + δ/2`,
    /// `−D_x² + U = γ²(−D_y² + A R(2y)) + k²`, `A = 2β/γ²`, and `λ_U = γ²λ_A + k²`.
    /// Fails for γ = 0 (k₁ = 0 or ω₀ = 0: no rescaling).
    pub fn rescaled_amplitude(&self) -> Result<f64, ExactError> {
        let g = self.gamma();
        if g == 0.0 {
            return Err(ExactError::Other(
                "γ = ϰk₁ = 0: (e1:u) is constant, there is no rescaling to (A)".to_string(),
            ));
        }
        Ok(2.0 * self.beta() / (g * g))
    }

    /// The amplitude `A = 2k₂ cos ω₀` printed in the remark after the pseudo-Mathieu
    /// proposition. It equals [`PseudoMathieuChain::rescaled_amplitude`] only when
    /// `k₁ sin²ω₀ = 1` (erratum E17).
    pub fn remark_amplitude(&self) -> f64 {
        2.0 * self.k2 * self.omega0.cos()
    }

    /// The matrix C of (sym2) as a [`CMat`].
    pub fn c_matrix(&self) -> CMat {
        to_cmat(&rotation(self.omega0))
    }

    /// The chain (fbtop) with this C and α = 0.
    pub fn chain(&self) -> Result<Chain, ExactError> {
        Chain::new(self.c_matrix(), Complex64::new(0.0, 0.0)).map_err(chain_error)
    }

    /// The state (F(x₀), B = 0) of (fbtop) on this solution.
    pub fn state(&self, x0: f64) -> ChainState {
        ChainState {
            f: to_cmat(&self.f(x0)),
            b: CMat::zeros(2, 2),
        }
    }

    /// The spectral curve of the dressing chain in the remark,
    /// `det(μC² − (CF + FC) − νI)`, evaluated at complex (μ, ν). On this solution
    /// `CF + FC = 2cos ω₀ F + 2k₁ sin ω₀ Ω`, and the determinant is x-independent:
    /// `(μ cos 2ω₀ − 2k₁cos ω₀ − ν)² + (μ sin 2ω₀ − 2k₁ sin ω₀)² − 4k₂²cos²ω₀`.
    pub fn chain_curve(&self, mu: Complex64, nu: Complex64) -> Complex64 {
        let (s, c) = self.omega0.sin_cos();
        let p = mu * (2.0 * self.omega0).cos() - 2.0 * self.k1 * c - nu;
        let q = mu * (2.0 * self.omega0).sin() - 2.0 * self.k1 * s;
        let r = 2.0 * self.k2 * c;
        p * p + q * q - r * r
    }

    /// The two roots ν of [`PseudoMathieuChain::chain_curve`] at given μ.
    pub fn chain_curve_nu(&self, mu: Complex64) -> [Complex64; 2] {
        let (s, c) = self.omega0.sin_cos();
        let p0 = mu * (2.0 * self.omega0).cos() - 2.0 * self.k1 * c;
        let q = mu * (2.0 * self.omega0).sin() - 2.0 * self.k1 * s;
        let r = 2.0 * self.k2 * c;
        let w = (Complex64::new(r * r, 0.0) - q * q).sqrt();
        [p0 - w, p0 + w]
    }

    /// The change of variables of the remark: `ρ = i(aμ + k₁ sin ω₀)`,
    /// `λ = ν − a²μ² − bμ + c`, with `a = −sin ω₀ cos ω₀`,
    /// `b = cos 2ω₀ − 2k₁ sin²ω₀ cos ω₀`, `c = 1 − k₁² sin²ω₀ + 2k₁ cos ω₀`. It maps the chain
    /// curve onto (chareq) with `A = 2k₂ cos ω₀` exactly:
    /// `chareq(ρ, λ) = chain_curve(μ, ν)` identically.
    pub fn remark_map(&self, mu: Complex64, nu: Complex64) -> (Complex64, Complex64) {
        let (s, co) = self.omega0.sin_cos();
        let k1 = self.k1;
        let a = -s * co;
        let b = (2.0 * self.omega0).cos() - 2.0 * k1 * s * s * co;
        let c = 1.0 - k1 * k1 * s * s + 2.0 * k1 * co;
        let rho = Complex64::i() * (mu * a + k1 * s);
        let lambda = nu - mu * mu * (a * a) - mu * b + c;
        (rho, lambda)
    }
}

// ---------------------------------------------------------------------------------------------
// The pseudo-Mathieu family (A)
// ---------------------------------------------------------------------------------------------

/// The characteristic polynomial (chareq) of (mat) for (A):
/// `ρ⁴ − 2(λ + 1)ρ² + (λ − 1)² − A²`.
pub fn chareq(a: f64, rho: Complex64, lambda: Complex64) -> Complex64 {
    let r2 = rho * rho;
    let l1 = lambda - 1.0;
    r2 * r2 - (lambda + 1.0) * r2 * 2.0 + l1 * l1 - a * a
}

/// The two roots z = ρ² of (chareq) at real λ: `z = λ + 1 ± √(4λ + A²)` (complex when
/// 4λ + A² < 0), smaller real part first.
pub fn chareq_rho_squared(a: f64, lambda: f64) -> [Complex64; 2] {
    let w = Complex64::new(4.0 * lambda + a * a, 0.0).sqrt();
    let m = Complex64::new(lambda + 1.0, 0.0);
    [m - w, m + w]
}

/// The eigenvector φ₀ of (mat) for `φ = e^{iρx}φ₀`, at a root (ρ, λ) of (chareq):
/// the kernel of `[[ρ² + A − λ + 1, 2iρ], [−2iρ, ρ² − A − λ + 1]]`. The printed
/// `φ₀ = (2iρ, λ − A − 1 − ρ²)` (from the first row) vanishes at ρ = 0, λ = 1 + A
/// (erratum E16); there the second row's `(ρ² − λ + 1 − A, 2iρ)` is used. Of the two
/// candidates the one with the larger norm is returned (both are kernel vectors at a root).
pub fn eigenvector(a: f64, rho: Complex64, lambda: Complex64) -> [Complex64; 2] {
    let i2r = Complex64::i() * rho * 2.0;
    let printed = [i2r, lambda - a - 1.0 - rho * rho];
    let fixed = [rho * rho - lambda + 1.0 - a, i2r];
    let n = |v: &[Complex64; 2]| v[0].norm_sqr() + v[1].norm_sqr();
    if n(&printed) >= n(&fixed) {
        printed
    } else {
        fixed
    }
}

/// A solution `ψ = e^{iρx} Rᵀ(x) φ₀` of `−ψ'' + A R(2x) ψ = λψ` (proof of the
/// pseudo-Mathieu proposition; `R(x) = [[cos x, sin x], [−sin x, cos x]]`, so `Rᵀ(x)` is the
/// rotation by x), with its first and second derivatives computed from
/// `(Rᵀ)' = RᵀΩ`: `ψ⁽ⁿ⁾ = e^{iρx} Rᵀ(x) (iρ + Ω)ⁿ φ₀`. Returns `[ψ, ψ', ψ'']`.
pub fn bloch_solution(a: f64, rho: Complex64, lambda: Complex64, x: f64) -> [[Complex64; 2]; 3] {
    let phi0 = eigenvector(a, rho, lambda);
    let ir = Complex64::i() * rho;
    // (iρ + Ω)v with Ω = [[0, −1], [1, 0]]
    let step = |v: [Complex64; 2]| [ir * v[0] - v[1], v[0] + ir * v[1]];
    let v1 = step(phi0);
    let v2 = step(v1);
    let e = (ir * x).exp();
    let (s, c) = x.sin_cos();
    let rot = |v: [Complex64; 2]| [e * (v[0] * c - v[1] * s), e * (v[0] * s + v[1] * c)];
    [rot(phi0), rot(v1), rot(v2)]
}

/// The multiplicity of the spectrum of (A) at λ by the proof's inequalities: 2 where
/// `(λ − 1)² − A² < 0`; 4 where `λ > −1`, `(λ − 1)² − A² > 0`, `λ > −A²/4`; 0 otherwise
/// (the number of real roots ρ of (chareq)). At the edges themselves, where one of the
/// strict inequalities is an equality, 0 is returned.
pub fn multiplicity(a: f64, lambda: f64) -> usize {
    let b = (lambda - 1.0).powi(2) - a * a;
    if b < 0.0 {
        2
    } else if lambda > -1.0 && b > 0.0 && lambda > -a * a / 4.0 {
        4
    } else {
        0
    }
}

/// The bands of (A) on the whole line, from [`multiplicity`] (the last band has `hi = ∞`):
/// for `0 < |A| < 2`: `[−A²/4, 1 − |A|]` (4), `[1 − |A|, 1 + |A|]` (2), `[1 + |A|, ∞)` (4);
/// for `|A| ≥ 2`: `[1 − |A|, 1 + |A|]` (2), `[1 + |A|, ∞)` (4); for A = 0: `[0, ∞)` (4).
/// As a set the spectrum has no open gap (erratum E16). Fails for non-finite A.
pub fn bands(a: f64) -> Result<Vec<Band>, ExactError> {
    check_finite("A", a)?;
    let a = a.abs();
    let band = |lo: f64, hi: f64, m: usize| Band {
        lo,
        hi,
        multiplicity: m,
    };
    Ok(if a == 0.0 {
        vec![band(0.0, f64::INFINITY, 4)]
    } else if a < 2.0 {
        vec![
            band(-a * a / 4.0, 1.0 - a, 4),
            band(1.0 - a, 1.0 + a, 2),
            band(1.0 + a, f64::INFINITY, 4),
        ]
    } else {
        vec![band(1.0 - a, 1.0 + a, 2), band(1.0 + a, f64::INFINITY, 4)]
    })
}

/// The band edges of (A) with their kinds (erratum E16, not stated in the paper): at
/// `λ = 1 ± |A|` the root ρ = 0 of (chareq) gives the multiplier `−e^{iρπ} = −1`
/// (antiperiodic edges); for `0 < |A| < 2` the bottom edge `λ = −A²/4` is where the two roots
/// `z = ρ²` collide at `z = 1 − A²/4 > 0`, i.e. multipliers `−e^{±iπ√(1 − A²/4)}` collide on
/// the unit circle away from ±1 (a resonance). At |A| = 2 the resonance and the edge
/// `1 − |A| = −1` coincide and are reported once, as antiperiodic. For A = 0 the only edge is
/// λ = 0 (periodic). Sorted by λ; fails for non-finite A.
pub fn edges(a: f64) -> Result<Vec<(f64, EdgeKind)>, ExactError> {
    check_finite("A", a)?;
    let a = a.abs();
    Ok(if a == 0.0 {
        vec![(0.0, EdgeKind::Periodic)]
    } else if a < 2.0 {
        vec![
            (-a * a / 4.0, EdgeKind::Resonance),
            (1.0 - a, EdgeKind::Antiperiodic),
            (1.0 + a, EdgeKind::Antiperiodic),
        ]
    } else {
        vec![
            (1.0 - a, EdgeKind::Antiperiodic),
            (1.0 + a, EdgeKind::Antiperiodic),
        ]
    })
}

/// The closed gaps of (A) with `1 ≤ n ≤ n_max` (erratum E16): at the integer ρ = n,
/// `λ = n² + 1 ± √(4n² + A²)` (the roots in λ of (chareq) at ρ = n); the Bloch solutions
/// `e^{±inx}Rᵀ(x)φ₀` have multiplier `−(−1)ⁿ` over the period π, so the gap is periodic for
/// odd n and antiperiodic for even n. `multiplicity` is that of the band around it
/// ([`multiplicity`]). The paper's two at A = 2 are n = 1 (2 − 2√2) and n = 2 (5 − 2√5).
/// Sorted by λ.
pub fn closed_gaps(a: f64, n_max: usize) -> Result<Vec<ClosedGap>, ExactError> {
    check_finite("A", a)?;
    let mut out = Vec::new();
    for n in 1..=n_max {
        let nf = n as f64;
        let s = (4.0 * nf * nf + a * a).sqrt();
        let kind = if n % 2 == 1 {
            EdgeKind::Periodic
        } else {
            EdgeKind::Antiperiodic
        };
        for lambda in [nf * nf + 1.0 - s, nf * nf + 1.0 + s] {
            out.push(ClosedGap {
                lambda,
                kind,
                multiplicity: multiplicity(a, lambda),
                width: 0.0,
            });
        }
    }
    out.sort_by(|x, y| x.lambda.total_cmp(&y.lambda));
    Ok(out)
}

// ---------------------------------------------------------------------------------------------
// Case α ≠ 0: the exotic oscillators (pot2)
// ---------------------------------------------------------------------------------------------

/// The α ≠ 0 solution of (sys3) with `f + h = 2αx`:
/// `F = αxI + kR(χ₁)`, `χ₁ = γx² + ω₁`, `γ = α tan ω₀`, and its potential (pot2)
/// `U = (α²x² + k² − α)I + (2αkx/cos ω₀)R(χ)`, `χ = γx² + ω₁ − ω₀`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OscillatorChain {
    /// α ≠ 0 of (fbtop).
    pub alpha: f64,
    /// k (I₂ = 4k²).
    pub k: f64,
    /// ω₀, the angle of C (cos ω₀ ≠ 0).
    pub omega0: f64,
    /// ω₁, the phase of χ₁ at x = 0.
    pub omega1: f64,
}

impl OscillatorChain {
    /// Checked constructor: all finite, α ≠ 0, cos ω₀ ≠ 0.
    pub fn new(alpha: f64, k: f64, omega0: f64, omega1: f64) -> Result<Self, ExactError> {
        check_finite("alpha", alpha)?;
        check_finite("k", k)?;
        check_finite("omega1", omega1)?;
        check_omega0(omega0)?;
        if alpha == 0.0 {
            return Err(ExactError::Parameter {
                name: "alpha",
                value: alpha,
                reason: "α = 0 is the pseudo-Mathieu case (PseudoMathieuChain)".to_string(),
            });
        }
        Ok(OscillatorChain {
            alpha,
            k,
            omega0,
            omega1,
        })
    }

    /// From the parameters of (pot2) as in the figure: α, k, γ and the phase ω₁ − ω₀
    /// (ω₀ = arctan(γ/α), so |ω₀| < π/2 for α > 0).
    pub fn from_gamma(alpha: f64, k: f64, gamma: f64, phase: f64) -> Result<Self, ExactError> {
        check_finite("alpha", alpha)?;
        check_finite("gamma", gamma)?;
        check_finite("phase", phase)?;
        if alpha == 0.0 {
            return Err(ExactError::Parameter {
                name: "alpha",
                value: alpha,
                reason: "α = 0 is the pseudo-Mathieu case".to_string(),
            });
        }
        let omega0 = (gamma / alpha).atan();
        OscillatorChain::new(alpha, k, omega0, phase + omega0)
    }

    /// γ = α tan ω₀ of (pot2).
    pub fn gamma(&self) -> f64 {
        self.alpha * self.omega0.tan()
    }

    /// χ₁ = γx² + ω₁.
    pub fn chi1(&self, x: f64) -> f64 {
        self.gamma() * x * x + self.omega1
    }

    /// F(x) = αxI + kR(χ₁).
    pub fn f(&self, x: f64) -> Matrix2<f64> {
        Matrix2::identity() * (self.alpha * x) + reflection(self.chi1(x)) * self.k
    }

    /// F'(x) = αI + 2γkx R'(χ₁).
    pub fn df(&self, x: f64) -> Matrix2<f64> {
        Matrix2::identity() * self.alpha
            + reflection(self.chi1(x) + std::f64::consts::FRAC_PI_2)
                * (2.0 * self.gamma() * self.k * x)
    }

    /// The potential (pot2) in closed form.
    pub fn potential(&self, x: f64) -> Matrix2<f64> {
        let a = self.alpha;
        let chi = self.gamma() * x * x + self.omega1 - self.omega0;
        Matrix2::identity() * (a * a * x * x + self.k * self.k - a)
            + reflection(chi) * (2.0 * a * self.k * x / self.omega0.cos())
    }

    /// The same potential as a [`crate::spectral::Potential`].
    pub fn exotic_oscillator(&self) -> ExoticOscillator {
        ExoticOscillator {
            alpha: self.alpha,
            k: self.k,
            omega0: self.omega0,
            omega1: self.omega1,
        }
    }

    /// The matrix C of (sym2) as a [`CMat`].
    pub fn c_matrix(&self) -> CMat {
        to_cmat(&rotation(self.omega0))
    }

    /// The chain (fbtop) with this C and α.
    pub fn chain(&self) -> Result<Chain, ExactError> {
        Chain::new(self.c_matrix(), Complex64::new(self.alpha, 0.0)).map_err(chain_error)
    }

    /// The state (F(x₀), B = 0) of (fbtop) on this solution.
    pub fn state(&self, x0: f64) -> ChainState {
        ChainState {
            f: to_cmat(&self.f(x0)),
            b: CMat::zeros(2, 2),
        }
    }

    /// `CF + FC = 2cos ω₀ F + 2αx sin ω₀ Ω` (the kR part anticommutes with Ω): on a ground
    /// state (ψ' = −Fψ) the raising operator `ĀC = −DC + FC` of erratum E8 acts as
    /// `ĀCψ = (CF + FC)ψ`.
    pub fn cf_plus_fc(&self, x: f64) -> Matrix2<f64> {
        let (s, c) = self.omega0.sin_cos();
        self.f(x) * (2.0 * c) + omega_matrix() * (2.0 * self.alpha * x * s)
    }

    /// The ground states: solutions of (phieq) with `k` and `γ` ([`GroundStates`]). Needs
    /// α > 0 for them to be in L².
    pub fn ground_states(&self) -> Result<GroundStates, ExactError> {
        if self.alpha <= 0.0 {
            return Err(ExactError::Parameter {
                name: "alpha",
                value: self.alpha,
                reason: "the ground states e^{−αx²/2}φ are in L² only for α > 0".to_string(),
            });
        }
        let phi = PhiEq::new(self.k, self.gamma())
            .map_err(|e| ExactError::Other(format!("(phieq): {e}")))?;
        Ok(GroundStates { osc: *self, phi })
    }
}

/// A vector function with its first two derivatives at one point: `[ψ, ψ', ψ'']`.
pub type Jet = [Vector2<f64>; 3];

/// The ground states of (pot2), the real 2-dimensional space of solutions of
/// `Aψ = (D + F)ψ = 0`. With `φ = ψ₁ + iψ₂ = e^{−αx²/2}φ̃` the equation is
/// `φ̃' = −k e^{iχ₁} conj(φ̃)`, whose solutions are the solutions of (phieq)
/// `φ̃'' − 2iγxφ̃' − k²φ̃ = 0` with `φ̃'(0) = −k e^{iω₁} conj(φ̃(0))` (the defect
/// `E = φ̃' + k e^{iχ₁}conj(φ̃)` obeys `E' = 2iγxE + k e^{iχ₁}conj(E)`, so E(0) = 0 keeps it
/// zero). The space is parametrised by `c = φ̃(0) ∈ ℂ`: `φ̃ = c·e − k e^{iω₁} c̄·o` with the
/// even and odd solutions e, o of [`PhiEq`].
#[derive(Debug, Clone)]
pub struct GroundStates {
    osc: OscillatorChain,
    phi: PhiEq,
}

impl GroundStates {
    /// The oscillator.
    pub fn oscillator(&self) -> &OscillatorChain {
        &self.osc
    }

    /// The solutions of (phieq) used.
    pub fn phieq(&self) -> &PhiEq {
        &self.phi
    }

    /// `(φ̃, φ̃', φ̃'')` at x for the ground state with `φ̃(0) = c`; φ̃, φ̃' from [`PhiEq`],
    /// φ̃'' from (phieq) itself.
    pub fn phi_tilde(&self, c: Complex64, x: f64) -> [Complex64; 3] {
        let o = &self.osc;
        let d0 = -Complex64::from_polar(o.k, o.omega1) * c.conj();
        let (p, dp) = self.phi.solution(c, d0, x);
        let ddp = Complex64::new(0.0, 2.0 * o.gamma() * x) * dp + p * (o.k * o.k);
        [p, dp, ddp]
    }

    /// The ground state `ψ = (Re φ, Im φ)`, `φ = e^{−αx²/2}φ̃`, `φ̃(0) = c`, with ψ' and ψ''
    /// by the product rule from [`GroundStates::phi_tilde`] (not from ψ' = −Fψ, so that
    /// `Lψ = −ψ'' + Uψ = 0` is a genuine check).
    pub fn psi(&self, c: Complex64, x: f64) -> Jet {
        let a = self.osc.alpha;
        let [p, dp, ddp] = self.phi_tilde(c, x);
        let g = (-0.5 * a * x * x).exp();
        let g1 = -a * x * g;
        let g2 = (a * a * x * x - a) * g;
        let f0 = p * g;
        let f1 = dp * g + p * g1;
        let f2 = ddp * g + dp * (2.0 * g1) + p * g2;
        let v = |z: Complex64| Vector2::new(z.re, z.im);
        [v(f0), v(f1), v(f2)]
    }

    /// The raised state `ψ̃ = ĀCψ = −(Cψ)' + FCψ` of the ground state with `φ̃(0) = c`,
    /// at level 2α (erratum E8: `L + 2α = C⁻¹AĀC`, so `L ĀC = ĀC (L + 2α)`), with ψ̃' and
    /// ψ̃'' by the product rule (C is constant): `ψ̃ = −Cψ' + FCψ`,
    /// `ψ̃' = −Cψ'' + F'Cψ + FCψ'`, `ψ̃'' = −Cψ''' + F''Cψ + 2F'Cψ' + FCψ''`, the jet of ψ
    /// up to ψ''' taken from φ̃ with φ̃'' and φ̃''' from (phieq) and its derivative.
    pub fn raised(&self, c: Complex64, x: f64) -> Jet {
        let o = &self.osc;
        let a = o.alpha;
        let gam = o.gamma();
        let [p, dp, ddp] = self.phi_tilde(c, x);
        // φ̃''' = 2iγφ̃' + 2iγxφ̃'' + k²φ̃'
        let d3p = Complex64::new(0.0, 2.0 * gam) * dp
            + Complex64::new(0.0, 2.0 * gam * x) * ddp
            + dp * (o.k * o.k);
        let g = (-0.5 * a * x * x).exp();
        let g1 = -a * x * g;
        let g2 = (a * a * x * x - a) * g;
        let g3 = (3.0 * a * a * x - a * a * a * x * x * x) * g;
        let f = [
            p * g,
            dp * g + p * g1,
            ddp * g + dp * (2.0 * g1) + p * g2,
            d3p * g + ddp * (3.0 * g1) + dp * (3.0 * g2) + p * g3,
        ];
        let v = |z: Complex64| Vector2::new(z.re, z.im);
        let [s0, s1, s2, s3] = f.map(v);
        let cm = rotation(o.omega0);
        let f0 = o.f(x);
        let f1 = o.df(x);
        // F'' = 2γk R'(χ₁) − 4γ²k x² R(χ₁)
        let chi = o.chi1(x);
        let f2 = reflection(chi + std::f64::consts::FRAC_PI_2) * (2.0 * gam * o.k)
            - reflection(chi) * (4.0 * gam * gam * o.k * x * x);
        let t0 = -cm * s1 + f0 * cm * s0;
        let t1 = -cm * s2 + f1 * cm * s0 + f0 * cm * s1;
        let t2 = -cm * s3 + f2 * cm * s0 + f1 * cm * s1 * 2.0 + f0 * cm * s2;
        [t0, t1, t2]
    }
}

/// The levels (disc) `λ = 2nα`, n = 0, …, count − 1, each of multiplicity 2.
pub fn disc_levels(alpha: f64, count: usize) -> Vec<f64> {
    (0..count).map(|n| 2.0 * n as f64 * alpha).collect()
}

/// The parameters of the figure of (phieq) solutions: k = 0.5.
pub const FIGURE_K: f64 = 0.5;
/// The parameters of the figure of (phieq) solutions: γ = 0.05.
pub const FIGURE_GAMMA: f64 = 0.05;

/// The four initial data `(φ(0), φ'(0))` of the figure of (phieq) solutions:
/// `(1, 0)`, `(0, 1)`, `(i, 0)`, `(0, i)`.
pub const FIGURE_DATA: [(Complex64, Complex64); 4] = [
    (Complex64::new(1.0, 0.0), Complex64::new(0.0, 0.0)),
    (Complex64::new(0.0, 0.0), Complex64::new(1.0, 0.0)),
    (Complex64::new(0.0, 1.0), Complex64::new(0.0, 0.0)),
    (Complex64::new(0.0, 0.0), Complex64::new(0.0, 1.0)),
];

/// Real parts of the solutions of (phieq) with parameters k, γ and the given initial data,
/// sampled at `xs` (one vector per datum, in order).
pub fn phieq_real_parts(
    k: f64,
    gamma: f64,
    data: &[(Complex64, Complex64)],
    xs: &[f64],
) -> Result<Vec<Vec<f64>>, ExactError> {
    let phi = PhiEq::new(k, gamma).map_err(|e| ExactError::Other(format!("(phieq): {e}")))?;
    if let Some(&x) = xs.iter().find(|x| !x.is_finite()) {
        return Err(ExactError::Parameter {
            name: "x",
            value: x,
            reason: "sample points must be finite".to_string(),
        });
    }
    Ok(data
        .iter()
        .map(|&(p0, d0)| xs.iter().map(|&x| phi.solution(p0, d0, x).0.re).collect())
        .collect())
}

/// The figure of (phieq) solutions: real parts for k = 0.5, γ = 0.05 and the data
/// [`FIGURE_DATA`] `(1,0), (0,1), (i,0), (0,i)` at `xs`.
pub fn phieq_figure(xs: &[f64]) -> Result<Vec<Vec<f64>>, ExactError> {
    phieq_real_parts(FIGURE_K, FIGURE_GAMMA, &FIGURE_DATA, xs)
}

// ---------------------------------------------------------------------------------------------
// Named problems
// ---------------------------------------------------------------------------------------------

const PM_PARAMS: &[Param] = &[Param {
    name: "A",
    default: 3.0,
    doc: "amplitude A of U = A R(2x)",
}];

const PM_CHAIN_PARAMS: &[Param] = &[
    Param {
        name: "k1",
        default: 1.0,
        doc: "k₁ of F = k₁I + k₂R(χ₁)",
    },
    Param {
        name: "k2",
        default: 0.5,
        doc: "k₂ of F = k₁I + k₂R(χ₁)",
    },
    Param {
        name: "omega0",
        default: 0.5,
        doc: "angle ω₀ of the rotation C (cos ω₀ ≠ 0)",
    },
    Param {
        name: "omega1",
        default: 0.0,
        doc: "phase ω₁ of χ₁ = 2ϰk₁x + ω₁",
    },
];

const EXOTIC_PARAMS: &[Param] = &[
    Param {
        name: "alpha",
        default: 1.0,
        doc: "α > 0",
    },
    Param {
        name: "k",
        default: 0.5,
        doc: "k of F = αxI + kR(χ₁)",
    },
    Param {
        name: "gamma",
        default: 0.05,
        doc: "γ = α tan ω₀, the chirp of χ = γx² + ω₁ − ω₀",
    },
    Param {
        name: "phase",
        default: 0.0,
        doc: "ω₁ − ω₀",
    },
];

const OSC_CHAIN_PARAMS: &[Param] = &[
    Param {
        name: "alpha",
        default: 1.0,
        doc: "α ≠ 0 of (fbtop)",
    },
    Param {
        name: "k",
        default: 0.5,
        doc: "k of F = αxI + kR(χ₁)",
    },
    Param {
        name: "omega0",
        default: 0.05,
        doc: "angle ω₀ of the rotation C (cos ω₀ ≠ 0)",
    },
    Param {
        name: "omega1",
        default: 0.0,
        doc: "phase ω₁ of χ₁ = γx² + ω₁",
    },
];

fn build_pm(given: &BTreeMap<String, f64>) -> Result<NamedSystem, ExactError> {
    let a = param(given, PM_PARAMS, "A");
    check_finite("A", a)?;
    Ok(NamedSystem::Potential(Arc::new(PseudoMathieu { a })))
}

fn build_pm_chain(given: &BTreeMap<String, f64>) -> Result<NamedSystem, ExactError> {
    let p = |n| param(given, PM_CHAIN_PARAMS, n);
    let s = PseudoMathieuChain::new(p("k1"), p("k2"), p("omega0"), p("omega1"))?;
    Ok(NamedSystem::Chain(s.chain()?, s.state(0.0)))
}

fn build_exotic(given: &BTreeMap<String, f64>) -> Result<NamedSystem, ExactError> {
    let p = |n| param(given, EXOTIC_PARAMS, n);
    let alpha = p("alpha");
    check_finite("alpha", alpha)?;
    if alpha <= 0.0 {
        return Err(ExactError::Parameter {
            name: "alpha",
            value: alpha,
            reason: "(pot2) is taken with α > 0 (the spectrum (disc) is 2nα)".to_string(),
        });
    }
    let s = OscillatorChain::from_gamma(alpha, p("k"), p("gamma"), p("phase"))?;
    Ok(NamedSystem::Potential(Arc::new(s.exotic_oscillator())))
}

fn build_osc_chain(given: &BTreeMap<String, f64>) -> Result<NamedSystem, ExactError> {
    let p = |n| param(given, OSC_CHAIN_PARAMS, n);
    let s = OscillatorChain::new(p("alpha"), p("k"), p("omega0"), p("omega1"))?;
    Ok(NamedSystem::Chain(s.chain()?, s.state(0.0)))
}

/// The named problems of Example 2: "pseudo-mathieu" (A), "pseudo-mathieu-chain" (sys3)
/// with α = 0, "exotic-oscillator" (pot2), "oscillator-chain" (sys3) with α ≠ 0.
pub fn problems() -> Vec<NamedProblem> {
    vec![
        NamedProblem {
            name: "pseudo-mathieu",
            label: "(A)",
            summary: "pseudo-Mathieu potential U = A R(2x), π-periodic, no open gaps",
            params: PM_PARAMS,
            build: build_pm,
        },
        NamedProblem {
            name: "pseudo-mathieu-chain",
            label: "(sys3)",
            summary: "chain (fbtop) with C = rotation by ω₀, α = 0: F = k₁I + k₂R(2ϰk₁x + ω₁)",
            params: PM_CHAIN_PARAMS,
            build: build_pm_chain,
        },
        NamedProblem {
            name: "exotic-oscillator",
            label: "(pot2)",
            summary: "exotic matrix harmonic oscillator, spectrum 2nα each double (disc)",
            params: EXOTIC_PARAMS,
            build: build_exotic,
        },
        NamedProblem {
            name: "oscillator-chain",
            label: "(sys3)",
            summary: "chain (fbtop) with C = rotation by ω₀, α ≠ 0: F = αxI + kR(γx² + ω₁)",
            params: OSC_CHAIN_PARAMS,
            build: build_osc_chain,
        },
    ]
}

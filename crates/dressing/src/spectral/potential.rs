//! Matrix potentials U(x) of `L = −D² + U(x)`.

use crate::linalg::CMat;
use num_complex::Complex64;

/// A d×d complex matrix potential `U(x)` on the real line.
///
/// Implementations evaluate U at real x into a preallocated matrix; they tell whether U is
/// periodic (and with which period), real, and symmetric (`U = Uᵀ`), which decides which
/// spectral methods apply (self-adjoint Floquet theory needs real symmetric U).
pub trait Potential: Send + Sync {
    /// The dimension d.
    fn dim(&self) -> usize;
    /// Write `U(x)` into `out` (d×d).
    fn eval_into(&self, x: f64, out: &mut CMat);
    /// The period T if `U(x + T) = U(x)`.
    fn period(&self) -> Option<f64>;
    /// Whether `U(x)` is real for every real x.
    fn is_real(&self) -> bool;
    /// Whether `U(x) = U(x)ᵀ` for every real x.
    fn is_symmetric(&self) -> bool;
    /// `U(x)` as a new matrix.
    fn eval(&self, x: f64) -> CMat {
        let d = self.dim();
        let mut out = CMat::zeros(d, d);
        self.eval_into(x, &mut out);
        out
    }
}

fn reflection(chi: f64) -> [[f64; 2]; 2] {
    let (s, c) = chi.sin_cos();
    [[c, s], [s, -c]]
}

/// The pseudo-Mathieu potential (A): `U = A [[cos 2x, sin 2x], [sin 2x, −cos 2x]]`, π-periodic,
/// real symmetric (Example 2, case α = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PseudoMathieu {
    /// The amplitude A.
    pub a: f64,
}

impl PseudoMathieu {
    /// The monodromy over one period π in closed form (proof of the pseudo-Mathieu
    /// proposition): with φ = R(x)ψ, R = [[cos x, sin x], [−sin x, cos x]], the equation
    /// becomes (mat), `φ'' = −2Ωφ' + (AJ − (λ − 1))φ`, with constant coefficients, so
    /// `Φ = (φ, φ')` is `e^{xK}Φ(0)`; with ψ = Rᵀφ and ψ' = (Rᵀ)'φ + Rᵀφ',
    /// `M(λ) = G(π) e^{πK} G(0)⁻¹`. An independent check of the numerical monodromy.
    pub fn monodromy_closed_form(&self, lambda: f64) -> CMat {
        let c = |v: f64| Complex64::new(v, 0.0);
        let mut k = CMat::zeros(4, 4);
        k[(0, 2)] = c(1.0);
        k[(1, 3)] = c(1.0);
        // AJ − (λ − 1) with J = diag(1, −1); −2Ω with Ω = [[0, −1], [1, 0]]
        k[(2, 0)] = c(self.a - (lambda - 1.0));
        k[(3, 1)] = c(-self.a - (lambda - 1.0));
        k[(2, 3)] = c(2.0);
        k[(3, 2)] = c(-2.0);
        let g = |x: f64| {
            let (s, co) = x.sin_cos();
            let rt = [[co, -s], [s, co]];
            let drt = [[-s, -co], [co, -s]];
            let mut g = CMat::zeros(4, 4);
            for i in 0..2 {
                for j in 0..2 {
                    g[(i, j)] = c(rt[i][j]);
                    g[(2 + i, j)] = c(drt[i][j]);
                    g[(2 + i, 2 + j)] = c(rt[i][j]);
                }
            }
            g
        };
        let pi = std::f64::consts::PI;
        // G(0) = [[I, 0], [D, I]] with D = (Rᵀ)'(0) is unit block triangular: its inverse
        // is [[I, 0], [−D, I]]
        let mut g0_inv = g(0.0);
        for i in 0..2 {
            for j in 0..2 {
                g0_inv[(2 + i, j)] = -g0_inv[(2 + i, j)];
            }
        }
        g(pi) * crate::ode::magnus::expm(&(k * c(pi))) * g0_inv
    }
}

impl Potential for PseudoMathieu {
    fn dim(&self) -> usize {
        2
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        let r = reflection(2.0 * x);
        for i in 0..2 {
            for j in 0..2 {
                out[(i, j)] = Complex64::new(self.a * r[i][j], 0.0);
            }
        }
    }
    fn period(&self) -> Option<f64> {
        Some(std::f64::consts::PI)
    }
    fn is_real(&self) -> bool {
        true
    }
    fn is_symmetric(&self) -> bool {
        true
    }
}

/// The exotic matrix harmonic oscillator (pot2) of Example 2, α ≠ 0:
/// `U = (α²x² + k² − α) I + (2αkx / cos ω₀) R(χ)`, `R(χ) = [[cos χ, sin χ], [sin χ, −cos χ]]`,
/// `χ = γx² + ω₁ − ω₀`, `γ = α tan ω₀`. Real symmetric and confining; its spectrum is
/// `{2nα : n ≥ 0}`, each level double (disc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExoticOscillator {
    /// α > 0.
    pub alpha: f64,
    /// k.
    pub k: f64,
    /// ω₀ (|ω₀| < π/2), which fixes γ = α tan ω₀.
    pub omega0: f64,
    /// ω₁.
    pub omega1: f64,
}

impl ExoticOscillator {
    /// γ = α tan ω₀ of (pot2).
    pub fn gamma(&self) -> f64 {
        self.alpha * self.omega0.tan()
    }
}

impl Potential for ExoticOscillator {
    fn dim(&self) -> usize {
        2
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        let (a, k) = (self.alpha, self.k);
        let chi = self.gamma() * x * x + self.omega1 - self.omega0;
        let r = reflection(chi);
        let s = 2.0 * a * k * x / self.omega0.cos();
        let diag = a * a * x * x + k * k - a;
        for i in 0..2 {
            for j in 0..2 {
                let id = if i == j { diag } else { 0.0 };
                out[(i, j)] = Complex64::new(id + s * r[i][j], 0.0);
            }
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

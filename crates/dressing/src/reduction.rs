//! Reductions of the period-one chain (fbtop) that give symmetric or Hermitian potentials,
//! in any dimension d.
//!
//! - [`Reduction`]: the invariant submanifolds of (fbtop) itself: the top (redtop)
//!   `F = −Fᵀ, C = Cᵀ, B = Bᵀ` (α = 0); the symmetric reduction (symf) `B = 0, F = Fᵀ` with
//!   `CCᵀ = I`; the Hermitian reduction (symherm) `B = 0, F = F*` with `CC* = I`. For (symf)
//!   transposing (fbtop) and conjugating by C gives the same Sylvester equation for F'ᵀ, so
//!   F' = F'ᵀ by uniqueness under (nondeg), for any real α; likewise F' = F'* for (symherm).
//!   The potential (ufb) `U = F² − F' + B` is then symmetric (Hermitian).
//! - [`VChain`]: the second-order form (vxx) `V''C⁻¹ + C⁻¹V'' = 2[V', [V, C⁻¹]]` of the chain
//!   (vbx) with `V_{n+1} = CV_nC⁻¹` and α = 0, solved for V'' by a Sylvester solve with the
//!   coefficient C⁻¹; (FB) maps its solutions to solutions of (fbtop) with `U = 2V'`, and the
//!   reduction (symv) `V = Vᵀ, C = Cᵀ` gives symmetric potentials. `C = −Cᵀ` makes the left
//!   side of (vxx) degenerate (the eigenvalues of C come in pairs ±c) and is refused.

use crate::chain::ChainState;
use crate::linalg::{commutator, CMat, LinalgError, SylvesterSolver};
use crate::ode::OdeSystem;
use num_complex::Complex64;

/// Why a reduction does not apply.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ReductionError {
    /// C or α does not satisfy the reduction's condition.
    #[error("{reduction} needs {condition}; here {what} is off by {defect:.3e} (relative)")]
    Parameters {
        /// The reduction, by its equation label.
        reduction: &'static str,
        /// The condition in words.
        condition: &'static str,
        /// What fails.
        what: &'static str,
        /// By how much.
        defect: f64,
    },
    /// The state is not on the reduction's submanifold.
    #[error(
        "the state is not in the reduction {reduction}: {what} is off by {defect:.3e} (relative)"
    )]
    State {
        /// The reduction, by its equation label.
        reduction: &'static str,
        /// What fails.
        what: &'static str,
        /// By how much.
        defect: f64,
    },
    /// `C = −Cᵀ` in (vxx): the left side `V''C⁻¹ + C⁻¹V''` is degenerate.
    #[error(
        "C = −Cᵀ: the eigenvalues of a skew-symmetric C come in pairs ±c, so V ↦ VC⁻¹ + C⁻¹V \
         is singular and (vxx) cannot be solved for V'' (the degenerate case of (symv))"
    )]
    SkewC,
    /// C is unusable for the Sylvester solve (not square, not finite, violating (nondeg)).
    #[error(transparent)]
    Linalg(#[from] LinalgError),
}

/// Relative tolerance for a parameter or state to count as lying in a reduction.
pub const REDUCTION_TOL: f64 = 1e-12;

/// An invariant submanifold of (fbtop) (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reduction {
    /// (redtop): `F = −Fᵀ, C = Cᵀ, B = Bᵀ`, α = 0 (the top (Bog2) for real data).
    Top,
    /// (symf): `B = 0, F = Fᵀ, CCᵀ = I`, α real.
    Symmetric,
    /// (symherm): `B = 0, F = F*, CC* = I`, α real.
    Hermitian,
}

fn rel(a: &CMat, scale: f64) -> f64 {
    a.norm() / scale.max(f64::MIN_POSITIVE)
}

impl Reduction {
    /// The equation label.
    pub fn label(self) -> &'static str {
        match self {
            Reduction::Top => "(redtop)",
            Reduction::Symmetric => "(symf)",
            Reduction::Hermitian => "(symherm)",
        }
    }

    /// Check that C and α admit the reduction (to [`REDUCTION_TOL`] relative).
    pub fn check_parameters(self, c: &CMat, alpha: Complex64) -> Result<(), ReductionError> {
        let d = c.nrows();
        let id = CMat::identity(d, d);
        let scale = c.norm().max(1.0);
        let (condition, what, defect) = match self {
            Reduction::Top => {
                let s = rel(&(c - c.transpose()), scale);
                if alpha.norm() > 0.0 {
                    ("α = 0 and C = Cᵀ", "α", alpha.norm())
                } else {
                    ("α = 0 and C = Cᵀ", "C − Cᵀ", s)
                }
            }
            Reduction::Symmetric => {
                let s = rel(&(c * c.transpose() - &id), scale * scale);
                if alpha.im != 0.0 {
                    ("a real α and CCᵀ = I", "Im α", alpha.im.abs())
                } else {
                    ("a real α and CCᵀ = I", "CCᵀ − I", s)
                }
            }
            Reduction::Hermitian => {
                let s = rel(&(c * c.adjoint() - &id), scale * scale);
                if alpha.im != 0.0 {
                    ("a real α and CC* = I", "Im α", alpha.im.abs())
                } else {
                    ("a real α and CC* = I", "CC* − I", s)
                }
            }
        };
        if defect > REDUCTION_TOL || defect.is_nan() {
            return Err(ReductionError::Parameters {
                reduction: self.label(),
                condition,
                what,
                defect,
            });
        }
        Ok(())
    }

    /// How far a state is from the reduction: the largest of its defects (`‖F + Fᵀ‖`,
    /// `‖B − Bᵀ‖` for (redtop); `‖B‖`, `‖F − Fᵀ‖` (or `‖F − F*‖`) otherwise), relative to
    /// `‖F‖ + ‖B‖ + 1`, with the name of the worst one.
    pub fn state_defect(self, s: &ChainState) -> (f64, &'static str) {
        let scale = s.f.norm() + s.b.norm() + 1.0;
        let parts: [(f64, &'static str); 2] = match self {
            Reduction::Top => [
                (rel(&(&s.f + s.f.transpose()), scale), "F + Fᵀ"),
                (rel(&(&s.b - s.b.transpose()), scale), "B − Bᵀ"),
            ],
            Reduction::Symmetric => [
                (rel(&s.b, scale), "B"),
                (rel(&(&s.f - s.f.transpose()), scale), "F − Fᵀ"),
            ],
            Reduction::Hermitian => [
                (rel(&s.b, scale), "B"),
                (rel(&(&s.f - s.f.adjoint()), scale), "F − F*"),
            ],
        };
        parts.into_iter().fold((0.0, parts[0].1), |a, p| {
            if p.0 > a.0 || p.0.is_nan() {
                p
            } else {
                a
            }
        })
    }

    /// Check that a state lies in the reduction (to [`REDUCTION_TOL`]).
    pub fn check_state(self, s: &ChainState) -> Result<(), ReductionError> {
        let (defect, what) = self.state_defect(s);
        if defect > REDUCTION_TOL || defect.is_nan() {
            return Err(ReductionError::State {
                reduction: self.label(),
                what,
                defect,
            });
        }
        Ok(())
    }

    /// How far the potential U of (ufb) is from symmetric ((symf): `‖U − Uᵀ‖ / ‖U‖`) or
    /// Hermitian ((symherm): `‖U − U*‖ / ‖U‖`). `None` for (redtop): the top's potential
    /// (schbog) `Ω² − Ω' + P` has the skew part −Ω', so symmetry is not the question there.
    pub fn potential_defect(self, u: &CMat) -> Option<f64> {
        let scale = u.norm().max(f64::MIN_POSITIVE);
        match self {
            Reduction::Top => None,
            Reduction::Symmetric => Some((u - u.transpose()).norm() / scale),
            Reduction::Hermitian => Some((u - u.adjoint()).norm() / scale),
        }
    }
}

/// The second-order chain (vxx) `V''C⁻¹ + C⁻¹V'' = 2[V', [V, C⁻¹]]` on complex d×d matrices,
/// as a first-order system in (V, V') (each packed as in [`ChainState::pack`]).
#[derive(Debug, Clone)]
pub struct VChain {
    c: CMat,
    c_inv: CMat,
    solver: SylvesterSolver,
}

impl VChain {
    /// Set up (vxx) for C: refuses a skew-symmetric C ([`ReductionError::SkewC`]) and a C
    /// that is singular or violates (nondeg) (C⁻¹ then does too).
    pub fn new(c: CMat) -> Result<Self, ReductionError> {
        let d = c.nrows();
        if d > 0 && c.is_square() && (&c + c.transpose()).norm() <= REDUCTION_TOL * c.norm() {
            return Err(ReductionError::SkewC);
        }
        // (nondeg) for C first: it excludes a zero eigenvalue, so C⁻¹ exists and satisfies
        // (nondeg) too (1/c_i + 1/c_j = (c_i + c_j)/(c_i c_j))
        let for_c = SylvesterSolver::new(&c)?;
        let c_inv = for_c.solve(&(CMat::identity(d, d) * Complex64::new(2.0, 0.0)));
        let solver = SylvesterSolver::new(&c_inv)?;
        Ok(VChain { c, c_inv, solver })
    }

    /// The dimension d.
    pub fn dim(&self) -> usize {
        self.c.nrows()
    }

    /// V'' from (vxx) at (V, V').
    pub fn second_derivative(&self, v: &CMat, dv: &CMat) -> CMat {
        let r = commutator(dv, &commutator(v, &self.c_inv)) * Complex64::new(2.0, 0.0);
        self.solver.solve(&r)
    }

    /// The state of (fbtop) with α = 0 given by (FB): `F = CVC⁻¹ − V`,
    /// `B = CV'C⁻¹ + V' − F²` (its potential (ufb) is U = 2V').
    pub fn chain_state(&self, v: &CMat, dv: &CMat) -> ChainState {
        let f = &self.c * v * &self.c_inv - v;
        let b = &self.c * dv * &self.c_inv + dv - &f * &f;
        ChainState { f, b }
    }

    /// The potential `U = 2V'` of (FB).
    pub fn potential(&self, dv: &CMat) -> CMat {
        dv * Complex64::new(2.0, 0.0)
    }

    /// Pack (V, V') into a real vector.
    pub fn pack(v: &CMat, dv: &CMat) -> Vec<f64> {
        ChainState {
            f: v.clone(),
            b: dv.clone(),
        }
        .pack()
    }

    /// Unpack (V, V'): `y` must have 4d² entries ([`crate::chain::ChainError::PackedLength`]
    /// otherwise).
    pub fn try_unpack(&self, y: &[f64]) -> Result<(CMat, CMat), crate::chain::ChainError> {
        let s = ChainState::try_unpack(self.dim(), y)?;
        Ok((s.f, s.b))
    }

    /// [`VChain::try_unpack`] for a state of the right length.
    pub(crate) fn unpack(&self, y: &[f64]) -> (CMat, CMat) {
        let s = ChainState::unpack(self.dim(), y);
        (s.f, s.b)
    }
}

impl OdeSystem for VChain {
    fn dim(&self) -> usize {
        4 * self.c.nrows() * self.c.nrows()
    }

    fn rhs(&mut self, _x: f64, y: &[f64], dy: &mut [f64]) {
        let (v, dv) = self.unpack(y);
        let ddv = self.second_derivative(&v, &dv);
        dy.copy_from_slice(&VChain::pack(&dv, &ddv));
    }
}

//! Theorem 3 both ways: any 2×2 chain (fbtop) brought to the normal forms (a), (b) (or the
//! scalar case), and the chain rebuilt from a Painlevé IV or XXXIV solution.
//!
//! **Normal forms** ([`NormalForm`]). (fbtop) keeps its form under `C → kSCS⁻¹`,
//! `F → SFS⁻¹`, `B → SBS⁻¹ + βI` (both sides scale by k; βI commutes with C), with the same α
//! and x. The trace of B is constant (`tr B' = tr[B, F] = 0`), so β = −tr B/2 makes B
//! traceless as in the proof. For distinct eigenvalues c₁ ≠ c₂ of C, S diagonalises C and
//! `k = 2/(c₁ + c₂)` gives `diag(1 + γ, 1 − γ)`, `γ = (c₁ − c₂)/(c₁ + c₂)` (case (a); (nondeg)
//! excludes c₁ + c₂ = 0 and an invertible C excludes γ = ±1). For a double eigenvalue c with
//! one eigenvector v, `(C − c)w = v` gives `T = [v, w]` with `T⁻¹CT = [[c, 1], [0, c]]`; then
//! `k = 1/c` and `D = diag(c, 1)` give `[[1, 1], [0, 1]]` (case (b)). `C = cI` is the scalar
//! case: `F' = αI`, `F = αxI + F₀` and `B' = [B, F₀]`, `B = e^{−F₀x}B₀e^{F₀x}`
//! ([`scalar_solution`]).
//!
//! **Painlevé → chain.** Case (a) ([`CaseA::rebuild`]): from a point (z, y, y') of P-IV,
//! `X = (αγ)^{1/2}z`, `g₂ = (α/γ)^{1/2}y`, `g₂' = αy'`; then (sys1) and the integrals give
//! `b₁ = (g₂' + 2Xg₂ + γg₂²)/2`, `h = c₃ + γb₁`, `g₃ = (c₄ − b₁²)/(g₂h)`, and with f₂ from its
//! quadrature `f₂' = γ(2(αx + c₁) + g₂)f₂` ([`PivFlow`] carries it): `f₃ = h/f₂`,
//! `b₂ = g₂f₂`, `b₃ = g₃f₃`, `f₁,₄ = (αx + c₁) ± c₂`. Case (b) ([`CaseB::rebuild`]): from a
//! point of (Pain), `b₃`, `b₃'` and `X = −(κ²z + c₄)/(2c₂)`; c₅ is linear in g (the g² terms
//! cancel), `2αg = c₂X² + c₂c₃/b₃ − b₃'²/(4c₂b₃) + Xb₃ + (c₄ + b₃)b₃/(2c₂) − c₅`; then
//! `b₁ = (gb₃ − b₃'/2)/c₂`, `b₂ = (c₃ − b₁²)/b₃`, `f₂ = (c₄ + b₃ − 2g²)/(2c₂)`, `f₁,₄ = X ± g`,
//! `f₃ = c₂`.

use super::{check_state, finite, p34_rhs, piv_rhs, CaseA, CaseAIntegrals, CaseB, CaseBIntegrals};
use super::{PainleveError, PainlevePoint, C64};
use crate::chain::ChainState;
use crate::linalg::CMat;
use crate::ode::OdeSystem;

/// Which normal form of Theorem 3 a 2×2 C has.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NormalCase {
    /// `C = cI`.
    Scalar {
        /// The eigenvalue c.
        c: C64,
    },
    /// Case (a): `diag(1 + γ, 1 − γ)`.
    Diagonal {
        /// γ.
        gamma: C64,
    },
    /// Case (b): `[[1, 1], [0, 1]]`.
    Jordan,
}

/// The change `C → kSCS⁻¹`, `F → SFS⁻¹`, `B → SBS⁻¹ − (tr B/2)I` to a normal form.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalForm {
    /// The case.
    pub case: NormalCase,
    /// The conjugation S.
    pub s: CMat,
    /// S⁻¹.
    pub s_inv: CMat,
    /// The scale k.
    pub k: C64,
}

/// Relative gap `|c₁ − c₂| / ‖C‖` below which the two eigenvalues of C count as one. Rounding
/// splits a double eigenvalue of a Jordan block by ~√ε‖C‖ ≈ 1.5e-8‖C‖, so the threshold sits
/// well above that; a C with a smaller true gap δ is put in the form (b) or the scalar case
/// with an error of order δ² (≤ 1e-12).
pub const EIGENVALUE_GAP: f64 = 1e-6;

impl NormalForm {
    /// The normal form of a 2×2 C (finite, invertible, with c₁ + c₂ ≠ 0 (nondeg)).
    pub fn of(c: &CMat) -> Result<Self, PainleveError> {
        if c.nrows() != 2 || c.ncols() != 2 {
            return Err(PainleveError::NotTwoByTwo {
                name: "C",
                rows: c.nrows(),
                cols: c.ncols(),
            });
        }
        for z in c.iter() {
            finite(*z, "C")?;
        }
        let tr = c[(0, 0)] + c[(1, 1)];
        let det = c[(0, 0)] * c[(1, 1)] - c[(0, 1)] * c[(1, 0)];
        let scale = c.norm();
        if det.norm() <= 1e-14 * scale * scale {
            return Err(PainleveError::Degenerate("det C"));
        }
        if tr.norm() <= 1e-14 * scale {
            return Err(PainleveError::Degenerate("c1 + c2 (nondeg)"));
        }
        let disc = (tr * tr - 4.0 * det).sqrt();
        let (c1, c2) = ((tr + disc) / 2.0, (tr - disc) / 2.0);
        let id = CMat::identity(2, 2);
        if disc.norm() > EIGENVALUE_GAP * scale {
            // eigenvectors of C for c1, c2: columns of T, S = T⁻¹
            let t = CMat::from_columns(&[eigvec(c, c1), eigvec(c, c2)]);
            let s = t
                .clone()
                .try_inverse()
                .ok_or(PainleveError::Degenerate("the eigenvectors of C"))?;
            let k = 2.0 / (c1 + c2);
            return Ok(NormalForm {
                case: NormalCase::Diagonal {
                    gamma: (c1 - c2) / (c1 + c2),
                },
                s,
                s_inv: t,
                k,
            });
        }
        let cc = tr / 2.0;
        let n = c - &id * cc;
        if n.norm() <= EIGENVALUE_GAP * scale {
            return Ok(NormalForm {
                case: NormalCase::Scalar { c: cc },
                s: id.clone(),
                s_inv: id,
                k: C64::new(1.0, 0.0),
            });
        }
        // a Jordan block: N = C − c is nilpotent of rank one; v spans its range, N w = v
        let (v, w) = if n.column(0).norm() >= n.column(1).norm() {
            // N e₁ = n₁ ≠ 0 and N n₁ = 0 (N² = 0)
            (
                n.column(0).into_owned(),
                CMat::identity(2, 2).column(0).into_owned(),
            )
        } else {
            (
                n.column(1).into_owned(),
                CMat::identity(2, 2).column(1).into_owned(),
            )
        };
        let t = CMat::from_columns(&[v, w]);
        let t_inv = t
            .clone()
            .try_inverse()
            .ok_or(PainleveError::Degenerate("the Jordan basis of C"))?;
        // T⁻¹CT = [[c, 1], [0, c]]; scaled by 1/c: [[1, 1/c], [0, 1]]; D = diag(c, 1) → [[1, 1], [0, 1]]
        let mut dm = CMat::identity(2, 2);
        dm[(0, 0)] = cc;
        let mut dm_inv = CMat::identity(2, 2);
        dm_inv[(0, 0)] = 1.0 / cc;
        Ok(NormalForm {
            case: NormalCase::Jordan,
            s: &dm * t_inv,
            s_inv: t * dm_inv,
            k: 1.0 / cc,
        })
    }

    /// The normal C, `kSCS⁻¹`.
    pub fn c_normal(&self, c: &CMat) -> CMat {
        &self.s * c * &self.s_inv * self.k
    }

    /// A state in the normal variables: `(SFS⁻¹, SBS⁻¹ − (tr B/2)I)` (2×2 finite states only).
    pub fn apply(&self, st: &ChainState) -> Result<ChainState, PainleveError> {
        check_state(st)?;
        traceless(&ChainState {
            f: &self.s * &st.f * &self.s_inv,
            b: &self.s * &st.b * &self.s_inv,
        })
    }

    /// Back to the original variables, restoring the trace `tr_b` of B.
    pub fn undo(&self, st: &ChainState, tr_b: C64) -> Result<ChainState, PainleveError> {
        check_state(st)?;
        let b = &st.b + CMat::identity(2, 2) * (tr_b / 2.0);
        Ok(ChainState {
            f: &self.s_inv * &st.f * &self.s,
            b: &self.s_inv * b * &self.s,
        })
    }
}

/// The state with B made traceless, `(F, B − (tr B/2)I)`: the trace of B drops out of
/// (fbtop), and the reductions of section 5 take B traceless.
pub fn traceless(s: &ChainState) -> Result<ChainState, PainleveError> {
    check_state(s)?;
    let h = (s.b[(0, 0)] + s.b[(1, 1)]) / 2.0;
    Ok(ChainState {
        f: s.f.clone(),
        b: &s.b - CMat::identity(2, 2) * h,
    })
}

/// A unit eigenvector of a 2×2 matrix for the eigenvalue `ev`.
fn eigvec(c: &CMat, ev: C64) -> nalgebra::DVector<C64> {
    let (a, b) = (c[(0, 0)] - ev, c[(0, 1)]);
    let (cc, d) = (c[(1, 0)], c[(1, 1)] - ev);
    // (a b; c d) v = 0: take the row of larger size
    let v = if a.norm() + b.norm() >= cc.norm() + d.norm() {
        nalgebra::DVector::from_vec(vec![-b, a])
    } else {
        nalgebra::DVector::from_vec(vec![-d, cc])
    };
    let n = v.norm();
    v / C64::new(n, 0.0)
}

/// The scalar case `C = cI`: `F = F₀ + αxI`, `B = e^{−F₀x}B₀e^{F₀x}`.
pub fn scalar_solution(s0: &ChainState, alpha: C64, x: f64) -> Result<ChainState, PainleveError> {
    check_state(s0)?;
    finite(alpha, "alpha")?;
    let e = crate::ode::magnus::expm(&(&s0.f * C64::new(x, 0.0)));
    let e_inv = crate::ode::magnus::expm(&(&s0.f * C64::new(-x, 0.0)));
    Ok(ChainState {
        f: &s0.f + CMat::identity(2, 2) * (alpha * x),
        b: &e_inv * &s0.b * &e,
    })
}

fn state(f: [C64; 4], b: [C64; 3]) -> ChainState {
    let mut fm = CMat::zeros(2, 2);
    fm[(0, 0)] = f[0];
    fm[(0, 1)] = f[1];
    fm[(1, 0)] = f[2];
    fm[(1, 1)] = f[3];
    let mut bm = CMat::zeros(2, 2);
    bm[(0, 0)] = b[0];
    bm[(0, 1)] = b[1];
    bm[(1, 0)] = b[2];
    bm[(1, 1)] = -b[0];
    ChainState { f: fm, b: bm }
}

impl CaseA {
    /// `dz/dx = (αγ)^{1/2}` on the branch of [`CaseA::painleve_point`].
    pub fn dz_dx(&self) -> C64 {
        self.alpha * (self.gamma / self.alpha).sqrt()
    }

    /// The chain state (traceless B) from a P-IV point (z, y, y'), the integrals c₂, c₃, c₄
    /// and f₂ (see the module documentation). Needs α ≠ 0, g₂ ≠ 0 and h ≠ 0.
    pub fn rebuild(
        &self,
        p: &PainlevePoint,
        i: &CaseAIntegrals,
        f2: C64,
    ) -> Result<ChainState, PainleveError> {
        let (a, g) = (self.alpha, self.gamma);
        let sg = (g / a).sqrt();
        let x_var = p.z * self.dz_dx();
        let g2 = super::nonzero(p.y / sg, "g2")?;
        let dg2 = p.dy * a;
        let b1 = (dg2 + 2.0 * x_var * g2 + g * g2 * g2) / 2.0;
        let h = super::nonzero(i.c3 + g * b1, "h = f2 f3")?;
        let g3 = (i.c4 - b1 * b1) / (g2 * h);
        let f2 = super::nonzero(f2, "f2")?;
        let f3 = h / f2;
        let ax_c1 = (x_var - i.c2) / g;
        Ok(state(
            [ax_c1 + i.c2, f2, f3, ax_c1 - i.c2],
            [b1, g2 * f2, g3 * f3],
        ))
    }
}

impl CaseB {
    /// `dz/dx = −2αc₂/κ²`, `κ = (2αc₂)^{1/3}` (principal), as in [`CaseB::painleve_point`].
    pub fn dz_dx(&self, c2: C64) -> C64 {
        let kappa = (2.0 * self.alpha * c2).powf(1.0 / 3.0);
        -2.0 * self.alpha * c2 / (kappa * kappa)
    }

    /// The chain state (traceless B) from a (Pain) point (z, y, y'), the integrals and the
    /// branch `sqrt_c3` of √c₃ used for the point (see the module documentation). Needs
    /// α ≠ 0, c₂ ≠ 0, b₃ ≠ 0.
    pub fn rebuild(
        &self,
        p: &PainlevePoint,
        i: &CaseBIntegrals,
        sqrt_c3: C64,
    ) -> Result<ChainState, PainleveError> {
        let a = super::nonzero(self.alpha, "alpha")?;
        let c2 = super::nonzero(i.c2, "c2 = f3")?;
        let kappa = (2.0 * a * c2).powf(1.0 / 3.0);
        let k2 = kappa * kappa;
        let amp = a / (sqrt_c3 * k2);
        let dz = self.dz_dx(c2);
        let b3 = super::nonzero(p.y / amp, "b3")?;
        let db3 = p.dy * dz / amp;
        let x_var = -(p.z * k2 + i.c4) / (2.0 * c2);
        let g = (c2 * x_var * x_var + c2 * i.c3 / b3 - db3 * db3 / (4.0 * c2 * b3)
            + x_var * b3
            + (i.c4 + b3) * b3 / (2.0 * c2)
            - i.c5)
            / (2.0 * a);
        let b1 = (g * b3 - db3 / 2.0) / c2;
        let b2 = (i.c3 - b1 * b1) / b3;
        let f2 = (i.c4 + b3 - 2.0 * g * g) / (2.0 * c2);
        Ok(state([x_var + g, f2, c2, x_var - g], [b1, b2, b3]))
    }
}

/// P-IV of case (a) as a system in x along `z = z₀ + (αγ)^{1/2}x`, with the quadrature for
/// f₂: the state is (y, dy/dz, ln f₂) as (re, im) pairs.
#[derive(Debug, Clone, Copy)]
pub struct PivFlow {
    case: CaseA,
    i: CaseAIntegrals,
    z0: C64,
    ax_c1_0: C64,
}

impl PivFlow {
    /// The flow through the P-IV point of a chain state, with the state's integrals.
    pub fn new(case: CaseA, s: &ChainState) -> Result<(Self, Vec<f64>), PainleveError> {
        let p = case.painleve_point(s)?;
        let i = case.integrals(s)?;
        let v = case.reduce(s)?;
        let lf = v.f2.ln();
        let flow = PivFlow {
            case,
            i,
            z0: p.z,
            ax_c1_0: v.ax_c1,
        };
        Ok((flow, vec![p.y.re, p.y.im, p.dy.re, p.dy.im, lf.re, lf.im]))
    }

    /// The chain state at x from a state of the flow.
    pub fn chain_state(&self, x: f64, y: &[f64]) -> Result<ChainState, PainleveError> {
        let r = self.case.dz_dx();
        let p = PainlevePoint {
            z: self.z0 + r * x,
            y: C64::new(y[0], y[1]),
            dy: C64::new(y[2], y[3]),
            d2y: C64::new(f64::NAN, 0.0),
        };
        self.case.rebuild(&p, &self.i, C64::new(y[4], y[5]).exp())
    }
}

impl OdeSystem for PivFlow {
    fn dim(&self) -> usize {
        6
    }

    fn rhs(&mut self, x: f64, y: &[f64], dy: &mut [f64]) {
        let (a, g) = (self.case.alpha, self.case.gamma);
        let r = self.case.dz_dx();
        let z = self.z0 + r * x;
        let (yy, yz) = (C64::new(y[0], y[1]), C64::new(y[2], y[3]));
        let yzz = piv_rhs(z, yy, yz, a, g, self.i.c3, self.i.c4);
        let g2 = yy / (g / a).sqrt();
        let dlf = g * (2.0 * (self.ax_c1_0 + a * x) + g2);
        for (k, v) in [yz * r, yzz * r, dlf].into_iter().enumerate() {
            dy[2 * k] = v.re;
            dy[2 * k + 1] = v.im;
        }
    }
}

/// (Pain) of case (b) as a system in x along `z = z₀ + (dz/dx)x`: state (y, dy/dz) as
/// (re, im) pairs.
#[derive(Debug, Clone, Copy)]
pub struct P34Flow {
    case: CaseB,
    i: CaseBIntegrals,
    sqrt_c3: C64,
    z0: C64,
}

impl P34Flow {
    /// The flow through the (Pain) point of a chain state.
    pub fn new(case: CaseB, s: &ChainState) -> Result<(Self, Vec<f64>), PainleveError> {
        let (p, sqrt_c3) = case.painleve_point(s)?;
        let i = case.integrals(s)?;
        Ok((
            P34Flow {
                case,
                i,
                sqrt_c3,
                z0: p.z,
            },
            vec![p.y.re, p.y.im, p.dy.re, p.dy.im],
        ))
    }

    /// The chain state at x from a state of the flow.
    pub fn chain_state(&self, x: f64, y: &[f64]) -> Result<ChainState, PainleveError> {
        let p = PainlevePoint {
            z: self.z0 + self.case.dz_dx(self.i.c2) * x,
            y: C64::new(y[0], y[1]),
            dy: C64::new(y[2], y[3]),
            d2y: C64::new(f64::NAN, 0.0),
        };
        self.case.rebuild(&p, &self.i, self.sqrt_c3)
    }
}

impl OdeSystem for P34Flow {
    fn dim(&self) -> usize {
        4
    }

    fn rhs(&mut self, x: f64, y: &[f64], dy: &mut [f64]) {
        let r = self.case.dz_dx(self.i.c2);
        let z = self.z0 + r * x;
        let (yy, yz) = (C64::new(y[0], y[1]), C64::new(y[2], y[3]));
        let yzz = p34_rhs(z, yy, yz, self.case.alpha, self.sqrt_c3);
        for (k, v) in [yz * r, yzz * r].into_iter().enumerate() {
            dy[2 * k] = v.re;
            dy[2 * k + 1] = v.im;
        }
    }
}

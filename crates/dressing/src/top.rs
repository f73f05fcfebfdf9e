//! The rigid body about its centre of mass in a quadratic potential, in any dimension d:
//! the Euler equations on so(d) ⋉ Sym(d) (Bog2),
//!
//! ```text
//! M' = [M, Ω] − [P, J],   P' = [P, Ω],   M = JΩ + ΩJ,                      (Bog2)
//! ```
//!
//! with J = diag(J_1, …, J_d) fixed, Ω ∈ so(d) and P ∈ Sym(d). The reduction (redtop)
//! `F = Ω, B = P, C = J` maps it into the dressing chain (fbtop) with α = 0
//! ([`Top::to_chain`]), and the body frame g ∈ SO(d) can be carried along: `g' = gΩ`
//! (Ω is the angular velocity in the body, (Lagran): with g(0) = I the space-frame matrix
//! `gPgᵀ` stays equal to P(0), and φ = gᵀ solves φ' = −Ωφ of (phiB); the sentence
//! "ġ = Ωg" in the proof of Theorem 2 is a slip, docs/errata.md).
//!
//! The packed state holds coordinates, not full matrices, so that skew-symmetry of Ω and
//! symmetry of P hold exactly: the entries `Ω_ij` (i < j) row by row, then `P_ij` (i ≤ j)
//! row by row, then, if the frame is carried, the d² entries of g row-major.

use crate::chain::ChainState;
use crate::linalg::CMat;
use crate::ode::OdeSystem;
use nalgebra::DMatrix;
use num_complex::Complex64;

/// Real d×d matrices.
pub type RMat = DMatrix<f64>;

/// Errors in setting up a top or its state.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TopError {
    /// A matrix or vector has the wrong size.
    #[error("{name} has size {rows}×{cols}, expected {d}×{d} (d = {d} from J)")]
    Shape {
        /// Name of the offending matrix.
        name: &'static str,
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
        /// The dimension set by J.
        d: usize,
    },
    /// An entry is not finite.
    #[error("{0} has an entry that is not a finite number")]
    NonFinite(&'static str),
    /// Ω is not skew-symmetric.
    #[error(
        "Omega must be skew-symmetric (Omega in so(d)), but Omega[{i}][{j}] = {a} and \
         Omega[{j}][{i}] = {b} (indices from 1)"
    )]
    NotSkew {
        /// Row (1-based).
        i: usize,
        /// Column (1-based).
        j: usize,
        /// Ω_ij.
        a: f64,
        /// Ω_ji.
        b: f64,
    },
    /// P is not symmetric.
    #[error(
        "P must be symmetric (P in Sym(d)), but P[{i}][{j}] = {a} and P[{j}][{i}] = {b} \
         (indices from 1)"
    )]
    NotSymmetric {
        /// Row (1-based).
        i: usize,
        /// Column (1-based).
        j: usize,
        /// P_ij.
        a: f64,
        /// P_ji.
        b: f64,
    },
    /// J_i + J_j = 0: Ω cannot be recovered from M = JΩ + ΩJ ((nondeg) for C = J).
    #[error(
        "J_{i} + J_{j} = {sum}: Omega cannot be recovered from M = J Omega + Omega J \
         (the condition (nondeg) for C = J); the entries of J must not be zero or opposite"
    )]
    Degenerate {
        /// Index (1-based).
        i: usize,
        /// Index (1-based).
        j: usize,
        /// J_i + J_j.
        sum: f64,
    },
    /// The dimension is zero.
    #[error("J is empty: the dimension d must be at least 1")]
    Empty,
    /// A packed state of the wrong length.
    #[error("a packed state of this top has {expected} entries, found {got}")]
    PackedLength {
        /// The length of a packed state.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// The body frame g is not a rotation (g ∈ SO(d): gᵀg = I, det g = 1).
    #[error(
        "the body frame g must be a rotation (gᵀg = I and det g = 1, g in SO(d)): the largest \
         entry of gᵀg − I is {deviation:.3e} (at most {tol:e} allowed; write the entries to \
         full precision) and det g = {det:.6}"
    )]
    NotRotation {
        /// The largest entry of |gᵀg − I|.
        deviation: f64,
        /// The tolerance on it.
        tol: f64,
        /// det g.
        det: f64,
    },
}

/// A state of the top: Ω ∈ so(d), P ∈ Sym(d), and optionally the body frame g ∈ SO(d).
#[derive(Debug, Clone, PartialEq)]
pub struct TopState {
    /// Angular velocity Ω (skew-symmetric).
    pub omega: RMat,
    /// The symmetric matrix P of the potential.
    pub p: RMat,
    /// The body frame g, if carried (`g' = gΩ`: `gPgᵀ` and `gMgᵀ + ∫ g[P, J]gᵀ` are the
    /// space-frame P and angular momentum).
    pub g: Option<RMat>,
}

fn check_matrix(a: &RMat, name: &'static str, d: usize) -> Result<(), TopError> {
    if a.nrows() != d || a.ncols() != d {
        return Err(TopError::Shape {
            name,
            rows: a.nrows(),
            cols: a.ncols(),
            d,
        });
    }
    if a.iter().any(|v| !v.is_finite()) {
        return Err(TopError::NonFinite(name));
    }
    Ok(())
}

/// How far from orthogonal an initial body frame may be: `max |gᵀg − I| ≤ 1e-9` (entries
/// written to ten digits or more).
pub const FRAME_TOLERANCE: f64 = 1e-9;

/// Tolerance for (skew-)symmetry of user input: a few ulps of the largest entry, so that
/// decimal input such as 0.1 / −0.1 (exact negations) passes and real mistakes do not.
fn sym_tol(a: &RMat) -> f64 {
    8.0 * f64::EPSILON * a.amax()
}

/// The top (Bog2) with J = diag(J_1, …, J_d).
#[derive(Debug, Clone)]
pub struct Top {
    j: Vec<f64>,
    with_frame: bool,
    m: RMat,
    dm: RMat,
    omega: RMat,
    p: RMat,
    dp: RMat,
    g: RMat,
    dg: RMat,
}

impl Top {
    /// Set up (Bog2) for the diagonal entries of J; `with_frame` carries g ∈ SO(d) along.
    pub fn new(j: Vec<f64>, with_frame: bool) -> Result<Self, TopError> {
        let d = j.len();
        if d == 0 {
            return Err(TopError::Empty);
        }
        if j.iter().any(|v| !v.is_finite()) {
            return Err(TopError::NonFinite("J"));
        }
        let scale = j.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for a in 0..d {
            for b in a..d {
                let sum = j[a] + j[b];
                if sum.abs() <= 8.0 * f64::EPSILON * scale || sum == 0.0 {
                    return Err(TopError::Degenerate {
                        i: a + 1,
                        j: b + 1,
                        sum,
                    });
                }
            }
        }
        let z = RMat::zeros(d, d);
        Ok(Top {
            j,
            with_frame,
            m: z.clone(),
            dm: z.clone(),
            omega: z.clone(),
            p: z.clone(),
            dp: z.clone(),
            g: z.clone(),
            dg: z,
        })
    }

    /// The dimension d.
    pub fn dim(&self) -> usize {
        self.j.len()
    }

    /// The diagonal of J.
    pub fn j(&self) -> &[f64] {
        &self.j
    }

    /// Whether the body frame g is part of the state.
    pub fn with_frame(&self) -> bool {
        self.with_frame
    }

    /// Check a state: sizes, finiteness, Ω skew, P symmetric (to a few ulps).
    pub fn check_state(&self, s: &TopState) -> Result<(), TopError> {
        let d = self.dim();
        check_matrix(&s.omega, "Omega", d)?;
        check_matrix(&s.p, "P", d)?;
        let tol = sym_tol(&s.omega);
        for i in 0..d {
            for k in i..d {
                let (a, b) = (s.omega[(i, k)], s.omega[(k, i)]);
                if (a + b).abs() > tol {
                    return Err(TopError::NotSkew {
                        i: i + 1,
                        j: k + 1,
                        a,
                        b,
                    });
                }
            }
        }
        let tol = sym_tol(&s.p);
        for i in 0..d {
            for k in i + 1..d {
                let (a, b) = (s.p[(i, k)], s.p[(k, i)]);
                if (a - b).abs() > tol {
                    return Err(TopError::NotSymmetric {
                        i: i + 1,
                        j: k + 1,
                        a,
                        b,
                    });
                }
            }
        }
        if let Some(g) = &s.g {
            check_matrix(g, "g", d)?;
            // the frame is carried as a rotation (g' = gΩ keeps gᵀg = I): a g off SO(d)
            // by more than the rounding of entries written to 16 digits makes gPgᵀ and the
            // space-frame quantities wrong by as much
            let tol = FRAME_TOLERANCE;
            let deviation = (g.transpose() * g - RMat::identity(d, d)).amax();
            let det = g.determinant();
            if !(deviation <= tol && det > 0.0) {
                return Err(TopError::NotRotation {
                    deviation,
                    tol,
                    det,
                });
            }
        }
        Ok(())
    }

    /// Length of the packed state.
    pub fn packed_len(&self) -> usize {
        let d = self.dim();
        d * (d - 1) / 2 + d * (d + 1) / 2 + if self.with_frame { d * d } else { 0 }
    }

    /// Pack a state of (Bog2) into coordinates (Ω_ij for i < j, P_ij for i ≤ j, then g).
    /// If the frame is carried and `s.g` is `None`, g starts at the identity.
    ///
    /// # Panics
    /// If Ω, P or g is not d×d; [`Top::try_pack`] returns the error instead.
    pub fn pack(&self, s: &TopState) -> Vec<f64> {
        let d = self.dim();
        let mut y = Vec::with_capacity(self.packed_len());
        for i in 0..d {
            for k in i + 1..d {
                y.push(0.5 * (s.omega[(i, k)] - s.omega[(k, i)]));
            }
        }
        for i in 0..d {
            for k in i..d {
                y.push(0.5 * (s.p[(i, k)] + s.p[(k, i)]));
            }
        }
        if self.with_frame {
            let g = s.g.clone().unwrap_or_else(|| RMat::identity(d, d));
            for i in 0..d {
                for k in 0..d {
                    y.push(g[(i, k)]);
                }
            }
        }
        y
    }

    /// [`Top::pack`] of a state of (Bog2) whose shapes are checked first: Ω, P and g (if
    /// given) must be d×d ([`TopError::Shape`] otherwise).
    pub fn try_pack(&self, s: &TopState) -> Result<Vec<f64>, TopError> {
        let d = self.dim();
        for (m, name) in [
            (Some(&s.omega), "Omega"),
            (Some(&s.p), "P"),
            (s.g.as_ref(), "g"),
        ] {
            if let Some(m) = m.filter(|m| m.nrows() != d || m.ncols() != d) {
                return Err(TopError::Shape {
                    name,
                    rows: m.nrows(),
                    cols: m.ncols(),
                    d,
                });
            }
        }
        Ok(self.pack(s))
    }

    /// Inverse of [`Top::pack`]: `y` must have [`Top::packed_len`] entries
    /// ([`TopError::PackedLength`] otherwise).
    pub fn try_unpack(&self, y: &[f64]) -> Result<TopState, TopError> {
        let expected = self.packed_len();
        if y.len() != expected {
            return Err(TopError::PackedLength {
                expected,
                got: y.len(),
            });
        }
        Ok(self.unpack(y))
    }

    /// [`Top::try_unpack`] for a `y` of the right length (packed by the crate).
    pub(crate) fn unpack(&self, y: &[f64]) -> TopState {
        let d = self.dim();
        let mut omega = RMat::zeros(d, d);
        let mut p = RMat::zeros(d, d);
        let mut g = RMat::zeros(d, d);
        unpack_coords(d, y, &mut omega, &mut p);
        let g = if self.with_frame {
            let off = d * d;
            for i in 0..d {
                for k in 0..d {
                    g[(i, k)] = y[off + i * d + k];
                }
            }
            Some(g)
        } else {
            None
        };
        TopState { omega, p, g }
    }

    /// M = JΩ + ΩJ, i.e. M_ij = (J_i + J_j) Ω_ij (Bog2).
    pub fn momentum(&self, omega: &RMat) -> RMat {
        let d = self.dim();
        RMat::from_fn(d, d, |i, k| (self.j[i] + self.j[k]) * omega[(i, k)])
    }

    /// Derivatives (Ω', P', g') of (Bog2) at a state, with `g' = gΩ`.
    pub fn derivative(&self, s: &TopState) -> TopState {
        let m = self.momentum(&s.omega);
        let dm = &m * &s.omega - &s.omega * &m - (&s.p * self.jmat() - self.jmat() * &s.p);
        let d = self.dim();
        let domega = RMat::from_fn(d, d, |i, k| dm[(i, k)] / (self.j[i] + self.j[k]));
        let dp = &s.p * &s.omega - &s.omega * &s.p;
        let dg = s.g.as_ref().map(|g| g * &s.omega);
        TopState {
            omega: domega,
            p: dp,
            g: dg,
        }
    }

    /// J as a matrix.
    pub fn jmat(&self) -> RMat {
        RMat::from_diagonal(&nalgebra::DVector::from_vec(self.j.clone()))
    }

    /// The Hamiltonian `H = ½ tr MΩ − tr PJ` (after (Bog2)). Note ½ tr MΩ ≤ 0.
    pub fn hamiltonian(&self, s: &TopState) -> f64 {
        let m = self.momentum(&s.omega);
        0.5 * (&m * &s.omega).trace() - (&s.p * self.jmat()).trace()
    }

    /// Sum of the absolute values of the two terms of H: the scale of its round-off.
    pub fn hamiltonian_scale(&self, s: &TopState) -> f64 {
        let m = self.momentum(&s.omega);
        0.5 * (&m * &s.omega).trace().abs() + (&s.p * self.jmat()).trace().abs()
    }

    /// The Casimirs `tr P^k`, k = 1..d, of so(d) ⋉ Sym(d).
    pub fn casimirs(&self, s: &TopState) -> Vec<f64> {
        let d = self.dim();
        let mut pk = RMat::identity(d, d);
        (1..=d)
            .map(|_| {
                pk = &pk * &s.p;
                pk.trace()
            })
            .collect()
    }

    /// The reduction (redtop): `C = J`, `F = Ω`, `B = P` as a state of (fbtop) with α = 0.
    pub fn to_chain(&self, s: &TopState) -> (CMat, ChainState) {
        let c = self.jmat().map(|v| Complex64::new(v, 0.0));
        let f = s.omega.map(|v| Complex64::new(v, 0.0));
        let b = s.p.map(|v| Complex64::new(v, 0.0));
        (c, ChainState { f, b })
    }

    /// Orthogonality defect ‖gᵀg − I‖_F of the body frame.
    pub fn frame_defect(g: &RMat) -> f64 {
        let d = g.nrows();
        (g.transpose() * g - RMat::identity(d, d)).norm()
    }
}

fn unpack_coords(d: usize, y: &[f64], omega: &mut RMat, p: &mut RMat) {
    let mut n = 0;
    for i in 0..d {
        omega[(i, i)] = 0.0;
        for k in i + 1..d {
            omega[(i, k)] = y[n];
            omega[(k, i)] = -y[n];
            n += 1;
        }
    }
    for i in 0..d {
        for k in i..d {
            p[(i, k)] = y[n];
            p[(k, i)] = y[n];
            n += 1;
        }
    }
}

/// (Bog2) for a fixed small d on stack arrays (no heap, loops the compiler unrolls): the same
/// formulas as the general path, so the two agree to rounding (tested).
#[inline]
#[allow(clippy::needless_range_loop)] // index loops over fixed D, unrolled by the compiler
fn rhs_fixed<const D: usize>(j: &[f64], with_frame: bool, y: &[f64], dy: &mut [f64]) {
    let mut jj = [0.0; D];
    jj.copy_from_slice(&j[..D]);
    // Ω and P take d(d − 1)/2 + d(d + 1)/2 = d² coordinates: with these lengths fixed, every
    // index below is a constant after unrolling and no bounds check is left
    let (yc, dyc) = (&y[..D * D], &mut dy[..D * D]);
    let mut om = [[0.0; D]; D];
    let mut p = [[0.0; D]; D];
    let mut n = 0;
    for i in 0..D {
        for k in i + 1..D {
            om[i][k] = yc[n];
            om[k][i] = -yc[n];
            n += 1;
        }
    }
    for i in 0..D {
        for k in i..D {
            p[i][k] = yc[n];
            p[k][i] = yc[n];
            n += 1;
        }
    }
    let mut m = [[0.0; D]; D];
    for i in 0..D {
        for k in 0..D {
            m[i][k] = (jj[i] + jj[k]) * om[i][k];
        }
    }
    let mut n = 0;
    for i in 0..D {
        for k in i + 1..D {
            // (MΩ − ΩM)_ik − P_ik (J_k − J_i)
            let mut dm = 0.0;
            for l in 0..D {
                dm += m[i][l] * om[l][k];
            }
            for l in 0..D {
                dm -= om[i][l] * m[l][k];
            }
            let dmik = dm - p[i][k] * (jj[k] - jj[i]);
            dyc[n] = dmik / (jj[i] + jj[k]);
            n += 1;
        }
    }
    for i in 0..D {
        for k in i..D {
            let mut dp = 0.0;
            for l in 0..D {
                dp += p[i][l] * om[l][k];
            }
            for l in 0..D {
                dp -= om[i][l] * p[l][k];
            }
            dyc[n] = dp;
            n += 1;
        }
    }
    if with_frame {
        let off = n;
        for i in 0..D {
            for k in 0..D {
                let mut dg = 0.0;
                for l in 0..D {
                    dg += y[off + i * D + l] * om[l][k];
                }
                dy[off + i * D + k] = dg;
            }
        }
    }
}

impl OdeSystem for Top {
    fn dim(&self) -> usize {
        self.packed_len()
    }

    fn rhs(&mut self, _x: f64, y: &[f64], dy: &mut [f64]) {
        let d = self.j.len();
        match d {
            2 => return rhs_fixed::<2>(&self.j, self.with_frame, y, dy),
            3 => return rhs_fixed::<3>(&self.j, self.with_frame, y, dy),
            4 => return rhs_fixed::<4>(&self.j, self.with_frame, y, dy),
            _ => {}
        }
        unpack_coords(d, y, &mut self.omega, &mut self.p);
        for i in 0..d {
            for k in 0..d {
                self.m[(i, k)] = (self.j[i] + self.j[k]) * self.omega[(i, k)];
            }
        }
        // dm = MΩ − ΩM (the potential term −[P, J] is added entrywise below)
        self.dm.gemm(1.0, &self.m, &self.omega, 0.0);
        self.dm.gemm(-1.0, &self.omega, &self.m, 1.0);
        self.dp.gemm(1.0, &self.p, &self.omega, 0.0);
        self.dp.gemm(-1.0, &self.omega, &self.p, 1.0);
        let mut n = 0;
        for i in 0..d {
            for k in i + 1..d {
                // −[P, J]_ik = −P_ik (J_k − J_i)
                let dmik = self.dm[(i, k)] - self.p[(i, k)] * (self.j[k] - self.j[i]);
                dy[n] = dmik / (self.j[i] + self.j[k]);
                n += 1;
            }
        }
        for i in 0..d {
            for k in i..d {
                dy[n] = self.dp[(i, k)];
                n += 1;
            }
        }
        if self.with_frame {
            let off = n;
            for i in 0..d {
                for k in 0..d {
                    self.g[(i, k)] = y[off + i * d + k];
                }
            }
            self.dg.gemm(1.0, &self.g, &self.omega, 0.0);
            for i in 0..d {
                for k in 0..d {
                    dy[off + i * d + k] = self.dg[(i, k)];
                }
            }
        }
    }
}

//! The 3-D satellite about its centre of mass (Bel), in vector form, for an attracting body
//! given as point masses (the discrete form of the integral (Bog1)).
//!
//! With `J = diag(J_1, J_2, J_3)` the tensor `J_ij = ∫ρ x_i x_j` of the body, the vector form is
//!
//! ```text
//! Ṁ = M × ω + Σ_a κ_a p_a × J p_a,   ṗ_a = p_a × ω,                      (Bel), (Bog1)
//! ```
//!
//! where `κ_a = G m_a / R_a³` for a point mass `m_a` at distance `R_a` and `p_a` is the unit
//! vector towards it in the moving frame. The angular momentum is the vector of the skew
//! matrix `JΩ + ΩJ` of (Bog2): with `Ω = ω̂` (`ω̂ v = ω × v`) this is `M = (tr J · I − J) ω`,
//! i.e. `M_k = (tr J − J_k) ω_k`. The paper writes "M = JΩ" loosely; the matrix form is the
//! one that makes (Bel) and (Bog2) agree, and [`Satellite::to_top`] maps one to the other with
//! `P = Σ_a κ_a p_a p_aᵀ`.
//!
//! Packed state: `ω` (3 numbers), then each `p_a` (3 numbers).

use crate::ode::OdeSystem;
use crate::top::{RMat, Top, TopError, TopState};

/// Errors in setting up a satellite.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SatelliteError {
    /// A packed state of the wrong length.
    #[error("a packed state of this satellite has {expected} entries, found {got}")]
    PackedLength {
        /// The length of a packed state.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A point mass sits at the centre of the satellite.
    #[error("point mass {0} is at distance 0 from the centre of mass: R = 0 in (Bel)")]
    AtCentre(usize),
    /// A number is not finite.
    #[error("{0} is not a finite number")]
    NonFinite(String),
    /// The sums `tr J − J_k` (principal moments of inertia) vanish.
    #[error("{0}")]
    Top(#[from] TopError),
    /// No attracting body.
    #[error("the attracting body has no point masses")]
    NoMasses,
}

/// A point mass of the attracting body: its mass and its position relative to the satellite's
/// centre of mass, in the body frame at the initial time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMass {
    /// The mass m_a.
    pub mass: f64,
    /// Position y_a relative to the centre of mass O.
    pub position: [f64; 3],
}

/// A state of (Bel): the angular velocity ω and the unit vectors p_a.
#[derive(Debug, Clone, PartialEq)]
pub struct SatelliteState {
    /// Angular velocity ω (body frame).
    pub omega: [f64; 3],
    /// Unit vectors p_a towards the point masses (body frame).
    pub p: Vec<[f64; 3]>,
}

/// Cross product.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The hat map `ω ↦ ω̂` with `ω̂ v = ω × v`, an isomorphism (R³, ×) → (so(3), [·,·]).
pub fn hat(w: [f64; 3]) -> RMat {
    RMat::from_row_slice(
        3,
        3,
        &[0.0, -w[2], w[1], w[2], 0.0, -w[0], -w[1], w[0], 0.0],
    )
}

/// Inverse of [`hat`] on skew matrices.
pub fn vee(a: &RMat) -> [f64; 3] {
    [a[(2, 1)], a[(0, 2)], a[(1, 0)]]
}

/// The satellite (Bel) with J = diag(J_1, J_2, J_3) and coupling constants κ_a.
#[derive(Debug, Clone)]
pub struct Satellite {
    j: [f64; 3],
    kappa: Vec<f64>,
}

impl Satellite {
    /// Set up (Bel) with the diagonal of J and the constants κ_a = G m_a / R_a³.
    pub fn new(j: [f64; 3], kappa: Vec<f64>) -> Result<Self, SatelliteError> {
        if kappa.is_empty() {
            return Err(SatelliteError::NoMasses);
        }
        for (a, k) in kappa.iter().enumerate() {
            if !k.is_finite() {
                return Err(SatelliteError::NonFinite(format!(
                    "kappa of point mass {}",
                    a + 1
                )));
            }
        }
        // the principal moments tr J − J_k = J_i + J_j must not vanish
        Top::new(j.to_vec(), false)?;
        Ok(Satellite { j, kappa })
    }

    /// Build the satellite and its initial unit vectors from point masses and the constant G:
    /// `κ_a = G m_a / |y_a|³`, `p_a = y_a / |y_a|`.
    pub fn from_point_masses(
        j: [f64; 3],
        g_const: f64,
        masses: &[PointMass],
    ) -> Result<(Self, Vec<[f64; 3]>), SatelliteError> {
        if !g_const.is_finite() {
            return Err(SatelliteError::NonFinite("G".into()));
        }
        let mut kappa = Vec::new();
        let mut ps = Vec::new();
        for (a, pm) in masses.iter().enumerate() {
            if !pm.mass.is_finite() || pm.position.iter().any(|v| !v.is_finite()) {
                return Err(SatelliteError::NonFinite(format!("point mass {}", a + 1)));
            }
            let r = norm(pm.position);
            if r == 0.0 {
                return Err(SatelliteError::AtCentre(a + 1));
            }
            kappa.push(g_const * pm.mass / (r * r * r));
            ps.push([pm.position[0] / r, pm.position[1] / r, pm.position[2] / r]);
        }
        Ok((Satellite::new(j, kappa)?, ps))
    }

    /// The diagonal of J.
    pub fn j(&self) -> [f64; 3] {
        self.j
    }

    /// The coupling constants κ_a.
    pub fn kappa(&self) -> &[f64] {
        &self.kappa
    }

    /// Number of point masses.
    pub fn n_masses(&self) -> usize {
        self.kappa.len()
    }

    /// Principal moments `tr J − J_k`, so that `M = diag(·) ω`.
    pub fn moments(&self) -> [f64; 3] {
        let t = self.j[0] + self.j[1] + self.j[2];
        [t - self.j[0], t - self.j[1], t - self.j[2]]
    }

    /// Pack a state.
    pub fn pack(&self, s: &SatelliteState) -> Vec<f64> {
        let mut y = s.omega.to_vec();
        for p in &s.p {
            y.extend_from_slice(p);
        }
        y
    }

    /// Inverse of [`Satellite::pack`]: `y` must have 3 + 3·(number of masses) entries
    /// ([`SatelliteError::PackedLength`] otherwise).
    pub fn try_unpack(&self, y: &[f64]) -> Result<SatelliteState, SatelliteError> {
        let expected = 3 + 3 * self.n_masses();
        if y.len() != expected {
            return Err(SatelliteError::PackedLength {
                expected,
                got: y.len(),
            });
        }
        Ok(self.unpack(y))
    }

    /// [`Satellite::try_unpack`] for a `y` of the right length.
    pub(crate) fn unpack(&self, y: &[f64]) -> SatelliteState {
        SatelliteState {
            omega: [y[0], y[1], y[2]],
            p: (0..self.n_masses())
                .map(|a| [y[3 + 3 * a], y[4 + 3 * a], y[5 + 3 * a]])
                .collect(),
        }
    }

    /// The matrix form (Bog2): the top with the same J, `Ω = ω̂`, `P = Σ κ_a p_a p_aᵀ`.
    pub fn to_top(&self, s: &SatelliteState) -> (Top, TopState) {
        let top = Top::new(self.j.to_vec(), false).expect("checked in Satellite::new");
        let mut p = RMat::zeros(3, 3);
        for (k, pa) in self.kappa.iter().zip(&s.p) {
            for i in 0..3 {
                for l in 0..3 {
                    p[(i, l)] += k * pa[i] * pa[l];
                }
            }
        }
        (
            top,
            TopState {
                omega: hat(s.omega),
                p,
                g: None,
            },
        )
    }

    /// The right-hand side of (Bel) as typed vectors.
    pub fn derivative(&self, s: &SatelliteState) -> SatelliteState {
        let mom = self.moments();
        let m = [
            mom[0] * s.omega[0],
            mom[1] * s.omega[1],
            mom[2] * s.omega[2],
        ];
        let mut dm = cross(m, s.omega);
        for (k, p) in self.kappa.iter().zip(&s.p) {
            let jp = [self.j[0] * p[0], self.j[1] * p[1], self.j[2] * p[2]];
            let t = cross(*p, jp);
            for i in 0..3 {
                dm[i] += k * t[i];
            }
        }
        SatelliteState {
            omega: [dm[0] / mom[0], dm[1] / mom[1], dm[2] / mom[2]],
            p: s.p.iter().map(|p| cross(*p, s.omega)).collect(),
        }
    }
}

/// Euclidean norm of a 3-vector.
pub fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

impl OdeSystem for Satellite {
    fn dim(&self) -> usize {
        3 + 3 * self.kappa.len()
    }

    /// [`Satellite::derivative`] on 3-vectors read from and written to the packed state, with
    /// the same operations in the same order (no allocation; the solvers check the lengths).
    fn rhs(&mut self, _x: f64, y: &[f64], dy: &mut [f64]) {
        let n = self.kappa.len();
        let (y, dy) = (&y[..3 + 3 * n], &mut dy[..3 + 3 * n]);
        let mom = self.moments();
        let omega = [y[0], y[1], y[2]];
        let m = [mom[0] * omega[0], mom[1] * omega[1], mom[2] * omega[2]];
        let mut dm = cross(m, omega);
        for (a, k) in self.kappa.iter().enumerate() {
            let p = [y[3 + 3 * a], y[4 + 3 * a], y[5 + 3 * a]];
            let jp = [self.j[0] * p[0], self.j[1] * p[1], self.j[2] * p[2]];
            let t = cross(p, jp);
            for i in 0..3 {
                dm[i] += k * t[i];
            }
            let dp = cross(p, omega);
            dy[3 + 3 * a..6 + 3 * a].copy_from_slice(&dp);
        }
        for i in 0..3 {
            dy[i] = dm[i] / mom[i];
        }
    }
}

#[cfg(test)]
mod rhs_tests {
    use super::*;

    #[test]
    fn packed_rhs_is_the_typed_derivative_bit_for_bit() {
        for masses in 1..4 {
            let sat = Satellite::new(
                [1.0, 2.0, 3.5],
                (0..masses).map(|a| 0.5 + a as f64).collect(),
            )
            .unwrap();
            let mut y = vec![0.3, -0.2, 0.5];
            for a in 0..masses {
                let v = [1.0 + a as f64, -0.5, 0.2 * a as f64];
                let n = norm(v);
                y.extend(v.iter().map(|x| x / n));
            }
            let want = sat.pack(&sat.derivative(&sat.unpack(&y)));
            let mut got = vec![f64::NAN; y.len()];
            let mut s = sat.clone();
            s.rhs(0.0, &y, &mut got);
            // the same operations in the same order: equal bit for bit
            assert_eq!(got, want);
        }
    }
}

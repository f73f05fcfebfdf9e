//! Hill's method: the periodic and antiperiodic eigenvalues of `L = −D² + U(x)` for a
//! T-periodic real symmetric potential, from a Fourier–Galerkin matrix.
//!
//! On the periodic (τ = 1) or antiperiodic (τ = −1) functions, L acts on the basis
//! `e^{i k_n x} ⊗ e_j` with `k_n = 2π(n + θ)/T` (θ = 0 or ½) as the Hermitian block matrix
//! `k_n² δ_{nm} I + Û_{n−m}`, where Û are the Fourier coefficients of U. For analytic U the
//! coefficients decay exponentially and so does the truncation error of the low eigenvalues.
//! Two eigenvalues that coincide inside a band are a closed gap (coexistence); this is how
//! [`crate::spectral::bands`] finds them, since a tangency of the Lyapunov function cannot be
//! told from a near miss by sampling.

use crate::linalg::CMat;
use crate::spectral::floquet::FloquetError;
use crate::spectral::Potential;
use num_complex::Complex64;
use std::f64::consts::PI;

/// Which boundary condition over one period.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// ψ(x + T) = ψ(x).
    Periodic,
    /// ψ(x + T) = −ψ(x).
    Antiperiodic,
}

/// Fourier coefficients Û_m, m = −2N..2N, of a T-periodic potential from `4N + 1`… samples.
fn fourier(u: &dyn Potential, t: f64, n_modes: usize) -> Result<Vec<CMat>, FloquetError> {
    let d = u.dim();
    let m = 8 * n_modes + 8; // samples: enough for modes up to 2N without aliasing
    let mut samples = Vec::with_capacity(m);
    for s in 0..m {
        let x = t * s as f64 / m as f64;
        let ux = u.eval(x);
        if ux.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
            return Err(FloquetError::NonFinite(x));
        }
        samples.push(ux);
    }
    let nm = 2 * n_modes;
    let mut out = Vec::with_capacity(2 * nm + 1);
    for k in -(nm as i64)..=(nm as i64) {
        let mut acc = CMat::zeros(d, d);
        for (s, ux) in samples.iter().enumerate() {
            let ph = Complex64::from_polar(1.0, -2.0 * PI * (k * s as i64) as f64 / m as f64);
            acc += ux * ph;
        }
        out.push(acc / Complex64::new(m as f64, 0.0));
    }
    Ok(out)
}

/// The eigenvalues below `lambda_max` of L with the given boundary condition (ascending,
/// with multiplicity), by Hill's method with enough Fourier modes that the truncation does
/// not affect them (the basis reaches kinetic energy ≥ 4·(|λ_max| + ‖U‖) + 400/T²).
pub fn eigenvalues(
    u: &dyn Potential,
    boundary: Boundary,
    lambda_max: f64,
) -> Result<Vec<f64>, FloquetError> {
    let t = u.period().ok_or(FloquetError::NotPeriodic)?;
    let d = u.dim();
    let unorm = (0..16)
        .map(|s| u.eval(t * s as f64 / 16.0).norm())
        .fold(0.0, f64::max);
    let kmax = (4.0 * (lambda_max.abs() + unorm) + 400.0 / (t * t)).sqrt();
    let n_modes = ((kmax * t / (2.0 * PI)).ceil() as usize).max(8);
    let coef = fourier(u, t, n_modes)?;
    let theta = match boundary {
        Boundary::Periodic => 0.0,
        Boundary::Antiperiodic => 0.5,
    };
    let nb = 2 * n_modes + 1;
    let size = nb * d;
    let mut h = CMat::zeros(size, size);
    let nm = 2 * n_modes as i64;
    for a in 0..nb {
        let na = a as i64 - n_modes as i64;
        for b in 0..nb {
            let nbv = b as i64 - n_modes as i64;
            let blk = &coef[(na - nbv + nm) as usize];
            for i in 0..d {
                for j in 0..d {
                    h[(a * d + i, b * d + j)] = blk[(i, j)];
                }
            }
        }
        let k = 2.0 * PI * (na as f64 + theta) / t;
        for i in 0..d {
            h[(a * d + i, a * d + i)] += Complex64::new(k * k, 0.0);
        }
    }
    // Hermitian part (U real symmetric makes H Hermitian up to round-off)
    let hh = (&h + h.adjoint()) * Complex64::new(0.5, 0.0);
    let eig = nalgebra::linalg::SymmetricEigen::new(hh);
    let mut v: Vec<f64> = eig
        .eigenvalues
        .iter()
        .copied()
        .filter(|l| *l <= lambda_max)
        .collect();
    v.sort_by(|a, b| a.total_cmp(b));
    Ok(v)
}

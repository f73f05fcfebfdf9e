//! Claims of the lattice (fbx): its Lax pairs (DLA), (TLA), the zero-curvature matrices
//! (UFf), (UFv) and the V-form (vbx), along the closed chain (perN) with N = 3.

use super::{fixed, lib_err, run_to, Claim, ClaimValue, PaperError};
use crate::chain::PeriodicChain;
use crate::lattice::{lattice_residuals, LatticeEigen};
use crate::lax::CVec;
use crate::linalg::CMat;
use num_complex::Complex64;

/// The 2×2 chain (fbx) of period 3 (perN) of the lattice and Novikov claims, with shift α,
/// and its initial F_n, B_n.
pub(super) fn period3_example(
    alpha: f64,
) -> Result<(PeriodicChain, Vec<CMat>, Vec<CMat>), PaperError> {
    let (d, n) = (2, 3);
    let cm =
        CMat::identity(d, d) * Complex64::new(1.4, 0.0) + fixed(d, 0.5) * Complex64::new(0.2, 0.0);
    let chain =
        PeriodicChain::new(cm, Complex64::new(alpha, 0.0), n).map_err(|e| lib_err("(perN)", e))?;
    let f: Vec<CMat> = (0..n)
        .map(|k| fixed(d, 0.4 + 0.7 * k as f64) * Complex64::new(0.3, 0.0))
        .collect();
    let b: Vec<CMat> = (0..n)
        .map(|k| fixed(d, 1.9 + 0.3 * k as f64) * Complex64::new(0.3, 0.0))
        .collect();
    Ok((chain, f, b))
}

pub(super) fn lattice_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    let (d, n) = (2, 3);
    let (chain, f, b) = period3_example(0.3)?;
    let lambda = Complex64::new(0.4, 0.2);
    let mut sys = LatticeEigen::new(chain, lambda);
    let v1 = fixed(d, 2.6) * Complex64::new(0.2, 0.0);
    let psi1 = CVec::from_vec(vec![Complex64::new(1.0, 0.0), Complex64::new(0.3, -0.2)]);
    let dpsi1 = CVec::from_vec(vec![Complex64::new(-0.2, 0.1), Complex64::new(0.5, 0.0)]);
    let y0 = sys.initial(&f, &b, &v1, &psi1, &dpsi1);
    let y1 = run_to(&mut sys, &y0, 1.0)?;
    let r = lattice_residuals(&sys.point(&y1), lambda);
    let moved = (0..n)
        .map(|k| (&sys.point(&y1).f[k] - &f[k]).norm())
        .fold(0.0, f64::max);
    let items: [(&str, &str, String, f64); 5] = [
        (
            "lattice-dla",
            "(DLA)",
            "The Darboux map of (DLA) along the 2×2 chain (fbx) of period 3 (perN, α = 0.3): \
             solutions of ψ_n'' = (U_n − λ)ψ_n, n = 1, 2, 3, integrated each on its own from \
             Darboux-related data at x = 0, are still related by ψ_{n+1} = ψ_n' + F_nψ_n at x = 1 \
             (λ = 0.4 + 0.2i; largest relative residual)."
                .to_string(),
            // three runs at rtol 1e-13 over [0, 1]: global errors ~1e-12
            1e-9,
        ),
        (
            "lattice-tla",
            "(TLA)",
            "The same functions satisfy the difference form (TLA) at x = 1: \
             ψ_3 = (F_2 + F_1)ψ_2 + (B_1 − λ)ψ_1 (relative residual)."
                .to_string(),
            1e-9,
        ),
        (
            "lattice-uff",
            "(UFf)",
            "The matrices (UFf) satisfy the zero-curvature equation (FU) F̂_n' = Û_{n+1}F̂_n − \
             F̂_nÛ_n along the chain, n = 1, 2, at x = 1 (F̂_n' from (fbx); relative residual)."
                .to_string(),
            // an algebraic identity evaluated in double precision
            1e-13,
        ),
        (
            "lattice-ufv",
            "(UFv)",
            format!(
                "In the variables (ufv), V_1 integrated from V_1' = U_1/2 and V_{{n+1}} = V_n + F_n, \
                 the matrices (UFv) satisfy (FU) as well, n = 1, 2, at x = 1, while F moved by \
                 {moved:.2} (relative residual)."
            ),
            1e-13,
        ),
        (
            "lattice-vbx",
            "(vbx)",
            "The chain in the V-form (vbx): V_{n+1}' + V_n' = (V_{n+1} − V_n)² + B_n with \
             V_n' = U_n/2, n = 1, 2, at x = 1 (relative residual)."
                .to_string(),
            1e-13,
        ),
    ];
    for ((id, label, statement, tolerance), err) in items.into_iter().zip(r) {
        out.push(Claim {
            id,
            section: "chain",
            label,
            statement,
            expected: ClaimValue::Number(0.0),
            computed: ClaimValue::Number(err),
            error: err,
            tolerance,
        });
    }
    Ok(())
}

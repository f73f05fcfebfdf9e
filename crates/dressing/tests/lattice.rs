//! The lattice (fbx) and its Lax pairs along closed chains (perN) of periods 3 and 5: the
//! Darboux images (DLA) and the difference form (TLA) between solutions of the Schrödinger
//! equations integrated independently, and the zero-curvature forms (UFf), (UFv), (vbx).

use dressing::chain::PeriodicChain;
use dressing::lattice::{
    f_hat_f, f_hat_f_derivative, lattice_residuals, u_hat_f, zero_curvature_residual, LatticeEigen,
};
use dressing::lax::CVec;
use dressing::linalg::CMat;
use rand::{Rng, SeedableRng};

mod random;
use random::{c, dense_run, random_c, random_cmat, Rng64};

fn random_vec(rng: &mut Rng64, d: usize) -> CVec {
    CVec::from_fn(d, |_, _| {
        c(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0))
    })
}

/// Random C, α, F_n, B_n, λ for d = 2, 3 and N = 3, 5: all five residuals are at
/// rounding (the ψ relations after two DOP853 runs at rtol 1e-13 over [0, 1], ~1e-12; the
/// zero-curvature identities pointwise, ~1e-15); ψ_2 started off its Darboux value breaks
/// (DLA).
#[test]
fn lattice_lax_pairs_hold_along_closed_chains() {
    let mut rng = Rng64::seed_from_u64(61);
    for d in [2, 3] {
        for n in [3, 5] {
            let alpha = c(rng.gen_range(-0.5..0.5), 0.0);
            let chain = PeriodicChain::new(random_c(&mut rng, d), alpha, n).unwrap();
            let f: Vec<CMat> = (0..n).map(|_| random_cmat(&mut rng, d, 0.25)).collect();
            let b: Vec<CMat> = (0..n).map(|_| random_cmat(&mut rng, d, 0.25)).collect();
            let lambda = c(rng.gen_range(-1.0..1.0), rng.gen_range(-0.5..0.5));
            let mut sys = LatticeEigen::new(chain, lambda);
            let (psi, dpsi) = (random_vec(&mut rng, d), random_vec(&mut rng, d));
            let y0 = sys.initial(&f, &b, &random_cmat(&mut rng, d, 0.2), &psi, &dpsi);
            let dense = dense_run(&mut sys, &y0, 1.0);
            let mut y1 = vec![0.0; y0.len()];
            dense.eval(1.0, &mut y1).unwrap();
            let r = lattice_residuals(&sys.try_point(&y1).unwrap(), lambda);
            for (name, (val, tol)) in ["DLA", "TLA", "UFf", "UFv", "vbx"]
                .iter()
                .zip(r.iter().zip([1e-10, 1e-10, 1e-13, 1e-13, 1e-13]))
            {
                assert!(*val < tol, "d = {d}, N = {n}: {name} residual {val:e}");
            }
            {
                // ψ_2(0) moved off ψ_1' + F_1ψ_1: the relation is lost
                let mut y_bad = y0.clone();
                let off = y0.len() - (n - 1) * 4 * d;
                y_bad[off] += 0.1;
                let dense = dense_run(&mut sys, &y_bad, 1.0);
                dense.eval(1.0, &mut y1).unwrap();
                let bad = lattice_residuals(&sys.try_point(&y1).unwrap(), lambda);
                assert!(bad[0] > 1e-3, "d = {d}, N = {n}: {bad:?}");
            }
        }
    }
}

/// (UFf) with the sign of B flipped in F̂ fails the zero-curvature test: the check sees the
/// matrices, not only the chain.
#[test]
fn a_wrong_lax_matrix_fails_the_zero_curvature_test() {
    let mut rng = Rng64::seed_from_u64(62);
    let (d, n) = (2, 3);
    let chain = PeriodicChain::new(random_c(&mut rng, d), c(0.2, 0.0), n).unwrap();
    let f: Vec<CMat> = (0..n).map(|_| random_cmat(&mut rng, d, 0.3)).collect();
    let b: Vec<CMat> = (0..n).map(|_| random_cmat(&mut rng, d, 0.3)).collect();
    let (df, db) = chain.derivative(&f, &b);
    let lambda = c(0.3, 0.1);
    let u: Vec<CMat> = (0..n).map(|k| &f[k] * &f[k] - &df[k] + &b[k]).collect();
    let good = zero_curvature_residual(
        &f_hat_f_derivative(&f[0], &df[0], &db[0]),
        &u_hat_f(&u[1], lambda),
        &f_hat_f(&f[0], &b[0], lambda),
        &u_hat_f(&u[0], lambda),
    );
    assert!(good < 1e-14, "{good:e}");
    let bad = zero_curvature_residual(
        &f_hat_f_derivative(&f[0], &df[0], &-&db[0]),
        &u_hat_f(&u[1], lambda),
        &f_hat_f(&f[0], &-&b[0], lambda),
        &u_hat_f(&u[0], lambda),
    );
    assert!(bad > 1e-3, "{bad:e}");
}

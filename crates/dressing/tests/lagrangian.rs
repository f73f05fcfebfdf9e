//! The Lagrangians of the paper: along solutions computed by DOP853 from the equations of
//! motion, the first variation of the action (by finite differences of the action itself,
//! which knows nothing of the equations) vanishes; along paths that are not solutions it
//! does not.

use dressing::chain::{Chain, ChainState};
use dressing::lagrangian::{
    gl_basis, so_basis, worst_defect, FrameLagrangian, Path, PhiChain, PhiLagrangian, VLagrangian,
};
use dressing::linalg::CMat;
use dressing::ode::OdeSystem;
use dressing::reduction::VChain;
use nalgebra::DMatrix;
use rand::SeedableRng;

mod random;
use random::{c, dense_run, random_c, random_cmat, random_top, Rng64};

/// The error budget of a defect: the dense output of DOP853 at rtol 1e-13 (global error
/// ~1e-13 relative over these short runs) and Cauchy's integral for d/dε on |ε| = 0.1 (aliasing
/// ~|S₃₃|·0.1³² ≪ 1e-16, rounding ~ε_mach·max|S|/0.1 ≈ 1e-14 relative to the variation);
/// measured up to 5e-13 (d = 2..5), so a margin of 20.
const DEFECT_TOL: f64 = 1e-11;

/// The radius of the circle of complex ε.
const RADIUS: f64 = 0.1;

fn to_c(a: &DMatrix<f64>) -> CMat {
    a.map(|v| c(v, 0.0))
}

/// (Lagran): along tops of dimension 2 to 5 the action with the potential term +½ tr JP is
/// stationary in every direction of so(d) and the first three modes; with the sign as
/// printed the defect is of order one (the two variations add instead of cancelling).
#[test]
fn the_frame_lagrangian_is_stationary_along_tops() {
    let mut rng = Rng64::seed_from_u64(41);
    for d in 2..=5 {
        let (mut top, s0) = random_top(&mut rng, d);
        let y0 = top.pack(&s0);
        let dense = dense_run(&mut top, &y0, 2.0);
        let path = Path::from_dense(&dense, 0.0, 2.0, 20, 8, |y| {
            let s = top.try_unpack(y).unwrap();
            (to_c(&s.omega), to_c(&s.p))
        })
        .unwrap();
        let ks = so_basis(d);
        let (defect, scale) = worst_defect(&FrameLagrangian::new(top.j()), &path, &ks, 3, RADIUS);
        assert!(defect < DEFECT_TOL, "d = {d}: defect {defect:e}");
        assert!(
            scale > 1e-3,
            "d = {d}: the variations are not trivial ({scale:e})"
        );
        let (printed, _) =
            worst_defect(&FrameLagrangian::as_printed(top.j()), &path, &ks, 3, RADIUS);
        assert!(printed > 0.1, "d = {d}: printed sign gives {printed:e}");
    }
}

/// tr C⁻¹(V'² + 2VV'V): stationary along solutions of (vxx) for random complex C, d = 2..4,
/// in every direction of gl(d, ℂ); not along the same path with another C.
#[test]
fn the_v_lagrangian_is_stationary_along_vxx() {
    let mut rng = Rng64::seed_from_u64(42);
    for d in 2..=4 {
        let cm = random_c(&mut rng, d);
        let mut vc = VChain::new(cm.clone()).unwrap();
        let (v0, dv0) = (random_cmat(&mut rng, d, 0.3), random_cmat(&mut rng, d, 0.3));
        let dense = dense_run(&mut vc, &VChain::pack(&v0, &dv0), 1.5);
        let path =
            Path::from_dense(&dense, 0.0, 1.5, 30, 8, |y| vc.try_unpack(y).unwrap()).unwrap();
        let ks = gl_basis(d);
        // the action is a cubic polynomial in ε: Cauchy's integral on 32 points is exact
        let (defect, _) = worst_defect(&VLagrangian::new(&cm).unwrap(), &path, &ks, 2, RADIUS);
        assert!(defect < DEFECT_TOL, "d = {d}: defect {defect:e}");
        let other = &cm + random_cmat(&mut rng, d, 0.3);
        let (wrong, _) = worst_defect(&VLagrangian::new(&other).unwrap(), &path, &ks, 2, RADIUS);
        assert!(wrong > 1e-3, "d = {d}: another C gives {wrong:e}");
    }
}

/// tr C((φ'φ⁻¹)² + φΛφ⁻¹): stationary along the frames φ' = −Fφ of chains (fbtop) with α = 0
/// (Λ = B(0), φ(0) = I), d = 2..4; not for α ≠ 0, whose chain is not this Euler–Lagrange
/// equation.
#[test]
fn the_phi_lagrangian_is_stationary_along_chains() {
    let mut rng = Rng64::seed_from_u64(43);
    for d in 2..=4 {
        let cm = random_c(&mut rng, d);
        let s0 = ChainState {
            f: random_cmat(&mut rng, d, 0.3),
            b: random_cmat(&mut rng, d, 0.3),
        };
        let lag = PhiLagrangian::new(cm.clone(), s0.b.clone());
        let ks = gl_basis(d);
        let mut defects = Vec::new();
        for alpha in [0.0, 0.5] {
            let mut pc = PhiChain::new(Chain::new(cm.clone(), c(alpha, 0.0)).unwrap());
            let y0 = PhiChain::pack(&s0, &CMat::identity(d, d));
            assert_eq!(y0.len(), pc.dim());
            let dense = dense_run(&mut pc, &y0, 1.5);
            let path = Path::from_dense(&dense, 0.0, 1.5, 30, 8, |y| {
                pc.try_phi_and_derivative(y).unwrap()
            })
            .unwrap();
            defects.push(worst_defect(&lag, &path, &ks, 2, RADIUS).0);
        }
        assert!(defects[0] < DEFECT_TOL, "d = {d}: defect {:e}", defects[0]);
        assert!(defects[1] > 1e-3, "d = {d}: α ≠ 0 gives {:e}", defects[1]);
    }
}

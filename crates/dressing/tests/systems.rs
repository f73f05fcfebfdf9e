//! The systems of the paper against their defining equations and against each other:
//! (fbtop) residuals, (fbx)+(perN) against the block reduction, (Bog2) against (fbtop) under
//! (redtop), (Bel) against (Bog2), and the Lax equation (PQfb) with the sign of erratum E10.

use dressing::chain::{Chain, ChainState, PeriodicChain};
use dressing::lax::LaxMatrix;
use dressing::linalg::{commutator, CMat};
use dressing::ode::OdeSystem;
use dressing::satellite::{cross, hat, PointMass, Satellite, SatelliteState};
use dressing::top::{RMat, Top, TopState};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};

mod random;
use random::{c, random_c, random_cmat, Rng64};

fn random_top_state(rng: &mut Rng64, d: usize) -> TopState {
    let a = RMat::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
    let p = RMat::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
    TopState {
        omega: &a - a.transpose(),
        p: &p + p.transpose(),
        g: None,
    }
}

fn rel(a: &CMat, b: &CMat) -> f64 {
    (a - b).norm() / (1.0 + b.norm())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(14), ..ProptestConfig::default() })]

    /// The derivative solves (fbtop): CF' + F'C − [C, F² + B] − 2αC = 0 and B' = [B, F],
    /// to round-off (the Sylvester solve is backward stable; ‖C‖ ≈ 1.5, so 1e-12 relative
    /// leaves a margin of ~100 over the observed 1e-14).
    #[test]
    fn fbtop_derivative_solves_the_equation(seed in any::<u64>(), d in 1usize..7, ar in -1.0..1.0f64, ai in -1.0..1.0f64) {
        let mut rng = Rng64::seed_from_u64(seed);
        let cm = random_c(&mut rng, d);
        let alpha = c(ar, ai);
        let s = ChainState { f: random_cmat(&mut rng, d, 1.0), b: random_cmat(&mut rng, d, 1.0) };
        let mut chain = Chain::new(cm.clone(), alpha).unwrap();
        let ds = chain.derivative(&s);
        let lhs = &cm * &ds.f + &ds.f * &cm;
        let rhs = commutator(&cm, &(&s.f * &s.f + &s.b)) + &cm * (2.0 * alpha);
        prop_assert!(rel(&lhs, &rhs) < 1e-12, "residual {}", rel(&lhs, &rhs));
        prop_assert!(rel(&ds.b, &commutator(&s.b, &s.f)) < 1e-14);
        // the packed right-hand side is the same map: for d ≤ 3 it may go through the
        // eigenbasis of C (rounding amplified by cond(S) ≤ 30, so 1e-13), otherwise it is the
        // same kernel; either way it solves (fbtop) to the same residual
        let y = s.pack();
        let mut dy = vec![0.0; y.len()];
        chain.rhs(0.3, &y, &mut dy);
        let dp = ChainState::try_unpack(d, &dy).unwrap();
        prop_assert!(rel(&dp.f, &ds.f) < 1e-13 && rel(&dp.b, &ds.b) < 1e-15);
        let lhs_p = &cm * &dp.f + &dp.f * &cm;
        prop_assert!(rel(&lhs_p, &rhs) < 1e-12, "packed residual {}", rel(&lhs_p, &rhs));
    }

    /// (PQfb) with the sign of erratum E10: 𝓛' = [𝓛, 𝓐] − 2μαC with 𝓐 = F − μC, where
    /// 𝓛' = −μ(CF' + F'C) − B' from the derivative of (fbtop).
    #[test]
    fn lax_equation_holds(seed in any::<u64>(), d in 1usize..6, mr in -2.0..2.0f64, mi in -2.0..2.0f64) {
        let mut rng = Rng64::seed_from_u64(seed);
        let cm = random_c(&mut rng, d);
        let alpha = c(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0));
        let s = ChainState { f: random_cmat(&mut rng, d, 1.0), b: random_cmat(&mut rng, d, 1.0) };
        let ds = Chain::new(cm.clone(), alpha).unwrap().derivative(&s);
        let mu = c(mr, mi);
        let l = LaxMatrix::new(&cm, &s.f, &s.b).eval(mu);
        let a = &s.f - &cm * mu;
        let dl = -(&cm * &ds.f + &ds.f * &cm) * mu - &ds.b;
        let rhs = commutator(&l, &a) - &cm * (2.0 * mu * alpha);
        prop_assert!(rel(&dl, &rhs) < 1e-12, "{}", rel(&dl, &rhs));
    }

    /// (redtop): the chain's right-hand side at (C, F, B) = (J, Ω, P) is the top's (Bog2).
    #[test]
    fn top_is_the_reduction_of_the_chain(seed in any::<u64>(), d in 1usize..7) {
        let mut rng = Rng64::seed_from_u64(seed);
        let j: Vec<f64> = (0..d).map(|_| rng.gen_range(0.5..3.0)).collect();
        let top = Top::new(j, false).unwrap();
        let s = random_top_state(&mut rng, d);
        let dt = top.derivative(&s);
        let (cm, cs) = top.to_chain(&s);
        let dc = Chain::new(cm, c(0.0, 0.0)).unwrap().derivative(&cs);
        let re = |m: &CMat| m.map(|z| z.re);
        let im = |m: &CMat| m.map(|z| z.im.abs()).max();
        prop_assert!((re(&dc.f) - &dt.omega).norm() < 1e-12 * (1.0 + dt.omega.norm()));
        prop_assert!((re(&dc.b) - &dt.p).norm() < 1e-13 * (1.0 + dt.p.norm()));
        prop_assert!(im(&dc.f) < 1e-14 && im(&dc.b) < 1e-14);
        // Ω' stays skew and P' symmetric
        prop_assert!((&dt.omega + dt.omega.transpose()).norm() < 1e-14 * (1.0 + dt.omega.norm()));
        // the packed right-hand side agrees with the typed one
        let mut top = top;
        let y = top.pack(&s);
        let mut dy = vec![0.0; y.len()];
        top.rhs(0.0, &y, &mut dy);
        let back = top.try_unpack(&dy).unwrap();
        prop_assert!((back.omega - &dt.omega).norm() < 1e-13 * (1.0 + dt.omega.norm()));
        prop_assert!((back.p - &dt.p).norm() < 1e-14 * (1.0 + dt.p.norm()));
    }

    /// (laxbog): 𝓛 = P + μM − μ²J² and 𝓐 = Ω − μJ satisfy 𝓛̇ = [𝓛, 𝓐] along (Bog2), and
    /// the chain's 𝓛 of (lax) under (redtop) is −𝓛.
    #[test]
    fn bogoyavlenskij_lax_pair(seed in any::<u64>(), d in 1usize..6, mu in -2.0..2.0f64) {
        let mut rng = Rng64::seed_from_u64(seed);
        let j: Vec<f64> = (0..d).map(|_| rng.gen_range(0.5..3.0)).collect();
        let top = Top::new(j, false).unwrap();
        let s = random_top_state(&mut rng, d);
        let ds = top.derivative(&s);
        let jm = top.jmat();
        let m = top.momentum(&s.omega);
        let dm = top.momentum(&ds.omega);
        let l = &s.p + &m * mu - &jm * &jm * (mu * mu);
        let dl = &ds.p + &dm * mu;
        let a = &s.omega - &jm * mu;
        let rhs = &l * &a - &a * &l;
        prop_assert!((&dl - &rhs).norm() < 1e-12 * (1.0 + rhs.norm()));
        let (cm, cs) = top.to_chain(&s);
        let lc = LaxMatrix::new(&cm, &cs.f, &cs.b).eval(c(mu, 0.0)).map(|z| z.re);
        prop_assert!((lc + &l).norm() < 1e-13 * (1.0 + l.norm()));
    }

    /// The identity used before (Bog2): [M, Ω] = [J, Ω²] for M = JΩ + ΩJ.
    #[test]
    fn momentum_identity(seed in any::<u64>(), d in 1usize..7) {
        let mut rng = Rng64::seed_from_u64(seed);
        let j: Vec<f64> = (0..d).map(|_| rng.gen_range(0.5..3.0)).collect();
        let top = Top::new(j, false).unwrap();
        let s = random_top_state(&mut rng, d);
        let m = top.momentum(&s.omega);
        let jm = top.jmat();
        let lhs = &m * &s.omega - &s.omega * &m;
        let o2 = &s.omega * &s.omega;
        let rhs = &jm * &o2 - &o2 * &jm;
        prop_assert!((lhs - &rhs).norm() < 1e-13 * (1.0 + rhs.norm()));
    }

    /// (Bel) in vector form and (Bog2) in matrix form agree: Ω' = (ω')^, and
    /// P' = Σ κ_a (p_a' p_aᵀ + p_a p_a'ᵀ), for one to three point masses.
    #[test]
    fn satellite_vector_and_matrix_forms_agree(seed in any::<u64>(), n in 1usize..4) {
        let mut rng = Rng64::seed_from_u64(seed);
        let j = [rng.gen_range(0.5..3.0), rng.gen_range(0.5..3.0), rng.gen_range(0.5..3.0)];
        let masses: Vec<PointMass> = (0..n).map(|_| PointMass {
            mass: rng.gen_range(1.0..100.0),
            position: [rng.gen_range(-10.0..10.0), rng.gen_range(-10.0..10.0), rng.gen_range(-10.0..10.0)],
        }).collect();
        let (sat, p) = Satellite::from_point_masses(j, rng.gen_range(0.5..2.0), &masses).unwrap();
        let s = SatelliteState { omega: [rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)], p };
        let ds = sat.derivative(&s);
        let (top, ts) = sat.to_top(&s);
        let dt = top.derivative(&ts);
        let domega = hat(ds.omega);
        prop_assert!((&domega - &dt.omega).norm() < 1e-12 * (1.0 + dt.omega.norm()));
        let mut dp = RMat::zeros(3, 3);
        for ((k, pa), dpa) in sat.kappa().iter().zip(&s.p).zip(&ds.p) {
            for i in 0..3 { for l in 0..3 { dp[(i, l)] += k * (dpa[i] * pa[l] + pa[i] * dpa[l]); } }
        }
        prop_assert!((&dp - &dt.p).norm() < 1e-13 * (1.0 + dt.p.norm()));
        // and the hat map turns × into the commutator
        let (a, b) = (s.omega, ds.omega);
        let lhs = hat(cross(a, b));
        let rhs = hat(a) * hat(b) - hat(b) * hat(a);
        prop_assert!((lhs - rhs).norm() < 1e-15 * (1.0 + hat(a).norm() * hat(b).norm()));
    }

    /// The period-N chain (fbx) with (perN), N odd, agrees with the period-one chain of its
    /// block reduction (after (fbtop)): Ĉ with identity blocks above the diagonal and C in
    /// the corner, α̂ = α/N, B̂ = diag(B_n − 2α(n−1)/N).
    #[test]
    fn periodic_chain_agrees_with_block_reduction(seed in any::<u64>(), d in 1usize..4, nn in 0usize..3) {
        let n = 2 * nn + 1;
        let mut rng = Rng64::seed_from_u64(seed);
        let cm = random_c(&mut rng, d);
        let alpha = c(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0));
        let fs: Vec<CMat> = (0..n).map(|_| random_cmat(&mut rng, d, 1.0)).collect();
        let bs: Vec<CMat> = (0..n).map(|_| random_cmat(&mut rng, d, 1.0)).collect();
        let pc = PeriodicChain::new(cm.clone(), alpha, n).unwrap();
        let (dfs, dbs) = pc.derivative(&fs, &bs);
        // the equations (fbx) themselves, with the closure (perN)
        let cinv = cm.clone().try_inverse().unwrap();
        let fnext = |k: usize| if k + 1 < n { fs[k + 1].clone() } else { &cm * &fs[0] * &cinv };
        let dfnext = |k: usize| if k + 1 < n { dfs[k + 1].clone() } else { &cm * &dfs[0] * &cinv };
        let bnext = |k: usize| if k + 1 < n { bs[k + 1].clone() } else { &cm * &bs[0] * &cinv + CMat::identity(d, d) * (2.0 * alpha) };
        for k in 0..n {
            let lhs = dfnext(k) + &dfs[k];
            let rhs = fnext(k) * fnext(k) - &fs[k] * &fs[k] + bnext(k) - &bs[k];
            prop_assert!(rel(&lhs, &rhs) < 1e-12, "(fbx) n = {}: {}", k + 1, rel(&lhs, &rhs));
            prop_assert!(rel(&dbs[k], &commutator(&bs[k], &fs[k])) < 1e-14);
        }
        // the block reduction
        let mut block = pc.block_reduction().unwrap();
        let bsd = block.derivative(&pc.block_state(&fs, &bs));
        let expect = pc.block_state(&dfs, &dbs);
        // the block derivative of B has no shift: compare F' and B' blocks directly
        prop_assert!(rel(&bsd.f, &expect.f) < 1e-11, "F' {}", rel(&bsd.f, &expect.f));
        let mut bdiag = CMat::zeros(n * d, n * d);
        for (k, db) in dbs.iter().enumerate() { bdiag.view_mut((k * d, k * d), (d, d)).copy_from(db); }
        prop_assert!(rel(&bsd.b, &bdiag) < 1e-13);
    }
}

#[test]
fn scalar_chain_is_linear_in_x() {
    // d = 1: 2cF' = 2αc, so F' = α and B' = 0
    let mut ch = Chain::new(CMat::from_element(1, 1, c(0.7, 0.2)), c(0.3, -0.1)).unwrap();
    let ds = ch.derivative(&ChainState {
        f: CMat::from_element(1, 1, c(2.0, 1.0)),
        b: CMat::from_element(1, 1, c(-1.0, 0.5)),
    });
    assert!((ds.f[(0, 0)] - c(0.3, -0.1)).norm() < 1e-15);
    assert_eq!(ds.b[(0, 0)], c(0.0, 0.0));
}

#[test]
fn period_one_chain_is_fbtop() {
    let mut rng = Rng64::seed_from_u64(3);
    let cm = random_c(&mut rng, 3);
    let alpha = c(0.4, 0.1);
    let s = ChainState {
        f: random_cmat(&mut rng, 3, 1.0),
        b: random_cmat(&mut rng, 3, 1.0),
    };
    let (dfs, dbs) = PeriodicChain::new(cm.clone(), alpha, 1)
        .unwrap()
        .derivative(std::slice::from_ref(&s.f), std::slice::from_ref(&s.b));
    let ds = Chain::new(cm, alpha).unwrap().derivative(&s);
    assert!(rel(&dfs[0], &ds.f) < 1e-13);
    assert!(rel(&dbs[0], &ds.b) < 1e-15);
}

#[test]
fn even_periods_and_degenerate_c_are_refused() {
    let cm = CMat::identity(2, 2);
    let e = PeriodicChain::new(cm.clone(), c(0.0, 0.0), 2).unwrap_err();
    assert!(e.to_string().contains("even"), "{e}");
    let e = Chain::new(
        CMat::from_diagonal(&nalgebra::DVector::from_vec(vec![
            c(1.0, 0.0),
            c(-1.0, 0.0),
        ])),
        c(0.0, 0.0),
    )
    .unwrap_err();
    assert!(e.to_string().contains("(nondeg)"), "{e}");
}

#[test]
fn top_input_checks() {
    let top = Top::new(vec![1.0, 2.0], false).unwrap();
    let mut s = TopState {
        omega: RMat::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 0.0]),
        p: RMat::identity(2, 2),
        g: None,
    };
    let e = top.check_state(&s).unwrap_err().to_string();
    assert!(
        e.contains("skew-symmetric") && e.contains("Omega[1][2] = 1"),
        "{e}"
    );
    s.omega = RMat::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
    s.p = RMat::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 1.0]);
    let e = top.check_state(&s).unwrap_err().to_string();
    assert!(e.contains("symmetric") && e.contains("P[1][2] = 2"), "{e}");
    let e = Top::new(vec![1.0, -1.0], false).unwrap_err().to_string();
    assert!(e.contains("J_1 + J_2"), "{e}");
    // decimal input that is exactly skew passes
    s.omega = RMat::from_row_slice(2, 2, &[0.0, 0.1, -0.1, 0.0]);
    s.p = RMat::from_row_slice(2, 2, &[1.0, 0.3, 0.3, 1.0]);
    top.check_state(&s).unwrap();
}

/// The fixed-size right-hand side of (Bog2) used for d = 2, 3, 4 agrees with the matrix form
/// `Top::derivative` (M' = [M, Ω] − [P, J], P' = [P, Ω], g' = gΩ) to rounding, with and
/// without the frame; d = 5 (the general path) as well.
#[test]
fn top_rhs_fixed_size_agrees_with_the_matrix_form() {
    use dressing::ode::OdeSystem;
    use dressing::top::{Top, TopState};
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(81);
    for d in 2..=5 {
        for frame in [false, true] {
            let j: Vec<f64> = (0..d)
                .map(|i| 1.0 + i as f64 + rng.gen_range(0.0..0.5))
                .collect();
            let mut top = Top::new(j, frame).unwrap();
            let a = nalgebra::DMatrix::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
            let b = nalgebra::DMatrix::from_fn(d, d, |_, _| rng.gen_range(-2.0..2.0));
            let g = nalgebra::DMatrix::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
            let s = TopState {
                omega: &a - a.transpose(),
                p: &b + b.transpose(),
                g: frame.then_some(g),
            };
            let y = top.pack(&s);
            let mut dy = vec![0.0; y.len()];
            top.rhs(0.0, &y, &mut dy);
            let want = top.pack(&top.derivative(&s));
            let scale = want.iter().map(|v| v.abs()).fold(1.0, f64::max);
            for (k, (a, b)) in dy.iter().zip(&want).enumerate() {
                // sums of ≤ 2d products of size ≲ 20: a few ulps of the scale
                assert!(
                    (a - b).abs() < 1e-14 * scale,
                    "d = {d}, frame = {frame}, component {k}: {a} vs {b}"
                );
            }
        }
    }
}

/// The stack-array right-hand sides of (fbtop) used for d = 2, 3 (through the eigenbasis of C,
/// or the Schur form for a Jordan block) agree with the matrix path (`Chain::derivative`) to
/// rounding, for random complex C, α, F, B; d = 4 as a check of the dispatch.
#[test]
fn fbtop_rhs_fixed_size_agrees_with_the_matrix_path() {
    use dressing::chain::{Chain, ChainState};
    use dressing::linalg::CMat;
    use dressing::ode::OdeSystem;
    use num_complex::Complex64;
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(82);
    let mut cm = |d: usize, s: f64| {
        CMat::from_fn(d, d, |_, _| {
            Complex64::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)) * s
        })
    };
    for d in 2..=4 {
        for trial in 0..6 {
            let mut c = CMat::identity(d, d) * Complex64::new(1.5, 0.0) + cm(d, 0.3);
            if trial == 5 {
                // a Jordan block: no eigenbasis, the Schur path
                c = CMat::identity(d, d) * Complex64::new(1.5, 0.0);
                c[(0, 1)] = Complex64::new(1.0, 0.0);
            }
            let st = ChainState {
                f: cm(d, 1.0),
                b: cm(d, 1.0),
            };
            let mut ch = Chain::new(c, Complex64::new(0.3, -0.2)).unwrap();
            assert_eq!(
                ch.uses_eigenbasis(),
                d <= 3 && trial < 5,
                "d = {d}, trial {trial}"
            );
            let y = st.pack();
            let mut dy = vec![0.0; y.len()];
            ch.rhs(0.0, &y, &mut dy);
            let want = ch.derivative(&st).pack();
            let scale = want.iter().map(|v| v.abs()).fold(1.0, f64::max);
            for (k, (a, b)) in dy.iter().zip(&want).enumerate() {
                // the Schur kernel: sums of ≤ 3d products in another order, a few ulps; the
                // eigenbasis path: the same, amplified by cond(S) ≤ 30
                assert!(
                    (a - b).abs() < 1e-13 * scale,
                    "d = {d}, component {k}: {a} vs {b}"
                );
            }
        }
    }
}

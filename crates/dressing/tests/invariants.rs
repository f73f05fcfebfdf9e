//! First integrals along numerical solutions (lax), for random complex chains (fbtop) with
//! d = 2, 3, 4, random tops (Bog2) and satellites (Bel); and the spectral-curve polynomial
//! (specC) against independent evaluations.

use dressing::chain::{Chain, ChainState};
use dressing::lax::{chain_invariants, top_invariants, Invariant, LaxMatrix, SpectralCurve};
use dressing::linalg::CMat;
use dressing::ode::{Control, Dop853, Dop853Options, OdeSystem};
use dressing::top::{RMat, Top, TopState};
use num_complex::Complex64;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};

mod random;
use random::{c, random_cmat, Rng64};

fn integrate<S: OdeSystem>(sys: &mut S, y0: &[f64], x_end: f64, rtol: f64) -> Vec<f64> {
    let mut ode = Dop853::new(Dop853Options {
        rtol,
        atol: rtol * 1e-2,
        ..Dop853Options::default()
    });
    ode.solve(sys, 0.0, y0, x_end, &mut [], |_| Control::Continue)
        .expect("no blow-up on this interval")
        .y
}

/// Largest change of any invariant, relative to the size of the terms that form it
/// (`max(|I(0)|, scale)`): the integration error of an invariant is a multiple of rtol times
/// that size, whereas an invariant that is small by cancellation would inflate a purely
/// relative measure (e.g. tr P³ of a P with nearly symmetric spectrum).
fn max_drift(a: &[Invariant], b: &[Invariant]) -> (f64, String) {
    let mut worst = (0.0, String::new());
    for (i, j) in a.iter().zip(b) {
        assert_eq!(i.name, j.name);
        let r = i.change_vs_size(j.value);
        if r > worst.0 {
            worst = (r, i.name.clone());
        }
    }
    worst
}

/// Tolerance for invariants after a DOP853 run at `rtol` over x ∈ [0, 1]: with local error
/// control the global error is about rtol times the number of steps (≲ 30 here), and a
/// polynomial invariant of these well-scaled data (entries ≲ 1) inherits it with a condition
/// factor ≲ 3. So 1e2 · rtol; the largest drift seen over 300 random chains was 2.3e-12 at
/// rtol = 1e-12, a margin of 40.
fn invariant_tol(rtol: f64) -> f64 {
    1e2 * rtol
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, rng_seed: proptest::test_runner::RngSeed::Fixed(11), ..ProptestConfig::default() })]

    /// α = 0: every state-dependent coefficient of det(𝓛 + λI) and tr(C^k F) are constant.
    #[test]
    fn chain_invariants_alpha_zero(seed in any::<u64>(), d in 2usize..5) {
        let mut rng = Rng64::seed_from_u64(seed);
        let cm = CMat::identity(d, d) * c(1.5, 0.0) + random_cmat(&mut rng, d, 0.5 / d as f64);
        let s = ChainState { f: random_cmat(&mut rng, d, 0.4), b: random_cmat(&mut rng, d, 0.4) };
        let alpha = c(0.0, 0.0);
        let mut ch = Chain::new(cm.clone(), alpha).unwrap();
        let rtol = 1e-12;
        let y1 = integrate(&mut ch, &s.pack(), 1.0, rtol);
        let i0 = chain_invariants(&cm, alpha, 0.0, &s, true);
        let i1 = chain_invariants(&cm, alpha, 1.0, &ChainState::try_unpack(d, &y1).unwrap(), true);
        prop_assert_eq!(i0.len(), d + d * (d + 1));
        let (w, name) = max_drift(&i0, &i1);
        prop_assert!(w < invariant_tol(rtol), "{} drifts by {:e}", name, w);
        // and the state really moved (the test would not notice a frozen solution otherwise)
        let moved: f64 = s.pack().iter().zip(&y1).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        prop_assert!(moved > 1e-3);
    }

    /// α ≠ 0: spec B and tr(C^k F) − αx tr(C^k) are constant; tr CF itself is not.
    #[test]
    fn chain_invariants_alpha_nonzero(seed in any::<u64>(), d in 2usize..5) {
        let mut rng = Rng64::seed_from_u64(seed);
        let cm = CMat::identity(d, d) * c(1.5, 0.0) + random_cmat(&mut rng, d, 0.5 / d as f64);
        let s = ChainState { f: random_cmat(&mut rng, d, 0.4), b: random_cmat(&mut rng, d, 0.4) };
        let alpha = c(rng.gen_range(0.2..1.0), rng.gen_range(-0.5..0.5));
        let mut ch = Chain::new(cm.clone(), alpha).unwrap();
        let rtol = 1e-12;
        let y1 = integrate(&mut ch, &s.pack(), 1.0, rtol);
        let s1 = ChainState::try_unpack(d, &y1).unwrap();
        let i0 = chain_invariants(&cm, alpha, 0.0, &s, true);
        let i1 = chain_invariants(&cm, alpha, 1.0, &s1, true);
        prop_assert_eq!(i0.len(), 2 * d);
        let (w, name) = max_drift(&i0, &i1);
        prop_assert!(w < invariant_tol(rtol), "{} drifts by {:e}", name, w);
        // without the shift the trace grows by α tr(C) over x ∈ [0, 1]
        let g = (&cm * &s1.f).trace() - (&cm * &s.f).trace();
        prop_assert!((g - alpha * cm.trace()).norm() < 1e-9);
    }

    /// The top: H, tr P^k and the curve coefficients are constant; the frame stays orthogonal.
    #[test]
    fn top_invariants_hold(seed in any::<u64>(), d in 2usize..5) {
        let mut rng = Rng64::seed_from_u64(seed);
        let j: Vec<f64> = (0..d).map(|_| rng.gen_range(0.5..3.0)).collect();
        let mut top = Top::new(j, true).unwrap();
        let a = RMat::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
        let p = RMat::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
        let s = TopState { omega: &a - a.transpose(), p: &p + p.transpose(), g: Some(RMat::identity(d, d)) };
        let rtol = 1e-12;
        let y0 = top.pack(&s);
        let y1 = integrate(&mut top, &y0, 1.0, rtol);
        let s1 = top.try_unpack(&y1).unwrap();
        let i0 = top_invariants(&top, &s, true);
        let i1 = top_invariants(&top, &s1, true);
        let (w, name) = max_drift(&i0, &i1);
        prop_assert!(w < invariant_tol(rtol), "{} drifts by {:e}", name, w);
        // g' = Ωg keeps g orthogonal; DOP853 keeps it to its own global error
        prop_assert!(Top::frame_defect(s1.g.as_ref().unwrap()) < invariant_tol(rtol));
    }
}

/// d = 2, by hand: det(𝓛 + λ) = (l11 + λ)(l22 + λ) − l12 l21 with l_ij = μ²a_ij + μb_ij + c_ij,
/// expanded into its nine coefficients independently of the interpolation.
#[test]
fn curve_coefficients_d2_by_hand() {
    let mut rng = Rng64::seed_from_u64(11);
    for _ in 0..20 {
        let cm = random_cmat(&mut rng, 2, 1.0) + CMat::identity(2, 2) * c(2.0, 0.0);
        let f = random_cmat(&mut rng, 2, 3.0);
        let b = random_cmat(&mut rng, 2, 5.0);
        let lm = LaxMatrix::new(&cm, &f, &b);
        let curve = SpectralCurve::new(&lm);
        let (a, bb, cc) = (&lm.c2, &lm.c1, &lm.c0);
        // polynomial in μ of each entry: [c, b, a]
        let poly = |i: usize, j: usize| [cc[(i, j)], bb[(i, j)], a[(i, j)]];
        let mul = |p: [Complex64; 3], q: [Complex64; 3]| {
            let mut r = [c(0.0, 0.0); 5];
            for u in 0..3 {
                for v in 0..3 {
                    r[u + v] += p[u] * q[v];
                }
            }
            r
        };
        let p11 = poly(0, 0);
        let p22 = poly(1, 1);
        let prod = mul(p11, p22);
        let off = mul(poly(0, 1), poly(1, 0));
        // λ⁰: l11 l22 − l12 l21; λ¹: l11 + l22; λ²: 1
        let mut expect = [[c(0.0, 0.0); 5]; 3];
        for k in 0..5 {
            expect[0][k] = prod[k] - off[k];
        }
        for k in 0..3 {
            expect[1][k] = p11[k] + p22[k];
        }
        expect[2][0] = c(1.0, 0.0);
        for (bdeg, row) in expect.iter().enumerate() {
            for (adeg, want) in row.iter().copied().enumerate() {
                let got = curve.coeff(adeg, bdeg);
                // round-off of the interpolation: eps times the Cauchy bound, times the number
                // of nodes (15) for the summation
                let tol = 100.0 * f64::EPSILON * curve.coeff_scale(adeg, bdeg);
                assert!(
                    (got - want).norm() <= tol,
                    "c[{adeg},{bdeg}]: {got} vs {want} (tol {tol:e})"
                );
            }
        }
    }
}

/// d = 3, 4, 6: the interpolated polynomial reproduces det(𝓛(μ) + λI) at random points.
#[test]
fn curve_polynomial_matches_determinant() {
    let mut rng = Rng64::seed_from_u64(5);
    for d in [3usize, 4, 6] {
        let cm = random_cmat(&mut rng, d, 0.3) + CMat::identity(d, d) * c(1.0, 0.0);
        let lm = LaxMatrix::new(
            &cm,
            &random_cmat(&mut rng, d, 1.0),
            &random_cmat(&mut rng, d, 1.0),
        );
        let curve = SpectralCurve::new(&lm);
        for _ in 0..10 {
            let mu = c(rng.gen_range(-1.5..1.5), rng.gen_range(-1.5..1.5));
            let lambda = c(rng.gen_range(-3.0..3.0), rng.gen_range(-3.0..3.0));
            let mut m = lm.eval(mu);
            for i in 0..d {
                m[(i, i)] += lambda;
            }
            let det = m.determinant();
            let got = curve.eval(mu, lambda);
            // the size of the terms: the determinant of the entrywise moduli bounds it
            let scale = m
                .map(|z| c(z.norm(), 0.0))
                .determinant()
                .norm()
                .max(det.norm());
            assert!(
                (got - det).norm() < 1e-11 * scale.max(1.0),
                "d = {d}: {got} vs {det}"
            );
        }
        // exact degrees: the λ^d coefficient is 1 and the μ^{2d} one is det C²
        assert!((curve.coeff(0, d) - c(1.0, 0.0)).norm() < 1e-12);
        let dc2 = (&cm * &cm).determinant();
        assert!((curve.coeff(2 * d, 0) - dc2).norm() < 1e-11 * dc2.norm().max(1.0));
    }
}

/// The paper's curve of the 2-D top (proof of the Example 1 proposition):
/// μ⁴J1²J2² + μ²(J1+J2)²[H0 + (J1²+J2²)/(J1+J2)² λ] + λ² − R², H0 = ω² + βu.
#[test]
fn curve_of_the_2d_top_matches_the_paper() {
    let (j1, j2, w, u, v) = (1.0, 0.5, 5.055250296034367, -10.0, 0.3);
    let top = Top::new(vec![j1, j2], false).unwrap();
    let s = TopState {
        omega: RMat::from_row_slice(2, 2, &[0.0, w, -w, 0.0]),
        p: RMat::from_row_slice(2, 2, &[u, v, v, -u]),
        g: None,
    };
    let (cm, cs) = top.to_chain(&s);
    let curve = SpectralCurve::of_chain(&cm, &cs);
    let beta = (j1 - j2) / (j1 + j2);
    let h0 = w * w + beta * u;
    let s2 = (j1 + j2) * (j1 + j2);
    let r2 = u * u + v * v;
    let expect = [
        (4, 0, j1 * j1 * j2 * j2),
        (2, 0, s2 * h0),
        (2, 1, j1 * j1 + j2 * j2),
        (0, 2, 1.0),
        (0, 0, -r2),
        (1, 0, 0.0),
        (3, 0, 0.0),
        (1, 1, 0.0),
        (0, 1, 0.0),
    ];
    for (a, b, want) in expect {
        let got = curve.coeff(a, b);
        assert!(
            (got - c(want, 0.0)).norm() < 1e-12 * curve.coeff_scale(a, b),
            "c[{a},{b}] = {got}, paper {want}"
        );
    }
}

/// The genus of (specC) is (d − 1)² for generic data (the text after (specC)): d = 1, 2, 3, 4,
/// by Riemann–Hurwitz with the branch points counted by the argument principle.
#[test]
fn spectral_curve_has_genus_d_minus_one_squared() {
    let mut rng = Rng64::seed_from_u64(77);
    for d in 1usize..=4 {
        let cm = CMat::identity(d, d) * c(1.5, 0.0) + random_cmat(&mut rng, d, 0.5 / d as f64);
        let lm = LaxMatrix::new(
            &cm,
            &random_cmat(&mut rng, d, 0.4),
            &random_cmat(&mut rng, d, 0.4),
        );
        let (g, b) = dressing::lax::curve_genus(&lm, 20_000).unwrap();
        // an integer count: exact
        assert_eq!(
            g,
            ((d - 1) * (d - 1)) as f64,
            "d = {d}: {b} finite branch points"
        );
        assert_eq!(b, 2 * d * d - d);
    }
}

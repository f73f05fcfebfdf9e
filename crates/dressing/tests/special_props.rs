//! Identities of `dressing::special` as property tests: Pythagorean relations, the
//! differential equations (DLMF 22.13.1–3, 22.16.1), periodicity and the addition theorem
//! (DLMF 22.4, 22.8.1), the reciprocal-modulus form used in erratum E5, parity, and the
//! conservation law of erratum E11 along solutions of (phieq).

use dressing::special::{hermite_functions, jacobi, rw_quantities, JacobiParam, PhiEq};
use num_complex::Complex64;
use proptest::prelude::*;

const EPS: f64 = f64::EPSILON;

/// Any real parameter, with extra weight near 0 and 1 where the transformations switch.
fn any_m() -> impl Strategy<Value = f64> {
    prop_oneof![
        -10.0..10.0f64,
        (0.0..16.0f64).prop_map(|e| 1.0 - 10f64.powf(-e)),
        (1.0..16.0f64).prop_map(|e| 10f64.powf(-e)),
        (1.0..3.0f64),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, rng_seed: proptest::test_runner::RngSeed::Fixed(13), ..ProptestConfig::default() })]

    /// sn² + cn² = 1 and dn² + m sn² = 1 (DLMF 22.6.1), |u| ≤ 100, any m. Each side is a sum
    /// of two products of values with ≤ 5-ulp errors: ≤ 8ε relative to the terms' size.
    #[test]
    fn pythagoras(u in -100.0..100.0f64, m in any_m()) {
        let j = jacobi(u, m);
        prop_assert!((j.sn * j.sn + j.cn * j.cn - 1.0).abs() <= 8.0 * EPS, "{j:?}");
        let size = 1.0 + j.dn * j.dn + m.abs() * j.sn * j.sn;
        prop_assert!((j.dn * j.dn + m * j.sn * j.sn - 1.0).abs() <= 8.0 * EPS * size, "{j:?}");
        prop_assert!((j.am.sin() - j.sn).abs() <= 1e-15 * (1.0 + j.am.abs()));
        prop_assert!((j.am.cos() - j.cn).abs() <= 1e-15 * (1.0 + j.am.abs()));
    }

    /// sn' = cn dn, cn' = −sn dn, dn' = −m sn cn, am' = dn (DLMF 22.13.1–3, 22.16.1) by a
    /// fourth-order central difference with step h = 1e-3/s, s = √(1 + |m|) the frequency
    /// scale: truncation h⁴|f⁽⁵⁾|/30 ≈ 3e-14 and rounding ≈ 1.5ε/h ≈ 3e-13·s, so 1e-11·s.
    #[test]
    fn derivatives(u in -100.0..100.0f64, m in any_m()) {
        let s = (1.0 + m.abs()).sqrt();
        let h = 1e-3 / s;
        let p = JacobiParam::new(m);
        let at = |v: f64| p.eval(v);
        let (a2, a1, b1, b2) = (at(u + 2.0 * h), at(u + h), at(u - h), at(u - 2.0 * h));
        let d = |f: fn(&dressing::special::Jacobi) -> f64| (-f(&a2) + 8.0 * f(&a1) - 8.0 * f(&b1) + f(&b2)) / (12.0 * h);
        let j = at(u);
        let tol = 1e-11 * s * s;
        prop_assert!((d(|j| j.sn) - j.cn * j.dn).abs() <= tol, "sn' at {u}, {m}");
        prop_assert!((d(|j| j.cn) + j.sn * j.dn).abs() <= tol, "cn' at {u}, {m}");
        prop_assert!((d(|j| j.dn) + m * j.sn * j.cn).abs() <= tol, "dn' at {u}, {m}");
        prop_assert!((d(|j| j.am) - j.dn).abs() <= tol * (1.0 + u.abs()), "am' at {u}, {m}");
    }

    /// Periods for 0 ≤ m < 1 − 1e-9 (DLMF 22.4(ii)): sn, cn have period 4K, dn has 2K, and
    /// am(u + 2K) = am(u) + π. The only error beyond the functions' own few ulp is the
    /// rounding of u + 4K, |δ| ≤ ε(|u| + 4K)/2, times a derivative ≤ 1.
    #[test]
    fn periodicity(u in -100.0..100.0f64, m in 0.0..(1.0 - 1e-9)) {
        let p = JacobiParam::new(m);
        let kk = p.quarter_period();
        let a = p.eval(u);
        let b = p.eval(u + 4.0 * kk);
        let c2 = p.eval(u + 2.0 * kk);
        let tol = 8.0 * EPS + EPS * (u.abs() + 4.0 * kk);
        prop_assert!((a.sn - b.sn).abs() <= tol && (a.cn - b.cn).abs() <= tol);
        prop_assert!((a.dn - c2.dn).abs() <= tol && (a.sn + c2.sn).abs() <= tol);
        prop_assert!((c2.am - a.am - std::f64::consts::PI).abs() <= tol + 4.0 * EPS * a.am.abs());
    }

    /// The addition theorem sn(u+v) = (sn u cn v dn v + sn v cn u dn u)/(1 − m sn²u sn²v)
    /// (DLMF 22.8.1), on parameters where the denominator stays ≥ 0.1.
    #[test]
    fn addition_theorem(u in -50.0..50.0f64, v in -50.0..50.0f64,
                        m in prop_oneof![-5.0..0.9f64, 1.2..5.0f64]) {
        let (a, b, s) = (jacobi(u, m), jacobi(v, m), jacobi(u + v, m));
        let num = a.sn * b.cn * b.dn + b.sn * a.cn * a.dn;
        let den = 1.0 - m * a.sn * a.sn * b.sn * b.sn;
        let tol = 1e-14 * (1.0 + m.abs()) * (1.0 + (u + v).abs()) / den;
        prop_assert!((s.sn - num / den).abs() <= tol, "{} vs {}", s.sn, num / den);
    }

    /// The reciprocal-modulus transformation dn(z | m) = cn(√m z | 1/m) behind the libration
    /// formula of erratum E5, for m > 1 and for 0 < m < 1 (so that both code paths, the
    /// direct one and the transformed one, are exercised). The argument √m·z is rounded here,
    /// which costs ε|√m z| times a derivative ≤ √max(m, 1/m).
    #[test]
    fn errata_5_reciprocal_modulus(z in -30.0..30.0f64, m in prop_oneof![0.05..0.95f64, 1.05..20.0f64]) {
        let lhs = jacobi(z, m);
        let rhs = jacobi(m.sqrt() * z, 1.0 / m);
        let r = m.max(1.0 / m).sqrt();
        let tol = 16.0 * EPS + 4.0 * EPS * (m.sqrt() * z).abs() * r * r;
        prop_assert!((lhs.dn - rhs.cn).abs() <= tol, "dn {} vs cn {}", lhs.dn, rhs.cn);
        prop_assert!((lhs.cn - rhs.dn).abs() <= tol, "cn {} vs dn {}", lhs.cn, rhs.dn);
        prop_assert!((lhs.sn - rhs.sn / m.sqrt()).abs() <= tol * r, "sn");
    }

    /// Parity is exact: every step of the evaluation is odd or even in u (round-half-away
    /// reduction, odd/even libm functions), and likewise ψₙ(−x) = (−1)ⁿψₙ(x).
    #[test]
    fn parity_exact(u in -100.0..100.0f64, m in any_m(), x in -40.0..40.0f64) {
        let (a, b) = (jacobi(u, m), jacobi(-u, m));
        prop_assert_eq!(a.sn, -b.sn);
        prop_assert_eq!(a.cn, b.cn);
        prop_assert_eq!(a.dn, b.dn);
        prop_assert_eq!(a.am, -b.am);
        let mut p = vec![0.0; 64];
        let mut q = vec![0.0; 64];
        hermite_functions(x, &mut p);
        hermite_functions(-x, &mut q);
        for n in 0..64 {
            prop_assert_eq!(p[n], if n % 2 == 0 { q[n] } else { -q[n] });
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, rng_seed: proptest::test_runner::RngSeed::Fixed(13), ..ProptestConfig::default() })]

    /// erratum E11 along random solutions of (phieq): I = r'² + w² − 4k²r² is the same at
    /// x and at 0 (k ∈ [0.2, 2], |γ| ∈ [0.02, 2] of either sign, |x| ≤ 80). I = O(|φ|⁴)
    /// with cancellation, so the tolerance is 1e-13·(|φ|² + |φ'|²/k²)² (values good to ~1e-16).
    #[test]
    fn errata_11_invariant_conserved(k in 0.2..2.0f64, g in 0.02..2.0f64, neg in any::<bool>(),
                                     re0 in -1.0..1.0f64, im0 in -1.0..1.0f64,
                                     re1 in -1.0..1.0f64, im1 in -1.0..1.0f64,
                                     xs in proptest::collection::vec(-80.0..80.0f64, 8)) {
        let gamma = if neg { -g } else { g };
        let eq = PhiEq::new(k, gamma).unwrap();
        let (p0, dp0) = (Complex64::new(re0, im0), Complex64::new(re1, im1));
        let i0 = rw_quantities(k, p0, dp0).invariant;
        for &x in &xs {
            let (p, dp) = eq.solution(p0, dp0, x);
            let q = rw_quantities(k, p, dp);
            let size = (p.norm_sqr() + dp.norm_sqr() / (k * k)).powi(2) + 1e-300;
            prop_assert!((q.invariant - i0).abs() <= 1e-13 * size, "x = {x}: {} vs {i0}", q.invariant);
        }
    }
}

//! Example 1 (the 2-D top (2dtop) and the 3-D sets of the figure) against the numerics:
//! DOP853 runs of `Top` (Bog2), event-located periods, `SolutionPotential::from_top`,
//! `SpectralCurve`, the Floquet band scan and the algebraic route of Theorem 4.

use dressing::exact::example1::{
    problems, top3d, BandCase, BandFormula, Regime, Top2d, TOP3D_SETS,
};
use dressing::exact::{ExactError, NamedSystem};
use dressing::lax::SpectralCurve;
use dressing::ode::{Control, DenseSolution, Direction, Dop853, Dop853Options, Event, OdeSystem};
use dressing::spectral::algebraic::AlgebraicSpectrum;
use dressing::spectral::bands::{band_structure, BandOptions, EdgeKind};
use dressing::spectral::solution::SolutionPotential;
use dressing::spectral::Potential;
use num_complex::Complex64;
use std::collections::BTreeMap;

fn opts() -> Dop853Options {
    Dop853Options {
        rtol: 1e-13,
        atol: 1e-15,
        ..Dop853Options::default()
    }
}

/// Dense DOP853 solution of `Top` from the closed form's initial state over [0, t1].
fn integrate(sol: &Top2d, t1: f64) -> DenseSolution {
    let mut top = sol.top().unwrap();
    let y0 = top.pack(&sol.top_state(0.0));
    let mut dense = DenseSolution::new();
    Dop853::new(opts())
        .solve(&mut top, 0.0, &y0, t1, &mut [], |st| {
            dense.push(st);
            Control::Continue
        })
        .unwrap();
    dense
}

/// (J1, J2, ω0, u0, v0, regime): both signs of β and of ω, β = 0.
fn cases() -> Vec<(f64, f64, f64, f64, f64, Regime)> {
    vec![
        (1.0, 0.5, 5.0, 3.0, -4.0, Regime::Rotation),
        (1.0, 0.5, -3.0, -6.0, 8.0, Regime::Rotation),
        (1.0, 0.5, 1.0, -8.0, 6.0, Regime::Libration),
        (1.0, 0.5, -0.3, -9.0, -4.0, Regime::Libration),
        (0.5, 2.0, 0.7, 4.0, 3.0, Regime::Libration),
        (0.5, 2.0, 3.0, 4.0, -3.0, Regime::Rotation),
        (1.0, 1.0, 2.0, 3.0, 4.0, Regime::Rotation),
        (1.0, 0.1, 0.05, -2.0, 0.1, Regime::Libration),
    ]
}

#[test]
fn omega_u_v_match_dop853_over_several_periods() {
    let mut worst = 0.0f64;
    for (j1, j2, w0, u0, v0, regime) in cases() {
        let sol = Top2d::new(j1, j2, w0, u0, v0).unwrap();
        assert_eq!(sol.regime(), regime, "{j1} {j2} {w0} {u0} {v0}");
        let t = sol.period().unwrap();
        let n_per = 5.0;
        let dense = integrate(&sol, n_per * t);
        let scale = sol.amplitude().max(sol.r());
        let mut y = vec![0.0; 4];
        let mut err = 0.0f64;
        for k in 0..=1000 {
            let x = n_per * t * k as f64 / 1000.0;
            dense.eval(x, &mut y).unwrap();
            let [w, u, v] = sol.state(x);
            err = err
                .max((w - y[0]).abs())
                .max((u - y[1]).abs())
                .max((v - y[2]).abs());
        }
        let rel = err / scale;
        eprintln!(
            "closed form vs DOP853 ({regime:?}, beta = {:.3}): {rel:.2e}",
            sol.beta()
        );
        assert!(rel < 1e-10, "{j1} {j2} {w0} {u0} {v0}: {rel:e}");
        // the initial state is reproduced
        let s0 = sol.state(0.0);
        for (a, b) in s0.iter().zip([w0, u0, v0]) {
            assert!((a - b).abs() < 4e-15 * scale, "{s0:?} vs {w0} {u0} {v0}");
        }
        worst = worst.max(rel);
    }
    eprintln!("worst closed form vs DOP853: {worst:.2e}");
}

#[test]
fn separatrix_matches_dop853() {
    // β = 1/3, R = 3, u0 = −3, v0 = 0: H0 = |β|R = 1 needs ω0² = 2
    let sol = Top2d::new(1.0, 0.5, 2f64.sqrt(), -3.0, 0.0).unwrap();
    assert_eq!(sol.regime(), Regime::Separatrix);
    assert_eq!(sol.period(), None);
    let dense = integrate(&sol, 4.0);
    let mut y = vec![0.0; 4];
    let mut err = 0.0f64;
    for k in 0..=400 {
        let x = 4.0 * k as f64 / 400.0;
        dense.eval(x, &mut y).unwrap();
        let s = sol.state(x);
        for i in 0..3 {
            err = err.max((s[i] - y[i]).abs());
        }
    }
    eprintln!("separatrix closed form vs DOP853: {err:.2e}");
    assert!(err < 1e-10 * 3.0);
}

#[test]
fn equilibria_are_constant() {
    for (w0, u0, v0) in [(0.0, -3.0, 0.0), (0.0, 3.0, 0.0), (1.5, 0.0, 0.0)] {
        let sol = Top2d::new(1.0, 0.5, w0, u0, v0).unwrap();
        assert_eq!(sol.regime(), Regime::Equilibrium);
        assert_eq!(sol.state(7.3), [w0, u0, v0]);
        assert_eq!(sol.period(), None);
    }
}

#[test]
fn period_matches_event_located_returns() {
    for (j1, j2, w0, u0, v0, regime) in cases() {
        let sol = Top2d::new(j1, j2, w0, u0, v0).unwrap();
        let t = sol.period().unwrap();
        let mut top = sol.top().unwrap();
        let y0 = top.pack(&sol.top_state(0.0));
        let mut f0 = vec![0.0; 4];
        top.rhs(0.0, &y0, &mut f0);
        let (yc, fc) = (y0.clone(), f0.clone());
        let mut ev = [Event::new(
            move |_, y: &[f64]| {
                y.iter()
                    .zip(&yc)
                    .zip(&fc)
                    .map(|((a, b), f)| (a - b) * f)
                    .sum::<f64>()
            },
            Direction::Rising,
            false,
        )];
        let out = Dop853::new(opts())
            .solve(&mut top, 0.0, &y0, 4.5 * t, &mut ev, |_| Control::Continue)
            .unwrap();
        let scale = 1.0 + sol.amplitude() + sol.r();
        let returns: Vec<f64> = out
            .events
            .iter()
            .filter(|h| {
                h.y.iter()
                    .zip(&y0)
                    .map(|(a, b)| (a - b).powi(2))
                    .sum::<f64>()
                    .sqrt()
                    < 1e-6 * scale
            })
            .map(|h| h.x)
            .collect();
        assert_eq!(returns.len(), 4, "{regime:?}: {returns:?}");
        let mut err = 0.0f64;
        for (n, x) in returns.iter().enumerate() {
            err = err.max((x - (n + 1) as f64 * t).abs() / ((n + 1) as f64 * t));
        }
        eprintln!("period {t:.12} ({regime:?}): event returns rel. err {err:.2e}");
        assert!(err < 1e-10, "{regime:?}: {returns:?} vs {t}");
    }
}

#[test]
fn utoptil_matches_solution_potential_and_utop_matches_schbog() {
    for (j1, j2, w0, u0, v0, _) in cases() {
        let sol = Top2d::new(j1, j2, w0, u0, v0).unwrap();
        let t = sol.period().unwrap();
        let top = sol.top().unwrap();
        let pot = SolutionPotential::from_top(&top, &sol.top_state(0.0), 3.0 * t).unwrap();
        let tp = pot.found_period().unwrap();
        assert!((tp - t).abs() < 1e-10 * t, "period {tp} vs {t}");
        let closed = sol.potential();
        assert_eq!(closed.period(), Some(t));
        let scale = sol.r() + sol.h0().abs() + 1.0;
        let mut err = 0.0f64;
        let mut err_utop = 0.0f64;
        for k in 0..200 {
            let x = 1.7 * t * k as f64 / 200.0;
            let a = pot.eval(x);
            let b = closed.eval(x);
            let ut = sol.utoptil(x);
            for i in 0..2 {
                for l in 0..2 {
                    err = err.max((a[(i, l)] - b[(i, l)]).norm());
                    assert_eq!(b[(i, l)].re, ut[i][l]);
                }
            }
            // (Utop) = Ω² − Ω' + P with Ω' from (Bog2) at the closed-form state
            let s = sol.top_state(x);
            let ds = top.derivative(&s);
            let u = &s.omega * &s.omega - &ds.omega + &s.p;
            let up = sol.utop(x);
            for i in 0..2 {
                for l in 0..2 {
                    err_utop = err_utop.max((u[(i, l)] - up[i][l]).abs());
                }
            }
        }
        eprintln!(
            "(Utoptil) vs SolutionPotential: {:.2e}; (Utop) vs (schbog): {:.2e}",
            err / scale,
            err_utop / scale
        );
        assert!(err < 1e-10 * scale, "{err:e}");
        assert!(err_utop < 1e-13 * scale, "{err_utop:e}");
    }
}

#[test]
fn spectop_coefficients_match_spectral_curve() {
    for (j1, j2, w0, u0, v0, _) in cases() {
        let sol = Top2d::new(j1, j2, w0, u0, v0).unwrap();
        let top = sol.top().unwrap();
        let curve_t = sol.spectral_curve();
        for t in [0.0, 0.37, 2.1] {
            let (c, cs) = top.to_chain(&sol.top_state(t));
            let sc = SpectralCurve::of_chain(&c, &cs);
            for a in 0..=4 {
                for b in 0..=2 {
                    let got = sc.coeff(a, b);
                    let want = curve_t.mu_coefficient(a, b);
                    let tol = 1e-12 * (sc.coeff_scale(a, b) + want.abs() + 1.0);
                    assert!(
                        (got - Complex64::new(want, 0.0)).norm() < tol,
                        "c[{a},{b}] = {got} vs {want}"
                    );
                }
            }
            // a root ρ of (Spectop) gives a zero of det(𝓛(μ) + λI), μ = −iρ/√(J1J2)
            for lambda in [-3.0, 0.5, 20.0] {
                let [_, p1, p0] = curve_t.rho_coefficients(lambda);
                let z = Complex64::new(p1 * p1 - 4.0 * p0, 0.0).sqrt();
                let rho2 = (Complex64::new(-p1, 0.0) + z) * 0.5;
                let rho = rho2.sqrt();
                let mu = Complex64::new(0.0, -1.0) * rho / (j1 * j2).sqrt();
                let val = sc.eval(mu, Complex64::new(lambda, 0.0));
                let size = (j1 * j2).powi(2) * mu.norm().powi(4) + lambda * lambda + 100.0;
                assert!(val.norm() < 1e-11 * size, "{val} at λ = {lambda}");
            }
        }
    }
}

#[test]
fn paper_critical_values() {
    // δ = 1/2, R = 10: h± = ±15, h* = 25 (printed)
    let b = BandFormula::new(0.5, 10.0, 10.0).unwrap();
    assert_eq!(b.case, BandCase::A);
    let (hm, hp) = b.h_pm();
    assert!((hm + 15.0).abs() < 1e-13 && (hp - 15.0).abs() < 1e-13);
    assert!((b.h_star() - 25.0).abs() < 1e-13);
    let b = BandFormula::new(0.5, 10.0, 100.0).unwrap();
    assert_eq!(b.case, BandCase::B);
    let l0 = b.lambda0.unwrap();
    assert!(b.discriminant(l0).abs() < 1e-11 * 1e4);
    assert!(l0 < -10.0);
    // the named problem's h and δ
    let sol = Top2d::from_spectral(1.0, 0.5, 10.0, 100.0).unwrap();
    assert!((sol.h() - 100.0).abs() < 1e-12 && (sol.r() - 10.0).abs() < 1e-14);
    assert_eq!(sol.spectral_curve().bands().unwrap().case, BandCase::B);
    // out of the domain
    assert!(BandFormula::new(0.5, 10.0, -16.0).is_err());
    assert!(BandFormula::new(-0.5, 10.0, 1.0).is_err());
    assert!(BandFormula::new(0.5, f64::NAN, 1.0).is_err());
    assert!(Top2d::from_spectral(1.0, 0.5, 10.0, -16.0).is_err());
    assert!(Top2d::new(0.0, 1.0, 1.0, 1.0, 1.0).is_err());
    assert!(Top2d::new(1.0, 1.0, f64::INFINITY, 1.0, 1.0).is_err());
}

/// The band formula against the Floquet band scan of the closed-form (Utoptil), and the
/// multiplicities against the algebraic route.
#[test]
fn band_formula_matches_floquet_band_structure() {
    // (δ, R, h): libration (case A), rotation case A, rotation case B, δ > 1 case B, δ = 1
    let sets = [
        (0.5, 2.0, 0.0, Regime::Libration, BandCase::A),
        (0.5, 2.0, 4.0, Regime::Rotation, BandCase::A),
        (0.5, 2.0, 8.0, Regime::Rotation, BandCase::B),
        (3.0, 1.0, 6.0, Regime::Rotation, BandCase::B),
        (0.25, 1.0, -2.0, Regime::Libration, BandCase::A),
        // the paper's two cases (figure fig:spec2dtop)
        (0.5, 10.0, 10.0, Regime::Libration, BandCase::A),
        (0.5, 10.0, 100.0, Regime::Rotation, BandCase::B),
    ];
    for (delta, r, h, regime, case) in sets {
        let sol = Top2d::from_spectral(1.0, delta, r, h).unwrap();
        assert_eq!(sol.regime(), regime);
        let bf = BandFormula::new(delta, r, h).unwrap();
        assert_eq!(bf.case, case);
        let pot = sol.potential();
        let lo = bf.lambda0.unwrap_or(-r) - 1.5;
        let hi = r + 1.5;
        let bs = band_structure(&pot, lo, hi, &BandOptions::default()).unwrap();
        let est = bs.certificate.as_ref().unwrap().eigenvalue_error;
        let want = bf.edges();
        assert_eq!(
            bs.edges.len(),
            want.len(),
            "{delta} {r} {h}: {:#?}",
            bs.edges
        );
        let mut err = 0.0f64;
        for (e, &(lam, below, above)) in bs.edges.iter().zip(&want) {
            assert_eq!(
                (e.mult_below, e.mult_above),
                (below, above),
                "{delta} {r} {h}"
            );
            err = err.max((e.lambda - lam).abs());
            assert!(
                (e.lambda - lam).abs() < 1e-9,
                "{}: {} vs {lam}",
                e.kind.name(),
                e.lambda
            );
            // erratum E6: ±R antiperiodic for rotations, periodic for librations; λ0 resonance
            let kind = if Some(lam) == bf.lambda0 {
                EdgeKind::Resonance
            } else if regime == Regime::Rotation {
                EdgeKind::Antiperiodic
            } else {
                EdgeKind::Periodic
            };
            assert_eq!(e.kind, kind, "{delta} {r} {h} at {lam}");
        }
        let mults: Vec<usize> = bs.bands.iter().map(|b| b.multiplicity).collect();
        let want_m: Vec<usize> = bf.bands().iter().map(|b| b.multiplicity).collect();
        assert_eq!(mults, want_m);
        eprintln!(
            "bands (δ = {delta}, R = {r}, h = {h}, {case:?}, {regime:?}): edges to {err:.1e} \
             (monodromy est {est:.1e}), λ0 = {:?}",
            bf.lambda0
        );
        // the algebraic route of Theorem 4 and the direct count of (Spectop)
        let top = sol.top().unwrap();
        let alg = AlgebraicSpectrum::from_top(&top, &sol.top_state(0.0)).unwrap();
        for k in 0..=200 {
            let lam = lo + (hi + 10.0 - lo) * (k as f64 + 0.5) / 201.0;
            assert_eq!(alg.multiplicity(lam), bf.multiplicity(lam), "λ = {lam}");
            let want = bf
                .bands()
                .iter()
                .find(|b| lam > b.lo && lam < b.hi)
                .map_or(0, |b| b.multiplicity);
            assert_eq!(bf.multiplicity(lam), want, "λ = {lam}");
        }
    }
}

#[test]
fn top3d_sets_build_and_have_multiplicity_six_above_spec_p() {
    assert_eq!(TOP3D_SETS[1].u, [1.0, 2.0]);
    for n in 1..=4 {
        let (top, s) = top3d(n).unwrap();
        top.check_state(&s).unwrap();
        assert!((s.p.trace()).abs() < 1e-15);
        let alg = AlgebraicSpectrum::from_top(&top, &s).unwrap();
        let l1 = alg
            .eigenvalues_of_p()
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let sc = 1.0 + l1.abs();
        for d in [1e-6, 1e-3, 0.1, 1.0, 10.0, 1e3, 1e5] {
            assert_eq!(alg.multiplicity(l1 + d * sc), 6, "set {n}, λ = λ1 + {d}");
        }
        assert!(alg.edges(l1 + 1e-9 * sc, 1e7).is_empty(), "set {n}");
        eprintln!(
            "3-D set {n}: λ1 = {l1:.6}, edges {:?}",
            alg.edges(f64::NEG_INFINITY, f64::INFINITY)
                .iter()
                .map(|e| (e.lambda, e.mult_below, e.mult_above))
                .collect::<Vec<_>>()
        );
    }
    assert!(matches!(top3d(0), Err(ExactError::Parameter { .. })));
    assert!(top3d(5).is_err());
}

#[test]
fn named_problems_build_and_pass_check_state() {
    let ps = problems();
    let names: Vec<&str> = ps.iter().map(|p| p.name).collect();
    for n in [
        "top2d", "top2d-ic", "top3d-1", "top3d-2", "top3d-3", "top3d-4",
    ] {
        assert!(names.contains(&n), "{n} missing");
    }
    for p in &ps {
        assert!(p.label == "(2dtop)" || p.label == "(Bog2)");
        assert!(!p.summary.contains('\n'));
        match (p.build)(&BTreeMap::new()).unwrap() {
            NamedSystem::Top(top, s) => top.check_state(&s).unwrap(),
            _ => panic!("{} does not build a top", p.name),
        }
    }
    let top2d = ps.iter().find(|p| p.name == "top2d").unwrap();
    if let NamedSystem::Top(top, s) = (top2d.build)(&BTreeMap::new()).unwrap() {
        // case B of the paper: δ = 1/2, R = 10, h = 100
        let (w, u, v) = (s.omega[(0, 1)], s.p[(0, 0)], s.p[(0, 1)]);
        let sol = Top2d::new(top.j()[0], top.j()[1], w, u, v).unwrap();
        assert!((sol.h() - 100.0).abs() < 1e-12);
        assert!((sol.delta() - 0.5).abs() < 1e-15 && (sol.r() - 10.0).abs() < 1e-14);
    }
    let ic = ps.iter().find(|p| p.name == "top2d-ic").unwrap();
    let mut g = BTreeMap::new();
    g.insert("J1".to_string(), -1.0);
    assert!((ic.build)(&g).is_err());
    g.clear();
    g.insert("h".to_string(), -1e3);
    assert!((top2d.build)(&g).is_err());
}

/// erratum E1 and 14: the e(2) bracket {ω,u} = v, {ω,v} = −u, {u,v} = 0 with H = ω² + βu
/// generates (2dtop) = (Bog2) and has the Casimir u² + v²; the printed {ω,v} = −uv does
/// neither. `Top::hamiltonian` is −(J1 + J2)(ω² + βu).
#[test]
fn bracket_and_hamiltonian() {
    let (j1, j2) = (1.0, 0.4);
    let beta = (j1 - j2) / (j1 + j2);
    for (w, u, v) in [(0.7, 1.3, -2.1), (-1.1, -0.4, 0.9), (2.0, 3.0, 0.5)] {
        let sol = Top2d::new(j1, j2, w, u, v).unwrap();
        let mut top = sol.top().unwrap();
        let y = top.pack(&sol.top_state(0.0));
        let mut f = vec![0.0; 4];
        top.rhs(0.0, &y, &mut f);
        // {x, H} with H = ω² + βu: {ω,H} = β{ω,u}, {u,H} = 2ω{u,ω}, {v,H} = 2ω{v,ω}
        for wv in [-u, -u * v] {
            let (wu, uv) = (v, 0.0);
            let field = [beta * wu, -2.0 * w * wu + beta * uv, -2.0 * w * wv];
            let casimir = 2.0 * u * (-wu) + 2.0 * v * (-wv); // {R², ω}
            let generates = (field[0] - f[0]).abs() < 1e-14
                && (field[1] - f[1]).abs() < 1e-14
                && (field[2] - f[2]).abs() < 1e-14;
            if wv == -u {
                assert!(generates && casimir.abs() < 1e-14, "{field:?} vs {f:?}");
            } else {
                assert!(!generates && casimir.abs() > 1e-3);
            }
        }
        let h = top.hamiltonian(&sol.top_state(0.0));
        assert!((h + (j1 + j2) * (w * w + beta * u)).abs() < 1e-13);
        assert!((sol.h0() - (w * w + beta * u)).abs() < 1e-15);
    }
}

/// erratum E5: in libration the amplitude of ω is A = √(|β|R + H0), the frequency
/// √(2|β|R); and (omega) with k² > 1 is the same function as the cn form.
#[test]
fn libration_amplitude_and_the_dn_form() {
    let sol = Top2d::new(1.0, 0.5, 1.0, -8.0, 6.0).unwrap();
    assert_eq!(sol.regime(), Regime::Libration);
    let t = sol.period().unwrap();
    let dense = integrate(&sol, t);
    let mut y = vec![0.0; 4];
    let mut wmax = 0.0f64;
    for k in 0..=4000 {
        dense.eval(t * k as f64 / 4000.0, &mut y).unwrap();
        wmax = wmax.max(y[0].abs());
    }
    let b = sol.beta().abs();
    let a_amp = (b * sol.r() + sol.h0()).sqrt();
    let freq = (2.0 * b * sol.r()).sqrt();
    assert!((wmax - a_amp).abs() < 1e-6 * a_amp, "{wmax} vs A = {a_amp}");
    assert!(
        (wmax - freq).abs() > 0.1,
        "max |ω| = {wmax}, √(2|β|R) = {freq}"
    );
    // ω = A dn(At + z, k) with k² = 2|β|R/A² > 1 equals A cn(√(2|β|R) t + kz, 1/k²)
    let k2 = 2.0 * b * sol.r() / (a_amp * a_amp);
    assert!((1.0 / k2 - sol.parameter()).abs() < 1e-14);
    let z0 = 0.3;
    for x in [0.0, 0.4, 1.7] {
        let dn_form = a_amp * dressing::special::dn(a_amp * x + z0, k2);
        let cn_form = a_amp * dressing::special::cn(freq * x + k2.sqrt() * z0, 1.0 / k2);
        assert!((dn_form - cn_form).abs() < 1e-13);
    }
}

/// Case A ⇔ −|β|R ≤ H0 < (1 + β²)R/2, and h± ⇔ H± = ±βR (Example 1).
#[test]
fn case_boundaries_in_energy() {
    for delta in [0.2, 0.5, 0.9, 2.5] {
        let r = 3.0;
        let beta: f64 = (1.0 - delta) / (1.0 + delta);
        let to_h = |h0: f64| (1.0 + delta) * (1.0 + delta) / delta * h0;
        let bf = BandFormula::new(delta, r, 1.0).unwrap();
        assert!((bf.h_star() - to_h((1.0 + beta * beta) * r / 2.0)).abs() < 1e-12);
        assert!((bf.h_pm().1 - to_h(beta.abs() * r)).abs() < 1e-12);
        assert!((bf.h_pm().0 - to_h(-beta.abs() * r)).abs() < 1e-12);
    }
}

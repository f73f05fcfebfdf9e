//! Example 2 (self-adjoint reduction): closed forms of `dressing::exact::example2` against
//! DOP853 integrations of the chain (fbtop), the Floquet band scan and the Hermite–Galerkin
//! levels.

use dressing::chain::{Chain, ChainState};
use dressing::exact::example2::*;
use dressing::exact::{ExactError, NamedSystem};
use dressing::linalg::CMat;
use dressing::ode::magnus::MagnusOrder;
use dressing::ode::{self, Control, Dop853, Dop853Options};
use dressing::spectral::bands::{band_structure, BandOptions, EdgeKind};
use dressing::spectral::discrete::oscillator_levels;
use dressing::spectral::floquet::Monodromy;
use dressing::spectral::potential::PseudoMathieu;
use dressing::spectral::Potential;
use nalgebra::{Matrix2, Vector2};
use num_complex::Complex64;
use std::collections::BTreeMap;
use std::f64::consts::PI;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

fn tight() -> Dop853 {
    Dop853::new(Dop853Options {
        rtol: 1e-13,
        atol: 1e-14,
        ..Dop853Options::default()
    })
}

/// Max |entry| of a complex matrix minus a real one.
fn diff(a: &CMat, b: &Matrix2<f64>) -> f64 {
    let mut m = 0.0f64;
    for i in 0..2 {
        for j in 0..2 {
            m = m.max((a[(i, j)] - c(b[(i, j)], 0.0)).norm());
        }
    }
    m
}

fn real(a: &CMat) -> Matrix2<f64> {
    Matrix2::new(a[(0, 0)].re, a[(0, 1)].re, a[(1, 0)].re, a[(1, 1)].re)
}

/// Integrate the chain from x = 0 through the points `xs`, returning the states there.
fn integrate(chain: &mut Chain, s0: &ChainState, xs: &[f64]) -> Vec<ChainState> {
    let mut solver = tight();
    let mut y = s0.pack();
    let mut x = 0.0;
    let mut out = Vec::new();
    for &xe in xs {
        let o = solver
            .solve(chain, x, &y, xe, &mut [], |_| Control::Continue)
            .unwrap();
        y = o.y;
        x = xe;
        out.push(ChainState::try_unpack(2, &y).unwrap());
    }
    out
}

#[test]
fn alpha_zero_solution_matches_dop853_and_e1u() {
    for (k1, k2, w0, w1) in [
        (1.0, 0.5, 0.5, 0.0),
        (0.7, -1.3, -0.9, 1.1),
        (2.0, 0.8, 1.2, -0.4),
    ] {
        let s = PseudoMathieuChain::new(k1, k2, w0, w1).unwrap();
        let mut chain = s.chain().unwrap();
        let period = s.period().unwrap();
        let xs: Vec<f64> = (1..=40).map(|j| j as f64 * 5.0 * period / 40.0).collect();
        let states = integrate(&mut chain, &s.state(0.0), &xs);
        let (mut ef, mut eu, mut ed) = (0.0f64, 0.0f64, 0.0f64);
        for (st, &x) in states.iter().zip(&xs) {
            ef = ef.max(diff(&st.f, &s.f(x)));
            assert!(st.b.norm() < 1e-14);
            // (e1:u): U = F² − F' with F' from (fbtop) at the integrated state
            let d = chain.derivative(st);
            ed = ed.max(diff(&d.f, &s.df(x)));
            let u = &st.f * &st.f - &d.f;
            eu = eu.max(diff(&u, &s.potential(x)));
            // (sys3) with α = 0 on the closed form
            let (f, g, h) = s.fgh(x);
            let df = s.df(x);
            let ka = s.kappa();
            assert!((df[(0, 0)] + ka * (f + h) * g).abs() < 1e-12);
            assert!((df[(1, 1)] - ka * (f + h) * g).abs() < 1e-12);
            assert!((2.0 * df[(0, 1)] - ka * (f * f - h * h)).abs() < 1e-12);
        }
        println!(
            "α=0 ({k1},{k2},{w0},{w1}) 5 periods: |ΔF| {ef:.1e}, |ΔF'| {ed:.1e}, |ΔU| {eu:.1e}"
        );
        assert!(ef < 1e-11, "F error {ef:e}");
        assert!(ed < 1e-10 && eu < 1e-10, "F' {ed:e}, U {eu:e}");
    }
}

#[test]
fn pseudo_mathieu_bloch_solutions() {
    let mut worst = 0.0f64;
    for a in [0.6, 2.0, 3.0] {
        let u = PseudoMathieu { a };
        let mut cases: Vec<(Complex64, f64)> = Vec::new();
        for lambda in [-0.05, 0.3, 1.7, 2.9, 6.5, 20.0] {
            for z in chareq_rho_squared(a, lambda) {
                cases.push((z.sqrt(), lambda));
                cases.push((-z.sqrt(), lambda));
            }
        }
        // ρ = 0 at λ = 1 ± A (erratum E16: the printed φ₀ vanishes at λ = 1 + A)
        cases.push((c(0.0, 0.0), 1.0 + a));
        cases.push((c(0.0, 0.0), 1.0 - a));
        for (rho, lambda) in cases {
            let l = c(lambda, 0.0);
            assert!(chareq(a, rho, l).norm() < 1e-10 * (1.0 + lambda * lambda));
            let phi0 = eigenvector(a, rho, l);
            assert!(phi0[0].norm() + phi0[1].norm() > 1e-3);
            for j in 0..=40 {
                let x = -3.0 + 0.17 * j as f64;
                let [p, _, p2] = bloch_solution(a, rho, l, x);
                let um = u.eval(x);
                let mut r = 0.0f64;
                let mut scale = 0.0f64;
                for i in 0..2 {
                    let up = um[(i, 0)] * p[0] + um[(i, 1)] * p[1];
                    r = r.max((-p2[i] + up - l * p[i]).norm());
                    scale = scale.max(p2[i].norm() + up.norm() + lambda.abs() * p[i].norm());
                }
                worst = worst.max(r / scale);
            }
        }
    }
    // the printed φ₀ = (2iρ, λ − A − 1 − ρ²) vanishes at ρ = 0, λ = 1 + A; ours does not
    let a = 3.0;
    let (rho, l) = (c(0.0, 0.0), c(1.0 + a, 0.0));
    let printed = [c(0.0, 2.0) * rho, l - a - 1.0 - rho * rho];
    assert_eq!(printed[0].norm() + printed[1].norm(), 0.0);
    assert!(eigenvector(a, rho, l)[0].norm() > 1.0);
    println!("pseudo-Mathieu Bloch residual (relative) {worst:.1e}");
    assert!(worst < 1e-12, "{worst:e}");
}

#[test]
fn pseudo_mathieu_bands_and_gaps_against_floquet() {
    for a in [0.6, 1.7, 2.0, 3.0] {
        let u = PseudoMathieu { a };
        let (lo, hi) = (-4.0, 30.0);
        let (mono, _) = Monodromy::converged(&u, MagnusOrder::Six, &[lo, hi], 1e-14).unwrap();
        let bs = band_structure(&u, lo, hi, &BandOptions::default()).unwrap();
        let want: Vec<_> = bands(a)
            .unwrap()
            .into_iter()
            .filter(|b| b.hi > lo && b.lo < hi)
            .map(|mut b| {
                b.lo = b.lo.max(lo);
                b.hi = b.hi.min(hi);
                b
            })
            .collect();
        assert_eq!(bs.bands.len(), want.len(), "A = {a}: {:?}", bs.bands);
        let mut eb = 0.0f64;
        for (g, w) in bs.bands.iter().zip(&want) {
            assert_eq!(g.multiplicity, w.multiplicity, "A = {a}");
            eb = eb.max((g.lo - w.lo).abs()).max((g.hi - w.hi).abs());
        }
        let we = edges(a).unwrap();
        assert_eq!(bs.edges.len(), we.len(), "A = {a}: {:?}", bs.edges);
        for (g, (l, kind)) in bs.edges.iter().zip(&we) {
            eb = eb.max((g.lambda - l).abs());
            if a != 2.0 {
                assert_eq!(g.kind, *kind, "A = {a} at {l}");
            }
        }
        // the paper's inequalities against the Floquet multiplicity at sample points
        for j in 0..60 {
            let l = lo + 0.5731 * j as f64 + 0.013;
            if bands(a).unwrap().iter().any(|b| (b.lo - l).abs() < 1e-3) {
                continue;
            }
            assert_eq!(
                mono.analyse(l).unwrap().multiplicity,
                multiplicity(a, l),
                "A={a} λ={l}"
            );
        }
        // closed gaps in the interior of bands
        let inside = |l: f64| want.iter().any(|b| b.lo + 1e-6 < l && l < b.hi - 1e-6);
        let wg: Vec<_> = closed_gaps(a, 10)
            .unwrap()
            .into_iter()
            .filter(|g| inside(g.lambda))
            .collect();
        let mut got = bs.closed_gaps.clone();
        got.sort_by(|x, y| x.lambda.total_cmp(&y.lambda));
        assert_eq!(got.len(), wg.len(), "A = {a}: {got:?} vs {wg:?}");
        let mut eg = 0.0f64;
        for (g, w) in got.iter().zip(&wg) {
            assert_eq!(g.kind, w.kind);
            eg = eg.max((g.lambda - w.lambda).abs());
        }
        println!(
            "A = {a}: band edges err {eb:.1e}, {} closed gaps err {eg:.1e}",
            wg.len()
        );
        assert!(eb < 1e-8 && eg < 1e-9, "{eb:e} {eg:e}");
    }
    // the paper's A = 2 values
    let g = closed_gaps(2.0, 2).unwrap();
    assert!((g[0].lambda - (2.0 - 2.0 * 2f64.sqrt())).abs() < 1e-15);
    assert_eq!(g[0].kind, EdgeKind::Periodic);
    assert!((g[1].lambda - (5.0 - 2.0 * 5f64.sqrt())).abs() < 1e-15);
    assert_eq!(g[1].kind, EdgeKind::Antiperiodic);
}

#[test]
fn remark_change_of_variables_and_errata_17() {
    let mut worst = 0.0f64;
    for (k1, k2, w0, w1) in [
        (1.0, 0.5, 0.5, 0.0),
        (0.7, -1.3, -0.9, 1.1),
        (2.0, 0.8, 1.2, -0.4),
    ] {
        let s = PseudoMathieuChain::new(k1, k2, w0, w1).unwrap();
        let a = s.remark_amplitude();
        for (mr, mi, nr, ni) in [
            (0.3, 0.0, 1.0, 0.5),
            (-1.2, 0.7, 0.2, -2.0),
            (2.5, -0.4, 3.0, 0.0),
        ] {
            let (mu, nu) = (c(mr, mi), c(nr, ni));
            let (rho, lambda) = s.remark_map(mu, nu);
            // an identity of polynomials in (μ, ν)
            let d = chareq(a, rho, lambda) - s.chain_curve(mu, nu);
            worst = worst.max(d.norm());
            for nu in s.chain_curve_nu(mu) {
                assert!(s.chain_curve(mu, nu).norm() < 1e-12);
                let (rho, lambda) = s.remark_map(mu, nu);
                worst = worst.max(chareq(a, rho, lambda).norm());
            }
        }
        // the curve is that of the solution: det(μC² − (CF + FC) − νI) at x = 0.7
        let f = s.f(0.7);
        let cm = rotation(w0);
        let mu = c(0.4, 0.3);
        let m = (cm * cm).map(|v| c(v, 0.0)) * mu - (cm * f + f * cm).map(|v| c(v, 0.0));
        let nu = c(-0.3, 1.1);
        let det = (m[(0, 0)] - nu) * (m[(1, 1)] - nu) - m[(0, 1)] * m[(1, 0)];
        assert!((det - s.chain_curve(mu, nu)).norm() < 1e-12);
        // erratum E17: A = 2k₂cos ω₀ is 2β/γ² only when k₁ sin²ω₀ = 1
        let r = s.rescaled_amplitude().unwrap();
        assert!((r - a).abs() > 1e-3, "({k1},{k2},{w0}) {r} vs {a}");
        let t = PseudoMathieuChain::new(1.0 / w0.sin().powi(2), k2, w0, w1).unwrap();
        assert!((t.rescaled_amplitude().unwrap() - t.remark_amplitude()).abs() < 1e-12);
        // the rescaling itself: ψ_A(γx + δ/2) solves (e1:u) at γ²λ + k²
        let aa = r;
        let (gam, del) = (s.gamma(), s.delta());
        for lambda in [0.4, 3.0] {
            let rho = chareq_rho_squared(aa, lambda)[1].sqrt();
            let lu = gam * gam * lambda + s.k_squared();
            for j in 0..10 {
                let x = -2.0 + 0.37 * j as f64;
                let [p, _, p2] = bloch_solution(aa, rho, c(lambda, 0.0), gam * x + del / 2.0);
                let um = s.potential(x);
                for i in 0..2 {
                    let up = p[0] * um[(i, 0)] + p[1] * um[(i, 1)];
                    let res = -p2[i] * gam * gam + up - p[i] * lu;
                    let sc = (p2[i] * gam * gam).norm() + up.norm() + lu * p[i].norm();
                    assert!(res.norm() < 1e-12 * sc.max(1e-300));
                }
            }
        }
    }
    println!("remark identity residual {worst:.1e}");
    assert!(worst < 1e-11);
}

#[test]
fn alpha_nonzero_solution_matches_dop853_and_pot2() {
    for (al, k, w0, w1) in [
        (1.0, 0.5, 0.05, 0.0),
        (0.8, 1.2, 0.6, 0.9),
        (-0.5, 0.7, -1.0, 0.3),
    ] {
        let s = OscillatorChain::new(al, k, w0, w1).unwrap();
        let mut chain = s.chain().unwrap();
        let xs: Vec<f64> = (1..=40).map(|j| j as f64 * 0.15).collect();
        let states = integrate(&mut chain, &s.state(0.0), &xs);
        let osc = s.exotic_oscillator();
        let (mut ef, mut eu) = (0.0f64, 0.0f64);
        for (st, &x) in states.iter().zip(&xs) {
            ef = ef.max(diff(&st.f, &s.f(x)) / (1.0 + s.f(x).norm()));
            let d = chain.derivative(st);
            let u = &st.f * &st.f - &d.f;
            let sc = 1.0 + s.potential(x).norm();
            eu = eu.max(diff(&u, &s.potential(x)) / sc);
            assert!((real(&osc.eval(x)) - s.potential(x)).norm() < 1e-12 * sc);
            let (f, g, h) = (s.f(x)[(0, 0)], s.f(x)[(0, 1)], s.f(x)[(1, 1)]);
            let df = s.df(x);
            let ka = w0.tan();
            assert!((df[(0, 0)] - al + ka * (f + h) * g).abs() < 1e-12 * sc);
            assert!((df[(1, 1)] - al - ka * (f + h) * g).abs() < 1e-12 * sc);
            assert!((2.0 * df[(0, 1)] - ka * (f * f - h * h)).abs() < 1e-12 * sc);
        }
        println!("α={al} k={k} ω0={w0}: on [0, 6] rel |ΔF| {ef:.1e}, rel |ΔU| {eu:.1e}");
        assert!(ef < 1e-11 && eu < 1e-10, "{ef:e} {eu:e}");
    }
}

fn mat_vec(m: &Matrix2<f64>, v: &Vector2<f64>) -> Vector2<f64> {
    m * v
}

#[test]
fn ground_states_raising_and_lowering() {
    for (al, k, g, ph) in [
        (1.0, 0.5, 0.05, 0.0),
        (1.3, 1.0, 0.7, 0.4),
        (0.6, 0.8, -0.3, -1.0),
    ] {
        let s = OscillatorChain::from_gamma(al, k, g, ph).unwrap();
        assert!((s.gamma() - g).abs() < 1e-14);
        let gs = s.ground_states().unwrap();
        let cinv = rotation(-s.omega0);
        let (mut e_a, mut e_l, mut e_r, mut e_low) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let mut norms = Vec::new();
        for cc in [c(1.0, 0.0), c(0.0, 1.0)] {
            let mut norm2 = 0.0;
            let h = 0.01;
            let xmax = (60.0 / al).sqrt();
            let n = (2.0 * xmax / h) as usize;
            for j in 0..=n {
                let x = -xmax + j as f64 * h;
                let [p, p1, p2] = gs.psi(cc, x);
                norm2 += p.norm_squared() * h;
                let u = s.potential(x);
                let f = s.f(x);
                let sc = p2.norm() + u.norm() * p.norm() + 1e-300;
                // Aψ = ψ' + Fψ = 0 and Lψ = −ψ'' + Uψ = 0
                e_a = e_a.max(
                    (p1 + mat_vec(&f, &p)).norm() / (p1.norm() + f.norm() * p.norm() + 1e-300),
                );
                e_l = e_l.max((-p2 + u * p).norm() / sc);
                // raised state: L ψ̃ = 2α ψ̃, and ψ̃ = (CF + FC)ψ
                let [t, t1, t2] = gs.raised(cc, x);
                let sc2 = t2.norm() + u.norm() * t.norm() + 2.0 * al * t.norm() + 1e-300;
                e_r = e_r.max((-t2 + u * t - t * (2.0 * al)).norm() / sc2);
                assert!(
                    (t - s.cf_plus_fc(x) * p).norm()
                        < 1e-12 * (t.norm() + 1e-300) + 1e-14 * p.norm()
                );
                // lowering (erratum E8): C⁻¹Aψ̃ = C⁻¹AĀCψ = (L + 2α)ψ = 2αψ
                let low = cinv * (t1 + f * t);
                e_low = e_low.max(
                    (low - p * (2.0 * al)).norm() / (low.norm() + 2.0 * al * p.norm() + 1e-300),
                );
                // |φ̃| bounded, hence |ψ| ≤ M e^{−αx²/2}
            }
            norms.push(norm2);
            // decay well beyond the integration window: |φ̃| stays bounded (erratum E12)
            let m = (0..200)
                .map(|j| gs.phi_tilde(cc, -100.0 + j as f64).map(|z| z.norm())[0])
                .fold(0.0f64, f64::max);
            assert!(m.is_finite() && m < 1e4, "sup |φ̃| = {m}");
        }
        println!(
            "α={al} k={k} γ={g}: |Aψ| {e_a:.1e}, |Lψ| {e_l:.1e}, |(L−2α)ψ̃| {e_r:.1e}, |C⁻¹Aψ̃−2αψ| {e_low:.1e}, ‖ψ‖² {norms:.3?}"
        );
        assert!(e_a < 1e-10 && e_l < 1e-10 && e_r < 1e-10 && e_low < 1e-10);
        // erratum E8: ĀC⁻¹ψ = (C⁻¹F + FC⁻¹)ψ is not at level 2α (second derivative by
        // central differences, h = 1e-3, good to ~1e-6)
        let hat = |x: f64| {
            let f = s.f(x);
            (cinv * f + f * cinv) * gs.psi(c(1.0, 0.0), x)[0]
        };
        let mut bad = 0.0f64;
        for j in 0..20 {
            let x = -2.0 + 0.2 * j as f64;
            let hh = 1e-3;
            let d2 = (hat(x + hh) - hat(x) * 2.0 + hat(x - hh)) / (hh * hh);
            let v = hat(x);
            let r = -d2 + s.potential(x) * v - v * (2.0 * al);
            bad = bad.max(
                r.norm() / (d2.norm() + s.potential(x).norm() * v.norm() + 2.0 * al * v.norm()),
            );
        }
        println!("   ĀC⁻¹ψ (printed middle step): relative |(L − 2α)·| {bad:.1e}");
        if g != 0.0 {
            assert!(bad > 1e-4);
        }
        assert!(norms.iter().all(|v| v.is_finite() && *v > 0.0));
    }
}

#[test]
fn levels_are_2n_alpha_each_double() {
    for (al, k, g, ph) in [
        (1.0, 0.5, 0.05, 0.0),
        (0.7, 1.5, 0.4, 0.3),
        (1.0, 3.0, 2.0, 0.0),
    ] {
        let s = OscillatorChain::from_gamma(al, k, g, ph).unwrap();
        let levels = oscillator_levels(&s.exotic_oscillator(), 12).unwrap();
        let want = disc_levels(al, levels.len());
        let mut e = 0.0f64;
        for (l, w) in levels.iter().zip(&want) {
            assert_eq!(l.multiplicity, 2, "{l:?}");
            e = e.max((l.lambda - w).abs());
        }
        println!(
            "α={al} k={k} γ={g}: {} levels, max |λ − 2nα| {e:.1e}",
            levels.len()
        );
        assert!(levels.len() >= 6 && e < 1e-9, "{e:e}");
    }
}

#[test]
fn phieq_figure_against_integration() {
    let xs: Vec<f64> = (0..=80).map(|j| -20.0 + 0.5 * j as f64).collect();
    let fig = phieq_figure(&xs).unwrap();
    assert_eq!(fig.len(), 4);
    let mut worst = 0.0f64;
    for (d, (p0, d0)) in FIGURE_DATA.iter().enumerate() {
        assert_eq!(fig[d].len(), xs.len());
        // integrate (phieq) as a real system (Re φ, Im φ, Re φ', Im φ') from 0 both ways
        let (k, g) = (FIGURE_K, FIGURE_GAMMA);
        let mut sys = ode::from_fn(4, |x: f64, y: &[f64], dy: &mut [f64]| {
            let p = c(y[0], y[1]);
            let dp = c(y[2], y[3]);
            let dd = c(0.0, 2.0 * g * x) * dp + p * (k * k);
            dy[0] = y[2];
            dy[1] = y[3];
            dy[2] = dd.re;
            dy[3] = dd.im;
        });
        let y0 = [p0.re, p0.im, d0.re, d0.im];
        for (j, &x) in xs.iter().enumerate() {
            let want = if x == 0.0 {
                p0.re
            } else {
                let o = tight()
                    .solve(&mut sys, 0.0, &y0, x, &mut [], |_| Control::Continue)
                    .unwrap();
                o.y[0]
            };
            worst = worst.max((fig[d][j] - want).abs());
        }
    }
    println!("figure (phieq) real parts vs DOP853 on [−20, 20]: {worst:.1e}");
    assert!(worst < 1e-9, "{worst:e}");
    // erratum E12: |φ| tends to a nonzero constant (≈ 35.9 for (1, 0), 71.8 for (0, 1)), the
    // closed forms e^{πc/2}√(cosh πc) and e^{πc/2}√(sinh(πc)/c)/(2√γ), c = k²/(4γ)
    let p = dressing::special::PhiEq::new(FIGURE_K, FIGURE_GAMMA).unwrap();
    let cc = FIGURE_K * FIGURE_K / (4.0 * FIGURE_GAMMA);
    let lim_e = (PI * cc / 2.0).exp() * (PI * cc).cosh().sqrt();
    let lim_o =
        (PI * cc / 2.0).exp() * ((PI * cc).sinh() / cc).sqrt() / (2.0 * FIGURE_GAMMA.sqrt());
    let ae = p
        .asymptotics(c(1.0, 0.0), c(0.0, 0.0))
        .unwrap()
        .a_plus
        .norm();
    let ao = p
        .asymptotics(c(0.0, 0.0), c(1.0, 0.0))
        .unwrap()
        .a_plus
        .norm();
    let m1 = p.solution(c(1.0, 0.0), c(0.0, 0.0), 1e5).0.norm();
    let m2 = p.solution(c(0.0, 0.0), c(1.0, 0.0), 1e5).0.norm();
    println!("lim |φ|: (1,0) {ae:.4} (closed {lim_e:.4}, |φ(1e5)| {m1:.4}); (0,1) {ao:.4} (closed {lim_o:.4}, |φ(1e5)| {m2:.4})");
    assert!((ae - lim_e).abs() < 1e-8 * lim_e && (ao - lim_o).abs() < 1e-8 * lim_o);
    assert!((m1 - ae).abs() < 1e-2 && (m2 - ao).abs() < 1e-2);
    // the one solution decaying at +∞ does so like 1/x, not |x|^{-1/2}
    let (q0, q1) = p.decaying_data(true).unwrap();
    let r1 = p.solution(q0, q1, 1000.0).0.norm() * 1000.0;
    let r2 = p.solution(q0, q1, 4000.0).0.norm() * 4000.0;
    println!("decaying solution: x|φ| at 1e3 {r1:.5}, at 4e3 {r2:.5}");
    assert!((r1 - r2).abs() < 1e-3 * r2 && r2 > 1e-3);
    assert!(phieq_figure(&[f64::NAN]).is_err());
}

#[test]
fn named_problems_build() {
    let ps = problems();
    let names: Vec<_> = ps.iter().map(|p| (p.name, p.label)).collect();
    assert_eq!(
        names,
        vec![
            ("pseudo-mathieu", "(A)"),
            ("pseudo-mathieu-chain", "(sys3)"),
            ("exotic-oscillator", "(pot2)"),
            ("oscillator-chain", "(sys3)"),
        ]
    );
    let none = BTreeMap::new();
    for p in &ps {
        let sys = (p.build)(&none).unwrap_or_else(|e| panic!("{}: {e}", p.name));
        match (p.name, sys) {
            ("pseudo-mathieu", NamedSystem::Potential(u)) => {
                assert_eq!(u.period(), Some(PI));
                assert!((real(&u.eval(0.3)) - reflection(0.6) * 3.0).norm() < 1e-15);
            }
            ("exotic-oscillator", NamedSystem::Potential(u)) => {
                let s = OscillatorChain::from_gamma(1.0, 0.5, 0.05, 0.0).unwrap();
                assert!((real(&u.eval(1.7)) - s.potential(1.7)).norm() < 1e-13);
                assert_eq!(u.period(), None);
            }
            ("pseudo-mathieu-chain", NamedSystem::Chain(ch, st)) => {
                assert!(ch.check_state(&st).is_ok());
                assert_eq!(ch.alpha(), c(0.0, 0.0));
                let s = PseudoMathieuChain::new(1.0, 0.5, 0.5, 0.0).unwrap();
                assert!(diff(&st.f, &s.f(0.0)) < 1e-15);
            }
            ("oscillator-chain", NamedSystem::Chain(ch, st)) => {
                assert!(ch.check_state(&st).is_ok());
                assert_eq!(ch.alpha(), c(1.0, 0.0));
            }
            (n, _) => panic!("{n}: unexpected kind"),
        }
    }
    // bad input gives typed errors, not panics
    let bad = |name: &str, key: &str, v: f64| {
        let p = ps.iter().find(|p| p.name == name).unwrap();
        let mut m = BTreeMap::new();
        m.insert(key.to_string(), v);
        (p.build)(&m).err()
    };
    assert!(matches!(
        bad("pseudo-mathieu", "A", f64::NAN),
        Some(ExactError::Parameter { .. })
    ));
    assert!(matches!(
        bad("pseudo-mathieu-chain", "omega0", PI / 2.0),
        Some(ExactError::Parameter { name: "omega0", .. })
    ));
    assert!(matches!(
        bad("exotic-oscillator", "alpha", 0.0),
        Some(ExactError::Parameter { .. })
    ));
    assert!(matches!(
        bad("oscillator-chain", "alpha", 0.0),
        Some(ExactError::Parameter { .. })
    ));
    assert!(OscillatorChain::new(-1.0, 0.5, 0.1, 0.0)
        .unwrap()
        .ground_states()
        .is_err());
    assert!(PseudoMathieuChain::new(0.0, 1.0, 0.3, 0.0)
        .unwrap()
        .rescaled_amplitude()
        .is_err());
    assert!(bands(f64::INFINITY).is_err());
}

/// erratum E11: along solutions of (phieq), w' = 2γxr' and r'' + 2γxw − 4k²r = 0 (derivatives
/// by central differences of the exact r' = 2Re(φ̄φ') and of w), I = r'² + w² − 4k²r² is
/// conserved; the printed w'' − 2γxr' = 0 and r'' + 2γxw − 4k²r² = 0 fail.
#[test]
fn errata_11_rw_system() {
    use dressing::special::rw_quantities;
    let (k, g) = (FIGURE_K, FIGURE_GAMMA);
    let p = dressing::special::PhiEq::new(k, g).unwrap();
    let (mut e1, mut e2, mut ei, mut p1, mut p2) = (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (d0, d1) in FIGURE_DATA {
        let q = |x: f64| {
            let (f, df) = p.solution(d0, d1, x);
            rw_quantities(k, f, df)
        };
        let i0 = q(0.0).invariant;
        for j in 0..30 {
            let x = -14.5 + j as f64;
            let h = 1e-4;
            let (a, m, b) = (q(x - h), q(x), q(x + h));
            let dw = (b.w - a.w) / (2.0 * h);
            let ddr = (b.dr - a.dr) / (2.0 * h);
            let ddw = (b.w - 2.0 * m.w + a.w) / (h * h);
            let sc = m.r.abs() + m.w.abs() + m.dr.abs() + 1.0;
            e1 = e1.max((dw - 2.0 * g * x * m.dr).abs() / sc);
            e2 = e2.max((ddr + 2.0 * g * x * m.w - 4.0 * k * k * m.r).abs() / sc);
            // relative to the size of the terms r'², w², 4k²r² that cancel in I
            ei = ei.max((m.invariant - i0).abs() / (4.0 * k * k * m.r * m.r + 1.0));
            p1 = p1.max((ddw - 2.0 * g * x * m.dr).abs() / sc);
            p2 = p2.max((ddr + 2.0 * g * x * m.w - 4.0 * k * k * m.r * m.r).abs() / sc);
        }
    }
    println!("erratum E11: corrected {e1:.1e}, {e2:.1e}; ΔI {ei:.1e}; printed {p1:.1e}, {p2:.1e}");
    assert!(e1 < 1e-6 && e2 < 1e-6 && ei < 1e-12);
    assert!(p1 > 1e-2 && p2 > 1e-2);
}

//! Example 3 (vxx), (FB), (e3:u), the soliton-like potential, and the scalar case C = cI of
//! the 2×2 theorem, against the chain (fbtop), its spectral curve (specC) and the
//! Schrödinger equation −ψ'' + Uψ = λψ.

use dressing::chain::{Chain, ChainState};
use dressing::exact::example3::{self, SnPotential, Soliton, SolitonBranch};
use dressing::exact::scalar::{self, ScalarCase, ScalarOscillator};
use dressing::exact::NamedSystem;
use dressing::lax::{LaxMatrix, SpectralCurve};
use dressing::linalg::CMat;
use dressing::ode::{from_fn, Control, Dop853, Dop853Options, OdeSystem};
use dressing::special::{dn, jacobi};
use dressing::spectral::Potential;
use num_complex::Complex64;
use std::collections::BTreeMap;

type C64 = Complex64;

fn c(re: f64, im: f64) -> C64 {
    C64::new(re, im)
}

fn integrate<S: OdeSystem>(sys: &mut S, x0: f64, y0: &[f64], x_end: f64, rtol: f64) -> Vec<f64> {
    let mut ode = Dop853::new(Dop853Options {
        rtol,
        atol: rtol * 1e-2,
        ..Dop853Options::default()
    });
    ode.solve(sys, x0, y0, x_end, &mut [], |_| Control::Continue)
        .expect("no blow-up on this interval")
        .y
}

fn max_abs(a: &CMat) -> f64 {
    a.iter().map(|z| z.norm()).fold(0.0, f64::max)
}

/// Relative residual of (fbtop) with α: (CF' + F'C − [C, F² + B] − 2αC, B' − [B, F]).
fn fbtop_residual(cm: &CMat, alpha: f64, s: &ChainState, ds: &ChainState) -> f64 {
    let f2b = &s.f * &s.f + &s.b;
    let lhs1 = cm * &ds.f + &ds.f * cm;
    let rhs1 = cm * &f2b - &f2b * cm + cm * c(2.0 * alpha, 0.0);
    let lhs2 = ds.b.clone();
    let rhs2 = &s.b * &s.f - &s.f * &s.b;
    let scale = max_abs(&lhs1)
        .max(max_abs(&rhs1))
        .max(max_abs(&lhs2))
        .max(max_abs(&rhs2))
        .max(1.0);
    max_abs(&(lhs1 - rhs1)).max(max_abs(&(lhs2 - rhs2))) / scale
}

fn potential_of_state(s: &ChainState, ds: &ChainState) -> CMat {
    &s.f * &s.f - &ds.f + &s.b
}

const SN_CASES: [(f64, f64); 4] = [(0.5, -0.5), (0.9, -2.0), (0.3, -0.2), (0.7, 0.4)];

#[test]
fn sn_v_solves_vxx_and_gives_e3u() {
    for &(k, gamma) in &SN_CASES {
        let p = SnPotential::new(k, gamma).unwrap();
        let cinv = CMat::from_row_slice(
            2,
            2,
            &[c(1.0, 0.0), c(0.0, 0.0), c(0.0, 0.0), c(gamma, 0.0)],
        );
        let mut worst_vxx = 0.0f64;
        let mut worst_vp = 0.0f64;
        for i in 0..41 {
            let x = -4.0 + 0.2 * i as f64;
            let v = p.v(x).unwrap();
            let vp = p.v_prime(x);
            let vpp = p.v_second(x);
            let lhs = &vpp * &cinv + &cinv * &vpp;
            let inner = &v * &cinv - &cinv * &v;
            let rhs = (&vp * &inner - &inner * &vp) * c(2.0, 0.0);
            worst_vxx = worst_vxx.max(max_abs(&(lhs - rhs)) / max_abs(&vpp).max(1.0));
            // V' = U/2 against a 6th-order central difference of V (h = 1e-3; truncation
            // ~h⁶·|V⁽⁷⁾| < 1e-15, round-off ~ε|V|/h ~ 1e-12).
            let h = 1e-3;
            let d = (p.v(x + 3.0 * h).unwrap()
                - p.v(x - 3.0 * h).unwrap()
                - (p.v(x + 2.0 * h).unwrap() - p.v(x - 2.0 * h).unwrap()) * c(9.0, 0.0)
                + (p.v(x + h).unwrap() - p.v(x - h).unwrap()) * c(45.0, 0.0))
                * c(1.0 / (60.0 * h), 0.0);
            worst_vp = worst_vp.max(max_abs(&(d - &vp)));
            // U = 2V' is (e3:u) as printed.
            let j = jacobi(x, k * k);
            let sq = c(-gamma, 0.0).sqrt();
            let pre = 1.0 / (1.0 - gamma);
            let off = sq * (2.0 * k * j.cn * j.dn * pre);
            let printed = CMat::from_row_slice(
                2,
                2,
                &[
                    c(-2.0 * gamma * k * k * j.sn * j.sn * pre, 0.0),
                    off,
                    off,
                    c(
                        (2.0 * k * k * j.sn * j.sn - (1.0 + k * k) * (1.0 + gamma)) * pre,
                        0.0,
                    ),
                ],
            );
            assert!(max_abs(&(p.eval(x) - printed)) < 1e-14);
        }
        println!("k={k} γ={gamma}: (vxx) residual {worst_vxx:.2e}, |V'−U/2| (FD) {worst_vp:.2e}");
        assert!(worst_vxx < 1e-13, "(vxx) residual {worst_vxx:e}");
        assert!(worst_vp < 1e-9, "V' vs finite difference {worst_vp:e}");
    }
}

#[test]
fn sn_fb_state_solves_fbtop() {
    for &(k, gamma) in &SN_CASES {
        let p = SnPotential::new(k, gamma).unwrap();
        let mut chain = p.chain().unwrap();
        let cm = p.c();
        let mut worst = 0.0f64;
        let mut worst_u = 0.0f64;
        for i in 0..201 {
            let x = -10.0 + 0.1 * i as f64;
            let s = p.chain_state(x);
            let ds = p.chain_state_derivative(x);
            worst = worst.max(fbtop_residual(&cm, 0.0, &s, &ds));
            let dn = chain.derivative(&s);
            worst = worst.max((max_abs(&(&dn.f - &ds.f)) + max_abs(&(&dn.b - &ds.b))) / 10.0);
            worst_u = worst_u.max(max_abs(&(potential_of_state(&s, &ds) - p.eval(x))));
        }
        // DOP853 from x = 0 to x = 6.
        let y0 = p.chain_state(0.0).pack();
        let y = integrate(&mut chain, 0.0, &y0, 6.0, 1e-13);
        let exact = p.chain_state(6.0).pack();
        let err = y
            .iter()
            .zip(&exact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!(
            "k={k} γ={gamma}: (fbtop) residual {worst:.2e}, |F²−F'+B−U| {worst_u:.2e}, DOP853 err {err:.2e}"
        );
        assert!(worst < 1e-13, "(fbtop) residual {worst:e}");
        assert!(worst_u < 1e-13);
        assert!(err < 1e-10, "DOP853 vs closed form {err:e}");
    }
}

#[test]
fn sn_curve_matches_printed_r() {
    for &(k, gamma) in &SN_CASES {
        let p = SnPotential::new(k, gamma).unwrap();
        let norm = gamma * gamma * (1.0 - gamma).powi(2);
        let mut worst = 0.0f64;
        for &x in &[0.0, 0.37, 1.3, -2.2] {
            let curve = SpectralCurve::of_chain(&p.c(), &p.chain_state(x));
            for &(lr, li, mr, mi) in &[
                (0.3, 0.1, 0.7, -0.2),
                (-1.5, 0.0, 1.1, 0.0),
                (2.0, -1.0, -0.4, 0.9),
                (0.0, 0.0, 0.0, 0.0),
            ] {
                let (l, m) = (c(lr, li), c(mr, mi));
                let printed = p.curve_printed(l, m);
                let ours = curve.eval(m, l) * norm;
                let scale = 1.0 + printed.norm();
                worst = worst.max((printed - ours).norm() / scale);
            }
        }
        println!("k={k} γ={gamma}: |R − γ²(1−γ)² det(𝓛+λ)| rel {worst:.2e}");
        assert!(worst < 1e-12, "curve mismatch {worst:e}");
    }
}

#[test]
fn sn_psi_solves_schrodinger() {
    for &(k, gamma) in &SN_CASES[..3] {
        let p = SnPotential::new(k, gamma).unwrap();
        let mut worst_w = 0.0f64;
        let mut worst_res = 0.0f64;
        let mut worst_int = 0.0f64;
        let mut worst_curve = 0.0f64;
        for &lambda in &[c(0.7, 0.2), c(-0.4, 0.5), c(2.5, -0.3)] {
            for mu in p.mu_on_curve(lambda) {
                let rc = p.curve_printed(lambda, mu).norm()
                    / (1.0 + lambda.norm().powi(2) + mu.norm().powi(4));
                worst_curve = worst_curve.max(rc);
                for i in 0..60 {
                    let x = -3.0 + 0.1 * i as f64 + 0.013;
                    let a = p.psi1_log_derivative(x, lambda, mu);
                    let b = p.psi1_log_derivative_lax(x, lambda, mu);
                    worst_w = worst_w.max((a - b).norm() / (1.0 + a.norm()));
                    let r = p.psi_residual(x, lambda, mu);
                    worst_res = worst_res.max(r);
                }
                // Quadrature of ψ₁'/ψ₁ (printed) together with −ψ'' + Uψ = λψ, from x = 0.
                let v0 = p.kernel_vector(0.0, lambda, mu);
                let s0 = p.chain_state(0.0);
                let a0 = &s0.f - p.c() * mu;
                let dpsi0 = [
                    -(a0[(0, 0)] * v0[0] + a0[(0, 1)] * v0[1]),
                    -(a0[(1, 0)] * v0[0] + a0[(1, 1)] * v0[1]),
                ];
                let y0 = vec![
                    0.0,
                    0.0,
                    v0[0].re,
                    v0[0].im,
                    v0[1].re,
                    v0[1].im,
                    dpsi0[0].re,
                    dpsi0[0].im,
                    dpsi0[1].re,
                    dpsi0[1].im,
                ];
                let pp = p.clone();
                let mut sys = from_fn(10, move |x, y, dy| {
                    let w = pp.psi1_log_derivative(x, lambda, mu);
                    dy[0] = w.re;
                    dy[1] = w.im;
                    let u = pp.eval(x);
                    let psi = [c(y[2], y[3]), c(y[4], y[5])];
                    for r in 0..2 {
                        dy[2 + 2 * r] = y[6 + 2 * r];
                        dy[3 + 2 * r] = y[7 + 2 * r];
                        let acc = u[(r, 0)] * psi[0] + u[(r, 1)] * psi[1] - lambda * psi[r];
                        dy[6 + 2 * r] = acc.re;
                        dy[7 + 2 * r] = acc.im;
                    }
                });
                let x1 = 1.5;
                let y = integrate(&mut sys, 0.0, &y0, x1, 1e-13);
                let psi1 = c(y[0], y[1]).exp();
                let v1 = p.kernel_vector(x1, lambda, mu);
                let closed = [psi1 * v1[0], psi1 * v1[1]];
                let num = [c(y[2], y[3]), c(y[4], y[5])];
                let scale = closed[0].norm().max(closed[1].norm()).max(1.0);
                let e = (closed[0] - num[0]).norm().max((closed[1] - num[1]).norm()) / scale;
                worst_int = worst_int.max(e);
            }
        }
        println!(
            "k={k} γ={gamma}: printed vs Lax ψ₁'/ψ₁ {worst_w:.2e}, exact-derivative residual \
             {worst_res:.2e}, quadrature vs ODE {worst_int:.2e}, |R(λ, μ)| {worst_curve:.2e}"
        );
        assert!(worst_curve < 1e-14);
        assert!(worst_w < 1e-11, "ψ₁ formula {worst_w:e}");
        assert!(worst_res < 1e-12, "ψ residual {worst_res:e}");
        assert!(worst_int < 1e-10, "ψ integration {worst_int:e}");
    }
}

#[test]
fn soliton_state_curve_and_psi() {
    for &gamma in &[0.5, 0.2, 3.0] {
        let s = Soliton::new(gamma).unwrap();
        let cm = s.c();
        let mut worst_fb = 0.0f64;
        let mut worst_u = 0.0f64;
        for i in 0..161 {
            let x = -8.0 + 0.1 * i as f64;
            let st = s.chain_state(x);
            let ds = s.chain_state_derivative(x);
            worst_fb = worst_fb.max(fbtop_residual(&cm, 0.0, &st, &ds));
            worst_u = worst_u.max(max_abs(&(potential_of_state(&st, &ds) - s.eval(x))));
            // The printed U.
            let ch = x.cosh();
            let pre = 1.0 / ((1.0 - gamma) * ch * ch);
            let off = c(-2.0 * gamma.sqrt() * x.sinh() * pre, 0.0);
            let printed = CMat::from_row_slice(
                2,
                2,
                &[
                    c(2.0 * gamma * pre, 0.0),
                    off,
                    off,
                    c(((1.0 + gamma) * ch * ch - 2.0) * pre, 0.0),
                ],
            );
            assert!(max_abs(&(s.eval(x) - &printed)) < 1e-14 * (1.0 + max_abs(&printed)));
        }
        let mut chain = s.chain().unwrap();
        let y = integrate(&mut chain, -2.0, &s.chain_state(-2.0).pack(), 4.0, 1e-13);
        let exact = s.chain_state(4.0).pack();
        let err = y
            .iter()
            .zip(&exact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        // Curve: γ² det(𝓛 + λ) is the printed reducible curve.
        let mut worst_c = 0.0f64;
        for &x in &[0.0, 0.8, -1.7] {
            let curve = SpectralCurve::of_chain(&cm, &s.chain_state(x));
            for &(l, m) in &[
                (c(0.3, 0.1), c(0.7, -0.2)),
                (c(-1.0, 0.0), c(1.2, 0.0)),
                (c(2.0, -1.0), c(-0.4, 0.9)),
            ] {
                let printed = s.curve_printed(l, m);
                worst_c = worst_c.max(
                    (printed - curve.eval(m, l) * (gamma * gamma)).norm() / (1.0 + printed.norm()),
                );
            }
        }
        // ψ: both branches, both signs of ν, several λ, exact derivatives.
        let mut worst_psi = 0.0f64;
        let mut worst_near = 0.0f64;
        for &lambda in &[c(-0.8, 0.0), c(0.3, 0.4), c(2.0, -0.5), c(5.0, 0.0)] {
            for branch in [SolitonBranch::First, SolitonBranch::Second] {
                let nu0 = s.nu(lambda, branch);
                for nu in [nu0, -nu0] {
                    for i in 0..81 {
                        let x = -6.0 + 0.15 * i as f64 + 0.011;
                        match s.psi_residual(x, lambda, nu, branch) {
                            Ok(r) => {
                                // Second branch: a pole where (γ − 1)ν = tanh x; digits are
                                // lost in the quotient rule within ~0.3 of it.
                                let dist = (nu * (gamma - 1.0) - x.tanh()).norm();
                                if branch == SolitonBranch::First || dist > 0.3 {
                                    worst_psi = worst_psi.max(r)
                                } else {
                                    worst_near = worst_near.max(r)
                                }
                            }
                            Err(e) => panic!("{e}"),
                        }
                    }
                }
            }
        }
        println!(
            "soliton γ={gamma}: (fbtop) {worst_fb:.2e}, |F²−F'+B−U| {worst_u:.2e}, DOP853 {err:.2e}, \
             curve {worst_c:.2e}, ψ residual {worst_psi:.2e} (near a pole {worst_near:.2e})"
        );
        assert!(worst_near < 1e-11);
        assert!(worst_fb < 1e-13);
        assert!(worst_u < 1e-13);
        assert!(err < 1e-10);
        assert!(worst_c < 1e-12);
        assert!(worst_psi < 1e-12, "ψ residual {worst_psi:e}");
    }
}

/// erratum E13: the soliton is the k → 0 limit of −U(ix + K + iK') of (e3:u), conjugated
/// by diag(1, −1). By sn(ix + K + iK' | k) = dn(x | k'²)/k (Jacobi's imaginary transformation),
/// k²s² = dn²(x | k'²) and k·ds/du = i k'² sn cn(x | k'²) there, so the shifted potential is
/// real-variable; it tends to the soliton as O(k²).
#[test]
fn soliton_is_limit_of_shifted_e3u() {
    let gamma = 0.5f64;
    let sol = Soliton::new(gamma).unwrap();
    for &k in &[1e-2, 1e-3] {
        let mp = 1.0 - k * k;
        let mut worst = 0.0f64;
        for i in 0..41 {
            let x = -4.0 + 0.2 * i as f64;
            let j = jacobi(x, mp);
            let d2 = dn(x, mp).powi(2);
            let pre = 1.0 / (1.0 - gamma);
            let sq = c(-gamma, 0.0).sqrt();
            let u11 = c(-2.0 * gamma * d2 * pre, 0.0);
            let u12 = sq * c(0.0, 1.0) * (2.0 * mp * j.sn * j.cn * pre);
            let u22 = c((2.0 * d2 - (1.0 + k * k) * (1.0 + gamma)) * pre, 0.0);
            let m = CMat::from_row_slice(2, 2, &[-u11, u12, u12, -u22]);
            worst = worst.max(max_abs(&(m - sol.eval(x))));
        }
        println!(
            "erratum E13 limit, k = {k}: max |−DUD(ix+K+iK') − U_soliton| = {worst:.2e} = {:.1} k²",
            worst / (k * k)
        );
        assert!(worst < 100.0 * k * k, "ratio {}", worst / (k * k));
    }
}

#[test]
fn scalar_case_closed_form() {
    // Non-commuting F₀, B₀.
    let f0 = CMat::from_row_slice(
        2,
        2,
        &[c(0.4, 0.1), c(0.3, 0.0), c(-0.2, 0.0), c(-0.1, 0.0)],
    );
    let b0 = CMat::from_row_slice(2, 2, &[c(1.0, 0.0), c(0.5, 0.2), c(0.7, 0.0), c(2.0, 0.0)]);
    for &(cc, alpha) in &[(1.0, 1.0), (-2.5, 0.6)] {
        let sc = ScalarCase::new(cc, alpha, f0.clone(), b0.clone()).unwrap();
        let mut chain = sc.chain().unwrap();
        let y = integrate(&mut chain, 0.0, &sc.state(0.0).pack(), 2.0, 1e-13);
        let exact = sc.state(2.0).pack();
        let err = y
            .iter()
            .zip(&exact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!("scalar c={cc} α={alpha}: DOP853 vs closed form {err:.2e}");
        assert!(err < 1e-10);
        // Ground state ψ₀ = e^{−αx²/2}e^{−F₀x}v, B₀v = βv: Lψ₀ = βψ₀.
        let (a, b, cq, d) = (b0[(0, 0)], b0[(0, 1)], b0[(1, 0)], b0[(1, 1)]);
        let tr = a + d;
        let disc = ((a - d) * (a - d) + b * cq * 4.0).sqrt();
        let mut worst = 0.0f64;
        for beta in [(tr + disc) * 0.5, (tr - disc) * 0.5] {
            let v = [b, beta - a];
            for i in 0..21 {
                let x = -2.0 + 0.2 * i as f64;
                let p = sc.ground_state(x, &v).unwrap();
                let u = sc.potential(x);
                let mut scale = 0.0f64;
                let mut res = 0.0f64;
                for r in 0..2 {
                    let up = u[(r, 0)] * p[0][0] + u[(r, 1)] * p[0][1];
                    res = res.max((-p[2][r] + up - beta * p[0][r]).norm());
                    scale = scale.max(p[2][r].norm()).max(up.norm());
                }
                worst = worst.max(res / scale);
            }
        }
        println!("scalar ground states: residual {worst:.2e}");
        assert!(worst < 1e-13);
        // With [F₀, B₀] ≠ 0 the potential is not diagonal.
        assert!(sc.potential(1.0)[(0, 1)].norm() > 1e-3);
        assert!(sc.oscillator().is_err());
    }
    // Commuting (diagonal) data: the reducible potential, a_i = −f_i/α, b_i = β_i − α.
    let osc = ScalarOscillator::new(0.8, [-0.5, 1.2], [0.3, -1.0]).unwrap();
    let sc = osc.scalar_case(1.5).unwrap();
    let back = sc.oscillator().unwrap();
    assert!((back.a[0] - osc.a[0]).abs() < 1e-15 && (back.b[1] - osc.b[1]).abs() < 1e-15);
    let mut chain = sc.chain().unwrap();
    let y = integrate(&mut chain, 0.0, &sc.state(0.0).pack(), 3.0, 1e-13);
    let st = ChainState::try_unpack(2, &y).unwrap();
    let ds = chain.derivative(&st);
    let err = max_abs(&(potential_of_state(&st, &ds) - osc.eval(3.0)));
    let mut worst = 0.0f64;
    for i in 0..31 {
        let x = -3.0 + 0.2 * i as f64;
        worst = worst.max(max_abs(&(sc.potential(x) - osc.eval(x))));
    }
    println!(
        "reducible: |U(closed) − diag| {worst:.2e}, |U(DOP853 state) − diag| at x=3 {err:.2e}"
    );
    assert!(worst < 1e-13 && err < 1e-10);
    let lv = osc.levels(3);
    for (a, b) in lv.iter().zip([-0.2, 1.1, 1.4]) {
        assert!((a - b).abs() < 1e-14, "levels {lv:?}");
    }
    assert!(ScalarOscillator::new(0.0, [0.0; 2], [0.0; 2]).is_err());
    assert!(ScalarCase::new(0.0, 1.0, f0.clone(), b0.clone()).is_err());
}

#[test]
fn named_problems_build() {
    let empty = BTreeMap::new();
    let mut names = Vec::new();
    for p in example3::problems().into_iter().chain(scalar::problems()) {
        assert!(p.label.starts_with('(') && p.label.ends_with(')'));
        let sys = (p.build)(&empty).unwrap_or_else(|e| panic!("{}: {e}", p.name));
        match sys {
            NamedSystem::Potential(u) => {
                let m = u.eval(0.3);
                assert!(m.iter().all(|z| z.re.is_finite() && z.im.is_finite()));
                assert!(u.is_real() && u.is_symmetric());
            }
            NamedSystem::Chain(mut ch, st) => {
                ch.check_state(&st).unwrap();
                let d = ch.derivative(&st);
                assert!(d.f.iter().all(|z| z.re.is_finite()));
            }
            NamedSystem::Top(..) => panic!("{}: unexpected top", p.name),
        }
        names.push(p.name);
    }
    assert_eq!(
        names,
        [
            "sn-potential",
            "sn-chain",
            "soliton",
            "soliton-chain",
            "scalar-oscillator",
            "scalar-oscillator-potential"
        ]
    );
    let find = |n: &str| dressing::exact::find(n).unwrap();
    let bad = |n: &str, k: &str, v: f64| {
        let mut m = BTreeMap::new();
        m.insert(k.to_string(), v);
        assert!((find(n).build)(&m).is_err(), "{n} {k}={v} should fail");
    };
    bad("sn-potential", "gamma", 0.5);
    bad("sn-potential", "gamma", -1.0);
    bad("sn-potential", "k", f64::NAN);
    bad("sn-chain", "x0", f64::INFINITY);
    bad("soliton", "gamma", -0.5);
    bad("soliton", "gamma", 1.0);
    bad("scalar-oscillator", "alpha", 0.0);
    bad("scalar-oscillator", "c", 0.0);
    bad("scalar-oscillator-potential", "alpha", 0.0);
    let _unused: Option<Chain> = None;
}

/// The printed soliton ψ are Baker–Akhiezer vectors of the state (FB): in ker(𝓛(μ) + λ)
/// with ψ' = −𝓐ψ, for μ = ν (first) and μ = γν (second).
#[test]
fn soliton_psi_is_baker_akhiezer() {
    for &gamma in &[0.5, 0.2, 3.0] {
        let s = Soliton::new(gamma).unwrap();
        let mut worst = 0.0f64;
        for &lambda in &[c(0.3, 0.4), c(2.0, -0.5), c(-0.8, 0.0)] {
            for branch in [SolitonBranch::First, SolitonBranch::Second] {
                let nu0 = s.nu(lambda, branch);
                for nu in [nu0, -nu0] {
                    let mu = s.mu(nu, branch);
                    assert!(s.curve_printed(lambda, mu).norm() < 1e-13 * (1.0 + lambda.norm_sqr()));
                    for i in 0..41 {
                        let x = -4.0 + 0.2 * i as f64 + 0.011;
                        if branch == SolitonBranch::Second
                            && (nu * (gamma - 1.0) - x.tanh()).norm() < 0.3
                        {
                            continue;
                        }
                        let p = s.psi(x, lambda, nu, branch).unwrap();
                        let st = s.chain_state(x);
                        let l = LaxMatrix::new(&s.c(), &st.f, &st.b).eval(mu)
                            + CMat::identity(2, 2) * lambda;
                        let a = &st.f - s.c() * mu;
                        let mut res = 0.0f64;
                        let mut scale = 0.0f64;
                        for r in 0..2 {
                            let k = l[(r, 0)] * p[0][0] + l[(r, 1)] * p[0][1];
                            let e = p[1][r] + a[(r, 0)] * p[0][0] + a[(r, 1)] * p[0][1];
                            res = res.max(k.norm()).max(e.norm());
                            scale = scale
                                .max((l[(r, 0)] * p[0][0]).norm() + (l[(r, 1)] * p[0][1]).norm())
                                .max(p[1][r].norm());
                        }
                        worst = worst.max(res / scale);
                    }
                }
            }
        }
        println!("soliton γ={gamma}: |(𝓛+λ)ψ|, |ψ' + 𝓐ψ| rel {worst:.2e}");
        assert!(worst < 1e-13);
    }
}

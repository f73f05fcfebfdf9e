//! Tests of the 2×2 Painlevé reductions (sys1), (sys2), (Pain) of the chain (fbtop).

use dressing::chain::{Chain, ChainState};
use dressing::linalg::CMat;
use dressing::ode::{Control, Dop853, Dop853Options, OdeSystem};
use dressing::painleve::*;
use num_complex::Complex64;

type C64 = Complex64;

fn c(re: f64, im: f64) -> C64 {
    C64::new(re, im)
}

fn m(e: [[C64; 2]; 2]) -> CMat {
    CMat::from_fn(2, 2, |i, j| e[i][j])
}

fn opts() -> Dop853Options {
    Dop853Options {
        rtol: 1e-13,
        atol: 1e-14,
        ..Dop853Options::default()
    }
}

/// States at every accepted step end (and the start), integrated by DOP853.
fn run(chain: &mut Chain, s0: &ChainState, x0: f64, x1: f64) -> Vec<(f64, ChainState)> {
    let mut out = vec![(x0, s0.clone())];
    Dop853::new(opts())
        .solve(chain, x0, &s0.pack(), x1, &mut [], |st| {
            out.push((st.x_new(), ChainState::try_unpack(2, st.y_new()).unwrap()));
            Control::Continue
        })
        .expect("integration");
    out
}

/// S' and S'' from the right-hand side of (fbtop) alone: S'' = D RHS(S)[S'] by a central
/// difference in the direction S' (step ε ≈ 1e-5/‖S'‖: truncation O(ε²) and rounding
/// O(1e-16/ε), both about 1e-11).
fn derivs(chain: &mut Chain, s: &ChainState) -> (Vec<f64>, Vec<f64>) {
    let y = s.pack();
    let n = y.len();
    let mut d1 = vec![0.0; n];
    chain.rhs(0.0, &y, &mut d1);
    let eps = 1e-5 / (1.0 + d1.iter().fold(0.0f64, |a, v| a.max(v.abs())));
    let yp: Vec<f64> = (0..n).map(|k| y[k] + eps * d1[k]).collect();
    let ym: Vec<f64> = (0..n).map(|k| y[k] - eps * d1[k]).collect();
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    chain.rhs(0.0, &yp, &mut a);
    chain.rhs(0.0, &ym, &mut b);
    let d2 = (0..n).map(|k| (a[k] - b[k]) / (2.0 * eps)).collect();
    (d1, d2)
}

fn entry(v: &[f64], off: usize, i: usize, j: usize) -> C64 {
    let k = off + 2 * (i * 2 + j);
    c(v[k], v[k + 1])
}

/// Second derivative of a quotient p/q from the values and derivatives.
fn quot2(p: [C64; 3], q: [C64; 3]) -> C64 {
    let r = p[0] / q[0];
    let r1 = (p[1] - r * q[1]) / q[0];
    (p[2] - 2.0 * r1 * q[1] - r * q[2]) / q[0]
}

fn state_a() -> ChainState {
    ChainState {
        f: m([[c(0.3, 0.0), c(0.8, 0.0)], [c(0.5, 0.0), c(-0.2, 0.0)]]),
        b: m([[c(0.1, 0.0), c(0.4, 0.0)], [c(-0.3, 0.0), c(-0.1, 0.0)]]),
    }
}

fn state_b() -> ChainState {
    ChainState {
        f: m([[c(0.4, 0.0), c(0.6, 0.0)], [c(0.7, 0.0), c(0.1, 0.0)]]),
        b: m([[c(0.2, 0.0), c(0.5, 0.0)], [c(0.9, 0.0), c(-0.2, 0.0)]]),
    }
}

fn check_case_a(case: CaseA, s0: &ChainState, x1: f64) -> (f64, f64, f64) {
    let mut chain = case.chain().unwrap();
    let i0 = case.integrals(s0).unwrap();
    let traj = run(&mut chain, s0, 0.0, x1);
    let (mut dint, mut res, mut res_fd) = (0.0f64, 0.0f64, 0.0f64);
    for (_, s) in &traj {
        let i = case.integrals(s).unwrap();
        let scale = 1.0 + i0.c3.norm() + i0.c4.norm();
        dint = dint
            .max((i.c2 - i0.c2).norm() / scale)
            .max((i.c3 - i0.c3).norm() / scale)
            .max((i.c4 - i0.c4).norm() / scale);
        let p = case.painleve_point(s).unwrap();
        let sc = 1.0 + p.d2y.norm();
        res = res.max(case.piv_residual(&p, i0.c3, i0.c4).norm() / sc);
        // y'' independently from the (fbtop) right-hand side: g2 = b2/f2.
        let (d1, d2) = derivs(&mut chain, s);
        let g2pp = quot2(
            [s.b[(0, 1)], entry(&d1, 8, 0, 1), entry(&d2, 8, 0, 1)],
            [s.f[(0, 1)], entry(&d1, 0, 0, 1), entry(&d2, 0, 0, 1)],
        );
        // The second-order equation 2g2g2'' − g2'² = Q(g2; X) with g2'' from the same
        // differentiation of the (fbtop) right-hand side.
        let (g2, dg2) = case.g2_and_derivative(s).unwrap();
        let x_var = case.reduce(s).unwrap().x_var;
        let lhs = 2.0 * g2 * g2pp - dg2 * dg2;
        let q = case.g2_equation_rhs(g2, x_var, i0.c3, i0.c4);
        res_fd = res_fd.max((lhs - q).norm() / (1.0 + lhs.norm()));
        let (a, g) = (case.alpha(), case.gamma());
        let sg = (g / a).sqrt();
        let p_fd = PainlevePoint {
            d2y: g2pp / (a * a * sg),
            ..p
        };
        res_fd = res_fd.max(case.piv_residual(&p_fd, i0.c3, i0.c4).norm() / sc);
    }
    (dint, res, res_fd)
}

#[test]
fn case_a_real_integrals_and_piv() {
    let case = CaseA::new(c(0.5, 0.0), c(1.0, 0.0)).unwrap();
    let (dint, res, res_fd) = check_case_a(case, &state_a(), 1.5);
    eprintln!("case (a) real: dint {dint:e}, PIV res {res:e}, PIV res (fd) {res_fd:e}");
    assert!(dint < 1e-11, "{dint}");
    assert!(res < 1e-8, "{res}");
    assert!(res_fd < 1e-8, "{res_fd}");
}

#[test]
fn case_a_complex_integrals_and_piv() {
    let case = CaseA::new(c(-0.4, 0.2), c(0.8, 0.3)).unwrap();
    let mut s = state_a();
    s.f[(0, 1)] = c(0.8, 0.3);
    s.b[(1, 0)] = c(-0.3, 0.4);
    let (dint, res, res_fd) = check_case_a(case, &s, 1.0);
    eprintln!("case (a) complex: dint {dint:e}, PIV res {res:e}, PIV res (fd) {res_fd:e}");
    assert!(dint < 1e-11, "{dint}");
    assert!(res < 1e-8, "{res}");
    assert!(res_fd < 1e-8, "{res_fd}");
}

fn check_case_b(case: CaseB, s0: &ChainState, x1: f64) -> (f64, f64, f64) {
    let mut chain = case.chain().unwrap();
    let i0 = case.integrals(s0).unwrap();
    let (_, sq0) = case.painleve_point(s0).unwrap();
    let traj = run(&mut chain, s0, 0.0, x1);
    let (mut dint, mut res, mut res_fd) = (0.0f64, 0.0f64, 0.0f64);
    for (_, s) in &traj {
        let i = case.integrals(s).unwrap();
        let scale = 1.0 + i0.c3.norm() + i0.c4.norm() + i0.c5.norm();
        for (a, b) in [(i.c2, i0.c2), (i.c3, i0.c3), (i.c4, i0.c4), (i.c5, i0.c5)] {
            dint = dint.max((a - b).norm() / scale);
        }
        let (p, sq) = case.painleve_point(s).unwrap();
        assert!((sq - sq0).norm() < 1e-9, "branch of sqrt(c3) changed");
        let sc = 1.0 + p.d2y.norm();
        res = res.max(case.p34_residual(&p, sq0).norm() / sc);
        // y'' independently from the (fbtop) right-hand side: b3 = B21, y = amp·b3.
        let (_, d2) = derivs(&mut chain, s);
        let ratio = p.y / s.b[(1, 0)]; // amp
        let a = case.alpha();
        let c2 = i0.c2;
        let k2 = (2.0 * a * c2).powf(1.0 / 3.0).powi(2);
        let dz = -2.0 * a * c2 / k2;
        let p_fd = PainlevePoint {
            d2y: ratio * entry(&d2, 8, 1, 0) / (dz * dz),
            ..p
        };
        res_fd = res_fd.max(case.p34_residual(&p_fd, sq0).norm() / sc);
    }
    (dint, res, res_fd)
}

#[test]
fn case_b_real_integrals_and_p34() {
    let case = CaseB::new(c(1.0, 0.0)).unwrap();
    let (dint, res, res_fd) = check_case_b(case, &state_b(), 1.5);
    eprintln!("case (b) real: dint {dint:e}, P34 res {res:e}, P34 res (fd) {res_fd:e}");
    assert!(dint < 1e-11, "{dint}");
    assert!(res < 1e-8, "{res}");
    assert!(res_fd < 1e-8, "{res_fd}");
}

#[test]
fn case_b_complex_integrals_and_p34() {
    let case = CaseB::new(c(-0.7, 0.4)).unwrap();
    let mut s = state_b();
    s.f[(1, 0)] = c(0.7, -0.5);
    s.b[(0, 1)] = c(0.5, 0.3);
    let (dint, res, res_fd) = check_case_b(case, &s, 1.0);
    eprintln!("case (b) complex: dint {dint:e}, P34 res {res:e}, P34 res (fd) {res_fd:e}");
    assert!(dint < 1e-11, "{dint}");
    assert!(res < 1e-8, "{res}");
    assert!(res_fd < 1e-8, "{res_fd}");
}

fn horner(p: &[C64], x: C64) -> C64 {
    p.iter().rev().fold(c(0.0, 0.0), |acc, &a| acc * x + a)
}

#[test]
fn alpha_zero_quadratures() {
    // Case (a): (g2')² = P(g2), quartic.
    let case = CaseA::new(c(0.5, 0.0), c(0.0, 0.0)).unwrap();
    let mut chain = case.chain().unwrap();
    let s0 = state_a();
    let p = case.quadrature_poly(&s0).unwrap();
    let mut worst_a = 0.0f64;
    for (_, s) in run(&mut chain, &s0, 0.0, 2.0) {
        let (g, dg) = case.g2_and_derivative(&s).unwrap();
        let r = (dg * dg - horner(&p, g)).norm() / (1.0 + (dg * dg).norm());
        worst_a = worst_a.max(r);
        let pn = case.quadrature_poly(&s).unwrap();
        for k in 0..5 {
            assert!((pn[k] - p[k]).norm() < 1e-11 * (1.0 + p[k].norm()));
        }
    }
    // Case (b): (b3')² = P(b3), cubic.
    let case = CaseB::new(c(0.0, 0.0)).unwrap();
    let mut chain = case.chain().unwrap();
    let s0 = state_b();
    let p = case.quadrature_poly(&s0).unwrap();
    let mut worst_b = 0.0f64;
    for (_, s) in run(&mut chain, &s0, 0.0, 1.5) {
        let (b3, db3) = case.b3_and_derivative(&s).unwrap();
        let r = (db3 * db3 - horner(&p, b3)).norm() / (1.0 + (db3 * db3).norm());
        worst_b = worst_b.max(r);
    }
    eprintln!("alpha = 0 quadratures: case (a) {worst_a:e}, case (b) {worst_b:e}");
    assert!(worst_a < 1e-11 && worst_b < 1e-11);
    assert_eq!(
        CaseA::new(c(0.5, 0.0), c(1.0, 0.0))
            .unwrap()
            .quadrature_poly(&s0),
        Err(PainleveError::AlphaNonZero)
    );
}

/// Largest relative change of the case (b) integrals, each relative to the size of its terms.
fn drift_b(case: &CaseB, s: &ChainState, i0: &CaseBIntegrals) -> f64 {
    let v = case.reduce(s).unwrap();
    let i = case.integrals(s).unwrap();
    let a = case.alpha();
    let t3 = (v.b2 * v.b3).norm() + v.b1.norm_sqr();
    let t4 = (2.0 * v.c2 * v.f2).norm() + v.b3.norm() + 2.0 * v.g.norm_sqr();
    let t5 = (v.c2 * v.x_var * v.x_var).norm()
        + (v.c2 * v.b2).norm()
        + ((v.x_var + v.f2) * v.b3).norm()
        + (2.0 * (v.b1 - a) * v.g).norm();
    ((i.c3 - i0.c3).norm() / t3)
        .max((i.c4 - i0.c4).norm() / t4)
        .max((i.c5 - i0.c5).norm() / t5)
}

fn drift_a(case: &CaseA, s: &ChainState, i0: &CaseAIntegrals) -> f64 {
    let v = case.reduce(s).unwrap();
    let i = case.integrals(s).unwrap();
    let t3 = v.h.norm() + (case.gamma() * v.b1).norm();
    let t4 = v.b1.norm_sqr() + (v.g2 * v.g3 * v.h).norm();
    ((i.c3 - i0.c3).norm() / t3)
        .max((i.c4 - i0.c4).norm() / t4)
        .max((i.c2 - i0.c2).norm() / (1.0 + i0.c2.norm()))
}

#[test]
fn case_b_continuation_past_poles() {
    let case = CaseB::new(c(1.0, 0.0)).unwrap();
    let mut chain = case.chain().unwrap();
    let s0 = state_b();
    let i0 = case.integrals(&s0).unwrap();
    let (_, sq0) = case.painleve_point(&s0).unwrap();
    let cn =
        continue_past_poles(&mut chain, &s0, 0.0, 10.0, &ContinuationOptions::default()).unwrap();
    assert!(cn.poles.len() >= 3, "only {} poles", cn.poles.len());
    assert_eq!(cn.x, 10.0);
    for p in &cn.poles {
        let i = case.integrals(&p.after).unwrap();
        let abs = (i.c3 - i0.c3)
            .norm()
            .max((i.c4 - i0.c4).norm())
            .max((i.c5 - i0.c5).norm());
        let rel = drift_b(&case, &p.after, &i0);
        let (pt, _) = case.painleve_point(&p.after).unwrap();
        let res = case.p34_residual(&pt, sq0).norm() / (1.0 + pt.d2y.norm());
        eprintln!(
            "case (b) pole near x = {:.6} (dist est {:.1e}, radius {}): |dc| {abs:.2e}, \
             rel {rel:.2e}, P34 res {res:.2e}",
            p.center, p.distance_estimate, p.radius
        );
        assert!(rel < 1e-11, "{rel}");
        assert!(abs < 1e-8, "{abs}");
        assert!(res < 1e-8, "{res}");
    }
    // Along the real stretches between the poles too.
    let mut worst = 0.0f64;
    let mut y = vec![0.0; 16];
    for seg in &cn.segments {
        let (a, b) = seg.x_range();
        for k in 0..=200 {
            let x = a + (b - a) * k as f64 / 200.0;
            // Away from the poles (within a radius the values are huge and only the
            // dense output's absolute accuracy is meaningful).
            if cn.poles.iter().any(|p| (x - p.center).abs() < p.radius) {
                continue;
            }
            seg.eval(x, &mut y).unwrap();
            let i = case
                .integrals(&ChainState::try_unpack(2, &y).unwrap())
                .unwrap();
            for (a, b) in [(i.c3, i0.c3), (i.c4, i0.c4), (i.c5, i0.c5)] {
                worst = worst.max((a - b).norm() / (1.0 + b.norm()));
            }
        }
    }
    eprintln!(
        "case (b) integrals along the stretches (outside the detours): |dc|/(1+|c|) {worst:.2e}"
    );
    assert!(worst < 1e-8, "{worst}");
    // The blow-up of a plain run names the first pole.
    let err = Dop853::new(opts())
        .solve(&mut chain, 0.0, &s0.pack(), 10.0, &mut [], |_| {
            Control::Continue
        })
        .unwrap_err();
    let xp = pole_from_error(&err).expect("a blow-up");
    eprintln!("plain run stops at x = {xp} ({err})");
    assert!((xp - cn.poles[0].center).abs() < 1e-2);
}

#[test]
fn detour_is_path_independent() {
    // Meromorphic solutions: upper and lower semicircles give the same continuation.
    let case = CaseB::new(c(1.0, 0.0)).unwrap();
    let mut chain = case.chain().unwrap();
    let cn = continue_past_poles(
        &mut chain,
        &state_b(),
        0.0,
        3.0,
        &ContinuationOptions::default(),
    )
    .unwrap();
    let p = &cn.poles[0];
    let o = opts();
    let up = semicircle_detour(&mut chain, &p.before, p.center, p.radius, o).unwrap();
    let lo = semicircle_detour_lower(&mut chain, &p.before, p.center, p.radius, o).unwrap();
    let scale = up.pack().iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let diff = up
        .pack()
        .iter()
        .zip(lo.pack())
        .fold(0.0f64, |a, (u, l)| a.max((u - l).abs()));
    eprintln!("upper vs lower detour: max diff {diff:.2e} (scale {scale:.2e})");
    assert!(diff < 1e-10 * scale.max(1.0));
    // The imaginary parts vanish again on the real line (real data).
    let im = up
        .pack()
        .iter()
        .skip(1)
        .step_by(2)
        .fold(0.0f64, |a, v| a.max(v.abs()));
    assert!(im < 1e-10 * scale.max(1.0), "{im}");
}

#[test]
fn case_a_continuation_past_poles() {
    let case = CaseA::new(c(0.5, 0.0), c(1.0, 0.0)).unwrap();
    let mut chain = case.chain().unwrap();
    let s0 = state_a();
    let i0 = case.integrals(&s0).unwrap();
    let cn =
        continue_past_poles(&mut chain, &s0, 0.0, 8.0, &ContinuationOptions::default()).unwrap();
    assert!(cn.poles.len() >= 3, "only {} poles", cn.poles.len());
    for p in &cn.poles {
        let i = case.integrals(&p.after).unwrap();
        let abs = (i.c3 - i0.c3).norm().max((i.c4 - i0.c4).norm());
        let rel = drift_a(&case, &p.after, &i0);
        let pt = case.painleve_point(&p.after).unwrap();
        let res = case.piv_residual(&pt, i0.c3, i0.c4).norm() / (1.0 + pt.d2y.norm());
        eprintln!(
            "case (a) pole near x = {:.6} (dist est {:.1e}): |dc| {abs:.2e}, rel {rel:.2e}, \
             PIV res {res:.2e}",
            p.center, p.distance_estimate
        );
        assert!(rel < 1e-11, "{rel}");
        assert!(abs < 1e-8, "{abs}");
        assert!(res < 1e-8, "{res}");
    }
}

#[test]
fn bad_input_is_an_error() {
    assert!(matches!(
        CaseA::new(c(1.0, 0.0), c(1.0, 0.0)),
        Err(PainleveError::BadGamma(_))
    ));
    assert!(matches!(
        CaseA::new(c(0.0, 0.0), c(1.0, 0.0)),
        Err(PainleveError::BadGamma(_))
    ));
    assert!(matches!(
        CaseA::new(c(0.5, 0.0), c(f64::NAN, 0.0)),
        Err(PainleveError::NonFinite(_))
    ));
    let case = CaseA::new(c(0.5, 0.0), c(1.0, 0.0)).unwrap();
    let big = ChainState {
        f: CMat::zeros(3, 3),
        b: CMat::zeros(3, 3),
    };
    assert!(matches!(
        case.reduce(&big),
        Err(PainleveError::NotTwoByTwo { rows: 3, .. })
    ));
    let mut s = state_a();
    s.f[(0, 1)] = c(0.0, 0.0);
    assert_eq!(case.reduce(&s), Err(PainleveError::Degenerate("f2")));
    let a0 = CaseA::new(c(0.5, 0.0), c(0.0, 0.0)).unwrap();
    assert_eq!(a0.painleve_point(&state_a()), Err(PainleveError::AlphaZero));
    let b = CaseB::new(c(1.0, 0.0)).unwrap();
    let mut s = state_b();
    s.f[(1, 0)] = c(0.0, 0.0);
    assert!(matches!(
        b.painleve_point(&s),
        Err(PainleveError::Degenerate(_))
    ));
    let mut chain = b.chain().unwrap();
    let o = ContinuationOptions::default();
    assert!(matches!(
        continue_past_poles(&mut chain, &state_b(), 1.0, 0.0, &o),
        Err(PainleveError::InvalidInput(_))
    ));
    assert!(matches!(
        semicircle_detour(&mut chain, &state_b(), 0.0, -1.0, o.ode),
        Err(PainleveError::InvalidInput(_))
    ));
}

/// A continuation that cannot finish keeps what it computed: with at most one pole allowed,
/// case (b) (poles near 1.827, 4.907, …) stops at the second with the first crossed, both
/// real stretches kept and the state at the stop; `continue_past_poles` turns the same
/// stop into an error. The first pole, located from the growth before it, is a double pole
/// (order 2.00 to 0.05) lying inside its detour.
#[test]
fn partial_continuation_keeps_what_it_computed() {
    let case = CaseB::new(c(1.0, 0.0)).unwrap();
    let mut chain = case.chain().unwrap();
    let o = ContinuationOptions {
        max_poles: 1,
        ..ContinuationOptions::default()
    };
    let cn = continue_past_poles_partial(&mut chain, &state_b(), 0.0, 10.0, &o).unwrap();
    assert!(
        matches!(cn.stop, Some(PainleveError::InvalidInput(_))),
        "{:?}",
        cn.stop
    );
    assert_eq!(cn.poles.len(), 1);
    assert_eq!(cn.segments.len(), 2);
    let p = &cn.poles[0];
    assert!((p.order - 2.0).abs() < 0.05, "order {}", p.order);
    assert!((p.pole - p.center).abs() < p.radius);
    assert!(cn.x > p.pole + p.radius && cn.x < 10.0);
    let (_, b) = cn.segments[1].x_range();
    assert_eq!(cn.x, b);
    assert!(matches!(
        continue_past_poles(&mut chain, &state_b(), 0.0, 10.0, &o),
        Err(PainleveError::InvalidInput(_))
    ));
}

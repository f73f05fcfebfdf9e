//! Tests of the matrix Darboux transformations (section "Matrix Darboux transformations and
//! dressing chain"): (u1), (uf), (ufb), (phiB), (phiU), (factorization), the inverse (erratum
//! E7), the iterations (ALLA), (ufbn), (fbx) and the zero-curvature form (FU), (UFf).
//!
//! Tolerances. φ and ψ are integrated by DOP853 at rtol = 1e-13 over intervals of length ≤ π
//! on which the solutions grow by at most a few orders of magnitude, so the dense outputs
//! carry relative errors of about 1e-12; identities that are algebraic in the frame
//! (φ, φ', φ'') hold to round-off (1e-13), those comparing two integrations to 1e-10. Checks
//! through finite differences (used only here, to test the F', B' formulas independently) use
//! a 4th-order central difference with h = 1e-3: truncation ~h⁴ = 1e-12 times a derivative
//! bound, round-off ~1e-16/h = 1e-13, hence 1e-8.

use dressing::darboux::{
    diagonal_lambda, jordan_block, DarbouxError, DarbouxOptions, DarbouxSequence, DarbouxTransform,
};
use dressing::linalg::{commutator, CMat};
use dressing::ode::{magnus::MagnusOrder, Control, DenseSolution, Dop853, Dop853Options};
use dressing::spectral::bands::{band_structure, BandOptions, EdgeKind};
use dressing::spectral::floquet::Monodromy;
use dressing::spectral::potential::PseudoMathieu;
use dressing::spectral::Potential;
use num_complex::Complex64;
use std::sync::Arc;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

fn r(v: f64) -> Complex64 {
    Complex64::new(v, 0.0)
}

fn mat(rows: &[&[Complex64]]) -> CMat {
    CMat::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

/// A constant real symmetric potential.
struct Constant(CMat);

impl Potential for Constant {
    fn dim(&self) -> usize {
        self.0.nrows()
    }
    fn eval_into(&self, _x: f64, out: &mut CMat) {
        out.copy_from(&self.0)
    }
    fn period(&self) -> Option<f64> {
        None
    }
    fn is_real(&self) -> bool {
        true
    }
    fn is_symmetric(&self) -> bool {
        false
    }
}

/// A smooth, 2π-periodic, real, non-symmetric potential of our own:
/// `U = [[cos x + 0.3 sin 2x, 0.4 cos x], [0.2 + 0.1 sin x, −0.5 cos 3x]]`.
struct Smooth;

impl Smooth {
    fn du(x: f64) -> CMat {
        mat(&[
            &[r(-x.sin() + 0.6 * (2.0 * x).cos()), r(-0.4 * x.sin())],
            &[r(0.1 * x.cos()), r(1.5 * (3.0 * x).sin())],
        ])
    }
}

impl Potential for Smooth {
    fn dim(&self) -> usize {
        2
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        out[(0, 0)] = r(x.cos() + 0.3 * (2.0 * x).sin());
        out[(0, 1)] = r(0.4 * x.cos());
        out[(1, 0)] = r(0.2 + 0.1 * x.sin());
        out[(1, 1)] = r(-0.5 * (3.0 * x).cos());
    }
    fn period(&self) -> Option<f64> {
        Some(2.0 * std::f64::consts::PI)
    }
    fn is_real(&self) -> bool {
        true
    }
    fn is_symmetric(&self) -> bool {
        false
    }
}

fn pm_du(a: f64, x: f64) -> CMat {
    let (s, co) = (2.0 * x).sin_cos();
    mat(&[
        &[r(-2.0 * a * s), r(2.0 * a * co)],
        &[r(2.0 * a * co), r(2.0 * a * s)],
    ])
}

/// The three test potentials with their derivatives U'.
type Case = (&'static str, Arc<dyn Potential>, Box<dyn Fn(f64) -> CMat>);

fn cases() -> Vec<Case> {
    let cst = mat(&[&[r(2.0), r(1.0)], &[r(1.0), r(0.0)]]);
    vec![
        (
            "constant",
            Arc::new(Constant(cst)),
            Box::new(|_| CMat::zeros(2, 2)),
        ),
        (
            "pseudo-Mathieu",
            Arc::new(PseudoMathieu { a: 1.0 }),
            Box::new(|x| pm_du(1.0, x)),
        ),
        ("smooth", Arc::new(Smooth), Box::new(Smooth::du)),
    ]
}

/// A generic DT: Λ = diag(β1, β2) with a complex β2, φ(0) = I, φ'(0) fixed.
fn generic_dt(u: Arc<dyn Potential>) -> DarbouxTransform {
    let lambda = diagonal_lambda(&[r(-1.5), c(-0.7, 0.3)]);
    let phi0 = CMat::identity(2, 2);
    let dphi0 = mat(&[&[r(0.3), r(-0.2)], &[r(0.1), r(0.5)]]);
    DarbouxTransform::new(
        u,
        &lambda,
        &phi0,
        &dphi0,
        0.0,
        2.0,
        &DarbouxOptions::default(),
    )
    .expect("DT")
}

/// Integrate ψ'' = (U − λ)ψ for a d×k matrix ψ, keeping the dense output (state: ψ, ψ'
/// packed column-major, re/im interleaved).
fn solve(
    u: &dyn Potential,
    lambda: Complex64,
    psi0: &CMat,
    dpsi0: &CMat,
    x1: f64,
) -> DenseSolution {
    let (d, k) = (psi0.nrows(), psi0.ncols());
    let n = d * k;
    let mut y0 = Vec::new();
    for z in psi0.iter().chain(dpsi0.iter()) {
        y0.push(z.re);
        y0.push(z.im);
    }
    let mut ub = CMat::zeros(d, d);
    let mut sys = dressing::ode::from_fn(4 * n, |x, y: &[f64], dy: &mut [f64]| {
        u.eval_into(x, &mut ub);
        let psi = CMat::from_fn(d, k, |i, j| {
            let m = i + j * d;
            c(y[2 * m], y[2 * m + 1])
        });
        let dd = (&ub - CMat::identity(d, d) * lambda) * psi;
        dy[..2 * n].copy_from_slice(&y[2 * n..]);
        for (m, z) in dd.iter().enumerate() {
            dy[2 * n + 2 * m] = z.re;
            dy[2 * n + 2 * m + 1] = z.im;
        }
    });
    let mut ode = Dop853::new(Dop853Options {
        rtol: 1e-13,
        atol: 1e-15,
        ..Dop853Options::default()
    });
    let mut sol = DenseSolution::new();
    ode.solve(&mut sys, 0.0, &y0, x1, &mut [], |st| {
        sol.push(st);
        Control::Continue
    })
    .expect("integration");
    sol
}

fn eval_psi(sol: &DenseSolution, d: usize, k: usize, x: f64) -> (CMat, CMat) {
    let mut y = vec![0.0; sol.dim()];
    sol.eval(x, &mut y).expect("in range");
    let n = d * k;
    let psi = CMat::from_fn(d, k, |i, j| {
        let m = i + j * d;
        c(y[2 * m], y[2 * m + 1])
    });
    let dpsi = CMat::from_fn(d, k, |i, j| {
        let m = n + i + j * d;
        c(y[2 * m], y[2 * m + 1])
    });
    (psi, dpsi)
}

fn grid(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|k| a + (b - a) * k as f64 / n as f64).collect()
}

/// ψ̃ = ψ' + Fψ solves the new equation: integrate −ψ̃'' + Ũψ̃ = λψ̃ from ψ̃(0), ψ̃'(0) and
/// compare with the transform of the integrated ψ on a grid (both the value and ψ̃').
#[test]
fn transformed_solution_solves_new_equation() {
    let lambda = c(0.8, 0.1);
    let psi0 = mat(&[&[r(1.0), r(0.2)], &[r(-0.4), r(1.0)]]);
    let dpsi0 = mat(&[&[r(0.0), r(1.0)], &[r(0.5), r(-0.3)]]);
    for (name, u, _) in cases() {
        let t = generic_dt(u.clone());
        let old = solve(u.as_ref(), lambda, &psi0, &dpsi0, 2.0);
        let (p, dp) = eval_psi(&old, 2, 2, 0.0);
        let (pt0, dpt0) = t.apply(0.0, lambda, &p, &dp).unwrap();
        let new = solve(&t, lambda, &pt0, &dpt0, 2.0);
        let mut worst = 0.0f64;
        for x in grid(0.0, 2.0, 40) {
            let (p, dp) = eval_psi(&old, 2, 2, x);
            let (pt, dpt) = t.apply(x, lambda, &p, &dp).unwrap();
            let (qt, dqt) = eval_psi(&new, 2, 2, x);
            let scale = pt.norm().max(dpt.norm()).max(1.0);
            worst = worst
                .max((&pt - qt).norm() / scale)
                .max((&dpt - dqt).norm() / scale);
        }
        println!("{name}: max relative |ψ̃ − ψ̃_new| = {worst:.2e}");
        assert!(worst < 1e-10, "{name}: {worst:e}");
    }
}

/// The inverse ψ = (λI − B)⁻¹Āψ̃ recovers ψ and ψ' (erratum E7); the printed
/// (B − λI)⁻¹ gives −ψ. At λ ∈ spec B it is refused.
#[test]
fn inverse_recovers_psi() {
    let lambda = c(0.8, 0.1);
    let psi0 = mat(&[&[r(1.0)], &[r(-0.4)]]);
    let dpsi0 = mat(&[&[r(0.3)], &[r(0.5)]]);
    for (name, u, _) in cases() {
        let t = generic_dt(u.clone());
        let old = solve(u.as_ref(), lambda, &psi0, &dpsi0, 2.0);
        let mut worst = 0.0f64;
        let mut printed = 0.0f64;
        for x in grid(0.0, 2.0, 20) {
            let (p, dp) = eval_psi(&old, 2, 1, x);
            let (pt, dpt) = t.apply(x, lambda, &p, &dp).unwrap();
            let (q, dq) = t.invert(x, lambda, &pt, &dpt).unwrap();
            let s = p.norm().max(dp.norm());
            worst = worst.max((&q - &p).norm() / s).max((&dq - &dp).norm() / s);
            // printed formula: (B − λI)⁻¹Āψ̃ = −ψ
            let fr = t.frame(x).unwrap();
            let abar = -&dpt + &fr.f * &pt;
            let wrong = (&fr.b - CMat::identity(2, 2) * lambda)
                .lu()
                .solve(&abar)
                .unwrap();
            printed = printed.max((&wrong + &p).norm() / s);
        }
        println!("{name}: inverse error {worst:.2e}, (B − λ)⁻¹Āψ̃ + ψ = {printed:.2e}");
        assert!(worst < 1e-12, "{name}: {worst:e}");
        assert!(printed < 1e-12, "{name}: {printed:e}");
        let e = t.invert(1.0, r(-1.5), &psi0, &dpsi0).unwrap_err();
        assert!(matches!(e, DarbouxError::LambdaInSpectrumB { .. }), "{e}");
        let e = t.invert(1.0, c(-0.7, 0.3), &psi0, &dpsi0).unwrap_err();
        assert!(matches!(e, DarbouxError::LambdaInSpectrumB { .. }), "{e}");
    }
}

fn fd<F: Fn(f64) -> CMat>(f: F, x: f64) -> CMat {
    let h = 1e-3;
    (f(x - 2.0 * h) - f(x + 2.0 * h) + (f(x + h) - f(x - h)) * r(8.0)) / r(12.0 * h)
}

/// (uf) U' + F'' = [U, F] + 2F'F and (ufb) U = −F' + F² + B, B' = [B, F]; F' and B' are also
/// checked against finite differences of F and B (independent of the formula for F').
#[test]
fn uf_and_ufb_hold() {
    for (name, u, du) in cases() {
        let t = generic_dt(u);
        let (mut e_uf, mut e_ufb, mut e_b, mut e_fd) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for x in grid(0.1, 1.9, 30) {
            let fr = t.frame(x).unwrap();
            let ddf = fr.ddf(&du(x), t.lambda());
            let lhs = du(x) + &ddf;
            let rhs = commutator(&fr.u, &fr.f) + &fr.df * &fr.f * r(2.0);
            e_uf = e_uf.max((&lhs - &rhs).norm() / lhs.norm().max(rhs.norm()).max(1.0));
            let ufb = -&fr.df + &fr.f * &fr.f + &fr.b;
            e_ufb = e_ufb.max((&fr.u - ufb).norm() / fr.u.norm().max(1.0));
            let db_fd = fd(|y| t.b(y).unwrap(), x);
            e_b = e_b.max((&db_fd - fr.db()).norm() / fr.b.norm().max(1.0));
            let df_fd = fd(|y| t.f(y).unwrap(), x);
            e_fd = e_fd.max((&df_fd - &fr.df).norm() / fr.df.norm().max(1.0));
        }
        println!("{name}: (uf) {e_uf:.2e}, (ufb) {e_ufb:.2e}, B' fd {e_b:.2e}, F' fd {e_fd:.2e}");
        assert!(e_uf < 1e-11, "{name} uf {e_uf:e}");
        assert!(e_ufb < 1e-11, "{name} ufb {e_ufb:e}");
        assert!(e_b < 1e-8, "{name} B' {e_b:e}");
        assert!(e_fd < 1e-8, "{name} F' {e_fd:e}");
    }
}

/// A test function g with g, g', g'', g'''.
fn g(x: f64) -> [CMat; 4] {
    let (s, co) = x.sin_cos();
    let e = (0.3 * x).exp();
    [
        mat(&[&[r(s + 0.3)], &[r(x * x * e)]]),
        mat(&[&[r(co)], &[r((2.0 * x + 0.3 * x * x) * e)]]),
        mat(&[&[r(-s)], &[r((2.0 + 1.2 * x + 0.09 * x * x) * e)]]),
        mat(&[&[r(-co)], &[r((1.8 + 0.54 * x + 0.027 * x * x) * e)]]),
    ]
}

/// (factorization): L = ĀA + B, L̃ = AĀ + B and AL = L̃A on a test function, with all
/// derivatives written out (A = D + F, Ā = −D + F).
#[test]
fn factorization_identities() {
    for (name, u, du) in cases() {
        let t = generic_dt(u);
        let (mut e1, mut e2, mut e3) = (0.0f64, 0.0f64, 0.0f64);
        for x in grid(0.1, 1.9, 25) {
            let fr = t.frame(x).unwrap();
            let ddf = fr.ddf(&du(x), t.lambda());
            let [g0, g1, g2, g3] = g(x);
            let (f, df) = (&fr.f, &fr.df);
            // Lg and L̃g
            let lg = -&g2 + &fr.u * &g0;
            let ltg = -&g2 + &fr.u_new * &g0;
            // h = Ag = g' + Fg, h' = g'' + F'g + Fg'
            let h = &g1 + f * &g0;
            let dh = &g2 + df * &g0 + f * &g1;
            // ĀAg = −h' + Fh
            let abar_a = -&dh + f * &h;
            // k = Āg = −g' + Fg, k' = −g'' + F'g + Fg'; AĀg = k' + Fk
            let k = -&g1 + f * &g0;
            let dk = -&g2 + df * &g0 + f * &g1;
            let a_abar = &dk + f * &k;
            let s = lg.norm().max(ltg.norm()).max(1.0);
            e1 = e1.max((&lg - (&abar_a + &fr.b * &g0)).norm() / s);
            e2 = e2.max((&ltg - (&a_abar + &fr.b * &g0)).norm() / s);
            // A(Lg) = (Lg)' + F Lg, (Lg)' = −g''' + U'g + Ug'
            let dlg = -&g3 + du(x) * &g0 + &fr.u * &g1;
            let alg = &dlg + f * &lg;
            // L̃(Ag) = −h'' + Ũh, h'' = g''' + F''g + 2F'g' + Fg''
            let ddh = &g3 + &ddf * &g0 + df * &g1 * r(2.0) + f * &g2;
            let lah = -&ddh + &fr.u_new * &h;
            e3 = e3.max((&alg - &lah).norm() / alg.norm().max(1.0));
        }
        println!("{name}: L = ĀA + B {e1:.2e}, L̃ = AĀ + B {e2:.2e}, AL = L̃A {e3:.2e}");
        assert!(e1 < 1e-12 && e2 < 1e-12 && e3 < 1e-11, "{name}");
    }
}

/// Orthonormal basis of the dominant 2-dimensional invariant subspace of a real 4×4 M by
/// subspace iteration (Gram–Schmidt).
fn dominant_subspace(m: &CMat) -> CMat {
    let mut q = CMat::from_fn(4, 2, |i, j| r(1.0 + (i * 3 + j * 5) as f64 % 7.0));
    for _ in 0..60 {
        q = m * q;
        let mut c0 = q.column(0).into_owned();
        c0 /= r(c0.norm());
        let mut c1 = q.column(1).into_owned();
        let p = c0.dotc(&c1);
        c1 -= &c0 * p;
        c1 /= r(c1.norm());
        q.set_column(0, &c0);
        q.set_column(1, &c1);
    }
    q
}

/// Iso-spectrality: a DT of the pseudo-Mathieu operator (A = 1) by the Floquet-periodic φ
/// spanning the growing solutions at β = −1 below the spectrum (−A²/4), Λ = βI. This φ is
/// Lagrangian (φᵀφ' symmetric is conserved for scalar Λ), so F is symmetric and Ũ real
/// symmetric π-periodic; its band edges (`band_structure`) and its Floquet multipliers equal
/// those of U (M̃(λ) = A M(λ) A⁻¹ for λ ≠ β).
#[test]
fn isospectral_pseudo_mathieu() {
    let pm = PseudoMathieu { a: 1.0 };
    let beta = -1.0;
    let (mono, _) = Monodromy::converged(&pm, MagnusOrder::Six, &[beta], 1e-13).unwrap();
    let q = dominant_subspace(&mono.matrix(r(beta)));
    let phi0 = q.rows(0, 2).into_owned();
    let dphi0 = q.rows(2, 2).into_owned();
    let lambda = diagonal_lambda(&[r(beta), r(beta)]);
    let pi = std::f64::consts::PI;
    let t = DarbouxTransform::new(
        Arc::new(pm),
        &lambda,
        &phi0,
        &dphi0,
        0.0,
        pi,
        &DarbouxOptions::default(),
    )
    .unwrap();
    println!(
        "Floquet defect {:.2e}, Im {:.2e}, asym {:.2e}",
        t.floquet_defect().unwrap(),
        t.imaginary_defect(),
        t.asymmetry()
    );
    assert_eq!(t.period(), Some(pi));
    assert!(t.is_real() && t.is_symmetric());
    // Ũ is really a new potential
    let du = (t.eval(0.3) - pm.eval(0.3)).norm();
    assert!(du > 0.1, "{du}");

    let probes = [-0.5, 0.5, 3.0];
    let (m1, _) = Monodromy::converged(&pm, MagnusOrder::Six, &probes, 1e-12).unwrap();
    let (m2, _) = Monodromy::converged(&t, MagnusOrder::Six, &probes, 1e-12).unwrap();
    let mut worst = 0.0f64;
    for l in [-0.6, -0.2, 0.4, 1.3, 2.5, 4.0] {
        let a = m1.analyse(l).unwrap();
        let b = m2.analyse(l).unwrap();
        assert_eq!(a.multiplicity, b.multiplicity, "λ = {l}");
        for (x, y) in a.lyapunov.iter().zip(&b.lyapunov) {
            worst = worst.max((x - y).abs() / x.abs().max(1.0));
        }
    }
    println!("Lyapunov polynomial max rel. difference {worst:.2e}");
    assert!(worst < 1e-8, "{worst:e}");

    let opts = BandOptions::default();
    let b1 = band_structure(&pm, -1.0, 5.0, &opts).unwrap();
    let b2 = band_structure(&t, -1.0, 5.0, &opts).unwrap();
    println!("U edges {:?}", b1.edges);
    println!("Ũ edges {:?}", b2.edges);
    // The bottom edge −A²/4 is a degenerate resonance (multiplicity 0 → 4, erratum E16);
    // the scan must report it as one classified edge for both operators.
    let clean = |b: &dressing::spectral::bands::BandStructure| {
        assert!(
            b.edges.iter().all(|e| e.kind != EdgeKind::Unclassified),
            "{:?}",
            b.edges
        );
        b.edges
            .iter()
            .map(|e| (e.lambda, e.kind))
            .collect::<Vec<_>>()
    };
    let (c1, c2) = (clean(&b1), clean(&b2));
    assert_eq!(c1.len(), c2.len());
    let mut de = 0.0f64;
    for (e1, e2) in c1.iter().zip(&c2) {
        assert_eq!(e1.1, e2.1);
        de = de.max((e1.0 - e2.0).abs());
    }
    println!("edges {:?}", c1);
    println!("max edge difference {de:.2e}");
    assert!(de < 1e-7, "{de:e}");
    // multiplicities agree between the edges
    for l in [-0.1, 1.0, 3.0, 4.5] {
        let m = |b: &dressing::spectral::bands::BandStructure| {
            b.bands
                .iter()
                .find(|bd| bd.lo < l && l < bd.hi)
                .map_or(0, |bd| bd.multiplicity)
        };
        assert_eq!(m(&b1), m(&b2), "λ = {l}");
    }
    assert!((b1.edges[0].lambda + 0.25).abs() < 1e-7);
}

/// The matrix DT is not symmetric (remark after (ALLA)): with Λ = diag(β1, β2), β1 ≠ β2,
/// the DT of the symmetric pseudo-Mathieu potential is not symmetric, B is not scalar and the
/// factor (λI − B)⁻¹ cannot be dropped; with Λ = βI it can (Āψ̃ = (λ − β)ψ).
#[test]
fn matrix_dt_not_symmetric() {
    let u: Arc<dyn Potential> = Arc::new(PseudoMathieu { a: 1.0 });
    let t = generic_dt(u.clone());
    println!("asymmetry of Ũ: {:.3}", t.asymmetry());
    assert!(u.is_symmetric());
    assert!(!t.is_symmetric() && t.asymmetry() > 1e-2);
    let lambda = r(0.8);
    let psi0 = mat(&[&[r(1.0)], &[r(-0.4)]]);
    let dpsi0 = mat(&[&[r(0.3)], &[r(0.5)]]);
    let old = solve(u.as_ref(), lambda, &psi0, &dpsi0, 2.0);
    let (p, dp) = eval_psi(&old, 2, 1, 1.0);
    let (pt, dpt) = t.apply(1.0, lambda, &p, &dp).unwrap();
    let fr = t.frame(1.0).unwrap();
    let abar = -&dpt + &fr.f * &pt;
    // best scalar multiple of ψ
    let cbest = p.dotc(&abar) / p.dotc(&p);
    let miss = (&abar - &p * cbest).norm() / abar.norm();
    let tr = fr.b.trace() / r(2.0);
    let nonscalar = (&fr.b - CMat::identity(2, 2) * tr).norm();
    println!("B non-scalar part {nonscalar:.3}, Āψ̃ off the line of ψ by {miss:.3}");
    assert!(nonscalar > 0.1 && miss > 1e-2);

    // scalar Λ: Āψ̃ = (λ − β)ψ
    let ls = diagonal_lambda(&[r(-1.0), r(-1.0)]);
    let ts = DarbouxTransform::new(
        u,
        &ls,
        &CMat::identity(2, 2),
        &mat(&[&[r(0.3), r(-0.2)], &[r(0.1), r(0.5)]]),
        0.0,
        2.0,
        &DarbouxOptions::default(),
    )
    .unwrap();
    let (pt, dpt) = ts.apply(1.0, lambda, &p, &dp).unwrap();
    let fr = ts.frame(1.0).unwrap();
    let abar = -&dpt + &fr.f * &pt;
    let e = (&abar - &p * (lambda - r(-1.0))).norm() / abar.norm();
    assert!(e < 1e-12, "{e:e}");
}

/// Two iterated DTs (ALLA) of the smooth potential and of pseudo-Mathieu: (ufbn), (fbx) and
/// the zero-curvature form (FU) with (UFf) along the computed F_n, B_n, to 1e-10.
#[test]
fn iterated_chain_zero_curvature() {
    for (name, u, _) in cases() {
        let mut seq = DarbouxSequence::new(u);
        let opts = DarbouxOptions::default();
        let l0 = diagonal_lambda(&[r(-1.5), r(-0.7)]);
        let l1 = diagonal_lambda(&[r(-2.0), r(-1.1)]);
        let d0 = mat(&[&[r(0.3), r(-0.2)], &[r(0.1), r(0.5)]]);
        let d1 = mat(&[&[r(-0.2), r(0.4)], &[r(0.0), r(0.1)]]);
        seq.push(&l0, &CMat::identity(2, 2), &d0, 0.0, 2.0, &opts)
            .unwrap();
        seq.push(&l1, &CMat::identity(2, 2), &d1, 0.0, 2.0, &opts)
            .unwrap();
        assert_eq!(seq.len(), 2);
        let (mut e_u, mut e_fbx, mut e_fu, mut e_fv) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let v0s = [
            CMat::zeros(2, 2),
            mat(&[&[r(0.7), c(0.1, 0.2)], &[r(-1.3), r(0.4)]]),
        ];
        for x in grid(0.05, 1.95, 30) {
            for n in 0..2 {
                let (a, b) = seq.ufbn_residuals(n, x).unwrap();
                e_u = e_u.max(a).max(b);
                for l in [r(0.0), c(1.3, -0.4)] {
                    e_fu = e_fu.max(seq.zero_curvature_residual(n, x, l).unwrap());
                    for v0 in &v0s {
                        let e = seq.zero_curvature_residual_v(n, x, l, v0).unwrap();
                        e_fv = e_fv.max(e);
                    }
                }
            }
            e_fbx = e_fbx.max(seq.fbx_residual(0, x).unwrap());
        }
        println!(
            "{name}: (ufbn) {e_u:.2e}, (fbx) {e_fbx:.2e}, (FU)+(UFf) {e_fu:.2e}, \
             (FU)+(UFv) {e_fv:.2e}"
        );
        assert!(
            e_u < 1e-10 && e_fbx < 1e-10 && e_fu < 1e-10 && e_fv < 1e-10,
            "{name}"
        );
        // the composed map A_1A_0 sends solutions of L_0 to solutions of L_2: compare with an
        // independent integration of the L_2 equation
        let lambda = c(0.8, 0.1);
        let psi0 = mat(&[&[r(1.0)], &[r(-0.4)]]);
        let dpsi0 = mat(&[&[r(0.3)], &[r(0.5)]]);
        let u0 = seq.potential(0).unwrap();
        let old = solve(u0.as_ref(), lambda, &psi0, &dpsi0, 1.9);
        let compose = |x: f64| {
            let (p, dp) = eval_psi(&old, 2, 1, x);
            let (p1, dp1) = seq.step(0).unwrap().apply(x, lambda, &p, &dp).unwrap();
            seq.step(1).unwrap().apply(x, lambda, &p1, &dp1).unwrap()
        };
        let (q0, dq0) = compose(0.0);
        let u2 = seq.potential(2).unwrap();
        let new = solve(u2.as_ref(), lambda, &q0, &dq0, 1.9);
        let mut e_psi = 0.0f64;
        for x in grid(0.0, 1.9, 20) {
            let (q, dq) = compose(x);
            let (w, dw) = eval_psi(&new, 2, 1, x);
            let s = q.norm().max(dq.norm()).max(1.0);
            e_psi = e_psi.max((&q - w).norm() / s).max((&dq - dw).norm() / s);
        }
        println!("{name}: A_1A_0ψ vs integrated L_2 solution {e_psi:.2e}");
        assert!(e_psi < 1e-10, "{name}: {e_psi:e}");
        assert!(matches!(
            seq.step(2),
            Err(DarbouxError::NoSuchStep { n: 2, len: 2 })
        ));
    }
}

/// Bad input gives typed errors, never a panic.
#[test]
fn bad_input_is_reported() {
    let u: Arc<dyn Potential> = Arc::new(PseudoMathieu { a: 1.0 });
    let o = DarbouxOptions::default();
    let i2 = CMat::identity(2, 2);
    let i3 = CMat::identity(3, 3);
    let z = CMat::zeros(2, 2);
    assert!(matches!(
        DarbouxTransform::new(u.clone(), &i3, &i2, &z, 0.0, 1.0, &o),
        Err(DarbouxError::Shape { .. })
    ));
    assert!(matches!(
        DarbouxTransform::new(u.clone(), &i2, &z, &z, 0.0, 1.0, &o),
        Err(DarbouxError::Singular { .. })
    ));
    assert!(matches!(
        DarbouxTransform::new(u.clone(), &i2, &i2, &z, 1.0, 1.0, &o),
        Err(DarbouxError::Interval(..))
    ));
    let mut nan = i2.clone();
    nan[(0, 1)] = r(f64::NAN);
    assert!(matches!(
        DarbouxTransform::new(u.clone(), &i2, &nan, &z, 0.0, 1.0, &o),
        Err(DarbouxError::Invalid(_))
    ));
    // φ = cos(x)I for U = 0, Λ = I: det φ = cos²x vanishes at π/2 without changing sign and
    // the plain condition number of φ stays 1; the pole of F = tan(x)I must still be found
    let zero: Arc<dyn Potential> = Arc::new(Constant(CMat::zeros(2, 2)));
    let e = DarbouxTransform::new(zero, &i2, &i2, &z, 0.0, 3.0, &o).unwrap_err();
    match e {
        DarbouxError::Singular { x, .. } => {
            assert!((x - std::f64::consts::FRAC_PI_2).abs() < 1e-6, "{x}")
        }
        e => panic!("{e}"),
    }
    let t = DarbouxTransform::new(u, &i2, &i2, &z, 0.0, 0.5, &o).unwrap();
    assert_eq!(t.period(), None);
    assert!(matches!(t.frame(2.0), Err(DarbouxError::OutOfRange { .. })));
    assert!(t.eval(2.0).iter().all(|v| v.re.is_nan()));
    assert!(matches!(
        t.apply(0.2, r(1.0), &CMat::zeros(3, 1), &CMat::zeros(3, 1)),
        Err(DarbouxError::Shape { .. })
    ));
}

/// Λ a Jordan block (phiU2 with an adjoint vector): (ufb), and ψ̃ solves the new equation
/// (checked against an independent integration, as above).
#[test]
fn jordan_block_dt() {
    let u: Arc<dyn Potential> = Arc::new(Smooth);
    let lam = jordan_block(r(-1.2), 2);
    let dphi0 = mat(&[&[r(0.3), r(-0.2)], &[r(0.1), r(0.5)]]);
    let t = DarbouxTransform::new(
        u.clone(),
        &lam,
        &CMat::identity(2, 2),
        &dphi0,
        0.0,
        2.0,
        &DarbouxOptions::default(),
    )
    .unwrap();
    let lambda = r(0.5);
    let psi0 = mat(&[&[r(1.0)], &[r(0.2)]]);
    let dpsi0 = mat(&[&[r(0.0)], &[r(1.0)]]);
    let old = solve(u.as_ref(), lambda, &psi0, &dpsi0, 2.0);
    let (p, dp) = eval_psi(&old, 2, 1, 0.0);
    let (a, b) = t.apply(0.0, lambda, &p, &dp).unwrap();
    let new = solve(&t, lambda, &a, &b, 2.0);
    let (mut e, mut e_ufb, mut e_uf) = (0.0f64, 0.0f64, 0.0f64);
    for x in grid(0.0, 2.0, 20) {
        let (p, dp) = eval_psi(&old, 2, 1, x);
        let (q, dq) = t.apply(x, lambda, &p, &dp).unwrap();
        let (w, dw) = eval_psi(&new, 2, 1, x);
        let s = q.norm().max(dq.norm()).max(1.0);
        e = e.max((&q - w).norm() / s).max((&dq - dw).norm() / s);
        let fr = t.frame(x).unwrap();
        e_ufb = e_ufb.max((&fr.u - (-&fr.df + &fr.f * &fr.f + &fr.b)).norm() / fr.u.norm());
        let lhs = Smooth::du(x) + fr.ddf(&Smooth::du(x), &lam);
        let rhs = commutator(&fr.u, &fr.f) + &fr.df * &fr.f * r(2.0);
        e_uf = e_uf.max((&lhs - &rhs).norm() / lhs.norm().max(1.0));
    }
    println!("Jordan Λ: ψ̃ {e:.2e}, (ufb) {e_ufb:.2e}, (uf) {e_uf:.2e}");
    assert!(e < 1e-10 && e_ufb < 1e-12 && e_uf < 1e-11);
    assert_eq!(t.spectrum_b().len(), 2);
    assert!(matches!(
        t.invert(1.0, r(-1.2), &psi0, &dpsi0),
        Err(DarbouxError::LambdaInSpectrumB { .. })
    ));
}

/// Theorem 2 built: for random tops with d = 2, 3, 4 the eigenfunctions of L = −D² + U,
/// U = Ω² − Ω' + P (schbog), with Λ = diag(spec P(0)), φ(0) = the eigenvectors V of P(0),
/// φ'(0) = −Ω(0)V, give F = −φ'φ⁻¹ = Ω and B = φΛφ⁻¹ = P (phiB), φ = gᵀ for the body frame
/// g' = gΩ, g(0) = Vᵀ, integrated independently with the top, and Ũ = U + 2F' = JUJ⁻¹.
/// Three DOP853 solutions at rtol 1e-13 are compared (the chain behind U, φ, the top with its
/// frame) over x ∈ [0, 3]; relative differences of a few 1e-13 are measured (they add three
/// integration errors), bound 1e-10.
#[test]
fn the_body_frame_comes_from_eigenfunctions_of_l() {
    use dressing::darboux::top_frame;
    use dressing::top::{RMat, Top, TopState};
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
    for d in [2usize, 3, 4] {
        let j: Vec<f64> = (0..d)
            .map(|k| 1.0 + k as f64 + rng.gen_range(0.0..0.5))
            .collect();
        let a = RMat::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
        let p = RMat::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
        let s = TopState {
            omega: &a - a.transpose(),
            p: &p + p.transpose(),
            g: None,
        };
        let top = Top::new(j.clone(), false).unwrap();
        let x_end = 3.0;
        let (t, v) = top_frame(&top, &s, x_end, &DarbouxOptions::default()).unwrap();
        // the top with its frame, g(0) = Vᵀ
        let mut framed = Top::new(j.clone(), true).unwrap();
        let g0 = v.transpose().map(|z| z.re);
        let y0 = framed.pack(&TopState {
            g: Some(g0),
            ..s.clone()
        });
        let mut ode = Dop853::new(Dop853Options {
            rtol: 1e-13,
            atol: 1e-15,
            ..Dop853Options::default()
        });
        let mut sol = DenseSolution::new();
        ode.solve(&mut framed, 0.0, &y0, x_end, &mut [], |st| {
            sol.push(st);
            Control::Continue
        })
        .unwrap();
        let jm = CMat::from_fn(d, d, |i, k| c(if i == k { j[i] } else { 0.0 }, 0.0));
        let jinv = CMat::from_fn(d, d, |i, k| c(if i == k { 1.0 / j[i] } else { 0.0 }, 0.0));
        let cplx = |m: &RMat| m.map(|x| c(x, 0.0));
        let mut y = vec![0.0; y0.len()];
        let mut worst = [0.0f64; 4];
        for k in 0..=30 {
            let x = x_end * k as f64 / 30.0;
            sol.eval(x, &mut y).unwrap();
            let st = framed.try_unpack(&y).unwrap();
            let fr = t.frame(x).unwrap();
            let om = cplx(&st.omega);
            let pp = cplx(&st.p);
            let g = cplx(st.g.as_ref().unwrap());
            let rel = |a: &CMat, b: &CMat| (a - b).norm() / b.norm().max(1.0);
            worst[0] = worst[0].max(rel(&fr.f, &om));
            worst[1] = worst[1].max(rel(&fr.b, &pp));
            worst[2] = worst[2].max(rel(&fr.phi, &g.transpose()));
            worst[3] = worst[3].max(rel(&fr.u_new, &(&jm * &fr.u * &jinv)));
        }
        println!(
            "d = {d}: |F − Ω| {:.1e}, |B − P| {:.1e}, |φ − gᵀ| {:.1e}, |Ũ − JUJ⁻¹| {:.1e}",
            worst[0], worst[1], worst[2], worst[3]
        );
        for w in worst {
            assert!(w < 1e-10, "d = {d}: {worst:?}");
        }
    }
}

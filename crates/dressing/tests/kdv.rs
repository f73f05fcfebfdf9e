//! The matrix KdV hierarchy of section 8: the recursion against (vt), the ETDRK4 solver
//! (order, exact flows), isospectrality and the conserved integrals of every flow, the
//! commutation of flows, the Darboux (Bäcklund) transformation, and (Nov).

use dressing::kdv::symbolic::{self, DiffPoly, Rational};
use dressing::kdv::{
    conserved, floquet_invariants, periodic_eigenvalues, FieldKind, Flow, Grid, KdvOptions,
    KdvSolver, PeriodicField,
};
use dressing::linalg::CMat;
use nalgebra::DMatrix;
use num_complex::Complex64;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

fn c(x: f64) -> Complex64 {
    Complex64::new(x, 0.0)
}

fn word(w: &[u8], k: i128) -> DiffPoly {
    DiffPoly::word(w.to_vec(), Rational::int(k))
}

#[test]
fn recursion_reproduces_vt() {
    // (vt): V_t0 = I, V_t1 = V_x, V_t2 = V_xxx − 6V_x², V_t3 = V_5x − 10{V_x, V_xxx} − 10V_xx²
    // + 40V_x³, as exact polynomials
    let t0 = DiffPoly::identity();
    let t1 = DiffPoly::letter(1);
    let t2 = DiffPoly::letter(3).plus(&word(&[1, 1], -6));
    let t3 = DiffPoly::letter(5)
        .plus(&word(&[1, 3], -10))
        .plus(&word(&[3, 1], -10))
        .plus(&word(&[2, 2], -10))
        .plus(&word(&[1, 1, 1], 40));
    for (k, want) in [t0, t1, t2, t3].iter().enumerate() {
        assert_eq!(&symbolic::flow(k).unwrap(), want, "t{k}");
    }
    // the unnormalised Q_k have leading coefficients (−1/4)^{k−1}
    let q = symbolic::sequence(3).unwrap();
    assert_eq!(q[3].coefficient(&[5]), Rational::new(1, 16).unwrap());
    assert_eq!(q[2].coefficient(&[3]), Rational::new(-1, 4).unwrap());
    // t4 exists (the recursion stays local) and starts with V_7
    let t4 = symbolic::flow(4).unwrap();
    assert_eq!(t4.coefficient(&[7]), Rational::ONE);
    assert!(t4.terms().all(|(w, _)| !w.contains(&0)));
}

#[test]
fn printed_recursion_operator_does_not_give_vt() {
    // R as printed (ad⁺_{V_x} in the third term, ad⁺ in the last) maps I to a polynomial
    // containing V itself: not −4V_x
    let r = symbolic::printed_recursion(&DiffPoly::identity()).unwrap();
    assert!(r.terms().any(|(w, _)| w.contains(&0)), "{r}");
    let fixed = symbolic::recursion(&DiffPoly::identity()).unwrap();
    assert_eq!(fixed, word(&[1], -4));
}

/// A random smooth real symmetric d×d potential (or V) with modes up to `m` on [0, 2π).
fn random_field(
    d: usize,
    n: usize,
    m: usize,
    kind: FieldKind,
    seed: u64,
    amp: f64,
) -> PeriodicField {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut coefs = Vec::new();
    for k in 0..=m {
        let mut a = DMatrix::<f64>::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
        let mut b = DMatrix::<f64>::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
        a = (&a + a.transpose()) * (0.5 * amp / (1.0 + k as f64).powi(2));
        b = (&b + b.transpose()) * (0.5 * amp / (1.0 + k as f64).powi(2));
        coefs.push((k as f64, a, b));
    }
    let grid = Grid::new(n, 2.0 * PI).unwrap();
    PeriodicField::from_fn(grid, d, kind, |x, out| {
        for i in 0..d {
            for j in 0..d {
                let mut s = 0.0;
                for (k, a, b) in &coefs {
                    s += a[(i, j)] * (k * x).cos() + b[(i, j)] * (k * x).sin();
                }
                out[(i, j)] = c(s);
            }
        }
    })
    .unwrap()
}

fn run_to(field: &PeriodicField, flow: &Flow, t: f64, opts: &KdvOptions) -> PeriodicField {
    let mut s = KdvSolver::new(field, flow).unwrap();
    let run = s.run(field, &[t], opts, &mut |_| {}).unwrap();
    assert!(run.stopped.is_none(), "{:?}", run.stopped);
    run.snapshots.last().unwrap().field.clone()
}

#[test]
fn t1_is_a_translation() {
    // V_t = V_x: U(x, t) = U(x + t); on the grid a shift by a whole number of points is exact
    let u = random_field(2, 64, 5, FieldKind::Potential, 1, 1.0);
    let h = 2.0 * PI / 64.0;
    let v = run_to(&u, &Flow::Hierarchy(1), 5.0 * h, &KdvOptions::default());
    let (a, b) = (u.samples(), v.samples());
    let err = (0..64)
        .map(|p| (&b[p] - &a[(p + 5) % 64]).norm())
        .fold(0.0, f64::max);
    // the exponential part is exact; rounding of the FFTs (64 points): 1e-13
    assert!(err < 1e-13, "{err}");
}

#[test]
fn commutator_flow_is_conjugation() {
    // V_t = [V, C]: V(t) = e^{−tC} V(0) e^{tC}
    let v = random_field(3, 32, 3, FieldKind::V, 2, 1.0);
    let cm = CMat::from_fn(3, 3, |i, j| {
        c(0.3 * (i as f64 - j as f64) + if i == j { 0.5 } else { 0.1 })
    });
    let (err, _) = conjugation_error(&v, &cm, 0.7);
    // step-doubling control at rtol 1e-11 over a few dozen steps
    assert!(err < 1e-9, "{err}");
}

/// The largest distance over the grid between the commutator flow's V(t) and the conjugation
/// e^{−tC} V(0) e^{tC} that solves it, and whether the run kept V real.
fn conjugation_error(v: &PeriodicField, cm: &CMat, t: f64) -> (f64, bool) {
    let w = run_to(v, &Flow::Commutator(cm.clone()), t, &KdvOptions::default());
    let e = (cm * c(t)).exp();
    let ei = (cm * c(-t)).exp();
    let err = v
        .samples()
        .iter()
        .zip(w.samples())
        .map(|(a, b)| (&ei * a * &e - b).norm())
        .fold(0.0, f64::max);
    (err, w.is_real())
}

#[test]
fn commutator_flow_with_a_complex_c_makes_a_real_v_complex() {
    // V real, C complex: V(t) = e^{−tC} V(0) e^{tC} is complex, and the run must not keep it
    // real
    let v = random_field(2, 32, 3, FieldKind::V, 5, 1.0);
    assert!(v.is_real());
    let cm = CMat::from_fn(2, 2, |i, j| match (i, j) {
        (0, 0) => Complex64::new(0.0, 0.5),
        (0, 1) => Complex64::new(0.2, 0.3),
        (1, 0) => Complex64::new(0.0, 0.0),
        _ => Complex64::new(0.1, -0.3),
    });
    let (err, real) = conjugation_error(&v, &cm, 0.7);
    assert!(!real);
    // as for a real C
    assert!(err < 1e-9, "{err}");
}

#[test]
fn the_real_solver_agrees_with_the_complex_one() {
    // a real field stepped in the paired layout (a + ib for neighbouring entries of a row),
    // against the same field marked complex (every entry its own block): 200 steps of t2 and
    // t3 agree to rounding
    for (d, k, h) in [(2usize, 2usize, 1e-3), (3, 3, 1e-5)] {
        let u = random_field(d, 64, 4, FieldKind::Potential, 40 + d as u64, 0.8);
        let z = PeriodicField::from_coefficients(
            u.grid().clone(),
            d,
            FieldKind::Potential,
            u.coefficients().to_vec(),
            false,
        )
        .unwrap();
        let flow = Flow::Hierarchy(k);
        let mut real = KdvSolver::new(&u, &flow).unwrap();
        let mut complex = KdvSolver::new(&z, &flow).unwrap();
        assert!(real.is_real() && !complex.is_real());
        let (mut a, mut b) = (u.coefficients().to_vec(), z.coefficients().to_vec());
        for _ in 0..200 {
            real.step(&mut a, h).unwrap();
            complex.step(&mut b, h).unwrap();
        }
        let scale = b.iter().map(|z| z.norm()).fold(0.0, f64::max);
        let err = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).norm())
            .fold(0.0, f64::max);
        // 200 steps, each a few ulps apart, growing at most linearly
        assert!(err <= 1e-13 * scale, "t{k} d={d}: {err:e} of {scale:e}");
        // and the real solver refuses to run a complex field
        let r = real.run(&z, &[h], &KdvOptions::default(), &mut |_| {});
        assert!(
            matches!(r, Err(dressing::kdv::KdvError::ComplexField)),
            "{r:?}"
        );
    }
}

#[test]
fn etdrk4_converges_with_order_four() {
    // the matrix KdV t2 on a smooth 2×2 potential, fixed steps h, h/2, h/4 against h/64
    let u = random_field(2, 64, 4, FieldKind::Potential, 3, 1.0);
    let t = 0.2;
    let at = |steps: usize| {
        let opts = KdvOptions {
            fixed_step: Some(t / steps as f64),
            ..Default::default()
        };
        run_to(&u, &Flow::Hierarchy(2), t, &opts)
    };
    let reference = at(4096);
    let errs: Vec<f64> = [64, 128, 256]
        .iter()
        .map(|&s| at(s).max_difference(&reference))
        .collect();
    let orders: Vec<f64> = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    // fourth order: ratios 2^4 = 16 between halvings (3.6 to 4.4 allows the pre-asymptotic
    // terms of the stiff modes)
    for p in &orders {
        assert!((3.6..4.6).contains(p), "orders {orders:?}, errors {errs:?}");
    }
}

/// Flow `field` to t = 1 and compare the spectral data at both ends.
fn check_isospectral(field: &PeriodicField, flow: &Flow, lambda_max: f64, t_end: f64) {
    let opts = KdvOptions {
        rtol: 1e-12,
        ..Default::default()
    };
    let mut s = KdvSolver::new(field, flow).unwrap();
    let run = s.run(field, &[t_end], &opts, &mut |_| {}).unwrap();
    assert!(run.stopped.is_none(), "{:?}", run.stopped);
    eprintln!(
        "{}: {} steps, {} rejected, tail {:e}",
        flow.name(),
        run.steps,
        run.rejected,
        run.snapshots.last().unwrap().field.tail()
    );
    let end = run.snapshots.last().unwrap().field.clone();
    let (p0, a0) = periodic_eigenvalues(field, lambda_max).unwrap();
    let (p1, a1) = periodic_eigenvalues(&end, lambda_max).unwrap();
    assert!(p0.len() >= 6 && a0.len() >= 6);
    let n = p0.len().min(p1.len()) - 1; // the last one may cross the cut
    let drift = p0[..n]
        .iter()
        .zip(&p1[..n])
        .chain(a0[..n.min(a0.len() - 1)].iter().zip(&a1))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    // isospectrality to 1e-10 (solver rtol 1e-11; the Hill eigenvalues converge to ~1e-13)
    assert!(drift < 1e-10, "{}: eigenvalue drift {drift:e}", flow.name());
    // the Floquet multipliers at fixed λ: the characteristic polynomial of M(λ)
    let lambdas = [p0[1] + 0.37, p0[3] - 0.21];
    let f0 = floquet_invariants(field, &lambdas).unwrap();
    let f1 = floquet_invariants(&end, &lambdas).unwrap();
    for (x, y) in f0.iter().zip(&f1) {
        // the k-th coefficient is a sum of k-fold products of entries of M: its rounding
        // error scales with ‖M‖^k, bounded here by (1 + |c_1|)^k (c_1 = −tr M)
        let m = 1.0 + x[0].norm();
        for (k, (a, b)) in x.iter().zip(y).enumerate() {
            // Magnus-6 monodromy converged to 1e-13 relative
            // and the flow's global error (local tolerance 1e-12 over up to a few thousand
            // steps, amplified by ‖∂M/∂U‖ ~ T‖M‖) stays below 1e-8 relative
            let tol = 1e-8 * m.powi(k as i32 + 1);
            assert!(
                (a - b).norm() < tol,
                "{}: c_{} {a} vs {b}",
                flow.name(),
                k + 1
            );
        }
    }
    // the trace integrals
    let (c0, c1) = (conserved(field), conserved(&end));
    for (a, b) in c0.iter().zip(&c1) {
        assert!(
            (a - b).norm() < 1e-9 * a.norm().max(1.0),
            "{}: {a} vs {b}",
            flow.name()
        );
    }
}

#[test]
fn local_flows_are_isospectral() {
    for (d, seed) in [(2usize, 11u64), (3, 12)] {
        let u = random_field(d, 128, 4, FieldKind::Potential, seed, 0.8);
        for k in 1..=2 {
            check_isospectral(&u, &Flow::Hierarchy(k), 30.0, 1.0);
        }
        // t3 is fifth order: its explicit part limits the step to ~1/κ_max³, so a coarser
        // grid (32 resolved modes) keeps the test short
        let u = random_field(d, 64, 3, FieldKind::Potential, seed, 0.5);
        check_isospectral(&u, &Flow::Hierarchy(3), 30.0, 0.25);
    }
}

/// A V whose [V, V_x] has zero mean (V = a(x)P + b(x)Q with [P, Q] = 0 is too special; take
/// V even in x: [V, V_x] is then odd and has zero mean).
fn even_v(d: usize, seed: u64) -> PeriodicField {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mats: Vec<DMatrix<f64>> = (0..4)
        .map(|k| {
            let a = DMatrix::<f64>::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
            (&a + a.transpose()) * (0.4 / (1.0 + k as f64).powi(2))
        })
        .collect();
    let grid = Grid::new(128, 2.0 * PI).unwrap();
    PeriodicField::from_fn(grid, d, FieldKind::V, |x, out| {
        for i in 0..d {
            for j in 0..d {
                out[(i, j)] = c(mats
                    .iter()
                    .enumerate()
                    .map(|(k, m)| m[(i, j)] * ((k + 1) as f64 * x).cos())
                    .sum());
            }
        }
    })
    .unwrap()
}

#[test]
fn commutator_flows_are_isospectral() {
    for (d, seed) in [(2usize, 21u64), (3, 22)] {
        let v = even_v(d, seed);
        // C antisymmetric: conjugation by a rotation keeps V real symmetric (Hill's method)
        let k = CMat::from_fn(d, d, |i, j| c(0.3 * (j as f64 - i as f64)));
        check_isospectral(&v, &Flow::Commutator(k), 30.0, 1.0);
    }
}

/// V = diag(V₁(x), v₂(x)) with a 2×2 block V₁ and a 1×1 block v₂ (random, real symmetric).
fn block_v(seed: u64) -> PeriodicField {
    let full = even_v(3, seed);
    let samples: Vec<CMat> = full
        .samples()
        .into_iter()
        .enumerate()
        .map(|(p, m)| {
            // (the samples of an FFT carry imaginary rounding: keep the real part)
            let mut m = m.map(|z| c(z.re));
            for k in 0..2 {
                m[(k, 2)] = c(0.0);
                m[(2, k)] = c(0.0);
            }
            // an odd part, so that the blocks are not even functions
            m[(0, 1)] += c(0.2 * (2.0 * PI * p as f64 / 128.0).sin());
            m[(1, 0)] = m[(0, 1)];
            m
        })
        .collect();
    PeriodicField::from_samples(full.grid().clone(), FieldKind::V, &samples).unwrap()
}

#[test]
fn nonlocal_flow_is_isospectral_where_it_stays_periodic() {
    // (for V outside the commutant of C the flow leaves the periodic functions, see the next
    // test). C = diag(c, c, c'): for V in the commutant of C (block diagonal) W commutes with C and
    // the flow moves the blocks with the speeds 2c and 2c'
    let v = block_v(23);
    let cm = CMat::from_fn(3, 3, |i, j| {
        c(if i != j {
            0.0
        } else if i < 2 {
            0.5
        } else {
            1.2
        })
    });
    check_isospectral(&v, &Flow::Nonlocal(cm.clone()), 30.0, 1.0);
    // the blocks are translated: V₁(x, t) = V₁(x + t), v₂(x, t) = v₂(x + 2.4t); at t = 2π/64
    // (two grid steps for V₁) the shift of V₁ is exact on the grid
    let t = 2.0 * PI / 64.0;
    let end = run_to(&v, &Flow::Nonlocal(cm), t, &KdvOptions::default());
    let (a, b) = (v.samples(), end.samples());
    let err = (0..128)
        .map(|p| {
            (0..2)
                .flat_map(|i| (0..2).map(move |j| (i, j)))
                .map(|(i, j)| (b[p][(i, j)] - a[(p + 2) % 128][(i, j)]).norm())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    // RK-type integration of a transport at rtol 1e-11 (no linear part: the flow is explicit)
    assert!(err < 1e-9, "{err:e}");
    // d = 2: the commutant of a non-scalar diagonal C is the diagonal matrices
    let v2 = {
        let full = even_v(2, 25);
        let samples: Vec<CMat> = full
            .samples()
            .into_iter()
            .enumerate()
            .map(|(p, m)| {
                let s = (2.0 * PI * p as f64 / 128.0).sin();
                CMat::from_fn(2, 2, |i, j| {
                    if i == j {
                        c(m[(i, j)].re + 0.1 * s)
                    } else {
                        c(0.0)
                    }
                })
            })
            .collect();
        PeriodicField::from_samples(full.grid().clone(), FieldKind::V, &samples).unwrap()
    };
    let c2 = CMat::from_fn(2, 2, |i, j| c(if i == j { 0.5 + i as f64 } else { 0.0 }));
    check_isospectral(&v2, &Flow::Nonlocal(c2), 30.0, 1.0);
}

#[test]
fn nonlocal_flow_leaving_the_periodic_class_is_stopped() {
    // a generic V and a non-scalar C: d⟨U⟩/dt = 2[⟨[V, V_x]⟩, C] ≠ 0 soon, and the run stops
    // with the snapshots computed so far
    use dressing::kdv::KdvError;
    let v = even_v(2, 24);
    let cm = CMat::from_fn(2, 2, |i, j| c(if i == j { 0.5 + i as f64 } else { 0.0 }));
    let mut s = KdvSolver::new(&v, &Flow::Nonlocal(cm)).unwrap();
    let run = s
        .run(&v, &[0.001, 1.0], &KdvOptions::default(), &mut |_| {})
        .unwrap();
    assert!(
        matches!(run.stopped, Some(KdvError::LeavesPeriodicClass { .. })),
        "{:?}",
        run.stopped
    );
    assert!(!run.snapshots.is_empty());
    // and on U alone the nonlocal flow is refused: it needs V
    let u = v.potential();
    assert!(matches!(
        KdvSolver::new(&u, &Flow::Nonlocal(CMat::identity(2, 2))),
        Err(KdvError::NeedsV)
    ));
}

/// `‖Φ_Y(s)Φ_X(s)y − Φ_X(s)Φ_Y(s)y‖` for two flows.
fn flow_commutator(y: &PeriodicField, x: &Flow, yf: &Flow, s: f64) -> f64 {
    let opts = KdvOptions {
        rtol: 1e-13,
        ..Default::default()
    };
    let xy = run_to(&run_to(y, x, s, &opts), yf, s, &opts);
    let yx = run_to(&run_to(y, yf, s, &opts), x, s, &opts);
    xy.max_difference(&yx)
}

#[test]
fn t2_and_t3_commute() {
    let u = random_field(2, 64, 3, FieldKind::Potential, 31, 0.5);
    let s = 0.02;
    let moved = run_to(&u, &Flow::Hierarchy(2), s, &KdvOptions::default()).max_difference(&u);
    let diff = flow_commutator(&u, &Flow::Hierarchy(2), &Flow::Hierarchy(3), s);
    // commuting flows: the difference is the integration error (rtol 1e-13 over a few
    // thousand steps), ten orders below the displacement s·‖X‖ (here ~1e-2)
    assert!(
        diff < 1e-10 && moved > 1e-3,
        "diff {diff:e}, moved {moved:e}"
    );
}

#[test]
fn commutator_flows_commute_iff_the_matrices_do() {
    let v = even_v(3, 41);
    let cm = CMat::from_fn(3, 3, |i, j| {
        c(0.2
            * (i as f64 + 1.0)
            * if i == j {
                2.0
            } else {
                (j as f64 - i as f64) * 0.3
            })
    });
    // K = C² − C + 2I commutes with C; K' does not
    let k = &cm * &cm - &cm + CMat::identity(3, 3) * c(2.0);
    let k2 = CMat::from_fn(3, 3, |i, j| c(if (i + j) % 2 == 0 { 0.4 } else { -0.7 }));
    assert!((&k * &cm - &cm * &k).norm() < 1e-14);
    let s = 0.1;
    let same = flow_commutator(&v, &Flow::Commutator(cm.clone()), &Flow::Commutator(k), s);
    // the flows commute exactly: only the integration error remains
    assert!(same < 1e-11, "{same:e}");
    let d1 = flow_commutator(
        &v,
        &Flow::Commutator(cm.clone()),
        &Flow::Commutator(k2.clone()),
        s,
    );
    let d2 = flow_commutator(&v, &Flow::Commutator(cm), &Flow::Commutator(k2), s / 2.0);
    // non-commuting: the difference is s²‖[[C, K'], V]‖ + O(s³): halving s divides it by ~4
    assert!(d1 > 1e-4, "{d1:e}");
    assert!((3.6..4.4).contains(&(d1 / d2)), "{d1:e} / {d2:e}");
}

#[test]
fn darboux_transformation_commutes_with_t2() {
    use dressing::darboux::DarbouxTransform;
    use std::sync::Arc;
    let u0 = random_field(2, 64, 3, FieldKind::Potential, 51, 0.6);
    let (p, _) = periodic_eigenvalues(&u0, 10.0).unwrap();
    let beta = p[0] - 1.0;
    let t = 0.05;
    let opts = KdvOptions {
        rtol: 1e-12,
        ..Default::default()
    };
    let transform = |u: &PeriodicField| -> PeriodicField {
        let dt = DarbouxTransform::below_spectrum(Arc::new(u.trig_potential()), beta).unwrap();
        let samples = dt.tabulate(u.grid().points()).unwrap();
        PeriodicField::from_samples(u.grid().clone(), FieldKind::Potential, &samples).unwrap()
    };
    // evolve, then transform
    let a = transform(&run_to(&u0, &Flow::Hierarchy(2), t, &opts));
    // transform, then evolve
    let ut = transform(&u0);
    assert!(
        ut.tail() < 1e-12,
        "the transformed potential is resolved: {:e}",
        ut.tail()
    );
    let b = run_to(&ut, &Flow::Hierarchy(2), t, &opts);
    let diff = a.max_difference(&b);
    let moved = a.max_difference(&ut);
    // the Darboux transformations integrate φ with DOP853 (rtol 1e-10 by default... the
    // transformation is accurate to ~1e-11 relative); the flows to 1e-12
    assert!(
        diff < 1e-9 && moved > 1e-3,
        "diff {diff:e}, moved {moved:e}"
    );
}

#[test]
fn novikov_commutator_vanishes_along_the_period_three_chain() {
    use dressing::kdv::novikov::NovikovResidual;
    use dressing::ode::{Control, Dop853, Dop853Options};
    use dressing::PeriodicChain;
    let mut rng = ChaCha8Rng::seed_from_u64(61);
    let d = 2;
    let rand_m = |rng: &mut ChaCha8Rng, s: f64| {
        CMat::from_fn(d, d, |_, _| {
            Complex64::new(rng.gen_range(-s..s), rng.gen_range(-s..s))
        })
    };
    for alpha in [0.0, 0.35] {
        let cm = CMat::identity(d, d) * c(1.5) + rand_m(&mut rng, 0.3);
        let chain = PeriodicChain::new(cm, c(alpha), 3).unwrap();
        let fs: Vec<CMat> = (0..3).map(|_| rand_m(&mut rng, 0.5)).collect();
        let bs: Vec<CMat> = (0..3).map(|_| rand_m(&mut rng, 0.5)).collect();
        let y0 = chain.pack(&fs, &bs);
        let mut states = vec![y0.clone()];
        let mut sys = chain.clone();
        let mut ode = Dop853::new(Dop853Options::default());
        ode.solve(&mut sys, 0.0, &y0, 0.6, &mut [], |step| {
            states.push(step.y_new().to_vec());
            Control::Continue
        })
        .unwrap();
        for y in states.iter().step_by(3) {
            let (f, b) = chain.try_unpack(y).unwrap();
            let r = NovikovResidual::new(&chain, &f, &b).unwrap();
            // exact Taylor coefficients and compositions: rounding only (terms up to ~10²)
            assert!(r.relative() < 1e-13, "α = {alpha}: {:e}", r.relative());
            // the identity is not empty: AL − LA = 2αA itself is of the size of A
            let bracket: f64 = r
                .coefficients
                .iter()
                .zip(&r.a)
                .map(|(k, a)| (k + a * c(2.0 * alpha)).norm())
                .fold(0.0, f64::max);
            if alpha != 0.0 {
                assert!(bracket > 0.1 * r.a.iter().map(|a| a.norm()).fold(0.0, f64::max));
            }
            // on the test function f = e^{κ(x − x₀)}v: f^{(k)}(x₀) = κ^k v
            let v = nalgebra::DVector::from_vec(vec![c(1.0), c(-0.5)]);
            let kappa: f64 = 0.7;
            let derivs: Vec<_> = (0..8).map(|k| &v * c(kappa.powi(k))).collect();
            // (the test function's derivatives are of size ≤ 1)
            assert!(r.apply(&derivs).norm() < 1e-12 * r.scale);
        }
    }
}

#[test]
fn novikov_for_period_one_agrees_with_lemma_one() {
    // N = 1: the coefficients of AL − LA − 2αA against lax::NovikovCommutator ([L, A] from
    // the chain's first and second derivatives, an independent computation)
    use dressing::kdv::novikov::NovikovResidual;
    use dressing::lax::NovikovCommutator;
    use dressing::{Chain, ChainState, PeriodicChain};
    let d = 3;
    let cm = CMat::from_fn(d, d, |i, j| {
        c(if i == j {
            1.0 + i as f64
        } else {
            0.1 * (i + 2 * j) as f64
        })
    });
    let f = CMat::from_fn(d, d, |i, j| {
        Complex64::new(0.3 * i as f64 - 0.2 * j as f64, 0.1)
    });
    let b = CMat::from_fn(d, d, |i, j| c(0.5 * ((i * j) as f64).sin() + 0.2));
    let alpha = 0.25;
    let pc = PeriodicChain::new(cm.clone(), c(alpha), 1).unwrap();
    let ours =
        NovikovResidual::new(&pc, std::slice::from_ref(&f), std::slice::from_ref(&b)).unwrap();
    let mut chain = Chain::new(cm, c(alpha)).unwrap();
    let lemma = NovikovCommutator::new(&mut chain, &ChainState { f, b });
    // [L, A] = K₁D + K₀ = −(AL − LA) = −(K + 2αA)
    let k0 = -(&ours.coefficients[0] + &ours.a[0] * c(2.0 * alpha));
    let k1 = -(&ours.coefficients[1] + &ours.a[1] * c(2.0 * alpha));
    assert!(
        (&k0 - &lemma.k0).norm() < 1e-13 * lemma.scale,
        "{}",
        (&k0 - &lemma.k0).norm()
    );
    assert!((&k1 - &lemma.k1).norm() < 1e-13 * lemma.scale);
    assert!(ours.relative() < 1e-14);
}

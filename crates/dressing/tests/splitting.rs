//! Tests of the structure-preserving integrators of `dressing::splitting`: the Lie–Poisson
//! splitting of the top (Bog2) and the isospectral method for the chain (fbtop). Each tolerance
//! is justified next to its assert; the measured values are printed
//! (`cargo test --release -p dressing --test splitting -- --nocapture`).

use dressing::chain::{Chain, ChainState};
use dressing::lax::top_invariants;
use dressing::linalg::CMat;
use dressing::ode::{Control, Dop853, Dop853Options, OdeSystem};
use dressing::special::dn;
use dressing::splitting::{
    ChainIsospectral, IsospectralOrder, SplittingError, SplittingOrder, TopSplitting,
};
use dressing::top::{RMat, Top, TopState};
use num_complex::Complex64;
use rand::{Rng, SeedableRng};

type Rng64 = rand_chacha::ChaCha8Rng;

fn j3() -> Vec<f64> {
    vec![1.0, 2.0, 3.0]
}

/// The first parameter set of the paper's 3-D figure (examples/top-3d.toml).
fn state3() -> TopState {
    TopState {
        omega: RMat::from_row_slice(3, 3, &[0., 0., 1., 0., 0., 1., -1., -1., 0.]),
        p: RMat::from_row_slice(3, 3, &[8., 1., 2., 1., 0., 1., 2., 1., -8.]),
        g: None,
    }
}

fn random_top(rng: &mut Rng64, d: usize) -> (Vec<f64>, TopState) {
    let j: Vec<f64> = (0..d)
        .map(|k| 1.0 + k as f64 + rng.gen_range(0.0..0.5))
        .collect();
    let a = RMat::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
    let p = RMat::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
    let s = TopState {
        omega: &a - a.transpose(),
        p: (&p + p.transpose()) * 2.0,
        g: None,
    };
    (j, s)
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn reference(sys: &mut impl OdeSystem, y0: &[f64], t: f64) -> Vec<f64> {
    let mut dop = Dop853::new(Dop853Options {
        rtol: 1e-14,
        atol: 1e-14,
        ..Dop853Options::default()
    });
    dop.solve(sys, 0.0, y0, t, &mut [], |_| Control::Continue)
        .unwrap()
        .y
}

fn run(sp: &mut TopSplitting, y0: &[f64], h: f64, n: usize) -> Vec<f64> {
    sp.integrate_every(y0, 0.0, h, n, n.max(1), |_, _, _| Control::Continue)
        .unwrap()
}

/// The pieces of the splitting add up to (Bog2) as coded in `Top::rhs`, with the right signs:
/// for a symmetric method `(Ψ(h)y − Ψ(−h)y)/(2h) = f(y) + O(h²)`, so the defect must be small
/// and fall by 4 when h halves. Any sign error in a rotation or the kick would leave an O(1)
/// defect.
#[test]
fn pieces_add_up_to_the_top_right_hand_side() {
    let mut rng = Rng64::seed_from_u64(11);
    for d in 2..=5 {
        let (j, s) = random_top(&mut rng, d);
        let mut top = Top::new(j.clone(), true).unwrap();
        let y = top.pack(&s);
        let mut f = vec![0.0; y.len()];
        top.rhs(0.0, &y, &mut f);
        let fnorm = f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let mut sp = TopSplitting::new(j, SplittingOrder::Two, true).unwrap();
        let defect = |sp: &mut TopSplitting, h: f64| {
            let yp = run(sp, &y, h, 1);
            let ym = run(sp, &y, -h, 1);
            let fd: Vec<f64> = yp
                .iter()
                .zip(&ym)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect();
            max_diff(&fd, &f) / fnorm
        };
        let (e1, e2) = (defect(&mut sp, 1e-3), defect(&mut sp, 5e-4));
        println!("d = {d}: defect {e1:.2e} at h = 1e-3, ratio {:.3}", e1 / e2);
        // O(h²) with a constant of order ‖f'‖² ~ 10–100: below 1e-4 at h = 1e-3
        assert!(e1 < 1e-4, "d = {d}: defect {e1}");
        assert!((e1 / e2 - 4.0).abs() < 0.1, "d = {d}: ratio {}", e1 / e2);
    }
}

/// Observed order of each composition by step halving on the 3-D top with frame (T = 1),
/// against DOP853 at rtol = atol = 1e-14 (error ~1e-15, far below the errors used). The
/// step counts keep the errors between ~1e-5 and ~1e-12, in the asymptotic range and above
/// the reference's error; the band [p − 0.1, p + 0.3] allows for the next error term at the
/// coarser step (observed within 0.02 of p except order 8 at its coarsest pair).
#[test]
fn observed_order_of_each_composition() {
    let mut top = Top::new(j3(), true).unwrap();
    let y0 = top.pack(&state3());
    let t = 1.0;
    let yr = reference(&mut top, &y0, t);
    for (o, ns) in [
        (SplittingOrder::Two, [100usize, 200, 400]),
        (SplittingOrder::Four, [25, 50, 100]),
        (SplittingOrder::Six, [12, 24, 48]),
        (SplittingOrder::Eight, [6, 12, 24]),
    ] {
        let mut sp = TopSplitting::new(j3(), o, true).unwrap();
        let errs: Vec<f64> = ns
            .iter()
            .map(|&n| max_diff(&run(&mut sp, &y0, t / n as f64, n), &yr))
            .collect();
        for k in 0..2 {
            let p = (errs[k] / errs[k + 1]).log2();
            println!(
                "{}: n = {} → {}: errors {:.2e} → {:.2e}, observed order {p:.3}",
                o.name(),
                ns[k],
                ns[k + 1],
                errs[k],
                errs[k + 1]
            );
            let q = o.order() as f64;
            assert!(p > q - 0.1 && p < q + 0.3, "{o:?}: observed order {p}");
        }
        assert!(
            errs[2] > 1e-13,
            "{o:?}: finest error {} too close to round-off",
            errs[2]
        );
    }
}

/// Any dimension: agreement with DOP853 on random tops of d = 2, 4, 5 (with frame) to the
/// expected order (two levels, band [p − 0.2, p + 0.5] as the random states are less tame).
#[test]
fn agrees_with_dop853_in_any_dimension() {
    let mut rng = Rng64::seed_from_u64(5);
    for d in [2usize, 4, 5] {
        let (j, s) = random_top(&mut rng, d);
        let mut top = Top::new(j.clone(), true).unwrap();
        let y0 = top.pack(&s);
        let t = 0.5;
        let yr = reference(&mut top, &y0, t);
        for (o, n) in [
            (SplittingOrder::Two, 100usize),
            (SplittingOrder::Four, 10),
            (SplittingOrder::Six, 4),
        ] {
            let mut sp = TopSplitting::new(j.clone(), o, true).unwrap();
            let e1 = max_diff(&run(&mut sp, &y0, t / n as f64, n), &yr);
            let e2 = max_diff(&run(&mut sp, &y0, t / (2 * n) as f64, 2 * n), &yr);
            let p = (e1 / e2).log2();
            println!(
                "d = {d}, {}: errors {e1:.2e} → {e2:.2e}, order {p:.3}",
                o.name()
            );
            let q = o.order() as f64;
            assert!(p > q - 0.2 && p < q + 0.5, "d = {d}, {o:?}: order {p}");
            // the steps are chosen for errors between 1e-4 and 1e-12 (order range, not size)
            assert!(e2 < 1e-4, "d = {d}, {o:?}: error {e2}");
        }
    }
}

/// Spec P is kept exactly up to round-off: over 1e5 Strang steps (h = 0.01, T = 1000) the
/// Casimirs tr P^k change by ≤ 1e-13 relative (measured: ~5e-14; each of the ~5e5 plane
/// rotations adds ~ε·θ with θ ~ 0.01, compensated summation keeping the random walk small).
/// H is not conserved exactly but its error stays bounded (no drift): the second half of the
/// run must not exceed the first half's envelope by more than 20%.
#[test]
fn strang_keeps_the_casimirs_over_1e5_steps() {
    let top = Top::new(j3(), false).unwrap();
    let y0 = top.pack(&state3());
    let inv0 = top_invariants(&top, &top.try_unpack(&y0).unwrap(), false);
    let mut sp = TopSplitting::new(j3(), SplittingOrder::Two, false).unwrap();
    let n = 100_000;
    let (mut cas, mut h1, mut h2) = (0.0f64, 0.0f64, 0.0f64);
    sp.integrate_every(&y0, 0.0, 0.01, n, 100, |k, _, y| {
        let inv = top_invariants(&top, &top.try_unpack(y).unwrap(), false);
        for (a, b) in inv0.iter().zip(&inv) {
            let r = a.rel_change(b.value);
            if a.name == "H" {
                if k <= n / 2 {
                    h1 = h1.max(r);
                } else {
                    h2 = h2.max(r);
                }
            } else {
                cas = cas.max(r);
            }
        }
        Control::Continue
    })
    .unwrap();
    println!(
        "1e5 Strang steps: Casimirs {cas:.2e}, H envelope {h1:.2e} (1st half), {h2:.2e} (2nd)"
    );
    assert!(cas <= 1e-13, "Casimirs drift {cas}");
    assert!(h2 <= 1.2 * h1, "H drifts: {h1} then {h2}");
}

/// The body frame stays orthogonal: every sub-step multiplies g by an exact plane rotation
/// (up to ε·θ with compensated summation). Bound 1e-14 after 1e5 Strang steps and 1e4 order-8
/// steps (measured ~1e-15), also for d = 4.
#[test]
fn frame_stays_orthogonal() {
    let top = Top::new(j3(), true).unwrap();
    let y0 = top.pack(&state3());
    for (o, n) in [
        (SplittingOrder::Two, 100_000usize),
        (SplittingOrder::Eight, 10_000),
    ] {
        let mut sp = TopSplitting::new(j3(), o, true).unwrap();
        let y = run(&mut sp, &y0, 0.01, n);
        let def = Top::frame_defect(top.try_unpack(&y).unwrap().g.as_ref().unwrap());
        println!("{}: ‖gᵀg − I‖ = {def:.2e} after {n} steps", o.name());
        assert!(def < 1e-14, "{o:?}: defect {def}");
    }
    let mut rng = Rng64::seed_from_u64(3);
    let (j, s) = random_top(&mut rng, 4);
    let top4 = Top::new(j.clone(), true).unwrap();
    let mut sp = TopSplitting::new(j, SplittingOrder::Four, true).unwrap();
    let y = run(&mut sp, &top4.pack(&s), 0.01, 10_000);
    let def = Top::frame_defect(top4.try_unpack(&y).unwrap().g.as_ref().unwrap());
    println!("d = 4, order 4: ‖gᵀg − I‖ = {def:.2e} after 1e4 steps");
    assert!(def < 1e-14);
}

/// The body frame is the one of (Lagran) and (phiB): g' = gΩ, so P is carried by the body,
/// gPgᵀ = P(0) (g(0) = I), and the angular momentum in space, gMgᵀ, changes only by the
/// torque, (gMgᵀ)' = −g[P, J]gᵀ. For d = 3, 4, 5 along DOP853 (rtol 1e-13 over x ∈ [0, 5]:
/// bound 1e-10 relative to ‖P‖, a hundred times the integrator's error) and the order-8
/// splitting (h = 0.01: each step rotates g and P by the same exact plane rotations, so gPgᵀ
/// moves by rounding only; bound 1e-13). The torque integral is Simpson's rule on 2000
/// intervals of the dense DOP853 output (error ~1e-12 here; bound 1e-9). With the slip
/// g' = Ωg of the proof of Theorem 2, ‖gPgᵀ − P(0)‖ reaches 0.3 for d ≥ 3 (docs/errata.md),
/// which the first bound catches.
#[test]
fn the_body_frame_carries_p_and_the_torque_turns_the_momentum() {
    use dressing::ode::DenseSolution;
    let mut rng = Rng64::seed_from_u64(21);
    for d in [3usize, 4, 5] {
        let (j, mut s) = random_top(&mut rng, d);
        s.g = Some(RMat::identity(d, d));
        let mut top = Top::new(j.clone(), true).unwrap();
        let y0 = top.pack(&s);
        let p0 = s.p.clone();
        let pn = p0.norm();
        let x_end = 5.0;
        let mut dop = Dop853::new(Dop853Options {
            rtol: 1e-13,
            atol: 1e-14,
            ..Dop853Options::default()
        });
        let mut sol = DenseSolution::new();
        dop.solve(&mut top, 0.0, &y0, x_end, &mut [], |st| {
            sol.push(st);
            Control::Continue
        })
        .unwrap();
        let space_p = |y: &[f64]| {
            let st = top.try_unpack(y).unwrap();
            let g = st.g.unwrap();
            &g * &st.p * g.transpose()
        };
        let momentum = |y: &[f64]| {
            let st = top.try_unpack(y).unwrap();
            let g = st.g.clone().unwrap();
            &g * top.momentum(&st.omega) * g.transpose()
        };
        let jm = RMat::from_diagonal(&nalgebra::DVector::from_vec(j.clone()));
        let n = 2000;
        let mut y = vec![0.0; y0.len()];
        let mut worst = 0.0f64;
        let mut torque = RMat::zeros(d, d);
        for k in 0..=n {
            let x = x_end * k as f64 / n as f64;
            sol.eval(x, &mut y).unwrap();
            worst = worst.max((space_p(&y) - &p0).norm() / pn);
            let st = top.try_unpack(&y).unwrap();
            let g = st.g.as_ref().unwrap();
            let tq = g * (&st.p * &jm - &jm * &st.p) * g.transpose();
            let w = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            torque += tq * (w * x_end / (3.0 * n as f64));
        }
        sol.eval(x_end, &mut y).unwrap();
        let dm = momentum(&y) - momentum(&y0) + &torque;
        let mscale = momentum(&y0).norm().max(torque.norm());
        println!(
            "d = {d}: DOP853 ‖gPgᵀ − P(0)‖/‖P‖ ≤ {worst:.2e}, torque balance {:.2e}",
            dm.norm() / mscale
        );
        assert!(worst < 1e-10, "d = {d}: {worst:e}");
        assert!(
            dm.norm() < 1e-9 * mscale,
            "d = {d}: {:e}",
            dm.norm() / mscale
        );
        let mut sp = TopSplitting::new(j.clone(), SplittingOrder::Eight, true).unwrap();
        let mut worst8 = 0.0f64;
        sp.integrate_every(&y0, 0.0, 0.01, 2000, 10, |_, _, y| {
            worst8 = worst8.max((space_p(y) - &p0).norm() / pn);
            Control::Continue
        })
        .unwrap();
        println!("d = {d}: split8 ‖gPgᵀ − P(0)‖/‖P‖ ≤ {worst8:.2e} over x ∈ [0, 20]");
        assert!(worst8 < 1e-13, "d = {d}: {worst8:e}");
    }
}

/// The methods are symmetric: n steps forward and n steps back with −h return to the start up
/// to round-off (1e-12 after 2·1000 order-6 steps; measured ~1e-14).
#[test]
fn steps_are_time_reversible() {
    let top = Top::new(j3(), true).unwrap();
    let y0 = top.pack(&state3());
    for o in SplittingOrder::ALL {
        let mut sp = TopSplitting::new(j3(), o, true).unwrap();
        let y1 = run(&mut sp, &y0, 0.01, 1000);
        let y2 = sp
            .integrate_every(&y1, 10.0, -0.01, 1000, 1000, |_, _, _| Control::Continue)
            .unwrap();
        let e = max_diff(&y2, &y0);
        println!("{}: forward-backward {e:.1e}", o.name());
        assert!(e < 1e-12, "{o:?}: {e}");
    }
}

/// The observer sees every step (or every `every`-th and the last) with x = x0 + n h, the
/// packed coordinates of `Top::pack`, and can stop the run.
#[test]
fn observer_contract() {
    let top = Top::new(j3(), false).unwrap();
    let y0 = top.pack(&state3());
    let mut sp = TopSplitting::new(j3(), SplittingOrder::Four, false).unwrap();
    let mut seen = Vec::new();
    let y = sp
        .integrate_every(&y0, 1.0, 0.1, 10, 3, |n, x, y| {
            assert_eq!(y.len(), top.packed_len());
            seen.push((n, x));
            Control::Continue
        })
        .unwrap();
    let ns: Vec<usize> = seen.iter().map(|s| s.0).collect();
    assert_eq!(ns, vec![3, 6, 9, 10]);
    assert!((seen[3].1 - 2.0).abs() < 1e-15);
    // merged (every = 3) and unmerged (every = 1) runs are the same method
    let y1 = sp
        .integrate(&y0, 1.0, 0.1, 10, |_, _, _| Control::Continue)
        .unwrap();
    assert!(max_diff(&y, &y1) < 1e-14);
    let mut count = 0;
    let ys = sp
        .integrate(&y0, 0.0, 0.1, 10, |n, _, _| {
            count += 1;
            if n == 4 {
                Control::Stop
            } else {
                Control::Continue
            }
        })
        .unwrap();
    assert_eq!(count, 4);
    let y4 = run(&mut sp, &y0, 0.1, 4);
    assert!(max_diff(&ys, &y4) < 1e-15);
    // zero steps: the initial state back
    let y = run(&mut sp, &y0, 0.1, 0);
    assert_eq!(y, y0);
}

fn chain_3x3() -> (CMat, ChainState) {
    let c = |re: f64, im: f64| Complex64::new(re, im);
    let cm = CMat::from_row_slice(
        3,
        3,
        &[
            c(1., 0.),
            c(0.2, 0.),
            c(0., 0.),
            c(0., 0.),
            c(1.5, 0.3),
            c(0.1, 0.),
            c(0.1, 0.),
            c(0., 0.),
            c(2., 0.),
        ],
    );
    let f = CMat::from_row_slice(
        3,
        3,
        &[
            c(0.1, 0.),
            c(0., 0.05),
            c(-0.1, 0.),
            c(0.2, 0.),
            c(-0.1, 0.),
            c(0.05, 0.),
            c(0.1, -0.1),
            c(0., 0.),
            c(0.1, 0.),
        ],
    );
    let b = CMat::from_row_slice(
        3,
        3,
        &[
            c(0.3, 0.),
            c(0.1, 0.),
            c(0., 0.),
            c(0.1, 0.),
            c(-0.2, 0.),
            c(0., 0.1),
            c(0., 0.),
            c(0.2, 0.),
            c(0.1, 0.),
        ],
    );
    (cm, ChainState { f, b })
}

fn trace_powers(b: &CMat) -> Vec<Complex64> {
    let d = b.nrows();
    let mut p = CMat::identity(d, d);
    (0..d)
        .map(|_| {
            p = &p * b;
            p.trace()
        })
        .collect()
}

/// B_{n+1} = e^{−u} B_n e^{u} is similar to B_n up to one rounding per step: tr B^k is kept to
/// ≤ 1e-13 relative to ‖B₀‖^k over 1000 steps (T = 10) (measured ~1e-15), for α = 0 and also for α ≠ 0
/// (B' = [B, F] is isospectral for any α). DOP853 at rtol 1e-10 over the same span changes
/// them by ~1e-10, for contrast (printed, not asserted).
#[test]
fn isospectral_chain_keeps_spec_b() {
    let (c, s0) = chain_3x3();
    let y0 = s0.pack();
    let t0 = trace_powers(&s0.b);
    let nb = s0.b.norm();
    let spec_err = |y: &[f64]| {
        let t = trace_powers(&ChainState::try_unpack(3, y).unwrap().b);
        t0.iter()
            .zip(&t)
            .enumerate()
            .map(|(k, (a, b))| (a - b).norm() / nb.powi(k as i32 + 1))
            .fold(0.0, f64::max)
    };
    for alpha in [Complex64::new(0.0, 0.0), Complex64::new(0.05, -0.02)] {
        for o in [IsospectralOrder::Four, IsospectralOrder::Eight] {
            let mut m = ChainIsospectral::new(c.clone(), alpha, o).unwrap();
            let mut worst = 0.0f64;
            m.integrate_every(&y0, 0.0, 0.01, 1000, 10, |_, _, y| {
                worst = worst.max(spec_err(y));
                Control::Continue
            })
            .unwrap();
            println!(
                "α = {alpha}, RKMK order {}: spec B error {worst:.1e}",
                o.order()
            );
            assert!(worst < 1e-13, "α = {alpha}, {o:?}: {worst}");
        }
        let mut ch = Chain::new(c.clone(), alpha).unwrap();
        let mut dop = Dop853::new(Dop853Options {
            rtol: 1e-10,
            atol: 1e-12,
            ..Dop853Options::default()
        });
        let y = dop
            .solve(&mut ch, 0.0, &y0, 10.0, &mut [], |_| Control::Continue)
            .unwrap()
            .y;
        println!(
            "α = {alpha}, DOP853 rtol 1e-10: spec B error {:.1e}",
            spec_err(&y)
        );
    }
}

/// The isospectral method has the order of its Runge–Kutta engine: step halving against
/// DOP853 at rtol 1e-14 on the complex 3×3 chain with F scaled by 3 and B by 9 (faster, so
/// that the order-8 errors stay well above the reference's ~1e-15; T = 3), band
/// [p − 0.2, p + 0.5].
#[test]
fn isospectral_chain_order() {
    let (c, s) = chain_3x3();
    let s0 = ChainState {
        f: &s.f * Complex64::new(3.0, 0.0),
        b: &s.b * Complex64::new(9.0, 0.0),
    };
    let y0 = s0.pack();
    let t = 3.0;
    let mut ch = Chain::new(c.clone(), Complex64::new(0.0, 0.0)).unwrap();
    let yr = reference(&mut ch, &y0, t);
    for (o, n) in [
        (IsospectralOrder::Four, 40usize),
        (IsospectralOrder::Eight, 16),
    ] {
        let mut m = ChainIsospectral::new(c.clone(), Complex64::new(0.0, 0.0), o).unwrap();
        let mut err = |n: usize| {
            let y = m
                .integrate_every(&y0, 0.0, t / n as f64, n, n, |_, _, _| Control::Continue)
                .unwrap();
            max_diff(&y, &yr)
        };
        let (e1, e2) = (err(n), err(2 * n));
        let p = (e1 / e2).log2();
        println!(
            "RKMK order {}: errors {e1:.2e} → {e2:.2e}, observed {p:.3}",
            o.order()
        );
        let q = o.order() as f64;
        assert!(p > q - 0.2 && p < q + 0.5, "{o:?}: {p}");
    }
}

/// Example 1 (2dtop): the angular velocity follows (omega) ω(t) = A dn(At − t₀, k),
/// A² = |β|R + H₀, k² = 2|β|R/(|β|R + H₀), here with v₀ = 0 and βu₀ < 0 so that ω₀ = A is the
/// maximum and t₀ = 0. Rotation: examples/top-2d.toml (k² < 1). Libration: ω₀ = 1 (k² > 1, the
/// formula through dn(z | m) = cn(√m z | 1/m), erratum E5). Over ten periods at
/// h = 0.005 the order-8 splitting matches to 1e-10 relative to A (measured ~1e-12), Strang to
/// 1e-3 (its error ~ (hA)² ~ 1e-4 times a phase growth).
#[test]
fn two_d_top_follows_the_dn_solution() {
    let j = vec![1.0, 0.5];
    let beta = (j[0] - j[1]) / (j[0] + j[1]);
    for (w0, case) in [(5.055250296034367, "rotation"), (1.0, "libration")] {
        let (u0, v0) = (-10.0f64, 0.0f64);
        let r = (u0 * u0 + v0 * v0).sqrt();
        let h0 = w0 * w0 + beta * u0;
        let a2 = beta.abs() * r + h0;
        let a = a2.sqrt();
        let m = 2.0 * beta.abs() * r / a2;
        let s = TopState {
            omega: RMat::from_row_slice(2, 2, &[0.0, w0, -w0, 0.0]),
            p: RMat::from_row_slice(2, 2, &[u0, v0, v0, -u0]),
            g: None,
        };
        let top = Top::new(j.clone(), false).unwrap();
        let y0 = top.pack(&s);
        // ten periods: rotation 2K(m)/A, libration 4T(m)/A with T the quarter period for m > 1
        let period = if m < 1.0 {
            2.0 * dressing::special::quarter_period(m) / a
        } else {
            4.0 * dressing::special::quarter_period(m) / a
        };
        let h = 0.005;
        let n = (10.0 * period / h).ceil() as usize;
        for (o, tol) in [(SplittingOrder::Two, 1e-3), (SplittingOrder::Eight, 1e-10)] {
            let mut sp = TopSplitting::new(j.clone(), o, false).unwrap();
            let mut worst = 0.0f64;
            sp.integrate(&y0, 0.0, h, n, |_, x, y| {
                let exact = a * dn(a * x, m);
                worst = worst.max((y[0] - exact).abs() / a);
                Control::Continue
            })
            .unwrap();
            println!(
                "{case} (k² = {m:.3}, A = {a:.3}), {}: max |ω − A dn(At, k)|/A = {worst:.1e} over {n} steps",
                o.name()
            );
            assert!(worst < tol, "{case}, {o:?}: {worst}");
        }
    }
}

/// Bad input gives typed errors, never a panic.
#[test]
fn bad_input_is_refused() {
    assert!(matches!(
        TopSplitting::new(vec![], SplittingOrder::Two, false),
        Err(SplittingError::Top(_))
    ));
    assert!(matches!(
        TopSplitting::new(vec![1.0, -1.0], SplittingOrder::Two, false),
        Err(SplittingError::Top(_))
    ));
    assert!(matches!(
        TopSplitting::new(vec![1.0, f64::NAN], SplittingOrder::Two, false),
        Err(SplittingError::Top(_))
    ));
    assert!(matches!(
        SplittingOrder::from_order(3),
        Err(SplittingError::UnknownOrder { order: 3, .. })
    ));
    assert_eq!(SplittingOrder::from_order(6).unwrap(), SplittingOrder::Six);
    let mut sp = TopSplitting::new(j3(), SplittingOrder::Two, false).unwrap();
    let top = Top::new(j3(), false).unwrap();
    let y0 = top.pack(&state3());
    let ok = |_: usize, _: f64, _: &[f64]| Control::Continue;
    assert!(matches!(
        sp.integrate(&y0[..5], 0.0, 0.1, 1, ok),
        Err(SplittingError::Length {
            expected: 9,
            found: 5
        })
    ));
    let mut bad = y0.clone();
    bad[2] = f64::INFINITY;
    assert!(matches!(
        sp.integrate(&bad, 0.0, 0.1, 1, ok),
        Err(SplittingError::NonFinite(_))
    ));
    assert!(matches!(
        sp.integrate(&y0, f64::NAN, 0.1, 1, ok),
        Err(SplittingError::NonFinite(_))
    ));
    for h in [0.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            sp.integrate(&y0, 0.0, h, 1, ok),
            Err(SplittingError::BadStep(_))
        ));
    }
    assert!(matches!(
        sp.integrate_every(&y0, 0.0, 0.1, 1, 0, ok),
        Err(SplittingError::ZeroEvery)
    ));
    // an absurd step on huge data overflows: reported, not a panic
    let mut huge = y0.clone();
    huge[0] = 1e300;
    let r = sp.integrate(&huge, 0.0, 1e10, 3, ok);
    assert!(matches!(r, Err(SplittingError::Diverged { .. })), "{r:?}");
    // the chain: (nondeg) violated, wrong length, bad order
    let c = CMat::from_row_slice(
        2,
        2,
        &[
            Complex64::new(1.0, 0.0),
            Complex64::new(0.0, 0.0),
            Complex64::new(0.0, 0.0),
            Complex64::new(-1.0, 0.0),
        ],
    );
    assert!(matches!(
        ChainIsospectral::new(c, Complex64::new(0.0, 0.0), IsospectralOrder::Four),
        Err(SplittingError::Chain(_))
    ));
    let (c, s0) = chain_3x3();
    let mut m = ChainIsospectral::new(c, Complex64::new(0.0, 0.0), IsospectralOrder::Four).unwrap();
    assert!(matches!(
        m.integrate(&s0.pack()[..10], 0.0, 0.1, 1, ok),
        Err(SplittingError::Length {
            expected: 36,
            found: 10
        })
    ));
    assert!(matches!(
        m.integrate(&s0.pack(), 0.0, 0.0, 1, ok),
        Err(SplittingError::BadStep(_))
    ));
    assert!(IsospectralOrder::from_order(6).is_err());
    // error messages are informative
    let msg = SplittingError::Length {
        expected: 9,
        found: 5,
    }
    .to_string();
    assert!(msg.contains('9') && msg.contains('5'));
}

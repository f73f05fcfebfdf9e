//! Theorem 3 both ways: the normal forms of an arbitrary 2×2 C (the chain is covariant under
//! them), the round trip chain → Painlevé IV / XXXIV → chain against DOP853 on (fbtop), the
//! elliptic solutions for α = 0 by Weierstrass's formula, and the scalar case.

use dressing::chain::{Chain, ChainState};
use dressing::linalg::CMat;
use dressing::ode::OdeSystem;
use dressing::painleve::{
    scalar_solution, traceless, CaseA, CaseB, NormalCase, NormalForm, P34Flow, PivFlow,
};
use dressing::special::QuarticFlow;
use num_complex::Complex64;
use rand::{Rng, SeedableRng};

mod random;
use random::{c, dense_run, random_cmat, Rng64};

fn end<S: OdeSystem>(sys: &mut S, y0: &[f64], x1: f64) -> Vec<f64> {
    let dense = dense_run(sys, y0, x1);
    let mut y = vec![0.0; y0.len()];
    dense.eval(x1, &mut y).unwrap();
    y
}

fn chain_end(c: &CMat, alpha: Complex64, s0: &ChainState, x1: f64) -> ChainState {
    let mut ch = Chain::new(c.clone(), alpha).unwrap();
    ChainState::try_unpack(2, &end(&mut ch, &s0.pack(), x1)).unwrap()
}

fn rel(a: &ChainState, b: &ChainState) -> f64 {
    ((&a.f - &b.f).norm() + (&a.b - &b.b).norm()) / (1.0 + b.f.norm() + b.b.norm())
}

fn m2(r: [[f64; 2]; 2]) -> CMat {
    CMat::from_fn(2, 2, |i, j| c(r[i][j], 0.0))
}

/// Random C with distinct eigenvalues, random Jordan blocks and scalar C: the normal form is
/// diag(1 ± γ), [[1, 1], [0, 1]] or cI to rounding, and a DOP853 solution of the original
/// chain, mapped, is the solution of the normal chain from the mapped data (α = 0 and 0.7).
#[test]
fn normal_forms_of_random_c() {
    let mut rng = Rng64::seed_from_u64(71);
    let id = CMat::identity(2, 2);
    for trial in 0..9 {
        let t = CMat::identity(2, 2) + random_cmat(&mut rng, 2, 0.4);
        let t_inv = t.clone().try_inverse().unwrap();
        let cc = c(rng.gen_range(0.8..1.6), rng.gen_range(-0.3..0.3));
        let inner = match trial % 3 {
            0 => {
                let mut m = id.clone() * cc;
                m[(1, 1)] = c(rng.gen_range(0.3..0.7), 0.1);
                m
            }
            1 => {
                let mut m = id.clone() * cc;
                m[(0, 1)] = c(1.0, 0.0);
                m
            }
            _ => id.clone() * cc,
        };
        let cm = &t * inner * &t_inv;
        let nf = NormalForm::of(&cm).unwrap();
        let cn = nf.c_normal(&cm);
        let want = match nf.case {
            NormalCase::Diagonal { gamma } => {
                assert_eq!(trial % 3, 0);
                let mut m = id.clone();
                m[(0, 0)] += gamma;
                m[(1, 1)] -= gamma;
                m
            }
            NormalCase::Jordan => {
                assert_eq!(trial % 3, 1);
                let mut m = id.clone();
                m[(0, 1)] = c(1.0, 0.0);
                m
            }
            NormalCase::Scalar { c: s } => {
                assert_eq!(trial % 3, 2);
                &id * s
            }
        };
        // a similarity with cond(T) ≲ 5 in double precision
        assert!(
            (&cn - &want).norm() < 1e-13,
            "trial {trial}: {cn} vs {want}"
        );
        for alpha in [c(0.0, 0.0), c(0.7, 0.0)] {
            let s0 = ChainState {
                f: random_cmat(&mut rng, 2, 0.3),
                b: random_cmat(&mut rng, 2, 0.3),
            };
            let tr_b = s0.b[(0, 0)] + s0.b[(1, 1)];
            let direct = chain_end(&cm, alpha, &s0, 1.0);
            let normal = chain_end(&cn, alpha, &nf.apply(&s0).unwrap(), 1.0);
            // two runs at rtol 1e-13 (~1e-12 each) through a similarity of condition ≲ 5
            let err = rel(&nf.undo(&normal, tr_b).unwrap(), &direct);
            assert!(err < 1e-10, "trial {trial}, α = {alpha}: {err:e}");
        }
    }
    // a singular C and c₁ + c₂ = 0 are refused
    assert!(NormalForm::of(&m2([[1.0, 2.0], [2.0, 4.0]])).is_err());
    assert!(NormalForm::of(&m2([[1.0, 0.0], [0.0, -1.0]])).is_err());
}

/// Chain → P-IV → chain (case (a), γ = 0.5, α = 1): the P-IV point of the initial state,
/// rebuilt, is the state (traceless B) to rounding; P-IV with the quadrature for f₂
/// integrated over x ∈ [0, 1] and rebuilt agrees with DOP853 on (fbtop).
#[test]
fn case_a_round_trip_through_painleve_iv() {
    for (gamma, alpha, f, b) in [
        (
            0.5,
            1.0,
            [[0.3, 0.8], [0.5, -0.2]],
            [[0.1, 0.4], [-0.3, -0.1]],
        ),
        (
            -0.3,
            0.6,
            [[0.2, -0.5], [0.4, 0.1]],
            [[0.3, 0.2], [0.6, 0.5]],
        ),
    ] {
        let case = CaseA::new(c(gamma, 0.0), c(alpha, 0.0)).unwrap();
        let s0 = ChainState { f: m2(f), b: m2(b) };
        let (mut flow, y0) = PivFlow::new(case, &s0).unwrap();
        assert!(
            rel(
                &flow.chain_state(0.0, &y0).unwrap(),
                &traceless(&s0).unwrap()
            ) < 1e-14
        );
        let y1 = end(&mut flow, &y0, 1.0);
        let rebuilt = flow.chain_state(1.0, &y1).unwrap();
        let direct = traceless(&chain_end(&case.c_matrix(), case.alpha(), &s0, 1.0)).unwrap();
        // two runs at rtol 1e-13 and the map (divisions by g₂, h, f₂ of size ~0.1..1)
        let err = rel(&rebuilt, &direct);
        assert!(err < 1e-10, "γ = {gamma}: {err:e}");
    }
}

/// Chain → P-XXXIV → chain (case (b)): the same, with g, b₁, b₂, f₂ rational in b₃, b₃', X.
#[test]
fn case_b_round_trip_through_painleve_xxxiv() {
    for (alpha, f, b) in [
        (1.0, [[0.4, 0.6], [0.7, 0.1]], [[0.2, 0.5], [0.9, -0.2]]),
        (0.5, [[-0.3, 0.2], [0.5, 0.4]], [[0.1, -0.4], [0.6, 0.3]]),
    ] {
        let case = CaseB::new(c(alpha, 0.0)).unwrap();
        let s0 = ChainState { f: m2(f), b: m2(b) };
        let (mut flow, y0) = P34Flow::new(case, &s0).unwrap();
        assert!(
            rel(
                &flow.chain_state(0.0, &y0).unwrap(),
                &traceless(&s0).unwrap()
            ) < 1e-13
        );
        let y1 = end(&mut flow, &y0, 1.0);
        let rebuilt = flow.chain_state(1.0, &y1).unwrap();
        let direct = traceless(&chain_end(&case.c_matrix(), case.alpha(), &s0, 1.0)).unwrap();
        let err = rel(&rebuilt, &direct);
        assert!(err < 1e-10, "α = {alpha}: {err:e}");
    }
}

/// α = 0: g₂ of case (a) and b₃ of case (b) are elliptic functions, Weierstrass's solution of
/// (g₂')² = P(g₂) (quartic) and (b₃')² = P(b₃) (cubic) with P from the integrals, against
/// DOP853 on (fbtop) (real data, so P is real) up to near a pole.
#[test]
fn alpha_zero_solutions_are_elliptic() {
    let s0 = ChainState {
        f: m2([[0.3, 0.8], [0.5, -0.2]]),
        b: m2([[0.1, 0.4], [-0.3, -0.1]]),
    };
    let case = CaseA::new(c(0.5, 0.0), c(0.0, 0.0)).unwrap();
    let p = case.quadrature_poly(&s0).unwrap();
    let (g0, dg0) = case.g2_and_derivative(&s0).unwrap();
    let flow =
        QuarticFlow::new([p[0].re, p[1].re, p[2].re, p[3].re, p[4].re], g0.re, dg0.re).unwrap();
    let mut ch = case.chain().unwrap();
    // this solution has a real pole near x = 2.24
    let dense = dense_run(&mut ch, &s0.pack(), 1.85);
    let mut y = vec![0.0; 16];
    let mut worst: f64 = 0.0;
    for k in 1..=18 {
        let x = 0.1 * k as f64;
        dense.eval(x, &mut y).unwrap();
        let (g2, _) = case
            .g2_and_derivative(&ChainState::try_unpack(2, &y).unwrap())
            .unwrap();
        worst = worst.max((flow.eval(x) - g2.re).abs() / (1.0 + g2.norm()));
    }
    // DOP853 at rtol 1e-13 short of the pole: ~1e-12; measured 1.5e-13
    assert!(worst < 1e-10, "case (a): {worst:e}");
    let s0 = ChainState {
        f: m2([[0.4, 0.6], [0.7, 0.1]]),
        b: m2([[0.2, 0.5], [0.9, -0.2]]),
    };
    let case = CaseB::new(c(0.0, 0.0)).unwrap();
    let p = case.quadrature_poly(&s0).unwrap();
    let (b0, db0) = case.b3_and_derivative(&s0).unwrap();
    let flow = QuarticFlow::new([p[0].re, p[1].re, p[2].re, p[3].re, 0.0], b0.re, db0.re).unwrap();
    let mut ch = case.chain().unwrap();
    // a real pole near x = 1.99
    let dense = dense_run(&mut ch, &s0.pack(), 1.65);
    let mut worst: f64 = 0.0;
    for k in 1..=16 {
        let x = 0.1 * k as f64;
        dense.eval(x, &mut y).unwrap();
        let (b3, _) = case
            .b3_and_derivative(&ChainState::try_unpack(2, &y).unwrap())
            .unwrap();
        worst = worst.max((flow.eval(x) - b3.re).abs() / (1.0 + b3.norm()));
    }
    assert!(worst < 1e-10, "case (b): {worst:e}");
}

/// C = cI: F = F₀ + αxI and B = e^{−F₀x}B₀e^{F₀x} against DOP853.
#[test]
fn the_scalar_case_in_closed_form() {
    let mut rng = Rng64::seed_from_u64(72);
    let s0 = ChainState {
        f: random_cmat(&mut rng, 2, 0.5),
        b: random_cmat(&mut rng, 2, 0.5),
    };
    let alpha = c(0.8, 0.0);
    let cm = CMat::identity(2, 2) * c(1.3, 0.2);
    let direct = chain_end(&cm, alpha, &s0, 1.0);
    let err = rel(&scalar_solution(&s0, alpha, 1.0).unwrap(), &direct);
    assert!(err < 1e-11, "{err:e}");
}

/// States that are not 2×2 are refused by the normal-form maps and the scalar solution.
#[test]
fn non_2x2_states_are_refused() {
    let bad = ChainState {
        f: CMat::zeros(3, 3),
        b: CMat::zeros(3, 3),
    };
    let nf = NormalForm::of(&m2([[1.3, 0.0], [0.0, 0.5]])).unwrap();
    assert!(nf.apply(&bad).is_err());
    assert!(nf.undo(&bad, c(0.0, 0.0)).is_err());
    assert!(traceless(&bad).is_err());
    assert!(scalar_solution(&bad, c(0.5, 0.0), 1.0).is_err());
}

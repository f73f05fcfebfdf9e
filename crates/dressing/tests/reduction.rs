//! The reductions (symf), (symherm), (redtop) of the chain (fbtop) and the second-order form
//! (vxx), (FB), (symv), in dimensions 2 to 5, along DOP853 solutions: the integrator knows
//! nothing of the symmetry, so keeping it is a property of the equations.

use dressing::chain::{Chain, ChainState};
use dressing::lax::chain_potential;
use dressing::linalg::CMat;
use dressing::ode::{Control, Dop853, Dop853Options, OdeSystem};
use dressing::reduction::{Reduction, ReductionError, VChain};
use rand::{Rng, SeedableRng};

mod random;
use random::{c, random_c, random_cmat, Rng64};

fn integrate<S: OdeSystem>(sys: &mut S, y0: &[f64], x_end: f64) -> Vec<f64> {
    Dop853::new(Dop853Options {
        rtol: 1e-13,
        atol: 1e-15,
        ..Dop853Options::default()
    })
    .solve(sys, 0.0, y0, x_end, &mut [], |_| Control::Continue)
    .expect("no blow-up on [0, 1]")
    .y
}

/// A random orthogonal (`complex = false`) or unitary matrix: the Q of a QR factorisation.
fn random_unitary(rng: &mut Rng64, d: usize, complex: bool) -> CMat {
    let a = CMat::from_fn(d, d, |_, _| {
        c(
            rng.gen_range(-1.0..1.0),
            if complex {
                rng.gen_range(-1.0..1.0)
            } else {
                0.0
            },
        )
    });
    a.qr().q()
}

/// A chain with an orthogonal/unitary C inside (nondeg) (drawn again until it is).
fn unitary_chain(rng: &mut Rng64, d: usize, complex: bool, alpha: f64) -> Chain {
    loop {
        if let Ok(ch) = Chain::new(random_unitary(rng, d, complex), c(alpha, 0.0)) {
            // keep well inside (nondeg): |c_i + c_j| ≥ 0.2
            let e = ch.c_eigenvalues();
            if e.iter().all(|a| e.iter().all(|b| (a + b).norm() >= 0.2)) {
                return ch;
            }
        }
    }
}

fn end_state(ch: &mut Chain, s0: &ChainState) -> ChainState {
    // (Chain::dim, the matrix size, not the packed size of `OdeSystem for &mut Chain`)
    let d = Chain::dim(ch);
    ChainState::try_unpack(d, &integrate(ch, &s0.pack(), 1.0)).unwrap()
}

/// A state with B = 0 and F = A + Aᵀ (or A + A* when `hermitian`) for a random A of entries of
/// size `scale`.
fn symmetric_state(rng: &mut Rng64, d: usize, scale: f64, hermitian: bool) -> ChainState {
    let a = random_cmat(rng, d, scale);
    let f = if hermitian {
        &a + a.adjoint()
    } else {
        &a + a.transpose()
    };
    ChainState {
        f,
        b: CMat::zeros(d, d),
    }
}

/// (symf) and (symherm): B = 0 and F = Fᵀ (F = F*) are kept, for α = 0 and a real α ≠ 0, and
/// the potential is symmetric (Hermitian); a C that is not orthogonal (unitary) loses it.
#[test]
fn symmetric_and_hermitian_reductions_are_kept() {
    let mut rng = Rng64::seed_from_u64(31);
    for (red, complex) in [(Reduction::Symmetric, false), (Reduction::Hermitian, true)] {
        for d in 2..=5 {
            for alpha in [0.0, 0.4] {
                let mut ch = unitary_chain(&mut rng, d, complex, alpha);
                red.check_parameters(ch.c(), ch.alpha()).unwrap();
                // small enough that the Riccati-like growth F' ~ F² has no pole on [0, 1]
                let s0 = symmetric_state(&mut rng, d, 0.6 / d as f64, complex);
                red.check_state(&s0).unwrap();
                let s1 = end_state(&mut ch, &s0);
                // DOP853 at rtol 1e-13 over x ∈ [0, 1]: the defect grows from rounding only
                // (the reduction is invariant), a few 1e-15 per step over ≲ 50 steps
                let (defect, what) = red.state_defect(&s1);
                assert!(
                    defect < 1e-12,
                    "{red:?} d = {d} α = {alpha}: {what} = {defect:e}"
                );
                let df = ch.derivative(&s1).f;
                let u = chain_potential(&s1.f, &df, &s1.b);
                let pd = red.potential_defect(&u).unwrap();
                assert!(pd < 1e-12, "{red:?} d = {d}: U defect {pd:e}");
                // the state moved: the check is not of a constant
                assert!((&s1.f - &s0.f).norm() > 1e-2);
            }
        }
        // the same data with a C that is not orthogonal (unitary): the symmetry is lost
        let d = 3;
        let mut ch = Chain::new(random_c(&mut rng, d), c(0.0, 0.0)).unwrap();
        assert!(red.check_parameters(ch.c(), ch.alpha()).is_err());
        let s0 = symmetric_state(&mut rng, d, 0.5, complex);
        let (defect, _) = red.state_defect(&end_state(&mut ch, &s0));
        assert!(defect > 1e-4, "{red:?}: {defect:e}");
    }
}

/// (redtop) for complex data: F = −Fᵀ, B = Bᵀ with a complex symmetric C and α = 0.
#[test]
fn the_top_reduction_for_complex_data() {
    let mut rng = Rng64::seed_from_u64(32);
    for d in 2..=5 {
        let r = random_c(&mut rng, d);
        let cm = (&r + r.transpose()) * c(0.5, 0.0);
        let mut ch = Chain::new(cm, c(0.0, 0.0)).unwrap();
        Reduction::Top.check_parameters(ch.c(), ch.alpha()).unwrap();
        let a = random_cmat(&mut rng, d, 0.5);
        let b = random_cmat(&mut rng, d, 0.5);
        let s0 = ChainState {
            f: &a - a.transpose(),
            b: &b + b.transpose(),
        };
        let (defect, what) = Reduction::Top.state_defect(&end_state(&mut ch, &s0));
        assert!(defect < 1e-12, "d = {d}: {what} = {defect:e}");
    }
    // α ≠ 0 is refused, and so is a C that is not symmetric
    let cm = CMat::identity(2, 2) * c(1.5, 0.0);
    assert!(Reduction::Top.check_parameters(&cm, c(0.1, 0.0)).is_err());
    let mut n = cm.clone();
    n[(0, 1)] = c(0.3, 0.0);
    let e = Reduction::Top
        .check_parameters(&n, c(0.0, 0.0))
        .unwrap_err();
    assert!(e.to_string().contains("C − Cᵀ"), "{e}");
}

#[test]
fn parameters_outside_a_reduction_are_refused_with_the_reason() {
    let mut rng = Rng64::seed_from_u64(33);
    let q = random_unitary(&mut rng, 3, false);
    // (symf) needs a real α
    let e = Reduction::Symmetric
        .check_parameters(&q, c(0.0, 0.2))
        .unwrap_err();
    assert!(e.to_string().contains("Im α"), "{e}");
    // (symherm) needs CC* = I
    let e = Reduction::Hermitian
        .check_parameters(&(&q * c(2.0, 0.0)), c(0.0, 0.0))
        .unwrap_err();
    assert!(
        matches!(
            e,
            ReductionError::Parameters {
                what: "CC* − I",
                ..
            }
        ),
        "{e}"
    );
    // a state with B ≠ 0
    let s = ChainState {
        f: CMat::zeros(3, 3),
        b: CMat::identity(3, 3),
    };
    let e = Reduction::Symmetric.check_state(&s).unwrap_err();
    assert!(matches!(e, ReductionError::State { what: "B", .. }), "{e}");
}

/// (vxx) → (FB): the image of a solution of (vxx) is the solution of (fbtop) with α = 0 from
/// the image of its initial data (two independent integrations), and U = 2V' is its
/// potential (ufb).
#[test]
fn fb_maps_solutions_of_vxx_to_solutions_of_the_chain() {
    let mut rng = Rng64::seed_from_u64(34);
    for d in 2..=4 {
        let cm = random_c(&mut rng, d);
        let mut vc = VChain::new(cm.clone()).unwrap();
        let (v0, dv0) = (random_cmat(&mut rng, d, 0.4), random_cmat(&mut rng, d, 0.4));
        let y1 = integrate(&mut vc, &VChain::pack(&v0, &dv0), 1.0);
        let (v1, dv1) = vc.try_unpack(&y1).unwrap();
        let mut ch = Chain::new(cm, c(0.0, 0.0)).unwrap();
        let s0 = vc.chain_state(&v0, &dv0);
        let s1 = end_state(&mut ch, &s0);
        let image = vc.chain_state(&v1, &dv1);
        let scale = 1.0 + s1.f.norm() + s1.b.norm();
        // two DOP853 runs at rtol 1e-13: global errors ~1e-12 each, times the map's
        // condition (products of C, C⁻¹ of norm ≲ 2)
        let err = ((&image.f - &s1.f).norm() + (&image.b - &s1.b).norm()) / scale;
        assert!(err < 1e-10, "d = {d}: {err:e}");
        // U = 2V' is the potential F² − F' + B of the image
        let df = ch.derivative(&image).f;
        let u = chain_potential(&image.f, &df, &image.b);
        assert!(
            (&u - vc.potential(&dv1)).norm() < 1e-12 * (1.0 + u.norm()),
            "d = {d}"
        );
        // the derivative of the image is the chain's right-hand side at the image (exact:
        // F' = CV'C⁻¹ − V' against the Sylvester solve)
        let dfv = ch.c() * &dv1 * ch.c_inverse() - &dv1;
        assert!((&dfv - &df).norm() < 1e-12 * (1.0 + df.norm()), "d = {d}");
    }
}

/// (symv): V = Vᵀ with C = Cᵀ is kept by (vxx), and U = 2V' is symmetric; C = −Cᵀ is
/// refused.
#[test]
fn the_symmetric_reduction_of_vxx_and_the_degenerate_case() {
    let mut rng = Rng64::seed_from_u64(35);
    for d in 2..=5 {
        let r = random_c(&mut rng, d);
        let cm = (&r + r.transpose()) * c(0.5, 0.0);
        let mut vc = VChain::new(cm).unwrap();
        let (a, b) = (random_cmat(&mut rng, d, 0.4), random_cmat(&mut rng, d, 0.4));
        let (v0, dv0) = (&a + a.transpose(), &b + b.transpose());
        let y1 = integrate(&mut vc, &VChain::pack(&v0, &dv0), 1.0);
        let (v1, dv1) = vc.try_unpack(&y1).unwrap();
        let scale = 1.0 + v1.norm() + dv1.norm();
        let defect = ((&v1 - v1.transpose()).norm() + (&dv1 - dv1.transpose()).norm()) / scale;
        assert!(defect < 1e-12, "d = {d}: {defect:e}");
        assert!((&v1 - &v0).norm() > 1e-2);
        let u = vc.potential(&dv1);
        assert!((&u - u.transpose()).norm() < 1e-12 * u.norm());
    }
    let mut skew = CMat::zeros(2, 2);
    skew[(0, 1)] = c(1.0, 0.0);
    skew[(1, 0)] = c(-1.0, 0.0);
    let e = VChain::new(skew).unwrap_err();
    assert!(matches!(e, ReductionError::SkewC));
    assert!(e.to_string().contains("C = −Cᵀ"));
}

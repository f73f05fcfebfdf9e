//! The Baker–Akhiezer functions of the chain and the top against the Schrödinger equation,
//! the roots μ of the curve, the bands of largest multiplicity against Example 1's closed
//! form, and the rank of the integrals of the top.

use dressing::chain::{Chain, ChainState};
use dressing::eigenfunction::{kernel_vector, BakerAkhiezer, ChainSchrodinger};
use dressing::exact::example1::BandFormula;
use dressing::lax::{invariant_rank, LaxMatrix};
use dressing::linalg::CMat;
use dressing::spectral::algebraic::AlgebraicSpectrum;
use dressing::top::TopState;
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};

mod random;
use random::{c, random_c, random_cmat, random_top, Rng64};

fn end<S: dressing::ode::OdeSystem>(sys: &mut S, y0: &[f64], x1: f64) -> Vec<f64> {
    let dense = random::dense_run(sys, y0, x1);
    let mut y = vec![0.0; y0.len()];
    dense.eval(x1, &mut y).unwrap();
    y
}

/// Generic complex chains with α = 0, d = 2..4, and complex (λ, μ) on the curve: the roots μ
/// make 𝓛(μ) + λ singular, and ψ' = (μC − F)ψ from its kernel agrees with ψ'' = (U − λ)ψ
/// (two DOP853 runs at rtol 1e-13 over [0, 1]: ~1e-12 each), while (𝓛 + λ)ψ stays zero.
#[test]
fn baker_akhiezer_functions_solve_the_schrodinger_equation() {
    let mut rng = Rng64::seed_from_u64(51);
    for d in 2..=4 {
        let cm = random_c(&mut rng, d);
        let s = ChainState {
            f: random_cmat(&mut rng, d, 0.3),
            b: random_cmat(&mut rng, d, 0.3),
        };
        let lax = LaxMatrix::new(&cm, &s.f, &s.b);
        let lambda = c(rng.gen_range(-2.0..2.0), rng.gen_range(-1.0..1.0));
        let mus = lax.mu_roots(lambda).unwrap();
        assert_eq!(mus.len(), 2 * d);
        for &mu in &mus {
            let (psi0, sing) = kernel_vector(&lax, lambda, mu);
            // a root of the companion eigenproblem: singular to ~1e-15
            assert!(sing < 1e-12, "d = {d}: σ_min/σ_max = {sing:e}");
            let dpsi0 = (&cm * mu - &s.f) * &psi0;
            let mut ba = BakerAkhiezer::new(Chain::new(cm.clone(), c(0.0, 0.0)).unwrap(), mu);
            let y1 = end(&mut ba, &BakerAkhiezer::pack(&s, &psi0), 1.0);
            let (s1, psi1) = ba.try_unpack(&y1).unwrap();
            let mut sch =
                ChainSchrodinger::new(Chain::new(cm.clone(), c(0.0, 0.0)).unwrap(), lambda);
            let z1 = end(&mut sch, &ChainSchrodinger::pack(&s, &psi0, &dpsi0), 1.0);
            let (_, phi1, _) = sch.try_unpack(&z1).unwrap();
            let err = (&psi1 - &phi1).norm() / psi1.norm();
            assert!(err < 1e-9, "d = {d}, μ = {mu}: {err:e}");
            let lax1 = LaxMatrix::new(&cm, &s1.f, &s1.b);
            let mut m = lax1.eval(mu);
            for i in 0..d {
                m[(i, i)] += lambda;
            }
            let kernel = (&m * &psi1).norm() / (m.norm() * psi1.norm());
            assert!(kernel < 1e-10, "d = {d}: (𝓛 + λ)ψ = {kernel:e}");
        }
    }
}

/// A ψ that is not a kernel vector does not solve Lψ = λψ: the check can fail.
#[test]
fn a_wrong_initial_vector_is_not_an_eigenfunction() {
    let mut rng = Rng64::seed_from_u64(52);
    let d = 3;
    let cm = random_c(&mut rng, d);
    let s = ChainState {
        f: random_cmat(&mut rng, d, 0.3),
        b: random_cmat(&mut rng, d, 0.3),
    };
    let lax = LaxMatrix::new(&cm, &s.f, &s.b);
    let lambda = c(0.7, 0.2);
    let mu = lax.mu_roots(lambda).unwrap()[0];
    let (k, _) = kernel_vector(&lax, lambda, mu);
    let psi0 = &k + random_cmat(&mut rng, d, 0.3).column(0);
    let dpsi0 = (&cm * mu - &s.f) * &psi0;
    let mut ba = BakerAkhiezer::new(Chain::new(cm.clone(), c(0.0, 0.0)).unwrap(), mu);
    let y1 = end(&mut ba, &BakerAkhiezer::pack(&s, &psi0), 1.0);
    let (_, psi1) = ba.try_unpack(&y1).unwrap();
    let mut sch = ChainSchrodinger::new(Chain::new(cm, c(0.0, 0.0)).unwrap(), lambda);
    let z1 = end(&mut sch, &ChainSchrodinger::pack(&s, &psi0, &dpsi0), 1.0);
    let (_, phi1, _) = sch.try_unpack(&z1).unwrap();
    assert!((&psi1 - &phi1).norm() / psi1.norm() > 1e-3);
}

/// Example 1: the bands of multiplicity 2d = 4 from the algebraic route are those of the
/// closed form (BandFormula), in both cases A (h = 10) and B (h = 100).
#[test]
fn maximal_bands_of_the_2d_top_match_the_closed_form() {
    for h in [10.0, 100.0] {
        let (delta, r) = (0.5, 10.0);
        let sol = dressing::exact::example1::Top2d::from_spectral(1.0, delta, r, h).unwrap();
        let top = sol.top().unwrap();
        let alg = AlgebraicSpectrum::from_top(&top, &sol.top_state(0.0)).unwrap();
        let want: Vec<_> = BandFormula::new(delta, r, h)
            .unwrap()
            .bands()
            .into_iter()
            .filter(|b| b.multiplicity == 4)
            .collect();
        let got = alg.maximal_bands();
        assert_eq!(got.len(), want.len(), "h = {h}: {got:?} vs {want:?}");
        for (g, w) in got.iter().zip(&want) {
            // edges to ~1e-12 relative to the λ-scale R
            assert!((g.lo - w.lo).abs() < 1e-9 * r, "h = {h}: {g:?} vs {w:?}");
            assert!(
                (g.hi == w.hi) || (g.hi - w.hi).abs() < 1e-9 * r,
                "h = {h}: {g:?} vs {w:?}"
            );
        }
    }
}

/// The integrals of random tops have rank d + (d² − d)/2 (tori of dimension (d² − d)/2),
/// with a gap of many orders in the singular values; at Ω = 0 with P diagonal (an
/// equilibrium) the rank drops.
#[test]
fn the_integrals_of_the_top_have_full_rank() {
    let mut rng = Rng64::seed_from_u64(53);
    for d in [2usize, 3, 4] {
        let (top, s) = random_top(&mut rng, d);
        let (rank, sv) = invariant_rank(&top, &s);
        let want = d + (d * d - d) / 2;
        assert_eq!(rank, want, "d = {d}: singular values {sv:?}");
        if sv.len() > rank {
            assert!(sv[rank] < 1e-8 * sv[rank - 1], "d = {d}: no gap {sv:?}");
        }
        let eq = TopState {
            omega: DMatrix::zeros(d, d),
            p: DMatrix::from_diagonal(&nalgebra::DVector::from_fn(d, |i, _| i as f64 + 1.0)),
            g: None,
        };
        let (rank_eq, _) = invariant_rank(&top, &eq);
        if d > 1 {
            assert!(rank_eq < want, "d = {d}: equilibrium rank {rank_eq}");
        }
    }
}

/// The state readers of the eigenfunction, lattice, φ and (vxx) systems refuse a state of the
/// wrong length with a typed error instead of panicking.
#[test]
fn states_of_the_wrong_length_are_errors() {
    use dressing::chain::{ChainError, PeriodicChain};
    use dressing::lagrangian::PhiChain;
    use dressing::lattice::LatticeEigen;
    use dressing::reduction::VChain;
    let cm = CMat::identity(2, 2) * c(1.5, 0.0);
    let ch = || Chain::new(cm.clone(), c(0.0, 0.0)).unwrap();
    let short = vec![0.0; 5];
    let is_len = |e: ChainError| matches!(e, ChainError::PackedLength { got: 5, .. });
    assert!(is_len(
        BakerAkhiezer::new(ch(), c(1.0, 0.0))
            .try_unpack(&short)
            .unwrap_err()
    ));
    assert!(is_len(
        ChainSchrodinger::new(ch(), c(1.0, 0.0))
            .try_unpack(&short)
            .unwrap_err()
    ));
    assert!(is_len(
        PhiChain::new(ch())
            .try_phi_and_derivative(&short)
            .unwrap_err()
    ));
    assert!(is_len(
        VChain::new(cm.clone())
            .unwrap()
            .try_unpack(&short)
            .unwrap_err()
    ));
    let pc = PeriodicChain::new(cm.clone(), c(0.0, 0.0), 3).unwrap();
    assert!(is_len(
        LatticeEigen::new(pc, c(0.0, 0.0))
            .try_point(&short)
            .unwrap_err()
    ));
}

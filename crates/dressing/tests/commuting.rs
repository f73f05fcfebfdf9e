//! The block Lax pair (UFf1), the commutativity (dub1) and the Novikov equation (Nov2) /
//! Lemma 1, against independent computations: finite differences of numerical solutions of
//! (fbtop), the operators applied to test functions, and the determinant identity between
//! (dub1) and the spectral curve (specC) on random matrices.

use dressing::chain::{Chain, ChainState};
use dressing::lax::{chain_potential, BlockLax, CVec, LaxMatrix, NovikovCommutator};
use dressing::linalg::CMat;
use dressing::ode::{Control, Dop853, Dop853Options};
use dressing::top::{RMat, Top, TopState};
use num_complex::Complex64;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};

mod random;
use random::{c, random_c, random_cmat, Rng64};

/// Step of the finite differences and the number of samples on each side.
const H: f64 = 1.0 / 64.0;
const SIDE: usize = 8;

/// The states at x0 + kH, k = −SIDE..=SIDE, from one DOP853 run at rtol 1e-13 (dense
/// output), for the stencils below.
fn samples(chain: &mut Chain, s0: &ChainState, x0: f64) -> Vec<ChainState> {
    let d = chain.dim();
    let xs: Vec<f64> = (0..=2 * SIDE)
        .map(|k| x0 + (k as f64 - SIDE as f64) * H)
        .collect();
    let mut out = vec![None; xs.len()];
    let mut ode = Dop853::new(Dop853Options {
        rtol: 1e-13,
        atol: 1e-15,
        ..Dop853Options::default()
    });
    let mut buf = vec![0.0; s0.pack().len()];
    let mut next = 0;
    // start exactly at the first sample: integrate from 0 to x0 − SIDE·H first
    let y_start = if xs[0] > 0.0 {
        ode.solve(&mut *chain, 0.0, &s0.pack(), xs[0], &mut [], |_| {
            Control::Continue
        })
        .unwrap()
        .y
    } else {
        s0.pack()
    };
    out[0] = Some(ChainState::try_unpack(d, &y_start).unwrap());
    next += 1;
    ode.solve(
        &mut *chain,
        xs[0],
        &y_start,
        xs[xs.len() - 1],
        &mut [],
        |st| {
            while next < xs.len() && xs[next] <= st.x_new() {
                st.eval(xs[next], &mut buf);
                out[next] = Some(ChainState::try_unpack(d, &buf).unwrap());
                next += 1;
            }
            Control::Continue
        },
    )
    .unwrap();
    out.into_iter()
        .map(|s| s.expect("every sample reached"))
        .collect()
}

/// Eighth-order central first and second derivatives at the middle of 9 values.
fn d1<T>(v: &[T]) -> T
where
    T: Clone + std::ops::Mul<Complex64, Output = T> + std::ops::Add<Output = T>,
{
    let w = [
        1.0 / 280.0,
        -4.0 / 105.0,
        1.0 / 5.0,
        -4.0 / 5.0,
        0.0,
        4.0 / 5.0,
        -1.0 / 5.0,
        4.0 / 105.0,
        -1.0 / 280.0,
    ];
    stencil(v, &w, 1.0 / H)
}

fn d2<T>(v: &[T]) -> T
where
    T: Clone + std::ops::Mul<Complex64, Output = T> + std::ops::Add<Output = T>,
{
    let w = [
        -1.0 / 560.0,
        8.0 / 315.0,
        -1.0 / 5.0,
        8.0 / 5.0,
        -205.0 / 72.0,
        8.0 / 5.0,
        -1.0 / 5.0,
        8.0 / 315.0,
        -1.0 / 560.0,
    ];
    stencil(v, &w, 1.0 / (H * H))
}

fn stencil<T>(v: &[T], w: &[f64; 9], scale: f64) -> T
where
    T: Clone + std::ops::Mul<Complex64, Output = T> + std::ops::Add<Output = T>,
{
    assert_eq!(v.len(), 9);
    let mut acc = v[0].clone() * c(w[0] * scale, 0.0);
    for k in 1..9 {
        acc = acc + v[k].clone() * c(w[k] * scale, 0.0);
    }
    acc
}

/// A smooth test function ψ(x) ∈ ℂ^d with its first three derivatives, exactly.
fn test_function(d: usize, x: f64) -> [CVec; 4] {
    let mut out = [
        CVec::zeros(d),
        CVec::zeros(d),
        CVec::zeros(d),
        CVec::zeros(d),
    ];
    for i in 0..d {
        // ψ_i = exp(k_i x) with complex k_i
        let k = c(0.3 - 0.2 * i as f64, 0.7 + 0.5 * i as f64);
        let e = (k * x).exp();
        let mut p = c(1.0, 0.0);
        for slot in out.iter_mut() {
            slot[i] = p * e;
            p *= k;
        }
    }
    out
}

fn random_chain(rng: &mut Rng64, d: usize, alpha: f64) -> (Chain, ChainState) {
    let ch = Chain::new(random_c(rng, d), c(alpha, 0.0)).unwrap();
    let s = ChainState {
        f: random_cmat(rng, d, 0.5),
        b: random_cmat(rng, d, 0.5),
    };
    (ch, s)
}

/// (UFf1): L̂' = [Û, L̂] along solutions with α = 0, both with L̂' from (fbtop) (to rounding)
/// and with L̂' by finite differences of the numerical solution. With α ≠ 0 the identity
/// fails by a term of size α, which the same check sees.
#[test]
fn the_block_lax_pair_holds_along_solutions_with_alpha_zero() {
    let mut rng = Rng64::seed_from_u64(11);
    for d in 2..=4 {
        for alpha in [0.0, 0.25] {
            let (mut ch, s0) = random_chain(&mut rng, d, alpha);
            let lambda = c(0.7, -0.3);
            let st = samples(&mut ch, &s0, 0.5);
            let mid = &st[SIDE];
            let bl = BlockLax::new(&mut ch, mid, lambda);
            let ds = ch.derivative(mid);
            let exact = bl.derivative(mid, &ds);
            let ls: Vec<CMat> = st[SIDE - 4..=SIDE + 4]
                .iter()
                .map(|s| BlockLax::new(&mut ch, s, lambda).l_hat)
                .collect();
            let fd = d1(&ls);
            let comm = bl.commutator();
            let scale = (bl.u_hat.norm() * bl.l_hat.norm()).max(1.0);
            // the exact derivative against finite differences: the stencil's truncation
            // (H⁸ times a ninth derivative of size ≲ 1) and the dense output's 1e-13 divided
            // by H: below 1e-10
            assert!(
                (&fd - &exact).norm() / scale < 1e-10,
                "d = {d}: {:e}",
                (&fd - &exact).norm()
            );
            let res = (&exact - &comm).norm() / scale;
            if alpha == 0.0 {
                assert!(res < 1e-13, "d = {d}: (UFf1) residual {res:e}");
                assert!((&fd - &comm).norm() / scale < 1e-10);
            } else {
                // L̂' − [Û, L̂] = [[0, 0], [−2αC⁻¹ ⋯]]: of size α
                assert!(
                    res > 0.05,
                    "d = {d}: α = {alpha} should break (UFf1): {res:e}"
                );
            }
        }
    }
}

/// (Nov2) / Lemma 1: [L, A]ψ computed from its definition, L(Aψ) − A(Lψ) with the outer
/// derivatives by finite differences of the numerical solution, on test functions ψ, equals
/// K₁ψ' + K₀ψ of the library, which vanishes for α = 0 and is −2αC⁻¹ψ' + … otherwise.
#[test]
fn a_commutes_with_l_exactly_when_alpha_is_zero() {
    let mut rng = Rng64::seed_from_u64(12);
    for d in 1..=4 {
        for alpha in [0.0, 0.3] {
            let (mut ch, s0) = random_chain(&mut rng, d, alpha);
            let x0 = 0.4;
            let st = samples(&mut ch, &s0, x0);
            let c_inv = ch.c_inverse();
            // Aψ and Lψ at the 9 central points; U from (ufb) with F' from (fbtop)
            let (mut a_psi, mut l_psi) = (Vec::new(), Vec::new());
            for (k, s) in st.iter().enumerate().take(SIDE + 5).skip(SIDE - 4) {
                let x = x0 + (k as f64 - SIDE as f64) * H;
                let u = chain_potential(&s.f, &ch.derivative(s).f, &s.b);
                let [p0, p1, p2, _] = test_function(d, x);
                a_psi.push(&c_inv * (&p1 + &s.f * &p0));
                l_psi.push(-&p2 + &u * &p0);
            }
            let mid = &st[SIDE];
            let u_mid = chain_potential(&mid.f, &ch.derivative(mid).f, &mid.b);
            // [L, A]ψ = −(Aψ)'' + U(Aψ) − C⁻¹((Lψ)' + F(Lψ))
            let direct =
                -d2(&a_psi) + &u_mid * &a_psi[4] - &c_inv * (d1(&l_psi) + &mid.f * &l_psi[4]);
            let nov = NovikovCommutator::new(&mut ch, mid);
            let [p0, p1, _, _] = test_function(d, x0);
            let formula = nov.apply(&p0, &p1);
            let size = nov.scale * (p0.norm() + p1.norm());
            // second differences of values good to ~1e-13: ~1e-13/H² = 4e-10 relative
            assert!(
                (&direct - &formula).norm() / size < 1e-8,
                "d = {d}, α = {alpha}: {:e} vs {:e}",
                direct.norm(),
                formula.norm()
            );
            if alpha == 0.0 {
                assert!(
                    nov.relative_residual() < 1e-13,
                    "d = {d}: {:e}",
                    nov.relative_residual()
                );
                assert!(direct.norm() / size < 1e-8);
            } else {
                // K₁ = −2αC⁻¹ along (fbtop)
                let k1 = &c_inv * c(-2.0 * alpha, 0.0);
                assert!((&nov.k1 - &k1).norm() < 1e-12 * nov.scale);
                assert!(nov.relative_residual() > 0.01);
            }
        }
    }
}

/// Lemma 1: the operator (schbog) of a top commutes with A = J⁻¹(D + Ω) along the motion.
#[test]
fn lemma_1_along_a_top() {
    let mut rng = Rng64::seed_from_u64(13);
    for d in 2..=5 {
        let j: Vec<f64> = (0..d).map(|i| 1.0 + i as f64 * 0.7).collect();
        let top = Top::new(j, false).unwrap();
        let a = RMat::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
        let p = RMat::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
        let s = TopState {
            omega: &a - a.transpose(),
            p: &p + p.transpose(),
            g: None,
        };
        let (cm, cs) = top.to_chain(&s);
        let mut ch = Chain::new(cm, c(0.0, 0.0)).unwrap();
        let st = samples(&mut ch, &cs, 1.0);
        for s in [&st[0], &st[SIDE], &st[2 * SIDE]] {
            let r = NovikovCommutator::new(&mut ch, s).relative_residual();
            assert!(r < 1e-13, "d = {d}: {r:e}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// det(L̂ − μ) = det(𝓛(μ) + λ) / det(C)² for random complex C, F, B, μ, λ: the curve of
    /// (dub1) is (specC).
    #[test]
    fn the_block_determinant_is_the_spectral_curve(seed in 0u64..1_000_000, d in 1usize..=4) {
        let mut rng = Rng64::seed_from_u64(seed);
        let (mut ch, s) = random_chain(&mut rng, d, 0.0);
        let lambda = c(rng.gen_range(-2.0..2.0), rng.gen_range(-2.0..2.0));
        let mu = c(rng.gen_range(-2.0..2.0), rng.gen_range(-2.0..2.0));
        let bl = BlockLax::new(&mut ch, &s, lambda);
        let lax = LaxMatrix::new(ch.c(), &s.f, &s.b);
        let curve = (lax.eval(mu) + CMat::identity(d, d) * lambda).determinant();
        let det_c = ch.c().determinant();
        let lhs = bl.char_det(mu) * det_c * det_c;
        // both sides are sums of products of entries ≲ 10: relative to the size of the
        // terms, 2d×2d determinants by LU are good to ~1e-14 · (2d)!
        let size = (1.0 + lax.eval(mu).norm() + lambda.norm()).powi(d as i32);
        prop_assert!((lhs - curve).norm() < 1e-11 * size, "{lhs} vs {curve}");
    }
}

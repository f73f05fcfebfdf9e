//! Theorem 3 in practice: for random 2-D tops (periodic solutions), the band structure from
//! the Floquet route (monodromy of the symmetrised potential (schbog), (Utoptil)) and from
//! the algebraic route (purely imaginary roots μ of (spectop)) agree: same edges, same
//! multiplicities.

use dressing::ode::magnus::MagnusOrder;
use dressing::spectral::algebraic::AlgebraicSpectrum;
use dressing::spectral::bands::{band_structure, BandOptions};
use dressing::spectral::floquet::Monodromy;
use dressing::spectral::solution::SolutionPotential;
use dressing::top::{RMat, Top, TopState};
use rand::{Rng, SeedableRng};

#[test]
fn floquet_and_algebraic_routes_agree_on_random_2d_tops() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2024);
    let mut compared = 0;
    for _ in 0..12 {
        let j1 = rng.gen_range(0.5..2.0);
        let j2 = rng.gen_range(0.5..2.0);
        let w = rng.gen_range(-3.0..3.0);
        let (u, v) = (rng.gen_range(-5.0..5.0), rng.gen_range(-5.0..5.0));
        let top = Top::new(vec![j1, j2], false).unwrap();
        let s = TopState {
            omega: RMat::from_row_slice(2, 2, &[0.0, w, -w, 0.0]),
            p: RMat::from_row_slice(2, 2, &[u, v, v, -u]),
            g: None,
        };
        let alg = AlgebraicSpectrum::from_top(&top, &s).unwrap();
        let pot = match SolutionPotential::from_top(&top, &s, 500.0) {
            Ok(p) => p,
            // a solution too close to the separatrix has a period beyond the search range
            Err(_) => continue,
        };
        let (mono, est) =
            Monodromy::converged(&pot, MagnusOrder::Six, &[-40.0, 40.0], 1e-13).unwrap();
        let bs = band_structure(&mono, None, -40.0, 40.0, &BandOptions::default()).unwrap();
        let ae = alg.edges(-40.0, 40.0);
        assert_eq!(
            bs.edges.len(),
            ae.len(),
            "J = ({j1}, {j2}), ω = {w}, u = {u}, v = {v}: {:?} vs {:?}",
            bs.edges,
            ae
        );
        for (f, a) in bs.edges.iter().zip(&ae) {
            assert_eq!((f.mult_below, f.mult_above), (a.mult_below, a.mult_above));
            // the Floquet edges come from a dense output at rtol 1e-13 and a monodromy good to
            // `est`; 1e-9 leaves a margin of ~100 over the differences seen (~1e-11)
            assert!(
                (f.lambda - a.lambda).abs() < 1e-9 * f.lambda.abs().max(1.0),
                "{} vs {} (est {est:e})",
                f.lambda,
                a.lambda
            );
        }
        // and the multiplicity agrees at points between the edges
        for k in 0..40 {
            let l = -39.5 + 2.0 * k as f64;
            if ae.iter().any(|e| (e.lambda - l).abs() < 1e-3) {
                continue;
            }
            assert_eq!(
                mono.analyse(l).unwrap().multiplicity,
                alg.multiplicity(l),
                "λ = {l}"
            );
        }
        compared += 1;
    }
    assert!(compared >= 8, "only {compared} tops compared");
}

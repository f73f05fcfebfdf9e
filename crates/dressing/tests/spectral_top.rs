//! Spectra of the 2-D top of Example 1 by the Floquet route, from the solution itself:
//! the period found by event location, the potential (schbog) symmetrised as in (Utoptil),
//! and the band edges of the paper's two cases (δ = 1/2, R = 10, h = 10 and h = 100),
//! against the paper's formulas and the independent reference data in
//! `tests/data/reference/top2d-paper-cases.json` (a copy of the shared reference data).

use dressing::spectral::bands::{band_structure, BandOptions, EdgeKind};
use dressing::spectral::solution::SolutionPotential;
use dressing::spectral::Potential;
use dressing::top::{RMat, Top, TopState};

fn reference() -> serde_json::Value {
    serde_json::from_str(include_str!("data/reference/top2d-paper-cases.json")).unwrap()
}

/// λ0 of case B: the largest root of (δ − δ⁻¹)²λ² + 2h(δ + δ⁻¹)λ + h² + 4R² = 0 (erratum E4).
fn lambda0(delta: f64, h: f64, r: f64) -> f64 {
    let a = (delta - 1.0 / delta).powi(2);
    let b = 2.0 * h * (delta + 1.0 / delta);
    let c = h * h + 4.0 * r * r;
    (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a)
}

#[test]
fn two_dimensional_top_bands_match_the_paper_and_the_reference() {
    let data = reference();
    for set in data["sets"].as_array().unwrap() {
        let f = |k: &str| set[k].as_f64().unwrap();
        let (j1, j2, u0, v0, w0) = (f("J1"), f("J2"), f("u0"), f("v0"), f("omega0"));
        let top = Top::new(vec![j1, j2], false).unwrap();
        let s = TopState {
            omega: RMat::from_row_slice(2, 2, &[0.0, w0, -w0, 0.0]),
            p: RMat::from_row_slice(2, 2, &[u0, v0, v0, -u0]),
            g: None,
        };
        let pot = SolutionPotential::from_top(&top, &s, 20.0).unwrap();
        let t: f64 = set["period_T_mp30"].as_str().unwrap().parse().unwrap();
        let label = set["label"].as_str().unwrap();
        // the period from event location on the DOP853 interpolant at rtol 1e-13
        let tp = pot.found_period().unwrap();
        assert!((tp - t).abs() < 1e-10 * t, "{label}: period {tp} vs {t}");
        // S U S⁻¹ is symmetric on the solution (Theorem 4, erratum E2): to round-off
        assert!(
            pot.asymmetry < 1e-12,
            "{label}: asymmetry {:e}",
            pot.asymmetry
        );
        assert!(pot.is_symmetric() && pot.is_real());

        let bs = band_structure(&pot, -30.0, 30.0, &BandOptions::default()).unwrap();
        let est = bs.certificate.as_ref().unwrap().eigenvalue_error;
        let want = set["band_edges"].as_array().unwrap();
        assert_eq!(bs.edges.len(), want.len(), "{label}: {:#?}", bs.edges);
        let r = f("R");
        for (e, w) in bs.edges.iter().zip(want) {
            let lam = w["lam"].as_f64().unwrap();
            let kind = w["type"].as_str().unwrap();
            let want_kind = if kind.starts_with("periodic") {
                EdgeKind::Periodic
            } else if kind.starts_with("antiperiodic") {
                EdgeKind::Antiperiodic
            } else {
                EdgeKind::Resonance
            };
            assert_eq!(e.kind, want_kind, "{label} at {lam}");
            assert_eq!(
                e.mult_below as u64,
                w["mult_below"].as_u64().unwrap(),
                "{label} at {lam}"
            );
            assert_eq!(
                e.mult_above as u64,
                w["mult_above"].as_u64().unwrap(),
                "{label} at {lam}"
            );
            // the reference's own error estimate plus ours: the potential comes from a dense
            // output good to ~1e-12, the monodromy to `est`
            let tol = w["edge_error_estimate"].as_f64().unwrap() + 1e-10;
            assert!(
                (e.lambda - lam).abs() < tol,
                "{label}: edge {} vs reference {lam} (est {est:e})",
                e.lambda
            );
            // and against the paper's closed forms: ±R and λ0
            let paper = if want_kind == EdgeKind::Resonance {
                lambda0(f("delta"), f("h"), r)
            } else if lam < 0.0 {
                -r
            } else {
                r
            };
            assert!(
                (e.lambda - paper).abs() < 1e-10,
                "{label}: edge {} vs paper {paper}",
                e.lambda
            );
        }
        // bands: case A [−R, R] mult 2, [R, 30] mult 4; case B adds [λ0, −R] with mult 4
        let mults: Vec<usize> = bs.bands.iter().map(|b| b.multiplicity).collect();
        if set["case"] == "A" {
            assert_eq!(mults, vec![2, 4], "{label}");
        } else {
            assert_eq!(mults, vec![4, 2, 4], "{label}");
        }
    }
}

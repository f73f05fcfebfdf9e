//! Band structures against closed forms: the pseudo-Mathieu operator (A) and its
//! characteristic equation (chareq), including the closed gaps (erratum E16).

use dressing::ode::magnus::MagnusOrder;
use dressing::spectral::bands::{band_structure, BandOptions, EdgeKind};
use dressing::spectral::floquet::Monodromy;
use dressing::spectral::potential::PseudoMathieu;

/// Expected edges of (A) from (chareq): z± = λ + 1 ± √(4λ + A²) with multiplicity
/// 2·#{z > 0}: −A²/4 is a resonance edge for A < 2 (0 → 4), 1 ± A antiperiodic.
fn expected_edges(a: f64) -> Vec<(f64, EdgeKind, usize, usize)> {
    if a < 2.0 {
        vec![
            (-a * a / 4.0, EdgeKind::Resonance, 0, 4),
            (1.0 - a, EdgeKind::Antiperiodic, 4, 2),
            (1.0 + a, EdgeKind::Antiperiodic, 2, 4),
        ]
    } else {
        vec![
            (1.0 - a, EdgeKind::Antiperiodic, 0, 2),
            (1.0 + a, EdgeKind::Antiperiodic, 2, 4),
        ]
    }
}

#[test]
fn pseudo_mathieu_bands_edges_and_closed_gaps() {
    for a in [0.6, 1.0, 1.7, 2.5, 3.0] {
        let u = PseudoMathieu { a };
        let (lo, hi) = (-4.0, 40.0);
        let bs = band_structure(&u, lo, hi, &BandOptions::default()).unwrap();
        let est = bs.certificate.as_ref().unwrap().eigenvalue_error;
        let want = expected_edges(a);
        assert_eq!(bs.edges.len(), want.len(), "A = {a}: {:#?}", bs.edges);
        for (e, (l, kind, below, above)) in bs.edges.iter().zip(&want) {
            // monodromy error ~1e-14 relative; the edge functions have slope O(1) there, so
            // the positions are good to ~1e-12 (the refinement target)
            assert!(
                (e.lambda - l).abs() < 1e-10,
                "A = {a}: edge {} vs {l}",
                e.lambda
            );
            assert_eq!(e.kind, *kind, "A = {a} at {l}");
            assert_eq!(
                (e.mult_below, e.mult_above),
                (*below, *above),
                "A = {a} at {l}"
            );
        }
        // the last band runs to the end of the window with multiplicity 4
        let last = bs.bands.last().unwrap();
        assert_eq!((last.hi, last.multiplicity), (hi, 4));
        // closed gaps: λ = n² + 1 ± √(4n² + A²) inside the spectrum, periodic for odd n
        let mut want_gaps = Vec::new();
        for n in 1..10 {
            let nf = n as f64;
            let s = (4.0 * nf * nf + a * a).sqrt();
            for l in [nf * nf + 1.0 - s, nf * nf + 1.0 + s] {
                let inside = bs.bands.iter().any(|b| b.lo + 1e-6 < l && l < b.hi - 1e-6);
                if inside {
                    let kind = if n % 2 == 1 {
                        EdgeKind::Periodic
                    } else {
                        EdgeKind::Antiperiodic
                    };
                    want_gaps.push((l, kind));
                }
            }
        }
        want_gaps.sort_by(|x, y| x.0.partial_cmp(&y.0).unwrap());
        let mut got: Vec<_> = bs.closed_gaps.iter().map(|g| (g.lambda, g.kind)).collect();
        got.sort_by(|x, y| x.0.partial_cmp(&y.0).unwrap());
        assert_eq!(
            got.len(),
            want_gaps.len(),
            "A = {a} (est {est:e}): got {got:?}, want {want_gaps:?}"
        );
        for ((gl, gk), (wl, wk)) in got.iter().zip(&want_gaps) {
            // located as a double eigenvalue of Hill's matrix: good to ~1e-12
            assert!((gl - wl).abs() < 1e-9, "A = {a}: closed gap {gl} vs {wl}");
            assert_eq!(gk, wk);
        }
    }
}

/// The paper's critical amplitude A = 2: two closed gaps in the first band, at ρ = 1 and ρ = 2,
/// λ = 2 − 2√2 (periodic) and λ = 5 − 2√5 (antiperiodic); the bottom edge λ = −1, where the
/// resonance and the antiperiodic edge coincide, is reported once.
#[test]
fn pseudo_mathieu_at_the_critical_amplitude() {
    let u = PseudoMathieu { a: 2.0 };
    let bs = band_structure(&u, -3.0, 12.0, &BandOptions::default()).unwrap();
    assert_eq!(bs.edges.len(), 2, "{:#?}", bs.edges);
    assert!((bs.edges[0].lambda + 1.0).abs() < 1e-8);
    assert_eq!((bs.edges[0].mult_below, bs.edges[0].mult_above), (0, 2));
    assert!((bs.edges[1].lambda - 3.0).abs() < 1e-10);
    assert_eq!((bs.edges[1].mult_below, bs.edges[1].mult_above), (2, 4));
    let first: Vec<_> = bs.closed_gaps.iter().filter(|g| g.lambda < 3.0).collect();
    assert_eq!(first.len(), 2, "{first:?}");
    assert!((first[0].lambda - (2.0 - 2.0 * 2f64.sqrt())).abs() < 1e-9);
    assert_eq!(first[0].kind, EdgeKind::Periodic);
    assert!((first[1].lambda - (5.0 - 2.0 * 5f64.sqrt())).abs() < 1e-9);
    assert_eq!(first[1].kind, EdgeKind::Antiperiodic);
}

/// Windows a scan cannot serve are refused with typed errors before any work: narrower than
/// the resolution of λ, or needing more grid points than a scan holds (the oscillation of
/// cos(T√λ) up to 1e300); the window monodromy refuses windows needing more blocks.
#[test]
fn unservable_windows_are_refused() {
    use dressing::spectral::bands::BandError;
    use dressing::spectral::floquet::FloquetError;
    use dressing::spectral::hill::HillError;
    use dressing::spectral::scan::lyapunov_scan;
    use dressing::spectral::window::WindowMonodromy;
    let u = PseudoMathieu { a: 1.0 };
    let mono = Monodromy::new(&u, MagnusOrder::Six, 64).unwrap();
    let o = BandOptions::default();
    for bs in [
        band_structure(&u, 0.0, 1e-300, &o),
        lyapunov_scan(&mono, None, 0.0, 1e-300, &o),
    ] {
        assert!(matches!(bs, Err(BandError::WindowTooNarrow(..))));
    }
    for bs in [
        band_structure(&u, 1e6, 1e6 + 1e-4, &o),
        lyapunov_scan(&mono, None, 1e6, 1e6 + 1e-4, &o),
    ] {
        assert!(matches!(bs, Err(BandError::WindowTooNarrow(..))));
    }
    assert!(matches!(
        lyapunov_scan(&mono, None, 1e300, 1e301, &o),
        Err(BandError::WindowTooLarge { .. })
    ));
    // Hill matrices for eigenvalues up to 1e301 are refused before anything is built
    assert!(matches!(
        band_structure(&u, 1e300, 1e301, &o),
        Err(BandError::Hill(HillError::TooLarge { .. }))
    ));
    assert!(matches!(
        WindowMonodromy::new(&u, -1e300, 0.0),
        Err(FloquetError::WindowTooWide { .. })
    ));
    // the messages print the ends as numbers, not 300 digits
    let e = band_structure(&u, 0.0, 1e-300, &o).unwrap_err();
    assert!(e.to_string().contains("1e-300"), "{e}");
}

//! The algebraic route of Theorem 4 (`dressing::spectral::algebraic`) against independent
//! truths: the closed forms of Example 1 ((Spectop), λ0 from erratum E4), the Floquet band
//! edges of `tests/data/reference/top2d-paper-cases.json` (copy of the shared reference data) (embedded below), and the purely
//! imaginary eigenvalues μ of the quadratic eigenproblem (spectop) computed by nalgebra's real
//! Schur form of its 2d×2d linearisation (no code shared with the module).

use dressing::spectral::algebraic::{AlgebraicError, AlgebraicSpectrum, CriticalKind};
use dressing::top::{RMat, Top, TopState};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// One parameter set of `top2d-paper-cases.json`: initial data, invariants, and the Floquet
/// edges `(lam, mult_below, mult_above, edge_error_estimate)`, copied with all digits.
struct RefSet {
    label: &'static str,
    j1: f64,
    j2: f64,
    u0: f64,
    v0: f64,
    omega0: f64,
    h0: f64,
    h: f64,
    r: f64,
    edges: &'static [(f64, usize, usize, f64)],
}

/// From `tests/data/reference/top2d-paper-cases.json` (copy of the shared reference data) ("L = −D² + Utilde, Utilde exactly
/// (Utoptil) including −H0 I"; SciPy DOP853 monodromy, cross-checked by Magnus-4).
const REF: [RefSet; 3] = [
    RefSet {
        label: "A1_paper_d0.5_R10_h10",
        j1: 1.0,
        j2: 0.5,
        u0: -10.0,
        v0: 1.2246467991473533e-15,
        omega0: 2.3570226039551585,
        h0: 2.222222222222223,
        h: 10.0,
        r: 10.0,
        edges: &[
            (-9.999999999999964, 0, 2, 1.48823176004953e-11),
            (10.000000000000005, 2, 4, 1.5276668818842154e-13),
        ],
    },
    RefSet {
        label: "B1_paper_d0.5_R10_h100",
        j1: 1.0,
        j2: 0.5,
        u0: -10.0,
        v0: 1.2246467991473533e-15,
        omega0: 5.055250296034367,
        h0: 22.22222222222222,
        h: 100.0,
        r: 10.0,
        edges: &[
            (-23.22791140762401, 0, 4, 4.792610752701876e-12),
            (-10.000000000003748, 4, 2, 3.8333780594257405e-12),
            (10.000000000001048, 2, 4, 9.592326932761353e-13),
        ],
    },
    RefSet {
        label: "B1b_paper_d0.5_R10_h100_q0=1_neg",
        j1: 1.0,
        j2: 0.5,
        u0: 5.403023058681398,
        v0: 8.414709848078965,
        omega0: -4.518983794615233,
        h0: 22.22222222222222,
        h: 100.0,
        r: 10.0,
        edges: &[
            (-23.227911407626564, 0, 4, 4.767741756950272e-12),
            (-9.999999999999554, 4, 2, 7.052136652418994e-13),
            (10.000000000000018, 2, 4, 2.3092638912203256e-14),
        ],
    },
];

fn rmat(rows: &[&[f64]]) -> RMat {
    DMatrix::from_fn(rows.len(), rows.len(), |i, k| rows[i][k])
}

/// Ω, P and M = JΩ + ΩJ of the 2-D top of Example 1.
fn top2d(s: &RefSet) -> (Vec<f64>, RMat, RMat, RMat) {
    let omega = rmat(&[&[0.0, s.omega0], &[-s.omega0, 0.0]]);
    let p = rmat(&[&[s.u0, s.v0], &[s.v0, -s.u0]]);
    let m = &omega * (s.j1 + s.j2);
    (vec![s.j1, s.j2], omega, m, p)
}

/// The largest root λ0 of (δ − δ⁻¹)²λ² + 2h(δ + δ⁻¹)λ + h² + 4R² (erratum E4), in the
/// cancellation-free form c / (a λ_other).
fn lambda0(delta: f64, h: f64, r: f64) -> Option<f64> {
    let a = (delta - 1.0 / delta).powi(2);
    let b = 2.0 * h * (delta + 1.0 / delta);
    let c = h * h + 4.0 * r * r;
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let (x1, x2) = (q / a, c / q);
    Some(x1.max(x2))
}

/// Number of purely imaginary eigenvalues μ of (μ²J² − μM − P + λ)v = 0, from the real
/// linearisation μ(v, w) = (w, J⁻²(Mw − (λ − P)v)), or `None` when the split between
/// imaginary (|Re μ| ≤ 1e-9 (1 + |μ|)) and the others (|Re μ| ≥ 1e-5 (1 + |μ|)) is not clear.
fn qep_imaginary_count(j: &[f64], m: &RMat, p: &RMat, lambda: f64) -> Option<usize> {
    let d = j.len();
    let mut a = DMatrix::<f64>::zeros(2 * d, 2 * d);
    for i in 0..d {
        a[(i, d + i)] = 1.0;
        let s = 1.0 / (j[i] * j[i]);
        for k in 0..d {
            let lp = if i == k {
                lambda - p[(i, k)]
            } else {
                -p[(i, k)]
            };
            a[(d + i, k)] = -s * lp;
            a[(d + i, d + k)] = s * m[(i, k)];
        }
    }
    let schur = nalgebra::Schur::try_new(a, f64::EPSILON, 100_000)?;
    let mut count = 0;
    for mu in schur.complex_eigenvalues().iter() {
        let rel = mu.re.abs() / (1.0 + mu.norm());
        if rel <= 1e-9 {
            count += 1;
        } else if rel < 1e-5 {
            return None;
        }
    }
    Some(count)
}

fn random_top(rng: &mut ChaCha8Rng, d: usize) -> (Vec<f64>, RMat, RMat) {
    let j: Vec<f64> = (0..d).map(|_| rng.gen_range(0.5..3.0)).collect();
    let mut omega = RMat::zeros(d, d);
    let mut p = RMat::zeros(d, d);
    for i in 0..d {
        p[(i, i)] = rng.gen_range(-5.0..5.0);
        for k in i + 1..d {
            let w = rng.gen_range(-2.0..2.0);
            omega[(i, k)] = w;
            omega[(k, i)] = -w;
            let v = rng.gen_range(-5.0..5.0);
            p[(i, k)] = v;
            p[(k, i)] = v;
        }
    }
    let m = RMat::from_fn(d, d, |i, k| (j[i] + j[k]) * omega[(i, k)]);
    (j, m, p)
}

/// Samples the Sturm multiplicity on a grid of spacing `step` over each band and gap of
/// `[lo, hi]` (staying `margin` away from the edges) and checks it equals the band list's
/// value; returns the number of grid points checked.
fn check_band_list_on_grid(sp: &AlgebraicSpectrum, lo: f64, hi: f64, step: f64) -> usize {
    let edges = sp.edges(lo, hi);
    let bands = sp.bands(lo, hi);
    // Bands are ordered, disjoint, with positive even multiplicity, and their ends are
    // window ends or reported edges.
    for w in bands.windows(2) {
        assert!(w[0].hi <= w[1].lo, "bands overlap: {bands:?}");
        if w[0].hi == w[1].lo {
            assert_ne!(w[0].multiplicity, w[1].multiplicity, "unmerged: {bands:?}");
        }
    }
    for b in &bands {
        assert!(b.multiplicity > 0 && b.multiplicity % 2 == 0 && b.multiplicity <= 2 * sp.dim());
        for end in [b.lo, b.hi] {
            assert!(
                end == lo || end == hi || edges.iter().any(|e| e.lambda == end),
                "band end {end} is neither a window end nor an edge"
            );
        }
    }
    let band_mult = |x: f64| {
        bands
            .iter()
            .find(|b| b.lo < x && x < b.hi)
            .map_or(0, |b| b.multiplicity)
    };
    let margin = 1e-7 * (1.0 + lo.abs().max(hi.abs()));
    let n = ((hi - lo) / step).ceil() as usize;
    let mut checked = 0;
    for i in 0..=n {
        let x = lo + i as f64 * step;
        if x <= lo || x >= hi || edges.iter().any(|e| (e.lambda - x).abs() < margin) {
            continue;
        }
        assert_eq!(
            sp.multiplicity(x),
            band_mult(x),
            "multiplicity at λ = {x} disagrees with the band list {bands:?}"
        );
        checked += 1;
    }
    checked
}

/// Example 1: the edges ±R (eigenvalues of P) and, in case B, λ0 (a collision of two positive
/// roots z = ρ²/(J1 J2)) against the paper's formulas; multiplicities (2 on [−R, R], 4 on
/// [R, ∞) and, in case B, on [λ0, −R]). Tolerance 1e-10 (the brief); the route computes the
/// eigenvalues of P by symmetric QR and λ0 by Newton on r = ∂_z r = 0, both good to a few ulps
/// of the λ-scale (~30), i.e. ~1e-14.
#[test]
fn example1_edges_match_paper_formulas() {
    for s in &REF {
        let (j, _, m, p) = top2d(s);
        let sp = AlgebraicSpectrum::new(&j, &m, &p).unwrap();
        let delta = s.j2 / s.j1;
        let edges = sp.edges(-1e3, 1e3);
        let l0 = lambda0(delta, s.h, s.r);
        let case_b = s.h > (delta + 1.0 / delta) * s.r;
        assert_eq!(
            case_b,
            l0.is_some(),
            "{}: h* = (δ + δ⁻¹)R splits A/B",
            s.label
        );
        let mut expect = vec![(-s.r, 2usize, 2usize), (s.r, 2, 4)];
        if let Some(l0) = l0 {
            expect.insert(0, (l0, 0, 4));
            expect[1] = (-s.r, 4, 2);
        } else {
            expect[0] = (-s.r, 0, 2);
        }
        assert_eq!(edges.len(), expect.len(), "{}: {edges:?}", s.label);
        for (e, &(lam, below, above)) in edges.iter().zip(&expect) {
            let err = (e.lambda - lam).abs();
            eprintln!(
                "{}: edge {:.15} vs paper {lam:.15}: |Δ| = {err:.1e}",
                s.label, e.lambda
            );
            assert!(err <= 1e-10, "{}: {e:?} vs {lam}", s.label);
            assert_eq!((e.mult_below, e.mult_above), (below, above), "{}", s.label);
            match e.kind {
                CriticalKind::EigenvalueOfP => assert!((lam.abs() - s.r).abs() < 1e-9),
                CriticalKind::Collision { z } => {
                    // ρ² = J1 J2 z is the double root (h + (δ + δ⁻¹)λ0)/2 of (Spectop).
                    let rho2 = 0.5 * (s.h + (delta + 1.0 / delta) * lam);
                    assert!(
                        z > 0.0 && (s.j1 * s.j2 * z - rho2).abs() < 1e-9 * rho2,
                        "{e:?}"
                    );
                }
            }
        }
        let bands = sp.bands(-1e3, f64::INFINITY);
        eprintln!("{}: bands {bands:?}", s.label);
        // No critical value other than the edges; in case B the other root of the quadratic of
        // erratum E4 (a collision of two negative roots ρ², at λ ≈ −198) lies below the
        // lower bound of the spectrum, where no edge can be and no candidate is searched.
        assert!(sp.critical_values(-1e4, 1e4).iter().all(|c| c.is_edge()));
        if case_b {
            let (a, b, c) = (
                (delta - 1.0 / delta).powi(2),
                2.0 * s.h * (delta + 1.0 / delta),
                s.h * s.h + 4.0 * s.r * s.r,
            );
            let other = c / (a * l0.unwrap());
            let rho2 = 0.5 * (s.h + (delta + 1.0 / delta) * other);
            assert!(
                other < sp.lower_bound() && rho2 < 0.0,
                "{other} {}",
                sp.lower_bound()
            );
            assert!((a * other * other + b * other + c).abs() < 1e-9 * c);
            assert_eq!(bands.len(), 3);
        } else {
            assert_eq!(bands.len(), 2);
        }
        assert_eq!(bands.last().unwrap().hi, f64::INFINITY);
        assert_eq!(bands.last().unwrap().multiplicity, 4);
    }
}

/// r(z; λ) is (Spectop) with ρ² = J1 J2 z, and Disc_z r = (J1 J2)² times the quadratic of
/// erratum E4. Relative tolerance 1e-12: the coefficients are interpolated by a DFT on a
/// torus whose values are ~1e4, with round-off ~1e-16 of that.
#[test]
fn example1_polynomial_and_discriminant_match_spectop() {
    for s in &REF {
        let (j, _, m, p) = top2d(s);
        let sp = AlgebraicSpectrum::new(&j, &m, &p).unwrap();
        let (delta, jj) = (s.j2 / s.j1, s.j1 * s.j2);
        let h = (1.0 + delta).powi(2) / delta * s.h0;
        assert!((h - s.h).abs() < 1e-12 * s.h, "h of (Spectop) from H0");
        for &lam in &[-30.0, -10.0, -1.5, 0.0, 3.25, 17.0] {
            let a = sp.r_coefficients(lam);
            let want = [
                lam * lam - s.r * s.r,
                -jj * (h + (delta + 1.0 / delta) * lam),
                jj * jj,
            ];
            for (x, y) in a.iter().zip(&want) {
                assert!(
                    (x - y).abs() <= 1e-12 * (1.0 + y.abs() + lam * lam),
                    "{a:?} {want:?}"
                );
            }
        }
        let disc = sp.discriminant();
        let want = [
            jj * jj * (h * h + 4.0 * s.r * s.r),
            jj * jj * 2.0 * h * (delta + 1.0 / delta),
            jj * jj * (delta - 1.0 / delta).powi(2),
        ];
        assert_eq!(disc.len(), 3, "{disc:?}");
        for (x, y) in disc.iter().zip(&want) {
            let rel = (x - y).abs() / y.abs();
            eprintln!(
                "{}: Disc coefficient {x:.15e} vs {y:.15e}: rel {rel:.1e}",
                s.label
            );
            assert!(rel <= 1e-12);
        }
    }
}

/// The λ convention. The potential of (schbog) is U = Ω² − Ω' + P; for Example 1 Ω² = −ω² I
/// and ω² = H0 − βu, so U = (Utop) exactly, −H0 I included, and Ũ = SUS⁻¹ (Utoptil) has the
/// same spectrum. Hence the λ of (spectop) is the λ of L = −D² + Ũ with Ũ as printed: shift
/// zero (erratum E6). Checked here on the initial data, then on the edges.
#[test]
fn example1_lambda_convention_no_shift() {
    for s in &REF {
        let (j, omega, _, p) = top2d(s);
        let beta = (s.j1 - s.j2) / (s.j1 + s.j2);
        let h0 = s.omega0 * s.omega0 + beta * s.u0;
        assert!(
            (h0 - s.h0).abs() < 1e-12 * s.h0,
            "{}: H0 = ω0² + βu0",
            s.label
        );
        // U(0) = Ω² − Ω' + P with Ω' = βv (2dtop) versus (Utop) at x = 0.
        let top = Top::new(j.clone(), false).unwrap();
        let state = TopState {
            omega: omega.clone(),
            p: p.clone(),
            g: None,
        };
        let domega = top.derivative(&state).omega;
        let u = &omega * &omega - &domega + &p;
        let (u0, v0) = (s.u0, s.v0);
        let utop = rmat(&[
            &[(1.0 + beta) * u0 - h0, (1.0 - beta) * v0],
            &[(1.0 + beta) * v0, -(1.0 - beta) * u0 - h0],
        ]);
        assert!(
            (&u - &utop).amax() < 1e-12 * (1.0 + s.h0),
            "{}: {u} vs {utop}",
            s.label
        );

        let sp = AlgebraicSpectrum::from_top(&top, &state).unwrap();
        let edges = sp.edges(-1e3, 1e3);
        for &(lam, _, _, _) in s.edges {
            let nearest = |x: f64| {
                edges
                    .iter()
                    .map(|e| (e.lambda - x).abs())
                    .fold(f64::INFINITY, f64::min)
            };
            assert!(
                nearest(lam) < 1e-10,
                "{}: JSON edge {lam} unshifted",
                s.label
            );
            // Either shifted reading misses by ~H0 (> 2 here).
            assert!(nearest(lam + s.h0) > 1.0 && nearest(lam - s.h0) > 1.0);
        }
    }
}

/// Against the independent Floquet edges of the reference JSON: same number of edges, same
/// multiplicities below/above, values within 1e-10 (the JSON's own error estimates are
/// ≤ 1.5e-11, its differences from the exact values ≤ 4e-12).
#[test]
fn example1_matches_floquet_reference() {
    for s in &REF {
        let (j, _, m, p) = top2d(s);
        let sp = AlgebraicSpectrum::new(&j, &m, &p).unwrap();
        let edges = sp.edges(-100.0, 100.0);
        assert_eq!(edges.len(), s.edges.len(), "{}", s.label);
        for (e, &(lam, below, above, est)) in edges.iter().zip(s.edges) {
            let err = (e.lambda - lam).abs();
            eprintln!(
                "{}: algebraic {:.15} vs Floquet {lam:.15}: |Δ| = {err:.1e} (JSON estimate \
                 {est:.1e})",
                s.label, e.lambda
            );
            assert!(err <= 1e-10);
            assert_eq!((e.mult_below, e.mult_above), (below, above), "{}", s.label);
        }
    }
}

/// The first 3-D parameter set of the paper's figure, (1,2,3; 8,0; 1,2,1; 0,1,1): maximal
/// multiplicity 6 above the largest eigenvalue of P (Theorem 4), and a band list confirmed on
/// a grid of spacing 1e-3 and by the quadratic eigenproblem on a coarser one.
#[test]
fn top3d_first_figure_set() {
    let j = [1.0, 2.0, 3.0];
    let (w1, w2, w3) = (0.0, 1.0, 1.0);
    let (u1, u2, v1, v2, v3) = (8.0, 0.0, 1.0, 2.0, 1.0);
    let omega = rmat(&[&[0.0, w1, w2], &[-w1, 0.0, w3], &[-w2, -w3, 0.0]]);
    let p = rmat(&[&[u1, v1, v2], &[v1, u2, v3], &[v2, v3, -u1 - u2]]);
    let top = Top::new(j.to_vec(), false).unwrap();
    let state = TopState {
        omega,
        p: p.clone(),
        g: None,
    };
    let m = top.momentum(&state.omega);
    let sp = AlgebraicSpectrum::from_top(&top, &state).unwrap();
    let pe = sp.eigenvalues_of_p().to_vec();
    let top_eig = pe[2];
    for k in 1..=50 {
        let lam = top_eig + 1e-3 * (k * k) as f64;
        assert_eq!(sp.multiplicity(lam), 6, "λ = {lam}");
    }
    let last = *sp.edges(-1e3, 1e3).last().unwrap();
    assert!((last.lambda - top_eig).abs() < 1e-12 * top_eig.abs());
    assert_eq!((last.mult_below, last.mult_above), (4, 6));
    eprintln!("3-D set 1: spec P = {pe:?}");
    eprintln!("critical values {:?}", sp.critical_values(-1e3, 1e3));
    eprintln!("bands {:?}", sp.bands(-40.0, 50.0));
    let checked = check_band_list_on_grid(&sp, -40.0, 50.0, 1e-3);
    assert!(checked > 89_000);
    let mut compared = 0;
    for i in 0..=900 {
        let lam = -40.0 + 0.1 * i as f64 + 1e-4;
        if let Some(n) = qep_imaginary_count(&j, &m, &p, lam) {
            assert_eq!(sp.multiplicity(lam), n, "λ = {lam}");
            compared += 1;
        }
    }
    assert!(compared > 850, "only {compared} clear QEP samples");
}

/// Random tops, d = 2, 3, 4: the Sturm multiplicity equals the number of purely imaginary μ
/// among the 2d eigenvalues of the linearised quadratic eigenproblem (spectop), at random λ
/// (samples where the QEP split is not clear, i.e. within ~1e-5 of an edge, are skipped).
#[test]
fn random_tops_match_quadratic_eigenproblem() {
    let mut rng = ChaCha8Rng::seed_from_u64(20240611);
    for d in 2..=4 {
        let (mut compared, mut skipped, mut nontrivial) = (0, 0, 0);
        for _ in 0..25 {
            let (j, m, p) = random_top(&mut rng, d);
            let sp = AlgebraicSpectrum::new(&j, &m, &p).unwrap();
            let pe = sp.eigenvalues_of_p();
            let (lo, hi) = (pe[0] - 40.0, pe[d - 1] + 20.0);
            for _ in 0..40 {
                let lam = rng.gen_range(lo..hi);
                match qep_imaginary_count(&j, &m, &p, lam) {
                    Some(n) => {
                        assert_eq!(sp.multiplicity(lam), n, "d = {d}, λ = {lam}");
                        compared += 1;
                        nontrivial += usize::from(n != 0 && n != 2 * d);
                    }
                    None => skipped += 1,
                }
            }
        }
        eprintln!("d = {d}: {compared} agree, {skipped} skipped, {nontrivial} intermediate");
        assert!(compared >= 950 && nontrivial > 50);
    }
}

/// Random tops: the band lists are consistent on a fine grid, the top edge is the largest
/// eigenvalue of P with multiplicity 2d − 2 → 2d (Theorem 4), every eigenvalue of P is a
/// critical value, and collisions between positive roots occur among the edges.
#[test]
fn random_tops_band_lists_are_consistent() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut collisions = 0;
    for d in 2..=4 {
        for _ in 0..6 {
            let (j, m, p) = random_top(&mut rng, d);
            let sp = AlgebraicSpectrum::new(&j, &m, &p).unwrap();
            let pe = sp.eigenvalues_of_p().to_vec();
            let (lo, hi) = (pe[0] - 40.0, pe[d - 1] + 10.0);
            check_band_list_on_grid(&sp, lo, hi, 2e-3);
            let edges = sp.edges(f64::NEG_INFINITY, f64::INFINITY);
            let last = edges.last().unwrap();
            assert_eq!(last.lambda, pe[d - 1]);
            assert_eq!((last.mult_below, last.mult_above), (2 * d - 2, 2 * d));
            assert_eq!(sp.multiplicity(f64::INFINITY), 2 * d);
            let crit = sp.critical_values(f64::NEG_INFINITY, f64::INFINITY);
            for &e in &pe {
                assert!(crit.iter().any(|c| c.lambda == e));
            }
            for e in &edges {
                match e.kind {
                    CriticalKind::EigenvalueOfP => {
                        assert_eq!(e.mult_below.abs_diff(e.mult_above), 2, "{e:?}")
                    }
                    CriticalKind::Collision { z } => {
                        assert!(z > 0.0, "{e:?}");
                        assert_eq!(e.mult_below.abs_diff(e.mult_above), 4, "{e:?}");
                        collisions += 1;
                    }
                }
            }
        }
    }
    eprintln!("{collisions} collision edges among the random tops");
    assert!(collisions > 0);
}

#[test]
fn one_dimensional_top() {
    let sp = AlgebraicSpectrum::new(&[2.0], &rmat(&[&[0.0]]), &rmat(&[&[3.0]])).unwrap();
    assert_eq!(sp.multiplicity(2.5), 0);
    assert_eq!(sp.multiplicity(3.0), 1);
    assert_eq!(sp.multiplicity(3.5), 2);
    let b = sp.bands(f64::NEG_INFINITY, f64::INFINITY);
    assert_eq!(b.len(), 1);
    assert_eq!(
        (b[0].lo, b[0].hi, b[0].multiplicity),
        (3.0, f64::INFINITY, 2)
    );
}

#[test]
fn bad_input_is_refused() {
    let z2 = RMat::zeros(2, 2);
    let p = rmat(&[&[1.0, 0.5], &[0.5, -1.0]]);
    assert!(matches!(
        AlgebraicSpectrum::new(&[], &z2, &p),
        Err(AlgebraicError::Empty)
    ));
    assert!(matches!(
        AlgebraicSpectrum::new(&[1.0, 0.0], &z2, &p),
        Err(AlgebraicError::NonPositiveJ { index: 2, .. })
    ));
    assert!(matches!(
        AlgebraicSpectrum::new(&[1.0, f64::NAN], &z2, &p),
        Err(AlgebraicError::NonFinite("J"))
    ));
    assert!(matches!(
        AlgebraicSpectrum::new(&[1.0, 2.0], &RMat::zeros(3, 3), &p),
        Err(AlgebraicError::Shape { name: "M", .. })
    ));
    assert!(matches!(
        AlgebraicSpectrum::new(&[1.0, 2.0], &rmat(&[&[0.0, 1.0], &[1.0, 0.0]]), &p),
        Err(AlgebraicError::NotSkew { i: 1, j: 2, .. })
    ));
    assert!(matches!(
        AlgebraicSpectrum::new(&[1.0, 2.0], &z2, &rmat(&[&[1.0, 0.5], &[0.4, 1.0]])),
        Err(AlgebraicError::NotSymmetric { i: 1, j: 2, .. })
    ));
    let mut pn = p.clone();
    pn[(0, 0)] = f64::INFINITY;
    assert!(matches!(
        AlgebraicSpectrum::new(&[1.0, 2.0], &z2, &pn),
        Err(AlgebraicError::NonFinite("P"))
    ));
    // Decoupled identical blocks: r = (λ − z)² for every λ.
    let e = AlgebraicSpectrum::new(&[1.0, 1.0], &z2, &z2).unwrap_err();
    assert!(matches!(e, AlgebraicError::RepeatedComponent { .. }), "{e}");
    // A window that is empty or NaN gives nothing, a NaN λ multiplicity 0.
    let sp = AlgebraicSpectrum::new(&[1.0, 2.0], &z2, &p).unwrap();
    assert!(sp.bands(1.0, -1.0).is_empty() && sp.bands(f64::NAN, 1.0).is_empty());
    assert!(sp.edges(f64::NAN, 1.0).is_empty());
    assert_eq!(sp.multiplicity(f64::NAN), 0);
}

/// Random tops, d = 2..=6: at every collision edge the QEP count just below and just above
/// (at δ = 1e-7 (ρ + |λ|), or a quarter of the distance to the next critical value) equals
/// the reported multiplicities; every edge changes the multiplicity by 2 (eigenvalue of P) or
/// 4 (collision of two positive roots z); below `lower_bound` the multiplicity is 0.
#[test]
fn random_tops_collision_edges_match_quadratic_eigenproblem() {
    let mut rng = ChaCha8Rng::seed_from_u64(314);
    for d in 2..=6 {
        let (mut checked, mut edges_seen) = (0, 0);
        for _ in 0..40 {
            let (j, m, p) = random_top(&mut rng, d);
            let sp = AlgebraicSpectrum::new(&j, &m, &p).unwrap();
            let crit = sp.critical_values(f64::NEG_INFINITY, f64::INFINITY);
            let low = sp.lower_bound();
            assert!(crit.iter().filter(|c| c.is_edge()).all(|c| c.lambda >= low));
            for k in 1..=10 {
                assert_eq!(sp.multiplicity(low - 0.5 * k as f64), 0);
            }
            for (i, e) in crit.iter().enumerate() {
                if !e.is_edge() {
                    continue;
                }
                edges_seen += 1;
                let change = e.mult_below.abs_diff(e.mult_above);
                match e.kind {
                    CriticalKind::EigenvalueOfP => assert_eq!(change, 2, "{e:?}"),
                    CriticalKind::Collision { z } => {
                        assert!(z > 0.0 && change == 4, "{e:?}");
                        let mut dl = 1e-7 * (10.0 + e.lambda.abs());
                        if i > 0 {
                            dl = dl.min(0.25 * (e.lambda - crit[i - 1].lambda));
                        }
                        if i + 1 < crit.len() {
                            dl = dl.min(0.25 * (crit[i + 1].lambda - e.lambda));
                        }
                        let below = qep_imaginary_count(&j, &m, &p, e.lambda - dl);
                        let above = qep_imaginary_count(&j, &m, &p, e.lambda + dl);
                        if let (Some(b), Some(a)) = (below, above) {
                            assert_eq!((b, a), (e.mult_below, e.mult_above), "d = {d}: {e:?}");
                            checked += 1;
                        }
                    }
                }
            }
        }
        eprintln!("d = {d}: {edges_seen} edges, {checked} collision edges confirmed by the QEP");
        assert!(checked >= 5);
    }
}

/// d = 5, 6 ("any d"): the same comparison with the quadratic eigenproblem as for d ≤ 4.
#[test]
fn random_tops_d5_d6_match_quadratic_eigenproblem() {
    let mut rng = ChaCha8Rng::seed_from_u64(2718);
    for d in 5..=6 {
        let mut compared = 0;
        for _ in 0..15 {
            let (j, m, p) = random_top(&mut rng, d);
            let sp = AlgebraicSpectrum::new(&j, &m, &p).unwrap();
            let pe = sp.eigenvalues_of_p();
            let (lo, hi) = (sp.lower_bound(), pe[d - 1] + 10.0);
            for _ in 0..40 {
                let lam = rng.gen_range(lo..hi);
                if let Some(n) = qep_imaginary_count(&j, &m, &p, lam) {
                    assert_eq!(sp.multiplicity(lam), n, "d = {d}, λ = {lam}");
                    compared += 1;
                }
            }
            check_band_list_on_grid(&sp, lo, hi, 1e-2);
        }
        assert!(compared >= 550);
    }
}

/// Equal moments of inertia (J_1 = J_2: the discriminant loses its top degree, the
/// interpolated coefficients above the true degree are dropped): still agrees with the QEP.
#[test]
fn equal_moments_of_inertia_match_quadratic_eigenproblem() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for jv in [
        vec![1.0, 1.0],
        vec![1.5, 1.5, 0.7],
        vec![2.0, 1.0, 2.0, 1.0],
    ] {
        let d = jv.len();
        for _ in 0..10 {
            let (_, m0, p) = random_top(&mut rng, d);
            // Rebuild M = JΩ + ΩJ for this J from the random Ω-like entries.
            let m = RMat::from_fn(d, d, |i, k| m0[(i, k)] * (jv[i] + jv[k]) / 2.0);
            let sp = AlgebraicSpectrum::new(&jv, &m, &p).unwrap();
            let (lo, hi) = (sp.lower_bound(), sp.eigenvalues_of_p()[d - 1] + 5.0);
            for _ in 0..30 {
                let lam = rng.gen_range(lo..hi);
                if let Some(n) = qep_imaginary_count(&jv, &m, &p, lam) {
                    assert_eq!(sp.multiplicity(lam), n, "J = {jv:?}, λ = {lam}");
                }
            }
            check_band_list_on_grid(&sp, lo, hi, 1e-2);
        }
    }
}

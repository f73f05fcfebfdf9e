//! Discrete spectra of confining matrix Schrödinger operators (Example 2, (pot2), (disc);
//! the scalar case C = cI of the 2×2 theorem; erratum E15).
//!
//! Tolerances: the rotated-frame matrix of (pot2) is exact, so its levels are limited only by
//! basis truncation (driven below 1e-11 by the solver's own tolerance) and rounding of the
//! symmetric eigen solver, ≈ ε‖A‖ ≈ 1e-13 for the ≈ 2·300 matrices used; 1e-10 leaves two
//! orders of margin and still fails for any wrong coefficient (those shift levels by O(1)).
//! Honesty checks compare the reported error with the actual error against the exact values.

use dressing::linalg::CMat;
use dressing::spectral::discrete::{
    galerkin_levels, lambda_min, oscillator_levels, oscillator_levels_with, DiscreteError,
    GalerkinOptions, Level,
};
use dressing::spectral::potential::{ExoticOscillator, PseudoMathieu};
use dressing::spectral::Potential;
use num_complex::Complex64;

/// (α, k, γ, ω₁ − ω₀) of the (pot2) cases checked.
const CASES: [(f64, f64, f64, f64); 4] = [
    (1.0, 0.5, 0.05, 0.0), // the figure's parameters
    (1.0, 3.0, 2.0, 0.0),  // erratum E15: λ_min(U) dips to −37
    (2.5, 1.0, -0.7, 0.9), // α ≠ 1, γ < 0, ω₁ ≠ ω₀
    (0.4, 1.5, 0.3, -1.3), // α < 1
];

fn osc(alpha: f64, k: f64, gamma: f64, dw: f64) -> ExoticOscillator {
    let omega0 = (gamma / alpha).atan();
    ExoticOscillator {
        alpha,
        k,
        omega0,
        omega1: omega0 + dw,
    }
}

/// diag(α²(x − a₁)² + b₁, α²(x − a₂)² + b₂): the reducible potential of the case C = cI.
struct DiagOscillator {
    alpha: f64,
    a: [f64; 2],
    b: [f64; 2],
}

impl Potential for DiagOscillator {
    fn dim(&self) -> usize {
        2
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        out.fill(Complex64::new(0.0, 0.0));
        for i in 0..2 {
            let y = x - self.a[i];
            out[(i, i)] = Complex64::new(self.alpha * self.alpha * y * y + self.b[i], 0.0);
        }
    }
    fn period(&self) -> Option<f64> {
        None
    }
    fn is_real(&self) -> bool {
        true
    }
    fn is_symmetric(&self) -> bool {
        true
    }
}

/// A scalar (1×1) potential from a closure.
struct Scalar<F: Fn(f64) -> f64 + Send + Sync>(F);

impl<F: Fn(f64) -> f64 + Send + Sync> Potential for Scalar<F> {
    fn dim(&self) -> usize {
        1
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        out[(0, 0)] = Complex64::new((self.0)(x), 0.0);
    }
    fn period(&self) -> Option<f64> {
        None
    }
    fn is_real(&self) -> bool {
        true
    }
    fn is_symmetric(&self) -> bool {
        true
    }
}

/// f(x)·I₂.
struct ScalarTimesI<F: Fn(f64) -> f64 + Send + Sync>(F);

impl<F: Fn(f64) -> f64 + Send + Sync> Potential for ScalarTimesI<F> {
    fn dim(&self) -> usize {
        2
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        let v = (self.0)(x);
        out.fill(Complex64::new(0.0, 0.0));
        out[(0, 0)] = Complex64::new(v, 0.0);
        out[(1, 1)] = Complex64::new(v, 0.0);
    }
    fn period(&self) -> Option<f64> {
        None
    }
    fn is_real(&self) -> bool {
        true
    }
    fn is_symmetric(&self) -> bool {
        true
    }
}

/// Checks `levels` against exact (value, multiplicity) pairs: multiplicities equal, values
/// within `tol`, and the reported error bounds the actual error (honesty).
fn check_levels(levels: &[Level], exact: &[(f64, usize)], tol: f64, what: &str) -> f64 {
    assert_eq!(levels.len(), exact.len(), "{what}: number of levels");
    let mut worst: f64 = 0.0;
    for (n, (l, &(e, mult))) in levels.iter().zip(exact).enumerate() {
        let err = (l.lambda - e).abs();
        worst = worst.max(err);
        assert_eq!(l.multiplicity, mult, "{what}: level {n} = {l:?}, exact {e}");
        assert!(
            err <= tol,
            "{what}: level {n}: {} vs {e} (err {err:e})",
            l.lambda
        );
        assert!(
            err <= l.error,
            "{what}: level {n}: actual error {err:e} above the reported {:e}",
            l.error
        );
    }
    worst
}

/// Exact levels of diag(α²(x − a_i)² + b_i): α(2n + 1) + b_i merged when they coincide.
fn diag_exact(alpha: f64, b: [f64; 2], count: usize) -> Vec<(f64, usize)> {
    let mut all: Vec<f64> = (0..2 * count)
        .flat_map(|n| b.iter().map(move |bi| alpha * (2 * n + 1) as f64 + bi))
        .collect();
    all.sort_by(|x, y| x.partial_cmp(y).unwrap());
    let mut out: Vec<(f64, usize)> = Vec::new();
    for v in all {
        match out.last_mut() {
            Some((w, m)) if (v - *w).abs() < 1e-14 * v.abs().max(1.0) => *m += 1,
            _ => out.push((v, 1)),
        }
    }
    out.truncate(count);
    out
}

#[test]
fn pot2_rotated_frame_levels_are_2n_alpha_double() {
    for &(a, k, g, dw) in &CASES {
        let o = osc(a, k, g, dw);
        let levels = oscillator_levels(&o, 12).unwrap();
        let exact: Vec<(f64, usize)> = (0..12).map(|n| (2.0 * n as f64 * a, 2)).collect();
        let worst = check_levels(&levels, &exact, 1e-10, &format!("rotated {a} {k} {g}"));
        let est = levels.iter().map(|l| l.error).fold(0.0, f64::max);
        println!("rotated α={a} k={k} γ={g}: max |λ − 2nα| = {worst:.1e}, max est {est:.1e}");
    }
}

#[test]
fn errata15_case_has_deep_negative_well() {
    // U of (pot2) with α = 1, k = 3, γ = 2: λ_min(U) = x² + 8 − 6√5|x|, minimum −37 at
    // |x| = 3√5; the spectrum is still {2nα} (checked above).
    let o = osc(1.0, 3.0, 2.0, 0.0);
    let mut m = f64::INFINITY;
    for i in 0..=20000 {
        let x = -10.0 + 1e-3 * i as f64;
        m = m.min(lambda_min(&o, x).unwrap());
    }
    assert!((m + 37.0).abs() < 1e-4, "min λ_min(U) = {m}");
}

#[test]
fn scalar_oscillator_k0_and_alpha2x2_minus_alpha() {
    // k = 0: (pot2) is (α²x² − α)I, levels 2nα double, by both routes.
    let o = osc(1.7, 0.0, 0.4, 0.0);
    let exact: Vec<(f64, usize)> = (0..11).map(|n| (2.0 * n as f64 * 1.7, 2)).collect();
    check_levels(
        &oscillator_levels(&o, 11).unwrap(),
        &exact,
        1e-10,
        "k=0 rotated",
    );
    let u = ScalarTimesI(|x: f64| 1.7 * 1.7 * x * x - 1.7);
    let l = galerkin_levels(&u, 11, &GalerkinOptions::default()).unwrap();
    check_levels(&l, &exact, 1e-10, "(α²x² − α)I galerkin");
    // 1×1: α²x² − α, levels 2nα simple.
    let s = Scalar(|x: f64| 1.7 * 1.7 * x * x - 1.7);
    let l = galerkin_levels(&s, 11, &GalerkinOptions::default()).unwrap();
    let exact: Vec<(f64, usize)> = (0..11).map(|n| (2.0 * n as f64 * 1.7, 1)).collect();
    check_levels(&l, &exact, 1e-10, "scalar α²x² − α");
}

#[test]
fn diagonal_case_c_scalar_multiplicities() {
    let alpha = 1.3;
    let a = [-0.8, 1.1];
    let opts = GalerkinOptions::default();
    // Generic b: two interlaced ladders, all levels simple.
    // Coinciding ladders (b₂ = b₁ + 2α): lowest simple, all others double.
    // b₂ = b₁ exactly: all double. b₂ = b₁ + 2α + 1e-6: resolved, all simple (the clustering
    // rule follows the ~1e-12 error estimates, not a fixed threshold).
    for (b, label) in [
        ([0.2, 0.9], "generic"),
        ([0.2, 0.2 + 2.0 * alpha], "coinciding, shifted by one"),
        ([-0.4, -0.4], "coinciding"),
        ([0.2, 0.2 + 2.0 * alpha + 1e-6], "split by 1e-6"),
    ] {
        let u = DiagOscillator { alpha, a, b };
        let l = galerkin_levels(&u, 10, &opts).unwrap();
        let exact = diag_exact(alpha, b, 10);
        let worst = check_levels(&l, &exact, 1e-10, label);
        let mults: Vec<usize> = l.iter().map(|l| l.multiplicity).collect();
        println!("diag {label}: mults {mults:?}, max err {worst:.1e}");
    }
}

#[test]
fn galerkin_route_agrees_with_rotated_frame_and_is_honest() {
    for &(a, k, g, dw) in &CASES {
        let o = osc(a, k, g, dw);
        let rot = oscillator_levels(&o, 12).unwrap();
        let opts = GalerkinOptions {
            tol: 1e-9,
            ..Default::default()
        };
        let gal = galerkin_levels(&o, 12, &opts).unwrap();
        let exact: Vec<(f64, usize)> = (0..12).map(|n| (2.0 * n as f64 * a, 2)).collect();
        // 1e-9·max(1, λ) is the requested tolerance, λ ≤ 22α.
        let worst = check_levels(&gal, &exact, 1e-9 * 22.0 * a.max(1.0), "galerkin");
        for (r, q) in rot.iter().zip(&gal) {
            assert!(
                (r.lambda - q.lambda).abs() <= r.error + q.error,
                "{r:?} vs {q:?}"
            );
        }
        let est = gal.iter().map(|l| l.error).fold(0.0, f64::max);
        println!("galerkin α={a} k={k} γ={g}: max |λ − 2nα| = {worst:.1e}, max est {est:.1e}");
    }
}

#[test]
fn quartic_anharmonic_oscillator() {
    // −D² + x⁴: reference values from the committed mpmath script
    // tests/data/spectral/quartic.py (50-digit Rayleigh–Ritz, two basis sizes agreeing to
    // 1e-20); exercises the quadrature beyond quadratic U.
    let u = Scalar(|x: f64| x.powi(4));
    let l = galerkin_levels(&u, 3, &GalerkinOptions::default()).unwrap();
    let text = include_str!("data/spectral/quartic.txt");
    let exact: Vec<(f64, usize)> = text
        .lines()
        .map(|v| (v.trim().parse::<f64>().unwrap(), 1))
        .collect();
    assert_eq!(exact.len(), 3);
    check_levels(&l, &exact, 1e-10, "x⁴");
}

#[test]
fn non_confining_potentials_are_refused() {
    let opts = GalerkinOptions::default();
    let inverted = ScalarTimesI(|x: f64| -x * x);
    let constant = ScalarTimesI(|_x: f64| 3.0);
    let one_sided = Scalar(|x: f64| x);
    let mathieu = PseudoMathieu { a: 1.5 };
    let cases: [(&dyn Potential, &str); 4] = [
        (&inverted, "−x² I"),
        (&constant, "3 I"),
        (&one_sided, "x"),
        (&mathieu, "pseudo-Mathieu"),
    ];
    for (u, name) in cases {
        match galerkin_levels(u, 3, &opts) {
            Err(DiscreteError::NotConfining { .. }) => {}
            other => panic!("{name}: expected NotConfining, got {other:?}"),
        }
    }
}

#[test]
fn bad_input_gives_typed_errors() {
    let o = osc(1.0, 0.5, 0.05, 0.0);
    assert_eq!(oscillator_levels(&o, 0), Err(DiscreteError::ZeroCount));
    let zero_alpha = ExoticOscillator { alpha: 0.0, ..o };
    assert!(matches!(
        oscillator_levels(&zero_alpha, 3),
        Err(DiscreteError::InvalidParameter { name: "alpha", .. })
    ));
    let bad_w = ExoticOscillator { omega0: 2.0, ..o };
    assert!(matches!(
        oscillator_levels(&bad_w, 3),
        Err(DiscreteError::InvalidParameter { name: "omega0", .. })
    ));
    let nan_k = ExoticOscillator { k: f64::NAN, ..o };
    assert!(matches!(
        oscillator_levels(&nan_k, 3),
        Err(DiscreteError::InvalidParameter { name: "k", .. })
    ));
    let neg_sigma = GalerkinOptions {
        sigma: Some(-1.0),
        ..Default::default()
    };
    assert!(matches!(
        oscillator_levels_with(&o, 3, &neg_sigma),
        Err(DiscreteError::InvalidParameter { name: "sigma", .. })
    ));
    // Non-finite potential values.
    let nan_u = Scalar(|x: f64| if x > 100.0 { f64::NAN } else { x * x });
    assert!(matches!(
        galerkin_levels(&nan_u, 3, &GalerkinOptions::default()),
        Err(DiscreteError::NonFinite { .. })
    ));
    // Too small a basis for the hard (erratum E15) case in the unrotated frame: NotConverged.
    let hard = osc(1.0, 3.0, 2.0, 0.0);
    let small = GalerkinOptions {
        n_basis: Some(40),
        max_basis: 60,
        ..Default::default()
    };
    assert!(matches!(
        galerkin_levels(&hard, 5, &small),
        Err(DiscreteError::NotConverged { .. })
    ));
}

/// A complex (non-real) potential and a non-symmetric one are refused.
struct Complexish(bool);

impl Potential for Complexish {
    fn dim(&self) -> usize {
        2
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        out.fill(Complex64::new(0.0, 0.0));
        out[(0, 0)] = Complex64::new(x * x, 0.0);
        out[(1, 1)] = Complex64::new(x * x, 0.0);
        if self.0 {
            out[(0, 1)] = Complex64::new(0.0, 1.0);
            out[(1, 0)] = Complex64::new(0.0, -1.0);
        } else {
            out[(0, 1)] = Complex64::new(1.0, 0.0);
        }
    }
    fn period(&self) -> Option<f64> {
        None
    }
    fn is_real(&self) -> bool {
        true // lies: the sampled values are checked too
    }
    fn is_symmetric(&self) -> bool {
        true
    }
}

#[test]
fn non_real_symmetric_refused() {
    for c in [true, false] {
        assert!(matches!(
            galerkin_levels(&Complexish(c), 3, &GalerkinOptions::default()),
            Err(DiscreteError::NotRealSymmetric { .. })
        ));
    }
}

/// Asking for more levels than the largest basis resolves is a clear error naming the limit.
#[test]
fn too_many_levels_are_refused_with_the_limit() {
    use dressing::spectral::discrete::{galerkin_levels, DiscreteError, GalerkinOptions};
    use dressing::spectral::potential::ExoticOscillator;
    let osc = ExoticOscillator {
        alpha: 1.0,
        k: 0.5,
        omega0: 0.0,
        omega1: 0.0,
    };
    let o = GalerkinOptions::default();
    let e = galerkin_levels(&osc, 100_000, &o).unwrap_err();
    assert!(
        matches!(e, DiscreteError::TooManyLevels { max_count: 140, .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("at most 140"), "{e}");
    // the limit is sharp: 141 is refused (140 runs, in about 15 s)
    assert!(matches!(
        galerkin_levels(&osc, 141, &o),
        Err(DiscreteError::TooManyLevels { .. })
    ));
}

//! The data of the pictures of one's own problem (`dressing::pictures`), checked against
//! independent truths: the characteristic equation (chareq) for the exponents of the
//! pseudo-Mathieu potential (A), the Hermitian eigenvalues of (spectop) for the roots of the
//! algebraic route, the stored potential of the 2-D top, closed-form Hermite functions and a
//! finite-difference residual of L for the eigenfunctions, and the poles of a Painlevé run.

use dressing::exact::example2;
use dressing::linalg::CMat;
use dressing::pictures::{
    join_sorted, levels_picture, run_picture, spectrum_picture, top_potential,
};
use dressing::spectral::algebraic::curve_lambdas;
use dressing::spectral::discrete::eigenfunctions;
use dressing::spectral::potential::{ExoticOscillator, PseudoMathieu};
use dressing::spectral::solution::SolutionPotential;
use dressing::spectral::spectrum::{spectrum, Route, SpectrumOptions};
use dressing::spectral::Potential;
use dressing::{PotentialSpec, RunSettings, System};
use std::sync::Arc;

fn problem(text: &str) -> dressing::Problem {
    dressing::problem::from_toml(text).expect("a valid example")
}

fn potential_system(u: Arc<dyn Potential>, oscillator: Option<ExoticOscillator>) -> System {
    System::Potential(PotentialSpec {
        potential: u,
        description: "test".into(),
        oscillator,
    })
}

#[test]
fn pseudo_mathieu_exponents_solve_chareq() {
    let a = 3.0;
    let sys = potential_system(Arc::new(PseudoMathieu { a }), None);
    let window = (-3.0, 16.0);
    let rep = spectrum(&sys, Some(window), None, &SpectrumOptions::default()).unwrap();
    let pic = spectrum_picture(&sys, &rep, window, 801).unwrap();
    assert_eq!(pic.route, Route::Floquet);
    // the multiplicity on the grid is that of the closed-form bands (chareq)
    let bands = example2::bands(a).unwrap();
    for (&l, &m) in pic.lambdas.iter().zip(&pic.multiplicity) {
        let exact = bands
            .iter()
            .find(|b| l > b.lo && l < b.hi)
            .map_or(0, |b| b.multiplicity);
        // (the grid may fall on an edge, where either side is right)
        let near_edge = bands
            .iter()
            .any(|b| (l - b.lo).abs() < 1e-9 || (l - b.hi).abs() < 1e-9);
        assert!(m == exact || near_edge, "λ = {l}: {m} vs {exact}");
    }
    // φ = R(x)ψ with R(π) = −I: τ = −e^{iπρ}, so a quasi-momentum q = Im κ is ρ − 1 modulo
    // 2 for a real root ρ of (chareq). The multipliers carry ~1e-13 (window monodromy,
    // ‖M‖ ≤ 1e2 here), so q is good to ~1e-13 and the residual, |∂ρ chareq| ≤ 4|ρ|³ +
    // 4(|λ| + 1)|ρ| ≤ 1e3 times that, is below 1e-9 of 1 + λ² + ρ⁴ with a wide margin (a wrong
    // exponent misses by O(1)).
    let mut n = 0;
    for piece in &pic.quasi_momenta {
        for &(l, q) in piece {
            let best = (-4..=4)
                .map(|k| {
                    let rho = q + (2 * k + 1) as f64;
                    example2::chareq(a, rho.into(), l.into()).norm() / (1.0 + l * l + rho.powi(4))
                })
                .fold(f64::INFINITY, f64::min);
            assert!(best < 1e-9, "λ = {l}, q = {q}: residual {best:e}");
            n += 1;
        }
    }
    assert!(n > 1000, "only {n} points on the curves");
    // inside a band every bounded exponent is on a curve: the count of values per λ is the
    // multiplicity, so the curves break exactly at the edges
    for e in &pic.edges {
        for piece in &pic.quasi_momenta {
            let (x0, x1) = (piece[0].0, piece[piece.len() - 1].0);
            assert!(
                !(x0 < e.lambda - 0.05 && x1 > e.lambda + 0.05),
                "a curve runs across the edge {}",
                e.lambda
            );
        }
    }
    // growth rates: 2d = 4 of them at every λ, real parts of κ come in ± pairs
    for (ex, l) in pic.exponents.iter().zip(&pic.lambdas) {
        assert_eq!(ex.len(), 4);
        let sum: f64 = ex.iter().map(|z| z.re).sum();
        // det M = 1: Σ ln|τ| = 0 up to the multipliers' error over T = π
        assert!(sum.abs() < 1e-9, "λ = {l}: Σ Re κ = {sum:e}");
    }
    assert_eq!(
        pic.closed_gaps.len(),
        rep.bands.as_ref().unwrap().closed_gaps.len()
    );
    assert!(
        !pic.closed_gaps.is_empty(),
        "(A) with A = 3 has closed gaps"
    );
    // the potential over one period: U₁₁ = A cos 2x, U₁₂ = A sin 2x
    let p = &pic.potential;
    assert_eq!(p.period, Some(std::f64::consts::PI));
    for (k, &x) in p.xs.iter().enumerate() {
        assert!((p.entries[0].re[k] - a * (2.0 * x).cos()).abs() < 1e-14);
        assert!((p.entries[1].re[k] - a * (2.0 * x).sin()).abs() < 1e-14);
    }
    assert!(p.entries.iter().all(|e| e.im.is_none()));
}

#[test]
fn top3d_roots_lie_on_the_hermitian_curve() {
    let prob = problem(include_str!("../../../examples/top-3d.toml"));
    let window = (-15.0, 50.0);
    let rep = spectrum(
        &prob.system,
        Some(window),
        None,
        &SpectrumOptions::default(),
    )
    .unwrap();
    let pic = spectrum_picture(&prob.system, &rep, window, 651).unwrap();
    assert_eq!(pic.route, Route::Algebraic);
    let System::Top(top, state) = &prob.system else {
        panic!("a top")
    };
    // every (λ, y) with μ = iy a root of the polynomial r(y²; λ) (companion-matrix roots)
    // must have λ an eigenvalue of the Hermitian H(y) = P + y²J² + iyM (symmetric QR), an
    // independent algorithm. A simple root z carries ~ε·cond ≈ 1e-12 relative; at a fold
    // (double root) √ε ≈ 1e-8, and y = √z moves λ(y) by |dλ/dy|·δy ≲ 2|y|J²·δz/(2|y|) ≈
    // 9·1e-8·scale; 1e-5·(1 + |λ|) leaves margin and a wrong root misses by O(1).
    let mut n = 0;
    for piece in &pic.quasi_momenta {
        for &(l, y) in piece {
            let ls = curve_lambdas(top, state, y);
            let best = ls
                .iter()
                .map(|v| (v - l).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(best < 1e-5 * (1.0 + l.abs()), "λ = {l}, y = {y}: {best:e}");
            n += 1;
        }
    }
    assert!(n > 1000, "only {n} points");
    // the bands drawn are the algebraic route's, with the edges' kinds
    let alg = rep.algebraic.as_ref().unwrap();
    assert_eq!(pic.bands, alg.bands);
    assert_eq!(pic.edges.len(), alg.edges.len());
    // the quasi-periodic potential S U S⁻¹ is symmetric (Theorem 4): the sampler stores the
    // mean of the triangles, so check its diagonal against U = Ω² − Ω' + P at x = 0
    let p = &pic.potential;
    assert_eq!(p.period, None);
    assert_eq!(p.entries.len(), 6);
    let t = dressing::Top::new(top.j().to_vec(), false).unwrap();
    let ds = t.derivative(state);
    let u0 = &state.omega * &state.omega - &ds.omega + &state.p;
    for e in &p.entries {
        if e.i == e.j {
            let v = u0[(e.i - 1, e.i - 1)];
            assert!(
                (e.re[0] - v).abs() < 1e-12 * (1.0 + v.abs()),
                "{} {}",
                e.re[0],
                v
            );
        }
    }
}

#[test]
fn top_potential_matches_the_stored_solution() {
    // the 2-D top is periodic: the sampler (its own DOP853 run from x = 0) and the stored
    // dense solution of SolutionPotential (a separate run) agree to their tolerances
    // (rtol 1e-12 and the period search's 1e-8 on the closing of the orbit: the potential
    // is compared inside the first period, before that matters, to 1e-8 of its size)
    let prob = problem(include_str!("../../../examples/top-2d.toml"));
    let System::Top(top, state) = &prob.system else {
        panic!("a top")
    };
    let sp = SolutionPotential::from_top(top, state, 1e4).unwrap();
    let t = sp.found_period().unwrap();
    let samples = top_potential(top, state, t, 50).unwrap();
    let mut worst = 0.0f64;
    let mut scale = 0.0f64;
    let mut buf = CMat::zeros(2, 2);
    for (k, &x) in samples.xs.iter().enumerate() {
        sp.eval_into(x, &mut buf);
        for e in &samples.entries {
            let v = buf[(e.i - 1, e.j - 1)].re;
            worst = worst.max((e.re[k] - v).abs());
            scale = scale.max(v.abs());
        }
    }
    assert!(worst < 1e-8 * scale, "{worst:e} of {scale}");
}

#[test]
fn curves_break_where_the_count_changes_or_jumps() {
    let xs: Vec<f64> = (0..10).map(|i| i as f64).collect();
    let values: Vec<Vec<f64>> = xs
        .iter()
        .map(|&x| {
            if x < 4.0 {
                vec![x]
            } else if x < 7.0 {
                vec![-x, x]
            } else {
                vec![100.0 + x, 200.0]
            }
        })
        .collect();
    let pieces = join_sorted(&xs, &values);
    // [0..4) one curve; [4..7) two; [7..10) two (the count is the same at 6 → 7 but the
    // values jump by more than a quarter of the range)
    assert_eq!(pieces.len(), 5, "{pieces:?}");
    assert_eq!(
        pieces[0],
        vec![(0.0, 0.0), (1.0, 1.0), (2.0, 2.0), (3.0, 3.0)]
    );
    assert!(pieces
        .iter()
        .all(|p| p.windows(2).all(|w| w[1].0 - w[0].0 == 1.0)));
}

#[test]
fn painleve_run_breaks_at_its_poles() {
    let prob = problem(include_str!("../../../examples/chain-painleve-b.toml"));
    let run = dressing::simulate(
        &prob,
        &RunSettings {
            past_poles: Some(true),
            ..Default::default()
        },
    )
    .unwrap();
    let pic = run_picture(&run);
    let xs = &run.trajectory.xs;
    assert!(pic.poles.len() >= 2, "{:?}", pic.poles);
    assert_eq!(pic.stretches.len(), pic.poles.len() + 1);
    // the stretches cover the output points in order, and each pole lies between two
    let mut next = 0;
    for (k, s) in pic.stretches.iter().enumerate() {
        assert_eq!(s.start, next);
        next = s.end;
        if k < pic.poles.len() {
            let p = pic.poles[k];
            assert!(
                xs[s.end - 1] < p && p < xs[s.end],
                "pole {p} not between stretches"
            );
        }
    }
    assert_eq!(next, xs.len());
    // the state grows towards each pole: its last point before the pole is larger than the
    // middle of the stretch (an unrelated break would not be)
    let norm = |i: usize| {
        run.trajectory.states[i]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
    };
    for s in &pic.stretches[..pic.poles.len()] {
        let mid = (s.start + s.end) / 2;
        assert!(
            norm(s.end - 1) > 2.0 * norm(mid),
            "no growth before the break"
        );
    }
    // the drift starts at zero and the invariants hold past the poles: rtol 1e-12 along the
    // real stretches, but near a pole the terms of an invariant grow to about detect_norm
    // = 1e6 times their size at the start while its value stays O(1), so each approach can
    // cost ~1e-12·1e6 = 1e-6 of it by cancellation; four poles, 1e-4
    assert_eq!(pic.drift.len(), run.trajectory.initial.len());
    for d in &pic.drift {
        assert_eq!(d[0], 0.0);
        assert!(d.iter().all(|v| *v < 1e-4), "{d:?}");
    }
    assert_eq!(pic.stopped_at, None);
}

#[test]
fn stopped_run_is_marked() {
    let prob = problem(include_str!("../../../examples/chain-painleve-b.toml"));
    let run = dressing::simulate(
        &prob,
        &RunSettings {
            past_poles: Some(false),
            ..Default::default()
        },
    )
    .unwrap();
    let pic = run_picture(&run);
    assert!(pic.poles.is_empty());
    assert_eq!(pic.stretches.len(), 1);
    // the example's comment: the first pole is at x ≈ 1.825
    let x = pic.stopped_at.expect("the run stops at the first pole");
    assert!((x - 1.825).abs() < 0.01, "{x}");
}

#[test]
fn harmonic_eigenfunctions_are_hermite_functions() {
    // the scalar harmonic oscillator −D² + x²: levels 2n + 1, eigenfunctions the Hermite
    // functions, in closed form below
    let prob = problem("[potential]\nU = [[\"x^2\"]]\n");
    let System::Potential(spec) = &prob.system else {
        panic!("a potential")
    };
    let xs: Vec<f64> = (0..=160).map(|i| -8.0 + 0.1 * i as f64).collect();
    let ef = eigenfunctions(spec, 4, &xs).unwrap();
    let c = std::f64::consts::PI.powf(-0.25);
    let exact = |n: usize, x: f64| -> f64 {
        let g = c * (-0.5 * x * x).exp();
        match n {
            0 => g,
            1 => std::f64::consts::SQRT_2 * x * g,
            2 => (2.0 * x * x - 1.0) / std::f64::consts::SQRT_2 * g,
            _ => (2.0 * x * x * x - 3.0 * x) / 3f64.sqrt() * g,
        }
    };
    assert_eq!(ef.functions.len(), 4);
    for (n, f) in ef.functions.iter().enumerate() {
        assert_eq!(f.level, n);
        assert!((f.lambda - (2 * n + 1) as f64).abs() < 1e-10);
        // up to the sign of an eigenvector; the Galerkin basis contains the exact functions
        // (σ = 1 is optimal), so only rounding of the eigenvectors, ~1e-13, remains: 1e-9
        let dot: f64 = xs
            .iter()
            .enumerate()
            .map(|(i, &x)| f.components[0][i] * exact(n, x))
            .sum();
        let s = dot.signum();
        let err = xs
            .iter()
            .enumerate()
            .map(|(i, &x)| (f.components[0][i] - s * exact(n, x)).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-9, "n = {n}: {err:e}");
    }
}

#[test]
fn oscillator_eigenfunctions_solve_the_equation() {
    // (pot2) with the figure's parameters: the eigenfunctions come from the rotated frame,
    // turned back by Rot(χ/2); apply L = −D² + U by central differences (step h = 1e-3:
    // truncation h²/12·|ψ''''| ≲ 1e-7·(1 + λ)², rounding ε/h² ≈ 2e-10) and compare with λψ
    let osc = ExoticOscillator {
        alpha: 1.0,
        k: 0.5,
        omega0: 0.05f64.atan(),
        omega1: 0.05f64.atan(),
    };
    let spec = PotentialSpec {
        potential: Arc::new(osc),
        description: "(pot2)".into(),
        oscillator: Some(osc),
    };
    let h = 1e-3;
    let base: Vec<f64> = (0..=120).map(|i| -6.0 + 0.1 * i as f64).collect();
    let mut xs = Vec::new();
    for &x in &base {
        xs.extend([x - h, x, x + h]);
    }
    let ef = eigenfunctions(&spec, 3, &xs).unwrap();
    // levels 0, 2, 4 (disc), each double: six functions
    assert_eq!(ef.functions.len(), 6);
    let mut buf = CMat::zeros(2, 2);
    for f in &ef.functions {
        let mut worst = 0.0f64;
        let mut size = 0.0f64;
        for (b, &x) in base.iter().enumerate() {
            osc.eval_into(x, &mut buf);
            for c in 0..2 {
                let (m, z, p) = (
                    f.components[c][3 * b],
                    f.components[c][3 * b + 1],
                    f.components[c][3 * b + 2],
                );
                let lap = (p - 2.0 * z + m) / (h * h);
                let upsi: f64 = (0..2)
                    .map(|j| buf[(c, j)].re * f.components[j][3 * b + 1])
                    .sum();
                worst = worst.max((-lap + upsi - f.lambda * z).abs());
                size = size.max(z.abs());
            }
        }
        assert!(
            worst < 1e-5 * size,
            "λ = {}: residual {worst:e} of {size}",
            f.lambda
        );
    }
    // orthonormal: trapezoid sums on the 0.1 grid of these Gaussian-decaying functions are
    // spectrally accurate, ~1e-12
    for (i, f) in ef.functions.iter().enumerate() {
        for (j, g) in ef.functions.iter().enumerate() {
            let s: f64 = (0..base.len())
                .map(|b| {
                    (0..2)
                        .map(|c| f.components[c][3 * b + 1] * g.components[c][3 * b + 1])
                        .sum::<f64>()
                })
                .sum::<f64>()
                * 0.1;
            let want = if i == j { 1.0 } else { 0.0 };
            assert!((s - want).abs() < 1e-8, "⟨{i}, {j}⟩ = {s}");
        }
    }
}

#[test]
fn levels_picture_covers_the_wells() {
    let prob = problem(include_str!(
        "../../../examples/potential-user-confining.toml"
    ));
    let System::Potential(spec) = &prob.system else {
        panic!("a potential")
    };
    let pic = levels_picture(spec, 8, 4, 600).unwrap();
    let (levels, _) = dressing::levels(spec, 8).unwrap();
    assert_eq!(pic.levels.levels, levels);
    assert_eq!(pic.levels.functions.len(), 4);
    let xs = &pic.levels.xs;
    // the highest level is above the lowest well inside the region and below it at both
    // ends (the eigenfunctions have decayed there)
    let top = levels.last().unwrap().lambda;
    assert!(pic.wells[0][0] > top && pic.wells[0][xs.len() - 1] > top);
    assert!(pic.wells[0].iter().any(|w| *w < top));
    for f in &pic.levels.functions {
        let peak = f
            .components
            .iter()
            .flatten()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        for c in &f.components {
            assert!(c[0].abs() < 1e-3 * peak && c[xs.len() - 1].abs() < 1e-3 * peak);
        }
    }
}

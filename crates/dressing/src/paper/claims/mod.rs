//! The paper's checkable claims, recomputed: each with the equation it checks, the value
//! the paper (or its closed form) gives, the value computed by an independent numerical route
//! (band functions of Hill matrices, Floquet monodromies, Hermite–Galerkin levels, the
//! algebraic route of Theorem 4, DOP853), and a tolerance argued from the methods' errors.
//! `dressing reproduce` renders them; the Python package returns them as data.

use crate::chain::{Chain, ChainState};
use crate::exact::example1::{top3d, BandFormula, Top2d};
use crate::exact::example2::{self, disc_levels, OscillatorChain};
use crate::exact::example3::{Soliton, SolitonBranch};
use crate::lax::{
    chain_invariants, top_invariants, BlockLax, Invariant, LaxMatrix, NovikovCommutator,
};
use crate::linalg::CMat;
use crate::ode::magnus::MagnusOrder;
use crate::ode::{Control, Dop853, Dop853Options};
use crate::painleve::{
    continue_past_poles, semicircle_detour, semicircle_detour_lower, CaseA, CaseB,
    ContinuationOptions,
};
use crate::spectral::algebraic::AlgebraicSpectrum;
use crate::spectral::bands::{band_structure, BandOptions, BandStructure, EdgeKind};
use crate::spectral::discrete::oscillator_levels;
use crate::spectral::floquet::Monodromy;
use crate::spectral::potential::PseudoMathieu;
use crate::spectral::solution::SolutionPotential;
use crate::spectral::Potential;
use num_complex::Complex64;

/// A value of a claim: a number or a list of numbers.
#[derive(Debug, Clone, PartialEq)]
pub enum ClaimValue {
    /// One number.
    Number(f64),
    /// A list of numbers (edges, levels, multiplicities).
    List(Vec<f64>),
}

/// One claim of the paper, recomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// A stable identifier.
    pub id: &'static str,
    /// The part of the paper ([`SECTIONS`]).
    pub section: &'static str,
    /// The equation label or theorem it checks.
    pub label: &'static str,
    /// The claim in words.
    pub statement: String,
    /// What the paper (or its closed form) says.
    pub expected: ClaimValue,
    /// What was computed.
    pub computed: ClaimValue,
    /// The error measure.
    pub error: f64,
    /// The tolerance, argued from the methods' errors.
    pub tolerance: f64,
}

impl Claim {
    /// Whether the computed value agrees within the tolerance (a NaN error fails).
    pub fn pass(&self) -> bool {
        self.error.is_finite() && self.error <= self.tolerance
    }
}

/// A part of the paper in the report.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Section {
    /// Key (as in [`Claim::section`]).
    pub key: &'static str,
    /// Title.
    pub title: &'static str,
    /// The figures shown there (names of [`crate::paper`]'s figures).
    pub figures: &'static [&'static str],
}

/// A claim that could not be computed: which step, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{step}: {message}")]
pub struct PaperError {
    /// The computation that failed.
    pub step: String,
    /// Why.
    pub message: String,
}

/// The sections of the report, in order.
pub const SECTIONS: [Section; 10] = [
    Section {
        key: "example1-2d",
        title: "Example 1: the 2-D top and its band spectrum",
        figures: &["top2d-curves"],
    },
    Section {
        key: "example1-3d",
        title: "Example 1: the 3-D top, multiplicity above spec P",
        figures: &["top3d-curves"],
    },
    Section {
        key: "theorem2",
        title: "Theorem 2: the top as a chain, and its body frame",
        figures: &[],
    },
    Section {
        key: "theorem4",
        title: "Theorem 4: Floquet and algebraic multiplicities",
        figures: &[],
    },
    Section {
        key: "example2-mathieu",
        title: "Example 2: the pseudo-Mathieu potential (α = 0)",
        figures: &["pseudo-mathieu"],
    },
    Section {
        key: "example2-oscillator",
        title: "Example 2: the matrix oscillator (α ≠ 0)",
        figures: &["oscillator-potential", "oscillator-phieq"],
    },
    Section {
        key: "example3",
        title: "Example 3: the matrix soliton",
        figures: &[],
    },
    Section {
        key: "chain",
        title: "The matrix dressing chain (fbtop) and its invariants",
        figures: &[],
    },
    Section {
        key: "painleve",
        title: "The 2×2 Painlevé reductions",
        figures: &[],
    },
    Section {
        key: "kdv",
        title: "Section 8: the matrix KdV hierarchy and the Novikov equations",
        figures: &["kdv-top2d"],
    },
];

/// One group of claims: appends its claims.
type Step = fn(&mut Vec<Claim>) -> Result<(), PaperError>;

mod curves;
pub(crate) mod kdv;
mod lagrangian;
mod lattice;
mod theorem3;

const STEPS: [Step; 16] = [
    pseudo_mathieu_claims,
    top2d_claims,
    theorem2_claims,
    theorem4_claims,
    top3d_claims,
    oscillator_claims,
    soliton_claims,
    chain_claims,
    genus_claims,
    commuting_claims,
    reduction_claims,
    lagrangian::lagrangian_claims,
    curves::curve_claims,
    lattice::lattice_claims,
    theorem3::theorem3_claims,
    kdv::kdv_claims,
];

/// Every claim, recomputed (about a second in release mode); `progress(done, total)` is
/// called after each group.
pub fn claims_with_progress(progress: &dyn Fn(usize, usize)) -> Result<Vec<Claim>, PaperError> {
    let mut claims = Vec::new();
    for (k, f) in STEPS.iter().enumerate() {
        progress(k, STEPS.len());
        f(&mut claims)?;
    }
    progress(STEPS.len(), STEPS.len());
    Ok(claims)
}

/// Every claim, recomputed.
pub fn claims() -> Result<Vec<Claim>, PaperError> {
    claims_with_progress(&|_, _| {})
}

fn lib_err(what: &str, e: impl std::fmt::Display) -> PaperError {
    PaperError {
        step: what.to_string(),
        message: e.to_string(),
    }
}

fn nums(v: &[f64]) -> ClaimValue {
    ClaimValue::List(v.to_vec())
}

/// Largest |a_i − b_i|; infinite when the lengths differ (a missing or extra edge fails).
fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    if a.len() != b.len() {
        return f64::INFINITY;
    }
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, crate::linalg::nan_max)
}

fn floquet(
    u: &dyn Potential,
    lo: f64,
    hi: f64,
    tol: f64,
) -> Result<(Monodromy, BandStructure), PaperError> {
    let (mono, _) = Monodromy::converged(u, MagnusOrder::Six, &[lo, hi], tol)
        .map_err(|e| lib_err("monodromy", e))?;
    let bs = band_structure(u, lo, hi, &BandOptions::default())
        .map_err(|e| lib_err("band structure", e))?;
    Ok((mono, bs))
}

fn pseudo_mathieu_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    let (lo, hi) = (-4.0, 16.0);
    for (a, id) in [(1.0, "pm-edges-a1"), (3.0, "pm-edges-a3")] {
        let u = PseudoMathieu { a };
        let (_, bs) = floquet(&u, lo, hi, 1e-14)?;
        let want: Vec<f64> = example2::edges(a)
            .map_err(|e| lib_err("edges", e))?
            .into_iter()
            .map(|(l, _)| l)
            .filter(|&l| l > lo && l < hi)
            .collect();
        let got: Vec<f64> = bs.edges.iter().map(|e| e.lambda).collect();
        out.push(Claim {
            id,
            section: "example2-mathieu",
            label: "(chareq)",
            statement: format!(
                "For the pseudo-Mathieu potential with A = {a}, the band edges in [{lo}, {hi}] \
                 are the periodic/antiperiodic roots of the characteristic equation."
            ),
            expected: nums(&want),
            computed: nums(&got),
            error: max_diff(&want, &got),
            // edges are Hill eigenvalues, with an estimated error below 1e-12 here; 1e-10
            // leaves a margin of 100
            tolerance: 1e-10,
        });
    }
    let a = 2.0;
    let u = PseudoMathieu { a };
    let (_, bs) = floquet(&u, lo, hi, 1e-14)?;
    let mut got: Vec<(f64, EdgeKind)> = bs.closed_gaps.iter().map(|g| (g.lambda, g.kind)).collect();
    got.sort_by(|x, y| x.0.total_cmp(&y.0));
    for (k, (want, kind, id, text)) in [
        (
            2.0 - 2.0 * 2f64.sqrt(),
            EdgeKind::Periodic,
            "pm-closed-gap-1",
            "2 − 2√2 (periodic)",
        ),
        (
            5.0 - 2.0 * 5f64.sqrt(),
            EdgeKind::Antiperiodic,
            "pm-closed-gap-2",
            "5 − 2√5 (antiperiodic)",
        ),
    ]
    .into_iter()
    .enumerate()
    {
        // the closed gap of this kind nearest to the printed value, from the band structure
        let c = got
            .iter()
            .filter(|g| g.1 == kind)
            .map(|g| g.0)
            .min_by(|x, y| (x - want).abs().total_cmp(&(y - want).abs()));
        let computed = c.unwrap_or(f64::NAN);
        out.push(Claim {
            id,
            section: "example2-mathieu",
            label: "(chareq)",
            statement: format!(
                "At A = 2 gap {} of the pseudo-Mathieu spectrum is closed, at λ = {text}.",
                k + 1
            ),
            expected: ClaimValue::Number(want),
            computed: ClaimValue::Number(computed),
            error: (computed - want).abs(),
            // a closed gap is a double Hill eigenvalue, found to the eigenvalue error (below
            // 1e-12 here); 1e-10 leaves a margin of 100
            tolerance: 1e-10,
        });
    }
    Ok(())
}

fn top2d_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    for (h, case, id) in [
        (10.0, "A", "top2d-case-a-edges"),
        (100.0, "B", "top2d-case-b-edges"),
    ] {
        let (delta, r) = (0.5, 10.0);
        let sol = Top2d::from_spectral(1.0, delta, r, h).map_err(|e| lib_err("2-D top", e))?;
        let bf = BandFormula::new(delta, r, h).map_err(|e| lib_err("band formula", e))?;
        let pot = sol.potential();
        let lo = bf.lambda0.unwrap_or(-r) - 1.5;
        let bs = band_structure(&pot, lo, r + 1.5, &BandOptions::default())
            .map_err(|e| lib_err("band structure", e))?;
        let want: Vec<f64> = bf.edges().iter().map(|e| e.0).collect();
        let got: Vec<f64> = bs.edges.iter().map(|e| e.lambda).collect();
        out.push(Claim {
            id,
            section: "example1-2d",
            label: "(Spectop)",
            statement: format!(
                "The 2-D top with δ = {delta}, R = {r}, h = {h} (case {case}) has band edges \
                 {} on the Floquet route of its solution potential.",
                if case == "A" { "±R" } else { "λ0 and ±R" }
            ),
            expected: nums(&want),
            computed: nums(&got),
            error: max_diff(&want, &got),
            // Hill eigenvalues of the top's potential, whose Fourier coefficients come from a
            // DOP853 solution at rtol 1e-13: estimated error 3e-11; 1e-9 leaves a margin of 30
            tolerance: 1e-9,
        });
        if let Some(l0) = bf.lambda0 {
            let res = bs
                .edges
                .iter()
                .filter(|e| e.kind == EdgeKind::Resonance)
                .map(|e| e.lambda)
                .next()
                .unwrap_or(f64::NAN);
            out.push(Claim {
                id: "top2d-lambda0-resonance",
                section: "example1-2d",
                label: "(Spectop)",
                statement: format!(
                    "In case B the extra edge λ0 (root of the discriminant, below −R) is a \
                     resonance edge (multiplicity changes by 2 with no periodic/antiperiodic \
                     solution), h = {h}."
                ),
                expected: ClaimValue::Number(l0),
                computed: ClaimValue::Number(res),
                error: (res - l0).abs(),
                // as for the edges above; NaN (no resonance edge) fails
                tolerance: 1e-9,
            });
        }
    }

    // S U S⁻¹ symmetric along the 2-D top (proof of Theorem 4), from a DOP853 run
    let sol = Top2d::from_spectral(1.0, 0.5, 2.0, 4.0).map_err(|e| lib_err("2-D top", e))?;
    let top = sol.top().map_err(|e| lib_err("top", e))?;
    let pot = SolutionPotential::from_top(&top, &sol.top_state(0.0), 20.0)
        .map_err(|e| lib_err("solution potential", e))?;
    out.push(Claim {
        id: "top2d-sus-symmetric",
        section: "example1-2d",
        label: "Theorem 4 (proof)",
        statement: "Along a solution of the 2-D top (δ = 0.5, R = 2, h = 4), S U S⁻¹ with S² = J \
                    is symmetric (largest relative asymmetry ‖Ũ − Ũᵀ‖/‖Ũ‖ over a period)."
            .into(),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(pot.asymmetry),
        error: pot.asymmetry,
        // the identity is exact; what is left is round-off of S(Ω² − Ω' + P)S⁻¹ with entries
        // ~R: 1e-12, the bound of tests/spectral_top.rs
        tolerance: 1e-12,
    });
    Ok(())
}

fn theorem4_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    for (delta, r, h, id) in [
        (0.5, 2.0, 0.0, "thm4-top-1"),
        (0.5, 2.0, 8.0, "thm4-top-2"),
        (3.0, 1.0, 6.0, "thm4-top-3"),
    ] {
        let sol = Top2d::from_spectral(1.0, delta, r, h).map_err(|e| lib_err("2-D top", e))?;
        let pot = sol.potential();
        let (mono, bs) = floquet(&pot, -3.0 * r, 3.0 * r, 1e-13)?;
        let top = sol.top().map_err(|e| lib_err("top", e))?;
        let alg = AlgebraicSpectrum::from_top(&top, &sol.top_state(0.0))
            .map_err(|e| lib_err("algebraic spectrum", e))?;
        let (lo, hi) = (-3.0 * r, 3.0 * r);
        let n = 41;
        let mut fl = Vec::new();
        let mut al = Vec::new();
        for k in 0..n {
            let lam = lo + (hi - lo) * (k as f64 + 0.5) / n as f64;
            // skip points within 1e-3 of a Floquet edge: the multiplicity is not defined there
            if bs.edges.iter().any(|e| (e.lambda - lam).abs() < 1e-3) {
                continue;
            }
            let m = mono.analyse(lam).map_err(|e| lib_err("Floquet", e))?;
            fl.push(m.multiplicity as f64);
            al.push(alg.multiplicity(lam) as f64);
        }
        let disagree = fl.iter().zip(&al).filter(|(a, b)| a != b).count();
        out.push(Claim {
            id,
            section: "theorem4",
            label: "Theorem 4",
            statement: format!(
                "For the 2-D top δ = {delta}, R = {r}, h = {h}, the multiplicity of the Floquet \
                 spectrum equals the number of real branches of the spectral curve at {} \
                 sample λ in [{lo}, {hi}].",
                fl.len()
            ),
            expected: nums(&fl),
            computed: nums(&al),
            error: disagree as f64,
            // integer counts must agree exactly
            tolerance: 0.0,
        });
    }
    Ok(())
}

fn theorem2_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    use crate::darboux::{top_frame, DarbouxOptions};
    use crate::ode::DenseSolution;
    use crate::top::{RMat, Top, TopState};
    // the 4-D example with its frame: g' = gΩ keeps gPgᵀ = P(0) (Lagran)
    let j4 = vec![1.0, 1.5, 2.0, 3.0];
    let omega = RMat::from_row_slice(
        4,
        4,
        &[
            0.0, 0.3, -0.2, 0.1, -0.3, 0.0, 0.4, -0.5, 0.2, -0.4, 0.0, 0.25, -0.1, 0.5, -0.25, 0.0,
        ],
    );
    let p = RMat::from_row_slice(
        4,
        4,
        &[
            1.0, 0.2, 0.0, -0.3, 0.2, -0.5, 0.1, 0.0, 0.0, 0.1, 0.7, 0.4, -0.3, 0.0, 0.4, -1.2,
        ],
    );
    let s4 = TopState {
        omega,
        p: p.clone(),
        g: Some(RMat::identity(4, 4)),
    };
    let mut top = Top::new(j4, true).map_err(|e| lib_err("top", e))?;
    let y0 = top.pack(&s4);
    let rtol = 1e-12;
    let mut ode = Dop853::new(Dop853Options {
        rtol,
        atol: 1e-14,
        ..Dop853Options::default()
    });
    let mut sol = DenseSolution::new();
    ode.solve(&mut top, 0.0, &y0, 20.0, &mut [], |st| {
        sol.push(st);
        Control::Continue
    })
    .map_err(|e| lib_err("DOP853", e))?;
    let mut y = vec![0.0; y0.len()];
    let mut worst = 0.0f64;
    for k in 0..=200 {
        sol.eval(0.1 * k as f64, &mut y)
            .ok_or_else(|| lib_err("dense output", "out of range"))?;
        let st = top.unpack(&y);
        let g = st.g.as_ref().expect("frame carried");
        worst = crate::linalg::nan_max(worst, (g * &st.p * g.transpose() - &p).norm() / p.norm());
    }
    out.push(Claim {
        id: "frame-lagran",
        section: "theorem2",
        label: "(Lagran)",
        statement: "The body frame of the 4-D top (examples/top-4d-frame.toml), carried as \
                    g' = gΩ (not ġ = Ωg as printed in the proof of Theorem 2, erratum C6), \
                    keeps P fixed in space: gPgᵀ = P(0) over x ∈ [0, 20] (largest relative \
                    deviation)."
            .to_string(),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(worst),
        error: worst,
        // DOP853 at rtol 1e-12 over ~200 steps: ~1e-11 at most; with ġ = Ωg it is 0.34 at x = 2
        tolerance: 1e-10,
    });
    // the frame from eigenfunctions of L (phiU2), for the 3-D top of the paper's figure
    let j3 = vec![1.0, 2.0, 3.0];
    let s3 = TopState {
        omega: RMat::from_row_slice(3, 3, &[0., 0., 1., 0., 0., 1., -1., -1., 0.]),
        p: RMat::from_row_slice(3, 3, &[8., 1., 2., 1., 0., 1., 2., 1., -8.]),
        g: None,
    };
    let plain = Top::new(j3.clone(), false).map_err(|e| lib_err("top", e))?;
    let x_end = 2.0;
    let (t, v) = top_frame(&plain, &s3, x_end, &DarbouxOptions::default())
        .map_err(|e| lib_err("Darboux", e))?;
    let mut framed = Top::new(j3.clone(), true).map_err(|e| lib_err("top", e))?;
    let y0 = framed.pack(&TopState {
        g: Some(v.transpose().map(|z| z.re)),
        ..s3
    });
    let mut sol = DenseSolution::new();
    Dop853::new(Dop853Options {
        rtol: 1e-13,
        atol: 1e-15,
        ..Dop853Options::default()
    })
    .solve(&mut framed, 0.0, &y0, x_end, &mut [], |st| {
        sol.push(st);
        Control::Continue
    })
    .map_err(|e| lib_err("DOP853", e))?;
    let c = |x: f64| Complex64::new(x, 0.0);
    let jm = CMat::from_fn(3, 3, |i, k| c(if i == k { j3[i] } else { 0.0 }));
    let jinv = CMat::from_fn(3, 3, |i, k| c(if i == k { 1.0 / j3[i] } else { 0.0 }));
    let mut y = vec![0.0; y0.len()];
    let mut worst = 0.0f64;
    for k in 0..=40 {
        let x = x_end * k as f64 / 40.0;
        sol.eval(x, &mut y)
            .ok_or_else(|| lib_err("dense output", "out of range"))?;
        let st = framed.unpack(&y);
        let fr = t.frame(x).map_err(|e| lib_err("Darboux", e))?;
        let rel = |a: &CMat, b: &CMat| (a - b).norm() / b.norm().max(1.0);
        let g = st.g.as_ref().expect("frame carried").map(c);
        for e in [
            rel(&fr.f, &st.omega.map(c)),
            rel(&fr.b, &st.p.map(c)),
            rel(&fr.phi, &g.transpose()),
            rel(&fr.u_new, &(&jm * &fr.u * &jinv)),
        ] {
            worst = crate::linalg::nan_max(worst, e);
        }
    }
    out.push(Claim {
        id: "theorem2-frame",
        section: "theorem2",
        label: "(phiU2)",
        statement: "For the 3-D top of the paper's figure, the solution of Lφ = φΛ with \
                    Λ = diag(spec P(0)), φ(0) the eigenvectors of P(0) and φ'(0) = −Ω(0)φ(0) \
                    gives F = −φ'φ⁻¹ = Ω, B = φΛφ⁻¹ = P (phiB), φ = gᵀ for the body frame, \
                    and Ũ = U + 2F' = JUJ⁻¹, over x ∈ [0, 2] (largest relative difference)."
            .to_string(),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(worst),
        error: worst,
        // three DOP853 solutions at rtol 1e-13 compared (the chain behind U, φ, the top with
        // its frame): ~1e-12 measured in tests/darboux.rs; bound 1e-10
        tolerance: 1e-10,
    });
    Ok(())
}

fn top3d_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    const IDS: [&str; 4] = [
        "top3d-mult6-set1",
        "top3d-mult6-set2",
        "top3d-mult6-set3",
        "top3d-mult6-set4",
    ];
    for (n, id) in (1..=4).zip(IDS) {
        let (top, s) = top3d(n).map_err(|e| lib_err("3-D top", e))?;
        let alg =
            AlgebraicSpectrum::from_top(&top, &s).map_err(|e| lib_err("algebraic spectrum", e))?;
        let l1 = alg
            .eigenvalues_of_p()
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let sc = 1.0 + l1.abs();
        let got: Vec<f64> = [1e-3, 0.1, 1.0, 10.0, 1e3]
            .iter()
            .map(|d| alg.multiplicity(l1 + d * sc) as f64)
            .collect();
        let want = vec![6.0; got.len()];
        out.push(Claim {
            id,
            section: "example1-3d",
            label: "(spectop)",
            statement: format!(
                "For 3-D set {n}, every λ above max spec P = {l1:.6} has spectral multiplicity \
                 2d = 6 (algebraic route)."
            ),
            expected: nums(&want),
            computed: nums(&got),
            error: max_diff(&want, &got),
            // integer counts must agree exactly
            tolerance: 0.0,
        });
    }
    // invariants of the 3-D top along DOP853
    let (mut top, s) = top3d(1).map_err(|e| lib_err("3-D top", e))?;
    let rtol = 1e-12;
    let mut ode = Dop853::new(Dop853Options {
        rtol,
        atol: rtol * 1e-2,
        ..Dop853Options::default()
    });
    let y0 = top.pack(&s);
    let y1 = ode
        .solve(&mut top, 0.0, &y0, 1.0, &mut [], |_| Control::Continue)
        .map_err(|e| lib_err("DOP853", e))?
        .y;
    let s1 = top.unpack(&y1);
    let i0 = top_invariants(&top, &s, true);
    let i1 = top_invariants(&top, &s1, true);
    let drift = invariants_drift(&i0, &i1);
    out.push(Claim {
        id: "top3d-invariants",
        section: "example1-3d",
        label: "(Bog2)",
        statement: format!(
            "The {} invariants of the 3-D top (set 1: H and the coefficients of its spectral \
             curve) stay constant along a DOP853 solution over t ∈ [0, 1] (largest change \
             against the size of the terms), while the state moves by {:.2}.",
            i0.len(),
            moved(&y0, &y1)
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(drift),
        error: drift_error(drift, moved(&y0, &y1)),
        // global DOP853 error ≈ rtol × steps (≲ 30) × condition (≲ 3): 1e2 · rtol, as in
        // tests/invariants.rs
        tolerance: 1e2 * rtol,
    });
    Ok(())
}

fn oscillator_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    let al = 1.0;
    let s =
        OscillatorChain::from_gamma(al, 0.5, 0.05, 0.0).map_err(|e| lib_err("oscillator", e))?;
    let levels = oscillator_levels(&s.exotic_oscillator(), 12).map_err(|e| lib_err("levels", e))?;
    let first: Vec<_> = levels.iter().take(6).collect();
    let got: Vec<f64> = first.iter().map(|l| l.lambda).collect();
    let want = disc_levels(al, 6);
    out.push(Claim {
        id: "osc-levels",
        section: "example2-oscillator",
        label: "(pot2)",
        statement: "The first six levels of the matrix oscillator (pot2) with α = 1, k = 0.5, \
                    γ = 0.05 are λ = 2nα (Hermite–Galerkin levels)."
            .into(),
        expected: nums(&want),
        computed: nums(&got),
        error: max_diff(&want, &got),
        // the Galerkin levels converge exponentially in the basis size; the library's own
        // convergence target is 1e-10 relative, so 1e-9 at λ ≤ 12
        tolerance: 1e-9,
    });
    let gm: Vec<f64> = first.iter().map(|l| l.multiplicity as f64).collect();
    let wm = vec![2.0; 6];
    out.push(Claim {
        id: "osc-double",
        section: "example2-oscillator",
        label: "(pot2)",
        statement: "Each of these six levels is double.".into(),
        expected: nums(&wm),
        computed: nums(&gm),
        error: max_diff(&wm, &gm),
        // integer counts must agree exactly
        tolerance: 0.0,
    });
    Ok(())
}

fn soliton_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    let s = Soliton::new(0.5).map_err(|e| lib_err("soliton", e))?;
    let mut worst = 0.0f64;
    for lambda in [
        Complex64::new(-0.8, 0.0),
        Complex64::new(0.3, 0.4),
        Complex64::new(5.0, 0.0),
    ] {
        let nu0 = s.nu(lambda, SolitonBranch::First);
        for nu in [nu0, -nu0] {
            for i in 0..41 {
                let x = -6.0 + 0.3 * i as f64 + 0.011;
                let r = s
                    .psi_residual(x, lambda, nu, SolitonBranch::First)
                    .map_err(|e| lib_err("soliton ψ", e))?;
                worst = worst.max(r);
            }
        }
    }
    out.push(Claim {
        id: "soliton-psi",
        section: "example3",
        label: "(vxx)",
        statement: "The printed ψ of the matrix soliton (γ = 0.5, first branch) solves \
                    −ψ'' + Uψ = λψ (largest relative residual over x ∈ [−6, 6], three λ, ±ν)."
            .into(),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(worst),
        error: worst,
        // exact derivatives in double precision: residual is rounding, ≲ 1e-14 relative;
        // 1e-12 is the bound of tests/exact_example3.rs
        tolerance: 1e-12,
    });
    Ok(())
}

/// Largest change of the invariants `i1` from `i0`, each relative to the size of its terms.
fn invariants_drift(i0: &[Invariant], i1: &[Invariant]) -> f64 {
    i0.iter()
        .zip(i1)
        .map(|(a, b)| a.change_vs_size(b.value))
        .fold(0.0, crate::linalg::nan_max)
}

/// Largest change of a packed state: a drift claim only means something if the state moved.
fn moved(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, crate::linalg::nan_max)
}

/// The error of an invariant claim: the drift, or ∞ (a failed claim) if the state barely moved.
fn drift_error(drift: f64, moved: f64) -> f64 {
    if moved > 1e-3 {
        drift
    } else {
        f64::INFINITY
    }
}

fn cm(e: &[[f64; 3]]) -> CMat {
    let d = e.len();
    CMat::from_fn(d, d, |i, j| Complex64::new(e[i][j], 0.0))
}

/// States at every accepted DOP853 step end (and the start) of a chain.
fn chain_run(chain: &mut Chain, s0: &ChainState, x1: f64) -> Result<Vec<ChainState>, PaperError> {
    let d = s0.f.nrows();
    let mut out = vec![s0.clone()];
    Dop853::new(Dop853Options {
        rtol: 1e-13,
        atol: 1e-14,
        ..Dop853Options::default()
    })
    .solve(chain, 0.0, &s0.pack(), x1, &mut [], |st| {
        out.push(ChainState::unpack(d, st.y_new()));
        Control::Continue
    })
    .map_err(|e| lib_err("DOP853", e))?;
    Ok(out)
}

/// The genus of the spectral curve (specC) of a generic chain, by Riemann–Hurwitz with the
/// finite branch points counted by the argument principle ([`crate::lax::curve_genus`]).
fn genus_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    use crate::lax::LaxMatrix;
    // (d, C, F, B), rows padded to three entries
    type Case = (usize, Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<[f64; 3]>);
    let data: [Case; 2] = [
        (
            2,
            vec![[1.6, 0.1, 0.0], [0.03, 1.2, 0.0]],
            vec![[0.3, -0.2, 0.0], [0.25, -0.1, 0.0]],
            vec![[0.1, 0.3, 0.0], [-0.25, 0.2, 0.0]],
        ),
        (
            3,
            vec![[1.6, 0.1, -0.05], [0.03, 1.45, 0.12], [-0.08, 0.07, 1.22]],
            vec![[0.3, -0.2, 0.1], [0.25, -0.1, 0.35], [-0.15, 0.2, 0.05]],
            vec![[0.1, 0.3, -0.2], [-0.25, 0.2, 0.15], [0.05, -0.3, -0.1]],
        ),
    ];
    for (d, c, f, b) in data {
        let m = |e: &[[f64; 3]]| CMat::from_fn(d, d, |i, j| Complex64::new(e[i][j], 0.0));
        let lax = LaxMatrix::new(&m(&c), &m(&f), &m(&b));
        let (genus, b_fin) =
            crate::lax::curve_genus(&lax, 20_000).map_err(|e| lib_err("genus", e))?;
        let n = 2 * d;
        let expected = ((d - 1) * (d - 1)) as f64;
        out.push(Claim {
            id: if d == 2 { "genus-d2" } else { "genus-d3" },
            section: "chain",
            label: "(specC)",
            statement: format!(
                "The spectral curve (specC) of a generic {d}×{d} chain has genus (d − 1)² = {expected}: \
                 its discriminant in μ has {b_fin} zeros in the λ-plane (argument principle on \
                 a large circle), plus {d} branch points at infinity, on 2d = {n} sheets \
                 (Riemann–Hurwitz)."
            ),
            expected: ClaimValue::Number(expected),
            computed: ClaimValue::Number(genus),
            error: (genus - expected).abs(),
            // an integer count: exact agreement required
            tolerance: 0.0,
        });
    }
    Ok(())
}

fn chain_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    // a fixed generic 3×3 chain (fbtop), α = 0: C = 1.5 I + small, F, B of size ~0.4
    let c3 = cm(&[[1.6, 0.1, -0.05], [0.03, 1.45, 0.12], [-0.08, 0.07, 1.52]]);
    let s = ChainState {
        f: cm(&[[0.3, -0.2, 0.1], [0.25, -0.1, 0.35], [-0.15, 0.2, 0.05]]),
        b: cm(&[[0.1, 0.3, -0.2], [-0.25, 0.2, 0.15], [0.05, -0.3, -0.1]]),
    };
    let alpha = Complex64::new(0.0, 0.0);
    let mut ch = Chain::new(c3.clone(), alpha).map_err(|e| lib_err("chain", e))?;
    let rtol = 1e-12;
    let y1 = Dop853::new(Dop853Options {
        rtol,
        atol: rtol * 1e-2,
        ..Dop853Options::default()
    })
    .solve(&mut ch, 0.0, &s.pack(), 1.0, &mut [], |_| Control::Continue)
    .map_err(|e| lib_err("DOP853", e))?
    .y;
    let i0 = chain_invariants(&c3, alpha, 0.0, &s, true);
    let i1 = chain_invariants(&c3, alpha, 1.0, &ChainState::unpack(3, &y1), true);
    let drift = invariants_drift(&i0, &i1);
    out.push(Claim {
        id: "chain3-invariants",
        section: "chain",
        label: "(fbtop)",
        statement: format!(
            "The {} invariants of a generic 3×3 dressing chain with α = 0 (tr CᵏF and the \
             coefficients of det(𝓛 + λ)) stay constant along DOP853 over x ∈ [0, 1], while \
             the state moves by {:.2}.",
            i0.len(),
            moved(&s.pack(), &y1)
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(drift),
        error: drift_error(drift, moved(&s.pack(), &y1)),
        // global DOP853 error ≈ rtol × steps (≲ 30) × condition (≲ 3): 1e2 · rtol, as in
        // tests/invariants.rs
        tolerance: 1e2 * rtol,
    });

    // the Painlevé reductions: first integrals along DOP853 (rtol 1e-13), x ∈ [0, 1.5]
    let r = |x: f64| Complex64::new(x, 0.0);
    let m2 = |e: [[f64; 2]; 2]| CMat::from_fn(2, 2, |i, j| r(e[i][j]));
    let case = CaseA::new(r(0.5), r(1.0)).map_err(|e| lib_err("Painlevé (a)", e))?;
    let sa = ChainState {
        f: m2([[0.3, 0.8], [0.5, -0.2]]),
        b: m2([[0.1, 0.4], [-0.3, -0.1]]),
    };
    let mut chain = case.chain().map_err(|e| lib_err("Painlevé (a)", e))?;
    let i0 = case
        .integrals(&sa)
        .map_err(|e| lib_err("Painlevé (a)", e))?;
    let mut dint = 0.0f64;
    for st in chain_run(&mut chain, &sa, 1.5)? {
        let i = case
            .integrals(&st)
            .map_err(|e| lib_err("Painlevé (a)", e))?;
        let scale = 1.0 + i0.c3.norm() + i0.c4.norm();
        dint = dint
            .max((i.c2 - i0.c2).norm() / scale)
            .max((i.c3 - i0.c3).norm() / scale)
            .max((i.c4 - i0.c4).norm() / scale);
    }
    out.push(Claim {
        id: "painleve-a-integrals",
        section: "painleve",
        label: "(sys1)",
        statement: "The first integrals c2, c3, c4 of the reduction (a) (to P4), γ = 0.5, α = 1, \
                    are constant along the chain (largest change relative to their size)."
            .into(),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(dint),
        error: dint,
        // rtol 1e-13 over ≲ 100 steps, integrals of size ~1: 1e-11, as in tests/painleve.rs
        tolerance: 1e-11,
    });
    let case = CaseB::new(r(1.0)).map_err(|e| lib_err("Painlevé (b)", e))?;
    let sb = ChainState {
        f: m2([[0.4, 0.6], [0.7, 0.1]]),
        b: m2([[0.2, 0.5], [0.9, -0.2]]),
    };
    let mut chain = case.chain().map_err(|e| lib_err("Painlevé (b)", e))?;
    let i0 = case
        .integrals(&sb)
        .map_err(|e| lib_err("Painlevé (b)", e))?;
    let mut dint = 0.0f64;
    for st in chain_run(&mut chain, &sb, 1.5)? {
        let i = case
            .integrals(&st)
            .map_err(|e| lib_err("Painlevé (b)", e))?;
        let scale = 1.0 + i0.c3.norm() + i0.c4.norm() + i0.c5.norm();
        dint = dint
            .max((i.c3 - i0.c3).norm() / scale)
            .max((i.c4 - i0.c4).norm() / scale)
            .max((i.c5 - i0.c5).norm() / scale);
    }
    out.push(Claim {
        id: "painleve-b-integrals",
        section: "painleve",
        label: "(sys2)",
        statement: "The first integrals c3, c4, c5 of the reduction (b) (to P34), α = 1, are \
                    constant along the chain (largest change relative to their size)."
            .into(),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(dint),
        error: dint,
        // as for (a)
        tolerance: 1e-11,
    });
    // meromorphic solutions (Painlevé transcendents): around the first real pole, the
    // semicircles above and below give the same state on the other side
    let opts = ContinuationOptions::default();
    let cn = continue_past_poles(&mut chain, &sb, 0.0, 3.0, &opts)
        .map_err(|e| lib_err("Painlevé (b) continuation", e))?;
    let p = cn
        .poles
        .first()
        .ok_or_else(|| lib_err("Painlevé (b) continuation", "no pole on [0, 3]"))?;
    let up = semicircle_detour(&mut chain, &p.before, p.center, p.radius, opts.ode)
        .map_err(|e| lib_err("Painlevé (b) detour", e))?
        .pack();
    let down = semicircle_detour_lower(&mut chain, &p.before, p.center, p.radius, opts.ode)
        .map_err(|e| lib_err("Painlevé (b) detour", e))?
        .pack();
    let scale = up.iter().fold(1.0f64, |a, v| a.max(v.abs()));
    let diff = up
        .iter()
        .zip(&down)
        .fold(0.0f64, |a, (u, l)| a.max((u - l).abs()))
        / scale;
    out.push(Claim {
        id: "painleve-b-meromorphic",
        section: "painleve",
        label: "(sys2)",
        statement: format!(
            "The solutions are Painlevé transcendents, hence meromorphic: continued around the \
             real pole at x ≈ {:.6} (order {:.2}, located from the growth before it) along a \
             semicircle of radius {} above and one below, the chain (b) arrives at the same \
             state (largest difference relative to its size).",
            p.pole, p.order, p.radius
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(diff),
        error: diff,
        // two DOP853 runs at rtol 1e-13 along half-circles of radius 0.25: measured 3.3e-12;
        // the bound of tests/painleve.rs, 1e-10 of the state's size
        tolerance: 1e-10,
    });
    Ok(())
}

/// The block Lax pair (UFf1), its curve (dub1) and the commuting operator (Nov2) along the
/// generic 3×3 chain of `chain_claims`, and Lemma 1 along the 3-D top of the figure.
fn commuting_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    let c3 = cm(&[[1.6, 0.1, -0.05], [0.03, 1.45, 0.12], [-0.08, 0.07, 1.52]]);
    let s = ChainState {
        f: cm(&[[0.3, -0.2, 0.1], [0.25, -0.1, 0.35], [-0.15, 0.2, 0.05]]),
        b: cm(&[[0.1, 0.3, -0.2], [-0.25, 0.2, 0.15], [0.05, -0.3, -0.1]]),
    };
    let mut ch =
        Chain::new(c3.clone(), Complex64::new(0.0, 0.0)).map_err(|e| lib_err("chain", e))?;
    let states = chain_run(&mut ch, &s, 2.0)?;
    let lambda = Complex64::new(0.7, -0.3);
    let det_c = c3.determinant();
    let (mut uff1, mut dub1, mut nov2) = (0.0f64, 0.0f64, 0.0f64);
    for (k, st) in states.iter().enumerate() {
        let bl = BlockLax::new(&mut ch, st, lambda);
        let ds = ch.derivative(st);
        let scale = (bl.u_hat.norm() * bl.l_hat.norm()).max(1.0);
        uff1 = crate::linalg::nan_max(
            uff1,
            (bl.derivative(st, &ds) - bl.commutator()).norm() / scale,
        );
        // det(L̂ − μ) det(C)² = det(𝓛(μ) + λ) at a few μ per state
        let lax = LaxMatrix::new(&c3, &st.f, &st.b);
        for j in 0..4 {
            let mu = Complex64::from_polar(1.3, 0.7 * (k + j) as f64 + 0.3);
            let curve = (lax.eval(mu) + CMat::identity(3, 3) * lambda).determinant();
            let size = (1.0 + lax.eval(mu).norm() + lambda.norm()).powi(3);
            dub1 = crate::linalg::nan_max(
                dub1,
                (bl.char_det(mu) * det_c * det_c - curve).norm() / size,
            );
        }
        nov2 = crate::linalg::nan_max(
            nov2,
            NovikovCommutator::new(&mut ch, st).relative_residual(),
        );
    }
    let n = states.len();
    out.push(Claim {
        id: "chain3-uff1",
        section: "chain",
        label: "(UFf1)",
        statement: format!(
            "The block Lax pair of the period-one chain with α = 0: L̂' = [Û, L̂] at λ = 0.7 − 0.3i \
             at the {n} DOP853 steps of the generic 3×3 chain over x ∈ [0, 2] (L̂' from (fbtop); \
             largest residual relative to ‖Û‖‖L̂‖)."
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(uff1),
        error: uff1,
        // products and sums of 6×6 matrices with entries ≲ 3 and one Sylvester solve: a few
        // hundred ulps
        tolerance: 1e-13,
    });
    out.push(Claim {
        id: "chain3-dub1",
        section: "chain",
        label: "(dub1)",
        statement: format!(
            "The curve of the commutativity equation (dub1) is the spectral curve (specC): \
             det(L̂ − μ) · det(C)² = det(𝓛(μ) + λ) at {} points (μ, λ) along the same solution \
             (largest difference relative to the size of the terms).",
            4 * n
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(dub1),
        error: dub1,
        // LU determinants of 6×6 and 3×3 matrices of entries ≲ 5: ~1e-14 times a growth
        // factor of at most (2d)! = 720
        tolerance: 1e-11,
    });
    out.push(Claim {
        id: "chain3-nov2",
        section: "chain",
        label: "(Nov2)",
        statement: format!(
            "The chain with α = 0 is the Novikov equation [L, A] = 0 for L = −D² + U, \
             U = F² − F' + B (erratum: printed F² − F + B) and A = C⁻¹(D + F): the coefficients of \
             [L, A] = K₁D + K₀ vanish at the {n} steps (largest relative size)."
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(nov2),
        error: nov2,
        // two Sylvester solves and a dozen 3×3 products, relative to the largest term
        tolerance: 1e-13,
    });
    // Lemma 1: the operator (schbog) of the 3-D top commutes with J⁻¹(D + Ω)
    let (top, ts) = top3d(1).map_err(|e| lib_err("3-D top", e))?;
    let (cj, cs) = top.to_chain(&ts);
    let mut tc = Chain::new(cj, Complex64::new(0.0, 0.0)).map_err(|e| lib_err("chain", e))?;
    let tstates = chain_run(&mut tc, &cs, 2.0)?;
    let mut lemma = 0.0f64;
    for st in &tstates {
        lemma = crate::linalg::nan_max(
            lemma,
            NovikovCommutator::new(&mut tc, st).relative_residual(),
        );
    }
    out.push(Claim {
        id: "lemma1-top3d",
        section: "theorem2",
        label: "(schbog)",
        statement: format!(
            "Lemma 1: the Schrödinger operator of the 3-D top (set 1 of the figure) commutes \
             with A = J⁻¹(D + Ω) along its motion: [L, A] = K₁D + K₀ with K₁, K₀ zero to rounding \
             at the {} DOP853 steps over x ∈ [0, 2].",
            tstates.len()
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(lemma),
        error: lemma,
        tolerance: 1e-13,
    });
    Ok(())
}

/// A fixed d×d real matrix with entries in (−1, 1) (a deterministic stand-in for random data).
fn fixed(d: usize, seed: f64) -> CMat {
    CMat::from_fn(d, d, |i, j| {
        Complex64::new(
            (seed * (1.0 + i as f64) + 0.37 * (j as f64 + 1.0).powi(2)).sin(),
            0.0,
        )
    })
}

/// Integrate a system of [`crate::ode::OdeSystem`] over [0, x1] at rtol 1e-13.
fn run_to<S: crate::ode::OdeSystem>(
    sys: &mut S,
    y0: &[f64],
    x1: f64,
) -> Result<Vec<f64>, PaperError> {
    Ok(Dop853::new(Dop853Options {
        rtol: 1e-13,
        atol: 1e-15,
        ..Dop853Options::default()
    })
    .solve(sys, 0.0, y0, x1, &mut [], |_| Control::Continue)
    .map_err(|e| lib_err("DOP853", e))?
    .y)
}

/// The 3×3 example of (vxx): a generic C near 1.5 I and the initial V, V'.
fn vxx_example() -> (CMat, CMat, CMat) {
    let d = 3;
    let cm =
        CMat::identity(d, d) * Complex64::new(1.5, 0.0) + fixed(d, 0.6) * Complex64::new(0.15, 0.0);
    (
        cm,
        fixed(d, 1.3) * Complex64::new(0.4, 0.0),
        fixed(d, 2.9) * Complex64::new(0.4, 0.0),
    )
}

/// [`run_to`] with the dense output kept.
fn dense_to<S: crate::ode::OdeSystem>(
    sys: &mut S,
    y0: &[f64],
    x1: f64,
) -> Result<crate::ode::DenseSolution, PaperError> {
    let mut dense = crate::ode::DenseSolution::new();
    Dop853::new(Dop853Options {
        rtol: 1e-13,
        atol: 1e-15,
        ..Dop853Options::default()
    })
    .solve(sys, 0.0, y0, x1, &mut [], |st| {
        dense.push(st);
        Control::Continue
    })
    .map_err(|e| lib_err("DOP853", e))?;
    Ok(dense)
}

/// The symmetric and Hermitian reductions (symf), (symherm) and the second-order form (vxx),
/// (FB), (symv), each for one fixed set of data in d = 3 or 4.
fn reduction_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    use crate::lax::chain_potential;
    use crate::reduction::{Reduction, VChain};
    let i = Complex64::new(0.0, 1.0);
    for (red, d, id) in [
        (Reduction::Symmetric, 4, "reduction-symf"),
        (Reduction::Hermitian, 3, "reduction-symherm"),
    ] {
        let a = fixed(d, 0.9);
        let a = if red == Reduction::Hermitian {
            &a + fixed(d, 1.7) * i
        } else {
            a
        };
        let q = a.qr().q();
        let alpha = Complex64::new(0.4, 0.0);
        red.check_parameters(&q, alpha)
            .map_err(|e| lib_err(id, e))?;
        let g = fixed(d, 2.3) * Complex64::new(0.15, 0.0);
        let f = if red == Reduction::Hermitian {
            let h = &g + fixed(d, 3.1) * (i * 0.15);
            &h + h.adjoint()
        } else {
            &g + g.transpose()
        };
        let s0 = ChainState {
            f,
            b: CMat::zeros(d, d),
        };
        let mut ch = Chain::new(q, alpha).map_err(|e| lib_err(id, e))?;
        let s1 = ChainState::unpack(d, &run_to(&mut ch, &s0.pack(), 1.0)?);
        let (defect, _) = red.state_defect(&s1);
        let df = ch.derivative(&s1).f;
        let u = chain_potential(&s1.f, &df, &s1.b);
        let pd = red.potential_defect(&u).unwrap_or(0.0);
        let worst = crate::linalg::nan_max(defect, pd);
        let (kind, adj) = if red == Reduction::Hermitian {
            ("a unitary", "F = F*, U = U*")
        } else {
            ("an orthogonal", "F = Fᵀ, U = Uᵀ")
        };
        out.push(Claim {
            id,
            section: "chain",
            label: red.label(),
            statement: format!(
                "The {d}×{d} chain with {kind} C and α = 0.4 keeps B = 0 and {adj} along \
                 DOP853 over x ∈ [0, 1] while F moves by {:.2} (largest defect, relative).",
                (&s1.f - &s0.f).norm()
            ),
            expected: ClaimValue::Number(0.0),
            computed: ClaimValue::Number(worst),
            error: worst,
            // an invariant submanifold: the defect grows from rounding only, ≲ 1e-15 per
            // step over ≲ 50 steps
            tolerance: 1e-12,
        });
    }
    // (redtop) for complex data: C = Cᵀ complex, F = −Fᵀ, B = Bᵀ, α = 0
    let d = 4;
    let i = Complex64::new(0.0, 1.0);
    let r = fixed(d, 1.4) + fixed(d, 0.3) * (i * 0.5);
    let c_sym = CMat::identity(d, d) * Complex64::new(1.5, 0.0)
        + (&r + r.transpose()) * Complex64::new(0.1, 0.0);
    let (a, b) = (
        fixed(d, 2.1) + fixed(d, 0.2) * i,
        fixed(d, 1.2) + fixed(d, 2.6) * i,
    );
    let s0 = ChainState {
        f: (&a - a.transpose()) * Complex64::new(0.2, 0.0),
        b: (&b + b.transpose()) * Complex64::new(0.2, 0.0),
    };
    Reduction::Top
        .check_parameters(&c_sym, Complex64::new(0.0, 0.0))
        .map_err(|e| lib_err("(redtop)", e))?;
    let mut ch = Chain::new(c_sym, Complex64::new(0.0, 0.0)).map_err(|e| lib_err("chain", e))?;
    let y1 = run_to(&mut ch, &s0.pack(), 1.0)?;
    let s1 = ChainState::unpack(d, &y1);
    let (defect, _) = Reduction::Top.state_defect(&s1);
    out.push(Claim {
        id: "reduction-redtop",
        section: "chain",
        label: "(redtop)",
        statement: format!(
            "The reduction (redtop) F = −Fᵀ, B = Bᵀ, C = Cᵀ of Theorem 2 holds for complex data \
             too: the 4×4 chain with a complex symmetric C and α = 0 keeps it along DOP853 over \
             x ∈ [0, 1] while F moves by {:.2} (largest defect, relative).",
            (&s1.f - &s0.f).norm()
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(defect),
        error: defect,
        tolerance: 1e-12,
    });
    // (vxx) → (FB) → (fbtop): two independent integrations agree
    let d = 3;
    let (cm, v0, dv0) = vxx_example();
    let mut vc = VChain::new(cm.clone()).map_err(|e| lib_err("(vxx)", e))?;
    let y1 = run_to(&mut vc, &VChain::pack(&v0, &dv0), 1.0)?;
    let (v1, dv1) = vc.unpack(&y1);
    let mut ch = Chain::new(cm, Complex64::new(0.0, 0.0)).map_err(|e| lib_err("chain", e))?;
    let s0 = vc.chain_state(&v0, &dv0);
    let s1 = ChainState::unpack(d, &run_to(&mut ch, &s0.pack(), 1.0)?);
    let image = vc.chain_state(&v1, &dv1);
    let err =
        ((&image.f - &s1.f).norm() + (&image.b - &s1.b).norm()) / (1.0 + s1.f.norm() + s1.b.norm());
    // U = F² − F' + B from the chain against 2V' from (vxx), at x = 1
    let u_chain = chain_potential(&s1.f, &ch.derivative(&s1).f, &s1.b);
    let u_v = vc.potential(&dv1);
    let err = err.max((&u_chain - &u_v).norm() / (1.0 + u_v.norm()));
    out.push(Claim {
        id: "reduction-vxx-fb",
        section: "chain",
        label: "(FB)",
        statement: "A solution of (vxx) with a generic 3×3 C, mapped by (FB), is the solution of \
                    (fbtop) with α = 0 from the mapped initial data: the two DOP853 integrations \
                    agree at x = 1, and so do U = F² − F' + B and 2V' (largest relative difference)."
            .to_string(),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(err),
        error: err,
        // two runs at rtol 1e-13, global errors ~1e-12 each, through a map of condition ≲ 4
        tolerance: 1e-10,
    });
    // (symv): V = Vᵀ kept for C = Cᵀ
    let d = 4;
    let r = fixed(d, 0.8) * Complex64::new(0.2, 0.0);
    let cm = CMat::identity(d, d) * Complex64::new(1.5, 0.0) + &r + r.transpose();
    let mut vc = VChain::new(cm).map_err(|e| lib_err("(vxx)", e))?;
    let (a, b) = (
        fixed(d, 1.9) * Complex64::new(0.2, 0.0),
        fixed(d, 2.2) * Complex64::new(0.2, 0.0),
    );
    let (v0, dv0) = (&a + a.transpose(), &b + b.transpose());
    let y1 = run_to(&mut vc, &VChain::pack(&v0, &dv0), 1.0)?;
    let (v1, dv1) = vc.unpack(&y1);
    let defect = ((&v1 - v1.transpose()).norm() + (&dv1 - dv1.transpose()).norm())
        / (1.0 + v1.norm() + dv1.norm());
    out.push(Claim {
        id: "reduction-symv",
        section: "chain",
        label: "(symv)",
        statement: format!(
            "(vxx) with a symmetric 4×4 C keeps V = Vᵀ (so U = 2V' is symmetric) along DOP853 \
             over x ∈ [0, 1] while V moves by {:.2} (largest defect, relative).",
            (&v1 - &v0).norm()
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(defect),
        error: defect,
        tolerance: 1e-12,
    });
    Ok(())
}

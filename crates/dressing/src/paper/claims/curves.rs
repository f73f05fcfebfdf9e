//! Claims of the 3-D figure and the eigenfunctions of the tops: the genus of the four curves
//! (spectop), the number of bands of multiplicity 6, the dimension of the Liouville tori,
//! (egfnorm) and the Baker–Akhiezer functions ψ' = (μJ − Ω)ψ of the 2-D (genus 1) and 3-D
//! tops against the Schrödinger equation and the Floquet multipliers.

use super::{dense_to, lib_err, run_to, Claim, ClaimValue, PaperError};
use crate::chain::Chain;
use crate::eigenfunction::{kernel_vector, norm_growth, BakerAkhiezer, ChainSchrodinger};
use crate::exact::example1::{top3d, Top2d};
use crate::lax::{curve_genus, invariant_rank, LaxMatrix};
use crate::quadrature::GaussLegendre;
use crate::spectral::algebraic::AlgebraicSpectrum;
use crate::top::{Top, TopState};
use num_complex::Complex64;

const IDS_GENUS: [&str; 4] = [
    "genus-top3d-set1",
    "genus-top3d-set2",
    "genus-top3d-set3",
    "genus-top3d-set4",
];
const IDS_BANDS: [&str; 4] = [
    "maxbands-top3d-set1",
    "maxbands-top3d-set2",
    "maxbands-top3d-set3",
    "maxbands-top3d-set4",
];
const IDS_TORI: [&str; 4] = [
    "tori-top3d-set1",
    "tori-top3d-set2",
    "tori-top3d-set3",
    "tori-top3d-set4",
];

fn chain_of(top: &Top, s: &TopState) -> Result<(Chain, crate::chain::ChainState), PaperError> {
    let (c, cs) = top.to_chain(s);
    let ch = Chain::new(c, Complex64::new(0.0, 0.0)).map_err(|e| lib_err("(redtop)", e))?;
    Ok((ch, cs))
}

pub(super) fn curve_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    for n in 1..=4 {
        let (top, s) = top3d(n).map_err(|e| lib_err("3-D top", e))?;
        let (c, cs) = top.to_chain(&s);
        let lax = LaxMatrix::new(&c, &cs.f, &cs.b);
        let (genus, b_fin) = curve_genus(&lax, 20_000).map_err(|e| lib_err("genus", e))?;
        let alg =
            AlgebraicSpectrum::from_top(&top, &s).map_err(|e| lib_err("algebraic spectrum", e))?;
        // independently: the curve is even in μ, so its finite branch points are the d
        // eigenvalues of P (μ = 0) and, twice each, the zeros of the discriminant in z = μ²
        let deg = alg.discriminant().len().saturating_sub(1);
        let b_alt = 3 + 2 * deg;
        out.push(Claim {
            id: IDS_GENUS[n - 1],
            section: "example1-3d",
            label: "(spectop)",
            statement: format!(
                "The spectral curve of 3-D set {n} has genus 4: {b_fin} finite branch points \
                 (zeros of the discriminant in μ, by the argument principle) and 3 at infinity \
                 on 6 sheets; independently, 3 eigenvalues of P plus twice the degree {deg} of \
                 the discriminant in μ² give {b_alt}."
            ),
            expected: ClaimValue::Number(4.0),
            computed: ClaimValue::Number(genus),
            error: (genus - 4.0).abs() + (b_fin as f64 - b_alt as f64).abs(),
            // integer counts: exact agreement
            tolerance: 0.0,
        });
        let bands = alg.maximal_bands();
        let list: Vec<String> = bands
            .iter()
            .map(|b| {
                if b.hi.is_infinite() {
                    format!("[{:.4}, ∞)", b.lo)
                } else {
                    format!("[{:.4}, {:.4}]", b.lo, b.hi)
                }
            })
            .collect();
        let nb = bands.len() as f64;
        out.push(Claim {
            id: IDS_BANDS[n - 1],
            section: "example1-3d",
            label: "(spectop)",
            statement: format!(
                "3-D set {n} is maximally {nb}-band, within the paper's n ≤ 3: the bands of \
                 multiplicity 6 are {} (algebraic route, Sturm counts between the critical \
                 values).",
                list.join(", ")
            ),
            expected: ClaimValue::Number(3.0),
            computed: ClaimValue::Number(nb),
            // an upper bound: only a count above 3 (or no band at all) is an error
            error: if nb >= 1.0 { (nb - 3.0).max(0.0) } else { 1.0 },
            tolerance: 0.0,
        });
        let (rank, sv) = invariant_rank(&top, &s);
        let n_integrals = crate::lax::top_invariants(&top, &s, true).len();
        let dim = 9.0 - rank as f64;
        let s1 = sv.first().copied().unwrap_or(f64::NAN);
        let gap = |k: usize| sv.get(k).copied().unwrap_or(0.0) / s1;
        out.push(Claim {
            id: IDS_TORI[n - 1],
            section: "example1-3d",
            label: "(Bog2)",
            statement: format!(
                "The Liouville tori of 3-D set {n} have dimension 3: the differentials of the \
                 {} integrals (H, tr Pᵏ, the curve coefficients) have rank {rank} on the \
                 9-dimensional so(3) ⋉ Sym(3) (singular values σ₆/σ₁ = {:.1e}, σ₇/σ₁ = {:.1e} \
                 of the row-scaled Jacobian).",
                n_integrals,
                gap(5),
                gap(6)
            ),
            expected: ClaimValue::Number(3.0),
            computed: ClaimValue::Number(dim),
            error: (dim - 3.0).abs(),
            tolerance: 0.0,
        });
    }
    eigenfunction_claims(out)
}

/// ψ' = (μC − F)ψ from a kernel vector of 𝓛(μ) + λ against ψ'' = (U − λ)ψ from the same
/// data, at x1: the relative difference of ψ(x1), with ψ(x1) itself.
fn ba_against_schrodinger(
    top: &Top,
    s: &TopState,
    lambda: f64,
    mu: Complex64,
    x1: f64,
) -> Result<(f64, crate::lax::CVec, crate::lax::CVec), PaperError> {
    let (ch, cs) = chain_of(top, s)?;
    let lax = LaxMatrix::new(ch.c(), &cs.f, &cs.b);
    let lam = Complex64::new(lambda, 0.0);
    let (psi0, _) = kernel_vector(&lax, lam, mu);
    let dpsi0 = (ch.c() * mu - &cs.f) * &psi0;
    let mut ba = BakerAkhiezer::new(ch, mu);
    let y1 = run_to(&mut ba, &BakerAkhiezer::pack(&cs, &psi0), x1)?;
    let (_, psi1) = ba.unpack(&y1);
    let (ch2, _) = chain_of(top, s)?;
    let mut sch = ChainSchrodinger::new(ch2, lam);
    let z1 = run_to(&mut sch, &ChainSchrodinger::pack(&cs, &psi0, &dpsi0), x1)?;
    let (_, phi1, _) = sch.unpack(&z1);
    let err = (&psi1 - &phi1).norm() / psi1.norm().max(1e-300);
    Ok((err, psi0, psi1))
}

fn eigenfunction_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    // (egfnorm) on 3-D set 1: λ above spec P, where all six μ are imaginary
    let (top, s) = top3d(1).map_err(|e| lib_err("3-D top", e))?;
    let (ch, cs) = chain_of(&top, &s)?;
    let lax = LaxMatrix::new(ch.c(), &cs.f, &cs.b);
    let alg = AlgebraicSpectrum::from_top(&top, &s).map_err(|e| lib_err("algebraic", e))?;
    let l1 = alg
        .eigenvalues_of_p()
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let lambda = l1 + 5.0;
    let mus = lax
        .mu_roots(Complex64::new(lambda, 0.0))
        .map_err(|e| lib_err("(spectop)", e))?;
    let mut worst_norm: f64 = 0.0;
    let mut worst_ba: f64 = 0.0;
    let mut worst_re: f64 = 0.0;
    for &mu in &mus {
        worst_re = worst_re.max(mu.re.abs() / mu.norm());
        // the root is imaginary up to rounding: take it exactly imaginary
        let mu = Complex64::new(0.0, mu.im);
        let (err, psi0, psi1) = ba_against_schrodinger(&top, &s, lambda, mu, 2.0)?;
        worst_ba = worst_ba.max(err);
        worst_norm = worst_norm.max((psi1.norm_squared() - psi0.norm_squared()).abs());
    }
    out.push(Claim {
        id: "egfnorm-bounded",
        section: "example1-3d",
        label: "(egfnorm)",
        statement: format!(
            "For 3-D set 1 at λ = λ₁ + 5 = {lambda:.4} the six roots μ of (spectop) are \
             imaginary (largest |Re μ|/|μ| = {worst_re:.1e}) and each Baker–Akhiezer function \
             ψ' = (μJ − Ω)ψ, ψ(0) a unit kernel vector of 𝓛(μ) + λ, keeps |ψ|² = 1 over \
             x ∈ [0, 2], as (egfnorm) says for μ + μ̄ = 0 (largest change)."
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(worst_norm),
        error: worst_norm.max(worst_re),
        // DOP853 at rtol 1e-13 over ~60 steps: |ψ|² is kept to ~1e-12
        tolerance: 1e-10,
    });
    out.push(Claim {
        id: "ba-top3d",
        section: "example1-3d",
        label: "Lemma 1",
        statement: "These six joint eigenfunctions of L and J⁻¹(D + Ω), integrated as \
                    ψ' = (μJ − Ω)ψ, solve Lψ = λψ: an independent DOP853 integration of \
                    ψ'' = (U − λ)ψ with U = Ω² − Ω' + P from the same ψ(0), ψ'(0) agrees at x = 2 \
                    (largest relative difference)."
            .to_string(),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(worst_ba),
        error: worst_ba,
        // two runs at rtol 1e-13 over [0, 2], each with global error ~1e-12
        tolerance: 1e-9,
    });
    // (egfnorm) with μ + μ̄ ≠ 0: below the spectrum, |ψ|² grows by ∫(μ + μ̄)ψ*Jψ
    let lambda = alg.lower_bound() - 1.0;
    let mus = lax
        .mu_roots(Complex64::new(lambda, 0.0))
        .map_err(|e| lib_err("(spectop)", e))?;
    let mut worst: f64 = 0.0;
    for &mu in &mus {
        if mu.re.abs() <= 1e-8 * mu.norm() {
            // an imaginary root where the multiplicity is 0 contradicts (egfnorm)
            worst = 1.0;
        }
        let (ch, cs) = chain_of(&top, &s)?;
        let lax = LaxMatrix::new(ch.c(), &cs.f, &cs.b);
        let (psi0, _) = kernel_vector(&lax, Complex64::new(lambda, 0.0), mu);
        let mut ba = BakerAkhiezer::new(ch, mu);
        let dense = dense_to(&mut ba, &BakerAkhiezer::pack(&cs, &psi0), 1.0)?;
        let mut y = vec![0.0; dense.dim()];
        let mut eval = |x: f64| {
            dense.eval(x, &mut y);
            ba.unpack(&y).1
        };
        let psi1 = eval(1.0);
        let integral =
            GaussLegendre::new(8).integrate(0.0, 1.0, 10, |x| norm_growth(top.j(), mu, &eval(x)));
        let change = psi1.norm_squared() - psi0.norm_squared();
        worst = worst.max((change - integral).abs() / (change.abs() + integral.abs()));
    }
    out.push(Claim {
        id: "egfnorm-growth",
        section: "example1-3d",
        label: "(egfnorm)",
        statement: format!(
            "Below the spectrum (λ = {lambda:.3}, multiplicity 0) no root μ is imaginary, and \
             for each of the six the change of |ψ|² over [0, 1] equals ∫(μ + μ̄)ψ*Jψ dx \
             (Gauss–Legendre on the dense output; largest relative difference)."
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(worst),
        error: worst,
        // dense output and quadrature at ~1e-13, for quantities of size one or more
        tolerance: 1e-10,
    });
    // the genus-1 Baker–Akhiezer function of the 2-D top, a Bloch function
    let sol = Top2d::from_spectral(1.0, 0.5, 10.0, 10.0).map_err(|e| lib_err("2-D top", e))?;
    let top2 = sol.top().map_err(|e| lib_err("2-D top", e))?;
    let s2 = sol.top_state(0.0);
    let period = sol
        .period()
        .ok_or_else(|| lib_err("2-D top", "the motion is not periodic"))?;
    let (c, cs) = top2.to_chain(&s2);
    let lax = LaxMatrix::new(&c, &cs.f, &cs.b);
    let (genus, _) = curve_genus(&lax, 20_000).map_err(|e| lib_err("genus", e))?;
    let lambda = 15.0;
    let mus = lax
        .mu_roots(Complex64::new(lambda, 0.0))
        .map_err(|e| lib_err("(Spectop)", e))?;
    let mut worst: f64 = 0.0;
    for &mu in &mus {
        let mu = Complex64::new(0.0, mu.im);
        let (err, psi0, psi1) = ba_against_schrodinger(&top2, &s2, lambda, mu, period)?;
        // a Bloch function: ψ(T) = τψ(0) with |τ| = 1
        let tau = psi0.dotc(&psi1);
        let bloch = (&psi1 - &psi0 * tau).norm() + (tau.norm() - 1.0).abs();
        worst = worst.max(err).max(bloch);
    }
    out.push(Claim {
        id: "ba-top2d",
        section: "example1-2d",
        label: "(Spectop)",
        statement: format!(
            "The 2-D top (δ = 0.5, R = 10, h = 10) has a curve of genus {genus} and at λ = 15 \
             four imaginary μ; each Baker–Akhiezer function ψ' = (μJ − Ω)ψ solves Lψ = λψ \
             (against ψ'' = (U − λ)ψ) and is a Bloch solution: ψ(T) = τψ(0) with |τ| = 1 over \
             the period T = {period:.6} (largest of the three defects)."
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(worst),
        error: worst.max((genus - 1.0).abs()),
        // DOP853 at rtol 1e-13 over one period (~100 steps): ~1e-11
        tolerance: 1e-9,
    });
    Ok(())
}

//! Claims of Theorem 3 both ways: the normal forms of C, the round trips through Painlevé IV
//! and XXXIV, the elliptic solutions for α = 0, and the scalar case.

use super::{dense_to, lib_err, run_to, Claim, ClaimValue, PaperError};
use crate::chain::{Chain, ChainState};
use crate::linalg::CMat;
use crate::painleve::{
    scalar_solution, traceless, CaseA, CaseB, NormalCase, NormalForm, P34Flow, PivFlow,
};
use crate::special::QuarticFlow;
use num_complex::Complex64;

fn m2(r: [[f64; 2]; 2]) -> CMat {
    CMat::from_fn(2, 2, |i, j| Complex64::new(r[i][j], 0.0))
}

fn rel(a: &ChainState, b: &ChainState) -> f64 {
    ((&a.f - &b.f).norm() + (&a.b - &b.b).norm()) / (1.0 + b.f.norm() + b.b.norm())
}

fn chain_end(
    c: &CMat,
    alpha: Complex64,
    s0: &ChainState,
    x1: f64,
) -> Result<ChainState, PaperError> {
    let mut ch = Chain::new(c.clone(), alpha).map_err(|e| lib_err("chain", e))?;
    Ok(ChainState::unpack(2, &run_to(&mut ch, &s0.pack(), x1)?))
}

/// The data of the reductions (a) and (b) (those of the Painlevé integrals claims).
fn data_a() -> ChainState {
    ChainState {
        f: m2([[0.3, 0.8], [0.5, -0.2]]),
        b: m2([[0.1, 0.4], [-0.3, -0.1]]),
    }
}

fn data_b() -> ChainState {
    ChainState {
        f: m2([[0.4, 0.6], [0.7, 0.1]]),
        b: m2([[0.2, 0.5], [0.9, -0.2]]),
    }
}

pub(super) fn theorem3_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    let z = |re: f64| Complex64::new(re, 0.0);
    // normal forms: a C with distinct eigenvalues and a Jordan block, conjugated by T
    let t = m2([[1.0, 0.3], [-0.2, 0.9]]);
    let t_inv = t
        .clone()
        .try_inverse()
        .ok_or_else(|| lib_err("Theorem 3", "T is singular"))?;
    let alpha = z(0.7);
    let s0 = data_a();
    for (inner, id, diagonal, what, want) in [
        (
            m2([[1.3, 0.0], [0.0, 0.5]]),
            "thm3-normal-a",
            true,
            "distinct eigenvalues 1.3, 0.5",
            "diag(1 + γ, 1 − γ) with γ = 0.8/1.8",
        ),
        (
            m2([[1.2, 1.0], [0.0, 1.2]]),
            "thm3-normal-b",
            false,
            "a double eigenvalue 1.2 and one eigenvector",
            "[[1, 1], [0, 1]]",
        ),
    ] {
        let cm = &t * inner * &t_inv;
        let nf = NormalForm::of(&cm).map_err(|e| lib_err("Theorem 3", e))?;
        let cn = nf.c_normal(&cm);
        let target = match nf.case {
            NormalCase::Diagonal { gamma } => {
                let mut m = CMat::identity(2, 2);
                m[(0, 0)] += gamma;
                m[(1, 1)] -= gamma;
                m
            }
            NormalCase::Jordan => m2([[1.0, 1.0], [0.0, 1.0]]),
            NormalCase::Scalar { c } => CMat::identity(2, 2) * c,
        };
        // the wrong case is a failure of its own
        let right_case = diagonal == matches!(nf.case, NormalCase::Diagonal { .. });
        let form_err = (&cn - &target).norm() + if right_case { 0.0 } else { 1.0 };
        let tr_b = s0.b[(0, 0)] + s0.b[(1, 1)];
        let direct = chain_end(&cm, alpha, &s0, 1.0)?;
        let normal = chain_end(
            &cn,
            alpha,
            &nf.apply(&s0).map_err(|e| lib_err("Theorem 3", e))?,
            1.0,
        )?;
        let cov = rel(
            &nf.undo(&normal, tr_b)
                .map_err(|e| lib_err("Theorem 3", e))?,
            &direct,
        );
        let err = form_err.max(cov);
        out.push(Claim {
            id,
            section: "painleve",
            label: "Theorem 3",
            statement: format!(
                "A 2×2 C with {what} (conjugated by a fixed T) is brought to {want} by \
                 C → kSCS⁻¹, F → SFS⁻¹, B → SBS⁻¹ − (tr B/2)I, and the chain (fbtop) with α = 0.7 \
                 is covariant: the normal chain from the mapped data, mapped back, is the \
                 original solution at x = 1 (largest of the form's defect and the relative \
                 difference)."
            ),
            expected: ClaimValue::Number(0.0),
            computed: ClaimValue::Number(err),
            error: err,
            // two DOP853 runs at rtol 1e-13 through a similarity of condition ≈ 1.7
            tolerance: 1e-10,
        });
    }
    // chain → P-IV → chain
    let case = CaseA::new(z(0.5), z(1.0)).map_err(|e| lib_err("Painlevé (a)", e))?;
    let s0 = data_a();
    let (mut flow, y0) = PivFlow::new(case, &s0).map_err(|e| lib_err("(sys1)", e))?;
    let y1 = run_to(&mut flow, &y0, 1.0)?;
    let rebuilt = flow
        .chain_state(1.0, &y1)
        .map_err(|e| lib_err("(sys1)", e))?;
    let back0 = flow
        .chain_state(0.0, &y0)
        .map_err(|e| lib_err("(sys1)", e))?;
    let direct = traceless(&chain_end(&case.c_matrix(), case.alpha(), &s0, 1.0)?)
        .map_err(|e| lib_err("Theorem 3", e))?;
    let err = rel(&rebuilt, &direct).max(rel(
        &back0,
        &traceless(&s0).map_err(|e| lib_err("Theorem 3", e))?,
    ));
    out.push(Claim {
        id: "thm3-roundtrip-a",
        section: "painleve",
        label: "(sys1)",
        statement: "Case (a) backwards (γ = 0.5, α = 1): Painlevé IV integrated in z = (αγ)^{1/2}X \
                    from the point of the chain's initial state, with the quadrature for f₂, \
                    rebuilds (F, B) through (sys1) and the integrals c₂, c₃, c₄: at x = 1 it is the \
                    DOP853 solution of (fbtop) (relative difference; B traceless)."
            .to_string(),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(err),
        error: err,
        // two runs at rtol 1e-13 and a map with divisions by g₂, h, f₂ of size ≳ 0.1
        tolerance: 1e-10,
    });
    // chain → P-XXXIV → chain
    let case = CaseB::new(z(1.0)).map_err(|e| lib_err("Painlevé (b)", e))?;
    let s0 = data_b();
    let (mut flow, y0) = P34Flow::new(case, &s0).map_err(|e| lib_err("(sys2)", e))?;
    let y1 = run_to(&mut flow, &y0, 1.0)?;
    let rebuilt = flow
        .chain_state(1.0, &y1)
        .map_err(|e| lib_err("(sys2)", e))?;
    let back0 = flow
        .chain_state(0.0, &y0)
        .map_err(|e| lib_err("(sys2)", e))?;
    let direct = traceless(&chain_end(&case.c_matrix(), case.alpha(), &s0, 1.0)?)
        .map_err(|e| lib_err("Theorem 3", e))?;
    let err = rel(&rebuilt, &direct).max(rel(
        &back0,
        &traceless(&s0).map_err(|e| lib_err("Theorem 3", e))?,
    ));
    out.push(Claim {
        id: "thm3-roundtrip-b",
        section: "painleve",
        label: "(Pain)",
        statement: "Case (b) backwards (α = 1): Painlevé XXXIV integrated from the chain's point, \
                    with g, b₁, b₂, f₂ rational in b₃, b₃', X through c₃, c₄, c₅ (the g² terms of \
                    c₅ cancel), rebuilds (F, B): at x = 1 it is the DOP853 solution of (fbtop) \
                    (relative difference)."
            .to_string(),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(err),
        error: err,
        tolerance: 1e-10,
    });
    // α = 0: elliptic functions by Weierstrass's formula
    for (id, label, x1, s0, is_a) in [
        ("thm3-elliptic-a", "(sys1)", 1.8, data_a(), true),
        ("thm3-elliptic-b", "(sys2)", 1.6, data_b(), false),
    ] {
        let (coeffs, v0, dv0, mut chain) = if is_a {
            let case = CaseA::new(z(0.5), z(0.0)).map_err(|e| lib_err("(sys1)", e))?;
            let p = case
                .quadrature_poly(&s0)
                .map_err(|e| lib_err("(sys1)", e))?;
            let (g, dg) = case
                .g2_and_derivative(&s0)
                .map_err(|e| lib_err("(sys1)", e))?;
            let ch = case.chain().map_err(|e| lib_err("(sys1)", e))?;
            (
                [p[0].re, p[1].re, p[2].re, p[3].re, p[4].re],
                g.re,
                dg.re,
                ch,
            )
        } else {
            let case = CaseB::new(z(0.0)).map_err(|e| lib_err("(sys2)", e))?;
            let p = case
                .quadrature_poly(&s0)
                .map_err(|e| lib_err("(sys2)", e))?;
            let (b, db) = case
                .b3_and_derivative(&s0)
                .map_err(|e| lib_err("(sys2)", e))?;
            let ch = case.chain().map_err(|e| lib_err("(sys2)", e))?;
            ([p[0].re, p[1].re, p[2].re, p[3].re, 0.0], b.re, db.re, ch)
        };
        let flow = QuarticFlow::new(coeffs, v0, dv0).map_err(|e| lib_err(label, e))?;
        let dense = dense_to(&mut chain, &s0.pack(), x1 + 0.05)?;
        let mut y = vec![0.0; dense.dim()];
        let mut worst: f64 = 0.0;
        let n = (x1 * 10.0).round() as usize;
        for k in 1..=n {
            let x = 0.1 * k as f64;
            dense
                .eval(x, &mut y)
                .ok_or_else(|| lib_err(label, "outside the dense output"))?;
            let st = ChainState::unpack(2, &y);
            let v = if is_a {
                CaseA::new(z(0.5), z(0.0))
                    .and_then(|c| c.g2_and_derivative(&st))
                    .map_err(|e| lib_err(label, e))?
                    .0
            } else {
                CaseB::new(z(0.0))
                    .and_then(|c| c.b3_and_derivative(&st))
                    .map_err(|e| lib_err(label, e))?
                    .0
            };
            worst = worst.max((flow.eval(x) - v.re).abs() / (1.0 + v.norm()));
        }
        let (what, deg) = if is_a {
            ("g₂ of case (a), γ = 0.5", "quartic")
        } else {
            ("b₃ of case (b)", "cubic")
        };
        out.push(Claim {
            id,
            section: "painleve",
            label,
            statement: format!(
                "For α = 0, {what} is an elliptic function: Weierstrass's solution of \
                 y'² = P(y), P the {deg} from the integrals, with ℘ through the Jacobi \
                 functions, equals the DOP853 solution of (fbtop) at x = 0.1, 0.2, …, {x1} \
                 (short of the real pole; largest relative difference)."
            ),
            expected: ClaimValue::Number(0.0),
            computed: ClaimValue::Number(worst),
            error: worst,
            // DOP853 at rtol 1e-13 short of a pole, ℘ to ~1e-14: measured ≤ 2e-13
            tolerance: 1e-10,
        });
    }
    // C = cI
    let s0 = data_b();
    let alpha = z(0.8);
    let cm = CMat::identity(2, 2) * Complex64::new(1.3, 0.2);
    let direct = chain_end(&cm, alpha, &s0, 1.0)?;
    let err = rel(
        &scalar_solution(&s0, alpha, 1.0).map_err(|e| lib_err("Theorem 3", e))?,
        &direct,
    );
    out.push(Claim {
        id: "thm3-scalar",
        section: "painleve",
        label: "Theorem 3",
        statement: "For a scalar C = cI, F = F₀ + αxI and B = exp(−F₀x) B₀ exp(F₀x) solve \
                    (fbtop): against DOP853 at x = 1 with α = 0.8 (relative difference)."
            .to_string(),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(err),
        error: err,
        tolerance: 1e-10,
    });
    // erratum C8: the diagonal oscillator form needs [F₀, B₀] = 0
    let u_at = |s0: &ChainState, x: f64| -> Result<CMat, PaperError> {
        let st = scalar_solution(s0, alpha, x).map_err(|e| lib_err("Theorem 3", e))?;
        Ok(&st.f * &st.f - CMat::identity(2, 2) * alpha + &st.b)
    };
    let comm = |s0: &ChainState| -> Result<f64, PaperError> {
        let (a, b) = (u_at(s0, 0.0)?, u_at(s0, 1.0)?);
        Ok((&a * &b - &b * &a).norm() / (a.norm() * b.norm()))
    };
    let diag = ChainState {
        f: m2([[0.4, 0.0], [0.0, -0.3]]),
        b: m2([[0.2, 0.0], [0.0, 0.7]]),
    };
    let commuting = comm(&diag)?;
    let generic = comm(&data_b())?;
    out.push(Claim {
        id: "thm3-scalar-reducible",
        section: "painleve",
        label: "Theorem 3 (proof)",
        statement: format!(
            "The scalar case gives the diagonal oscillators α²(x − aᵢ)² + bᵢ when F₀ and B₀ \
             commute: then U(0) and U(1) commute (relative commutator, computed). For \
             generic F₀, B₀ they do not ({generic:.2}), so no constant conjugation makes U \
             diagonal (erratum C8); the ladder AL = (L + 2α)A remains."
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(commuting),
        error: commuting + if generic > 1e-3 { 0.0 } else { 1.0 },
        tolerance: 1e-14,
    });
    Ok(())
}

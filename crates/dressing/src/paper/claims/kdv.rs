//! Claims of section 8: the recursion and the flows (vt), isospectrality and commutation of
//! the flows on the 2-D top's potential (Utoptil), and the Novikov equations (Nov) of the
//! closed chain of period 3.

use super::{lib_err, Claim, ClaimValue, PaperError};
use crate::exact::example1::Top2d;
use crate::kdv::novikov::NovikovResidual;
use crate::kdv::symbolic::{self, DiffPoly, Rational};
use crate::kdv::{self, FieldKind, Flow, KdvOptions, KdvSolver, PeriodicField};
use crate::ode::{Control, Dop853, Dop853Options};

/// The printed (vt), t₀ … t₃.
fn printed_vt() -> [DiffPoly; 4] {
    let w = |word: &[u8], k: i128| DiffPoly::word(word.to_vec(), Rational::int(k));
    [
        DiffPoly::identity(),
        DiffPoly::letter(1),
        DiffPoly::letter(3).plus(&w(&[1, 1], -6)),
        DiffPoly::letter(5)
            .plus(&w(&[1, 3], -10))
            .plus(&w(&[3, 1], -10))
            .plus(&w(&[2, 2], -10))
            .plus(&w(&[1, 1, 1], 40)),
    ]
}

/// The 2-D top's potential (Utoptil) on `points` grid points (default: the grid that
/// resolves it, [`kdv::choose_grid`]).
fn top2d_field(points: Option<usize>) -> Result<PeriodicField, PaperError> {
    let sol = Top2d::from_spectral(1.0, 0.5, 2.0, 4.0).map_err(|e| lib_err("2-D top", e))?;
    kdv::choose_grid(&sol.potential(), FieldKind::Potential, points)
        .map_err(|e| lib_err("(Utoptil) on a grid", e))
}

/// `flow` applied to `u` through `times` at the local tolerance `rtol`; a run that stops
/// early is an error.
fn run_flow(
    u: &PeriodicField,
    flow: &Flow,
    times: &[f64],
    rtol: f64,
) -> Result<kdv::KdvRun, PaperError> {
    let mut s = KdvSolver::new(u, flow).map_err(|e| lib_err("(vt)", e))?;
    let opts = KdvOptions {
        rtol,
        ..Default::default()
    };
    let run = s
        .run(u, times, &opts, &mut |_| {})
        .map_err(|e| lib_err("(vt)", e))?;
    match run.stopped {
        Some(e) => Err(lib_err("(vt)", e)),
        None => Ok(run),
    }
}

/// The matrix KdV flow t₂ of (vt) applied to the 2-D top's potential for times `times`.
pub(crate) fn top2d_under_t2(times: &[f64]) -> Result<kdv::KdvRun, PaperError> {
    run_flow(&top2d_field(None)?, &Flow::Hierarchy(2), times, 1e-12)
}

pub(super) fn kdv_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    // (vt) from the recursion, exactly
    let want = printed_vt();
    let mut mismatched = 0.0;
    for (k, w) in want.iter().enumerate() {
        let got = symbolic::flow(k).map_err(|e| lib_err("the recursion of section 8", e))?;
        if &got != w {
            mismatched += 1.0;
        }
    }
    out.push(Claim {
        id: "kdv-recursion",
        section: "kdv",
        label: "(vt)",
        statement: "The recursion −4Q_{k+1} = R(Q_k) from Q₀ = I, computed exactly on \
                    noncommutative differential polynomials in V (D⁻¹ by exact linear algebra, \
                    no integration constants), gives the printed flows V_{t₀} … V_{t₃} after \
                    normalising the coefficient of V_{2k−1} to 1 (number of flows that differ), \
                    with R = D² − 4ad⁺_{V_x} + 2D⁻¹ad⁺_{V_xx} + 4(D⁻¹ad_{V_x})² (erratum C9: the \
                    printed R has ad⁺_{V_x} in the third term and ad⁺ in the last)."
            .to_string(),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(mismatched),
        error: mismatched,
        // exact rational arithmetic
        tolerance: 0.0,
    });
    let printed = symbolic::printed_recursion(&DiffPoly::identity())
        .map_err(|e| lib_err("the printed recursion", e))?;
    let bare_v = printed.terms().filter(|(w, _)| w.contains(&0)).count() as f64;
    out.push(Claim {
        id: "kdv-printed-recursion",
        section: "kdv",
        label: "(vt)",
        statement: format!(
            "The recursion operator exactly as printed maps Q₀ = I to {printed} (V_0 = V \
             itself in two words): terms of the wrong weight, so it cannot generate (vt) \
             (number of words with V itself; erratum C9)."
        ),
        expected: ClaimValue::Number(2.0),
        computed: ClaimValue::Number(bare_v),
        error: (bare_v - 2.0).abs(),
        tolerance: 0.0,
    });
    // isospectrality of t₂ on the 2-D top's potential
    let run = top2d_under_t2(&[0.5])?;
    let (u0, u1) = (&run.snapshots[0].field, &run.snapshots[1].field);
    let check = kdv::evolve::spectral_check(u0, u1).map_err(|e| lib_err("(vt)", e))?;
    // (Utoptil) is real symmetric: the edges are compared by Hill's method
    let kdv::SpectralCheck::Edges { lambda_max, .. } = &check else {
        return Err(lib_err(
            "(vt)",
            "(Utoptil) is not real symmetric on the grid",
        ));
    };
    let moved = u0.max_difference(u1);
    out.push(Claim {
        id: "kdv-isospectral-top2d",
        section: "kdv",
        label: "(vt)",
        statement: format!(
            "The matrix KdV flow t₂ (U_t = U_xxx − 3(UU_x + U_xU)) moves the potential \
             (Utoptil) of the 2-D top (δ = 0.5, r = 2, h = 4) by up to {moved:.2} over t ∈ \
             [0, 0.5] ({} steps of ETDRK4 on {} points), but its periodic and antiperiodic \
             eigenvalues below λ = {lambda_max:.1} stay fixed (largest change).",
            run.steps,
            u0.grid().points(),
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(check.max_drift()),
        error: check.max_drift(),
        // local tolerance 1e-12 over a few thousand steps; Hill eigenvalues to ~1e-13
        tolerance: 1e-10,
    });
    // t₂ and t₃ commute; a coarser grid keeps t₃ (fifth order) cheap (the solver refuses a
    // grid that does not resolve the potential)
    let small = top2d_field(Some(64))?;
    let s = 0.01;
    let flow_to = |u: &PeriodicField, f: &Flow| -> Result<PeriodicField, PaperError> {
        Ok(run_flow(u, f, &[s], 1e-13)?.snapshots[1].field.clone())
    };
    let (t2, t3) = (Flow::Hierarchy(2), Flow::Hierarchy(3));
    let a = flow_to(&flow_to(&small, &t2)?, &t3)?;
    let b = flow_to(&flow_to(&small, &t3)?, &t2)?;
    let diff = a.max_difference(&b);
    let step = a.max_difference(&small);
    out.push(Claim {
        id: "kdv-commuting-flows",
        section: "kdv",
        label: "(vt)",
        statement: format!(
            "The flows t₂ and t₃ commute: on the 2-D top's potential, t₂ then t₃ for s = {s} \
             each and t₃ then t₂ agree (largest difference of U), while the two steps move U \
             by {step:.2e}."
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(diff),
        error: diff,
        // the integration error at rtol 1e-13 over the four runs
        tolerance: 1e-10,
    });
    // (Nov) along the period-3 chain
    let (chain, f, b) = super::lattice::period3_example(0.0)?;
    let y0 = chain.pack(&f, &b);
    let mut states = vec![y0.clone()];
    let mut sys = chain.clone();
    Dop853::new(Dop853Options {
        rtol: 1e-12,
        atol: 1e-14,
        ..Default::default()
    })
    .solve(&mut sys, 0.0, &y0, 1.0, &mut [], |st| {
        states.push(st.y_new().to_vec());
        Control::Continue
    })
    .map_err(|e| lib_err("(perN)", e))?;
    let mut worst = 0.0f64;
    for y in &states {
        let (fs, bs) = chain.try_unpack(y).map_err(|e| lib_err("(perN)", e))?;
        let r = NovikovResidual::new(&chain, &fs, &bs).map_err(|e| lib_err("(Nov)", e))?;
        worst = worst.max(r.relative());
    }
    out.push(Claim {
        id: "nov-period3",
        section: "kdv",
        label: "(Nov)",
        statement: format!(
            "Along the 2×2 chain (fbx) of period 3 (perN, α = 0), at the {} step ends of a DOP853 \
             run over [0, 1], the operator A = C⁻¹A₃A₂A₁ (A_n = D + F_n) commutes with \
             L₁ = −D² + U₁: every coefficient of [A, L₁], from the exact Taylor series of the \
             chain at the point, vanishes (largest relative coefficient).",
            states.len()
        ),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(worst),
        error: worst,
        // compositions of Taylor series in double precision
        tolerance: 1e-13,
    });
    Ok(())
}

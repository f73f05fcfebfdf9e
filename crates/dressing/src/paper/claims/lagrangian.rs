//! Claims of the Lagrangian structures: (Lagran) for the frame of the 3-D top (with the sign
//! of its potential term as the motion needs it, and as printed), the Lagrangian of (vxx),
//! and that of the φ-form of (fbtop) under (phiB).

use super::{dense_to, fixed, lib_err, vxx_example, Claim, ClaimValue, PaperError};
use crate::chain::{Chain, ChainState};
use crate::exact::example1::top3d;
use crate::lagrangian::{
    gl_basis, so_basis, worst_defect, FrameLagrangian, Path, PhiChain, PhiLagrangian, VLagrangian,
};
use crate::linalg::CMat;
use crate::reduction::VChain;
use num_complex::Complex64;

/// The radius of the circle of complex ε on which d/dε is taken (see
/// [`crate::lagrangian::first_variation`]).
const RADIUS: f64 = 0.1;

/// A defect of a DOP853 path at rtol 1e-13: the trajectory's relative error (~1e-13) plus
/// rounding of Cauchy's integral (~ε_mach·max|S|/RADIUS ≈ 1e-14 of the variation); measured
/// ≤ 3e-13 here and on random data in d = 2..5.
const DEFECT_TOL: f64 = 1e-11;

pub(super) fn lagrangian_claims(out: &mut Vec<Claim>) -> Result<(), PaperError> {
    // (Lagran): the 3-D top of the figure (set 1) over x ∈ [0, 2]
    let (mut top, s) = top3d(1).map_err(|e| lib_err("3-D top", e))?;
    let y0 = top.pack(&s);
    let dense = dense_to(&mut top, &y0, 2.0)?;
    let to_c = |a: &nalgebra::DMatrix<f64>| a.map(|v| Complex64::new(v, 0.0));
    let path = Path::from_dense(&dense, 0.0, 2.0, 20, 8, |y| {
        let st = top.unpack(y);
        (to_c(&st.omega), to_c(&st.p))
    })
    .ok_or_else(|| lib_err("(Lagran)", "the dense output does not cover [0, 2]"))?;
    let ks = so_basis(3);
    let (defect, _) = worst_defect(&FrameLagrangian::new(top.j()), &path, &ks, 3, RADIUS);
    out.push(Claim {
        id: "lagran-frame",
        section: "theorem2",
        label: "(Lagran)",
        statement: "The motion of the 3-D top (set 1) with its frame Q (Q⁻¹Q' = Ω, P = Q⁻¹AQ) \
                    makes the action of ½ tr J(Q⁻¹Q')² + ½ tr JQ⁻¹AQ stationary: the first \
                    variation along Q → Q exp(ε sin(nπx/2) K), K ∈ so(3), n = 1, 2, 3, over \
                    x ∈ [0, 2], computed from the action alone (Cauchy's integral in ε), is zero \
                    (largest |δT + δV| against the largest |δT| + |δV|). The potential term enters with a plus \
                    (erratum C7)."
            .to_string(),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(defect),
        error: defect,
        tolerance: DEFECT_TOL,
    });
    let (printed, _) = worst_defect(&FrameLagrangian::as_printed(top.j()), &path, &ks, 3, RADIUS);
    let err = (printed - 1.0).abs();
    out.push(Claim {
        id: "lagran-printed-sign",
        section: "theorem2",
        label: "(Lagran)",
        statement: "With the sign printed in (Lagran), ½ tr J(Q⁻¹Q')² − ½ tr JQ⁻¹AQ, the same \
                    path is not stationary: the kinetic and potential variations add instead of \
                    cancelling, so the relative defect is 1 (the printed Lagrangian describes \
                    the top with the torque reversed; erratum C7)."
            .to_string(),
        expected: ClaimValue::Number(1.0),
        computed: ClaimValue::Number(printed),
        error: err,
        // δT = −δV to the accuracy of the first claim, so the defect is 1 to the same order
        tolerance: DEFECT_TOL,
    });
    // (vxx): tr C⁻¹(V'² + 2VV'V)
    let d = 3;
    let (cm, v0, dv0) = vxx_example();
    let mut vc = VChain::new(cm.clone()).map_err(|e| lib_err("(vxx)", e))?;
    let dense = dense_to(&mut vc, &VChain::pack(&v0, &dv0), 1.5)?;
    let path = Path::from_dense(&dense, 0.0, 1.5, 20, 8, |y| vc.unpack(y))
        .ok_or_else(|| lib_err("(vxx)", "the dense output does not cover [0, 1.5]"))?;
    let lag = VLagrangian::new(&cm).ok_or_else(|| lib_err("(vxx)", "C is singular"))?;
    let (defect, _) = worst_defect(&lag, &path, &gl_basis(d), 2, RADIUS);
    out.push(Claim {
        id: "lagran-vxx",
        section: "chain",
        label: "(vxx)",
        statement: "(vxx) is the Euler–Lagrange equation of tr C⁻¹(V'² + 2VV'V): along its \
                    DOP853 solution for a generic 3×3 C over x ∈ [0, 1.5], the first variation \
                    of the action in each of the 18 real directions of gl(3, ℂ) (two modes) is \
                    zero (largest relative defect)."
            .to_string(),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(defect),
        error: defect,
        tolerance: DEFECT_TOL,
    });
    // the φ-form of (fbtop) with α = 0: tr C((φ'φ⁻¹)² + φΛφ⁻¹)
    let s0 = ChainState {
        f: fixed(d, 0.7) * Complex64::new(0.3, 0.0),
        b: fixed(d, 1.1) * Complex64::new(0.3, 0.0),
    };
    let chain =
        Chain::new(cm.clone(), Complex64::new(0.0, 0.0)).map_err(|e| lib_err("chain", e))?;
    let mut pc = PhiChain::new(chain);
    let dense = dense_to(&mut pc, &PhiChain::pack(&s0, &CMat::identity(d, d)), 1.5)?;
    let path = Path::from_dense(&dense, 0.0, 1.5, 20, 8, |y| pc.phi_and_derivative(y))
        .ok_or_else(|| lib_err("(phiB)", "the dense output does not cover [0, 1.5]"))?;
    let lag = PhiLagrangian::new(cm, s0.b.clone());
    let (defect, _) = worst_defect(&lag, &path, &gl_basis(d), 2, RADIUS);
    out.push(Claim {
        id: "lagran-phi",
        section: "chain",
        label: "(phiB)",
        statement: "Under (phiB), F = −φ'φ⁻¹ and B = φΛφ⁻¹, the chain (fbtop) with α = 0 is the \
                    Euler–Lagrange equation of tr C((φ'φ⁻¹)² + φΛφ⁻¹): along φ' = −Fφ, φ(0) = I, \
                    Λ = B(0), for the same C over x ∈ [0, 1.5], the first variation in every \
                    direction of gl(3, ℂ) is zero (largest relative defect)."
            .to_string(),
        expected: ClaimValue::Number(0.0),
        computed: ClaimValue::Number(defect),
        error: defect,
        tolerance: DEFECT_TOL,
    });
    Ok(())
}

//! The data of the paper's figures, as arrays: curves as branches of points, bands, markers.
//! A renderer (the `figures` command, a notebook) only lays them out and draws them.
//!
//! Every curve is computed as single-valued branches over the vertical variable (ρ or y):
//! for (chareq) and (Spectop) the two roots λ of a quadratic in λ, for (spectop) the d
//! eigenvalues λ of the Hermitian matrix `P + y²J² + iyM`
//! ([`crate::spectral::algebraic::curve_lambdas`]). Sampling over the vertical variable
//! leaves no gaps at the folds of the curve, where a λ-grid trace would. Each figure carries
//! the largest residual of its points in the curve's own equation, an independent check that
//! the branches lie on it.

use super::PaperError;
use crate::exact::example1::{self, BandFormula, Top2d, Top3dSet, TOP3D_SETS};
use crate::exact::example2::{self, OscillatorChain};
use crate::spectral::algebraic::{curve_lambdas, AlgebraicSpectrum};
use crate::spectral::bands::ClosedGap;
use crate::spectral::{Band, Potential};

/// A branch of a curve: points `(λ, v)` with v the vertical variable, in order of v.
pub type Branch = Vec<(f64, f64)>;

fn fail(step: &str, e: impl std::fmt::Display) -> PaperError {
    PaperError {
        step: step.to_string(),
        message: e.to_string(),
    }
}

/// `n + 1` equally spaced points from `lo` to `hi`.
pub fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..=n)
        .map(|i| lo + (hi - lo) * i as f64 / n as f64)
        .collect()
}

/// One panel of the figure of Example 2: the real curve (chareq) of the pseudo-Mathieu
/// potential (A) for one A, its bands and its closed gaps.
#[derive(Debug, Clone, PartialEq)]
pub struct PseudoMathieuPanel {
    /// The amplitude A of (A).
    pub a: f64,
    /// `λ₋(ρ) = 1 + ρ² − √(4ρ² + A²)` and `λ₊(ρ) = 1 + ρ² + √(4ρ² + A²)`, the roots of
    /// (chareq) as a quadratic in λ, over the ρ asked for.
    pub branches: [Branch; 2],
    /// The bands (closed form of [`example2::bands`]).
    pub bands: Vec<Band>,
    /// The closed gaps (ρ ∈ ℤ, [`example2::closed_gaps`]).
    pub closed_gaps: Vec<ClosedGap>,
    /// The largest `|chareq(A, ρ, λ)| / (1 + λ²)` over the branch points.
    pub residual: f64,
}

/// The panel of Example 2 for amplitude `a` over `rhos`, with the closed gaps up to order
/// `gaps` (see [`PseudoMathieuPanel`]).
pub fn pseudo_mathieu(a: f64, rhos: &[f64], gaps: usize) -> Result<PseudoMathieuPanel, PaperError> {
    let what = "the pseudo-Mathieu figure";
    let mut residual = 0.0_f64;
    let branches = [-1.0_f64, 1.0].map(|sign| {
        rhos.iter()
            .map(|&r| {
                let l = 1.0 + r * r + sign * (4.0 * r * r + a * a).sqrt();
                let res = example2::chareq(a, r.into(), l.into()).norm() / (1.0 + l * l);
                residual = residual.max(res);
                (l, r)
            })
            .collect()
    });
    Ok(PseudoMathieuPanel {
        a,
        branches,
        bands: example2::bands(a).map_err(|e| fail(what, e))?,
        closed_gaps: example2::closed_gaps(a, gaps).map_err(|e| fail(what, e))?,
        residual,
    })
}

/// The parameters of the figure of the exotic oscillator (pot2): α, k, γ and ω₁ − ω₀.
pub const OSCILLATOR_PARAMETERS: (f64, f64, f64, f64) = (1.0, 0.5, 0.05, 0.0);

/// The entries of the exotic oscillator (pot2) at `xs` for [`OSCILLATOR_PARAMETERS`]:
/// `[U₁₁, U₁₂, U₂₂]`, each over `xs` (the potential is real symmetric).
pub fn oscillator_potential(xs: &[f64]) -> Result<[Vec<f64>; 3], PaperError> {
    let (alpha, k, gamma, phase) = OSCILLATOR_PARAMETERS;
    let osc = OscillatorChain::from_gamma(alpha, k, gamma, phase)
        .map_err(|e| fail("the oscillator figure", e))?;
    let pot = osc.exotic_oscillator();
    let mut out = [Vec::new(), Vec::new(), Vec::new()];
    for &x in xs {
        let u = pot.eval(x);
        out[0].push(u[(0, 0)].re);
        out[1].push(u[(0, 1)].re);
        out[2].push(u[(1, 1)].re);
    }
    Ok(out)
}

/// The real parts of the four solutions of (phieq) of the figure ([`example2::FIGURE_DATA`],
/// k = 0.5, γ = 0.05) at `xs`, one vector per solution.
pub fn oscillator_phieq(xs: &[f64]) -> Result<Vec<Vec<f64>>, PaperError> {
    example2::phieq_figure(xs).map_err(|e| fail("the (phieq) figure", e))
}

/// One panel of the figure of Example 1: the real curve (Spectop) of the 2-D top with
/// `δ = J₂/J₁`, R and h, its bands by the closed form, and the multiplicity computed
/// independently on a λ grid by the Sturm count of the algebraic route.
#[derive(Debug, Clone, PartialEq)]
pub struct Top2dPanel {
    /// The energy h.
    pub h: f64,
    /// The roots `λ = (cρ² ∓ √((c² − 4)ρ⁴ + 4hρ² + 4R²))/2`, c = δ + 1/δ, of (Spectop) as a
    /// quadratic in λ, over the ρ asked for.
    pub branches: [Branch; 2],
    /// The bands of the closed form ([`BandFormula`]).
    pub bands: Vec<Band>,
    /// The lowest edge λ₀ (case B), if any.
    pub lambda0: Option<f64>,
    /// `(λ, multiplicity)` on the λ grid asked for, by [`AlgebraicSpectrum::multiplicity`].
    pub strip: Vec<(f64, usize)>,
    /// The largest residual of the branch points in the curve's own coefficients
    /// ([`example1::Spectop::rho_coefficients`]), relative to `1 + λ² + ρ⁴`.
    pub residual: f64,
}

/// The panel of Example 1 for `(δ, R, h)` (J₁ = 1) over `rhos`, the strip over `lambdas`.
pub fn top2d_curves(
    delta: f64,
    r: f64,
    h: f64,
    rhos: &[f64],
    lambdas: &[f64],
) -> Result<Top2dPanel, PaperError> {
    let what = "the 2-D top figure";
    let top = Top2d::from_spectral(1.0, delta, r, h).map_err(|e| fail(what, e))?;
    let curve = top.spectral_curve();
    let formula = BandFormula::new(delta, r, h).map_err(|e| fail(what, e))?;
    let spec =
        AlgebraicSpectrum::from_top(&top.top().map_err(|e| fail(what, e))?, &top.top_state(0.0))
            .map_err(|e| fail(what, e))?;
    let c = delta + 1.0 / delta;
    let mut residual = 0.0_f64;
    let branches = [-1.0_f64, 1.0].map(|sign| {
        rhos.iter()
            .map(|&q| {
                let z = q * q;
                let disc = (c * c - 4.0) * z * z + 4.0 * h * z + 4.0 * r * r;
                let l = 0.5 * (c * z + sign * disc.sqrt());
                let k = curve.rho_coefficients(l);
                let res = (k[0] * z * z + k[1] * z + k[2]).abs() / (1.0 + l * l + z * z);
                residual = residual.max(res);
                (l, q)
            })
            .collect()
    });
    Ok(Top2dPanel {
        h,
        branches,
        bands: formula.bands(),
        lambda0: formula.lambda0,
        strip: lambdas.iter().map(|&l| (l, spec.multiplicity(l))).collect(),
        residual,
    })
}

/// One panel of the 3-D figure: the real curve (spectop) of one parameter set, and its
/// bands by the algebraic route of Theorem 4.
#[derive(Debug, Clone, PartialEq)]
pub struct Top3dPanel {
    /// The parameter set (one of [`TOP3D_SETS`]).
    pub set: Top3dSet,
    /// The d = 3 branches: the k-th eigenvalue λ of `P + y²J² + iyM` over the y asked for.
    pub branches: Vec<Branch>,
    /// The bands in the λ window asked for.
    pub bands: Vec<Band>,
    /// The dimension d (the multiplicities are at most 2d).
    pub dim: usize,
}

/// The panel of set `n` (1 to 4) of the 3-D figure over `ys`, the bands on `window`.
pub fn top3d_curves(n: usize, ys: &[f64], window: (f64, f64)) -> Result<Top3dPanel, PaperError> {
    let what = "the 3-D top figure";
    let set = *TOP3D_SETS
        .get(n.wrapping_sub(1))
        .ok_or_else(|| fail(what, format!("there is no parameter set {n} (1 to 4)")))?;
    let (top, state) = example1::top3d(n).map_err(|e| fail(what, e))?;
    let spec = AlgebraicSpectrum::from_top(&top, &state).map_err(|e| fail(what, e))?;
    let d = spec.dim();
    let mut branches: Vec<Branch> = vec![Vec::new(); d];
    for &y in ys {
        for (k, l) in curve_lambdas(&top, &state, y)
            .into_iter()
            .enumerate()
            .take(d)
        {
            branches[k].push((l, y));
        }
    }
    Ok(Top3dPanel {
        set,
        branches,
        bands: spec.bands(window.0, window.1),
        dim: d,
    })
}

/// One time of [`kdv_top2d`]: t, the grid points, and U₁₁, U₁₂, U₂₂ there.
pub type KdvSnapshot = (f64, Vec<f64>, [Vec<f64>; 3]);

/// The figure of [`kdv_top2d`]: the snapshots, the period of the potential, and the largest
/// change of its periodic and antiperiodic eigenvalues between the first and the last time.
#[derive(Debug, Clone, PartialEq)]
pub struct KdvFigure {
    /// The snapshots.
    pub snapshots: Vec<KdvSnapshot>,
    /// The period T (the grid covers [0, T)).
    pub period: f64,
    /// The largest change of an edge.
    pub edge_drift: f64,
}

/// The 2-D top's potential (Utoptil) under the matrix KdV flow t₂ of (vt) at t = 0 and
/// `times` (a figure drawn for section 8, [`KdvFigure`]).
pub fn kdv_top2d(times: &[f64]) -> Result<KdvFigure, PaperError> {
    let run = super::claims::kdv::top2d_under_t2(times)?;
    let first = &run.snapshots[0].field;
    let last = &run.snapshots[run.snapshots.len() - 1].field;
    let drift = crate::kdv::evolve::spectral_check(first, last)
        .map_err(|e| fail("(vt)", e))?
        .max_drift();
    let snapshots = run
        .snapshots
        .iter()
        .map(|s| {
            let g = s.field.grid();
            let xs: Vec<f64> = (0..g.points()).map(|p| g.x(p)).collect();
            let u = s.field.samples();
            let entry = |i: usize, j: usize| u.iter().map(|m| m[(i, j)].re).collect::<Vec<f64>>();
            (s.t, xs, [entry(0, 0), entry(0, 1), entry(1, 1)])
        })
        .collect();
    Ok(KdvFigure {
        snapshots,
        period: first.grid().period(),
        edge_drift: drift,
    })
}

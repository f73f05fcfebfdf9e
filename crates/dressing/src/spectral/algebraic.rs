//! The algebraic route of Theorem 4 to the band structure of the top's Schrödinger operator
//! `L = −D² + U`, `U = Ω² − Ω' + P` (schbog).
//!
//! **The curve.** A joint eigenfunction of `L` and `J⁻¹(D + Ω)` satisfies `ψ' = (μJ − Ω)ψ`
//! and `(μ²J² − μM − P + λI)ψ = 0`, so `(μ, λ)` lies on the spectral curve (spectop)
//! `det(μ²J² − μM − P + λI) = 0`, `M = JΩ + ΩJ`. By (egfnorm), `d|ψ|²/dx = (μ + μ̄)ψ†Jψ`, and
//! `J > 0`, so ψ is bounded exactly when μ is purely imaginary. With `μ = iy`,
//! `H(y) = λI − P − y²J² − iyM` is Hermitian for real y and λ, `q(y) = det H(y)` is real and
//! even, and `q(y) = r(y²; λ)` with
//!
//! ```text
//! r(z; λ) = Σ_{k+b ≤ d} r_kb z^k λ^b,   r_{k,d−k} from det(λ − zJ²),  r(0; λ) = det(λ − P),
//! ```
//!
//! of exact degree d in z (leading coefficient `(−1)^d Π J_k²`) and degree d in λ. The
//! multiplicity of the spectrum at λ is the number of real y, i.e. `2·#{z > 0 : r(z; λ) = 0}`
//! (plus one for the root y = 0 at an eigenvalue of P); for λ above the largest eigenvalue of P
//! it is the maximal `2d` (Theorem 4).
//!
//! **Edges.** The count changes only where a real root z passes through 0 (then
//! `r(0; λ) = det(λ − P) = 0`: λ is an eigenvalue of P and μ = 0 is on the curve) or where two
//! real roots collide (`Disc_z r(·; λ) = 0`, a polynomial of degree ≤ d(d − 1) in λ); a
//! collision of two *positive* roots is a resonance-type edge, like λ0 of Example 1, case B
//! (erratum E6: four Floquet multipliers collide pairwise on the unit circle). All edges lie
//! in `[λ_low, max spec P]`, `λ_low = −‖P‖ − ‖M‖²/(4 min J_k²)`: below λ_low, H(y) is negative
//! definite for every real y, so the spectrum starts above it; above max spec P the
//! multiplicity is 2d.
//!
//! **Method.** Everything is computed once in [`AlgebraicSpectrum::new`]:
//! 1. the coefficients of r from [`SpectralCurve`] (interpolation of (spectop) on a torus),
//!    with the J-only and z⁰ terms set from `det(λ − zJ²)` and the eigenvalues of P;
//! 2. the real roots of `Disc_z r` in `[λ_low, max spec P]`: Chebyshev interpolation on 8d
//!    pieces (the discriminant spans many orders of magnitude, an interpolant's error is
//!    absolute), roots from the balanced colleague matrix of each piece, each polished by
//!    Newton's method on `r = ∂_z r = 0` in (z, λ) (quadratic convergence at a simple fold);
//! 3. the multiplicity just below and above each candidate and inside each interval between
//!    candidates, by a Sturm sequence in double-double arithmetic; if the samples of an
//!    interval disagree (a root lost to round-off), the change is located by bisection on the
//!    Sturm count, polished, and added.
//!
//! Candidates where the multiplicity does not change (collisions of negative roots, crossings,
//! tangencies) are kept as critical values that are not edges. J need not be ordered (the
//! paper's section assumes `J_1 ≥ … ≥ J_d`, its 3-D figure uses increasing J, erratum E9).
//!
//! **Convention for λ.** The λ here is the spectral parameter of `L = −D² + Ω² − Ω' + P`
//! (schbog), with no shift. In Example 1, `Ω² = −ω² I = −(H0 − βu) I`: that is where the
//! `−H0 I` of (Utop) and (Utoptil) comes from, so the λ of (spectop) and of (Spectop) is the λ
//! of `L = −D² + Ũ` with Ũ exactly as printed, `−H0 I` included (erratum E6).
//!
//! The misprints involved are items E4, E6 and E9 of docs/errata.md.

use crate::lax::{LaxMatrix, SpectralCurve};
use crate::linalg::{self, CMat, LinalgError};
use crate::poly;
pub use crate::spectral::Band;
use crate::spectral::EdgeKind;
use crate::top::{RMat, Top, TopError, TopState};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Candidates closer than this (relative to the λ-scale) are merged into one: the multiplicity
/// cannot be sampled reliably between them, and bands narrower than this are not resolved.
const MERGE_REL: f64 = 1e-9;
/// The discriminant counts as identically zero when the scale-free discriminant
/// ([`relative_separation`]) of the roots of `r(·; λ)` stays below this at every interpolation
/// point: a root that is double in exact arithmetic gives `~ε ≈ 1e-16` (triple: far less), while
/// this value still means two roots within a relative `1e-6` of each other on the whole circle.
const DISC_ZERO_REL: f64 = 1e-12;

/// Why an [`AlgebraicSpectrum`] cannot be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AlgebraicError {
    /// `J` is empty.
    #[error("J is empty: the dimension d must be at least 1")]
    Empty,
    /// A matrix has the wrong size.
    #[error("{name} has size {rows}×{cols}, expected {d}×{d} (d = {d} from J)")]
    Shape {
        /// Name of the matrix.
        name: &'static str,
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
        /// The dimension set by J.
        d: usize,
    },
    /// An entry is NaN or infinite.
    #[error("{0} has an entry that is not a finite number")]
    NonFinite(&'static str),
    /// An entry of J is not positive: Theorem 4 needs `J > 0` for (egfnorm).
    #[error(
        "J_{index} = {value}: Theorem 4 needs J = diag(J_1, ..., J_d) with every J_k > 0 \
         (boundedness criterion (egfnorm))"
    )]
    NonPositiveJ {
        /// Index (1-based).
        index: usize,
        /// The entry.
        value: f64,
    },
    /// M is not skew-symmetric.
    #[error("M must be skew-symmetric, but M[{i}][{j}] = {a} and M[{j}][{i}] = {b} (from 1)")]
    NotSkew {
        /// Row (1-based).
        i: usize,
        /// Column (1-based).
        j: usize,
        /// `M_ij`.
        a: f64,
        /// `M_ji`.
        b: f64,
    },
    /// P is not symmetric.
    #[error("P must be symmetric, but P[{i}][{j}] = {a} and P[{j}][{i}] = {b} (from 1)")]
    NotSymmetric {
        /// Row (1-based).
        i: usize,
        /// Column (1-based).
        j: usize,
        /// `P_ij`.
        a: f64,
        /// `P_ji`.
        b: f64,
    },
    /// `Disc_z r(·; λ)` vanishes identically: r has a repeated factor for every λ (e.g.
    /// decoupled identical blocks), and counting distinct roots does not give the multiplicity.
    #[error(
        "the discriminant of r(z; lambda) in z vanishes identically (scale-free \
         discriminant of its roots at most {ratio:.1e}): the spectral curve (spectop) has a repeated component and the \
         algebraic route does not apply; perturb the top"
    )]
    RepeatedComponent {
        /// The largest scale-free discriminant of the roots over the interpolation circle.
        ratio: f64,
    },
    /// An eigenvalue computation (companion matrices) failed.
    #[error(transparent)]
    Linalg(#[from] LinalgError),
    /// The top or its state is invalid.
    #[error(transparent)]
    Top(#[from] TopError),
}

/// What makes λ a critical value of the band structure (see [`AlgebraicEdge::edge_kind`] for
/// the kind of edge it is when the multiplicity changes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CriticalKind {
    /// λ is an eigenvalue of P: `r(0; λ) = det(λ − P) = 0`, the root μ = 0 (z = 0) of
    /// (spectop); a pair of real y is born at (or dies into) y = 0.
    EigenvalueOfP,
    /// Two roots of `r(·; λ)` collide at the real double root `z` (`Disc_z r = 0`). For
    /// `z > 0` it is a collision of two pairs of purely imaginary μ = ±i√z, a resonance-type
    /// edge (λ0 of Example 1, case B); for `z < 0` the multiplicity cannot change there.
    Collision {
        /// The double root z = y² = −μ².
        z: f64,
    },
}

/// A critical value of λ: an eigenvalue of P or a real root of `Disc_z r`, with the
/// multiplicities of the spectrum just below and just above it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlgebraicEdge {
    /// The value of λ (of (spectop), see the module documentation for the convention).
    pub lambda: f64,
    /// Its kind.
    pub kind: CriticalKind,
    /// Multiplicity of the spectrum just below λ (an even number in `0..=2d`).
    pub mult_below: usize,
    /// Multiplicity of the spectrum just above λ.
    pub mult_above: usize,
}

impl AlgebraicEdge {
    /// Whether the multiplicity changes at λ, i.e. λ is a band edge.
    pub fn is_edge(&self) -> bool {
        self.mult_below != self.mult_above
    }

    /// The kind of band edge λ is, in the terms of every route ([`EdgeKind`]): `None` where
    /// the multiplicity does not change; an eigenvalue of P is an edge where a pair of
    /// exponents μ is born at 0, a multiplier ±1 ([`EdgeKind::RealMultiplier`]: the curve
    /// does not tell the sign), a collision at `z > 0` one where two pairs of imaginary μ
    /// collide ([`EdgeKind::Resonance`]).
    pub fn edge_kind(&self) -> Option<EdgeKind> {
        if !self.is_edge() {
            return None;
        }
        Some(match self.kind {
            CriticalKind::EigenvalueOfP => EdgeKind::RealMultiplier,
            CriticalKind::Collision { z } if z > 0.0 => EdgeKind::Resonance,
            CriticalKind::Collision { .. } => EdgeKind::Unclassified,
        })
    }
}

/// The band structure of the operator (schbog) of one top state by the algebraic route of
/// Theorem 4 (see the module documentation).
#[derive(Debug, Clone)]
pub struct AlgebraicSpectrum {
    d: usize,
    /// `coef[k][b]`: coefficient of `z^k λ^b` in r, `b ≤ d − k`.
    coef: Vec<Vec<f64>>,
    /// The same in the scaled variables `w = z / s_z`, `t = λ / rho`, divided by `kappa` so
    /// that the leading coefficient in w is ±1.
    scaled: Vec<Vec<f64>>,
    /// Eigenvalues of P, ascending.
    p_eigs: Vec<f64>,
    /// λ-scale.
    rho: f64,
    /// z-scale.
    s_z: f64,
    /// Lower bound of the spectrum (and of all edges).
    lam_low: f64,
    /// `Disc_z r(·; λ)` as a polynomial in λ, ascending.
    disc: Vec<f64>,
    /// All critical values, ascending, with multiplicities.
    critical: Vec<AlgebraicEdge>,
    /// Multiplicity below all critical values.
    mult_bottom: usize,
}

impl AlgebraicSpectrum {
    /// Sets up the algebraic route for `J = diag(j)`, M skew-symmetric and P symmetric
    /// (the matrices of (spectop)), computing the polynomial r, the discriminant
    /// `Disc_z r` and all critical values of λ with the multiplicities between them.
    ///
    /// # Errors
    /// [`AlgebraicError::Empty`], [`AlgebraicError::Shape`], [`AlgebraicError::NonFinite`],
    /// [`AlgebraicError::NonPositiveJ`], [`AlgebraicError::NotSkew`],
    /// [`AlgebraicError::NotSymmetric`] for bad input (the (skew-)symmetry test allows a few
    /// ulps of the largest entry); [`AlgebraicError::RepeatedComponent`] if the discriminant
    /// vanishes identically; [`AlgebraicError::Linalg`] if an eigenvalue computation fails.
    pub fn new(j: &[f64], m: &RMat, p: &RMat) -> Result<Self, AlgebraicError> {
        let d = j.len();
        if d == 0 {
            return Err(AlgebraicError::Empty);
        }
        for (i, &v) in j.iter().enumerate() {
            if !v.is_finite() {
                return Err(AlgebraicError::NonFinite("J"));
            }
            if v <= 0.0 {
                return Err(AlgebraicError::NonPositiveJ {
                    index: i + 1,
                    value: v,
                });
            }
        }
        check_shape(m, "M", d)?;
        check_shape(p, "P", d)?;
        let tol_m = 8.0 * f64::EPSILON * m.amax();
        let tol_p = 8.0 * f64::EPSILON * p.amax();
        for i in 0..d {
            for k in i..d {
                let (a, b) = (m[(i, k)], m[(k, i)]);
                if (a + b).abs() > tol_m {
                    return Err(AlgebraicError::NotSkew {
                        i: i + 1,
                        j: k + 1,
                        a,
                        b,
                    });
                }
                let (a, b) = (p[(i, k)], p[(k, i)]);
                if (a - b).abs() > tol_p {
                    return Err(AlgebraicError::NotSymmetric {
                        i: i + 1,
                        j: k + 1,
                        a,
                        b,
                    });
                }
            }
        }
        let m = (m - m.transpose()) * 0.5;
        let p = (p + p.transpose()) * 0.5;

        // Eigenvalues of P: the z = 0 edges, and r(0; λ) = Π (λ − p_i).
        let mut p_eigs: Vec<f64> = p
            .clone()
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .copied()
            .collect();
        p_eigs.sort_by(f64::total_cmp);

        let coef = r_table(j, &m, &p, &p_eigs);

        // Scales: λ ~ rho (as in `SpectralCurve`), z ~ rho / J² (geometric mean).
        let j2: Vec<f64> = j.iter().map(|v| v * v).collect();
        let n_j2 = j2.iter().map(|v| v * v).sum::<f64>().sqrt();
        let rho = p.norm().max(m.norm_squared() / (4.0 * n_j2));
        let rho = if rho.is_finite() && rho > 1e-150 {
            rho
        } else {
            1.0
        };
        let gm = (j2.iter().map(|v| v.ln()).sum::<f64>() / d as f64).exp();
        let s_z = rho / gm;
        let lead = coef[d][0];
        let kappa = lead.abs() * s_z.powi(d as i32);
        let scaled: Vec<Vec<f64>> = (0..=d)
            .map(|k| {
                (0..=d - k)
                    .map(|b| coef[k][b] * s_z.powi(k as i32) * rho.powi(b as i32) / kappa)
                    .collect()
            })
            .collect();

        // No real y below λ_low = −‖P‖ − ‖M‖²/(4 min J²): there v†H(y)v ≤ (λ + ‖P‖ + |y|‖M‖
        // − y² min J²)|v|² < 0 for every y, so all edges lie in [λ_low, max spec P].
        let p_norm = p_eigs.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
        let m_norm2 = (m.transpose() * &m)
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .fold(0.0f64, |acc, &v| acc.max(v));
        let j2_min = j2.iter().copied().fold(f64::INFINITY, f64::min);
        let lam_low = -p_norm - m_norm2 / (4.0 * j2_min);

        let mut sp = AlgebraicSpectrum {
            d,
            coef,
            scaled,
            p_eigs,
            rho,
            s_z,
            lam_low,
            disc: vec![1.0],
            critical: Vec::new(),
            mult_bottom: 0,
        };

        let mut cands: Vec<(f64, CriticalKind)> = sp
            .p_eigs
            .iter()
            .map(|&l| (l, CriticalKind::EigenvalueOfP))
            .collect();
        if d >= 2 {
            let disc_t = sp.discriminant_scaled()?;
            // Back to Disc_z in λ: Disc_z = |a_d|^{2d−2} s_z^{d(d−1)} Disc(r̃), t = λ/rho.
            let fac = lead.abs().powi(2 * d as i32 - 2) * s_z.powi((d * (d - 1)) as i32);
            sp.disc = disc_t
                .iter()
                .enumerate()
                .map(|(k, c)| c * fac / rho.powi(k as i32))
                .collect();
            let zone = (sp.lam_low, sp.p_eigs[d - 1]);
            for t0 in sp.zone_discriminant_roots(zone.0, zone.1)? {
                if let Some((t, w)) = sp.polish_collision(t0, 1e-3)? {
                    cands.push((t * rho, CriticalKind::Collision { z: w * s_z }));
                }
            }
        }
        sp.classify(cands);
        Ok(sp)
    }

    /// As [`new`](Self::new) for a state of the top (Bog2), with `M = JΩ + ΩJ`.
    ///
    /// # Errors
    /// [`AlgebraicError::Top`] if the state does not fit the top, otherwise as for
    /// [`new`](Self::new).
    pub fn from_top(top: &Top, s: &TopState) -> Result<Self, AlgebraicError> {
        top.check_state(s)?;
        let m = top.momentum(&s.omega);
        Self::new(top.j(), &m, &s.p)
    }

    /// The dimension d.
    pub fn dim(&self) -> usize {
        self.d
    }

    /// The eigenvalues of P, ascending: the edges where `z = 0` (μ = 0) is a root of (spectop).
    pub fn eigenvalues_of_p(&self) -> &[f64] {
        &self.p_eigs
    }

    /// The coefficients `[r_0(λ), …, r_d(λ)]` of `r(z; λ) = Σ_k r_k(λ) z^k = det(λ − P − zJ² −
    /// iyM)|_{y² = z}` (spectop with μ = iy), exact degree d: `r_d = (−1)^d Π J_k²`;
    /// `r_0(λ) = Π(λ − p_i)` is evaluated in product form, so it vanishes exactly at the
    /// computed eigenvalues of P.
    pub fn r_coefficients(&self, lambda: f64) -> Vec<f64> {
        let mut a: Vec<f64> = self.coef.iter().map(|c| poly::eval(c, lambda)).collect();
        a[0] = self.p_eigs.iter().map(|p| lambda - p).product();
        a
    }

    /// The bivariate coefficient of `z^k λ^b` in r (zero unless `k + b ≤ d`).
    pub fn r_coefficient(&self, k: usize, b: usize) -> f64 {
        if k > self.d || b > self.d - k {
            0.0
        } else {
            self.coef[k][b]
        }
    }

    /// `Disc_z r(·; λ)` as a polynomial in λ, ascending coefficients (degree ≤ d(d − 1); the
    /// constant `[1]` for d = 1), by a DFT on a circle of radius the λ-scale, with the top
    /// coefficient exact; each coefficient carries an absolute error of about ε times the
    /// largest value on that circle over radius^k. For Example 1 it is `(J_1J_2)²` times the
    /// quadratic of erratum E4, `(δ − δ⁻¹)²λ² + 2h(δ + δ⁻¹)λ + h² + 4R²`. (The edges are
    /// found from a piecewise Chebyshev form instead, see the module documentation.)
    pub fn discriminant(&self) -> &[f64] {
        &self.disc
    }

    /// The lower bound `λ_low = −‖P‖₂ − ‖M‖₂²/(4 min J_k²)` of the spectrum: below it H(y) is
    /// negative definite for every real y, so the multiplicity is 0 and there are no edges.
    pub fn lower_bound(&self) -> f64 {
        self.lam_low
    }

    /// The multiplicity of the spectrum of (schbog) at λ: the number of distinct real y with
    /// `q(y) = r(y²; λ) = 0`, i.e. of purely imaginary roots μ = iy of (spectop) (egfnorm):
    /// `2·#{z > 0}` by a Sturm sequence (in double-double arithmetic) of the exact-degree
    /// polynomial `r(·; λ)` of [`r_coefficients`](Self::r_coefficients), plus 1 if
    /// `z = 0` is a root (λ an eigenvalue of P). Off the finitely many critical values this
    /// is the multiplicity of the band containing λ; at an edge it is one of the neighbouring
    /// values or in between. `+∞` gives `2d`, `−∞` the bottom value, NaN gives 0.
    pub fn multiplicity(&self, lambda: f64) -> usize {
        if lambda.is_nan() {
            return 0;
        }
        if lambda.is_infinite() {
            return self.table_multiplicity(lambda);
        }
        let a = self.r_coefficients(lambda);
        let zero_root = usize::from(a[0] == 0.0);
        2 * poly::positive_root_count(&a) + zero_root
    }

    /// All critical values in `[lo, hi]`: the eigenvalues of P and the real roots of
    /// `Disc_z r`, edges or not (see [`AlgebraicEdge::is_edge`]). Empty if `lo > hi` or NaN.
    pub fn critical_values(&self, lo: f64, hi: f64) -> Vec<AlgebraicEdge> {
        self.critical
            .iter()
            .filter(|e| e.lambda >= lo && e.lambda <= hi)
            .copied()
            .collect()
    }

    /// The band edges in `[lo, hi]` (ascending): the critical values where the multiplicity
    /// changes, computed to ~1e-12 relative to the λ-scale (eigenvalues of P by the symmetric
    /// QR algorithm, collisions by Newton's method on `r = ∂_z r = 0`).
    pub fn edges(&self, lo: f64, hi: f64) -> Vec<AlgebraicEdge> {
        self.critical
            .iter()
            .filter(|e| e.is_edge() && e.lambda >= lo && e.lambda <= hi)
            .copied()
            .collect()
    }

    /// The bands of the largest multiplicity 2d on the whole line, ascending (the last one is
    /// `[λ₁, ∞)` or ends above it, λ₁ the largest eigenvalue of P): the operator is
    /// "maximally n-band" with n their number.
    pub fn maximal_bands(&self) -> Vec<Band> {
        let top = 2 * self.dim();
        self.bands(self.lower_bound() - 1.0, f64::INFINITY)
            .into_iter()
            .filter(|b| b.multiplicity == top)
            .collect()
    }

    /// The bands in the window `[lo, hi]` (infinite ends allowed), ascending: maximal intervals
    /// of constant positive multiplicity between consecutive edges; a band cut by the window
    /// ends at the window. Empty if `lo ≥ hi` or either is NaN.
    pub fn bands(&self, lo: f64, hi: f64) -> Vec<Band> {
        if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
            return Vec::new();
        }
        let mut cuts = vec![lo];
        cuts.extend(
            self.critical
                .iter()
                .filter(|e| e.is_edge() && e.lambda > lo && e.lambda < hi)
                .map(|e| e.lambda),
        );
        cuts.push(hi);
        let mut out: Vec<Band> = Vec::new();
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let mid = match (a.is_finite(), b.is_finite()) {
                (true, true) => 0.5 * (a + b),
                (false, true) => b - 1.0 - b.abs(),
                (true, false) => a + 1.0 + a.abs(),
                (false, false) => 0.0,
            };
            let mult = self.table_multiplicity(mid);
            match out.last_mut() {
                Some(last) if last.hi == a && last.multiplicity == mult => last.hi = b,
                _ => out.push(Band {
                    lo: a,
                    hi: b,
                    multiplicity: mult,
                }),
            }
        }
        out.retain(|b| b.multiplicity > 0);
        out
    }

    // ---- internals ------------------------------------------------------------------------

    /// The multiplicity from the table of critical values (constant between them).
    fn table_multiplicity(&self, x: f64) -> usize {
        let i = self.critical.partition_point(|e| e.lambda < x);
        if i < self.critical.len() && self.critical[i].lambda == x {
            self.critical[i].mult_above
        } else if i == 0 {
            self.mult_bottom
        } else {
            self.critical[i - 1].mult_above
        }
    }

    /// Coefficients in w of `r̃(w; t) = r(s_z w; rho t) / kappa` at a complex t.
    fn scaled_at(&self, t: Complex64) -> Vec<Complex64> {
        self.scaled
            .iter()
            .map(|c| {
                c.iter()
                    .rev()
                    .fold(Complex64::new(0.0, 0.0), |acc, &v| acc * t + v)
            })
            .collect()
    }

    /// `Disc_w r̃(·; t)` as a polynomial in t, by the DFT of its values at the
    /// `d(d − 1) + 1` roots of unity (exact for this degree up to round-off), with the top
    /// coefficient replaced by its exact value (the discriminant of `det(1 − zJ²)`, which
    /// depends on J only and vanishes iff two J_k are equal). Leading coefficients below the
    /// round-off of the evaluation are dropped.
    fn discriminant_scaled(&self) -> Result<Vec<f64>, AlgebraicError> {
        let d = self.d;
        let n = d * (d - 1) + 1;
        let mut vals = Vec::with_capacity(n);
        let mut sep_max = 0.0f64;
        for q in 0..n {
            let t = Complex64::from_polar(1.0, 2.0 * PI * q as f64 / n as f64);
            let f = self.scaled_at(t);
            vals.push(poly::discriminant(&f));
            sep_max = sep_max.max(relative_separation(&poly::roots(&f)?));
        }
        let mut c: Vec<f64> = (0..n)
            .map(|k| {
                let s: Complex64 = vals
                    .iter()
                    .enumerate()
                    .map(|(q, v)| {
                        v * Complex64::from_polar(1.0, -2.0 * PI * (q * k) as f64 / n as f64)
                    })
                    .sum();
                s.re / n as f64
            })
            .collect();
        let vmax = vals.iter().map(|v| v.norm()).fold(0.0, f64::max);
        if sep_max.is_nan() || sep_max <= DISC_ZERO_REL {
            return Err(AlgebraicError::RepeatedComponent { ratio: sep_max });
        }
        // Exact top coefficient: the λ^{d−k} parts of r̃ form the J-only polynomial.
        let top: Vec<Complex64> = (0..=d)
            .map(|k| Complex64::new(self.scaled[k][d - k], 0.0))
            .collect();
        c[n - 1] = poly::discriminant(&top).re;
        if c[n - 1] == 0.0 {
            // Two equal J_k: the degree drops by an amount that depends on M and P; drop the
            // coefficients that are zero to the round-off of the values (~ε max|Disc|).
            let tol = 1e-12 * vmax;
            while c.len() > 1 && c.last().is_some_and(|v| v.abs() <= tol) {
                c.pop();
            }
        }
        Ok(c)
    }

    /// r̃ and its partial derivatives at real (w, t): (F, F_w, F_t, F_ww, F_wt).
    fn scaled_partials(&self, w: f64, t: f64) -> [f64; 5] {
        let mut f = [0.0; 5];
        for (k, row) in self.scaled.iter().enumerate() {
            for (b, &c) in row.iter().enumerate() {
                let (kf, bf) = (k as f64, b as f64);
                let wk = |e: i32| if e < 0 { 0.0 } else { w.powi(e) };
                let tb = |e: i32| if e < 0 { 0.0 } else { t.powi(e) };
                let (ki, bi) = (k as i32, b as i32);
                f[0] += c * wk(ki) * tb(bi);
                f[1] += c * kf * wk(ki - 1) * tb(bi);
                f[2] += c * bf * wk(ki) * tb(bi - 1);
                f[3] += c * kf * (kf - 1.0) * wk(ki - 2) * tb(bi);
                f[4] += c * kf * bf * wk(ki - 1) * tb(bi - 1);
            }
        }
        f
    }

    /// Polish an approximate root `t0` of the discriminant (scaled λ) by Newton's method on
    /// `r̃ = ∂_w r̃ = 0` in (w, t), starting from the midpoint of the closest pair of roots of
    /// `r̃(·; Re t0)`. Returns the polished (t, w) if Newton converges within `reach` (relative)
    /// of t0, else the unpolished real part if t0 is real to round-off, else `None` (a complex
    /// root: no real collision).
    fn polish_collision(
        &self,
        t0: Complex64,
        reach: f64,
    ) -> Result<Option<(f64, f64)>, AlgebraicError> {
        let t_start = t0.re;
        let a: Vec<f64> = self.scaled.iter().map(|c| poly::eval(c, t_start)).collect();
        let roots = poly::roots_real(&a)?;
        let mut best = (f64::INFINITY, 0.0);
        for i in 0..roots.len() {
            for k in i + 1..roots.len() {
                let dist = (roots[i] - roots[k]).norm();
                if dist < best.0 {
                    best = (dist, 0.5 * (roots[i].re + roots[k].re));
                }
            }
        }
        let (mut w, mut t) = (best.1, t_start);
        let mut converged = false;
        for _ in 0..60 {
            let [f, fw, ft, fww, fwt] = self.scaled_partials(w, t);
            // Solve [[fw, ft], [fww, fwt]] (dw, dt) = −(f, fw).
            let det = fw * fwt - ft * fww;
            if det == 0.0 || !det.is_finite() {
                break;
            }
            let dw = (-f * fwt + fw * ft) / det;
            let dt = (-fw * fw + fww * f) / det;
            if !(dw.is_finite() && dt.is_finite()) {
                break;
            }
            w += dw;
            t += dt;
            if dt.abs() <= 1e-15 * t.abs().max(1.0) && dw.abs() <= 1e-15 * w.abs().max(1.0) {
                converged = true;
                break;
            }
            if dt.abs() <= 1e-11 * t.abs().max(1.0) && dw.abs() <= 1e-11 * w.abs().max(1.0) {
                converged = true; // round-off level reached; one more step below is harmless
            }
        }
        let close = (t - t_start).abs() <= reach * t_start.abs().max(1.0) + 10.0 * t0.im.abs();
        if converged && close && t.is_finite() && w.is_finite() {
            Ok(Some((t, w)))
        } else if t0.im.abs() <= 1e-10 * t0.norm().max(1.0) {
            Ok(Some((t_start, best.1)))
        } else {
            Ok(None)
        }
    }

    /// Real roots in `[a, b]` of `Disc_z r` (as scaled t = λ/rho, possibly slightly complex),
    /// piece by piece on `8d` equal subintervals. `Disc` is a product of squared root
    /// differences and spans many orders of magnitude over `[λ_low, max spec P]` (1e13 for
    /// d = 4), while the error of an interpolant is absolute, about ε times its largest value
    /// on the interval: pieces keep that largest value near the roots they contain.
    fn zone_discriminant_roots(&self, a: f64, b: f64) -> Result<Vec<Complex64>, AlgebraicError> {
        let pieces = 8 * self.d;
        let w = (b - a).max(1e-3 * self.rho) / pieces as f64;
        let mut out = Vec::new();
        for i in 0..pieces {
            out.extend(self.piece_discriminant_roots(a + i as f64 * w, a + (i + 1) as f64 * w)?);
        }
        Ok(out)
    }

    /// Roots of `Disc_z r` near `[a, b]`: Chebyshev interpolation at the `d(d − 1) + 1`
    /// first-kind points of the interval (exact for this degree), then the eigenvalues of the
    /// colleague matrix, which locate the roots in the interval to the accuracy of the values.
    fn piece_discriminant_roots(&self, a: f64, b: f64) -> Result<Vec<Complex64>, AlgebraicError> {
        let d = self.d;
        let n = d * (d - 1) + 1;
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        let theta = |k: usize| PI * (k as f64 + 0.5) / n as f64;
        let vals: Vec<f64> = (0..n)
            .map(|k| {
                let t = (mid + half * theta(k).cos()) / self.rho;
                poly::discriminant(&self.scaled_at(Complex64::new(t, 0.0))).re
            })
            .collect();
        let mut c: Vec<f64> = (0..n)
            .map(|j| {
                let s: f64 = vals
                    .iter()
                    .enumerate()
                    .map(|(k, v)| v * (j as f64 * theta(k)).cos())
                    .sum();
                s * 2.0 / n as f64
            })
            .collect();
        c[0] *= 0.5;
        let cmax = c.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
        while c.len() > 1 && c.last().is_some_and(|v| v.abs() <= 1e-13 * cmax) {
            c.pop();
        }
        let deg = c.len() - 1;
        let xs: Vec<Complex64> = match deg {
            0 => Vec::new(),
            1 => vec![Complex64::new(-c[0] / c[1], 0.0)],
            _ => {
                // Colleague matrix: x T_0 = T_1, x T_j = (T_{j−1} + T_{j+1})/2, and
                // T_deg = −Σ_{k<deg} (c_k / c_deg) T_k at a root.
                let mut cm = CMat::zeros(deg, deg);
                cm[(0, 1)] = Complex64::new(1.0, 0.0);
                for j in 1..deg {
                    cm[(j, j - 1)] = Complex64::new(0.5, 0.0);
                    if j + 1 < deg {
                        cm[(j, j + 1)] = Complex64::new(0.5, 0.0);
                    }
                }
                for k in 0..deg {
                    cm[(deg - 1, k)] -= Complex64::new(0.5 * c[k] / c[deg], 0.0);
                }
                poly::balance(&mut cm);
                linalg::eigenvalues(&cm)?
            }
        };
        Ok(xs
            .into_iter()
            .filter(|x| x.im.abs() <= 1e-2 && x.re.abs() <= 1.0 + 1e-6)
            .map(|x| (Complex64::new(mid, 0.0) + x * half) / self.rho)
            .collect())
    }

    /// Locate a change of multiplicity between `a` (multiplicity `ma`) and `b` (`mb != ma`)
    /// by bisection on the Sturm count, then polish it as a collision.
    fn locate_missed(&self, mut a: f64, ma: usize, mut b: f64) -> (f64, CriticalKind) {
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if !(m > a && m < b) {
                break;
            }
            if self.multiplicity(m) == ma {
                a = m;
            } else {
                b = m;
            }
        }
        let lam = 0.5 * (a + b);
        match self.polish_collision(Complex64::new(lam / self.rho, 0.0), 1e-9) {
            Ok(Some((t, w))) => (t * self.rho, CriticalKind::Collision { z: w * self.s_z }),
            _ => (lam, CriticalKind::Collision { z: f64::NAN }),
        }
    }

    /// Sort and merge the candidates and sample the multiplicity just below and above each
    /// (at a distance ≤ 1e-7 of the λ-scale) and in the middle of each interval between them.
    /// Where the samples of an interval inside `[λ_low, max spec P]` disagree, a critical value
    /// was missed (a root of the discriminant lost to round-off): it is located by bisection
    /// on the Sturm count, added, and the sampling repeated.
    fn classify(&mut self, mut cands: Vec<(f64, CriticalKind)>) {
        let span = self.rho.max(1.0);
        let (zlo, zhi) = (self.lam_low, self.p_eigs[self.d - 1]);
        cands.retain(|c| c.0.is_finite());
        if cands.is_empty() {
            return;
        }
        for round in 0..8 {
            cands.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut merged: Vec<(f64, CriticalKind)> = Vec::new();
            for c in cands {
                match merged.last_mut() {
                    Some(last) if (c.0 - last.0).abs() <= MERGE_REL * (span + c.0.abs()) => {
                        // Keep the eigenvalue of P (exact) over a collision.
                        if matches!(c.1, CriticalKind::EigenvalueOfP) {
                            *last = c;
                        }
                    }
                    _ => merged.push(c),
                }
            }
            let n = merged.len();
            let eps: Vec<f64> = (0..n)
                .map(|i| {
                    let mut e = 1e-7 * (span + merged[i].0.abs());
                    if i > 0 {
                        e = e.min(0.25 * (merged[i].0 - merged[i - 1].0));
                    }
                    if i + 1 < n {
                        e = e.min(0.25 * (merged[i + 1].0 - merged[i].0));
                    }
                    e
                })
                .collect();
            let below: Vec<usize> = (0..n)
                .map(|i| self.multiplicity(merged[i].0 - eps[i]))
                .collect();
            let above: Vec<usize> = (0..n)
                .map(|i| self.multiplicity(merged[i].0 + eps[i]))
                .collect();
            let far_lo = merged[0].0.min(zlo) - span;
            let far_hi = merged[n - 1].0.max(zhi) + span;
            let bottom = self.multiplicity(far_lo);
            let mut missed = Vec::new();
            if round < 7 {
                // (left end, its multiplicity, right end, its multiplicity) of each interval.
                let mut pieces = vec![(far_lo, bottom, merged[0].0 - eps[0], below[0])];
                for i in 0..n - 1 {
                    let (a, b) = (merged[i].0 + eps[i], merged[i + 1].0 - eps[i + 1]);
                    if b >= zlo && a <= zhi {
                        let mid = 0.5 * (a + b);
                        let mm = self.multiplicity(mid);
                        pieces.push((a, above[i], mid, mm));
                        pieces.push((mid, mm, b, below[i + 1]));
                    }
                }
                let top = self.multiplicity(far_hi);
                pieces.push((merged[n - 1].0 + eps[n - 1], above[n - 1], far_hi, top));
                for (a, ma, b, mb) in pieces {
                    if ma != mb && b > a {
                        missed.push(self.locate_missed(a, ma, b));
                    }
                }
            }
            if missed.is_empty() {
                self.mult_bottom = bottom;
                self.critical = merged
                    .iter()
                    .enumerate()
                    .map(|(i, &(lambda, kind))| AlgebraicEdge {
                        lambda,
                        kind,
                        mult_below: below[i],
                        mult_above: above[i],
                    })
                    .collect();
                return;
            }
            cands = merged;
            cands.extend(missed.into_iter().filter(|c| c.0.is_finite()));
        }
    }
}

fn check_shape(a: &RMat, name: &'static str, d: usize) -> Result<(), AlgebraicError> {
    if a.nrows() != d || a.ncols() != d {
        return Err(AlgebraicError::Shape {
            name,
            rows: a.nrows(),
            cols: a.ncols(),
            d,
        });
    }
    if a.iter().any(|v| !v.is_finite()) {
        return Err(AlgebraicError::NonFinite(name));
    }
    Ok(())
}

/// Elementary symmetric polynomials `e_0..e_n` of `x`.
fn elementary(x: &[f64]) -> Vec<f64> {
    let mut e = vec![0.0; x.len() + 1];
    e[0] = 1.0;
    for (i, &v) in x.iter().enumerate() {
        for k in (1..=i + 1).rev() {
            e[k] += e[k - 1] * v;
        }
    }
    e
}

/// The table `coef[k][b]` of r(z; λ): the J-only terms `k + b = d` from `det(λ − zJ²)`, the
/// z⁰ terms from the characteristic polynomial of P, the rest from the coefficients
/// `c_{2k,b}` of (spectop) interpolated by [`SpectralCurve`] (`μ^{2k} = (−z)^k`).
fn r_table(j: &[f64], m: &RMat, p: &RMat, p_eigs: &[f64]) -> Vec<Vec<f64>> {
    let d = j.len();
    let to_c = |a: &RMat| a.map(|v| Complex64::new(v, 0.0));
    let j2: Vec<f64> = j.iter().map(|v| v * v).collect();
    let lax = LaxMatrix {
        c2: CMat::from_diagonal(&nalgebra::DVector::from_iterator(
            d,
            j2.iter().map(|&v| Complex64::new(v, 0.0)),
        )),
        c1: -to_c(m),
        c0: -to_c(p),
    };
    let curve = SpectralCurve::new(&lax);
    let e_j = elementary(&j2);
    let e_p = elementary(p_eigs);
    (0..=d)
        .map(|k| {
            (0..=d - k)
                .map(|b| {
                    let sign = if k.is_multiple_of(2) { 1.0 } else { -1.0 };
                    if b == d - k {
                        sign * e_j[k]
                    } else if k == 0 {
                        let s = if (d - b).is_multiple_of(2) { 1.0 } else { -1.0 };
                        s * e_p[d - b]
                    } else {
                        sign * curve.coeff(2 * k, b).re
                    }
                })
                .collect()
        })
        .collect()
}

/// The scale-free discriminant `Π_{i<j} |w_i − w_j|² / (|w_i| + |w_j|)²` of a set of roots
/// (1 for a single root): of order 1 for well separated roots, `~ε` or smaller when two
/// coincide in exact arithmetic (a double root splits by `~√ε` under rounding).
fn relative_separation(w: &[Complex64]) -> f64 {
    let mut s = 1.0;
    for i in 0..w.len() {
        for k in i + 1..w.len() {
            let den = w[i].norm() + w[k].norm();
            if den > 0.0 {
                s *= ((w[i] - w[k]).norm() / den).powi(2);
            } else {
                return 0.0;
            }
        }
    }
    s
}

/// The points of the real spectral curve (spectop) above a given y: with μ = iy,
/// `det(μ²J² − μM − P + λI) = det(λI − H(y))` with the Hermitian
/// `H(y) = P + y²J² + iyM`, so the λ on the curve are the d real eigenvalues of H(y),
/// ascending (Hermitian QR: no polynomial root finding, no loss at folds of the curve).
pub fn curve_lambdas(top: &Top, s: &TopState, y: f64) -> Vec<f64> {
    let d = top.dim();
    let j = top.j();
    let m = top.momentum(&s.omega);
    let h = nalgebra::DMatrix::<Complex64>::from_fn(d, d, |a, b| {
        let jj = if a == b { y * y * j[a] * j[a] } else { 0.0 };
        Complex64::new(s.p[(a, b)] + jj, y * m[(a, b)])
    });
    let mut v: Vec<f64> = nalgebra::linalg::SymmetricEigen::new(h)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    v.sort_by(f64::total_cmp);
    v
}

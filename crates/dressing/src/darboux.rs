//! Matrix Darboux transformations of `L = −D² + U(x)` and their iterations, the matrix
//! dressing chain (section "Matrix Darboux transformations and dressing chain").
//!
//! An elementary Darboux transformation (DT) is built from a matrix solution φ of
//! `Lφ = φΛ` (phiU2), i.e. `φ'' = Uφ − φΛ` (phiU), with a constant `Λ` (diagonal or a Jordan
//! block in the paper; any constant matrix works). By (phiB)
//!
//! ```text
//! F = −φ'φ⁻¹,   B = φΛφ⁻¹,   Ũ = U + 2F'  (u1),
//! ```
//!
//! and `F` solves (uf), equivalently (ufb) `U = −F' + F² + B`, `B' = [B, F]`. The map
//! `ψ ↦ ψ̃ = ψ' + Fψ = Aψ` sends solutions of (psixx) for `U` to solutions for `Ũ`; in operator
//! form (factorization) `L = ĀA + B`, `L̃ = AĀ + B`, `A = D + F`, `Ā = −D + F`. The inverse is
//! `ψ = (λI − B)⁻¹Āψ̃` (erratum E7: the paper prints `(B − λI)⁻¹`, the sign is wrong),
//! which needs λ ∉ spec B = spec Λ.
//!
//! φ is integrated once with DOP853 ([`crate::ode::Dop853`]) from `φ(x0)`, `φ'(x0)` and kept
//! as dense output. `F'` is never differenced: `F' = −φ''φ⁻¹ + (φ'φ⁻¹)²` with `φ''` from
//! (phiU). So `Ũ = U + 2F'` is exact up to the integration error of φ.
//!
//! [`DarbouxSequence`] iterates (ALLA): `L_{n+1} = L̃_n`, with (ufbn), (fbx) and the zero
//! curvature form (FU) with the matrices (UFf) available as residuals.

use crate::linalg::{block_matrix, commutator, CMat};
use crate::ode::{Control, DenseSolution, Dop853, Dop853Options, OdeError};
use crate::spectral::Potential;
use num_complex::Complex64;
use std::sync::Arc;

/// Errors of the Darboux transformations.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DarbouxError {
    /// A matrix has the wrong shape.
    #[error("{what} must be {rows}×{cols} but is {got_rows}×{got_cols}")]
    Shape {
        /// Which argument.
        what: &'static str,
        /// Expected rows.
        rows: usize,
        /// Expected columns.
        cols: usize,
        /// Actual rows.
        got_rows: usize,
        /// Actual columns.
        got_cols: usize,
    },
    /// The potential has dimension 0.
    #[error("the potential has dimension 0; a Darboux transformation needs d ≥ 1")]
    EmptyPotential,
    /// An input (matrix entry, point, spectral parameter, option) is not finite or not valid.
    #[error("invalid input: {0}")]
    Invalid(String),
    /// The interval `[x0, x1]` is empty or not finite.
    #[error("the interval [{0}, {1}] is not valid: it needs finite x0 < x1")]
    Interval(f64, f64),
    /// φ is singular (or numerically so) at some x: F and B have a pole there.
    #[error(
        "φ(x) is singular at x ≈ {x} (scaled condition number {cond:e}): F = −φ'φ⁻¹ and B = φΛφ⁻¹ \
         have a pole there; choose other data φ(x0), φ'(x0) or another Λ"
    )]
    Singular {
        /// Where.
        x: f64,
        /// The scaled condition number `max(‖φ‖₂, ‖φ'‖_F)/σ_min(φ)` there.
        cond: f64,
    },
    /// The point is outside the integrated interval (and the transformation is not periodic).
    #[error("x = {x} is outside the integrated interval [{lo}, {hi}]")]
    OutOfRange {
        /// The point asked for.
        x: f64,
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// The inverse transformation `ψ = (λI − B)⁻¹Āψ̃` needs λ ∉ spec B = spec Λ.
    #[error(
        "λ = {lambda} is (within {dist:e}) an eigenvalue {beta} of Λ, i.e. in spec B: the \
         inverse transformation ψ = (λI − B)⁻¹Āψ̃ does not exist there"
    )]
    LambdaInSpectrumB {
        /// The spectral parameter.
        lambda: Complex64,
        /// The nearest eigenvalue of Λ.
        beta: Complex64,
        /// Their distance.
        dist: f64,
    },
    /// The integration of (phiU) failed.
    #[error("integration of φ'' = Uφ − φΛ failed: {0}")]
    Ode(#[from] OdeError),
    /// The potential gave a non-finite value.
    #[error("the potential U is not finite at x = {0}")]
    NonFinitePotential(f64),
    /// β is not below the spectrum: the Floquet frame there is not periodic.
    #[error(
        "at β = {beta} the Floquet frame is not periodic (defect {defect:.1e}): β must lie below \
         the spectrum, where d multipliers leave the unit circle"
    )]
    NotBelowSpectrum {
        /// The β asked for.
        beta: f64,
        /// The Floquet defect found.
        defect: f64,
    },
    /// The potential has no period.
    #[error(
        "the Darboux transformation below the spectrum needs a periodic potential (give `period`)"
    )]
    NotPeriodic,
    /// The monodromy at β could not be computed.
    #[error("{0}")]
    Floquet(#[from] crate::spectral::floquet::FloquetError),
    /// The potential of a solution could not be built.
    #[error("{0}")]
    Solution(#[from] crate::spectral::solution::SolutionError),
    /// A step of a [`DarbouxSequence`] that does not exist.
    #[error("the sequence has {len} transformations; step {n} does not exist")]
    NoSuchStep {
        /// The step asked for.
        n: usize,
        /// Number of transformations.
        len: usize,
    },
}

/// Options of a Darboux transformation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DarbouxOptions {
    /// Relative tolerance of DOP853 for φ.
    pub rtol: f64,
    /// Absolute tolerance of DOP853 for φ.
    pub atol: f64,
    /// φ(x) is taken as singular when its scaled condition number
    /// `max(‖φ‖₂, ‖φ'‖_F)/σ_min(φ)` exceeds this, checked on the dense output at points
    /// spaced by `σ_min(φ)/(2‖φ'‖)`, so that no zero of det φ is stepped over. [`DarbouxTransform::frame`]
    /// refuses points where it exceeds 1000 times this.
    pub max_condition: f64,
    /// Relative tolerance of the Floquet-compatibility test (see
    /// [`DarbouxTransform::new`]).
    pub floquet_tol: f64,
    /// Relative tolerance with which Ũ is detected as real or symmetric on a check grid.
    pub detect_tol: f64,
}

impl Default for DarbouxOptions {
    /// `rtol = 1e-13`, `atol = 1e-15`, `max_condition = 1e12`, `floquet_tol = 1e-8`,
    /// `detect_tol = 1e-9`.
    fn default() -> Self {
        DarbouxOptions {
            rtol: 1e-13,
            atol: 1e-15,
            max_condition: 1e12,
            floquet_tol: 1e-8,
            detect_tol: 1e-9,
        }
    }
}

/// Everything of the transformation at one point x: φ and its derivatives, F, F', B and both
/// potentials.
#[derive(Debug, Clone, PartialEq)]
pub struct DarbouxFrame {
    /// x (after reduction by the period for a periodic transformation).
    pub x: f64,
    /// φ(x).
    pub phi: CMat,
    /// φ'(x).
    pub dphi: CMat,
    /// φ''(x) = U φ − φ Λ (phiU).
    pub ddphi: CMat,
    /// φ(x)⁻¹.
    pub phi_inv: CMat,
    /// U(x).
    pub u: CMat,
    /// F = −φ'φ⁻¹ (phiB).
    pub f: CMat,
    /// F' = −φ''φ⁻¹ + (φ'φ⁻¹)².
    pub df: CMat,
    /// B = φΛφ⁻¹ (phiB).
    pub b: CMat,
    /// Ũ = U + 2F' (u1).
    pub u_new: CMat,
}

impl DarbouxFrame {
    /// `B' = [B, F]` (ufb), from the frame (no differencing).
    pub fn db(&self) -> CMat {
        commutator(&self.b, &self.f)
    }

    /// `F''` given `U'(x)`: with `G = φ'φ⁻¹`, `G' = φ''φ⁻¹ − G²`,
    /// `φ''' = U'φ + Uφ' − φ'Λ` (the derivative of (phiU)) and
    /// `F'' = −G'' = −(φ'''φ⁻¹ − φ''φ⁻¹G − G'G − GG')`; used to check (uf).
    pub fn ddf(&self, du: &CMat, lambda: &CMat) -> CMat {
        let g = &self.dphi * &self.phi_inv;
        let dg = &self.ddphi * &self.phi_inv - &g * &g;
        let dddphi = du * &self.phi + &self.u * &self.dphi - &self.dphi * lambda;
        let ddg = &dddphi * &self.phi_inv - &self.ddphi * &self.phi_inv * &g - &dg * &g - &g * &dg;
        -ddg
    }
}

/// An elementary matrix Darboux transformation (u1), (phiB) of `L = −D² + U`, and the new
/// potential `Ũ = U + 2F'` as a [`Potential`].
///
/// Outside the integrated interval (for a non-periodic transformation) the [`Potential`]
/// evaluation writes NaN (so that downstream spectral code reports a typed error);
/// [`DarbouxTransform::frame`] returns [`DarbouxError::OutOfRange`].
#[derive(Clone)]
pub struct DarbouxTransform {
    u: Arc<dyn Potential>,
    d: usize,
    lambda: CMat,
    lambda_eigs: Vec<Complex64>,
    sol: DenseSolution,
    x0: f64,
    x1: f64,
    period: Option<f64>,
    real: bool,
    symmetric: bool,
    imag_defect: f64,
    asym_defect: f64,
    floquet_defect: Option<f64>,
    max_condition: f64,
}

impl std::fmt::Debug for DarbouxTransform {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DarbouxTransform")
            .field("d", &self.d)
            .field("lambda", &self.lambda)
            .field("x0", &self.x0)
            .field("x1", &self.x1)
            .field("period", &self.period)
            .field("real", &self.real)
            .field("symmetric", &self.symmetric)
            .finish_non_exhaustive()
    }
}

fn check_shape(what: &'static str, m: &CMat, rows: usize, cols: usize) -> Result<(), DarbouxError> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(DarbouxError::Shape {
            what,
            rows,
            cols,
            got_rows: m.nrows(),
            got_cols: m.ncols(),
        });
    }
    if m.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
        return Err(DarbouxError::Invalid(format!(
            "{what} has a non-finite entry"
        )));
    }
    Ok(())
}

fn pack(phi: &CMat, dphi: &CMat) -> Vec<f64> {
    let mut y = Vec::with_capacity(4 * phi.len());
    for z in phi.iter().chain(dphi.iter()) {
        y.push(z.re);
        y.push(z.im);
    }
    y
}

fn unpack(d: usize, y: &[f64]) -> (CMat, CMat) {
    let n = d * d;
    let phi = CMat::from_fn(d, d, |i, j| {
        let k = i + j * d;
        Complex64::new(y[2 * k], y[2 * k + 1])
    });
    let dphi = CMat::from_fn(d, d, |i, j| {
        let k = n + i + j * d;
        Complex64::new(y[2 * k], y[2 * k + 1])
    });
    (phi, dphi)
}

/// The scaled condition number `max(‖φ‖₂, ‖φ'‖_F) / σ_min(φ)` (∞ if φ is singular): large
/// exactly where F = −φ'φ⁻¹ has a pole, also when φ is a scalar multiple of a well-conditioned
/// matrix (e.g. φ = cos x · I), where the plain condition number of φ stays 1.
fn singularity(phi: &CMat, dphi: &CMat) -> f64 {
    let sv = phi.clone().svd(false, false).singular_values;
    let max = sv.iter().cloned().fold(0.0, f64::max).max(dphi.norm());
    let min = sv.iter().cloned().fold(f64::INFINITY, f64::min);
    if min > 0.0 && max.is_finite() {
        max / min
    } else {
        f64::INFINITY
    }
}

impl DarbouxTransform {
    /// Integrate (phiU) `φ'' = Uφ − φΛ` on `[x0, x1]` from `φ(x0)`, `φ'(x0)` and build the
    /// transformation (phiB), (u1).
    ///
    /// `lambda` is the constant Λ of (phiU2) (d×d; diagonal for d solutions at the values
    /// β⁽ⁱ⁾, a Jordan block for adjoint vectors, see [`jordan_block`]).
    ///
    /// *Periodicity.* If U has a period T, `x1 − x0 ≥ T` and φ is Floquet-compatible,
    /// `φ(x0 + T) = φ(x0)C`, `φ'(x0 + T) = φ'(x0)C` with `CΛ = ΛC` (to `floquet_tol`
    /// relative), then F and B (hence Ũ) are T-periodic and the transformation is evaluated
    /// at every x by reduction into `[x0, x0 + T)`; otherwise its period is `None`.
    ///
    /// *Reality and symmetry.* Ũ is sampled on 64 points; it is reported real (symmetric)
    /// when its imaginary (antisymmetric) part is below `detect_tol` relative, and its
    /// [`Potential`] evaluation then returns the real (symmetrised) part. The measured
    /// defects are kept ([`DarbouxTransform::imaginary_defect`],
    /// [`DarbouxTransform::asymmetry`]).
    ///
    /// Errors: shapes, non-finite data or options, an empty interval, a failed integration,
    /// φ singular on the interval ([`DarbouxError::Singular`], see
    /// [`DarbouxOptions::max_condition`]).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        u: Arc<dyn Potential>,
        lambda: &CMat,
        phi0: &CMat,
        dphi0: &CMat,
        x0: f64,
        x1: f64,
        opts: &DarbouxOptions,
    ) -> Result<Self, DarbouxError> {
        let d = u.dim();
        if d == 0 {
            return Err(DarbouxError::EmptyPotential);
        }
        check_shape("Λ", lambda, d, d)?;
        check_shape("φ(x0)", phi0, d, d)?;
        check_shape("φ'(x0)", dphi0, d, d)?;
        if !(x0.is_finite() && x1.is_finite() && x0 < x1) {
            return Err(DarbouxError::Interval(x0, x1));
        }
        if !(opts.max_condition > 1.0
            && opts.floquet_tol > 0.0
            && opts.detect_tol > 0.0
            && opts.max_condition.is_finite())
        {
            return Err(DarbouxError::Invalid(format!(
                "options {opts:?}: max_condition must be finite > 1, the tolerances positive"
            )));
        }
        let c0 = singularity(phi0, dphi0);
        if c0.is_nan() || c0 > opts.max_condition {
            return Err(DarbouxError::Singular { x: x0, cond: c0 });
        }
        let lambda_eigs = crate::linalg::eigenvalues(lambda)
            .map_err(|e| DarbouxError::Invalid(format!("eigenvalues of Λ: {e}")))?;

        let n = d * d;
        let mut ubuf = CMat::zeros(d, d);
        let lam = lambda.clone();
        let uref = u.clone();
        let mut bad_u: Option<f64> = None;
        let mut sys = crate::ode::from_fn(4 * n, |x: f64, y: &[f64], dy: &mut [f64]| {
            uref.eval_into(x, &mut ubuf);
            if ubuf.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
                bad_u.get_or_insert(x);
            }
            let (phi, _) = unpack(d, y);
            let dd = &ubuf * &phi - &phi * &lam;
            // (φ)' = φ', (φ')' = Uφ − φΛ
            dy[..2 * n].copy_from_slice(&y[2 * n..]);
            for (k, z) in dd.iter().enumerate() {
                dy[2 * n + 2 * k] = z.re;
                dy[2 * n + 2 * k + 1] = z.im;
            }
        });
        let mut ode = Dop853::new(Dop853Options {
            rtol: opts.rtol,
            atol: opts.atol,
            ..Dop853Options::default()
        });
        let mut sol = DenseSolution::new();
        let mut singular: Option<(f64, f64)> = None;
        let y0 = pack(phi0, dphi0);
        let mut ybuf = vec![0.0; 4 * n];
        let res = ode.solve(&mut sys, x0, &y0, x1, &mut [], |st| {
            sol.push(st);
            // Walk through the step on the dense output with checks spaced by
            // δ = σ_min(φ)/(2‖φ'‖): σ_min(φ) is Lipschitz with constant ≈ ‖φ'‖, so a zero of
            // σ_min (a pole of F) cannot be jumped over; near one the checks close in on it
            // geometrically until the scaled condition number exceeds the limit.
            let (xa, xb) = (st.x_old(), st.x_new());
            let mut x = xa;
            for _ in 0..100_000 {
                st.eval(x, &mut ybuf);
                let (phi, dphi) = unpack(d, &ybuf);
                let sv = phi.clone().svd(false, false).singular_values;
                let smin = sv.iter().cloned().fold(f64::INFINITY, f64::min);
                let c = singularity(&phi, &dphi);
                if c.is_nan() || c > opts.max_condition {
                    singular = Some((x, c));
                    return Control::Stop;
                }
                if x == xb {
                    return Control::Continue;
                }
                let dn = dphi.norm();
                let delta = if dn > 0.0 {
                    0.5 * smin / dn
                } else {
                    f64::INFINITY
                };
                x = if (xb - x).abs() <= delta {
                    xb
                } else {
                    x + delta
                };
            }
            singular = Some((x, f64::INFINITY));
            Control::Stop
        });
        if let Some(x) = bad_u {
            return Err(DarbouxError::NonFinitePotential(x));
        }
        if let Some((x, cond)) = singular {
            return Err(DarbouxError::Singular { x, cond });
        }
        res?;

        let mut t = DarbouxTransform {
            u,
            d,
            lambda: lambda.clone(),
            lambda_eigs,
            sol,
            x0,
            x1,
            period: None,
            real: false,
            symmetric: false,
            imag_defect: f64::INFINITY,
            asym_defect: f64::INFINITY,
            floquet_defect: None,
            max_condition: opts.max_condition,
        };
        // Floquet compatibility
        if let Some(tp) = t.u.period() {
            if tp.is_finite() && tp > 0.0 && x1 - x0 >= tp * (1.0 - 1e-12) {
                let xe = (x0 + tp).min(x1);
                let (p0, dp0) = t.phi(x0)?;
                let (p1, dp1) = t.phi(xe)?;
                if let Some(inv0) = p0.clone().try_inverse() {
                    let c = &inv0 * &p1;
                    let e1 = (&p0 * &c - &p1).norm() / p1.norm().max(1e-300);
                    let e2 = (&dp0 * &c - &dp1).norm() / dp1.norm().max(p1.norm()).max(1e-300);
                    let e3 = (&c * lambda - lambda * &c).norm()
                        / (c.norm() * lambda.norm().max(1.0)).max(1e-300);
                    let e = e1.max(e2).max(e3);
                    t.floquet_defect = Some(e);
                    if e <= opts.floquet_tol {
                        t.period = Some(tp);
                    }
                }
            }
        }
        // reality and symmetry of Ũ on a grid
        let span = t.period.unwrap_or(x1 - x0);
        let (mut im, mut asym) = (0.0f64, 0.0f64);
        for k in 0..64 {
            let x = x0 + span * (k as f64 + 0.5) / 64.0;
            let fr = t.frame(x)?;
            let un = &fr.u_new;
            let nrm = un.norm().max(1e-300);
            im = im.max(un.map(|z| Complex64::new(0.0, z.im)).norm() / nrm);
            asym = asym.max((un - un.transpose()).norm() / nrm);
        }
        t.imag_defect = im;
        t.asym_defect = asym;
        t.real = im <= opts.detect_tol;
        t.symmetric = asym <= opts.detect_tol;
        Ok(t)
    }

    /// The dimension d.
    pub fn dim(&self) -> usize {
        self.d
    }

    /// The constant Λ of (phiU).
    pub fn lambda(&self) -> &CMat {
        &self.lambda
    }

    /// spec Λ = spec B (B = φΛφ⁻¹ is similar to Λ).
    pub fn spectrum_b(&self) -> &[Complex64] {
        &self.lambda_eigs
    }

    /// The old potential U.
    pub fn old_potential(&self) -> &Arc<dyn Potential> {
        &self.u
    }

    /// The integrated interval `[x0, x1]`.
    pub fn interval(&self) -> (f64, f64) {
        (self.x0, self.x1)
    }

    /// The relative defect of the Floquet-compatibility test, if it was run.
    pub fn floquet_defect(&self) -> Option<f64> {
        self.floquet_defect
    }

    /// Largest ‖Im Ũ‖/‖Ũ‖ on the check grid.
    pub fn imaginary_defect(&self) -> f64 {
        self.imag_defect
    }

    /// Largest ‖Ũ − Ũᵀ‖/‖Ũ‖ on the check grid (the matrix DT is not symmetric in general,
    /// remark after (ALLA)).
    pub fn asymmetry(&self) -> f64 {
        self.asym_defect
    }

    /// φ(x), φ'(x) from the dense output (only inside `[x0, x1]`, no periodic reduction:
    /// φ itself is only Floquet-periodic).
    pub fn phi(&self, x: f64) -> Result<(CMat, CMat), DarbouxError> {
        let mut y = vec![0.0; 4 * self.d * self.d];
        if !x.is_finite() || self.sol.eval(x, &mut y).is_none() {
            return Err(DarbouxError::OutOfRange {
                x,
                lo: self.x0,
                hi: self.x1,
            });
        }
        Ok(unpack(self.d, &y))
    }

    fn reduce(&self, x: f64) -> f64 {
        match self.period {
            Some(t) => (self.x0 + (x - self.x0).rem_euclid(t)).min(self.x1),
            None => x,
        }
    }

    /// The frame at x: φ, φ', φ'' (phiU), F, F', B (phiB), U and Ũ (u1).
    pub fn frame(&self, x: f64) -> Result<DarbouxFrame, DarbouxError> {
        let xr = self.reduce(x);
        let (phi, dphi) = self.phi(xr)?;
        let cond = singularity(&phi, &dphi);
        let phi_inv = match phi.clone().try_inverse() {
            Some(m) if cond.is_finite() && cond <= 1e3 * self.max_condition => m,
            _ => return Err(DarbouxError::Singular { x: xr, cond }),
        };
        let u = self.u.eval(xr);
        if u.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
            return Err(DarbouxError::NonFinitePotential(xr));
        }
        let ddphi = &u * &phi - &phi * &self.lambda;
        let g = &dphi * &phi_inv;
        let f = -&g;
        let df = -(&ddphi * &phi_inv) + &g * &g;
        let b = &phi * &self.lambda * &phi_inv;
        let u_new = &u + &df * Complex64::new(2.0, 0.0);
        Ok(DarbouxFrame {
            x: xr,
            phi,
            dphi,
            ddphi,
            phi_inv,
            u,
            f,
            df,
            b,
            u_new,
        })
    }

    /// F(x) = −φ'φ⁻¹ (phiB).
    pub fn f(&self, x: f64) -> Result<CMat, DarbouxError> {
        Ok(self.frame(x)?.f)
    }

    /// B(x) = φΛφ⁻¹ (phiB).
    pub fn b(&self, x: f64) -> Result<CMat, DarbouxError> {
        Ok(self.frame(x)?.b)
    }

    /// Ũ(x) = U + 2F' (u1), unprojected.
    pub fn new_potential_at(&self, x: f64) -> Result<CMat, DarbouxError> {
        Ok(self.frame(x)?.u_new)
    }

    /// The DT `ψ̃ = Aψ = ψ' + Fψ` of a solution of (psixx) `ψ'' = (U − λ)ψ` given by ψ(x),
    /// ψ'(x) (d×k, k columns at once), with its derivative
    /// `ψ̃' = (U − λ)ψ + F'ψ + Fψ'`: the Cauchy data of a solution of the new equation
    /// `ψ̃'' = (Ũ − λ)ψ̃`.
    pub fn apply(
        &self,
        x: f64,
        lambda: Complex64,
        psi: &CMat,
        dpsi: &CMat,
    ) -> Result<(CMat, CMat), DarbouxError> {
        self.check_vectors(lambda, psi, dpsi)?;
        let fr = self.frame(x)?;
        let pt = dpsi + &fr.f * psi;
        let ul = &fr.u - CMat::identity(self.d, self.d) * lambda;
        let dpt = &ul * psi + &fr.df * psi + &fr.f * dpsi;
        Ok((pt, dpt))
    }

    /// The inverse DT `ψ = (λI − B)⁻¹Āψ̃`, `Āψ̃ = −ψ̃' + Fψ̃` (erratum E7), with
    /// `ψ' = ψ̃ − Fψ`. Refused with [`DarbouxError::LambdaInSpectrumB`] when λ is within
    /// `1e-10·max(1, |β|)` of an eigenvalue β of Λ (= spec B), where `λI − B` is singular.
    pub fn invert(
        &self,
        x: f64,
        lambda: Complex64,
        psi_new: &CMat,
        dpsi_new: &CMat,
    ) -> Result<(CMat, CMat), DarbouxError> {
        self.check_vectors(lambda, psi_new, dpsi_new)?;
        for &beta in &self.lambda_eigs {
            let dist = (lambda - beta).norm();
            if dist <= 1e-10 * beta.norm().max(1.0) {
                return Err(DarbouxError::LambdaInSpectrumB { lambda, beta, dist });
            }
        }
        let fr = self.frame(x)?;
        let abar = -dpsi_new + &fr.f * psi_new;
        let m = CMat::identity(self.d, self.d) * lambda - &fr.b;
        let lu = m.lu();
        let psi = lu.solve(&abar).ok_or(DarbouxError::LambdaInSpectrumB {
            lambda,
            beta: lambda,
            dist: 0.0,
        })?;
        let dpsi = psi_new - &fr.f * &psi;
        Ok((psi, dpsi))
    }

    fn check_vectors(&self, lambda: Complex64, a: &CMat, b: &CMat) -> Result<(), DarbouxError> {
        if !(lambda.re.is_finite() && lambda.im.is_finite()) {
            return Err(DarbouxError::Invalid(format!("λ = {lambda} is not finite")));
        }
        check_shape("ψ", a, self.d, a.ncols())?;
        check_shape("ψ'", b, self.d, a.ncols())?;
        Ok(())
    }
}

impl Potential for DarbouxTransform {
    fn dim(&self) -> usize {
        self.d
    }

    /// Ũ = U + 2F' (u1); NaN outside the interval of a non-periodic transformation or where
    /// φ is singular; the real (symmetrised) part when Ũ was detected real (symmetric).
    fn eval_into(&self, x: f64, out: &mut CMat) {
        match self.frame(x) {
            Ok(fr) => {
                out.copy_from(&fr.u_new);
                if self.real {
                    out.iter_mut().for_each(|z| z.im = 0.0);
                }
                if self.symmetric {
                    for i in 0..self.d {
                        for j in i + 1..self.d {
                            let m = 0.5 * (out[(i, j)] + out[(j, i)]);
                            out[(i, j)] = m;
                            out[(j, i)] = m;
                        }
                    }
                }
            }
            Err(_) => out.fill(Complex64::new(f64::NAN, f64::NAN)),
        }
    }

    fn period(&self) -> Option<f64> {
        self.period
    }

    fn is_real(&self) -> bool {
        self.real
    }

    fn is_symmetric(&self) -> bool {
        self.symmetric
    }
}

/// The Jordan block `βI + N` (N the nilpotent shift, ones above the diagonal), a Λ for
/// (phiU2) built from a solution and its adjoint vectors.
pub fn jordan_block(beta: Complex64, d: usize) -> CMat {
    CMat::from_fn(d, d, |i, j| {
        if i == j {
            beta
        } else if j == i + 1 {
            Complex64::new(1.0, 0.0)
        } else {
            Complex64::new(0.0, 0.0)
        }
    })
}

/// `Λ = diag(β⁽¹⁾, …, β⁽ᵈ⁾)` for (phiU2).
pub fn diagonal_lambda(betas: &[Complex64]) -> CMat {
    CMat::from_diagonal(&nalgebra::DVector::from_column_slice(betas))
}

/// The block matrices (UFf) of the zero-curvature form (FU):
/// `Û_n = [[0, I], [U_n − λI, 0]]`.
pub fn u_hat(u: &CMat, lambda: Complex64) -> CMat {
    let d = u.nrows();
    let (id, zero) = (CMat::identity(d, d), CMat::zeros(d, d));
    block_matrix(&zero, &id, &(u - &id * lambda), &zero)
}

/// `F̂_n = [[F_n, I], [F_n² + B_n − λI, F_n]]` of (UFf).
pub fn f_hat(f: &CMat, b: &CMat, lambda: Complex64) -> CMat {
    let id = CMat::identity(f.nrows(), f.nrows());
    block_matrix(f, &id, &(f * f + b - &id * lambda), f)
}

/// `F̂'_n` from F'_n and `B'_n = [B_n, F_n]` (ufbn):
/// `[[F', 0], [F'F + FF' + B', F']]`.
pub fn f_hat_derivative(f: &CMat, df: &CMat, db: &CMat) -> CMat {
    let zero = CMat::zeros(f.nrows(), f.nrows());
    block_matrix(df, &zero, &(df * f + f * df + db), df)
}

/// A sequence of elementary DTs (ALLA): `L_n = −D² + U_n`, `A_n = D + F_n`,
/// `A_nL_n = L_{n+1}A_n`, `U_{n+1} = U_n + 2F'_n` (ufbn). Each step integrates (phiU) on the
/// potential produced by the previous one.
#[derive(Clone)]
pub struct DarbouxSequence {
    steps: Vec<Arc<DarbouxTransform>>,
    base: Arc<dyn Potential>,
}

impl std::fmt::Debug for DarbouxSequence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DarbouxSequence")
            .field("d", &self.base.dim())
            .field("steps", &self.steps)
            .finish()
    }
}

impl DarbouxSequence {
    /// A sequence starting at `L_0 = −D² + U_0`.
    pub fn new(u0: Arc<dyn Potential>) -> Self {
        DarbouxSequence {
            steps: Vec::new(),
            base: u0,
        }
    }

    /// Number of transformations m (the sequence runs from L_0 to L_m).
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// Whether no transformation has been applied.
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    /// The potential U_n (n = 0..=len).
    pub fn potential(&self, n: usize) -> Result<Arc<dyn Potential>, DarbouxError> {
        if n == 0 {
            Ok(self.base.clone())
        } else if n <= self.steps.len() {
            Ok(self.steps[n - 1].clone())
        } else {
            Err(DarbouxError::NoSuchStep {
                n,
                len: self.steps.len(),
            })
        }
    }

    /// The elementary DT number n (n < len), from L_n to L_{n+1}.
    pub fn step(&self, n: usize) -> Result<&DarbouxTransform, DarbouxError> {
        self.steps
            .get(n)
            .map(|s| s.as_ref())
            .ok_or(DarbouxError::NoSuchStep {
                n,
                len: self.steps.len(),
            })
    }

    /// Apply one more elementary DT to the last potential U_m with a solution φ of
    /// `L_mφ = φΛ` given by its Cauchy data at x0 (see [`DarbouxTransform::new`]).
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        lambda: &CMat,
        phi0: &CMat,
        dphi0: &CMat,
        x0: f64,
        x1: f64,
        opts: &DarbouxOptions,
    ) -> Result<&DarbouxTransform, DarbouxError> {
        let u = self.potential(self.steps.len())?;
        let t = DarbouxTransform::new(u, lambda, phi0, dphi0, x0, x1, opts)?;
        self.steps.push(Arc::new(t));
        Ok(self.steps.last().expect("just pushed"))
    }

    /// Residuals at x of (ufbn) for step n: `‖U_{n+1} − U_n − 2F'_n‖`,
    /// `‖U_n − (−F'_n + F_n² + B_n)‖`, relative to `max(1, ‖U_n‖)`.
    pub fn ufbn_residuals(&self, n: usize, x: f64) -> Result<(f64, f64), DarbouxError> {
        let fr = self.step(n)?.frame(x)?;
        let u_next = self.potential(n + 1)?.eval(x);
        let scale = fr.u.norm().max(1.0);
        let r1 = (&u_next - &fr.u - &fr.df * Complex64::new(2.0, 0.0)).norm() / scale;
        let r2 = (&fr.u - (-&fr.df + &fr.f * &fr.f + &fr.b)).norm() / scale;
        Ok((r1, r2))
    }

    /// Residual at x of the dressing chain (fbx) between steps n and n + 1:
    /// `‖F'_{n+1} + F'_n − (F²_{n+1} − F²_n + B_{n+1} − B_n)‖`, relative to
    /// `max(1, ‖F_n‖², ‖F_{n+1}‖², ‖B_n‖, ‖B_{n+1}‖)`.
    pub fn fbx_residual(&self, n: usize, x: f64) -> Result<f64, DarbouxError> {
        let a = self.step(n)?.frame(x)?;
        let b = self.step(n + 1)?.frame(x)?;
        let r = &b.df + &a.df - (&b.f * &b.f - &a.f * &a.f + &b.b - &a.b);
        let scale = 1f64
            .max(a.f.norm().powi(2))
            .max(b.f.norm().powi(2))
            .max(a.b.norm())
            .max(b.b.norm());
        Ok(r.norm() / scale)
    }

    /// Residual at x of the zero-curvature form (FU), (UFf) for step n:
    /// `‖F̂'_n − (Û_{n+1}F̂_n − F̂_nÛ_n)‖ / max(1, ‖Û_{n+1}‖‖F̂_n‖)`, with `F̂'_n` from
    /// `F'_n` and `B'_n = [B_n, F_n]` (no differencing) and `U_{n+1}` from the next potential.
    pub fn zero_curvature_residual(
        &self,
        n: usize,
        x: f64,
        lambda: Complex64,
    ) -> Result<f64, DarbouxError> {
        let fr = self.step(n)?.frame(x)?;
        let u_next = self.potential(n + 1)?.eval(x);
        let uh0 = u_hat(&fr.u, lambda);
        let uh1 = u_hat(&u_next, lambda);
        let fh = f_hat(&fr.f, &fr.b, lambda);
        let dfh = f_hat_derivative(&fr.f, &fr.df, &fr.db());
        let r = &dfh - (&uh1 * &fh - &fh * &uh0);
        Ok(r.norm() / (uh1.norm() * fh.norm()).max(1.0))
    }
}

/// The block matrices (UFv) of the chain (vbx) in the variables (ufv) `U_n = 2V'_n`,
/// `F_n = V_{n+1} − V_n`: `Û_n = [[V_n, I], [V'_n − V_n² − λI, −V_n]]`.
pub fn u_hat_v(v: &CMat, dv: &CMat, lambda: Complex64) -> CMat {
    let id = CMat::identity(v.nrows(), v.nrows());
    block_matrix(v, &id, &(dv - v * v - &id * lambda), &-v)
}

/// `F̂_n = [[V_{n+1}, I], [B_n − V_nV_{n+1} − λI, −V_n]]` of (UFv).
pub fn f_hat_v(v: &CMat, v_next: &CMat, b: &CMat, lambda: Complex64) -> CMat {
    let id = CMat::identity(v.nrows(), v.nrows());
    block_matrix(v_next, &id, &(b - v * v_next - &id * lambda), &-v)
}

impl DarbouxSequence {
    /// Residual at x of the zero-curvature form (FU) with the matrices (UFv), for step n:
    /// `V_n(x) = V_0(x) + F_0 + … + F_{n−1}` (ufv) with the value `v0 = V_0(x)` given (any
    /// matrix: only `V'_0 = U_0/2` is fixed by (ufv)), `V'_k = U_k/2`, and
    /// `F̂'_n = [[V'_{n+1}, 0], [B'_n − V'_nV_{n+1} − V_nV'_{n+1}, −V'_n]]`, `B'_n = [B_n, F_n]`.
    /// Relative to `max(1, ‖Û_{n+1}‖‖F̂_n‖)`.
    pub fn zero_curvature_residual_v(
        &self,
        n: usize,
        x: f64,
        lambda: Complex64,
        v0: &CMat,
    ) -> Result<f64, DarbouxError> {
        let d = self.base.dim();
        check_shape("V_0(x)", v0, d, d)?;
        let fr = self.step(n)?.frame(x)?;
        let mut v = v0.clone();
        for k in 0..n {
            v += self.step(k)?.frame(x)?.f;
        }
        let v_next = &v + &fr.f;
        let half = Complex64::new(0.5, 0.0);
        let dv = &fr.u * half;
        let dv_next = self.potential(n + 1)?.eval(x) * half;
        let uh0 = u_hat_v(&v, &dv, lambda);
        let uh1 = u_hat_v(&v_next, &dv_next, lambda);
        let fh = f_hat_v(&v, &v_next, &fr.b, lambda);
        let low = fr.db() - &dv * &v_next - &v * &dv_next;
        let mut dfh = CMat::zeros(2 * d, 2 * d);
        for i in 0..d {
            for j in 0..d {
                dfh[(i, j)] = dv_next[(i, j)];
                dfh[(d + i, d + j)] = -dv[(i, j)];
                dfh[(d + i, j)] = low[(i, j)];
            }
        }
        let r = &dfh - (&uh1 * &fh - &fh * &uh0);
        Ok(r.norm() / (uh1.norm() * fh.norm()).max(1.0))
    }
}

impl DarbouxTransform {
    /// The iso-spectral Darboux transformation (u1) of a T-periodic potential at Λ = βI with β
    /// below its spectrum: φ spans the d growing Floquet solutions at β ([`floquet_frame`]),
    /// so that F, B and Ũ = U + 2F' keep the period T and Ũ has the spectrum of U. Built over
    /// one period. Errors: no period, β not finite, β not below the spectrum
    /// ([`DarbouxError::NotBelowSpectrum`]), a failed monodromy or integration.
    ///
    /// ```
    /// use dressing::darboux::DarbouxTransform;
    /// use dressing::spectral::potential::PseudoMathieu;
    /// use dressing::spectral::Potential;
    /// use std::sync::Arc;
    /// // (A) with A = 1 has its spectrum above −A²/4 = −0.25
    /// let t = DarbouxTransform::below_spectrum(Arc::new(PseudoMathieu { a: 1.0 }), -1.0).unwrap();
    /// assert_eq!(t.period(), Some(std::f64::consts::PI));
    /// assert!(DarbouxTransform::below_spectrum(Arc::new(PseudoMathieu { a: 1.0 }), 3.0).is_err());
    /// ```
    pub fn below_spectrum(u: Arc<dyn Potential>, beta: f64) -> Result<Self, DarbouxError> {
        let t = u.period().ok_or(DarbouxError::NotPeriodic)?;
        if !beta.is_finite() {
            return Err(DarbouxError::Invalid(format!("β = {beta} is not finite")));
        }
        let (mono, _) = crate::spectral::floquet::Monodromy::converged(
            u.as_ref(),
            crate::ode::magnus::MagnusOrder::Six,
            &[beta],
            1e-13,
        )?;
        let (phi0, dphi0) = floquet_frame(&mono, beta)?;
        let lambda = diagonal_lambda(&vec![Complex64::new(beta, 0.0); u.dim()]);
        let dt = DarbouxTransform::new(
            u,
            &lambda,
            &phi0,
            &dphi0,
            0.0,
            t,
            &DarbouxOptions::default(),
        )?;
        if dt.period().is_none() {
            return Err(DarbouxError::NotBelowSpectrum {
                beta,
                defect: dt.floquet_defect().unwrap_or(f64::INFINITY),
            });
        }
        Ok(dt)
    }

    /// Ũ at `n` equal steps over one period (n ≥ 1; the real or symmetrised part where Ũ was
    /// detected real or symmetric); an error if a sample is not finite.
    pub fn tabulate(&self, n: usize) -> Result<Vec<CMat>, DarbouxError> {
        let t = self.period().ok_or(DarbouxError::NotPeriodic)?;
        if n == 0 {
            return Err(DarbouxError::Invalid(
                "at least one sample is needed".into(),
            ));
        }
        let step = t / n as f64;
        (0..n)
            .map(|k| {
                let x = k as f64 * step;
                let mut m = self.eval(x);
                if self.is_real() {
                    m = m.map(|z| Complex64::new(z.re, 0.0));
                }
                if m.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
                    Err(DarbouxError::NonFinitePotential(x))
                } else {
                    Ok(m)
                }
            })
            .collect()
    }
}

/// Initial data (φ(x0), φ'(x0)) for a Darboux transformation (phiB) of a T-periodic potential
/// that keeps the new potential T-periodic: at a β below the spectrum the monodromy M(β) has d
/// multipliers outside the unit circle; their invariant subspace (found by subspace iteration
/// with Gram–Schmidt on M) gives solutions with φ(x0 + T) = φ(x0)K, and with Λ = βI (which
/// commutes with every K) F, B and Ũ = U + 2F' (u1) are T-periodic (and iso-spectral to U).
pub fn floquet_frame(
    mono: &crate::spectral::floquet::Monodromy,
    beta: f64,
) -> Result<(CMat, CMat), DarbouxError> {
    let d = mono.dim();
    let m = mono.matrix(Complex64::new(beta, 0.0));
    let mut q = CMat::from_fn(2 * d, d, |i, j| {
        Complex64::new(1.0 + ((i * 3 + j * 5) % 7) as f64, 0.0)
    });
    for _ in 0..200 {
        q = &m * q;
        for j in 0..d {
            let mut cj = q.column(j).into_owned();
            for k in 0..j {
                let ck = q.column(k).into_owned();
                let p = ck.dotc(&cj);
                cj -= ck * p;
            }
            let nrm = cj.norm();
            if !(nrm.is_finite() && nrm > 0.0) {
                return Err(DarbouxError::Invalid(format!(
                    "no Floquet frame at β = {beta}: the monodromy has no {d}-dimensional growing subspace there (β must lie below the spectrum)"
                )));
            }
            cj /= Complex64::new(nrm, 0.0);
            q.set_column(j, &cj);
        }
    }
    Ok((q.rows(0, d).into_owned(), q.rows(d, d).into_owned()))
}

/// Theorem 2 built: the body frame of the top (Bog2) from eigenfunctions of its Schrödinger
/// operator L = −D² + U, U = Ω² − Ω' + P (schbog), which is the potential (ufb) of the chain
/// C = J, F = Ω, B = P of (redtop).
///
/// With Λ = diag(spec P(0)) (ascending) and V the orthonormal eigenvectors of P(0)
/// (P(0) = VΛVᵀ), the solution of Lφ = φΛ (phiU2) with φ(0) = V, φ'(0) = −Ω(0)V gives, by
/// (phiB), F = −φ'φ⁻¹ = Ω and B = φΛφ⁻¹ = P along the solution, φ = gᵀ for the body frame
/// `g' = gΩ` with g(0) = Vᵀ (not ġ = Ωg, docs/errata.md C6), and the transformed potential
/// Ũ = U + 2F' (u1) equals JUJ⁻¹ (the Darboux-transformed operator is JLJ⁻¹). The
/// transformation is built on [0, x_end] (φ stays invertible: it is orthogonal). Returns it
/// with V.
pub fn top_frame(
    top: &crate::top::Top,
    s: &crate::top::TopState,
    x_end: f64,
    opts: &DarbouxOptions,
) -> Result<(DarbouxTransform, CMat), DarbouxError> {
    let d = top.dim();
    if !(x_end.is_finite() && x_end > 0.0) {
        return Err(DarbouxError::Interval(0.0, x_end));
    }
    let (c, cs) = top.to_chain(s);
    let chain = crate::chain::Chain::new(c, Complex64::new(0.0, 0.0))
        .map_err(|e| DarbouxError::Invalid(e.to_string()))?;
    let pot = crate::spectral::solution::SolutionPotential::from_chain(&chain, &cs, x_end)?;
    let eig = nalgebra::linalg::SymmetricEigen::new(s.p.clone());
    let mut order: Vec<usize> = (0..d).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let v = CMat::from_fn(d, d, |i, j| {
        Complex64::new(eig.eigenvectors[(i, order[j])], 0.0)
    });
    let lambda = CMat::from_fn(d, d, |i, j| {
        Complex64::new(
            if i == j {
                eig.eigenvalues[order[i]]
            } else {
                0.0
            },
            0.0,
        )
    });
    let omega = s.omega.map(|x| Complex64::new(x, 0.0));
    let dv = -(&omega * &v);
    let t = DarbouxTransform::new(Arc::new(pot), &lambda, &v, &dv, 0.0, x_end, opts)?;
    Ok((t, v))
}

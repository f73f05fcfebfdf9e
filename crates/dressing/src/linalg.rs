//! Small dense complex linear algebra for the matrix dressing chain.
//!
//! The period-one dressing chain (fbtop) of the paper,
//!
//! ```text
//! C F' + F' C = [C, F² + B] + 2αC,      B' = [B, F],
//! ```
//!
//! is an *implicit* system for `F`: every evaluation of its right-hand side has to solve the
//! Sylvester equation `C X + X C = R` for `X = F'`. This module provides
//!
//! - [`commutator`] / [`anticommutator`] (and allocation-free `_into` versions);
//! - [`SylvesterSolver`], a Bartels–Stewart solver that factors `C = Q T Qᴴ` (complex Schur
//!   form; nalgebra's, with a built-in single-shift QR as fallback where nalgebra's does not
//!   converge) **once** and then solves `C X + X C = R` for any number of right-hand sides
//!   without allocating;
//! - [`check_nondeg`], the paper's non-degeneracy condition (nondeg) `c_i + c_j ≠ 0` on the
//!   eigenvalues of `C`, under which the Sylvester operator `X ↦ C X + X C` is invertible;
//! - [`sylvester_residual`], [`frobenius`], and the constructors [`cmat_from_rows`] and
//!   [`cmat_from_real_rows`].
//!
//! Everything works on square complex matrices of any size `d ≥ 1`, diagonalisable or not.

use nalgebra::DMatrix;
use num_complex::Complex64;

/// A dense complex matrix, the type of `C`, `F`, `B` in the dressing chain (fbtop).
pub type CMat = DMatrix<Complex64>;

/// The multiple of `ε · max(1, ‖C‖_F)` used by [`SylvesterSolver::new`] as the tolerance of
/// the non-degeneracy test (nondeg); see [`SylvesterSolver::new`] for the justification.
pub const NONDEG_TOL_FACTOR: f64 = 512.0;

const ZERO: Complex64 = Complex64 { re: 0.0, im: 0.0 };

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

/// Why a matrix `C` cannot be used as the coefficient of the Sylvester equation `CX + XC = R`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LinalgError {
    /// `C` is not square.
    #[error("C must be a square matrix, but it is {rows}×{cols}")]
    NotSquare {
        /// Number of rows of the offending matrix.
        rows: usize,
        /// Number of columns of the offending matrix.
        cols: usize,
    },
    /// `C` is the empty `0×0` matrix.
    #[error("C is the empty 0×0 matrix; the dressing chain needs d ≥ 1")]
    Empty,
    /// `C` (or an eigenvalue list) has a NaN or infinite entry.
    #[error("C has a non-finite (NaN or infinite) entry")]
    NonFinite,
    /// The non-degeneracy condition (nondeg) `c_i + c_j ≠ 0` of the paper is violated: two
    /// eigenvalues `c_i`, `c_j` of `C` satisfy `|c_i + c_j| <= tol`. `i` and `j` (with
    /// `i <= j`) are 1-based indices into the eigenvalue list; `i == j` means `C` is singular.
    #[error("{}", degenerate_message(*.i, *.j, *.ci, *.cj, *.tol))]
    Degenerate {
        /// 1-based index of the first eigenvalue of the pair.
        i: usize,
        /// 1-based index of the second eigenvalue of the pair (`j >= i`).
        j: usize,
        /// The eigenvalue `c_i`.
        ci: Complex64,
        /// The eigenvalue `c_j`.
        cj: Complex64,
        /// The tolerance the sum was compared against.
        tol: f64,
    },
    /// The complex Schur decomposition (of `C` in the Sylvester solve, or of a matrix whose
    /// eigenvalues were asked for) did not converge, or returned a non-finite or inaccurate
    /// factorisation.
    #[error(
        "the complex Schur decomposition (of C in the Sylvester solve, or of the matrix whose \
         eigenvalues were asked for) failed to converge to an accurate result"
    )]
    SchurFailed,
}

fn degenerate_message(i: usize, j: usize, ci: Complex64, cj: Complex64, tol: f64) -> String {
    let tail = "violating the non-degeneracy condition (nondeg) c_i + c_j != 0 of the paper: \
                CX + XC = R has no unique solution";
    if i == j {
        format!(
            "the eigenvalue c_{i} = {} of C satisfies c_{i} + c_{i} = 0 (|2 c_{i}| = {:.1e} <= \
             {:.1e}), i.e. C is singular, {tail}",
            fmt_complex(ci),
            (ci + ci).norm(),
            tol
        )
    } else {
        format!(
            "the eigenvalues c_{i} = {} and c_{j} = {} of C satisfy c_{i} + c_{j} = 0 \
             (|c_{i} + c_{j}| = {:.1e} <= {:.1e}), {tail}",
            fmt_complex(ci),
            fmt_complex(cj),
            (ci + cj).norm(),
            tol
        )
    }
}

/// A real number with at most 6 significant digits and no trailing zeros: `1`, `-0.999`,
/// `1.5e-7`.
fn fmt_real(x: f64) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    let a = x.abs();
    if (1e-4..1e6).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{x:.5e}");
        let (mant, exp) = s.split_once('e').unwrap_or((&s, "0"));
        let mant = if mant.contains('.') {
            mant.trim_end_matches('0').trim_end_matches('.')
        } else {
            mant
        };
        format!("{mant}e{exp}")
    }
}

/// `a+bi` / `a-bi` with [`fmt_real`] parts, e.g. `1+0i`, `-1+0.001i`, `0.5-2i`.
fn fmt_complex(z: Complex64) -> String {
    let sign = if z.im < 0.0 { '-' } else { '+' };
    format!("{}{sign}{}i", fmt_real(z.re), fmt_real(z.im.abs()))
}

// ---------------------------------------------------------------------------------------------
// Constructors and norms
// ---------------------------------------------------------------------------------------------

/// The 2d×2d block matrix `[[a, b], [c, e]]` from four d×d blocks (the shape of the
/// zero-curvature matrices (UFf), (UFv) and of the first-order form of `L = −D² + U`).
///
/// # Panics
/// If the blocks are not all square of one size.
pub fn block_matrix(a: &CMat, b: &CMat, c: &CMat, e: &CMat) -> CMat {
    let d = a.nrows();
    for m in [a, b, c, e] {
        assert!(m.nrows() == d && m.ncols() == d, "blocks of one size d×d");
    }
    let mut m = CMat::zeros(2 * d, 2 * d);
    m.view_mut((0, 0), (d, d)).copy_from(a);
    m.view_mut((0, d), (d, d)).copy_from(b);
    m.view_mut((d, 0), (d, d)).copy_from(c);
    m.view_mut((d, d), (d, d)).copy_from(e);
    m
}

/// `max(a, b)` that propagates NaN (unlike [`f64::max`], which drops it): for folding error
/// measures, where a NaN must make the result NaN and fail every `≤ tol` test, never read as
/// zero.
pub fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// Builds a [`CMat`] from rows of `(re, im)` pairs, e.g.
/// `cmat_from_rows(&[[(1.0, 0.0), (0.0, 1.0)], [(0.0, 0.0), (1.0, 0.0)]])`.
///
/// # Panics
/// If the rows do not all have the same length.
pub fn cmat_from_rows<R: AsRef<[(f64, f64)]>>(rows: &[R]) -> CMat {
    let nrows = rows.len();
    let ncols = rows.first().map_or(0, |r| r.as_ref().len());
    assert!(
        rows.iter().all(|r| r.as_ref().len() == ncols),
        "cmat_from_rows: all rows must have the same length"
    );
    CMat::from_fn(nrows, ncols, |i, j| {
        let (re, im) = rows[i].as_ref()[j];
        Complex64::new(re, im)
    })
}

/// Builds a real-valued [`CMat`] from rows of `f64`, e.g.
/// `cmat_from_real_rows(&[[1.0, 1.0], [0.0, 1.0]])` (the Jordan block).
///
/// # Panics
/// If the rows do not all have the same length.
pub fn cmat_from_real_rows<R: AsRef<[f64]>>(rows: &[R]) -> CMat {
    let nrows = rows.len();
    let ncols = rows.first().map_or(0, |r| r.as_ref().len());
    assert!(
        rows.iter().all(|r| r.as_ref().len() == ncols),
        "cmat_from_real_rows: all rows must have the same length"
    );
    CMat::from_fn(nrows, ncols, |i, j| {
        Complex64::new(rows[i].as_ref()[j], 0.0)
    })
}

/// Frobenius norm `‖A‖_F = (Σ |a_ij|²)^{1/2}`, computed with scaling so that it neither
/// overflows nor underflows for finite entries of any magnitude.
pub fn frobenius(a: &CMat) -> f64 {
    let scale = a
        .iter()
        .fold(0.0_f64, |m, z| m.max(z.re.abs()).max(z.im.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return scale;
    }
    let inv = 1.0 / scale;
    let ssq: f64 = a
        .iter()
        .map(|z| {
            let (x, y) = (z.re * inv, z.im * inv);
            x * x + y * y
        })
        .sum();
    scale * ssq.sqrt()
}

// ---------------------------------------------------------------------------------------------
// Commutators
// ---------------------------------------------------------------------------------------------

/// `out (+)= ± a b` for square column-major `d×d` slices; `ACC = false` overwrites `out`.
///
/// Column-oriented (`out_j += Σ_k a_k b_kj`, unit stride), with the `k` loop unrolled by four
/// so that each entry of `out` is loaded and stored once per four multiply–adds. Marked
/// `inline(always)` so that calls with a constant `d` (see [`SylvesterSolver::solve_into`]) are
/// fully unrolled by the compiler.
#[inline(always)]
fn gemm_sq<const ACC: bool, const NEG: bool>(
    d: usize,
    a: &[Complex64],
    b: &[Complex64],
    out: &mut [Complex64],
) {
    assert!(a.len() == d * d && b.len() == d * d && out.len() == d * d);
    let sgn = |z: Complex64| if NEG { -z } else { z };
    for (oc, bc) in out.chunks_exact_mut(d).zip(b.chunks_exact(d)) {
        if !ACC {
            oc.fill(ZERO);
        }
        let mut k = 0;
        while k + 4 <= d {
            let (b0, b1, b2, b3) = (sgn(bc[k]), sgn(bc[k + 1]), sgn(bc[k + 2]), sgn(bc[k + 3]));
            let a0 = &a[k * d..(k + 1) * d];
            let a1 = &a[(k + 1) * d..(k + 2) * d];
            let a2 = &a[(k + 2) * d..(k + 3) * d];
            let a3 = &a[(k + 3) * d..(k + 4) * d];
            for i in 0..d {
                oc[i] += a0[i] * b0 + a1[i] * b1 + a2[i] * b2 + a3[i] * b3;
            }
            k += 4;
        }
        while k < d {
            let bk = sgn(bc[k]);
            for (o, &aik) in oc.iter_mut().zip(&a[k * d..(k + 1) * d]) {
                *o += aik * bk;
            }
            k += 1;
        }
    }
}

fn assert_same_square(name: &str, a: &CMat, b: &CMat, out: &CMat) {
    let d = a.nrows();
    assert!(
        a.ncols() == d && b.shape() == (d, d) && out.shape() == (d, d),
        "{name}: all matrices must be square of the same size, got {:?}, {:?} and out {:?}",
        a.shape(),
        b.shape(),
        out.shape()
    );
}

/// The commutator `[A, B] = AB − BA`, the bracket of (fbtop) (`B' = [B, F]`).
///
/// # Panics
/// If `a` and `b` are not square of the same size.
pub fn commutator(a: &CMat, b: &CMat) -> CMat {
    let mut out = CMat::zeros(a.nrows(), a.ncols());
    commutator_into(a, b, &mut out);
    out
}

/// The anticommutator `{A, B} = AB + BA`; `{C, X}` is the Sylvester operator of (fbtop).
///
/// # Panics
/// If `a` and `b` are not square of the same size.
pub fn anticommutator(a: &CMat, b: &CMat) -> CMat {
    let mut out = CMat::zeros(a.nrows(), a.ncols());
    anticommutator_into(a, b, &mut out);
    out
}

/// Writes `[A, B] = AB − BA` into `out` without allocating.
///
/// # Panics
/// If `a`, `b`, `out` are not square of the same size.
pub fn commutator_into(a: &CMat, b: &CMat, out: &mut CMat) {
    assert_same_square("commutator_into", a, b, out);
    let (d, a, b, o) = (a.nrows(), a.as_slice(), b.as_slice(), out.as_mut_slice());
    bracket::<true>(d, a, b, o);
}

/// Writes `{A, B} = AB + BA` into `out` without allocating.
///
/// # Panics
/// If `a`, `b`, `out` are not square of the same size.
pub fn anticommutator_into(a: &CMat, b: &CMat, out: &mut CMat) {
    assert_same_square("anticommutator_into", a, b, out);
    let (d, a, b, o) = (a.nrows(), a.as_slice(), b.as_slice(), out.as_mut_slice());
    bracket::<false>(d, a, b, o);
}

/// `o = ab ∓ ba` (`MINUS`: commutator), with constant `d` for the small sizes.
#[inline]
fn bracket<const MINUS: bool>(d: usize, a: &[Complex64], b: &[Complex64], o: &mut [Complex64]) {
    #[inline(always)]
    fn run<const MINUS: bool>(d: usize, a: &[Complex64], b: &[Complex64], o: &mut [Complex64]) {
        gemm_sq::<false, false>(d, a, b, o);
        gemm_sq::<true, MINUS>(d, b, a, o);
    }
    match d {
        1 => run::<MINUS>(1, a, b, o),
        2 => run::<MINUS>(2, a, b, o),
        3 => run::<MINUS>(3, a, b, o),
        4 => run::<MINUS>(4, a, b, o),
        _ => run::<MINUS>(d, a, b, o),
    }
}

// ---------------------------------------------------------------------------------------------
// Non-degeneracy and residual
// ---------------------------------------------------------------------------------------------

/// Checks the paper's non-degeneracy condition (nondeg), `c_i + c_j ≠ 0` for all `i, j`
/// (including `i = j`, i.e. `C` invertible), on a list of eigenvalues: a pair counts as
/// degenerate when `|c_i + c_j| <= tol`.
///
/// Pairs are scanned in the order `(1,1), (1,2), …, (1,n), (2,2), …`; the error
/// [`LinalgError::Degenerate`] names the first offending pair with 1-based indices `i <= j`.
/// A non-finite eigenvalue gives [`LinalgError::NonFinite`]. `tol` should be `>= 0`.
pub fn check_nondeg(eigs: &[Complex64], tol: f64) -> Result<(), LinalgError> {
    if eigs.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
        return Err(LinalgError::NonFinite);
    }
    for (i, &ci) in eigs.iter().enumerate() {
        for (j, &cj) in eigs.iter().enumerate().skip(i) {
            if (ci + cj).norm() <= tol {
                return Err(LinalgError::Degenerate {
                    i: i + 1,
                    j: j + 1,
                    ci,
                    cj,
                    tol,
                });
            }
        }
    }
    Ok(())
}

/// Relative residual of a computed solution of `CX + XC = R` (the Sylvester equation behind
/// (fbtop)):
///
/// ```text
/// ‖CX + XC − R‖_F / (2 ‖C‖_F ‖X‖_F + ‖R‖_F)
/// ```
///
/// A backward-stable solver makes this `O(d ε)` however ill-conditioned the equation is.
/// Returns `0` when numerator and denominator both vanish.
///
/// # Panics
/// If the shapes do not match.
pub fn sylvester_residual(c: &CMat, x: &CMat, r: &CMat) -> f64 {
    assert!(
        c.is_square() && x.shape() == c.shape() && r.shape() == c.shape(),
        "sylvester_residual: C, X, R must be square of the same size"
    );
    let mut res = anticommutator(c, x);
    res -= r;
    let num = frobenius(&res);
    let den = 2.0 * frobenius(c) * frobenius(x) + frobenius(r);
    if num == 0.0 {
        0.0
    } else {
        num / den
    }
}

// ---------------------------------------------------------------------------------------------
// Sylvester solver
// ---------------------------------------------------------------------------------------------

/// The complex Schur form with its validation: nalgebra's implicit double-shift QR first
/// (`max_niter` counts QR sweeps; a bound is needed because 0 would iterate forever); if it
/// does not converge or fails validation, our own single-shift QR with exceptional shifts.
/// Returns `(Q, T, used_fallback)` with `C = Q T Qᴴ`, T upper triangular.
fn schur_validated(c: &CMat, norm_c: f64) -> Result<(CMat, CMat, bool), LinalgError> {
    let d = c.nrows();
    let max_sweeps = 30 * d.max(10);
    nalgebra::linalg::Schur::try_new(c.clone(), f64::EPSILON, max_sweeps)
        .and_then(|s| validate_schur(c, norm_c, s.unpack()))
        .map(|(q, t)| (q, t, false))
        .or_else(|| {
            schur_fallback(c)
                .and_then(|qt| validate_schur(c, norm_c, qt))
                .map(|(q, t)| (q, t, true))
        })
        .ok_or(LinalgError::SchurFailed)
}

fn check_square_finite(a: &CMat) -> Result<f64, LinalgError> {
    let (rows, cols) = a.shape();
    if rows != cols {
        return Err(LinalgError::NotSquare { rows, cols });
    }
    if rows == 0 {
        return Err(LinalgError::Empty);
    }
    let n = frobenius(a);
    if !n.is_finite() {
        return Err(LinalgError::NonFinite);
    }
    Ok(n)
}

/// The complex Schur decomposition `A = Q T Qᴴ` (Q unitary, T upper triangular), computed by
/// the same validated route as the Sylvester solver of (fbtop): nalgebra's QR, with our own
/// shifted QR as a fallback where nalgebra stalls.
pub fn schur(a: &CMat) -> Result<(CMat, CMat), LinalgError> {
    let n = check_square_finite(a)?;
    schur_validated(a, n).map(|(q, t, _)| (q, t))
}

/// Eigenvalues of a square complex matrix (the diagonal of its Schur form, see [`schur`]),
/// used for Floquet multipliers of monodromy matrices.
pub fn eigenvalues(a: &CMat) -> Result<Vec<Complex64>, LinalgError> {
    let (_, t) = schur(a)?;
    Ok((0..t.nrows()).map(|i| t[(i, i)]).collect())
}

/// Bartels–Stewart solver for the Sylvester equation `C X + X C = R` of the dressing chain
/// (fbtop), where `X = F'`.
///
/// [`SylvesterSolver::new`] computes the complex Schur form `C = Q T Qᴴ` (`Q` unitary, `T`
/// upper triangular with the eigenvalues `c_i = t_ii` on its diagonal) once and checks the
/// non-degeneracy condition (nondeg). Each [`solve`](Self::solve) then transforms the equation
/// to `T Y + Y T = R̃` with `R̃ = Qᴴ R Q`, solves it column by column,
///
/// ```text
/// (T + t_jj I) y_j = r̃_j − Σ_{k<j} t_kj y_k      (back substitution, j = 1, …, d),
/// ```
///
/// and returns `X = Q Y Qᴴ`: four `d×d` products and one triangular sweep, `≈ 5 d³` complex
/// multiply–adds, without any eigenvector computation, so non-diagonalisable `C` (Jordan
/// blocks) are handled exactly like diagonalisable ones.
///
/// The method is backward stable in the residual sense: the relative residual
/// [`sylvester_residual`] is `O(d ε)` independently of the conditioning of the equation.
#[derive(Debug, Clone)]
pub struct SylvesterSolver {
    d: usize,
    /// Schur vectors `Q` (column-major `d×d`).
    q: CMat,
    /// `Qᴴ`, stored so that every product in the solve is a plain `A·B`.
    qh: CMat,
    /// Upper-triangular Schur factor `T` (strict lower part exactly zero).
    t: CMat,
    /// `1 / (t_ii + t_jj)` at position `(i, j)`.
    inv_sum: CMat,
    eigs: Vec<Complex64>,
    tol: f64,
    min_sum: f64,
    /// Whether the fallback Schur decomposition was used (nalgebra's did not converge).
    fallback: bool,
}

impl SylvesterSolver {
    /// Factors `C` and checks the non-degeneracy condition (nondeg) with the default,
    /// scale-aware tolerance
    ///
    /// ```text
    /// tol = NONDEG_TOL_FACTOR · ε · max(1, ‖C‖_F) ≈ 1.1e-13 · max(1, ‖C‖_F).
    /// ```
    ///
    /// **Why this tolerance.** The computed Schur form is the exact Schur form of `C + E` with
    /// `‖E‖_F ≤ p(d) ε ‖C‖_F`, `p(d)` a modest polynomial (observed ≲ 10 d at d ≤ 8 and
    /// ≲ 5 d at d = 64, i.e. ≲ 320 for d ≤ 64). If `|t_ii + t_jj| ≤ tol`, moving `t_ii` and `t_jj`
    /// by `(t_ii + t_jj)/2` each, a perturbation of norm ≤ `tol`, makes `C` exactly
    /// degenerate: `C` is then within a relative distance `~ 512 ε ≈ 1e-13` of a matrix
    /// violating (nondeg), which double precision cannot tell apart from `C`, and the solve
    /// would divide rounding errors of size `ε ‖C‖ ‖X‖` by `|t_ii + t_jj| ≤ tol`, leaving no
    /// correct digit. The factor 512 exceeds `p(d)` for `d ≤ 64`, so matrices that are exactly
    /// degenerate, with eigenvalues of moderate condition number, are reliably refused. The
    /// floor `max(1, ·)` makes the test absolute for small `C`: eigenvalue sums below
    /// `≈ 1e-13` count as zero, appropriate for the O(1)-scaled matrices of the chain.
    ///
    /// Defective eigenvalues are only known to `~ ε^{1/m} ‖C‖` for a Jordan block of size `m`
    /// (`~ 1e-8` for `m = 2`). This is harmless when the sums `c_i + c_j` are far from 0, as
    /// for the Jordan block `[[1, 1], [0, 1]]` (sums ≈ 2): the solve stays backward stable and
    /// accurate. But an exactly degenerate `C` whose offending eigenvalue is defective can slip
    /// through as `|c_i + c_j| ~ 1e-8`; inspect [`min_eigenvalue_sum`](Self::min_eigenvalue_sum)
    /// or use [`with_tolerance`](Self::with_tolerance) when that matters.
    ///
    /// # Errors
    /// [`LinalgError::NotSquare`], [`LinalgError::Empty`], [`LinalgError::NonFinite`],
    /// [`LinalgError::Degenerate`] (naming the first offending pair), or
    /// [`LinalgError::SchurFailed`].
    pub fn new(c: &CMat) -> Result<Self, LinalgError> {
        let norm_c = frobenius(c);
        let tol = if norm_c.is_finite() {
            NONDEG_TOL_FACTOR * f64::EPSILON * norm_c.max(1.0)
        } else {
            0.0 // non-finite input is refused by `with_tolerance` before `tol` is used
        };
        Self::with_tolerance(c, tol)
    }

    /// As [`new`](Self::new), but with a caller-chosen tolerance for the non-degeneracy test
    /// (nondeg): a pair of eigenvalues with `|c_i + c_j| <= tol` is refused. Negative or NaN
    /// `tol` is treated as 0, so an exactly vanishing sum is always refused.
    ///
    /// # Errors
    /// As for [`new`](Self::new).
    pub fn with_tolerance(c: &CMat, tol: f64) -> Result<Self, LinalgError> {
        let (rows, cols) = c.shape();
        if rows != cols {
            return Err(LinalgError::NotSquare { rows, cols });
        }
        if rows == 0 {
            return Err(LinalgError::Empty);
        }
        if c.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
            return Err(LinalgError::NonFinite);
        }
        let d = rows;
        let tol = tol.max(0.0); // f64::max returns 0 for NaN
        let norm_c = frobenius(c);
        if !norm_c.is_finite() {
            return Err(LinalgError::NonFinite);
        }

        let (q, t, fallback) = schur_validated(c, norm_c)?;
        let qh = q.adjoint();

        let eigs: Vec<Complex64> = (0..d).map(|i| t[(i, i)]).collect();
        check_nondeg(&eigs, tol)?;
        let mut min_sum = f64::INFINITY;
        let inv_sum = CMat::from_fn(d, d, |i, j| {
            let s = eigs[i] + eigs[j];
            min_sum = min_sum.min(s.norm());
            Complex64::new(1.0, 0.0) / s
        });
        Ok(Self {
            d,
            q,
            qh,
            t,
            inv_sum,
            eigs,
            tol,
            min_sum,
            fallback,
        })
    }

    /// The dimension `d` of `C`.
    pub fn dim(&self) -> usize {
        self.d
    }

    /// The eigenvalues `c_1, …, c_d` of `C` (the diagonal of the Schur factor `T`, in the order
    /// the QR algorithm deflated them; repeated according to algebraic multiplicity). These are
    /// the indices used by [`LinalgError::Degenerate`].
    pub fn eigenvalues(&self) -> &[Complex64] {
        &self.eigs
    }

    /// The tolerance the non-degeneracy test (nondeg) was run with.
    pub fn tolerance(&self) -> f64 {
        self.tol
    }

    /// `min_{i,j} |c_i + c_j|` over the computed eigenvalues: the smallest eigenvalue modulus of
    /// the Sylvester operator `X ↦ CX + XC`, a (lower-bound) indicator of how close `C` is to
    /// violating (nondeg). `1 / min_eigenvalue_sum()` bounds from below the amplification of
    /// perturbations of `R` in `X`.
    pub fn min_eigenvalue_sum(&self) -> f64 {
        self.min_sum
    }

    /// Whether the Schur form came from this module's fallback QR iteration because
    /// nalgebra's did not converge (it lacks exceptional shifts and can stagnate on clustered or
    /// defective eigenvalues at larger `d`). Diagnostic only: both paths are validated alike.
    pub fn used_fallback_schur(&self) -> bool {
        self.fallback
    }

    /// The unitary Schur vectors `Q` of `C = Q T Qᴴ`.
    pub fn schur_vectors(&self) -> &CMat {
        &self.q
    }

    /// The upper-triangular Schur factor `T` of `C = Q T Qᴴ`.
    pub fn schur_form(&self) -> &CMat {
        &self.t
    }

    /// Solves `C X + X C = R` and returns `X` (allocates `X` and a scratch matrix; use
    /// [`solve_into`](Self::solve_into) in hot loops).
    ///
    /// # Panics
    /// If `r` is not `d×d`.
    pub fn solve(&self, r: &CMat) -> CMat {
        let mut x = CMat::zeros(self.d, self.d);
        let mut work = CMat::zeros(self.d, self.d);
        self.solve_into(r, &mut x, &mut work);
        x
    }

    /// [`SylvesterSolver::solve_into`] for `d = D ≤ 3` on column-major slices of length D²
    /// (the stack-array right-hand side of (fbtop) calls it); `D` must equal the solver's d.
    pub(crate) fn solve_small<const D: usize>(&self, r: &[Complex64], x: &mut [Complex64]) {
        debug_assert!(D == self.d && D <= 3);
        solve_fixed::<D>(
            self.q.as_slice(),
            self.qh.as_slice(),
            self.t.as_slice(),
            self.inv_sum.as_slice(),
            r,
            x,
        );
    }

    /// Solves `C X + X C = R` into `x` without allocating; `work` is a `d×d` scratch matrix
    /// whose contents on entry and exit are irrelevant. This is the call to make at every
    /// right-hand-side evaluation of (fbtop). Non-finite entries of `r` propagate into `x`.
    ///
    /// # Panics
    /// If `r`, `x` or `work` is not `d×d`.
    pub fn solve_into(&self, r: &CMat, x: &mut CMat, work: &mut CMat) {
        let d = self.d;
        assert!(
            r.shape() == (d, d) && x.shape() == (d, d) && work.shape() == (d, d),
            "SylvesterSolver::solve_into: r, x, work must be {d}×{d}, got {:?}, {:?}, {:?}",
            r.shape(),
            x.shape(),
            work.shape()
        );
        let (q, qh) = (self.q.as_slice(), self.qh.as_slice());
        let (t, inv) = (self.t.as_slice(), self.inv_sum.as_slice());
        let (r, y, w) = (r.as_slice(), x.as_mut_slice(), work.as_mut_slice());
        // Small sizes get compile-time `d` (fully unrolled kernels); timings on the dev machine:
        // d = 2: 45 ns, 3: 115 ns, 4: 275 ns, 8: 2.3 µs, 64: 0.9 ms.
        match d {
            1 => solve_fixed::<1>(q, qh, t, inv, r, y),
            2 => solve_fixed::<2>(q, qh, t, inv, r, y),
            3 => solve_fixed::<3>(q, qh, t, inv, r, y),
            4 => solve_kernel(4, q, qh, t, inv, r, y, w),
            _ => solve_kernel(d, q, qh, t, inv, r, y, w),
        }
    }
}

/// Copies a column-major `D×D` slice into a stack array (`m[j][i]` = entry `(i, j)`).
#[inline(always)]
fn load<const D: usize>(s: &[Complex64]) -> [[Complex64; D]; D] {
    let mut m = [[ZERO; D]; D];
    for j in 0..D {
        for i in 0..D {
            m[j][i] = s[j * D + i];
        }
    }
    m
}
/// `a b` on stack arrays.
#[inline(always)]
fn mm<const D: usize>(a: &[[Complex64; D]; D], b: &[[Complex64; D]; D]) -> [[Complex64; D]; D] {
    let mut m = [[ZERO; D]; D];
    for j in 0..D {
        for k in 0..D {
            let bkj = b[j][k];
            for i in 0..D {
                m[j][i] += a[k][i] * bkj;
            }
        }
    }
    m
}

/// [`solve_kernel`] on stack arrays, for the smallest sizes (`D ≤ 3`), where keeping every
/// operand in registers beats the slice kernels (d = 3: ≈ 115 ns against ≈ 190 ns).
#[allow(clippy::needless_range_loop)] // rows of two columns of `x` are read and written
#[inline(always)]
fn solve_fixed<const D: usize>(
    q: &[Complex64],
    qh: &[Complex64],
    t: &[Complex64],
    inv: &[Complex64],
    r: &[Complex64],
    y: &mut [Complex64],
) {
    let (q, qh, t, inv, r) = (
        load::<D>(q),
        load::<D>(qh),
        load::<D>(t),
        load::<D>(inv),
        load::<D>(r),
    );
    let mut x = mm(&mm(&qh, &r), &q);
    for j in 0..D {
        for k in 0..j {
            let tkj = t[j][k];
            for i in 0..D {
                let v = x[k][i];
                x[j][i] -= tkj * v;
            }
        }
        for i in (0..D).rev() {
            let yi = x[j][i] * inv[j][i];
            x[j][i] = yi;
            for l in 0..i {
                x[j][l] -= t[i][l] * yi;
            }
        }
    }
    let x = mm(&mm(&q, &x), &qh);
    for j in 0..D {
        for i in 0..D {
            y[j * D + i] = x[j][i];
        }
    }
}

/// The Bartels–Stewart solve on column-major slices: `y = Q (T-solve(Qᴴ r Q)) Qᴴ`, with `w` as
/// scratch. `inline(always)` so that each constant `d` of the dispatch is specialised.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn solve_kernel(
    d: usize,
    q: &[Complex64],
    qh: &[Complex64],
    t: &[Complex64],
    inv_sum: &[Complex64],
    r: &[Complex64],
    y: &mut [Complex64],
    w: &mut [Complex64],
) {
    // R̃ = Qᴴ R Q
    gemm_sq::<false, false>(d, qh, r, w);
    gemm_sq::<false, false>(d, w, q, y);
    // T Y + Y T = R̃, in place
    triangular_sylvester(d, t, inv_sum, y);
    // X = Q Y Qᴴ
    gemm_sq::<false, false>(d, q, y, w);
    gemm_sq::<false, false>(d, w, qh, y);
}

/// Checks a Schur pair `(Q, T)` of `C` and cleans it: finite, `d×d`, strictly lower part of
/// `T` negligible (set to exact zeros), and `‖C − Q T Qᴴ‖_F ≤ 1e-10 ‖C‖_F`. The bound is
/// generous (observed backward errors are ≲ 10 d ε ‖C‖_F): it only catches a broken
/// decomposition, never a merely inaccurate one.
fn validate_schur(c: &CMat, norm_c: f64, (q, mut t): (CMat, CMat)) -> Option<(CMat, CMat)> {
    let d = c.nrows();
    let finite = |m: &CMat| m.iter().all(|z| z.re.is_finite() && z.im.is_finite());
    if q.shape() != (d, d) || t.shape() != (d, d) || !finite(&q) || !finite(&t) {
        return None;
    }
    for j in 0..d {
        for i in j + 1..d {
            if t[(i, j)] != ZERO {
                if t[(i, j)].norm() > f64::EPSILON * norm_c {
                    return None;
                }
                t[(i, j)] = ZERO;
            }
        }
    }
    let back = frobenius(&(c - &q * &t * q.adjoint()));
    if back > 1e-10 * norm_c {
        return None;
    }
    Some((q, t))
}

/// Solves `T Y + Y T = R` in place (`y` holds `R` on entry, `Y` on exit) for upper-triangular
/// `T` (column-major), with `inv_sum[i + j d] = 1 / (t_ii + t_jj)`.
#[inline(always)]
fn triangular_sylvester(d: usize, t: &[Complex64], inv_sum: &[Complex64], y: &mut [Complex64]) {
    assert!(t.len() == d * d && inv_sum.len() == d * d && y.len() == d * d);
    for j in 0..d {
        let (done, rest) = y.split_at_mut(j * d);
        let yj = &mut rest[..d];
        let tj = &t[j * d..(j + 1) * d];
        // r̃_j − Σ_{k<j} t_kj y_k
        for (yk, &tkj) in done.chunks_exact(d).zip(&tj[..j]) {
            for (o, &v) in yj.iter_mut().zip(yk) {
                *o -= tkj * v;
            }
        }
        // (T + t_jj I) y_j = rhs by column-oriented back substitution.
        let inv_j = &inv_sum[j * d..(j + 1) * d];
        for i in (0..d).rev() {
            let yi = yj[i] * inv_j[i];
            yj[i] = yi;
            let ti = &t[i * d..i * d + i];
            for (o, &tli) in yj[..i].iter_mut().zip(ti) {
                *o -= tli * yi;
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Fallback complex Schur decomposition
// ---------------------------------------------------------------------------------------------

/// `|re z| + |im z|`, the cheap modulus used in LAPACK's convergence tests.
#[inline]
fn cabs1(z: Complex64) -> f64 {
    z.re.abs() + z.im.abs()
}

/// A complex Givens rotation `G = [[c, s], [-s̄, c]]` (`c` real) with `G (a, b)ᵀ = (r, 0)ᵀ`.
#[inline]
fn givens(a: Complex64, b: Complex64) -> (f64, Complex64) {
    let (na, nb) = (a.norm(), b.norm());
    if nb == 0.0 {
        return (1.0, ZERO);
    }
    if na == 0.0 {
        return (0.0, b.conj() / nb);
    }
    let r = na.hypot(nb);
    (na / r, (a / na) * b.conj() / r)
}

/// Complex Schur decomposition `C = Z T Zᴴ` by Householder reduction to Hessenberg form
/// (nalgebra) followed by single-shift QR iterations with Wilkinson shifts, the deflation test
/// of Ahues & Tisseur and LAPACK's exceptional shifts (modelled on `ZLAHQR`). This is the
/// fallback for matrices on which nalgebra's double-shift QR, which has no exceptional shifts,
/// stagnates (clustered or defective eigenvalues at `d ≳ 40`). Returns `None` if an eigenvalue
/// needs more than `30 · max(10, d)` iterations.
fn schur_fallback(c: &CMat) -> Option<(CMat, CMat)> {
    let n = c.nrows();
    if n <= 1 {
        return Some((CMat::identity(n, n), c.clone()));
    }
    let (mut z, mut h) = nalgebra::linalg::Hessenberg::new(c.clone()).unpack();
    for j in 0..n {
        for i in j + 2..n {
            h[(i, j)] = ZERO;
        }
    }
    const DAT1: f64 = 0.75;
    const KEXSH: usize = 10;
    let ulp = f64::EPSILON;
    let smlnum = f64::MIN_POSITIVE * (n as f64 / ulp);
    let itmax = 30 * n.max(10);

    // `i` is the bottom of the active block; rows/columns below it have converged.
    let mut i = n - 1;
    let mut kdefl = 0usize;
    loop {
        let mut l = 0usize;
        let mut converged = false;
        for _ in 0..=itmax {
            // Look for a negligible subdiagonal entry h[k, k-1], l < k <= i.
            let mut k = i;
            while k > l {
                let sub = cabs1(h[(k, k - 1)]);
                if sub <= smlnum {
                    break;
                }
                let mut tst = cabs1(h[(k - 1, k - 1)]) + cabs1(h[(k, k)]);
                if tst == 0.0 {
                    if k >= l + 2 {
                        tst += cabs1(h[(k - 1, k - 2)]);
                    }
                    if k < i {
                        tst += cabs1(h[(k + 1, k)]);
                    }
                }
                if sub <= ulp * tst {
                    let up = cabs1(h[(k - 1, k)]);
                    let ab = sub.max(up);
                    let ba = sub.min(up);
                    let diff = cabs1(h[(k - 1, k - 1)] - h[(k, k)]);
                    let hkk = cabs1(h[(k, k)]);
                    let aa = hkk.max(diff);
                    let bb = hkk.min(diff);
                    let s = aa + ab;
                    if ba * (ab / s) <= smlnum.max(ulp * (bb * (aa / s))) {
                        break;
                    }
                }
                k -= 1;
            }
            l = k;
            if l > 0 {
                h[(l, l - 1)] = ZERO;
            }
            if l >= i {
                converged = true;
                break;
            }
            kdefl += 1;

            // Shift: exceptional (as ZLAHQR) every KEXSH iterations without deflation,
            // alternating between the bottom and the top of the block; Wilkinson otherwise.
            let shift = match kdefl % (2 * KEXSH) {
                0 => h[(i, i)] + DAT1 * cabs1(h[(i, i - 1)]),
                KEXSH => h[(l, l)] + DAT1 * cabs1(h[(l + 1, l)]),
                _ => {
                    // Wilkinson shift: the eigenvalue of the trailing 2×2 block closer to h[i, i].
                    let mut t = h[(i, i)];
                    let u = h[(i - 1, i)].sqrt() * h[(i, i - 1)].sqrt();
                    let su = cabs1(u);
                    if su != 0.0 {
                        let x = 0.5 * (h[(i - 1, i - 1)] - t);
                        let sx = cabs1(x);
                        let s = su.max(sx);
                        let (xs, us) = (x / s, u / s);
                        let mut y = s * (xs * xs + us * us).sqrt();
                        if sx > 0.0 {
                            let xn = x / sx;
                            if xn.re * y.re + xn.im * y.im < 0.0 {
                                y = -y;
                            }
                        }
                        t -= u * (u / (x + y));
                    }
                    t
                }
            };

            // One implicit single-shift QR sweep on the active block l..=i, chasing the bulge
            // with Givens rotations; rows and columns outside the block are updated too, so
            // that the final `h` is the full triangular factor.
            for k in l..i {
                let (a, b) = if k == l {
                    (h[(l, l)] - shift, h[(l + 1, l)])
                } else {
                    (h[(k, k - 1)], h[(k + 1, k - 1)])
                };
                let (cs, sn) = givens(a, b);
                let first_col = if k == l { k } else { k - 1 };
                for j in first_col..n {
                    let (p, q) = (h[(k, j)], h[(k + 1, j)]);
                    h[(k, j)] = p * cs + sn * q;
                    h[(k + 1, j)] = q * cs - sn.conj() * p;
                }
                if k > l {
                    h[(k + 1, k - 1)] = ZERO;
                }
                let last_row = (k + 2).min(i);
                for r in 0..=last_row {
                    let (p, q) = (h[(r, k)], h[(r, k + 1)]);
                    h[(r, k)] = p * cs + q * sn.conj();
                    h[(r, k + 1)] = q * cs - p * sn;
                }
                for r in 0..n {
                    let (p, q) = (z[(r, k)], z[(r, k + 1)]);
                    z[(r, k)] = p * cs + q * sn.conj();
                    z[(r, k + 1)] = q * cs - p * sn;
                }
            }
        }
        if !converged {
            return None;
        }
        kdefl = 0;
        if l == 0 {
            break;
        }
        i = l - 1;
        if i == 0 {
            break;
        }
    }
    for j in 0..n {
        for i in j + 1..n {
            h[(i, j)] = ZERO;
        }
    }
    Some((z, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex64 {
        Complex64::new(re, im)
    }

    #[test]
    fn fmt_real_is_short_and_exact_for_simple_values() {
        assert_eq!(fmt_real(1.0), "1");
        assert_eq!(fmt_real(-1.0), "-1");
        assert_eq!(fmt_real(0.0), "0");
        assert_eq!(fmt_real(-0.0), "0");
        assert_eq!(fmt_real(-0.999), "-0.999");
        assert_eq!(fmt_real(2.5), "2.5");
        assert_eq!(fmt_real(123456.0), "123456");
        assert_eq!(fmt_real(1.5e-7), "1.5e-7");
        assert_eq!(fmt_real(1e8), "1e8");
    }

    #[test]
    fn fmt_complex_signs() {
        assert_eq!(fmt_complex(c(1.0, 0.0)), "1+0i");
        assert_eq!(fmt_complex(c(-1.0, 0.0)), "-1+0i");
        assert_eq!(fmt_complex(c(0.5, -2.0)), "0.5-2i");
        assert_eq!(fmt_complex(c(0.0, -0.0)), "0+0i");
    }

    #[test]
    fn gemm_kernel_matches_nalgebra() {
        let a = CMat::from_fn(3, 3, |i, j| c(i as f64 + 0.5, j as f64 - 1.0));
        let b = CMat::from_fn(3, 3, |i, j| c((i * j) as f64, 1.0 + i as f64));
        let mut out = CMat::zeros(3, 3);
        gemm_sq::<false, false>(3, a.as_slice(), b.as_slice(), out.as_mut_slice());
        // Small integers and halves: every product and sum is exact, so equality is exact.
        assert_eq!(out, &a * &b);
        gemm_sq::<true, true>(3, a.as_slice(), b.as_slice(), out.as_mut_slice());
        assert_eq!(out, CMat::zeros(3, 3));
    }

    #[test]
    fn triangular_stage_solves_upper_triangular_system() {
        // T upper triangular with distinct diagonal; Y known, R = TY + YT computed exactly
        // (small integers), so the solve must reproduce Y to a few ulps.
        let t = cmat_from_rows(&[
            [(1.0, 0.0), (2.0, 1.0), (0.0, -1.0)],
            [(0.0, 0.0), (2.0, 1.0), (3.0, 0.0)],
            [(0.0, 0.0), (0.0, 0.0), (-4.0, 0.0)],
        ]);
        let y = CMat::from_fn(3, 3, |i, j| c((i + 2 * j) as f64, i as f64 - j as f64));
        let mut r = &t * &y + &y * &t;
        let inv = CMat::from_fn(3, 3, |i, j| c(1.0, 0.0) / (t[(i, i)] + t[(j, j)]));
        triangular_sylvester(3, t.as_slice(), inv.as_slice(), r.as_mut_slice());
        // Errors ≈ a few ulps of entries of size ≤ 10 amplified by 1/min|t_ii+t_jj| = 1/2.
        assert!((&r - &y).norm() < 1e-13, "{}", (&r - &y).norm());
    }

    #[test]
    fn degenerate_message_i_equals_j_says_singular() {
        let e = LinalgError::Degenerate {
            i: 2,
            j: 2,
            ci: c(0.0, 0.0),
            cj: c(0.0, 0.0),
            tol: 1.1e-13,
        };
        let m = e.to_string();
        assert!(m.contains("c_2 = 0+0i"), "{m}");
        assert!(m.contains("C is singular"), "{m}");
        assert!(m.contains("(nondeg)"), "{m}");
    }

    fn lcg_matrix(d: usize, seed: u64) -> CMat {
        // Small deterministic generator (no dev-dependency needed in unit tests).
        let mut state = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        CMat::from_fn(d, d, |_, _| c(next(), next()))
    }

    /// Checks a Schur pair: `T` exactly upper triangular, `Z` unitary and `C = Z T Zᴴ`, both to
    /// `16 d ε` (relative to ‖C‖_F for the factorisation). Givens-based QR accumulates
    /// `O(d)` rotations per column with error `≈ ε` each; the observed values are ≲ 4 d ε.
    fn assert_schur_pair(name: &str, cm: &CMat, z: &CMat, t: &CMat) {
        let d = cm.nrows();
        for j in 0..d {
            for i in j + 1..d {
                assert_eq!(t[(i, j)], ZERO, "{name}: T not triangular at ({i}, {j})");
            }
        }
        let tol = 16.0 * d as f64 * f64::EPSILON;
        let uni = frobenius(&(z.adjoint() * z - CMat::identity(d, d)));
        assert!(uni <= tol, "{name} d = {d}: ‖ZᴴZ − I‖ = {uni:e}");
        let back = frobenius(&(cm - z * t * z.adjoint()));
        assert!(
            back <= tol * frobenius(cm).max(1.0),
            "{name} d = {d}: back {back:e}"
        );
    }

    #[test]
    fn fallback_schur_on_assorted_matrices() {
        let one = c(1.0, 0.0);
        for d in 1..=20 {
            let a = lcg_matrix(d, d as u64);
            let cases = [
                ("random", a.clone()),
                ("hermitian", &a + a.adjoint()),
                // The cyclic shift (eigenvalues: the d-th roots of unity, all of modulus 1) is
                // the classic stagnation case of unshifted/standard-shift QR.
                (
                    "cyclic",
                    CMat::from_fn(d, d, |i, j| if (i + 1) % d == j { one } else { ZERO }),
                ),
                (
                    "lower shift",
                    CMat::from_fn(d, d, |i, j| if i == j + 1 { one } else { ZERO }),
                ),
                (
                    "jordan",
                    CMat::from_fn(d, d, |i, j| if i == j || i + 1 == j { one } else { ZERO }),
                ),
                ("zero", CMat::zeros(d, d)),
            ];
            for (name, cm) in cases {
                let (z, t) = schur_fallback(&cm).unwrap_or_else(|| panic!("{name} d = {d}"));
                assert_schur_pair(name, &cm, &z, &t);
            }
        }
    }

    #[test]
    fn fallback_schur_on_clustered_spectrum_where_nalgebra_stalls() {
        // C = G diag(1, -1 + 1e-7, 1, …) G⁻¹ at d = 64 (two 32-fold eigenvalues, G random):
        // nalgebra's double-shift QR does not converge for this seed (and most others).
        let d = 64;
        let g = lcg_matrix(d, 101);
        let dg = CMat::from_fn(d, d, |i, j| match (i == j, i % 2) {
            (true, 0) => c(1.0, 0.0),
            (true, _) => c(-1.0 + 1e-7, 0.0),
            _ => ZERO,
        });
        let cm = &g * dg * g.clone().try_inverse().unwrap();
        let (z, t) = schur_fallback(&cm).expect("fallback must converge");
        assert_schur_pair("clustered", &cm, &z, &t);
        let solver = SylvesterSolver::new(&cm).unwrap();
        let r = lcg_matrix(d, 7);
        // Same bound as RESIDUAL_TOL in tests/linalg.rs.
        assert!(sylvester_residual(&cm, &solver.solve(&r), &r) <= 1e-13);
        // Holds with nalgebra 0.35; if a later nalgebra converges here, drop this line.
        assert!(solver.used_fallback_schur());
    }

    #[test]
    fn validate_schur_rejects_broken_pairs() {
        let cm = lcg_matrix(4, 3);
        let n = frobenius(&cm);
        // Not triangular.
        assert!(validate_schur(&cm, n, (CMat::identity(4, 4), cm.clone())).is_none());
        // Triangular but not a factorisation of C.
        let mut t = cm.clone();
        t.fill_lower_triangle(ZERO, 1);
        assert!(validate_schur(&cm, n, (CMat::identity(4, 4), t)).is_none());
        // Non-finite.
        let (z, mut t) = schur_fallback(&cm).unwrap();
        assert!(validate_schur(&cm, n, (z.clone(), t.clone())).is_some());
        t[(0, 3)] = c(f64::NAN, 0.0);
        assert!(validate_schur(&cm, n, (z, t)).is_none());
    }

    #[test]
    fn givens_annihilates_second_component() {
        for (a, b) in [
            (c(3.0, 4.0), c(-1.0, 2.0)),
            (ZERO, c(0.0, -2.0)),
            (c(1.0, 1.0), ZERO),
        ] {
            let (cs, sn) = givens(a, b);
            assert!((cs * cs + sn.norm_sqr() - 1.0).abs() <= 4.0 * f64::EPSILON);
            let second = b * cs - sn.conj() * a;
            assert!(second.norm() <= 4.0 * f64::EPSILON * (a.norm() + b.norm()));
        }
    }
}

//! Magnus integrators of order 4 and 6 for linear systems `Ψ' = A(x) Ψ` with a complex
//! `n × n` matrix `A(x)`.
//!
//! One step of length `h` replaces `Ψ(x)` by `exp(Ω) Ψ(x)`, where the exponent `Ω` is a
//! truncated Magnus expansion built from `A` sampled at Gauss–Legendre nodes. `Ω` is a
//! combination of the samples and their commutators, so it stays in any Lie algebra that
//! contains all `A(x)`: the propagator stays in the corresponding group (unitary for
//! anti-Hermitian `A`, symplectic for Hamiltonian `A`) up to rounding.
//!
//! References: S. Blanes, F. Casas, J. Ros, *Improved high order integrators based on the
//! Magnus expansion*, BIT 40 (2000) 434–450, and S. Blanes, F. Casas, J. A. Oteo, J. Ros,
//! *The Magnus expansion and some of its applications*, Phys. Rep. 470 (2009) 151–238,
//! Section 5 (the 4th-order two-node and the 6th-order three-node schemes used here).
//! The matrix exponential is [`expm`] (scaling and squaring with Padé approximants,
//! N. J. Higham, SIAM J. Matrix Anal. Appl. 26 (2005) 1179–1193).

use nalgebra::{ComplexField, DMatrix};
use num_complex::Complex64;

use super::OdeError;

/// Order of a Magnus integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MagnusOrder {
    /// Order 4, two Gauss–Legendre nodes.
    Four,
    /// Order 6, three Gauss–Legendre nodes (Blanes–Casas–Ros).
    Six,
}

/// Two-point Gauss–Legendre nodes on `[0, 1]`: `1/2 ∓ √3/6`.
const GAUSS2: [f64; 2] = [0.211_324_865_405_187_1, 0.788_675_134_594_812_9];
/// Three-point Gauss–Legendre nodes on `[0, 1]`: `1/2 − √15/10, 1/2, 1/2 + √15/10`.
const GAUSS3: [f64; 3] = [0.112_701_665_379_258_3, 0.5, 0.887_298_334_620_741_7];

impl MagnusOrder {
    /// Nodes in `[0, 1]` at which `A` is sampled: the 2-point (order 4) or 3-point
    /// (order 6) Gauss–Legendre nodes, in increasing order.
    pub fn gauss_nodes(&self) -> &'static [f64] {
        match self {
            MagnusOrder::Four => &GAUSS2,
            MagnusOrder::Six => &GAUSS3,
        }
    }

    /// The order of accuracy (4 or 6).
    pub fn order(&self) -> usize {
        match self {
            MagnusOrder::Four => 4,
            MagnusOrder::Six => 6,
        }
    }
}

fn commutator(a: &DMatrix<Complex64>, b: &DMatrix<Complex64>) -> DMatrix<Complex64> {
    a * b - b * a
}

fn nan_matrix(n: usize) -> DMatrix<Complex64> {
    DMatrix::from_element(n, n, Complex64::new(f64::NAN, f64::NAN))
}

fn c(re: f64) -> Complex64 {
    Complex64::new(re, 0.0)
}

/// Exponent `Ω` of one step of length `h` from `A` sampled at the Gauss nodes
/// (`samples[i] = A(x + c_i h)`, `c_i` = [`MagnusOrder::gauss_nodes`]).
///
/// - Order 4: `Ω = h/2 (A₁ + A₂) + √3/12 h² [A₂, A₁]`.
/// - Order 6 (Blanes, Casas & Ros 2000; Phys. Rep. 470 (2009), Section 5.3):
///   `α₁ = h A₂`, `α₂ = √15 h/3 (A₃ − A₁)`, `α₃ = 10 h/3 (A₃ − 2A₂ + A₁)`,
///   `C₁ = [α₁, α₂]`, `C₂ = −1/60 [α₁, 2α₃ + C₁]`,
///   `Ω = α₁ + α₃/12 + 1/240 [−20α₁ − α₃ + C₁, α₂ + C₂]`.
///
/// Bad input (wrong number of samples, non-square or differently sized samples) gives a
/// NaN-filled matrix; [`try_magnus_exponent`] reports it instead.
pub fn magnus_exponent(
    order: MagnusOrder,
    h: f64,
    samples: &[DMatrix<Complex64>],
) -> DMatrix<Complex64> {
    match try_magnus_exponent(order, h, samples) {
        Ok(m) => m,
        Err(_) => nan_matrix(samples.first().map_or(0, |s| s.nrows())),
    }
}

/// [`magnus_exponent`] with the input checked: [`OdeError::InvalidOption`] for a wrong
/// number of samples or samples that are not square matrices of one size.
pub fn try_magnus_exponent(
    order: MagnusOrder,
    h: f64,
    samples: &[DMatrix<Complex64>],
) -> Result<DMatrix<Complex64>, OdeError> {
    let m = order.gauss_nodes().len();
    if samples.len() != m {
        return Err(OdeError::InvalidOption(format!(
            "a Magnus step of order {} needs {m} samples of A, got {}",
            order.order(),
            samples.len()
        )));
    }
    let n = samples[0].nrows();
    if samples.iter().any(|s| s.nrows() != n || s.ncols() != n) {
        return Err(OdeError::InvalidOption(
            "the samples of A must be square matrices of one size".to_string(),
        ));
    }
    Ok(match order {
        MagnusOrder::Four => {
            let (a1, a2) = (&samples[0], &samples[1]);
            (a1 + a2) * c(0.5 * h) + commutator(a2, a1) * c(3f64.sqrt() / 12.0 * h * h)
        }
        MagnusOrder::Six => {
            let (a1, a2, a3) = (&samples[0], &samples[1], &samples[2]);
            let alpha1 = a2 * c(h);
            let alpha2 = (a3 - a1) * c(15f64.sqrt() * h / 3.0);
            let alpha3 = (a3 - a2 * c(2.0) + a1) * c(10.0 * h / 3.0);
            let c1 = commutator(&alpha1, &alpha2);
            let c2 = commutator(&alpha1, &(&alpha3 * c(2.0) + &c1)) * c(-1.0 / 60.0);
            let left = &alpha1 * c(-20.0) - &alpha3 + &c1;
            let right = &alpha2 + &c2;
            &alpha1 + &alpha3 * c(1.0 / 12.0) + commutator(&left, &right) * c(1.0 / 240.0)
        }
    })
}

/// Fundamental matrix `Ψ(x1)` of `Ψ' = A(x) Ψ` with `Ψ(x0) = I`, over `n_steps` equal steps
/// (forwards or backwards) of the Magnus integrator of the given order; `A` is given as a
/// closure.
///
/// Bad input (`n_steps == 0`, non-finite ends, `A` not square or changing size, or with a
/// non-finite entry) gives a NaN-filled matrix; [`try_propagate`] reports it instead.
pub fn propagate(
    order: MagnusOrder,
    a: impl FnMut(f64) -> DMatrix<Complex64>,
    x0: f64,
    x1: f64,
    n_steps: usize,
) -> DMatrix<Complex64> {
    let mut dim = 0;
    match propagate_inner(order, a, x0, x1, n_steps, &mut dim) {
        Ok(m) => m,
        Err(_) => nan_matrix(dim),
    }
}

/// [`propagate`] with the input checked: [`OdeError::InvalidOption`] for bad arguments or
/// a malformed `A`, [`OdeError::NonFinite`] when `A(x)` has a non-finite entry or the
/// propagator becomes non-finite (with the start `x` of that step).
pub fn try_propagate(
    order: MagnusOrder,
    a: impl FnMut(f64) -> DMatrix<Complex64>,
    x0: f64,
    x1: f64,
    n_steps: usize,
) -> Result<DMatrix<Complex64>, OdeError> {
    let mut dim = 0;
    propagate_inner(order, a, x0, x1, n_steps, &mut dim)
}

fn propagate_inner(
    order: MagnusOrder,
    mut a: impl FnMut(f64) -> DMatrix<Complex64>,
    x0: f64,
    x1: f64,
    n_steps: usize,
    dim: &mut usize,
) -> Result<DMatrix<Complex64>, OdeError> {
    if n_steps == 0 {
        return Err(OdeError::InvalidOption(
            "n_steps must be positive".to_string(),
        ));
    }
    if !x0.is_finite() || !x1.is_finite() {
        return Err(OdeError::InvalidOption(format!(
            "the interval [{x0}, {x1}] must have finite ends"
        )));
    }
    let nodes = order.gauss_nodes();
    let mut samples: Vec<DMatrix<Complex64>> = Vec::with_capacity(nodes.len());
    let mut psi: Option<DMatrix<Complex64>> = None;
    let mut x = x0;
    for i in 0..n_steps {
        let x_new = if i + 1 == n_steps {
            x1
        } else {
            x0 + (x1 - x0) * ((i + 1) as f64 / n_steps as f64)
        };
        let h = x_new - x;
        samples.clear();
        for &cn in nodes {
            let xs = x + cn * h;
            let m = a(xs);
            if m.nrows() != m.ncols() || (*dim != 0 && m.nrows() != *dim) {
                return Err(OdeError::InvalidOption(format!(
                    "A({xs}) is {}×{}, expected a square matrix of size {}",
                    m.nrows(),
                    m.ncols(),
                    if *dim == 0 { m.nrows() } else { *dim }
                )));
            }
            if m.nrows() == 0 {
                return Err(OdeError::InvalidOption("A is an empty matrix".to_string()));
            }
            *dim = m.nrows();
            if m.iter().any(|z| !z.re.is_finite() || !z.im.is_finite()) {
                return Err(OdeError::NonFinite { x: xs });
            }
            samples.push(m);
        }
        let omega = try_magnus_exponent(order, h, &samples)?;
        let step = expm(&omega);
        let next = match psi.take() {
            Some(p) => step * p,
            None => step,
        };
        if next.iter().any(|z| !z.re.is_finite() || !z.im.is_finite()) {
            return Err(OdeError::NonFinite { x });
        }
        psi = Some(next);
        x = x_new;
    }
    Ok(psi.unwrap_or_else(|| DMatrix::identity(*dim, *dim)))
}

/// Matrix exponential by scaling and squaring with diagonal Padé approximants of degree
/// 3, 5, 7, 9 or 13 (Higham 2005, Algorithm 2.3, with the 1-norm bounds `θ_m` of his
/// Table 2.3). Measured against a scaled Taylor series: relative differences of a few
/// 1e-15 for `‖A‖₁` up to ~20 (test `expm_accuracy`).
///
/// Never panics: a matrix with a non-finite entry, a non-square matrix or a singular Padé
/// denominator gives a NaN-filled result.
pub fn expm(a: &DMatrix<Complex64>) -> DMatrix<Complex64> {
    expm_generic(a)
}

/// [`expm`] for real matrices (the same algorithm in real arithmetic, about four times
/// cheaper): used for the monodromy of real potentials at real λ.
pub fn expm_real(a: &DMatrix<f64>) -> DMatrix<f64> {
    expm_generic(a)
}

/// [`expm_real`] for fixed-size matrices (no heap allocation): the hot loop of the
/// monodromy of 2×2 and 3×3 potentials (N = 4, 6).
pub fn expm_fixed<const N: usize>(
    a: &nalgebra::SMatrix<f64, N, N>,
) -> nalgebra::SMatrix<f64, N, N> {
    type M<const N: usize> = nalgebra::SMatrix<f64, N, N>;
    let nan = || M::<N>::from_element(f64::NAN);
    if a.iter().any(|z| !z.is_finite()) {
        return nan();
    }
    #[allow(clippy::excessive_precision)]
    const THETA: [(usize, f64); 4] = [
        (3, 1.495_585_217_958_292e-2),
        (5, 2.539_398_330_063_230e-1),
        (7, 9.504_178_996_162_932e-1),
        (9, 2.097_847_961_257_068e0),
    ];
    const THETA13: f64 = 5.371_920_351_148_152e0;
    let norm = a
        .column_iter()
        .map(|c| c.iter().map(|z| z.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let pade = |a: &M<N>, m: usize| -> Option<M<N>> {
        let mut coef = [1.0_f64; 14];
        for j in 0..m {
            coef[j + 1] = coef[j] * (m - j) as f64 / ((j + 1) * (2 * m - j)) as f64;
        }
        let a2 = a * a;
        let mut pw = M::<N>::identity();
        let mut u_sum = M::<N>::zeros();
        let mut v = M::<N>::zeros();
        for k in 0..=(m / 2) {
            v += pw * coef[2 * k];
            u_sum += pw * coef[2 * k + 1];
            if k < m / 2 {
                pw *= a2;
            }
        }
        let u = a * u_sum;
        let r = solve_fixed(v - u, v + u)?;
        r.iter().all(|z| z.is_finite()).then_some(r)
    };
    for &(m, theta) in &THETA {
        if norm <= theta {
            return pade(a, m).unwrap_or_else(nan);
        }
    }
    let s = (norm / THETA13).log2().ceil().max(0.0) as i32;
    let Some(mut r) = pade(&(a * 2f64.powi(-s)), 13) else {
        return nan();
    };
    for _ in 0..s {
        r = r * r;
    }
    r
}

/// Solve Q X = P by Gaussian elimination with partial pivoting (fixed size); None if Q is
/// singular.
fn solve_fixed<const N: usize>(
    mut q: nalgebra::SMatrix<f64, N, N>,
    mut p: nalgebra::SMatrix<f64, N, N>,
) -> Option<nalgebra::SMatrix<f64, N, N>> {
    for k in 0..N {
        let mut piv = k;
        for i in k + 1..N {
            if q[(i, k)].abs() > q[(piv, k)].abs() {
                piv = i;
            }
        }
        if q[(piv, k)] == 0.0 {
            return None;
        }
        if piv != k {
            q.swap_rows(k, piv);
            p.swap_rows(k, piv);
        }
        let d = q[(k, k)];
        for i in k + 1..N {
            let f = q[(i, k)] / d;
            if f != 0.0 {
                for j in k..N {
                    q[(i, j)] -= f * q[(k, j)];
                }
                for j in 0..N {
                    p[(i, j)] -= f * p[(k, j)];
                }
            }
        }
    }
    for k in (0..N).rev() {
        for j in 0..N {
            let mut acc = p[(k, j)];
            for i in k + 1..N {
                acc -= q[(k, i)] * p[(i, j)];
            }
            p[(k, j)] = acc / q[(k, k)];
        }
    }
    Some(p)
}

fn nan_generic<T: ComplexField<RealField = f64> + Copy>(n: usize) -> DMatrix<T> {
    DMatrix::from_element(n, n, T::from_real(f64::NAN))
}

fn expm_generic<T: ComplexField<RealField = f64> + Copy>(a: &DMatrix<T>) -> DMatrix<T> {
    let n = a.nrows();
    if a.ncols() != n {
        return nan_generic(n.max(a.ncols()));
    }
    if n == 0 {
        return DMatrix::zeros(0, 0);
    }
    if a.iter().any(|z| !z.is_finite()) {
        return nan_generic(n);
    }
    // θ_m: the largest ‖A‖₁ for which the backward error of r_m is below 2^-53.
    #[allow(clippy::excessive_precision)]
    const THETA: [(usize, f64); 4] = [
        (3, 1.495_585_217_958_292e-2),
        (5, 2.539_398_330_063_230e-1),
        (7, 9.504_178_996_162_932e-1),
        (9, 2.097_847_961_257_068e0),
    ];
    const THETA13: f64 = 5.371_920_351_148_152e0;
    let norm = one_norm(a);
    for &(m, theta) in &THETA {
        if norm <= theta {
            return pade(a, m).unwrap_or_else(|| nan_generic(n));
        }
    }
    let s = (norm / THETA13).log2().ceil().max(0.0) as i32;
    let scaled = a * T::from_real(2f64.powi(-s));
    let Some(mut r) = pade(&scaled, 13) else {
        return nan_generic(n);
    };
    for _ in 0..s {
        r = &r * &r;
    }
    r
}

/// Maximal column sum of absolute values.
fn one_norm<T: ComplexField<RealField = f64> + Copy>(a: &DMatrix<T>) -> f64 {
    a.column_iter()
        .map(|col| col.iter().map(|z| z.modulus()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Diagonal Padé approximant `r_m(A) = q_m(A)⁻¹ p_m(A)` of `exp` (m odd), with
/// `p_m(x) = Σ_j c_j x^j`, `c_j = (2m − j)! m! / ((2m)! j! (m − j)!)`, `q_m(x) = p_m(−x)`.
fn pade<T: ComplexField<RealField = f64> + Copy>(a: &DMatrix<T>, m: usize) -> Option<DMatrix<T>> {
    let n = a.nrows();
    let mut coef = vec![1.0_f64; m + 1];
    for j in 0..m {
        coef[j + 1] = coef[j] * (m - j) as f64 / ((j + 1) * (2 * m - j)) as f64;
    }
    // Even powers A^0, A^2, ..., A^(m-1).
    let a2 = a * a;
    let mut pw = DMatrix::<T>::identity(n, n);
    let mut u_sum = DMatrix::<T>::zeros(n, n);
    let mut v = DMatrix::<T>::zeros(n, n);
    for k in 0..=(m / 2) {
        v += &pw * T::from_real(coef[2 * k]);
        u_sum += &pw * T::from_real(coef[2 * k + 1]);
        if k < m / 2 {
            pw = &pw * &a2;
        }
    }
    let u = a * u_sum;
    let p = &v + &u;
    let q = v - u;
    let r = q.lu().solve(&p)?;
    if r.iter().any(|z| !z.is_finite()) {
        return None;
    }
    Some(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn max_abs(m: &DMatrix<Complex64>) -> f64 {
        m.iter().map(|z| z.norm()).fold(0.0, f64::max)
    }

    /// Nodes are the Gauss–Legendre nodes: they integrate x^k exactly for k < 2m.
    #[test]
    fn gauss_nodes_are_gauss_legendre() {
        let w2 = [0.5, 0.5];
        let w3 = [5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0];
        for k in 0..4 {
            let q: f64 = GAUSS2.iter().zip(w2).map(|(x, w)| w * x.powi(k)).sum();
            assert!((q - 1.0 / (k + 1) as f64).abs() < 1e-15);
        }
        for k in 0..6 {
            let q: f64 = GAUSS3.iter().zip(w3).map(|(x, w)| w * x.powi(k)).sum();
            assert!((q - 1.0 / (k + 1) as f64).abs() < 1e-15);
        }
    }

    /// exp of a rotation generator t J is the rotation by t, for small t (Padé 3..9 paths)
    /// and large t (scaling and squaring, 2^s squarings amplify rounding by ~t: bound
    /// 1e-15 t + 1e-15).
    #[test]
    fn expm_rotation() {
        for &t in &[1e-3, 0.1, 0.5, 1.5, 3.0, 30.0, 300.0] {
            let a = DMatrix::from_row_slice(2, 2, &[c(0.0), c(t), c(-t), c(0.0)]);
            let e = expm(&a);
            let exact =
                DMatrix::from_row_slice(2, 2, &[c(t.cos()), c(t.sin()), c(-t.sin()), c(t.cos())]);
            let err = max_abs(&(e - exact));
            assert!(err < 1e-15 * t + 2e-15, "t = {t}: {err}");
        }
    }

    /// exp(i t σ_z) is diagonal with phases; a nilpotent matrix has a finite series.
    #[test]
    fn expm_diagonal_and_nilpotent() {
        let t = 2.7;
        let a = DMatrix::from_row_slice(
            2,
            2,
            &[
                Complex64::new(0.0, t),
                c(0.0),
                c(0.0),
                Complex64::new(0.0, -t),
            ],
        );
        let e = expm(&a);
        assert!((e[(0, 0)] - Complex64::new(0.0, t).exp()).norm() < 1e-15);
        assert!((e[(1, 1)] - Complex64::new(0.0, -t).exp()).norm() < 1e-15);
        let b = 3.0;
        let nil = DMatrix::from_row_slice(
            3,
            3,
            &[
                c(0.0),
                c(b),
                c(0.0),
                c(0.0),
                c(0.0),
                c(b),
                c(0.0),
                c(0.0),
                c(0.0),
            ],
        );
        let e = expm(&nil);
        // I + N + N²/2: entries 1, b, b²/2.
        assert!((e[(0, 1)] - c(b)).norm() < 1e-14);
        assert!((e[(0, 2)] - c(b * b / 2.0)).norm() < 1e-14);
        assert!((e[(0, 0)] - c(1.0)).norm() < 1e-15);
        assert!(e[(2, 0)].norm() < 1e-15);
    }

    /// Bad matrices give NaN, never a panic.
    #[test]
    fn expm_bad_input() {
        let a = DMatrix::from_element(2, 2, Complex64::new(f64::INFINITY, 0.0));
        assert!(expm(&a).iter().all(|z| z.re.is_nan()));
        let r = DMatrix::<Complex64>::zeros(2, 3);
        assert!(expm(&r).iter().all(|z| z.re.is_nan()));
        assert_eq!(expm(&DMatrix::zeros(0, 0)).nrows(), 0);
    }
}

//! The Novikov equations (Nov) of the closed chain (perN): along a solution of the period-N
//! chain (fbx) with `F_{n+N} = CF_nC⁻¹`, `B_{n+N} = CB_nC⁻¹ + 2αI`, the operator
//! `A = C⁻¹A_{N}⋯A_1` (`A_n = D + F_n` of (ALLA)) and `L_1 = −D² + U_1`, `U_n = F_n² − F_n' +
//! B_n` (DLA), satisfy `[A, L_1] = 2αA`; for α = 0 this is (Nov), `[A, L_1] = 0`, a stationary
//! flow of the extended hierarchy.
//!
//! The commutator is computed exactly as a differential operator: the chain's solution is
//! expanded in its Taylor series at the point (the coefficients by the recursion that (fbx)
//! gives, each an exact linear solve), the operators are composed with the Leibniz rule on
//! the series, and the coefficients of `AL_1 − L_1A − 2αA` at the point are returned.
//! Equivalently, their action on every test function there.

use super::KdvError;
use crate::chain::PeriodicChain;
use crate::linalg::CMat;
use num_complex::Complex64;

/// A truncated Taylor series of a matrix function at a point: `Σ_j c_j s^j`.
type Series = Vec<CMat>;

/// A differential operator `Σ_k a_k(x) D^k` with Taylor-series coefficients.
type Operator = Vec<Series>;

fn zero_series(d: usize, len: usize) -> Series {
    vec![CMat::zeros(d, d); len]
}

fn series_mul(a: &Series, b: &Series) -> Series {
    let len = a.len().min(b.len());
    let d = a[0].nrows();
    let mut out = zero_series(d, len);
    for (j, o) in out.iter_mut().enumerate() {
        for i in 0..=j {
            *o += &a[i] * &b[j - i];
        }
    }
    out
}

/// The derivative (one order shorter).
fn series_derivative(a: &Series) -> Series {
    (1..a.len())
        .map(|j| &a[j] * Complex64::new(j as f64, 0.0))
        .collect()
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// `P ∘ Q` by `D^k q = Σ_i C(k, i) q^{(i)} D^{k−i}`.
fn compose(p: &Operator, q: &Operator) -> Operator {
    let d = p[0][0].nrows();
    let len = p
        .iter()
        .chain(q)
        .map(|s| s.len())
        .min()
        .unwrap_or(0)
        .saturating_sub(p.len());
    let mut out: Operator = vec![zero_series(d, len); p.len() + q.len() - 1];
    for (k, pk) in p.iter().enumerate() {
        for (m, qm) in q.iter().enumerate() {
            let mut dq = qm.clone();
            for i in 0..=k {
                let term = series_mul(pk, &dq);
                let c = Complex64::new(binomial(k, i), 0.0);
                for (o, t) in out[k + m - i].iter_mut().zip(&term) {
                    *o += t * c;
                }
                dq = series_derivative(&dq);
            }
        }
    }
    out
}

fn scale_left(m: &CMat, p: &Operator) -> Operator {
    p.iter()
        .map(|s| s.iter().map(|c| m * c).collect())
        .collect()
}

/// The Taylor coefficients `F_{n,j}`, `B_{n,j}`, j = 0..len, of the chain's solution through
/// `(fs, bs)` (the recursion of (fbx): `(j+1)F_{n,j+1}` solves the linear system of
/// [`PeriodicChain::derivative`] for the j-th coefficient of `G_n = F_n² + B_n`, with 2α only
/// at j = 0, and `(j+1)B_{n,j+1} = Σ_{a+b=j} [B_{n,a}, F_{n,b}]`).
pub fn taylor(
    chain: &PeriodicChain,
    fs: &[CMat],
    bs: &[CMat],
    len: usize,
) -> Result<(Vec<Series>, Vec<Series>), KdvError> {
    chain.check_state(fs, bs)?;
    let n = chain.period();
    if fs.len() != n || bs.len() != n {
        return Err(KdvError::Length {
            expected: n,
            got: fs.len().min(bs.len()),
        });
    }
    let mut f: Vec<Series> = fs.iter().map(|m| vec![m.clone()]).collect();
    let mut b: Vec<Series> = bs.iter().map(|m| vec![m.clone()]).collect();
    for j in 0..len.saturating_sub(1) {
        let g: Vec<CMat> = (0..n)
            .map(|k| {
                let mut s = b[k][j].clone();
                for a in 0..=j {
                    s += &f[k][a] * &f[k][j - a];
                }
                s
            })
            .collect();
        let alpha = if j == 0 {
            chain.alpha()
        } else {
            Complex64::new(0.0, 0.0)
        };
        let df = chain.solve_f(&g, alpha);
        let inv = Complex64::new(1.0 / (j + 1) as f64, 0.0);
        for k in 0..n {
            let mut db = CMat::zeros(chain.dim(), chain.dim());
            for a in 0..=j {
                db += &b[k][a] * &f[k][j - a] - &f[k][j - a] * &b[k][a];
            }
            f[k].push(&df[k] * inv);
            b[k].push(db * inv);
        }
    }
    Ok((f, b))
}

/// The commutator of (Nov) at one point of a solution.
#[derive(Debug, Clone, PartialEq)]
pub struct NovikovResidual {
    /// The coefficients of `AL_1 − L_1A − 2αA` at the point, of `D^0 … D^{N+1}`.
    pub coefficients: Vec<CMat>,
    /// The coefficients of A at the point (of `D^0 … D^N`).
    pub a: Vec<CMat>,
    /// The largest coefficient of `AL_1` and `L_1A` there (for a relative residual).
    pub scale: f64,
}

impl NovikovResidual {
    /// At the state `(fs, bs)` of the closed chain.
    pub fn new(chain: &PeriodicChain, fs: &[CMat], bs: &[CMat]) -> Result<Self, KdvError> {
        let n = chain.period();
        let d = chain.dim();
        // N + 2 derivatives at most act on a coefficient; a margin of 4 orders
        let len = n + 6;
        let (f, b) = taylor(chain, fs, bs, len)?;
        let one = {
            let mut s = zero_series(d, len);
            s[0] = CMat::identity(d, d);
            s
        };
        // L_1 = −D² + F_1² − F_1' + B_1
        let mut u = series_mul(&f[0], &f[0]);
        let df = series_derivative(&f[0]);
        u.truncate(df.len());
        for (j, uj) in u.iter_mut().enumerate() {
            *uj += &b[0][j] - &df[j];
        }
        let mut minus_one = one.clone();
        for m in minus_one.iter_mut() {
            *m = -&*m;
        }
        let l: Operator = vec![u, zero_series(d, len), minus_one];
        // A = C⁻¹ A_N ⋯ A_1
        let mut a: Operator = vec![f[0].clone(), one.clone()];
        for fk in f.iter().skip(1) {
            a = compose(&vec![fk.clone(), one.clone()], &a);
        }
        let a = scale_left(chain.c_inverse(), &a);
        let al = compose(&a, &l);
        let la = compose(&l, &a);
        let two_alpha = chain.alpha() * 2.0;
        let mut scale = 0.0f64;
        let coefficients = (0..al.len().max(la.len()))
            .map(|k| {
                let x = al.get(k).map(|s| s[0].clone()).unwrap_or(CMat::zeros(d, d));
                let y = la.get(k).map(|s| s[0].clone()).unwrap_or(CMat::zeros(d, d));
                let z = a
                    .get(k)
                    .map(|s| &s[0] * two_alpha)
                    .unwrap_or(CMat::zeros(d, d));
                scale = scale.max(x.norm()).max(y.norm());
                x - y - z
            })
            .collect();
        Ok(NovikovResidual {
            coefficients,
            a: a.iter().map(|s| s[0].clone()).collect(),
            scale,
        })
    }

    /// `max_k ‖K_k‖ / scale` (Frobenius norms).
    pub fn relative(&self) -> f64 {
        self.coefficients
            .iter()
            .map(|m| m.norm())
            .fold(0.0, f64::max)
            / self.scale.max(f64::MIN_POSITIVE)
    }

    /// The commutator applied to a test function given by its derivatives `f^{(k)}` at the
    /// point (vectors, k = 0, 1, …; missing ones count as zero).
    pub fn apply(
        &self,
        derivatives: &[nalgebra::DVector<Complex64>],
    ) -> nalgebra::DVector<Complex64> {
        let d = self.coefficients[0].nrows();
        let mut out = nalgebra::DVector::zeros(d);
        for (k, c) in self.coefficients.iter().enumerate() {
            if let Some(v) = derivatives.get(k) {
                out += c * v;
            }
        }
        out
    }
}

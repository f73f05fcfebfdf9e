//! The dressing chain (fbx) as a lattice of Darboux transformations, and its Lax pairs.
//!
//! - (DLA): `ψ_{n+1} = ψ_n' + F_nψ_n` maps solutions of `ψ'' = (U_n − λ)ψ` to solutions of
//!   `ψ'' = (U_{n+1} − λ)ψ`, with `U_n = F_n² − F_n' + B_n` (ufbn).
//! - (TLA): the difference form `ψ_n' = ψ_{n+1} − F_nψ_n`,
//!   `ψ_{n+2} = (F_{n+1} + F_n)ψ_{n+1} + (B_n − λ)ψ_n`.
//! - (FU) with (UFf) and (UFv): the zero-curvature form `F̂_n' = Û_{n+1}F̂_n − F̂_nÛ_n` of the
//!   2d×2d matrices [`u_hat_f`], [`f_hat_f`] and, in the variables (ufv) `U_n = 2V_n'`,
//!   `F_n = V_{n+1} − V_n`, [`u_hat_v`], [`f_hat_v`]; (vbx) is the chain in these variables.
//!
//! [`LatticeEigen`] integrates the closed chain (perN) of [`crate::chain::PeriodicChain`]
//! together with `V_1` (`V_1' = U_1/2`) and one solution `ψ_n` of each Schrödinger equation,
//! each integrated on its own (`ψ_n'' = (U_n − λ)ψ_n`), so that the relations above can be
//! checked between independently integrated functions.

use crate::chain::{pack_into, pack_matrix, unpack_matrix, ChainError, PeriodicChain};
use crate::lax::CVec;
use crate::linalg::{block_matrix, CMat};
use crate::ode::OdeSystem;
use num_complex::Complex64;

fn shifted(a: &CMat, lambda: Complex64) -> CMat {
    let mut m = a.clone();
    for i in 0..m.nrows() {
        m[(i, i)] -= lambda;
    }
    m
}

/// Û_n of (UFf): `[[0, I], [U_n − λ, 0]]`.
pub fn u_hat_f(u: &CMat, lambda: Complex64) -> CMat {
    let d = u.nrows();
    block_matrix(
        &CMat::zeros(d, d),
        &CMat::identity(d, d),
        &shifted(u, lambda),
        &CMat::zeros(d, d),
    )
}

/// F̂_n of (UFf): `[[F_n, I], [F_n² + B_n − λ, F_n]]`.
pub fn f_hat_f(f: &CMat, b: &CMat, lambda: Complex64) -> CMat {
    let d = f.nrows();
    block_matrix(f, &CMat::identity(d, d), &shifted(&(f * f + b), lambda), f)
}

/// The derivative of [`f_hat_f`]: `[[F_n', 0], [F_n'F_n + F_nF_n' + B_n', F_n']]`.
pub fn f_hat_f_derivative(f: &CMat, df: &CMat, db: &CMat) -> CMat {
    let d = f.nrows();
    block_matrix(df, &CMat::zeros(d, d), &(df * f + f * df + db), df)
}

/// Û_n of (UFv): `[[V_n, I], [V_n' − V_n² − λ, −V_n]]`.
pub fn u_hat_v(v: &CMat, dv: &CMat, lambda: Complex64) -> CMat {
    let d = v.nrows();
    block_matrix(
        v,
        &CMat::identity(d, d),
        &shifted(&(dv - v * v), lambda),
        &-v,
    )
}

/// F̂_n of (UFv): `[[V_{n+1}, I], [B_n − V_nV_{n+1} − λ, −V_n]]`.
pub fn f_hat_v(v: &CMat, v_next: &CMat, b: &CMat, lambda: Complex64) -> CMat {
    let d = v.nrows();
    block_matrix(
        v_next,
        &CMat::identity(d, d),
        &shifted(&(b - v * v_next), lambda),
        &-v,
    )
}

/// The derivative of [`f_hat_v`] (λ constant).
pub fn f_hat_v_derivative(v: &CMat, dv: &CMat, v_next: &CMat, dv_next: &CMat, db: &CMat) -> CMat {
    let d = v.nrows();
    block_matrix(
        dv_next,
        &CMat::zeros(d, d),
        &(db - dv * v_next - v * dv_next),
        &-dv,
    )
}

/// The residual of the zero-curvature equation (FU), `‖F̂' − (Û₊F̂ − F̂Û)‖` relative to
/// `‖F̂'‖ + ‖Û₊‖‖F̂‖ + ‖F̂‖‖Û‖`.
pub fn zero_curvature_residual(df_hat: &CMat, u_next: &CMat, f_hat: &CMat, u_hat: &CMat) -> f64 {
    let r = df_hat - (u_next * f_hat - f_hat * u_hat);
    r.norm() / (df_hat.norm() + u_next.norm() * f_hat.norm() + f_hat.norm() * u_hat.norm())
}

/// One point of a [`LatticeEigen`] solution, with the chain's derivatives there.
#[derive(Debug, Clone)]
pub struct LatticePoint {
    /// F_1 … F_N.
    pub f: Vec<CMat>,
    /// B_1 … B_N.
    pub b: Vec<CMat>,
    /// F_1' … F_N'.
    pub df: Vec<CMat>,
    /// B_1' … B_N'.
    pub db: Vec<CMat>,
    /// U_1 … U_N of (ufbn).
    pub u: Vec<CMat>,
    /// V_1 … V_{N+1} of (ufv): V_1 integrated, `V_{n+1} = V_n + F_n`.
    pub v: Vec<CMat>,
    /// ψ_1 … ψ_N.
    pub psi: Vec<CVec>,
    /// ψ_1' … ψ_N'.
    pub dpsi: Vec<CVec>,
}

/// The closed chain (perN) with `V_1` and one solution of each Schrödinger equation
/// `ψ_n'' = (U_n − λ)ψ_n`, n = 1..N. State: the chain packed as [`PeriodicChain::pack`], then
/// V_1, then (ψ_n, ψ_n') for each n as (re, im) pairs.
#[derive(Debug)]
pub struct LatticeEigen {
    chain: PeriodicChain,
    lambda: Complex64,
}

impl LatticeEigen {
    /// The system at spectral parameter λ.
    pub fn new(chain: PeriodicChain, lambda: Complex64) -> Self {
        LatticeEigen { chain, lambda }
    }

    fn sizes(&self) -> (usize, usize) {
        (self.chain.dim(), self.chain.period())
    }

    /// The packed initial state from the chain's (F_n, B_n), V_1 and ψ_1, ψ_1': the other ψ_n
    /// start as the Darboux images (DLA) `ψ_{n+1} = ψ_n' + F_nψ_n`,
    /// `ψ_{n+1}' = (U_n − λ + F_n')ψ_n + F_nψ_n'`.
    pub fn initial(
        &self,
        f: &[CMat],
        b: &[CMat],
        v1: &CMat,
        psi1: &CVec,
        dpsi1: &CVec,
    ) -> Vec<f64> {
        let (_, n) = self.sizes();
        let mut y = self.chain.pack(f, b);
        pack_matrix(v1, &mut y);
        let (df, _) = self.chain.derivative(f, b);
        let (mut psi, mut dpsi) = (psi1.clone(), dpsi1.clone());
        for k in 0..n {
            for z in psi.iter().chain(dpsi.iter()) {
                y.push(z.re);
                y.push(z.im);
            }
            let u = &f[k] * &f[k] - &df[k] + &b[k];
            let next = &dpsi + &f[k] * &psi;
            let dnext = (shifted(&u, self.lambda) + &df[k]) * &psi + &f[k] * &dpsi;
            psi = next;
            dpsi = dnext;
        }
        y
    }

    /// The point of a packed state of length [`OdeSystem::dim`]
    /// ([`ChainError::PackedLength`] otherwise).
    pub fn try_point(&self, y: &[f64]) -> Result<LatticePoint, ChainError> {
        crate::eigenfunction::check_len(self.dim(), y)?;
        Ok(self.point(y))
    }

    /// [`LatticeEigen::try_point`] for a state of the right length.
    pub(crate) fn point(&self, y: &[f64]) -> LatticePoint {
        let (d, n) = self.sizes();
        let m = 2 * d * d;
        let (f, b) = self.chain.unpack(y);
        let (df, db) = self.chain.derivative(&f, &b);
        let u: Vec<CMat> = (0..n).map(|k| &f[k] * &f[k] - &df[k] + &b[k]).collect();
        let mut v = vec![unpack_matrix(d, &y[2 * n * m..])];
        for k in 0..n {
            let next = &v[k] + &f[k];
            v.push(next);
        }
        let base = (2 * n + 1) * m;
        let vec_at = |off: usize| {
            CVec::from_fn(d, |i, _| Complex64::new(y[off + 2 * i], y[off + 2 * i + 1]))
        };
        let psi = (0..n).map(|k| vec_at(base + 4 * d * k)).collect();
        let dpsi = (0..n).map(|k| vec_at(base + 4 * d * k + 2 * d)).collect();
        LatticePoint {
            f,
            b,
            df,
            db,
            u,
            v,
            psi,
            dpsi,
        }
    }
}

impl OdeSystem for LatticeEigen {
    fn dim(&self) -> usize {
        let (d, n) = self.sizes();
        (2 * n + 1) * 2 * d * d + n * 4 * d
    }

    fn rhs(&mut self, _x: f64, y: &[f64], dy: &mut [f64]) {
        let (d, n) = self.sizes();
        let m = 2 * d * d;
        let p = self.point(y);
        for k in 0..n {
            pack_into(&p.df[k], &mut dy[k * m..(k + 1) * m]);
            pack_into(&p.db[k], &mut dy[(n + k) * m..(n + k + 1) * m]);
        }
        pack_into(
            &(&p.u[0] * Complex64::new(0.5, 0.0)),
            &mut dy[2 * n * m..(2 * n + 1) * m],
        );
        let base = (2 * n + 1) * m;
        for k in 0..n {
            let dd = shifted(&p.u[k], self.lambda) * &p.psi[k];
            let off = base + 4 * d * k;
            for i in 0..d {
                dy[off + 2 * i] = p.dpsi[k][i].re;
                dy[off + 2 * i + 1] = p.dpsi[k][i].im;
                dy[off + 2 * d + 2 * i] = dd[i].re;
                dy[off + 2 * d + 2 * i + 1] = dd[i].im;
            }
        }
    }
}

/// The residuals of the lattice relations at a point, each relative to the size of its
/// terms: (DLA) `ψ_{n+1} − ψ_n' − F_nψ_n`, n = 1..N−1; (TLA)
/// `ψ_{n+2} − (F_{n+1} + F_n)ψ_{n+1} − (B_n − λ)ψ_n`, n = 1..N−2; (FU) with (UFf) and with
/// (UFv), n = 1..N−1; (vbx) `V_{n+1}' + V_n' − (V_{n+1} − V_n)² − B_n` with `V_n' = U_n/2`,
/// n = 1..N−1. Returned as `[dla, tla, uff, ufv, vbx]`.
pub fn lattice_residuals(p: &LatticePoint, lambda: Complex64) -> [f64; 5] {
    let n = p.f.len();
    let mut out = [0.0f64; 5];
    let rel = |r: f64, s: f64| r / s.max(f64::MIN_POSITIVE);
    let half = Complex64::new(0.5, 0.0);
    for k in 0..n.saturating_sub(1) {
        let fp = &p.f[k] * &p.psi[k];
        let dla = (&p.psi[k + 1] - &p.dpsi[k] - &fp).norm();
        out[0] = out[0].max(rel(dla, p.psi[k + 1].norm() + p.dpsi[k].norm() + fp.norm()));
        if k + 2 < n {
            let a = (&p.f[k + 1] + &p.f[k]) * &p.psi[k + 1];
            let c = shifted(&p.b[k], lambda) * &p.psi[k];
            let tla = (&p.psi[k + 2] - &a - &c).norm();
            out[1] = out[1].max(rel(tla, p.psi[k + 2].norm() + a.norm() + c.norm()));
        }
        let uff = zero_curvature_residual(
            &f_hat_f_derivative(&p.f[k], &p.df[k], &p.db[k]),
            &u_hat_f(&p.u[k + 1], lambda),
            &f_hat_f(&p.f[k], &p.b[k], lambda),
            &u_hat_f(&p.u[k], lambda),
        );
        out[2] = out[2].max(uff);
        let (dv, dv_next) = (&p.u[k] * half, &p.u[k + 1] * half);
        let ufv = zero_curvature_residual(
            &f_hat_v_derivative(&p.v[k], &dv, &p.v[k + 1], &dv_next, &p.db[k]),
            &u_hat_v(&p.v[k + 1], &dv_next, lambda),
            &f_hat_v(&p.v[k], &p.v[k + 1], &p.b[k], lambda),
            &u_hat_v(&p.v[k], &dv, lambda),
        );
        out[3] = out[3].max(ufv);
        let fv = &p.v[k + 1] - &p.v[k];
        let lhs = &dv_next + &dv;
        let rhs = &fv * &fv + &p.b[k];
        out[4] = out[4].max(rel((&lhs - &rhs).norm(), lhs.norm() + rhs.norm()));
    }
    out
}

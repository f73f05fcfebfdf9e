//! The matrix dressing chain: its period-one closure (fbtop) and the period-N chain (fbx) with
//! the twisted closure (perN).
//!
//! The period-one closure is the ODE on pairs of complex d×d matrices
//!
//! ```text
//! C F' + F' C = [C, F² + B] + 2αC,      B' = [B, F]                        (fbtop)
//! ```
//!
//! with a constant matrix C whose eigenvalues satisfy (nondeg) c_i + c_j ≠ 0, so that F' is
//! determined by a Sylvester solve ([`crate::linalg::SylvesterSolver`]).
//!
//! States are packed for the integrators as real vectors: the entries of F in row-major order
//! as (re, im) pairs, then those of B (length 4d²).

use crate::linalg::{commutator, CMat, LinalgError, SylvesterSolver};
use crate::ode::OdeSystem;
use num_complex::Complex64;

/// Errors in setting up a chain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ChainError {
    /// The matrix C is unusable (not square, not finite, or violating (nondeg)).
    #[error("{0}")]
    Linalg(#[from] LinalgError),
    /// A packed state of the wrong length.
    #[error("a packed state of this chain has {expected} entries, found {got}")]
    PackedLength {
        /// The length of a packed state.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A matrix of the state has the wrong size.
    #[error("{name} is {rows}×{cols}, but C is {d}×{d}")]
    Shape {
        /// Name of the offending matrix.
        name: &'static str,
        /// Its number of rows.
        rows: usize,
        /// Its number of columns.
        cols: usize,
        /// The dimension set by C.
        d: usize,
    },
    /// A state of the period-N chain (fbx) with another number of matrices than N.
    #[error("the chain has period {period}, so it needs {period} matrices {name}, found {got}")]
    MatrixCount {
        /// Which matrices (F or B).
        name: &'static str,
        /// How many were given.
        got: usize,
        /// The period N.
        period: usize,
    },
    /// A parameter or entry is not a finite number.
    #[error("{0} is not finite")]
    NonFinite(&'static str),
    /// An even period N of (perN): the derivatives are not determined (see [`PeriodicChain`]).
    #[error(
        "the period N = {0} is even: for even N the closed chain (fbx), (perN) cannot be solved \
         for the derivatives (X ↦ CXC⁻¹ − X is singular), so it is not an ODE; use an odd N"
    )]
    EvenPeriod(usize),
    /// A period N of zero.
    #[error("the period N must be at least 1")]
    ZeroPeriod,
}

/// A state (F, B) of the chain (fbtop).
#[derive(Debug, Clone, PartialEq)]
pub struct ChainState {
    /// The matrix F of (fbtop).
    pub f: CMat,
    /// The matrix B of (fbtop).
    pub b: CMat,
}

impl ChainState {
    /// Dimension d of the matrices.
    pub fn dim(&self) -> usize {
        self.f.nrows()
    }

    /// Pack into a real vector: F row-major as (re, im), then B. Length 4d².
    pub fn pack(&self) -> Vec<f64> {
        let mut y = Vec::with_capacity(4 * self.dim() * self.dim());
        pack_matrix(&self.f, &mut y);
        pack_matrix(&self.b, &mut y);
        y
    }

    /// Inverse of [`ChainState::pack`] for dimension d: `y` must have 4d² entries
    /// ([`ChainError::PackedLength`] otherwise).
    pub fn try_unpack(d: usize, y: &[f64]) -> Result<Self, ChainError> {
        let expected = 4 * d * d;
        if y.len() != expected {
            return Err(ChainError::PackedLength {
                expected,
                got: y.len(),
            });
        }
        Ok(Self::unpack(d, y))
    }

    /// [`ChainState::try_unpack`] for a `y` of the right length (packed by the crate).
    pub(crate) fn unpack(d: usize, y: &[f64]) -> Self {
        let n = 2 * d * d;
        ChainState {
            f: unpack_matrix(d, &y[..n]),
            b: unpack_matrix(d, &y[n..2 * n]),
        }
    }
}

/// Append the entries of a complex matrix, row-major, as (re, im) pairs.
pub fn pack_matrix(a: &CMat, out: &mut Vec<f64>) {
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            out.push(a[(i, j)].re);
            out.push(a[(i, j)].im);
        }
    }
}

/// Read a d×d complex matrix packed by [`pack_matrix`] (`y` has at least 2d² entries).
pub(crate) fn unpack_matrix(d: usize, y: &[f64]) -> CMat {
    CMat::from_fn(d, d, |i, j| {
        let k = 2 * (i * d + j);
        Complex64::new(y[k], y[k + 1])
    })
}

/// Read a d×d complex matrix packed by [`pack_matrix`] into `a` (no allocation; `y` has at
/// least 2d² entries and `a` is d×d).
pub(crate) fn unpack_into(d: usize, y: &[f64], a: &mut CMat) {
    for i in 0..d {
        for j in 0..d {
            let k = 2 * (i * d + j);
            a[(i, j)] = Complex64::new(y[k], y[k + 1]);
        }
    }
}

/// Write a complex matrix as in [`pack_matrix`] into a slice of length 2d² (no allocation).
pub(crate) fn pack_into(a: &CMat, out: &mut [f64]) {
    let d = a.nrows();
    for i in 0..d {
        for j in 0..d {
            let k = 2 * (i * d + j);
            out[k] = a[(i, j)].re;
            out[k + 1] = a[(i, j)].im;
        }
    }
}

fn check_finite(a: &CMat, name: &'static str) -> Result<(), ChainError> {
    if a.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
        Ok(())
    } else {
        Err(ChainError::NonFinite(name))
    }
}

fn check_shape(a: &CMat, name: &'static str, d: usize) -> Result<(), ChainError> {
    if a.nrows() != d || a.ncols() != d {
        return Err(ChainError::Shape {
            name,
            rows: a.nrows(),
            cols: a.ncols(),
            d,
        });
    }
    check_finite(a, name)
}

/// Scratch matrices for one right-hand-side evaluation (no allocation in the hot loop).
#[derive(Debug, Clone)]
struct Scratch {
    g: CMat,
    r: CMat,
    t: CMat,
}

/// Unpacked state and derivative buffers used by [`OdeSystem::rhs`].
#[derive(Debug, Clone)]
struct Buffers {
    f: CMat,
    b: CMat,
    df: CMat,
    db: CMat,
}

fn zeros(d: usize) -> CMat {
    CMat::zeros(d, d)
}

/// The right-hand side of (fbtop) into preallocated outputs.
#[allow(clippy::too_many_arguments)]
fn fbtop_rhs(
    c: &CMat,
    alpha: Complex64,
    solver: &SylvesterSolver,
    w: &mut Scratch,
    f: &CMat,
    b: &CMat,
    df: &mut CMat,
    db: &mut CMat,
) {
    let one = Complex64::new(1.0, 0.0);
    let zero = Complex64::new(0.0, 0.0);
    // g = F² + B
    w.g.copy_from(b);
    w.g.gemm(one, f, f, one);
    // r = [C, g] + 2αC
    w.r.gemm(one, c, &w.g, zero);
    w.r.gemm(-one, &w.g, c, one);
    w.r.zip_apply(c, |r, c| *r += 2.0 * alpha * c);
    solver.solve_into(&w.r, df, &mut w.t);
    // B' = BF − FB
    db.gemm(one, b, f, zero);
    db.gemm(-one, f, b, one);
}

/// [`fbtop_rhs`] for d = D ≤ 3 on stack arrays, from and to the packed state (row-major
/// (re, im) pairs): the same formulas and the same Sylvester kernel, without matrix objects.
#[allow(clippy::needless_range_loop)] // index loops over fixed D, unrolled by the compiler
#[inline]
fn fbtop_rhs_fixed<const D: usize>(
    c: &CMat,
    alpha: Complex64,
    solver: &SylvesterSolver,
    y: &[f64],
    dy: &mut [f64],
) {
    let zero = Complex64::new(0.0, 0.0);
    let n = 2 * D * D;
    let mut f = [[zero; D]; D];
    let mut b = [[zero; D]; D];
    let mut cm = [[zero; D]; D];
    for i in 0..D {
        for j in 0..D {
            let k = 2 * (i * D + j);
            f[i][j] = Complex64::new(y[k], y[k + 1]);
            b[i][j] = Complex64::new(y[n + k], y[n + k + 1]);
            cm[i][j] = c[(i, j)];
        }
    }
    // g = F² + B
    let mut g = b;
    for i in 0..D {
        for j in 0..D {
            for l in 0..D {
                g[i][j] += f[i][l] * f[l][j];
            }
        }
    }
    // r = [C, g] + 2αC, column-major for the solver
    let mut r = [zero; 9];
    for i in 0..D {
        for j in 0..D {
            let mut acc = 2.0 * alpha * cm[i][j];
            for l in 0..D {
                acc += cm[i][l] * g[l][j] - g[i][l] * cm[l][j];
            }
            r[j * D + i] = acc;
        }
    }
    let mut x = [zero; 9];
    solver.solve_small::<D>(&r[..D * D], &mut x[..D * D]);
    write_derivative::<D, D>(|i, j| x[j * D + i], &b, &f, dy);
}

/// Write `F'` (from `df(i, j)`) and `B' = BF − FB` (of the leading D×D blocks of N×N arrays)
/// into the packed derivative.
#[allow(clippy::needless_range_loop)] // index loops over fixed D, unrolled by the compiler
#[inline(always)]
fn write_derivative<const D: usize, const N: usize>(
    df: impl Fn(usize, usize) -> Complex64,
    b: &[[Complex64; N]; N],
    f: &[[Complex64; N]; N],
    dy: &mut [f64],
) {
    let n = 2 * D * D;
    for i in 0..D {
        for j in 0..D {
            let k = 2 * (i * D + j);
            let v = df(i, j);
            dy[k] = v.re;
            dy[k + 1] = v.im;
            let mut db = Complex64::new(0.0, 0.0);
            for l in 0..D {
                db += b[i][l] * f[l][j] - f[i][l] * b[l][j];
            }
            dy[n + k] = db.re;
            dy[n + k + 1] = db.im;
        }
    }
}

/// The period-one dressing chain (fbtop) with its parameters C and α.
///
/// `CF' + F'C = [C, F² + B] + 2αC`, `B' = [B, F]`, for complex d×d matrices, any d ≥ 1 and
/// any complex α. The Schur form of C is computed once in [`Chain::new`], which also checks
/// the non-degeneracy condition (nondeg).
#[derive(Debug, Clone)]
pub struct Chain {
    c: CMat,
    alpha: Complex64,
    solver: SylvesterSolver,
    scratch: Scratch,
    buf: Buffers,
    eigen: Option<Box<Eigenbasis>>,
}

/// A well-conditioned eigenbasis `C = SΛS⁻¹` (d ≤ 3, distinct eigenvalues, cond(S) ≤
/// [`EIGENBASIS_MAX_COND`]): there the Sylvester solve of (fbtop) is entrywise,
/// `F' = αI + S(M ∘ (S⁻¹GS))S⁻¹` with `G = F² + B` and `M_ij = (λ_i − λ_j)/(λ_i + λ_j)`
/// (the diagonal of `S⁻¹[C, G]S + 2αΛ` over `λ_i + λ_i` is α).
#[derive(Debug, Clone)]
struct Eigenbasis {
    /// Row-major S, S⁻¹ and M (3×3 blocks; the leading d×d part is used).
    s: [[Complex64; 3]; 3],
    s_inv: [[Complex64; 3]; 3],
    m: [[Complex64; 3]; 3],
}

/// The largest ‖S‖‖S⁻¹‖ (Frobenius) for which the eigenbasis path of (fbtop) is taken:
/// rounding in it grows with cond(S), by at most a factor 30 over the Schur path.
const EIGENBASIS_MAX_COND: f64 = 30.0;

impl Eigenbasis {
    /// From the Schur form `C = QTQᴴ`: eigenvectors of T by back substitution.
    fn new(solver: &SylvesterSolver) -> Option<Self> {
        let (q, t) = (solver.schur_vectors(), solver.schur_form());
        let d = t.nrows();
        if d > 3 {
            return None;
        }
        let zero = Complex64::new(0.0, 0.0);
        let lam: Vec<Complex64> = (0..d).map(|i| t[(i, i)]).collect();
        let scale = lam
            .iter()
            .map(|l| l.norm())
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let mut v = CMat::zeros(d, d);
        for k in 0..d {
            v[(k, k)] = Complex64::new(1.0, 0.0);
            for i in (0..k).rev() {
                let gap = t[(i, i)] - t[(k, k)];
                if gap.norm() < 1e-8 * scale {
                    return None;
                }
                let mut acc = zero;
                for j in i + 1..=k {
                    acc += t[(i, j)] * v[(j, k)];
                }
                v[(i, k)] = -acc / gap;
            }
            let n = v.column(k).norm();
            for i in 0..d {
                v[(i, k)] /= n;
            }
        }
        let sm = q * v;
        let si = sm.clone().try_inverse()?;
        let cond = sm.norm() * si.norm();
        if cond.is_nan() || cond > EIGENBASIS_MAX_COND {
            return None;
        }
        let mut e = Eigenbasis {
            s: [[zero; 3]; 3],
            s_inv: [[zero; 3]; 3],
            m: [[zero; 3]; 3],
        };
        for i in 0..d {
            for j in 0..d {
                e.s[i][j] = sm[(i, j)];
                e.s_inv[i][j] = si[(i, j)];
                e.m[i][j] = if i == j {
                    zero
                } else {
                    (lam[i] - lam[j]) / (lam[i] + lam[j])
                };
            }
        }
        Some(e)
    }
}

/// `a·b` of the leading D×D blocks of row-major arrays.
#[inline(always)]
fn mul_fixed<const D: usize>(
    a: &[[Complex64; 3]; 3],
    b: &[[Complex64; 3]; 3],
) -> [[Complex64; 3]; 3] {
    let mut m = [[Complex64::new(0.0, 0.0); 3]; 3];
    for i in 0..D {
        for l in 0..D {
            let ail = a[i][l];
            for j in 0..D {
                m[i][j] += ail * b[l][j];
            }
        }
    }
    m
}

/// [`fbtop_rhs_fixed`] through the eigenbasis of C ([`Eigenbasis`]), d = D ≤ 3.
#[allow(clippy::needless_range_loop)] // index loops over fixed D, unrolled by the compiler
#[inline]
fn fbtop_rhs_eigen<const D: usize>(alpha: Complex64, e: &Eigenbasis, y: &[f64], dy: &mut [f64]) {
    let zero = Complex64::new(0.0, 0.0);
    let n = 2 * D * D;
    let (y, dy) = (&y[..2 * n], &mut dy[..2 * n]);
    let mut f = [[zero; 3]; 3];
    let mut b = [[zero; 3]; 3];
    for i in 0..D {
        for j in 0..D {
            let k = 2 * (i * D + j);
            f[i][j] = Complex64::new(y[k], y[k + 1]);
            b[i][j] = Complex64::new(y[n + k], y[n + k + 1]);
        }
    }
    // G = F² + B, then M ∘ (S⁻¹GS)
    let mut g = mul_fixed::<D>(&f, &f);
    for i in 0..D {
        for j in 0..D {
            g[i][j] += b[i][j];
        }
    }
    let mut gt = mul_fixed::<D>(&mul_fixed::<D>(&e.s_inv, &g), &e.s);
    for i in 0..D {
        for j in 0..D {
            gt[i][j] *= e.m[i][j];
        }
    }
    let x = mul_fixed::<D>(&mul_fixed::<D>(&e.s, &gt), &e.s_inv);
    let df = |i: usize, j: usize| if i == j { x[i][j] + alpha } else { x[i][j] };
    write_derivative::<D, 3>(df, &b, &f, dy);
}

impl Chain {
    /// Set up (fbtop) for the matrix C and the parameter α; refuses C violating (nondeg).
    pub fn new(c: CMat, alpha: Complex64) -> Result<Self, ChainError> {
        if !(alpha.re.is_finite() && alpha.im.is_finite()) {
            return Err(ChainError::NonFinite("alpha"));
        }
        let solver = SylvesterSolver::new(&c)?;
        let d = c.nrows();
        let eigen = Eigenbasis::new(&solver).map(Box::new);
        Ok(Chain {
            eigen,
            c,
            alpha,
            solver,
            scratch: Scratch {
                g: zeros(d),
                r: zeros(d),
                t: zeros(d),
            },
            buf: Buffers {
                f: zeros(d),
                b: zeros(d),
                df: zeros(d),
                db: zeros(d),
            },
        })
    }

    /// The dimension d.
    pub fn dim(&self) -> usize {
        self.c.nrows()
    }

    /// Whether the right-hand side of (fbtop) goes through a well-conditioned eigenbasis of C
    /// (d ≤ 3, distinct eigenvalues, ‖S‖‖S⁻¹‖ ≤ 30): the Sylvester solve is then entrywise.
    /// Otherwise it uses the Schur form. Both give the same derivative to rounding.
    pub fn uses_eigenbasis(&self) -> bool {
        self.eigen.is_some()
    }

    /// The matrix C of (fbtop).
    pub fn c(&self) -> &CMat {
        &self.c
    }

    /// The parameter α of (fbtop).
    pub fn alpha(&self) -> Complex64 {
        self.alpha
    }

    /// The eigenvalues of C (from its Schur form).
    pub fn c_eigenvalues(&self) -> &[Complex64] {
        self.solver.eigenvalues()
    }

    /// Check that a state has the dimension of C and finite entries.
    pub fn check_state(&self, s: &ChainState) -> Result<(), ChainError> {
        check_shape(&s.f, "F", self.dim())?;
        check_shape(&s.b, "B", self.dim())
    }

    /// The derivatives (F', B') of (fbtop) at a state.
    pub fn derivative(&mut self, s: &ChainState) -> ChainState {
        let d = self.c.nrows();
        let mut df = CMat::zeros(d, d);
        let mut db = CMat::zeros(d, d);
        self.derivative_into(&s.f, &s.b, &mut df, &mut db);
        ChainState { f: df, b: db }
    }

    /// `C⁻¹`, as the solution of `CX + XC = 2I`, unique under (nondeg) (which excludes a
    /// zero eigenvalue of C).
    pub fn c_inverse(&self) -> CMat {
        let d = self.dim();
        self.solver
            .solve(&(CMat::identity(d, d) * Complex64::new(2.0, 0.0)))
    }

    /// The second derivatives (F'', B'') of (fbtop) at a state, from (fbtop) differentiated
    /// once more: `CF'' + F''C = [C, F'F + FF' + B']` (C and α are constant) and
    /// `B'' = [B', F] + [B, F']`.
    pub fn second_derivative(&mut self, s: &ChainState) -> ChainState {
        let d1 = self.derivative(s);
        let g1 = &d1.f * &s.f + &s.f * &d1.f + &d1.b;
        let r = commutator(&self.c, &g1);
        let ddf = self.solver.solve(&r);
        let ddb = commutator(&d1.b, &s.f) + commutator(&s.b, &d1.f);
        ChainState { f: ddf, b: ddb }
    }

    /// Allocation-free form of [`Chain::derivative`].
    pub fn derivative_into(&mut self, f: &CMat, b: &CMat, df: &mut CMat, db: &mut CMat) {
        fbtop_rhs(
            &self.c,
            self.alpha,
            &self.solver,
            &mut self.scratch,
            f,
            b,
            df,
            db,
        );
    }
}

impl OdeSystem for Chain {
    fn dim(&self) -> usize {
        4 * self.c.nrows() * self.c.nrows()
    }

    fn rhs(&mut self, _x: f64, y: &[f64], dy: &mut [f64]) {
        let d = self.c.nrows();
        match (d, &self.eigen) {
            (2, Some(e)) => return fbtop_rhs_eigen::<2>(self.alpha, e, y, dy),
            (3, Some(e)) => return fbtop_rhs_eigen::<3>(self.alpha, e, y, dy),
            (2, None) => return fbtop_rhs_fixed::<2>(&self.c, self.alpha, &self.solver, y, dy),
            (3, None) => return fbtop_rhs_fixed::<3>(&self.c, self.alpha, &self.solver, y, dy),
            _ => {}
        }
        let n = 2 * d * d;
        let io = &mut self.buf;
        unpack_into(d, &y[..n], &mut io.f);
        unpack_into(d, &y[n..2 * n], &mut io.b);
        fbtop_rhs(
            &self.c,
            self.alpha,
            &self.solver,
            &mut self.scratch,
            &io.f,
            &io.b,
            &mut io.df,
            &mut io.db,
        );
        pack_into(&io.df, &mut dy[..n]);
        pack_into(&io.db, &mut dy[n..2 * n]);
    }
}

/// The period-N dressing chain (fbx) closed by the twisted condition (perN):
/// `F_{n+N} = C F_n C⁻¹`, `B_{n+N} = C B_n C⁻¹ + 2αI`.
///
/// The unknowns are `F_1, …, F_N, B_1, …, B_N`; the equations are
/// `F'_{n+1} + F'_n = F²_{n+1} − F²_n + B_{n+1} − B_n` and `B'_n = [B_n, F_n]` for
/// n = 1, …, N. Eliminating `F'_2, …, F'_N` leaves `C X C⁻¹ + (−1)^{N−1} X = R` for `X = F'_1`,
/// which for odd N is the Sylvester equation `CX + XC = RC`, uniquely solvable under (nondeg).
/// For even N the operator `X ↦ CXC⁻¹ − X` always has the identity in its kernel, the
/// derivatives are not determined and an algebraic constraint appears (the paper's remark after
/// (fbtop)); such N are refused. N = 1 is (fbtop) itself.
///
/// The packed state is `F_1, …, F_N, B_1, …, B_N`, each as in [`ChainState::pack`].
#[derive(Debug, Clone)]
pub struct PeriodicChain {
    c: CMat,
    c_inv: CMat,
    alpha: Complex64,
    n: usize,
    solver: SylvesterSolver,
}

impl PeriodicChain {
    /// Set up the closed chain of odd period `n` with twist C and shift α.
    pub fn new(c: CMat, alpha: Complex64, n: usize) -> Result<Self, ChainError> {
        if n == 0 {
            return Err(ChainError::ZeroPeriod);
        }
        if n.is_multiple_of(2) {
            return Err(ChainError::EvenPeriod(n));
        }
        if !(alpha.re.is_finite() && alpha.im.is_finite()) {
            return Err(ChainError::NonFinite("alpha"));
        }
        let solver = SylvesterSolver::new(&c)?;
        let c_inv = c
            .clone()
            .try_inverse()
            .ok_or(ChainError::Linalg(LinalgError::SchurFailed))?;
        Ok(PeriodicChain {
            c,
            c_inv,
            alpha,
            n,
            solver,
        })
    }

    /// The twist C of (perN).
    pub fn c(&self) -> &CMat {
        &self.c
    }

    /// The shift α of (perN).
    pub fn alpha(&self) -> Complex64 {
        self.alpha
    }

    /// The period N.
    pub fn period(&self) -> usize {
        self.n
    }

    /// The dimension d of each matrix.
    pub fn dim(&self) -> usize {
        self.c.nrows()
    }

    /// Pack `(F_1..F_N, B_1..B_N)` of (fbx) into a real vector (each as in
    /// [`ChainState::pack`]); the lengths and shapes are not checked (a wrong state gives a
    /// vector that [`PeriodicChain::try_unpack`] and the solvers refuse, or that reads as
    /// another state): [`PeriodicChain::try_pack`] checks them.
    pub fn pack(&self, fs: &[CMat], bs: &[CMat]) -> Vec<f64> {
        let mut y = Vec::with_capacity(4 * self.n * self.dim() * self.dim());
        for m in fs.iter().chain(bs) {
            pack_matrix(m, &mut y);
        }
        y
    }

    /// [`PeriodicChain::pack`] of a state of (fbx) whose lengths and shapes are checked first:
    /// N matrices F and N matrices B ([`ChainError::MatrixCount`] otherwise), each d×d
    /// ([`ChainError::Shape`] otherwise).
    pub fn try_pack(&self, fs: &[CMat], bs: &[CMat]) -> Result<Vec<f64>, ChainError> {
        let d = self.dim();
        for (ms, name) in [(fs, "F"), (bs, "B")] {
            if ms.len() != self.n {
                return Err(ChainError::MatrixCount {
                    name,
                    got: ms.len(),
                    period: self.n,
                });
            }
            if let Some(m) = ms.iter().find(|m| m.nrows() != d || m.ncols() != d) {
                return Err(ChainError::Shape {
                    name,
                    rows: m.nrows(),
                    cols: m.ncols(),
                    d,
                });
            }
        }
        Ok(self.pack(fs, bs))
    }

    /// Inverse of [`PeriodicChain::pack`]: `y` must have 4Nd² entries
    /// ([`ChainError::PackedLength`] otherwise).
    pub fn try_unpack(&self, y: &[f64]) -> Result<(Vec<CMat>, Vec<CMat>), ChainError> {
        let expected = 4 * self.n * self.dim() * self.dim();
        if y.len() != expected {
            return Err(ChainError::PackedLength {
                expected,
                got: y.len(),
            });
        }
        Ok(self.unpack(y))
    }

    /// [`PeriodicChain::try_unpack`] for a `y` of the right length.
    pub(crate) fn unpack(&self, y: &[f64]) -> (Vec<CMat>, Vec<CMat>) {
        let d = self.dim();
        let m = 2 * d * d;
        let n = self.n;
        let fs = (0..n).map(|k| unpack_matrix(d, &y[k * m..])).collect();
        let bs = (0..n)
            .map(|k| unpack_matrix(d, &y[(n + k) * m..]))
            .collect();
        (fs, bs)
    }

    /// Check that the N matrices F_n and B_n have the dimension of C and finite entries.
    pub fn check_state(&self, fs: &[CMat], bs: &[CMat]) -> Result<(), ChainError> {
        for m in fs {
            check_shape(m, "F_n", self.dim())?;
        }
        for m in bs {
            check_shape(m, "B_n", self.dim())?;
        }
        Ok(())
    }

    /// Derivatives of `(F_1..F_N, B_1..B_N)`.
    pub fn derivative(&self, fs: &[CMat], bs: &[CMat]) -> (Vec<CMat>, Vec<CMat>) {
        let n = self.n;
        let g: Vec<CMat> = (0..n).map(|k| &fs[k] * &fs[k] + &bs[k]).collect();
        let dfs = self.solve_f(&g, self.alpha);
        let dbs: Vec<CMat> = (0..n).map(|k| &bs[k] * &fs[k] - &fs[k] * &bs[k]).collect();
        (dfs, dbs)
    }

    /// The derivatives `F'_n` from `G_n = F_n² + B_n` (linear in G): the solution of
    /// `F'_{n+1} + F'_n = G_{n+1} − G_n`, `G_{N+1} = C G_1 C⁻¹ + 2α I` (fbx), (perN).
    pub(crate) fn solve_f(&self, g: &[CMat], alpha: Complex64) -> Vec<CMat> {
        let n = self.n;
        let d = self.dim();
        // G_{N+1} = C G_1 C⁻¹ + 2α I
        let g_next = &self.c * &g[0] * &self.c_inv + CMat::identity(d, d) * (2.0 * alpha);
        let r = |k: usize| -> CMat {
            if k + 1 < n {
                &g[k + 1] - &g[k]
            } else {
                &g_next - &g[k]
            }
        };
        // F'_k = (−1)^k F'_1 + S_k (0-based k), S_0 = 0, S_{k+1} = R_k − S_k
        let mut s = vec![CMat::zeros(d, d)];
        for k in 0..n - 1 {
            let next = r(k) - &s[k];
            s.push(next);
        }
        let rhs = (r(n - 1) - &s[n - 1]) * &self.c;
        let x = self.solver.solve(&rhs);
        (0..n)
            .map(|k| if k % 2 == 0 { &s[k] + &x } else { &s[k] - &x })
            .collect()
    }

    /// C⁻¹.
    pub fn c_inverse(&self) -> &CMat {
        &self.c_inv
    }

    /// The equivalent period-one chain of dimension Nd (the block reduction after (fbtop)):
    /// `Ĉ` has identity blocks on the superdiagonal and C in the bottom-left corner, and
    /// α̂ = α/N. See [`PeriodicChain::block_state`] for the state map.
    pub fn block_reduction(&self) -> Result<Chain, ChainError> {
        let d = self.dim();
        let n = self.n;
        let mut ch = CMat::zeros(n * d, n * d);
        for k in 0..n - 1 {
            for i in 0..d {
                ch[(k * d + i, (k + 1) * d + i)] = Complex64::new(1.0, 0.0);
            }
        }
        ch.view_mut(((n - 1) * d, 0), (d, d)).copy_from(&self.c);
        Chain::new(ch, self.alpha / n as f64)
    }

    /// The block-diagonal state of [`PeriodicChain::block_reduction`]:
    /// `F̂ = diag(F_n)`, `B̂ = diag(B_n − 2α(n−1)/N · I)` (n = 1..N). The scalar shifts
    /// untwist the closure `B_{N+1} = C B_1 C⁻¹ + 2αI`.
    pub fn block_state(&self, fs: &[CMat], bs: &[CMat]) -> ChainState {
        let d = self.dim();
        let n = self.n;
        let mut f = CMat::zeros(n * d, n * d);
        let mut b = CMat::zeros(n * d, n * d);
        for k in 0..n {
            f.view_mut((k * d, k * d), (d, d)).copy_from(&fs[k]);
            let shift = self.alpha * (2.0 * k as f64 / n as f64);
            let bk = &bs[k] - CMat::identity(d, d) * shift;
            b.view_mut((k * d, k * d), (d, d)).copy_from(&bk);
        }
        ChainState { f, b }
    }
}

impl OdeSystem for PeriodicChain {
    fn dim(&self) -> usize {
        4 * self.n * self.dim() * self.dim()
    }

    fn rhs(&mut self, _x: f64, y: &[f64], dy: &mut [f64]) {
        let d = self.c.nrows();
        let m = 2 * d * d;
        let n = self.n;
        let (fs, bs) = self.unpack(y);
        let (dfs, dbs) = self.derivative(&fs, &bs);
        for k in 0..n {
            pack_into(&dfs[k], &mut dy[k * m..(k + 1) * m]);
            pack_into(&dbs[k], &mut dy[(n + k) * m..(n + k + 1) * m]);
        }
    }
}

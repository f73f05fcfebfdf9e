//! Discrete spectra of confining matrix Schrödinger operators `L = −D² + U(x)` on the line,
//! by a Hermite-function Galerkin (Rayleigh–Ritz) method, each level with an error estimate
//! and a multiplicity.
//!
//! Two routes:
//!
//! - [`oscillator_levels`]: the exotic oscillators (pot2) of Example 2 in the *rotated frame*.
//!   With `ψ = Rot(χ/2) φ`, `Rot(θ) = exp(θJ)`, `J = [[0, −1], [1, 0]]`, `χ = γx² + ω₁ − ω₀`,
//!   one has `Rot(−θ) R(χ) Rot(θ) = R(χ − 2θ)`, so the chirp `R(χ)` becomes the constant
//!   reflection `R(0) = σ₃ = diag(1, −1)`, and `Rot' = θ′ J Rot` with `θ′ = γx` gives
//!
//!   ```text
//!   Rot(−χ/2) L Rot(χ/2) = M := −D² + (βx + kσ₃)² − α − γ (xD + Dx) J,
//!   β = α / cos ω₀   (so β² = α² + γ²,  2αk/cos ω₀ = 2βk).
//!   ```
//!
//!   Every coefficient of `M` is a polynomial of degree ≤ 2, so its matrix in the scaled
//!   Hermite basis `σ^{-1/2} ψ_n(x/σ)` is banded (bandwidth 2 in `n`) and is computed exactly
//!   from the ladder operators: `x = σ(a + a†)/√2`, `D = (a − a†)/(σ√2)`,
//!   `xD + Dx = a² − a†²`. The first-order term is written in the symmetrised form
//!   `−γ(xD + Dx)J`: `xD + Dx` is antisymmetric and `J` is antisymmetric, so their tensor
//!   product is symmetric and the Galerkin matrix of `M` is **real symmetric** (as it must
//!   be: `M` is unitarily equivalent to the self-adjoint `L`). A symmetric eigen solver is
//!   used; no non-symmetric solver is needed. The spectrum does not depend on ω₁.
//!
//! - [`galerkin_levels`]: any real symmetric confining [`Potential`]. The kinetic part
//!   `−D²` is exact (ladder algebra); the potential part `∫ψ_m U ψ_n` is computed by
//!   Gauss–Hermite quadrature with `Q = 2M + extra_nodes` nodes (default `extra_nodes = 32`),
//!   `M` the larger basis size. That is exact when `U` is a polynomial of degree
//!   `≤ 2·extra_nodes + 1`, and for (pot2) it resolves the chirp: in the scaled variable the
//!   product `ψ_m ψ_n R(χ)` has local wave number at most `2√(2M)·√(1 + sin²ω₀)`, which
//!   Gauss–Hermite with `Q ≥ M(1 + sin²ω₀)` nodes resolves.
//!
//! **Error estimate.** Both routes build the Galerkin matrix `A_M` for `M = ⌈3N/2⌉` basis
//! functions per component (ordered `n`-major, index `n·d + c`), and take its leading block
//! `A_N`. By Cauchy interlacing the `i`-th eigenvalue of `A_N` is `≥` that of `A_M`, and for
//! the exact-matrix route both are upper bounds of the true `λ_i` (Rayleigh–Ritz). With
//! geometric convergence in `N` the error of the `M` value is at most the difference, so
//! `e_i = |λ_i(A_N) − λ_i(A_M)| + 8 ε ‖A_M‖`, the last term bounding the rounding of a
//! backward-stable symmetric eigen solver (‖·‖ by Gershgorin). The basis is enlarged
//! (×3/2) until every requested level meets the tolerance.
//!
//! **Multiplicities.** Sorted eigenvalues `λ_i, λ_{i+1}` are put in the same level when
//! `|λ_{i+1} − λ_i| ≤ e_i + e_{i+1}`: then the two cannot be told apart at the resolution
//! the estimates certify (if both are within `e` of the truth and the truths coincide, the
//! difference is at most `e_i + e_{i+1}`). A level's value is the mean of its members and
//! its error is `max e_i + spread`, which bounds the distance to every member's true value.
//! A `d×d` system on the line has at most `d` independent L² solutions at a given λ, so a
//! level with multiplicity `> d` signals unresolved eigenvalues and the basis is enlarged.

use crate::linalg::CMat;
use crate::spectral::potential::{ExoticOscillator, Potential};
use nalgebra::linalg::SymmetricTridiagonal;
use nalgebra::DMatrix;

/// Safety factor of the rounding floor `8 ε ‖A‖` added to every eigenvalue's error.
pub const ROUNDING_FLOOR_FACTOR: f64 = 8.0;

/// Why a discrete spectrum could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DiscreteError {
    /// The potential is larger than [`crate::limits::MAX_POTENTIAL_DIM`].
    #[error(transparent)]
    Dimension(#[from] crate::spectral::potential::DimensionError),
    /// A level came out non-finite (an overflow of the matrices for extreme parameters).
    #[error(
        "level {} is not a finite number (the Galerkin matrices overflow for these \
         parameters); rescale the potential",
        .level + 1
    )]
    NonFiniteLevel {
        /// Index (0-based) of the level.
        level: usize,
        /// The value computed.
        value: f64,
    },
    /// A parameter is out of its domain (non-finite, zero where it must not be, ...).
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is required of it.
        reason: &'static str,
    },
    /// More levels asked for than the basis can resolve.
    #[error(
        "{count} levels asked for, but a Hermite–Galerkin basis of at most {max_basis} functions \
         resolves at most {max_count}: ask for fewer"
    )]
    TooManyLevels {
        /// Levels asked for.
        count: usize,
        /// The most levels the default basis sizes allow.
        max_count: usize,
        /// The largest basis.
        max_basis: usize,
    },
    /// `count` was zero.
    #[error("count must be at least 1")]
    ZeroCount,
    /// The potential is not real symmetric (flags or sampled values).
    #[error(
        "the potential must be real symmetric (U = Uᵀ real) for the Hermite–Galerkin levels of \
         a self-adjoint operator; it is not{}",
        at_point(*.x)
    )]
    NotRealSymmetric {
        /// A point where the violation was seen (NaN when the trait flags say so).
        x: f64,
    },
    /// The potential has a non-finite entry.
    #[error("the potential has a non-finite value{}", at_point(*.x))]
    NonFinite {
        /// The point (NaN when seen in the assembled Galerkin matrix).
        x: f64,
    },
    /// The potential is not confining: the smallest eigenvalue of `U(x)` does not grow
    /// to +∞ as |x| → ∞ (it was sampled at |x − center| = 2⁷ … 2¹⁰).
    #[error(
        "the potential is not confining: min eigenvalue of U is {lambda_min:.6e} at x = {x}, \
         which is not above its value {previous:.6e} at half the distance (or is not positive); \
         the discrete-spectrum method needs λ_min(U(x)) → +∞ as |x| → ∞"
    )]
    NotConfining {
        /// The sample point where growth failed.
        x: f64,
        /// λ_min(U) there (minimum over ±x).
        lambda_min: f64,
        /// λ_min(U) at the previous (half as far) sample.
        previous: f64,
    },
    /// The requested accuracy was not reached with the largest allowed basis.
    #[error(
        "level {level} (λ ≈ {lambda:.12e}) has estimated error {error:.3e}, above the tolerance \
         {tol:.3e}, with {n_basis} basis functions per component (the maximum allowed)"
    )]
    NotConverged {
        /// Index (0-based) of the first unconverged level.
        level: usize,
        /// Its current value.
        lambda: f64,
        /// Its estimated error.
        error: f64,
        /// The tolerance it had to meet (already multiplied by max(1, |λ|)).
        tol: f64,
        /// The basis size per component reached.
        n_basis: usize,
    },
}

/// One eigenvalue level of `L = −D² + U(x)`: value, multiplicity and estimated error
/// (for (pot2) the exact values are `2nα`, each double, (disc)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    /// The eigenvalue λ.
    pub lambda: f64,
    /// Number of independent L² eigenfunctions (eigenvalues grouped into this level).
    pub multiplicity: usize,
    /// Estimated bound of |λ − λ_true| (see the module documentation).
    pub error: f64,
}

/// Options of the Hermite–Galerkin solvers [`galerkin_levels`] and
/// [`oscillator_levels_with`].
#[derive(Debug, Clone, PartialEq)]
pub struct GalerkinOptions {
    /// Initial number of basis functions per component, `N`; `None`: `2·count + 40`.
    pub n_basis: Option<usize>,
    /// Largest allowed `M = ⌈3N/2⌉` per component (default 480).
    pub max_basis: usize,
    /// Hermite scale σ of the basis `σ^{-1/2} ψ_n((x − center)/σ)`; `None`: automatic
    /// (for (pot2) `σ = |β|^{-1/2}`, `β = α/cos ω₀`; for a general potential a growth fit of
    /// λ_min(U) refined by minimising the sum of the lowest Ritz values, which are upper
    /// bounds of the true eigenvalues).
    pub sigma: Option<f64>,
    /// Centre of the basis (general route only; default 0).
    pub center: f64,
    /// Tolerance: each level must have `error ≤ tol · max(1, |λ|)` (default 1e-11).
    pub tol: f64,
    /// Extra Gauss–Hermite nodes: `Q = 2M + extra_nodes` (general route only; default 32).
    pub extra_nodes: usize,
}

impl Default for GalerkinOptions {
    fn default() -> Self {
        Self {
            n_basis: None,
            max_basis: 480,
            sigma: None,
            center: 0.0,
            tol: 1e-11,
            extra_nodes: 32,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Public entry points
// ---------------------------------------------------------------------------------------------

/// The lowest `count` levels of the exotic oscillator (pot2), computed in the rotated frame
/// (see the module documentation) with [`GalerkinOptions::default`]. The paper's values are
/// `2nα`, each of multiplicity 2 (disc).
pub fn oscillator_levels(
    osc: &ExoticOscillator,
    count: usize,
) -> Result<Vec<Level>, DiscreteError> {
    oscillator_levels_with(osc, count, &GalerkinOptions::default())
}

/// [`oscillator_levels`] with explicit options (`center` and `extra_nodes` are unused: the
/// rotated-frame matrix is exact).
pub fn oscillator_levels_with(
    osc: &ExoticOscillator,
    count: usize,
    opts: &GalerkinOptions,
) -> Result<Vec<Level>, DiscreteError> {
    Ok(oscillator_converged(osc, count, opts)?.0.levels)
}

/// The converged rotated-frame problem of (pot2) and its Hermite scale σ.
fn oscillator_converged(
    osc: &ExoticOscillator,
    count: usize,
    opts: &GalerkinOptions,
) -> Result<(Converged, f64), DiscreteError> {
    check_finite("alpha", osc.alpha)?;
    check_finite("k", osc.k)?;
    check_finite("omega0", osc.omega0)?;
    check_finite("omega1", osc.omega1)?;
    if osc.alpha == 0.0 {
        return Err(DiscreteError::InvalidParameter {
            name: "alpha",
            value: osc.alpha,
            reason: "α = 0 is the periodic (pseudo-Mathieu) case, not a confining oscillator",
        });
    }
    if osc.omega0.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(DiscreteError::InvalidParameter {
            name: "omega0",
            value: osc.omega0,
            reason: "(pot2) needs |ω₀| < π/2",
        });
    }
    let beta = osc.alpha / osc.omega0.cos();
    let sigma = match opts.sigma {
        Some(s) => s,
        None => 1.0 / beta.abs().sqrt(),
    };
    check_common(count, opts, sigma)?;
    let conv = adaptive(count, 2, opts, |m| Ok(rotated_frame_matrix(osc, sigma, m)))?;
    Ok((conv, sigma))
}

/// " at x = …" for a sampled point, nothing when there is none (NaN: the potential's flags,
/// or the assembled matrix).
fn at_point(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        format!(" at x = {x}")
    }
}

/// The lowest `count` levels of `−D² + U(x)` for a real symmetric confining potential,
/// by Hermite–Galerkin with Gauss–Hermite quadrature of the potential (module docs).
///
/// Refuses potentials that are not real symmetric ([`DiscreteError::NotRealSymmetric`]) or
/// not confining ([`DiscreteError::NotConfining`]).
pub fn galerkin_levels(
    u: &dyn Potential,
    count: usize,
    opts: &GalerkinOptions,
) -> Result<Vec<Level>, DiscreteError> {
    Ok(galerkin_converged(u, count, opts)?.0.levels)
}

/// The converged Galerkin problem of [`galerkin_levels`] and its Hermite scale σ.
fn galerkin_converged(
    u: &dyn Potential,
    count: usize,
    opts: &GalerkinOptions,
) -> Result<(Converged, f64), DiscreteError> {
    let d = u.dim();
    if d == 0 {
        return Err(DiscreteError::InvalidParameter {
            name: "dim",
            value: 0.0,
            reason: "the potential must have dimension d ≥ 1",
        });
    }
    crate::spectral::potential::check_dimension(u)?;
    if !u.is_real() || !u.is_symmetric() {
        return Err(DiscreteError::NotRealSymmetric { x: f64::NAN });
    }
    check_finite("center", opts.center)?;
    if let Some(s) = opts.sigma {
        check_common(count, opts, s)?;
    } else {
        check_common(count, opts, 1.0)?;
    }
    let sigma0 = check_confining(u, opts.center)?;
    let n0 = initial_n(count, opts);
    let sigma = match opts.sigma {
        Some(s) => s,
        None => optimise_sigma(u, count, n0, sigma0, opts)?,
    };
    let conv = adaptive(count, d, opts, |m| {
        let rule = gauss_hermite(2 * m + opts.extra_nodes);
        quadrature_matrix(u, sigma, opts.center, m, &rule)
    })?;
    Ok((conv, sigma))
}

/// The smallest eigenvalue of the symmetric part of `Re U(x)`, the quantity whose growth at
/// |x| → ∞ defines a confining potential.
pub fn lambda_min(u: &dyn Potential, x: f64) -> Result<f64, DiscreteError> {
    let d = u.dim();
    let mut buf = CMat::zeros(d, d);
    u.eval_into(x, &mut buf);
    let m = real_symmetric(&buf, x)?;
    Ok(lowest_eigenvalues(m, 1)[0])
}

// ---------------------------------------------------------------------------------------------
// Validation
// ---------------------------------------------------------------------------------------------

fn check_finite(name: &'static str, v: f64) -> Result<(), DiscreteError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(DiscreteError::InvalidParameter {
            name,
            value: v,
            reason: "must be finite",
        })
    }
}

fn check_common(count: usize, opts: &GalerkinOptions, sigma: f64) -> Result<(), DiscreteError> {
    if count == 0 {
        return Err(DiscreteError::ZeroCount);
    }
    if !(sigma.is_finite() && sigma > 0.0) {
        return Err(DiscreteError::InvalidParameter {
            name: "sigma",
            value: sigma,
            reason: "the Hermite scale must be finite and positive",
        });
    }
    if !(opts.tol.is_finite() && opts.tol > 0.0) {
        return Err(DiscreteError::InvalidParameter {
            name: "tol",
            value: opts.tol,
            reason: "must be finite and positive",
        });
    }
    let n0 = initial_n(count, opts);
    if opts.n_basis.is_none() && opts.max_basis < n0 + n0.div_ceil(2) {
        // the largest count whose initial basis 2·count + 40 fits: 1.5·(2c + 40) ≤ max_basis
        let max_count = (opts.max_basis * 2 / 3).saturating_sub(40) / 2;
        return Err(DiscreteError::TooManyLevels {
            count,
            max_count,
            max_basis: opts.max_basis,
        });
    }
    if n0 < 2 || opts.max_basis < n0 + n0.div_ceil(2) {
        return Err(DiscreteError::InvalidParameter {
            name: "max_basis",
            value: opts.max_basis as f64,
            reason: "must be at least ⌈3N/2⌉ for the initial basis size N ≥ 2",
        });
    }
    Ok(())
}

fn initial_n(count: usize, opts: &GalerkinOptions) -> usize {
    opts.n_basis
        .unwrap_or_else(|| count.saturating_mul(2).saturating_add(40))
}

/// Real symmetric matrix from a sampled potential, refusing complex or non-symmetric values.
fn real_symmetric(u: &CMat, x: f64) -> Result<DMatrix<f64>, DiscreteError> {
    let d = u.nrows();
    let mut scale = 0.0f64;
    for z in u.iter() {
        if !(z.re.is_finite() && z.im.is_finite()) {
            return Err(DiscreteError::NonFinite { x });
        }
        scale = scale.max(z.norm());
    }
    let tol = 1e-12 * scale.max(1.0);
    let mut m = DMatrix::zeros(d, d);
    for i in 0..d {
        for j in 0..d {
            let (a, b) = (u[(i, j)], u[(j, i)]);
            if a.im.abs() > tol || (a.re - b.re).abs() > tol {
                return Err(DiscreteError::NotRealSymmetric { x });
            }
            m[(i, j)] = 0.5 * (a.re + b.re);
        }
    }
    Ok(m)
}

/// Confinement test and a first guess of the Hermite scale.
///
/// λ_min(U) is sampled at `center ± 2^j`, j = 7…10 (far beyond the O(1) length scales of the
/// paper's potentials); the minimum over ± must be positive at 2¹⁰ and strictly increasing
/// along the samples, else the potential is refused. A power-law fit `λ_min ≈ c|x|^p` from
/// the last two samples gives the natural length `σ₀ = c^{-1/(p+2)}` (balance of `σ⁻²` and
/// `cσ^p`; `α^{-1/2}` for `α²x²`).
fn check_confining(u: &dyn Potential, center: f64) -> Result<f64, DiscreteError> {
    // Also check realness/symmetry at the origin of the basis.
    lambda_min(u, center)?;
    let mut prev: Option<(f64, f64)> = None;
    let mut last = (0.0, 0.0);
    for j in 7..=10 {
        let r = f64::powi(2.0, j);
        let m = lambda_min(u, center + r)?.min(lambda_min(u, center - r)?);
        if let Some((_, pm)) = prev {
            if m.is_nan() || m <= pm {
                return Err(DiscreteError::NotConfining {
                    x: center + r,
                    lambda_min: m,
                    previous: pm,
                });
            }
        }
        prev = Some((r, m));
        if j == 9 {
            last.0 = m;
        }
        last.1 = m;
    }
    let (m9, m10) = last;
    if m10.is_nan() || m10 <= 0.0 {
        return Err(DiscreteError::NotConfining {
            x: center + 1024.0,
            lambda_min: m10,
            previous: m9,
        });
    }
    let mut sigma0 = 1.0;
    if m9 > 0.0 {
        let p = (m10 / m9).log2();
        let c = m10 / 1024f64.powf(p);
        let s = c.powf(-1.0 / (p + 2.0));
        if p > 0.0 && p < 20.0 && s.is_finite() && s > 0.0 {
            sigma0 = s.clamp(1e-3, 1e3);
        }
    }
    Ok(sigma0)
}

// ---------------------------------------------------------------------------------------------
// Matrices
// ---------------------------------------------------------------------------------------------

/// Galerkin matrix of the rotated-frame operator `M = −D² + (βx + kσ₃)² − α − γ(xD + Dx)J`
/// in the basis `σ^{-1/2}ψ_n(x/σ) e_c`, index `2n + c`, `n < m`; exact (ladder algebra).
fn rotated_frame_matrix(osc: &ExoticOscillator, sigma: f64, m: usize) -> DMatrix<f64> {
    let (alpha, k) = (osc.alpha, osc.k);
    let beta = alpha / osc.omega0.cos();
    let gamma = osc.gamma();
    let h = 0.5 / (sigma * sigma); // −D² = h(2n+1) − h√((n+1)(n+2)) [n, n±2]
    let q = 0.5 * beta * beta * sigma * sigma; // β²x² = q(2n+1) + q√(..) [n, n±2]
    let lin = std::f64::consts::SQRT_2 * beta * k * sigma; // 2βkx: lin·√(n+1) [n, n±1]
    let dim = 2 * m;
    let mut a = DMatrix::<f64>::zeros(dim, dim);
    for n in 0..m {
        let nf = n as f64;
        for c in 0..2 {
            let s3 = if c == 0 { 1.0 } else { -1.0 };
            let i = 2 * n + c;
            a[(i, i)] = (h + q) * (2.0 * nf + 1.0) + k * k - alpha;
            if n + 1 < m {
                let v = s3 * lin * (nf + 1.0).sqrt();
                let j = 2 * (n + 1) + c;
                a[(i, j)] = v;
                a[(j, i)] = v;
            }
            if n + 2 < m {
                let v = (q - h) * ((nf + 1.0) * (nf + 2.0)).sqrt();
                let j = 2 * (n + 2) + c;
                a[(i, j)] = v;
                a[(j, i)] = v;
            }
        }
        if n + 2 < m {
            // −γ (a² − a†²) ⊗ J: ⟨n|a²|n+2⟩ = √((n+1)(n+2)), J₀₁ = −1, J₁₀ = 1.
            let v = gamma * ((nf + 1.0) * (nf + 2.0)).sqrt();
            let (n0, n2) = (2 * n, 2 * (n + 2));
            a[(n0, n2 + 1)] = v; // (n,0),(n+2,1)
            a[(n2 + 1, n0)] = v;
            a[(n2, n0 + 1)] = -v; // (n+2,0),(n,1)
            a[(n0 + 1, n2)] = -v;
        }
    }
    a
}

/// Galerkin matrix of `−D² + U` in the basis `σ^{-1/2}ψ_n((x − x₀)/σ) e_c`, index `n·d + c`,
/// `n < m`: kinetic part exact, potential by `q`-node Gauss–Hermite quadrature.
fn quadrature_matrix(
    u: &dyn Potential,
    sigma: f64,
    center: f64,
    m: usize,
    rule: &(Vec<f64>, Vec<f64>),
) -> Result<DMatrix<f64>, DiscreteError> {
    let d = u.dim();
    let (nodes, weights) = rule;
    let q = nodes.len();
    // Ψ[j, n] = ψ_n(ξ_j) √W_j
    let mut psi = DMatrix::<f64>::zeros(q, m);
    let mut vals = vec![0.0; m];
    for (j, (&xi, &w)) in nodes.iter().zip(weights).enumerate() {
        hermite_functions(xi, &mut vals);
        let sw = w.sqrt();
        for n in 0..m {
            psi[(j, n)] = vals[n] * sw;
        }
    }
    // Potential samples.
    let mut samples = vec![DMatrix::<f64>::zeros(d, d); q];
    let mut buf = CMat::zeros(d, d);
    for (j, &xi) in nodes.iter().enumerate() {
        let x = center + sigma * xi;
        u.eval_into(x, &mut buf);
        samples[j] = real_symmetric(&buf, x)?;
    }
    let dim = m * d;
    let mut a = DMatrix::<f64>::zeros(dim, dim);
    let mut scaled = DMatrix::<f64>::zeros(q, m);
    for c in 0..d {
        for c2 in c..d {
            for j in 0..q {
                let s = samples[j][(c, c2)];
                for n in 0..m {
                    scaled[(j, n)] = psi[(j, n)] * s;
                }
            }
            let block = psi.transpose() * &scaled;
            for n in 0..m {
                for n2 in 0..m {
                    let v = 0.5 * (block[(n, n2)] + block[(n2, n)]);
                    a[(n * d + c, n2 * d + c2)] = v;
                    a[(n2 * d + c2, n * d + c)] = v;
                }
            }
        }
    }
    let h = 0.5 / (sigma * sigma);
    for n in 0..m {
        let nf = n as f64;
        for c in 0..d {
            let i = n * d + c;
            a[(i, i)] += h * (2.0 * nf + 1.0);
            if n + 2 < m {
                let j = (n + 2) * d + c;
                let v = -h * ((nf + 1.0) * (nf + 2.0)).sqrt();
                a[(i, j)] += v;
                a[(j, i)] += v;
            }
        }
    }
    Ok(a)
}

/// Picks σ near `sigma0` minimising the sum of the lowest `d·count + d` Ritz values at
/// basis size `n` (Rayleigh–Ritz: with exact integrals each is an upper bound of the true
/// eigenvalue, so a smaller sum is a better basis). Quadrature can break that bound (a chirp
/// such as R(χ) of (pot2) needs more nodes the wider the basis), so each σ is evaluated
/// with `3n + extra` and `5n + extra` nodes and counts as infeasible when the two sums differ
/// by more than `1e-6 Σ max(1, |λ_i|)`. Search: a grid of 21 points in ln σ over
/// `[σ₀/3, 3σ₀]`, then 12 golden-section steps around the best feasible point; `σ₀` itself
/// when no point is feasible.
fn optimise_sigma(
    u: &dyn Potential,
    count: usize,
    n: usize,
    sigma0: f64,
    opts: &GalerkinOptions,
) -> Result<f64, DiscreteError> {
    let d = u.dim();
    let k = (d * count + d).min(d * n);
    let r1 = gauss_hermite(3 * n + opts.extra_nodes);
    let r2 = gauss_hermite(5 * n + opts.extra_nodes);
    let f = |t: f64| -> Result<f64, DiscreteError> {
        let a1 = lowest_eigenvalues(quadrature_matrix(u, t.exp(), opts.center, n, &r1)?, k);
        let a2 = lowest_eigenvalues(quadrature_matrix(u, t.exp(), opts.center, n, &r2)?, k);
        let (s1, s2): (f64, f64) = (a1.iter().sum(), a2.iter().sum());
        let scale: f64 = a2.iter().map(|v| v.abs().max(1.0)).sum();
        Ok(if (s1 - s2).abs() <= 1e-6 * scale && s2.is_finite() {
            s2
        } else {
            f64::INFINITY
        })
    };
    let t0 = sigma0.ln();
    let w = 3f64.ln();
    let steps = 20;
    let h = 2.0 * w / steps as f64;
    let mut best = (f64::INFINITY, t0);
    for i in 0..=steps {
        let t = t0 - w + h * i as f64;
        let v = f(t)?;
        if v < best.0 {
            best = (v, t);
        }
    }
    if !best.0.is_finite() {
        return Ok(sigma0);
    }
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (best.1 - h, best.1 + h);
    let mut x1 = hi - g * (hi - lo);
    let mut x2 = lo + g * (hi - lo);
    let (mut f1, mut f2) = (f(x1)?, f(x2)?);
    for _ in 0..12 {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = f(x1)?;
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = f(x2)?;
        }
    }
    let (fb, tb) = if f1 <= f2 { (f1, x1) } else { (f2, x2) };
    Ok(if fb <= best.0 { tb } else { best.1 }.exp())
}

// ---------------------------------------------------------------------------------------------
// Convergence loop and clustering
// ---------------------------------------------------------------------------------------------

/// A converged Galerkin problem: the levels, and the larger matrix they come from with its
/// number of basis functions per component (its eigenvectors are the eigenfunctions'
/// coefficients, index `n·d + c`).
struct Converged {
    levels: Vec<Level>,
    matrix: DMatrix<f64>,
    m: usize,
}

fn adaptive<F>(
    count: usize,
    d: usize,
    opts: &GalerkinOptions,
    mut build: F,
) -> Result<Converged, DiscreteError>
where
    F: FnMut(usize) -> Result<DMatrix<f64>, DiscreteError>,
{
    let mut n = initial_n(count, opts);
    let k = d * count + 1;
    loop {
        let m = n + n.div_ceil(2);
        let big = build(m)?;
        let small = build(n)?;
        if big.iter().chain(small.iter()).any(|v| !v.is_finite()) {
            return Err(DiscreteError::NonFinite { x: f64::NAN });
        }
        let kk = k.min(n * d);
        let norm = gershgorin_norm(&big);
        let ls = lowest_eigenvalues(small, kk);
        let lb = lowest_eigenvalues(big.clone(), kk);
        let floor = ROUNDING_FLOOR_FACTOR * f64::EPSILON * norm;
        let errs: Vec<f64> = ls
            .iter()
            .zip(&lb)
            .map(|(a, b)| (a - b).abs() + floor)
            .collect();
        let levels = cluster(&lb, &errs);
        // Need `count` complete levels (followed by another eigenvalue), each with
        // multiplicity ≤ d and error within tolerance.
        let complete = levels.len() > count;
        let mut bad: Option<(usize, Level)> = None;
        if complete {
            for (i, l) in levels.iter().take(count).enumerate() {
                if l.multiplicity > d || l.error > opts.tol * l.lambda.abs().max(1.0) {
                    bad = Some((i, *l));
                    break;
                }
            }
            if bad.is_none() {
                return Ok(Converged {
                    levels: levels[..count].to_vec(),
                    matrix: big,
                    m,
                });
            }
        }
        let next = n + n.div_ceil(2);
        if next + next.div_ceil(2) > opts.max_basis {
            let (level, l) = bad.unwrap_or((
                levels.len().saturating_sub(1),
                levels.last().copied().unwrap_or(Level {
                    lambda: f64::NAN,
                    multiplicity: 0,
                    error: f64::INFINITY,
                }),
            ));
            return Err(DiscreteError::NotConverged {
                level,
                lambda: l.lambda,
                error: l.error,
                tol: opts.tol * l.lambda.abs().max(1.0),
                n_basis: m,
            });
        }
        n = next;
    }
}

/// Groups sorted eigenvalues `lam` with errors `err` into levels (module docs).
fn cluster(lam: &[f64], err: &[f64]) -> Vec<Level> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < lam.len() {
        let mut j = i + 1;
        while j < lam.len() && (lam[j] - lam[j - 1]).abs() <= err[j] + err[j - 1] {
            j += 1;
        }
        let members = &lam[i..j];
        let mean = members.iter().sum::<f64>() / members.len() as f64;
        let spread = members[members.len() - 1] - members[0];
        let emax = err[i..j].iter().cloned().fold(0.0, crate::linalg::nan_max);
        out.push(Level {
            lambda: mean,
            multiplicity: j - i,
            error: emax + spread,
        });
        i = j;
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Linear algebra: lowest eigenvalues by tridiagonalisation and Sturm bisection
// ---------------------------------------------------------------------------------------------

fn gershgorin_norm(a: &DMatrix<f64>) -> f64 {
    a.row_iter()
        .map(|r| r.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// The `k` smallest eigenvalues (ascending) of the real symmetric matrix `a` (n ≥ 1).
fn lowest_eigenvalues(a: DMatrix<f64>, k: usize) -> Vec<f64> {
    let n = a.nrows();
    if n == 1 {
        return vec![a[(0, 0)]];
    }
    let (diag, off) = SymmetricTridiagonal::new(a).unpack_tridiagonal();
    tridiag_lowest(diag.as_slice(), off.as_slice(), k.min(n))
}

/// Number of eigenvalues `< x` of the symmetric tridiagonal matrix (diag `d`, off `e`).
fn sturm_count(d: &[f64], e: &[f64], x: f64) -> usize {
    let mut count = 0;
    let mut q = 1.0;
    let tiny = f64::MIN_POSITIVE / f64::EPSILON;
    for i in 0..d.len() {
        let e2 = if i == 0 { 0.0 } else { e[i - 1] * e[i - 1] };
        q = d[i] - x - if i == 0 { 0.0 } else { e2 / q };
        if q == 0.0 {
            q = -tiny;
        }
        if q < 0.0 {
            count += 1;
        }
    }
    count
}

/// The `k` smallest eigenvalues of a symmetric tridiagonal matrix, by bisection.
fn tridiag_lowest(d: &[f64], e: &[f64], k: usize) -> Vec<f64> {
    let n = d.len();
    let mut lo0 = f64::INFINITY;
    let mut hi0 = f64::NEG_INFINITY;
    for i in 0..n {
        let r = if i > 0 { e[i - 1].abs() } else { 0.0 } + if i + 1 < n { e[i].abs() } else { 0.0 };
        lo0 = lo0.min(d[i] - r);
        hi0 = hi0.max(d[i] + r);
    }
    let scale = lo0.abs().max(hi0.abs()).max(f64::MIN_POSITIVE);
    lo0 -= 2.0 * f64::EPSILON * scale;
    hi0 += 2.0 * f64::EPSILON * scale;
    let mut out = Vec::with_capacity(k);
    let mut lo_start = lo0;
    for i in 0..k {
        // find x with count(x) ≤ i < count(x') : the (i+1)-th eigenvalue in [lo, hi]
        let (mut lo, mut hi) = (lo_start, hi0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if hi - lo <= 2.0 * f64::EPSILON * (lo.abs().max(hi.abs())) {
                break;
            }
            if sturm_count(d, e, mid) > i {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let v = 0.5 * (lo + hi);
        out.push(v);
        lo_start = lo;
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Hermite functions and Gauss–Hermite quadrature
// ---------------------------------------------------------------------------------------------

/// Normalised Hermite functions `ψ_n(x) = (2ⁿ n! √π)^{-1/2} H_n(x) e^{−x²/2}`, n < out.len(),
/// by the stable three-term recurrence `ψ_{n+1} = √(2/(n+1)) x ψ_n − √(n/(n+1)) ψ_{n−1}`,
/// carried with a running exponent so that large |x| neither underflows nor overflows.
fn hermite_functions(x: f64, out: &mut [f64]) {
    let big = 1e150;
    let mut log_scale = -0.5 * x * x - 0.25 * std::f64::consts::PI.ln();
    let (mut pm, mut p) = (0.0f64, 1.0f64);
    for (n, o) in out.iter_mut().enumerate() {
        *o = p * log_scale.exp();
        let nf = n as f64;
        let next = (2.0 / (nf + 1.0)).sqrt() * x * p - (nf / (nf + 1.0)).sqrt() * pm;
        pm = p;
        p = next;
        if p.abs() > big {
            p /= big;
            pm /= big;
            log_scale += big.ln();
        }
    }
}

/// `ψ_{q−1}(x)` and `ψ_q(x)`, each as (mantissa, common log-scale).
fn hermite_pair(x: f64, q: usize) -> (f64, f64, f64) {
    let big = 1e150;
    let mut log_scale = -0.5 * x * x - 0.25 * std::f64::consts::PI.ln();
    let (mut pm, mut p) = (0.0f64, 1.0f64);
    for n in 0..q {
        let nf = n as f64;
        let next = (2.0 / (nf + 1.0)).sqrt() * x * p - (nf / (nf + 1.0)).sqrt() * pm;
        pm = p;
        p = next;
        if p.abs() > big {
            p /= big;
            pm /= big;
            log_scale += big.ln();
        }
    }
    (pm, p, log_scale)
}

/// Gauss–Hermite nodes `ξ_j` (roots of `H_q`) and the weights `W_j = w_j e^{ξ_j²}` for
/// integrands written with Hermite functions: `∫ f(ξ) dξ ≈ Σ W_j f(ξ_j)`, exact for
/// `f = e^{−ξ²}·(polynomial of degree ≤ 2q − 1)`. Nodes: eigenvalues of the Jacobi matrix
/// (Golub–Welsch, by bisection) polished by Newton on ψ_q; `W_j = 1/(q ψ_{q−1}(ξ_j)²)`.
fn gauss_hermite(q: usize) -> (Vec<f64>, Vec<f64>) {
    let d = vec![0.0; q];
    let e: Vec<f64> = (1..q).map(|k| (k as f64 / 2.0).sqrt()).collect();
    let mut nodes = tridiag_lowest(&d, &e, q);
    // symmetrise and polish
    for j in 0..q / 2 {
        let v = 0.5 * (nodes[q - 1 - j] - nodes[j]);
        nodes[j] = -v;
        nodes[q - 1 - j] = v;
    }
    if q % 2 == 1 {
        nodes[q / 2] = 0.0;
    }
    let qf = q as f64;
    let mut weights = vec![0.0; q];
    for j in 0..q {
        let mut x = nodes[j];
        if x != 0.0 {
            for _ in 0..2 {
                let (pm, p, _) = hermite_pair(x, q);
                let dp = (2.0 * qf).sqrt() * pm - x * p;
                if dp != 0.0 {
                    x -= p / dp;
                }
            }
        }
        nodes[j] = x;
        let (pm, _, ls) = hermite_pair(x, q);
        // ψ_{q−1} = pm·e^{ls}; W = e^{−2 ls}/(q pm²)
        weights[j] = (-2.0 * ls).exp() / (qf * pm * pm);
    }
    (nodes, weights)
}

/// The discrete levels of a confining potential given as a problem's potential: the exact
/// banded method for the exotic oscillator (pot2) ([`oscillator_levels`]), Hermite–Galerkin
/// with Gauss–Hermite quadrature otherwise ([`galerkin_levels`]). Returns the levels and the
/// method in words.
pub fn levels(
    spec: &crate::system::PotentialSpec,
    count: usize,
) -> Result<(Vec<Level>, &'static str), DiscreteError> {
    let (levels, method) = match &spec.oscillator {
        Some(osc) => (
            oscillator_levels(osc, count)?,
            "Hermite–Galerkin in the rotated frame (exact banded matrix)",
        ),
        None => (
            galerkin_levels(spec.potential.as_ref(), count, &GalerkinOptions::default())?,
            "Hermite–Galerkin with Gauss–Hermite quadrature",
        ),
    };
    // a level or its error bound that overflowed is no answer
    if let Some((level, l)) = levels
        .iter()
        .enumerate()
        .find(|(_, l)| !(l.lambda.is_finite() && l.error.is_finite()))
    {
        return Err(DiscreteError::NonFiniteLevel {
            level,
            value: if l.lambda.is_finite() {
                l.error
            } else {
                l.lambda
            },
        });
    }
    Ok((levels, method))
}

/// One eigenfunction of `L = −D² + U(x)`, sampled: `components[c][i]` is its component `c`
/// at the `i`-th sample point, normalised to `∫ Σ_c ψ_c² dx = 1` (the sign fixed by the
/// largest Galerkin coefficient, which is made positive).
#[derive(Debug, Clone, PartialEq)]
pub struct Eigenfunction {
    /// Index of its level in [`Eigenfunctions::levels`].
    pub level: usize,
    /// Its Ritz value (a member of the level, within the level's error of it).
    pub lambda: f64,
    /// The d components at the sample points.
    pub components: Vec<Vec<f64>>,
}

/// The lowest levels with their eigenfunctions ([`eigenfunctions`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Eigenfunctions {
    /// The levels, as [`levels`] gives them.
    pub levels: Vec<Level>,
    /// The sample points.
    pub xs: Vec<f64>,
    /// The eigenfunctions in ascending order of λ: a level of multiplicity m contributes m
    /// orthonormal functions (one basis of its eigenspace, which is not unique).
    pub functions: Vec<Eigenfunction>,
}

/// The lowest `count` levels of a problem's confining potential, as [`levels`], with their
/// eigenfunctions sampled at `xs`: the Ritz vectors of the converged Galerkin matrix summed
/// against the Hermite functions (for the exotic oscillator (pot2) in the rotated frame, then
/// turned back by `Rot(χ/2)`, `χ = γx² + ω₁ − ω₀`; see the module documentation).
pub fn eigenfunctions(
    spec: &crate::system::PotentialSpec,
    count: usize,
    xs: &[f64],
) -> Result<Eigenfunctions, DiscreteError> {
    if let Some(&x) = xs.iter().find(|x| !x.is_finite()) {
        return Err(DiscreteError::InvalidParameter {
            name: "x",
            value: x,
            reason: "sample points must be finite",
        });
    }
    let opts = GalerkinOptions::default();
    let (conv, sigma, center, d) = match &spec.oscillator {
        Some(osc) => {
            let (c, s) = oscillator_converged(osc, count, &opts)?;
            (c, s, 0.0, 2)
        }
        None => {
            let u = spec.potential.as_ref();
            let (c, s) = galerkin_converged(u, count, &opts)?;
            (c, s, opts.center, u.dim())
        }
    };
    let total: usize = conv.levels.iter().map(|l| l.multiplicity).sum();
    let eig = nalgebra::linalg::SymmetricEigen::new(conv.matrix);
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let m = conv.m;
    let mut basis = vec![0.0; m];
    let norm = sigma.sqrt().recip();
    // Hermite functions at every sample point, once
    let table: Vec<Vec<f64>> = xs
        .iter()
        .map(|&x| {
            hermite_functions((x - center) / sigma, &mut basis);
            basis.iter().map(|v| v * norm).collect()
        })
        .collect();
    let mut functions = Vec::with_capacity(total);
    let mut level = 0;
    let mut left = conv.levels.first().map_or(0, |l| l.multiplicity);
    for &k in order.iter().take(total) {
        while left == 0 {
            level += 1;
            left = conv.levels[level].multiplicity;
        }
        left -= 1;
        let v = eig.eigenvectors.column(k);
        let big = v
            .iter()
            .fold(0.0f64, |b, c| if c.abs() > b.abs() { *c } else { b });
        let sign = if big < 0.0 { -1.0 } else { 1.0 };
        let mut components = vec![vec![0.0; xs.len()]; d];
        for (i, row) in table.iter().enumerate() {
            for (c, comp) in components.iter_mut().enumerate() {
                comp[i] = sign * (0..m).map(|n| v[n * d + c] * row[n]).sum::<f64>();
            }
            if let Some(osc) = &spec.oscillator {
                let x = xs[i];
                let half = 0.5 * (osc.gamma() * x * x + osc.omega1 - osc.omega0);
                let (s, c) = half.sin_cos();
                let (a, b) = (components[0][i], components[1][i]);
                components[0][i] = c * a - s * b;
                components[1][i] = s * a + c * b;
            }
        }
        functions.push(Eigenfunction {
            level,
            lambda: eig.eigenvalues[k],
            components,
        });
    }
    Ok(Eigenfunctions {
        levels: conv.levels,
        xs: xs.to_vec(),
        functions,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_hermite_orthonormality() {
        for &q in &[5usize, 40, 301] {
            let (x, w) = gauss_hermite(q);
            let mut vals = vec![0.0; q];
            let mut g = DMatrix::<f64>::zeros(q, q);
            for j in 0..q {
                hermite_functions(x[j], &mut vals);
                for m in 0..q {
                    for n in 0..q {
                        g[(m, n)] += w[j] * vals[m] * vals[n];
                    }
                }
            }
            let err = (g - DMatrix::<f64>::identity(q, q)).amax();
            assert!(err < 1e-12, "q = {q}: {err}");
        }
    }

    #[test]
    fn sturm_bisection_matches_known_spectrum() {
        // tridiag(−1, 2, −1) of size n: 2 − 2cos(kπ/(n+1)).
        let n = 50;
        let d = vec![2.0; n];
        let e = vec![-1.0; n - 1];
        let l = tridiag_lowest(&d, &e, n);
        for (k, v) in l.iter().enumerate() {
            let ex = 2.0 - 2.0 * ((k + 1) as f64 * std::f64::consts::PI / (n + 1) as f64).cos();
            assert!((v - ex).abs() < 1e-14, "{k}: {v} vs {ex}");
        }
    }

    /// The rotated-frame identity L Rot(χ/2) φ = Rot(χ/2) M φ, checked by finite differences
    /// on φ = e^{−x²/2}(1 + x, x²).
    #[test]
    fn rotated_frame_identity() {
        let osc = ExoticOscillator {
            alpha: 1.3,
            k: 0.7,
            omega0: 0.6,
            omega1: 0.4,
        };
        let (a, k, g) = (osc.alpha, osc.k, osc.gamma());
        let beta = a / osc.omega0.cos();
        let delta = osc.omega1 - osc.omega0;
        let phi = |x: f64| {
            let e = (-0.5 * x * x).exp();
            [e * (1.0 + x), e * x * x]
        };
        let dphi = |x: f64| {
            let e = (-0.5 * x * x).exp();
            [e * (1.0 - x - x * x), e * (2.0 * x - x * x * x)]
        };
        let d2phi = |x: f64| {
            let e = (-0.5 * x * x).exp();
            // (1 − x − x²)' − x(1 − x − x²) ; (2x − x³)' − x(2x − x³)
            [
                e * (-1.0 - 2.0 * x - x + x * x + x * x * x),
                e * (2.0 - 3.0 * x * x - 2.0 * x * x + x.powi(4)),
            ]
        };
        let rot = |t: f64, v: [f64; 2]| {
            let (s, c) = t.sin_cos();
            [c * v[0] - s * v[1], s * v[0] + c * v[1]]
        };
        let psi = |x: f64| rot(0.5 * (g * x * x + delta), phi(x));
        for &x in &[-1.7, -0.3, 0.0, 0.8, 2.1] {
            let hh = 1e-3;
            let (p0, pp, pm) = (psi(x), psi(x + hh), psi(x - hh));
            let u = osc.eval(x);
            let mut lpsi = [0.0; 2];
            for i in 0..2 {
                lpsi[i] = -(pp[i] - 2.0 * p0[i] + pm[i]) / (hh * hh);
                for j in 0..2 {
                    lpsi[i] += u[(i, j)].re * p0[j];
                }
            }
            // M φ = −φ'' + ((βx + kσ₃)² − α)φ − γ(2x φ' + φ) J
            let (f, df, d2f) = (phi(x), dphi(x), d2phi(x));
            let w = [2.0 * x * df[0] + f[0], 2.0 * x * df[1] + f[1]];
            let jw = [-w[1], w[0]];
            let mphi = [
                -d2f[0] + ((beta * x + k).powi(2) - a) * f[0] - g * jw[0],
                -d2f[1] + ((beta * x - k).powi(2) - a) * f[1] - g * jw[1],
            ];
            let rhs = rot(0.5 * (g * x * x + delta), mphi);
            for i in 0..2 {
                assert!(
                    (lpsi[i] - rhs[i]).abs() < 1e-5,
                    "x={x} i={i}: {} vs {}",
                    lpsi[i],
                    rhs[i]
                );
            }
        }
    }

    #[test]
    fn rotated_matrix_is_symmetric() {
        let osc = ExoticOscillator {
            alpha: 1.0,
            k: 3.0,
            omega0: 2f64.atan(),
            omega1: 0.0,
        };
        let a = rotated_frame_matrix(&osc, 0.7, 30);
        assert_eq!((&a - a.transpose()).amax(), 0.0);
    }
}

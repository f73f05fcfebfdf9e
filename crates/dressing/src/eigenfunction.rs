//! Eigenfunctions of `L = −D² + U`, `U = F² − F' + B` (ufb), along solutions of the chain
//! (fbtop) with α = 0: the Baker–Akhiezer function of the curve (specC), and the
//! Schrödinger equation itself, for checking one against the other.
//!
//! By Lemma 1, L commutes with `C⁻¹(D + F)`; a joint eigenfunction with `Lψ = λψ` and
//! `C⁻¹(D + F)ψ = μψ` solves the first-order system `ψ' = (μC − F)ψ = −𝓐ψ` with 𝓐 of (lax).
//! Differentiating, `(𝓛 + λ)ψ` obeys the same linear system (`𝓛' = [𝓛, 𝓐]`), so
//! `(𝓛(μ) + λ)ψ = 0` holds for all x once it holds at one point: start from a kernel vector
//! ([`kernel_vector`]) of `𝓛(μ) + λ` at a point (λ, μ) of the curve and integrate
//! ([`BakerAkhiezer`]). Then `ψ'' = ((μC − F)² − F')ψ` and `−ψ'' + Uψ = −𝓛ψ = λψ`. For the
//! top (redtop) `C = J`, `F = Ω` this is `ψ' = (μJ − Ω)ψ` and (egfnorm):
//! `d|ψ|²/dx = (μ + μ̄) ψ*Jψ`, so ψ is bounded exactly when μ is imaginary. For the 2-D top
//! of Example 1 the curve has genus 1 and ψ is its elliptic Baker–Akhiezer function.
//!
//! [`ChainSchrodinger`] integrates `ψ'' = (U − λ)ψ` along the same chain, independently.

use crate::chain::{pack_into, Chain, ChainError, ChainState};
use crate::lax::{chain_potential, CVec, LaxMatrix};
use crate::ode::OdeSystem;
use num_complex::Complex64;

/// A unit vector of the kernel of `𝓛(μ) + λI` (the right singular vector of its smallest
/// singular value) and that singular value relative to the largest: near zero exactly when
/// (λ, μ) is on the curve (specC); NaN (with a zero vector) if the SVD fails.
pub fn kernel_vector(l: &LaxMatrix, lambda: Complex64, mu: Complex64) -> (CVec, f64) {
    let d = l.dim();
    let mut m = l.eval(mu);
    for i in 0..d {
        m[(i, i)] += lambda;
    }
    let svd = m.svd(false, true);
    let (mut k, mut smin) = (0, f64::INFINITY);
    for (i, &s) in svd.singular_values.iter().enumerate() {
        if s < smin {
            smin = s;
            k = i;
        }
    }
    let smax = svd.singular_values.max();
    // V* is returned whenever it is asked for; without it there is no kernel vector to give
    let Some(v_t) = svd.v_t else {
        return (CVec::zeros(d), f64::NAN);
    };
    let v = CVec::from_fn(d, |j, _| v_t[(k, j)].conj());
    (v, if smax > 0.0 { smin / smax } else { 0.0 })
}

/// `Ok` when a packed state has the length `expected`.
pub(crate) fn check_len(expected: usize, y: &[f64]) -> Result<(), ChainError> {
    if y.len() == expected {
        Ok(())
    } else {
        Err(ChainError::PackedLength {
            expected,
            got: y.len(),
        })
    }
}

fn pack_vector(v: &CVec, out: &mut Vec<f64>) {
    for z in v.iter() {
        out.push(z.re);
        out.push(z.im);
    }
}

fn unpack_vector(d: usize, y: &[f64]) -> CVec {
    CVec::from_fn(d, |i, _| Complex64::new(y[2 * i], y[2 * i + 1]))
}

fn write_vector(v: &CVec, out: &mut [f64]) {
    for (i, z) in v.iter().enumerate() {
        out[2 * i] = z.re;
        out[2 * i + 1] = z.im;
    }
}

/// The chain (fbtop) with the Baker–Akhiezer function: state (F, B, ψ) packed as
/// [`ChainState::pack`] followed by ψ's (re, im) pairs, `ψ' = (μC − F)ψ`.
#[derive(Debug)]
pub struct BakerAkhiezer {
    chain: Chain,
    mu: Complex64,
}

impl BakerAkhiezer {
    /// The system for the spectral parameter μ.
    pub fn new(chain: Chain, mu: Complex64) -> Self {
        BakerAkhiezer { chain, mu }
    }

    /// The size d.
    pub fn size(&self) -> usize {
        self.chain.dim()
    }

    /// The packed state.
    pub fn pack(s: &ChainState, psi: &CVec) -> Vec<f64> {
        let mut y = s.pack();
        pack_vector(psi, &mut y);
        y
    }

    /// The chain state and ψ of a packed state of length [`OdeSystem::dim`]
    /// ([`ChainError::PackedLength`] otherwise).
    pub fn try_unpack(&self, y: &[f64]) -> Result<(ChainState, CVec), ChainError> {
        check_len(self.dim(), y)?;
        Ok(self.unpack(y))
    }

    /// [`BakerAkhiezer::try_unpack`] for a state of the right length.
    pub(crate) fn unpack(&self, y: &[f64]) -> (ChainState, CVec) {
        let d = self.size();
        let n = 4 * d * d;
        (ChainState::unpack(d, &y[..n]), unpack_vector(d, &y[n..]))
    }
}

impl OdeSystem for BakerAkhiezer {
    fn dim(&self) -> usize {
        let d = self.size();
        4 * d * d + 2 * d
    }

    fn rhs(&mut self, _x: f64, y: &[f64], dy: &mut [f64]) {
        let d = self.size();
        let n = 2 * d * d;
        let (s, psi) = self.unpack(y);
        let ds = self.chain.derivative(&s);
        pack_into(&ds.f, &mut dy[..n]);
        pack_into(&ds.b, &mut dy[n..2 * n]);
        let dpsi = (self.chain.c() * self.mu - &s.f) * psi;
        write_vector(&dpsi, &mut dy[2 * n..]);
    }
}

/// The chain (fbtop) with a solution of the Schrödinger equation `ψ'' = (U − λ)ψ`,
/// `U = F² − F' + B`: state (F, B, ψ, ψ'), packed as [`ChainState::pack`] followed by ψ and
/// ψ' as (re, im) pairs.
#[derive(Debug)]
pub struct ChainSchrodinger {
    chain: Chain,
    lambda: Complex64,
}

impl ChainSchrodinger {
    /// The system at the spectral parameter λ.
    pub fn new(chain: Chain, lambda: Complex64) -> Self {
        ChainSchrodinger { chain, lambda }
    }

    /// The size d.
    pub fn size(&self) -> usize {
        self.chain.dim()
    }

    /// The packed state.
    pub fn pack(s: &ChainState, psi: &CVec, dpsi: &CVec) -> Vec<f64> {
        let mut y = s.pack();
        pack_vector(psi, &mut y);
        pack_vector(dpsi, &mut y);
        y
    }

    /// The chain state, ψ and ψ' of a packed state of length [`OdeSystem::dim`]
    /// ([`ChainError::PackedLength`] otherwise).
    pub fn try_unpack(&self, y: &[f64]) -> Result<(ChainState, CVec, CVec), ChainError> {
        check_len(self.dim(), y)?;
        Ok(self.unpack(y))
    }

    /// [`ChainSchrodinger::try_unpack`] for a state of the right length.
    pub(crate) fn unpack(&self, y: &[f64]) -> (ChainState, CVec, CVec) {
        let d = self.size();
        let n = 4 * d * d;
        (
            ChainState::unpack(d, &y[..n]),
            unpack_vector(d, &y[n..n + 2 * d]),
            unpack_vector(d, &y[n + 2 * d..]),
        )
    }
}

impl OdeSystem for ChainSchrodinger {
    fn dim(&self) -> usize {
        let d = self.size();
        4 * d * d + 4 * d
    }

    fn rhs(&mut self, _x: f64, y: &[f64], dy: &mut [f64]) {
        let d = self.size();
        let n = 2 * d * d;
        let (s, psi, dpsi) = self.unpack(y);
        let ds = self.chain.derivative(&s);
        pack_into(&ds.f, &mut dy[..n]);
        pack_into(&ds.b, &mut dy[n..2 * n]);
        let mut u = chain_potential(&s.f, &ds.f, &s.b);
        for i in 0..d {
            u[(i, i)] -= self.lambda;
        }
        write_vector(&dpsi, &mut dy[2 * n..2 * n + 2 * d]);
        write_vector(&(u * psi), &mut dy[2 * n + 2 * d..]);
    }
}

/// The right-hand side of (egfnorm) for the top: `(μ + μ̄) ψ*Jψ`, J the diagonal of C.
pub fn norm_growth(j: &[f64], mu: Complex64, psi: &CVec) -> f64 {
    2.0 * mu.re
        * j.iter()
            .zip(psi.iter())
            .map(|(jk, z)| jk * z.norm_sqr())
            .sum::<f64>()
}

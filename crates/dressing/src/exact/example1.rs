//! Example 1 of the paper: the top in a quadratic potential in two dimensions (2dtop), its
//! explicit solution (omega), the potentials (Utop), (Utoptil), the spectral curve (Spectop)
//! with the bands of cases A and B, and the four 3-D parameter sets of the figure
//! `fig:spec3dtop`.
//!
//! # The 2-D top
//!
//! With `F = Ω = [[0, ω], [−ω, 0]]`, `B = P = [[u, v], [v, −u]]`, `C = J = diag(J1, J2)` the
//! top (Bog2) becomes (2dtop)
//!
//! ```text
//! u' = −2ωv,   v' = 2ωu,   ω' = βv,   β = (J1 − J2)/(J1 + J2).
//! ```
//!
//! **Time scaling.** (Bog2) with d = 2 gives exactly (2dtop), with no extra factor: the
//! only entry of M = JΩ + ΩJ is `M12 = (J1 + J2)ω`, `[M, Ω] = 0`, `−[P, J]12 = (J1 − J2)v`,
//! so `ω' = βv`, and `P' = [P, Ω]` gives `u' = −2ωv`, `v' = 2ωu`. The time of (2dtop) is the
//! time of [`Top`] (checked in `tests/exact_example1.rs` against DOP853 runs of `Top`).
//! The pendulum of the text, `u = R cos q`, `v = R sin q`, has `q' = 2ω`.
//!
//! **Bracket and Hamiltonian** (errata E1, E14). (PB) as printed, `{ω, v} = −uv`, does not
//! generate (2dtop); `{ω, u} = v`, `{ω, v} = −u`, `{u, v} = 0` does, with the Casimir
//! `R² = u² + v²` and `H = ω² + βu` (the positive form; [`Top::hamiltonian`] is
//! `−(J1 + J2)(ω² + βu)`).
//!
//! **Solution** (Jac), (omega), erratum E5. With `H0 = ω0² + βu0 ≥ −|β|R`, `σ = sign β`
//! (σ = 1 for β = 0), `A² = |β|R + H0`:
//! - rotation, `H0 > |β|R`, `k² = 2|β|R/A² < 1`: `ω = s A dn(At + z0, k)` with `s = sign ω0`,
//!   `u = σR(sn² − cn²)`, `v = −2sσR sn cn`; period `2K(k)/A`;
//! - libration, `−|β|R < H0 < |β|R` (`k² > 1`), `a = √(2|β|R)`, `κ² = 1/k² = A²/a²`:
//!   `ω = A cn(at + z0, κ)`, `u = σR(κ² sn² − dn²)`, `v = −2σRκ sn dn`; period `4K(κ)/a`.
//!   The amplitude is `A`, as `dn(z, k) = cn(kz, 1/k)` gives from (omega); erratum E5 prints
//!   `√(2|β|R)` in front of `cn`, which is the frequency, not the amplitude (`ω(0)² ≤ A²`);
//! - the separatrix `H0 = |β|R` (`k = 1`, `dn = sech`, not periodic) and the equilibria.
//!
//! The phase `z0` is fixed from `(ω0, u0, v0)` by the incomplete integral `F(φ | m)` of the
//! amplitude `φ = am z0` read off from `(u0, v0)` (rotation) or `(ω0, u0, v0)` (libration);
//! `u`, `v` are written through `sn`, `cn`, `dn` so that nothing is divided by β.

use super::{param, ExactError, NamedProblem, NamedSystem, Param};
use crate::linalg::CMat;
use crate::special::jacobi::JacobiParam;
use crate::spectral::{Band, Potential};
use crate::top::{RMat, Top, TopState};
use num_complex::Complex64;
use std::collections::BTreeMap;

fn bad(name: &'static str, value: f64, reason: &str) -> ExactError {
    ExactError::Parameter {
        name,
        value,
        reason: reason.to_string(),
    }
}

fn finite(name: &'static str, value: f64) -> Result<f64, ExactError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(bad(name, value, "must be a finite number"))
    }
}

/// The kind of motion of the 2-D top (2dtop) on its level `H0 = ω0² + βu0` (Jac).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Regime {
    /// `H0 > |β|R`: the pendulum rotates, ω keeps its sign; `k² < 1` in (omega).
    Rotation,
    /// `−|β|R < H0 < |β|R`: the pendulum librates, ω changes sign; `k² > 1` in (omega)
    /// (erratum E5).
    Libration,
    /// `H0 = |β|R` off the equilibrium: `ω = ±A sech(At + z0)`, not periodic.
    Separatrix,
    /// The flow of (2dtop) vanishes at the initial state: ω, u, v are constant.
    Equilibrium,
}

/// The explicit solution (omega) of the 2-D top (2dtop) through `(ω0, u0, v0)` at t = 0,
/// with `J = diag(J1, J2)`, `J1, J2 > 0`.
#[derive(Debug, Clone)]
pub struct Top2d {
    j1: f64,
    j2: f64,
    beta: f64,
    sigma: f64,
    r: f64,
    h0: f64,
    init: [f64; 3],
    regime: Regime,
    /// sign of ω in rotation.
    s: f64,
    /// amplitude of ω (A).
    amp: f64,
    /// frequency: A (rotation, separatrix) or a = √(2|β|R) (libration).
    freq: f64,
    /// k² (rotation) or κ² (libration).
    m: f64,
    z0: f64,
    jp: JacobiParam,
}

/// `R ∓ σu0` without cancellation, from `R² = u0² + v0²`.
fn r_minus(r: f64, su: f64, v: f64) -> f64 {
    if su > 0.0 {
        if r + su == 0.0 {
            0.0
        } else {
            v * v / (r + su)
        }
    } else {
        r - su
    }
}

/// F(φ | m) for any real φ, 0 ≤ m ≤ 1 (m = 1 only for |φ| < π/2), by reduction to
/// |φ| ≤ π/2 with the quarter period `kk`.
fn incomplete_f(phi: f64, m: f64, kk: f64) -> f64 {
    let half = std::f64::consts::FRAC_PI_2;
    let n = (phi / std::f64::consts::PI).round();
    let rest = phi - n * std::f64::consts::PI;
    let f = if rest.abs() >= half {
        rest.signum() * kk
    } else {
        ellip::ellipf(rest, m).unwrap_or(f64::NAN)
    };
    if n == 0.0 {
        f
    } else {
        2.0 * n * kk + f
    }
}

impl Top2d {
    /// The solution of (2dtop) with `β = (J1 − J2)/(J1 + J2)` through `ω(0) = omega0`,
    /// `u(0) = u0`, `v(0) = v0`, in closed form (omega) (see the module documentation).
    ///
    /// # Errors
    /// [`ExactError::Parameter`] if a value is not finite or `J1`, `J2` are not positive;
    /// [`ExactError::Other`] if the phase cannot be fixed (a non-finite elliptic integral,
    /// which can only happen at the unstable equilibrium within round-off).
    pub fn new(j1: f64, j2: f64, omega0: f64, u0: f64, v0: f64) -> Result<Self, ExactError> {
        for (n, x) in [("J1", j1), ("J2", j2)] {
            if finite(n, x)? <= 0.0 {
                return Err(bad(n, x, "the moments of inertia must be positive"));
            }
        }
        finite("omega0", omega0)?;
        finite("u0", u0)?;
        finite("v0", v0)?;
        let beta = (j1 - j2) / (j1 + j2);
        let sigma = if beta < 0.0 { -1.0 } else { 1.0 };
        let b = beta.abs();
        let r = u0.hypot(v0);
        let su = sigma * u0;
        let h0 = omega0 * omega0 + beta * u0;
        // A² = H0 + |β|R = ω0² + |β|(R + σu0);  H0 − |β|R = ω0² − |β|(R − σu0)
        let r_plus = r_minus(r, -su, v0);
        let a2 = omega0 * omega0 + b * r_plus;
        let below = b * r_minus(r, su, v0);
        let mut above = omega0 * omega0 - below;
        // within round-off of the separatrix H0 = |β|R: take it as the separatrix
        if above.abs() <= 8.0 * f64::EPSILON * (omega0 * omega0 + below) {
            above = 0.0;
        }
        let mut me = Top2d {
            j1,
            j2,
            beta,
            sigma,
            r,
            h0,
            init: [omega0, u0, v0],
            regime: Regime::Equilibrium,
            s: if omega0 < 0.0 { -1.0 } else { 1.0 },
            amp: a2.sqrt(),
            freq: 0.0,
            m: 0.0,
            z0: 0.0,
            jp: JacobiParam::new(0.0),
        };
        let still = (omega0 == 0.0 || r == 0.0) && beta * v0 == 0.0;
        if still {
            return Ok(me);
        }
        if above >= 0.0 {
            // rotation (or the separatrix when above = 0): m = k² = 2|β|R/A²
            let m = if above == 0.0 {
                1.0
            } else {
                (2.0 * b * r / a2).min(1.0)
            };
            me.regime = if m >= 1.0 {
                Regime::Separatrix
            } else {
                Regime::Rotation
            };
            me.m = m;
            me.freq = me.amp;
            me.jp = JacobiParam::new(m);
            // (−σu0, −σ s v0) = R (cos 2φ, sin 2φ), φ = am z0 ∈ (−π/2, π/2]
            let phi = 0.5 * (-sigma * me.s * v0).atan2(-su);
            let kk = if m < 1.0 {
                me.jp.quarter_period()
            } else {
                f64::INFINITY
            };
            me.z0 = if m < 1.0 {
                incomplete_f(phi, m, kk)
            } else {
                // F(φ | 1) = atanh(sin φ)
                phi.sin().atanh()
            };
        } else {
            // libration: a = √(2|β|R), κ² = A²/a²
            me.regime = Regime::Libration;
            let a = (2.0 * b * r).sqrt();
            let m = (a2 / (a * a)).min(1.0);
            me.m = m;
            me.freq = a;
            me.jp = JacobiParam::new(m);
            // (−σu0, −σv0) = R (cos 2ψ, sin 2ψ), sin ψ = κ sn z0, cos ψ = dn z0
            let psi = 0.5 * (-sigma * v0).atan2(-su);
            // sn z0 = sin ψ / κ, cn z0 = ω0 / A: φ = atan2(a sin ψ, ω0)
            let phi = (a * psi.sin()).atan2(omega0);
            me.z0 = incomplete_f(phi, m, me.jp.quarter_period());
        }
        if !me.z0.is_finite() {
            return Err(ExactError::Other(format!(
                "the phase of (omega) could not be fixed from omega0 = {omega0}, u0 = {u0}, \
                 v0 = {v0} (at the unstable equilibrium to round-off?)"
            )));
        }
        Ok(me)
    }

    /// The state with `J1 = j1`, `J2 = delta·j1`, `R`, and `h = (1 + δ)²/δ · H0` of (Spectop):
    /// `v0 = 0`, `u0 = −σR` (the bottom of the pendulum, σ = sign β), `ω0 = √(H0 + |β|R) ≥ 0`.
    ///
    /// # Errors
    /// [`ExactError::Parameter`] for non-finite or non-positive `j1`, `delta`, negative `R`,
    /// or `h < h− = −|δ⁻¹ − δ|R` (no real state has that energy).
    pub fn from_spectral(j1: f64, delta: f64, r: f64, h: f64) -> Result<Self, ExactError> {
        if finite("J1", j1)? <= 0.0 {
            return Err(bad("J1", j1, "must be positive"));
        }
        if finite("delta", delta)? <= 0.0 {
            return Err(bad("delta", delta, "delta = J2/J1 must be positive"));
        }
        if finite("R", r)? < 0.0 {
            return Err(bad("R", r, "R = sqrt(u² + v²) must be non-negative"));
        }
        finite("h", h)?;
        let beta = (1.0 - delta) / (1.0 + delta);
        let h0 = h * delta / ((1.0 + delta) * (1.0 + delta));
        let w2 = h0 + beta.abs() * r;
        let hm = -(1.0 / delta - delta).abs() * r;
        if w2 < 0.0 || h < hm {
            return Err(bad(
                "h",
                h,
                &format!("below h- = -|1/delta - delta| R = {hm}: no real state has this energy"),
            ));
        }
        let sigma = if beta < 0.0 { -1.0 } else { 1.0 };
        Top2d::new(j1, delta * j1, w2.max(0.0).sqrt(), -sigma * r, 0.0)
    }

    /// `J1`.
    pub fn j1(&self) -> f64 {
        self.j1
    }
    /// `J2`.
    pub fn j2(&self) -> f64 {
        self.j2
    }
    /// `β = (J1 − J2)/(J1 + J2)` of (2dtop).
    pub fn beta(&self) -> f64 {
        self.beta
    }
    /// `δ = J2/J1` of (Spectop).
    pub fn delta(&self) -> f64 {
        self.j2 / self.j1
    }
    /// `γ = √(1 − β²) = 2√(J1J2)/(J1 + J2)` of (Utoptil).
    pub fn gamma(&self) -> f64 {
        2.0 * (self.j1 * self.j2).sqrt() / (self.j1 + self.j2)
    }
    /// The Casimir `R = √(u² + v²)` (PB).
    pub fn r(&self) -> f64 {
        self.r
    }
    /// The energy `H0 = ω0² + βu0` (Jac) (the positive form, erratum E14).
    pub fn h0(&self) -> f64 {
        self.h0
    }
    /// `h = (1 + δ)²/δ · H0` of (Spectop).
    pub fn h(&self) -> f64 {
        let d = self.delta();
        (1.0 + d) * (1.0 + d) / d * self.h0
    }
    /// The kind of motion.
    pub fn regime(&self) -> Regime {
        self.regime
    }
    /// The amplitude `A = √(|β|R + H0)` of ω in (omega).
    pub fn amplitude(&self) -> f64 {
        self.amp
    }
    /// The parameter of the Jacobi functions used: `k²` of (omega) for rotations and the
    /// separatrix, `κ² = 1/k²` for librations (erratum E5), 0 at an equilibrium.
    pub fn parameter(&self) -> f64 {
        self.m
    }
    /// The initial state `(ω0, u0, v0)`.
    pub fn initial(&self) -> [f64; 3] {
        self.init
    }

    /// The period of (ω, u, v) (erratum E5): `2K(k)/A` for rotations, `4K(κ)/√(2|β|R)` for
    /// librations; `None` on the separatrix and at equilibria.
    pub fn period(&self) -> Option<f64> {
        match self.regime {
            Regime::Rotation => Some(2.0 * self.jp.quarter_period() / self.freq),
            Regime::Libration => Some(4.0 * self.jp.quarter_period() / self.freq),
            _ => None,
        }
    }

    /// `(ω, u, v)` at time t (omega), erratum E5.
    pub fn state(&self, t: f64) -> [f64; 3] {
        let (sg, r) = (self.sigma, self.r);
        match self.regime {
            Regime::Equilibrium => self.init,
            Regime::Rotation | Regime::Separatrix => {
                let j = self.jp.eval(self.freq * t + self.z0);
                [
                    self.s * self.amp * j.dn,
                    sg * r * (j.sn * j.sn - j.cn * j.cn),
                    -2.0 * self.s * sg * r * j.sn * j.cn,
                ]
            }
            Regime::Libration => {
                let j = self.jp.eval(self.freq * t + self.z0);
                let kappa = self.m.sqrt();
                [
                    self.amp * j.cn,
                    sg * r * (self.m * j.sn * j.sn - j.dn * j.dn),
                    -2.0 * sg * r * kappa * j.sn * j.dn,
                ]
            }
        }
    }

    /// `ω(t)` of (omega).
    pub fn omega(&self, t: f64) -> f64 {
        self.state(t)[0]
    }
    /// `u(t)` (from `H = ω² + βu`, written without division by β).
    pub fn u(&self, t: f64) -> f64 {
        self.state(t)[1]
    }
    /// `v(t)` (from `ω' = βv`, written without division by β).
    pub fn v(&self, t: f64) -> f64 {
        self.state(t)[2]
    }
    /// `ω'(t) = βv(t)` (2dtop).
    pub fn omega_dot(&self, t: f64) -> f64 {
        self.beta * self.v(t)
    }

    /// The top (Bog2) with `J = diag(J1, J2)` that this solves.
    pub fn top(&self) -> Result<Top, ExactError> {
        Top::new(vec![self.j1, self.j2], false).map_err(|e| ExactError::Other(e.to_string()))
    }

    /// The state of (Bog2) at time t: `Ω = [[0, ω], [−ω, 0]]`, `P = [[u, v], [v, −u]]`.
    pub fn top_state(&self, t: f64) -> TopState {
        let [w, u, v] = self.state(t);
        TopState {
            omega: RMat::from_row_slice(2, 2, &[0.0, w, -w, 0.0]),
            p: RMat::from_row_slice(2, 2, &[u, v, v, -u]),
            g: None,
        }
    }

    /// (Utop): `U = Ω² − Ω' + P = [[(1+β)u, (1−β)v], [(1+β)v, −(1−β)u]] − H0 I` at time t.
    pub fn utop(&self, t: f64) -> [[f64; 2]; 2] {
        let [_, u, v] = self.state(t);
        let b = self.beta;
        [
            [(1.0 + b) * u - self.h0, (1.0 - b) * v],
            [(1.0 + b) * v, -(1.0 - b) * u - self.h0],
        ]
    }

    /// (Utoptil): `Ũ = SUS⁻¹ = [[(1+β)u, γv], [γv, −(1−β)u]] − H0 I`, `S = √J`, at time t;
    /// the bands of Example 1 are those of `−D² + Ũ` with this `−H0 I` (erratum E6).
    pub fn utoptil(&self, t: f64) -> [[f64; 2]; 2] {
        let [_, u, v] = self.state(t);
        let (b, g) = (self.beta, self.gamma());
        [
            [(1.0 + b) * u - self.h0, g * v],
            [g * v, -(1.0 - b) * u - self.h0],
        ]
    }

    /// The potential (Utoptil) as a [`Potential`] (period [`Top2d::period`]).
    pub fn potential(&self) -> Top2dPotential {
        Top2dPotential { top: self.clone() }
    }

    /// The spectral curve (Spectop) of this solution.
    pub fn spectral_curve(&self) -> Spectop {
        Spectop {
            j1: self.j1,
            j2: self.j2,
            h0: self.h0,
            r: self.r,
        }
    }
}

/// The closed-form potential (Utoptil) of a [`Top2d`], real symmetric, periodic when the
/// motion is.
#[derive(Debug, Clone)]
pub struct Top2dPotential {
    top: Top2d,
}

impl Potential for Top2dPotential {
    fn dim(&self) -> usize {
        2
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        let u = self.top.utoptil(x);
        for i in 0..2 {
            for j in 0..2 {
                out[(i, j)] = Complex64::new(u[i][j], 0.0);
            }
        }
    }
    fn period(&self) -> Option<f64> {
        self.top.period()
    }
    fn is_real(&self) -> bool {
        true
    }
    fn is_symmetric(&self) -> bool {
        true
    }
}

/// The spectral curve of the 2-D top, `det(𝓛(μ) + λI) = 0` with (lax):
/// `μ⁴J1²J2² + μ²(J1 + J2)²[H0 + (J1² + J2²)/(J1 + J2)² λ] + λ² − R² = 0`, and in
/// `ρ = iμ√(J1J2)`, `δ = J2/J1`, `h = (1 + δ)²/δ · H0`, (Spectop):
/// `ρ⁴ − ρ²[h + (δ⁻¹ + δ)λ] + λ² − R² = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spectop {
    /// J1.
    pub j1: f64,
    /// J2.
    pub j2: f64,
    /// H0 = ω0² + βu0.
    pub h0: f64,
    /// R.
    pub r: f64,
}

impl Spectop {
    /// The coefficient of `μ^a λ^b` in `det(𝓛(μ) + λI)`: `c40 = J1²J2²`,
    /// `c20 = (J1 + J2)²H0`, `c21 = J1² + J2²`, `c02 = 1`, `c00 = −R²`, all others 0.
    pub fn mu_coefficient(&self, a: usize, b: usize) -> f64 {
        let (j1, j2) = (self.j1, self.j2);
        match (a, b) {
            (4, 0) => j1 * j1 * j2 * j2,
            (2, 0) => (j1 + j2) * (j1 + j2) * self.h0,
            (2, 1) => j1 * j1 + j2 * j2,
            (0, 2) => 1.0,
            (0, 0) => -self.r * self.r,
            _ => 0.0,
        }
    }

    /// The coefficients `[ρ⁴, ρ², ρ⁰]` of (Spectop) at λ: `[1, −(h + (δ⁻¹ + δ)λ), λ² − R²]`.
    pub fn rho_coefficients(&self, lambda: f64) -> [f64; 3] {
        let d = self.j2 / self.j1;
        let h = (1.0 + d) * (1.0 + d) / d * self.h0;
        [
            1.0,
            -(h + (1.0 / d + d) * lambda),
            lambda * lambda - self.r * self.r,
        ]
    }

    /// The band formula of this curve ([`BandFormula::new`] with δ, R, h).
    pub fn bands(&self) -> Result<BandFormula, ExactError> {
        let d = self.j2 / self.j1;
        BandFormula::new(d, self.r, (1.0 + d) * (1.0 + d) / d * self.h0)
    }
}

/// Case A (`h− ≤ h ≤ h*`, maximally 1-band) or case B (`h > h*`, maximally 2-band) of
/// Example 1, `h* = (δ + δ⁻¹)R`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BandCase {
    /// `h− ≤ h ≤ h*`: `[−R, R]` with multiplicity 2, `[R, ∞)` with 4 (at `h = h*` the band
    /// `[λ0, −R]` of case B has shrunk to the point −R).
    A,
    /// `h > h*`: `[λ0, −R]` with 4, `[−R, R]` with 2, `[R, ∞)` with 4.
    B,
}

/// The bands of `L = −D² + Ũ` with Ũ of (Utoptil) (erratum E6) by the analysis of (Spectop):
/// the multiplicity at real λ is twice the number of positive roots `z = ρ²` of
/// `z² − (h + (δ + δ⁻¹)λ)z + λ² − R² = 0`, whose discriminant (erratum E4) is
/// `D(λ) = (δ − δ⁻¹)²λ² + 2h(δ + δ⁻¹)λ + h² + 4R²`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandFormula {
    /// δ = J2/J1.
    pub delta: f64,
    /// R.
    pub r: f64,
    /// h = (1 + δ)²/δ · H0.
    pub h: f64,
    /// The case.
    pub case: BandCase,
    /// λ0, the largest root of D (case B only).
    pub lambda0: Option<f64>,
}

impl BandFormula {
    /// The band formula for `δ > 0`, `R > 0`, `h ≥ h− = −|δ⁻¹ − δ|R`.
    ///
    /// λ0 is computed without cancellation as `−(h² + 4R²)/(h(δ + δ⁻¹) + 2√(h² − h+²))`,
    /// `h+ = |δ⁻¹ − δ|R` (the same for δ = 1, where D is linear).
    ///
    /// # Errors
    /// [`ExactError::Parameter`] for values out of these domains or not finite.
    pub fn new(delta: f64, r: f64, h: f64) -> Result<Self, ExactError> {
        if finite("delta", delta)? <= 0.0 {
            return Err(bad("delta", delta, "delta = J2/J1 must be positive"));
        }
        if finite("R", r)? <= 0.0 {
            return Err(bad("R", r, "R must be positive"));
        }
        finite("h", h)?;
        let hp = (1.0 / delta - delta).abs() * r;
        if h < -hp * (1.0 + 4.0 * f64::EPSILON) {
            return Err(bad(
                "h",
                h,
                &format!("below h- = {}: no real state has this energy", -hp),
            ));
        }
        let s = delta + 1.0 / delta;
        let hstar = s * r;
        let (case, lambda0) = if h > hstar {
            let root = (h * h - hp * hp).max(0.0).sqrt();
            (
                BandCase::B,
                Some(-(h * h + 4.0 * r * r) / (h * s + 2.0 * root)),
            )
        } else {
            (BandCase::A, None)
        };
        Ok(BandFormula {
            delta,
            r,
            h,
            case,
            lambda0,
        })
    }

    /// `h± = ±|δ⁻¹ − δ|R`, the critical values (energies `H± = ±|β|R`).
    pub fn h_pm(&self) -> (f64, f64) {
        let hp = (1.0 / self.delta - self.delta).abs() * self.r;
        (-hp, hp)
    }

    /// `h* = (δ + δ⁻¹)R`, the boundary of cases A and B.
    pub fn h_star(&self) -> f64 {
        (self.delta + 1.0 / self.delta) * self.r
    }

    /// The discriminant `D(λ)` of (Spectop) in `z = ρ²` (erratum E4).
    pub fn discriminant(&self, lambda: f64) -> f64 {
        let (d, h, r) = (self.delta, self.h, self.r);
        (d - 1.0 / d).powi(2) * lambda * lambda
            + 2.0 * h * (d + 1.0 / d) * lambda
            + h * h
            + 4.0 * r * r
    }

    /// The multiplicity at λ straight from (Spectop): 2 × the number of positive roots z.
    pub fn multiplicity(&self, lambda: f64) -> usize {
        let b = self.h + (self.delta + 1.0 / self.delta) * lambda;
        let c = lambda * lambda - self.r * self.r;
        if c < 0.0 {
            return 2;
        }
        let disc = b * b - 4.0 * c;
        if disc < 0.0 || b <= 0.0 {
            0
        } else if c == 0.0 {
            2
        } else {
            4
        }
    }

    /// The bands as the paper states them, ascending.
    pub fn bands(&self) -> Vec<Band> {
        let r = self.r;
        let mut v = Vec::new();
        if let Some(l0) = self.lambda0 {
            v.push(Band {
                lo: l0,
                hi: -r,
                multiplicity: 4,
            });
        }
        v.push(Band {
            lo: -r,
            hi: r,
            multiplicity: 2,
        });
        v.push(Band {
            lo: r,
            hi: f64::INFINITY,
            multiplicity: 4,
        });
        v
    }

    /// The edges `(λ, multiplicity below, multiplicity above)`, ascending: case A
    /// `(−R, 0, 2)`, `(R, 2, 4)`; case B `(λ0, 0, 4)`, `(−R, 4, 2)`, `(R, 2, 4)`.
    pub fn edges(&self) -> Vec<(f64, usize, usize)> {
        let r = self.r;
        match self.lambda0 {
            Some(l0) => vec![(l0, 0, 4), (-r, 4, 2), (r, 2, 4)],
            None => vec![(-r, 0, 2), (r, 2, 4)],
        }
    }
}

/// One parameter set `(J1, J2, J3; u1, u2; v1, v2, v3; ω1, ω2, ω3)` of the 3-D figure
/// (`fig:spec3dtop`), with `F = [[0, ω1, ω2], [−ω1, 0, ω3], [−ω2, −ω3, 0]]`,
/// `B = [[u1, v1, v2], [v1, u2, v3], [v2, v3, −u1 − u2]]`, `C = diag(J)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Top3dSet {
    /// J1, J2, J3.
    pub j: [f64; 3],
    /// u1, u2.
    pub u: [f64; 2],
    /// v1, v2, v3.
    pub v: [f64; 3],
    /// ω1, ω2, ω3.
    pub omega: [f64; 3],
}

/// The four sets of the 3-D figure in the printed order. The second is printed with nine
/// numbers, `(1,2,3; 1,2,10; 5,2,2)`, the `(u1, u2)` group missing (erratum E9): here
/// `u = (1, 2)` is assumed, as in the third and fourth sets, so it is
/// `(1,2,3; 1,2; 1,2,10; 5,2,2)`. The figure uses increasing J, the text `J1 ≥ J2 ≥ J3`.
pub const TOP3D_SETS: [Top3dSet; 4] = [
    Top3dSet {
        j: [1.0, 2.0, 3.0],
        u: [8.0, 0.0],
        v: [1.0, 2.0, 1.0],
        omega: [0.0, 1.0, 1.0],
    },
    Top3dSet {
        j: [1.0, 2.0, 3.0],
        u: [1.0, 2.0],
        v: [1.0, 2.0, 10.0],
        omega: [5.0, 2.0, 2.0],
    },
    Top3dSet {
        j: [1.0, 2.0, 3.0],
        u: [1.0, 2.0],
        v: [1.0, 2.0, 1.0],
        omega: [1.0, 2.0, 2.0],
    },
    Top3dSet {
        j: [1.0, 2.0, 10.0],
        u: [1.0, 2.0],
        v: [1.0, 2.0, 30.0],
        omega: [5.0, 2.0, 2.0],
    },
];

impl Top3dSet {
    /// The top (Bog2) `C = J = diag(J)` and its state `Ω = F`, `P = B` (redtop).
    ///
    /// # Errors
    /// [`ExactError::Other`] if [`Top::new`] or [`Top::check_state`] rejects them.
    pub fn build(&self) -> Result<(Top, TopState), ExactError> {
        let [w1, w2, w3] = self.omega;
        let [u1, u2] = self.u;
        let [v1, v2, v3] = self.v;
        let top = Top::new(self.j.to_vec(), false).map_err(|e| ExactError::Other(e.to_string()))?;
        let s = TopState {
            omega: RMat::from_row_slice(3, 3, &[0.0, w1, w2, -w1, 0.0, w3, -w2, -w3, 0.0]),
            p: RMat::from_row_slice(3, 3, &[u1, v1, v2, v1, u2, v3, v2, v3, -u1 - u2]),
            g: None,
        };
        top.check_state(&s)
            .map_err(|e| ExactError::Other(e.to_string()))?;
        Ok((top, s))
    }
}

/// The 3-D top of the figure number `n` = 1..=4 (see [`TOP3D_SETS`], erratum E9 for n = 2).
///
/// # Errors
/// [`ExactError::Parameter`] for n outside 1..=4.
pub fn top3d(n: usize) -> Result<(Top, TopState), ExactError> {
    if !(1..=4).contains(&n) {
        return Err(bad("n", n as f64, "the figure has parameter sets 1 to 4"));
    }
    TOP3D_SETS[n - 1].build()
}

const TOP2D_PARAMS: &[Param] = &[
    Param {
        name: "J1",
        default: 1.0,
        doc: "moment of inertia J1 > 0 (J2 = delta J1)",
    },
    Param {
        name: "delta",
        default: 0.5,
        doc: "delta = J2/J1 > 0 of (Spectop)",
    },
    Param {
        name: "R",
        default: 10.0,
        doc: "the Casimir R = sqrt(u² + v²) >= 0",
    },
    Param {
        name: "h",
        default: 100.0,
        doc: "h = (1 + delta)²/delta H0 >= h- = -|1/delta - delta| R (case B for h > h*)",
    },
];

const TOP2D_IC_PARAMS: &[Param] = &[
    Param {
        name: "J1",
        default: 1.0,
        doc: "moment of inertia J1 > 0",
    },
    Param {
        name: "J2",
        default: 0.5,
        doc: "moment of inertia J2 > 0",
    },
    Param {
        name: "omega0",
        default: 1.0,
        doc: "omega(0)",
    },
    Param {
        name: "u0",
        default: -10.0,
        doc: "u(0)",
    },
    Param {
        name: "v0",
        default: 0.0,
        doc: "v(0)",
    },
];

fn build_top2d(g: &BTreeMap<String, f64>) -> Result<NamedSystem, ExactError> {
    let p = |n| param(g, TOP2D_PARAMS, n);
    let sol = Top2d::from_spectral(p("J1"), p("delta"), p("R"), p("h"))?;
    Ok(NamedSystem::Top(sol.top()?, sol.top_state(0.0)))
}

fn build_top2d_ic(g: &BTreeMap<String, f64>) -> Result<NamedSystem, ExactError> {
    let p = |n| param(g, TOP2D_IC_PARAMS, n);
    let sol = Top2d::new(p("J1"), p("J2"), p("omega0"), p("u0"), p("v0"))?;
    Ok(NamedSystem::Top(sol.top()?, sol.top_state(0.0)))
}

fn build_3d(n: usize) -> Result<NamedSystem, ExactError> {
    let (t, s) = top3d(n)?;
    Ok(NamedSystem::Top(t, s))
}

/// The named problems of Example 1:
/// - `top2d` (2dtop): parameters J1, delta, R, h (defaults J1 = 1, δ = 1/2, R = 10, h = 100:
///   the paper's case B), state `v0 = 0`, `u0 = −sign(β)R`, `ω0 = √(H0 + |β|R)`;
/// - `top2d-ic` (2dtop): parameters J1, J2, omega0, u0, v0 (a libration by default);
/// - `top3d-1` … `top3d-4` (Bog2): the sets of the 3-D figure ([`TOP3D_SETS`]; the second
///   with the assumed `u = (1, 2)`, erratum E9).
pub fn problems() -> Vec<NamedProblem> {
    vec![
        NamedProblem {
            name: "top2d",
            label: "(2dtop)",
            summary: "2-D top of Example 1 from (delta, R, h) of (Spectop); default: case B, delta = 1/2, R = 10, h = 100",
            params: TOP2D_PARAMS,
            build: build_top2d,
        },
        NamedProblem {
            name: "top2d-ic",
            label: "(2dtop)",
            summary: "2-D top of Example 1 from J1, J2 and the initial omega, u, v",
            params: TOP2D_IC_PARAMS,
            build: build_top2d_ic,
        },
        NamedProblem {
            name: "top3d-1",
            label: "(Bog2)",
            summary: "3-D top, first set of the 3-D figure: (1,2,3; 8,0; 1,2,1; 0,1,1)",
            params: &[],
            build: |_| build_3d(1),
        },
        NamedProblem {
            name: "top3d-2",
            label: "(Bog2)",
            summary: "3-D top, second set of the 3-D figure, printed without (u1,u2); u = (1,2) assumed (erratum E9): (1,2,3; 1,2; 1,2,10; 5,2,2)",
            params: &[],
            build: |_| build_3d(2),
        },
        NamedProblem {
            name: "top3d-3",
            label: "(Bog2)",
            summary: "3-D top, third set of the 3-D figure: (1,2,3; 1,2; 1,2,1; 1,2,2)",
            params: &[],
            build: |_| build_3d(3),
        },
        NamedProblem {
            name: "top3d-4",
            label: "(Bog2)",
            summary: "3-D top, fourth set of the 3-D figure: (1,2,10; 1,2; 1,2,30; 5,2,2)",
            params: &[],
            build: |_| build_3d(4),
        },
    ]
}

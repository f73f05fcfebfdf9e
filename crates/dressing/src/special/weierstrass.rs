//! The Weierstrass function ℘(u; g₂, g₃) for real invariants and real u, through the Jacobi
//! functions, and the solution of `y'² = f(y)` for a real quartic or cubic f: the elliptic
//! solutions of the 2×2 chain with α = 0 (Theorem 3: `(g₂')² = P(g₂)` in case (a),
//! `(b₃')² = P(b₃)` in case (b)).
//!
//! With the roots e₁, e₂, e₃ of `4t³ − g₂t − g₃` and `Δ = g₂³ − 27g₃²`:
//!
//! - Δ > 0 (three real roots e₁ > e₂ > e₃): `℘(u) = e₃ + s²/sn²(su | m)`, `s = √(e₁ − e₃)`,
//!   `m = (e₂ − e₃)/(e₁ − e₃)`;
//! - Δ < 0 (one real root e₂): `℘(u) = e₂ + H(1 + cn(w | m))/(1 − cn(w | m))`, `w = 2√H u`,
//!   `H = √((e₂ − e₁)(e₂ − e₃))`, `m = 1/2 − 3e₂/(4H)`
//!
//! (Abramowitz and Stegun 18.9.11 and 18.9.12; checked against the equation
//! `℘'² = 4℘³ − g₂℘ − g₃` and the Laurent series at 0 in the tests). The quartic's solution is
//! Weierstrass's formula (Whittaker and Watson, §20.6, example 2): for
//! `f(y) = a₀y⁴ + 4a₁y³ + 6a₂y² + 4a₃y + a₄` with invariants
//! `g₂ = a₀a₄ − 4a₁a₃ + 3a₂²`, `g₃ = a₀a₂a₄ + 2a₁a₂a₃ − a₂³ − a₀a₃² − a₁²a₄`,
//! `y(x) = y₀ + [−y'(0)℘'(x) + ½f'(y₀)(℘(x) − f''(y₀)/24) + f(y₀)f'''(y₀)/24]
//!        / [2(℘(x) − f''(y₀)/24)² − f(y₀)f''''(y₀)/48]`
//! (the sign of the ℘' term is that of `y ≈ y₀ + y'(0)x` at small x, where ℘' ≈ −2/x³).

use super::jacobi::JacobiParam;
use super::SpecialError;

#[derive(Debug, Clone)]
enum Form {
    ThreeReal { e3: f64, s: f64, jp: JacobiParam },
    OneReal { e2: f64, h: f64, jp: JacobiParam },
}

/// ℘(u; g₂, g₃) for real invariants with `Δ ≠ 0`.
#[derive(Debug, Clone)]
pub struct Weierstrass {
    g2: f64,
    g3: f64,
    form: Form,
}

/// The real roots of the depressed cubic `4t³ − g₂t − g₃` (trigonometric or Cardano form).
fn cubic_roots(g2: f64, g3: f64) -> (f64, Vec<f64>) {
    let delta = g2 * g2 * g2 - 27.0 * g3 * g3;
    // t³ + pt + q = 0 with p = −g₂/4, q = −g₃/4
    let (p, q) = (-g2 / 4.0, -g3 / 4.0);
    if delta > 0.0 {
        let r = 2.0 * (-p / 3.0).sqrt();
        let phi = ((3.0 * q / (p * r)).clamp(-1.0, 1.0)).acos() / 3.0;
        let mut e: Vec<f64> = (0..3)
            .map(|k| r * (phi - 2.0 * std::f64::consts::PI * k as f64 / 3.0).cos())
            .collect();
        e.sort_by(|a, b| b.total_cmp(a));
        (delta, e)
    } else {
        let disc = (q * q / 4.0 + p * p * p / 27.0).max(0.0).sqrt();
        let e2 = (-q / 2.0 + disc).cbrt() + (-q / 2.0 - disc).cbrt();
        (delta, vec![e2])
    }
}

impl Weierstrass {
    /// ℘ with the invariants g₂, g₃; refused when they are not finite or `Δ = 0` (the
    /// degenerate, elementary cases).
    pub fn new(g2: f64, g3: f64) -> Result<Self, SpecialError> {
        for (name, value) in [("g2", g2), ("g3", g3)] {
            if !value.is_finite() {
                return Err(SpecialError::NonFinite { name, value });
            }
        }
        let (delta, e) = cubic_roots(g2, g3);
        let scale = (g2.abs().powf(1.5) + g3.abs()).max(f64::MIN_POSITIVE);
        if delta.abs() <= 1e-12 * scale * scale {
            return Err(SpecialError::Degenerate { g2, g3 });
        }
        let form = if delta > 0.0 {
            let (e1, e2, e3) = (e[0], e[1], e[2]);
            let s = (e1 - e3).sqrt();
            Form::ThreeReal {
                e3,
                s,
                jp: JacobiParam::new((e2 - e3) / (e1 - e3)),
            }
        } else {
            let e2 = e[0];
            // e₁ + e₃ = −e₂ and e₁e₂ + e₂e₃ + e₃e₁ = −g₂/4 give e₁e₃ = e₂² − g₂/4, so
            // H² = (e₂ − e₁)(e₂ − e₃) = 2e₂² + e₁e₃ = 3e₂² − g₂/4
            let h = (3.0 * e2 * e2 - g2 / 4.0).sqrt();
            Form::OneReal {
                e2,
                h,
                jp: JacobiParam::new(0.5 - 3.0 * e2 / (4.0 * h)),
            }
        };
        Ok(Weierstrass { g2, g3, form })
    }

    /// The invariants (g₂, g₃).
    pub fn invariants(&self) -> (f64, f64) {
        (self.g2, self.g3)
    }

    /// `(℘(u), ℘'(u))`; infinite at the real lattice points.
    pub fn eval(&self, u: f64) -> (f64, f64) {
        match &self.form {
            Form::ThreeReal { e3, s, jp } => {
                let j = jp.eval(s * u);
                let p = e3 + s * s / (j.sn * j.sn);
                let dp = -2.0 * s * s * s * j.cn * j.dn / (j.sn * j.sn * j.sn);
                (p, dp)
            }
            Form::OneReal { e2, h, jp } => {
                let rh = h.sqrt();
                let j = jp.eval(2.0 * rh * u);
                // 1 − cn = sn²/(1 + cn), without the cancellation near the poles
                let r = (1.0 + j.cn) / j.sn;
                let p = e2 + h * r * r;
                let dp = -4.0 * h * rh * j.dn * r * r / j.sn;
                (p, dp)
            }
        }
    }
}

/// The solution of `y'² = f(y)` with `y(0) = y₀`, `y'(0) = y₁` (`y₁² = f(y₀)`) for a real
/// polynomial f of degree 3 or 4, by Weierstrass's formula.
#[derive(Debug, Clone)]
pub struct QuarticFlow {
    p: Weierstrass,
    y0: f64,
    y1: f64,
    f: [f64; 5],
}

impl QuarticFlow {
    /// `f = [p₀, p₁, p₂, p₃, p₄]` (ascending coefficients, `p₄ = 0` for a cubic).
    pub fn new(f: [f64; 5], y0: f64, y1: f64) -> Result<Self, SpecialError> {
        let (a0, a1, a2, a3, a4) = (f[4], f[3] / 4.0, f[2] / 6.0, f[1] / 4.0, f[0]);
        let g2 = a0 * a4 - 4.0 * a1 * a3 + 3.0 * a2 * a2;
        let g3 = a0 * a2 * a4 + 2.0 * a1 * a2 * a3 - a2 * a2 * a2 - a0 * a3 * a3 - a1 * a1 * a4;
        Ok(QuarticFlow {
            p: Weierstrass::new(g2, g3)?,
            y0,
            y1,
            f,
        })
    }

    /// y(x).
    pub fn eval(&self, x: f64) -> f64 {
        let f = &self.f;
        let y = self.y0;
        let f0 = (((f[4] * y + f[3]) * y + f[2]) * y + f[1]) * y + f[0];
        let f1 = ((4.0 * f[4] * y + 3.0 * f[3]) * y + 2.0 * f[2]) * y + f[1];
        let f2 = (12.0 * f[4] * y + 6.0 * f[3]) * y + 2.0 * f[2];
        let f3 = 24.0 * f[4] * y + 6.0 * f[3];
        let f4 = 24.0 * f[4];
        let (p, dp) = self.p.eval(x);
        if !p.is_finite() {
            return y;
        }
        let q = p - f2 / 24.0;
        let num = -self.y1 * dp + 0.5 * f1 * q + f0 * f3 / 24.0;
        let den = 2.0 * q * q - f0 * f4 / 48.0;
        y + num / den
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::{from_fn, Control, Dop853, Dop853Options};

    /// ℘'² = 4℘³ − g₂℘ − g₃ at points of both forms, relative to the size of the terms; and
    /// ℘(u) − 1/u² ≈ g₂u²/20 + g₃u⁴/28 at small u (the next term is O(u⁶)).
    #[test]
    fn weierstrass_solves_its_equation_and_has_the_laurent_series() {
        for (g2, g3) in [
            (4.0, 1.0),
            (10.0, -3.0),
            (1.0, 2.0),
            (-3.0, 1.5),
            (0.5, -0.7),
        ] {
            let w = Weierstrass::new(g2, g3).unwrap();
            for k in 1..40 {
                let u = 0.05 * k as f64;
                let (p, dp) = w.eval(u);
                let rhs = 4.0 * p * p * p - g2 * p - g3;
                let scale = dp * dp + 4.0 * (p * p * p).abs() + (g2 * p).abs() + g3.abs();
                assert!(
                    (dp * dp - rhs).abs() < 1e-13 * scale,
                    "g2 = {g2}, g3 = {g3}, u = {u}: {} vs {rhs}",
                    dp * dp
                );
            }
            let u = 1e-2;
            let (p, _) = w.eval(u);
            let want = g2 * u * u / 20.0 + g3 * u.powi(4) / 28.0;
            // 1/u² = 1e4 carries a rounding of ~1e-12; the neglected term is ~1e-13
            assert!(
                (p - 1.0 / (u * u) - want).abs() < 1e-10,
                "g2 = {g2}, g3 = {g3}"
            );
        }
        assert!(Weierstrass::new(3.0, 1.0).is_err()); // Δ = 27 − 27 = 0
    }

    /// Weierstrass's formula against DOP853 on y'' = f'(y)/2 from the same (y₀, y₁), over
    /// x ∈ [0, 3], for bounded oscillations between two real roots: quartics with four real
    /// roots (Δ > 0) of either leading sign, 1 − y⁴ (two real roots, Δ < 0), and a cubic.
    #[test]
    fn the_quartic_flow_matches_the_integrated_equation() {
        let cases: [([f64; 5], f64, f64); 5] = [
            ([4.0, 0.0, -5.0, 0.0, 1.0], 0.3, 1.0),
            ([4.0, 0.0, -5.0, 0.0, 1.0], -0.6, -1.0),
            ([-1.575, -1.425, 4.55, 1.7, -1.0], 1.5, 1.0),
            ([1.0, 0.0, 0.0, 0.0, -1.0], 0.2, -1.0),
            ([2.0, -3.0, -3.0, 2.0, 0.0], 0.0, 1.0),
        ];
        for (f, y0, sign) in cases {
            let fy = |f: &[f64; 5], y: f64| (((f[4] * y + f[3]) * y + f[2]) * y + f[1]) * y + f[0];
            let y1 = sign * fy(&f, y0).sqrt();
            let flow = QuarticFlow::new(f, y0, y1).unwrap();
            let fc = f;
            let mut sys = from_fn(2, move |_x, y: &[f64], dy: &mut [f64]| {
                let t = y[0];
                dy[0] = y[1];
                dy[1] = 0.5 * (((4.0 * fc[4] * t + 3.0 * fc[3]) * t + 2.0 * fc[2]) * t + fc[1]);
            });
            let mut worst: f64 = 0.0;
            let mut ode = Dop853::new(Dop853Options {
                rtol: 1e-13,
                atol: 1e-15,
                ..Dop853Options::default()
            });
            let mut yv = vec![0.0; 2];
            ode.solve(&mut sys, 0.0, &[y0, y1], 3.0, &mut [], |st| {
                for k in 1..=4 {
                    let x = st.x_old() + st.h() * k as f64 / 4.0;
                    st.eval(x, &mut yv);
                    let e = (flow.eval(x) - yv[0]).abs() / (1.0 + yv[0].abs());
                    worst = worst.max(e);
                }
                Control::Continue
            })
            .unwrap();
            // the integration's global error is ~1e-13 over [0, 3]; measured ≤ 1.2e-12
            assert!(worst < 1e-10, "f = {f:?}: {worst:e}");
        }
    }
}

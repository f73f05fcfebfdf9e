//! The isospectral Runge–Kutta–Munthe-Kaas method for the chain (fbtop); see the module docs
//! of [`crate::splitting`].

use super::{check_run, sane, SplittingError};
use crate::chain::{pack_into, unpack_into};
use crate::chain::{pack_matrix, unpack_matrix, Chain};
use crate::linalg::CMat;
use crate::ode::magnus::expm;
use crate::ode::rk4::rk4_with_limit;
use crate::ode::{Control, Dop853, Dop853Options, OdeError, OdeSystem};
use num_complex::Complex64;

/// The order of [`ChainIsospectral`] on (fbtop), i.e. of the underlying Runge–Kutta method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum IsospectralOrder {
    /// Classical RK4 (Kutta 1901) on (fbtop), 4 stages; `dexp⁻¹` truncated after `ad²`.
    Four,
    /// On (fbtop), the 8th-order Dormand–Prince method of DOP853 (Hairer's coefficients) in fixed-step
    /// mode, 12 stages (16 evaluations with the dense output it computes);
    /// `dexp⁻¹` truncated after `ad⁶`.
    Eight,
}

impl IsospectralOrder {
    /// The order number (global error `O(h^p)` on (fbtop)).
    pub fn order(self) -> usize {
        match self {
            IsospectralOrder::Four => 4,
            IsospectralOrder::Eight => 8,
        }
    }

    /// The (fbtop) method's order from its number (4 or 8); other numbers give
    /// [`SplittingError::UnknownOrder`].
    pub fn from_order(p: usize) -> Result<Self, SplittingError> {
        match p {
            4 => Ok(IsospectralOrder::Four),
            8 => Ok(IsospectralOrder::Eight),
            _ => Err(SplittingError::UnknownOrder {
                order: p,
                available: "4, 8",
            }),
        }
    }
}

/// The coefficients `B_k / k!` of `dexp⁻¹_{−u}(F) = Σ_k (B_k/k!) ad_{−u}^k F` for even k ≥ 2
/// (Bernoulli numbers B_2 = 1/6, B_4 = −1/30, B_6 = 1/42); the k = 1 term is `+½[u, F]`.
const DEXPINV_EVEN: [f64; 3] = [1.0 / 12.0, -1.0 / 720.0, 1.0 / 30240.0];

/// The ODE for (F, u) within one step: `F' = F'(F, e^{−u} B_n e^{u})` of (fbtop),
/// `u' = dexp⁻¹_{−u}(F)` truncated after `ad^max_ad`.
struct LocalSystem<'a> {
    chain: &'a mut Chain,
    b_n: &'a CMat,
    max_ad: usize,
    d: usize,
    f: CMat,
    u: CMat,
    b: CMat,
    df: CMat,
    db: CMat,
    ad: CMat,
    du: CMat,
}

impl OdeSystem for LocalSystem<'_> {
    fn dim(&self) -> usize {
        4 * self.d * self.d
    }

    fn rhs(&mut self, _x: f64, y: &[f64], dy: &mut [f64]) {
        let n = 2 * self.d * self.d;
        unpack_into(self.d, &y[..n], &mut self.f);
        unpack_into(self.d, &y[n..], &mut self.u);
        // B = e^{−u} B_n e^{u}
        let e = expm(&self.u);
        let einv = expm(&(-&self.u));
        self.b = &einv * self.b_n * &e;
        self.chain
            .derivative_into(&self.f, &self.b, &mut self.df, &mut self.db);
        pack_into(&self.df, &mut dy[..n]);
        // u' = F + ½[u, F] + Σ_{even k} (B_k/k!) ad_u^k F
        self.du.copy_from(&self.f);
        self.ad.copy_from(&self.f);
        for k in 1..=self.max_ad {
            self.ad = &self.u * &self.ad - &self.ad * &self.u;
            if k == 1 {
                self.du += &self.ad * Complex64::new(0.5, 0.0);
            } else if k % 2 == 0 {
                self.du += &self.ad * Complex64::new(DEXPINV_EVEN[k / 2 - 1], 0.0);
            }
        }
        pack_into(&self.du, &mut dy[n..]);
    }
}

/// The isospectral integrator of the chain (fbtop) `CF' + F'C = [C, F² + B] + 2αC`,
/// `B' = [B, F]`: a Runge–Kutta–Munthe-Kaas method that updates B by conjugation,
/// `B_{n+1} = e^{−u} B_n e^{u}`, so that spec B (the μ⁰ coefficients of (specC)) is kept to
/// round-off, and F by the underlying Runge–Kutta method of the given [`IsospectralOrder`].
///
/// States in and out are those of [`crate::chain::ChainState::pack`]: F row-major as
/// (re, im) pairs, then B (length 4d²). With α = 0 every coefficient of
/// `det(𝓛(μ) + λI)`, (lax), (specC), is a first integral ([`crate::lax::chain_invariants`]);
/// those with a μ-power > 0 are kept to the order of the method, not to round-off.
#[derive(Debug, Clone)]
pub struct ChainIsospectral {
    chain: Chain,
    order: IsospectralOrder,
    dop: Dop853,
}

impl ChainIsospectral {
    /// Set up the method for (fbtop) with the matrix C and the parameter α; refuses C violating
    /// (nondeg) and non-finite α, as [`Chain::new`] does.
    pub fn new(c: CMat, alpha: Complex64, order: IsospectralOrder) -> Result<Self, SplittingError> {
        let chain = Chain::new(c, alpha)?;
        let opts = Dop853Options {
            blowup_norm: f64::INFINITY,
            ..Dop853Options::default()
        };
        Ok(ChainIsospectral {
            chain,
            order,
            dop: Dop853::new(opts),
        })
    }

    /// The dimension d of (fbtop).
    pub fn dim(&self) -> usize {
        self.chain.dim()
    }

    /// The chain (fbtop) being integrated.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// The order of the method on (fbtop).
    pub fn order(&self) -> IsospectralOrder {
        self.order
    }

    /// Length of the packed (fbtop) state, 4d².
    pub fn packed_len(&self) -> usize {
        4 * self.dim() * self.dim()
    }

    /// Integrate (fbtop) from the packed state `y0` ([`crate::chain::ChainState::pack`]) at
    /// `x0` with `n_steps` steps of size h, calling `observer(n, x, y)` after every step
    /// (n = 1, …, `n_steps`, `x = x0 + n h`). Returns the final packed state (or the one where
    /// the observer returned [`Control::Stop`]).
    ///
    /// Errors: bad input as for [`super::TopSplitting::integrate`]; a failure of the inner
    /// Runge–Kutta step ([`SplittingError::Ode`]), a singular `e^u`
    /// ([`SplittingError::Singular`]) or a non-finite state ([`SplittingError::Diverged`]).
    pub fn integrate(
        &mut self,
        y0: &[f64],
        x0: f64,
        h: f64,
        n_steps: usize,
        observer: impl FnMut(usize, f64, &[f64]) -> Control,
    ) -> Result<Vec<f64>, SplittingError> {
        self.integrate_every(y0, x0, h, n_steps, 1, observer)
    }

    /// [`ChainIsospectral::integrate`] of (fbtop) with the observer called only after the steps that are
    /// multiples of `every`, and after the last step.
    pub fn integrate_every(
        &mut self,
        y0: &[f64],
        x0: f64,
        h: f64,
        n_steps: usize,
        every: usize,
        mut observer: impl FnMut(usize, f64, &[f64]) -> Control,
    ) -> Result<Vec<f64>, SplittingError> {
        let d = self.dim();
        check_run(self.packed_len(), y0, x0, h, every)?;
        let n = 2 * d * d;
        let mut b = unpack_matrix(d, &y0[n..]);
        let max_ad = match self.order {
            IsospectralOrder::Four => 2,
            IsospectralOrder::Eight => 6,
        };
        let mut local = vec![0.0; 2 * n];
        let mut out = y0.to_vec();
        for step in 1..=n_steps {
            let x = x0 + (step - 1) as f64 * h;
            local[..n].copy_from_slice(&out[..n]);
            local[n..].iter_mut().for_each(|v| *v = 0.0);
            let z = CMat::zeros(d, d);
            let mut sys = LocalSystem {
                chain: &mut self.chain,
                b_n: &b,
                max_ad,
                d,
                f: z.clone(),
                u: z.clone(),
                b: z.clone(),
                df: z.clone(),
                db: z.clone(),
                ad: z.clone(),
                du: z,
            };
            let res = match self.order {
                IsospectralOrder::Four => {
                    rk4_with_limit(&mut sys, 0.0, &local, h, 1, f64::INFINITY, |_, _| {
                        Control::Continue
                    })
                }
                IsospectralOrder::Eight => {
                    self.dop
                        .solve_fixed(&mut sys, 0.0, &local, h, 1, &mut [], |_| Control::Continue)
                }
            };
            // the engine sees the local time 0..h: report its failures at the global step
            let res = res.map_err(|e| match e {
                OdeError::NonFinite { .. } | OdeError::BlowUp { .. } => {
                    SplittingError::Diverged { step, x: x + h }
                }
                e => SplittingError::Ode(e),
            })?;
            let f = unpack_matrix(d, &res.y[..n]);
            let u = unpack_matrix(d, &res.y[n..]);
            let e = expm(&u);
            let be = &b * &e;
            b = match e.lu().solve(&be) {
                Some(nb) => nb,
                None => return Err(SplittingError::Singular { step, x: x + h }),
            };
            out.clear();
            pack_matrix(&f, &mut out);
            pack_matrix(&b, &mut out);
            if !sane(&out) {
                return Err(SplittingError::Diverged { step, x: x + h });
            }
            if (step % every == 0 || step == n_steps)
                && observer(step, x0 + step as f64 * h, &out) == Control::Stop
            {
                break;
            }
        }
        Ok(out)
    }
}

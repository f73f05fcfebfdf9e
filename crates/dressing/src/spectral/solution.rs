//! Potentials built from solutions of the chain (fbtop) and the top (Bog2):
//! `U = −F' + F² + B` (ufb), with F' taken from the right-hand side (never by finite
//! differences); for the top `U = Ω² − Ω' + P` (schbog) and its symmetrisation
//! `Ũ = S U S⁻¹`, `S² = J` (proof of Theorem 4), on which spectra are computed.
//!
//! A periodic solution's period is found by the tool: the trajectory is followed with DOP853
//! and a section through the initial point, transversal to the flow, is watched by event
//! location; the first return to the section within a small distance of the initial state is
//! the period. The solution over one period is then stored as dense output at a tight
//! tolerance and the potential is evaluated from it (and extended periodically).

use crate::chain::{Chain, ChainState};
use crate::linalg::CMat;
use crate::ode::{Control, DenseSolution, Dop853, Dop853Options, OdeError, OdeSystem};
use crate::spectral::Potential;
use crate::top::{RMat, Top, TopState};
use num_complex::Complex64;

/// Errors in building a potential from a solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SolutionError {
    /// The integration failed.
    #[error("{0}")]
    Ode(#[from] OdeError),
    /// No return to the initial state was found.
    #[error(
        "no period found: the solution does not return to its initial state within x ≤ {0} \
         (it may be quasi-periodic; for a top use the algebraic route)"
    )]
    NoPeriod(f64),
    /// The state is at rest (the flow vanishes), so the period is undefined.
    #[error("the initial state is an equilibrium: the potential is constant, give it directly")]
    Equilibrium,
}

/// The largest number of steps of a period search ([`find_period`]): a solution that is not
/// periodic, or runs into a pole slowly, ends the search in seconds.
pub const PERIOD_SEARCH_MAX_STEPS: usize = 1_000_000;

/// Find the period of the solution of `sys` through `y0`: the first x in (0, x_max] where the
/// trajectory crosses the hyperplane through y0 orthogonal to f(y0) in the direction of the
/// flow and returns to within `rel_tol` of y0 (relative to |y0| + 1). The integration stops
/// there, and after [`PERIOD_SEARCH_MAX_STEPS`] steps at the latest.
pub fn find_period<S: OdeSystem>(
    sys: &mut S,
    y0: &[f64],
    x_max: f64,
    rel_tol: f64,
) -> Result<f64, SolutionError> {
    let n = y0.len();
    let mut f0 = vec![0.0; n];
    sys.rhs(0.0, y0, &mut f0);
    let fnorm = f0.iter().map(|v| v * v).sum::<f64>().sqrt();
    if fnorm == 0.0 {
        return Err(SolutionError::Equilibrium);
    }
    let scale = 1.0 + y0.iter().map(|v| v * v).sum::<f64>().sqrt();
    let section = |y: &[f64]| -> f64 {
        y.iter()
            .zip(y0)
            .zip(&f0)
            .map(|((a, b), f)| (a - b) * f)
            .sum::<f64>()
    };
    let mut ode = Dop853::new(Dop853Options {
        rtol: 1e-13,
        atol: 1e-15,
        max_steps: PERIOD_SEARCH_MAX_STEPS,
        ..Dop853Options::default()
    });
    // the crossings of the section are found at the step ends and refined by bisection on
    // the dense output; the run stops at the first one that returns to y0
    let mut g_prev = 0.0;
    let mut found = None;
    let mut buf = vec![0.0; n];
    ode.solve(sys, 0.0, y0, x_max, &mut [], |st| {
        let g1 = section(st.y_new());
        if g_prev < 0.0 && g1 >= 0.0 {
            let (mut a, mut b) = (st.x_old(), st.x_new());
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                if m <= a || m >= b {
                    break;
                }
                st.eval(m, &mut buf);
                if section(&buf) < 0.0 {
                    a = m;
                } else {
                    b = m;
                }
            }
            st.eval(b, &mut buf);
            let dist = buf
                .iter()
                .zip(y0)
                .map(|(p, q)| (p - q) * (p - q))
                .sum::<f64>()
                .sqrt();
            if b > 1e-9 * x_max && dist <= rel_tol * scale {
                found = Some(b);
                return Control::Stop;
            }
        }
        g_prev = g1;
        Control::Continue
    })?;
    if let Some(t) = found {
        return Ok(t);
    }
    Err(SolutionError::NoPeriod(x_max))
}

/// Integrate over [0, x1] and keep the dense output.
fn dense<S: OdeSystem>(sys: &mut S, y0: &[f64], x1: f64) -> Result<DenseSolution, SolutionError> {
    let mut ode = Dop853::new(Dop853Options {
        rtol: 1e-13,
        atol: 1e-15,
        ..Dop853Options::default()
    });
    let mut sol = DenseSolution::new();
    ode.solve(sys, 0.0, y0, x1, &mut [], |st| {
        sol.push(st);
        Control::Continue
    })?;
    Ok(sol)
}

#[derive(Debug, Clone)]
enum Source {
    Chain(Box<Chain>),
    Top { top: Box<Top>, sqrt_j: Vec<f64> },
}

/// `U(x)` from a stored solution: (ufb) for the chain, `S(Ω² − Ω' + P)S⁻¹` for the top.
#[derive(Debug, Clone)]
pub struct SolutionPotential {
    source: Source,
    sol: DenseSolution,
    period: Option<f64>,
    real: bool,
    /// Largest relative asymmetry ‖Ũ − Ũᵀ‖/‖Ũ‖ seen on a check grid (for the top, of
    /// S U S⁻¹: round-off by the identity in the proof of Theorem 4, erratum E2; for the
    /// chain, of U itself).
    pub asymmetry: f64,
}

impl SolutionPotential {
    /// The symmetrised potential `Ũ = S U S⁻¹` of the top (schbog), (Utoptil), over one period
    /// found by [`find_period`] (searching up to `x_max`).
    pub fn from_top(top: &Top, s: &TopState, x_max: f64) -> Result<Self, SolutionError> {
        let mut t = Top::new(top.j().to_vec(), false).expect("valid top");
        let st = TopState {
            omega: s.omega.clone(),
            p: s.p.clone(),
            g: None,
        };
        let y0 = t.pack(&st);
        let period = find_period(&mut t, &y0, x_max, 1e-8)?;
        let sol = dense(&mut t, &y0, period)?;
        let sqrt_j = top.j().iter().map(|v| v.sqrt()).collect();
        let mut pot = SolutionPotential {
            source: Source::Top {
                top: Box::new(t),
                sqrt_j,
            },
            sol,
            period: Some(period),
            real: true,
            asymmetry: 0.0,
        };
        let mut worst = 0.0f64;
        let d = top.dim();
        for k in 0..64 {
            let u = pot.unsymmetrised(period * k as f64 / 64.0);
            let su = CMat::from_fn(d, d, |i, j| {
                u[(i, j)] * (top.j()[i].sqrt() / top.j()[j].sqrt())
            });
            let a = (&su - su.transpose()).norm() / su.norm().max(1e-300);
            worst = worst.max(a);
        }
        pot.asymmetry = worst;
        Ok(pot)
    }

    /// The potential (ufb) `U = −F' + F² + B` of a chain solution; periodic if a period is
    /// found up to `x_max`, otherwise stored on [0, x_max] (not periodic).
    pub fn from_chain(chain: &Chain, s: &ChainState, x_max: f64) -> Result<Self, SolutionError> {
        let mut ch = chain.clone();
        let y0 = s.pack();
        let period = match find_period(&mut ch, &y0, x_max, 1e-8) {
            Ok(t) => Some(t),
            Err(SolutionError::NoPeriod(_)) => None,
            Err(e) => return Err(e),
        };
        let sol = dense(&mut ch, &y0, period.unwrap_or(x_max))?;
        let real = chain.alpha().im == 0.0
            && chain.c().iter().all(|z| z.im == 0.0)
            && y0.iter().skip(1).step_by(2).all(|v| *v == 0.0);
        let mut pot = SolutionPotential {
            source: Source::Chain(Box::new(ch)),
            sol,
            period,
            real,
            asymmetry: 0.0,
        };
        // symmetric potentials arise from the reductions (symf), (symv): detect it on a grid
        let span = period.unwrap_or(x_max);
        let mut worst = 0.0f64;
        for k in 0..64 {
            let u = pot.unsymmetrised(span * k as f64 / 64.0);
            worst = worst.max((&u - u.transpose()).norm() / u.norm().max(1e-300));
        }
        pot.asymmetry = worst;
        Ok(pot)
    }

    /// The period found, if any.
    pub fn found_period(&self) -> Option<f64> {
        self.period
    }

    fn state(&self, x: f64) -> Vec<f64> {
        let (a, b) = self.sol.x_range();
        let x = match self.period {
            Some(t) => x.rem_euclid(t),
            None => x.clamp(a.min(b), a.max(b)),
        };
        let mut y = vec![0.0; self.sol.dim()];
        self.sol.eval(x, &mut y);
        y
    }

    fn unsymmetrised(&self, x: f64) -> CMat {
        match &self.source {
            Source::Top { top, .. } => {
                let y = self.state(x);
                let s = top.unpack(&y);
                let ds = top.derivative(&s);
                let u: RMat = &s.omega * &s.omega - &ds.omega + &s.p;
                u.map(|v| Complex64::new(v, 0.0))
            }
            Source::Chain(ch) => {
                let y = self.state(x);
                let d = ch.dim();
                let s = ChainState::unpack(d, &y);
                let mut c = ch.clone();
                let ds = c.derivative(&s);
                -&ds.f + &s.f * &s.f + &s.b
            }
        }
    }
}

impl Potential for SolutionPotential {
    fn dim(&self) -> usize {
        match &self.source {
            Source::Top { top, .. } => top.dim(),
            Source::Chain(c) => c.dim(),
        }
    }

    fn eval_into(&self, x: f64, out: &mut CMat) {
        let u = self.unsymmetrised(x);
        match &self.source {
            Source::Top { sqrt_j, .. } => {
                let d = sqrt_j.len();
                for i in 0..d {
                    for j in 0..d {
                        out[(i, j)] = u[(i, j)] * (sqrt_j[i] / sqrt_j[j]);
                    }
                }
                // S U S⁻¹ is symmetric on solutions (Theorem 4); remove the round-off part
                for i in 0..d {
                    for j in i + 1..d {
                        let m = 0.5 * (out[(i, j)] + out[(j, i)]);
                        out[(i, j)] = m;
                        out[(j, i)] = m;
                    }
                }
            }
            Source::Chain(_) => out.copy_from(&u),
        }
    }

    fn period(&self) -> Option<f64> {
        self.period
    }

    fn is_real(&self) -> bool {
        self.real
    }

    /// The top's `S U S⁻¹` is symmetric by Theorem 4; a chain's potential is taken as
    /// symmetric when its asymmetry on the check grid is round-off (≤ 1e-12).
    fn is_symmetric(&self) -> bool {
        matches!(self.source, Source::Top { .. }) || self.asymmetry <= 1e-12
    }
}

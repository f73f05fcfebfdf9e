//! The classical fixed-step Runge–Kutta method of order 4 (Kutta 1901).

use super::{
    all_finite, check_common, max_norm, Control, OdeError, OdeSystem, Outcome, Stats, StopReason,
    DEFAULT_BLOWUP_NORM,
};

/// Integrates `y' = f(x, y)` from `x0` to `x_end` with `n_steps` equal steps of the classical
/// RK4 method, calling `observer(x, y)` after each step; the last step lands exactly on
/// `x_end`. Same error checks as [`super::Dop853`]: non-finite right-hand side or state
/// ([`OdeError::NonFinite`]), max-norm above [`DEFAULT_BLOWUP_NORM`]
/// ([`OdeError::BlowUp`]), a step with `x + h == x` ([`OdeError::StepSizeUnderflow`]) and
/// invalid input ([`OdeError::InvalidOption`]). `Outcome::events` is always empty.
pub fn rk4<S: OdeSystem, O: FnMut(f64, &[f64]) -> Control>(
    sys: &mut S,
    x0: f64,
    y0: &[f64],
    x_end: f64,
    n_steps: usize,
    observer: O,
) -> Result<Outcome, OdeError> {
    rk4_with_limit(sys, x0, y0, x_end, n_steps, DEFAULT_BLOWUP_NORM, observer)
}

/// [`rk4`] with a given blow-up limit on the max-norm of `y` (`f64::INFINITY` disables it).
pub fn rk4_with_limit<S: OdeSystem, O: FnMut(f64, &[f64]) -> Control>(
    sys: &mut S,
    x0: f64,
    y0: &[f64],
    x_end: f64,
    n_steps: usize,
    blowup_norm: f64,
    mut observer: O,
) -> Result<Outcome, OdeError> {
    let n = sys.dim();
    check_common(n, x0, y0, x_end, blowup_norm)?;
    if n_steps == 0 {
        return Err(OdeError::InvalidOption(
            "n_steps must be positive".to_string(),
        ));
    }
    let mut stats = Stats::default();
    let mut y = y0.to_vec();
    if x_end == x0 {
        return Ok(Outcome {
            x: x0,
            y,
            stats,
            reason: StopReason::Reached,
            events: Vec::new(),
        });
    }
    let mut k1 = vec![0.0; n];
    let mut k2 = vec![0.0; n];
    let mut k3 = vec![0.0; n];
    let mut k4 = vec![0.0; n];
    let mut yt = vec![0.0; n];
    let mut x = x0;
    for i in 0..n_steps {
        let x_new = if i + 1 == n_steps {
            x_end
        } else {
            x0 + (x_end - x0) * ((i + 1) as f64 / n_steps as f64)
        };
        let h = x_new - x;
        if h == 0.0 || x + h == x {
            return Err(OdeError::StepSizeUnderflow { x, h });
        }
        let xm = x + 0.5 * h;
        sys.rhs(x, &y, &mut k1);
        for j in 0..n {
            yt[j] = y[j] + 0.5 * h * k1[j];
        }
        sys.rhs(xm, &yt, &mut k2);
        for j in 0..n {
            yt[j] = y[j] + 0.5 * h * k2[j];
        }
        sys.rhs(xm, &yt, &mut k3);
        for j in 0..n {
            yt[j] = y[j] + h * k3[j];
        }
        sys.rhs(x_new, &yt, &mut k4);
        stats.n_rhs += 4;
        for j in 0..n {
            yt[j] = y[j] + h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
        }
        if !all_finite(&yt) {
            return Err(OdeError::NonFinite { x });
        }
        std::mem::swap(&mut y, &mut yt);
        x = x_new;
        stats.n_accepted += 1;
        let control = observer(x, &y);
        if control == Control::Stop {
            return Ok(Outcome {
                x,
                y,
                stats,
                reason: StopReason::Observer,
                events: Vec::new(),
            });
        }
        let norm = max_norm(&y);
        if norm > blowup_norm {
            return Err(OdeError::BlowUp {
                x,
                norm,
                limit: blowup_norm,
            });
        }
    }
    Ok(Outcome {
        x,
        y,
        stats,
        reason: StopReason::Reached,
        events: Vec::new(),
    })
}

//! Tests of the ODE integrators against exact solutions, convergence orders and the
//! documented error behaviour. Each tolerance is justified by the method's error next to
//! the assert; the measured values are printed (`cargo test -- --nocapture`).

use std::f64::consts::{FRAC_PI_2, PI};

use dressing::ode::dop853::{DenseSolution, Dop853, Dop853Options};
use dressing::ode::magnus::{self, expm, magnus_exponent, propagate, MagnusOrder};
use dressing::ode::rk4::rk4;
use dressing::ode::{from_fn, Control, Direction, Event, OdeError, OdeSystem, StopReason};
use nalgebra::DMatrix;
use num_complex::Complex64;

// ---------------------------------------------------------------- test systems

/// y' = y.
fn exp_sys() -> impl OdeSystem {
    from_fn(1, |_x, y: &[f64], dy: &mut [f64]| dy[0] = y[0])
}

/// Harmonic oscillator y0' = y1, y1' = -y0; from (1, 0) the solution is (cos x, -sin x).
fn oscillator() -> impl OdeSystem {
    from_fn(2, |_x, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -y[0];
    })
}

/// y' = cos(x) y, y(0) = 1: y = exp(sin x). Non-autonomous, so it depends on the nodes c_i
/// (with c12 = c13 = 0 instead of 1 the method would not even be consistent in x).
fn exp_sin_sys() -> impl OdeSystem {
    from_fn(1, |x: f64, y: &[f64], dy: &mut [f64]| {
        dy[0] = x.cos() * y[0]
    })
}

/// Kepler two-body problem (μ = 1): q'' = -q / |q|³, state (q1, q2, p1, p2).
fn kepler_sys() -> impl OdeSystem {
    from_fn(4, |_x, y: &[f64], dy: &mut [f64]| {
        let r2 = y[0] * y[0] + y[1] * y[1];
        let r3 = r2 * r2.sqrt();
        dy[0] = y[2];
        dy[1] = y[3];
        dy[2] = -y[0] / r3;
        dy[3] = -y[1] / r3;
    })
}

/// Exact Kepler orbit with a = 1, eccentricity e, pericentre at t = 0 on the +x axis:
/// solves Kepler's equation E − e sin E = t by Newton's method.
fn kepler_exact(e: f64, t: f64) -> [f64; 4] {
    let m = t.rem_euclid(2.0 * PI);
    let mut big_e = if e > 0.8 { PI } else { m };
    for _ in 0..50 {
        let d = (big_e - e * big_e.sin() - m) / (1.0 - e * big_e.cos());
        big_e -= d;
        if d.abs() < 1e-16 {
            break;
        }
    }
    let (s, c) = big_e.sin_cos();
    let w = (1.0 - e * e).sqrt();
    let den = 1.0 - e * c;
    [c - e, w * s, -s / den, w * c / den]
}

fn kepler_y0(e: f64) -> [f64; 4] {
    kepler_exact(e, 0.0)
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn opts(rtol: f64, atol: f64) -> Dop853Options {
    Dop853Options {
        rtol,
        atol,
        ..Default::default()
    }
}

fn solve<S: OdeSystem>(
    sys: &mut S,
    o: Dop853Options,
    x0: f64,
    y0: &[f64],
    x1: f64,
) -> dressing::ode::Outcome {
    Dop853::new(o)
        .solve(sys, x0, y0, x1, &mut [], |_| Control::Continue)
        .expect("integration failed")
}

// ---------------------------------------------------------------- DOP853: exact solutions

#[test]
fn dop853_exponential() {
    let out = solve(&mut exp_sys(), Dop853Options::default(), 0.0, &[1.0], 5.0);
    let rel = (out.y[0] / 5f64.exp() - 1.0).abs();
    eprintln!("y'=y: rel err {rel:e}, stats {:?}", out.stats);
    // Global relative error of a tolerance-controlled 8th-order method: a small multiple
    // of rtol = 1e-10 (here 5 units of x with errors accumulating): bound 1e-9.
    assert!(rel < 1e-9);
    assert_eq!(out.x, 5.0);
    assert_eq!(out.reason, StopReason::Reached);
}

#[test]
fn dop853_harmonic_oscillator() {
    let x1: f64 = 20.0;
    let out = solve(
        &mut oscillator(),
        Dop853Options::default(),
        0.0,
        &[1.0, 0.0],
        x1,
    );
    let err = max_diff(&out.y, &[x1.cos(), -x1.sin()]);
    eprintln!("oscillator: err {err:e}, stats {:?}", out.stats);
    // ~3 periods; global error grows linearly (phase error), per unit length about rtol:
    // bound 20 · 1e-10 · 5.
    assert!(err < 1e-8);
}

#[test]
fn dop853_nonautonomous_exp_sin() {
    let x1: f64 = 10.0;
    let out = solve(
        &mut exp_sin_sys(),
        Dop853Options::default(),
        0.0,
        &[1.0],
        x1,
    );
    let err = (out.y[0] - x1.sin().exp()).abs();
    eprintln!("exp(sin x): err {err:e}, stats {:?}", out.stats);
    // y is bounded by e and the problem is not error-amplifying on average: a few rtol.
    assert!(err < 1e-9);
}

#[test]
fn dop853_kepler_eccentricity_half() {
    let e = 0.5;
    let t1 = 3.0 * 2.0 * PI + 1.0;
    let out = solve(
        &mut kepler_sys(),
        opts(1e-12, 1e-14),
        0.0,
        &kepler_y0(e),
        t1,
    );
    let exact = kepler_exact(e, t1);
    let err = max_diff(&out.y, &exact);
    eprintln!("kepler: err {err:e}, stats {:?}", out.stats);
    // Kepler's phase error grows linearly in t (and the velocity at pericentre is ~1.7):
    // over ~3 orbits a few hundred times rtol = 1e-12 is the expected size; bound 1e-9.
    assert!(err < 1e-9);
}

/// Tolerance proportionality: the global error is proportional to the tolerance. Hairer's
/// controller makes the estimate err ≈ C h^8 equal to tol, so the local error C' h^9 is
/// ∝ tol^(9/8) and the number of steps ∝ tol^(-1/8): global error ∝ tol.
#[test]
fn dop853_error_scales_with_rtol() {
    let x1: f64 = 20.0;
    let exact = [x1.cos(), -x1.sin()];
    let mut errs = Vec::new();
    for &tol in &[1e-6, 1e-8, 1e-10, 1e-12, 1e-14] {
        let out = solve(&mut oscillator(), opts(tol, tol), 0.0, &[1.0, 0.0], x1);
        let err = max_diff(&out.y, &exact);
        eprintln!("tol {tol:e}: err {err:e}, steps {}", out.stats.n_accepted);
        errs.push((tol, err, out.stats.n_accepted as f64));
    }
    for w in errs.windows(2) {
        let slope = (w[0].1 / w[1].1).log10() / (w[0].0 / w[1].0).log10();
        let step_growth = w[1].2 / w[0].2;
        eprintln!("slope {slope}, steps x{step_growth}");
        // Slope 1 up to the discreteness of the step sequence (±0.15).
        assert!((0.85..=1.15).contains(&slope), "slope {slope}");
        // Steps grow like 100^(1/8) = 1.78 per two decades of tol (band 1.5 .. 2.1).
        assert!((1.5..=2.1).contains(&step_growth), "steps x{step_growth}");
    }
    for &(tol, err, _) in &errs {
        // The constant is moderate: 3 periods with sk ≈ 2 tol give err ≈ 3 tol; bound 10 tol.
        assert!(err < 10.0 * tol, "tol {tol}: err {err}");
    }
}

// ---------------------------------------------------------------- DOP853: orders

/// Order 8 by halving a fixed step on y' = cos(x) y over [0, 4].
#[test]
fn dop853_fixed_step_order_8() {
    let x1: f64 = 4.0;
    let exact = x1.sin().exp();
    let mut errs = Vec::new();
    for &n in &[8usize, 16, 32] {
        let out = Dop853::new(Dop853Options::default())
            .solve_fixed(&mut exp_sin_sys(), 0.0, &[1.0], x1, n, &mut [], |_| {
                Control::Continue
            })
            .unwrap();
        assert_eq!(out.stats.n_accepted, n);
        errs.push((out.y[0] - exact).abs());
    }
    for w in errs.windows(2) {
        let p = (w[0] / w[1]).log2();
        eprintln!("errors {:e} {:e}: observed order {p}", w[0], w[1]);
        // Global error C h^8 (1 + O(h)): halving h divides it by 2^8 = 256 up to the O(h)
        // correction, which at h = 0.5 .. 0.125 changes the exponent by a few tenths.
        assert!((7.5..=8.7).contains(&p), "observed order {p}");
    }
}

/// The dense output has order 7: from exact initial data, one step of length h has an
/// interpolation error C(s) h^8 inside the step (ratio 2^8 when halving h) while the step
/// end has local error h^9 (ratio 2^9).
#[test]
fn dop853_dense_output_order_7() {
    let x0: f64 = 0.3;
    let y0 = [x0.sin().exp()];
    let mut inner = Vec::new();
    let mut end = Vec::new();
    for &h in &[0.4, 0.2, 0.1] {
        let mut worst: f64 = 0.0;
        let mut end_err = 0.0;
        Dop853::new(Dop853Options::default())
            .solve_fixed(&mut exp_sin_sys(), x0, &y0, x0 + h, 1, &mut [], |st| {
                for k in 1..10 {
                    let x = x0 + h * k as f64 / 10.0;
                    let e = (st.eval_component(0, x) - x.sin().exp()).abs();
                    worst = worst.max(e);
                }
                end_err = (st.y_new()[0] - st.x_new().sin().exp()).abs();
                Control::Continue
            })
            .unwrap();
        inner.push(worst);
        end.push(end_err);
    }
    for i in 0..2 {
        let p_in = (inner[i] / inner[i + 1]).log2();
        let p_end = (end[i] / end[i + 1]).log2();
        eprintln!(
            "dense: inner {:e} -> {:e} (exp {p_in}), end {:e} -> {:e} (exp {p_end})",
            inner[i],
            inner[i + 1],
            end[i],
            end[i + 1]
        );
        // Interpolation error exponent 8 = order 7 + 1; band ±0.6 for the O(h) correction.
        assert!((7.4..=8.6).contains(&p_in), "dense exponent {p_in}");
    }
}

/// Dense output of an adaptive run is accurate everywhere to tolerance level.
#[test]
fn dop853_dense_solution_accuracy() {
    let mut sol = DenseSolution::new();
    let x1: f64 = 10.0;
    let mut end_err: f64 = 0.0;
    Dop853::new(Dop853Options::default())
        .solve(&mut exp_sin_sys(), 0.0, &[1.0], x1, &mut [], |st| {
            sol.push(st);
            end_err = end_err.max((st.y_new()[0] - st.x_new().sin().exp()).abs());
            Control::Continue
        })
        .unwrap();
    assert_eq!(sol.x_range(), (0.0, x1));
    let mut worst: f64 = 0.0;
    let mut y = [0.0];
    for k in 0..=2000 {
        let x = x1 * k as f64 / 2000.0;
        sol.eval(x, &mut y).unwrap();
        worst = worst.max((y[0] - x.sin().exp()).abs());
    }
    eprintln!(
        "dense solution: {} steps, max err {worst:e}, max err at step ends {end_err:e}",
        sol.n_steps()
    );
    // The dense error is the global error at the step start (≤ end_err, printed) plus the
    // interpolation error C h^8 of the order-7 extension, which is larger than the
    // controlled local error C' h^9 by ~ C / (C' h) ≈ 40 at these step sizes (measured in
    // dop853_dense_output_order_7: 1.8e-8 vs 4.7e-10 at h = 0.4). With a local error
    // ≈ rtol · max|y| = 2.7e-10 this gives ~1e-8 at worst; observed 1.5e-9. Bound: 20 rtol
    // max|y| = 5.4e-9, i.e. tolerance level.
    assert!(end_err < 1e-10);
    assert!(worst < 20.0 * 1e-10 * 1f64.exp());
    assert!(sol.eval(-0.1, &mut y).is_none());
    assert!(sol.eval(x1 + 0.1, &mut y).is_none());
    assert!(sol.eval(1.0, &mut [0.0, 0.0]).is_none());
    assert_eq!(sol.eval_component(1, 1.0), None);
}

// ---------------------------------------------------------------- DOP853: events

#[test]
fn dop853_events_zeros_of_cos() {
    let mut events = [Event::new(|_x, y: &[f64]| y[0], Direction::Both, false)];
    let out = Dop853::new(opts(1e-13, 1e-15))
        .solve(
            &mut oscillator(),
            0.0,
            &[1.0, 0.0],
            10.0,
            &mut events,
            |_| Control::Continue,
        )
        .unwrap();
    assert_eq!(out.reason, StopReason::Reached);
    let xs: Vec<f64> = out.events.iter().map(|h| h.x).collect();
    eprintln!("zeros of cos: {xs:?}");
    assert_eq!(xs.len(), 3);
    for (k, hit) in out.events.iter().enumerate() {
        let exact = FRAC_PI_2 + k as f64 * PI;
        eprintln!("zero {k}: err {:e}", hit.x - exact);
        // The root is exact on the interpolant (Brent to ~1e-16 relative); its error is the
        // interpolant's error ≈ global error ≈ a few rtol = 1e-13 · x, divided by |g'| = 1.
        assert!((hit.x - exact).abs() < 1e-12);
        assert!((hit.y[1] - (-exact.sin())).abs() < 1e-12);
        assert_eq!(hit.index, 0);
    }
}

#[test]
fn dop853_terminal_event_stops() {
    // y0 = cos x rises through zero at 3π/2 (falls at π/2, which must be ignored).
    let mut events = [
        Event::new(|_x, y: &[f64]| y[0], Direction::Rising, true),
        Event::new(|x, _y: &[f64]| x - 1.0, Direction::Both, false),
    ];
    let mut last_x = f64::NAN;
    let mut last_y = vec![];
    let out = Dop853::new(opts(1e-13, 1e-15))
        .solve(
            &mut oscillator(),
            0.0,
            &[1.0, 0.0],
            20.0,
            &mut events,
            |st| {
                last_x = st.x_new();
                last_y = st.y_new().to_vec();
                Control::Continue
            },
        )
        .unwrap();
    let exact = 1.5 * PI;
    eprintln!("terminal event at {} (err {:e})", out.x, out.x - exact);
    assert_eq!(out.reason, StopReason::Event(0));
    // Same accuracy argument as for the non-terminal zeros.
    assert!((out.x - exact).abs() < 1e-12);
    assert!((out.y[1] - 1.0).abs() < 1e-12);
    // The observer's last step was truncated at the event.
    assert_eq!(last_x, out.x);
    assert_eq!(last_y, out.y);
    // The non-terminal time event at x = 1 was recorded first, exactly (g linear).
    assert_eq!(out.events.len(), 2);
    assert_eq!(out.events[0].index, 1);
    assert!((out.events[0].x - 1.0).abs() < 1e-15);
    assert_eq!(out.events[1].index, 0);
}

// ---------------------------------------------------------------- DOP853: backwards

#[test]
fn dop853_backward_integration() {
    let out = solve(&mut exp_sys(), Dop853Options::default(), 0.0, &[1.0], -3.0);
    let rel = (out.y[0] / (-3f64).exp() - 1.0).abs();
    eprintln!("backward y'=y: rel err {rel:e}");
    // Backwards y' = y is contracting: relative error a few rtol.
    assert!(rel < 1e-9);
    assert_eq!(out.x, -3.0);

    // Oscillator from 0 back to -5 with the zeros of cos at -π/2 and -3π/2, and a dense
    // solution over a decreasing x.
    let mut events = [Event::new(|_x, y: &[f64]| y[0], Direction::Both, false)];
    let mut sol = DenseSolution::new();
    let out = Dop853::new(opts(1e-13, 1e-15))
        .solve(
            &mut oscillator(),
            0.0,
            &[1.0, 0.0],
            -5.0,
            &mut events,
            |st| {
                sol.push(st);
                Control::Continue
            },
        )
        .unwrap();
    assert!(max_diff(&out.y, &[(-5f64).cos(), 5f64.sin()]) < 1e-11);
    assert_eq!(out.events.len(), 2);
    assert!((out.events[0].x + FRAC_PI_2).abs() < 1e-12);
    assert!((out.events[1].x + 1.5 * PI).abs() < 1e-12);
    assert_eq!(sol.x_range(), (-5.0, 0.0));
    let mut y = [0.0; 2];
    sol.eval(-2.5, &mut y).unwrap();
    assert!(max_diff(&y, &[(-2.5f64).cos(), 2.5f64.sin()]) < 1e-11);
}

// ---------------------------------------------------------------- DOP853: failures

#[test]
fn dop853_blow_up_near_one() {
    // y' = y², y(0) = 1: y = 1/(1 − x) blows up at x = 1.
    let mut sys = from_fn(1, |_x, y: &[f64], dy: &mut [f64]| dy[0] = y[0] * y[0]);
    let mut last = 0.0;
    let err = Dop853::new(Dop853Options::default())
        .solve(&mut sys, 0.0, &[1.0], 2.0, &mut [], |st| {
            last = st.x_new();
            Control::Continue
        })
        .unwrap_err();
    eprintln!("blow-up: {err}; observer's last x = {last}");
    let x = match err {
        OdeError::BlowUp { x, norm, limit } => {
            assert!(norm > limit && limit == 1e14);
            x
        }
        OdeError::StepSizeUnderflow { x, .. } => x,
        other => panic!("unexpected error {other:?}"),
    };
    // The numerical solution is 1/(x* − x) with a blow-up point x* shifted from 1 by the
    // relative global error accumulated on [0, 1) (a few rtol = 1e-10 · the O(1) distance):
    // |x* − 1| ≲ 1e-10 (observed ~8e-12); the run ends within ~1e-14 of x*. Bound 1e-9.
    assert!((x - 1.0).abs() < 1e-9, "x = {x}");
    assert!((1.0 - last).abs() < 1e-9);
    assert_eq!(last, x);
}

#[test]
fn dop853_non_finite_rhs() {
    // The right-hand side is NaN beyond x = 0.5: the run ends there with NonFinite.
    let mut sys = from_fn(1, |x: f64, _y: &[f64], dy: &mut [f64]| {
        dy[0] = if x > 0.5 { f64::NAN } else { 1.0 };
    });
    let mut last = 0.0;
    let err = Dop853::new(Dop853Options::default())
        .solve(&mut sys, 0.0, &[0.0], 1.0, &mut [], |st| {
            last = st.x_new();
            Control::Continue
        })
        .unwrap_err();
    eprintln!("non-finite: {err}");
    match err {
        OdeError::NonFinite { x } => {
            // Steps are shrunk by 10 until they underflow at ~1e-15 relative.
            assert!((x - 0.5).abs() < 1e-12, "x = {x}");
            assert_eq!(x, last);
        }
        other => panic!("unexpected {other:?}"),
    }
    // Non-finite at the start.
    let mut sys = from_fn(1, |_x, _y: &[f64], dy: &mut [f64]| dy[0] = f64::INFINITY);
    let err = Dop853::new(Dop853Options::default())
        .solve(&mut sys, 0.0, &[0.0], 1.0, &mut [], |_| Control::Continue)
        .unwrap_err();
    assert_eq!(err, OdeError::NonFinite { x: 0.0 });
}

#[test]
fn dop853_invalid_options() {
    let bad = |o: Dop853Options, y0: &[f64], x1: f64| {
        let r = Dop853::new(o).solve(&mut oscillator(), 0.0, y0, x1, &mut [], |_| {
            Control::Continue
        });
        matches!(r, Err(OdeError::InvalidOption(_)))
    };
    let y0 = [1.0, 0.0];
    let d = Dop853Options::default();
    assert!(bad(opts(0.0, 1e-12), &y0, 1.0));
    assert!(bad(opts(-1e-8, 1e-12), &y0, 1.0));
    assert!(bad(opts(f64::NAN, 1e-12), &y0, 1.0));
    assert!(bad(opts(1e-17, 1e-12), &y0, 1.0));
    assert!(bad(opts(1e-8, -1.0), &y0, 1.0));
    assert!(bad(
        Dop853Options {
            h_init: Some(0.0),
            ..d
        },
        &y0,
        1.0
    ));
    assert!(bad(
        Dop853Options {
            h_init: Some(-0.1),
            ..d
        },
        &y0,
        1.0
    ));
    assert!(bad(
        Dop853Options {
            h_max: Some(0.0),
            ..d
        },
        &y0,
        1.0
    ));
    assert!(bad(Dop853Options { max_steps: 0, ..d }, &y0, 1.0));
    assert!(bad(
        Dop853Options {
            blowup_norm: -1.0,
            ..d
        },
        &y0,
        1.0
    ));
    assert!(bad(d, &y0, f64::NAN));
    assert!(bad(d, &y0, f64::INFINITY));
    assert!(bad(d, &[1.0], 1.0));
    assert!(bad(d, &[1.0, f64::NAN], 1.0));
    assert!(!bad(d, &y0, 1.0));
    let r = Dop853::new(d).solve_fixed(&mut oscillator(), 0.0, &y0, 1.0, 0, &mut [], |_| {
        Control::Continue
    });
    assert!(matches!(r, Err(OdeError::InvalidOption(_))));
}

#[test]
fn dop853_too_many_steps_keeps_observed_steps() {
    let mut seen = Vec::new();
    let err = Dop853::new(Dop853Options {
        max_steps: 10,
        ..Default::default()
    })
    .solve(&mut oscillator(), 0.0, &[1.0, 0.0], 1000.0, &mut [], |st| {
        seen.push(st.x_new());
        Control::Continue
    })
    .unwrap_err();
    match err {
        OdeError::TooManySteps { x, max_steps } => {
            assert_eq!(max_steps, 10);
            assert!(!seen.is_empty() && seen.len() <= 10);
            assert_eq!(*seen.last().unwrap(), x);
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn dop853_observer_stop_and_trivial_interval() {
    let mut count = 0;
    let out = Dop853::new(Dop853Options::default())
        .solve(&mut oscillator(), 0.0, &[1.0, 0.0], 100.0, &mut [], |_| {
            count += 1;
            if count == 3 {
                Control::Stop
            } else {
                Control::Continue
            }
        })
        .unwrap();
    assert_eq!(out.reason, StopReason::Observer);
    assert_eq!(out.stats.n_accepted, 3);
    assert!(max_diff(&out.y, &[out.x.cos(), -out.x.sin()]) < 1e-9);
    let out = solve(
        &mut oscillator(),
        Dop853Options::default(),
        2.0,
        &[1.0, 0.0],
        2.0,
    );
    assert_eq!(out.y, vec![1.0, 0.0]);
    assert_eq!(out.stats.n_rhs, 0);
}

#[test]
fn error_messages_name_x() {
    let e = OdeError::StepSizeUnderflow {
        x: 1.2345,
        h: 3e-16,
    };
    assert_eq!(
        e.to_string(),
        "the step size underflowed at x = 1.2345 (h = 3e-16): the solution probably has a \
         singularity there"
    );
    assert!(OdeError::NonFinite { x: 0.5 }
        .to_string()
        .contains("x = 0.5"));
    let b = OdeError::BlowUp {
        x: 0.9,
        norm: 2e14,
        limit: 1e14,
    }
    .to_string();
    assert!(
        b.contains("x = 0.9") && b.contains("2e14") && b.contains("1e14"),
        "{b}"
    );
    let t = OdeError::TooManySteps {
        x: 3.0,
        max_steps: 7,
    }
    .to_string();
    assert!(t.contains("x = 3") && t.contains('7'), "{t}");
}

#[test]
fn dense_solution_rejects_misfits() {
    let mut steps = Vec::new();
    Dop853::new(Dop853Options::default())
        .solve(&mut oscillator(), 0.0, &[1.0, 0.0], 2.0, &mut [], |st| {
            steps.push(st.to_owned());
            Control::Continue
        })
        .unwrap();
    assert!(steps.len() >= 2);
    let mut sol = DenseSolution::new();
    assert!(sol.x_range().0.is_nan());
    sol.try_push(&steps[0].as_step()).unwrap();
    // A gap (skipping step 1) is rejected, then the right one fits.
    assert!(sol.try_push(&steps[2 % steps.len()].as_step()).is_err() || steps.len() == 2);
    sol.try_push(&steps[1].as_step()).unwrap();
    assert_eq!(sol.n_steps(), 2);
    assert_eq!(sol.dim(), 2);
}

// ---------------------------------------------------------------- RK4

#[test]
fn rk4_order_4() {
    let x1: f64 = 4.0;
    let exact = x1.sin().exp();
    let errs: Vec<f64> = [20usize, 40, 80]
        .iter()
        .map(|&n| {
            let out = rk4(&mut exp_sin_sys(), 0.0, &[1.0], x1, n, |_, _| {
                Control::Continue
            })
            .unwrap();
            assert_eq!(out.x, x1);
            assert_eq!(out.stats.n_rhs, 4 * n);
            (out.y[0] - exact).abs()
        })
        .collect();
    for w in errs.windows(2) {
        let p = (w[0] / w[1]).log2();
        eprintln!("rk4 errors {:e} {:e}: order {p}", w[0], w[1]);
        // Global error C h^4 (1 + O(h)): ratio ≈ 16, exponent 4 ± 0.3.
        assert!((3.7..=4.3).contains(&p), "observed order {p}");
    }
}

#[test]
fn rk4_exact_solutions() {
    // For y' = f(x) RK4 is Simpson's rule, exact for cubic f.
    let mut sys = from_fn(1, |x: f64, _y: &[f64], dy: &mut [f64]| {
        dy[0] = 1.0 - 2.0 * x + 3.0 * x * x * x
    });
    let mut xs = Vec::new();
    let out = rk4(&mut sys, 0.0, &[0.5], 3.0, 7, |x, _| {
        xs.push(x);
        Control::Continue
    })
    .unwrap();
    let exact = 0.5 + 3.0 - 9.0 + 0.75 * 81.0;
    // Exact up to rounding of 7 steps of size ~60.
    assert!((out.y[0] - exact).abs() < 1e-13);
    assert_eq!(xs.len(), 7);
    assert_eq!(*xs.last().unwrap(), 3.0);
    // y' = y: error bound h^4 / 120 · e^x · x ≈ 3e-12 · e^2 for h = 2e-3.
    let out = rk4(&mut exp_sys(), 0.0, &[1.0], 2.0, 1000, |_, _| {
        Control::Continue
    })
    .unwrap();
    let err = (out.y[0] - 2f64.exp()).abs();
    eprintln!("rk4 y'=y: err {err:e}");
    assert!(err < 1e-11);
    // Errors.
    assert!(matches!(
        rk4(&mut exp_sys(), 0.0, &[1.0], 1.0, 0, |_, _| {
            Control::Continue
        }),
        Err(OdeError::InvalidOption(_))
    ));
    let mut sq = from_fn(1, |_x, y: &[f64], dy: &mut [f64]| dy[0] = y[0] * y[0]);
    let r = rk4(&mut sq, 0.0, &[1.0], 2.0, 10, |_, _| Control::Continue);
    eprintln!("rk4 y'=y^2 over the singularity: {r:?}");
    assert!(matches!(
        r,
        Err(OdeError::BlowUp { .. }) | Err(OdeError::NonFinite { .. })
    ));
}

// ---------------------------------------------------------------- Magnus

fn cm(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// A = [[0, I], [U(x) − λ, 0]] with U real symmetric 2×2 (a matrix Mathieu / Hill
/// operator); A(x) and A(x') do not commute.
fn hill_a(lambda: Complex64) -> impl FnMut(f64) -> DMatrix<Complex64> {
    move |x: f64| {
        let u = [
            [2.0 * (2.0 * x).cos(), 0.5 * x.sin()],
            [0.5 * x.sin(), (x).cos() + 0.3],
        ];
        let mut a = DMatrix::from_element(4, 4, cm(0.0, 0.0));
        a[(0, 2)] = cm(1.0, 0.0);
        a[(1, 3)] = cm(1.0, 0.0);
        for i in 0..2 {
            for j in 0..2 {
                a[(2 + i, j)] = cm(u[i][j], 0.0) - if i == j { lambda } else { cm(0.0, 0.0) };
            }
        }
        a
    }
}

fn max_abs(m: &DMatrix<Complex64>) -> f64 {
    m.iter().map(|z| z.norm()).fold(0.0, f64::max)
}

/// Reference Ψ(x1) from DOP853 at rtol 1e-13 on the real packing of the complex 4×4 system.
fn dop853_reference(lambda: Complex64, x0: f64, x1: f64) -> DMatrix<Complex64> {
    let n = 4;
    let mut a_of = hill_a(lambda);
    let mut sys = from_fn(2 * n * n, move |x: f64, y: &[f64], dy: &mut [f64]| {
        let a = a_of(x);
        // y packs Ψ column-major: entry (i, j) at 2 (j n + i) (re), +1 (im).
        for j in 0..n {
            for i in 0..n {
                let mut acc = cm(0.0, 0.0);
                for k in 0..n {
                    let p = 2 * (j * n + k);
                    acc += a[(i, k)] * cm(y[p], y[p + 1]);
                }
                let p = 2 * (j * n + i);
                dy[p] = acc.re;
                dy[p + 1] = acc.im;
            }
        }
    });
    let mut y0 = vec![0.0; 2 * n * n];
    for i in 0..n {
        y0[2 * (i * n + i)] = 1.0;
    }
    let out = solve(&mut sys, opts(1e-13, 1e-15), x0, &y0, x1);
    DMatrix::from_fn(n, n, |i, j| {
        let p = 2 * (j * n + i);
        cm(out.y[p], out.y[p + 1])
    })
}

fn magnus_orders(order: MagnusOrder, ns: &[usize], lo: f64, hi: f64) {
    let lambda = cm(1.3, 0.2);
    let (x0, x1) = (0.0, 3.0);
    let reference = dop853_reference(lambda, x0, x1);
    let fine = propagate(MagnusOrder::Six, hill_a(lambda), x0, x1, 3000);
    let ref_gap = max_abs(&(&fine - &reference));
    eprintln!("reference: DOP853 vs Magnus-6 (3000 steps) differ by {ref_gap:e}");
    // Both references are accurate to ~1e-12 (rtol 1e-13 over ~10 units of growth;
    // h^6 ≈ 1e-18 for Magnus): they must agree to 1e-10.
    assert!(ref_gap < 1e-10);
    let errs: Vec<f64> = ns
        .iter()
        .map(|&n| max_abs(&(propagate(order, hill_a(lambda), x0, x1, n) - &reference)))
        .collect();
    for w in errs.windows(2) {
        let p = (w[0] / w[1]).log2();
        eprintln!("{order:?}: errors {:e} {:e}: order {p}", w[0], w[1]);
        assert!((lo..=hi).contains(&p), "{order:?}: observed order {p}");
        // The smaller error must stay well above the reference error for the ratio to mean
        // anything.
        assert!(w[1] > 1e3 * ref_gap.max(1e-13));
    }
}

#[test]
fn magnus4_order_4() {
    // Global error C h^4 (1 + O(h^2)) (Magnus methods are time-symmetric: even powers):
    // exponent 4 ± 0.3.
    magnus_orders(MagnusOrder::Four, &[20, 40, 80], 3.7, 4.3);
}

#[test]
fn magnus6_order_6() {
    // Global error C h^6 (1 + O(h^2)): exponent 6 ± 0.4.
    magnus_orders(MagnusOrder::Six, &[10, 20, 40], 5.6, 6.4);
}

#[test]
fn magnus_commuting_exact() {
    // A(x) = a(x) K with constant K: Ψ(x1) = exp((∫ a) K). For cubic a both schemes integrate
    // ∫ a exactly (Gauss with 2 and 3 nodes), so only rounding remains (entries of Ψ ~ 10).
    let k = DMatrix::from_row_slice(
        3,
        3,
        &[
            cm(0.0, 1.0),
            cm(0.5, 0.0),
            cm(0.0, 0.0),
            cm(-0.5, 0.0),
            cm(0.2, 0.0),
            cm(0.0, 0.3),
            cm(0.1, 0.0),
            cm(0.0, 0.0),
            cm(-0.4, 0.2),
        ],
    );
    let a = |x: f64| 1.0 + x - 0.5 * x * x + 0.3 * x * x * x;
    let int_a = |x: f64| x + 0.5 * x * x - x * x * x / 6.0 + 0.075 * x * x * x * x;
    let (x0, x1) = (0.0, 2.0);
    let exact = expm(&(&k * cm(int_a(x1) - int_a(x0), 0.0)));
    for order in [MagnusOrder::Four, MagnusOrder::Six] {
        let psi = propagate(order, |x| &k * cm(a(x), 0.0), x0, x1, 3);
        let err = max_abs(&(&psi - &exact)) / max_abs(&exact);
        eprintln!("{order:?} commuting cubic: rel err {err:e}");
        assert!(err < 1e-13);
    }
    // a(x) = cos x: Ψ = exp(sin(x1) K); the Gauss quadrature error h^(2m) per unit length
    // with h = 0.01 is < 1e-14.
    let exact = expm(&(&k * cm(x1.sin(), 0.0)));
    let psi = propagate(MagnusOrder::Six, |x| &k * cm(x.cos(), 0.0), x0, x1, 200);
    let err = max_abs(&(&psi - &exact));
    eprintln!("Six commuting cos: err {err:e}");
    assert!(err < 1e-12);
    // The one-step exponent is Gauss quadrature for commuting samples.
    let h = 0.7;
    let nodes = MagnusOrder::Six.gauss_nodes();
    let samples: Vec<_> = nodes.iter().map(|&c| &k * cm(a(c * h), 0.0)).collect();
    let omega = magnus_exponent(MagnusOrder::Six, h, &samples);
    assert!(max_abs(&(omega - &k * cm(int_a(h), 0.0))) < 1e-14);
}

#[test]
fn magnus_symplectic() {
    // For A = [[0, I], [U − λ, 0]], J A is symmetric (J = [[0, I], [−I, 0]]), so A is
    // Hamiltonian and exp(Ω) is symplectic: Ψᵀ J Ψ = J (transpose, also for complex λ).
    // Ω is a Lie polynomial in the samples, so this holds up to rounding: ~100 steps of
    // ~1e-16 relative rounding on entries of size ‖Ψ‖² ~ 1e2 → bound 1e-13 · ‖Ψ‖².
    let mut j = DMatrix::from_element(4, 4, cm(0.0, 0.0));
    for i in 0..2 {
        j[(i, 2 + i)] = cm(1.0, 0.0);
        j[(2 + i, i)] = cm(-1.0, 0.0);
    }
    for lambda in [cm(1.3, 0.0), cm(0.7, 0.4)] {
        for order in [MagnusOrder::Four, MagnusOrder::Six] {
            let psi = propagate(order, hill_a(lambda), 0.0, 5.0, 100);
            let defect = max_abs(&(psi.transpose() * &j * &psi - &j));
            let scale = max_abs(&psi).powi(2);
            eprintln!("{order:?} λ = {lambda}: symplectic defect {defect:e} (‖Ψ‖² {scale:e})");
            assert!(defect < 1e-13 * scale.max(1.0));
        }
    }
}

#[test]
fn magnus_bad_input() {
    assert!(
        propagate(MagnusOrder::Four, hill_a(cm(1.0, 0.0)), 0.0, 1.0, 0)
            .iter()
            .all(|z| z.re.is_nan())
    );
    let r = magnus::try_propagate(
        MagnusOrder::Six,
        |_x| DMatrix::from_element(2, 3, cm(1.0, 0.0)),
        0.0,
        1.0,
        5,
    );
    assert!(matches!(r, Err(OdeError::InvalidOption(_))));
    let r = magnus::try_propagate(
        MagnusOrder::Six,
        |x| DMatrix::from_element(2, 2, cm(if x > 0.5 { f64::NAN } else { 1.0 }, 0.0)),
        0.0,
        1.0,
        2,
    );
    assert!(matches!(r, Err(OdeError::NonFinite { .. })), "{r:?}");
    let one = [DMatrix::from_element(2, 2, cm(1.0, 0.0))];
    assert!(magnus_exponent(MagnusOrder::Four, 0.1, &one)
        .iter()
        .all(|z| z.re.is_nan()));
}

/// exp agrees with a scaled Taylor series (30 terms of exp(A / 2^s) with ‖A / 2^s‖₁ ≤ 0.6,
/// then s squarings)
/// on a non-normal complex matrix, both on the Padé 7/9 path (‖A‖₁ ≈ 2.5) and on the
/// scaling-and-squaring Padé 13 path (8 A, ‖·‖₁ ≈ 20), and exp(A) exp(−A) = I.
#[test]
fn expm_accuracy() {
    let base = DMatrix::from_fn(4, 4, |i, j| {
        cm(
            ((i * 7 + j * 3) % 5) as f64 * 0.4 - 0.8,
            ((i + 2 * j) % 3) as f64 * 0.3 - 0.3,
        )
    });
    for (scale, s) in [(1.0, 2), (8.0, 6)] {
        let a = &base * cm(scale, 0.0);
        let e = expm(&a);
        let small = &a * cm(0.5f64.powi(s), 0.0);
        let mut term = DMatrix::<Complex64>::identity(4, 4);
        let mut sum = term.clone();
        for k in 1..30 {
            term = &term * &small * cm(1.0 / k as f64, 0.0);
            sum += &term;
        }
        for _ in 0..s {
            sum = &sum * &sum;
        }
        let err = max_abs(&(&e - &sum)) / max_abs(&sum);
        let inv = max_abs(&(&e * expm(&(-&a)) - DMatrix::<Complex64>::identity(4, 4)));
        eprintln!("expm scale {scale}: rel diff to Taylor {err:e}, exp(A)exp(-A) - I: {inv:e}");
        // Squaring doubles relative errors: the reference is good to ~2^s · 1e-16 ≤ 1e-14
        // times the conditioning of exp at A (≲ ‖A‖ ≈ 20 here). Bound 1e-13.
        assert!(err < 1e-13);
        // The product's rounding is ≈ 1e-16 ‖e^A‖ ‖e^−A‖ (both up to ~e^8); bound 100×.
        let growth = max_abs(&e) * max_abs(&expm(&(-&a)));
        assert!(inv < 1e-14 * growth.max(1.0), "{inv} vs growth {growth}");
    }
}

/// The dense-output stages are computed only for the steps whose dense output is used: a run
/// whose observer looks at step ends only costs 12 right-hand sides per accepted step (11
/// stages and the FSAL one; plus the first step's and rejected steps' 11), one that evaluates
/// every step 15; both take the same steps to the same end state, bit for bit.
#[test]
fn dense_output_stages_only_when_used() {
    let run = |dense: bool| {
        let mut sys = from_fn(2, |_x, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -y[0] - 0.1 * y[0] * y[0] * y[0];
        });
        let mut out = vec![0.0; 2];
        let mut ode = Dop853::new(Dop853Options {
            rtol: 1e-12,
            atol: 1e-14,
            ..Dop853Options::default()
        });
        ode.solve(&mut sys, 0.0, &[1.0, 0.0], 50.0, &mut [], |st| {
            if dense {
                st.eval(0.5 * (st.x_old() + st.x_new()), &mut out);
            }
            Control::Continue
        })
        .unwrap()
    };
    let (lazy, eager) = (run(false), run(true));
    assert_eq!(lazy.y, eager.y);
    assert_eq!(lazy.stats.n_accepted, eager.stats.n_accepted);
    assert_eq!(lazy.stats.n_rejected, eager.stats.n_rejected);
    let steps = lazy.stats.n_accepted + lazy.stats.n_rejected;
    // hinit costs 1 (plus the initial f(x0, y0)), every attempt 11, every accepted step 1
    let base = 2 + 11 * steps + lazy.stats.n_accepted;
    assert_eq!(lazy.stats.n_rhs, base);
    assert_eq!(eager.stats.n_rhs, base + 3 * eager.stats.n_accepted);
}

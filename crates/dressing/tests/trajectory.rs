//! Sampled runs refuse bad arguments with an error instead of panicking.

use dressing::top::Top;
use dressing::trajectory::{run, run_stepper, Method, RunSpec, RunSpecError};

fn spec(method: Method, output_step: f64) -> RunSpec {
    RunSpec {
        x_start: 0.0,
        x_end: 1.0,
        method,
        output_step,
        max_steps: 100_000,
    }
}

const DOP: Method = Method::Dop853 {
    rtol: 1e-10,
    atol: 1e-12,
};

fn top() -> Top {
    Top::new(vec![1.0, 2.0, 3.0], false).unwrap()
}

fn good_state(t: &Top) -> Vec<f64> {
    // Ω = 0 and P = diag(1, 2, 3): any packed state of the right length will do
    let mut y = vec![0.0; t.packed_len()];
    let n = y.len();
    y[n - 1] = 3.0;
    y
}

#[test]
fn a_short_state_is_an_error() {
    let mut t = top();
    let y = good_state(&t);
    let err = run(&mut t, &y[..y.len() - 1], &spec(DOP, 0.1)).unwrap_err();
    assert_eq!(
        err,
        RunSpecError::StateLength {
            expected: y.len(),
            got: y.len() - 1
        }
    );
    let err = run(&mut t, &[], &spec(Method::Rk4 { step: 0.01 }, 0.1)).unwrap_err();
    assert!(matches!(err, RunSpecError::StateLength { got: 0, .. }));
}

#[test]
fn a_zero_output_step_or_a_non_finite_number_is_an_error() {
    let mut t = top();
    let y = good_state(&t);
    for o in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let err = run(&mut t, &y, &spec(DOP, o)).unwrap_err();
        assert!(matches!(err, RunSpecError::OutputStep(_)), "{o}: {err}");
    }
    let mut bad = y.clone();
    bad[2] = f64::NAN;
    assert_eq!(
        run(&mut t, &bad, &spec(DOP, 0.1)).unwrap_err(),
        RunSpecError::StateNonFinite(2)
    );
    let zero_step = spec(Method::Rk4 { step: 0.0 }, 0.1);
    assert!(matches!(
        run(&mut t, &y, &zero_step).unwrap_err(),
        RunSpecError::StepUnderflow { .. }
    ));
}

#[test]
fn the_fixed_step_runner_checks_too() {
    let t = top();
    let y = good_state(&t);
    let mut never = |_: &[f64],
                     _: f64,
                     _: f64,
                     _: usize,
                     _: usize,
                     _: &mut dyn FnMut(usize, f64, &[f64]) -> dressing::ode::Control|
     -> Result<Vec<f64>, dressing::splitting::SplittingError> {
        panic!("the integrator must not be called with a bad state")
    };
    let s = spec(
        Method::Splitting {
            order: 4,
            step: 0.01,
        },
        0.0,
    );
    assert!(matches!(
        run_stepper(&t, &y, &s, &mut never).unwrap_err(),
        RunSpecError::OutputStep(_)
    ));
    let s = spec(
        Method::Splitting {
            order: 4,
            step: 0.01,
        },
        0.1,
    );
    assert!(matches!(
        run_stepper(&t, &y[1..], &s, &mut never).unwrap_err(),
        RunSpecError::StateLength { .. }
    ));
}

#[test]
fn a_good_run_still_runs() {
    let mut t = top();
    let y = good_state(&t);
    let traj = run(&mut t, &y, &spec(DOP, 0.25)).unwrap();
    assert_eq!(traj.xs, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
    assert!(traj.stop.is_none());
}

//! Random complex matrices for the tests of the chain (fbtop), seeded for reproducibility.
#![allow(dead_code)]

use dressing::linalg::CMat;
use num_complex::Complex64;
use rand::Rng;

/// The generator of every seeded test.
pub type Rng64 = rand_chacha::ChaCha8Rng;

/// `re + i·im`.
pub fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// A d×d matrix with real and imaginary parts uniform in [−scale, scale].
pub fn random_cmat(rng: &mut Rng64, d: usize, scale: f64) -> CMat {
    CMat::from_fn(d, d, |_, _| {
        c(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)) * scale
    })
}

/// A C safely inside (nondeg): 1.5 I + a random part of norm below 0.5.
pub fn random_c(rng: &mut Rng64, d: usize) -> CMat {
    CMat::identity(d, d) * c(1.5, 0.0) + random_cmat(rng, d, 0.5 / d as f64)
}

/// A DOP853 run at rtol 1e-13 from 0 to `x_end` with its dense output.
pub fn dense_run<S: dressing::ode::OdeSystem>(
    sys: &mut S,
    y0: &[f64],
    x_end: f64,
) -> dressing::ode::DenseSolution {
    use dressing::ode::{Control, DenseSolution, Dop853, Dop853Options};
    let mut sol = DenseSolution::new();
    Dop853::new(Dop853Options {
        rtol: 1e-13,
        atol: 1e-15,
        ..Dop853Options::default()
    })
    .solve(sys, 0.0, y0, x_end, &mut [], |st| {
        sol.push(st);
        Control::Continue
    })
    .expect("no blow-up on the interval");
    sol
}

/// A random top (Bog2): J_k = k + U(0, 0.5), Ω skew and P symmetric with entries of size ~1
/// and ~2.
pub fn random_top(rng: &mut Rng64, d: usize) -> (dressing::top::Top, dressing::top::TopState) {
    use nalgebra::DMatrix;
    let j: Vec<f64> = (0..d)
        .map(|i| 1.0 + i as f64 + rng.gen_range(0.0..0.5))
        .collect();
    let a = DMatrix::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
    let b = DMatrix::from_fn(d, d, |_, _| rng.gen_range(-2.0..2.0));
    let s = dressing::top::TopState {
        omega: &a - a.transpose(),
        p: &b + b.transpose(),
        g: None,
    };
    (dressing::top::Top::new(j, false).unwrap(), s)
}

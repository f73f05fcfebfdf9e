//! Helpers shared by the spectral tests.

use dressing::linalg::CMat;
use dressing::spectral::Potential;
use num_complex::Complex64;
use rand::Rng;

fn c(re: f64) -> Complex64 {
    Complex64::new(re, 0.0)
}

/// A random real symmetric trigonometric potential of period T.
#[derive(Clone)]
pub struct TrigPotential {
    pub d: usize,
    pub period: f64,
    pub coef: Vec<(CMat, CMat)>, // (cos kx, sin kx) coefficients, symmetric real
}

impl TrigPotential {
    pub fn random(rng: &mut impl Rng, d: usize, period: f64, modes: usize) -> Self {
        let sym = |rng: &mut dyn rand::RngCore| {
            let a = nalgebra::DMatrix::<f64>::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
            (&a + a.transpose()).map(c)
        };
        let coef = (0..=modes).map(|_| (sym(rng), sym(rng))).collect();
        TrigPotential { d, period, coef }
    }
}

impl Potential for TrigPotential {
    fn dim(&self) -> usize {
        self.d
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        out.fill(c(0.0));
        let w = 2.0 * std::f64::consts::PI / self.period;
        for (k, (a, b)) in self.coef.iter().enumerate() {
            let (s, co) = (w * k as f64 * x).sin_cos();
            *out += a * c(co) + b * c(s);
        }
    }
    fn period(&self) -> Option<f64> {
        Some(self.period)
    }
    fn is_real(&self) -> bool {
        true
    }
    fn is_symmetric(&self) -> bool {
        true
    }
}

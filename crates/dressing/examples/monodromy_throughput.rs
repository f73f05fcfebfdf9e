//! Monodromy throughput for the 2×2 pseudo-Mathieu potential (A) (used by
//! `bench/monodromy_peers.py`): for each Magnus order and step count, the time per λ and the
//! largest multiplier error against the closed-form monodromy, as JSON lines.
//!
//! `cargo run --release -p dressing --example monodromy_throughput -- A LMIN LMAX COUNT`

use dressing::linalg::{eigenvalues, CMat};
use dressing::ode::magnus::MagnusOrder;
use dressing::spectral::floquet::Monodromy;
use dressing::spectral::potential::PseudoMathieu;
use num_complex::Complex64;
use std::hint::black_box;
use std::time::Instant;

fn c(v: f64) -> Complex64 {
    Complex64::new(v, 0.0)
}

fn multiplier_error(m: &CMat, e: &CMat) -> f64 {
    let a = eigenvalues(m).expect("eigenvalues");
    let b = eigenvalues(e).expect("eigenvalues");
    a.iter()
        .map(|x| {
            b.iter()
                .map(|y| (x - y).norm() / y.norm().max(1.0))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|s| s.parse().ok())
        .collect();
    let (a, lo, hi, count) = match args.as_slice() {
        [a, lo, hi, n] => (*a, *lo, *hi, *n as usize),
        _ => (3.0, -3.0, 30.0, 200),
    };
    // an irrational offset keeps the points off band edges and closed gaps, where multipliers
    // collide and no method can give them to 1e-13 (their condition is ~1/√ε)
    let golden = 0.618_033_988_749_894_8;
    let lambdas: Vec<f64> = (0..count)
        .map(|k| lo + (hi - lo) * (k as f64 + golden) / count as f64)
        .collect();
    let u = PseudoMathieu { a };
    let exact_m: Vec<CMat> = lambdas
        .iter()
        .map(|&l| u.monodromy_closed_form(l))
        .collect();
    for (order, name) in [(MagnusOrder::Four, 4), (MagnusOrder::Six, 6)] {
        for n in [32usize, 64, 128, 256, 512, 1024, 2048] {
            let mono = Monodromy::new(&u, order, n).expect("periodic");
            let err = lambdas
                .iter()
                .zip(&exact_m)
                .map(|(&l, e)| multiplier_error(&mono.matrix(c(l)), e))
                .fold(0.0, f64::max);
            let merr = lambdas
                .iter()
                .zip(&exact_m)
                .map(|(&l, e)| (mono.matrix(c(l)) - e).norm() / e.norm())
                .fold(0.0, f64::max);
            // time: repeat the λ set until 0.3 s
            let t0 = Instant::now();
            let mut evals = 0usize;
            while t0.elapsed().as_secs_f64() < 0.3 {
                for &l in &lambdas {
                    black_box(mono.matrix(c(l)));
                    evals += 1;
                }
            }
            let per = t0.elapsed().as_secs_f64() / evals as f64;
            println!(
                "{{\"method\": \"dressing Magnus {name}\", \"steps\": {n}, \"us_per_lambda\": {:.3}, \"lambda_per_s\": {:.1}, \"max_multiplier_error\": {:e}, \"max_matrix_error\": {:e}}}",
                per * 1e6,
                1.0 / per,
                err,
                merr
            );
            if err < 1e-14 {
                break;
            }
        }
    }
}

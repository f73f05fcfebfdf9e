//! Monodromy throughput for the 2×2 pseudo-Mathieu potential (A) (used by
//! `bench/monodromy_peers.py`, which scores the matrices against the mpmath reference): for
//! each method, the time per λ, the setup time and the monodromy at every λ, as JSON lines.
//!
//! `cargo run --release -p dressing --example monodromy_throughput -- A LMIN LMAX COUNT`
//!
//! Methods: Magnus 4 and 6 with n steps ([`Monodromy`], one exponential per step and λ) and
//! the window monodromy ([`WindowMonodromy`], Chebyshev-interpolated block propagators on
//! `[LMIN, LMAX]`, built once).

use dressing::ode::magnus::MagnusOrder;
use dressing::spectral::floquet::Monodromy;
use dressing::spectral::potential::PseudoMathieu;
use dressing::spectral::window::WindowMonodromy;
use num_complex::Complex64;
use std::hint::black_box;
use std::time::Instant;

/// Time `f` over the λ set, repeated until 0.3 s have passed: seconds per λ.
fn per_lambda(lambdas: &[f64], mut f: impl FnMut(f64)) -> f64 {
    let t0 = Instant::now();
    let mut evals = 0usize;
    while t0.elapsed().as_secs_f64() < 0.3 {
        for &l in lambdas {
            f(l);
            evals += 1;
        }
    }
    t0.elapsed().as_secs_f64() / evals as f64
}

fn print_row(method: &str, steps: usize, per: f64, setup: f64, mats: &[Vec<f64>]) {
    let mats: Vec<String> = mats
        .iter()
        .map(|m| {
            let v: Vec<String> = m.iter().map(|x| format!("{x:e}")).collect();
            format!("[{}]", v.join(","))
        })
        .collect();
    println!(
        "{{\"method\": \"{method}\", \"steps\": {steps}, \"us_per_lambda\": {:.4}, \"setup_ms\": {:.3}, \"matrices\": [{}]}}",
        per * 1e6,
        setup * 1e3,
        mats.join(",")
    );
}

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|s| s.parse().ok())
        .collect();
    let (a, lo, hi, count) = match args.as_slice() {
        [a, lo, hi, n] => (*a, *lo, *hi, *n as usize),
        _ => (3.0, -3.0, 30.0, 100),
    };
    // the golden offset keeps the points off band edges and closed gaps (the points of the
    // reference data tests/data/spectral/pseudo_mathieu_monodromy.json)
    let golden = 0.618_033_988_749_894_8;
    let lambdas: Vec<f64> = (0..count)
        .map(|k| lo + (hi - lo) * (k as f64 + golden) / count as f64)
        .collect();
    let u = PseudoMathieu { a };
    // row-major 4×4 entries
    let flat = |m: &nalgebra::DMatrix<f64>| -> Vec<f64> {
        (0..4)
            .flat_map(|i| (0..4).map(move |j| m[(i, j)]))
            .collect()
    };
    for (order, name) in [(MagnusOrder::Four, 4), (MagnusOrder::Six, 6)] {
        for n in [64usize, 256, 512, 1024, 2048] {
            let t0 = Instant::now();
            let mono = Monodromy::new(&u, order, n).expect("periodic");
            let setup = t0.elapsed().as_secs_f64();
            let mats: Vec<Vec<f64>> = lambdas
                .iter()
                .map(|&l| {
                    let m = mono.matrix(Complex64::new(l, 0.0));
                    flat(&m.map(|z| z.re))
                })
                .collect();
            let per = per_lambda(&lambdas, |l| {
                black_box(mono.matrix(Complex64::new(l, 0.0)));
            });
            print_row(&format!("dressing Magnus {name}"), n, per, setup, &mats);
        }
    }
    let t0 = Instant::now();
    let win = WindowMonodromy::new(&u, lo, hi).expect("window");
    let setup = t0.elapsed().as_secs_f64();
    let mats: Vec<Vec<f64>> = lambdas
        .iter()
        .map(|&l| flat(&win.matrix_real(l).expect("in window")))
        .collect();
    let per = per_lambda(&lambdas, |l| {
        black_box(win.matrix_real(l).expect("in window"));
    });
    eprintln!(
        "window: {} blocks, {} Chebyshev points, {} substeps, tail {:e}, substep change {:e}",
        win.blocks(),
        win.points(),
        win.substeps(),
        win.interpolation_tail(),
        win.substep_change()
    );
    print_row(
        &format!(
            "dressing window ({} blocks × {} Chebyshev points)",
            win.blocks(),
            win.points()
        ),
        win.blocks(),
        per,
        setup,
        &mats,
    );
}

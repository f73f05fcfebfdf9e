//! Benchmarks of the core (run with `cargo bench -p dressing --bench core`).
//!
//! A small self-contained harness: each case is timed in batches, and the median time per
//! call over the batches is printed (medians resist the noise of a shared machine). The table
//! feeds BENCHMARKS.md.

use dressing::chain::{Chain, ChainState};
use dressing::linalg::CMat;
use dressing::ode::OdeSystem;
use dressing::top::{Top, TopState};
use num_complex::Complex64;
use rand::{Rng, SeedableRng};
use std::hint::black_box;
use std::time::Instant;

/// Median seconds per call of `f`, over `batches` batches sized to take about 20 ms each.
fn time_per_call(mut f: impl FnMut(), batches: usize) -> f64 {
    let mut n = 1usize;
    loop {
        let t = Instant::now();
        for _ in 0..n {
            f();
        }
        if t.elapsed().as_secs_f64() > 0.02 {
            break;
        }
        n *= 2;
    }
    let mut v: Vec<f64> = (0..batches)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..n {
                f();
            }
            t.elapsed().as_secs_f64() / n as f64
        })
        .collect();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[batches / 2]
}

fn random_cmat(rng: &mut impl Rng, d: usize, scale: f64) -> CMat {
    CMat::from_fn(d, d, |_, _| {
        Complex64::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)) * scale
    })
}

/// Multipliers of the closed-form pseudo-Mathieu monodromy (see tests/spectral_floquet.rs).
fn exact_pm_monodromy(a: f64, lambda: f64) -> CMat {
    use dressing::ode::magnus::expm;
    let c = |v: f64| Complex64::new(v, 0.0);
    let mut k = CMat::zeros(4, 4);
    k[(0, 2)] = c(1.0);
    k[(1, 3)] = c(1.0);
    k[(2, 0)] = c(a - (lambda - 1.0));
    k[(3, 1)] = c(-a - (lambda - 1.0));
    k[(2, 3)] = c(2.0);
    k[(3, 2)] = c(-2.0);
    let g = |x: f64| {
        let (s, co) = x.sin_cos();
        let rt = [[co, -s], [s, co]];
        let drt = [[-s, -co], [co, -s]];
        let mut g = CMat::zeros(4, 4);
        for i in 0..2 {
            for j in 0..2 {
                g[(i, j)] = c(rt[i][j]);
                g[(2 + i, j)] = c(drt[i][j]);
                g[(2 + i, 2 + j)] = c(rt[i][j]);
            }
        }
        g
    };
    let pi = std::f64::consts::PI;
    g(pi) * expm(&(k * c(pi))) * g(0.0).try_inverse().unwrap()
}

/// Largest distance from each multiplier of `a` to the nearest of `b`.
fn multiplier_error(a: &CMat, b: &CMat) -> f64 {
    let ea = dressing::linalg::eigenvalues(a).unwrap();
    let eb = dressing::linalg::eigenvalues(b).unwrap();
    ea.iter()
        .map(|x| {
            eb.iter()
                .map(|y| (x - y).norm() / y.norm().max(1.0))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

fn monodromy_throughput(want: &dyn Fn(&str) -> bool) {
    use dressing::ode::magnus::MagnusOrder;
    use dressing::spectral::floquet::Monodromy;
    use dressing::spectral::potential::PseudoMathieu;
    let a = 3.0;
    let u = PseudoMathieu { a };
    let lambdas: Vec<f64> = (0..200).map(|k| -3.0 + 33.0 * k as f64 / 199.0).collect();
    for (order, name) in [
        (MagnusOrder::Four, "magnus4"),
        (MagnusOrder::Six, "magnus6"),
    ] {
        let case = format!("pseudo-Mathieu monodromy {name}");
        if !want(&case) {
            continue;
        }
        for n in [16usize, 32, 64, 128] {
            let mono = Monodromy::new(&u, order, n).unwrap();
            let err = lambdas
                .iter()
                .map(|&l| {
                    let z = Complex64::new(l, 0.0);
                    multiplier_error(&mono.matrix(z), &exact_pm_monodromy(a, l))
                })
                .fold(0.0, f64::max);
            let mut k = 0;
            let t = time_per_call(
                || {
                    let l = lambdas[k % lambdas.len()];
                    k += 1;
                    black_box(mono.matrix(Complex64::new(l, 0.0)));
                },
                7,
            );
            println!(
                "| {case}, {n} steps, λ ∈ [-3, 30] | {:.1} µs per λ ({:.0} λ/s), max multiplier error {err:.1e} |",
                t * 1e6,
                1.0 / t
            );
        }
    }
}

fn main() {
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let want = |name: &str| filter.as_ref().is_none_or(|f| name.contains(f.as_str()));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    println!("| case | time per call |");
    println!("|---|---|");
    monodromy_throughput(&want);
    for d in [2usize, 3, 4, 8, 16, 32, 64] {
        let name = format!("fbtop rhs d={d}");
        if !want(&name) {
            continue;
        }
        // C = 2I + small random part: eigenvalues near 2, far from (nondeg) violations
        let c = CMat::identity(d, d) * Complex64::new(2.0, 0.0)
            + random_cmat(&mut rng, d, 0.3 / d as f64);
        let s = ChainState {
            f: random_cmat(&mut rng, d, 1.0),
            b: random_cmat(&mut rng, d, 1.0),
        };
        let mut chain = Chain::new(c, Complex64::new(0.0, 0.0)).unwrap();
        let y = s.pack();
        let mut dy = vec![0.0; y.len()];
        let t = time_per_call(
            || {
                chain.rhs(0.0, black_box(&y), &mut dy);
                black_box(&dy);
            },
            11,
        );
        println!("| {name} | {:.3} µs |", t * 1e6);
    }
    for d in [2usize, 3, 4, 8] {
        let name = format!("top rhs d={d}");
        if !want(&name) {
            continue;
        }
        let j: Vec<f64> = (0..d).map(|k| 1.0 + k as f64).collect();
        let mut top = Top::new(j, false).unwrap();
        let a = nalgebra::DMatrix::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
        let p = nalgebra::DMatrix::from_fn(d, d, |_, _| rng.gen_range(-1.0..1.0));
        let s = TopState {
            omega: &a - a.transpose(),
            p: &p + p.transpose(),
            g: None,
        };
        let y = top.pack(&s);
        let mut dy = vec![0.0; y.len()];
        let t = time_per_call(
            || {
                top.rhs(0.0, black_box(&y), &mut dy);
                black_box(&dy);
            },
            11,
        );
        println!("| {name} | {:.3} µs |", t * 1e6);
    }
}

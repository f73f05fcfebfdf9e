//! Benchmarks of the core (run with `cargo bench -p dressing --bench core`).
//!
//! A small self-contained harness: each case is timed in batches, and the median time per
//! call over the batches is printed (medians resist the noise of a shared machine). The table
//! feeds BENCHMARKS.md.

use dressing::chain::{Chain, ChainState};
use dressing::linalg::CMat;
use dressing::ode::{Control, Dop853, Dop853Options, OdeSystem};
use dressing::satellite::Satellite;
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

fn main() {
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let want = |name: &str| filter.as_ref().is_none_or(|f| name.contains(f.as_str()));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    println!("| case | time per call |");
    println!("|---|---|");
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
    for masses in [1usize, 3] {
        // (Bel): the allocation-free right-hand side against the typed form it replaces
        let sat = Satellite::new([1.0, 2.0, 3.5], vec![1.0; masses]).unwrap();
        let mut y = vec![0.3, -0.2, 0.5];
        for a in 0..masses {
            let v = [1.0 + a as f64, -0.5, 0.2 * a as f64];
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            y.extend(v.iter().map(|x| x / n));
        }
        let mut dy = vec![0.0; y.len()];
        let name = format!("satellite rhs, {masses} masses");
        if want(&name) {
            let mut s = sat.clone();
            let t = time_per_call(
                || {
                    s.rhs(0.0, black_box(&y), &mut dy);
                    black_box(&dy);
                },
                11,
            );
            println!("| {name} | {:.3} µs |", t * 1e6);
        }
        let name = format!("satellite typed derivative, {masses} masses");
        if want(&name) {
            let t = time_per_call(
                || {
                    let st = sat.try_unpack(black_box(&y)).unwrap();
                    black_box(sat.pack(&sat.derivative(&st)));
                },
                11,
            );
            println!("| {name} | {:.3} µs |", t * 1e6);
        }
    }
    let name = "dop853 step, 3-D top, rtol 1e-12";
    if want(name) {
        // examples/top-3d.toml over [0, 10]: 214 accepted steps, the stage sums, the error norm
        // and the step control around 12 right-hand sides each (observer at step ends only)
        let mut top = Top::new(vec![1.0, 2.0, 3.0], false).unwrap();
        let y0 = [0.0, 1.0, 1.0, 8.0, 1.0, 2.0, 0.0, 1.0, -8.0];
        let mut solver = Dop853::new(Dop853Options {
            rtol: 1e-12,
            atol: 1e-14,
            ..Dop853Options::default()
        });
        let steps = solver
            .solve(&mut top, 0.0, &y0, 10.0, &mut [], |_| Control::Continue)
            .unwrap()
            .stats
            .n_accepted;
        let t = time_per_call(
            || {
                let out = solver
                    .solve(&mut top, 0.0, black_box(&y0), 10.0, &mut [], |_| {
                        Control::Continue
                    })
                    .unwrap();
                black_box(&out);
            },
            11,
        );
        println!("| {name} | {:.3} µs |", t * 1e6 / steps as f64);
    }
}

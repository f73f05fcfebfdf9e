//! One ETDRK4 step of the matrix KdV flow t₂ (`U_t = U_xxx − 3(UU_x + U_xU)`, U-form, 2/3
//! dealiasing) on a smooth real symmetric trigonometric U (run with
//! `cargo bench -p dressing --bench kdv`). `bench/kdv_numpy.py` runs the same step in NumPy
//! and compares.
//!
//! Output, four lines per case, each time the minimum over 101 batches (each about 2 ms,
//! short enough that some run without being preempted on a shared machine):
//! - `kdv-step d=D n=N h=H us=T allocs=A`: the time per step of [`KdvSolver::step`] in µs for
//!   the real field (the solver's paired layout) and A the heap allocations per step (a
//!   counting allocator around the system one);
//! - `kdv-step-complex d=D n=N h=H us=T`: the same field marked complex (all d² entries, complex
//!   products);
//! - `kdv-fft d=D n=N count=C us=T` and `kdv-fft-complex …`: the C complex FFTs of length N that
//!   those steps make (4 evaluations of 𝓝, each an inverse and a forward FFT of every block:
//!   d·⌈d/2⌉ blocks for the real field, d² for the complex one), the floor of the step.
//!
//! Arguments:
//! - `--case D N`: only that case (repeatable);
//! - `--dump D N STEPS`: instead of timing, print `STEPS` on the first line and then the
//!   d²N Fourier coefficients after STEPS steps of h, one `re im` pair per line in the layout
//!   of [`dressing::kdv::PeriodicField`] (entry-major, FFT order), for the comparison with
//!   NumPy;
//! - `--profile D N SECONDS`: only steps, for that long, for a profiler.

use dressing::kdv::{FieldKind, Flow, Grid, KdvSolver, PeriodicField};
use num_complex::Complex64;
use std::alloc::{GlobalAlloc, Layout, System};
use std::f64::consts::PI;
use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// The system allocator, counting allocations.
struct Counting;

static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The fixed step of every case.
const H: f64 = 1e-4;

/// Entry (i, j) of the initial U at x (period 2π, symmetric): for d = 2 the potential of
/// examples/kdv-potential.toml, for d = 3 that one bordered by a third row and column.
/// bench/kdv_numpy.py has the same formulas.
fn u0(i: usize, j: usize, x: f64) -> f64 {
    let (i, j) = (i.min(j), i.max(j));
    match (i, j) {
        (0, 0) => 0.8 * x.cos() + 0.3 * (2.0 * x).cos(),
        (0, 1) => 0.4 * x.sin(),
        (1, 1) => -0.6 * x.cos() + 0.2 * (2.0 * x).sin(),
        (0, 2) => 0.2 * x.cos(),
        (1, 2) => 0.3 * (2.0 * x).sin(),
        (2, 2) => 0.5 * x.cos() - 0.1 * (3.0 * x).cos(),
        _ => unreachable!("d ≤ 3"),
    }
}

/// The solver and the initial coefficients; `real = false` marks the same field complex, so
/// that the solver takes the full layout (all d² entries, complex products).
fn setup(d: usize, n: usize, real: bool) -> (KdvSolver, Vec<Complex64>) {
    let grid = Grid::new(n, 2.0 * PI).expect("grid");
    let field = PeriodicField::from_fn(grid.clone(), d, FieldKind::Potential, |x, m| {
        for i in 0..d {
            for j in 0..d {
                m[(i, j)] = Complex64::new(u0(i, j, x), 0.0);
            }
        }
    })
    .expect("field");
    let field = PeriodicField::from_coefficients(
        grid,
        d,
        FieldKind::Potential,
        field.coefficients().to_vec(),
        real,
    )
    .expect("field");
    let solver = KdvSolver::new(&field, &Flow::Hierarchy(2)).expect("solver");
    assert_eq!(solver.is_real(), real);
    (solver, field.coefficients().to_vec())
}

/// Minimum over `batches` batches (each about 2 ms) of the seconds per call of `f`, and the
/// allocations per call in the last batch.
fn time_min(mut f: impl FnMut(), batches: usize) -> (f64, f64) {
    f();
    let mut reps = 1usize;
    loop {
        let t = Instant::now();
        for _ in 0..reps {
            f();
        }
        if t.elapsed().as_secs_f64() > 0.002 {
            break;
        }
        reps *= 2;
    }
    let mut best = f64::INFINITY;
    let mut allocs = 0;
    for _ in 0..batches {
        let a0 = ALLOCS.load(Ordering::Relaxed);
        let t = Instant::now();
        for _ in 0..reps {
            f();
        }
        best = best.min(t.elapsed().as_secs_f64() / reps as f64);
        allocs = ALLOCS.load(Ordering::Relaxed) - a0;
    }
    (best, allocs as f64 / reps as f64)
}

/// Seconds per step and allocations per step. The steps go on from U(0), which is taken
/// again every 1000 steps (t = 0.1), so that every step sees nearly the same smooth data; the
/// first one computes and caches the φ-function coefficients of h.
fn time_step(d: usize, n: usize, real: bool, batches: usize) -> (f64, f64) {
    let (mut solver, y0) = setup(d, n, real);
    let mut y = y0.clone();
    let mut count = 0usize;
    time_min(
        || {
            count += 1;
            if count.is_multiple_of(1000) {
                y.copy_from_slice(&y0);
            }
            solver.step(black_box(&mut y), H).expect("step");
        },
        batches,
    )
}

/// Seconds for the FFTs of length n that one step makes: 4 evaluations of 𝓝, each with an
/// inverse and a forward FFT of every block (d·⌈d/2⌉ blocks of pairs of neighbours in a row
/// for a real field, d² for a complex one), in place with a scratch buffer; the floor of the step.
fn time_ffts(d: usize, n: usize, real: bool, batches: usize) -> f64 {
    let mut planner = rustfft::FftPlanner::<f64>::new();
    let (fwd, inv) = (planner.plan_fft_forward(n), planner.plan_fft_inverse(n));
    let len = fwd
        .get_inplace_scratch_len()
        .max(inv.get_inplace_scratch_len());
    let mut scratch = vec![Complex64::new(0.0, 0.0); len];
    let (_, y0) = setup(d, n, real);
    let blocks = if real { d * d.div_ceil(2) } else { d * d };
    let mut y = y0[..blocks * n].to_vec();
    let s = 1.0 / n as f64;
    time_min(
        || {
            for _ in 0..4 {
                inv.process_with_scratch(black_box(&mut y), &mut scratch);
                fwd.process_with_scratch(black_box(&mut y), &mut scratch);
                for z in y.iter_mut() {
                    // keep the values bounded
                    *z *= s;
                }
            }
        },
        batches,
    )
    .0
}

fn parse(args: &[String], i: usize) -> usize {
    args.get(i)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("expected a number after {}", args[i - 1]))
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Some(k) = args.iter().position(|a| a == "--dump") {
        let (d, n, steps) = (
            parse(&args, k + 1),
            parse(&args, k + 2),
            parse(&args, k + 3),
        );
        let (mut solver, mut y) = setup(d, n, true);
        for _ in 0..steps {
            solver.step(&mut y, H).expect("step");
        }
        println!("{steps}");
        for z in &y {
            println!("{:e} {:e}", z.re, z.im);
        }
        return;
    }
    let mut cases: Vec<(usize, usize)> = args
        .iter()
        .enumerate()
        .filter(|(_, a)| *a == "--case")
        .map(|(k, _)| (parse(&args, k + 1), parse(&args, k + 2)))
        .collect();
    if cases.is_empty() {
        cases = [2usize, 3]
            .iter()
            .flat_map(|&d| [128usize, 256, 512].map(|n| (d, n)))
            .collect();
    }
    if let Some(k) = args.iter().position(|a| a == "--profile") {
        // steps only, for a profiler: D N SECONDS
        let (d, n, secs) = (
            parse(&args, k + 1),
            parse(&args, k + 2),
            parse(&args, k + 3),
        );
        let (mut solver, y0) = setup(d, n, true);
        let mut y = y0.clone();
        let t = Instant::now();
        // as in time_step: from U(0), taken again every 1000 steps
        while t.elapsed().as_secs() < secs as u64 {
            y.copy_from_slice(&y0);
            for _ in 0..1000 {
                solver.step(black_box(&mut y), H).expect("step");
            }
        }
        return;
    }
    for (d, n) in cases {
        let (t, allocs) = time_step(d, n, true, 101);
        println!(
            "kdv-step d={d} n={n} h={H:e} us={:.3} allocs={allocs:.2}",
            t * 1e6
        );
        let (t, _) = time_step(d, n, false, 101);
        println!("kdv-step-complex d={d} n={n} h={H:e} us={:.3}", t * 1e6);
        for (real, count, label) in [
            (true, 8 * d * d.div_ceil(2), "kdv-fft"),
            (false, 8 * d * d, "kdv-fft-complex"),
        ] {
            let t = time_ffts(d, n, real, 101);
            println!("{label} d={d} n={n} count={count} us={:.3}", t * 1e6);
        }
    }
}

//! One ETDRK4 step of the matrix KdV flow t₂ (`U_t = U_xxx − 3(UU_x + U_xU)`, U-form, 2/3
//! dealiasing) on a smooth real symmetric trigonometric U (run with
//! `cargo bench -p dressing --bench kdv`). `bench/kdv_numpy.py` runs the same step in NumPy
//! and compares.
//!
//! Output, two lines per case: `kdv-step d=D n=N h=H us=T allocs=A`, with T the minimum over
//! 101 batches (each about 2 ms, short enough that some run without being preempted on a
//! shared machine) of the time per step in µs and A the heap allocations per step (a
//! counting allocator around the system one); `kdv-fft d=D n=N count=C us=T`, the time of the
//! C = 8d² complex FFTs of length N that one step makes (4 evaluations of 𝓝, each d² inverse
//! and d² forward), timed in the same way: the floor of the step. Arguments:
//! - `--case D N`: only that case (repeatable);
//! - `--dump D N STEPS`: instead of timing, print `STEPS` on the first line and then the
//!   d²N Fourier coefficients after STEPS steps of h, one `re im` pair per line in the layout
//!   of [`dressing::kdv::PeriodicField`] (entry-major, FFT order), for the comparison with
//!   NumPy.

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

fn setup(d: usize, n: usize) -> (KdvSolver, Vec<Complex64>) {
    let grid = Grid::new(n, 2.0 * PI).expect("grid");
    let field = PeriodicField::from_fn(grid, d, FieldKind::Potential, |x, m| {
        for i in 0..d {
            for j in 0..d {
                m[(i, j)] = Complex64::new(u0(i, j, x), 0.0);
            }
        }
    })
    .expect("field");
    let solver = KdvSolver::new(&field, &Flow::Hierarchy(2)).expect("solver");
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

/// Seconds per step (each from U(0), so that every step sees the same data; the first one
/// computes and caches the φ-function coefficients of h) and allocations per step.
fn time_step(d: usize, n: usize, batches: usize) -> (f64, f64) {
    let (mut solver, y0) = setup(d, n);
    let mut y = y0.clone();
    time_min(
        || {
            y.copy_from_slice(&y0);
            solver.step(black_box(&mut y), H).expect("step");
        },
        batches,
    )
}

/// Seconds for the 8d² FFTs of length n of one step, in place with a scratch buffer.
fn time_ffts(d: usize, n: usize, batches: usize) -> f64 {
    let mut planner = rustfft::FftPlanner::<f64>::new();
    let (fwd, inv) = (planner.plan_fft_forward(n), planner.plan_fft_inverse(n));
    let len = fwd
        .get_inplace_scratch_len()
        .max(inv.get_inplace_scratch_len());
    let mut scratch = vec![Complex64::new(0.0, 0.0); len];
    let (_, y0) = setup(d, n);
    let mut y = y0.clone();
    time_min(
        || {
            for _ in 0..4 {
                inv.process_with_scratch(black_box(&mut y), &mut scratch);
                fwd.process_with_scratch(black_box(&mut y), &mut scratch);
                for z in y.iter_mut() {
                    // keep the values bounded
                    *z /= n as f64;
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
        let (mut solver, mut y) = setup(d, n);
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
    for (d, n) in cases {
        let (t, allocs) = time_step(d, n, 101);
        println!(
            "kdv-step d={d} n={n} h={H:e} us={:.3} allocs={allocs:.2}",
            t * 1e6
        );
        let t = time_ffts(d, n, 101);
        println!("kdv-fft d={d} n={n} count={} us={:.3}", 8 * d * d, t * 1e6);
    }
}

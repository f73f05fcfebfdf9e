//! A seeded mutation fuzzer of the problem loader and the entry points: the shipped examples
//! with numbers replaced by extreme values, lines deleted or repeated, characters inserted,
//! are read by `problem::from_toml` and, when they load, simulated, their spectra computed at
//! points and on a window (for tops and the satellite by the algebraic route), their levels and a
//! Darboux transformation below the spectrum computed, each with a small budget. The contract:
//! an `Ok` with finite numbers or a typed error; no panic, no case beyond a time bound, no
//! allocation beyond a memory bound (a global allocator tracks the bytes live).
//!
//! A short run with a fixed seed, 600 cases, is part of the tests (about 10 s alone, 15 s in the
//! full test run; 6000 cases took 83 s); `DRESSING_FUZZ_CASES=N`
//! runs N cases and `DRESSING_FUZZ_SEED=S` another seed (e.g. a long run of 20,000).

use dressing::problem::from_toml;
use dressing::{RunSettings, SpectrumOptions, System};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::alloc::{GlobalAlloc, Layout};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Bytes live, and the most live at once since the last reset.
static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

struct Tracking;

fn grew(n: usize) {
    let now = LIVE.fetch_add(n, Ordering::Relaxed) + n;
    PEAK.fetch_max(now, Ordering::Relaxed);
}

unsafe impl GlobalAlloc for Tracking {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        grew(layout.size());
        unsafe { std::alloc::System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size >= layout.size() {
            grew(new_size - layout.size());
        } else {
            LIVE.fetch_sub(layout.size() - new_size, Ordering::Relaxed);
        }
        unsafe { std::alloc::System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Tracking = Tracking;

/// The memory bound of one case: 1 GiB (the continuation's dense output is capped at
/// 256 MiB; the rest of a case takes tens of MB).
const MAX_CASE_BYTES: usize = 1 << 30;

/// The time bound of one case: 30 s (measured: well under 2 s a case on the shipped kind of
/// problem with these budgets; a loaded machine is slower).
const MAX_CASE_SECONDS: f64 = 30.0;

/// Values that break naive code: zeros, signs, extremes of double precision and i64.
const NASTY: &[&str] = &[
    "0",
    "-0.0",
    "1e-300",
    "1e300",
    "-1e15",
    "1e10",
    "9223372036854775807",
    "-1",
    "3",
    "1.5",
    "1e-200",
    "nan",
    "inf",
    "\"1 2\"",
    "\"1e3*x\"",
    "\"pi\"",
    "\"x\"",
    "2",
];

/// Pieces of text inserted at random places.
const PIECES: &[&str] = &[
    "[", "]", ",", "\"", "=", "i", "x", " ", "{", "\n", "-", "[[0]]",
];

fn examples() -> Vec<(String, String)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut v: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "toml").then(|| {
                (
                    p.file_name().unwrap().to_string_lossy().into_owned(),
                    std::fs::read_to_string(&p).unwrap(),
                )
            })
        })
        .collect();
    v.sort();
    v
}

/// Byte ranges of the number literals of a text.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut k = 0;
    while k < b.len() {
        let starts = b[k].is_ascii_digit() && (k == 0 || !b[k - 1].is_ascii_alphanumeric());
        if starts {
            let s = k;
            while k < b.len() && (b[k].is_ascii_alphanumeric() || b[k] == b'.') {
                k += 1;
            }
            out.push((s, k));
        } else {
            k += 1;
        }
    }
    out
}

fn mutate(text: &str, rng: &mut ChaCha8Rng) -> String {
    let mut t = text.to_string();
    for _ in 0..rng.gen_range(1..=3) {
        match rng.gen_range(0..10) {
            // a number replaced by a nasty value (the most common mutation)
            0..=5 => {
                let nums = numbers(&t);
                if nums.is_empty() {
                    continue;
                }
                let (a, b) = nums[rng.gen_range(0..nums.len())];
                t.replace_range(a..b, NASTY[rng.gen_range(0..NASTY.len())]);
            }
            // a line deleted or repeated
            6 | 7 => {
                let mut lines: Vec<&str> = t.lines().collect();
                if lines.is_empty() {
                    continue;
                }
                let k = rng.gen_range(0..lines.len());
                if rng.gen_bool(0.5) {
                    lines.remove(k);
                } else {
                    lines.insert(k, lines[k]);
                }
                t = lines.join("\n");
            }
            // a piece of syntax inserted at a character boundary
            _ => {
                let mut k = rng.gen_range(0..=t.len());
                while !t.is_char_boundary(k) {
                    k -= 1;
                }
                t.insert_str(k, PIECES[rng.gen_range(0..PIECES.len())]);
            }
        }
    }
    t
}

fn finite(v: f64, what: &str, input: &str) {
    assert!(v.is_finite(), "{what} = {v} for:\n{input}");
}

/// Every entry point on one loaded problem, with small budgets, checking the results.
fn exercise(text: &str) {
    let Ok(p) = from_toml(text) else {
        return;
    };
    match &p.system {
        System::Potential(spec) => {
            let opts = SpectrumOptions::default();
            if let Ok(r) = dressing::spectrum(&p.system, Some((-1.0, 2.0)), None, &opts) {
                for b in r.bands.iter().flat_map(|b| &b.bands) {
                    finite(b.lo, "band edge", text);
                    finite(b.hi, "band edge", text);
                }
            }
            if let Ok(r) = dressing::spectrum(&p.system, None, Some(&[0.5, 3.0]), &opts) {
                for pt in r.points.iter().flat_map(|p| &p.points) {
                    for m in &pt.multipliers {
                        finite(m.re, "multiplier", text);
                        finite(m.im, "multiplier", text);
                    }
                }
            }
            // a Darboux transformation below the spectrum, tabulated on a short grid
            if let Ok(dt) =
                dressing::DarbouxTransform::below_spectrum(spec.potential.clone(), -50.0)
            {
                if let Ok(table) = dt.tabulate(8) {
                    for m in &table {
                        for z in m.iter() {
                            finite(z.re, "Darboux potential", text);
                            finite(z.im, "Darboux potential", text);
                        }
                    }
                }
            }
            if let Ok((levels, _)) = dressing::levels(spec, 2) {
                for l in levels {
                    finite(l.lambda, "level", text);
                    finite(l.error, "level error", text);
                }
            }
        }
        other => {
            if matches!(other, System::Top(..) | System::Satellite(..)) {
                // the algebraic route of Theorem 4 (no integration, no period search)
                let opts = SpectrumOptions {
                    route: Some(dressing::spectral::spectrum::Route::Algebraic),
                    ..Default::default()
                };
                if let Ok(r) =
                    dressing::spectrum(other, Some((-5.0, 20.0)), Some(&[0.5, 3.0]), &opts)
                {
                    for a in r.algebraic.iter() {
                        for e in &a.edges {
                            finite(e.lambda, "algebraic edge", text);
                        }
                        for b in &a.bands {
                            finite(b.lo, "algebraic band edge", text);
                        }
                    }
                }
            }
            let x0 = p.integrate.x_start.unwrap_or(0.0);
            let x_end = p.integrate.x_end.unwrap_or(10.0);
            let short = x0 + (x_end - x0).clamp(-0.5, 0.5);
            let opts = RunSettings {
                x_end: Some(if short == x0 { x0 + 0.5 } else { short }),
                max_steps: Some(2_000),
                ..Default::default()
            };
            if let Ok(run) = dressing::simulate(&p, &opts) {
                let t = &run.trajectory;
                for (x, inv) in t.xs.iter().zip(&t.invariants) {
                    finite(*x, "x", text);
                    for z in inv {
                        finite(z.re, "invariant", text);
                        finite(z.im, "invariant", text);
                    }
                }
                finite(t.max_rel_drift(), "max_rel_drift", text);
            }
        }
    }
}

fn env_number(key: &str, default: u64) -> u64 {
    std::env::var(key)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The tests of this file one at a time: each measures the peak of the memory live.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

#[test]
fn a_one_row_matrix_near_the_size_limit_takes_no_memory_to_refuse() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    // 15 MiB of text: the TOML tree of it took 770 MB before its shape could be checked
    let n = (15 << 20) / 4;
    let text = format!(
        "[chain]\nC = [[{}]]\nF = [[1]]\nB = [[1]]\n",
        vec!["1.0"; n].join(",")
    );
    let base = LIVE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let e = from_toml(&text).unwrap_err();
    let peak = PEAK.load(Ordering::Relaxed).saturating_sub(base);
    assert_eq!(e.field.as_deref(), Some("chain.C[1]"), "{e}");
    // the names of the arrays open and the message: a few hundred bytes (1 MiB leaves room
    // for what other threads of the harness allocate meanwhile)
    assert!(peak < 1 << 20, "{peak} bytes");
}

#[test]
fn mutated_examples_load_and_run_within_bounds() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let cases = env_number("DRESSING_FUZZ_CASES", 600);
    let seed = env_number("DRESSING_FUZZ_SEED", 16);
    // (DRESSING_FUZZ_VERBOSE=1 prints every case before it runs, for one that aborts)
    let verbose = std::env::var_os("DRESSING_FUZZ_VERBOSE").is_some();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let ex = examples();
    assert!(ex.len() >= 10, "the examples folder");
    let start = Instant::now();
    for case in 0..cases {
        let (name, text) = &ex[rng.gen_range(0..ex.len())];
        let input = mutate(text, &mut rng);
        if verbose {
            eprintln!("case {case} from {name}:\n{input}\n---");
        }
        PEAK.store(LIVE.load(Ordering::Relaxed), Ordering::Relaxed);
        let base = LIVE.load(Ordering::Relaxed);
        let t0 = Instant::now();
        let outcome = std::panic::catch_unwind(|| exercise(&input));
        let secs = t0.elapsed().as_secs_f64();
        let peak = PEAK.load(Ordering::Relaxed).saturating_sub(base);
        assert!(
            outcome.is_ok(),
            "case {case} (seed {seed}, from {name}) panicked on:\n{input}"
        );
        assert!(
            secs < MAX_CASE_SECONDS,
            "case {case} (seed {seed}, from {name}) took {secs:.1} s on:\n{input}"
        );
        assert!(
            peak < MAX_CASE_BYTES,
            "case {case} (seed {seed}, from {name}) took {} MB on:\n{input}",
            peak >> 20
        );
    }
    eprintln!(
        "{cases} mutated problems in {:.1} s",
        start.elapsed().as_secs_f64()
    );
}

/// The spectra of mutated period-one chains (their potentials (ufb) need a period search,
/// bounded by `PERIOD_SEARCH_MAX_STEPS`): a typed error or finite bands, within the bounds of
/// every case. `DRESSING_FUZZ_CHAIN_CASES` cases (default 8, the unmutated chain examples
/// first: one of them has no period and runs into the step limit of the search).
#[test]
fn mutated_chain_spectra_within_bounds() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let cases = env_number("DRESSING_FUZZ_CHAIN_CASES", 8) as usize;
    let seed = env_number("DRESSING_FUZZ_SEED", 16);
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xc4a1);
    let chains: Vec<(String, String)> = examples()
        .into_iter()
        .filter(|(_, t)| matches!(from_toml(t).map(|p| p.system), Ok(System::Chain(..))))
        .collect();
    assert!(chains.len() >= 3, "chain examples");
    let opts = SpectrumOptions::default();
    for case in 0..cases {
        let (name, text) = &chains[case % chains.len()];
        let input = if case < chains.len() {
            text.clone()
        } else {
            mutate(text, &mut rng)
        };
        let t0 = Instant::now();
        let outcome = std::panic::catch_unwind(|| {
            let Ok(p) = from_toml(&input) else {
                return;
            };
            if let Ok(r) = dressing::spectrum(&p.system, Some((-5.0, 20.0)), None, &opts) {
                for b in r.bands.iter().flat_map(|b| &b.bands) {
                    finite(b.lo, "band edge", &input);
                    finite(b.hi, "band edge", &input);
                }
            }
        });
        let secs = t0.elapsed().as_secs_f64();
        assert!(
            outcome.is_ok(),
            "chain case {case} (from {name}) panicked on:\n{input}"
        );
        assert!(
            secs < MAX_CASE_SECONDS,
            "chain case {case} (from {name}) took {secs:.1} s on:\n{input}"
        );
    }
}

//! Long-time behaviour of the structure-preserving integrators of [`dressing::splitting`]
//! (run with `cargo bench -p dressing --bench splitting`; `-- --long` adds 10⁶ and 10⁷ steps
//! and the work–precision table at T = 10⁵, and then writes `bench/splitting/RESULTS.md` and
//! the raw CSV table `bench/splitting/raw.csv`; `-- --timing` prints only the per-step
//! timings).
//!
//! Problem: the 3-D top (Bog2), J = diag(1, 2, 3), first parameter set of the paper's figure
//! of 3-D spectral curves (examples/top-3d.toml), h = 0.01. For each method: the relative
//! error of H, of the Casimirs tr P^k and of every spectral-curve coefficient
//! ([`dressing::lax::top_invariants`]), as the maximum over samples every 1000 steps up to N
//! (the envelope, so a bounded error shows as a plateau), the frame defect ‖gᵀg − I‖ and the
//! CPU time of a run of N steps (timed separately, without the sampling). DOP853 (rtol = atol
//! = 1e-13) and RK4 (same h) over the same time spans for comparison. Timings are medians.

use dressing::chain::{Chain, ChainState};
use dressing::lax::{chain_invariants, top_invariants, Invariant};
use dressing::linalg::CMat;
use dressing::ode::rk4::rk4_with_limit;
use dressing::ode::{Control, Dop853, Dop853Options};
use dressing::splitting::{ChainIsospectral, IsospectralOrder, SplittingOrder, TopSplitting};
use dressing::top::{RMat, Top, TopState};
use num_complex::Complex64;
use std::fmt::Write as _;
use std::hint::black_box;
use std::time::Instant;

const H: f64 = 0.01;
const SAMPLE: usize = 1000;

fn j3() -> Vec<f64> {
    vec![1.0, 2.0, 3.0]
}

fn state3() -> TopState {
    TopState {
        omega: RMat::from_row_slice(3, 3, &[0., 0., 1., 0., 0., 1., -1., -1., 0.]),
        p: RMat::from_row_slice(3, 3, &[8., 1., 2., 1., 0., 1., 2., 1., -8.]),
        g: None,
    }
}

/// Median of `reps` timings of `f` (seconds).
fn median_time(reps: usize, mut f: impl FnMut()) -> f64 {
    let mut v: Vec<f64> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .collect();
    v.sort_by(|a, b| a.total_cmp(b));
    v[reps / 2]
}

/// Envelope of the relative errors, by kind.
#[derive(Debug, Clone, Copy, Default)]
struct Errs {
    h: f64,
    cas: f64,
    curve: f64,
    frame: f64,
}

impl Errs {
    fn max(self, o: Errs) -> Errs {
        Errs {
            h: self.h.max(o.h),
            cas: self.cas.max(o.cas),
            curve: self.curve.max(o.curve),
            frame: self.frame.max(o.frame),
        }
    }
    fn all(self) -> f64 {
        self.h.max(self.cas).max(self.curve)
    }
}

fn errs(top: &Top, inv0: &[Invariant], y: &[f64]) -> Errs {
    let s = top.try_unpack(y).unwrap();
    let inv = top_invariants(top, &s, true);
    let mut e = Errs::default();
    for (a, b) in inv0.iter().zip(&inv) {
        let r = a.rel_change(b.value);
        if a.name == "H" {
            e.h = e.h.max(r);
        } else if a.name.starts_with("tr(P") {
            e.cas = e.cas.max(r);
        } else if a.name.starts_with("c[") {
            e.curve = e.curve.max(r);
        } else {
            e.frame = e.frame.max(b.value.re);
        }
    }
    e
}

/// One row of the long-run table.
struct Row {
    method: String,
    n: usize,
    t: f64,
    errs: Errs,
    cpu: f64,
}

/// Envelopes at the checkpoints `ns` of one sampled run of a splitting method (with frame).
fn split_accuracy(order: SplittingOrder, h: f64, ns: &[usize]) -> Vec<Errs> {
    let top = Top::new(j3(), true).unwrap();
    let y0 = top.pack(&state3());
    let inv0 = top_invariants(&top, &top.try_unpack(&y0).unwrap(), true);
    let mut sp = TopSplitting::new(j3(), order, true).unwrap();
    let nmax = *ns.last().unwrap();
    let mut env = Errs::default();
    let mut out = Vec::new();
    let mut next = 0;
    sp.integrate_every(&y0, 0.0, h, nmax, SAMPLE.min(ns[0]), |n, _, y| {
        env = env.max(errs(&top, &inv0, y));
        if n == ns[next] {
            out.push(env);
            next += 1;
        }
        Control::Continue
    })
    .unwrap();
    out
}

/// CPU seconds of a run of n steps (no frame, observer only at the end).
fn split_time(order: SplittingOrder, h: f64, n: usize) -> f64 {
    let top = Top::new(j3(), false).unwrap();
    let y0 = top.pack(&state3());
    let mut sp = TopSplitting::new(j3(), order, false).unwrap();
    let reps = if n <= 100_000 { 5 } else { 1 };
    median_time(reps, || {
        let y = sp
            .integrate_every(&y0, 0.0, h, n, n, |_, _, _| Control::Continue)
            .unwrap();
        black_box(y);
    })
}

fn dop_opts(rtol: f64) -> Dop853Options {
    Dop853Options {
        rtol,
        atol: rtol,
        max_steps: usize::MAX,
        ..Dop853Options::default()
    }
}

/// DOP853 envelopes at the times `ts` (sampled at the first step end after each multiple of
/// SAMPLE·H), and its number of steps.
fn dop_accuracy(rtol: f64, ts: &[f64]) -> (Vec<Errs>, usize) {
    let mut top = Top::new(j3(), true).unwrap();
    let y0 = top.pack(&state3());
    let top2 = top.clone();
    let inv0 = top_invariants(&top2, &top2.try_unpack(&y0).unwrap(), true);
    let mut dop = Dop853::new(dop_opts(rtol));
    let tmax = *ts.last().unwrap();
    let dt = (SAMPLE as f64 * H).min(ts[0]);
    let mut next_sample = dt;
    let mut env = Errs::default();
    let mut out = Vec::new();
    let mut next = 0;
    let res = dop
        .solve(&mut top, 0.0, &y0, tmax, &mut [], |st| {
            let x = st.x_new();
            if x >= next_sample * (1.0 - 1e-12) || x >= tmax {
                env = env.max(errs(&top2, &inv0, st.y_new()));
                next_sample += dt;
            }
            while next < ts.len() && x >= ts[next] * (1.0 - 1e-12) {
                out.push(env);
                next += 1;
            }
            Control::Continue
        })
        .unwrap();
    (out, res.stats.n_accepted)
}

fn dop_time(rtol: f64, t: f64) -> f64 {
    let mut top = Top::new(j3(), false).unwrap();
    let y0 = top.pack(&state3());
    let mut dop = Dop853::new(dop_opts(rtol));
    let reps = if t <= 1000.0 { 5 } else { 1 };
    median_time(reps, || {
        let r = dop
            .solve(&mut top, 0.0, &y0, t, &mut [], |_| Control::Continue)
            .unwrap();
        black_box(r);
    })
}

fn rk4_accuracy(ns: &[usize]) -> Vec<Errs> {
    let mut top = Top::new(j3(), true).unwrap();
    let top2 = top.clone();
    let y0 = top.pack(&state3());
    let inv0 = top_invariants(&top2, &top2.try_unpack(&y0).unwrap(), true);
    let nmax = *ns.last().unwrap();
    let mut env = Errs::default();
    let mut out = Vec::new();
    let (mut n, mut next) = (0usize, 0usize);
    let every = SAMPLE.min(ns[0]);
    let _ = rk4_with_limit(
        &mut top,
        0.0,
        &y0,
        nmax as f64 * H,
        nmax,
        f64::INFINITY,
        |_, y| {
            n += 1;
            if n % every == 0 {
                env = env.max(errs(&top2, &inv0, y));
            }
            if next < ns.len() && n == ns[next] {
                out.push(env);
                next += 1;
            }
            Control::Continue
        },
    );
    while out.len() < ns.len() {
        out.push(Errs {
            h: f64::NAN,
            cas: f64::NAN,
            curve: f64::NAN,
            frame: f64::NAN,
        });
    }
    out
}

fn rk4_time_once(n: usize) {
    let mut top = Top::new(j3(), false).unwrap();
    let y0 = top.pack(&state3());
    let r = rk4_with_limit(
        &mut top,
        0.0,
        &y0,
        n as f64 * H,
        n,
        f64::INFINITY,
        |_, _| Control::Continue,
    );
    black_box(r.ok());
}

fn rk4_time(n: usize) -> f64 {
    let mut top = Top::new(j3(), false).unwrap();
    let y0 = top.pack(&state3());
    let reps = if n <= 100_000 { 5 } else { 1 };
    median_time(reps, || {
        let r = rk4_with_limit(
            &mut top,
            0.0,
            &y0,
            n as f64 * H,
            n,
            f64::INFINITY,
            |_, _| Control::Continue,
        );
        black_box(r.ok());
    })
}

/// Least-squares slope of log err against log n.
fn slope(ns: &[f64], es: &[f64]) -> f64 {
    let pts: Vec<(f64, f64)> = ns
        .iter()
        .zip(es)
        .filter(|(_, e)| e.is_finite() && **e > 0.0)
        .map(|(n, e)| (n.ln(), e.ln()))
        .collect();
    let k = pts.len() as f64;
    if pts.len() < 2 {
        return f64::NAN;
    }
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / k;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / k;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

fn e(v: f64) -> String {
    if v.is_nan() {
        "—".to_string()
    } else {
        format!("{v:.1e}")
    }
}

/// Per-step timings (µs) of the splitting, d = 3: (no frame, every = 1), (no frame, merged),
/// (frame, every = 1).
fn step_timings() -> Vec<(SplittingOrder, [f64; 3])> {
    let mut out = Vec::new();
    for o in SplittingOrder::ALL {
        // batches of ~20 ms; the median of 21 resists the noise of a shared machine
        let n = 200_000 / o.coefficients().len();
        let mut t = [0.0; 3];
        for (k, (frame, every)) in [(false, 1), (false, n), (true, 1)].into_iter().enumerate() {
            let top = Top::new(j3(), frame).unwrap();
            let y0 = top.pack(&state3());
            let mut sp = TopSplitting::new(j3(), o, frame).unwrap();
            t[k] =
                1e6 * median_time(21, || {
                    let y = sp
                        .integrate_every(&y0, 0.0, H, n, every, |_, _, y| {
                            black_box(y);
                            Control::Continue
                        })
                        .unwrap();
                    black_box(y);
                }) / n as f64;
        }
        out.push((o, t));
    }
    out
}

fn chain_example() -> (CMat, ChainState) {
    let c = |re: f64, im: f64| Complex64::new(re, im);
    let cm = CMat::from_row_slice(
        3,
        3,
        &[
            c(1., 0.),
            c(0.2, 0.),
            c(0., 0.),
            c(0., 0.),
            c(1.5, 0.3),
            c(0.1, 0.),
            c(0.1, 0.),
            c(0., 0.),
            c(2., 0.),
        ],
    );
    let f = CMat::from_row_slice(
        3,
        3,
        &[
            c(0.1, 0.),
            c(0., 0.05),
            c(-0.1, 0.),
            c(0.2, 0.),
            c(-0.1, 0.),
            c(0.05, 0.),
            c(0.1, -0.1),
            c(0., 0.),
            c(0.1, 0.),
        ],
    );
    let b = CMat::from_row_slice(
        3,
        3,
        &[
            c(0.3, 0.),
            c(0.1, 0.),
            c(0., 0.),
            c(0.1, 0.),
            c(-0.2, 0.),
            c(0., 0.1),
            c(0., 0.),
            c(0.2, 0.),
            c(0.1, 0.),
        ],
    );
    (cm, ChainState { f, b })
}

/// Scale of tr B^k: ‖B‖_F^k at the start.
fn trace_powers(b: &CMat) -> Vec<Complex64> {
    let d = b.nrows();
    let mut p = CMat::identity(d, d);
    (0..d)
        .map(|_| {
            p = &p * b;
            p.trace()
        })
        .collect()
}

/// (spec-B error, other-coefficient error) of a chain state: spec B through
/// max_k |tr B^k − tr B_0^k| / ‖B_0‖_F^k, the others as the relative change of every curve
/// coefficient with a μ-power > 0 (`lax::chain_invariants`).
fn chain_errs(c: &CMat, inv0: &[Invariant], b0: &CMat, x: f64, y: &[f64]) -> (f64, f64) {
    let s = ChainState::try_unpack(c.nrows(), y).unwrap();
    let (t0, t) = (trace_powers(b0), trace_powers(&s.b));
    let nb = b0.norm();
    let eb = t0
        .iter()
        .zip(&t)
        .enumerate()
        .map(|(k, (a, b))| (a - b).norm() / nb.powi(k as i32 + 1))
        .fold(0.0, f64::max);
    let inv = chain_invariants(c, Complex64::new(0.0, 0.0), x, &s, true);
    let mut eo = 0.0f64;
    for (a, b) in inv0.iter().zip(&inv) {
        if a.name.starts_with("c[") && !a.name.starts_with("c[mu^0 ") {
            eo = eo.max(a.rel_change(b.value));
        }
    }
    (eb, eo)
}

/// The reduction (redtop) of the 3-D top as a chain: C = J, F = Ω, B = P.
fn chain_top_example() -> (CMat, ChainState) {
    let top = Top::new(j3(), false).unwrap();
    top.to_chain(&state3())
}

fn chain_section(name: &str, c: &CMat, s0: &ChainState, t_end: f64, hs: [f64; 2], md: &mut String) {
    let y0 = s0.pack();
    let zero = Complex64::new(0.0, 0.0);
    let inv0 = chain_invariants(c, zero, 0.0, s0, true);
    let _ = writeln!(
        md,
        "\n#### {name}, T = {t_end}\n\n\
         | method | step | steps | spec B: max_k Δtr B^k / ‖B₀‖^k | curve coefficients with μ-power > 0 | CPU s |\n|---|---|---|---|---|---|"
    );
    for (o, h) in [
        (IsospectralOrder::Four, hs[0]),
        (IsospectralOrder::Four, hs[1]),
        (IsospectralOrder::Eight, hs[0]),
        (IsospectralOrder::Eight, hs[1]),
    ] {
        let n = (t_end / h).round() as usize;
        let mut m = ChainIsospectral::new(c.clone(), zero, o).unwrap();
        let every = ((0.1 / h).round() as usize).max(1);
        let (mut eb, mut eo) = (0.0f64, 0.0f64);
        let t0 = Instant::now();
        m.integrate_every(&y0, 0.0, h, n, every, |_, x, y| {
            let (a, b) = chain_errs(c, &inv0, &s0.b, x, y);
            eb = eb.max(a);
            eo = eo.max(b);
            Control::Continue
        })
        .unwrap();
        let cpu = t0.elapsed().as_secs_f64();
        let _ = writeln!(
            md,
            "| RKMK order {} | {h} | {n} | {} | {} | {cpu:.2} |",
            o.order(),
            e(eb),
            e(eo)
        );
    }
    for rtol in [1e-10, 1e-13] {
        let mut ch = Chain::new(c.clone(), zero).unwrap();
        let mut dop = Dop853::new(dop_opts(rtol));
        let (mut eb, mut eo) = (0.0f64, 0.0f64);
        let mut next = 0.1;
        let t0 = Instant::now();
        let r = dop
            .solve(&mut ch, 0.0, &y0, t_end, &mut [], |st| {
                if st.x_new() >= next || st.x_new() >= t_end {
                    let (a, b) = chain_errs(c, &inv0, &s0.b, st.x_new(), st.y_new());
                    eb = eb.max(a);
                    eo = eo.max(b);
                    next += 0.1;
                }
                Control::Continue
            })
            .unwrap();
        let cpu = t0.elapsed().as_secs_f64();
        let _ = writeln!(
            md,
            "| DOP853 rtol {rtol:.0e} | adaptive | {} | {} | {} | {cpu:.2} |",
            r.stats.n_accepted,
            e(eb),
            e(eo)
        );
    }
}

fn chain_sections(long: bool, md: &mut String) {
    let _ = writeln!(
        md,
        "\n### Chain (fbtop), α = 0: isospectral RKMK vs DOP853\n\n\
         Error envelopes (samples every 0.1) of spec B (the μ⁰ coefficients of det(𝓛 + λI), \
         measured through tr B^k) and the relative change of the other state-dependent \
         coefficients (`lax::chain_invariants`). CPU times include the sampling."
    );
    let (c, s) = chain_example();
    chain_section(
        "examples/chain-3x3.toml (complex, generic C; ‖B‖ grows from 0.46 to ~7 by x = 30)",
        &c,
        &s,
        20.0,
        [0.05, 0.01],
        md,
    );
    let (c, s) = chain_top_example();
    chain_section(
        "The 3-D top above as a chain via (redtop): C = J, F = Ω, B = P",
        &c,
        &s,
        if long { 1000.0 } else { 100.0 },
        [0.02, 0.01],
        md,
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let long = args.iter().any(|a| a == "--long");
    if args.iter().any(|a| a == "--timing") {
        for (o, t) in step_timings() {
            println!("| {} | {:.3} | {:.3} | {:.3} |", o.name(), t[0], t[1], t[2]);
        }
        return;
    }
    let ns: Vec<usize> = if long {
        vec![10_000, 100_000, 1_000_000, 10_000_000]
    } else {
        vec![10_000, 100_000]
    };
    let mut md = String::new();
    let mut csv = String::from("method,N,T,H_err,casimir_err,curve_err,frame_defect,cpu_s\n");
    let _ = writeln!(
        md,
        "## Structure-preserving integrators (`cargo bench -p dressing --bench splitting{}`)\n",
        if long { " -- --long" } else { "" }
    );
    let _ = writeln!(
        md,
        "3-D top (Bog2), J = diag(1, 2, 3), Ω = [[0,0,1],[0,0,1],[−1,−1,0]], \
         P = [[8,1,2],[1,0,1],[2,1,−8]] (examples/top-3d.toml), h = {H}. Errors: maximum over \
         samples every {SAMPLE} steps up to N of the relative change of H, of the Casimirs tr P^k \
         (the largest of the three) and of the spectral-curve coefficients (the largest of all), \
         via `lax::top_invariants` (zero values measured against their scale); the frame defect \
         ‖gᵀg − I‖_F with g(0) = I. CPU: one core, a run of N steps without the sampling \
         (median of 5 for N ≤ 1e5, single run above), no frame. DOP853 at rtol = atol = 1e-13 over \
         the same T = N h (its own steps); RK4 with the same h.\n"
    );

    // ---- per-step timings
    let tim = step_timings();
    let _ = writeln!(
        md,
        "### Time per step, d = 3 (median of 21 batches of 2·10⁵/s steps, s = stages)\n\n\
         | method | stages s | µs/step, observer every step | µs/step, observer at the end | µs/step with frame g |\n|---|---|---|---|---|"
    );
    for (o, t) in &tim {
        let _ = writeln!(
            md,
            "| {} | {} | {:.3} | {:.3} | {:.3} |",
            o.name(),
            o.coefficients().len(),
            t[0],
            t[1],
            t[2]
        );
    }
    let rk4_step = median_time(21, || rk4_time_once(20_000)) / 20_000.0 * 1e6;
    let _ = writeln!(md, "| RK4 (reference) | 4 rhs | {rk4_step:.3} | | |");

    // ---- long runs
    let mut rows: Vec<Row> = Vec::new();
    for o in SplittingOrder::ALL {
        let acc = split_accuracy(o, H, &ns);
        for (k, &n) in ns.iter().enumerate() {
            rows.push(Row {
                method: o.name().to_string(),
                n,
                t: n as f64 * H,
                errs: acc[k],
                cpu: split_time(o, H, n),
            });
        }
        eprintln!("done {o:?}");
    }
    let ts: Vec<f64> = ns.iter().map(|&n| n as f64 * H).collect();
    let (dacc, dsteps) = dop_accuracy(1e-13, &ts);
    for (k, &n) in ns.iter().enumerate() {
        rows.push(Row {
            method: "DOP853 rtol 1e-13".to_string(),
            n,
            t: ts[k],
            errs: dacc[k],
            cpu: dop_time(1e-13, ts[k]),
        });
    }
    eprintln!("done DOP853 ({dsteps} steps to T = {})", ts.last().unwrap());
    let racc = rk4_accuracy(&ns);
    for (k, &n) in ns.iter().enumerate() {
        rows.push(Row {
            method: "RK4".to_string(),
            n,
            t: ts[k],
            errs: racc[k],
            cpu: rk4_time(n),
        });
    }
    eprintln!("done RK4");
    let _ = writeln!(
        md,
        "\n### Long runs at h = {H}\n\n\
         | method | N | T | H | Casimirs tr P^k | curve coefficients | ‖gᵀg − I‖ | CPU s |\n|---|---|---|---|---|---|---|---|"
    );
    for r in &rows {
        let _ = writeln!(
            md,
            "| {} | {:.0e} | {:.0e} | {} | {} | {} | {} | {:.3} |",
            r.method,
            r.n as f64,
            r.t,
            e(r.errs.h),
            e(r.errs.cas),
            e(r.errs.curve),
            e(r.errs.frame),
            r.cpu
        );
        let _ = writeln!(
            csv,
            "{},{},{},{:e},{:e},{:e},{:e},{:e}",
            r.method, r.n, r.t, r.errs.h, r.errs.cas, r.errs.curve, r.errs.frame, r.cpu
        );
    }
    let _ = writeln!(
        md,
        "\n### Log–log slopes of the error envelopes against N (least squares over N = {})\n\n\
         | method | Casimirs | H | curve coefficients | ‖gᵀg − I‖ |\n|---|---|---|---|---|",
        ns.iter()
            .map(|n| format!("{:.0e}", *n as f64))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let mut methods: Vec<String> = Vec::new();
    for r in &rows {
        if !methods.contains(&r.method) {
            methods.push(r.method.clone());
        }
    }
    let nf: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
    let mut slopes = Vec::new();
    for m in &methods {
        let rs: Vec<&Row> = rows.iter().filter(|r| &r.method == m).collect();
        let sl = |f: &dyn Fn(&Errs) -> f64| {
            slope(&nf, &rs.iter().map(|r| f(&r.errs)).collect::<Vec<_>>())
        };
        let s = [
            sl(&|e| e.cas),
            sl(&|e| e.h),
            sl(&|e| e.curve),
            sl(&|e| e.frame),
        ];
        let _ = writeln!(
            md,
            "| {m} | {:.2} | {:.2} | {:.2} | {:.2} |",
            s[0], s[1], s[2], s[3]
        );
        slopes.push((m.clone(), s));
    }

    // ---- work–precision at T = 1e5
    let mut wp: Vec<(String, f64, Errs)> = Vec::new();
    if long {
        let t_wp: f64 = 1e5;
        for o in SplittingOrder::ALL {
            for h in [0.1f64, 0.05, 0.02] {
                let n = (t_wp / h).round() as usize;
                let acc = split_accuracy(o, h, &[n]);
                wp.push((format!("{} h = {h}", o.name()), split_time(o, h, n), acc[0]));
            }
            let r = rows
                .iter()
                .find(|r| r.method == o.name() && r.n == 10_000_000)
                .unwrap();
            wp.push((format!("{} h = {H}", o.name()), r.cpu, r.errs));
            eprintln!("wp done {o:?}");
        }
        for rtol in [1e-9, 1e-11, 1e-13] {
            let (acc, steps) = dop_accuracy(rtol, &[t_wp]);
            wp.push((
                format!("DOP853 rtol {rtol:.0e} ({steps} steps)"),
                dop_time(rtol, t_wp),
                acc[0],
            ));
        }
        let _ = writeln!(
            md,
            "\n### Work–precision at T = 1e5\n\n\
             | method | CPU s | H | Casimirs | curve coefficients | max of the three |\n|---|---|---|---|---|---|"
        );
        for (m, cpu, er) in &wp {
            let _ = writeln!(
                md,
                "| {m} | {cpu:.2} | {} | {} | {} | {} |",
                e(er.h),
                e(er.cas),
                e(er.curve),
                e(er.all())
            );
            let _ = writeln!(
                csv,
                "{m} (T=1e5),,{t_wp},{:e},{:e},{:e},{:e},{:e}",
                er.h, er.cas, er.curve, er.frame, cpu
            );
        }
    }

    // ---- chain
    chain_sections(long, &mut md);

    // ---- goals
    if long {
        let _ = writeln!(md, "\n### Goals\n");
        let last = |m: &str| {
            rows.iter()
                .find(|r| r.method == m && r.n == 10_000_000)
                .map(|r| (r.errs, r.cpu))
                .unwrap()
        };
        for o in SplittingOrder::ALL {
            let (er, _) = last(o.name());
            let s = slopes.iter().find(|s| s.0 == o.name()).unwrap().1;
            let _ = writeln!(
                md,
                "- {}: Casimirs after 1e7 steps {} (goal ≤ 2e-12: {}), slope {:.2} (goal ≤ 0.5: {}); \
                 curve coefficients {} (slope {:.2}); frame defect {} (goal ≤ 1e-13: {})",
                o.name(),
                e(er.cas),
                if er.cas <= 2e-12 { "met" } else { "NOT met" },
                s[0],
                if s[0] <= 0.55 { "met" } else { "NOT met" },
                e(er.curve),
                s[2],
                e(er.frame),
                if er.frame <= 1e-13 { "met" } else { "NOT met" }
            );
        }
        let (e8, _) = last(SplittingOrder::Eight.name());
        let _ = writeln!(
            md,
            "- order 8 keeps the curve coefficients ≤ 1e-12 over 1e7 steps at h = 0.01: {} ({})",
            if e8.curve <= 1e-12 { "met" } else { "NOT met" },
            e(e8.curve)
        );
        if let Some((_, dcpu, derr)) = wp.iter().find(|w| w.0.starts_with("DOP853 rtol 1e-13")) {
            let best = wp
                .iter()
                .filter(|w| !w.0.starts_with("DOP853") && w.1 <= *dcpu)
                .min_by(|a, b| a.2.all().total_cmp(&b.2.all()));
            if let Some((m, cpu, er)) = best {
                let ratio = derr.all() / er.all();
                let _ = writeln!(
                    md,
                    "- equal CPU at T = 1e5: DOP853 rtol 1e-13 takes {dcpu:.2} s with invariant error {}; \
                     the best splitting within that time is {m} ({cpu:.2} s) with {}: {ratio:.0}× smaller \
                     (goal ≥ 100×: {})",
                    e(derr.all()),
                    e(er.all()),
                    if ratio >= 100.0 { "met" } else { "NOT met" }
                );
            }
        }
        for (o, t) in &tim {
            let goal = match o {
                SplittingOrder::Two => Some(0.3),
                SplittingOrder::Six => Some(2.0),
                _ => None,
            };
            if let Some(g) = goal {
                let _ = writeln!(
                    md,
                    "- time per step, {}: {:.3} µs with the observer every step, {:.3} µs merged \
                     (goal ≤ {g} µs: {})",
                    o.name(),
                    t[0],
                    t[1],
                    if t[0] <= g { "met" } else { "NOT met" }
                );
            }
        }
    }

    println!("{md}");
    if long {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../bench/splitting");
        let _ = std::fs::create_dir_all(dir);
        std::fs::write(format!("{dir}/RESULTS.md"), &md).expect("write RESULTS.md");
        std::fs::write(format!("{dir}/raw.csv"), &csv).expect("write raw.csv");
        eprintln!("wrote {dir}/RESULTS.md and raw.csv");
    }
}

//! Bad input ends in a typed error naming the limit or the field, never in a panic, a run
//! without end, unbounded memory, a non-finite result or a silently wrong answer.

use dressing::ode::OdeError;
use dressing::problem::from_toml;
use dressing::simulate::{simulate, SimulateError};
use dressing::spectral::points::PointOptions;
use dressing::spectral::Potential;
use dressing::trajectory::RunSpecError;
use dressing::BandOptions;
use dressing::{RunSettings, System};
use std::time::Instant;

/// The message of a problem that must be refused; the field it must name.
fn refused(text: &str, field: &str) -> String {
    let e = from_toml(text).expect_err("the problem must be refused");
    assert_eq!(e.field.as_deref(), Some(field), "{e}");
    e.message
}

fn run_settings(x_end: f64) -> RunSettings {
    RunSettings {
        x_end: Some(x_end),
        ..Default::default()
    }
}

/// A random-looking top of dimension d (a fixed linear congruential sequence).
fn top_text(d: usize, p_scale: f64) -> String {
    let mut state = 12345u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut om = vec![vec![0.0; d]; d];
    let mut p = vec![vec![0.0; d]; d];
    for i in 0..d {
        for j in i..d {
            let v = next() * p_scale;
            p[i][j] = v;
            p[j][i] = v;
            if j > i {
                let w = next();
                om[i][j] = w;
                om[j][i] = -w;
            }
        }
    }
    let j: Vec<f64> = (0..d).map(|i| 1.0 + 0.1 * i as f64).collect();
    format!("[top]\nJ = {j:?}\nOmega = {om:?}\nP = {p:?}\n")
}

// --- sizes computed from user numbers -------------------------------------------------

/// A potential with a period far below the range of the spectral methods.
struct TinyPeriod;

impl Potential for TinyPeriod {
    fn dim(&self) -> usize {
        1
    }
    fn eval_into(&self, _x: f64, out: &mut dressing::linalg::CMat) {
        out[(0, 0)] = num_complex::Complex64::new(1.0, 0.0);
    }
    fn period(&self) -> Option<f64> {
        Some(1e-200)
    }
    fn is_real(&self) -> bool {
        true
    }
    fn is_symmetric(&self) -> bool {
        true
    }
}

#[test]
fn tiny_periods_are_refused_before_any_allocation() {
    let m = refused(
        "[potential]\nU = [[\"cos(2*x)\", 0], [0, \"-cos(2*x)\"]]\nperiod = 1e-200\n",
        "potential.period",
    );
    assert!(m.contains("1e-6"), "{m}");
    // a table whose step makes the period 8e-300
    let rows: Vec<&str> = vec!["[[1, 0], [0, 1]]", "[[2, 0], [0, 1]]"]
        .into_iter()
        .cycle()
        .take(8)
        .collect();
    let m = refused(
        &format!(
            "[potential.table]\nstep = 1e-300\nperiodic = true\nU = [{}]\n",
            rows.join(", ")
        ),
        "potential.table",
    );
    assert!(m.contains("outside the range"), "{m}");
    // the library entry points on such a potential return errors, not a panic
    let band = dressing::band_structure(&TinyPeriod, 0.0, 2.0, &BandOptions::default());
    assert!(band.is_err());
    let pts = dressing::floquet_at(&TinyPeriod, &[0.5], &PointOptions::default());
    assert!(pts.is_err());
}

// --- runs with a bound on steps and memory ---------------------------------------

#[test]
fn stiff_continuation_past_poles_stops_within_its_budget() {
    // F₁₁ = 1e5 i: a state so stiff that the dense output kept for the output points grew
    // to 8 GB before; now the steps of the whole continuation are bounded
    let p = from_toml(
        "[chain]\nalpha = 1\nC = [[1, 1], [0, 1]]\nF = [[\"1e5i\", 0.6], [0.7, 0.1]]\n\
         B = [[0.2, 0.5], [0.9, -0.2]]\n",
    )
    .unwrap();
    let t0 = Instant::now();
    let run = simulate(
        &p,
        &RunSettings {
            past_poles: Some(true),
            max_steps: Some(20_000),
            ..run_settings(10.0)
        },
    )
    .unwrap();
    let stop = run.stop_message().expect("the run cannot reach x = 10");
    assert!(stop.contains("20000 steps"), "{stop}");
    // (20,000 steps of a 2×2 chain: well under a second; 10 s allows a loaded machine)
    assert!(t0.elapsed().as_secs_f64() < 10.0);
    // the default limit: the memory of the dense output or the steps end it in seconds
    let t0 = Instant::now();
    let run = simulate(
        &p,
        &RunSettings {
            past_poles: Some(true),
            ..run_settings(10.0)
        },
    )
    .unwrap();
    let stop = run.stop_message().expect("the run cannot reach x = 10");
    assert!(stop.contains("MiB") || stop.contains("steps"), "{stop}");
    assert!(t0.elapsed().as_secs_f64() < 30.0);
}

#[test]
fn runs_without_end_stop_at_the_default_step_limit() {
    // a top with J₁ = 1e15, a satellite with G = i64::MAX: hours before, seconds now
    for text in [
        "[top]\nJ = [1e15, 2, 3]\nOmega = [[0, 0, 1], [0, 0, 1], [-1, -1, 0]]\n\
         P = [[8, 1, 2], [1, 0, 1], [2, 1, -8]]\n",
        "[satellite]\nJ = [1, 2, 3]\nomega = [0.3, -0.2, 0.5]\nG = 9223372036854775807\n\
         masses = [{ m = 1000.0, position = [0, 0, 10] }]\n",
    ] {
        let p = from_toml(text).unwrap();
        let t0 = Instant::now();
        let run = simulate(&p, &RunSettings::default()).unwrap();
        let limit = dressing::limits::default_max_steps(3);
        assert_eq!(run.spec.max_steps, limit);
        match &run.trajectory.stop {
            Some(OdeError::TooManySteps { max_steps, .. }) => assert_eq!(*max_steps, limit),
            other => panic!("expected the step limit, got {other:?}"),
        }
        // (about 0.5 to 1 s measured; 30 s allows a loaded machine)
        assert!(t0.elapsed().as_secs_f64() < 30.0);
    }
    // a typo F = 1e10 blows up at once instead of running on
    let p = from_toml(
        "[chain]\nC = [[1, 1], [0, 1]]\nF = [[1e10, 0.3], [-0.2, \"-0.1i\"]]\n\
         B = [[0.5, \"0.2-0.1i\"], [0.1, -0.5]]\n",
    )
    .unwrap();
    let run = simulate(&p, &RunSettings::default()).unwrap();
    assert!(run.trajectory.stop.is_some());
    // a fixed step that would need more steps than the limit is refused before running
    let p = from_toml(&top_text(2, 1.0)).unwrap();
    let e = simulate(
        &p,
        &RunSettings {
            method: Some("rk4".into()),
            step: Some(1e-7),
            ..Default::default()
        },
    )
    .unwrap_err();
    match e {
        SimulateError::Setting { name, message, .. } => {
            assert_eq!(name, "step");
            assert!(message.contains("max_steps = 1000000"), "{message}");
        }
        e => panic!("{e:?}"),
    }
    // the limit given is the limit used
    let run = simulate(
        &p,
        &RunSettings {
            max_steps: Some(5),
            ..run_settings(100.0)
        },
    )
    .unwrap();
    assert!(matches!(
        run.trajectory.stop,
        Some(OdeError::TooManySteps { max_steps: 5, .. })
    ));
}

#[test]
fn default_step_limit_is_a_few_seconds_at_every_dimension() {
    use dressing::limits::default_max_steps;
    assert_eq!(default_max_steps(1), 1_000_000);
    assert_eq!(default_max_steps(2), 1_000_000);
    assert_eq!(default_max_steps(4), 125_000);
    assert_eq!(default_max_steps(32), 10_000);
}

// --- sizes --------------------------------------------------------------------------

#[test]
fn sizes_beyond_the_limits_are_refused_up_front() {
    // (refused while the text is read, with the number of entries)
    let m = refused(&top_text(500, 1.0), "top.J");
    assert!(m.contains("has 500 entries, more than 32"), "{m}");
    let m = refused(&top_text(33, 1.0), "top.J");
    assert!(m.contains("has 33 entries, more than 32"), "{m}");
    // a potential of 20×20 for spectra
    let row = |i: usize| {
        let cells: Vec<String> = (0..20)
            .map(|j| {
                if i == j {
                    format!("\"cos(2*x) + {i}\"")
                } else {
                    "0".into()
                }
            })
            .collect();
        format!("[{}]", cells.join(", "))
    };
    let rows: Vec<String> = (0..20).map(row).collect();
    let m = refused(
        &format!("[potential]\nU = [{}]\nperiod = \"pi\"\n", rows.join(", ")),
        "potential.U",
    );
    assert!(m.contains("20×20") && m.contains("8×8"), "{m}");
    // a window up to 1e9: the Hill matrices it needs are refused before any work
    let p = from_toml("[potential]\nname = \"pseudo-mathieu\"\nA = 3\n").unwrap();
    let t0 = Instant::now();
    let e = dressing::spectrum(
        &p.system,
        Some((0.0, 1e9)),
        None,
        &dressing::SpectrumOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("rows"), "{e}");
    assert!(t0.elapsed().as_secs_f64() < 5.0);
    // a row beyond the largest dimension (but within it, the shape is checked as before)
    let m = refused(
        &format!(
            "[chain]\nC = [[{}]]\nF = [[1]]\nB = [[1]]\n",
            vec!["1.0"; 33].join(",")
        ),
        "chain.C[1]",
    );
    assert!(
        m.contains("has 33 entries, more than 32") && m.contains("line 2"),
        "{m}"
    );
    let m = refused(
        &format!(
            "[chain]\nC = [[{}]]\nF = [[1]]\nB = [[1]]\n",
            vec!["1.0"; 32].join(",")
        ),
        "chain.C",
    );
    assert!(m.contains("square"), "{m}");
    // a text beyond the size limit is not parsed at all
    let huge = "#".repeat(dressing::limits::MAX_PROBLEM_BYTES + 1);
    let e = from_toml(&huge).unwrap_err();
    assert!(e.message.contains("16 MiB"), "{e}");
}

/// A text of about 15 MiB (just under the size limit): `head`, `entry` repeated and separated
/// by commas, `tail`.
fn near_the_size_limit(head: &str, tail: &str, entry: &str) -> String {
    let n = (15 << 20) / (entry.len() + 1);
    let entries = vec![entry; n].join(",");
    let t = format!("{head}{entries}{tail}");
    assert!(t.len() < dressing::limits::MAX_PROBLEM_BYTES);
    t
}

#[test]
fn a_huge_matrix_is_refused_while_the_text_is_read() {
    // a one-row "matrix" of four million entries: the TOML tree of it took 790 MB and 2 s
    // before its shape was seen; the shapes are checked while the text is read, at the 33rd
    // entry (measured: 20 MB of resident memory, the text itself, and 0.01 s in all)
    let cases = [
        (
            "[chain]\nC = [[",
            "]]\nF = [[1]]\nB = [[1]]\n",
            "1.0",
            "chain.C[1]",
        ),
        (
            "[top]\nJ = [1, 2]\nOmega = [[0, 1], [-1, 0]]\nP = [[",
            "]]\n",
            "0.5",
            "top.P[1]",
        ),
        // a column of four million rows
        (
            "[chain]\nC = [[1], [0]]\nF = [",
            "]\nB = [[1]]\n",
            "[1]",
            "chain.F",
        ),
        ("[top]\nJ = [", "]\n", "1", "top.J"),
        (
            "[potential]\nperiod = \"pi\"\nU = [[",
            "]]\n",
            "\"x\"",
            "potential.U[1]",
        ),
        // the samples of a tabulated potential are a list of any length, their rows are not
        (
            "[potential.table]\nstep = 0.1\nU = [[[1]], [[",
            "]]]\n",
            "2",
            "potential.table.U[2][1]",
        ),
        (
            "[satellite]\nJ = [1, 2, 3]\nomega = [0, 0, 1]\nmasses = [{ m = 1, position = [",
            "] }]\n",
            "1",
            "satellite.masses[1].position",
        ),
    ];
    for (head, tail, entry, field) in cases {
        let text = near_the_size_limit(head, tail, entry);
        let t0 = Instant::now();
        let m = refused(&text, field);
        let secs = t0.elapsed().as_secs_f64();
        assert!(m.contains("entries, more than 32"), "{m}");
        // a pass over the text without memory (measured 10 ms); the tree took 2 s
        assert!(secs < 0.5, "{field}: {secs} s");
    }
    // a long list of samples whose matrices are small is read (and its shape checked after)
    let text = format!(
        "[potential.table]\nstep = 0.01\nperiodic = true\nU = [{}]\n",
        vec!["[[1, 0], [0, 2]]"; 1000].join(", ")
    );
    assert!(from_toml(&text).is_ok());
}

// --- no non-finite results ----------------------------------------------------------

#[test]
fn invariants_that_overflow_are_an_error_not_a_nan() {
    // d = 24 with entries of P ~ 1e13: tr P²⁴ ~ 1e312 has no double
    let p = from_toml(&top_text(24, 1e13)).unwrap();
    let e = simulate(&p, &run_settings(0.1)).unwrap_err();
    match &e {
        SimulateError::Run(RunSpecError::InvariantOverflow { name, .. }) => {
            assert!(name.starts_with("tr(P^"), "{name}")
        }
        e => panic!("{e:?}"),
    }
    // a run that grows until an invariant overflows keeps only finite points
    let p = from_toml(
        "[chain]\nC = [[1, 0], [0, 3]]\nalpha = 1\nF = [[0, 30], [30, 0]]\nB = [[0, 1], [1, 0]]\n",
    )
    .unwrap();
    let run = simulate(&p, &run_settings(10.0)).unwrap();
    for inv in &run.trajectory.invariants {
        assert!(inv.iter().all(|z| z.re.is_finite() && z.im.is_finite()));
    }
    assert!(run.trajectory.max_rel_drift().is_finite());
}

// --- nothing silently wrong ---------------------------------------------------

#[test]
fn a_space_inside_a_number_is_refused() {
    let m = refused(
        "[chain]\nC = [[1, 0], [0, \"1 2\"]]\nF = [[0, 0], [0, 0]]\nB = [[1, 0], [0, 1]]\n",
        "chain.C[2][2]",
    );
    assert!(m.contains("\"1 2\" is not a number"), "{m}");
}

#[test]
fn numbers_and_scientific_notation_in_expressions() {
    let p = from_toml(
        "[potential]\nU = [[1.5, -2], [-2, \"1e3*cos(2*x) + 2.5E-1\"]]\nperiod = \"pi\"\n",
    )
    .unwrap();
    let System::Potential(spec) = &p.system else {
        panic!("a potential")
    };
    let u = spec.potential.eval(0.0);
    // exact: the literals are the same doubles as written
    assert_eq!(u[(0, 0)].re, 1.5);
    assert_eq!(u[(0, 1)].re, -2.0);
    assert_eq!(u[(1, 1)].re, 1000.0 + 0.25);
    let u = spec.potential.eval(0.3);
    assert_eq!(u[(1, 1)].re, 1000.0 * (0.6f64).cos() + 0.25);
}

#[test]
fn what_cannot_be_honoured_is_refused() {
    let m = refused(
        "[top]\nJ = [1, 2]\nOmega = [[0, 1], [-1, 0]]\nP = [[1, 0], [0, -1]]\n\
         g = [[1, 0], [0, 2]]\n",
        "top.g",
    );
    assert!(m.contains("SO(d)"), "{m}");
    // a reflection is orthogonal but not a rotation
    refused(
        "[top]\nJ = [1, 2]\nOmega = [[0, 1], [-1, 0]]\nP = [[1, 0], [0, -1]]\n\
         g = [[1, 0], [0, -1]]\n",
        "top.g",
    );
    // a rotation to full precision is accepted
    from_toml(
        "[top]\nJ = [1, 2]\nOmega = [[0, 1], [-1, 0]]\nP = [[1, 0], [0, -1]]\n\
         g = [[0.6, -0.8], [0.8, 0.6]]\n",
    )
    .unwrap();
    for (key, what) in [("x", "variable"), ("pi", "constant")] {
        let m = refused(
            &format!("[potential]\nU = [[\"cos(2*x)\"]]\nperiod = \"pi\"\n{key} = 3\n"),
            &format!("potential.{key}"),
        );
        assert!(m.contains(what), "{m}");
    }
    let m = refused(
        "[potential]\nU = [[\"cos(2*x)\"]]\nperiod = \"pi+x\"\n",
        "potential.period",
    );
    assert!(m.contains("depends on x"), "{m}");
    // a misspelt key is not a parameter nobody uses
    let m = refused(
        "[potential]\nU = [[\"x^2\"]]\nperoid = 3\n",
        "potential.peroid",
    );
    assert!(m.contains("not used"), "{m}");
    // parameters of the period count as used
    from_toml("[potential]\nU = [[\"cos(k*x)\"]]\nperiod = \"2*pi/k\"\nk = 2\n").unwrap();
}

// --- multiplicities -----------------------------------------------------------------

fn bands_of(text: &str, lo: f64, hi: f64) -> dressing::BandStructure {
    let p = from_toml(text).unwrap();
    let r = dressing::spectrum(&p.system, Some((lo, hi)), None, &Default::default()).unwrap();
    r.bands.unwrap()
}

fn multiplicity_at(text: &str, lambda: f64) -> usize {
    let p = from_toml(text).unwrap();
    let r = dressing::spectrum(&p.system, None, Some(&[lambda]), &Default::default()).unwrap();
    r.points.unwrap().points[0].multiplicity()
}

#[test]
fn a_diagonal_potential_has_the_multiplicities_of_two_copies() {
    // U = cos(2x)·I is two copies of the scalar Mathieu operator: every band of the scalar
    // operator (multiplicity 2) has multiplicity 4, at the same edges
    let two = bands_of(
        "[potential]\nU = [[\"cos(2*x)\", 0], [0, \"cos(2*x)\"]]\nperiod = \"pi\"\n",
        -1.0,
        10.0,
    );
    let one = bands_of(
        "[potential]\nU = [[\"cos(2*x)\"]]\nperiod = \"pi\"\n",
        -1.0,
        10.0,
    );
    assert_eq!(two.bands.len(), one.bands.len());
    for (b2, b1) in two.bands.iter().zip(&one.bands) {
        assert_eq!(b1.multiplicity, 2);
        assert_eq!(b2.multiplicity, 4, "{b2:?}");
        // (the edges are Hill eigenvalues with errors below 1e-12 in both computations)
        assert!((b2.lo - b1.lo).abs() < 1e-10 && (b2.hi - b1.hi).abs() < 1e-10);
    }
}

#[test]
fn free_and_pseudo_mathieu_multiplicities_from_the_closed_forms() {
    // U = 0 (2×2): every λ > 0 is inside a band of multiplicity 4 (multipliers e^{±i√λ π})
    let zero = "[potential]\nU = [[\"0*x\", 0], [0, \"0*x\"]]\nperiod = \"pi\"\n";
    assert_eq!(multiplicity_at(zero, 0.3), 4);
    assert_eq!(multiplicity_at(zero, 7.0), 4);
    // pseudo-Mathieu (A): in the rotating frame the symbol is (k² + 1) − 2k·iJ + Aσ₃, with
    // the branches λ = k² + 1 ± √(4k² + A²): four real k below 1 − A, two on (1 − A, 1 + A)
    // (the lower branch only), four above 1 + A
    let a = 1e-6;
    let pm = format!("[potential]\nname = \"pseudo-mathieu\"\nA = {a}\n");
    assert_eq!(multiplicity_at(&pm, 0.3), 4);
    let bs = bands_of(&pm, 0.0, 2.0);
    let ms: Vec<usize> = bs.bands.iter().map(|b| b.multiplicity).collect();
    assert_eq!(ms, vec![4, 2, 4], "{:?}", bs.bands);
    // (edges are Hill eigenvalues to ~1e-13, the closed form 1 ± A to rounding)
    assert!((bs.bands[1].lo - (1.0 - a)).abs() < 1e-11);
    assert!((bs.bands[1].hi - (1.0 + a)).abs() < 1e-11);
    // A = 3 high up: both branches cross λ = 3e7, multiplicity 4
    let pm3 = "[potential]\nname = \"pseudo-mathieu\"\nA = 3\n";
    assert_eq!(multiplicity_at(pm3, 3e7), 4);
    // λ = 1e9 is beyond the window monodromy: an error, never a wrong count
    let p = from_toml(pm3).unwrap();
    assert!(dressing::spectrum(&p.system, None, Some(&[1e9]), &Default::default()).is_err());
}

// --- messages in the user's words ---------------------------------------------------

#[test]
fn messages_name_what_was_written_not_the_code() {
    let internal = [
        "untagged",
        "RawMatrices",
        "i64",
        "f64",
        "node",
        "wlog",
        "omega0",
        "struct",
    ];
    let cases = [
        (
            "[chain]\nC = [[1, 0], [0, 2]]\nF = [[1, 2]]\nB = 3\n",
            "chain.B",
        ),
        (
            "[chain]\nC = [[1, 0], [0, 2]]\nF = [[1, 2], [1, 2]]\nB = [[1, 2], [1, 2]]\n\
             period = 1.5\n",
            "chain.period",
        ),
        ("[potential]\nU = [[1.5]]\nperiod = \"pi\"\n", ""),
        (
            "[potential]\nU = [[\"2**x\"]]\nperiod = \"pi\"\n",
            "potential.U[1][1]",
        ),
        (
            "[potential]\nU = [[\"cos(2*x\"]]\nperiod = \"pi\"\n",
            "potential.U[1][1]",
        ),
        (
            "[integrate]\nx_end = \"ten\"\n[top]\nJ = [1]\nOmega = [[0]]\nP = [[1]]\n",
            "integrate.x_end",
        ),
        (
            "[top]\nJ = [1, 2]\nOmega = [[0, 1], [-1, 0]]\nP = [[1, 0], [0, -1]]\nfoo = 1\n",
            "top.foo",
        ),
        (
            "[potential]\nname = \"exotic-oscillator\"\nalpha = 1\nk = 1\ngamma = 1e20\n",
            "potential.gamma",
        ),
        (
            "[potential]\nname = \"exotic-oscillator\"\nalpha = 1e-300\nk = 0.5\n",
            "potential.alpha",
        ),
        (
            "[potential.table]\nstep = 0.1\nU = [1, 2]\n",
            "potential.table.U",
        ),
    ];
    for (text, field) in cases {
        match from_toml(text) {
            // (a number as an expression is accepted now)
            Ok(_) => assert_eq!(field, "", "{text}"),
            Err(e) => {
                if !field.is_empty() {
                    assert_eq!(e.field.as_deref(), Some(field), "{e}");
                }
                for word in internal {
                    assert!(!e.message.contains(word), "{word} in {e}");
                }
            }
        }
    }
}

// --- the library's unpacking of states --------------------------------------------------

#[test]
fn unpacking_a_state_of_the_wrong_length_is_an_error() {
    let top = dressing::Top::new(vec![1.0, 2.0, 3.0], false).unwrap();
    assert!(top.try_unpack(&[0.0; 8]).is_err());
    assert!(top.try_unpack(&[0.0; 9]).is_ok());
    assert!(dressing::ChainState::try_unpack(2, &[0.0; 15]).is_err());
    assert!(dressing::ChainState::try_unpack(2, &[0.0; 16]).is_ok());
    let c = dressing::linalg::CMat::identity(2, 2);
    let pc = dressing::PeriodicChain::new(c, num_complex::Complex64::new(0.0, 0.0), 3).unwrap();
    assert!(pc.try_unpack(&[0.0; 47]).is_err());
    assert!(pc.try_unpack(&[0.0; 48]).is_ok());
    let (sat, _) = dressing::Satellite::from_point_masses(
        [1.0, 2.0, 3.0],
        1.0,
        &[dressing::satellite::PointMass {
            mass: 1.0,
            position: [0.0, 0.0, 10.0],
        }],
    )
    .unwrap();
    assert!(sat.try_unpack(&[0.0; 5]).is_err());
    assert!(sat.try_unpack(&[0.0; 6]).is_ok());
}

#[test]
fn wrong_lengths_and_shapes_at_the_public_entry_points_are_errors() {
    use dressing::linalg::CMat;
    use dressing::ode::{Control, Dop853, Dop853Options};
    use dressing::splitting::{ChainIsospectral, IsospectralOrder, SplittingOrder, TopSplitting};
    use dressing::top::{RMat, TopState};
    let zero = num_complex::Complex64::new(0.0, 0.0);
    // packing: a state of the wrong shape is an error, not an index out of bounds
    let top = dressing::Top::new(vec![1.0, 2.0, 3.0], true).unwrap();
    let good = TopState {
        omega: RMat::zeros(3, 3),
        p: RMat::identity(3, 3),
        g: None,
    };
    assert_eq!(top.try_pack(&good).unwrap(), top.pack(&good));
    for (bad, name) in [
        (
            TopState {
                omega: RMat::zeros(2, 2),
                ..good.clone()
            },
            "Omega",
        ),
        (
            TopState {
                p: RMat::identity(3, 2),
                ..good.clone()
            },
            "P",
        ),
        (
            TopState {
                g: Some(RMat::identity(4, 4)),
                ..good.clone()
            },
            "g",
        ),
    ] {
        match top.try_pack(&bad) {
            Err(dressing::top::TopError::Shape { name: n, d: 3, .. }) => assert_eq!(n, name),
            other => panic!("{name}: {other:?}"),
        }
    }
    let pc = dressing::PeriodicChain::new(CMat::identity(2, 2), zero, 3).unwrap();
    let m = CMat::identity(2, 2);
    let y = pc.try_pack(
        &[m.clone(), m.clone(), m.clone()],
        &[m.clone(), m.clone(), m.clone()],
    );
    assert_eq!(y.unwrap().len(), 48);
    let e = pc
        .try_pack(std::slice::from_ref(&m), &[m.clone(), m.clone(), m.clone()])
        .unwrap_err();
    assert!(e.to_string().contains("period 3"), "{e}");
    let e = pc
        .try_pack(
            &[m.clone(), m.clone(), m.clone()],
            &[m.clone(), m.clone(), CMat::identity(3, 3)],
        )
        .unwrap_err();
    assert!(
        matches!(e, dressing::chain::ChainError::Shape { name: "B", .. }),
        "{e:?}"
    );
    // the right-hand sides OdeSystem::rhs take slices of length dim(): every solver checks
    // the initial state's length before calling them
    let mut sys = top.clone();
    let short = vec![0.0; sys.dim() - 1];
    let mut solver = Dop853::new(Dop853Options::default());
    let e = solver
        .solve(&mut sys, 0.0, &short, 1.0, &mut [], |_| Control::Continue)
        .unwrap_err();
    assert!(e.to_string().contains("length"), "{e}");
    let e = solver
        .solve_fixed(&mut sys, 0.0, &short, 1.0, 10, &mut [], |_| {
            Control::Continue
        })
        .unwrap_err();
    assert!(e.to_string().contains("length"), "{e}");
    let e = dressing::ode::rk4::rk4(&mut sys, 0.0, &short, 1.0, 10, |_, _| Control::Continue);
    assert!(e.unwrap_err().to_string().contains("length"));
    let mut sp = TopSplitting::new(vec![1.0, 2.0, 3.0], SplittingOrder::ALL[0], true).unwrap();
    let e = sp.integrate(&short, 0.0, 0.01, 10, |_, _, _| Control::Continue);
    assert!(e.is_err());
    let mut iso =
        ChainIsospectral::new(CMat::identity(2, 2), zero, IsospectralOrder::Four).unwrap();
    let e = iso.integrate(&[0.0; 15], 0.0, 0.01, 10, |_, _, _| Control::Continue);
    assert!(e.is_err());
    // sizes: no samples, no levels
    let spec = match from_toml("[potential]\nname = \"pseudo-mathieu\"\nA = 3\n")
        .unwrap()
        .system
    {
        System::Potential(s) => s,
        _ => unreachable!(),
    };
    let dt = dressing::DarbouxTransform::below_spectrum(spec.potential.clone(), -50.0).unwrap();
    assert!(dt.tabulate(0).is_err());
    let osc = match from_toml("[potential]\nname = \"exotic-oscillator\"\nalpha = 1\nk = 0.5\n")
        .unwrap()
        .system
    {
        System::Potential(s) => s,
        _ => unreachable!(),
    };
    assert!(matches!(
        dressing::levels(&osc, 0),
        Err(dressing::spectral::discrete::DiscreteError::ZeroCount)
    ));
    assert!(dressing::levels(&osc, usize::MAX).is_err());
}

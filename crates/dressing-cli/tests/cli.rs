//! End-to-end tests of `dressing simulate`: every shipped example runs, and every user
//! mistake ends with one paragraph naming file and field, and exit status 2.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_dressing")
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn run(args: &[&str]) -> Output {
    Command::new(bin())
        .args(args)
        .output()
        .expect("run dressing")
}

/// Run and require exit status 0 (showing stderr otherwise).
fn run_ok(args: &[&str]) -> Output {
    let o = run(args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// Run, require exit status 0 and parse stdout as one JSON object.
fn run_json(args: &[&str]) -> serde_json::Value {
    serde_json::from_slice(&run_ok(args).stdout).expect("one JSON object")
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Run `simulate` on a problem text and return (status, stderr).
fn simulate_text(text: &str, extra: &[&str]) -> (i32, String, String) {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "problem.toml", text);
    let mut args = vec!["simulate", p.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = run(&args);
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The error contract: exit status 2, one paragraph on stderr, no panic, no NaN.
fn assert_user_error(status: i32, stderr: &str, needles: &[&str]) {
    assert_eq!(status, 2, "exit status, stderr: {stderr}");
    assert!(stderr.starts_with("error: "), "stderr: {stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "one paragraph: {stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    for n in needles {
        assert!(stderr.contains(n), "expected {n:?} in: {stderr}");
    }
}

const CHAIN_OK: &str = r#"
[chain]
C = [[1, 1], [0, 1]]
alpha = 0
F = [["0.1+0.2i", 0.3], [-0.2, "-0.1i"]]
B = [[0.5, "0.2-0.1i"], [0.1, -0.5]]
[integrate]
x_end = 0.5
"#;

#[test]
fn every_example_runs_and_keeps_its_invariants() {
    let dir = root().join("examples");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().and_then(|s| s.to_str()) != Some("toml") {
            continue;
        }
        // [potential] examples describe operators, not dynamics (see the spectrum tests)
        if std::fs::read_to_string(&p).unwrap().contains("[potential]") {
            continue;
        }
        n += 1;
        let tmp = tempfile::tempdir().unwrap();
        let csv = tmp.path().join("out.csv");
        let o = run(&[
            "simulate",
            p.to_str().unwrap(),
            "--json",
            "--out",
            csv.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{}: {stderr}", p.display());
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
        let names = v["invariants"]["names"].as_array().unwrap();
        assert!(!names.is_empty(), "{}", p.display());
        assert_eq!(
            names.len(),
            v["invariants"]["initial"].as_array().unwrap().len()
        );
        assert_eq!(
            names.len(),
            v["invariants"]["final"].as_array().unwrap().len()
        );
        // DOP853 at rtol 1e-12 over these short runs: the drift is a few hundred times the
        // tolerance at most (global error grows with the number of steps). Past poles the
        // terms of det B grow ~1e6 times its value, so there the drift is measured against
        // the size of the terms
        let drift = if std::fs::read_to_string(&p)
            .unwrap()
            .contains("past_poles = true")
        {
            v["invariants"]["max_drift_vs_terms"]
                .as_array()
                .unwrap()
                .iter()
                .map(|d| d.as_f64().unwrap())
                .fold(0.0, f64::max)
        } else {
            v["max_rel_drift"].as_f64().unwrap()
        };
        assert!(drift < 1e-8, "{}: drift {drift}", p.display());
        let text = std::fs::read_to_string(&csv).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header[0], "x");
        let rows: Vec<&str> = lines.collect();
        // one row per output point, and one per pole crossed (its x, the rest empty)
        let poles = v["poles"].as_array().map_or(0, |p| p.len());
        assert_eq!(
            rows.len() as u64,
            v["output_points"].as_u64().unwrap() + poles as u64
        );
        for r in &rows {
            assert_eq!(r.split(',').count(), header.len());
            assert!(!r.to_lowercase().contains("nan"));
        }
    }
    assert!(n >= 6, "examples found: {n}");
}

/// `--past-poles` on the blow-up problem of `tests/data/pole.py` (mpmath reference pole):
/// the pole located from the growth before it to 1e-5 (measured 1.3e-6; the two-point fit
/// neglects the regular part of the solution), order 2, the run completed to x_end with
/// the invariants kept to 1e-11 of the size of their terms, and before the detour the same
/// output rows as a plain run (the same DOP853 steps).
#[test]
fn simulate_past_poles_crosses_the_reference_pole() {
    let data = root().join("crates/dressing-cli/tests/data");
    let problem = data.join("pole.toml");
    let pole: f64 = std::fs::read_to_string(data.join("pole_x.txt"))
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let csv = tmp.path().join("past.csv");
    let plain_csv = tmp.path().join("plain.csv");
    let o = run_ok(&[
        "simulate",
        problem.to_str().unwrap(),
        "--past-poles",
        "--json",
        "--out",
        csv.to_str().unwrap(),
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["status"], "completed");
    assert_eq!(v["x_reached"].as_f64().unwrap(), 4.0);
    let poles = v["poles"].as_array().unwrap();
    assert_eq!(poles.len(), 1);
    let x = poles[0]["x"].as_f64().unwrap();
    assert!((x - pole).abs() < 1e-5, "pole {x} vs reference {pole}");
    assert!((poles[0]["order"].as_f64().unwrap() - 2.0).abs() < 0.05);
    for d in v["invariants"]["max_drift_vs_terms"].as_array().unwrap() {
        assert!(d.as_f64().unwrap() < 1e-11, "{d}");
    }
    // the plain run stops at the pole (exit 2) and keeps its rows
    let o = run(&[
        "simulate",
        problem.to_str().unwrap(),
        "--out",
        plain_csv.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let rows = |p: &Path| -> Vec<Vec<f64>> {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .skip(1)
            // (a pole crossed is a row of its own: its x, the other fields empty)
            .filter(|l| !l.ends_with(",,"))
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect()
    };
    let (a, b) = (rows(&csv), rows(&plain_csv));
    let radius = poles[0]["radius"].as_f64().unwrap();
    let center = poles[0]["detour_center"].as_f64().unwrap();
    let before: Vec<_> = a.iter().filter(|r| r[0] < center - radius).collect();
    assert!(before.len() > 50);
    for (ra, rb) in before.iter().zip(&b) {
        assert_eq!(ra[0], rb[0]);
        for (u, w) in ra.iter().zip(rb) {
            assert!(
                (u - w).abs() <= 1e-12 * (1.0 + w.abs()),
                "x = {}: {u} vs {w}",
                ra[0]
            );
        }
    }
    // no output row inside the detour
    assert!(a.iter().all(|r| (r[0] - center).abs() >= radius));
}

#[test]
fn past_poles_needs_a_chain_and_dop853() {
    let (st, _, err) = simulate_text(CHAIN_OK, &["--past-poles", "--method", "rk4"]);
    assert_user_error(st, &err, &["--past-poles", "dop853"]);
    let top = std::fs::read_to_string(root().join("examples/top-3d.toml")).unwrap();
    let (st, _, err) = simulate_text(&top, &["--past-poles"]);
    assert_user_error(st, &err, &["--past-poles", "[chain]"]);
    let (st, _, err) = simulate_text(&format!("{top}past_poles = true\n"), &[]);
    assert_user_error(st, &err, &["integrate.past_poles", "[chain]"]);
}

#[test]
fn json_final_state_is_the_last_csv_row() {
    // The summary's final state carries every digit: it must equal, bit for bit, the last
    // row of the CSV (shortest round-trip numbers), with the same column names.
    let tmp = tempfile::tempdir().unwrap();
    let csv = tmp.path().join("top.csv");
    let problem = root().join("examples/top-3d.toml");
    let v = run_json(&[
        "simulate",
        problem.to_str().unwrap(),
        "--json",
        "--x-end",
        "3",
        "--out",
        csv.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let last: Vec<f64> = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    let fs = &v["final_state"];
    assert_eq!(fs["x"].as_f64().unwrap(), 3.0);
    assert_eq!(last[0], 3.0);
    let names: Vec<&str> = fs["names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    assert_eq!(names.len(), 9, "3 entries of Omega and 6 of P");
    assert_eq!(names, header[1..10]);
    let values: Vec<f64> = fs["values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(values, last[1..10]);
}

#[test]
fn text_summary_lists_invariants() {
    let (st, out, err) = simulate_text(CHAIN_OK, &[]);
    assert_eq!(st, 0, "{err}");
    assert!(out.contains("c[mu^1 lambda^1]"), "{out}");
    assert!(out.contains("largest relative drift"), "{out}");
}

#[test]
fn malformed_toml() {
    let (st, _, err) = simulate_text("[chain\nC = [[1]]", &[]);
    assert_user_error(st, &err, &["problem.toml", "not valid", "line 1"]);
}

#[test]
fn unknown_key() {
    let text = CHAIN_OK.replace("alpha = 0", "alpha = 0\ngamma = 3");
    let (st, _, err) = simulate_text(&text, &[]);
    assert_user_error(
        st,
        &err,
        &[
            "problem.toml",
            "field `chain.gamma`: unknown key gamma",
            "line",
        ],
    );
}

#[test]
fn non_square_matrix() {
    let text = CHAIN_OK.replace("C = [[1, 1], [0, 1]]", "C = [[1, 1], [0]]");
    let (st, _, err) = simulate_text(&text, &[]);
    assert_user_error(st, &err, &["`chain.C`", "square", "row 2 has 1"]);
}

#[test]
fn mismatched_matrix_sizes() {
    let text = CHAIN_OK.replace(
        r#"B = [[0.5, "0.2-0.1i"], [0.1, -0.5]]"#,
        "B = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]",
    );
    let (st, _, err) = simulate_text(&text, &[]);
    assert_user_error(st, &err, &["`chain.B`", "3×3", "2×2"]);
}

#[test]
fn non_finite_entry() {
    let text = CHAIN_OK.replace("[-0.2, \"-0.1i\"]", "[nan, \"-0.1i\"]");
    let (st, _, err) = simulate_text(&text, &[]);
    assert_user_error(st, &err, &["`chain.F[2][1]`", "not a finite number"]);
    let text = CHAIN_OK.replace("[-0.2, \"-0.1i\"]", "[\"inf\", 0]");
    let (st, _, err) = simulate_text(&text, &[]);
    assert_user_error(st, &err, &["`chain.F[2][1]`", "not a finite number"]);
}

#[test]
fn bad_complex_string() {
    let text = CHAIN_OK.replace("\"0.1+0.2i\"", "\"0.1+0.2k\"");
    let (st, _, err) = simulate_text(&text, &[]);
    assert_user_error(
        st,
        &err,
        &["`chain.F[1][1]`", "\"0.1+0.2k\" is not a number"],
    );
}

#[test]
fn c_violating_nondeg() {
    let text = CHAIN_OK.replace("C = [[1, 1], [0, 1]]", "C = [[1, 0], [0, -1]]");
    let (st, _, err) = simulate_text(&text, &[]);
    assert_user_error(st, &err, &["`chain.C`", "(nondeg)", "c_1", "c_2"]);
}

#[test]
fn even_period_refused() {
    let text = r#"
[chain]
period = 2
C = [[1.0]]
F = [[[0.1]], [[0.2]]]
B = [[[0.0]], [[0.1]]]
"#;
    let (st, _, err) = simulate_text(text, &[]);
    assert_user_error(st, &err, &["`chain.period`", "even"]);
}

const TOP_OK: &str = r#"
[top]
J = [1.0, 2.0, 3.0]
Omega = [[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [-1.0, -1.0, 0.0]]
P = [[8.0, 1.0, 2.0], [1.0, 0.0, 1.0], [2.0, 1.0, -8.0]]
[integrate]
x_end = 0.5
"#;

#[test]
fn top_omega_not_skew() {
    let text = TOP_OK.replace("[-1.0, -1.0, 0.0]]", "[-1.0, 1.0, 0.0]]");
    let (st, _, err) = simulate_text(&text, &[]);
    assert_user_error(
        st,
        &err,
        &[
            "`top.Omega`",
            "skew-symmetric",
            "Omega[2][3] = 1",
            "Omega[3][2] = 1",
        ],
    );
}

#[test]
fn top_p_not_symmetric() {
    let text = TOP_OK.replace("[2.0, 1.0, -8.0]]", "[2.5, 1.0, -8.0]]");
    let (st, _, err) = simulate_text(&text, &[]);
    assert_user_error(
        st,
        &err,
        &["`top.P`", "symmetric", "P[1][3] = 2", "P[3][1] = 2.5"],
    );
}

#[test]
fn rk4_step_underflow() {
    let (st, _, err) = simulate_text(TOP_OK, &["--method", "rk4", "--step", "1e-300"]);
    assert_user_error(st, &err, &["step h = 1e-300 underflows"]);
}

#[test]
fn unknown_method() {
    let (st, _, err) = simulate_text(TOP_OK, &["--method", "euler"]);
    assert_user_error(st, &err, &["unknown method \"euler\""]);
}

#[test]
fn missing_file() {
    let o = run(&["simulate", "/nonexistent/problem.toml"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_user_error(
        o.status.code().unwrap(),
        &err,
        &["/nonexistent/problem.toml", "cannot read"],
    );
}

/// A 2×2 α ≠ 0 chain whose solution has a double pole on the real line (Painlevé IV type, at
/// the x given by the mpmath script `tests/data/pole.py`);
/// the run stops there, says where, and writes the rows computed before.
#[test]
fn blow_up_stops_and_keeps_the_trajectory() {
    let text = BLOWUP;
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "pole.toml", text);
    let csv = dir.path().join("pole.csv");
    let o = run(&[
        "simulate",
        p.to_str().unwrap(),
        "--out",
        csv.to_str().unwrap(),
        "--json",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_user_error(
        o.status.code().unwrap(),
        &err,
        &["pole.toml", "stopped early", "x = ", "written to"],
    );
    let v: serde_json::Value =
        serde_json::from_slice(&o.stdout).expect("summary JSON still printed");
    assert_eq!(v["status"], "stopped");
    let x_reached = v["x_reached"].as_f64().unwrap();
    // the run stops where the max-norm passes 1e14; for this double pole (|y| ~ 7/(x_p − x)²) that
    // is ~3e-7 before x_p, and the mpmath reference is good to ~1e-8
    assert!(
        (x_reached - BLOWUP_POLE).abs() < 1e-5,
        "x_reached {x_reached} vs pole {BLOWUP_POLE}"
    );
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count() - 1;
    assert!(rows > 10, "rows kept: {rows}");
}

/// See `blow_up_stops_and_keeps_the_trajectory`.
const BLOWUP: &str = include_str!("data/pole.toml");
const BLOWUP_POLE: f64 = include!("data/pole_x.txt");

#[test]
fn non_positive_tolerance() {
    let (st, _, err) = simulate_text(TOP_OK, &["--rtol", "0"]);
    assert_user_error(st, &err, &["option `--rtol`", "rtol = 0e0", "rtol ≥ 10 ε"]);
    let text = TOP_OK.replace("x_end = 0.5", "x_end = 0.5\nrtol = -1e-3");
    let (st, _, err) = simulate_text(&text, &[]);
    assert_user_error(st, &err, &["field `integrate.rtol`", "rtol ≥ 10 ε"]);
    // below rounding: refused before the run, with the number printed as a number
    let (st, out, err) = simulate_text(TOP_OK, &["--rtol", "1e-20"]);
    assert_user_error(st, &err, &["option `--rtol`", "rtol = 1e-20"]);
    assert!(out.is_empty(), "{out}");
}

#[test]
fn empty_interval() {
    let (st, _, err) = simulate_text(TOP_OK, &["--x-end", "0"]);
    assert_user_error(st, &err, &["option `--x-end`", "interval is empty"]);
}

#[test]
fn unwritable_output_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "top.toml", TOP_OK);
    let out = dir.path().join("no/such/folder/out.csv");
    let o = run(&[
        "simulate",
        p.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_user_error(
        o.status.code().unwrap(),
        &err,
        &["out.csv", "cannot write the output file"],
    );
    // an existing output is replaced whole (atomic rename), never left half-written
    let out = dir.path().join("out.csv");
    std::fs::write(&out, "old").unwrap();
    let o = run(&[
        "simulate",
        p.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(std::fs::read_to_string(&out)
        .unwrap()
        .starts_with("x,Omega_1_2"));
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn two_systems_in_one_file() {
    let text = format!(
        "{CHAIN_OK}\n{}",
        TOP_OK.replace("[integrate]\nx_end = 0.5\n", "")
    );
    let (st, _, err) = simulate_text(&text, &[]);
    assert_user_error(st, &err, &["exactly one of the tables", "has 2"]);
}

#[test]
fn rk4_runs_and_matches_dop853() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "top.toml", TOP_OK);
    let get = |extra: &[&str]| {
        let mut a = vec!["simulate", p.to_str().unwrap(), "--json"];
        a.extend_from_slice(extra);
        let o = run(&a);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let a = get(&["--method", "rk4", "--step", "1e-3"]);
    let b = get(&[]);
    let fa = a["invariants"]["final"].as_array().unwrap();
    let fb = b["invariants"]["final"].as_array().unwrap();
    assert_eq!(fa.len(), fb.len());
    // RK4 at h = 1e-3 over x ∈ [0, 0.5] with |state| ≈ 10: global error ~ (10h)⁴ · 10 ≈ 1e-7
    for (x, y) in fa.iter().zip(fb) {
        let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
        assert!((x - y).abs() < 1e-6 * (1.0 + y.abs()), "{x} vs {y}");
    }
    assert_eq!(a["steps"], 500);
}

// ---- spectrum and eigen ----

fn spectrum_json(path: &Path, extra: &[&str]) -> serde_json::Value {
    let mut a = vec!["spectrum", path.to_str().unwrap(), "--json"];
    a.extend_from_slice(extra);
    let o = run_ok(&a);
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn spectrum_of_the_pseudo_mathieu_example() {
    let v = spectrum_json(
        &root().join("examples/potential-pseudo-mathieu.toml"),
        &["--lambda", "-3:20"],
    );
    // A = 3 > 2: spectrum [1 − A, ∞) = [−2, ∞), multiplicity 2 up to 1 + A = 4, then 4
    let bands = v["bands"].as_array().unwrap();
    assert_eq!(bands.len(), 2);
    assert!((bands[0]["lo"].as_f64().unwrap() + 2.0).abs() < 1e-10);
    assert!((bands[0]["hi"].as_f64().unwrap() - 4.0).abs() < 1e-10);
    assert_eq!(bands[0]["multiplicity"], 2);
    assert_eq!(bands[1]["multiplicity"], 4);
    assert_eq!(bands[1]["hi"], 20.0);
    let edges = v["edges"].as_array().unwrap();
    assert!(edges.iter().all(|e| e["kind"] == "antiperiodic"));
    for e in edges {
        // Hill eigenvalues: the error bound printed is the eigenvalue error
        assert!(e["error"].as_f64().unwrap() < 1e-11, "{e}");
    }
    assert!(v["method"].as_str().unwrap().starts_with("band functions"));
    // what the answer rests on is in the output
    let c = &v["certificate"];
    assert_eq!(c["structure"], "coupled");
    assert!(c["uncertain"].as_array().unwrap().is_empty());
    assert!(c["monodromy_confirmed"].as_u64().unwrap() >= 2, "{c}");
    assert!(v["resolution"].as_f64().unwrap() <= 1e-10 * 20.0);
    assert!(v["guarantee"].as_str().unwrap().contains("closed within r"));
    // the closed gaps of (A) (all gaps are closed) carry their width, below the resolution
    let gaps = v["closed_gaps"].as_array().unwrap();
    assert!(!gaps.is_empty());
    for g in gaps {
        assert!(g["width"].as_f64().unwrap() <= v["resolution"].as_f64().unwrap());
    }
}

/// Floquet data at points where multipliers coincide inside a band ((A), A = 3, at 4.75 where
/// two pairs meet on the unit circle, and at 1e6 where the pairs nearly coincide): 4; deep in
/// the gap of diag(0, 3, 9): 0.
#[test]
fn spectrum_at_points_counts_coinciding_multipliers_and_deep_gaps() {
    let v = spectrum_json(
        &root().join("examples/potential-pseudo-mathieu.toml"),
        &["--at", "4.7,4.75,4.8,1e6"],
    );
    for p in v["points"].as_array().unwrap() {
        assert_eq!(p["multiplicity"], 4, "{p}");
        assert_eq!(p["at_edge_within_error"], false, "{p}");
    }
    let diag = "[potential]\nU = [[\"0\", 0, 0], [0, 3, 0], [0, 0, 9]]\nperiod = \"pi\"\n";
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "diag.toml", diag);
    let v = spectrum_json(&p, &["--at", "-12,-0.5,1"]);
    let m: Vec<u64> = v["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["multiplicity"].as_u64().unwrap())
        .collect();
    assert_eq!(m, vec![0, 0, 2]);
    // at a band edge the point says so ((A), A = 3: antiperiodic edges −2 and 4)
    let v = spectrum_json(
        &root().join("examples/potential-pseudo-mathieu.toml"),
        &["--at", "-2,4"],
    );
    for p in v["points"].as_array().unwrap() {
        assert_eq!(p["at_edge_within_error"], true, "{p}");
    }
    let (st, out, _) = simulate_text_cmd(
        "spectrum",
        &std::fs::read_to_string(root().join("examples/potential-pseudo-mathieu.toml")).unwrap(),
        &["--at", "-2"],
    );
    assert_eq!(st, 0);
    assert!(out.contains("within error"), "{out}");
}

/// A period that does not fit the potential (cos x with period π) is refused with one
/// paragraph naming the field, the entry and the mismatch.
#[test]
fn spectrum_refuses_a_period_that_does_not_fit() {
    let text = "[potential]\nU = [[\"cos(x)\"]]\nperiod = \"pi\"\n";
    for extra in [&["--lambda", "0:3"][..], &["--at", "1"][..]] {
        let (st, _, err) = simulate_text_cmd("spectrum", text, extra);
        assert_user_error(st, &err, &["potential.period", "U[1][1]", "not periodic"]);
    }
    // the right period is accepted
    let good = "[potential]\nU = [[\"cos(x)\"]]\nperiod = \"2*pi\"\n";
    let (st, _, err) = simulate_text_cmd("spectrum", good, &["--lambda", "0:3"]);
    assert_eq!(st, 0, "{err}");
}

/// The narrow gaps of Mathieu's operator (q = 1) that a sampled scan missed: the 4th gap
/// [b₄, a₄] = [16.03297008, 16.03383234] (DLMF 28) in any window containing it.
#[test]
fn spectrum_finds_the_narrow_mathieu_gaps() {
    let text = "[potential]\nU = [[\"2*cos(2*x)\"]]\nperiod = \"pi\"\n";
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "mathieu.toml", text);
    for w in ["-2:30", "15:30", "15.9:16.1"] {
        let v = spectrum_json(&p, &["--lambda", w]);
        let e: Vec<f64> = v["edges"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["lambda"].as_f64().unwrap())
            .collect();
        for want in [16.032_970_081_405_53, 16.033_832_340_359_82] {
            assert!(e.iter().any(|l| (l - want).abs() < 1e-10), "{w}: {e:?}");
        }
        assert_eq!(v["certificate"]["structure"], "scalar");
    }
}

/// Points can be read from a file (a list of 10⁴ does not fit on a command line).
#[test]
fn spectrum_reads_points_from_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let f = write(dir.path(), "points.txt", "0\n9, 10\n  4.75\n");
    let pm = root().join("examples/potential-pseudo-mathieu.toml");
    let a = spectrum_json(&pm, &["--at-file", f.to_str().unwrap()]);
    let b = spectrum_json(&pm, &["--at", "0,9,10,4.75"]);
    assert_eq!(a["points"], b["points"]);
    let bad = write(dir.path(), "bad.txt", "1, two\n");
    let o = run(&[
        "spectrum",
        pm.to_str().unwrap(),
        "--at-file",
        bad.to_str().unwrap(),
    ]);
    assert_user_error(
        o.status.code().unwrap_or(-1),
        &String::from_utf8_lossy(&o.stderr),
        &["--at-file", "two"],
    );
}

#[test]
fn spectrum_of_a_user_written_potential_matches_the_named_one() {
    let text = r#"
[potential]
U = [["a*cos(2*x)", "a*sin(2*x)"], ["a*sin(2*x)", "-a*cos(2*x)"]]
period = "pi"
a = 3
"#;
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "u.toml", text);
    let a = spectrum_json(&p, &["--lambda", "-3:20"]);
    let b = spectrum_json(
        &root().join("examples/potential-pseudo-mathieu.toml"),
        &["--lambda", "-3:20"],
    );
    let ea = a["edges"].as_array().unwrap();
    let eb = b["edges"].as_array().unwrap();
    assert_eq!(ea.len(), eb.len());
    for (x, y) in ea.iter().zip(eb) {
        assert!((x["lambda"].as_f64().unwrap() - y["lambda"].as_f64().unwrap()).abs() < 1e-10);
    }
}

#[test]
fn spectrum_at_points_reports_multipliers() {
    // λ = 0 and 10 are closed gaps of A = 3 (n = 2: 5 ∓ √(16 + 9)), inside bands of
    // multiplicity 2 and 4: a point there has the band's multiplicity, whichever side of ±1
    // rounding puts the touching Lyapunov value
    let v = spectrum_json(
        &root().join("examples/potential-pseudo-mathieu.toml"),
        &["--at", "0,9,10"],
    );
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 3);
    assert_eq!(pts[0]["multiplicity"], 2);
    assert_eq!(pts[1]["multiplicity"], 4);
    assert_eq!(pts[2]["multiplicity"], 4);
    assert_eq!(v["points_monodromy"]["monodromy"], "window");
    assert_eq!(v["points_certified"], true);
    for p in pts {
        assert_eq!(p["multipliers"].as_array().unwrap().len(), 4);
    }
}

/// A complex potential with only positive Fourier modes, U = e^{ix} + ½e^{3ix} (U + i U_imag):
/// its Floquet solutions are e^{±i√λ x} times power series in e^{ix}, so the multipliers are
/// those of the free operator, e^{±2πi√λ} (Gasymov's theorem). Magnus 6 converged to 1e-13:
/// 1e-10 is ample.
#[test]
fn complex_potential_has_the_free_multipliers() {
    let text = r#"
[potential]
U = [["cos(x) + 0.5*cos(3*x)"]]
U_imag = [["sin(x) + 0.5*sin(3*x)"]]
period = "2*pi"
"#;
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "u.toml", text);
    let v = spectrum_json(&p, &["--at", "0.3,2,-0.5"]);
    assert!(v["potential"].as_str().unwrap().contains("complex"));
    for pt in v["points"].as_array().unwrap() {
        let l = pt["lambda"].as_f64().unwrap();
        let root = num_complex::Complex64::new(l, 0.0).sqrt();
        let exact = [
            (root * num_complex::Complex64::new(0.0, 2.0 * std::f64::consts::PI)).exp(),
            (root * num_complex::Complex64::new(0.0, -2.0 * std::f64::consts::PI)).exp(),
        ];
        for t in pt["multipliers"].as_array().unwrap() {
            let t = num_complex::Complex64::new(t[0].as_f64().unwrap(), t[1].as_f64().unwrap());
            let err = exact
                .iter()
                .map(|e| (t - e).norm() / e.norm().max(1.0))
                .fold(f64::INFINITY, f64::min);
            assert!(err < 1e-10, "λ = {l}: {t} vs {exact:?}");
        }
        assert_eq!(pt["multiplicity"], if l > 0.0 { 2 } else { 0 });
    }
    // a complex potential is not self-adjoint: the count is not certified, and says so
    assert_eq!(v["points_certified"], false);
    let (st, out, _) = simulate_text_cmd("spectrum", text, &["--at", "1"]);
    assert_eq!(st, 0);
    assert!(out.contains("not certified"), "{out}");
    // a band structure needs a self-adjoint potential
    let (st, _, err) = simulate_text_cmd("spectrum", text, &["--lambda", "0:3"]);
    assert_user_error(st, &err, &["self-adjoint"]);
    // discrete levels need a self-adjoint potential (and the message has no "x = NaN")
    let osc = "[potential]\nU = [[\"x^2\"]]\nU_imag = [[\"0.5*x\"]]\n";
    let (st, _, err) = simulate_text_cmd("eigen", osc, &["--count", "3"]);
    assert_user_error(st, &err, &["real symmetric", "self-adjoint"]);
    assert!(!err.contains("NaN"), "{err}");
    // U_imag must match U
    let bad =
        "[potential]\nU = [[\"cos(x)\"]]\nU_imag = [[\"1\", \"2\"], [\"3\", \"4\"]]\nperiod = 1\n";
    let (st, _, err) = simulate_text_cmd("spectrum", bad, &["--at", "1"]);
    assert_user_error(st, &err, &["potential.U_imag", "2 rows but U has 1"]);
    let bad = "[potential]\nU = [[\"cos(x)\"]]\nU_imag = [[\"1/(x-x)\"]]\nperiod = 1\n";
    let (st, _, err) = simulate_text_cmd("spectrum", bad, &["--at", "1"]);
    assert_user_error(st, &err, &["potential.U_imag[1][1]", "not finite"]);
}

#[test]
fn spectrum_check_of_the_2d_top_agrees() {
    let v = spectrum_json(
        &root().join("examples/top-2d.toml"),
        &["--lambda", "-30:30", "--check"],
    );
    assert_eq!(v["check"]["edges_agree"], true);
    // the Floquet route works from a dense output at rtol 1e-13: edges agree to ~1e-11
    assert!(v["check"]["max_edge_difference"].as_f64().unwrap() < 1e-9);
}

#[test]
fn spectrum_of_the_3d_top_uses_the_algebraic_route() {
    let v = spectrum_json(
        &root().join("examples/top-3d.toml"),
        &["--lambda", "-30:60"],
    );
    assert!(v["method"].as_str().unwrap().starts_with("algebraic"));
    let bands = v["bands"].as_array().unwrap();
    // Theorem 4: above the largest eigenvalue of P the multiplicity is 2d = 6
    assert_eq!(bands.last().unwrap()["multiplicity"], 6);
}

#[test]
fn eigen_of_the_oscillator_example() {
    let v = run_json(&[
        "eigen",
        root()
            .join("examples/potential-oscillator.toml")
            .to_str()
            .unwrap(),
        "--count",
        "8",
        "--json",
    ]);
    let levels = v["levels"].as_array().unwrap();
    for (n, l) in levels.iter().enumerate() {
        // (disc): 2nα with α = 1, each level double
        assert!((l["lambda"].as_f64().unwrap() - 2.0 * n as f64).abs() < 1e-10);
        assert_eq!(l["multiplicity"], 2);
    }
}

#[test]
fn spectrum_and_eigen_on_every_example_succeed_or_refuse_cleanly() {
    for e in std::fs::read_dir(root().join("examples")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().and_then(|s| s.to_str()) != Some("toml") {
            continue;
        }
        for args in [
            vec![
                "spectrum",
                p.to_str().unwrap(),
                "--lambda",
                "-5:20",
                "--json",
            ],
            vec!["eigen", p.to_str().unwrap(), "--count", "4", "--json"],
        ] {
            let o = run(&args);
            let code = o.status.code().unwrap();
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(code == 0 || code == 2, "{args:?}: {code} {err}");
            assert!(!err.contains("panicked"));
            if code == 0 {
                let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
                assert!(
                    v.get("bands").is_some() || v.get("levels").is_some(),
                    "{args:?}"
                );
                // JSON cannot hold NaN; also no "NaN" inside strings
                assert!(!String::from_utf8_lossy(&o.stdout).contains("NaN"));
            } else {
                assert_user_error(code, &err, &[p.file_name().unwrap().to_str().unwrap()]);
            }
        }
    }
}

const PM: &str = "[potential]\nname = \"pseudo-mathieu\"\nA = 1\n";

#[test]
fn spectrum_bad_window() {
    let (st, _, err) = simulate_text_cmd("spectrum", PM, &["--lambda", "5:1"]);
    assert_user_error(st, &err, &["option `--lambda`", "MIN < MAX"]);
    let (st, _, err) = simulate_text_cmd("spectrum", PM, &["--lambda", "abc"]);
    assert_user_error(st, &err, &["option `--lambda`"]);
    let (st, _, err) = simulate_text_cmd("spectrum", PM, &["--lambda", "0:1", "--scan", "cpm"]);
    assert_user_error(st, &err, &["option `--scan`", "window and magnus"]);
}

#[test]
fn expression_that_does_not_parse() {
    let text = "[potential]\nU = [[\"cos(x\", \"0\"], [\"0\", \"1\"]]\nperiod = 1\n";
    let (st, _, err) = simulate_text_cmd("spectrum", text, &["--lambda", "0:1"]);
    assert_user_error(
        st,
        &err,
        &[
            "`potential.U[1][1]`",
            "\"cos(x\" is not a valid expression: its parentheses do not match",
        ],
    );
}

#[test]
fn expression_that_is_not_finite() {
    let text = "[potential]\nU = [[\"1/(x - 0.5)\", \"0\"], [\"0\", \"1\"]]\nperiod = 1\n";
    let (st, _, err) = simulate_text_cmd("spectrum", text, &["--lambda", "0:1"]);
    assert_user_error(st, &err, &["`potential.U[1][1]`", "not finite at x = 0.5"]);
}

#[test]
fn expression_with_an_undefined_name() {
    let text = "[potential]\nU = [[\"q*x\", \"0\"], [\"0\", \"1\"]]\nperiod = 1\n";
    let (st, _, err) = simulate_text_cmd("spectrum", text, &["--lambda", "0:1"]);
    assert_user_error(st, &err, &["`potential.U[1][1]`", "uses `q`"]);
}

#[test]
fn non_periodic_potential_to_spectrum() {
    let text = "[potential]\nU = [[\"x^2\", \"0\"], [\"0\", \"x^2\"]]\n";
    let (st, _, err) = simulate_text_cmd("spectrum", text, &["--lambda", "0:10"]);
    assert_user_error(st, &err, &["not periodic", "dressing eigen"]);
}

#[test]
fn non_confining_potential_to_eigen() {
    let (st, _, err) = simulate_text_cmd("eigen", PM, &["--count", "3"]);
    assert_user_error(st, &err, &["confin"]);
}

/// Like `simulate_text` for another subcommand.
fn simulate_text_cmd(cmd: &str, text: &str, extra: &[&str]) -> (i32, String, String) {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "problem.toml", text);
    let mut args = vec![cmd, p.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = run(&args);
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

// ---- structure-preserving methods ----

#[test]
fn splitting_methods_keep_the_casimirs_of_the_top() {
    let p = root().join("examples/top-3d.toml");
    for m in ["strang", "split4", "split6", "split8"] {
        let o = run(&[
            "simulate",
            p.to_str().unwrap(),
            "--method",
            m,
            "--step",
            "0.01",
            "--x-end",
            "50",
            "--json",
        ]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{m}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let names = v["invariants"]["names"].as_array().unwrap();
        let drift = v["invariants"]["max_rel_drift"].as_array().unwrap();
        for (n, d) in names.iter().zip(drift) {
            let (n, d) = (n.as_str().unwrap(), d.as_f64().unwrap());
            if n.starts_with("tr(P^") {
                // conjugations by rotations and a kick that leaves P alone: spec P is kept to
                // round-off (5000 steps of a few ulps each, growing like √N)
                assert!(d < 1e-12, "{m}: {n} drifts by {d:e}");
            }
        }
        assert_eq!(v["steps"], 5000);
    }
}

#[test]
fn isospectral_method_keeps_spec_b() {
    let p = root().join("examples/chain-jordan.toml");
    let v = run_json(&[
        "simulate",
        p.to_str().unwrap(),
        "--method",
        "isospectral8",
        "--step",
        "0.01",
        "--json",
    ]);
    let names = v["invariants"]["names"].as_array().unwrap();
    let drift = v["invariants"]["max_rel_drift"].as_array().unwrap();
    for (n, d) in names.iter().zip(drift) {
        if n.as_str().unwrap().contains("c[mu^0 ") {
            assert!(d.as_f64().unwrap() < 1e-12, "{n} drifts by {d}");
        }
    }
}

#[test]
fn structure_preserving_methods_on_the_wrong_system() {
    let (st, _, err) = simulate_text(CHAIN_OK, &["--method", "split4"]);
    assert_user_error(st, &err, &["option `--method`", "apply to a [top]"]);
    let (st, _, err) = simulate_text(TOP_OK, &["--method", "isospectral4"]);
    assert_user_error(st, &err, &["option `--method`", "[chain] with alpha = 0"]);
    let text = CHAIN_OK.replace("alpha = 0", "alpha = 0.5");
    let (st, _, err) = simulate_text(&text, &["--method", "isospectral4"]);
    assert_user_error(st, &err, &["option `--method`", "alpha = 0"]);
}

// ---- named problems ----

#[test]
fn every_named_problem_runs_with_its_defaults() {
    let o = run(&["examples", "--json"]);
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let problems = v["problems"].as_array().unwrap();
    assert!(problems.len() >= 8, "named problems: {}", problems.len());
    let dir = tempfile::tempdir().unwrap();
    for p in problems {
        let name = p["name"].as_str().unwrap();
        assert!(
            p["label"].as_str().unwrap().starts_with('('),
            "{name}: label"
        );
        let path = write(
            dir.path(),
            &format!("{name}.toml"),
            &format!("[named]\nname = \"{name}\"\n[integrate]\nx_end = 0.5\n"),
        );
        let path = path.to_str().unwrap();
        // a named problem is a system (simulate) or an operator (spectrum / eigen)
        let sim = run(&["simulate", path, "--json"]);
        let ok_sim = sim.status.code() == Some(0);
        let spec = run(&["spectrum", path, "--at", "1.0", "--json"]);
        let eig = run(&["eigen", path, "--count", "2", "--json"]);
        let ok_op = spec.status.code() == Some(0) || eig.status.code() == Some(0);
        // a decaying potential (the soliton) is neither periodic nor confining: no command
        // computes its spectrum yet, and both refuse it with a clear message
        let refused_as_operator = String::from_utf8_lossy(&spec.stderr).contains("not periodic")
            && String::from_utf8_lossy(&eig.stderr).contains("not confining");
        assert!(
            ok_sim || ok_op || refused_as_operator,
            "{name}: simulate {}, spectrum {}, eigen {}",
            String::from_utf8_lossy(&sim.stderr),
            String::from_utf8_lossy(&spec.stderr),
            String::from_utf8_lossy(&eig.stderr)
        );
        for o in [&sim, &spec, &eig] {
            let code = o.status.code().unwrap();
            assert!(code == 0 || code == 2, "{name}: exit {code}");
            assert!(
                !String::from_utf8_lossy(&o.stderr).contains("panicked"),
                "{name}"
            );
        }
    }
}

#[test]
fn named_problem_errors() {
    let (st, _, err) = simulate_text("[named]\nname = \"no-such-problem\"\n", &[]);
    assert_user_error(
        st,
        &err,
        &["`named.name`", "no named problem \"no-such-problem\""],
    );
    let o = run(&["examples", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let first = v["problems"][0]["name"].as_str().unwrap().to_string();
    let (st, _, err) = simulate_text(&format!("[named]\nname = \"{first}\"\nbogus = 1\n"), &[]);
    assert_user_error(st, &err, &["`named.bogus`", "has no parameter `bogus`"]);
}

// ---- darboux ----

/// The pseudo-Mathieu source (A = 1) in `dir`, and the path for the transformed file.
fn darboux_files(dir: &Path) -> (PathBuf, PathBuf) {
    let src = write(
        dir,
        "pm.toml",
        "[potential]\nname = \"pseudo-mathieu\"\nA = 1\n",
    );
    (src, dir.join("dt.toml"))
}

/// `dressing darboux SRC --beta BETA [extra] --out OUT`.
fn darboux(src: &Path, beta: &str, extra: &[&str], out: &Path) -> Output {
    let mut a = vec!["darboux", src.to_str().unwrap(), "--beta", beta];
    a.extend_from_slice(extra);
    a.extend_from_slice(&["--out", out.to_str().unwrap()]);
    run(&a)
}

#[test]
fn darboux_writes_an_isospectral_problem_file() {
    let dir = tempfile::tempdir().unwrap();
    let (src, out) = darboux_files(dir.path());
    let o = darboux(&src, "-1", &[], &out);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let a = spectrum_json(&src, &["--lambda", "-1:5"]);
    let b = spectrum_json(&out, &["--lambda", "-1:5"]);
    let (ea, eb) = (
        a["edges"].as_array().unwrap(),
        b["edges"].as_array().unwrap(),
    );
    assert_eq!(ea.len(), eb.len(), "{ea:?} vs {eb:?}");
    for (x, y) in ea.iter().zip(eb) {
        assert_eq!(x["kind"], y["kind"]);
        assert_eq!(x["mult_above"], y["mult_above"]);
        // the transform is iso-spectral; the table (1024 samples, 8-point Lagrange) and the
        // two monodromies are good to ~1e-12, the edges to ~1e-10
        let (lx, ly) = (x["lambda"].as_f64().unwrap(), y["lambda"].as_f64().unwrap());
        assert!((lx - ly).abs() < 1e-8, "{lx} vs {ly}");
    }
}

#[test]
fn darboux_refuses_a_beta_inside_the_spectrum() {
    let dir = tempfile::tempdir().unwrap();
    let (src, out) = darboux_files(dir.path());
    let o = darboux(&src, "1", &[], &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_user_error(o.status.code().unwrap(), &err, &["pm.toml", "β = 1"]);
    assert!(!out.exists());
    for n in ["3", "100000000"] {
        let o = darboux(&src, "-1", &["--samples", n], &out);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_user_error(o.status.code().unwrap(), &err, &["option `--samples`", n]);
        assert!(!out.exists());
    }
}

#[test]
fn out_writes_through_links_and_refuses_what_is_not_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let ex = root().join("examples/top-2d.toml");
    let ex = ex.to_str().unwrap();
    // a link to a file: the file gets the trajectory, the link stays a link
    let target = write(dir.path(), "target.csv", "old\n");
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    run_ok(&["simulate", ex, "--out", link.to_str().unwrap()]);
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::read_to_string(&target).unwrap().starts_with("x,"));
    // a pipe and a folder are not replaced (as root, /dev/null was turned into a CSV)
    let fifo = dir.path().join("fifo");
    let made = Command::new("mkfifo").arg(&fifo).status();
    let mut not_files = vec![dir.path().to_path_buf()];
    if made.is_ok_and(|s| s.success()) {
        not_files.push(fifo.clone());
    }
    for p in &not_files {
        let o = run(&["simulate", ex, "--out", p.to_str().unwrap()]);
        assert_user_error(
            o.status.code().unwrap_or(-1),
            &String::from_utf8_lossy(&o.stderr),
            &["not a regular file"],
        );
    }
    if not_files.len() == 2 {
        use std::os::unix::fs::FileTypeExt;
        assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    }
}

#[test]
fn out_equal_to_the_input_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("examples/top-2d.toml")).unwrap();
    let p = write(dir.path(), "problem.toml", &text);
    let link = dir.path().join("other-name.toml");
    std::os::unix::fs::symlink(&p, &link).unwrap();
    for out in [p.clone(), link] {
        let o = run(&[
            "simulate",
            p.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_user_error(
            o.status.code().unwrap_or(-1),
            &String::from_utf8_lossy(&o.stderr),
            &["replace the input"],
        );
    }
    let pm = write(
        dir.path(),
        "pm.toml",
        "[potential]\nname = \"pseudo-mathieu\"\nA = 1\n",
    );
    let o = run(&[
        "darboux",
        pm.to_str().unwrap(),
        "--beta",
        "-5",
        "--out",
        pm.to_str().unwrap(),
    ]);
    assert_user_error(
        o.status.code().unwrap_or(-1),
        &String::from_utf8_lossy(&o.stderr),
        &["replace the input"],
    );
    // the inputs are untouched
    assert_eq!(std::fs::read_to_string(&p).unwrap(), text);
    assert!(std::fs::read_to_string(&pm)
        .unwrap()
        .contains("pseudo-mathieu"));
}

#[test]
fn the_step_limit_is_named_with_the_option_that_raises_it() {
    let text = "[top]\nJ = [1e15, 2, 3]\nOmega = [[0, 0, 1], [0, 0, 1], [-1, -1, 0]]\n\
                P = [[8, 1, 2], [1, 0, 1], [2, 1, -8]]\n";
    let (status, stdout, stderr) = simulate_text(text, &[]);
    assert_user_error(status, &stderr, &["296296 steps", "--max-steps", "default"]);
    // what was computed is still summarised, without a NaN
    assert!(
        stdout.contains("invariant") && !stdout.contains("NaN"),
        "{stdout}"
    );
    let (status, _, stderr) = simulate_text(text, &["--max-steps", "100"]);
    assert_user_error(status, &stderr, &["100 steps", "as given"]);
    let (status, _, stderr) = simulate_text(text, &["--method", "rk4", "--step", "1e-7"]);
    assert_user_error(status, &stderr, &["--step", "--max-steps"]);
}

#[test]
fn options_that_would_be_ignored_are_refused() {
    let pm = root().join("examples/potential-pseudo-mathieu.toml");
    let pm = pm.to_str().unwrap();
    let o = run(&["spectrum", pm, "--at", "0.3", "--order", "4"]);
    assert_user_error(
        o.status.code().unwrap_or(-1),
        &String::from_utf8_lossy(&o.stderr),
        &["--order", "Magnus"],
    );
    let o = run(&["spectrum", pm, "--lambda", "0:2", "--tol", "1e-10"]);
    assert_user_error(
        o.status.code().unwrap_or(-1),
        &String::from_utf8_lossy(&o.stderr),
        &["--tol"],
    );
    // with a Magnus monodromy the order is used
    run_ok(&[
        "spectrum", pm, "--at", "0.3", "--order", "4", "--scan", "magnus",
    ]);
}

#[test]
fn tiny_and_extreme_levels_print_as_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "osc.toml",
        "[potential]\nname = \"exotic-oscillator\"\nalpha = 1e-40\nk = 1e-40\n",
    );
    let o = run_ok(&["eigen", p.to_str().unwrap(), "--count", "2"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(!out.contains("NaN") && !out.contains("-0.000"), "{out}");
    assert!(!out.contains("0.0000000000000000"), "{out}");
}

#[test]
fn results_that_overflow_are_errors_without_a_nan() {
    let dir = tempfile::tempdir().unwrap();
    // a 24-dimensional top with entries of P about 1e13 (P of rank two, eigenvalues about
    // ±1e14): tr P²² ~ 1e308 and above have no double
    let d = 24;
    let p: Vec<Vec<f64>> = (0..d)
        .map(|i| (0..d).map(|k| 1e13 * ((i + k) as f64).cos()).collect())
        .collect();
    let om: Vec<Vec<f64>> = (0..d)
        .map(|i| (0..d).map(|k| (i as f64 - k as f64).sin()).collect())
        .collect();
    let j: Vec<f64> = (0..d).map(|i| 1.0 + 0.1 * i as f64).collect();
    let text = format!("[top]\nJ = {j:?}\nOmega = {om:?}\nP = {p:?}\n");
    for extra in [&[][..], &["--json"][..]] {
        let mut args = vec!["--x-end", "0.1"];
        args.extend_from_slice(extra);
        let (status, stdout, stderr) = simulate_text(&text, &args);
        assert_user_error(status, &stderr, &["tr(P^2", "rescale"]);
        assert!(
            !stderr.contains("NaN") && !stderr.contains("inf"),
            "{stderr}"
        );
        assert!(
            !stdout.contains("NaN") && !stdout.contains("null"),
            "{stdout}"
        );
    }
    // the oscillator at the ends of its range: finite levels (exit 0) or an error, in text
    // and JSON; a confining potential whose Galerkin matrices overflow: an error without NaN
    let cases = [
        "[potential]\nname = \"exotic-oscillator\"\nalpha = 1e-50\nk = 1e50\ngamma = 1e50\nphase = 1e50\n",
        "[potential]\nname = \"exotic-oscillator\"\nalpha = 1e50\nk = -1e50\ngamma = 0\nphase = 1e-15\n",
        "[potential]\nname = \"exotic-oscillator\"\nalpha = 1e-50\nk = 0\n",
        "[potential]\nU = [[\"x^2 + 0.1*x^4\", \"g*exp(-x^2)\"], [\"g*exp(-x^2)\", \"(x - 0.5)^2 + 1\"]]\ng = 1e300\n",
    ];
    for (k, text) in cases.iter().enumerate() {
        let f = write(dir.path(), &format!("p{k}.toml"), text);
        for extra in [&[][..], &["--json"][..]] {
            let mut args = vec!["eigen", f.to_str().unwrap(), "--count", "4"];
            args.extend_from_slice(extra);
            let o = run(&args);
            let stdout = String::from_utf8_lossy(&o.stdout);
            let stderr = String::from_utf8_lossy(&o.stderr);
            assert!(
                !stdout.contains("NaN") && !stdout.contains("inf"),
                "{stdout}"
            );
            assert!(!stdout.contains("\"lambda\":null") && !stdout.contains("\"error\":null"));
            assert!(!stderr.contains("NaN"), "{stderr}");
            if o.status.code() != Some(0) {
                assert_user_error(o.status.code().unwrap_or(-1), &stderr, &[]);
            }
        }
        if k == 3 {
            let o = run(&["eigen", f.to_str().unwrap()]);
            let stderr = String::from_utf8_lossy(&o.stderr);
            assert_user_error(
                o.status.code().unwrap_or(-1),
                &stderr,
                &["level 1", "rescale"],
            );
        }
    }
}

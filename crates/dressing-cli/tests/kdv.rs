//! End-to-end tests of `dressing kdv`: the shipped examples run with their isospectrality
//! check, the CSV and JSON have the documented form, and bad input ends with exit status 2.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn example(name: &str) -> String {
    root()
        .join("examples/kdv")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dressing"))
        .args(args)
        .output()
        .expect("run dressing")
}

fn run_json(args: &[&str]) -> serde_json::Value {
    let o = run(args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("one JSON object")
}

/// Exit status 2, one paragraph, the needles in it, no panic.
fn assert_refused(o: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.starts_with("error: ") && err.trim_end().lines().count() == 1,
        "{err}"
    );
    assert!(!err.contains("panicked") && !err.contains("NaN"), "{err}");
    for n in needles {
        assert!(err.contains(n), "expected {n:?} in {err}");
    }
}

#[test]
fn t2_on_the_potential_example_keeps_the_edges() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("u.csv");
    let v = run_json(&[
        "kdv",
        &example("potential-2x2.toml"),
        "--flow",
        "t2",
        "--t-end",
        "0.5",
        "--snapshots",
        "2",
        "--json",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(v["flow"], "t2");
    assert_eq!(v["t_end"], 0.5);
    assert!(v["steps"].as_u64().unwrap() > 10);
    let drift = v["max_edge_drift"].as_f64().unwrap();
    // isospectrality to 1e-10 at the default tolerance
    assert!(drift < 1e-10, "{drift:e}");
    assert_eq!(
        v["edges_initial"].as_array().unwrap().len(),
        v["edges_final"].as_array().unwrap().len()
    );
    assert_eq!(v["conserved"]["names"].as_array().unwrap().len(), 3);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "t,x,U_1_1,U_1_2,U_2_1,U_2_2");
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    let points = v["points"].as_u64().unwrap() as usize;
    // one row per grid point and snapshot (t = 0 and two more), the last at t = T
    assert_eq!(rows.len(), 3 * points);
    assert_eq!(rows.last().unwrap()[0], 0.5);
    assert_eq!(rows[0][1], 0.0);
}

#[test]
fn the_nonlocal_and_commutator_examples_run() {
    for (file, flow) in [
        ("nonlocal-3x3.toml", "nonlocal"),
        ("commutator-2x2.toml", "commutator"),
        ("nonlocal-3x3.toml", "t1"),
    ] {
        let v = run_json(&[
            "kdv",
            &example(file),
            "--flow",
            flow,
            "--t-end",
            "0.5",
            "--json",
        ]);
        let drift = v["max_edge_drift"].as_f64().unwrap();
        assert!(drift < 1e-10, "{file} {flow}: {drift:e}");
    }
}

#[test]
fn a_plot_is_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("k.svg");
    let o = run(&[
        "kdv",
        &example("potential-2x2.toml"),
        "--t-end",
        "0.1",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let s = std::fs::read_to_string(&svg).unwrap();
    assert!(s.contains("<svg") && s.contains("t = 0.1"));
}

fn write(dir: &Path, text: &str) -> String {
    let p = dir.join("p.toml");
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn bad_input_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let pot = example("potential-2x2.toml");
    // flows
    assert_refused(
        &run(&["kdv", &pot, "--flow", "t9", "--t-end", "1"]),
        &["--flow", "t9"],
    );
    assert_refused(
        &run(&["kdv", &pot, "--flow", "kdv", "--t-end", "1"]),
        &["unknown flow"],
    );
    assert_refused(
        &run(&["kdv", &pot, "--flow", "nonlocal", "--t-end", "1"]),
        &["C"],
    );
    // times and options
    assert_refused(&run(&["kdv", &pot, "--t-end", "-1"]), &["--t-end"]);
    assert_refused(
        &run(&["kdv", &pot, "--t-end", "1", "--points", "17"]),
        &["--points"],
    );
    assert_refused(
        &run(&["kdv", &pot, "--t-end", "1", "--rtol", "0"]),
        &["--rtol"],
    );
    assert_refused(
        &run(&["kdv", &pot, "--t-end", "1", "--snapshots", "0"]),
        &["--snapshots"],
    );
    // a potential without a period, a top, a non-periodic V
    let p = write(dir.path(), "[potential]\nU = [[\"x^2\"]]\n");
    assert_refused(&run(&["kdv", &p, "--t-end", "1"]), &["period"]);
    assert_refused(
        &run(&[
            "kdv",
            &root().join("examples/top-3d.toml").to_string_lossy(),
            "--t-end",
            "1",
        ]),
        &["[potential]"],
    );
    let p = write(dir.path(), "[kdv]\nV = [[\"x\"]]\nperiod = 1\n");
    assert_refused(&run(&["kdv", &p, "--t-end", "1"]), &["periodic"]);
    // C of the wrong shape, a [kdv] with U
    let p = write(
        dir.path(),
        "[kdv]\nV = [[\"cos(x)\", 0], [0, \"sin(x)\"]]\nC = [[1, 2]]\nperiod = \"2*pi\"\n",
    );
    assert_refused(
        &run(&["kdv", &p, "--flow", "nonlocal", "--t-end", "1"]),
        &["kdv.C"],
    );
    let p = write(dir.path(), "[kdv]\nU = [[\"cos(x)\"]]\nperiod = \"2*pi\"\n");
    assert_refused(&run(&["kdv", &p, "--t-end", "1"]), &["kdv.U"]);
    // a row of V longer than any matrix may be is refused while the text is read
    let row = vec!["\"cos(x)\""; 40].join(", ");
    let p = write(
        dir.path(),
        &format!("[kdv]\nV = [[{row}]]\nperiod = \"2*pi\"\n"),
    );
    assert_refused(
        &run(&["kdv", &p, "--t-end", "1"]),
        &["kdv.V", "more than 32"],
    );
    // a grid that does not resolve the data
    let p = write(
        dir.path(),
        "[potential]\nU = [[\"cos(40*x)\"]]\nperiod = \"2*pi\"\n",
    );
    assert_refused(
        &run(&["kdv", &p, "--t-end", "0.01", "--points", "64"]),
        &["does not resolve"],
    );
    // the nonlocal flow leaving the periodic functions: stopped, snapshots written
    let csv = dir.path().join("out.csv");
    let o = run(&[
        "kdv",
        &example("commutator-2x2.toml"),
        "--flow",
        "nonlocal",
        "--t-end",
        "1",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert_refused(&o, &["leaves the periodic functions", "written"]);
    assert!(std::fs::read_to_string(&csv).unwrap().lines().count() > 1);
    // the output over the input
    assert_refused(&run(&["kdv", &pot, "--t-end", "1", "--out", &pot]), &[]);
}

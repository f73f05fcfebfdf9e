//! End-to-end test of `dressing reproduce`: claims.json and index.html are written, every
//! claim passes, the page inlines every figure and the summary line, and two runs give
//! identical bytes.

use std::path::Path;
use std::process::Command;

const FIGURES: [&str; 5] = [
    "pseudo-mathieu",
    "oscillator-potential",
    "oscillator-phieq",
    "top2d-curves",
    "top3d-curves",
];

fn run(out: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_dressing"))
        .args(["reproduce", "--out"])
        .arg(out)
        .output()
        .expect("run dressing");
    assert!(
        o.status.success(),
        "dressing reproduce failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn reproduce_writes_passing_claims_and_a_deterministic_page() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    run(a.path());
    run(b.path());
    let json = std::fs::read_to_string(a.path().join("claims.json")).expect("claims.json");
    let v: serde_json::Value = serde_json::from_str(&json).expect("claims.json parses");
    let claims = v["claims"].as_array().expect("a claims array");
    assert!(claims.len() >= 15, "only {} claims", claims.len());
    for c in claims {
        for key in [
            "id",
            "section",
            "statement",
            "expected",
            "computed",
            "error",
            "tolerance",
        ] {
            assert!(c.get(key).is_some(), "claim without `{key}`: {c}");
        }
        assert!(c["error"].is_number() && c["tolerance"].is_number(), "{c}");
        assert_eq!(c["pass"], serde_json::Value::Bool(true), "claim fails: {c}");
    }
    let html = std::fs::read_to_string(a.path().join("index.html")).expect("index.html");
    let summary = format!("{0} of {0} claims reproduced", claims.len());
    assert!(html.contains(&summary), "no summary line `{summary}`");
    assert!(html.contains("Errata"), "no errata section");
    assert!(
        !html.contains("<script"),
        "the page must not use JavaScript"
    );
    assert!(
        html.matches("<svg").count() >= FIGURES.len(),
        "not every figure is inlined"
    );
    for name in FIGURES {
        let svg = std::fs::read_to_string(a.path().join("figures").join(format!("{name}.svg")))
            .unwrap_or_else(|e| panic!("{name}.svg: {e}"));
        let start = svg.find("<svg").expect("an SVG");
        assert!(
            html.contains(&svg[start..]),
            "{name}.svg is not inlined in index.html"
        );
        assert!(a.path().join("data").join(format!("{name}.csv")).is_file());
    }
    for f in ["claims.json", "index.html"] {
        let x = std::fs::read(a.path().join(f)).unwrap();
        let y = std::fs::read(b.path().join(f)).unwrap();
        assert!(x == y, "{f} differs between two runs");
    }
}

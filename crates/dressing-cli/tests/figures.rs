//! End-to-end test of `dressing figures`: every SVG, PNG and CSV is written and non-empty,
//! the CSVs have a header and finite numbers, and two runs give identical bytes.

use std::path::Path;
use std::process::Command;

const NAMES: [&str; 5] = [
    "pseudo-mathieu",
    "oscillator-potential",
    "oscillator-phieq",
    "top2d-curves",
    "top3d-curves",
];

fn run_figures(out: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_dressing"))
        .args(["figures", "--out"])
        .arg(out)
        .output()
        .expect("run dressing");
    assert!(
        o.status.success(),
        "dressing figures failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn files(out: &Path, name: &str) -> [std::path::PathBuf; 3] {
    [
        out.join("figures").join(format!("{name}.svg")),
        out.join("figures").join(format!("{name}.png")),
        out.join("data").join(format!("{name}.csv")),
    ]
}

#[test]
fn figures_are_written_complete_and_deterministic() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    run_figures(a.path());
    run_figures(b.path());
    for name in NAMES {
        let fa = files(a.path(), name);
        let fb = files(b.path(), name);
        for (pa, pb) in fa.iter().zip(&fb) {
            let x = std::fs::read(pa).unwrap_or_else(|e| panic!("{}: {e}", pa.display()));
            assert!(!x.is_empty(), "{} is empty", pa.display());
            let y = std::fs::read(pb).unwrap();
            assert!(x == y, "{} differs between two runs", pa.display());
        }
        let svg = std::fs::read_to_string(&fa[0]).unwrap();
        assert!(svg.contains("<svg"), "{name}.svg is not an SVG");
        let png = std::fs::read(&fa[1]).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}.png is not a PNG");
        let csv = std::fs::read_to_string(&fa[2]).unwrap();
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
        assert!(
            header.len() >= 2
                && header
                    .iter()
                    .all(|h| h.parse::<f64>().is_err() && !h.is_empty()),
            "{name}.csv: bad header {header:?}"
        );
        let mut n = 0;
        for (i, line) in lines.enumerate() {
            let fields: Vec<&str> = line.split(',').collect();
            assert_eq!(fields.len(), header.len(), "{name}.csv line {}", i + 2);
            for f in fields {
                let v: f64 = f
                    .parse()
                    .unwrap_or_else(|_| panic!("{name}.csv line {}: `{f}`", i + 2));
                assert!(v.is_finite(), "{name}.csv line {}: {v}", i + 2);
            }
            n += 1;
        }
        assert!(n > 100, "{name}.csv has only {n} rows");
    }
}

#[test]
fn unwritable_output_fails_with_status_2() {
    let a = tempfile::tempdir().unwrap();
    let blocker = a.path().join("file");
    std::fs::write(&blocker, "x").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_dressing"))
        .args(["figures", "--out"])
        .arg(&blocker)
        .output()
        .expect("run dressing");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).starts_with("error: "));
}

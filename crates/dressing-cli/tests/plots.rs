//! `--plot` of `spectrum`, `simulate` and `eigen` on every shipped example of the command:
//! the SVG is well-formed with the expected panels and legible text (every font size at least
//! 11 px in a picture at most 1000 px wide), the PNG is a PNG at twice the size, and the CSV
//! of a run continued past poles marks each pole with a row of its own.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn example(name: &str) -> String {
    root()
        .join("examples")
        .join(format!("{name}.toml"))
        .to_string_lossy()
        .into_owned()
}

fn dressing(args: &[&str]) -> std::process::Output {
    let o = Command::new(env!("CARGO_BIN_EXE_dressing"))
        .args(args)
        .output()
        .expect("run dressing");
    assert!(
        o.status.success(),
        "dressing {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// The number in `attr="…"` after each occurrence of `attr="`.
fn attr_values(svg: &str, attr: &str) -> Vec<f64> {
    let key = format!("{attr}=\"");
    svg.match_indices(&key)
        .map(|(i, _)| {
            let rest = &svg[i + key.len()..];
            rest[..rest.find('"').unwrap()].parse().unwrap()
        })
        .collect()
}

/// Checks the SVG: one root element, closed; at most 1000 px wide; every text at least 11 px;
/// each of `panels` (texts of panel titles) present.
fn check_svg(path: &Path, panels: &[&str]) {
    let svg = std::fs::read_to_string(path).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
        "not an SVG"
    );
    assert_eq!(svg.matches("<svg").count(), 1);
    assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count());
    let width = attr_values(&svg, "width")[0];
    assert!(width <= 1000.0, "{}: {width} px wide", path.display());
    let sizes = attr_values(&svg, "font-size");
    assert!(sizes.len() > 10, "{}: no text", path.display());
    let small = sizes.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(small >= 11.0, "{}: text of {small} px", path.display());
    for p in panels {
        assert!(svg.contains(p), "{}: no panel `{p}`", path.display());
    }
}

/// Checks the PNG signature and that its size is twice the SVG's.
fn check_png(path: &Path, svg: &Path) {
    let png = std::fs::read(path).unwrap();
    assert_eq!(
        &png[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    let w = u32::from_be_bytes(png[16..20].try_into().unwrap()) as f64;
    let svg = std::fs::read_to_string(svg).unwrap();
    assert_eq!(w, 2.0 * attr_values(&svg, "width")[0]);
}

fn plot_both(args: &[&str], dir: &Path, name: &str, panels: &[&str]) {
    let svg = dir.join(format!("{name}.svg"));
    let png = dir.join(format!("{name}.png"));
    for p in [&svg, &png] {
        let mut a: Vec<&str> = args.to_vec();
        a.extend(["--plot", p.to_str().unwrap()]);
        dressing(&a);
    }
    check_svg(&svg, panels);
    check_png(&png, &svg);
}

#[test]
fn spectrum_plots_every_example() {
    let dir = tempfile::tempdir().unwrap();
    for (name, window, route) in [
        ("potential-pseudo-mathieu", "-3:20", "Floquet exponents"),
        ("potential-user-periodic", "-2:15", "Floquet exponents"),
        ("chain-pseudo-mathieu", "-2:12", "Floquet exponents"),
        ("top-2d", "-20:40", "Floquet exponents"),
        ("top-3d", "-15:50", "imaginary roots μ of (spectop)"),
        ("satellite", "-1:10", "imaginary roots μ of (spectop)"),
        ("top-4d-frame", "-3:10", "imaginary roots μ of (spectop)"),
    ] {
        let f = example(name);
        plot_both(
            &["spectrum", &f, "--lambda", window],
            dir.path(),
            name,
            &[
                route,
                "growth rates",
                "entries of U(x)",
                "band, multiplicity",
            ],
        );
    }
    // --plot draws a window
    let o = Command::new(env!("CARGO_BIN_EXE_dressing"))
        .args([
            "spectrum",
            &example("top-2d"),
            "--at",
            "1",
            "--plot",
            "x.svg",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--lambda"));
    // an unknown extension is refused
    let o = Command::new(env!("CARGO_BIN_EXE_dressing"))
        .args(["spectrum", &example("top-2d"), "--lambda", "0:1", "--plot"])
        .arg(dir.path().join("x.pdf"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains(".svg or .png"));
}

#[test]
fn simulate_plots_every_example() {
    let dir = tempfile::tempdir().unwrap();
    for name in [
        "chain-3x3",
        "chain-jordan",
        "chain-painleve-a",
        "chain-painleve-b",
        "chain-period3",
        "chain-pseudo-mathieu",
        "satellite",
        "top-2d",
        "top-3d",
        "top-4d-frame",
    ] {
        let f = example(name);
        plot_both(
            &["simulate", &f],
            dir.path(),
            name,
            &["state components", "relative drift of each invariant"],
        );
    }
    let svg = std::fs::read_to_string(dir.path().join("chain-painleve-b.svg")).unwrap();
    assert!(svg.contains("pole (crossed in the complex plane)"));
}

#[test]
fn csv_marks_each_pole_crossed() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("pb.csv");
    let o = dressing(&[
        "simulate",
        &example("chain-painleve-b"),
        "--json",
        "--out",
        csv.to_str().unwrap(),
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let poles: Vec<f64> = v["poles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["x"].as_f64().unwrap())
        .collect();
    assert!(poles.len() >= 2);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let columns = lines.next().unwrap().split(',').count();
    let mut marked = Vec::new();
    let mut last_x = f64::NEG_INFINITY;
    for line in lines {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), columns);
        let x: f64 = fields[0].parse().unwrap();
        assert!(x > last_x, "rows in order of x");
        last_x = x;
        if fields[1..].iter().all(|f| f.is_empty()) {
            marked.push(x);
        } else {
            assert!(fields[1..].iter().all(|f| f.parse::<f64>().is_ok()));
        }
    }
    assert_eq!(marked, poles);
}

#[test]
fn eigen_plots_every_example() {
    let dir = tempfile::tempdir().unwrap();
    for (name, count) in [
        ("potential-oscillator", "10"),
        ("potential-user-confining", "8"),
    ] {
        let f = example(name);
        plot_both(
            &["eigen", &f, "--count", count],
            dir.path(),
            name,
            &[
                "levels in the wells of U(x)",
                "level 1: λ =",
                "level 3: λ =",
            ],
        );
    }
}

//! End-to-end test of `dressing reproduce`: claims.json and index.html are written, every
//! claim passes, the page inlines every figure and the summary line, and two runs give
//! identical bytes; the page as rendered by headless Chromium has a table of contents that
//! links every section, a caption under every figure and no broken image.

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
        // the date in the footer, fixed so that two runs agree byte for byte
        .env("SOURCE_DATE_EPOCH", "1767225600")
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
        html.contains("on 2026-01-01."),
        "no date of the run in the footer"
    );
    // the numbers of the claims tables in plain notation: no `0e0`, no `1e-12`
    for cell in html.split("<td class=\"n\">").skip(1) {
        let cell = &cell[..cell.find("</td>").unwrap()];
        let bad = cell.as_bytes().windows(3).any(|w| {
            w[0].is_ascii_digit() && w[1] == b'e' && (w[2].is_ascii_digit() || w[2] == b'-')
        });
        assert!(!bad, "not in plain notation: {cell}");
    }
    // the results come before the errata
    assert!(html.find("id=\"results\"").unwrap() < html.find("id=\"errata\"").unwrap());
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

/// The values of `attr="…"` in `html` inside the elements that start with `open`.
fn attrs_in(html: &str, open: &str, attr: &str) -> Vec<String> {
    let key = format!("{attr}=\"");
    let mut out = Vec::new();
    for (i, _) in html.match_indices(open) {
        let tag = &html[i..i + html[i..].find('>').unwrap()];
        if let Some(k) = tag.find(&key) {
            let v = &tag[k + key.len()..];
            out.push(v[..v.find('"').unwrap()].to_string());
        }
    }
    out
}

#[test]
fn report_renders_in_chromium() {
    let browser = ["chromium", "chromium-browser"].into_iter().find(|b| {
        Command::new(b)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    });
    let Some(browser) = browser else {
        eprintln!("report_renders_in_chromium: skipped, no chromium on PATH");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    run(dir.path());
    let page = dir.path().join("index.html");
    let o = Command::new(browser)
        .args(["--headless", "--no-sandbox", "--disable-gpu", "--dump-dom"])
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("run chromium");
    assert!(o.status.success(), "chromium failed");
    let dom = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        dom.contains("</footer>"),
        "the page did not render: {}",
        &dom[..dom.len().min(300)]
    );
    // the table of contents links every section, and every link has a target
    let nav = &dom[dom.find("<nav").expect("a table of contents")..dom.find("</nav>").unwrap()];
    let links: Vec<String> = attrs_in(nav, "<a ", "href");
    let ids: Vec<String> = attrs_in(&dom, "<", "id");
    let sections = attrs_in(&dom, "<section", "id");
    assert!(sections.len() >= 10, "sections: {sections:?}");
    for s in &sections {
        assert!(links.contains(&format!("#{s}")), "no link to section {s}");
    }
    for l in &links {
        let target = l.strip_prefix('#').expect("an in-page link");
        assert!(ids.iter().any(|i| i == target), "link {l} has no target");
    }
    // every figure has a caption naming the paper's figure (or saying it is not one), after
    // its picture
    let figures: Vec<&str> = dom
        .split("<figure")
        .skip(1)
        .map(|f| &f[..f.find("</figure>").unwrap()])
        .collect();
    assert!(figures.len() >= FIGURES.len(), "{} figures", figures.len());
    for f in &figures {
        let cap = f.find("<figcaption>").expect("a caption");
        assert!(f.find("<svg").is_some_and(|s| s < cap) || f.find("<img").is_some_and(|s| s < cap));
        // a figure of the paper names its number; one drawn for a section says it is not
        assert!(
            f[cap..].contains("of the paper (arXiv:2504.16701v2)")
                || f[cap..].contains("(not in arXiv:2504.16701v2)"),
            "caption: {}",
            &f[cap..]
        );
    }
    // no broken image: every <img> names a file that exists, every inline SVG is complete
    for src in attrs_in(&dom, "<img", "src") {
        assert!(
            !src.is_empty() && dir.path().join(&src).is_file(),
            "broken image {src}"
        );
    }
    assert_eq!(dom.matches("<svg").count(), dom.matches("</svg>").count());
}

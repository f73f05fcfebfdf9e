//! `dressing reproduce --out DIR`: the paper's checkable claims (recomputed by
//! `dressing::paper`) written as DIR/claims.json and a self-contained DIR/index.html (a table
//! of contents; the results first: the summary line, then one section per part of the paper
//! with its figures inline and its claims; the errata after them; the version, commit and
//! date in the footer), plus the figures and data via `figures`.

use crate::error::UserError;
use crate::figures::{self, FiguresArgs};
use crate::output::{json_num, write_atomic};
use crate::progress::Bar;
use dressing::paper::{claims_with_progress, Claim, ClaimValue, SECTIONS};
use serde_json::{json, Value};
use std::path::PathBuf;

/// The errata, shown after the results.
static ERRATA: &str = include_str!("../../../docs/errata.md");

/// The equation numbers of the compiled paper for its labels (generated from the LaTeX
/// source by `docs/equation_numbers.py`).
static EQUATION_NUMBERS: &str = include_str!("../../../docs/equation-numbers.csv");

/// The paper, as cited in captions.
const PAPER: &str = "arXiv:2504.16701v2";

/// Arguments of `dressing reproduce`.
#[derive(Debug, clap::Args)]
pub struct ReproduceArgs {
    /// Output folder: writes DIR/claims.json, DIR/index.html, DIR/figures/ and DIR/data/.
    #[arg(long, value_name = "DIR", default_value = "report")]
    pub out: PathBuf,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Inline markup of the errata: **bold**, *italic*, `code`, with the maths of `text`.
fn inline(s: &str) -> String {
    markup(s, true)
}

/// Plain text with its maths: `x^{…}`, `x^k` as superscripts, `x_{…}`, `x_k` as subscripts,
/// and the labels of equations with their numbers in the paper as tooltips.
fn text(s: &str) -> String {
    markup(s, false)
}

fn markup(s: &str, markdown: bool) -> String {
    let e = esc(s);
    let mut out = String::new();
    let mut rest = e.as_str();
    let (mut b, mut i, mut c) = (false, false, false);
    while let Some(ch) = rest.chars().next() {
        if markdown && rest.starts_with("**") && !c {
            out += if b { "</b>" } else { "<b>" };
            b = !b;
            rest = &rest[2..];
        } else if markdown && ch == '`' {
            out += if c { "</code>" } else { "<code>" };
            c = !c;
            rest = &rest[1..];
        } else if markdown && ch == '*' && !c {
            out += if i { "</i>" } else { "<i>" };
            i = !i;
            rest = &rest[1..];
        } else if ch.is_ascii_digit()
            && !c
            && !out.ends_with(|p: char| p.is_alphanumeric() || p == '.')
        {
            // a number such as 1e-12 or 3.2e-13 in prose, in plain notation
            let (num, used) = prose_number(rest);
            out += &num;
            rest = &rest[used..];
        } else if (ch == '^' || ch == '_') && !c {
            // x^{…}, x^(…), x^k and x_{…}, x_k as superscripts and subscripts
            let tag = if ch == '^' { "sup" } else { "sub" };
            let (arg, used) = script_argument(&rest[1..]);
            if arg.is_empty() {
                out.push(ch);
                rest = &rest[1..];
            } else {
                out += &format!("<{tag}>{arg}</{tag}>");
                rest = &rest[1 + used..];
            }
        } else {
            out.push(ch);
            rest = &rest[ch.len_utf8()..];
        }
    }
    for (open, tag) in [(c, "</code>"), (i, "</i>"), (b, "</b>")] {
        if open {
            out += tag;
        }
    }
    equation_titles(&out)
}

/// A number at the start of `s`: written in plain notation when it is in e-notation
/// (`1e-12` → 10⁻¹², `3.2e-13` → 3.2 × 10⁻¹³), otherwise as it is; the text and the bytes used.
fn prose_number(s: &str) -> (String, usize) {
    let b = s.as_bytes();
    let mut k = 0;
    while k < b.len() && (b[k].is_ascii_digit() || b[k] == b'.') {
        k += 1;
    }
    let mantissa_end = k;
    if k < b.len() && b[k] == b'e' {
        let mut j = k + 1;
        if j < b.len() && (b[j] == b'-' || b[j] == b'+') {
            j += 1;
        }
        let digits = j;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        let followed_by_letter = j < b.len() && b[j].is_ascii_alphabetic();
        if j > digits && !followed_by_letter {
            if let (Ok(m), Ok(e)) = (s[..mantissa_end].parse::<f64>(), s[k + 1..j].parse::<i32>()) {
                let m = trim_zeros(&format!("{m}"));
                let head = if m == "1" {
                    String::new()
                } else {
                    format!("{m} × ")
                };
                return (format!("{head}10{}", superscript(e)), j);
            }
        }
    }
    (s[..mantissa_end].to_string(), mantissa_end)
}

/// The argument of `^` or `_`: a braced or parenthesised group (the braces dropped), or one
/// letter or digit (with a leading minus sign); the text and the bytes it used.
fn script_argument(s: &str) -> (String, usize) {
    let mut chars = s.char_indices();
    match chars.next() {
        Some((_, open @ ('{' | '('))) => {
            let close = if open == '{' { '}' } else { ')' };
            let mut depth = 0;
            for (k, ch) in s.char_indices() {
                if ch == open {
                    depth += 1;
                } else if ch == close {
                    depth -= 1;
                    if depth == 0 {
                        let inner = &s[1..k];
                        return (inner.to_string(), k + 1);
                    }
                }
            }
            (String::new(), 0)
        }
        Some((_, '-' | '−')) => {
            let sign = s.chars().next().map_or(0, char::len_utf8);
            let (rest, used) = script_argument(&s[sign..]);
            if rest.is_empty() || rest.starts_with(['{', '(']) {
                (String::new(), 0)
            } else {
                (format!("−{rest}"), sign + used)
            }
        }
        Some((_, ch)) if ch.is_alphanumeric() => {
            let n: usize = s
                .chars()
                .take_while(|c| c.is_ascii_digit())
                .map(char::len_utf8)
                .sum();
            let n = if n == 0 { ch.len_utf8() } else { n };
            (s[..n].to_string(), n)
        }
        _ => (String::new(), 0),
    }
}

/// The equation number of the compiled paper for a label.
fn equation_number(label: &str) -> Option<&'static str> {
    EQUATION_NUMBERS.lines().skip(1).find_map(|l| {
        let (lab, num) = l.split_once(',')?;
        (lab == label).then_some(num)
    })
}

/// Every `(label)` of an equation, with its number in the compiled paper as a tooltip.
fn equation_titles(html: &str) -> String {
    let mut out = String::new();
    let mut rest = html;
    while let Some(i) = rest.find('(') {
        out += &rest[..i];
        let tail = &rest[i..];
        match tail.find(')').and_then(|j| {
            let label = &tail[1..j];
            equation_number(label).map(|n| (j, label, n))
        }) {
            Some((j, label, n)) => {
                out += &format!(
                    "<span class=\"eq\" title=\"equation ({n}) of the paper\">({label})</span>"
                );
                rest = &tail[j + 1..];
            }
            None => {
                out.push('(');
                rest = &tail[1..];
            }
        }
    }
    out + rest
}

/// The errata as simple HTML: headings, paragraphs, list items.
fn errata_html() -> String {
    let mut html = String::new();
    let mut para: Vec<&str> = Vec::new();
    let mut in_list = false;
    let flush = |html: &mut String, para: &mut Vec<&str>, in_list: bool| {
        if !para.is_empty() {
            let text = inline(&para.join(" "));
            *html += &if in_list {
                format!("<li>{text}</li>\n")
            } else {
                format!("<p>{text}</p>\n")
            };
            para.clear();
        }
    };
    for line in ERRATA.lines() {
        let t = line.trim();
        if t.is_empty() {
            flush(&mut html, &mut para, in_list);
            if in_list {
                html += "</ul>\n";
                in_list = false;
            }
        } else if let Some(h) = t.strip_prefix('#') {
            flush(&mut html, &mut para, in_list);
            if in_list {
                html += "</ul>\n";
                in_list = false;
            }
            let level = 2 + h.chars().take_while(|&c| c == '#').count().min(3);
            let text = h.trim_start_matches('#').trim();
            if level == 2 {
                // the section's own heading
                html += "<h2>Errata</h2>\n";
                html += &format!("<p class=\"lead\">{}</p>\n", inline(text));
            } else {
                html += &format!("<h{level}>{}</h{level}>\n", inline(text));
            }
        } else if let Some(item) = t.strip_prefix("- ") {
            flush(&mut html, &mut para, in_list);
            if !in_list {
                html += "<ul>\n";
                in_list = true;
            }
            para.push(item);
        } else {
            para.push(t);
        }
    }
    flush(&mut html, &mut para, in_list);
    if in_list {
        html += "</ul>\n";
    }
    html
}

/// A claim's value as JSON.
fn value(v: &ClaimValue) -> Value {
    match v {
        ClaimValue::Number(x) => json_num(*x),
        ClaimValue::List(l) => Value::Array(l.iter().map(|&x| json_num(x)).collect()),
    }
}

/// The figures of the paper: the name of each redrawn figure, its number in the paper, and
/// what it shows.
const FIGURES: [(&str, usize, &str); 5] = [
    (
        "top2d-curves",
        1,
        "The real spectral curves (Spectop) of the 2-D top for δ = 1/2, R = 10 and h = 10 \
         (left) or 100 (right), the bands on the λ axis shaded by multiplicity, and under each \
         panel the multiplicity counted again from the roots of (spectop).",
    ),
    (
        "top3d-curves",
        2,
        "The real spectral curves (spectop) of the 3-D top for the four parameter sets, with \
         the bands of multiplicity 2, 4 and 6 on the λ axis.",
    ),
    (
        "pseudo-mathieu",
        3,
        "The characteristic curves (chareq) of the pseudo-Mathieu potential (A) for A = 1, 2, 3, \
         the bands of multiplicity 2 (grey) and 4 (black), and the closed gaps at integer ρ.",
    ),
    (
        "oscillator-potential",
        4,
        "The entries U₁₁ and U₁₂ of the exotic oscillator (pot2) for α = 1, k = 0.5, γ = 0.05 \
         and ω₁ − ω₀ = 0 (U₂₂ in grey for comparison).",
    ),
    (
        "oscillator-phieq",
        5,
        "Real parts of four solutions of (phieq) for k = 0.5 and γ = 0.05, started from \
         (φ, φ′) = (1, 0), (0, 1) (top) and (i, 0), (0, i) (bottom).",
    ),
];

/// The caption of a figure: its number in the paper and one sentence.
fn caption(name: &str) -> String {
    match FIGURES.iter().find(|f| f.0 == name) {
        Some((_, n, what)) => format!(
            "<b>Figure {n} of the paper ({PAPER}).</b> {}",
            equation_titles(&esc(what))
        ),
        None if name == "kdv-top2d" => format!(
            "<b>A figure for section 8</b> (not in {PAPER}). {}",
            equation_titles(&esc(
                "The entries of the 2-D top's potential (Utoptil) for δ = 1/2, r = 2, h = 4 at \
                 t = 0, 0.25 and 0.5 under the matrix KdV flow t₂ of (vt), \
                 U_t = U_xxx − 3(UU_x + U_xU): the potential changes shape while its periodic \
                 and antiperiodic eigenvalues stay fixed."
            ))
        ),
        None => format!("<b>A figure drawn for this part</b> (not in {PAPER}): {name}."),
    }
}

/// Unicode superscripts of an integer's digits and sign.
fn superscript(n: i32) -> String {
    figures::superscript(&n.to_string())
}

/// A number in plain notation with `sig` significant digits: decimals for 10⁻³ ≤ |x| < 10⁶,
/// otherwise m × 10ⁿ (m = 1 left out); trailing zeros dropped; a true minus sign.
fn plain(x: f64, sig: usize) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return "not finite".into();
    }
    let sig = sig.clamp(1, 17);
    let exp = x.abs().log10().floor() as i32;
    let text = if (-3..6).contains(&exp) {
        let decimals = (sig as i32 - 1 - exp).max(0) as usize;
        let s = format!("{x:.decimals$}");
        trim_zeros(&s)
    } else {
        let s = format!("{:.*e}", sig - 1, x);
        let (m, e) = s.split_once('e').expect("an exponent");
        let m = trim_zeros(m);
        let e: i32 = e.parse().expect("an integer exponent");
        let m = if m == "1" || m == "-1" {
            m.replace('1', "")
        } else {
            format!("{m} × ")
        };
        format!("{m}10{}", superscript(e))
    };
    let t = text.replace('-', "−");
    if t == "−0" {
        "0".into()
    } else {
        t
    }
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

/// A claimed or computed value with the digits its tolerance makes meaningful: rounded one
/// decade below the tolerance (so 2.000000000000001 with tolerance 10⁻¹⁰ reads 2), at most 13
/// significant digits; integers as integers; values below the tolerance with two digits
/// (they are of the size of the error).
fn meaningful(x: f64, tol: f64) -> String {
    if x.is_finite() && x == x.round() && x.abs() < 1e15 {
        return plain(x, 17);
    }
    if !(tol.is_finite() && tol > 0.0 && x.is_finite()) || x == 0.0 {
        return plain(x, 13);
    }
    if x.abs() < tol {
        return plain(x, 2);
    }
    let digits = (x.abs().log10() - tol.log10()).ceil() as i64 + 1;
    plain(x, digits.clamp(1, 13) as usize)
}

/// Lists longer than this are folded (the first few shown, the whole list on a click).
const FOLD_AFTER: usize = 6;

/// A claim's value for the table, plain numbers, long lists folded.
fn cell(v: &ClaimValue, tol: f64) -> String {
    match v {
        ClaimValue::Number(x) => meaningful(*x, tol),
        ClaimValue::List(l) => {
            let all: Vec<String> = l.iter().map(|&x| meaningful(x, tol)).collect();
            if all.len() <= FOLD_AFTER {
                all.join(", ")
            } else {
                format!(
                    "<details><summary>{}, … ({} values)</summary>{}</details>",
                    all[..3].join(", "),
                    all.len(),
                    all.join(", ")
                )
            }
        }
    }
}

/// The date of the run as YYYY-MM-DD (UTC), from `SOURCE_DATE_EPOCH` when it is set (for
/// reproducible output), else the clock.
fn run_date() -> String {
    let secs = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.trim().parse::<i64>().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs() as i64)
        });
    // days since 1970-01-01 to the civil date (H. Hinnant's algorithm)
    let z = secs.div_euclid(86_400) + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

/// The footer: version, commit (when the build knew it) and date.
fn footer() -> String {
    let commit = env!("DRESSING_GIT_COMMIT");
    let commit = if commit.is_empty() {
        String::new()
    } else {
        format!(", commit <code>{}</code>", esc(commit))
    };
    format!(
        "<footer>Computed by dressing {}{commit} on {}.</footer>\n",
        env!("CARGO_PKG_VERSION"),
        run_date()
    )
}

const STYLE: &str = "\
body{font-family:sans-serif;max-width:1040px;margin:auto;padding:1em 1.5em;line-height:1.45;color:#111}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}
nav ol{padding-left:1.4em}nav li{margin:.15em 0}
.summary{font-size:1.15em}.lead{color:#333}
table{border-collapse:collapse;font-size:92%;width:100%;margin:1em 0}
td,th{border:1px solid #bbb;padding:3px 6px;vertical-align:top;text-align:left}
th{background:#f2f2f2}td.n{font-variant-numeric:tabular-nums;overflow-wrap:anywhere}
td.c{max-width:32em}td.c code{font-size:85%;color:#555}
details summary{cursor:pointer}
.pass{color:#1a7a3a;font-weight:bold}.fail{color:#c01e1e;font-weight:bold}
figure{margin:1.5em 0}figure svg{width:100%;max-width:1000px;height:auto;display:block}
figcaption{margin-top:.4em;font-size:95%}
.eq{border-bottom:1px dotted #888}
footer{margin-top:3em;padding-top:.5em;border-top:1px solid #ccc;color:#444;font-size:90%}
";

/// `dressing reproduce --out DIR`.
pub fn reproduce(args: &ReproduceArgs) -> Result<String, UserError> {
    let bar = Bar::new("reproduce");
    let claims = claims_with_progress(&|k, n| bar.set(k, n + 1))
        .map_err(|e| UserError::usage(e.to_string()))?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| UserError::file(&args.out, format!("cannot create the output folder: {e}")))?;
    figures::figures(&FiguresArgs {
        out: args.out.clone(),
    })?;
    bar.finish();

    let passed = claims.iter().filter(|c| c.pass()).count();
    let list: Vec<Value> = claims
        .iter()
        .map(|c| {
            json!({
                "id": c.id, "section": c.section, "statement": c.statement,
                "equation": c.label,
                "expected": value(&c.expected), "computed": value(&c.computed),
                "error": json_num(c.error), "tolerance": json_num(c.tolerance), "pass": c.pass(),
            })
        })
        .collect();
    let json_text =
        serde_json::to_string_pretty(&json!({ "claims": list })).expect("plain JSON") + "\n";
    write_atomic(&args.out.join("claims.json"), json_text.as_bytes())?;

    let summary = format!("{passed} of {} claims reproduced", claims.len());
    let failed: Vec<&str> = claims.iter().filter(|c| !c.pass()).map(|c| c.id).collect();
    let mut html = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>dressing: reproduction of Adler &amp; Veselov</title>\n<style>\n{STYLE}</style>\n\
         </head>\n<body>\n<header>\n\
         <h1>Spinning top in quadratic potential and matrix dressing chain: reproduction</h1>\n\
         <p>V. E. Adler and A. P. Veselov, {PAPER}: every figure redrawn and every checkable \
         claim recomputed by an independent numerical route, with the tolerance it is held \
         to. Equation names such as (fbtop) are the labels of the paper's source; hover over \
         one for its number in the paper.</p>\n</header>\n"
    );
    // the table of contents
    html += "<nav id=\"contents\">\n<h2>Contents</h2>\n<ol>\n<li><a href=\"#results\">Results</a>\n<ol>\n";
    for sec in SECTIONS.iter() {
        let n = claims.iter().filter(|c| c.section == sec.key).count();
        html += &format!(
            "<li><a href=\"#{}\">{}</a> ({n} claim{})</li>\n",
            sec.key,
            text(sec.title),
            if n == 1 { "" } else { "s" }
        );
    }
    let others = claims
        .iter()
        .filter(|c| !SECTIONS.iter().any(|s| s.key == c.section))
        .count();
    if others > 0 {
        html += "<li><a href=\"#other-claims\">Other claims</a></li>\n";
    }
    html += "</ol>\n</li>\n<li><a href=\"#errata\">Errata</a></li>\n</ol>\n</nav>\n";
    // the results
    html += "<section id=\"results\">\n<h2>Results</h2>\n";
    html += &format!(
        "<p class=\"summary\"><b>{summary}</b>{}.</p>\n",
        if failed.is_empty() {
            String::new()
        } else {
            format!(" (not reproduced: {})", esc(&failed.join(", ")))
        }
    );
    html += "<p>Each part of the paper below shows its figures as redrawn here and a table of its \
             claims: what the paper (or its closed form) says, what was computed, the error \
             and the tolerance the error is held to.</p>\n";
    for sec in SECTIONS.iter() {
        html += &format!(
            "<section id=\"{}\">\n<h3>{}</h3>\n",
            sec.key,
            text(sec.title)
        );
        for name in sec.figures.iter() {
            let p = args.out.join("figures").join(format!("{name}.svg"));
            let svg = std::fs::read_to_string(&p)
                .map_err(|e| UserError::file(&p, format!("cannot read the figure: {e}")))?;
            let body = svg.find("<svg").map_or(svg.as_str(), |i| &svg[i..]);
            html += &format!(
                "<figure id=\"figure-{name}\">\n{body}\n<figcaption>{}</figcaption>\n</figure>\n",
                caption(name)
            );
        }
        let mine: Vec<&Claim> = claims.iter().filter(|c| c.section == sec.key).collect();
        html += &claims_table(&mine);
        html += "</section>\n";
    }
    let rest: Vec<&Claim> = claims
        .iter()
        .filter(|c| !SECTIONS.iter().any(|s| s.key == c.section))
        .collect();
    if !rest.is_empty() {
        html += "<section id=\"other-claims\">\n<h3>Other claims</h3>\n";
        html += &claims_table(&rest);
        html += "</section>\n";
    }
    html += "</section>\n<section id=\"errata\">\n";
    html += &errata_html();
    html += "</section>\n";
    html += &footer();
    html += "</body>\n</html>\n";
    write_atomic(&args.out.join("index.html"), html.as_bytes())?;
    Ok(format!(
        "{summary}; wrote {0}/claims.json, {0}/index.html, {0}/figures/, {0}/data/\n",
        args.out.display()
    ))
}

/// The table of a part's claims (nothing when it has none).
fn claims_table(claims: &[&Claim]) -> String {
    if claims.is_empty() {
        return String::new();
    }
    let mut html = String::from(
        "<table>\n<tr><th>claim</th><th>the paper</th><th>computed</th><th>error</th>\
         <th>tolerance</th><th>holds</th></tr>\n",
    );
    for c in claims {
        let (cls, word) = if c.pass() {
            ("pass", "yes")
        } else {
            ("fail", "NO")
        };
        let eq = match equation_number(c.label.trim_matches(|ch| ch == '(' || ch == ')')) {
            Some(n) => format!("{}, equation ({n}) of the paper", esc(c.label)),
            None => esc(c.label),
        };
        html += &format!(
            "<tr id=\"claim-{id}\"><td class=\"c\">{}<br><i>{eq}</i> <code>{id}</code></td>\
             <td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>\
             <td class=\"n\">{}</td><td class=\"{cls}\">{word}</td></tr>\n",
            text(&c.statement),
            cell(&c.expected, c.tolerance),
            cell(&c.computed, c.tolerance),
            plain(c.error, 2),
            plain(c.tolerance, 2),
            id = esc(c.id),
        );
    }
    html + "</table>\n"
}

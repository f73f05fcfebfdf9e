//! From the text of a problem file to library values: the system, its initial state, and the
//! defaults of the run.

use super::schema::{Ctx, RawChain, RawMatrices, RawProblem, RawSatellite, RawTop};
use super::ProblemError;
use crate::chain::{Chain, ChainState, PeriodicChain};
use crate::satellite::{PointMass, Satellite, SatelliteState};
use crate::system::{PotentialSpec, Problem, System};
use crate::top::{Top, TopState};
use num_complex::Complex64;

/// Line and column (1-based) of a byte offset.
pub(super) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rsplit('\n')
        .next()
        .map(|s| s.chars().count())
        .unwrap_or(0)
        + 1;
    (line, col)
}

/// The dotted name of the field at a byte offset of a TOML text: the last table header
/// (`[a.b]`, `[[a]]`) before it and the key written on its line (or, inside a value over
/// several lines, the key that opened it); `None` when there is none.
fn field_at(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    // up to the end of the line holding the offset (an error at the start of a line is
    // about what that line writes)
    let line_end = text[offset..].find('\n').map_or(text.len(), |k| offset + k);
    let through_line = &text[..line_end];
    let before = &text[..offset];
    let is_key = |lhs: &str| {
        !lhs.is_empty()
            && lhs
                .chars()
                .all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.' | '"'))
    };
    let mut header = String::new();
    let mut key: Option<String> = None;
    for line in through_line.split('\n') {
        let t = line.trim();
        if t.starts_with('[') && !t.contains('=') {
            header = t.trim_matches(|c| c == '[' || c == ']').trim().to_string();
            key = None;
        } else if let Some((lhs, _)) = t.split_once('=') {
            // `key = …` at the start of a line
            if is_key(lhs.trim()) {
                key = Some(lhs.trim().trim_matches('"').to_string());
            }
        }
    }
    // a key of an inline table before the offset on its line (`{ m = "a", … }`)
    let line = &before[before.rfind('\n').map_or(0, |k| k + 1)..];
    if let (Some(open), Some(k)) = (line.rfind('{'), key.as_ref()) {
        let last = line[open + 1..].rsplit(',').next().unwrap_or("");
        if let Some((lhs, _)) = last.split_once('=') {
            if is_key(lhs.trim()) && lhs.trim() != k {
                key = Some(format!("{k}.{}", lhs.trim()));
            }
        }
    }
    match (header.is_empty(), key) {
        (true, None) => None,
        (true, Some(k)) => Some(k),
        (false, None) => Some(header),
        (false, Some(k)) => Some(format!("{header}.{k}")),
    }
}

/// What a TOML or serde message says, in the words of the problem file: "invalid type:
/// string \"ten\", expected f64" becomes "found the string \"ten\" where a number is
/// expected"; the type names of the code (f64, i64, usize, struct Raw…) do not appear.
pub(super) fn plain_message(msg: &str) -> String {
    fn what_expected(e: &str) -> String {
        let e = e.trim();
        match e {
            "f64" | "a f64" | "f32" => "a number".into(),
            "i64" | "u64" | "usize" | "i32" | "u32" | "an integer" => "an integer".into(),
            "a boolean" | "bool" => "true or false".into(),
            "a sequence" => "an array".into(),
            "a string" | "a borrowed string" => "a string".into(),
            "a map" => "a table".into(),
            _ if e.starts_with("struct ") || e.starts_with("a map") => "a table".into(),
            _ => e.to_string(),
        }
    }
    fn what_found(f: &str) -> String {
        let f = f.trim();
        let value = |p: &str| {
            f.strip_prefix(p)
                .map(|v| v.trim().trim_matches('`').to_string())
        };
        if let Some(v) = value("floating point") {
            format!("the number {v}")
        } else if let Some(v) = value("integer") {
            format!("the integer {v}")
        } else if let Some(v) = value("string") {
            format!("the string {v}")
        } else if let Some(v) = value("boolean") {
            format!("the value {v}")
        } else if f == "sequence" {
            "an array".into()
        } else if f == "map" {
            "a table".into()
        } else {
            f.to_string()
        }
    }
    let m = msg.trim();
    for prefix in ["invalid type: ", "invalid value: "] {
        if let Some(rest) = m.strip_prefix(prefix) {
            if let Some((found, expected)) = rest.split_once(", expected ") {
                return format!(
                    "found {} where {} is expected",
                    what_found(found),
                    what_expected(expected)
                );
            }
        }
    }
    if let Some(rest) = m.strip_prefix("unknown field ") {
        if let Some((name, expected)) = rest.split_once(", expected ") {
            return format!(
                "unknown key {}; the keys here are {}",
                name.replace('`', ""),
                expected.replace('`', "").replace("one of ", "")
            );
        }
    }
    if let Some(rest) = m.strip_prefix("missing field ") {
        return format!("the key {} is required here", rest.replace('`', ""));
    }
    m.to_string()
}

/// Read and check the text of a problem file (at most
/// [`crate::limits::MAX_PROBLEM_BYTES`]; a matrix or vector with more than
/// [`crate::limits::MAX_SYSTEM_DIM`] rows or entries is refused while the text is read, before
/// the TOML tree is built).
pub fn from_toml(text: &str) -> Result<Problem, ProblemError> {
    let limit = crate::limits::MAX_PROBLEM_BYTES;
    if text.len() > limit {
        return Err(ProblemError::new(format!(
            "the problem file has {} bytes, more than the limit of {} MiB (reading TOML takes \
             about fifty times its size in memory); a tabulated potential that large has far \
             more samples than its spectrum needs",
            text.len(),
            limit >> 20
        )));
    }
    // the shapes of the matrices before the parser's tree is built (its memory)
    super::shape::check(text)?;
    let raw: RawProblem = toml::from_str(text).map_err(|e| {
        let msg = plain_message(e.message());
        match e.span() {
            Some(sp) => {
                let (l, c) = line_col(text, sp.start);
                // a mistake in a value is about its field; one in the syntax about the file
                let about_value = ["found ", "must be", "unknown key", "the key "]
                    .iter()
                    .any(|p| msg.starts_with(p));
                match field_at(text, sp.start).filter(|_| about_value) {
                    Some(field) => {
                        ProblemError::field(&field, format!("{msg} (line {l}, column {c})"))
                    }
                    None => ProblemError::new(format!(
                        "the problem file is not valid at line {l}, column {c}: {msg}"
                    )),
                }
            }
            None => ProblemError::new(format!("the problem file is not valid: {msg}")),
        }
    })?;
    let ctx = Ctx;
    let n_sys = [
        raw.chain.is_some(),
        raw.top.is_some(),
        raw.satellite.is_some(),
        raw.potential.is_some(),
        raw.named.is_some(),
    ]
    .iter()
    .filter(|b| **b)
    .count();
    if n_sys != 1 {
        return Err(ProblemError::new(format!(
            "a problem file must contain exactly one of the tables [chain], [top], \
                 [satellite], [potential] or [named]; this one has {n_sys}"
        )));
    }
    let system = if let Some(c) = &raw.chain {
        load_chain(&ctx, c)?
    } else if let Some(t) = &raw.top {
        load_top(&ctx, t)?
    } else if let Some(p) = &raw.potential {
        System::Potential(super::potential::load(p)?)
    } else if let Some(t) = &raw.named {
        load_named(t)?
    } else {
        load_satellite(&ctx, raw.satellite.as_ref().expect("counted above"))?
    };
    Ok(Problem {
        title: raw.title.clone(),
        system,
        integrate: raw.integrate.clone(),
    })
}

fn matrices(
    ctx: &Ctx,
    field: &str,
    m: &RawMatrices,
    n: usize,
    d: usize,
) -> Result<Vec<nalgebra::DMatrix<Complex64>>, ProblemError> {
    match (m, n) {
        (RawMatrices::One(a), 1) => Ok(vec![ctx.cmatrix(field, a, Some(d))?]),
        (RawMatrices::Many(v), _) if v.len() == n && n > 1 => v
            .iter()
            .enumerate()
            .map(|(k, a)| ctx.cmatrix(&format!("{field}[{}]", k + 1), a, Some(d)))
            .collect(),
        (RawMatrices::One(_), _) => Err(ctx.err(
            field,
            format!("the period is {n}, so {field} must be a list of {n} matrices"),
        )),
        (RawMatrices::Many(v), _) => Err(ctx.err(
            field,
            format!(
                "expected {} for period {n}, found a list of {} matrices",
                if n == 1 {
                    "one matrix".to_string()
                } else {
                    format!("{n} matrices")
                },
                v.len()
            ),
        )),
    }
}

fn load_chain(ctx: &Ctx, c: &RawChain) -> Result<System, ProblemError> {
    let cm = ctx.cmatrix("chain.C", &c.c, None)?;
    let d = cm.nrows();
    let alpha = match &c.alpha {
        Some(e) => ctx.complex("chain.alpha", e)?,
        None => Complex64::new(0.0, 0.0),
    };
    let period = match &c.period {
        None => 1,
        Some(toml::Value::Integer(p)) if *p >= 1 => *p,
        Some(v) => {
            return Err(ctx.err(
                "chain.period",
                format!("must be a positive odd integer, found {v}"),
            ))
        }
    };
    let d_max = crate::limits::MAX_SYSTEM_DIM;
    if (period as u128) * (d as u128) > d_max as u128 {
        return Err(ctx.err(
            "chain.period",
            format!(
                "a period-{period} chain of {d}×{d} matrices is a block chain of dimension \
                 {}, above the limit {d_max} (the cost of a step grows as the cube of the \
                 dimension)",
                (period as u128) * (d as u128)
            ),
        ));
    }
    let n = period as usize;
    let fs = matrices(ctx, "chain.F", &c.f, n, d)?;
    let bs = matrices(ctx, "chain.B", &c.b, n, d)?;
    if n == 1 {
        let chain = Chain::new(cm, alpha).map_err(|e| ctx.err("chain.C", e))?;
        Ok(System::Chain(
            chain,
            ChainState {
                f: fs[0].clone(),
                b: bs[0].clone(),
            },
        ))
    } else {
        let chain = PeriodicChain::new(cm, alpha, n).map_err(|e| {
            let field = if matches!(e, crate::chain::ChainError::EvenPeriod(_)) {
                "chain.period"
            } else {
                "chain.C"
            };
            ctx.err(field, e)
        })?;
        Ok(System::Periodic(chain, fs, bs))
    }
}

fn load_top(ctx: &Ctx, t: &RawTop) -> Result<System, ProblemError> {
    let j = ctx.real_vec("top.J", &t.j, None)?;
    if j.is_empty() {
        return Err(ctx.err("top.J", "J must list the d diagonal entries of J, d ≥ 1"));
    }
    let d = j.len();
    let d_max = crate::limits::MAX_SYSTEM_DIM;
    if d > d_max {
        return Err(ctx.err(
            "top.J",
            format!(
                "the top has dimension d = {d}, above the limit {d_max} (a step costs d³ and \
                 the invariants tr Pᵏ, k ≤ d, d⁴ operations and overflow near d = 200)"
            ),
        ));
    }
    let with_frame = t.frame || t.g.is_some();
    let top = Top::new(j, with_frame).map_err(|e| ctx.err("top.J", e))?;
    let omega = ctx.rmatrix("top.Omega", &t.omega, d)?;
    let p = ctx.rmatrix("top.P", &t.p, d)?;
    let g = match &t.g {
        Some(g) => Some(ctx.rmatrix("top.g", g, d)?),
        None if with_frame => Some(nalgebra::DMatrix::identity(d, d)),
        None => None,
    };
    let state = TopState { omega, p, g };
    top.check_state(&state).map_err(|e| {
        let field = match e {
            crate::top::TopError::NotSkew { .. } => "top.Omega",
            crate::top::TopError::NotSymmetric { .. } => "top.P",
            crate::top::TopError::NotRotation { .. } => "top.g",
            _ => "top",
        };
        ctx.err(field, e)
    })?;
    Ok(System::Top(top, state))
}

fn load_satellite(ctx: &Ctx, s: &RawSatellite) -> Result<System, ProblemError> {
    let j = ctx.real_vec("satellite.J", &s.j, Some(3))?;
    let omega = ctx.real_vec("satellite.omega", &s.omega, Some(3))?;
    let g = match &s.g {
        Some(e) => ctx.real("satellite.G", e)?,
        None => 1.0,
    };
    if s.masses.is_empty() {
        return Err(ctx.err(
            "satellite.masses",
            "give the attracting body as at least one point mass, e.g. \
             masses = [{ m = 1.0, position = [0, 0, 10] }]",
        ));
    }
    let mut pms = Vec::new();
    for (a, m) in s.masses.iter().enumerate() {
        let field = format!("satellite.masses[{}]", a + 1);
        let mass = ctx.real(&format!("{field}.m"), &m.m)?;
        let pos = ctx.real_vec(&format!("{field}.position"), &m.position, Some(3))?;
        pms.push(PointMass {
            mass,
            position: [pos[0], pos[1], pos[2]],
        });
    }
    let (sat, p) = Satellite::from_point_masses([j[0], j[1], j[2]], g, &pms).map_err(|e| {
        let field = match e {
            crate::satellite::SatelliteError::AtCentre(_) => "satellite.masses",
            _ => "satellite.J",
        };
        ctx.err(field, e)
    })?;
    Ok(System::Satellite(
        sat,
        SatelliteState {
            omega: [omega[0], omega[1], omega[2]],
            p,
        },
    ))
}

/// A `[named]` table: `name` and numeric parameters of a problem of `crate::exact`.
fn load_named(t: &toml::Table) -> Result<System, ProblemError> {
    let name = t.get("name").and_then(|v| v.as_str()).ok_or_else(|| {
        ProblemError::field(
            "named.name",
            "give the name of a problem, e.g. name = \"top2d\" (`dressing examples` lists them)",
        )
    })?;
    let prob = crate::exact::find(name).ok_or_else(|| {
        let names: Vec<&str> = crate::exact::all().iter().map(|p| p.name).collect();
        ProblemError::field(
            "named.name",
            format!(
                "there is no named problem \"{name}\"; the named problems are {}",
                names.join(", ")
            ),
        )
    })?;
    let mut params = std::collections::BTreeMap::new();
    for (k, v) in t {
        if k == "name" {
            continue;
        }
        if !prob.params.iter().any(|p| p.name == k) {
            let names: Vec<&str> = prob.params.iter().map(|p| p.name).collect();
            return Err(ProblemError::field(
                &format!("named.{k}"),
                format!(
                    "\"{name}\" has no parameter `{k}`; its parameters are {}",
                    names.join(", ")
                ),
            ));
        }
        let x = match v {
            toml::Value::Integer(i) => *i as f64,
            toml::Value::Float(f) => *f,
            _ => {
                return Err(ProblemError::field(
                    &format!("named.{k}"),
                    "must be a number",
                ))
            }
        };
        if !x.is_finite() {
            return Err(ProblemError::field(
                &format!("named.{k}"),
                "is not a finite number",
            ));
        }
        params.insert(k.clone(), x);
    }
    let sys = (prob.build)(&params).map_err(|e| ProblemError::field("named", e))?;
    Ok(match sys {
        crate::exact::NamedSystem::Chain(c, s) => System::Chain(c, s),
        crate::exact::NamedSystem::Top(t, s) => System::Top(t, s),
        crate::exact::NamedSystem::Potential(p) => System::Potential(PotentialSpec {
            potential: p,
            description: format!("{} {}: {}", prob.name, prob.label, prob.summary),
            oscillator: None,
        }),
    })
}

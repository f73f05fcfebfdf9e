//! The `[potential]` table: a named closed form of the paper, or a user-written potential.
//!
//! ```toml
//! [potential]
//! name = "pseudo-mathieu"      # (A): U = A [[cos 2x, sin 2x], [sin 2x, -cos 2x]]
//! A = 3
//! ```
//! ```toml
//! [potential]
//! name = "exotic-oscillator"   # (pot2) with alpha, k, gamma and phase = omega1 - omega0
//! alpha = 1
//! k = 0.5
//! gamma = 0.05
//! ```
//! ```toml
//! [potential]                  # expressions in x; other numeric keys are parameters
//! U = [["a*cos(2*x)", "a*sin(2*x)"], ["a*sin(2*x)", "-a*cos(2*x)"]]
//! period = "pi"
//! a = 1.5
//! ```
//! ```toml
//! [potential]                  # a complex potential: U + i U_imag (here e^{ix})
//! U = [["cos(x)"]]
//! U_imag = [["sin(x)"]]
//! period = "2*pi"
//! ```

use super::expr::ExprPotential;
use super::ProblemError;
use crate::spectral::potential::{ExoticOscillator, PseudoMathieu};
use crate::spectral::Potential;
use crate::system::PotentialSpec;
use std::collections::BTreeMap;
use std::sync::Arc;

/// A parameter for a description: as written for ordinary sizes, in scientific notation
/// for tiny or huge ones (no runs of zeros).
fn param(v: f64) -> String {
    if v == 0.0 || (1e-4..1e9).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// The largest magnitude of a parameter of the exotic oscillator (and 1/it the smallest α).
const OSCILLATOR_RANGE: f64 = 1e50;

fn number(key: &str, v: &toml::Value) -> Result<f64, ProblemError> {
    let x = match v {
        toml::Value::Integer(i) => *i as f64,
        toml::Value::Float(f) => *f,
        _ => {
            return Err(ProblemError::field(
                &format!("potential.{key}"),
                format!("must be a number, found {}", v.type_str()),
            ))
        }
    };
    if !x.is_finite() {
        return Err(ProblemError::field(
            &format!("potential.{key}"),
            "is not a finite number",
        ));
    }
    Ok(x)
}

fn named_params(
    t: &toml::Table,
    allowed: &[(&str, Option<f64>)],
) -> Result<BTreeMap<String, f64>, ProblemError> {
    let mut out = BTreeMap::new();
    for (k, v) in t {
        if k == "name" {
            continue;
        }
        if !allowed.iter().any(|(a, _)| a == k) {
            let names: Vec<&str> = allowed.iter().map(|(a, _)| *a).collect();
            return Err(ProblemError::field(
                &format!("potential.{k}"),
                format!(
                    "unknown parameter; this potential takes {}",
                    names.join(", ")
                ),
            ));
        }
        out.insert(k.clone(), number(k, v)?);
    }
    for (a, default) in allowed {
        if !out.contains_key(*a) {
            match default {
                Some(v) => {
                    out.insert(a.to_string(), *v);
                }
                None => {
                    return Err(ProblemError::field(
                        &format!("potential.{a}"),
                        "is required for this potential",
                    ))
                }
            }
        }
    }
    Ok(out)
}

/// The array of rows of expression strings (or numbers) under `key` (`U`, or `U_imag` for
/// the imaginary parts), if present.
fn expression_rows(t: &toml::Table, key: &str) -> Result<Option<Vec<Vec<String>>>, ProblemError> {
    let Some(u) = t.get(key) else {
        return Ok(None);
    };
    let rows = u.as_array().ok_or_else(|| {
        ProblemError::field(&format!("potential.{key}"), "must be an array of rows")
    })?;
    rows.iter()
        .enumerate()
        .map(|(i, r)| {
            r.as_array()
                .ok_or_else(|| {
                    ProblemError::field(&format!("potential.{key}[{}]", i + 1), "must be an array")
                })?
                .iter()
                .enumerate()
                .map(|(j, e)| match e {
                    toml::Value::String(s) => Ok(s.clone()),
                    // numbers as the decimals the expression parser reads (the shortest
                    // that read back as the same double), in parentheses for a sign
                    toml::Value::Integer(v) => Ok(format!("({v})")),
                    toml::Value::Float(v) if v.is_finite() => Ok(format!("({v})")),
                    _ => Err(ProblemError::field(
                        &format!("potential.{key}[{}][{}]", i + 1, j + 1),
                        "must be an expression string or a number",
                    )),
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
}

/// Read `[potential.table]`: `x_start`, `step`, optional `periodic = true`, and `U` as a list of
/// matrices (rows of numbers or complex strings), the samples at `x_start + k·step`.
fn load_table(t: &toml::Table) -> Result<PotentialSpec, ProblemError> {
    let ctx = super::schema::Ctx;
    for k in t.keys() {
        if !["x_start", "step", "periodic", "U"].contains(&k.as_str()) {
            return Err(ProblemError::field(
                &format!("potential.table.{k}"),
                "unknown key; a table has x_start, step, periodic and U",
            ));
        }
    }
    let x_start = match t.get("x_start") {
        Some(v) => number("table.x_start", v)?,
        None => 0.0,
    };
    let step = number(
        "table.step",
        t.get("step")
            .ok_or_else(|| ProblemError::field("potential.table.step", "is required"))?,
    )?;
    let periodic = match t.get("periodic") {
        Some(toml::Value::Boolean(b)) => *b,
        None => false,
        Some(_) => {
            return Err(ProblemError::field(
                "potential.table.periodic",
                "must be true or false",
            ))
        }
    };
    let raw: Vec<super::schema::RawMatrix> = t
        .get("U")
        .cloned()
        .ok_or_else(|| ProblemError::field("potential.table.U", "is required"))?
        .try_into()
        .map_err(|e| {
            ProblemError::field(
                "potential.table.U",
                format!(
                    "must be a list of matrices (arrays of rows): {}",
                    super::load::plain_message(e.message())
                ),
            )
        })?;
    let mut samples = Vec::with_capacity(raw.len());
    let mut d = None;
    for (k, m) in raw.iter().enumerate() {
        let mm = ctx.cmatrix(&format!("potential.table.U[{}]", k + 1), m, d)?;
        d = Some(mm.nrows());
        samples.push(mm);
    }
    let n = samples.len();
    let tab = crate::spectral::potential::Tabulated::new(x_start, step, periodic, samples)
        .map_err(|e| ProblemError::field("potential.table", e))?;
    Ok(PotentialSpec {
        description: format!(
            "tabulated potential, {n} samples, step {}{}",
            param(step),
            if periodic {
                format!(", period {}", param(step * n as f64))
            } else {
                String::new()
            }
        ),
        potential: Arc::new(tab),
        oscillator: None,
    })
}

/// Read a `[potential]` table.
pub fn load(t: &toml::Table) -> Result<PotentialSpec, ProblemError> {
    if let Some(tab) = t.get("table") {
        let tab = tab
            .as_table()
            .ok_or_else(|| ProblemError::field("potential.table", "must be a table"))?;
        if t.len() > 1 {
            return Err(ProblemError::field(
                "potential",
                "a [potential] with a table has no other keys",
            ));
        }
        return load_table(tab);
    }
    if let Some(name) = t.get("name") {
        let name = name
            .as_str()
            .ok_or_else(|| ProblemError::field("potential.name", "must be a string"))?;
        return match name {
            "pseudo-mathieu" => {
                let p = named_params(t, &[("A", Some(1.0))])?;
                let a = p["A"];
                Ok(PotentialSpec {
                    potential: Arc::new(PseudoMathieu { a }),
                    description: format!("pseudo-Mathieu potential (A), A = {}", param(a)),
                    oscillator: None,
                })
            }
            "exotic-oscillator" => {
                let p = named_params(
                    t,
                    &[
                        ("alpha", None),
                        ("k", None),
                        ("gamma", Some(0.0)),
                        ("phase", Some(0.0)),
                    ],
                )?;
                let (alpha, k, gamma, phase) = (p["alpha"], p["k"], p["gamma"], p["phase"]);
                if alpha <= 0.0 {
                    return Err(ProblemError::field("potential.alpha", "must be positive"));
                }
                // the levels 2nα and the matrices of the rotated frame hold squares and
                // products of the parameters: beyond 1e50 (or an α below 1e-50) they leave
                // the range of double precision
                for (key, v) in [("alpha", alpha), ("k", k), ("gamma", gamma)] {
                    let tiny = key == "alpha" && v < OSCILLATOR_RANGE.recip();
                    if v.abs() > OSCILLATOR_RANGE || tiny {
                        return Err(ProblemError::field(
                            &format!("potential.{key}"),
                            format!(
                                "{key} = {v:e} is outside the range the oscillator is computed \
                                 in (|{key}| ≤ {OSCILLATOR_RANGE:e}{}): its matrices hold \
                                 squares and products of the parameters",
                                if key == "alpha" {
                                    ", alpha ≥ 1e-50"
                                } else {
                                    ""
                                }
                            ),
                        ));
                    }
                }
                let omega0 = (gamma / alpha).atan();
                if omega0.abs() >= std::f64::consts::FRAC_PI_2 {
                    return Err(ProblemError::field(
                        "potential.gamma",
                        format!(
                            "gamma/alpha = {:e} is too large: the rotation angle atan(gamma/alpha) \
                             of (pot2) rounds to π/2, where the oscillator is not confining",
                            gamma / alpha
                        ),
                    ));
                }
                let osc = ExoticOscillator {
                    alpha,
                    k,
                    omega0,
                    omega1: omega0 + phase,
                };
                Ok(PotentialSpec {
                    potential: Arc::new(osc),
                    description: format!(
                        "exotic oscillator (pot2), alpha = {}, k = {}, gamma = {}, \
                         omega1 - omega0 = {}",
                        param(alpha),
                        param(k),
                        param(gamma),
                        param(phase)
                    ),
                    oscillator: Some(osc),
                })
            }
            other => Err(ProblemError::field(
                "potential.name",
                format!(
                    "unknown potential \"{other}\"; the named potentials are pseudo-mathieu and \
                     exotic-oscillator (or give U as expressions)"
                ),
            )),
        };
    }
    let rows = expression_rows(t, "U")?.ok_or_else(|| {
        ProblemError::field(
            "potential.U",
            "give either name = \"...\" or U as an array of rows of expressions in x",
        )
    })?;
    let rows_imag = expression_rows(t, "U_imag")?;
    let mut params = BTreeMap::new();
    for (k, v) in t {
        if k == "U" || k == "U_imag" || k == "period" {
            continue;
        }
        if super::expr::RESERVED_NAMES.contains(&k.as_str()) {
            return Err(ProblemError::field(
                &format!("potential.{k}"),
                format!(
                    "`{k}` cannot be a parameter: it is {} of the expressions; give the \
                     parameter another name",
                    match k.as_str() {
                        "x" => "the variable",
                        "pi" | "PI" | "π" | "e" | "E" => "a constant",
                        _ => "a function",
                    }
                ),
            ));
        }
        params.insert(
            k.clone(),
            number(k, v).map_err(|_| {
                ProblemError::field(
                    &format!("potential.{k}"),
                    "unknown key: besides U, U_imag and period, the keys of [potential] are \
                 numeric parameters of the expressions",
                )
            })?,
        );
    }
    let mut period_used = std::collections::BTreeSet::new();
    let period = match t.get("period") {
        None => None,
        Some(toml::Value::String(s)) => {
            let e = ExprPotential::parse(&[vec![s.clone()]], None, &params, None).map_err(|e| {
                ProblemError {
                    field: Some("potential.period".into()),
                    ..e
                }
            })?;
            if e.uses_x() {
                return Err(ProblemError::field(
                    "potential.period",
                    format!(
                        "\"{s}\" depends on x; the period is a constant (e.g. \"pi\", \"2*pi/k\")"
                    ),
                ));
            }
            period_used.extend(e.parameters_used().iter().cloned());
            Some(e.eval(0.0)[(0, 0)].re)
        }
        Some(v) => Some(number("period", v)?),
    };
    if let Some(p) = period {
        if !(p.is_finite() && p > 0.0) {
            return Err(ProblemError::field(
                "potential.period",
                format!("must be positive, found {p}"),
            ));
        }
    }
    if let Some(p) = period {
        crate::spectral::potential::check_period_range(p)
            .map_err(|e| ProblemError::field("potential.period", e))?;
    }
    let pot = ExprPotential::parse(&rows, rows_imag.as_deref(), &params, period)?;
    // a parameter no expression uses is a misspelt key (`peroid = 3`) or a forgotten term
    if let Some(k) = params
        .keys()
        .find(|k| !pot.parameters_used().contains(*k) && !period_used.contains(*k))
    {
        return Err(ProblemError::field(
            &format!("potential.{k}"),
            format!(
                "the parameter `{k}` is not used by any expression of U{} or the period; \
                 remove it or check its spelling (the keys of [potential] are U, U_imag, \
                 period and the parameters)",
                if rows_imag.is_some() { ", U_imag" } else { "" }
            ),
        ));
    }
    let d = pot.dim();
    let d_max = crate::limits::MAX_POTENTIAL_DIM;
    if d > d_max {
        return Err(ProblemError::field(
            "potential.U",
            format!(
                "{}",
                crate::spectral::potential::DimensionError { d, limit: d_max }
            ),
        ));
    }
    // a period that does not fit the potential describes an operator that does not exist
    crate::spectral::potential::check_period(&pot)
        .map_err(|e| ProblemError::field("potential.period", e))?;
    let kind = if pot.is_real() { "" } else { "complex " };
    Ok(PotentialSpec {
        description: format!(
            "user-written {kind}{d}×{d} potential{}",
            period
                .map(|p| format!(", period {}", param(p)))
                .unwrap_or_default()
        ),
        potential: Arc::new(pot),
        oscillator: None,
    })
}

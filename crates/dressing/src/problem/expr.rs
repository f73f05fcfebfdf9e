//! User-written potentials: a `[potential]` table with `U` as rows of expression strings in
//! `x` (parsed by the `exmex` crate), optionally `U_imag` with the imaginary parts, numeric
//! parameters defined in the same table, and an optional `period`.

use super::ProblemError;
use crate::linalg::CMat;
use crate::spectral::Potential;
use exmex::prelude::*;
use num_complex::Complex64;
use std::collections::BTreeMap;

/// One parsed entry: the expression and, for each of its variables, where its value comes
/// from (x, or a parameter value).
struct Entry {
    expr: FlatEx<f64>,
    /// For each variable of `expr` (in exmex's order): None for x, Some(value) for parameters.
    vars: Vec<Option<f64>>,
}

/// Give unary minus the usual mathematical precedence (below `^`): exmex binds a unary
/// operator tighter than `^`, so `-x^2` would mean (−x)². A minus at the start or after
/// `(`, `,` or a binary operator other than `^` becomes `(0-1)*`; after `^` it is left
/// alone, so `2^-x` keeps meaning 2^(−x).
pub fn fix_unary_minus(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 8);
    let mut prev: Option<char> = None;
    for ch in s.chars() {
        if ch == '-' && matches!(prev, None | Some('(' | ',' | '+' | '-' | '*' | '/')) {
            out.push_str("(0-1)*");
            prev = Some('*');
            continue;
        }
        out.push(ch);
        if !ch.is_whitespace() {
            prev = Some(ch);
        }
    }
    out
}

/// Write every number literal of an expression as a plain decimal, the form the expression
/// parser reads: `1e3` becomes `1000`, `1.5e-3` becomes `0.0015` (Rust's shortest decimal
/// that reads back as the same double, so no digit is lost). A literal starts at a digit or
/// a point that does not continue a name (`x2e3` is a name).
pub fn plain_literals(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = String::with_capacity(s.len());
    let mut k = 0;
    while k < b.len() {
        let c = b[k];
        let continues_name =
            k > 0 && (b[k - 1].is_ascii_alphanumeric() || b[k - 1] == b'_' || b[k - 1] >= 0x80);
        let starts_number =
            c.is_ascii_digit() || (c == b'.' && k + 1 < b.len() && b[k + 1].is_ascii_digit());
        if !starts_number || continues_name {
            // copy one character (whole, for non-ASCII ones)
            let ch = s[k..].chars().next().expect("k is on a character boundary");
            out.push(ch);
            k += ch.len_utf8();
            continue;
        }
        let start = k;
        while k < b.len() && (b[k].is_ascii_digit() || b[k] == b'.') {
            k += 1;
        }
        // an exponent: e or E, an optional sign, digits
        if k < b.len() && (b[k] == b'e' || b[k] == b'E') {
            let mut j = k + 1;
            if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
                j += 1;
            }
            if j < b.len() && b[j].is_ascii_digit() {
                while j < b.len() && b[j].is_ascii_digit() {
                    j += 1;
                }
                k = j;
            }
        }
        let lit = &s[start..k];
        match lit.parse::<f64>() {
            Ok(v) if v.is_finite() && lit.contains(['e', 'E']) => out.push_str(&format!("{v}")),
            _ => out.push_str(lit),
        }
    }
    out
}

/// The names an expression may not give a parameter: the variable, the constant and the
/// functions of the expression language.
pub const RESERVED_NAMES: &[&str] = &[
    "x", "pi", "PI", "π", "e", "E", "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh",
    "tanh", "asinh", "acosh", "atanh", "exp", "log", "ln", "log2", "log10", "sqrt", "cbrt", "abs",
    "signum", "floor", "ceil", "round", "trunc", "fract", "min", "max", "if",
];

/// A parse failure of the expression parser in the user's words: what the text is and
/// what an expression may contain (the parser's own messages talk of its internals).
fn parse_failure(text: &str, internal: &str) -> String {
    let depth = text.chars().fold(0i64, |d, c| match c {
        '(' => d + 1,
        ')' => d - 1,
        _ => d,
    });
    let trimmed = text.trim_end();
    let what = if depth != 0 || internal.contains("parenthes") {
        "its parentheses do not match".to_string()
    } else if trimmed.is_empty() {
        "it is empty".to_string()
    } else if trimmed.ends_with(['+', '-', '*', '/', '^']) {
        "it ends with an operator".to_string()
    } else if internal.contains("binary operator") {
        "two operators stand next to each other".to_string()
    } else {
        "it is not a formula the parser can read".to_string()
    };
    format!(
        "\"{text}\" is not a valid expression: {what}; an expression is built from numbers \
         (1.5, 2e-3), x, pi, the parameters of [potential], + - * / ^, parentheses and \
         functions such as sin, cos, exp, sqrt, e.g. \"1.5*cos(2*x) + 0.3\""
    )
}

/// A potential given by expressions.
pub struct ExprPotential {
    d: usize,
    entries: Vec<Entry>,
    /// The imaginary parts (`U_imag`), if given and not identically zero.
    entries_imag: Option<Vec<Entry>>,
    period: Option<f64>,
    symmetric: bool,
    /// The parameters the expressions use.
    used: std::collections::BTreeSet<String>,
    /// Whether some expression uses x.
    uses_x: bool,
}

impl ExprPotential {
    /// Parse the rows of `U` (and of `U_imag`, the imaginary parts, if given) with the
    /// parameters; `file` and the field name errors.
    pub fn parse(
        rows: &[Vec<String>],
        rows_imag: Option<&[Vec<String>]>,
        params: &BTreeMap<String, f64>,
        period: Option<f64>,
    ) -> Result<Self, ProblemError> {
        let d = rows.len();
        let mut used = std::collections::BTreeSet::new();
        let entries = parse_entries("U", rows, d, params, &mut used)?;
        let entries_imag = rows_imag
            .map(|r| parse_entries("U_imag", r, d, params, &mut used))
            .transpose()?;
        let uses_x = used.remove("x");
        let mut pot = ExprPotential {
            d,
            entries,
            entries_imag,
            period,
            symmetric: false,
            used,
            uses_x,
        };
        // check finiteness and symmetry on a grid (over one period, or on [−10, 10])
        let span = period.unwrap_or(20.0);
        let x0 = if period.is_some() { 0.0 } else { -10.0 };
        let mut sym = true;
        let mut imag_zero = true;
        for k in 0..=256 {
            let x = x0 + span * k as f64 / 256.0;
            for (key, imag) in [("U", false), ("U_imag", true)] {
                if imag && pot.entries_imag.is_none() {
                    continue;
                }
                for i in 0..d {
                    for j in 0..d {
                        let v = pot.entry(imag, i, j, x);
                        if !v.is_finite() {
                            return Err(ProblemError::field(
                                &format!("potential.{key}[{}][{}]", i + 1, j + 1),
                                format!("the expression is not finite at x = {x} (value {v})"),
                            ));
                        }
                        if imag && v != 0.0 {
                            imag_zero = false;
                        }
                        if j > i {
                            let w = pot.entry(imag, j, i, x);
                            if (v - w).abs() > 1e-14 * (v.abs() + w.abs()) {
                                sym = false;
                            }
                        }
                    }
                }
            }
        }
        pot.symmetric = sym;
        if imag_zero {
            pot.entries_imag = None;
        }
        Ok(pot)
    }

    /// The parameters of `[potential]` that the expressions use.
    pub fn parameters_used(&self) -> &std::collections::BTreeSet<String> {
        &self.used
    }

    /// Whether an expression depends on x.
    pub fn uses_x(&self) -> bool {
        self.uses_x
    }

    fn entry(&self, imag: bool, i: usize, j: usize, x: f64) -> f64 {
        let entries = if imag {
            match &self.entries_imag {
                Some(e) => e,
                None => return 0.0,
            }
        } else {
            &self.entries
        };
        let e = &entries[i * self.d + j];
        let vals: Vec<f64> = e.vars.iter().map(|v| v.unwrap_or(x)).collect();
        e.expr.eval(&vals).unwrap_or(f64::NAN)
    }
}

/// Parse the d×d expressions of `U` or `U_imag`.
fn parse_entries(
    key: &str,
    rows: &[Vec<String>],
    d: usize,
    params: &BTreeMap<String, f64>,
    used: &mut std::collections::BTreeSet<String>,
) -> Result<Vec<Entry>, ProblemError> {
    if rows.is_empty() {
        return Err(ProblemError::field(
            &format!("potential.{key}"),
            format!("{key} is empty; write it as an array of rows"),
        ));
    }
    if rows.len() != d {
        return Err(ProblemError::field(
            &format!("potential.{key}"),
            format!("{key} has {} rows but U has {d}", rows.len()),
        ));
    }
    let mut entries = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        if r.len() != d {
            return Err(ProblemError::field(
                &format!("potential.{key}"),
                format!(
                    "{key} must be square: it has {d} rows but row {} has {} entries",
                    i + 1,
                    r.len()
                ),
            ));
        }
        for (j, text) in r.iter().enumerate() {
            let field = format!("potential.{key}[{}][{}]", i + 1, j + 1);
            let expr = exmex::parse::<f64>(&fix_unary_minus(&plain_literals(text)))
                .map_err(|e| ProblemError::field(&field, parse_failure(text, &e.to_string())))?;
            let mut vars = Vec::new();
            for v in expr.var_names() {
                used.insert(v.to_string());
                if v == "x" {
                    vars.push(None);
                } else if let Some(val) = params.get(v) {
                    vars.push(Some(*val));
                } else if v == "pi" {
                    vars.push(Some(std::f64::consts::PI));
                } else {
                    return Err(ProblemError::field(
                        &field,
                        format!(
                            "\"{text}\" uses `{v}`, which is neither x nor a parameter of \
                             [potential]; define it there, e.g. {v} = 1.0"
                        ),
                    ));
                }
            }
            entries.push(Entry { expr, vars });
        }
    }
    Ok(entries)
}

impl Potential for ExprPotential {
    fn dim(&self) -> usize {
        self.d
    }
    fn eval_into(&self, x: f64, out: &mut CMat) {
        for i in 0..self.d {
            for j in 0..self.d {
                out[(i, j)] = Complex64::new(self.entry(false, i, j, x), self.entry(true, i, j, x));
            }
        }
    }
    fn period(&self) -> Option<f64> {
        self.period
    }
    fn is_real(&self) -> bool {
        self.entries_imag.is_none()
    }
    fn is_symmetric(&self) -> bool {
        self.symmetric
    }
}

#[cfg(test)]
mod tests {
    use super::fix_unary_minus;
    use exmex::prelude::*;

    fn eval(s: &str, x: f64) -> f64 {
        let e = exmex::parse::<f64>(&fix_unary_minus(s)).unwrap();
        let vals: Vec<f64> = e.var_names().iter().map(|_| x).collect();
        e.eval(&vals).unwrap()
    }

    #[test]
    fn unary_minus_has_mathematical_precedence() {
        assert_eq!(eval("-x^2", 2.0), -4.0);
        assert_eq!(eval("exp(-x^2)", 3.0), (-9.0f64).exp());
        assert_eq!(eval("2^-x", 1.0), 0.5);
        assert_eq!(eval("3*-x", 2.0), -6.0);
        assert_eq!(eval("1 - -x", 2.0), 3.0);
        assert_eq!(eval("x - 1 - 1", 5.0), 3.0);
        assert_eq!(eval("x / 2 * 4", 1.0), 2.0);
        assert_eq!(eval("-(x + 1)", 1.0), -2.0);
    }

    #[test]
    fn scientific_literals_become_plain_decimals() {
        use super::plain_literals;
        assert_eq!(plain_literals("1e3*cos(2*x)"), "1000*cos(2*x)");
        assert_eq!(plain_literals("1.5e0"), "1.5");
        assert_eq!(plain_literals("2.5E-3 + x2e3"), "0.0025 + x2e3");
        assert_eq!(plain_literals("3e+2-1e-2"), "300-0.01");
        // the decimal reads back as the same double
        let v: f64 = plain_literals("1.2345678901234567e-300").parse().unwrap();
        assert_eq!(v, 1.2345678901234567e-300);
        assert_eq!(eval(&plain_literals("1e3*x^2"), 2.0), 4000.0);
        assert_eq!(eval(&plain_literals("x*1e-1"), 3.0), 3.0 * 0.1);
    }
}

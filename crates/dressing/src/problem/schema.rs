//! Problem files: TOML with one system table (`[chain]`, `[top]` or `[satellite]`) and an
//! optional `[integrate]` table. Unknown keys are refused (`deny_unknown_fields`).
//!
//! Matrices are arrays of rows; an entry is a number or a string such as `"1.5-0.2i"`.

use super::ProblemError;
use num_complex::Complex64;
use serde::Deserialize;

/// A matrix entry as written: a TOML number or a complex-number string.
#[derive(Debug, Clone)]
pub enum Entry {
    /// A TOML integer.
    Int(i64),
    /// A TOML float.
    Float(f64),
    /// A string such as "1.5-0.2i", "2i", "-i", "3".
    Text(String),
}

/// What an entry of a matrix or a vector must be, in the words of the error messages.
const ENTRY_EXPECTED: &str =
    "a number or a complex number written as a string such as \"1.5-0.2i\"";

impl<'de> Deserialize<'de> for Entry {
    fn deserialize<D: serde::Deserializer<'de>>(de: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Entry;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(ENTRY_EXPECTED)
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Entry, E> {
                Ok(Entry::Int(v))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Entry, E> {
                Ok(i64::try_from(v).map_or(Entry::Float(v as f64), Entry::Int))
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Entry, E> {
                Ok(Entry::Float(v))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Entry, E> {
                Ok(Entry::Text(v.to_string()))
            }
        }
        de.deserialize_any(V)
    }
}

/// A matrix as arrays of rows.
pub type RawMatrix = Vec<Vec<Entry>>;

/// F and B of a chain: one matrix, or a list of N matrices for the period-N chain.
#[derive(Debug, Clone)]
pub enum RawMatrices {
    /// A single matrix (period one).
    One(RawMatrix),
    /// N matrices (period N).
    Many(Vec<RawMatrix>),
}

impl<'de> Deserialize<'de> for RawMatrices {
    /// A matrix (an array of rows) or a list of matrices, told apart by the depth of the
    /// first entry; anything else is refused with what is expected.
    fn deserialize<D: serde::Deserializer<'de>>(de: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let v = toml::Value::deserialize(de)?;
        let expected = "must be a matrix (an array of rows of numbers, e.g. [[1, 0], [0, 1]]) \
                        or, for a period N > 1, a list of N such matrices";
        let depth = {
            let mut d = 0;
            let mut cur = &v;
            while let Some(first) = cur.as_array().and_then(|a| a.first()) {
                d += 1;
                cur = first;
            }
            if cur.is_array() {
                d += 1;
            }
            d
        };
        let bad = || D::Error::custom(expected);
        match depth {
            2 => v.try_into().map(RawMatrices::One).map_err(|_| bad()),
            3 => v.try_into().map(RawMatrices::Many).map_err(|_| bad()),
            _ => Err(bad()),
        }
    }
}

/// The `[chain]` table: (fbtop), or (fbx) with (perN) when `period` > 1.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawChain {
    /// The matrix C of (fbtop).
    #[serde(rename = "C")]
    pub c: RawMatrix,
    /// α (number or complex string), default 0.
    #[serde(default)]
    pub alpha: Option<Entry>,
    /// Initial F (or N of them).
    #[serde(rename = "F")]
    pub f: RawMatrices,
    /// Initial B (or N of them).
    #[serde(rename = "B")]
    pub b: RawMatrices,
    /// Period N of (perN); default 1 (read as any TOML value, so that a wrong one is
    /// reported with what is expected).
    #[serde(default)]
    pub period: Option<toml::Value>,
}

/// The `[top]` table: (Bog2).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTop {
    /// Diagonal of J.
    #[serde(rename = "J")]
    pub j: Vec<Entry>,
    /// Initial Ω (skew).
    #[serde(rename = "Omega")]
    pub omega: RawMatrix,
    /// Initial P (symmetric).
    #[serde(rename = "P")]
    pub p: RawMatrix,
    /// Carry the body frame g (starting at the identity unless `g` is given).
    #[serde(default)]
    pub frame: bool,
    /// Initial body frame.
    #[serde(default)]
    pub g: Option<RawMatrix>,
}

/// A point mass of the attracting body.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMass {
    /// Mass.
    pub m: Entry,
    /// Position relative to the satellite's centre of mass (body frame, initial time).
    pub position: Vec<Entry>,
}

/// The `[satellite]` table: (Bel).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSatellite {
    /// Diagonal of J_ij = ∫ρ x_i x_j (3 entries).
    #[serde(rename = "J")]
    pub j: Vec<Entry>,
    /// Initial angular velocity ω.
    pub omega: Vec<Entry>,
    /// Gravitational constant γ of (Bel); default 1.
    #[serde(rename = "G", default)]
    pub g: Option<Entry>,
    /// The attracting body as point masses.
    #[serde(default)]
    pub masses: Vec<RawMass>,
}

/// The whole file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawProblem {
    /// Optional title.
    pub title: Option<String>,
    /// `[chain]`.
    pub chain: Option<RawChain>,
    /// `[top]`.
    pub top: Option<RawTop>,
    /// `[satellite]`.
    pub satellite: Option<RawSatellite>,
    /// `[potential]`: a named closed form or expressions (read by `crate::potential`).
    pub potential: Option<toml::Table>,
    /// `[named]`: a named problem of the paper (`dressing examples` lists them).
    pub named: Option<toml::Table>,
    /// `[integrate]`.
    #[serde(default)]
    pub integrate: crate::system::RunSettings,
}

/// Parse a complex number written as text: "1.5-0.2i", "-2i", "i", "3", "1e-3+4e2i".
///
/// Spaces are allowed at the ends and around the sign between the real and imaginary
/// parts ("2 + 3i"), nowhere else: "1 2" is not the number 12.
pub fn parse_complex(s: &str) -> Option<Complex64> {
    let chars: Vec<char> = s.trim().chars().collect();
    let mut t = String::with_capacity(chars.len());
    for (k, &c) in chars.iter().enumerate() {
        if c.is_whitespace() {
            // the characters on either side of this run of spaces (the ends are trimmed)
            let before = chars[..k].iter().rev().find(|c| !c.is_whitespace());
            let after = chars[k..].iter().find(|c| !c.is_whitespace());
            let at_sign = |c: Option<&char>| matches!(c, Some('+' | '-'));
            if !(at_sign(before) || at_sign(after)) {
                return None;
            }
            continue;
        }
        t.push(c);
    }
    if t.is_empty() {
        return None;
    }
    let t = t.replace('j', "i");
    if let Some(body) = t.strip_suffix('i') {
        // find the split between real and imaginary parts: the last + or − not at the start
        // and not following an exponent marker
        let bytes = body.as_bytes();
        let mut split = None;
        for k in (1..bytes.len()).rev() {
            if (bytes[k] == b'+' || bytes[k] == b'-') && !matches!(bytes[k - 1], b'e' | b'E') {
                split = Some(k);
                break;
            }
        }
        let (re, im) = match split {
            Some(k) => (&body[..k], &body[k..]),
            None => ("0", body),
        };
        let im = match im {
            "" | "+" => "1",
            "-" => "-1",
            x => x,
        };
        let re: f64 = re.parse().ok()?;
        let im: f64 = im.parse().ok()?;
        Some(Complex64::new(re, im))
    } else {
        let re: f64 = t.parse().ok()?;
        Some(Complex64::new(re, 0.0))
    }
}

/// Reading entries with errors that name the field.
pub struct Ctx;

impl Ctx {
    /// An error about a field.
    pub fn err(&self, field: &str, msg: impl std::fmt::Display) -> ProblemError {
        ProblemError::field(field, msg)
    }

    /// A complex entry.
    pub fn complex(&self, field: &str, e: &Entry) -> Result<Complex64, ProblemError> {
        let z = match e {
            Entry::Int(i) => Complex64::new(*i as f64, 0.0),
            Entry::Float(x) => Complex64::new(*x, 0.0),
            Entry::Text(s) => parse_complex(s).ok_or_else(|| {
                self.err(
                    field,
                    format!(
                        "\"{s}\" is not a number; write a number or a complex number such as \
                         \"1.5-0.2i\""
                    ),
                )
            })?,
        };
        if !(z.re.is_finite() && z.im.is_finite()) {
            return Err(self.err(field, "the entry is not a finite number"));
        }
        Ok(z)
    }

    /// A real entry.
    pub fn real(&self, field: &str, e: &Entry) -> Result<f64, ProblemError> {
        let z = self.complex(field, e)?;
        if z.im != 0.0 {
            return Err(self.err(field, format!("must be real, found {} + {}i", z.re, z.im)));
        }
        Ok(z.re)
    }

    /// A real vector of a given length (None: any length).
    pub fn real_vec(
        &self,
        field: &str,
        v: &[Entry],
        len: Option<usize>,
    ) -> Result<Vec<f64>, ProblemError> {
        if let Some(n) = len {
            if v.len() != n {
                return Err(self.err(field, format!("must have {n} entries, found {}", v.len())));
            }
        }
        v.iter()
            .enumerate()
            .map(|(k, e)| self.real(&format!("{field}[{}]", k + 1), e))
            .collect()
    }

    /// A square complex matrix; `d` fixes its size when known.
    pub fn cmatrix(
        &self,
        field: &str,
        rows: &RawMatrix,
        d: Option<usize>,
    ) -> Result<nalgebra::DMatrix<Complex64>, ProblemError> {
        let n = rows.len();
        if n == 0 {
            return Err(self.err(field, "the matrix is empty; write it as an array of rows"));
        }
        let d_max = crate::limits::MAX_SYSTEM_DIM;
        if n > d_max {
            return Err(self.err(
                field,
                format!(
                    "the matrix has {n} rows; matrices of a problem are at most {d_max}×{d_max}"
                ),
            ));
        }
        for (i, r) in rows.iter().enumerate() {
            if r.len() != n {
                return Err(self.err(
                    field,
                    format!(
                        "the matrix must be square: it has {n} rows but row {} has {} entries",
                        i + 1,
                        r.len()
                    ),
                ));
            }
        }
        if let Some(d) = d {
            if n != d {
                return Err(self.err(
                    field,
                    format!("the matrix is {n}×{n}, but the problem's dimension is {d}×{d}"),
                ));
            }
        }
        let mut m = nalgebra::DMatrix::zeros(n, n);
        for (i, r) in rows.iter().enumerate() {
            for (j, e) in r.iter().enumerate() {
                m[(i, j)] = self.complex(&format!("{field}[{}][{}]", i + 1, j + 1), e)?;
            }
        }
        Ok(m)
    }

    /// A square real matrix of size d.
    pub fn rmatrix(
        &self,
        field: &str,
        rows: &RawMatrix,
        d: usize,
    ) -> Result<nalgebra::DMatrix<f64>, ProblemError> {
        let m = self.cmatrix(field, rows, Some(d))?;
        for i in 0..d {
            for j in 0..d {
                if m[(i, j)].im != 0.0 {
                    return Err(self.err(
                        &format!("{field}[{}][{}]", i + 1, j + 1),
                        "must be real (the top is a real system)",
                    ));
                }
            }
        }
        Ok(m.map(|z| z.re))
    }
}

#[cfg(test)]
mod tests {
    use super::parse_complex;
    use num_complex::Complex64;

    #[test]
    fn complex_strings() {
        let c = |re, im| Some(Complex64::new(re, im));
        assert_eq!(parse_complex("1.5-0.2i"), c(1.5, -0.2));
        assert_eq!(parse_complex("-2i"), c(0.0, -2.0));
        assert_eq!(parse_complex("i"), c(0.0, 1.0));
        assert_eq!(parse_complex("-i"), c(0.0, -1.0));
        assert_eq!(parse_complex("3"), c(3.0, 0.0));
        assert_eq!(parse_complex("1e-3+4e2i"), c(1e-3, 400.0));
        assert_eq!(parse_complex("1e-3-4e-2i"), c(1e-3, -4e-2));
        assert_eq!(parse_complex(" 2 + 3i "), c(2.0, 3.0));
        assert_eq!(parse_complex("abc"), None);
        assert_eq!(parse_complex("1+2"), None);
        assert_eq!(parse_complex(""), None);
        // spaces inside a number are a mistake, not a separator to drop
        assert_eq!(parse_complex("1 2"), None);
        assert_eq!(parse_complex("1.5 e3"), None);
        assert_eq!(parse_complex("2 3i"), None);
        assert_eq!(parse_complex(" - 2 "), c(-2.0, 0.0));
    }
}

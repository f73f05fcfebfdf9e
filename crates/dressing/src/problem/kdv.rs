//! Problem files of the KdV flows (section 8): a periodic `[potential]` (or `[named]`
//! potential) gives the initial U; a `[kdv]` table gives V itself (`U = 2V_x`, (ufv)) with the
//! constant matrix C of the commutator and nonlocal flows:
//!
//! ```toml
//! [kdv]
//! V = [["0.3*cos(x)", "0.1*sin(2*x)"], ["0.1*sin(2*x)", "-0.2*cos(x)"]]
//! C = [[1, 0], [0, 2]]
//! period = "2*pi"
//! ```
//!
//! `V` takes what `U` takes in `[potential]` (expression strings or numbers, `V_imag`,
//! parameters); its integration constant is the user's, since the nonlocal flow depends on it.

use super::ProblemError;
use crate::kdv::FieldKind;
use crate::linalg::CMat;
use crate::spectral::Potential;
use std::sync::Arc;

/// The initial data of a KdV run.
#[derive(Clone)]
pub struct KdvInput {
    /// U or V as a function of x (periodic).
    pub field: Arc<dyn Potential>,
    /// Which of the two it is.
    pub kind: FieldKind,
    /// The matrix C of the commutator and nonlocal flows (`[kdv] C`).
    pub c: Option<CMat>,
    /// What it is, for reports.
    pub description: String,
    /// The file's `title`, if it has one.
    pub title: Option<String>,
}

impl std::fmt::Debug for KdvInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "KdvInput({})", self.description)
    }
}

/// Read a KdV problem (see the module documentation).
pub fn kdv_from_toml(text: &str) -> Result<KdvInput, ProblemError> {
    // a file too large, a matrix too long or text that is not TOML: the general reader's
    // errors (it refuses all three before building anything)
    let refused = |text: &str| match super::from_toml(text) {
        Err(e) => e,
        Ok(_) => ProblemError::new("the problem file is not valid TOML"),
    };
    if text.len() > crate::limits::MAX_PROBLEM_BYTES {
        return Err(refused(text));
    }
    super::shape::check(text)?;
    let table: toml::Table = match toml::from_str(text) {
        Ok(t) => t,
        Err(_) => return Err(refused(text)),
    };
    let title = table
        .get("title")
        .and_then(|t| t.as_str())
        .map(str::to_string);
    let Some(k) = table.get("kdv") else {
        let p = super::from_toml(text)?;
        return match p.system {
            crate::System::Potential(spec) => Ok(KdvInput {
                field: spec.potential,
                kind: FieldKind::Potential,
                c: None,
                description: spec.description,
                title,
            }),
            other => Err(ProblemError::new(format!(
                "the KdV flows evolve a periodic [potential] U (or V in a [kdv] table), not a \
                 {}",
                other.kind()
            ))),
        };
    };
    let k = k
        .as_table()
        .ok_or_else(|| ProblemError::field("kdv", "must be a table"))?;
    if let Some(other) = table.keys().find(|key| *key != "kdv" && *key != "title") {
        return Err(ProblemError::field(
            other,
            "a KdV problem with a [kdv] table has only `title` beside it",
        ));
    }
    let mut pot = toml::Table::new();
    for (key, v) in k {
        match key.as_str() {
            "V" => pot.insert("U".into(), v.clone()),
            "V_imag" => pot.insert("U_imag".into(), v.clone()),
            "C" => None,
            "U" | "U_imag" => {
                return Err(ProblemError::field(
                    &format!("kdv.{key}"),
                    "a [kdv] table gives V (with U = 2V_x); give U in a [potential] table instead",
                ))
            }
            _ => pot.insert(key.clone(), v.clone()),
        };
    }
    if !pot.contains_key("U") {
        return Err(ProblemError::field(
            "kdv.V",
            "give V as an array of rows of expressions in x",
        ));
    }
    let rename = |e: ProblemError| ProblemError {
        field: e.field.map(|f| {
            f.replacen("potential.U", "kdv.V", 1)
                .replacen("potential", "kdv", 1)
        }),
        message: e.message.replace("U(x", "V(x").replace("U_imag", "V_imag"),
    };
    let spec = super::potential::load(&pot).map_err(rename)?;
    let d = spec.potential.dim();
    let c = match k.get("C") {
        None => None,
        Some(v) => Some(matrix(v, d)?),
    };
    Ok(KdvInput {
        field: spec.potential,
        kind: FieldKind::V,
        c,
        description: spec.description.replace("potential", "V"),
        title,
    })
}

/// `C` as a d×d matrix of numbers or complex strings.
fn matrix(v: &toml::Value, d: usize) -> Result<CMat, ProblemError> {
    let shape = || {
        ProblemError::field(
            "kdv.C",
            format!("must be a {d}×{d} matrix (rows of numbers) like V"),
        )
    };
    let rows = v.as_array().ok_or_else(shape)?;
    if rows.len() != d {
        return Err(shape());
    }
    let mut m = CMat::zeros(d, d);
    for (i, r) in rows.iter().enumerate() {
        let r = r.as_array().ok_or_else(shape)?;
        if r.len() != d {
            return Err(shape());
        }
        for (j, e) in r.iter().enumerate() {
            let field = format!("kdv.C[{}][{}]", i + 1, j + 1);
            let z = match e {
                toml::Value::Integer(x) => num_complex::Complex64::new(*x as f64, 0.0),
                toml::Value::Float(x) => num_complex::Complex64::new(*x, 0.0),
                toml::Value::String(s) => super::parse_complex(s).ok_or_else(|| {
                    ProblemError::field(&field, format!("\"{s}\" is not a number"))
                })?,
                _ => return Err(ProblemError::field(&field, "must be a number")),
            };
            if !(z.re.is_finite() && z.im.is_finite()) {
                return Err(ProblemError::field(&field, "must be finite"));
            }
            m[(i, j)] = z;
        }
    }
    Ok(m)
}

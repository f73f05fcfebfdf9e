//! Problem files: the TOML schema of `dressing`'s problems (a system table `[chain]`, `[top]`,
//! `[satellite]`, `[potential]` or `[named]`, and an optional `[integrate]` table), read into
//! a [`Problem`] with errors that name the field. Unknown keys are refused. Behind the `serde`
//! feature (it brings `serde`, `toml` and the expression parser `exmex`); the command line and
//! the Python package read files through it, so they accept the same files with the same
//! errors.
//!
//! ```
//! let p = dressing::problem::from_toml(
//!     "[potential]\nname = \"pseudo-mathieu\"\nA = 3\n",
//! ).unwrap();
//! assert!(matches!(p.system, dressing::System::Potential(_)));
//! let e = dressing::problem::from_toml("[top]\nJ = [1, 2]\n").unwrap_err();
//! assert!(e.to_string().contains("Omega"));
//! ```

mod expr;
mod kdv;
mod load;
mod potential;
mod schema;
mod shape;

pub use expr::{fix_unary_minus, ExprPotential};
pub use kdv::{kdv_from_toml, KdvInput};
pub use load::from_toml;
pub use schema::parse_complex;

use crate::system::Problem;

/// A mistake in a problem: which field (a dotted path such as `chain.F[1][2]`, if known) and
/// what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", match field { Some(f) => format!("field `{f}`: {message}"), None => message.clone() })]
pub struct ProblemError {
    /// The field concerned.
    pub field: Option<String>,
    /// What is wrong, in one or a few sentences.
    pub message: String,
}

impl ProblemError {
    /// An error about the problem as a whole.
    pub fn new(message: impl std::fmt::Display) -> Self {
        ProblemError {
            field: None,
            message: message.to_string(),
        }
    }

    /// An error about a field.
    pub fn field(field: &str, message: impl std::fmt::Display) -> Self {
        ProblemError {
            field: Some(field.to_string()),
            message: message.to_string(),
        }
    }
}

impl Problem {
    /// Read the text of a problem file ([`from_toml`]).
    pub fn from_toml(text: &str) -> Result<Problem, ProblemError> {
        from_toml(text)
    }
}

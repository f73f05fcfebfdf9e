//! The one error type of the command line: a user-facing paragraph and an exit status.

use std::fmt;
use std::path::{Path, PathBuf};

/// A mistake in the input or a run that cannot go on; printed as one paragraph, exit status 2.
#[derive(Debug, Clone, PartialEq)]
pub struct UserError {
    /// The file concerned, if any.
    pub file: Option<PathBuf>,
    /// The field concerned (dotted path such as `chain.F[1][2]`), if any.
    pub field: Option<String>,
    /// What is wrong, in one or a few sentences.
    pub message: String,
}

impl UserError {
    /// An error about a field of a file.
    pub fn field(file: &Path, field: &str, msg: impl fmt::Display) -> Self {
        UserError {
            file: Some(file.to_path_buf()),
            field: Some(field.to_string()),
            message: msg.to_string(),
        }
    }

    /// An error about a file as a whole.
    pub fn file(file: &Path, msg: impl fmt::Display) -> Self {
        UserError {
            file: Some(file.to_path_buf()),
            field: None,
            message: msg.to_string(),
        }
    }

    /// An error about the command line.
    pub fn usage(msg: impl fmt::Display) -> Self {
        UserError {
            file: None,
            field: None,
            message: msg.to_string(),
        }
    }
}

impl fmt::Display for UserError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "error: ")?;
        match (&self.file, &self.field) {
            (Some(p), Some(k)) => write!(f, "in {}, field `{k}`: ", p.display())?,
            (Some(p), None) => write!(f, "in {}: ", p.display())?,
            (None, Some(k)) => write!(f, "option `{k}`: ")?,
            (None, None) => {}
        }
        // one paragraph: no line breaks inside the message
        let msg: String = self
            .message
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        write!(f, "{msg}")
    }
}

impl std::error::Error for UserError {}

//! Reading a problem file: the text is read here, the problem by the library
//! (`dressing::problem`), whose errors name the field; this adds the file.

use crate::error::UserError;
pub use dressing::{Problem, System};
use std::path::Path;

/// Read and check a problem file.
pub fn load(path: &Path) -> Result<Problem, UserError> {
    let text = read(path)?;
    dressing::problem::from_toml(&text).map_err(|e| UserError {
        file: Some(path.to_path_buf()),
        field: e.field,
        message: e.message,
    })
}

/// The text of a problem file, within the size limit.
pub fn read(path: &Path) -> Result<String, UserError> {
    let limit = dressing::limits::MAX_PROBLEM_BYTES;
    let cannot =
        |e: std::io::Error| UserError::file(path, format!("cannot read the problem file: {e}"));
    let meta = std::fs::metadata(path).map_err(cannot)?;
    if meta.is_file() && meta.len() > limit as u64 {
        return Err(UserError::file(
            path,
            format!(
                "the problem file has {} bytes, more than the limit of {} MiB",
                meta.len(),
                limit >> 20
            ),
        ));
    }
    // (read at most one byte past the limit: a pipe has no length to check first)
    let mut text = String::new();
    std::io::Read::read_to_string(
        &mut std::io::Read::take(std::fs::File::open(path).map_err(cannot)?, limit as u64 + 1),
        &mut text,
    )
    .map_err(cannot)?;
    Ok(text)
}

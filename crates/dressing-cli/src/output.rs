//! Writing results: atomic files, CSV, numbers without NaN.

use crate::error::UserError;
use std::io::Write;
use std::path::Path;

/// Where the bytes for `path` go: `path` itself, or the file a symbolic link points to
/// (written through deliberately: the link stays, its target is replaced). Anything that is
/// not a regular file (a device such as /dev/null, a pipe, a folder) is refused: replacing
/// it by a rename would destroy it.
fn regular_target(path: &Path) -> Result<std::path::PathBuf, UserError> {
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        // a new file (or a dangling link, which the rename below replaces by the file)
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(path.to_path_buf()),
        Err(e) => {
            return Err(UserError::file(
                path,
                format!("cannot write the output file: {e}"),
            ))
        }
    };
    if !meta.is_file() {
        return Err(UserError::file(
            path,
            "the output exists and is not a regular file (a folder, a device or a pipe); \
             give the name of a file to write",
        ));
    }
    if std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink()) {
        return std::fs::canonicalize(path)
            .map_err(|e| UserError::file(path, format!("cannot follow the link: {e}")));
    }
    Ok(path.to_path_buf())
}

/// Refuse an output path that names one of the input files (directly, through a link or
/// another spelling of the same path): writing it would destroy the input.
pub fn check_not_input(out: &Path, inputs: &[&Path]) -> Result<(), UserError> {
    let Ok(o) = std::fs::canonicalize(out) else {
        // the output does not exist yet: it is no input
        return Ok(());
    };
    for input in inputs {
        if std::fs::canonicalize(input).is_ok_and(|i| i == o) {
            return Err(UserError::file(
                out,
                format!(
                    "the output file is the input {}; writing it would replace the input: \
                     give another name",
                    input.display()
                ),
            ));
        }
    }
    Ok(())
}

/// Write `bytes` to `path` atomically: a temporary file in the same folder, then a rename
/// (through a symbolic link to its target; non-regular files are refused).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), UserError> {
    let target = regular_target(path)?;
    let dir = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_else(|| "output".into());
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let fail =
        |e: std::io::Error| UserError::file(path, format!("cannot write the output file: {e}"));
    let mut f = std::fs::File::create(&tmp).map_err(fail)?;
    f.write_all(bytes).map_err(fail)?;
    f.sync_all().map_err(fail)?;
    drop(f);
    std::fs::rename(&tmp, &target).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        fail(e)
    })
}

/// A number for CSV: shortest round-trip scientific form; non-finite values are left empty.
pub fn csv_num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:e}")
    } else {
        String::new()
    }
}

/// A number for JSON: non-finite values become `null`.
pub fn json_num(v: f64) -> serde_json::Value {
    serde_json::Number::from_f64(v)
        .map(serde_json::Value::Number)
        .unwrap_or(serde_json::Value::Null)
}

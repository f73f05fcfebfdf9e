//! Special functions (placeholder until the module lands).

//! A progress bar on stderr for long scans, shown only when stderr is a terminal.

use std::io::IsTerminal;

/// A progress bar (a no-op when stderr is not a terminal).
pub struct Bar {
    bar: Option<indicatif::ProgressBar>,
}

impl Bar {
    /// A bar with a label; hidden unless stderr is a terminal.
    pub fn new(label: &str) -> Self {
        if !std::io::stderr().is_terminal() {
            return Bar { bar: None };
        }
        let b = indicatif::ProgressBar::new(0);
        if let Ok(style) = indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len}") {
            b.set_style(style);
        }
        b.set_message(label.to_string());
        Bar { bar: Some(b) }
    }

    /// Report `done` of `total`.
    pub fn set(&self, done: usize, total: usize) {
        if let Some(b) = &self.bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    }

    /// Remove the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

//! `dressing darboux PROBLEM.toml --beta B --out NEW.toml`: the matrix Darboux transformation
//! (u1) Ũ = U + 2F' of a periodic potential, written as a problem file that the other
//! commands accept (a `[potential.table]` over one period).

use crate::error::UserError;
use crate::load::{self, System};
use crate::output::{csv_num, write_atomic};
use dressing::darboux::{DarbouxError, DarbouxTransform};
use dressing::spectral::Potential;
use num_complex::Complex64;
use std::path::PathBuf;

/// Options of `darboux`.
#[derive(Debug, Clone, clap::Args)]
pub struct DarbouxArgs {
    /// The problem file with a periodic [potential] (or a [named] potential).
    pub problem: PathBuf,
    /// The spectral parameter β of Λ = βI (phiU2), below the spectrum of L.
    #[arg(long, allow_hyphen_values = true)]
    pub beta: f64,
    /// Where to write the new problem file.
    #[arg(long)]
    pub out: PathBuf,
    /// Number of samples of Ũ over one period.
    #[arg(long, default_value_t = 1024)]
    pub samples: usize,
}

fn entry(z: Complex64) -> String {
    if z.im == 0.0 {
        csv_num(z.re)
    } else {
        format!(
            "\"{}{}{}i\"",
            csv_num(z.re),
            if z.im < 0.0 { "" } else { "+" },
            csv_num(z.im)
        )
    }
}

/// Run `darboux`.
pub fn darboux(args: &DarbouxArgs) -> Result<String, UserError> {
    let file = &args.problem;
    let prob = load::load(file)?;
    let spec = match &prob.system {
        System::Potential(p) => p.clone(),
        _ => {
            return Err(UserError::file(
                file,
                "darboux transforms a periodic [potential] (or a [named] potential)",
            ))
        }
    };
    crate::output::check_not_input(&args.out, &[file])?;
    let u = spec.potential.clone();
    let t = u.period().ok_or_else(|| {
        UserError::file(file, "darboux needs a periodic potential (give `period`)")
    })?;
    if !args.beta.is_finite() {
        return Err(UserError::usage("--beta must be a finite number"));
    }
    // each sample is d² entries of about 48 characters in the written table, which must stay
    // readable as a problem file
    let d = u.dim();
    let max_samples = (dressing::limits::MAX_PROBLEM_BYTES / (48 * d * d)).max(8);
    if !(8..=max_samples).contains(&args.samples) {
        return Err(UserError {
            file: None,
            field: Some("--samples".into()),
            message: format!(
                "must be between 8 and {max_samples} for a {d}×{d} potential (the table \
                 written must stay under the {} MiB limit of a problem file), found {}",
                dressing::limits::MAX_PROBLEM_BYTES >> 20,
                args.samples
            ),
        });
    }
    let dt = DarbouxTransform::below_spectrum(u.clone(), args.beta).map_err(|e| match e {
        DarbouxError::NotBelowSpectrum { .. } => UserError {
            file: Some(file.clone()),
            field: Some("--beta".into()),
            message: e.to_string(),
        },
        e => UserError::file(
            file,
            format!("the Darboux transformation at β = {}: {e}", args.beta),
        ),
    })?;
    let d = u.dim();
    let n = args.samples;
    let step = t / n as f64;
    let mut text = format!(
        "# Written by `dressing darboux`: the matrix Darboux transformation (u1) Ũ = U + 2F' of\n\
         # {} (from {}), with Λ = {}·I (phiU2) and φ spanning the growing Floquet solutions at\n\
         # that β (phiB), so that Ũ keeps the period {t} and the spectrum of U.\n\
         # {n} samples over one period; evaluated by 8-point Lagrange interpolation.\n\
         title = \"Darboux transform at beta = {} of {}\"\n\n[potential.table]\nx_start = 0.0\nstep = {}\nperiodic = true\nU = [\n",
        spec.description,
        file.display(),
        args.beta,
        args.beta,
        spec.description.replace('"', "'"),
        csv_num(step)
    );
    let real = dt.is_real();
    let samples = dt.tabulate(n).map_err(|e| UserError::file(file, e))?;
    for m in &samples {
        let rows: Vec<String> = (0..d)
            .map(|i| {
                let row: Vec<String> = (0..d).map(|j| entry(m[(i, j)])).collect();
                format!("[{}]", row.join(", "))
            })
            .collect();
        text += &format!("  [{}],\n", rows.join(", "));
    }
    text += "]\n";
    write_atomic(&args.out, text.as_bytes())?;
    Ok(format!(
        "wrote {} ({n} samples of the {d}×{d} potential Ũ over the period {t}; {}, asymmetry {:.1e})\n",
        args.out.display(),
        if real { "real" } else { "complex" },
        dt.asymmetry()
    ))
}

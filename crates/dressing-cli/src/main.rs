//! The `dressing` command line: a thin front end over the `dressing` library.
//!
//! Every user mistake ends with one paragraph on stderr naming the file, the field and the
//! problem, and exit status 2.

mod darboux;
mod error;
mod figures;
mod kdv;
mod load;
mod output;
mod plot;
mod progress;
mod report;
mod simulate;
mod spectrum;

use clap::{Parser, Subcommand};
use std::io::Write;
use std::process::ExitCode;

/// Matrix dressing chain, spinning top in a quadratic potential, and their spectra
/// (Adler & Veselov).
#[derive(Debug, Parser)]
#[command(name = "dressing", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Integrate a chain (fbtop)/(fbx), a top (Bog2) or a satellite (Bel) from a TOML problem
    /// file; print a summary of its invariants and optionally write the trajectory as CSV.
    Simulate(simulate::SimulateArgs),
    /// Band structure of L = -D² + U(x) on a window (--lambda MIN:MAX) or Floquet data at
    /// given λ (--at L1,L2,...), for a [potential] or the potential of a top or chain solution.
    Spectrum(spectrum::SpectrumArgs),
    /// Discrete levels of L = -D² + U(x) for a confining [potential].
    Eigen(spectrum::EigenArgs),
    /// The matrix Darboux transformation (u1) of a periodic [potential] at β below its
    /// spectrum, written as a new problem file.
    Darboux(darboux::DarbouxArgs),
    /// Evolve a periodic potential by a flow of the matrix KdV hierarchy (vt) (t1, t2, t3) or
    /// by the commutator or nonlocal flow, and check that its spectrum stays fixed.
    Kdv(kdv::KdvArgs),
    /// List the named problems of the paper (for a [named] table), with their parameters and
    /// the equation each comes from.
    Examples(ExamplesArgs),
    /// Render the paper's figures: OUT/figures/NAME.svg, NAME.png (2×) and OUT/data/NAME.csv.
    Figures(figures::FiguresArgs),
    /// Recompute the paper's claims: DIR/claims.json, a self-contained DIR/index.html with the
    /// errata and the figures, and the figures and data (default DIR: report/).
    Reproduce(report::ReproduceArgs),
}

#[derive(Debug, clap::Args)]
struct ExamplesArgs {
    /// Print one JSON object on stdout.
    #[arg(long)]
    json: bool,
}

fn examples(args: &ExamplesArgs) -> Result<String, error::UserError> {
    let all = dressing::exact::all();
    if args.json {
        let v: Vec<serde_json::Value> = all
            .iter()
            .map(|p| {
                serde_json::json!({
                    "name": p.name, "label": p.label, "summary": p.summary,
                    "params": p.params.iter().map(|q| serde_json::json!({
                        "name": q.name, "default": output::json_num(q.default), "doc": q.doc})).collect::<Vec<_>>(),
                })
            })
            .collect();
        return Ok(serde_json::to_string(&serde_json::json!({ "problems": v }))
            .expect("plain JSON")
            + "\n");
    }
    let mut s =
        String::from("Named problems (use them as  [named]  name = \"...\"  plus parameters):\n");
    for p in &all {
        s += &format!("\n{}  {}\n    {}\n", p.name, p.label, p.summary);
        for q in p.params {
            s += &format!("    {:<10} = {:<10}  {}\n", q.name, q.default, q.doc);
        }
    }
    Ok(s)
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match &cli.command {
        Command::Simulate(a) => simulate::simulate(a),
        Command::Spectrum(a) => spectrum::spectrum(a),
        Command::Eigen(a) => spectrum::eigen(a),
        Command::Examples(a) => examples(a),
        Command::Darboux(a) => darboux::darboux(a),
        Command::Kdv(a) => kdv::kdv(a),
        Command::Figures(a) => figures::figures(a),
        Command::Reproduce(a) => report::reproduce(a),
    };
    match result {
        Ok(text) => {
            let mut out = std::io::stdout().lock();
            // a closed pipe is not an error worth a panic
            let _ = out.write_all(text.as_bytes());
            let _ = out.flush();
            ExitCode::SUCCESS
        }
        Err(e) => {
            let _ = std::io::stdout().flush();
            eprintln!("{e}");
            ExitCode::from(2)
        }
    }
}

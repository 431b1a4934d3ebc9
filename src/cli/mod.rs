//! The `meadow` command line: one file per subcommand, each owning its clap `Args` and a `run`
//! function. This file only lists them and dispatches.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

pub mod analyse;
pub mod bench;
pub mod dambreak;
pub mod decay;
pub mod paddle;
pub mod reflection;
pub mod report;
pub mod run;
pub mod theory;
pub mod validate;

/// meadow — a 2D SPH numerical wave flume that predicts wave damping by vegetation.
#[derive(Debug, Parser)]
#[command(name = "meadow", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Spectral and wave-by-wave statistics of surface-elevation records (CSV).
    Analyse(analyse::Args),
    /// Incident/reflected separation from two (Goda & Suzuki) or three (Mansard & Funke) gauges.
    Reflection(reflection::Args),
    /// Fit the vegetation decay laws H0/H = 1 + beta x and H = H0 exp(-k x) to a height table.
    Decay(decay::Args),
    /// Closed-form calculators: dispersion, vegetation damping, drag coefficients, Madsen, transfer functions.
    Theory(theory::Args),
    /// Compute the piston signal and target elevations of a case, without running the flume.
    Paddle(paddle::Args),
    /// Run the SPH wave flume on a case file.
    Run(run::Args),
    /// The standard throughput benchmark (particle-steps per second).
    Bench(bench::Args),
    /// Run the validation cases, compare against references, write reports/.
    Validate(validate::Args),
    /// Redraw a finished run's figures without re-running it.
    Report(report::Args),
    /// The dam-break checks: front speed, lead over Martin & Moyce, resolution, DualSPHysics.
    Dambreak(dambreak::Args),
}

/// Run the chosen subcommand. Errors are reported by `main`; a subcommand may also ask for a
/// non-zero exit code without an error (e.g. `validate` when a check fails).
pub fn dispatch(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Analyse(a) => analyse::run(a),
        Command::Reflection(a) => reflection::run(a),
        Command::Decay(a) => decay::run(a),
        Command::Theory(a) => theory::run(a),
        Command::Paddle(a) => paddle::run(a),
        Command::Run(a) => run::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Validate(a) => validate::run(a),
        Command::Report(a) => report::run(a),
        Command::Dambreak(a) => dambreak::run(a),
    }
}

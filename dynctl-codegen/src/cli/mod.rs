//! The subcommands of the `dynctl-codegen` binary, one module each.

use clap::{Parser, Subcommand};

pub mod check;
pub mod generate;
pub mod stats;
pub mod triage;

/// Robot descriptions in, closed-form dynamics code out.
#[derive(Debug, Parser)]
#[command(name = "dynctl-codegen", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Parse and validate a robot description (URDF or YAML) and print its joints, links and
    /// tip frames; with `--all DIR`, one line for each description under DIR.
    Check(check::Args),
    /// Trace the dynamics functions of a robot and print their operation counts.
    Stats(stats::Args),
    /// Generate the closed-form Rust code of a description (stdout, or `-o FILE`).
    Generate(generate::Args),
}

/// Prints each warning on stderr as `warning: FILE:LINE: …`.
pub fn print_warnings(warnings: &[dynctl_codegen::Warning]) {
    for w in warnings {
        eprintln!("warning: {w}");
    }
}

/// Runs a parsed command line; an `Err` is printed on stderr and exits with status 1.
pub fn run(cli: Cli) -> Result<(), Box<dyn std::error::Error>> {
    match cli.command {
        Command::Check(args) => check::run(&args),
        Command::Stats(args) => stats::run(&args),
        Command::Generate(args) => generate::run(&args),
    }
}

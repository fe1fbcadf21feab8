//! The `deburr` command line.

mod model;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Exit status for bad input (as clap uses for bad arguments).
pub const EXIT_BAD_INPUT: u8 = 2;

#[derive(Debug, Parser)]
#[command(
    name = "deburr",
    version,
    about = "Robotic deburring and edge grinding, after the thesis, checked"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Evaluate the arm's kinematics and dynamics at one state (SI units).
    Model(model::ModelArgs),
}

/// An error the CLI reports on stderr before exiting with [`EXIT_BAD_INPUT`].
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A model-layer error (bad parameter file, bad value).
    #[error(transparent)]
    Model(#[from] crate::error::ModelError),
    /// A bad command-line value.
    #[error("invalid {field} = {value}: {rule}")]
    Argument {
        field: String,
        value: String,
        rule: String,
    },
}

/// Runs the CLI with the process' arguments.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Model(args) => model::run(&args),
    };
    match result {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
}

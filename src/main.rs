//! The `deburr` binary: the command-line interface (`cli/`), which parses arguments, calls the
//! library's studies and layers, and prints their results.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}

//! The `deburr` binary; everything lives in the library's `cli` module.

fn main() -> std::process::ExitCode {
    deburr::cli::main()
}

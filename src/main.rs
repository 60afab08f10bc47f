//! The `paroll` command line: see `paroll --help` and the README. The command line lives in the
//! binary (`src/cli/`): the library has no clap, anyhow or process-wide side effects.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}

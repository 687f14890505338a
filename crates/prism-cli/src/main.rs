//! The `prism` binary: parse the command line, run it, report errors once.
//!
//! Exit codes: 0 on success, 1 for a bad scene, a failed render or an
//! unwritable output, 2 for a malformed command line (as clap reports it),
//! 3 for a render stopped by SIGINT or SIGTERM after writing its checkpoint.

use clap::Parser;
use prism_cli::args::Cli;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version are "errors" that print to stdout and exit 0.
            let _ = e.print();
            return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
        }
    };
    match prism_cli::commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            prism_cli::commands::report(&e);
            ExitCode::from(prism_cli::commands::exit_code(&e))
        }
    }
}

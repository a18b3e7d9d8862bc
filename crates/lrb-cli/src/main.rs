//! `lrb`: see the library crate [`lrb_cli`] for the commands.
#![forbid(unsafe_code)]

use std::io::Write as _;
use std::process::ExitCode;

use clap::Parser;
use lrb_cli::{Cli, error_text, execute};

fn main() -> ExitCode {
    let cli = Cli::parse();
    match execute(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "{}", error_text(&e));
            ExitCode::FAILURE
        }
    }
}

//! The `shgen` command line: parsing, dispatch, and one-line errors with exit codes.

mod coeffs;

use std::fmt;

use clap::{Parser, Subcommand};

/// Generates exact spherical-harmonics shading code.
#[derive(Parser, Debug)]
#[command(name = "shgen", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// List the non-zero entries of a precomputed bracket, exactly.
    Coeffs(coeffs::Args),
}

/// A failure that ends the program with a one-line message and an exit code.
#[derive(Debug)]
pub struct Failure {
    pub code: i32,
    pub message: String,
}

impl Failure {
    /// Bad arguments or input: exit code 2.
    pub fn usage(message: impl Into<String>) -> Self {
        Failure {
            code: 2,
            message: message.into(),
        }
    }

    /// Anything else that went wrong: exit code 1.
    pub fn other(message: impl Into<String>) -> Self {
        Failure {
            code: 1,
            message: message.into(),
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// Parses `--bands`: a whole number in 1..=max.
pub fn parse_bands(text: &str, max: u32) -> Result<u32, String> {
    match text.parse::<u32>() {
        Ok(n) if (1..=max).contains(&n) => Ok(n),
        _ => Err(format!(
            "bands must be a whole number from 1 to {max}, got '{text}'"
        )),
    }
}

/// Runs the command line and returns the exit code.
pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) if !error.use_stderr() => {
            // --help and --version.
            print!("{error}");
            return 0;
        }
        Err(error) => {
            let rendered = error.render().to_string();
            let line = rendered.lines().next().unwrap_or("invalid arguments");
            let line = line.strip_prefix("error: ").unwrap_or(line);
            eprintln!("shgen: error: {line}");
            return 2;
        }
    };
    let result = match cli.command {
        Command::Coeffs(args) => coeffs::run(&args),
    };
    match result {
        Ok(()) => 0,
        Err(failure) => {
            eprintln!("shgen: error: {failure}");
            failure.code
        }
    }
}

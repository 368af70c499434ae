//! The workspace's task runner, run as `cargo xtask <task>` (alias in `.cargo/config.toml`).
//!
//! Tasks:
//! - `codegen [--check]`: regenerate the generated source files (the Gauss–Kronrod
//!   tables of the poly crate). With `--check`, fail if they are stale.
//! - `snapshots [--check]`: regenerate the insta snapshots of `tests/` (accepting new
//!   values). With `--check`, fail if they are stale, naming the command to run.
//! - `figures [--check]`: redraw the figures in `docs/figures` that the README shows (the
//!   convergence study among them); `--check` fails, naming the command, if any is stale.
//! - `doc`: build the documentation as docs.rs does, with the KaTeX header that renders
//!   the maths, warnings as errors.
//! - `man [DIR]`: the man pages and shell completions of `ratmotion`, from the CLI's own
//!   definition (default DIR `target/assets`).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

mod codegen;
mod doc;
mod figures;
mod kronrod;
mod man;
mod snapshots;

const USAGE: &str = "usage: cargo xtask <task>

tasks:
  codegen [--check]    regenerate generated sources (Gauss-Kronrod tables);
                       --check fails if they are out of date
  snapshots [--check]  regenerate the insta snapshots of tests/ (accepting new
                       values); --check fails if they are stale
  figures [--check]    redraw the figures in docs/figures (--check: fail if they are stale)
  doc                  build the documentation with the maths rendered (KaTeX),
                       warnings as errors
  man [DIR]            write the man pages (ratmotion.1, ratmotion-fit.1, ...) and the
                       shell completions (bash, zsh, fish, PowerShell, elvish) into DIR
                       (default target/assets)";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("codegen") => codegen::run(&args[1..]),
        Some("snapshots") => snapshots::run(&args[1..]),
        Some("figures") => figures::run(&args[1..]),
        Some("doc") => doc::run(&args[1..]),
        Some("man") => man::run(&args[1..]),
        Some("-h" | "--help") | None => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => Err(format!("unknown task `{other}`\n\n{USAGE}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

/// The workspace root (the parent of this crate's directory).
fn workspace_root() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.parent().unwrap_or(here).to_path_buf()
}

/// Parses `--check` as the only allowed flag.
fn check_flag(args: &[String], task: &str) -> Result<bool, String> {
    match args {
        [] => Ok(false),
        [flag] if flag == "--check" => Ok(true),
        _ => Err(format!(
            "`cargo xtask {task}` takes only `--check`, got {args:?}"
        )),
    }
}

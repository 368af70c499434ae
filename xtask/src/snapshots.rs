//! `cargo xtask snapshots [--check]`: the insta golden snapshots of `tests/` (reports and
//! motion files) and of `crates/cli/tests/` (what a person reads: help, tables, errors).

use std::process::Command;

/// The test binaries (`integration` of every package that has one) and the filters that pick
/// their insta tests: the modules `tests/tests/snapshots.rs` and `crates/cli/tests/human.rs`.
const TEST_TARGET: &str = "integration";
const TEST_FILTERS: [&str; 2] = ["snapshots::", "human::"];
const DIRS: [&str; 2] = ["tests/tests/snapshots", "crates/cli/tests/snapshots"];

pub(crate) fn run(args: &[String]) -> Result<(), String> {
    let check = crate::check_flag(args, "snapshots")?;
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let root = crate::workspace_root();
    let mut cmd = Command::new(cargo);
    cmd.current_dir(&root)
        // `--workspace` rather than `-p`: the same feature set as `cargo test --workspace`,
        // so its build is reused instead of redone (three minutes on a 2-core CI machine)
        .args([
            "test",
            "--quiet",
            "--workspace",
            "--test",
            TEST_TARGET,
            "--",
        ])
        .args(TEST_FILTERS)
        // `no`: compare only, write nothing; `always`: accept every new value
        .env("INSTA_UPDATE", if check { "no" } else { "always" })
        .env("INSTA_FORCE_PASS", "0");
    let status = cmd.status().map_err(|e| format!("cannot run cargo: {e}"))?;
    let dirs = DIRS.join(" and ");
    if check {
        let stray: Vec<String> = DIRS
            .iter()
            .flat_map(|dir| {
                std::fs::read_dir(root.join(dir))
                    .map(|rd| {
                        rd.filter_map(Result::ok)
                            .map(|e| e.file_name().to_string_lossy().into_owned())
                            .filter(|n| n.ends_with(".snap.new"))
                            .collect::<Vec<_>>()
                    })
                    .unwrap_or_default()
            })
            .collect();
        if !status.success() || !stray.is_empty() {
            return Err(format!(
                "the snapshots in {dirs} are stale{}: run `cargo xtask snapshots`, review the diff, and commit it",
                if stray.is_empty() {
                    String::new()
                } else {
                    format!(" (pending: {})", stray.join(", "))
                }
            ));
        }
        println!("snapshots in {dirs} are up to date");
        return Ok(());
    }
    if !status.success() {
        return Err("the snapshot tests failed while updating (see above)".into());
    }
    println!("snapshots in {dirs} regenerated; review `git diff` of them and commit");
    Ok(())
}

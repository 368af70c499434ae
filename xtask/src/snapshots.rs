//! `cargo xtask snapshots [--check]`: the insta golden snapshots of `tests/`.

use std::process::Command;

/// The test binary of `rational-motion-tests` and the filter that picks its insta tests
/// (the module `tests/tests/snapshots.rs`).
const TEST_TARGET: &str = "integration";
const TEST_FILTER: &str = "snapshots::";
const DIR: &str = "tests/tests/snapshots";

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
            TEST_FILTER,
        ])
        // `no`: compare only, write nothing; `always`: accept every new value
        .env("INSTA_UPDATE", if check { "no" } else { "always" })
        .env("INSTA_FORCE_PASS", "0");
    let status = cmd.status().map_err(|e| format!("cannot run cargo: {e}"))?;
    if check {
        let stray: Vec<String> = std::fs::read_dir(root.join(DIR))
            .map(|rd| {
                rd.filter_map(Result::ok)
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .filter(|n| n.ends_with(".snap.new"))
                    .collect()
            })
            .unwrap_or_default();
        if !status.success() || !stray.is_empty() {
            return Err(format!(
                "the snapshots in {DIR} are stale{}: run `cargo xtask snapshots`, review the diff, and commit it",
                if stray.is_empty() {
                    String::new()
                } else {
                    format!(" (pending: {})", stray.join(", "))
                }
            ));
        }
        println!("snapshots in {DIR} are up to date");
        return Ok(());
    }
    if !status.success() {
        return Err("the snapshot tests failed while updating (see above)".into());
    }
    println!("snapshots in {DIR} regenerated; review `git diff {DIR}` and commit");
    Ok(())
}

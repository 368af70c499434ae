//! The task runner's command line. Beside checking its usage, this test makes
//! `cargo test --workspace` build the `xtask` binary in the workspace's own feature set
//! (`target/debug/xtask`), which `.ci/run` then runs directly: `cargo run -p xtask`
//! resolves the dependencies' features for xtask alone and would rebuild faer's stack
//! (106 s of the CI's 2 cores, measured).

use std::process::Command;

fn xtask(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .output()
        .expect("the xtask binary runs")
}

#[test]
fn without_a_task_it_prints_the_usage_and_succeeds() {
    let o = xtask(&[]);
    assert!(o.status.success());
    let out = String::from_utf8_lossy(&o.stdout);
    for task in ["codegen", "snapshots", "figures", "doc"] {
        assert!(out.contains(task), "{out}");
    }
}

#[test]
fn an_unknown_task_or_flag_fails_and_names_it() {
    let o = xtask(&["snapshot"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown task `snapshot`"));
    let o = xtask(&["codegen", "--fix"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("takes only `--check`"));
}

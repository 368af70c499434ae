//! What a person reads: `--help`, the demo's table, `check`'s report and the error lines,
//! snapshotted (insta) so that a change to any of them shows up in review. Every command
//! runs in a scratch directory on relative file names, so no temporary path reaches the
//! text. `cargo xtask snapshots` regenerates them; `--check` fails on a difference.

use std::path::Path;
use std::process::{Command, Output};

/// A fresh directory for one test, removed when it passes.
fn scratch(name: &str) -> crate::cli::Scratch {
    crate::cli::Scratch::new("human", name)
}

/// `ratmotion args…` in `dir`: its exit code, standard output and standard error.
fn run(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let o: Output = Command::new(env!("CARGO_BIN_EXE_ratmotion"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The worked example's five positions as `input.json` in `dir`.
fn five_positions(dir: &Path) {
    let p = rational_motion_cli::demo::positions(&[0.0, 0.5, 1.0, 1.5, 2.0]);
    let text = rational_motion::format::positions_to_json(&p).unwrap();
    std::fs::write(dir.join("input.json"), text).unwrap();
}

#[test]
fn help() {
    let d = scratch("help");
    let (code, out, _) = run(&d, &["--help"]);
    assert_eq!(code, Some(0));
    insta::assert_snapshot!("help", out);
    let (code, out, _) = run(&d, &["fit", "--help"]);
    assert_eq!(code, Some(0));
    insta::assert_snapshot!("fit_help", out);
}

#[test]
fn demo_table() {
    let d = scratch("demo");
    let (code, out, err) = run(&d, &["demo"]);
    assert_eq!(code, Some(0), "{err}");
    insta::assert_snapshot!("demo", out);
}

#[test]
fn fit_summary_and_check_report() {
    let d = scratch("check");
    five_positions(&d);
    let (code, out, err) = run(&d, &["fit", "input.json", "-o", "motion.json"]);
    assert_eq!(code, Some(0), "{err}");
    insta::assert_snapshot!("fit_default", format!("stdout:\n{out}\nstderr:\n{err}"));
    let (code, out, err) = run(&d, &["check", "motion.json"]);
    assert_eq!(code, Some(0), "{err}");
    insta::assert_snapshot!("check_default", format!("stdout:\n{out}\nstderr:\n{err}"));
}

#[test]
fn error_lines() {
    let d = scratch("errors");
    std::fs::write(
        d.join("typo.json"),
        r#"{"positions": [{"center": [0, 0, 0], "rotation": [1, 0, 0, 0]}, {"center": [1, "x", 0], "rotation": [1, 0, 0, 0]}]}"#,
    )
    .unwrap();
    std::fs::write(
        d.join("times.json"),
        r#"{"positions": [{"center": [0, 0, 0], "rotation": [1, 0, 0, 0], "time": 0}, {"center": [1, 0, 0], "rotation": [1, 0, 0, 0], "time": 0}]}"#,
    )
    .unwrap();
    let mut lines = String::new();
    for args in [
        &["fit", "missing.json", "-o", "m.json"][..],
        &["fit", "typo.json", "-o", "m.json"],
        &["fit", "times.json", "-o", "m.json"],
        &["sample", "times.json", "--per-segment", "4"],
        &["fit", "--method", "deg7", "times.json"],
    ] {
        let (code, out, err) = run(&d, args);
        assert_ne!(code, Some(0), "{args:?} succeeded: {out}");
        lines.push_str(&format!(
            "$ ratmotion {}\n[exit {}]\n{err}\n",
            args.join(" "),
            code.unwrap_or(-1)
        ));
    }
    // nothing was written by a failed fit
    assert!(!d.join("m.json").exists());
    insta::assert_snapshot!("errors", lines);
}

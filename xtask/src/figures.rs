//! `cargo xtask figures`: the SVG figures the README shows, drawn by `ratmotion`.

use std::path::Path;
use std::process::Command;

const DIR: &str = "docs/figures";

fn ratmotion(root: &Path, args: &[&str]) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let status = Command::new(cargo)
        .current_dir(root)
        .args([
            "run",
            "--quiet",
            "--release",
            "-p",
            "rational-motion-cli",
            "--bin",
            "ratmotion",
            "--",
        ])
        .args(args)
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`ratmotion {}` failed", args.join(" ")))
    }
}

pub(crate) fn run(args: &[String]) -> Result<(), String> {
    if !args.is_empty() {
        return Err(format!(
            "`cargo xtask figures` takes no arguments, got {args:?}"
        ));
    }
    let root = crate::workspace_root();
    let dir = root.join(DIR);
    std::fs::create_dir_all(&dir).map_err(|e| format!("creating {DIR}: {e}"))?;
    let s = |p: &Path| p.to_string_lossy().into_owned();
    // 1. the worked example, degree 5 (as in the source's figure)
    let spec = dir.join("spec-example.svg");
    ratmotion(&root, &["demo", "--svg", &s(&spec)])?;
    // 2. the five-position example (the committed input file), coupled degree 6: every
    //    point moves G¹
    let input = dir.join("five-positions.json");
    let motion = dir.join("five-positions.motion.json");
    ratmotion(
        &root,
        &[
            "fit",
            &s(&input),
            "--method",
            "deg6",
            "--coupled",
            "-o",
            &s(&motion),
        ],
    )?;
    let five = dir.join("five-positions-coupled.svg");
    ratmotion(&root, &["plot", &s(&motion), "-o", &s(&five)])?;
    println!(
        "wrote {DIR}/spec-example.svg and {DIR}/five-positions-coupled.svg, with the example files {DIR}/five-positions.json and {DIR}/five-positions.motion.json"
    );
    Ok(())
}

//! Every `ratmotion` command of the README's shell blocks runs as written, from the
//! repository's root, on the example files in `docs/examples/` and `tests/data/`.

use crate::cli::{ratmotion, scratch, stderr};
use std::path::Path;

/// The README's `ratmotion` command lines, each split into its words (the README quotes
/// nothing, so whitespace splits them), without a trailing `# comment`.
fn readme_commands() -> Vec<Vec<String>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let mut commands = Vec::new();
    let mut in_shell = false;
    for line in readme.lines() {
        if line.starts_with("```") {
            in_shell = line == "```sh";
            continue;
        }
        let line = line.split(" # ").next().unwrap_or_default().trim();
        if in_shell && let Some(rest) = line.strip_prefix("ratmotion ") {
            commands.push(rest.split_whitespace().map(String::from).collect());
        }
    }
    commands
}

#[test]
fn every_ratmotion_command_of_the_readme_runs_as_written() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap();
    // a scratch root with the repository's inputs: the commands' outputs land here
    let d = scratch("readme");
    for dir in ["docs", "tests"] {
        std::os::unix::fs::symlink(root.join(dir), d.join(dir)).unwrap();
    }
    let commands = readme_commands();
    assert!(commands.len() >= 8, "{commands:?}");
    for args in &commands {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_ratmotion"))
            .args(&args)
            .current_dir(&d)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "ratmotion {}: {}",
            args.join(" "),
            String::from_utf8_lossy(&o.stderr)
        );
        // the files it names as outputs exist and are not empty
        if let Some(i) = args.iter().position(|a| *a == "-o") {
            let out = d.join(args[i + 1]);
            assert!(
                std::fs::metadata(&out).unwrap().len() > 0,
                "{}",
                out.display()
            );
        }
    }
    // and the example files say what the README says of them
    let keys = ratmotion(&["check", d.join("keys.motion.json").to_str().unwrap()]);
    assert!(keys.status.success(), "{}", stderr(&keys));
    let step = std::fs::read_to_string(d.join("paths.step")).unwrap();
    assert_eq!(step.matches("RATIONAL_B_SPLINE_CURVE(").count(), 2);
    assert!(step.contains("SI_UNIT(.MILLI.,.METRE.)"));
}

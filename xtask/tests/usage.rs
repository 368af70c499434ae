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
    for task in ["codegen", "snapshots", "figures", "doc", "man"] {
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

#[test]
fn man_writes_the_pages_and_completions_from_the_cli_definition() {
    let dir = std::env::temp_dir().join(format!("xtask-man-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = xtask(&["man", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
    let main = read("ratmotion.1");
    assert!(main.starts_with(".ie \\n(.g .ds Aq"), "{}", &main[..80]);
    // the main page lists each command's page
    for sub in ["demo", "fit", "sample", "check", "export", "plot", "view"] {
        assert!(
            main.contains(&format!("ratmotion\\-{sub}(1)")),
            "{sub}: {main}"
        );
    }
    // a page per command, with its options
    let fit = read("ratmotion-fit.1");
    assert!(
        fit.contains("input\\-format") && fit.contains("drop\\-repeated\\-times"),
        "{fit}"
    );
    assert!(read("ratmotion-sample.1").contains("arc\\-length"));
    // the global flags on every command's page, as on its --help
    for page in ["ratmotion-fit.1", "ratmotion-sample.1", "ratmotion-check.1"] {
        assert!(read(page).contains("\\-\\-quiet"), "{page}");
    }
    // completions that know the commands and their options
    let bash = read("ratmotion.bash");
    assert!(
        bash.contains("--input-format") && bash.contains("export"),
        "{bash}"
    );
    assert!(read("_ratmotion").contains("#compdef ratmotion"));
    assert!(read("ratmotion.fish").contains("complete -c ratmotion"));
    let _ = std::fs::remove_dir_all(&dir);
}

//! Records the commit `ratmotion --version` names: `RATMOTION_COMMIT` when set (a packager's
//! build), else the checkout's HEAD (`git rev-parse --short=12`), else nothing (a build from
//! the published crate, which has no repository).

use std::process::Command;

fn main() {
    println!("cargo::rerun-if-env-changed=RATMOTION_COMMIT");
    // this crate's own repository only (crates/cli in it): a published copy vendored into
    // another repository must not name that repository's commit
    let manifest = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default();
    let own_checkout = std::path::Path::new(&manifest).join("../../.git").exists();
    let commit = std::env::var("RATMOTION_COMMIT").ok().or_else(|| {
        if !own_checkout {
            return None;
        }
        // rebuild when the checkout moves to another commit
        if let Ok(out) = Command::new("git")
            .args(["rev-parse", "--git-dir"])
            .output()
            && out.status.success()
        {
            let dir = String::from_utf8_lossy(&out.stdout).trim().to_string();
            println!("cargo::rerun-if-changed={dir}/HEAD");
            println!("cargo::rerun-if-changed={dir}/refs");
        }
        let out = Command::new("git")
            .args(["rev-parse", "--short=12", "HEAD"])
            .output()
            .ok()?;
        out.status
            .success()
            .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
            .filter(|s| !s.is_empty())
    });
    let version = match commit {
        Some(c) => format!("{} (commit {c})", env!("CARGO_PKG_VERSION")),
        None => env!("CARGO_PKG_VERSION").to_string(),
    };
    println!("cargo::rustc-env=RATMOTION_VERSION={version}");
}

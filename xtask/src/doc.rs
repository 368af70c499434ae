//! `cargo xtask doc`: the workspace's documentation as docs.rs builds it, with the KaTeX
//! header that renders the formulas (`docs/katex-header.html`), warnings as errors.

use std::process::Command;

const HEADER: &str = "docs/katex-header.html";

pub(crate) fn run(args: &[String]) -> Result<(), String> {
    if !args.is_empty() {
        return Err(format!(
            "`cargo xtask doc` takes no arguments, got {args:?}"
        ));
    }
    let root = crate::workspace_root();
    let header = root.join(HEADER);
    if !header.is_file() {
        return Err(format!("{HEADER} is missing"));
    }
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let flags = format!("-D warnings --html-in-header {}", header.display());
    let status = Command::new(cargo)
        .current_dir(&root)
        .args(["doc", "--workspace", "--no-deps", "--all-features"])
        .env("RUSTDOCFLAGS", flags)
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err("rustdoc failed (see above)".into());
    }
    // the maths page must carry the renderer and its anchors
    let page = root.join("target/doc/rational_motion/maths/index.html");
    let html = std::fs::read_to_string(&page)
        .map_err(|e| format!("cannot read {}: {e}", page.display()))?;
    for needle in [
        "katex.min.js",
        "auto-render",
        "id=\"eq-3\"",
        "id=\"eq-11\"",
        "id=\"coupled\"",
    ] {
        if !html.contains(needle) {
            return Err(format!("{} lacks {needle}", page.display()));
        }
    }
    println!("documentation with rendered maths: {}", page.display());
    Ok(())
}

//! Repository hygiene, as a test (rust-analyzer's `tidy`): the maths the code cites is in
//! the repository and every citation resolves; nothing refers to documents outside it.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// The text files of the repository that people read: sources, manifests, docs, scripts.
fn text_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if name.starts_with('.') && name != ".ci" || name == "target" {
                continue;
            }
            if path.is_dir() {
                walk(&path, out);
            } else if ["rs", "md", "toml", "py", "sh", "html", "json"]
                .iter()
                .any(|e| name.ends_with(&format!(".{e}")))
                || name == "run"
            {
                out.push(path);
            }
        }
    }
    let mut out = Vec::new();
    walk(&root(), &mut out);
    out
}

/// The anchors `<a id="…">` of docs/maths.md.
fn anchors() -> BTreeSet<String> {
    let text = std::fs::read_to_string(root().join("docs/maths.md")).unwrap();
    text.split("<a id=\"")
        .skip(1)
        .map(|s| s[..s.find('"').unwrap()].to_string())
        .collect()
}

/// The anchors cited in `text`: `maths#x` (intra-doc links and file links) and, in the
/// maths itself, `](#x)`.
fn citations(text: &str, own: bool) -> Vec<String> {
    let mut out = Vec::new();
    let patterns: &[&str] = if own {
        &["](#"]
    } else {
        &["maths#", "maths.md#"]
    };
    for pattern in patterns {
        for piece in text.split(pattern).skip(1) {
            let end = piece
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
                .unwrap_or(piece.len());
            out.push(piece[..end].to_string());
        }
    }
    out
}

#[test]
fn every_equation_citation_resolves_to_an_anchor_of_the_maths() {
    let anchors = anchors();
    assert!(anchors.len() > 30, "{anchors:?}");
    for eq in [
        "eq-1", "eq-2", "eq-3", "eq-4", "eq-5", "eq-6", "eq-8", "eq-9", "eq-10", "eq-11",
    ] {
        assert!(anchors.contains(eq), "docs/maths.md has no anchor {eq}");
    }
    let mut cited = 0;
    for path in text_files() {
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        if path.ends_with("tests/tests/tidy.rs") {
            continue;
        }
        let own = path.ends_with("docs/maths.md");
        for anchor in citations(&text, own) {
            cited += 1;
            assert!(
                anchors.contains(&anchor),
                "{}: cites maths#{anchor}, which docs/maths.md does not define",
                path.display()
            );
        }
    }
    assert!(cited > 100, "only {cited} citations found");
}

#[test]
fn nothing_refers_to_documents_outside_the_repository() {
    for path in text_files() {
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        if path.ends_with("tests/tests/tidy.rs") {
            continue;
        }
        for (n, line) in text.lines().enumerate() {
            let at = format!("{}:{}", path.display(), n + 1);
            assert!(
                !line.contains("../shared"),
                "{at} refers to ../shared: {line}"
            );
            // the source's restatement was called SPEC; the repository has docs/maths.md
            let spec = line
                .split(|c: char| !c.is_ascii_alphanumeric())
                .any(|w| w == "SPEC");
            assert!(
                !spec,
                "{at} cites SPEC, a document outside the repository: {line}"
            );
        }
    }
}

#[test]
fn every_crate_documents_the_same_maths() {
    let maths = std::fs::read_to_string(root().join("docs/maths.md")).unwrap();
    for krate in [
        "poly",
        "time",
        "quat",
        "spherical",
        "translation",
        "nurbs",
        "motion",
        "example",
    ] {
        let copy = root().join("crates").join(krate).join("maths.md");
        assert_eq!(
            std::fs::read_to_string(&copy).unwrap(),
            maths,
            "{} must be a link to docs/maths.md",
            copy.display()
        );
        let lib =
            std::fs::read_to_string(root().join("crates").join(krate).join("src/lib.rs")).unwrap();
        assert!(
            lib.contains("#[doc = include_str!(\"../maths.md\")]\npub mod maths {}"),
            "crates/{krate} does not expose the maths"
        );
    }
}

/// ARCHITECTURE.md: the facade adds no numerics of its own. What a test can see of that: none
/// of the kernels that have a home below (binomial tables, de Casteljau's convex
/// combinations, Estrin's powers, quadrature rules, linear solves, stencils) is written in
/// the facade's sources, and it does not depend on the linear-algebra crate.
#[test]
fn the_facade_writes_no_numerical_kernel() {
    let dir = root().join("crates/motion/src");
    let markers = [
        ("BINOMIAL", "a binomial table (poly's bernstein_product)"),
        (
            "(1.0 - t)",
            "a de Casteljau step (poly's bernstein_point / bernstein_split)",
        ),
        ("t2 * t2", "Estrin's powers (poly's Poly::eval_estrin)"),
        ("GaussLegendre", "a quadrature rule (poly)"),
        ("integrate_adaptive", "adaptive quadrature (poly)"),
        ("lagrange", "a derivative stencil (poly)"),
        ("faer", "a linear solve (translation)"),
        ("insert_knot", "knot insertion (nurbs)"),
    ];
    let mut found = Vec::new();
    let sources: Vec<PathBuf> = text_files()
        .into_iter()
        .filter(|p| p.starts_with(&dir) && p.extension().is_some_and(|e| e == "rs"))
        .collect();
    assert!(
        sources.len() >= 5,
        "the facade's sources not found under {}",
        dir.display()
    );
    for path in sources {
        let text = std::fs::read_to_string(&path).unwrap();
        for (marker, home) in markers {
            if text.contains(marker) {
                found.push(format!("{}: `{marker}`, {home}", path.display()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "numerics in the facade:\n{}",
        found.join("\n")
    );
    let manifest = std::fs::read_to_string(root().join("crates/motion/Cargo.toml")).unwrap();
    assert!(!manifest.contains("faer"), "the facade depends on faer");
}

/// No control characters but line ends and tabs, and no TeX command cut by one: a string
/// escape such as `\v` or `\r` written through a script turns `\varepsilon` into a vertical
/// tab and `arepsilon`, and `\rvert` into a line break and `vert`, which KaTeX then shows
/// as text.
#[test]
fn no_control_characters_or_cut_tex_commands() {
    for path in text_files() {
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        // (a fuzzer's corpus is bytes for a program, not text for people)
        if path.components().any(|c| c.as_os_str() == "corpus") {
            continue;
        }
        for (n, line) in text.lines().enumerate() {
            let at = format!("{}:{}", path.display(), n + 1);
            assert!(
                !line
                    .chars()
                    .any(|c| c.is_control() && c != '\t' && c != '\r'),
                "{at} holds a control character: {line:?}"
            );
            if path.extension().is_some_and(|e| e == "md") {
                let cut = ["vert", "ight", "arepsilon", "heta", "imes", "rac{"]
                    .iter()
                    .any(|w| {
                        line.strip_prefix(w).is_some_and(|rest| {
                            !rest.starts_with(|c: char| c.is_ascii_alphabetic())
                        })
                    });
                assert!(
                    !cut,
                    "{at} starts with a TeX command cut by an escape: {line}"
                );
            }
        }
    }
}

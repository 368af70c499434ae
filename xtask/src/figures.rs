//! `cargo xtask figures [--check]`: the figures the README shows, drawn by `ratmotion`
//! (the worked example, the five-position example) and by the convergence study of
//! `rational_motion_tests::convergence`. `--check` draws them into a scratch directory and
//! fails if any differs from the committed one.

use rational_motion_tests::convergence::{KEYS, Series, study};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

const DIR: &str = "docs/figures";

/// The files this task writes, relative to `docs/figures`.
const FILES: [&str; 5] = [
    "spec-example.svg",
    "five-positions.motion.json",
    "five-positions-coupled.svg",
    "convergence.svg",
    "approximation.svg",
];

/// The variable naming a `ratmotion` binary to draw with instead of `cargo run`'s: `.ci/run`
/// sets it to the one its test stage built, since `cargo run -p rational-motion-cli`
/// resolves the dependencies' features for that package alone and would rebuild them.
const RATMOTION_VAR: &str = "RATMOTION_BIN";

fn ratmotion(root: &Path, args: &[&str]) -> Result<(), String> {
    let mut command = match std::env::var_os(RATMOTION_VAR) {
        Some(binary) => Command::new(binary),
        None => {
            let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
            // the dev profile (optimised; the one CI builds), so that --check compares
            // like with like
            let mut c = Command::new(cargo);
            c.args([
                "run",
                "--quiet",
                "-p",
                "rational-motion-cli",
                "--bin",
                "ratmotion",
                "--",
            ]);
            c
        }
    };
    let status = command
        .current_dir(root)
        .args(args)
        .status()
        .map_err(|e| format!("cannot run ratmotion (cargo, or ${RATMOTION_VAR}): {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`ratmotion {}` failed", args.join(" ")))
    }
}

/// Draws every figure into `out`.
fn draw(root: &Path, out: &Path) -> Result<Vec<Series>, String> {
    let s = |p: &Path| p.to_string_lossy().into_owned();
    // 1. the worked example: the source's figures, one panel pair per method
    ratmotion(root, &["demo", "--svg", &s(&out.join("spec-example.svg"))])?;
    // 2. the five-position example (the committed input file), coupled degree 6: every
    //    point moves G¹
    let input = root.join(DIR).join("five-positions.json");
    let motion = out.join("five-positions.motion.json");
    ratmotion(
        root,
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
    ratmotion(
        root,
        &[
            "plot",
            &s(&motion),
            "-o",
            &s(&out.join("five-positions-coupled.svg")),
            "--point",
            "1,1,1",
        ],
    )?;
    // 3. the convergence study
    let series = study();
    std::fs::write(out.join("convergence.svg"), convergence_svg(&series))
        .map_err(|e| format!("writing convergence.svg: {e}"))?;
    // 4. the approximation's keys against SciPy's uniform stride, from the table that
    //    `benches/compare/approximate.py --write` measured (SciPy's side needs Python)
    let table = root.join(DIR).join("approximation.json");
    let text = std::fs::read_to_string(&table).map_err(|e| {
        format!(
            "{}: {e} (benches/compare/approximate.py --write makes it)",
            table.display()
        )
    })?;
    let rows: Vec<ApproximationRow> =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", table.display()))?;
    std::fs::write(out.join("approximation.svg"), approximation_svg(&rows))
        .map_err(|e| format!("writing approximation.svg: {e}"))?;
    Ok(series)
}

pub(crate) fn run(args: &[String]) -> Result<(), String> {
    let check = match args {
        [] => false,
        [a] if a == "--check" => true,
        _ => {
            return Err(format!(
                "`cargo xtask figures` takes only --check, got {args:?}"
            ));
        }
    };
    let root = crate::workspace_root();
    let dir = root.join(DIR);
    if check {
        let scratch: PathBuf = std::env::temp_dir().join(format!("figures-{}", std::process::id()));
        std::fs::create_dir_all(&scratch).map_err(|e| format!("{}: {e}", scratch.display()))?;
        draw(&root, &scratch)?;
        let mut stale = Vec::new();
        for f in FILES {
            let new = std::fs::read(scratch.join(f)).map_err(|e| format!("{f}: {e}"))?;
            let old = std::fs::read(dir.join(f)).unwrap_or_default();
            if new != old {
                stale.push(f);
            }
        }
        let _ = std::fs::remove_dir_all(&scratch);
        if stale.is_empty() {
            println!("figures in {DIR} are up to date");
            return Ok(());
        }
        return Err(format!(
            "figures out of date in {DIR}: {}; run `cargo xtask figures` and commit them",
            stale.join(", ")
        ));
    }
    std::fs::create_dir_all(&dir).map_err(|e| format!("creating {DIR}: {e}"))?;
    let series = draw(&root, &dir)?;
    println!("measured orders (last two halvings of the spacing):");
    for s in &series {
        println!(
            "  {:<55} rotation {:.1}, centre {:.1}",
            format!(
                "{} ({})",
                s.name,
                if s.exact { "exact data" } else { "estimated" }
            ),
            Series::order(&s.rotation),
            Series::order(&s.centre)
        );
    }
    println!("wrote {}", FILES.map(|f| format!("{DIR}/{f}")).join(", "));
    Ok(())
}

/// A log axis's horizontal grid lines and labels, one per decade $10^e$, $e$ = `lo` … `hi`,
/// across the panel from `x0` over the width `pw`; `sy` places a value, `label` names it.
fn decades(
    svg: &mut String,
    (x0, pw): (f64, f64),
    (lo, hi): (f64, f64),
    sy: impl Fn(f64) -> f64,
    label: impl Fn(f64) -> String,
) {
    let mut e = lo;
    while e <= hi {
        let y = sy(10f64.powf(e));
        let _ = writeln!(
            svg,
            r##"<line x1="{x0}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#ddd"/><text x="{:.2}" y="{:.2}" font-size="11" text-anchor="end">{}</text>"##,
            x0 + pw,
            x0 - 6.0,
            y + 4.0,
            label(e)
        );
        e += 1.0;
    }
}

/// A figure's opening: the `svg` element of width `w` and height `h`, a white background
/// and the `title` centred on top.
fn svg_page(w: f64, h: f64, title: &str) -> String {
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#
    );
    let _ = writeln!(svg, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="24" font-size="16" text-anchor="middle">{title}</text>"#,
        w / 2.0
    );
    svg
}

/// A panel's labels, for the panel at `(x0, y0)` of size `pw` × `ph`: the x axis's label
/// below it and its `title` `gap` above it.
fn panel_labels(
    svg: &mut String,
    (x0, y0, pw, ph): (f64, f64, f64, f64),
    x_label: &str,
    title: &str,
    gap: f64,
) {
    let _ = writeln!(
        svg,
        r#"<text x="{:.2}" y="{:.2}" font-size="13" text-anchor="middle">{x_label}</text>"#,
        x0 + pw / 2.0,
        y0 + ph + 34.0
    );
    let _ = writeln!(
        svg,
        r#"<text x="{:.2}" y="{:.2}" font-size="14" text-anchor="middle">{title}</text>"#,
        x0 + pw / 2.0,
        y0 - gap
    );
}

const COLOURS: [&str; 5] = ["#c81e1e", "#1f5fa8", "#2e8b57", "#8e44ad", "#d35400"];

/// The log–log figure: rotation (left) and centre (right) errors against segments.
fn convergence_svg(series: &[Series]) -> String {
    let mut svg = svg_page(
        1000.0,
        580.0,
        "Largest errors on a tumbling body against the number of keys (solid: exact derivative data, dashed: estimated)",
    );
    let segments: Vec<f64> = KEYS.iter().map(|k| *k as f64).collect();
    for (panel, (title, pick)) in [
        (
            "rotation error (rad)",
            (|s: &Series| s.rotation.clone()) as fn(&Series) -> Vec<f64>,
        ),
        ("centre error", |s: &Series| s.centre.clone()),
    ]
    .into_iter()
    .enumerate()
    {
        let (x0, y0, pw, ph) = (70.0 + panel as f64 * 480.0, 50.0, 400.0, 330.0);
        let values: Vec<f64> = series.iter().flat_map(pick).filter(|v| *v > 0.0).collect();
        let lo = values
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min)
            .log10()
            .floor();
        let hi = values.iter().cloned().fold(0.0, f64::max).log10().ceil();
        let (xl, xh) = (segments[0].log2(), segments[segments.len() - 1].log2());
        let sx = |n: f64| x0 + (n.log2() - xl) / (xh - xl) * pw;
        let sy = |v: f64| y0 + (hi - v.log10()) / (hi - lo) * ph;
        let _ = writeln!(
            svg,
            r##"<rect x="{x0}" y="{y0}" width="{pw}" height="{ph}" fill="none" stroke="#888"/>"##
        );
        // decades on y, the segment counts on x
        decades(&mut svg, (x0, pw), (lo, hi), sy, |e| format!("1e{e}"));
        for n in &segments {
            let x = sx(*n);
            let _ = writeln!(
                svg,
                r##"<line x1="{x:.2}" y1="{y0}" x2="{x:.2}" y2="{:.2}" stroke="#eee"/><text x="{x:.2}" y="{:.2}" font-size="11" text-anchor="middle">{n}</text>"##,
                y0 + ph,
                y0 + ph + 16.0
            );
        }
        panel_labels(&mut svg, (x0, y0, pw, ph), "number of keys", title, 8.0);
        for (i, s) in series.iter().enumerate() {
            let baseline = s.name.starts_with("baseline");
            let colour = if baseline {
                "#222"
            } else {
                COLOURS[i % COLOURS.len()]
            };
            let dash = if s.exact {
                ""
            } else {
                r#" stroke-dasharray="6 4""#
            };
            let points: Vec<String> = segments
                .iter()
                .zip(pick(s))
                .filter(|(_, v)| *v > 0.0)
                .map(|(n, v)| format!("{:.2},{:.2}", sx(*n), sy(v)))
                .collect();
            let _ = writeln!(
                svg,
                r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="{}"{dash}/>"#,
                points.join(" "),
                if baseline { 2.5 } else { 1.6 }
            );
        }
    }
    // the legend: one entry per method (colour), the baseline, the orders
    let mut y = 430.0;
    let methods: Vec<&Series> = series.iter().filter(|s| s.exact).collect();
    for (i, s) in methods.iter().enumerate() {
        let estimated = series
            .iter()
            .find(|t| !t.exact && t.name == s.name)
            .map_or(f64::NAN, |t| Series::order(&t.centre));
        let x = 70.0 + (i % 2) as f64 * 460.0;
        if i > 0 && i % 2 == 0 {
            y += 22.0;
        }
        let _ = writeln!(
            svg,
            r#"<line x1="{x}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{}" stroke-width="2"/><text x="{:.2}" y="{y:.2}" font-size="12">{}: centre order {:.1} exact, {:.1} estimated</text>"#,
            y - 4.0,
            x + 24.0,
            y - 4.0,
            COLOURS[i % COLOURS.len()],
            x + 30.0,
            s.name,
            Series::order(&s.centre),
            estimated
        );
    }
    if let Some(b) = series.iter().find(|s| s.name.starts_with("baseline")) {
        y += 22.0;
        let _ = writeln!(
            svg,
            r##"<line x1="70" y1="{:.2}" x2="94" y2="{:.2}" stroke="#222" stroke-width="2.5" stroke-dasharray="6 4"/><text x="100" y="{y:.2}" font-size="12">baseline, slerp between keys and a natural cubic spline on the key index: orders {:.1} (rotation), {:.1} (centre)</text>"##,
            y - 4.0,
            y - 4.0,
            Series::order(&b.rotation),
            Series::order(&b.centre)
        );
    }
    // the rotation: one spherical part per layout, the same for every method of the triple
    // layout
    let rotation_order = |name: &str, exact: bool| {
        series
            .iter()
            .find(|s| s.exact == exact && s.name.starts_with(name))
            .map_or(f64::NAN, |s| Series::order(&s.rotation))
    };
    y += 22.0;
    let _ = writeln!(
        svg,
        r#"<text x="70" y="{y:.2}" font-size="12">rotation: key layout order {:.1} with exact velocities, {:.1} with estimated; triple layout (every method) {:.1} and {:.1}</text>"#,
        rotation_order("key layout", true),
        rotation_order("key layout", false),
        rotation_order("natural, triple", true),
        rotation_order("natural, triple", false),
    );
    svg.push_str("</svg>\n");
    svg
}

/// One row of `docs/figures/approximation.json`.
#[derive(serde::Deserialize)]
struct ApproximationRow {
    log: String,
    tolerance_m: f64,
    ours: usize,
    scipy: usize,
}

/// Keys against the position tolerance, ours and SciPy's best uniform stride, one panel per
/// log (log–log).
fn approximation_svg(rows: &[ApproximationRow]) -> String {
    let mut logs: Vec<&str> = Vec::new();
    for r in rows {
        if !logs.contains(&r.log.as_str()) {
            logs.push(&r.log);
        }
    }
    let mut svg = svg_page(
        1000.0,
        460.0,
        "Keys needed to meet a tolerance at every sample: ratmotion approximate (red) and SciPy's best uniform stride (blue)",
    );
    for (panel, log) in logs.iter().enumerate() {
        let mine: Vec<&ApproximationRow> = rows.iter().filter(|r| r.log == *log).collect();
        let (x0, y0, pw, ph) = (70.0 + panel as f64 * 480.0, 60.0, 400.0, 300.0);
        let tl: Vec<f64> = mine.iter().map(|r| r.tolerance_m.log10()).collect();
        let (xl, xh) = (
            tl.iter().cloned().fold(f64::INFINITY, f64::min),
            tl.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
        );
        let counts = mine.iter().flat_map(|r| [r.ours, r.scipy]);
        let lo = counts.clone().min().unwrap_or(1).max(1) as f64;
        let hi = counts.max().unwrap_or(10) as f64;
        let (yl, yh) = (lo.log10().floor(), hi.log10().ceil());
        let sx = |t: f64| x0 + (t.log10() - xl) / (xh - xl).max(1e-9) * pw;
        let sy = |k: f64| y0 + (yh - k.log10()) / (yh - yl) * ph;
        let _ = writeln!(
            svg,
            r##"<rect x="{x0}" y="{y0}" width="{pw}" height="{ph}" fill="none" stroke="#888"/>"##
        );
        decades(&mut svg, (x0, pw), (yl, yh), sy, |e| {
            format!("{}", 10f64.powf(e))
        });
        for r in &mine {
            let x = sx(r.tolerance_m);
            let _ = writeln!(
                svg,
                r##"<line x1="{x:.2}" y1="{y0}" x2="{x:.2}" y2="{:.2}" stroke="#eee"/><text x="{x:.2}" y="{:.2}" font-size="11" text-anchor="middle">{} mm</text>"##,
                y0 + ph,
                y0 + ph + 16.0,
                // micrometres at most: 0.3 mm, not its binary neighbour
                (r.tolerance_m * 1e6).round() / 1e3
            );
        }
        panel_labels(
            &mut svg,
            (x0, y0, pw, ph),
            "position tolerance (the angle scales with it)",
            log,
            10.0,
        );
        for (colour, pick) in [
            (
                "#c81e1e",
                (|r: &ApproximationRow| r.ours) as fn(&ApproximationRow) -> usize,
            ),
            ("#1f5fa8", |r: &ApproximationRow| r.scipy),
        ] {
            let points: Vec<String> = mine
                .iter()
                .map(|r| format!("{:.2},{:.2}", sx(r.tolerance_m), sy(pick(r) as f64)))
                .collect();
            let _ = writeln!(
                svg,
                r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"/>"#,
                points.join(" ")
            );
            for p in &points {
                let (x, y) = p.split_once(',').unwrap_or(("0", "0"));
                let _ = writeln!(svg, r#"<circle cx="{x}" cy="{y}" r="3" fill="{colour}"/>"#);
            }
        }
    }
    svg.push_str("</svg>\n");
    svg
}

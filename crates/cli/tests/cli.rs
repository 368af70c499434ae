//! The `ratmotion` binary end to end: every subcommand, its errors, atomic output.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub(crate) fn ratmotion(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ratmotion"))
        .args(args)
        .output()
        .unwrap()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub(crate) fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh directory for one test, removed when the test passes (kept, and its path
/// printed, when it fails, to look at what the binary wrote).
pub(crate) struct Scratch(PathBuf);

impl Scratch {
    /// `ratmotion-{kind}-{process}-{name}` in the system's temporary directory, emptied.
    pub(crate) fn new(kind: &str, name: &str) -> Self {
        let d =
            std::env::temp_dir().join(format!("ratmotion-{kind}-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        Self(d)
    }
}

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if std::thread::panicking() {
            eprintln!("the test's files are kept in {}", self.0.display());
        } else {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// A fresh directory for one test of this file.
pub(crate) fn scratch(name: &str) -> Scratch {
    Scratch::new("cli", name)
}

pub(crate) fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// The worked example's five positions as an input file.
fn five_positions_file(dir: &Path) -> PathBuf {
    let path = dir.join("input.json");
    let text = rational_motion::format::positions_to_json(&five()).unwrap();
    std::fs::write(&path, text).unwrap();
    path
}

fn five() -> Vec<rational_motion::Position> {
    rational_motion_cli::demo::positions(&[0.0, 0.5, 1.0, 1.5, 2.0])
}

/// `positions` without their velocity data, at `times`, written to `keys.json` in `dir` and
/// fitted by `ratmotion fit` into `keys.motion.json`: the keys, the motion's path and the
/// fit's standard error.
fn timed_pose_only_fit(
    dir: &Path,
    positions: Vec<rational_motion::Position>,
    times: &[f64],
) -> (Vec<rational_motion::Position>, PathBuf, String) {
    let keys: Vec<rational_motion::Position> = positions
        .into_iter()
        .zip(times)
        .map(|(p, t)| {
            rational_motion::Position {
                velocity: None,
                tangent: None,
                ..p
            }
            .at_time(*t)
        })
        .collect();
    let input = dir.join("keys.json");
    std::fs::write(
        &input,
        rational_motion::format::positions_to_json(&keys).unwrap(),
    )
    .unwrap();
    let motion = dir.join("keys.motion.json");
    let o = ratmotion(&["fit", p(&input), "-o", p(&motion)]);
    assert!(o.status.success(), "{}", stderr(&o));
    (keys, motion, stderr(&o))
}

fn fitted(dir: &Path, extra: &[&str]) -> PathBuf {
    let input = five_positions_file(dir);
    let out = dir.join("motion.json");
    let mut args = vec!["fit", p(&input), "-o", p(&out)];
    args.extend_from_slice(extra);
    let o = ratmotion(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    out
}

#[test]
fn demo_table_and_json() {
    let o = ratmotion(&["demo"]);
    assert!(o.status.success());
    let t = stdout(&o);
    for needle in [
        "t₂ = 0.660460",
        "2200.204184",
        "916.322001",
        "443.832851",
        "422.868784",
        "δ = 1/3",
        "δ = 2/3",
        "-4.504772",
    ] {
        assert!(t.contains(needle), "missing {needle} in\n{t}");
    }
    // the source's "original curve" row, to its two printed decimals
    let original: Vec<f64> = t
        .lines()
        .filter(|l| l.trim_start().starts_with("original curve "))
        .map(|l| l.split_whitespace().last().unwrap().parse().unwrap())
        .collect();
    assert_eq!(original.len(), 3, "{t}");
    for (value, printed) in original
        .iter()
        .zip(rational_motion::example::ORIGINAL_CURVE_ENERGY)
    {
        assert!((value - printed).abs() < 0.005, "{value} against {printed}");
    }
    let o = ratmotion(&["demo", "--json", "--delta", "0.5"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["delta"], 0.5);
    assert!((v["spherical"]["t2"].as_f64().unwrap() - 0.660460240777).abs() < 1e-11);
    assert_eq!(v["spherical"]["phi"].as_array().unwrap().len(), 3);
    assert_eq!(v["spherical"]["admissible"], true);
    assert!((v["methods"]["deg6"]["energy"].as_f64().unwrap() - 422.8687842542).abs() < 1e-6);
    assert_eq!(v["methods"]["deg6"]["e"].as_array().unwrap().len(), 3);
    assert!(v["methods"]["deg5"].get("e").is_none());
    for m in ["fixed", "deg4", "deg5", "deg6"] {
        assert_eq!(v["methods"][m]["beta"].as_array().unwrap().len(), 3, "{m}");
    }
    let o = ratmotion(&["demo", "--json", "--delta", "1.5"]);
    assert!(!o.status.success());
    assert_eq!(
        stderr(&o).trim(),
        "error: the energy weight δ = 1.5 must lie in [0, 1]"
    );
}

#[test]
fn demo_svg() {
    let d = scratch("demo-svg");
    let f = d.join("demo.svg");
    let o = ratmotion(&["demo", "--svg", p(&f)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&f).unwrap();
    assert!(svg.starts_with("<svg"));
    // one panel pair per method, and the legend naming both centre curves
    for name in [
        "(a) degree 5",
        "(b) degree 4",
        "(c) degree 5",
        "(d) degree 6",
    ] {
        assert_eq!(svg.matches(name).count(), 2, "{name}");
    }
    assert!(svg.contains("original centre curve (bold)"));
    assert!(svg.contains("centre of the G¹ Hermite motion (thin)"));
    assert!(
        svg.contains("E = 443.83"),
        "the panels show each method's energy"
    );
    svg_is_sub_pixel_and_labels_are_inside(&svg);
    // to standard output: the figure alone, byte for byte the file's
    let o = ratmotion(&["demo", "--svg", "-"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o), svg);
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
    let o = ratmotion(&["demo", "--json", "--svg", "-"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("give --svg a file"), "{}", stderr(&o));
}

/// The attribute `name` of an SVG element's text.
fn attribute(element: &str, name: &str) -> Option<f64> {
    let start = element.find(&format!(" {name}=\""))? + name.len() + 3;
    element[start..].split('"').next()?.parse().ok()
}

/// Curves are drawn with sub-pixel coordinates (not snapped to whole pixels), and every
/// text element lies inside the canvas (its estimated extent at 0.55 em per glyph).
fn svg_is_sub_pixel_and_labels_are_inside(svg: &str) {
    let head = svg.split('>').next().unwrap();
    let (w, h) = (
        attribute(head, "width").unwrap(),
        attribute(head, "height").unwrap(),
    );
    let coordinates: Vec<f64> = svg
        .split("points=\"")
        .skip(1)
        .flat_map(|rest| rest.split('"').next().unwrap().split([' ', ',']))
        .map(|x| x.parse::<f64>().unwrap())
        .collect();
    assert!(coordinates.len() > 1000);
    let fractional = coordinates.iter().filter(|x| x.fract() != 0.0).count();
    assert!(
        fractional * 10 > coordinates.len() * 8,
        "{fractional} of {}",
        coordinates.len()
    );
    let mut texts = 0;
    for element in svg.split("<text").skip(1) {
        texts += 1;
        let (x, y) = (
            attribute(element, "x").unwrap(),
            attribute(element, "y").unwrap(),
        );
        let size = attribute(element, "font-size").unwrap();
        let content = element
            .split('>')
            .nth(1)
            .unwrap()
            .split('<')
            .next()
            .unwrap();
        let width = content.chars().count() as f64 * size * 0.55;
        let left = if element.contains("text-anchor=\"middle\"") {
            x - width / 2.0
        } else if element.contains("text-anchor=\"end\"") {
            x - width
        } else {
            x
        };
        assert!(
            left >= 0.0 && left + width <= w && y - size >= 0.0 && y <= h,
            "text {content:?} at ({x}, {y}) sticks out of {w} x {h}"
        );
    }
    assert!(texts > 10);
}

#[test]
fn fit_writes_a_motion_file_that_the_library_reads() {
    let d = scratch("fit");
    let out = fitted(&d, &["--method", "deg6", "--coupled", "--delta", "0.5"]);
    let m = rational_motion::RationalMotion::from_json(&std::fs::read_to_string(&out).unwrap())
        .unwrap();
    assert_eq!(m.segment_count(), 2);
    assert_eq!(
        m.info().method,
        rational_motion::Method::Degree6(rational_motion::Coupling::Coupled)
    );
    let total: f64 = m.diagnostics().iter().map(|x| x.energy.total).sum();
    let reference = rational_motion::example::independent::FIVE_COUPLED_DEG6;
    assert!((total - reference).abs() < 1e-8 * reference);
    // no temporary file is left behind
    let leftovers: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn fit_with_fixed_beta_and_pose_only_input() {
    let d = scratch("fit-beta");
    let out = fitted(&d, &["--method", "fixed", "--beta", "1,2,3,2,1"]);
    let m = rational_motion::RationalMotion::from_json(&std::fs::read_to_string(&out).unwrap())
        .unwrap();
    assert_eq!(m.diagnostics()[0].beta, [1.0, 2.0, 3.0]);
    assert_eq!(m.diagnostics()[1].beta, [3.0, 2.0, 1.0]);
    let input = d.join("poses.json");
    let s: Vec<f64> = (0..=8).map(|i| i as f64 / 4.0).collect();
    let poses: Vec<String> = s
        .iter()
        .map(|s| {
            let (q, _) = rational_motion::example::rotation(*s);
            let (c, _) = rational_motion::example::center(*s);
            format!(
                "{{\"center\": [{}, {}, {}], \"rotation\": [{}, {}, {}, {}]}}",
                c.x, c.y, c.z, q.w, q.i, q.j, q.k
            )
        })
        .collect();
    std::fs::write(
        &input,
        format!("{{\"positions\": [{}]}}", poses.join(",\n")),
    )
    .unwrap();
    let o = ratmotion(&["fit", p(&input), "-o", p(&d.join("m2.json"))]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("estimated"));
}

#[test]
fn fit_errors_are_one_line_and_leave_outputs_alone() {
    let d = scratch("fit-errors");
    let out = d.join("motion.json");
    std::fs::write(&out, "previous content").unwrap();
    let bad = d.join("bad.json");
    std::fs::write(
        &bad,
        "{\"positions\": [\n  {\"center\": [0, 0, 0], \"rotation\": [1, 0, 0]}\n]}",
    )
    .unwrap();
    let o = ratmotion(&["fit", p(&bad), "-o", p(&out)]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.contains("bad.json") && e.contains("line 2"), "{e}");
    assert!(!e.contains("panicked") && !e.contains("backtrace"));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "previous content");
    // one position: no motion; an even number in the triple layout: refused with advice
    let input = d.join("one.json");
    let one = rational_motion::format::positions_to_json(&five()[..1]).unwrap();
    std::fs::write(&input, one).unwrap();
    let o = ratmotion(&["fit", p(&input), "-o", p(&out)]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("1 position given: a motion needs at least 2 positions"),
        "{}",
        stderr(&o)
    );
    let input = d.join("four.json");
    let four = rational_motion::format::positions_to_json(&five()[..4]).unwrap();
    std::fs::write(&input, four).unwrap();
    let o = ratmotion(&["fit", p(&input), "--layout", "triples", "-o", p(&out)]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("4 positions: the triple layout needs an odd number"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "previous content");
    // --beta with the wrong count, and with a method that chooses β itself
    let input = five_positions_file(&d);
    let o = ratmotion(&[
        "fit",
        p(&input),
        "--method",
        "fixed",
        "--beta",
        "1,2",
        "-o",
        p(&out),
    ]);
    assert!(
        stderr(&o).contains("2 fixed tangent lengths β given for 5 positions"),
        "{}",
        stderr(&o)
    );
    let o = ratmotion(&["fit", p(&input), "--beta", "1,1,1,1,1", "-o", p(&out)]);
    assert!(stderr(&o).contains("--beta"), "{}", stderr(&o));
    let o = ratmotion(&[
        "fit",
        p(&input),
        "--method",
        "deg4",
        "--coupled",
        "-o",
        p(&out),
    ]);
    assert!(
        stderr(&o).contains("--method deg4 cannot be --coupled"),
        "{}",
        stderr(&o)
    );
    let o = ratmotion(&["fit", p(&d.join("missing.json")), "-o", p(&out)]);
    assert!(
        stderr(&o).starts_with("error: cannot read"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "previous content");
}

#[test]
fn sample_csv() {
    let d = scratch("sample");
    let m = fitted(&d, &[]);
    // without a way to choose the rows, the error names all four (not --per-segment alone),
    // and two of them together are refused
    let o = ratmotion(&["sample", p(&m)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("<--per-segment <K>|--dt <DT>|--times <FILE>|--arc-length <STEP>>"),
        "{}",
        stderr(&o)
    );
    for (a, b) in [("--per-segment", "--dt"), ("--times", "--arc-length")] {
        let o = ratmotion(&["sample", p(&m), a, "1", b, "1"]);
        assert_eq!(o.status.code(), Some(2));
        assert!(stderr(&o).contains("cannot be used with"), "{}", stderr(&o));
    }
    let o = ratmotion(&["sample", p(&m), "--per-segment", "5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = stdout(&o);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "u,cx,cy,cz,qw,qx,qy,qz");
    assert_eq!(lines.len(), 1 + 2 * 5 + 1);
    let motion =
        rational_motion::RationalMotion::from_json(&std::fs::read_to_string(&m).unwrap()).unwrap();
    for line in &lines[1..] {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let pose = motion.pose(v[0]).unwrap();
        assert!(
            (pose.translation.vector - rational_motion::nalgebra::Vector3::new(v[1], v[2], v[3]))
                .norm()
                < 1e-15
        );
        assert!((v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7] - 1.0).abs() < 1e-15);
    }
    let out = d.join("s.csv");
    let o = ratmotion(&[
        "sample",
        p(&m),
        "--per-segment",
        "2",
        "--point",
        "-1,0.5,2",
        "-o",
        p(&out),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(&out).unwrap();
    assert!(csv.starts_with("u,cx,cy,cz,qw,qx,qy,qz,px,py,pz\n"));
    assert_eq!(csv.lines().count(), 6);
    let o = ratmotion(&["sample", p(&m), "--per-segment", "0"]);
    assert!(!o.status.success());
    let o = ratmotion(&["sample", p(&m), "--per-segment", "2", "--point", "1,2"]);
    assert!(
        stderr(&o).contains("expected 3 comma-separated numbers"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn check_reports_kinks_of_local_fits_and_none_for_coupled() {
    let d = scratch("check");
    let local = fitted(&d, &["--method", "deg5"]);
    let o = ratmotion(&["check", p(&local)]);
    // the kinks fail the check: exit status 1 (errors are 2)
    assert_eq!(o.status.code(), Some(1));
    let t = stdout(&o);
    assert!(
        t.contains("segment 0: t₂ =") && t.contains("junction at position 2"),
        "{t}"
    );
    assert!(
        t.contains("problem: junction at position 2: the body point")
            && t.contains("fit with --method natural (the default) or with --coupled")
            && t.contains("FAILS: 1 problem"),
        "{t}"
    );
    // --quiet: the problems and the verdict only
    let o = ratmotion(&["check", p(&local), "--quiet"]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(stdout(&o).lines().count(), 2, "{}", stdout(&o));
    let o = ratmotion(&["check", p(&local), "--json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["ok"], false);
    assert!(v["junctions"][0]["worst_corner_angle"].as_f64().unwrap() > 0.01);
    let coupled = d.join("coupled.json");
    let input = five_positions_file(&d);
    assert!(
        ratmotion(&[
            "fit",
            p(&input),
            "--method",
            "deg5",
            "--coupled",
            "-o",
            p(&coupled)
        ])
        .status
        .success()
    );
    let o = ratmotion(&["check", p(&coupled), "--json", "--box", "-1,-1,-1,1,1,1"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["ok"], true, "{v}");
    assert!(v["junctions"][0]["worst_corner_angle"].as_f64().unwrap() < 1e-8);
    // the default (natural β, one per position) is G¹ for every point too
    let default = fitted(&d, &[]);
    let o = ratmotion(&["check", p(&default), "--json", "--box", "-1,-1,-1,1,1,1"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["ok"], true, "{v}");
    // and --coupled is refused with it, saying why
    let o = ratmotion(&["fit", p(&input), "--coupled", "-o", p(&coupled)]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("does not apply to --method natural"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn export_and_plot() {
    let d = scratch("export");
    let m = fitted(&d, &["--method", "deg6"]);
    let o = ratmotion(&["export", p(&m), "--point", "1,0.5,-0.7"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["format"], "rational-motion-export");
    assert_eq!(v["version"], 2);
    assert_eq!(v["kind"], "bezier");
    assert_eq!(v["units"], "mm");
    assert_eq!(v["fit"]["method"], "deg6");
    assert_eq!(v["degree"], 6);
    let pieces = v["paths"][0]["pieces"].as_array().unwrap();
    assert_eq!(pieces.len(), 2);
    assert_eq!(pieces[1]["u"], serde_json::json!([1.0, 2.0]));
    assert_eq!(pieces[0]["control_points"].as_array().unwrap().len(), 7);
    let motion = &v["motion"];
    assert_eq!(
        motion["segments"][0]["control_quaternions"]
            .as_array()
            .unwrap()
            .len(),
        4
    );
    // the orientations at the five positions are unit quaternions at the data
    let orientations = motion["orientations"].as_array().unwrap();
    assert_eq!(orientations.len(), 5);
    let data = five();
    for (o, position) in orientations.iter().zip(&data) {
        let q: Vec<f64> = o["quaternion"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let given = position.rotation.normalize();
        let dot = (q[0] * given.w + q[1] * given.i + q[2] * given.j + q[3] * given.k).abs();
        assert!((dot - 1.0).abs() < 1e-12, "{o} against {given:?}");
    }
    // several points, one NURBS each, with the continuity per knot: deg6 local kinks
    let o = ratmotion(&[
        "export",
        p(&m),
        "--point",
        "1,0.5,-0.7",
        "--point",
        "0,0,0",
        "--format",
        "nurbs",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["kind"], "nurbs");
    let paths = v["paths"].as_array().unwrap();
    assert_eq!(paths.len(), 2);
    assert_eq!(paths[0]["knot_continuity"][0]["continuity"], "C0");
    assert_eq!(paths[1]["knot_continuity"][0]["continuity"], "C1");
    let knots = paths[0]["knots"].as_array().unwrap().len();
    let poles = paths[0]["poles"].as_array().unwrap().len();
    assert_eq!(knots, poles + 7);
    // STEP and IGES to files, with the summary on standard error
    for (format, head, unit) in [
        ("step", "ISO-10303-21;", "SI_UNIT($,.METRE.)"),
        ("iges", "body-point paths", ",6,1HM,"),
    ] {
        let out = d.join(format!("paths.{format}"));
        let o = ratmotion(&[
            "export",
            p(&m),
            "--point",
            "1,0.5,-0.7",
            "--format",
            format,
            "--units",
            "m",
            "-o",
            p(&out),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(
            stderr(&o).contains("0 of 1 junction knots C1, 1 kink"),
            "{}",
            stderr(&o)
        );
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(text.starts_with(head), "{format}");
        // `--units m` reaches the file: metres declared, not the default millimetres
        assert!(text.contains(unit), "{format}: no {unit}");
    }
    let svg = d.join("fig.svg");
    let o = ratmotion(&["plot", p(&m), "-o", p(&svg)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let first = std::fs::read_to_string(&svg).unwrap();
    svg_is_sub_pixel_and_labels_are_inside(&first);
    assert!(
        first.contains(">x<") && first.contains(">y<") && first.contains(">z<"),
        "axis titles"
    );
    // another view, a box size and a body point's path: a different figure
    let o = ratmotion(&[
        "plot",
        p(&m),
        "-o",
        p(&svg),
        "--view",
        "-60,40",
        "--box",
        "1,0.5,0.25",
        "--point",
        "1,0.5,-0.7",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let second = std::fs::read_to_string(&svg).unwrap();
    svg_is_sub_pixel_and_labels_are_inside(&second);
    assert!(second.contains("point (1, 0.5, -0.7)"));
    assert_ne!(first, second);
    let o = ratmotion(&["plot", p(&m), "-o", p(&svg), "--view", "0,95"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("elevation"), "{}", stderr(&o));
    // a motion file of another version
    let text = std::fs::read_to_string(&m)
        .unwrap()
        .replacen("\"version\": 1", "\"version\": 7", 1);
    let other = d.join("v7.json");
    std::fs::write(&other, text).unwrap();
    let o = ratmotion(&["check", p(&other)]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("version 7 is not supported"),
        "{}",
        stderr(&o)
    );
    // the positions file where the motion belongs (a newcomer's first mistake): said so,
    // with the command that makes the motion
    let positions = five_positions_file(&d);
    let html = d.join("view.html");
    for command in [
        &["check"][..],
        &["view", "-o", p(&html)],
        &["sample", "--dt", "0.1"],
    ] {
        let o = ratmotion(&[command, &[p(&positions)]].concat());
        assert_eq!(o.status.code(), Some(2), "{command:?}");
        let e = stderr(&o);
        assert!(
            e.contains("is a positions file") && e.contains("ratmotion fit FILE"),
            "{command:?}: {e}"
        );
    }
    assert!(!html.exists());
}

#[test]
fn every_subcommand_has_help() {
    for sub in ["demo", "fit", "sample", "check", "export", "plot", "view"] {
        let o = ratmotion(&[sub, "--help"]);
        assert!(o.status.success(), "{sub}");
        assert!(stdout(&o).contains("Usage: ratmotion"), "{sub}");
    }
    let o = ratmotion(&["--help"]);
    assert!(stdout(&o).contains("fit") && stdout(&o).contains("export"));
}

#[test]
fn version_names_the_commit_of_a_checkout() {
    let o = ratmotion(&["--version"]);
    assert!(o.status.success());
    let version = stdout(&o);
    assert!(
        version.starts_with(&format!("ratmotion {}", env!("CARGO_PKG_VERSION"))),
        "{version}"
    );
    // built in a git checkout (as tests are): the commit it was built at
    let head = Command::new("git")
        .args(["rev-parse", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output();
    if let Ok(head) = head
        && head.status.success()
    {
        let head = String::from_utf8_lossy(&head.stdout);
        assert!(
            version.contains(&format!("(commit {}", &head[..12])),
            "{version} against {head}"
        );
    }
}

#[test]
fn pose_only_turntable_fits_and_check_reports_the_construction() {
    // a box sliding while it turns a quarter turn about z: poses only; in the triple layout
    // the rotation's determinants vanish (one axis), so every segment is chosen by minimal
    // energy
    let d = scratch("turntable");
    let input = d.join("turntable.json");
    let positions: Vec<String> = (0..5)
        .map(|i| {
            let a = 0.25 * std::f64::consts::FRAC_PI_2 * i as f64;
            format!(
                r#"{{"center": [{}, {}, {}], "rotation": [{}, 0, 0, {}]}}"#,
                i as f64,
                0.2 * (i * i) as f64,
                0.05 * (i * i * i) as f64,
                (a / 2.0).cos(),
                (a / 2.0).sin()
            )
        })
        .collect();
    std::fs::write(
        &input,
        format!(r#"{{"positions": [{}]}}"#, positions.join(",")),
    )
    .unwrap();
    let out = d.join("motion.json");
    let o = ratmotion(&["fit", p(&input), "--layout", "triples", "-o", p(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    // (the fit's summary goes to standard error)
    assert!(
        stderr(&o).contains("chosen by minimal energy on 2 of 2 segments"),
        "{}",
        stderr(&o)
    );
    let o = ratmotion(&["check", p(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("rotation by minimal energy, velocities chosen | chosen | chosen")
            && text.contains("ok: continuous, admissible"),
        "{text}"
    );
    let o = ratmotion(&["check", p(&out), "--json"]);
    let report: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(report["segments"][0]["construction"], "minimal energy");
    assert_eq!(report["segments"][1]["velocity_sources"][2], "chosen");
    assert_eq!(report["ok"], true);
    // the motion file records it, and reads back
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(file["segments"][0]["diagnostics"]["closed_form"], false);
    assert!(file["segments"][0]["diagnostics"]["admissibility_margins"].is_null());
}

#[test]
fn check_is_right_for_huge_boxes_and_huge_motions() {
    // the review found false kinks (1.57 rad) for box corners ≥ 1e100 and motions scaled
    // 1e85–1e99, and a false "ok" for corners ≥ 1e160: the angles are now computed scaled.
    // A local fit kinks body points near the centre (not the centre itself: its speed
    // ratio differs, its direction does not); at a corner 1e100 away the path's direction
    // is that of ω × x and its kink is about 1e-100 rad. So with one corner near and seven
    // far, the local fit fails at the near corner, and no far corner adds a false kink.
    let d = scratch("check-huge");
    let default = fitted(&d, &[]);
    let kept = d.join("default.json");
    std::fs::rename(&default, &kept).unwrap();
    let local = fitted(&d, &["--method", "deg5"]);
    for corner in ["1e100", "1e160", "1e300"] {
        let b = format!("-1,-1,-1,{corner},{corner},{corner}");
        let o = ratmotion(&["check", p(&kept), "--json", "--box", &b]);
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        assert_eq!(o.status.code(), Some(0), "natural fit, box {b}: {v}");
        assert!(v["junctions"][0]["worst_corner_angle"].as_f64().unwrap() < 1e-8);
        let o = ratmotion(&["check", p(&local), "--json", "--box", &b]);
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        assert_eq!(o.status.code(), Some(1), "deg5 local fit, box {b}: {v}");
        let worst = &v["junctions"][0];
        assert!(worst["worst_corner_angle"].as_f64().unwrap() > 0.01, "{v}");
        assert_eq!(
            worst["worst_corner"],
            serde_json::json!([-1.0, -1.0, -1.0]),
            "{v}"
        );
    }
    // the whole motion scaled by 1e90 (centres and tangents): still G¹, still passes
    let input = d.join("huge.json");
    let scaled: Vec<_> = five()
        .into_iter()
        .map(|mut x| {
            x.center *= 1e90;
            x.tangent = x.tangent.map(|t| t * 1e90);
            x
        })
        .collect();
    std::fs::write(
        &input,
        rational_motion::format::positions_to_json(&scaled).unwrap(),
    )
    .unwrap();
    let out = d.join("huge-motion.json");
    let o = ratmotion(&["fit", p(&input), "-o", p(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let b = "0,0,0,1e90,1e90,1e90";
    let o = ratmotion(&["check", p(&out), "--json", "--box", b]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(o.status.code(), Some(0), "{v}");
    assert!(v["junctions"][0]["worst_corner_angle"].as_f64().unwrap() < 1e-8);
}

#[test]
fn view_writes_one_self_contained_page_with_the_kinks_marked() {
    let d = scratch("view");
    let local = fitted(&d, &["--method", "deg5"]);
    let page = d.join("view.html");
    let o = ratmotion(&["view", p(&local), "-o", p(&page), "--point", "1,0.5,-0.5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    // nothing from outside: no script sources, no links, no addresses
    assert!(!html.contains("src=") && !html.contains("http://") && !html.contains("https://"));
    // the data: two segments with their exact coefficients, the point, the kink at u = 1
    let data = html
        .split("const DATA = ")
        .nth(1)
        .and_then(|rest| rest.split(";\n").next())
        .unwrap();
    let v: serde_json::Value = serde_json::from_str(data).unwrap();
    assert_eq!(v["segments"].as_array().unwrap().len(), 2);
    assert_eq!(v["segments"][0]["w"].as_array().unwrap().len(), 7);
    assert_eq!(v["keys"].as_array().unwrap().len(), 5);
    assert_eq!(v["kinks"], serde_json::json!([1.0]));
    // the default (G¹) fit has none
    let default = fitted(&d, &[]);
    let o = ratmotion(&["view", p(&default), "-o", p(&page), "--box", "1,0.6,0.35"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(
        html.contains("\"kinks\":[]"),
        "kinks were marked on a G¹ fit"
    );
    assert!(html.contains("\"box\":[0.5,0.3,0.175]"));
    let o = ratmotion(&["view", p(&default), "-o", p(&page), "--box", "1,0,1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("must be positive"), "{}", stderr(&o));
}

#[test]
fn sample_by_time_with_velocities() {
    let d = scratch("timed");
    let times = [0.0, 1.0, 2.5, 3.0, 4.0];
    let keys: Vec<rational_motion::Position> = five()
        .into_iter()
        .zip(times)
        // the example's velocities are per unit of its own parameter, not of these times:
        // poses and tangents only
        .map(|(p, t)| {
            rational_motion::Position {
                velocity: None,
                ..p
            }
            .at_time(t)
        })
        .collect();
    let input = d.join("timed.json");
    std::fs::write(
        &input,
        rational_motion::format::positions_to_json(&keys).unwrap(),
    )
    .unwrap();
    assert!(
        std::fs::read_to_string(&input)
            .unwrap()
            .contains("\"time\": 2.5")
    );
    let motion = d.join("timed.motion.json");
    let o = ratmotion(&["fit", p(&input), "-o", p(&motion)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = ratmotion(&[
        "sample",
        p(&motion),
        "--dt",
        "0.5",
        "--velocities",
        "--point",
        "1,0,0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = stdout(&o);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "time,u,cx,cy,cz,qw,qx,qy,qz,px,py,pz,vx,vy,vz,wx,wy,wz"
    );
    assert_eq!(lines.len(), 1 + 9);
    let rows: Vec<Vec<f64>> = lines[1..]
        .iter()
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows[8][0], 4.0);
    // the key at τ = 2.5 is position 2, at its parameter in the motion (the key layout: a
    // segment per interval, or several where an interval is cut into pieces, maths (K8))
    assert_eq!(rows[5][0], 2.5);
    let m = rational_motion::RationalMotion::from_json(&std::fs::read_to_string(&motion).unwrap())
        .unwrap();
    assert_eq!(rows[5][1], m.key_parameters()[2]);
    let c = keys[2].center;
    assert!(
        (rational_motion::nalgebra::Vector3::new(rows[5][2], rows[5][3], rows[5][4]) - c).norm()
            < 1e-12
    );
    // the velocity columns are finite and not all zero, and they are the library's per time
    // unit: the angular velocity of state_at_time to the bit, the point's velocity
    // (ω × Rp from the same state) to rounding
    assert!(rows.iter().all(|r| r[12..].iter().any(|v| *v != 0.0)));
    let body = rational_motion::nalgebra::Point3::new(1.0, 0.0, 0.0);
    for r in &rows {
        let s = m.state_at_time(r[0]).unwrap();
        assert_eq!(&r[15..18], s.angular_velocity.as_slice(), "τ = {}", r[0]);
        let (_, du) = m.parameter_at_time(r[0]).unwrap();
        let direct = m.point_velocity(r[1], body).unwrap() * du;
        let written = rational_motion::nalgebra::Vector3::new(r[12], r[13], r[14]);
        assert!(
            (written - direct).norm() <= 1e-13 * direct.norm(),
            "τ = {}: {written:?} against {direct:?}",
            r[0]
        );
    }
    // a step too small for the range names the smallest that works, and numbers far from
    // 1 are written in exponent form, not as hundreds of digits
    for (args, expected) in [
        (
            ["--dt", "1e-300"],
            "--dt 1e-300: that is 4.000000e300 rows over the motion's times 0 … 4; give a step of at least 4.000000e-9 (at most 1000000000 rows)",
        ),
        (
            ["--dt", "1e-9"],
            "--dt 1e-9: that is 4.000000e9 rows over the motion's times 0 … 4; give a step of at least 4.000000e-9",
        ),
        (
            ["--dt", "0"],
            "--dt 0: give a positive, finite step (in the motion's time unit)",
        ),
        (
            ["--arc-length", "1e-300"],
            "--arc-length: the step 1e-300 gives more than",
        ),
    ] {
        let o = ratmotion(&[&["sample", p(&motion)][..], &args[..]].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(expected), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("00000000000000"), "{}", stderr(&o));
    }
    // a step just large enough samples
    let o = ratmotion(&["sample", p(&motion), "--dt", "0.5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // --dt on a motion without times is a clear error
    let untimed = fitted(&d, &[]);
    let o = ratmotion(&["sample", p(&untimed), "--dt", "0.5"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("has no times"), "{}", stderr(&o));
    // --velocities without times: per unit of u
    let o = ratmotion(&["sample", p(&untimed), "--per-segment", "2", "--velocities"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).starts_with("u,cx,cy,cz,qw,qx,qy,qz,vx_du,vy_du,vz_du,wx_du,wy_du,wz_du\n"));
    // and a timed motion sampled per segment: per u too, no time column, so no per-time names
    let o = ratmotion(&["sample", p(&motion), "--per-segment", "2", "--velocities"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).starts_with("u,cx,cy,cz,qw,qx,qy,qz,vx_du,vy_du,vz_du,wx_du,wy_du,wz_du\n"),
        "{}",
        stdout(&o)
    );
    // --method speeds: recorded by name with its β; without times, refused with the reason
    let speeds = d.join("speeds.motion.json");
    let o = ratmotion(&["fit", p(&input), "-o", p(&speeds), "--method", "speeds"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&speeds).unwrap()).unwrap();
    assert_eq!(file["method"], "speeds");
    let o = ratmotion(&[
        "fit",
        p(&five_positions_file(&d)),
        "-o",
        p(&d.join("x.json")),
        "--method",
        "speeds",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("needs key times"), "{}", stderr(&o));
    assert!(!d.join("x.json").exists());
    let o = ratmotion(&[
        "fit",
        p(&input),
        "-o",
        p(&speeds),
        "--method",
        "speeds",
        "--coupled",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--coupled does not apply"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn sample_at_equal_arc_length() {
    let d = scratch("arc");
    let m = fitted(&d, &[]);
    let o = ratmotion(&["sample", p(&m), "--arc-length", "0.4", "--point", "1,0.5,0"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = stdout(&o);
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("s,u,cx,cy,cz,qw,qx,qy,qz,px,py,pz"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows[0][1], 0.0);
    assert_eq!(rows.last().unwrap()[1], 2.0);
    let motion =
        rational_motion::RationalMotion::from_json(&std::fs::read_to_string(&m).unwrap()).unwrap();
    // the arc length between consecutive rows, by composite Simpson on the point's speed
    let speed = |u: f64| motion.point_velocity(u, [1.0, 0.5, 0.0]).unwrap().norm();
    let length = |a: f64, b: f64| {
        let n = 400;
        let h = (b - a) / f64::from(n);
        (0..=n)
            .map(|i| {
                let w = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * speed(a + h * f64::from(i))
            })
            .sum::<f64>()
            * h
            / 3.0
    };
    // split at the junction u = 1, where the speed per unit of u jumps
    let split = |a: f64, b: f64| {
        if a < 1.0 && b > 1.0 {
            length(a, 1.0) + length(1.0 + 1e-13, b)
        } else {
            length(a, b)
        }
    };
    for w in rows.windows(2).take(rows.len() - 2) {
        let l = split(w[0][1], w[1][1]);
        assert!(
            (l - 0.4).abs() < 1e-6 * 0.4,
            "{l} between u = {} and {}",
            w[0][1],
            w[1][1]
        );
        assert!((w[1][0] - w[0][0] - 0.4).abs() < 1e-12);
    }
    let o = ratmotion(&["sample", p(&m), "--arc-length", "1e-12"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--arc-length"), "{}", stderr(&o));
    // a refused step writes no CSV at all, not a header without rows
    assert!(
        o.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
}

#[test]
fn sample_at_given_times_from_a_file_or_standard_input() {
    // a timed pose-only motion; its keys' times and times between, as a list and as a CSV
    let d = scratch("times");
    let (keys, motion, _) = timed_pose_only_fit(&d, five(), &[0.0, 0.5, 1.25, 2.0, 3.0]);
    let list = d.join("times.txt");
    std::fs::write(&list, "# camera frames\n0\n0.3\n1.25\n\n2.9\n").unwrap();
    let o = ratmotion(&["sample", p(&motion), "--times", p(&list)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "time,u,cx,cy,cz,qw,qx,qy,qz");
    assert_eq!(lines.len(), 5);
    let row = |i: usize| -> Vec<f64> { lines[i].split(',').map(|x| x.parse().unwrap()).collect() };
    // the key at 1.25 is position 2, at u = 2, at its centre
    assert_eq!(row(3)[..2], [1.25, 2.0]);
    assert!(
        (rational_motion::nalgebra::Vector3::new(row(3)[2], row(3)[3], row(3)[4]) - keys[2].center)
            .norm()
            < 1e-12
    );
    // a CSV with a header names its time column; the same rows come out of standard input
    let csv = "frame,time,exposure\n1,0,0.01\n2,0.3,0.01\n3,1.25,0.01\n4,2.9,0.01\n";
    let mut child = Command::new(env!("CARGO_BIN_EXE_ratmotion"))
        .args(["sample", p(&motion), "--times", "-"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::io::Write::write_all(&mut child.stdin.take().unwrap(), csv.as_bytes()).unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success());
    assert_eq!(stdout(&o), text);
    // a time outside the motion's (as the user wrote it, never hundreds of digits), or a
    // word, names the line
    for (times, message) in [
        (
            "0\n3.5\n",
            "line 2: the time 3.5 is outside the motion's times 0 … 3, its first and last key's; give times within them (drop the lines before or after)",
        ),
        (
            "0\n1e300\n",
            "line 2: the time 1e300 is outside the motion's times 0 … 3",
        ),
        ("0\nsoon\n", "line 2: \"soon\" is not a number"),
    ] {
        std::fs::write(&list, times).unwrap();
        let o = ratmotion(&["sample", p(&motion), "--times", p(&list)]);
        assert_eq!(o.status.code(), Some(2), "{times:?}");
        assert!(stderr(&o).contains(message), "{}", stderr(&o));
    }
}

#[test]
fn sample_at_many_times_in_any_order_is_the_librarys_pose_at_each_time_in_order() {
    // more times than one block of rows (256) and than the writer formats on one thread
    // (1024), increasing, then going back and jumping (the time map's piece search from the
    // previous row's piece misses), keys included
    let d = scratch("many-times");
    let (_, motion, _) = timed_pose_only_fit(&d, five(), &[0.0, 0.5, 1.25, 2.0, 3.0]);
    let m = rational_motion::RationalMotion::from_json(&std::fs::read_to_string(&motion).unwrap())
        .unwrap();
    let mut times: Vec<f64> = (0..=1500).map(|j| 3.0 * j as f64 / 1500.0).collect();
    times.extend((0..300).map(|j| (j as f64 * 0.618_033_988_749_894_9 * 7.0) % 3.0));
    times.extend([1.25, 0.0, 3.0, 0.5]);
    let list = d.join("times.txt");
    let text: String = times.iter().map(|t| format!("{t}\n")).collect();
    std::fs::write(&list, text).unwrap();
    let o = ratmotion(&["sample", p(&motion), "--times", p(&list)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = stdout(&o);
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), times.len());
    let poses = m.poses_at_times(&times).unwrap();
    for ((row, t), pose) in rows.iter().zip(&times).zip(&poses) {
        assert_eq!(row[0], *t);
        let (u, _) = m.parameter_at_time(*t).unwrap();
        assert!(
            (row[1] - u).abs() <= 1e-12 * 4.0,
            "u {} against {u} at {t}",
            row[1]
        );
        let c = pose.translation.vector;
        let q = pose.rotation.quaternion();
        let got = rational_motion::nalgebra::Vector3::new(row[2], row[3], row[4]);
        assert!((got - c).norm() < 1e-12, "centre at {t}: {got} against {c}");
        // the quaternion's sign is the motion's own: the same as the library's pose
        let qr = rational_motion::nalgebra::Quaternion::new(row[5], row[6], row[7], row[8]);
        assert!((qr - q).norm() < 1e-12, "rotation at {t}: {qr} against {q}");
    }
    // the .npy rows are the CSV's numbers to the bit (shortest round-trip text)
    let o = ratmotion(&["sample", p(&motion), "--times", p(&list), "--format", "npy"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let header = usize::from(u16::from_le_bytes([o.stdout[8], o.stdout[9]])) + 10;
    let numbers: Vec<f64> = o.stdout[header..]
        .chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
        .collect();
    assert_eq!(numbers.len(), rows.len() * 9);
    for (n, x) in numbers.iter().zip(rows.iter().flatten()) {
        assert_eq!(n.to_bits(), x.to_bits());
    }
    // with --velocities the same poses to the bit, and the velocities per time unit
    let o = ratmotion(&["sample", p(&motion), "--times", p(&list), "--velocities"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let with = stdout(&o);
    let mut lines = with.lines();
    assert_eq!(
        lines.next(),
        Some("time,u,cx,cy,cz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz")
    );
    for ((line, row), t) in lines.zip(&rows).zip(&times) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(v[..9], row[..], "{t}");
        let s = m.state_at_time(*t).unwrap();
        let (lin, ang) = (
            rational_motion::nalgebra::Vector3::new(v[9], v[10], v[11]),
            rational_motion::nalgebra::Vector3::new(v[12], v[13], v[14]),
        );
        let scale = 1.0 + s.linear_velocity.norm() + s.angular_velocity.norm();
        assert!(
            (lin - s.linear_velocity).norm() < 1e-12 * scale,
            "{t}: {lin}"
        );
        assert!(
            (ang - s.angular_velocity).norm() < 1e-12 * scale,
            "{t}: {ang}"
        );
    }
    // the writer called as a library refuses a time outside the motion's (or NaN) itself,
    // in every format, rather than writing a pose at the nearest end
    use rational_motion_cli::writers::{SampleFormat, SampleRows, WriteError, write_samples_as};
    for (bad, format) in [(3.5, SampleFormat::Npy), (f64::NAN, SampleFormat::Csv)] {
        let rows = SampleRows::Times(vec![0.5, 1.0, bad]);
        let mut sink = Vec::new();
        match write_samples_as(&m, rows, None, false, format, &mut sink) {
            Err(WriteError::Motion(rational_motion::Error::NoTime(why))) => {
                assert!(why.contains("outside the motion's times"), "{why}")
            }
            other => panic!("{bad}: {other:?}"),
        }
    }
}

#[test]
fn key_layout_motions_export_plot_and_view_with_a_key_at_every_position() {
    // six timed pose-only positions (an even count): the key layout, one segment per interval
    let d = scratch("keys-export");
    let (keys, motion, summary) = timed_pose_only_fit(
        &d,
        rational_motion_cli::demo::positions(&[0.0, 0.4, 0.8, 1.2, 1.6, 2.0]),
        &[0.0, 0.5, 1.25, 2.0, 3.0, 3.5],
    );
    assert!(
        summary.contains("5 segments through 6 positions (key layout"),
        "{summary}"
    );
    // the orientations of the export are the six given ones, at u = 0, 1, …, 5
    let o = ratmotion(&["export", p(&motion), "--point", "1,0.5,-0.7"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["paths"][0]["pieces"].as_array().unwrap().len(), 5);
    let orientations = v["motion"]["orientations"].as_array().unwrap();
    assert_eq!(orientations.len(), 6);
    for (i, (o, position)) in orientations.iter().zip(&keys).enumerate() {
        assert_eq!(o["position"], i);
        assert_eq!(o["u"].as_f64(), Some(i as f64));
        let q: Vec<f64> = o["quaternion"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let given = position.rotation.normalize();
        let dot = (q[0] * given.w + q[1] * given.i + q[2] * given.j + q[3] * given.k).abs();
        assert!((dot - 1.0).abs() < 1e-12, "{o} against {given:?}");
    }
    // the viewer's keys and the plot's data boxes are the six positions too
    let page = d.join("keys.html");
    let o = ratmotion(&["view", p(&motion), "-o", p(&page)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(&page).unwrap();
    let data = html
        .split("const DATA = ")
        .nth(1)
        .and_then(|rest| rest.split(";\n").next())
        .unwrap();
    let v: serde_json::Value = serde_json::from_str(data).unwrap();
    assert_eq!(v["keys"], serde_json::json!([0.0, 1.0, 2.0, 3.0, 4.0, 5.0]));
    let svg = d.join("keys.svg");
    let o = ratmotion(&["plot", p(&motion), "-o", p(&svg)]);
    assert!(o.status.success(), "{}", stderr(&o));
    svg_is_sub_pixel_and_labels_are_inside(&std::fs::read_to_string(&svg).unwrap());
}

#[test]
fn warnings_are_summarised_quiet_leaves_the_notes_out_and_strict_refuses_them() {
    // twelve positions turning 175° about z from each to the next: every segment's turn is
    // ambiguous (the direction is decided by a hair), eleven warnings
    let d = scratch("warnings");
    let positions: Vec<String> = (0..12)
        .map(|k| {
            let a = (175.0 * f64::from(k)).to_radians();
            format!(
                "{{\"center\": [{}, 0, 0], \"rotation\": [{:?}, 0, 0, {:?}]}}",
                0.1 * f64::from(k),
                (a / 2.0).cos(),
                (a / 2.0).sin()
            )
        })
        .collect();
    let input = d.join("turns.json");
    std::fs::write(
        &input,
        format!("{{\"positions\": [{}]}}", positions.join(", ")),
    )
    .unwrap();
    let motion = d.join("turns.motion.json");
    let o = ratmotion(&["fit", p(&input), "-o", p(&motion)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(
        err.matches("the rotation turns by 175.0°").count(),
        5,
        "{err}"
    );
    assert!(
        err.contains("warning: and 6 more (6 ambiguous turns); `ratmotion check` lists them all"),
        "{err}"
    );
    // --quiet: the count alone, no summary or note
    let o = ratmotion(&["fit", p(&input), "-o", p(&motion), "--quiet"]);
    assert!(o.status.success());
    assert_eq!(
        stderr(&o),
        "warning: 11 warnings (11 ambiguous turns); `ratmotion check` lists them all\n"
    );
    for args in [
        vec![
            "export",
            p(&motion),
            "--point",
            "0,0,0",
            "-o",
            p(&d.join("e.json")),
            "-q",
        ],
        vec!["plot", p(&motion), "-o", p(&d.join("f.svg")), "--quiet"],
        vec!["view", p(&motion), "-o", p(&d.join("v.html")), "--quiet"],
    ] {
        let o = ratmotion(&args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).is_empty(), "{args:?}: {}", stderr(&o));
    }
    // check fails on them, --quiet or not; --strict refuses the fit and writes nothing
    let o = ratmotion(&["check", p(&motion), "-q"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stdout(&o).contains("FAILS: 11 problems"), "{}", stdout(&o));
    let strict = d.join("strict.motion.json");
    let o = ratmotion(&["fit", p(&input), "-o", p(&strict), "--strict"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(
            "--strict: 11 warnings (`ratmotion check` fails on them), so no motion file was written"
        ),
        "{}",
        stderr(&o)
    );
    assert!(!strict.exists());
}

#[test]
fn a_body_at_rest_or_turning_in_place_exports_stops_not_kinks_and_passes_check() {
    // every centre at the origin (an IMU's attitude log) or a body that never moves: a body
    // point at the centre rests at every knot, and its legs are rounding errors whose
    // directions are noise, so the export says "stops" (not kinks with advice to refit)
    let d = scratch("at-rest");
    for (name, rows, still_points) in [
        (
            "spin",
            "0,0,0,0,1,0,0,0\n1,0,0,0,0.9,0.1,0,0\n2,0,0,0,0.8,0.2,0,0\n3,0,0,0,0.7,0.3,0.1,0\n",
            1,
        ),
        (
            "still",
            "0,1,2,3,1,0,0,0\n1,1,2,3,1,0,0,0\n2,1,2,3,1,0,0,0\n3,1,2,3,1,0,0,0\n",
            2,
        ),
    ] {
        let input = d.join(format!("{name}.csv"));
        std::fs::write(&input, format!("time,x,y,z,qw,qx,qy,qz\n{rows}")).unwrap();
        let motion = d.join(format!("{name}.motion.json"));
        let o = ratmotion(&["fit", p(&input), "-o", p(&motion)]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(!stderr(&o).contains("warning"), "{name}: {}", stderr(&o));
        let o = ratmotion(&["check", p(&motion)]);
        assert_eq!(o.status.code(), Some(0), "{name}: {}", stdout(&o));
        // the report of a rotation at rest has no speed ratio, left out rather than null
        let o = ratmotion(&["check", p(&motion), "--json"]);
        assert_eq!(o.status.code(), Some(0), "{name}: {}", stdout(&o));
        let report: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        assert!(!stdout(&o).contains("null"), "{name}: {}", stdout(&o));
        let ratios = report["junctions"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|j| j.get("speed_ratio").is_some())
            .count();
        assert_eq!(ratios, if name == "still" { 0 } else { 2 }, "{name}");
        let out = d.join(format!("{name}.nurbs.json"));
        let o = ratmotion(&[
            "export",
            p(&motion),
            "--point",
            "0,0,0",
            "--point",
            "1,0,0",
            "--format",
            "nurbs",
            "-o",
            p(&out),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let summary = stderr(&o);
        assert!(!summary.contains("kink"), "{name}: {summary}");
        assert_eq!(
            summary
                .matches("0 of 2 junction knots C1, 2 stops (the point rests there)")
                .count(),
            still_points,
            "{name}: {summary}"
        );
    }
}

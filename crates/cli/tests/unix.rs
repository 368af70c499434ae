//! The binary as a Unix citizen: outputs that never destroy what they point at, `-` for
//! the standard streams, no panic on closed or full streams, streaming under a memory
//! limit, no inf/NaN/null, exit statuses, limits, interrupted runs.

#![cfg(unix)]

use std::io::{BufRead, BufReader, Read, Write};
use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ratmotion"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh directory for one test, removed when it passes.
fn scratch(name: &str) -> crate::cli::Scratch {
    crate::cli::Scratch::new("unix", name)
}

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// The worked example's five positions as an input file, and a motion fitted from it.
fn motion(dir: &Path) -> (PathBuf, PathBuf) {
    let input = dir.join("input.json");
    let positions = rational_motion_cli::demo::positions(&[0.0, 0.5, 1.0, 1.5, 2.0]);
    std::fs::write(
        &input,
        rational_motion::format::positions_to_json(&positions).unwrap(),
    )
    .unwrap();
    let out = dir.join("motion.json");
    let o = run(&["fit", p(&input), "-o", p(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    (input, out)
}

/// No leftover temporary files in `dir`.
fn no_temporaries(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.contains(".tmp-"), "left behind: {name}");
    }
}

#[test]
fn a_symlink_is_written_through_and_stays_a_link() {
    let d = scratch("symlink");
    let (input, _) = motion(&d);
    let target = d.join("target.json");
    std::fs::write(&target, "old").unwrap();
    let link = d.join("link.json");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let o = run(&["fit", p(&input), "-o", p(&link)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let text = std::fs::read_to_string(&target).unwrap();
    assert!(text.contains("\"format\": \"rational-motion\""));
    no_temporaries(&d);
}

#[test]
fn an_existing_file_keeps_its_mode_and_a_hard_link_stays_linked() {
    let d = scratch("mode");
    let (input, _) = motion(&d);
    let out = d.join("private.json");
    std::fs::write(&out, "old").unwrap();
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o600)).unwrap();
    assert!(run(&["fit", p(&input), "-o", p(&out)]).status.success());
    let mode = std::fs::metadata(&out).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o600);
    let other = d.join("other-name.json");
    std::fs::hard_link(&out, &other).unwrap();
    assert!(
        run(&["fit", p(&input), "--method", "deg6", "-o", p(&out)])
            .status
            .success()
    );
    let (a, b) = (std::fs::read(&out).unwrap(), std::fs::read(&other).unwrap());
    assert_eq!(a, b, "both names still see the same file");
    assert!(String::from_utf8(a).unwrap().contains("\"deg6\""));
}

#[test]
fn dev_null_and_a_fifo_are_written_in_place() {
    let d = scratch("special");
    let (input, m) = motion(&d);
    let o = run(&["fit", p(&input), "-o", "/dev/null"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        std::fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device()
    );
    // a FIFO: a reader on the other end gets the CSV
    let fifo = d.join("rows.fifo");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut s = String::new();
            std::fs::File::open(&fifo)
                .unwrap()
                .read_to_string(&mut s)
                .unwrap();
            s
        })
    };
    let o = run(&["sample", p(&m), "--per-segment", "4", "-o", p(&fifo)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = reader.join().unwrap();
    assert_eq!(rows.lines().count(), 1 + 2 * 4 + 1);
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
}

#[test]
fn dash_is_standard_input_and_output() {
    let d = scratch("dash");
    let (input, _) = motion(&d);
    let mut child = bin()
        .args(["fit", "-", "-o", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(&std::fs::read(&input).unwrap())
        .unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let file: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(file["method"], "natural");
    assert!(!d.join("-").exists());
    // and the motion read from standard input
    let mut child = bin()
        .args(["check", "-", "--quiet"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(&o.stdout).unwrap();
    let c = child.wait_with_output().unwrap();
    assert!(c.status.success(), "{}", String::from_utf8_lossy(&c.stdout));
}

#[test]
fn writing_over_an_input_is_refused() {
    let d = scratch("self");
    let (_, m) = motion(&d);
    let before = std::fs::read(&m).unwrap();
    let o = run(&["sample", p(&m), "--per-segment", "2", "-o", p(&m)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("is also an input of this command"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read(&m).unwrap(), before);
}

#[test]
fn a_full_standard_error_does_not_panic() {
    let d = scratch("full");
    let (input, _) = motion(&d);
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let o = bin()
        .args(["fit", p(&input), "-o", p(&d.join("m.json"))])
        .stderr(full)
        .output()
        .unwrap();
    // the summary is lost, the fit is not
    assert!(o.status.success());
    assert!(d.join("m.json").exists());
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let o = bin()
        .args(["fit", "no-such-file.json", "-o", p(&d.join("n.json"))])
        .stderr(full)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "an error keeps its status");
    // a full standard output is an error, not a panic
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let m = d.join("m.json");
    let o = bin()
        .args(["sample", p(&m), "--per-segment", "1000"])
        .stdout(full)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cannot write"), "{}", stderr(&o));
}

#[test]
fn a_pipe_closed_early_ends_quietly() {
    let d = scratch("pipe");
    let (_, m) = motion(&d);
    let mut child = bin()
        .args(["sample", p(&m), "--per-segment", "10000000"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut out = BufReader::new(child.stdout.take().unwrap());
    let mut first = String::new();
    out.read_line(&mut first).unwrap();
    assert_eq!(first.trim(), "u,cx,cy,cz,qw,qx,qy,qz");
    drop(out); // `| head -1`
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(141), "{}", stderr(&o));
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
}

#[test]
fn sampling_streams_under_a_memory_limit() {
    // 2·10⁸ rows would be ~20 GB as one string; under a 200 MB address-space limit the
    // first rows still arrive at once, and the command ends at the closed pipe
    let d = scratch("stream");
    let (_, m) = motion(&d);
    let script = format!(
        "ulimit -v 400000; {} sample {} --per-segment 100000000 | head -c 100000 | wc -c",
        env!("CARGO_BIN_EXE_ratmotion"),
        p(&m)
    );
    let o = Command::new("sh").arg("-c").arg(&script).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(String::from_utf8_lossy(&o.stdout).trim(), "100000");
    assert!(!stderr(&o).contains("memory allocation"), "{}", stderr(&o));
}

#[test]
fn values_that_would_overflow_are_errors_naming_the_option() {
    let d = scratch("overflow");
    let (_, m) = motion(&d);
    let o = run(&[
        "sample",
        p(&m),
        "--per-segment",
        "2",
        "--point",
        "1e308,-1e308,1e308",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--point") && stderr(&o).contains("too far out"),
        "{}",
        stderr(&o)
    );
    assert!(!String::from_utf8_lossy(&o.stdout).contains("inf"));
    // the export forms the path in the Bernstein basis, where 1e308 still fits; at 1.7e308
    // per coordinate it cannot, in every format
    for format in ["json", "nurbs", "step", "iges"] {
        let o = run(&[
            "export",
            p(&m),
            "--point",
            "1.7e308,1.7e308,1.7e308",
            "--format",
            format,
        ]);
        assert_eq!(o.status.code(), Some(2), "{format}");
        assert!(stderr(&o).contains("--point"), "{}", stderr(&o));
        assert!(o.stdout.is_empty() || !String::from_utf8_lossy(&o.stdout).contains("inf"));
    }
    // a fit whose coefficients no motion file may hold is refused at fit time
    let input = d.join("huge.json");
    let positions: Vec<rational_motion::Position> =
        rational_motion_cli::demo::positions(&[0.0, 1.0, 2.0])
            .into_iter()
            .map(|x| rational_motion::Position {
                center: x.center * 1e100,
                ..x
            })
            .collect();
    std::fs::write(
        &input,
        rational_motion::format::positions_to_json(&positions).unwrap(),
    )
    .unwrap();
    let o = run(&["fit", p(&input), "-o", p(&d.join("huge-motion.json"))]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("huge-motion.json: the motion fitted from")
            && stderr(&o).contains(
                "huge.json cannot be written: segment 0 (positions 0–2): its coefficients are beyond what a motion file holds"
            ),
        "{}",
        stderr(&o)
    );
    assert!(!d.join("huge-motion.json").exists());
    no_temporaries(&d);
}

#[test]
fn check_exit_statuses() {
    let d = scratch("statuses");
    let (input, good) = motion(&d);
    assert_eq!(run(&["check", p(&good)]).status.code(), Some(0));
    // kinked: the source's local degree 5
    let kinked = d.join("kinked.json");
    assert!(
        run(&["fit", p(&input), "--method", "deg5", "-o", p(&kinked)])
            .status
            .success()
    );
    assert_eq!(
        run(&["check", p(&kinked), "--quiet"]).status.code(),
        Some(1)
    );
    // inadmissible: a reversed velocity, fitted leniently
    let mut positions = rational_motion_cli::demo::positions(&[0.0, 1.0, 2.0]);
    if let Some(rational_motion::Velocity::Quaternion(u)) = positions[0].velocity {
        positions[0].velocity = Some(rational_motion::Velocity::Quaternion(-u));
    }
    let bad = d.join("bad.json");
    std::fs::write(
        &bad,
        rational_motion::format::positions_to_json(&positions).unwrap(),
    )
    .unwrap();
    let inadmissible = d.join("inadmissible.json");
    // the default refuses the reversed velocity, naming it; the triple layout asked for
    // builds the inadmissible segment and reports it
    let o = run(&["fit", p(&bad), "-o", p(&inadmissible)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr)
            .contains("position 0: the given angular velocity points"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        run(&[
            "fit",
            p(&bad),
            "--layout",
            "triples",
            "-o",
            p(&inadmissible)
        ])
        .status
        .success()
    );
    let o = run(&["check", p(&inadmissible)]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stdout).contains("is not admissible"));
    // hand edited: the second segment moved away (its w shifted by 0.5 r in x)
    let mut file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&good).unwrap()).unwrap();
    let seg = &mut file["segments"][1];
    for i in 0..7 {
        let r = seg["r"][i].as_f64().unwrap();
        let w = seg["w"][i][0].as_f64().unwrap();
        seg["w"][i][0] = serde_json::json!(w + 0.5 * r);
    }
    let jumping = d.join("jumping.json");
    std::fs::write(&jumping, serde_json::to_string(&file).unwrap()).unwrap();
    let o = run(&["check", p(&jumping)]);
    assert_eq!(o.status.code(), Some(1));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("the motion jumps (centre 5.000e-1 apart"),
        "{text}"
    );
    // and errors are 2
    assert_eq!(run(&["check", "no-such-file.json"]).status.code(), Some(2));
}

#[test]
fn a_byte_order_mark_and_a_huge_bad_value() {
    let d = scratch("bom");
    let (input, _) = motion(&d);
    let mut text = "\u{feff}".to_string();
    text.push_str(&std::fs::read_to_string(&input).unwrap());
    let bom = d.join("bom.json");
    std::fs::write(&bom, text).unwrap();
    assert!(
        run(&["fit", p(&bom), "-o", p(&d.join("m.json"))])
            .status
            .success()
    );
    // UTF-16 with its byte-order mark (spreadsheet programs' "Unicode text"), in either byte
    // order, reads as the same text: the same motion file as from UTF-8
    let utf8 = std::fs::read_to_string(&input).unwrap();
    let expected = run(&["fit", p(&input), "-o", p(&d.join("utf8.json"))]);
    assert!(expected.status.success(), "{}", stderr(&expected));
    let expected = std::fs::read_to_string(d.join("utf8.json")).unwrap();
    for (name, mark, unit) in [
        ("le", [0xff, 0xfe], u16::to_le_bytes as fn(u16) -> [u8; 2]),
        ("be", [0xfe, 0xff], u16::to_be_bytes as fn(u16) -> [u8; 2]),
    ] {
        let mut bytes = mark.to_vec();
        bytes.extend(utf8.encode_utf16().flat_map(unit));
        let file = d.join(format!("utf16{name}.json"));
        std::fs::write(&file, &bytes).unwrap();
        let out = d.join(format!("utf16{name}.motion.json"));
        let o = run(&["fit", p(&file), "-o", p(&out)]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        assert_eq!(std::fs::read_to_string(&out).unwrap(), expected, "{name}");
        // an odd byte at the end is not UTF-16: refused at its offset
        bytes.push(b' ');
        std::fs::write(&file, &bytes).unwrap();
        let o = run(&["fit", p(&file), "-o", p(&out)]);
        assert_eq!(o.status.code(), Some(2));
        assert!(
            stderr(&o).contains(&format!(
                "starts as UTF-16 text but is not UTF-16 at byte {}; save it as UTF-8",
                bytes.len() - 1
            )),
            "{}",
            stderr(&o)
        );
    }
    let huge = d.join("huge.json");
    std::fs::write(
        &huge,
        format!(
            "{{\"positions\": [{{\"center\": [0, 0, 0], \"rotation\": [1, 0, 0, 0], \"{}\": 1}}]}}",
            "y".repeat(5_000_000)
        ),
    )
    .unwrap();
    let o = run(&["fit", p(&huge), "-o", p(&d.join("n.json"))]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stderr.len() < 500, "{} bytes of error", o.stderr.len());
    assert!(stderr(&o).contains("bytes)"), "{}", stderr(&o));
}

#[test]
fn inputs_above_the_limit_are_refused() {
    let o = bin()
        .args(["fit", "/dev/zero", "-o", "/dev/null"])
        .env("RATMOTION_MAX_INPUT", "1000000")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("larger than 1000000 bytes"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn an_interrupted_run_removes_its_temporary_file() {
    let d = scratch("interrupt");
    let (_, m) = motion(&d);
    let out = d.join("rows.csv");
    let mut child = bin()
        .args(["sample", p(&m), "--per-segment", "100000000", "-o", p(&out)])
        .spawn()
        .unwrap();
    // wait until the temporary file exists, then interrupt
    let start = std::time::Instant::now();
    loop {
        let tmp = std::fs::read_dir(&d)
            .unwrap()
            .any(|e| e.unwrap().file_name().to_string_lossy().contains(".tmp-"));
        if tmp || start.elapsed().as_secs() > 20 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .unwrap()
            .success()
    );
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(128 + 15));
    assert!(!out.exists());
    no_temporaries(&d);
}

#[test]
fn plot_refuses_what_it_cannot_draw_and_says_what_it_wrote() {
    let d = scratch("plot");
    let (_, m) = motion(&d);
    let o = run(&[
        "plot",
        p(&m),
        "-o",
        p(&d.join("f.svg")),
        "--boxes-per-segment",
        "1000000",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let o = run(&["plot", p(&m), "-o", p(&d.join("f.svg"))]);
    assert!(o.status.success());
    assert!(stderr(&o).contains("wrote"), "{}", stderr(&o));
}

#[test]
fn numbers_are_written_in_their_shortest_exact_form() {
    let d = scratch("numbers");
    let (_, m) = motion(&d);
    let o = run(&[
        "sample",
        p(&m),
        "--per-segment",
        "3",
        "--point",
        "1e-200,2e-200,3e-200",
    ]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    for line in text.lines().skip(1) {
        for field in line.split(',') {
            assert!(field.len() <= 24, "{field}");
            let v: f64 = field.parse().unwrap();
            assert!(v.is_finite());
        }
    }
    // and the grammar of counts
    let input = d.join("three.json");
    let positions = rational_motion_cli::demo::positions(&[0.0, 1.0, 2.0]);
    std::fs::write(
        &input,
        rational_motion::format::positions_to_json(&positions).unwrap(),
    )
    .unwrap();
    let o = run(&["fit", p(&input), "-o", p(&d.join("one.json"))]);
    assert!(
        stderr(&o).starts_with("fitted 1 segment through 3 positions"),
        "{}",
        stderr(&o)
    );
}

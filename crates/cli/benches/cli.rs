//! The binary end to end: `ratmotion sample` of the 2001-key benchmark motion at 100 001
//! rows (loading the motion file, evaluating, formatting the CSV or the .npy, writing it to
//! a sink that discards it; and at 1 001 rows, the start-up and loading alone), the same for
//! the fit of its poses alone (the key layout, a version 4 file: what a recorded log gives),
//! and `ratmotion fit` of its 2001 positions.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rational_motion::{FitOptions, HermiteData, fit};
use rational_motion_testkit::HelicalMotion;
use std::path::PathBuf;
use std::process::{Command, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ratmotion"))
}

/// The benchmark motion's positions as an input file, its default fit as a motion file, and
/// the default fit of its poses alone (the key layout), in a scratch directory.
fn files() -> (PathBuf, PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("ratmotion-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let d = HelicalMotion::new(1).sample_uniform(0.4, 2001);
    let positions: Vec<rational_motion::Position> = d
        .rotations
        .iter()
        .zip(&d.centers)
        .zip(d.velocities.iter().zip(&d.tangents))
        .map(|((q, c), (u, t))| {
            rational_motion::Position::from_quaternion(*c, *q)
                .with_velocity_quaternion(*u)
                .with_tangent(*t)
        })
        .collect();
    let input = dir.join("input.json");
    std::fs::write(
        &input,
        rational_motion::format::positions_to_json(&positions).unwrap(),
    )
    .unwrap();
    let motion = fit(&HermiteData::new(&positions).unwrap(), &FitOptions::DEFAULT).unwrap();
    let file = dir.join("motion.json");
    std::fs::write(&file, motion.to_json().unwrap()).unwrap();
    let poses: Vec<rational_motion::Position> = positions
        .iter()
        .map(|p| rational_motion::Position::from_quaternion(p.center, p.rotation))
        .collect();
    let keys = fit(&HermiteData::new(&poses).unwrap(), &FitOptions::DEFAULT).unwrap();
    let keys_file = dir.join("poses.motion.json");
    std::fs::write(&keys_file, keys.to_json().unwrap()).unwrap();
    (input, file, keys_file)
}

fn end_to_end(c: &mut Criterion) {
    let (input, motion, keys) = files();
    let mut g = c.benchmark_group("cli");
    g.sample_size(20);
    g.bench_function(BenchmarkId::new("sample", 100_001), |b| {
        b.iter(|| {
            let s = bin()
                .args(["sample", motion.to_str().unwrap(), "--per-segment", "100"])
                .stdout(Stdio::null())
                .status()
                .unwrap();
            assert!(s.success());
        })
    });
    // the same rows as NumPy's .npy (the fast path, bytes without text), and one row per
    // segment: the start-up and the loading alone
    for (rows, per_segment) in [(100_001, "100"), (1_001, "1")] {
        g.bench_function(BenchmarkId::new("sample_npy", rows), |b| {
            b.iter(|| {
                let s = bin()
                    .args([
                        "sample",
                        motion.to_str().unwrap(),
                        "--per-segment",
                        per_segment,
                    ])
                    .args(["--format", "npy"])
                    .stdout(Stdio::null())
                    .status()
                    .unwrap();
                assert!(s.success());
            })
        });
    }
    // the key layout's motion (2000 segments, 50 rows each: 100 001 rows), as CSV and .npy,
    // and its start-up and loading alone (one row per segment)
    let sample = |args: &[&str]| {
        let s = bin()
            .args(["sample", keys.to_str().unwrap()])
            .args(args)
            .stdout(Stdio::null())
            .status()
            .unwrap();
        assert!(s.success());
    };
    g.bench_function(BenchmarkId::new("sample_keys", 100_001), |b| {
        b.iter(|| sample(&["--per-segment", "50"]))
    });
    for (rows, per_segment) in [(100_001, "50"), (2_001, "1")] {
        g.bench_function(BenchmarkId::new("sample_npy_keys", rows), |b| {
            b.iter(|| sample(&["--per-segment", per_segment, "--format", "npy"]))
        });
    }
    g.bench_function(BenchmarkId::new("fit", 2001), |b| {
        b.iter(|| {
            let s = bin()
                .args(["fit", input.to_str().unwrap(), "-o", "/dev/null"])
                .stderr(Stdio::null())
                .status()
                .unwrap();
            assert!(s.success());
        })
    });
    g.finish();
    // the scratch directory of `files`
    if let Some(dir) = input.parent() {
        let _ = std::fs::remove_dir_all(dir);
    }
}

criterion_group!(benches, end_to_end);
criterion_main!(benches);

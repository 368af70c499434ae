//! Data and our own numbers for the SciPy comparison (`benches/compare/compare.py`).
//!
//! `cargo run --release -p rational-motion-benches --example compare_data -- DIR` writes
//! into `DIR`:
//!
//! - `keys.json` (the 2001 rotations of the benchmark motion, scalar first, at key times
//!   0, 1, …, 2000) and `ours.json` (median wall-clock times of our default fit of the
//!   same positions and of 100 000 pose evaluations into a buffer, single-threaded);
//! - `log.json`: a recorded log of 20 000 timed poses ([`rational_motion_benches::recorded_log`])
//!   and the median time of our validation and fit of it, single-threaded;
//! - `walk.json`: the 2001 rotations of the random walk SciPy users benchmark with
//!   ([`random_walk`]) and the median time of our pose-only fit of them;
//! - `tumbling_N.json` for N = 9, 17, 33, 65: N pose-only keys of the tumbling rigid body
//!   ([`TumblingBody`]) at parameters `s`, and the sample parameters at which both fits
//!   are compared.
//!
//! - `timed_N.json`: the tumbling body's poses at uneven key times, its exact centre
//!   velocities, and the sample times.
//!
//! `... --example compare_data -- --errors DIR` then reads `DIR/scipy_tumbling_N.json`
//! (SciPy's `RotationSpline` at the sample parameters) and prints, as JSON, the largest
//! geometric rotation error of both fits against the exact motion over the whole range and
//! over its central half; and, in time, from `scipy_timed_N.json` and (where Drake was
//! there) `drake_timed_N.json` and `drake_hermite_N.json`, the largest errors in time.

use nalgebra::{Isometry3, Quaternion};
use rational_motion::{FitOptions, HermiteData, Position, fit};
use rational_motion_benches::{data, random_walk, single_threaded};
use rational_motion_testkit::{TumblingBody, distance_to_curve};
use serde_json::json;
use std::path::Path;
use std::time::Instant;

const KEYS: usize = 2001;
const SAMPLES_PER_SEGMENT: usize = 100; // 1000 segments · 100 + 1 = 100 001 poses
/// The key counts of the accuracy comparison.
const TUMBLING_KEYS: [usize; 4] = [9, 17, 33, 65];
/// Samples per key interval at which both fits are compared.
const PER_INTERVAL: usize = 20;
/// The tumbling body's parameter range.
const DURATION: f64 = 6.0;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn quat_json(q: &Quaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

fn write(dir: &Path, name: &str, value: &serde_json::Value) {
    std::fs::write(dir.join(name), value.to_string()).unwrap();
}

/// Median single-threaded time of 15 fits of `d`, and the last fit.
fn timed_fit(d: &HermiteData) -> (f64, rational_motion::RationalMotion) {
    single_threaded(|| {
        let mut times = Vec::new();
        let mut motion = None;
        for _ in 0..15 {
            let t = Instant::now();
            motion = Some(fit(d, &FitOptions::DEFAULT).unwrap());
            times.push(t.elapsed().as_secs_f64());
        }
        (median(times), motion.unwrap())
    })
}

/// The tumbling body's keys (poses only) and the sample parameters of the comparison.
fn tumbling(keys: usize) -> (Vec<f64>, Vec<Position>, Vec<f64>) {
    let body = TumblingBody::new(DURATION);
    let d = body.sample_uniform(keys);
    let poses = d
        .rotations
        .iter()
        .zip(&d.centers)
        .map(|(q, c)| Position::from_quaternion(*c, *q))
        .collect();
    let n = (keys - 1) * PER_INTERVAL;
    let samples = (0..=n)
        .map(|j| body.duration() * j as f64 / n as f64)
        .collect();
    (d.s, poses, samples)
}

/// The tumbling body's keys with uneven times τ_ℓ = 6 (ℓ/(n − 1))^1.3 (τ = s), poses only,
/// and the sample times of the comparison in time.
fn timed_keys(keys: usize) -> (Vec<f64>, Vec<Position>, Vec<f64>) {
    timed_keys_with(keys, false)
}

/// [`timed_keys`], with the exact linear and angular velocities (per time unit) when
/// `velocities` holds.
fn timed_keys_with(keys: usize, velocities: bool) -> (Vec<f64>, Vec<Position>, Vec<f64>) {
    let body = TumblingBody::new(DURATION);
    let times: Vec<f64> = (0..keys)
        .map(|l| DURATION * (l as f64 / (keys - 1) as f64).powf(1.3))
        .collect();
    let poses = times
        .iter()
        .map(|&t| {
            let ((c, dc), (q, dq)) = (body.center(t), body.rotation(t));
            let p = Position::from_quaternion(c, q).at_time(t);
            if velocities {
                p.with_linear_velocity(dc).with_velocity_quaternion(dq)
            } else {
                p
            }
        })
        .collect();
    let n = (keys - 1) * PER_INTERVAL;
    let samples = (0..=n).map(|j| DURATION * j as f64 / n as f64).collect();
    (times, poses, samples)
}

fn generate(dir: &Path) {
    std::fs::create_dir_all(dir).unwrap();
    let d = data(KEYS);
    let keys: Vec<[f64; 4]> = d.rotations().rotations().iter().map(quat_json).collect();
    write(dir, "keys.json", &json!(keys));
    let (fit_seconds, motion) = timed_fit(&d);
    let mut out = vec![Isometry3::identity(); motion.segment_count() * SAMPLES_PER_SEGMENT + 1];
    let mut sample_times = Vec::new();
    for _ in 0..15 {
        let t = Instant::now();
        motion
            .sample_uniform_into(SAMPLES_PER_SEGMENT, &mut out)
            .unwrap();
        sample_times.push(t.elapsed().as_secs_f64());
    }
    std::hint::black_box(&out);
    let ours = json!({
        "keys": KEYS,
        "samples": out.len(),
        "fit_seconds": fit_seconds,
        "sample_seconds": median(sample_times),
    });
    write(dir, "ours.json", &ours);

    // a recorded log of 20 000 timed poses: validation and fit, as a user calls them
    let log = rational_motion_benches::recorded_log();
    let log_seconds = single_threaded(|| {
        median(
            (0..7)
                .map(|_| {
                    let t = Instant::now();
                    let m = fit(&HermiteData::new(&log).unwrap(), &FitOptions::DEFAULT).unwrap();
                    std::hint::black_box(m);
                    t.elapsed().as_secs_f64()
                })
                .collect(),
        )
    });
    write(
        dir,
        "log.json",
        &json!({
            "times": log.iter().map(|p| p.time.unwrap()).collect::<Vec<_>>(),
            "centres": log.iter().map(|p| [p.center.x, p.center.y, p.center.z]).collect::<Vec<_>>(),
            "rotations": log.iter().map(|p| quat_json(&p.rotation)).collect::<Vec<_>>(),
            "fit_seconds": log_seconds,
        }),
    );

    let walk = random_walk(KEYS, 0);
    let walk_data = HermiteData::new(&walk).unwrap();
    let (walk_seconds, walk_motion) = timed_fit(&walk_data);
    write(
        dir,
        "walk.json",
        &json!({
            "rotations": walk.iter().map(|p| quat_json(&p.rotation)).collect::<Vec<_>>(),
            "fit_seconds": walk_seconds,
            "layout": walk_motion.layout().to_string(),
            "segments": walk_motion.segment_count(),
        }),
    );

    for keys in TUMBLING_KEYS {
        let (s, poses, samples) = tumbling(keys);
        write(
            dir,
            &format!("tumbling_{keys}.json"),
            &json!({
                "s": s,
                "rotations": poses.iter().map(|p| quat_json(&p.rotation)).collect::<Vec<_>>(),
                "samples": samples,
            }),
        );
    }
    for keys in TUMBLING_KEYS {
        let (times, poses, samples) = timed_keys(keys);
        write(
            dir,
            &format!("timed_{keys}.json"),
            &json!({
                "times": times,
                "rotations": poses.iter().map(|p| quat_json(&p.rotation)).collect::<Vec<_>>(),
                "centers": poses.iter().map(|p| [p.center.x, p.center.y, p.center.z]).collect::<Vec<_>>(),
                "velocities": times.iter().map(|t| { let v = TumblingBody::new(DURATION).center(*t).1; [v.x, v.y, v.z] }).collect::<Vec<_>>(),
                "samples": samples,
            }),
        );
    }
    println!("{ours}");
}

/// The largest errors in time of the centres and rotations in `file` (written by
/// compare.py at the sample times), or `None` when the file is absent (Drake not installed).
fn theirs_in_time(
    dir: &Path,
    file: &str,
    body: &TumblingBody,
    samples: &[f64],
) -> Option<(f64, f64)> {
    let text = std::fs::read_to_string(dir.join(file)).ok()?;
    let theirs: serde_json::Value = serde_json::from_str(&text).unwrap();
    let f = |v: &serde_json::Value, i: usize| v[i].as_f64().unwrap();
    let (mut centre, mut rotation) = (0.0f64, 0.0f64);
    for (j, &tau) in samples.iter().enumerate() {
        let (c, q) = (body.center(tau).0, body.rotation(tau).0);
        let sc = &theirs["centers"][j];
        let sq = &theirs["rotations"][j];
        centre = centre.max((nalgebra::Vector3::new(f(sc, 0), f(sc, 1), f(sc, 2)) - c).norm());
        rotation = rotation.max(angle(
            &Quaternion::new(f(sq, 0), f(sq, 1), f(sq, 2), f(sq, 3)),
            &q,
        ));
    }
    Some((centre, rotation))
}

/// The rotation angle between two quaternions (any length and sign).
fn angle(a: &Quaternion<f64>, b: &Quaternion<f64>) -> f64 {
    let r = a.conjugate() * b;
    2.0 * r.imag().norm().atan2(r.w.abs())
}

/// Our largest errors in time of the centre and the rotation, fitted to `poses`.
fn ours_in_time(poses: &[Position], body: &TumblingBody, samples: &[f64]) -> (f64, f64) {
    let motion = fit(&HermiteData::new(poses).unwrap(), &FitOptions::DEFAULT).unwrap();
    let (mut centre, mut rotation) = (0.0f64, 0.0f64);
    for &tau in samples {
        let (c, q) = (body.center(tau).0, body.rotation(tau).0);
        let pose = motion.at_time(tau).unwrap();
        centre = centre.max((pose.translation.vector - c).norm());
        rotation = rotation.max(angle(&pose.rotation.into_inner(), &q));
    }
    (centre, rotation)
}

/// With times: the largest error *in time* (at each sample time against the body at that
/// time) of the centre and of the rotation, ours, SciPy's (CubicSpline on the centres,
/// RotationSpline on the rotations, both on the key times) and Drake's `PiecewisePose`
/// (not-a-knot cubic positions, slerp rotations); and with the exact velocities given, ours
/// against Drake's cubic Hermite positions (its slerp takes no velocities).
fn compare_timed(dir: &Path) -> Vec<serde_json::Value> {
    let body = TumblingBody::new(DURATION);
    let mut rows = Vec::new();
    for keys in TUMBLING_KEYS {
        let (_, poses, samples) = timed_keys(keys);
        let (oc, or) = ours_in_time(&poses, &body, &samples);
        let (tc, tr) = theirs_in_time(dir, &format!("scipy_timed_{keys}.json"), &body, &samples)
            .expect("SciPy's samples");
        let drake = theirs_in_time(dir, &format!("drake_timed_{keys}.json"), &body, &samples);
        let (_, with, _) = timed_keys_with(keys, true);
        let (vc, vr) = ours_in_time(&with, &body, &samples);
        let drake_v = theirs_in_time(dir, &format!("drake_hermite_{keys}.json"), &body, &samples);
        rows.push(json!({
            "keys": keys, "ours_centre": oc, "ours_rotation": or, "scipy_centre": tc, "scipy_rotation": tr,
            "drake_centre": drake.map(|d| d.0), "drake_rotation": drake.map(|d| d.1),
            "ours_v_centre": vc, "ours_v_rotation": vr,
            "drake_v_centre": drake_v.map(|d| d.0), "drake_v_rotation": drake_v.map(|d| d.1),
        }));
    }
    rows
}

/// The largest geometric error over the whole range and over its central half of the
/// rotations `qs` sampled at `samples`, against the tumbling body.
fn errors(body: &TumblingBody, samples: &[f64], qs: &[Quaternion<f64>], window: f64) -> (f64, f64) {
    let t = body.duration();
    let (mut full, mut central) = (0.0f64, 0.0f64);
    for (s, q) in samples.iter().zip(qs) {
        let (e, at) = distance_to_curve(
            q,
            |x| body.rotation(x).0,
            (s - window).max(0.0),
            (s + window).min(t),
        );
        full = full.max(e);
        if (0.25 * t..=0.75 * t).contains(&at) {
            central = central.max(e);
        }
    }
    (full, central)
}

fn compare_errors(dir: &Path) {
    let body = TumblingBody::new(DURATION);
    let mut rows = Vec::new();
    for keys in TUMBLING_KEYS {
        let (s, poses, samples) = tumbling(keys);
        let window = 2.0 * (s[1] - s[0]);
        let motion = fit(&HermiteData::new(&poses).unwrap(), &FitOptions::DEFAULT).unwrap();
        // our motion at the same parameters: s maps to u through the key parameters
        // (position 2k at u = k, the odd keys at u = k + t₂), piecewise linearly between
        // them, which is enough for a geometric error
        let ours: Vec<Quaternion<f64>> = (0..motion.segment_count())
            .flat_map(|k| (0..2 * PER_INTERVAL).map(move |j| (k, j)))
            .map(|(k, j)| {
                motion
                    .quaternion(k as f64 + j as f64 / (2 * PER_INTERVAL) as f64)
                    .unwrap()
            })
            .chain(std::iter::once(
                motion.quaternion(motion.segment_count() as f64).unwrap(),
            ))
            .collect();
        let ours_at: Vec<f64> = (0..ours.len())
            .map(|i| body.duration() * i as f64 / (ours.len() - 1) as f64)
            .collect();
        let theirs: Vec<[f64; 4]> = serde_json::from_str(
            &std::fs::read_to_string(dir.join(format!("scipy_tumbling_{keys}.json"))).unwrap(),
        )
        .unwrap();
        let theirs: Vec<Quaternion<f64>> = theirs
            .iter()
            .map(|q| Quaternion::new(q[0], q[1], q[2], q[3]))
            .collect();
        let (of, oc) = errors(&body, &ours_at, &ours, window);
        let (tf, tc) = errors(&body, &samples, &theirs, window);
        rows.push(json!({
            "keys": keys, "ours_full": of, "ours_central": oc, "scipy_full": tf, "scipy_central": tc,
            "layout": motion.layout().to_string(), "segments": motion.segment_count(),
        }));
    }
    println!("{}", json!({"tumbling": rows, "timed": compare_timed(dir)}));
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.as_slice() {
        [flag, dir] if flag == "--errors" => compare_errors(Path::new(dir)),
        [dir] => generate(Path::new(dir)),
        _ => generate(Path::new(".")),
    }
}

//! Recorded logs and the left-out-poses protocol: every `k`-th pose of a log (with its
//! time, no velocities) is a key, the motion fitted to the keys with default options is
//! evaluated at the times of the poses left out, and its errors there are compared with
//! SciPy's `CubicSpline` + `RotationSpline` on the same keys (`tests/reference/logs.py`).

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rational_motion::{FitOptions, HermiteData, Position, RationalMotion, fit};

/// One recorded pose: time, centre, unit rotation (scalar first).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// The time.
    pub time: f64,
    /// The position of the body's origin.
    pub center: Vector3<f64>,
    /// The rotation.
    pub rotation: Quaternion<f64>,
}

/// Reads a TUM-format trajectory (`timestamp tx ty tz qx qy qz qw` per line, `#` comments;
/// the quaternion scalar last) with the reader `ratmotion fit` uses
/// ([`rational_motion_cli::logs`]).
///
/// # Panics
/// On a log that does not read (this is test data).
pub fn read_tum(text: &str) -> Vec<Pose> {
    use rational_motion_cli::logs::{InputFormat, LogOptions, read_log};
    let log =
        read_log(text, &LogOptions::DEFAULT.with_format(InputFormat::Tum)).expect("a TUM log");
    log.positions
        .into_iter()
        .map(|p| Pose {
            time: p.time.expect("TUM lines have times"),
            center: p.center,
            rotation: p.rotation,
        })
        .collect()
}

/// The log in `tests/data/`: TUM RGB-D `freiburg1_xyz`, motion-capture ground truth.
pub fn tum_fr1_xyz() -> Vec<Pose> {
    read_tum(include_str!("../data/tum-fr1-xyz-groundtruth.txt"))
}

/// Root-mean-square and largest error, for positions (length) and rotations (radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Errors {
    /// Position error: RMS.
    pub position_rms: f64,
    /// Position error: largest.
    pub position_max: f64,
    /// Rotation angle error: RMS.
    pub rotation_rms: f64,
    /// Rotation angle error: largest.
    pub rotation_max: f64,
}

/// The keys (every `k`-th pose, with its time) and the indices of the poses left out
/// between the first and the last key.
pub fn split(log: &[Pose], k: usize) -> (Vec<Position>, Vec<usize>) {
    let last = (log.len() - 1) / k * k;
    let keys = (0..=last)
        .step_by(k)
        .map(|i| {
            let p = log[i];
            Position::from_quaternion(p.center, p.rotation).at_time(p.time)
        })
        .collect();
    let out = (0..last).filter(|i| i % k != 0).collect();
    (keys, out)
}

/// The motion through every `k`-th pose of `log` with `options`, and its errors at the
/// poses left out.
///
/// # Panics
/// When the fit or an evaluation fails (this is a test).
pub fn left_out_errors(log: &[Pose], k: usize, options: &FitOptions) -> (RationalMotion, Errors) {
    let (keys, out) = split(log, k);
    let motion = fit(&HermiteData::new(&keys).expect("valid keys"), options).expect("a fit");
    let errors = errors_at(&motion, log, &out);
    (motion, errors)
}

/// The errors of `motion` at the poses `which` of `log`, in time.
///
/// # Panics
/// When an evaluation fails.
pub fn errors_at(motion: &RationalMotion, log: &[Pose], which: &[usize]) -> Errors {
    let (mut p2, mut pm, mut r2, mut rm) = (0.0, 0.0f64, 0.0, 0.0f64);
    for &i in which {
        let pose = motion.at_time(log[i].time).expect("inside the key times");
        let dp = (pose.translation.vector - log[i].center).norm();
        let q = UnitQuaternion::from_quaternion(log[i].rotation);
        let dr = pose.rotation.angle_to(&q);
        p2 += dp * dp;
        r2 += dr * dr;
        pm = pm.max(dp);
        rm = rm.max(dr);
    }
    let n = which.len().max(1) as f64;
    Errors {
        position_rms: (p2 / n).sqrt(),
        position_max: pm,
        rotation_rms: (r2 / n).sqrt(),
        rotation_max: rm,
    }
}

/// A synthetic recorded log of `count` poses at `rate` Hz (seeded): a handheld-like motion
/// (a few incommensurate sinusoids, centre spread about a metre, turning up to a radian a
/// second) with white noise (0.1 mm, 1 mrad), rounded to 0.1 mm and 1e-4 in the quaternion
/// as motion-capture logs are, three stretches where the body holds still, timestamps
/// jittered by 2 % of the interval, and one frame in a thousand delivered late: its time
/// 0.1 ms after its predecessor's.
pub fn synthetic_log(count: usize, rate: f64, seed: u64) -> Vec<Pose> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let mut normal = move || {
        let (a, b): (f64, f64) = (rng.random_range(1e-300..1.0), rng.random_range(0.0..1.0));
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    };
    let duration = count as f64 / rate;
    // the body holds still from a to b: its clock for the motion stops
    let holds = [(0.2, 0.23), (0.5, 0.52), (0.8, 0.81)].map(|(a, b)| (a * duration, b * duration));
    let clock = |t: f64| {
        let mut c = t;
        for (a, b) in holds {
            c -= (t.min(b) - a).max(0.0);
        }
        c
    };
    let round = |x: f64, step: f64| (x / step).round() * step;
    let dt = 1.0 / rate;
    let mut out: Vec<Pose> = Vec::with_capacity(count);
    for i in 0..count {
        let t = i as f64 * dt;
        let s = clock(t);
        let c = Vector3::new(
            0.6 * (0.31 * s).sin() + 0.1 * (1.7 * s).sin(),
            0.5 * (0.23 * s + 1.0).cos() + 0.05 * (2.3 * s).cos(),
            1.2 + 0.2 * (0.41 * s).sin(),
        ) + Vector3::new(normal(), normal(), normal()) * 1e-4;
        let r = UnitQuaternion::from_euler_angles(
            0.4 * (0.37 * s).sin() + 1e-3 * normal(),
            0.3 * (0.29 * s).cos() + 1e-3 * normal(),
            0.8 * (0.19 * s).sin() + 0.2 * (1.1 * s).sin() + 1e-3 * normal(),
        );
        let q = r.quaternion();
        let held = holds.iter().any(|(a, b)| t >= *a && t <= *b);
        let pose = if held && !out.is_empty() {
            // a held body: the same rounded pose again
            Pose {
                time: 0.0,
                ..out[out.len() - 1]
            }
        } else {
            Pose {
                time: 0.0,
                center: c.map(|x| round(x, 1e-4)),
                rotation: Quaternion::new(
                    round(q.w, 1e-4),
                    round(q.i, 1e-4),
                    round(q.j, 1e-4),
                    round(q.k, 1e-4),
                ),
            }
        };
        let jitter = 0.02 * dt * normal().clamp(-2.0, 2.0);
        let late = i % 1000 == 500;
        let time = match out.last() {
            Some(prev) if late => prev.time + 1e-4,
            _ => 1.3e9 + t + jitter,
        };
        out.push(Pose { time, ..pose });
    }
    out
}

/// A smooth log with white noise: the tumbling body of the testkit (turning about 1.2 rad
/// per second, its centre moving about a unit per second) sampled at 1 000 poses over 6 s,
/// every centre coordinate given white noise of `sigma` (length) and every rotation one of
/// `sigma` radians per axis (a random rotation vector), seeded.
pub fn noisy_log(sigma: f64, seed: u64) -> Vec<Pose> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let mut normal = move || {
        let (a, b): (f64, f64) = (rng.random_range(1e-300..1.0), rng.random_range(0.0..1.0));
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    };
    let body = rational_motion_testkit::TumblingBody::new(6.0);
    let count = 1000;
    (0..count)
        .map(|i| {
            let t = body.duration() * i as f64 / (count - 1) as f64;
            let (c, _) = body.center(t);
            let (q, _) = body.rotation(t);
            let noise = UnitQuaternion::from_scaled_axis(
                Vector3::new(normal(), normal(), normal()) * sigma,
            );
            Pose {
                time: t,
                center: c + Vector3::new(normal(), normal(), normal()) * sigma,
                rotation: (noise * UnitQuaternion::from_quaternion(q)).into_inner(),
            }
        })
        .collect()
}

/// Writes a log in the TUM format (for `tests/reference/logs.py`).
pub fn write_tum(log: &[Pose]) -> String {
    let mut s = String::from("# timestamp tx ty tz qx qy qz qw\n");
    for p in log {
        let q = p.rotation;
        s += &format!(
            "{:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}\n",
            p.time, p.center.x, p.center.y, p.center.z, q.i, q.j, q.k, q.w
        );
    }
    s
}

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
/// the quaternion scalar last).
///
/// # Panics
/// On a malformed line (this is test data).
pub fn read_tum(text: &str) -> Vec<Pose> {
    text.lines()
        .filter(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l
                .split_whitespace()
                .map(|x| x.parse().expect("a number"))
                .collect();
            assert_eq!(v.len(), 8, "a TUM line has 8 numbers: {l}");
            Pose {
                time: v[0],
                center: Vector3::new(v[1], v[2], v[3]),
                rotation: Quaternion::new(v[7], v[4], v[5], v[6]),
            }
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

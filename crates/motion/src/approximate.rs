//! Approximation of a dense log within a tolerance by few keys
//! ([maths §14](crate::maths#approximation)).
//!
//! A log of $n$ samples $(\tau_i, C_i, Q_i)$ is approximated by the key layout's motion
//! through a subset $K$ of its samples (the keys, which it passes exactly at their times),
//! chosen so that every sample but the reported outliers lies within the tolerance: position
//! error $|c(\tau_i) - C_i| \le \varepsilon_p$ and rotation angle
//! $\angle(R(\tau_i), Q_i) \le \varepsilon_\theta$. Keys are added where the motion misses,
//! one per interval and round, the worst sample of the interval, until none misses.
//!
//! ```
//! use rational_motion::{Position, approximate::{Tolerance, approximate}};
//! use rational_motion::nalgebra::{UnitQuaternion, Vector3};
//! // 401 samples of a smooth turn: a few keys carry it within 0.1 mm and 0.01°
//! let samples: Vec<Position> = (0..401)
//!     .map(|i| {
//!         let t = i as f64 * 0.01;
//!         let q = UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, 0.5 * t));
//!         Position::new([t.cos(), t.sin(), 0.1 * t], q).at_time(t)
//!     })
//!     .collect();
//! let tolerance = Tolerance::new(1e-4, 0.01f64.to_radians()).unwrap();
//! let a = approximate(&samples, &tolerance).unwrap();
//! assert!(a.keys().len() < 40, "{} keys", a.keys().len());
//! assert!(a.outliers().is_empty());
//! assert!(a.errors().iter().all(|e| e.within(&tolerance)));
//! ```

use crate::{Error, FitOptions, HermiteData, Position, RationalMotion, fit};
use nalgebra::{Quaternion, Vector3};
use rational_motion_quat::rotation_angle;

/// The tolerance of an approximation: a length (in the samples' unit) and an angle
/// (radians), both positive and finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    position: f64,
    angle: f64,
}

impl Tolerance {
    /// A tolerance of `position` (a length) and `angle` (radians).
    ///
    /// # Errors
    /// [`Error::Options`] unless both are positive and finite.
    pub fn new(position: f64, angle: f64) -> Result<Self, Error> {
        if !(position.is_finite() && position > 0.0 && angle.is_finite() && angle > 0.0) {
            return Err(Error::Options(format!(
                "tolerance {position}, {angle} rad: give a positive length and a positive angle"
            )));
        }
        Ok(Self { position, angle })
    }

    /// The length.
    pub fn position(&self) -> f64 {
        self.position
    }

    /// The angle, radians.
    pub fn angle(&self) -> f64 {
        self.angle
    }
}

/// The error of an approximation at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleError {
    /// $|c(\tau_i) - C_i|$.
    pub position: f64,
    /// The angle between $R(\tau_i)$ and $Q_i$, radians.
    pub angle: f64,
}

impl SampleError {
    /// The larger of the two errors as fractions of their tolerances: at most 1 within it.
    pub fn relative(&self, tolerance: &Tolerance) -> f64 {
        (self.position / tolerance.position).max(self.angle / tolerance.angle)
    }

    /// Whether both errors are within the tolerance.
    pub fn within(&self, tolerance: &Tolerance) -> bool {
        self.relative(tolerance) <= 1.0
    }
}

/// The result of [`approximate`]: the motion, its keys, the error at every sample and the
/// samples found to be outliers.
#[derive(Debug, Clone)]
pub struct Approximation {
    motion: RationalMotion,
    keys: Vec<usize>,
    errors: Vec<SampleError>,
    outliers: Vec<usize>,
    rounds: usize,
}

impl Approximation {
    /// The motion (the key layout through the keys, timed like the samples).
    pub fn motion(&self) -> &RationalMotion {
        &self.motion
    }

    /// The motion, consumed.
    pub fn into_motion(self) -> RationalMotion {
        self.motion
    }

    /// The indices of the samples the motion passes exactly, increasing; the first and the
    /// last sample among them.
    pub fn keys(&self) -> &[usize] {
        &self.keys
    }

    /// The error at every sample, in order.
    pub fn errors(&self) -> &[SampleError] {
        &self.errors
    }

    /// The samples that no smooth motion through their neighbours brings within the
    /// tolerance ([maths (A2)](crate::maths#eq-a2)), increasing: the tolerance is not
    /// promised there.
    pub fn outliers(&self) -> &[usize] {
        &self.outliers
    }

    /// How many rounds of key insertion the approximation took.
    pub fn rounds(&self) -> usize {
        self.rounds
    }
}

/// The number of neighbours on each side that the outlier test's cubic goes through.
const OUTLIER_NEIGHBOURS: usize = 2;

/// Approximates `samples` within `tolerance` by the key layout's motion through a subset of
/// them ([maths §14](crate::maths#approximation)). Samples without times are taken at their
/// indices (sample $i$ at time $i$), so the motion is then timed in samples.
///
/// `progress` is called after each round with the number of keys and of samples still
/// outside the tolerance (the command line's progress on long logs).
///
/// # Errors
/// What [`HermiteData::new`] and [`fit`] return for the samples (fewer than two, times that
/// do not increase, not finite values, a turn of 180° between samples; naming the sample),
/// [`Error::Options`] for samples with velocity data (a log to approximate is poses only)
/// or with times on some but not all.
pub fn approximate_with_progress(
    samples: &[Position],
    tolerance: &Tolerance,
    mut progress: impl FnMut(usize, usize),
) -> Result<Approximation, Error> {
    let n = samples.len();
    if samples
        .iter()
        .any(|p| p.velocity.is_some() || p.tangent.is_some() || p.linear_velocity.is_some())
    {
        return Err(Error::Options(
            "approximate takes poses only (and times): drop the velocities and tangents, which a tolerance fit does not interpolate".into(),
        ));
    }
    let timed = samples.iter().filter(|p| p.time.is_some()).count();
    if timed != 0 && timed != n {
        return Err(Error::Options(
            "give every sample a time, or none (they are then taken at their indices)".into(),
        ));
    }
    let samples: Vec<Position> = samples
        .iter()
        .enumerate()
        .map(|(i, p)| Position {
            time: Some(p.time.unwrap_or(i as f64)),
            ..*p
        })
        .collect();
    // validates every sample (finite, times increasing, quaternions nonzero) once, and
    // gives the unit, sign-aligned rotations the outlier test compares
    let all = HermiteData::new(&samples)?;
    let times: Vec<f64> = samples.iter().filter_map(|p| p.time).collect();
    let centres: Vec<Vector3<f64>> = samples.iter().map(|p| p.center).collect();
    let rotations: Vec<Quaternion<f64>> = all.rotations().rotations().to_vec();
    drop(all);
    let outliers = find_outliers(&times, &centres, &rotations, tolerance);
    let outlier = {
        let mut o = vec![false; n];
        for i in &outliers {
            o[*i] = true;
        }
        o
    };
    let mut is_key = vec![false; n];
    is_key[0] = true;
    is_key[n - 1] = true;
    let mut rounds = 0;
    loop {
        rounds += 1;
        let keys: Vec<usize> = (0..n).filter(|i| is_key[*i]).collect();
        let key_poses: Vec<Position> = keys.iter().map(|i| samples[*i]).collect();
        let motion = fit(&HermiteData::new(&key_poses)?, &FitOptions::DEFAULT)?;
        let mut errors = Vec::with_capacity(n);
        motion.poses_at_times_with(&times, |i, pose| {
            let q = *pose.rotation.quaternion();
            errors.push(SampleError {
                position: (pose.translation.vector - centres[i]).norm(),
                angle: rotation_angle(&q, &rotations[i]),
            });
        })?;
        // per interval between consecutive keys, its worst sample outside the tolerance
        let mut added = 0;
        let mut missing = 0;
        for w in keys.windows(2) {
            let mut worst: Option<(usize, f64)> = None;
            for i in w[0] + 1..w[1] {
                let e = errors[i].relative(tolerance);
                if e > 1.0 && !outlier[i] {
                    missing += 1;
                    if worst.is_none_or(|(_, x)| e > x) {
                        worst = Some((i, e));
                    }
                }
            }
            if let Some((i, _)) = worst {
                is_key[i] = true;
                added += 1;
            }
        }
        progress(keys.len() + added, missing);
        if added == 0 {
            return Ok(Approximation {
                motion,
                keys,
                errors,
                outliers,
                rounds,
            });
        }
    }
}

/// [`approximate_with_progress`] without progress.
///
/// # Errors
/// As [`approximate_with_progress`].
pub fn approximate(samples: &[Position], tolerance: &Tolerance) -> Result<Approximation, Error> {
    approximate_with_progress(samples, tolerance, |_, _| {})
}

/// The error, relative to the tolerance, of the cubic through the samples `others` (times,
/// centres, rotations in ℝ⁴ sign-aligned to sample `i`'s) at sample `i`
/// ([maths (A1)](crate::maths#eq-a1)).
fn left_out_error(
    i: usize,
    others: &[usize],
    times: &[f64],
    centres: &[Vector3<f64>],
    rotations: &[Quaternion<f64>],
    tolerance: &Tolerance,
) -> f64 {
    let tau = times[i];
    let mut c = Vector3::zeros();
    let mut q = Quaternion::new(0.0, 0.0, 0.0, 0.0);
    for &j in others {
        // the Lagrange basis polynomial of j on the others' times, at τ
        let mut l = 1.0;
        for &k in others {
            if k != j {
                l *= (tau - times[k]) / (times[j] - times[k]);
            }
        }
        c += centres[j] * l;
        let r = rotations[j];
        let aligned = if r.coords.dot(&rotations[i].coords) < 0.0 {
            -r
        } else {
            r
        };
        q += aligned * l;
    }
    let e = SampleError {
        position: (c - centres[i]).norm(),
        angle: if q.norm() > 0.0 {
            rotation_angle(&q, &rotations[i])
        } else {
            std::f64::consts::PI
        },
    };
    e.relative(tolerance)
}

/// The nearest `2 OUTLIER_NEIGHBOURS` samples to `i` other than those in `skip`, on both
/// sides where there are enough, increasing.
fn neighbours(i: usize, n: usize, skip: &[usize]) -> Vec<usize> {
    let want = 2 * OUTLIER_NEIGHBOURS;
    let mut out = Vec::with_capacity(want);
    let (mut lo, mut hi) = (i, i);
    // alternate sides, nearest first, until enough are found or none are left
    while out.len() < want && (lo > 0 || hi + 1 < n) {
        if lo > 0 {
            lo -= 1;
            if !skip.contains(&lo) && out.len() < want {
                out.push(lo);
            }
        }
        if hi + 1 < n {
            hi += 1;
            if !skip.contains(&hi) && out.len() < want {
                out.push(hi);
            }
        }
    }
    out.sort_unstable();
    out
}

/// The outliers of [maths (A2)](crate::maths#eq-a2): samples that the cubic through their
/// nearest neighbours misses by more than the tolerance, where each adjacent sample is
/// within it of the cubic through its own nearest neighbours other than the sample (the
/// data around agree among themselves, so the miss is the sample's alone).
fn find_outliers(
    times: &[f64],
    centres: &[Vector3<f64>],
    rotations: &[Quaternion<f64>],
    tolerance: &Tolerance,
) -> Vec<usize> {
    let n = times.len();
    if n < 2 * OUTLIER_NEIGHBOURS + 2 {
        return Vec::new();
    }
    let error = |i: usize, skip: &[usize]| {
        left_out_error(
            i,
            &neighbours(i, n, skip),
            times,
            centres,
            rotations,
            tolerance,
        )
    };
    (1..n - 1)
        .filter(|&i| {
            error(i, &[i]) > 1.0 && [i - 1, i + 1].iter().all(|&j| error(j, &[i, j]) <= 1.0)
        })
        .collect()
}

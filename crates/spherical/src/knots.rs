//! The parametrisation of the key layout: one knot per position, from the key times or
//! from the sizes of the steps between positions ([maths (K1)](crate::maths#eq-k1)).

use crate::{REST_ANGLE, REST_STEP};
use nalgebra::{Quaternion, Vector3};
use rational_motion_poly::PolyError;
use rational_motion_quat::rotation_angle;
use rational_motion_time::{Form, TimeMap};
use thiserror::Error;

/// Where a motion's knots come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KnotSource {
    /// The key times: the motion passes each position at its time, and its parameter is
    /// linear in time on every segment.
    Times,
    /// The sizes of the steps, $\ell_i = \sqrt{|\Delta C_i|^2 + \rho^2\theta_i^2}$ with the
    /// body size $\rho$ (a length): the distance a point at distance $\rho$ from the centre
    /// moves, as far as the centre's step and the rotation angle tell.
    Sizes {
        /// The body size $\rho$ the sizes were computed with.
        body_size: f64,
    },
}

/// Why knots could not be formed. Positions are numbered from 0.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum KnotError {
    /// Fewer than two positions, or a number of times or centres that is not the number
    /// of rotations.
    #[error("{count} positions given: a motion needs at least 2")]
    Count {
        /// The number of positions.
        count: usize,
    },
    /// The inputs disagree in length.
    #[error("{given} {what} for {positions} positions: give one per position")]
    Length {
        /// What was counted.
        what: &'static str,
        /// How many were given.
        given: usize,
        /// The number of positions.
        positions: usize,
    },
    /// A time that is not finite, or not after the one before.
    #[error(
        "position {position}: its time {} is not a finite number after the time of the position before",
        rational_motion_poly::Shown(*.time)
    )]
    Time {
        /// The position.
        position: usize,
        /// Its time.
        time: f64,
    },
    /// A body size that is not finite and positive.
    #[error("the body size {0} is not a finite positive length")]
    BodySize(f64),
}

/// The knots $s_0 < s_1 < \dots < s_n$ of a key-layout motion, one per position: segment
/// $k$ runs over $[s_k, s_{k+1}]$, and its local parameter is $t = (s - s_k)/h_k$ with
/// $h_k = s_{k+1} - s_k$ ([maths §12](crate::maths#key-spline)). The rotation, the centre and
/// the time map all read these; nothing else chooses the parametrisation.
///
/// Built by [`Knots::from_times`] or [`Knots::from_sizes`], which guarantee strictly
/// increasing finite values, so the fields are private.
#[derive(Debug, Clone, PartialEq)]
pub struct Knots {
    values: Vec<f64>,
    spacing: Vec<f64>,
    source: KnotSource,
    /// Per interval, how far its time is out of step with its poses (0: not at all, 1:
    /// wholly; [`Knots::timing_glitches`]).
    glitches: Vec<f64>,
}

/// An interval whose implied speed (step size over duration) is more than this many times
/// both neighbours' starts to count as a timing glitch ([maths (K6)](crate::maths#eq-k6));
/// at twice this it counts fully.
pub(crate) const GLITCH_SPEED_RATIO: f64 = 3.0;

/// … and whose duration is below this fraction of its shorter neighbour's (fully below half
/// of it): a timestamp squeezed against its neighbour's, as a frame delivered late gets.
pub(crate) const GLITCH_DURATION_RATIO: f64 = 0.5;

impl Knots {
    /// The key times as knots.
    ///
    /// # Errors
    /// [`KnotError::Count`] for fewer than two, [`KnotError::Time`] for a time that is not
    /// finite or not after its predecessor (the interval lengths must be positive floats:
    /// times equal to rounding are equal).
    pub fn from_times(times: &[f64]) -> Result<Self, KnotError> {
        if times.len() < 2 {
            return Err(KnotError::Count { count: times.len() });
        }
        let mut spacing = Vec::with_capacity(times.len() - 1);
        for (position, t) in times.iter().enumerate() {
            let ok = t.is_finite() && (position == 0 || t - times[position - 1] > 0.0);
            if !ok {
                return Err(KnotError::Time { position, time: *t });
            }
            if position > 0 {
                spacing.push(t - times[position - 1]);
            }
        }
        let glitches = vec![0.0; spacing.len()];
        Ok(Self {
            values: times.to_vec(),
            spacing,
            source: KnotSource::Times,
            glitches,
        })
    }

    /// [`Knots::from_times`] that also marks the intervals whose times are out of step with
    /// their poses ([`Knots::timing_glitches`], [maths (K6)](crate::maths#eq-k6)): a step far
    /// faster than both neighbours' over an interval far shorter than theirs, the mark of a
    /// timestamp off by a fraction of the sampling interval. The speeds are the step sizes of
    /// [`Knots::from_sizes`] (with `body_size`) over the durations.
    ///
    /// # Errors
    /// As [`Knots::from_times`], and [`KnotError::Length`], [`KnotError::BodySize`].
    pub fn from_times_and_poses(
        times: &[f64],
        rotations: &[Quaternion<f64>],
        centres: &[Vector3<f64>],
        body_size: Option<f64>,
    ) -> Result<Self, KnotError> {
        let mut knots = Self::from_times(times)?;
        let sizes = Self::from_sizes(rotations, centres, body_size)?;
        if sizes.len() != knots.len() {
            return Err(KnotError::Length {
                what: "rotations",
                given: sizes.len(),
                positions: knots.len(),
            });
        }
        let h = &knots.spacing;
        let n = h.len();
        // speeds from the raw steps (a repeated pose's filled size would count as motion)
        let steps: Vec<f64> = (0..n)
            .map(|i| (centres[i + 1] - centres[i]).norm())
            .collect();
        let angles: Vec<f64> = (0..n)
            .map(|i| rotation_angle(&rotations[i], &rotations[i + 1]))
            .collect();
        let speed: Vec<f64> = (0..n)
            .map(|i| steps[i].hypot(sizes.body_size().unwrap_or(1.0) * angles[i]) / h[i])
            .collect();
        // an interval where the whole body rests (both parts within the splines' rest
        // thresholds, (K4)) is no measure of pace: a move next to a stop is no glitch, and a
        // near-rest must count as the rest it is clamped to, or noise below the threshold
        // would switch the clamp on
        let largest = steps.iter().fold(0.0f64, |m, s| m.max(*s));
        let rests: Vec<bool> = (0..n)
            .map(|i| angles[i] <= REST_ANGLE && !(steps[i] > REST_STEP * largest))
            .collect();
        for i in 0..n {
            let neighbours = [i.checked_sub(1), (i + 1 < n).then_some(i + 1)];
            let mut fastest = 0.0f64;
            let mut shortest = f64::INFINITY;
            for j in neighbours.into_iter().flatten().filter(|j| !rests[*j]) {
                fastest = fastest.max(speed[j]);
                shortest = shortest.min(h[j]);
            }
            if !(fastest > 0.0 && shortest.is_finite()) {
                continue;
            }
            let fast =
                ((speed[i] / fastest - GLITCH_SPEED_RATIO) / GLITCH_SPEED_RATIO).clamp(0.0, 1.0);
            let short = ((GLITCH_DURATION_RATIO - h[i] / shortest) / (0.5 * GLITCH_DURATION_RATIO))
                .clamp(0.0, 1.0);
            knots.glitches[i] = fast * short;
        }
        Ok(knots)
    }

    /// Knots from the step sizes $\ell_i = \sqrt{|C_{i+1} - C_i|^2 + \rho^2\theta_i^2}$, $\theta_i$
    /// the rotation angle between consecutive rotations ([maths (K1)](crate::maths#eq-k1)).
    /// `body_size` is $\rho$; `None` takes the root-mean-square distance of the centres from
    /// their centroid (the size of the region the motion covers), or 1 where the centre
    /// never moves (then only the angles count, and their scale does not matter). A step
    /// where neither the centre nor the rotation moves (a repeated pose, which the motion
    /// holds still) gets the mean size of the other steps, or 1.
    ///
    /// # Errors
    /// [`KnotError::Count`], [`KnotError::Length`], [`KnotError::BodySize`].
    pub fn from_sizes(
        rotations: &[Quaternion<f64>],
        centres: &[Vector3<f64>],
        body_size: Option<f64>,
    ) -> Result<Self, KnotError> {
        let n = rotations.len();
        if n < 2 {
            return Err(KnotError::Count { count: n });
        }
        if centres.len() != n {
            return Err(KnotError::Length {
                what: "centres",
                given: centres.len(),
                positions: n,
            });
        }
        let rho = match body_size {
            Some(b) if !(b.is_finite() && b > 0.0) => return Err(KnotError::BodySize(b)),
            Some(b) => b,
            None => default_body_size(centres),
        };
        let mut spacing: Vec<f64> = (0..n - 1)
            .map(|i| {
                let step = (centres[i + 1] - centres[i]).norm();
                step.hypot(rho * rotation_angle(&rotations[i], &rotations[i + 1]))
            })
            .collect();
        let moving: Vec<f64> = spacing
            .iter()
            .copied()
            .filter(|h| *h > 0.0 && h.is_finite())
            .collect();
        let fill = if moving.is_empty() {
            1.0
        } else {
            moving.iter().sum::<f64>() / moving.len() as f64
        };
        for h in &mut spacing {
            if !(*h > 0.0 && h.is_finite()) {
                *h = fill;
            }
        }
        let mut values = Vec::with_capacity(n);
        values.push(0.0);
        for h in &mut spacing {
            let last = values[values.len() - 1];
            // a step below the rounding of the knots so far does not register in them: it
            // counts as a repeated pose
            if !(last + *h > last) {
                *h = fill;
            }
            values.push(last + *h);
        }
        // h_k = s_{k+1} − s_k exactly, as a motion rebuilt from its knots takes it (the sum
        // rounds: the step size itself can differ from the difference in its last bit)
        for (h, s) in spacing.iter_mut().zip(values.windows(2)) {
            *h = s[1] - s[0];
        }
        let glitches = vec![0.0; spacing.len()];
        Ok(Self {
            values,
            spacing,
            source: KnotSource::Sizes { body_size: rho },
            glitches,
        })
    }

    /// The body size of sizes knots.
    pub fn body_size(&self) -> Option<f64> {
        match self.source {
            KnotSource::Sizes { body_size } => Some(body_size),
            KnotSource::Times => None,
        }
    }

    /// Per interval, the weight $\lambda \in [0, 1]$ with which its time is out of step with
    /// its poses ([maths (K6)](crate::maths#eq-k6)): 0 for every interval of knots from sizes
    /// and of [`Knots::from_times`]; from [`Knots::from_times_and_poses`], rising from 0 to 1
    /// as the interval's speed passes `GLITCH_SPEED_RATIO` to twice it (against the faster
    /// neighbour) and its duration falls from `GLITCH_DURATION_RATIO` to half of it (against
    /// the shorter one). The splines then take their slopes at its two knots from across it.
    pub fn timing_glitches(&self) -> &[f64] {
        &self.glitches
    }

    /// The knot values $s_\ell$, one per position.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The interval lengths $h_i = s_{i+1} - s_i > 0$, one per segment.
    pub fn spacing(&self) -> &[f64] {
        &self.spacing
    }

    /// The number of positions.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Never true: there are at least two knots.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Where the knots come from.
    pub fn source(&self) -> KnotSource {
        self.source
    }

    /// Whether the knots are the key times.
    pub fn is_timed(&self) -> bool {
        self.source == KnotSource::Times
    }

    /// With times, the key layout's time map $u(\tau) = k + (\tau - \tau_k)/h_k$ on
    /// $[\tau_k, \tau_{k+1}]$ ([maths (K1)](crate::maths#eq-k1)): linear on every segment
    /// (its one-sided slopes at a knot are the two neighbouring $1/h$), so position $\ell$
    /// sits at $u = \ell$ and every velocity in time is the velocity in $u$ over $h_k$.
    /// `None` for knots from sizes, which have no time.
    ///
    /// # Errors
    /// [`PolyError`] only if the knots were not increasing, which their constructors rule out.
    pub fn time_map(&self) -> Result<Option<TimeMap>, PolyError> {
        if !self.is_timed() {
            return Ok(None);
        }
        let h = &self.spacing;
        let n = h.len();
        let slopes: Vec<[f64; 2]> = (0..=n)
            .map(|l| {
                [
                    1.0 / h[l.saturating_sub(1).min(n - 1)],
                    1.0 / h[l.min(n - 1)],
                ]
            })
            .collect();
        let values: Vec<f64> = (0..=n).map(|l| l as f64).collect();
        TimeMap::new(self.values.clone(), values, slopes, Form::Linear).map(Some)
    }
}

/// The default body size: the root-mean-square distance of the centres from their
/// centroid, or 1 where that is zero (or not finite).
fn default_body_size(centres: &[Vector3<f64>]) -> f64 {
    let n = centres.len() as f64;
    let mean = centres.iter().sum::<Vector3<f64>>() / n;
    let rms = (centres
        .iter()
        .map(|c| (c - mean).norm_squared())
        .sum::<f64>()
        / n)
        .sqrt();
    if rms > 0.0 && rms.is_finite() {
        rms
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn a_move_next_to_a_rest_is_no_glitch_whether_the_rest_is_exact_or_within_its_threshold() {
        // a property-test case: 0.11 s of motion, then the pose held for 0.29 s. With the
        // rest exact the glitch test had no moving neighbour; with the held centre 1.7e-9 off
        // (a rest to the splines, under REST_STEP of the largest step) it took the
        // neighbour's speed near zero as the pace, weighted the move 0.47 as a late frame,
        // and the motion moved by 6.6e-3 for the 1e-9 change
        let q = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3).into_inner();
        let turned = UnitQuaternion::from_euler_angles(0.12, 0.2, 0.3).into_inner();
        let times = [0.0, 0.111, 0.4];
        let (a, b) = (
            Vector3::new(1.25, 0.01, -0.37),
            Vector3::new(1.39, -0.04, -0.33),
        );
        for held in [b, b + Vector3::new(1e-9, -1e-9, 1e-9)] {
            let k = Knots::from_times_and_poses(&times, &[q, turned, turned], &[a, b, held], None)
                .unwrap();
            assert_eq!(k.timing_glitches(), &[0.0, 0.0], "held at {held}");
        }
        // a late frame between two moving neighbours still counts: four poses evenly
        // spaced, the middle interval's time squeezed to a tenth
        let c: Vec<Vector3<f64>> = (0..4)
            .map(|i| Vector3::new(f64::from(i), 0.0, 0.0))
            .collect();
        let k = Knots::from_times_and_poses(&[0.0, 0.1, 0.11, 0.21], &[q; 4], &c, None).unwrap();
        assert_eq!(k.timing_glitches()[1], 1.0);
        assert_eq!(k.timing_glitches()[0], 0.0);
    }

    #[test]
    fn times_must_increase() {
        let k = Knots::from_times(&[1.0e9, 1.0e9 + 0.01, 1.0e9 + 0.03]).unwrap();
        assert!(k.is_timed());
        assert!((k.spacing()[1] - 0.02).abs() < 1e-6);
        assert_eq!(
            Knots::from_times(&[0.0, 1.0, 1.0]),
            Err(KnotError::Time {
                position: 2,
                time: 1.0
            })
        );
        assert!(Knots::from_times(&[0.0, f64::NAN]).is_err());
        assert_eq!(
            Knots::from_times(&[0.0]),
            Err(KnotError::Count { count: 1 })
        );
    }

    #[test]
    fn the_time_map_of_times_is_linear_on_every_segment() {
        let k = Knots::from_times(&[2.0, 2.5, 4.0, 4.25]).unwrap();
        let map = k.time_map().unwrap().unwrap();
        for (tau, u, slope) in [
            (2.0, 0.0, 2.0),
            (2.2, 0.4, 2.0),
            (3.25, 1.5, 1.0 / 1.5),
            // at a knot, the slope from the left (the unit-knot convention)
            (4.0, 2.0, 1.0 / 1.5),
            (4.2, 2.8, 4.0),
            (4.25, 3.0, 4.0),
        ] {
            let (value, derivative) = map.eval(tau);
            assert!((value - u).abs() < 1e-14, "{tau}: {value}");
            assert!((derivative - slope).abs() < 1e-12, "{tau}: {derivative}");
        }
        let z = UnitQuaternion::identity().into_inner();
        let sizes = Knots::from_sizes(&[z, z], &[Vector3::zeros(), Vector3::x()], None).unwrap();
        assert_eq!(sizes.time_map(), Ok(None));
    }

    #[test]
    fn sizes_combine_steps_and_angles() {
        let z = |a: f64| *UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a).quaternion();
        let rotations = [z(0.0), z(0.0), z(0.5), z(0.5), z(0.5)];
        let centres = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(3.0, 0.0, 0.0),
            Vector3::new(3.0, 0.0, 0.0),
            Vector3::new(3.0, 4.0, 0.0),
            Vector3::new(3.0, 4.0, 0.0),
        ];
        let k = Knots::from_sizes(&rotations, &centres, Some(2.0)).unwrap();
        let h = k.spacing();
        assert!((h[0] - 3.0).abs() < 1e-15);
        assert!((h[1] - 1.0).abs() < 1e-12); // ρθ = 2 · 0.5
        assert!((h[2] - 4.0).abs() < 1e-15);
        // the repeated pose takes the mean of the others
        assert!((h[3] - (8.0 / 3.0)).abs() < 1e-12);
        assert_eq!(k.source(), KnotSource::Sizes { body_size: 2.0 });
        // the default body size is the centres' spread
        let d = Knots::from_sizes(&rotations, &centres, None).unwrap();
        let KnotSource::Sizes { body_size } = d.source() else {
            panic!()
        };
        assert!(body_size > 1.0 && body_size < 3.0);
        assert!(Knots::from_sizes(&rotations, &centres, Some(-1.0)).is_err());
    }
}

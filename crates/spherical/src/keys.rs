//! Rotation keys: the spherical solver's validated input.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rational_motion_poly::{Coefficient, Derived, lagrange_slopes, stretch_slopes};
use rational_motion_quat::{
    align_signs, angular_velocity_fixed, rotation_angle, velocity_from_body, velocity_from_fixed,
};
use thiserror::Error;

/// Rotational derivative data of a position, in any of three forms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Velocity {
    /// A velocity quaternion $U = Q'$ of the unit curve (any part along $Q$ is ignored).
    Quaternion(Quaternion<f64>),
    /// An angular velocity in the fixed frame: $U = \tfrac12\omega Q$.
    Fixed(Vector3<f64>),
    /// An angular velocity in the body frame: $U = \tfrac12 Q\omega$.
    Body(Vector3<f64>),
}

impl Velocity {
    /// The form in words, as messages name it: `velocity quaternion`, `angular velocity`
    /// (in the fixed frame) or `body-frame angular velocity` (input formats have their own
    /// spellings).
    pub fn name(&self) -> &'static str {
        match self {
            Velocity::Quaternion(_) => "velocity quaternion",
            Velocity::Fixed(_) => "angular velocity",
            Velocity::Body(_) => "body-frame angular velocity",
        }
    }

    fn is_finite(&self) -> bool {
        match self {
            Velocity::Quaternion(u) => u.is_finite(),
            Velocity::Fixed(w) | Velocity::Body(w) => w.is_finite(),
        }
    }

    /// The velocity quaternion of the unit curve through `q` (unit), for data given with a
    /// rotation of length `len` (a given $U$ is divided by it, as $Q$ is).
    fn quaternion(&self, q: &UnitQuaternion<f64>, len: f64) -> Quaternion<f64> {
        match self {
            Velocity::Quaternion(u) => u / len,
            Velocity::Fixed(w) => velocity_from_fixed(q, w),
            Velocity::Body(w) => velocity_from_body(q, w),
        }
    }
}

/// One position's rotational data, as given: a rotation of any nonzero length and,
/// optionally, its derivative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotationKey {
    /// The rotation as a quaternion, scalar first (any nonzero length).
    pub rotation: Quaternion<f64>,
    /// The rotational derivative, if known.
    pub velocity: Option<Velocity>,
}

/// Why rotation keys were refused. Positions are numbered from 0.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum KeyError {
    /// Fewer than two positions.
    #[error("{} given: a motion needs at least 2 positions", if *count == 1 { "1 position".to_string() } else { format!("{count} positions") })]
    PositionCount {
        /// Number of positions.
        count: usize,
    },
    /// A rotation component is NaN or infinite.
    #[error("position {position}: the rotation is not finite")]
    NonFiniteRotation {
        /// The position.
        position: usize,
    },
    /// A component of the rotational derivative is NaN or infinite.
    #[error("position {position}: the {form} is not finite")]
    NonFiniteVelocity {
        /// The position.
        position: usize,
        /// The form it was given in ([`Velocity::name`]).
        form: &'static str,
    },
    /// The rotation quaternion is zero: it represents no rotation.
    #[error("position {position}: the rotation quaternion is zero")]
    ZeroRotation {
        /// The position.
        position: usize,
    },
    /// [`RotationKeys::with_durations`]: not one duration per interval between positions.
    #[error(
        "{count} interval durations given for {positions} positions: give one per interval ({} here)",
        positions - 1
    )]
    DurationCount {
        /// Number of durations.
        count: usize,
        /// Number of positions.
        positions: usize,
    },
    /// [`RotationKeys::with_durations`]: a duration is not finite and positive.
    #[error(
        "the interval from position {interval} to the next takes {} time units: key times must be finite and strictly increasing",
        rational_motion_poly::Shown(*.duration)
    )]
    Duration {
        /// The interval (its first position).
        interval: usize,
        /// Its duration.
        duration: f64,
    },
}

/// The points of a velocity estimate: five where the rotation moves through five
/// consecutive positions (error $O(h^4)$; [maths §7](crate::maths#pose-only)), fewer where it
/// moves through fewer.
pub(crate) const VELOCITY_STENCIL: usize = 5;

/// The points of a velocity estimate of timed keys ([`RotationKeys::with_stencil`]): seven,
/// error $O(h^6)$, the motion's own order ([maths §11](crate::maths#speeds-in-time)).
pub const TIMED_VELOCITY_STENCIL: usize = 7;

/// The angular speeds $\lvert\omega\rvert$ per time unit estimated from the rotations and the
/// durations `spacing` of their intervals ([maths §11](crate::maths#speeds-in-time)): the unit
/// quaternions, signs aligned, their slopes on the times by the polynomial through the
/// `VELOCITY_STENCIL` nearest ([`lagrange_slopes`]), and $\lvert\omega\rvert = 2\lvert q'\bar q\rvert$. Not
/// finite where a rotation is zero or not finite (the caller validates them first).
#[must_use]
pub fn angular_speeds_in_time(rotations: &[Quaternion<f64>], spacing: &[f64]) -> Vec<f64> {
    let mut unit: Vec<Quaternion<f64>> = rotations.iter().map(|q| q / q.norm()).collect();
    align_signs(&mut unit);
    unit_angular_speeds_in_time(&unit, spacing)
}

/// [`angular_speeds_in_time`] of rotations that are unit and sign aligned already (a
/// [`RotationKeys::rotations`], normalised and aligned by the same operations): the same
/// numbers, without normalising twice.
#[must_use]
pub fn unit_angular_speeds_in_time(unit: &[Quaternion<f64>], spacing: &[f64]) -> Vec<f64> {
    let slopes = lagrange_slopes(unit, spacing, VELOCITY_STENCIL);
    unit.iter()
        .zip(&slopes)
        .map(|(q, dq)| angular_velocity_fixed(q, dq).norm())
        .collect()
}

/// Two consecutive rotations closer than this (radians) mean the body rests between them:
/// a knot next to such a gap is a rest when its velocity is not given
/// ([maths §4b](crate::maths#spherical-energy)). Far above the rounding of float32 data
/// (about $10^{-7}$), far below any turn a motion means to make between keys.
pub(crate) const REST_ANGLE: f64 = 1e-6;

/// A centre step at most this times the largest step of the data is a rest: the centre
/// stays put between those two positions ([maths §7](crate::maths#pose-only)). Far above
/// the rounding of float32 data (a relative $6\cdot10^{-8}$ of the coordinates), far below
/// any step a motion means to make. The translational part's rests use it; the knots' glitch
/// test ([maths (K6)](crate::maths#eq-k6)) uses it with the rotations' `REST_ANGLE` to leave out an
/// interval where the whole body rests.
pub const REST_STEP: f64 = 1e-6;

/// Validated rotation data of two or more positions: unit quaternions with consecutive dot
/// products $\ge 0$, the velocity quaternions given (at some, all or none of the positions),
/// and estimates of the missing ones where the rotation moves.
///
/// Built only by [`RotationKeys::new`], which checks everything the solver relies on, so
/// the fields are private. The estimates are formed the first time one is asked for
/// ([`RotationKeys::estimate`]): the key layout never asks (its spline has slopes of its
/// own), and the stencils were a sixth of the instructions of validating and fitting
/// pose-only keys that way (callgrind: 993 of 6 180 a key).
/// They are a function of the other fields, so two keys are equal when those are.
#[derive(Debug, Clone, PartialEq)]
pub struct RotationKeys {
    rotations: Vec<Quaternion<f64>>,
    given: Vec<Option<Quaternion<f64>>>,
    /// The points of the velocity estimates' stencil.
    stencil: usize,
    estimates: Derived<Vec<Option<Quaternion<f64>>>>,
    flipped: Vec<usize>,
    durations: Option<Vec<f64>>,
}

impl RotationKeys {
    /// Validates and prepares rotation keys:
    ///
    /// 1. checks the count (at least 2) and that every number is finite;
    /// 2. normalises each rotation $Q$ (a zero quaternion is an error) and converts a given
    ///    derivative to a velocity quaternion $U$ of the unit curve (a given $U$ is divided
    ///    by $|Q|$; angular velocities give $\tfrac12\omega\hat Q$ or $\tfrac12\hat Q\omega$;
    ///    a zero one is a rest);
    /// 3. aligns signs so that $Q_\ell\cdot Q_{\ell+1} \ge 0$, negating $U$ with $Q$
    ///    ([maths §3](crate::maths#sign-alignment), [`RotationKeys::flipped`]);
    /// 4. estimates the velocities that are not given, wherever the rotation moves
    ///    ([maths §7](crate::maths#pose-only)); the spline uses them where they are
    ///    consistent with a cubic and chooses the others ([maths §4b](crate::maths#spherical-energy)).
    ///
    /// # Errors
    /// [`KeyError`] naming the first position at fault.
    pub fn new(keys: &[RotationKey]) -> Result<Self, KeyError> {
        Self::with_stencil(keys, VELOCITY_STENCIL)
    }

    /// [`RotationKeys::new`] with velocity estimates through `stencil` consecutive
    /// positions (at least 2; `VELOCITY_STENCIL` for [`RotationKeys::new`]). The facade
    /// takes [`TIMED_VELOCITY_STENCIL`] for keys with times, whose estimates it measured
    /// better that way, and keeps the five points without times, whose fits stay as they
    /// were.
    ///
    /// # Errors
    /// As [`RotationKeys::new`].
    pub fn with_stencil(keys: &[RotationKey], stencil: usize) -> Result<Self, KeyError> {
        let count = keys.len();
        if count < 2 {
            return Err(KeyError::PositionCount { count });
        }
        let mut rotations = Vec::with_capacity(count);
        let mut given = Vec::with_capacity(count);
        for (position, key) in keys.iter().enumerate() {
            if !key.rotation.is_finite() {
                return Err(KeyError::NonFiniteRotation { position });
            }
            let len = key.rotation.norm();
            if !(len > 0.0 && len.is_finite()) {
                return Err(KeyError::ZeroRotation { position });
            }
            let q = UnitQuaternion::new_unchecked(key.rotation / len);
            given.push(match key.velocity {
                Some(v) if !v.is_finite() => {
                    return Err(KeyError::NonFiniteVelocity {
                        position,
                        form: v.name(),
                    });
                }
                Some(v) => Some(v.quaternion(&q, len)),
                None => None,
            });
            rotations.push(q.into_inner());
        }
        let flipped = align_signs(&mut rotations);
        for &i in &flipped {
            if let Some(u) = &mut given[i] {
                *u = -*u;
            }
        }
        Ok(Self {
            rotations,
            given,
            stencil: stencil.max(2),
            estimates: Derived::new(),
            flipped,
            durations: None,
        })
    }

    /// The keys with the time each interval between consecutive positions takes (the
    /// differences of the key times). Given velocities are then per time unit, magnitude
    /// included, and the least speed factor the minimal-energy construction gives them is the
    /// one at which a time map through the key times keeps its slope there within twice the
    /// interval's secant ([maths §4b](crate::maths#speed-floor)).
    ///
    /// # Errors
    /// [`KeyError::DurationCount`] unless there is one duration per interval,
    /// [`KeyError::Duration`] for one that is not finite and positive.
    pub fn with_durations(mut self, durations: &[f64]) -> Result<Self, KeyError> {
        let positions = self.rotations.len();
        if durations.len() + 1 != positions {
            return Err(KeyError::DurationCount {
                count: durations.len(),
                positions,
            });
        }
        if let Some((interval, &duration)) = durations
            .iter()
            .enumerate()
            .find(|(_, d)| !(d.is_finite() && **d > 0.0))
        {
            return Err(KeyError::Duration { interval, duration });
        }
        self.durations = Some(durations.to_vec());
        Ok(self)
    }

    /// The time each interval takes, where the keys have times
    /// ([`RotationKeys::with_durations`]).
    pub fn durations(&self) -> Option<&[f64]> {
        self.durations.as_deref()
    }

    /// [`RotationKeys::new`] for rotations with velocity quaternions at the first
    /// `velocities.len()` positions (all of them, or none when `velocities` is empty).
    ///
    /// # Errors
    /// As [`RotationKeys::new`].
    pub fn from_quaternions(
        rotations: &[Quaternion<f64>],
        velocities: &[Quaternion<f64>],
    ) -> Result<Self, KeyError> {
        let keys: Vec<RotationKey> = rotations
            .iter()
            .enumerate()
            .map(|(i, q)| RotationKey {
                rotation: *q,
                velocity: velocities.get(i).map(|u| Velocity::Quaternion(*u)),
            })
            .collect();
        Self::new(&keys)
    }

    /// The number of positions (at least 2).
    pub fn position_count(&self) -> usize {
        self.rotations.len()
    }

    /// The number of segments N of the triple layout, $\lfloor n/2 \rfloor$ for $n$
    /// positions (whole only for an odd count, [`SphericalSpline::fit`](crate::SphericalSpline::fit)).
    pub fn segment_count(&self) -> usize {
        self.rotations.len() / 2
    }

    /// Unit rotations, sign aligned.
    pub fn rotations(&self) -> &[Quaternion<f64>] {
        &self.rotations
    }

    /// The given velocity quaternion of a position (negated with its rotation; zero for a
    /// given rest), or `None`.
    pub fn given(&self, position: usize) -> Option<Quaternion<f64>> {
        self.given.get(position).copied().flatten()
    }

    /// The estimate of a velocity that is not given, where the rotation moves (the first
    /// call forms every position's).
    pub fn estimate(&self, position: usize) -> Option<Quaternion<f64>> {
        self.estimates
            .get_or_init(|| estimate_velocities(&self.rotations, &self.given, self.stencil))
            .get(position)
            .copied()
            .flatten()
    }

    /// Whether no velocity is given at any position (pose-only rotations).
    pub fn pose_only(&self) -> bool {
        self.given.iter().all(Option::is_none)
    }

    /// The positions whose quaternion (and velocity) was negated by sign alignment.
    pub fn flipped(&self) -> &[usize] {
        &self.flipped
    }

    /// Whether the body rests next to `position`: a neighbouring rotation is within
    /// `REST_ANGLE` of its own.
    pub fn rests_next_to(&self, position: usize) -> bool {
        let q = &self.rotations[position];
        let near = |j: usize| rotation_angle(q, &self.rotations[j]) <= REST_ANGLE;
        (position > 0 && near(position - 1))
            || (position + 1 < self.rotations.len() && near(position + 1))
    }
}

/// Velocity quaternions of the positions without given velocity data: polynomial slopes in
/// ℝ⁴ with the rotation angle as spacing, projected orthogonally to each $Q_\ell$
/// ([maths §7](crate::maths#pose-only)), within each stretch where consecutive rotations
/// are more than `REST_ANGLE` apart (a stencil across a rest would divide by its
/// nearly vanishing gap). Positions in a stretch of one get none. `rotations` are unit and
/// sign aligned.
fn estimate_velocities(
    rotations: &[Quaternion<f64>],
    given: &[Option<Quaternion<f64>>],
    stencil: usize,
) -> Vec<Option<Quaternion<f64>>> {
    let n = rotations.len();
    let mut out = vec![None; n];
    if given.iter().all(Option::is_some) {
        return out;
    }
    let spacing: Vec<f64> = rotations
        .windows(2)
        .map(|w| rotation_angle(&w[0], &w[1]))
        .collect();
    let moving: Vec<bool> = spacing.iter().map(|h| *h > REST_ANGLE).collect();
    let slopes = stretch_slopes(rotations, &spacing, &moving, stencil);
    for (p, u) in slopes.into_iter().enumerate() {
        let Some(u) = u else { continue };
        let q = &rotations[p];
        let u = u - q * q.dot(&u);
        if given[p].is_none() && u.is_finite() {
            out[p] = Some(u);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rational_motion_testkit::spec;

    /// The worst angle between the estimated and the exact velocity directions of the
    /// worked example's rotations on $[0, 2]$ at `n + 1` equally spaced parameters.
    fn worst_error(n: usize) -> f64 {
        let s: Vec<f64> = (0..=n).map(|i| 2.0 * i as f64 / n as f64).collect();
        let d = spec::sample(&s);
        let keys = RotationKeys::from_quaternions(&d.rotations, &[]).unwrap();
        (0..=n)
            .map(|i| {
                let (u, exact) = (keys.estimate(i).unwrap(), d.velocities[i]);
                let (a, b) = (u.coords, exact.coords);
                a.angle(&b)
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn velocity_estimates_converge_at_fourth_order() {
        let (a, b, c) = (worst_error(16), worst_error(32), worst_error(64));
        // five-point stencils: 16 per halving asymptotically (second order would give 4);
        // measured 9.7 and 18.6, still approaching it at these spacings
        assert!(a / b > 8.0 && b / c > 12.0, "{a:e} {b:e} {c:e}");
        assert!(c < 1e-4, "{c:e}");
    }

    #[test]
    fn rests_split_the_estimates_and_given_data_are_kept() {
        let d = spec::sample(&[0.0, 0.3, 0.6, 0.6, 0.9, 1.2, 1.5]);
        let mut keys: Vec<RotationKey> = d
            .rotations
            .iter()
            .map(|q| RotationKey {
                rotation: *q,
                velocity: None,
            })
            .collect();
        keys[5].velocity = Some(Velocity::Quaternion(d.velocities[5] * 3.0));
        keys[6].velocity = Some(Velocity::Fixed(Vector3::zeros()));
        let k = RotationKeys::new(&keys).unwrap();
        // positions 2 and 3 coincide: each is next to a rest, the others are not
        let rests: Vec<bool> = (0..7).map(|p| k.rests_next_to(p)).collect();
        assert_eq!(rests, [false, false, true, true, false, false, false]);
        // estimates within 0..=2 and 3..=6, none where the velocity is given
        assert!((0..5).all(|p| k.estimate(p).is_some()));
        assert!(k.estimate(5).is_none() && k.estimate(6).is_none());
        // a given velocity is kept (its length too), a zero angular velocity is a rest
        assert!((k.given(5).unwrap() - d.velocities[5] * 3.0).norm() < 1e-15);
        assert_eq!(k.given(6).unwrap().norm_squared(), 0.0);
        assert!(!k.pose_only());
        // the stencil at 2 uses 0, 1, 2 only (three points, one-sided, spacing 0.3):
        // second-order, measured 0.18 rad
        let angle = k.estimate(2).unwrap().coords.angle(&d.velocities[2].coords);
        assert!(angle < 0.25, "{angle}");
    }

    #[test]
    fn a_lone_position_between_rests_has_no_estimate() {
        let q = Quaternion::new(1.0, 0.0, 0.0, 0.0);
        let r = *UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.5).quaternion();
        let k = RotationKeys::from_quaternions(&[q, q, r], &[]).unwrap();
        assert!(k.estimate(0).is_none() && k.estimate(1).is_some());
        assert!(k.rests_next_to(0) && k.rests_next_to(1) && !k.rests_next_to(2));
    }
}

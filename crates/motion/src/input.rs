//! Input positions and the validated data of a fit.

use crate::Error;
use nalgebra::{Isometry3, Quaternion, UnitQuaternion, Vector3};
use rational_motion_poly::{Derived, Shown};
use rational_motion_quat::angular_velocity_fixed;
use rational_motion_spherical::{
    RotationKey, RotationKeys, TIMED_VELOCITY_STENCIL, Velocity, unit_angular_speeds_in_time,
};
use rational_motion_translation::{CenterKeys, velocities_in_time};

/// One position of the body: a centre, a rotation, and optionally the derivative data (a
/// rotational velocity and a centre tangent). Lengths of the derivative data do not matter
/// (they are absorbed by the construction's $\varphi$ and normalised); only their
/// directions do.
///
/// Every combination of values is a position to be checked, so the fields are public;
/// [`HermiteData::new`] checks them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Position {
    /// The centre $C$ (the position of the body's origin).
    pub center: Vector3<f64>,
    /// The rotation as a quaternion, scalar first (normalised by [`HermiteData::new`]).
    pub rotation: Quaternion<f64>,
    /// The rotational derivative, if known.
    pub velocity: Option<Velocity>,
    /// The direction of motion of the centre, if known (any positive length).
    pub tangent: Option<Vector3<f64>>,
    /// The time of the position, if known (on all positions or on none; strictly
    /// increasing). With times, a given angular velocity or velocity quaternion is read
    /// per time unit, magnitude included, and the motion gets a time map
    /// ([maths §11](crate::maths#time-map)).
    pub time: Option<f64>,
    /// The centre's velocity per time unit, direction and speed (with times only; it
    /// replaces `tangent`): the fit then moves the centre at this velocity at this time
    /// ([maths §11](crate::maths#speeds)).
    pub linear_velocity: Option<Vector3<f64>>,
}

impl Position {
    /// A position from a centre and a unit quaternion, without derivative data.
    pub fn new(center: impl Into<Vector3<f64>>, rotation: UnitQuaternion<f64>) -> Self {
        Self::from_quaternion(center, rotation.into_inner())
    }

    /// A position from a centre and any nonzero quaternion (normalised later).
    pub fn from_quaternion(center: impl Into<Vector3<f64>>, rotation: Quaternion<f64>) -> Self {
        Self {
            center: center.into(),
            rotation,
            velocity: None,
            tangent: None,
            time: None,
            linear_velocity: None,
        }
    }

    /// With a linear velocity of the centre per time unit (needs a time).
    #[must_use]
    pub fn with_linear_velocity(mut self, v: Vector3<f64>) -> Self {
        self.linear_velocity = Some(v);
        self
    }

    /// At this time.
    #[must_use]
    pub fn at_time(mut self, time: f64) -> Self {
        self.time = Some(time);
        self
    }

    /// With a velocity quaternion.
    #[must_use]
    pub fn with_velocity_quaternion(mut self, u: Quaternion<f64>) -> Self {
        self.velocity = Some(Velocity::Quaternion(u));
        self
    }

    /// With an angular velocity in the fixed frame.
    #[must_use]
    pub fn with_angular_velocity(mut self, omega: Vector3<f64>) -> Self {
        self.velocity = Some(Velocity::Fixed(omega));
        self
    }

    /// With an angular velocity in the body frame.
    #[must_use]
    pub fn with_angular_velocity_body(mut self, omega: Vector3<f64>) -> Self {
        self.velocity = Some(Velocity::Body(omega));
        self
    }

    /// With a centre tangent.
    #[must_use]
    pub fn with_tangent(mut self, tangent: Vector3<f64>) -> Self {
        self.tangent = Some(tangent);
        self
    }
}

impl From<Isometry3<f64>> for Position {
    /// The pose of an isometry (rotation, then translation by the centre), without
    /// derivative data.
    fn from(pose: Isometry3<f64>) -> Self {
        Self::new(pose.translation.vector, pose.rotation)
    }
}

/// Validated data, ready to fit: the rotation keys (unit, sign aligned, with velocity
/// quaternions) and the centre keys (finite, with unit tangents), one of each per
/// position.
///
/// [`HermiteData::new`] is the one place input is checked; the solvers take these types
/// and check nothing again.
///
/// The estimates in time (the centre's velocities, the rotation's speeds, and the centre
/// keys whose tangents are those velocities' directions) are formed the first time they are
/// asked for: the key layout never asks (its splines have slopes of their own), and they
/// were over a quarter of the instructions of validating and fitting timed pose-only keys
/// that way. They follow from the rest, so two data are equal when the rest is.
#[derive(Debug, Clone, PartialEq)]
pub struct HermiteData {
    rotations: RotationKeys,
    /// The centres with the tangents given (validated; the key layout's centre keys, and
    /// without times the triple layout's too).
    key_centres: CenterKeys,
    /// With times, the triple layout's centre keys: where no tangent is given, the
    /// direction of the velocity in time (given, or estimated).
    timed_centres: Derived<CenterKeys>,
    /// Key times and the given angular speeds per time unit, when the positions have times.
    times: Option<KeyTimes>,
    /// With times, the centre's velocity per time unit ([`HermiteData::linear_velocities`]).
    linear_velocities: Derived<Vec<Option<Vector3<f64>>>>,
    /// With times, the rotation's estimated speeds ([`HermiteData::estimated_angular_speeds`]).
    estimated_angular_speeds: Derived<Vec<Option<f64>>>,
    /// The centre data as given, per position: the linear velocity (with times) and the
    /// tangent.
    given_linear_velocities: Vec<Option<Vector3<f64>>>,
    given_tangents: Vec<Option<Vector3<f64>>>,
}

/// The key times of timed data, and the angular speed $\lvert\omega\rvert$ per time unit
/// where a velocity was given.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct KeyTimes {
    /// $\tau_\ell$, strictly increasing.
    pub times: Vec<f64>,
    /// $\lvert\omega_\ell\rvert$ per time unit where the position gave a velocity.
    pub angular_speeds: Vec<Option<f64>>,
}

impl HermiteData {
    /// Validates and prepares positions: the rotational data by
    /// [`RotationKeys::new`] (at least two positions, finiteness, normalisation, sign
    /// alignment; velocity estimates for pose-only rotations when first asked for), the
    /// centres and tangents by [`CenterKeys::new`] (finiteness, normalisation; tangent
    /// estimates where none is given, when first asked for), and the times (on every
    /// position or on none, finite, strictly increasing).
    ///
    /// # Errors
    /// [`Error::Rotations`] and [`Error::Centres`], naming the first position at fault.
    pub fn new(positions: &[Position]) -> Result<Self, Error> {
        let keys: Vec<RotationKey> = positions
            .iter()
            .map(|p| RotationKey {
                rotation: p.rotation,
                velocity: p.velocity,
            })
            .collect();
        let times = key_times(positions)?;
        // with times, seven-point velocity estimates (maths §11, which estimate); without,
        // the five points of every earlier fit
        // (and the durations, which set the least speed the rotation may take at a given
        // velocity: maths §4b, speed floors)
        let rotations = if let Some(t) = &times {
            let durations: Vec<f64> = t.times.windows(2).map(|w| w[1] - w[0]).collect();
            RotationKeys::with_stencil(&keys, TIMED_VELOCITY_STENCIL)?.with_durations(&durations)?
        } else {
            RotationKeys::new(&keys)?
        };
        let centres: Vec<Vector3<f64>> = positions.iter().map(|p| p.center).collect();
        let given_tangents: Vec<Option<Vector3<f64>>> =
            positions.iter().map(|p| p.tangent).collect();
        let key_centres = CenterKeys::new(&centres, &given_tangents)?;
        Ok(Self {
            rotations,
            key_centres,
            timed_centres: Derived::new(),
            times,
            linear_velocities: Derived::new(),
            estimated_angular_speeds: Derived::new(),
            given_linear_velocities: positions.iter().map(|p| p.linear_velocity).collect(),
            given_tangents,
        })
    }

    /// With times, the centre's velocity per time unit at each position: given
    /// (`linear_velocity`), or estimated in time from the seven nearest centres
    /// ([maths §11](crate::maths#speeds-in-time)) where neither a tangent nor a linear
    /// velocity was given; `None` where only a tangent (a direction) was given. Without
    /// times, `None`. Formed on the first call.
    pub fn linear_velocities(&self) -> Option<&[Option<Vector3<f64>>]> {
        // the key times' intervals, which the rotation keys hold with times (and only then)
        let spacing = self.rotations.durations()?;
        Some(self.linear_velocities.get_or_init(|| {
            // the slope of the polynomial through the seven nearest centres, on the times
            // (exact for sextics; maths "which estimate": seven points measured ahead of
            // five and of the spline's slopes)
            let estimated = velocities_in_time(self.key_centres.centers(), spacing);
            self.given_linear_velocities
                .iter()
                .zip(&self.given_tangents)
                .zip(estimated)
                .map(|((v, d), e)| match (v, d) {
                    (Some(v), _) => Some(*v),
                    (None, Some(_)) => None,
                    (None, None) => Some(e),
                })
                .collect()
        }))
    }

    /// With times, $\lvert\omega_\ell\rvert$ per time unit estimated in time from the
    /// rotations (the slope of the polynomial through the five nearest unit quaternions on
    /// their times) where no velocity was given: the time map's slope there when it fits
    /// (maths §11). Without times, `None`. Formed on the first call.
    pub fn estimated_angular_speeds(&self) -> Option<&[Option<f64>]> {
        let spacing = self.rotations.durations()?;
        Some(self.estimated_angular_speeds.get_or_init(|| {
            // the keys' rotations are the positions' normalised and sign aligned, as the
            // estimate takes them
            unit_angular_speeds_in_time(self.rotations.rotations(), spacing)
                .into_iter()
                .enumerate()
                .map(|(l, w)| (self.rotations.given(l).is_none() && w.is_finite()).then_some(w))
                .collect()
        }))
    }

    /// The linear velocities given with the positions (per time unit; only with times).
    pub fn given_linear_velocities(&self) -> &[Option<Vector3<f64>>] {
        &self.given_linear_velocities
    }

    /// The tangents given with the positions (directions of the centre's motion; zero for a
    /// rest).
    pub fn given_tangents(&self) -> &[Option<Vector3<f64>>] {
        &self.given_tangents
    }

    /// Whether every position has a given rotational velocity (the source's case, which the
    /// default layout fits by the triple layout's closed form, at an even count with an
    /// auxiliary middle pose, [maths (K7)](crate::maths#eq-k7)).
    pub fn all_velocities_given(&self) -> bool {
        (0..self.position_count()).all(|p| self.rotations.given(p).is_some())
    }

    /// The key times, when the positions have them.
    pub fn times(&self) -> Option<&KeyTimes> {
        self.times.as_ref()
    }

    /// Number of positions (at least 2).
    pub fn position_count(&self) -> usize {
        self.rotations.position_count()
    }

    /// The rotation keys.
    pub fn rotations(&self) -> &RotationKeys {
        &self.rotations
    }

    /// The centre keys of the triple layout: with times, a position without a tangent takes
    /// the direction of its velocity in time ([`HermiteData::linear_velocities`]; the speed
    /// then sets β, maths §11), formed on the first call; without times, the given tangents
    /// ([`HermiteData::key_centers`]).
    pub fn centers(&self) -> &CenterKeys {
        let Some(velocities) = self.linear_velocities() else {
            return &self.key_centres;
        };
        self.timed_centres.get_or_init(|| {
            let tangents: Vec<Option<Vector3<f64>>> = self
                .given_tangents
                .iter()
                .zip(velocities)
                .map(|(d, v)| {
                    // an estimate that overflowed (coordinates near f64's limits over tiny
                    // intervals) gives no direction: the stencil estimates the tangent
                    d.or_else(|| {
                        v.filter(|v| v.iter().all(|x| x.is_finite()))
                            .map(|v| if v.norm() > 0.0 { v } else { Vector3::zeros() })
                    })
                })
                .collect();
            CenterKeys::new(self.key_centres.centers(), &tangents)
                .unwrap_or_else(|_| self.key_centres.clone())
        })
    }

    /// The centres with the tangents given alone (the key layout's centre keys), validated.
    pub fn key_centers(&self) -> &CenterKeys {
        &self.key_centres
    }
}

/// Checks the positions' times: on all or none, finite, strictly increasing; and the given
/// angular speeds.
fn key_times(positions: &[Position]) -> Result<Option<KeyTimes>, Error> {
    let timed = positions.iter().filter(|p| p.time.is_some()).count();
    for (position, p) in positions.iter().enumerate() {
        if let Some(v) = p.linear_velocity {
            let reason = if p.tangent.is_some() {
                Some("it has both a tangent and a linear velocity; give one (the linear velocity includes the direction)".to_string())
            } else if timed == 0 {
                Some("a linear velocity is per time unit: give every position a \"time\", or give a tangent instead".to_string())
            } else if !v.iter().all(|x| x.is_finite()) {
                Some(format!("its linear velocity {v:?} is not finite"))
            } else {
                None
            };
            if let Some(reason) = reason {
                return Err(Error::Time { position, reason });
            }
        }
    }
    if timed == 0 {
        return Ok(None);
    }
    if let Some(position) = positions.iter().position(|p| p.time.is_none()) {
        return Err(Error::Time {
            position,
            reason: format!(
                "it has no time while {timed} other positions have one; give a time on every position or on none"
            ),
        });
    }
    let times: Vec<f64> = positions
        .iter()
        .map(|p| p.time.unwrap_or(f64::NAN))
        .collect();
    for (position, t) in times.iter().enumerate() {
        if !t.is_finite() {
            return Err(Error::Time {
                position,
                reason: format!("its time {} is not a finite number", Shown(*t)),
            });
        }
        if position > 0 && !(*t > times[position - 1]) {
            return Err(Error::Time {
                position,
                reason: format!(
                    "its time {} is not after the time {} of position {}; times must strictly increase (a log that repeats a timestamp: drop one of the two poses)",
                    Shown(*t),
                    Shown(times[position - 1]),
                    position - 1
                ),
            });
        }
    }
    let angular_speeds = positions
        .iter()
        .map(|p| {
            p.velocity.map(|v| match v {
                // the derivative of the unit quaternion: ω = 2 U Q̄ (its part along Q,
                // which the construction ignores, is the scalar part and drops out)
                Velocity::Quaternion(u) => angular_velocity_fixed(&p.rotation, &u).norm(),
                Velocity::Fixed(w) | Velocity::Body(w) => w.norm(),
            })
        })
        .collect();
    Ok(Some(KeyTimes {
        times,
        angular_speeds,
    }))
}

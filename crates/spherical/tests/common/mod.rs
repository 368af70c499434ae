//! What the tests share: rotation keys from sampled quaternions, and a fit that reports
//! either kind of failure.
#![allow(dead_code)]

use nalgebra::Quaternion;
use rational_motion_spherical::{KeyError, Mode, RotationKeys, SphericalError, SphericalSpline};

/// Why a fit failed: the keys, or a segment.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Failure {
    Keys(KeyError),
    Segment(SphericalError),
}

/// Rotation keys of rotations with velocity quaternions (`velocities` empty: pose only).
pub(crate) fn keys(
    rotations: &[Quaternion<f64>],
    velocities: &[Quaternion<f64>],
) -> Result<RotationKeys, KeyError> {
    RotationKeys::from_quaternions(rotations, velocities)
}

/// Validates and fits.
pub(crate) fn fit(
    rotations: &[Quaternion<f64>],
    velocities: &[Quaternion<f64>],
    mode: Mode,
) -> Result<SphericalSpline, Failure> {
    let k = keys(rotations, velocities).map_err(Failure::Keys)?;
    SphericalSpline::fit(&k, mode).map_err(Failure::Segment)
}

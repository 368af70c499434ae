//! Input positions and the validated data of a fit.

use crate::Error;
use nalgebra::{Isometry3, Quaternion, UnitQuaternion, Vector3};
use rational_motion_spherical::{RotationKey, RotationKeys, Velocity};
use rational_motion_translation::CentreKeys;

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
        }
    }

    /// With a velocity quaternion.
    pub fn with_velocity_quaternion(mut self, u: Quaternion<f64>) -> Self {
        self.velocity = Some(Velocity::Quaternion(u));
        self
    }

    /// With an angular velocity in the fixed frame.
    pub fn with_angular_velocity(mut self, omega: Vector3<f64>) -> Self {
        self.velocity = Some(Velocity::Fixed(omega));
        self
    }

    /// With an angular velocity in the body frame.
    pub fn with_angular_velocity_body(mut self, omega: Vector3<f64>) -> Self {
        self.velocity = Some(Velocity::Body(omega));
        self
    }

    /// With a centre tangent.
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
#[derive(Debug, Clone, PartialEq)]
pub struct HermiteData {
    rotations: RotationKeys,
    centres: CentreKeys,
}

impl HermiteData {
    /// Validates and prepares positions: the rotational data by
    /// [`RotationKeys::new`] (count 2N + 1, finiteness, normalisation, sign alignment,
    /// velocity estimates for pose-only rotations), the centres and tangents by
    /// [`CentreKeys::new`] (finiteness, normalisation, tangent estimates when none is
    /// given).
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
        let rotations = RotationKeys::new(&keys)?;
        let centres: Vec<Vector3<f64>> = positions.iter().map(|p| p.center).collect();
        let tangents: Vec<Option<Vector3<f64>>> = positions.iter().map(|p| p.tangent).collect();
        let centres = CentreKeys::new(&centres, &tangents)?;
        Ok(Self { rotations, centres })
    }

    /// Number of positions, 2N + 1 (at least 3).
    pub fn position_count(&self) -> usize {
        self.rotations.position_count()
    }

    /// The rotation keys.
    pub fn rotations(&self) -> &RotationKeys {
        &self.rotations
    }

    /// The centre keys.
    pub fn centres(&self) -> &CentreKeys {
        &self.centres
    }
}

//! Input data: positions with optional derivative data, validated and prepared.

use crate::estimate::{estimate_tangents, estimate_velocities};
use crate::{Error, Field};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rational_motion_quat::{align_signs, velocity_from_body, velocity_from_fixed};

/// Rotational derivative data of a position.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Velocity {
    /// A velocity quaternion $U = Q'$ (any part along $Q$ is ignored).
    Quaternion(Quaternion<f64>),
    /// An angular velocity in the fixed frame: $U = \tfrac12\omega Q$.
    Fixed(Vector3<f64>),
    /// An angular velocity in the body frame: $U = \tfrac12 Q\omega$.
    Body(Vector3<f64>),
}

/// One position of the body: a centre, a rotation, and optionally the derivative data
/// (a rotational velocity and a centre tangent). Lengths of the derivative data do not
/// matter (they are absorbed by the construction's $\varphi$ and normalised); only their
/// directions do.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
    pub fn new(center: Vector3<f64>, rotation: UnitQuaternion<f64>) -> Self {
        Self::from_quaternion(center, rotation.into_inner())
    }

    /// A position from a centre and any nonzero quaternion (normalised later).
    pub fn from_quaternion(center: Vector3<f64>, rotation: Quaternion<f64>) -> Self {
        Self {
            center,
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

/// Validated Hermite data, ready to fit: unit rotations with consecutive dot products
/// $\ge 0$, velocity quaternions, centres and unit tangents, one of each per position.
#[derive(Debug, Clone, PartialEq)]
pub struct HermiteData {
    rotations: Vec<Quaternion<f64>>,
    velocities: Vec<Quaternion<f64>>,
    centers: Vec<Vector3<f64>>,
    tangents: Vec<Vector3<f64>>,
    flipped: Vec<usize>,
    estimated_velocities: bool,
    estimated_tangents: bool,
}

fn finite3(v: &Vector3<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn finite4(q: &Quaternion<f64>) -> bool {
    q.coords.iter().all(|x| x.is_finite())
}

/// Either every position has the optional datum or none has.
fn all_or_none<T>(items: &[Option<T>], field: Field) -> Result<bool, Error> {
    let first_some = items.iter().position(|x| x.is_some());
    let first_none = items.iter().position(|x| x.is_none());
    match (first_some, first_none) {
        (Some(example), Some(position)) => Err(Error::PartialDerivatives {
            position,
            field,
            example,
        }),
        (Some(_), None) => Ok(true),
        _ => Ok(false),
    }
}

impl HermiteData {
    /// Validates and prepares positions:
    ///
    /// 1. checks the count (2N + 1, N ≥ 1) and that every number is finite;
    /// 2. normalises each rotation $Q$ (a zero quaternion is an error) and converts the
    ///    rotational derivative to a velocity quaternion $U$ of the unit curve (a given $U$ is
    ///    divided by $|Q|$; angular velocities give $\tfrac12\omega\hat Q$ or $\tfrac12\hat Q\omega$);
    /// 3. normalises the tangents (a zero tangent is an error);
    /// 4. aligns signs so that $Q_\ell\cdot Q_{\ell+1} \ge 0$, flipping $U$ with $Q$
    ///    ([`HermiteData::flipped`]);
    /// 5. estimates the velocities and/or tangents when they are given nowhere (see
    ///    [`estimate`](crate::estimate)); derivative data on some positions only is an error.
    ///
    /// # Errors
    /// [`Error::PositionCount`], [`Error::NonFinite`], [`Error::ZeroQuaternion`],
    /// [`Error::ZeroTangent`], [`Error::PartialDerivatives`], [`Error::CannotEstimate`].
    pub fn new(positions: &[Position]) -> Result<Self, Error> {
        let count = positions.len();
        if count < 3 || count % 2 == 0 {
            return Err(Error::PositionCount { count });
        }
        let has_velocity = all_or_none(
            &positions.iter().map(|p| p.velocity).collect::<Vec<_>>(),
            Field::Velocity,
        )?;
        let has_tangent = all_or_none(
            &positions.iter().map(|p| p.tangent).collect::<Vec<_>>(),
            Field::Tangent,
        )?;
        let mut rotations = Vec::with_capacity(count);
        let mut velocities = Vec::with_capacity(if has_velocity { count } else { 0 });
        let mut centers = Vec::with_capacity(count);
        let mut tangents = Vec::with_capacity(count);
        for (position, p) in positions.iter().enumerate() {
            let non_finite = |field| Error::NonFinite { position, field };
            if !finite3(&p.center) {
                return Err(non_finite(Field::Center));
            }
            if !finite4(&p.rotation) {
                return Err(non_finite(Field::Rotation));
            }
            let n = p.rotation.norm();
            if !(n > 0.0 && n.is_finite()) {
                return Err(Error::ZeroQuaternion { position });
            }
            let q = p.rotation / n;
            let unit = UnitQuaternion::new_unchecked(q);
            match p.velocity {
                Some(Velocity::Quaternion(u)) if finite4(&u) => velocities.push(u / n),
                Some(Velocity::Fixed(w)) if finite3(&w) => {
                    velocities.push(velocity_from_fixed(&unit, &w))
                }
                Some(Velocity::Body(w)) if finite3(&w) => {
                    velocities.push(velocity_from_body(&unit, &w))
                }
                Some(Velocity::Quaternion(_)) => return Err(non_finite(Field::VelocityQuaternion)),
                Some(Velocity::Fixed(_)) => return Err(non_finite(Field::AngularVelocity)),
                Some(Velocity::Body(_)) => return Err(non_finite(Field::AngularVelocityBody)),
                None => {}
            }
            if let Some(d) = p.tangent {
                if !finite3(&d) {
                    return Err(non_finite(Field::Tangent));
                }
                let len = d.norm();
                if !(len > 0.0 && len.is_finite()) {
                    return Err(Error::ZeroTangent { position });
                }
                tangents.push(d / len);
            }
            rotations.push(q);
            centers.push(p.center);
        }
        let flipped = align_signs(&mut rotations, &mut velocities)
            .map_err(|_| Error::PositionCount { count })?;
        if !has_velocity {
            velocities = estimate_velocities(&rotations)?;
        }
        if !has_tangent {
            tangents = estimate_tangents(&centers)?;
        }
        Ok(Self {
            rotations,
            velocities,
            centers,
            tangents,
            flipped,
            estimated_velocities: !has_velocity,
            estimated_tangents: !has_tangent,
        })
    }

    /// Number of positions, 2N + 1.
    pub fn len(&self) -> usize {
        self.rotations.len()
    }

    /// Always false: validated data have at least three positions.
    pub fn is_empty(&self) -> bool {
        self.rotations.is_empty()
    }

    /// Unit rotations, sign aligned.
    pub fn rotations(&self) -> &[Quaternion<f64>] {
        &self.rotations
    }

    /// Velocity quaternions (given or estimated), flipped with their rotations.
    pub fn velocities(&self) -> &[Quaternion<f64>] {
        &self.velocities
    }

    /// Centres.
    pub fn centers(&self) -> &[Vector3<f64>] {
        &self.centers
    }

    /// Unit tangents (given or estimated).
    pub fn tangents(&self) -> &[Vector3<f64>] {
        &self.tangents
    }

    /// Positions whose quaternion (and velocity) was negated by sign alignment.
    pub fn flipped(&self) -> &[usize] {
        &self.flipped
    }

    /// Whether the velocities were estimated from the rotations.
    pub fn estimated_velocities(&self) -> bool {
        self.estimated_velocities
    }

    /// Whether the tangents were estimated from the centres.
    pub fn estimated_tangents(&self) -> bool {
        self.estimated_tangents
    }
}

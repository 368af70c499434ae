//! Rotation keys: the spherical solver's validated input.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rational_motion_poly::{Coefficient, lagrange_slopes};
use rational_motion_quat::{align_signs, rotation_angle, velocity_from_body, velocity_from_fixed};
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
    /// The name of the form, as the input format spells it: `velocity_quaternion`,
    /// `angular_velocity` or `angular_velocity_body`.
    pub fn name(&self) -> &'static str {
        match self {
            Velocity::Quaternion(_) => "velocity_quaternion",
            Velocity::Fixed(_) => "angular_velocity",
            Velocity::Body(_) => "angular_velocity_body",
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
    /// Not 2N + 1 positions with N ≥ 1.
    #[error(
        "{count} positions given: a motion needs an odd number of positions, at least 3 (2N + 1 for N segments)"
    )]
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
    /// Velocity data on some positions but not on others.
    #[error(
        "position {position}: velocity data is missing here but given at position {example}; give it at every position or at none"
    )]
    PartialVelocities {
        /// The first position lacking it.
        position: usize,
        /// A position that has it.
        example: usize,
    },
    /// Pose-only rotations need five positions for a velocity estimate accurate enough for
    /// the closed form ([maths §7](crate::maths#pose-only)).
    #[error(
        "{count} positions given without velocity data: estimating velocities needs at least {needed}; give velocity quaternions or angular velocities"
    )]
    TooFewToEstimate {
        /// Positions given.
        count: usize,
        /// Positions needed.
        needed: usize,
    },
    /// Two consecutive rotations coincide, so the velocity between them cannot be
    /// estimated.
    #[error(
        "position {position}: cannot estimate the velocity data because positions {position} and {next} coincide"
    )]
    CannotEstimate {
        /// The position.
        position: usize,
        /// The position it coincides with.
        next: usize,
    },
}

/// The points of a velocity estimate: five (error $O(h^4)$; [maths §7](crate::maths#pose-only)).
const VELOCITY_STENCIL: usize = 5;

/// Rotations closer than this (radians) count as the same: unit quaternions of one
/// rotation normalised from different lengths differ by a few ulps, about $10^{-16}$ rad,
/// and a velocity estimate across such a gap would divide by rounding noise.
pub const SAME_ROTATION: f64 = 64.0 * f64::EPSILON;

/// Validated rotation data of $2N + 1$ positions: unit quaternions with consecutive dot
/// products $\ge 0$ and one velocity quaternion each (given, or estimated from the
/// rotations when none is given).
///
/// Built only by [`RotationKeys::new`], which checks everything the solver relies on, so
/// the fields are private.
#[derive(Debug, Clone, PartialEq)]
pub struct RotationKeys {
    rotations: Vec<Quaternion<f64>>,
    velocities: Vec<Quaternion<f64>>,
    flipped: Vec<usize>,
    estimated: bool,
}

impl RotationKeys {
    /// Validates and prepares rotation keys:
    ///
    /// 1. checks the count (2N + 1, N ≥ 1) and that every number is finite;
    /// 2. normalises each rotation $Q$ (a zero quaternion is an error) and converts its
    ///    derivative to a velocity quaternion $U$ of the unit curve (a given $U$ is divided
    ///    by $|Q|$; angular velocities give $\tfrac12\omega\hat Q$ or $\tfrac12\hat Q\omega$);
    /// 3. aligns signs so that $Q_\ell\cdot Q_{\ell+1} \ge 0$, negating $U$ with $Q$
    ///    ([maths §3](crate::maths#sign-alignment), [`RotationKeys::flipped`]);
    /// 4. estimates the velocities when none is given ([maths §7](crate::maths#pose-only)).
    ///
    /// # Errors
    /// [`KeyError`] naming the first position at fault.
    pub fn new(keys: &[RotationKey]) -> Result<Self, KeyError> {
        let count = keys.len();
        if count < 3 || count % 2 == 0 {
            return Err(KeyError::PositionCount { count });
        }
        let given = keys.iter().filter(|k| k.velocity.is_some()).count();
        if given != 0 && given != count {
            let position = keys.iter().position(|k| k.velocity.is_none()).unwrap_or(0);
            let example = keys.iter().position(|k| k.velocity.is_some()).unwrap_or(0);
            return Err(KeyError::PartialVelocities { position, example });
        }
        let mut rotations = Vec::with_capacity(count);
        let mut velocities = Vec::with_capacity(given);
        for (position, key) in keys.iter().enumerate() {
            if !key.rotation.is_finite() {
                return Err(KeyError::NonFiniteRotation { position });
            }
            let len = key.rotation.norm();
            if !(len > 0.0 && len.is_finite()) {
                return Err(KeyError::ZeroRotation { position });
            }
            let q = UnitQuaternion::new_unchecked(key.rotation / len);
            if let Some(v) = key.velocity {
                if !v.is_finite() {
                    return Err(KeyError::NonFiniteVelocity {
                        position,
                        form: v.name(),
                    });
                }
                velocities.push(v.quaternion(&q, len));
            }
            rotations.push(q.into_inner());
        }
        let flipped = align_signs(&mut rotations);
        for &i in &flipped {
            if let Some(u) = velocities.get_mut(i) {
                *u = -*u;
            }
        }
        let estimated = given == 0;
        if estimated {
            velocities = estimate_velocities(&rotations)?;
        }
        Ok(Self {
            rotations,
            velocities,
            flipped,
            estimated,
        })
    }

    /// [`RotationKeys::new`] for rotations with velocity quaternions at every position
    /// (`velocities` as long as `rotations`), or with none (`velocities` empty).
    ///
    /// # Errors
    /// As [`RotationKeys::new`]; a `velocities` list of another length gives velocities to
    /// its first positions only, and so [`KeyError::PartialVelocities`].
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

    /// The number of positions, 2N + 1 (at least 3).
    pub fn position_count(&self) -> usize {
        self.rotations.len()
    }

    /// The number of segments N.
    pub fn segment_count(&self) -> usize {
        self.rotations.len() / 2
    }

    /// Unit rotations, sign aligned.
    pub fn rotations(&self) -> &[Quaternion<f64>] {
        &self.rotations
    }

    /// Velocity quaternions (given or estimated), negated with their rotations.
    pub fn velocities(&self) -> &[Quaternion<f64>] {
        &self.velocities
    }

    /// The positions whose quaternion (and velocity) was negated by sign alignment.
    pub fn flipped(&self) -> &[usize] {
        &self.flipped
    }

    /// Whether the velocities were estimated from the rotations.
    pub fn estimated(&self) -> bool {
        self.estimated
    }

    /// Segment `k`'s three rotations and velocities.
    pub(crate) fn segment(&self, k: usize) -> ([Quaternion<f64>; 3], [Quaternion<f64>; 3]) {
        let p = 2 * k;
        let three = |v: &[Quaternion<f64>]| [v[p], v[p + 1], v[p + 2]];
        (three(&self.rotations), three(&self.velocities))
    }
}

/// Velocity quaternions of pose-only rotations: five-point estimates in ℝ⁴ with the
/// rotation angle as spacing, projected orthogonally to each $Q_\ell$
/// ([maths §7](crate::maths#pose-only)). `rotations` are unit and sign aligned.
fn estimate_velocities(rotations: &[Quaternion<f64>]) -> Result<Vec<Quaternion<f64>>, KeyError> {
    if rotations.len() < VELOCITY_STENCIL {
        return Err(KeyError::TooFewToEstimate {
            count: rotations.len(),
            needed: VELOCITY_STENCIL,
        });
    }
    let mut spacing = Vec::with_capacity(rotations.len() - 1);
    for (i, w) in rotations.windows(2).enumerate() {
        let h = rotation_angle(&w[0], &w[1]);
        if !(h > SAME_ROTATION && h.is_finite()) {
            return Err(KeyError::CannotEstimate {
                position: i,
                next: i + 1,
            });
        }
        spacing.push(h);
    }
    let velocities: Vec<Quaternion<f64>> = lagrange_slopes(rotations, &spacing, VELOCITY_STENCIL)
        .into_iter()
        .zip(rotations)
        .map(|(u, q)| u - q * q.dot(&u))
        .collect();
    match velocities.iter().position(|u| !u.is_finite()) {
        // unreachable with spacings above SAME_ROTATION; kept so that no NaN ever leaves
        Some(position) => Err(KeyError::CannotEstimate {
            position,
            next: (position + 1).min(rotations.len() - 1),
        }),
        None => Ok(velocities),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rational_motion_testkit::spec;

    /// Worst angle between estimated and true velocity directions, with `n` + 1 samples of
    /// the worked example's rotation on [0, 2].
    fn worst_error(n: usize) -> f64 {
        let s: Vec<f64> = (0..=n).map(|i| 2.0 * i as f64 / n as f64).collect();
        let q: Vec<Quaternion<f64>> = s.iter().map(|s| spec::rotation(*s).0).collect();
        let u = estimate_velocities(&q).unwrap();
        s.iter()
            .zip(u)
            .map(|(s, u)| {
                u.coords
                    .normalize()
                    .angle(&spec::rotation(*s).1.coords.normalize())
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn velocity_estimates_converge_at_fourth_order() {
        let (coarse, fine, finer) = (worst_error(32), worst_error(64), worst_error(128));
        // five-point estimates: error ∝ h⁴, so two halvings divide it by ≈ 256; a
        // second-order scheme would give 16. Measured: 336.
        assert!(
            coarse > fine && fine > finer,
            "{coarse:e} {fine:e} {finer:e}"
        );
        assert!(
            coarse / finer > 100.0,
            "ratio {} over two halvings",
            coarse / finer
        );
        assert!(finer < 1e-5);
    }

    #[test]
    fn pose_only_keys_are_estimated_and_need_five_positions() {
        let keys = |n: usize| -> Vec<RotationKey> {
            (0..n)
                .map(|i| RotationKey {
                    rotation: spec::rotation(i as f64 * 0.25).0,
                    velocity: None,
                })
                .collect()
        };
        let k = RotationKeys::new(&keys(5)).unwrap();
        assert!(k.estimated());
        assert!(
            k.velocities()
                .iter()
                .zip(k.rotations())
                .all(|(u, q)| u.dot(q).abs() < 1e-15)
        );
        assert_eq!(
            RotationKeys::new(&keys(3)).unwrap_err(),
            KeyError::TooFewToEstimate {
                count: 3,
                needed: 5
            }
        );
        let mut repeated = keys(5);
        repeated[3].rotation = repeated[2].rotation * 2.0;
        assert_eq!(
            RotationKeys::new(&repeated).unwrap_err(),
            KeyError::CannotEstimate {
                position: 2,
                next: 3
            }
        );
    }
}

use crate::{AdmissibilityCondition, ExistenceDeterminant};
use thiserror::Error;

/// Which input quantity of a position is meant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Quantity {
    /// The rotation quaternion $Q_\ell$.
    Rotation,
    /// The velocity quaternion $U_\ell$.
    Velocity,
}

impl std::fmt::Display for Quantity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Quantity::Rotation => "rotation",
            Quantity::Velocity => "velocity quaternion",
        })
    }
}

/// Errors of the spherical solver. Positions and segments are numbered from 0; segment
/// `k` interpolates positions `2k`, `2k + 1`, `2k + 2`.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SphericalError {
    /// The number of positions is not of the form 2N + 1 with N ≥ 1.
    #[error(
        "{count} positions given: a spline needs an odd number of positions, at least 3 (2N + 1 for N segments)"
    )]
    PositionCount {
        /// Number of positions given.
        count: usize,
    },
    /// Rotations and velocity quaternions differ in number.
    #[error(
        "{rotations} rotations but {velocities} velocity quaternions: give one velocity quaternion per position"
    )]
    LengthMismatch {
        /// Number of rotations.
        rotations: usize,
        /// Number of velocity quaternions.
        velocities: usize,
    },
    /// A component of the input is NaN or infinite.
    #[error("position {position}: the {quantity} has a component that is not finite")]
    NonFinite {
        /// The position.
        position: usize,
        /// Which quantity.
        quantity: Quantity,
    },
    /// A rotation quaternion is zero (it represents no rotation).
    #[error("position {position}: the rotation quaternion is zero")]
    ZeroQuaternion {
        /// The position.
        position: usize,
    },
    /// A determinant of the existence theorem (SPEC §4) vanishes relative to the product
    /// of its column norms: the cubic through the data is not unique or does not exist.
    #[error(
        "segment {segment} (positions {}–{}): {determinant} = {value:.3e} vanishes ({relative:.2e} of the product of its column norms, threshold {threshold:.0e}); the positions are too close to each other or the motion is degenerate there",
        2 * segment, 2 * segment + 2, threshold = crate::DETERMINANT_TOLERANCE
    )]
    VanishingDeterminant {
        /// The segment.
        segment: usize,
        /// Which of the four determinants.
        determinant: ExistenceDeterminant,
        /// Its value.
        value: f64,
        /// Its value divided by the product of its column norms (Hadamard: in [−1, 1]).
        relative: f64,
    },
    /// The parameter of the middle position, $t_2 = u/(1+u)$ with
    /// $u = \sqrt\[3\]{-\alpha_{0,3}\alpha_{1,4}/(\alpha_{0,4}\alpha_{1,1})}$ (SPEC (3)), is not in (0, 1).
    #[error("segment {segment} (positions {}–{}): the middle parameter t₂ = {t2} is outside (0, 1) (cube-root argument {cube_root_argument:.6e} ≤ 0); the data admit no admissible cubic", 2 * segment, 2 * segment + 2)]
    T2OutOfRange {
        /// The segment.
        segment: usize,
        /// $-\alpha_{0,3}\alpha_{1,4}/(\alpha_{0,4}\alpha_{1,1})$.
        cube_root_argument: f64,
        /// The resulting $t_2$ (may be infinite).
        t2: f64,
    },
    /// The scale $\lambda_2$ of the middle quaternion is not positive (SPEC (4)): the
    /// cubic would meet $-Q_2$ direction through the origin of ℍ.
    #[error("segment {segment} (positions {}–{}): λ₂ = {lambda2:.6e} is not positive", 2 * segment, 2 * segment + 2)]
    NonPositiveLambda2 {
        /// The segment.
        segment: usize,
        /// $\lambda_2$.
        lambda2: f64,
    },
    /// The cubic comes close to the origin of ℍ on its segment, so $r = |q|^2$ nearly
    /// vanishes and $c = w/r$ would blow up.
    #[error("segment {segment} (positions {}–{}): |q(t)|² falls to {relative:.2e} of its maximum at t = {t:.6} (threshold {threshold:.0e})", 2 * segment, 2 * segment + 2, threshold = crate::NORM_TOLERANCE)]
    VanishingNorm {
        /// The segment.
        segment: usize,
        /// Where on the segment (local parameter).
        t: f64,
        /// $\min r / \max r$ on $\[0, 1\]$.
        relative: f64,
    },
    /// Strict mode: the data violate an admissibility condition of SPEC (6).
    #[error("segment {segment} (positions {}–{}): inadmissible data, {condition} fails (value {value:.6e})", 2 * segment, 2 * segment + 2)]
    Inadmissible {
        /// The segment.
        segment: usize,
        /// The first failing condition.
        condition: AdmissibilityCondition,
        /// The value of its left-hand side minus its right-hand side.
        value: f64,
    },
    /// A global parameter outside $\[0, N\]$ (or not finite) was asked for.
    #[error("parameter u = {u} is outside the spline's range [0, {segments}]")]
    ParameterOutOfRange {
        /// The parameter.
        u: f64,
        /// Number of segments N.
        segments: usize,
    },
}

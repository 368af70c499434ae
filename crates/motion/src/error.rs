use rational_motion_spherical::SphericalError;
use rational_motion_translation::TranslationError;
use thiserror::Error;

/// A field of an input position.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Field {
    /// The centre.
    Center,
    /// The rotation quaternion.
    Rotation,
    /// The centre tangent.
    Tangent,
    /// The velocity quaternion.
    VelocityQuaternion,
    /// The angular velocity in the fixed frame.
    AngularVelocity,
    /// The angular velocity in the body frame.
    AngularVelocityBody,
    /// Rotational derivative data of any kind.
    Velocity,
}

impl std::fmt::Display for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Field::Center => "center",
            Field::Rotation => "rotation",
            Field::Tangent => "tangent",
            Field::VelocityQuaternion => "velocity_quaternion",
            Field::AngularVelocity => "angular_velocity",
            Field::AngularVelocityBody => "angular_velocity_body",
            Field::Velocity => "velocity data",
        })
    }
}

/// Errors of the facade: input validation, the layers' errors, evaluation and files.
/// Positions and segments are numbered from 0; segment `k` spans positions `2k` to `2k + 2`.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Error {
    /// Not 2N + 1 positions with N ≥ 1.
    #[error(
        "{count} positions given: a motion needs an odd number of positions, at least 3 (2N + 1 for N segments)"
    )]
    PositionCount {
        /// Number of positions.
        count: usize,
    },
    /// A component is NaN or infinite.
    #[error("position {position}: the {field} is not finite")]
    NonFinite {
        /// The position.
        position: usize,
        /// The field.
        field: Field,
    },
    /// The rotation quaternion is zero.
    #[error("position {position}: the rotation quaternion is zero")]
    ZeroQuaternion {
        /// The position.
        position: usize,
    },
    /// The tangent has zero length.
    #[error("position {position}: the tangent has zero length")]
    ZeroTangent {
        /// The position.
        position: usize,
    },
    /// Derivative data (velocity or tangent) given on some positions but not on others.
    #[error(
        "position {position}: {field} is missing here but given at position {example}; give it at every position or at none"
    )]
    PartialDerivatives {
        /// The first position lacking it.
        position: usize,
        /// Which kind of data.
        field: Field,
        /// A position that has it.
        example: usize,
    },
    /// More than one kind of rotational derivative on one position.
    #[error(
        "position {position}: give one of velocity_quaternion, angular_velocity, angular_velocity_body, not several"
    )]
    ConflictingVelocity {
        /// The position.
        position: usize,
    },
    /// A derivative cannot be estimated because two consecutive positions coincide.
    #[error(
        "position {position}: cannot estimate the {field} because positions {position} and {next} coincide"
    )]
    CannotEstimate {
        /// The position.
        position: usize,
        /// The position it coincides with.
        next: usize,
        /// What was being estimated.
        field: Field,
    },
    /// Pose-only rotations need more positions for a velocity estimate accurate enough
    /// for the construction (see [`estimate`](crate::estimate)).
    #[error(
        "{count} positions given without velocity data: estimating velocities needs at least {needed}; give velocity quaternions or angular velocities"
    )]
    TooFewToEstimate {
        /// Positions given.
        count: usize,
        /// Positions needed.
        needed: usize,
    },
    /// The spherical solver refused the data.
    #[error(transparent)]
    Spherical(#[from] SphericalError),
    /// The translational solver refused the data.
    #[error(transparent)]
    Translation(#[from] TranslationError),
    /// A parameter outside $\[0, N\]$.
    #[error("parameter u = {u} is outside the motion's range [0, {segments}]")]
    ParameterOutOfRange {
        /// The parameter.
        u: f64,
        /// Number of segments.
        segments: usize,
    },
    /// A segment index beyond the last segment.
    #[error("segment {segment} does not exist: the motion has {segments} segments")]
    SegmentOutOfRange {
        /// The index asked for.
        segment: usize,
        /// Number of segments.
        segments: usize,
    },
    /// An output buffer of the wrong length.
    #[error("the output buffer holds {given} poses but {expected} are needed")]
    BufferLength {
        /// Its length.
        given: usize,
        /// The length needed.
        expected: usize,
    },
    /// A rational Bézier weight is not positive (the export would not be a valid NURBS).
    #[error("segment {segment}: rational Bézier weight {index} is {weight:e}, not positive")]
    NonPositiveWeight {
        /// The segment.
        segment: usize,
        /// Which weight.
        index: usize,
        /// Its value.
        weight: f64,
    },
    /// Malformed JSON, or JSON of the wrong shape.
    #[error("{what}: {message} at line {line}, column {column}")]
    Json {
        /// Which document.
        what: &'static str,
        /// The parser's message.
        message: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
    },
    /// A motion file of another format or version.
    #[error(
        "motion file: format {found:?} version {version} is not supported (this build reads {expected:?} version {supported})"
    )]
    Format {
        /// The format tag found.
        found: String,
        /// The version found.
        version: u32,
        /// The format tag expected.
        expected: &'static str,
        /// The version supported.
        supported: u32,
    },
    /// A motion file whose content is not a valid motion.
    #[error("motion file, segment {segment}: {reason}")]
    InvalidMotion {
        /// The segment.
        segment: usize,
        /// What is wrong.
        reason: &'static str,
    },
}

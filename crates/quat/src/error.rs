use thiserror::Error;

/// Errors of the quaternion layer.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum QuatError {
    /// Rotations and velocity quaternions were given in lists of different lengths.
    #[error(
        "{rotations} rotations but {velocities} velocity quaternions: the lists must have equal length"
    )]
    LengthMismatch {
        /// Number of rotations.
        rotations: usize,
        /// Number of velocity quaternions.
        velocities: usize,
    },
}

use thiserror::Error;

/// Errors of the polynomial and quadrature layer (quadrature failures are
/// [`QuadratureError`](crate::QuadratureError)).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum PolyError {
    /// The middle Hermite node τ is not strictly between 0 and 1 (or not finite).
    #[error("the middle Hermite node τ = {tau} must lie strictly inside (0, 1)")]
    NodeOutOfRange {
        /// The offending node.
        tau: f64,
    },
    /// A rational B-spline's knots, poles or weights do not form a valid curve.
    #[error("not a valid rational B-spline: {reason}")]
    InvalidSpline {
        /// Which condition fails.
        reason: String,
    },
    /// A quadrature rule with this number of points is not offered.
    #[error("a rule with {points} points is not offered (allowed: 1 ..= {max})")]
    RuleSize {
        /// Requested number of points.
        points: usize,
        /// Largest number offered.
        max: usize,
    },
}

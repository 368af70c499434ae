//! The translational part's errors: of the centre keys, of the options, of one segment,
//! and of a whole fit.

use rational_motion_spherical::node_name;
use thiserror::Error;

/// Why centre keys were refused ([`CenterKeys::new`](crate::CenterKeys::new)). Positions
/// are numbered from 0.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CenterKeyError {
    /// A centre component is NaN or infinite.
    #[error("position {position}: the center is not finite")]
    NonFiniteCenter {
        /// The position.
        position: usize,
    },
    /// A tangent component is NaN or infinite.
    #[error("position {position}: the tangent is not finite")]
    NonFiniteTangent {
        /// The position.
        position: usize,
    },
    /// More tangents than centres.
    #[error("{tangents} tangents given for {centres} centres: give at most one per position")]
    TangentCount {
        /// Tangents given.
        tangents: usize,
        /// Centres given.
        centres: usize,
    },
}

/// Options that cannot be used ([`Settings::new`](crate::Settings::new)).
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum OptionsError {
    /// The energy weight δ is outside [0, 1].
    #[error("the energy weight δ = {} must lie in [0, 1]", rational_motion_poly::Shown(*.delta))]
    Delta {
        /// The value given.
        delta: f64,
    },
    /// The quadrature tolerance is not a positive number.
    #[error(
        "the quadrature tolerance {} must be a positive number",
        rational_motion_poly::Shown(*.tolerance)
    )]
    Tolerance {
        /// The value given.
        tolerance: f64,
    },
    /// [`Method::Speeds`](crate::Method::Speeds) without its β: the translational part
    /// alone has no key times to take them from.
    #[error(
        "β from the speeds needs the key times: fit timed positions with the facade's fit, which computes the β, or give one β per position"
    )]
    SpeedsWithoutBeta,
}

/// The linear system a singularity was found in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum System {
    /// [(9)](crate::maths#eq-9), the forced β of the degree-4 method.
    Degree4,
    /// [(10)](crate::maths#eq-10), $D\beta = g$.
    Degree5,
    /// [(11)](crate::maths#eq-11), the bordered system in β and e.
    Degree6,
}

impl std::fmt::Display for System {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            System::Degree4 => "the system that makes w quartic (method (b), degree 4)",
            System::Degree5 => "the energy system of method (c), degree 5",
            System::Degree6 => "the energy system of method (d), degree 6",
        })
    }
}

/// Why an energy integral could not be evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum IntegralError {
    /// The integral did not reach `ACCEPTABLE_RELATIVE_ERROR`.
    #[error(
        "the energy integrals did not converge (error estimate {estimate:.2e}, requested {requested:.2e}): the segment's rotation passes so close to |q| = 0 that its centre swings; fit with the key layout (the default without given velocities), or add positions there"
    )]
    NotConverged {
        /// The error estimate reached.
        estimate: f64,
        /// The error requested.
        requested: f64,
    },
    /// The integrand is not finite: $r = |q|^2$ vanished or the data overflowed.
    #[error("the energy integrand is not finite at t = {t}")]
    NonFinite {
        /// Where (local parameter).
        t: f64,
    },
    /// The quadrature refused the request (an interval or tolerance it cannot use).
    #[error("the energy integral was refused: {reason}")]
    Refused {
        /// The quadrature's reason.
        reason: &'static str,
    },
}

/// Why one segment's translational part cannot be built. The loop over segments adds the
/// segment index ([`TranslationError::Segment`]).
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum SegmentError {
    /// A linear system is singular or too ill conditioned to solve
    /// ([maths §9](crate::maths#conditioning)).
    #[error("{system} is singular (reciprocal condition {rcond:.2e})")]
    Singular {
        /// Which system.
        system: System,
        /// Its equilibrated reciprocal condition estimate.
        rcond: f64,
    },
    /// An energy integral failed.
    #[error(transparent)]
    Integral(#[from] IntegralError),
    /// Method (b) forces β through (9), which has no solution when the centre rests at a
    /// node (its β drops out of three equations).
    #[error(
        "the centre rests at the segment's {} position, and degree 4 (method (b)) cannot hold it still there; use a method of degree 5 or 6",
        node_name(*node)
    )]
    RestForDegree4 {
        /// The node (0, 1, 2) where the centre rests.
        node: usize,
    },
}

/// Errors of a translational fit. Positions and segments are numbered from 0; segment `k`
/// interpolates positions `2k`, `2k + 1`, `2k + 2`.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum TranslationError {
    /// The options cannot be used.
    #[error(transparent)]
    Options(#[from] OptionsError),
    /// The centre keys do not belong to the spline: their count differs from its positions.
    #[error("{centres} centres given for a spline through {positions} positions")]
    LengthMismatch {
        /// The number of centre keys.
        centres: usize,
        /// The number of positions of the spline.
        positions: usize,
    },
    /// Fixed tangent lengths of the wrong count.
    #[error(
        "{given} fixed tangent lengths β given for {expected} positions (give one per position)"
    )]
    FixedBetaCount {
        /// The number given.
        given: usize,
        /// The number of positions.
        expected: usize,
    },
    /// A fixed β is not a positive number: it would reverse or stop the centre there.
    #[error("position {position}: the fixed tangent length β = {beta} must be a positive number")]
    FixedBeta {
        /// The position.
        position: usize,
        /// The value given.
        beta: f64,
    },
    /// One segment failed.
    #[error("segment {segment} (positions {}–{}): {error}", 2 * segment, 2 * segment + 2)]
    Segment {
        /// The segment.
        segment: usize,
        /// Why.
        error: SegmentError,
    },
    /// Strict mode: a β ≤ 0 (a reversed tangent: not G¹ there).
    #[error(
        "position {position}: the method gives β = {beta:.6} ≤ 0 (the tangent is reversed, not G¹); use another method, or the lenient mode, which reports it instead"
    )]
    NonPositiveBeta {
        /// The position.
        position: usize,
        /// The value.
        beta: f64,
    },
    /// The assembled system of the coupled mode could not be factorised, although each
    /// segment's block is positive definite (only under severe rounding): the segment
    /// whose block is worst conditioned is named.
    #[error(
        "the coupled system could not be factorised; the worst-conditioned segment is {segment} (positions {}–{}, reciprocal condition {rcond:.2e}): fit it locally or add positions there",
        2 * segment, 2 * segment + 2
    )]
    CoupledSingular {
        /// The segment with the smallest reciprocal condition estimate.
        segment: usize,
        /// That estimate.
        rcond: f64,
    },
}

use crate::Method;
use thiserror::Error;

/// Which input of a position is meant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Input {
    /// The centre $C_\ell$.
    Center,
    /// The centre tangent $d_\ell$.
    Tangent,
    /// A fixed tangent length $\beta_\ell$.
    Beta,
    /// A given $e = w''(t_2)$ (at the segment's middle position).
    SecondDerivative,
}

impl std::fmt::Display for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Input::Center => "centre",
            Input::Tangent => "tangent",
            Input::Beta => "β",
            Input::SecondDerivative => "second derivative e = w''(t₂)",
        })
    }
}

/// The linear system a singularity was found in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum System {
    /// SPEC (9), the forced β of the degree-4 method.
    Degree4,
    /// SPEC (10), $D\beta = g$.
    Degree5,
    /// SPEC (11), the bordered system in β and e.
    Degree6,
    /// The assembled system of the coupled mode.
    Coupled,
}

impl std::fmt::Display for System {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            System::Degree4 => "the degree-4 system (9)",
            System::Degree5 => "the degree-5 system (10)",
            System::Degree6 => "the degree-6 system (11)",
            System::Coupled => "the coupled system",
        })
    }
}

/// Errors of the translational solver. Positions and segments are numbered from 0;
/// segment `k` interpolates positions `2k`, `2k + 1`, `2k + 2`.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum TranslationError {
    /// The centres or tangents do not match the spline's 2N + 1 positions.
    #[error("{given} {input}s given for a spline through {expected} positions")]
    Count {
        /// Which list.
        input: Input,
        /// Its length.
        given: usize,
        /// The number of positions.
        expected: usize,
    },
    /// A centre, tangent or β is NaN or infinite.
    #[error("position {position}: the {input} is not finite")]
    NonFinite {
        /// The position.
        position: usize,
        /// Which input.
        input: Input,
    },
    /// A tangent of zero length has no direction.
    #[error("position {position}: the tangent has zero length")]
    ZeroTangent {
        /// The position.
        position: usize,
    },
    /// A fixed β is not positive: it would reverse or stop the centre there.
    #[error("position {position}: the fixed tangent length β = {beta} must be positive")]
    NonPositiveFixedBeta {
        /// The position.
        position: usize,
        /// The value given.
        beta: f64,
    },
    /// The weight δ of the energy is outside [0, 1].
    #[error("the energy weight δ = {delta} must lie in [0, 1]")]
    Delta {
        /// The value given.
        delta: f64,
    },
    /// The quadrature tolerance is not a usable number.
    #[error("the quadrature tolerance {tolerance} must be a positive number")]
    Tolerance {
        /// The value given.
        tolerance: f64,
    },
    /// The method cannot be coupled across junctions (only degrees 5 and 6 minimise an
    /// energy over the tangent lengths; fixed β are shared already).
    #[error(
        "{method} cannot be coupled across junctions: use Degree5 or Degree6, or the local mode"
    )]
    UnsupportedCoupling {
        /// The method asked for.
        method: Method,
    },
    /// A linear system is singular or too ill conditioned to solve.
    #[error("segment {segment} (positions {}–{}): {system} is singular (reciprocal condition {rcond:.2e})", 2 * segment, 2 * segment + 2)]
    Singular {
        /// The segment (for the coupled system: the segment whose block failed).
        segment: usize,
        /// Which system.
        system: System,
        /// Its equilibrated reciprocal condition estimate.
        rcond: f64,
    },
    /// The assembled system of the coupled mode could not be factorised although every
    /// segment's block is positive definite (only under severe rounding).
    #[error("the coupled system could not be factorised")]
    CoupledSingular,
    /// Strict mode: the method gave a β ≤ 0, which reverses the centre's tangent there
    /// (the result is not a G¹ interpolant). Degree 4 forces β by (9); the energy
    /// minimisers of degrees 5 and 6 are unconstrained and can go negative on wild data.
    #[error(
        "segment {segment}, position {position}: {method} gives β = {beta:.6} ≤ 0 (the tangent is reversed)"
    )]
    NonPositiveBeta {
        /// The segment.
        segment: usize,
        /// The position.
        position: usize,
        /// The method.
        method: Method,
        /// The value.
        beta: f64,
    },
    /// A segment's middle parameter is not in (0, 1) (only possible for hand-made
    /// [`SegmentInput`](crate::SegmentInput)s: the spherical solver guarantees it).
    #[error("segment {segment}: the middle parameter t₂ = {t2} must lie in (0, 1)")]
    MiddleParameter {
        /// The segment.
        segment: usize,
        /// The value given.
        t2: f64,
    },
    /// An integral did not reach the requested accuracy.
    #[error("{}the energy integrals did not converge (error estimate {estimate:.2e}, requested {requested:.2e})", match segment { Some(k) => format!("segment {k}: "), None => String::new() })]
    Quadrature {
        /// The segment, when the integral belongs to one.
        segment: Option<usize>,
        /// The error estimate reached.
        estimate: f64,
        /// The error requested.
        requested: f64,
    },
    /// The integrand was not finite: $r = |q|^2$ vanished or the data overflowed.
    #[error("{}the energy integrand is not finite at t = {t}", match segment { Some(k) => format!("segment {k}: "), None => String::new() })]
    NonFiniteIntegrand {
        /// The segment, when the integral belongs to one.
        segment: Option<usize>,
        /// Where.
        t: f64,
    },
}

//! The translational part of a rational spline motion of degree six
//! ([maths §5](crate::maths#translational-part)): the centre curve $c = w/r$ with
//! $r = |q|^2$ from the spherical part and a polynomial numerator $w$, interpolating centres
//! $C_i$ and unit tangents $d_i$ with $G^1$ continuity, $c(t_i) = C_i$ and
//! $c'(t_i) = \varphi_i\beta_i d_i$ (conditions [(2)](crate::maths#eq-2)). The tangent lengths
//! $\beta_i > 0$ are free; they are chosen by one of four methods ([`Method`]), the energy
//! minimisers locally or coupled across junctions ([`Coupling`]).
//!
//! ```
//! use nalgebra::{Quaternion, Vector3};
//! use rational_motion_spherical::{Mode, RotationKey, RotationKeys, SphericalSpline, Velocity};
//! use rational_motion_translation::{CenterKeys, Coupling, FitOptions, Method, fit};
//!
//! // Three positions turning about z while the centre moves along a bent path.
//! let key = |a: f64| RotationKey {
//!     rotation: Quaternion::new((a / 2.0).cos(), 0.1 * a, 0.05 * a * a, (a / 2.0).sin()),
//!     velocity: Some(Velocity::Quaternion(Quaternion::new(-(a / 2.0).sin() / 2.0, 0.1, 0.1 * a, (a / 2.0).cos() / 2.0))),
//! };
//! let keys = RotationKeys::new(&[key(0.0), key(0.5), key(1.0)])?;
//! let spline = SphericalSpline::fit(&keys, Mode::Strict)?;
//!
//! let c = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.5, 0.0), Vector3::new(2.0, 0.0, 0.5)];
//! let d = [Vector3::new(1.0, 1.0, 0.0), Vector3::new(1.0, 0.0, 0.2), Vector3::new(1.0, -1.0, 0.5)];
//! let centres = CenterKeys::new(&c, &d.map(Some))?;
//! let options = FitOptions::DEFAULT.with_method(Method::Degree5(Coupling::Local));
//! let translation = fit(&spline, &centres, &options)?;
//!
//! // c = w/r passes through the centres at t = 0, t₂, 1.
//! let seg = &translation.segments[0];
//! let r = spline.segments()[0].r();
//! for (t, centre) in spline.segments()[0].nodes().into_iter().zip(c) {
//!     assert!((seg.w.eval(t) / r.eval(t) - centre).norm() < 1e-12);
//! }
//! assert!(seg.beta.iter().all(|b| *b > 0.0));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # The methods
//!
//! The shape energy [(8)](crate::maths#eq-8) is $E = \delta E_1 + (1-\delta)E_2$ with
//! $E_1 = \int_0^1|c'|^2$ (stretch) and $E_2 = \int_0^1|c''|^2$ (bend).
//!
//! | method | $w$ | β | when to use |
//! |---|---|---|---|
//! | [`Method::Natural`] ([natural β](crate::maths#natural-beta)) | degree 5 | the centre's speed in the rotation's parameter, one per position | the default: every body point G¹, the most accurate (order ≈ 6 with exact data) |
//! | [`Method::FixedBeta`] [(a)](crate::maths#method-a) | degree 5 | given (default 1) | you know good tangent lengths, or want the cheapest fit |
//! | [`Method::Degree4`] [(b)](crate::maths#eq-9) | degree 4 | forced by (9) | lowest degree; β may come out ≤ 0 (reported per position; refused in strict mode) |
//! | [`Method::Degree5`] [(c)](crate::maths#eq-10) | degree 5 | minimise $E$: $D\beta = g$ (10) | the source's choice: the fairest degree-5 path |
//! | [`Method::Degree6`] [(d)](crate::maths#eq-11) | degree 6 | minimise $E$ over β and $e = w''(t_2)$: (11) | lowest energy |
//! | [`Method::Speeds`] [(e)](crate::maths#speeds) | degree 5 | from the centre's speeds per time unit and the time map (T4) | positions with times (and linear velocities, or speeds estimated in time); the default does this by itself then |
//!
//! Each segment is fitted in its own frame ([`Frame::Local`], the origin at its middle
//! centre) and mapped back exactly, so every method is invariant under rigid motions of the
//! world ([maths §5](crate::maths#local-frames)); the degrees above are those of $w$ in
//! that frame (degree ≤ 6 in the world's). [`Frame::Given`] fits in the coordinates as
//! given, as the source does.
//!
//! The energy's weight δ trades stretch against bend: δ near 1 favours short, taut
//! curves (and small β), δ near 0 gently bending ones. [`Coupling::Local`] lets each
//! segment choose its own β: the centre is $G^1$, but other body points kink at the
//! junctions because the two sides' β differ there. [`Coupling::Coupled`] shares one β
//! per position and minimises the total energy, so every point moves $G^1$
//! ([maths §6](crate::maths#coupled)); on the worked example's five positions it costs
//! 1.6 % more energy (49.833 against 49.070 for degree 5).
//!
//! On the worked example the source prints 433.09 for (d) at δ = ½; at its own β and e
//! the energy is 422.8687842542, which is what is reported
//! ([maths](crate::maths#degree6-energy)).
//!
//! # Numerics
//!
//! The integrals $\int F$ of (10), (11) have rational integrands (denominators $r^4$,
//! $r^6$); all entries are integrated on shared nodes by the poly crate's adaptive
//! Gauss–Kronrod rule to relative tolerance [`QUADRATURE_TOLERANCE`], and the estimate is
//! kept ([`TranslationalSegment::quadrature_error`]); where rounding in the integrands
//! keeps the estimate above the tolerance, the best estimate is used up to
//! `ACCEPTABLE_RELATIVE_ERROR` ([maths §9](crate::maths#energy-integrals)). The small
//! systems are equilibrated and solved with faer (Cholesky for (10), (11); LU for (9)); an
//! equilibrated reciprocal condition estimate at or below [`SINGULAR_TOLERANCE`] is a
//! typed error. The coupled system is assembled sparse and solved by faer's sparse
//! Cholesky. A single-segment solve ([`solve_segment`]) allocates nothing.

#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod basis;
mod coupled;
mod dense;
mod energy;
mod error;
mod family;
mod fit;
mod gram;
mod input;
mod key_spline;
mod keys;
mod options;
mod solve;
mod systems;

/// The energy minimisers (c), (d) hold every β at least at this fraction of the segment's
/// chord over its speed factor, $\beta_i \ge 0.1\,\ell/\varphi_i$ ([`SegmentInput::beta_floors`],
/// [maths, β floors](crate::maths#beta-floor)): below it the centre would nearly stop at the
/// position, or turn back (β ≤ 0 is not G¹). Measured without it: 30 of 120 random smooth
/// pose-only coupled degree-5 fits ended with β ≤ 0 somewhere.
pub const BETA_FLOOR: f64 = 0.1;
pub use dense::SINGULAR_TOLERANCE;
pub use energy::{Energy, energy};
pub use error::{
    CenterKeyError, IntegralError, OptionsError, SegmentError, System, TranslationError,
};
pub use fit::{NonPositiveBeta, TranslationalPart, fit, position_betas, speeds_betas};
pub use gram::FALLBACK_RELATIVE_ERROR;
pub use input::SegmentInput;
pub use key_spline::{CenterSpline, CenterSplineError, centre_slopes, key_centre_numerator};
pub use keys::{
    CenterKeys, Tangent, TangentSource, moving_steps, touches_rest, velocities_in_time,
};
pub use options::{
    Coupling, FitOptions, Frame, Layout, Method, QUADRATURE_TOLERANCE, SegmentMethod, Settings,
};
pub use solve::{TranslationalSegment, solve_segment};

// Tuning constants: named and documented where they are defined, cited by the maths,
// and not public API (a change of one is not a semver break).
pub(crate) use keys::REST_STEP;

#[doc = include_str!("../maths.md")]
pub mod maths {}

/// The crate README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

//! The spherical part of a rational spline motion of degree six: a cubic quaternion spline
//! that interpolates rotations, and the velocity data where they are given, with $G^1$
//! continuity — in closed form where the data determine it
//! ([maths §3–§4](crate::maths#spherical-part), after Krajnc, Počkaj, Vitrih,
//! *Construction of low degree rational motions*, JCAM 256 (2014) 92–103), and as the
//! fairest cubic spline meeting the data everywhere else
//! ([maths §4b](crate::maths#spherical-energy)).
//!
//! ```
//! use nalgebra::Quaternion;
//! use rational_motion_spherical::{Mode, RotationKey, RotationKeys, SphericalSpline, Velocity};
//!
//! // Three positions of the worked example: q̃(s) = q(s)/|q(s)| at s = 0, 1, 2, with
//! // q(s) = (s + cos(πs/4), s³, s + sin(πs/4), √(s²+1)), and U = q̃'(s).
//! let pi = std::f64::consts::PI;
//! let key = |s: f64| {
//!     let q = Quaternion::new(s + (pi * s / 4.0).cos(), s * s * s, s + (pi * s / 4.0).sin(), (s * s + 1.0).sqrt());
//!     let dq = Quaternion::new(1.0 - pi / 4.0 * (pi * s / 4.0).sin(), 3.0 * s * s,
//!                              1.0 + pi / 4.0 * (pi * s / 4.0).cos(), s / (s * s + 1.0).sqrt());
//!     let n = q.norm();
//!     let u = dq / n - q * (q.dot(&dq) / (n * n * n));
//!     RotationKey { rotation: q / n, velocity: Some(Velocity::Quaternion(u)) }
//! };
//! let keys = RotationKeys::new(&[key(0.0), key(1.0), key(2.0)])?;
//!
//! let spline = SphericalSpline::fit(&keys, Mode::Strict)?;
//! let seg = &spline.segments()[0];
//! assert!((seg.t2() - 0.660460240777).abs() < 1e-11);      // the source prints t₂ = 0.66
//! assert!((seg.lambda2() - 0.770188832083).abs() < 1e-11); // λ₂ = 0.77
//! // The cubic passes through λ₂ Q₂ at t₂, and the spline's rotation there is Q₂'s.
//! let q2 = keys.rotations()[1];
//! assert!((seg.q().eval(seg.t2()) - q2 * seg.lambda2()).norm() < 1e-14);
//! let r = spline.rotation(seg.t2())?;
//! assert!(r.angle_to(&nalgebra::UnitQuaternion::from_quaternion(q2)) < 1e-14);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! For each segment with positions $1, 2, 3$, [conditions (1)](crate::maths#eq-1) ask for
//! a cubic $q$ and unknowns $t_2, \lambda_2, \varphi_i, \mu_i$ with
//! $q(t_i) = \lambda_i Q_i$ and $q'(t_i) = \mu_i Q_i + \lambda_i\varphi_i U_i$,
//! $t_1 = 0$, $t_3 = 1$, $\lambda_1 = \lambda_3 = 1$. The solution
//! [(3)–(5)](crate::maths#eq-3) is a quotient of the determinants $\alpha_{i,j}$
//! ([`Alphas`]); it exists and is unique when the four determinants of the
//! [existence theorem](crate::maths#existence) ([`ExistenceDeterminant`]) do not vanish,
//! and it is *admissible* ($0 < t_2 < 1$, $\lambda_2 > 0$, $\varphi_i > 0$) iff
//! [(6)](crate::maths#eq-6) holds ([`Admissibility`]). The cubic is the Hermite
//! interpolant of the end data, and meets the middle conditions to rounding.
//!
//! The input is validated once, by [`RotationKeys::new`]: counts, finiteness,
//! normalisation, sign alignment, and velocity estimates where velocities are missing.
//!
//! # Every input
//!
//! Velocities may be given at all, some or none of the positions; a zero angular velocity,
//! or (where none is given) two consecutive rotations within `REST_ANGLE`, is a rest.
//! [`SphericalSpline::fit_with`] uses the closed form where the given velocities determine
//! the cubic, or where estimated ones make a trustworthy one (`TRUST_ESTIMATES_ABOVE`,
//! `TRUST_SHAPE_ABOVE`); on every other segment it chooses the cubic of least
//! $\sum_k L_k^{-3}\int|q_k''|^2$ that interpolates the rotations, honours every given
//! velocity and rest, and keeps $G^1$ at the knots, for middle parameters from the rotation
//! angles ([`Spacing`]). Constant orientations stay exactly constant, rotations about one
//! axis stay on it, and data near such configurations give nearly the same spline.
//! [`SphericalSpline::sources`] says where each velocity came from.
//!
//! ```
//! use nalgebra::{UnitQuaternion, Vector3};
//! use rational_motion_spherical::{Mode, RotationKey, RotationKeys, SphericalSpline, VelocitySource};
//!
//! // A turntable: five poses about z, no velocities. The closed form's determinants vanish
//! // (every rotation lies in one plane of ℍ); the chosen spline stays on the axis.
//! let keys: Vec<RotationKey> = [0.0, 0.3, 0.7, 1.2, 1.5]
//!     .map(|a| RotationKey {
//!         rotation: *UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a).quaternion(),
//!         velocity: None,
//!     })
//!     .to_vec();
//! let spline = SphericalSpline::fit(&RotationKeys::new(&keys)?, Mode::Strict)?;
//! assert!(spline.segments().iter().all(|s| !s.is_closed_form()));
//! assert_eq!(spline.sources()[2], VelocitySource::Chosen);
//! for j in 0..=20 {
//!     let q = spline.q(j as f64 / 10.0)?;
//!     assert!(q.i.abs() < 1e-15 && q.j.abs() < 1e-15);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! When is smooth data admissible? Dense sampling alone does not guarantee (6): a segment
//! whose three positions straddle a sign change of $\det(Q, Q', Q'', Q''')$, the torsion
//! of the rotation's curve on $S^3$, is inadmissible at any spacing
//! ([maths](crate::maths#torsion)). Moving a knot (an even-numbered position) onto such a
//! sign change avoids it.
//!
//! Numerics ([maths §9](crate::maths#determinants)). The determinants are tiny differences
//! of large terms when positions are close; they are evaluated by a Laplace expansion over
//! $2\times2$ minors, in double-double arithmetic when the smallest is below
//! `ACCURATE_BELOW` of its column norms. Determinants below `DETERMINANT_TOLERANCE` of
//! their column norms are refused as vanishing, and so are cubics whose $|q|^2$ falls
//! below `NORM_TOLERANCE` of its maximum.

#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod admissibility;
mod alphas;
mod band;
mod energy;
mod key_spline;
mod keys;
mod knots;
mod segment;
mod spacing;
mod spline;

pub use admissibility::{Admissibility, AdmissibilityCondition};
pub use alphas::{Alphas, DENSE_DETERMINANT_TOLERANCE, ExistenceDeterminant};
pub use key_spline::{
    AGAINST_THE_TURN, GIVEN_SPEED_FLOOR, KeySpline, KeySplineError, key_segment, rotation_slopes,
};
pub use keys::{
    KeyError, RotationKey, RotationKeys, TIMED_VELOCITY_STENCIL, Velocity, angular_speeds_in_time,
    unit_angular_speeds_in_time,
};
pub use knots::{KnotError, KnotSource, Knots};
pub use segment::{SegmentError, SphericalSegment, check_norm, node_name};
pub use spacing::Spacing;
pub use spline::{Construction, Mode, SphericalError, SphericalSpline, VelocitySource};

// Tuning constants: named and documented where they are defined, cited by the maths,
// and not public API (a change of one is not a semver break).
pub(crate) use alphas::DETERMINANT_TOLERANCE;
pub(crate) use keys::REST_ANGLE;
pub use keys::REST_STEP;

#[doc = include_str!("../maths.md")]
pub mod maths {}

/// The crate README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

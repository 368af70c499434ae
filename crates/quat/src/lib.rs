//! Quaternion algebra for rational spline motions, built on
//! [`nalgebra::Quaternion`] (scalar first: $Q = q_0 + q_1 i + q_2 j + q_3 k$).
//!
//! ```
//! use nalgebra::{Quaternion, UnitQuaternion, Vector3};
//! use rational_motion_quat::{angular_velocity_fixed, chi, chi_derivative, rotation_angle, velocity_from_fixed};
//!
//! // χ(Q) is the rotation of Q, whatever its length.
//! let q = Quaternion::new(2.0, 0.4, -1.0, 0.2);
//! let r = UnitQuaternion::from_quaternion(q).to_rotation_matrix();
//! assert!((chi(&q) - r.matrix()).norm() < 1e-15);
//!
//! // Velocity quaternion of a body turning with ω in the fixed frame: U = ½ ω Q.
//! let unit = UnitQuaternion::from_quaternion(q);
//! let omega = Vector3::new(0.3, -0.2, 1.0);
//! let u = velocity_from_fixed(&unit, &omega);
//! assert!((angular_velocity_fixed(unit.quaternion(), &u) - omega).norm() < 1e-15);
//!
//! // The derivative of χ in a direction along Q vanishes (χ(λQ) = χ(Q)).
//! assert!(chi_derivative(&q, &q).norm() < 1e-15);
//!
//! // Q and −Q are the same rotation.
//! assert!(rotation_angle(&q, &-q) < 1e-15);
//! ```
//!
//! What is here ([maths §1](crate::maths#kinematic-map)):
//! - the kinematic map $\chi(Q) = M(Q)/|Q|^2$ ([`chi`]), its quadratic numerator
//!   $M$ ([`chi_numerator`]), its polarisation ([`chi_bilinear`]) and the closed-form
//!   derivative $D\chi_Q\[V\]$ ([`chi_derivative`]);
//! - velocity quaternions and angular velocities, fixed frame $U = \tfrac12\omega Q$ and
//!   body frame $U = \tfrac12 Q\omega$ ([`velocity_from_fixed`], [`velocity_from_body`],
//!   [`angular_velocity_fixed`], [`angular_velocity_body`]);
//! - the angle between two rotations ([`rotation_angle`]) and the split of a one-sided
//!   derivative at a junction ([`split_tangent`]);
//! - sign alignment of a sequence of rotations ([`align_signs`]);
//! - polynomial quaternion curves: [`QuatPoly`], the poly crate's polynomial with
//!   quaternion coefficients;
//! - determinants of four quaternions as the columns of a $4\times4$ matrix, fast
//!   ([`det4`]) and accurate to a few units in the last place even under heavy
//!   cancellation ([`det4_accurate`], [`ColumnMinors`]).

#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod align;
mod det;
mod kinematic;
mod rotation;
mod velocity;

pub use align::align_signs;
pub use det::{Accurate, ColumnMinors, Fast, MinorArithmetic, det4, det4_accurate};
pub use kinematic::{chi, chi_bilinear, chi_derivative, chi_numerator};
pub use rotation::{REST_SPEED, TangentSplit, rotation_angle, split_tangent};
pub use velocity::{
    angular_velocity_body, angular_velocity_fixed, velocity_from_body, velocity_from_fixed,
};

/// Re-export of the quaternion types every function here works with.
pub use nalgebra::{Quaternion, UnitQuaternion};

/// A polynomial quaternion curve $q(t) = \sum_{k<C} a_k t^k$ with `C` coefficients (the
/// cubic of a spherical spline segment is a `QuatPoly<4>`): evaluation, derivatives and
/// $|q|^2$ ([`Poly::norm_squared`](rational_motion_poly::Poly::norm_squared)) are the poly
/// crate's.
pub type QuatPoly<const C: usize> = rational_motion_poly::Poly<C, Quaternion<f64>>;

#[doc = include_str!("../maths.md")]
pub mod maths {}

/// The crate README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

//! Quaternion algebra for rational spline motions, built on
//! [`nalgebra::Quaternion`] (scalar first: $Q = q_0 + q_1 i + q_2 j + q_3 k$).
//!
//! ```
//! use nalgebra::{Quaternion, UnitQuaternion, Vector3};
//! use rational_motion_quat::{chi, chi_derivative, velocity_from_fixed, angular_velocity_fixed};
//!
//! // χ(Q) is the rotation of Q, whatever its length (SPEC §1).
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
//! ```
//!
//! What is here:
//! - the kinematic map $\chi(Q) = M(Q)/|Q|^2$ ([`chi`]), its quadratic numerator
//!   $M$ ([`chi_numerator`]) and the closed-form derivative $D\chi_Q\[V\]$
//!   ([`chi_derivative`]);
//! - velocity quaternions and angular velocities, fixed frame $U = \tfrac12\omega Q$ and
//!   body frame $U = \tfrac12 Q\omega$ ([`velocity_from_fixed`], [`velocity_from_body`],
//!   [`angular_velocity_fixed`], [`angular_velocity_body`]);
//! - sign alignment of a sequence of rotations ([`align_signs`]);
//! - polynomial quaternion curves of any degree ([`QuatPoly`]);
//! - determinants of four quaternions as the columns of a $4\times4$ matrix, fast
//!   ([`det4`]) and accurate to a few units in the last place even under heavy
//!   cancellation ([`det4_accurate`], [`ColumnMinors`]).
//!
//! The mathematics is the project's `SPEC.md` §1 (the kinematic map and velocity
//! quaternions) and §4 (the determinants of the existence theorem).

mod align;
mod det;
mod error;
mod kinematic;
mod poly;
mod velocity;

pub use align::{align_rotation_signs, align_signs};
pub use det::{
    Accurate, ColumnMinors, DoubleDouble, Fast, MinorArithmetic, SplitDoubleDouble, det4,
    det4_accurate,
};
pub use error::QuatError;
pub use kinematic::{chi, chi_bilinear, chi_derivative, chi_numerator};
pub use poly::QuatPoly;
pub use velocity::{
    angular_velocity_body, angular_velocity_fixed, velocity_from_body, velocity_from_fixed,
};

/// Re-export of the quaternion type every function here works with.
pub use nalgebra::{Quaternion, UnitQuaternion};

/// The crate README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

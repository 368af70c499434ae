use nalgebra::{Quaternion, Vector3};
use std::ops::{Add, Mul, Neg, Sub};

/// What a polynomial coefficient must support: a real vector space with a zero.
///
/// Implemented for `f64`, [`Vector3<f64>`] (curves in ℝ³) and [`Quaternion<f64>`]
/// (quaternion curves), so one [`Poly`](crate::Poly) type and one set of Bernstein
/// conversions serve all three.
pub trait Coefficient:
    Copy
    + std::fmt::Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
{
    /// The additive identity.
    fn zero() -> Self;
}

impl Coefficient for f64 {
    #[inline]
    fn zero() -> Self {
        0.0
    }
}

impl Coefficient for Vector3<f64> {
    #[inline]
    fn zero() -> Self {
        Vector3::zeros()
    }
}

impl Coefficient for Quaternion<f64> {
    #[inline]
    fn zero() -> Self {
        Quaternion::new(0.0, 0.0, 0.0, 0.0)
    }
}

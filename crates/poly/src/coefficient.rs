//! What a polynomial's coefficients may be: scalars, vectors of ℝ³, quaternions.

use nalgebra::{Quaternion, Vector3, Vector4};
use std::ops::{Add, Mul, Neg, Sub};

/// What a polynomial coefficient must support: a real vector space with a zero, and a
/// finiteness test.
///
/// Implemented for `f64`, [`Vector3<f64>`] (curves in ℝ³), [`Quaternion<f64>`]
/// (quaternion curves) and [`Vector4<f64>`] (the homogeneous points $(\omega P, \omega)$ of
/// rational curves), so one [`Poly`](crate::Poly) type, one set of Bernstein conversions,
/// one de Casteljau algorithm and one stencil serve all of them.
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

    /// Whether every component is finite (neither NaN nor infinite): the project's one
    /// finiteness test, used wherever input or output is checked.
    fn is_finite(&self) -> bool;
}

/// A coefficient space with the Euclidean inner product: what the squared norm
/// $|p(t)|^2$ of a curve needs ([`Poly::norm_squared`](crate::Poly::norm_squared)).
pub trait InnerProduct: Coefficient {
    /// $a \cdot b$.
    fn dot(&self, other: &Self) -> f64;

    /// $|a|^2$.
    #[inline]
    fn norm_squared(&self) -> f64 {
        self.dot(self)
    }
}

impl Coefficient for f64 {
    #[inline]
    fn zero() -> Self {
        0.0
    }
    #[inline]
    fn is_finite(&self) -> bool {
        f64::is_finite(*self)
    }
}

impl InnerProduct for f64 {
    #[inline]
    fn dot(&self, other: &Self) -> f64 {
        self * other
    }
}

impl Coefficient for Vector3<f64> {
    #[inline]
    fn zero() -> Self {
        Vector3::zeros()
    }
    #[inline]
    fn is_finite(&self) -> bool {
        self.iter().all(|x| x.is_finite())
    }
}

impl InnerProduct for Vector3<f64> {
    #[inline]
    fn dot(&self, other: &Self) -> f64 {
        Vector3::dot(self, other)
    }
    #[inline]
    fn norm_squared(&self) -> f64 {
        Vector3::norm_squared(self)
    }
}

impl Coefficient for Quaternion<f64> {
    #[inline]
    fn zero() -> Self {
        Quaternion::new(0.0, 0.0, 0.0, 0.0)
    }
    #[inline]
    fn is_finite(&self) -> bool {
        self.coords.iter().all(|x| x.is_finite())
    }
}

impl InnerProduct for Quaternion<f64> {
    #[inline]
    fn dot(&self, other: &Self) -> f64 {
        Quaternion::dot(self, other)
    }
    #[inline]
    fn norm_squared(&self) -> f64 {
        Quaternion::norm_squared(self)
    }
}

impl Coefficient for Vector4<f64> {
    #[inline]
    fn zero() -> Self {
        Vector4::zeros()
    }
    #[inline]
    fn is_finite(&self) -> bool {
        self.iter().all(|x| x.is_finite())
    }
}

/// Whether every item of a slice is finite ([`Coefficient::is_finite`]).
pub fn all_finite<T: Coefficient>(items: &[T]) -> bool {
    items.iter().all(Coefficient::is_finite)
}

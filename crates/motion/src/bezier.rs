//! Exact export: the rational Bézier form of degree six of a body point's path, and the
//! control quaternions of the cubic.

use crate::{Error, RationalMotion};
use nalgebra::{Quaternion, Vector3};
use rational_motion_poly::{Poly, Poly3, to_bernstein};
use rational_motion_quat::chi_bilinear;

/// A rational Bézier curve of degree six on $\[0, 1\]$:
/// $p(t) = \dfrac{\sum_j \omega_j P_j B_j^6(t)}{\sum_j \omega_j B_j^6(t)}$.
/// Its weights are the Bernstein coefficients of $r = |q|^2$; as a NURBS it is one span
/// with the knot vector $(0^7, 1^7)$.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RationalBezier {
    /// Control points $P_0, \dots, P_6$.
    pub control_points: [Vector3<f64>; 7],
    /// Weights $\omega_0, \dots, \omega_6$ (positive).
    pub weights: [f64; 7],
}

impl RationalBezier {
    /// Evaluates the curve by the rational de Casteljau algorithm (on homogeneous
    /// coordinates), the numerically stable way a CAD system would.
    pub fn eval(&self, t: f64) -> Vector3<f64> {
        let mut h: [(Vector3<f64>, f64); 7] =
            std::array::from_fn(|j| (self.control_points[j] * self.weights[j], self.weights[j]));
        for level in (1..7).rev() {
            for j in 0..level {
                h[j] = (
                    h[j].0 * (1.0 - t) + h[j + 1].0 * t,
                    h[j].1 * (1.0 - t) + h[j + 1].1 * t,
                );
            }
        }
        h[0].0 / h[0].1
    }
}

impl RationalMotion {
    /// The rational Bézier form of degree six of the path of the body point `p` on
    /// `segment`: numerator $w(t) + M(q(t))\,\hat p$, denominator $r(t) = |q(t)|^2$, both
    /// converted to the Bernstein basis exactly (up to rounding).
    ///
    /// # Errors
    /// [`Error::SegmentOutOfRange`], and [`Error::NonPositiveWeight`] if a Bernstein
    /// coefficient of $r$ is not positive (possible in principle, since $r > 0$ does not
    /// force positive coefficients; not seen on admissible data).
    pub fn bezier(&self, segment: usize, p: &Vector3<f64>) -> Result<RationalBezier, Error> {
        let seg = self
            .segments()
            .get(segment)
            .ok_or(Error::SegmentOutOfRange {
                segment,
                segments: self.segment_count(),
            })?;
        let a = &seg.q.coeffs;
        let mut numerator = seg.w;
        for j in 0..4 {
            for k in 0..4 {
                numerator.coeffs[j + k] += chi_bilinear(&a[j], &a[k]) * p;
            }
        }
        let r = Poly::new(seg.q.norm_squared::<7>());
        let weights = to_bernstein(&r);
        let homogeneous = to_bernstein::<7, Vector3<f64>>(&Poly3::new(numerator.coeffs));
        let mut control_points = [Vector3::zeros(); 7];
        for j in 0..7 {
            if !(weights[j] > 0.0) {
                return Err(Error::NonPositiveWeight {
                    segment,
                    index: j,
                    weight: weights[j],
                });
            }
            control_points[j] = homogeneous[j] / weights[j];
        }
        Ok(RationalBezier {
            control_points,
            weights,
        })
    }

    /// The Bézier control quaternions of the cubic on `segment` (its Bernstein
    /// coefficients): $q(t) = \sum_j b_j B_j^3(t)$.
    ///
    /// # Errors
    /// [`Error::SegmentOutOfRange`].
    pub fn control_quaternions(&self, segment: usize) -> Result<[Quaternion<f64>; 4], Error> {
        let seg = self
            .segments()
            .get(segment)
            .ok_or(Error::SegmentOutOfRange {
                segment,
                segments: self.segment_count(),
            })?;
        Ok(to_bernstein(&Poly::new(seg.q.coeffs)))
    }
}

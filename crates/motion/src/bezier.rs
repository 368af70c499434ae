//! Exact export: the rational Bézier form of degree six of a body point's path, and the
//! control quaternions of the cubic ([maths §8](crate::maths#bezier)).

use crate::{Error, MotionSegment, RationalMotion};
use nalgebra::{Point3, Quaternion, Vector3};
use rational_motion_poly::to_bernstein;
use rational_motion_quat::chi_bilinear;

/// A rational Bézier curve of degree six on $\[0, 1\]$:
/// $p(t) = \dfrac{\sum_j \omega_j P_j B_j^6(t)}{\sum_j \omega_j B_j^6(t)}$.
/// Its weights are the Bernstein coefficients of $r = |q|^2$; as a NURBS it is one span
/// with the knot vector $(0^7, 1^7)$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RationalBezier {
    /// Control points $P_0, \dots, P_6$.
    pub control_points: [Point3<f64>; 7],
    /// Weights $\omega_0, \dots, \omega_6$ (positive).
    pub weights: [f64; 7],
}

impl RationalBezier {
    /// Evaluates the curve by the rational de Casteljau algorithm (on homogeneous
    /// coordinates), the numerically stable way a CAD system would.
    pub fn eval(&self, t: f64) -> Point3<f64> {
        let mut h: [(Vector3<f64>, f64); 7] = std::array::from_fn(|j| {
            (
                self.control_points[j].coords * self.weights[j],
                self.weights[j],
            )
        });
        for level in (1..7).rev() {
            for j in 0..level {
                h[j] = (
                    h[j].0 * (1.0 - t) + h[j + 1].0 * t,
                    h[j].1 * (1.0 - t) + h[j + 1].1 * t,
                );
            }
        }
        Point3::from(h[0].0 / h[0].1)
    }
}

impl RationalMotion {
    /// The rational Bézier form of degree six of the path of the body point `p` on
    /// `segment`: numerator $w(t) + M(q(t))\,\hat p$, denominator $r(t) = |q(t)|^2$, both
    /// converted to the Bernstein basis exactly (up to rounding).
    ///
    /// # Errors
    /// [`Error::SegmentOutOfRange`], and [`Error::NonPositiveWeight`] if a Bernstein
    /// coefficient of $r$ is not positive: $r > 0$ on the segment does not force positive
    /// coefficients, and fits with rotations of one to three radians per key do show them.
    pub fn bezier(
        &self,
        segment: usize,
        p: impl Into<Point3<f64>>,
    ) -> Result<RationalBezier, Error> {
        let seg = self.segment(segment)?;
        let p = p.into().coords;
        let a = &seg.q().coeffs;
        let mut numerator = *seg.w();
        for j in 0..4 {
            for k in 0..4 {
                numerator.coeffs[j + k] += chi_bilinear(&a[j], &a[k]) * p;
            }
        }
        let weights = to_bernstein(seg.r());
        let homogeneous = to_bernstein(&numerator);
        let mut control_points = [Point3::origin(); 7];
        for j in 0..7 {
            if !(weights[j] > 0.0) {
                return Err(Error::NonPositiveWeight {
                    segment,
                    index: j,
                    weight: weights[j],
                });
            }
            control_points[j] = Point3::from(homogeneous[j] / weights[j]);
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
        Ok(to_bernstein(self.segment(segment)?.q()))
    }

    /// The segment of that index, or the error naming it.
    fn segment(&self, segment: usize) -> Result<&MotionSegment, Error> {
        self.segments()
            .get(segment)
            .ok_or(Error::SegmentOutOfRange {
                segment,
                segments: self.segment_count(),
            })
    }
}

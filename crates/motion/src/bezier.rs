//! Exact export: the rational Bézier form of degree six of a body point's path, and the
//! control quaternions of the cubic ([maths §8](crate::maths#bezier)).

use crate::{Error, MotionSegment, RationalMotion};
use nalgebra::{Point3, Quaternion, Vector4};
#[cfg(feature = "cad")]
use rational_motion_nurbs::{BezierPiece, WeightsNotPositive, positive_pieces};
use rational_motion_poly::{RationalBezier, bernstein_product, to_bernstein};
use rational_motion_quat::chi_bilinear;

impl RationalMotion {
    /// The rational Bézier form of degree six of the path of the body point `p` on
    /// `segment`: numerator $w(t) + M(q(t))\,\hat p$, denominator $r(t) = |q(t)|^2$, both
    /// converted to the Bernstein basis exactly (up to rounding).
    ///
    /// # Errors
    /// [`Error::SegmentOutOfRange`], and [`Error::NonPositiveWeight`] if a Bernstein
    /// coefficient of $r$ is not positive: $r > 0$ on the segment does not force positive
    /// coefficients, and fits with rotations of one to three radians per key do show them
    /// ([`RationalMotion::bezier_pieces`] splits such segments).
    pub fn bezier(
        &self,
        segment: usize,
        p: impl Into<Point3<f64>>,
    ) -> Result<RationalBezier, Error> {
        let h = self.homogeneous_bezier(segment, &p.into())?;
        if let Some(index) = h.iter().position(|x| !(x.w > 0.0)) {
            return Err(Error::NonPositiveWeight {
                segment,
                index,
                weight: h[index].w,
            });
        }
        Ok(RationalBezier::from_homogeneous(&h))
    }

    /// The homogeneous Bernstein control points $(\omega_j P_j, \omega_j)$ of the path of
    /// `p` on `segment` (no positivity required).
    pub(crate) fn homogeneous_bezier(
        &self,
        segment: usize,
        p: &Point3<f64>,
    ) -> Result<[Vector4<f64>; 7], Error> {
        let seg = self.segment(segment)?;
        // the rotational part M(q) p̂ and r = |q|² as products in the Bernstein basis of the
        // control quaternions b_j (well conditioned where q is small against its
        // coefficients); w converted to the Bernstein basis (maths §8)
        let b = to_bernstein(seg.q());
        // one product for the rotational part and the weight: (M(b_j, b_k) p̂, b_j·b_k)
        let rotational_and_weights: [Vector4<f64>; 7] = bernstein_product(&b, &b, |bj, bk| {
            let m = chi_bilinear(bj, bk) * p.coords;
            Vector4::new(m.x, m.y, m.z, bj.coords.dot(&bk.coords))
        });
        let w = to_bernstein(seg.w());
        Ok(std::array::from_fn(|j| {
            let h = rotational_and_weights[j];
            Vector4::new(w[j].x + h.x, w[j].y + h.y, w[j].z + h.z, h.w)
        }))
    }

    /// The path of the body point `p` on `segment` as rational Bézier pieces of degree six
    /// with positive weights: the segment itself when the Bernstein coefficients of
    /// $r = |q|^2$ are positive, otherwise halves, quarters, … (de Casteljau on the
    /// homogeneous points) until every piece's are ([maths §8b](crate::maths#nurbs-export):
    /// a polynomial positive on $\[0, 1\]$ has positive coefficients after enough
    /// subdivision; [`positive_pieces`]). Feature `cad`.
    ///
    /// # Errors
    /// [`Error::SegmentOutOfRange`], and [`Error::NonPositiveWeight`] if
    /// [`MAX_SPLIT_DEPTH`](crate::MAX_SPLIT_DEPTH) halvings do not make the weights positive ($r$ nearly vanishes:
    /// not a motion this crate writes).
    #[cfg(feature = "cad")]
    pub fn bezier_pieces(
        &self,
        segment: usize,
        p: impl Into<Point3<f64>>,
    ) -> Result<Vec<BezierPiece>, Error> {
        let h = self.homogeneous_bezier(segment, &p.into())?;
        positive_pieces(segment, &h).map_err(|WeightsNotPositive { index, weight }| {
            Error::NonPositiveWeight {
                segment,
                index,
                weight,
            }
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

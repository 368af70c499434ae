//! Exact export: the rational Bézier form of degree six of a body point's path, and the
//! control quaternions of the cubic ([maths §8](crate::maths#bezier)).

use crate::{Error, MotionSegment, RationalMotion};
use nalgebra::{Point3, Quaternion, Vector3, Vector4};
use rational_motion_poly::nurbs::split_bezier;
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
        let piece = BezierPiece {
            segment,
            t: [0.0, 1.0],
            homogeneous: h.to_vec(),
        };
        Ok(piece.curve())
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
        let mut rotational = [Vector3::zeros(); 7];
        let mut weights = [0.0; 7];
        for (j, bj) in b.iter().enumerate() {
            for (k, bk) in b.iter().enumerate() {
                let f = BINOMIAL3[j] * BINOMIAL3[k] / BINOMIAL6[j + k];
                rotational[j + k] += chi_bilinear(bj, bk) * p.coords * f;
                weights[j + k] += bj.coords.dot(&bk.coords) * f;
            }
        }
        let w = to_bernstein(seg.w());
        let homogeneous: [Vector3<f64>; 7] = std::array::from_fn(|i| w[i] + rotational[i]);
        Ok(std::array::from_fn(|j| {
            Vector4::new(
                homogeneous[j].x,
                homogeneous[j].y,
                homogeneous[j].z,
                weights[j],
            )
        }))
    }

    /// The path of the body point `p` on `segment` as rational Bézier pieces of degree six
    /// with positive weights: the segment itself when the Bernstein coefficients of
    /// $r = |q|^2$ are positive, otherwise halves, quarters, … (de Casteljau on the
    /// homogeneous points) until every piece's are ([maths §8b](crate::maths#nurbs-export):
    /// a polynomial positive on $\[0, 1\]$ has positive coefficients after enough
    /// subdivision).
    ///
    /// # Errors
    /// [`Error::SegmentOutOfRange`], and [`Error::NonPositiveWeight`] if
    /// [`MAX_SPLIT_DEPTH`] halvings do not make the weights positive ($r$ nearly vanishes:
    /// not a motion this crate writes).
    pub fn bezier_pieces(
        &self,
        segment: usize,
        p: impl Into<Point3<f64>>,
    ) -> Result<Vec<BezierPiece>, Error> {
        let p = p.into();
        let h = self.homogeneous_bezier(segment, &p)?;
        let mut out = Vec::new();
        let mut stack = vec![(h.to_vec(), 0.0, 1.0, 0usize)];
        while let Some((piece, t0, t1, depth)) = stack.pop() {
            let worst = piece
                .iter()
                .enumerate()
                .min_by(|a, b| a.1.w.total_cmp(&b.1.w))
                .map_or((0, 0.0), |(i, x)| (i, x.w));
            if worst.1 > 0.0 {
                out.push(BezierPiece {
                    segment,
                    t: [t0, t1],
                    homogeneous: piece,
                });
                continue;
            }
            if depth >= MAX_SPLIT_DEPTH {
                return Err(Error::NonPositiveWeight {
                    segment,
                    index: worst.0,
                    weight: worst.1,
                });
            }
            let (left, right) = split_bezier(&piece, 0.5);
            let mid = 0.5 * (t0 + t1);
            // right first: the stack pops the left half next, so pieces come out in order
            stack.push((right, mid, t1, depth + 1));
            stack.push((left, t0, mid, depth + 1));
        }
        Ok(out)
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

/// How often [`RationalMotion::bezier_pieces`] may halve a segment: $2^{20}$ pieces is far
/// beyond any fit (large-rotation fits of three radians per key need one or two halvings).
pub const MAX_SPLIT_DEPTH: usize = 20;

/// A piece of a segment's body-point path: a rational Bézier curve of degree six with
/// positive weights, on the segment's parameter interval `t`.
#[derive(Debug, Clone, PartialEq)]
pub struct BezierPiece {
    /// The segment it belongs to.
    pub segment: usize,
    /// Its interval $[t_0, t_1] \subseteq [0, 1]$ of the segment's parameter (the piece's
    /// own parameter $s \in [0, 1]$ is $t = t_0 + s\,(t_1 - t_0)$).
    pub t: [f64; 2],
    /// The homogeneous control points $(\omega_j P_j, \omega_j)$, $\omega_j > 0$.
    pub homogeneous: Vec<Vector4<f64>>,
}

impl BezierPiece {
    /// The piece as a rational Bézier curve (control points and weights).
    pub fn curve(&self) -> RationalBezier {
        let h = &self.homogeneous;
        RationalBezier {
            control_points: std::array::from_fn(|j| {
                Point3::new(h[j].x / h[j].w, h[j].y / h[j].w, h[j].z / h[j].w)
            }),
            weights: std::array::from_fn(|j| h[j].w),
        }
    }
}

/// $\binom{3}{j}$ and $\binom{6}{i}$: the product of Bernstein bases
/// $B^3_j B^3_k = \binom{3}{j}\binom{3}{k}/\binom{6}{j+k}\, B^6_{j+k}$.
const BINOMIAL3: [f64; 4] = [1.0, 3.0, 3.0, 1.0];
const BINOMIAL6: [f64; 7] = [1.0, 6.0, 15.0, 20.0, 15.0, 6.0, 1.0];

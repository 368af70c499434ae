//! One NURBS per body point: a body point's whole path as one clamped rational B-spline
//! of degree six, with the continuity at each knot stated
//! ([maths §8b](crate::maths#nurbs-export)).
//!
//! Each segment's path is a rational Bézier curve whose weights are the Bernstein
//! coefficients of $r = |q|^2$; segments whose coefficients are not all positive are
//! halved until they are ([`positive_pieces`](crate::positive_pieces)). The pieces are joined by
//! [`join_beziers`]: where the path is $G^1$, a Möbius reparametrisation, a weight scale
//! and the knot spacing make the homogeneous curve $C^1$ when that is possible, and the
//! knot then has multiplicity five, which CAD systems read as $C^1$.

use crate::{
    BezierPiece, Joined, JoinedKnot, KnotContinuity, PieceMap, RationalBSpline, join_beziers,
};
use nalgebra::Point3;
use rational_motion_poly::PolyError;

/// A body point's path as one rational B-spline, with where each motion segment sits in
/// it and how it continues at each knot.
#[derive(Debug, Clone, PartialEq)]
pub struct PathNurbs {
    point: Point3<f64>,
    curve: RationalBSpline,
    joints: Vec<NurbsKnot>,
    pieces: Vec<NurbsPiece>,
}

/// An interior knot of a [`PathNurbs`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NurbsKnot {
    /// The knot value in the curve's parameter.
    pub knot: f64,
    /// The motion's parameter there.
    pub motion_u: f64,
    /// Whether it is a junction of two motion segments (`false`: a split of one segment
    /// made to keep the weights positive).
    pub junction: bool,
    /// The continuity achieved there.
    pub continuity: KnotContinuity,
    /// The angle between the one-sided tangents (radians).
    pub tangent_angle: f64,
}

/// One span of a [`PathNurbs`]: a motion segment or a part of one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NurbsPiece {
    /// The motion segment.
    pub segment: usize,
    /// Its interval of the segment's parameter $t$.
    pub t: [f64; 2],
    /// Its knot span and Möbius factor.
    pub map: PieceMap,
}

impl PathNurbs {
    /// The body point whose path this is.
    pub fn point(&self) -> Point3<f64> {
        self.point
    }

    /// The curve.
    pub fn curve(&self) -> &RationalBSpline {
        &self.curve
    }

    /// The interior knots, in order, with their continuity.
    pub fn knots(&self) -> &[NurbsKnot] {
        &self.joints
    }

    /// The spans, in order.
    pub fn pieces(&self) -> &[NurbsPiece] {
        &self.pieces
    }

    /// How many segments were split to keep the weights positive, and into how many
    /// pieces in all.
    pub fn splits(&self) -> (usize, usize) {
        let mut split = 0;
        let mut k = 0;
        while k < self.pieces.len() {
            let n = self.pieces[k..]
                .iter()
                .take_while(|p| p.segment == self.pieces[k].segment)
                .count();
            if n > 1 {
                split += 1;
            }
            k += n;
        }
        (split, self.pieces.len())
    }

    /// The curve parameter at the motion's parameter `u` (clamped to the motion's range):
    /// the curve's point there is the body point at `u`.
    pub fn curve_parameter(&self, u: f64) -> f64 {
        let n = self.pieces.last().map_or(0, |p| p.segment + 1);
        let u = u.clamp(0.0, n as f64);
        let segment = (u.floor() as usize).min(n.saturating_sub(1));
        let t = u - segment as f64;
        let piece = self
            .pieces
            .iter()
            .find(|p| p.segment == segment && t <= p.t[1])
            .or(self.pieces.last());
        piece.map_or(0.0, |p| {
            let s = (t - p.t[0]) / (p.t[1] - p.t[0]);
            p.map.curve_parameter(s.clamp(0.0, 1.0))
        })
    }

    /// The worst continuity over the junctions of motion segments (splits are $C^1$ by
    /// construction): `None` for a single segment.
    pub fn worst_junction(&self) -> Option<KnotContinuity> {
        let rank = |c: KnotContinuity| match c {
            KnotContinuity::C1 => 2,
            KnotContinuity::G1 => 1,
            _ => 0,
        };
        self.joints
            .iter()
            .filter(|j| j.junction)
            .map(|j| j.continuity)
            .min_by_key(|c| rank(*c))
    }
}

impl PathNurbs {
    /// The path of the body point `point` from its rational Bézier pieces with positive
    /// weights, in the order of the motion ([`positive_pieces`](crate::positive_pieces) of
    /// each segment, one after the other), joined by [`join_beziers`].
    ///
    /// # Errors
    /// [`PolyError::InvalidSpline`] if the pieces do not form a curve (none given, or
    /// control points that are not finite once joined: a point too far out).
    pub fn join(point: Point3<f64>, beziers: &[BezierPiece]) -> Result<Self, PolyError> {
        let Joined {
            curve,
            knots: joined,
            maps,
        } = join_beziers(beziers)?;
        let pieces: Vec<NurbsPiece> = beziers
            .iter()
            .zip(&maps)
            .map(|(b, m)| NurbsPiece {
                segment: b.segment,
                t: b.t,
                map: *m,
            })
            .collect();
        let joints = joined
            .iter()
            .zip(pieces.windows(2))
            .map(|(j, w): (&JoinedKnot, &[NurbsPiece])| NurbsKnot {
                knot: j.knot,
                motion_u: w[1].segment as f64 + w[1].t[0],
                junction: w[0].segment != w[1].segment,
                continuity: j.continuity,
                tangent_angle: j.tangent_angle,
            })
            .collect();
        Ok(Self {
            point,
            curve,
            joints,
            pieces,
        })
    }
}

//! Body-point paths of rational motions as the curves CAD systems take: rational Bézier
//! pieces with positive weights, one clamped rational B-spline (NURBS) of degree six per
//! body point with the continuity at each knot stated, resampling by arc length, and the
//! STEP and IGES writers ([maths §8b](crate::maths#nurbs-export)). The facade
//! [rational-motion](https://docs.rs/rational-motion) re-exports it as
//! `rational_motion::nurbs` behind its `cad` feature and builds the pieces of a fitted
//! motion (`RationalMotion::nurbs`); this crate needs only the homogeneous Bernstein control
//! points of each segment's path.
//!
//! ```
//! use rational_motion_nurbs::nalgebra::{Point3, Vector4};
//! use rational_motion_nurbs::{KnotContinuity, PathNurbs, positive_pieces};
//! use rational_motion_nurbs::poly::{RationalBezier, bernstein_split};
//!
//! // one rational Bézier curve of degree six, given by its homogeneous control points
//! // (ωP, ω), split in two: the joined NURBS is the same curve, C¹ at the knot
//! let h: [Vector4<f64>; 7] = std::array::from_fn(|j| {
//!     let (t, w) = (j as f64, 1.0 + 0.1 * j as f64);
//!     Vector4::new(t.cos() * w, t.sin() * w, 0.2 * t * w, w)
//! });
//! let (left, right) = bernstein_split(&h, 0.4);
//! let mut pieces = positive_pieces(0, &left).unwrap();
//! pieces.extend(positive_pieces(1, &right).unwrap());
//! let path = PathNurbs::join(Point3::origin(), &pieces)?;
//! assert_eq!(path.curve().degree(), 6);
//! assert_eq!(path.worst_junction(), Some(KnotContinuity::C1));
//! let whole = RationalBezier::from_homogeneous(&h);
//! let u = path.curve_parameter(1.5); // the middle of the second piece
//! assert!((path.curve().eval(u) - whole.eval(0.4 + 0.5 * 0.6)).norm() < 1e-12);
//! # Ok::<(), rational_motion_nurbs::poly::PolyError>(())
//! ```
//!
//! - [`positive_pieces`] halves a segment's path until every piece's weights are positive
//!   ([`BezierPiece`], [`MAX_SPLIT_DEPTH`]);
//! - [`RationalBSpline`]: a clamped rational B-spline (de Boor evaluation, Boehm's knot
//!   insertion) with private, checked fields; [`join_beziers`] joins pieces into one with a
//!   Möbius reparametrisation and weight scale per piece ([`PieceMap`]), reporting each
//!   knot's [`KnotContinuity`];
//! - [`PathNurbs`]: a body point's whole path, with where each motion segment sits in it;
//! - [`equal_arc_length`]: parameters at equal arc length along a curve given by its speed;
//! - [`cad`]: STEP (ISO 10303-21, AP214) and IGES 5.3 files of paths.

#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub use nalgebra;
pub use rational_motion_poly as poly;

mod arclength;
mod bspline;
pub mod cad;
mod path;
mod pieces;

pub use arclength::{ArcLengthError, ArcLengthSteps, equal_arc_length};
pub use bspline::{Joined, JoinedKnot, KnotContinuity, PieceMap, RationalBSpline, join_beziers};
pub use path::{NurbsKnot, NurbsPiece, PathNurbs};
pub use pieces::{BezierPiece, MAX_SPLIT_DEPTH, WeightsNotPositive, positive_pieces};

#[doc = include_str!("../maths.md")]
pub mod maths {}

/// The crate README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

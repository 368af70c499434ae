//! **rational-motion**: smooth rigid-body motions through given positions, as exact
//! rational motions. $G^1$ Hermite interpolation by rational spline motions of degree six:
//! the rotation is a cubic quaternion spline $q$ mapped through the kinematic map $\chi$,
//! the translation is $c = w/r$ with $r = |q|^2$, and the free tangent lengths are chosen
//! by minimising a stretch/bend energy. Every point of the moving body travels on a
//! rational curve of degree six — a NURBS a CAD system takes as is — and the
//! parametrisation is chosen automatically. The mathematics is in [`maths`].
//!
//! ```
//! use rational_motion::nalgebra::{UnitQuaternion, Vector3};
//! use rational_motion::{fit, FitOptions, HermiteData, Position};
//!
//! // Five waypoints (poses only: velocities and tangents are estimated).
//! let poses = [
//!     (Vector3::new(0.0, 0.0, 0.0), 0.0),
//!     (Vector3::new(1.0, 0.4, 0.1), 0.3),
//!     (Vector3::new(2.0, 1.2, 0.1), 0.7),
//!     (Vector3::new(2.6, 2.2, 0.3), 1.0),
//!     (Vector3::new(3.0, 3.4, 0.2), 1.2),
//! ];
//! let positions: Vec<Position> = poses
//!     .iter()
//!     .map(|(c, a)| Position::new(*c, UnitQuaternion::from_euler_angles(0.2 * a, 0.1 * a, *a)))
//!     .collect();
//! let data = HermiteData::new(&positions)?;
//! let motion = fit(&data, &FitOptions::DEFAULT)?;
//!
//! assert_eq!(motion.segment_count(), 4); // five positions, a segment per interval: u ∈ [0, 4]
//! let pose = motion.pose(0.0)?;
//! assert!((pose.translation.vector - poses[0].0).norm() < 1e-12);
//! // every body point moves on a rational curve of degree six: here its Bézier form
//! let corner = [0.1, 0.05, 0.02];
//! let bezier = motion.bezier(1, corner)?;
//! assert!((bezier.eval(0.3) - motion.point(1.3, corner)?).norm() < 1e-12);
//! # Ok::<(), rational_motion::Error>(())
//! ```
//!
//! # Layers
//!
//! This crate composes the layers below it, each re-exported as a module:
//! [`poly`] (polynomials, rational curves, Hermite bases, quadrature, double-double),
//! [`quat`] (quaternion algebra), [`spherical`] (the cubic quaternion spline,
//! [maths §4](crate::maths#spherical-part)) and [`translation`] (the energy minimiser,
//! [maths §5](crate::maths#translational-part)), with the `cad` feature `nurbs` (body-point
//! paths as CAD curves: one NURBS per point, the STEP and IGES writers), and [`nalgebra`],
//! whose types the API takes and returns. On top of them:
//!
//! - [`Position`] and [`HermiteData`]: input positions (centre, rotation, optional velocity
//!   data and tangent), validated once;
//! - [`fit`] with [`FitOptions`] (the [`Layout`], the [`Method`] with its β or coupling, δ,
//!   the mode);
//! - [`RationalMotion`]: poses ([`RationalMotion::pose`]), body-point paths, velocities,
//!   batch sampling into a buffer, per-segment [`SegmentDiagnostics`], G¹ diagnostics at
//!   every junction ([`RationalMotion::junctions`]) and the exact rational Bézier export
//!   ([`RationalMotion::bezier`]; with `cad` one NURBS per body point, `RationalMotion::nurbs`);
//! - with the `serde` feature, the JSON input and the versioned motion file
//!   ([`format`](mod@format)).
//!
//! # Parameter and knots
//!
//! A motion of $N$ segments runs on $u \in \[0, N\]$, in one of two layouts
//! ([`RationalMotion::layout`]): in the key layout ([maths §12](crate::maths#key-spline)),
//! the default for pose-only, partial and recorded data, $n \ge 2$ positions give
//! $N = n - 1$ segments and position $\ell$ lies at $u = \ell$; in the source's triple
//! layout $2N + 1$ positions give $N$ segments, segment $k$ (0-based) interpolating positions
//! $2k, 2k+1, 2k+2$ at $u = k$, $k + t_2^{(k)}$, $k + 1$. [`RationalMotion::key_parameters`]
//! gives every position's $u$ in either. An integer $u = k \ge 1$ is evaluated as the end of
//! segment $k - 1$.

#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub use nalgebra;
/// The source's worked example: its curves and the reference values of every method
/// (feature `example`).
#[cfg(feature = "example")]
pub use rational_motion_example as example;
pub use rational_motion_poly as poly;
pub use rational_motion_quat as quat;
pub use rational_motion_spherical as spherical;
pub use rational_motion_time as time;
pub use rational_motion_translation as translation;

pub use rational_motion_spherical::{Mode, Velocity};
pub use rational_motion_translation::{Coupling, Energy, FitOptions, Frame, Layout, Method};

pub mod approximate;
mod batch;
mod bezier;
mod diagnostics;
mod error;
mod fit;
#[cfg(feature = "serde")]
pub mod format;
mod input;
mod motion;
#[cfg(feature = "cad")]
mod paths;
mod plausibility;

pub use diagnostics::{JunctionDiagnostics, KeyDiagnostics, SegmentDiagnostics};
pub use error::Error;
pub use fit::{FitInfo, fit};
pub use input::{HermiteData, KeyTimes, Position};
pub use motion::{
    KeyNodes, MAX_PIECES, MotionSegment, PIECE_DEVIATION, PIECE_TARGET, RationalMotion, State,
    box_corners,
};
pub use plausibility::Warning;
/// Body-point paths as CAD curves: Bézier pieces with positive weights, one NURBS per body
/// point, arc-length resampling and the STEP and IGES writers (feature `cad`).
#[cfg(feature = "cad")]
pub use rational_motion_nurbs as nurbs;
/// STEP (ISO 10303-21, AP214) and IGES 5.3 files of body-point paths (feature `cad`).
#[cfg(feature = "cad")]
pub use rational_motion_nurbs::cad;
#[cfg(feature = "cad")]
pub use rational_motion_nurbs::{BezierPiece, MAX_SPLIT_DEPTH, NurbsKnot, NurbsPiece, PathNurbs};
pub use rational_motion_poly::RationalBezier;

#[doc = include_str!("../maths.md")]
pub mod maths {}

/// The crate README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

/// The workspace README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
struct WorkspaceReadmeDoctests;

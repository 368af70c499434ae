//! **rational-motion**: smooth rigid-body motions through given positions, as exact
//! rational motions. $G^1$ Hermite interpolation by rational spline motions of degree six:
//! the rotation is a cubic quaternion spline $q$ mapped through the kinematic map $\chi$,
//! the translation is $c = w/r$ with $r = |q|^2$, and the free tangent lengths are chosen
//! by minimising a stretch/bend energy. Every point of the moving body travels on a
//! rational curve of degree six — a NURBS a CAD system takes as is — and the
//! parametrisation is chosen automatically.
//!
//! ```
//! use nalgebra::{UnitQuaternion, Vector3};
//! use rational_motion::{fit, FitOptions, HermiteData, Method, Position};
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
//! let motion = fit(&data, Method::Degree5, &FitOptions::default())?;
//!
//! assert_eq!(motion.segment_count(), 2); // five positions, two segments on u ∈ [0, 2]
//! let pose = motion.pose(0.0)?;
//! assert!((pose.translation.vector - poses[0].0).norm() < 1e-12);
//! // every body point moves on a rational curve of degree six: here its Bézier form
//! let corner = Vector3::new(0.1, 0.05, 0.02);
//! let bezier = motion.bezier(1, &corner)?;
//! assert!((bezier.eval(0.3) - motion.point(1.3, &corner)?).norm() < 1e-12);
//! # Ok::<(), rational_motion::Error>(())
//! ```
//!
//! # Layers
//!
//! The facade re-exports each layer as a module: [`quat`] (quaternion algebra),
//! [`poly`] (polynomials, Hermite bases, quadrature), [`spherical`] (the closed-form
//! cubic quaternion spline, SPEC §4) and [`translation`] (the energy minimiser, SPEC §5).
//! On top of them:
//!
//! - [`Position`] and [`HermiteData`]: input positions (centre, rotation, optional velocity
//!   data and tangent), validated, normalised and sign aligned, with missing derivative
//!   data estimated ([`estimate`]);
//! - [`fit`] with a [`Method`] and [`FitOptions`] (δ, local or coupled β, strictness);
//! - [`RationalMotion`]: poses ([`RationalMotion::pose`]), body-point paths, velocities,
//!   batch sampling into a buffer, per-segment [`SegmentDiagnostics`], G¹ diagnostics at
//!   every junction ([`RationalMotion::junctions`], [`RationalMotion::check`]) and the exact
//!   rational Bézier export ([`RationalMotion::bezier`]);
//! - with the `serde` feature, JSON input and a versioned motion file format
//!   (`format` module);
//! - [`example`]: the SPEC §6 reference example and the `ratmotion demo` report.
//!
//! # Parameter and knots
//!
//! A motion through 2N + 1 positions has N segments on $u \in \[0, N\]$; segment $k$
//! (0-based) interpolates positions $2k, 2k+1, 2k+2$ at $u = k$, $k + t_2^{(k)}$, $k + 1$.
//! An integer $u = k \ge 1$ is evaluated as the end of segment $k - 1$.

pub use rational_motion_poly as poly;
pub use rational_motion_quat as quat;
pub use rational_motion_spherical as spherical;
pub use rational_motion_translation as translation;

pub use rational_motion_spherical::Mode;
pub use rational_motion_translation::{Coupling, Energy, Method};

mod bezier;
mod check;
mod diagnostics;
mod error;
pub mod estimate;
pub mod example;
mod fit;
#[cfg(feature = "serde")]
pub mod format;
mod input;
mod motion;

pub use bezier::RationalBezier;
pub use check::{CheckReport, G1_TOLERANCE, SegmentCheck};
pub use diagnostics::{JunctionDiagnostics, SegmentDiagnostics};
pub use error::{Error, Field};
pub use fit::{FitInfo, FitOptions, fit};
pub use input::{HermiteData, Position, Velocity};
pub use motion::{MotionSegment, RationalMotion, State};

/// The crate README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

/// The workspace README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
struct WorkspaceReadmeDoctests;

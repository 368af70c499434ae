//! JSON files: the input positions and the versioned motion file (feature `serde`).
//!
//! # Input
//!
//! ```json
//! {"positions": [
//!   {"center": [0, 0, 0], "rotation": [1, 0, 0, 0], "tangent": [1, 0, 0], "velocity_quaternion": [0, 0, 0, 0.5]},
//!   {"center": [1, 0, 0], "rotation": [0.92, 0, 0, 0.38], "tangent": [1, 0.2, 0], "angular_velocity": [0, 0, 1]},
//!   ...
//! ]}
//! ```
//!
//! Quaternions are scalar first `[w, x, y, z]` and need not be unit. Per position, give
//! at most one of `velocity_quaternion`, `angular_velocity` (fixed frame) and
//! `angular_velocity_body`; the velocity data and the tangent may each be omitted at every
//! position (they are then estimated), but not at some only. Unknown fields are refused.
//!
//! # Motion file
//!
//! ```json
//! {"format": "rational-motion", "version": 1, "method": "deg5", "coupling": "local",
//!  "delta": 0.5, "flipped": [], "estimated_velocities": false, "estimated_tangents": false,
//!  "segments": [{"q": [[w,x,y,z] × 4], "w": [[x,y,z] × 7], "r": [7 numbers], "diagnostics": {...}}]}
//! ```
//!
//! `q`, `w` and `r` are monomial coefficients in the local parameter $t \in \[0,1\]$ of the
//! cubic $q(t)$, the centre's numerator $w(t)$ and the denominator $r = |q|^2$. Numbers are
//! written in the shortest form that reads back to the same f64, so a motion survives a
//! write and a read exactly. A file of another `format` or `version` is refused.

use crate::{
    Error, FitInfo, MotionSegment, Position, RationalMotion, SegmentDiagnostics, Velocity,
};
use nalgebra::{Quaternion, Vector3};
use rational_motion_poly::{Poly, Poly3};
use rational_motion_quat::QuatPoly;
use rational_motion_translation::{Coupling, Method};
use serde::{Deserialize, Serialize};

/// The `format` tag of motion files.
pub const MOTION_FORMAT: &str = "rational-motion";
/// The motion file version this build writes and reads.
pub const MOTION_VERSION: u32 = 1;

/// Bounds on the coefficients a motion file may hold, so that evaluating the motion (up
/// to second powers of $q$ and quotients by $|q|^2$) cannot overflow.
const MAX_SIZE: f64 = 1e100;
const MIN_SIZE: f64 = 1e-100;

fn json_error(what: &'static str, e: &serde_json::Error) -> Error {
    // serde_json's message ends with " at line L column C"; keep only the reason
    let message = e.to_string();
    let message = match message.rfind(" at line ") {
        Some(i) => message[..i].to_string(),
        None => message,
    };
    Error::Json {
        what,
        message,
        line: e.line(),
        column: e.column(),
    }
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct InputFile {
    positions: Vec<InputPosition>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct InputPosition {
    center: [f64; 3],
    rotation: [f64; 4],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tangent: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    velocity_quaternion: Option<[f64; 4]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    angular_velocity: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    angular_velocity_body: Option<[f64; 3]>,
}

fn quat(q: [f64; 4]) -> Quaternion<f64> {
    Quaternion::new(q[0], q[1], q[2], q[3])
}

fn quat_array(q: &Quaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

/// Reads positions from the input format above.
///
/// # Errors
/// [`Error::Json`] (with line and column) for malformed JSON, wrong shapes and unknown
/// fields; [`Error::ConflictingVelocity`] for several velocity fields on one position.
pub fn positions_from_json(text: &str) -> Result<Vec<Position>, Error> {
    let file: InputFile = serde_json::from_str(text).map_err(|e| json_error("input", &e))?;
    file.positions
        .into_iter()
        .enumerate()
        .map(|(position, p)| {
            let velocity = match (
                p.velocity_quaternion,
                p.angular_velocity,
                p.angular_velocity_body,
            ) {
                (None, None, None) => None,
                (Some(u), None, None) => Some(Velocity::Quaternion(quat(u))),
                (None, Some(w), None) => Some(Velocity::Fixed(Vector3::from(w))),
                (None, None, Some(w)) => Some(Velocity::Body(Vector3::from(w))),
                _ => return Err(Error::ConflictingVelocity { position }),
            };
            Ok(Position {
                center: Vector3::from(p.center),
                rotation: quat(p.rotation),
                velocity,
                tangent: p.tangent.map(Vector3::from),
            })
        })
        .collect()
}

/// Writes positions in the input format (pretty printed).
pub fn positions_to_json(positions: &[Position]) -> String {
    let file = InputFile {
        positions: positions
            .iter()
            .map(|p| {
                let (mut vq, mut w, mut wb) = (None, None, None);
                match p.velocity {
                    Some(Velocity::Quaternion(u)) => vq = Some(quat_array(&u)),
                    Some(Velocity::Fixed(v)) => w = Some([v.x, v.y, v.z]),
                    Some(Velocity::Body(v)) => wb = Some([v.x, v.y, v.z]),
                    None => {}
                }
                InputPosition {
                    center: [p.center.x, p.center.y, p.center.z],
                    rotation: quat_array(&p.rotation),
                    tangent: p.tangent.map(|t| [t.x, t.y, t.z]),
                    velocity_quaternion: vq,
                    angular_velocity: w,
                    angular_velocity_body: wb,
                }
            })
            .collect(),
    };
    // serialising plain arrays of finite or non-finite f64 cannot fail
    serde_json::to_string_pretty(&file).unwrap_or_default()
}

#[derive(Debug, Deserialize)]
struct Header {
    format: Option<String>,
    version: Option<u32>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MotionFile {
    format: String,
    version: u32,
    method: Method,
    coupling: Coupling,
    delta: f64,
    flipped: Vec<usize>,
    estimated_velocities: bool,
    estimated_tangents: bool,
    segments: Vec<SegmentFile>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentFile {
    q: [[f64; 4]; 4],
    w: [[f64; 3]; 7],
    r: [f64; 7],
    diagnostics: SegmentDiagnostics,
}

impl RationalMotion {
    /// The motion as a motion file (pretty-printed JSON, see the module docs).
    pub fn to_json(&self) -> String {
        let info = self.info();
        let file = MotionFile {
            format: MOTION_FORMAT.to_string(),
            version: MOTION_VERSION,
            method: info.method,
            coupling: info.coupling,
            delta: info.delta,
            flipped: info.flipped.clone(),
            estimated_velocities: info.estimated_velocities,
            estimated_tangents: info.estimated_tangents,
            segments: self
                .segments()
                .iter()
                .zip(self.diagnostics())
                .map(|(s, d)| SegmentFile {
                    q: s.q.coeffs.map(|q| quat_array(&q)),
                    w: s.w.coeffs.map(|w| [w.x, w.y, w.z]),
                    r: s.r.coeffs,
                    diagnostics: *d,
                })
                .collect(),
        };
        serde_json::to_string_pretty(&file).unwrap_or_default()
    }

    /// Reads a motion file.
    ///
    /// # Errors
    /// [`Error::Json`] for malformed JSON, wrong shapes or unknown fields;
    /// [`Error::Format`] for another format tag or version; [`Error::InvalidMotion`] for
    /// non-finite or out-of-range coefficients (q within 1e-100 … 1e100, w at most 1e100),
    /// no segments, a cubic whose $|q|^2$ nearly vanishes on its segment (as the solver
    /// refuses), or an `r` that is not $|q|^2$.
    pub fn from_json(text: &str) -> Result<Self, Error> {
        let header: Header =
            serde_json::from_str(text).map_err(|e| json_error("motion file", &e))?;
        let (found, version) = (
            header.format.unwrap_or_default(),
            header.version.unwrap_or(0),
        );
        if found != MOTION_FORMAT || version != MOTION_VERSION {
            return Err(Error::Format {
                found,
                version,
                expected: MOTION_FORMAT,
                supported: MOTION_VERSION,
            });
        }
        let file: MotionFile =
            serde_json::from_str(text).map_err(|e| json_error("motion file", &e))?;
        if file.segments.is_empty() {
            return Err(Error::InvalidMotion {
                segment: 0,
                reason: "the motion has no segments",
            });
        }
        let mut segments = Vec::with_capacity(file.segments.len());
        let mut diagnostics = Vec::with_capacity(file.segments.len());
        for (k, s) in file.segments.into_iter().enumerate() {
            let finite =
                s.q.iter()
                    .flatten()
                    .chain(s.w.iter().flatten())
                    .chain(s.r.iter())
                    .all(|x| x.is_finite());
            if !finite {
                return Err(Error::InvalidMotion {
                    segment: k,
                    reason: "a coefficient is not finite",
                });
            }
            let q = QuatPoly::new(s.q.map(quat));
            let q_size = s.q.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
            let w_size = s.w.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
            if !((MIN_SIZE..=MAX_SIZE).contains(&q_size) && w_size <= MAX_SIZE) {
                return Err(Error::InvalidMotion {
                    segment: k,
                    reason: "coefficients out of range (q must be within 1e-100 … 1e100, w at most 1e100)",
                });
            }
            if rational_motion_spherical::check_norm(k, &q).is_err() {
                return Err(Error::InvalidMotion {
                    segment: k,
                    reason: "|q|² nearly vanishes on the segment (the centre would blow up)",
                });
            }
            let expected: [f64; 7] = q.norm_squared();
            let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            if !(scale > 0.0)
                || expected
                    .iter()
                    .zip(&s.r)
                    .any(|(a, b)| (a - b).abs() > 1e-9 * scale)
            {
                return Err(Error::InvalidMotion {
                    segment: k,
                    reason: "r is not |q|² of the segment's cubic",
                });
            }
            segments.push(MotionSegment {
                q,
                w: Poly3::new(s.w.map(Vector3::from)),
                r: Poly::new(s.r),
            });
            diagnostics.push(s.diagnostics);
        }
        Ok(RationalMotion::from_parts(
            segments,
            diagnostics,
            FitInfo {
                method: file.method,
                coupling: file.coupling,
                delta: file.delta,
                flipped: file.flipped,
                estimated_velocities: file.estimated_velocities,
                estimated_tangents: file.estimated_tangents,
            },
        ))
    }
}

//! JSON files: the input positions and the versioned motion file (feature `serde`).
//!
//! This module is the one definition of both formats: the structures below are the files,
//! field by field, and nothing of a lower crate's types shapes them.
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
//! Quaternions are scalar first `[w, x, y, z]` and need not be unit; a position may give
//! its rotation scalar last instead, as `"rotation_xyzw": [x, y, z, w]` (SciPy's and ROS's
//! order; one of the two on each position, never both). Per position, give
//! at most one of `velocity_quaternion`, `angular_velocity` (fixed frame) and
//! `angular_velocity_body`; the velocity data and the tangent may each be given at all,
//! some or none of the positions (the missing ones are estimated or chosen, and a zero
//! angular velocity or tangent is a rest). An optional `time` on every position (or on
//! none) makes the motion pass each position at its time ([maths §11](crate::maths#time-map));
//! with times, velocities are per time unit and `linear_velocity` `[x, y, z]` may replace
//! `tangent`. Unknown fields are refused.
//!
//! # Motion file
//!
//! ```json
//! {"format": "rational-motion", "version": 1, "method": "natural", "coupling": "local",
//!  "delta": 0.5, "frame": "local", "flipped": [], "estimated_velocities": false, "estimated_tangents": false,
//!  "segments": [{"q": [[w,x,y,z] × 4], "w": [[x,y,z] × 7], "r": [7 numbers], "diagnostics": {...}}]}
//! ```
//!
//! `q`, `w` and `r` are monomial coefficients in the local parameter $t \in \[0,1\]$ of the
//! cubic $q(t)$, the centre's numerator $w(t)$ and the denominator $r = |q|^2$. Numbers are
//! written in the shortest form that reads back to the same f64, so a motion survives a
//! write and a read exactly. A motion fitted to positions with times is version 2 and has
//! one more field, before the segments, the time map ([maths §11](crate::maths#time-map)):
//! `"time_map": {"times": [τ per position], "u": [u per position], "slopes": [[du/dτ from
//! the left, from the right] per position], "form": "quintic_spans"}` (without `form`, the
//! map's pieces are cubic, as the first version 2 files wrote them). Version 1 files (no time map) read as
//! before; a file of another `format` or `version` is refused.
//!
//! A motion in the key layout ([maths §12](crate::maths#key-nodes)) is version 4: instead
//! of segments it holds the [`KeyNodes`] the segments are built from, one
//! line per position, and the key record:
//!
//! ```json
//! {"format": "rational-motion", "version": 4, "method": "natural", ...,
//!  "keys": {"knots": "times", "rotation_sources": "eer…", "centre_sources": "eee…", "secant_weights": [0, 0]},
//!  "nodes": [[s, qw, qx, qy, qz, mw, mx, my, mz, cx, cy, cz, vx, vy, vz] per position]}
//! ```
//!
//! A node is the knot $s_k$ (the time with `"knots": "times"`; the sum of the step sizes
//! with `"sizes"`, which also gives `body_size`), the unit key $Q_k$, the rotation spline's
//! slope $m_k$, the centre $C_k$ and the centre spline's slope $v_k$ (slopes per unit of
//! $s$). The reader forms each segment from two nodes with the fit's own functions
//! ([`key_segment`](rational_motion_spherical::key_segment),
//! [`key_centre_numerator`](rational_motion_translation::key_centre_numerator)) over
//! $h_k = s_{k+1} - s_k$, and the time map from the times as the fit does, so the motion
//! read back is the fitted one to the bit: 15 numbers a position where version 3 held 44
//! coefficients a segment and the time map's four. The sources are one letter a position:
//! `g` given, `e` estimated, `r` rest. Version 3 (the key layout's segments, the time map
//! and the sources as words) still reads, and a motion read from it is written back as
//! version 3.
//!
//! Version 5 is version 4 with a node's slopes written only where they are clamps (a given
//! velocity or tangent, a rest: the sources not `e`): `[s, Q, C]` (8 numbers), `[s, Q, m, C]`
//! (12: the rotation's slope clamped), `[s, Q, C, v]` (11) or all 15. The reader solves the
//! splines' last systems with those clamps and the keys' `secant_weights` (the fit's own
//! [`rotation_slopes`] and [`centre_slopes`]), which gives every other slope to the bit
//! ([maths §12](crate::maths#key-nodes)); a motion whose timing glitches clamped estimated
//! slopes is written as version 4.

use crate::{
    Error, FitInfo, KeyDiagnostics, KeyNodes, Layout, MotionSegment, Position, RationalMotion,
    SegmentDiagnostics, Velocity,
};
use nalgebra::{Quaternion, Vector3};
use rational_motion_poly::{Coefficient, Poly, Poly3};
use rational_motion_quat::QuatPoly;
use rational_motion_spherical::{KnotSource, VelocitySource, check_norm, rotation_slopes};
use rational_motion_time::{Form, TimeMap};
use rational_motion_translation::{
    Coupling, Energy, Frame, Method, TangentSource, centre_slopes, position_betas,
};
use serde::{Deserialize, Serialize};

/// The `format` tag of motion files.
pub const MOTION_FORMAT: &str = "rational-motion";
/// The newest motion file version this build writes and reads: 4 for a motion in the key
/// layout ([maths §12](crate::maths#key-spline)), its nodes; 3 for a key-layout motion read
/// from a version 3 file, its segments. A triple-layout motion is written as version 2 with
/// a time map and as version 1 without, byte for byte as before.
pub const MOTION_VERSION: u32 = 5;

/// Bounds on the coefficients a motion file may hold, so that evaluating the motion (up
/// to second powers of $q$ and quotients by $|q|^2$) cannot overflow: $10^{100}$ squared is
/// $10^{200}$, far inside f64's $1.8\times10^{308}$.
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
        message: shorten_words(&message),
        line: e.line(),
        column: e.column(),
    }
}

/// A message with every overlong word (a bad value quoted from the input, which may be
/// megabytes long) cut to its start, an ellipsis and its length.
fn shorten_words(message: &str) -> String {
    const KEEP: usize = 40;
    message
        .split(' ')
        .map(|w| {
            if w.chars().count() > 2 * KEEP {
                let start: String = w.chars().take(KEEP).collect();
                format!("{start}… ({} bytes)", w.len())
            } else {
                w.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Fixed-length number arrays that say "expected 3 numbers, got 4" instead of serde's
/// "trailing characters".
mod exact {
    use serde::{Deserialize, Deserializer, de::Error as _};

    pub(super) fn array<'de, D: Deserializer<'de>, const N: usize>(
        d: D,
    ) -> Result<[f64; N], D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        let len = v.len();
        <[f64; N]>::try_from(v)
            .map_err(|_| D::Error::custom(format!("expected {N} numbers, got {len}")))
    }

    pub(super) fn option<'de, D: Deserializer<'de>, const N: usize>(
        d: D,
    ) -> Result<Option<[f64; N]>, D::Error> {
        match Option::<Vec<f64>>::deserialize(d)? {
            None => Ok(None),
            Some(v) => {
                let len = v.len();
                <[f64; N]>::try_from(v)
                    .map(Some)
                    .map_err(|_| D::Error::custom(format!("expected {N} numbers, got {len}")))
            }
        }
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
    #[serde(deserialize_with = "exact::array")]
    center: [f64; 3],
    /// Scalar first, `[w, x, y, z]`.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "exact::option"
    )]
    rotation: Option<[f64; 4]>,
    /// Scalar last, `[x, y, z, w]` (SciPy's and ROS's order), instead of `rotation`.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "exact::option"
    )]
    rotation_xyzw: Option<[f64; 4]>,
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "exact::option"
    )]
    tangent: Option<[f64; 3]>,
    /// The position's time (on all positions or none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    time: Option<f64>,
    /// The centre's velocity per time unit (with times; instead of `tangent`).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "exact::option"
    )]
    linear_velocity: Option<[f64; 3]>,
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "exact::option"
    )]
    velocity_quaternion: Option<[f64; 4]>,
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "exact::option"
    )]
    angular_velocity: Option<[f64; 3]>,
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "exact::option"
    )]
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
/// fields; [`Error::ConflictingVelocity`] for several velocity fields on one position;
/// [`Error::RotationSpelling`] for a position with neither or both of `rotation` and
/// `rotation_xyzw`.
pub fn positions_from_json(text: &str) -> Result<Vec<Position>, Error> {
    // a UTF-8 byte-order mark, as some editors write, is not part of the JSON
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // a bare array of positions is the natural slip; serde would read it as the object's
    // fields in order and complain of "a map, expected a sequence"
    let body = text.trim_start();
    if body.starts_with('[') {
        let before = &text[..text.len() - body.len()];
        return Err(Error::Json {
            what: "input",
            message: "the positions are a bare JSON array; the input is an object, {\"positions\": [ … ]}: wrap the array in one".into(),
            line: before.matches('\n').count() + 1,
            column: before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1,
        });
    }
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
            let rotation = match (p.rotation, p.rotation_xyzw) {
                (Some(q), None) => quat(q),
                (None, Some([x, y, z, w])) => Quaternion::new(w, x, y, z),
                (given, _) => {
                    return Err(Error::RotationSpelling {
                        position,
                        both: given.is_some(),
                    });
                }
            };
            Ok(Position {
                center: Vector3::from(p.center),
                rotation,
                velocity,
                tangent: p.tangent.map(Vector3::from),
                time: p.time,
                linear_velocity: p.linear_velocity.map(Vector3::from),
            })
        })
        .collect()
}

/// Writes positions in the input format (pretty printed).
///
/// # Errors
/// [`Error::Json`] if a number is not finite (JSON has no NaN or infinity).
pub fn positions_to_json(positions: &[Position]) -> Result<String, Error> {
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
                    rotation: Some(quat_array(&p.rotation)),
                    rotation_xyzw: None,
                    tangent: p.tangent.map(|t| [t.x, t.y, t.z]),
                    time: p.time,
                    linear_velocity: p.linear_velocity.map(|v| [v.x, v.y, v.z]),
                    velocity_quaternion: vq,
                    angular_velocity: w,
                    angular_velocity_body: wb,
                }
            })
            .collect(),
    };
    to_json(
        "input",
        &file,
        positions
            .iter()
            .all(|p| p.center.is_finite() && p.rotation.is_finite()),
    )
}

/// Pretty JSON, refusing non-finite numbers (serde_json would write them as `null`).
fn to_json<T: Serialize>(what: &'static str, value: &T, finite: bool) -> Result<String, Error> {
    if !finite {
        return Err(Error::Json {
            what,
            message: "a number is not finite (JSON has no NaN or infinity)".into(),
            line: 0,
            column: 0,
        });
    }
    serde_json::to_string_pretty(value).map_err(|e| json_error(what, &e))
}

#[derive(Debug, Deserialize)]
struct Header {
    format: Option<String>,
    version: Option<u32>,
    /// Present in a positions file (the input of a fit), which is read here by mistake.
    positions: Option<serde::de::IgnoredAny>,
}

/// The motion file, version 1.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MotionFile {
    format: String,
    version: u32,
    /// `fixed`, `deg4`, `deg5` or `deg6`.
    method: String,
    /// `local` or `coupled`.
    coupling: String,
    delta: f64,
    /// `local` or `given`; files without it were fitted in the given frame.
    #[serde(default = "given_frame")]
    frame: String,
    flipped: Vec<usize>,
    estimated_velocities: bool,
    estimated_tangents: bool,
    /// Whether the last segment's middle is an auxiliary pose, not a position (an even
    /// count in the triple layout, maths (K7)); written only when true.
    #[serde(default, skip_serializing_if = "is_false")]
    auxiliary_middle: bool,
    /// Version 3: the key layout's record (absent in the triple layout).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    keys: Option<KeysFile>,
    /// Version 2: the time map τ ↦ u (maths §11), when the positions had times.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    time_map: Option<TimeMapFile>,
    /// Version 4: the key layout's nodes, one per position ([`NODE_LEN`] numbers each),
    /// which the segments are built from; versions 1–3 hold the segments instead.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    nodes: Option<Vec<NodeFile>>,
    /// Versions 4 and 5: the intervals cut into pieces (maths (K8)), `[interval, pieces]`
    /// each; absent where every interval is one segment.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pieces: Option<Vec<[usize; 2]>>,
    #[serde(default)]
    segments: Vec<SegmentFile>,
}

/// The numbers of a version 4 node: the knot $s_k$, the unit key $Q_k$ `[w, x, y, z]`, the
/// rotation spline's slope $m_k$ `[w, x, y, z]`, the centre $C_k$ `[x, y, z]` and the
/// centre spline's slope $v_k$ `[x, y, z]`.
const NODE_LEN: usize = 15;

/// One node of a version 4 or 5 file as read: its first [`NODE_LEN`] numbers in place, and
/// how many it had (more are counted, not kept, so that [`read_nodes`] names the node). A
/// `Vec` per node cost an allocation and a reallocation or two each, a fifth of loading a
/// file of 2 000 nodes.
#[derive(Debug)]
struct NodeFile {
    len: usize,
    values: [f64; NODE_LEN],
}

impl NodeFile {
    /// The numbers kept: all of them unless the node has more than [`NODE_LEN`].
    fn numbers(&self) -> &[f64] {
        &self.values[..self.len.min(NODE_LEN)]
    }
}

impl Serialize for NodeFile {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.numbers())
    }
}

impl<'de> Deserialize<'de> for NodeFile {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Numbers;
        impl<'de> serde::de::Visitor<'de> for Numbers {
            type Value = NodeFile;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a sequence of numbers (a node)")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<NodeFile, A::Error> {
                let mut node = NodeFile {
                    len: 0,
                    values: [0.0; NODE_LEN],
                };
                while let Some(x) = seq.next_element::<f64>()? {
                    if let Some(slot) = node.values.get_mut(node.len) {
                        *slot = x;
                    }
                    node.len += 1;
                }
                Ok(node)
            }
        }
        d.deserialize_seq(Numbers)
    }
}

/// [`KeyDiagnostics`] as the file spells it (versions 3 and 4, the key layout).
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct KeysFile {
    /// `times` or `sizes`.
    knots: String,
    /// The body size of `sizes` knots.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    body_size: Option<f64>,
    /// Per position: `given`, `estimated` or `rest` (version 3), or one letter per position
    /// `g`, `e`, `r` (version 4).
    rotation_sources: SourcesFile,
    /// As `rotation_sources` (the file keeps the spelling of its version 3).
    #[serde(rename = "centre_sources")]
    center_sources: SourcesFile,
    secant_weights: [f64; 2],
}

/// The velocity sources of a keys record: a word per position (version 3), or a string of
/// one letter per position (version 4: `g` given, `e` estimated, `r` rest, `c` chosen), a
/// byte where a word took eleven.
#[derive(Debug, Serialize, Deserialize)]
#[serde(untagged)]
enum SourcesFile {
    Words(Vec<SourceFile>),
    Letters(String),
}

impl SourcesFile {
    fn letters(sources: impl Iterator<Item = SourceFile>) -> Self {
        Self::Letters(sources.map(SourceFile::letter).collect())
    }

    /// The sources in order, or `None` for a letter that names none.
    fn sources(self) -> Option<Vec<SourceFile>> {
        match self {
            Self::Words(words) => Some(words),
            Self::Letters(letters) => letters.chars().map(SourceFile::from_letter).collect(),
        }
    }
}

impl From<TangentSource> for SourceFile {
    fn from(s: TangentSource) -> Self {
        match s {
            TangentSource::Given => SourceFile::Given,
            TangentSource::Estimated => SourceFile::Estimated,
            TangentSource::Rest => SourceFile::Rest,
        }
    }
}

impl SourceFile {
    fn tangent(self) -> Option<TangentSource> {
        match self {
            SourceFile::Given => Some(TangentSource::Given),
            SourceFile::Estimated => Some(TangentSource::Estimated),
            SourceFile::Rest => Some(TangentSource::Rest),
            SourceFile::Chosen => None,
        }
    }
}

/// The time map: the key times, their parameters u and the one-sided slopes du/dτ, and its
/// form: `"quintic_spans"` (maths (T5)), or absent for cubic pieces (the first version 2
/// files, which read as they were written).
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TimeMapFile {
    times: Vec<f64>,
    u: Vec<f64>,
    slopes: Vec<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    form: Option<String>,
}

/// The file's name of a time map's form.
const QUINTIC_SPANS: &str = "quintic_spans";
/// The file's name of the linear form (a key-layout map; version 4 files rebuild it from
/// the knots, so only a version 3 file written from such a motion would hold it).
const LINEAR: &str = "linear";

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentFile {
    q: [[f64; 4]; 4],
    w: [[f64; 3]; 7],
    r: [f64; 7],
    /// The triple layout's record of the segment (absent in the key layout).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    diagnostics: Option<DiagnosticsFile>,
}

/// [`SegmentDiagnostics`] as the file spells it. Other fields are ignored: the
/// diagnostics are a record of the fit, not part of the motion.
#[derive(Debug, Serialize, Deserialize)]
struct DiagnosticsFile {
    t2: f64,
    lambda2: f64,
    phi: [f64; 3],
    mu: [f64; 3],
    beta: [f64; 3],
    /// Written only for the closed form (a minimal-energy segment has no e of (3)): a
    /// motion file holds no `null`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    e: Option<[f64; 3]>,
    energy: EnergyFile,
    /// Written only when false (a minimal-energy segment); absent means the closed form.
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    closed_form: bool,
    /// Written only when some velocity was not given; absent means the three given ones,
    /// which the cubic itself determines (read back through (4)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    velocities: Option<[[f64; 4]; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    velocity_sources: Option<[SourceFile; 3]>,
    /// Written only for the closed form (a minimal-energy segment is admissible by
    /// construction, and has no margins of (6)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    admissibility_margins: Option<[f64; 5]>,
    admissible: bool,
    nonpositive_beta: [bool; 3],
    /// Written only when the centre rests at a node.
    #[serde(default, skip_serializing_if = "no_rest")]
    center_rests: [bool; 3],
    quadrature_error: f64,
    rcond: f64,
    accurate_determinants: bool,
}

fn given_frame() -> String {
    frame_name(Frame::Given).to_string()
}

fn yes() -> bool {
    true
}

#[expect(
    clippy::trivially_copy_pass_by_ref,
    reason = "serde's skip_serializing_if signature"
)]
fn is_true(b: &bool) -> bool {
    *b
}

#[expect(
    clippy::trivially_copy_pass_by_ref,
    reason = "serde's skip_serializing_if signature"
)]
fn is_false(b: &bool) -> bool {
    !*b
}

fn no_rest(rests: &[bool; 3]) -> bool {
    !rests.iter().any(|r| *r)
}

/// [`VelocitySource`] as the file spells it.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
enum SourceFile {
    Given,
    Estimated,
    Chosen,
    Rest,
}

impl SourceFile {
    /// The version 4 letter.
    fn letter(self) -> char {
        match self {
            SourceFile::Given => 'g',
            SourceFile::Estimated => 'e',
            SourceFile::Chosen => 'c',
            SourceFile::Rest => 'r',
        }
    }

    fn from_letter(c: char) -> Option<Self> {
        [
            SourceFile::Given,
            SourceFile::Estimated,
            SourceFile::Chosen,
            SourceFile::Rest,
        ]
        .into_iter()
        .find(|s| s.letter() == c)
    }
}

impl From<VelocitySource> for SourceFile {
    fn from(s: VelocitySource) -> Self {
        match s {
            VelocitySource::Given => SourceFile::Given,
            VelocitySource::Estimated => SourceFile::Estimated,
            VelocitySource::Chosen => SourceFile::Chosen,
            VelocitySource::Rest => SourceFile::Rest,
        }
    }
}

impl From<SourceFile> for VelocitySource {
    fn from(s: SourceFile) -> Self {
        match s {
            SourceFile::Given => VelocitySource::Given,
            SourceFile::Estimated => VelocitySource::Estimated,
            SourceFile::Chosen => VelocitySource::Chosen,
            SourceFile::Rest => VelocitySource::Rest,
        }
    }
}

/// [`Energy`] as the file spells it.
#[derive(Debug, Serialize, Deserialize)]
struct EnergyFile {
    e1: f64,
    e2: f64,
    delta: f64,
    total: f64,
    error: f64,
}

impl From<&SegmentDiagnostics> for DiagnosticsFile {
    fn from(d: &SegmentDiagnostics) -> Self {
        let informative = d
            .velocity_sources
            .iter()
            .any(|s| *s != VelocitySource::Given);
        Self {
            t2: d.t2,
            lambda2: d.lambda2,
            phi: d.phi,
            mu: d.mu,
            beta: d.beta,
            e: d.e.map(Into::into),
            energy: EnergyFile {
                e1: d.energy.e1,
                e2: d.energy.e2,
                delta: d.energy.delta,
                total: d.energy.total,
                error: d.energy.error,
            },
            closed_form: d.closed_form,
            velocities: informative.then(|| d.velocities.map(|u| quat_array(&u))),
            velocity_sources: informative.then(|| d.velocity_sources.map(SourceFile::from)),
            admissibility_margins: d.admissibility_margins,
            admissible: d.admissible,
            nonpositive_beta: d.nonpositive_beta,
            center_rests: d.center_rests,
            quadrature_error: d.quadrature_error,
            rcond: d.rcond,
            accurate_determinants: d.accurate_determinants,
        }
    }
}

impl DiagnosticsFile {
    /// The diagnostics of segment `q`; velocities the file omits (all given) are read back
    /// from the cubic as [`SegmentDiagnostics::velocities`] defines them.
    fn into_diagnostics(self, q: &QuatPoly<4>) -> SegmentDiagnostics {
        let d = self;
        let velocities = d.velocities.map_or_else(
            || crate::diagnostics::cubic_velocities(q, d.t2, d.lambda2, d.mu, d.phi),
            |u| u.map(quat),
        );
        let sources = d
            .velocity_sources
            .map_or([VelocitySource::Given; 3], |s| s.map(VelocitySource::from));
        SegmentDiagnostics {
            t2: d.t2,
            lambda2: d.lambda2,
            phi: d.phi,
            mu: d.mu,
            beta: d.beta,
            e: d.e.map(Vector3::from),
            energy: Energy {
                e1: d.energy.e1,
                e2: d.energy.e2,
                delta: d.energy.delta,
                total: d.energy.total,
                error: d.energy.error,
            },
            closed_form: d.closed_form,
            velocities,
            velocity_sources: sources,
            admissibility_margins: d.admissibility_margins,
            admissible: d.admissible,
            nonpositive_beta: d.nonpositive_beta,
            center_rests: d.center_rests,
            quadrature_error: d.quadrature_error,
            rcond: d.rcond,
            accurate_determinants: d.accurate_determinants,
        }
    }
}

/// The file's name of a method: `natural`, `fixed`, `deg4`, `deg5`, `deg6`, `speeds`. The
/// one table of these names; reading matches against it. `None` for a method this version
/// of the format does not know (`Method` is non-exhaustive).
fn method_name(method: &Method) -> Option<&'static str> {
    Some(match method {
        Method::FixedBeta(_) => "fixed",
        Method::Degree4 => "deg4",
        Method::Degree5(_) => "deg5",
        Method::Degree6(_) => "deg6",
        Method::Natural => "natural",
        Method::Speeds(_) => "speeds",
        _ => return None,
    })
}

/// The file's name of a coupling: `local` or `coupled`.
fn coupling_name(coupling: Coupling) -> &'static str {
    match coupling {
        Coupling::Local => "local",
        Coupling::Coupled => "coupled",
    }
}

/// The file's name of a frame: `local` or `given`.
fn frame_name(frame: Frame) -> &'static str {
    match frame {
        Frame::Local => "local",
        Frame::Given => "given",
    }
}

/// The method of a file's `method` and `coupling`; the fixed β are the diagnostics'.
fn method_from_file(
    method: &str,
    coupling: &str,
    diagnostics: &[SegmentDiagnostics],
) -> Option<Method> {
    let coupling = [Coupling::Local, Coupling::Coupled]
        .into_iter()
        .find(|c| coupling_name(*c) == coupling)?;
    // one β per position, as the segments' diagnostics hold them
    let betas = || position_betas(diagnostics.iter().map(|d| &d.beta));
    let named = [
        Method::FixedBeta(None),
        Method::Degree4,
        Method::Degree5(coupling),
        Method::Degree6(coupling),
        Method::Natural,
        Method::Speeds(None),
    ]
    .into_iter()
    .find(|m| method_name(m) == Some(method))?;
    Some(match named {
        Method::FixedBeta(_) => Method::FixedBeta(Some(betas())),
        Method::Speeds(_) => Method::Speeds(Some(betas())),
        other => other,
    })
}

impl RationalMotion {
    /// The motion as a motion file (JSON, see the module docs): [`RationalMotion::write_json`]
    /// into a string.
    ///
    /// # Errors
    /// As [`RationalMotion::write_json`].
    pub fn to_json(&self) -> Result<String, Error> {
        let mut out = Vec::new();
        self.write_json(&mut out)?;
        String::from_utf8(out).map_err(|_| Error::Json {
            what: "motion file",
            message: "not UTF-8".into(),
            line: 0,
            column: 0,
        })
    }

    /// Writes the motion file to `out`: the header's fields one per line, then one segment
    /// per line (compact), so that memory does not grow with the motion and the file stays
    /// about the size of its numbers. What is written is what [`RationalMotion::from_json`]
    /// reads: the same range checks run first.
    ///
    /// # Errors
    /// [`Error::InvalidMotion`] for coefficients no motion file may hold (non-finite, q
    /// outside 1e-100 … 1e100, w above 1e100: data scaled beyond that range), and
    /// [`Error::Io`] when `out` fails.
    pub fn write_json(&self, mut out: impl std::io::Write) -> Result<(), Error> {
        for (k, s) in self.segments().iter().enumerate() {
            if !in_file_range(s) {
                return Err(Error::InvalidMotion {
                    segment: k,
                    reason: "its coefficients are beyond what a motion file holds (q within 1e-100 … 1e100, w at most 1e100); scale the data into that range",
                });
            }
        }
        let info = self.info();
        let nodes = self.key_nodes();
        // version 5 where the splines' slopes rebuild from the clamps alone (checked here, to
        // the bit), else version 4's whole nodes
        let clamped = match (nodes, self.key_diagnostics()) {
            (Some(n), Some(k)) => clamped_nodes(n, k),
            _ => None,
        };
        let json = |e: serde_json::Error| json_error("motion file", &e);
        let io = |e: std::io::Error| Error::Io {
            what: "motion file",
            kind: e.kind(),
            message: e.to_string(),
        };
        let header = [
            (
                "format",
                serde_json::to_string(MOTION_FORMAT).map_err(json)?,
            ),
            (
                "version",
                if nodes.is_some() {
                    if clamped.is_some() { 5 } else { 4 }
                } else if self.layout() == Layout::Keys {
                    3
                } else if self.time_map().is_some() {
                    2
                } else {
                    1
                }
                .to_string(),
            ),
            (
                "method",
                serde_json::to_string(method_name(&info.method).ok_or_else(|| Error::Json {
                    what: "motion",
                    message: format!("the motion file has no name for the method {}", info.method),
                    line: 0,
                    column: 0,
                })?)
                .map_err(json)?,
            ),
            (
                "coupling",
                serde_json::to_string(coupling_name(info.method.coupling())).map_err(json)?,
            ),
            ("delta", serde_json::to_string(&info.delta).map_err(json)?),
            (
                "frame",
                serde_json::to_string(frame_name(info.frame)).map_err(json)?,
            ),
            (
                "flipped",
                serde_json::to_string(&info.flipped).map_err(json)?,
            ),
            (
                "estimated_velocities",
                info.estimated_velocities.to_string(),
            ),
            ("estimated_tangents", info.estimated_tangents.to_string()),
        ];
        let mut text = String::from("{\n");
        for (key, value) in header {
            text.push_str(&format!("  \"{key}\": {value},\n"));
        }
        if self.auxiliary_middle() {
            text.push_str("  \"auxiliary_middle\": true,\n");
        }
        if let Some(k) = self.key_diagnostics() {
            let (knots, body_size) = match k.knots {
                KnotSource::Times => ("times", None),
                KnotSource::Sizes { body_size } => ("sizes", Some(body_size)),
            };
            let rotation = k.rotation_sources.iter().map(|s| SourceFile::from(*s));
            let centre = k.center_sources.iter().map(|s| SourceFile::from(*s));
            let (rotation_sources, center_sources) = if nodes.is_some() {
                (SourcesFile::letters(rotation), SourcesFile::letters(centre))
            } else {
                (
                    SourcesFile::Words(rotation.collect()),
                    SourcesFile::Words(centre.collect()),
                )
            };
            let file = KeysFile {
                knots: knots.to_string(),
                body_size,
                rotation_sources,
                center_sources,
                secant_weights: k.secant_weights,
            };
            text.push_str(&format!(
                "  \"keys\": {},\n",
                serde_json::to_string(&file).map_err(json)?
            ));
        }
        if let Some(nodes) = nodes {
            // the intervals cut into pieces, then the nodes, one a line; the segments and
            // the time map are rebuilt from them
            if !nodes.pieces().is_empty() {
                let cut: Vec<[usize; 2]> = nodes.cut_intervals().map(|(k, m)| [k, m]).collect();
                text.push_str(&format!(
                    "  \"pieces\": {},\n",
                    serde_json::to_string(&cut).map_err(json)?
                ));
            }
            text.push_str("  \"nodes\": [\n");
            out.write_all(text.as_bytes()).map_err(io)?;
            let mut line = Vec::with_capacity(512);
            let n = nodes.knots().len();
            for k in 0..n {
                let (q, m) = (nodes.rotations()[k], nodes.rotation_slopes()[k]);
                let (c, v) = (nodes.centres()[k], nodes.centre_slopes()[k]);
                // version 5: a slope only where it is clamped (the rest are the splines')
                let (with_m, with_v) = clamped.as_ref().map_or((true, true), |(r, c)| (r[k], c[k]));
                let mut node = [0.0; NODE_LEN];
                let mut len = 0;
                let mut put = |xs: &[f64]| {
                    node[len..len + xs.len()].copy_from_slice(xs);
                    len += xs.len();
                };
                put(&[nodes.knots()[k], q.w, q.i, q.j, q.k]);
                if with_m {
                    put(&[m.w, m.i, m.j, m.k]);
                }
                put(&[c.x, c.y, c.z]);
                if with_v {
                    put(&[v.x, v.y, v.z]);
                }
                line.clear();
                line.extend_from_slice(b"    ");
                serde_json::to_writer(&mut line, &node[..len]).map_err(json)?;
                if k + 1 < n {
                    line.push(b',');
                }
                line.push(b'\n');
                out.write_all(&line).map_err(io)?;
            }
            out.write_all(b"  ]\n}\n").map_err(io)?;
            return out.flush().map_err(io);
        }
        if let Some(map) = self.time_map() {
            let file = TimeMapFile {
                times: map.times().to_vec(),
                u: map.values().to_vec(),
                slopes: map.slopes().to_vec(),
                form: match map.form() {
                    Form::QuinticSpans => Some(QUINTIC_SPANS.to_string()),
                    Form::Linear => Some(LINEAR.to_string()),
                    Form::Cubic => None,
                },
            };
            text.push_str(&format!(
                "  \"time_map\": {},\n",
                serde_json::to_string(&file).map_err(json)?
            ));
        }
        text.push_str("  \"segments\": [\n");
        out.write_all(text.as_bytes()).map_err(io)?;
        let mut line = Vec::with_capacity(4096);
        for (k, s) in self.segments().iter().enumerate() {
            let seg = SegmentFile {
                q: s.q().coeffs.map(|q| quat_array(&q)),
                w: s.w().coeffs.map(|w| [w.x, w.y, w.z]),
                r: s.r().coeffs,
                diagnostics: self.diagnostics().get(k).map(Into::into),
            };
            line.clear();
            line.extend_from_slice(b"    ");
            serde_json::to_writer(&mut line, &seg).map_err(json)?;
            if k + 1 < self.segments().len() {
                line.push(b',');
            }
            line.push(b'\n');
            out.write_all(&line).map_err(io)?;
        }
        out.write_all(b"  ]\n}\n").map_err(io)?;
        out.flush().map_err(io)
    }

    /// Reads a motion file.
    ///
    /// # Errors
    /// [`Error::Json`] for malformed JSON, wrong shapes or unknown fields;
    /// [`Error::Format`] for another format tag or version; [`Error::PositionsNotMotion`]
    /// for a positions file (the input of a fit); [`Error::InvalidMotion`] for
    /// an unknown method, non-finite or out-of-range coefficients (q within 1e-100 … 1e100,
    /// w at most 1e100), no segments, a cubic whose $|q|^2$ nearly vanishes on its segment
    /// (as the solver refuses), or an `r` that is not $|q|^2$.
    pub fn from_json(text: &str) -> Result<Self, Error> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        // one parse when the file is what it should be; a second, of the header alone,
        // only to say why it is not
        let wrong_format = |found: String, version: u32| Error::Format {
            found,
            version,
            expected: MOTION_FORMAT,
            supported: MOTION_VERSION,
        };
        let file: MotionFile = match serde_json::from_str(text) {
            Ok(file) => file,
            Err(e) => {
                let header: Header =
                    serde_json::from_str(text).map_err(|_| json_error("motion file", &e))?;
                if header.format.is_none() && header.positions.is_some() {
                    return Err(Error::PositionsNotMotion);
                }
                let (found, version) = (
                    header.format.unwrap_or_default(),
                    header.version.unwrap_or(0),
                );
                if found != MOTION_FORMAT || !(1..=MOTION_VERSION).contains(&version) {
                    return Err(wrong_format(found, version));
                }
                return Err(json_error("motion file", &e));
            }
        };
        if file.format != MOTION_FORMAT || !(1..=MOTION_VERSION).contains(&file.version) {
            return Err(wrong_format(file.format, file.version));
        }
        if file.version == 1 && file.time_map.is_some() {
            return Err(Error::InvalidMotion {
                segment: 0,
                reason: "a version 1 file has no time map; a file with one is version 2",
            });
        }
        let keyed = file.version >= 3;
        if keyed != file.keys.is_some() {
            return Err(Error::InvalidMotion {
                segment: 0,
                reason: "versions 3 and 4 are motions in the key layout and have a \"keys\" record; versions 1 and 2 have none",
            });
        }
        let noded = file.version >= 4;
        if noded != file.nodes.is_some()
            || (noded && (!file.segments.is_empty() || file.time_map.is_some()))
        {
            return Err(Error::InvalidMotion {
                segment: 0,
                reason: "a version 4 or 5 file has \"nodes\" and neither segments nor a time map (they are built from the nodes); versions 1–3 have segments and no nodes",
            });
        }
        let nodes = match file.nodes {
            Some(nodes) => {
                let weights = file.keys.as_ref().map_or([0.0; 2], |k| k.secant_weights);
                let nodes = read_nodes(&nodes, file.version, weights)?;
                match &file.pieces {
                    None => Some(nodes),
                    Some(cut) => {
                        let intervals = nodes.knots().len() - 1;
                        let mut pieces = vec![1u8; intervals];
                        let mut last = None;
                        for [k, m] in cut {
                            if *k >= intervals || last.is_some_and(|l| l >= *k) {
                                return Err(Error::InvalidMotion {
                                    segment: 0,
                                    reason: "\"pieces\" names each interval between positions once, in increasing order",
                                });
                            }
                            last = Some(*k);
                            pieces[*k] = u8::try_from(*m).unwrap_or(u8::MAX);
                        }
                        let nodes = nodes.with_pieces(pieces);
                        nodes
                            .check_pieces()
                            .map_err(|reason| Error::InvalidMotion { segment: 0, reason })?;
                        Some(nodes)
                    }
                }
            }
            None if file.pieces.is_some() => {
                return Err(Error::InvalidMotion {
                    segment: 0,
                    reason: "\"pieces\" cut the intervals between nodes: only a version 4 or 5 file has them",
                });
            }
            None => None,
        };
        if nodes.is_none() && file.segments.is_empty() {
            return Err(Error::InvalidMotion {
                segment: 0,
                reason: "the motion has no segments",
            });
        }
        let mut segments = Vec::with_capacity(file.segments.len());
        let mut diagnostics = Vec::with_capacity(file.segments.len());
        for (k, s) in file.segments.into_iter().enumerate() {
            let invalid = |reason| Error::InvalidMotion { segment: k, reason };
            let finite =
                s.q.iter()
                    .flatten()
                    .chain(s.w.iter().flatten())
                    .chain(s.r.iter())
                    .all(|x| x.is_finite());
            if !finite {
                return Err(invalid("a coefficient is not finite"));
            }
            let q = QuatPoly::new(s.q.map(quat));
            let segment = MotionSegment::new(q, Poly3::new(s.w.map(Vector3::from)));
            check_segment(&segment).map_err(invalid)?;
            let expected: &Poly<7> = segment.r();
            let scale = expected.coeffs.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            if !(scale > 0.0)
                || expected
                    .coeffs
                    .iter()
                    .zip(&s.r)
                    .any(|(a, b)| (a - b).abs() > 1e-9 * scale)
            {
                return Err(invalid("r is not |q|² of the segment's cubic"));
            }
            match (keyed, s.diagnostics) {
                (true, None) => {}
                (false, Some(d)) => diagnostics.push(d.into_diagnostics(segment.q())),
                _ => {
                    return Err(invalid(
                        "segments have diagnostics in versions 1 and 2 (the triple layout) and none in version 3 (the key layout)",
                    ));
                }
            }
            segments.push(segment);
        }
        let Some(frame) = [Frame::Local, Frame::Given]
            .into_iter()
            .find(|f| frame_name(*f) == file.frame)
        else {
            return Err(Error::InvalidMotion {
                segment: 0,
                reason: "unknown frame (frames: local, given)",
            });
        };
        let method = method_from_file(&file.method, &file.coupling, &diagnostics).ok_or(
            Error::InvalidMotion {
                segment: 0,
                reason: "unknown method or coupling (methods: natural, fixed, deg4, deg5, deg6; couplings: local, coupled)",
            },
        )?;
        let n = nodes
            .as_ref()
            .map_or(segments.len(), |n| n.knots().len() - 1);
        let info = FitInfo {
            layout: if keyed { Layout::Keys } else { Layout::Triples },
            method,
            delta: file.delta,
            frame,
            flipped: file.flipped,
            estimated_velocities: file.estimated_velocities,
            estimated_tangents: file.estimated_tangents,
        };
        let motion = match file.keys {
            None if file.auxiliary_middle => {
                if n < 2 {
                    return Err(Error::InvalidMotion {
                        segment: 0,
                        reason: "an auxiliary middle needs two or more segments (an even count of four or more positions)",
                    });
                }
                let flipped = info.flipped.clone();
                RationalMotion::from_parts(segments, diagnostics, info)
                    .with_auxiliary_middle(flipped)
            }
            None => RationalMotion::from_parts(segments, diagnostics, info),
            Some(_) if file.auxiliary_middle => {
                return Err(Error::InvalidMotion {
                    segment: 0,
                    reason: "an auxiliary middle belongs to the triple layout (versions 1 and 2)",
                });
            }
            Some(k) => {
                let bad = Error::InvalidMotion {
                    segment: 0,
                    reason: "the keys record needs knots \"times\" or \"sizes\" (with a positive body_size), and one rotation and one centre source (given, estimated or rest) per position",
                };
                let knots = match (k.knots.as_str(), k.body_size) {
                    ("times", None) => KnotSource::Times,
                    ("sizes", Some(b)) if b.is_finite() && b > 0.0 => {
                        KnotSource::Sizes { body_size: b }
                    }
                    _ => return Err(bad),
                };
                let (Some(rotation_sources), Some(center_sources)) =
                    (k.rotation_sources.sources(), k.center_sources.sources())
                else {
                    return Err(bad);
                };
                let center_sources: Option<Vec<TangentSource>> =
                    center_sources.iter().map(|s| s.tangent()).collect();
                let (Some(center_sources), true, true) = (
                    center_sources,
                    rotation_sources.len() == n + 1,
                    k.secant_weights.iter().all(|w| (0.0..=1.0).contains(w)),
                ) else {
                    return Err(bad);
                };
                if center_sources.len() != n + 1 {
                    return Err(bad);
                }
                if nodes.is_none() && (knots == KnotSource::Times) != file.time_map.is_some() {
                    return Err(Error::InvalidMotion {
                        segment: 0,
                        reason: "a key-layout motion has a time map exactly when its knots are the times",
                    });
                }
                let mut keys = KeyDiagnostics {
                    rotation_sources: rotation_sources.into_iter().map(Into::into).collect(),
                    center_sources,
                    secant_weights: k.secant_weights,
                    knots,
                    // a version 5 file's slopes rebuild from its clamps (it was written so);
                    // a version 4 file's are tested below; a version 3 file has no nodes
                    glitch_clamped: false,
                };
                if let (4, Some(nodes)) = (file.version, &nodes) {
                    let (rotation, centre) = clamp_flags(&keys);
                    keys.glitch_clamped = !slopes_rebuild(nodes, &keys, &rotation, &centre);
                }
                match nodes {
                    None => RationalMotion::from_key_parts(segments, keys, info),
                    Some(nodes) => {
                        let timed = knots == KnotSource::Times;
                        let motion = RationalMotion::from_key_nodes(nodes, keys, info);
                        for (k, s) in motion.segments().iter().enumerate() {
                            check_segment(s)
                                .map_err(|reason| Error::InvalidMotion { segment: k, reason })?;
                        }
                        if !timed {
                            return Ok(motion);
                        }
                        // the key times' map, as the fit forms it
                        let map = motion
                            .key_nodes()
                            .and_then(|n| n.time_map().ok().flatten())
                            .ok_or(Error::InvalidMotion {
                                segment: 0,
                                reason: "no time map through the knots (the key times)",
                            })?;
                        return Ok(motion.with_time_map(map));
                    }
                }
            }
        };
        match file.time_map {
            None => Ok(motion),
            Some(t) => {
                let bad = Error::InvalidMotion {
                    segment: 0,
                    reason: "the time map is not strictly increasing, does not have one time per position, does not pass through u = k at the start of each segment k, or has an unknown form",
                };
                // u = k at the start of segment k: the map's pieces lie one per segment in
                // the key layout, two per segment in the triple layout
                let per = if keyed { 1 } else { 2 };
                if t.times.len() != per * n + 1
                    || t.u.len() != per * n + 1
                    || (0..=n).any(|k| t.u[per * k] != k as f64)
                {
                    return Err(bad);
                }
                let form = match t.form.as_deref() {
                    None => Form::Cubic,
                    Some(QUINTIC_SPANS) => Form::QuinticSpans,
                    Some(LINEAR) => Form::Linear,
                    Some(_) => return Err(bad),
                };
                let map = TimeMap::new(t.times, t.u, t.slopes, form).map_err(|_| bad)?;
                Ok(motion.with_time_map(map))
            }
        }
    }
}

/// The checks every segment of a motion file passes, whichever way it was stored: finite
/// coefficients within the range a file may hold, and a $|q|^2$ that does not nearly vanish
/// (as the solver refuses).
fn check_segment(s: &MotionSegment) -> Result<(), &'static str> {
    if !in_file_range(s) {
        return Err(
            "coefficients not finite or out of range (q must be within 1e-100 … 1e100, w at most 1e100)",
        );
    }
    if check_norm(s.q()).is_err() {
        return Err("|q|² nearly vanishes on the segment (the centre would blow up)");
    }
    Ok(())
}

/// Whether a segment's coefficients are finite and within what a motion file holds: the
/// largest of q within [`MIN_SIZE`] … [`MAX_SIZE`], of w at most [`MAX_SIZE`].
fn in_file_range(s: &MotionSegment) -> bool {
    let finite = s.q().coeffs.iter().all(Coefficient::is_finite)
        && s.w().coeffs.iter().all(Coefficient::is_finite);
    let q_size = s
        .q()
        .coeffs
        .iter()
        .flat_map(|q| q.coords.iter())
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let w_size = s
        .w()
        .coeffs
        .iter()
        .flat_map(|w| w.iter())
        .fold(0.0f64, |m, x| m.max(x.abs()));
    finite && (MIN_SIZE..=MAX_SIZE).contains(&q_size) && w_size <= MAX_SIZE
}

/// Which nodes a version 5 file writes a slope for, rotation's and centre's: those whose
/// source is not the spline's estimate (given, rest). The fit's last solves
/// ([`rotation_slopes`], [`centre_slopes`]) took exactly those clamps, with the clamped
/// slopes as their values, so the reader's same solves over the same keys, centres and
/// knots rebuild the other slopes to the bit. `None` where timing glitches clamped some
/// estimated slopes too (maths (K6)): the file is then version 4, every slope written.
fn clamped_nodes(nodes: &KeyNodes, keys: &KeyDiagnostics) -> Option<(Vec<bool>, Vec<bool>)> {
    if keys.glitch_clamped {
        return None;
    }
    let (rotation, centre) = clamp_flags(keys);
    // what the reader will do, checked in debug builds (a release build writes 10⁶ nodes
    // without the solves' 170 bytes a node)
    debug_assert!(slopes_rebuild(nodes, keys, &rotation, &centre));
    Some((rotation, centre))
}

/// Whether the splines' slopes of `nodes` are what the last solves give with the slopes at
/// the `rotation` and `centre` flags as clamps, to the bit: what a version 5 file relies on.
fn slopes_rebuild(
    nodes: &KeyNodes,
    keys: &KeyDiagnostics,
    rotation: &[bool],
    centre: &[bool],
) -> bool {
    let h = spacing_of(nodes.knots());
    let bits = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
    let m = nodes.rotation_slopes();
    let rebuilt = rotation_slopes(
        nodes.rotations(),
        &h,
        &clamps(rotation, m),
        keys.secant_weights,
    );
    let same = rebuilt
        .iter()
        .zip(m)
        .all(|(a, b)| bits(a.coords.as_slice(), b.coords.as_slice()));
    let v = nodes.centre_slopes();
    let rebuilt = centre_slopes(nodes.centres(), &h, &clamps(centre, v));
    same && rebuilt
        .iter()
        .zip(v)
        .all(|(a, b)| bits(a.as_slice(), b.as_slice()))
}

/// The source flags of [`clamped_nodes`]: which positions' slopes are clamps.
fn clamp_flags(keys: &KeyDiagnostics) -> (Vec<bool>, Vec<bool>) {
    (
        keys.rotation_sources
            .iter()
            .map(|s| *s != VelocitySource::Estimated)
            .collect(),
        keys.center_sources
            .iter()
            .map(|s| *s != TangentSource::Estimated)
            .collect(),
    )
}

/// `slopes[k]` where `flags[k]`: a spline's clamps.
fn clamps<T: Copy>(flags: &[bool], slopes: &[T]) -> Vec<Option<T>> {
    flags
        .iter()
        .zip(slopes)
        .map(|(f, m)| f.then_some(*m))
        .collect()
}

/// The knot spacing $h_k = s_{k+1} - s_k$: the fit's own (`Knots`' spacing is the
/// differences of its values).
fn spacing_of(knots: &[f64]) -> Vec<f64> {
    knots.windows(2).map(|w| w[1] - w[0]).collect()
}

/// A version 4 or 5 file's nodes: at least two, finite, the knots strictly increasing, the
/// keys and centres within the range a file may hold. Version 4 nodes are [`NODE_LEN`]
/// numbers; version 5 nodes are 8 (`[s, Q, C]`: both slopes the splines'), 12 (`[s, Q, m,
/// C]`: the rotation's clamped), 11 (`[s, Q, C, v]`: the centre's) or 15 (both), and the
/// free slopes are rebuilt by the fit's last solves with the keys' `secant_weights`.
fn read_nodes(
    nodes: &[NodeFile],
    version: u32,
    secant_weights: [f64; 2],
) -> Result<KeyNodes, Error> {
    let bad = |position: usize, reason: &'static str| Error::InvalidMotion {
        segment: position.saturating_sub(1),
        reason,
    };
    if nodes.len() < 2 {
        return Err(bad(
            0,
            "a version 4 or 5 file needs at least two nodes (one per position)",
        ));
    }
    if version >= 5 && !secant_weights.iter().all(|w| (0.0..=1.0).contains(w)) {
        return Err(bad(0, "the secant weights are not within [0, 1]"));
    }
    let n = nodes.len();
    let (mut knots, mut rotations, mut rotation_clamps, mut centres, mut centre_clamps) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for (k, node) in nodes.iter().enumerate() {
        let (with_m, with_v) = match (version, node.len) {
            (4, NODE_LEN) | (5.., NODE_LEN) => (true, true),
            (5.., 8) => (false, false),
            (5.., 12) => (true, false),
            (5.., 11) => (false, true),
            (4, _) => return Err(bad(k, "a version 4 node has 15 numbers")),
            _ => {
                return Err(bad(
                    k,
                    "a version 5 node has 8, 11, 12 or 15 numbers (knot, key, the rotation's slope where clamped, centre, the centre's slope where clamped)",
                ));
            }
        };
        let node = node.numbers();
        if !node.iter().all(|x| x.is_finite() && x.abs() <= MAX_SIZE) {
            return Err(bad(
                k,
                "a node holds a number that is not finite or above 1e100",
            ));
        }
        if k > 0 && !(node[0] > knots[k - 1]) {
            return Err(bad(k, "the nodes' knots do not increase strictly"));
        }
        let q = Quaternion::new(node[1], node[2], node[3], node[4]);
        if !(q.norm() >= MIN_SIZE) {
            return Err(bad(k, "a node's key rotation is zero"));
        }
        knots.push(node[0]);
        rotations.push(q);
        let mut at = 5;
        rotation_clamps.push(with_m.then(|| {
            at += 4;
            Quaternion::new(node[5], node[6], node[7], node[8])
        }));
        centres.push(Vector3::new(node[at], node[at + 1], node[at + 2]));
        centre_clamps.push(with_v.then(|| Vector3::new(node[at + 3], node[at + 4], node[at + 5])));
    }
    // version 4 holds every slope; version 5 the clamped ones, the rest the splines' own
    let h = spacing_of(&knots);
    let rotation_slopes = if rotation_clamps.iter().all(Option::is_some) {
        rotation_clamps.iter().flatten().copied().collect()
    } else {
        rotation_slopes(&rotations, &h, &rotation_clamps, secant_weights)
    };
    let centre_slopes = if centre_clamps.iter().all(Option::is_some) {
        centre_clamps.iter().flatten().copied().collect()
    } else {
        centre_slopes(&centres, &h, &centre_clamps)
    };
    Ok(KeyNodes::new(
        knots,
        rotations,
        rotation_slopes,
        centres,
        centre_slopes,
    ))
}

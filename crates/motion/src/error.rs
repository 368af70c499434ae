use rational_motion_poly::{OutOfRange, Shown};
use rational_motion_spherical::{KeyError, KeySplineError, KnotError, SphericalError};
use rational_motion_translation::{CenterKeyError, CenterSplineError, TranslationError};
use thiserror::Error;

/// Errors of the facade: the layers' errors, evaluation and files. Positions and segments
/// are numbered from 0; in the key layout segment `k` spans positions `k` to `k + 1`, in
/// the triple layout positions `2k` to `2k + 2`.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Error {
    /// The rotational data of the input were refused.
    #[error(transparent)]
    Rotations(#[from] KeyError),
    /// The centres or tangents of the input were refused.
    #[error(transparent)]
    Centres(#[from] CenterKeyError),
    /// The spherical solver refused a segment.
    #[error(transparent)]
    Spherical(#[from] SphericalError),
    /// The translational solver refused the data or the options.
    #[error(transparent)]
    TranslationalPart(#[from] TranslationError),
    /// The key layout's knots could not be formed (times or a body size).
    #[error(transparent)]
    Knots(#[from] KnotError),
    /// The key layout's rotation refused the data.
    #[error(transparent)]
    KeyRotation(#[from] KeySplineError),
    /// The key layout's centre refused the data.
    #[error(transparent)]
    KeyCenter(#[from] CenterSplineError),
    /// Options that do not go together (a method defined on triples with the key layout), or
    /// that the data cannot serve (the method of speeds on positions without times).
    #[error("{0}")]
    Options(String),
    /// A parameter outside $\[0, N\]$.
    #[error(transparent)]
    OutOfRange(#[from] OutOfRange),
    /// A segment index beyond the last segment.
    #[error("segment {segment} does not exist: the motion has {segments} segments")]
    SegmentOutOfRange {
        /// The index asked for.
        segment: usize,
        /// Number of segments.
        segments: usize,
    },
    /// An output buffer of the wrong length.
    #[error("the output buffer holds {given} poses but {expected} are needed")]
    BufferLength {
        /// Its length.
        given: usize,
        /// The length needed.
        expected: usize,
    },
    /// A rational Bézier weight is not positive (the export would not be a valid NURBS).
    #[error("segment {segment}: rational Bézier weight {index} is {weight:e}, not positive")]
    NonPositiveWeight {
        /// The segment.
        segment: usize,
        /// Which weight.
        index: usize,
        /// Its value.
        weight: f64,
    },
    /// Malformed JSON, or JSON of the wrong shape.
    #[error("{what}: {message} at line {line}, column {column}")]
    Json {
        /// Which document.
        what: &'static str,
        /// The parser's message.
        message: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
    },
    /// Several kinds of rotational derivative on one position of an input file.
    #[error(
        "position {position}: give one of velocity_quaternion, angular_velocity, angular_velocity_body, not several"
    )]
    ConflictingVelocity {
        /// The position.
        position: usize,
    },
    /// A position of an input file with neither or both of `rotation` and `rotation_xyzw`.
    #[error(
        "position {position}: give its rotation once, as \"rotation\": [w, x, y, z] (scalar first) or as \"rotation_xyzw\": [x, y, z, w] (scalar last, SciPy's and ROS's order){}",
        if *both { ", not both" } else { "" }
    )]
    RotationSpelling {
        /// The position.
        position: usize,
        /// Whether both were given (else neither).
        both: bool,
    },
    /// A motion file of another format or version.
    #[error(
        "motion file: format {found:?} version {version} is not supported (this build reads {expected:?} versions 1 to {supported})"
    )]
    Format {
        /// The format tag found.
        found: String,
        /// The version found.
        version: u32,
        /// The format tag expected.
        expected: &'static str,
        /// The version supported.
        supported: u32,
    },
    /// A positions file (the input of a fit, with `"positions"` and no `"format"`) where a
    /// motion file was expected.
    #[error(
        "this is a positions file (the input of a fit), not a motion file: fit it first and use the motion file the fit writes"
    )]
    PositionsNotMotion,
    /// Writing a file failed.
    #[error("cannot write the {what}: {message}")]
    Io {
        /// Which document.
        what: &'static str,
        /// The kind of failure (a closed pipe is [`std::io::ErrorKind::BrokenPipe`]).
        kind: std::io::ErrorKind,
        /// The system's message.
        message: String,
    },
    /// A motion file whose content is not a valid motion.
    #[error("motion file, segment {segment}: {reason}")]
    InvalidMotion {
        /// The segment.
        segment: usize,
        /// What is wrong.
        reason: &'static str,
    },
    /// A body point's path that cannot be written as a NURBS.
    #[error(
        "the path of the body point [{}, {}, {}] cannot be written as a NURBS: {reason}",
        point[0],
        point[1],
        point[2]
    )]
    NotExportable {
        /// The body point.
        point: [f64; 3],
        /// Why (a non-finite control point: a point too far from the body's origin).
        reason: String,
    },
    /// A position's time is missing, not finite or not after the previous one.
    #[error("position {position}: {reason}")]
    Time {
        /// The position.
        position: usize,
        /// What is wrong and what to do.
        reason: String,
    },
    /// A time outside the motion's time range, or a motion without times.
    #[error("{0}")]
    NoTime(String),
    /// One of a list of times is outside the motion's times (or not a number).
    #[error(
        "time {index} of the list, {}, is outside the motion's times {} … {}; give times within them",
        Shown(*.time),
        Shown(*.first),
        Shown(*.last)
    )]
    TimeOutOfRange {
        /// Its index in the list (from 0).
        index: usize,
        /// The time.
        time: f64,
        /// The motion's first key time.
        first: f64,
        /// Its last.
        last: f64,
    },
}

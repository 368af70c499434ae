//! The writers behind `ratmotion sample` and `ratmotion export`, streaming into any
//! [`std::io::Write`]: the CSV of poses along a motion and the rational Bézier export of a
//! body point's path. Both write numbers as the shortest decimal that reads back to the
//! same `f64`, never `inf`, `NaN` or `null`, and hold at most a chunk of output in memory.
//!
//! ```
//! use rational_motion::{FitOptions, HermiteData, fit};
//! use rational_motion_cli::writers::write_samples;
//!
//! let positions = rational_motion_cli::demo::positions(&[0.0, 0.5, 1.0, 1.5, 2.0]);
//! let motion = fit(&HermiteData::new(&positions)?, &FitOptions::DEFAULT)?;
//! let mut csv = Vec::new();
//! write_samples(&motion, 4, None, &mut csv)?;
//! let text = String::from_utf8(csv)?;
//! assert_eq!(text.lines().count(), 1 + 2 * 4 + 1); // header, N·K + 1 rows
//! assert!(text.starts_with("u,cx,cy,cz,qw,qx,qy,qz\n0.0,"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use rational_motion::RationalMotion;
use rational_motion::cad::LengthUnit;
use rational_motion::nalgebra::{Isometry3, Point3};
use serde::Serialize;
use std::io::Write;

/// Why a writer stopped.
#[derive(Debug)]
#[non_exhaustive]
pub enum WriteError {
    /// `--per-segment` times the number of segments does not fit in a `usize`.
    TooManyRows {
        /// The rows per segment asked for.
        per_segment: usize,
    },
    /// The body point is so far from the body's origin that its path overflows.
    PointTooFar {
        /// The point.
        point: [f64; 3],
        /// The parameter u (for samples) or segment index (for the export) where it overflowed.
        at: String,
    },
    /// `--arc-length`: the step is not positive, gives too many rows, or the path's speed is
    /// not finite.
    ArcLength(String),
    /// The output format cannot hold these rows (`--format tum` without times, or with a
    /// point or velocities).
    Format(String),
    /// The output could not be written.
    Io(std::io::Error),
    /// The motion refused an evaluation (a corrupt segment).
    Motion(rational_motion::Error),
}

impl std::fmt::Display for WriteError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::TooManyRows { per_segment } => write!(
                f,
                "--per-segment {per_segment} is too large for this motion (the row count overflows); give a smaller count"
            ),
            Self::PointTooFar { point, at } => write!(
                f,
                "--point {point:?} is too far out: its path is not finite at {at} (the coordinates overflow); give a point within about 1e150 of the body's origin"
            ),
            Self::ArcLength(reason) => write!(
                f,
                "--arc-length: {reason}; give a larger step (at most {MAX_ARC_LENGTH_ROWS} rows)"
            ),
            Self::Format(reason) => f.write_str(reason),
            Self::Io(e) => write!(f, "{e}"),
            Self::Motion(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for WriteError {}

impl From<std::io::Error> for WriteError {
    fn from(e: std::io::Error) -> Self {
        Self::Io(e)
    }
}

impl From<rational_motion::Error> for WriteError {
    fn from(e: rational_motion::Error) -> Self {
        Self::Motion(e)
    }
}

/// Writes the CSV `u,cx,cy,cz,qw,qx,qy,qz` (plus `px,py,pz` for a `point`) at
/// u = j/`per_segment`, j = 0 … N·`per_segment`: the centre, the spline's own quaternion
/// normalised, and the point's position (a `per_segment` of 0 is taken as 1).
///
/// Rows are formatted in chunks of [`CHUNK_ROWS`] (two at a time, the second on a helper
/// thread) and written at once: memory does not grow with the output, and a pipe receives
/// data as soon as the first chunk is ready.
///
/// # Errors
/// [`WriteError::TooManyRows`], [`WriteError::PointTooFar`] (nothing non-finite is ever
/// written), or [`WriteError::Io`] from `out`.
pub fn write_samples(
    m: &RationalMotion,
    per_segment: usize,
    point: Option<&Point3<f64>>,
    out: &mut impl Write,
) -> Result<(), WriteError> {
    let k = per_segment.max(1);
    let mut header = String::from("u,cx,cy,cz,qw,qx,qy,qz");
    if point.is_some() {
        header += ",px,py,pz";
    }
    header.push('\n');
    out.write_all(header.as_bytes())?;
    let total = uniform_row_count(m, per_segment)?;
    let too_far = |u: f64| too_far(point, u);
    // two chunks at a time, the second formatted on a helper thread: on the 2-vCPU CI
    // machine (hyperthreads of one core) this gains about 15 %, on real cores about 2x
    let mut first = Vec::with_capacity(CHUNK_ROWS * 120);
    let mut second = Vec::with_capacity(CHUNK_ROWS * 120);
    let mut start = 0;
    while start < total {
        let mid = (start + CHUNK_ROWS).min(total);
        let end = (mid + CHUNK_ROWS).min(total);
        let (a, b) = std::thread::scope(|scope| {
            let helper = (mid < end).then(|| {
                let second = &mut second;
                scope.spawn(move || format_rows(m, k, point, mid..end, second))
            });
            let a = format_rows(m, k, point, start..mid, &mut first);
            // a panic on the helper is impossible (no indexing can fail there); if it
            // happened anyway, the rows are reported as not finite rather than re-panicking
            let b = helper.map_or(Ok(()), |h| h.join().unwrap_or(Err(f64::NAN)));
            (a, b)
        });
        a.map_err(too_far)?;
        out.write_all(&first)?;
        b.map_err(too_far)?;
        if mid < end {
            out.write_all(&second)?;
        }
        start = end;
    }
    Ok(())
}

/// Writes [`write_samples`]'s rows as NumPy's `.npy` ([`SampleFormat::Npy`]): the header,
/// then each row's numbers as little-endian f64, in chunks of [`CHUNK_ROWS`] rows. The fast
/// path of `sample --format npy --per-segment K`: a pose and a quaternion per row, no text.
///
/// # Errors
/// As [`write_samples`].
pub fn write_samples_npy(
    m: &RationalMotion,
    per_segment: usize,
    point: Option<&Point3<f64>>,
    out: &mut impl Write,
) -> Result<(), WriteError> {
    let k = per_segment.max(1);
    let total = uniform_row_count(m, per_segment)?;
    match point {
        Some(_) => npy_rows::<11>(m, k, point, total, out),
        None => npy_rows::<8>(m, k, point, total, out),
    }
}

/// [`write_samples_npy`] for rows of `W` numbers (8, or 11 with a point): the width a
/// constant, so that a row is one fixed-size move and its bytes one flat pass the compiler
/// turns into vector moves (a row's numbers copied one by one through slices of the row's
/// bytes cost three quarters of the row's instructions).
fn npy_rows<const W: usize>(
    m: &RationalMotion,
    k: usize,
    point: Option<&Point3<f64>>,
    total: usize,
    out: &mut impl Write,
) -> Result<(), WriteError> {
    out.write_all(&npy_header(total, W))?;
    let chunk_rows = CHUNK_ROWS.min(total);
    let mut numbers = vec![[0.0f64; W]; chunk_rows];
    let mut buf = vec![0u8; chunk_rows * W * 8];
    let mut start = 0;
    while start < total {
        let end = (start + CHUNK_ROWS).min(total);
        let numbers = &mut numbers[..end - start];
        let mut rows = numbers.iter_mut();
        uniform_rows::<W>(m, k, point, start..end, |values| {
            if let Some(row) = rows.next() {
                *row = *values;
            }
        })
        .map_err(|u| too_far(point, u))?;
        let bytes = &mut buf[..numbers.len() * W * 8];
        for (b, row) in bytes.chunks_exact_mut(W * 8).zip(numbers.iter()) {
            for (i, v) in row.iter().enumerate() {
                b[8 * i..8 * i + 8].copy_from_slice(&v.to_le_bytes());
            }
        }
        out.write_all(bytes)?;
        start = end;
    }
    Ok(())
}

/// Rows formatted per chunk: about 1 MB of text, so that a pipe gets data at once and
/// memory stays bounded.
pub const CHUNK_ROWS: usize = 8192;

/// The error of a row that is not finite at u: the point (or the centre) too far out.
fn too_far(point: Option<&Point3<f64>>, u: f64) -> WriteError {
    WriteError::PointTooFar {
        point: point.map_or([0.0; 3], |p| [p.x, p.y, p.z]),
        at: format!("u = {u}"),
    }
}

/// The number of rows of a uniform sampling with `per_segment` rows per segment (0 taken as
/// 1): N·K + 1.
fn uniform_row_count(m: &RationalMotion, per_segment: usize) -> Result<usize, WriteError> {
    m.segment_count()
        .checked_mul(per_segment.max(1))
        .and_then(|r| r.checked_add(1))
        .ok_or(WriteError::TooManyRows { per_segment })
}

/// Rows `rows` of a uniform sampling with `k` rows per segment, as both fast paths (CSV
/// and `.npy`) write them, each given to `emit`: `u, cx, cy, cz, qw, qx, qy, qz` and, for a
/// `point`, `px, py, pz` (8 or 11 values), the pose's unit quaternion (the spline's own,
/// normalised); row `j` is at u = ⌊j/k⌋ + (j mod k)/k and the last row at u = N exactly.
/// Returns u where a value is not finite.
fn uniform_rows<const W: usize>(
    m: &RationalMotion,
    k: usize,
    point: Option<&Point3<f64>>,
    rows: std::ops::Range<usize>,
    mut emit: impl FnMut(&[f64; W]),
) -> Result<(), f64> {
    let n = m.segment_count();
    let kf = k as f64;
    // ⌊j/k⌋ and j mod k carried along instead of divided out per row: a 64-bit division
    // takes 40–90 cycles, more than the pose itself
    let (mut whole, mut rest) = (rows.start / k, rows.start % k);
    // a block of parameters at a time, whose poses the library's batch evaluates side by
    // side on the vector instructions (`RationalMotion::poses_into`), then the block's rows
    const BLOCK: usize = 256;
    let mut us = [0.0; BLOCK];
    let mut poses = [Isometry3::identity(); BLOCK];
    let mut j = rows.start;
    while j < rows.end {
        let m_rows = (rows.end - j).min(BLOCK);
        for u in &mut us[..m_rows] {
            *u = if j == n * k {
                n as f64
            } else {
                whole as f64 + rest as f64 / kf
            };
            rest += 1;
            if rest == k {
                (whole, rest) = (whole + 1, 0);
            }
            j += 1;
        }
        let (us, poses) = (&us[..m_rows], &mut poses[..m_rows]);
        m.poses_into(us, poses).map_err(|_| us[0])?;
        for (u, pose) in us.iter().zip(poses.iter()) {
            // the pose's own unit quaternion and centre: one evaluation of q, as `pose`
            // gives them
            let q = pose.rotation.quaternion();
            let c = pose.translation.vector;
            let mut values = [0.0; W];
            for (v, x) in values
                .iter_mut()
                .zip([*u, c.x, c.y, c.z, q.w, q.i, q.j, q.k])
            {
                *v = x;
            }
            if let (Some(p), Some(tail)) = (point, values.get_mut(8..11)) {
                let x = pose.transform_point(p);
                tail.copy_from_slice(&[x.x, x.y, x.z]);
            }
            if !values.iter().all(|v| v.is_finite()) {
                return Err(*u);
            }
            emit(&values);
        }
    }
    Ok(())
}

/// Formats rows `lo..hi` of a uniform sampling with `k` rows per segment into `buf` (CSV,
/// shortest round-trip numbers), or returns the parameter of the first row that is not
/// finite.
fn format_rows(
    m: &RationalMotion,
    k: usize,
    point: Option<&Point3<f64>>,
    rows: std::ops::Range<usize>,
    buf: &mut Vec<u8>,
) -> Result<(), f64> {
    let mut numbers = zmij::Buffer::new();
    buf.clear();
    // the row is assembled in one stack buffer (25 bytes per number at most, zeroed once,
    // not per row) and appended at once: a library copy per number cost a quarter of the
    // time
    let mut row = [0u8; 11 * 26];
    match point {
        Some(_) => csv_rows::<11>(m, k, point, rows, buf, &mut numbers, &mut row),
        None => csv_rows::<8>(m, k, point, rows, buf, &mut numbers, &mut row),
    }
}

/// [`format_rows`] for rows of `W` numbers.
fn csv_rows<const W: usize>(
    m: &RationalMotion,
    k: usize,
    point: Option<&Point3<f64>>,
    rows: std::ops::Range<usize>,
    buf: &mut Vec<u8>,
    numbers: &mut zmij::Buffer,
    row: &mut [u8; 11 * 26],
) -> Result<(), f64> {
    uniform_rows::<W>(m, k, point, rows, |values| {
        let n = text_line(numbers, row, values.iter().copied(), b',');
        buf.extend_from_slice(&row[..n]);
    })
}

/// `values` as one text line at the start of `line`: shortest round-trip numbers joined by
/// `separator` and a newline, each copied with [`put`]'s fixed-length moves. Returns the
/// line's length. `line` holds 26 bytes a value.
#[inline]
fn text_line(
    numbers: &mut zmij::Buffer,
    line: &mut [u8],
    values: impl IntoIterator<Item = f64>,
    separator: u8,
) -> usize {
    let mut n = 0;
    for (i, v) in values.into_iter().enumerate() {
        if i > 0 {
            line[n] = separator;
            n += 1;
        }
        let text = numbers.format_finite(v).as_bytes();
        put(line, n, text);
        n += text.len();
    }
    line[n] = b'\n';
    n + 1
}

/// Copies `text` (at most 25 bytes) into `row` at `n` with fixed-length moves: two
/// overlapping 16- or 8-byte copies cover any length from 8 to 32, so a number costs two
/// moves instead of a byte loop over its tail (callgrind: the CSV row's work outside the
/// digits and the pose, 750 instructions with the row zeroed each time, is now 377).
#[inline]
fn put(row: &mut [u8], n: usize, text: &[u8]) {
    let len = text.len();
    if len >= 16 {
        row[n..n + 16].copy_from_slice(&text[..16]);
        row[n + len - 16..n + len].copy_from_slice(&text[len - 16..]);
    } else if len >= 8 {
        row[n..n + 8].copy_from_slice(&text[..8]);
        row[n + len - 8..n + len].copy_from_slice(&text[len - 8..]);
    } else {
        for (d, s) in row[n..n + len].iter_mut().zip(text) {
            *d = *s;
        }
    }
}

/// Which rows [`write_samples_with`] writes.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum SampleRows {
    /// u = j/K, j = 0 … N·K.
    PerSegment(usize),
    /// At the given times (a motion with times; each within its time range).
    Times(Vec<f64>),
    /// τ = τ₀ + j·dt up to the last key time (a motion with times), and the last time.
    Time {
        /// The time step.
        dt: f64,
    },
    /// Equal steps of arc length along the point's (or the centre's) path, and its end.
    ArcLength {
        /// The arc-length step.
        step: f64,
    },
}

/// The most rows `--arc-length` writes (its parameters are computed first: 8 bytes each).
pub const MAX_ARC_LENGTH_ROWS: usize = 10_000_000;

/// The file format of `ratmotion sample`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum SampleFormat {
    /// CSV with a header naming the columns.
    Csv,
    /// NumPy's `.npy` (version 1.0): one little-endian f64 array of shape (rows, columns),
    /// the columns of the CSV in their order (`numpy.load` reads it).
    Npy,
    /// TUM's trajectory format, `timestamp tx ty tz qx qy qz qw` a line (the centre and the
    /// rotation scalar last): sampling by time only, no point or velocity columns.
    Tum,
}

/// The columns of [`write_samples_with`]'s rows, in order.
pub fn sample_columns(rows: &SampleRows, point: bool, velocities: bool) -> Vec<&'static str> {
    let mut columns = Vec::new();
    if rows.timed() {
        columns.push("time");
    }
    if matches!(rows, SampleRows::ArcLength { .. }) {
        columns.push("s");
    }
    columns.extend(["u", "cx", "cy", "cz", "qw", "qx", "qy", "qz"]);
    if point {
        columns.extend(["px", "py", "pz"]);
    }
    // the header says the velocities' unit: per time unit only beside a time column, else
    // per unit of the motion's parameter u (`_du`), never per-u values under per-time names
    if velocities && rows.timed() {
        columns.extend(["vx", "vy", "vz", "wx", "wy", "wz"]);
    } else if velocities {
        columns.extend(["vx_du", "vy_du", "vz_du", "wx_du", "wy_du", "wz_du"]);
    }
    columns
}

impl SampleRows {
    /// Whether the rows are at times (and have a `time` column).
    pub fn timed(&self) -> bool {
        matches!(self, SampleRows::Time { .. } | SampleRows::Times(_))
    }
}

/// Writes samples with optional velocity columns and sampling by time as CSV:
/// `[time,]u,cx,cy,cz,qw,qx,qy,qz[,px,py,pz][,vx,vy,vz,wx,wy,wz]` ([`sample_columns`]).
/// The velocities are the point's (or the centre's) linear velocity and the fixed-frame
/// angular velocity, per time unit when sampling by time (`vx` … `wz`), else per unit of u
/// (`vx_du` … `wz_du`).
///
/// # Errors
/// [`WriteError::PointTooFar`] for a non-finite value, [`WriteError::Motion`] for a motion
/// without times sampled by time, [`WriteError::Io`] from `out`.
pub fn write_samples_with(
    m: &RationalMotion,
    rows: SampleRows,
    point: Option<&Point3<f64>>,
    velocities: bool,
    out: &mut impl Write,
) -> Result<(), WriteError> {
    write_samples_as(m, rows, point, velocities, SampleFormat::Csv, out).map(|_| ())
}

/// [`write_samples_with`] in any [`SampleFormat`]; returns the number of rows written.
///
/// # Errors
/// As [`write_samples_with`]; [`WriteError::Format`] for TUM with rows not at times, a
/// point or velocities.
pub fn write_samples_as(
    m: &RationalMotion,
    rows: SampleRows,
    point: Option<&Point3<f64>>,
    velocities: bool,
    format: SampleFormat,
    out: &mut impl Write,
) -> Result<usize, WriteError> {
    let columns = sample_columns(&rows, point.is_some(), velocities);
    if format == SampleFormat::Tum {
        if !rows.timed() {
            return Err(WriteError::Format(
                "--format tum writes a time a line: sample with --dt or --times".into(),
            ));
        }
        if point.is_some() || velocities {
            return Err(WriteError::Format(
                "--format tum holds the pose only (timestamp tx ty tz qx qy qz qw): leave out --point and --velocities, or write csv or npy".into(),
            ));
        }
    }
    // rows are produced lazily (memory does not grow with the count): (time, s, u), the
    // time only when sampling by time, the arc length only along it; and their count,
    // which the .npy header states before them
    let (count, params): (usize, Box<Params<'_>>) = match rows {
        SampleRows::PerSegment(k) => {
            let count = uniform_row_count(m, k)?;
            (
                count,
                Box::new(m.uniform_parameters(k).map(|u| (None, None, u))),
            )
        }
        SampleRows::Times(times) => (
            times.len(),
            Box::new(times.into_iter().map(|t| (Some(t), None, t))),
        ),
        SampleRows::Time { dt } => {
            let (a, b) = m.time_range().ok_or_else(|| {
                WriteError::Motion(rational_motion::Error::NoTime(
                    "the motion has no times".into(),
                ))
            })?;
            let steps = ((b - a) / dt).floor() as usize;
            let last = (a + steps as f64 * dt < b).then_some(b);
            (
                steps + 1 + usize::from(last.is_some()),
                Box::new(
                    (0..=steps)
                        .map(move |j| (a + j as f64 * dt).min(b))
                        .chain(last)
                        .map(|t| (Some(t), None, t)),
                ),
            )
        }
        SampleRows::ArcLength { step } => {
            let p = point.copied().unwrap_or_else(Point3::origin);
            let speed = |u: f64| m.point_velocity(u, p).map_or(f64::NAN, |v| v.norm());
            // the default 16 cells per segment: each a 10-point Gauss rule on a smooth speed
            let steps = rational_motion::nurbs::ArcLengthSteps::new(step)
                .with_max_samples(MAX_ARC_LENGTH_ROWS);
            let us = rational_motion::nurbs::equal_arc_length(
                speed,
                [0.0, m.segment_count() as f64],
                &steps,
            )
            .map_err(|e| {
                WriteError::ArcLength(match e {
                    rational_motion::nurbs::ArcLengthError::TooManySamples {
                        step,
                        max_samples,
                        length,
                    } => format!(
                        "the step {} gives more than {max_samples} samples along a path of length {}",
                        crate::error::given(step),
                        crate::error::num(length)
                    ),
                    e => e.to_string(),
                })
            })?;
            (
                us.len(),
                Box::new(us.into_iter().map(|(s, u)| (None, Some(s), u))),
            )
        }
    };
    // the header only once the rows can be made: a refused `--arc-length` or `--dt` on a
    // motion without times writes nothing, not a header without rows
    match format {
        SampleFormat::Csv => out.write_all(format!("{}\n", columns.join(",")).as_bytes())?,
        SampleFormat::Npy => out.write_all(&npy_header(count, columns.len()))?,
        SampleFormat::Tum => out.write_all(b"# timestamp tx ty tz qx qy qz qw\n")?,
    }
    let mut written = 0;
    // a block of rows at a time: their parameters, then (without velocities) their poses
    // from the library's vectorised batch, as the uniform fast paths take them (a pose and
    // a quaternion per row one at a time through `state` cost 6–7 times as much)
    const BLOCK: usize = 256;
    let mut params = params;
    let mut block: Vec<(Option<f64>, Option<f64>, f64)> = Vec::with_capacity(BLOCK);
    let (mut us, mut dus) = ([0.0; BLOCK], [0.0; BLOCK]);
    let mut poses = [Isometry3::identity(); BLOCK];
    let mut states = [rational_motion::State {
        pose: Isometry3::identity(),
        linear_velocity: Default::default(),
        angular_velocity: Default::default(),
    }; BLOCK];
    let (mut hint, last) = (0, m.segment_count() as f64);
    // the rows' values, a chunk at a time, then formatted (`write_rows`)
    let mut pending: Vec<Row> = Vec::with_capacity(CHUNK_ROWS);
    let mut halves = [
        Vec::with_capacity(CHUNK_ROWS * 100),
        Vec::with_capacity(CHUNK_ROWS * 100),
    ];
    loop {
        block.clear();
        block.extend(params.by_ref().take(BLOCK));
        let n = block.len();
        if n == 0 {
            break;
        }
        for ((row, u), du) in block.iter().zip(&mut us).zip(&mut dus) {
            (*u, *du) = match (row.0, m.time_map()) {
                // the time map's piece from the previous row's (times that increase: two
                // comparisons, not a search), u held to the motion's range against a
                // rounding error at its ends, and du/dτ for the velocities; a time outside
                // the map's range (or NaN) is refused by `parameter_at_time`
                (Some(t), Some(map)) if within(t, map.range()) => {
                    let (l, u) = map.piece_value_from(hint, t);
                    hint = l;
                    let du = if velocities {
                        map.slope_on_piece(l, t)
                    } else {
                        1.0
                    };
                    (u.clamp(0.0, last), du)
                }
                (Some(t), _) => m.parameter_at_time(t)?,
                (None, _) => (row.2, 1.0),
            };
        }
        // the block's poses (with velocities its states, whose poses are the same) from the
        // library's batch
        if velocities {
            m.states_into(&us[..n], &mut states[..n])?;
        } else {
            m.poses_into(&us[..n], &mut poses[..n])?;
        }
        for (j, &(time, arc, _)) in block.iter().enumerate() {
            let (u, du) = (us[j], dus[j]);
            let (pose, state) = if velocities {
                (states[j].pose, Some(&states[j]))
            } else {
                (poses[j], None)
            };
            // the pose's own unit quaternion (the spline's, normalised), as every row writes it
            let q = pose.rotation.quaternion();
            let c = pose.translation.vector;
            // at most 1 + 1 + 8 + 3 + 6 numbers, on the stack (no allocation per row)
            let mut row = [0.0f64; 20];
            let mut len = 0;
            let mut push = |xs: &[f64]| {
                row[len..len + xs.len()].copy_from_slice(xs);
                len += xs.len();
            };
            if let Some(t) = time {
                push(&[t]);
            }
            if let Some(s) = arc {
                push(&[s]);
            }
            push(&[u, c.x, c.y, c.z, q.w, q.i, q.j, q.k]);
            let p = point.copied().unwrap_or_else(Point3::origin);
            if point.is_some() {
                let x = pose.transform_point(&p);
                push(&[x.x, x.y, x.z]);
            }
            if let Some(s) = state {
                // the centre's velocity is the state's; a point's adds the rotation's part,
                // ω × Rp from the same state (not the segment evaluated again)
                let v = match point {
                    Some(_) => s.point_velocity(&p),
                    None => s.linear_velocity,
                } * du;
                let w = s.angular_velocity * du;
                push(&[v.x, v.y, v.z, w.x, w.y, w.z]);
            }
            let values = &row[..len];
            if values.iter().any(|x| !x.is_finite()) {
                return Err(too_far(point, u));
            }
            if format == SampleFormat::Npy {
                // bytes at once into the first buffer: nothing to share out, and a copy
                // through `pending` cost a quarter of a row
                let mut bytes = [0u8; 20 * 8];
                for (b, v) in bytes.chunks_exact_mut(8).zip(&row[..len]) {
                    b.copy_from_slice(&v.to_le_bytes());
                }
                halves[0].extend_from_slice(&bytes[..len * 8]);
            } else {
                pending.push(Row { values: row, len });
            }
            written += 1;
        }
        if pending.len() >= CHUNK_ROWS {
            write_rows(&pending, format, &mut halves, out)?;
            pending.clear();
        } else if halves[0].len() >= CHUNK_ROWS * 8 * 20 {
            out.write_all(&halves[0])?;
            halves[0].clear();
        }
    }
    if format == SampleFormat::Npy {
        out.write_all(&halves[0])?;
    } else {
        write_rows(&pending, format, &mut halves, out)?;
    }
    Ok(written)
}

/// One row of [`write_samples_as`]: its first `len` values.
#[derive(Clone, Copy)]
struct Row {
    values: [f64; 20],
    len: usize,
}

/// Writes `rows` to `out` as `format`'s text (CSV or TUM), formatted in two halves, the
/// second on a helper thread (formatting is most of a text row's cost: nine shortest
/// round-trip numbers), into the two buffers `halves`.
fn write_rows(
    rows: &[Row],
    format: SampleFormat,
    halves: &mut [Vec<u8>; 2],
    out: &mut impl Write,
) -> Result<(), WriteError> {
    // a helper thread (its start costs tens of microseconds) pays from about a thousand rows
    const ONE_THREAD_ROWS: usize = 1024;
    let [first, second] = halves;
    let tum = format == SampleFormat::Tum;
    let mid = if rows.len() < ONE_THREAD_ROWS {
        rows.len()
    } else {
        rows.len() / 2
    };
    let (a, b) = rows.split_at(mid);
    let joined = std::thread::scope(|scope| {
        let helper = (!b.is_empty()).then(|| scope.spawn(|| format_values(b, tum, second)));
        format_values(a, tum, first);
        helper.map_or(Ok(()), |h| h.join())
    });
    // formatting cannot panic (no indexing fails there); if the helper did anyway, an error,
    // not rows left out or a second panic
    if joined.is_err() {
        return Err(WriteError::Io(std::io::Error::other(
            "the thread formatting the rows failed",
        )));
    }
    out.write_all(first)?;
    if !b.is_empty() {
        out.write_all(second)?;
    }
    Ok(())
}

/// `rows` as text lines into `buf` (cleared first): TUM's (`tum`, space-separated, the
/// quaternion scalar last) or CSV's ([`text_line`]).
fn format_values(rows: &[Row], tum: bool, buf: &mut Vec<u8>) {
    // time, cx, cy, cz, qx, qy, qz, qw: TUM's order puts the scalar last
    const TUM_ORDER: [usize; 8] = [0, 2, 3, 4, 6, 7, 8, 5];
    let mut numbers = zmij::Buffer::new();
    let mut line = [0u8; 20 * 26];
    buf.clear();
    for row in rows {
        let values = &row.values[..row.len];
        let n = if tum {
            text_line(
                &mut numbers,
                &mut line,
                TUM_ORDER.iter().map(|&k| values[k]),
                b' ',
            )
        } else {
            text_line(&mut numbers, &mut line, values.iter().copied(), b',')
        };
        buf.extend_from_slice(&line[..n]);
    }
}

/// Whether `t` lies within `range` (false for NaN).
fn within(t: f64, (a, b): (f64, f64)) -> bool {
    t >= a && t <= b
}

/// The rows of a sampling: (time, arc length, u or the time), each where it applies.
type Params<'a> = dyn Iterator<Item = (Option<f64>, Option<f64>, f64)> + 'a;

/// The header of a version 1.0 `.npy` file holding a C-ordered little-endian f64 array of
/// shape (rows, columns): the magic string, the version, the header's length, and the
/// dictionary padded with spaces to a multiple of 64 bytes, as NumPy's format requires.
pub fn npy_header(rows: usize, columns: usize) -> Vec<u8> {
    let dict =
        format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, {columns}), }}");
    // magic (6) + version (2) + length (2) + dictionary + padding + newline
    let unpadded = 10 + dict.len() + 1;
    let padding = (64 - unpadded % 64) % 64;
    let length = dict.len() + padding + 1;
    let mut out = Vec::with_capacity(10 + length);
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&u16::try_from(length).unwrap_or(u16::MAX).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out.extend(std::iter::repeat_n(b' ', padding));
    out.push(b'\n');
    out
}

/// What `ratmotion export` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ExportFormat {
    /// Versioned JSON: per point, its path as rational Bézier pieces of degree six (one
    /// per segment, or several where a segment was split to keep the weights positive).
    Json,
    /// Versioned JSON: per point, one rational B-spline (degree, knots, poles, weights,
    /// the continuity at each knot); and the motion itself (control quaternions, the
    /// centre's numerator and denominator, the orientations at the positions).
    Nurbs,
    /// STEP (ISO 10303-21, AP214): one rational B-spline curve per point.
    Step,
    /// IGES 5.3: one entity 126 per point.
    Iges,
}

/// The export's identification: a file of this format and version.
pub const EXPORT_FORMAT: &str = "rational-motion-export";
/// The export's version (1 was the single-point per-segment form without metadata).
pub const EXPORT_VERSION: u32 = 2;

#[derive(Serialize)]
struct ExportHeader {
    format: &'static str,
    version: u32,
    kind: &'static str,
    units: &'static str,
    fit: FitRecord,
    degree: usize,
    note: &'static str,
}

#[derive(Serialize)]
struct FitRecord {
    method: String,
    delta: f64,
    frame: String,
    segments: usize,
}

#[derive(Serialize)]
struct BezierPieceOut {
    segment: usize,
    u: [f64; 2],
    t: [f64; 2],
    /// The times at the piece's ends (timed motions only).
    #[serde(skip_serializing_if = "Option::is_none")]
    time: Option<[f64; 2]>,
    control_points: Vec<[f64; 3]>,
    weights: Vec<f64>,
}

#[derive(Serialize)]
struct KnotOut {
    knot: f64,
    u: f64,
    /// The time the motion reaches the knot (timed motions only).
    #[serde(skip_serializing_if = "Option::is_none")]
    time: Option<f64>,
    junction: bool,
    continuity: &'static str,
    tangent_angle: f64,
}

#[derive(Serialize)]
struct NurbsOut {
    point: [f64; 3],
    degree: usize,
    knots: Vec<f64>,
    poles: Vec<[f64; 3]>,
    weights: Vec<f64>,
    knot_continuity: Vec<KnotOut>,
    split_segments: usize,
}

#[derive(Serialize)]
struct MotionSegmentOut {
    u: [f64; 2],
    control_quaternions: Vec<[f64; 4]>,
    centre_numerator: Vec<[f64; 3]>,
    centre_denominator: Vec<f64>,
}

#[derive(Serialize)]
struct OrientationOut {
    position: usize,
    u: f64,
    /// The position's time (timed motions only).
    #[serde(skip_serializing_if = "Option::is_none")]
    time: Option<f64>,
    quaternion: [f64; 4],
}

/// The name of a knot's continuity in the export.
fn continuity_name(c: rational_motion::nurbs::KnotContinuity) -> &'static str {
    use rational_motion::nurbs::KnotContinuity;
    match c {
        KnotContinuity::C1 => "C1",
        KnotContinuity::G1 => "G1",
        _ => "C0",
    }
}

fn json_line<T: Serialize>(value: &T, text: &mut Vec<u8>) -> Result<(), WriteError> {
    serde_json::to_writer(&mut *text, value).map_err(std::io::Error::other)?;
    Ok(())
}

/// `Ok` when every value is finite, else the error naming the point and where (`at`,
/// formatted only then).
fn finite_or_far(
    point: &Point3<f64>,
    at: impl FnOnce() -> String,
    mut values: impl Iterator<Item = f64>,
) -> Result<(), WriteError> {
    if values.all(f64::is_finite) {
        Ok(())
    } else {
        Err(WriteError::PointTooFar {
            point: [point.x, point.y, point.z],
            at: at(),
        })
    }
}

/// Writes the paths of `points` in `format`; `unit` is the coordinates' length unit (STEP
/// and IGES declare it, the JSON header names it `"mm"` or `"m"`).
///
/// JSON and NURBS JSON are streamed: the header, then one piece or one path per line.
///
/// # Errors
/// [`WriteError::PointTooFar`] when a control point overflows, [`WriteError::Motion`] for
/// a segment whose weights cannot be made positive, [`WriteError::Io`] from `out`.
pub fn write_export(
    m: &RationalMotion,
    points: &[Point3<f64>],
    format: ExportFormat,
    unit: LengthUnit,
    out: &mut impl Write,
) -> Result<(), WriteError> {
    let options = rational_motion::cad::CadOptions::DEFAULT.with_unit(unit);
    write_export_with(m, points, format, &options, out)
}

/// The CAD options of an export written to `output` in `unit`: the headers record the
/// file's own name (`paths` for standard output) and the time it is written, or
/// `SOURCE_DATE_EPOCH` when that is set to a number (the reproducible-builds convention, so
/// that builds and tests can write byte-identical files). `ratmotion export` and the Python
/// bindings' `Motion.export` both take theirs from here.
pub fn export_options(
    output: Option<&std::path::Path>,
    unit: LengthUnit,
) -> rational_motion::cad::CadOptions {
    let name = output
        .and_then(std::path::Path::file_name)
        .map_or_else(|| "paths".to_string(), |n| n.to_string_lossy().into_owned());
    let seconds = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs())
        });
    rational_motion::cad::CadOptions::DEFAULT
        .with_unit(unit)
        .with_file_name(name)
        .with_timestamp(rational_motion::cad::Timestamp::from_unix(seconds))
}

/// [`write_export`] with every CAD option: the unit, and for STEP and IGES the tolerance,
/// the file name and the time their headers record.
///
/// # Errors
/// As [`write_export`].
pub fn write_export_with(
    m: &RationalMotion,
    points: &[Point3<f64>],
    format: ExportFormat,
    options: &rational_motion::cad::CadOptions,
    out: &mut impl Write,
) -> Result<(), WriteError> {
    let unit = options.unit;
    let info = m.info();
    let fit = FitRecord {
        method: crate::output::method_words(&info.method),
        delta: info.delta,
        frame: info.frame.to_string(),
        segments: m.segment_count(),
    };
    match format {
        ExportFormat::Step | ExportFormat::Iges => {
            let mut paths = Vec::with_capacity(points.len());
            for p in points {
                paths.push(nurbs_of(m, p)?);
            }
            let text = if format == ExportFormat::Step {
                rational_motion::cad::step(&paths, options)
            } else {
                rational_motion::cad::iges(&paths, options)
            };
            out.write_all(text.as_bytes())?;
            Ok(())
        }
        ExportFormat::Json | ExportFormat::Nurbs => {
            let bezier = format == ExportFormat::Json;
            let header = ExportHeader {
                format: EXPORT_FORMAT,
                version: EXPORT_VERSION,
                kind: if bezier { "bezier" } else { "nurbs" },
                units: unit.symbol(),
                fit,
                degree: 6,
                note: if bezier { BEZIER_NOTE } else { NURBS_NOTE },
            };
            // the header's fields, then one path per point (its pieces one per line), then
            // the motion itself
            let mut text = header_open(&header)?;
            text.extend_from_slice(b",\"paths\":[\n");
            out.write_all(&text)?;
            for (i, p) in points.iter().enumerate() {
                text.clear();
                if i > 0 {
                    text.extend_from_slice(b",\n");
                }
                if bezier {
                    out.write_all(&text)?;
                    write_bezier_path(m, p, out)?;
                } else {
                    json_line(&nurbs_path(m, p)?, &mut text)?;
                    out.write_all(&text)?;
                }
            }
            out.write_all(b"\n],\"motion\":")?;
            write_motion(m, out)?;
            out.write_all(b"}\n")?;
            Ok(())
        }
    }
}

const BEZIER_NOTE: &str = "per point, its path as rational Bézier pieces of degree 6: piece k covers the motion's u in [u0, u1] (segment t in [t0, t1]; for a motion with times, the times [time0, time1]); weights are the Bernstein coefficients of |q|^2 (all positive: segments whose coefficients are not are split)";

const NURBS_NOTE: &str = "per point, one clamped rational B-spline of degree 6 (full knot vector, poles, positive weights) and the continuity at each interior knot: C1 (homogeneous form C1, knot multiplicity 5), G1 (tangent continuous, multiplicity 6) or C0 (a kink); u is the motion's parameter at the knot and time (for a motion with times) the time it is reached";

/// One point's path as rational Bézier pieces: `{"point": …, "pieces": [one per line]}`.
fn write_bezier_path(
    m: &RationalMotion,
    p: &Point3<f64>,
    out: &mut impl Write,
) -> Result<(), WriteError> {
    let mut text = Vec::with_capacity(4096);
    text.extend_from_slice(b"{\"point\":");
    json_line(&[p.x, p.y, p.z], &mut text)?;
    text.extend_from_slice(b",\"pieces\":[\n");
    out.write_all(&text)?;
    let mut first = true;
    for k in 0..m.segment_count() {
        for piece in m.bezier_pieces(k, *p)? {
            let b = piece.curve();
            let numbers = b
                .control_points
                .iter()
                .flat_map(|c| [c.x, c.y, c.z])
                .chain(b.weights);
            finite_or_far(p, || format!("segment {k}"), numbers)?;
            let u0 = k as f64;
            let u = [u0 + piece.t[0], u0 + piece.t[1]];
            let item = BezierPieceOut {
                segment: k,
                u,
                t: piece.t,
                time: m
                    .time_at_parameter(u[0])
                    .zip(m.time_at_parameter(u[1]))
                    .map(|(a, b)| [a, b]),
                control_points: b.control_points.iter().map(|c| [c.x, c.y, c.z]).collect(),
                weights: b.weights.to_vec(),
            };
            text.clear();
            if !first {
                text.extend_from_slice(b",\n");
            }
            first = false;
            json_line(&item, &mut text)?;
            out.write_all(&text)?;
        }
    }
    out.write_all(b"\n]}")?;
    Ok(())
}

/// One point's path as one NURBS, with the continuity at each knot.
fn nurbs_path(m: &RationalMotion, p: &Point3<f64>) -> Result<NurbsOut, WriteError> {
    let path = nurbs_of(m, p)?;
    let c = path.curve();
    let item = NurbsOut {
        point: [p.x, p.y, p.z],
        degree: c.degree(),
        knots: c.knots().to_vec(),
        poles: c.poles().iter().map(|x| [x.x, x.y, x.z]).collect(),
        weights: c.weights(),
        knot_continuity: path
            .knots()
            .iter()
            .map(|k| KnotOut {
                knot: k.knot,
                u: k.motion_u,
                time: m.time_at_parameter(k.motion_u),
                junction: k.junction,
                continuity: continuity_name(k.continuity),
                tangent_angle: k.tangent_angle,
            })
            .collect(),
        split_segments: path.splits().0,
    };
    Ok(item)
}

/// The header object without its closing brace, so that arrays can follow.
fn header_open(header: &ExportHeader) -> Result<Vec<u8>, WriteError> {
    let head = serde_json::to_string(header).map_err(std::io::Error::other)?;
    let mut text = Vec::with_capacity(4096);
    text.extend_from_slice(head.trim_end_matches('}').as_bytes());
    Ok(text)
}

/// The path of `p` as one NURBS, with a point too far out named.
fn nurbs_of(m: &RationalMotion, p: &Point3<f64>) -> Result<rational_motion::PathNurbs, WriteError> {
    m.nurbs(*p).map_err(|e| match e {
        rational_motion::Error::NotExportable { .. } => WriteError::PointTooFar {
            point: [p.x, p.y, p.z],
            at: "its control points".into(),
        },
        other => WriteError::Motion(other),
    })
}

/// The motion itself for robotics users: per segment the Bézier control quaternions of
/// q and the Bernstein coefficients of the centre's numerator w and denominator r
/// (c = w/r, R = M(q)/|q|² exactly), and the unit orientation at every position.
fn write_motion(m: &RationalMotion, out: &mut impl Write) -> Result<(), WriteError> {
    use rational_motion::poly::to_bernstein;
    out.write_all(b"{\"note\":\"the rational motion per segment on the motion's u: rotation M(q)/|q|^2 with q the cubic of these Bezier control quaternions (scalar first), centre w/r with these Bernstein coefficients of degree 6; orientations are unit quaternions at the positions\",\"segments\":[\n")?;
    let mut text = Vec::with_capacity(4096);
    for (k, seg) in m.segments().iter().enumerate() {
        let q = m.control_quaternions(k)?;
        let w = to_bernstein(seg.w());
        let r = to_bernstein(seg.r());
        let item = MotionSegmentOut {
            u: [k as f64, (k + 1) as f64],
            control_quaternions: q.iter().map(|x| [x.w, x.i, x.j, x.k]).collect(),
            centre_numerator: w.iter().map(|x| [x.x, x.y, x.z]).collect(),
            centre_denominator: r.to_vec(),
        };
        text.clear();
        if k > 0 {
            text.extend_from_slice(b",\n");
        }
        json_line(&item, &mut text)?;
        out.write_all(&text)?;
    }
    out.write_all(b"\n],\"orientations\":[\n")?;
    // position i sits at the i-th key parameter in either layout
    let keys: Vec<(usize, f64)> = m.key_parameters().into_iter().enumerate().collect();
    for (i, (position, u)) in keys.iter().enumerate() {
        let pose = m.pose(*u)?;
        let q = pose.rotation;
        let item = OrientationOut {
            position: *position,
            u: *u,
            time: m.time_at_parameter(*u),
            quaternion: [q.w, q.i, q.j, q.k],
        };
        text.clear();
        if i > 0 {
            text.extend_from_slice(b",\n");
        }
        json_line(&item, &mut text)?;
        out.write_all(&text)?;
    }
    out.write_all(b"\n]")?;
    // a motion with times: its time map's points (each position's time and parameter); the
    // motion file holds the map whole (version 4: its knots, from which it is rebuilt)
    if let Some(map) = m.time_map() {
        #[derive(Serialize)]
        struct TimeMapOut<'a> {
            note: &'static str,
            times: &'a [f64],
            u: &'a [f64],
        }
        text.clear();
        text.extend_from_slice(b",\"time_map\":");
        json_line(
            &TimeMapOut {
                note: "the motion passes u[i] at times[i]; between them u(time) is the motion file's time map (increasing; in the key layout the line between the points)",
                times: map.times(),
                u: map.values(),
            },
            &mut text,
        )?;
        out.write_all(&text)?;
    }
    out.write_all(b"}")?;
    Ok(())
}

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
use rational_motion::nalgebra::Point3;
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
    let total = m
        .segment_count()
        .checked_mul(k)
        .and_then(|r| r.checked_add(1))
        .ok_or(WriteError::TooManyRows { per_segment })?;
    let too_far = |u: f64| WriteError::PointTooFar {
        point: point.map_or([0.0; 3], |p| [p.x, p.y, p.z]),
        at: format!("u = {u}"),
    };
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

/// Rows formatted per chunk: about 1 MB of text, so that a pipe gets data at once and
/// memory stays bounded.
pub const CHUNK_ROWS: usize = 8192;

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
    let last = m.segment_count() * k;
    buf.clear();
    for j in rows {
        let u = if j == last {
            m.segment_count() as f64
        } else {
            (j / k) as f64 + (j % k) as f64 / k as f64
        };
        let (seg, t) = m.locate(u).map_err(|_| u)?;
        let s = &m.segments()[seg];
        let pose = s.pose(t);
        let q = s.q().eval(t);
        let q = q / q.norm();
        let c = pose.translation.vector;
        let mut values = [u, c.x, c.y, c.z, q.w, q.i, q.j, q.k, 0.0, 0.0, 0.0];
        let width = match point {
            Some(p) => {
                let x = pose.transform_point(p);
                values[8..11].copy_from_slice(&[x.x, x.y, x.z]);
                11
            }
            None => 8,
        };
        // the row is assembled on the stack (25 bytes per number at most) and appended at
        // once: a library copy per number cost a quarter of the time
        let mut row = [0u8; 11 * 26];
        let mut n = 0;
        for (i, v) in values[..width].iter().enumerate() {
            if !v.is_finite() {
                return Err(u);
            }
            if i > 0 {
                row[n] = b',';
                n += 1;
            }
            let text = numbers.format_finite(*v).as_bytes();
            // eight bytes at a time with a fixed length (a move, not a library call)
            let mut chunks = text.chunks_exact(8);
            for c in &mut chunks {
                row[n..n + 8].copy_from_slice(c);
                n += 8;
            }
            for c in chunks.remainder() {
                row[n] = *c;
                n += 1;
            }
        }
        row[n] = b'\n';
        buf.extend_from_slice(&row[..=n]);
    }
    Ok(())
}

#[derive(Serialize)]
struct ExportSegment {
    segment: usize,
    u: [f64; 2],
    control_points: Vec<[f64; 3]>,
    weights: [f64; 7],
    control_quaternions: Vec<[f64; 4]>,
}

#[derive(Serialize)]
struct ExportHeader {
    point: [f64; 3],
    degree: usize,
    knots: [f64; 14],
    note: &'static str,
}

/// Writes the path of `point` as rational Bézier segments of degree six (JSON: the point,
/// the degree, the one-span knot vector, then one segment per line with its control
/// points, weights and control quaternions).
///
/// # Errors
/// [`WriteError::PointTooFar`] when a control point overflows, [`WriteError::Motion`] for
/// a segment the motion cannot convert, [`WriteError::Io`] from `out`.
pub fn write_export(
    m: &RationalMotion,
    point: &Point3<f64>,
    out: &mut impl Write,
) -> Result<(), WriteError> {
    let header = ExportHeader {
        point: [point.x, point.y, point.z],
        degree: 6,
        knots: [
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0,
        ],
        note: "each segment is a rational Bézier curve of degree 6 on its local t ∈ [0, 1] (a one-span NURBS with these knots); weights are the Bernstein coefficients of |q|²; control_quaternions are the cubic's Bézier points (scalar first)",
    };
    // the header's fields, then one segment per line: memory does not grow with the motion
    let head = serde_json::to_string(&header).map_err(std::io::Error::other)?;
    let head = head.trim_end_matches('}');
    let mut text = Vec::with_capacity(4096);
    text.extend_from_slice(head.as_bytes());
    text.extend_from_slice(b",\"segments\":[\n");
    out.write_all(&text)?;
    for k in 0..m.segment_count() {
        let b = m.bezier(k, *point)?;
        let cq = m.control_quaternions(k)?;
        let finite = b
            .control_points
            .iter()
            .all(|c| c.coords.iter().all(|x| x.is_finite()))
            && b.weights.iter().all(|w| w.is_finite());
        if !finite {
            return Err(WriteError::PointTooFar {
                point: [point.x, point.y, point.z],
                at: format!("segment {k}"),
            });
        }
        let seg = ExportSegment {
            segment: k,
            u: [k as f64, (k + 1) as f64],
            control_points: b.control_points.iter().map(|c| [c.x, c.y, c.z]).collect(),
            weights: b.weights,
            control_quaternions: cq.iter().map(|q| [q.w, q.i, q.j, q.k]).collect(),
        };
        text.clear();
        if k > 0 {
            text.extend_from_slice(b",\n");
        }
        serde_json::to_writer(&mut text, &seg).map_err(std::io::Error::other)?;
        out.write_all(&text)?;
    }
    out.write_all(b"\n]}\n")?;
    Ok(())
}

//! `ratmotion view`: one self-contained HTML file that shows a motion in 3-D (orbit, zoom,
//! a slider and a play button for u), drawn by the JavaScript in `view.html` from the
//! motion's exact coefficients. No network, no CDN.

use crate::check::G1_TOLERANCE;
use crate::error::CliError;
use rational_motion::nalgebra::Point3;
use rational_motion::{RationalMotion, box_corners};
use serde::Serialize;

/// The page, with `__TITLE__` and `__DATA__` to fill in.
const PAGE: &str = include_str!("view.html");

#[derive(Serialize)]
struct Segment {
    q: Vec<[f64; 4]>,
    w: Vec<[f64; 3]>,
    r: Vec<f64>,
}

#[derive(Serialize)]
struct Data {
    segments: Vec<Segment>,
    points: Vec<[f64; 3]>,
    /// Half sizes of the body box.
    #[serde(rename = "box")]
    half: [f64; 3],
    /// u of every position.
    keys: Vec<f64>,
    /// u of every junction where the centre, a box corner or a body point is not G¹.
    kinks: Vec<f64>,
    /// The time map (times, u, and each piece's polynomial in τ − τ_ℓ), when the motion has
    /// times: the slider then runs in time.
    #[serde(skip_serializing_if = "Option::is_none")]
    time: Option<TimeData>,
}

#[derive(Serialize)]
struct TimeData {
    times: Vec<f64>,
    u: Vec<f64>,
    pieces: Vec<[f64; 6]>,
}

/// Escapes text for HTML.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The HTML page of `motion`: a box of full size `size` (default: 12 % of the centre
/// path's extent, proportions 1 : 0.6 : 0.35), the paths of `points`, titled `title`.
pub(crate) fn render(
    motion: &RationalMotion,
    size: Option<[f64; 3]>,
    points: &[[f64; 3]],
    title: &str,
) -> Result<String, CliError> {
    let segments = motion
        .segments()
        .iter()
        .map(|s| Segment {
            q: s.q().coeffs.iter().map(|q| [q.w, q.i, q.j, q.k]).collect(),
            w: s.w().coeffs.iter().map(|w| [w.x, w.y, w.z]).collect(),
            r: s.r().coeffs.to_vec(),
        })
        .collect();
    let keys = motion.key_parameters();
    let half = match size {
        Some(s) => [s[0] / 2.0, s[1] / 2.0, s[2] / 2.0],
        None => {
            let (mut lo, mut hi) = (
                Point3::new(f64::MAX, f64::MAX, f64::MAX),
                Point3::new(f64::MIN, f64::MIN, f64::MIN),
            );
            for u in motion.uniform_parameters(8) {
                let c = Point3::from(motion.pose(u)?.translation.vector);
                lo = lo.inf(&c);
                hi = hi.sup(&c);
            }
            let d = (hi - lo).norm().max(1e-9) * 0.06;
            [d, 0.6 * d, 0.35 * d]
        }
    };
    let mut tested: Vec<Point3<f64>> = box_corners(
        &Point3::new(-half[0], -half[1], -half[2]),
        &Point3::new(half[0], half[1], half[2]),
    )
    .to_vec();
    tested.extend(points.iter().map(|p| Point3::from(*p)));
    let kinks = motion
        .junctions(&tested)
        .iter()
        .filter(|j| {
            let tolerance = G1_TOLERANCE.max(j.resolution);
            j.center_angle > tolerance || j.worst_corner_angle > tolerance
        })
        .map(|j| j.u)
        .collect();
    let time = motion.time_map().map(|m| TimeData {
        times: m.times().to_vec(),
        u: m.values().to_vec(),
        pieces: m.pieces().map(|p| p.coeffs).collect(),
    });
    let data = Data {
        segments,
        points: points.to_vec(),
        half,
        keys,
        kinks,
        time,
    };
    let json = serde_json::to_string(&data)
        .map_err(|e| CliError::Usage(format!("cannot write the viewer's data: {e}")))?;
    // numbers and field names only: nothing in the JSON can close the script element
    Ok(PAGE
        .replace("__TITLE__", &escape(title))
        .replace("__DATA__", &json))
}

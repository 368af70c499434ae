//! SVG figures: boxes at the data and between them, the centre path and body-point paths,
//! in a 3-D view (`svg.rs` draws them with sub-pixel coordinates).

use crate::error::CliError;
use crate::svg::{Dot, Entry, Line, Panel, Svg, View};
use rational_motion::RationalMotion;
use rational_motion::nalgebra::{Point3, Vector3};

/// The 12 edges of a box, as pairs of corner indices.
const EDGES: [(usize, usize); 12] = [
    (0, 1),
    (2, 3),
    (4, 5),
    (6, 7),
    (0, 2),
    (1, 3),
    (4, 6),
    (5, 7),
    (0, 4),
    (1, 5),
    (2, 6),
    (3, 7),
];

/// The most boxes of each kind (at the data, in between) a figure draws: 12 lines each,
/// so an SVG of a motion with 100 000 positions stays far below the million elements that
/// renderers refuse. Beyond it every k-th box is drawn.
pub(crate) const MAX_BOXES: usize = 2000;

/// The most points of one path a figure draws.
const MAX_PATH: usize = 20_000;

/// What a motion figure shows besides the centre path and the boxes.
pub(crate) struct PlotOptions<'a> {
    /// The view.
    pub(crate) view: View,
    /// The box's full size along its axes (default: 12 % of the centre path's extent,
    /// proportions 1 : 0.6 : 0.35).
    pub(crate) box_size: Option<[f64; 3]>,
    /// Body points whose paths are drawn.
    pub(crate) points: &'a [[f64; 3]],
    /// Intermediate boxes per segment.
    pub(crate) boxes_per_segment: usize,
}

/// Samples per segment for a smooth path: enough for the curvature at a figure's size,
/// fewer for long motions.
fn per_segment(n: usize) -> usize {
    (MAX_PATH / n.max(1)).clamp(1, 120)
}

/// The path of body point `p` (the centre for the origin).
pub(crate) fn path_of(
    motion: &RationalMotion,
    p: &Point3<f64>,
) -> Result<Vec<Vector3<f64>>, CliError> {
    let n = motion.segment_count();
    let k = per_segment(n);
    let step = (n * k).div_ceil(MAX_PATH).max(1);
    motion
        .uniform_parameters(k)
        .step_by(step)
        .map(|u| Ok(motion.pose(u)?.transform_point(p).coords))
        .collect()
}

/// The lines of boxes of full size `size` at the parameters `us`.
pub(crate) fn box_lines(
    motion: &RationalMotion,
    us: &[f64],
    size: [f64; 3],
    colour: &'static str,
    width: f64,
    opacity: f64,
) -> Result<Vec<Line>, CliError> {
    let half = Vector3::new(size[0], size[1], size[2]) * 0.5;
    let mut out = Vec::with_capacity(us.len() * 12);
    for u in us {
        let pose = motion.pose(*u)?;
        let corners: [Vector3<f64>; 8] = std::array::from_fn(|i| {
            let c = Point3::new(
                if i & 1 == 0 { -half.x } else { half.x },
                if i & 2 == 0 { -half.y } else { half.y },
                if i & 4 == 0 { -half.z } else { half.z },
            );
            pose.transform_point(&c).coords
        });
        for (i, j) in EDGES {
            out.push(Line {
                points: vec![corners[i], corners[j]],
                colour,
                width,
                opacity,
            });
        }
    }
    Ok(out)
}

/// The parameters of the data positions, in either layout (u = k, k + t₂ and N for
/// triples; u = k for keys).
pub(crate) fn data_parameters(motion: &RationalMotion) -> Vec<f64> {
    motion.key_parameters()
}

/// At most [`MAX_BOXES`] of `us`, evenly thinned.
fn thin(us: Vec<f64>) -> Vec<f64> {
    if us.len() <= MAX_BOXES {
        return us;
    }
    let step = us.len().div_ceil(MAX_BOXES);
    us.into_iter().step_by(step).collect()
}

/// The default box size for a centre path.
pub(crate) fn default_box(path: &[Vector3<f64>]) -> [f64; 3] {
    let (mut lo, mut hi) = (path[0], path[0]);
    for p in path {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let d = (hi - lo).norm().max(1e-9) * 0.12;
    [d, 0.6 * d, 0.35 * d]
}

/// Renders `motion` to an SVG string.
pub(crate) fn render(
    motion: &RationalMotion,
    title: &str,
    options: &PlotOptions<'_>,
) -> Result<String, CliError> {
    let n = motion.segment_count();
    let centre = path_of(motion, &Point3::origin())?;
    let size = options.box_size.unwrap_or_else(|| default_box(&centre));
    let k = options.boxes_per_segment;
    let between: Vec<f64> = (0..n)
        .flat_map(|s| (1..=k).map(move |j| s as f64 + j as f64 / (k + 1) as f64))
        .collect();
    let data_u = thin(data_parameters(motion));
    let mut lines = box_lines(motion, &thin(between), size, "#969696", 0.8, 0.8)?;
    lines.extend(box_lines(motion, &data_u, size, "#143caa", 1.6, 1.0)?);
    const POINT_COLOURS: [&str; 4] = ["#2e8b57", "#8e44ad", "#d35400", "#16a085"];
    for (i, p) in options.points.iter().enumerate() {
        lines.push(Line {
            points: path_of(motion, &Point3::from(*p))?,
            colour: POINT_COLOURS[i % POINT_COLOURS.len()],
            width: 1.5,
            opacity: 1.0,
        });
    }
    lines.push(Line {
        points: centre,
        colour: "#c81e1e",
        width: 2.0,
        opacity: 1.0,
    });
    let dots = data_u
        .iter()
        .map(|u| {
            Ok(Dot {
                at: motion.pose(*u)?.translation.vector,
                colour: "#143caa",
                radius: 3.0,
            })
        })
        .collect::<Result<Vec<_>, CliError>>()?;
    let panel = Panel {
        title: title.to_string(),
        lines,
        dots,
    };
    let mut svg = Svg::new(900.0, 720.0);
    svg.panel([0.0, 0.0, 900.0, 680.0], &panel, &options.view);
    let mut entries = vec![
        Entry {
            colour: "#c81e1e",
            width: 2.0,
            text: "centre path".into(),
        },
        Entry {
            colour: "#143caa",
            width: 1.6,
            text: "boxes at the data".into(),
        },
        Entry {
            colour: "#969696",
            width: 0.8,
            text: "boxes in between".into(),
        },
    ];
    for (i, p) in options.points.iter().enumerate() {
        entries.push(Entry {
            colour: POINT_COLOURS[i % POINT_COLOURS.len()],
            width: 1.5,
            text: format!("point ({}, {}, {})", p[0], p[1], p[2]),
        });
    }
    svg.legend(20.0, 706.0, &entries);
    Ok(svg.finish())
}

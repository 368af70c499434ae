//! SVG figures with plotters: boxes at the data and between them, and the centre path,
//! in a 3-D projection.

use crate::error::CliError;
use plotters::prelude::*;
use rational_motion::RationalMotion;
use rational_motion::nalgebra::{Point3, Vector3};

fn plot_error<E: std::fmt::Display>(e: E) -> CliError {
    CliError::Usage(format!("cannot draw the figure: {e}"))
}

/// The 12 edges of a box with half sizes `h`, as pairs of corner indices.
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

/// Renders `motion` to an SVG string.
/// The most boxes of each kind (at the data, in between) a figure draws: 12 lines each,
/// so an SVG of a motion with 100 000 positions stays far below the million elements that
/// renderers refuse. Beyond it every k-th box is drawn.
const MAX_BOXES: usize = 2000;

/// The most points of the centre path a figure draws.
const MAX_PATH: usize = 20_000;

pub(crate) fn render(
    motion: &RationalMotion,
    boxes_per_segment: usize,
    title: &str,
) -> Result<String, CliError> {
    // the centre path, densely
    let n = motion.segment_count();
    // (densely, but at most about MAX_PATH points for long motions)
    let per_segment = (MAX_PATH / n.max(1)).clamp(1, 200);
    let step = (n * per_segment).div_ceil(MAX_PATH).max(1);
    let path: Vec<Vector3<f64>> = motion
        .uniform_parameters(per_segment)
        .step_by(step)
        .map(|u| motion.pose(u).map(|p| p.translation.vector))
        .collect::<Result<_, _>>()?;
    let (mut lo, mut hi) = (path[0], path[0]);
    for p in &path {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let diag = (hi - lo).norm().max(1e-9);
    let half = Vector3::new(1.0, 0.6, 0.35) * (0.06 * diag);
    let corners: Vec<Vector3<f64>> = (0..8)
        .map(|i| {
            Vector3::new(
                if i & 1 == 0 { -half.x } else { half.x },
                if i & 2 == 0 { -half.y } else { half.y },
                if i & 4 == 0 { -half.z } else { half.z },
            )
        })
        .collect();
    // data parameters: u = k, k + t₂, and N
    let mut data_u: Vec<f64> = Vec::new();
    for (k, d) in motion.diagnostics().iter().enumerate() {
        data_u.push(k as f64);
        data_u.push(k as f64 + d.t2);
    }
    data_u.push(n as f64);
    let mut between_u = Vec::new();
    for k in 0..n {
        for j in 1..=boxes_per_segment {
            between_u.push(k as f64 + j as f64 / (boxes_per_segment + 1) as f64);
        }
    }
    // a figure stays loadable: at most MAX_BOXES boxes of each kind, evenly thinned
    let thin = |us: Vec<f64>| -> Vec<f64> {
        if us.len() <= MAX_BOXES {
            return us;
        }
        let step = us.len().div_ceil(MAX_BOXES);
        us.into_iter().step_by(step).collect()
    };
    let (data_u, between_u) = (thin(data_u), thin(between_u));
    let boxes = |us: &[f64]| -> Result<Vec<[Vector3<f64>; 8]>, CliError> {
        us.iter()
            .map(|u| {
                let pose = motion.pose(*u)?;
                Ok(std::array::from_fn(|i| {
                    (pose * Point3::from(corners[i])).coords
                }))
            })
            .collect()
    };
    let data_boxes = boxes(&data_u)?;
    let between_boxes = boxes(&between_u)?;
    for b in data_boxes.iter().chain(&between_boxes) {
        for c in b {
            lo = lo.inf(c);
            hi = hi.sup(c);
        }
    }
    // equal ranges on all axes so the boxes are not distorted
    let mid = (lo + hi) * 0.5;
    let r = 0.5 * (hi - lo).max() * 1.05;
    let range = |i: usize| (mid[i] - r)..(mid[i] + r);

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 700)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(10)
            .build_cartesian_3d(range(0), range(2), range(1))
            .map_err(plot_error)?;
        chart.with_projection(|mut p| {
            p.pitch = 0.45;
            p.yaw = 0.7;
            p.scale = 0.85;
            p.into_matrix()
        });
        chart
            .configure_axes()
            .axis_panel_style(RGBColor(240, 242, 246).mix(0.6))
            .bold_grid_style(BLACK.mix(0.12))
            .light_grid_style(BLACK.mix(0.05))
            .max_light_lines(3)
            .draw()
            .map_err(plot_error)?;
        // plotters' 3-D y axis is vertical: plot (x, z, y) so that z points up
        let xyz = |v: &Vector3<f64>| (v.x, v.z, v.y);
        let draw_boxes = |chart: &mut ChartContext<'_, SVGBackend<'_>, _>,
                          bs: &[[Vector3<f64>; 8]],
                          style: ShapeStyle|
         -> Result<(), CliError> {
            for b in bs {
                for (i, j) in EDGES {
                    chart
                        .draw_series(LineSeries::new([xyz(&b[i]), xyz(&b[j])], style))
                        .map_err(plot_error)?;
                }
            }
            Ok(())
        };
        draw_boxes(
            &mut chart,
            &between_boxes,
            RGBColor(150, 150, 150).stroke_width(1),
        )?;
        draw_boxes(
            &mut chart,
            &data_boxes,
            RGBColor(20, 60, 170).stroke_width(2),
        )?;
        chart
            .draw_series(LineSeries::new(
                path.iter().map(xyz),
                RGBColor(200, 30, 30).stroke_width(2),
            ))
            .map_err(plot_error)?
            .label("centre path")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RGBColor(200, 30, 30)));
        chart
            .draw_series(data_boxes.iter().map(|b| {
                let c = (b[0] + b[7]) * 0.5;
                Circle::new(xyz(&c), 3, RGBColor(20, 60, 170).filled())
            }))
            .map_err(plot_error)?
            .label("data positions")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, RGBColor(20, 60, 170).filled()));
        chart
            .configure_series_labels()
            .border_style(BLACK.mix(0.3))
            .background_style(WHITE.mix(0.9))
            .draw()
            .map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

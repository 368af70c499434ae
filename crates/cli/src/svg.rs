//! A small SVG writer for the figures: 3-D panels drawn in an orthographic view with
//! sub-pixel coordinates, axes with ticks and titles, and legends, every label kept inside
//! the canvas. (plotters, used before, rounds every coordinate to whole pixels.)

use rational_motion::nalgebra::Vector3;
use std::fmt::Write as _;

/// The view direction: azimuth about the vertical z axis and elevation above the x–y
/// plane, in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct View {
    pub(crate) azimuth: f64,
    pub(crate) elevation: f64,
}

impl View {
    /// The default view: 35° azimuth, 25° elevation.
    pub(crate) const DEFAULT: Self = Self {
        azimuth: 0.61,
        elevation: 0.44,
    };

    /// Screen coordinates (right, up, depth) of a world point.
    fn project(&self, p: &Vector3<f64>) -> (f64, f64, f64) {
        let (sa, ca) = self.azimuth.sin_cos();
        let (se, ce) = self.elevation.sin_cos();
        let right = ca * p.x - sa * p.y;
        let back = sa * p.x + ca * p.y;
        let up = -se * back + ce * p.z;
        let depth = ce * back + se * p.z;
        (right, up, depth)
    }
}

/// A polyline of a panel.
pub(crate) struct Line {
    pub(crate) points: Vec<Vector3<f64>>,
    pub(crate) colour: &'static str,
    pub(crate) width: f64,
    pub(crate) opacity: f64,
}

/// A dot of a panel.
pub(crate) struct Dot {
    pub(crate) at: Vector3<f64>,
    pub(crate) colour: &'static str,
    pub(crate) radius: f64,
}

/// One 3-D panel: lines (drawn in order), dots, a title, axes around what it shows.
pub(crate) struct Panel {
    pub(crate) title: String,
    pub(crate) lines: Vec<Line>,
    pub(crate) dots: Vec<Dot>,
}

/// A legend entry: a colour, a line width (0: a dot) and its text.
pub(crate) struct Entry {
    pub(crate) colour: &'static str,
    pub(crate) width: f64,
    pub(crate) text: String,
}

/// An SVG document being written.
pub(crate) struct Svg {
    width: f64,
    height: f64,
    body: String,
}

/// Estimated width of `text` at `size` px (sans-serif averages about 0.55 em per glyph).
pub(crate) fn text_width(text: &str, size: f64) -> f64 {
    text.chars().count() as f64 * size * 0.55
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Tick values for `[lo, hi]`: 3–6 round numbers.
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).max(1e-12);
    let raw = span / 4.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| span / s <= 5.0)
        .unwrap_or(10.0 * mag);
    let mut out = Vec::new();
    let mut t = (lo / step).ceil() * step;
    while t <= hi + 1e-9 * span {
        out.push(if t.abs() < 1e-12 * span { 0.0 } else { t });
        t += step;
    }
    out
}

/// A tick label: few digits, exponent form for very large or small values.
fn tick_label(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if x.abs() >= 1e5 || x.abs() < 1e-3 {
        return format!("{x:.1e}");
    }
    let s = format!("{x:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

impl Svg {
    /// A white canvas.
    pub(crate) fn new(width: f64, height: f64) -> Self {
        Self {
            width,
            height,
            body: String::new(),
        }
    }

    /// Text at (x, y), `anchor` start/middle/end, moved inside the canvas if it would
    /// stick out.
    pub(crate) fn text(&mut self, x: f64, y: f64, size: f64, anchor: &str, text: &str) {
        let w = text_width(text, size);
        let left = match anchor {
            "middle" => x - w / 2.0,
            "end" => x - w,
            _ => x,
        };
        let shift = if left < 2.0 {
            2.0 - left
        } else if left + w > self.width - 2.0 {
            self.width - 2.0 - (left + w)
        } else {
            0.0
        };
        let y = y.clamp(size + 2.0, self.height - 4.0);
        let _ = writeln!(
            self.body,
            r#"<text x="{:.2}" y="{:.2}" font-size="{size}" text-anchor="{anchor}">{}</text>"#,
            x + shift,
            y,
            escape(text)
        );
    }

    /// A panel in the rectangle (x, y, w, h) seen from `view`: the title on top, axes with
    /// ticks and titles x, y, z along the bounding box's edges, then the lines and dots.
    pub(crate) fn panel(&mut self, rect: [f64; 4], panel: &Panel, view: &View) {
        let [x0, y0, w, h] = rect;
        self.text(x0 + w / 2.0, y0 + 18.0, 16.0, "middle", &panel.title);
        let (mut lo, mut hi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        for p in panel
            .lines
            .iter()
            .flat_map(|l| l.points.iter())
            .chain(panel.dots.iter().map(|d| &d.at))
        {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        if !lo.iter().all(|x| x.is_finite()) {
            return;
        }
        // a cube around the content, so that no axis is distorted
        let mid = (lo + hi) * 0.5;
        let r = 0.5 * (hi - lo).max().max(1e-12) * 1.08;
        let (lo, hi) = (mid - Vector3::repeat(r), mid + Vector3::repeat(r));
        let cube: Vec<Vector3<f64>> = (0..8)
            .map(|i| {
                Vector3::new(
                    if i & 1 == 0 { lo.x } else { hi.x },
                    if i & 2 == 0 { lo.y } else { hi.y },
                    if i & 4 == 0 { lo.z } else { hi.z },
                )
            })
            .collect();
        let projected: Vec<(f64, f64, f64)> = cube.iter().map(|p| view.project(p)).collect();
        let (mut pl, mut ph) = (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for (a, b, _) in &projected {
            pl = (pl.0.min(*a), pl.1.min(*b));
            ph = (ph.0.max(*a), ph.1.max(*b));
        }
        // margins for the title, tick labels and axis titles
        let (mx, top, bottom) = (46.0, 34.0, 40.0);
        let scale = ((w - 2.0 * mx) / (ph.0 - pl.0)).min((h - top - bottom) / (ph.1 - pl.1));
        let cx = x0 + w / 2.0 - scale * 0.5 * (pl.0 + ph.0);
        let cy = y0 + top + (h - top - bottom) / 2.0 + scale * 0.5 * (pl.1 + ph.1);
        let to_screen = |p: &Vector3<f64>| {
            let (a, b, _) = view.project(p);
            (cx + scale * a, cy - scale * b)
        };
        // the three axes from the corner nearest the viewer at the bottom
        let origin = Vector3::new(
            if view.azimuth.sin() >= 0.0 {
                hi.x
            } else {
                lo.x
            },
            if view.azimuth.cos() >= 0.0 {
                lo.y
            } else {
                hi.y
            },
            lo.z,
        );
        let axis_end = [
            Vector3::new(
                if origin.x == lo.x { hi.x } else { lo.x },
                origin.y,
                origin.z,
            ),
            Vector3::new(
                origin.x,
                if origin.y == lo.y { hi.y } else { lo.y },
                origin.z,
            ),
            Vector3::new(origin.x, origin.y, hi.z),
        ];
        let names = ["x", "y", "z"];
        for (i, end) in axis_end.iter().enumerate() {
            let (a, b) = (to_screen(&origin), to_screen(end));
            let _ = writeln!(
                self.body,
                r##"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="#888" stroke-width="1"/>"##,
                a.0, a.1, b.0, b.1
            );
            let (from, to) = (origin[i].min(end[i]), origin[i].max(end[i]));
            for t in ticks(from, to) {
                let mut p = origin;
                p[i] = t;
                let s = to_screen(&p);
                let _ = writeln!(
                    self.body,
                    r##"<circle cx="{:.2}" cy="{:.2}" r="1.5" fill="#888"/>"##,
                    s.0, s.1
                );
                let (dx, anchor) = if i == 2 {
                    (-6.0, "end")
                } else {
                    (0.0, "middle")
                };
                let dy = if i == 2 { 4.0 } else { 15.0 };
                self.text(s.0 + dx, s.1 + dy, 11.0, anchor, &tick_label(t));
            }
            // the axis title beyond its end
            let dir = (b.0 - a.0, b.1 - a.1);
            let n = (dir.0 * dir.0 + dir.1 * dir.1).sqrt().max(1e-9);
            self.text(
                b.0 + 16.0 * dir.0 / n,
                b.1 + 16.0 * dir.1 / n + 5.0,
                14.0,
                "middle",
                names[i],
            );
        }
        for l in &panel.lines {
            if l.points.len() < 2 {
                continue;
            }
            let mut d = String::with_capacity(l.points.len() * 16);
            for (k, p) in l.points.iter().enumerate() {
                let s = to_screen(p);
                let _ = write!(d, "{}{:.2},{:.2}", if k == 0 { "" } else { " " }, s.0, s.1);
            }
            let _ = writeln!(
                self.body,
                r#"<polyline points="{d}" fill="none" stroke="{}" stroke-width="{}" stroke-opacity="{}" stroke-linejoin="round"/>"#,
                l.colour, l.width, l.opacity
            );
        }
        for dot in &panel.dots {
            let s = to_screen(&dot.at);
            let _ = writeln!(
                self.body,
                r#"<circle cx="{:.2}" cy="{:.2}" r="{}" fill="{}"/>"#,
                s.0, s.1, dot.radius, dot.colour
            );
        }
    }

    /// A legend row at (x, y).
    pub(crate) fn legend(&mut self, x: f64, y: f64, entries: &[Entry]) {
        let mut at = x;
        for e in entries {
            if e.width > 0.0 {
                let _ = writeln!(
                    self.body,
                    r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{}" stroke-width="{}"/>"#,
                    at,
                    y - 4.0,
                    at + 24.0,
                    y - 4.0,
                    e.colour,
                    e.width
                );
            } else {
                let _ = writeln!(
                    self.body,
                    r#"<circle cx="{:.2}" cy="{:.2}" r="3.5" fill="{}"/>"#,
                    at + 12.0,
                    y - 4.0,
                    e.colour
                );
            }
            self.text(at + 30.0, y, 13.0, "start", &e.text);
            at += 30.0 + text_width(&e.text, 13.0) + 24.0;
        }
    }

    /// The finished document.
    pub(crate) fn finish(self) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n{}</svg>\n",
            self.body,
            w = self.width,
            h = self.height
        )
    }
}

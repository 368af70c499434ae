//! `ratmotion check`: the report on a motion.

use rational_motion::nalgebra::Point3;
use rational_motion::spherical::{AdmissibilityCondition, VelocitySource};
use rational_motion::{JunctionDiagnostics, RationalMotion, box_corners};
use serde::Serialize;

/// Angle (radians) below which a junction counts as G¹ in [`CheckReport::ok`].
pub const G1_TOLERANCE: f64 = 1e-8;

/// The construction name of the closed form.
pub const CLOSED_FORM: &str = "closed form";

fn is_closed_form(construction: &&'static str) -> bool {
    *construction == CLOSED_FORM
}

/// One segment's verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentCheck {
    /// The segment.
    pub segment: usize,
    /// How the rotation was built: `closed form` (the data determine it, (3)–(5)) or
    /// `minimal energy` (velocity directions chosen, maths §4b). The JSON report omits it
    /// for the closed form, the source's case.
    #[serde(skip_serializing_if = "is_closed_form")]
    pub construction: &'static str,
    /// Where the velocities of the segment's three positions come from: `given`,
    /// `estimated`, `chosen` or `rest`; `None` (omitted from the JSON report) when all three
    /// are given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_sources: Option<[String; 3]>,
    /// Whether the segment is admissible ((6) for the closed form; minimal-energy segments
    /// always are).
    pub admissible: bool,
    /// The conditions of (6) that fail, as formulas.
    pub failed_conditions: Vec<String>,
    /// Positions where β ≤ 0 (the centre reverses: not G¹ there).
    pub nonpositive_beta: Vec<usize>,
    /// $t_2$.
    pub t2: f64,
    /// The segment's energy.
    pub energy: f64,
}

/// The whole check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckReport {
    /// Per segment.
    pub segments: Vec<SegmentCheck>,
    /// Per junction, with the corners of the box as body points.
    pub junctions: Vec<JunctionDiagnostics>,
    /// The body box's lower corner.
    pub box_lo: [f64; 3],
    /// The body box's upper corner.
    pub box_hi: [f64; 3],
    /// Implausible segments ([`rational_motion::Warning`]), as messages naming the
    /// positions; the JSON report omits it when empty.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// Whether every segment is admissible, every β positive, every junction G¹ for
    /// every corner to [`G1_TOLERANCE`] radians, and nothing is implausible.
    pub ok: bool,
}

/// Checks `motion` with the corners of the box $[\text{lo}, \text{hi}]$ (body coordinates)
/// as the body points of the G¹ test.
pub fn check_report(motion: &RationalMotion, lo: Point3<f64>, hi: Point3<f64>) -> CheckReport {
    let segments: Vec<SegmentCheck> = motion
        .diagnostics()
        .iter()
        .enumerate()
        .map(|(k, d)| SegmentCheck {
            segment: k,
            construction: if d.closed_form {
                CLOSED_FORM
            } else {
                "minimal energy"
            },
            velocity_sources: d
                .velocity_sources
                .iter()
                .any(|s| *s != VelocitySource::Given)
                .then(|| d.velocity_sources.map(|s| s.to_string())),
            admissible: d.admissible,
            failed_conditions: d
                .admissibility_margins
                .map(|margins| {
                    AdmissibilityCondition::ALL
                        .iter()
                        .zip(margins)
                        .filter(|(_, m)| !(*m > 0.0))
                        .map(|(c, _)| c.to_string())
                        .collect()
                })
                .unwrap_or_default(),
            nonpositive_beta: d
                .nonpositive_beta
                .iter()
                .enumerate()
                .filter(|(_, f)| **f)
                .map(|(i, _)| 2 * k + i)
                .collect(),
            t2: d.t2,
            energy: d.energy.total,
        })
        .collect();
    let junctions = motion.junctions(&box_corners(&lo, &hi));
    let warnings: Vec<String> = motion.warnings().iter().map(ToString::to_string).collect();
    let ok = warnings.is_empty()
        && segments
            .iter()
            .all(|s| s.admissible && s.nonpositive_beta.is_empty())
        && junctions
            .iter()
            .all(|j| j.worst_corner_angle < G1_TOLERANCE && j.center_angle < G1_TOLERANCE);
    CheckReport {
        segments,
        junctions,
        box_lo: [lo.x, lo.y, lo.z],
        box_hi: [hi.x, hi.y, hi.z],
        warnings,
        ok,
    }
}

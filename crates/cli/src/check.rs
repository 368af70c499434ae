//! `ratmotion check`: the report on a motion.

use rational_motion::nalgebra::Point3;
use rational_motion::spherical::{AdmissibilityCondition, VelocitySource};
use rational_motion::{JunctionDiagnostics, RationalMotion, box_corners};
use serde::Serialize;

/// Angle (radians) below which a junction counts as G¹ in [`CheckReport::ok`].
pub const G1_TOLERANCE: f64 = 1e-8;

/// A junction whose two sides differ by more than this (rotation angle in radians, centre
/// distance relative to the motion's extent) is a jump: the file is not one continuous
/// motion (a hand-edited or spliced file). A centre gap within the two sides' own rounding
/// ([`JunctionDiagnostics::center_rounding`](rational_motion::JunctionDiagnostics::center_rounding)) is none,
/// whatever this allows.
pub const GAP_TOLERANCE: f64 = 1e-9;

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
    /// How the rotation was built: `closed form` (the data determine it, (3)–(5)),
    /// `minimal energy` (velocity directions chosen, maths §4b), or `key spline` (the key
    /// layout, maths §12). The JSON report omits it for the closed form, the source's case.
    #[serde(skip_serializing_if = "is_closed_form")]
    pub construction: &'static str,
    /// Where the rotational velocities of the segment's positions (three in the triple
    /// layout, two in the key layout) come from: `given`, `estimated`, `chosen` or `rest`;
    /// `None` (omitted from the JSON report) when all are given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_sources: Option<Vec<String>>,
    /// Whether the segment is admissible ((6) for the closed form; minimal-energy segments
    /// always are).
    pub admissible: bool,
    /// The conditions of (6) that fail, as formulas.
    pub failed_conditions: Vec<String>,
    /// Positions where β ≤ 0 (the centre reverses: not G¹ there).
    pub nonpositive_beta: Vec<usize>,
    /// $t_2$ (triple layout).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t2: Option<f64>,
    /// The segment's energy (triple layout).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy: Option<f64>,
}

/// The construction name of the key layout's segments.
pub const KEY_SPLINE: &str = "key spline";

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
    /// Everything that fails, one message each with what to do; the JSON report omits it
    /// when empty.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub problems: Vec<String>,
    /// Whether the motion passes: continuous at every junction ([`GAP_TOLERANCE`]), G¹ for
    /// the centre and for every box corner ([`G1_TOLERANCE`] radians), every segment
    /// admissible with every β > 0, and nothing implausible. Continuity and G¹ are
    /// recomputed from the motion's curves; admissibility and β are the fit's record (they
    /// compare the curves with data the file does not hold).
    pub ok: bool,
}

/// Checks `motion` with the corners of the box $[\text{lo}, \text{hi}]$ (body coordinates)
/// as the body points of the G¹ test.
pub fn check_report(motion: &RationalMotion, lo: Point3<f64>, hi: Point3<f64>) -> CheckReport {
    let segments: Vec<SegmentCheck> = match motion.key_diagnostics() {
        Some(keys) => (0..motion.segment_count())
            .map(|k| {
                // the positions at the ends of the interval the segment lies on (an interval
                // cut into pieces has several segments)
                let (first, last) = motion.segment_positions(k);
                let sources = keys.rotation_sources.get(first..=last).unwrap_or_default();
                SegmentCheck {
                    segment: k,
                    construction: KEY_SPLINE,
                    velocity_sources: sources
                        .iter()
                        .any(|s| *s != VelocitySource::Given)
                        .then(|| sources.iter().map(ToString::to_string).collect()),
                    admissible: true,
                    failed_conditions: Vec::new(),
                    nonpositive_beta: Vec::new(),
                    t2: None,
                    energy: None,
                }
            })
            .collect(),
        None => motion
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
                    .then(|| d.velocity_sources.iter().map(ToString::to_string).collect()),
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
                    .filter_map(|(i, _)| motion.triple_point_position(k, i))
                    .collect(),
                t2: Some(d.t2),
                energy: Some(d.energy.total),
            })
            .collect(),
    };
    let junctions = motion.junctions(&box_corners(&lo, &hi));
    let warnings: Vec<String> = motion.warnings().iter().map(ToString::to_string).collect();
    let extent = motion_extent(motion);
    let coupled = motion.info().method.coupling() == rational_motion::Coupling::Coupled;
    let mut problems = Vec::new();
    for s in &segments {
        if !s.admissible {
            let (first, last) = motion.segment_positions(s.segment);
            problems.push(format!(
                "segment {} (positions {first}–{last}) is not admissible ({}): the rotation turns backwards through a position; drop or correct the velocity data there and refit",
                s.segment,
                s.failed_conditions.join(", ")
            ));
        }
        for p in &s.nonpositive_beta {
            problems.push(format!(
                "position {p}: the centre's tangent is reversed there (β ≤ 0); refit with --method natural or --method deg6"
            ));
        }
    }
    for j in &junctions {
        // (a gap within the two sides' own rounding is none, however small the extent)
        let gap = j.center_gap > (GAP_TOLERANCE * extent).max(j.center_rounding)
            || j.rotation_gap > GAP_TOLERANCE;
        if j.rests && !gap {
            // the whole body stops there: a change of direction is a stop, not a kink
            continue;
        }
        if gap {
            problems.push(format!(
                "junction at position {}: the motion jumps (centre {:.3e} apart, rotation {:.3e} rad): the segments do not meet, so this is not one motion; refit it from its positions",
                j.position, j.center_gap, j.rotation_gap
            ));
        } else if j.center_angle >= G1_TOLERANCE.max(j.resolution) {
            problems.push(format!(
                "junction at position {}: the centre path kinks by {:.3e} rad; refit it (a fit is G¹ for the centre at every junction)",
                j.position, j.center_angle
            ));
        } else if j.worst_corner_angle >= G1_TOLERANCE.max(j.resolution) {
            let fix = if coupled {
                "refit it"
            } else {
                "fit with --method natural (the default) or with --coupled, which keep every body point G¹"
            };
            problems.push(format!(
                "junction at position {}: the body point {:?} kinks by {:.3e} rad ({:.4}°); {fix}",
                j.position,
                [j.worst_corner.x, j.worst_corner.y, j.worst_corner.z],
                j.worst_corner_angle,
                j.worst_corner_angle.to_degrees()
            ));
        }
    }
    problems.extend(warnings.iter().cloned());
    CheckReport {
        segments,
        junctions,
        box_lo: [lo.x, lo.y, lo.z],
        box_hi: [hi.x, hi.y, hi.z],
        warnings,
        ok: problems.is_empty(),
        problems,
    }
}

/// The size of the region the motion's centre covers, and at least 1e-4 of its distance
/// from the origin (the coordinates' own rounding, a few hundred ulps of them, must not
/// look like a gap): what centre gaps are measured against.
fn motion_extent(motion: &RationalMotion) -> f64 {
    let mut lo = rational_motion::nalgebra::Vector3::repeat(f64::INFINITY);
    let mut hi = rational_motion::nalgebra::Vector3::repeat(f64::NEG_INFINITY);
    for seg in motion.segments() {
        for t in [0.0, 0.5, 1.0] {
            let c = seg.center_value(t);
            lo = lo.inf(&c);
            hi = hi.sup(&c);
        }
    }
    let far = lo.amax().max(hi.amax());
    let size = (hi - lo).amax().max(1e-4 * far);
    if size.is_finite() && size > 0.0 {
        size
    } else {
        f64::MIN_POSITIVE
    }
}

//! Implausible results: a fit that interpolates its data exactly can still be far from what
//! the data suggest — a centre path that swings far outside its positions (a rotation
//! turning by nearly 180° between keys makes $r = |q|^2$ dip, and $c = w/r$ with it), or
//! a segment whose energy dwarfs its neighbours'. [`RationalMotion::warnings`] finds them;
//! `ratmotion fit` prints them and `ratmotion check` fails on them.

use crate::{Layout, MotionSegment, RationalMotion};
use nalgebra::Vector3;
use rational_motion_poly::to_bernstein;
use thiserror::Error;

/// A centre path that leaves its data by more than this many times their spread is
/// implausible. Smooth fits stay within about 1× (measured ≤ 0.6 on the random smooth
/// suites); the 180° flip of the tests reaches 60×.
pub(crate) const EXCURSION_LIMIT: f64 = 10.0;

/// In the key layout, a segment whose centre leaves the box around its neighbouring
/// positions (the two it joins and one on either side) by more than this many times the
/// box's size is implausible: the data's own scale there. A cubic spline through data stays
/// within a fraction of it (measured ≤ 0.3 on the real logs of the README, noise included).
pub(crate) const KEY_EXCURSION_LIMIT: f64 = 1.0;

/// In the key layout, a rotation step of more than this (radians, 170°) between consecutive
/// positions is ambiguous: a turn of 180° one way is the same pair of rotations as one of
/// 180° the other, so near it the data (and their noise) decide the direction by a hair.
pub(crate) const AMBIGUOUS_TURN: f64 = 170.0 * std::f64::consts::PI / 180.0;

/// A segment whose energy is more than this many times that of each neighbour is
/// implausible (smooth data vary by a few times between neighbours; the 180° flip by 10⁵).
pub(crate) const ENERGY_LIMIT: f64 = 1e3;

/// Samples per segment of the excursion check.
const SAMPLES: usize = 64;

/// The bounding box of a segment's centre on $[0, 1]$ from its form as a rational Bézier
/// curve ([maths §8](crate::maths#bezier)): with $W_j$ and $R_j$ the Bernstein
/// coefficients of $w$ and $r$, where every weight $R_j$ is positive the centre
/// $c = \sum_j W_j B_j / \sum_j R_j B_j$ is a convex combination of the points $W_j/R_j$, so
/// it lies in their box. `None` where a weight is not positive or a point not finite. The
/// excursion checks sample the centre only where this box alone does not clear the segment
/// (about 300 instructions against 65 samples' 7 000): the warnings stay exactly the
/// samples', since a box that clears the segment with room to spare clears every sample.
fn centre_box(seg: &MotionSegment) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let r = to_bernstein(seg.r());
    if !r.iter().all(|x| *x > 0.0) {
        return None;
    }
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for (w, r) in to_bernstein(seg.w()).iter().zip(r) {
        let p = w / r;
        lo = lo.inf(&p);
        hi = hi.sup(&p);
    }
    (lo.iter().chain(hi.iter()).all(|x| x.is_finite())).then_some((lo, hi))
}

/// Something implausible about one segment of a fitted motion. Positions and segments are
/// numbered from 0; `positions` are the first and last the segment interpolates.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum Warning {
    /// The centre leaves the segment's positions by `ratio` times their spread (reported
    /// above 10, `EXCURSION_LIMIT`).
    #[error(
        "segment {segment} (positions {}–{}): the centre path leaves its positions {} their spread; check the rotations there (a turn of nearly 180° between two keys makes the path swing), or add positions",
        positions.0, positions.1, Multiple(*.ratio, 0)
    )]
    Excursion {
        /// The segment.
        segment: usize,
        /// The first and last position of the segment.
        positions: (usize, usize),
        /// Largest distance from the positions' centroid over their spread.
        ratio: f64,
    },
    /// The key layout's centre leaves the box around its neighbouring positions by
    /// `ratio` times the box's size (reported above 1, `KEY_EXCURSION_LIMIT`).
    #[error(
        "segment {segment} (positions {}–{}): the centre path leaves the box around its neighbouring positions {} the box's size; check the positions there (a glitch, or times out of step with the poses), or add positions",
        positions.0, positions.1, Multiple(*.ratio, 2)
    )]
    LocalExcursion {
        /// The segment.
        segment: usize,
        /// The first and last position of the segment.
        positions: (usize, usize),
        /// The distance outside the box over the box's diagonal.
        ratio: f64,
    },
    /// The key layout's rotation turns by nearly 180° (more than 170°, `AMBIGUOUS_TURN`)
    /// between the segment's two positions.
    #[error(
        "segment {segment} (positions {}–{}): the rotation turns by {:.1}° between these positions, so which way it turns is decided by a hair (180° one way is 180° the other); add positions between them",
        positions.0, positions.1, angle.to_degrees()
    )]
    AmbiguousTurn {
        /// The segment.
        segment: usize,
        /// The first and last position of the segment.
        positions: (usize, usize),
        /// The rotation angle between them (radians).
        angle: f64,
    },
    /// The segment's energy is `ratio` times the larger of its neighbours' (reported above
    /// 10³, `ENERGY_LIMIT`).
    #[error(
        "segment {segment} (positions {}–{}): its energy is {} its neighbours'; check the positions there, or add positions",
        positions.0, positions.1, Multiple(*.ratio, 0)
    )]
    Energy {
        /// The segment.
        segment: usize,
        /// The first and last position of the segment.
        positions: (usize, usize),
        /// Its energy over the larger neighbouring energy.
        ratio: f64,
    },
}

/// A warning's ratio as its message says it: "by 1.50×" with the given decimals, in
/// exponent form from 10⁶ on ("by 3.2e9×", never hundreds of digits), and "without bound"
/// where it is not finite (a path that is not finite, or a box of no size).
struct Multiple(f64, usize);

impl core::fmt::Display for Multiple {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let Multiple(ratio, decimals) = *self;
        if !ratio.is_finite() {
            write!(f, "without bound against")
        } else if ratio < 1e6 {
            write!(f, "by {ratio:.decimals$}×")
        } else {
            write!(f, "by {ratio:.1e}×")
        }
    }
}

impl Warning {
    /// The segment it concerns.
    pub fn segment(&self) -> usize {
        match self {
            Warning::Excursion { segment, .. }
            | Warning::LocalExcursion { segment, .. }
            | Warning::AmbiguousTurn { segment, .. }
            | Warning::Energy { segment, .. } => *segment,
        }
    }
}

impl RationalMotion {
    /// The implausible segments ([`Warning`]): centre excursions beyond
    /// `EXCURSION_LIMIT` times the spread of the segment's positions, and energies beyond
    /// `ENERGY_LIMIT` times the neighbours'. Computed from the motion alone, so a motion
    /// read from a file is judged as the fit judged it.
    pub fn warnings(&self) -> Vec<Warning> {
        if self.layout() == Layout::Keys {
            return self.key_warnings();
        }
        let n = self.segments().len();
        // the spread of all the data: the floor of a segment's own (a segment whose three
        // positions coincide has no spread of its own)
        let nodes: Vec<[nalgebra::Vector3<f64>; 3]> = self
            .segments()
            .iter()
            .zip(self.diagnostics())
            .map(|(s, d)| [0.0, d.t2, 1.0].map(|t| s.center(t).0))
            .collect();
        let all_mean =
            nodes.iter().flatten().sum::<nalgebra::Vector3<f64>>() / (3 * n).max(1) as f64;
        let all_spread = nodes
            .iter()
            .flatten()
            .map(|c| (c - all_mean).norm())
            .fold(0.0f64, f64::max);
        // and the rounding of the coordinates, as the key layout's floor (centres that all
        // coincide off the origin, a body turning in place, spread by rounding alone)
        let rounding = 1e-12
            * nodes
                .iter()
                .flatten()
                .map(|c| c.amax())
                .fold(0.0f64, f64::max);
        let mut out = Vec::new();
        for (k, (seg, c)) in self.segments().iter().zip(&nodes).enumerate() {
            let centroid = (c[0] + c[1] + c[2]) / 3.0;
            let spread = c
                .iter()
                .map(|x| (x - centroid).norm())
                .fold(0.0f64, f64::max)
                .max(1e-3 * all_spread)
                .max(rounding);
            // the farthest corner of the centre's box from the centroid bounds the farthest
            // sample; within half the limit (room for the box's rounding), no sample passes it
            let cleared = centre_box(seg).is_some_and(|(lo, hi)| {
                (lo - centroid).abs().sup(&(hi - centroid).abs()).norm()
                    <= 0.5 * EXCURSION_LIMIT * spread
            });
            if spread > 0.0 && !cleared {
                let samples = || (0..=SAMPLES).map(|j| j as f64 / SAMPLES as f64);
                let far = samples()
                    .map(|t| (seg.center_value(t) - centroid).norm())
                    .fold(0.0f64, farther);
                // a distance within the rounding of the sample and of the centroid (each
                // below the segment's largest centre rounding) is none: a cubic through noisy
                // rotations far from the origin has coefficients that dwarf its values (the
                // bound only where the distance alone would warn)
                let ratio = if far > EXCURSION_LIMIT * spread {
                    let rounding = samples()
                        .map(|t| seg.center_rounding(t))
                        .fold(0.0f64, f64::max);
                    beyond_rounding(far, 2.0 * rounding) / spread
                } else {
                    far / spread
                };
                if ratio > EXCURSION_LIMIT || !ratio.is_finite() {
                    out.push(Warning::Excursion {
                        segment: k,
                        positions: self.segment_positions(k),
                        ratio,
                    });
                }
            }
        }
        let energy = |k: usize| self.diagnostics()[k].energy.total;
        for k in 0..n {
            let neighbours: Vec<f64> = [k.checked_sub(1), (k + 1 < n).then_some(k + 1)]
                .into_iter()
                .flatten()
                .map(energy)
                .collect();
            let largest = neighbours.iter().fold(0.0f64, |m, e| m.max(*e));
            if !neighbours.is_empty() && largest > 0.0 && energy(k) > ENERGY_LIMIT * largest {
                out.push(Warning::Energy {
                    segment: k,
                    positions: self.segment_positions(k),
                    ratio: energy(k) / largest,
                });
            }
        }
        out.sort_by_key(Warning::segment);
        out
    }

    /// The key layout's warnings: centres that leave the box around their neighbouring
    /// positions by more than `KEY_EXCURSION_LIMIT` times its size.
    fn key_warnings(&self) -> Vec<Warning> {
        let segs = self.segments();
        // the positions' centres (an interval cut into pieces has several segments, whose
        // inner ends are the spline's, not data)
        let n = self.position_count().saturating_sub(1);
        // the segment and end that give position l's centre
        let at_position = |l: usize| match segs.get(self.position_segment(l)) {
            Some(s) => Some((s, 0.0)),
            None => segs.last().map(|s| (s, 1.0)),
        };
        let centres: Vec<Vector3<f64>> = (0..=n)
            .map(|l| at_position(l).map_or(Vector3::zeros(), |(s, t)| s.center(t).0))
            .collect();
        let mut lo_all = Vector3::repeat(f64::INFINITY);
        let mut hi_all = Vector3::repeat(f64::NEG_INFINITY);
        for c in &centres {
            lo_all = lo_all.inf(c);
            hi_all = hi_all.sup(c);
        }
        // the floor of a box's size: the rounding of the coordinates and a millionth of the
        // whole motion's extent (a box of repeated centres has no size of its own)
        let floor =
            1e-6 * (hi_all - lo_all).norm() + 1e-12 * lo_all.abs().max().max(hi_all.abs().max());
        let mut out = Vec::new();
        for (k, seg) in segs.iter().enumerate() {
            let interval = self.segment_positions(k).0;
            let first = interval.saturating_sub(1);
            let last = (interval + 2).min(n);
            let mut lo = Vector3::repeat(f64::INFINITY);
            let mut hi = Vector3::repeat(f64::NEG_INFINITY);
            for c in &centres[first..=last] {
                lo = lo.inf(c);
                hi = hi.sup(c);
            }
            // the rounding of the box's centres, wanted only where a sample leaves the box
            let box_rounding = || {
                (first..=last)
                    .filter_map(at_position)
                    .map(|(s, t)| s.center_rounding(t))
                    .fold(0.0f64, f64::max)
            };
            let size = (hi - lo).norm().max(floor);
            // the centre's box within half the limit of the neighbours' box on every axis
            // puts every sample within √3/2 of the limit (room for the box's rounding)
            let margin = 0.5 * KEY_EXCURSION_LIMIT * size;
            let cleared = centre_box(seg)
                .is_some_and(|(clo, chi)| (lo - clo).max() <= margin && (chi - hi).max() <= margin);
            let outside = if cleared {
                0.0
            } else {
                // (a sample within its own rounding and the box's of the box is inside it)
                (0..=SAMPLES)
                    .map(|j| {
                        let t = j as f64 / SAMPLES as f64;
                        let c = seg.center_value(t);
                        let d = (lo - c).sup(&(c - hi)).sup(&Vector3::zeros()).norm();
                        if d == 0.0 {
                            0.0
                        } else {
                            beyond_rounding(d, seg.center_rounding(t) + box_rounding())
                        }
                    })
                    .fold(0.0f64, farther)
            };
            // a path that stays on its positions is no excursion, even where they all lie at
            // the origin (a box of no size and no floor: a body turning in place)
            let ratio = if outside == 0.0 { 0.0 } else { outside / size };
            if ratio > KEY_EXCURSION_LIMIT || !ratio.is_finite() {
                out.push(Warning::LocalExcursion {
                    segment: k,
                    positions: self.segment_positions(k),
                    ratio,
                });
            }
            // the turn between the interval's two positions, named at its first segment
            if self.position_segment(interval) != k {
                continue;
            }
            let end = self.position_segment(interval + 1).saturating_sub(1);
            let angle = rational_motion_quat::rotation_angle(
                &seg.q().eval(0.0),
                &segs.get(end).unwrap_or(seg).q().eval(1.0),
            );
            if angle > AMBIGUOUS_TURN {
                out.push(Warning::AmbiguousTurn {
                    segment: k,
                    positions: self.segment_positions(k),
                    angle,
                });
            }
        }
        out
    }
}

/// The part of the distance `d` beyond the rounding bound `rounding`
/// ([maths §2](crate::maths#centre-rounding)): 0 within it; a distance that is not finite
/// (a path that overflows) stays infinite, and a bound that is not finite counts as none.
fn beyond_rounding(d: f64, rounding: f64) -> f64 {
    if !d.is_finite() {
        f64::INFINITY
    } else if rounding.is_finite() {
        (d - rounding).max(0.0)
    } else {
        d
    }
}

/// The larger of the farthest distance `m` so far and `d`, where a distance that is not
/// finite (a path that overflows or is undefined) is infinitely far: the samples' fold.
fn farther(m: f64, d: f64) -> f64 {
    if d.is_finite() {
        m.max(d)
    } else {
        f64::INFINITY
    }
}

//! Implausible results: a fit that interpolates its data exactly can still be far from what
//! the data suggest — a centre path that swings far outside its positions (a rotation
//! turning by nearly 180° between keys makes $r = |q|^2$ dip, and $c = w/r$ with it), or
//! a segment whose energy dwarfs its neighbours'. [`RationalMotion::warnings`] finds them;
//! `ratmotion fit` prints them and `ratmotion check` fails on them.

use crate::RationalMotion;
use thiserror::Error;

/// A centre path that leaves its data by more than this many times their spread is
/// implausible. Smooth fits stay within about 1× (measured ≤ 0.6 on the random smooth
/// suites); the 180° flip of the tests reaches 60×.
pub const EXCURSION_LIMIT: f64 = 10.0;

/// A segment whose energy is more than this many times that of each neighbour is
/// implausible (smooth data vary by a few times between neighbours; the 180° flip by 10⁵).
pub const ENERGY_LIMIT: f64 = 1e3;

/// Samples per segment of the excursion check.
const SAMPLES: usize = 64;

/// Something implausible about one segment of a fitted motion. Positions and segments are
/// numbered from 0; segment `k` interpolates positions `2k`, `2k + 1`, `2k + 2`.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum Warning {
    /// The centre leaves the segment's positions by `ratio` times their spread.
    #[error(
        "segment {segment} (positions {}–{}): the centre path leaves its positions by {ratio:.0}× their spread; check the rotations there (a turn of nearly 180° between two keys makes the path swing), or add positions",
        2 * segment, 2 * segment + 2
    )]
    Excursion {
        /// The segment.
        segment: usize,
        /// Largest distance from the positions' centroid over their spread.
        ratio: f64,
    },
    /// The segment's energy is `ratio` times the larger of its neighbours'.
    #[error(
        "segment {segment} (positions {}–{}): its energy is {ratio:.0}× its neighbours'; check the positions there, or add positions",
        2 * segment, 2 * segment + 2
    )]
    Energy {
        /// The segment.
        segment: usize,
        /// Its energy over the larger neighbouring energy.
        ratio: f64,
    },
}

impl Warning {
    /// The segment it concerns.
    pub fn segment(&self) -> usize {
        match self {
            Warning::Excursion { segment, .. } | Warning::Energy { segment, .. } => *segment,
        }
    }
}

impl RationalMotion {
    /// The implausible segments ([`Warning`]): centre excursions beyond
    /// [`EXCURSION_LIMIT`] times the spread of the segment's positions, and energies beyond
    /// [`ENERGY_LIMIT`] times the neighbours'. Computed from the motion alone, so a motion
    /// read from a file is judged as the fit judged it.
    pub fn warnings(&self) -> Vec<Warning> {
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
        let mut out = Vec::new();
        for (k, (seg, c)) in self.segments().iter().zip(&nodes).enumerate() {
            let centroid = (c[0] + c[1] + c[2]) / 3.0;
            let spread = c
                .iter()
                .map(|x| (x - centroid).norm())
                .fold(0.0f64, f64::max)
                .max(1e-3 * all_spread);
            if spread > 0.0 {
                let far = (0..=SAMPLES)
                    .map(|j| (seg.center(j as f64 / SAMPLES as f64).0 - centroid).norm())
                    .fold(0.0f64, f64::max);
                let ratio = far / spread;
                if ratio > EXCURSION_LIMIT || !ratio.is_finite() {
                    out.push(Warning::Excursion { segment: k, ratio });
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
                    ratio: energy(k) / largest,
                });
            }
        }
        out.sort_by_key(Warning::segment);
        out
    }
}

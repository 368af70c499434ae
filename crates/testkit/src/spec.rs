//! The source's worked example (maths §10): the curves and reference values of
//! [`rational_motion_example`], re-exported, and Hermite data sampled from them.

pub use rational_motion_example::*;

use crate::{Samples, sample_with};

/// Hermite data of the example at `s_values`.
pub fn sample(s_values: &[f64]) -> Samples {
    sample_with(s_values, rotation, center)
}

/// The three positions of the single-segment example, $s = 0, 1, 2$.
pub fn three_positions() -> Samples {
    sample(&[0.0, 1.0, 2.0])
}

/// Three positions 0.03 apart ($s = 0.5, 0.53, 0.56$): close enough that the spherical
/// solve takes its double-double path.
pub fn close_positions() -> Samples {
    sample(&[0.5, 0.53, 0.56])
}

/// The five positions of the two-segment example, $s = 0, \tfrac12, 1, \tfrac32, 2$.
pub fn five_positions() -> Samples {
    sample(&[0.0, 0.5, 1.0, 1.5, 2.0])
}

//! The speed floors of given velocities and the helpers that locate a segment's nodes
//! ([maths §4b](crate::maths#speed-floor)).

use super::*;

/// A given direction's speed factor is at least this fraction of its natural value,
/// $|\varphi U| = L/2$ (the speed of a turn by about the segment's size $L$): where the
/// energy would go slower, or turn back along a direction that does not point against the
/// turn the rotations make, the factor is held there ([maths §4b](crate::maths#speed-floor)).
/// The same tenth as [`SPEED_MISMATCH`]: within it on smooth data, and below it the body
/// nearly stops at the position and swings round.
pub(super) const SPEED_FLOOR: f64 = 0.1;

/// With key times, a given velocity's speed factor is at least the one at which the time
/// map's slope at its position is this many times the adjacent interval's secant
/// ([maths §4b](crate::maths#speed-floor)): the map needs its slopes within
/// [`MONOTONE_LIMIT`] (2.9) of the secants to increase, and 2 leaves room for the junction's
/// speed ratio on the other side.
pub(super) const TIMED_SLOPE: f64 = 2.0;

/// The floor of a given velocity's speed factor ([maths §4b](crate::maths#speed-floor)):
/// for the velocity quaternion `u` at `node` (0 first, 1 middle, 2 last) of the segment
/// starting at position `p`, with size `size` and middle parameter `t2` (`at` = (p, node,
/// t2); the intervals next to the node are its [`node_intervals`]). Without times, a tenth of the
/// natural speed $|\varphi U| = L/2$ (a turn of about $L$ over the segment); with times, the
/// factor at which the time map's slope there is `slope` times the interval's secant
/// ([`TIMED_SLOPE`] for the floor itself). Zero where that is not finite (a velocity too
/// small to scale).
pub(super) fn speed_floor(
    keys: &RotationKeys,
    u: Quaternion<f64>,
    size: f64,
    (p, node, t2): (usize, usize, f64),
    slope: f64,
) -> f64 {
    let f = match keys.durations() {
        Some(d) => node_intervals(p, node, t2)
            .iter()
            .map(|&(i, dt)| d[i] / (slope * dt))
            .fold(0.0, f64::max),
        None => SPEED_FLOOR * size / (2.0 * u.norm()),
    };
    if f.is_finite() { f } else { 0.0 }
}

/// The pin of the speed factor at `node` (0 first, 1 middle, 2 last) of the run's segment
/// `s`: the right side of its first knot, its middle, the left side of its last knot.
pub(super) fn pin_of<'r>(run: &'r mut Run, s: usize, node: usize) -> &'r mut Option<f64> {
    match node {
        0 => &mut run.pins[s][1],
        1 => &mut run.middle_pins[s],
        _ => &mut run.pins[s + 1][0],
    }
}

/// Where the rotations turn at `node` (0 first, 1 middle, 2 last) of the segment starting at
/// position `p`: the step to the next rotation at the first, from the previous one at the
/// last, from the previous to the next at the middle, orthogonal to the node's rotation. A
/// given velocity $U$ with $U\cdot d < 0$ points against the turn
/// ([maths §4b](crate::maths#speed-floor)).
pub(super) fn node_turn(rotations: &[Quaternion<f64>], p: usize, node: usize) -> Quaternion<f64> {
    let (before, after) = match node {
        0 => (p, p + 1),
        1 => (p, p + 2),
        _ => (p + 1, p + 2),
    };
    let q = rotations[p + node];
    let d = rotations[after] - rotations[before];
    d - q * q.dot(&d)
}

/// The intervals next to `node` (0 first, 1 middle, 2 last) within the segment starting at
/// position `p`, each with its parameter length on a segment whose middle parameter is
/// `t2`: the first interval at the first node, the second at the last (each twice), both at
/// the middle.
pub(super) fn node_intervals(p: usize, node: usize, t2: f64) -> [(usize, f64); 2] {
    let (first, second) = ((p, t2), (p + 1, 1.0 - t2));
    match node {
        0 => [first, first],
        1 => [first, second],
        _ => [second, second],
    }
}

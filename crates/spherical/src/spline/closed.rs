//! Step 1 of the spline: the closed form where the velocities at a segment's three positions
//! determine the cubic and the result can be trusted ([maths §4b](crate::maths#spherical-energy)).

use super::*;

/// Closed-form segments that use estimated velocities are kept only where the smallest
/// scale-free existence determinant, divided by $\theta^5$ for the segment's rotation angle
/// $\theta$ (the determinants of smooth data shrink like $\theta^5$), is at least this.
/// Measured: $1.2\cdot10^{-4}$ on a tumbling body at every key density from 9 to 257 keys,
/// at least $6\cdot10^{-7}$ on 300 random smooth motions; data within $10^{-6}$ rad of a
/// rotation about one axis stay below $6\cdot10^{-8}$ (and within $10^{-7}$ rad their
/// determinants vanish outright). Below it the closed form's $t_2$ and $\varphi$ would be
/// decided by the estimates' errors and the data's rounding, and the minimal-energy
/// construction, which depends continuously on the data, takes over
/// ([maths §4b](crate::maths#spherical-energy)).
pub(crate) const TRUST_ESTIMATES_ABOVE: f64 = 1e-6;

/// The determinant measure `TRUST_ESTIMATES_ABOVE` bounds.
pub(super) fn normalised_determinant(seg: &SphericalSegment, q: &[Quaternion<f64>; 3]) -> f64 {
    let theta = rotation_angle(&q[0], &q[1]) + rotation_angle(&q[1], &q[2]);
    // estimates exist only where consecutive rotations are more than REST_ANGLE apart, so
    // θ⁵ ≥ 3·10⁻²⁹ and the quotient is finite
    seg.alphas().map_or(0.0, |a| {
        a.smallest_relative() / theta.max(REST_ANGLE).powi(5)
    })
}

/// Closed-form segments that use estimated velocities are kept only where the Bernstein
/// bound on $\min|q|^2/\max|q|^2$ is at least this: a cubic that swings towards the origin
/// of ℍ (measured down to 0.03 on large pose-only steps, where the estimates are poor)
/// makes the centre $c = w/|q|^2$ hard to integrate and to trust; smooth data give bounds
/// near 1.
pub(crate) const TRUST_SHAPE_ABOVE: f64 = 0.1;

/// Step 1 of [`SphericalSpline::fit_with_construction`]: segment `k` by the closed form,
/// where the velocities at its three positions allow it and the result is trustworthy
/// (given velocities, or estimates whose determinant, shape and speed floors pass);
/// `None` where the minimal-energy construction is to choose.
pub(super) fn closed_form_segment(
    keys: &RotationKeys,
    known: &[Known],
    mode: Mode,
    k: usize,
) -> Result<Option<SphericalSegment>, SphericalError> {
    let rotations = keys.rotations();
    let p = 2 * k;
    let [Some(a), Some(b), Some(c)] = [p, p + 1, p + 2].map(|i| known[i].for_closed_form()) else {
        return Ok(None);
    };
    let velocities = [a, b, c];
    let all_given = velocities.iter().all(|(_, given)| *given);
    let u = [velocities[0].0, velocities[1].0, velocities[2].0];
    let q = [rotations[p], rotations[p + 1], rotations[p + 2]];
    let in_segment = |error| SphericalError { segment: k, error };
    let solved = match SphericalSegment::solve(&q, &u) {
        // exact data sampled densely: determinants below the general tolerance,
        // far above the data's rounding; the closed form where it is usable there,
        // else the minimal-energy construction as for vanishing ones
        Err(SegmentError::VanishingDeterminant { .. }) if all_given => {
            match SphericalSegment::solve_with(&q, &u, DENSE_DETERMINANT_TOLERANCE) {
                Ok(seg) if seg.is_admissible() => Ok(seg),
                _ => return Ok(None),
            }
        }
        other => other,
    };
    match solved {
        Ok(seg) if all_given => {
            if mode == Mode::Strict
                && let Some((condition, value)) =
                    seg.admissibility().and_then(|a| a.failures().next())
            {
                return Err(in_segment(SegmentError::Inadmissible { condition, value }));
            }
            Ok(Some(seg))
        }
        Ok(seg) => {
            let trusted = normalised_determinant(&seg, &q) >= TRUST_ESTIMATES_ABOVE;
            let shapely = norm_ratio_bound(seg.q()) >= TRUST_SHAPE_ABOVE;
            // with times, a given velocity the estimates would make too slow for
            // the time map to follow: the minimal-energy construction holds it at
            // its floor instead (without times the closed form's factor stands, and
            // so does one pointing against the turn, which that construction would
            // refuse)
            let t2 = seg.t2();
            let brisk = keys.durations().is_none()
                || (0..3).all(|node| {
                    !velocities[node].1
                        || u[node].dot(&node_turn(rotations, p, node)) < 0.0
                        || seg.phi()[node]
                            >= speed_floor(keys, u[node], 0.0, (p, node, t2), MONOTONE_LIMIT)
                });
            Ok((trusted && shapely && brisk && seg.is_admissible()).then_some(seg))
        }
        // degenerate data (a rotation about one axis, repeated rotations): the
        // cubic is not determined, and the minimal-energy construction chooses
        Err(SegmentError::VanishingDeterminant { .. }) => Ok(None),
        // given velocities determine the cubic uniquely, and it is unusable
        Err(error) if all_given => Err(in_segment(error)),
        Err(_) => Ok(None),
    }
}

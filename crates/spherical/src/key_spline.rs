//! The rotation of the key layout: one cubic quaternion per interval between consecutive
//! positions, together a $C^2$ spline in ℝ⁴ through the unit keys on the [`Knots`]
//! ([maths §12](crate::maths#key-spline)).

use crate::{Knots, REST_ANGLE, RotationKeys, VelocitySource, check_norm};
use nalgebra::Quaternion;
use rational_motion_poly::{Poly, against_every_step, glitch_clamps, spline_slopes_with};
use rational_motion_quat::{QuatPoly, rotation_angle};
use thiserror::Error;

/// A given velocity whose direction is more than this far from the turn the keys make
/// around its position (the angle between it and the spline's own slope there, cosine
/// below $-\tfrac12$: more than 120°), and that points back against every step of the keys
/// next to it, is refused rather than honoured: honouring it would swing the body round
/// against its keys, and such data are a sign or frame mistake far more often than a motion
/// ([maths (K4)](crate::maths#eq-k4)). Otherwise a timed velocity is honoured exactly (the
/// body may briefly turn back); an untimed one, a direction only, needs no part against
/// every step, and its speed has the floor [`GIVEN_SPEED_FLOOR`].
pub const AGAINST_THE_TURN: f64 = -0.5;

/// Without times, a given direction moves at the spline's own speed times the cosine of its
/// angle to the spline's slope there, but at least this fraction of that speed: a direction
/// nearly across the keys' turn would otherwise bring the body almost to a stop there
/// ([maths (K4)](crate::maths#eq-k4)). The speed is continuous in the data.
pub const GIVEN_SPEED_FLOOR: f64 = 0.1;

/// The fewest knots at an end (up to and including the first clamp) whose third
/// differences decide its end condition: five points give two windows of four, the least that can show whether a cubic
/// continues ([maths (K3)](crate::maths#eq-k3)). With fewer, the end takes the secant.
const END_WINDOW_MIN: usize = 5;

/// The most knots of an end that its end condition reads: six points, three windows.
const END_WINDOW_MAX: usize = 6;

/// Why the key layout's rotation could not be built. Positions and segments are numbered
/// from 0; segment `k` runs from position `k` to `k + 1`.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum KeySplineError {
    /// The knots are not one per position.
    #[error("{knots} knots for {positions} positions: give one per position")]
    KnotCount {
        /// The number of knots.
        knots: usize,
        /// The number of positions.
        positions: usize,
    },
    /// A given velocity points against the turn the rotations make there.
    #[error(
        "position {position}: the given angular velocity points {angle_degrees:.0}° away from the turn the rotations make there ({kind}); check its sign and its frame (fixed or body), or drop it so that it is estimated"
    )]
    AgainstTheTurn {
        /// The position.
        position: usize,
        /// The angle between the given velocity and the spline's own slope there.
        angle_degrees: f64,
        /// What is refused: more than 120° off with times, no part along the turn without.
        kind: &'static str,
    },
    /// Without times, a velocity direction given where the rotation does not move (a
    /// neighbouring rotation is the same): its speed cannot be taken from the keys.
    #[error(
        "position {position}: a velocity is given where the rotation does not move (a neighbouring rotation is the same), and without times its speed cannot come from the keys; drop it, or give every position a time"
    )]
    GivenAtRest {
        /// The position.
        position: usize,
    },
    /// The cubic of a segment passes close to the origin of ℍ: the two rotations are
    /// nearly opposite (a turn of nearly 180° between consecutive keys).
    #[error(
        "segment {segment} (positions {segment}–{}): the rotation turns by {angle_degrees:.1}° between these positions, and the cubic through them comes too close to zero (the centre c = w/|q|² would blow up); add positions between them",
        segment + 1
    )]
    VanishingNorm {
        /// The segment.
        segment: usize,
        /// The rotation angle between its two keys.
        angle_degrees: f64,
    },
}

/// The slopes of the rotation's spline through the unit keys `keys` on knots `spacing` apart,
/// with the slopes `clamps` fixed (given velocities, rests, timing glitches) and the free
/// ends' `secant_weights` ([maths (K3)](crate::maths#eq-k3)): [`KeySpline::fit`]'s last solve.
/// A version 5 motion file rebuilds the rotation's slopes with it from the keys, the clamps
/// and the two weights alone, to the bit.
pub fn rotation_slopes(
    keys: &[Quaternion<f64>],
    spacing: &[f64],
    clamps: &[Option<Quaternion<f64>>],
    secant_weights: [f64; 2],
) -> Vec<Quaternion<f64>> {
    spline_slopes_with(keys, spacing, clamps, secant_weights)
}

/// The rotation of a key-layout motion: segment $k$ is the cubic $q_k(t)$, $t \in [0, 1]$,
/// the Hermite interpolant of the unit keys $Q_k, Q_{k+1}$ and the slopes $h_k m_k$,
/// $h_k m_{k+1}$ of the $C^2$ spline through the keys on the knots
/// ([maths §12](crate::maths#key-spline)). Given velocities are met exactly (with times,
/// magnitude included), rests hold still, and everything else is the spline's own.
///
/// It holds the keys, the knot spacing and the slopes; [`KeySpline::segment`] forms a
/// segment's cubic when it is asked for ([`key_segment`]), so that a long spline's cubics
/// are never all held twice (here and in the motion built from them).
#[derive(Debug, Clone, PartialEq)]
pub struct KeySpline {
    rotations: Vec<Quaternion<f64>>,
    spacing: Vec<f64>,
    slopes: Vec<Quaternion<f64>>,
    sources: Vec<VelocitySource>,
    secant_weights: [f64; 2],
}

impl KeySpline {
    /// Fits the rotation to `keys` on `knots`:
    ///
    /// 1. a rest where a zero angular velocity is given, and at both ends of every step
    ///    of at most `REST_ANGLE` (a repeated rotation, which the body holds);
    /// 2. the spline with only those clamps, whose slopes at the given velocities test them
    ///    ([`AGAINST_THE_TURN`]) and, without times, give their speed factors
    ///    $\varphi = m\cdot U/|U|^2$;
    /// 3. the spline with every clamp: $m_\ell = U_\ell$ with times (the given velocity per
    ///    time unit), $\varphi_\ell U_\ell$ without, $0$ at rests; free ends closed by the
    ///    roughness-weighted blend of not-a-knot and the secant
    ///    ([maths (K3)](crate::maths#eq-k3)).
    ///
    /// # Errors
    /// [`KeySplineError`] naming the position or segment.
    pub fn fit(keys: &RotationKeys, knots: &Knots) -> Result<Self, KeySplineError> {
        let (mut clamps, sources) = clamps(keys, knots)?;
        let q = keys.rotations();
        let n = q.len();
        let h = knots.spacing();
        let glitches = knots.timing_glitches();
        if glitches.iter().any(|w| *w > 0.0) {
            // slopes across timing glitches (K6), from the spline without them
            let free = spline_slopes_with(q, h, &clamps, end_weights(q, h, &clamps));
            glitch_clamps(q, h, &mut clamps, &free, glitches);
        }
        let secant_weights = end_weights(q, h, &clamps);
        let slopes = rotation_slopes(q, h, &clamps, secant_weights);
        for k in 0..n - 1 {
            let seg = key_segment(&q[k], &slopes[k], &q[k + 1], &slopes[k + 1], h[k]);
            if check_norm(&seg).is_err() {
                return Err(KeySplineError::VanishingNorm {
                    segment: k,
                    angle_degrees: rotation_angle(&q[k], &q[k + 1]).to_degrees(),
                });
            }
        }
        Ok(Self {
            rotations: q.to_vec(),
            spacing: h.to_vec(),
            slopes,
            sources,
            secant_weights,
        })
    }

    /// The test [`KeySpline::fit`] applies to given velocities, alone: every given velocity
    /// either within the bounds of [`AGAINST_THE_TURN`] of the turn the keys make there, or
    /// the error naming the first that is not. The facade runs it where the source's closed
    /// form takes the velocities instead (the triple layout's own tests let a reversed
    /// velocity through as an inadmissible segment).
    ///
    /// # Errors
    /// [`KeySplineError::KnotCount`] and [`KeySplineError::AgainstTheTurn`].
    pub fn check_velocities(keys: &RotationKeys, knots: &Knots) -> Result<(), KeySplineError> {
        match clamps(keys, knots) {
            Err(e @ (KeySplineError::AgainstTheTurn { .. } | KeySplineError::KnotCount { .. })) => {
                Err(e)
            }
            _ => Ok(()),
        }
    }

    /// The number of segments: one per interval between keys.
    pub fn segment_count(&self) -> usize {
        self.spacing.len()
    }

    /// Segment `k`'s cubic in the local parameter $t \in [0, 1]$ ([`key_segment`] of its
    /// keys and slopes), or `None` past the last segment.
    pub fn segment(&self, k: usize) -> Option<QuatPoly<4>> {
        (k < self.segment_count()).then(|| self.cubic(k))
    }

    /// The cubics, one per segment, in order.
    pub fn segments(&self) -> impl ExactSizeIterator<Item = QuatPoly<4>> + '_ {
        (0..self.segment_count()).map(|k| self.cubic(k))
    }

    /// Segment `k`'s cubic, `k` below [`KeySpline::segment_count`].
    fn cubic(&self, k: usize) -> QuatPoly<4> {
        key_segment(
            &self.rotations[k],
            &self.slopes[k],
            &self.rotations[k + 1],
            &self.slopes[k + 1],
            self.spacing[k],
        )
    }

    /// The unit keys $Q_k$ the spline passes through (after the sign choices of the
    /// [`RotationKeys`]).
    pub fn rotations(&self) -> &[Quaternion<f64>] {
        &self.rotations
    }

    /// The keys and the slopes, given up: what a key-layout motion keeps to rebuild its
    /// cubics ([`key_segment`]).
    pub fn into_rotations_and_slopes(self) -> (Vec<Quaternion<f64>>, Vec<Quaternion<f64>>) {
        (self.rotations, self.slopes)
    }

    /// The spline's slopes $m_\ell = dq/ds$ at the knots (per time unit with times).
    pub fn slopes(&self) -> &[Quaternion<f64>] {
        &self.slopes
    }

    /// Where each position's velocity comes from: given, a rest, or estimated (the
    /// spline's own slope).
    pub fn sources(&self) -> &[VelocitySource] {
        &self.sources
    }

    /// The secant weights $w$ of the first and last knot's end conditions (0: not-a-knot,
    /// 1: the secant; [maths (K3)](crate::maths#eq-k3)); unused where the end is clamped.
    pub fn secant_weights(&self) -> [f64; 2] {
        self.secant_weights
    }
}

/// The key layout's cubic between the unit keys $Q_0, Q_1$ with slopes $m_0, m_1$ (per unit
/// of the knots' parameter) over an interval of length $h$: the cubic Hermite interpolant
/// of $Q_0, h m_0$ and $Q_1, h m_1$ in the local parameter $t \in [0, 1]$
/// ([maths §12](crate::maths#key-spline)). The fit and the motion file's reader both form
/// the cubics here, so a motion read back is the fitted one to the bit.
pub fn key_segment(
    q0: &Quaternion<f64>,
    m0: &Quaternion<f64>,
    q1: &Quaternion<f64>,
    m1: &Quaternion<f64>,
    h: f64,
) -> QuatPoly<4> {
    Poly::cubic_hermite(*q0, *m0 * h, *q1, *m1 * h)
}

/// The rotation's clamps and velocity sources ([maths (K4)](crate::maths#eq-k4)): rests at
/// given zero velocities and at repeated rotations, given velocities tested against the
/// spline with the rests alone and clamped.
#[expect(
    clippy::type_complexity,
    reason = "one clamp and one source per position"
)]
fn clamps(
    keys: &RotationKeys,
    knots: &Knots,
) -> Result<(Vec<Option<Quaternion<f64>>>, Vec<VelocitySource>), KeySplineError> {
    let q = keys.rotations();
    let n = q.len();
    if knots.len() != n {
        return Err(KeySplineError::KnotCount {
            knots: knots.len(),
            positions: n,
        });
    }
    let h = knots.spacing();
    let mut sources = vec![VelocitySource::Estimated; n];
    let mut clamps: Vec<Option<Quaternion<f64>>> = vec![None; n];
    let zero = Quaternion::new(0.0, 0.0, 0.0, 0.0);
    for i in 0..n - 1 {
        if rotation_angle(&q[i], &q[i + 1]) <= REST_ANGLE {
            for p in [i, i + 1] {
                clamps[p] = Some(zero);
                sources[p] = VelocitySource::Rest;
            }
        }
    }
    let mut given = Vec::new();
    for p in 0..n {
        if let Some(u) = keys.given(p) {
            if u.norm_squared() == 0.0 {
                clamps[p] = Some(zero);
                sources[p] = VelocitySource::Rest;
            } else {
                given.push((p, u));
            }
        }
    }
    if !given.is_empty() {
        let free = spline_slopes_with(q, h, &clamps, end_weights(q, h, &clamps));
        for &(p, u) in &given {
            let m = free[p];
            let cos = m.dot(&u) / (m.norm() * u.norm());
            let timed = knots.is_timed();
            if !timed && m.norm_squared() == 0.0 {
                return Err(KeySplineError::GivenAtRest { position: p });
            }
            // against the spline's slope, and against both steps of the keys next to it
            let threshold = if timed { AGAINST_THE_TURN } else { 0.0 };
            let refuse = !(cos >= threshold) && against_every_step(q, p, &u);
            if refuse && m.norm() > 0.0 {
                return Err(KeySplineError::AgainstTheTurn {
                    position: p,
                    angle_degrees: cos.clamp(-1.0, 1.0).acos().to_degrees(),
                    kind: if timed {
                        "more than 120° off and against the steps of the keys, with times"
                    } else {
                        "against the turn and the steps of the keys, without times"
                    },
                });
            }
            // with times the velocity is met as given; without, only its direction is
            // data, and its speed is the spline's own along it, with a floor
            clamps[p] = Some(if timed {
                u
            } else {
                u * (m.norm() / u.norm() * cos.max(GIVEN_SPEED_FLOOR))
            });
            sources[p] = VelocitySource::Given;
        }
    }
    Ok((clamps, sources))
}

/// The secant weights of the two ends: $w = \rho^2$ from the roughness $\rho$ of the third
/// divided differences of the first (last) free knots ([maths (K3)](crate::maths#eq-k3)).
fn end_weights(q: &[Quaternion<f64>], h: &[f64], clamps: &[Option<Quaternion<f64>>]) -> [f64; 2] {
    let n = q.len();
    // the free knots from each end up to the first clamp, at most END_WINDOW_MAX
    let reach = |order: &mut dyn Iterator<Item = usize>| -> Vec<usize> {
        let mut out = Vec::new();
        for i in order {
            out.push(i);
            if clamps[i].is_some() || out.len() == END_WINDOW_MAX {
                break;
            }
        }
        out
    };
    let first = reach(&mut (0..n));
    let last = reach(&mut (0..n).rev());
    let weight = |idx: &[usize]| -> f64 {
        if idx.len() < END_WINDOW_MIN || clamps[idx[0]].is_some() {
            return 1.0;
        }
        let s: Vec<f64> = {
            // knot positions relative to the first point of the window (signs do not
            // matter: divided differences of a reversed sequence only change sign)
            let mut s = vec![0.0];
            for w in idx.windows(2) {
                let a = w[0].min(w[1]);
                s.push(s[s.len() - 1] + h[a]);
            }
            s
        };
        let d3: Vec<Quaternion<f64>> = (0..idx.len() - 3)
            .map(|j| {
                third_difference(
                    &[q[idx[j]], q[idx[j + 1]], q[idx[j + 2]], q[idx[j + 3]]],
                    &s[j..j + 4],
                )
            })
            .collect();
        let mut num = 0.0;
        let mut den = 0.0;
        for w in d3.windows(2) {
            num += (w[1] - w[0]).norm_squared();
            den += w[0].norm_squared() + w[1].norm_squared();
        }
        if !(den > 0.0) {
            return 1.0;
        }
        let rho = (num / den).min(1.0);
        rho * rho
    };
    [weight(&first), weight(&last)]
}

/// The third divided difference of four points at the parameters `s`.
fn third_difference(p: &[Quaternion<f64>; 4], s: &[f64]) -> Quaternion<f64> {
    let mut v = *p;
    for level in 1..4 {
        for j in 0..4 - level {
            v[j] = (v[j + 1] - v[j]) / (s[j + level] - s[j]);
        }
    }
    v[0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{RotationKey, Velocity};
    use nalgebra::{UnitQuaternion, Vector3};
    use rational_motion_quat::angular_velocity_fixed;

    fn tumble(t: f64) -> UnitQuaternion<f64> {
        UnitQuaternion::from_euler_angles(
            0.7 * t + 0.3 * (1.3 * t).sin(),
            0.4 * (0.9 * t).cos(),
            0.5 * t,
        )
    }

    fn keys(times: &[f64], velocity: impl Fn(usize) -> Option<Velocity>) -> RotationKeys {
        let k: Vec<RotationKey> = times
            .iter()
            .enumerate()
            .map(|(i, t)| RotationKey {
                rotation: *tumble(*t).quaternion(),
                velocity: velocity(i),
            })
            .collect();
        RotationKeys::new(&k).unwrap()
    }

    /// The largest angle between the spline and the tumbling body on `times`.
    fn worst(s: &KeySpline, times: &[f64]) -> f64 {
        let mut worst = 0.0f64;
        for (k, seg) in s.segments().enumerate() {
            for j in 0..=20 {
                let t = j as f64 / 20.0;
                let tau = times[k] + t * (times[k + 1] - times[k]);
                let q = seg.eval(t);
                worst = worst.max(rotation_angle(&q, tumble(tau).quaternion()));
            }
        }
        worst
    }

    #[test]
    fn interpolates_converges_and_is_c2_in_time() {
        let mut errors = Vec::new();
        for n in [17, 33, 65] {
            let times: Vec<f64> = (0..n)
                .map(|i| 6.0 * (i as f64 / (n - 1) as f64).powf(1.2))
                .collect();
            let k = keys(&times, |_| None);
            let s = KeySpline::fit(&k, &Knots::from_times(&times).unwrap()).unwrap();
            for (i, seg) in s.segments().enumerate() {
                assert!((seg.eval(0.0) - k.rotations()[i]).norm() < 1e-15);
                assert!((seg.eval(1.0) - k.rotations()[i + 1]).norm() < 1e-15);
            }
            // second derivatives in time agree at every inner knot
            let h = Knots::from_times(&times).unwrap().spacing().to_vec();
            for i in 1..n - 1 {
                let a =
                    s.segment(i - 1).unwrap().eval_with_derivatives(1.0)[2] / (h[i - 1] * h[i - 1]);
                let b = s.segment(i).unwrap().eval_with_derivatives(0.0)[2] / (h[i] * h[i]);
                assert!((a - b).norm() < 1e-9 * a.norm().max(1.0), "{i}");
            }
            errors.push(worst(&s, &times));
        }
        // order about 4 (two halvings: at least 12× each)
        assert!(
            errors[0] / errors[1] > 10.0 && errors[1] / errors[2] > 12.0,
            "{errors:?}"
        );
        assert!(errors[2] < 1e-5, "{errors:?}");
    }

    #[test]
    fn given_velocities_are_met_refused_when_reversed_and_rests_hold() {
        let times: Vec<f64> = (0..21).map(|i| 0.1 * i as f64).collect();
        let knots = Knots::from_times(&times).unwrap();
        // the exact angular velocity at key 4, in the fixed frame
        let exact = |t: f64| {
            let e = 1e-6;
            let (a, b) = (tumble(t - e), tumble(t + e));
            let dq = (b.quaternion() - a.quaternion()) / (2.0 * e);
            angular_velocity_fixed(tumble(t).quaternion(), &dq)
        };
        let w = exact(0.4);
        let k = keys(&times, |i| (i == 4).then_some(Velocity::Fixed(w)));
        let s = KeySpline::fit(&k, &knots).unwrap();
        assert_eq!(s.sources()[4], VelocitySource::Given);
        let [q, dq, _] = s.segment(4).unwrap().eval_with_derivatives(0.0);
        let got = angular_velocity_fixed(&q, &(dq / 0.1));
        assert!((got - w).norm() < 1e-12 * w.norm(), "{got} against {w}");
        // reversed: refused, naming the position
        let k = keys(&times, |i| (i == 4).then_some(Velocity::Fixed(-w)));
        let e = KeySpline::fit(&k, &knots).unwrap_err();
        assert!(
            matches!(e, KeySplineError::AgainstTheTurn { position: 4, .. }),
            "{e}"
        );
        // a rest at key 7 stops the body there, and the motion far from it barely changes
        let k = keys(&times, |i| {
            (i == 7).then_some(Velocity::Fixed(Vector3::zeros()))
        });
        let rest = KeySpline::fit(&k, &knots).unwrap();
        assert_eq!(rest.sources()[7], VelocitySource::Rest);
        assert!(rest.slopes()[7].norm() == 0.0);
        let plain = KeySpline::fit(&keys(&times, |_| None), &knots).unwrap();
        let change = |seg: usize| {
            (0..=10)
                .map(|j| {
                    (rest.segment(seg).unwrap().eval(j as f64 / 10.0)
                        - plain.segment(seg).unwrap().eval(j as f64 / 10.0))
                    .norm()
                })
                .fold(0.0f64, f64::max)
        };
        // the C² spline's influence decays by about 2 − √3 ≈ 0.27 per knot
        assert!(change(6) > 10.0 * change(2), "{} {}", change(6), change(2));
        assert!(change(0) < 0.05 * change(6));
    }

    #[test]
    fn repeated_rotations_hold_still_and_two_keys_interpolate() {
        let times = [0.0, 1.0, 2.0, 3.0, 4.0];
        let z = |a: f64| RotationKey {
            rotation: *UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a).quaternion(),
            velocity: None,
        };
        let k = RotationKeys::new(&[z(0.0), z(0.0), z(0.0), z(0.5), z(1.0)]).unwrap();
        let s = KeySpline::fit(&k, &Knots::from_times(&times).unwrap()).unwrap();
        for seg in s.segments().take(2) {
            for j in 0..=10 {
                assert!((seg.eval(j as f64 / 10.0) - k.rotations()[0]).norm() < 1e-15);
            }
        }
        assert_eq!(s.sources()[2], VelocitySource::Rest);
        // two keys: one cubic, the straight line in ℝ⁴
        let k = RotationKeys::new(&[z(0.0), z(1.0)]).unwrap();
        let s = KeySpline::fit(&k, &Knots::from_times(&[0.0, 2.0]).unwrap()).unwrap();
        let mid = s.segment(0).unwrap().eval(0.5);
        let angle = rotation_angle(&mid, &k.rotations()[0]);
        assert!((angle - 0.5).abs() < 1e-12, "{angle}");
    }
}

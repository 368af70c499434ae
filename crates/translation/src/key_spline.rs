//! The centre of the key layout: $c = w/r$ on every interval, with $r = |q|^2$ of the
//! rotation's cubic and $w$ of degree six matching the $C^2$ cubic spline through the
//! centres to second order at both ends ([maths (K5)](crate::maths#eq-k5)).

use crate::{CenterKeys, REST_STEP, TangentSource};
use nalgebra::Vector3;
use rational_motion_poly::{Poly, Poly3, against_every_step, glitch_clamps, spline_slopes_with};
/// A cubic quaternion curve (the rotation crate's `QuatPoly<4>`).
type QuatPoly<const C: usize> = Poly<C, nalgebra::Quaternion<f64>>;
use rational_motion_spherical::{AGAINST_THE_TURN, GIVEN_SPEED_FLOOR, Knots};
use thiserror::Error;

/// Why the key layout's centre could not be built. Positions are numbered from 0.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CenterSplineError {
    /// The centres, the knots and the velocities disagree in number.
    #[error("{centres} centres, {knots} knots and {velocities} velocities: give one per position")]
    Count {
        /// Centres.
        centres: usize,
        /// Knots.
        knots: usize,
        /// Linear velocities.
        velocities: usize,
    },
    /// A tangent (a direction) given where the centre does not move, so that its speed
    /// cannot come from the centres.
    #[error(
        "position {position}: a tangent is given where the centre does not move (a neighbouring centre is the same), so its speed cannot come from the centres; drop it, give a zero tangent for a rest, or give times and a linear velocity"
    )]
    TangentAtRest {
        /// The position.
        position: usize,
    },
    /// A given linear velocity or tangent points against the path the centres take there.
    #[error(
        "position {position}: the given {what} points {angle_degrees:.0}° away from the way the centres move there; check its sign and frame, or drop it so that it is estimated"
    )]
    AgainstThePath {
        /// The position.
        position: usize,
        /// `linear velocity` or `tangent`.
        what: &'static str,
        /// The angle between it and the spline's own slope there.
        angle_degrees: f64,
    },
}

/// The centre of a key-layout motion: per segment the numerator $w_k$ (degree ≤ 6, local
/// parameter $t \in [0, 1]$) of $c = w_k/|q_k|^2$ ([maths (K5)](crate::maths#eq-k5)), which
/// interpolates the centres and is $C^2$ in the knots' parameter wherever the cubic spline
/// through the centres is (everywhere but at given velocities and rests, where it is $C^1$).
///
/// It holds the centres, the knot spacing and the spline's slopes; [`CenterSpline::numerator`]
/// forms a segment's $w_k$ over the rotation's cubic when it is asked for
/// ([`key_centre_numerator`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CenterSpline {
    centres: Vec<Vector3<f64>>,
    spacing: Vec<f64>,
    slopes: Vec<Vector3<f64>>,
    sources: Vec<TangentSource>,
}

impl CenterSpline {
    /// Fits the centre to the `centres` on the `knots`: the cubic spline $s$ through the
    /// centres (not-a-knot ends; given `velocities`, per time unit with times, met exactly;
    /// given tangent directions met with the spline's own speed along them; a rest at a zero
    /// tangent and at both ends of every step of at most `REST_STEP` times the largest),
    /// whose segment $k$ over the rotation's cubic $q_k$ is the $w_k$ of
    /// [(K5)](crate::maths#eq-k5) ([`CenterSpline::numerator`]).
    ///
    /// # Errors
    /// [`CenterSplineError::Count`], and [`CenterSplineError::AgainstThePath`] for a given
    /// velocity more than 120° from the spline's own slope there ([`AGAINST_THE_TURN`]) or
    /// a tangent with no part along it.
    pub fn fit(
        centres: &CenterKeys,
        velocities: &[Option<Vector3<f64>>],
        knots: &Knots,
    ) -> Result<Self, CenterSplineError> {
        let c = centres.centers();
        let n = c.len();
        if knots.len() != n || (!velocities.is_empty() && velocities.len() != n) {
            return Err(CenterSplineError::Count {
                centres: n,
                knots: knots.len(),
                velocities: velocities.len(),
            });
        }
        let (mut clamps, sources) = clamps(centres, velocities, knots);
        let clamps = &mut clamps;
        let sources = sources?;
        let h = knots.spacing();
        let glitches = knots.timing_glitches();
        if glitches.iter().any(|w| *w > 0.0) {
            // slopes across timing glitches (K6), from the spline without them
            let free = spline_slopes_with(c, h, clamps, clamped_short_ends(clamps));
            glitch_clamps(c, h, clamps, &free, glitches);
        }
        let slopes = centre_slopes(c, h, clamps);
        Ok(Self {
            centres: c.to_vec(),
            spacing: h.to_vec(),
            slopes,
            sources,
        })
    }

    /// The test [`CenterSpline::fit`] applies to given linear velocities and tangents, alone:
    /// the error naming the first that points against the centres' path, if any (the triple
    /// layout takes given tangents as they are).
    ///
    /// # Errors
    /// [`CenterSplineError::AgainstThePath`].
    pub fn check_velocities(
        centres: &CenterKeys,
        velocities: &[Option<Vector3<f64>>],
        knots: &Knots,
    ) -> Result<(), CenterSplineError> {
        match clamps(centres, velocities, knots).1 {
            Err(e @ CenterSplineError::AgainstThePath { .. }) => Err(e),
            _ => Ok(()),
        }
    }

    /// Segment `k`'s numerator $w_k$ over the rotation's cubic `q` on that segment
    /// ([`key_centre_numerator`] of its centres and slopes), or `None` past the last
    /// segment.
    pub fn numerator(&self, k: usize, q: &QuatPoly<4>) -> Option<Poly3<7>> {
        let h = *self.spacing.get(k)?;
        Some(key_centre_numerator(
            self.centres[k],
            self.slopes[k],
            self.centres[k + 1],
            self.slopes[k + 1],
            h,
            q,
        ))
    }

    /// The slopes, given up: what a key-layout motion keeps to rebuild its numerators
    /// ([`key_centre_numerator`]).
    pub fn into_slopes(self) -> Vec<Vector3<f64>> {
        self.slopes
    }

    /// The slopes of the cubic spline through the centres at the knots (per time unit with
    /// times): the centre's velocities there.
    pub fn slopes(&self) -> &[Vector3<f64>] {
        &self.slopes
    }

    /// Where each position's velocity comes from: given, a rest, or estimated (the
    /// spline's own slope).
    pub fn sources(&self) -> &[TangentSource] {
        &self.sources
    }
}

/// The centre's clamps and velocity sources ([maths (K4)](crate::maths#eq-k4)): rests at
/// repeated centres and given zeros, given velocities and tangents tested against the spline
/// with the rests alone and clamped. The clamps are returned even when a test fails.
#[expect(
    clippy::type_complexity,
    reason = "one clamp and one source per position"
)]
fn clamps(
    centres: &CenterKeys,
    velocities: &[Option<Vector3<f64>>],
    knots: &Knots,
) -> (
    Vec<Option<Vector3<f64>>>,
    Result<Vec<TangentSource>, CenterSplineError>,
) {
    let c = centres.centers();
    let n = c.len();
    let h = knots.spacing();
    let mut sources = vec![TangentSource::Estimated; n];
    let mut clamps: Vec<Option<Vector3<f64>>> = vec![None; n];
    let largest = c
        .windows(2)
        .map(|p| (p[1] - p[0]).norm())
        .fold(0.0f64, f64::max);
    for i in 0..n - 1 {
        let step = (c[i + 1] - c[i]).norm();
        if !(step > REST_STEP * largest) {
            for p in [i, i + 1] {
                clamps[p] = Some(Vector3::zeros());
                sources[p] = TangentSource::Rest;
            }
        }
    }
    // given data: a linear velocity (per time unit), or a direction, or a rest
    enum Given {
        Velocity(Vector3<f64>),
        Direction(Vector3<f64>),
    }
    let mut given = Vec::new();
    for p in 0..n {
        if let Some(v) = velocities.get(p).copied().flatten() {
            if v.norm_squared() == 0.0 {
                clamps[p] = Some(Vector3::zeros());
                sources[p] = TangentSource::Rest;
            } else {
                given.push((p, Given::Velocity(v)));
            }
        } else if let Some(t) = centres.given(p) {
            // the given tangent alone: the key layout never forms the stencil estimates
            let d = t.vector();
            if d.norm_squared() == 0.0 {
                clamps[p] = Some(Vector3::zeros());
                sources[p] = TangentSource::Rest;
            } else {
                given.push((p, Given::Direction(d)));
            }
        }
    }
    if !given.is_empty() {
        let free = spline_slopes_with(c, h, &clamps, clamped_short_ends(&clamps));
        for (p, g) in &given {
            let m = free[*p];
            let (d, what) = match g {
                Given::Velocity(v) => (*v, "linear velocity"),
                Given::Direction(d) => (*d, "tangent"),
            };
            let cos = m.dot(&d) / (m.norm() * d.norm());
            // against the spline's slope, and against both steps of the centres next to it
            let threshold = match g {
                Given::Velocity(_) => AGAINST_THE_TURN,
                Given::Direction(_) => 0.0,
            };
            let refuse = !(cos >= threshold) && against_every_step(c, *p, &d);
            if matches!(g, Given::Direction(_)) && m.norm_squared() == 0.0 {
                return (
                    clamps,
                    Err(CenterSplineError::TangentAtRest { position: *p }),
                );
            }
            if refuse && m.norm() > 0.0 {
                let e = CenterSplineError::AgainstThePath {
                    position: *p,
                    what,
                    angle_degrees: cos.clamp(-1.0, 1.0).acos().to_degrees(),
                };
                return (clamps, Err(e));
            }
            clamps[*p] = Some(match g {
                Given::Velocity(v) => *v,
                Given::Direction(d) => d * (m.norm() / d.norm() * cos.max(GIVEN_SPEED_FLOOR)),
            });
            sources[*p] = TangentSource::Given;
        }
    }
    (clamps, Ok(sources))
}

/// The numerator $w$ on one interval ([maths (K5)](crate::maths#eq-k5)): with the local
/// origin $T$ at the middle of the two centres and the cubic $S$ of the spline in the local
/// parameter, $w = W + \gamma b + T r$, where $W$ is the quintic Hermite interpolant of
/// $rS$ and its first two derivatives at both ends, $b = t^3(1-t)^3$, and $\gamma$ makes
/// $W + \gamma b$ the least-squares fit of $rS$ on $[0, 1]$. Here $c_0, c_1$ are the
/// centres, $m_0, m_1$ the spline's slopes there (per unit of the knots' parameter), $h$ the
/// interval's length and `q` the rotation's cubic on it. The fit and the motion file's
/// reader both form the numerators here, so a motion read back is the fitted one to the bit.
pub fn key_centre_numerator(
    c0: Vector3<f64>,
    m0: Vector3<f64>,
    c1: Vector3<f64>,
    m1: Vector3<f64>,
    h: f64,
    q: &QuatPoly<4>,
) -> Poly3<7> {
    let origin = (c0 + c1) * 0.5;
    let s: Poly3<4> = Poly::cubic_hermite(c0 - origin, m0 * h, c1 - origin, m1 * h);
    let r: Poly<7> = q.norm_squared();
    let rs: Poly3<10> = Poly::product(&r, &s);
    let [v0, d0, dd0] = rs.eval_with_derivatives(0.0);
    let [v1, d1, dd1] = rs.eval_with_derivatives(1.0);
    let quintic = quintic_hermite([v0, d0, dd0], [v1, d1, dd1]);
    // b = t³(1 − t)³ and ∫₀¹ b² = B(7, 7) = 6!·6!/13! = 1/12012
    let b: Poly<7> = Poly::new([0.0, 0.0, 0.0, 1.0, -3.0, 3.0, -1.0]);
    let residual: Poly3<10> = rs - quintic.widen();
    // γ = 12012 ∫₀¹ b·residual, one moment per coefficient: ∫₀¹ t^{3+j}(1 − t)³ dt =
    // B(4 + j, 4) = 3!·(3 + j)!/(7 + j)! (the residual's t⁰ … t² vanish: the quintic takes
    // rs's value, slope and curvature at t = 0), ten multiply-adds instead of forming the
    // product of degree 15 and integrating it
    let gamma = residual
        .coeffs
        .iter()
        .zip(OVERLAP_MOMENTS)
        .fold(Vector3::zeros(), |g, (c, m)| g + c * m);
    let mut w: Poly3<7> = quintic.widen() + b.times_vector(&gamma);
    for (wi, ri) in w.coeffs.iter_mut().zip(r.coeffs) {
        *wi += origin * ri;
    }
    w
}

/// $12012\,\int_0^1 t^{3+j}(1 - t)^3\,dt = 12012 \cdot 6/((4 + j)(5 + j)(6 + j)(7 + j))$ for
/// $j = 0, \dots, 9$: the weights of the residual's coefficients in γ
/// ([`key_centre_numerator`]; 12012 = 1/∫₀¹ b²).
const OVERLAP_MOMENTS: [f64; 10] = {
    let mut m = [0.0; 10];
    let mut j = 0;
    while j < 10 {
        let d = (4 + j) * (5 + j) * (6 + j) * (7 + j);
        m[j] = 72072.0 / d as f64;
        j += 1;
    }
    m
};

/// The quintic with the given value, first and second derivative at $t = 0$ and $t = 1$.
fn quintic_hermite(at0: [Vector3<f64>; 3], at1: [Vector3<f64>; 3]) -> Poly3<6> {
    let [p0, v0, a0] = at0;
    let [p1, v1, a1] = at1;
    // p(t) = p₀ + v₀t + a₀t²/2 + c₃t³ + c₄t⁴ + c₅t⁵; the three end conditions at t = 1
    // give c₃, c₄, c₅ (the inverse of the 3×3 system of t³, t⁴, t⁵ and their derivatives)
    let e0 = p1 - p0 - v0 - a0 * 0.5;
    let e1 = v1 - v0 - a0;
    let e2 = a1 - a0;
    let c3 = e0 * 10.0 - e1 * 4.0 + e2 * 0.5;
    let c4 = e0 * -15.0 + e1 * 7.0 - e2;
    let c5 = e0 * 6.0 - e1 * 3.0 + e2 * 0.5;
    Poly::new([p0, v0, a0 * 0.5, c3, c4, c5])
}

/// Free knots (the closing clamp's not counted) an end run needs for not-a-knot when a clamp
/// closes it: five ([maths (K3)](crate::maths#eq-k3)). The rotation's ends count their window
/// with the clamp's knot, so the centre's secant reaches one free knot further.
const CLAMPED_RUN_MIN_FREE: usize = 5;

/// The slopes of the centre's spline through `centres` on knots `spacing` apart with the
/// slopes `clamps` fixed (given velocities, tangents at the spline's speed, rests, timing
/// glitches): [`CenterSpline::fit`]'s last solve, with its end conditions (the secant at
/// an end whose run to the first clamp is short, `CLAMPED_RUN_MIN_FREE`). A version 5
/// motion file rebuilds the centre's slopes with it from the centres and the clamps alone,
/// to the bit.
pub fn centre_slopes(
    centres: &[Vector3<f64>],
    spacing: &[f64],
    clamps: &[Option<Vector3<f64>>],
) -> Vec<Vector3<f64>> {
    spline_slopes_with(centres, spacing, clamps, clamped_short_ends(clamps))
}

/// The centre's secant weights at its two ends ([maths (K3)](crate::maths#eq-k3)): 0
/// (not-a-knot, SciPy's `CubicSpline`) except at an end whose run a clamp (a rest, a given
/// velocity or tangent) closes within fewer than [`CLAMPED_RUN_MIN_FREE`] free knots, which
/// takes the secant (1): there not-a-knot makes the run one cubic from the clamp's slope,
/// which over uneven intervals carries it past the data (measured: 1.52 times the
/// neighbours' box after a rest followed by a short interval), while the secant stays
/// between the last two centres.
fn clamped_short_ends(clamps: &[Option<Vector3<f64>>]) -> [f64; 2] {
    let n = clamps.len();
    let short = |order: &mut dyn Iterator<Item = usize>| {
        order
            .take(CLAMPED_RUN_MIN_FREE + 1)
            .position(|i| clamps[i].is_some())
            .is_some_and(|free| (1..CLAMPED_RUN_MIN_FREE).contains(&free))
    };
    let weight = |s: bool| if s { 1.0 } else { 0.0 };
    [weight(short(&mut (0..n))), weight(short(&mut (0..n).rev()))]
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn the_quintic_meets_its_six_conditions() {
        let a = [
            Vector3::new(1.0, 2.0, 3.0),
            Vector3::new(-1.0, 0.5, 0.0),
            Vector3::new(0.3, 0.0, -2.0),
        ];
        let b = [
            Vector3::new(0.0, 1.0, -1.0),
            Vector3::new(2.0, 0.0, 1.0),
            Vector3::new(-0.4, 1.0, 0.0),
        ];
        let p = quintic_hermite(a, b);
        let at0 = p.eval_with_derivatives(0.0);
        let at1 = p.eval_with_derivatives(1.0);
        for i in 0..3 {
            assert!(
                (at0[i] - a[i]).norm() < 1e-13 && (at1[i] - b[i]).norm() < 1e-13,
                "{i}"
            );
        }
    }

    #[test]
    fn the_centre_follows_the_spline_to_second_order_at_the_keys() {
        // a turning cubic quaternion and a curved centre: c = w/r matches s, s', s'' at
        // both ends and stays within the spline's curvature effect inside
        let q0 = *UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3).quaternion();
        let q1 = *UnitQuaternion::from_euler_angles(0.3, -0.1, 0.6).quaternion();
        let q: QuatPoly<4> = Poly::cubic_hermite(q0, (q1 - q0) * 1.1, q1, (q1 - q0) * 0.9);
        let (c0, c1) = (
            Vector3::new(1e6, 2.0, 3.0),
            Vector3::new(1e6 + 0.5, 2.2, 2.9),
        );
        let (m0, m1) = (Vector3::new(0.4, 0.3, 0.0), Vector3::new(0.6, -0.1, -0.2));
        let h = 0.8;
        let w = key_centre_numerator(c0, m0, c1, m1, h, &q);
        let r: Poly<7> = q.norm_squared();
        let s: Poly3<4> = Poly::cubic_hermite(c0, m0 * h, c1, m1 * h);
        for t in [0.0, 1.0] {
            let [w0, w1, w2] = w.eval_with_derivatives(t);
            let [r0, r1, r2] = r.eval_with_derivatives(t);
            let [s0, s1, s2] = s.eval_with_derivatives(t);
            // (r s)^(j) = w^(j): the quotient c = w/r has s's value and two derivatives
            assert!((w0 - s0 * r0).norm() < 1e-9, "{t}");
            assert!((w1 - (s1 * r0 + s0 * r1)).norm() < 1e-8, "{t}");
            assert!(
                (w2 - (s2 * r0 + s1 * (2.0 * r1) + s0 * r2)).norm() < 1e-7,
                "{t}"
            );
        }
        let worst = (0..=50)
            .map(|j| {
                let t = j as f64 / 50.0;
                (w.eval(t) / r.eval(t) - s.eval(t)).norm()
            })
            .fold(0.0f64, f64::max);
        assert!(worst < 1e-4, "{worst}");
    }

    #[test]
    fn the_bump_coefficient_is_the_least_squares_one() {
        // γ makes W + γb the least-squares fit of rS (maths (K5)): the residual
        // rS − (w − T r) is orthogonal to b, so no other γ leaves a smaller residual. Until
        // 2026-12-17 ∫b² was taken as 1/24024 instead of 1/12012, which doubled γ
        let q0 = *UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3).quaternion();
        let q1 = *UnitQuaternion::from_euler_angles(0.5, -0.3, 0.9).quaternion();
        let q: QuatPoly<4> = Poly::cubic_hermite(q0, (q1 - q0) * 1.3, q1, (q1 - q0) * 0.7);
        let (c0, c1) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(1.5, 2.4, 2.6));
        let (m0, m1) = (Vector3::new(0.9, 0.3, 0.0), Vector3::new(0.2, -0.4, -0.6));
        let h = 1.0;
        let origin = (c0 + c1) * 0.5;
        let w = key_centre_numerator(c0, m0, c1, m1, h, &q);
        let r: Poly<7> = q.norm_squared();
        let s: Poly3<4> = Poly::cubic_hermite(c0 - origin, m0 * h, c1 - origin, m1 * h);
        let rs: Poly3<10> = Poly::product(&r, &s);
        let mut w_local = w;
        for (wi, ri) in w_local.coeffs.iter_mut().zip(r.coeffs) {
            *wi -= origin * ri;
        }
        let b: Poly<7> = Poly::new([0.0, 0.0, 0.0, 1.0, -3.0, 3.0, -1.0]);
        let residual: Poly3<10> = rs - w_local.widen();
        let overlap: Poly3<16> = Poly::product(&b, &residual);
        let overlap = overlap.integrate_unit();
        // what is left is the cubic p's variation times b (of r's variation times the centre's
        // step): 3.0e-5 at most here; with the doubled γ it was 1.6e-3, and the overlap 8e-6
        let largest = (0..=50)
            .map(|j| residual.eval(j as f64 / 50.0).norm())
            .fold(0.0f64, f64::max);
        assert!(largest > 1e-5 && largest < 1e-4, "{largest}");
        assert!(
            overlap.norm() < 1e-9 * largest,
            "{overlap:?} against {largest}"
        );
    }
}

//! The cubic quaternion spline over all segments: the closed form where the data determine
//! the cubic, the minimal-energy construction elsewhere ([maths §4b](crate::maths#spherical-energy)).

use crate::energy::{self, Infeasible, Knot, Middle, Run};
use crate::segment::norm_ratio_bound;
use crate::{
    DENSE_DETERMINANT_TOLERANCE, REST_ANGLE, RotationKeys, SegmentError, Spacing, SphericalSegment,
};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use rational_motion_poly::{InteriorNode, MONOTONE_LIMIT, OutOfRange, locate_checked, map_pieces};
use rational_motion_quat::{angular_velocity_body, angular_velocity_fixed, chi, rotation_angle};
use thiserror::Error;

/// How inadmissible data ([(6)](crate::maths#eq-6) violated) are treated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Mode {
    /// Refuse inadmissible data with [`SegmentError::Inadmissible`] (and, in the
    /// translational part, any tangent length β ≤ 0).
    Strict,
    /// Build the spline whenever (1) has a solution with $0 < t_2 < 1$ and
    /// $\lambda_2 > 0$, and report the failed conditions of (6) per segment
    /// ([`SphericalSpline::inadmissible_segments`]): a $\varphi_i \le 0$ reverses the
    /// direction of motion at that position.
    #[default]
    Lenient,
}

/// Where the closed form may be used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Construction {
    /// The closed form where the given velocities determine the cubic, or where estimated
    /// ones are trustworthy (`TRUST_ESTIMATES_ABOVE`); the minimal-energy construction
    /// elsewhere. The most accurate: the closed form converges at order ≈ 5 with estimated
    /// velocities ([maths §4b](crate::maths#spherical-energy)).
    #[default]
    Hybrid,
    /// The closed form only where all three velocities are given; every other segment by
    /// the minimal-energy construction, without velocity estimates. It depends continuously
    /// on the data everywhere (noisy data never switch between constructions), at
    /// approximation order ≈ 3.
    MinimalEnergy,
}

/// Where a position's velocity quaternion comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VelocitySource {
    /// Given with the data.
    Given,
    /// Estimated from the rotations, and used by the closed form.
    Estimated,
    /// Chosen by the minimal-energy construction.
    Chosen,
    /// A rest (zero angular velocity): given as zero, or because the rotation does not
    /// move next to the position.
    Rest,
}

impl std::fmt::Display for VelocitySource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            VelocitySource::Given => "given",
            VelocitySource::Estimated => "estimated",
            VelocitySource::Chosen => "chosen",
            VelocitySource::Rest => "rest",
        })
    }
}

/// A segment of the spline could not be built: the segment-local reason
/// ([`SegmentError`]) with the segment it belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[error("segment {segment} (positions {}–{}): {error}", 2 * segment, 2 * segment + 2)]
pub struct SphericalError {
    /// The segment (0-based; it interpolates positions `2k`, `2k + 1`, `2k + 2`).
    pub segment: usize,
    /// Why.
    pub error: SegmentError,
}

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
fn normalised_determinant(seg: &SphericalSegment, q: &[Quaternion<f64>; 3]) -> f64 {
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

/// The $G^1$ cubic quaternion spline $q_S : \[0, N\] \to \mathbb H$ with integer knots through
/// $2N + 1$ rotations ([maths §3–§4](crate::maths#problem)). Segment $k$ (0-based) lives on
/// $\[k, k+1\]$ with local parameter $t = u - k$ and interpolates positions $2k, 2k+1, 2k+2$
/// at $t = 0, t_2, 1$.
///
/// Rotational $G^1$ holds at every junction by construction: both sides have $q = Q$ and
/// $q' \in \mu Q + \varphi U$ with the same $U$, so $q'_- = aQ + b\,q'_+$ with
/// $b = \varphi_3^{(k)}/\varphi_1^{(k+1)}$ (at a rest both sides have $q' \parallel Q$).
#[derive(Debug, Clone, PartialEq)]
pub struct SphericalSpline {
    segments: Vec<SphericalSegment>,
    rotations: Vec<Quaternion<f64>>,
    velocities: Vec<Quaternion<f64>>,
    sources: Vec<VelocitySource>,
}

/// What one position's velocity is before the fit.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Known {
    Given(Quaternion<f64>),
    Rest,
    Estimated(Quaternion<f64>),
    Unknown,
}

impl Known {
    fn of(keys: &RotationKeys, p: usize, knot: bool) -> Self {
        match keys.given(p) {
            Some(u) if u.norm_squared() == 0.0 => Known::Rest,
            Some(u) => Known::Given(u),
            None if knot && keys.rests_next_to(p) => Known::Rest,
            None => keys.estimate(p).map_or(Known::Unknown, Known::Estimated),
        }
    }

    /// The velocity the closed form can use.
    fn for_closed_form(self) -> Option<(Quaternion<f64>, bool)> {
        match self {
            Known::Given(u) => Some((u, true)),
            Known::Estimated(u) => Some((u, false)),
            Known::Rest | Known::Unknown => None,
        }
    }
}

impl SphericalSpline {
    /// Fits every segment of validated rotation keys, with interval sizes from the rotations
    /// alone ([`Spacing::new`] without centres).
    ///
    /// # Errors
    /// As [`SphericalSpline::fit_with`].
    pub fn fit(keys: &RotationKeys, mode: Mode) -> Result<Self, SphericalError> {
        Self::fit_with(keys, &Spacing::of_rotations(keys.rotations()), mode)
    }

    /// Fits every segment ([maths §4b](crate::maths#spherical-energy)): by the closed form
    /// where the velocities are given, or estimated and consistent with a cubic (admissible,
    /// and the determinants above `TRUST_ESTIMATES_ABOVE`); by the minimal-energy
    /// construction on the other segments, which honours every given velocity and chooses
    /// the others, with middle parameters and speeds from `spacing` (one size per interval).
    ///
    /// # Errors
    /// The first segment (lowest index) that cannot be built, with its [`SegmentError`]:
    /// given velocities that admit no admissible cubic (naming the position and what to do),
    /// a cubic through the origin of ℍ, and in [`Mode::Strict`]
    /// [`SegmentError::Inadmissible`] for the first violated condition of (6) of a
    /// closed-form segment whose velocities are all given.
    pub fn fit_with(
        keys: &RotationKeys,
        spacing: &Spacing,
        mode: Mode,
    ) -> Result<Self, SphericalError> {
        Self::fit_with_construction(keys, spacing, mode, Construction::Hybrid)
    }

    /// [`SphericalSpline::fit_with`] with the choice of where the closed form may be used
    /// ([`Construction`]).
    ///
    /// # Errors
    /// As [`SphericalSpline::fit_with`].
    pub fn fit_with_construction(
        keys: &RotationKeys,
        spacing: &Spacing,
        mode: Mode,
        construction: Construction,
    ) -> Result<Self, SphericalError> {
        let n = keys.segment_count();
        let rotations = keys.rotations();
        let count = rotations.len();
        if count < 3 || count.is_multiple_of(2) {
            return Err(SphericalError {
                segment: n.saturating_sub(1),
                error: SegmentError::EvenCount { count },
            });
        }
        let known: Vec<Known> = (0..rotations.len())
            .map(|p| match Known::of(keys, p, p % 2 == 0) {
                Known::Estimated(_) if construction == Construction::MinimalEnergy => {
                    Known::Unknown
                }
                k => k,
            })
            .collect();
        // 1. the closed form where the velocities allow it
        let closed = map_pieces(n, |k| closed_form_segment(keys, &known, mode, k))?;
        // 2. the minimal-energy construction on the rest
        let segments = choose_the_rest(keys, spacing, &known, closed)?;
        // 3. the velocity each position ended with, and where it came from
        let (velocities, sources) = velocity_record(&segments, &known);
        Ok(Self {
            segments,
            rotations: rotations.to_vec(),
            velocities,
            sources,
        })
    }

    /// The segments, in order.
    pub fn segments(&self) -> &[SphericalSegment] {
        &self.segments
    }

    /// The number of segments N; the parameter range is $\[0, N\]$.
    pub fn segment_count(&self) -> usize {
        self.segments.len()
    }

    /// The rotations it interpolates (unit, sign aligned), one per position.
    pub fn rotations(&self) -> &[Quaternion<f64>] {
        &self.rotations
    }

    /// The velocity quaternion at each position: given, estimated (and used by the closed
    /// form), or chosen (zero at a rest); see [`SphericalSpline::sources`].
    pub fn velocities(&self) -> &[Quaternion<f64>] {
        &self.velocities
    }

    /// Where each position's velocity comes from.
    pub fn sources(&self) -> &[VelocitySource] {
        &self.sources
    }

    /// Whether every segment is admissible ((6) for the closed form; the minimal-energy
    /// segments always are).
    pub fn is_admissible(&self) -> bool {
        self.segments.iter().all(SphericalSegment::is_admissible)
    }

    /// The segments that violate (6) (only possible in [`Mode::Lenient`], for closed-form
    /// segments whose velocities are all given).
    pub fn inadmissible_segments(&self) -> impl Iterator<Item = usize> + '_ {
        self.segments
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.is_admissible())
            .map(|(k, _)| k)
    }

    /// The segment and local parameter of a global parameter $u \in \[0, N\]$
    /// ([`rational_motion_poly::locate`]).
    ///
    /// # Errors
    /// [`OutOfRange`] for $u \notin \[0, N\]$ or NaN.
    pub fn locate(&self, u: f64) -> Result<(usize, f64), OutOfRange> {
        locate_checked(u, self.segments.len())
    }

    /// $q_S(u)$, $q_S'(u)$ (one-sided from the left at interior knots, as
    /// [`Self::locate`] picks).
    fn eval(&self, u: f64) -> Result<[Quaternion<f64>; 3], OutOfRange> {
        let (k, t) = self.locate(u)?;
        Ok(self.segments[k].q().eval_with_derivatives(t))
    }

    /// $q_S(u)$ (not unit).
    ///
    /// # Errors
    /// [`OutOfRange`].
    pub fn q(&self, u: f64) -> Result<Quaternion<f64>, OutOfRange> {
        let (k, t) = self.locate(u)?;
        Ok(self.segments[k].q().eval(t))
    }

    /// $q_S'(u)$ (one-sided from the left at interior knots, as [`Self::locate`] picks).
    ///
    /// # Errors
    /// [`OutOfRange`].
    pub fn q_derivative(&self, u: f64) -> Result<Quaternion<f64>, OutOfRange> {
        Ok(self.eval(u)?[1])
    }

    /// The unit quaternion $q_S(u)/|q_S(u)|$.
    ///
    /// # Errors
    /// [`OutOfRange`].
    pub fn rotation(&self, u: f64) -> Result<UnitQuaternion<f64>, OutOfRange> {
        Ok(UnitQuaternion::new_normalize(self.q(u)?))
    }

    /// The rotation matrix $R(u) = \chi(q_S(u))$.
    ///
    /// # Errors
    /// [`OutOfRange`].
    pub fn rotation_matrix(&self, u: f64) -> Result<Matrix3<f64>, OutOfRange> {
        Ok(chi(&self.q(u)?))
    }

    /// The angular velocity with respect to $u$ in the fixed frame,
    /// $\omega = 2\operatorname{vec}(q'\bar q)/|q|^2$ ([maths §1](crate::maths#velocity)).
    ///
    /// # Errors
    /// [`OutOfRange`].
    pub fn angular_velocity_fixed(&self, u: f64) -> Result<Vector3<f64>, OutOfRange> {
        let [q, dq, _] = self.eval(u)?;
        Ok(angular_velocity_fixed(&q, &dq))
    }

    /// The angular velocity with respect to $u$ in the body frame,
    /// $\omega = 2\operatorname{vec}(\bar q q')/|q|^2$.
    ///
    /// # Errors
    /// [`OutOfRange`].
    pub fn angular_velocity_body(&self, u: f64) -> Result<Vector3<f64>, OutOfRange> {
        let [q, dq, _] = self.eval(u)?;
        Ok(angular_velocity_body(&q, &dq))
    }
}

/// A minimal-energy segment whose speed factor at a direction it shares with a
/// closed-form neighbour differs from its natural one (its size) by more than this factor
/// takes that neighbour in: the estimated direction suits the closed form but not the
/// run (measured: ×1250 where the run balloons, |q|² up to 10⁵; within ×3 on smooth data).
const SPEED_MISMATCH: f64 = 10.0;

/// A given direction's speed factor is at least this fraction of its natural value,
/// $|\varphi U| = L/2$ (the speed of a turn by about the segment's size $L$): where the
/// energy would go slower, or turn back along a direction that does not point against the
/// turn the rotations make, the factor is held there ([maths §4b](crate::maths#speed-floor)).
/// The same tenth as [`SPEED_MISMATCH`]: within it on smooth data, and below it the body
/// nearly stops at the position and swings round.
const SPEED_FLOOR: f64 = 0.1;

/// With key times, a given velocity's speed factor is at least the one at which the time
/// map's slope at its position is this many times the adjacent interval's secant
/// ([maths §4b](crate::maths#speed-floor)): the map needs its slopes within
/// [`MONOTONE_LIMIT`] (2.9) of the secants to increase, and 2 leaves room for the junction's
/// speed ratio on the other side.
const TIMED_SLOPE: f64 = 2.0;

/// Where the scale $\lambda_2$ of the middle rotation is an unknown (a given middle velocity,
/// or a rest that needs it), it is at least this ([maths §4b](crate::maths#speed-floor)): $r =
/// |q|^2$ at the middle then keeps a quarter of its value at the ends. Lower, the energy is
/// shrinking the cubic towards the origin of ℍ (its energy scales with $\lambda_2^2$), not
/// fitting the data; at zero or below the cubic would reach $-Q_2$.
const LAMBDA_FLOOR: f64 = 0.5;

/// Step 1 of [`SphericalSpline::fit_with_construction`]: segment `k` by the closed form,
/// where the velocities at its three positions allow it and the result is trustworthy
/// (given velocities, or estimates whose determinant, shape and speed floors pass);
/// `None` where the minimal-energy construction is to choose.
fn closed_form_segment(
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

/// Step 2 of [`SphericalSpline::fit_with_construction`]: the minimal-energy construction on
/// the segments the closed form left, in runs of consecutive segments; a run that cannot
/// follow a direction it shares with a closed-form neighbour takes that neighbour in, and
/// only the runs that changed are solved again. The segments in order.
fn choose_the_rest(
    keys: &RotationKeys,
    spacing: &Spacing,
    known: &[Known],
    mut closed: Vec<Option<SphericalSegment>>,
) -> Result<Vec<SphericalSegment>, SphericalError> {
    let n = closed.len();
    let mut chosen: Vec<Option<SphericalSegment>> = vec![None; n];
    loop {
        let mut demoted = Vec::new();
        let mut k = 0;
        while k < n {
            if closed[k].is_some() || chosen[k].is_some() {
                k += 1;
                continue;
            }
            // a run ends at a knot whose direction is not chosen (given, or a rest): the
            // segments on its two sides share no unknown there and are solved apart
            let first = k;
            while k < n && closed[k].is_none() {
                k += 1;
                if matches!(known[2 * k], Known::Given(_) | Known::Rest) {
                    break;
                }
            }
            let last = k - 1;
            match solve_run(keys, spacing, known, &closed, first, last) {
                Ok(segments) => {
                    for (s, seg) in segments.into_iter().enumerate() {
                        chosen[first + s] = Some(seg);
                    }
                }
                Err(RunError::Demote(neighbours)) => demoted.extend(neighbours),
                Err(RunError::Fail(e)) => return Err(e),
            }
        }
        if demoted.is_empty() {
            break;
        }
        for &j in &demoted {
            closed[j] = None;
        }
        // the runs next to a demoted segment are solved again
        for &j in &demoted {
            let mut lo = j;
            while lo > 0 && closed[lo - 1].is_none() {
                lo -= 1;
            }
            let mut hi = j;
            while hi + 1 < n && closed[hi + 1].is_none() {
                hi += 1;
            }
            for c in &mut chosen[lo..=hi] {
                *c = None;
            }
        }
    }
    Ok(closed
        .into_iter()
        .zip(chosen)
        .filter_map(|(a, b)| a.or(b))
        .collect())
}

/// Step 3 of [`SphericalSpline::fit_with_construction`]: the velocity each position ended
/// with and where it came from; a knot shared by a closed-form and a chosen segment keeps
/// the estimate.
fn velocity_record(
    segments: &[SphericalSegment],
    known: &[Known],
) -> (Vec<Quaternion<f64>>, Vec<VelocitySource>) {
    let count = known.len();
    let mut velocities = vec![Quaternion::new(0.0, 0.0, 0.0, 0.0); count];
    let mut sources = vec![VelocitySource::Chosen; count];
    for (k, seg) in segments.iter().enumerate() {
        for (i, u) in seg.velocities().into_iter().enumerate() {
            let p = 2 * k + i;
            velocities[p] = u;
            sources[p] = match known[p] {
                Known::Given(_) => VelocitySource::Given,
                Known::Rest => VelocitySource::Rest,
                Known::Estimated(_) if seg.is_closed_form() => VelocitySource::Estimated,
                _ if u.norm_squared() == 0.0 => VelocitySource::Rest,
                _ => VelocitySource::Chosen,
            };
        }
    }
    // a knot shared by a closed-form and a chosen segment keeps the estimate
    for k in 1..segments.len() {
        let p = 2 * k;
        if (segments[k - 1].is_closed_form() || segments[k].is_closed_form())
            && let Known::Estimated(u) = known[p]
        {
            velocities[p] = u;
            sources[p] = VelocitySource::Estimated;
        }
    }
    (velocities, sources)
}

/// Why a run was not built.
enum RunError {
    /// These closed-form segments share estimated directions the run cannot follow: they
    /// join the run.
    Demote(Vec<usize>),
    /// The run cannot be built at all.
    Fail(SphericalError),
}
/// Solves segments `first..=last` by the minimal-energy construction. Knot directions are
/// fixed where given or shared with a closed-form neighbour (which uses the estimate there)
/// and chosen elsewhere; a shared estimate the run cannot follow forward at a sensible
/// speed sends its neighbour into the run ([maths §4b](crate::maths#spherical-energy)).
fn solve_run(
    keys: &RotationKeys,
    spacing: &Spacing,
    known: &[Known],
    closed: &[Option<SphericalSegment>],
    first: usize,
    last: usize,
) -> Result<Vec<SphericalSegment>, RunError> {
    let count = last + 1 - first;
    let closed_at = |k: usize| closed.get(k).is_some_and(Option::is_some);
    // the closed-form neighbour sharing the run's knot `knot`, if any
    let neighbour = |knot: usize| {
        let j = first + knot;
        match knot {
            0 => j.checked_sub(1).filter(|&k| closed_at(k)),
            k if k == count => Some(j).filter(|&k| closed_at(k)),
            _ => None,
        }
    };
    let (knots, middles) = run_kinds(known, first, last, &neighbour);
    let shared = |knot: usize| matches!(known[2 * (first + knot)], Known::Estimated(_));
    let (t2, sizes): (Vec<f64>, Vec<f64>) = (first..=last).map(|k| spacing.segment(k)).unzip();
    let fail = |segment: usize, error| RunError::Fail(SphericalError { segment, error });
    let rotations = keys.rotations();
    // the floor and the turn at `node` of the run's segment `s`
    let floor = |u: Quaternion<f64>, s: usize, node: usize| {
        speed_floor(
            keys,
            u,
            sizes[s],
            (2 * (first + s), node, t2[s]),
            TIMED_SLOPE,
        )
    };
    let against = |u: Quaternion<f64>, s: usize, node: usize| {
        u.dot(&node_turn(rotations, 2 * (first + s), node)) < 0.0
    };
    let given_at = |p: usize| match known[p] {
        Known::Given(u) => Some(u),
        _ => None,
    };
    let mut run = Run {
        rotations,
        first,
        knots: knots.clone(),
        middles,
        t2: t2.clone(),
        sizes: sizes.clone(),
        pins: vec![[None; 2]; count + 1],
        middle_pins: vec![None; count],
        lambda_pins: vec![None; count],
    };
    // an admissible solution from before the latest pins, and the error the pins were meant
    // to avoid: the fallbacks when the pinned system has no solution
    let mut unpinned: Option<Vec<energy::Solved>> = None;
    let mut first_error: Option<RunError> = None;
    // where the pins would send a closed-form neighbour into the run, the solution from
    // before them stands if it can: without times always (its factors are positive; the
    // floors shape the fit), with times where the time map can follow its given factors
    // (slopes within MONOTONE_LIMIT of the secants); otherwise the neighbour joins
    let followed = |solved: &[energy::Solved]| {
        keys.durations().is_none()
            || solved.iter().enumerate().all(|(s, seg)| {
                let start = 2 * (first + s);
                (0..3).all(|node| {
                    given_at(start + node).is_none_or(|u| {
                        let at = (start, node, t2[s]);
                        seg.phi[node] >= speed_floor(keys, u, sizes[s], at, MONOTONE_LIMIT)
                    })
                })
            })
    };
    let unpinned_usable = |unpinned: &mut Option<Vec<energy::Solved>>| {
        unpinned.take().filter(|solved| followed(solved))
    };
    let solved = 'solve: loop {
        let outcome = energy::solve(&run);
        if let Ok(solved) = &outcome
            && hold_at_floors(&mut run, solved, &given_at, &floor)
        {
            unpinned = Some(solved.clone());
            continue;
        }
        let pinned = unpinned.is_some() || first_error.is_some();
        match outcome {
            Ok(solved) => break solved,
            Err(Infeasible::Backwards(list)) => {
                let mut held = false;
                for b in list.iter().filter(|b| !shared(b.knot)) {
                    // a given direction the body would turn back on
                    let j = first + b.knot;
                    let (segment, node) = if b.side == 0 { (j - 1, 2) } else { (j, 0) };
                    let p = 2 * j;
                    let error = || {
                        fail(
                            segment,
                            SegmentError::GivenVelocityBackwards { node, phi: b.phi },
                        )
                    };
                    let Some(u) = given_at(p) else {
                        return Err(error());
                    };
                    // pointing against the turn the data make: refused; otherwise held at
                    // its floor
                    let s = segment - first;
                    if against(u, s, node) || run.pins[b.knot][b.side].is_some() {
                        // (the solution before the pins, where there was one)
                        if let Some(solved) = unpinned.take() {
                            break 'solve solved;
                        }
                        return Err(first_error.unwrap_or_else(error));
                    }
                    run.pins[b.knot][b.side] = Some(floor(u, s, node));
                    first_error.get_or_insert_with(error);
                    held = true;
                }
                if held {
                    continue;
                }
                // shared estimates the run cannot follow (with or without pins): their
                // neighbours join the run
                if let Some(solved) = unpinned_usable(&mut unpinned) {
                    break 'solve solved;
                }
                return Err(demote(list.iter().map(|b| b.knot).collect(), &neighbour));
            }
            Err(Infeasible::BackwardsMiddle { segment, phi }) => {
                let k = first + segment;
                let error = || fail(k, SegmentError::GivenVelocityBackwards { node: 1, phi });
                match given_at(2 * k + 1) {
                    Some(u) if run.middle_pins[segment].is_none() && !against(u, segment, 1) => {
                        run.middle_pins[segment] = Some(floor(u, segment, 1));
                        first_error.get_or_insert_with(error);
                    }
                    _ => {
                        if let Some(solved) = unpinned.take() {
                            break 'solve solved;
                        }
                        return Err(first_error.unwrap_or_else(error));
                    }
                }
            }
            // a segment held by a shared estimate may have too few unknowns for its conditions
            // (or for a pin as well): the estimate's neighbour joins the run, and the direction
            // becomes the run's
            Err(
                Infeasible::Inconsistent { segment, .. }
                | Infeasible::NegativeLambda { segment, .. },
            ) if [segment, segment + 1]
                .into_iter()
                .any(|knot| shared(knot) && neighbour(knot).is_some()) =>
            {
                if let Some(solved) = unpinned_usable(&mut unpinned) {
                    break 'solve solved;
                }
                return Err(demote(vec![segment, segment + 1], &neighbour));
            }
            // the scale, where it is an unknown, held at its floor
            Err(Infeasible::NegativeLambda { segment, lambda2 })
                if run.lambda_pins[segment].is_none() =>
            {
                run.lambda_pins[segment] = Some(LAMBDA_FLOOR);
                first_error.get_or_insert_with(|| {
                    fail(
                        first + segment,
                        SegmentError::NonPositiveLambda2 { lambda2 },
                    )
                });
            }
            // the pins leave the system no solution: the solution before them, or the error
            // they were meant to avoid
            Err(_) if pinned => match unpinned.take() {
                Some(solved) => break solved,
                None => {
                    return Err(
                        first_error.unwrap_or_else(|| fail(first, SegmentError::Unsolvable))
                    );
                }
            },
            Err(Infeasible::Inconsistent { segment, residual }) => {
                return Err(fail(
                    first + segment,
                    SegmentError::Contradictory { residual },
                ));
            }
            Err(Infeasible::NegativeLambda { segment, lambda2 }) => {
                return Err(first_error.unwrap_or_else(|| {
                    fail(
                        first + segment,
                        SegmentError::NonPositiveLambda2 { lambda2 },
                    )
                }));
            }
            Err(Infeasible::Singular) => return Err(fail(first, SegmentError::Unsolvable)),
        }
    };
    let rejected = speed_mismatches(&solved, &knots, &sizes, &shared);
    if rejected.is_empty() {
        build_chosen(&solved, &t2, first, &fail)
    } else {
        Err(demote(rejected, &neighbour))
    }
}

/// The kinds of a run's knots (a given direction or a closed-form neighbour's estimate is
/// fixed, a rest is a rest, the rest free) and of its middles, for segments `first..=last`;
/// `neighbour(knot)` is the closed-form segment sharing the run's knot, if any.
fn run_kinds(
    known: &[Known],
    first: usize,
    last: usize,
    neighbour: &impl Fn(usize) -> Option<usize>,
) -> (Vec<Knot>, Vec<Middle>) {
    let knots: Vec<Knot> = (first..=last + 1)
        .enumerate()
        .map(|(knot, j)| match known[2 * j] {
            Known::Given(u) => Knot::Fixed(u),
            Known::Rest => Knot::Rest,
            Known::Estimated(u) if neighbour(knot).is_some() => Knot::Fixed(u),
            Known::Estimated(_) | Known::Unknown => Knot::Free,
        })
        .collect();
    let middles: Vec<Middle> = (first..=last)
        .map(|k| match known[2 * k + 1] {
            Known::Given(u) => Middle::Fixed(u),
            Known::Rest => Middle::Rest,
            _ => Middle::Free,
        })
        .collect();
    (knots, middles)
}

/// Given directions a solution follows below their floors, and scales below
/// [`LAMBDA_FLOOR`]: held there (pinned) for the next solve. Whether any was held.
fn hold_at_floors(
    run: &mut Run,
    solved: &[energy::Solved],
    given_at: &impl Fn(usize) -> Option<Quaternion<f64>>,
    floor: &impl Fn(Quaternion<f64>, usize, usize) -> f64,
) -> bool {
    let first = run.first;
    let mut held = false;
    for (s, seg) in solved.iter().enumerate() {
        for node in 0..3 {
            let pin = pin_of(run, s, node);
            if let (Some(u), None) = (given_at(2 * (first + s) + node), *pin) {
                let f = floor(u, s, node);
                if seg.phi[node] < f {
                    *pin = Some(f);
                    held = true;
                }
            }
        }
        if seg.lambda2 < LAMBDA_FLOOR && run.lambda_pins[s].is_none() {
            run.lambda_pins[s] = Some(LAMBDA_FLOOR);
            held = true;
        }
    }
    held
}

/// The run's knots whose shared estimate a solution follows only at a speed factor far
/// from the natural one, the segment's size (beyond [`SPEED_MISMATCH`] either way).
fn speed_mismatches(
    solved: &[energy::Solved],
    knots: &[Knot],
    sizes: &[f64],
    shared: &impl Fn(usize) -> bool,
) -> Vec<usize> {
    let mut rejected = Vec::new();
    for (s, seg) in solved.iter().enumerate() {
        for (node, knot) in [(0, s), (2, s + 1)] {
            let ratio = seg.phi[node] / sizes[s];
            let fixed = matches!(knots[knot], Knot::Fixed(_)) && shared(knot);
            if fixed && !(1.0 / SPEED_MISMATCH..=SPEED_MISMATCH).contains(&ratio) {
                rejected.push(knot);
            }
        }
    }
    rejected
}

/// The floor of a given velocity's speed factor ([maths §4b](crate::maths#speed-floor)):
/// for the velocity quaternion `u` at `node` (0 first, 1 middle, 2 last) of the segment
/// starting at position `p`, with size `size` and middle parameter `t2` (`at` = (p, node,
/// t2); the intervals next to the node are its [`node_intervals`]). Without times, a tenth of the
/// natural speed $|\varphi U| = L/2$ (a turn of about $L$ over the segment); with times, the
/// factor at which the time map's slope there is `slope` times the interval's secant
/// ([`TIMED_SLOPE`] for the floor itself). Zero where that is not finite (a velocity too
/// small to scale).
fn speed_floor(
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
fn pin_of<'r>(run: &'r mut Run, s: usize, node: usize) -> &'r mut Option<f64> {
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
fn node_turn(rotations: &[Quaternion<f64>], p: usize, node: usize) -> Quaternion<f64> {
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
fn node_intervals(p: usize, node: usize, t2: f64) -> [(usize, f64); 2] {
    let (first, second) = ((p, t2), (p + 1, 1.0 - t2));
    match node {
        0 => [first, first],
        1 => [first, second],
        _ => [second, second],
    }
}

/// The closed-form neighbours of the run's knots `rejected` (estimates are fixed only where
/// shared with one), which join the run.
fn demote(rejected: Vec<usize>, neighbour: &impl Fn(usize) -> Option<usize>) -> RunError {
    let mut demote: Vec<usize> = rejected.into_iter().filter_map(neighbour).collect();
    demote.sort_unstable();
    demote.dedup();
    RunError::Demote(demote)
}

/// The segments of a solved run.
fn build_chosen(
    solved: &[energy::Solved],
    t2: &[f64],
    first: usize,
    fail: &impl Fn(usize, SegmentError) -> RunError,
) -> Result<Vec<SphericalSegment>, RunError> {
    solved
        .iter()
        .enumerate()
        .map(|(s, seg)| {
            let node = InteriorNode::new(t2[s]).map_err(|_| {
                fail(
                    first + s,
                    SegmentError::T2OutOfRange {
                        cube_root_argument: 0.0,
                        t2: t2[s],
                    },
                )
            })?;
            SphericalSegment::chosen(node, seg).map_err(|e| fail(first + s, e))
        })
        .collect()
}

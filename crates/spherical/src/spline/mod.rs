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

mod closed;
mod floors;
mod run;

use closed::closed_form_segment;
use floors::*;
use run::*;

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
/// ([`SegmentError`]) with the segment it belongs to. The message names the segment and its
/// positions, except for [`SegmentError::EvenCount`], which is about the whole input (its
/// last segment would need a position past the end).
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub struct SphericalError {
    /// The segment (0-based; it interpolates positions `2k`, `2k + 1`, `2k + 2`); for
    /// [`SegmentError::EvenCount`] the last segment the positions begin.
    pub segment: usize,
    /// Why.
    pub error: SegmentError,
}

impl core::fmt::Display for SphericalError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self.error {
            SegmentError::EvenCount { .. } => write!(f, "{}", self.error),
            _ => write!(
                f,
                "segment {} (positions {}–{}): {}",
                self.segment,
                2 * self.segment,
                2 * self.segment + 2,
                self.error
            ),
        }
    }
}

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

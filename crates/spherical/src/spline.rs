//! The cubic quaternion spline over all segments.

use crate::{RotationKeys, SegmentError, SphericalSegment};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use rational_motion_poly::{OutOfRange, locate_checked, map_pieces};
use rational_motion_quat::{angular_velocity_body, angular_velocity_fixed, chi};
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

/// The $G^1$ cubic quaternion spline $q_S : \[0, N\] \to \mathbb H$ with integer knots through
/// $2N + 1$ rotations ([maths §3–§4](crate::maths#problem)). Segment $k$ (0-based) lives on
/// $\[k, k+1\]$ with local parameter $t = u - k$ and interpolates positions $2k, 2k+1, 2k+2$
/// at $t = 0, t_2, 1$.
///
/// Rotational $G^1$ holds at every junction by construction: both sides have $q = Q$ and
/// $q' \in \mu Q + \varphi U$ with the same $U$, so $q'_- = aQ + b\,q'_+$ with
/// $b = \varphi_3^{(k)}/\varphi_1^{(k+1)}$.
#[derive(Debug, Clone, PartialEq)]
pub struct SphericalSpline {
    segments: Vec<SphericalSegment>,
    keys: RotationKeys,
}

impl SphericalSpline {
    /// Solves every segment of validated rotation keys, by the closed form.
    ///
    /// # Errors
    /// The first segment (lowest index) that fails, with its [`SegmentError`]
    /// ([`SphericalSegment::solve`]); in [`Mode::Strict`] also
    /// [`SegmentError::Inadmissible`] for the first violated condition of (6).
    pub fn fit(keys: &RotationKeys, mode: Mode) -> Result<Self, SphericalError> {
        let segments = map_pieces(keys.segment_count(), |k| {
            let (q, u) = keys.segment(k);
            solve_checked(&q, &u, mode).map_err(|error| SphericalError { segment: k, error })
        })?;
        Ok(Self {
            segments,
            keys: keys.clone(),
        })
    }

    /// The keys the spline interpolates: unit, sign-aligned rotations and the velocity
    /// quaternions used, one per position.
    pub fn keys(&self) -> &RotationKeys {
        &self.keys
    }

    /// The segments, in order.
    pub fn segments(&self) -> &[SphericalSegment] {
        &self.segments
    }

    /// The number of segments N; the parameter range is $\[0, N\]$.
    pub fn segment_count(&self) -> usize {
        self.segments.len()
    }

    /// Whether every segment satisfies (6).
    pub fn is_admissible(&self) -> bool {
        self.segments
            .iter()
            .all(|s| s.admissibility().is_admissible())
    }

    /// The segments that violate (6) (only possible in [`Mode::Lenient`]).
    pub fn inadmissible_segments(&self) -> impl Iterator<Item = usize> + '_ {
        self.segments
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.admissibility().is_admissible())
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

/// One segment by the closed form, refused in strict mode when (6) fails.
fn solve_checked(
    q: &[Quaternion<f64>; 3],
    u: &[Quaternion<f64>; 3],
    mode: Mode,
) -> Result<SphericalSegment, SegmentError> {
    let seg = SphericalSegment::solve(q, u)?;
    if mode == Mode::Strict {
        if let Some((condition, value)) = seg.admissibility().failures().next() {
            return Err(SegmentError::Inadmissible { condition, value });
        }
    }
    Ok(seg)
}

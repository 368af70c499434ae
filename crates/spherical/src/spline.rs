//! The cubic quaternion spline over all segments.

use crate::{Quantity, SphericalError, SphericalSegment};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use rational_motion_quat::{align_signs, angular_velocity_body, angular_velocity_fixed, chi};

/// How inadmissible data (SPEC (6) violated) are treated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Mode {
    /// Refuse inadmissible data with [`SphericalError::Inadmissible`].
    Strict,
    /// Build the spline whenever (1) has a solution with $0 < t_2 < 1$ and
    /// $\lambda_2 > 0$, and report the failed conditions of (6) per segment
    /// ([`SphericalSpline::inadmissible_segments`]): a $\varphi_i \le 0$ reverses the
    /// direction of motion at that position.
    #[default]
    Lenient,
}

/// The $G^1$ cubic quaternion spline $q_S : \[0, N\] \to \mathbb H$ with integer knots through
/// $2N + 1$ rotations (SPEC §3–§4). Segment $k$ (0-based) lives on $\[k, k+1\]$ with local
/// parameter $t = u - k$ and interpolates positions $2k, 2k+1, 2k+2$ at $t = 0, t_2, 1$.
///
/// Rotational $G^1$ holds at every junction by construction: both sides have $q = Q$ and
/// $q' \in \mu Q + \varphi U$ with the same $U$, so $q'_- = aQ + b\,q'_+$ with
/// $b = \varphi_3^{(k)}/\varphi_1^{(k+1)}$.
#[derive(Debug, Clone, PartialEq)]
pub struct SphericalSpline {
    segments: Vec<SphericalSegment>,
    rotations: Vec<Quaternion<f64>>,
    velocities: Vec<Quaternion<f64>>,
    flipped: Vec<usize>,
}

fn finite(q: &Quaternion<f64>) -> bool {
    q.coords.iter().all(|c| c.is_finite())
}

impl SphericalSpline {
    /// Solves every segment from rotations $Q_\ell$ and velocity quaternions $U_\ell$
    /// (derivatives of the unit quaternion curve with respect to the data's parameter).
    ///
    /// The inputs are prepared first: each $Q_\ell$ is normalised and its $U_\ell$ divided
    /// by the same $|Q_\ell|$ (any part of $U_\ell$ along $Q_\ell$ is absorbed by $\mu$, and
    /// its scale by $\varphi$), then signs are aligned so that $Q_\ell\cdot Q_{\ell+1} \ge 0$
    /// (flipping $U$ with $Q$; see [`SphericalSpline::flipped`]).
    ///
    /// # Errors
    /// Input errors ([`SphericalError::PositionCount`], [`SphericalError::LengthMismatch`],
    /// [`SphericalError::NonFinite`], [`SphericalError::ZeroQuaternion`]), the segment
    /// errors of [`SphericalSegment::solve`], and in [`Mode::Strict`]
    /// [`SphericalError::Inadmissible`] for the first violated condition of (6).
    pub fn fit(
        rotations: &[Quaternion<f64>],
        velocities: &[Quaternion<f64>],
        mode: Mode,
    ) -> Result<Self, SphericalError> {
        let count = rotations.len();
        if count < 3 || count % 2 == 0 {
            return Err(SphericalError::PositionCount { count });
        }
        if velocities.len() != count {
            return Err(SphericalError::LengthMismatch {
                rotations: count,
                velocities: velocities.len(),
            });
        }
        let mut q = Vec::with_capacity(count);
        let mut u = Vec::with_capacity(count);
        for (position, (qi, ui)) in rotations.iter().zip(velocities).enumerate() {
            if !finite(qi) {
                return Err(SphericalError::NonFinite {
                    position,
                    quantity: Quantity::Rotation,
                });
            }
            if !finite(ui) {
                return Err(SphericalError::NonFinite {
                    position,
                    quantity: Quantity::Velocity,
                });
            }
            let n = qi.norm();
            if !(n > 0.0 && n.is_finite()) {
                return Err(SphericalError::ZeroQuaternion { position });
            }
            q.push(qi / n);
            u.push(ui / n);
        }
        let flipped = align_signs(&mut q, &mut u).map_err(|_| SphericalError::LengthMismatch {
            rotations: count,
            velocities: velocities.len(),
        })?;
        let segments = crate::map_indices(count / 2, |k| {
            let p = 2 * k;
            let seg = SphericalSegment::solve(
                k,
                &[q[p], q[p + 1], q[p + 2]],
                &[u[p], u[p + 1], u[p + 2]],
            )?;
            if mode == Mode::Strict {
                if let Some((condition, value)) = seg.admissibility.failures().next() {
                    return Err(SphericalError::Inadmissible {
                        segment: k,
                        condition,
                        value,
                    });
                }
            }
            Ok(seg)
        })?;
        Ok(Self {
            segments,
            rotations: q,
            velocities: u,
            flipped,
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

    /// The prepared rotations (unit, sign aligned), one per position.
    pub fn rotations(&self) -> &[Quaternion<f64>] {
        &self.rotations
    }

    /// The prepared velocity quaternions (scaled and flipped with their rotations).
    pub fn velocities(&self) -> &[Quaternion<f64>] {
        &self.velocities
    }

    /// The positions (0-based) whose quaternion was negated by sign alignment.
    pub fn flipped(&self) -> &[usize] {
        &self.flipped
    }

    /// Whether every segment satisfies (6).
    pub fn is_admissible(&self) -> bool {
        self.segments
            .iter()
            .all(|s| s.admissibility.is_admissible())
    }

    /// The segments that violate (6) (only possible in [`Mode::Lenient`]).
    pub fn inadmissible_segments(&self) -> impl Iterator<Item = usize> + '_ {
        self.segments
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.admissibility.is_admissible())
            .map(|(k, _)| k)
    }

    /// The segment and local parameter of a global parameter $u \in \[0, N\]$:
    /// $k = \lceil u \rceil - 1$ clamped to $\[0, N-1\]$, $t = u - k$. An integer $u = k$
    /// is the end ($t = 1$) of segment $k - 1$; $u = 0$ is the start of segment 0.
    ///
    /// # Errors
    /// [`SphericalError::ParameterOutOfRange`] for $u \notin \[0, N\]$ or NaN.
    pub fn locate(&self, u: f64) -> Result<(usize, f64), SphericalError> {
        let n = self.segments.len();
        segment_of(u, n).ok_or(SphericalError::ParameterOutOfRange { u, segments: n })
    }

    /// $q_S(u)$ (not unit).
    ///
    /// # Errors
    /// [`SphericalError::ParameterOutOfRange`].
    pub fn q(&self, u: f64) -> Result<Quaternion<f64>, SphericalError> {
        let (k, t) = self.locate(u)?;
        Ok(self.segments[k].q.eval(t))
    }

    /// $q_S'(u)$ (one-sided from the left at interior knots, as [`Self::locate`] picks).
    ///
    /// # Errors
    /// [`SphericalError::ParameterOutOfRange`].
    pub fn q_derivative(&self, u: f64) -> Result<Quaternion<f64>, SphericalError> {
        let (k, t) = self.locate(u)?;
        Ok(self.segments[k].q.eval_with_derivatives(t)[1])
    }

    /// The unit quaternion $q_S(u)/|q_S(u)|$.
    ///
    /// # Errors
    /// [`SphericalError::ParameterOutOfRange`].
    pub fn rotation(&self, u: f64) -> Result<UnitQuaternion<f64>, SphericalError> {
        Ok(UnitQuaternion::new_normalize(self.q(u)?))
    }

    /// The rotation matrix $R(u) = \chi(q_S(u))$.
    ///
    /// # Errors
    /// [`SphericalError::ParameterOutOfRange`].
    pub fn rotation_matrix(&self, u: f64) -> Result<Matrix3<f64>, SphericalError> {
        Ok(chi(&self.q(u)?))
    }

    /// The angular velocity with respect to $u$ in the fixed frame,
    /// $\omega = 2\operatorname{vec}(q'\bar q)/|q|^2$.
    ///
    /// # Errors
    /// [`SphericalError::ParameterOutOfRange`].
    pub fn angular_velocity_fixed(&self, u: f64) -> Result<Vector3<f64>, SphericalError> {
        let (k, t) = self.locate(u)?;
        let [q, dq, _] = self.segments[k].q.eval_with_derivatives(t);
        Ok(angular_velocity_fixed(&q, &dq))
    }

    /// The angular velocity with respect to $u$ in the body frame,
    /// $\omega = 2\operatorname{vec}(\bar q q')/|q|^2$.
    ///
    /// # Errors
    /// [`SphericalError::ParameterOutOfRange`].
    pub fn angular_velocity_body(&self, u: f64) -> Result<Vector3<f64>, SphericalError> {
        let (k, t) = self.locate(u)?;
        let [q, dq, _] = self.segments[k].q.eval_with_derivatives(t);
        Ok(angular_velocity_body(&q, &dq))
    }
}

/// The segment and local parameter of a global parameter $u \in \[0, N\]$ on `segments`
/// = N unit segments with integer knots: $k = \lceil u \rceil - 1$ clamped to
/// $\[0, N-1\]$, $t = u - k$, so an integer $u = k \ge 1$ is the end ($t = 1$) of segment
/// $k - 1$ and $u = 0$ the start of segment 0. `None` for $u \notin \[0, N\]$ or NaN.
///
/// Shared by [`SphericalSpline::locate`] and the facade's motion, which have the same knots.
#[inline]
pub fn segment_of(u: f64, segments: usize) -> Option<(usize, f64)> {
    if !(u >= 0.0 && u <= segments as f64) {
        return None;
    }
    // ⌈u⌉ − 1 without libm's ceil (a call on baseline x86-64): truncate, and step back
    // when u is an integer ≥ 1. With u ∈ [0, N] the conversions are exact; they go through
    // i64 because f64 ↔ i64 is one instruction each way and f64 ↔ usize a dozen.
    let i = u as i64;
    let at_knot = i as f64 == u && i > 0;
    let k = ((i - i64::from(at_knot)) as usize).min(segments.saturating_sub(1));
    Some((k, u - k as f64))
}

//! Centre keys: the translational part's validated input.

use crate::CentreKeyError;
use nalgebra::{Unit, Vector3};
use rational_motion_poly::{Coefficient, lagrange_slopes};

/// The points of a tangent estimate: five when there are five positions, else three
/// ([maths §7](crate::maths#pose-only)).
const TANGENT_STENCIL: usize = 5;

/// Validated centre data: one finite centre and one unit tangent per position (given, or
/// estimated from the centres when none is given).
///
/// Built only by [`CentreKeys::new`], so the fields are private.
#[derive(Debug, Clone, PartialEq)]
pub struct CentreKeys {
    centres: Vec<Vector3<f64>>,
    tangents: Vec<Unit<Vector3<f64>>>,
    estimated: bool,
}

impl CentreKeys {
    /// Validates centres $C_\ell$ and tangents $d_\ell$ (any positive length; they are
    /// normalised). The tangents are either given at every position or at none; then they
    /// are estimated from the centres by chord-length stencils
    /// ([maths §7](crate::maths#pose-only)).
    ///
    /// # Errors
    /// [`CentreKeyError`] naming the first position at fault.
    pub fn new(
        centres: &[Vector3<f64>],
        tangents: &[Option<Vector3<f64>>],
    ) -> Result<Self, CentreKeyError> {
        let given = tangents.iter().filter(|t| t.is_some()).count();
        if given != 0 && given != centres.len() {
            let position = (0..centres.len())
                .find(|&i| tangents.get(i).is_none_or(Option::is_none))
                .unwrap_or(0);
            let example = tangents.iter().position(Option::is_some).unwrap_or(0);
            return Err(CentreKeyError::PartialTangents { position, example });
        }
        let mut unit = Vec::with_capacity(given);
        for (position, c) in centres.iter().enumerate() {
            if !c.is_finite() {
                return Err(CentreKeyError::NonFiniteCentre { position });
            }
            if let Some(Some(d)) = tangents.get(position) {
                if !d.is_finite() {
                    return Err(CentreKeyError::NonFiniteTangent { position });
                }
                let len = d.norm();
                if !(len > 0.0 && len.is_finite()) {
                    return Err(CentreKeyError::ZeroTangent { position });
                }
                unit.push(Unit::new_unchecked(d / len));
            }
        }
        let estimated = given == 0;
        if estimated {
            unit = estimate_tangents(centres)?;
        }
        Ok(Self {
            centres: centres.to_vec(),
            tangents: unit,
            estimated,
        })
    }

    /// The number of positions.
    pub fn len(&self) -> usize {
        self.centres.len()
    }

    /// Whether there are no positions.
    pub fn is_empty(&self) -> bool {
        self.centres.is_empty()
    }

    /// The centres.
    pub fn centres(&self) -> &[Vector3<f64>] {
        &self.centres
    }

    /// The unit tangents (given or estimated).
    pub fn tangents(&self) -> &[Unit<Vector3<f64>>] {
        &self.tangents
    }

    /// Whether the tangents were estimated from the centres.
    pub fn estimated(&self) -> bool {
        self.estimated
    }
}

/// Unit tangents of the centre path: chord-length polynomial estimates (five points when
/// available).
fn estimate_tangents(centres: &[Vector3<f64>]) -> Result<Vec<Unit<Vector3<f64>>>, CentreKeyError> {
    let mut spacing = Vec::with_capacity(centres.len().saturating_sub(1));
    for (i, w) in centres.windows(2).enumerate() {
        let h = (w[1] - w[0]).norm();
        if !(h > 0.0 && h.is_finite()) {
            return Err(CentreKeyError::CannotEstimate {
                position: i,
                next: i + 1,
            });
        }
        spacing.push(h);
    }
    lagrange_slopes(centres, &spacing, TANGENT_STENCIL)
        .into_iter()
        .enumerate()
        .map(|(i, d)| {
            let n = d.norm();
            if n > 0.0 && n.is_finite() {
                Ok(Unit::new_unchecked(d / n))
            } else {
                Err(CentreKeyError::CannotEstimate {
                    position: i,
                    next: (i + 1).min(centres.len() - 1),
                })
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rational_motion_testkit::spec;

    /// Worst angle between estimated and true tangents at the parameters `s` of the worked
    /// example's centre.
    fn worst_error(s: &[f64]) -> f64 {
        let c: Vec<Vector3<f64>> = s.iter().map(|s| spec::center(*s).0).collect();
        let d = estimate_tangents(&c).unwrap();
        s.iter()
            .zip(d)
            .map(|(s, d)| d.angle(&spec::center(*s).1))
            .fold(0.0, f64::max)
    }

    #[test]
    fn tangent_estimates_converge_at_fourth_order() {
        let grid = |n: usize| -> Vec<f64> { (0..=n).map(|i| 2.0 * i as f64 / n as f64).collect() };
        let (coarse, fine, finer) = (
            worst_error(&grid(32)),
            worst_error(&grid(64)),
            worst_error(&grid(128)),
        );
        // five points: ≈ 256 over two halvings asymptotically; measured 137, still
        // approaching the asymptote at these spacings (second order would give 16)
        assert!(
            coarse > fine && fine > finer,
            "{coarse:e} {fine:e} {finer:e}"
        );
        assert!(coarse / finer > 100.0, "ratio {}", coarse / finer);
        assert!(finer < 1e-5);
    }

    #[test]
    fn three_centres_use_three_points_and_converge_at_second_order() {
        let err = |h: f64| worst_error(&[1.0 - h, 1.0, 1.0 + h]);
        let (a, b) = (err(0.2), err(0.1));
        assert!(a / b > 3.0, "{a:e} {b:e}");
    }
}

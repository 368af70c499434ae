//! The shape energy (8) of a segment's centre curve $c = w/r$.

use crate::TranslationError;
use crate::gram::accept;
use nalgebra::Vector3;
use rational_motion_poly::{Poly, Poly3, Powers, Tolerance, integrate_adaptive};

/// The energy (8) of one segment: $E_1 = \int_0^1 |c'|^2$, $E_2 = \int_0^1 |c''|^2$ and
/// $E = \delta E_1 + (1-\delta) E_2$.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Energy {
    /// The stretch energy $E_1$.
    pub e1: f64,
    /// The bend energy $E_2$.
    pub e2: f64,
    /// The weight δ.
    pub delta: f64,
    /// $E = \delta E_1 + (1-\delta)E_2$.
    pub total: f64,
    /// The quadrature's error estimate for $E_1$ and $E_2$ (the larger); $E$'s error is at
    /// most this.
    pub error: f64,
}

impl Energy {
    /// The energies of several segments added up (their errors too).
    pub fn sum<'a>(parts: impl IntoIterator<Item = &'a Energy>) -> Option<Energy> {
        let mut it = parts.into_iter();
        let first = *it.next()?;
        Some(it.fold(first, |acc, e| Energy {
            e1: acc.e1 + e.e1,
            e2: acc.e2 + e.e2,
            delta: acc.delta,
            total: acc.total + e.total,
            error: acc.error + e.error,
        }))
    }
}

/// Checks that δ lies in [0, 1].
pub(crate) fn check_delta(delta: f64) -> Result<(), TranslationError> {
    if (0.0..=1.0).contains(&delta) {
        Ok(())
    } else {
        Err(TranslationError::Delta { delta })
    }
}

/// $c'$ and $c''$ of $c = w/r$ at `t`:
/// $c' = (w'r - wr')/r^2$, $c'' = (w''r^2 - 2w'r'r - wr''r + 2wr'^2)/r^3$.
#[inline]
pub(crate) fn centre_derivatives(w: &Poly3<7>, r: &Poly<7>, t: f64) -> [Vector3<f64>; 3] {
    let powers = Powers::<7>::new(t);
    let [w0, w1, w2] = w.eval_with_powers(&powers);
    let [r0, r1, r2] = r.eval_with_powers(&powers);
    let inv = 1.0 / r0;
    let c = w0 * inv;
    let c1 = (w1 - c * r1) * inv;
    let c2 = (w2 - c1 * (2.0 * r1) - c * r2) * inv;
    [c, c1, c2]
}

/// The energy (8) of the centre curve $c = w/r$ on $\[0, 1\]$ for the weight `delta`, by
/// adaptive Gauss–Kronrod quadrature to relative tolerance `tolerance` (relative to the
/// larger of $E_1$, $E_2$).
///
/// # Errors
/// [`TranslationError::Delta`] for δ outside [0, 1], [`TranslationError::Tolerance`] for a
/// tolerance that is not a positive number, [`TranslationError::NonFiniteIntegrand`] where
/// $r$ vanishes, [`TranslationError::Quadrature`] if the tolerance cannot be met.
pub fn energy(
    w: &Poly3<7>,
    r: &Poly<7>,
    delta: f64,
    tolerance: f64,
) -> Result<Energy, TranslationError> {
    energy_of(w, r, delta, tolerance, None)
}

pub(crate) fn energy_of(
    w: &Poly3<7>,
    r: &Poly<7>,
    delta: f64,
    tolerance: f64,
    segment: Option<usize>,
) -> Result<Energy, TranslationError> {
    check_delta(delta)?;
    if !(tolerance > 0.0 && tolerance.is_finite()) {
        return Err(TranslationError::Tolerance { tolerance });
    }
    let q = integrate_adaptive(
        0.0,
        1.0,
        &Tolerance::relative(tolerance),
        |t, out: &mut [f64; 2]| {
            let [_, c1, c2] = centre_derivatives(w, r, t);
            out[0] = c1.norm_squared();
            out[1] = c2.norm_squared();
        },
    );
    let q = accept(q, segment)?;
    let [e1, e2] = q.value;
    Ok(Energy {
        e1,
        e2,
        delta,
        total: delta * e1 + (1.0 - delta) * e2,
        error: q.error,
    })
}

//! The shape energy [(8)](crate::maths#eq-8) of a segment's centre curve $c = w/r$.

use crate::gram::integrate_robust;
use crate::{IntegralError, Settings};
use rational_motion_poly::{Poly, Poly3, RationalCurve, Tolerance};

/// The energy [(8)](crate::maths#eq-8) of one segment: $E_1 = \int_0^1 |c'|^2$,
/// $E_2 = \int_0^1 |c''|^2$ and $E = \delta E_1 + (1-\delta) E_2$.
#[derive(Debug, Clone, Copy, PartialEq)]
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
    /// The energy (8), $E = \delta E_1 + (1-\delta)E_2$, from its two parts and the weight
    /// ([maths (8)](crate::maths#eq-8)): the one place the weighting is written.
    #[must_use]
    pub fn weighted(delta: f64, e1: f64, e2: f64) -> f64 {
        delta * e1 + (1.0 - delta) * e2
    }

    /// The energies of several segments added up (their errors too); `None` for none.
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

/// The energy (8) of the centre curve $c = w/r$ on $\[0, 1\]$ at the settings' weight δ,
/// by adaptive Gauss–Kronrod quadrature to their relative tolerance (relative to the
/// larger of $E_1$, $E_2$; [maths §9](crate::maths#energy-integrals)).
///
/// # Errors
/// [`IntegralError::NonFinite`] where $r$ vanishes, [`IntegralError::NotConverged`] if the
/// tolerance cannot be met.
pub fn energy(w: &Poly3<7>, r: &Poly<7>, settings: &Settings) -> Result<Energy, IntegralError> {
    let curve = RationalCurve::new(*w, *r);
    let q = integrate_robust(
        &Tolerance::relative(settings.tolerance()),
        |t, out: &mut [f64; 2]| {
            let [_, c1, c2] = curve.eval_with_derivatives(t);
            out[0] = c1.norm_squared();
            out[1] = c2.norm_squared();
        },
    )?;
    let [e1, e2] = q.value;
    let delta = settings.delta();
    Ok(Energy {
        e1,
        e2,
        delta,
        total: Energy::weighted(delta, e1, e2),
        error: q.error,
    })
}

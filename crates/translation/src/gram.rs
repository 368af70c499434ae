//! The integrals $\int_0^1 F\,dt$ of [(10)](crate::maths#eq-10) and [(11)](crate::maths#eq-11),
//! by vector Gauss–Kronrod ([maths §9](crate::maths#energy-integrals)).

use crate::{IntegralError, Settings};
use rational_motion_poly::{
    Poly, Powers, Quadrature, QuadratureError, Quotient, Tolerance, integrate_adaptive,
};

/// The entries of $\int_0^1 F$ that the systems (10)/(11) use, as a symmetric $K\times K$
/// matrix: every $(a, b)$ with $\max(a, b) \ge 3$. The block of the centre functions
/// ($a, b < 3$) only enters the energy's constant and is not integrated (the energy is
/// evaluated from the curve itself, see [`energy`](crate::energy)).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Gram<const K: usize> {
    pub(crate) f: [[f64; K]; K],
    /// The quadrature's error estimate (∞-norm over the entries).
    pub(crate) error: f64,
}

/// $\int_0^1 F(v)\,dt$ with $F = \delta\, d_1 d_1^\top + (1-\delta)\, d_2 d_2^\top$,
/// $d_1 = (v/r)'$, $d_2 = (v/r)''$ ([quotient rule](crate::maths#quotient-rule), one
/// [`Quotient`] per node for all basis functions), for the entries with
/// $\max(a, b) \ge 3$. `M` must equal their number, $(K(K+1) - 12)/2$ (15 for $K = 6$,
/// 22 for $K = 7$), checked at compile time. All entries share the nodes of one adaptive
/// integration to the settings' relative tolerance (relative to the largest entry).
pub(crate) fn gram<const K: usize, const M: usize>(
    basis: &[Poly<7>; K],
    r: &Poly<7>,
    settings: &Settings,
) -> Result<Gram<K>, IntegralError> {
    const {
        assert!(
            K >= 4 && M == (K * (K + 1) - 12) / 2,
            "M must count the pairs with max index >= 3"
        );
    };
    let delta = settings.delta();
    let result = integrate_adaptive(
        0.0,
        1.0,
        &Tolerance::relative(settings.tolerance()),
        |t, out: &mut [f64; M]| {
            let powers = Powers::<7>::new(t);
            let quotient = Quotient::new(r.eval_with_powers(&powers));
            let mut d1 = [0.0; K];
            let mut d2 = [0.0; K];
            for k in 0..K {
                let [_, a, b] = quotient.apply(basis[k].eval_with_powers(&powers));
                d1[k] = a;
                d2[k] = b;
            }
            let mut n = 0;
            for b in 3..K {
                for a in 0..=b {
                    out[n] = delta * d1[a] * d1[b] + (1.0 - delta) * d2[a] * d2[b];
                    n += 1;
                }
            }
        },
    );
    let result = accept(result)?;
    let mut f = [[0.0; K]; K];
    let mut n = 0;
    for b in 3..K {
        for a in 0..=b {
            f[a][b] = result.value[n];
            f[b][a] = result.value[n];
            n += 1;
        }
    }
    Ok(Gram {
        f,
        error: result.error,
    })
}

/// Above this relative error an integral that did not reach its tolerance is refused
/// ([`IntegralError::NotConverged`]); below it the best estimate is used, and its error
/// estimate recorded in the result. On segments where $r = |q|^2$ varies by $10^5$ or
/// more the integrands are only evaluated to about $10^{-10}$ (cancellation in $c''$),
/// so a $10^{-12}$ request cannot be met there, while $10^{-8}$ still gives β and the
/// energy to far better than any use needs.
pub const ACCEPTABLE_RELATIVE_ERROR: f64 = 1e-8;

/// The quadrature's result, or — when the tolerance was not met but the estimate is
/// within [`ACCEPTABLE_RELATIVE_ERROR`] of the value — its best estimate.
pub(crate) fn accept<const M: usize>(
    result: Result<Quadrature<M>, QuadratureError<M>>,
) -> Result<Quadrature<M>, IntegralError> {
    match result {
        Ok(q) => Ok(q),
        Err(QuadratureError::NotConverged { best, requested }) => {
            let scale = best.value.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            if best.error <= ACCEPTABLE_RELATIVE_ERROR * scale {
                Ok(*best)
            } else {
                Err(IntegralError::NotConverged {
                    estimate: best.error,
                    requested,
                })
            }
        }
        Err(QuadratureError::NonFinite { t, .. }) => Err(IntegralError::NonFinite { t }),
        Err(QuadratureError::InvalidInput { reason }) => Err(IntegralError::Refused { reason }),
    }
}

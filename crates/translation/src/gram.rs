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
    let result = integrate_robust(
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
    )?;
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
pub(crate) const ACCEPTABLE_RELATIVE_ERROR: f64 = 1e-8;

/// Where the adaptive rule cannot reach `ACCEPTABLE_RELATIVE_ERROR` on $[0, 1]$ (a
/// segment whose $r = |q|^2$ dips so far that the integrand is a spike its 64 subintervals
/// cannot resolve), $[0, 1]$ is split into this many equal pieces, each integrated
/// adaptively, and then into this many again ([maths §9](crate::maths#energy-integrals)).
const SPLIT: usize = 16;

/// Where even the split integration leaves an error above `ACCEPTABLE_RELATIVE_ERROR`,
/// its result is still used up to this relative error, and its error estimate is recorded
/// in the segment's diagnostics: β and the energy then carry that many digits (a swinging
/// segment's energy is a measure of the swing, not a number anyone needs to 8 digits).
/// Beyond it the fit is refused, naming the segment.
pub const FALLBACK_RELATIVE_ERROR: f64 = 1e-4;

/// The integrals of `f` over $[0, 1]$ to `tol`: adaptive Gauss–Kronrod on the whole
/// interval; where that cannot reach `ACCEPTABLE_RELATIVE_ERROR`, on [`SPLIT`] and then
/// [`SPLIT`]² equal pieces (the values and error estimates summed), accepted up to
/// [`FALLBACK_RELATIVE_ERROR`]. Allocation free, like the rule itself.
pub(crate) fn integrate_robust<const M: usize, F: FnMut(f64, &mut [f64; M])>(
    tol: &Tolerance,
    mut f: F,
) -> Result<Quadrature<M>, IntegralError> {
    let whole = integrate_adaptive(0.0, 1.0, tol, &mut f);
    let first = match accept(whole) {
        Err(IntegralError::NotConverged {
            estimate,
            requested,
        }) => (estimate, requested),
        other => return other,
    };
    let mut last = first;
    for pieces in [SPLIT, SPLIT * SPLIT] {
        let mut total = Quadrature {
            value: [0.0; M],
            error: 0.0,
            subintervals: 0,
            evaluations: 0,
        };
        let h = 1.0 / pieces as f64;
        let mut converged = true;
        for j in 0..pieces {
            let (a, b) = (j as f64 * h, (j + 1) as f64 * h);
            let q = match integrate_adaptive(a, b, tol, &mut f) {
                Ok(q) => q,
                Err(QuadratureError::NotConverged { best, .. }) => {
                    converged = false;
                    *best
                }
                Err(QuadratureError::NonFinite { t, .. }) => {
                    return Err(IntegralError::NonFinite { t });
                }
                Err(QuadratureError::InvalidInput { reason }) => {
                    return Err(IntegralError::Refused { reason });
                }
            };
            for (v, x) in total.value.iter_mut().zip(q.value) {
                *v += x;
            }
            total.error += q.error;
            total.subintervals += q.subintervals;
            total.evaluations += q.evaluations;
        }
        let scale = total.value.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if converged || total.error <= ACCEPTABLE_RELATIVE_ERROR * scale {
            return Ok(total);
        }
        if pieces == SPLIT * SPLIT && total.error <= FALLBACK_RELATIVE_ERROR * scale {
            return Ok(total);
        }
        last = (total.error, first.1);
    }
    Err(IntegralError::NotConverged {
        estimate: last.0,
        requested: last.1,
    })
}

/// The quadrature's result, or — when the tolerance was not met but the estimate is
/// within `ACCEPTABLE_RELATIVE_ERROR` of the value — its best estimate.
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

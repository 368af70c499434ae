//! The integrals $\int_0^1 F(v)\,dt$ of SPEC (10) and (11), by vector Gauss–Kronrod.

use crate::TranslationError;
use rational_motion_poly::{
    Poly, Powers, Quadrature, QuadratureError, Tolerance, integrate_adaptive,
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

/// $d_1(v) = v'/r - r'v/r^2$ and $d_2(v) = v''/r - 2r'v'/r^2 + (2r'^2 - r''r)v/r^3$ of
/// every basis function at `t`: then $c' = A\,d_1(v)$ and $c'' = A\,d_2(v)$.
#[inline]
fn d1_d2<const K: usize>(basis: &[Poly<7>; K], r: &Poly<7>, t: f64) -> ([f64; K], [f64; K]) {
    let powers = Powers::<7>::new(t);
    let [r0, r1, r2] = r.eval_with_powers(&powers);
    let inv = 1.0 / r0;
    let a = r1 * inv;
    let b = (2.0 * r1 * a - r2) * inv;
    let mut d1 = [0.0; K];
    let mut d2 = [0.0; K];
    for k in 0..K {
        let [v, v1, v2] = basis[k].eval_with_powers(&powers);
        d1[k] = (v1 - a * v) * inv;
        d2[k] = (v2 - 2.0 * a * v1 + b * v) * inv;
    }
    (d1, d2)
}

/// $\int_0^1 F(v)\,dt$ with $F = \delta\, d_1 d_1^\top + (1-\delta)\, d_2 d_2^\top$, for the
/// entries with $\max(a, b) \ge 3$; `M` must equal their number (15 for $K = 6$, 22 for
/// $K = 7$), checked at compile time. All entries share the nodes of one adaptive
/// integration to relative tolerance `tol` (relative to the largest entry).
pub(crate) fn gram<const K: usize, const M: usize>(
    basis: &[Poly<7>; K],
    r: &Poly<7>,
    delta: f64,
    tol: f64,
    segment: usize,
) -> Result<Gram<K>, TranslationError> {
    const {
        assert!(
            K >= 4 && M == (K * (K + 1) - 12) / 2,
            "M must count the pairs with max index >= 3"
        );
    };
    let result = integrate_adaptive(
        0.0,
        1.0,
        &Tolerance::relative(tol),
        |t, out: &mut [f64; M]| {
            let (d1, d2) = d1_d2(basis, r, t);
            let mut n = 0;
            for b in 3..K {
                for a in 0..=b {
                    out[n] = delta * d1[a] * d1[b] + (1.0 - delta) * d2[a] * d2[b];
                    n += 1;
                }
            }
        },
    );
    let result = accept(result, Some(segment))?;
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
/// ([`TranslationError::Quadrature`]); below it the best estimate is used, and its error
/// estimate recorded in the result. On segments where $r = |q|^2$ varies by $10^5$ or
/// more the integrands are only evaluated to about $10^{-10}$ (cancellation in $c''$),
/// so a $10^{-12}$ request cannot be met there, while $10^{-8}$ still gives β and the
/// energy to far better than any use needs.
pub const ACCEPTABLE_RELATIVE_ERROR: f64 = 1e-8;

/// The quadrature's result, or — when the tolerance was not met but the estimate is
/// within [`ACCEPTABLE_RELATIVE_ERROR`] of the value — its best estimate; otherwise the
/// translational error.
pub(crate) fn accept<const M: usize>(
    result: Result<Quadrature<M>, QuadratureError<M>>,
    segment: Option<usize>,
) -> Result<Quadrature<M>, TranslationError> {
    match result {
        Ok(q) => Ok(q),
        Err(QuadratureError::NotConverged { best, requested }) => {
            let scale = best.value.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            if best.error <= ACCEPTABLE_RELATIVE_ERROR * scale {
                Ok(*best)
            } else {
                Err(TranslationError::Quadrature {
                    segment,
                    estimate: best.error,
                    requested,
                })
            }
        }
        Err(QuadratureError::NonFinite { t, .. }) => {
            Err(TranslationError::NonFiniteIntegrand { segment, t })
        }
        // the interval and tolerance are validated before any integration
        Err(_) => Err(TranslationError::Quadrature {
            segment,
            estimate: f64::NAN,
            requested: f64::NAN,
        }),
    }
}

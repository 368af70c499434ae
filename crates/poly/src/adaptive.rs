//! Globally adaptive Gauss–Kronrod quadrature for vector-valued integrands.
//!
//! The strategy is QUADPACK's QAG (Piessens, de Doncker-Kapenga, Überhuber, Kahaner,
//! *QUADPACK*, Springer 1983): apply a Gauss–Kronrod pair to the whole interval; while the
//! summed error estimate exceeds the tolerance, bisect the subinterval with the largest
//! estimate. Here the integrand is a vector of `M` entries evaluated at shared nodes (one
//! call per node), and a subinterval's error estimate is the largest over the entries of
//! QUADPACK's estimate for the Kronrod result,
//!
//! $$ \varepsilon_m = \rho_m \min\Big(1, \big(200\,|K_m - G_m| / \rho_m\big)^{3/2}\Big),
//!    \qquad \rho_m = \int |f_m - \bar f_m|, $$
//!
//! (QUADPACK's `resasc`), floored at $50\varepsilon\int|f_m|$. $|K - G|$ itself is the
//! error of the 10-point Gauss result; the Kronrod result is far more accurate for smooth
//! integrands and the $3/2$ power models that (the tests check the estimate bounds the true
//! error on rational integrands with sharp peaks). Everything lives on the stack: at
//! most [`MAX_SUBINTERVALS`] subintervals, no heap allocation, and a smooth integrand that
//! one application settles does not touch the subinterval store at all.

use crate::GaussKronrod;
use thiserror::Error;

/// Capacity of the subinterval store of [`integrate_adaptive`].
pub const MAX_SUBINTERVALS: usize = 64;

/// The smallest relative tolerance honoured, $100\,\varepsilon \approx 2.2\times10^{-14}$:
/// each subinterval's error estimate has a rounding floor of $50\varepsilon$ times its
/// result, so smaller relative requests are raised to this value (as QUADPACK does).
pub const MIN_RELATIVE_TOLERANCE: f64 = 100.0 * f64::EPSILON;

/// When the adaptive integration stops: the summed error estimate is at most
/// `max(absolute, relative · ‖value‖∞)`, using at most `max_subintervals` subintervals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Absolute tolerance on the ∞-norm of the error (≥ 0).
    pub absolute: f64,
    /// Relative tolerance, relative to the ∞-norm of the integral (≥ 0).
    pub relative: f64,
    /// Largest number of subintervals, `1 ..=` [`MAX_SUBINTERVALS`].
    pub max_subintervals: usize,
}

impl Tolerance {
    /// A purely relative tolerance with the full subinterval budget.
    pub const fn relative(relative: f64) -> Self {
        Self {
            absolute: 0.0,
            relative,
            max_subintervals: MAX_SUBINTERVALS,
        }
    }

    /// A purely absolute tolerance with the full subinterval budget.
    pub const fn absolute(absolute: f64) -> Self {
        Self {
            absolute,
            relative: 0.0,
            max_subintervals: MAX_SUBINTERVALS,
        }
    }

    /// The error the result may have: `max(absolute, max(relative, MIN_RELATIVE_TOLERANCE) · scale)`.
    pub fn target(&self, scale: f64) -> f64 {
        self.absolute
            .max(self.relative.max(MIN_RELATIVE_TOLERANCE) * scale)
    }
}

/// The result of an adaptive integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadrature<const M: usize> {
    /// The integrals, entry by entry (Kronrod results summed over the subintervals).
    pub value: [f64; M],
    /// Estimated bound on the ∞-norm of the error of `value`: the truncation estimate,
    /// or the rounding floor $50\varepsilon\int|f_m|$ where that is larger (an entry
    /// with heavy cancellation can have a floor above the requested tolerance; it is
    /// then as accurate as f64 allows, and this says how accurate that is).
    pub error: f64,
    /// Number of subintervals used.
    pub subintervals: usize,
    /// Number of integrand evaluations.
    pub evaluations: usize,
}

/// Why an adaptive integration failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum QuadratureError<const M: usize> {
    /// The tolerance was not met within the subinterval budget (or the subintervals
    /// became too short to split). `best` holds the estimate reached and its error.
    #[error(
        "quadrature did not converge: error estimate {:.3e} above the requested {requested:.3e} after {} subintervals",
        best.error, best.subintervals
    )]
    NotConverged {
        /// The best estimate found (boxed: the error path may allocate, the success path
        /// never does).
        best: Box<Quadrature<M>>,
        /// The error that was asked for.
        requested: f64,
    },
    /// The integrand returned a value that is not finite.
    #[error("the integrand is not finite at t = {t} (entry {entry})")]
    NonFinite {
        /// The node at which it is not finite.
        t: f64,
        /// Which entry of the integrand vector.
        entry: usize,
    },
    /// The interval or the tolerance is not usable (non-finite bounds, negative
    /// tolerances, or a subinterval budget outside `1 ..= MAX_SUBINTERVALS`).
    #[error("invalid quadrature request: {reason}")]
    InvalidInput {
        /// What is wrong.
        reason: &'static str,
    },
}

#[derive(Clone, Copy)]
struct Piece<const M: usize> {
    a: f64,
    b: f64,
    value: [f64; M],
    /// The reported error: the truncation estimate, or the rounding floor if larger.
    error: f64,
    /// The truncation estimate alone: what subdivision can reduce.
    truncation: f64,
}

fn max_abs<const M: usize>(v: &[f64; M]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// The most nodes a stored rule has (G10K21).
const MAX_NODES: usize = 21;

/// One Gauss–Kronrod application on `[a, b]`.
fn apply_rule<const M: usize, F: FnMut(f64, &mut [f64; M])>(
    rule: &GaussKronrod,
    a: f64,
    b: f64,
    f: &mut F,
) -> Result<Piece<M>, QuadratureError<M>> {
    let h = b - a;
    let n = rule.nodes.len().min(MAX_NODES);
    let mut values = [[0.0; M]; MAX_NODES];
    let mut kron = [0.0; M];
    let mut diff = [0.0; M];
    for i in 0..n {
        let buf = &mut values[i];
        f(a + h * rule.nodes[i], buf);
        let (wk, wd) = (
            rule.kronrod_weights[i],
            rule.kronrod_weights[i] - rule.gauss_weights[i],
        );
        for m in 0..M {
            kron[m] += wk * buf[m];
            diff[m] += wd * buf[m];
        }
    }
    // A non-finite value makes its entry's sum non-finite: only then look for where.
    if !kron.iter().chain(&diff).all(|x| x.is_finite()) {
        for (i, v) in values.iter().enumerate().take(n) {
            if let Some(entry) = v.iter().position(|x| !x.is_finite()) {
                return Err(QuadratureError::NonFinite {
                    t: a + h * rule.nodes[i],
                    entry,
                });
            }
        }
    }
    // resasc = ∫|f − mean| and resabs = ∫|f| by the Kronrod rule (mean = K on unit length)
    let mut asc = [0.0; M];
    let mut abs = [0.0; M];
    for i in 0..n {
        let wk = rule.kronrod_weights[i];
        for m in 0..M {
            asc[m] += wk * (values[i][m] - kron[m]).abs();
            abs[m] += wk * values[i][m].abs();
        }
    }
    let mut error = 0.0f64;
    let mut truncation = 0.0f64;
    let ha = h.abs();
    for m in 0..M {
        kron[m] *= h;
        let d = (diff[m] * h).abs();
        let rho = asc[m] * ha;
        let e = if rho > 0.0 && d > 0.0 {
            let x = 200.0 * d / rho;
            rho * (x * x.sqrt()).min(1.0)
        } else {
            d
        };
        // rounding floor: no estimate below a few ulps of ∫|f|
        error = error.max(e.max(50.0 * f64::EPSILON * abs[m] * ha));
        truncation = truncation.max(e);
    }
    Ok(Piece {
        a,
        b,
        value: kron,
        error,
        truncation,
    })
}

/// $\int_a^b f(t)\,dt$ for a vector-valued integrand with `M` entries, by adaptive
/// Gauss–Kronrod quadrature with the [`GaussKronrod::G10K21`] pair.
///
/// `f(t, out)` writes the `M` integrand entries at `t` into `out`; all entries share the
/// nodes, so one call per node evaluates everything. The truncation error estimate of
/// the result is at most `tol.target(‖value‖∞)` unless an error is returned; the
/// reported `error` adds the rounding floor where that dominates.
///
/// # Errors
/// [`QuadratureError::NotConverged`] (with the best estimate) when the budget runs out,
/// [`QuadratureError::NonFinite`] when the integrand is not finite at a node, and
/// [`QuadratureError::InvalidInput`] for a bad interval or tolerance.
pub fn integrate_adaptive<const M: usize, F: FnMut(f64, &mut [f64; M])>(
    a: f64,
    b: f64,
    tol: &Tolerance,
    f: F,
) -> Result<Quadrature<M>, QuadratureError<M>> {
    integrate_adaptive_with(&GaussKronrod::G10K21, a, b, tol, f)
}

/// [`integrate_adaptive`] with a chosen Gauss–Kronrod pair.
///
/// # Errors
/// As for [`integrate_adaptive`].
pub fn integrate_adaptive_with<const M: usize, F: FnMut(f64, &mut [f64; M])>(
    rule: &GaussKronrod,
    a: f64,
    b: f64,
    tol: &Tolerance,
    mut f: F,
) -> Result<Quadrature<M>, QuadratureError<M>> {
    if !(a.is_finite() && b.is_finite()) {
        return Err(QuadratureError::InvalidInput {
            reason: "the interval bounds must be finite",
        });
    }
    if !(tol.absolute >= 0.0 && tol.relative >= 0.0) {
        return Err(QuadratureError::InvalidInput {
            reason: "tolerances must be non-negative numbers",
        });
    }
    if tol.max_subintervals == 0 || tol.max_subintervals > MAX_SUBINTERVALS {
        return Err(QuadratureError::InvalidInput {
            reason: "the subinterval budget must lie in 1 ..= MAX_SUBINTERVALS",
        });
    }
    if rule.nodes.len() > MAX_NODES {
        return Err(QuadratureError::InvalidInput {
            reason: "the Gauss–Kronrod rule has more than 21 nodes",
        });
    }
    let per_rule = rule.nodes.len();
    let first = apply_rule(rule, a, b, &mut f)?;
    if first.truncation <= tol.target(max_abs(&first.value)) {
        return Ok(Quadrature {
            value: first.value,
            error: first.error,
            subintervals: 1,
            evaluations: per_rule,
        });
    }
    subdivide(rule, first, tol, f)
}

/// The adaptive loop, once the first application was not enough.
#[inline(never)]
fn subdivide<const M: usize, F: FnMut(f64, &mut [f64; M])>(
    rule: &GaussKronrod,
    first: Piece<M>,
    tol: &Tolerance,
    mut f: F,
) -> Result<Quadrature<M>, QuadratureError<M>> {
    let per_rule = rule.nodes.len();
    let mut pieces = [first; MAX_SUBINTERVALS];
    let mut count = 1;
    let mut evaluations = per_rule;
    let mut total = first.value;
    let mut error = first.error;
    let mut truncation = first.truncation;
    loop {
        let target = tol.target(max_abs(&total));
        // Converged when what subdivision can still reduce is small enough; the reported
        // error keeps the rounding floor (QUADPACK's "roundoff" case: an entry whose
        // ∫|f| dwarfs its ∫f is only as accurate as that allows, however fine the pieces).
        if truncation <= target {
            return Ok(Quadrature {
                value: total,
                error,
                subintervals: count,
                evaluations,
            });
        }
        // the piece with the largest truncation estimate
        let mut worst = 0;
        for (i, p) in pieces.iter().enumerate().take(count).skip(1) {
            if p.truncation > pieces[worst].truncation {
                worst = i;
            }
        }
        let parent = pieces[worst];
        let mid = 0.5 * (parent.a + parent.b);
        let too_short = !(parent.a < mid && mid < parent.b);
        if count >= tol.max_subintervals || too_short {
            return Err(QuadratureError::NotConverged {
                best: Box::new(Quadrature {
                    value: total,
                    error,
                    subintervals: count,
                    evaluations,
                }),
                requested: target,
            });
        }
        let left = apply_rule(rule, parent.a, mid, &mut f)?;
        let right = apply_rule(rule, mid, parent.b, &mut f)?;
        evaluations += 2 * per_rule;
        pieces[worst] = left;
        pieces[count] = right;
        count += 1;
        // Re-sum rather than update, so rounding does not accumulate over many splits.
        total = [0.0; M];
        error = 0.0;
        truncation = 0.0;
        for p in &pieces[..count] {
            for (t, v) in total.iter_mut().zip(&p.value) {
                *t += v;
            }
            error += p.error;
            truncation += p.truncation;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rational_integrand_with_closed_form() {
        // ∫₀¹ (1 + t²)⁻⁴ dt = 11/48 + 5π/64 (reduction formula)
        let exact = 11.0 / 48.0 + 5.0 * std::f64::consts::PI / 64.0;
        let tol = Tolerance::relative(1e-13);
        let r = integrate_adaptive(0.0, 1.0, &tol, |t, out: &mut [f64; 1]| {
            out[0] = (1.0 + t * t).powi(-4);
        })
        .unwrap();
        let true_error = (r.value[0] - exact).abs();
        assert!(true_error < 1e-15, "value {} vs {exact}", r.value[0]);
        assert!(
            r.error >= true_error,
            "estimate {} < true error {true_error}",
            r.error
        );
        assert!(r.error <= tol.target(r.value[0].abs()));
    }

    #[test]
    fn near_singular_peaks_converge_and_the_estimate_bounds_the_error() {
        // ∫₀¹ dt / ((t − ½)² + ε²) = (2/ε) atan(1/(2ε))
        for eps in [1e-1f64, 1e-2, 1e-3, 1e-4] {
            let exact = 2.0 / eps * (0.5 / eps).atan();
            let tol = Tolerance::relative(1e-12);
            let r = integrate_adaptive(0.0, 1.0, &tol, |t, out: &mut [f64; 1]| {
                out[0] = 1.0 / ((t - 0.5) * (t - 0.5) + eps * eps);
            })
            .unwrap();
            let true_error = (r.value[0] - exact).abs();
            assert!(
                true_error <= r.error,
                "ε = {eps}: true {true_error} > estimate {}",
                r.error
            );
            assert!(
                true_error / exact < 1e-12,
                "ε = {eps}: relative error {}",
                true_error / exact
            );
            if eps < 1e-2 {
                assert!(r.subintervals > 1, "a sharp peak needs subdivision");
            }
        }
    }

    #[test]
    fn vector_entries_share_nodes() {
        let tol = Tolerance::relative(1e-12);
        let mut calls = 0;
        let r = integrate_adaptive(0.0, 2.0, &tol, |t, out: &mut [f64; 3]| {
            calls += 1;
            out[0] = t * t; // 8/3
            out[1] = (-t).exp(); // 1 − e⁻²
            out[2] = 1.0 / (1.0 + t); // ln 3
        })
        .unwrap();
        assert!((r.value[0] - 8.0 / 3.0).abs() < 1e-14);
        assert!((r.value[1] - (1.0 - (-2.0f64).exp())).abs() < 1e-14);
        assert!((r.value[2] - 3f64.ln()).abs() < 1e-14);
        assert_eq!(calls, r.evaluations);
        assert_eq!(r.evaluations, 21 * (2 * r.subintervals - 1));
    }

    #[test]
    fn polynomials_are_exact_in_one_application() {
        // Degree ≤ 19: both G10 and K21 are exact, the estimate is at the rounding floor.
        let tol = Tolerance::relative(1e-13);
        let r = integrate_adaptive(0.0, 1.0, &tol, |t, out: &mut [f64; 1]| out[0] = t.powi(19))
            .unwrap();
        assert_eq!(r.subintervals, 1);
        assert!((r.value[0] - 1.0 / 20.0).abs() < 1e-15);
        // Degree 31: K21 is exact but G10 is not, so the conservative estimate asks for
        // subdivision; the value is exact either way.
        let r = integrate_adaptive(0.0, 1.0, &tol, |t, out: &mut [f64; 1]| out[0] = t.powi(31))
            .unwrap();
        assert!((r.value[0] - 1.0 / 32.0).abs() < 1e-15);
        let r15 = integrate_adaptive_with(
            &GaussKronrod::G7K15,
            0.0,
            1.0,
            &tol,
            |t, out: &mut [f64; 1]| out[0] = t.powi(13),
        )
        .unwrap();
        assert_eq!(r15.subintervals, 1);
        assert!((r15.value[0] - 1.0 / 14.0).abs() < 1e-15);
    }

    #[test]
    fn failures_are_reported() {
        // A budget of one subinterval cannot resolve a sharp peak.
        let tol = Tolerance {
            max_subintervals: 1,
            ..Tolerance::relative(1e-12)
        };
        let err = integrate_adaptive(0.0, 1.0, &tol, |t, out: &mut [f64; 1]| {
            out[0] = 1.0 / ((t - 0.5).powi(2) + 1e-8);
        })
        .unwrap_err();
        match err {
            QuadratureError::NotConverged { best, requested } => {
                assert_eq!(best.subintervals, 1);
                assert!(best.error > requested);
            }
            other => panic!("unexpected {other:?}"),
        }
        // A pole at the centre: the K21 rule has a node at t = ½ exactly (n = 10 is even),
        // where the first application meets 1/0.
        assert_eq!(GaussKronrod::G10K21.nodes[10], 0.5);
        let err = integrate_adaptive(
            0.0,
            1.0,
            &Tolerance::relative(1e-10),
            |t, out: &mut [f64; 1]| {
                out[0] = 1.0 / (t - 0.5);
            },
        )
        .unwrap_err();
        assert_eq!(err, QuadratureError::NonFinite { t: 0.5, entry: 0 });
        let err = integrate_adaptive(
            0.0,
            1.0,
            &Tolerance::relative(1e-10),
            |_, out: &mut [f64; 2]| {
                out[0] = 1.0;
                out[1] = f64::NAN;
            },
        )
        .unwrap_err();
        assert_eq!(
            err,
            QuadratureError::NonFinite {
                t: GaussKronrod::G10K21.nodes[0],
                entry: 1
            }
        );
        let bad = integrate_adaptive(
            0.0,
            f64::INFINITY,
            &Tolerance::relative(1e-10),
            |_, o: &mut [f64; 1]| o[0] = 1.0,
        );
        assert!(matches!(bad, Err(QuadratureError::InvalidInput { .. })));
        let bad = integrate_adaptive(
            0.0,
            1.0,
            &Tolerance::relative(-1.0),
            |_, o: &mut [f64; 1]| o[0] = 1.0,
        );
        assert!(matches!(bad, Err(QuadratureError::InvalidInput { .. })));
    }
}

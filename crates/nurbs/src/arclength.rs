//! Parameters at equal arc length along a curve given by its speed
//! ([maths §11](crate::maths#arc-length)).

use rational_motion_poly::{GaussLegendre, PolyError};
use thiserror::Error;

/// Gauss–Legendre points per cell of the arc-length table: exact for polynomials of
/// degree 19; on a cell of a smooth rational curve's speed, far below 1e-12 relative.
const POINTS: usize = 10;

/// How [`equal_arc_length`] samples: the arc-length step, the cells per unit of the
/// parameter and the most samples it may return.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ArcLengthSteps {
    /// The arc length $\Delta$ between consecutive samples (positive).
    ///
    /// Default value: none; [`ArcLengthSteps::new`] takes it.
    pub step: f64,
    /// Cells of the arc-length table per unit of the parameter, each integrated by a
    /// 10-point Gauss rule.
    ///
    /// Default value: `16` (a segment of a rational motion, a smooth speed: far below
    /// $10^{-12}$ relative).
    pub cells_per_unit: usize,
    /// The most samples to return: a step that would give more is refused.
    ///
    /// Default value: `10_000_000`.
    pub max_samples: usize,
}

impl ArcLengthSteps {
    /// Samples every `step` of arc length, with the default cells and limit.
    #[must_use]
    pub const fn new(step: f64) -> Self {
        Self {
            step,
            cells_per_unit: 16,
            max_samples: 10_000_000,
        }
    }

    /// With this many cells per unit of the parameter (at least one).
    #[must_use]
    pub const fn with_cells_per_unit(mut self, cells: usize) -> Self {
        self.cells_per_unit = cells;
        self
    }

    /// With at most this many samples.
    #[must_use]
    pub const fn with_max_samples(mut self, max: usize) -> Self {
        self.max_samples = max;
        self
    }
}

/// Why [`equal_arc_length`] gave no samples.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ArcLengthError {
    /// The speed is not finite in the cell starting at `u`.
    #[error("the speed is not finite near u = {}", rational_motion_poly::Shown(*.u))]
    NonFiniteSpeed {
        /// The start of the cell.
        u: f64,
    },
    /// The step is not positive, or gives more samples than allowed.
    #[error(
        "the step {} gives more than {max_samples} samples along a path of length {}",
        rational_motion_poly::Shown(*.step),
        rational_motion_poly::Shown(*.length)
    )]
    TooManySamples {
        /// The step asked for.
        step: f64,
        /// The limit.
        max_samples: usize,
        /// The whole arc length.
        length: f64,
    },
    /// The quadrature rule could not be built (not for the ten points it uses).
    #[error(transparent)]
    Rule(#[from] PolyError),
}

/// The pairs $(L, u)$ of arc length and parameter, $u_0 = a < u_1 < \dots$ on $[a, b]$, at
/// which the arc length $L(u) = \int_a^u \lvert x'\rvert$ is $0, \Delta, 2\Delta, \dots$ (and
/// $b$ last, at the whole length), for the speed $\lvert x'(u)\rvert$ given by `speed`, with
/// $\Delta$ and the table's cells per unit of $u$ from `steps` (each cell integrated by a
/// 10-point Gauss rule; Newton's method with bisection safeguards inside a cell).
///
/// # Errors
/// [`ArcLengthError::TooManySamples`] for a step that is not positive or would give more
/// than `steps.max_samples` samples, [`ArcLengthError::NonFiniteSpeed`] for a speed that is
/// not finite.
pub fn equal_arc_length(
    speed: impl Fn(f64) -> f64,
    [a, b]: [f64; 2],
    steps: &ArcLengthSteps,
) -> Result<Vec<(f64, f64)>, ArcLengthError> {
    let (step, max_rows) = (steps.step, steps.max_samples);
    let cells = steps.cells_per_unit.max(1);
    let rule = GaussLegendre::new(POINTS)?;
    let n = (((b - a) * cells as f64).ceil() as usize).max(1);
    let h = (b - a) / n as f64;
    let integral = |lo: f64, hi: f64| rule.integrate(|t| speed(lo + (hi - lo) * t)) * (hi - lo);
    // cumulative length at the cell boundaries
    let mut cumulative = Vec::with_capacity(n + 1);
    cumulative.push(0.0);
    for c in 0..n {
        let lo = a + h * c as f64;
        let next = cumulative[c] + integral(lo, lo + h);
        if !next.is_finite() {
            return Err(ArcLengthError::NonFiniteSpeed { u: lo });
        }
        cumulative.push(next);
    }
    let total = cumulative[n];
    if !(step > 0.0) || total / step > max_rows as f64 {
        return Err(ArcLengthError::TooManySamples {
            step,
            max_samples: max_rows,
            length: total,
        });
    }
    let count = (total / step).floor() as usize;
    let mut out = Vec::with_capacity(count + 2);
    let mut cell = 0;
    for j in 0..=count {
        let target = step * j as f64;
        while cell + 1 < n && cumulative[cell + 1] < target {
            cell += 1;
        }
        let (lo, hi) = (a + h * cell as f64, a + h * (cell + 1) as f64);
        let want = target - cumulative[cell];
        if want <= 0.0 {
            out.push((target, lo));
            continue;
        }
        // Newton on L(u) − target within the cell, kept inside a shrinking bracket
        let (mut left, mut right) = (lo, hi);
        let mut u = lo
            + (hi - lo)
                * (want / (cumulative[cell + 1] - cumulative[cell]).max(f64::MIN_POSITIVE))
                    .clamp(0.0, 1.0);
        for _ in 0..50 {
            let f = integral(lo, u) - want;
            if f > 0.0 {
                right = u;
            } else {
                left = u;
            }
            let v = speed(u);
            let next = if v > 0.0 { u - f / v } else { f64::NAN };
            let next = if next > left && next < right {
                next
            } else {
                0.5 * (left + right)
            };
            if (next - u).abs() <= 1e-15 * (1.0 + u.abs()) {
                u = next;
                break;
            }
            u = next;
        }
        out.push((target, u));
    }
    // the end, unless the last step reached it; a path of no length (a point at rest) has
    // both its ends
    let short = total - step * count as f64;
    if out.last().is_some_and(|(_, u)| *u < b) && (short > 1e-12 * total || total == 0.0) {
        out.push((total, b));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steps(step: f64, cells: usize) -> ArcLengthSteps {
        ArcLengthSteps::new(step)
            .with_cells_per_unit(cells)
            .with_max_samples(1000)
    }

    #[test]
    fn a_circle_at_constant_speed_and_a_parabola() {
        // x(u) = (cos 2u, sin 2u): speed 2, length 2u
        let us = equal_arc_length(|_| 2.0, [0.0, 3.0], &steps(0.5, 8)).unwrap();
        assert_eq!(us.len(), 13);
        for (j, (l, u)) in us.iter().enumerate() {
            assert!((u - 0.25 * j as f64).abs() < 1e-14, "{j}: {u}");
            assert_eq!(*l, 0.5 * j as f64);
        }
        // x(u) = (u, u²): speed √(1 + 4u²); equal steps of the exact length
        let length = |u: f64| 0.5 * u * (1.0 + 4.0 * u * u).sqrt() + 0.25 * (2.0 * u).asinh();
        let us =
            equal_arc_length(|u| (1.0 + 4.0 * u * u).sqrt(), [0.0, 2.0], &steps(0.3, 16)).unwrap();
        for (j, (_, u)) in us.iter().enumerate().take(us.len() - 1) {
            assert!((length(*u) - 0.3 * j as f64).abs() < 1e-12, "{j}");
        }
        let (total, end) = *us.last().unwrap();
        assert_eq!(end, 2.0);
        assert!((total - length(2.0)).abs() < 1e-12);
        assert!(equal_arc_length(|_| 1.0, [0.0, 1.0], &steps(1e-9, 4)).is_err());
        // a path of no length (a point at rest): its two ends, at length 0
        let us = equal_arc_length(|_| 0.0, [0.0, 2.0], &steps(0.1, 4)).unwrap();
        assert_eq!(us, vec![(0.0, 0.0), (0.0, 2.0)]);
        // the step as given, never three hundred zeros
        assert_eq!(
            equal_arc_length(|_| 0.5, [0.0, 1.0], &steps(1e-300, 4))
                .unwrap_err()
                .to_string(),
            "the step 1e-300 gives more than 1000 samples along a path of length 0.5"
        );
        assert!(matches!(
            equal_arc_length(
                |u| if u > 0.7 { f64::NAN } else { 1.0 },
                [0.0, 1.0],
                &steps(0.1, 4)
            ),
            Err(ArcLengthError::NonFiniteSpeed { .. })
        ));
    }
}

//! A strictly increasing piecewise cubic map $\tau \mapsto u$ through given points, with
//! one-sided slopes at each point ([maths §11](crate::maths#time-map)).
//!
//! On $[\tau_\ell, \tau_{\ell+1}]$ the map is the cubic Hermite interpolant of
//! $(\tau_\ell, u_\ell, m^+_\ell)$ and $(\tau_{\ell+1}, u_{\ell+1}, m^-_{\ell+1})$; a point
//! may have different slopes from the left and from the right. The slopes are positive
//! and at most [`MONOTONE_LIMIT`] times each adjacent secant, which keeps every piece
//! strictly increasing.

use crate::PolyError;

/// Slopes up to this multiple of a piece's secant keep the cubic Hermite piece strictly
/// increasing: with $\alpha, \beta \in (0, 3)$ for the two end slopes over the secant,
/// the piece's derivative is positive inside (Fritsch and Carlson's square); 2.9 keeps a
/// margin from the boundary, where the derivative touches zero.
pub const MONOTONE_LIMIT: f64 = 2.9;

/// A strictly increasing piecewise cubic map with one-sided slopes.
///
/// Private fields: the times strictly increase, the values strictly increase, every slope
/// is positive and within [`MONOTONE_LIMIT`] of its pieces' secants.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeMap {
    times: Vec<f64>,
    values: Vec<f64>,
    /// $[m^-_\ell, m^+_\ell]$ per point (the first's $m^-$ and the last's $m^+$ unused).
    slopes: Vec<[f64; 2]>,
    /// Per bucket of equal width in τ, the last piece starting at or before the bucket's
    /// start: a lookup then takes a step or two instead of a binary search (whose
    /// mispredicted branches cost more than the rest of a pose).
    buckets: Vec<u32>,
    /// Buckets per unit of τ.
    bucket_scale: f64,
}

impl TimeMap {
    /// A map through `(times[ℓ], values[ℓ])` with one-sided slopes.
    ///
    /// # Errors
    /// [`PolyError::InvalidSpline`] naming the point when times or values do not strictly
    /// increase, or a slope is not positive or too steep for a monotone piece.
    pub fn new(
        times: Vec<f64>,
        values: Vec<f64>,
        slopes: Vec<[f64; 2]>,
    ) -> Result<Self, PolyError> {
        let bad = |reason: String| PolyError::InvalidSpline { reason };
        let n = times.len();
        if n < 2 || values.len() != n || slopes.len() != n {
            return Err(bad(format!(
                "a time map needs two or more points with one value and two slopes each ({n} times, {} values, {} slopes)",
                values.len(),
                slopes.len()
            )));
        }
        for l in 0..n - 1 {
            let (dt, du) = (times[l + 1] - times[l], values[l + 1] - values[l]);
            if !(dt > 0.0 && du > 0.0 && dt.is_finite() && du.is_finite()) {
                return Err(bad(format!(
                    "times and values must strictly increase: points {l} and {}",
                    l + 1
                )));
            }
            let secant = du / dt;
            let (a, b) = (slopes[l][1], slopes[l + 1][0]);
            for (which, m) in [(l, a), (l + 1, b)] {
                if !(m > 0.0 && m <= MONOTONE_LIMIT * secant * (1.0 + 1e-12)) {
                    return Err(bad(format!(
                        "the slope {m} at point {which} is not within (0, {MONOTONE_LIMIT} × {secant}] of the piece between points {l} and {}",
                        l + 1
                    )));
                }
            }
        }
        let buckets = buckets(&times);
        let bucket_scale = buckets.len() as f64 / (times[n - 1] - times[0]);
        Ok(Self {
            times,
            values,
            slopes,
            buckets,
            bucket_scale,
        })
    }

    /// The slopes of the monotone rule ([maths §11](crate::maths#time-map)): at each point
    /// $\ell$, the one-sided slopes $m^\pm_\ell$ satisfy $m^-_\ell / m^+_\ell = \rho_\ell$
    /// (`ratios[ℓ]`, 1 where the map must be $C^1$ itself); where `given[ℓ]` holds a
    /// slope $m^-_\ell$, it is used; elsewhere $\bar m_\ell$ is the harmonic mean of the
    /// adjacent secants, $m^- = \bar m\sqrt\rho$, $m^+ = \bar m/\sqrt\rho$, reduced where a
    /// slope would exceed [`MONOTONE_LIMIT`] times its secant. End points take their
    /// secant (times the ratio's share).
    ///
    /// # Errors
    /// [`PolyError::InvalidSpline`] naming the point where a given slope is too steep or
    /// too flat for a strictly increasing map between its neighbours.
    pub fn monotone(
        times: Vec<f64>,
        values: Vec<f64>,
        ratios: &[f64],
        given: &[Option<f64>],
    ) -> Result<Self, PolyError> {
        let n = times.len();
        if n < 2 || values.len() != n || ratios.len() != n || given.len() != n {
            return Err(PolyError::InvalidSpline {
                reason:
                    "a time map needs two or more points, with a ratio and an optional slope each"
                        .into(),
            });
        }
        let secant = |l: usize| (values[l + 1] - values[l]) / (times[l + 1] - times[l]);
        let mut slopes = vec![[0.0; 2]; n];
        for l in 0..n {
            let rho = if ratios[l] > 0.0 && ratios[l].is_finite() {
                ratios[l]
            } else {
                1.0
            };
            let left = (l > 0).then(|| secant(l - 1));
            let right = (l + 1 < n).then(|| secant(l));
            let (m_minus, m_plus) = if let Some(m) = given[l] {
                (m, m / rho)
            } else {
                let mean = match (left, right) {
                    (Some(a), Some(b)) if a > 0.0 && b > 0.0 => 2.0 * a * b / (a + b),
                    (Some(a), _) => a / rho.sqrt(),
                    (_, Some(b)) => b * rho.sqrt(),
                    _ => 1.0,
                };
                let mut mean = mean;
                // within the limit on both sides: m⁻ = mean √ρ ≤ L·left, m⁺ = mean/√ρ ≤ L·right
                if let Some(a) = left {
                    mean = mean.min(MONOTONE_LIMIT * a / rho.sqrt());
                }
                if let Some(b) = right {
                    mean = mean.min(MONOTONE_LIMIT * b * rho.sqrt());
                }
                (mean * rho.sqrt(), mean / rho.sqrt())
            };
            slopes[l] = [m_minus, m_plus];
        }
        Self::new(times, values, slopes)
    }

    /// The first and last time.
    pub fn range(&self) -> (f64, f64) {
        (self.times[0], self.times[self.times.len() - 1])
    }

    /// The points' times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The points' values.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The one-sided slopes $[m^-_\ell, m^+_\ell]$.
    pub fn slopes(&self) -> &[[f64; 2]] {
        &self.slopes
    }

    /// $u(\tau)$ and $u'(\tau)$ (`tau` clamped to the range; at a point, the slope from the
    /// left, as the motion's unit-knot convention takes the left segment at an integer
    /// parameter, and from the right at the first).
    pub fn eval(&self, tau: f64) -> (f64, f64) {
        let (l, s, h) = self.piece(tau);
        let (u0, u1) = (self.values[l], self.values[l + 1]);
        let (m0, m1) = (self.slopes[l][1], self.slopes[l + 1][0]);
        let (s2, s3) = (s * s, s * s * s);
        let u = (2.0 * s3 - 3.0 * s2 + 1.0) * u0
            + (s3 - 2.0 * s2 + s) * h * m0
            + (-2.0 * s3 + 3.0 * s2) * u1
            + (s3 - s2) * h * m1;
        let du = (6.0 * s2 - 6.0 * s) / h * (u0 - u1)
            + (3.0 * s2 - 4.0 * s + 1.0) * m0
            + (3.0 * s2 - 2.0 * s) * m1;
        (u, du)
    }

    /// $u(\tau)$ alone (as [`TimeMap::eval`], without the derivative).
    pub fn value(&self, tau: f64) -> f64 {
        let (l, s, h) = self.piece(tau);
        let (u0, u1) = (self.values[l], self.values[l + 1]);
        let (a, b) = (h * self.slopes[l][1], h * self.slopes[l + 1][0]);
        // Horner in s of u0 + a s + (3(u1 − u0) − 2a − b) s² + (2(u0 − u1) + a + b) s³
        let d = u1 - u0;
        u0 + s * (a + s * ((3.0 * d - 2.0 * a - b) + s * (a + b - 2.0 * d)))
    }

    /// The piece holding `tau` (clamped), its local parameter and its length.
    fn piece(&self, tau: f64) -> (usize, f64, f64) {
        let n = self.times.len();
        let tau = tau.clamp(self.times[0], self.times[n - 1]);
        // the piece [τ_l, τ_{l+1}] with τ_l < τ ≤ τ_{l+1} (the first piece at τ₀)
        let nb = self.buckets.len();
        let b = (((tau - self.times[0]) / (self.times[n - 1] - self.times[0]) * nb as f64)
            as usize)
            .min(nb - 1);
        let mut l = (self.buckets[b] as usize).min(n - 2);
        while l > 0 && self.times[l] >= tau {
            l -= 1;
        }
        while l + 2 < n && self.times[l + 1] < tau {
            l += 1;
        }
        let h = self.times[l + 1] - self.times[l];
        (l, (tau - self.times[l]) / h, h)
    }
}

/// The bucket table of [`TimeMap`]: as many buckets as points, bucket $b$ starting at
/// $\tau_0 + b\,(\tau_{n-1} - \tau_0)/n$, each holding the last point at or before its start.
fn buckets(times: &[f64]) -> Vec<u32> {
    let n = times.len();
    let (a, span) = (times[0], times[n - 1] - times[0]);
    let mut out = Vec::with_capacity(n);
    let mut l = 0;
    for b in 0..n {
        let start = a + span * b as f64 / n as f64;
        while l + 1 < n && times[l + 1] <= start {
            l += 1;
        }
        out.push(u32::try_from(l).unwrap_or(u32::MAX));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_passes_its_points_with_its_slopes_and_increases() {
        let times = vec![0.0, 0.5, 2.0, 2.2, 4.0];
        let values = vec![0.0, 0.6, 1.0, 1.3, 2.0];
        let ratios = [1.0, 1.0, 1.7, 1.0, 1.0];
        let map = TimeMap::monotone(times.clone(), values.clone(), &ratios, &[None; 5]).unwrap();
        for (t, u) in times.iter().zip(&values) {
            assert!((map.eval(*t).0 - u).abs() < 1e-15);
        }
        // the one-sided slopes at the junction differ by the ratio
        let [a, b] = map.slopes()[2];
        assert!((a / b - 1.7).abs() < 1e-14);
        let eps = 1e-7;
        let left = (map.eval(2.0).0 - map.eval(2.0 - eps).0) / eps;
        let right = (map.eval(2.0 + eps).0 - map.eval(2.0).0) / eps;
        assert!((left - a).abs() < 1e-5 * a && (right - b).abs() < 1e-5 * b);
        for j in 0..=400 {
            let t = 4.0 * f64::from(j) / 400.0;
            assert!((map.value(t) - map.eval(t).0).abs() < 1e-14);
        }
        // strictly increasing, with a positive derivative everywhere
        let mut last = -1.0;
        for j in 0..=4000 {
            let (u, du) = map.eval(4.0 * f64::from(j) / 4000.0);
            assert!(u > last && du > 0.0, "at {j}");
            last = u;
        }
    }

    #[test]
    fn given_slopes_are_kept_and_impossible_ones_refused() {
        let times = vec![0.0, 1.0, 2.0];
        let values = vec![0.0, 0.5, 1.0];
        let map = TimeMap::monotone(
            times.clone(),
            values.clone(),
            &[1.0; 3],
            &[None, Some(0.8), None],
        )
        .unwrap();
        assert_eq!(map.slopes()[1], [0.8, 0.8]);
        assert!((map.eval(1.0).1 - 0.8).abs() < 1e-15);
        let e = TimeMap::monotone(times, values, &[1.0; 3], &[None, Some(5.0), None]).unwrap_err();
        assert!(e.to_string().contains("point 1"), "{e}");
    }
}

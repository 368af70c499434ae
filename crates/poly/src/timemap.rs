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
    /// Per piece, what an evaluation reads, together in one place: its start, the
    /// reciprocal of its length and its monomial coefficients in the local $s$.
    pieces: Vec<Piece>,
    /// Per bucket of equal width in τ, a piece starting before every time in the bucket
    /// (see [`Lookup`]).
    lookup: Lookup,
}

/// One piece of a [`TimeMap`] as an evaluation reads it: $u = c_0 + c_1 d + c_2 d^2 + c_3
/// d^3$ in $d = \tau - \tau_\ell$, kept within $[u_\ell, u_{\ell+1}]$ (where the increasing
/// piece lies; rounding could step past $u_{\ell+1}$, and past the motion's end at the last).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    start: f64,
    coeffs: [f64; 4],
    end: f64,
}

impl Piece {
    /// $u$ at $d = \tau - \tau_\ell$, by Estrin's scheme: $(c_0 + c_1 d) + (c_2 + c_3 d)\,d^2$
    /// waits for two multiply-adds and a multiply, Horner's for three multiply-adds.
    #[inline]
    fn raw(&self, d: f64) -> f64 {
        let c = &self.coeffs;
        (c[0] + c[1] * d) + (c[2] + c[3] * d) * (d * d)
    }

    /// [`Piece::raw`] kept within $[u_\ell, u_{\ell+1}]$.
    #[inline]
    fn value(&self, d: f64) -> f64 {
        within(self.raw(d), self.coeffs[0], self.end)
    }
}

/// The piece lookup of a [`TimeMap`]: buckets of equal width in τ, each holding a piece
/// $L_b$ that starts before every time the bucket can hold, and the next [`NEXT`] times
/// after it; the piece of τ is $L_b$ plus how many of those lie before τ. One load and
/// independent compares, without a branch: a binary search's mispredicted branches cost
/// more than the rest of a pose, and so did stepping loops (`motion/pose_at_time` 60 ns
/// with a bucket table and data-dependent steps, against 19 ns for `motion/pose`). Where a
/// bucket holds more than [`NEXT`] times even with [`MAX_REFINE`] times more buckets than
/// points (clustered times), the lookup searches the times instead.
#[derive(Debug, Clone, PartialEq)]
struct Lookup {
    first: f64,
    /// Buckets per unit of τ.
    scale: f64,
    buckets: Vec<Bucket>,
    /// Whether every bucket's piece is found from its [`NEXT`] times.
    direct: bool,
}

/// How many following times a [`Bucket`] holds.
const NEXT: usize = 2;

/// Up to this many buckets per point are tried before the lookup falls back to a search.
const MAX_REFINE: usize = 4;

/// A bucket of a [`Lookup`].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Bucket {
    /// $\tau_{L_b + 1}, \dots, \tau_{L_b + \text{NEXT}}$ (the last time past the end).
    next: [f64; NEXT],
    /// $L_b$.
    piece: u32,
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
        let pieces = (0..n - 1)
            .map(|l| {
                let h = times[l + 1] - times[l];
                let (u0, d) = (values[l], values[l + 1] - values[l]);
                let (a, b) = (h * slopes[l][1], h * slopes[l + 1][0]);
                // in s = (τ − τ_ℓ)/h: u0 + a s + (3d − 2a − b) s² + (a + b − 2d) s³ with
                // d = u1 − u0, a = h m⁺_ℓ, b = h m⁻_{ℓ+1}; divided by hⁱ for the power τ − τ_ℓ
                Piece {
                    start: times[l],
                    coeffs: [
                        u0,
                        slopes[l][1],
                        (3.0 * d - 2.0 * a - b) / (h * h),
                        (a + b - 2.0 * d) / (h * h * h),
                    ],
                    end: values[l + 1],
                }
            })
            .collect();
        let lookup = Lookup::new(&times);
        Ok(Self {
            times,
            values,
            slopes,
            pieces,
            lookup,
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
        let (l, d) = self.piece(self.clamped(tau));
        let p = &self.pieces[l];
        let c = &p.coeffs;
        (p.value(d), c[1] + d * (2.0 * c[2] + 3.0 * d * c[3]))
    }

    /// $u(\tau)$ alone (as [`TimeMap::eval`], without the derivative).
    #[inline]
    pub fn value(&self, tau: f64) -> f64 {
        let (l, d) = self.piece(self.clamped(tau));
        self.pieces[l].value(d)
    }

    /// The piece $\ell$ holding `tau` (on $[\tau_\ell, \tau_{\ell+1}]$, by the convention of
    /// [`TimeMap::eval`]) and $u(\tau)$, for a caller that keeps something per piece and has
    /// checked that `tau` lies within [`TimeMap::range`]: the fast path of
    /// [`TimeMap::value`], without its limits (outside the range the end pieces extrapolate,
    /// and $u$ may pass its piece's end values by a rounding error). Each limit on the
    /// critical path cost a tenth of `motion/pose_at_time`.
    #[inline]
    pub fn piece_value(&self, tau: f64) -> (usize, f64) {
        let (l, d) = self.piece(tau);
        (l, self.pieces[l].raw(d))
    }

    /// `tau` limited to the range.
    #[inline]
    fn clamped(&self, tau: f64) -> f64 {
        within(tau, self.times[0], self.times[self.times.len() - 1])
    }

    /// The piece holding `tau` and $\tau - \tau_\ell$.
    #[inline]
    fn piece(&self, tau: f64) -> (usize, f64) {
        let l = self.lookup.find(&self.times, tau);
        (l, tau - self.pieces[l].start)
    }
}

/// `x` limited to `[lo, hi]` (`lo ≤ hi`, none NaN) by two selects: `f64::clamp` asserts
/// the bounds' order and `f64::max`/`min` treat NaN, a branch or a longer sequence.
#[inline]
fn within(x: f64, lo: f64, hi: f64) -> f64 {
    let x = if x < lo { lo } else { x };
    if x > hi { hi } else { x }
}

impl Lookup {
    /// The table for strictly increasing `times` (two or more).
    ///
    /// Bucket $b(\tau) = \lfloor(\tau - \tau_0)\,\text{scale}\rfloor$ is monotone in τ, also
    /// as rounded, so a point $\ell$ with $b(\tau_\ell) < b$ lies before every τ of bucket
    /// $b$: the bucket holds the last such point ($L_b$, or 0), and the piece of any τ in it
    /// is at most the last point with $b(\tau_\ell) \le b$ ($U_b$, at most $n - 2$). The
    /// bucket's times suffice where $U_b - L_b \le$ [`NEXT`] everywhere; the table takes
    /// 1, 2, … [`MAX_REFINE`] buckets per point until they do.
    fn new(times: &[f64]) -> Self {
        let n = times.len();
        let mut lookup = Self::with_buckets(times, n);
        for refine in 2..=MAX_REFINE {
            if lookup.direct {
                break;
            }
            lookup = Self::with_buckets(times, refine * n);
        }
        if !lookup.direct {
            lookup = Self::with_buckets(times, n);
        }
        lookup
    }

    /// The table with `count` buckets.
    fn with_buckets(times: &[f64], count: usize) -> Self {
        let n = times.len();
        let (first, span) = (times[0], times[n - 1] - times[0]);
        let mut lookup = Self {
            first,
            scale: count as f64 / span,
            buckets: vec![
                Bucket {
                    next: [0.0; NEXT],
                    piece: 0
                };
                count
            ],
            direct: true,
        };
        let of: Vec<usize> = times.iter().map(|t| lookup.bucket(*t)).collect();
        let (mut lower, mut upper) = (0usize, 0usize);
        for b in 0..count {
            while lower + 1 < n && of[lower + 1] < b {
                lower += 1;
            }
            while upper + 1 < n && of[upper + 1] <= b {
                upper += 1;
            }
            let start = lower.min(n - 2);
            lookup.direct &= upper.min(n - 2).saturating_sub(start) <= NEXT;
            lookup.buckets[b] = Bucket {
                next: std::array::from_fn(|j| times[(start + 1 + j).min(n - 1)]),
                piece: u32::try_from(start).unwrap_or(u32::MAX),
            };
        }
        lookup
    }

    /// The bucket of `tau`.
    #[inline]
    fn bucket(&self, tau: f64) -> usize {
        // `as` saturates: a τ before the first gives 0
        (((tau - self.first) * self.scale) as usize).min(self.buckets.len() - 1)
    }

    /// The piece $\ell$ with $\tau_\ell < \tau \le \tau_{\ell+1}$ (the first piece at $\tau_0$)
    /// for `tau` within the times.
    #[inline]
    fn find(&self, times: &[f64], tau: f64) -> usize {
        let bucket = &self.buckets[self.bucket(tau)];
        let l = bucket.piece as usize;
        if self.direct {
            // the times are sorted: those before τ come first; past the end the last
            // time, ≥ τ, counts nothing
            l + bucket
                .next
                .iter()
                .map(|t| usize::from(*t < tau))
                .sum::<usize>()
        } else {
            // clustered times: the piece is the last time before τ from ℓ on
            l + times[l + 1..times.len() - 1].partition_point(|t| *t < tau)
        }
    }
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

    #[test]
    fn the_lookup_finds_the_piece_of_every_time() {
        // uneven, clustered (more than 8 points in one bucket) and evenly spaced times
        let uneven: Vec<f64> = (0..200)
            .map(|l| f64::from(l) + 1e-2 * f64::from(l * l))
            .collect();
        let mut clustered: Vec<f64> = (0..40).map(|l| 1e-3 * f64::from(l)).collect();
        clustered.extend((1..30).map(|l| 10.0 * f64::from(l)));
        let even: Vec<f64> = (0..33).map(|l| 0.1 * f64::from(l)).collect();
        for times in [uneven, clustered, even] {
            let n = times.len();
            let values: Vec<f64> = (0..n).map(|l| l as f64).collect();
            let map =
                TimeMap::monotone(times.clone(), values, &vec![1.0; n], &vec![None; n]).unwrap();
            // the piece ℓ with τ_ℓ < τ ≤ τ_{ℓ+1}, the first at τ₀
            let expected = |tau: f64| (0..n - 1).rev().find(|l| times[*l] < tau).unwrap_or(0);
            let (a, b) = map.range();
            let mut probes: Vec<f64> = times.clone();
            probes.extend(times.iter().map(|t| t.next_up()));
            probes.extend(times.iter().map(|t| t.next_down()));
            probes.extend((0..=5000).map(|j| a + (b - a) * f64::from(j) / 5000.0));
            for tau in probes.into_iter().filter(|t| *t >= a && *t <= b) {
                assert_eq!(map.piece_value(tau).0, expected(tau), "τ = {tau}");
            }
            // at its points the map takes its values (to rounding) from the left piece
            for (l, t) in times.iter().enumerate() {
                assert!((map.value(*t) - l as f64).abs() < 1e-12 * (1.0 + l as f64));
            }
        }
    }
}

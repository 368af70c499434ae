//! A strictly increasing piecewise polynomial map $\tau \mapsto u$ through given points,
//! with one-sided slopes at each point ([maths §11](crate::maths#time-map)).
//!
//! In the [`Form::Cubic`] form, on $[\tau_\ell, \tau_{\ell+1}]$ the map is the cubic Hermite
//! interpolant of $(\tau_\ell, u_\ell, m^+_\ell)$ and $(\tau_{\ell+1}, u_{\ell+1},
//! m^-_{\ell+1})$; a point may have different slopes from the left and from the right. The
//! slopes are positive and at most [`MONOTONE_LIMIT`] times each adjacent secant, which
//! keeps every piece strictly increasing. In the [`Form::QuinticSpans`] form, each span of
//! three points $2j, 2j+1, 2j+2$ (a motion's segment) is the quintic through their values
//! and slopes where that quintic is provably increasing, else its two cubics
//! ([maths (T5)](crate::maths#eq-t5)).

use rational_motion_poly::{MONOTONE_LIMIT, PolyError};

/// The form of a [`TimeMap`]'s pieces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// A cubic Hermite piece between consecutive points.
    Cubic,
    /// Per span of three points $2j, 2j+1, 2j+2$ (an odd number of points), the quintic
    /// through their values and slopes where it is provably increasing and the middle
    /// point has one slope, else the span's two cubics: error $O(h^6)$ instead of $O(h^4)$
    /// where the map is smooth within each span, as a motion's is within a segment.
    QuinticSpans,
    /// The line between consecutive points: $u$ linear in $\tau$ on every piece, each
    /// point's slopes the secants of its two pieces (the slopes given are replaced by them).
    /// A key-layout motion's map on its key times ([maths §11](crate::maths#time-map)); its
    /// evaluation is one multiply-add instead of a quintic's Estrin scheme.
    Linear,
}

/// A strictly increasing piecewise polynomial map with one-sided slopes.
///
/// Private fields: the times strictly increase, the values strictly increase, every slope
/// is positive and within [`MONOTONE_LIMIT`] of its pieces' secants, every piece is
/// increasing.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeMap {
    times: Vec<f64>,
    values: Vec<f64>,
    /// $[m^-_\ell, m^+_\ell]$ per point (the first's $m^-$ and the last's $m^+$ unused).
    slopes: Vec<[f64; 2]>,
    form: Form,
    /// Per span of [`Form::QuinticSpans`], whether it is the quintic (empty for cubics).
    quintic: Vec<bool>,
    /// Per piece, what an evaluation reads, together in one place: its start, its
    /// monomial coefficients in $\tau - \tau_\ell$ and its end value (empty for
    /// [`Form::Linear`], whose lines the points' arrays hold).
    pieces: Vec<Piece>,
    /// Per bucket of equal width in τ, a piece starting before every time in the bucket
    /// (see [`Lookup`]).
    lookup: Lookup,
}

/// One piece of a [`TimeMap`] as an evaluation reads it: $u = \sum_{i \le 5} c_i d^i$ in
/// $d = \tau - \tau_\ell$ ($c_4 = c_5 = 0$ for a cubic), kept within $[u_\ell, u_{\ell+1}]$
/// (where the increasing piece lies; rounding could step past $u_{\ell+1}$, and past the
/// motion's end at the last). 64 bytes: one cache line.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    start: f64,
    coeffs: [f64; 6],
    end: f64,
}

impl Piece {
    /// $u$ at $d = \tau - \tau_\ell$, by Estrin's scheme: $(c_0 + c_1 d) + (c_2 + c_3 d)\,d^2
    /// + (c_4 + c_5 d)\,d^4$ waits for about three multiply-adds, Horner's for five.
    #[inline]
    fn raw(&self, d: f64) -> f64 {
        rational_motion_poly::Poly::new(self.coeffs).eval_estrin(d)
    }

    /// $du/d\tau$ at $d$.
    #[inline]
    fn slope(&self, d: f64) -> f64 {
        let c = &self.coeffs;
        c[1] + d * (2.0 * c[2] + d * (3.0 * c[3] + d * (4.0 * c[4] + d * 5.0 * c[5])))
    }

    /// The cubic Hermite piece on $[\tau_0, \tau_1]$ with values $u_0, u_1$ and end slopes
    /// $m_0, m_1$.
    fn cubic(t: [f64; 2], u: [f64; 2], m: [f64; 2]) -> Self {
        let h = t[1] - t[0];
        let (d, a, b) = (u[1] - u[0], h * m[0], h * m[1]);
        // in s = (τ − τ₀)/h: u₀ + a s + (3d − 2a − b) s² + (a + b − 2d) s³ with d = u₁ − u₀,
        // a = h m₀, b = h m₁; divided by hⁱ for the power of τ − τ₀
        Self {
            start: t[0],
            coeffs: [
                u[0],
                m[0],
                (3.0 * d - 2.0 * a - b) / (h * h),
                (a + b - 2.0 * d) / (h * h * h),
                0.0,
                0.0,
            ],
            end: u[1],
        }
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
    /// A map through `(times[ℓ], values[ℓ])` with one-sided slopes, in the given form.
    ///
    /// # Errors
    /// [`PolyError::InvalidSpline`] naming the point when times or values do not strictly
    /// increase, or a slope is not positive or too steep for a monotone piece; for
    /// [`Form::QuinticSpans`], an even number of points.
    pub fn new(
        times: Vec<f64>,
        values: Vec<f64>,
        slopes: Vec<[f64; 2]>,
        form: Form,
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
        let secant = |l: usize| (values[l + 1] - values[l]) / (times[l + 1] - times[l]);
        let slopes = if form == Form::Linear {
            (0..n)
                .map(|l| [secant(l.saturating_sub(1)), secant(l.min(n - 2))])
                .collect()
        } else {
            slopes
        };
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
        let cubic = |l: usize| {
            Piece::cubic(
                [times[l], times[l + 1]],
                [values[l], values[l + 1]],
                [slopes[l][1], slopes[l + 1][0]],
            )
        };
        let (pieces, quintic) = match form {
            Form::Cubic => ((0..n - 1).map(cubic).collect(), Vec::new()),
            // the lines are read from the points' own arrays ([`TimeMap::piece_at`]): no
            // pieces kept (64 bytes a point of a key-layout motion's memory)
            Form::Linear => (Vec::new(), Vec::new()),
            Form::QuinticSpans => {
                if n.is_multiple_of(2) {
                    return Err(bad(format!(
                        "a map by spans of three points needs an odd number of points, not {n}"
                    )));
                }
                let mut pieces = Vec::with_capacity(n - 1);
                let mut quintic = Vec::with_capacity(n / 2);
                for j in 0..n / 2 {
                    let l = 2 * j;
                    let span = (slopes[l + 1][0] == slopes[l + 1][1])
                        .then(|| {
                            quintic_span(
                                [times[l], times[l + 1], times[l + 2]],
                                [values[l], values[l + 1], values[l + 2]],
                                [slopes[l][1], slopes[l + 1][0], slopes[l + 2][0]],
                            )
                        })
                        .flatten();
                    quintic.push(span.is_some());
                    pieces.extend(span.unwrap_or_else(|| [cubic(l), cubic(l + 1)]));
                }
                (pieces, quintic)
            }
        };
        let lookup = Lookup::new(&times);
        Ok(Self {
            times,
            values,
            slopes,
            form,
            quintic,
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
    /// secant (times the ratio's share). The pieces then take the given `form`.
    ///
    /// # Errors
    /// [`PolyError::InvalidSpline`] naming the point where a given slope is too steep or
    /// too flat for a strictly increasing map between its neighbours.
    pub fn monotone(
        times: Vec<f64>,
        values: Vec<f64>,
        ratios: &[f64],
        given: &[Option<f64>],
        form: Form,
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
        Self::new(times, values, slopes, form)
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

    /// Piece ℓ's $u$ as a polynomial in $\tau - \tau_\ell$ (degree ≤ 5), on $[\tau_\ell,
    /// \tau_{\ell+1}]$, one per piece in order: what a renderer of its own evaluates
    /// (and then keeps within $[u_\ell, u_{\ell+1}]$, as [`TimeMap::eval`] does).
    pub fn pieces(&self) -> impl ExactSizeIterator<Item = rational_motion_poly::Poly<6>> + '_ {
        (0..self.times.len() - 1).map(|l| rational_motion_poly::Poly::new(self.piece_at(l).coeffs))
    }

    /// The form the map was made in.
    pub fn form(&self) -> Form {
        self.form
    }

    /// For [`Form::QuinticSpans`], whether each span is its quintic (else its two cubics);
    /// empty for [`Form::Cubic`].
    pub fn quintic_spans(&self) -> &[bool] {
        &self.quintic
    }

    /// $u(\tau)$ and $u'(\tau)$ (`tau` clamped to the range; at a point, the slope from the
    /// left, as the motion's unit-knot convention takes the left segment at an integer
    /// parameter, and from the right at the first).
    pub fn eval(&self, tau: f64) -> (f64, f64) {
        let (l, d) = self.piece(self.clamped(tau));
        let p = self.piece_at(l);
        (p.value(d), p.slope(d))
    }

    /// $u(\tau)$ alone (as [`TimeMap::eval`], without the derivative).
    #[inline]
    pub fn value(&self, tau: f64) -> f64 {
        let (l, d) = self.piece(self.clamped(tau));
        self.piece_at(l).value(d)
    }

    /// The time $\tau(u)$ at which the map reaches `u` (clamped to the map's values): the
    /// inverse, exact at the points ($\tau_\ell$ at $u_\ell$) and between them found by
    /// bisection on the piece that holds `u`, which is strictly increasing: 64 halvings
    /// shrink the piece's interval by $2^{-64} \approx 5\cdot10^{-20}$, below f64's resolution
    /// of its times, and the loop stops sooner once the midpoint no longer moves.
    pub fn time_of(&self, u: f64) -> f64 {
        let n = self.times.len();
        let u = within(u, self.values[0], self.values[n - 1]);
        // the piece: the last point whose value is at most u
        let l = self.values.partition_point(|v| *v <= u).clamp(1, n - 1) - 1;
        if self.values[l] == u {
            return self.times[l];
        }
        if self.values[l + 1] == u {
            return self.times[l + 1];
        }
        let (mut lo, mut hi) = (self.times[l], self.times[l + 1]);
        for _ in 0..64 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            let piece = self.piece_at(l);
            if piece.value(mid - piece.start) < u {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// The piece $\ell$ holding `tau` (on $[\tau_\ell, \tau_{\ell+1}]$, by the convention of
    /// [`TimeMap::eval`]) and $u(\tau)$, for a caller that keeps something per piece and has
    /// checked that `tau` lies within [`TimeMap::range`]: the fast path of
    /// [`TimeMap::value`], without its limits (outside the range the end pieces extrapolate,
    /// and $u$ may pass its piece's end values by a rounding error). Each limit on the
    /// critical path cost a tenth of `motion/pose_at_time`.
    #[inline]
    pub fn piece_value(&self, tau: f64) -> (usize, f64) {
        let l = self.lookup.find(&self.times, tau);
        (l, self.raw(l, tau))
    }

    /// Piece `l`'s raw value at `tau`. For [`Form::Linear`] one multiply-add from the
    /// points' own arrays, $u_\ell + m^+_\ell(\tau - \tau_\ell)$: the same number as the
    /// Estrin scheme of the piece's zero higher coefficients (adding zeros changes no bit),
    /// without waiting for $d^2$ and $d^4$, and read from 32 bytes a point instead of the
    /// piece's 64-byte line (`motion/pose_at_time`'s motion has 2000 pieces: their lines
    /// compete with the segments for the cache). The branch is on the map's form, the same
    /// at every call.
    #[inline]
    fn raw(&self, l: usize, tau: f64) -> f64 {
        if self.form == Form::Linear {
            self.values[l] + self.slopes[l][1] * (tau - self.times[l])
        } else {
            let p = &self.pieces[l];
            p.raw(tau - p.start)
        }
    }

    /// [`TimeMap::piece_value`] starting from the piece `hint`, for times that mostly
    /// increase (a batch of sample times): two comparisons when `tau` lies on that piece
    /// ($\tau_\ell < \tau \le \tau_{\ell+1}$, the convention of the lookup), the lookup
    /// otherwise. The same piece and value as [`TimeMap::piece_value`] for every `hint`.
    #[inline]
    pub fn piece_value_from(&self, hint: usize, tau: f64) -> (usize, f64) {
        // the hint's piece, then the next (increasing times step on to it), then the search
        // out of line, so that the two tests inline into the caller's loop
        let on = |l: usize| match (self.times.get(l), self.times.get(l + 1)) {
            (Some(a), Some(b)) => *a < tau && tau <= *b,
            _ => false,
        };
        let l = if on(hint) {
            hint
        } else if on(hint + 1) {
            hint + 1
        } else {
            self.find(tau)
        };
        (l, self.raw(l, tau))
    }

    /// $u'(\tau)$ on piece `l`, for a caller that has the piece from
    /// [`TimeMap::piece_value_from`] or [`TimeMap::piece_value`] (`tau` within the range):
    /// the same number as [`TimeMap::eval`]'s slope there, without looking the piece up
    /// again. `l` past the last piece is the last.
    #[inline]
    pub fn slope_on_piece(&self, l: usize, tau: f64) -> f64 {
        let l = l.min(self.times.len() - 2);
        self.piece_at(l).slope(tau - self.times[l])
    }

    /// The lookup's piece for `tau`, out of line ([`TimeMap::piece_value_from`]'s slow path).
    #[inline(never)]
    fn find(&self, tau: f64) -> usize {
        self.lookup.find(&self.times, tau)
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
        (l, tau - self.times[l])
    }

    /// Piece `l` (`l` below the number of pieces): kept, or for [`Form::Linear`] the line
    /// formed from the points' arrays.
    #[inline]
    fn piece_at(&self, l: usize) -> Piece {
        if self.form == Form::Linear {
            Piece {
                start: self.times[l],
                coeffs: [self.values[l], self.slopes[l][1], 0.0, 0.0, 0.0, 0.0],
                end: self.values[l + 1],
            }
        } else {
            self.pieces[l]
        }
    }
}

/// The two pieces of the quintic through three points' times `t`, values `u` and slopes
/// `m` ([maths (T5)](crate::maths#eq-t5)), or `None` where its derivative is not provably
/// positive: the Bernstein coefficients of $du/d\tau$ on each half must all be positive
/// (a sufficient test; a smooth map passes it).
fn quintic_span(t: [f64; 3], u: [f64; 3], m: [f64; 3]) -> Option<[Piece; 2]> {
    let big_h = t[2] - t[0];
    let s1 = (t[1] - t[0]) / big_h;
    // p(s) = Σ aᵢ sⁱ relative to u₀, s = (τ − τ₀)/H: a₀ = 0, a₁ = H m₀; a₂ … a₅ from
    // p(s₁) = u₁ − u₀, p'(s₁) = H m₁, p(1) = u₂ − u₀, p'(1) = H m₂
    let a1 = big_h * m[0];
    let row = |x: f64, derivative: bool| -> [f64; 4] {
        std::array::from_fn(|c| {
            let i = c as i32 + 2;
            if derivative {
                f64::from(i) * x.powi(i - 1)
            } else {
                x.powi(i)
            }
        })
    };
    let mut a = [
        row(s1, false),
        row(s1, true),
        row(1.0, false),
        row(1.0, true),
    ];
    let mut b = [
        u[1] - u[0] - a1 * s1,
        big_h * m[1] - a1,
        u[2] - u[0] - a1,
        big_h * m[2] - a1,
    ];
    let x = solve4(&mut a, &mut b)?;
    let coeffs = [0.0, a1, x[0], x[1], x[2], x[3]];
    // the derivative on each half, x ∈ [0, 1]: p'(s₀ + w x) for (s₀, w) = (0, s₁), (s₁, 1 − s₁)
    let positive = |s0: f64, w: f64| {
        let shifted = taylor_shift(&coeffs, s0);
        let derivative: [f64; 5] =
            std::array::from_fn(|k| f64::from(k as i32 + 1) * shifted[k + 1] * w.powi(k as i32));
        let bernstein =
            rational_motion_poly::to_bernstein(&rational_motion_poly::Poly::new(derivative));
        bernstein.iter().all(|c| *c > 0.0)
    };
    if !(positive(0.0, s1) && positive(s1, 1.0 - s1)) {
        return None;
    }
    // each piece in powers of τ − τ_start: the coefficients in s (shifted to the piece's
    // start) divided by Hⁱ; its first coefficient the exact value there
    let piece = |s0: f64, start: f64, first: f64, end: f64| {
        let shifted = taylor_shift(&coeffs, s0);
        let mut c: [f64; 6] = std::array::from_fn(|i| shifted[i] / big_h.powi(i as i32));
        c[0] = first;
        Piece {
            start,
            coeffs: c,
            end,
        }
    };
    Some([piece(0.0, t[0], u[0], u[1]), piece(s1, t[1], u[1], u[2])])
}

/// The coefficients of $p(s_0 + x)$ in powers of $x$, for $p = \sum c_i s^i$.
fn taylor_shift(c: &[f64; 6], s0: f64) -> [f64; 6] {
    let mut out = *c;
    // repeated synthetic division (Horner's shift)
    for k in 0..6 {
        for j in (k..5).rev() {
            out[j] += s0 * out[j + 1];
        }
    }
    out
}

/// Solves the 4×4 system `a x = b` by Gaussian elimination with partial pivoting; `None`
/// when it is singular or the solution not finite.
fn solve4(a: &mut [[f64; 4]; 4], b: &mut [f64; 4]) -> Option<[f64; 4]> {
    for col in 0..4 {
        let pivot = (col..4).max_by(|i, j| a[*i][col].abs().total_cmp(&a[*j][col].abs()))?;
        if a[pivot][col] == 0.0 {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        for r in col + 1..4 {
            let f = a[r][col] / a[col][col];
            for c in col..4 {
                a[r][c] -= f * a[col][c];
            }
            b[r] -= f * b[col];
        }
    }
    let mut x = [0.0; 4];
    for r in (0..4).rev() {
        let mut acc = b[r];
        for c in r + 1..4 {
            acc -= a[r][c] * x[c];
        }
        x[r] = acc / a[r][r];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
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
        // `as` saturates: a τ before the first gives 0 (and NaN 0). Through i64: f64 → i64
        // is one conversion and two checks, f64 → usize a dozen instructions (the range
        // above 2⁶³ handled apart), on the path of every `at_time`
        let b = ((tau - self.first) * self.scale) as i64;
        (b.max(0) as usize).min(self.buckets.len() - 1)
    }

    /// The piece $\ell$ with $\tau_\ell < \tau \le \tau_{\ell+1}$ (the first piece at $\tau_0$)
    /// for `tau` within the times.
    #[inline]
    fn find(&self, times: &[f64], tau: f64) -> usize {
        let bucket = &self.buckets[self.bucket(tau)];
        let l = bucket.piece as usize;
        if self.direct {
            // the times are sorted: those before τ come first; past the end the last
            // time, ≥ τ, counts nothing. A τ after the last time (outside the contract)
            // counts it too: held to the last piece (one `min`), so that no caller of
            // `piece_value` can index past the pieces
            (l + bucket
                .next
                .iter()
                .map(|t| usize::from(*t < tau))
                .sum::<usize>())
            .min(times.len() - 2)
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
    fn the_linear_form_is_the_line_through_the_points_and_its_fast_path_its_pieces() {
        let times = vec![0.0, 0.3, 1.0, 1.1, 4.0];
        let values: Vec<f64> = (0..5).map(|i| i as f64).collect();
        // the slopes given are replaced by the secants
        let map = TimeMap::new(times.clone(), values, vec![[1.0, 1.0]; 5], Form::Linear).unwrap();
        for l in 0..4 {
            let secant = 1.0 / (times[l + 1] - times[l]);
            assert_eq!(map.slopes()[l][1], secant);
            assert_eq!(map.slopes()[l + 1][0], secant);
        }
        for j in 0..=400 {
            let tau = 4.0 * j as f64 / 400.0;
            let (l, u) = map.piece_value(tau);
            // the line k + (τ − τ_k)/h_k, to rounding
            let line = l as f64 + (tau - times[l]) / (times[l + 1] - times[l]);
            assert!(
                (u - line).abs() <= 4.0 * f64::EPSILON * line.max(1.0),
                "{tau}"
            );
            // the fast path is the piece's polynomial to the bit, and the inverse returns τ
            let piece = map.pieces().nth(l).unwrap().eval_estrin(tau - times[l]);
            assert_eq!(u.to_bits(), piece.to_bits(), "{tau}");
            assert_eq!(map.eval(tau).1, 1.0 / (times[l + 1] - times[l]));
            assert!((map.time_of(u) - tau).abs() < 1e-15 * 4.0, "{tau}");
        }
    }

    #[test]
    fn times_outside_the_range_give_an_end_piece_not_a_panic() {
        // outside `piece_value`'s contract (a caller's mistake): the end pieces, extrapolated,
        // and NaN's value NaN; never an index past the pieces
        for times in [
            vec![0.0, 0.4, 1.0, 2.5, 2.6],
            vec![0.0, 1e-6, 2e-6, 1.0, 3.0],
        ] {
            for form in [Form::Cubic, Form::Linear] {
                let n = times.len();
                let values: Vec<f64> = (0..n).map(|i| i as f64).collect();
                let map =
                    TimeMap::monotone(times.clone(), values, &[1.0; 5], &[None; 5], form).unwrap();
                let last = times[n - 1];
                for (tau, piece) in [(last + 0.5, n - 2), (last * 10.0, n - 2), (-1.0, 0)] {
                    let (l, u) = map.piece_value(tau);
                    assert_eq!(l, piece, "{tau}");
                    assert!(u.is_finite(), "{tau}");
                    for hint in 0..n - 1 {
                        assert_eq!(map.piece_value_from(hint, tau).0, piece, "{tau} {hint}");
                    }
                }
                let (l, u) = map.piece_value(f64::NAN);
                assert!(l < n - 1 && u.is_nan());
            }
        }
    }

    #[test]
    fn piece_value_from_any_hint_is_piece_value() {
        // clustered and even times, both forms: the hint changes the search, never the result
        for times in [
            vec![0.0, 0.4, 1.0, 2.5, 2.6],
            vec![0.0, 1e-6, 2e-6, 1.0, 3.0],
        ] {
            for form in [Form::Cubic, Form::QuinticSpans, Form::Linear] {
                let n = times.len();
                let values: Vec<f64> = (0..n).map(|i| i as f64).collect();
                let map =
                    TimeMap::monotone(times.clone(), values, &[1.0; 5], &[None; 5], form).unwrap();
                let (a, b) = map.range();
                for j in 0..=400 {
                    let tau = a + (b - a) * j as f64 / 400.0;
                    let at = [tau, times[j % n]];
                    for tau in at {
                        let expected = map.piece_value(tau);
                        // and the slope on that piece is eval's, to the bit
                        let slope = map.slope_on_piece(expected.0, tau);
                        assert_eq!(slope.to_bits(), map.eval(tau).1.to_bits(), "{tau}");
                        for hint in 0..n + 2 {
                            assert_eq!(
                                map.piece_value_from(hint, tau),
                                expected,
                                "{tau} from {hint}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn time_of_inverts_the_map_exactly_at_the_points_and_to_rounding_between() {
        for form in [Form::Cubic, Form::QuinticSpans] {
            let map = TimeMap::monotone(
                vec![0.0, 0.4, 1.0, 2.5, 2.6],
                vec![0.0, 1.0, 2.0, 3.0, 4.0],
                &[1.0; 5],
                &[None; 5],
                form,
            )
            .unwrap();
            for (t, u) in map.times().iter().zip(map.values()) {
                assert_eq!(map.time_of(*u), *t);
            }
            for j in 0..=400 {
                let tau = 2.6 * f64::from(j) / 400.0;
                let back = map.time_of(map.value(tau));
                assert!((back - tau).abs() < 1e-13, "{form:?}: {tau} -> {back}");
            }
            // clamped to the values
            assert_eq!(map.time_of(-1.0), 0.0);
            assert_eq!(map.time_of(9.0), 2.6);
        }
    }

    #[test]
    fn the_map_passes_its_points_with_its_slopes_and_increases() {
        let times = vec![0.0, 0.5, 2.0, 2.2, 4.0];
        let values = vec![0.0, 0.6, 1.0, 1.3, 2.0];
        let ratios = [1.0, 1.0, 1.7, 1.0, 1.0];
        for form in [Form::Cubic, Form::QuinticSpans] {
            let map = TimeMap::monotone(times.clone(), values.clone(), &ratios, &[None; 5], form)
                .unwrap();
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
                assert!(u > last && du > 0.0, "{form:?} at {j}");
                last = u;
            }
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
            Form::Cubic,
        )
        .unwrap();
        assert_eq!(map.slopes()[1], [0.8, 0.8]);
        assert!((map.eval(1.0).1 - 0.8).abs() < 1e-15);
        let e = TimeMap::monotone(
            times,
            values,
            &[1.0; 3],
            &[None, Some(5.0), None],
            Form::Cubic,
        )
        .unwrap_err();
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
            let map = TimeMap::monotone(
                times.clone(),
                values,
                &vec![1.0; n],
                &vec![None; n],
                Form::Cubic,
            )
            .unwrap();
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

    #[test]
    fn quintic_spans_converge_like_h6_and_fall_back_to_cubics() {
        // u(τ) = τ + 0.3 sin τ on [0, 3] with its exact slopes, uneven points
        let u = |t: f64| t + 0.3 * t.sin();
        let du = |t: f64| 1.0 + 0.3 * t.cos();
        let error = |n: usize, form: Form| {
            let times: Vec<f64> = (0..n)
                .map(|l| 3.0 * (l as f64 / (n - 1) as f64).powf(1.2))
                .collect();
            let values = times.iter().map(|t| u(*t)).collect();
            let slopes = times.iter().map(|t| [du(*t); 2]).collect();
            let map = TimeMap::new(times, values, slopes, form).unwrap();
            if form == Form::QuinticSpans {
                assert!(map.quintic_spans().iter().all(|q| *q));
            }
            (0..=3000)
                .map(|j| {
                    let t = 3.0 * f64::from(j) / 3000.0;
                    let (v, dv) = map.eval(t);
                    assert!(dv > 0.0);
                    (v - u(t)).abs()
                })
                .fold(0.0f64, f64::max)
        };
        let (c1, c2) = (error(9, Form::Cubic), error(17, Form::Cubic));
        let (q1, q2) = (error(9, Form::QuinticSpans), error(17, Form::QuinticSpans));
        // halving h: the cubic's error falls 16×, the quintic's 64× (orders 4 and 6)
        let (order_c, order_q) = ((c1 / c2).log2(), (q1 / q2).log2());
        assert!((3.7..4.3).contains(&order_c), "cubic order {order_c}");
        assert!((5.6..6.4).contains(&order_q), "quintic order {order_q}");
        assert!(q1 < 0.1 * c1, "quintic {q1:e}, cubic {c1:e}");
        // a span whose quintic would turn back keeps its two (increasing) cubics
        let times = vec![0.0, 1.0, 2.0];
        let values = vec![0.0, 1.0, 2.0];
        let slopes = vec![[0.1; 2], [2.8; 2], [0.1; 2]];
        let map = TimeMap::new(times, values, slopes, Form::QuinticSpans).unwrap();
        assert_eq!(map.quintic_spans(), &[false]);
        let mut last = -1.0;
        for j in 0..=2000 {
            let (v, dv) = map.eval(2.0 * f64::from(j) / 2000.0);
            assert!(v > last && dv > 0.0, "at {j}");
            last = v;
        }
        // an even number of points has no spans of three
        let e = TimeMap::new(
            vec![0.0, 1.0],
            vec![0.0, 1.0],
            vec![[1.0; 2]; 2],
            Form::QuinticSpans,
        )
        .unwrap_err();
        assert!(e.to_string().contains("odd number"), "{e}");
    }
}

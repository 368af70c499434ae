//! Conversion between the monomial and the Bernstein basis on $\[0, 1\]$, degree
//! elevation, the product of two Bernstein forms, de Casteljau's algorithm (evaluation and
//! splitting) and the rational Bézier curve of degree six (used for the exact rational
//! Bézier form of a motion, [maths §8](crate::maths#bezier)).

use crate::{Coefficient, Poly};
use nalgebra::{Point3, Vector4};

/// Pascal's triangle up to `BINOMIAL_ROWS − 1`, built at compile time (exact in f64).
const BINOMIAL_ROWS: usize = 33;
const BINOMIAL: [[f64; BINOMIAL_ROWS]; BINOMIAL_ROWS] = {
    let mut t = [[0.0; BINOMIAL_ROWS]; BINOMIAL_ROWS];
    let mut n = 0;
    while n < BINOMIAL_ROWS {
        t[n][0] = 1.0;
        let mut k = 1;
        while k <= n {
            t[n][k] = t[n - 1][k - 1] + t[n - 1][k];
            k += 1;
        }
        n += 1;
    }
    t
};

/// $\binom{n}{k}$ as f64: from the table for $n \le 32$, by the product formula beyond.
fn binomial(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    if n < BINOMIAL_ROWS {
        return BINOMIAL[n][k];
    }
    let k = k.min(n - k);
    let mut b = 1.0;
    for i in 0..k {
        b = b * (n - i) as f64 / (i + 1) as f64;
    }
    b.round()
}

/// The matrix $\binom{j}{i}/\binom{n}{i}$ ($i \le j$) of [`to_bernstein`] at degree
/// $n = C - 1 < 32$, evaluated at compile time.
const fn to_bernstein_matrix<const C: usize>() -> [[f64; C]; C] {
    assert!(
        C >= 1 && C <= BINOMIAL_ROWS,
        "to_bernstein supports degrees up to 32"
    );
    let n = C - 1;
    let mut m = [[0.0; C]; C];
    let mut j = 0;
    while j < C {
        let mut i = 0;
        while i <= j {
            m[j][i] = BINOMIAL[j][i] / BINOMIAL[n][i];
            i += 1;
        }
        j += 1;
    }
    m
}

/// The Bernstein coefficients $b_j$ of $p$ on $\[0, 1\]$ at degree $n = C - 1 \le 32$:
/// $p(t) = \sum_j b_j \binom{n}{j} t^j (1-t)^{n-j}$, with
/// $b_j = \sum_{i \le j} \binom{j}{i}\big/\binom{n}{i}\; a_i$ (the matrix is a
/// compile-time constant; larger degrees fail to compile).
pub fn to_bernstein<const C: usize, T: Coefficient>(p: &Poly<C, T>) -> [T; C] {
    let m: &[[f64; C]; C] = &const { to_bernstein_matrix::<C>() };
    let mut b = [T::zero(); C];
    for (j, bj) in b.iter_mut().enumerate() {
        let mut acc = T::zero();
        for i in 0..=j {
            acc = acc + p.coeffs[i] * m[j][i];
        }
        *bj = acc;
    }
    b
}

/// The monomial form of the polynomial with Bernstein coefficients `b` (degree $C - 1$):
/// $a_i = \binom{n}{i} \sum_{j \le i} (-1)^{i-j} \binom{i}{j}\, b_j$.
pub fn from_bernstein<const C: usize, T: Coefficient>(b: &[T; C]) -> Poly<C, T> {
    let n = C.saturating_sub(1);
    let mut p = Poly::<C, T>::zero();
    for (i, ai) in p.coeffs.iter_mut().enumerate() {
        let mut acc = T::zero();
        for (j, bj) in b.iter().enumerate().take(i + 1) {
            let sign = if (i - j) % 2 == 0 { 1.0 } else { -1.0 };
            acc = acc + *bj * (sign * binomial(i, j));
        }
        *ai = acc * binomial(n, i);
    }
    p
}

/// Degree elevation in the Bernstein basis from degree $C - 1$ to degree $R - 1 \ge C - 1$
/// (checked at compile time), one step at a time:
/// $b'_j = \tfrac{j}{n+1} b_{j-1} + \big(1 - \tfrac{j}{n+1}\big) b_j$.
pub fn elevate_bernstein<const C: usize, const R: usize, T: Coefficient>(b: &[T; C]) -> [T; R] {
    const { assert!(R >= C && C > 0, "elevation needs R >= C >= 1") };
    let mut out = [T::zero(); R];
    out[..C].copy_from_slice(b);
    for n in (C - 1)..(R - 1) {
        // elevate the first n + 1 entries from degree n to n + 1, from the top down
        let m = (n + 1) as f64;
        out[n + 1] = out[n];
        for j in (1..=n).rev() {
            let a = j as f64 / m;
            out[j] = out[j - 1] * a + out[j] * (1.0 - a);
        }
    }
    out
}

/// The product of two polynomials in Bernstein form, with the coefficients' product given
/// by `mul`: for $a = \sum_j a_j B^n_j$ and $b = \sum_k b_k B^m_k$ ($n = A - 1$,
/// $m = B - 1$), $\sum_{j,k} \mathrm{mul}(a_j, b_k)\,
/// \tfrac{\binom{n}{j}\binom{m}{k}}{\binom{n+m}{j+k}} B^{n+m}_{j+k}$, from
/// $B^n_j B^m_k = \binom{n}{j}\binom{m}{k}/\binom{n+m}{j+k}\, B^{n+m}_{j+k}$
/// ([maths §8](crate::maths#bezier)). `C` must be $A + B - 1$ (checked at compile time).
/// `mul` may be any bilinear map: a dot product, or the kinematic map's polarisation
/// applied to a point.
pub fn bernstein_product<const A: usize, const B: usize, const C: usize, S, T, U>(
    a: &[S; A],
    b: &[T; B],
    mul: impl Fn(&S, &T) -> U,
) -> [U; C]
where
    U: Coefficient,
{
    const {
        assert!(
            A >= 1 && B >= 1 && C == A + B - 1,
            "the product has degree n + m"
        )
    };
    let (n, m) = (A - 1, B - 1);
    let mut out = [U::zero(); C];
    for (j, aj) in a.iter().enumerate() {
        for (k, bk) in b.iter().enumerate() {
            let f = binomial(n, j) * binomial(m, k) / binomial(n + m, j + k);
            out[j + k] = out[j + k] + mul(aj, bk) * f;
        }
    }
    out
}

/// One level of de Casteljau's algorithm: each point becomes the point at `t` on the
/// segment to its successor (the last one drops out).
fn casteljau_level<T: Coefficient>(points: &mut [T], t: f64) {
    for j in 1..points.len() {
        points[j - 1] = points[j - 1] * (1.0 - t) + points[j] * t;
    }
}

/// The value at `t` of the Bézier curve with control points `b` (de Casteljau's algorithm:
/// convex combinations only, the numerically stable way a CAD system evaluates it).
/// Allocation-free.
pub fn bernstein_point<const N: usize, T: Coefficient>(b: &[T; N], t: f64) -> T {
    let mut work = *b;
    for len in (2..=N).rev() {
        casteljau_level(&mut work[..len], t);
    }
    work.first().copied().unwrap_or_else(T::zero)
}

/// Splits the Bézier curve with control points `b` at `t` (de Casteljau's algorithm): the
/// control points of its pieces on $\[0, t\]$ and $\[t, 1\]$, each reparametrised to
/// $\[0, 1\]$. On homogeneous points it splits a rational curve. Allocation-free.
pub fn bernstein_split<const N: usize, T: Coefficient>(b: &[T; N], t: f64) -> ([T; N], [T; N]) {
    let mut work = *b;
    let mut left = [T::zero(); N];
    let mut right = [T::zero(); N];
    for level in 0..N {
        left[level] = work[0];
        right[N - 1 - level] = work[N - 1 - level];
        casteljau_level(&mut work[..N - level], t);
    }
    (left, right)
}

/// A rational Bézier curve of degree six on $\[0, 1\]$:
/// $p(t) = \dfrac{\sum_j \omega_j P_j B_j^6(t)}{\sum_j \omega_j B_j^6(t)}$.
/// As a NURBS it is one span with the knot vector $(0^7, 1^7)$. The path of a body point
/// over one segment of a rational motion is one, its weights the Bernstein coefficients of
/// $r = |q|^2$ ([maths §8](crate::maths#bezier)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RationalBezier {
    /// Control points $P_0, \dots, P_6$.
    pub control_points: [Point3<f64>; 7],
    /// Weights $\omega_0, \dots, \omega_6$ (positive for a curve a CAD system takes).
    pub weights: [f64; 7],
}

impl RationalBezier {
    /// The curve with these homogeneous control points $(\omega_j P_j, \omega_j)$.
    pub fn from_homogeneous(h: &[Vector4<f64>; 7]) -> Self {
        Self {
            control_points: std::array::from_fn(|j| {
                Point3::new(h[j].x / h[j].w, h[j].y / h[j].w, h[j].z / h[j].w)
            }),
            weights: std::array::from_fn(|j| h[j].w),
        }
    }

    /// The homogeneous control points $(\omega_j P_j, \omega_j)$.
    pub fn homogeneous(&self) -> [Vector4<f64>; 7] {
        std::array::from_fn(|j| {
            let p = self.control_points[j].coords * self.weights[j];
            Vector4::new(p.x, p.y, p.z, self.weights[j])
        })
    }

    /// Evaluates the curve by the rational de Casteljau algorithm (on homogeneous
    /// coordinates, [`bernstein_point`]), the numerically stable way a CAD system would.
    pub fn eval(&self, t: f64) -> Point3<f64> {
        let h = bernstein_point(&self.homogeneous(), t);
        Point3::new(h.x / h.w, h.y / h.w, h.z / h.w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn bernstein_eval<const C: usize>(b: &[f64; C], t: f64) -> f64 {
        let n = C - 1;
        b.iter()
            .enumerate()
            .map(|(j, bj)| bj * binomial(n, j) * t.powi(j as i32) * (1.0 - t).powi((n - j) as i32))
            .sum()
    }

    #[test]
    fn round_trip_and_evaluation() {
        let p = Poly::new([1.0, -3.0, 0.5, 2.0, -1.0, 0.25, 4.0]);
        let b = to_bernstein(&p);
        for t in [0.0, 0.1, 0.5, 0.77, 1.0] {
            assert!((bernstein_eval(&b, t) - p.eval(t)).abs() < 1e-13);
        }
        // End coefficients interpolate.
        assert!((b[0] - p.eval(0.0)).abs() < 1e-15 && (b[6] - p.eval(1.0)).abs() < 1e-13);
        let back = from_bernstein(&b);
        for (x, y) in back.coeffs.iter().zip(&p.coeffs) {
            assert!((x - y).abs() < 1e-12);
        }
    }

    #[test]
    fn binomials_from_the_table_and_beyond() {
        assert_eq!(binomial(6, 3), 20.0);
        assert_eq!(binomial(32, 16), 601_080_390.0);
        assert_eq!(binomial(40, 3), 9880.0);
        assert_eq!(binomial(3, 5), 0.0);
    }

    #[test]
    fn known_bernstein_coefficients() {
        // t = Σ (j/n) B_j^n, so at degree 3 the coefficients of t are (0, 1/3, 2/3, 1).
        let b = to_bernstein(&Poly::new([0.0, 1.0, 0.0, 0.0]));
        let expected = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];
        for (x, y) in b.iter().zip(expected) {
            assert!((x - y).abs() < 1e-15);
        }
    }

    #[test]
    fn elevation_preserves_the_polynomial() {
        let p = Poly::new([0.3, 1.0, -2.0, 0.5]);
        let b = to_bernstein(&p);
        let e: [f64; 7] = elevate_bernstein(&b);
        for t in [0.0, 0.25, 0.6, 1.0] {
            assert!((bernstein_eval(&e, t) - p.eval(t)).abs() < 1e-14);
        }
        // and agrees with converting the widened polynomial directly
        let direct = to_bernstein(&p.widen::<7>());
        for (x, y) in e.iter().zip(direct) {
            assert!((x - y).abs() < 1e-14);
        }
        // vector coefficients go through the same code
        let v = Poly::new([Vector3::new(1.0, 0.0, 2.0), Vector3::new(0.0, 1.0, -1.0)]);
        let ev: [Vector3<f64>; 3] = elevate_bernstein(&to_bernstein(&v));
        assert!((ev[1] - Vector3::new(1.0, 0.5, 1.5)).norm() < 1e-15);
    }

    #[test]
    fn products_splits_and_points_agree_with_the_monomial_form() {
        let a = Poly::new([0.5, -1.0, 2.0, 0.25]);
        let b = Poly::new([1.0, 0.3, -0.7, 0.0]);
        let ab: [f64; 7] = bernstein_product(&to_bernstein(&a), &to_bernstein(&b), |x, y| x * y);
        let split_at = 0.3;
        let (left, right) = bernstein_split(&ab, split_at);
        for t in [0.0, 0.2, 0.5, 0.91, 1.0] {
            let exact = a.eval(t) * b.eval(t);
            assert!((bernstein_eval(&ab, t) - exact).abs() < 1e-14, "t = {t}");
            assert!((bernstein_point(&ab, t) - exact).abs() < 1e-14, "t = {t}");
            // the halves are the same polynomial on [0, 0.3] and [0.3, 1]
            let (l, r) = (left, right);
            let on_left = a.eval(split_at * t) * b.eval(split_at * t);
            let s = split_at + (1.0 - split_at) * t;
            let on_right = a.eval(s) * b.eval(s);
            assert!((bernstein_point(&l, t) - on_left).abs() < 1e-14, "t = {t}");
            assert!((bernstein_point(&r, t) - on_right).abs() < 1e-14, "t = {t}");
        }
        assert_eq!(left[6], right[0]);
    }

    #[test]
    fn a_rational_bezier_with_equal_weights_is_its_polynomial_curve() {
        let control_points: [Point3<f64>; 7] =
            std::array::from_fn(|j| Point3::new(j as f64, (j * j) as f64, 1.0 - j as f64));
        let flat = RationalBezier {
            control_points,
            weights: [2.0; 7],
        };
        // x(t) = Σ j B_j^6 = 6t, y = Σ j² B_j^6 = 6t + 30t², z = 1 − 6t
        for t in [0.0, 0.4, 1.0] {
            let p = flat.eval(t);
            let expected = Point3::new(6.0 * t, 6.0 * t + 30.0 * t * t, 1.0 - 6.0 * t);
            assert!((p - expected).norm() < 1e-13, "t = {t}: {p}");
        }
        let round_trip = RationalBezier::from_homogeneous(&flat.homogeneous());
        assert_eq!(round_trip, flat);
    }
}

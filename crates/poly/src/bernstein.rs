//! Conversion between the monomial and the Bernstein basis on $\[0, 1\]$, and degree
//! elevation (used for the exact rational Bézier form of a motion).

use crate::{Coefficient, Poly};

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
}

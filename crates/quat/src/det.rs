//! Determinants of four quaternions as the columns of a 4×4 matrix
//! ([maths, determinants](crate::maths#determinants)).
//!
//! The closed form [(3)–(5)](crate::maths#eq-3) is a quotient of such determinants, and when the data
//! positions are close the determinants are tiny differences of large terms. A
//! straightforward evaluation then loses about $\log_{10}(\prod_j |a_j| / |\det|)$ digits.
//! [`ColumnMinors`] evaluates all determinants of a set of columns by a Laplace expansion
//! along rows $(0,1)\,|\,(2,3)$: the $2\times2$ minors of every pair of columns are formed
//! once and every determinant is then a six-term sum. With [`Accurate`] arithmetic the
//! minors and the sums are carried in double-double (about 106 bits, error-free products by
//! Dekker's splitting), so the result is correct to a few units in the last place unless
//! the cancellation exceeds $10^{-16}$ relative, far below what f64 data can resolve.

use nalgebra::Quaternion;
use rational_motion_poly::{DoubleDouble, PreSplit};

/// Arithmetic in which [`ColumnMinors`] forms its minors and expansions: [`Fast`] (plain
/// f64) or [`Accurate`] (double-double). Sealed: these two are the choices.
pub trait MinorArithmetic: sealed::Sealed {
    /// A $2\times2$ minor.
    type Minor: Copy + std::fmt::Debug;
    /// A running sum of products of minors.
    type Sum: Copy + std::fmt::Debug;
    /// The minor $a d - b c$.
    fn cross(a: f64, d: f64, b: f64, c: f64) -> Self::Minor;
    /// `acc + sign·x·y`.
    fn mul_acc(acc: Self::Sum, sign: f64, x: Self::Minor, y: Self::Minor) -> Self::Sum;
    /// The minor of a pair of columns that is never formed (the diagonal of the table).
    fn no_minor() -> Self::Minor;
    /// The empty sum.
    fn zero() -> Self::Sum;
    /// The sum rounded to f64.
    fn to_f64(x: Self::Sum) -> f64;
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for super::Fast {}
    impl Sealed for super::Accurate {}
}

/// Plain f64 arithmetic: fastest, absolute error a few ulps of $\prod_j |a_j|$.
#[derive(Debug, Clone, Copy)]
pub enum Fast {}

/// Double-double arithmetic: minors and expansion with absolute error about
/// $2^{-104}$ of the terms, so a determinant $10^{-k}$ below its column norms keeps about
/// $31 - k$ digits. Each minor enters several products, so it is split once
/// ([`PreSplit`]).
#[derive(Debug, Clone, Copy)]
pub enum Accurate {}

impl MinorArithmetic for Fast {
    type Minor = f64;
    type Sum = f64;
    #[inline]
    fn cross(a: f64, d: f64, b: f64, c: f64) -> f64 {
        a * d - b * c
    }
    #[inline]
    fn mul_acc(acc: f64, sign: f64, x: f64, y: f64) -> f64 {
        acc + sign * (x * y)
    }
    #[inline]
    fn no_minor() -> f64 {
        0.0
    }
    #[inline]
    fn zero() -> f64 {
        0.0
    }
    #[inline]
    fn to_f64(x: f64) -> f64 {
        x
    }
}

impl MinorArithmetic for Accurate {
    type Minor = PreSplit;
    type Sum = DoubleDouble;
    #[inline]
    fn cross(a: f64, d: f64, b: f64, c: f64) -> PreSplit {
        PreSplit::new(DoubleDouble::cross(a, d, b, c))
    }
    #[inline]
    fn mul_acc(acc: DoubleDouble, sign: f64, x: PreSplit, y: PreSplit) -> DoubleDouble {
        let p = x.mul(&y);
        acc.sloppy_add(if sign < 0.0 { -p } else { p })
    }
    #[inline]
    fn no_minor() -> PreSplit {
        PreSplit::default()
    }
    #[inline]
    fn zero() -> DoubleDouble {
        DoubleDouble::default()
    }
    #[inline]
    fn to_f64(x: DoubleDouble) -> f64 {
        x.to_f64()
    }
}

/// The $2\times2$ minors of rows (0, 1) and of rows (2, 3) for every pair of `K` quaternion
/// columns; any $4\times4$ determinant of four of the columns follows with six products.
///
/// Rows are the quaternion components in nalgebra's scalar-first order $(w, i, j, k)$.
#[derive(Debug, Clone)]
pub struct ColumnMinors<const K: usize, A: MinorArithmetic = Fast> {
    top: [[A::Minor; K]; K],
    bottom: [[A::Minor; K]; K],
}

impl<const K: usize, A: MinorArithmetic> ColumnMinors<K, A> {
    /// Forms the minors of `columns`.
    pub fn new(columns: &[Quaternion<f64>; K]) -> Self {
        let mut top = [[A::no_minor(); K]; K];
        let mut bottom = [[A::no_minor(); K]; K];
        for a in 0..K {
            for b in (a + 1)..K {
                let (x, y) = (&columns[a], &columns[b]);
                top[a][b] = A::cross(x.w, y.i, x.i, y.w);
                bottom[a][b] = A::cross(x.j, y.k, x.k, y.j);
            }
        }
        Self { top, bottom }
    }

    /// The determinant of the $4\times4$ matrix whose columns are the columns `c`
    /// (indices into the list given to [`ColumnMinors::new`], in this order; they must be
    /// strictly increasing, otherwise the result is 0 or has the wrong sign).
    ///
    /// Laplace expansion along rows (0, 1): with columns $c_0 < c_1 < c_2 < c_3$,
    /// $\det = t_{01}b_{23} - t_{02}b_{13} + t_{03}b_{12} + t_{12}b_{03} - t_{13}b_{02} + t_{23}b_{01}$.
    #[inline(always)]
    pub fn det(&self, c: [usize; 4]) -> f64 {
        let t = |x: usize, y: usize| self.top[c[x]][c[y]];
        let b = |x: usize, y: usize| self.bottom[c[x]][c[y]];
        let mut acc = A::zero();
        acc = A::mul_acc(acc, 1.0, t(0, 1), b(2, 3));
        acc = A::mul_acc(acc, -1.0, t(0, 2), b(1, 3));
        acc = A::mul_acc(acc, 1.0, t(0, 3), b(1, 2));
        acc = A::mul_acc(acc, 1.0, t(1, 2), b(0, 3));
        acc = A::mul_acc(acc, -1.0, t(1, 3), b(0, 2));
        acc = A::mul_acc(acc, 1.0, t(2, 3), b(0, 1));
        A::to_f64(acc)
    }
}

/// $\det(a, b, c, d)$ with the quaternions as the columns of a $4\times4$ matrix, in f64.
pub fn det4(
    a: &Quaternion<f64>,
    b: &Quaternion<f64>,
    c: &Quaternion<f64>,
    d: &Quaternion<f64>,
) -> f64 {
    ColumnMinors::<4, Fast>::new(&[*a, *b, *c, *d]).det([0, 1, 2, 3])
}

/// [`det4`] carried in double-double: accurate to a few ulps of the result even when it is
/// many orders of magnitude below the product of the column norms.
pub fn det4_accurate(
    a: &Quaternion<f64>,
    b: &Quaternion<f64>,
    c: &Quaternion<f64>,
    d: &Quaternion<f64>,
) -> f64 {
    ColumnMinors::<4, Accurate>::new(&[*a, *b, *c, *d]).det([0, 1, 2, 3])
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix4;
    use rand::rngs::StdRng;
    use rand::{RngExt, SeedableRng};

    fn random_q(rng: &mut StdRng) -> Quaternion<f64> {
        Quaternion::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        )
    }

    fn matrix(cols: &[Quaternion<f64>; 4]) -> Matrix4<f64> {
        Matrix4::from_fn(|r, c| cols[c].coords[[3, 0, 1, 2][r]])
    }

    #[test]
    fn matches_nalgebra_determinant() {
        let mut rng = StdRng::seed_from_u64(20);
        for _ in 0..200 {
            let cols = [
                random_q(&mut rng),
                random_q(&mut rng),
                random_q(&mut rng),
                random_q(&mut rng),
            ];
            let reference = matrix(&cols).determinant();
            let fast = det4(&cols[0], &cols[1], &cols[2], &cols[3]);
            let accurate = det4_accurate(&cols[0], &cols[1], &cols[2], &cols[3]);
            assert!((fast - reference).abs() < 1e-14, "{fast} vs {reference}");
            assert!((accurate - reference).abs() < 1e-14);
        }
    }

    #[test]
    fn known_values_and_sign() {
        let e = [
            Quaternion::new(1.0, 0.0, 0.0, 0.0),
            Quaternion::new(0.0, 1.0, 0.0, 0.0),
            Quaternion::new(0.0, 0.0, 1.0, 0.0),
            Quaternion::new(0.0, 0.0, 0.0, 1.0),
        ];
        assert_eq!(det4(&e[0], &e[1], &e[2], &e[3]), 1.0);
        assert_eq!(det4(&e[1], &e[0], &e[2], &e[3]), -1.0);
        assert_eq!(det4(&e[0], &e[0], &e[2], &e[3]), 0.0);
        let s = Quaternion::new(2.0, 0.0, 0.0, 0.0);
        assert_eq!(det4_accurate(&s, &e[1], &e[2], &(e[3] * 3.0)), 6.0);
    }

    /// The determinant of a 4×4 integer matrix, exactly (cofactor expansion in i64).
    fn det_exact(m: [[i64; 4]; 4]) -> i64 {
        let minor3 = |r: [usize; 3], c: [usize; 3]| -> i64 {
            m[r[0]][c[0]] * (m[r[1]][c[1]] * m[r[2]][c[2]] - m[r[1]][c[2]] * m[r[2]][c[1]])
                - m[r[0]][c[1]] * (m[r[1]][c[0]] * m[r[2]][c[2]] - m[r[1]][c[2]] * m[r[2]][c[0]])
                + m[r[0]][c[2]] * (m[r[1]][c[0]] * m[r[2]][c[1]] - m[r[1]][c[1]] * m[r[2]][c[0]])
        };
        (0..4)
            .map(|c| {
                let cols: Vec<usize> = (0..4).filter(|&k| k != c).collect();
                let sign = if c % 2 == 0 { 1 } else { -1 };
                sign * m[0][c] * minor3([1, 2, 3], [cols[0], cols[1], cols[2]])
            })
            .sum()
    }

    #[test]
    fn accurate_survives_cancellation() {
        // Columns a, a + h b, a + 2h b + h² c, d have det = h³ det(a, b, c, d) exactly
        // (subtract columns). With entries multiples of 1/16, 16⁴ det(a, b, c, d) is an
        // integer, computed exactly here: an independent reference.
        let a = Quaternion::new(0.5, 0.25, -0.375, 0.75);
        let b = Quaternion::new(0.125, -0.5, 0.25, 0.0625);
        let c = Quaternion::new(-0.25, 0.5, 0.125, 0.375);
        let d = Quaternion::new(0.0625, 0.125, 0.5, -0.25);
        let int = |q: &Quaternion<f64>| [q.w, q.i, q.j, q.k].map(|x| (x * 16.0) as i64);
        let cols = [int(&a), int(&b), int(&c), int(&d)];
        let m: [[i64; 4]; 4] = std::array::from_fn(|r| std::array::from_fn(|k| cols[k][r]));
        let exact_unit = det_exact(m) as f64 / 16f64.powi(4);
        assert!(exact_unit != 0.0);
        assert_eq!(det4_accurate(&a, &b, &c, &d), exact_unit);
        for k in [10, 15, 20] {
            let h = 2f64.powi(-k);
            let c1 = a + b * h;
            let c2 = a + b * (2.0 * h) + c * (h * h);
            // These columns are exact in f64 (dyadic entries with few bits).
            let exact = exact_unit * h * h * h;
            let acc = det4_accurate(&a, &c1, &c2, &d);
            let fast = det4(&a, &c1, &c2, &d);
            assert!(
                ((acc - exact) / exact).abs() < 1e-15,
                "k = {k}: {acc} vs {exact}"
            );
            if k == 20 {
                // Plain f64 has lost most digits at this cancellation (≈ 1e-18 relative).
                assert!(((fast - exact) / exact).abs() > 1e-6);
            }
        }
    }
}

//! Determinants of four quaternions as the columns of a 4×4 matrix.
//!
//! The closed form of SPEC (3)–(5) is a quotient of such determinants, and when the data
//! positions are close the determinants are tiny differences of large terms. A
//! straightforward evaluation then loses about $\log_{10}(\prod_j |a_j| / |\det|)$ digits.
//! [`ColumnMinors`] evaluates all determinants of a set of columns by a Laplace expansion
//! along rows $(0,1)\,|\,(2,3)$: the $2\times2$ minors of every pair of columns are formed
//! once and every determinant is then a six-term sum. With [`Accurate`] arithmetic the
//! minors and the sums are carried in double-double (about 106 bits, error-free products by
//! Dekker's splitting), so the result is correct to a few units in the last place unless
//! the cancellation exceeds $10^{-16}$ relative, far below what f64 data can resolve.

use nalgebra::Quaternion;

/// A number carried as an unevaluated sum `hi + lo` with `|lo| ≤ ulp(hi)/2` (double-double).
///
/// Only what determinants need: sums, differences and products, after Dekker (1971),
/// *A floating-point technique for extending the available precision*, and Knuth's TwoSum.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DoubleDouble {
    /// Leading part.
    pub hi: f64,
    /// Trailing part.
    pub lo: f64,
}

/// Veltkamp's splitting constant $2^{27}+1$.
const SPLITTER: f64 = 134_217_729.0;

fn split(a: f64) -> (f64, f64) {
    let c = SPLITTER * a;
    let hi = c - (c - a);
    (hi, a - hi)
}

fn two_sum(a: f64, b: f64) -> DoubleDouble {
    let s = a + b;
    let bb = s - a;
    DoubleDouble {
        hi: s,
        lo: (a - (s - bb)) + (b - bb),
    }
}

fn fast_two_sum(a: f64, b: f64) -> DoubleDouble {
    let s = a + b;
    DoubleDouble {
        hi: s,
        lo: b - (s - a),
    }
}

fn two_prod(a: f64, b: f64) -> DoubleDouble {
    two_prod_split(a, split(a), b, split(b))
}

/// Dekker's exact product of `a` and `b`, given their splits `(ah, al)`, `(bh, bl)`.
#[inline]
fn two_prod_split(a: f64, (ah, al): (f64, f64), b: f64, (bh, bl): (f64, f64)) -> DoubleDouble {
    let p = a * b;
    DoubleDouble {
        hi: p,
        lo: ((ah * bh - p) + ah * bl + al * bh) + al * bl,
    }
}

/// The double-double product of `a` and `b`, given the splits of their leading parts.
#[inline]
fn mul_split(a: DoubleDouble, sa: (f64, f64), b: DoubleDouble, sb: (f64, f64)) -> DoubleDouble {
    let p = two_prod_split(a.hi, sa, b.hi, sb);
    fast_two_sum(p.hi, p.lo + (a.hi * b.lo + a.lo * b.hi))
}

impl DoubleDouble {
    /// The exact value of `x`.
    pub fn from_f64(x: f64) -> Self {
        Self { hi: x, lo: 0.0 }
    }

    /// The nearest f64.
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    /// The exact difference `a·d − b·c` of two products of f64 (rounded to double-double,
    /// absolute error a few $2^{-106}(|ad| + |bc|)$).
    pub fn cross(a: f64, d: f64, b: f64, c: f64) -> Self {
        two_prod(a, d).sloppy_add(-two_prod(b, c))
    }

    /// A sum whose *absolute* error is a few $2^{-106}(|a| + |b|)$ (Dekker's add: one
    /// TwoSum of the leading parts). Under cancellation its error relative to the result
    /// is larger than that of `+`, but for determinants it is the absolute error that
    /// matters, and this costs half as much.
    pub fn sloppy_add(self, o: Self) -> Self {
        let s = two_sum(self.hi, o.hi);
        fast_two_sum(s.hi, s.lo + self.lo + o.lo)
    }
}

impl std::ops::Add for DoubleDouble {
    type Output = Self;
    /// Sum, accurate to about $2^{-104}$ relative of the larger operand.
    fn add(self, o: Self) -> Self {
        let s = two_sum(self.hi, o.hi);
        let t = two_sum(self.lo, o.lo);
        let v = fast_two_sum(s.hi, s.lo + t.hi);
        fast_two_sum(v.hi, v.lo + t.lo)
    }
}

impl std::ops::Neg for DoubleDouble {
    type Output = Self;
    fn neg(self) -> Self {
        Self {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl std::ops::Sub for DoubleDouble {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        self + (-o)
    }
}

impl std::ops::Mul for DoubleDouble {
    type Output = Self;
    /// Product, accurate to about $2^{-104}$ relative.
    fn mul(self, o: Self) -> Self {
        mul_split(self, split(self.hi), o, split(o.hi))
    }
}

impl std::ops::Div for DoubleDouble {
    type Output = Self;
    /// Quotient, accurate to about $2^{-104}$ relative (long division with one correction).
    fn div(self, o: Self) -> Self {
        let q1 = self.hi / o.hi;
        let r = self - o * Self::from_f64(q1);
        let q2 = r.hi / o.hi;
        let r = r - o * Self::from_f64(q2);
        let q3 = r.hi / o.hi;
        fast_two_sum(q1, q2) + Self::from_f64(q3)
    }
}

/// Arithmetic in which [`ColumnMinors`] forms its minors and expansions: [`Fast`] (plain
/// f64) or [`Accurate`] (double-double).
pub trait MinorArithmetic: sealed::Sealed {
    /// The number type.
    type Value: Copy + std::fmt::Debug;
    /// `a·d − b·c`.
    fn cross(a: f64, d: f64, b: f64, c: f64) -> Self::Value;
    /// `x·y + z` style accumulation: `acc + sign·x·y`.
    fn mul_acc(acc: Self::Value, sign: f64, x: Self::Value, y: Self::Value) -> Self::Value;
    /// Zero.
    fn zero() -> Self::Value;
    /// Rounds to f64.
    fn to_f64(x: Self::Value) -> f64;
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
/// $31 - k$ digits.
#[derive(Debug, Clone, Copy)]
pub enum Accurate {}

impl MinorArithmetic for Fast {
    type Value = f64;
    #[inline]
    fn cross(a: f64, d: f64, b: f64, c: f64) -> f64 {
        a * d - b * c
    }
    #[inline]
    fn mul_acc(acc: f64, sign: f64, x: f64, y: f64) -> f64 {
        acc + sign * (x * y)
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

/// A double-double minor with its leading part pre-split (Veltkamp), so that the
/// products of the Laplace expansion, which use each minor several times, split it once.
#[derive(Debug, Clone, Copy, Default)]
pub struct SplitDoubleDouble {
    value: DoubleDouble,
    /// `split(value.hi)`.
    hi_split: (f64, f64),
}

impl SplitDoubleDouble {
    fn new(value: DoubleDouble) -> Self {
        Self {
            value,
            hi_split: split(value.hi),
        }
    }

    /// The product, as `DoubleDouble * DoubleDouble` but with the splits at hand.
    #[inline]
    fn mul(&self, o: &Self) -> DoubleDouble {
        mul_split(self.value, self.hi_split, o.value, o.hi_split)
    }
}

impl MinorArithmetic for Accurate {
    type Value = SplitDoubleDouble;
    #[inline]
    fn cross(a: f64, d: f64, b: f64, c: f64) -> SplitDoubleDouble {
        SplitDoubleDouble::new(DoubleDouble::cross(a, d, b, c))
    }
    #[inline]
    fn mul_acc(
        acc: SplitDoubleDouble,
        sign: f64,
        x: SplitDoubleDouble,
        y: SplitDoubleDouble,
    ) -> SplitDoubleDouble {
        let p = x.mul(&y);
        SplitDoubleDouble {
            value: acc.value.sloppy_add(if sign < 0.0 { -p } else { p }),
            ..acc
        }
    }
    #[inline]
    fn zero() -> SplitDoubleDouble {
        SplitDoubleDouble::default()
    }
    #[inline]
    fn to_f64(x: SplitDoubleDouble) -> f64 {
        x.value.to_f64()
    }
}

/// The $2\times2$ minors of rows (0, 1) and of rows (2, 3) for every pair of `K` quaternion
/// columns; any $4\times4$ determinant of four of the columns follows with six products.
///
/// Rows are the quaternion components in nalgebra's scalar-first order $(w, i, j, k)$.
#[derive(Debug, Clone)]
pub struct ColumnMinors<const K: usize, A: MinorArithmetic = Fast> {
    top: [[A::Value; K]; K],
    bottom: [[A::Value; K]; K],
}

impl<const K: usize, A: MinorArithmetic> ColumnMinors<K, A> {
    /// Forms the minors of `columns`.
    pub fn new(columns: &[Quaternion<f64>; K]) -> Self {
        let mut top = [[A::zero(); K]; K];
        let mut bottom = [[A::zero(); K]; K];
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

    #[test]
    fn accurate_survives_cancellation() {
        // Columns a, a + h b, a + 2h b + h² c, d: the determinant is h³ det(a, b, c, d)·…
        // computed exactly from an integer lattice scaled by powers of two, so the exact
        // answer is known: det(a, a+hb, a+2hb+h²c, d) = h³ det(a, b, c, d).
        let a = Quaternion::new(0.5, 0.25, -0.375, 0.75);
        let b = Quaternion::new(0.125, -0.5, 0.25, 0.0625);
        let c = Quaternion::new(-0.25, 0.5, 0.125, 0.375);
        let d = Quaternion::new(0.0625, 0.125, 0.5, -0.25);
        let exact_unit = det4_accurate(&a, &b, &c, &d);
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

    #[test]
    fn double_double_products_are_exact() {
        let a = 1.0 + 2f64.powi(-30);
        let b = 1.0 - 2f64.powi(-30);
        // a·b = 1 − 2⁻⁶⁰ exactly, which f64 rounds to 1.
        let p = DoubleDouble::from_f64(a) * DoubleDouble::from_f64(b);
        assert_eq!(p.hi, 1.0);
        assert_eq!(p.lo, -(2f64.powi(-60)));
        let x = DoubleDouble::cross(a, a, b, b);
        assert_eq!(x.to_f64(), 4.0 * 2f64.powi(-30));
        // 1/3 to double-double precision: 3·(1/3) − 1 vanishes to ~1e-32.
        let third = DoubleDouble::from_f64(1.0) / DoubleDouble::from_f64(3.0);
        let back = third * DoubleDouble::from_f64(3.0) - DoubleDouble::from_f64(1.0);
        assert!(back.to_f64().abs() < 1e-31, "{back:?}");
        assert!(third.hi == 1.0 / 3.0 && third.lo != 0.0);
    }
}

//! Double-double arithmetic: a number carried as an unevaluated sum of two f64.
//!
//! The project's one home for extended precision. The determinants of the spherical
//! closed form ([maths (3)–(5)](crate::maths#eq-3)) are tiny differences of large terms when
//! data positions are close, and the Gauss–Legendre nodes need one more polish than f64
//! Newton gives; both use this type. Only what they need is here: sums, differences,
//! products and one quotient, after Dekker (1971), *A floating-point technique for
//! extending the available precision*, Numer. Math. 18, and Knuth's TwoSum.

/// A number $x = \mathrm{hi} + \mathrm{lo}$ with $|\mathrm{lo}| \le \tfrac12\,\mathrm{ulp}(\mathrm{hi})$
/// (about 106 significant bits).
///
/// The invariant is kept by every operation, so the fields are private: build one with
/// [`DoubleDouble::from_f64`] or from an exact operation ([`DoubleDouble::product`],
/// [`DoubleDouble::cross`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DoubleDouble {
    hi: f64,
    lo: f64,
}

/// Veltkamp's splitting constant $2^{27}+1$: `split` cuts an f64 into two halves of 26
/// significant bits whose pairwise products are exact.
const SPLITTER: f64 = 134_217_729.0;

#[inline]
fn split(a: f64) -> (f64, f64) {
    let c = SPLITTER * a;
    let hi = c - (c - a);
    (hi, a - hi)
}

/// Knuth's TwoSum: `s + e = a + b` exactly.
#[inline]
fn two_sum(a: f64, b: f64) -> DoubleDouble {
    let s = a + b;
    let bb = s - a;
    DoubleDouble {
        hi: s,
        lo: (a - (s - bb)) + (b - bb),
    }
}

/// Dekker's Fast2Sum, exact when $|a| \ge |b|$.
#[inline]
fn fast_two_sum(a: f64, b: f64) -> DoubleDouble {
    let s = a + b;
    DoubleDouble {
        hi: s,
        lo: b - (s - a),
    }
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
    #[inline]
    pub const fn from_f64(x: f64) -> Self {
        Self { hi: x, lo: 0.0 }
    }

    /// The nearest f64 (the leading part: `lo` is below half an ulp of it).
    #[inline]
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    /// The leading part.
    #[inline]
    pub fn hi(self) -> f64 {
        self.hi
    }

    /// The trailing part, $|\mathrm{lo}| \le \tfrac12\,\mathrm{ulp}(\mathrm{hi})$.
    #[inline]
    pub fn lo(self) -> f64 {
        self.lo
    }

    /// The exact product $a\,b$ of two f64.
    #[inline]
    pub fn product(a: f64, b: f64) -> Self {
        two_prod_split(a, split(a), b, split(b))
    }

    /// The difference $a\,d - b\,c$ of two exact products (rounded to double-double:
    /// absolute error a few $2^{-106}(|ad| + |bc|)$), a $2\times2$ determinant.
    #[inline]
    pub fn cross(a: f64, d: f64, b: f64, c: f64) -> Self {
        Self::product(a, d).sloppy_add(-Self::product(b, c))
    }

    /// A sum whose *absolute* error is a few $2^{-106}(|a| + |b|)$ (Dekker's add: one
    /// TwoSum of the leading parts). Under cancellation its error relative to the result
    /// is larger than that of `+`, but for determinants it is the absolute error that
    /// matters, and this costs half as much.
    #[inline]
    #[must_use]
    pub fn sloppy_add(self, o: Self) -> Self {
        let s = two_sum(self.hi, o.hi);
        fast_two_sum(s.hi, s.lo + self.lo + o.lo)
    }
}

impl std::ops::Add for DoubleDouble {
    type Output = Self;
    /// Sum, accurate to about $2^{-104}$ relative of the larger operand.
    #[inline]
    fn add(self, o: Self) -> Self {
        let s = two_sum(self.hi, o.hi);
        let t = two_sum(self.lo, o.lo);
        let v = fast_two_sum(s.hi, s.lo + t.hi);
        fast_two_sum(v.hi, v.lo + t.lo)
    }
}

impl std::ops::Neg for DoubleDouble {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl std::ops::Sub for DoubleDouble {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        self + (-o)
    }
}

impl std::ops::Mul for DoubleDouble {
    type Output = Self;
    /// Product, accurate to about $2^{-104}$ relative.
    #[inline]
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

/// A double-double with its leading part pre-split (Veltkamp): for a value that enters
/// several products, such as a $2\times2$ minor of a Laplace expansion, the split is made
/// once instead of once per product.
#[derive(Debug, Clone, Copy, Default)]
pub struct PreSplit {
    value: DoubleDouble,
    /// `split(value.hi)`.
    hi_split: (f64, f64),
}

impl PreSplit {
    /// Splits `value` for repeated products.
    #[inline]
    pub fn new(value: DoubleDouble) -> Self {
        Self {
            value,
            hi_split: split(value.hi),
        }
    }

    /// The value.
    #[inline]
    pub fn value(&self) -> DoubleDouble {
        self.value
    }

    /// The product, as `DoubleDouble * DoubleDouble` but with both splits at hand.
    #[inline]
    pub fn mul(&self, o: &Self) -> DoubleDouble {
        mul_split(self.value, self.hi_split, o.value, o.hi_split)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_and_crosses_are_exact() {
        let a = 1.0 + 2f64.powi(-30);
        let b = 1.0 - 2f64.powi(-30);
        // a·b = 1 − 2⁻⁶⁰ exactly, which f64 rounds to 1.
        let p = DoubleDouble::from_f64(a) * DoubleDouble::from_f64(b);
        assert_eq!(p.hi(), 1.0);
        assert_eq!(p.lo(), -(2f64.powi(-60)));
        assert_eq!(DoubleDouble::product(a, b), p);
        let x = DoubleDouble::cross(a, a, b, b);
        assert_eq!(x.to_f64(), 4.0 * 2f64.powi(-30));
        // the pre-split product is the same product
        let (pa, pb) = (PreSplit::new(p), PreSplit::new(x));
        assert_eq!(pa.mul(&pb), p * x);
        assert_eq!(pa.value(), p);
    }

    #[test]
    fn quotient_to_double_double_precision() {
        // 1/3 to double-double precision: 3·(1/3) − 1 vanishes to ~1e-32.
        let third = DoubleDouble::from_f64(1.0) / DoubleDouble::from_f64(3.0);
        let back = third * DoubleDouble::from_f64(3.0) - DoubleDouble::from_f64(1.0);
        assert!(back.to_f64().abs() < 1e-31, "{back:?}");
        assert!(third.hi() == 1.0 / 3.0 && third.lo() != 0.0);
        // the trailing part stays below half an ulp of the leading one
        assert!(third.lo().abs() <= 0.5 * f64::EPSILON * third.hi().abs());
    }

    #[test]
    fn sums_keep_what_f64_loses() {
        let big = DoubleDouble::from_f64(1e16);
        let one = DoubleDouble::from_f64(1.0);
        let s = big + one;
        assert_eq!(s.hi(), 1e16);
        assert_eq!(s.lo(), 1.0);
        assert_eq!((s - big).to_f64(), 1.0);
        assert_eq!(big.sloppy_add(one).lo(), 1.0);
    }
}

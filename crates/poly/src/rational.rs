//! Rational curves $c = w/r$ with a scalar polynomial denominator, and the quotient rule
//! that differentiates them.
//!
//! The centre of a rational motion is $c = w/r$ with $r = |q|^2$
//! ([maths §5](crate::maths#translational-part)), and the energy (8), the integrals of (10)
//! and (11) and the motion's evaluation all need $c'$ and $c''$. They are formed here, once:
//!
//! $$ c = \frac{w}{r},\qquad c' = \frac{w' - a\,w}{r},\qquad
//!    c'' = \frac{w'' - 2a\,w' + b\,w}{r},\qquad a = \frac{r'}{r},\quad
//!    b = \frac{2r'^2/r - r''}{r}. $$

use crate::{Coefficient, Poly, Powers};

/// The quotient rule at one point: the factors that turn the value and first two
/// derivatives of a numerator into those of numerator / $r$, for a fixed denominator
/// $r$ with value and derivatives $(r, r', r'')$ (see the module docs).
///
/// Made once per point and applied to as many numerators as share the denominator (the
/// basis functions of the energy integrals share one $r$).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quotient {
    /// $1/r$.
    inv: f64,
    /// $r'/r$.
    a: f64,
    /// $(2r'^2/r - r'')/r$.
    b: f64,
}

impl Quotient {
    /// The factors for a denominator with value and derivatives `[r, r', r'']` ($r \ne 0$).
    #[inline]
    pub fn new([r0, r1, r2]: [f64; 3]) -> Self {
        let inv = 1.0 / r0;
        let a = r1 * inv;
        Self {
            inv,
            a,
            b: (2.0 * r1 * a - r2) * inv,
        }
    }

    /// $[c, c', c'']$ of $c = v/r$ from $[v, v', v'']$.
    #[inline]
    pub fn apply<T: Coefficient>(&self, [v0, v1, v2]: [T; 3]) -> [T; 3] {
        [
            v0 * self.inv,
            (v1 - v0 * self.a) * self.inv,
            (v2 - v1 * (2.0 * self.a) + v0 * self.b) * self.inv,
        ]
    }

    /// $[c, c']$ of $c = v/r$ from $[v, v']$ (what the first two entries of
    /// [`Quotient::apply`] are).
    #[inline]
    pub fn apply_first<T: Coefficient>(&self, [v0, v1]: [T; 2]) -> [T; 2] {
        [v0 * self.inv, (v1 - v0 * self.a) * self.inv]
    }
}

/// A rational curve $c(t) = w(t)/r(t)$: a numerator with `C` coefficients of type `T` and
/// a scalar denominator of the same capacity.
///
/// The denominator must not vanish where the curve is evaluated; the curves of a motion
/// have $r = |q|^2$, bounded away from zero on every segment by construction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RationalCurve<const C: usize, T: Coefficient> {
    /// The numerator $w$.
    pub numerator: Poly<C, T>,
    /// The denominator $r$.
    pub denominator: Poly<C>,
}

impl<const C: usize, T: Coefficient> RationalCurve<C, T> {
    /// The curve $w/r$.
    pub const fn new(numerator: Poly<C, T>, denominator: Poly<C>) -> Self {
        Self {
            numerator,
            denominator,
        }
    }

    /// $c(t)$.
    #[inline]
    pub fn eval(&self, t: f64) -> T {
        self.numerator.eval(t) * (1.0 / self.denominator.eval(t))
    }

    /// $[c(t), c'(t), c''(t)]$: the numerator and denominator evaluated from one table
    /// of powers, then the quotient rule.
    #[inline]
    pub fn eval_with_derivatives(&self, t: f64) -> [T; 3] {
        let powers = Powers::<C>::new(t);
        let q = Quotient::new(self.denominator.eval_with_powers(&powers));
        q.apply(self.numerator.eval_with_powers(&powers))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn quotient_rule_matches_the_closed_forms() {
        // c = (1 + t)/(1 + t²): c' = (1 − 2t − t²)/(1 + t²)², c'' from differentiating again.
        let c = RationalCurve::new(Poly::new([1.0, 1.0, 0.0]), Poly::new([1.0, 0.0, 1.0]));
        for t in [-0.7, 0.0, 0.3, 1.0, 2.5] {
            let r: f64 = 1.0 + t * t;
            let d1 = (1.0 - 2.0 * t - t * t) / (r * r);
            let d2 = ((-2.0 - 2.0 * t) * r - (1.0 - 2.0 * t - t * t) * 4.0 * t) / (r * r * r);
            let [v, a, b] = c.eval_with_derivatives(t);
            assert!((v - (1.0 + t) / r).abs() < 1e-15);
            assert!((a - d1).abs() < 1e-14, "c'({t}) = {a} vs {d1}");
            assert!((b - d2).abs() < 1e-13, "c''({t}) = {b} vs {d2}");
            assert!((c.eval(t) - v).abs() < 1e-15);
            let q = Quotient::new(c.denominator.eval_with_derivatives(t));
            let [v1, a1] = q.apply_first(
                c.numerator.eval_with_derivatives(t)[..2]
                    .try_into()
                    .unwrap(),
            );
            assert!((v1 - v).abs() < 1e-15 && (a1 - a).abs() < 1e-14);
        }
    }

    #[test]
    fn vector_numerators_use_the_same_rule() {
        let w = Poly::new([Vector3::new(1.0, 0.0, 2.0), Vector3::new(0.0, 3.0, -1.0)]);
        let r = Poly::new([2.0, 0.5]);
        let c = RationalCurve::new(w, r);
        let t = 0.4;
        let [_, d1, _] = c.eval_with_derivatives(t);
        let h = 1e-6;
        let fd = (c.eval(t + h) - c.eval(t - h)) / (2.0 * h);
        assert!((d1 - fd).norm() < 1e-9);
    }
}

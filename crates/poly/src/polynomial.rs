//! Dense polynomials in the monomial basis with stack storage.

use crate::{Coefficient, InnerProduct};
use nalgebra::Vector3;
use std::ops::{Add, Mul, Neg, Sub};

/// A polynomial $p(t) = \sum_{k<C} a_k t^k$ with `C` coefficients (degree at most `C − 1`)
/// of type `T` (`f64` by default).
///
/// Sums and differences keep the capacity; [`Poly::mul`] and [`Poly::widen`] check at
/// compile time that the result fits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Poly<const C: usize, T: Coefficient = f64> {
    /// Coefficients, `coeffs[k]` multiplies $t^k$.
    pub coeffs: [T; C],
}

/// A polynomial curve in ℝ³ with `C` coefficients.
pub type Poly3<const C: usize> = Poly<C, Vector3<f64>>;

impl<const C: usize, T: Coefficient> Default for Poly<C, T> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<const C: usize, T: Coefficient> Poly<C, T> {
    /// The polynomial with monomial coefficients `coeffs` (`coeffs[k]` multiplies $t^k$).
    pub const fn new(coeffs: [T; C]) -> Self {
        Self { coeffs }
    }

    /// The zero polynomial.
    pub fn zero() -> Self {
        Self {
            coeffs: [T::zero(); C],
        }
    }

    /// The constant polynomial `c`.
    pub fn constant(c: T) -> Self {
        let mut p = Self::zero();
        if let Some(first) = p.coeffs.first_mut() {
            *first = c;
        }
        p
    }

    /// The degree: the index of the last coefficient different from zero, `None` for the
    /// zero polynomial.
    pub fn degree(&self) -> Option<usize> {
        self.coeffs.iter().rposition(|c| *c != T::zero())
    }

    /// $p(t)$ by Horner's scheme.
    #[inline]
    pub fn eval(&self, t: f64) -> T {
        let mut acc = T::zero();
        for c in self.coeffs.iter().rev() {
            acc = acc * t + *c;
        }
        acc
    }

    /// $p(t)$ by Estrin's scheme: the coefficients in pairs $c_{2i} + c_{2i+1} t$, those in
    /// pairs by $t^2$, and so on by $t^4$, … (an odd one out carried up a level as it is).
    /// The dependency chain is $\lceil\log_2 C\rceil$ multiply-adds deep instead of
    /// Horner's $C - 1$, so an evaluation waits for about half as long when nothing else
    /// overlaps it (a pose, a time map lookup); the operations are as many and the result
    /// agrees with [`Poly::eval`] to rounding. For $C = 7$ it is
    /// $(c_0 + c_1t) + (c_2 + c_3t)\,t^2 + \bigl((c_4 + c_5t) + c_6t^2\bigr)\,t^4$ with
    /// $t^4 = t^2\cdot t^2$. Allocation-free; written out up to $C = 7$, a loop beyond.
    #[inline]
    pub fn eval_estrin(&self, t: f64) -> T {
        let c = &self.coeffs;
        let t2 = t * t;
        // written out for the capacities the motions use (C is a constant: one arm is
        // compiled per polynomial type, the others vanish), the general loop beyond
        match C {
            0 => T::zero(),
            1 => c[0],
            2 => c[0] + c[1] * t,
            3 => (c[0] + c[1] * t) + c[2] * t2,
            4 => (c[0] + c[1] * t) + (c[2] + c[3] * t) * t2,
            5 => ((c[0] + c[1] * t) + (c[2] + c[3] * t) * t2) + c[4] * (t2 * t2),
            6 => ((c[0] + c[1] * t) + (c[2] + c[3] * t) * t2) + (c[4] + c[5] * t) * (t2 * t2),
            7 => {
                ((c[0] + c[1] * t) + (c[2] + c[3] * t) * t2)
                    + ((c[4] + c[5] * t) + c[6] * t2) * (t2 * t2)
            }
            _ => {
                let mut v = self.coeffs;
                let (mut n, mut x) = (C, t);
                while n > 1 {
                    let half = n / 2;
                    for i in 0..half {
                        v[i] = v[2 * i] + v[2 * i + 1] * x;
                    }
                    if n % 2 == 1 {
                        v[half] = v[n - 1];
                        n = half + 1;
                    } else {
                        n = half;
                    }
                    x = x * x;
                }
                v[0]
            }
        }
    }

    /// $\[p(t), p'(t), p''(t)\]$ in one Horner pass.
    #[inline]
    pub fn eval_with_derivatives(&self, t: f64) -> [T; 3] {
        let (mut p, mut d1, mut d2) = (T::zero(), T::zero(), T::zero());
        for c in self.coeffs.iter().rev() {
            d2 = d2 * t + d1;
            d1 = d1 * t + p;
            p = p * t + *c;
        }
        [p, d1, d2 * 2.0]
    }

    /// $\[p(t), p'(t), p''(t)\]$ from a table of the powers of $t$ ([`Powers`]).
    ///
    /// The same values as [`Poly::eval_with_derivatives`], computed as three independent
    /// dot products rather than one dependent Horner chain: when many polynomials are
    /// evaluated at the same point (quadrature nodes), the processor overlaps them.
    #[inline]
    pub fn eval_with_powers(&self, p: &Powers<C>) -> [T; 3] {
        let (mut v, mut d1, mut d2) = (T::zero(), T::zero(), T::zero());
        for k in 0..C {
            let c = self.coeffs[k];
            v = v + c * p.value[k];
            d1 = d1 + c * p.first[k];
            d2 = d2 + c * p.second[k];
        }
        [v, d1, d2]
    }

    /// The derivative $p'$, with the same capacity (its top coefficient is zero).
    #[must_use]
    pub fn derivative(&self) -> Self {
        let mut out = Self::zero();
        for k in 1..C {
            out.coeffs[k - 1] = self.coeffs[k] * k as f64;
        }
        out
    }

    /// $\int_0^1 p(t)\,dt = \sum_k a_k/(k+1)$, exact up to rounding.
    pub fn integrate_unit(&self) -> T {
        let mut acc = T::zero();
        for (k, c) in self.coeffs.iter().enumerate() {
            acc = acc + *c * (1.0 / (k as f64 + 1.0));
        }
        acc
    }

    /// The same polynomial with room for `R ≥ C` coefficients (checked at compile time).
    pub fn widen<const R: usize>(&self) -> Poly<R, T> {
        const { assert!(R >= C, "widen needs R >= C") };
        let mut out = Poly::<R, T>::zero();
        out.coeffs[..C].copy_from_slice(&self.coeffs);
        out
    }

    /// The polynomial $t \mapsto p(a + (b - a)t)$: $p$ on $\[a, b\]$ reparametrised to $\[0, 1\]$.
    #[must_use]
    pub fn reparametrize(&self, a: f64, b: f64) -> Self {
        // Horner in the polynomial ring: p(a + h t) = (...(c_n (a + h t) + c_{n-1})(a + h t) ...).
        let h = b - a;
        let mut acc = Self::zero();
        for c in self.coeffs.iter().rev() {
            // acc ← acc·(a + h t) + c
            let mut next = Self::zero();
            for k in 0..C {
                next.coeffs[k] = next.coeffs[k] + acc.coeffs[k] * a;
                if k + 1 < C {
                    next.coeffs[k + 1] = next.coeffs[k + 1] + acc.coeffs[k] * h;
                }
            }
            next.coeffs[0] = next.coeffs[0] + *c;
            acc = next;
        }
        acc
    }
}

/// The powers $t^k$ and their first and second derivatives $k t^{k-1}$,
/// $k(k-1)t^{k-2}$ for $k < C$, to evaluate many polynomials at one point
/// ([`Poly::eval_with_powers`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Powers<const C: usize> {
    /// $t^k$.
    pub value: [f64; C],
    /// $k\,t^{k-1}$.
    pub first: [f64; C],
    /// $k(k-1)\,t^{k-2}$.
    pub second: [f64; C],
}

impl<const C: usize> Powers<C> {
    /// The table at `t`.
    #[inline]
    pub fn new(t: f64) -> Self {
        let mut value = [0.0; C];
        let mut first = [0.0; C];
        let mut second = [0.0; C];
        let mut pk = 1.0;
        for k in 0..C {
            value[k] = pk;
            if k >= 1 {
                first[k] = k as f64 * value[k - 1];
            }
            if k >= 2 {
                second[k] = (k * (k - 1)) as f64 * value[k - 2];
            }
            pk *= t;
        }
        Self {
            value,
            first,
            second,
        }
    }
}

impl<const A: usize> Poly<A, f64> {
    /// The product $p\,q$ of this scalar polynomial with a polynomial of any coefficient
    /// type, into `R ≥ A + B − 1` slots (checked at compile time).
    pub fn product<const B: usize, const R: usize, T: Coefficient>(
        &self,
        other: &Poly<B, T>,
    ) -> Poly<R, T> {
        const { assert!(R + 1 >= A + B, "the product needs R >= A + B - 1 slots") };
        let mut out = Poly::<R, T>::zero();
        for (i, a) in self.coeffs.iter().enumerate() {
            if *a == 0.0 {
                continue;
            }
            for (j, b) in other.coeffs.iter().enumerate() {
                out.coeffs[i + j] = out.coeffs[i + j] + *b * *a;
            }
        }
        out
    }
}

impl<const C: usize, T: InnerProduct> Poly<C, T> {
    /// The scalar polynomial $|p(t)|^2 = \sum_{j,k} (a_j\cdot a_k)\, t^{j+k}$ (degree
    /// $2(C-1)$), with room for `R ≥ 2C − 1` coefficients (checked at compile time).
    ///
    /// For a quaternion curve $q$ this is the denominator $r = |q|^2$ of a rational motion
    /// ([maths §1](crate::maths#kinematic-map)).
    pub fn norm_squared<const R: usize>(&self) -> Poly<R> {
        const { assert!(R + 1 >= 2 * C, "norm_squared needs R >= 2C - 1 slots") };
        let mut out = Poly::<R>::zero();
        for j in 0..C {
            out.coeffs[2 * j] += self.coeffs[j].norm_squared();
            for k in (j + 1)..C {
                out.coeffs[j + k] += 2.0 * self.coeffs[j].dot(&self.coeffs[k]);
            }
        }
        out
    }
}

impl<T: Coefficient> Poly<4, T> {
    /// The cubic Hermite interpolant on $\[0, 1\]$: $p(0) = p_0$, $p'(0) = v_0$,
    /// $p(1) = p_1$, $p'(1) = v_1$.
    pub fn cubic_hermite(p0: T, v0: T, p1: T, v1: T) -> Self {
        let d = p1 - p0;
        Self::new([p0, v0, d * 3.0 - v0 * 2.0 - v1, -(d * 2.0) + v0 + v1])
    }
}

impl<const C: usize, T: Coefficient> Add for Poly<C, T> {
    type Output = Self;
    fn add(mut self, rhs: Self) -> Self {
        for (a, b) in self.coeffs.iter_mut().zip(rhs.coeffs) {
            *a = *a + b;
        }
        self
    }
}

impl<const C: usize, T: Coefficient> Sub for Poly<C, T> {
    type Output = Self;
    fn sub(mut self, rhs: Self) -> Self {
        for (a, b) in self.coeffs.iter_mut().zip(rhs.coeffs) {
            *a = *a - b;
        }
        self
    }
}

impl<const C: usize, T: Coefficient> Neg for Poly<C, T> {
    type Output = Self;
    fn neg(mut self) -> Self {
        for a in &mut self.coeffs {
            *a = -*a;
        }
        self
    }
}

impl<const C: usize, T: Coefficient> Mul<f64> for Poly<C, T> {
    type Output = Self;
    fn mul(mut self, s: f64) -> Self {
        for a in &mut self.coeffs {
            *a = *a * s;
        }
        self
    }
}

impl<const C: usize> Poly<C, f64> {
    /// The vector polynomial $p(t)\,v$.
    pub fn times_vector(&self, v: &Vector3<f64>) -> Poly3<C> {
        Poly::new(self.coeffs.map(|c| v * c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn estrin_matches_horner<const C: usize>() {
        let p = Poly::<C>::new(std::array::from_fn(|i| (i as f64 * 0.7).sin() + 0.1));
        for t in [-1.3, -0.5, 0.0, 0.25, 0.5, 0.9, 1.0, 2.0] {
            let (a, b) = (p.eval_estrin(t), p.eval(t));
            let scale = p.coeffs.iter().map(|c| c.abs()).sum::<f64>() * 2f64.powi(C as i32);
            assert!(
                (a - b).abs() <= 4.0 * f64::EPSILON * scale,
                "C = {C}, t = {t}: {a} {b}"
            );
        }
    }

    #[test]
    fn estrin_agrees_with_horner_at_every_capacity() {
        estrin_matches_horner::<1>();
        estrin_matches_horner::<2>();
        estrin_matches_horner::<3>();
        estrin_matches_horner::<4>();
        estrin_matches_horner::<5>();
        estrin_matches_horner::<6>();
        estrin_matches_horner::<7>();
        estrin_matches_horner::<8>();
        estrin_matches_horner::<9>();
        estrin_matches_horner::<12>();
        assert_eq!(Poly::<0>::new([]).eval_estrin(0.3), 0.0);
        // exact on a case without rounding: 1 + 2t + 3t² + … + 9t⁸ at t = 2
        let p = Poly::new(std::array::from_fn::<f64, 9, _>(|i| (i + 1) as f64));
        assert_eq!(p.eval_estrin(2.0), p.eval(2.0));
    }
    use rand::rngs::StdRng;
    use rand::{RngExt, SeedableRng};

    fn random_poly<const C: usize>(rng: &mut StdRng) -> Poly<C> {
        Poly::new(std::array::from_fn(|_| rng.random_range(-2.0..2.0)))
    }

    #[test]
    fn horner_with_derivatives_matches_definitions() {
        // p = 2 − t + 3t² − t³ + 0.5t⁴
        let p = Poly::new([2.0, -1.0, 3.0, -1.0, 0.5]);
        for t in [-1.5f64, 0.0, 0.3, 1.0, 2.2] {
            let v = 2.0 - t + 3.0 * t * t - t * t * t + 0.5 * t.powi(4);
            let d1 = -1.0 + 6.0 * t - 3.0 * t * t + 2.0 * t.powi(3);
            let d2 = 6.0 - 6.0 * t + 6.0 * t * t;
            let [a, b, c] = p.eval_with_derivatives(t);
            assert!((a - v).abs() < 1e-13 && (b - d1).abs() < 1e-13 && (c - d2).abs() < 1e-13);
            assert_eq!(p.eval(t), a);
            let [x, y, z] = p.eval_with_powers(&Powers::new(t));
            assert!((x - v).abs() < 1e-13 && (y - d1).abs() < 1e-13 && (z - d2).abs() < 1e-13);
            assert!((p.derivative().eval(t) - d1).abs() < 1e-13);
            assert!((p.derivative().derivative().eval(t) - d2).abs() < 1e-13);
        }
        assert_eq!(p.degree(), Some(4));
        assert_eq!(Poly::<3>::zero().degree(), None);
        assert_eq!(Poly::<3>::constant(2.0).degree(), Some(0));
    }

    #[test]
    fn ring_operations_agree_pointwise() {
        let mut rng = StdRng::seed_from_u64(30);
        for _ in 0..50 {
            let p: Poly<4> = random_poly(&mut rng);
            let q: Poly<3> = random_poly(&mut rng);
            let pq: Poly<6> = p.product(&q);
            let w: Poly<4> = q.widen();
            let t = rng.random_range(-1.0..1.0);
            assert!((pq.eval(t) - p.eval(t) * q.eval(t)).abs() < 1e-13);
            assert!(((p + w).eval(t) - (p.eval(t) + q.eval(t))).abs() < 1e-14);
            assert!(((p - w).eval(t) - (p.eval(t) - q.eval(t))).abs() < 1e-14);
            assert!(((-p * 2.5).eval(t) + 2.5 * p.eval(t)).abs() < 1e-14);
            let v = Vector3::new(1.0, -2.0, 0.5);
            let pv: Poly3<6> = p.product(&q.times_vector(&v));
            assert!((pv.eval(t) - v * (p.eval(t) * q.eval(t))).norm() < 1e-13);
        }
    }

    #[test]
    fn exact_integral_and_reparametrisation() {
        // ∫₀¹ (1 + 2t + 3t²) dt = 3
        assert_eq!(Poly::new([1.0, 2.0, 3.0]).integrate_unit(), 3.0);
        let mut rng = StdRng::seed_from_u64(31);
        let p: Poly<6> = random_poly(&mut rng);
        let (a, b) = (0.25, 0.75);
        let s = p.reparametrize(a, b);
        for t in [0.0, 0.2, 0.5, 1.0] {
            assert!((s.eval(t) - p.eval(a + (b - a) * t)).abs() < 1e-13);
        }
    }
}

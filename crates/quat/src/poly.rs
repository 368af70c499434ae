//! Polynomial quaternion curves.

use nalgebra::Quaternion;

/// A polynomial quaternion curve $q(t) = \sum_{k<C} a_k t^k$ with `C` coefficients
/// (degree at most `C − 1`), in the monomial basis.
///
/// The capacity is a type parameter so that curves live on the stack: the cubic of a
/// spherical spline segment is a `QuatPoly<4>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuatPoly<const C: usize> {
    /// Coefficients, `coeffs[k]` multiplies $t^k$.
    pub coeffs: [Quaternion<f64>; C],
}

impl<const C: usize> Default for QuatPoly<C> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<const C: usize> QuatPoly<C> {
    /// The curve with the given monomial coefficients.
    pub const fn new(coeffs: [Quaternion<f64>; C]) -> Self {
        Self { coeffs }
    }

    /// The zero curve.
    pub fn zero() -> Self {
        Self {
            coeffs: [Quaternion::new(0.0, 0.0, 0.0, 0.0); C],
        }
    }

    /// $q(t)$ by Horner's scheme.
    #[inline]
    pub fn eval(&self, t: f64) -> Quaternion<f64> {
        let mut acc = Quaternion::new(0.0, 0.0, 0.0, 0.0);
        for c in self.coeffs.iter().rev() {
            acc = acc * t + c;
        }
        acc
    }

    /// $q(t)$, $q'(t)$ and $q''(t)$ in one Horner pass.
    #[inline]
    pub fn eval_with_derivatives(&self, t: f64) -> [Quaternion<f64>; 3] {
        let zero = Quaternion::new(0.0, 0.0, 0.0, 0.0);
        let (mut p, mut d1, mut d2) = (zero, zero, zero);
        for c in self.coeffs.iter().rev() {
            d2 = d2 * t + d1;
            d1 = d1 * t + p;
            p = p * t + c;
        }
        [p, d1, d2 * 2.0]
    }

    /// The derivative $q'$, with the same capacity (its top coefficient is zero).
    pub fn derivative(&self) -> Self {
        let mut out = Self::zero();
        for k in 1..C {
            out.coeffs[k - 1] = self.coeffs[k] * k as f64;
        }
        out
    }

    /// The coefficients of the scalar polynomial $|q(t)|^2 = \sum_{j,k} (a_j\cdot a_k)\, t^{j+k}$
    /// (degree $2(C-1)$), written into `R ≥ 2C − 1` slots; the check is made at compile time.
    ///
    /// This is the denominator $r = |q|^2$ of a rational motion (SPEC §1).
    pub fn norm_squared<const R: usize>(&self) -> [f64; R] {
        const { assert!(R + 1 >= 2 * C, "norm_squared needs R >= 2C - 1 slots") };
        let mut out = [0.0; R];
        for j in 0..C {
            out[2 * j] += self.coeffs[j].norm_squared();
            for k in (j + 1)..C {
                out[j + k] += 2.0 * self.coeffs[j].dot(&self.coeffs[k]);
            }
        }
        out
    }
}

impl QuatPoly<4> {
    /// The cubic Hermite interpolant: $q(0) = q_0$, $q'(0) = v_0$, $q(1) = q_1$, $q'(1) = v_1$.
    pub fn cubic_hermite(
        q0: &Quaternion<f64>,
        v0: &Quaternion<f64>,
        q1: &Quaternion<f64>,
        v1: &Quaternion<f64>,
    ) -> Self {
        let d = q1 - q0;
        Self::new([*q0, *v0, d * 3.0 - v0 * 2.0 - v1, -d * 2.0 + v0 + v1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(w: f64, i: f64, j: f64, k: f64) -> Quaternion<f64> {
        Quaternion::new(w, i, j, k)
    }

    #[test]
    fn evaluation_and_derivatives() {
        // q(t) = (1 + 2t + 3t², t³, −t, 4)
        let p = QuatPoly::new([
            q(1.0, 0.0, 0.0, 4.0),
            q(2.0, 0.0, -1.0, 0.0),
            q(3.0, 0.0, 0.0, 0.0),
            q(0.0, 1.0, 0.0, 0.0),
        ]);
        let t = 0.7;
        let [v, d1, d2] = p.eval_with_derivatives(t);
        assert!((v - q(1.0 + 2.0 * t + 3.0 * t * t, t * t * t, -t, 4.0)).norm() < 1e-15);
        assert!((d1 - q(2.0 + 6.0 * t, 3.0 * t * t, -1.0, 0.0)).norm() < 1e-15);
        assert!((d2 - q(6.0, 6.0 * t, 0.0, 0.0)).norm() < 1e-14);
        assert!((p.eval(t) - v).norm() < 1e-15);
        assert!((p.derivative().eval(t) - d1).norm() < 1e-15);
        let n2: [f64; 7] = p.norm_squared();
        let direct = v.norm_squared();
        let horner = n2.iter().rev().fold(0.0, |acc, c| acc * t + c);
        assert!((horner - direct).abs() < 1e-13);
    }

    #[test]
    fn cubic_hermite_meets_its_data() {
        let (q0, v0) = (q(1.0, 0.2, -0.3, 0.0), q(0.1, 0.5, 0.0, -0.2));
        let (q1, v1) = (q(0.3, 0.8, 0.1, 0.4), q(-0.4, 0.0, 0.7, 0.3));
        let c = QuatPoly::cubic_hermite(&q0, &v0, &q1, &v1);
        let [a, da, _] = c.eval_with_derivatives(0.0);
        let [b, db, _] = c.eval_with_derivatives(1.0);
        assert!((a - q0).norm() < 1e-15 && (da - v0).norm() < 1e-15);
        assert!((b - q1).norm() < 1e-15 && (db - v1).norm() < 1e-15);
    }
}

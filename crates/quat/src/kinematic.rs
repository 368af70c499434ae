//! The kinematic map χ ([maths §1](crate::maths#kinematic-map)).

use nalgebra::{Matrix3, Quaternion};

/// The symmetric bilinear form $B$ with $M(Q) = B(Q, Q)$, the numerator of the kinematic map.
///
/// $M$ is quadratic in $Q$, so $B(P, Q) = \tfrac14\big(M(P+Q) - M(P-Q)\big)$; written out
/// entry by entry it is the polarisation of the matrix $M$ of [§1](crate::maths#kinematic-map). The derivative of $M$ at
/// $Q$ in the direction $V$ is $DM_Q\[V\] = 2B(Q, V)$.
pub fn chi_bilinear(p: &Quaternion<f64>, q: &Quaternion<f64>) -> Matrix3<f64> {
    let (p0, p1, p2, p3) = (p.w, p.i, p.j, p.k);
    let (q0, q1, q2, q3) = (q.w, q.i, q.j, q.k);
    let s01 = p1 * q2 + p2 * q1;
    let s02 = p1 * q3 + p3 * q1;
    let s12 = p2 * q3 + p3 * q2;
    let w1 = p0 * q1 + p1 * q0;
    let w2 = p0 * q2 + p2 * q0;
    let w3 = p0 * q3 + p3 * q0;
    let d0 = p0 * q0;
    let d1 = p1 * q1;
    let d2 = p2 * q2;
    let d3 = p3 * q3;
    Matrix3::new(
        d0 + d1 - d2 - d3,
        s01 - w3,
        s02 + w2,
        s01 + w3,
        d0 - d1 + d2 - d3,
        s12 - w1,
        s02 - w2,
        s12 + w1,
        d0 - d1 - d2 + d3,
    )
}

/// The numerator $M(Q)$ of the kinematic map, $\chi(Q) = M(Q)/|Q|^2$
/// ([maths §1](crate::maths#kinematic-map)).
///
/// $M$ is a homogeneous quadratic in the four components of $Q$; for a polynomial
/// quaternion curve $q(t)$ of degree $n$, $M(q(t))$ is a matrix polynomial of degree $2n$.
pub fn chi_numerator(q: &Quaternion<f64>) -> Matrix3<f64> {
    chi_bilinear(q, q)
}

/// The kinematic map $\chi(Q) = M(Q)/|Q|^2 \in SO(3)$ ([maths §1](crate::maths#kinematic-map)).
///
/// Defined for every $Q \ne 0$, with $\chi(\lambda Q) = \chi(Q)$ for real $\lambda \ne 0$.
/// For $Q = 0$ the result is not finite: callers check that first.
pub fn chi(q: &Quaternion<f64>) -> Matrix3<f64> {
    chi_numerator(q) / q.norm_squared()
}

/// The derivative of the kinematic map at $Q$ in the direction $V$, in closed form:
///
/// $$ D\chi_Q\[V\] = \frac{2B(Q,V) - 2\,(Q\cdot V)\,\chi(Q)}{|Q|^2}, $$
///
/// with $B$ from [`chi_bilinear`]. For a curve $q(t)$,
/// $\tfrac{d}{dt}\chi(q(t)) = D\chi_{q(t)}\[q'(t)\]$. Because $\chi$ is scale invariant,
/// $D\chi_Q\[Q\] = 0$: only the part of $V$ orthogonal to $Q$ matters.
pub fn chi_derivative(q: &Quaternion<f64>, v: &Quaternion<f64>) -> Matrix3<f64> {
    let n2 = q.norm_squared();
    let dot = q.dot(v);
    (chi_bilinear(q, v) * 2.0 - chi_numerator(q) * (2.0 * dot / n2)) / n2
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;
    use rand::rngs::StdRng;
    use rand::{RngExt, SeedableRng};

    fn random_quaternion(rng: &mut StdRng) -> Quaternion<f64> {
        Quaternion::new(
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
        )
    }

    #[test]
    fn chi_is_a_rotation_equal_to_nalgebra() {
        let mut rng = StdRng::seed_from_u64(1);
        for _ in 0..200 {
            let q = random_quaternion(&mut rng);
            let r = chi(&q);
            let orth = (r.transpose() * r - Matrix3::identity()).norm();
            assert!(orth < 1e-14, "RᵀR − I = {orth}");
            assert!((r.determinant() - 1.0).abs() < 1e-14);
            let reference = UnitQuaternion::from_quaternion(q).to_rotation_matrix();
            assert!((r - reference.matrix()).norm() < 1e-14);
        }
    }

    #[test]
    fn chi_is_scale_invariant() {
        let mut rng = StdRng::seed_from_u64(2);
        for _ in 0..100 {
            let q = random_quaternion(&mut rng);
            let lambda: f64 = rng.random_range(-5.0..5.0);
            if lambda.abs() < 0.1 {
                continue;
            }
            assert!((chi(&(q * lambda)) - chi(&q)).norm() < 1e-14);
        }
    }

    #[test]
    fn chi_of_a_known_rotation() {
        // A quarter turn about z: (cos 45°, 0, 0, sin 45°) maps x to y.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let r = chi(&Quaternion::new(h, 0.0, 0.0, h));
        let expected = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        assert!((r - expected).norm() < 1e-15);
    }

    #[test]
    fn derivative_matches_central_difference() {
        let mut rng = StdRng::seed_from_u64(3);
        for _ in 0..100 {
            let q = random_quaternion(&mut rng);
            if q.norm() < 0.3 {
                continue;
            }
            let v = random_quaternion(&mut rng);
            let h = 1e-5;
            let fd = (chi(&(q + v * h)) - chi(&(q - v * h))) / (2.0 * h);
            let exact = chi_derivative(&q, &v);
            let err = (fd - exact).norm() / exact.norm().max(1.0);
            assert!(err < 1e-7, "closed form vs central difference: {err}");
        }
    }

    #[test]
    fn derivative_along_q_vanishes_and_bilinear_polarises() {
        let mut rng = StdRng::seed_from_u64(4);
        for _ in 0..50 {
            let p = random_quaternion(&mut rng);
            let q = random_quaternion(&mut rng);
            assert!(chi_derivative(&q, &q).norm() < 1e-13 * chi_numerator(&q).norm().max(1.0));
            let polar = (chi_numerator(&(p + q)) - chi_numerator(&(p - q))) / 4.0;
            assert!((polar - chi_bilinear(&p, &q)).norm() < 1e-13);
        }
    }
}

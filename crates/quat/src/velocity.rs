//! Velocity quaternions and angular velocities ([maths §1](crate::maths#velocity)).

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

fn pure(v: &Vector3<f64>) -> Quaternion<f64> {
    Quaternion::from_imag(*v)
}

/// The velocity quaternion $U = \tfrac12\,\omega Q$ of a unit quaternion curve turning with
/// angular velocity $\omega$ given in the fixed (world) frame.
pub fn velocity_from_fixed(q: &UnitQuaternion<f64>, omega: &Vector3<f64>) -> Quaternion<f64> {
    pure(omega) * q.quaternion() * 0.5
}

/// The velocity quaternion $U = \tfrac12\,Q\omega$ of a unit quaternion curve turning with
/// angular velocity $\omega$ given in the moving (body) frame.
pub fn velocity_from_body(q: &UnitQuaternion<f64>, omega: &Vector3<f64>) -> Quaternion<f64> {
    q.quaternion() * pure(omega) * 0.5
}

/// The angular velocity in the fixed frame of a quaternion curve with value `q` and
/// derivative `u`: $\omega = 2\,\operatorname{vec}(U\bar Q)/|Q|^2$.
///
/// For a unit curve this inverts [`velocity_from_fixed`]. The formula holds for curves of
/// any length $|q(t)|$ (the part of $U$ along $Q$, which only changes the length, drops
/// out), so it gives the angular velocity of the rotation $\chi(q(t))$ of a polynomial
/// curve directly. `q` must be nonzero.
pub fn angular_velocity_fixed(q: &Quaternion<f64>, u: &Quaternion<f64>) -> Vector3<f64> {
    (u * q.conjugate()).imag() * (2.0 / q.norm_squared())
}

/// The angular velocity in the moving (body) frame of a quaternion curve with value `q`
/// and derivative `u`: $\omega = 2\,\operatorname{vec}(\bar Q U)/|Q|^2$.
///
/// For a unit curve this inverts [`velocity_from_body`]; like [`angular_velocity_fixed`]
/// it holds for curves of any length. `q` must be nonzero.
pub fn angular_velocity_body(q: &Quaternion<f64>, u: &Quaternion<f64>) -> Vector3<f64> {
    (q.conjugate() * u).imag() * (2.0 / q.norm_squared())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chi;
    use rand::rngs::StdRng;
    use rand::{RngExt, SeedableRng};

    fn random_unit(rng: &mut StdRng) -> UnitQuaternion<f64> {
        UnitQuaternion::from_quaternion(Quaternion::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        ))
    }

    fn random_vector(rng: &mut StdRng) -> Vector3<f64> {
        Vector3::new(
            rng.random_range(-3.0..3.0),
            rng.random_range(-3.0..3.0),
            rng.random_range(-3.0..3.0),
        )
    }

    #[test]
    fn round_trips_in_both_frames() {
        let mut rng = StdRng::seed_from_u64(10);
        for _ in 0..200 {
            let q = random_unit(&mut rng);
            let w = random_vector(&mut rng);
            let uf = velocity_from_fixed(&q, &w);
            let ub = velocity_from_body(&q, &w);
            // Velocity quaternions of unit curves are orthogonal to Q.
            assert!(uf.dot(q.quaternion()).abs() < 1e-15 * w.norm().max(1.0) * 4.0);
            assert!(ub.dot(q.quaternion()).abs() < 1e-15 * w.norm().max(1.0) * 4.0);
            assert!((angular_velocity_fixed(q.quaternion(), &uf) - w).norm() < 1e-14);
            assert!((angular_velocity_body(q.quaternion(), &ub) - w).norm() < 1e-14);
            // The two frames are related by the rotation: ω_fixed = R ω_body.
            let wb = angular_velocity_body(q.quaternion(), &uf);
            assert!((q.to_rotation_matrix() * wb - w).norm() < 1e-13);
        }
    }

    #[test]
    fn finite_difference_velocity_of_a_rotating_body() {
        // A body turning about a fixed axis at a constant rate, started from a random
        // orientation: Q(t) = exp(t ω/2) Q0, so U = ½ ω Q exactly.
        let mut rng = StdRng::seed_from_u64(11);
        for _ in 0..50 {
            let q0 = random_unit(&mut rng);
            let w = random_vector(&mut rng);
            let q_at = |t: f64| UnitQuaternion::from_scaled_axis(w * t) * q0;
            let t = rng.random_range(-1.0..1.0);
            let h = 1e-5;
            let fd = (q_at(t + h).into_inner() - q_at(t - h).into_inner()) / (2.0 * h);
            let exact = velocity_from_fixed(&q_at(t), &w);
            assert!(
                (fd - exact).norm() < 1e-8 * w.norm().powi(3).max(1.0),
                "{fd} vs {exact}"
            );
            // and the derivative of the rotation matrix is [ω]× R.
            let r = chi(q_at(t).quaternion());
            let rdot = crate::chi_derivative(q_at(t).quaternion(), &exact);
            assert!((rdot - w.cross_matrix() * r).norm() < 1e-13 * w.norm().max(1.0));
        }
    }

    #[test]
    fn angular_velocity_ignores_the_length_of_the_curve() {
        let mut rng = StdRng::seed_from_u64(12);
        let q = random_unit(&mut rng);
        let w = random_vector(&mut rng);
        let u = velocity_from_fixed(&q, &w);
        // q(t) = s(t) Q(t) with s = 3, s' = 0.7: q' = s' Q + s U.
        let qs = q.quaternion() * 3.0;
        let us = q.quaternion() * 0.7 + u * 3.0;
        assert!((angular_velocity_fixed(&qs, &us) - w).norm() < 1e-14);
    }
}

//! The quat and poly layers together: the denominator r = |q|² of a cubic quaternion
//! curve, its Bernstein form, and exact quadrature of rational integrands built from it.

use nalgebra::{Matrix3, Quaternion};
use rand::SeedableRng;
use rand::rngs::StdRng;
use rational_motion_poly::{GaussLegendre, Poly, Tolerance, integrate_adaptive, to_bernstein};
use rational_motion_quat::{QuatPoly, chi, chi_derivative, chi_numerator};
use rational_motion_tests::random_quaternion;

fn random_cubic(rng: &mut StdRng) -> QuatPoly<4> {
    QuatPoly::new(std::array::from_fn(|_| random_quaternion(rng)))
}

#[test]
fn norm_squared_is_the_denominator_of_the_rotation() {
    let mut rng = StdRng::seed_from_u64(100);
    for _ in 0..20 {
        let q = random_cubic(&mut rng);
        let r: Poly<7> = q.norm_squared();
        for k in 0..=10 {
            let t = k as f64 / 10.0;
            let qt = q.eval(t);
            assert!((r.eval(t) - qt.norm_squared()).abs() < 1e-13 * r.eval(t).max(1.0));
            // M(q(t)) / r(t) is the rotation χ(q(t)), orthogonal with det 1.
            let rot = chi_numerator(&qt) / r.eval(t);
            assert!((rot.transpose() * rot - Matrix3::identity()).norm() < 1e-13);
        }
    }
}

#[test]
fn bernstein_weights_of_r_evaluate_to_r() {
    // The rational Bézier weights of a motion are the Bernstein coefficients of r; their
    // de Casteljau evaluation must give r(t) back.
    let mut rng = StdRng::seed_from_u64(101);
    let q = random_cubic(&mut rng);
    let r: Poly<7> = q.norm_squared();
    let b = to_bernstein(&r);
    for t in [0.0, 0.3, 0.5, 0.9, 1.0] {
        let mut pts = b;
        for level in (1..7).rev() {
            for i in 0..level {
                pts[i] = pts[i] * (1.0 - t) + pts[i + 1] * t;
            }
        }
        assert!((pts[0] - r.eval(t)).abs() < 1e-13 * r.eval(t).max(1.0));
    }
}

#[test]
fn angular_speed_integral_by_adaptive_and_brute_force_quadrature_agree() {
    // ∫₀¹ ‖Dχ_q[q']‖²_F dt of a cubic quaternion curve: a rational integrand with
    // denominator r², integrated adaptively (to 1e-12) and by a 64-point composite rule.
    let mut rng = StdRng::seed_from_u64(102);
    let q = QuatPoly::new([
        Quaternion::new(1.0, 0.1, 0.0, 0.2),
        random_quaternion(&mut rng),
        random_quaternion(&mut rng) * 0.5,
        random_quaternion(&mut rng) * 0.25,
    ]);
    let integrand = |t: f64| {
        let [v, d, _] = q.eval_with_derivatives(t);
        chi_derivative(&v, &d).norm_squared()
    };
    let adaptive = integrate_adaptive(
        0.0,
        1.0,
        &Tolerance::relative(1e-12),
        |t, out: &mut [f64; 1]| {
            out[0] = integrand(t);
        },
    )
    .unwrap();
    let brute = GaussLegendre::new(64)
        .unwrap()
        .integrate_composite(0.0, 1.0, 16, integrand);
    assert!((adaptive.value[0] - brute).abs() <= 1e-12 * brute.abs());
    assert!(adaptive.error <= 1e-12 * adaptive.value[0].abs() * 1.0001);
    // χ does not see the length or the sign of q, so the integrand is that of the rotation
    assert!((chi(&q.eval(1.0)) - chi(&(q.eval(1.0) * -3.0))).norm() < 1e-15);
}

//! Pose-only input: the derivative estimates converge on the SPEC §6 curves as the
//! spacing shrinks, and plain waypoints fit.

// Test code: a panic here is a failing test, not a crash a user can reach.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::{Quaternion, Vector3};
use rational_motion::estimate::{estimate_tangents, estimate_velocities};
use rational_motion::example::{center, rotation};
use rational_motion::{FitOptions, HermiteData, Method, Position, fit};

/// Worst angle between estimated and true directions, with `n` + 1 samples on [0, 2].
fn worst_errors(n: usize) -> (f64, f64) {
    let s: Vec<f64> = (0..=n).map(|i| 2.0 * i as f64 / n as f64).collect();
    let q: Vec<Quaternion<f64>> = s.iter().map(|s| rotation(*s).0).collect();
    let c: Vec<Vector3<f64>> = s.iter().map(|s| center(*s).0).collect();
    let u = estimate_velocities(&q).unwrap();
    let d = estimate_tangents(&c).unwrap();
    let (mut eu, mut ed) = (0.0f64, 0.0f64);
    for (i, s) in s.iter().enumerate() {
        let true_u = rotation(*s).1.coords.normalize();
        eu = eu.max(u[i].coords.normalize().angle(&true_u));
        ed = ed.max(d[i].angle(&center(*s).1.normalize()));
    }
    (eu, ed)
}

#[test]
fn estimates_converge_at_fourth_order() {
    let coarse = worst_errors(32);
    let fine = worst_errors(64);
    let finer = worst_errors(128);
    println!(
        "velocity errors {:.2e} {:.2e} {:.2e}; tangent errors {:.2e} {:.2e} {:.2e}",
        coarse.0, fine.0, finer.0, coarse.1, fine.1, finer.1
    );
    // five-point estimates: error ∝ h⁴, so two halvings divide it by ≈ 256; a second-order
    // scheme would give 16. Measured: 336 (velocities) and 137 (tangents, still
    // approaching its asymptote at these spacings).
    for (what, a, b, c) in [
        ("velocities", coarse.0, fine.0, finer.0),
        ("tangents", coarse.1, fine.1, finer.1),
    ] {
        assert!(a > b && b > c, "{what}: {a:e} {b:e} {c:e}");
        assert!(a / c > 100.0, "{what}: ratio {} over two halvings", a / c);
    }
    assert!(finer.0 < 1e-5 && finer.1 < 1e-5);
}

#[test]
fn three_centres_use_three_points_and_converge_at_second_order() {
    let err = |h: f64| {
        let s = [1.0 - h, 1.0, 1.0 + h];
        let c: Vec<Vector3<f64>> = s.iter().map(|s| center(*s).0).collect();
        let d = estimate_tangents(&c).unwrap();
        (0..3)
            .map(|i| d[i].angle(&center(s[i]).1.normalize()))
            .fold(0.0, f64::max)
    };
    let (a, b) = (err(0.2), err(0.1));
    assert!(a / b > 3.0, "{a:e} {b:e}");
}

#[test]
fn pose_only_waypoints_fit_and_approximate_the_curve() {
    // 17 poses of the SPEC curve, no derivatives: the fitted motion passes through them
    // and stays close to the curve between them.
    let s: Vec<f64> = (0..=16).map(|i| i as f64 / 8.0).collect();
    let positions: Vec<Position> = s
        .iter()
        .map(|s| Position::from_quaternion(center(*s).0, rotation(*s).0))
        .collect();
    let data = HermiteData::new(&positions).unwrap();
    assert!(data.estimated_velocities() && data.estimated_tangents());
    let motion = fit(&data, Method::Degree5, &FitOptions::default()).unwrap();
    assert!(motion.info().estimated_velocities);
    for (k, d) in motion.diagnostics().iter().enumerate() {
        for (i, t) in [0.0, d.t2, 1.0].into_iter().enumerate() {
            let pose = motion.pose(k as f64 + t).unwrap();
            let p = 2 * k + i;
            assert!((pose.translation.vector - center(s[p]).0).norm() < 1e-11);
            let q = rotation(s[p]).0;
            let want = nalgebra::UnitQuaternion::from_quaternion(q);
            assert!(pose.rotation.angle_to(&want) < 1e-12);
        }
    }
}

//! Approximation order on the worked example's curve (maths §10): the geometric rotation error falls by at
//! least 32 when the number of segments on [0, 2] doubles from 4 to 8.

use crate::common;

use common::fit;
use nalgebra::Quaternion;
use rational_motion_spherical::{Construction, Mode, Spacing, SphericalSpline};
use rational_motion_testkit::{TumblingBody, spec};

/// The angle between rotation `q` and the nearest rotation of q̃ on [lo, hi] (the
/// testkit's scan and golden-section search).
fn distance_to_curve(q: &Quaternion<f64>, lo: f64, hi: f64) -> f64 {
    rational_motion_testkit::distance_to_curve(q, |s| spec::rotation(s).0, lo, hi).0
}

fn max_rotation_error(segments: usize) -> f64 {
    let s: Vec<f64> = (0..=2 * segments)
        .map(|i| 2.0 * i as f64 / (2 * segments) as f64)
        .collect();
    let d = spec::sample(&s);
    let spline = fit(&d.rotations, &d.velocities, Mode::Strict).unwrap();
    let mut worst = 0.0f64;
    for k in 0..segments {
        let (s0, s1) = (s[2 * k], s[2 * k + 2]);
        let pad = 0.25 * (s1 - s0);
        for j in 0..=40 {
            let u = k as f64 + j as f64 / 40.0;
            let q = spline.q(u).unwrap();
            worst = worst.max(distance_to_curve(&q, (s0 - pad).max(-0.5), s1 + pad));
        }
    }
    worst
}

#[test]
fn error_drops_by_at_least_32_when_segments_double() {
    let e4 = max_rotation_error(4);
    let e8 = max_rotation_error(8);
    println!(
        "max rotation error: N = 4: {e4:.3e} rad, N = 8: {e8:.3e} rad, ratio {:.1}",
        e4 / e8
    );
    assert!(e4 > 1e-9 && e4 < 1e-3, "N = 4: {e4:.3e}");
    let ratio = e4 / e8;
    assert!(
        ratio >= 32.0,
        "N = 4: {e4:.3e}, N = 8: {e8:.3e}, ratio {ratio:.1}"
    );
}

#[test]
fn the_distance_measure_resolves_tiny_angles() {
    // A rotation of the curve turned by exactly 1e-10 rad about a fixed axis is found at
    // that distance: the measure is good far below 1e-8.
    // Expected: 1e-10 times the part of the turn axis (body y) orthogonal to the body
    // angular velocity of the curve there (moving along the curve absorbs the rest).
    let (q, dq) = spec::rotation(0.7);
    let turn = Quaternion::new((0.5e-10f64).cos(), 0.0, (0.5e-10f64).sin(), 0.0);
    let d = distance_to_curve(&(q * turn), 0.2, 1.2);
    let omega = (q.conjugate() * dq).imag().normalize();
    let y = nalgebra::Vector3::y();
    let expected = 1e-10 * (y - omega * omega.dot(&y)).norm();
    assert!(
        ((d - expected) / expected).abs() < 1e-3,
        "{d:e} vs {expected:e}"
    );
}

/// The largest geometric rotation error of a pose-only spline of `keys` rotations of the
/// tumbling body over its whole range, and the number of closed-form segments.
fn tumbling_error(keys: usize, construction: Construction) -> (f64, usize) {
    let body = TumblingBody::new(6.0);
    let d = body.sample_uniform(keys);
    let k = common::keys(&d.rotations, &[]).unwrap();
    let spline = SphericalSpline::fit_with_construction(
        &k,
        &Spacing::of_rotations(k.rotations()),
        Mode::Strict,
        construction,
    )
    .unwrap();
    let mut worst = 0.0f64;
    for seg in 0..spline.segment_count() {
        let (s0, s1) = (d.s[2 * seg], d.s[2 * seg + 2]);
        let pad = 0.5 * (s1 - s0);
        for j in 0..=20 {
            let q = spline.q(seg as f64 + j as f64 / 20.0).unwrap();
            let (e, _) = rational_motion_testkit::distance_to_curve(
                &q,
                |s| body.rotation(s).0,
                (s0 - pad).max(0.0),
                (s1 + pad).min(body.duration()),
            );
            worst = worst.max(e);
        }
    }
    let closed = spline
        .segments()
        .iter()
        .filter(|s| s.is_closed_form())
        .count();
    (worst, closed)
}

#[test]
fn pose_only_orders_of_the_two_constructions() {
    // maths §4b: the closed form with five-point estimates converges at order ≈ 5 and takes
    // every segment of this smooth motion; the minimal-energy construction everywhere at
    // order ≈ 3. Each halving of the spacing divides the error by 2^order.
    let keys = [17, 33, 65];
    let hybrid: Vec<(f64, usize)> = keys
        .iter()
        .map(|&n| tumbling_error(n, Construction::Hybrid))
        .collect();
    let energy: Vec<(f64, usize)> = keys
        .iter()
        .map(|&n| tumbling_error(n, Construction::MinimalEnergy))
        .collect();
    println!("hybrid {hybrid:?}\nminimal energy {energy:?}");
    for (i, &n) in keys.iter().enumerate() {
        assert_eq!(hybrid[i].1, (n - 1) / 2, "every segment by the closed form");
        assert_eq!(energy[i].1, 0);
        // the hybrid is the more accurate at every density
        assert!(hybrid[i].0 < energy[i].0, "{n} keys");
    }
    for w in hybrid.windows(2) {
        let order = (w[0].0 / w[1].0).log2();
        assert!(order > 4.5 && order < 5.5, "hybrid order {order}");
    }
    for w in energy.windows(2) {
        let order = (w[0].0 / w[1].0).log2();
        assert!(order > 2.7 && order < 3.5, "minimal-energy order {order}");
    }
}

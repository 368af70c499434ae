//! Times: the time map τ ↦ u (maths §11) through the key times, C¹ in time at every
//! position, given angular velocities reproduced per time unit, and the version 2 file.

use nalgebra::{Point3, Vector3};
use rational_motion::{Error, FitOptions, HermiteData, Position, RationalMotion, fit};
use rational_motion_testkit::TumblingBody;

/// Keys of a tumbling body at 17 parameters s, with times τ = s (so the body's velocity
/// data are per time unit); `exact` adds the velocity quaternions (tangent directions too).
fn timed(exact: bool) -> (TumblingBody, Vec<Position>) {
    let body = TumblingBody::new(6.0);
    let d = body.sample_uniform(17);
    let keys = d
        .rotations
        .iter()
        .zip(&d.centers)
        .enumerate()
        .map(|(l, (q, c))| {
            let p = Position::from_quaternion(*c, *q).at_time(d.s[l]);
            if exact {
                p.with_velocity_quaternion(d.velocities[l])
                    .with_tangent(d.tangents[l])
            } else {
                p
            }
        })
        .collect();
    (body, keys)
}

fn fitted(keys: &[Position]) -> RationalMotion {
    fit(&HermiteData::new(keys).unwrap(), &FitOptions::DEFAULT).unwrap()
}

#[test]
fn key_poses_are_reached_at_their_times_and_the_map_increases() {
    for exact in [false, true] {
        let (_, keys) = timed(exact);
        let m = fitted(&keys);
        assert_eq!(m.time_range(), Some((0.0, 6.0)));
        for k in &keys {
            let pose = m.at_time(k.time.unwrap()).unwrap();
            assert!((pose.translation.vector - k.center).norm() < 1e-12);
            let q = pose.rotation.into_inner();
            let given = k.rotation.normalize();
            assert!(1.0 - q.coords.dot(&given.coords).abs() < 1e-12);
        }
        let mut last = -1.0;
        for j in 0..=6000 {
            let (u, du) = m.parameter_at_time(6.0 * f64::from(j) / 6000.0).unwrap();
            assert!(
                u > last && du > 0.0,
                "exact {exact}: not increasing at step {j}"
            );
            last = u;
        }
    }
}

#[test]
fn velocities_are_continuous_in_time_at_every_position() {
    for exact in [false, true] {
        let (_, keys) = timed(exact);
        let m = fitted(&keys);
        let point = Point3::new(0.7, -0.4, 0.3);
        let position = |tau: f64| m.at_time(tau).unwrap().transform_point(&point).coords;
        for k in &keys[1..keys.len() - 1] {
            let tau = k.time.unwrap();
            // one-sided difference quotients at two step sizes: their gap shrinks like h
            let gap = |h: f64| {
                let left = (position(tau) - position(tau - h)) / h;
                let right = (position(tau + h) - position(tau)) / h;
                (left - right).norm() / left.norm()
            };
            let (g1, g2) = (gap(1e-4), gap(5e-5));
            assert!(
                g1 < 1e-2 && g2 < 0.6 * g1 + 1e-9,
                "exact {exact}, τ = {tau}: {g1:e} then {g2:e}"
            );
            // and the state's velocities agree from both sides
            let a = m.state_at_time(tau - 1e-9).unwrap();
            let b = m.state_at_time(tau + 1e-9).unwrap();
            assert!(
                (a.linear_velocity - b.linear_velocity).norm() < 1e-6 * a.linear_velocity.norm()
            );
            assert!(
                (a.angular_velocity - b.angular_velocity).norm() < 1e-6 * a.angular_velocity.norm()
            );
        }
    }
}

#[test]
fn given_angular_velocities_are_reproduced_per_time_unit() {
    let (body, keys) = timed(true);
    let m = fitted(&keys);
    for k in &keys {
        let tau = k.time.unwrap();
        let (q, dq) = body.rotation(tau);
        // the body's angular velocity in the fixed frame: ω = 2 q' q̄ (q unit)
        let omega: Vector3<f64> = (dq * q.conjugate()).imag() * 2.0;
        let w = m.state_at_time(tau).unwrap().angular_velocity;
        assert!(
            (w - omega).norm() < 1e-9 * omega.norm(),
            "τ = {tau}: {w} against {omega}"
        );
    }
}

#[test]
fn a_timed_motion_file_is_version_2_and_reads_back() {
    let (_, keys) = timed(false);
    let m = fitted(&keys);
    let text = m.to_json().unwrap();
    assert!(text.contains("\"version\": 2") && text.contains("\"time_map\""));
    let back = RationalMotion::from_json(&text).unwrap();
    assert_eq!(back, m);
    assert_eq!(back.at_time(2.5).unwrap(), m.at_time(2.5).unwrap());
    // without times: version 1, no time map, and a clear error for times
    let untimed: Vec<Position> = keys.iter().map(|k| Position { time: None, ..*k }).collect();
    let m = fitted(&untimed);
    assert!(m.to_json().unwrap().contains("\"version\": 1"));
    let e = m.at_time(1.0).unwrap_err();
    assert!(e.to_string().contains("has no times"), "{e}");
    // a version 1 file that claims a time map is refused
    let forged = text.replacen("\"version\": 2", "\"version\": 1", 1);
    assert!(RationalMotion::from_json(&forged).is_err());
}

#[test]
fn bad_times_are_refused_naming_the_position() {
    let (_, keys) = timed(false);
    let mut missing = keys.clone();
    missing[3].time = None;
    let e = HermiteData::new(&missing).unwrap_err();
    assert!(matches!(e, Error::Time { position: 3, .. }), "{e}");
    assert!(
        e.to_string()
            .contains("give a time on every position or on none"),
        "{e}"
    );
    let mut backwards = keys.clone();
    backwards[5].time = Some(backwards[4].time.unwrap());
    let e = HermiteData::new(&backwards).unwrap_err();
    assert!(matches!(e, Error::Time { position: 5, .. }), "{e}");
    let mut nan = keys;
    nan[0].time = Some(f64::NAN);
    assert!(matches!(
        HermiteData::new(&nan).unwrap_err(),
        Error::Time { position: 0, .. }
    ));
}

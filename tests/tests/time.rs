//! Times: the time map τ ↦ u (maths §11) through the key times, C¹ in time at every
//! position, given angular velocities reproduced per time unit, and the version 2 file.

use nalgebra::{Point3, Vector3};
use rational_motion::{
    Error, FitOptions, HermiteData, Layout, Method, Position, RationalMotion, fit,
};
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

fn fitted_triples(keys: &[Position]) -> RationalMotion {
    let options = FitOptions::DEFAULT.with_layout(Layout::Triples);
    fit(&HermiteData::new(keys).unwrap(), &options).unwrap()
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
        // the pose at a time, found through the map's piece, is the pose at u(τ) (also at
        // and next to every key time, where the piece changes)
        let mut taus: Vec<f64> = (0..=3000).map(|j| 6.0 * f64::from(j) / 3000.0).collect();
        for k in &keys {
            let t = k.time.unwrap();
            taus.extend([t, t.next_up().min(6.0), t.next_down().max(0.0)]);
        }
        for tau in taus {
            let (u, _) = m.parameter_at_time(tau).unwrap();
            let (a, b) = (m.at_time(tau).unwrap(), m.pose(u).unwrap());
            assert!(
                (a.translation.vector - b.translation.vector).norm() < 1e-14
                    && a.rotation.angle_to(&b.rotation) < 1e-14,
                "exact {exact}: τ = {tau}"
            );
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
    // the key layout's file is version 5: the key record and one node per position (knot,
    // key, centre, and a slope only where it is clamped), from which the splines' slopes,
    // the segments and the time map are rebuilt, to the bit
    let (_, keys) = timed(false);
    let m = fitted(&keys);
    let text = m.to_json().unwrap();
    assert!(
        text.contains("\"version\": 5")
            && text.contains("\"nodes\"")
            && text.contains("\"keys\"")
            && !text.contains("\"time_map\"")
            && !text.contains("\"segments\"")
    );
    let back = RationalMotion::from_json(&text).unwrap();
    assert_eq!(back, m);
    assert_eq!(back.at_time(2.5).unwrap(), m.at_time(2.5).unwrap());
    assert_eq!(back.to_json().unwrap(), text);
    let untimed: Vec<Position> = keys.iter().map(|k| Position { time: None, ..*k }).collect();
    let u = fitted(&untimed);
    let text = u.to_json().unwrap();
    assert!(text.contains("\"version\": 5") && text.contains("\"knots\":\"sizes\""));
    assert_eq!(RationalMotion::from_json(&text).unwrap(), u);
    // version 4 (every node's 15 numbers) still reads, to the same motion
    let v4 = version_4(&m);
    assert_eq!(RationalMotion::from_json(&v4).unwrap(), m);
    // clamped slopes are written, the rest rebuilt: a rest (a repeated pose), a given angular
    // velocity at one position and a linear velocity at another, each node as long as its
    // clamps (8 numbers, 12 with the rotation's slope, 11 with the centre's, 15 with both)
    let mut mixed = keys.clone();
    mixed[5] = Position {
        time: mixed[5].time,
        ..mixed[4]
    };
    let (body, _) = timed(true);
    let (q, dq) = body.rotation(mixed[9].time.unwrap());
    mixed[9] = mixed[9].with_velocity_quaternion(dq * (1.0 / q.norm()));
    mixed[12] = mixed[12].with_linear_velocity(body.center(mixed[12].time.unwrap()).1);
    let mm = fitted(&mixed);
    let text = mm.to_json().unwrap();
    assert!(text.contains("\"version\": 5"));
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let lengths: Vec<usize> = json["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_array().unwrap().len())
        .collect();
    assert_eq!(lengths[0], 8);
    assert_eq!(
        (lengths[4], lengths[5]),
        (15, 15),
        "the rest clamps both: {lengths:?}"
    );
    assert_eq!((lengths[9], lengths[12]), (12, 11), "{lengths:?}");
    let back = RationalMotion::from_json(&text).unwrap();
    assert_eq!(back, mm);
    assert_eq!(back.to_json().unwrap(), text);
    // a node of another length is refused, naming it
    let mut bad = json.clone();
    bad["nodes"][3].as_array_mut().unwrap().push(1.0.into());
    let e = RationalMotion::from_json(&serde_json::to_string(&bad).unwrap()).unwrap_err();
    assert!(
        matches!(e, rational_motion::Error::InvalidMotion { segment: 2, .. })
            && e.to_string().contains("8, 11, 12 or 15 numbers"),
        "{e}"
    );
    // version 3 (the segments' coefficients, the time map, the sources as words) still
    // reads, to the same motion, and is written back as version 3
    let v3 = version_3(&m);
    let old = RationalMotion::from_json(&v3).unwrap();
    assert!(old.key_nodes().is_none());
    assert_eq!(old.segments(), m.segments());
    // its map is the cubic form the earlier fits wrote, the line through the same points
    let (old_map, map) = (old.time_map().unwrap(), m.time_map().unwrap());
    assert_eq!(old_map.times(), map.times());
    assert_eq!(old_map.values(), map.values());
    let (a, b) = map.range();
    for j in 0..=100 {
        let tau = a + (b - a) * j as f64 / 100.0;
        assert!((old_map.value(tau) - map.value(tau)).abs() < 1e-14, "{tau}");
    }
    assert_eq!(old.key_diagnostics(), m.key_diagnostics());
    let again = old.to_json().unwrap();
    assert!(again.contains("\"version\": 3"));
    assert_eq!(RationalMotion::from_json(&again).unwrap(), old);
    // a node whose knot does not increase, or a version 4 file with segments, is refused
    let mut json: serde_json::Value = serde_json::from_str(&m.to_json().unwrap()).unwrap();
    json["nodes"][3][0] = json["nodes"][2][0].clone();
    let e = RationalMotion::from_json(&serde_json::to_string(&json).unwrap()).unwrap_err();
    assert!(e.to_string().contains("do not increase strictly"), "{e}");
    let mut json: serde_json::Value = serde_json::from_str(&m.to_json().unwrap()).unwrap();
    json["segments"] = serde_json::from_str::<serde_json::Value>(&v3).unwrap()["segments"].clone();
    let e = RationalMotion::from_json(&serde_json::to_string(&json).unwrap()).unwrap_err();
    assert!(
        e.to_string().contains("neither segments nor a time map"),
        "{e}"
    );
    // the triple layout's: version 2
    let m = fitted_triples(&keys);
    let text = m.to_json().unwrap();
    assert!(text.contains("\"version\": 2") && text.contains("\"time_map\""));
    let back = RationalMotion::from_json(&text).unwrap();
    assert_eq!(back, m);
    assert_eq!(back.at_time(2.5).unwrap(), m.at_time(2.5).unwrap());
    // without times: version 1, no time map, and a clear error for times
    let m = fitted_triples(&untimed);
    assert!(m.to_json().unwrap().contains("\"version\": 1"));
    let e = m.at_time(1.0).unwrap_err();
    assert!(e.to_string().contains("has no times"), "{e}");
    // a time map that does not pass u = k at the start of segment k is refused
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json["time_map"]["u"][2] = serde_json::json!(1.0001);
    let shifted = serde_json::to_string(&json).unwrap();
    let e = RationalMotion::from_json(&shifted).unwrap_err();
    assert!(e.to_string().contains("u = k"), "{e}");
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

#[test]
fn given_linear_velocities_are_reproduced_per_time_unit() {
    // the tumbling body with times τ = s and the exact centre velocities as linear velocities
    let body = TumblingBody::new(6.0);
    let d = body.sample_uniform(17);
    let keys: Vec<Position> = (0..17)
        .map(|l| {
            let (_, dc) = body.center(d.s[l]);
            Position::from_quaternion(d.centers[l], d.rotations[l])
                .at_time(d.s[l])
                .with_velocity_quaternion(d.velocities[l])
                .with_linear_velocity(dc)
        })
        .collect();
    let m = fitted(&keys);
    for l in 0..17 {
        let tau = d.s[l];
        let (_, dc) = body.center(tau);
        let v = m.state_at_time(tau).unwrap().linear_velocity;
        assert!(
            (v - dc).norm() < 1e-9 * dc.norm(),
            "τ = {tau}: {v} against {dc}"
        );
    }
    // a tangent and a linear velocity on one position, or a linear velocity without times,
    // are refused
    let mut both = keys.clone();
    both[2].tangent = Some(Vector3::x());
    assert!(matches!(
        HermiteData::new(&both).unwrap_err(),
        Error::Time { position: 2, .. }
    ));
    let untimed: Vec<Position> = keys.iter().map(|k| Position { time: None, ..*k }).collect();
    let e = HermiteData::new(&untimed).unwrap_err();
    assert!(e.to_string().contains("per time unit"), "{e}");
}

#[test]
fn beta_from_the_speeds_is_a_named_method() {
    // in the triple layout, the default with times and speeds is method (e), recorded with
    // its β; asking for it gives the same motion, which a motion file reproduces
    let (body, keys) = timed(false);
    let m = fitted_triples(&keys);
    let Method::Speeds(Some(betas)) = &m.info().method else {
        panic!("recorded {:?}", m.info().method)
    };
    assert_eq!(betas.len(), keys.len());
    assert!(betas.iter().all(|b| *b > 0.0 && b.is_finite()));
    let data = HermiteData::new(&keys).unwrap();
    let asked = fit(
        &data,
        &FitOptions::DEFAULT.with_method(Method::Speeds(None)),
    )
    .unwrap();
    assert_eq!(asked, m);
    assert_eq!(asked.layout(), Layout::Triples);
    let text = m.to_json().unwrap();
    assert!(text.contains("\"method\": \"speeds\""));
    assert_eq!(RationalMotion::from_json(&text).unwrap(), m);
    // (T4): the centre's velocity in time at each key is its seven-point estimate, which
    // on this smooth body is close to the true velocity
    let velocities = data.linear_velocities().unwrap();
    for (l, k) in keys.iter().enumerate() {
        let tau = k.time.unwrap();
        let v = m.state_at_time(tau).unwrap().linear_velocity;
        let estimate = velocities[l].unwrap();
        assert!(
            (v - estimate).norm() < 1e-9 * estimate.norm(),
            "position {l}"
        );
        assert!(
            (v - body.center(tau).1).norm() < 2e-2 * estimate.norm(),
            "position {l}"
        );
    }
    // without times there are no speeds to take β from: a typed error saying what to do
    let untimed: Vec<Position> = keys.iter().map(|k| Position { time: None, ..*k }).collect();
    let e = fit(
        &HermiteData::new(&untimed).unwrap(),
        &FitOptions::DEFAULT.with_method(Method::Speeds(None)),
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::Options(_)) && e.to_string().contains("needs key times"),
        "{e}"
    );
    // nor in the translational part alone, which has no times
    let spline = rational_motion::spherical::SphericalSpline::fit_with(
        data.rotations(),
        &rational_motion::spherical::Spacing::of_rotations(data.rotations().rotations()),
        FitOptions::DEFAULT.mode,
    )
    .unwrap();
    let e = rational_motion::translation::fit(
        &spline,
        data.centers(),
        &FitOptions::DEFAULT.with_method(Method::Speeds(None)),
    )
    .unwrap_err();
    assert!(e.to_string().contains("needs the key times"), "{e}");
}

/// The centre's largest error in time of the not-a-knot cubic spline through the centres on
/// their times (SciPy's `CubicSpline` default, the parametric baseline with times): the cubic
/// Hermite interpolant with the spline's slopes, which poly's unit test checks against SciPy.
fn spline_on_times(body: &TumblingBody, times: &[f64], centres: &[Vector3<f64>]) -> f64 {
    let spacing: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let slopes = rational_motion_poly::spline_slopes(centres, &spacing);
    let mut worst: f64 = 0.0;
    for l in 0..times.len() - 1 {
        let h = spacing[l];
        for j in 0..=40 {
            let tau = times[l] + h * f64::from(j) / 40.0;
            let x = (tau - times[l]) / h;
            let (x2, x3) = (x * x, x * x * x);
            let p = centres[l] * (2.0 * x3 - 3.0 * x2 + 1.0)
                + slopes[l] * (h * (x3 - 2.0 * x2 + x))
                + centres[l + 1] * (-2.0 * x3 + 3.0 * x2)
                + slopes[l + 1] * (h * (x3 - x2));
            worst = worst.max((p - body.center(tau).0).norm());
        }
    }
    worst
}

/// `count` uneven key times on the tumbling body's range, τ_ℓ = 6 (ℓ/(n − 1))^1.3 (dense at
/// the start), as in the README's comparison.
fn uneven_times(count: usize) -> Vec<f64> {
    (0..count)
        .map(|l| 6.0 * (l as f64 / (count - 1) as f64).powf(1.3))
        .collect()
}

#[test]
fn with_times_the_centre_is_at_least_as_accurate_as_a_cubic_spline_on_the_times() {
    // uneven key times (τ = s, the keys at s = 6 (ℓ/16)^1.3): poses and times only; the
    // error measured in time, at the body's own time, like the spline's. The key layout's
    // centre is that spline up to its rational form, c = w/r with r = |q|² of the rotation:
    // equal to 0.2 % at 9 keys and closer at more (measured 1.0019, 1.0000, …)
    let body = TumblingBody::new(6.0);
    for count in [9usize, 17, 33, 65] {
        let s = uneven_times(count);
        let keys: Vec<Position> = s
            .iter()
            .map(|&t| Position::from_quaternion(body.center(t).0, body.rotation(t).0).at_time(t))
            .collect();
        let centres: Vec<Vector3<f64>> = keys.iter().map(|k| k.center).collect();
        let spline = spline_on_times(&body, &s, &centres);
        let k = fitted(&keys);
        let mut ours: f64 = 0.0;
        for j in 0..=3000 {
            let tau = 6.0 * f64::from(j) / 3000.0;
            let c = k.at_time(tau).unwrap().translation.vector;
            ours = ours.max((c - body.center(tau).0).norm());
        }
        println!("{count} keys, key layout: {ours:.4e} against the spline's {spline:.4e}");
        assert!(
            ours <= 1.005 * spline,
            "{count} keys: ours {ours:e}, spline {spline:e}"
        );
        let m = fitted_triples(&keys);
        // every segment's time map is its quintic here (smooth data)
        let map = m.time_map().unwrap();
        assert!(map.quintic_spans().iter().all(|q| *q), "{count} keys");
        let mut ours: f64 = 0.0;
        for j in 0..=3000 {
            let tau = 6.0 * f64::from(j) / 3000.0;
            let c = m.at_time(tau).unwrap().translation.vector;
            ours = ours.max((c - body.center(tau).0).norm());
        }
        println!(
            "{count} keys, triple layout: {ours:.2e}, not-a-knot cubic spline on the times {spline:.2e}"
        );
        // measured: 2.3e-3 / 6.9e-3, 1.7e-4 / 7.2e-4, 1.9e-6 / 5.3e-5, 2.9e-8 / 3.5e-6 at
        // 9, 17, 33, 65 keys (with five-point rotation estimates: 9.1e-3 at 9 keys, behind)
        assert!(
            ours <= spline,
            "{count} keys: ours {ours:e}, spline {spline:e}"
        );
    }
}

#[test]
fn with_given_velocities_the_centre_is_as_accurate_as_cubic_hermite_in_time() {
    // uneven times; exact angular velocities and centre velocities per time unit
    let body = TumblingBody::new(6.0);
    for count in [9usize, 17, 33, 65] {
        let s = uneven_times(count);
        let keys: Vec<Position> = s
            .iter()
            .map(|&t| {
                let (q, dq) = body.rotation(t);
                let (c, dc) = body.center(t);
                Position::from_quaternion(c, q)
                    .at_time(t)
                    .with_velocity_quaternion(dq)
                    .with_linear_velocity(dc)
            })
            .collect();
        let m = fitted(&keys);
        let (mut ours, mut hermite): (f64, f64) = (0.0, 0.0);
        for l in 0..count - 1 {
            let (t0, t1) = (s[l], s[l + 1]);
            let h = t1 - t0;
            let ((c0, d0), (c1, d1)) = (body.center(t0), body.center(t1));
            for j in 0..=40 {
                let tau = t0 + h * f64::from(j) / 40.0;
                let x = (tau - t0) / h;
                let (x2, x3) = (x * x, x * x * x);
                let p = c0 * (2.0 * x3 - 3.0 * x2 + 1.0)
                    + d0 * (h * (x3 - 2.0 * x2 + x))
                    + c1 * (-2.0 * x3 + 3.0 * x2)
                    + d1 * (h * (x3 - x2));
                let exact = body.center(tau).0;
                hermite = hermite.max((p - exact).norm());
                ours = ours.max((m.at_time(tau).unwrap().translation.vector - exact).norm());
            }
        }
        println!("{count} keys with velocities: ours {ours:.2e}, cubic Hermite {hermite:.2e}");
        // measured: 9.0e-4 / 1.0e-3, 1.9e-5 / 7.8e-5, 3.4e-7 / 5.1e-6, 5.6e-9 / 3.3e-7 at
        // 9, 17, 33, 65 keys (with the cubic time map of before: 1.9e-3 at 9 keys, behind)
        assert!(
            ours <= hermite,
            "{count} keys: ours {ours:e}, Hermite {hermite:e}"
        );
    }
}

/// A named motion: the key at position ℓ and time τ.
type Case = (&'static str, Box<dyn Fn(usize, f64) -> Position>);

#[test]
fn timed_degenerate_motions_fit_and_keep_their_rests_in_time() {
    // a slide at constant orientation, a turn about one axis, and a stop: 9 keys at uneven
    // times; the stop holds keys 2…4 (a segment at rest) of both centre and rotation
    let times: Vec<f64> = (0..9)
        .map(|l| 0.5 * f64::from(l) + 0.05 * f64::from(l * l))
        .collect();
    let axis = nalgebra::Unit::new_normalize(Vector3::new(0.3, -0.2, 1.0));
    let cases: [Case; 4] = [
        (
            // a rest over the second half of segment 1 only (keys 3 and 4 coincide)
            "half stop",
            Box::new(move |l, t| {
                let s = if l <= 2 {
                    t
                } else if l <= 4 {
                    1.5
                } else {
                    t - 1.5
                };
                let q = nalgebra::UnitQuaternion::from_axis_angle(&axis, 0.5 * s);
                Position::from_quaternion(Vector3::new(s, 0.2 * s * s, -s), q.into_inner())
            }),
        ),
        (
            "slide",
            Box::new(|_, t| {
                Position::from_quaternion(
                    Vector3::new(t, 0.3 * t * t, 0.0),
                    nalgebra::Quaternion::new(0.8, 0.0, 0.6, 0.0),
                )
            }),
        ),
        (
            "turn",
            Box::new(move |_, t| {
                let q = nalgebra::UnitQuaternion::from_axis_angle(&axis, 0.7 * t);
                Position::from_quaternion(Vector3::new(1.0, 2.0, 3.0), q.into_inner())
            }),
        ),
        (
            "stop",
            Box::new(move |l, t| {
                // moves, rests from key 2 to key 4, moves again
                let rest = 0.5 * 2.0 + 0.05 * 4.0; // τ₂
                let s = if l <= 2 {
                    t
                } else if l <= 4 {
                    rest
                } else {
                    t - (2.8 - rest)
                };
                let q = nalgebra::UnitQuaternion::from_axis_angle(&axis, 0.5 * s);
                Position::from_quaternion(Vector3::new(s, 0.2 * s * s, -s), q.into_inner())
            }),
        ),
    ];
    for (name, make) in &cases {
        let keys: Vec<Position> = times
            .iter()
            .enumerate()
            .map(|(l, t)| make(l, *t).at_time(*t))
            .collect();
        let m = fitted(&keys);
        for k in &keys {
            let pose = m.at_time(k.time.unwrap()).unwrap();
            let e = (pose.translation.vector - k.center).norm();
            assert!(e < 1e-12, "{name}: key at {}: {e:e}", k.time.unwrap());
        }
        for (tau, s) in rational_motion_tests::states_in_time(&m, 4000, name) {
            let pose = s.pose;
            match *name {
                "slide" => assert!(
                    pose.rotation
                        .angle_to(&nalgebra::UnitQuaternion::from_quaternion(keys[0].rotation))
                        < 1e-12,
                    "slide turns at {tau}"
                ),
                "turn" => {
                    assert!((pose.translation.vector - keys[0].center).norm() < 1e-12);
                    let r = pose.rotation.into_inner();
                    assert!(
                        r.imag().cross(&axis).norm() < 1e-12,
                        "turn leaves the axis at {tau}"
                    );
                }
                // a rest over half a segment cannot hold within it (a rational segment
                // constant on a subinterval is constant): its keys and finiteness only
                "half stop" => {}
                _ => {
                    if tau >= times[2] && tau <= times[4] {
                        assert!(
                            (pose.translation.vector - keys[2].center).norm() < 1e-9,
                            "stop moves at {tau}"
                        );
                        assert!(
                            pose.rotation
                                .angle_to(&nalgebra::UnitQuaternion::from_quaternion(
                                    keys[2].rotation
                                ))
                                < 1e-9,
                            "stop turns at {tau}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn batch_evaluation_at_times_is_at_time_to_the_bit_in_every_order_and_layout() {
    // poses_at_times_with starts each piece search at the previous time's piece (two
    // comparisons for increasing times); for any order it must be exactly at_time
    for (exact, name) in [(false, "key layout"), (true, "triple layout")] {
        let (_, keys) = timed(exact);
        let m = if exact {
            fitted_triples(&keys)
        } else {
            fitted(&keys)
        };
        let (a, b) = m.time_range().unwrap();
        let n = 2001;
        let increasing: Vec<f64> = (0..n)
            .map(|j| a + (b - a) * f64::from(j) / f64::from(n - 1))
            .collect();
        // decreasing, jumping back and forth, repeated, the key times themselves, odd length
        let mut shuffled: Vec<f64> = (0..n)
            .map(|j| increasing[(j * 7919) as usize % n as usize])
            .collect();
        shuffled.extend(increasing.iter().rev().take(11));
        shuffled.extend(keys.iter().filter_map(|p| p.time));
        shuffled.push(b);
        shuffled.push(a);
        for times in [&increasing, &shuffled] {
            let mut count = 0;
            m.poses_at_times_with(times, |i, pose| {
                assert_eq!(
                    pose,
                    m.at_time(times[i]).unwrap(),
                    "{name}: time {}",
                    times[i]
                );
                assert_eq!(i, count, "{name}: in order");
                count += 1;
            })
            .unwrap();
            assert_eq!(count, times.len(), "{name}");
        }
        // a bad time anywhere stops it before the first pose, naming its index
        let mut calls = 0;
        let e = m
            .poses_at_times_with(&[a, b, f64::NAN, a], |_, _| calls += 1)
            .unwrap_err();
        assert!(matches!(e, Error::TimeOutOfRange { index: 2, .. }), "{e:?}");
        assert_eq!(calls, 0);
        // the times as a user reads them back, never hundreds of digits
        let e = m.poses_at_times_with(&[a, -1e300], |_, _| ()).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("time 1 of the list, -1e300, is outside the motion's times"),
            "{e}"
        );
        let e = m.at_time(1e300).unwrap_err().to_string();
        assert!(
            e.starts_with("the time 1e300 is outside the motion's times")
                && e.ends_with("; give a time within them"),
            "{e}"
        );
    }
}

#[test]
fn a_timing_glitch_between_given_velocities_clamps_nothing_and_the_file_stays_version_5() {
    // a frame delivered late: key 8's time 0.1 ms after key 7's, its pose a whole step on
    // (maths (K6)); pose-only, the glitch clamps the estimated slopes at both knots, which
    // a version 5 file cannot rebuild, so the motion is written whole (version 4)
    let (body, mut keys) = timed(false);
    keys[8].time = Some(keys[7].time.unwrap() + 1e-4);
    let m = fitted(&keys);
    assert!(m.key_diagnostics().unwrap().glitch_clamped);
    let text = m.to_json().unwrap();
    assert!(text.contains("\"version\": 4"));
    assert_eq!(RationalMotion::from_json(&text).unwrap(), m);
    // with velocities given at both knots of the glitch, those clamp them already and the
    // glitch changes nothing: not glitch-clamped, version 5, and read back to the bit (the
    // fit used to call any glitch a clamp, the reader of its version 4 file not, and the
    // motion read back differed from the fitted one in that flag: found by the recorded-like
    // property test)
    for l in [7, 8] {
        let tau = keys[l].time.unwrap();
        let (q, dq) = body.rotation(tau);
        keys[l] = keys[l]
            .with_velocity_quaternion(dq * (1.0 / q.norm()))
            .with_linear_velocity(body.center(tau).1);
    }
    let m = fitted(&keys);
    assert!(!m.key_diagnostics().unwrap().glitch_clamped);
    let text = m.to_json().unwrap();
    assert!(text.contains("\"version\": 5"), "{}", &text[..200]);
    let back = RationalMotion::from_json(&text).unwrap();
    assert_eq!(back, m);
    assert_eq!(back.to_json().unwrap(), text);
    // and the same motion from its version 4 file (every node whole)
    assert_eq!(RationalMotion::from_json(&version_4(&m)).unwrap(), m);
}

/// The version 4 file of a key-layout motion `m` (what this build wrote before version 5):
/// version 5's with every node whole, `[s, Q, m, C, v]`.
fn version_4(m: &RationalMotion) -> String {
    let mut json: serde_json::Value = serde_json::from_str(&m.to_json().unwrap()).unwrap();
    let n = m.key_nodes().unwrap();
    let nodes: Vec<Vec<f64>> = (0..n.knots().len())
        .map(|k| {
            let (q, r) = (n.rotations()[k], n.rotation_slopes()[k]);
            let (c, v) = (n.centres()[k], n.centre_slopes()[k]);
            vec![
                n.knots()[k],
                q.w,
                q.i,
                q.j,
                q.k,
                r.w,
                r.i,
                r.j,
                r.k,
                c.x,
                c.y,
                c.z,
                v.x,
                v.y,
                v.z,
            ]
        })
        .collect();
    let obj = json.as_object_mut().unwrap();
    obj.insert("version".into(), 4.into());
    obj.insert("nodes".into(), serde_json::to_value(nodes).unwrap());
    serde_json::to_string(&json).unwrap()
}

/// The version 3 file of a key-layout motion `m` (what this build wrote before version 4),
/// formed from `m`'s parts: segment coefficients, the time map, the sources as words.
fn version_3(m: &RationalMotion) -> String {
    let mut json: serde_json::Value = serde_json::from_str(&m.to_json().unwrap()).unwrap();
    let obj = json.as_object_mut().unwrap();
    obj.remove("nodes");
    obj.insert("version".into(), 3.into());
    let word = |c: char| match c {
        'g' => "given",
        'e' => "estimated",
        'r' => "rest",
        _ => "chosen",
    };
    for field in ["rotation_sources", "centre_sources"] {
        let letters = obj["keys"][field].as_str().unwrap().to_string();
        obj["keys"][field] = letters.chars().map(word).collect::<Vec<_>>().into();
    }
    let map = m.time_map().unwrap();
    obj.insert(
        "time_map".into(),
        serde_json::json!({
            "times": map.times(),
            "u": map.values(),
            "slopes": map.slopes(),
        }),
    );
    let segments: Vec<serde_json::Value> = m
        .segments()
        .iter()
        .map(|s| {
            serde_json::json!({
                "q": s.q().coeffs.iter().map(|q| [q.w, q.i, q.j, q.k]).collect::<Vec<_>>(),
                "w": s.w().coeffs.iter().map(|w| [w.x, w.y, w.z]).collect::<Vec<_>>(),
                "r": s.r().coeffs,
            })
        })
        .collect();
    obj.insert("segments".into(), segments.into());
    serde_json::to_string(&json).unwrap()
}

/// Exact timed data of the helical test motion at `n` positions over τ ∈ [0, 6]: velocity
/// quaternions per time unit and, with `linear`, linear velocities.
fn helical_timed(
    n: usize,
    linear: bool,
) -> (rational_motion_testkit::HelicalMotion, Vec<Position>) {
    let body = rational_motion_testkit::HelicalMotion::new(3);
    let keys = (0..n)
        .map(|i| {
            let t = 6.0 * i as f64 / (n - 1) as f64;
            let (q, dq) = body.rotation(t);
            let (c, dc) = body.center(t);
            let p = Position::from_quaternion(c, q)
                .at_time(t)
                .with_velocity_quaternion(dq);
            if linear {
                p.with_linear_velocity(dc)
            } else {
                p
            }
        })
        .collect();
    (body, keys)
}

/// The largest rotation angle and centre distance between the motion and the body, in time.
fn error_in_time(m: &RationalMotion, body: &rational_motion_testkit::HelicalMotion) -> (f64, f64) {
    let (mut rotation, mut centre) = (0.0f64, 0.0f64);
    for j in 0..=3000 {
        let t = 6.0 * j as f64 / 3000.0;
        let p = m.at_time(t).unwrap();
        let (q, _) = body.rotation(t);
        let (c, _) = body.center(t);
        let q = nalgebra::UnitQuaternion::from_quaternion(q);
        rotation = rotation.max(p.rotation.angle_to(&q));
        centre = centre.max((p.translation.vector - c).norm());
    }
    (rotation, centre)
}

#[test]
fn exact_timed_data_at_an_even_count_are_as_accurate_as_at_an_odd_one() {
    // maths (K7): an even count takes the triple layout with an auxiliary middle in its last
    // interval; before, the key layout (order 4) was 10⁴ times less accurate at 66 positions
    for linear in [true, false] {
        let mut even_errors = Vec::new();
        for (odd, even) in [(17, 18), (33, 34), (65, 66)] {
            let (body, keys) = helical_timed(odd, linear);
            let (r_odd, c_odd) = error_in_time(&fitted(&keys), &body);
            let (body, keys) = helical_timed(even, linear);
            let m = fitted(&keys);
            assert_eq!(m.layout(), Layout::Triples);
            assert!(m.auxiliary_middle());
            assert_eq!(m.position_count(), even);
            assert_eq!(m.key_parameters().len(), even);
            assert_eq!(
                m.segment_positions(m.segment_count() - 1),
                (even - 2, even - 1)
            );
            let (r, c) = error_in_time(&m, &body);
            assert!(
                r < 2.0 * r_odd && c < 2.0 * c_odd,
                "{even} (linear velocities {linear}): {r:.2e} rad, {c:.2e} against {odd}: {r_odd:.2e}, {c_odd:.2e}"
            );
            even_errors.push((r, c));
            // through every position at its time, with its angular velocity
            for k in &keys {
                let tau = k.time.unwrap();
                let p = m.at_time(tau).unwrap();
                let q = nalgebra::UnitQuaternion::from_quaternion(k.rotation);
                assert!(p.rotation.angle_to(&q) < 1e-12, "τ = {tau}");
                assert!(
                    (p.translation.vector - k.center).norm() < 1e-12,
                    "τ = {tau}"
                );
                let (q, dq) = body.rotation(tau);
                let omega: Vector3<f64> = (dq * q.conjugate()).imag() * 2.0;
                let w = m.state_at_time(tau).unwrap().angular_velocity;
                assert!((w - omega).norm() < 1e-9 * omega.norm(), "τ = {tau}");
            }
        }
        // order ≈ 6: each doubling of the keys divides the error by well over 16 (order 4)
        for pair in even_errors.windows(2) {
            assert!(
                pair[0].0 / pair[1].0 > 40.0 && pair[0].1 / pair[1].1 > 40.0,
                "{even_errors:?}"
            );
        }
    }
    // the motion file says so and reads back
    let (_, keys) = helical_timed(18, true);
    let m = fitted(&keys);
    let text = m.to_json().unwrap();
    assert!(text.contains("\"auxiliary_middle\": true"), "{text:.400}");
    let back = RationalMotion::from_json(&text).unwrap();
    assert_eq!(back, m);
    assert_eq!(back.position_count(), 18);
}

/// The largest rotation angle and centre distance between an untimed motion and the body:
/// each sample's centre matched to the body's nearest point (its true parameter s, by a
/// golden-section search next to the previous sample's), the rotation compared there. An
/// untimed fit has its own parameter, so this is the error a parametrisation cannot hide: a
/// centre off the path, or a rotation out of step with it.
fn error_along_the_path(
    m: &RationalMotion,
    body: &rational_motion_testkit::HelicalMotion,
) -> (f64, f64) {
    let (a, b) = m.range();
    let (mut rotation, mut centre) = (0.0f64, 0.0f64);
    let mut s = 0.0;
    let samples = 1500;
    for j in 0..=samples {
        let p = m.pose(a + (b - a) * j as f64 / samples as f64).unwrap();
        let c = p.translation.vector;
        let distance = |s: f64| (body.center(s).0 - c).norm();
        // the body moves less than 0.05 in s between samples here (6 over 1500, times the
        // parametrisations' ratio, well below 10)
        let (mut lo, mut hi) = ((s - 0.05f64).max(0.0), (s + 0.05f64).min(6.0));
        for _ in 0..60 {
            let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
            if distance(m1) < distance(m2) {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        s = 0.5 * (lo + hi);
        centre = centre.max(distance(s));
        let q = nalgebra::UnitQuaternion::from_quaternion(body.rotation(s).0);
        rotation = rotation.max(p.rotation.angle_to(&q));
    }
    (rotation, centre)
}

#[test]
fn exact_untimed_data_at_an_even_count_are_as_accurate_as_at_an_odd_one() {
    // maths (K7) without times: the auxiliary middle from the odd fit of positions 1…n−1,
    // its velocities converted to the data's parameter by λ = du/ds; before, the key layout
    // (order 4) was 6× (rotation) and 300× (centre) less accurate at 66 even positions.
    // Evenly and unevenly spaced (s = 6 (ℓ/(n − 1))^1.3: the last intervals the longest)
    let body = rational_motion_testkit::HelicalMotion::new(3);
    let keys = |n: usize, power: f64| -> Vec<Position> {
        (0..n)
            .map(|i| {
                let s = 6.0 * (i as f64 / (n - 1) as f64).powf(power);
                let ((q, dq), (c, dc)) = (body.rotation(s), body.center(s));
                Position::from_quaternion(c, q)
                    .with_velocity_quaternion(dq)
                    .with_tangent(dc)
            })
            .collect()
    };
    for power in [1.0, 1.3] {
        for (odd, even) in [(17, 18), (65, 66)] {
            let (r_odd, c_odd) = error_along_the_path(&fitted(&keys(odd, power)), &body);
            let data = keys(even, power);
            let m = fitted(&data);
            assert_eq!(m.layout(), Layout::Triples, "{even}, power {power}");
            assert!(m.auxiliary_middle());
            assert_eq!(m.position_count(), even);
            let (r, c) = error_along_the_path(&m, &body);
            let options = FitOptions::DEFAULT.with_layout(Layout::Keys);
            let keyed = fit(&HermiteData::new(&data).unwrap(), &options).unwrap();
            let (r_keys, c_keys) = error_along_the_path(&keyed, &body);
            // and ahead of the key layout once the orders tell (6 against 4)
            let ahead = even < 60 || (r < r_keys && 10.0 * c < c_keys);
            assert!(
                r < 1.5 * r_odd && c < 1.5 * c_odd && ahead,
                "{even}, power {power}: {r:.2e} rad, {c:.2e} against {odd}: {r_odd:.2e}, {c_odd:.2e}, and the key layout's {r_keys:.2e}, {c_keys:.2e}"
            );
            // through every position, with its velocity's direction
            for (l, p) in data.iter().enumerate() {
                let u = m.key_parameters()[l];
                let pose = m.pose(u).unwrap();
                let q = nalgebra::UnitQuaternion::from_quaternion(p.rotation);
                assert!(pose.rotation.angle_to(&q) < 1e-12, "position {l}");
                assert!((pose.translation.vector - p.center).norm() < 1e-12);
            }
        }
    }
}

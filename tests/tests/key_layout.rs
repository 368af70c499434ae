//! The key layout on the inputs recorded data bring (maths §12): a change at one key stays
//! near it, every count from two fits with the same accuracy, given velocities are met or
//! refused naming the position, stops are stops.

use nalgebra::{Point3, UnitQuaternion, Vector3};
use rational_motion::quat::angular_velocity_fixed;
use rational_motion::{Error, FitOptions, HermiteData, Layout, Position, RationalMotion, fit};
use rational_motion_cli::check::check_report;
use rational_motion_testkit::TumblingBody;

/// `count` keys of the tumbling body at uniform times over its 6 s, poses and times only.
fn keys(count: usize) -> (TumblingBody, Vec<Position>) {
    let body = TumblingBody::new(6.0);
    let keys = (0..count)
        .map(|i| {
            let t = body.duration() * i as f64 / (count - 1) as f64;
            Position::from_quaternion(body.center(t).0, body.rotation(t).0).at_time(t)
        })
        .collect();
    (body, keys)
}

fn fitted(keys: &[Position]) -> RationalMotion {
    fit(&HermiteData::new(keys).unwrap(), &FitOptions::DEFAULT).unwrap()
}

/// The largest change between two motions over segment `k` (centre distance plus the
/// rotation angle times the body's size, 1 here).
fn change(a: &RationalMotion, b: &RationalMotion, k: usize) -> f64 {
    (0..=20)
        .map(|j| {
            let u = k as f64 + f64::from(j) / 20.0;
            let (p, q) = (a.pose(u).unwrap(), b.pose(u).unwrap());
            (p.translation.vector - q.translation.vector).norm() + p.rotation.angle_to(&q.rotation)
        })
        .fold(0.0, f64::max)
}

/// The largest error in time against the tumbling body (centre distance and rotation angle).
fn error_in_time(body: &TumblingBody, m: &RationalMotion) -> (f64, f64) {
    let (a, b) = m.time_range().unwrap();
    let (mut c, mut r) = (0.0f64, 0.0f64);
    for j in 0..=4000 {
        let t = a + (b - a) * f64::from(j) / 4000.0;
        let pose = m.at_time(t).unwrap();
        c = c.max((pose.translation.vector - body.center(t).0).norm());
        let q = UnitQuaternion::from_quaternion(body.rotation(t).0);
        r = r.max(pose.rotation.angle_to(&q));
    }
    (c, r)
}

#[test]
fn a_glitch_a_rest_or_a_repeated_pose_changes_the_motion_near_its_key() {
    let (_, base) = keys(41);
    let plain = fitted(&base);
    let j = 20;
    let mut glitch = base.clone();
    glitch[j].center += Vector3::new(0.05, -0.03, 0.02);
    glitch[j].rotation = (UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.05, 0.0))
        * UnitQuaternion::from_quaternion(glitch[j].rotation))
    .into_inner();
    let mut rest = base.clone();
    rest[j] = rest[j]
        .with_angular_velocity(Vector3::zeros())
        .with_linear_velocity(Vector3::zeros());
    let mut repeated = base.clone();
    repeated[j + 1] = Position {
        time: repeated[j + 1].time,
        ..repeated[j]
    };
    for (name, keys) in [
        ("glitch", glitch),
        ("rest", rest),
        ("repeated pose", repeated),
    ] {
        let m = fitted(&keys);
        // the segments touching the key (j − 1, j; with the repeated pose also j + 1), and
        // two segments away from them on either side
        let near = change(&plain, &m, j - 1).max(change(&plain, &m, j));
        let far = change(&plain, &m, j - 3).max(change(&plain, &m, j + 3));
        let farther = change(&plain, &m, j - 5).max(change(&plain, &m, j + 5));
        println!(
            "{name}: change {near:.2e} next to the key, {:.3} of it two segments away, {:.4} four away",
            far / near,
            farther / near
        );
        // a C² spline's influence decays by about 2 − √3 ≈ 0.27 per knot (maths §12):
        // measured 0.01–0.03 two segments away, 0.0007–0.002 four away
        assert!(
            far < 0.1 * near && farther < 0.01 * near,
            "{name}: {near:e} {far:e} {farther:e}"
        );
        // every key is still met at its time, and nothing swings
        for k in &keys {
            let pose = m.at_time(k.time.unwrap()).unwrap();
            assert!(
                (pose.translation.vector - k.center).norm() < 1e-12,
                "{name}"
            );
        }
        assert!(m.warnings().is_empty(), "{name}: {:?}", m.warnings());
    }
}

#[test]
fn every_count_fits_with_the_accuracy_of_its_neighbours() {
    // two keys: the straight line and the rotation's great-circle arc between them
    let (body, two) = keys(2);
    let m = fitted(&two);
    assert_eq!(m.segment_count(), 1);
    let mid = m.at_time(3.0).unwrap();
    let (c0, c1) = (two[0].center, two[1].center);
    assert!((mid.translation.vector - (c0 + c1) * 0.5).norm() < 1e-12);
    let (q0, q1) = (
        UnitQuaternion::from_quaternion(two[0].rotation),
        UnitQuaternion::from_quaternion(two[1].rotation),
    );
    // the chord's middle bisects the arc
    assert!((mid.rotation.angle_to(&q0) - mid.rotation.angle_to(&q1)).abs() < 1e-12);
    // even and odd counts alike: through every key at its time, C¹ for every body point,
    // and errors that follow the count (order 4)
    let corners =
        rational_motion::box_corners(&Point3::new(-0.5, -0.3, -0.2), &Point3::new(0.5, 0.3, 0.2));
    let mut errors = Vec::new();
    for n in [3usize, 4, 9, 10, 16, 17, 18, 33, 34] {
        let (_, k) = keys(n);
        let m = fitted(&k);
        assert_eq!(m.segment_count(), n - 1);
        for key in &k {
            let pose = m.at_time(key.time.unwrap()).unwrap();
            assert!((pose.translation.vector - key.center).norm() < 1e-12, "{n}");
        }
        for j in m.junctions(&corners) {
            assert!(
                j.center_angle < 1e-9 && j.worst_corner_angle < 1e-9,
                "{n}: {j:?}"
            );
        }
        // (three and four keys of this body turn by 2–3.6 rad per step: rightly flagged as
        // ambiguous turns)
        if n >= 9 {
            let report = check_report(&m, corners[0], corners[7]);
            assert!(report.ok, "{n}: {:?}", report.problems);
        }
        errors.push((n, error_in_time(&body, &m)));
    }
    println!("{errors:?}");
    for w in errors.windows(2) {
        let ((a, ea), (b, eb)) = (w[0], w[1]);
        if b == a + 1 && a >= 9 {
            // one key more: at most the (a/b)⁴ a fourth-order error gains, plus a margin
            let gain = (b as f64 / a as f64).powi(4);
            assert!(
                eb.0 <= 1.3 * ea.0 && ea.0 <= 1.3 * gain * eb.0,
                "{a}/{b}: {ea:?} {eb:?}"
            );
            assert!(
                eb.1 <= 1.3 * ea.1 && ea.1 <= 1.3 * gain * eb.1,
                "{a}/{b}: {ea:?} {eb:?}"
            );
        }
    }
}

#[test]
fn given_velocities_are_met_with_their_magnitude_or_refused_naming_the_position() {
    let (body, mut k) = keys(25);
    // exact angular and linear velocities at three keys (per time unit)
    for i in [0usize, 7, 12] {
        let t = k[i].time.unwrap();
        let (q, dq) = body.rotation(t);
        k[i] = k[i]
            .with_angular_velocity(angular_velocity_fixed(&q, &dq))
            .with_linear_velocity(body.center(t).1);
    }
    let m = fitted(&k);
    assert_eq!(m.layout(), Layout::Keys);
    for i in [0usize, 7, 12] {
        let t = k[i].time.unwrap();
        let s = m.state_at_time(t).unwrap();
        let (q, dq) = body.rotation(t);
        let w = angular_velocity_fixed(&q, &dq);
        assert!((s.angular_velocity - w).norm() < 1e-9 * w.norm(), "{i}");
        let v = body.center(t).1;
        assert!((s.linear_velocity - v).norm() < 1e-9 * v.norm(), "{i}");
        assert_eq!(
            m.key_diagnostics().unwrap().rotation_sources[i],
            rational_motion::spherical::VelocitySource::Given
        );
    }
    // a sign-flipped angular velocity, a reversed linear velocity: refused, naming them
    let mut flipped = k.clone();
    if let Some(rational_motion::Velocity::Fixed(w)) = flipped[7].velocity {
        flipped[7] = flipped[7].with_angular_velocity(-w);
    }
    let e = fit(&HermiteData::new(&flipped).unwrap(), &FitOptions::DEFAULT).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("position 7: the given angular velocity points 180° away"),
        "{e}"
    );
    let mut reversed = k.clone();
    reversed[12].linear_velocity = reversed[12].linear_velocity.map(|v| -v);
    let e = fit(&HermiteData::new(&reversed).unwrap(), &FitOptions::DEFAULT).unwrap_err();
    assert!(matches!(e, Error::KeyCenter(_)), "{e:?}");
    assert!(
        e.to_string()
            .starts_with("position 12: the given linear velocity points 180° away"),
        "{e}"
    );
    // without times only directions are data: met along them
    let untimed: Vec<Position> = k
        .iter()
        .map(|p| Position {
            time: None,
            linear_velocity: None,
            tangent: p.linear_velocity,
            ..*p
        })
        .collect();
    let m = fitted(&untimed);
    let u = m.key_parameters();
    for i in [7usize, 12] {
        let Some(rational_motion::Velocity::Fixed(w)) = untimed[i].velocity else {
            panic!()
        };
        let got = m.angular_velocity(u[i]).unwrap();
        assert!(got.cross(&w).norm() < 1e-12 * got.norm() * w.norm() && got.dot(&w) > 0.0);
        let v = untimed[i].tangent.unwrap();
        let got = m.linear_velocity(u[i]).unwrap();
        assert!(got.cross(&v).norm() < 1e-12 * got.norm() * v.norm() && got.dot(&v) > 0.0);
    }
}

#[test]
fn pose_only_input_is_never_told_to_drop_velocity_data() {
    // the hardest pose-only inputs there are: nearly opposite rotations between keys, a
    // stop, a repeated pose, two keys; all fit (at worst with a warning naming the turn)
    let z = |a: f64| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a);
    let cases: Vec<Vec<Position>> = vec![
        vec![
            Position::new([0.0, 0.0, 0.0], z(0.0)),
            Position::new([1.0, 0.0, 0.0], z(3.1)),
        ],
        (0..6)
            .map(|i| Position::new([f64::from(i), 0.0, 0.0], z(3.0 * f64::from(i))))
            .collect(),
        (0..5)
            .map(|i| Position::new([f64::from(i.min(2)), 0.0, 0.0], z(0.4 * f64::from(i))))
            .collect(),
    ];
    for (n, p) in cases.iter().enumerate() {
        for timed in [false, true] {
            let p: Vec<Position> = p
                .iter()
                .enumerate()
                .map(|(i, x)| if timed { x.at_time(i as f64) } else { *x })
                .collect();
            match fit(&HermiteData::new(&p).unwrap(), &FitOptions::DEFAULT) {
                Ok(m) => {
                    for w in m.warnings() {
                        assert!(!w.to_string().contains("velocity"), "case {n}: {w}");
                    }
                }
                Err(e) => panic!("case {n}, timed {timed}: {e}"),
            }
        }
    }
}

#[test]
fn a_gantry_slides_stops_and_turns_without_a_swing_a_warning_or_a_kink() {
    // slides 1 m along x at a constant orientation (smooth start and stop), then turns by
    // 90° about z in place; keys every 0.1 s with times, poses only
    let smooth = |x: f64| {
        let x = x.clamp(0.0, 1.0);
        x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)
    };
    let pose = |t: f64| {
        let c = Vector3::new(smooth(t), 0.2, 0.5);
        let r = UnitQuaternion::from_axis_angle(
            &Vector3::z_axis(),
            std::f64::consts::FRAC_PI_2 * smooth(t - 1.0),
        );
        (c, r)
    };
    let keys: Vec<Position> = (0..=20)
        .map(|i| {
            let t = 0.1 * f64::from(i);
            let (c, r) = pose(t);
            Position::new(c, r).at_time(t)
        })
        .collect();
    let m = fitted(&keys);
    assert!(m.warnings().is_empty(), "{:?}", m.warnings());
    let corners =
        rational_motion::box_corners(&Point3::new(-0.2, -0.1, 0.0), &Point3::new(0.2, 0.1, 0.1));
    let report = check_report(&m, corners[0], corners[7]);
    assert!(report.ok, "{:?}", report.problems);
    // accurate in time, and the centre never leaves [0, 1] along x by more than the
    // spline's error
    let (mut ce, mut re, mut lo, mut hi) = (0.0f64, 0.0f64, f64::INFINITY, f64::NEG_INFINITY);
    for j in 0..=2000 {
        let t = 2.0 * f64::from(j) / 2000.0;
        let p = m.at_time(t).unwrap();
        let (c, r) = pose(t);
        ce = ce.max((p.translation.vector - c).norm());
        re = re.max(p.rotation.angle_to(&r));
        lo = lo.min(p.translation.vector.x);
        hi = hi.max(p.translation.vector.x);
    }
    println!("gantry: centre error {ce:.2e}, rotation {re:.2e}, x in [{lo:.4}, {hi:.4}]");
    assert!(ce < 5e-3 && re < 5e-3, "{ce:e} {re:e}");
    assert!(lo > -5e-3 && hi < 1.0 + 5e-3, "{lo} {hi}");
}

//! The key layout on the inputs recorded data bring (maths §12): a change at one key stays
//! near it, every count from two fits with the same accuracy, given velocities are met or
//! refused naming the position, stops are stops.

use nalgebra::{Point3, UnitQuaternion, Vector3};
use rational_motion::quat::{angular_velocity_fixed, rotation_angle};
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

/// The largest change between two timed motions over the interval from position `k` to
/// `k + 1` (centre distance plus the rotation angle times the body's size, 1 here), at
/// equal times (an interval may be cut into pieces in one and not the other, maths (K8)).
fn change(a: &RationalMotion, b: &RationalMotion, k: usize) -> f64 {
    let u = a.key_parameters();
    let (t0, t1) = (
        a.time_at_parameter(u[k]).unwrap(),
        a.time_at_parameter(u[k + 1]).unwrap(),
    );
    (0..=20)
        .map(|j| {
            let t = t0 + (t1 - t0) * f64::from(j) / 20.0;
            let (p, q) = (a.at_time(t).unwrap(), b.at_time(t).unwrap());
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
        // a segment per interval, or several where an interval is cut into pieces (K8)
        assert_eq!(m.position_count(), n);
        assert!(m.segment_count() >= n - 1);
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

/// A property-test case (tests/proptest-regressions): a recorded-like motion that rests
/// between keys 7 and 8 (a repeated pose) and then darts on, 0.062 s to key 9 and 0.294 s to
/// the last. The centre's last run is closed by the rest's clamp two knots from the end;
/// not-a-knot made it one cubic from the rest, which swung 1.52 times the neighbours' box
/// past key 9. A short clamped run takes the secant at its free end (maths (K3)): the path
/// stays by its data, with no warning, and `check` passes.
#[test]
fn a_dart_after_a_rest_at_the_end_of_a_log_does_not_swing() {
    let data: [([f64; 3], [f64; 4], f64); 11] = [
        (
            [-0.9247550383910361, -2.8191967690600848, 2.232046410942706],
            [
                0.11720026577593363,
                -0.30271770935228737,
                -0.9374706751397085,
                -0.12559784791012168,
            ],
            0.0,
        ),
        (
            [-0.7914532870536228, -3.0742561877759957, 2.535683841165348],
            [
                0.10213268560349677,
                -0.30672232470439625,
                -0.9372629155380078,
                -0.13049351407844487,
            ],
            0.1980592074740427,
        ),
        (
            [-0.6401441264252743, -3.2816114579536273, 2.833240605514983],
            [
                0.08655598145352282,
                -0.31131544737277916,
                -0.9365104757647611,
                -0.13615756712193636,
            ],
            0.4033086171989707,
        ),
        (
            [-0.49667715302660803, -3.414507486146047, 3.0742505425499598],
            [
                0.07309649573764555,
                -0.31565810944490147,
                -0.9354066443804941,
                -0.14153186885422941,
            ],
            0.5825905342471402,
        ),
        (
            [-0.3027726187458326, -3.517651109000229, 3.3444695107523525],
            [
                0.05664973086479845,
                -0.3214568944028817,
                -0.9334589623837589,
                -0.14869646458217023,
            ],
            0.806289275014172,
        ),
        (
            [-0.1116039446317959, -3.552819532465324, 3.5566432809459148],
            [
                0.042121664373844604,
                -0.32706759632611276,
                -0.9311547640475076,
                -0.15557428519992172,
            ],
            1.0104424324952026,
        ),
        (
            [0.1667501995162115, -3.5167441886507995, 3.783900566211068],
            [
                0.023485620057467918,
                -0.3350329575197188,
                -0.9273194483573874,
                -0.16516653330580325,
            ],
            1.2858626476776465,
        ),
        (
            [0.3943989836870547, -3.430478170264558, 3.9082723992772004],
            [
                0.010127221558685505,
                -0.3413731659836337,
                -0.9238908834381093,
                -0.17259037177595285,
            ],
            1.496665956931206,
        ),
        (
            [0.3943989836870547, -3.430478170264558, 3.9082723992772004],
            [
                0.010127221558685505,
                -0.3413731659836337,
                -0.9238908834381093,
                -0.17259037177595285,
            ],
            1.6208483011226307,
        ),
        (
            [0.6048248676605357, -3.3174136602234947, 3.980790831919584],
            [
                -0.0009273041323472052,
                -0.3471059110387805,
                -0.9205669184895524,
                -0.1790898523413158,
            ],
            1.682877646917675,
        ),
        (
            [0.9525407807508346, -3.0807754199053776, 4.023274707175396],
            [
                -0.016846746280458014,
                -0.3563422711308508,
                -0.9148810114661611,
                -0.18902144799922338,
            ],
            1.9773698002329643,
        ),
    ];
    let keys: Vec<Position> = data
        .iter()
        .map(|(c, q, t)| {
            let q = nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]);
            Position::from_quaternion(Vector3::from(*c), q).at_time(*t)
        })
        .collect();
    let m = fitted(&keys);
    assert!(m.warnings().is_empty(), "{:?}", m.warnings());
    let report = check_report(
        &m,
        Point3::new(-0.5, -0.5, -0.5),
        Point3::new(0.5, 0.5, 0.5),
    );
    assert!(report.ok, "{:?}", report.problems);
    // segment 9 stays within the box of positions 7 to 10, give or take a tenth of its size
    let (lo, hi) = keys[7..].iter().fold(
        (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), k| (lo.inf(&k.center), hi.sup(&k.center)),
    );
    let size = (hi - lo).norm();
    for j in 0..=50 {
        let c = m.pose(9.0 + j as f64 / 50.0).unwrap().translation.vector;
        let outside = (c - hi).sup(&Vector3::zeros()) + (lo - c).sup(&Vector3::zeros());
        assert!(
            outside.norm() <= 0.1 * size,
            "u = 9 + {j}/50: {:.3} of the box",
            outside.norm() / size
        );
    }
    // the construction: the free end's velocity in time is the last interval's secant
    let (t9, t10) = (data[9].2, data[10].2);
    let secant = (keys[10].center - keys[9].center) / (t10 - t9);
    let end = m.state_at_time(t10).unwrap().linear_velocity;
    assert!(
        (end - secant).norm() <= 1e-9 * secant.norm(),
        "{end} against {secant}"
    );
}

/// The key layout's excursion warnings as the 65 samples of every segment give them
/// (maths §12, plausibility), computed here without the shortcut the library takes (a
/// segment whose centre's control points clear it is not sampled): each segment's largest
/// distance outside the box of its neighbouring positions beyond the sample's and the box's
/// centres' rounding (maths §2, the centre's rounding), over the box's size.
fn sampled_excursions(m: &RationalMotion) -> Vec<f64> {
    let segs = m.segments();
    let n = segs.len();
    let end = |l: usize| if l == n { 1.0 } else { 0.0 };
    let centres: Vec<Vector3<f64>> = (0..=n)
        .map(|l| segs[l.min(n - 1)].center_value(end(l)))
        .collect();
    let roundings: Vec<f64> = (0..=n)
        .map(|l| segs[l.min(n - 1)].center_rounding(end(l)))
        .collect();
    let (mut lo_all, mut hi_all) = (centres[0], centres[0]);
    for c in &centres {
        lo_all = lo_all.inf(c);
        hi_all = hi_all.sup(c);
    }
    let floor =
        1e-6 * (hi_all - lo_all).norm() + 1e-12 * lo_all.abs().max().max(hi_all.abs().max());
    (0..n)
        .map(|k| {
            let near = &centres[k.saturating_sub(1)..=(k + 2).min(n)];
            let (mut lo, mut hi) = (near[0], near[0]);
            for c in near {
                lo = lo.inf(c);
                hi = hi.sup(c);
            }
            let box_rounding = roundings[k.saturating_sub(1)..=(k + 2).min(n)]
                .iter()
                .fold(0.0f64, |m, r| m.max(*r));
            let outside = (0..=64)
                .map(|j| {
                    let t = f64::from(j) / 64.0;
                    let c = segs[k].center_value(t);
                    let d = (lo - c).sup(&(c - hi)).sup(&Vector3::zeros()).norm();
                    (d - segs[k].center_rounding(t) - box_rounding).max(0.0)
                })
                .fold(0.0f64, f64::max);
            outside / (hi - lo).norm().max(floor)
        })
        .collect()
}

#[test]
fn excursion_warnings_are_the_samples_own_and_a_stop_after_a_dash_overshoots() {
    // the last keys of a drone's log (EuRoC V1_02 every 50th pose, 0.25 s apart): it
    // darts 37 mm between two keys and stops; the C² spline (SciPy's CubicSpline too)
    // overshoots the last segment's box of 1.2 mm by about three times its size
    let stop: Vec<Position> = [
        [0.45912, 1.953353, 1.099414],
        [0.508069, 1.94475, 1.07454],
        [0.526541, 1.929029, 1.03894],
        [0.53164, 1.930551, 1.009566],
        [0.52878, 1.949754, 0.996382],
        [0.524496, 1.987168, 0.972394],
        [0.525687, 1.987277, 0.971678],
        [0.524964, 1.987142, 0.971484],
    ]
    .iter()
    .enumerate()
    .map(|(l, c)| {
        Position::new(Vector3::from(*c), UnitQuaternion::identity()).at_time(0.25 * l as f64)
    })
    .collect();
    let m = fitted(&stop);
    let w = m.warnings();
    let sampled = sampled_excursions(&m);
    assert!(
        matches!(w[..], [rational_motion::Warning::LocalExcursion { segment: 6, ratio, .. }] if (ratio - sampled[6]).abs() < 1e-12 && ratio > 2.5 && ratio < 3.5),
        "{w:?} {sampled:?}"
    );
    // on a recorded-like log (noise, rounding, holds, late frames), a random walk of
    // rotations and a tumbling body, the warned segments are exactly those whose samples
    // pass the limit (none within 1e-9 of it here, where rounding could decide)
    let log: Vec<Position> = rational_motion_tests::logs::synthetic_log(3000, 300.0, 3)
        .iter()
        .map(|p| Position::from_quaternion(p.center, p.rotation).at_time(p.time))
        .collect();
    let walk: Vec<Position> = (0..400)
        .map(|l| {
            let t = f64::from(l) * 0.05;
            let axis = Vector3::new(t.sin(), (1.3 * t).cos(), 0.4);
            Position::new(
                Vector3::new(t.cos(), (2.0 * t).sin(), 0.1 * t),
                UnitQuaternion::from_scaled_axis(axis * (0.7 * t)),
            )
        })
        .collect();
    for (name, keys) in [
        ("stop", stop),
        ("log", log),
        ("walk", walk),
        ("tumbling", keys(33).1),
    ] {
        let m = fitted(&keys);
        let warned: Vec<usize> = m
            .warnings()
            .iter()
            .filter(|w| matches!(w, rational_motion::Warning::LocalExcursion { .. }))
            .map(rational_motion::Warning::segment)
            .collect();
        let sampled = sampled_excursions(&m);
        assert!(sampled.iter().all(|r| (r - 1.0).abs() > 1e-9), "{name}");
        let over: Vec<usize> = (0..sampled.len()).filter(|k| sampled[*k] > 1.0).collect();
        assert_eq!(warned, over, "{name}");
    }
}

#[test]
fn a_tracking_gap_is_cut_into_pieces_whose_centre_is_the_spline_and_reads_back_to_the_bit() {
    // keys every 0.1 s of the tumbling body, with no key from 2.0 s to 4.0 s (a tracking
    // gap): over the gap the rotation turns far, r = |q|² varies and c = w/r strays from
    // the centre's spline (maths (K5)); the interval is cut into pieces (K8)
    let body = TumblingBody::new(6.0);
    let times: Vec<f64> = (0..=60)
        .map(|i| f64::from(i) * 0.1)
        .filter(|t| !(*t > 2.05 && *t < 3.95))
        .collect();
    let keys: Vec<Position> = times
        .iter()
        .map(|t| Position::from_quaternion(body.center(*t).0, body.rotation(*t).0).at_time(*t))
        .collect();
    let gap = times.iter().position(|t| *t > 2.05).unwrap() - 1; // the interval 2.0 → 4.0
    let m = fitted(&keys);
    let nodes = m.key_nodes().unwrap();
    let pieces = nodes.interval_pieces(gap);
    assert!(pieces > 1, "{:?}", nodes.pieces());
    assert_eq!(m.position_count(), keys.len());
    assert_eq!(
        m.segment_count(),
        keys.len() - 1
            + nodes
                .pieces()
                .iter()
                .map(|p| usize::from(*p) - 1)
                .sum::<usize>()
    );
    // the interval's own cubics from its two nodes: the rotation spline q and the centre
    // spline s (what the pieces restrict)
    let (k0, k1) = (gap, gap + 1);
    let h = nodes.knots()[k1] - nodes.knots()[k0];
    let (q0, m0, q1, m1) = (
        nodes.rotations()[k0],
        nodes.rotation_slopes()[k0] * h,
        nodes.rotations()[k1],
        nodes.rotation_slopes()[k1] * h,
    );
    let (c0, v0, c1, v1) = (
        nodes.centres()[k0],
        nodes.centre_slopes()[k0] * h,
        nodes.centres()[k1],
        nodes.centre_slopes()[k1] * h,
    );
    let hermite = |t: f64| {
        let (t2, t3) = (t * t, t * t * t);
        [
            2.0 * t3 - 3.0 * t2 + 1.0,
            t3 - 2.0 * t2 + t,
            -2.0 * t3 + 3.0 * t2,
            t3 - t2,
        ]
    };
    let extent = (c1 - c0).norm().max(v0.norm()).max(v1.norm());
    let (mut centre, mut rotation) = (0.0f64, 0.0f64);
    for j in 1..400 {
        let t = f64::from(j) / 400.0;
        let b = hermite(t);
        let s = c0 * b[0] + v0 * b[1] + c1 * b[2] + v1 * b[3];
        let q = q0 * b[0] + m0 * b[1] + q1 * b[2] + m1 * b[3];
        let pose = m.at_time(nodes.knots()[k0] + h * t).unwrap();
        centre = centre.max((pose.translation.vector - s).norm());
        rotation = rotation.max(pose.rotation.angle_to(&UnitQuaternion::from_quaternion(q)));
    }
    // the pieces' centre is the spline within PIECE_TARGET of the extent (the whole
    // interval strayed by more than PIECE_DEVIATION), the rotation is the interval's
    println!(
        "gap in {pieces} pieces: centre {:.2e} of the extent, rotation {rotation:.1e} rad",
        centre / extent
    );
    assert!(
        centre <= rational_motion::PIECE_TARGET * extent,
        "{centre:e} {extent:e}"
    );
    assert!(rotation < 1e-13, "{rotation:e}");
    // every position at its parameter and its time; C² at the pieces' knots (G¹ for every
    // body point with the same velocity on both sides); no warning, and `check` passes
    let u = m.key_parameters();
    for (l, k) in keys.iter().enumerate() {
        let at = m.pose(u[l]).unwrap();
        assert!((at.translation.vector - k.center).norm() < 1e-12, "{l}");
        assert_eq!(m.time_at_parameter(u[l]), k.time);
    }
    assert_eq!(u[gap + 1] - u[gap], pieces as f64);
    let corners =
        rational_motion::box_corners(&Point3::new(-0.5, -0.3, -0.2), &Point3::new(0.5, 0.3, 0.2));
    for j in m.junctions(&corners) {
        assert!(
            j.center_angle < 1e-9 && j.worst_corner_angle < 1e-9,
            "{j:?}"
        );
        // between two pieces of one interval (equal lengths) the speed per u is the same
        if j.u > u[gap] && j.u < u[gap + 1] {
            assert!((j.speed_ratio.unwrap() - 1.0).abs() < 1e-9, "{j:?}");
        }
    }
    assert!(m.warnings().is_empty(), "{:?}", m.warnings());
    let report = check_report(&m, corners[0], corners[7]);
    assert!(report.ok, "{:?}", report.problems);
    // the file keeps the position nodes and the cut: read back, the same motion to the bit
    let text = m.to_json().unwrap();
    assert!(
        text.contains(&format!("\"pieces\": [[{gap},{pieces}]]")),
        "{}",
        &text[..400]
    );
    let back = RationalMotion::from_json(&text).unwrap();
    assert_eq!(back, m);
    // without times (knots from the step sizes) the long step is cut the same way: the
    // poses are met at their parameters, and the file reads back to the bit
    let untimed: Vec<Position> = keys.iter().map(|k| Position { time: None, ..*k }).collect();
    let mu = fitted(&untimed);
    let cut = mu.key_nodes().unwrap().interval_pieces(gap);
    assert!(cut > 1, "{:?}", mu.key_nodes().unwrap().pieces());
    for (k, u) in untimed.iter().zip(mu.key_parameters()) {
        let at = mu.pose(u).unwrap();
        assert!((at.translation.vector - k.center).norm() < 1e-12);
        assert!(rotation_angle(at.rotation.quaternion(), &k.rotation) < 1e-12);
    }
    assert_eq!(
        RationalMotion::from_json(&mu.to_json().unwrap()).unwrap(),
        mu
    );
    // a count outside 1 … MAX_PIECES, or an interval past the last, is refused
    for (bad, why) in [
        (format!("[[{gap},9]]"), "1 to 8 pieces"),
        (
            "[[999,2]]".to_string(),
            "each interval between positions once",
        ),
    ] {
        let e = RationalMotion::from_json(&text.replace(&format!("[[{gap},{pieces}]]"), &bad))
            .unwrap_err();
        assert!(e.to_string().contains(why), "{e}");
    }
}

#[test]
fn a_body_turning_in_place_at_the_origin_has_no_excursion() {
    // an orientation-only log (an IMU's attitude: every centre written as 0, 0, 0): the
    // boxes around the positions have no size and the floor of their size none either, so
    // the ratio of a path that never leaves them was 0/0, warned as "NaN×" on every
    // segment, and `check` failed the motion; with or without times, and off the origin
    for (offset, timed) in [(0.0, true), (0.0, false), (1e3, true)] {
        let keys: Vec<Position> = (0..9)
            .map(|l| {
                let t = 0.1 * f64::from(l);
                let axis = Vector3::new(t.sin(), (1.3 * t).cos(), 0.4).normalize();
                let p = Position::new(
                    Vector3::repeat(offset),
                    UnitQuaternion::from_scaled_axis(axis * (1.5 * t)),
                );
                if timed { p.at_time(t) } else { p }
            })
            .collect();
        let m = fitted(&keys);
        assert_eq!(m.warnings(), Vec::new(), "{offset} {timed}");
        let report = check_report(&m, Point3::origin(), Point3::new(1.0, 1.0, 1.0));
        assert!(report.ok, "{offset} {timed}: {:?}", report.problems);
        // the source's layout through the same nine poses passes too
        let triples = fit(
            &HermiteData::new(&keys).unwrap(),
            &FitOptions::DEFAULT.with_layout(Layout::Triples),
        )
        .unwrap();
        assert_eq!(triples.warnings(), Vec::new(), "{offset} {timed}");
        let report = check_report(&triples, Point3::origin(), Point3::new(1.0, 1.0, 1.0));
        assert!(report.ok, "triples {offset} {timed}: {:?}", report.problems);
        for j in 0..=80 {
            let pose = m.pose(f64::from(j) / 10.0).unwrap();
            // held at the origin exactly, elsewhere to the rounding of c = w/r
            let off = (pose.translation.vector - Vector3::repeat(offset)).amax();
            assert!(
                off <= 1e-15 * offset,
                "{offset} {timed} u = {j}/10: {off:e}"
            );
        }
    }
}

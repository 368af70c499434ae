//! Every common motion fits (maths §4b): pose-only data of random smooth motions at large
//! steps, constant orientations, rotations about one axis, rests and turning from rest —
//! with every method and mode, pose-only and with explicit velocity data — and data a hair
//! from those give nearly the same motion. Impossible explicit data fail with the position
//! and what to do.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rational_motion::quat::rotation_angle;
use rational_motion::spherical::{SegmentError, SphericalError, VelocitySource};
use rational_motion::translation::{SegmentError as CentreSegmentError, TranslationError};
use rational_motion::{
    Coupling, Error, FitOptions, HermiteData, Layout, Method, Mode, Position, RationalMotion,
    box_corners, fit,
};
use rational_motion_testkit::SmoothMotion;

/// Every method, and both modes.
fn every_option() -> Vec<FitOptions> {
    let methods = [
        Method::FixedBeta(None),
        Method::Degree4,
        Method::Degree5(Coupling::Local),
        Method::Degree5(Coupling::Coupled),
        Method::Degree6(Coupling::Local),
        Method::Degree6(Coupling::Coupled),
    ];
    let mut out = Vec::new();
    for m in methods {
        for mode in [Mode::Lenient, Mode::Strict] {
            out.push(FitOptions::DEFAULT.with_method(m.clone()).with_mode(mode));
        }
    }
    out
}

/// The worst interpolation residual: the rotation angle at every position, and the centre's
/// distance relative to the data's size.
fn interpolation_residual(m: &RationalMotion, p: &[Position]) -> f64 {
    let size = p.iter().map(|x| x.center.norm()).fold(1.0, f64::max);
    let mut worst = 0.0f64;
    let u = m.key_parameters();
    assert_eq!(u.len(), p.len());
    for (pos, u) in p.iter().zip(u) {
        let pose = m.pose(u).unwrap();
        worst = worst.max(rotation_angle(pose.rotation.quaternion(), &pos.rotation));
        worst = worst.max((pose.translation.vector - pos.center).norm() / size);
    }
    worst
}

/// Fits and checks what every fit must satisfy: exact interpolation, rotational G¹ at every
/// junction, admissible segments, finite poses.
fn fit_and_check(name: &str, p: &[Position], options: &FitOptions) -> RationalMotion {
    let data = HermiteData::new(p).unwrap_or_else(|e| panic!("{name}: {e}"));
    let m = fit(&data, options).unwrap_or_else(|e| panic!("{name} {}: {e}", options.method));
    let r = interpolation_residual(&m, p);
    assert!(
        r <= 1e-12,
        "{name} {}: interpolation residual {r:e}",
        options.method
    );
    for j in m.junctions(&[]) {
        assert!(
            j.rotation_g1_residual <= 1e-8 && j.speed_ratio.is_none_or(|b| b > 0.0),
            "{name} {}: junction {j:?}",
            options.method
        );
    }
    assert!(m.diagnostics().iter().all(|d| d.admissible), "{name}");
    for u in m.uniform_parameters(9) {
        let pose = m.pose(u).unwrap();
        assert!(
            pose.translation.vector.iter().all(|x| x.is_finite())
                && pose.rotation.coords.iter().all(|x| x.is_finite()),
            "{name}: pose at {u}"
        );
    }
    m
}

/// Poses of a smooth random motion, spaced so that the rotation turns by about `step`
/// radians per key on average.
fn smooth_poses(seed: u64, step: f64, count: usize) -> Vec<Position> {
    let m = SmoothMotion::new(seed);
    let angle = |h: f64| {
        let d = m.sample_uniform(0.0, h, count);
        d.rotations
            .windows(2)
            .map(|w| rotation_angle(&w[0], &w[1]))
            .sum::<f64>()
            / (count - 1) as f64
    };
    let h = 0.1 * step / angle(0.1).max(1e-6);
    let d = m.sample_uniform(0.0, h, count);
    d.rotations
        .iter()
        .zip(&d.centers)
        .map(|(q, c)| Position::from_quaternion(*c, *q))
        .collect()
}

#[test]
fn pose_only_smooth_motions_always_fit_at_steps_up_to_a_radian() {
    // 150 seeded motions at each step size; the largest single steps exceed 1.7 rad. The
    // default (the key layout) and the triple layout fit every one
    let mut closed = [0usize; 3];
    let triples = FitOptions::DEFAULT.with_layout(Layout::Triples);
    for (s, step) in [0.15, 0.5, 1.0].into_iter().enumerate() {
        let mut largest = 0.0f64;
        for seed in 0..150 {
            let p = smooth_poses(seed, step, 9);
            for w in p.windows(2) {
                largest = largest.max(rotation_angle(&w[0].rotation, &w[1].rotation));
            }
            let name = format!("seed {seed} step {step}");
            let keys = fit_and_check(&name, &p, &FitOptions::DEFAULT);
            let k = keys.key_diagnostics().expect("the key layout");
            assert!(
                k.rotation_sources
                    .iter()
                    .all(|v| *v == VelocitySource::Estimated)
            );
            let m = fit_and_check(&name, &p, &triples);
            closed[s] += m.diagnostics().iter().filter(|d| d.closed_form).count();
            // the chosen and estimated directions are reported
            for d in m.diagnostics() {
                assert!(
                    d.velocity_sources
                        .iter()
                        .all(|v| matches!(v, VelocitySource::Estimated | VelocitySource::Chosen)),
                    "{d:?}"
                );
            }
        }
        println!(
            "step {step}: 150 of 150 fit in both layouts (largest step {largest:.2} rad); triple layout: {} of 600 segments by the closed form",
            closed[s]
        );
        assert!(largest > step);
    }
    // in the triple layout, smooth small steps mostly keep the closed form's accuracy
    assert!(closed[0] > 350, "{closed:?}");
}

#[test]
fn coupled_pose_only_fits_are_g1_for_every_body_point() {
    let corners = box_corners(&[-0.5, -0.3, -0.2].into(), &[0.5, 0.3, 0.2].into());
    for seed in 0..40 {
        for step in [0.3, 1.0] {
            let p = smooth_poses(seed, step, 9);
            for method in [
                Method::Degree5(Coupling::Coupled),
                Method::Degree6(Coupling::Coupled),
            ] {
                let m = fit_and_check("coupled", &p, &FitOptions::DEFAULT.with_method(method));
                for j in m.junctions(&corners) {
                    assert!(
                        j.worst_corner_angle < 1e-8 && j.center_angle < 1e-8,
                        "seed {seed} step {step}: {j:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_random_walk_of_rotations_fits() {
    // SciPy users' benchmark: Rotation.from_rotvec(cumsum(normal(0, 0.05))), refused before
    // ("t₂ = -7.51 is outside (0, 1)")
    let p = rational_motion_tests::random_walk(201, 3);
    fit_and_check("random walk", &p, &FitOptions::DEFAULT);
}

/// A box sliding along a bent path while it turns about `axis` by `angle(s)`, sampled at
/// nine parameters; with `explicit`, the exact angular velocities and tangents are given.
fn one_axis(
    axis: Vector3<f64>,
    angle: impl Fn(f64) -> (f64, f64),
    explicit: bool,
) -> Vec<Position> {
    let axis = nalgebra::Unit::new_normalize(axis);
    (0..9)
        .map(|i| {
            let s = i as f64 / 8.0;
            let (a, da) = angle(s);
            let c = Vector3::new(2.0 * s, 0.5 * s * s, 0.3 * s * s * s);
            let p = Position::new(c, UnitQuaternion::from_axis_angle(&axis, a));
            if explicit {
                p.with_angular_velocity(axis.into_inner() * da)
                    .with_tangent(Vector3::new(2.0, s, 0.9 * s * s))
            } else {
                p
            }
        })
        .collect()
}

#[test]
fn a_constant_orientation_stays_exactly_constant() {
    let q = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1);
    for explicit in [false, true] {
        let p: Vec<Position> = one_axis(Vector3::z(), |_| (0.0, 0.0), explicit)
            .into_iter()
            .map(|x| Position {
                rotation: *q.quaternion(),
                ..x
            })
            .collect();
        for options in every_option() {
            let m = fit_and_check("constant orientation", &p, &options);
            for u in m.uniform_parameters(11) {
                let r = m.quaternion(u).unwrap();
                // to the rounding of normalising a multiple of Q
                assert!(
                    rotation_angle(&r, q.quaternion()) <= 4.0 * f64::EPSILON,
                    "{u}: {r}"
                );
                assert!(m.angular_velocity(u).unwrap().norm() < 1e-15);
            }
            // t₂ follows the centre's chord lengths there (maths §4b)
            for (k, d) in m.diagnostics().iter().enumerate() {
                let a = (p[2 * k + 1].center - p[2 * k].center).norm();
                let b = (p[2 * k + 2].center - p[2 * k + 1].center).norm();
                assert!(
                    (d.t2 - a / (a + b)).abs() < 1e-12,
                    "{} vs {}",
                    d.t2,
                    a / (a + b)
                );
                assert!(
                    d.velocity_sources
                        .iter()
                        .all(|s| *s == VelocitySource::Rest),
                    "{d:?}"
                );
            }
        }
    }
}

#[test]
fn a_rotation_about_one_axis_stays_on_it() {
    // a quarter turn about z, unevenly, and a turn about a tilted axis
    for axis in [Vector3::z(), Vector3::new(0.3, -0.5, 0.8)] {
        let unit = axis.normalize();
        for explicit in [false, true] {
            let p = one_axis(
                axis,
                |s| {
                    (
                        1.57 * s + 0.2 * (3.0 * s).sin(),
                        1.57 + 0.6 * (3.0 * s).cos(),
                    )
                },
                explicit,
            );
            for options in every_option() {
                let m = fit_and_check("one axis", &p, &options);
                for u in m.uniform_parameters(11) {
                    let r = m.quaternion(u).unwrap();
                    // the vector part is parallel to the axis
                    let off = (r.imag() - unit * unit.dot(&r.imag())).norm() / r.norm();
                    assert!(
                        off < 1e-15,
                        "{axis} explicit {explicit} {} at {u}: {off:e}",
                        options.method
                    );
                }
            }
        }
    }
}

/// Stop and go: turning through positions 0–4, at rest (same pose) at 4, 5, 6, turning on.
fn stop_and_go() -> Vec<Position> {
    let angle = |i: usize| match i {
        0..=4 => 0.3 * i as f64,
        5 | 6 => 1.2,
        _ => 1.2 + 0.3 * (i - 6) as f64,
    };
    let centre = |i: usize| match i {
        0..=4 => Vector3::new(i as f64, 0.1 * (i * i) as f64, 0.02 * (i * i * i) as f64),
        5 | 6 => Vector3::new(4.0, 1.6, 1.28),
        _ => {
            let j = (i - 6) as f64;
            Vector3::new(4.0 + 0.2 * j * j, 1.6 + j, 1.28 + 0.05 * j * j * j)
        }
    };
    (0..11)
        .map(|i| {
            Position::new(
                centre(i),
                UnitQuaternion::from_euler_angles(0.2 * angle(i), 0.0, angle(i)),
            )
        })
        .collect()
}

#[test]
fn rests_hold_still_and_the_motion_turns_on() {
    let p = stop_and_go();
    // the key layout: segments 4 and 5 (positions 4–6) stand exactly still, and the body
    // stops at 4 and starts again at 6
    let m = fit_and_check("stop and go, keys", &p, &FitOptions::DEFAULT);
    for j in 0..=20 {
        let u = 4.0 + j as f64 / 10.0;
        let pose = m.pose(u).unwrap();
        assert!(rotation_angle(pose.rotation.quaternion(), &p[4].rotation) <= 4.0 * f64::EPSILON);
        assert!(
            (pose.translation.vector - p[4].center).norm() < 1e-12,
            "{u}"
        );
    }
    let k = m.key_diagnostics().unwrap();
    assert_eq!(k.rotation_sources[4..=6], [VelocitySource::Rest; 3]);
    for u in [3.5, 6.5] {
        assert!(m.linear_velocity(u).unwrap().norm() > 0.1);
    }
    for u in [4.0, 6.0] {
        assert!(m.linear_velocity(u).unwrap().norm() < 1e-12);
        assert!(m.angular_velocity(u).unwrap().norm() < 1e-12);
    }
    let junctions = m.junctions(&box_corners(&[0.0; 3].into(), &[1.0; 3].into()));
    assert!(junctions[3].rests && junctions[5].rests && !junctions[2].rests);
    for options in every_option() {
        if options.method == Method::Degree4 {
            // method (b) cannot hold the centre still
            let e = fit(&HermiteData::new(&p).unwrap(), &options).unwrap_err();
            assert!(
                matches!(
                    e,
                    Error::TranslationalPart(TranslationError::Segment {
                        segment: 1,
                        error: CentreSegmentError::RestForDegree4 { node: 2 }
                    })
                ),
                "{e:?}"
            );
            continue;
        }
        let m = fit_and_check("stop and go", &p, &options);
        // segment 2 (positions 4–6) stands exactly still
        for j in 0..=10 {
            let u = 2.0 + j as f64 / 10.0;
            let pose = m.pose(u).unwrap();
            assert!(
                rotation_angle(pose.rotation.quaternion(), &p[4].rotation) <= 4.0 * f64::EPSILON
            );
            assert!(
                (pose.translation.vector - p[4].center).norm() < 1e-12,
                "{u}"
            );
        }
        let d = &m.diagnostics()[2];
        assert_eq!(d.velocity_sources, [VelocitySource::Rest; 3]);
        assert_eq!(d.center_rests, [true; 3]);
        // and the velocity vanishes at the knots on both sides
        for u in [2.0, 3.0] {
            assert!(m.linear_velocity(u).unwrap().norm() < 1e-12);
            assert!(m.angular_velocity(u).unwrap().norm() < 1e-12);
        }
    }
}

#[test]
fn turning_from_a_given_rest() {
    // zero angular velocity given at position 0 (and zero tangent): the body starts from
    // rest; the other positions are poses only
    let mut p = one_axis(Vector3::new(0.2, 0.1, 1.0), |s| (s * s, 2.0 * s), false);
    for (i, x) in p.iter_mut().enumerate() {
        // a second, changing axis component so that the motion is not about one axis
        let tilt = UnitQuaternion::from_euler_angles(0.3 * (i as f64 / 8.0).powi(2), 0.0, 0.0);
        x.rotation = (tilt * UnitQuaternion::from_quaternion(x.rotation)).into_inner();
    }
    p[0] = p[0].with_angular_velocity(Vector3::zeros());
    for options in every_option() {
        if options.method == Method::Degree4 {
            continue; // forces β through (9): refuses the centre's rest (tested above)
        }
        let m = fit_and_check("from rest", &p, &options);
        assert_eq!(m.diagnostics()[0].velocity_sources[0], VelocitySource::Rest);
        assert!(m.angular_velocity(0.0).unwrap().norm() < 1e-14);
        assert!(m.angular_velocity(0.5).unwrap().norm() > 1e-2);
    }
}

#[test]
fn a_rest_at_the_middle_of_a_turning_segment_is_refused_with_advice() {
    // the worked example's motion turns about a changing axis; a rest given at position 3
    // (the middle of segment 1) with the velocities of its knots given admits no cubic
    let mut p = rational_motion_tests::spec_positions(&[0.0, 0.5, 1.0, 1.5, 2.0]);
    p[3] = p[3].with_angular_velocity(Vector3::zeros());
    // the default meets them in the key layout (the triple layout has no cubic for them)
    let m = fit(&HermiteData::new(&p).unwrap(), &FitOptions::DEFAULT).unwrap();
    assert_eq!(m.layout(), Layout::Keys);
    assert!(m.angular_velocity(m.key_parameters()[3]).unwrap().norm() < 1e-14);
    let triples = FitOptions::DEFAULT.with_layout(Layout::Triples);
    let e = fit(&HermiteData::new(&p).unwrap(), &triples).unwrap_err();
    assert!(
        matches!(
            e,
            Error::Spherical(SphericalError {
                segment: 1,
                error: SegmentError::Contradictory { .. }
            })
        ),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(
        text.starts_with("segment 1 (positions 2–4): the given velocities (or rests) of this segment contradict each other")
            && text.contains("put a knot (an even-numbered position) where the body rests"),
        "{text}"
    );
    // a rest at a knot is fine where the cubic is free to stop there: with the velocity of
    // the segment's other knot given as well, the conditions leave exactly one cubic (and
    // for these data it passes through the origin of ℍ, which is refused); with it chosen
    let mut p = rational_motion_tests::spec_positions(&[0.0, 0.5, 1.0, 1.5, 2.0]);
    for (i, x) in p.iter_mut().enumerate() {
        x.velocity = (i == 2).then_some(rational_motion::Velocity::Fixed(Vector3::zeros()));
    }
    fit_and_check("rest at a knot", &p, &FitOptions::DEFAULT);
}

/// One-axis poses with every rotation tilted about a random axis by `tilt` radians (the
/// pattern chosen by `seed`).
fn tilted(tilt: f64, seed: u64) -> Vec<Position> {
    let mut rng = StdRng::seed_from_u64(seed);
    one_axis(
        Vector3::z(),
        |s| (1.57 * s + 0.2 * (3.0 * s).sin(), 0.0),
        false,
    )
    .into_iter()
    .map(|x| {
        let axis = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let noise = UnitQuaternion::from_scaled_axis(axis.normalize() * tilt);
        Position {
            rotation: (noise * UnitQuaternion::from_quaternion(x.rotation)).into_inner(),
            ..x
        }
    })
    .collect()
}

/// The largest difference between two motions over the same parameter range: rotation
/// angle and centre distance.
fn difference(a: &RationalMotion, b: &RationalMotion) -> (f64, f64) {
    let (mut rot, mut centre) = (0.0f64, 0.0f64);
    for u in a.uniform_parameters(25) {
        let (pa, pb) = (a.pose(u).unwrap(), b.pose(u).unwrap());
        rot = rot.max(rotation_angle(
            pa.rotation.quaternion(),
            pb.rotation.quaternion(),
        ));
        centre = centre.max((pa.translation.vector - pb.translation.vector).norm());
    }
    (rot, centre)
}

#[test]
fn data_a_hair_from_one_axis_give_the_one_axis_motion() {
    let exact = tilted(0.0, 0);
    for options in [
        FitOptions::DEFAULT,
        FitOptions::DEFAULT.with_method(Method::Degree5(Coupling::Coupled)),
        FitOptions::DEFAULT.with_method(Method::Degree6(Coupling::Coupled)),
    ] {
        let reference = fit_and_check("one axis", &exact, &options);
        for tilt in [1e-7, 1e-9] {
            for pattern in [1, 2] {
                let m = fit_and_check("tilted", &tilted(tilt, pattern), &options);
                let (rot, centre) = difference(&reference, &m);
                println!(
                    "{} tilt {tilt:e} pattern {pattern}: rotation {rot:.1e} rad, centre {centre:.1e}",
                    options.method
                );
                assert!(
                    rot < 10.0 * tilt && centre < 10.0 * tilt,
                    "{rot:e} {centre:e}"
                );
                for (a, b) in reference.diagnostics().iter().zip(m.diagnostics()) {
                    assert!((a.t2 - b.t2).abs() < 10.0 * tilt, "{} {}", a.t2, b.t2);
                }
            }
        }
    }
}

#[test]
fn velocity_data_at_some_positions_are_honoured_exactly() {
    // the worked example's curves with the velocity given at 0, 3 and 4 only
    let full =
        rational_motion_tests::spec_positions(&[0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]);
    let mut p = full.clone();
    for (i, x) in p.iter_mut().enumerate() {
        if ![0, 3, 4].contains(&i) {
            x.velocity = None;
        }
        if i % 3 == 1 {
            x.tangent = None;
        }
    }
    for options in [
        FitOptions::DEFAULT,
        FitOptions::DEFAULT.with_method(Method::Degree6(Coupling::Coupled)),
    ] {
        let m = fit_and_check("partial", &p, &options);
        let data = HermiteData::new(&p).unwrap();
        let u = m.key_parameters();
        for pos in [0usize, 3, 4] {
            // the side the motion evaluates at a knot (the left, except at u = 0)
            let fitted = m.angular_velocity(u[pos]).unwrap();
            let u: Quaternion<f64> = data.rotations().given(pos).unwrap();
            let given = rational_motion::quat::angular_velocity_fixed(
                &data.rotations().rotations()[pos],
                &u,
            );
            let angle = fitted.cross(&given).norm().atan2(fitted.dot(&given));
            assert!(angle < 1e-12, "position {pos}: {angle:e}");
            let source = match m.key_diagnostics() {
                Some(k) => k.rotation_sources[pos],
                None => m.diagnostics()[pos / 2].velocity_sources[pos % 2],
            };
            assert_eq!(source, VelocitySource::Given);
        }
    }
}

#[test]
fn timed_pose_only_smooth_motions_always_fit() {
    // the motions above at uneven random times (intervals from 0.1 to 2, neighbours up to
    // 20 times apart): every fit succeeds in both layouts, passes its keys at their times,
    // and its map and velocities in time are increasing and finite
    let mut quintic = (0usize, 0usize);
    for (step, layout) in [0.15, 0.5, 1.0]
        .into_iter()
        .flat_map(|s| [(s, Layout::Auto), (s, Layout::Triples)])
    {
        for seed in 0..50 {
            let mut rng = StdRng::seed_from_u64(1000 + seed);
            let mut tau = 0.0;
            let p: Vec<Position> = smooth_poses(seed, step, 9)
                .into_iter()
                .map(|p| {
                    let at = tau;
                    tau += rng.random_range(0.1..2.0);
                    p.at_time(at)
                })
                .collect();
            let name = format!("seed {seed} step {step} {layout}");
            let m = fit(
                &HermiteData::new(&p).unwrap(),
                &FitOptions::DEFAULT.with_layout(layout),
            )
            .unwrap_or_else(|e| panic!("{name}: {e}"));
            let scale = p.iter().map(|k| k.center.norm()).fold(1.0f64, f64::max);
            for k in &p {
                let pose = m.at_time(k.time.unwrap()).unwrap();
                let e = (pose.translation.vector - k.center).norm();
                assert!(
                    e < 1e-9 * scale,
                    "{name}: key at {}: {e:e}",
                    k.time.unwrap()
                );
            }
            rational_motion_tests::states_in_time(&m, 2000, &name);
            if layout == Layout::Triples {
                let spans = m.time_map().unwrap().quintic_spans();
                quintic.0 += spans.iter().filter(|q| **q).count();
                quintic.1 += spans.len();
            }
        }
    }
    // in the triple layout, random times make the timing itself rough: measured 264 of 600
    // spans quintic, the others keep their (increasing) cubics (the key layout's map is
    // linear on every segment)
    println!("{} of {} segments' time maps quintic", quintic.0, quintic.1);
    assert!(quintic.0 > 0 && quintic.0 < quintic.1, "{quintic:?}");
}

#[test]
fn the_energy_minimisers_keep_every_beta_above_its_floor() {
    // random smooth pose-only motions at 0.3 and 1 rad per key: without the floors 30 of 120
    // coupled degree-5 fits ended with β ≤ 0 somewhere (maths, β floors); now none, with
    // every energy minimiser, and every β at least its floor
    for method in [
        Method::Degree5(Coupling::Local),
        Method::Degree5(Coupling::Coupled),
        Method::Degree6(Coupling::Local),
        Method::Degree6(Coupling::Coupled),
    ] {
        for seed in 0..60 {
            for step in [0.3, 1.0] {
                let p = smooth_poses(seed, step, 9);
                let m = fit(
                    &HermiteData::new(&p).unwrap(),
                    &FitOptions::DEFAULT.with_method(method.clone()),
                )
                .unwrap();
                // each segment's floors, and per position the smaller of its two segments'
                // (what the coupled mode shares)
                let floors: Vec<[f64; 3]> = m
                    .diagnostics()
                    .iter()
                    .enumerate()
                    .map(|(k, d)| {
                        let chord = (p[2 * k + 1].center - p[2 * k].center).norm()
                            + (p[2 * k + 2].center - p[2 * k + 1].center).norm();
                        d.phi
                            .map(|phi| rational_motion::translation::BETA_FLOOR * chord / phi)
                    })
                    .collect();
                for (k, d) in m.diagnostics().iter().enumerate() {
                    for i in 0..3 {
                        if !d.center_rests[i] && d.phi[i] > 0.0 {
                            let mut floor = floors[k][i];
                            if method.coupling() == Coupling::Coupled {
                                if i == 0 && k > 0 {
                                    floor = floor.min(floors[k - 1][2]);
                                }
                                if i == 2 && k + 1 < floors.len() {
                                    floor = floor.min(floors[k + 1][0]);
                                }
                            }
                            assert!(
                                d.beta[i] >= floor * (1.0 - 1e-12),
                                "{method} seed {seed} step {step} segment {k} node {i}: β = {} below {floor}",
                                d.beta[i]
                            );
                        }
                    }
                    assert!(d.nonpositive_beta.iter().all(|b| !b));
                }
                // and every junction G¹ for the centre
                for j in m.junctions(&[]) {
                    assert!(j.center_angle < 1e-8, "{method} seed {seed}: {j:?}");
                }
            }
        }
    }
}

#[test]
fn dense_exact_derivative_data_fit_by_the_closed_form() {
    // the source's case at 1 217 and 2 001 keys: determinants below 1e-13 of their column
    // norms (they shrink like the spacing's sixth power) were routed to the minimal-energy
    // construction, whose fixed t₂ over-determined the segment ("velocities contradict each
    // other" at residuals of 1e-10 … 4e-9). The closed form in double-double is exact there.
    let body = rational_motion_testkit::TumblingBody::new(6.0);
    for n in [1217usize, 2001] {
        let d = body.sample_uniform(n);
        let m = fit(
            &HermiteData::new(&rational_motion_tests::positions(&d)).unwrap(),
            &FitOptions::DEFAULT,
        )
        .unwrap_or_else(|e| panic!("{n} keys: {e}"));
        assert!(m.diagnostics().iter().all(|s| s.closed_form), "{n}");
        let mut worst = 0.0f64;
        for (k, _) in m.diagnostics().iter().enumerate() {
            let (s0, s1) = (d.s[2 * k], d.s[2 * k + 2]);
            for j in 0..=4 {
                let p = m.pose(k as f64 + f64::from(j) / 4.0).unwrap();
                let (e, _) = rational_motion_testkit::distance_to_path(
                    &p.translation.vector,
                    |x| body.center(x).0,
                    s0,
                    s1,
                );
                worst = worst.max(e);
            }
        }
        assert!(worst < 1e-12, "{n} keys: centre {worst:e}");
    }
    // and the smooth random motion that also failed (a given velocity "against the turn")
    let d = SmoothMotion::new(3).sample_uniform(0.0, 0.01, 2001);
    fit(
        &HermiteData::new(&rational_motion_tests::positions(&d)).unwrap(),
        &FitOptions::DEFAULT,
    )
    .unwrap();
}

/// Noisy tracking data as the review's: a body on a circle of radius 1 at 100 Hz with Unix
/// times, orientation noise `noise` rad per axis and centre noise a tenth of it (seeded).
fn noisy_circle(noise: f64, count: usize, seed: u64) -> Vec<Position> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut normal = move || {
        let (a, b): (f64, f64) = (rng.random_range(1e-300..1.0), rng.random_range(0.0..1.0));
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    };
    (0..count)
        .map(|i| {
            let t = 0.01 * i as f64;
            let r = UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, 0.5 * t))
                * UnitQuaternion::from_scaled_axis(Vector3::new(0.3 * t.sin(), 0.0, 0.0))
                * UnitQuaternion::from_scaled_axis(
                    Vector3::new(normal(), normal(), normal()) * noise,
                );
            let c = Vector3::new(
                (0.5 * t).cos() + 0.1 * noise * normal(),
                (0.5 * t).sin() + 0.1 * noise * normal(),
                0.05 * t,
            );
            Position::new(c, r).at_time(1.7e9 + t)
        })
        .collect()
}

#[test]
fn the_energy_integrals_converge_on_noisy_data_in_the_triple_layout() {
    // the triple layout on noisy tracking data swings (warned), and its wildest segments'
    // integrands are spikes the adaptive rule's 64 subintervals could not resolve: "the
    // energy integrals did not converge" for every method. Split into 16 and 256 pieces
    // (maths §9) they do, to at most FALLBACK_RELATIVE_ERROR, recorded per segment
    let mut fits = 0;
    // the review's 257 poses (tests/data/noisy-circle-257.json: NumPy's seed 3, from
    // t = 3.84 s, where segment 85 did not converge) and six draws of our own
    let recorded =
        rational_motion::format::positions_from_json(include_str!("../data/noisy-circle-257.json"))
            .unwrap();
    for seed in 0..7 {
        let p = if seed == 6 {
            recorded.clone()
        } else {
            noisy_circle(1e-3, 257, seed)
        };
        let data = HermiteData::new(&p).unwrap();
        for method in [
            Method::Natural,
            Method::FixedBeta(None),
            Method::Degree5(Coupling::Coupled),
            Method::Degree6(Coupling::Local),
        ] {
            let options = FitOptions::DEFAULT
                .with_layout(Layout::Triples)
                .with_method(method.clone());
            let m = fit(&data, &options).unwrap_or_else(|e| panic!("seed {seed} {method}: {e}"));
            for d in m.diagnostics() {
                assert!(
                    d.energy.error
                        <= rational_motion::translation::FALLBACK_RELATIVE_ERROR
                            * d.energy.total.abs().max(1e-300)
                            * 2.0
                            + 1e-300,
                    "seed {seed} {method}: {:?}",
                    d.energy
                );
            }
            fits += 1;
        }
        // the default (the key layout) neither swings nor integrates anything
        let m = fit(&data, &FitOptions::DEFAULT).unwrap();
        assert!(m.warnings().is_empty(), "seed {seed}: {:?}", m.warnings());
    }
    assert_eq!(fits, 28);
}

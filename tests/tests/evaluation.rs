//! Evaluating a fitted motion: poses, body points, velocities, batch sampling.

use nalgebra::{Isometry3, Point3, UnitQuaternion};
use rational_motion::poly::OutOfRange;
use rational_motion::{Coupling, Error, FitOptions, HermiteData, Method, RationalMotion, fit};
use rational_motion_tests::five_positions;

fn motion(method: Method) -> (HermiteData, RationalMotion) {
    let data = five_positions();
    let m = fit(&data, &FitOptions::DEFAULT.with_method(method)).unwrap();
    (data, m)
}

#[test]
fn the_motion_passes_through_the_data() {
    for method in [
        Method::FixedBeta(None),
        Method::Degree4,
        Method::Degree5(Coupling::Local),
        Method::Degree6(Coupling::Local),
    ] {
        let (data, m) = motion(method);
        assert_eq!(m.segment_count(), 2);
        assert_eq!(m.range(), (0.0, 2.0));
        for (k, d) in m.diagnostics().iter().enumerate() {
            for (i, t) in [0.0, d.t2, 1.0].into_iter().enumerate() {
                let p = 2 * k + i;
                let pose = m.pose(k as f64 + t).unwrap();
                assert!((pose.translation.vector - data.centers().centers()[p]).norm() < 1e-12);
                let q = UnitQuaternion::from_quaternion(data.rotations().rotations()[p]);
                assert!(pose.rotation.angle_to(&q) < 1e-13);
                let (r, c) = m.rotation_translation(k as f64 + t).unwrap();
                assert!(
                    (r - q.to_rotation_matrix().matrix()).norm() < 1e-13
                        && (c - pose.translation.vector).norm() == 0.0
                );
            }
        }
    }
}

#[test]
fn velocities_match_finite_differences() {
    let (_, m) = motion(Method::Degree6(Coupling::Coupled));
    let p = Point3::new(0.3, -0.2, 0.5);
    let h = 1e-6;
    for u in [0.2, 0.9, 1.4, 1.8] {
        let fd = (m.point(u + h, p).unwrap() - m.point(u - h, p).unwrap()) / (2.0 * h);
        let v = m.point_velocity(u, p).unwrap();
        assert!(
            (fd - v).norm() < 1e-7 * v.norm().max(1.0),
            "u = {u}: {fd} vs {v}"
        );
        let fdc = (m.pose(u + h).unwrap().translation.vector
            - m.pose(u - h).unwrap().translation.vector)
            / (2.0 * h);
        assert!((fdc - m.linear_velocity(u).unwrap()).norm() < 1e-7 * fdc.norm().max(1.0));
        let r0 = m.pose(u - h).unwrap().rotation.to_rotation_matrix();
        let r1 = m.pose(u + h).unwrap().rotation.to_rotation_matrix();
        let rdot = (r1.matrix() - r0.matrix()) / (2.0 * h);
        let w = m.angular_velocity(u).unwrap();
        let r = m.pose(u).unwrap().rotation.to_rotation_matrix();
        assert!((rdot - w.cross_matrix() * r.matrix()).norm() < 1e-7 * w.norm().max(1.0));
        let wb = m.angular_velocity_body(u).unwrap();
        assert!((r * wb - w).norm() < 1e-13 * w.norm().max(1.0));
        let st = m.state(u).unwrap();
        assert_eq!(st.pose, m.pose(u).unwrap());
        assert!((st.angular_velocity - w).norm() < 1e-15 * w.norm().max(1.0));
        // the point of the body is pose · p̂
        let q = m.quaternion(u).unwrap();
        assert!(
            (m.point(u, p).unwrap().coords
                - (m.pose(u).unwrap().translation.vector
                    + rational_motion::quat::chi(&q) * p.coords))
                .norm()
                < 1e-14
        );
    }
}

#[test]
fn batch_sampling_into_buffers() {
    let (_, m) = motion(Method::Degree5(Coupling::Local));
    let us: Vec<f64> = m.uniform_parameters(4).collect();
    assert_eq!(us.len(), 9);
    assert_eq!(us[4], 1.0);
    assert_eq!(us[8], 2.0);
    let mut a = vec![Isometry3::identity(); 9];
    let mut b = vec![Isometry3::identity(); 9];
    m.sample_into(&us, &mut a).unwrap();
    m.sample_uniform_into(4, &mut b).unwrap();
    for (i, u) in us.iter().enumerate() {
        assert_eq!(a[i], m.pose(*u).unwrap());
        assert!(
            (a[i].translation.vector - b[i].translation.vector).norm() < 1e-14,
            "u = {u}"
        );
    }
    let mut short = vec![Isometry3::identity(); 8];
    assert_eq!(
        m.sample_uniform_into(4, &mut short).unwrap_err(),
        Error::BufferLength {
            given: 8,
            expected: 9
        }
    );
    assert_eq!(
        m.sample_into(&us, &mut short).unwrap_err(),
        Error::BufferLength {
            given: 8,
            expected: 9
        }
    );
    let bad = [0.5, 2.5];
    let mut two = vec![Isometry3::identity(); 2];
    assert_eq!(
        m.sample_into(&bad, &mut two),
        Err(Error::OutOfRange(OutOfRange {
            u: 2.5,
            segments: 2
        }))
    );
    // refused before any pose is computed
    assert_eq!(two, vec![Isometry3::identity(); 2]);
}

/// Parameters a batch meets: dense increasing ones with every knot, 0 and N (runs on one
/// segment, the vector path), then shuffled, repeated, decreasing, odd in length (runs of
/// one, the scalar path), and the knots alone.
fn batch_parameters(segments: usize) -> Vec<f64> {
    let n = segments as f64;
    let dense: Vec<f64> = (0..=segments * 37).map(|j| j as f64 / 37.0).collect();
    let mut us = dense.clone();
    us.extend((0..dense.len()).map(|j| dense[(j * 7919) % dense.len()]));
    us.extend([0.0, 0.0, n, n, 1.0, 1.0, 0.5, 0.25, n - 1e-15, 1.0 + 1e-15]);
    us.extend(dense.iter().rev().take(13));
    us.extend((0..=segments).map(|k| k as f64));
    us
}

#[test]
fn batch_evaluation_is_the_one_at_a_time_evaluation_to_the_bit() {
    // the batches run the poses of a segment side by side on the vector instructions
    // (AVX2 where the processor has it): the same operations as `pose`, so the same bits
    let long = rational_motion_tests::positions(
        &rational_motion_testkit::HelicalMotion::new(1).sample_uniform(0.4, 65),
    );
    let poses_only: Vec<rational_motion::Position> = long
        .iter()
        .map(|p| rational_motion::Position::from_quaternion(p.center, p.rotation))
        .collect();
    let motions = [
        motion(Method::Degree5(Coupling::Local)).1,
        fit(&HermiteData::new(&long).unwrap(), &FitOptions::DEFAULT).unwrap(),
        fit(
            &HermiteData::new(&poses_only).unwrap(),
            &FitOptions::DEFAULT,
        )
        .unwrap(),
    ];
    for m in &motions {
        let name = format!("{:?} layout, {} segments", m.layout(), m.segment_count());
        let us = batch_parameters(m.segment_count());
        let mut poses = vec![Isometry3::identity(); us.len()];
        m.poses_into(&us, &mut poses).unwrap();
        let body = Point3::new(0.3, -0.2, 0.1);
        let mut points = vec![Point3::origin(); us.len()];
        m.points_into(&us, body, &mut points).unwrap();
        let mut states = vec![m.state(0.0).unwrap(); us.len()];
        m.states_into(&us, &mut states).unwrap();
        for (i, u) in us.iter().enumerate() {
            assert_eq!(poses[i], m.pose(*u).unwrap(), "{name}: pose at u = {u}");
            assert_eq!(
                points[i],
                m.point(*u, body).unwrap(),
                "{name}: point at u = {u}"
            );
            assert_eq!(states[i], m.state(*u).unwrap(), "{name}: state at u = {u}");
        }
        // the uniform samples: segment s at t = j/K, the last pose at the end
        let k = 7;
        let mut uniform = vec![Isometry3::identity(); m.segment_count() * k + 1];
        m.sample_uniform_into(k, &mut uniform).unwrap();
        for (s, segment) in m.segments().iter().enumerate() {
            for j in 0..k {
                let t = j as f64 * (1.0 / k as f64); // as the sampler steps
                assert_eq!(uniform[s * k + j], segment.pose(t), "{name}");
            }
        }
        assert_eq!(
            *uniform.last().unwrap(),
            m.segments().last().unwrap().pose(1.0)
        );
        // a bad parameter anywhere: refused, naming it, nothing written
        let mut bad = us.clone();
        bad[us.len() / 2] = f64::NAN;
        let before = poses.clone();
        assert!(matches!(
            m.poses_into(&bad, &mut poses),
            Err(Error::OutOfRange(OutOfRange { u, .. })) if u.is_nan()
        ));
        assert_eq!(poses, before, "{name}");
        assert!(m.points_into(&bad, body, &mut points).is_err());
        assert!(m.states_into(&bad, &mut states).is_err());
        assert!(matches!(
            m.states_into(&us[1..], &mut states),
            Err(Error::BufferLength { .. })
        ));
    }
}

#[test]
fn parameters_outside_the_range() {
    let (_, m) = motion(Method::Degree5(Coupling::Local));
    for u in [-0.1, 2.0001, f64::NAN] {
        assert!(matches!(
            m.pose(u),
            Err(Error::OutOfRange(OutOfRange { segments: 2, .. }))
        ));
    }
    assert_eq!(
        m.pose(3.0).unwrap_err().to_string(),
        "parameter u = 3 is outside the range [0, 2]"
    );
    assert_eq!(m.locate(0.0).unwrap(), (0, 0.0));
    assert_eq!(m.locate(-0.0).unwrap(), (0, 0.0));
    assert_eq!(m.locate(0.25).unwrap(), (0, 0.25));
    assert_eq!(m.locate(1.0).unwrap(), (0, 1.0)); // u = k is the end of segment k
    let after = 1.0 + f64::EPSILON;
    assert_eq!(m.locate(after).unwrap(), (1, f64::EPSILON));
    assert_eq!(m.locate(1.5).unwrap(), (1, 0.5));
    assert_eq!(m.locate(2.0).unwrap(), (1, 1.0));
    assert!(std::mem::size_of::<rational_motion::MotionSegment>() <= 512);
}

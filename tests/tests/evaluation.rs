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

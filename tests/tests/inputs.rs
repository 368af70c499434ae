//! Input validation and preparation through the facade: one validator, `HermiteData::new`,
//! whose errors come from the layer that owns each check.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rational_motion::quat::{angular_velocity_body, angular_velocity_fixed};
use rational_motion::spherical::KeyError;
use rational_motion::translation::CenterKeyError;
use rational_motion::{Error, HermiteData, Position, Velocity};
use rational_motion_tests::{given_velocities, spec_positions};

fn five() -> Vec<Position> {
    spec_positions(&[0.0, 0.5, 1.0, 1.5, 2.0])
}

fn err(f: impl FnOnce(&mut Vec<Position>)) -> Error {
    let mut p = five();
    f(&mut p);
    HermiteData::new(&p).unwrap_err()
}

#[test]
fn angular_velocities_in_either_frame_give_the_velocity_quaternion() {
    let base = five();
    let data = HermiteData::new(&base).unwrap();
    let us = given_velocities(&data);
    let us = &us;
    let with = |f: &dyn Fn(&Quaternion<f64>, &Quaternion<f64>) -> Velocity| -> Vec<Position> {
        base.iter()
            .zip(us)
            .map(|(p, u)| Position {
                velocity: Some(f(&p.rotation.normalize(), u)),
                ..*p
            })
            .collect()
    };
    let fixed = with(&|q, u| Velocity::Fixed(angular_velocity_fixed(q, u)));
    let body = with(&|q, u| Velocity::Body(angular_velocity_body(q, u)));
    for variant in [fixed, body] {
        let d = HermiteData::new(&variant).unwrap();
        for (a, b) in given_velocities(&d).iter().zip(us) {
            assert!((a - b).norm() < 1e-14, "{a} vs {b}");
        }
    }
}

#[test]
fn raw_quaternions_are_normalised_with_their_velocities() {
    let base = five();
    let scaled: Vec<Position> = base
        .iter()
        .map(|p| match p.velocity {
            Some(Velocity::Quaternion(u)) => Position {
                rotation: p.rotation * 4.0,
                velocity: Some(Velocity::Quaternion(u * 4.0)),
                tangent: p.tangent.map(|t| t * 9.0),
                ..*p
            },
            _ => *p,
        })
        .collect();
    let (a, b) = (
        HermiteData::new(&base).unwrap(),
        HermiteData::new(&scaled).unwrap(),
    );
    for i in 0..5 {
        assert!((a.rotations().rotations()[i] - b.rotations().rotations()[i]).norm() < 1e-15);
        assert!((given_velocities(&a)[i] - given_velocities(&b)[i]).norm() < 1e-15);
        assert!(
            (a.centers().tangents()[i].vector() - b.centers().tangents()[i].vector()).norm()
                < 1e-15
        );
    }
    let u = Position::new(Vector3::zeros(), UnitQuaternion::identity());
    assert_eq!(u.rotation, Quaternion::new(1.0, 0.0, 0.0, 0.0));
}

#[test]
fn a_position_from_an_isometry() {
    let r = UnitQuaternion::from_euler_angles(0.1, -0.4, 1.2);
    let pose = Isometry3::from_parts(Translation3::new(1.0, 2.0, -3.0), r);
    let p = Position::from(pose);
    assert_eq!(p.center, Vector3::new(1.0, 2.0, -3.0));
    assert_eq!(p.rotation, *r.quaternion());
    assert!(p.velocity.is_none() && p.tangent.is_none());
}

#[test]
fn signs_are_aligned_and_reported() {
    let mut p = five();
    for i in [1, 2] {
        p[i].rotation = -p[i].rotation;
        if let Some(Velocity::Quaternion(u)) = p[i].velocity {
            p[i].velocity = Some(Velocity::Quaternion(-u));
        }
    }
    let d = HermiteData::new(&p).unwrap();
    // 1 is flipped back; 2 then agrees with the new 1 after its own flip
    assert_eq!(d.rotations().flipped(), &[1, 2]);
    let clean = HermiteData::new(&five()).unwrap();
    assert_eq!(d.rotations().rotations(), clean.rotations().rotations());
    assert_eq!(given_velocities(&d), given_velocities(&clean));
}

#[test]
fn bad_inputs_name_the_position() {
    assert_eq!(
        err(|p| p.truncate(1)),
        Error::Rotations(KeyError::PositionCount { count: 1 })
    );
    assert_eq!(
        err(|p| p[2].center.x = f64::NAN),
        Error::Centres(CenterKeyError::NonFiniteCenter { position: 2 })
    );
    assert_eq!(
        err(|p| p[3].rotation.j = f64::INFINITY),
        Error::Rotations(KeyError::NonFiniteRotation { position: 3 })
    );
    for (position, velocity, form) in [
        (
            1,
            Velocity::Quaternion(Quaternion::new(f64::NAN, 0.0, 0.0, 0.0)),
            "velocity quaternion",
        ),
        (
            4,
            Velocity::Fixed(Vector3::new(0.0, f64::NAN, 0.0)),
            "angular velocity",
        ),
        (
            0,
            Velocity::Body(Vector3::new(0.0, 0.0, f64::NEG_INFINITY)),
            "body-frame angular velocity",
        ),
    ] {
        let e = err(|p| p[position].velocity = Some(velocity));
        assert_eq!(
            e,
            Error::Rotations(KeyError::NonFiniteVelocity { position, form })
        );
        assert_eq!(
            e.to_string(),
            format!("position {position}: the {form} is not finite")
        );
    }
    assert_eq!(
        err(|p| p[2].tangent = Some(Vector3::new(1.0, f64::NAN, 0.0))),
        Error::Centres(CenterKeyError::NonFiniteTangent { position: 2 })
    );
    assert_eq!(
        err(|p| p[2].rotation = Quaternion::new(0.0, 0.0, 0.0, 0.0)),
        Error::Rotations(KeyError::ZeroRotation { position: 2 })
    );
}

#[test]
fn partial_derivative_data_and_rests_are_accepted() {
    // velocity data and tangents at some positions only: the given ones are kept, the
    // others estimated (or, at a rest, zero)
    let mut p = five();
    p[3].velocity = None;
    p[0].tangent = None;
    p[1].tangent = Some(Vector3::zeros()); // a given rest of the centre
    let d = HermiteData::new(&p).unwrap();
    let full = HermiteData::new(&five()).unwrap();
    for i in [0, 1, 2, 4] {
        assert_eq!(d.rotations().given(i), full.rotations().given(i));
    }
    assert_eq!(d.rotations().given(3), None);
    assert!(d.rotations().estimate(3).is_some() && !d.rotations().pose_only());
    use rational_motion::translation::{Tangent, TangentSource};
    assert_eq!(d.centers().sources()[0], TangentSource::Estimated);
    assert_eq!(d.centers().tangents()[1], Tangent::Rest);
    assert_eq!(d.centers().sources()[1], TangentSource::Given);
    // the estimate at 0 is close to the true tangent of the worked example (a one-sided
    // five-point stencil at spacing ½: 0.065 rad)
    let angle = d.centers().tangents()[0]
        .vector()
        .angle(&full.centers().tangents()[0].vector());
    assert!(angle < 0.1, "{angle}");
    // repeated centres and rotations are rests, not errors
    let mut p = five();
    for x in p.iter_mut() {
        x.velocity = None;
        x.tangent = None;
    }
    p[3].center = p[2].center;
    p[1].rotation = p[0].rotation;
    let d = HermiteData::new(&p).unwrap();
    let rests: Vec<bool> = d
        .centers()
        .tangents()
        .iter()
        .map(Tangent::is_rest)
        .collect();
    assert_eq!(rests, [false, false, true, true, false]);
    assert!(d.rotations().rests_next_to(0) && d.rotations().rests_next_to(1));
    assert!(!d.rotations().rests_next_to(2));
    // three poses are enough
    let three: Vec<Position> = p.into_iter().skip(2).collect();
    assert!(HermiteData::new(&three).unwrap().rotations().pose_only());
}

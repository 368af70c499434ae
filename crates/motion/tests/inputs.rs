//! Input validation and preparation.

// Test code: a panic here is a failing test, not a crash a user can reach.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rational_motion::example::five_positions;
use rational_motion::quat::angular_velocity_fixed;
use rational_motion::{Error, Field, HermiteData, Position, Velocity};

fn err(f: impl FnOnce(&mut Vec<Position>)) -> Error {
    let mut p = five_positions();
    f(&mut p);
    HermiteData::new(&p).unwrap_err()
}

#[test]
fn angular_velocities_in_either_frame_give_the_velocity_quaternion() {
    let base = five_positions();
    let data = HermiteData::new(&base).unwrap();
    let fixed: Vec<Position> = base
        .iter()
        .zip(data.velocities())
        .map(|(p, u)| {
            let q = p.rotation.normalize();
            Position {
                velocity: Some(Velocity::Fixed(angular_velocity_fixed(&q, u))),
                ..*p
            }
        })
        .collect();
    let body: Vec<Position> = base
        .iter()
        .zip(data.velocities())
        .map(|(p, u)| {
            let q = p.rotation.normalize();
            Position {
                velocity: Some(Velocity::Body(
                    rational_motion::quat::angular_velocity_body(&q, u),
                )),
                ..*p
            }
        })
        .collect();
    for variant in [fixed, body] {
        let d = HermiteData::new(&variant).unwrap();
        for (a, b) in d.velocities().iter().zip(data.velocities()) {
            assert!((a - b).norm() < 1e-14, "{a} vs {b}");
        }
    }
}

#[test]
fn raw_quaternions_are_normalised_with_their_velocities() {
    let base = five_positions();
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
        assert!((a.rotations()[i] - b.rotations()[i]).norm() < 1e-15);
        assert!((a.velocities()[i] - b.velocities()[i]).norm() < 1e-15);
        assert!((a.tangents()[i] - b.tangents()[i]).norm() < 1e-15);
    }
    let u = Position::new(Vector3::zeros(), UnitQuaternion::identity());
    assert_eq!(u.rotation, Quaternion::new(1.0, 0.0, 0.0, 0.0));
}

#[test]
fn signs_are_aligned_and_reported() {
    let mut p = five_positions();
    for i in [1, 2] {
        p[i].rotation = -p[i].rotation;
        if let Some(Velocity::Quaternion(u)) = p[i].velocity {
            p[i].velocity = Some(Velocity::Quaternion(-u));
        }
    }
    let d = HermiteData::new(&p).unwrap();
    // 1 is flipped back; 2 then agrees with the new 1 after its own flip
    assert_eq!(d.flipped(), &[1, 2]);
    let clean = HermiteData::new(&five_positions()).unwrap();
    assert_eq!(d.rotations(), clean.rotations());
}

#[test]
fn bad_inputs_name_the_position() {
    assert_eq!(err(|p| p.truncate(4)), Error::PositionCount { count: 4 });
    assert_eq!(err(|p| p.truncate(1)), Error::PositionCount { count: 1 });
    assert_eq!(
        err(|p| p[2].center.x = f64::NAN),
        Error::NonFinite {
            position: 2,
            field: Field::Center
        }
    );
    assert_eq!(
        err(|p| p[3].rotation.j = f64::INFINITY),
        Error::NonFinite {
            position: 3,
            field: Field::Rotation
        }
    );
    assert_eq!(
        err(
            |p| p[1].velocity = Some(Velocity::Quaternion(Quaternion::new(
                f64::NAN,
                0.0,
                0.0,
                0.0
            )))
        ),
        Error::NonFinite {
            position: 1,
            field: Field::VelocityQuaternion
        }
    );
    assert_eq!(
        err(|p| p[4].velocity = Some(Velocity::Fixed(Vector3::new(0.0, f64::NAN, 0.0)))),
        Error::NonFinite {
            position: 4,
            field: Field::AngularVelocity
        }
    );
    assert_eq!(
        err(|p| p[0].velocity = Some(Velocity::Body(Vector3::new(0.0, 0.0, f64::NEG_INFINITY)))),
        Error::NonFinite {
            position: 0,
            field: Field::AngularVelocityBody
        }
    );
    assert_eq!(
        err(|p| p[2].tangent = Some(Vector3::new(1.0, f64::NAN, 0.0))),
        Error::NonFinite {
            position: 2,
            field: Field::Tangent
        }
    );
    assert_eq!(
        err(|p| p[2].rotation = Quaternion::new(0.0, 0.0, 0.0, 0.0)),
        Error::ZeroQuaternion { position: 2 }
    );
    assert_eq!(
        err(|p| p[1].tangent = Some(Vector3::zeros())),
        Error::ZeroTangent { position: 1 }
    );
    let e = err(|p| p[3].velocity = None);
    assert_eq!(
        e,
        Error::PartialDerivatives {
            position: 3,
            field: Field::Velocity,
            example: 0
        }
    );
    assert_eq!(
        e.to_string(),
        "position 3: velocity data is missing here but given at position 0; give it at every position or at none"
    );
    assert_eq!(
        err(|p| p[0].tangent = None),
        Error::PartialDerivatives {
            position: 0,
            field: Field::Tangent,
            example: 1
        }
    );
}

#[test]
fn estimation_failures() {
    let pose_only = |p: &mut Vec<Position>| {
        for x in p.iter_mut() {
            x.velocity = None;
            x.tangent = None;
        }
    };
    let e = err(|p| {
        pose_only(p);
        p[3].center = p[2].center;
    });
    assert_eq!(
        e,
        Error::CannotEstimate {
            position: 2,
            next: 3,
            field: Field::Tangent
        }
    );
    let e = err(|p| {
        pose_only(p);
        p[1].rotation = p[0].rotation;
    });
    assert_eq!(
        e,
        Error::CannotEstimate {
            position: 0,
            next: 1,
            field: Field::Velocity
        }
    );
    let three: Vec<Position> = five_positions()
        .into_iter()
        .take(3)
        .map(|p| Position {
            velocity: None,
            ..p
        })
        .collect();
    assert_eq!(
        HermiteData::new(&three).unwrap_err(),
        Error::TooFewToEstimate {
            count: 3,
            needed: 5
        }
    );
    // tangents alone can be estimated from three
    let three: Vec<Position> = five_positions()
        .into_iter()
        .take(3)
        .map(|p| Position { tangent: None, ..p })
        .collect();
    assert!(HermiteData::new(&three).unwrap().estimated_tangents());
}

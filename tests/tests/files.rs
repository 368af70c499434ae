//! JSON input and the versioned motion file.

use rational_motion::format::{MOTION_VERSION, positions_from_json, positions_to_json};
use rational_motion::{Coupling, Error, FitOptions, Method, RationalMotion, Velocity, fit};
use rational_motion_tests::{five_positions, poses, spec_positions};

#[test]
fn input_round_trip_and_velocity_variants() {
    let p = spec_positions(&[0.0, 0.5, 1.0, 1.5, 2.0]);
    let text = positions_to_json(&p).unwrap();
    assert_eq!(positions_from_json(&text).unwrap(), p);
    let text = r#"{"positions": [
        {"center": [0, 0, 0], "rotation": [1, 0, 0, 0], "tangent": [1, 0, 0], "velocity_quaternion": [0, 0, 0, 0.5]},
        {"center": [1, 0, 0], "rotation": [0.9, 0, 0.1, 0.4], "tangent": [1, 0.2, 0], "angular_velocity": [0, 0.1, 1]},
        {"center": [2, 1, 0], "rotation": [0.7, 0.1, 0.1, 0.7], "tangent": [0.5, 1, 0], "angular_velocity_body": [0.1, 0, 1]}
    ]}"#;
    let p = positions_from_json(text).unwrap();
    assert!(matches!(p[0].velocity, Some(Velocity::Quaternion(_))));
    assert!(matches!(p[1].velocity, Some(Velocity::Fixed(_))));
    assert!(matches!(p[2].velocity, Some(Velocity::Body(_))));
    let pose_only = r#"{"positions": [{"center": [0,0,0], "rotation": [1,0,0,0]}]}"#;
    assert!(
        positions_from_json(pose_only).unwrap()[0]
            .velocity
            .is_none()
    );
}

#[test]
fn a_rotation_is_given_scalar_first_or_scalar_last_once() {
    // the same rotation (a quarter turn about z) in both spellings
    let first = positions_from_json(
        r#"{"positions": [{"center": [0,0,0], "rotation": [0.7071067811865476, 0, 0, 0.7071067811865476]}]}"#,
    )
    .unwrap();
    let last = positions_from_json(
        r#"{"positions": [{"center": [0,0,0], "rotation_xyzw": [0, 0, 0.7071067811865476, 0.7071067811865476]}]}"#,
    )
    .unwrap();
    assert_eq!(first[0].rotation, last[0].rotation);
    let scalar_last = positions_from_json(
        r#"{"positions": [{"center": [0,0,0], "rotation_xyzw": [0.1, 0.2, 0.3, 0.9]}]}"#,
    )
    .unwrap();
    assert_eq!(scalar_last[0].rotation.w, 0.9);
    assert_eq!(scalar_last[0].rotation.i, 0.1);
    for (text, both) in [
        (
            r#"{"positions": [{"center": [0,0,0], "rotation": [1,0,0,0]}, {"center": [1,0,0], "rotation": [1,0,0,0], "rotation_xyzw": [0,0,0,1]}]}"#,
            true,
        ),
        (
            r#"{"positions": [{"center": [0,0,0], "rotation": [1,0,0,0]}, {"center": [1,0,0]}]}"#,
            false,
        ),
    ] {
        let e = positions_from_json(text).unwrap_err();
        assert_eq!(e, Error::RotationSpelling { position: 1, both });
        assert!(e.to_string().contains("rotation_xyzw"), "{e}");
    }
}

#[test]
fn input_errors() {
    let e = positions_from_json(r#"{"positions": [{"center": [0,0,0], "rotation": [1,0,0,0], "velocity_quaternion": [0,0,0,1], "angular_velocity": [0,0,1]}]}"#).unwrap_err();
    assert_eq!(e, Error::ConflictingVelocity { position: 0 });
    let e = positions_from_json(
        "{\"positions\": [\n  {\"center\": [0,0,0], \"rotation\": [1,0,0,0], \"colour\": 3}]}",
    )
    .unwrap_err();
    match &e {
        Error::Json { line, message, .. } => {
            assert_eq!(*line, 2);
            assert!(message.contains("unknown field `colour`"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    let e =
        positions_from_json("{\"positions\": [\n{\"center\": [0,0], \"rotation\": [1,0,0,0]}]}")
            .unwrap_err();
    assert!(matches!(e, Error::Json { line: 2, .. }), "{e:?}");
    let e = positions_from_json("{\"positions\": [ {\"center\": [0,0,0], ").unwrap_err();
    assert!(e.to_string().starts_with("input: EOF while parsing"), "{e}");
}

#[test]
fn motion_files_round_trip_exactly() {
    let data = five_positions();
    for method in [
        Method::Degree5(Coupling::Local),
        Method::Degree6(Coupling::Coupled),
        Method::Degree4,
        Method::FixedBeta(None),
        Method::FixedBeta(Some(vec![1.0, 2.0, 0.5, 3.0, 1.5])),
    ] {
        let m = fit(&data, &FitOptions::DEFAULT.with_method(method.clone())).unwrap();
        let text = m.to_json().unwrap();
        let back = RationalMotion::from_json(&text).unwrap();
        assert_eq!(back, m, "{method}");
        assert_eq!(back.to_json().unwrap(), text);
    }
}

/// A segment without an e of (3) or margins of (6) (estimated velocities, minimal energy)
/// has a file that leaves them out instead of writing `null` (no output holds `null`), and
/// a file that spells them `null`, as earlier builds wrote, reads as the same motion.
#[test]
fn motion_files_hold_no_null() {
    let data =
        rational_motion::HermiteData::new(&poses(&rational_motion_testkit::spec::sample(&[
            0.0, 0.5, 1.0, 1.5, 2.0,
        ])))
        .unwrap();
    let m = fit(
        &data,
        &FitOptions::DEFAULT.with_method(Method::Degree5(Coupling::Local)),
    )
    .unwrap();
    // pose-only data: the velocities are estimated, so no segment has an e of (3)
    assert_eq!(m.diagnostics().len(), 2);
    assert!(m.diagnostics().iter().all(|d| d.e.is_none()));
    let text = m.to_json().unwrap();
    assert!(!text.contains("null"), "{text}");
    assert_eq!(RationalMotion::from_json(&text).unwrap(), m);
    // the same file as earlier builds wrote it: every absent optional field as null
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut nulls = 0;
    for s in v["segments"].as_array_mut().unwrap() {
        let d = s["diagnostics"].as_object_mut().unwrap();
        for key in ["e", "admissibility_margins"] {
            if !d.contains_key(key) {
                d.insert(key.into(), serde_json::Value::Null);
                nulls += 1;
            }
        }
    }
    assert!(nulls >= 2, "{nulls}");
    let old = serde_json::to_string_pretty(&v).unwrap();
    assert_eq!(old.matches("null").count(), nulls);
    assert_eq!(RationalMotion::from_json(&old).unwrap(), m);
}

#[test]
fn motion_file_errors() {
    let text = fit(&five_positions(), &FitOptions::DEFAULT)
        .unwrap()
        .to_json()
        .unwrap();
    // an untimed motion is written as version 1; a version after this build's is refused
    assert!(text.contains("\"version\": 1"));
    let newer = text.replacen(
        "\"version\": 1",
        &format!("\"version\": {}", MOTION_VERSION + 1),
        1,
    );
    assert!(matches!(
        RationalMotion::from_json(&newer),
        Err(Error::Format { version, .. }) if version == MOTION_VERSION + 1
    ));
    let other = text.replacen(
        "\"format\": \"rational-motion\"",
        "\"format\": \"something-else\"",
        1,
    );
    let e = RationalMotion::from_json(&other).unwrap_err();
    assert!(e.to_string().contains("\"something-else\""), "{e}");
    assert!(matches!(
        RationalMotion::from_json("[1, 2"),
        Err(Error::Json { .. })
    ));
    // r inconsistent with q
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["segments"][1]["r"][3] = serde_json::json!(123.0);
    let e = RationalMotion::from_json(&v.to_string()).unwrap_err();
    assert_eq!(
        e,
        Error::InvalidMotion {
            segment: 1,
            reason: "r is not |q|² of the segment's cubic"
        }
    );
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["segments"] = serde_json::json!([]);
    assert!(matches!(
        RationalMotion::from_json(&v.to_string()),
        Err(Error::InvalidMotion { .. })
    ));
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["method"] = serde_json::json!("deg7");
    assert_eq!(
        RationalMotion::from_json(&v.to_string()).unwrap_err(),
        Error::InvalidMotion {
            segment: 0,
            reason: "unknown method or coupling (methods: natural, fixed, deg4, deg5, deg6; couplings: local, coupled)"
        }
    );
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["extra"] = serde_json::json!(1);
    assert!(matches!(
        RationalMotion::from_json(&v.to_string()),
        Err(Error::Json { .. })
    ));
}

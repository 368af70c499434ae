//! Every class of bad input, each triggered once through the public API, asserting the
//! error variant and its message (the CLI prints exactly that message, see
//! `crates/cli/tests/cli.rs`).

use nalgebra::{Isometry3, Quaternion, Vector3};
use rational_motion::format::positions_from_json;
use rational_motion::poly::OutOfRange;
use rational_motion::spherical::{
    AdmissibilityCondition, KeyError, SegmentError, SphericalError, VelocitySource,
};
use rational_motion::translation::{CenterKeyError, OptionsError, TranslationError};
use rational_motion::{
    Coupling, Error, FitOptions, HermiteData, Layout, Method, Mode, Position, RationalMotion,
    Velocity, fit,
};
use rational_motion_tests::{five_positions, spec_positions};

fn five() -> Vec<Position> {
    spec_positions(&[0.0, 0.5, 1.0, 1.5, 2.0])
}

fn three() -> Vec<Position> {
    spec_positions(&[0.0, 1.0, 2.0])
}

fn prepare(f: impl FnOnce(&mut Vec<Position>)) -> Result<HermiteData, Error> {
    let mut p = five();
    f(&mut p);
    HermiteData::new(&p)
}

fn fit_with(positions: &[Position], options: FitOptions) -> Error {
    fit(&HermiteData::new(positions).unwrap(), &options).unwrap_err()
}

/// The error and its one-line message.
fn check(e: Error, want: Error, message: &str) {
    assert_eq!(e, want);
    assert_eq!(e.to_string(), message);
}

#[test]
fn even_or_too_few_positions() {
    check(
        prepare(|p| p.truncate(1)).unwrap_err(),
        Error::Rotations(KeyError::PositionCount { count: 1 }),
        "1 position given: a motion needs at least 2 positions",
    );
    // four positions fit (the triple layout asked for refuses them: it needs 2N + 1)
    let four = prepare(|p| p.truncate(4)).unwrap();
    let triples = FitOptions::DEFAULT.with_layout(Layout::Triples);
    check(
        fit(&four, &triples).unwrap_err(),
        Error::Spherical(SphericalError {
            segment: 1,
            error: SegmentError::EvenCount { count: 4 },
        }),
        "4 positions: the triple layout needs an odd number, at least 3 (2N + 1 for N segments); use the default layout and method (the key layout takes any count from 2), or drop or repeat a position",
    );
    // by default, with every velocity given: two triple segments through the four and an
    // auxiliary middle in the last interval (maths (K7)); the key layout: three segments
    let m = fit(&four, &FitOptions::DEFAULT).unwrap();
    assert_eq!(
        (m.segment_count(), m.position_count(), m.auxiliary_middle()),
        (2, 4, true)
    );
    let keys = FitOptions::DEFAULT.with_layout(Layout::Keys);
    assert_eq!(fit(&four, &keys).unwrap().segment_count(), 3);
    assert_eq!(
        HermiteData::new(&[]).unwrap_err(),
        Error::Rotations(KeyError::PositionCount { count: 0 })
    );
}

#[test]
fn nan_or_infinite_coordinates_anywhere() {
    type Edit = Box<dyn Fn(&mut Vec<Position>)>;
    let cases: [(Edit, Error, &str); 4] = [
        (
            Box::new(|p| p[2].center.z = f64::NAN),
            Error::Centres(CenterKeyError::NonFiniteCenter { position: 2 }),
            "position 2: the center is not finite",
        ),
        (
            Box::new(|p| p[0].rotation.w = f64::INFINITY),
            Error::Rotations(KeyError::NonFiniteRotation { position: 0 }),
            "position 0: the rotation is not finite",
        ),
        (
            Box::new(|p| p[4].tangent = Some(Vector3::new(f64::NEG_INFINITY, 0.0, 1.0))),
            Error::Centres(CenterKeyError::NonFiniteTangent { position: 4 }),
            "position 4: the tangent is not finite",
        ),
        (
            Box::new(|p| {
                p[3].velocity = Some(Velocity::Quaternion(Quaternion::new(
                    0.0,
                    f64::NAN,
                    0.0,
                    0.0,
                )))
            }),
            Error::Rotations(KeyError::NonFiniteVelocity {
                position: 3,
                form: "velocity quaternion",
            }),
            "position 3: the velocity quaternion is not finite",
        ),
    ];
    for (f, want, message) in cases {
        check(prepare(f).unwrap_err(), want, message);
    }
}

#[test]
fn zero_quaternion() {
    let e = prepare(|p| p[1].rotation = Quaternion::new(0.0, 0.0, 0.0, 0.0)).unwrap_err();
    check(
        e,
        Error::Rotations(KeyError::ZeroRotation { position: 1 }),
        "position 1: the rotation quaternion is zero",
    );
}

#[test]
fn velocity_data_of_the_wrong_shape() {
    let text = "{\"positions\": [\n {\"center\": [0, 0, 0], \"rotation\": [1, 0, 0, 0],\n  \"velocity_quaternion\": [0, 1, 0]}]}";
    let e = positions_from_json(text).unwrap_err();
    match &e {
        Error::Json {
            what: "input",
            line: 3,
            message,
            ..
        } => assert_eq!(message, "expected 4 numbers, got 3"),
        other => panic!("{other:?}"),
    }
    // too many numbers say so too (serde alone says "trailing characters")
    let long = "{\"positions\": [{\"center\": [0, 0, 0, 9], \"rotation\": [1, 0, 0, 0]}]}";
    match positions_from_json(long).unwrap_err() {
        Error::Json { message, .. } => assert_eq!(message, "expected 3 numbers, got 4"),
        other => panic!("{other:?}"),
    }
    // a byte-order mark is accepted, and a huge bad value is quoted shortened
    let bom = "\u{feff}{\"positions\": [{\"center\": [0, 0, 0], \"rotation\": [1, 0, 0, 0]}]}";
    assert_eq!(positions_from_json(bom).unwrap().len(), 1);
    let huge = format!(
        "{{\"positions\": [{{\"center\": [0, 0, 0], \"rotation\": [1, 0, 0, 0], \"{}\": 1}}]}}",
        "x".repeat(5_000_000)
    );
    let message = positions_from_json(&huge).unwrap_err().to_string();
    assert!(
        message.len() < 400 && message.contains("… (5000003 bytes)"),
        "{}",
        &message[..message.len().min(400)]
    );
    assert!(
        e.to_string().starts_with("input: ") && e.to_string().contains("line 3, column"),
        "{e}"
    );
}

#[test]
fn two_kinds_of_velocity_on_one_position() {
    let text = r#"{"positions": [{"center": [0,0,0], "rotation": [1,0,0,0], "angular_velocity": [0,0,1], "angular_velocity_body": [0,0,1]}]}"#;
    let e = positions_from_json(text).unwrap_err();
    check(
        e,
        Error::ConflictingVelocity { position: 0 },
        "position 0: give one of velocity_quaternion, angular_velocity, angular_velocity_body, not several",
    );
}

#[test]
fn given_velocities_no_cubic_can_meet() {
    // the triple layout's refusals (the key layout meets these data, below)
    let triples = FitOptions::DEFAULT.with_layout(Layout::Triples);
    let fit_with = |p: &[Position], o: FitOptions| fit_with(p, o.with_layout(Layout::Triples));
    // position 1 repeats position 0, velocity included: the body would have to leave
    // position 0 along U₀ and be back there at the middle, moving along U₀ again
    let mut p = three();
    p[1].rotation = p[0].rotation;
    p[1].velocity = p[0].velocity;
    let e = fit_with(&p, FitOptions::DEFAULT);
    match &e {
        Error::Spherical(SphericalError {
            segment: 0,
            error: SegmentError::Contradictory { residual },
        }) => assert!(*residual > 1e-9, "{residual:e}"),
        other => panic!("{other:?}"),
    }
    assert_eq!(
        e.to_string(),
        format!(
            "segment 0 (positions 0–2): the given velocities (or rests) of this segment contradict each other: no cubic meets them all (residual {:.2e}); drop the velocity of its middle position, or put a knot (an even-numbered position) where the body rests",
            match &e {
                Error::Spherical(SphericalError {
                    error: SegmentError::Contradictory { residual },
                    ..
                }) => *residual,
                _ => 0.0,
            }
        )
    );
    // without the repeated position's velocity data the body rests at 0 and 1 — and then
    // no cubic from that rest reaches position 2 along its given velocity either (the
    // direction of arrival is forced), which names position 2's velocity
    p[0].velocity = None;
    p[1].velocity = None;
    let e = fit_with(&p, FitOptions::DEFAULT);
    assert!(
        matches!(
            e,
            Error::Spherical(SphericalError {
                segment: 0,
                error: SegmentError::GivenVelocityBackwards { node: 2, .. }
            })
        ),
        "{e:?}"
    );
    // the key layout: the body rests from 0 to 1, then turns to arrive at 2 along its
    // given direction
    let keys = fit(&HermiteData::new(&p).unwrap(), &FitOptions::DEFAULT).unwrap();
    let k = keys.key_diagnostics().unwrap();
    assert_eq!(
        k.rotation_sources,
        [
            VelocitySource::Rest,
            VelocitySource::Rest,
            VelocitySource::Given
        ]
    );
    let w = keys.angular_velocity(keys.key_parameters()[2]).unwrap();
    let Some(Velocity::Quaternion(u2)) = p[2].velocity else {
        panic!()
    };
    let given = rational_motion::quat::angular_velocity_fixed(&p[2].rotation, &u2);
    assert!(w.angle(&given) < 1e-12, "{}", w.angle(&given));
    // without it as well, it fits
    p[2].velocity = None;
    let m = fit(&HermiteData::new(&p).unwrap(), &triples).unwrap();
    assert!(m.diagnostics()[0].admissible && !m.diagnostics()[0].closed_form);
    // position 2 the same rotation as position 0: out and back, which needs a stop at the
    // middle and a return the given velocities do not describe; the error names a
    // velocity to drop
    let mut p = three();
    p[2].rotation = -p[0].rotation;
    let e = fit_with(&p, FitOptions::DEFAULT);
    assert!(
        matches!(
            e,
            Error::Spherical(SphericalError {
                segment: 0,
                error: SegmentError::GivenVelocityBackwards { .. }
            })
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("drop that velocity"), "{e}");
    // as poses only, the body goes out and comes back
    for x in &mut p {
        x.velocity = None;
    }
    let m = fit(&HermiteData::new(&p).unwrap(), &triples).unwrap();
    assert!(m.diagnostics()[0].admissible);
}

#[test]
fn inadmissible_data_in_strict_mode() {
    let mut p = three();
    if let Some(Velocity::Quaternion(u)) = p[0].velocity {
        p[0].velocity = Some(Velocity::Quaternion(-u)); // reverses φ₁
    }
    // the default refuses a velocity pointing against the turn, naming it (maths (K4))
    let e = fit_with(&p, FitOptions::DEFAULT);
    assert!(
        matches!(
            e,
            Error::KeyRotation(rational_motion::spherical::KeySplineError::AgainstTheTurn {
                position: 0,
                ..
            })
        ),
        "{e:?}"
    );
    // the triple layout asked for builds it (leniently) or refuses it by (6) (strictly)
    let triples = FitOptions::DEFAULT.with_layout(Layout::Triples);
    let e = fit_with(&p, triples.clone().with_mode(Mode::Strict));
    match &e {
        Error::Spherical(SphericalError {
            segment: 0,
            error: SegmentError::Inadmissible { condition, value },
        }) => {
            assert_eq!(
                *condition,
                AdmissibilityCondition::Alpha00OverAlpha03Positive
            );
            assert!(*value < 0.0);
        }
        other => panic!("{other:?}"),
    }
    assert!(
        e.to_string()
            .contains("inadmissible data, α₀₀/α₀₃ > 0 (φ₁ > 0) fails"),
        "{e}"
    );
    // lenient: fitted, and reported
    let m = fit(&HermiteData::new(&p).unwrap(), &triples).unwrap();
    assert!(!m.diagnostics()[0].admissible);
}

#[test]
fn degree4_nonpositive_beta_in_strict_mode() {
    // (in the source's frame, where the worked example's β are defined)
    let strict = FitOptions::DEFAULT
        .with_method(Method::Degree4)
        .with_mode(Mode::Strict)
        .with_frame(rational_motion::Frame::Given);
    let e = fit_with(&three(), strict);
    match &e {
        Error::TranslationalPart(TranslationError::NonPositiveBeta { position: 0, beta }) => {
            assert!(*beta < -4.5)
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        e.to_string(),
        "position 0: the method gives β = -4.504772 ≤ 0 (the tangent is reversed, not G¹); use another method, or the lenient mode, which reports it instead"
    );
}

#[test]
fn delta_outside_the_unit_interval() {
    for delta in [-0.01, 1.01, f64::NAN] {
        let e = fit_with(&five(), FitOptions::DEFAULT.with_delta(delta));
        assert!(
            matches!(
                e,
                Error::TranslationalPart(TranslationError::Options(OptionsError::Delta { .. }))
            ),
            "{e:?}"
        );
    }
    let e = fit_with(
        &five(),
        FitOptions::DEFAULT
            .with_method(Method::Degree6(Coupling::Local))
            .with_delta(3.0),
    );
    assert_eq!(e.to_string(), "the energy weight δ = 3 must lie in [0, 1]");
}

#[test]
fn fixed_beta_of_the_wrong_count_or_not_positive() {
    let with = |beta: Vec<f64>| {
        fit_with(
            &five(),
            FitOptions::DEFAULT.with_method(Method::FixedBeta(Some(beta))),
        )
    };
    check(
        with(vec![1.0; 4]),
        Error::TranslationalPart(TranslationError::FixedBetaCount {
            given: 4,
            expected: 5,
        }),
        "4 fixed tangent lengths β given for 5 positions (give one per position)",
    );
    check(
        with(vec![1.0, 1.0, -0.5, 1.0, 1.0]),
        Error::TranslationalPart(TranslationError::FixedBeta {
            position: 2,
            beta: -0.5,
        }),
        "position 2: the fixed tangent length β = -0.5 must be a positive number",
    );
}

#[test]
fn parameters_outside_the_motion() {
    let m = fit(&five_positions(), &FitOptions::DEFAULT).unwrap();
    for u in [-1e-300, 2.0 + 1e-15, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            m.pose(u),
            Err(Error::OutOfRange(OutOfRange { segments: 2, .. }))
        ));
    }
    check(
        m.pose(-1.0).unwrap_err(),
        Error::OutOfRange(OutOfRange {
            u: -1.0,
            segments: 2,
        }),
        "parameter u = -1 is outside the range [0, 2]",
    );
    let mut out = vec![Isometry3::identity(); 3];
    check(
        m.sample_uniform_into(2, &mut out).unwrap_err(),
        Error::BufferLength {
            given: 3,
            expected: 5,
        },
        "the output buffer holds 3 poses but 5 are needed",
    );
}

#[test]
fn malformed_json_reports_line_and_column() {
    let e = positions_from_json("{\"positions\": [\n  {\"center\": [0, 0, 0],,}\n]}").unwrap_err();
    match e {
        Error::Json {
            what: "input",
            line: 2,
            column,
            ..
        } => assert!(column > 20),
        other => panic!("{other:?}"),
    }
    let e = RationalMotion::from_json("{\"format\": ").unwrap_err();
    assert!(
        matches!(
            e,
            Error::Json {
                what: "motion file",
                line: 1,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn unknown_fields_are_refused_by_name() {
    let e = positions_from_json(
        r#"{"positions": [{"center": [0,0,0], "rotation": [1,0,0,0], "speed": 2}]}"#,
    )
    .unwrap_err();
    assert!(e.to_string().contains("unknown field `speed`"), "{e}");
    let e = positions_from_json(r#"{"positions": [], "units": "mm"}"#).unwrap_err();
    assert!(e.to_string().contains("unknown field `units`"), "{e}");
}

#[test]
fn motion_file_of_another_format_version() {
    let m = fit(&five_positions(), &FitOptions::DEFAULT).unwrap();
    let text = m
        .to_json()
        .unwrap()
        .replacen("\"version\": 1", "\"version\": 6", 1);
    check(
        RationalMotion::from_json(&text).unwrap_err(),
        Error::Format {
            found: "rational-motion".into(),
            version: 6,
            expected: "rational-motion",
            supported: 5,
        },
        "motion file: format \"rational-motion\" version 6 is not supported (this build reads \"rational-motion\" versions 1 to 5)",
    );
    // a positions file read as a motion: said so, with what to do
    let e = RationalMotion::from_json(r#"{"positions": []}"#).unwrap_err();
    assert!(matches!(e, Error::PositionsNotMotion), "{e:?}");
    assert!(e.to_string().contains("fit it first"), "{e}");
    // anything else without a format tag
    let e = RationalMotion::from_json(r#"{"segments": []}"#).unwrap_err();
    assert!(matches!(e, Error::Format { version: 0, .. }), "{e:?}");
}

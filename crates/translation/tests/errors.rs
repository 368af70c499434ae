//! The translational solver's errors, each from an input made to trigger it.

// Test code: a panic here is a failing test, not a crash a user can reach.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::spline;
use nalgebra::Vector3;
use rational_motion_poly::{Poly, Poly3};
use rational_motion_testkit::spec;
use rational_motion_translation::{
    Coupling, Input, Method, QUADRATURE_TOLERANCE, SegmentInput, SegmentMethod, System,
    TranslationError, TranslationOptions, energy, fit, solve_segment,
};

fn spec_input() -> SegmentInput {
    let d = spec::three_positions();
    let s = spline(&d);
    SegmentInput::new(
        &s.segments()[0],
        [d.centers[0], d.centers[1], d.centers[2]],
        [d.tangents[0], d.tangents[1], d.tangents[2]],
        0,
    )
    .unwrap()
}

fn fit_err(
    f: impl FnOnce(&mut rational_motion_testkit::Samples, &mut TranslationOptions),
) -> TranslationError {
    let mut d = spec::five_positions();
    let s = spline(&d);
    let mut o = TranslationOptions::default();
    f(&mut d, &mut o);
    fit(&s, &d.centers, &d.tangents, &o).unwrap_err()
}

#[test]
fn counts() {
    let e = fit_err(|d, _| {
        d.centers.pop();
    });
    assert_eq!(
        e,
        TranslationError::Count {
            input: Input::Center,
            given: 4,
            expected: 5
        }
    );
    let e = fit_err(|d, _| d.tangents.push(Vector3::x()));
    assert_eq!(
        e,
        TranslationError::Count {
            input: Input::Tangent,
            given: 6,
            expected: 5
        }
    );
    let e = fit_err(|_, o| {
        o.method = Method::Fixed;
        o.beta = Some(vec![1.0; 3]);
    });
    assert_eq!(
        e,
        TranslationError::Count {
            input: Input::Beta,
            given: 3,
            expected: 5
        }
    );
    assert_eq!(e.to_string(), "3 βs given for a spline through 5 positions");
}

#[test]
fn non_finite_and_zero_inputs() {
    let e = fit_err(|d, _| d.centers[2].y = f64::NAN);
    assert_eq!(
        e,
        TranslationError::NonFinite {
            position: 2,
            input: Input::Center
        }
    );
    let e = fit_err(|d, _| d.tangents[4].z = f64::INFINITY);
    assert_eq!(
        e,
        TranslationError::NonFinite {
            position: 4,
            input: Input::Tangent
        }
    );
    let e = fit_err(|d, _| d.tangents[1] = Vector3::zeros());
    assert_eq!(e, TranslationError::ZeroTangent { position: 1 });
    assert_eq!(e.to_string(), "position 1: the tangent has zero length");
    let e = fit_err(|_, o| {
        o.method = Method::Fixed;
        o.beta = Some(vec![1.0, 1.0, f64::NAN, 1.0, 1.0]);
    });
    assert_eq!(
        e,
        TranslationError::NonFinite {
            position: 2,
            input: Input::Beta
        }
    );
    let sextic = SegmentMethod::Sextic {
        beta: [1.0; 3],
        e: [0.0, f64::NAN, 0.0],
    };
    let e = solve_segment(&spec_input(), sextic, 0.5, QUADRATURE_TOLERANCE, 3).unwrap_err();
    assert_eq!(
        e,
        TranslationError::NonFinite {
            position: 7,
            input: Input::SecondDerivative
        }
    );
}

#[test]
fn tangents_of_any_length_are_normalised() {
    let d = spec::five_positions();
    let s = spline(&d);
    let o = TranslationOptions::default();
    let a = fit(&s, &d.centers, &d.tangents, &o).unwrap();
    let long: Vec<_> = d
        .tangents
        .iter()
        .enumerate()
        .map(|(i, t)| t * (1.0 + 10.0 * i as f64))
        .collect();
    let b = fit(&s, &d.centers, &long, &o).unwrap();
    for (x, y) in a.segments[1].beta.iter().zip(b.segments[1].beta) {
        assert!((x - y).abs() < 1e-13 * x, "{x} vs {y}");
    }
}

#[test]
fn fixed_beta_must_be_positive() {
    let e = fit_err(|_, o| {
        o.method = Method::Fixed;
        o.beta = Some(vec![1.0, 1.0, 1.0, 0.0, 1.0]);
    });
    assert_eq!(
        e,
        TranslationError::NonPositiveFixedBeta {
            position: 3,
            beta: 0.0
        }
    );
    let e = solve_segment(
        &spec_input(),
        SegmentMethod::Fixed([1.0, -2.0, 1.0]),
        0.5,
        1e-12,
        1,
    )
    .unwrap_err();
    assert_eq!(
        e,
        TranslationError::NonPositiveFixedBeta {
            position: 3,
            beta: -2.0
        }
    );
}

#[test]
fn delta_and_tolerance() {
    for delta in [-0.1, 1.5, f64::NAN] {
        let e = fit_err(|_, o| o.delta = delta);
        assert!(matches!(e, TranslationError::Delta { .. }), "{e:?}");
        let w = Poly3::<7>::zero();
        let r = Poly::<7>::constant(1.0);
        assert!(matches!(
            energy(&w, &r, delta, 1e-12),
            Err(TranslationError::Delta { .. })
        ));
    }
    assert_eq!(
        fit_err(|_, o| o.delta = 2.0).to_string(),
        "the energy weight δ = 2 must lie in [0, 1]"
    );
    let e = fit_err(|_, o| o.tolerance = 0.0);
    assert_eq!(e, TranslationError::Tolerance { tolerance: 0.0 });
}

#[test]
fn degree4_cannot_be_coupled() {
    let e = fit_err(|_, o| {
        o.method = Method::Degree4;
        o.coupling = Coupling::Coupled;
    });
    assert_eq!(
        e,
        TranslationError::UnsupportedCoupling {
            method: Method::Degree4
        }
    );
}

#[test]
fn singular_systems_name_segment_and_system() {
    // φ₂ = 0 makes the middle tangent's basis function vanish: its row of D is zero.
    let mut input = spec_input();
    input.phi[1] = 0.0;
    for (method, system) in [
        (SegmentMethod::Degree5, System::Degree5),
        (SegmentMethod::Degree6, System::Degree6),
        (SegmentMethod::Degree4, System::Degree4),
    ] {
        let e = solve_segment(&input, method, 0.5, QUADRATURE_TOLERANCE, 4).unwrap_err();
        match e {
            TranslationError::Singular {
                segment: 4,
                system: s,
                rcond,
            } => {
                assert_eq!(s, system);
                assert!(rcond <= rational_motion_translation::SINGULAR_TOLERANCE);
            }
            other => panic!("{method:?}: {other:?}"),
        }
    }
    let e = solve_segment(&input, SegmentMethod::Degree5, 0.5, 1e-12, 4).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("segment 4 (positions 8–10): the degree-5 system (10) is singular"),
        "{e}"
    );
}

#[test]
fn middle_parameter_outside_the_interval() {
    let mut input = spec_input();
    input.t2 = 1.2;
    let e = solve_segment(&input, SegmentMethod::Degree5, 0.5, 1e-12, 0).unwrap_err();
    assert_eq!(
        e,
        TranslationError::MiddleParameter {
            segment: 0,
            t2: 1.2
        }
    );
}

#[test]
fn vanishing_denominator_and_unreachable_tolerance() {
    // r = (t − ½)² vanishes at the middle Kronrod node: the integrand is infinite there.
    let mut input = spec_input();
    input.r = Poly::new([0.25, -1.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
    let e = solve_segment(&input, SegmentMethod::Degree5, 0.5, 1e-12, 2).unwrap_err();
    assert_eq!(
        e,
        TranslationError::NonFiniteIntegrand {
            segment: Some(2),
            t: 0.5
        }
    );
    // r = (t − ½)² + 1e-20: finite but far too sharp to integrate to 1e-12
    input.r = Poly::new([0.25 + 1e-20, -1.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
    let e = solve_segment(&input, SegmentMethod::Degree5, 0.5, 1e-12, 2).unwrap_err();
    assert!(
        matches!(
            e,
            TranslationError::Quadrature {
                segment: Some(2),
                ..
            } | TranslationError::NonFiniteIntegrand { .. }
        ),
        "{e:?}"
    );
}

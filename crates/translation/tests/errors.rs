//! The translational part's errors through its public API, each from an input made to
//! trigger it. (Singular systems and failing integrals need inputs no valid spline gives;
//! they are triggered in the crate's unit tests, `src/solve.rs`.)

use crate::common;

use common::{centre_keys, options, spline};
use nalgebra::Vector3;
use rational_motion_poly::{Poly, Poly3};
use rational_motion_spherical::Mode;
use rational_motion_testkit::{Samples, spec};
use rational_motion_translation::{
    CenterKeyError, CenterKeys, Coupling, FitOptions, IntegralError, Method, OptionsError,
    SegmentError, Settings, System, TranslationError, energy, fit,
};

fn centre_err(f: impl FnOnce(&mut Samples)) -> CenterKeyError {
    let mut d = spec::five_positions();
    f(&mut d);
    let tangents: Vec<_> = d.tangents.iter().map(|t| Some(*t)).collect();
    CenterKeys::new(&d.centers, &tangents).unwrap_err()
}

fn fit_err(options: &FitOptions) -> TranslationError {
    let d = spec::five_positions();
    fit(&spline(&d), &centre_keys(&d), options).unwrap_err()
}

#[test]
fn centres_and_tangents_are_checked_once_by_their_keys() {
    assert_eq!(
        centre_err(|d| d.centers[2].y = f64::NAN),
        CenterKeyError::NonFiniteCenter { position: 2 }
    );
    assert_eq!(
        centre_err(|d| d.tangents[4].z = f64::INFINITY),
        CenterKeyError::NonFiniteTangent { position: 4 }
    );
    let d = spec::five_positions();
    let tangents: Vec<_> = d.tangents.iter().map(|t| Some(*t)).chain([None]).collect();
    let e = CenterKeys::new(&d.centers, &tangents).unwrap_err();
    assert_eq!(
        e,
        CenterKeyError::TangentCount {
            tangents: 6,
            centres: 5
        }
    );
    assert_eq!(
        e.to_string(),
        "6 tangents given for 5 centres: give at most one per position"
    );
}

#[test]
fn rests_of_the_centre_pin_beta_to_zero_for_every_energy_method() {
    // the centre stops at positions 1 and 2 (equal centres, no tangents there)
    let d = spec::five_positions();
    let mut c = d.centers.clone();
    c[2] = c[1];
    let tangents: Vec<_> = (0..5)
        .map(|i| (i != 1 && i != 2).then(|| d.tangents[i]))
        .collect();
    let keys = CenterKeys::new(&c, &tangents).unwrap();
    assert!(keys.tangents()[1].is_rest() && keys.tangents()[2].is_rest());
    let s = spline(&d);
    for method in [
        Method::FixedBeta(None),
        Method::Degree5(Coupling::Local),
        Method::Degree5(Coupling::Coupled),
        Method::Degree6(Coupling::Local),
        Method::Degree6(Coupling::Coupled),
    ] {
        let part = fit(&s, &keys, &FitOptions::DEFAULT.with_method(method.clone())).unwrap();
        assert!(part.nonpositive_beta.is_empty(), "{method}");
        for (k, seg) in part.segments.iter().enumerate() {
            let r = s.segments()[k].r();
            for (i, t) in s.segments()[k].nodes().into_iter().enumerate() {
                let p = 2 * k + i;
                // c interpolates, and its velocity vanishes exactly where the centre rests
                let [w0, w1, _] = seg.w.eval_with_derivatives(t);
                let [r0, r1, _] = r.eval_with_derivatives(t);
                let centre = w0 / r0;
                let velocity = (w1 * r0 - w0 * r1) / (r0 * r0);
                assert!((centre - c[p]).norm() < 1e-12, "{method} {p}");
                if p == 1 || p == 2 {
                    assert!(velocity.norm() < 1e-11, "{method} {p}: {velocity}");
                    assert!(seg.rests[i]);
                    if !matches!(method, Method::FixedBeta(_)) {
                        assert_eq!(seg.beta[i], 0.0, "{method} {p}");
                    }
                } else {
                    assert!(velocity.norm() > 1e-3, "{method} {p}");
                }
            }
        }
    }
    // method (b) cannot keep it still, and says so
    let e = fit(&s, &keys, &FitOptions::DEFAULT.with_method(Method::Degree4)).unwrap_err();
    assert_eq!(
        e,
        TranslationError::Segment {
            segment: 0,
            error: SegmentError::RestForDegree4 { node: 1 }
        }
    );
    assert_eq!(
        e.to_string(),
        "segment 0 (positions 0–2): the centre rests at the segment's middle position, and degree 4 (method (b)) cannot hold it still there; use a method of degree 5 or 6"
    );
    let estimated = CenterKeys::new(&d.centers, &[None; 5]).unwrap();
    assert!(estimated.estimated() && !centre_keys(&d).estimated());
}

#[test]
fn tangents_of_any_length_are_normalised() {
    let d = spec::five_positions();
    let s = spline(&d);
    let a = fit(&s, &centre_keys(&d), &FitOptions::DEFAULT).unwrap();
    let long: Vec<_> = d
        .tangents
        .iter()
        .enumerate()
        .map(|(i, t)| Some(t * (1.0 + 10.0 * i as f64)))
        .collect();
    let keys = CenterKeys::new(&d.centers, &long).unwrap();
    let b = fit(&s, &keys, &FitOptions::DEFAULT).unwrap();
    for (x, y) in a.segments[1].beta.iter().zip(b.segments[1].beta) {
        assert!((x - y).abs() < 1e-13 * x, "{x} vs {y}");
    }
}

#[test]
fn centre_keys_must_belong_to_the_spline() {
    let d = spec::five_positions();
    let three = spec::three_positions();
    let e = fit(&spline(&three), &centre_keys(&d), &FitOptions::DEFAULT).unwrap_err();
    assert_eq!(
        e,
        TranslationError::LengthMismatch {
            centres: 5,
            positions: 3
        }
    );
}

#[test]
fn fixed_beta_must_be_one_positive_number_per_position() {
    let e = fit_err(&options(Method::FixedBeta(Some(vec![1.0, 2.0])), 0.5));
    assert_eq!(
        e,
        TranslationError::FixedBetaCount {
            given: 2,
            expected: 5
        }
    );
    assert!(
        e.to_string()
            .contains("2 fixed tangent lengths β given for 5 positions"),
        "{e}"
    );
    for bad in [0.0, -2.0, f64::NAN, f64::INFINITY] {
        let e = fit_err(&options(
            Method::FixedBeta(Some(vec![1.0, 1.0, 1.0, bad, 1.0])),
            0.5,
        ));
        assert!(
            matches!(e, TranslationError::FixedBeta { position: 3, beta } if beta == bad || bad.is_nan()),
            "{e:?}"
        );
    }
}

#[test]
fn delta_and_tolerance_are_checked_once_by_the_settings() {
    for delta in [-0.1, 1.5, f64::NAN] {
        let e = fit_err(&FitOptions::DEFAULT.with_delta(delta));
        assert!(
            matches!(e, TranslationError::Options(OptionsError::Delta { .. })),
            "{e:?}"
        );
        assert!(Settings::new(delta, 1e-12).is_err());
    }
    assert_eq!(
        fit_err(&FitOptions::DEFAULT.with_delta(2.0)).to_string(),
        "the energy weight δ = 2 must lie in [0, 1]"
    );
    // a number as the user gave it, never hundreds of digits
    assert_eq!(
        fit_err(&FitOptions::DEFAULT.with_delta(1e300)).to_string(),
        "the energy weight δ = 1e300 must lie in [0, 1]"
    );
    assert_eq!(
        fit_err(&FitOptions::DEFAULT.with_tolerance(-1e-300)).to_string(),
        "the quadrature tolerance -1e-300 must be a positive number"
    );
    for tolerance in [0.0, -1e-12, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            fit_err(&FitOptions::DEFAULT.with_tolerance(tolerance)),
            TranslationError::Options(OptionsError::Tolerance { .. })
        ));
    }
}

#[test]
fn degree4_on_a_planar_path_is_singular_and_names_the_segment() {
    // All centres and tangents in the plane z = 0: the 3×3 system of (9) has the tangents
    // as its columns' directions, so it is singular.
    let mut d = spec::five_positions();
    for (c, t) in d.centers.iter_mut().zip(&mut d.tangents) {
        c.z = 0.0;
        t.z = 0.0;
    }
    let e = fit(
        &spline(&d),
        &centre_keys(&d),
        &options(Method::Degree4, 0.5),
    )
    .unwrap_err();
    match e {
        TranslationError::Segment {
            segment: 0,
            error: SegmentError::Singular { system, rcond },
        } => {
            assert_eq!(system, System::Degree4);
            assert!(rcond <= rational_motion_translation::SINGULAR_TOLERANCE);
        }
        other => panic!("{other:?}"),
    }
    assert!(
        e_to_string(&d).starts_with("segment 0 (positions 0–2): the system that makes w quartic")
    );
    // the energy minimisers fit planar paths
    for m in [
        Method::Degree5(Coupling::Local),
        Method::Degree6(Coupling::Coupled),
    ] {
        assert!(fit(&spline(&d), &centre_keys(&d), &options(m, 0.5)).is_ok());
    }
}

fn e_to_string(d: &Samples) -> String {
    fit(&spline(d), &centre_keys(d), &options(Method::Degree4, 0.5))
        .unwrap_err()
        .to_string()
}

#[test]
fn strict_mode_refuses_a_reversed_tangent_by_position() {
    let d = spec::three_positions();
    let strict = options(Method::Degree4, 0.5).with_mode(Mode::Strict);
    let e = fit(&spline(&d), &centre_keys(&d), &strict).unwrap_err();
    assert!(
        matches!(e, TranslationError::NonPositiveBeta { position: 0, beta } if beta < 0.0),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .starts_with("position 0: the method gives β = -4.504772"),
        "{e}"
    );
}

#[test]
fn energies_of_curves_whose_denominator_vanishes() {
    // r = (t − ½)² vanishes at the middle Kronrod node: the integrand is infinite there.
    let w = Poly3::<7>::constant(Vector3::new(1.0, 0.0, 0.0));
    let r = Poly::new([0.25, -1.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
    let s = Settings::new(0.5, 1e-12).unwrap();
    assert_eq!(
        energy(&w, &r, &s).unwrap_err(),
        IntegralError::NonFinite { t: 0.5 }
    );
    // r = (t − ½)² + 1e-12: finite, but far too sharp a peak to integrate to 1e-12
    let r = Poly::new([0.25 + 1e-12, -1.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
    match energy(&w, &r, &s).unwrap_err() {
        IntegralError::NotConverged {
            estimate,
            requested,
        } => assert!(estimate > requested),
        other => panic!("{other:?}"),
    }
    // a well-behaved curve integrates
    let r = Poly::<7>::constant(2.0);
    let w = Poly3::new([
        Vector3::zeros(),
        Vector3::new(2.0, 0.0, 0.0),
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
    ]);
    let e = energy(&w, &r, &s).unwrap();
    assert!((e.e1 - 1.0).abs() < 1e-14 && e.e2.abs() < 1e-14);
}

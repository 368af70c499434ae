//! Every error variant of the spherical solver, each from an input made to trigger it.

use crate::common;

use common::{Failure, fit};
use nalgebra::Quaternion;
use rational_motion_quat::{QuatPoly, det4};
use rational_motion_spherical::{
    AdmissibilityCondition, ExistenceDeterminant, KeyError, Mode, RotationKey, RotationKeys,
    SegmentError, SphericalError, SphericalSegment, SphericalSpline, VelocitySource,
};
use rational_motion_testkit::spec;

fn q(w: f64, i: f64, j: f64, k: f64) -> Quaternion<f64> {
    Quaternion::new(w, i, j, k)
}

fn fit_err(rotations: &[Quaternion<f64>], velocities: &[Quaternion<f64>]) -> Failure {
    fit(rotations, velocities, Mode::Lenient).unwrap_err()
}

/// The segment error of segment 0.
fn segment_err(rotations: &[Quaternion<f64>], velocities: &[Quaternion<f64>]) -> SegmentError {
    match fit_err(rotations, velocities) {
        Failure::Segment(SphericalError { segment: 0, error }) => error,
        other => panic!("unexpected {other:?}"),
    }
}

/// Hermite data (Q, U at t = 0, t₂, 1) of a given cubic, whose unique solution is that
/// cubic: Qᵢ = q(tᵢ)/|q(tᵢ)|, Uᵢ the derivative of q/|q|.
fn data_of_cubic(c: &QuatPoly<4>, t2: f64) -> (Vec<Quaternion<f64>>, Vec<Quaternion<f64>>) {
    let mut rots = Vec::new();
    let mut vels = Vec::new();
    for t in [0.0, t2, 1.0] {
        let [v, d, _] = c.eval_with_derivatives(t);
        let (unit, du) = rational_motion_testkit::normalize_with_derivative(v, d);
        rots.push(unit);
        vels.push(du);
    }
    (rots, vels)
}

#[test]
fn durations_are_one_per_interval_finite_and_positive() {
    let d = spec::five_positions();
    let keys = || RotationKeys::from_quaternions(&d.rotations, &[]).unwrap();
    assert_eq!(
        keys().with_durations(&[1.0; 3]).unwrap_err(),
        KeyError::DurationCount {
            count: 3,
            positions: 5
        }
    );
    for (bad, interval) in [(0.0, 2), (-1.0, 0), (f64::NAN, 3), (f64::INFINITY, 1)] {
        let mut durations = [0.5; 4];
        durations[interval] = bad;
        let e = keys().with_durations(&durations).unwrap_err();
        assert!(
            matches!(e, KeyError::Duration { interval: i, .. } if i == interval),
            "{e:?}"
        );
        assert!(
            e.to_string().contains(&format!("position {interval}")),
            "{e}"
        );
    }
    let timed = keys().with_durations(&[0.5, 1.0, 0.25, 2.0]).unwrap();
    assert_eq!(timed.durations(), Some(&[0.5, 1.0, 0.25, 2.0][..]));
    assert_eq!(keys().durations(), None);
}

#[test]
fn position_counts() {
    // the keys take any count from two; the triple layout needs 2N + 1 of them
    let d = spec::five_positions();
    for n in [0, 1] {
        let err = fit_err(&d.rotations[..n], &d.velocities[..n]);
        assert_eq!(err, Failure::Keys(KeyError::PositionCount { count: n }));
    }
    assert_eq!(
        KeyError::PositionCount { count: 1 }.to_string(),
        "1 position given: a motion needs at least 2 positions"
    );
    for n in [2, 4] {
        let err = fit_err(&d.rotations[..n], &d.velocities[..n]);
        let Failure::Segment(SphericalError { error, .. }) = err else {
            panic!("{err:?}")
        };
        assert_eq!(error, SegmentError::EvenCount { count: n });
        assert!(
            error
                .to_string()
                .contains("the triple layout needs an odd number")
        );
    }
}

#[test]
fn velocities_on_some_positions_only_are_honoured() {
    // given at 0, 1, 2, missing at 3, 4: the first segment is the closed form's, the second
    // is chosen through the given direction at its first knot
    let d = spec::five_positions();
    let spline = fit(&d.rotations, &d.velocities[..3], Mode::Strict).unwrap();
    let whole = fit(&d.rotations, &d.velocities, Mode::Strict).unwrap();
    assert_eq!(spline.segments()[0], whole.segments()[0]);
    assert!(!spline.segments()[1].is_closed_form() || spline.sources()[3] != VelocitySource::Given);
    let [q, dq, _] = spline.segments()[1].q().eval_with_derivatives(0.0);
    let perp = dq - q * (q.dot(&dq) / q.norm_squared());
    let u = d.velocities[2];
    // q'⊥ is a positive multiple of the given U at the shared knot (G¹ on both sides)
    assert!(perp.dot(&u) > 0.0);
    assert!((perp - u * (perp.dot(&u) / u.norm_squared())).norm() < 1e-12 * perp.norm());
    assert_eq!(spline.sources()[..3], [VelocitySource::Given; 3]);
    assert!(spline.is_admissible());
}

#[test]
fn non_finite_and_zero_inputs_name_the_position() {
    let d = spec::five_positions();
    let mut r = d.rotations.clone();
    r[3].i = f64::NAN;
    assert_eq!(
        fit_err(&r, &d.velocities),
        Failure::Keys(KeyError::NonFiniteRotation { position: 3 })
    );
    let mut v = d.velocities.clone();
    v[1].k = f64::INFINITY;
    let err = fit_err(&d.rotations, &v);
    let want = KeyError::NonFiniteVelocity {
        position: 1,
        form: "velocity quaternion",
    };
    assert_eq!(err, Failure::Keys(want.clone()));
    assert_eq!(
        want.to_string(),
        "position 1: the velocity quaternion is not finite"
    );
    let mut z = d.rotations.clone();
    z[4] = q(0.0, 0.0, 0.0, 0.0);
    assert_eq!(
        fit_err(&z, &d.velocities),
        Failure::Keys(KeyError::ZeroRotation { position: 4 })
    );
}

#[test]
fn repeated_rotations_with_given_velocities_name_what_to_drop() {
    // Q₁ = Q₂: the closed form's determinants vanish, so the minimal-energy construction
    // takes the segment; with the velocities given at all three positions no cubic leaves
    // Q₁ along U₁ and is back at Q₁ at t₂ moving along U₂
    let d = spec::three_positions();
    let mut r = d.rotations.clone();
    r[1] = r[0];
    match segment_err(&r, &d.velocities) {
        SegmentError::Contradictory { residual } => assert!(residual > 1e-9, "{residual:e}"),
        other => panic!("unexpected {other:?}"),
    }
    // the closed form alone reports the vanishing determinant
    let q = [r[0], r[1], r[2]];
    let u = [d.velocities[0], d.velocities[1], d.velocities[2]];
    match SphericalSegment::solve(&q, &u) {
        Err(SegmentError::VanishingDeterminant {
            determinant,
            relative,
            ..
        }) => {
            assert_eq!(determinant, ExistenceDeterminant::Q1Q2Q3U1);
            assert!(relative <= 1e-13);
        }
        other => panic!("unexpected {other:?}"),
    }
    let e = fit_err(&r, &d.velocities);
    assert!(
        e_string(&e).contains("contradict each other")
            && e_string(&e).contains("drop the velocity of its middle position"),
        "{e:?}"
    );
    // as poses only it fits: the body rests at 0 and 1, then turns
    let keys = RotationKeys::new(&[0, 1, 2].map(|i| RotationKey {
        rotation: r[i],
        velocity: None,
    }))
    .unwrap();
    let spline = SphericalSpline::fit(&keys, Mode::Strict).unwrap();
    // (the middle is no knot: its velocity is chosen, and nearly zero)
    assert_eq!(
        spline.sources(),
        [
            VelocitySource::Rest,
            VelocitySource::Chosen,
            VelocitySource::Chosen
        ]
    );
    assert!(spline.velocities()[1].norm() < 1e-6 * spline.velocities()[2].norm());
}

fn e_string(e: &Failure) -> String {
    match e {
        Failure::Keys(k) => k.to_string(),
        Failure::Segment(s) => s.to_string(),
    }
}

#[test]
fn antipodal_rotations_are_the_same_rotation() {
    // Q₃ = −Q₁ is Q₁'s rotation: after sign alignment the segment goes out to Q₂ and back,
    // which needs the body to stop at Q₂; the given middle velocity does not
    let d = spec::three_positions();
    let mut r = d.rotations.clone();
    r[2] = -r[0];
    // (which of its conditions fails first depends on rounding: the data sit exactly on
    // the boundary, with a speed factor of 0)
    let e = segment_err(&r, &d.velocities);
    assert!(
        matches!(
            e,
            SegmentError::GivenVelocityBackwards { .. }
                | SegmentError::VanishingNorm { .. }
                | SegmentError::Contradictory { .. }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("drop"), "{e}");
}

#[test]
fn a_velocity_in_the_span_of_the_rotations_contradicts_the_others() {
    // U₃ ∈ span(Q₁, Q₂, Q₃) makes det(Q₁, Q₂, Q₃, U₃) vanish; the minimal-energy
    // construction then finds that no cubic meets all the given velocities
    let d = spec::three_positions();
    let mut v = d.velocities.clone();
    v[2] = d.rotations[0] * 0.3 - d.rotations[1] * 0.7 + d.rotations[2] * 0.4;
    match segment_err(&d.rotations, &v) {
        SegmentError::Contradictory { residual } => assert!(residual > 1e-3, "{residual:e}"),
        other => panic!("unexpected {other:?}"),
    }
}

/// The vector g with g·x = det(x, a, b, c) for every x (a generalised cross product).
fn normal(a: &Quaternion<f64>, b: &Quaternion<f64>, c: &Quaternion<f64>) -> Quaternion<f64> {
    let e = [
        q(1.0, 0.0, 0.0, 0.0),
        q(0.0, 1.0, 0.0, 0.0),
        q(0.0, 0.0, 1.0, 0.0),
        q(0.0, 0.0, 0.0, 1.0),
    ];
    e.iter().fold(q(0.0, 0.0, 0.0, 0.0), |acc, ei| {
        acc + ei * det4(ei, a, b, c)
    })
}

#[test]
fn cube_root_argument_of_the_wrong_sign() {
    // Move U₁ along a direction p with det(p, Q₁, Q₂, U₂) = 0 so far that
    // α₀₄ = det(U₁, Q₁, Q₂, Q₃) changes sign while α₀₃ = det(U₁, Q₁, Q₂, U₂) stays:
    // then −α₀₃α₁₄/(α₀₄α₁₁) < 0 and t₂ ∉ (0, 1).
    let d = spec::three_positions();
    let [q1, q2, q3] = [d.rotations[0], d.rotations[1], d.rotations[2]];
    let n = normal(&q1, &q2, &q3); // α₀₄ = n·U₁
    let m = normal(&q1, &q2, &d.velocities[1]); // α₀₃ = m·U₁
    let p = n - m * (n.dot(&m) / m.norm_squared());
    let u1 = d.velocities[0];
    let gamma = -2.0 * n.dot(&u1) / n.dot(&p);
    let mut v = d.velocities.clone();
    v[0] = u1 + p * gamma;
    match segment_err(&d.rotations, &v) {
        SegmentError::T2OutOfRange {
            cube_root_argument,
            t2,
        } => {
            assert!(cube_root_argument < 0.0);
            assert!(!(t2 > 0.0 && t2 < 1.0), "t₂ = {t2}");
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn a_looping_cubic_gives_negative_lambda2() {
    // A cubic from Q₁ to Q₃ whose middle point q(½) points away from both: after sign
    // alignment the unique solution has λ₂ = −|q(½)| < 0.
    let q1 = q(1.0, 0.0, 0.0, 0.0);
    let q3 = q(0.8, 0.6, 0.0, 0.0);
    let cubic = QuatPoly::cubic_hermite(q1, q(-5.6, 0.5, 2.4, 0.8), q3, q(5.6, 0.5, -2.0, -1.2));
    let (r, v) = data_of_cubic(&cubic, 0.5);
    assert!(r[0].dot(&r[1]) < 0.0 && r[1].dot(&r[2]) < 0.0);
    match segment_err(&r, &v) {
        SegmentError::NonPositiveLambda2 { lambda2 } => {
            let expected = -cubic.eval(0.5).norm();
            assert!(
                (lambda2 - expected).abs() < 1e-12,
                "λ₂ = {lambda2}, expected {expected}"
            );
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn a_cubic_passing_next_to_the_origin() {
    // Nonvanishing existence determinants imply linearly independent coefficients and so
    // q(t) ≠ 0 for every real t; a cubic within 3e-5 of the origin still passes the
    // determinant test but makes r = |q|² fall to ~1e-9 of its maximum.
    // q(t) = (t − t*) A(t) + δ·4t(1 − t)·N, A quadratic with A(0) = −Q₁/t*,
    // A(1) = Q₃/(1 − t*), N ⟂ span(A₀, A₁, A₂).
    let (t_star, t2, delta) = (0.51, 0.33, 3e-5);
    let q1 = q(1.0, 0.0, 0.0, 0.0);
    let q3 = q(
        0.7382716607354268,
        0.06711560552140243,
        -0.40269363312841455,
        -0.5369248441712194,
    );
    let a0 = -q1 / t_star;
    let a1 = q(2.2, 4.9, 0.8, -3.7);
    let a2 = q3 / (1.0 - t_star) - a0 - a1;
    let n = normal(&a0, &a1, &a2);
    let n = n / n.norm();
    // monomial coefficients of (t − t*)(A₀ + A₁t + A₂t²) + 4δN(t − t²)
    let cubic = QuatPoly::new([
        -a0 * t_star,
        a0 - a1 * t_star + n * (4.0 * delta),
        a1 - a2 * t_star - n * (4.0 * delta),
        a2,
    ]);
    let (r, v) = data_of_cubic(&cubic, t2);
    assert!(r[0].dot(&r[1]) > 0.0 && r[1].dot(&r[2]) > 0.0);
    match segment_err(&r, &v) {
        SegmentError::VanishingNorm { t, relative } => {
            assert!((t - t_star).abs() < 0.02, "minimum at t = {t}");
            assert!(relative < 1e-8 && relative > 1e-11, "{relative:e}");
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn strict_mode_refuses_inadmissible_data_and_lenient_mode_reports_it() {
    // Reversing U₁ flips α₀₃ and α₀₄ together: t₂ and λ₂ are unchanged, φ₁ < 0.
    let d = spec::three_positions();
    let mut v = d.velocities.clone();
    v[0] = -v[0];
    let err = fit(&d.rotations, &v, Mode::Strict).unwrap_err();
    let Failure::Segment(err) = err else {
        panic!("unexpected {err:?}")
    };
    assert_eq!(err.segment, 0);
    match &err.error {
        SegmentError::Inadmissible { condition, value } => {
            assert_eq!(
                *condition,
                AdmissibilityCondition::Alpha00OverAlpha03Positive
            );
            assert!(*value < 0.0);
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("α₀₀/α₀₃ > 0"), "{err}");
    let lenient = fit(&d.rotations, &v, Mode::Lenient).unwrap();
    let seg = &lenient.segments()[0];
    assert!((seg.t2() - spec::T2).abs() < 1e-10);
    assert!(
        (seg.phi()[0] + spec::PHI[0]).abs() < 1e-9,
        "φ₁ = {}",
        seg.phi()[0]
    );
    assert!(!lenient.is_admissible());
    assert_eq!(lenient.inadmissible_segments().collect::<Vec<_>>(), vec![0]);
    let failures: Vec<_> = seg
        .admissibility()
        .unwrap()
        .failures()
        .map(|(c, _)| c)
        .collect();
    assert_eq!(
        failures,
        vec![AdmissibilityCondition::Alpha00OverAlpha03Positive]
    );
}

#[test]
fn parameters_outside_the_range() {
    let d = spec::five_positions();
    let spline = fit(&d.rotations, &d.velocities, Mode::Strict).unwrap();
    for u in [-1e-12, 2.0 + 1e-12, f64::NAN, f64::INFINITY] {
        let err = spline.q(u).unwrap_err();
        assert_eq!(err.segments, 2);
        assert!(err.u == u || u.is_nan());
    }
    assert_eq!(
        spline.rotation(3.0).unwrap_err().to_string(),
        "parameter u = 3 is outside the range [0, 2]"
    );
    assert_eq!(
        spline.rotation(1e300).unwrap_err().to_string(),
        "parameter u = 1e300 is outside the range [0, 2]"
    );
}

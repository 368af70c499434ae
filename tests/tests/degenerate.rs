//! Near-degenerate but valid data either fit with residuals ≤ 1e-9 relative, with every
//! output finite, or fail with a typed error: tiny rotations between positions, nearly
//! straight centre paths, coordinate scales from 1e-6 to 1e6, large offsets, extreme
//! velocity scales.

use nalgebra::Vector3;
use rational_motion::quat::rotation_angle;
use rational_motion::translation::{
    SegmentError as TranslationSegmentError, System, TranslationError,
};
use rational_motion::{
    Coupling, Error, FitOptions, HermiteData, Method, Position, RationalMotion, fit,
};
use rational_motion_testkit::HelicalMotion;
use rational_motion_tests::positions;

/// Worst relative residual of the interpolation conditions: centres (relative to the
/// data's size), rotations (angle), tangent directions (angle; where β > 0).
fn residual(m: &RationalMotion, d: &HermiteData) -> f64 {
    let (centres, rotations, tangents) = (
        d.centers().centers(),
        d.rotations().rotations(),
        d.centers().tangents(),
    );
    let scale = centres
        .iter()
        .map(|c| c.norm())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let mut worst = 0.0f64;
    for (k, g) in m.diagnostics().iter().enumerate() {
        for (i, t) in [0.0, g.t2, 1.0].into_iter().enumerate() {
            let p = 2 * k + i;
            let u = k as f64 + t;
            let pose = m.pose(u).unwrap();
            worst = worst.max((pose.translation.vector - centres[p]).norm() / scale);
            // atan2-based: nalgebra's angle_to (an acos) cannot resolve angles below √ε
            worst = worst.max(rotation_angle(pose.rotation.quaternion(), &rotations[p]));
            if g.beta[i] > 0.0 {
                let (seg, local) = m.locate(u).unwrap();
                let v = m.segments()[seg].center(local).1;
                let t = tangents[p].vector();
                worst = worst.max(v.cross(&t).norm().atan2(v.dot(&t)));
            }
        }
    }
    worst
}

/// Fits, and checks the outcome: Ok with residual ≤ 1e-9 and finite output, or a typed
/// error. Returns whether it fitted.
fn outcome(name: &str, p: &[Position], method: Method) -> bool {
    let data = match HermiteData::new(p) {
        Ok(d) => d,
        Err(e) => {
            println!("{name}: refused at input: {e}");
            return false;
        }
    };
    match fit(&data, &FitOptions::DEFAULT.with_method(method.clone())) {
        Ok(m) => {
            let r = residual(&m, &data);
            assert!(r <= 1e-9, "{name} {method}: residual {r:e}");
            for u in m.uniform_parameters(7) {
                let pose = m.pose(u).unwrap();
                assert!(
                    pose.translation.vector.iter().all(|x| x.is_finite()),
                    "{name}: non-finite pose at {u}"
                );
                assert!(pose.rotation.coords.iter().all(|x| x.is_finite()));
            }
            for d in m.diagnostics() {
                assert!(
                    d.energy.total.is_finite() && d.beta.iter().all(|b| b.is_finite()),
                    "{name}: {d:?}"
                );
            }
            true
        }
        Err(e) => {
            // typed, with a message naming where
            assert!(
                matches!(e, Error::Spherical(_) | Error::TranslationalPart(_)),
                "{name}: {e:?}"
            );
            assert!(!e.to_string().is_empty());
            println!("{name} {method}: refused: {e}");
            false
        }
    }
}

/// The worst angle between the fitted angular velocity at a position and the given one.
fn velocity_direction_error(m: &RationalMotion, d: &HermiteData) -> f64 {
    let mut worst = 0.0f64;
    for (k, g) in m.diagnostics().iter().enumerate() {
        for (i, t) in [0.0, g.t2, 1.0].into_iter().enumerate() {
            let p = 2 * k + i;
            let (Some(u), q) = (d.rotations().given(p), d.rotations().rotations()[p]) else {
                continue;
            };
            let given = rational_motion::quat::angular_velocity_fixed(&q, &u);
            // one-sided at the knots: the segment's own derivative
            let [v, dv, _] = m.segments()[k].q().eval_with_derivatives(t);
            let fitted = rational_motion::quat::angular_velocity_fixed(&v, &dv);
            worst = worst.max(fitted.cross(&given).norm().atan2(fitted.dot(&given)));
        }
    }
    worst
}

#[test]
fn tiny_rotations_between_positions() {
    // This motion turns by about half a radian per unit of s. Down to steps of ~1.5 mrad the
    // closed form takes the given velocities (double-double determinants keep the
    // residuals small); below, its determinants fall under 1e-18 of their column norms and
    // the minimal-energy construction takes the segments, meeting the given velocities to
    // its consistency tolerance.
    for h in [0.1, 0.03, 0.01, 3e-3, 1e-3, 3e-4, 1e-4] {
        let p = positions(&HelicalMotion::new(2).sample_uniform(h, 9));
        let data = HermiteData::new(&p).unwrap();
        for method in [
            Method::Degree5(Coupling::Local),
            Method::Degree6(Coupling::Local),
        ] {
            assert!(
                outcome(&format!("spacing {h}"), &p, method.clone()),
                "{h} {method}"
            );
            let m = fit(&data, &FitOptions::DEFAULT.with_method(method)).unwrap();
            let closed = m.diagnostics().iter().filter(|d| d.closed_form).count();
            let err = velocity_direction_error(&m, &data);
            println!("spacing {h}: {closed} of 4 closed form, velocity direction error {err:.1e}");
            // given velocities keep the closed form while the determinants stay above
            // DENSE_DETERMINANT_TOLERANCE (1e-18 of their column norms: down to 3 mrad
            // steps here; before, 1e-13 stopped it below 20 mrad)
            assert_eq!(closed == 4, h > 2e-3, "spacing {h}");
            assert!(err < 1e-9, "spacing {h}: {err:e}");
        }
    }
}

#[test]
fn nearly_straight_centre_paths() {
    let d = HelicalMotion::new(3).sample_uniform(0.3, 9);
    for eps in [1e-3, 1e-9, 0.0] {
        let mut p = positions(&d);
        for (i, x) in p.iter_mut().enumerate() {
            let s = i as f64;
            x.center = Vector3::new(s, eps * s.sin(), 0.0);
            x.tangent = Some(Vector3::new(1.0, eps * s.cos(), 0.0));
        }
        for method in [
            Method::FixedBeta(None),
            Method::Degree5(Coupling::Local),
            Method::Degree5(Coupling::Coupled),
            Method::Degree6(Coupling::Local),
            Method::Degree6(Coupling::Coupled),
        ] {
            assert!(
                outcome(&format!("straight ε={eps}"), &p, method.clone()),
                "{method}"
            );
        }
        // Degree 4 forces β from (9), whose columns are the three tangents: parallel
        // tangents make it singular, and that is reported, not solved.
        let e = fit(
            &HermiteData::new(&p).unwrap(),
            &FitOptions::DEFAULT.with_method(Method::Degree4),
        )
        .unwrap_err();
        assert!(
            matches!(
                e,
                Error::TranslationalPart(TranslationError::Segment {
                    segment: 0,
                    error: TranslationSegmentError::Singular {
                        system: System::Degree4,
                        ..
                    }
                })
            ),
            "{e:?}"
        );
    }
}

#[test]
fn coordinate_scales_from_a_micrometre_to_a_thousand_kilometres() {
    let d = HelicalMotion::new(4).sample_uniform(0.3, 9);
    for scale in [1e-6, 1e-3, 1.0, 1e3, 1e6] {
        let mut p = positions(&d);
        for x in &mut p {
            x.center *= scale;
        }
        for method in [
            Method::Degree5(Coupling::Local),
            Method::Degree6(Coupling::Coupled),
        ] {
            assert!(
                outcome(&format!("scale {scale}"), &p, method.clone()),
                "{method} at scale {scale}"
            );
        }
        // fixed tangent lengths are in the data's units: β = 1 at a micrometre scale would
        // be a million times the data's size
        let data = HermiteData::new(&p).unwrap();
        let beta = FitOptions::DEFAULT.with_method(Method::FixedBeta(Some(vec![scale; p.len()])));
        let m = fit(&data, &beta).unwrap();
        assert!(residual(&m, &data) <= 1e-9, "fixed β = {scale}");
    }
}

#[test]
fn large_offsets_and_extreme_velocity_scales() {
    let d = HelicalMotion::new(5).sample_uniform(0.3, 9);
    let mut p = positions(&d);
    for x in &mut p {
        x.center += Vector3::new(1e6, -2e6, 5e5);
    }
    for method in [
        Method::Degree5(Coupling::Local),
        Method::Degree6(Coupling::Local),
        Method::Degree6(Coupling::Coupled),
    ] {
        assert!(outcome("offset 1e6", &p, method));
    }
    for s in [1e-6, 1e6] {
        let mut p = positions(&d);
        for x in &mut p {
            if let Some(rational_motion::Velocity::Quaternion(u)) = x.velocity {
                x.velocity = Some(rational_motion::Velocity::Quaternion(u * s));
            }
        }
        assert!(outcome(
            &format!("velocity × {s}"),
            &p,
            Method::Degree5(Coupling::Local)
        ));
    }
}

//! Relations between the methods, and the degree-4 method's reports.

use crate::common;

use common::{admissible_samples, centre_keys, fit_samples, options, spline};
use rational_motion_spherical::Mode;
use rational_motion_testkit::spec;
use rational_motion_translation::{Coupling, Method, NonPositiveBeta, TranslationError, fit};

#[test]
fn fixed_beta_at_the_degree5_solution_reproduces_degree5() {
    for d in admissible_samples(20, 4, 0.4, 7)
        .iter()
        .chain([&spec::five_positions()])
    {
        let (s, keys) = (spline(d), centre_keys(d));
        let c = fit(&s, &keys, &options(Method::Degree5(Coupling::Local), 0.5)).unwrap();
        // coupled degree 5 has one β per position: feed those to method (a)
        let coupled = fit(&s, &keys, &options(Method::Degree5(Coupling::Coupled), 0.5)).unwrap();
        let beta: Vec<f64> = (0..d.centers.len())
            .map(|p| {
                let (l, r) = coupled.beta_at(p);
                l.or(r).unwrap()
            })
            .collect();
        let fixed = fit(&s, &keys, &options(Method::FixedBeta(Some(beta)), 0.5)).unwrap();
        for (a, b) in fixed.segments.iter().zip(&coupled.segments) {
            let scale = b.w.coeffs.iter().map(|c| c.norm()).fold(0.0, f64::max);
            for (x, y) in a.w.coeffs.iter().zip(&b.w.coeffs) {
                assert!((x - y).norm() <= 1e-12 * scale);
            }
            assert!((a.energy.total - b.energy.total).abs() <= 1e-10 * b.energy.total);
        }
        // and per segment, the local β of (c) in method (a) give (c)'s curve
        for (k, seg) in c.segments.iter().enumerate() {
            let mut beta = vec![1.0; d.centers.len()];
            beta[2 * k..2 * k + 3].copy_from_slice(&seg.beta);
            let f = fit(&s, &keys, &options(Method::FixedBeta(Some(beta)), 0.5)).unwrap();
            assert_eq!(f.segments[k].w.degree(), Some(5));
            for (x, y) in f.segments[k].w.coeffs.iter().zip(&seg.w.coeffs) {
                assert!((x - y).norm() <= 1e-12 * seg.w.coeffs[0].norm().max(1.0));
            }
        }
    }
}

#[test]
fn degree4_gives_a_quartic() {
    for d in admissible_samples(20, 4, 0.4, 5)
        .iter()
        .chain([&spec::three_positions()])
    {
        let (_, t) = fit_samples(d, Method::Degree4, 0.5);
        for seg in &t.segments {
            let scale = seg.w.coeffs.iter().map(|c| c.norm()).fold(0.0, f64::max);
            let top5 = seg.w.coeffs[5].norm();
            assert!(
                top5 <= 1e-11 * scale,
                "t⁵ coefficient {top5:e} of {scale:e}"
            );
            assert_eq!(seg.w.coeffs[6].norm(), 0.0);
        }
    }
}

#[test]
fn degree4_reports_negative_beta_and_strict_mode_refuses_it() {
    let d = spec::three_positions();
    let (_, t) = fit_samples(&d, Method::Degree4, 0.5);
    assert_eq!(t.nonpositive_beta.len(), 1);
    let NonPositiveBeta {
        segment,
        position,
        beta,
    } = t.nonpositive_beta[0];
    assert_eq!((segment, position), (0, 0));
    assert!((beta - spec::BETA_DEG4[0]).abs() < 1e-8);
    let strict = options(Method::Degree4, 0.5).with_mode(Mode::Strict);
    let err = fit(&spline(&d), &centre_keys(&d), &strict).unwrap_err();
    assert!(
        matches!(err, TranslationError::NonPositiveBeta { position: 0, beta } if beta < 0.0),
        "{err:?}"
    );
    assert!(err.to_string().contains("reversed"), "{err}");
    // the energy minimisers report nothing on these data
    let (_, t5) = fit_samples(&d, Method::Degree5(Coupling::Local), 0.5);
    assert!(t5.nonpositive_beta.is_empty());
}

#[test]
fn degree6_is_invariant_under_translation_and_degree5_is_not() {
    let d = spec::three_positions();
    let mut moved = d.clone();
    let shift = nalgebra::Vector3::new(10.0, -4.0, 7.0);
    for c in &mut moved.centers {
        *c += shift;
    }
    let e = |d, m| fit_samples(d, m, 0.5).1.segments[0].energy.total;
    let deg6 = Method::Degree6(Coupling::Local);
    let (a6, b6) = (e(&d, deg6.clone()), e(&moved, deg6));
    assert!(((a6 - b6) / a6).abs() < 1e-10, "{a6} vs {b6}");
    let deg5 = Method::Degree5(Coupling::Local);
    let (a5, b5) = (e(&d, deg5.clone()), e(&moved, deg5));
    assert!(((a5 - b5) / a5).abs() > 1e-3, "{a5} vs {b5}");
}

//! How the default fit was chosen: the centre's accuracy of every method on a held-out smooth
//! motion (a tumbling rigid body, exact derivative data: the source's case, which the default
//! fits in the triple layout), pose-only in both layouts, and the default's G¹ for every body
//! point.

use nalgebra::Vector3;
use rational_motion::{
    Coupling, FitOptions, Frame, HermiteData, Layout, Method, RationalMotion, box_corners, fit,
};
use rational_motion_testkit::{TumblingBody, distance_to_path};
use rational_motion_tests::positions;

/// The largest distance of the fitted centre path from the body's true centre path.
fn centre_error(body: &TumblingBody, m: &RationalMotion, s: &[f64]) -> f64 {
    let mut worst = 0.0f64;
    for k in 0..m.segment_count() {
        let (first, last) = m.segment_positions(k);
        let (s0, s1) = (s[first], s[last]);
        let pad = 0.5 * (s1 - s0);
        for j in 0..=40 {
            let c: Vector3<f64> = m
                .pose(k as f64 + j as f64 / 40.0)
                .unwrap()
                .translation
                .vector;
            let (e, _) = distance_to_path(
                &c,
                |x| body.center(x).0,
                (s0 - pad).max(0.0),
                (s1 + pad).min(body.duration()),
            );
            worst = worst.max(e);
        }
    }
    worst
}

const KEYS: [usize; 4] = [9, 17, 33, 65];

/// The centre's errors of `options` at [`KEYS`] keys.
fn errors(options: &FitOptions) -> Vec<f64> {
    let body = TumblingBody::new(6.0);
    KEYS.iter()
        .map(|&n| {
            let d = body.sample_uniform(n);
            let data = HermiteData::new(&positions(&d)).unwrap();
            let m = fit(&data, options).unwrap();
            centre_error(&body, &m, &d.s)
        })
        .collect()
}

fn order(e: &[f64]) -> f64 {
    // the last two halvings of the spacing
    ((e[1] / e[2]).log2() + (e[2] / e[3]).log2()) / 2.0
}

#[test]
fn the_default_is_natural_beta_in_local_frames_chosen_by_its_order() {
    let candidates = [
        ("natural", Method::Natural),
        ("fixed β = 1", Method::FixedBeta(None)),
        ("deg4", Method::Degree4),
        ("deg5 local", Method::Degree5(Coupling::Local)),
        ("deg5 coupled", Method::Degree5(Coupling::Coupled)),
        ("deg6 local", Method::Degree6(Coupling::Local)),
        ("deg6 coupled", Method::Degree6(Coupling::Coupled)),
    ];
    println!("| method | 9 keys | 17 | 33 | 65 | order |");
    println!("|---|---|---|---|---|---|");
    let mut table = Vec::new();
    for (name, method) in candidates {
        let e = errors(&FitOptions::DEFAULT.with_method(method.clone()));
        println!(
            "| {name} | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.1} |",
            e[0],
            e[1],
            e[2],
            e[3],
            order(&e)
        );
        table.push((method, e));
    }
    // pose-only, the default against the coupled energy minimiser
    let body = TumblingBody::new(6.0);
    for (name, options) in [
        ("default (key layout)", FitOptions::DEFAULT),
        (
            "natural (triple layout)",
            FitOptions::DEFAULT.with_layout(Layout::Triples),
        ),
        (
            "deg5 coupled",
            FitOptions::DEFAULT.with_method(Method::Degree5(Coupling::Coupled)),
        ),
    ] {
        let e: Vec<f64> = KEYS
            .iter()
            .map(|&n| {
                let d = body.sample_uniform(n);
                let data = HermiteData::new(&rational_motion_tests::poses(&d)).unwrap();
                let m = fit(&data, &options).unwrap();
                centre_error(&body, &m, &d.s)
            })
            .collect();
        let method = name;
        println!(
            "| {method}, pose-only | {:.1e} | {:.1e} | {:.1e} | {:.1e} | {:.1} |",
            e[0],
            e[1],
            e[2],
            e[3],
            order(&e)
        );
        // the key layout's C² cubic splines converge at order 4 (measured 3.7 over these
        // halvings), the triple layout's closed form with estimated velocities at ≈ 5
        let least = if options.layout == Layout::Auto {
            3.5
        } else {
            4.0
        };
        assert!(
            order(&e) >= least,
            "{method} pose-only: order {}",
            order(&e)
        );
    }
    let default = FitOptions::DEFAULT;
    assert_eq!(default.method, Method::Natural);
    assert_eq!(default.frame, Frame::Local);
    let (_, e) = table.iter().find(|(m, _)| *m == default.method).unwrap();
    assert!(order(e) >= 4.0, "the default's order {}", order(e));
    // and it is the most accurate of the methods that keep every body point G¹
    for (m, other) in &table {
        if m.coupling() == Coupling::Coupled || matches!(m, Method::FixedBeta(_)) {
            assert!(
                e[3] <= other[3] * 1.0001,
                "{m}: {:e} < {:e}",
                other[3],
                e[3]
            );
        }
    }
}

#[test]
fn the_default_fit_is_g1_for_every_body_point() {
    let body = TumblingBody::new(6.0);
    let data = HermiteData::new(&positions(&body.sample_uniform(17))).unwrap();
    let m = fit(&data, &FitOptions::DEFAULT).unwrap();
    let corners = box_corners(&[-0.4, -0.3, -0.2].into(), &[0.4, 0.3, 0.2].into());
    let report = rational_motion_cli::check::check_report(&m, corners[0], corners[7]);
    assert!(report.ok, "{report:?}");
    for j in &report.junctions {
        assert!(j.worst_corner_angle < 1e-8, "{j:?}");
    }
}

#[test]
#[ignore = "the convergence study of docs/figures/convergence.svg; run by cargo xtask figures"]
fn convergence_study_prints_its_orders() {
    for s in rational_motion_tests::convergence::study() {
        println!(
            "{} ({}): rotation {:?} order {:.1}, centre {:?} order {:.1}",
            s.name,
            if s.exact { "exact" } else { "estimated" },
            s.rotation,
            rational_motion_tests::convergence::Series::order(&s.rotation),
            s.centre,
            rational_motion_tests::convergence::Series::order(&s.centre)
        );
    }
}

//! G¹ on the worked example's five positions (s = 0, ½, 1, 3/2, 2), δ = ½: the local method
//! kinks the paths of body points, the coupled one does not.

use crate::common;

use common::{fit_samples, junction_angles, rel};
use nalgebra::Vector3;
use rational_motion_testkit::spec;
use rational_motion_testkit::spec::independent;
use rational_motion_translation::{Coupling, Method};

fn cube_corners() -> Vec<Vector3<f64>> {
    (0..8)
        .map(|i| Vector3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
        .collect()
}

#[test]
fn local_degree5_kinks_the_path_of_a_body_point() {
    let (s, t) = fit_samples(
        &spec::five_positions(),
        Method::Degree5(Coupling::Local),
        0.5,
    );
    let (left, right) = t.beta_at(2);
    assert!(rel(left.unwrap(), independent::FIVE_LOCAL_DEG5_JUNCTION[0]) < 1e-10);
    assert!(rel(right.unwrap(), independent::FIVE_LOCAL_DEG5_JUNCTION[1]) < 1e-10);
    assert!((left.unwrap() - spec::FIVE_LOCAL_DEG5_JUNCTION_BETA[0]).abs() < 5e-5);
    assert!((right.unwrap() - spec::FIVE_LOCAL_DEG5_JUNCTION_BETA[1]).abs() < 5e-5);
    let p = Vector3::from(spec::KINK_POINT);
    let kink = junction_angles(&s, &t, &p)[0].to_degrees();
    assert!(
        (kink - spec::FIVE_LOCAL_DEG5_KINK_DEGREES).abs() < 1e-8,
        "kink {kink}°"
    );
    assert!(
        (kink - 2.62).abs() < 0.005,
        "the source quotes ≈ 2.62°, got {kink}°"
    );
    // the centre itself (p̂ = 0) is G¹ even in the local mode
    assert!(junction_angles(&s, &t, &Vector3::zeros())[0] < 1e-12);
    let e = t.total_energy().unwrap().total;
    assert!(rel(e, independent::FIVE_LOCAL_DEG5) < 1e-8, "E = {e}");
    assert!((e - spec::FIVE_TOTAL_ENERGY[0]).abs() < 5e-5);
}

#[test]
fn coupled_modes_share_beta_and_keep_every_point_g1() {
    let cases = [
        (
            Method::Degree5(Coupling::Coupled),
            independent::FIVE_COUPLED_DEG5,
            spec::FIVE_TOTAL_ENERGY[1],
            independent::FIVE_COUPLED_DEG5_BETA,
        ),
        (
            Method::Degree6(Coupling::Coupled),
            independent::FIVE_COUPLED_DEG6,
            spec::FIVE_TOTAL_ENERGY[3],
            independent::FIVE_COUPLED_DEG6_BETA,
        ),
    ];
    for (method, energy, printed, beta) in cases {
        let (s, t) = fit_samples(&spec::five_positions(), method.clone(), 0.5);
        let (left, right) = t.beta_at(2);
        assert_eq!(left, right, "{method}: β shared at the junction");
        for (p, b) in beta.iter().enumerate() {
            let (l, r) = t.beta_at(p);
            assert!(rel(l.or(r).unwrap(), *b) < 1e-9, "{method} β at {p}");
        }
        let e = t.total_energy().unwrap().total;
        assert!(
            rel(e, energy) < 1e-8,
            "{method}: E = {e}, reference {energy}"
        );
        assert!(
            (e - printed).abs() < 5e-5,
            "{method}: E = {e}, the source prints {printed}"
        );
        for p in cube_corners() {
            let angle = junction_angles(&s, &t, &p)[0];
            assert!(
                angle < 1e-8,
                "{method}: corner {p:?} turns by {angle:e} rad"
            );
        }
    }
    let (_, t5) = fit_samples(
        &spec::five_positions(),
        Method::Degree5(Coupling::Coupled),
        0.5,
    );
    assert!((t5.beta_at(2).0.unwrap() - spec::FIVE_COUPLED_DEG5_JUNCTION_BETA).abs() < 5e-5);
}

#[test]
fn local_degree6_energy_and_kink() {
    let (s, t) = fit_samples(
        &spec::five_positions(),
        Method::Degree6(Coupling::Local),
        0.5,
    );
    let e = t.total_energy().unwrap().total;
    assert!(rel(e, independent::FIVE_LOCAL_DEG6) < 1e-8, "E = {e}");
    assert!((e - spec::FIVE_TOTAL_ENERGY[2]).abs() < 5e-5);
    // local degree 6 kinks too (≈ 2.71° for the same point)
    let kink = junction_angles(&s, &t, &Vector3::from(spec::KINK_POINT))[0].to_degrees();
    assert!(kink > 2.0 && kink < 3.5, "{kink}");
}

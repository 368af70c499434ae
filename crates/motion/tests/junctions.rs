//! G¹ diagnostics at junctions and the check report.

// Test code: a panic here is a failing test, not a crash a user can reach.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::Vector3;
use rational_motion::example::five_positions;
use rational_motion::{Coupling, FitOptions, HermiteData, Method, fit};

#[test]
fn local_fits_kink_and_coupled_fits_do_not() {
    let data = HermiteData::new(&five_positions()).unwrap();
    let (lo, hi) = (Vector3::zeros(), Vector3::new(1.0, 1.0, 1.0));
    let local = fit(&data, Method::Degree5, &FitOptions::default()).unwrap();
    let j = local.junctions(&lo, &hi);
    assert_eq!(j.len(), 1);
    assert_eq!(j[0].position, 2);
    assert!(
        j[0].rotation_gap < 1e-14 && j[0].rotation_g1_residual < 1e-12 && j[0].speed_ratio > 0.0
    );
    assert!(j[0].center_gap < 1e-12 && j[0].center_angle < 1e-12);
    // the local β differ at the junction, so body points kink (by degrees)
    assert!(
        j[0].worst_corner_angle.to_degrees() > 1.0,
        "{}",
        j[0].worst_corner_angle.to_degrees()
    );
    assert!(
        (j[0].beta[0] - 2.9403469171187138).abs() < 1e-9
            && (j[0].beta[1] - 3.7358240049250333).abs() < 1e-9
    );
    let report = local.check(&lo, &hi);
    assert!(!report.ok);
    assert!(
        report
            .segments
            .iter()
            .all(|s| s.admissible && s.nonpositive_beta.is_empty())
    );

    let coupled = fit(
        &data,
        Method::Degree5,
        &FitOptions {
            coupling: Coupling::Coupled,
            ..Default::default()
        },
    )
    .unwrap();
    let j = coupled.junctions(&lo, &hi);
    assert!(
        j[0].worst_corner_angle < 1e-8,
        "{:e}",
        j[0].worst_corner_angle
    );
    assert_eq!(j[0].beta[0], j[0].beta[1]);
    assert!(coupled.check(&lo, &hi).ok);
}

#[test]
fn degree4_flags_reach_the_check_report() {
    let three: Vec<_> = rational_motion::example::three_positions();
    let data = HermiteData::new(&three).unwrap();
    let m = fit(&data, Method::Degree4, &FitOptions::default()).unwrap();
    assert_eq!(m.diagnostics()[0].nonpositive_beta, [true, false, false]);
    let r = m.check(&Vector3::zeros(), &Vector3::new(1.0, 1.0, 1.0));
    assert_eq!(r.segments[0].nonpositive_beta, vec![0]);
    assert!(!r.ok);
    assert!(r.junctions.is_empty());
}

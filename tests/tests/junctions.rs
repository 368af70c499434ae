//! G¹ diagnostics at junctions, and the check report built on them.

use nalgebra::Point3;
use rational_motion::{Coupling, FitOptions, Frame, HermiteData, Method, box_corners, fit};
use rational_motion_cli::check::check_report;
use rational_motion_tests::{five_positions, spec_positions};

fn unit_cube() -> [Point3<f64>; 8] {
    box_corners(&Point3::origin(), &Point3::new(1.0, 1.0, 1.0))
}

#[test]
fn local_fits_kink_and_coupled_fits_do_not() {
    let data = five_positions();
    let (lo, hi) = (Point3::origin(), Point3::new(1.0, 1.0, 1.0));
    // the source's local degree 5, in its frame
    let given = FitOptions::DEFAULT
        .with_method(Method::Degree5(Coupling::Local))
        .with_frame(Frame::Given);
    let local = fit(&data, &given).unwrap();
    let j = local.junctions(&unit_cube());
    assert_eq!(j.len(), 1);
    assert_eq!(j[0].position, 2);
    assert!(
        j[0].rotation_gap < 1e-14
            && j[0].rotation_g1_residual < 1e-12
            && j[0].speed_ratio.is_some_and(|b| b > 0.0)
    );
    assert!(j[0].center_gap < 1e-12 && j[0].center_angle < 1e-12);
    // the local β differ at the junction, so body points kink (by degrees)
    assert!(
        j[0].worst_corner_angle.to_degrees() > 1.0,
        "{}",
        j[0].worst_corner_angle.to_degrees()
    );
    let beta = j[0].beta.unwrap();
    assert!(
        (beta[0] - 2.9403469171187138).abs() < 1e-9 && (beta[1] - 3.7358240049250333).abs() < 1e-9
    );
    let report = check_report(&local, lo, hi);
    assert!(!report.ok);
    assert!(
        report
            .segments
            .iter()
            .all(|s| s.admissible && s.nonpositive_beta.is_empty())
    );

    let coupled = fit(
        &data,
        &FitOptions::DEFAULT.with_method(Method::Degree5(Coupling::Coupled)),
    )
    .unwrap();
    let j = coupled.junctions(&unit_cube());
    assert!(
        j[0].worst_corner_angle < 1e-8,
        "{:e}",
        j[0].worst_corner_angle
    );
    let beta = j[0].beta.unwrap();
    assert_eq!(beta[0], beta[1]);
    assert!(check_report(&coupled, lo, hi).ok);
}

#[test]
fn degree4_flags_reach_the_check_report() {
    let data = HermiteData::new(&spec_positions(&[0.0, 1.0, 2.0])).unwrap();
    let m = fit(
        &data,
        &FitOptions::DEFAULT
            .with_method(Method::Degree4)
            .with_frame(Frame::Given),
    )
    .unwrap();
    assert_eq!(m.diagnostics()[0].nonpositive_beta, [true, false, false]);
    let r = check_report(&m, Point3::origin(), Point3::new(1.0, 1.0, 1.0));
    assert_eq!(r.segments[0].nonpositive_beta, vec![0]);
    assert!(!r.ok);
    assert!(r.junctions.is_empty());
}

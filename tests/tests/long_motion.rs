//! The benchmark motion: 2001 positions of the seeded helical motion fit with every
//! energy method, admissible everywhere, and (coupled) G¹ for every body point.

// Test code: a panic here is a failing test, not a crash a user can reach.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::Vector3;
use rational_motion::{Coupling, FitOptions, HermiteData, Method, Position, fit};
use rational_motion_testkit::HelicalMotion;

fn positions(count: usize) -> Vec<Position> {
    rational_motion_tests::positions(&HelicalMotion::new(1).sample_uniform(0.4, count))
}

#[test]
fn two_thousand_positions_fit_in_every_mode() {
    let data = HermiteData::new(&positions(2001)).unwrap();
    for (method, coupling) in [
        (Method::Degree5, Coupling::Local),
        (Method::Degree5, Coupling::Coupled),
        (Method::Degree6, Coupling::Local),
    ] {
        let m = fit(
            &data,
            method,
            &FitOptions {
                coupling,
                strict: true,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(m.segment_count(), 1000);
        assert!(m.diagnostics().iter().all(|d| d.admissible));
        if coupling == Coupling::Coupled {
            let j = m.junctions(&Vector3::zeros(), &Vector3::new(1.0, 1.0, 1.0));
            let worst = j.iter().map(|j| j.worst_corner_angle).fold(0.0, f64::max);
            assert!(worst < 1e-8, "{worst:e}");
        }
    }
}

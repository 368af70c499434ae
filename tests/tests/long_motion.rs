//! The benchmark motion: 2001 positions of the seeded helical motion fit with every
//! energy method, admissible everywhere, and (coupled) G¹ for every body point.

use nalgebra::Point3;
use rational_motion::{
    Coupling, FitOptions, HermiteData, Method, Mode, Position, box_corners, fit,
};
use rational_motion_testkit::HelicalMotion;

fn positions(count: usize) -> Vec<Position> {
    rational_motion_tests::positions(&HelicalMotion::new(1).sample_uniform(0.4, count))
}

#[test]
fn two_thousand_positions_fit_in_every_mode() {
    let data = HermiteData::new(&positions(2001)).unwrap();
    for method in [
        Method::Degree5(Coupling::Local),
        Method::Degree5(Coupling::Coupled),
        Method::Degree6(Coupling::Local),
    ] {
        let coupled = method.coupling() == Coupling::Coupled;
        let m = fit(
            &data,
            &FitOptions::DEFAULT
                .with_method(method)
                .with_mode(Mode::Strict),
        )
        .unwrap();
        assert_eq!(m.segment_count(), 1000);
        assert!(m.diagnostics().iter().all(|d| d.admissible));
        if coupled {
            let j = m.junctions(&box_corners(&Point3::origin(), &Point3::new(1.0, 1.0, 1.0)));
            let worst = j.iter().map(|j| j.worst_corner_angle).fold(0.0, f64::max);
            assert!(worst < 1e-8, "{worst:e}");
        }
    }
}

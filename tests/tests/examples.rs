//! The example files committed under `docs/figures` are what they claim to be.

use nalgebra::Point3;
use rational_motion::format::positions_from_json;
use rational_motion::{Coupling, Method, RationalMotion};
use rational_motion_cli::check::check_report;
use rational_motion_cli::demo;

fn read(name: &str) -> String {
    std::fs::read_to_string(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/figures/").to_string() + name,
    )
    .unwrap()
}

#[test]
fn the_example_input_is_the_worked_examples_five_positions() {
    let positions = positions_from_json(&read("five-positions.json")).unwrap();
    assert_eq!(positions, demo::positions(&[0.0, 0.5, 1.0, 1.5, 2.0]));
}

#[test]
fn the_example_motion_is_coupled_degree6_and_g1_for_every_corner() {
    let m = RationalMotion::from_json(&read("five-positions.motion.json")).unwrap();
    assert_eq!(m.info().method, Method::Degree6(Coupling::Coupled));
    let total: f64 = m.diagnostics().iter().map(|d| d.energy.total).sum();
    assert!(
        (total - rational_motion_testkit::spec::independent::FIVE_COUPLED_DEG6).abs()
            < 1e-8 * total
    );
    let report = check_report(&m, Point3::origin(), Point3::new(1.0, 1.0, 1.0));
    assert!(report.ok);
}

//! The example files committed under `docs/figures` are what they claim to be.

// Test code: a panic here is a failing test, not a crash a user can reach.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rational_motion::RationalMotion;
use rational_motion::format::positions_from_json;

fn read(name: &str) -> String {
    std::fs::read_to_string(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/figures/").to_string() + name,
    )
    .unwrap()
}

#[test]
fn the_example_input_is_the_spec_five_position_example() {
    let positions = positions_from_json(&read("five-positions.json")).unwrap();
    assert_eq!(positions, rational_motion::example::five_positions());
}

#[test]
fn the_example_motion_is_coupled_degree6_and_g1_for_every_corner() {
    let m = RationalMotion::from_json(&read("five-positions.motion.json")).unwrap();
    assert_eq!(m.info().method, rational_motion::Method::Degree6);
    let total: f64 = m.diagnostics().iter().map(|d| d.energy.total).sum();
    assert!(
        (total - rational_motion_testkit::spec::independent::FIVE_COUPLED_DEG6).abs()
            < 1e-8 * total
    );
    let report = m.check(
        &nalgebra::Vector3::zeros(),
        &nalgebra::Vector3::new(1.0, 1.0, 1.0),
    );
    assert!(report.ok);
}

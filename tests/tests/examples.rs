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

#[test]
fn the_readmes_input_example_fits_and_passes_check() {
    // the JSON block under "Input format", as a newcomer pastes it
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md")).unwrap();
    let section = &readme[readme.find("### Input format").unwrap()..];
    let start = section.find("```json\n").unwrap() + "```json\n".len();
    let json = &section[start..start + section[start..].find("```").unwrap()];
    let positions = positions_from_json(json).unwrap();
    assert_eq!(positions.len(), 3);
    let data = rational_motion::HermiteData::new(&positions).unwrap();
    let m = rational_motion::fit(&data, &rational_motion::FitOptions::DEFAULT).unwrap();
    assert!(m.warnings().is_empty(), "{:?}", m.warnings());
    assert!(check_report(&m, Point3::origin(), Point3::new(1.0, 1.0, 1.0)).ok);
    // every given velocity is met (the three forms are the same kind of data)
    for (p, u) in positions.iter().zip(m.key_parameters()) {
        let w = m.angular_velocity(u).unwrap();
        let given = match p.velocity.unwrap() {
            rational_motion::Velocity::Fixed(w) => w,
            rational_motion::Velocity::Body(b) => {
                rational_motion::nalgebra::UnitQuaternion::from_quaternion(p.rotation) * b
            }
            rational_motion::Velocity::Quaternion(v) => {
                rational_motion::quat::angular_velocity_fixed(&p.rotation.normalize(), &v)
            }
        };
        // (the sine: acos near 1 resolves only 1e-8)
        let sine = w.cross(&given).norm() / (w.norm() * given.norm());
        assert!(w.dot(&given) > 0.0 && sine < 1e-12, "{u}: {sine:e}");
    }
}

/// The README's "Input format" example fits as printed: it is the worked example at
/// s = 0, 1, 2 rounded to four decimals, so the motion passes each position and its
/// rotational velocity agrees with the exact one's direction to the rounding.
#[test]
fn the_readmes_input_example_fits_as_printed() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md")).unwrap();
    let start = readme
        .find("### Input format")
        .expect("the README's Input format section");
    let block = &readme[start..];
    let json = &block[block.find("```json\n").unwrap() + 8..];
    let json = &json[..json.find("```").unwrap()];
    let positions = positions_from_json(json).unwrap();
    assert_eq!(positions.len(), 3);
    let m = rational_motion::fit(
        &rational_motion::HermiteData::new(&positions).unwrap(),
        &rational_motion::FitOptions::DEFAULT,
    )
    .unwrap();
    assert!(m.warnings().is_empty(), "{:?}", m.warnings());
    let report = check_report(&m, Point3::origin(), Point3::new(1.0, 1.0, 1.0));
    assert!(report.ok, "{report:?}");
    // the printed positions against the worked example's exact ones
    let exact = demo::positions(&[0.0, 1.0, 2.0]);
    for (printed, exact) in positions.iter().zip(&exact) {
        assert!((printed.center - exact.center).norm() < 1e-4);
        let (a, b) = (printed.rotation.normalize(), exact.rotation.normalize());
        assert!((a - b).norm().min((a + b).norm()) < 1e-4);
    }
    // one segment over the three (the source's layout): its ends are the first and last
    for (u, k) in [(0.0, 0), (1.0, 2)] {
        let c = m.pose(u).unwrap().translation.vector;
        assert!((c - positions[k].center).norm() < 1e-12, "{c} at u = {u}");
    }
}

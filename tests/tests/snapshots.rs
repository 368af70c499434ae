//! Golden snapshots (insta) of what users see: the demo report for δ ∈ {0, ½, 1}, the
//! check reports of the five-position example (the source's degree 5 in its frame, and the
//! default fit), and fitted motion files. Floats are
//! rounded by `rounded` (9 significant digits, |x| < 1e-9 → 0). A change to the numerics
//! that moves the 9th digit of a value shows up here: review the diff, then accept it.
//!
//! Regenerate with `cargo xtask snapshots`; `cargo xtask snapshots --check` fails when
//! they are stale.

use nalgebra::Point3;
use rational_motion::{Coupling, FitOptions, Frame, HermiteData, Method, fit};
use rational_motion_cli::check::check_report;
use rational_motion_cli::demo::{demo, positions};
use rational_motion_tests::rounded;

/// The worked example's five positions, as `ratmotion demo` and the figures use them.
fn five_positions() -> HermiteData {
    HermiteData::new(&positions(&[0.0, 0.5, 1.0, 1.5, 2.0])).unwrap()
}

fn value<T: serde::Serialize>(t: &T) -> serde_json::Value {
    rounded(serde_json::to_value(t).unwrap())
}

#[test]
fn demo_delta_0() {
    insta::assert_json_snapshot!("demo_delta_0", value(&demo(0.0).unwrap()));
}

#[test]
fn demo_delta_half() {
    insta::assert_json_snapshot!("demo_delta_half", value(&demo(0.5).unwrap()));
}

#[test]
fn demo_delta_1() {
    insta::assert_json_snapshot!("demo_delta_1", value(&demo(1.0).unwrap()));
}

#[test]
fn check_five_positions_local_and_coupled() {
    let data = five_positions();
    let (lo, hi) = (Point3::origin(), Point3::new(1.0, 1.0, 1.0));
    for (name, coupling) in [
        ("check_five_local_deg5", Coupling::Local),
        ("check_five_coupled_deg5", Coupling::Coupled),
    ] {
        // the source's method in the source's frame (its values are defined there)
        let m = fit(
            &data,
            &FitOptions::DEFAULT
                .with_method(Method::Degree5(coupling))
                .with_frame(Frame::Given),
        )
        .unwrap();
        let mut report = value(&check_report(&m, lo, hi));
        // Which corner attains a rounding-level angle is arbitrary: keep it only when the
        // angle survives the rounding.
        for j in report["junctions"].as_array_mut().unwrap() {
            if j["worst_corner_angle"] == 0.0 {
                j["worst_corner"] = serde_json::Value::Null;
            }
        }
        insta::assert_json_snapshot!(name, report);
    }
}

#[test]
fn fitted_motion_file() {
    let m = fit(
        &five_positions(),
        &FitOptions::DEFAULT
            .with_method(Method::Degree6(Coupling::Coupled))
            .with_frame(Frame::Given),
    )
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&m.to_json().unwrap()).unwrap();
    insta::assert_json_snapshot!("motion_five_coupled_deg6", rounded(v));
}

/// The default fit (natural β in local frames): its check report and its motion file.
#[test]
fn the_default_fit() {
    let m = fit(&five_positions(), &FitOptions::DEFAULT).unwrap();
    let mut report = value(&check_report(
        &m,
        Point3::origin(),
        Point3::new(1.0, 1.0, 1.0),
    ));
    for j in report["junctions"].as_array_mut().unwrap() {
        if j["worst_corner_angle"] == 0.0 {
            j["worst_corner"] = serde_json::Value::Null;
        }
    }
    insta::assert_json_snapshot!("check_five_default", report);
    let v: serde_json::Value = serde_json::from_str(&m.to_json().unwrap()).unwrap();
    insta::assert_json_snapshot!("motion_five_default", rounded(v));
}

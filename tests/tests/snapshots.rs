//! Golden snapshots (insta) of what users see: the demo report for δ ∈ {0, ½, 1}, the
//! check report of the five-position example, and a fitted motion file. Floats are
//! rounded by `rounded` (9 significant digits, |x| < 1e-9 → 0). A change to the numerics
//! that moves the 9th digit of a value shows up here: review the diff, then accept it.
//!
//! Regenerate with `cargo xtask snapshots`; `cargo xtask snapshots --check` fails when
//! they are stale.

// Test code: a panic here is a failing test, not a crash a user can reach.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::Vector3;
use rational_motion::example::{demo, five_positions};
use rational_motion::{Coupling, FitOptions, HermiteData, Method, fit};
use rational_motion_tests::rounded;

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
    let data = HermiteData::new(&five_positions()).unwrap();
    let (lo, hi) = (Vector3::zeros(), Vector3::new(1.0, 1.0, 1.0));
    for (name, coupling) in [
        ("check_five_local_deg5", Coupling::Local),
        ("check_five_coupled_deg5", Coupling::Coupled),
    ] {
        let m = fit(
            &data,
            Method::Degree5,
            &FitOptions {
                coupling,
                ..Default::default()
            },
        )
        .unwrap();
        let mut report = value(&m.check(&lo, &hi));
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
    let data = HermiteData::new(&five_positions()).unwrap();
    let m = fit(
        &data,
        Method::Degree6,
        &FitOptions {
            coupling: Coupling::Coupled,
            ..Default::default()
        },
    )
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&m.to_json()).unwrap();
    insta::assert_json_snapshot!("motion_five_coupled_deg6", rounded(v));
}

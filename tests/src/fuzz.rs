//! The fuzzing path, shared by the cargo-fuzz target (`fuzz/fuzz_targets/fit_json.rs`)
//! and the replay of recorded crash inputs (`tests/tests/fuzz_regressions.rs`).

use nalgebra::Point3;
use rational_motion::format::positions_from_json;
use rational_motion::{
    Coupling, FitOptions, HermiteData, Method, Mode, RationalMotion, box_corners, fit,
};

/// Evaluates a motion everywhere a user might, and checks that every number is finite.
///
/// # Panics
/// On a non-finite result: that is the bug the fuzzer looks for.
pub fn exercise(m: &RationalMotion) {
    for u in m.uniform_parameters(4) {
        let pose = m.pose(u).expect("u in range");
        assert!(
            pose.translation.vector.iter().all(|x| x.is_finite()),
            "non-finite centre at u = {u}"
        );
        assert!(
            pose.rotation.coords.iter().all(|x| x.is_finite()),
            "non-finite rotation at u = {u}"
        );
        let v = m.point_velocity(u, [0.5, -0.5, 0.25]).expect("u in range");
        assert!(
            v.iter().all(|x| x.is_finite()),
            "non-finite velocity at u = {u}"
        );
    }
    let corners = box_corners(&Point3::origin(), &Point3::new(1.0, 1.0, 1.0));
    assert!(
        m.junctions(&corners)
            .iter()
            .all(|j| j.worst_corner_angle.is_finite()),
        "non-finite junction angle"
    );
    for k in 0..m.segment_count() {
        if let Ok(b) = m.bezier(k, [1.0, 0.0, 0.0]) {
            assert!(
                b.eval(0.5).iter().all(|x| x.is_finite()),
                "non-finite Bézier point"
            );
        }
    }
}

/// One fuzz input: the first byte picks method, coupling, strictness and δ; the rest is
/// read as input positions (fit, exercise, motion-file round trip) and as a motion file
/// (exercise).
///
/// # Panics
/// On any failure of the library to give an error or a finite motion.
pub fn replay(data: &[u8]) {
    let Some((&opts, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    let coupling = if opts & 4 != 0 {
        Coupling::Coupled
    } else {
        Coupling::Local
    };
    let method = match opts & 3 {
        0 => Method::FixedBeta(None),
        1 => Method::Degree4,
        2 => Method::Degree5(coupling),
        _ => Method::Degree6(coupling),
    };
    let options = FitOptions::DEFAULT
        .with_method(method)
        .with_mode(if opts & 8 != 0 {
            Mode::Strict
        } else {
            Mode::Lenient
        })
        .with_delta(f64::from(opts >> 4) / 15.0);
    if let Ok(positions) = positions_from_json(&text) {
        if let Ok(d) = HermiteData::new(&positions) {
            if let Ok(m) = fit(&d, &options) {
                exercise(&m);
                let file = m.to_json().expect("a fitted motion has finite numbers");
                let back = RationalMotion::from_json(&file).expect("own motion files read back");
                assert!(back == m, "motion file round trip");
            }
        }
    }
    if let Ok(m) = RationalMotion::from_json(&text) {
        exercise(&m);
    }
}

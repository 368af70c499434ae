//! The fuzzing path, shared by the cargo-fuzz target (`fuzz/fuzz_targets/fit_json.rs`)
//! and the replay of recorded crash inputs (`tests/tests/fuzz_regressions.rs`).

use nalgebra::Vector3;
use rational_motion::format::positions_from_json;
use rational_motion::{Coupling, FitOptions, HermiteData, Method, RationalMotion, fit};

/// Evaluates a motion everywhere a user might, and checks that every number is finite.
///
/// # Panics
/// On a non-finite result: that is the bug the fuzzer looks for.
#[allow(clippy::panic, clippy::expect_used)]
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
        let v = m
            .point_velocity(u, &Vector3::new(0.5, -0.5, 0.25))
            .expect("u in range");
        assert!(
            v.iter().all(|x| x.is_finite()),
            "non-finite velocity at u = {u}"
        );
    }
    let report = m.check(&Vector3::zeros(), &Vector3::new(1.0, 1.0, 1.0));
    assert!(
        report
            .junctions
            .iter()
            .all(|j| j.worst_corner_angle.is_finite()),
        "non-finite junction angle"
    );
    for k in 0..m.segment_count() {
        if let Ok(b) = m.bezier(k, &Vector3::new(1.0, 0.0, 0.0)) {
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
#[allow(clippy::panic, clippy::expect_used)]
pub fn replay(data: &[u8]) {
    let Some((&opts, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    let method = [
        Method::Fixed,
        Method::Degree4,
        Method::Degree5,
        Method::Degree6,
    ][(opts & 3) as usize];
    let options = FitOptions {
        coupling: if opts & 4 != 0 {
            Coupling::Coupled
        } else {
            Coupling::Local
        },
        strict: opts & 8 != 0,
        delta: f64::from(opts >> 4) / 15.0,
        ..Default::default()
    };
    if let Ok(positions) = positions_from_json(&text) {
        if let Ok(d) = HermiteData::new(&positions) {
            if let Ok(m) = fit(&d, method, &options) {
                exercise(&m);
                let back =
                    RationalMotion::from_json(&m.to_json()).expect("own motion files read back");
                assert!(back == m, "motion file round trip");
            }
        }
    }
    if let Ok(m) = RationalMotion::from_json(&text) {
        exercise(&m);
    }
}

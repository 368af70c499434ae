//! JSON input → fit → sample → check → export → motion file round trip; and motion files
//! read directly. Any panic, and any non-finite number in the output, is a crash.
//!
//! The first byte picks the method, coupling, strictness and δ; the rest is the text.

#![no_main]

use libfuzzer_sys::fuzz_target;
use nalgebra::Vector3;
use rational_motion::format::positions_from_json;
use rational_motion::{Coupling, FitOptions, HermiteData, Method, RationalMotion, fit};

fn exercise(m: &RationalMotion) {
    for u in m.uniform_parameters(4) {
        let pose = m.pose(u).expect("u in range");
        assert!(pose.translation.vector.iter().all(|x| x.is_finite()), "non-finite centre");
        assert!(pose.rotation.coords.iter().all(|x| x.is_finite()), "non-finite rotation");
        let v = m.point_velocity(u, &Vector3::new(0.5, -0.5, 0.25)).expect("u in range");
        assert!(v.iter().all(|x| x.is_finite()), "non-finite velocity");
    }
    let report = m.check(&Vector3::zeros(), &Vector3::new(1.0, 1.0, 1.0));
    assert!(report.junctions.iter().all(|j| j.worst_corner_angle.is_finite()));
    for k in 0..m.segment_count() {
        if let Ok(b) = m.bezier(k, &Vector3::new(1.0, 0.0, 0.0)) {
            assert!(b.eval(0.5).iter().all(|x| x.is_finite()));
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&opts, rest)) = data.split_first() else { return };
    let text = String::from_utf8_lossy(rest);
    let method = [Method::Fixed, Method::Degree4, Method::Degree5, Method::Degree6][(opts & 3) as usize];
    let options = FitOptions {
        coupling: if opts & 4 != 0 { Coupling::Coupled } else { Coupling::Local },
        strict: opts & 8 != 0,
        delta: f64::from(opts >> 4) / 15.0,
        ..Default::default()
    };
    if let Ok(positions) = positions_from_json(&text) {
        if let Ok(d) = HermiteData::new(&positions) {
            if let Ok(m) = fit(&d, method, &options) {
                exercise(&m);
                let back = RationalMotion::from_json(&m.to_json()).expect("own motion files read back");
                assert!(back == m, "motion file round trip");
            }
        }
    }
    if let Ok(m) = RationalMotion::from_json(&text) {
        exercise(&m);
    }
});

//! The fuzzing path (reading, fitting, evaluating and every writer), shared by the cargo-fuzz target (`fuzz/fuzz_targets/fit_json.rs`)
//! and the replay of recorded crash inputs (`tests/tests/fuzz_regressions.rs`).

use nalgebra::Point3;
use rational_motion::cad::LengthUnit;
use rational_motion::format::positions_from_json;
use rational_motion::{
    Coupling, FitOptions, HermiteData, Method, Mode, RationalMotion, box_corners, fit,
};
use rational_motion_cli::writers::{ExportFormat, write_export, write_samples};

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
    // in time, where it has times: a strictly increasing map and finite states
    if let Some((a, b)) = m.time_range() {
        let mut last = f64::NEG_INFINITY;
        for j in 0..=64 {
            let tau = (a + (b - a) * f64::from(j) / 64.0).min(b);
            let (u, du) = m.parameter_at_time(tau).expect("τ in range");
            assert!(
                u >= last && du > 0.0 && du.is_finite(),
                "time map at τ = {tau}"
            );
            last = u;
            let s = m.state_at_time(tau).expect("τ in range");
            assert!(
                s.pose.translation.vector.iter().all(|x| x.is_finite())
                    && s.linear_velocity.iter().all(|x| x.is_finite())
                    && s.angular_velocity.iter().all(|x| x.is_finite()),
                "non-finite state at τ = {tau}"
            );
            let p = m.at_time(tau).expect("τ in range");
            assert!(
                p.translation.vector.iter().all(|x| x.is_finite()),
                "non-finite pose at τ = {tau}"
            );
        }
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

/// Runs every writer on a motion (the streamed motion file, the sample CSV with a body
/// point, the Bézier export) and checks what it wrote: the motion file reads back equal,
/// every CSV field is a finite number and the row count is N·K + 1, the export is JSON
/// without a `null`. A writer may refuse (a point too far out), never write a non-number.
///
/// # Panics
/// On output that does not read back, or a non-finite number in it.
pub fn writers(m: &RationalMotion) {
    let mut file = Vec::new();
    match m.write_json(&mut file) {
        Ok(()) => {
            let text = std::str::from_utf8(&file).expect("motion files are UTF-8");
            let back = RationalMotion::from_json(text).expect("streamed motion files read back");
            assert!(back == *m, "streamed motion file round trip");
        }
        Err(e) => assert!(
            matches!(e, rational_motion::Error::InvalidMotion { .. }),
            "the motion writer failed with {e}"
        ),
    }
    let point = Point3::new(0.5, -0.5, 0.25);
    let mut csv = Vec::new();
    if write_samples(m, 3, Some(&point), &mut csv).is_ok() {
        let text = std::str::from_utf8(&csv).expect("CSV is UTF-8");
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("u,cx,cy,cz,qw,qx,qy,qz,px,py,pz"));
        let mut rows = 0;
        for line in lines {
            rows += 1;
            let fields: Vec<f64> = line
                .split(',')
                .map(|f| f.parse().expect("every CSV field is a number"))
                .collect();
            assert_eq!(fields.len(), 11, "CSV row {line}");
            assert!(fields.iter().all(|x| x.is_finite()), "CSV row {line}");
        }
        assert_eq!(rows, 3 * m.segment_count() + 1, "CSV row count");
    }
    let mut export = Vec::new();
    for format in [ExportFormat::Json, ExportFormat::Nurbs] {
        export.clear();
        if write_export(m, &[point], format, LengthUnit::Millimetre, &mut export).is_ok() {
            let value: serde_json::Value =
                serde_json::from_slice(&export).expect("the export is JSON");
            assert!(!has_null(&value), "null in the export");
        }
    }
    for format in [ExportFormat::Step, ExportFormat::Iges] {
        export.clear();
        if write_export(m, &[point], format, LengthUnit::Millimetre, &mut export).is_ok() {
            let text = std::str::from_utf8(&export).expect("CAD files are text");
            assert!(
                !text.contains("inf") && !text.contains("NaN"),
                "a non-finite number in the {format:?} file"
            );
        }
    }
}

fn has_null(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Null => true,
        serde_json::Value::Array(a) => a.iter().any(has_null),
        serde_json::Value::Object(o) => o.values().any(has_null),
        _ => false,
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
    if let Ok(positions) = positions_from_json(&text)
        && let Ok(d) = HermiteData::new(&positions)
        && let Ok(m) = fit(&d, &options)
    {
        exercise(&m);
        writers(&m);
        let file = m.to_json().expect("a fitted motion has finite numbers");
        let back = RationalMotion::from_json(&file).expect("own motion files read back");
        assert!(back == m, "motion file round trip");
    }
    if let Ok(m) = RationalMotion::from_json(&text) {
        exercise(&m);
        writers(&m);
    }
}

//! Recorded data: the TUM RGB-D `freiburg1_xyz` motion-capture log in `tests/data/`, by the
//! left-out-poses protocol of `rational_motion_tests::logs`, against SciPy's numbers.

use nalgebra::Point3;
use rational_motion::{FitOptions, HermiteData, Position, RationalMotion, fit};
use rational_motion_cli::check::check_report;
use rational_motion_tests::logs::{Pose, left_out_errors, tum_fr1_xyz};

/// SciPy 1.17.1 `CubicSpline` + `RotationSpline` on the same keys and times, by
/// `tests/reference/logs.py tests/data/tum-fr1-xyz-groundtruth.txt`: per key spacing k (in
/// poses; the log is at 100 Hz, so 0.05, 0.1, 0.2, 0.5 s), position RMS and max (m),
/// rotation RMS and max (rad).
const SCIPY: [(usize, [f64; 4]); 4] = [
    (
        5,
        [
            0.00026128382858902423,
            0.001233945161884918,
            0.0025956067304958625,
            0.012867025629553596,
        ],
    ),
    (
        10,
        [
            0.00034111578309020094,
            0.0016275842396773837,
            0.004484601949860667,
            0.014887694346061364,
        ],
    ),
    (
        20,
        [
            0.000857140624702333,
            0.0055139200024075415,
            0.00905866513501419,
            0.04230651811753662,
        ],
    ),
    (
        50,
        [
            0.008536971843440844,
            0.028323098526241226,
            0.02503963208742029,
            0.09028910498882507,
        ],
    ),
];

#[test]
fn recorded_log_at_least_as_accurate_as_scipy() {
    // the default fit is SciPy's spline in position, to the rational form's deviation, and
    // its rotation is RotationSpline's at the ends (K3) and a spline of its own inside:
    // measured 0.999999 … 1.000033 of SciPy's RMS, 0.99992 … 1.00037 of its maximum
    let log = tum_fr1_xyz();
    for (k, s) in SCIPY {
        let (m, e) = left_out_errors(&log, k, &FitOptions::DEFAULT);
        assert!(m.warnings().is_empty(), "k = {k}: {:?}", m.warnings());
        let ours = [
            e.position_rms,
            e.position_max,
            e.rotation_rms,
            e.rotation_max,
        ];
        let ratio: Vec<f64> = ours.iter().zip(s).map(|(a, b)| a / b).collect();
        println!("k = {k}: ours {ours:?}, SciPy {s:?}, ratio {ratio:.6?}");
        // RMS: equal to SciPy's to 1e-3 relative; maximum: at most 2× (the bound)
        assert!(ratio[0] <= 1.001 && ratio[2] <= 1.001, "k = {k}: {ratio:?}");
        assert!(ratio[1] <= 2.0 && ratio[3] <= 2.0, "k = {k}: {ratio:?}");
    }
}

/// Our numbers on any TUM-format log: `RATMOTION_LOG=path RATMOTION_K=5,10 cargo test
/// --test integration real_logs::other_log -- --ignored --nocapture`, beside `tests/reference/logs.py`.
#[test]
#[ignore = "needs a log outside the repository"]
fn other_log() {
    let path = std::env::var("RATMOTION_LOG").expect("RATMOTION_LOG");
    let log = rational_motion_tests::logs::read_tum(&std::fs::read_to_string(path).unwrap());
    for k in std::env::var("RATMOTION_K")
        .expect("RATMOTION_K")
        .split(',')
    {
        let k: usize = k.parse().unwrap();
        let (_, e) = left_out_errors(&log, k, &FitOptions::DEFAULT);
        println!(
            "({k}, [{:?}, {:?}, {:?}, {:?}]),",
            e.position_rms, e.position_max, e.rotation_rms, e.rotation_max
        );
    }
}

/// The whole log, every pose with its time: no warning, and `check` passes.
fn whole(log: &[Pose], name: &str, version: u32) {
    let keys: Vec<Position> = log
        .iter()
        .map(|p| Position::from_quaternion(p.center, p.rotation).at_time(p.time))
        .collect();
    let m = fit(&HermiteData::new(&keys).unwrap(), &FitOptions::DEFAULT).unwrap();
    assert_eq!(m.segment_count(), log.len() - 1);
    assert!(
        m.warnings().is_empty(),
        "{name}: {:?}",
        &m.warnings()[..m.warnings().len().min(4)]
    );
    let report = check_report(&m, Point3::origin(), Point3::new(0.1, 0.1, 0.1));
    assert!(
        report.ok,
        "{name}: {:?}",
        &report.problems[..report.problems.len().min(4)]
    );
    // every key at its time
    for p in log.iter().step_by(97) {
        let pose = m.at_time(p.time).unwrap();
        assert!((pose.translation.vector - p.center).norm() < 1e-9, "{name}");
    }
    // the motion file (the nodes: version 5, a slope only where clamped, or version 4,
    // every slope, where timing glitches clamp estimated slopes) reads back as the fitted
    // motion, to the bit, rests, glitch clamps and all
    let text = m.to_json().unwrap();
    assert!(text.contains(&format!("\"version\": {version}")), "{name}");
    assert_eq!(RationalMotion::from_json(&text).unwrap(), m, "{name}");
}

#[test]
fn the_whole_recorded_log_fits_without_warning_and_passes_check() {
    whole(&tum_fr1_xyz(), "TUM fr1/xyz", 5);
}

#[test]
fn a_long_log_with_timing_glitches_fits_without_warning() {
    // 20 000 poses at 300 Hz of a handheld-like motion, rounded to 0.1 mm and 1e-4 as
    // motion-capture logs are, with white noise, stretches where the body holds still
    // (repeated rounded poses), jittered timestamps and twenty frames delivered late (their
    // time 0.1 ms after their predecessor's, their pose a whole step on): maths (K6)
    let log = rational_motion_tests::logs::synthetic_log(20_000, 300.0, 7);
    let glitches = log
        .windows(2)
        .filter(|w| w[1].time - w[0].time < 2e-4)
        .count();
    assert!(glitches >= 20, "{glitches}");
    whole(&log, "synthetic 20 000 poses", 4);
}

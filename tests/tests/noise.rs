//! White noise on a smooth log (maths §12): at every level σ the error at the left-out
//! samples is within 2× SciPy's on the same keys, σ → 0 gives back the clean accuracy, and
//! the motion moves by O(σ) with the noise.

use rational_motion::FitOptions;
use rational_motion_tests::logs::{left_out_errors, noisy_log, split, write_tum};

/// The noise levels, metres and radians on the unit-sized tumbling body.
const SIGMAS: [f64; 5] = [0.0, 1e-6, 1e-5, 1e-4, 1e-3];

/// Keys every 10th pose (about 0.06 s apart).
const K: usize = 10;

/// SciPy 1.17.1 on the same keys (`CubicSpline` + `RotationSpline`), by
/// `tests/reference/logs.py FILE 10` on the files the ignored test `write_the_noisy_logs`
/// writes: position RMS and max, rotation RMS and max, per σ.
const SCIPY: [[f64; 4]; 5] = [
    [
        1.947552248517115e-08,
        2.0868141438724603e-07,
        1.729059901336749e-05,
        0.00018979336911821064,
    ],
    [
        2.4104484336889153e-06,
        5.725235974908606e-06,
        1.745493230427043e-05,
        0.00019004619037222897,
    ],
    [
        2.4097002372209593e-05,
        5.724616587084641e-05,
        2.8766651466659964e-05,
        0.00020461144524080242,
    ],
    [
        0.00024096324173418447,
        0.0005724554662881701,
        0.00022963060142741978,
        0.0004942542917982016,
    ],
    [
        0.002409625705374595,
        0.00572454847061917,
        0.0022889254991656284,
        0.004942547352347778,
    ],
];

#[test]
#[ignore = "writes the noisy logs for tests/reference/logs.py to $RATMOTION_OUT"]
fn write_the_noisy_logs() {
    let dir = std::env::var("RATMOTION_OUT").expect("RATMOTION_OUT");
    for (i, sigma) in SIGMAS.iter().enumerate() {
        std::fs::write(
            format!("{dir}/noisy-{i}.tum"),
            write_tum(&noisy_log(*sigma, 11)),
        )
        .unwrap();
    }
}

#[test]
fn noise_keeps_the_error_within_twice_scipys_and_moves_the_motion_by_its_size() {
    let clean_log = noisy_log(0.0, 11);
    let (clean, e0) = left_out_errors(&clean_log, K, &FitOptions::DEFAULT);
    let (_, out) = split(&clean_log, K);
    let times: Vec<f64> = out.iter().map(|&i| clean_log[i].time).collect();
    for (i, sigma) in SIGMAS.iter().enumerate() {
        let log = noisy_log(*sigma, 11);
        let (m, e) = left_out_errors(&log, K, &FitOptions::DEFAULT);
        let ours = [
            e.position_rms,
            e.position_max,
            e.rotation_rms,
            e.rotation_max,
        ];
        let ratio: Vec<f64> = ours.iter().zip(SCIPY[i]).map(|(a, b)| a / b).collect();
        // the motion moves by O(σ): against the clean fit, at the left-out times
        let (mut dc, mut dr) = (0.0f64, 0.0f64);
        for (a, b) in clean
            .poses_at_times(&times)
            .unwrap()
            .iter()
            .zip(m.poses_at_times(&times).unwrap())
        {
            dc = dc.max((a.translation.vector - b.translation.vector).norm());
            dr = dr.max(a.rotation.angle_to(&b.rotation));
        }
        println!(
            "σ = {sigma:e}: ours {ours:?}, ours/SciPy {ratio:.3?}; the motion moved {:.2}σ (centre), {:.2}σ (rotation)",
            if *sigma > 0.0 { dc / sigma } else { 0.0 },
            if *sigma > 0.0 { dr / sigma } else { 0.0 }
        );
        // within twice SciPy's at every σ (measured: the centre equal to SciPy's, the
        // rotation 480× better clean, 7.6× at 1e-6, equal from 1e-4, where the noise rules)
        assert!(ratio.iter().all(|r| *r <= 2.0), "σ = {sigma:e}: {ratio:?}");
        if *sigma > 0.0 {
            // no switch that noise can flip: the change is a few σ, the largest over the
            // 900 left-out times of noise of σ per coordinate (measured 3.9σ and 3.0σ, the
            // same at every σ: linear in the noise)
            assert!(
                dc <= 6.0 * sigma && dr <= 6.0 * sigma,
                "σ = {sigma:e}: {dc:e} {dr:e}"
            );
        }
        // and σ → 0 gives back the clean accuracy
        assert!(
            ours[0] <= e0.position_rms + 5.0 * sigma && ours[2] <= e0.rotation_rms + 5.0 * sigma
        );
    }
    // the clean fit itself: the position is SciPy's cubic spline, the rotation far ahead
    assert!(e0.position_rms <= 1.001 * SCIPY[0][0] && e0.rotation_rms < 0.01 * SCIPY[0][2]);
}

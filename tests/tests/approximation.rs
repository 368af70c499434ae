//! Approximation of dense logs within a tolerance (maths §14): the tolerance holds at every
//! sample but the reported outliers, the key counts stay where they were measured, and an
//! isolated glitch is an outlier while a real turn is not.

use nalgebra::{UnitQuaternion, Vector3};
use rational_motion::Position;
use rational_motion::approximate::{Tolerance, approximate};
use rational_motion_tests::logs::tum_fr1_xyz;

fn fr1_xyz() -> Vec<Position> {
    tum_fr1_xyz()
        .iter()
        .map(|p| Position::from_quaternion(p.center, p.rotation).at_time(p.time))
        .collect()
}

/// A smooth unit-sized motion sampled at 100 Hz for 20 s with white noise of `sigma` (metres
/// and radians), seeded.
fn noisy(sigma: f64, seed: u64) -> Vec<Position> {
    use rand::rngs::StdRng;
    use rand::{RngExt, SeedableRng};
    let mut rng = StdRng::seed_from_u64(seed);
    let mut normal = || {
        let (a, b): (f64, f64) = (
            rng.random_range(f64::MIN_POSITIVE..1.0),
            rng.random_range(0.0..1.0),
        );
        sigma * (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    };
    (0..2001)
        .map(|i| {
            let t = i as f64 * 0.01;
            // slow, then fast, then slow: where keys are needed varies along the log
            let s = t + 2.0 * (0.3 * t).sin();
            let c = Vector3::new(s.cos(), (0.7 * s).sin(), 0.1 * s)
                + Vector3::new(normal(), normal(), normal());
            let q = UnitQuaternion::from_scaled_axis(
                Vector3::new(0.3 * s, 0.2 * (0.5 * s).sin(), 0.1)
                    + Vector3::new(normal(), normal(), normal()),
            );
            Position::new(c, q).at_time(t)
        })
        .collect()
}

#[test]
#[ignore = "prints the key counts the next test asserts"]
fn print_key_counts() {
    let log = fr1_xyz();
    for (p, a, _) in FR1_XYZ_KEYS {
        let tol = Tolerance::new(p, f64::to_radians(a)).unwrap();
        let t = std::time::Instant::now();
        let r = approximate(&log, &tol).unwrap();
        println!(
            "fr1/xyz {p} m {a} deg: {} keys of {}, {} outliers, {} rounds, {:?}",
            r.keys().len(),
            log.len(),
            r.outliers().len(),
            r.rounds(),
            t.elapsed()
        );
    }
    for sigma in [1e-4, 1e-3] {
        let log = noisy(sigma, 1);
        for k in [1.0, 3.0, 10.0] {
            let tol = Tolerance::new(k * sigma * 3.0, k * sigma * 3.0).unwrap();
            let r = approximate(&log, &tol).unwrap();
            println!(
                "noisy σ {sigma}, tolerance {k}×3σ: {} keys, {} outliers, {} rounds",
                r.keys().len(),
                r.outliers().len(),
                r.rounds()
            );
        }
    }
}

/// Keys counted on 2026-12-17 (`benches/compare/approximate.py`, whose table the README
/// shows: metres, degrees, keys); a change of more than 10 % must update both.
const FR1_XYZ_KEYS: [(f64, f64, usize); 4] = [
    (0.5e-3, 0.25, 861),
    (1e-3, 0.5, 392),
    (2e-3, 1.0, 197),
    (5e-3, 2.5, 115),
];

#[test]
fn the_tolerance_holds_at_every_sample_but_the_outliers_of_a_recorded_log() {
    let log = fr1_xyz();
    for (p, a, reported) in FR1_XYZ_KEYS {
        let tol = Tolerance::new(p, a.to_radians()).unwrap();
        let r = approximate(&log, &tol).unwrap();
        for (i, e) in r.errors().iter().enumerate() {
            assert!(
                e.within(&tol) || r.outliers().contains(&i),
                "{p} m, {a}°: sample {i} misses by {e:?}"
            );
        }
        // the keys are samples, passed exactly at their times, ends included
        let keys = r.keys();
        assert_eq!((keys[0], *keys.last().unwrap()), (0, log.len() - 1));
        for &k in keys {
            assert!(
                r.errors()[k].position < 1e-12 && r.errors()[k].angle < 1e-7,
                "{k}"
            );
        }
        assert!(r.outliers().iter().all(|o| !keys.contains(o)));
        let n = keys.len() as f64;
        assert!(
            (n - reported as f64).abs() <= 0.1 * reported as f64,
            "{p} m, {a}°: {n} keys, reported {reported}"
        );
        // far fewer keys than samples
        assert!(n < 0.3 * log.len() as f64, "{n}");
        assert!(r.motion().warnings().is_empty());
    }
}

#[test]
fn a_noisy_log_is_carried_by_few_keys_and_a_glitch_is_an_outlier() {
    // σ = 1e-4 on a unit-sized motion, tolerance 10σ: the tolerance holds everywhere with
    // a few dozen keys; then one sample is moved 5 cm off: it alone is an outlier
    let sigma = 1e-4;
    let tol = Tolerance::new(10.0 * sigma, 10.0 * sigma).unwrap();
    let mut log = noisy(sigma, 1);
    let clean = approximate(&log, &tol).unwrap();
    assert!(clean.outliers().is_empty(), "{:?}", clean.outliers());
    assert!(clean.errors().iter().all(|e| e.within(&tol)));
    let keys = clean.keys().len();
    assert!((20..=80).contains(&keys), "{keys} keys");
    log[1000].center.x += 0.05;
    let glitch = approximate(&log, &tol).unwrap();
    assert_eq!(glitch.outliers(), &[1000]);
    assert!(!glitch.keys().contains(&1000));
    for (i, e) in glitch.errors().iter().enumerate() {
        assert!(e.within(&tol) || i == 1000, "sample {i}: {e:?}");
    }
    // the glitch costs at most a few keys near it
    assert!(
        glitch.keys().len() <= keys + 4,
        "{} vs {keys}",
        glitch.keys().len()
    );
}

#[test]
fn a_real_turn_is_not_an_outlier_and_untimed_samples_are_taken_at_their_indices() {
    // a sharp but real corner: every sample near it disagrees with its neighbours' cubic,
    // so none is an outlier and keys gather there instead
    let log: Vec<Position> = (0..401)
        .map(|i| {
            let t = i as f64 * 0.01;
            let x = if t < 2.0 { t } else { 2.0 };
            let y = if t < 2.0 { 0.0 } else { t - 2.0 };
            Position::new(
                [x, y, 0.0],
                UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, 0.1 * t)),
            )
        })
        .collect();
    let tol = Tolerance::new(1e-3, 0.1f64.to_radians()).unwrap();
    let r = approximate(&log, &tol).unwrap();
    assert!(r.outliers().is_empty(), "{:?}", r.outliers());
    assert!(r.errors().iter().all(|e| e.within(&tol)));
    let near = r.keys().iter().filter(|k| (190..=210).contains(*k)).count();
    assert!(near >= 3, "{:?}", r.keys());
    assert_eq!(r.motion().time_range(), Some((0.0, 400.0)));
}

#[test]
fn bad_tolerances_and_velocity_data_are_refused() {
    assert!(Tolerance::new(0.0, 0.1).is_err());
    assert!(Tolerance::new(1e-3, f64::NAN).is_err());
    let log: Vec<Position> = fr1_xyz()[..10]
        .iter()
        .map(|p| p.with_linear_velocity(Vector3::x()))
        .collect();
    let e = approximate(&log, &Tolerance::new(1e-3, 0.01).unwrap()).unwrap_err();
    assert!(e.to_string().contains("poses only"), "{e}");
}

//! Criterion benchmarks: `cargo bench -p rational-motion-benches`, one bench target per
//! solver crate (`--bench spherical`, `--bench translation`, `--bench motion`; and
//! `--bench foundation` for the building blocks), so each can be profiled alone.
//!
//! This library holds the benchmark data, shared with the SciPy comparison
//! (`benches/compare/`).

use rational_motion::{HermiteData, Position};
use rational_motion_testkit::HelicalMotion;

/// The seed of the benchmark motion.
pub const SEED: u64 = 1;
/// Its parameter spacing (about 0.2–0.4 rad of rotation between positions).
pub const SPACING: f64 = 0.4;

/// `count` positions of the seeded helical benchmark motion, with velocity quaternions
/// and tangents.
pub fn positions(count: usize) -> Vec<Position> {
    rational_motion_tests::positions(&HelicalMotion::new(SEED).sample_uniform(SPACING, count))
}

/// The poses of [`positions`] at the uneven key times $\tau_\ell = \ell + 10^{-4}\ell^2$ (no
/// derivative data): the timed benchmark (`motion/pose_at_time`).
pub fn timed_poses(count: usize) -> Vec<Position> {
    positions(count)
        .into_iter()
        .enumerate()
        .map(|(l, p)| {
            Position::from_quaternion(p.center, p.rotation)
                .at_time(l as f64 + 1e-4 * (l * l) as f64)
        })
        .collect()
}

/// The prepared data of [`positions`].
///
/// # Panics
/// Never for counts 2N + 1 ≥ 3: the helical motion is valid data (tested in `tests/`).
pub fn data(count: usize) -> HermiteData {
    HermiteData::new(&positions(count)).expect("the helical benchmark motion is valid data")
}

/// The poses only (no derivative data) of [`positions`]: the pose-only benchmark, where the
/// velocities are estimated and the tangents too.
///
/// # Panics
/// As [`data`].
pub fn pose_only_data(count: usize) -> HermiteData {
    let poses: Vec<Position> = positions(count)
        .into_iter()
        .map(|p| Position::from_quaternion(p.center, p.rotation))
        .collect();
    HermiteData::new(&poses).expect("the helical benchmark motion is valid data")
}

/// `count` poses of a random walk of rotations, the motion SciPy users benchmark
/// `RotationSpline` with ([`rational_motion_tests::random_walk`], whose home it is: the
/// tests fit it too).
pub use rational_motion_tests::random_walk;

/// Runs `f` single-threaded: with the `parallel` feature inside a one-thread rayon pool,
/// so that the fits' per-segment maps run one after the other; directly without it.
///
/// # Panics
/// If rayon cannot build the pool.
pub fn single_threaded<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    #[cfg(feature = "parallel")]
    {
        rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("a one-thread pool")
            .install(f)
    }
    #[cfg(not(feature = "parallel"))]
    {
        f()
    }
}

/// The recorded-log benchmark: 20 000 timed poses of the synthetic motion-capture log of the
/// tests (`rational_motion_tests::logs::synthetic_log`: 300 Hz, noise, rounding, holds, late
/// frames), poses and times only.
pub fn recorded_log() -> Vec<Position> {
    rational_motion_tests::logs::synthetic_log(20_000, 300.0, 7)
        .iter()
        .map(|p| Position::from_quaternion(p.center, p.rotation).at_time(p.time))
        .collect()
}

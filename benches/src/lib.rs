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

/// The prepared data of [`positions`].
///
/// # Panics
/// Never for counts 2N + 1 ≥ 3: the helical motion is valid data (tested in `tests/`).
pub fn data(count: usize) -> HermiteData {
    HermiteData::new(&positions(count)).expect("the helical benchmark motion is valid data")
}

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

//! Cross-crate integration tests live in `tests/tests/`; this library holds their shared
//! helpers.

use nalgebra::Quaternion;
use rand::RngExt;

/// A random quaternion with components uniform in `[-1, 1)`.
pub fn random_quaternion<R: RngExt>(rng: &mut R) -> Quaternion<f64> {
    Quaternion::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    )
}

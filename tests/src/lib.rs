//! Cross-crate integration tests live in `tests/tests/`; this library holds their shared
//! helpers.

use nalgebra::Quaternion;
use rand::RngExt;
use rational_motion::Position;
use rational_motion_testkit::Samples;

/// The facade's positions for sampled test data: centre, rotation, velocity quaternion and
/// tangent of every sample.
pub fn positions(d: &Samples) -> Vec<Position> {
    d.rotations
        .iter()
        .zip(&d.centers)
        .zip(d.velocities.iter().zip(&d.tangents))
        .map(|((q, c), (u, t))| {
            Position::from_quaternion(*c, *q)
                .with_velocity_quaternion(*u)
                .with_tangent(*t)
        })
        .collect()
}

/// A random quaternion with components uniform in `[-1, 1)`.
pub fn random_quaternion<R: RngExt>(rng: &mut R) -> Quaternion<f64> {
    Quaternion::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    )
}

/// Rounds every number in a JSON value for snapshots: to 9 significant digits, with
/// magnitudes below 1e-9 written as 0. What is rounded away is rounding noise (the
/// last digits of sums, quadrature error estimates near 1e-12), which may differ between
/// platforms' math libraries; what is kept is far beyond the SPEC's printed precision.
pub fn rounded(v: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() => {
                let r = if x.abs() < 1e-9 {
                    0.0
                } else {
                    format!("{x:.8e}").parse().unwrap_or(x)
                };
                serde_json::Number::from_f64(r).map_or(Value::Null, Value::Number)
            }
            _ => Value::Number(n),
        },
        Value::Array(a) => Value::Array(a.into_iter().map(rounded).collect()),
        Value::Object(o) => Value::Object(o.into_iter().map(|(k, v)| (k, rounded(v))).collect()),
        other => other,
    }
}

pub mod fuzz;

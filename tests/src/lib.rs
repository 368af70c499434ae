//! The workspace's integration tests live in `tests/tests/`; this library holds their shared
//! helpers (and the fuzz target's path, [`fuzz`]).

use nalgebra::Quaternion;
use rand::RngExt;
use rational_motion::{HermiteData, Position, RationalMotion, State};
use rational_motion_testkit::{Samples, spec};

/// The states of a timed motion at `count + 1` equally spaced times from its first to its
/// last, each with its time, after checking what every timed motion must satisfy there:
/// the map τ ↦ u strictly increasing with a positive derivative, finite velocities.
///
/// # Panics
/// Where one of those fails (naming `name` and the time), or for a motion without times.
pub fn states_in_time(m: &RationalMotion, count: u32, name: &str) -> Vec<(f64, State)> {
    let (a, b) = m.time_range().expect("a motion with times");
    let mut last = -1.0;
    (0..=count)
        .map(|j| {
            let tau = (a + (b - a) * f64::from(j) / f64::from(count)).min(b);
            let (u, du) = m.parameter_at_time(tau).expect("τ in range");
            assert!(u > last && du > 0.0, "{name}: map at {tau}");
            last = u;
            let s = m.state_at_time(tau).expect("τ in range");
            assert!(
                s.linear_velocity
                    .iter()
                    .chain(s.angular_velocity.iter())
                    .all(|x| x.is_finite()),
                "{name}: velocity at {tau}"
            );
            (tau, s)
        })
        .collect()
}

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

/// The worked example's positions at the parameters `s` (with velocity quaternions and
/// unit tangents).
pub fn spec_positions(s: &[f64]) -> Vec<Position> {
    positions(&spec::sample(s))
}

/// The validated data of the worked example's five positions, $s = 0, ½, 1, 3/2, 2$.
pub fn five_positions() -> HermiteData {
    match HermiteData::new(&spec_positions(&[0.0, 0.5, 1.0, 1.5, 2.0])) {
        Ok(d) => d,
        Err(e) => panic!("the worked example is valid data: {e}"),
    }
}

/// The given velocity quaternions of data whose velocities are all given (sign aligned
/// and normalised with their rotations).
pub fn given_velocities(d: &HermiteData) -> Vec<Quaternion<f64>> {
    let r = d.rotations();
    (0..r.position_count())
        .map(|p| match r.given(p) {
            Some(u) => u,
            None => panic!("position {p} has no given velocity"),
        })
        .collect()
}

/// Rotations and centres only (no derivative data) of sampled data.
pub fn poses(d: &Samples) -> Vec<Position> {
    d.rotations
        .iter()
        .zip(&d.centers)
        .map(|(q, c)| Position::from_quaternion(*c, *q))
        .collect()
}

/// `count` poses of a random walk of rotations, the motion SciPy users benchmark
/// `RotationSpline` with: `Rotation.from_rotvec(cumsum(normal(0, 0.05, (count, 3))))`
/// (seeded; normal deviates by Box–Muller), the centre moving along x.
pub fn random_walk(count: usize, seed: u64) -> Vec<Position> {
    use nalgebra::{UnitQuaternion, Vector3};
    use rand::rngs::StdRng;
    use rand::{RngExt, SeedableRng};
    let mut rng = StdRng::seed_from_u64(seed);
    let mut normal = || {
        let (a, b): (f64, f64) = (
            rng.random_range(f64::MIN_POSITIVE..1.0),
            rng.random_range(0.0..1.0),
        );
        0.05 * (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    };
    let mut v = Vector3::zeros();
    (0..count)
        .map(|i| {
            v += Vector3::new(normal(), normal(), normal());
            Position::new(
                [0.1 * i as f64, 0.0, 0.0],
                UnitQuaternion::from_scaled_axis(v),
            )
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
/// platforms' math libraries; what is kept is far beyond the source's printed precision.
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

pub mod convergence;
pub mod fuzz;
pub mod logs;

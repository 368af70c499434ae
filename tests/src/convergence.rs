//! The convergence study behind `docs/figures/convergence.svg` (`cargo xtask figures`):
//! the largest rotation and centre errors of each method against the number of segments
//! on a smooth motion (a torque-free tumbling body), with exact and with estimated
//! derivative data, beside a parametric baseline written here: what common libraries do
//! with keys on a uniform parameter (slerp between the keys for the rotation, a natural
//! cubic spline through the centres on the key index).

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rational_motion::{
    Coupling, FitOptions, HermiteData, Layout, Method, Position, RationalMotion, fit,
};
use rational_motion_testkit::{Samples, TumblingBody, distance_to_curve, distance_to_path};

/// Numbers of keys (2N + 1 for N segments).
pub const KEYS: [usize; 5] = [9, 17, 33, 65, 129];

/// One curve of the figure: errors at [`KEYS`].
#[derive(Debug, Clone)]
pub struct Series {
    /// The method's name.
    pub name: String,
    /// Whether the derivative data were exact (else estimated from the poses).
    pub exact: bool,
    /// Largest rotation error (radians) per key count.
    pub rotation: Vec<f64>,
    /// Largest centre error per key count.
    pub centre: Vec<f64>,
}

impl Series {
    /// The observed order of the last two halvings of the spacing.
    pub fn order(values: &[f64]) -> f64 {
        let n = values.len();
        ((values[n - 3] / values[n - 2]).log2() + (values[n - 2] / values[n - 1]).log2()) / 2.0
    }
}

/// Samples per segment at which the errors are measured.
const PER_SEGMENT: usize = 24;

fn body() -> TumblingBody {
    TumblingBody::new(6.0)
}

/// The largest errors of a curve `pose(u)` for `u` in `[0, segments]`, whose segment `k`
/// spans the body's parameters `s[a] … s[b]` for `(a, b) = positions(k)`.
fn errors(
    pose: impl Fn(f64) -> (Quaternion<f64>, Vector3<f64>),
    segments: usize,
    positions: impl Fn(usize) -> (usize, usize),
    s: &[f64],
) -> (f64, f64) {
    let body = body();
    let (mut rot, mut cen) = (0.0f64, 0.0f64);
    for k in 0..segments {
        let (a, b) = positions(k);
        let (s0, s1) = (s[a], s[b]);
        let pad = 0.5 * (s1 - s0);
        let (lo, hi) = ((s0 - pad).max(0.0), (s1 + pad).min(body.duration()));
        for j in 0..=PER_SEGMENT {
            let (q, c) = pose(k as f64 + j as f64 / PER_SEGMENT as f64);
            rot = rot.max(distance_to_curve(&q, |x| body.rotation(x).0, lo, hi).0);
            cen = cen.max(distance_to_path(&c, |x| body.center(x).0, lo, hi).0);
        }
    }
    (rot, cen)
}

fn positions(d: &Samples, exact: bool) -> Vec<Position> {
    d.rotations
        .iter()
        .zip(&d.centers)
        .zip(d.velocities.iter().zip(&d.tangents))
        .map(|((q, c), (u, t))| {
            let p = Position::from_quaternion(*c, *q);
            if exact {
                p.with_velocity_quaternion(*u).with_tangent(*t)
            } else {
                p
            }
        })
        .collect()
}

fn motion_errors(m: &RationalMotion, s: &[f64]) -> (f64, f64) {
    errors(
        |u| {
            let p = m.pose(u).unwrap_or_else(|_| unreachable!("u is in range"));
            (p.rotation.into_inner(), p.translation.vector)
        },
        m.segment_count(),
        |k| m.segment_positions(k),
        s,
    )
}

/// The baseline at `n` keys: slerp between consecutive keys and a natural cubic spline
/// through the centres, both on the key index (two keys per segment of the figure).
fn baseline_errors(d: &Samples) -> (f64, f64) {
    let n = d.centers.len();
    // natural cubic spline on the index: second derivatives M from the tridiagonal system
    let mut m = vec![Vector3::zeros(); n];
    let mut c = vec![0.0; n];
    let mut r = vec![Vector3::zeros(); n];
    for i in 1..n - 1 {
        let rhs = (d.centers[i + 1] - 2.0 * d.centers[i] + d.centers[i - 1]) * 6.0;
        let denom = 4.0 - c[i - 1];
        c[i] = 1.0 / denom;
        r[i] = (rhs - r[i - 1]) / denom;
    }
    for i in (1..n - 1).rev() {
        m[i] = r[i] - m[i + 1] * c[i];
    }
    let spline = |x: f64| {
        let i = (x.floor() as usize).min(n - 2);
        let t = x - i as f64;
        d.centers[i] * (1.0 - t)
            + d.centers[i + 1] * t
            + (m[i] * ((1.0 - t).powi(3) - (1.0 - t)) + m[i + 1] * (t.powi(3) - t)) / 6.0
    };
    let slerp = |x: f64| {
        let i = (x.floor() as usize).min(n - 2);
        let t = x - i as f64;
        let a = UnitQuaternion::from_quaternion(d.rotations[i]);
        let mut b = UnitQuaternion::from_quaternion(d.rotations[i + 1]);
        if a.coords.dot(&b.coords) < 0.0 {
            b = UnitQuaternion::from_quaternion(-b.into_inner());
        }
        a.slerp(&b, t).into_inner()
    };
    let segments = (n - 1) / 2;
    errors(
        |u| (slerp(2.0 * u), spline(2.0 * u)),
        segments,
        |k| (2 * k, 2 * k + 2),
        &d.s,
    )
}

/// The study: every method with exact and estimated data, and the baseline.
pub fn study() -> Vec<Series> {
    let triples = FitOptions::DEFAULT.with_layout(Layout::Triples);
    let keys = FitOptions::DEFAULT.with_layout(Layout::Keys);
    let methods = [
        ("key layout (the default without velocities)", keys),
        (
            "natural, triple layout (the default with velocities)",
            triples,
        ),
        (
            "deg5 local",
            FitOptions::DEFAULT.with_method(Method::Degree5(Coupling::Local)),
        ),
        (
            "deg5 coupled",
            FitOptions::DEFAULT.with_method(Method::Degree5(Coupling::Coupled)),
        ),
        (
            "deg6 local",
            FitOptions::DEFAULT.with_method(Method::Degree6(Coupling::Local)),
        ),
        (
            "fixed β = 1",
            FitOptions::DEFAULT.with_method(Method::FixedBeta(None)),
        ),
    ];
    let samples: Vec<Samples> = KEYS.iter().map(|&n| body().sample_uniform(n)).collect();
    let mut out = Vec::new();
    for exact in [true, false] {
        for (name, options) in &methods {
            let (mut rotation, mut centre) = (Vec::new(), Vec::new());
            for d in &samples {
                let data = HermiteData::new(&positions(d, exact))
                    .unwrap_or_else(|e| unreachable!("the tumbling body's keys are valid: {e}"));
                let m = fit(&data, options)
                    .unwrap_or_else(|e| unreachable!("{name} fits the tumbling body: {e}"));
                let (r, c) = motion_errors(&m, &d.s);
                rotation.push(r);
                centre.push(c);
            }
            out.push(Series {
                name: (*name).to_string(),
                exact,
                rotation,
                centre,
            });
        }
    }
    let (mut rotation, mut centre) = (Vec::new(), Vec::new());
    for d in &samples {
        let (r, c) = baseline_errors(d);
        rotation.push(r);
        centre.push(c);
    }
    out.push(Series {
        name: "baseline: slerp + cubic spline on a uniform parameter".into(),
        exact: false,
        rotation,
        centre,
    });
    out
}

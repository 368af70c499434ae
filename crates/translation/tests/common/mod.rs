//! Shared helpers: one place makes the API calls, the tests feed it data.
#![allow(
    dead_code,
    missing_docs,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic
)]

use nalgebra::Vector3;
use rational_motion_quat::chi_derivative;
use rational_motion_spherical::{Mode, SphericalSpline};
use rational_motion_testkit::{Samples, SmoothMotion};
use rational_motion_translation::{Coupling, Method, Translation, TranslationOptions, fit};

pub(crate) fn spline(d: &Samples) -> SphericalSpline {
    SphericalSpline::fit(&d.rotations, &d.velocities, Mode::Strict).unwrap()
}

pub(crate) fn options(method: Method, coupling: Coupling, delta: f64) -> TranslationOptions {
    TranslationOptions {
        method,
        coupling,
        delta,
        ..Default::default()
    }
}

/// Spherical and translational fit of sampled data.
pub(crate) fn fit_samples(
    d: &Samples,
    method: Method,
    coupling: Coupling,
    delta: f64,
) -> (SphericalSpline, Translation) {
    let s = spline(d);
    let t = fit(
        &s,
        &d.centers,
        &d.tangents,
        &options(method, coupling, delta),
    )
    .unwrap_or_else(|e| panic!("{method} {coupling:?}: {e}"));
    (s, t)
}

/// c and c' of segment k at local t.
pub(crate) fn centre(
    s: &SphericalSpline,
    t: &Translation,
    k: usize,
    at: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let w = &t.segments[k].w;
    let r = s.segments()[k].r();
    let [w0, w1, _] = w.eval_with_derivatives(at);
    let [r0, r1, _] = r.eval_with_derivatives(at);
    let c = w0 / r0;
    (c, (w1 - c * r1) / r0)
}

/// The velocity of the body point p̂ on segment k at local t: c' + R' p̂.
pub(crate) fn point_velocity(
    s: &SphericalSpline,
    t: &Translation,
    k: usize,
    at: f64,
    p: &Vector3<f64>,
) -> Vector3<f64> {
    let (_, dc) = centre(s, t, k, at);
    let [q, dq, _] = s.segments()[k].q.eval_with_derivatives(at);
    dc + chi_derivative(&q, &dq) * p
}

/// The angle between the one-sided velocities of p̂ at every junction.
pub(crate) fn junction_angles(s: &SphericalSpline, t: &Translation, p: &Vector3<f64>) -> Vec<f64> {
    (0..s.segment_count() - 1)
        .map(|k| {
            let a = point_velocity(s, t, k, 1.0, p);
            let b = point_velocity(s, t, k + 1, 0.0, p);
            a.cross(&b).norm().atan2(a.dot(&b))
        })
        .collect()
}

/// Admissible samples of seeded smooth motions (inadmissible seeds skipped: see the
/// spherical crate's docs on the torsion of the rotation), at least `min` of `seeds`.
pub(crate) fn admissible_samples(
    seeds: u64,
    min: usize,
    spacing: f64,
    positions: usize,
) -> Vec<Samples> {
    let out: Vec<_> = (0..seeds)
        .map(|seed| SmoothMotion::new(seed).sample_uniform(-1.0, spacing, positions))
        .filter(|d| SphericalSpline::fit(&d.rotations, &d.velocities, Mode::Strict).is_ok())
        .collect();
    assert!(
        out.len() >= min,
        "only {} of {seeds} seeds admissible",
        out.len()
    );
    out
}

pub(crate) fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

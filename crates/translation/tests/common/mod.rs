//! Shared helpers: one place makes the API calls, the tests feed it data.
#![allow(dead_code)]

use nalgebra::Vector3;
use rational_motion_quat::chi_derivative;
use rational_motion_spherical::{Mode, RotationKeys, SphericalSpline};
use rational_motion_testkit::{Samples, SmoothMotion};
use rational_motion_translation::{
    CenterKeys, FitOptions, Frame, Method, SegmentInput, Settings, TranslationalPart, fit,
};

/// The rotation keys of sampled data (with their velocity quaternions).
pub(crate) fn rotation_keys(d: &Samples) -> RotationKeys {
    RotationKeys::from_quaternions(&d.rotations, &d.velocities).unwrap()
}

/// The centre keys of sampled data (with their tangents).
pub(crate) fn centre_keys(d: &Samples) -> CenterKeys {
    let tangents: Vec<Option<Vector3<f64>>> = d.tangents.iter().map(|t| Some(*t)).collect();
    CenterKeys::new(&d.centers, &tangents).unwrap()
}

pub(crate) fn spline(d: &Samples) -> SphericalSpline {
    SphericalSpline::fit(&rotation_keys(d), Mode::Strict).unwrap()
}

/// The options of the source's formulation (the given frame), which the reference values
/// and the structural tests (degrees, minimality in the family) are stated in.
pub(crate) fn options(method: Method, delta: f64) -> FitOptions {
    FitOptions::DEFAULT
        .with_method(method)
        .with_delta(delta)
        .with_frame(Frame::Given)
}

pub(crate) fn settings(delta: f64) -> Settings {
    Settings::new(delta, rational_motion_translation::QUADRATURE_TOLERANCE).unwrap()
}

/// Spherical and translational fit of sampled data.
pub(crate) fn fit_samples(
    d: &Samples,
    method: Method,
    delta: f64,
) -> (SphericalSpline, TranslationalPart) {
    let s = spline(d);
    let t = fit(&s, &centre_keys(d), &options(method.clone(), delta))
        .unwrap_or_else(|e| panic!("{method}: {e}"));
    (s, t)
}

/// Segment `k`'s input of sampled data.
pub(crate) fn segment_input(s: &SphericalSpline, d: &Samples, k: usize) -> SegmentInput {
    SegmentInput::new(
        &s.segments()[k],
        d.segment_centers(2 * k),
        d.segment_tangents(2 * k),
    )
}

/// c and c' of segment k at local t.
pub(crate) fn centre(
    s: &SphericalSpline,
    t: &TranslationalPart,
    k: usize,
    at: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let curve = rational_motion_poly::RationalCurve::new(t.segments[k].w, s.segments()[k].r());
    let [c, dc, _] = curve.eval_with_derivatives(at);
    (c, dc)
}

/// The velocity of the body point p̂ on segment k at local t: c' + R' p̂.
pub(crate) fn point_velocity(
    s: &SphericalSpline,
    t: &TranslationalPart,
    k: usize,
    at: f64,
    p: &Vector3<f64>,
) -> Vector3<f64> {
    let (_, dc) = centre(s, t, k, at);
    let [q, dq, _] = s.segments()[k].q().eval_with_derivatives(at);
    dc + chi_derivative(&q, &dq) * p
}

/// The angle between the one-sided velocities of p̂ at every junction.
pub(crate) fn junction_angles(
    s: &SphericalSpline,
    t: &TranslationalPart,
    p: &Vector3<f64>,
) -> Vec<f64> {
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
        .filter(|d| SphericalSpline::fit(&rotation_keys(d), Mode::Strict).is_ok())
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

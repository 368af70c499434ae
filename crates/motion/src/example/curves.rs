//! The curves of the SPEC §6 reference example, with analytic derivatives.
//!
//! $q(s) = (s + \cos(\pi s/4),\ s^3,\ s + \sin(\pi s/4),\ \sqrt{s^2+1})$, $\tilde q = q/|q|$,
//! $\tilde c(s) = 3(\log(s+1)\sin(\pi s/3),\ \log(s+1)\cos(\pi s/3),\ \sqrt{s^2+1})$.
//!
//! This file depends on nalgebra only: the test kit of the workspace includes it too.

use nalgebra::{Quaternion, Vector3};
use std::f64::consts::PI;

/// The unit quaternion curve $\tilde q = q/|q|$ and its derivative
/// $\tilde q' = q'/|q| - q\,(q\cdot q')/|q|^3$, from $q$ and $q'$.
pub fn normalize_with_derivative(
    q: Quaternion<f64>,
    dq: Quaternion<f64>,
) -> (Quaternion<f64>, Quaternion<f64>) {
    let n = q.norm();
    (q / n, dq / n - q * (q.dot(&dq) / (n * n * n)))
}

/// The (not unit) quaternion curve $q(s)$ and $q'(s)$.
pub fn q_raw(s: f64) -> (Quaternion<f64>, Quaternion<f64>) {
    let a = PI * s / 4.0;
    let root = (s * s + 1.0).sqrt();
    (
        Quaternion::new(s + a.cos(), s * s * s, s + a.sin(), root),
        Quaternion::new(
            1.0 - PI / 4.0 * a.sin(),
            3.0 * s * s,
            1.0 + PI / 4.0 * a.cos(),
            s / root,
        ),
    )
}

/// $\tilde q(s)$ and $\tilde q'(s)$: the rotation and its velocity quaternion.
pub fn rotation(s: f64) -> (Quaternion<f64>, Quaternion<f64>) {
    let (q, dq) = q_raw(s);
    normalize_with_derivative(q, dq)
}

/// $\tilde c(s)$ and $\tilde c'(s)$: the centre and its derivative.
pub fn center(s: f64) -> (Vector3<f64>, Vector3<f64>) {
    let b = PI * s / 3.0;
    let l = (s + 1.0).ln();
    let root = (s * s + 1.0).sqrt();
    (
        Vector3::new(l * b.sin(), l * b.cos(), root) * 3.0,
        Vector3::new(
            b.sin() / (s + 1.0) + l * PI / 3.0 * b.cos(),
            b.cos() / (s + 1.0) - l * PI / 3.0 * b.sin(),
            s / root,
        ) * 3.0,
    )
}

//! The angle between two vectors of ℝ³, the one definition every layer uses.

use nalgebra::Vector3;

/// The angle between two vectors, accurate for small angles (`atan2` of the cross and dot
/// products, not `acos`), 0 if either vanishes, for vectors of any finite size: each is
/// scaled to its largest component first, so products of huge (or tiny) components
/// neither overflow nor underflow.
///
/// ```
/// use rational_motion_poly::angle_between;
/// use nalgebra::Vector3;
/// let a = Vector3::new(1e200, 0.0, 0.0);
/// let b = Vector3::new(1e200, 1e190, 0.0);
/// assert!((angle_between(&a, &b) - 1e-10).abs() < 1e-24);
/// ```
pub fn angle_between(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let scale = |v: &Vector3<f64>| {
        let m = v.amax();
        if m > 0.0 && m.is_finite() { v / m } else { *v }
    };
    let (a, b) = (scale(a), scale(b));
    a.cross(&b).norm().atan2(a.dot(&b))
}

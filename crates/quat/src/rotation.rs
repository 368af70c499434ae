//! Comparing rotations and their derivatives: the angle between two rotations, and the
//! split of a one-sided derivative at a junction ([maths §2](crate::maths#junction-test)).

use nalgebra::Quaternion;

/// The angle (radians, in $[0, \pi]$) of the rotation from $\chi(a)$ to $\chi(b)$, for
/// nonzero quaternions of any length:
/// $2\operatorname{atan2}(\lvert\operatorname{vec}(\bar a b)\rvert, \lvert\operatorname{re}(\bar a b)\rvert)$
/// ([maths](crate::maths#rotation-angle)). Accurate for tiny angles, and the same for $b$
/// and $-b$.
#[inline]
pub fn rotation_angle(a: &Quaternion<f64>, b: &Quaternion<f64>) -> f64 {
    let r = a.conjugate() * b;
    2.0 * r.imag().norm().atan2(r.w.abs())
}

/// The least-squares split $m_- \approx a\,Q + b\,m_+$ of a one-sided derivative $m_-$ into
/// the rotation $Q$ and the other side's derivative $m_+$ (rotational G¹ at a junction,
/// [maths §2](crate::maths#g1)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentSplit {
    /// $a$: the part along $Q$ (a change of $\lvert q\rvert$, no rotation).
    pub along: f64,
    /// $b$: the ratio of the parametrisation speeds; G¹ needs $b > 0$.
    pub ratio: f64,
    /// $\lvert m_- - a Q - b\,m_+\rvert / \lvert m_-\rvert$: zero (to rounding) when the
    /// junction is rotationally G¹.
    pub residual: f64,
}

/// Splits `left` $= m_-$ as $a\,Q + b\,m_+$ with `q` $= Q$ and `right` $= m_+$, by the
/// $2\times2$ normal equations. `q` and `right` must be linearly independent (a moving
/// rotation); otherwise the result is not finite.
pub fn split_tangent(
    q: &Quaternion<f64>,
    left: &Quaternion<f64>,
    right: &Quaternion<f64>,
) -> TangentSplit {
    let (g11, g12, g22) = (q.dot(q), q.dot(right), right.dot(right));
    let (h1, h2) = (q.dot(left), right.dot(left));
    let det = g11 * g22 - g12 * g12;
    let along = (h1 * g22 - h2 * g12) / det;
    let ratio = (g11 * h2 - g12 * h1) / det;
    let residual = (left - q * along - right * ratio).norm() / left.norm();
    TangentSplit {
        along,
        ratio,
        residual,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    #[test]
    fn angles_of_known_rotations() {
        let id = Quaternion::new(1.0, 0.0, 0.0, 0.0);
        for angle in [0.0, 1e-9, 0.3, 2.0, std::f64::consts::PI] {
            let r = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle);
            let got = rotation_angle(&id, r.quaternion());
            assert!(
                (got - angle).abs() <= 1e-15 * angle.max(1.0),
                "{angle}: {got}"
            );
            // the other sign and any length describe the same rotation
            assert!((rotation_angle(&(id * 3.0), &-r.quaternion()) - got).abs() < 1e-15);
        }
        // tiny angles keep their relative accuracy
        let r = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 1e-12);
        assert!((rotation_angle(&id, r.quaternion()) / 1e-12 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn split_recovers_the_combination() {
        let q = Quaternion::new(0.5, 0.5, -0.5, 0.5);
        let right = Quaternion::new(0.1, -0.3, 0.2, 0.4);
        let left = q * 0.7 + right * 1.8;
        let s = split_tangent(&q, &left, &right);
        assert!((s.along - 0.7).abs() < 1e-14 && (s.ratio - 1.8).abs() < 1e-14);
        assert!(s.residual < 1e-15);
        // a component outside span(Q, m₊) shows in the residual
        let off = left + Quaternion::new(0.0, 0.0, 0.0, 0.01);
        assert!(split_tangent(&q, &off, &right).residual > 1e-3);
    }
}

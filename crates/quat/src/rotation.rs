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
    /// $b$: the ratio of the parametrisation speeds; G¹ needs $b > 0$. `None` at a rest
    /// (no rotation on the right, [`REST_SPEED`]), where no ratio is defined.
    pub ratio: Option<f64>,
    /// $\lvert m_- - a Q - b\,m_+\rvert / \lvert m_-\rvert$: zero (to rounding) when the
    /// junction is rotationally G¹. At a rest on the right it is the left side's rotating
    /// part relative to $\lvert m_-\rvert$: zero when the left rests too.
    pub residual: f64,
}

/// A one-sided derivative $m$ whose part orthogonal to $Q$ is at most this times
/// $\lvert Q\rvert$ does not rotate: an angular speed of $2\cdot10^{-12}$ rad per unit of the
/// parameter, far below any motion and far above the rounding ($\approx 10^{-17}$) of a
/// derivative that is exactly along $Q$.
pub const REST_SPEED: f64 = 1e-12;

/// Splits `left` $= m_-$ as $a\,Q + b\,m_+$ with `q` $= Q$ and `right` $= m_+$, by the
/// $2\times2$ normal equations. Where `right` does not rotate ([`REST_SPEED`]) the split is
/// $a\,Q$ alone and [`TangentSplit::ratio`] is `None`. Finite for every finite input with
/// $Q \ne 0$.
pub fn split_tangent(
    q: &Quaternion<f64>,
    left: &Quaternion<f64>,
    right: &Quaternion<f64>,
) -> TangentSplit {
    let g11 = q.dot(q);
    let perp = |m: &Quaternion<f64>| m - q * (q.dot(m) / g11);
    let left_norm = left.norm();
    let relative = |x: f64| if left_norm > 0.0 { x / left_norm } else { 0.0 };
    let rest = REST_SPEED * g11.sqrt();
    if perp(right).norm() <= rest {
        let along = q.dot(left) / g11;
        // both sides at rest: G¹ holds (the left side's rounding is no rotation)
        let turning = perp(left).norm();
        return TangentSplit {
            along,
            ratio: None,
            residual: if turning <= rest {
                0.0
            } else {
                relative(turning)
            },
        };
    }
    let (g12, g22) = (q.dot(right), right.dot(right));
    let (h1, h2) = (q.dot(left), right.dot(left));
    let det = g11 * g22 - g12 * g12;
    let along = (h1 * g22 - h2 * g12) / det;
    let ratio = (g11 * h2 - g12 * h1) / det;
    let residual = relative((left - q * along - right * ratio).norm());
    TangentSplit {
        along,
        ratio: Some(ratio),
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
        assert!((s.along - 0.7).abs() < 1e-14);
        assert!((s.ratio.unwrap() - 1.8).abs() < 1e-14);
        assert!(s.residual < 1e-15);
        // a component outside span(Q, m₊) shows in the residual
        let off = left + Quaternion::new(0.0, 0.0, 0.0, 0.01);
        assert!(split_tangent(&q, &off, &right).residual > 1e-3);
    }

    #[test]
    fn rests_split_without_a_ratio_and_stay_finite() {
        let q = Quaternion::new(0.6, 0.0, 0.8, 0.0);
        let turning = Quaternion::new(0.0, 0.3, 0.0, 0.1);
        // both sides rest: G¹ holds vacuously
        let s = split_tangent(&q, &(q * 0.4), &(q * -0.2));
        assert_eq!(s.ratio, None);
        assert!((s.along - 0.4).abs() < 1e-15 && s.residual < 1e-15);
        // zero derivatives on both sides
        let zero = Quaternion::new(0.0, 0.0, 0.0, 0.0);
        let s = split_tangent(&q, &zero, &zero);
        assert_eq!((s.along, s.ratio, s.residual), (0.0, None, 0.0));
        // turning into a rest: the left side's rotation is the whole residual
        let s = split_tangent(&q, &turning, &(q * 0.5));
        assert_eq!(s.ratio, None);
        assert!((s.residual - 1.0).abs() < 1e-15, "{}", s.residual);
        // turning out of a rest: ratio 0, so not G¹ (b must be > 0)
        let s = split_tangent(&q, &(q * 0.5), &turning);
        assert!(s.ratio.unwrap().abs() < 1e-15 && s.residual < 1e-15);
    }
}

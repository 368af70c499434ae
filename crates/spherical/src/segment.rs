//! One segment of the spherical spline: the closed form [(3)–(5)](crate::maths#eq-3).

use crate::{
    Admissibility, AdmissibilityCondition, Alphas, DETERMINANT_TOLERANCE, ExistenceDeterminant,
};
use nalgebra::Quaternion;
use rational_motion_poly::{InteriorNode, Poly, to_bernstein};
use rational_motion_quat::QuatPoly;
use thiserror::Error;

/// Below this value of $\min r/\max r$ on $\[0, 1\]$, $r = |q|^2$ counts as vanishing:
/// [`SegmentError::VanishingNorm`]. At $10^{-8}$ the cubic passes within $10^{-4}$ of
/// the origin of ℍ relative to its size, and $c = w/r$ would amplify rounding by $10^8$
/// ([maths §9](crate::maths#norm-check)).
pub(crate) const NORM_TOLERANCE: f64 = 1e-8;

/// Why one segment's cubic cannot be built. The loop over segments adds the segment
/// index ([`SphericalError`](crate::SphericalError)); the positions here are the
/// segment's own, 1 to 3, as in [(1)](crate::maths#eq-1).
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum SegmentError {
    /// A determinant of the [existence theorem](crate::maths#existence) vanishes relative
    /// to the product of its column norms: the cubic through the data is not unique or
    /// does not exist.
    #[error(
        "{determinant} = {value:.3e} vanishes ({relative:.2e} of the product of its column norms, threshold {threshold:.0e}); the positions are too close to each other or the motion is degenerate there",
        threshold = DETERMINANT_TOLERANCE
    )]
    VanishingDeterminant {
        /// Which of the four determinants.
        determinant: ExistenceDeterminant,
        /// Its value.
        value: f64,
        /// Its value divided by the product of its column norms (Hadamard: in [−1, 1]).
        relative: f64,
    },
    /// The parameter of the middle position, $t_2 = u/(1+u)$ with
    /// $u^3 = -\alpha_{0,3}\alpha_{1,4}/(\alpha_{0,4}\alpha_{1,1})$ ([(3)](crate::maths#eq-3)),
    /// is not in (0, 1).
    #[error(
        "the middle parameter t₂ = {t2} is outside (0, 1) (cube-root argument {cube_root_argument:.6e} ≤ 0): the given velocities admit no admissible cubic; drop the velocity data of this segment's positions (they are then chosen), or add positions between them"
    )]
    T2OutOfRange {
        /// $-\alpha_{0,3}\alpha_{1,4}/(\alpha_{0,4}\alpha_{1,1})$.
        cube_root_argument: f64,
        /// The resulting $t_2$ (may be infinite).
        t2: f64,
    },
    /// The scale $\lambda_2$ of the middle quaternion is not positive
    /// ([(4)](crate::maths#eq-4)): the cubic would reach the middle rotation through
    /// $-Q_2$, the long way round.
    #[error(
        "λ₂ = {lambda2:.6e} is not positive: the cubic would pass the middle rotation the long way round; drop the velocity data of this segment's positions (they are then chosen), or add positions between them"
    )]
    NonPositiveLambda2 {
        /// $\lambda_2$.
        lambda2: f64,
    },
    /// The cubic comes close to the origin of ℍ on its segment, so $r = |q|^2$ nearly
    /// vanishes and $c = w/r$ would blow up (`NORM_TOLERANCE`).
    #[error(
        "|q(t)|² falls to {relative:.2e} of its maximum at t = {t:.6} (threshold {threshold:.0e}), so the centre would blow up; drop the velocity data of this segment's positions, or add positions between them",
        threshold = NORM_TOLERANCE
    )]
    VanishingNorm {
        /// Where on the segment (local parameter).
        t: f64,
        /// $\min r / \max r$ on $\[0, 1\]$.
        relative: f64,
    },
    /// The triple layout needs $2N + 1$ positions: the last position has no segment.
    #[error(
        "{count} positions: the triple layout needs an odd number, at least 3 (2N + 1 for N segments); use the default layout and method (the key layout takes any count from 2), or drop or repeat a position"
    )]
    EvenCount {
        /// The number of positions.
        count: usize,
    },
    /// Strict mode: the data violate a condition of [(6)](crate::maths#eq-6).
    #[error(
        "inadmissible data, {condition} fails (value {value:.6e}): the rotation would reverse its turn there; drop or correct the velocity data of this segment, or use the lenient mode to build it anyway"
    )]
    Inadmissible {
        /// The first failing condition.
        condition: AdmissibilityCondition,
        /// Its margin (positive when it holds).
        value: f64,
    },
    /// A given velocity would make the body turn backwards through its position: it points
    /// against the turn the rotations make, or the segment's other data leave no cubic that
    /// moves forwards along it ([maths §4b](crate::maths#speed-floor)).
    #[error(
        "no cubic through the rotations moves forwards along the given velocity at the segment's {} position (it would need the speed factor φ = {phi:.3e}; a velocity pointing against the turn the rotations make does that); drop that velocity (it is then chosen) or check its sign and frame",
        node_name(*node)
    )]
    GivenVelocityBackwards {
        /// The segment's position, 0 to 2.
        node: usize,
        /// The speed factor it would need.
        phi: f64,
    },
    /// The given velocities and rests contradict each other: no cubic meets them all
    /// (for example a rest at the middle position of a segment that must turn).
    #[error(
        "the given velocities (or rests) of this segment contradict each other: no cubic meets them all (residual {residual:.2e}); drop the velocity of its middle position, or put a knot (an even-numbered position) where the body rests"
    )]
    Contradictory {
        /// The largest residual of the conditions.
        residual: f64,
    },
    /// The minimal-energy system could not be factorised (only under severe rounding,
    /// such as coordinates near the limits of f64).
    #[error("the minimal-energy system of this segment could not be solved")]
    Unsolvable,
}

/// The name of a segment's position 0, 1 or 2 in messages ("first", "middle", "last"): the
/// one table of these words, shared by the translational errors.
pub fn node_name(node: usize) -> &'static str {
    match node {
        0 => "first",
        1 => "middle",
        _ => "last",
    }
}

/// One solved segment: the unknowns of [(1)](crate::maths#eq-1) and the cubic $q$ on the
/// local parameter $t \in \[0, 1\]$.
///
/// Conditions (1), $i = 1, 2, 3$, $t_1 = 0$, $t_3 = 1$, $\lambda_1 = \lambda_3 = 1$:
/// $$ q(t_i) = \lambda_i Q_i, \qquad q'(t_i) = \mu_i Q_i + \lambda_i \varphi_i U_i, $$
/// with the velocity quaternions $U_i$ it uses ([`SphericalSegment::velocities`]): the
/// data's, or chosen by the minimal-energy construction.
///
/// Made by [`SphericalSegment::solve`] (the closed form) or by the spline's
/// minimal-energy construction; its parts are consistent with each other, so the fields
/// are private.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphericalSegment {
    t2: InteriorNode,
    lambda2: f64,
    phi: [f64; 3],
    mu: [f64; 3],
    q: QuatPoly<4>,
    velocities: [Quaternion<f64>; 3],
    /// The determinants and the verdict of (6), for the closed form.
    closed_form: Option<(Alphas, Admissibility)>,
}

/// The parameters of the middle node and the scales: what (3)–(5) give from the α's.
struct ClosedForm {
    t2: InteriorNode,
    lambda2: f64,
    phi: [f64; 3],
    mu: [f64; 3],
}

impl SphericalSegment {
    /// Solves one segment from its three rotations `q` (unit quaternions, sign aligned) and
    /// velocity quaternions `u`, by the closed form (3)–(5).
    ///
    /// # Errors
    /// [`SegmentError::VanishingDeterminant`] when an existence determinant is below
    /// `DETERMINANT_TOLERANCE` of its column norms, [`SegmentError::T2OutOfRange`],
    /// [`SegmentError::NonPositiveLambda2`], and [`SegmentError::VanishingNorm`] when
    /// $|q|^2$ nearly vanishes on the segment.
    pub fn solve(q: &[Quaternion<f64>; 3], u: &[Quaternion<f64>; 3]) -> Result<Self, SegmentError> {
        Self::solve_with(q, u, DETERMINANT_TOLERANCE)
    }

    /// [`SphericalSegment::solve`] with determinants counted as vanishing at or below
    /// `tolerance` of their column norms instead of `DETERMINANT_TOLERANCE` (the spline
    /// takes [`DENSE_DETERMINANT_TOLERANCE`](crate::DENSE_DETERMINANT_TOLERANCE) for segments
    /// whose velocities are all given).
    ///
    /// # Errors
    /// As [`SphericalSegment::solve`].
    pub fn solve_with(
        q: &[Quaternion<f64>; 3],
        u: &[Quaternion<f64>; 3],
        tolerance: f64,
    ) -> Result<Self, SegmentError> {
        let alphas = Alphas::new(q, u);
        for determinant in ExistenceDeterminant::ALL {
            let relative = alphas.existence_relative(determinant);
            if !(relative > tolerance) {
                return Err(SegmentError::VanishingDeterminant {
                    determinant,
                    value: alphas.existence(determinant),
                    relative,
                });
            }
        }
        let ClosedForm {
            t2,
            lambda2,
            phi,
            mu,
        } = closed_form(&alphas)?;
        let v1 = q[0] * mu[0] + u[0] * phi[0];
        let v3 = q[2] * mu[2] + u[2] * phi[2];
        let cubic = QuatPoly::cubic_hermite(q[0], v1, q[2], v3);
        check_norm(&cubic)?;
        Ok(Self {
            t2,
            lambda2,
            phi,
            mu,
            q: cubic,
            velocities: *u,
            closed_form: Some((alphas, Admissibility::evaluate(&alphas))),
        })
    }

    /// A segment of the minimal-energy construction: its parts satisfy (1) with the
    /// velocities given, and are admissible ($\lambda_2 > 0$, $\varphi_i > 0$, checked by
    /// the construction); the cubic's norm is checked here.
    pub(crate) fn chosen(
        t2: InteriorNode,
        solved: &crate::energy::Solved,
    ) -> Result<Self, SegmentError> {
        check_norm(&solved.q)?;
        Ok(Self {
            t2,
            lambda2: solved.lambda2,
            phi: solved.phi,
            mu: solved.mu,
            q: solved.q,
            velocities: solved.velocities,
            closed_form: None,
        })
    }

    /// The determinants of (3)–(5), for a segment of the closed form.
    pub fn alphas(&self) -> Option<&Alphas> {
        self.closed_form.as_ref().map(|(a, _)| a)
    }

    /// Whether the segment is the closed form's (otherwise the minimal-energy
    /// construction's, [maths §4b](crate::maths#spherical-energy)).
    pub fn is_closed_form(&self) -> bool {
        self.closed_form.is_some()
    }

    /// The velocity quaternions $U_1, U_2, U_3$ the segment's conditions (1) use: the
    /// data's, or chosen (zero at a rest).
    pub fn velocities(&self) -> [Quaternion<f64>; 3] {
        self.velocities
    }

    /// The parameter $t_2 \in (0, 1)$ of the middle position, [(3)](crate::maths#eq-3).
    pub fn t2(&self) -> f64 {
        self.t2.get()
    }

    /// $t_2$ as the middle node of the Hermite bases on $(0, t_2, 1)$.
    pub fn node(&self) -> InteriorNode {
        self.t2
    }

    /// The scale $\lambda_2 > 0$ of the middle quaternion, [(4)](crate::maths#eq-4).
    pub fn lambda2(&self) -> f64 {
        self.lambda2
    }

    /// $\lambda_1, \lambda_2, \lambda_3 = 1, \lambda_2, 1$.
    pub fn lambda(&self) -> [f64; 3] {
        [1.0, self.lambda2, 1.0]
    }

    /// $\varphi_1, \varphi_2, \varphi_3$, [(4)](crate::maths#eq-4): the speed factors of the
    /// velocity data.
    pub fn phi(&self) -> [f64; 3] {
        self.phi
    }

    /// $\mu_1, \mu_2, \mu_3$, [(5)](crate::maths#eq-5): the components of $q'$ along $Q_i$.
    pub fn mu(&self) -> [f64; 3] {
        self.mu
    }

    /// The cubic $q(t)$ in the monomial basis.
    pub fn q(&self) -> &QuatPoly<4> {
        &self.q
    }

    /// The verdict of [(6)](crate::maths#eq-6) for a segment of the closed form.
    pub fn admissibility(&self) -> Option<&Admissibility> {
        self.closed_form.as_ref().map(|(_, a)| a)
    }

    /// Whether the segment is admissible: (6) for the closed form; always for the
    /// minimal-energy construction, which only makes admissible segments.
    pub fn is_admissible(&self) -> bool {
        self.admissibility()
            .is_none_or(Admissibility::is_admissible)
    }

    /// The local parameters $(t_1, t_2, t_3) = (0, t_2, 1)$ of the three positions.
    pub fn nodes(&self) -> [f64; 3] {
        [0.0, self.t2.get(), 1.0]
    }

    /// $r(t) = |q(t)|^2$, the denominator of the motion on this segment (degree 6).
    pub fn r(&self) -> Poly<7> {
        self.q.norm_squared()
    }

    /// The Bézier control quaternions of the cubic (its Bernstein coefficients on [0, 1]).
    pub fn control_quaternions(&self) -> [Quaternion<f64>; 4] {
        to_bernstein(&self.q)
    }
}

/// The real cube root of a positive `a` ([maths §9](crate::maths#cube-root)): an estimate
/// from the exponent bits and three Halley steps $y \leftarrow y\,(y^3 + 2a)/(2y^3 + a)$
/// (cubic convergence: to the last bit). A third of the cost of libm's `cbrt` on this path.
fn cube_root(a: f64) -> f64 {
    if !(a.is_normal()) {
        return a.cbrt();
    }
    // fdlibm's cbrt seed: dividing the bit pattern by three divides the exponent by three;
    // B1 = 0x2a9f7893 (in the high word) re-biases it and centres the error of the
    // mantissa's linear approximation, leaving about 5 % for Halley to remove.
    let mut y = f64::from_bits(a.to_bits() / 3 + 0x2a9f_7893_0000_0000);
    for _ in 0..3 {
        let y3 = y * y * y;
        y *= (y3 + 2.0 * a) / (2.0 * y3 + a);
    }
    y
}

/// [(3)–(5)](crate::maths#eq-3). The four denominators are the existence determinants,
/// checked nonzero before: their reciprocals are formed once.
fn closed_form(a: &Alphas) -> Result<ClosedForm, SegmentError> {
    let [a00, a01, a02, a03, a04] = a.alpha0;
    let [a11, a12, a13, a14, _a15] = a.alpha1;
    let (i03, i11) = (1.0 / a03, 1.0 / a11);
    // (3)
    let arg = -(a03 * i11) * (a14 / a04);
    let cube = if arg > 0.0 {
        cube_root(arg)
    } else {
        arg.cbrt()
    };
    let t2 = cube / (1.0 + cube);
    let out_of_range = SegmentError::T2OutOfRange {
        cube_root_argument: arg,
        t2,
    };
    if !(arg > 0.0) {
        return Err(out_of_range);
    }
    let node = InteriorNode::new(t2).map_err(|_| out_of_range)?;
    let s = 1.0 - t2;
    let rho = t2 / s;
    let rho2 = rho * rho;
    let inv_rho2 = 1.0 / rho2;
    // (4)
    let lambda2 = -s * s * s * a12 * i11 - t2 * t2 * t2 * a02 * i03;
    if !(lambda2 > 0.0 && lambda2.is_finite()) {
        return Err(SegmentError::NonPositiveLambda2 { lambda2 });
    }
    let t2s = t2 * rho; // t₂²/(1 − t₂)
    let phi = [
        rho2 * a00 * i03,
        t2s * a04 * i03 / lambda2,
        a00 * i11 * inv_rho2,
    ];
    // (5)
    let mu = [
        -rho2 * a01 * i03 - (2.0 + t2) / t2,
        t2s * a02 * i03 + lambda2 * (2.0 - 3.0 * t2) / (t2 * s),
        a13 * i11 * inv_rho2 + (3.0 - t2) / s,
    ];
    Ok(ClosedForm {
        t2: node,
        lambda2,
        phi,
        mu,
    })
}

/// A lower bound on $\min r/\max r$ over $\[0, 1\]$ for $r = |q|^2$: the ratio of the
/// smallest to the largest Bernstein coefficient of $r$ (the curve of $r$ lies in their
/// convex hull). Near 1 for a cubic that keeps its length; small for one that swings
/// towards the origin of ℍ.
pub(crate) fn norm_ratio_bound(q: &QuatPoly<4>) -> f64 {
    let (min, max) = bernstein_range(&q.norm_squared());
    if max > 0.0 { min / max } else { 0.0 }
}

/// The smallest and the largest Bernstein coefficient of $r$ on $\[0, 1\]$ (the largest
/// at least 0): $r$ lies between them there (the convex hull property).
fn bernstein_range(r: &Poly<7>) -> (f64, f64) {
    let bern = to_bernstein(r);
    let max = bern.iter().fold(0.0f64, |m, b| m.max(*b));
    let min = bern.iter().fold(f64::INFINITY, |m, b| m.min(*b));
    (min, max)
}

/// Refuses cubics whose squared norm nearly vanishes on $\[0, 1\]$ (`NORM_TOLERANCE`;
/// the three tests of [maths §9](crate::maths#norm-check), cheapest first).
///
/// Public so that cubics from elsewhere (a motion file) are held to the same standard.
///
/// # Errors
/// [`SegmentError::VanishingNorm`].
pub fn check_norm(q: &QuatPoly<4>) -> Result<(), SegmentError> {
    // the Bézier control quaternions of the cubic
    let b = to_bernstein(q);
    let m = b[0] + b[1] + b[2] + b[3];
    let m2 = m.norm_squared();
    if m2 > 0.0 {
        let low = b.iter().fold(f64::INFINITY, |acc, x| acc.min(x.dot(&m)));
        let high = b.iter().fold(0.0f64, |acc, x| acc.max(x.norm_squared()));
        if low > 0.0 && low * low > NORM_TOLERANCE * high * m2 {
            return Ok(());
        }
    }
    let r: Poly<7> = q.norm_squared();
    let (min_bern, max) = bernstein_range(&r);
    if min_bern > NORM_TOLERANCE * max {
        return Ok(());
    }
    const SAMPLES: usize = 64;
    let mut best = (0.0, f64::INFINITY);
    let mut max_r = 0.0f64;
    for k in 0..=SAMPLES {
        let t = k as f64 / SAMPLES as f64;
        let v = r.eval(t);
        max_r = max_r.max(v);
        if v < best.1 {
            best = (t, v);
        }
    }
    // golden-section refinement in the neighbouring cells
    let h = 1.0 / SAMPLES as f64;
    let (mut lo, mut hi) = ((best.0 - h).max(0.0), (best.0 + h).min(1.0));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let x1 = hi - g * (hi - lo);
        let x2 = lo + g * (hi - lo);
        if r.eval(x1) < r.eval(x2) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    let t = 0.5 * (lo + hi);
    let v = r.eval(t).min(best.1);
    let relative = v / max_r;
    if relative > NORM_TOLERANCE {
        Ok(())
    } else {
        Err(SegmentError::VanishingNorm {
            t: if r.eval(t) <= best.1 { t } else { best.0 },
            relative,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::cube_root;

    #[test]
    fn cube_root_agrees_with_libm_to_the_last_bits() {
        let mut a = 1e-300;
        while a < 1e300 {
            for m in [1.0, 1.3, 2.7, 7.99] {
                let x = a * m;
                let (ours, libm) = (cube_root(x), x.cbrt());
                assert!(
                    ((ours - libm) / libm).abs() <= 2.0 * f64::EPSILON,
                    "{x:e}: {ours:e} vs {libm:e}"
                );
            }
            a *= 1e7;
        }
        assert_eq!(cube_root(8.0), 2.0);
        assert!((cube_root(27.0) - 3.0).abs() <= 3.0 * f64::EPSILON);
        assert_eq!(cube_root(0.0), 0.0);
    }
}

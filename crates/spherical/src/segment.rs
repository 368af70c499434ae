//! One segment of the spherical spline: the closed form (3)–(5) of SPEC §4.

use crate::{Admissibility, Alphas, DETERMINANT_TOLERANCE, ExistenceDeterminant, SphericalError};
use nalgebra::Quaternion;
use rational_motion_poly::{Poly, to_bernstein};
use rational_motion_quat::QuatPoly;

/// Below this value of $\min r/\max r$ on $\[0, 1\]$, $r = |q|^2$ counts as vanishing:
/// [`SphericalError::VanishingNorm`]. At $10^{-8}$ the cubic passes within $10^{-4}$ of
/// the origin of ℍ relative to its size, and $c = w/r$ would amplify rounding by $10^8$.
pub const NORM_TOLERANCE: f64 = 1e-8;

/// One solved segment: the unknowns of (1) and the cubic $q$ on the local parameter
/// $t \in \[0, 1\]$.
///
/// Conditions (1), $i = 1, 2, 3$, $t_1 = 0$, $t_3 = 1$, $\lambda_1 = \lambda_3 = 1$:
/// $$ q(t_i) = \lambda_i Q_i, \qquad q'(t_i) = \mu_i Q_i + \lambda_i \varphi_i U_i. $$
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphericalSegment {
    /// The determinants of (3)–(5).
    pub alphas: Alphas,
    /// The parameter $t_2 \in (0, 1)$ of the middle position, (3).
    pub t2: f64,
    /// The scale $\lambda_2 > 0$ of the middle quaternion, (4).
    pub lambda2: f64,
    /// $\varphi_1, \varphi_2, \varphi_3$, (4): the speed factors of the velocity data.
    pub phi: [f64; 3],
    /// $\mu_1, \mu_2, \mu_3$, (5): the components of $q'$ along $Q_i$.
    pub mu: [f64; 3],
    /// The cubic $q(t)$ in the monomial basis.
    pub q: QuatPoly<4>,
    /// The verdict of (6).
    pub admissibility: Admissibility,
}

/// The parameters of the middle node and the scales: what (3)–(5) give from the α's.
struct ClosedForm {
    t2: f64,
    lambda2: f64,
    phi: [f64; 3],
    mu: [f64; 3],
}

impl SphericalSegment {
    /// Solves one segment from its three rotations `q` (unit quaternions, sign aligned) and
    /// velocity quaternions `u`. `segment` is only used to name the segment in errors.
    ///
    /// # Errors
    /// [`SphericalError::VanishingDeterminant`] when an existence determinant is below
    /// [`DETERMINANT_TOLERANCE`] of its column norms, [`SphericalError::T2OutOfRange`],
    /// [`SphericalError::NonPositiveLambda2`], and [`SphericalError::VanishingNorm`] when
    /// $|q|^2$ nearly vanishes on the segment.
    pub fn solve(
        segment: usize,
        q: &[Quaternion<f64>; 3],
        u: &[Quaternion<f64>; 3],
    ) -> Result<Self, SphericalError> {
        let alphas = Alphas::new(q, u);
        for determinant in ExistenceDeterminant::ALL {
            let relative = alphas.existence_relative(determinant);
            if !(relative > DETERMINANT_TOLERANCE) {
                return Err(SphericalError::VanishingDeterminant {
                    segment,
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
        } = closed_form(segment, &alphas)?;
        let v1 = q[0] * mu[0] + u[0] * phi[0];
        let v3 = q[2] * mu[2] + u[2] * phi[2];
        let cubic = QuatPoly::cubic_hermite(&q[0], &v1, &q[2], &v3);
        check_norm(segment, &cubic)?;
        Ok(Self {
            alphas,
            t2,
            lambda2,
            phi,
            mu,
            q: cubic,
            admissibility: Admissibility::evaluate(&alphas),
        })
    }

    /// $\lambda_1, \lambda_2, \lambda_3 = 1, \lambda_2, 1$.
    pub fn lambda(&self) -> [f64; 3] {
        [1.0, self.lambda2, 1.0]
    }

    /// The local parameters $(t_1, t_2, t_3) = (0, t_2, 1)$ of the three positions.
    pub fn nodes(&self) -> [f64; 3] {
        [0.0, self.t2, 1.0]
    }

    /// $r(t) = |q(t)|^2$, the denominator of the motion on this segment (degree 6).
    pub fn r(&self) -> Poly<7> {
        Poly::new(self.q.norm_squared())
    }

    /// The Bézier control quaternions of the cubic (its Bernstein coefficients on [0, 1]).
    pub fn control_quaternions(&self) -> [Quaternion<f64>; 4] {
        to_bernstein(&Poly::new(self.q.coeffs))
    }
}

/// The real cube root of a positive `a`: an estimate from the exponent bits (within a few
/// per cent) and three Halley steps $y \leftarrow y\,(y^3 + 2a)/(2y^3 + a)$ (cubic
/// convergence: to the last bit). A third of the cost of libm's `cbrt` on this path.
fn cube_root(a: f64) -> f64 {
    if !(a.is_normal()) {
        return a.cbrt();
    }
    let mut y = f64::from_bits(a.to_bits() / 3 + 0x2a9f_7893_0000_0000);
    for _ in 0..3 {
        let y3 = y * y * y;
        y *= (y3 + 2.0 * a) / (2.0 * y3 + a);
    }
    y
}

/// SPEC (3)–(5). The four denominators are the existence determinants, checked nonzero
/// before: their reciprocals are formed once.
fn closed_form(segment: usize, a: &Alphas) -> Result<ClosedForm, SphericalError> {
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
    if !(arg > 0.0 && t2 > 0.0 && t2 < 1.0) {
        return Err(SphericalError::T2OutOfRange {
            segment,
            cube_root_argument: arg,
            t2,
        });
    }
    let s = 1.0 - t2;
    let rho = t2 / s;
    let rho2 = rho * rho;
    let inv_rho2 = 1.0 / rho2;
    // (4)
    let lambda2 = -s * s * s * a12 * i11 - t2 * t2 * t2 * a02 * i03;
    if !(lambda2 > 0.0 && lambda2.is_finite()) {
        return Err(SphericalError::NonPositiveLambda2 { segment, lambda2 });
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
        t2,
        lambda2,
        phi,
        mu,
    })
}

/// Refuses cubics whose squared norm nearly vanishes on $\[0, 1\]$ ([`NORM_TOLERANCE`]).
///
/// First a cheap sufficient test: $q(t)$ is a convex combination of its Bézier control
/// quaternions $b_j$, so with $\hat m$ their normalised sum,
/// $|q(t)| \ge q(t)\cdot\hat m \ge \min_j b_j\cdot\hat m$ and $|q(t)| \le \max_j |b_j|$;
/// if the ratio of the squares clears the tolerance, $r$ is fine. Next, positive Bernstein
/// coefficients of $r$ bound it from below by their minimum; failing both, $r$ is sampled
/// and the smallest sample refined by golden-section search.
///
/// Public so that cubics from elsewhere (a motion file) are held to the same standard.
///
/// # Errors
/// [`SphericalError::VanishingNorm`] naming `segment`.
pub fn check_norm(segment: usize, q: &QuatPoly<4>) -> Result<(), SphericalError> {
    let [a0, a1, a2, a3] = q.coeffs;
    let b = [
        a0,
        a0 + a1 / 3.0,
        a0 + a1 * (2.0 / 3.0) + a2 / 3.0,
        a0 + a1 + a2 + a3,
    ];
    let m = b[0] + b[1] + b[2] + b[3];
    let m2 = m.norm_squared();
    if m2 > 0.0 {
        let low = b.iter().fold(f64::INFINITY, |acc, x| acc.min(x.dot(&m)));
        let high = b.iter().fold(0.0f64, |acc, x| acc.max(x.norm_squared()));
        if low > 0.0 && low * low > NORM_TOLERANCE * high * m2 {
            return Ok(());
        }
    }
    let r = Poly::new(q.norm_squared::<7>());
    let bern = to_bernstein(&r);
    let max = bern.iter().fold(0.0f64, |m, b| m.max(*b));
    let min_bern = bern.iter().fold(f64::INFINITY, |m, b| m.min(*b));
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
        Err(SphericalError::VanishingNorm {
            segment,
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

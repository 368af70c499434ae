//! One segment of the spherical spline: the closed form (3)–(5) of SPEC §4.

use crate::{Admissibility, Alphas, DETERMINANT_TOLERANCE, ExistenceDeterminant, SphericalError};
use nalgebra::Quaternion;
use rational_motion_poly::{Poly, to_bernstein};
use rational_motion_quat::QuatPoly;

/// Below this value of $\min r/\max r$ on $[0, 1]$, $r = |q|^2$ counts as vanishing:
/// [`SphericalError::VanishingNorm`]. At $10^{-8}$ the cubic passes within $10^{-4}$ of
/// the origin of ℍ relative to its size, and $c = w/r$ would amplify rounding by $10^8$.
pub const NORM_TOLERANCE: f64 = 1e-8;

/// One solved segment: the unknowns of (1) and the cubic $q$ on the local parameter
/// $t \in [0, 1]$.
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

/// SPEC (3)–(5).
fn closed_form(segment: usize, a: &Alphas) -> Result<ClosedForm, SphericalError> {
    let [a00, a01, a02, a03, a04] = a.alpha0;
    let [a11, a12, a13, a14, _a15] = a.alpha1;
    // (3)
    let arg = -a03 * a14 / (a04 * a11);
    let cube = arg.cbrt();
    let t2 = cube / (1.0 + cube);
    if !(arg > 0.0 && t2 > 0.0 && t2 < 1.0) {
        return Err(SphericalError::T2OutOfRange {
            segment,
            cube_root_argument: arg,
            t2,
        });
    }
    let s = 1.0 - t2;
    let rho2 = (t2 / s) * (t2 / s);
    // (4)
    let lambda2 = -s * s * s * a12 / a11 - t2 * t2 * t2 * a02 / a03;
    if !(lambda2 > 0.0 && lambda2.is_finite()) {
        return Err(SphericalError::NonPositiveLambda2 { segment, lambda2 });
    }
    let phi = [
        rho2 * a00 / a03,
        t2 * t2 / s * a04 / a03 / lambda2,
        a00 / a11 / rho2,
    ];
    // (5)
    let mu = [
        -rho2 * a01 / a03 - (2.0 + t2) / t2,
        t2 * t2 / s * a02 / a03 + lambda2 * (2.0 - 3.0 * t2) / (t2 * s),
        a13 / a11 / rho2 + (3.0 - t2) / s,
    ];
    Ok(ClosedForm {
        t2,
        lambda2,
        phi,
        mu,
    })
}

/// Refuses cubics whose squared norm nearly vanishes on $[0, 1]$ ([`NORM_TOLERANCE`]).
///
/// Positive Bernstein coefficients of $r$ bound it from below by their minimum, which
/// settles the usual case at once; otherwise $r$ is sampled and the smallest sample
/// refined by golden-section search.
fn check_norm(segment: usize, q: &QuatPoly<4>) -> Result<(), SphericalError> {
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

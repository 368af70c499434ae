//! The source's worked example ([maths §10](crate::maths#example)): the rotation and
//! centre curves with their analytic derivatives, and the reference values of every method,
//! recomputed independently. A fit of the example's keys is checked against these numbers
//! by this project's tests and printed by `ratmotion demo`; use them to check your own
//! build, or another implementation, against the source.
//!
//! $q(s) = (s + \cos(\pi s/4),\ s^3,\ s + \sin(\pi s/4),\ \sqrt{s^2+1})$, $\tilde q = q/|q|$,
//! $\tilde c(s) = 3(\log(s+1)\sin(\pi s/3),\ \log(s+1)\cos(\pi s/3),\ \sqrt{s^2+1})$.
//! Data: $Q_\ell = \tilde q(s_\ell)$, $U_\ell = \tilde q'(s_\ell)$, $C_\ell = \tilde c(s_\ell)$,
//! $d_\ell = \tilde c'(s_\ell)/|\tilde c'(s_\ell)|$, at $s = 0, 1, 2$ for one segment.
//!
//! ```
//! use rational_motion_example::{T2, center, rotation};
//! let (q, u) = rotation(1.0);
//! assert!((q.norm() - 1.0).abs() < 1e-15);
//! assert!(q.dot(&u).abs() < 1e-15); // the velocity of a unit curve is orthogonal to it
//! let (c, _) = center(0.0);
//! assert_eq!(c.z, 3.0);
//! assert!((T2 - 0.660460240777).abs() < 1e-12);
//! ```

#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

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

/// $\tilde c''(s)$: the centre's second derivative (for the energy of the original curve).
pub fn center_second(s: f64) -> Vector3<f64> {
    let b = PI * s / 3.0;
    let w = PI / 3.0;
    let l = (s + 1.0).ln();
    let (l1, l2) = (1.0 / (s + 1.0), -1.0 / ((s + 1.0) * (s + 1.0)));
    let root = (s * s + 1.0).sqrt();
    Vector3::new(
        l2 * b.sin() + 2.0 * l1 * w * b.cos() - l * w * w * b.sin(),
        l2 * b.cos() - 2.0 * l1 * w * b.sin() - l * w * w * b.cos(),
        1.0 / (root * root * root),
    ) * 3.0
}

/// $\alpha_{0,0}, \dots, \alpha_{0,4}$ (the worked example's table).
pub const ALPHA0: [f64; 5] = [
    -0.0262134056514,
    0.0796303697097,
    0.0156999286889,
    -0.0865702658617,
    -0.112464475759,
];
/// $\alpha_{1,1}, \dots, \alpha_{1,5}$ (the worked example's table).
pub const ALPHA1: [f64; 5] = [
    -0.00168648226156,
    0.0309313285511,
    0.0319489184477,
    0.0161248809188,
    -0.0262134056514,
];
/// $t_2$.
pub const T2: f64 = 0.660460240777;
/// $\lambda_2$.
pub const LAMBDA2: f64 = 0.770188832083;
/// $\varphi_1, \varphi_2, \varphi_3$.
pub const PHI: [f64; 3] = [1.145689100195, 2.166966091935, 4.107991972417];
/// $\mu_1, \mu_2, \mu_3$.
pub const MU: [f64; 3] = [-0.547848224674, -0.169039602158, 1.883502683807];

/// β forced by the degree-4 method, (9).
pub const BETA_DEG4: [f64; 3] = [-4.504771789669, 3.457231343480, 1.703226937938];
/// β of the degree-5 energy minimiser, (10), at δ = ½.
pub const BETA_DEG5: [f64; 3] = [3.11175983, 3.89644761, 2.94703960];
/// β of the degree-6 energy minimiser, (11), at δ = ½.
pub const BETA_DEG6: [f64; 3] = [2.94481549, 3.92900531, 3.16021343];
/// e = w''(t₂) of the degree-6 minimiser at δ = ½.
pub const E_DEG6: [f64; 3] = [7.20320580, -12.13073284, 22.42011905];

/// Energy E at δ = ½ of method (a), β = (1, 1, 1).
pub const ENERGY_FIXED: f64 = 2200.2041840901;
/// Energy at δ = ½ of method (b).
pub const ENERGY_DEG4: f64 = 916.3220006053;
/// Energy at δ = ½ of method (c).
pub const ENERGY_DEG5: f64 = 443.8328508475;
/// Energy at δ = ½ of method (d) (the source prints 433.09; see maths.md, "the source's
/// degree-6 energy").
pub const ENERGY_DEG6: f64 = 422.8687842542;
/// The source's degree-6 energy, which is not reproduced.
pub const SOURCE_ENERGY_DEG6: f64 = 433.09;

/// The body point of the kink check.
pub const KINK_POINT: [f64; 3] = [1.0, 0.5, -0.7];
/// The kink at the junction (degrees) of the trajectory of [`KINK_POINT`], five-position
/// example, local degree 5, δ = ½ (the source's value: 2.62°).
pub const FIVE_LOCAL_DEG5_KINK_DEGREES: f64 = 2.620396911766;

/// Reference values recomputed independently of this project's code, by
/// `tests/reference/translation.py` (numpy for the spherical part and the Hermite bases
/// via confluent Vandermonde systems, mpmath quadrature at 30 digits, numpy solves).
/// They agree with every value the source prints.
pub mod independent {
    /// (c) at δ = ½, three positions: β.
    pub const BETA_DEG5: [f64; 3] = [3.111759834349488, 3.8964476052937402, 2.947039603549577];
    /// (d) at δ = ½, three positions: β and e.
    pub const BETA_DEG6: [f64; 3] = [2.94481549121219, 3.9290053093418145, 3.1602134287062174];
    /// (d) at δ = ½, three positions: e = w''(t₂).
    pub const E_DEG6: [f64; 3] = [7.203205802376816, -12.130732841842207, 22.420119054718942];
    /// (b): β from (9).
    pub const BETA_DEG4: [f64; 3] = [-4.504771789668684, 3.4572313434800104, 1.703226937937671];
    /// Energies at δ = ½ of (a), (b), (c), (d).
    pub const ENERGIES: [f64; 4] = [
        2200.204184090041,
        916.3220006052355,
        443.8328508475165,
        422.868784254201,
    ];

    /// Five positions, δ = ½: total energy, local degree 5.
    pub const FIVE_LOCAL_DEG5: f64 = 49.069751863671286;
    /// Five positions, δ = ½: total energy, coupled degree 5.
    pub const FIVE_COUPLED_DEG5: f64 = 49.83309020166024;
    /// Five positions, δ = ½: total energy, local degree 6.
    pub const FIVE_LOCAL_DEG6: f64 = 48.83750669358952;
    /// Five positions, δ = ½: total energy, coupled degree 6.
    pub const FIVE_COUPLED_DEG6: f64 = 49.648994086638055;
    /// Five positions, local degree 5: β₃ of segment 0 and β₁ of segment 1.
    pub const FIVE_LOCAL_DEG5_JUNCTION: [f64; 2] = [2.9403469171187138, 3.7358240049250333];
    /// Five positions, coupled degree 5: β per position.
    pub const FIVE_COUPLED_DEG5_BETA: [f64; 5] = [
        2.7382457272708534,
        2.81756949445562,
        3.064393312127193,
        4.2757334388964745,
        3.8478077043181136,
    ];
    /// Five positions, coupled degree 6: β per position.
    pub const FIVE_COUPLED_DEG6_BETA: [f64; 5] = [
        2.7121591610047764,
        2.843703700367763,
        3.0628593016292043,
        4.282882748449056,
        3.8401676206167785,
    ];
}

/// Five-position example, δ = ½, as printed in the source: local degree 5 junction β
/// (β₃ of segment 0, β₁ of segment 1).
pub const FIVE_LOCAL_DEG5_JUNCTION_BETA: [f64; 2] = [2.9403, 3.7358];
/// Five-position example: total energies as printed in the source (local deg 5, coupled
/// deg 5, local deg 6, coupled deg 6).
pub const FIVE_TOTAL_ENERGY: [f64; 4] = [49.0698, 49.8331, 48.8375, 49.6490];
/// Five-position example, coupled degree 5: the shared junction β as printed.
pub const FIVE_COUPLED_DEG5_JUNCTION_BETA: f64 = 3.0644;

/// The source's "original curve" energies (8) for δ = 1/3, 1/2, 2/3, as printed.
pub const ORIGINAL_CURVE_ENERGY: [f64; 3] = [595.57, 462.34, 329.10];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_second_derivative_is_the_derivative_of_the_first() {
        for s in [0.0, 0.3, 1.0, 1.7, 2.0] {
            let h = 1e-5;
            let fd = (center(s + h).1 - center(s - h).1) / (2.0 * h);
            assert!((fd - center_second(s)).norm() < 1e-8, "s = {s}");
        }
    }
}

#[doc = include_str!("../maths.md")]
pub mod maths {}

/// The crate README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;

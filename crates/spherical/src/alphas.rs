//! The determinants $\alpha_{i,j}$ of SPEC §4.

use nalgebra::Quaternion;
use rational_motion_quat::{Accurate, ColumnMinors, Fast};

/// Below this scale-free size (|α| over the product of its column norms) one of the four
/// existence determinants is taken as zero: [`SphericalError::VanishingDeterminant`].
///
/// The α's are computed to a few ulps (in double-double when needed, see
/// [`ACCURATE_BELOW`]), so this threshold is about the *data*: rounding the inputs to f64
/// moves a determinant by up to about $4\varepsilon \approx 10^{-15}$ of the product of
/// its column norms. At $10^{-13}$ that is a 1 % change, so $t_2$, $\varphi$ and $\mu$
/// would be set by the rounding of the inputs rather than by the motion. On smooth data
/// the smallest ratio falls like $h^5$–$h^6$ with the angular spacing $h$ of the
/// positions (radians), so positions closer than a few milliradians trip it.
///
/// [`SphericalError::VanishingDeterminant`]: crate::SphericalError::VanishingDeterminant
pub const DETERMINANT_TOLERANCE: f64 = 1e-13;

/// When the smallest scale-free existence determinant is below this value, all α's of the
/// segment are recomputed in double-double arithmetic. Above it, plain f64 keeps the
/// closed form's residuals at the rounding level (about $10^{-15}$); below, f64 loses
/// about $\log_{10}(10^{-3}/\text{ratio})$ further digits.
pub const ACCURATE_BELOW: f64 = 1e-3;

/// One of the four determinants of the existence theorem (SPEC §4). Each is one of the
/// α's, and each is a denominator of (3)–(5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ExistenceDeterminant {
    /// $\det(Q_1,Q_2,Q_3,U_1) = -\alpha_{0,4}$.
    Q1Q2Q3U1,
    /// $\det(Q_1,Q_2,Q_3,U_3) = \alpha_{1,4}$.
    Q1Q2Q3U3,
    /// $\det(Q_1,Q_2,U_1,U_2) = \alpha_{0,3}$.
    Q1Q2U1U2,
    /// $\det(Q_2,Q_3,U_2,U_3) = \alpha_{1,1}$.
    Q2Q3U2U3,
}

impl ExistenceDeterminant {
    /// All four, in the order of the SPEC.
    pub const ALL: [ExistenceDeterminant; 4] = [
        ExistenceDeterminant::Q1Q2Q3U1,
        ExistenceDeterminant::Q1Q2Q3U3,
        ExistenceDeterminant::Q1Q2U1U2,
        ExistenceDeterminant::Q2Q3U2U3,
    ];

    /// $(i, j)$ of the α it equals (up to sign).
    pub fn alpha_index(self) -> (usize, usize) {
        match self {
            ExistenceDeterminant::Q1Q2Q3U1 => (0, 4),
            ExistenceDeterminant::Q1Q2Q3U3 => (1, 4),
            ExistenceDeterminant::Q1Q2U1U2 => (0, 3),
            ExistenceDeterminant::Q2Q3U2U3 => (1, 1),
        }
    }
}

impl std::fmt::Display for ExistenceDeterminant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ExistenceDeterminant::Q1Q2Q3U1 => "det(Q₁, Q₂, Q₃, U₁)",
            ExistenceDeterminant::Q1Q2Q3U3 => "det(Q₁, Q₂, Q₃, U₃)",
            ExistenceDeterminant::Q1Q2U1U2 => "det(Q₁, Q₂, U₁, U₂)",
            ExistenceDeterminant::Q2Q3U2U3 => "det(Q₂, Q₃, U₂, U₃)",
        })
    }
}

/// The determinants $\alpha_{i,j} = \det A^{[6-5i,\,j+1]}$ of one segment (SPEC §4), with
/// $A = (U_1, Q_1, Q_2, Q_3, U_2, U_3) \in \mathbb R^{4\times6}$ and $A^{[a,b]}$ the matrix
/// without columns $a$ and $b$ (1-based): $\alpha_{0,j}$ drops $U_3$ and column $j+1$
/// ($j = 0..4$), $\alpha_{1,j}$ drops $U_1$ and column $j+1$ ($j = 1..5$).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Alphas {
    /// $\alpha_{0,0}, \dots, \alpha_{0,4}$.
    pub alpha0: [f64; 5],
    /// $\alpha_{1,1}, \dots, \alpha_{1,5}$.
    pub alpha1: [f64; 5],
    /// Each α divided by the product of its column norms (same layout: `[α₀ⱼ..., α₁ⱼ...]`).
    pub relative: [f64; 10],
    /// Whether double-double arithmetic was used ([`ACCURATE_BELOW`]).
    pub accurate: bool,
}

/// The 0-based columns of $A$ kept by $\alpha_{i,j}$.
fn kept_columns(i: usize, j: usize) -> [usize; 4] {
    let drop = if i == 0 { [j, 5] } else { [0, j] };
    let mut out = [0; 4];
    let mut n = 0;
    for c in 0..6 {
        if c != drop[0] && c != drop[1] {
            out[n] = c;
            n += 1;
        }
    }
    out
}

/// The largest power of two not above `x` (for exact rescaling), 1 for zero.
fn power_of_two_scale(x: f64) -> f64 {
    if x > 0.0 && x.is_finite() {
        2f64.powi(x.log2().floor() as i32)
    } else {
        1.0
    }
}

impl Alphas {
    /// The α's of the segment with rotations `q` and velocity quaternions `u`.
    ///
    /// Each column is first scaled by a power of two (exact) so that its largest component
    /// lies in [1, 2); the determinants are formed from the $2\times2$ minors in f64 and,
    /// when the smallest existence determinant is below [`ACCURATE_BELOW`] of its column
    /// norms, again in double-double; the scales are then multiplied back in.
    pub fn new(q: &[Quaternion<f64>; 3], u: &[Quaternion<f64>; 3]) -> Self {
        let raw = [u[0], q[0], q[1], q[2], u[1], u[2]];
        let mut scale = [1.0; 6];
        let mut cols = raw;
        let mut norms = [0.0; 6];
        for c in 0..6 {
            let m = raw[c].coords.amax();
            scale[c] = power_of_two_scale(m);
            cols[c] = raw[c] / scale[c];
            norms[c] = cols[c].norm();
        }
        let fast = ColumnMinors::<6, Fast>::new(&cols);
        let mut values = [0.0; 10];
        let mut relative = [0.0; 10];
        let index = |i: usize, j: usize| if i == 0 { j } else { 4 + j };
        let fill =
            |det: &dyn Fn([usize; 4]) -> f64, values: &mut [f64; 10], relative: &mut [f64; 10]| {
                for i in 0..2 {
                    for j in i..i + 5 {
                        let k = kept_columns(i, j);
                        let d = det(k);
                        let norm: f64 = k.iter().map(|c| norms[*c]).product();
                        let s: f64 = k.iter().map(|c| scale[*c]).product();
                        values[index(i, j)] = d * s;
                        relative[index(i, j)] = if norm > 0.0 { d / norm } else { 0.0 };
                    }
                }
            };
        fill(&|k| fast.det(k), &mut values, &mut relative);
        let smallest = ExistenceDeterminant::ALL
            .iter()
            .map(|e| {
                let (i, j) = e.alpha_index();
                relative[index(i, j)].abs()
            })
            .fold(f64::INFINITY, f64::min);
        let accurate = smallest < ACCURATE_BELOW;
        if accurate {
            let acc = ColumnMinors::<6, Accurate>::new(&cols);
            fill(&|k| acc.det(k), &mut values, &mut relative);
        }
        let mut alpha0 = [0.0; 5];
        let mut alpha1 = [0.0; 5];
        alpha0.copy_from_slice(&values[..5]);
        alpha1.copy_from_slice(&values[5..]);
        Self {
            alpha0,
            alpha1,
            relative,
            accurate,
        }
    }

    /// $\alpha_{i,j}$ for $i = 0$, $j \in 0..=4$ or $i = 1$, $j \in 1..=5$; `None` otherwise.
    pub fn get(&self, i: usize, j: usize) -> Option<f64> {
        match (i, j) {
            (0, 0..=4) => Some(self.alpha0[j]),
            (1, 1..=5) => Some(self.alpha1[j - 1]),
            _ => None,
        }
    }

    /// The value of one existence determinant (with its sign as a determinant, not as α).
    pub fn existence(&self, which: ExistenceDeterminant) -> f64 {
        match which {
            ExistenceDeterminant::Q1Q2Q3U1 => -self.alpha0[4],
            ExistenceDeterminant::Q1Q2Q3U3 => self.alpha1[3],
            ExistenceDeterminant::Q1Q2U1U2 => self.alpha0[3],
            ExistenceDeterminant::Q2Q3U2U3 => self.alpha1[0],
        }
    }

    /// The scale-free size of one existence determinant: |det| over the product of its
    /// column norms, in [0, 1] by Hadamard's inequality.
    pub fn existence_relative(&self, which: ExistenceDeterminant) -> f64 {
        let (i, j) = which.alpha_index();
        let k = if i == 0 { j } else { 4 + j };
        self.relative[k].abs()
    }
}

//! The determinants $\alpha_{i,j}$ of [maths §4](crate::maths#alphas).

use nalgebra::Quaternion;
use rational_motion_quat::{Accurate, ColumnMinors, Fast, MinorArithmetic};

/// Below this scale-free size (|α| over the product of its column norms) one of the four
/// existence determinants is taken as zero: [`SegmentError::VanishingDeterminant`].
///
/// The α's are computed to a few ulps (in double-double when needed, see
/// `ACCURATE_BELOW`), so this threshold is about the *data*: rounding the inputs to f64
/// moves a determinant by up to about $4\varepsilon \approx 10^{-15}$ of the product of
/// its column norms. At $10^{-13}$ that is a 1 % change, so $t_2$, $\varphi$ and $\mu$
/// would be set by the rounding of the inputs rather than by the motion. On smooth data
/// the smallest ratio falls like $h^5$–$h^6$ with the angular spacing $h$ of the
/// positions (radians), so positions closer than a few milliradians trip it.
///
/// [`SegmentError::VanishingDeterminant`]: crate::SegmentError::VanishingDeterminant
pub(crate) const DETERMINANT_TOLERANCE: f64 = 1e-13;

/// Where every velocity of a segment is given, its determinants may fall to this fraction of
/// their column norms before the closed form gives way ([maths §9](crate::maths#determinants)):
/// exact data of a smooth motion sampled densely have determinants below
/// `DETERMINANT_TOLERANCE` from about 1 200 keys on (they shrink like the spacing's sixth
/// power), and the closed form in double-double still meets every condition and is exact to
/// the data's rounding there (measured: 1.2e-14 rad and 1.1e-14 in the centre at 1 217 keys of
/// a tumbling body). Where it is not usable (t₂ outside (0, 1), λ₂ ≤ 0: the data's rounding
/// decided), the segment is chosen as before.
pub const DENSE_DETERMINANT_TOLERANCE: f64 = 1e-18;

/// When the smallest scale-free existence determinant is below this value, all α's of the
/// segment are recomputed in double-double arithmetic. Above it, plain f64 keeps the
/// closed form's residuals at the rounding level (about $10^{-15}$); below, f64 loses
/// about $\log_{10}(10^{-3}/\text{ratio})$ further digits.
pub(crate) const ACCURATE_BELOW: f64 = 1e-3;

/// One of the four determinants of the [existence theorem](crate::maths#existence). Each
/// is one of the α's, and each is a denominator of [(3)–(5)](crate::maths#eq-3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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
    /// All four, in the order of the theorem.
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

/// The determinants $\alpha_{i,j} = \det A^{\[6-5i,\,j+1\]}$ of one segment
/// ([maths §4](crate::maths#alphas)), with
/// $A = (U_1, Q_1, Q_2, Q_3, U_2, U_3) \in \mathbb R^{4\times6}$ and $A^{\[a,b\]}$ the matrix
/// without columns $a$ and $b$ (1-based): $\alpha_{0,j}$ drops $U_3$ and column $j+1$
/// ($j = 0..4$), $\alpha_{1,j}$ drops $U_1$ and column $j+1$ ($j = 1..5$).
///
/// Read them with [`Alphas::get`]: the storage is offset ($\alpha_{1,1}$ is the first of
/// the second row), so the fields are private.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Alphas {
    /// $\alpha_{0,0}, \dots, \alpha_{0,4}$.
    pub(crate) alpha0: [f64; 5],
    /// $\alpha_{1,1}, \dots, \alpha_{1,5}$.
    pub(crate) alpha1: [f64; 5],
    /// The four existence determinants divided by the products of their column norms, in
    /// the order of [`ExistenceDeterminant::ALL`] (Hadamard: in [−1, 1]).
    pub(crate) relative: [f64; 4],
    /// Whether double-double arithmetic was used (`ACCURATE_BELOW`).
    pub(crate) accurate: bool,
}

/// The 0-based columns of $A$ kept by $\alpha_{i,j}$ (the definition; [`KEPT`] tabulates
/// it, and a test checks the table).
#[cfg(test)]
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

/// The largest power of two not above `x` (for exact rescaling), read off the exponent
/// bits; 1 for zero, subnormal or non-finite `x`.
fn power_of_two_scale(x: f64) -> f64 {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    let bits = x.to_bits() & EXPONENT;
    if x > 0.0 && bits != 0 && bits != EXPONENT {
        f64::from_bits(bits)
    } else {
        1.0
    }
}

/// The 0-based columns of $A$ kept by α₀₀ … α₀₄, α₁₁ … α₁₅ (see [`kept_columns`]).
const KEPT: [[usize; 4]; 10] = [
    [1, 2, 3, 4],
    [0, 2, 3, 4],
    [0, 1, 3, 4],
    [0, 1, 2, 4],
    [0, 1, 2, 3],
    [2, 3, 4, 5],
    [1, 3, 4, 5],
    [1, 2, 4, 5],
    [1, 2, 3, 5],
    [1, 2, 3, 4],
];

/// The smallest absolute value of the scale-free existence determinants.
fn smallest(relative: &[f64; 4]) -> f64 {
    relative.iter().fold(f64::INFINITY, |m, r| m.min(r.abs()))
}

/// Where the four existence determinants are in the α list: α₀₄, α₁₄, α₀₃, α₁₁.
const EXISTENCE: [usize; 4] = [4, 8, 3, 5];

/// The ten α's (α₀ⱼ then α₁ⱼ) from the minors of the scaled columns, with the scales
/// multiplied back in, and the scale-free sizes of the four existence determinants.
#[inline(always)]
fn determinants<A: MinorArithmetic>(
    minors: &ColumnMinors<6, A>,
    norms: &[f64; 6],
    scale: &[f64; 6],
) -> ([f64; 10], [f64; 4]) {
    // plain loops: `array::from_fn`/`map` were not inlined here and cost a third
    let mut scaled = [0.0; 10];
    let mut values = [0.0; 10];
    for n in 0..10 {
        let k = KEPT[n];
        scaled[n] = minors.det(k);
        values[n] = scaled[n] * (scale[k[0]] * scale[k[1]] * scale[k[2]] * scale[k[3]]);
    }
    let mut relative = [0.0; 4];
    for (r, n) in relative.iter_mut().zip(EXISTENCE) {
        let k = KEPT[n];
        let norm = norms[k[0]] * norms[k[1]] * norms[k[2]] * norms[k[3]];
        *r = if norm > 0.0 { scaled[n] / norm } else { 0.0 };
    }
    (values, relative)
}

impl Alphas {
    /// The α's of the segment with rotations `q` and velocity quaternions `u`.
    ///
    /// The determinants are formed from the $2\times2$ minors in f64. When the smallest
    /// existence determinant is below `ACCURATE_BELOW` of its column norms, or a column
    /// is extremely large or small, each column is scaled by a power of two (exactly) so
    /// that its largest component lies in [1, 2), the minors are formed again (in
    /// double-double if the determinant is still small), and the scales multiplied back in.
    pub fn new(q: &[Quaternion<f64>; 3], u: &[Quaternion<f64>; 3]) -> Self {
        let raw = [u[0], q[0], q[1], q[2], u[1], u[2]];
        // Fast path on the columns as given, when their sizes are far from overflow and
        // underflow (the products of four columns' components stay normal).
        let mut amax = [0.0f64; 6];
        let mut norms = [0.0f64; 6];
        for c in 0..6 {
            for x in raw[c].coords.iter() {
                amax[c] = amax[c].max(x.abs());
            }
            norms[c] = raw[c].norm();
        }
        let moderate = amax.iter().all(|m| *m > 1e-60 && *m < 1e60);
        if moderate && let Some(alphas) = Self::in_f64(&raw, &norms, &[1.0; 6]) {
            return alphas;
        }
        // Exact power-of-two scaling, then f64 (extreme sizes) or double-double minors.
        let mut scale = [1.0; 6];
        let mut cols = raw;
        for c in 0..6 {
            scale[c] = power_of_two_scale(amax[c]);
            cols[c] = raw[c] * (1.0 / scale[c]); // exact: a power of two
            norms[c] = cols[c].norm();
        }
        if !moderate {
            // extreme sizes: the f64 determinants of the scaled columns may still do
            if let Some(alphas) = Self::in_f64(&cols, &norms, &scale) {
                return alphas;
            }
        }
        let (values, relative) =
            determinants(&ColumnMinors::<6, Accurate>::new(&cols), &norms, &scale);
        Self::from_values(values, relative, true)
    }

    /// The α's in f64 arithmetic, or `None` when an existence determinant is below
    /// `ACCURATE_BELOW` of its column norms and double-double is needed.
    #[inline(always)]
    fn in_f64(cols: &[Quaternion<f64>; 6], norms: &[f64; 6], scale: &[f64; 6]) -> Option<Self> {
        let (values, relative) = determinants(&ColumnMinors::<6, Fast>::new(cols), norms, scale);
        (smallest(&relative) >= ACCURATE_BELOW).then(|| Self::from_values(values, relative, false))
    }

    fn from_values(values: [f64; 10], relative: [f64; 4], accurate: bool) -> Self {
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
        // the variants are declared in the order of `ExistenceDeterminant::ALL`
        self.relative[which as usize].abs()
    }

    /// The smallest scale-free existence determinant ([`Alphas::existence_relative`]).
    pub fn smallest_relative(&self) -> f64 {
        smallest(&self.relative)
    }

    /// Whether the α's were computed in double-double arithmetic (`ACCURATE_BELOW`).
    pub fn accurate(&self) -> bool {
        self.accurate
    }
}

#[cfg(test)]
mod tests {
    use super::{EXISTENCE, ExistenceDeterminant, KEPT, kept_columns, power_of_two_scale};

    #[test]
    fn the_column_tables_follow_the_definition() {
        for i in 0..2 {
            for j in i..i + 5 {
                assert_eq!(KEPT[if i == 0 { j } else { 4 + j }], kept_columns(i, j));
            }
        }
        for (k, (e, n)) in ExistenceDeterminant::ALL.iter().zip(EXISTENCE).enumerate() {
            assert_eq!(*e as usize, k);
            let (i, j) = e.alpha_index();
            assert_eq!(n, if i == 0 { j } else { 4 + j });
        }
    }

    #[test]
    fn scales_are_exact_powers_of_two() {
        assert_eq!(power_of_two_scale(1.0), 1.0);
        assert_eq!(power_of_two_scale(1.999), 1.0);
        assert_eq!(power_of_two_scale(2.0), 2.0);
        assert_eq!(power_of_two_scale(0.3), 0.25);
        assert_eq!(power_of_two_scale(1e-300), 2f64.powi(-997));
        assert_eq!(power_of_two_scale(0.0), 1.0);
        assert_eq!(power_of_two_scale(f64::INFINITY), 1.0);
        assert_eq!(power_of_two_scale(f64::MIN_POSITIVE / 4.0), 1.0);
    }
}

//! The local linear systems: [(9)](crate::maths#eq-9), [(10)](crate::maths#eq-10) and
//! [(11)](crate::maths#eq-11).

use crate::SegmentInput;
use crate::dense::{Singular, Solution, solve_general};
use crate::gram::Gram;

/// The system whose solution minimises a segment's energy: (10), $D\beta = g$, or (11),
/// the bordered system in $(\beta, e)$. Symmetric; `matrix` holds the columns.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LocalSystem<const S: usize> {
    pub(crate) matrix: [[f64; S]; S],
    pub(crate) rhs: [f64; S],
}

/// $D_{ij} = d_i^\top d_j \int F_{i+3,j+3}$, $g_k = -d_k^\top \sum_i (\int F_{i,k+3}) C_i$.
///
/// Where the centre rests ($d_i = 0$) β_i does not enter $w$: its row and column of $D$
/// vanish, and the row becomes $(\int F_{i+3,i+3})\,\beta_i = 0$, which pins β_i to 0
/// without changing the scale of the matrix ([maths §5](crate::maths#translational-part)).
fn d_and_g<const K: usize>(input: &SegmentInput, g: &Gram<K>) -> ([[f64; 3]; 3], [f64; 3]) {
    let (d, c) = (input.tangents(), input.centers());
    let mut dm = [[0.0; 3]; 3];
    let mut rhs = [0.0; 3];
    for i in 0..3 {
        for j in 0..3 {
            dm[j][i] = d[i].dot(&d[j]) * g.f[i + 3][j + 3];
        }
        rhs[i] = -(0..3).map(|k| d[i].dot(&c[k]) * g.f[k][i + 3]).sum::<f64>();
        if input.rests(i) {
            dm[i][i] = g.f[i + 3][i + 3];
        }
    }
    (dm, rhs)
}

/// [(10)](crate::maths#eq-10).
pub(crate) fn degree5(input: &SegmentInput, g: &Gram<6>) -> LocalSystem<3> {
    let (matrix, rhs) = d_and_g(input, g);
    LocalSystem { matrix, rhs }
}

/// [(11)](crate::maths#eq-11): $\begin{pmatrix} D & H^\top \cr H & (\int F_{77}) I_3 \end{pmatrix}
/// \binom{\beta}{e} = \binom{g}{-\sum_i (\int F_{i,7}) C_i}$ with
/// $H = (d_1 \int F_{47}, d_2 \int F_{57}, d_3 \int F_{67})$.
pub(crate) fn degree6(input: &SegmentInput, g: &Gram<7>) -> LocalSystem<6> {
    let (dm, g5) = d_and_g(input, g);
    let (tangents, centres) = (input.tangents(), input.centers());
    let mut matrix = [[0.0; 6]; 6];
    let mut rhs = [0.0; 6];
    for i in 0..3 {
        for j in 0..3 {
            matrix[j][i] = dm[j][i];
        }
        rhs[i] = g5[i];
        // H column i = d_i ∫F_{i+3,7}: rows 3..6 of column i, and its transpose
        for m in 0..3 {
            let h = tangents[i][m] * g.f[i + 3][6];
            matrix[i][3 + m] = h;
            matrix[3 + m][i] = h;
        }
    }
    for m in 0..3 {
        matrix[3 + m][3 + m] = g.f[6][6];
        rhs[3 + m] = -(0..3).map(|i| g.f[i][6] * centres[i][m]).sum::<f64>();
    }
    LocalSystem { matrix, rhs }
}

/// [(9)](crate::maths#eq-9): the β that make $w$ quartic, with the reciprocal condition
/// estimate of the system.
pub(crate) fn degree4_beta(input: &SegmentInput) -> Result<Solution<3>, Singular> {
    let t = input.t2();
    let s = 1.0 - t;
    let phi = input.phi();
    let (r0, r1) = (|i| input.r0(i), |i| input.r1(i));
    let [d1, d2, d3] = *input.tangents();
    let [c1, c2, c3] = *input.centers();
    let cols = [
        d1 * (phi[0] * r0(0) * t * s * s * s),
        d2 * (phi[1] * r0(1) * t * s),
        d3 * (phi[2] * r0(2) * t * t * t * s),
    ];
    let rhs = -(c1 * (2.0 * r0(0) * (1.0 + t) * s * s * s + r1(0) * t * s * s * s)
        + c2 * (2.0 * r0(1) * (2.0 * t - 1.0) + r1(1) * t * s)
        + c3 * (2.0 * r0(2) * t * t * t * (t - 2.0) + r1(2) * t * t * t * s));
    let a = cols.map(|c| [c[0], c[1], c[2]]);
    solve_general(&a, &[rhs[0], rhs[1], rhs[2]])
}

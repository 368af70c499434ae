//! The functions $w$ is combined from, per family ([maths §5](crate::maths#translational-part)).

use crate::SegmentInput;
use nalgebra::Vector3;
use rational_motion_poly::{HermiteBasis5, HermiteBasis6, Poly, Poly3};

/// The `K` scalar functions $v$ (or $u$) with $w = A\,v$ ($A$ holds the centres, the
/// scaled tangents and, for degree 6, $e$), and the Hermite basis used to refine the
/// interpolation conditions of $w$.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Basis<const K: usize> {
    pub(crate) v: [Poly<7>; K],
    pub(crate) hermite: [Poly<7>; 6],
}

/// The degree-5 family of [(10)](crate::maths#eq-10):
/// $v_i = r(t_i)h_{i,5} + r'(t_i)h_{i+3,5}$, $v_{i+3} = \varphi_i r(t_i) h_{i+3,5}$.
/// The node $t_2$ comes from the spherical part, inside (0, 1).
pub(crate) fn quintic(input: &SegmentInput) -> Basis<6> {
    let h = HermiteBasis5::at(input.node());
    let phi = input.phi();
    let mut v = [Poly::<7>::zero(); 6];
    for i in 0..3 {
        v[i] = (h.h[i] * input.r0(i) + h.h[i + 3] * input.r1(i)).widen();
        v[i + 3] = (h.h[i + 3] * (phi[i] * input.r0(i))).widen();
    }
    Basis {
        v,
        hermite: h.h.map(|p| p.widen()),
    }
}

/// The degree-6 family of [(11)](crate::maths#eq-11): as [`quintic`] with the sextic basis,
/// and $u_7 = h_{7,6}$.
pub(crate) fn sextic(input: &SegmentInput) -> Basis<7> {
    let h = HermiteBasis6::at(input.node());
    let phi = input.phi();
    let mut u = [Poly::<7>::zero(); 7];
    for i in 0..3 {
        u[i] = h.h[i] * input.r0(i) + h.h[i + 3] * input.r1(i);
        u[i + 3] = h.h[i + 3] * (phi[i] * input.r0(i));
    }
    u[6] = h.h[6];
    Basis {
        v: u,
        hermite: [h.h[0], h.h[1], h.h[2], h.h[3], h.h[4], h.h[5]],
    }
}

/// $w = \sum_i C_i v_i + \sum_i \beta_i d_i v_{i+3}\ (+\ e\,u_7)$, refined once in the
/// Hermite basis ([maths, assembling w](crate::maths#w-refinement)): with the residuals
/// $\rho_i = r(t_i)C_i - w(t_i)$ and
/// $\sigma_i = \varphi_i r(t_i)\beta_i d_i + r'(t_i)C_i - w'(t_i)$ of [(2)](crate::maths#eq-2),
/// $w \mathrel{+}= \sum_i \rho_i h_i + \sigma_i h_{i+3}$.
pub(crate) fn assemble_w<const K: usize>(
    input: &SegmentInput,
    basis: &Basis<K>,
    beta: &[f64; 3],
    e: Option<&Vector3<f64>>,
) -> Poly3<7> {
    let (centres, tangents, phi) = (input.centers(), input.tangents(), input.phi());
    // the coefficient vector of each basis function: C_i, β_i d_i, and e
    let mut columns = [Vector3::zeros(); K];
    for i in 0..3 {
        columns[i] = centres[i];
        columns[i + 3] = tangents[i] * beta[i];
    }
    if let (Some(e), Some(c)) = (e, columns.get_mut(6)) {
        *c = *e;
    }
    let mut w = Poly3::<7>::zero();
    for (v, col) in basis.v.iter().zip(&columns) {
        for k in 0..7 {
            w.coeffs[k] += col * v.coeffs[k];
        }
    }
    let mut rho = [Vector3::zeros(); 3];
    let mut sigma = [Vector3::zeros(); 3];
    for (i, t) in [0.0, input.t2(), 1.0].into_iter().enumerate() {
        let [w0, w1, _] = w.eval_with_derivatives(t);
        rho[i] = centres[i] * input.r0(i) - w0;
        sigma[i] = tangents[i] * (phi[i] * input.r0(i) * beta[i]) + centres[i] * input.r1(i) - w1;
    }
    for i in 0..3 {
        for k in 0..7 {
            w.coeffs[k] +=
                rho[i] * basis.hermite[i].coeffs[k] + sigma[i] * basis.hermite[i + 3].coeffs[k];
        }
    }
    w
}

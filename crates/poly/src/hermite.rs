//! Hermite bases on the nodes $(0, \tau, 1)$ ([maths §5](crate::maths#hermite-bases)).

use crate::{Coefficient, Poly, PolyError};

/// The quadratic Lagrange basis $\ell_0, \ell_1, \ell_2$ on the nodes $(0, \tau, 1)$ and the
/// slopes $\ell_i'(x_i)$ at their own nodes.
fn lagrange(tau: f64) -> ([Poly<3>; 3], [f64; 3]) {
    let l0 = Poly::new([tau, -(1.0 + tau), 1.0]) * (1.0 / tau); // (t−τ)(t−1)/τ
    let l1 = Poly::new([0.0, -1.0, 1.0]) * (1.0 / (tau * (tau - 1.0))); // t(t−1)/(τ(τ−1))
    let l2 = Poly::new([0.0, -tau, 1.0]) * (1.0 / (1.0 - tau)); // t(t−τ)/(1−τ)
    let slopes = [
        -1.0 / tau - 1.0,
        1.0 / tau + 1.0 / (tau - 1.0),
        1.0 + 1.0 / (1.0 - tau),
    ];
    ([l0, l1, l2], slopes)
}

/// A middle node $\tau$ strictly inside $(0, 1)$: what the Hermite bases on
/// $(0, \tau, 1)$ need. Checked once, when made.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct InteriorNode(f64);

impl InteriorNode {
    /// The node `tau`, if $0 < \tau < 1$.
    ///
    /// # Errors
    /// [`PolyError::NodeOutOfRange`] otherwise (NaN included).
    pub fn new(tau: f64) -> Result<Self, PolyError> {
        if tau > 0.0 && tau < 1.0 {
            Ok(Self(tau))
        } else {
            Err(PolyError::NodeOutOfRange { tau })
        }
    }

    /// Its value.
    pub fn get(self) -> f64 {
        self.0
    }
}

/// The quintic Hermite basis $h_{1,5}, \dots, h_{6,5}$ on the nodes $t_1 = 0$, $t_2 = \tau$,
/// $t_3 = 1$ ([maths §5](crate::maths#hermite-bases)):
///
/// $$ h_{i,5}(t_j) = \delta_{ij},\quad h'_{i,5}(t_j) = 0,\quad h_{i+3,5}(t_j) = 0,\quad
///    h'_{i+3,5}(t_j) = \delta_{ij}, \qquad i, j = 1, 2, 3. $$
///
/// Built from the Lagrange basis: $h_{i,5} = (1 - 2\ell_i'(t_i)(t - t_i))\,\ell_i^2$ and
/// $h_{i+3,5} = (t - t_i)\,\ell_i^2$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HermiteBasis5 {
    tau: f64,
    /// `h[k]` is $h_{k+1,5}$.
    pub h: [Poly<6>; 6],
}

impl HermiteBasis5 {
    /// The basis for the middle node `tau`.
    ///
    /// # Errors
    /// [`PolyError::NodeOutOfRange`] unless $0 < \tau < 1$.
    pub fn new(tau: f64) -> Result<Self, PolyError> {
        Ok(Self::at(InteriorNode::new(tau)?))
    }

    /// The basis for a middle node known to be interior.
    pub fn at(node: InteriorNode) -> Self {
        let tau = node.get();
        let nodes = [0.0, tau, 1.0];
        let (l, slopes) = lagrange(tau);
        let mut h = [Poly::<6>::zero(); 6];
        for i in 0..3 {
            let sq: Poly<5> = l[i].product(&l[i]);
            let value_factor = Poly::new([1.0 + 2.0 * slopes[i] * nodes[i], -2.0 * slopes[i]]);
            let slope_factor = Poly::new([-nodes[i], 1.0]);
            h[i] = value_factor.product(&sq);
            h[i + 3] = slope_factor.product(&sq);
        }
        Self { tau, h }
    }

    /// The middle node τ.
    pub fn tau(&self) -> f64 {
        self.tau
    }

    /// The nodes $(0, \tau, 1)$.
    pub fn nodes(&self) -> [f64; 3] {
        [0.0, self.tau, 1.0]
    }

    /// The quintic with the given values and first derivatives at the three nodes:
    /// $\sum_i v_i h_{i,5} + d_i h_{i+3,5}$.
    pub fn interpolate<T: Coefficient>(&self, values: [T; 3], slopes: [T; 3]) -> Poly<6, T> {
        let mut out = Poly::<6, T>::zero();
        for i in 0..3 {
            for k in 0..6 {
                out.coeffs[k] = out.coeffs[k]
                    + values[i] * self.h[i].coeffs[k]
                    + slopes[i] * self.h[i + 3].coeffs[k];
            }
        }
        out
    }
}

/// The sextic Hermite basis $h_{1,6}, \dots, h_{7,6}$ on $(0, \tau, 1)$
/// ([maths §5](crate::maths#hermite-bases)): the
/// conditions of [`HermiteBasis5`] plus $h''_{k,6}(\tau) = 0$ for $k \le 6$, and
/// $h_{7,6}$ with zero values and first derivatives at the nodes and $h''_{7,6}(\tau) = 1$.
///
/// $h_{7,6} = t^2 (t-\tau)^2 (t-1)^2 / \big(2\tau^2(1-\tau)^2\big)$ and
/// $h_{k,6} = h_{k,5} - h''_{k,5}(\tau)\, h_{7,6}$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HermiteBasis6 {
    tau: f64,
    /// `h[k]` is $h_{k+1,6}$.
    pub h: [Poly<7>; 7],
}

impl HermiteBasis6 {
    /// The basis for the middle node `tau`.
    ///
    /// # Errors
    /// [`PolyError::NodeOutOfRange`] unless $0 < \tau < 1$.
    pub fn new(tau: f64) -> Result<Self, PolyError> {
        Ok(Self::at(InteriorNode::new(tau)?))
    }

    /// The basis for a middle node known to be interior.
    pub fn at(node: InteriorNode) -> Self {
        let tau = node.get();
        let quintic = HermiteBasis5::at(node);
        // ω(t) = t(t−τ)(t−1), h7 = ω² / (2 τ² (1−τ)²)
        let omega = Poly::new([0.0, tau, -(1.0 + tau), 1.0]);
        let h7: Poly<7> =
            omega.product(&omega) * (1.0 / (2.0 * tau * tau * (1.0 - tau) * (1.0 - tau)));
        let mut h = [Poly::<7>::zero(); 7];
        for (k, hk) in h.iter_mut().take(6).enumerate() {
            let [_, _, second] = quintic.h[k].eval_with_derivatives(tau);
            *hk = quintic.h[k].widen::<7>() - h7 * second;
        }
        h[6] = h7;
        Self { tau, h }
    }

    /// The middle node τ.
    pub fn tau(&self) -> f64 {
        self.tau
    }

    /// The sextic with the given values and first derivatives at the three nodes and
    /// second derivative `second` at τ.
    pub fn interpolate<T: Coefficient>(
        &self,
        values: [T; 3],
        slopes: [T; 3],
        second: T,
    ) -> Poly<7, T> {
        let mut out = Poly::<7, T>::zero();
        for k in 0..7 {
            let mut acc = second * self.h[6].coeffs[k];
            for i in 0..3 {
                acc = acc + values[i] * self.h[i].coeffs[k] + slopes[i] * self.h[i + 3].coeffs[k];
            }
            out.coeffs[k] = acc;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TAUS: [f64; 5] = [0.05, 0.3, 0.5, 0.660460240777, 0.93];

    fn kron(i: usize, j: usize) -> f64 {
        if i == j { 1.0 } else { 0.0 }
    }

    /// Rounding scale of evaluating `p` on [0, 1]: the sum of the absolute coefficients.
    /// Near τ = 0 or 1 the bases have large coefficients (≈ 1/(τ(1−τ))² and more), and
    /// their values at the nodes are only as accurate as that scale allows.
    fn scale<const C: usize>(p: &Poly<C>) -> f64 {
        p.coeffs.iter().map(|c| c.abs()).sum::<f64>().max(1.0)
    }

    #[test]
    fn quintic_basis_meets_every_defining_condition() {
        for tau in TAUS {
            let b = HermiteBasis5::new(tau).unwrap();
            let nodes = b.nodes();
            for i in 0..3 {
                for (j, x) in nodes.iter().enumerate() {
                    let [v, d, _] = b.h[i].eval_with_derivatives(*x);
                    let [v3, d3, _] = b.h[i + 3].eval_with_derivatives(*x);
                    let tol = 1e-14 * scale(&b.h[i]).max(scale(&b.h[i + 3]));
                    assert!(
                        (v - kron(i, j)).abs() < tol,
                        "τ={tau} h{}({x}) = {v}",
                        i + 1
                    );
                    assert!(d.abs() < tol, "τ={tau} h{}'({x}) = {d}", i + 1);
                    assert!(v3.abs() < tol, "τ={tau} h{}({x}) = {v3}", i + 4);
                    assert!(
                        (d3 - kron(i, j)).abs() < tol,
                        "τ={tau} h{}'({x}) = {d3}",
                        i + 4
                    );
                }
            }
        }
    }

    #[test]
    fn sextic_basis_meets_every_defining_condition() {
        for tau in TAUS {
            let b = HermiteBasis6::new(tau).unwrap();
            let nodes = [0.0, tau, 1.0];
            for k in 0..7 {
                let tol = 1e-14 * scale(&b.h[k]);
                for (j, x) in nodes.iter().enumerate() {
                    let [v, d, _] = b.h[k].eval_with_derivatives(*x);
                    let want_v = if k < 3 { kron(k, j) } else { 0.0 };
                    let want_d = if (3..6).contains(&k) {
                        kron(k - 3, j)
                    } else {
                        0.0
                    };
                    assert!((v - want_v).abs() < tol, "τ={tau} h{},6({x}) = {v}", k + 1);
                    assert!((d - want_d).abs() < tol, "τ={tau} h'{},6({x}) = {d}", k + 1);
                }
                let [_, _, second] = b.h[k].eval_with_derivatives(tau);
                let want = if k == 6 { 1.0 } else { 0.0 };
                assert!(
                    (second - want).abs() < tol,
                    "τ={tau} h''{},6(τ) = {second}",
                    k + 1
                );
            }
        }
    }

    #[test]
    fn arbitrary_quintic_and_sextic_are_reproduced() {
        let quintic = Poly::new([0.7, -1.2, 3.0, -2.5, 0.4, 1.1]);
        let sextic = Poly::new([-0.3, 2.0, 0.5, -4.0, 1.5, 2.5, -1.25]);
        for tau in TAUS {
            let b5 = HermiteBasis5::new(tau).unwrap();
            let d5 = quintic.derivative();
            let nodes = [0.0, tau, 1.0];
            let p5 = b5.interpolate(nodes.map(|x| quintic.eval(x)), nodes.map(|x| d5.eval(x)));
            // the reproduction is exact up to rounding on the scale of the basis
            let s5 = b5.h.iter().map(scale).fold(0.0, f64::max) * scale(&quintic);
            for (a, b) in p5.coeffs.iter().zip(&quintic.coeffs) {
                assert!((a - b).abs() < 1e-14 * s5, "τ={tau}: {a} vs {b}");
            }
            let b6 = HermiteBasis6::new(tau).unwrap();
            let d6 = sextic.derivative();
            let [_, _, second] = sextic.eval_with_derivatives(tau);
            let p6 = b6.interpolate(
                nodes.map(|x| sextic.eval(x)),
                nodes.map(|x| d6.eval(x)),
                second,
            );
            let s6 = b6.h.iter().map(scale).fold(0.0, f64::max) * scale(&sextic);
            for (a, b) in p6.coeffs.iter().zip(&sextic.coeffs) {
                assert!((a - b).abs() < 1e-14 * s6, "τ={tau}: {a} vs {b}");
            }
            if (0.3..=0.7).contains(&tau) {
                // away from the ends the reproduction is close to full precision
                for (a, b) in p6.coeffs.iter().zip(&sextic.coeffs) {
                    assert!((a - b).abs() < 1e-11, "τ={tau}: {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn nodes_outside_the_open_interval_are_refused() {
        for tau in [0.0, 1.0, -0.2, 1.5, f64::NAN, f64::INFINITY] {
            let err = HermiteBasis5::new(tau).unwrap_err();
            assert!(matches!(err, PolyError::NodeOutOfRange { .. }));
            assert!(HermiteBasis6::new(tau).is_err());
        }
        assert_eq!(
            HermiteBasis5::new(1.0).unwrap_err().to_string(),
            "the middle Hermite node τ = 1 must lie strictly inside (0, 1)"
        );
    }
}

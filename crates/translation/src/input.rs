//! What one segment's translational part depends on.

use crate::Tangent;
use nalgebra::Vector3;
use rational_motion_poly::{InteriorNode, Poly};
use rational_motion_spherical::SphericalSegment;

/// One segment's data: the spherical part's $t_2$, $\varphi_i$ and $r = |q|^2$, and the three
/// centres and tangents ([(2)](crate::maths#eq-2)): unit directions, or zero at a rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentInput {
    t2: InteriorNode,
    phi: [f64; 3],
    r: Poly<7>,
    centres: [Vector3<f64>; 3],
    tangents: [Vector3<f64>; 3],
    /// $r(t_i)$ and $r'(t_i)$ at the three nodes.
    r_nodes: [[f64; 2]; 3],
}

impl SegmentInput {
    /// The input of a segment from its spherical part and its three centres and tangents
    /// (unit directions, [`Unit`](nalgebra::Unit), or [`Tangent`]s). The centres must be
    /// finite (as [`CenterKeys`](crate::CenterKeys) ensures).
    pub fn new<T: Into<Tangent>>(
        spherical: &SphericalSegment,
        centres: [Vector3<f64>; 3],
        tangents: [T; 3],
    ) -> Self {
        let r = spherical.r();
        let t2 = spherical.node();
        let r_nodes = [0.0, t2.get(), 1.0].map(|t| {
            let [v, d, _] = r.eval_with_derivatives(t);
            [v, d]
        });
        Self {
            t2,
            phi: spherical.phi(),
            r,
            centres,
            tangents: tangents.map(|t| t.into().vector()),
            r_nodes,
        }
    }

    /// The middle parameter $t_2 \in (0, 1)$.
    pub fn t2(&self) -> f64 {
        self.t2.get()
    }

    /// $t_2$ as the middle node of the Hermite bases.
    pub(crate) fn node(&self) -> InteriorNode {
        self.t2
    }

    /// The speed factors $\varphi_1, \varphi_2, \varphi_3$.
    pub fn phi(&self) -> [f64; 3] {
        self.phi
    }

    /// The least β the energy minimisers may choose at each node
    /// ([maths, β floors](crate::maths#beta-floor)): [`BETA_FLOOR`](crate::BETA_FLOOR) times
    /// the segment's chord length (its two steps) over $\varphi_i$, so that
    /// $\lvert c'(t_i)\rvert = \varphi_i\beta_i \ge$ a tenth of the chord; 0 where the centre
    /// rests (β has no effect there) or where $\varphi_i \le 0$ (lenient inadmissible data).
    pub fn beta_floors(&self) -> [f64; 3] {
        let c = &self.centres;
        let chord = (c[1] - c[0]).norm() + (c[2] - c[1]).norm();
        std::array::from_fn(|i| {
            let phi = self.phi[i];
            if self.rests(i) || !(phi > 0.0) || !chord.is_finite() {
                0.0
            } else {
                crate::BETA_FLOOR * chord / phi
            }
        })
    }

    /// The denominator $r = |q|^2$ (degree 6).
    pub fn r(&self) -> &Poly<7> {
        &self.r
    }

    /// The centres $C_1, C_2, C_3$.
    pub fn centers(&self) -> &[Vector3<f64>; 3] {
        &self.centres
    }

    /// The tangents $d_1, d_2, d_3$: unit, or zero where the centre rests.
    pub fn tangents(&self) -> &[Vector3<f64>; 3] {
        &self.tangents
    }

    /// The same input with other speed factors and denominator: inputs no spline gives,
    /// for the tests of singular systems and failing integrals.
    #[cfg(test)]
    pub(crate) fn altered(mut self, phi: [f64; 3], r: Poly<7>) -> Self {
        self.phi = phi;
        self.r_nodes = [0.0, self.t2.get(), 1.0].map(|t| {
            let [v, d, _] = r.eval_with_derivatives(t);
            [v, d]
        });
        self.r = r;
        self
    }

    /// Whether the centre rests at node `i` (its tangent is zero).
    pub(crate) fn rests(&self, i: usize) -> bool {
        self.tangents[i] == Vector3::zeros()
    }

    /// $r(t_i)$ at the three nodes.
    pub(crate) fn r0(&self, i: usize) -> f64 {
        self.r_nodes[i][0]
    }

    /// $r'(t_i)$ at the three nodes.
    pub(crate) fn r1(&self, i: usize) -> f64 {
        self.r_nodes[i][1]
    }
}

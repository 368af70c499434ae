//! Gauss–Kronrod rules: the $(2n+1)$-point Kronrod extension of the $n$-point
//! Gauss–Legendre rule, as generated tables.
//!
//! The $n+1$ added nodes are the zeros of the Stieltjes polynomial $E_{n+1}$, the monic
//! polynomial of degree $n+1$ orthogonal to every polynomial of degree $\le n$ with respect
//! to the sign-changing weight $P_n(x)$ on $\[-1, 1\]$ (Kronrod 1964; Monegato 1982,
//! *Stieltjes polynomials and related quadrature rules*, SIAM Review 24); the weights make
//! the rule exact for $P_0, \dots, P_{2n}$, and the rule integrates polynomials of degree
//! $\le 3n+1$ exactly. The tables are computed by `cargo xtask codegen` (which also checks
//! them in CI) from this crate's Gauss–Legendre rules; the tests here check what they
//! promise.

use crate::kronrod_tables as tables;

/// A Gauss–Kronrod pair on $\[0, 1\]$: $2n+1$ nodes in increasing order, the Kronrod weights,
/// and the weights of the embedded $n$-point Gauss rule (zero at the Kronrod-only nodes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussKronrod {
    /// Nodes in $(0, 1)$, increasing.
    pub nodes: &'static [f64],
    /// Weights of the $(2n+1)$-point Kronrod rule.
    pub kronrod_weights: &'static [f64],
    /// Weights of the embedded $n$-point Gauss rule, zero at the added nodes.
    pub gauss_weights: &'static [f64],
}

impl GaussKronrod {
    /// The 7-point Gauss rule with its 15-point Kronrod extension (exact to degree 13 / 22).
    pub const G7K15: GaussKronrod = GaussKronrod {
        nodes: &tables::G7K15_NODES,
        kronrod_weights: &tables::G7K15_KRONROD,
        gauss_weights: &tables::G7K15_GAUSS,
    };

    /// The 10-point Gauss rule with its 21-point Kronrod extension (exact to degree 19 / 31):
    /// the default of [`integrate_adaptive`](crate::integrate_adaptive).
    pub const G10K21: GaussKronrod = GaussKronrod {
        nodes: &tables::G10K21_NODES,
        kronrod_weights: &tables::G10K21_KRONROD,
        gauss_weights: &tables::G10K21_GAUSS,
    };

    /// Number of Gauss points $n$.
    pub fn gauss_points(&self) -> usize {
        self.nodes.len() / 2
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rational_motion_testkit::monomial_error;

    #[test]
    fn stored_rules_integrate_polynomials_to_their_degree() {
        for (rule, n) in [(GaussKronrod::G7K15, 7), (GaussKronrod::G10K21, 10)] {
            assert_eq!(rule.nodes.len(), 2 * n + 1);
            assert_eq!(rule.gauss_points(), n);
            for k in 0..=(3 * n as i32 + 1) {
                let e = monomial_error(rule.nodes, rule.kronrod_weights, k);
                assert!(e < 1e-14, "K{} t^{k}: {e}", 2 * n + 1);
            }
            for k in 0..(2 * n as i32) {
                let e = monomial_error(rule.nodes, rule.gauss_weights, k);
                assert!(e < 1e-14, "G{n} t^{k}: {e}");
            }
            // and not beyond: (2t − 1)^k, centred so that its top power is not scaled down
            // by 2^-k as t^k's is, is integrated visibly wrong at the first even degree past
            // 3n + 1 (odd powers of 2t − 1 are integrated exactly by symmetry)
            let k = if (3 * n + 2) % 2 == 0 {
                3 * n + 2
            } else {
                3 * n + 3
            };
            let got: f64 = rule
                .nodes
                .iter()
                .zip(rule.kronrod_weights)
                .map(|(t, w)| w * (2.0 * t - 1.0).powi(k as i32))
                .sum();
            let exact = 1.0 / (k as f64 + 1.0);
            let e = ((got - exact) / exact).abs();
            assert!(e > 1e-12, "K{} exact at degree {k}? ({e})", 2 * n + 1);
        }
    }

    #[test]
    fn embedded_gauss_rule_is_gauss_legendre() {
        for (rule, n) in [(GaussKronrod::G7K15, 7), (GaussKronrod::G10K21, 10)] {
            let g = crate::GaussLegendre::new(n).unwrap();
            let embedded: Vec<(f64, f64)> = rule
                .nodes
                .iter()
                .zip(rule.gauss_weights)
                .filter(|(_, w)| **w != 0.0)
                .map(|(x, w)| (*x, *w))
                .collect();
            assert_eq!(embedded.len(), n);
            for ((x, w), (gx, gw)) in embedded.iter().zip(g.nodes().iter().zip(g.weights())) {
                assert!((x - gx).abs() < 1e-16 && (w - gw).abs() < 1e-16);
            }
            // Gauss and Kronrod nodes interlace: every other node is a Gauss node
            for (i, w) in rule.gauss_weights.iter().enumerate() {
                assert_eq!(*w != 0.0, i % 2 == 1, "node {i}");
            }
        }
    }
}

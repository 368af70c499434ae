//! Gauss–Legendre rules on $\[0, 1\]$, computed by Newton's method.

use crate::DoubleDouble;
use crate::PolyError;

/// The largest Gauss–Legendre rule [`GaussLegendre::new`] builds.
pub const MAX_GAUSS_LEGENDRE_POINTS: usize = 1024;

/// $\[P_n(x), P_n'(x)\]$ for the Legendre polynomial of degree `n` on $\[-1, 1\]$, by the
/// three-term recurrence $(k+1)P_{k+1} = (2k+1)xP_k - kP_{k-1}$ and
/// $(x^2-1)P_n' = n(xP_n - P_{n-1})$ (with the limit $n(n+1)/2$ at $x = \pm1$).
pub fn legendre(n: usize, x: f64) -> [f64; 2] {
    if n == 0 {
        return [1.0, 0.0];
    }
    let (mut p0, mut p1) = (1.0, x);
    for k in 1..n {
        let k = k as f64;
        let p2 = ((2.0 * k + 1.0) * x * p1 - k * p0) / (k + 1.0);
        p0 = p1;
        p1 = p2;
    }
    let nf = n as f64;
    let d = if (x * x - 1.0).abs() < f64::EPSILON {
        let s = if x > 0.0 || n % 2 == 1 { 1.0 } else { -1.0 };
        s * nf * (nf + 1.0) / 2.0
    } else {
        nf * (x * p1 - p0) / (x * x - 1.0)
    };
    [p1, d]
}

/// $P_n(x)$ and $P_n'(x)$ in double-double arithmetic at a double-double point.
fn legendre_dd(n: usize, x: DoubleDouble) -> [DoubleDouble; 2] {
    let one = DoubleDouble::from_f64(1.0);
    let (mut p0, mut p1) = (one, x);
    for k in 1..n {
        let k = k as f64;
        let a = DoubleDouble::from_f64(2.0 * k + 1.0) * x * p1;
        let b = DoubleDouble::from_f64(k) * p0;
        let p2 = (a - b) / DoubleDouble::from_f64(k + 1.0);
        p0 = p1;
        p1 = p2;
    }
    let nf = DoubleDouble::from_f64(n as f64);
    let d = nf * (x * p1 - p0) / (x * x - one);
    [p1, d]
}

/// The $n$-point Gauss–Legendre rule: nodes $x_i \in \[-1, 1\]$ increasing and exactly
/// symmetric, the same nodes mapped to $t_i = (1 + x_i)/2 \in \[0, 1\]$ (rounded from the
/// double-double value, not from the rounded $x_i$), and the weights on $\[0, 1\]$,
/// $1/((1-x^2)P_n'(x)^2)$.
///
/// Newton's method in f64 from the asymptotic guesses, then two Newton steps and the
/// weight in double-double, so nodes and weights are correct to about one rounding.
fn gauss_legendre_symmetric(n: usize) -> GaussTable {
    let mut x = vec![0.0; n];
    let mut t = vec![0.0; n];
    let mut w = vec![0.0; n];
    let nf = n as f64;
    let one = DoubleDouble::from_f64(1.0);
    let half = DoubleDouble::from_f64(0.5);
    for k in 0..n.div_ceil(2) {
        // k-th largest root of P_n
        let mut xf = (std::f64::consts::PI * (k as f64 + 0.75) / (nf + 0.5)).cos();
        for _ in 0..100 {
            let [p, d] = legendre(n, xf);
            let dx = p / d;
            xf -= dx;
            if dx.abs() <= 1e-16 {
                break;
            }
        }
        let mut xd = DoubleDouble::from_f64(xf);
        if n % 2 == 1 && k == n / 2 {
            xd = DoubleDouble::from_f64(0.0);
        } else {
            for _ in 0..2 {
                let [p, d] = legendre_dd(n, xd);
                xd = xd - p / d;
            }
        }
        let [_, d] = legendre_dd(n, xd);
        // weight on [0, 1]: ½ · 2/((1 − x²) P'²)
        let wk = (one / ((one - xd * xd) * d * d)).to_f64();
        let hi = n - 1 - k;
        x[hi] = xd.to_f64();
        x[k] = -x[hi];
        t[hi] = (half * (one + xd)).to_f64();
        t[k] = (half * (one - xd)).to_f64();
        w[k] = wk;
        w[hi] = wk;
    }
    GaussTable { x, t, w }
}

/// Nodes on $\[-1, 1\]$ and on $\[0, 1\]$, and weights on $\[0, 1\]$.
struct GaussTable {
    x: Vec<f64>,
    t: Vec<f64>,
    w: Vec<f64>,
}

/// An $n$-point Gauss–Legendre rule on $\[0, 1\]$: exact for polynomials of degree
/// $\le 2n - 1$.
///
/// Nodes are the roots of $P_n$, found by Newton's method from the asymptotic guesses
/// $\cos(\pi(k - \tfrac14)/(n + \tfrac12))$ (Abramowitz & Stegun 22.16.6), polished in
/// double-double arithmetic and mirrored so the rule is exactly symmetric; weights are
/// $2/((1-x^2)P_n'(x)^2)$, halved for $\[0, 1\]$. Nodes and weights are correct to about one
/// rounding, which the monomial tests need: $t^{127}$ amplifies a node error 127-fold.
#[derive(Debug, Clone, PartialEq)]
pub struct GaussLegendre {
    nodes: Vec<f64>,
    weights: Vec<f64>,
    /// The nodes on $\[-1, 1\]$, rounded from their double-double values.
    reference_nodes: Vec<f64>,
}

impl GaussLegendre {
    /// The rule with `n` points, `1 ≤ n ≤` [`MAX_GAUSS_LEGENDRE_POINTS`].
    ///
    /// # Errors
    /// [`PolyError::RuleSize`] outside that range.
    pub fn new(n: usize) -> Result<Self, PolyError> {
        if n == 0 || n > MAX_GAUSS_LEGENDRE_POINTS {
            return Err(PolyError::RuleSize {
                points: n,
                max: MAX_GAUSS_LEGENDRE_POINTS,
            });
        }
        let table = gauss_legendre_symmetric(n);
        Ok(Self {
            nodes: table.t,
            weights: table.w,
            reference_nodes: table.x,
        })
    }

    /// The nodes in $(0, 1)$, increasing.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// The weights, summing to 1.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The nodes on the reference interval $\[-1, 1\]$ (the roots of $P_n$), increasing and
    /// exactly symmetric; [`GaussLegendre::nodes`] are these mapped to $\[0, 1\]$ (each
    /// rounded from the double-double value, not from the rounded root).
    pub fn reference_nodes(&self) -> &[f64] {
        &self.reference_nodes
    }

    /// $\int_0^1 f$ by this rule.
    pub fn integrate<F: FnMut(f64) -> f64>(&self, mut f: F) -> f64 {
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(|(t, w)| w * f(*t))
            .sum()
    }

    /// $\int_a^b f$ by this rule on each of `pieces` equal subintervals (composite rule).
    pub fn integrate_composite<F: FnMut(f64) -> f64>(
        &self,
        a: f64,
        b: f64,
        pieces: usize,
        mut f: F,
    ) -> f64 {
        let pieces = pieces.max(1);
        let h = (b - a) / pieces as f64;
        let mut total = 0.0;
        for p in 0..pieces {
            let lo = a + h * p as f64;
            let mut s = 0.0;
            for (t, w) in self.nodes.iter().zip(&self.weights) {
                s += w * f(lo + h * t);
            }
            total += s * h;
        }
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_rule_up_to_64_integrates_monomials_exactly() {
        for n in 1..=64 {
            let rule = GaussLegendre::new(n).unwrap();
            assert_eq!(rule.nodes().len(), n);
            for k in 0..(2 * n) {
                let exact = 1.0 / (k as f64 + 1.0);
                let got = rule.integrate(|t| t.powi(k as i32));
                assert!(
                    ((got - exact) / exact).abs() <= 1e-14,
                    "n = {n}, t^{k}: {got} vs {exact}"
                );
            }
            // one degree more is not exact (visible in f64 for small n; the error of t^(2n)
            // falls like 4^(−2n) and drops below rounding beyond n ≈ 8)
            if n <= 8 {
                let k = 2 * n;
                let exact = 1.0 / (k as f64 + 1.0);
                let got = rule.integrate(|t| t.powi(k as i32));
                assert!(
                    ((got - exact) / exact).abs() > 1e-14,
                    "n = {n} exact beyond 2n − 1?"
                );
            }
        }
    }

    #[test]
    fn known_small_rules() {
        let r1 = GaussLegendre::new(1).unwrap();
        assert_eq!(r1.nodes(), &[0.5]);
        assert_eq!(r1.weights(), &[1.0]);
        // 2 points: (1 ∓ 1/√3)/2 with weights ½
        let r2 = GaussLegendre::new(2).unwrap();
        let x = 0.5 / 3f64.sqrt();
        assert!((r2.nodes()[0] - (0.5 - x)).abs() < 1e-16);
        assert!((r2.nodes()[1] - (0.5 + x)).abs() < 1e-16);
        assert!((r2.weights()[0] - 0.5).abs() < 3e-16);
        // 3 points: 0.5 ∓ √(3/5)/2, weights 5/18, 8/18, 5/18
        let r3 = GaussLegendre::new(3).unwrap();
        assert!((r3.nodes()[0] - (0.5 - 0.5 * 0.6f64.sqrt())).abs() < 1e-16);
        assert!((r3.weights()[1] - 8.0 / 18.0).abs() < 3e-16);
    }

    #[test]
    fn sizes_outside_the_range_are_refused() {
        assert_eq!(
            GaussLegendre::new(0).unwrap_err(),
            PolyError::RuleSize {
                points: 0,
                max: MAX_GAUSS_LEGENDRE_POINTS
            }
        );
        assert!(GaussLegendre::new(MAX_GAUSS_LEGENDRE_POINTS + 1).is_err());
        // the largest one is still a valid rule: weights summing to 1, symmetric nodes
        let big = GaussLegendre::new(MAX_GAUSS_LEGENDRE_POINTS).unwrap();
        assert!((big.weights().iter().sum::<f64>() - 1.0).abs() < 1e-13);
        let x = big.reference_nodes();
        assert!(x.iter().zip(x.iter().rev()).all(|(a, b)| *a == -*b));
    }

    #[test]
    fn composite_rule_integrates_smooth_functions() {
        let rule = GaussLegendre::new(8).unwrap();
        let got = rule.integrate_composite(0.0, std::f64::consts::PI, 4, f64::sin);
        assert!((got - 2.0).abs() < 1e-14);
    }
}

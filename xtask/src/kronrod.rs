//! The Kronrod extension of a Gauss–Legendre rule, computed (maths.md, "Kronrod rules"):
//! the generator behind the tables of `crates/poly/src/kronrod_tables.rs`.
//!
//! The $n+1$ added nodes are the zeros of the Stieltjes polynomial $E_{n+1}$, the monic
//! polynomial of degree $n+1$ orthogonal to every polynomial of degree $\le n$ with respect
//! to the sign-changing weight $P_n(x)$ on $[-1, 1]$ (Kronrod 1964; Monegato 1982). Written
//! as $E_{n+1} = P_{n+1} + \sum_k c_k P_k$ (only $k \equiv n+1 \bmod 2$ occur), the
//! orthogonality conditions $\int E_{n+1} P_n P_j = 0$, $j$ odd, are a small linear system
//! for the $c_k$ whose entries $\int P_a P_b P_c$ a Gauss–Legendre rule computes exactly.
//! Its zeros interlace with the Gauss nodes (Szegő 1935), so each is found by bisection in
//! its bracket; the weights make the rule exact for $P_0, \dots, P_{2n}$.

use faer::Mat;
use faer::linalg::solvers::Solve;
use rational_motion_poly::{DoubleDouble, GaussLegendre, legendre};

/// A Gauss–Kronrod pair on $[0, 1]$: nodes in increasing order, the Kronrod weights and
/// the embedded Gauss weights (zero at the Kronrod-only nodes).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ComputedKronrod {
    pub(crate) nodes: Vec<f64>,
    pub(crate) kronrod_weights: Vec<f64>,
    pub(crate) gauss_weights: Vec<f64>,
}

fn rule(n: usize) -> Result<GaussLegendre, String> {
    GaussLegendre::new(n).map_err(|e| e.to_string())
}

/// Solves the dense system `a x = b` (faer, LU with partial pivoting) and refines the
/// solution twice with residuals accumulated in double-double, so that the solution is the
/// system's to about one rounding whatever the factorisation's own; `None` if the solution
/// is not finite. (The entries themselves, Legendre values at computed nodes, carry f64
/// rounding: the weights agree with QUADPACK's 33-digit ones to about $10^{-14}$.)
fn solve(a: &Mat<f64>, b: &Mat<f64>) -> Option<Vec<f64>> {
    let lu = a.partial_piv_lu();
    let mut x = lu.solve(b);
    for _ in 0..2 {
        let r = Mat::from_fn(b.nrows(), 1, |i, _| {
            let mut acc = DoubleDouble::from_f64(b[(i, 0)]);
            for j in 0..a.ncols() {
                acc = acc - DoubleDouble::product(a[(i, j)], x[(j, 0)]);
            }
            acc.to_f64()
        });
        let d = lu.solve(&r);
        for i in 0..x.nrows() {
            x[(i, 0)] += d[(i, 0)];
        }
    }
    let x: Vec<f64> = (0..x.nrows()).map(|i| x[(i, 0)]).collect();
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// The Kronrod extension of the `n`-point Gauss–Legendre rule on $[0, 1]$ (`1 ≤ n ≤ 40`).
pub(crate) fn compute(n: usize) -> Result<ComputedKronrod, String> {
    if !(1..=40).contains(&n) {
        return Err(format!(
            "Kronrod extensions are computed for 1 ..= 40 points, not {n}"
        ));
    }
    let fail =
        || format!("the Kronrod extension of the {n}-point Gauss rule could not be computed");
    let gauss = rule(n)?;
    let gauss_x = gauss.reference_nodes();
    let stieltjes = stieltjes_coefficients(n).ok_or_else(fail)?;
    let eval = |x: f64| -> f64 {
        let p = legendre_all(n + 1, x);
        p[n + 1] + stieltjes.iter().map(|(k, c)| c * p[*k]).sum::<f64>()
    };
    // brackets (−1, g₁), (g₁, g₂), …, (gₙ, 1)
    let mut kronrod_x = Vec::with_capacity(n + 1);
    let mut lo = -1.0;
    for hi in gauss_x.iter().copied().chain([1.0]) {
        kronrod_x.push(bisect(&eval, lo, hi).ok_or_else(fail)?);
        lo = hi;
    }
    // exact symmetry
    for i in 0..kronrod_x.len() / 2 {
        let j = kronrod_x.len() - 1 - i;
        let m = 0.5 * (kronrod_x[j] - kronrod_x[i]);
        kronrod_x[i] = -m;
        kronrod_x[j] = m;
    }
    if n.is_multiple_of(2) {
        kronrod_x[n / 2] = 0.0;
    }
    // merged nodes: K₀ < G₁ < K₁ < … < Gₙ < Kₙ; the Gauss nodes on [0, 1] are taken
    // from the Gauss–Legendre rule so the embedded rule is exactly that rule.
    let m = 2 * n + 1;
    let mut x = Vec::with_capacity(m);
    let mut t = Vec::with_capacity(m);
    let mut gw = Vec::with_capacity(m);
    for i in 0..=n {
        x.push(kronrod_x[i]);
        t.push(0.5 * (1.0 + kronrod_x[i]));
        gw.push(0.0);
        if i < n {
            x.push(gauss_x[i]);
            t.push(gauss.nodes()[i]);
            gw.push(gauss.weights()[i]);
        }
    }
    // Kronrod weights on [−1, 1]: exact for P_0 … P_{2n}
    let v = Mat::from_fn(m, m, |k, i| legendre(k, x[i])[0]);
    let moments = Mat::from_fn(m, 1, |k, _| if k == 0 { 2.0 } else { 0.0 });
    let mut kw = solve(&v, &moments).ok_or_else(fail)?;
    for i in 0..m / 2 {
        let avg = 0.5 * (kw[i] + kw[m - 1 - i]);
        kw[i] = avg;
        kw[m - 1 - i] = avg;
    }
    Ok(ComputedKronrod {
        nodes: t,
        kronrod_weights: kw.iter().map(|w| 0.5 * w).collect(),
        gauss_weights: gw,
    })
}

/// $P_0(x), \dots, P_n(x)$ by the three-term recurrence.
fn legendre_all(n: usize, x: f64) -> Vec<f64> {
    let mut p = vec![0.0; n + 1];
    p[0] = 1.0;
    if n >= 1 {
        p[1] = x;
    }
    for k in 1..n {
        let kf = k as f64;
        p[k + 1] = ((2.0 * kf + 1.0) * x * p[k] - kf * p[k - 1]) / (kf + 1.0);
    }
    p
}

/// The pairs $(k, c_k)$ of $E_{n+1} = P_{n+1} + \sum_k c_k P_k$.
fn stieltjes_coefficients(n: usize) -> Option<Vec<(usize, f64)>> {
    let ks: Vec<usize> = (0..n).rev().step_by(2).collect(); // n−1, n−3, …
    let js: Vec<usize> = (1..=n).step_by(2).collect(); // 1, 3, 5, … ≤ n
    if ks.is_empty() {
        return Some(Vec::new());
    }
    // ∫ P_a P_n P_j exactly: degree ≤ 3n + 1 needs ≥ (3n + 2)/2 Gauss points. The
    // weights are those of [0, 1], half the [−1, 1] ones: a common factor of the system.
    let g = rule(2 * n + 2).ok()?;
    let table: Vec<Vec<f64>> = g
        .reference_nodes()
        .iter()
        .map(|x| legendre_all(n + 1, *x))
        .collect();
    let triple = |a: usize, j: usize| -> f64 {
        table
            .iter()
            .zip(g.weights())
            .map(|(p, w)| w * p[a] * p[n] * p[j])
            .sum()
    };
    let size = ks.len();
    let a = Mat::from_fn(size, size, |r, c| triple(ks[c], js[r]));
    let b = Mat::from_fn(size, 1, |r, _| -triple(n + 1, js[r]));
    let c = solve(&a, &b)?;
    Some(ks.into_iter().zip(c).collect())
}

/// The root of `f` in `[lo, hi]` by bisection to the last bit, if `f` changes sign there.
fn bisect<F: Fn(f64) -> f64>(f: &F, mut lo: f64, mut hi: f64) -> Option<f64> {
    let (mut flo, fhi) = (f(lo), f(hi));
    if flo == 0.0 {
        return Some(lo);
    }
    if fhi == 0.0 {
        return Some(hi);
    }
    if flo.signum() == fhi.signum() {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let fm = f(mid);
        if fm == 0.0 {
            return Some(mid);
        }
        if fm.signum() == flo.signum() {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rational_motion_testkit::monomial_error;

    #[test]
    fn other_sizes_compute_and_are_exact_to_degree_3n_plus_1() {
        for n in [1, 2, 3, 5, 7, 10, 15, 25] {
            let c = compute(n).unwrap();
            assert_eq!(c.nodes.len(), 2 * n + 1);
            for k in 0..=(3 * n as i32 + 1) {
                let e = monomial_error(&c.nodes, &c.kronrod_weights, k);
                assert!(e < 1e-13, "n = {n}, t^{k}: {e}");
            }
        }
        assert!(compute(0).is_err());
        assert!(compute(41).is_err());
    }

    #[test]
    // QUADPACK's constants as printed, to 33 digits: what f64 rounds them to is the point
    #[allow(clippy::excessive_precision)]
    fn g7k15_matches_quadpack() {
        // QUADPACK's qk15 (xgk, wgk on [−1, 1], 33 digits), the nodes from the end inward
        let xgk = [
            0.991455371120812639206854697526329,
            0.949107912342758524526189684047851,
            0.864864423359769072789712788640926,
            0.741531185599394439863864773280788,
            0.586087235467691130294144845693013,
            0.405845151377397166906606412076961,
            0.207784955007898467600689403773245,
            0.0,
        ];
        let wgk = [
            0.022935322010529224963732008058970,
            0.063092092629978553290700663189204,
            0.104790010322250183839876322541518,
            0.140653259715525918745189590510238,
            0.169004726639267902826583426598550,
            0.190350578064785409913256402421014,
            0.204432940075298892414161999234649,
            0.209482141084727828012999174891714,
        ];
        let c = compute(7).unwrap();
        for i in 0..8 {
            assert!(
                (c.nodes[i] - 0.5 * (1.0 - xgk[i])).abs() <= 2.0 * f64::EPSILON,
                "node {i}"
            );
            // the weights depend on every node and on Legendre values in f64: they agree to
            // about a hundred roundings, well inside what the adaptive rule's error estimate
            // (QUADPACK's, floored at 50 ε) resolves
            let w = c.kronrod_weights[i];
            assert!(
                ((w - 0.5 * wgk[i]) / w).abs() < 1e-14,
                "weight {i}: {w} vs {}",
                0.5 * wgk[i]
            );
        }
    }
}

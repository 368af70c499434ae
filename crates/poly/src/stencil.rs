//! Derivative estimates from samples: the slope of the interpolating polynomial through
//! a window of consecutive points.

use crate::Coefficient;

/// The slope, at every point, of the polynomial through the `stencil` nearest points (a
/// window of `stencil` consecutive points containing it, centred where possible), with
/// the cumulative `spacing` as parameter: point $\ell$ sits at
/// $s_\ell = \sum_{i<\ell} h_i$ (`spacing.len() == points.len() − 1`, every $h_i > 0$).
///
/// The slope at node $j$ is $\sum_i p_i\, \ell_i'(s_j)$ with the Lagrange basis $\ell_i$ of
/// the window; it is exact for polynomials of degree below the window size and converges
/// like $h^{m-1}$ on smooth data ($m$ = window size). The window shrinks to the number of
/// points when there are fewer than `stencil`.
///
/// Used for the tangents of pose-only centres and the velocity quaternions of pose-only
/// rotations ([maths, pose-only input](crate::maths#pose-only)).
pub fn lagrange_slopes<T: Coefficient>(points: &[T], spacing: &[f64], stencil: usize) -> Vec<T> {
    let n = points.len();
    let m = stencil.min(n);
    let mut s = Vec::with_capacity(n);
    s.push(0.0);
    for h in spacing {
        let last = s[s.len() - 1];
        s.push(last + h);
    }
    (0..n)
        .map(|j| {
            let start = j.saturating_sub(m / 2).min(n - m);
            let nodes = start..start + m;
            // d/ds of the Lagrange basis polynomial of node i, at node j
            let mut slope = T::zero();
            for i in nodes.clone() {
                let li = if i == j {
                    nodes
                        .clone()
                        .filter(|&k| k != j)
                        .map(|k| 1.0 / (s[j] - s[k]))
                        .sum::<f64>()
                } else {
                    let mut prod = 1.0 / (s[i] - s[j]);
                    for k in nodes.clone().filter(|&k| k != i && k != j) {
                        prod *= (s[j] - s[k]) / (s[i] - s[k]);
                    }
                    prod
                };
                slope = slope + points[i] * li;
            }
            slope
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_polynomials_below_the_window_size() {
        // p(s) = s⁴ − 2s² + s at unequal spacings: the five-point slope is exact.
        let h = [0.3, 0.5, 0.2, 0.45, 0.35, 0.25];
        let mut s: Vec<f64> = vec![0.0];
        for x in h {
            s.push(s[s.len() - 1] + x);
        }
        let p: Vec<f64> = s.iter().map(|x| x.powi(4) - 2.0 * x * x + x).collect();
        let slopes = lagrange_slopes(&p, &h, 5);
        for (x, d) in s.iter().zip(slopes) {
            let want = 4.0 * x.powi(3) - 4.0 * x + 1.0;
            assert!((d - want).abs() < 1e-12, "at {x}: {d} vs {want}");
        }
        // three points: exact for quadratics, and the window shrinks with the data
        let q: Vec<f64> = s[..3].iter().map(|x| 2.0 * x * x - x).collect();
        let d3 = lagrange_slopes(&q, &h[..2], 5);
        for (x, d) in s[..3].iter().zip(d3) {
            assert!((d - (4.0 * x - 1.0)).abs() < 1e-13);
        }
    }
}

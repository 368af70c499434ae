//! Derivative estimates from samples: the slope of the interpolating polynomial through
//! a window of consecutive points, or of the not-a-knot cubic spline through all.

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

/// [`lagrange_slopes`] within each stretch of points joined by moving steps: `moving[i]`
/// says whether the step from point $i$ to $i + 1$ moves; each maximal run of moving steps
/// is a stretch, and its points get the slopes of their stencils inside it (`spacing` as
/// in [`lagrange_slopes`]). A point in no stretch (between two resting steps, or alone)
/// gets `None`. No stencil reaches across a rest, whose nearly vanishing step would bend
/// the polynomial ([maths §7](crate::maths#pose-only)).
pub fn stretch_slopes<T: Coefficient>(
    points: &[T],
    spacing: &[f64],
    moving: &[bool],
    stencil: usize,
) -> Vec<Option<T>> {
    let n = points.len();
    let mut out = vec![None; n];
    let mut start = 0;
    while start < n {
        let mut end = start;
        while end + 1 < n && moving[end] {
            end += 1;
        }
        if end > start {
            let slopes = lagrange_slopes(&points[start..=end], &spacing[start..end], stencil);
            for (o, d) in out[start..=end].iter_mut().zip(slopes) {
                *o = Some(d);
            }
        }
        start = end + 1;
    }
    out
}

/// The slopes at the points of the not-a-knot cubic spline through them, with the
/// cumulative `spacing` as parameter (as in [`lagrange_slopes`]; `spacing.len() ==
/// points.len() − 1`, every $h_i > 0$, two or more points): the $C^2$ piecewise cubic
/// whose third derivative is also continuous at the second and the last-but-one point
/// ([maths §11](crate::maths#speeds-in-time)). Three points give the parabola's slopes, two
/// the secant.
///
/// It is [`spline_slopes_with`](crate::spline_slopes_with) without clamps and with
/// not-a-knot ends.
pub fn spline_slopes<T: Coefficient>(points: &[T], spacing: &[f64]) -> Vec<T> {
    crate::spline_slopes_with(points, spacing, &[], [0.0, 0.0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stretch_slopes_stay_within_their_stretches() {
        // points 0…3 move, 3→4 rests, 4…6 move: a line of slope 2 then one of slope −1
        let points = [0.0, 2.0, 4.0, 6.0, 6.0, 5.0, 4.0];
        let spacing = [1.0; 6];
        let moving = [true, true, true, false, true, true];
        let s = stretch_slopes(&points, &spacing, &moving, 5);
        for (p, expected) in [2.0, 2.0, 2.0, 2.0, -1.0, -1.0, -1.0].iter().enumerate() {
            assert!((s[p].unwrap() - expected).abs() < 1e-12, "{p}: {:?}", s[p]);
        }
        // a point between two resting steps is in no stretch
        let s = stretch_slopes(&[0.0, 0.0, 1.0], &[1.0, 1.0], &[false, false], 5);
        assert_eq!(s, vec![None, None, None]);
    }

    #[test]
    fn spline_slopes_are_exact_for_cubics_and_match_a_reference() {
        // a cubic is its own not-a-knot spline: exact slopes on uneven spacing
        let spacing = [0.3, 1.1, 0.5, 0.9, 0.2, 0.7];
        let mut s = vec![0.0];
        for h in spacing {
            s.push(s[s.len() - 1] + h);
        }
        let f = |x: f64| 2.0 - x + 0.5 * x * x - 0.3 * x * x * x;
        let df = |x: f64| -1.0 + x - 0.9 * x * x;
        let points: Vec<f64> = s.iter().map(|x| f(*x)).collect();
        for (m, x) in spline_slopes(&points, &spacing).iter().zip(&s) {
            assert!((m - df(*x)).abs() < 1e-12, "{m} against {}", df(*x));
        }
        // sin on 0, 0.5, …, 3: SciPy 1.x `CubicSpline(x, sin(x))(x, 1)` (not-a-knot), as printed
        let points: Vec<f64> = (0..7).map(|i| (0.5 * f64::from(i)).sin()).collect();
        let slopes = spline_slopes(&points, &[0.5; 6]);
        let scipy = [
            1.01032800957569,
            0.8744225648245094,
            0.5408076399736509,
            0.07076356327999547,
            -0.41690324098692144,
            -0.7972876543328968,
            -1.003010654276378,
        ];
        for (m, r) in slopes.iter().zip(scipy) {
            assert!((m - r).abs() < 1e-13, "{m} against {r}");
        }
    }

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

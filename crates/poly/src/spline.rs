//! $C^2$ cubic splines through points at given knots, with slopes fixed at some knots:
//! the slopes of the key layout ([maths §12](crate::maths#key-spline)), shared by the
//! rotation (quaternion points) and the centre (points of ℝ³).

use crate::{Coefficient, InnerProduct};

/// The slopes $m_\ell$ at the knots of the $C^2$ cubic spline through `points`, with the
/// interval lengths `spacing` (`spacing.len() == points.len() − 1`, every $h_i > 0$), the
/// slopes given by `clamps` where they are `Some` (`clamps.len() == points.len()`, or
/// empty for none), and at a free first or last knot the end condition
/// $(1 - w)\,\text{not-a-knot} + w\,\text{secant}$ with $w$ = `secant_weights[0]`,
/// `secant_weights[1]` in $[0, 1]$ ([maths (K2)](crate::maths#eq-k2)).
///
/// Piece $i$ is then the cubic Hermite interpolant of $p_i, m_i, p_{i+1}, m_{i+1}$ on
/// $[0, h_i]$. Inside every run of free knots the second derivative is continuous:
///
/// $$ h_i m_{i-1} + 2(h_{i-1} + h_i) m_i + h_{i-1} m_{i+1} = 3(h_i\delta_{i-1} + h_{i-1}\delta_i),
///    \qquad \delta_i = (p_{i+1} - p_i)/h_i. $$
///
/// A clamped knot splits the spline into runs solved apart (the curve is $C^1$ there). A
/// free end closes its run by the condition above: not-a-knot ($w = 0$, the third
/// derivative also continuous at the second knot, exact for cubics) blended with the
/// secant slope ($w = 1$, $m_0 = \delta_0$). Runs of one interval with a free end take the
/// quadratic's slope there ($m_0 = 2\delta_0 - m_1$) blended the same way, two free ends
/// the secant; runs of two intervals with both ends free start from the parabola through
/// their three points. Every system is tridiagonal with positive pivots; the cost is
/// linear in the number of points.
///
/// # Panics
/// Never for the lengths above; mismatched lengths are a caller's bug (debug assertion),
/// and the slopes of a shorter input are computed as far as they reach.
pub fn spline_slopes_with<T: Coefficient>(
    points: &[T],
    spacing: &[f64],
    clamps: &[Option<T>],
    secant_weights: [f64; 2],
) -> Vec<T> {
    let n = points.len().min(spacing.len() + 1);
    debug_assert!(clamps.is_empty() || clamps.len() == points.len());
    let clamp = |i: usize| clamps.get(i).copied().flatten();
    let mut m = vec![T::zero(); n];
    if n < 2 {
        return m;
    }
    let delta: Vec<T> = (0..n - 1)
        .map(|i| (points[i + 1] - points[i]) * (1.0 / spacing[i]))
        .collect();
    let w0 = secant_weights[0].clamp(0.0, 1.0);
    let w1 = secant_weights[1].clamp(0.0, 1.0);
    // the runs: maximal stretches whose inner knots are free
    let mut a = 0;
    while a < n - 1 {
        let mut b = a + 1;
        while b < n - 1 && clamp(b).is_none() {
            b += 1;
        }
        let free_a = clamp(a).is_none();
        let free_b = clamp(b).is_none();
        solve_run(
            &mut m[a..=b],
            &delta[a..b],
            &spacing[a..b],
            [clamp(a), clamp(b)],
            [free_a.then_some(w0), free_b.then_some(w1)],
        );
        a = b;
    }
    m
}

/// One run: knots `0..=r` of the slice, `ends[j]` the clamped slope of an end or `None`,
/// `weights[j]` the secant weight of a free end.
fn solve_run<T: Coefficient>(
    m: &mut [T],
    delta: &[T],
    h: &[f64],
    ends: [Option<T>; 2],
    weights: [Option<f64>; 2],
) {
    let r = delta.len();
    let blend = |w: f64, nak: T, secant: T| nak * (1.0 - w) + secant * w;
    if r == 1 {
        // one interval: a free end next to a clamp takes the quadratic's slope there
        let d = delta[0];
        let (m0, m1) = match (ends[0], ends[1]) {
            (Some(s), Some(e)) => (s, e),
            (Some(s), None) => (s, blend(weights[1].unwrap_or(0.0), d * 2.0 - s, d)),
            (None, Some(e)) => (blend(weights[0].unwrap_or(0.0), d * 2.0 - e, d), e),
            (None, None) => (d, d),
        };
        m[0] = m0;
        m[1] = m1;
        return;
    }
    if r == 2 && ends[0].is_none() && ends[1].is_none() {
        // the parabola through the three points, each end blended towards its secant; the
        // middle slope then follows from C² there
        let (h0, h1) = (h[0], h[1]);
        let p0 = delta[0] + (delta[0] - delta[1]) * (h0 / (h0 + h1));
        let p2 = delta[1] + (delta[1] - delta[0]) * (h1 / (h0 + h1));
        m[0] = blend(weights[0].unwrap_or(0.0), p0, delta[0]);
        m[2] = blend(weights[1].unwrap_or(0.0), p2, delta[1]);
        m[1] = ((delta[0] * h1 + delta[1] * h0) * 3.0 - m[0] * h1 - m[2] * h0)
            * (1.0 / (2.0 * (h0 + h1)));
        return;
    }
    // rows k = 0..=r: sub[k] m_{k-1} + diag[k] m_k + sup[k] m_{k+1} = rhs[k]
    let mut sub = vec![0.0; r + 1];
    let mut diag = vec![0.0; r + 1];
    let mut sup = vec![0.0; r + 1];
    let mut rhs = vec![T::zero(); r + 1];
    for k in 1..r {
        sub[k] = h[k];
        diag[k] = 2.0 * (h[k - 1] + h[k]);
        sup[k] = h[k - 1];
        rhs[k] = (delta[k - 1] * h[k] + delta[k] * h[k - 1]) * 3.0;
    }
    // a free end: not-a-knot blended with the secant, with m₂ eliminated through the
    // first inner row (maths (K2)); a clamped end: the identity row
    match ends[0] {
        Some(s) => {
            diag[0] = 1.0;
            rhs[0] = s;
        }
        None => {
            let v = 1.0 - weights[0].unwrap_or(0.0);
            let rho = h[0] / h[1];
            diag[0] = 1.0 + v * rho;
            sup[0] = v * (1.0 + rho) * (1.0 + rho);
            rhs[0] =
                delta[0] * (1.0 - v) + (delta[0] * (2.0 + 3.0 * rho) + delta[1] * (rho * rho)) * v;
        }
    }
    match ends[1] {
        Some(e) => {
            diag[r] = 1.0;
            rhs[r] = e;
        }
        None => {
            let v = 1.0 - weights[1].unwrap_or(0.0);
            let rho = h[r - 1] / h[r - 2];
            diag[r] = 1.0 + v * rho;
            sub[r] = v * (1.0 + rho) * (1.0 + rho);
            rhs[r] = delta[r - 1] * (1.0 - v)
                + (delta[r - 1] * (2.0 + 3.0 * rho) + delta[r - 2] * (rho * rho)) * v;
        }
    }
    // Thomas: forward elimination, back substitution (every pivot positive, maths (K2))
    for k in 1..=r {
        let factor = sub[k] / diag[k - 1];
        diag[k] -= factor * sup[k - 1];
        rhs[k] = rhs[k] - rhs[k - 1] * factor;
    }
    m[r] = rhs[r] * (1.0 / diag[r]);
    for k in (0..r).rev() {
        m[k] = (rhs[k] - m[k + 1] * sup[k]) * (1.0 / diag[k]);
    }
}

/// Clamps for the two knots of every interval `i` with a weight `weights[i]` $= \lambda > 0$
/// (and no clamp yet): $(1 - \lambda)\,m_j + \lambda\,\bar m_i$, where $m$ = `free` are the
/// slopes of the spline without them and $\bar m_i$ is the secant across the interval and its
/// neighbours, $(p_{i+2} - p_{i-1})/(s_{i+2} - s_{i-1})$ (cut at the ends). A knot between two
/// weighted intervals takes the heavier one's. With every $\lambda$ zero nothing changes; the
/// clamps, and the spline solved with them, depend continuously on the weights (a clamp at the
/// free spline's own slope leaves the spline as it was). This is how the key layout takes its
/// slopes across a timing glitch ([maths (K6)](crate::maths#eq-k6)).
pub fn glitch_clamps<T: Coefficient>(
    points: &[T],
    spacing: &[f64],
    clamps: &mut [Option<T>],
    free: &[T],
    weights: &[f64],
) {
    let n = points.len();
    let mut best = vec![0.0f64; n];
    let mut slope = vec![None; n];
    for (i, &w) in weights.iter().enumerate().take(n.saturating_sub(1)) {
        if !(w > 0.0) {
            continue;
        }
        let (a, b) = (i.saturating_sub(1), (i + 2).min(n - 1));
        let span: f64 = spacing[a..b].iter().sum();
        let across = (points[b] - points[a]) * (1.0 / span);
        for j in [i, i + 1] {
            if w > best[j] {
                best[j] = w;
                slope[j] = Some(across);
            }
        }
    }
    for j in 0..n {
        if let (None, Some(across)) = (clamps[j], slope[j]) {
            let w = best[j].min(1.0);
            clamps[j] = Some(free[j] * (1.0 - w) + across * w);
        }
    }
}

/// Whether `direction` at point `index` points backwards against every step of the data next
/// to it: its inner product with each nonzero secant, $p_{i} - p_{i-1}$ and $p_{i+1} - p_i$,
/// is negative. A velocity given with a sign or frame mistake does (a whole motion turned
/// back); an exact one on data too sparse for a spline's estimate rarely does, since the body
/// still moves on from one key to the next ([maths (K4)](crate::maths#eq-k4)).
pub fn against_every_step<T: InnerProduct>(points: &[T], index: usize, direction: &T) -> bool {
    let n = points.len();
    let mut any = false;
    for (a, b) in [(index.wrapping_sub(1), index), (index, index + 1)] {
        if a < n && b < n {
            let step = points[b] - points[a];
            if step.norm_squared() > 0.0 {
                any = true;
                if !(direction.dot(&step) < 0.0) {
                    return false;
                }
            }
        }
    }
    any
}

/// The second derivatives of the cubic Hermite piece $p_0, m_0, p_1, m_1$ on $[0, h]$ at
/// its two ends: $(6\delta - 4m_0 - 2m_1)/h$ and $(-6\delta + 2m_0 + 4m_1)/h$ with
/// $\delta = (p_1 - p_0)/h$. Inside a run of [`spline_slopes_with`] the two pieces at a knot
/// give the same value there.
pub fn hermite_curvatures<T: Coefficient>(p0: T, m0: T, p1: T, m1: T, h: f64) -> [T; 2] {
    let delta = (p1 - p0) * (1.0 / h);
    [
        (delta * 6.0 - m0 * 4.0 - m1 * 2.0) * (1.0 / h),
        (delta * -6.0 + m0 * 2.0 + m1 * 4.0) * (1.0 / h),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn knots(spacing: &[f64]) -> Vec<f64> {
        let mut s = vec![0.0];
        for h in spacing {
            s.push(s[s.len() - 1] + h);
        }
        s
    }

    /// The second derivative at knot `i` from the left and from the right.
    fn jumps(p: &[f64], h: &[f64], m: &[f64]) -> Vec<f64> {
        (1..p.len() - 1)
            .map(|i| {
                let left = hermite_curvatures(p[i - 1], m[i - 1], p[i], m[i], h[i - 1])[1];
                let right = hermite_curvatures(p[i], m[i], p[i + 1], m[i + 1], h[i])[0];
                left - right
            })
            .collect()
    }

    #[test]
    fn not_a_knot_is_exact_for_cubics_and_secant_for_lines() {
        let spacing = [0.3, 1.1, 0.5, 0.9, 0.2, 0.7];
        let s = knots(&spacing);
        let f = |x: f64| 2.0 - x + 0.5 * x * x - 0.3 * x * x * x;
        let df = |x: f64| -1.0 + x - 0.9 * x * x;
        let p: Vec<f64> = s.iter().map(|x| f(*x)).collect();
        let m = spline_slopes_with(&p, &spacing, &[], [0.0, 0.0]);
        for (mi, x) in m.iter().zip(&s) {
            assert!((mi - df(*x)).abs() < 1e-12, "{mi} against {}", df(*x));
        }
        // every secant weight reproduces a line exactly
        let line: Vec<f64> = s.iter().map(|x| 3.0 - 2.0 * x).collect();
        for w in [0.0, 0.3, 1.0] {
            let m = spline_slopes_with(&line, &spacing, &[], [w, 1.0 - w]);
            assert!(m.iter().all(|mi| (mi + 2.0).abs() < 1e-13), "{m:?}");
        }
    }

    #[test]
    fn matches_scipy_cubic_spline_with_its_end_conditions() {
        // sin at 0, 0.5, …, 3: SciPy 1.17 `CubicSpline(x, sin(x))(x, 1)`, not-a-knot and
        // clamped with the secant slopes (bc_type=((1, δ₀), (1, δ₅))), as printed
        let p: Vec<f64> = (0..7).map(|i| (0.5 * f64::from(i)).sin()).collect();
        let h = [0.5; 6];
        let nak = spline_slopes_with(&p, &h, &[], [0.0, 0.0]);
        let scipy_nak = [
            1.01032800957569,
            0.8744225648245094,
            0.5408076399736509,
            0.07076356327999547,
            -0.41690324098692144,
            -0.7972876543328968,
            -1.003010654276378,
        ];
        for (a, b) in nak.iter().zip(scipy_nak) {
            assert!((a - b).abs() < 1e-13, "{a} against {b}");
        }
        let secant = spline_slopes_with(&p, &h, &[], [1.0, 1.0]);
        let scipy_clamped = [
            0.958851077208406,
            0.8881025295457583,
            0.5375647134559393,
            0.07005530462959322,
            -0.4108272798676009,
            -0.8208832401597768,
            -0.9147042720881786,
        ];
        for (a, b) in secant.iter().zip(scipy_clamped) {
            assert!((a - b).abs() < 1e-13, "{a} against {b}");
        }
    }

    #[test]
    fn clamps_split_the_spline_and_blends_stay_c2() {
        let spacing = [0.4, 0.7, 0.3, 0.5, 0.6, 0.2, 0.8, 0.5];
        let s = knots(&spacing);
        let p: Vec<f64> = s.iter().map(|x| (1.3 * x).sin() + 0.2 * x * x).collect();
        let mut clamps = vec![None; p.len()];
        clamps[3] = Some(0.25);
        clamps[6] = Some(0.0);
        for w in [[0.0, 0.0], [0.4, 0.9], [1.0, 1.0]] {
            let m = spline_slopes_with(&p, &spacing, &clamps, w);
            assert_eq!(m[3], 0.25);
            assert_eq!(m[6], 0.0);
            for (i, j) in jumps(&p, &spacing, &m).iter().enumerate() {
                let knot = i + 1;
                if knot != 3 && knot != 6 {
                    assert!(j.abs() < 1e-12, "{w:?}: jump {j} at knot {knot}");
                }
            }
            // the run 3..=6 depends only on its own points and clamps
            let mut q = p.clone();
            q[0] += 1.0;
            q[8] -= 2.0;
            let m2 = spline_slopes_with(&q, &spacing, &clamps, w);
            for i in 3..=6 {
                assert!((m[i] - m2[i]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn short_runs() {
        // two points: the secant; three free: the parabola; one interval next to a clamp:
        // the quadratic's slope
        assert_eq!(
            spline_slopes_with(&[1.0, 3.0], &[0.5], &[], [0.0, 0.0]),
            [4.0, 4.0]
        );
        let par = |x: f64| 1.0 + x - 2.0 * x * x;
        let dpar = |x: f64| 1.0 - 4.0 * x;
        let p = [par(0.0), par(0.3), par(1.0)];
        let m = spline_slopes_with(&p, &[0.3, 0.7], &[], [0.0, 0.0]);
        for (mi, x) in m.iter().zip([0.0, 0.3, 1.0]) {
            assert!((mi - dpar(x)).abs() < 1e-13);
        }
        let m = spline_slopes_with(
            &[par(0.0), par(0.5)],
            &[0.5],
            &[None, Some(dpar(0.5))],
            [0.0, 0.0],
        );
        assert!((m[0] - dpar(0.0)).abs() < 1e-13);
        // vectors: each component as a scalar spline
        use nalgebra::Vector3;
        let v: Vec<Vector3<f64>> = (0..6)
            .map(|i| {
                let x = f64::from(i);
                Vector3::new(x * x, -x, x * x * x)
            })
            .collect();
        let m = spline_slopes_with(&v, &[1.0; 5], &[], [0.0, 0.0]);
        for (i, mi) in m.iter().enumerate() {
            let x = i as f64;
            assert!((mi - Vector3::new(2.0 * x, -1.0, 3.0 * x * x)).norm() < 1e-12);
        }
    }
}

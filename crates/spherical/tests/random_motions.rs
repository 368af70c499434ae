//! Random admissible data from seeded smooth motions: the residuals of (1) at t₁, t₂, t₃
//! and rotational G¹ at every junction.

use crate::common;

use common::fit;
use nalgebra::{Matrix4x2, Vector4};
use rational_motion_spherical::{Mode, SphericalSpline};
use rational_motion_testkit::SmoothMotion;

/// Relative residuals of (1) on every segment: value residual over λᵢ|Qᵢ| and derivative
/// residual over |μᵢ| + |λᵢφᵢ||Uᵢ| (the size of the terms being balanced).
fn worst_residuals(spline: &SphericalSpline) -> (f64, f64) {
    let (mut value, mut slope) = (0.0f64, 0.0f64);
    for (k, s) in spline.segments().iter().enumerate() {
        for (i, t) in s.nodes().into_iter().enumerate() {
            let q = spline.rotations()[2 * k + i];
            let u = spline.velocities()[2 * k + i];
            let lam = s.lambda()[i];
            let [v, dv, _] = s.q().eval_with_derivatives(t);
            value = value.max((v - q * lam).norm() / lam);
            let want = q * s.mu()[i] + u * (lam * s.phi()[i]);
            let scale = s.mu()[i].abs() + (lam * s.phi()[i]).abs() * u.norm();
            slope = slope.max((dv - want).norm() / scale);
        }
    }
    (value, slope)
}

/// Admissible splines from seeded smooth motions. Smooth data are not always admissible,
/// however dense: a segment whose positions straddle a sign change of
/// det(Q, Q', Q'', Q''') (the torsion of the curve on S³) violates (6) at any spacing. So
/// the seeds whose data are inadmissible are skipped, and the test insists that at least
/// `min_count` of the first `seeds` remain.
fn admissible_fits(
    seeds: u64,
    min_count: usize,
    spacing: f64,
    positions: usize,
) -> Vec<SphericalSpline> {
    let fits: Vec<_> = (0..seeds)
        .filter_map(|seed| {
            let d = SmoothMotion::new(seed).sample_uniform(-1.0, spacing, positions);
            fit(&d.rotations, &d.velocities, Mode::Strict).ok()
        })
        .collect();
    assert!(
        fits.len() >= min_count,
        "only {} of {seeds} seeds admissible at spacing {spacing}",
        fits.len()
    );
    fits
}

#[test]
fn residuals_of_the_interpolation_conditions() {
    for spacing in [0.15, 0.4, 0.7] {
        for (n, spline) in admissible_fits(40, 12, spacing, 11).iter().enumerate() {
            assert_eq!(spline.segment_count(), 5);
            let (value, slope) = worst_residuals(spline);
            assert!(
                value <= 1e-12,
                "fit {n} h {spacing}: value residual {value:.2e}"
            );
            assert!(
                slope <= 1e-12,
                "fit {n} h {spacing}: slope residual {slope:.2e}"
            );
        }
    }
}

#[test]
fn close_positions_switch_to_double_double_and_stay_accurate() {
    // At 0.03 spacing the existence determinants are ~1e-10 of their column norms: f64
    // would leave residuals near 1e-9; double-double keeps them at rounding level.
    for (n, spline) in admissible_fits(20, 10, 0.03, 7).iter().enumerate() {
        assert!(
            spline
                .segments()
                .iter()
                .all(|s| s.alphas().is_some_and(|a| a.accurate()))
        );
        let (value, slope) = worst_residuals(spline);
        assert!(
            value <= 1e-12 && slope <= 1e-12,
            "fit {n}: {value:.2e} {slope:.2e}"
        );
    }
}

#[test]
fn rotational_g1_at_every_junction() {
    for (seed, spline) in admissible_fits(40, 12, 0.4, 13).iter().enumerate() {
        let segs = spline.segments();
        for k in 0..segs.len() - 1 {
            let [q_left, d_left, _] = segs[k].q().eval_with_derivatives(1.0);
            let [q_right, d_right, _] = segs[k + 1].q().eval_with_derivatives(0.0);
            assert!((q_left - q_right).norm() <= 1e-14, "C⁰ at junction {k}");
            // least squares for q'₋ = a Q + b q'₊
            let m = Matrix4x2::from_columns(&[q_left.coords, d_right.coords]);
            let rhs: Vector4<f64> = d_left.coords;
            let sol = (m.transpose() * m)
                .lu()
                .solve(&(m.transpose() * rhs))
                .unwrap();
            let (a, b) = (sol[0], sol[1]);
            let residual = (m * sol - rhs).norm() / rhs.norm();
            assert!(
                residual <= 1e-12,
                "seed {seed} junction {k}: residual {residual:.2e}"
            );
            assert!(b > 0.0, "seed {seed} junction {k}: b = {b}");
            let expected_b = segs[k].phi()[2] / segs[k + 1].phi()[0];
            assert!(
                (b - expected_b).abs() <= 1e-10 * expected_b,
                "b = φ₃/φ₁' ({b} vs {expected_b}, a = {a})"
            );
        }
    }
}

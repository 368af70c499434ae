//! The source's worked example (maths §10): every α, t₂, λ₂, φ, μ to 1e-10 relative.

use crate::common;

use common::fit;
use rational_motion_spherical::{Mode, SphericalSpline};
use rational_motion_testkit::spec;

fn assert_rel(got: f64, want: f64, what: &str) {
    let rel = ((got - want) / want).abs();
    assert!(
        rel <= 1e-10,
        "{what}: {got} vs the table's {want} (relative {rel:.1e})"
    );
}

fn solve_spec() -> SphericalSpline {
    let d = spec::three_positions();
    fit(&d.rotations, &d.velocities, Mode::Strict).unwrap()
}

#[test]
fn alphas_match_the_reference_table() {
    let spline = solve_spec();
    let a = spline.segments()[0].alphas().unwrap();
    for j in 0..5 {
        assert_rel(a.get(0, j).unwrap(), spec::ALPHA0[j], &format!("α₀{j}"));
        assert_rel(
            a.get(1, j + 1).unwrap(),
            spec::ALPHA1[j],
            &format!("α₁{}", j + 1),
        );
    }
    assert_eq!(a.get(0, 5), None);
    assert_eq!(a.get(1, 0), None);
    // α₀₀ = α₁₅ = det(Q₁, Q₂, Q₃, U₂): two different column sets, one determinant
    assert!((a.get(0, 0).unwrap() - a.get(1, 5).unwrap()).abs() < 1e-16);
    // well separated data take the fast path
    assert!(!a.accurate());
}

#[test]
fn closed_form_matches_the_reference_table() {
    let spline = solve_spec();
    let s = &spline.segments()[0];
    assert_rel(s.t2(), spec::T2, "t₂");
    assert_rel(s.lambda2(), spec::LAMBDA2, "λ₂");
    for i in 0..3 {
        assert_rel(s.phi()[i], spec::PHI[i], &format!("φ{}", i + 1));
        assert_rel(s.mu()[i], spec::MU[i], &format!("μ{}", i + 1));
    }
    assert!(s.admissibility().unwrap().is_admissible());
    assert!(s.is_closed_form());
    assert!(spline.is_admissible());
    assert!(
        common::keys(
            &spec::three_positions().rotations,
            &spec::three_positions().velocities
        )
        .unwrap()
        .flipped()
        .is_empty()
    );
}

#[test]
fn the_cubic_meets_all_six_conditions() {
    let d = spec::three_positions();
    let spline = solve_spec();
    let s = &spline.segments()[0];
    for (i, t) in s.nodes().into_iter().enumerate() {
        let [v, dv, _] = s.q().eval_with_derivatives(t);
        let lam = s.lambda()[i];
        assert!((v - d.rotations[i] * lam).norm() <= 1e-14);
        let want = d.rotations[i] * s.mu()[i] + d.velocities[i] * (lam * s.phi()[i]);
        assert!((dv - want).norm() <= 1e-14 * want.norm().max(1.0));
    }
}

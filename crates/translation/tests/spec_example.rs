//! The worked example at δ = ½ (maths §10): β and energies of the four methods against the
//! reference table, and an independent brute-force check of the degree-6 energy.

use crate::common;

use common::{fit_samples, rel};
use rational_motion_poly::GaussLegendre;
use rational_motion_testkit::spec;
use rational_motion_translation::{Coupling, Method};

fn run(method: Method) -> rational_motion_translation::TranslationalSegment {
    let (_, t) = fit_samples(&spec::three_positions(), method, 0.5);
    t.segments[0]
}

fn assert_close(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        rel(got, want) <= tol,
        "{what}: {got} vs {want} (relative {:.1e})",
        rel(got, want)
    );
}

#[test]
fn fixed_beta_energy() {
    let s = run(Method::FixedBeta(None));
    assert_eq!(s.beta, [1.0, 1.0, 1.0]);
    assert_close(s.energy.total, spec::ENERGY_FIXED, 1e-8, "E (a)");
}

#[test]
fn degree4_beta_and_energy() {
    let s = run(Method::Degree4);
    for i in 0..3 {
        assert_close(s.beta[i], spec::BETA_DEG4[i], 1e-8, "β (b)");
    }
    assert_close(s.energy.total, spec::ENERGY_DEG4, 1e-8, "E (b)");
}

#[test]
fn degree5_beta_and_energy() {
    let s = run(Method::Degree5(Coupling::Local));
    for i in 0..3 {
        assert_close(s.beta[i], spec::BETA_DEG5[i], 1e-8, "β (c)");
        assert_close(
            s.beta[i],
            spec::independent::BETA_DEG5[i],
            1e-11,
            "β (c), 16 digits",
        );
    }
    assert_close(s.energy.total, spec::ENERGY_DEG5, 1e-8, "E (c)");
    assert!(s.energy.error < 1e-9 * s.energy.total);
    assert!(s.quadrature_error > 0.0 && s.quadrature_error < 1e-6);
}

#[test]
fn degree6_beta_e_and_energy() {
    let s = run(Method::Degree6(Coupling::Local));
    let e = s.e.unwrap();
    for i in 0..3 {
        assert_close(s.beta[i], spec::BETA_DEG6[i], 1e-8, "β (d)");
        assert_close(e[i], spec::E_DEG6[i], 1e-8, "e (d)");
        assert_close(
            e[i],
            spec::independent::E_DEG6[i],
            1e-10,
            "e (d), 16 digits",
        );
    }
    assert_close(s.energy.total, spec::ENERGY_DEG6, 1e-8, "E (d)");
    // the source's 433.09 is not it
    assert!((s.energy.total - spec::SOURCE_ENERGY_DEG6).abs() > 10.0);
}

#[test]
fn degree6_energy_by_brute_force_gauss_legendre() {
    // The explicit degree-6 curve c = w/r, integrated with a 64-point Gauss–Legendre rule
    // on 64 equal pieces (4096 nodes): no adaptivity, no error estimate, no shared code
    // with the energy evaluator beyond polynomial evaluation.
    let (sph, t) = fit_samples(
        &spec::three_positions(),
        Method::Degree6(Coupling::Local),
        0.5,
    );
    let w = t.segments[0].w;
    let r = sph.segments()[0].r();
    assert_eq!(w.degree(), Some(6));
    let gl = GaussLegendre::new(64).unwrap();
    let derivs = |x: f64| {
        let [w0, w1, w2] = w.eval_with_derivatives(x);
        let [r0, r1, r2] = r.eval_with_derivatives(x);
        // c' = (w' r − w r')/r², c'' = (w'' r² − 2 w' r' r − w r'' r + 2 w r'²)/r³
        let c1 = (w1 * r0 - w0 * r1) / (r0 * r0);
        let c2 = (w2 * r0 * r0 - w1 * (2.0 * r1 * r0) - w0 * (r2 * r0) + w0 * (2.0 * r1 * r1))
            / (r0 * r0 * r0);
        (c1.norm_squared(), c2.norm_squared())
    };
    let e1 = gl.integrate_composite(0.0, 1.0, 64, |x| derivs(x).0);
    let e2 = gl.integrate_composite(0.0, 1.0, 64, |x| derivs(x).1);
    let brute = 0.5 * e1 + 0.5 * e2;
    assert_close(brute, spec::ENERGY_DEG6, 1e-10, "brute-force E (d)");
    assert_close(
        brute,
        t.segments[0].energy.total,
        1e-12,
        "brute force vs adaptive",
    );
}

#[test]
fn the_energies_are_ordered_as_the_families_are_nested() {
    let e = [
        Method::FixedBeta(None),
        Method::Degree4,
        Method::Degree5(Coupling::Local),
        Method::Degree6(Coupling::Local),
    ]
    .map(|m| run(m).energy.total);
    // degree 4 ⊂ degree 5 ⊂ degree 6; (c) and (d) minimise over their families
    assert!(e[3] < e[2] && e[2] < e[1] && e[2] < e[0], "{e:?}");
    for (got, want) in e.iter().zip(spec::independent::ENERGIES) {
        assert_close(*got, want, 1e-11, "energy vs the independent computation");
    }
}

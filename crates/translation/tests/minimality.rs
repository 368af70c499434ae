//! The minimisers minimise: random perturbations never lower E, and the gradient at the
//! solution vanishes (central differences).

use crate::common;

use common::{admissible_samples, fit_samples, segment_input, settings};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rational_motion_spherical::SphericalSpline;
use rational_motion_testkit::{Samples, spec};
use rational_motion_translation::{
    Coupling, Method, SegmentMethod, TranslationalPart, solve_segment,
};

const DELTA: f64 = 0.5;

/// The energy of segment k's member of the degree-5 (e = None) or degree-6 family.
fn energy_at(
    s: &SphericalSpline,
    d: &Samples,
    k: usize,
    beta: [f64; 3],
    e: Option<[f64; 3]>,
) -> f64 {
    let method = match e {
        None => SegmentMethod::FixedBeta(beta),
        Some(e) => SegmentMethod::Sextic { beta, e },
    };
    solve_segment(&segment_input(s, d, k), method, &settings(DELTA))
        .unwrap()
        .energy
        .total
}

/// The unknowns of a fit: β per position, then e per segment (degree 6).
fn unknowns(t: &TranslationalPart) -> Vec<f64> {
    let mut x: Vec<f64> = t
        .segments
        .iter()
        .flat_map(|s| [s.beta[0], s.beta[1]])
        .collect();
    x.push(t.segments.last().unwrap().beta[2]);
    for s in &t.segments {
        if let Some(e) = s.e {
            x.extend(e.iter());
        }
    }
    x
}

/// The total energy at unknowns x, with β shared per position.
fn total_at(s: &SphericalSpline, d: &Samples, x: &[f64], sextic: bool) -> f64 {
    let n = s.segment_count();
    let nb = 2 * n + 1;
    (0..n)
        .map(|k| {
            let beta = [x[2 * k], x[2 * k + 1], x[2 * k + 2]];
            let e = sextic.then(|| [x[nb + 3 * k], x[nb + 3 * k + 1], x[nb + 3 * k + 2]]);
            energy_at(s, d, k, beta, e)
        })
        .sum()
}

fn check_minimum(s: &SphericalSpline, d: &Samples, x: &[f64], sextic: bool, rng: &mut StdRng) {
    let e0 = total_at(s, d, x, sextic);
    // random directions: E(x + εv) − E(x) = ε² vᵀKv > 0 (a quadratic with a minimum at x)
    for _ in 0..8 {
        let v: Vec<f64> = x.iter().map(|_| rng.random_range(-1.0..1.0)).collect();
        for eps in [1e-2, 1e-3] {
            let xp: Vec<f64> = x.iter().zip(&v).map(|(a, b)| a + eps * b).collect();
            let xm: Vec<f64> = x.iter().zip(&v).map(|(a, b)| a - eps * b).collect();
            let (ep, em) = (total_at(s, d, &xp, sextic), total_at(s, d, &xm, sextic));
            assert!(
                ep > e0 && em > e0,
                "perturbation lowered E: {e0} → {ep}, {em} (ε = {eps})"
            );
            // the gradient along v is ~0: (E₊ − E₋)/2ε vs the curvature (E₊ + E₋ − 2E)/ε²
            let slope = (ep - em) / (2.0 * eps);
            let curvature = (ep + em - 2.0 * e0) / (eps * eps);
            assert!(
                slope.abs() <= 1e-6 * curvature.max(e0),
                "gradient {slope:e}, curvature {curvature:e}"
            );
        }
    }
}

#[test]
fn local_degree5_and_degree6_are_minima() {
    let mut rng = StdRng::seed_from_u64(40);
    let mut cases = admissible_samples(20, 4, 0.4, 3);
    cases.push(spec::three_positions());
    for d in &cases {
        for (method, sextic) in [
            (Method::Degree5(Coupling::Local), false),
            (Method::Degree6(Coupling::Local), true),
        ] {
            let (s, t) = fit_samples(d, method, DELTA);
            check_minimum(&s, d, &unknowns(&t), sextic, &mut rng);
        }
    }
}

#[test]
fn coupled_fits_minimise_the_total_energy() {
    let mut rng = StdRng::seed_from_u64(41);
    let mut cases = admissible_samples(20, 3, 0.4, 7);
    cases.push(spec::five_positions());
    for d in &cases {
        for (method, sextic) in [
            (Method::Degree5(Coupling::Coupled), false),
            (Method::Degree6(Coupling::Coupled), true),
        ] {
            let (s, t) = fit_samples(d, method, DELTA);
            check_minimum(&s, d, &unknowns(&t), sextic, &mut rng);
        }
    }
}

#[test]
fn coupling_costs_energy_and_local_degree6_never_exceeds_degree5() {
    for d in admissible_samples(20, 4, 0.4, 7) {
        let e = |m| fit_samples(&d, m, DELTA).1.total_energy().unwrap().total;
        let (l5, c5) = (
            e(Method::Degree5(Coupling::Local)),
            e(Method::Degree5(Coupling::Coupled)),
        );
        let (l6, c6) = (
            e(Method::Degree6(Coupling::Local)),
            e(Method::Degree6(Coupling::Coupled)),
        );
        assert!(l5 <= c5 * (1.0 + 1e-12) && l6 <= c6 * (1.0 + 1e-12));
        assert!(l6 <= l5 * (1.0 + 1e-12) && c6 <= c5 * (1.0 + 1e-12));
    }
}

//! c(tᵢ) = Cᵢ and c'(tᵢ) = φᵢβᵢdᵢ to 1e-12 relative on random admissible data, every
//! method, local and coupled.

use crate::common;

use common::{admissible_samples, centre, fit_samples};
use rational_motion_poly::Poly;
use rational_motion_translation::{Coupling, Method};

/// The rounding floor of c' = (w' − c r')/r evaluated from f64 monomial coefficients at
/// t: merely storing the coefficients rounds w'(t) by up to ε Σ k|w_k| tⁿ⁻¹ (and r'
/// likewise), which dominates when the cubic q swings far from its end values and the
/// coefficients grow (here up to ~300 for values ~3).
fn derivative_floor(w: &rational_motion_poly::Poly3<7>, r: &Poly<7>, c: f64, t: f64) -> f64 {
    let tk = |k: usize| {
        if k == 0 {
            0.0
        } else {
            k as f64 * t.powi(k as i32 - 1)
        }
    };
    let sw: f64 = w
        .coeffs
        .iter()
        .enumerate()
        .map(|(k, a)| tk(k) * a.norm())
        .sum();
    let sr: f64 = r
        .coeffs
        .iter()
        .enumerate()
        .map(|(k, a)| tk(k) * a.abs())
        .sum();
    4.0 * f64::EPSILON * (sw + c * sr) / r.eval(t)
}

#[test]
fn every_method_interpolates_centres_and_tangents() {
    let cases = [
        Method::FixedBeta(None),
        Method::Degree4,
        Method::Degree5(Coupling::Local),
        Method::Degree6(Coupling::Local),
        Method::Degree5(Coupling::Coupled),
        Method::Degree6(Coupling::Coupled),
    ];
    let samples = admissible_samples(30, 10, 0.4, 9);
    for d in &samples {
        for method in &cases {
            for delta in [0.0, 0.5, 1.0] {
                let (s, t) = fit_samples(d, method.clone(), delta);
                let scale = d.centers.iter().map(|c| c.norm()).fold(1.0, f64::max);
                for (k, seg) in s.segments().iter().enumerate() {
                    for (i, at) in seg.nodes().into_iter().enumerate() {
                        let p = 2 * k + i;
                        let (c, dc) = centre(&s, &t, k, at);
                        let want = d.tangents[p] * (seg.phi()[i] * t.segments[k].beta[i]);
                        let e0 = (c - d.centers[p]).norm() / scale;
                        let r = seg.r();
                        let floor = derivative_floor(&t.segments[k].w, &r, c.norm(), at);
                        let e1 = (dc - want).norm();
                        assert!(
                            e0 <= 1e-12,
                            "{method} δ={delta} position {p}: c error {e0:.1e}"
                        );
                        assert!(
                            e1 <= 1e-12 * want.norm() + floor,
                            "{method} δ={delta} position {p}: c' error {:.1e} relative (floor {:.1e})",
                            e1 / want.norm(),
                            floor / want.norm()
                        );
                        // the floor itself stays small (measured worst 8e-12 of |c'| on these
                        // data, where c' ≈ 0.4 is the difference of w' ≈ c r' ≈ 50)
                        assert!(
                            floor <= 2e-11 * want.norm(),
                            "floor {:.1e}",
                            floor / want.norm()
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn any_number_of_segments() {
    let d = &admissible_samples(30, 3, 0.3, 3)[0];
    let (_, t) = fit_samples(d, Method::Degree6(Coupling::Coupled), 0.5);
    assert_eq!(t.segments.len(), 1);
    let d = &admissible_samples(30, 3, 0.3, 41)[0];
    for m in [
        Method::Degree5(Coupling::Coupled),
        Method::Degree6(Coupling::Coupled),
    ] {
        let (_, t) = fit_samples(d, m, 0.5);
        assert_eq!(t.segments.len(), 20);
        for k in 0..19 {
            assert_eq!(
                t.segments[k].beta[2],
                t.segments[k + 1].beta[0],
                "shared β at junction {k}"
            );
        }
    }
}

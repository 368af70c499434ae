//! `ratmotion demo`: the source's worked example, every method at one energy weight.

use rational_motion::{
    Coupling, Error, FitOptions, Frame, HermiteData, Method, Position, SegmentDiagnostics, fit,
};
use rational_motion_testkit::spec;
use serde::Serialize;

/// The worked example's positions at the parameters `s`, with velocity quaternions
/// $U = \tilde q'(s)$ and tangents $\tilde c'(s)$.
pub fn positions(s: &[f64]) -> Vec<Position> {
    s.iter()
        .map(|s| {
            let (q, u) = spec::rotation(*s);
            let (c, dc) = spec::center(*s);
            Position::from_quaternion(c, q)
                .with_velocity_quaternion(u)
                .with_tangent(dc)
        })
        .collect()
}

/// The spherical part of the demo.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DemoSpherical {
    /// $t_2$.
    pub t2: f64,
    /// $\lambda_2$.
    pub lambda2: f64,
    /// $\varphi_1, \varphi_2, \varphi_3$.
    pub phi: [f64; 3],
    /// $\mu_1, \mu_2, \mu_3$.
    pub mu: [f64; 3],
    /// Whether the admissibility conditions (6) hold.
    pub admissible: bool,
}

/// One method's result in the demo.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DemoMethod {
    /// The tangent lengths β.
    pub beta: [f64; 3],
    /// $e = w''(t_2)$ (degree 6 only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub e: Option<[f64; 3]>,
    /// The energy $E$ at the demo's δ.
    pub energy: f64,
}

/// The four methods of the demo.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DemoMethods {
    /// (a), β = (1, 1, 1).
    pub fixed: DemoMethod,
    /// (b), β from (9).
    pub deg4: DemoMethod,
    /// (c), β minimising the energy, (10).
    pub deg5: DemoMethod,
    /// (d), β and e minimising the energy, (11).
    pub deg6: DemoMethod,
}

/// The worked example at one δ: the spherical unknowns and each method's β and energy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DemoReport {
    /// The energy weight.
    pub delta: f64,
    /// The spherical part.
    pub spherical: DemoSpherical,
    /// The methods.
    pub methods: DemoMethods,
}

/// Fits the single-segment worked example ($s = 0, 1, 2$) with every method at weight
/// `delta`.
///
/// # Errors
/// [`Error::TranslationalPart`] for δ outside [0, 1]; nothing else fails on this data.
pub fn demo(delta: f64) -> Result<DemoReport, Error> {
    let data = HermiteData::new(&positions(&[0.0, 1.0, 2.0]))?;
    let run = |method| -> Result<SegmentDiagnostics, Error> {
        let m = fit(
            &data,
            // the source's values are defined in its frame
            &FitOptions::DEFAULT
                .with_method(method)
                .with_delta(delta)
                .with_frame(Frame::Given),
        )?;
        // one segment: the three positions
        Ok(m.diagnostics()[0])
    };
    let fixed = run(Method::FixedBeta(None))?;
    let deg4 = run(Method::Degree4)?;
    let deg5 = run(Method::Degree5(Coupling::Local))?;
    let deg6 = run(Method::Degree6(Coupling::Local))?;
    let result = |d: SegmentDiagnostics| DemoMethod {
        beta: d.beta,
        e: d.e.map(Into::into),
        energy: d.energy.total,
    };
    Ok(DemoReport {
        delta,
        spherical: DemoSpherical {
            t2: deg5.t2,
            lambda2: deg5.lambda2,
            phi: deg5.phi,
            mu: deg5.mu,
            admissible: deg5.admissible,
        },
        methods: DemoMethods {
            fixed: result(fixed),
            deg4: result(deg4),
            deg5: result(deg5),
            deg6: result(deg6),
        },
    })
}

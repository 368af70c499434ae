//! The SPEC §6 reference example, built in: its data and the report of `ratmotion demo`.

mod curves;

pub use curves::{center, normalize_with_derivative, q_raw, rotation};

use crate::{Error, FitOptions, HermiteData, Position, SegmentDiagnostics, fit};
use rational_motion_translation::Method;

/// The example's positions at the parameters `s`, with velocity quaternions
/// $U = \tilde q'(s)$ and tangents $\tilde c'(s)$.
pub fn positions(s: &[f64]) -> Vec<Position> {
    s.iter()
        .map(|s| {
            let (q, u) = rotation(*s);
            let (c, dc) = center(*s);
            Position::from_quaternion(c, q)
                .with_velocity_quaternion(u)
                .with_tangent(dc)
        })
        .collect()
}

/// The single-segment example, $s = 0, 1, 2$.
pub fn three_positions() -> Vec<Position> {
    positions(&[0.0, 1.0, 2.0])
}

/// The two-segment example, $s = 0, \tfrac12, 1, \tfrac32, 2$.
pub fn five_positions() -> Vec<Position> {
    positions(&[0.0, 0.5, 1.0, 1.5, 2.0])
}

/// The spherical part of the demo.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DemoSpherical {
    /// $t_2$.
    pub t2: f64,
    /// $\lambda_2$.
    pub lambda2: f64,
    /// $\varphi_1, \varphi_2, \varphi_3$.
    pub phi: [f64; 3],
    /// $\mu_1, \mu_2, \mu_3$.
    pub mu: [f64; 3],
    /// Whether (6) holds.
    pub admissible: bool,
}

/// One method's result in the demo.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DemoMethod {
    /// β.
    pub beta: [f64; 3],
    /// $e = w''(t_2)$ (degree 6 only).
    #[cfg_attr(
        feature = "serde",
        serde(skip_serializing_if = "Option::is_none", default)
    )]
    pub e: Option<[f64; 3]>,
    /// The energy $E$ at the demo's δ.
    pub energy: f64,
}

/// The four methods of the demo.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DemoMethods {
    /// (a), β = (1, 1, 1).
    pub fixed: DemoMethod,
    /// (b).
    pub deg4: DemoMethod,
    /// (c).
    pub deg5: DemoMethod,
    /// (d).
    pub deg6: DemoMethod,
}

/// The SPEC §6 example at one δ: the spherical unknowns and each method's β and energy.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DemoReport {
    /// The energy weight.
    pub delta: f64,
    /// The spherical part.
    pub spherical: DemoSpherical,
    /// The methods.
    pub methods: DemoMethods,
}

/// Fits the single-segment SPEC §6 example with every method at weight `delta`.
///
/// # Errors
/// [`Error::Translation`] for δ outside [0, 1]; nothing else fails on this data.
pub fn demo(delta: f64) -> Result<DemoReport, Error> {
    let data = HermiteData::new(&three_positions())?;
    let run = |method| -> Result<SegmentDiagnostics, Error> {
        let m = fit(
            &data,
            method,
            &FitOptions {
                delta,
                ..Default::default()
            },
        )?;
        m.diagnostics()
            .first()
            .copied()
            .ok_or(Error::PositionCount { count: data.len() })
    };
    let [fixed, deg4, deg5, deg6] = [
        Method::Fixed,
        Method::Degree4,
        Method::Degree5,
        Method::Degree6,
    ]
    .map(run);
    let deg5 = deg5?;
    let result = |d: SegmentDiagnostics| DemoMethod {
        beta: d.beta,
        e: d.e,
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
            fixed: result(fixed?),
            deg4: result(deg4?),
            deg5: result(deg5),
            deg6: result(deg6?),
        },
    })
}

//! Fitting a rational motion to Hermite data.

use crate::{Error, HermiteData, MotionSegment, RationalMotion, SegmentDiagnostics};
use rational_motion_spherical::{Mode, SphericalSpline};
use rational_motion_translation::{Coupling, Method, QUADRATURE_TOLERANCE, TranslationOptions};

/// Options of [`fit`] besides the method.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FitOptions {
    /// The weight δ ∈ [0, 1] of the stretch energy, $E = \delta E_1 + (1-\delta) E_2$
    /// (default ½).
    pub delta: f64,
    /// Local or coupled tangent lengths (default local; coupled needs degree 5 or 6 and
    /// makes every body point's path G¹).
    pub coupling: Coupling,
    /// For [`Method::Fixed`]: one β > 0 per position (default: all 1).
    pub beta: Option<Vec<f64>>,
    /// Refuse inadmissible spherical data (SPEC (6)) and any β ≤ 0 (a reversed tangent)
    /// instead of reporting them (default false).
    pub strict: bool,
    /// Relative tolerance of the energy integrals (default 1e-12).
    pub tolerance: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            delta: 0.5,
            coupling: Coupling::Local,
            beta: None,
            strict: false,
            tolerance: QUADRATURE_TOLERANCE,
        }
    }
}

/// How a motion was made: everything needed to reproduce it from its data.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FitInfo {
    /// The translational method.
    pub method: Method,
    /// The coupling actually used.
    pub coupling: Coupling,
    /// The energy weight δ.
    pub delta: f64,
    /// Positions whose quaternion sign was flipped by alignment.
    pub flipped: Vec<usize>,
    /// Whether velocities were estimated (pose-only rotations).
    pub estimated_velocities: bool,
    /// Whether tangents were estimated (pose-only centres).
    pub estimated_tangents: bool,
}

/// Fits the rational spline motion of degree six to `data` with the translational
/// `method` (SPEC §4 for the rotation, §5 for the centre).
///
/// # Errors
/// [`Error::Spherical`] (vanishing determinants, $t_2 \notin (0,1)$, $\lambda_2 \le 0$,
/// inadmissible data in strict mode) and [`Error::Translation`] (singular systems,
/// bad options, β ≤ 0 of degree 4 in strict mode).
pub fn fit(
    data: &HermiteData,
    method: Method,
    options: &FitOptions,
) -> Result<RationalMotion, Error> {
    let mode = if options.strict {
        Mode::Strict
    } else {
        Mode::Lenient
    };
    let spline = SphericalSpline::fit(data.rotations(), data.velocities(), mode)?;
    let translation = rational_motion_translation::fit(
        &spline,
        data.centers(),
        data.tangents(),
        &TranslationOptions {
            method,
            coupling: options.coupling,
            delta: options.delta,
            beta: options.beta.clone(),
            strict: options.strict,
            tolerance: options.tolerance,
        },
    )?;
    let mut segments = Vec::with_capacity(spline.segment_count());
    let mut diagnostics = Vec::with_capacity(spline.segment_count());
    for (sph, tr) in spline.segments().iter().zip(&translation.segments) {
        segments.push(MotionSegment {
            q: sph.q,
            w: tr.w,
            r: sph.r(),
        });
        diagnostics.push(SegmentDiagnostics::new(sph, tr));
    }
    // Sign alignment happened in HermiteData; the spline saw aligned data and flips none.
    let flipped = data.flipped().to_vec();
    Ok(RationalMotion::from_parts(
        segments,
        diagnostics,
        FitInfo {
            method,
            coupling: translation.coupling,
            delta: options.delta,
            flipped,
            estimated_velocities: data.estimated_velocities(),
            estimated_tangents: data.estimated_tangents(),
        },
    ))
}

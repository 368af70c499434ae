//! Fitting a rational motion to validated data.

use crate::{Error, FitOptions, HermiteData, MotionSegment, RationalMotion, SegmentDiagnostics};
use rational_motion_spherical::{Spacing, SphericalSpline, VelocitySource};
use rational_motion_translation::{Frame, Method};

/// How a motion was made: everything needed to reproduce it from its data.
#[derive(Debug, Clone, PartialEq)]
pub struct FitInfo {
    /// The translational method, with the β it used for [`Method::FixedBeta`] (one per
    /// position) and its coupling.
    pub method: Method,
    /// The energy weight δ.
    pub delta: f64,
    /// The frame the segments were fitted in.
    pub frame: Frame,
    /// Positions whose quaternion sign was flipped by alignment.
    pub flipped: Vec<usize>,
    /// Whether some velocities were not given (estimated or chosen; see each segment's
    /// [`SegmentDiagnostics::velocity_sources`]).
    pub estimated_velocities: bool,
    /// Whether tangents were estimated (pose-only centres).
    pub estimated_tangents: bool,
}

/// Fits the rational spline motion of degree six to `data`: the spherical part
/// ([maths §4](crate::maths#spherical-part)), then the translational part by the method of
/// `options` ([maths §5](crate::maths#translational-part)).
///
/// # Errors
/// [`Error::Spherical`] (vanishing determinants, $t_2 \notin (0,1)$, $\lambda_2 \le 0$,
/// inadmissible data in strict mode) and [`Error::TranslationalPart`] (bad options, singular
/// systems, β ≤ 0 in strict mode), each naming the segment or position.
pub fn fit(data: &HermiteData, options: &FitOptions) -> Result<RationalMotion, Error> {
    let spline = SphericalSpline::fit_with(data.rotations(), &spacing(data), options.mode)?;
    let translation = rational_motion_translation::fit(&spline, data.centres(), options)?;
    let mut segments = Vec::with_capacity(spline.segment_count());
    let mut diagnostics = Vec::with_capacity(spline.segment_count());
    let sources = spline.sources();
    for (k, (sph, tr)) in spline
        .segments()
        .iter()
        .zip(&translation.segments)
        .enumerate()
    {
        segments.push(MotionSegment::new(*sph.q(), tr.w));
        let s = [sources[2 * k], sources[2 * k + 1], sources[2 * k + 2]];
        diagnostics.push(SegmentDiagnostics::new(sph, s, tr));
    }
    // the β of the fixed method, one per position, so that the record is complete
    let method = match translation.method {
        Method::FixedBeta(_) => Method::FixedBeta(Some(
            diagnostics
                .iter()
                .flat_map(|d| [d.beta[0], d.beta[1]])
                .chain(diagnostics.last().map(|d| d.beta[2]))
                .collect(),
        )),
        other => other,
    };
    Ok(RationalMotion::from_parts(
        segments,
        diagnostics,
        FitInfo {
            method,
            delta: translation.delta,
            frame: options.frame,
            flipped: data.rotations().flipped().to_vec(),
            estimated_velocities: sources.iter().any(|s| *s != VelocitySource::Given),
            estimated_tangents: data.centres().estimated(),
        },
    ))
}

/// The interval sizes of the spherical part's minimal-energy segments: rotation angles, with
/// the centre's steps where the rotation barely moves ([`Spacing`]).
fn spacing(data: &HermiteData) -> Spacing {
    Spacing::of_motion(data.rotations().rotations(), data.centres().centres())
}

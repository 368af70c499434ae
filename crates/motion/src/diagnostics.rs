//! Per-segment and per-junction diagnostics.

use nalgebra::{Point3, Quaternion, Vector3};
use rational_motion_quat::QuatPoly;
use rational_motion_spherical::{KnotSource, SphericalSegment, VelocitySource};
use rational_motion_translation::{Energy, TangentSource, TranslationalSegment};

/// What the key layout's fit found ([maths §12](crate::maths#key-spline)): one record for
/// the whole motion, since its segments share one spline.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct KeyDiagnostics {
    /// Where each position's rotational velocity comes from: given, a rest (given as zero,
    /// or next to a repeated rotation), or estimated (the spline's own slope).
    pub rotation_sources: Vec<VelocitySource>,
    /// Where each position's centre velocity comes from: given (a linear velocity or a
    /// tangent), a rest, or estimated.
    pub center_sources: Vec<TangentSource>,
    /// The secant weights $w$ of the rotation's first and last end conditions (0:
    /// not-a-knot, 1: the secant; [maths (K3)](crate::maths#eq-k3)).
    pub secant_weights: [f64; 2],
    /// Where the knots come from: the times, or the step sizes with the body size.
    pub knots: KnotSource,
    /// Whether timing glitches ([maths (K6)](crate::maths#eq-k6)) clamped some estimated
    /// slopes: then the slopes do not follow from the sources' clamps alone, and the motion
    /// file writes every node whole (version 4; version 5 otherwise). For a motion read from
    /// a version 4 file: whether its slopes do not follow from the clamps; from version 3
    /// (segments, no nodes): `false`.
    pub glitch_clamped: bool,
}

/// What the construction found on one segment.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SegmentDiagnostics {
    /// The parameter of the middle position, [(3)](crate::maths#eq-3).
    pub t2: f64,
    /// The scale of the middle quaternion, [(4)](crate::maths#eq-4).
    pub lambda2: f64,
    /// The speed factors φ of the rotation data, [(4)](crate::maths#eq-4).
    pub phi: [f64; 3],
    /// The components μ along the rotations, [(5)](crate::maths#eq-5).
    pub mu: [f64; 3],
    /// The tangent lengths β: $c'(t_i) = \varphi_i\beta_i d_i$ ([(2)](crate::maths#eq-2)).
    pub beta: [f64; 3],
    /// $e = w''(t_2)$ for the degree-6 method.
    pub e: Option<Vector3<f64>>,
    /// The energy [(8)](crate::maths#eq-8).
    pub energy: Energy,
    /// Whether the rotation is the closed form's [(3)–(5)](crate::maths#eq-3) (otherwise
    /// the minimal-energy construction's, [maths §4b](crate::maths#spherical-energy)).
    pub closed_form: bool,
    /// The velocity quaternions of the cubic at the segment's three positions, read from
    /// it through [(1)](crate::maths#eq-1): $U_i = (q'(t_i) - \mu_i Q_i)/(\lambda_i\varphi_i)$
    /// with $Q_i = q(t_i)/\lambda_i$ (zero at a rest). Given velocities are met to rounding.
    pub velocities: [Quaternion<f64>; 3],
    /// Where they come from: given, estimated, chosen, or a rest.
    pub velocity_sources: [VelocitySource; 3],
    /// The margins of the five conditions of [(6)](crate::maths#eq-6), positive when they
    /// hold (closed-form segments only).
    pub admissibility_margins: Option<[f64; 5]>,
    /// Whether the segment is admissible ((6) for the closed form; the minimal-energy
    /// construction makes only admissible segments).
    pub admissible: bool,
    /// Which β are ≤ 0 where the centre moves (its direction reverses there: not G¹).
    pub nonpositive_beta: [bool; 3],
    /// Where the centre rests: no tangent was given and the centre does not move next to
    /// the position (or reverses there), or a zero tangent was given. β is 0 there.
    pub center_rests: [bool; 3],
    /// The error estimate of the energy-system integrals.
    pub quadrature_error: f64,
    /// The reciprocal condition estimate of the translational system.
    pub rcond: f64,
    /// Whether the α's needed double-double arithmetic (close positions).
    pub accurate_determinants: bool,
}

impl SegmentDiagnostics {
    pub(crate) fn new(
        s: &SphericalSegment,
        sources: [VelocitySource; 3],
        t: &TranslationalSegment,
    ) -> Self {
        Self {
            t2: s.t2(),
            lambda2: s.lambda2(),
            phi: s.phi(),
            mu: s.mu(),
            beta: t.beta,
            e: t.e,
            energy: t.energy,
            closed_form: s.is_closed_form(),
            velocities: cubic_velocities(s.q(), s.t2(), s.lambda2(), s.mu(), s.phi()),
            velocity_sources: sources,
            admissibility_margins: s.admissibility().map(|a| a.margins()),
            admissible: s.is_admissible(),
            nonpositive_beta: t.nonpositive_beta(),
            center_rests: t.rests,
            quadrature_error: t.quadrature_error,
            rcond: t.rcond,
            accurate_determinants: s.alphas().is_some_and(|a| a.accurate()),
        }
    }
}

/// The velocity quaternions of a segment's cubic at $t = 0, t_2, 1$ through (1) (zero where
/// $\lambda_i\varphi_i = 0$): the one formula for fits and for motion files, so that a
/// motion file reads back exactly what was written.
pub(crate) fn cubic_velocities(
    q: &QuatPoly<4>,
    t2: f64,
    lambda2: f64,
    mu: [f64; 3],
    phi: [f64; 3],
) -> [Quaternion<f64>; 3] {
    let lambda = [1.0, lambda2, 1.0];
    let mut out = [Quaternion::new(0.0, 0.0, 0.0, 0.0); 3];
    for (i, t) in [0.0, t2, 1.0].into_iter().enumerate() {
        let [v, dv, _] = q.eval_with_derivatives(t);
        let scale = lambda[i] * phi[i];
        if scale != 0.0 {
            out[i] = (dv - v * (mu[i] / lambda[i])) / scale;
        }
    }
    out
}

/// G¹ diagnostics at one junction, from the two segments' one-sided derivatives
/// ([maths §2](crate::maths#junction-test)). With the `serde` feature it serialises as a
/// report (the body point as `[x, y, z]`); it is not part of any file format.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub struct JunctionDiagnostics {
    /// The position at the junction: $k + 1$ between segments $k$ and $k + 1$ in the key
    /// layout, $2k + 2$ in the triple layout. Between two pieces of an interval cut into
    /// pieces ([`crate::KeyNodes::pieces`]), where no position is, the position that ends the
    /// interval (the junction's `u` is then below that position's).
    pub position: usize,
    /// The global parameter of the junction.
    pub u: f64,
    /// Angle between the two sides' rotations (0 up to rounding).
    pub rotation_gap: f64,
    /// Relative residual of $q'_- = a\,Q + b\,q'_+$ (rotational G¹; 0 up to rounding).
    pub rotation_g1_residual: f64,
    /// The ratio $b$ of the parametrisation speeds, $\varphi_3^{(k)}/\varphi_1^{(k+1)}$ (> 0);
    /// `None` where the rotation rests (no ratio is defined there; the JSON report then
    /// leaves it out, as it writes no `null`).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub speed_ratio: Option<f64>,
    /// Distance between the two sides' centres.
    pub center_gap: f64,
    /// A bound on the rounding of that distance: the two sides' centre roundings
    /// ([`MotionSegment::center_rounding`](crate::MotionSegment::center_rounding)) summed. A
    /// gap below it is rounding, not a jump. (Reported when above $10^{-12}$.)
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "negligible"))]
    pub center_rounding: f64,
    /// Angle (radians) between the centre's one-sided velocities.
    pub center_angle: f64,
    /// The largest angle between one-sided velocities over the body points checked.
    pub worst_corner_angle: f64,
    /// The body point attaining it.
    #[cfg_attr(feature = "serde", serde(serialize_with = "point_array"))]
    pub worst_corner: Point3<f64>,
    /// β of the segment ending and of the segment starting here (triple layout only).
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub beta: Option<[f64; 2]>,
    /// The smallest angle the junction's one-sided velocities resolve: the rounding of the
    /// quotient rule $c' = (w' - c\,r')/r$ at these coordinates over the slowest of the
    /// velocities compared (about $10^{-16}$ of the coordinates' size over the speed). A
    /// motion far from the origin resolves less; angles below this are rounding, not kinks.
    /// (Reported when above $10^{-12}$.)
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "negligible"))]
    pub resolution: f64,
    /// Whether the whole body rests at the junction: the centre's and the angular velocity
    /// vanish on both sides (to rounding), so a change of direction there is a stop, not a
    /// kink. (Reported only when true.)
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "is_false"))]
    pub rests: bool,
}

/// A point as `[x, y, z]`, written here rather than by nalgebra's `serde-serialize`
/// feature: that feature turns on num-complex's serde, on which the whole linear-algebra
/// stack below depends, so a build with `serde` and one without compiled that stack twice.
#[cfg(feature = "serde")]
fn point_array<S: serde::Serializer>(p: &Point3<f64>, s: S) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&[p.x, p.y, p.z], s)
}

#[cfg(feature = "serde")]
#[expect(
    clippy::trivially_copy_pass_by_ref,
    reason = "serde's skip_serializing_if signature"
)]
fn is_false(b: &bool) -> bool {
    !*b
}

#[cfg(feature = "serde")]
#[expect(
    clippy::trivially_copy_pass_by_ref,
    reason = "serde's skip_serializing_if signature"
)]
fn negligible(x: &f64) -> bool {
    *x <= 1e-12
}

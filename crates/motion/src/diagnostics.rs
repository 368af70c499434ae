//! Per-segment and per-junction diagnostics.

use nalgebra::{Point3, Vector3};
use rational_motion_spherical::SphericalSegment;
use rational_motion_translation::{Energy, TranslationalSegment};

/// What the construction found on one segment.
#[derive(Debug, Clone, Copy, PartialEq)]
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
    /// The margins of the five conditions of [(6)](crate::maths#eq-6), positive when they
    /// hold.
    pub admissibility_margins: [f64; 5],
    /// Whether (6) holds.
    pub admissible: bool,
    /// Which β are ≤ 0 (the centre's direction reverses there: not G¹).
    pub nonpositive_beta: [bool; 3],
    /// The error estimate of the energy-system integrals.
    pub quadrature_error: f64,
    /// The reciprocal condition estimate of the translational system.
    pub rcond: f64,
    /// Whether the α's needed double-double arithmetic (close positions).
    pub accurate_determinants: bool,
}

impl SegmentDiagnostics {
    pub(crate) fn new(s: &SphericalSegment, t: &TranslationalSegment) -> Self {
        Self {
            t2: s.t2(),
            lambda2: s.lambda2(),
            phi: s.phi(),
            mu: s.mu(),
            beta: t.beta,
            e: t.e,
            energy: t.energy,
            admissibility_margins: s.admissibility().margins(),
            admissible: s.admissibility().is_admissible(),
            nonpositive_beta: t.beta.map(|b| !(b > 0.0)),
            quadrature_error: t.quadrature_error,
            rcond: t.rcond,
            accurate_determinants: s.alphas().accurate(),
        }
    }
}

/// G¹ diagnostics at one junction, from the two segments' one-sided derivatives
/// ([maths §2](crate::maths#junction-test)). With the `serde` feature it serialises as a
/// report (the body point as `[x, y, z]`); it is not part of any file format.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct JunctionDiagnostics {
    /// The position at the junction (even, 2k + 2 between segments k and k + 1).
    pub position: usize,
    /// The global parameter of the junction.
    pub u: f64,
    /// Angle between the two sides' rotations (0 up to rounding).
    pub rotation_gap: f64,
    /// Relative residual of $q'_- = a\,Q + b\,q'_+$ (rotational G¹; 0 up to rounding).
    pub rotation_g1_residual: f64,
    /// The ratio $b$ of the parametrisation speeds, $\varphi_3^{(k)}/\varphi_1^{(k+1)}$ (> 0).
    pub speed_ratio: f64,
    /// Distance between the two sides' centres.
    pub center_gap: f64,
    /// Angle (radians) between the centre's one-sided velocities.
    pub center_angle: f64,
    /// The largest angle between one-sided velocities over the body points checked.
    pub worst_corner_angle: f64,
    /// The body point attaining it.
    pub worst_corner: Point3<f64>,
    /// β of the segment ending and of the segment starting here.
    pub beta: [f64; 2],
}

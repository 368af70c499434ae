//! One NURBS per body point: a body point's whole path as one clamped rational B-spline
//! of degree six, with the continuity at each knot stated
//! ([maths §8b](crate::maths#nurbs-export)); the curves and their joining are
//! [`nurbs`](crate::nurbs)'s, the facade gathers a motion's pieces. Feature `cad`.

use crate::{Error, RationalMotion};
use nalgebra::Point3;
use rational_motion_nurbs::PathNurbs;

impl RationalMotion {
    /// The path of the body point `p` as one rational B-spline of degree six
    /// ([maths §8b](crate::maths#nurbs-export)). Feature `cad`.
    ///
    /// Each knot records the motion's parameter $u$ there (`motion_u`); for a motion with
    /// times, [`RationalMotion::time_at_parameter`] of it is the time the body point passes
    /// the knot (a junction's is its key's time), as `ratmotion export` writes it.
    ///
    /// ```
    /// # use rational_motion::{FitOptions, HermiteData, Position, fit};
    /// # use rational_motion::nalgebra::{Point3, UnitQuaternion, Vector3};
    /// # let keys: Vec<Position> = (0..5).map(|i| {
    /// #     let s = i as f64 * 0.4;
    /// #     Position::new(Vector3::new(s.cos(), s.sin(), 0.2 * s),
    /// #         UnitQuaternion::from_euler_angles(0.3 * s, 0.2 * s * s, s))
    /// # }).collect();
    /// let motion = fit(&HermiteData::new(&keys)?, &FitOptions::DEFAULT)?;
    /// let path = motion.nurbs([0.5, 0.0, 0.2])?;
    /// assert_eq!(path.curve().degree(), 6);
    /// // the default fit is G¹ for every body point: C¹ as a NURBS at the junction
    /// assert_eq!(path.worst_junction(), Some(rational_motion::nurbs::KnotContinuity::C1));
    /// let u = 1.3;
    /// let on_curve = path.curve().eval(path.curve_parameter(u));
    /// let on_motion = motion.pose(u)?.transform_point(&Point3::new(0.5, 0.0, 0.2));
    /// assert!((on_curve - on_motion).norm() < 1e-12);
    /// // fitted with times, the junction knots are passed at the inner keys' times (and,
    /// // where an interval is cut into pieces, at the pieces' times between them)
    /// let times = [0.0, 0.5, 1.5, 1.75, 3.0];
    /// let timed: Vec<Position> = keys.iter().zip(times).map(|(k, t)| k.at_time(t)).collect();
    /// let motion = fit(&HermiteData::new(&timed)?, &FitOptions::DEFAULT)?;
    /// let path = motion.nurbs([0.5, 0.0, 0.2])?;
    /// let junctions: Vec<f64> = path.knots().iter().filter(|k| k.junction)
    ///     .map(|k| motion.time_at_parameter(k.motion_u).unwrap()).collect();
    /// assert!(times[1..4].iter().all(|t| junctions.contains(t)));
    /// # Ok::<(), rational_motion::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonPositiveWeight`] if a segment's weights cannot be made positive by
    /// splitting (see [`RationalMotion::bezier_pieces`]); [`Error::NotExportable`] if the
    /// point's path is not finite (a point too far out).
    pub fn nurbs(&self, p: impl Into<Point3<f64>>) -> Result<PathNurbs, Error> {
        let p = p.into();
        let mut beziers = Vec::new();
        for k in 0..self.segment_count() {
            beziers.extend(self.bezier_pieces(k, p)?);
        }
        PathNurbs::join(p, &beziers).map_err(|e| Error::NotExportable {
            point: [p.x, p.y, p.z],
            reason: format!(
                "{e} (for a point this far out the coordinates overflow: give one within about 1e150 of the body's origin)"
            ),
        })
    }
}

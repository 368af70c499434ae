//! Centre keys: the translational part's validated input.

use crate::CenterKeyError;
use nalgebra::{Unit, Vector3};
use rational_motion_poly::{Coefficient, Derived, stretch_slopes};
use rational_motion_spherical::TIMED_VELOCITY_STENCIL;

/// The points of a tangent estimate: five when the centre moves through five consecutive
/// positions, fewer where it moves through fewer ([maths §7](crate::maths#pose-only)).
const TANGENT_STENCIL: usize = 5;

/// A centre step at most this times the largest step of the data is a rest
/// ([`rational_motion_spherical::REST_STEP`], where the knots' glitch test reads it too).
pub(crate) use rational_motion_spherical::REST_STEP;

/// An estimated tangent (chord-length slope, of unit size where the centre moves steadily)
/// shorter than this is a turning point of the centre's path: the centre reverses there,
/// and a smooth path stops to do so.
const TURNING_POINT: f64 = 1e-9;

/// The centre's direction of motion at one position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tangent {
    /// The centre moves along this unit direction: $c'(t_i) = \varphi_i\beta_i d_i$.
    Along(Unit<Vector3<f64>>),
    /// The centre rests: $c'(t_i) = 0$ (β has no meaning and is 0).
    Rest,
}

impl Tangent {
    /// The unit direction, or the zero vector at a rest.
    pub fn vector(&self) -> Vector3<f64> {
        match self {
            Tangent::Along(d) => d.into_inner(),
            Tangent::Rest => Vector3::zeros(),
        }
    }

    /// Whether the centre rests.
    pub fn is_rest(&self) -> bool {
        matches!(self, Tangent::Rest)
    }
}

impl From<Unit<Vector3<f64>>> for Tangent {
    fn from(d: Unit<Vector3<f64>>) -> Self {
        Tangent::Along(d)
    }
}

/// Where a position's tangent comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TangentSource {
    /// Given with the data (a zero tangent given is a rest).
    Given,
    /// Estimated from the centres.
    Estimated,
    /// Not given, and the centre does not move next to the position (or reverses there).
    Rest,
}

impl std::fmt::Display for TangentSource {
    /// `given`, `estimated` or `rest`, as `ratmotion check` and the Python bindings name them.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Given => "given",
            Self::Estimated => "estimated",
            Self::Rest => "rest",
        })
    }
}

/// Validated centre data: one finite centre and one tangent per position, given where the
/// data have one, estimated from the centres elsewhere, a rest where the centre stays put.
///
/// Built only by [`CenterKeys::new`], so the fields are private. The estimates are formed
/// the first time a tangent or a source is asked for ([`CenterKeys::tangents`],
/// [`CenterKeys::sources`]): the key layout reads only the given tangents
/// ([`CenterKeys::given`]), and the stencils, formed twice (for the data, and for the
/// layout's own given-only keys), were a quarter of the instructions of validating and
/// fitting pose-only keys that way (callgrind: 1 572 of 6 180 a key). They are a function
/// of the centres and the given tangents, so two keys are equal when those are.
#[derive(Debug, Clone, PartialEq)]
pub struct CenterKeys {
    centres: Vec<Vector3<f64>>,
    given: Vec<Option<Tangent>>,
    completed: Derived<(Vec<Tangent>, Vec<TangentSource>)>,
}

impl CenterKeys {
    /// Validates centres $C_\ell$ and tangents $d_\ell$ (any length; they are normalised,
    /// and a zero one is a rest). Tangents may be given at any of the positions; the others
    /// are estimated by chord-length stencils within each stretch where the centre moves,
    /// and are rests next to a step of at most `REST_STEP` times the largest
    /// ([maths §7](crate::maths#pose-only)).
    ///
    /// # Errors
    /// [`CenterKeyError`] naming the first position at fault.
    pub fn new(
        centres: &[Vector3<f64>],
        tangents: &[Option<Vector3<f64>>],
    ) -> Result<Self, CenterKeyError> {
        if tangents.len() > centres.len() {
            return Err(CenterKeyError::TangentCount {
                tangents: tangents.len(),
                centres: centres.len(),
            });
        }
        let mut given = vec![None; centres.len()];
        for (position, c) in centres.iter().enumerate() {
            if !c.is_finite() {
                return Err(CenterKeyError::NonFiniteCenter { position });
            }
            if let Some(Some(d)) = tangents.get(position) {
                if !d.is_finite() {
                    return Err(CenterKeyError::NonFiniteTangent { position });
                }
                let len = d.norm();
                given[position] = Some(if len > 0.0 {
                    Tangent::Along(Unit::new_unchecked(d / len))
                } else {
                    Tangent::Rest
                });
            }
        }
        Ok(Self {
            centres: centres.to_vec(),
            given,
            completed: Derived::new(),
        })
    }

    /// The number of positions.
    pub fn len(&self) -> usize {
        self.centres.len()
    }

    /// Whether there are no positions.
    pub fn is_empty(&self) -> bool {
        self.centres.is_empty()
    }

    /// The centres.
    pub fn centers(&self) -> &[Vector3<f64>] {
        &self.centres
    }

    /// The tangents (given, estimated, or rests; the first call of this or
    /// [`CenterKeys::sources`] forms the estimates).
    pub fn tangents(&self) -> &[Tangent] {
        &self.completed().0
    }

    /// Where each tangent comes from.
    pub fn sources(&self) -> &[TangentSource] {
        &self.completed().1
    }

    /// The tangent given at `position` (normalised; [`Tangent::Rest`] for a zero one), or
    /// `None`, without forming the estimates.
    pub fn given(&self, position: usize) -> Option<Tangent> {
        self.given.get(position).copied().flatten()
    }

    /// Whether some tangent was not given (estimated, or a rest found in the centres).
    pub fn estimated(&self) -> bool {
        self.given.iter().any(Option::is_none)
    }

    /// The tangents and their sources, estimated where none is given.
    fn completed(&self) -> &(Vec<Tangent>, Vec<TangentSource>) {
        self.completed
            .get_or_init(|| complete_tangents(&self.centres, &self.given))
    }
}

/// The centre's velocities per time unit estimated from the centres and the durations
/// `spacing` of their intervals: the slope of the
/// polynomial through the seven nearest centres ([`TIMED_VELOCITY_STENCIL`], as the timed
/// rotation's) on their times ([maths §11](crate::maths#speeds-in-time)),
/// within each stretch where the centre moves, as the untimed tangents are
/// ([maths §7](crate::maths#pose-only)): a position next to a step of at most
/// `REST_STEP` times the largest rests (velocity zero), and no stencil reaches across a
/// rest, whose nearly vanishing step would bend the polynomial.
#[must_use]
pub fn velocities_in_time(centres: &[Vector3<f64>], spacing: &[f64]) -> Vec<Vector3<f64>> {
    let moving = moving_steps(centres);
    stretch_slopes(centres, spacing, &moving, TIMED_VELOCITY_STENCIL)
        .into_iter()
        .enumerate()
        .map(|(p, v)| match v {
            Some(v) if !touches_rest(&moving, p) => v,
            _ => Vector3::zeros(),
        })
        .collect()
}

/// Which steps between consecutive centres move: longer than `REST_STEP` times the largest
/// step ([maths (K4)](crate::maths#eq-k4)). Where the largest step is zero, or infinite
/// (a difference of coordinates near `f64`'s limits overflows), no step compares above it
/// and none moves.
#[must_use]
pub fn moving_steps(centres: &[Vector3<f64>]) -> Vec<bool> {
    let steps: Vec<f64> = centres.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    let largest = steps.iter().fold(0.0f64, |m, h| m.max(*h));
    steps
        .iter()
        .map(|h| *h > REST_STEP * largest && *h > 0.0)
        .collect()
}

/// Whether position `p` touches a resting step of `moving` ([`moving_steps`]): the centre
/// rests there, whatever the neighbouring stretch's slope.
#[must_use]
pub fn touches_rest(moving: &[bool], p: usize) -> bool {
    (p > 0 && !moving[p - 1]) || moving.get(p).is_some_and(|m| !m)
}

/// The tangents of the positions without one: chord-length polynomial slopes within each
/// stretch of moving centres, rests next to a resting step.
fn complete_tangents(
    centres: &[Vector3<f64>],
    given: &[Option<Tangent>],
) -> (Vec<Tangent>, Vec<TangentSource>) {
    let n = centres.len();
    let mut tangents: Vec<Tangent> = given.iter().map(|t| t.unwrap_or(Tangent::Rest)).collect();
    let mut sources: Vec<TangentSource> = given
        .iter()
        .map(|t| {
            if t.is_some() {
                TangentSource::Given
            } else {
                TangentSource::Rest
            }
        })
        .collect();
    if given.iter().all(Option::is_some) {
        return (tangents, sources);
    }
    let steps: Vec<f64> = centres.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    let moving = moving_steps(centres);
    let slopes = stretch_slopes(centres, &steps, &moving, TANGENT_STENCIL);
    for (p, d) in slopes.into_iter().enumerate() {
        let Some(d) = d else { continue };
        if given[p].is_some() {
            continue;
        }
        let len = d.norm();
        if len > TURNING_POINT && len.is_finite() {
            tangents[p] = Tangent::Along(Unit::new_unchecked(d / len));
            sources[p] = TangentSource::Estimated;
        }
    }
    // a position next to a resting step rests, whatever its stretch's slope
    for p in 0..n {
        if given[p].is_some() {
            continue;
        }
        if touches_rest(&moving, p) {
            tangents[p] = Tangent::Rest;
            sources[p] = TangentSource::Rest;
        }
    }
    (tangents, sources)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rational_motion_testkit::spec;

    /// Worst angle between estimated and true tangents at the parameters `s` of the worked
    /// example's centre.
    fn worst_error(s: &[f64]) -> f64 {
        let c: Vec<Vector3<f64>> = s.iter().map(|s| spec::center(*s).0).collect();
        let (d, sources) = complete_tangents(&c, &vec![None; c.len()]);
        assert!(sources.iter().all(|s| *s == TangentSource::Estimated));
        s.iter()
            .zip(d)
            .map(|(s, d)| d.vector().angle(&spec::center(*s).1))
            .fold(0.0, f64::max)
    }

    #[test]
    fn tangent_estimates_converge_at_fourth_order() {
        let grid = |n: usize| -> Vec<f64> { (0..=n).map(|i| 2.0 * i as f64 / n as f64).collect() };
        let (coarse, fine, finer) = (
            worst_error(&grid(32)),
            worst_error(&grid(64)),
            worst_error(&grid(128)),
        );
        // five points: ≈ 256 over two halvings asymptotically; measured 137, still
        // approaching the asymptote at these spacings (second order would give 16)
        assert!(
            coarse > fine && fine > finer,
            "{coarse:e} {fine:e} {finer:e}"
        );
        assert!(coarse / finer > 100.0, "ratio {}", coarse / finer);
        assert!(finer < 1e-5);
    }

    #[test]
    fn three_centres_use_three_points_and_converge_at_second_order() {
        let err = |h: f64| worst_error(&[1.0 - h, 1.0, 1.0 + h]);
        let (a, b) = (err(0.2), err(0.1));
        assert!(a / b > 3.0, "{a:e} {b:e}");
    }
}

#[cfg(test)]
mod rests {
    use super::*;

    fn keys(centres: &[[f64; 3]], tangents: &[Option<[f64; 3]>]) -> CenterKeys {
        let c: Vec<Vector3<f64>> = centres.iter().map(|c| Vector3::from(*c)).collect();
        let t: Vec<Option<Vector3<f64>>> = tangents.iter().map(|t| t.map(Vector3::from)).collect();
        CenterKeys::new(&c, &t).unwrap()
    }

    #[test]
    fn a_repeated_centre_is_a_resting_step_that_both_its_positions_touch() {
        let c = [0.0, 1.0, 1.0 + 0.5e-6, 2.0].map(|x| Vector3::new(x, 0.0, 0.0));
        let moving = moving_steps(&c);
        // 0.5e-6 is under REST_STEP (1e-6) times the largest step, 1
        assert_eq!(moving, vec![true, false, true]);
        let touch: Vec<bool> = (0..4).map(|p| touches_rest(&moving, p)).collect();
        assert_eq!(touch, vec![false, true, true, false]);
        // a step just over the threshold moves
        let c = [0.0, 1.0, 1.0 + 2e-6].map(|x| Vector3::new(x, 0.0, 0.0));
        assert_eq!(moving_steps(&c), vec![true, true]);
        // an overflowing step leaves nothing above the threshold, and every step of a
        // constant centre rests
        let c = [
            Vector3::zeros(),
            Vector3::new(f64::MAX, 0.0, 0.0),
            Vector3::new(-f64::MAX, 0.0, 0.0),
        ];
        assert_eq!(moving_steps(&c), vec![false, false]);
        assert_eq!(moving_steps(&[Vector3::zeros(); 3]), vec![false, false]);
    }

    #[test]
    fn a_constant_centre_rests_everywhere() {
        let k = keys(&[[1.0, 2.0, 3.0]; 5], &[]);
        assert!(k.tangents().iter().all(Tangent::is_rest));
        assert!(k.sources().iter().all(|s| *s == TangentSource::Rest));
        assert!(k.estimated());
    }

    #[test]
    fn a_stop_rests_at_both_ends_of_the_resting_step() {
        let c = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 1.0, 0.0],
            [3.0, 1.0, 0.0],
        ];
        let k = keys(&c, &[]);
        let rest: Vec<bool> = k.tangents().iter().map(Tangent::is_rest).collect();
        assert_eq!(rest, [false, true, true, false, false]);
        // the moving stretches are estimated on their own: 0 → 1 is a straight line
        let d0 = k.tangents()[0].vector();
        assert!((d0 - Vector3::x()).norm() < 1e-15, "{d0}");
    }

    #[test]
    fn given_tangents_are_kept_and_the_others_estimated() {
        let c = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
        let k = keys(&c, &[None, Some([0.0, 3.0, 0.0]), None]);
        assert_eq!(
            k.sources(),
            [
                TangentSource::Estimated,
                TangentSource::Given,
                TangentSource::Estimated
            ]
        );
        assert_eq!(k.tangents()[1].vector(), Vector3::y());
        assert!((k.tangents()[0].vector() - Vector3::x()).norm() < 1e-15);
        // a zero tangent given is a rest
        let k = keys(&c, &[Some([0.0; 3]), None, None]);
        assert_eq!(k.tangents()[0], Tangent::Rest);
        assert_eq!(k.sources()[0], TangentSource::Given);
    }

    #[test]
    fn a_symmetric_reversal_is_a_turning_point() {
        // out and back along x: the slope at the far end vanishes
        let c = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]];
        let k = keys(&c, &[]);
        assert_eq!(k.tangents()[1], Tangent::Rest);
        assert!(!k.tangents()[0].is_rest() && !k.tangents()[2].is_rest());
    }
}

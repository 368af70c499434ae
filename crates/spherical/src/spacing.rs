//! The sizes of the intervals between positions: what the minimal-energy segments use for
//! their middle parameters and for the speeds at chosen knots
//! ([maths §4b](crate::maths#spherical-energy)).

use rational_motion_quat::rotation_angle;

/// Below this rotation per interval (radians) the intervals' sizes follow the centres (or
/// are equal when nothing else is known): an angle of a few float32 roundings must not set
/// a parametrisation ([maths §4b](crate::maths#spherical-energy)).
pub(crate) const ANGLE_FLOOR: f64 = 1e-3;

/// The smallest interval size relative to the mean size ([`Spacing`]).
pub(crate) const RELATIVE_FLOOR: f64 = 1e-3;

/// One positive size per interval between consecutive positions (2N of them):
/// $\ell_i = \sqrt{\theta_i^2 + (\theta_f\,c_i)^2}$ with the rotation angle $\theta_i$, the
/// floor $\theta_f$ = `ANGLE_FLOOR` and the centre step $c_i$ relative to the mean
/// (1 when the centres are not known or do not move), and at least `RELATIVE_FLOOR` times
/// the mean size. A minimal-energy segment over
/// intervals $a, b$ puts its middle position at $t_2 = \ell_a/(\ell_a + \ell_b)$ and has size
/// $L = \ell_a + \ell_b$.
#[derive(Debug, Clone, PartialEq)]
pub struct Spacing {
    sizes: Vec<f64>,
}

impl Spacing {
    /// The sizes from unit rotations alone.
    pub fn of_rotations(rotations: &[nalgebra::Quaternion<f64>]) -> Self {
        Self::build(rotations, &[])
    }

    /// The sizes for unit rotations `rotations` and the centres of the same positions (the
    /// centre's steps, where finite; the rotations alone where a step overflows, for
    /// coordinates near f64's limits).
    pub fn of_motion(
        rotations: &[nalgebra::Quaternion<f64>],
        centres: &[nalgebra::Vector3<f64>],
    ) -> Self {
        let steps: Vec<f64> = centres.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
        Self::new(rotations, &steps).unwrap_or_else(|| Self::of_rotations(rotations))
    }

    /// The sizes for unit rotations `rotations` and the lengths `steps` of the centre's
    /// steps, one per interval.
    ///
    /// Returns `None` unless `steps` has one entry per interval, each finite and ≥ 0.
    pub fn new(rotations: &[nalgebra::Quaternion<f64>], steps: &[f64]) -> Option<Self> {
        let n = rotations.len().saturating_sub(1);
        let valid = steps.len() == n && steps.iter().all(|s| *s >= 0.0 && s.is_finite());
        valid.then(|| Self::build(rotations, steps))
    }

    fn build(rotations: &[nalgebra::Quaternion<f64>], steps: &[f64]) -> Self {
        let n = rotations.len().saturating_sub(1);
        let mean = steps.iter().sum::<f64>() / n.max(1) as f64;
        let sizes = rotations
            .windows(2)
            .enumerate()
            .map(|(i, w)| {
                let theta = rotation_angle(&w[0], &w[1]);
                let c = match steps.get(i) {
                    Some(step) if mean > 0.0 => step / mean,
                    _ => 1.0,
                };
                let floor = ANGLE_FLOOR * c;
                // a centre that does not move over this interval while others do: the
                // floor is scaled down but kept positive
                let floor = floor.max(ANGLE_FLOOR * 1e-6);
                theta.hypot(floor)
            })
            .collect::<Vec<f64>>();
        // and no interval is smaller than RELATIVE_FLOOR of the mean: the energy weighs a
        // segment by L⁻³, and a rest's size of ~10⁻⁹ beside moving ones of ~1 would scale
        // its weight by 10²⁷
        let mean_size = sizes.iter().sum::<f64>() / sizes.len().max(1) as f64;
        let sizes = sizes
            .into_iter()
            .map(|l| l.max(RELATIVE_FLOOR * mean_size))
            .collect();
        Self { sizes }
    }

    /// The size of interval `i` (between positions `i` and `i + 1`).
    pub fn interval(&self, i: usize) -> f64 {
        self.sizes[i]
    }

    /// The middle parameter and the size of segment `k`.
    pub fn segment(&self, k: usize) -> (f64, f64) {
        let (a, b) = (self.sizes[2 * k], self.sizes[2 * k + 1]);
        (a / (a + b), a + b)
    }
}

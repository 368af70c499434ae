//! One segment's translational part: methods (a)–(d) ([maths §5](crate::maths#translational-part)).

use crate::basis::{Basis, assemble_w, quintic, sextic};
use crate::family::{QUINTIC, SEXTIC, Unknowns};
use crate::systems::degree4_beta;
use crate::{Energy, SegmentError, SegmentInput, SegmentMethod, Settings, System, energy};
use nalgebra::Vector3;
use rational_motion_poly::Poly3;

/// One segment's translational part: the numerator $w$ of $c = w/r$ and the chosen
/// tangent lengths.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct TranslationalSegment {
    /// The numerator $w$ (degree ≤ 6; degree 5 for methods (a) and (c), 4 for (b)).
    pub w: Poly3<7>,
    /// $\beta_1, \beta_2, \beta_3$: $c'(t_i) = \varphi_i \beta_i d_i$.
    pub beta: [f64; 3],
    /// $e = w''(t_2)$ of method (d).
    pub e: Option<Vector3<f64>>,
    /// The energy [(8)](crate::maths#eq-8) of $c$ at the fit's δ.
    pub energy: Energy,
    /// The error estimate of the integrals $\int F$ (0 for methods that need none).
    pub quadrature_error: f64,
    /// The equilibrated reciprocal condition estimate of the segment's linear system (1
    /// for the methods without one).
    pub rcond: f64,
    /// Where the centre rests (zero tangent): β is 0 there for the energy methods and has
    /// no effect for any method.
    pub rests: [bool; 3],
}

impl TranslationalSegment {
    /// The nodes whose β is ≤ 0 where the centre moves: its tangent is reversed there.
    pub fn nonpositive_beta(&self) -> [bool; 3] {
        std::array::from_fn(|i| !self.rests[i] && !(self.beta[i] > 0.0))
    }
}

/// How a segment's unknowns were found: what the result reports besides them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Provenance {
    pub(crate) quadrature_error: f64,
    pub(crate) rcond: f64,
}

impl Provenance {
    /// No system, no integrals.
    const DIRECT: Provenance = Provenance {
        quadrature_error: 0.0,
        rcond: 1.0,
    };
}

/// Solves one segment's translational part by `method` with the validated `settings`.
/// Fixed β and the [`SegmentMethod::Sextic`] unknowns are used as given.
///
/// Allocation free: bases, integrals and systems live on the stack.
///
/// # Errors
/// [`SegmentError::Singular`] (naming the system) and integral failures.
pub fn solve_segment(
    input: &SegmentInput,
    method: SegmentMethod,
    settings: &Settings,
) -> Result<TranslationalSegment, SegmentError> {
    match method {
        SegmentMethod::FixedBeta(beta) => build(
            input,
            &quintic(input),
            Unknowns { beta, e: None },
            Provenance::DIRECT,
            settings,
        ),
        SegmentMethod::Sextic { beta, e } => build(
            input,
            &sextic(input),
            Unknowns {
                beta,
                e: Some(Vector3::from(e)),
            },
            Provenance::DIRECT,
            settings,
        ),
        SegmentMethod::Degree4 => {
            if let Some(node) = (0..3).find(|&i| input.rests(i)) {
                return Err(SegmentError::RestForDegree4 { node });
            }
            let solved = degree4_beta(input).map_err(|s| SegmentError::Singular {
                system: System::Degree4,
                rcond: s.rcond,
            })?;
            build(
                input,
                &quintic(input),
                Unknowns {
                    beta: solved.x,
                    e: None,
                },
                Provenance {
                    quadrature_error: 0.0,
                    rcond: solved.rcond,
                },
                settings,
            )
        }
        SegmentMethod::Degree5 => {
            let m = QUINTIC.model(input, settings)?;
            build_member(input, &m, &m.solution.x, settings)
        }
        SegmentMethod::Degree6 => {
            let m = SEXTIC.model(input, settings)?;
            build_member(input, &m, &m.solution.x, settings)
        }
    }
}

/// The member of a model's family with unknowns `x` (its local solution, or the coupled
/// mode's share of the global one).
pub(crate) fn build_member<const K: usize, const S: usize>(
    input: &SegmentInput,
    model: &crate::family::Model<K, S>,
    x: &[f64; S],
    settings: &Settings,
) -> Result<TranslationalSegment, SegmentError> {
    build(
        input,
        &model.basis,
        model.unknowns(x),
        Provenance {
            quadrature_error: model.quadrature_error,
            rcond: model.solution.rcond,
        },
        settings,
    )
}

/// Builds $w$ from the chosen unknowns and evaluates the energy.
fn build<const K: usize>(
    input: &SegmentInput,
    basis: &Basis<K>,
    unknowns: Unknowns,
    provenance: Provenance,
    settings: &Settings,
) -> Result<TranslationalSegment, SegmentError> {
    let w = assemble_w(input, basis, &unknowns.beta, unknowns.e.as_ref());
    let energy = energy(&w, input.r(), settings)?;
    Ok(TranslationalSegment {
        w,
        beta: unknowns.beta,
        e: unknowns.e,
        energy,
        quadrature_error: provenance.quadrature_error,
        rcond: provenance.rcond,
        rests: [0, 1, 2].map(|i| input.rests(i)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{IntegralError, SINGULAR_TOLERANCE};
    use rational_motion_poly::Poly;
    use rational_motion_spherical::{Mode, RotationKeys, SphericalSpline};
    use rational_motion_testkit::spec;

    /// The worked example's segment, as the translational part sees it.
    fn spec_input() -> SegmentInput {
        let d = spec::three_positions();
        let keys = RotationKeys::from_quaternions(&d.rotations, &d.velocities).unwrap();
        let spline = SphericalSpline::fit(&keys, Mode::Strict).unwrap();
        SegmentInput::new(
            &spline.segments()[0],
            d.segment_centers(0),
            d.segment_tangents(0),
        )
    }

    #[test]
    fn singular_systems_name_the_system() {
        // φ₂ = 0 (no valid spline gives it) makes the middle tangent's basis function
        // vanish: its row of D, and its column of (9), are zero.
        let base = spec_input();
        let [p1, _, p3] = base.phi();
        let input = base.altered([p1, 0.0, p3], *base.r());
        let settings = Settings::new(0.5, 1e-12).unwrap();
        for (method, system) in [
            (SegmentMethod::Degree5, System::Degree5),
            (SegmentMethod::Degree6, System::Degree6),
            (SegmentMethod::Degree4, System::Degree4),
        ] {
            match solve_segment(&input, method, &settings).unwrap_err() {
                SegmentError::Singular { system: s, rcond } => {
                    assert_eq!(s, system);
                    assert!(rcond <= SINGULAR_TOLERANCE);
                }
                other => panic!("{method:?}: {other:?}"),
            }
        }
        let e = solve_segment(&input, SegmentMethod::Degree5, &settings).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("the energy system of method (c), degree 5 is singular"),
            "{e}"
        );
    }

    #[test]
    fn a_vanishing_denominator_is_an_integral_error() {
        // r = (t − ½)² vanishes at the middle Kronrod node.
        let base = spec_input();
        let input = base.altered(base.phi(), Poly::new([0.25, -1.0, 1.0, 0.0, 0.0, 0.0, 0.0]));
        let settings = Settings::new(0.5, 1e-12).unwrap();
        assert_eq!(
            solve_segment(&input, SegmentMethod::Degree5, &settings).unwrap_err(),
            SegmentError::Integral(IntegralError::NonFinite { t: 0.5 })
        );
    }
}

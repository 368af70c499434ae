//! The translational part over all segments of a spherical spline.

use crate::coupled::solve_coupled;
use crate::energy::check_delta;
use crate::segment::{DEGREE5, DEGREE6, Family, checked_tangent};
use crate::{
    Coupling, Energy, Input, Method, SegmentInput, SegmentMethod, TranslationError,
    TranslationOptions, TranslationalSegment, solve_segment,
};
use nalgebra::Vector3;
use rational_motion_spherical::{SphericalSpline, map_segments};

/// A β ≤ 0 given by a method ([`Method::Degree4`] forces it; the energy minimisers can
/// land there on wild data): the centre's tangent is reversed at that position, so the
/// result is not a G¹ interpolant there.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NonPositiveBetaFlag {
    /// The segment.
    pub segment: usize,
    /// The position.
    pub position: usize,
    /// The forced β.
    pub beta: f64,
}

/// The translational part of a motion: $w$ on every segment, with the choices made.
#[derive(Debug, Clone, PartialEq)]
pub struct Translation {
    /// One per segment of the spherical spline.
    pub segments: Vec<TranslationalSegment>,
    /// The method used.
    pub method: Method,
    /// The coupling used.
    pub coupling: Coupling,
    /// The energy weight δ.
    pub delta: f64,
    /// The β ≤ 0 the method gave, per position (never for [`Method::Fixed`], whose β are
    /// checked positive).
    pub nonpositive_beta: Vec<NonPositiveBetaFlag>,
}

impl Translation {
    /// The total energy $\sum_k E^k$.
    pub fn total_energy(&self) -> Option<Energy> {
        Energy::sum(self.segments.iter().map(|s| &s.energy))
    }

    /// The β the two segments meeting at `position` use there: (from the segment ending
    /// there, from the segment starting there). Interior middle positions have only the
    /// first; the end positions only one of the two.
    pub fn beta_at(&self, position: usize) -> (Option<f64>, Option<f64>) {
        let n = self.segments.len();
        if position % 2 == 1 {
            let s = self.segments.get(position / 2).map(|s| s.beta[1]);
            return (s, None);
        }
        let k = position / 2;
        let left = if k >= 1 && k <= n {
            Some(self.segments[k - 1].beta[2])
        } else {
            None
        };
        let right = self.segments.get(k).map(|s| s.beta[0]);
        (left, right)
    }
}

/// Checks and normalises the per-position inputs.
fn prepare(
    positions: usize,
    centers: &[Vector3<f64>],
    tangents: &[Vector3<f64>],
    options: &TranslationOptions,
) -> Result<(Vec<Vector3<f64>>, Vec<f64>), TranslationError> {
    check_delta(options.delta)?;
    if !(options.tolerance > 0.0 && options.tolerance.is_finite()) {
        return Err(TranslationError::Tolerance {
            tolerance: options.tolerance,
        });
    }
    for (input, given) in [
        (Input::Center, centers.len()),
        (Input::Tangent, tangents.len()),
    ] {
        if given != positions {
            return Err(TranslationError::Count {
                input,
                given,
                expected: positions,
            });
        }
    }
    if options.method == Method::Degree4 && options.coupling == Coupling::Coupled {
        return Err(TranslationError::UnsupportedCoupling {
            method: options.method,
        });
    }
    let mut unit = Vec::with_capacity(positions);
    for (position, (c, d)) in centers.iter().zip(tangents).enumerate() {
        if !c.iter().all(|x| x.is_finite()) {
            return Err(TranslationError::NonFinite {
                position,
                input: Input::Center,
            });
        }
        unit.push(checked_tangent(d, position)?);
    }
    let beta = match (&options.beta, options.method) {
        (Some(b), Method::Fixed) => {
            if b.len() != positions {
                return Err(TranslationError::Count {
                    input: Input::Beta,
                    given: b.len(),
                    expected: positions,
                });
            }
            for (position, v) in b.iter().enumerate() {
                if !v.is_finite() {
                    return Err(TranslationError::NonFinite {
                        position,
                        input: Input::Beta,
                    });
                }
                if !(*v > 0.0) {
                    return Err(TranslationError::NonPositiveFixedBeta { position, beta: *v });
                }
            }
            b.clone()
        }
        _ => vec![1.0; positions],
    };
    Ok((unit, beta))
}

/// The translational part for a spherical spline, centres $C_\ell$ and tangents $d_\ell$
/// (one per position, any positive length), by the method, coupling and δ of `options`.
///
/// # Errors
/// Input errors ([`TranslationError::Count`], [`TranslationError::NonFinite`],
/// [`TranslationError::ZeroTangent`], [`TranslationError::NonPositiveFixedBeta`],
/// [`TranslationError::Delta`], [`TranslationError::Tolerance`],
/// [`TranslationError::UnsupportedCoupling`]), singular systems
/// ([`TranslationError::Singular`] naming the segment), quadrature failures, and in
/// strict mode [`TranslationError::NonPositiveBeta`] for any β ≤ 0.
pub fn fit(
    spline: &SphericalSpline,
    centers: &[Vector3<f64>],
    tangents: &[Vector3<f64>],
    options: &TranslationOptions,
) -> Result<Translation, TranslationError> {
    let positions = 2 * spline.segment_count() + 1;
    let (tangents, beta) = prepare(positions, centers, tangents, options)?;
    let inputs: Vec<SegmentInput> = spline
        .segments()
        .iter()
        .enumerate()
        .map(|(k, s)| {
            SegmentInput::new(
                s,
                [centers[2 * k], centers[2 * k + 1], centers[2 * k + 2]],
                [tangents[2 * k], tangents[2 * k + 1], tangents[2 * k + 2]],
                2 * k,
            )
        })
        .collect::<Result<_, _>>()?;

    let (delta, tol) = (options.delta, options.tolerance);
    let coupled = options.coupling == Coupling::Coupled;
    let segments = match options.method {
        Method::Degree5 if coupled => fit_coupled(&DEGREE5, &inputs, delta, tol)?,
        Method::Degree6 if coupled => fit_coupled(&DEGREE6, &inputs, delta, tol)?,
        method => map_segments(&inputs, |k, input| {
            let m = match method {
                Method::Fixed => {
                    SegmentMethod::Fixed([beta[2 * k], beta[2 * k + 1], beta[2 * k + 2]])
                }
                Method::Degree4 => SegmentMethod::Degree4,
                Method::Degree5 => SegmentMethod::Degree5,
                Method::Degree6 => SegmentMethod::Degree6,
            };
            solve_segment(input, m, delta, tol, k)
        })?,
    };
    let mut nonpositive_beta = Vec::new();
    // Only fixed β are known positive (checked above); every other method may give β ≤ 0.
    if options.method != Method::Fixed {
        for (k, s) in segments.iter().enumerate() {
            for (i, b) in s.beta.iter().enumerate() {
                if !(*b > 0.0) {
                    let flag = NonPositiveBetaFlag {
                        segment: k,
                        position: 2 * k + i,
                        beta: *b,
                    };
                    if options.strict {
                        return Err(TranslationError::NonPositiveBeta {
                            segment: flag.segment,
                            position: flag.position,
                            method: options.method,
                            beta: flag.beta,
                        });
                    }
                    nonpositive_beta.push(flag);
                }
            }
        }
    }
    Ok(Translation {
        segments,
        method: options.method,
        coupling: if coupled && matches!(options.method, Method::Degree5 | Method::Degree6) {
            Coupling::Coupled
        } else if options.method == Method::Fixed {
            options.coupling
        } else {
            Coupling::Local
        },
        delta,
        nonpositive_beta,
    })
}

/// The coupled mode in one family: every segment's local system, assembled and solved
/// for shared β, then each segment built from the global solution.
fn fit_coupled<const K: usize, const M: usize, const S: usize>(
    family: &Family<K, M, S>,
    inputs: &[SegmentInput],
    delta: f64,
    tol: f64,
) -> Result<Vec<TranslationalSegment>, TranslationError> {
    let models = map_segments(inputs, |k, input| family.model(input, delta, tol, k))?;
    let blocks: Vec<_> = models
        .iter()
        .map(|m| (m.system.matrix, m.system.rhs))
        .collect();
    let (_, x) = solve_coupled(&blocks)?;
    map_segments(&models, |k, model| {
        model.build(&inputs[k], &x[k], delta, tol, k)
    })
}

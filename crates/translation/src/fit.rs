//! The translational part over all segments of a spherical spline.

use crate::Frame;
use crate::coupled::solve_coupled;
use crate::family::{Family, QUINTIC, SEXTIC};
use crate::solve::build_member;
use crate::{
    CenterKeys, Coupling, Energy, FitOptions, Method, OptionsError, SegmentError, SegmentInput,
    SegmentMethod, Settings, TranslationError, TranslationalSegment, solve_segment,
};
use nalgebra::Vector3;
use rational_motion_poly::lagrange_slopes;
use rational_motion_poly::map_pieces;
use rational_motion_spherical::{Mode, SphericalSpline};
use rational_motion_time::TimeMap;

/// A β ≤ 0 given by a method ([`Method::Degree4`] forces it; the energy minimisers can
/// land there on wild data): the centre's tangent is reversed at that position, so the
/// result is not a G¹ interpolant there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NonPositiveBeta {
    /// The segment.
    pub segment: usize,
    /// The position.
    pub position: usize,
    /// The β.
    pub beta: f64,
}

/// The translational part of a motion: $w$ on every segment, with the choices made.
#[derive(Debug, Clone, PartialEq)]
pub struct TranslationalPart {
    /// One per segment of the spherical spline.
    pub segments: Vec<TranslationalSegment>,
    /// The method used.
    pub method: Method,
    /// The energy weight δ.
    pub delta: f64,
    /// The β ≤ 0 the method gave (never for [`Method::FixedBeta`], whose β are checked
    /// positive).
    pub nonpositive_beta: Vec<NonPositiveBeta>,
}

impl TranslationalPart {
    /// The total energy $\sum_k E^k$.
    pub fn total_energy(&self) -> Option<Energy> {
        Energy::sum(self.segments.iter().map(|s| &s.energy))
    }

    /// The β the two segments meeting at `position` use there: (from the segment ending
    /// there, from the segment starting there). Interior middle positions have only the
    /// first; the end positions only one of the two.
    pub fn beta_at(&self, position: usize) -> (Option<f64>, Option<f64>) {
        if position % 2 == 1 {
            return (self.segments.get(position / 2).map(|s| s.beta[1]), None);
        }
        let k = position / 2;
        let left = k
            .checked_sub(1)
            .and_then(|j| self.segments.get(j))
            .map(|s| s.beta[2]);
        (left, self.segments.get(k).map(|s| s.beta[0]))
    }
}

/// One β per position of a triple-layout fit, from its segments' $[\beta_0, \beta_1, \beta_2]$
/// (at the start, the middle and the end): each segment's start and middle, then the last
/// segment's end. At a junction it is the β of the segment starting there, which a fit with
/// one β per position shares with the segment ending there.
pub fn position_betas<'a>(segments: impl Iterator<Item = &'a [f64; 3]> + Clone) -> Vec<f64> {
    let last = segments.clone().last().map(|b| b[2]);
    segments.flat_map(|b| [b[0], b[1]]).chain(last).collect()
}

/// β from the speeds, method (e) ([maths (T4)](crate::maths#speeds)): with key times and a
/// time map `map` through them, where the centre's velocity per time unit $v_\ell$ is known
/// (`velocities`, one per position), $\beta_\ell = \lvert v_\ell\rvert / (\varphi_\ell\, m_\ell)$
/// with the map's slope $m_\ell$, so that $c'(u)\,u'(\tau) = v_\ell$; elsewhere (and where
/// that β is not a positive number) the natural β ([maths §5](crate::maths#natural-beta)) of
/// `centres` on `spline`, so that one fit with these β is the whole method. φ and the slope are taken on
/// the side the motion's unit-knot convention evaluates: at a junction, the segment ending
/// there.
///
/// # Errors
/// [`TranslationError::LengthMismatch`] if `centres` are not the spline's positions.
pub fn speeds_betas(
    spline: &SphericalSpline,
    centres: &CenterKeys,
    map: &TimeMap,
    velocities: &[Option<Vector3<f64>>],
) -> Result<Vec<f64>, TranslationError> {
    let positions = 2 * spline.segment_count() + 1;
    if centres.len() != positions {
        return Err(TranslationError::LengthMismatch {
            centres: centres.len(),
            positions,
        });
    }
    let segs = spline.segments();
    let mut betas = natural_beta(spline, centres);
    for (l, v) in velocities.iter().enumerate() {
        let Some(v) = v else { continue };
        let speed = v.norm();
        if !(speed > 0.0) {
            continue;
        }
        let (phi, m) = if l == 0 {
            (segs[0].phi()[0], map.slopes()[0][1])
        } else if l % 2 == 1 {
            (segs[l / 2].phi()[1], map.slopes()[l][0])
        } else {
            (segs[l / 2 - 1].phi()[2], map.slopes()[l][0])
        };
        let beta = speed / (phi * m);
        if beta.is_finite() && beta > 0.0 {
            betas[l] = beta;
        }
    }
    debug_assert_eq!(betas.len(), positions);
    Ok(betas)
}

/// The fixed β of every position: the given ones, checked, or all 1.
fn fixed_beta(given: Option<&Vec<f64>>, positions: usize) -> Result<Vec<f64>, TranslationError> {
    let Some(beta) = given else {
        return Ok(vec![1.0; positions]);
    };
    if beta.len() != positions {
        return Err(TranslationError::FixedBetaCount {
            given: beta.len(),
            expected: positions,
        });
    }
    if let Some((position, &b)) = beta
        .iter()
        .enumerate()
        .find(|(_, b)| !(**b > 0.0 && b.is_finite()))
    {
        return Err(TranslationError::FixedBeta { position, beta: b });
    }
    Ok(beta.clone())
}

/// The points of the speed estimates of [`Method::Natural`] (error $O(h^4)$).
const SPEED_STENCIL: usize = 5;

/// The tangent lengths of [`Method::Natural`] ([maths §5](crate::maths#natural-beta)):
/// $\beta_\ell = \lvert dc/d\sigma\rvert_\ell$ for the parameter σ whose rate on each segment
/// is the speed factor: $d\sigma/dt = \varphi(t)$, the quadratic through
/// $(0, \varphi_1), (t_2, \varphi_2), (1, \varphi_3)$. Then
/// $c'(t_\ell) = \varphi_\ell\beta_\ell d_\ell = (dc/d\sigma)(d\sigma/dt)$: the speed of a smooth
/// path through the centres in the parameter the rotation moves in (with velocity data of
/// their true size, φ is $ds/dt$ and σ the data's own parameter). The slope is a five-point
/// stencil on the cumulative σ.
fn natural_beta(spline: &SphericalSpline, centres: &CenterKeys) -> Vec<f64> {
    let c = centres.centers();
    // the σ of each interval: ∫ φ over [0, t₂] and [t₂, 1], exact for the quadratic φ by
    // two-point Gauss–Legendre
    let mut steps = Vec::with_capacity(c.len().saturating_sub(1));
    for seg in spline.segments() {
        let (t2, [p1, p2, p3]) = (seg.t2(), seg.phi());
        let phi = |t: f64| {
            p1 * (t - t2) * (t - 1.0) / t2
                + p2 * t * (t - 1.0) / (t2 * (t2 - 1.0))
                + p3 * t * (t - t2) / (1.0 - t2)
        };
        let integral = |a: f64, b: f64| {
            let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
            let x = h / 3f64.sqrt();
            h * (phi(m - x) + phi(m + x))
        };
        // where the speed factor varies so much over the segment that the quadratic is
        // far from its trapezoid (it can even dip below zero: a segment whose shared
        // direction is held at a closed-form neighbour's speed), the trapezoid is used
        for (a, b, fa, fb) in [(0.0, t2, p1, p2), (t2, 1.0, p2, p3)] {
            let (quadratic, trapezoid) = (integral(a, b), 0.5 * (b - a) * (fa + fb));
            let close = (0.5 * trapezoid..=2.0 * trapezoid).contains(&quadratic);
            steps.push(if close { quadratic } else { trapezoid });
        }
    }
    // a speed factor that is not positive (inadmissible data, lenient mode) leaves no σ:
    // the interval is given a small positive one
    let mean = steps.iter().map(|h| h.abs()).sum::<f64>() / steps.len().max(1) as f64;
    for h in &mut steps {
        if !(*h > 1e-6 * mean) {
            *h = 1e-6 * mean.max(f64::MIN_POSITIVE);
        }
    }
    lagrange_slopes(c, &steps, SPEED_STENCIL)
        .into_iter()
        .map(|v| {
            let b = v.norm();
            if b.is_finite() { b } else { 0.0 }
        })
        .collect()
}

/// The translational part for a spherical spline and centre keys (one per position), by
/// the method, δ, mode and tolerance of `options`.
///
/// # Errors
/// [`TranslationError::Options`], [`TranslationError::LengthMismatch`], bad fixed β
/// ([`TranslationError::FixedBetaCount`], [`TranslationError::FixedBeta`]), the first
/// failing segment ([`TranslationError::Segment`]), a coupled system that cannot be
/// factorised, and in strict mode [`TranslationError::NonPositiveBeta`] for any β ≤ 0.
pub fn fit(
    spline: &SphericalSpline,
    centres: &CenterKeys,
    options: &FitOptions,
) -> Result<TranslationalPart, TranslationError> {
    let settings = options.settings()?;
    let positions = 2 * spline.segment_count() + 1;
    if centres.len() != positions {
        return Err(TranslationError::LengthMismatch {
            centres: centres.len(),
            positions,
        });
    }
    let (c, d) = (centres.centers(), centres.tangents());
    // each segment's frame: the origin at its middle centre (maths §5, local frames)
    let origins: Vec<Vector3<f64>> = (0..spline.segment_count())
        .map(|k| match options.frame {
            Frame::Local => c[2 * k + 1],
            Frame::Given => Vector3::zeros(),
        })
        .collect();
    let inputs: Vec<SegmentInput> = spline
        .segments()
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let p = 2 * k;
            let o = origins[k];
            SegmentInput::new(
                s,
                [c[p] - o, c[p + 1] - o, c[p + 2] - o],
                [d[p], d[p + 1], d[p + 2]],
            )
        })
        .collect();
    let in_segment = |segment| move |error| TranslationError::Segment { segment, error };
    let segments = match &options.method {
        Method::Degree5(Coupling::Coupled) => fit_coupled(&QUINTIC, &inputs, &settings)?,
        Method::Degree6(Coupling::Coupled) => fit_coupled(&SEXTIC, &inputs, &settings)?,
        method => {
            let beta = match method {
                Method::FixedBeta(given) => fixed_beta(given.as_ref(), positions)?,
                Method::Speeds(Some(given)) => fixed_beta(Some(given), positions)?,
                Method::Speeds(None) => return Err(OptionsError::SpeedsWithoutBeta.into()),
                Method::Natural => natural_beta(spline, centres),
                _ => Vec::new(),
            };
            map_pieces(inputs.len(), |k| {
                let m = match method {
                    Method::FixedBeta(_) | Method::Natural | Method::Speeds(_) => {
                        SegmentMethod::FixedBeta([beta[2 * k], beta[2 * k + 1], beta[2 * k + 2]])
                    }
                    Method::Degree4 => SegmentMethod::Degree4,
                    Method::Degree6(_) => SegmentMethod::Degree6,
                    _ => SegmentMethod::Degree5,
                };
                solve_segment(&inputs[k], m, &settings).map_err(in_segment(k))
            })?
        }
    };
    // back to the world: c ↦ c + T is w ↦ w + T r (degree ≤ 6), and e = w''(t₂) with it;
    // the energy and β do not depend on the frame
    let segments: Vec<TranslationalSegment> = segments
        .into_iter()
        .zip(spline.segments())
        .zip(&origins)
        .map(|((mut seg, sph), o)| {
            if *o != Vector3::zeros() {
                let r = sph.r();
                for (wi, ri) in seg.w.coeffs.iter_mut().zip(r.coeffs) {
                    *wi += o * ri;
                }
                if let Some(e) = &mut seg.e {
                    let [_, _, r2] = r.eval_with_derivatives(sph.t2());
                    *e += o * r2;
                }
            }
            seg
        })
        .collect();
    let mut nonpositive_beta = Vec::new();
    // Only given β (fixed, or from speeds) are known positive (checked above); every other
    // method may give β ≤ 0.
    if !matches!(options.method, Method::FixedBeta(_) | Method::Speeds(_)) {
        for (k, s) in segments.iter().enumerate() {
            for (i, (b, reversed)) in s.beta.iter().zip(s.nonpositive_beta()).enumerate() {
                if reversed {
                    if options.mode == Mode::Strict {
                        return Err(TranslationError::NonPositiveBeta {
                            position: 2 * k + i,
                            beta: *b,
                        });
                    }
                    nonpositive_beta.push(NonPositiveBeta {
                        segment: k,
                        position: 2 * k + i,
                        beta: *b,
                    });
                }
            }
        }
    }
    Ok(TranslationalPart {
        segments,
        method: options.method.clone(),
        delta: settings.delta(),
        nonpositive_beta,
    })
}

/// The coupled mode in one family: every segment's local system, assembled and solved
/// for shared β, then each segment built from the global solution.
fn fit_coupled<const K: usize, const S: usize>(
    family: &Family<K, S>,
    inputs: &[SegmentInput],
    settings: &Settings,
) -> Result<Vec<TranslationalSegment>, TranslationError> {
    let in_segment =
        |segment| move |error: SegmentError| TranslationError::Segment { segment, error };
    let models = map_pieces(inputs.len(), |k| {
        family.model(&inputs[k], settings).map_err(in_segment(k))
    })?;
    let blocks: Vec<_> = models.iter().map(|m| &m.system).collect();
    // one floor per position: the less demanding of its two segments' (maths, β floors)
    let mut floors = vec![f64::INFINITY; 2 * inputs.len() + 1];
    for (k, input) in inputs.iter().enumerate() {
        for (i, f) in input.beta_floors().into_iter().enumerate() {
            floors[2 * k + i] = floors[2 * k + i].min(f);
        }
    }
    let x = solve_coupled(&blocks, &floors).map_err(|_| {
        // name the segment whose block is worst conditioned
        let (segment, rcond) = models.iter().map(|m| m.solution.rcond).enumerate().fold(
            (0, f64::INFINITY),
            |best, (k, r)| if r < best.1 { (k, r) } else { best },
        );
        TranslationError::CoupledSingular { segment, rcond }
    })?;
    map_pieces(models.len(), |k| {
        build_member(&inputs[k], &models[k], &x[k], settings).map_err(in_segment(k))
    })
}

#[cfg(test)]
mod tests {
    use super::position_betas;

    #[test]
    fn one_beta_per_position_takes_starts_middles_and_the_last_end() {
        // at the junction (position 2) the segment starting there: 3.5, not 3
        let segments = [[1.0, 2.0, 3.0], [3.5, 4.0, 5.0]];
        assert_eq!(
            position_betas(segments.iter()),
            vec![1.0, 2.0, 3.5, 4.0, 5.0]
        );
        assert_eq!(
            position_betas([[1.0, 2.0, 3.0]].iter()),
            vec![1.0, 2.0, 3.0]
        );
        assert!(position_betas(std::iter::empty::<&[f64; 3]>()).is_empty());
    }
}

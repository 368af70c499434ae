//! Derivative estimates for pose-only input.
//!
//! Only directions matter (the construction absorbs the lengths of the velocity data into
//! its $\varphi_i$, and normalises the tangents). Each estimate is the slope, at the
//! point, of the polynomial interpolating the `STENCIL` nearest points (five when there
//! are at least five positions, otherwise three), parametrised geometrically:
//!
//! - tangents $d_\ell$: centres $C_\ell$ in ℝ³, spacing = chord length $|C_{\ell+1} - C_\ell|$;
//! - velocity quaternions $U_\ell$: the sign-aligned unit quaternions as points of ℝ⁴,
//!   spacing = the rotation angle between consecutive positions; the slope is projected
//!   orthogonally to $Q_\ell$.
//!
//! Why five points for the rotations? The closed form of SPEC (3)–(5) divides
//! determinants of size $O(h^5)$–$O(h^6)$ (positions $h$ apart), and a velocity error
//! $\varepsilon$ moves them by $O(\varepsilon h^3)$. A three-point estimate has
//! $\varepsilon = O(h^2)$, which is not small against that, and in practice it produces
//! degenerate solutions ($\lambda_2 \approx 0$): besides, its slope at an end lies in the
//! span of the segment's own three quaternions, making $\det(Q_1, Q_2, Q_3, U_1)$ vanish
//! identically. The five-point estimate has $\varepsilon = O(h^4)$ and neither defect, so
//! pose-only rotations need at least five positions ([`Error::TooFewToEstimate`]).
//! Tangents have no such sensitivity and use three points when only three are given.
//! Both estimates converge like $h^{\text{points} - 1}$ (tested on the SPEC §6 curves).

use crate::{Error, Field};
use nalgebra::{Quaternion, SVector, Vector3};

/// The slope at every point of the polynomial through the `stencil` nearest points
/// (a window of `stencil` consecutive points containing it, centred where possible),
/// with parameter values the cumulative spacings `h`.
fn lagrange_slopes<const D: usize>(
    p: &[SVector<f64, D>],
    h: &[f64],
    stencil: usize,
) -> Vec<SVector<f64, D>> {
    let n = p.len();
    let m = stencil.min(n);
    let mut s = Vec::with_capacity(n);
    s.push(0.0);
    for hi in h {
        let last = s[s.len() - 1];
        s.push(last + hi);
    }
    (0..n)
        .map(|j| {
            let start = j.saturating_sub(m / 2).min(n - m);
            let nodes = start..start + m;
            // d/ds of the Lagrange basis polynomial of node i, at node j
            let mut slope = SVector::<f64, D>::zeros();
            for i in nodes.clone() {
                let li = if i == j {
                    nodes
                        .clone()
                        .filter(|&k| k != j)
                        .map(|k| 1.0 / (s[j] - s[k]))
                        .sum::<f64>()
                } else {
                    let mut prod = 1.0 / (s[i] - s[j]);
                    for k in nodes.clone().filter(|&k| k != i && k != j) {
                        prod *= (s[j] - s[k]) / (s[i] - s[k]);
                    }
                    prod
                };
                slope += p[i] * li;
            }
            slope
        })
        .collect()
}

/// Spacings from a distance function; zero spacing is an error naming the positions.
fn spacings<T>(items: &[T], field: Field, dist: impl Fn(&T, &T) -> f64) -> Result<Vec<f64>, Error> {
    items
        .windows(2)
        .enumerate()
        .map(|(i, w)| {
            let h = dist(&w[0], &w[1]);
            if h > 0.0 && h.is_finite() {
                Ok(h)
            } else {
                Err(Error::CannotEstimate {
                    position: i,
                    next: i + 1,
                    field,
                })
            }
        })
        .collect()
}

/// Unit tangents of the centre path (chord-length polynomial estimates, five points
/// when available).
///
/// # Errors
/// [`Error::CannotEstimate`] when two consecutive centres coincide or a slope vanishes.
pub fn estimate_tangents(centers: &[Vector3<f64>]) -> Result<Vec<Vector3<f64>>, Error> {
    let h = spacings(centers, Field::Tangent, |a, b| (b - a).norm())?;
    lagrange_slopes(centers, &h, 5)
        .into_iter()
        .enumerate()
        .map(|(i, d)| {
            let n = d.norm();
            if n > 0.0 && n.is_finite() {
                Ok(d / n)
            } else {
                Err(Error::CannotEstimate {
                    position: i,
                    next: (i + 1).min(centers.len() - 1),
                    field: Field::Tangent,
                })
            }
        })
        .collect()
}

/// The rotation angle between two unit quaternions, accurate for small angles.
fn angle_between(a: &Quaternion<f64>, b: &Quaternion<f64>) -> f64 {
    let r = a.conjugate() * b;
    2.0 * r.imag().norm().atan2(r.w.abs())
}

/// Velocity quaternions of the rotation: five-point estimates in ℝ⁴ with the rotation
/// angle as spacing, projected orthogonally to each $Q_\ell$. `rotations` must be unit
/// and sign aligned.
///
/// # Errors
/// [`Error::TooFewToEstimate`] for fewer than five rotations, [`Error::CannotEstimate`]
/// when two consecutive rotations coincide.
pub fn estimate_velocities(rotations: &[Quaternion<f64>]) -> Result<Vec<Quaternion<f64>>, Error> {
    if rotations.len() < 5 {
        return Err(Error::TooFewToEstimate {
            count: rotations.len(),
            needed: 5,
        });
    }
    let h = spacings(rotations, Field::Velocity, angle_between)?;
    let coords: Vec<_> = rotations.iter().map(|q| q.coords).collect();
    Ok(lagrange_slopes(&coords, &h, 5)
        .into_iter()
        .zip(rotations)
        .map(|(v, q)| {
            let u = Quaternion::from(v);
            u - q * q.dot(&u)
        })
        .collect())
}

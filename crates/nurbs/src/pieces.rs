//! A segment's body-point path as rational Bézier pieces with positive weights
//! ([maths §8b](crate::maths#nurbs-export)).
//!
//! The Bernstein coefficients of $r = |q|^2$ are the weights of a segment's path. $r > 0$ on
//! the segment does not force them positive (fits with rotations of one to three radians per
//! key do show a negative one), but a polynomial positive on $\[0, 1\]$ has positive
//! Bernstein coefficients on every piece of a fine enough subdivision: halving until they
//! are gives pieces a CAD system takes.

use nalgebra::Vector4;
use rational_motion_poly::{RationalBezier, bernstein_split};

/// How often [`positive_pieces`] may halve a segment: $2^{20}$ pieces is far beyond any fit
/// (large-rotation fits of three radians per key need one or two halvings).
pub const MAX_SPLIT_DEPTH: usize = 20;

/// A piece of a segment's body-point path: a rational Bézier curve of degree six with
/// positive weights, on the segment's parameter interval `t`.
#[derive(Debug, Clone, PartialEq)]
pub struct BezierPiece {
    /// The segment it belongs to.
    pub segment: usize,
    /// Its interval $[t_0, t_1] \subseteq [0, 1]$ of the segment's parameter (the piece's
    /// own parameter $s \in [0, 1]$ is $t = t_0 + s\,(t_1 - t_0)$).
    pub t: [f64; 2],
    /// The homogeneous control points $(\omega_j P_j, \omega_j)$, $\omega_j > 0$.
    pub homogeneous: [Vector4<f64>; 7],
}

/// The homogeneous control points, as [`join_beziers`](crate::join_beziers) reads them.
impl AsRef<[Vector4<f64>]> for BezierPiece {
    fn as_ref(&self) -> &[Vector4<f64>] {
        &self.homogeneous
    }
}

impl BezierPiece {
    /// The piece as a rational Bézier curve (control points and weights).
    pub fn curve(&self) -> RationalBezier {
        RationalBezier::from_homogeneous(&self.homogeneous)
    }
}

/// [`positive_pieces`] could not make every weight positive: the smallest weight after
/// [`MAX_SPLIT_DEPTH`] halvings ($r$ nearly vanishes on the segment).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightsNotPositive {
    /// The index of the smallest weight in the piece where halving stopped.
    pub index: usize,
    /// That weight.
    pub weight: f64,
}

/// The path of segment `segment`, given by the homogeneous Bernstein control points `h` of
/// its whole parameter interval, as rational Bézier pieces with positive weights: the
/// segment itself when its weights are positive, otherwise halves, quarters, … (de Casteljau
/// on the homogeneous points, [`bernstein_split`]) until every piece's are, in order of `t`.
///
/// # Errors
/// [`WeightsNotPositive`] if [`MAX_SPLIT_DEPTH`] halvings do not make the weights positive.
pub fn positive_pieces(
    segment: usize,
    h: &[Vector4<f64>; 7],
) -> Result<Vec<BezierPiece>, WeightsNotPositive> {
    let mut out = Vec::new();
    let mut stack = vec![(*h, 0.0, 1.0, 0usize)];
    while let Some((piece, t0, t1, depth)) = stack.pop() {
        let worst = piece
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.w.total_cmp(&b.1.w))
            .map_or((0, 0.0), |(i, x)| (i, x.w));
        if worst.1 > 0.0 {
            out.push(BezierPiece {
                segment,
                t: [t0, t1],
                homogeneous: piece,
            });
            continue;
        }
        if depth >= MAX_SPLIT_DEPTH {
            return Err(WeightsNotPositive {
                index: worst.0,
                weight: worst.1,
            });
        }
        let (left, right) = bernstein_split(&piece, 0.5);
        let mid = 0.5 * (t0 + t1);
        // right first: the stack pops the left half next, so pieces come out in order
        stack.push((right, mid, t1, depth + 1));
        stack.push((left, t0, mid, depth + 1));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rational_motion_poly::bernstein_point;

    #[test]
    fn a_negative_weight_is_halved_away_and_the_pieces_cover_the_curve() {
        // weights 1, −0.05, 1, …: the denominator Σ ω_j B_j^6 is positive on [0, 1] (the
        // negative coefficient is outweighed), so halving makes every piece's positive
        let h: [Vector4<f64>; 7] = std::array::from_fn(|j| {
            let w = if j == 1 { -0.05 } else { 1.0 };
            Vector4::new(j as f64 * w, (j as f64).sin() * w, 0.5 * w, w)
        });
        let pieces = positive_pieces(3, &h).unwrap();
        assert!(pieces.len() > 1);
        assert!(pieces.iter().all(|p| p.segment == 3));
        assert!(
            pieces
                .iter()
                .all(|p| p.homogeneous.iter().all(|x| x.w > 0.0))
        );
        assert_eq!(pieces[0].t[0], 0.0);
        assert_eq!(pieces.last().unwrap().t[1], 1.0);
        for w in pieces.windows(2) {
            assert_eq!(w[0].t[1], w[1].t[0]);
        }
        for p in &pieces {
            for s in [0.0, 0.3, 1.0] {
                let t = p.t[0] + s * (p.t[1] - p.t[0]);
                let whole = bernstein_point(&h, t);
                let exact = whole.xyz() / whole.w;
                let on_piece = p.curve().eval(s).coords;
                assert!((on_piece - exact).norm() < 1e-12, "t = {t}");
            }
        }
        // a denominator that vanishes cannot be made positive
        let zero: [Vector4<f64>; 7] =
            std::array::from_fn(|j| Vector4::new(1.0, 0.0, 0.0, j as f64 - 3.0));
        let e = positive_pieces(0, &zero).unwrap_err();
        assert!(e.weight <= 0.0);
    }
}

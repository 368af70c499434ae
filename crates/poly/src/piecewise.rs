//! Piecewise curves on unit knots: which piece a global parameter falls in, and per-piece
//! work, sequential or (feature `parallel`) on rayon's thread pool.

/// The piece and local parameter of a global parameter $u \in [0, N]$ on `pieces` = N
/// unit pieces with integer knots: $k = \lceil u \rceil - 1$ clamped to $[0, N-1]$,
/// $t = u - k$, so an integer $u = k \ge 1$ is the end ($t = 1$) of piece $k - 1$ and
/// $u = 0$ the start of piece 0. `None` for $u \notin [0, N]$ or NaN.
///
/// The one knot convention of the project: the spherical spline and the motion both use it.
#[inline]
pub fn locate(u: f64, pieces: usize) -> Option<(usize, f64)> {
    // every integer here goes through i64: f64 ↔ i64 is one instruction each way, f64 ↔ usize
    // a dozen on x86-64 without AVX-512 (a piece count beyond 2⁶³ is not a motion)
    let n = i64::try_from(pieces).unwrap_or(i64::MAX);
    if !(u >= 0.0 && u <= n as f64) {
        return None;
    }
    // ⌈u⌉ − 1 without libm's ceil (a call on baseline x86-64): truncate, and step back
    // when u is an integer ≥ 1. With u ∈ [0, N] the conversions are exact.
    let i = u as i64;
    let at_knot = i as f64 == u && i > 0;
    let k = (i - i64::from(at_knot)).min(n - 1).max(0);
    Some((k as usize, u - k as f64))
}

/// A global parameter outside the range $[0, N]$ of a piecewise curve (or NaN).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("parameter u = {} is outside the range [0, {segments}]", crate::Shown(*.u))]
pub struct OutOfRange {
    /// The parameter asked for.
    pub u: f64,
    /// The number of pieces N.
    pub segments: usize,
}

/// [`locate`], with an error for parameters outside $[0, N]$.
///
/// # Errors
/// [`OutOfRange`] for $u \notin [0, N]$ or NaN.
#[inline]
pub fn locate_checked(u: f64, pieces: usize) -> Result<(usize, f64), OutOfRange> {
    locate(u, pieces).ok_or(OutOfRange {
        u,
        segments: pieces,
    })
}

/// Applies `f` to the indices `0..count` and collects the results in order. With the
/// `parallel` feature the indices are processed on rayon's pool; either way the error
/// returned is the one of the lowest index, so results do not depend on scheduling.
///
/// # Errors
/// The error of the first (lowest) index for which `f` fails.
pub fn map_pieces<R, E, F>(count: usize, f: F) -> Result<Vec<R>, E>
where
    R: Send,
    E: Send,
    F: Fn(usize) -> Result<R, E> + Sync + Send,
{
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        let results: Vec<Result<R, E>> = (0..count).into_par_iter().map(f).collect();
        results.into_iter().collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        (0..count).map(f).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knots_belong_to_the_piece_they_end() {
        assert_eq!(locate(0.0, 3), Some((0, 0.0)));
        assert_eq!(locate(-0.0, 3), Some((0, 0.0)));
        assert_eq!(locate(0.25, 3), Some((0, 0.25)));
        assert_eq!(locate(1.0, 3), Some((0, 1.0)));
        let (k, t) = locate(1.0 + f64::EPSILON, 3).unwrap();
        assert_eq!(k, 1);
        assert!(t > 0.0 && t < 1e-15);
        assert_eq!(locate(3.0, 3), Some((2, 1.0)));
        assert_eq!(locate(3.0 + 1e-12, 3), None);
        assert_eq!(locate(-1e-300, 3), None);
        assert_eq!(locate(f64::NAN, 3), None);
    }

    #[test]
    fn the_lowest_failing_index_wins() {
        let r: Result<Vec<usize>, usize> =
            map_pieces(10, |k| if k % 4 == 3 { Err(k) } else { Ok(k) });
        assert_eq!(r, Err(3));
        assert_eq!(
            map_pieces::<_, (), _>(4, |k| Ok(k * k)),
            Ok(vec![0, 1, 4, 9])
        );
    }
}

//! Batch evaluation: the parameters of one segment in one tight loop, compiled for the
//! processor's vector instructions.
//!
//! A pose is $q(t)/|q(t)|$ and $w(t)/|q(t)|^2$ ([`MotionSegment::pose`]): two polynomials,
//! a sum of squares, a division and a square root, about 80 floating-point operations on the
//! segment's 44 coefficients. Consecutive parameters on one segment (a run: increasing
//! samples, a log's times, a camera's frames) share those coefficients, so the run's poses
//! are the same operations on different $t$: a loop the compiler vectorises, four poses
//! side by side with x86-64-v3's 256-bit registers (AVX2), two with NEON or SSE2.
//!
//! Each lane runs exactly the scalar operations in their order (Rust never fuses a multiply
//! and an add on its own, and the division and square root are correctly rounded in
//! every lane), so a pose from a batch is [`MotionSegment::pose`]'s to the bit: only where
//! it runs differs.
//!
//! The instruction set is chosen at run time: [`pulp::Arch`] tests the processor once and
//! runs [`WithSimd::with_simd`] compiled for the best set it has. This crate has no
//! `unsafe` (the workspace forbids it): the dispatch's one unsafe call, into code compiled
//! for features the processor was found to have, is pulp's.

use crate::MotionSegment;
use pulp::{Arch, Simd, WithSimd};

/// `out[i] = f(segment, t)` for the `i`-th parameter, with the segment and local parameter
/// of `us[i]` as [`rational_motion_poly::locate`] gives them. The parameters must be in
/// $[0, N]$ (the caller tests them); `us` and `out` have one length.
struct Runs<'a, T, F> {
    segments: &'a [MotionSegment],
    us: &'a [f64],
    out: &'a mut [T],
    f: F,
}

impl<T, F: Fn(&MotionSegment, f64) -> T> WithSimd for Runs<'_, T, F> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) -> Self::Output {
        let Runs {
            segments,
            us,
            out,
            f,
        } = self;
        let n = segments.len();
        let mut i = 0;
        while i < us.len() {
            let Some((k, _)) = rational_motion_poly::locate(us[i], n) else {
                return;
            };
            let Some(segment) = segments.get(k) else {
                return;
            };
            // the run: the parameters after us[i] that `locate` puts on segment k too,
            // u ∈ (k, k + 1] (k + 1 ≤ N); u = k itself is the end of segment k − 1
            let (start, end) = (k as i64 as f64, (k as i64 + 1) as f64);
            let run = us[i + 1..]
                .iter()
                .position(|u| !(*u > start && *u <= end))
                .map_or(us.len(), |j| i + 1 + j);
            // t = u − k exactly as `locate` forms it
            for (u, o) in us[i..run].iter().zip(&mut out[i..run]) {
                *o = f(segment, *u - start);
            }
            i = run;
        }
    }
}

/// `out[i] = f(segment, t)` at every parameter of `us` (in $[0, N]$; same length as `out`),
/// run by run, vectorised where the processor allows: `f` is
/// [`MotionSegment::pose`] or a function of it.
#[inline]
pub(crate) fn eval_into<T>(
    segments: &[MotionSegment],
    us: &[f64],
    out: &mut [T],
    f: impl Fn(&MotionSegment, f64) -> T,
) {
    Arch::new().dispatch(Runs {
        segments,
        us,
        out,
        f,
    });
}

/// `out[i] = f(segments[ks[i]], ts[i])`: the same runs for parameters already located (the
/// time map's pieces), a run being consecutive equal `ks`. Segment indices past the end
/// leave their entry unwritten (the callers never give one).
struct Located<'a, T, F> {
    segments: &'a [MotionSegment],
    ks: &'a [usize],
    ts: &'a [f64],
    out: &'a mut [T],
    f: F,
}

impl<T, F: Fn(&MotionSegment, f64) -> T> WithSimd for Located<'_, T, F> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) -> Self::Output {
        let Located {
            segments,
            ks,
            ts,
            out,
            f,
        } = self;
        let len = ks.len().min(ts.len()).min(out.len());
        let mut i = 0;
        while i < len {
            let k = ks[i];
            let run = ks[i + 1..len]
                .iter()
                .position(|l| *l != k)
                .map_or(len, |j| i + 1 + j);
            if let Some(segment) = segments.get(k) {
                for (t, o) in ts[i..run].iter().zip(&mut out[i..run]) {
                    *o = f(segment, *t);
                }
            }
            i = run;
        }
    }
}

/// `out[i] = f(segments[ks[i]], ts[i])`, run by run, vectorised where the processor allows.
#[inline]
pub(crate) fn eval_located_into<T>(
    segments: &[MotionSegment],
    ks: &[usize],
    ts: &[f64],
    out: &mut [T],
    f: impl Fn(&MotionSegment, f64) -> T,
) {
    Arch::new().dispatch(Located {
        segments,
        ks,
        ts,
        out,
        f,
    });
}

/// `out[s K + j] = segments[s].pose(j/K)` for every segment `s` and `j < K` (`K` =
/// `per_segment` ≥ 1; `out` holds at least $NK$ poses; the caller writes the last).
struct Uniform<'a> {
    segments: &'a [MotionSegment],
    per_segment: usize,
    out: &'a mut [nalgebra::Isometry3<f64>],
}

impl WithSimd for Uniform<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) -> Self::Output {
        let Uniform {
            segments,
            per_segment,
            out,
        } = self;
        let step = 1.0 / per_segment as f64;
        for (segment, out) in segments.iter().zip(out.chunks_exact_mut(per_segment)) {
            for (j, o) in out.iter_mut().enumerate() {
                *o = segment.pose(j as f64 * step);
            }
        }
    }
}

/// The poses at $u = s + j/K$ of [`crate::RationalMotion::sample_uniform_into`] but the
/// last, segment by segment, vectorised where the processor allows.
#[inline]
pub(crate) fn uniform_into(
    segments: &[MotionSegment],
    per_segment: usize,
    out: &mut [nalgebra::Isometry3<f64>],
) {
    Arch::new().dispatch(Uniform {
        segments,
        per_segment: per_segment.max(1),
        out,
    });
}

//! Batch evaluation: the parameters of one segment in one tight loop, compiled for the
//! processor's vector instructions.
//!
//! A pose is $q(t)/|q(t)|$ and $w(t)/|q(t)|^2$ ([`MotionSegment::pose`]): two polynomials,
//! a sum of squares, a division and a square root, about 80 floating-point operations on the
//! segment's 44 coefficients. Consecutive parameters on one segment (a run: increasing
//! samples, a log's times, a camera's frames) share those coefficients, so the run's poses
//! are the same operations on different $t$. The pose kernel ([`pose_lanes`]) holds one $t$
//! per lane of a vector register (four with x86-64-v3's 256-bit registers, AVX2; two with
//! NEON or SSE2) and each coefficient splatted across the lanes once per run ([`Table`]),
//! so that a run's arithmetic is vector instructions with their operands in registers or in
//! one cache line of the stack; the other batches (points, states) leave the vectorising to
//! the compiler.
//!
//! Each lane runs exactly the scalar operations in their order (the same Estrin sums, the
//! same sum of squares; Rust never fuses a multiply and an add on its own, and the division
//! and square root are correctly rounded in every lane), so a pose from a batch is
//! [`MotionSegment::pose`]'s to the bit: only where it runs differs.
//!
//! The instruction set is chosen at run time: [`pulp::Arch`] tests the processor once and
//! runs [`WithSimd::with_simd`] compiled for the best set it has. This crate has no
//! `unsafe` (the workspace forbids it): the dispatch's one unsafe call, into code compiled
//! for features the processor was found to have, is pulp's, and the lanes move between
//! registers and slices through `bytemuck`'s safe casts. Every helper called inside
//! `with_simd` is `#[inline(always)]`: a function that is not inlined is compiled without
//! the features, and each vector operation in it becomes a call.

use crate::MotionSegment;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use pulp::bytemuck;
use pulp::{Arch, Simd, WithSimd};

/// The run starting at `us[i]`: its segment, the segment's index $k$ as a float (the
/// origin of $t = u - k$, exactly as [`rational_motion_poly::locate`] forms it) and the end
/// of the run, the parameters after `us[i]` that `locate` puts on segment $k$ too,
/// $u \in (k, k + 1]$ ($u = k$ itself is the end of segment $k - 1$). Found four at a time
/// without a branch per parameter, then one by one. `None` past the end (or for a
/// parameter outside $[0, N]$, which the callers test first).
#[inline(always)]
fn run_at<'s>(
    segments: &'s [MotionSegment],
    us: &[f64],
    i: usize,
) -> Option<(&'s MotionSegment, f64, usize)> {
    let (k, _) = rational_motion_poly::locate(*us.get(i)?, segments.len())?;
    let segment = segments.get(k)?;
    let (start, end) = (k as i64 as f64, (k as i64 + 1) as f64);
    let on = |u: &f64| *u > start && *u <= end;
    let mut run = i + 1;
    while us
        .get(run..run + 4)
        .is_some_and(|four| four.iter().fold(true, |all, u| all & on(u)))
    {
        run += 4;
    }
    while us.get(run).is_some_and(on) {
        run += 1;
    }
    Some((segment, start, run))
}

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
        let mut i = 0;
        while let Some((segment, start, run)) = run_at(segments, us, i) {
            // t = u − k exactly as `locate` forms it
            for (u, o) in us[i..run].iter().zip(&mut out[i..run]) {
                *o = f(segment, *u - start);
            }
            i = run;
        }
    }
}

/// `out[i] = f(segment, t)` at every parameter of `us` (in $[0, N]$; same length as `out`),
/// run by run, vectorised where the compiler finds it can: `f` is a function of
/// [`MotionSegment::pose`] (a body point) or [`MotionSegment::state`]; poses themselves
/// take [`poses_into`].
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

/// The most lanes the pose kernel takes (AVX-512's eight); an instruction set with more
/// evaluates pose by pose.
const MAX_LANES: usize = 8;

/// One segment's coefficients, each splatted across the lanes: `q[i][k]` is component `i`
/// (nalgebra's order $x, y, z, w$) of the rotation cubic's coefficient of $t^k$, `w[i][k]`
/// component `i` of the numerator's. Formed once per run; 44 vectors, 1.4 KB with AVX2.
struct Table<V> {
    q: [[V; 4]; 4],
    w: [[V; 7]; 3],
}

#[inline(always)]
fn table<S: Simd>(simd: S, segment: &MotionSegment) -> Table<S::f64s> {
    let (q, w) = (&segment.q().coeffs, &segment.w().coeffs);
    Table {
        q: core::array::from_fn(|i| core::array::from_fn(|k| simd.splat_f64s(q[k].coords[i]))),
        w: core::array::from_fn(|i| core::array::from_fn(|k| simd.splat_f64s(w[k][i]))),
    }
}

/// The lanes of `ts` (at most `S::F64_LANES`, at least one) in a register, the last
/// repeated into the lanes past its end (their poses are computed and not written).
#[inline(always)]
fn load<S: Simd>(ts: &[f64]) -> S::f64s {
    if ts.len() == S::F64_LANES {
        return bytemuck::pod_read_unaligned(bytemuck::cast_slice(ts));
    }
    let mut lanes = [ts.last().copied().unwrap_or(0.0); MAX_LANES];
    for (l, t) in lanes.iter_mut().zip(ts) {
        *l = *t;
    }
    bytemuck::pod_read_unaligned(bytemuck::cast_slice(&lanes[..S::F64_LANES]))
}

/// `out[l]` = the pose at the local parameter in lane `l` of `t`, for the lanes `out` has
/// (at most `S::F64_LANES`): [`MotionSegment::pose`]'s operations in its order, lane by lane.
#[inline(always)]
fn pose_lanes<S: Simd>(simd: S, c: &Table<S::f64s>, t: S::f64s, out: &mut [Isometry3<f64>]) {
    let add = |a, b| simd.add_f64s(a, b);
    let mul = |a, b| simd.mul_f64s(a, b);
    // `Poly::eval_estrin`: (c0 + c1 t) + (c2 + c3 t) t² for the cubic, and for the sextic
    // the same plus ((c4 + c5 t) + c6 t²) t⁴
    let t2 = mul(t, t);
    let t4 = mul(t2, t2);
    let cubic = |k: &[S::f64s; 4]| add(add(k[0], mul(k[1], t)), mul(add(k[2], mul(k[3], t)), t2));
    let sextic = |k: &[S::f64s; 7]| {
        let low = add(add(k[0], mul(k[1], t)), mul(add(k[2], mul(k[3], t)), t2));
        let high = add(add(k[4], mul(k[5], t)), mul(k[6], t2));
        add(low, mul(high, t4))
    };
    let [x, y, z, w] = [
        cubic(&c.q[0]),
        cubic(&c.q[1]),
        cubic(&c.q[2]),
        cubic(&c.q[3]),
    ];
    // nalgebra's `norm_squared` of four components: (x² + z²) + (y² + w²)
    let r = add(add(mul(x, x), mul(z, z)), add(mul(y, y), mul(w, w)));
    let inv = simd.div_f64s(simd.splat_f64s(1.0), r);
    let scale = mul(inv, simd.sqrt_f64s(r));
    let v = [
        mul(x, scale),
        mul(y, scale),
        mul(z, scale),
        mul(w, scale),
        mul(sextic(&c.w[0]), inv),
        mul(sextic(&c.w[1]), inv),
        mul(sextic(&c.w[2]), inv),
    ];
    let v: &[f64] = bytemuck::cast_slice(&v);
    let l = S::F64_LANES;
    for (j, o) in out.iter_mut().enumerate() {
        *o = Isometry3::from_parts(
            Translation3::new(v[4 * l + j], v[5 * l + j], v[6 * l + j]),
            UnitQuaternion::new_unchecked(Quaternion::new(
                v[3 * l + j],
                v[j],
                v[l + j],
                v[2 * l + j],
            )),
        );
    }
}

/// `out[i]` = `segment.pose(ts[i] - origin)` for a run on one segment (`ts` and `out` of one
/// length), the lanes side by side. `origin` is the run's segment index ($t = u - k$ exactly
/// as [`rational_motion_poly::locate`] forms it) or 0 for local parameters ($t - 0 = t$).
#[inline(always)]
fn pose_run<S: Simd>(
    simd: S,
    segment: &MotionSegment,
    origin: f64,
    ts: &[f64],
    out: &mut [Isometry3<f64>],
) {
    if S::F64_LANES > MAX_LANES {
        for (t, o) in ts.iter().zip(out) {
            *o = segment.pose(*t - origin);
        }
        return;
    }
    let c = table(simd, segment);
    let origin = simd.splat_f64s(origin);
    for (t, o) in ts.chunks(S::F64_LANES).zip(out.chunks_mut(S::F64_LANES)) {
        pose_lanes(simd, &c, simd.sub_f64s(load::<S>(t), origin), o);
    }
}

/// The poses at parameters `us` (in $[0, N]$; same length as `out`), run by run
/// ([`run_at`]) on the pose kernel.
struct PoseRuns<'a> {
    segments: &'a [MotionSegment],
    us: &'a [f64],
    out: &'a mut [Isometry3<f64>],
}

impl WithSimd for PoseRuns<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> Self::Output {
        let PoseRuns { segments, us, out } = self;
        let mut i = 0;
        while let Some((segment, start, run)) = run_at(segments, us, i) {
            pose_run(simd, segment, start, &us[i..run], &mut out[i..run]);
            i = run;
        }
    }
}

/// The poses at the parameters `us` (in $[0, N]$, tested by the caller; same length as
/// `out`), vectorised where the processor allows.
#[inline]
pub(crate) fn poses_into(segments: &[MotionSegment], us: &[f64], out: &mut [Isometry3<f64>]) {
    Arch::new().dispatch(PoseRuns { segments, us, out });
}

/// `out[i] = segments[ks[i]].pose(ts[i])`: parameters already located (the time map's
/// pieces), a run being consecutive equal `ks`. Segment indices past the end leave their
/// entry unwritten (the callers never give one).
struct Located<'a> {
    segments: &'a [MotionSegment],
    ks: &'a [usize],
    ts: &'a [f64],
    out: &'a mut [Isometry3<f64>],
}

impl WithSimd for Located<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> Self::Output {
        let Located {
            segments,
            ks,
            ts,
            out,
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
                pose_run(simd, segment, 0.0, &ts[i..run], &mut out[i..run]);
            }
            i = run;
        }
    }
}

/// `out[i] = segments[ks[i]].pose(ts[i])`, run by run on the pose kernel.
#[inline]
pub(crate) fn poses_located_into(
    segments: &[MotionSegment],
    ks: &[usize],
    ts: &[f64],
    out: &mut [Isometry3<f64>],
) {
    Arch::new().dispatch(Located {
        segments,
        ks,
        ts,
        out,
    });
}

/// `out[s K + j] = segments[s].pose(j/K)` for every segment `s` and `j < K` (`K` =
/// `per_segment` ≥ 1; `out` holds at least $NK$ poses; the caller writes the last).
struct Uniform<'a> {
    segments: &'a [MotionSegment],
    per_segment: usize,
    out: &'a mut [Isometry3<f64>],
}

impl WithSimd for Uniform<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> Self::Output {
        let Uniform {
            segments,
            per_segment,
            out,
        } = self;
        let step = 1.0 / per_segment as f64;
        if S::F64_LANES > MAX_LANES {
            for (segment, out) in segments.iter().zip(out.chunks_exact_mut(per_segment)) {
                for (j, o) in out.iter_mut().enumerate() {
                    *o = segment.pose(j as f64 * step);
                }
            }
            return;
        }
        for (segment, out) in segments.iter().zip(out.chunks_exact_mut(per_segment)) {
            let c = table(simd, segment);
            for (b, o) in out.chunks_mut(S::F64_LANES).enumerate() {
                // t = j/K as the scalar path forms it, j · (1/K)
                let first = b * S::F64_LANES;
                let ts: [f64; MAX_LANES] = core::array::from_fn(|l| (first + l) as f64 * step);
                pose_lanes(simd, &c, load::<S>(&ts[..S::F64_LANES]), o);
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
    out: &mut [Isometry3<f64>],
) {
    Arch::new().dispatch(Uniform {
        segments,
        per_segment: per_segment.max(1),
        out,
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{FitOptions, HermiteData, Position, RationalMotion, fit};
    use nalgebra::Vector3;

    /// A pose-only fit of a turning, drifting body through 9 positions (8 segments).
    fn motion() -> RationalMotion {
        let positions: Vec<Position> = (0..9)
            .map(|i| {
                let t = i as f64 * 0.4;
                Position::from_quaternion(
                    Vector3::new(t.cos() + 0.1 * t, (0.7 * t).sin(), 0.2 * t * t),
                    *UnitQuaternion::from_euler_angles(0.7 * t, 0.4 * (0.9 * t).cos(), 0.5 * t)
                        .quaternion(),
                )
            })
            .collect();
        fit(&HermiteData::new(&positions).unwrap(), &FitOptions::DEFAULT).unwrap()
    }

    /// Every run length from 1 to 13 on each segment (the kernel's full chunks and every
    /// remainder), a parameter at each segment's start, the end, and a jump back.
    fn parameters(n: usize) -> Vec<f64> {
        let mut us = Vec::new();
        for k in 0..n {
            let run = k % 13 + 1;
            us.extend((0..run).map(|j| k as f64 + j as f64 / run as f64));
        }
        us.extend([n as f64, 0.5, 0.0, n as f64 - 1e-15]);
        us
    }

    /// The three pose batches on one instruction set, against `pose` one by one, to the bit.
    fn same_as_scalar<S: Simd>(simd: S) {
        let m = motion();
        let segments = m.segments();
        let n = segments.len();
        let name = core::any::type_name::<S>();
        let us = parameters(n);
        let mut out = vec![Isometry3::identity(); us.len()];
        PoseRuns {
            segments,
            us: &us,
            out: &mut out,
        }
        .with_simd(simd);
        for (u, pose) in us.iter().zip(&out) {
            assert_eq!(*pose, m.pose(*u).unwrap(), "{name}: u = {u}");
        }
        // located: the segment of each parameter and its local parameter
        let (ks, ts): (Vec<usize>, Vec<f64>) = us
            .iter()
            .map(|u| rational_motion_poly::locate(*u, n).unwrap())
            .unzip();
        let mut located = vec![Isometry3::identity(); us.len()];
        Located {
            segments,
            ks: &ks,
            ts: &ts,
            out: &mut located,
        }
        .with_simd(simd);
        assert_eq!(located, out, "{name}: located");
        for per_segment in [1, 3, 4, 9] {
            let mut uniform = vec![Isometry3::identity(); n * per_segment];
            Uniform {
                segments,
                per_segment,
                out: &mut uniform,
            }
            .with_simd(simd);
            for (i, pose) in uniform.iter().enumerate() {
                let t = (i % per_segment) as f64 * (1.0 / per_segment as f64);
                assert_eq!(*pose, segments[i / per_segment].pose(t), "{name}: {i}");
            }
        }
    }

    #[test]
    fn the_pose_kernel_is_pose_to_the_bit_at_every_lane_count() {
        // pulp's portable types: one, two, four and eight lanes in plain f64 arithmetic,
        // the widths of the baseline, SSE2 or NEON, AVX2 and AVX-512
        same_as_scalar(pulp::Scalar::new());
        same_as_scalar(pulp::Scalar128b);
        same_as_scalar(pulp::Scalar256b);
        same_as_scalar(pulp::Scalar512b);
        // and the instruction set this processor has
        struct Native;
        impl WithSimd for Native {
            type Output = ();
            #[inline(always)]
            fn with_simd<S: Simd>(self, simd: S) {
                same_as_scalar(simd);
            }
        }
        Arch::new().dispatch(Native);
    }
}

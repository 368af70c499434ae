//! The fitted motion and its evaluation.

use crate::{
    Error, FitInfo, JunctionDiagnostics, KeyDiagnostics, Layout, Method, SegmentDiagnostics,
};
use nalgebra::{Isometry3, Matrix3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rational_motion_poly::{OutOfRange, Poly, Poly3, Quotient, Shown, angle_between, locate};
use rational_motion_quat::{
    QuatPoly, angular_velocity_body, angular_velocity_fixed, chi_derivative, rotation_angle,
    split_tangent,
};
use rational_motion_time::TimeMap;

/// One segment of a rational motion on its local parameter $t \in \[0, 1\]$: the cubic
/// $q(t)$, the numerator $w(t)$ and the denominator $r(t) = |q(t)|^2$. The rotation is
/// $\chi(q) = M(q)/r$, the centre $c = w/r$, and a body point $\hat p$ moves on the
/// rational curve $(w + M(q)\hat p)/r$ of degree six ([maths §1](crate::maths#kinematic-map)).
/// 44 f64 (352 bytes).
///
/// $r$ is kept with $q$ for evaluation, so the fields are private: [`MotionSegment::new`]
/// forms $r$ from $q$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionSegment {
    q: QuatPoly<4>,
    w: Poly3<7>,
    r: Poly<7>,
}

/// What a key-layout motion is built from ([maths §12](crate::maths#key-nodes)): per
/// position its knot $s_k$, unit key $Q_k$, the rotation spline's slope $m_k$, its centre
/// $C_k$ and the centre spline's slope $v_k$ (slopes per unit of the knots' parameter: per
/// time unit when the knots are the times). Segment $k$ is the cubic
/// [`key_segment`](rational_motion_spherical::key_segment) of $Q_k, m_k, Q_{k+1}, m_{k+1}$
/// over $h_k = s_{k+1} - s_k$ and the numerator
/// [`key_centre_numerator`](rational_motion_translation::key_centre_numerator) of $C_k, v_k,
/// C_{k+1}, v_{k+1}$ over it: what the fit builds and what the motion file (version 4) keeps,
/// 15 numbers a position instead of a segment's 44 coefficients.
///
/// An interval whose centre $c = w/r$ strays from the spline by more than
/// [`PIECE_DEVIATION`] of its extent is cut into up to [`MAX_PIECES`] segments, each the
/// same cubics restricted to a piece of the interval ([maths (K8)](crate::maths#eq-k8)):
/// [`KeyNodes::pieces`].
///
/// The fields are private: the knots increase strictly, there is one of each per position,
/// and a piece count (2 … [`MAX_PIECES`]) per interval or none.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyNodes {
    knots: Vec<f64>,
    rotations: Vec<Quaternion<f64>>,
    rotation_slopes: Vec<Quaternion<f64>>,
    centres: Vec<Vector3<f64>>,
    centre_slopes: Vec<Vector3<f64>>,
    /// Per interval, how many segments it is cut into; empty where every interval is one.
    pieces: Vec<u8>,
}

/// How far the centre $c = w/r$ of a key-layout segment may stray from the centre's
/// spline $s$, relative to the interval's extent $\max(|C_{k+1} - C_k|, h|v_k|, h|v_{k+1}|)$,
/// before the interval is cut into pieces ([maths (K8)](crate::maths#eq-k8)): $10^{-4}$. On
/// recorded logs most intervals stray by $10^{-8}$–$10^{-5}$ of their extent, a tracking gap
/// (an interval of seconds among hundredths) by up to a tenth, which made the centre worse
/// than the spline (SciPy's `CubicSpline`) there. Cutting moves the centre by at most its
/// own deviation, so a cut that noise turns on or off changes the motion by at most this
/// fraction of the interval's extent.
pub const PIECE_DEVIATION: f64 = 1e-4;

/// How close to the spline the pieces of a cut interval bring the centre, relative to the
/// interval's extent ([maths (K8)](crate::maths#eq-k8)): $10^{-6}$, as few pieces as reach it
/// (at most [`MAX_PIECES`]).
pub const PIECE_TARGET: f64 = 1e-6;

/// The most segments one interval is cut into: the deviation falls with the sixth power of
/// the pieces' length ([maths (K8)](crate::maths#eq-k8)), so eight divide it by about
/// $8^6 \approx 2.6 \cdot 10^5$.
pub const MAX_PIECES: usize = 8;

impl KeyNodes {
    /// The nodes from their parts, one per position (what the fit and the file reader have;
    /// the reader checks the counts and the knots first).
    pub(crate) fn new(
        knots: Vec<f64>,
        rotations: Vec<Quaternion<f64>>,
        rotation_slopes: Vec<Quaternion<f64>>,
        centres: Vec<Vector3<f64>>,
        centre_slopes: Vec<Vector3<f64>>,
    ) -> Self {
        Self {
            knots,
            rotations,
            rotation_slopes,
            centres,
            centre_slopes,
            pieces: Vec::new(),
        }
    }

    /// With the intervals' piece counts (what a motion file holds): `pieces[k]` segments
    /// over interval `k`. The reader checks them first ([`KeyNodes::check_pieces`]).
    #[cfg(feature = "serde")] // the motion file's reader alone
    pub(crate) fn with_pieces(mut self, mut pieces: Vec<u8>) -> Self {
        if pieces.iter().all(|m| *m <= 1) {
            pieces.clear();
        }
        self.pieces = pieces;
        self
    }

    /// Per interval, how many segments it is cut into ([maths (K8)](crate::maths#eq-k8));
    /// empty where every interval is one segment (most motions).
    pub fn pieces(&self) -> &[u8] {
        &self.pieces
    }

    /// How many segments interval `k` is cut into (1 for most).
    pub fn interval_pieces(&self, k: usize) -> usize {
        self.pieces.get(k).map_or(1, |m| usize::from(*m).max(1))
    }

    /// Why the piece counts cannot be this motion's (a file's): a count per interval, each
    /// from 1 to [`MAX_PIECES`], and pieces whose knots increase strictly.
    #[cfg(feature = "serde")] // the motion file's reader alone
    pub(crate) fn check_pieces(&self) -> Result<(), &'static str> {
        if self.pieces.is_empty() {
            return Ok(());
        }
        if self.pieces.len() + 1 != self.knots.len() {
            return Err("the piece counts are one per interval between positions");
        }
        for (k, m) in self.pieces.iter().enumerate() {
            let m = usize::from(*m);
            if !(1..=MAX_PIECES).contains(&m) {
                return Err("an interval is cut into 1 to 8 pieces (MAX_PIECES)");
            }
            if !self.has_room(k, m) {
                return Err("an interval's pieces must have increasing knots");
            }
        }
        Ok(())
    }

    /// The intervals cut into pieces and how many each, `(interval, pieces)` in increasing
    /// order (what the motion file lists).
    pub fn cut_intervals(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.pieces
            .iter()
            .enumerate()
            .filter(|(_, m)| **m > 1)
            .map(|(k, m)| (k, usize::from(*m)))
    }

    /// The knots of every segment's ends: the positions' knots with the pieces' between
    /// them (what a timed motion's time map passes through, one piece per segment).
    pub fn segment_knots(&self) -> Vec<f64> {
        if self.pieces.is_empty() {
            return self.knots.clone();
        }
        let mut out = Vec::with_capacity(self.knots.len() + self.pieces.len());
        for k in 0..self.knots.len() - 1 {
            let m = self.interval_pieces(k);
            let knots = self.piece_knots(k, m);
            out.extend_from_slice(&knots[..m]);
        }
        out.extend(self.knots.last());
        out
    }

    /// The time map of timed knots: the line through [`KeyNodes::segment_knots`], one piece
    /// per segment ([maths (K8)](crate::maths#eq-k8)), as the fit of cut intervals and the
    /// motion file's reader both form it.
    pub(crate) fn time_map(&self) -> Result<Option<TimeMap>, String> {
        rational_motion_spherical::Knots::from_times(&self.segment_knots())
            .map_err(|e| e.to_string())?
            .time_map()
            .map_err(|e| e.to_string())
    }

    /// The knots of interval `k` cut into `m` equal pieces: $s_k + h_k\,j/m$ for
    /// $0 < j < m$ between $s_k$ and $s_{k+1}$ themselves.
    fn piece_knots(&self, k: usize, m: usize) -> [f64; MAX_PIECES + 1] {
        let (s0, s1) = (self.knots[k], self.knots[k + 1]);
        let h = s1 - s0;
        let mut out = [s1; MAX_PIECES + 1];
        out[0] = s0;
        for (j, o) in out.iter_mut().enumerate().take(m).skip(1) {
            *o = s0 + h * (j as f64 / m as f64);
        }
        out
    }

    /// Whether interval `k` has room for `m` pieces: their knots increase strictly.
    fn has_room(&self, k: usize, m: usize) -> bool {
        self.piece_knots(k, m)[..=m].windows(2).all(|w| w[1] > w[0])
    }

    /// The segments over the intervals, each cut into its pieces: what the motion is.
    #[cfg(feature = "serde")] // the motion file's reader alone
    pub(crate) fn segments(&self) -> Vec<MotionSegment> {
        let intervals = self.knots.len().saturating_sub(1);
        let mut out = Vec::with_capacity(intervals + self.pieces.len());
        for k in 0..intervals {
            let m = self.interval_pieces(k);
            push_pieces(&self.piece_nodes(k, m)[..=m], &mut out);
        }
        out
    }

    /// The fit's segments: each interval as one segment, or where its centre strays from
    /// the spline by more than [`PIECE_DEVIATION`] of the interval's extent, in as few
    /// pieces (up to [`MAX_PIECES`]) as bring every piece within [`PIECE_TARGET`] of it.
    /// The counts are kept ([`KeyNodes::pieces`]).
    pub(crate) fn fit_segments(&mut self) -> Vec<MotionSegment> {
        let intervals = self.knots.len().saturating_sub(1);
        let mut out = Vec::with_capacity(intervals);
        let mut pieces: Vec<u8> = Vec::new();
        let mut tried = Vec::with_capacity(MAX_PIECES);
        for k in 0..intervals {
            let ends = [self.node(k), self.node(k + 1)];
            let one = node_segment(&ends[0], &ends[1]);
            let extent = self.extent(k);
            let (limit, target) = (PIECE_DEVIATION * extent, PIECE_TARGET * extent);
            let mut chosen = 1;
            if limit > 0.0
                && limit.is_finite()
                && !(stray(std::slice::from_ref(&one), &ends) <= limit)
            {
                for m in 2..=MAX_PIECES {
                    if !self.has_room(k, m) {
                        break;
                    }
                    chosen = m;
                    let nodes = self.piece_nodes(k, m);
                    tried.clear();
                    push_pieces(&nodes[..=m], &mut tried);
                    if stray(&tried, &nodes[..=m]) <= target {
                        break;
                    }
                }
            }
            if chosen == 1 {
                out.push(one);
            } else {
                if pieces.is_empty() {
                    pieces = vec![1; intervals];
                }
                pieces[k] = chosen as u8;
                // room for these pieces and one segment per interval left, and an eighth
                // more: the vector's own doubling would leave up to N spare segments
                // allocated (352 bytes each) for a few cut intervals
                let need = tried.len() + (intervals - k - 1);
                if out.capacity() - out.len() < need {
                    out.reserve_exact(need + out.len() / 8);
                }
                // the pieces tried last are the chosen ones
                out.append(&mut tried);
            }
        }
        self.pieces = pieces;
        out
    }

    /// The extent of interval `k`'s centre cubic: $\max(|C_{k+1} - C_k|, h|v_k|, h|v_{k+1}|)$,
    /// the size of its Hermite data (the control polygon's legs, up to a factor of three).
    fn extent(&self, k: usize) -> f64 {
        let h = self.knots[k + 1] - self.knots[k];
        (self.centres[k + 1] - self.centres[k])
            .norm()
            .max(h * self.centre_slopes[k].norm())
            .max(h * self.centre_slopes[k + 1].norm())
    }

    /// Position `l`'s node.
    fn node(&self, l: usize) -> Node {
        Node {
            knot: self.knots[l],
            rotation: self.rotations[l],
            rotation_slope: self.rotation_slopes[l],
            centre: self.centres[l],
            centre_slope: self.centre_slopes[l],
        }
    }

    /// The nodes `0 … m` of interval `k` cut into `m` pieces (the rest of the array
    /// unused): the interval's own nodes at `0` and `m`, and between them, at the knots of
    /// [`KeyNodes::piece_knots`], the rotation cubic's value and slope and the centre
    /// cubic's (per unit of the knots).
    fn piece_nodes(&self, k: usize, m: usize) -> [Node; MAX_PIECES + 1] {
        let mut out = [self.node(k + 1); MAX_PIECES + 1];
        out[0] = self.node(k);
        if m > 1 {
            let knots = self.piece_knots(k, m);
            let h = self.knots[k + 1] - self.knots[k];
            let q = rational_motion_spherical::key_segment(
                &self.rotations[k],
                &self.rotation_slopes[k],
                &self.rotations[k + 1],
                &self.rotation_slopes[k + 1],
                h,
            );
            // the centre cubic about the interval's middle (its digits kept far from the
            // origin)
            let origin = (self.centres[k] + self.centres[k + 1]) * 0.5;
            let s: Poly3<4> = Poly::cubic_hermite(
                self.centres[k] - origin,
                self.centre_slopes[k] * h,
                self.centres[k + 1] - origin,
                self.centre_slopes[k + 1] * h,
            );
            for (j, o) in out.iter_mut().enumerate().take(m).skip(1) {
                let t = (knots[j] - self.knots[k]) / h;
                let [qv, dq, _] = q.eval_with_derivatives(t);
                let [c, dc, _] = s.eval_with_derivatives(t);
                *o = Node {
                    knot: knots[j],
                    rotation: qv,
                    rotation_slope: dq / h,
                    centre: origin + c,
                    centre_slope: dc / h,
                };
            }
        }
        out
    }

    /// The knots $s_k$: the key times, or the sums of the step sizes.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The unit keys $Q_k$ (with the fit's sign choices).
    pub fn rotations(&self) -> &[Quaternion<f64>] {
        &self.rotations
    }

    /// The rotation spline's slopes $m_k = dq/ds$ at the knots.
    pub fn rotation_slopes(&self) -> &[Quaternion<f64>] {
        &self.rotation_slopes
    }

    /// The centres $C_k$.
    pub fn centres(&self) -> &[Vector3<f64>] {
        &self.centres
    }

    /// The centre spline's slopes $v_k$ at the knots: the centre's velocity there (per time
    /// unit with times).
    pub fn centre_slopes(&self) -> &[Vector3<f64>] {
        &self.centre_slopes
    }
}

/// A key-layout node: a knot with the rotation's key and slope and the centre and its
/// slope there (a position's, or one between the pieces of a cut interval).
#[derive(Debug, Clone, Copy)]
struct Node {
    knot: f64,
    rotation: Quaternion<f64>,
    rotation_slope: Quaternion<f64>,
    centre: Vector3<f64>,
    centre_slope: Vector3<f64>,
}

/// The segment between nodes `a` and `b`: the cubic
/// [`key_segment`](rational_motion_spherical::key_segment) of their keys and slopes over
/// $h = s_b - s_a$ and the numerator
/// [`key_centre_numerator`](rational_motion_translation::key_centre_numerator) over it.
fn node_segment(a: &Node, b: &Node) -> MotionSegment {
    let h = b.knot - a.knot;
    let q = rational_motion_spherical::key_segment(
        &a.rotation,
        &a.rotation_slope,
        &b.rotation,
        &b.rotation_slope,
        h,
    );
    let w = rational_motion_translation::key_centre_numerator(
        a.centre,
        a.centre_slope,
        b.centre,
        b.centre_slope,
        h,
        &q,
    );
    MotionSegment::new(q, w)
}

/// The segments between consecutive `nodes`, pushed onto `out`: an interval whole, or its
/// pieces, which restrict the interval's cubics to them.
fn push_pieces(nodes: &[Node], out: &mut Vec<MotionSegment>) {
    out.extend(nodes.windows(2).map(|w| node_segment(&w[0], &w[1])));
}

/// The largest [`centre_deviation`] of `segments`, segment `j` between `nodes[j]` and
/// `nodes[j + 1]`.
fn stray(segments: &[MotionSegment], nodes: &[Node]) -> f64 {
    segments
        .iter()
        .zip(nodes.windows(2))
        .fold(0.0f64, |d, (segment, w)| {
            let (a, b) = (&w[0], &w[1]);
            let h = b.knot - a.knot;
            d.max(centre_deviation(
                segment,
                a.centre,
                a.centre_slope,
                b.centre,
                b.centre_slope,
                h,
            ))
        })
}

/// How far a key-layout segment's centre $c = w/r$ strays from the centre cubic $s$ of
/// its Hermite data (`c0`, `v0`, `c1`, `v1` over `h`): the largest $|c - s|$ at
/// $t = 1/4, 1/2, 3/4$. The difference is $b(\gamma - p)/r$ ([maths (K5)](crate::maths#eq-k5))
/// with $b = t^3(1-t)^3$, largest at the middle, times a cubic: where the cubic is linear
/// through zero at the middle (the worst a sample at $1/2$ can miss), $t = 1/4$ still sees
/// 89 % of the peak. Three samples, not more: this runs on every interval of every fit.
fn centre_deviation(
    segment: &MotionSegment,
    c0: Vector3<f64>,
    v0: Vector3<f64>,
    c1: Vector3<f64>,
    v1: Vector3<f64>,
    h: f64,
) -> f64 {
    let origin = (c0 + c1) * 0.5;
    let s: Poly3<4> = Poly::cubic_hermite(c0 - origin, v0 * h, c1 - origin, v1 * h);
    [0.25, 0.5, 0.75].into_iter().fold(0.0f64, |m, t| {
        let d = (segment.center_value(t) - origin - s.eval(t)).norm();
        // a non-finite deviation counts as the largest
        if d.is_nan() { f64::INFINITY } else { m.max(d) }
    })
}

/// A point of the motion: where the body is, how it moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// The pose.
    pub pose: Isometry3<f64>,
    /// The centre's velocity $c'(u)$.
    pub linear_velocity: Vector3<f64>,
    /// The angular velocity in the fixed frame.
    pub angular_velocity: Vector3<f64>,
}

impl State {
    /// The velocity of the body point `p` (body coordinates) in this state:
    /// $c' + \omega \times R\hat p$ ([maths §1](crate::maths#velocity): $R' = [\omega]_\times R$
    /// for the fixed-frame angular velocity), in the state's unit of time (per unit of $u$
    /// from [`RationalMotion::state`], per time unit from
    /// [`RationalMotion::state_at_time`]). The same vector as
    /// [`RationalMotion::point_velocity`] to rounding (a few units of the last place of the
    /// speeds), without evaluating the segment again: a batch of states
    /// ([`RationalMotion::states_into`]) gives every point's velocity at the cost of a cross
    /// product.
    ///
    /// ```
    /// use rational_motion::{FitOptions, HermiteData, Position, fit};
    /// use rational_motion::nalgebra::{Point3, UnitQuaternion, Vector3};
    /// let keys: Vec<Position> = (0..5)
    ///     .map(|i| {
    ///         let t = f64::from(i);
    ///         Position::new(Vector3::new(t, t * t, 0.0), UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3 * t))
    ///     })
    ///     .collect();
    /// let m = fit(&HermiteData::new(&keys).unwrap(), &FitOptions::DEFAULT).unwrap();
    /// let p = Point3::new(0.5, -0.2, 0.1);
    /// let fast = m.state(2.5).unwrap().point_velocity(&p);
    /// let direct = m.point_velocity(2.5, p).unwrap();
    /// assert!((fast - direct).norm() <= 1e-14 * direct.norm());
    /// ```
    pub fn point_velocity(&self, p: &Point3<f64>) -> Vector3<f64> {
        self.linear_velocity
            + self
                .angular_velocity
                .cross(&(self.pose.rotation * p.coords))
    }
}

impl MotionSegment {
    /// The segment with cubic `q` and centre numerator `w` (monomial coefficients in the
    /// local parameter); $r = |q|^2$ is formed here.
    pub fn new(q: QuatPoly<4>, w: Poly3<7>) -> Self {
        Self {
            q,
            w,
            r: q.norm_squared(),
        }
    }

    /// The cubic quaternion curve $q(t)$.
    pub fn q(&self) -> &QuatPoly<4> {
        &self.q
    }

    /// The numerator $w(t)$ of the centre (degree ≤ 6).
    pub fn w(&self) -> &Poly3<7> {
        &self.w
    }

    /// The denominator $r(t) = |q(t)|^2$ (degree 6).
    pub fn r(&self) -> &Poly<7> {
        &self.r
    }

    /// The pose at local `t`: rotation $q/|q|$ and translation $w/|q|^2$.
    #[inline]
    pub fn pose(&self, t: f64) -> Isometry3<f64> {
        // Estrin's scheme: a pose waits for the depth of the dependency chain (three
        // multiply-adds), not for the number of operations (six in Horner)
        let q = self.q.eval_estrin(t);
        let w = self.w.eval_estrin(t);
        // 1/r and √r are independent, so the division and the square root overlap
        // instead of the square root waiting for the division: 1/|q| = √r · (1/r)
        let r = q.norm_squared();
        let (inv, root) = (1.0 / r, r.sqrt());
        Isometry3::from_parts(
            Translation3::from(w * inv),
            UnitQuaternion::new_unchecked(q * (inv * root)),
        )
    }

    /// $q$, $q'$, the centre $c = w/r$ and its derivative $c'$ at local `t`, by the
    /// [quotient rule](crate::maths#quotient-rule) with $r' = 2\,q\cdot q'$: what the
    /// evaluators below share.
    #[inline]
    fn with_centre(
        &self,
        t: f64,
    ) -> (Quaternion<f64>, Quaternion<f64>, Vector3<f64>, Vector3<f64>) {
        let [q, dq, _] = self.q.eval_with_derivatives(t);
        let [w0, w1, _] = self.w.eval_with_derivatives(t);
        // r and r' from r's own coefficients: 2 q·q' would carry the rounding of q·q'
        // (about ε|q||q'|) into c' multiplied by |c|, which far from the origin (a motion at
        // 1e9) is larger than the velocity's own digits
        let r = self.r.eval_with_derivatives(t);
        let [c, dc] = Quotient::new(r).apply_first([w0, w1]);
        (q, dq, c, dc)
    }

    /// The centre $c = w/r$ at local `t` alone: the same number as [`MotionSegment::center`]'s
    /// first (the same Horner sums of $w$ and $r$, and $w \cdot (1/r)$), without $q$, $q'$
    /// and the derivatives, for a caller that samples the path (the plausibility checks
    /// take 65 samples a segment, which with the derivatives cost four times the fit).
    #[inline]
    pub fn center_value(&self, t: f64) -> Vector3<f64> {
        self.w.eval(t) * (1.0 / self.r.eval(t))
    }

    /// The centre $c$ and its derivative $c'$ at local `t`.
    #[inline]
    pub fn center(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (_, _, c, dc) = self.with_centre(t);
        (c, dc)
    }

    /// Position, velocity and angular velocity at local `t`. The pose is exactly
    /// [`MotionSegment::pose`]'s (its own evaluation scheme, so the two agree to the bit).
    pub fn state(&self, t: f64) -> State {
        let (q, dq, _, dc) = self.with_centre(t);
        State {
            pose: self.pose(t),
            linear_velocity: dc,
            angular_velocity: angular_velocity_fixed(&q, &dq),
        }
    }

    /// A bound on the rounding of the centre $c = w/r$ at local `t` (absolute, Euclidean), as
    /// [`MotionSegment::center_value`], [`MotionSegment::center`] and the pose's translation
    /// evaluate it: the unit roundoff times the sizes the quotient is formed from,
    /// $\sum_i \lvert w_i\rvert t^i + \lvert c\rvert\,\max\bigl(\sum_i \lvert r_i\rvert t^i,
    /// (\sum_i \lvert q_i\rvert t^i)^2\bigr)$, over $r$
    /// ([maths §2](crate::maths#centre-rounding)). A cubic through noisy rotations can have
    /// coefficients far larger than its values, and far from the origin this bound is then
    /// many ulps of the coordinates: distances below it are rounding, not motion.
    pub fn center_rounding(&self, t: f64) -> f64 {
        let (mut w, mut r, mut q, mut power) = (0.0, 0.0, 0.0, 1.0);
        for i in 0..7 {
            w += self.w.coeffs[i].norm() * power;
            r += self.r.coeffs[i].abs() * power;
            if let Some(qi) = self.q.coeffs.get(i) {
                q += qi.norm() * power;
            }
            power *= t;
        }
        // r's size as its own coefficients give it and as |q|² formed from q's value gives
        // it (the pose's route, [`MotionSegment::pose`])
        let c = self.center_value(t);
        8.0 * f64::EPSILON * (w + c.norm() * r.max(q * q)) / self.r.eval(t)
    }

    /// A bound on the rounding of the centre's velocity $c' = (w' - c\,r')/r$ at local `t`
    /// (absolute): the unit roundoff times the sizes the two terms are formed from,
    /// $\sum_i i\lvert w_i\rvert t^{i-1} + \lvert c\rvert \sum_i i\lvert r_i\rvert t^{i-1}$, over $r$.
    /// Far from the origin $w' \approx T r'$ and the subtraction cancels: this is what is left.
    pub fn velocity_rounding(&self, t: f64) -> f64 {
        let (mut dw, mut dr, mut power) = (0.0, 0.0, 1.0);
        for i in 1..7 {
            dw += i as f64 * self.w.coeffs[i].amax() * power;
            dr += i as f64 * self.r.coeffs[i].abs() * power;
            power *= t;
        }
        let (c, _) = self.center(t);
        8.0 * f64::EPSILON * (dw + c.amax() * dr) / self.r.eval(t)
    }

    /// The velocity of the body point `p` at local `t`: $c' + R'\hat p$
    /// ([maths §1](crate::maths#velocity)).
    pub fn point_velocity(&self, t: f64, p: &Point3<f64>) -> Vector3<f64> {
        let (q, dq, _, dc) = self.with_centre(t);
        dc + chi_derivative(&q, &dq) * p.coords
    }
}

/// A rational spline motion of degree six on $\[0, N\]$ with integer knots: segment $k$
/// (0-based) on $\[k, k+1\]$, local parameter $t = u - k$; an integer $u = k$ belongs to the
/// end of segment $k - 1$ ([maths §3](crate::maths#problem)).
///
/// Its segments lie over the positions in one of two ways ([`RationalMotion::layout`]): in
/// the key layout segment $k$ runs from position $k$ to $k + 1$; in the triple layout (the
/// source's) it interpolates positions $2k, 2k+1, 2k+2$ at $u = k, k + t_2, k + 1$.
/// [`RationalMotion::key_parameters`] gives every position's $u$ either way.
#[derive(Debug, Clone, PartialEq)]
pub struct RationalMotion {
    segments: Vec<MotionSegment>,
    /// One per segment in the triple layout; empty in the key layout.
    diagnostics: Vec<SegmentDiagnostics>,
    /// The key layout's record; `None` in the triple layout.
    keys: Option<KeyDiagnostics>,
    /// What the key layout's segments are built from; `None` in the triple layout and for
    /// a motion read from a version 3 file (which holds the segments themselves).
    nodes: Option<KeyNodes>,
    /// Whether the last segment's middle point is an auxiliary pose, not one of the
    /// positions (a triple-layout fit of an even count, [maths (K7)](crate::maths#eq-k7)).
    auxiliary_middle: bool,
    /// In the key layout with intervals cut into pieces ([maths (K8)](crate::maths#eq-k8)):
    /// the segment each position starts, the last position's being N (so position ℓ sits at
    /// $u = $ `offsets[ℓ]`); empty where every interval is one segment.
    offsets: Vec<usize>,
    info: FitInfo,
    /// τ ↦ u, when the positions had times.
    time_map: Option<TimeMap>,
}

impl RationalMotion {
    /// Assembles a motion from its parts (what [`fit`](crate::fit) and the file reader
    /// do); `diagnostics` has one entry per segment.
    pub(crate) fn from_parts(
        segments: Vec<MotionSegment>,
        diagnostics: Vec<SegmentDiagnostics>,
        info: FitInfo,
    ) -> Self {
        Self {
            segments,
            diagnostics,
            keys: None,
            nodes: None,
            auxiliary_middle: false,
            offsets: Vec::new(),
            info,
            time_map: None,
        }
    }

    /// A key-layout motion from its segments (one per interval between positions) and the
    /// fit's record.
    pub(crate) fn from_key_parts(
        segments: Vec<MotionSegment>,
        keys: KeyDiagnostics,
        info: FitInfo,
    ) -> Self {
        Self {
            segments,
            diagnostics: Vec::new(),
            keys: Some(keys),
            nodes: None,
            auxiliary_middle: false,
            offsets: Vec::new(),
            info,
            time_map: None,
        }
    }

    /// A key-layout motion built from its nodes, one segment per interval
    /// ([`KeyNodes::segment`]): what the fit and a version 4 file give.
    #[cfg(feature = "serde")] // the motion file's reader alone
    pub(crate) fn from_key_nodes(nodes: KeyNodes, keys: KeyDiagnostics, info: FitInfo) -> Self {
        let segments = nodes.segments();
        Self::from_key_nodes_and_segments(nodes, segments, keys, info)
    }

    /// [`RationalMotion::from_key_nodes`] with the segments already formed from the nodes
    /// (the fit, which chose the pieces by forming them: [`KeyNodes::fit_segments`]).
    pub(crate) fn from_key_nodes_and_segments(
        nodes: KeyNodes,
        segments: Vec<MotionSegment>,
        keys: KeyDiagnostics,
        info: FitInfo,
    ) -> Self {
        let mut motion = Self::from_key_parts(segments, keys, info);
        if !nodes.pieces.is_empty() {
            let mut first = 0;
            motion.offsets = (0..nodes.knots.len())
                .map(|k| {
                    let at = first;
                    first += nodes.interval_pieces(k);
                    at
                })
                .collect();
        }
        motion.nodes = Some(nodes);
        motion
    }

    /// In the key layout, the segment that position `l` starts (`l` itself where no
    /// interval is cut into pieces; the last position's is N).
    pub(crate) fn position_segment(&self, l: usize) -> usize {
        self.offsets.get(l).copied().unwrap_or(l)
    }

    /// The interval between positions that segment `k` lies on (in the key layout; `k`
    /// itself where no interval is cut into pieces).
    fn interval_of_segment(&self, k: usize) -> usize {
        if self.offsets.is_empty() {
            k
        } else {
            self.offsets.partition_point(|o| *o <= k).saturating_sub(1)
        }
    }

    /// With a time map (a fit of timed positions, or a version 2 or 3 file): one point per
    /// position at its [`RationalMotion::key_parameters`] (so piece $\ell$ of the map lies on
    /// segment $\ell$ in the key layout and $\ell/2$ in the triple layout, what
    /// [`RationalMotion::at_time`] relies on).
    pub(crate) fn with_time_map(mut self, map: TimeMap) -> Self {
        self.time_map = Some(map);
        self
    }

    /// A triple-layout motion whose last segment's middle point is the auxiliary pose of
    /// [maths (K7)](crate::maths#eq-k7) rather than a position: the positions are those of
    /// every segment's three points but that one. `flipped` are the positions' sign flips;
    /// the β of the fixed and speeds methods lose the auxiliary point's, and its velocity
    /// counts as chosen.
    pub(crate) fn with_auxiliary_middle(mut self, flipped: Vec<usize>) -> Self {
        self.auxiliary_middle = true;
        self.info.flipped = flipped;
        let aux = 2 * self.segments.len() - 1;
        if let Method::FixedBeta(Some(b)) | Method::Speeds(Some(b)) = &mut self.info.method
            && aux < b.len()
        {
            b.remove(aux);
        }
        if let Some(d) = self.diagnostics.last_mut() {
            d.velocity_sources[1] = rational_motion_spherical::VelocitySource::Chosen;
        }
        self
    }

    /// Whether the last segment's middle point is an auxiliary pose, not a position (an
    /// even count of timed positions with every velocity given, fitted in the triple layout
    /// by [maths (K7)](crate::maths#eq-k7)).
    pub fn auxiliary_middle(&self) -> bool {
        self.auxiliary_middle
    }

    /// The position that point `i` (0: start, 1: middle, 2: end) of triple-layout segment
    /// `k` interpolates, $2k + i$; `None` for the auxiliary middle
    /// ([`RationalMotion::auxiliary_middle`]).
    pub fn triple_point_position(&self, k: usize, i: usize) -> Option<usize> {
        let last = k + 1 == self.segments.len();
        match (self.auxiliary_middle && last, i) {
            (true, 1) => None,
            (true, 2) => Some(2 * k + 1),
            _ => Some(2 * k + i),
        }
    }

    /// How the segments lie over the positions: [`Layout::Keys`] or [`Layout::Triples`].
    pub fn layout(&self) -> Layout {
        if self.keys.is_some() {
            Layout::Keys
        } else {
            Layout::Triples
        }
    }

    /// The key layout's record (velocity sources per position, the rotation's end
    /// conditions, the knots' source); `None` for a triple-layout motion, whose record is
    /// per segment ([`RationalMotion::diagnostics`]).
    pub fn key_diagnostics(&self) -> Option<&KeyDiagnostics> {
        self.keys.as_ref()
    }

    /// What the key layout's segments are built from: the knots, keys and slopes per
    /// position. `None` in the triple layout, and for a motion read from a version 3 motion
    /// file, which holds the segments' coefficients instead.
    pub fn key_nodes(&self) -> Option<&KeyNodes> {
        self.nodes.as_ref()
    }

    /// The number of positions the motion interpolates: $N + 1$ in the key layout (one per
    /// interval's first segment and the last where intervals are cut into
    /// [pieces](KeyNodes::pieces)), $2N + 1$ in the triple layout ($2N$ with an [auxiliary
    /// middle](RationalMotion::auxiliary_middle)).
    pub fn position_count(&self) -> usize {
        match self.layout() {
            Layout::Keys if !self.offsets.is_empty() => self.offsets.len(),
            Layout::Keys => self.segments.len() + 1,
            _ => 2 * self.segments.len() + 1 - usize::from(self.auxiliary_middle),
        }
    }

    /// The parameter $u$ of every position: $0, 1, \dots, N$ in the key layout (where
    /// intervals are cut into [pieces](KeyNodes::pieces), each position's first segment);
    /// $k$ and $k + t_2^{(k)}$ for each segment, then $N$, in the triple layout (without
    /// the last segment's middle where it is [auxiliary](RationalMotion::auxiliary_middle)).
    pub fn key_parameters(&self) -> Vec<f64> {
        let n = self.segments.len();
        match self.layout() {
            Layout::Keys if !self.offsets.is_empty() => {
                self.offsets.iter().map(|k| *k as f64).collect()
            }
            Layout::Keys => (0..=n).map(|k| k as f64).collect(),
            _ => {
                let mut u: Vec<f64> = self
                    .diagnostics
                    .iter()
                    .enumerate()
                    .flat_map(|(k, d)| [k as f64, k as f64 + d.t2])
                    .collect();
                if self.auxiliary_middle {
                    // the last segment's middle is no position
                    u.pop();
                }
                u.push(n as f64);
                u
            }
        }
    }

    /// The first and last position segment `k` interpolates: $k, k + 1$ in the key layout
    /// (the ends of the interval it lies on where intervals are cut into
    /// [pieces](KeyNodes::pieces)), $2k, 2k + 2$ in the triple layout ($2k, 2k + 1$ for a last segment with an
    /// [auxiliary middle](RationalMotion::auxiliary_middle)).
    pub fn segment_positions(&self, k: usize) -> (usize, usize) {
        match self.layout() {
            Layout::Keys => {
                let i = self.interval_of_segment(k);
                (i, i + 1)
            }
            _ => (2 * k, self.triple_point_position(k, 2).unwrap_or(2 * k + 2)),
        }
    }

    /// The time map τ ↦ u, when the motion was fitted to positions with times
    /// ([maths §11](crate::maths#time-map)).
    pub fn time_map(&self) -> Option<&TimeMap> {
        self.time_map.as_ref()
    }

    /// The first and last key time, when the motion has times.
    pub fn time_range(&self) -> Option<(f64, f64)> {
        self.time_map.as_ref().map(TimeMap::range)
    }

    /// The time $\tau(u)$ at which the motion is at the parameter `u` (clamped to its
    /// range), when it has times: the key time at a key's parameter, and between keys the
    /// inverse of the time map to rounding ([`TimeMap::time_of`]).
    pub fn time_at_parameter(&self, u: f64) -> Option<f64> {
        self.time_map.as_ref().map(|map| map.time_of(u))
    }

    /// The motion's parameter $u(\tau)$ and $du/d\tau$ at the time `tau`.
    ///
    /// # Errors
    /// [`Error::NoTime`] for a motion without times or a time outside its range.
    pub fn parameter_at_time(&self, tau: f64) -> Result<(f64, f64), Error> {
        let map = self.time_map.as_ref().ok_or_else(|| {
            Error::NoTime(
                "the motion has no times: fit positions that each have a \"time\" to sample it by time".into(),
            )
        })?;
        let (a, b) = map.range();
        if !(tau >= a && tau <= b) {
            return Err(Error::NoTime(format!(
                "the time {} is outside the motion's times {} … {}; give a time within them",
                Shown(tau),
                Shown(a),
                Shown(b)
            )));
        }
        Ok(map.eval(tau))
    }

    /// The pose at the time `tau`.
    ///
    /// # Errors
    /// As [`RationalMotion::parameter_at_time`].
    #[inline]
    pub fn at_time(&self, tau: f64) -> Result<Isometry3<f64>, Error> {
        match &self.time_map {
            Some(map) if tau >= map.range().0 && tau <= map.range().1 => {
                // the piece names the segment (`segment_of_piece`); u lies in [k, k + 1] up
                // to a rounding error (which the pose extrapolates by), and u − k is exact
                // (Sterbenz)
                let (l, u) = map.piece_value(tau);
                let k = self.segment_of_piece(l);
                let t = u - k as f64;
                match self.segments.get(k) {
                    Some(segment) => Ok(segment.pose(t)),
                    None => self.pose(u),
                }
            }
            _ => self.parameter_at_time(tau).and_then(|(u, _)| self.pose(u)),
        }
    }

    /// The segment that the time map's piece `l` lies on: the map has one piece per segment
    /// in the key layout and two in the triple layout (points at k, k + t₂, k + 1), so the
    /// piece names the segment, whose loads then need not wait for u.
    #[inline]
    fn segment_of_piece(&self, l: usize) -> usize {
        let shift = u32::from(self.keys.is_none());
        (l >> shift).min(self.segments.len().saturating_sub(1))
    }

    /// The pose, the centre's linear velocity and the fixed-frame angular velocity at the
    /// time `tau`, velocities per time unit ($d/d\tau = u'(\tau)\,d/du$).
    ///
    /// # Errors
    /// As [`RationalMotion::parameter_at_time`].
    pub fn state_at_time(&self, tau: f64) -> Result<State, Error> {
        let (u, du) = self.parameter_at_time(tau)?;
        let s = self.state(u)?;
        Ok(State {
            pose: s.pose,
            linear_velocity: s.linear_velocity * du,
            angular_velocity: s.angular_velocity * du,
        })
    }

    /// Number of segments N.
    pub fn segment_count(&self) -> usize {
        self.segments.len()
    }

    /// The parameter range $\[0, N\]$.
    pub fn range(&self) -> (f64, f64) {
        (0.0, self.segments.len() as f64)
    }

    /// The segments.
    pub fn segments(&self) -> &[MotionSegment] {
        &self.segments
    }

    /// Per-segment diagnostics of the fit.
    pub fn diagnostics(&self) -> &[SegmentDiagnostics] {
        &self.diagnostics
    }

    /// How the motion was made.
    pub fn info(&self) -> &FitInfo {
        &self.info
    }

    /// Segment and local parameter of $u$ (see the type's docs).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] outside $\[0, N\]$ or for NaN.
    #[inline]
    pub fn locate(&self, u: f64) -> Result<(usize, f64), Error> {
        let n = self.segments.len();
        locate(u, n).ok_or(Error::OutOfRange(OutOfRange { u, segments: n }))
    }

    #[inline]
    fn at(&self, u: f64) -> Result<(&MotionSegment, f64), Error> {
        let (k, t) = self.locate(u)?;
        Ok((&self.segments[k], t))
    }

    /// The pose at $u$ as an isometry (rotation, then translation by the centre).
    ///
    /// # Errors
    /// [`Error::OutOfRange`].
    #[inline]
    pub fn pose(&self, u: f64) -> Result<Isometry3<f64>, Error> {
        let (s, t) = self.at(u)?;
        Ok(s.pose(t))
    }

    /// The pose at $u$ as a rotation matrix and a translation.
    ///
    /// # Errors
    /// [`Error::OutOfRange`].
    pub fn rotation_translation(&self, u: f64) -> Result<(Matrix3<f64>, Vector3<f64>), Error> {
        let p = self.pose(u)?;
        Ok((
            *p.rotation.to_rotation_matrix().matrix(),
            p.translation.vector,
        ))
    }

    /// The spline's own quaternion $q(u)$ (not unit).
    ///
    /// # Errors
    /// [`Error::OutOfRange`].
    pub fn quaternion(&self, u: f64) -> Result<Quaternion<f64>, Error> {
        let (s, t) = self.at(u)?;
        Ok(s.q.eval(t))
    }

    /// Where the body point `p` (in body coordinates) is at $u$: $c + R\hat p$.
    ///
    /// # Errors
    /// [`Error::OutOfRange`].
    pub fn point(&self, u: f64, p: impl Into<Point3<f64>>) -> Result<Point3<f64>, Error> {
        Ok(self.pose(u)? * p.into())
    }

    /// The centre's velocity $c'(u)$.
    ///
    /// # Errors
    /// [`Error::OutOfRange`].
    pub fn linear_velocity(&self, u: f64) -> Result<Vector3<f64>, Error> {
        let (s, t) = self.at(u)?;
        Ok(s.center(t).1)
    }

    /// The velocity of the body point `p` at $u$.
    ///
    /// # Errors
    /// [`Error::OutOfRange`].
    pub fn point_velocity(&self, u: f64, p: impl Into<Point3<f64>>) -> Result<Vector3<f64>, Error> {
        let (s, t) = self.at(u)?;
        Ok(s.point_velocity(t, &p.into()))
    }

    /// The angular velocity at $u$ in the fixed frame (per unit of $u$).
    ///
    /// # Errors
    /// [`Error::OutOfRange`].
    pub fn angular_velocity(&self, u: f64) -> Result<Vector3<f64>, Error> {
        let (s, t) = self.at(u)?;
        let [q, dq, _] = s.q.eval_with_derivatives(t);
        Ok(angular_velocity_fixed(&q, &dq))
    }

    /// The angular velocity at $u$ in the body frame.
    ///
    /// # Errors
    /// [`Error::OutOfRange`].
    pub fn angular_velocity_body(&self, u: f64) -> Result<Vector3<f64>, Error> {
        let (s, t) = self.at(u)?;
        let [q, dq, _] = s.q.eval_with_derivatives(t);
        Ok(angular_velocity_body(&q, &dq))
    }

    /// Pose, linear and angular velocity at $u$.
    ///
    /// # Errors
    /// [`Error::OutOfRange`].
    pub fn state(&self, u: f64) -> Result<State, Error> {
        let (s, t) = self.at(u)?;
        Ok(s.state(t))
    }

    /// Poses at the parameters `us`, written into `out` (same length). Allocates nothing.
    /// Each pose is [`RationalMotion::pose`]'s to the bit; parameters that follow each other
    /// on one segment (increasing samples) are evaluated four at a time with the processor's
    /// vector instructions, chosen at run time (AVX2 on x86-64-v3).
    ///
    /// # Errors
    /// [`Error::BufferLength`], [`Error::OutOfRange`] naming the first bad parameter (`out`
    /// is then not written).
    pub fn poses_into(&self, us: &[f64], out: &mut [Isometry3<f64>]) -> Result<(), Error> {
        self.check_batch(us, out.len())?;
        crate::batch::poses_into(&self.segments, us, out);
        Ok(())
    }

    /// Poses at the parameters `us`, written into `out`: [`RationalMotion::poses_into`].
    ///
    /// # Errors
    /// As [`RationalMotion::poses_into`].
    pub fn sample_into(&self, us: &[f64], out: &mut [Isometry3<f64>]) -> Result<(), Error> {
        self.poses_into(us, out)
    }

    /// Where the body point `p` (body coordinates) is at each parameter of `us`, written into
    /// `out` (same length): [`RationalMotion::point`] at each, vectorised as
    /// [`RationalMotion::poses_into`]. Allocates nothing.
    ///
    /// # Errors
    /// As [`RationalMotion::poses_into`].
    pub fn points_into(
        &self,
        us: &[f64],
        p: impl Into<Point3<f64>>,
        out: &mut [Point3<f64>],
    ) -> Result<(), Error> {
        let p = p.into();
        self.batch_into(us, out, |s, t| s.pose(t) * p)
    }

    /// Pose, linear and angular velocity at each parameter of `us`, written into `out` (same
    /// length): [`RationalMotion::state`] at each, to the bit, run by run on the processor's
    /// vector instructions. Allocates nothing.
    ///
    /// # Errors
    /// As [`RationalMotion::poses_into`].
    pub fn states_into(&self, us: &[f64], out: &mut [State]) -> Result<(), Error> {
        self.batch_into(us, out, MotionSegment::state)
    }

    /// `out[i] = f(segment, t)` at each parameter of `us` (the batches above): the buffer's
    /// length and every parameter checked first ([`Error::BufferLength`], then
    /// [`Error::OutOfRange`] for the first outside $[0, N]$ or NaN, the test of `locate`),
    /// so that nothing is written for bad input.
    fn batch_into<T>(
        &self,
        us: &[f64],
        out: &mut [T],
        f: impl Fn(&MotionSegment, f64) -> T,
    ) -> Result<(), Error> {
        self.check_batch(us, out.len())?;
        crate::batch::eval_into(&self.segments, us, out, f);
        Ok(())
    }

    /// The batches' tests: [`Error::BufferLength`] unless `len` is the parameters' count,
    /// then [`Error::OutOfRange`] for the first parameter outside $[0, N]$ or NaN (the test
    /// of `locate`).
    fn check_batch(&self, us: &[f64], len: usize) -> Result<(), Error> {
        same_length(len, us.len())?;
        let n = self.segments.len();
        match first_outside(us, 0.0, n as f64) {
            Some(i) => Err(Error::OutOfRange(OutOfRange {
                u: us[i],
                segments: n,
            })),
            None => Ok(()),
        }
    }

    /// The poses at the times `times` (a timed motion): what a recorded log's left-out
    /// samples, or a camera's frame times, are compared with.
    ///
    /// # Errors
    /// As [`RationalMotion::poses_at_times_into`].
    pub fn poses_at_times(&self, times: &[f64]) -> Result<Vec<Isometry3<f64>>, Error> {
        let mut out = vec![Isometry3::identity(); times.len()];
        self.poses_at_times_into(times, &mut out)?;
        Ok(out)
    }

    /// The poses at the times `times`, written into `out` (same length). Allocates nothing;
    /// each pose is [`RationalMotion::at_time`]'s, to the bit
    /// ([`RationalMotion::poses_at_times_with`]).
    ///
    /// # Errors
    /// [`Error::BufferLength`]; [`Error::TimeOutOfRange`] naming the first time (its index)
    /// that is outside the motion's times or not a number (`out` is then not written);
    /// [`Error::NoTime`] for a motion without times.
    pub fn poses_at_times_into(
        &self,
        times: &[f64],
        out: &mut [Isometry3<f64>],
    ) -> Result<(), Error> {
        same_length(out.len(), times.len())?;
        self.check_times(times)?;
        let mut hint = 0;
        for (taus, out) in times.chunks(TIME_BLOCK).zip(out.chunks_mut(TIME_BLOCK)) {
            self.times_block(taus, out, &mut hint);
        }
        Ok(())
    }

    /// [`Error::TimeOutOfRange`] naming the first of `times` outside the motion's times or
    /// not a number; [`Error::NoTime`] for a motion without times or segments.
    fn check_times(&self, times: &[f64]) -> Result<(), Error> {
        let Some(map) = self.time_map.as_ref() else {
            return Err(Error::NoTime(
                "the motion has no times: fit positions that each have a \"time\" to evaluate it at times".into(),
            ));
        };
        let (a, b) = map.range();
        if let Some(index) = first_outside(times, a, b) {
            return Err(Error::TimeOutOfRange {
                index,
                time: times[index],
                first: a,
                last: b,
            });
        }
        if self.segments.is_empty() {
            return Err(Error::NoTime("the motion has no segments".into()));
        }
        Ok(())
    }

    /// Calls `sink(i, pose)` with the pose at `times[i]`, for every `i` in order: the batch
    /// evaluation that writes where the caller wants (arrays of positions and quaternions, a
    /// file's rows) and allocates nothing. Every pose is [`RationalMotion::at_time`]'s, to
    /// the bit. Times that increase (samples of a log, frames) are cheapest: each starts its
    /// piece search at the previous time's piece, so the time map's lookup is two
    /// comparisons; any order is correct.
    ///
    /// # Errors
    /// [`Error::TimeOutOfRange`] naming the first time (its index) that is outside the
    /// motion's times or not a number, before any pose is computed; [`Error::NoTime`] for a
    /// motion without times.
    pub fn poses_at_times_with(
        &self,
        times: &[f64],
        mut sink: impl FnMut(usize, Isometry3<f64>),
    ) -> Result<(), Error> {
        self.check_times(times)?;
        let mut poses = [Isometry3::identity(); TIME_BLOCK];
        let mut hint = 0;
        for (b, taus) in times.chunks(TIME_BLOCK).enumerate() {
            let block = &mut poses[..taus.len()];
            self.times_block(taus, block, &mut hint);
            for (j, pose) in block.iter().enumerate() {
                sink(b * TIME_BLOCK + j, *pose);
            }
        }
        Ok(())
    }

    /// The poses at the times `taus` (tested by [`Self::check_times`]; at most
    /// [`TIME_BLOCK`]) into `out` (same length): the time map's lookups into the stack, each
    /// starting at the previous time's piece (`hint`, carried on to the next block), then
    /// the block's poses run by run on the vector instructions (`batch`).
    fn times_block(&self, taus: &[f64], out: &mut [Isometry3<f64>], hint: &mut usize) {
        let Some(map) = self.time_map.as_ref() else {
            return; // `check_times` refuses a motion without times
        };
        let (mut ks, mut ts) = ([0usize; TIME_BLOCK], [0.0f64; TIME_BLOCK]);
        for ((tau, k), t) in taus.iter().zip(&mut ks).zip(&mut ts) {
            // as in `at_time`: the piece names the segment, and u − k is exact
            // (Sterbenz; u is within [k, k + 1] to rounding)
            let (l, u) = map.piece_value_from(*hint, *tau);
            *hint = l;
            *k = self.segment_of_piece(l);
            *t = u - *k as f64;
        }
        let m = taus.len().min(out.len());
        crate::batch::poses_located_into(&self.segments, &ks[..m], &ts[..m], &mut out[..m]);
    }

    /// Poses at $u = j/K$ for $j = 0, \dots, NK$ ($K$ = `per_segment` ≥ 1), written into
    /// `out`, which must hold $NK + 1$ poses. Allocates nothing.
    ///
    /// # Errors
    /// [`Error::BufferLength`].
    pub fn sample_uniform_into(
        &self,
        per_segment: usize,
        out: &mut [Isometry3<f64>],
    ) -> Result<(), Error> {
        let k = per_segment.max(1);
        same_length(out.len(), self.segments.len() * k + 1)?;
        crate::batch::uniform_into(&self.segments, k, out);
        if let (Some(last), Some(seg)) = (out.last_mut(), self.segments.last()) {
            *last = seg.pose(1.0);
        }
        Ok(())
    }

    /// The parameters $u = j/K$, $j = 0..=NK$, of [`Self::sample_uniform_into`].
    pub fn uniform_parameters(&self, per_segment: usize) -> impl Iterator<Item = f64> + '_ {
        let k = per_segment.max(1);
        (0..=self.segments.len() * k).map(move |j| {
            let (s, r) = (j / k, j % k);
            s as f64 + r as f64 / k as f64
        })
    }

    /// G¹ diagnostics at every junction ([maths §2](crate::maths#junction-test)), with
    /// `points` (body coordinates) as the body points checked.
    pub fn junctions(&self, points: &[Point3<f64>]) -> Vec<JunctionDiagnostics> {
        // the motion's own speeds (at the segments' middles): what a stop is measured
        // against, so that a path held still on whole segments is a stop too
        let fastest =
            |f: &dyn Fn(&MotionSegment) -> f64| self.segments.iter().map(f).fold(0.0f64, f64::max);
        let centre_ref = fastest(&|s| s.center(0.5).1.norm());
        let angular_ref = fastest(&|s| s.state(0.5).angular_velocity.norm());
        let point_ref: Vec<f64> = points
            .iter()
            .map(|p| fastest(&|s| s.point_velocity(0.5, p).norm()))
            .collect();
        // a speed that is a stop: at rounding level against the motion's speed, or against
        // the centre velocity's own rounding (a path that never moves, such as a body
        // turning in place, has a fastest centre speed that is rounding too)
        let stops = |v: &Vector3<f64>, reference: f64, rounding: f64| {
            v.norm() <= (STOP_FRACTION * reference).max(rounding)
        };
        // the angle between one-sided velocities, `None` where both are a stop: where a path
        // stops, a change of direction is no kink
        let turn = |left: &Vector3<f64>, right: &Vector3<f64>, reference: f64, rounding: f64| {
            let both_stop = stops(left, reference, rounding) && stops(right, reference, rounding);
            (!both_stop).then(|| angle_between(left, right))
        };
        (0..self.segments.len().saturating_sub(1))
            .map(|k| {
                let (a, b) = (&self.segments[k], &self.segments[k + 1]);
                let [qa, da, _] = a.q.eval_with_derivatives(1.0);
                let [qb, db, _] = b.q.eval_with_derivatives(0.0);
                let split = split_tangent(&qb, &da, &db);
                let (ca, va) = a.center(1.0);
                let (cb, vb) = b.center(0.0);
                let rounding = a.velocity_rounding(1.0) + b.velocity_rounding(0.0);
                let (mut worst, mut corner) =
                    (0.0f64, points.first().copied().unwrap_or(Point3::origin()));
                // the slowest speed of the pairs whose angle is measured (not both a stop):
                // the rounding of an angle between velocities is their rounding over it
                let mut slowest = f64::INFINITY;
                let mut measure = |left: &Vector3<f64>, right: &Vector3<f64>, reference: f64| {
                    turn(left, right, reference, rounding).map_or(0.0, |angle| {
                        slowest = slowest.min(left.norm()).min(right.norm());
                        angle
                    })
                };
                let center_angle = measure(&va, &vb, centre_ref);
                for (p, reference) in points.iter().zip(&point_ref) {
                    let (left, right) = (a.point_velocity(1.0, p), b.point_velocity(0.0, p));
                    let ang = measure(&left, &right, *reference);
                    if ang > worst {
                        worst = ang;
                        corner = *p;
                    }
                }
                let resolution = if slowest.is_finite() && slowest > 0.0 {
                    rounding / slowest
                } else {
                    0.0
                };
                let angular = [a.state(1.0).angular_velocity, b.state(0.0).angular_velocity];
                let floor = |x: f64, r: f64| x <= STOP_FRACTION * r;
                let rests = stops(&va, centre_ref, rounding)
                    && stops(&vb, centre_ref, rounding)
                    && floor(angular[0].norm(), angular_ref)
                    && floor(angular[1].norm(), angular_ref);
                JunctionDiagnostics {
                    position: self.segment_positions(k).1,
                    u: (k + 1) as f64,
                    rotation_gap: rotation_angle(&qa, &qb),
                    rotation_g1_residual: split.residual,
                    speed_ratio: split.ratio,
                    center_gap: (ca - cb).norm(),
                    center_rounding: a.center_rounding(1.0) + b.center_rounding(0.0),
                    center_angle,
                    resolution,
                    worst_corner_angle: worst,
                    worst_corner: corner,
                    beta: self
                        .keys
                        .is_none()
                        .then(|| [self.diagnostics[k].beta[2], self.diagnostics[k + 1].beta[0]]),
                    rests,
                }
            })
            .collect()
    }
}

/// Speeds below this fraction of the motion's fastest (at the segments' middles) count as
/// zero at a junction: a stop, where the direction of motion may change.
const STOP_FRACTION: f64 = 1e-8;

/// The times a batch at times looks up before it evaluates them: their 256 segments and
/// local parameters (4 KB of stack), and as many poses (14 KB) where a sink takes them one
/// by one.
const TIME_BLOCK: usize = 256;

/// The index of the first of `xs` outside $[lo, hi]$ or NaN. The common case, all inside,
/// is one branch-free pass that the compiler vectorises (a batch's parameters or times are
/// checked before anything is written); the search for the first bad one runs only when
/// there is one.
fn first_outside(xs: &[f64], lo: f64, hi: f64) -> Option<usize> {
    let inside = |x: &f64| *x >= lo && *x <= hi;
    if xs.iter().fold(true, |all, x| all & inside(x)) {
        None
    } else {
        xs.iter().position(|x| !inside(x))
    }
}

/// [`Error::BufferLength`] unless a caller's buffer holds `given` entries where the batch
/// writes `expected`.
fn same_length(given: usize, expected: usize) -> Result<(), Error> {
    if given == expected {
        Ok(())
    } else {
        Err(Error::BufferLength { given, expected })
    }
}

/// The corners of the box $\[\text{lo}, \text{hi}\]$ (body coordinates): the body points a
/// check usually tests.
pub fn box_corners(lo: &Point3<f64>, hi: &Point3<f64>) -> [Point3<f64>; 8] {
    std::array::from_fn(|i| {
        Point3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    })
}

//! Rational B-spline curves (NURBS) in $\mathbb{R}^3$, and the joining of rational Bézier
//! pieces into one such curve with as much continuity as the pieces allow
//! ([maths §8b](crate::maths#nurbs-export)).
//!
//! A rational B-spline of degree $p$ with knots $u_0 \le \dots \le u_{m}$, poles
//! $P_0, \dots, P_K$ and weights $\omega_0, \dots, \omega_K > 0$ ($m = K + p + 1$) is
//! $$ C(u) = \frac{\sum_i N_{i,p}(u)\, \omega_i P_i}{\sum_i N_{i,p}(u)\, \omega_i}, $$
//! the projection of the polynomial B-spline with *homogeneous* poles
//! $H_i = (\omega_i P_i, \omega_i) \in \mathbb{R}^4$. Here the knot vector is clamped
//! (end knots of multiplicity $p + 1$) and interior knots have multiplicity at most $p$.
//! Evaluation (de Boor) and knot insertion (Boehm) work on the homogeneous poles.

use nalgebra::{Point3, Vector4};
use rational_motion_poly::PolyError;

/// A clamped rational B-spline curve in $\mathbb{R}^3$.
///
/// The fields are private: the constructor checks that the knots are non-decreasing and
/// clamped, that there are `poles + degree + 1` of them, and that every weight and
/// coordinate is finite and every weight positive.
#[derive(Debug, Clone, PartialEq)]
pub struct RationalBSpline {
    degree: usize,
    knots: Vec<f64>,
    /// Homogeneous poles $(\omega_i P_i, \omega_i)$.
    homogeneous: Vec<Vector4<f64>>,
}

impl RationalBSpline {
    /// A curve from its degree, knots, poles and weights.
    ///
    /// # Errors
    /// [`PolyError::InvalidSpline`] saying which condition fails.
    pub fn new(
        degree: usize,
        knots: Vec<f64>,
        poles: &[Point3<f64>],
        weights: &[f64],
    ) -> Result<Self, PolyError> {
        if poles.len() != weights.len() {
            return Err(invalid(format!(
                "{} poles but {} weights",
                poles.len(),
                weights.len()
            )));
        }
        let homogeneous = poles
            .iter()
            .zip(weights)
            .map(|(p, w)| Vector4::new(p.x * w, p.y * w, p.z * w, *w))
            .collect();
        Self::from_homogeneous(degree, knots, homogeneous)
    }

    /// A curve from its degree, knots and homogeneous poles $(\omega_i P_i, \omega_i)$.
    ///
    /// # Errors
    /// [`PolyError::InvalidSpline`] saying which condition fails.
    pub fn from_homogeneous(
        degree: usize,
        knots: Vec<f64>,
        homogeneous: Vec<Vector4<f64>>,
    ) -> Result<Self, PolyError> {
        let n = homogeneous.len();
        if degree == 0 || n <= degree {
            return Err(invalid(format!(
                "degree {degree} needs more than {degree} poles, got {n}"
            )));
        }
        if knots.len() != n + degree + 1 {
            return Err(invalid(format!(
                "{n} poles of degree {degree} need {} knots, got {}",
                n + degree + 1,
                knots.len()
            )));
        }
        if knots.iter().any(|k| !k.is_finite()) || knots.windows(2).any(|w| w[1] < w[0]) {
            return Err(invalid(
                "the knots must be finite and non-decreasing".into(),
            ));
        }
        let clamped = knots[..=degree].iter().all(|k| *k == knots[0])
            && knots[n..].iter().all(|k| *k == knots[n + degree]);
        if !clamped || knots[0] >= knots[n + degree] {
            return Err(invalid(format!(
                "the end knots must have multiplicity {} and enclose a non-empty domain",
                degree + 1
            )));
        }
        let mut i = degree + 1;
        while i < n {
            let j = knots[i..n].iter().take_while(|k| **k == knots[i]).count();
            if j > degree {
                return Err(invalid(format!(
                    "the interior knot {} has multiplicity {j}, more than the degree {degree}",
                    knots[i]
                )));
            }
            i += j;
        }
        if let Some(i) = homogeneous
            .iter()
            .position(|h| !(h.w > 0.0) || h.iter().any(|x| !x.is_finite()))
        {
            return Err(invalid(format!(
                "pole {i} has weight {} or a non-finite coordinate; every weight must be positive",
                homogeneous[i].w
            )));
        }
        Ok(Self {
            degree,
            knots,
            homogeneous,
        })
    }

    /// The degree $p$.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The knots $u_0, \dots, u_m$ (clamped: the first and last $p + 1$ are equal).
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The distinct knots with their multiplicities, in order.
    pub fn distinct_knots(&self) -> Vec<(f64, usize)> {
        let mut out: Vec<(f64, usize)> = Vec::new();
        for k in &self.knots {
            match out.last_mut() {
                Some((v, m)) if *v == *k => *m += 1,
                _ => out.push((*k, 1)),
            }
        }
        out
    }

    /// The poles $P_i$.
    pub fn poles(&self) -> Vec<Point3<f64>> {
        self.homogeneous
            .iter()
            .map(|h| Point3::new(h.x / h.w, h.y / h.w, h.z / h.w))
            .collect()
    }

    /// The weights $\omega_i$ (all positive).
    pub fn weights(&self) -> Vec<f64> {
        self.homogeneous.iter().map(|h| h.w).collect()
    }

    /// The homogeneous poles $(\omega_i P_i, \omega_i)$.
    pub fn homogeneous_poles(&self) -> &[Vector4<f64>] {
        &self.homogeneous
    }

    /// The parameter domain $[u_p, u_{K+1}]$.
    pub fn domain(&self) -> (f64, f64) {
        (self.knots[0], self.knots[self.knots.len() - 1])
    }

    /// The index $k$ of the knot span $[u_k, u_{k+1})$ holding `u` (the last non-empty
    /// span for the domain's end), with `u` clamped to the domain.
    fn span(&self, u: f64) -> usize {
        let n = self.homogeneous.len();
        let u = u.clamp(self.knots[self.degree], self.knots[n]);
        if u >= self.knots[n] {
            // the last span with u_k < u_{k+1}
            let mut k = n - 1;
            while self.knots[k] == self.knots[k + 1] {
                k -= 1;
            }
            return k;
        }
        // the largest k with u_k <= u, among p..n-1
        let slice = &self.knots[self.degree..=n];
        self.degree + slice.partition_point(|k| *k <= u) - 1
    }

    /// The homogeneous point $\sum_i N_{i,p}(u) H_i$ by de Boor's algorithm (`u` is
    /// clamped to the domain).
    pub fn eval_homogeneous(&self, u: f64) -> Vector4<f64> {
        let p = self.degree;
        let k = self.span(u);
        let u = u.clamp(self.domain().0, self.domain().1);
        // degree + 1 values, on the stack up to degree 15 (the export's 6); above, on the heap
        let from = &self.homogeneous[k - p..=k];
        let mut stack = [Vector4::zeros(); 16];
        let mut heap = Vec::new();
        let d: &mut [Vector4<f64>] = if from.len() <= stack.len() {
            stack[..from.len()].copy_from_slice(from);
            &mut stack[..from.len()]
        } else {
            heap.extend_from_slice(from);
            &mut heap
        };
        for r in 1..=p {
            for j in (r..=p).rev() {
                let i = k - p + j;
                let den = self.knots[i + p + 1 - r] - self.knots[i];
                let a = if den > 0.0 {
                    (u - self.knots[i]) / den
                } else {
                    0.0
                };
                d[j] = d[j - 1] * (1.0 - a) + d[j] * a;
            }
        }
        d[p]
    }

    /// The point $C(u)$ (`u` is clamped to the domain).
    pub fn eval(&self, u: f64) -> Point3<f64> {
        let h = self.eval_homogeneous(u);
        Point3::new(h.x / h.w, h.y / h.w, h.z / h.w)
    }

    /// Inserts the knot `u` once (Boehm's algorithm on the homogeneous poles): the curve
    /// is unchanged, one pole is added.
    ///
    /// # Errors
    /// [`PolyError::InvalidSpline`] when `u` is outside the open domain or would exceed
    /// multiplicity $p$.
    pub fn insert_knot(&mut self, u: f64) -> Result<(), PolyError> {
        let (a, b) = self.domain();
        if !(u > a && u < b) {
            return Err(invalid(format!(
                "the knot {u} is not inside the domain ({a}, {b})"
            )));
        }
        let p = self.degree;
        let s = self.knots.iter().filter(|k| **k == u).count();
        if s >= p {
            return Err(invalid(format!(
                "the knot {u} already has multiplicity {s}, the degree"
            )));
        }
        let k = self.span(u);
        let old = &self.homogeneous;
        let mut new = Vec::with_capacity(old.len() + 1);
        new.extend_from_slice(&old[..=k - p]);
        for i in k - p + 1..=k - s {
            let alpha = (u - self.knots[i]) / (self.knots[i + p] - self.knots[i]);
            new.push(old[i - 1] * (1.0 - alpha) + old[i] * alpha);
        }
        new.extend_from_slice(&old[k - s..]);
        self.homogeneous = new;
        self.knots.insert(k + 1, u);
        Ok(())
    }
}

fn invalid(reason: String) -> PolyError {
    PolyError::InvalidSpline { reason }
}

/// How a joined curve continues at one interior knot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum KnotContinuity {
    /// The homogeneous curve is $C^1$ there: the knot has multiplicity $p - 1$ and CAD
    /// systems read the curve as $C^1$ (and so $G^1$).
    C1,
    /// The tangent direction is continuous but the homogeneous curve is not $C^1$ (knot
    /// multiplicity $p$); the speed of the parametrisation is still matched.
    G1,
    /// The tangent direction jumps (a kink), or the curve stops there.
    C0,
}

/// One knot of a joined curve and how the curve continues there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JoinedKnot {
    /// The knot's value.
    pub knot: f64,
    /// The continuity achieved.
    pub continuity: KnotContinuity,
    /// The angle between the one-sided tangent directions (radians; 0 for a stop).
    pub tangent_angle: f64,
}

/// Tangent directions closer than this (radians) count as continuous when joining
/// pieces; larger angles are kinks. It is well above the rounding of a $G^1$ motion's
/// junction (≈ 1e-15) and well below any visible kink.
pub(crate) const JOIN_ANGLE_TOLERANCE: f64 = 1e-8;

/// A knot is made $C^1$ only when the factor $\gamma = \omega_1 c/\omega_0$ of maths [(N3)](crate::maths#eq-n3)
/// and the new knot span (relative to the unit span a chain of $C^1$ knots starts with)
/// lie in $[1/100, 100]$. The spans of a chain follow the junctions' speed ratios, which
/// a motion repeats from segment to segment (a chain grows by the same ratio at every
/// knot), and the weights by up to $\gamma^6$; beyond the range the knot is left $G^1$
/// and the next piece starts a new chain, in standard form on a unit span, so that all
/// spans of the curve stay within a factor $10^4$ of each other.
pub(crate) const GAMMA_RANGE: f64 = 100.0;

/// A knot is left $G^1$ rather than made $C^1$ when the Möbius factor would take the
/// weights outside $[10^{-100}, 10^{100}]$: the factors multiply along a chain of $C^1$
/// knots (the shared pole makes the weight continuous), and a NURBS reader must not
/// overflow.
const WEIGHT_RANGE: f64 = 1e100;

/// Joins rational Bézier pieces of one degree $p$ (homogeneous control points; piece
/// $k$ ends where piece $k + 1$ starts, and every weight is positive) into one clamped
/// rational B-spline ([maths §8b](crate::maths#nurbs-export)).
///
/// At each junction where the tangent direction is continuous, a Möbius
/// reparametrisation of the next piece, a scaling of its weights and the length of its
/// knot span make the homogeneous curve $C^1$ when the condition
/// $a\,|P_1 - P_0| < v$ of maths [(N3)](crate::maths#eq-n3) holds (a: the weight's logarithmic derivative,
/// v: the speed, at the end of the previous piece); the knot then has multiplicity
/// $p - 1$. Otherwise the knot keeps multiplicity $p$ with the speed matched ($G^1$),
/// or is a kink ($C^0$). Returns the curve, the knot of each junction with its
/// continuity, and per piece its knot span $[u_k, u_{k+1}]$ and Möbius factor $c_k$: the
/// piece's own parameter $t$ and the curve's $u$ are related by
/// $t = c s / (1 - s + c s)$, $s = (u - u_k)/(u_{k+1} - u_k)$.
///
/// # Errors
/// [`PolyError::InvalidSpline`] for no pieces, pieces of different degrees, or a weight
/// that is not positive.
///
/// Each piece is anything that reads as a slice of homogeneous points (a `Vec`, an array,
/// or a [`BezierPiece`](crate::BezierPiece)), so a caller's pieces are read in place.
pub fn join_beziers<P: AsRef<[Vector4<f64>]>>(pieces: &[P]) -> Result<Joined, PolyError> {
    let forward = join_forward(pieces)?;
    // the chain's recursion for the Möbius factors can be unstable in one direction and
    // stable in the other (maths §8b): join both ways, keep the one with more C¹ knots
    let reversed: Vec<Vec<Vector4<f64>>> = pieces
        .iter()
        .rev()
        .map(|p| p.as_ref().iter().rev().copied().collect())
        .collect();
    let backward = reverse(join_forward(&reversed)?)?;
    let c1 = |j: &Joined| {
        j.knots
            .iter()
            .filter(|k| k.continuity == KnotContinuity::C1)
            .count()
    };
    Ok(if c1(&backward) > c1(&forward) {
        backward
    } else {
        forward
    })
}

/// A joined curve ([`join_beziers`]): the curve, its interior knots with their continuity,
/// and per piece its span and Möbius factor.
#[derive(Debug, Clone, PartialEq)]
pub struct Joined {
    /// The rational B-spline through every piece.
    pub curve: RationalBSpline,
    /// Its interior knots, one between each two consecutive pieces, in order.
    pub knots: Vec<JoinedKnot>,
    /// Per piece, where it lies in the curve's parameter.
    pub maps: Vec<PieceMap>,
}

/// The joined curve of the reversed pieces, turned back: poles and knots reversed
/// ($u \mapsto L - u$), each Möbius factor inverted (maths §8b).
fn reverse(Joined { curve, knots, maps }: Joined) -> Result<Joined, PolyError> {
    let (_, end) = curve.domain();
    let mut k: Vec<f64> = curve.knots.iter().rev().map(|u| end - u).collect();
    // exact ends (end − end is 0, but keep it explicit)
    let last = k.len() - 1;
    k[last] = end;
    let h: Vec<Vector4<f64>> = curve.homogeneous.iter().rev().copied().collect();
    let curve = RationalBSpline::from_homogeneous(curve.degree, k, h)?;
    let knots = knots
        .into_iter()
        .rev()
        .map(|j| JoinedKnot {
            knot: end - j.knot,
            ..j
        })
        .collect();
    let maps = maps
        .into_iter()
        .rev()
        .map(|m| PieceMap {
            knots: [end - m.knots[1], end - m.knots[0]],
            mobius: 1.0 / m.mobius,
        })
        .collect();
    Ok(Joined { curve, knots, maps })
}

fn join_forward<P: AsRef<[Vector4<f64>]>>(pieces: &[P]) -> Result<Joined, PolyError> {
    let Some(first) = pieces.first().map(AsRef::as_ref) else {
        return Err(invalid("there is nothing to join".into()));
    };
    let n = first.len().saturating_sub(1);
    if n == 0 || pieces.iter().any(|p| p.as_ref().len() != n + 1) {
        return Err(invalid(
            "the pieces must all have one degree of at least 1".into(),
        ));
    }
    if let Some((k, _)) = pieces.iter().enumerate().find(|(_, p)| {
        p.as_ref()
            .iter()
            .any(|h| !(h.w > 0.0) || h.iter().any(|x| !x.is_finite()))
    }) {
        return Err(invalid(format!(
            "piece {k} has a weight that is not positive, or a non-finite coordinate"
        )));
    }
    let nf = n as f64;
    let point = |h: &Vector4<f64>| Point3::new(h.x / h.w, h.y / h.w, h.z / h.w);
    let in_range = |w: f64| (1.0 / WEIGHT_RANGE..WEIGHT_RANGE).contains(&w);
    // the reparametrised pieces: homogeneous points ρ c^i H_i (the same curve)
    let reparametrised = |piece: &[Vector4<f64>], c: f64, rho: f64| -> Vec<Vector4<f64>> {
        let mut f = rho;
        piece
            .iter()
            .map(|h| {
                let out = h * f;
                f *= c;
                out
            })
            .collect()
    };
    let mut maps: Vec<PieceMap> = Vec::with_capacity(pieces.len());
    let mut scaled: Vec<Vec<Vector4<f64>>> = Vec::with_capacity(pieces.len());
    let mut joints: Vec<JoinedKnot> = Vec::with_capacity(pieces.len() - 1);
    let (mut u, mut h) = (0.0, 1.0);
    for piece in pieces.iter().map(AsRef::as_ref) {
        let (mut c, mut rho) = (standard_form(piece), 1.0);
        if let Some(prev) = scaled.last() {
            let (end, before) = (prev[n], prev[n - 1]);
            let [before_p, end_p, next_p] = [before, end, piece[1]].map(|h| point(&h));
            let da = end_p - before_p;
            let db = next_p - point(&piece[0]);
            // a leg at the rounding of the coordinates is no direction: the point stops there
            // (a body at rest, or a point that never moves, has legs of rounding errors whose
            // angle is random); 16 ε of the largest coordinate bounds the rounding of the
            // control points divided by their weights
            let magnitude = [before_p, end_p, next_p]
                .iter()
                .fold(0.0f64, |m, x| m.max(x.coords.amax()));
            let rounding = 16.0 * f64::EPSILON * magnitude;
            let moving = da.norm() > rounding && db.norm() > rounding;
            let angle = if moving {
                rational_motion_poly::angle_between(&da, &db)
            } else {
                0.0
            };
            // the previous piece's end per unit of u: speed v, weight log-derivative a (N2)
            let v = nf * (before.w / end.w) * da.norm() / h;
            let a = nf * (end.w - before.w) / end.w / h;
            // the shared pole forces the weight to be continuous: ρ
            rho = end.w / piece[0].w;
            let ratio = piece[1].w / piece[0].w;
            let mut continuity = if moving && angle <= JOIN_ANGLE_TOLERANCE {
                KnotContinuity::G1
            } else {
                KnotContinuity::C0
            };
            if continuity == KnotContinuity::G1 {
                // γ = ω₁c/ω₀ from (N3); C¹ needs γ > 0, and γ within GAMMA_RANGE keeps the
                // knot spans and weights of one order
                let slack = 1.0 - a * db.norm() / v;
                let gamma = 1.0 / slack;
                let (c_new, h_new) = (gamma / ratio, nf * gamma * db.norm() / v);
                let weights_ok = piece
                    .iter()
                    .enumerate()
                    .all(|(i, x)| in_range(x.w * rho * c_new.powi(i as i32)));
                if slack > 0.0
                    && (1.0 / GAMMA_RANGE..=GAMMA_RANGE).contains(&gamma)
                    && (1.0 / GAMMA_RANGE..=GAMMA_RANGE).contains(&h_new)
                    && weights_ok
                {
                    c = c_new;
                    h = h_new;
                    continuity = KnotContinuity::C1;
                }
            }
            if continuity != KnotContinuity::C1 {
                // the chain restarts: the piece in standard form (equal end weights,
                // maths §8b) on a unit span
                c = standard_form(piece);
                h = 1.0;
            }
            joints.push(JoinedKnot {
                knot: u,
                continuity,
                tangent_angle: angle,
            });
        }
        let mut next = reparametrised(piece, c, rho);
        if let Some(prev) = scaled.last() {
            // the shared pole, exactly (the two pieces agree to rounding)
            next[0] = prev[n];
        }
        scaled.push(next);
        maps.push(PieceMap {
            knots: [u, u + h],
            mobius: c,
        });
        u += h;
    }
    // normalise the knot vector to [0, number of pieces] (a common scale changes nothing)
    let scale = pieces.len() as f64 / u;
    for m in &mut maps {
        m.knots = [m.knots[0] * scale, m.knots[1] * scale];
    }
    for j in &mut joints {
        j.knot *= scale;
    }
    // the poles: each piece's, the junction pole shared; at a C¹ junction the pole is the
    // combination H_J = (h_B H^A_{p-1} + h_A H^B_1)/(h_A + h_B) of its neighbours, and is
    // removed with one of the knot's copies (knot removal, (N4))
    let mut knots = vec![0.0; n + 1];
    let mut poles: Vec<Vector4<f64>> = scaled[0].clone();
    for (k, b) in scaled.iter().enumerate().skip(1) {
        let joint = joints[k - 1];
        if joint.continuity == KnotContinuity::C1 {
            poles.pop();
            knots.extend(std::iter::repeat_n(joint.knot, n - 1));
        } else {
            knots.extend(std::iter::repeat_n(joint.knot, n));
        }
        poles.extend_from_slice(&b[1..]);
    }
    knots.extend(std::iter::repeat_n(pieces.len() as f64, n + 1));
    let curve = RationalBSpline::from_homogeneous(n, knots, poles)?;
    Ok(Joined {
        curve,
        knots: joints,
        maps,
    })
}

/// The Möbius factor that puts a rational Bézier piece in standard form (equal end
/// weights): $c = (\omega_0/\omega_n)^{1/n}$.
fn standard_form(piece: &[Vector4<f64>]) -> f64 {
    let n = piece.len() - 1;
    let c = (piece[0].w / piece[n].w).powf(1.0 / n as f64);
    if c.is_finite() && c > 0.0 { c } else { 1.0 }
}

/// Where one joined piece sits in the curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PieceMap {
    /// The piece's knot span $[u_k, u_{k+1}]$.
    pub knots: [f64; 2],
    /// Its Möbius factor $c_k$: weights $\omega_i c_k^i$ (times a common scale).
    pub mobius: f64,
}

impl PieceMap {
    /// The curve parameter $u$ at the piece's own parameter $t \in [0, 1]$:
    /// $s = t / (c(1 - t) + t)$, $u = u_k + s\,(u_{k+1} - u_k)$.
    pub fn curve_parameter(&self, t: f64) -> f64 {
        let c = self.mobius;
        let s = t / (c * (1.0 - t) + t);
        self.knots[0] + s * (self.knots[1] - self.knots[0])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rational_motion_poly::{bernstein_point, bernstein_split as split_bezier};

    /// A degree-6 rational Bézier with varied positive weights, homogeneous.
    fn piece(seed: f64) -> [Vector4<f64>; 7] {
        std::array::from_fn(|i| {
            let t = i as f64 + seed;
            let w = 1.0 + 0.3 * (1.7 * t).sin().abs();
            Vector4::new(t.cos() * w, (0.7 * t).sin() * w, 0.1 * t * t * w, w)
        })
    }

    fn bezier_eval(h: &[Vector4<f64>; 7], t: f64) -> Point3<f64> {
        let e = bernstein_point(h, t);
        Point3::new(e.x / e.w, e.y / e.w, e.z / e.w)
    }

    #[test]
    fn one_span_spline_is_the_bezier_and_knot_insertion_keeps_the_curve() {
        let h = piece(0.3);
        let mut knots = vec![0.0; 7];
        knots.extend([1.0; 7]);
        let mut s = RationalBSpline::from_homogeneous(6, knots, h.to_vec()).unwrap();
        let ts = [0.0, 0.1, 0.37, 0.5, 0.9, 1.0];
        for t in ts {
            assert!((s.eval(t) - bezier_eval(&h, t)).norm() < 1e-14, "t = {t}");
        }
        s.insert_knot(0.37).unwrap();
        s.insert_knot(0.37).unwrap();
        s.insert_knot(0.8).unwrap();
        assert_eq!(s.homogeneous_poles().len(), 10);
        assert_eq!(
            s.distinct_knots(),
            vec![(0.0, 7), (0.37, 2), (0.8, 1), (1.0, 7)]
        );
        for t in ts {
            assert!((s.eval(t) - bezier_eval(&h, t)).norm() < 1e-14, "t = {t}");
        }
        assert!(s.insert_knot(1.0).is_err());
        for _ in 0..4 {
            s.insert_knot(0.37).unwrap();
        }
        // multiplicity 6 = the degree: one more is refused
        assert!(s.insert_knot(0.37).is_err());
    }

    #[test]
    fn invalid_splines_are_refused_with_the_reason() {
        let h = piece(0.0);
        let e = RationalBSpline::from_homogeneous(6, vec![0.0; 13], h.to_vec()).unwrap_err();
        assert!(e.to_string().contains("need 14 knots, got 13"), "{e}");
        let mut bad = h;
        bad[3].w = -1.0;
        let mut knots = vec![0.0; 7];
        knots.extend([1.0; 7]);
        let e = RationalBSpline::from_homogeneous(6, knots.clone(), bad.to_vec()).unwrap_err();
        assert!(e.to_string().contains("pole 3"), "{e}");
        knots[7] = 0.5;
        let e = RationalBSpline::from_homogeneous(6, knots, h.to_vec()).unwrap_err();
        assert!(e.to_string().contains("multiplicity 7"), "{e}");
    }

    #[test]
    fn pieces_of_one_curve_join_c1_and_the_maps_find_their_points() {
        // one rational Bézier split at 0.3 and 0.7: the pieces join C¹ (in fact C^∞)
        let h = piece(0.1);
        let (a, rest) = split_bezier(&h, 0.3);
        let (b, c) = split_bezier(&rest, (0.7 - 0.3) / 0.7);
        let Joined {
            curve,
            knots: joints,
            maps,
        } = join_beziers(&[a.to_vec(), b.to_vec(), c.to_vec()]).unwrap();
        assert_eq!(joints.len(), 2);
        assert!(
            joints.iter().all(|j| j.continuity == KnotContinuity::C1),
            "{joints:?}"
        );
        assert_eq!(curve.homogeneous_poles().len(), 7 + 5 + 5);
        for (m, p) in maps.iter().zip([&a, &b, &c]) {
            for t in [0.0, 0.25, 0.5, 0.9, 1.0] {
                let d = (curve.eval(m.curve_parameter(t)) - bezier_eval(p, t)).norm();
                assert!(d < 1e-13, "t = {t}: {d:e}");
            }
        }
    }

    #[test]
    fn a_kink_stays_c0_and_reparametrised_pieces_join_c1() {
        let h = piece(0.2);
        let (a, b) = split_bezier(&h, 0.5);
        // a Möbius reparametrisation and a weight scale of the second piece: still the
        // same curve, and the join must undo both to be C¹
        let b2: [Vector4<f64>; 7] = std::array::from_fn(|i| b[i] * (3.0 * 1.4f64.powi(i as i32)));
        let Joined {
            curve,
            knots: joints,
            maps,
        } = join_beziers(&[a.to_vec(), b2.to_vec()]).unwrap();
        assert_eq!(joints[0].continuity, KnotContinuity::C1);
        for t in [0.0, 0.4, 1.0] {
            let d = (curve.eval(maps[1].curve_parameter(t)) - bezier_eval(&b2, t)).norm();
            assert!(d < 1e-13, "{d:e}");
        }
        // homogeneous C¹ at the knot: one-sided difference quotients agree
        let u = joints[0].knot;
        let eps = 1e-6;
        let left = (curve.eval_homogeneous(u) - curve.eval_homogeneous(u - eps)) / eps;
        let right = (curve.eval_homogeneous(u + eps) - curve.eval_homogeneous(u)) / eps;
        assert!((left - right).norm() < 1e-4 * left.norm(), "{left} {right}");
        // a kink: the second piece turned
        let mut turned = b;
        for x in turned.iter_mut().skip(1) {
            x.z += 0.5 * x.w;
        }
        let joints = join_beziers(&[a.to_vec(), turned.to_vec()]).unwrap().knots;
        assert_eq!(joints[0].continuity, KnotContinuity::C0);
        assert!(joints[0].tangent_angle > 0.01);
    }

    #[test]
    fn a_point_that_never_moves_stops_at_every_knot_and_has_no_kink() {
        // a point held at (1000, −2, 3) whose poles differ by rounding alone (as a body at
        // rest gives them, c = w/r): the legs' directions are noise, so each knot is a stop
        // (C0 with no tangent angle), never a kink of a random angle
        let still = |seed: u64| -> Vec<Vector4<f64>> {
            (0..7u64)
                .map(|i| {
                    let w = 1.0 + 0.1 * i as f64;
                    let wobble =
                        |k: u64| 1.0 + f64::EPSILON * (((seed * 7 + i) * 3 + k) % 5) as f64;
                    Vector4::new(
                        1000.0 * w * wobble(0),
                        -2.0 * w * wobble(1),
                        3.0 * w * wobble(2),
                        w,
                    )
                })
                .collect()
        };
        let pieces = [still(1), still(2), still(3)];
        let d = pieces[0][6].xyz() / pieces[0][6].w - pieces[0][5].xyz() / pieces[0][5].w;
        assert!(d.norm() > 0.0, "the legs are rounding, not zero");
        let joints = join_beziers(&pieces).unwrap().knots;
        assert_eq!(joints.len(), 2);
        for j in &joints {
            assert_eq!(j.continuity, KnotContinuity::C0, "{j:?}");
            assert_eq!(j.tangent_angle, 0.0, "{j:?}");
        }
    }
}

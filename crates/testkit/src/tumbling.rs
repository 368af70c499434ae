//! A torque-free tumbling rigid body: the smooth, physically generic rotation the accuracy
//! measurements use, with a thrown centre.

use crate::{Samples, sample_with};
use nalgebra::{Quaternion, Vector3};

/// Integration step of the reference table (time units). RK4's local error $O(h^5)$ with
/// $|\omega| \approx 1.2$ keeps the table within about $10^{-14}$ of the exact motion.
const STEP: f64 = 1e-3;

/// A rigid body with principal moments of inertia $1, 2, 3$ spinning freely from a generic
/// initial angular velocity (Euler's equations: its angular velocity wanders, so the rotation
/// has no fixed axis and its curve on $S^3$ changes torsion), its centre on a parabola (a
/// thrown body). The reference rotation is tabulated by RK4 at steps of $10^{-3}$ and interpolated
/// by cubic Hermite pieces from the tabulated $Q$ and $Q'$ (interpolation error about
/// $10^{-13}$), so any $s \in [0, T]$ can be evaluated cheaply.
#[derive(Debug, Clone, PartialEq)]
pub struct TumblingBody {
    /// $(Q, Q')$ at $s = k\cdot$ [`STEP`].
    table: Vec<(Quaternion<f64>, Quaternion<f64>)>,
    duration: f64,
}

/// $\dot\omega$ of Euler's equations for the moments $(1, 2, 3)$ in the body frame.
fn euler(w: &Vector3<f64>) -> Vector3<f64> {
    let i = [1.0, 2.0, 3.0];
    Vector3::new(
        (i[1] - i[2]) / i[0] * w.y * w.z,
        (i[2] - i[0]) / i[1] * w.z * w.x,
        (i[0] - i[1]) / i[2] * w.x * w.y,
    )
}

/// $\dot q = \tfrac12 q\,\omega$ (body-frame angular velocity).
fn q_dot(q: &Quaternion<f64>, w: &Vector3<f64>) -> Quaternion<f64> {
    q * Quaternion::from_imag(*w) * 0.5
}

impl TumblingBody {
    /// The body over $s \in [0, T]$ with `duration` $T > 0$; it turns by about 1.2 rad per
    /// unit of $s$.
    pub fn new(duration: f64) -> Self {
        let steps = (duration / STEP).ceil().max(1.0) as usize;
        let mut q = Quaternion::new(0.9, 0.1, -0.3, 0.3);
        q /= q.norm();
        let mut w = Vector3::new(0.4, 1.0, 0.35);
        let mut table = Vec::with_capacity(steps + 1);
        for _ in 0..=steps {
            table.push((q, q_dot(&q, &w)));
            // RK4 on (q, ω)
            let (k1q, k1w) = (q_dot(&q, &w), euler(&w));
            let (q2, w2) = (q + k1q * (0.5 * STEP), w + k1w * (0.5 * STEP));
            let (k2q, k2w) = (q_dot(&q2, &w2), euler(&w2));
            let (q3, w3) = (q + k2q * (0.5 * STEP), w + k2w * (0.5 * STEP));
            let (k3q, k3w) = (q_dot(&q3, &w3), euler(&w3));
            let (q4, w4) = (q + k3q * STEP, w + k3w * STEP);
            let (k4q, k4w) = (q_dot(&q4, &w4), euler(&w4));
            q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (STEP / 6.0);
            w += (k1w + k2w * 2.0 + k3w * 2.0 + k4w) * (STEP / 6.0);
            q /= q.norm();
        }
        Self {
            table,
            duration: steps as f64 * STEP,
        }
    }

    /// The length $T$ of the parameter range.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The unit quaternion $Q(s)$ and $Q'(s)$, for $s$ clamped to $[0, T]$.
    pub fn rotation(&self, s: f64) -> (Quaternion<f64>, Quaternion<f64>) {
        let x = (s.clamp(0.0, self.duration) / STEP).min((self.table.len() - 1) as f64);
        let k = (x.floor() as usize).min(self.table.len().saturating_sub(2));
        let t = x - k as f64;
        let ((a, da), (b, db)) = (self.table[k], self.table[(k + 1).min(self.table.len() - 1)]);
        let (t2, t3) = (t * t, t * t * t);
        let h = [
            2.0 * t3 - 3.0 * t2 + 1.0,
            t3 - 2.0 * t2 + t,
            -2.0 * t3 + 3.0 * t2,
            t3 - t2,
        ];
        let dh = [
            6.0 * t2 - 6.0 * t,
            3.0 * t2 - 4.0 * t + 1.0,
            -6.0 * t2 + 6.0 * t,
            3.0 * t2 - 2.0 * t,
        ];
        let v = a * h[0] + da * (h[1] * STEP) + b * h[2] + db * (h[3] * STEP);
        let d = (a * dh[0] + da * (dh[1] * STEP) + b * dh[2] + db * (dh[3] * STEP)) / STEP;
        crate::spec::normalize_with_derivative(v, d)
    }

    /// The centre $c(s) = (s + 0.2\sin 1.3s,\ 0.4s + 0.3\sin s,\ 2s - 0.5s^2 + 0.05s^3)$
    /// (a thrown body, bent out of its plane) and $c'(s)$.
    pub fn center(&self, s: f64) -> (Vector3<f64>, Vector3<f64>) {
        (
            Vector3::new(
                s + 0.2 * (1.3 * s).sin(),
                0.4 * s + 0.3 * s.sin(),
                2.0 * s - 0.5 * s * s + 0.05 * s * s * s,
            ),
            Vector3::new(
                1.0 + 0.26 * (1.3 * s).cos(),
                0.4 + 0.3 * s.cos(),
                2.0 - s + 0.15 * s * s,
            ),
        )
    }

    /// Hermite data at `count` ≥ 2 equally spaced parameters spanning $[0, T]$.
    pub fn sample_uniform(&self, count: usize) -> Samples {
        let n = count.max(2) - 1;
        let s: Vec<f64> = (0..=n)
            .map(|i| self.duration * i as f64 / n as f64)
            .collect();
        sample_with(&s, |s| self.rotation(s), |s| self.center(s))
    }
}

/// The distance from the point `p` to the nearest point of the curve `curve` on
/// $[lo, hi]$ (coarse scan, then golden-section refinement), and the parameter there.
pub fn distance_to_path(
    p: &Vector3<f64>,
    curve: impl Fn(f64) -> Vector3<f64>,
    lo: f64,
    hi: f64,
) -> (f64, f64) {
    let f = |s: f64| (curve(s) - p).norm_squared();
    let s = minimise(f, lo, hi);
    ((curve(s) - p).norm(), s)
}

/// The angle between the rotation of `q` (any length) and the nearest rotation of the
/// curve `curve` on $[lo, hi]$: a coarse scan, golden-section refinement of
/// $\sin^2(\text{angle}/2)$, and the accurate atan2-based angle at the minimum.
pub fn distance_to_curve(
    q: &Quaternion<f64>,
    curve: impl Fn(f64) -> Quaternion<f64>,
    lo: f64,
    hi: f64,
) -> (f64, f64) {
    let f = |s: f64| {
        let r = q.conjugate() * curve(s);
        r.imag().norm_squared() / r.norm_squared()
    };
    let s = minimise(f, lo, hi);
    let r = q.conjugate() * curve(s);
    (2.0 * r.imag().norm().atan2(r.w.abs()), s)
}

/// The minimiser of `f` on $[lo, hi]$: a coarse scan of 33 points, then 80 golden-section
/// steps around the best one.
fn minimise(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let n = 32;
    let (mut best, mut best_f) = (lo, f64::INFINITY);
    for i in 0..=n {
        let s = lo + (hi - lo) * i as f64 / n as f64;
        let v = f(s);
        if v < best_f {
            best = s;
            best_f = v;
        }
    }
    let h = (hi - lo) / n as f64;
    let (mut a, mut b) = ((best - h).max(lo), (best + h).min(hi));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let x1 = b - g * (b - a);
        let x2 = a + g * (b - a);
        if f(x1) < f(x2) {
            b = x2;
        } else {
            a = x1;
        }
    }
    0.5 * (a + b)
}

//! Reference data for rational-motion: the source's worked example and seeded smooth test
//! motions, shared by the tests, the benchmarks and `ratmotion demo`.
//!
//! - [`spec`]: the curves of the source's worked example with their analytic derivatives,
//!   and the reference values recomputed independently (the project's `docs/maths.md`,
//!   §10).
//! - [`SmoothMotion`]: seeded random smooth motions (sums of a few sinusoids) with exact
//!   derivatives, to sample Hermite data from.
//! - [`TumblingBody`]: a torque-free rigid body (the accuracy measurements' motion), and
//!   [`distance_to_curve`], the geometric error of a rotation against a reference curve.
//!
//! ```
//! use rational_motion_testkit::{spec, SmoothMotion};
//! let data = spec::sample(&[0.0, 1.0, 2.0]);
//! assert_eq!(data.rotations.len(), 3);
//! assert!((data.rotations[1].norm() - 1.0).abs() < 1e-15);
//! let m = SmoothMotion::new(7);
//! let (q, u) = m.rotation(0.3);
//! assert!(q.dot(&u).abs() < 1e-14); // velocity quaternions of unit curves are ⟂ Q
//! ```

#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

use nalgebra::{Quaternion, Unit, Vector3};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

pub mod spec;
mod tumbling;

pub use tumbling::{TumblingBody, distance_to_curve, distance_to_path};

/// The relative error with which a quadrature rule on $[0, 1]$ (nodes, weights)
/// integrates the monomial $t^k$, whose integral is $1/(k+1)$.
pub fn monomial_error(nodes: &[f64], weights: &[f64], k: i32) -> f64 {
    let got: f64 = nodes.iter().zip(weights).map(|(t, w)| w * t.powi(k)).sum();
    let exact = 1.0 / (k as f64 + 1.0);
    ((got - exact) / exact).abs()
}

/// Hermite data sampled from a motion: rotations $Q_\ell$, velocity quaternions $U_\ell$,
/// centres $C_\ell$ and unit tangents $d_\ell$, all with respect to the sampling parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    /// The parameter values sampled.
    pub s: Vec<f64>,
    /// Unit quaternions $Q_\ell$.
    pub rotations: Vec<Quaternion<f64>>,
    /// Velocity quaternions $U_\ell = \tilde q'(s_\ell)$.
    pub velocities: Vec<Quaternion<f64>>,
    /// Centres $C_\ell$.
    pub centers: Vec<Vector3<f64>>,
    /// Unit tangents $d_\ell$ of the centre curve.
    pub tangents: Vec<Vector3<f64>>,
}

impl Samples {
    /// The rotations and velocity quaternions of positions `first`, `first + 1`,
    /// `first + 2`: one segment's data for the spherical solve.
    ///
    /// # Panics
    /// When fewer than `first + 3` positions were sampled.
    pub fn segment_quaternions(
        &self,
        first: usize,
    ) -> ([Quaternion<f64>; 3], [Quaternion<f64>; 3]) {
        let three = |v: &[Quaternion<f64>]| [v[first], v[first + 1], v[first + 2]];
        (three(&self.rotations), three(&self.velocities))
    }

    /// The centres of positions `first`, `first + 1`, `first + 2`.
    ///
    /// # Panics
    /// When fewer than `first + 3` positions were sampled.
    pub fn segment_centers(&self, first: usize) -> [Vector3<f64>; 3] {
        [
            self.centers[first],
            self.centers[first + 1],
            self.centers[first + 2],
        ]
    }

    /// The unit tangents of positions `first`, `first + 1`, `first + 2`.
    ///
    /// # Panics
    /// When fewer than `first + 3` positions were sampled.
    pub fn segment_tangents(&self, first: usize) -> [Unit<Vector3<f64>>; 3] {
        std::array::from_fn(|i| Unit::new_normalize(self.tangents[first + i]))
    }
}

pub use spec::normalize_with_derivative;

/// A seeded random smooth motion: each quaternion component is a constant (together a
/// vector of length 1.5) plus three sinusoids $a \sin(f s + p)$ with $|a| < 0.4$ and
/// frequencies in $\[0.2, 0.9\]$; each centre component a linear drift plus three sinusoids
/// with $|a| < 2$. The rotation turns by well under a radian per unit of $s$; sampled at
/// spacings up to about 0.5, most seeds give admissible data (the rest have a torsion sign
/// change inside a segment, see the spherical crate).
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothMotion {
    rot: [[(f64, f64, f64); 3]; 4],
    rot_base: [f64; 4],
    pos: [[(f64, f64, f64); 3]; 3],
    pos_drift: Vector3<f64>,
}

impl SmoothMotion {
    /// The motion of the given seed.
    pub fn new(seed: u64) -> Self {
        let mut rng = StdRng::seed_from_u64(seed);
        let mut wave = |amp: f64| {
            (
                rng.random_range(-amp..amp),
                rng.random_range(0.2..0.9),
                rng.random_range(0.0..std::f64::consts::TAU),
            )
        };
        let rot = std::array::from_fn(|_| std::array::from_fn(|_| wave(0.4)));
        let pos = std::array::from_fn(|_| std::array::from_fn(|_| wave(2.0)));
        let mut rng = StdRng::seed_from_u64(seed ^ 0x9e37_79b9_7f4a_7c15);
        // a base of length 1.5 against waves of at most 3 · 0.4 per component: |q| can
        // dip towards zero only when all twelve waves conspire, which the seeds used do
        // not do, so the normalised curve turns smoothly
        let dir: [f64; 4] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
        let len = dir.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-3);
        let rot_base = dir.map(|x| 1.5 * x / len);
        let pos_drift = Vector3::new(
            rng.random_range(0.5..1.5),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        Self {
            rot,
            rot_base,
            pos,
            pos_drift,
        }
    }

    fn wave_sum(waves: &[(f64, f64, f64); 3], s: f64) -> (f64, f64) {
        waves.iter().fold((0.0, 0.0), |(v, d), (a, f, p)| {
            (v + a * (f * s + p).sin(), d + a * f * (f * s + p).cos())
        })
    }

    /// The unit quaternion $Q(s)$ and its velocity quaternion $Q'(s)$.
    pub fn rotation(&self, s: f64) -> (Quaternion<f64>, Quaternion<f64>) {
        let mut v = [0.0; 4];
        let mut d = [0.0; 4];
        for c in 0..4 {
            let (a, b) = Self::wave_sum(&self.rot[c], s);
            v[c] = self.rot_base[c] + a;
            d[c] = b;
        }
        normalize_with_derivative(
            Quaternion::new(v[0], v[1], v[2], v[3]),
            Quaternion::new(d[0], d[1], d[2], d[3]),
        )
    }

    /// The centre $c(s)$ and its derivative $c'(s)$.
    pub fn center(&self, s: f64) -> (Vector3<f64>, Vector3<f64>) {
        let mut v = self.pos_drift * s;
        let mut d = self.pos_drift;
        for c in 0..3 {
            let (a, b) = Self::wave_sum(&self.pos[c], s);
            v[c] += a;
            d[c] += b;
        }
        (v, d)
    }

    /// Hermite data at `s_values`.
    pub fn sample(&self, s_values: &[f64]) -> Samples {
        sample_with(s_values, |s| self.rotation(s), |s| self.center(s))
    }

    /// Hermite data at `count` equally spaced parameters `start, start + h, …`.
    pub fn sample_uniform(&self, start: f64, h: f64, count: usize) -> Samples {
        let s: Vec<f64> = (0..count).map(|i| start + h * i as f64).collect();
        self.sample(&s)
    }
}

/// A seeded helical motion that stays admissible for any number of positions: the
/// rotation $Q(s) = e^{a s n_1/2}\,Q_0\,e^{b s n_2/2}$ (uniform turns about a fixed world
/// axis and a fixed body axis at once: a Clifford helix on $S^3$, whose torsion
/// $\det(Q, Q', Q'', Q''')$ never changes sign), and a centre on a slowly widening helix.
/// Used for long benchmark motions, where a single inadmissible segment would stop a fit.
#[derive(Debug, Clone, PartialEq)]
pub struct HelicalMotion {
    q0: Quaternion<f64>,
    n1: Vector3<f64>,
    n2: Vector3<f64>,
    a: f64,
    b: f64,
    radius: f64,
    omega: f64,
    climb: f64,
}

impl HelicalMotion {
    /// The motion of the given seed.
    pub fn new(seed: u64) -> Self {
        let mut rng = StdRng::seed_from_u64(seed);
        let mut unit = || {
            let v: Vector3<f64> = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            v / v.norm().max(1e-9)
        };
        let (n1, n2, d) = (unit(), unit(), unit());
        let q0 = Quaternion::new(0.8, d.x * 0.6, d.y * 0.6, d.z * 0.6);
        let mut rng = StdRng::seed_from_u64(seed.wrapping_add(1));
        Self {
            q0: q0 / q0.norm(),
            n1,
            n2,
            a: rng.random_range(0.3..0.6),
            b: rng.random_range(0.2..0.4),
            radius: rng.random_range(1.0..3.0),
            omega: rng.random_range(0.2..0.5),
            climb: rng.random_range(0.2..0.6),
        }
    }

    /// $Q(s)$ and $Q'(s) = \tfrac12 a n_1 Q + \tfrac12 b\, Q n_2$.
    pub fn rotation(&self, s: f64) -> (Quaternion<f64>, Quaternion<f64>) {
        let turn = |n: &Vector3<f64>, angle: f64| {
            let (sin, cos) = (0.5 * angle).sin_cos();
            Quaternion::new(cos, n.x * sin, n.y * sin, n.z * sin)
        };
        let q = turn(&self.n1, self.a * s) * self.q0 * turn(&self.n2, self.b * s);
        let dq = Quaternion::from_imag(self.n1) * q * (0.5 * self.a)
            + q * Quaternion::from_imag(self.n2) * (0.5 * self.b);
        (q, dq)
    }

    /// $c(s)$ and $c'(s)$.
    pub fn center(&self, s: f64) -> (Vector3<f64>, Vector3<f64>) {
        let r = self.radius * (1.0 + 0.02 * s);
        let dr = self.radius * 0.02;
        let (sin, cos) = (self.omega * s).sin_cos();
        (
            Vector3::new(r * cos, r * sin, self.climb * s),
            Vector3::new(
                dr * cos - r * self.omega * sin,
                dr * sin + r * self.omega * cos,
                self.climb,
            ),
        )
    }

    /// Hermite data at `count` equally spaced parameters `0, h, 2h, …`.
    pub fn sample_uniform(&self, h: f64, count: usize) -> Samples {
        let s: Vec<f64> = (0..count).map(|i| h * i as f64).collect();
        sample_with(&s, |s| self.rotation(s), |s| self.center(s))
    }
}

/// Samples a motion given by its rotation and centre functions (value and derivative).
pub fn sample_with(
    s_values: &[f64],
    rotation: impl Fn(f64) -> (Quaternion<f64>, Quaternion<f64>),
    center: impl Fn(f64) -> (Vector3<f64>, Vector3<f64>),
) -> Samples {
    let mut out = Samples {
        s: s_values.to_vec(),
        rotations: Vec::new(),
        velocities: Vec::new(),
        centers: Vec::new(),
        tangents: Vec::new(),
    };
    for &s in s_values {
        let (q, u) = rotation(s);
        let (c, dc) = center(s);
        out.rotations.push(q);
        out.velocities.push(u);
        out.centers.push(c);
        out.tangents.push(dc.normalize());
    }
    out
}

//! The minimal-energy cubic quaternion spline of a run of segments
//! ([maths §4b](crate::maths#spherical-energy)): for fixed middle parameters every condition
//! of [(1)](crate::maths#eq-1) is linear in the unknowns, and the fairest member of the family
//! minimises $\sum_k w_k\int_0^1 |q_k''|^2\,dt$. Solved directly: each segment's conditions
//! are made independent (degenerate data make some of them vanish or repeat), and the
//! optimality system, banded along the run, to a banded LU with partial pivoting.

use crate::band::Band;
use nalgebra::{Quaternion, Vector3};
use rational_motion_quat::QuatPoly;

/// One entry of a sparse matrix (duplicates are summed).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    row: usize,
    col: usize,
    val: f64,
}

impl Entry {
    fn new(row: usize, col: usize, val: f64) -> Self {
        Self { row, col, val }
    }
}

/// What is known of the derivative at a knot (an even position).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Knot {
    /// The direction $U$ is fixed (given, or shared with a closed-form neighbour):
    /// $q' = \mu Q + \varphi U$ on each side, $\mu$ and $\varphi$ unknown per side.
    Fixed(Quaternion<f64>),
    /// The direction is chosen: $q' = \mu Q + \psi V$ on each side with the side's weight
    /// $\psi$ (its segment's size) and one $V = \tfrac12\omega Q$ shared by both sides.
    Free,
    /// A rest: $q' = \mu Q$ on each side.
    Rest,
}

/// What is known of the derivative at a middle position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Middle {
    /// Given: $q'(t_2) = \mu_2 Q_2 + \kappa U_2$ with $\kappa = \lambda_2\varphi_2 > 0$, and
    /// $q(t_2) = \lambda_2 Q_2$ with $\lambda_2$ an unknown.
    Fixed(Quaternion<f64>),
    /// Chosen by the energy: no condition on $q'(t_2)$.
    Free,
    /// A given rest: $q'(t_2) = \mu_2 Q_2$ and $q(t_2) = \lambda_2 Q_2$.
    Rest,
}

/// One run of consecutive segments to solve together.
#[derive(Debug, Clone)]
pub(crate) struct Run<'a> {
    /// All rotations of the spline (unit, aligned).
    pub(crate) rotations: &'a [Quaternion<f64>],
    /// The run's first segment.
    pub(crate) first: usize,
    /// Knot kinds, one per knot of the run (segments + 1), from knot `first`.
    pub(crate) knots: Vec<Knot>,
    /// Middle kinds, one per segment.
    pub(crate) middles: Vec<Middle>,
    /// Middle parameters, one per segment, inside (0, 1).
    pub(crate) t2: Vec<f64>,
    /// Segment sizes $L_k > 0$: the weights $\psi$ of free knots and $w_k = L_k^{-3}$ of the
    /// energy.
    pub(crate) sizes: Vec<f64>,
    /// Per knot, each side (0 left, 1 right) of a fixed direction: a speed factor φ held at
    /// this value (a floor the energy would go below, [maths §4b](crate::maths#speed-floor)).
    pub(crate) pins: Vec<[Option<f64>; 2]>,
    /// Per segment: the speed factor $\varphi_2 = \kappa/\lambda_2$ of a given middle velocity
    /// held at this value (the row $\kappa - \varphi_2\lambda_2 = 0$).
    pub(crate) middle_pins: Vec<Option<f64>>,
    /// Per segment: the scale $\lambda_2$, where it is an unknown, held at this value.
    pub(crate) lambda_pins: Vec<Option<f64>>,
}

impl Run<'_> {
    /// The three rotations $Q_1, Q_2, Q_3$ of the run's segment `s` (positions
    /// $2k, 2k + 1, 2k + 2$ of the spline, $k$ = `first + s`).
    pub(crate) fn segment_rotations(
        &self,
        s: usize,
    ) -> (Quaternion<f64>, Quaternion<f64>, Quaternion<f64>) {
        let k = self.first + s;
        (
            self.rotations[2 * k],
            self.rotations[2 * k + 1],
            self.rotations[2 * k + 2],
        )
    }
}

/// One solved segment of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Solved {
    pub(crate) q: QuatPoly<4>,
    pub(crate) lambda2: f64,
    pub(crate) phi: [f64; 3],
    pub(crate) mu: [f64; 3],
    /// The velocity quaternions of the three positions: given, or chosen (the direction
    /// of $q'^\perp$ per unit $\varphi$; zero at a rest).
    pub(crate) velocities: [Quaternion<f64>; 3],
}

/// A fixed knot direction the body would turn against: the speed factor on one side (0
/// left, 1 right) is not positive. `knot` counts from the run's first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Backward {
    pub(crate) knot: usize,
    pub(crate) side: usize,
    pub(crate) phi: f64,
}

/// Why a run has no admissible solution.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Infeasible {
    /// Fixed knot directions the body would turn against, every one of them.
    Backwards(Vec<Backward>),
    /// The speed factor of a given middle velocity is not positive.
    BackwardsMiddle { segment: usize, phi: f64 },
    /// The conditions contradict each other (given velocities no cubic can meet).
    Inconsistent { segment: usize, residual: f64 },
    /// The scale λ₂, where it is an unknown, is not positive: the cubic reaches the middle
    /// rotation through $-Q_2$.
    NegativeLambda { segment: usize, lambda2: f64 },
    /// The factorisation failed (only under severe rounding).
    Singular,
}

/// The Gram matrix $\int_0^1 H_a'' H_b''$ of the cubic Hermite basis
/// $(H_0, H_1, H_2, H_3)$ for $(q(0), q'(0), q(1), q'(1))$ ([maths](crate::maths#spherical-energy)).
const GRAM: [[f64; 4]; 4] = [
    [12.0, 6.0, -12.0, 6.0],
    [6.0, 4.0, -6.0, 2.0],
    [-12.0, -6.0, 12.0, -6.0],
    [6.0, 2.0, -6.0, 4.0],
];

/// Cubic Hermite basis values and first derivatives at `t`.
fn hermite(t: f64) -> ([f64; 4], [f64; 4]) {
    let (t2, t3) = (t * t, t * t * t);
    (
        [
            2.0 * t3 - 3.0 * t2 + 1.0,
            t3 - 2.0 * t2 + t,
            -2.0 * t3 + 3.0 * t2,
            t3 - t2,
        ],
        [
            6.0 * t2 - 6.0 * t,
            3.0 * t2 - 4.0 * t + 1.0,
            -6.0 * t2 + 6.0 * t,
            3.0 * t2 - 2.0 * t,
        ],
    )
}

/// A quaternion-valued linear expression $\sum_i c_i x_i$ in the unknowns: at most four
/// terms (μ and φ, or μ and the three components of ω).
#[derive(Debug, Clone, Copy, Default)]
struct Linear {
    terms: [(usize, Quaternion<f64>); 4],
    len: usize,
}

impl Linear {
    fn push(&mut self, index: usize, c: Quaternion<f64>) {
        self.terms[self.len] = (index, c);
        self.len += 1;
    }

    fn terms(&self) -> &[(usize, Quaternion<f64>)] {
        &self.terms[..self.len]
    }

    fn eval(&self, x: &[f64]) -> Quaternion<f64> {
        self.terms()
            .iter()
            .fold(Quaternion::new(0.0, 0.0, 0.0, 0.0), |acc, (i, c)| {
                acc + c * x[*i]
            })
    }
}

/// Where each unknown of the run is.
struct Layout {
    /// Per knot: μ of the left side, μ of the right side (absent at the run's ends).
    mu: Vec<[Option<usize>; 2]>,
    /// Per fixed knot: φ of the left and right side.
    phi: Vec<[Option<usize>; 2]>,
    /// Per free knot: the first of ω's three components.
    omega: Vec<Option<usize>>,
    /// Per segment: μ₂, φ₂ of a given middle velocity (μ₂ alone at a given rest).
    middle: Vec<[Option<usize>; 2]>,
    /// Per segment: λ₂ where it is an unknown (else λ₂ = 1).
    lambda: Vec<Option<usize>>,
    /// Per knot: its first unknown (the knot's, then the next segment's own).
    starts: Vec<usize>,
    count: usize,
}

impl Layout {
    fn new(run: &Run) -> Self {
        let n = run.middles.len();
        let count = std::cell::Cell::new(0);
        let mut next = || {
            let c = count.get();
            count.set(c + 1);
            c
        };
        let (mut mu, mut phi, mut omega) = (Vec::new(), Vec::new(), Vec::new());
        let mut middle = Vec::new();
        let mut lambda = Vec::new();
        let mut starts = Vec::with_capacity(n + 1);
        for j in 0..=n {
            starts.push(count.get());
            let sides = [j > 0, j < n];
            let m = sides.map(|s| s.then(&mut next));
            mu.push(m);
            match run.knots[j] {
                Knot::Fixed(_) => {
                    phi.push(sides.map(|s| s.then(&mut next)));
                    omega.push(None);
                }
                Knot::Free => {
                    phi.push([None, None]);
                    let first = next();
                    next();
                    next();
                    omega.push(Some(first));
                }
                Knot::Rest => {
                    phi.push([None, None]);
                    omega.push(None);
                }
            }
            if j < n {
                // λ₂ is an unknown where the middle velocity is given, and where a rest and
                // no chosen direction bound the segment (a rest leaves one unknown, μ, for
                // its side: without λ₂ the four value equations would have three)
                let chosen =
                    matches!(run.knots[j], Knot::Free) || matches!(run.knots[j + 1], Knot::Free);
                let rest =
                    matches!(run.knots[j], Knot::Rest) || matches!(run.knots[j + 1], Knot::Rest);
                let free_scale = !matches!(run.middles[j], Middle::Free) || (rest && !chosen);
                lambda.push(free_scale.then(&mut next));
                middle.push(match run.middles[j] {
                    Middle::Fixed(_) => [Some(next()), Some(next())],
                    Middle::Rest => [Some(next()), None],
                    Middle::Free => [None, None],
                });
            }
        }
        Self {
            mu,
            phi,
            omega,
            middle,
            lambda,
            starts,
            count: count.get(),
        }
    }

    /// $q'$ at knot `j` on `side` (0 left, 1 right) of segment with size `size`.
    fn derivative(&self, run: &Run, j: usize, side: usize, size: f64) -> Linear {
        let q = run.rotations[2 * (run.first + j)];
        let mut e = Linear::default();
        if let Some(i) = self.mu[j][side] {
            e.push(i, q);
        }
        match run.knots[j] {
            Knot::Fixed(u) => {
                if let Some(i) = self.phi[j][side] {
                    e.push(i, u);
                }
            }
            Knot::Free => {
                if let Some(i) = self.omega[j] {
                    // V = ½ ω Q for ω = e₀, e₁, e₂, scaled by the side's weight ψ = size
                    for (c, axis) in [Vector3::x(), Vector3::y(), Vector3::z()]
                        .iter()
                        .enumerate()
                    {
                        e.push(i + c, Quaternion::from_imag(*axis) * q * (0.5 * size));
                    }
                }
            }
            Knot::Rest => {}
        }
        e
    }
}

/// The quadratic energy, the conditions, and their assembly.
struct Problem {
    layout: Layout,
    /// Hessian of $E = \tfrac12 x^\top H x + g^\top x$ (lower triangle, duplicates summed).
    hessian: Vec<Entry>,
    gradient: Vec<f64>,
    /// Condition rows: sparse entries and right-hand side.
    rows: Vec<(Vec<(usize, f64)>, f64)>,
    /// The first row of each segment's conditions.
    segment_rows: Vec<usize>,
    /// Per segment: m0, m1 as linear expressions.
    ends: Vec<[Linear; 2]>,
}

impl Problem {
    fn new(run: &Run) -> Self {
        let layout = Layout::new(run);
        let n = run.middles.len();
        let mut hessian = Vec::new();
        let mut gradient = vec![0.0; layout.count];
        let mut rows = Vec::new();
        let mut segment_rows = Vec::with_capacity(n);
        let mut ends = Vec::with_capacity(n);
        for s in 0..n {
            let (q1, q2, q3) = run.segment_rotations(s);
            let size = run.sizes[s];
            let m0 = layout.derivative(run, s, 1, size);
            let m1 = layout.derivative(run, s + 1, 0, size);
            // energy: w Σ_ab G_ab x_a·x_b with x = (Q1, m0, Q3, m1), w = 1/L³
            let w = 1.0 / (size * size * size);
            let m = [(1usize, &m0), (3usize, &m1)];
            for (a, ma) in m {
                for (b, mb) in m {
                    for (i, ci) in ma.terms() {
                        for (j, cj) in mb.terms() {
                            if i >= j {
                                let v = 2.0 * w * GRAM[a][b] * ci.dot(cj);
                                hessian.push(Entry::new(*i, *j, v));
                            }
                        }
                    }
                }
                for (qa, qv) in [(0usize, q1), (2usize, q3)] {
                    for (i, ci) in ma.terms() {
                        // the cross terms appear twice in Σ_ab
                        gradient[*i] += 2.0 * w * GRAM[qa][a] * qv.dot(ci);
                    }
                }
            }
            // conditions at t₂
            segment_rows.push(rows.len());
            let (h, dh) = hermite(run.t2[s]);
            // q(t₂) = λ₂Q₂: with a free middle the chosen cubic passes through the unit
            // quaternion itself (λ₂ = 1; a free scale would let the energy shrink the cubic
            // towards the origin, maths §4b); with a given middle velocity, or between a
            // rest and no chosen direction, λ₂ is an unknown, as in (1)
            let fixed_scale = if layout.lambda[s].is_some() { 0.0 } else { 1.0 };
            let value_rhs = q2 * fixed_scale - (q1 * h[0] + q3 * h[2]);
            let slope_rhs = -(q1 * dh[0] + q3 * dh[2]);
            let conditions: [(Option<[f64; 4]>, Quaternion<f64>); 2] = [
                (Some(h), value_rhs),
                (
                    (!matches!(run.middles[s], Middle::Free)).then_some(dh),
                    slope_rhs,
                ),
            ];
            for (which, (basis, rhs)) in conditions.into_iter().enumerate() {
                let Some(basis) = basis else { continue };
                for r in 0..4 {
                    let mut entries = Vec::with_capacity(10);
                    for (i, c) in m0.terms() {
                        entries.push((*i, basis[1] * c.coords[r]));
                    }
                    for (i, c) in m1.terms() {
                        entries.push((*i, basis[3] * c.coords[r]));
                    }
                    if which == 0 {
                        if let Some(i) = layout.lambda[s] {
                            entries.push((i, -q2.coords[r]));
                        }
                    } else {
                        if let Some(i) = layout.middle[s][0] {
                            entries.push((i, -q2.coords[r]));
                        }
                        if let (Some(i), Middle::Fixed(u)) = (layout.middle[s][1], run.middles[s]) {
                            entries.push((i, -u.coords[r]));
                        }
                    }
                    rows.push((entries, rhs.coords[r]));
                }
            }
            // speed factors held at their floors (maths §4b, "speed floors"): one row each
            for (j, side) in [(s, 1), (s + 1, 0)] {
                if let (Some(value), Some(i)) = (run.pins[j][side], layout.phi[j][side]) {
                    rows.push((vec![(i, 1.0)], value));
                }
            }
            if let (Some(value), Some(i)) = (run.middle_pins[s], layout.middle[s][1]) {
                match layout.lambda[s] {
                    Some(l) => rows.push((vec![(i, 1.0), (l, -value)], 0.0)),
                    None => rows.push((vec![(i, 1.0)], value)),
                }
            }
            if let (Some(value), Some(l)) = (run.lambda_pins[s], layout.lambda[s]) {
                rows.push((vec![(l, 1.0)], value));
            }
            ends.push([m0, m1]);
        }
        Self {
            layout,
            hessian,
            gradient,
            rows,
            segment_rows,
            ends,
        }
    }

    fn residuals(&self, x: &[f64]) -> Vec<f64> {
        self.rows
            .iter()
            .map(|(entries, rhs)| entries.iter().map(|(i, a)| a * x[*i]).sum::<f64>() - rhs)
            .collect()
    }
}

/// A condition of a segment whose part independent of the segment's earlier conditions is
/// at most this times its size is dependent on them (kept, such a row would amplify the
/// rounding of its right-hand side by the inverse of that part: measured, given velocities
/// met to 5e-9 rad with 1e-12 here, to 2e-13 with 1e-9) (degenerate data: a rotation about one axis makes the
/// conditions off the axis vanish identically) and is dropped from the solve; what it asks
/// is then checked against [`CONSISTENT`].
const DEPENDENT: f64 = 1e-9;

/// At most this many steps of iterative refinement after the direct solve.
const REFINEMENTS: usize = 20;

/// Conditions met to this (relative to the rotations' unit size) count as met.
const CONSISTENT: f64 = 1e-10;

/// One segment's conditions made independent: orthonormal rows over its unknowns.
struct Independent {
    /// The unknowns the rows involve.
    columns: Vec<usize>,
    /// Orthonormal rows (one per kept direction) over `columns`, and their right-hand side.
    rows: Vec<(Vec<f64>, f64)>,
}

/// The rows of one segment, orthonormalised by Gram–Schmidt with the dependent ones
/// ([`DEPENDENT`]) dropped: the kept rows span the same conditions, and what a dropped row
/// asks is checked afterwards against [`CONSISTENT`].
fn independent(rows: &[(Vec<(usize, f64)>, f64)]) -> Independent {
    let mut columns: Vec<usize> = rows
        .iter()
        .flat_map(|(e, _)| e.iter().map(|(i, _)| *i))
        .collect();
    columns.sort_unstable();
    columns.dedup();
    let mut m = nalgebra::DMatrix::<f64>::zeros(rows.len(), columns.len());
    let mut b = vec![0.0; rows.len()];
    for (r, (entries, rhs)) in rows.iter().enumerate() {
        for (i, a) in entries {
            if let Ok(c) = columns.binary_search(i) {
                m[(r, c)] += a;
            }
        }
        b[r] = *rhs;
    }
    // modified Gram–Schmidt on the rows, twice per row (so that the kept rows are
    // orthonormal to rounding), keeping a row only if what is new in it is more than
    // DEPENDENT of its size; the right-hand sides follow the same operations
    let width = columns.len();
    let mut out: Vec<(Vec<f64>, f64)> = Vec::with_capacity(rows.len());
    for r in 0..rows.len() {
        let mut row: Vec<f64> = (0..width).map(|c| m[(r, c)]).collect();
        let mut rhs = b[r];
        let size = row.iter().map(|x| x * x).sum::<f64>().sqrt();
        for _ in 0..2 {
            for (kept, kept_rhs) in &out {
                let dot: f64 = row.iter().zip(kept).map(|(a, b)| a * b).sum();
                for (x, k) in row.iter_mut().zip(kept) {
                    *x -= dot * k;
                }
                rhs -= dot * kept_rhs;
            }
        }
        let norm = row.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm > DEPENDENT * size && norm > 0.0 {
            row.iter_mut().for_each(|x| *x /= norm);
            out.push((row, rhs / norm));
        }
    }
    Independent { columns, rows: out }
}

/// Solves the system of `entries` (row, column, value; duplicates summed) for `rhs` by a
/// banded LU with partial pivoting ([`Band`]), then iterative refinement until the residual
/// stops falling.
fn solve_banded(
    n: usize,
    entries: &[(usize, usize, f64)],
    rhs: &[f64],
) -> Result<Vec<f64>, Infeasible> {
    let (mut kl, mut ku) = (0usize, 0usize);
    for (r, c, _) in entries {
        kl = kl.max(r.saturating_sub(*c));
        ku = ku.max(c.saturating_sub(*r));
    }
    let mut band = Band::zeros(n, kl, ku);
    for (r, c, v) in entries {
        band.add(*r, *c, *v);
    }
    band.factor().map_err(|_| Infeasible::Singular)?;
    let mut solution = rhs.to_vec();
    band.solve(&mut solution);
    let mut last = f64::INFINITY;
    let mut residual = vec![0.0; n];
    for _ in 0..REFINEMENTS {
        residual.copy_from_slice(rhs);
        for (r, c, v) in entries {
            residual[*r] -= v * solution[*c];
        }
        let size = residual.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if !(size < 0.5 * last) {
            break;
        }
        last = size;
        band.solve(&mut residual);
        for (x, d) in solution.iter_mut().zip(&residual) {
            *x += d;
        }
    }
    Ok(solution)
}

/// Solves a run: minimal energy subject to the conditions, then the admissibility checks.
///
/// The conditions of each segment are made independent ([`independent`]) and the
/// optimality conditions $\begin{pmatrix} H & A^\top \cr A & 0\end{pmatrix}
/// \binom{x}{y} = \binom{-g}{b}$ are solved directly by a banded LU ([`Band`]): $H$ is positive
/// definite on the null space of $A$, and $A$ has independent rows, so the matrix is
/// invertible ([maths §4b](crate::maths#spherical-energy)).
pub(crate) fn solve(run: &Run) -> Result<Vec<Solved>, Infeasible> {
    let p = Problem::new(run);
    let n_x = p.layout.count;
    let blocks: Vec<Independent> = (0..p.segment_rows.len())
        .map(|s| {
            let first = p.segment_rows[s];
            let last = p.segment_rows.get(s + 1).copied().unwrap_or(p.rows.len());
            independent(&p.rows[first..last])
        })
        .collect();
    // the conditions' scale matched to the energy's, for the pivoting
    let mut diag_h = 0.0f64;
    let mut diagonal_entries = 0usize;
    for t in &p.hessian {
        if t.row == t.col {
            diag_h += t.val.abs();
            diagonal_entries += 1;
        }
    }
    let scale = (diag_h / diagonal_entries.max(1) as f64).sqrt().max(1e-150);
    let n_y: usize = blocks.iter().map(|b| b.rows.len()).sum();
    let n = n_x + n_y;
    // a banded order: each knot's unknowns (with the next segment's own), then the
    // conditions of the segment before it
    let mut position = vec![0usize; n];
    let mut next = 0;
    let mut multiplier = n_x;
    for j in 0..p.layout.starts.len() {
        let end = p.layout.starts.get(j + 1).copied().unwrap_or(n_x);
        for i in p.layout.starts[j]..end {
            position[i] = next;
            next += 1;
        }
        if let Some(block) = j.checked_sub(1).and_then(|s| blocks.get(s)) {
            for _ in &block.rows {
                position[multiplier] = next;
                multiplier += 1;
                next += 1;
            }
        }
    }
    let mut entries: Vec<(usize, usize, f64)> =
        Vec::with_capacity(2 * p.hessian.len() + 2 * n_y * 16);
    for t in &p.hessian {
        let (r, c) = (position[t.row], position[t.col]);
        entries.push((r, c, t.val));
        if r != c {
            entries.push((c, r, t.val));
        }
    }
    let mut rhs = vec![0.0; n];
    for i in 0..n_x {
        rhs[position[i]] = -p.gradient[i];
    }
    let mut row = n_x;
    for block in &blocks {
        for (coefficients, b) in &block.rows {
            let r = position[row];
            for (c, a) in block.columns.iter().zip(coefficients) {
                if *a != 0.0 {
                    entries.push((r, position[*c], scale * a));
                    entries.push((position[*c], r, scale * a));
                }
            }
            rhs[r] = scale * b;
            row += 1;
        }
    }
    let solution = solve_banded(n, &entries, &rhs)?;
    let x: Vec<f64> = (0..n_x).map(|i| solution[position[i]]).collect();
    if !x.iter().all(|v| v.is_finite()) {
        return Err(Infeasible::Singular);
    }
    let r = p.residuals(&x);
    for (s, &first) in p.segment_rows.iter().enumerate() {
        let last = p.segment_rows.get(s + 1).copied().unwrap_or(r.len());
        let residual = r[first..last].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if !(residual <= CONSISTENT) {
            return Err(Infeasible::Inconsistent {
                segment: s,
                residual,
            });
        }
    }
    finish(run, &p, &x)
}

/// The segments of a solved run, with the checks that make them admissible.
fn finish(run: &Run, p: &Problem, x: &[f64]) -> Result<Vec<Solved>, Infeasible> {
    let n = run.middles.len();
    // φ of fixed knots, each side: every one that is not positive
    let mut backwards = Vec::new();
    for j in 0..=n {
        for side in 0..2 {
            if let Some(i) = p.layout.phi[j][side]
                && !(x[i] > 0.0)
            {
                backwards.push(Backward {
                    knot: j,
                    side,
                    phi: x[i],
                });
            }
        }
    }
    if !backwards.is_empty() {
        return Err(Infeasible::Backwards(backwards));
    }
    let mut out = Vec::with_capacity(n);
    for s in 0..n {
        let (q1, q2, q3) = run.segment_rotations(s);
        let [m0e, m1e] = &p.ends[s];
        let (m0, m1) = (m0e.eval(x), m1e.eval(x));
        let q = QuatPoly::cubic_hermite(q1, m0, q3, m1);
        let lambda2 = p.layout.lambda[s].map_or(1.0, |i| x[i]);
        if !(lambda2 > 0.0) {
            return Err(Infeasible::NegativeLambda {
                segment: s,
                lambda2,
            });
        }
        let size = run.sizes[s];
        let t2 = run.t2[s];
        let [_, dq, _] = q.eval_with_derivatives(t2);
        // the middle: given, or chosen with φ₂ = the segment's size
        let (phi2, u2) = match run.middles[s] {
            Middle::Fixed(u) => {
                // the unknown is κ = λ₂φ₂
                let phi2 = p.layout.middle[s][1].map_or(0.0, |i| x[i]) / lambda2;
                if !(phi2 > 0.0) {
                    return Err(Infeasible::BackwardsMiddle {
                        segment: s,
                        phi: phi2,
                    });
                }
                (phi2, u)
            }
            Middle::Rest => (size, Quaternion::new(0.0, 0.0, 0.0, 0.0)),
            Middle::Free => {
                let perp = dq - q2 * q2.dot(&dq);
                (size, perp * (1.0 / size))
            }
        };
        let mu2 = match run.middles[s] {
            Middle::Fixed(u) => (dq - u * (lambda2 * phi2)).dot(&q2),
            _ => dq.dot(&q2),
        };
        let knot = |j: usize, side: usize, qk: &Quaternion<f64>, m: &Quaternion<f64>| {
            let mu = m.dot(qk);
            match run.knots[j] {
                Knot::Fixed(u) => {
                    let phi = p.layout.phi[j][side].map_or(0.0, |i| x[i]);
                    // μ of q' = μQ + φU, whatever part of U lies along Q
                    ((m - u * phi).dot(qk), phi, u)
                }
                Knot::Free => {
                    let perp = m - qk * mu;
                    (mu, size, perp * (1.0 / size))
                }
                Knot::Rest => (mu, size, Quaternion::new(0.0, 0.0, 0.0, 0.0)),
            }
        };
        let (mu1, phi1, u1) = knot(s, 1, &q1, &m0);
        let (mu3, phi3, u3) = knot(s + 1, 0, &q3, &m1);
        out.push(Solved {
            q,
            lambda2,
            phi: [phi1, phi2, phi3],
            mu: [mu1, mu2, mu3],
            velocities: [u1, u2, u3],
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    fn about_z(a: f64) -> Quaternion<f64> {
        *UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a).quaternion()
    }

    #[test]
    fn the_hermite_gram_matrix_is_the_integral_of_second_derivatives() {
        // H₀'' = 12t − 6, H₁'' = 6t − 4, H₂'' = −12t + 6, H₃'' = 6t − 2, by 3-point Gauss
        let second = |t: f64| {
            [
                12.0 * t - 6.0,
                6.0 * t - 4.0,
                -12.0 * t + 6.0,
                6.0 * t - 2.0,
            ]
        };
        let (a, w) = (0.5 * (0.6f64).sqrt(), [5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0]);
        let nodes = [0.5 - a, 0.5, 0.5 + a];
        for i in 0..4 {
            for j in 0..4 {
                let v: f64 = nodes
                    .iter()
                    .zip(w)
                    .map(|(t, w)| w * second(*t)[i] * second(*t)[j])
                    .sum();
                assert!((v - GRAM[i][j]).abs() < 1e-13, "{i}{j}: {v}");
            }
        }
    }

    #[test]
    fn constant_rotations_give_the_constant_cubic() {
        let q = about_z(0.7);
        let rotations = [q; 5];
        let run = Run {
            rotations: &rotations,
            first: 0,
            knots: vec![Knot::Free; 3],
            middles: vec![Middle::Free; 2],
            t2: vec![0.4, 0.5],
            sizes: vec![1.0, 2.0],
            pins: vec![[None; 2]; 3],
            middle_pins: vec![None; 2],
            lambda_pins: vec![None; 2],
        };
        for s in solve(&run).unwrap() {
            for t in [0.0, 0.3, 0.8, 1.0] {
                assert!((s.q.eval(t) - q).norm() < 1e-12, "{t}");
            }
            assert!((s.lambda2 - 1.0).abs() < 1e-12);
            assert!(s.velocities.iter().all(|u| u.norm() < 1e-12));
        }
    }

    #[test]
    fn one_axis_rotations_stay_on_the_axis() {
        let angles = [0.0, 0.3, 0.7, 0.9, 1.5];
        let rotations = angles.map(about_z);
        let run = Run {
            rotations: &rotations,
            first: 0,
            knots: vec![Knot::Free, Knot::Free, Knot::Free],
            middles: vec![Middle::Free; 2],
            t2: vec![0.3 / 0.7, 0.2 / 0.8],
            sizes: vec![0.7, 0.8],
            pins: vec![[None; 2]; 3],
            middle_pins: vec![None; 2],
            lambda_pins: vec![None; 2],
        };
        let solved = solve(&run).unwrap();
        for (k, s) in solved.iter().enumerate() {
            for t in [0.0, 0.2, 0.5, 0.9, 1.0] {
                let v = s.q.eval(t);
                assert!(
                    v.i.abs() < 1e-14 && v.j.abs() < 1e-14,
                    "segment {k} at {t}: {v}"
                );
            }
            // it passes through the middle rotation
            let mid = s.q.eval(run.t2[k]);
            assert!((mid / mid.norm() - rotations[2 * k + 1]).norm() < 1e-12);
            assert!(s.lambda2 > 0.0 && s.phi.iter().all(|p| *p > 0.0));
        }
        // G¹ at the shared knot: the velocity directions agree
        let (a, b) = (solved[0].velocities[2], solved[1].velocities[0]);
        assert!((a - b).norm() < 1e-12);
    }
}

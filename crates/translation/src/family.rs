//! The energy-minimising families of methods (c) and (d): basis, integrals, local system,
//! and its solution.

use crate::basis::{Basis, quintic, sextic};
use crate::dense::{Solution, solve_spd};
use crate::gram::{Gram, gram};
use crate::systems::{LocalSystem, degree5, degree6};

use crate::{IntegralError, SegmentError, SegmentInput, Settings, System};
use nalgebra::Vector3;
use rational_motion_poly::Poly;

/// An energy-minimising family: `K` basis functions for $w$ and `S` unknowns (three β, and
/// for degree 6 the three components of $e$).
pub(crate) struct Family<const K: usize, const S: usize> {
    basis: fn(&SegmentInput) -> Basis<K>,
    /// The integrals; the number of entries is fixed by `K` (see [`gram`]).
    gram: fn(&Basis<K>, &Poly<7>, &Settings) -> Result<Gram<K>, IntegralError>,
    system: fn(&SegmentInput, &Gram<K>) -> LocalSystem<S>,
    /// $e = w''(t_2)$ from the unknowns, for the family that has it.
    second_derivative: fn(&[f64; S]) -> Option<Vector3<f64>>,
    name: System,
}

/// Method (c): $w$ quintic, unknowns β ([(10)](crate::maths#eq-10)).
pub(crate) const QUINTIC: Family<6, 3> = Family {
    basis: quintic,
    // 15 = the entries of ∫F with max index ≥ 3 for six basis functions
    gram: |b, r, s| gram::<6, 15>(&b.v, r, s),
    system: degree5,
    second_derivative: |_| None,
    name: System::Degree5,
};

/// Method (d): $w$ sextic, unknowns β and $e$ ([(11)](crate::maths#eq-11)).
pub(crate) const SEXTIC: Family<7, 6> = Family {
    basis: sextic,
    // 22 = the entries of ∫F with max index ≥ 3 for seven basis functions
    gram: |b, r, s| gram::<7, 22>(&b.v, r, s),
    system: degree6,
    second_derivative: |x| Some(Vector3::new(x[3], x[4], x[5])),
    name: System::Degree6,
};

/// One segment's energy model in a family: its basis, its local system and that system's
/// local solution.
pub(crate) struct Model<const K: usize, const S: usize> {
    pub(crate) basis: Basis<K>,
    pub(crate) system: LocalSystem<S>,
    pub(crate) solution: Solution<S>,
    pub(crate) quadrature_error: f64,
    second_derivative: fn(&[f64; S]) -> Option<Vector3<f64>>,
}

impl<const K: usize, const S: usize> Family<K, S> {
    /// Basis, integrals and the local system of one segment, solved.
    pub(crate) fn model(
        &self,
        input: &SegmentInput,
        settings: &Settings,
    ) -> Result<Model<K, S>, SegmentError> {
        let basis = (self.basis)(input);
        let g = (self.gram)(&basis, input.r(), settings)?;
        let system = (self.system)(input, &g);
        let solution = solve_with_floors(&system, &input.beta_floors()).map_err(|s| {
            SegmentError::Singular {
                system: self.name,
                rcond: s.rcond,
            }
        })?;
        Ok(Model {
            basis,
            system,
            solution,
            quadrature_error: g.error,
            second_derivative: self.second_derivative,
        })
    }
}

/// The minimiser of a local energy with its first three unknowns (the β) held at least at
/// `floors` ([maths, β floors](crate::maths#beta-floor)): solve; hold every β below its floor
/// at the floor (its row and column replaced by the identity, its value moved to the right
/// side); solve again; repeat until none falls below. The set of held β only grows, so this
/// ends after at most three more solves. The reported condition is the first solve's.
pub(crate) fn solve_with_floors<const S: usize>(
    system: &LocalSystem<S>,
    floors: &[f64; 3],
) -> Result<Solution<S>, crate::dense::Singular> {
    let first = solve_spd(&system.matrix, &system.rhs)?;
    let mut held = [false; 3];
    let mut solution = first;
    loop {
        let below: Vec<usize> = (0..3)
            .filter(|&i| !held[i] && floors[i] > 0.0 && !(solution.x[i] >= floors[i]))
            .collect();
        if below.is_empty() {
            return Ok(Solution {
                x: solution.x,
                rcond: first.rcond,
            });
        }
        for i in below {
            held[i] = true;
        }
        let (mut a, mut b) = (system.matrix, system.rhs);
        for (h, _) in held.iter().enumerate().filter(|(_, held)| **held) {
            for i in 0..S {
                if i != h {
                    b[i] -= a[h][i] * floors[h];
                    a[h][i] = 0.0;
                    a[i][h] = 0.0;
                }
            }
            a[h][h] = 1.0;
            b[h] = floors[h];
        }
        solution = solve_spd(&a, &b)?;
    }
}

/// The unknowns of a member of a family: β, and $e$ for degree 6.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Unknowns {
    pub(crate) beta: [f64; 3],
    pub(crate) e: Option<Vector3<f64>>,
}

impl<const K: usize, const S: usize> Model<K, S> {
    /// The unknowns `x` (β, then $e$ for degree 6) split by meaning.
    pub(crate) fn unknowns(&self, x: &[f64; S]) -> Unknowns {
        Unknowns {
            beta: [x[0], x[1], x[2]],
            e: (self.second_derivative)(x),
        }
    }
}

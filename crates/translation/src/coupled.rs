//! The coupled mode: one β per position, shared across junctions, minimising the total
//! energy ([maths §6](crate::maths#coupled)).
//!
//! Each segment's energy is a quadratic in its unknowns $x^k$ (three β for degree 5; three
//! β and $e^k$ for degree 6) with Hessian $2K^k$ and minimiser $K^k x^k = b^k$, the local
//! system (10)/(11). The total $\sum_k E^k$ is then minimised by the assembled system
//! $\big(\sum_k P_k^\top K^k P_k\big)\,x = \sum_k P_k^\top b^k$, where $P_k$ picks segment
//! $k$'s unknowns from the global vector: β of positions $2k, 2k+1, 2k+2$ (the junction β
//! are shared by two segments) and, for degree 6, segment $k$'s own $e^k$. The matrix is
//! symmetric positive definite (a sum of positive definite blocks covering every unknown)
//! and banded; it is solved with faer's sparse Cholesky factorisation (AMD ordering).

use crate::systems::LocalSystem;
use faer::Side;
use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};

/// The assembled system could not be factorised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NotFactorised;

/// Solves the assembled system. `blocks[k]` is segment `k`'s local system in the order
/// (β₁, β₂, β₃, e…); returns each segment's unknowns in its local order (its three β, then
/// its own extra unknowns): the junction β agree between neighbours by construction.
///
/// Every β is held at least at its entry of `floors` (one per position; 0 for none) as the
/// local minimisers hold theirs ([maths, β floors](crate::maths#beta-floor)): a β that falls
/// below its floor is fixed there (an identity row and column, its value moved to the right
/// side) and the system solved again; the set of held β only grows.
pub(crate) fn solve_coupled<const S: usize>(
    blocks: &[&LocalSystem<S>],
    floors: &[f64],
) -> Result<Vec<[f64; S]>, NotFactorised> {
    let n_beta = 2 * blocks.len() + 1;
    let mut held = vec![false; n_beta];
    loop {
        let x = solve_held(blocks, floors, &held)?;
        let mut more = false;
        for (k, xs) in x.iter().enumerate() {
            for a in 0..3 {
                let p = 2 * k + a;
                let floor = floors.get(p).copied().unwrap_or(0.0);
                if !held[p] && floor > 0.0 && !(xs[a] >= floor) {
                    held[p] = true;
                    more = true;
                }
            }
        }
        if !more {
            return Ok(x);
        }
    }
}

/// [`solve_coupled`] with the β of `held` positions fixed at their floors.
fn solve_held<const S: usize>(
    blocks: &[&LocalSystem<S>],
    floors: &[f64],
    held: &[bool],
) -> Result<Vec<[f64; S]>, NotFactorised> {
    let n_seg = blocks.len();
    let n_beta = 2 * n_seg + 1;
    let extra = S - 3;
    let n = n_beta + extra * n_seg;
    let index = |k: usize, a: usize| {
        if a < 3 {
            2 * k + a
        } else {
            n_beta + extra * k + (a - 3)
        }
    };
    let mut triplets = Vec::with_capacity(n_seg * S * (S + 1) / 2 + n_beta);
    let mut rhs = faer::Mat::<f64>::zeros(n, 1);
    let is_held = |i: usize| i < n_beta && held[i];
    for (k, block) in blocks.iter().enumerate() {
        for a in 0..S {
            let i = index(k, a);
            if !is_held(i) {
                rhs[(i, 0)] += block.rhs[a];
            }
            for c in 0..S {
                let j = index(k, c);
                match (is_held(i), is_held(j)) {
                    // lower triangle; duplicates (shared β) are summed by faer
                    (false, false) if i >= j => {
                        triplets.push(Triplet::new(i, j, block.matrix[c][a]));
                    }
                    // a held β moves to the right side of the free rows
                    (false, true) => rhs[(i, 0)] -= block.matrix[c][a] * floors[j],
                    _ => {}
                }
            }
        }
    }
    for (p, h) in held.iter().enumerate() {
        if *h {
            triplets.push(Triplet::new(p, p, 1.0));
            rhs[(p, 0)] = floors[p];
        }
    }
    let mat = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
        .map_err(|_| NotFactorised)?;
    let llt = mat.sp_cholesky(Side::Lower).map_err(|_| NotFactorised)?;
    llt.solve_in_place(rhs.as_mut());
    let per_segment: Vec<[f64; S]> = (0..n_seg)
        .map(|k| std::array::from_fn(|a| rhs[(index(k, a), 0)]))
        .collect();
    if per_segment.iter().flatten().all(|v| v.is_finite()) {
        Ok(per_segment)
    } else {
        Err(NotFactorised)
    }
}

//! The small dense systems of the local methods, solved with faer on stack storage
//! ([maths §9](crate::maths#conditioning)).
//!
//! Both solvers equilibrate first (symmetric diagonal scaling for the SPD systems (10),
//! (11); row scaling for the general system (9)), so the pivots measure conditioning
//! independently of the units of the unknowns.

use faer::dyn_stack::{MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::{
    LltRegularization, cholesky_in_place, cholesky_in_place_scratch,
};
use faer::linalg::cholesky::llt::solve::{
    solve_in_place as llt_solve_in_place, solve_in_place_scratch as llt_solve_scratch,
};
use faer::linalg::lu::partial_pivoting::factor::{lu_in_place, lu_in_place_scratch};
use faer::linalg::lu::partial_pivoting::solve::{
    solve_in_place as lu_solve_in_place, solve_in_place_scratch as lu_solve_scratch,
};
use faer::{MatMut, MatRef, Par};
use std::mem::MaybeUninit;

/// Bytes of stack scratch for faer's factorizations and solves of the systems here
/// (3×3 and 6×6). faer states its need through its `*_scratch` functions; [`spd_scratch`]
/// and [`general_scratch`] ask them, each solve checks that this buffer holds it (and
/// returns a singular verdict rather than panicking if it ever did not), and a test checks
/// that it holds it for every size up to 8.
const SCRATCH_BYTES: usize = 2048;

/// A solved system: the solution and the equilibrated reciprocal condition estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Solution<const N: usize> {
    pub(crate) x: [f64; N],
    pub(crate) rcond: f64,
}

/// A system at or below `SINGULAR_TOLERANCE`: its reciprocal condition estimate (0 for a
/// failed factorisation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Singular {
    pub(crate) rcond: f64,
}

/// What faer needs to factor and solve an `n`×`n` SPD system in place.
fn spd_scratch(n: usize) -> StackReq {
    cholesky_in_place_scratch::<f64>(n, Par::Seq, Default::default()).or(llt_solve_scratch::<f64>(
        n,
        1,
        Par::Seq,
    ))
}

/// What faer needs to LU-factor and solve an `n`×`n` system in place.
fn general_scratch(n: usize) -> StackReq {
    lu_in_place_scratch::<usize, f64>(n, n, Par::Seq, Default::default())
        .or(lu_solve_scratch::<usize, f64>(n, 1, Par::Seq))
}

/// A system counts as singular when its equilibrated reciprocal condition estimate
/// (smallest squared Cholesky pivot, or smallest over largest LU pivot) is at or below
/// this value: the solution would keep fewer than about three significant digits.
pub const SINGULAR_TOLERANCE: f64 = 1e-13;

/// Solves the symmetric positive definite system $A x = b$ (`a` holds the columns).
/// Returns the solution and the reciprocal condition estimate (the smallest squared pivot
/// of the equilibrated Cholesky factor), or [`Singular`] when it is at or below
/// `SINGULAR_TOLERANCE`.
pub(crate) fn solve_spd<const N: usize>(
    a: &[[f64; N]; N],
    b: &[f64; N],
) -> Result<Solution<N>, Singular> {
    // Jacobi equilibration: S A S with S = diag(1/√a_ii)
    let mut s = [0.0; N];
    for i in 0..N {
        let d = a[i][i];
        if !(d > 0.0 && d.is_finite()) {
            return Err(Singular { rcond: 0.0 });
        }
        s[i] = 1.0 / d.sqrt();
    }
    let mut m = [[0.0; N]; N];
    for c in 0..N {
        for r in 0..N {
            m[c][r] = a[c][r] * s[r] * s[c];
        }
    }
    let mut scratch = [const { MaybeUninit::<u8>::uninit() }; SCRATCH_BYTES];
    let stack = MemStack::new(&mut scratch);
    if !stack.can_hold(spd_scratch(N)) {
        return Err(Singular { rcond: 0.0 });
    }
    let mut mat = MatMut::from_column_major_array_mut(&mut m);
    if cholesky_in_place(
        mat.as_mut(),
        LltRegularization::default(),
        Par::Seq,
        stack,
        Default::default(),
    )
    .is_err()
    {
        return Err(Singular { rcond: 0.0 });
    }
    let mut rcond = f64::INFINITY;
    for i in 0..N {
        let l = mat[(i, i)];
        rcond = rcond.min(l * l);
    }
    if !(rcond > SINGULAR_TOLERANCE) {
        return Err(Singular {
            rcond: if rcond.is_nan() { 0.0 } else { rcond },
        });
    }
    let mut x = [[0.0; N]; 1];
    for i in 0..N {
        x[0][i] = b[i] * s[i];
    }
    let mut rhs = MatMut::from_column_major_array_mut(&mut x);
    llt_solve_in_place(mat.as_ref(), rhs.as_mut(), Par::Seq, stack);
    let mut out = [0.0; N];
    for i in 0..N {
        out[i] = x[0][i] * s[i];
    }
    Ok(Solution { x: out, rcond })
}

/// Solves the general square system $A x = b$ (`a` holds the columns) by LU with partial
/// pivoting after row equilibration. Returns the solution and the ratio of the smallest to
/// the largest pivot, or [`Singular`] when that ratio is at or below `SINGULAR_TOLERANCE`.
pub(crate) fn solve_general<const N: usize>(
    a: &[[f64; N]; N],
    b: &[f64; N],
) -> Result<Solution<N>, Singular> {
    let mut row_scale = [0.0; N];
    for (r, scale) in row_scale.iter_mut().enumerate() {
        let m = (0..N).fold(0.0f64, |m, c| m.max(a[c][r].abs()));
        if !(m > 0.0 && m.is_finite()) {
            return Err(Singular { rcond: 0.0 });
        }
        *scale = 1.0 / m;
    }
    let mut m = [[0.0; N]; N];
    for c in 0..N {
        for r in 0..N {
            m[c][r] = a[c][r] * row_scale[r];
        }
    }
    let mut scratch = [const { MaybeUninit::<u8>::uninit() }; SCRATCH_BYTES];
    let stack = MemStack::new(&mut scratch);
    if !stack.can_hold(general_scratch(N)) {
        return Err(Singular { rcond: 0.0 });
    }
    let mut perm = [0usize; N];
    let mut perm_inv = [0usize; N];
    let mut mat = MatMut::from_column_major_array_mut(&mut m);
    let (_, p) = lu_in_place(
        mat.as_mut(),
        &mut perm,
        &mut perm_inv,
        Par::Seq,
        stack,
        Default::default(),
    );
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for i in 0..N {
        let u = mat[(i, i)].abs();
        lo = lo.min(u);
        hi = hi.max(u);
    }
    let ratio = if hi > 0.0 { lo / hi } else { 0.0 };
    if !(ratio > SINGULAR_TOLERANCE) {
        return Err(Singular {
            rcond: if ratio.is_nan() { 0.0 } else { ratio },
        });
    }
    let mut x = [[0.0; N]; 1];
    for i in 0..N {
        x[0][i] = b[i] * row_scale[i];
    }
    let lu: MatRef<'_, f64> = mat.as_ref();
    let mut rhs = MatMut::from_column_major_array_mut(&mut x);
    lu_solve_in_place(lu, lu, p, rhs.as_mut(), Par::Seq, stack);
    Ok(Solution {
        x: x[0],
        rcond: ratio,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scratch_buffer_holds_what_faer_asks_for() {
        let mut scratch = [const { MaybeUninit::<u8>::uninit() }; SCRATCH_BYTES];
        let stack = MemStack::new(&mut scratch);
        for n in 1..=8 {
            assert!(
                stack.can_hold(spd_scratch(n)),
                "SPD {n}×{n}: {:?}",
                spd_scratch(n)
            );
            assert!(
                stack.can_hold(general_scratch(n)),
                "LU {n}×{n}: {:?}",
                general_scratch(n)
            );
        }
    }

    #[test]
    fn spd_solve_matches_a_known_solution() {
        // A = [[4, 1, 0], [1, 3, 1], [0, 1, 2]], x = (1, −2, 3)
        let a = [[4.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 2.0]];
        let b = [2.0, -2.0, 4.0];
        let Solution { x, rcond } = solve_spd(&a, &b).unwrap();
        for (xi, want) in x.iter().zip([1.0, -2.0, 3.0]) {
            assert!((xi - want).abs() < 1e-14);
        }
        assert!(rcond > 0.3 && rcond <= 1.0);
    }

    #[test]
    fn spd_refuses_singular_and_indefinite() {
        let singular = [[1.0, 1.0], [1.0, 1.0]];
        assert!(solve_spd(&singular, &[1.0, 1.0]).is_err());
        let indefinite = [[1.0, 2.0], [2.0, 1.0]];
        assert_eq!(solve_spd(&indefinite, &[1.0, 1.0]).unwrap_err().rcond, 0.0);
        let nearly = [[1.0, 1.0 - 1e-15], [1.0 - 1e-15, 1.0]];
        let err = solve_spd(&nearly, &[1.0, 1.0]).unwrap_err();
        assert!(err.rcond <= SINGULAR_TOLERANCE);
        // badly scaled but well conditioned after equilibration
        let scaled = [[1e12, 0.0], [0.0, 1e-12]];
        let Solution { x, rcond } = solve_spd(&scaled, &[1e12, 1e-12]).unwrap();
        assert!((x[0] - 1.0).abs() < 1e-15 && (x[1] - 1.0).abs() < 1e-15 && rcond == 1.0);
    }

    #[test]
    fn general_solve_with_pivoting() {
        // columns: A = [[0, 2, 1], [1, 0, 0], [3, 1, 1]] (rows), x = (1, 2, 3)
        let a = [[0.0, 1.0, 3.0], [2.0, 0.0, 1.0], [1.0, 0.0, 1.0]];
        let b = [7.0, 1.0, 8.0];
        let Solution { x, .. } = solve_general(&a, &b).unwrap();
        for (xi, want) in x.iter().zip([1.0, 2.0, 3.0]) {
            assert!((xi - want).abs() < 1e-14, "{x:?}");
        }
        let singular = [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]];
        assert!(solve_general(&singular, &[1.0, 2.0, 3.0]).is_err());
    }
}

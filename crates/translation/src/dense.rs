//! The small dense systems of the local methods, solved with faer on stack storage.
//!
//! Both solvers equilibrate first (symmetric diagonal scaling for the SPD systems (10),
//! (11); row scaling for the general system (9)), so the pivots measure conditioning
//! independently of the units of the unknowns.

use faer::dyn_stack::MemStack;
use faer::linalg::cholesky::llt::factor::{LltRegularization, cholesky_in_place};
use faer::linalg::cholesky::llt::solve::solve_in_place as llt_solve_in_place;
use faer::linalg::lu::partial_pivoting::factor::lu_in_place;
use faer::linalg::lu::partial_pivoting::solve::solve_in_place as lu_solve_in_place;
use faer::{MatMut, MatRef, Par};
use std::mem::MaybeUninit;

/// Scratch for faer's in-place factorizations of matrices up to 8×8 (they need a few
/// hundred bytes at most; faer checks the size and the solves here are tiny).
const SCRATCH_BYTES: usize = 2048;

/// A system counts as singular when its equilibrated reciprocal condition estimate
/// (smallest squared Cholesky pivot, or smallest over largest LU pivot) is at or below
/// this value: the solution would keep fewer than about three significant digits.
pub const SINGULAR_TOLERANCE: f64 = 1e-13;

/// Solves the symmetric positive definite system $A x = b$ (`a` holds the columns).
/// Returns the solution and the reciprocal condition estimate, or the estimate when it is
/// at or below [`SINGULAR_TOLERANCE`] (including a failed factorization: 0).
pub(crate) fn solve_spd<const N: usize>(
    a: &[[f64; N]; N],
    b: &[f64; N],
) -> Result<([f64; N], f64), f64> {
    // Jacobi equilibration: S A S with S = diag(1/√a_ii)
    let mut s = [0.0; N];
    for i in 0..N {
        let d = a[i][i];
        if !(d > 0.0 && d.is_finite()) {
            return Err(0.0);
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
        return Err(0.0);
    }
    let mut rcond = f64::INFINITY;
    for i in 0..N {
        let l = mat[(i, i)];
        rcond = rcond.min(l * l);
    }
    if !(rcond > SINGULAR_TOLERANCE) {
        return Err(if rcond.is_nan() { 0.0 } else { rcond });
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
    Ok((out, rcond))
}

/// Solves the general square system $A x = b$ (`a` holds the columns) by LU with partial
/// pivoting after row equilibration. Returns the solution and the ratio of the smallest to
/// the largest pivot, or that ratio when it is at or below [`SINGULAR_TOLERANCE`].
pub(crate) fn solve_general<const N: usize>(
    a: &[[f64; N]; N],
    b: &[f64; N],
) -> Result<([f64; N], f64), f64> {
    let mut row_scale = [0.0; N];
    for (r, scale) in row_scale.iter_mut().enumerate() {
        let m = (0..N).fold(0.0f64, |m, c| m.max(a[c][r].abs()));
        if !(m > 0.0 && m.is_finite()) {
            return Err(0.0);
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
        return Err(if ratio.is_nan() { 0.0 } else { ratio });
    }
    let mut x = [[0.0; N]; 1];
    for i in 0..N {
        x[0][i] = b[i] * row_scale[i];
    }
    let lu: MatRef<'_, f64> = mat.as_ref();
    let mut rhs = MatMut::from_column_major_array_mut(&mut x);
    lu_solve_in_place(lu, lu, p, rhs.as_mut(), Par::Seq, stack);
    Ok((x[0], ratio))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spd_solve_matches_a_known_solution() {
        // A = [[4, 1, 0], [1, 3, 1], [0, 1, 2]], x = (1, −2, 3)
        let a = [[4.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 2.0]];
        let b = [2.0, -2.0, 4.0];
        let (x, rcond) = solve_spd(&a, &b).unwrap();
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
        assert_eq!(solve_spd(&indefinite, &[1.0, 1.0]).unwrap_err(), 0.0);
        let nearly = [[1.0, 1.0 - 1e-15], [1.0 - 1e-15, 1.0]];
        let err = solve_spd(&nearly, &[1.0, 1.0]).unwrap_err();
        assert!(err <= SINGULAR_TOLERANCE);
        // badly scaled but well conditioned after equilibration
        let scaled = [[1e12, 0.0], [0.0, 1e-12]];
        let (x, rcond) = solve_spd(&scaled, &[1e12, 1e-12]).unwrap();
        assert!((x[0] - 1.0).abs() < 1e-15 && (x[1] - 1.0).abs() < 1e-15 && rcond == 1.0);
    }

    #[test]
    fn general_solve_with_pivoting() {
        // columns: A = [[0, 2, 1], [1, 0, 0], [3, 1, 1]] (rows), x = (1, 2, 3)
        let a = [[0.0, 1.0, 3.0], [2.0, 0.0, 1.0], [1.0, 0.0, 1.0]];
        let b = [7.0, 1.0, 8.0];
        let (x, _) = solve_general(&a, &b).unwrap();
        for (xi, want) in x.iter().zip([1.0, 2.0, 3.0]) {
            assert!((xi - want).abs() < 1e-14, "{x:?}");
        }
        let singular = [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]];
        assert!(solve_general(&singular, &[1.0, 2.0, 3.0]).is_err());
    }
}

//! Sign alignment of a sequence of rotations (SPEC §3).

use crate::QuatError;
use nalgebra::Quaternion;

/// Makes consecutive quaternions point the same way, $Q_\ell \cdot Q_{\ell+1} \ge 0$, by
/// flipping $Q_{\ell+1}$ together with its velocity quaternion $U_{\ell+1}$ where needed.
///
/// $Q$ and $-Q$ are the same rotation ($\chi(-Q) = \chi(Q)$), and $-U$ is the matching
/// velocity of $-Q$, so the data describe the same motion afterwards. Each position is
/// compared with its already aligned predecessor. `velocities` is either empty (poses
/// only) or as long as `rotations`.
///
/// Returns the indices (0-based) that were flipped, in increasing order.
///
/// # Errors
/// [`QuatError::LengthMismatch`] when `velocities` is neither empty nor as long as
/// `rotations`; nothing is changed then.
pub fn align_signs(
    rotations: &mut [Quaternion<f64>],
    velocities: &mut [Quaternion<f64>],
) -> Result<Vec<usize>, QuatError> {
    if !velocities.is_empty() && velocities.len() != rotations.len() {
        return Err(QuatError::LengthMismatch {
            rotations: rotations.len(),
            velocities: velocities.len(),
        });
    }
    Ok(align(rotations, velocities))
}

/// [`align_signs`] for rotations without velocity data.
pub fn align_rotation_signs(rotations: &mut [Quaternion<f64>]) -> Vec<usize> {
    align(rotations, &mut [])
}

/// The alignment loop; `velocities` is empty or as long as `rotations`.
fn align(rotations: &mut [Quaternion<f64>], velocities: &mut [Quaternion<f64>]) -> Vec<usize> {
    let mut flipped = Vec::new();
    for i in 1..rotations.len() {
        if rotations[i - 1].dot(&rotations[i]) < 0.0 {
            rotations[i] = -rotations[i];
            if let Some(u) = velocities.get_mut(i) {
                *u = -*u;
            }
            flipped.push(i);
        }
    }
    flipped
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flips_with_velocities_and_reports_indices() {
        let a = Quaternion::new(1.0, 0.0, 0.0, 0.0);
        let b = Quaternion::new(0.9, 0.1, 0.0, 0.0);
        let mut q = vec![a, -b, b, -a];
        let ub = Quaternion::new(0.0, 0.0, 1.0, 0.0);
        let mut u = vec![ub, -ub, ub, ub];
        let flipped = align_signs(&mut q, &mut u).unwrap();
        // -b is flipped to b; b then agrees with it; -a is flipped.
        assert_eq!(flipped, vec![1, 3]);
        assert_eq!(q, vec![a, b, b, a]);
        assert_eq!(u, vec![ub, ub, ub, -ub]);
        for w in q.windows(2) {
            assert!(w[0].dot(&w[1]) >= 0.0);
        }
    }

    #[test]
    fn pose_only_and_length_mismatch() {
        let a = Quaternion::new(1.0, 0.0, 0.0, 0.0);
        let mut q = vec![a, -a, -a];
        assert_eq!(align_signs(&mut q, &mut []).unwrap(), vec![1, 2]);
        assert_eq!(q, vec![a, a, a]);
        let mut q2 = vec![a, -a];
        assert_eq!(align_rotation_signs(&mut q2), vec![1]);
        let err = align_signs(&mut q, &mut [a]).unwrap_err();
        assert_eq!(
            err,
            QuatError::LengthMismatch {
                rotations: 3,
                velocities: 1
            }
        );
    }
}

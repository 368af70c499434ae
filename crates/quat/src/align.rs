//! Sign alignment of a sequence of rotations ([maths §3](crate::maths#sign-alignment)).

use nalgebra::Quaternion;

/// Makes consecutive quaternions point the same way, $Q_\ell \cdot Q_{\ell+1} \ge 0$, by
/// negating $Q_{\ell+1}$ where needed; each position is compared with its already aligned
/// predecessor.
///
/// $Q$ and $-Q$ are the same rotation ($\chi(-Q) = \chi(Q)$). Data that go with a
/// rotation (its velocity quaternion $U$: $-U$ is the velocity of $-Q$) must be negated
/// with it: the caller does that at the returned indices.
///
/// Returns the indices (0-based) that were negated, in increasing order.
pub fn align_signs(rotations: &mut [Quaternion<f64>]) -> Vec<usize> {
    let mut flipped = Vec::new();
    for i in 1..rotations.len() {
        if rotations[i - 1].dot(&rotations[i]) < 0.0 {
            rotations[i] = -rotations[i];
            flipped.push(i);
        }
    }
    flipped
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flips_against_the_aligned_predecessor_and_reports_indices() {
        let a = Quaternion::new(1.0, 0.0, 0.0, 0.0);
        let b = Quaternion::new(0.9, 0.1, 0.0, 0.0);
        let mut q = vec![a, -b, b, -a];
        let flipped = align_signs(&mut q);
        // -b is flipped to b; b then agrees with it; -a is flipped.
        assert_eq!(flipped, vec![1, 3]);
        assert_eq!(q, vec![a, b, b, a]);
        for w in q.windows(2) {
            assert!(w[0].dot(&w[1]) >= 0.0);
        }
        let mut same = vec![a, -a, -a];
        assert_eq!(align_signs(&mut same), vec![1, 2]);
        assert_eq!(same, vec![a, a, a]);
        assert!(align_signs(&mut []).is_empty());
    }
}

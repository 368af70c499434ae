//! A banded LU factorisation with partial pivoting (LAPACK's `gbtf2`/`gbtrs` scheme): the
//! solver of the minimal-energy construction, whose systems are banded along a run
//! ([maths §4b](crate::maths#spherical-energy)). Its cost is $O(n\,k_l(k_l + k_u))$ for $n$
//! unknowns and lower and upper bandwidths $k_l$, $k_u$: linear in the number of segments.

/// A square band matrix with `kl` subdiagonals and `ku` superdiagonals, stored by columns
/// with `kl` extra superdiagonals for the fill of row interchanges: entry $(i, j)$ of the
/// matrix is `ab[(kv + i - j) + j * ld]` with `kv = kl + ku`, `ld = 2 kl + ku + 1`.
#[derive(Debug, Clone)]
pub(crate) struct Band {
    n: usize,
    kl: usize,
    ku: usize,
    ab: Vec<f64>,
    pivots: Vec<usize>,
}

/// A zero pivot: the matrix is singular (to rounding).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SingularBand;

impl Band {
    /// The zero matrix of order `n` with the given bandwidths.
    pub(crate) fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        Self {
            n,
            kl,
            ku,
            ab: vec![0.0; (2 * kl + ku + 1) * n],
            pivots: vec![0; n],
        }
    }

    fn ld(&self) -> usize {
        2 * self.kl + self.ku + 1
    }

    fn index(&self, i: usize, j: usize) -> usize {
        // i − j ∈ [−(kl + ku), kl] after factoring; callers stay inside the band
        (self.kl + self.ku + i - j) + j * self.ld()
    }

    /// Adds `v` to entry $(i, j)$, which must lie within the bandwidths.
    pub(crate) fn add(&mut self, i: usize, j: usize, v: f64) {
        debug_assert!(i <= j + self.kl && j <= i + self.ku);
        let k = self.index(i, j);
        self.ab[k] += v;
    }

    /// Factors in place: $PA = LU$ with row interchanges.
    pub(crate) fn factor(&mut self) -> Result<(), SingularBand> {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let kv = kl + ku;
        let ld = self.ld();
        // the last column the rows touched so far reach, after interchanges
        let mut ju = 0usize;
        for j in 0..n {
            let km = kl.min(n - 1 - j);
            // the pivot: the largest entry of column j on and below the diagonal
            let mut p = 0;
            let mut best = 0.0f64;
            for i in 0..=km {
                let v = self.ab[(kv + i) + j * ld].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            self.pivots[j] = j + p;
            if !(best > 0.0) || !best.is_finite() {
                return Err(SingularBand);
            }
            ju = ju.max((j + ku + p).min(n - 1));
            if p != 0 {
                for c in j..=ju {
                    let (a, b) = ((kv + j - c) + c * ld, (kv + j + p - c) + c * ld);
                    self.ab.swap(a, b);
                }
            }
            let pivot = self.ab[kv + j * ld];
            for i in 1..=km {
                self.ab[(kv + i) + j * ld] /= pivot;
            }
            for c in j + 1..=ju {
                let u = self.ab[(kv + j - c) + c * ld];
                if u != 0.0 {
                    for i in 1..=km {
                        let l = self.ab[(kv + i) + j * ld];
                        self.ab[(kv + j + i - c) + c * ld] -= l * u;
                    }
                }
            }
        }
        Ok(())
    }

    /// Solves $Ax = b$ in place with the factors of [`Band::factor`].
    pub(crate) fn solve(&self, b: &mut [f64]) {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let kv = kl + ku;
        let ld = self.ld();
        for j in 0..n {
            let p = self.pivots[j];
            if p != j {
                b.swap(j, p);
            }
            let km = kl.min(n - 1 - j);
            let bj = b[j];
            for i in 1..=km {
                b[j + i] -= self.ab[(kv + i) + j * ld] * bj;
            }
        }
        for j in (0..n).rev() {
            b[j] /= self.ab[kv + j * ld];
            let bj = b[j];
            for i in j.saturating_sub(kv)..j {
                b[i] -= self.ab[(kv + i - j) + j * ld] * bj;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_lu_solves_what_dense_elimination_solves() {
        // a banded matrix that needs pivoting: zeros on the diagonal in places
        let n = 40;
        let (kl, ku) = (3, 2);
        let entry = |i: usize, j: usize| -> f64 {
            if i > j + kl || j > i + ku {
                return 0.0;
            }
            if i == j && i % 3 == 1 {
                return 0.0;
            }
            ((i * 7 + j * 13) % 11) as f64 - 5.0 + if i == j { 0.5 } else { 0.0 }
        };
        let mut band = Band::zeros(n, kl, ku);
        let mut dense = nalgebra::DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                let v = entry(i, j);
                if v != 0.0 {
                    band.add(i, j, v);
                    dense[(i, j)] = v;
                }
            }
        }
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let expected = dense
            .clone()
            .lu()
            .solve(&nalgebra::DVector::from(b.clone()))
            .unwrap();
        band.factor().unwrap();
        let mut x = b.clone();
        band.solve(&mut x);
        for i in 0..n {
            assert!((x[i] - expected[i]).abs() < 1e-10 * expected.amax(), "{i}");
        }
        // the residual of the original system
        let r = &dense * nalgebra::DVector::from(x) - nalgebra::DVector::from(b);
        assert!(r.amax() < 1e-12, "{}", r.amax());
    }

    #[test]
    fn a_zero_column_is_singular() {
        let mut band = Band::zeros(3, 1, 1);
        band.add(0, 0, 1.0);
        band.add(2, 2, 1.0);
        assert_eq!(band.factor(), Err(SingularBand));
    }
}

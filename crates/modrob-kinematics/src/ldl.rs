//! The small dense linear algebra of the NIK (5.60): the normal matrices
//! `J_W J_Wᵀ` or `J_WᵀJ_W` of one end link are at most 6 × 6, so they are formed and
//! factored in fixed arrays — the square-root-free Cholesky factorisation
//! `A + σI = L D Lᵀ`, unrolled for each block size ([`Ldl6`]) — rather than by a
//! general dense decomposition. The stacked system of several end links (a hand, a
//! legged robot) has larger normal matrices, block diagonal when the end links share
//! no joint: those are factored by faer, block by block (`crate::ik`'s `Stacked`).

use nalgebra::Vector6;

/// The factorisation `A + σI = L D Lᵀ` (`L` unit lower triangular, `D` diagonal;
/// the square-root-free Cholesky factorisation) of the upper-left `k × k` block of a
/// symmetric 6 × 6 matrix, in fixed arrays: the normal matrices of (5.60) are at most
/// 6 × 6, and a factorisation and two triangular solves this size, unrolled for each
/// `k`, with one division per pivot and no square root, cost far less than a general
/// one. Only `l[i][j]`, `j < i < k`, and `d[..k]` are meaningful.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Ldl6 {
    /// `L` below its unit diagonal.
    l: [[f64; 6]; 6],
    /// The pivots `D_jj`.
    d: [f64; 6],
    /// Their reciprocals.
    inv: [f64; 6],
    /// The block size.
    k: usize,
}

impl Ldl6 {
    /// No factor yet (`k = 0`).
    pub(crate) const EMPTY: Ldl6 = Ldl6 {
        l: [[0.0; 6]; 6],
        d: [0.0; 6],
        inv: [0.0; 6],
        k: 0,
    };

    /// Factors `A + σI` from the lower triangle of `a` (`a[i][j]`, `j ≤ i < k`) in
    /// place; false (and `self` unusable) when a pivot is not positive (`A + σI` not
    /// positive definite, to rounding) or not finite, or `k > 6`.
    pub(crate) fn factor(&mut self, a: &[[f64; 6]; 6], k: usize, sigma: f64) -> bool {
        self.k = k;
        match k {
            0 => true,
            1 => self.factor_k::<1>(a, sigma),
            2 => self.factor_k::<2>(a, sigma),
            3 => self.factor_k::<3>(a, sigma),
            4 => self.factor_k::<4>(a, sigma),
            5 => self.factor_k::<5>(a, sigma),
            6 => self.factor_k::<6>(a, sigma),
            _ => false,
        }
    }

    // The loops below run to `K` with a test in the body rather than to the outer
    // index, so that every loop has a constant trip count and unrolls completely.
    #[inline(always)]
    fn factor_k<const K: usize>(&mut self, a: &[[f64; 6]; 6], sigma: f64) -> bool {
        let (l, d, inv) = (&mut self.l, &mut self.d, &mut self.inv);
        for j in 0..K {
            // Row j of L times D.
            let mut v = [0.0; K];
            let mut p = a[j][j] + sigma;
            for c in 0..K {
                if c < j {
                    v[c] = l[j][c] * d[c];
                    p -= l[j][c] * v[c];
                }
            }
            if !(p > 0.0 && p < f64::INFINITY) {
                return false;
            }
            d[j] = p;
            inv[j] = 1.0 / p;
            for i in 0..K {
                if i > j {
                    let mut s = a[i][j];
                    for c in 0..K {
                        if c < j {
                            s -= l[i][c] * v[c];
                        }
                    }
                    l[i][j] = s * inv[j];
                }
            }
        }
        true
    }

    /// `sqrt(det(A + σI)) = sqrt(Π D_jj)`.
    pub(crate) fn sqrt_det(&self) -> f64 {
        self.d[..self.k.min(6)].iter().product::<f64>().sqrt()
    }

    /// `y` with `(A + σI) y = b` in its first `k` rows (rows `k..` are `b`'s: the
    /// block is the identity padded to 6 × 6).
    pub(crate) fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        match self.k {
            1 => self.solve_k::<1>(b),
            2 => self.solve_k::<2>(b),
            3 => self.solve_k::<3>(b),
            4 => self.solve_k::<4>(b),
            5 => self.solve_k::<5>(b),
            6 => self.solve_k::<6>(b),
            _ => *b,
        }
    }

    #[inline(always)]
    fn solve_k<const K: usize>(&self, b: &Vector6<f64>) -> Vector6<f64> {
        let l = &self.l;
        let mut y = *b;
        for i in 0..K {
            let mut s = y[i];
            for c in 0..K {
                if c < i {
                    s -= l[i][c] * y[c];
                }
            }
            y[i] = s;
        }
        for i in 0..K {
            y[i] *= self.inv[i];
        }
        for i in (0..K).rev() {
            let mut s = y[i];
            for r in 0..K {
                if r > i {
                    s -= l[r][i] * y[r];
                }
            }
            y[i] = s;
        }
        y
    }
}

/// `a += x xᵀ` on the lower triangle of the upper-left `M × M` block.
#[inline(always)]
pub(crate) fn add_outer<const M: usize>(a: &mut [[f64; 6]; 6], x: &Vector6<f64>) {
    for i in 0..M {
        for j in 0..M {
            if j <= i {
                a[i][j] += x[i] * x[j];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix6;

    /// The `L D Lᵀ` factor solves and gives the determinant as nalgebra's Cholesky
    /// factor does, for every block size, with and without a shift, and refuses a
    /// singular or indefinite block.
    #[test]
    fn ldl_agrees_with_cholesky() {
        let mut state = 7u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for k in 1..=6 {
            for sigma in [0.0, 0.3] {
                let j = nalgebra::DMatrix::from_fn(k, k + 2, |_, _| next());
                let a = &j * j.transpose();
                let mut rows = [[0.0; 6]; 6];
                for r in 0..k {
                    for c in 0..k {
                        rows[r][c] = a[(r, c)];
                    }
                }
                let mut f = Ldl6::EMPTY;
                assert!(f.factor(&rows, k, sigma));
                let shifted = &a + nalgebra::DMatrix::identity(k, k) * sigma;
                let ch = shifted.clone().cholesky().unwrap();
                let b = Vector6::from_fn(|_, _| next());
                let y = f.solve(&b);
                let y0 = ch.solve(&nalgebra::DVector::from_fn(k, |r, _| b[r]));
                for r in 0..k {
                    assert!((y[r] - y0[r]).abs() < 1e-9 * (1.0 + y0[r].abs()), "k = {k}");
                }
                for r in k..6 {
                    assert_eq!(y[r], b[r]);
                }
                let det = shifted.determinant().sqrt();
                assert!((f.sqrt_det() - det).abs() < 1e-12 * (1.0 + det), "k = {k}");
            }
        }
        let mut singular = [[0.0; 6]; 6];
        singular[0][0] = 1.0;
        singular[1][0] = 1.0;
        singular[1][1] = 1.0;
        let mut f = Ldl6::EMPTY;
        assert!(!f.factor(&singular, 2, 0.0));
        assert!(f.factor(&singular, 2, 1e-3));
        let mut nan = Matrix6::<f64>::identity();
        nan[(2, 2)] = f64::NAN;
        let mut rows = [[0.0; 6]; 6];
        for r in 0..6 {
            for c in 0..6 {
                rows[r][c] = nan[(r, c)];
            }
        }
        assert!(!f.factor(&rows, 6, 0.0));
        assert!(!f.factor(&rows, 7, 0.0));
    }
}

//! Permutations of `{0, …, n−1}` (Def. 3.7).

use crate::GroupError;
use std::fmt;

/// A permutation `π` of the points `{0, …, n−1}` (Def. 3.7), stored as its image list
/// `[π(0), π(1), …]`. Printed 1-based in the thesis' cycle notation, e.g. `(1 3 5 7)(2 4 6 8)`.
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
pub struct Perm {
    images: Vec<u32>,
}

impl Perm {
    /// The identity on `n` points (eq. 3.6).
    pub fn identity(n: usize) -> Self {
        Perm {
            images: (0..n as u32).collect(),
        }
    }

    /// A permutation from 0-based images; refuses lists that are not permutations.
    pub fn from_images(images: Vec<usize>) -> Result<Self, GroupError> {
        let n = images.len();
        let mut seen = vec![false; n];
        for (i, &j) in images.iter().enumerate() {
            if j >= n {
                return Err(GroupError::NotAPermutation {
                    degree: n,
                    reason: format!("point {} maps to {}, beyond {n}", i + 1, j + 1),
                });
            }
            if std::mem::replace(&mut seen[j], true) {
                return Err(GroupError::NotAPermutation {
                    degree: n,
                    reason: format!("{} is the image of two points", j + 1),
                });
            }
        }
        Ok(Perm {
            images: images.into_iter().map(|j| j as u32).collect(),
        })
    }

    /// A permutation from 1-based images, as the thesis prints them
    /// (eq. 3.8: `π = (3, 4, 5, 6, 7, 8, 1, 2, 9, 10)`).
    pub fn from_one_based(images: &[usize]) -> Result<Self, GroupError> {
        let n = images.len();
        let zero_based = images
            .iter()
            .enumerate()
            .map(|(i, &j)| {
                j.checked_sub(1).ok_or_else(|| GroupError::NotAPermutation {
                    degree: n,
                    reason: format!("point {} maps to 0; images are 1-based", i + 1),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Self::from_images(zero_based)
    }

    /// The number of points.
    pub fn degree(&self) -> usize {
        self.images.len()
    }

    /// `π(i)`, 0-based. Panics if `i` is not a point (a programming error, not input).
    #[inline]
    pub fn image(&self, i: usize) -> usize {
        self.images[i] as usize
    }

    /// The 0-based image list `[π(0), π(1), …]`.
    pub fn images(&self) -> &[u32] {
        &self.images
    }

    /// The 1-based image list, as Tables 3.1 and 3.2 print a permutation.
    pub fn one_based(&self) -> Vec<usize> {
        self.images.iter().map(|&j| j as usize + 1).collect()
    }

    /// The composition `self ∘ other`: `i ↦ self(other(i))`.
    pub fn compose(&self, other: &Perm) -> Perm {
        debug_assert_eq!(self.degree(), other.degree());
        Perm {
            images: other
                .images
                .iter()
                .map(|&j| self.images[j as usize])
                .collect(),
        }
    }

    /// First `self`, then `other`: `i ↦ other(self(i))`, i.e. `other ∘ self`.
    pub fn then(&self, other: &Perm) -> Perm {
        other.compose(self)
    }

    /// The inverse permutation.
    pub fn inverse(&self) -> Perm {
        let mut inv = vec![0u32; self.degree()];
        for (i, &j) in self.images.iter().enumerate() {
            inv[j as usize] = i as u32;
        }
        Perm { images: inv }
    }

    /// Whether this is the identity.
    pub fn is_identity(&self) -> bool {
        self.images
            .iter()
            .enumerate()
            .all(|(i, &j)| i == j as usize)
    }

    /// The disjoint cycles, fixed points included, each starting at its least point,
    /// ordered by that point (0-based).
    pub fn cycles(&self) -> Vec<Vec<usize>> {
        let n = self.degree();
        let mut seen = vec![false; n];
        let mut out = Vec::new();
        for start in 0..n {
            if seen[start] {
                continue;
            }
            let mut cycle = Vec::new();
            let mut i = start;
            while !seen[i] {
                seen[i] = true;
                cycle.push(i);
                i = self.image(i);
            }
            out.push(cycle);
        }
        out
    }

    /// The cycle type `{b_1, …, b_n}` of Section 3.3: `b_k` cycles of length `k`
    /// (index `k − 1` of the returned vector, which has length `n`).
    pub fn cycle_type(&self) -> Vec<usize> {
        let mut b = vec![0; self.degree()];
        for c in self.cycles() {
            b[c.len() - 1] += 1;
        }
        b
    }

    /// The order of the permutation (least `k ≥ 1` with `π^k = e`).
    pub fn order(&self) -> u64 {
        self.cycles()
            .iter()
            .fold(1u64, |acc, c| num_integer::lcm(acc, c.len() as u64))
    }
}

impl fmt::Display for Perm {
    /// Cycle notation, 1-based, fixed points omitted; `()` for the identity.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut any = false;
        for c in self.cycles().into_iter().filter(|c| c.len() > 1) {
            any = true;
            let parts: Vec<String> = c.iter().map(|i| (i + 1).to_string()).collect();
            write!(f, "({})", parts.join(" "))?;
        }
        if !any {
            write!(f, "()")?;
        }
        Ok(())
    }
}

impl fmt::Debug for Perm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Perm{:?}", self.one_based())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_3_8_rotation_about_z() {
        let p = Perm::from_one_based(&[3, 4, 5, 6, 7, 8, 1, 2, 9, 10]).unwrap();
        assert_eq!(p.to_string(), "(1 3 5 7)(2 4 6 8)");
        assert_eq!(p.cycle_type(), vec![2, 0, 0, 2, 0, 0, 0, 0, 0, 0]);
        assert_eq!(p.order(), 4);
        assert!(p.compose(&p.inverse()).is_identity());
        assert_eq!(p.then(&p), p.compose(&p));
    }

    #[test]
    fn composition_order() {
        let a = Perm::from_images(vec![1, 0, 2]).unwrap();
        let b = Perm::from_images(vec![0, 2, 1]).unwrap();
        // (a ∘ b)(1) = a(b(1)) = a(2) = 2
        assert_eq!(a.compose(&b).image(1), 2);
        // a then b: 1 -> a(1) = 0 -> b(0) = 0
        assert_eq!(a.then(&b).image(1), 0);
    }

    #[test]
    fn refuses_non_permutations() {
        assert!(Perm::from_images(vec![0, 0]).is_err());
        assert!(Perm::from_images(vec![0, 2]).is_err());
        assert!(Perm::from_one_based(&[0, 1]).is_err());
    }
}

//! Pólya's counting theorem (Thm. 3.12): the pattern inventory.

use crate::{CycleIndex, GroupError};
use num_bigint::BigUint;
use num_traits::{One, Zero};
use std::collections::{BTreeMap, HashMap};
use std::fmt;

type Poly = HashMap<Vec<u32>, BigUint>;

fn poly_mul(a: &Poly, b: &Poly) -> Poly {
    let mut out: Poly = HashMap::with_capacity(a.len() * b.len() / 2 + 1);
    for (ea, ca) in a {
        for (eb, cb) in b {
            let e: Vec<u32> = ea.iter().zip(eb).map(|(x, y)| x + y).collect();
            *out.entry(e).or_insert_with(BigUint::zero) += ca * cb;
        }
    }
    out
}

/// The pattern inventory `I_P = P_S(Σ y_i, Σ y_i², …, Σ y_i^n)` of eq. (3.12), with one
/// variable `y_i` per colour. The coefficient of `y_0^{d_0} ⋯ y_{m−1}^{d_{m−1}}` is the
/// number of distinct patterns (orbits) with content `(d_0, …, d_{m−1})`: `d_i` points
/// of colour `i`. Coefficients are exact big integers.
#[derive(Clone, Debug)]
pub struct PatternInventory {
    colours: usize,
    degree: usize,
    coefficients: BTreeMap<Vec<u32>, BigUint>,
}

impl PatternInventory {
    /// Thm. 3.12: substitutes `x_k = Σ_i y_i^k` into the cycle index, for `colours` colours.
    pub fn new(cycle_index: &CycleIndex, colours: usize) -> Self {
        let n = cycle_index.degree();
        // power_sums[k-1] = Σ_i y_i^k
        let power_sum = |k: u32| -> Poly {
            (0..colours)
                .map(|i| {
                    let mut e = vec![0u32; colours];
                    e[i] = k;
                    (e, BigUint::one())
                })
                .collect()
        };
        let one: Poly = std::iter::once((vec![0u32; colours], BigUint::one())).collect();
        let mut pow_cache: HashMap<(usize, usize), Poly> = HashMap::new();
        let mut total: Poly = HashMap::new();
        for term in cycle_index.terms() {
            let mut prod = one.clone();
            for (k, &b) in term.cycle_type.iter().enumerate() {
                if b == 0 {
                    continue;
                }
                let p = pow_cache
                    .entry((k, b))
                    .or_insert_with(|| {
                        let base = power_sum(k as u32 + 1);
                        let mut acc = one.clone();
                        for _ in 0..b {
                            acc = poly_mul(&acc, &base);
                        }
                        acc
                    })
                    .clone();
                prod = poly_mul(&prod, &p);
            }
            let c = BigUint::from(term.count);
            for (e, v) in prod {
                *total.entry(e).or_insert_with(BigUint::zero) += v * &c;
            }
        }
        let order = BigUint::from(cycle_index.order());
        let coefficients = total
            .into_iter()
            .filter(|(_, v)| !v.is_zero())
            .map(|(e, v)| {
                // Burnside's lemma guarantees divisibility by |S|.
                debug_assert!((&v % &order).is_zero());
                (e, v / &order)
            })
            .collect();
        PatternInventory {
            colours,
            degree: n,
            coefficients,
        }
    }

    /// The number of colours (variables `y_0 … y_{m−1}`).
    pub fn colours(&self) -> usize {
        self.colours
    }

    /// The number of distinct patterns with this content (`content[i]` points of colour
    /// `i`); zero for a content no pattern has. Errors if the content's length or sum
    /// does not fit.
    pub fn coefficient(&self, content: &[usize]) -> Result<BigUint, GroupError> {
        if content.len() != self.colours {
            return Err(GroupError::Colours {
                colours: content.len(),
            });
        }
        let sum: usize = content.iter().sum();
        if sum != self.degree {
            return Err(GroupError::ContentSize {
                content: content.to_vec(),
                sum,
                degree: self.degree,
            });
        }
        let key: Vec<u32> = content.iter().map(|&d| d as u32).collect();
        Ok(self
            .coefficients
            .get(&key)
            .cloned()
            .unwrap_or_else(BigUint::zero))
    }

    /// The total number of distinct patterns over all contents (`P_S(m, m, …, m)`).
    pub fn total(&self) -> BigUint {
        self.coefficients.values().sum()
    }

    /// Every non-zero term `(content, coefficient)`, in decreasing lexicographic order of
    /// the content (`y_0^n` first, as the thesis writes (3.14) and (4.3)).
    pub fn terms(&self) -> impl Iterator<Item = (Vec<usize>, &BigUint)> {
        self.coefficients
            .iter()
            .rev()
            .map(|(e, c)| (e.iter().map(|&x| x as usize).collect(), c))
    }
}

impl fmt::Display for PatternInventory {
    /// `y0^6 + y0^5 y1 + 2 y0^4 y1^2 + …` (as eq. 3.14).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self
            .terms()
            .map(|(e, c)| {
                let mono: Vec<String> = e
                    .iter()
                    .enumerate()
                    .filter(|(_, &d)| d > 0)
                    .map(|(i, &d)| {
                        if d == 1 {
                            format!("y{i}")
                        } else {
                            format!("y{i}^{d}")
                        }
                    })
                    .collect();
                if c.is_one() {
                    mono.join(" ")
                } else {
                    format!("{c} {}", mono.join(" "))
                }
            })
            .collect();
        write!(f, "{}", parts.join(" + "))
    }
}

/// The multinomial coefficient `n! / (d_1! ⋯ d_k!)` with `n = Σ d_i`: the number of
/// patterns with a given content when symmetry is ignored (Section 4.1.1,
/// "permutations of a multiset").
pub fn multinomial(content: &[usize]) -> BigUint {
    let mut result = BigUint::one();
    let mut n = 0usize;
    for &d in content {
        for i in 1..=d {
            n += 1;
            result = result * BigUint::from(n) / BigUint::from(i);
        }
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Perm, PermGroup};

    fn cube_group() -> PermGroup {
        // Table 3.2: k 90° and i 90°.
        let k90 = Perm::from_one_based(&[2, 3, 4, 1, 5, 6]).unwrap();
        let i90 = Perm::from_one_based(&[1, 5, 3, 6, 4, 2]).unwrap();
        PermGroup::generate(6, &[k90, i90]).unwrap()
    }

    #[test]
    fn cube_painting_eq_3_14() {
        let g = cube_group();
        assert_eq!(g.order(), 24);
        assert_eq!(
            g.cycle_index().to_string(),
            "1/24 (x1^6 + 3 x1^2 x2^2 + 6 x1^2 x4 + 6 x2^3 + 8 x3^2)"
        );
        let inv = PatternInventory::new(&g.cycle_index(), 2);
        assert_eq!(
            inv.to_string(),
            "y0^6 + y0^5 y1 + 2 y0^4 y1^2 + 2 y0^3 y1^3 + 2 y0^2 y1^4 + y0 y1^5 + y1^6"
        );
        assert_eq!(inv.total(), BigUint::from(10u32));
    }

    #[test]
    fn multinomials() {
        assert_eq!(multinomial(&[6, 3, 1]), BigUint::from(840u32));
        assert_eq!(multinomial(&[8, 1, 1]), BigUint::from(90u32));
        assert_eq!(multinomial(&[]), BigUint::one());
    }

    #[test]
    fn content_errors() {
        let inv = PatternInventory::new(&cube_group().cycle_index(), 2);
        assert!(inv.coefficient(&[3, 2]).is_err());
        assert!(inv.coefficient(&[6]).is_err());
    }
}

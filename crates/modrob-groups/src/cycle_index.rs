//! The cycle index of a permutation group (Def. 3.11).

use crate::Perm;
use num_bigint::{BigInt, BigUint};
use num_traits::Zero;
use std::collections::BTreeMap;
use std::fmt;

/// An exact rational: the coefficients of a cycle index and the values it is
/// evaluated at (`num_rational::Ratio` over this crate's `num_bigint::BigInt`).
pub type BigRational = num_rational::Ratio<BigInt>;

/// One term `c · x_1^{b_1} x_2^{b_2} … x_n^{b_n}` of a cycle index: `count` elements
/// share the cycle type `{b_1, …, b_n}`.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct CycleIndexTerm {
    /// How many group elements have this cycle type.
    pub count: usize,
    /// `{b_1, …, b_n}`: `cycle_type[k − 1]` cycles of length `k`.
    pub cycle_type: Vec<usize>,
}

/// The cycle index `P_S(x_1, …, x_n) = (1/|S|) Σ_{π ∈ S} x_1^{b_1} ⋯ x_n^{b_n}` (Def. 3.11, eq. 3.9).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CycleIndex {
    degree: usize,
    order: usize,
    /// Keyed by cycle type; the value is the number of elements of that type.
    terms: BTreeMap<Vec<usize>, usize>,
}

impl CycleIndex {
    /// The cycle index of the group whose elements are listed (each exactly once).
    pub fn of_elements(degree: usize, elements: &[Perm]) -> Self {
        let mut terms = BTreeMap::new();
        for p in elements {
            *terms.entry(p.cycle_type()).or_insert(0) += 1;
        }
        CycleIndex {
            degree,
            order: elements.len(),
            terms,
        }
    }

    /// The number of points `n`.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The group order `|S|`.
    pub fn order(&self) -> usize {
        self.order
    }

    /// The terms, in the thesis' order (eqs. 3.10, 3.11): more fixed points first,
    /// then more 2-cycles, and so on (reverse lexicographic on the cycle type).
    pub fn terms(&self) -> Vec<CycleIndexTerm> {
        self.terms
            .iter()
            .rev()
            .map(|(t, &c)| CycleIndexTerm {
                count: c,
                cycle_type: t.clone(),
            })
            .collect()
    }

    /// The exact coefficient of the monomial with this cycle type (`count / |S|`).
    pub fn coefficient(&self, cycle_type: &[usize]) -> BigRational {
        let c = self.terms.get(cycle_type).copied().unwrap_or(0);
        BigRational::new(BigInt::from(c), BigInt::from(self.order))
    }

    /// The coefficient of `y_0^{d_0} ⋯ y_{m−1}^{d_{m−1}}` in the pattern inventory
    /// (Thm. 3.12) for the content `d = content`, extracted term by term without
    /// expanding the whole inventory: for each cycle type, the number of ways to give
    /// every cycle one colour so that colour `i` covers `d_i` points. Use this when the
    /// number of colours makes the full [`crate::PatternInventory`] large.
    pub fn pattern_count(&self, content: &[usize]) -> BigUint {
        let mut total = BigUint::zero();
        for (t, &c) in &self.terms {
            let lengths = t
                .iter()
                .enumerate()
                .flat_map(|(k, &b)| std::iter::repeat_n(k + 1, b));
            total += crate::burnside::constant_on_cycles(lengths, content) * BigUint::from(c);
        }
        if content.iter().sum::<usize>() != self.degree {
            return BigUint::zero();
        }
        total / BigUint::from(self.order)
    }

    /// The cycle index evaluated at `x_k = v_k` (`values[k − 1]`), exactly.
    pub fn evaluate(&self, values: &[BigRational]) -> BigRational {
        let mut sum = BigRational::from_integer(BigInt::from(0));
        for (t, &c) in &self.terms {
            let mut prod = BigRational::from_integer(BigInt::from(c));
            for (k, &b) in t.iter().enumerate() {
                if b > 0 {
                    let v = values
                        .get(k)
                        .cloned()
                        .unwrap_or_else(|| BigRational::from_integer(BigInt::from(0)));
                    prod *= num_traits::pow(v, b);
                }
            }
            sum += prod;
        }
        sum / BigRational::from_integer(BigInt::from(self.order))
    }
}

impl fmt::Display for CycleIndex {
    /// The thesis' notation: `1/8 (x1^10 + x1^2 x2^4 + 2 x1^2 x4^2 + 4 x2^5)` (eq. 3.10).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self
            .terms()
            .iter()
            .map(|t| {
                let mono: Vec<String> = t
                    .cycle_type
                    .iter()
                    .enumerate()
                    .filter(|(_, &b)| b > 0)
                    .map(|(k, &b)| {
                        if b == 1 {
                            format!("x{}", k + 1)
                        } else {
                            format!("x{}^{}", k + 1, b)
                        }
                    })
                    .collect();
                let mono = if mono.is_empty() {
                    "1".to_string()
                } else {
                    mono.join(" ")
                };
                if t.count == 1 {
                    mono
                } else {
                    format!("{} {}", t.count, mono)
                }
            })
            .collect();
        write!(f, "1/{} ({})", self.order, parts.join(" + "))
    }
}

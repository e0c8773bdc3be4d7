//! Burnside's lemma: orbits counted by averaging fixed colourings.

use crate::{GroupError, PermGroup};
use num_bigint::BigUint;
use num_traits::{One, Zero};
use std::collections::HashMap;

/// The number of orbits of colourings with content `content` (`content[i]` points of
/// colour `i`) under `group`, by Burnside's lemma: `(1/|G|) Σ_π |Fix(π)|`.
///
/// `|Fix(π)|` is computed from `π`'s own cycles (a colouring is fixed by `π` iff it is
/// constant on each cycle), by dynamic programming over the cycles — not from the
/// cycle index — so it checks [`crate::PatternInventory`] independently.
pub fn burnside_count(group: &PermGroup, content: &[usize]) -> Result<BigUint, GroupError> {
    let n = group.degree();
    let sum: usize = content.iter().sum();
    if sum != n {
        return Err(GroupError::ContentSize {
            content: content.to_vec(),
            sum,
            degree: n,
        });
    }
    let mut total = BigUint::zero();
    for p in group.elements() {
        let cycles = p.cycles();
        // ways[remaining content] = number of colourings of the cycles seen so far.
        let mut ways: HashMap<Vec<usize>, BigUint> = HashMap::new();
        ways.insert(content.to_vec(), BigUint::one());
        for c in &cycles {
            let len = c.len();
            let mut next: HashMap<Vec<usize>, BigUint> = HashMap::with_capacity(ways.len());
            for (rem, w) in &ways {
                for colour in 0..rem.len() {
                    if rem[colour] >= len {
                        let mut r = rem.clone();
                        r[colour] -= len;
                        *next.entry(r).or_insert_with(BigUint::zero) += w;
                    }
                }
            }
            ways = next;
        }
        if let Some(w) = ways.get(&vec![0; content.len()]) {
            total += w;
        }
    }
    Ok(total / BigUint::from(group.order()))
}

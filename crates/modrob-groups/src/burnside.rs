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
/// cycle index's polynomial expansion — so it checks [`crate::PatternInventory`]
/// independently.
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
        total += constant_on_cycles(p.cycles().iter().map(Vec::len), content);
    }
    Ok(total / BigUint::from(group.order()))
}

/// The number of colourings with content `content` that are constant on each of a
/// set of disjoint cycles of the given lengths: the ways to give every cycle one
/// colour so that colour `i` covers `content[i]` points. For the cycles of `π` this
/// is `|Fix(π)|`; for a cycle type it is that monomial's share of the pattern
/// inventory's coefficient.
pub(crate) fn constant_on_cycles(
    lengths: impl Iterator<Item = usize>,
    content: &[usize],
) -> BigUint {
    // ways[remaining content] = number of colourings of the cycles seen so far.
    let mut ways: HashMap<Vec<usize>, BigUint> = HashMap::new();
    ways.insert(content.to_vec(), BigUint::one());
    for len in lengths {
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
    ways.remove(&vec![0; content.len()])
        .unwrap_or_else(BigUint::zero)
}

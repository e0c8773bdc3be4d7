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
/// inventory's coefficient (the coefficient of `y^d` in `Π_cycles Σ_i y_i^len`,
/// Thm. 3.12).
pub(crate) fn constant_on_cycles(
    lengths: impl Iterator<Item = usize>,
    content: &[usize],
) -> BigUint {
    let cycles: Vec<WeightedCycle> = lengths
        .map(|len| WeightedCycle {
            len,
            weights: vec![1],
        })
        .collect();
    weighted_cycle_colourings(&cycles, content, &vec![0; content.len()])
}

/// One cycle of a permutation as [`weighted_cycle_colourings`] sees it: how many
/// points it covers, and for each *kind* of colour the number of ways one colour of
/// that kind can be put on the cycle (0 forbids it). For a link's rotation acting on
/// keyed orientations (ORIENT, 4.1.3) a cycle of ports can take a keyed joint in as
/// many ways as the rotation, taken round the cycle, fixes orientations of its first
/// port.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WeightedCycle {
    /// The number of points (colour units) the cycle covers.
    pub len: usize,
    /// `weights[κ]`: the ways a colour of kind `κ` can sit on this cycle.
    pub weights: Vec<u64>,
}

/// The weighted number of ways to give each cycle one colour so that colour `i`
/// covers exactly `content[i]` points: the sum, over such assignments, of the product
/// of every cycle's weight for its colour's kind (`kind[i]` is colour `i`'s kind).
/// With all weights 1 this is `|Fix(π)|` of Burnside's lemma for the cycles of `π`.
///
/// Colours of one kind are interchangeable in the recursion, so the state is the
/// *multiset* of remaining counts of each kind, not the vector: many labelled joints
/// (content `(1, 1, …, 1, n − d)`) take `O(d)` states, not `2^d`. Exact big integers.
/// Returns 0 when a kind has no weight in some cycle's list or the content's sum is
/// not the cycles' total length.
pub fn weighted_cycle_colourings(
    cycles: &[WeightedCycle],
    content: &[usize],
    kind: &[usize],
) -> BigUint {
    let total_len: usize = cycles.iter().map(|c| c.len).sum();
    if content.iter().sum::<usize>() != total_len || kind.len() != content.len() {
        return BigUint::zero();
    }
    let kinds = kind.iter().max().map_or(0, |m| m + 1);
    // state[κ] = remaining counts of the colours of kind κ, sorted decreasingly
    let mut start: Vec<Vec<usize>> = vec![Vec::new(); kinds];
    for (&d, &k) in content.iter().zip(kind) {
        start[k].push(d);
    }
    for seg in start.iter_mut() {
        seg.sort_unstable_by(|a, b| b.cmp(a));
    }
    let mut ways: HashMap<Vec<Vec<usize>>, BigUint> = HashMap::new();
    ways.insert(start, BigUint::one());
    for cycle in cycles {
        let mut next: HashMap<Vec<Vec<usize>>, BigUint> = HashMap::with_capacity(ways.len());
        for (rem, w) in &ways {
            for (k, seg) in rem.iter().enumerate() {
                let weight = cycle.weights.get(k).copied().unwrap_or(0);
                if weight == 0 {
                    continue;
                }
                // each run of equal values: one representative, times the run length
                let mut i = 0;
                while i < seg.len() {
                    let v = seg[i];
                    let run = seg[i..].iter().take_while(|&&x| x == v).count();
                    if v >= cycle.len {
                        let mut r = rem.clone();
                        r[k][i + run - 1] = v - cycle.len;
                        r[k].sort_unstable_by(|a, b| b.cmp(a));
                        *next.entry(r).or_insert_with(BigUint::zero) +=
                            w * BigUint::from(weight) * BigUint::from(run);
                    }
                    i += run;
                }
            }
        }
        ways = next;
    }
    ways.into_iter()
        .filter(|(rem, _)| rem.iter().flatten().all(|&x| x == 0))
        .map(|(_, w)| w)
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Perm;
    use proptest::prelude::*;

    /// `|Fix|` by listing every colouring with the content (small cases only).
    fn fixed_by_listing(lengths: &[usize], content: &[usize]) -> u64 {
        // a colour per cycle, every combination
        let m = content.len();
        let mut count = 0;
        let mut choice = vec![0usize; lengths.len()];
        loop {
            let mut used = vec![0usize; m];
            for (c, &len) in choice.iter().zip(lengths) {
                used[*c] += len;
            }
            if used == content {
                count += 1;
            }
            let mut i = 0;
            loop {
                if i == choice.len() {
                    return count;
                }
                choice[i] += 1;
                if choice[i] < m {
                    break;
                }
                choice[i] = 0;
                i += 1;
            }
        }
    }

    proptest! {
        #[test]
        fn multiset_states_count_what_listing_counts(
            lengths in proptest::collection::vec(1usize..4, 1..7),
            cuts in proptest::collection::vec(0usize..20, 1..4),
        ) {
            let n: usize = lengths.iter().sum();
            // a content of `cuts.len() + 1` parts adding up to n
            let mut marks: Vec<usize> = cuts.iter().map(|c| c % (n + 1)).collect();
            marks.sort_unstable();
            let mut content = Vec::new();
            let mut last = 0;
            for m in marks {
                content.push(m - last);
                last = m;
            }
            content.push(n - last);
            let got = constant_on_cycles(lengths.iter().copied(), &content);
            prop_assert_eq!(got, BigUint::from(fixed_by_listing(&lengths, &content)));
        }
    }

    #[test]
    fn weights_multiply_per_kind() {
        // two 1-cycles, one 2-cycle; colour 0 (kind 0) covers 1, colour 1 (kind 1) 3
        let cycles = [
            WeightedCycle {
                len: 1,
                weights: vec![3, 1],
            },
            WeightedCycle {
                len: 1,
                weights: vec![5, 1],
            },
            WeightedCycle {
                len: 2,
                weights: vec![7, 1],
            },
        ];
        // colour 0 on the first 1-cycle (3 ways) or on the second (5 ways)
        assert_eq!(
            weighted_cycle_colourings(&cycles, &[1, 3], &[0, 1]),
            BigUint::from(8u32)
        );
        assert_eq!(
            weighted_cycle_colourings(&cycles, &[1, 2], &[0, 1]),
            BigUint::zero()
        );
    }

    #[test]
    fn many_labelled_colours_stay_small() {
        // 200 labelled colours and 56 empty on the identity of 256 points: 256!/56!
        let lengths = vec![1usize; 256];
        let mut content = vec![1usize; 200];
        content.push(56);
        let mut expected = BigUint::one();
        for i in 57..=256u32 {
            expected *= BigUint::from(i);
        }
        assert_eq!(constant_on_cycles(lengths.into_iter(), &content), expected);
        // the identity's fixed colourings are all colourings
        let id = Perm::identity(3);
        assert_eq!(
            constant_on_cycles(id.cycles().iter().map(Vec::len), &[1, 1, 1]),
            BigUint::from(6u32)
        );
    }
}

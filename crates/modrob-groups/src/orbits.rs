//! The orbit engine: canonical representatives of colourings under a group.

use crate::{Colour, GroupError, PermGroup};
use std::collections::HashSet;

/// Which colourings to list.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Content {
    /// Exactly `content[i]` points of colour `i`; the parts add up to the degree.
    Exact(Vec<usize>),
    /// Every colouring with colours `0 … colours − 1`, whatever its content.
    Any {
        /// The number of colours `m` (`m^n` colourings in all).
        colours: usize,
    },
}

/// The orbit engine. Streams one representative per orbit of colourings
/// `f: {0, …, n−1} → colours` under the action `f ↦ f ∘ π` of a permutation group:
/// the **lexicographically least** element of each orbit, in **increasing
/// lexicographic order**, without materialising the set of all colourings and without
/// remembering what it has emitted.
///
/// It is a depth-first search over prefixes that prunes a prefix as soon as some
/// `π` makes `f ∘ π` provably smaller than `f` on the positions already fixed (the
/// first difference lies inside the prefix); a complete colouring that survives is
/// least in its orbit. Memory is `O(n + |G| n)`.
///
/// Use [`OrbitReps::next_ref`] (or [`for_each_representative`]) to visit colourings
/// without an allocation each; the [`Iterator`] implementation yields owned vectors.
pub struct OrbitReps {
    n: usize,
    colours: usize,
    /// Non-identity elements, images flattened: `perms[g * n + i] = π_g(i)`.
    perms: Vec<u32>,
    perm_count: usize,
    f: Vec<Colour>,
    /// Next colour to try at each position.
    next_try: Vec<usize>,
    remaining: Option<Vec<usize>>,
    /// Per point, the half-open range of colours it may take.
    palettes: Option<Vec<(usize, usize)>>,
    k: usize,
    emitted: bool,
    done: bool,
}

impl OrbitReps {
    /// Representatives of the orbits of colourings of `group`'s points with `content`.
    pub fn new(group: &PermGroup, content: &Content) -> Result<Self, GroupError> {
        let n = group.degree();
        let (colours, remaining) = match content {
            Content::Exact(c) => {
                let sum: usize = c.iter().sum();
                if sum != n {
                    return Err(GroupError::ContentSize {
                        content: c.clone(),
                        sum,
                        degree: n,
                    });
                }
                (c.len(), Some(c.clone()))
            }
            Content::Any { colours } => (*colours, None),
        };
        if colours == 0 && n > 0 || colours > 256 {
            return Err(GroupError::Colours { colours });
        }
        let mut perms = Vec::new();
        let mut perm_count = 0;
        for p in group.elements().iter().filter(|p| !p.is_identity()) {
            perms.extend_from_slice(p.images());
            perm_count += 1;
        }
        Ok(OrbitReps {
            n,
            colours,
            perms,
            perm_count,
            f: vec![0; n],
            next_try: vec![0; n.max(1)],
            remaining,
            palettes: None,
            k: 0,
            emitted: false,
            done: false,
        })
    }

    /// As [`OrbitReps::new`], with point `i` restricted to the colours
    /// `palettes[i].0 .. palettes[i].1` — for a group that maps every point to a point
    /// of the same palette (such as a graph's automorphisms acting on vertices and on
    /// edges, which take link and joint types respectively: RobotEnumerate Step 3). The
    /// representatives are then the least elements of the orbits of the colourings
    /// that respect the palettes.
    pub fn with_palettes(
        group: &PermGroup,
        content: &Content,
        palettes: Vec<(usize, usize)>,
    ) -> Result<Self, GroupError> {
        let mut reps = Self::new(group, content)?;
        if palettes.len() != reps.n {
            return Err(GroupError::BadColouring {
                index: 0,
                reason: format!("{} palettes for {} points", palettes.len(), reps.n),
            });
        }
        for (i, p) in group.elements().iter().enumerate() {
            if (0..reps.n).any(|x| palettes[p.image(x)] != palettes[x]) {
                return Err(GroupError::BadColouring {
                    index: i,
                    reason: "a group element maps a point to one with another palette".into(),
                });
            }
        }
        if let Some(first) = palettes.first() {
            reps.next_try[0] = first.0;
        }
        reps.palettes = Some(palettes);
        Ok(reps)
    }

    #[inline]
    fn palette(&self, k: usize) -> (usize, usize) {
        match &self.palettes {
            Some(p) => (p[k].0, p[k].1.min(self.colours)),
            None => (0, self.colours),
        }
    }

    /// Whether no `π` makes `f ∘ π` smaller than `f` on the first `k + 1` positions.
    #[inline]
    fn prefix_ok(&self, k: usize) -> bool {
        let f = &self.f;
        'perm: for g in 0..self.perm_count {
            let p = &self.perms[g * self.n..(g + 1) * self.n];
            for i in 0..=k {
                let j = p[i] as usize;
                if j > k {
                    continue 'perm;
                }
                let (a, b) = (f[j], f[i]);
                if a < b {
                    return false;
                }
                if a > b {
                    continue 'perm;
                }
            }
        }
        true
    }

    /// The next representative, borrowed (no allocation); `None` when exhausted.
    pub fn next_ref(&mut self) -> Option<&[Colour]> {
        if self.done {
            return None;
        }
        if self.n == 0 {
            self.done = true;
            return Some(&self.f);
        }
        if self.emitted {
            self.emitted = false;
            if let Some(r) = self.remaining.as_mut() {
                r[self.f[self.k] as usize] += 1;
            }
        }
        loop {
            let k = self.k;
            let mut placed = false;
            let hi = self.palette(k).1;
            while self.next_try[k] < hi {
                let c = self.next_try[k];
                self.next_try[k] += 1;
                if let Some(r) = self.remaining.as_mut() {
                    if r[c] == 0 {
                        continue;
                    }
                    r[c] -= 1;
                }
                self.f[k] = c as Colour;
                if self.prefix_ok(k) {
                    placed = true;
                    break;
                }
                if let Some(r) = self.remaining.as_mut() {
                    r[c] += 1;
                }
            }
            if placed {
                if k + 1 == self.n {
                    self.emitted = true;
                    return Some(&self.f);
                }
                self.k += 1;
                self.next_try[self.k] = self.palette(self.k).0;
            } else {
                if k == 0 {
                    self.done = true;
                    return None;
                }
                self.k -= 1;
                if let Some(r) = self.remaining.as_mut() {
                    r[self.f[self.k] as usize] += 1;
                }
            }
        }
    }
}

impl Iterator for OrbitReps {
    type Item = Vec<Colour>;
    fn next(&mut self) -> Option<Vec<Colour>> {
        self.next_ref().map(<[Colour]>::to_vec)
    }
}

/// Calls `visit` on every orbit representative (see [`OrbitReps`]) and returns how
/// many there were.
pub fn for_each_representative(
    group: &PermGroup,
    content: &Content,
    mut visit: impl FnMut(&[Colour]),
) -> Result<u64, GroupError> {
    let mut reps = OrbitReps::new(group, content)?;
    let mut count = 0;
    while let Some(f) = reps.next_ref() {
        visit(f);
        count += 1;
    }
    Ok(count)
}

/// The lexicographically least element `min_π f ∘ π` of the orbit of `f`.
pub fn canonical_image(group: &PermGroup, f: &[Colour]) -> Vec<Colour> {
    let mut best = f.to_vec();
    let mut img = vec![0; f.len()];
    for p in group.elements() {
        for (i, x) in img.iter_mut().enumerate() {
            *x = f[p.image(i)];
        }
        if img < best {
            best.copy_from_slice(&img);
        }
    }
    best
}

/// Whether `f` is the least element of its orbit (`f ≤ f ∘ π` for every `π`).
pub fn is_least_in_orbit(group: &PermGroup, f: &[Colour]) -> bool {
    group.elements().iter().all(|p| {
        (0..f.len())
            .map(|i| f[p.image(i)])
            .cmp(f.iter().copied())
            .is_ge()
    })
}

/// The thesis' `OrbitEnumerate(R, F)` (Section 4.1.2) over an arbitrary list of
/// patterns `F` (for example only the physically realisable ORIENT patterns of 4.1.3,
/// where Pólya's theorem does not apply): returns the indices, in increasing order, of
/// the first pattern of each equivalence class met in `F` — the patterns the thesis'
/// queue keeps. Two patterns are equivalent iff one is the other composed with a group
/// element (Def. 4.2).
///
/// The thesis compares every pattern with every orbit found so far (`O(N_eq²)`);
/// this takes the canonical image of each pattern instead, `O(|F| · |G| · n)`.
pub fn orbit_enumerate(
    group: &PermGroup,
    patterns: &[Vec<Colour>],
) -> Result<Vec<usize>, GroupError> {
    let n = group.degree();
    let mut seen = HashSet::new();
    let mut out = Vec::new();
    for (index, f) in patterns.iter().enumerate() {
        if f.len() != n {
            return Err(GroupError::BadColouring {
                index,
                reason: format!("has {} points, the group acts on {n}", f.len()),
            });
        }
        if seen.insert(canonical_image(group, f)) {
            out.push(index);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{PatternInventory, Perm};

    fn prism() -> PermGroup {
        let k90 = Perm::from_one_based(&[3, 4, 5, 6, 7, 8, 1, 2, 9, 10]).unwrap();
        let i180 = Perm::from_one_based(&[2, 1, 8, 7, 6, 5, 4, 3, 10, 9]).unwrap();
        PermGroup::generate(10, &[k90, i180]).unwrap()
    }

    #[test]
    fn example_4_3_counts() {
        let g = prism();
        let inv = PatternInventory::new(&g.cycle_index(), 3);
        for (content, expected) in [
            (vec![9, 1, 0], 2u32),
            (vec![8, 2, 0], 9),
            (vec![8, 1, 1], 12),
            (vec![7, 2, 1], 46),
            (vec![6, 3, 1], 106),
            (vec![5, 4, 1], 160),
        ] {
            let listed = OrbitReps::new(&g, &Content::Exact(content.clone()))
                .unwrap()
                .count();
            assert_eq!(listed as u32, expected, "{content:?}");
            assert_eq!(inv.coefficient(&content).unwrap(), expected.into());
            assert_eq!(
                crate::burnside_count(&g, &content).unwrap(),
                expected.into()
            );
        }
    }

    #[test]
    fn representatives_are_least_and_increasing() {
        let g = prism();
        let reps: Vec<_> = OrbitReps::new(&g, &Content::Exact(vec![1, 2, 7]))
            .unwrap()
            .collect();
        assert!(reps.windows(2).all(|w| w[0] < w[1]));
        assert!(reps.iter().all(|r| is_least_in_orbit(&g, r)));
        let canon: HashSet<_> = reps.iter().map(|r| canonical_image(&g, r)).collect();
        assert_eq!(canon.len(), reps.len());
    }

    /// The thesis' procedure, transcribed line by line (quadratic), as a cross-check.
    fn orbit_enumerate_queue(g: &PermGroup, f: &[Vec<Colour>]) -> Vec<usize> {
        let mut queue: Vec<usize> = (0..f.len()).collect();
        let mut new_orbit = Vec::new();
        while queue.len() > 1 {
            let v = queue.remove(0);
            let vorbit: Vec<Vec<Colour>> = g
                .elements()
                .iter()
                .map(|p| (0..f[v].len()).map(|i| f[v][p.image(i)]).collect())
                .collect();
            queue.retain(|&i| !vorbit.contains(&f[i]));
            new_orbit.push(v);
        }
        if let [k] = queue[..] {
            new_orbit.push(k);
        }
        new_orbit
    }

    #[test]
    fn orbit_enumerate_matches_the_thesis_procedure() {
        let g = prism();
        let mut all = Vec::new();
        // every pattern with two joints of different kinds, in a scrambled order
        for a in 0..10 {
            for b in 0..10 {
                if a != b {
                    let mut f = vec![0; 10];
                    f[(a * 7) % 10] = 1;
                    f[(b * 3) % 10] = 2;
                    if f.iter().filter(|&&x| x > 0).count() == 2 {
                        all.push(f);
                    }
                }
            }
        }
        let ours = orbit_enumerate(&g, &all).unwrap();
        assert_eq!(ours, orbit_enumerate_queue(&g, &all));
        assert_eq!(ours.len(), 12);
    }

    #[test]
    fn all_contents_of_five_colours() {
        let g = prism();
        // (5^10 + 5^6 + 2·5^4 + 4·5^5) / 8
        let mut reps = OrbitReps::new(&g, &Content::Any { colours: 3 }).unwrap();
        let mut n = 0;
        while reps.next_ref().is_some() {
            n += 1;
        }
        let expected = (3u64.pow(10) + 3u64.pow(6) + 2 * 3u64.pow(4) + 4 * 3u64.pow(5)) / 8;
        assert_eq!(n, expected);
    }

    #[test]
    fn palettes_restrict_points() {
        // a path of 3 vertices and 2 edges; the flip swaps ends and edges
        let flip = Perm::from_images(vec![2, 1, 0, 4, 3]).unwrap();
        let g = PermGroup::generate(5, &[flip]).unwrap();
        // vertices take colours 0 (B) or 1 (L); edges colour 2 (R): LINK {B, L, L}
        let pal = vec![(0, 2), (0, 2), (0, 2), (2, 3), (2, 3)];
        let reps: Vec<_> =
            OrbitReps::with_palettes(&g, &Content::Exact(vec![1, 2, 2]), pal.clone())
                .unwrap()
                .collect();
        assert_eq!(reps, vec![vec![0, 1, 1, 2, 2], vec![1, 0, 1, 2, 2]]);
        let bad = vec![(0, 2), (0, 2), (2, 3), (2, 3), (2, 3)];
        assert!(OrbitReps::with_palettes(&g, &Content::Exact(vec![1, 2, 2]), bad).is_err());
    }

    #[test]
    fn bad_content_is_an_error() {
        assert!(OrbitReps::new(&prism(), &Content::Exact(vec![3, 3])).is_err());
        assert!(OrbitReps::new(&prism(), &Content::Any { colours: 0 }).is_err());
    }
}

//! Single-loop assembly configurations: closed-loop sub-assemblies (Section 4.4,
//! Example 4.19) enumerated instead of found by hand.
//!
//! Chen enumerates tree-structured robots only (4.3) and builds the closed loops of
//! Example 4.19 (four square prisms and four revolute joints, Fig. 4.16) by hand,
//! because whether a loop closes depends on the module geometry; he proposes to
//! extend the enumeration "if an additional procedure which checks for loop closure
//! and mobility is added" (4.3, Conclusion). This module is the combinatorial half:
//! every distinct *pure loop* — a kinematic graph that is one cycle through every
//! link and every joint of the inventory, without tree branches — listed and
//! counted. The closure and mobility check is the kinematic half
//! (`modrob_kinematics::closure`).
//!
//! **Equivalence.** The same as for trees (Defs. 4.10, 4.12): an isomorphism of the
//! specialised kinematic graphs (links to links and joints to joints of the same
//! type) and a symmetric rotation of every link. The automorphisms of a cycle of
//! `n` links are the dihedral group `D_n` (its `n` turns and `n` reflections; for
//! `n = 2`, two links joined by two joints, the exchange of the links and of the
//! joints). Walking round the loop, link `v_i` is entered on one port and left on
//! another, an ordered pair `(in, out)`; its rotations act on that pair alone, so a
//! link contributes the orbit of its pair under its rotation group, and a
//! reflection of the loop swaps `in` and `out`. A loop configuration is therefore a
//! necklace of beads (link type, pair orbit, joint type to the next link) under
//! `D_n`, reflections reversing each pair (de Bruijn's form of Pólya's setting).
//!
//! **Two counts that can disagree.** [`LoopEnumeration::count`] is Burnside's
//! lemma over `D_n`, each group element's fixed necklaces with the inventory's
//! content counted by a small dynamic programme over its cycles;
//! [`LoopEnumeration::iter`] streams every necklace that is least among its `2n`
//! images (an orderly generation: nothing is remembered), as the canonical AIM of
//! [`loop_canonical_form`]. The tests check both against a brute force that joins
//! labelled configurations by the generators of the equivalence (union–find).
//!
//! Joints are attached without keyed orientations (ORIENT, 4.1.3): a limited
//! revolute joint on a keyed link is refused.

use crate::aim::{Aim, End};
use crate::catalog::{Catalog, JointKind};
use crate::error::AimError;
use crate::name::TypeName;
use num_bigint::BigUint;
use num_traits::{One, Zero};
use std::collections::HashMap;

/// The most links a loop enumeration takes: `2n` images per necklace and the
/// per-link pair orbits multiply quickly; 16 is beyond any hand construction.
pub const MAX_LOOP_LINKS: usize = 16;

/// Why a loop cannot be enumerated or put in canonical form.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LoopError {
    /// The inventory's joints do not match its links.
    #[error("a single loop of {links} links has {links} joints, {joints} given (pure loops only: every link and joint of the inventory on one cycle, no tree branches)")]
    JointCount {
        /// Links given.
        links: usize,
        /// Joints given.
        joints: usize,
    },
    /// Fewer than two links.
    #[error("a loop needs two links at least (two links joined by two joints), {0} given")]
    TooFew(usize),
    /// More than [`MAX_LOOP_LINKS`] links.
    #[error(
        "{0} links exceed the limit of {MAX_LOOP_LINKS} (MAX_LOOP_LINKS) for a loop enumeration"
    )]
    TooMany(usize),
    /// A fixed base in the inventory.
    #[error("base `{0}`: a closed-loop sub-assembly has no fixed base (it enters a robot as one composite link, 4.4); enumerate the loop without --base")]
    Base(String),
    /// An empty name in the inventory.
    #[error("{what} {position} of {count} has an empty name; name a type of the catalog")]
    EmptyName {
        /// `link` or `joint`.
        what: &'static str,
        /// 1-based position.
        position: usize,
        /// How many were given.
        count: usize,
    },
    /// A link type with fewer than two ports cannot lie on a loop.
    #[error("link type `{0}` has {1} port(s); a link on a loop needs two")]
    Ports(String, usize),
    /// A joint that would need a keyed orientation.
    #[error("joint type `{joint}` is a limited revolute joint and link type `{link}` has keyed orientations: loops are enumerated without keyed orientations (4.1.3)")]
    Keyed {
        /// The joint type.
        joint: String,
        /// The link type.
        link: String,
    },
    /// An AIM that is not a pure loop.
    #[error("not a single loop through every link: {0}")]
    NotALoop(String),
    /// A name the catalog lacks, or an invalid AIM.
    #[error(transparent)]
    Aim(#[from] AimError),
    /// A catalog lookup failed.
    #[error(transparent)]
    Catalog(#[from] crate::error::CatalogError),
}

/// The ordered pairs of distinct ports of one link type up to its rotations.
#[derive(Clone, Debug)]
pub struct PairOrbits {
    ports: usize,
    /// `orbit[p·ports + q]` (`p ≠ q`): the orbit of `(p, q)`.
    orbit: Vec<u32>,
    /// The lexicographically least pair of every orbit.
    reps: Vec<(usize, usize)>,
    /// `reversed[o]`: the orbit of `(q, p)` for `(p, q)` in orbit `o`.
    reversed: Vec<u32>,
}

impl PairOrbits {
    /// The orbits of ordered port pairs of `link` under its rotation group.
    pub fn new(link: &crate::LinkType) -> Self {
        let n = link.port_count();
        let rotations = link.rotation_group().rotations();
        let mut orbit = vec![u32::MAX; n * n];
        let mut reps = Vec::new();
        for p in 0..n {
            for q in (0..n).filter(|&q| q != p) {
                if orbit[p * n + q] != u32::MAX {
                    continue;
                }
                let o = reps.len() as u32;
                reps.push((p, q));
                for r in rotations {
                    let (a, b) = (r.ports.image(p), r.ports.image(q));
                    orbit[a * n + b] = o;
                }
            }
        }
        let reversed = reps.iter().map(|&(p, q)| orbit[q * n + p]).collect();
        PairOrbits {
            ports: n,
            orbit,
            reps,
            reversed,
        }
    }

    /// The number of orbits.
    pub fn len(&self) -> usize {
        self.reps.len()
    }

    /// Whether there is none (a link with fewer than two ports).
    pub fn is_empty(&self) -> bool {
        self.reps.is_empty()
    }

    /// The orbit of the ordered pair `(p, q)`, 0-based ports, `p ≠ q`.
    pub fn orbit(&self, p: usize, q: usize) -> usize {
        self.orbit[p * self.ports + q] as usize
    }

    /// The least pair of orbit `o`.
    pub fn representative(&self, o: usize) -> (usize, usize) {
        self.reps[o]
    }

    /// The orbit of the reversed pairs of orbit `o`.
    pub fn reversed(&self, o: usize) -> usize {
        self.reversed[o] as usize
    }

    /// The orbits that reversal maps to themselves (a reflection of the loop
    /// through such a link fixes it).
    pub fn self_reversed(&self) -> usize {
        (0..self.len()).filter(|&o| self.reversed(o) == o).count()
    }
}

/// One bead of a loop necklace: link `v_i` (its type as a catalog index and the
/// orbit of its `(in, out)` port pair) and the joint to `v_{i+1}` (its type).
type Bead = (u32, u32, u32);

/// The least of the `2n` images of `seq` under `D_n` (turns and reflections, the
/// latter reversing every pair through `reversed(link type, orbit)`).
fn least_image(seq: &[Bead], reversed: &impl Fn(u32, u32) -> u32) -> Vec<Bead> {
    let n = seq.len();
    let mut best: Vec<Bead> = seq.to_vec();
    let mut image = Vec::with_capacity(n);
    for k in 0..n {
        // Turn: v_i → v_{i+k}.
        image.clear();
        image.extend((0..n).map(|i| seq[(i + k) % n]));
        if image < best {
            best.clone_from(&image);
        }
        // Reflection: v_i → v_{k−i}, pairs reversed; the joint from new v_i to new
        // v_{i+1} is the old joint from v_{k−i−1} to v_{k−i}.
        image.clear();
        image.extend((0..n).map(|i| {
            let l = (k + n - i) % n;
            let j = (k + 2 * n - i - 1) % n;
            let (t, o, _) = seq[l];
            (t, reversed(t, o), seq[j].2)
        }));
        if image < best {
            best.clone_from(&image);
        }
    }
    best
}

/// The walk round a pure loop: for every position `i`, the link, its entry port,
/// its exit port and the joint to the next link.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoopWalk {
    /// `(link, in port, out port, joint to the next link)`, 0-based, from link 0
    /// along its lower-numbered joint.
    pub steps: Vec<(usize, usize, usize, usize)>,
}

/// Walks round `aim` if it is a pure loop (every link on two joints, one cycle
/// through every link); the error says what is not.
pub fn loop_walk(aim: &Aim) -> Result<LoopWalk, LoopError> {
    let (m, n) = (aim.link_count(), aim.joint_count());
    if m < 2 || n != m {
        return Err(LoopError::NotALoop(format!(
            "{m} links and {n} joints; a pure loop has as many joints as links, two at least"
        )));
    }
    for i in 0..m {
        let d = aim.joints_at(i).len();
        if d != 2 {
            return Err(LoopError::NotALoop(format!(
                "row {}: link v{} carries {d} joints; every link of a pure loop carries two",
                i + 1,
                i + 1
            )));
        }
    }
    let mut steps = Vec::with_capacity(m);
    let (mut link, mut came) = (0usize, usize::MAX);
    for _ in 0..m {
        let js = aim.joints_at(link);
        // Leave link 0 by its lower column; every other link by the joint it was
        // not entered by (two joints between the same two links, n = 2, included).
        let (enter, leave) = if came == usize::MAX {
            (js[1], js[0])
        } else if js[0].0 == came {
            (js[0], js[1])
        } else {
            (js[1], js[0])
        };
        steps.push((link, enter.1.port, leave.1.port, leave.0));
        let ends = aim.ends(leave.0).expect("a joint of the AIM");
        let next = if ends[0].link == link {
            ends[1].link
        } else {
            ends[0].link
        };
        came = leave.0;
        link = next;
    }
    if link != 0 || {
        let mut seen = vec![false; m];
        steps.iter().for_each(|s| seen[s.0] = true);
        seen.contains(&false)
    } {
        return Err(LoopError::NotALoop(
            "the joints form more than one cycle; a pure loop is one cycle through every link"
                .into(),
        ));
    }
    Ok(LoopWalk { steps })
}

/// The pair-orbit tables of every link type of a catalog that a loop uses, built
/// once for many canonical forms.
pub struct LoopCanonizer<'c> {
    catalog: &'c Catalog,
    orbits: Vec<Option<PairOrbits>>,
}

impl<'c> LoopCanonizer<'c> {
    /// Tables for `catalog`'s link types (built on first use of each).
    pub fn new(catalog: &'c Catalog) -> Self {
        LoopCanonizer {
            catalog,
            orbits: catalog
                .links
                .iter()
                .map(|l| (l.port_count() >= 2).then(|| PairOrbits::new(l)))
                .collect(),
        }
    }

    fn reversed(&self, t: u32, o: u32) -> u32 {
        self.orbits[t as usize]
            .as_ref()
            .map_or(o, |p| p.reversed(o as usize) as u32)
    }

    /// The necklace of a validated pure loop.
    fn necklace(&self, aim: &Aim) -> Result<Vec<Bead>, LoopError> {
        aim.validate_loops(self.catalog, 1)?;
        let walk = loop_walk(aim)?;
        let link_index = |name: &TypeName| -> u32 {
            self.catalog
                .links
                .iter()
                .position(|l| l.name == **name)
                .expect("validated") as u32
        };
        let joint_index = |name: &TypeName| -> u32 {
            self.catalog
                .joints
                .iter()
                .position(|j| j.name == **name)
                .expect("validated") as u32
        };
        walk.steps
            .iter()
            .map(|&(v, p_in, p_out, j)| {
                let t = link_index(&aim.link_types()[v]);
                let u = joint_index(&aim.joint_types()[j]);
                let orbits = self.orbits[t as usize]
                    .as_ref()
                    .expect("a link carrying two joints has two ports");
                Ok((t, orbits.orbit(p_in, p_out) as u32, u))
            })
            .collect()
    }

    /// The AIM of a necklace: link `v_i` at the least pair of its orbit, joint
    /// `e_i` from `v_i`'s exit port to `v_{i+1}`'s entry port.
    fn aim_of(&self, seq: &[Bead]) -> Aim {
        let n = seq.len();
        let pair = |i: usize| {
            let (t, o, _) = seq[i];
            self.orbits[t as usize]
                .as_ref()
                .expect("a loop link has two ports")
                .representative(o as usize)
        };
        let links: Vec<TypeName> = seq
            .iter()
            .map(|b| TypeName::from(self.catalog.links[b.0 as usize].name.as_str()))
            .collect();
        let joints: Vec<TypeName> = seq
            .iter()
            .map(|b| TypeName::from(self.catalog.joints[b.2 as usize].name.as_str()))
            .collect();
        let ends = (0..n)
            .map(|i| {
                let k = (i + 1) % n;
                let (a, b) = (End::new(i, pair(i).1), End::new(k, pair(k).0));
                if a.link < b.link {
                    [a, b]
                } else {
                    [b, a]
                }
            })
            .collect();
        Aim::from_checked_parts(links, joints, ends)
    }

    /// The canonical form of a pure loop (module docs): equal for two loops exactly
    /// when they are equivalent (Defs. 4.10, 4.12 on a cycle).
    pub fn canonical_form(&self, aim: &Aim) -> Result<Aim, LoopError> {
        let seq = self.necklace(aim)?;
        Ok(self.aim_of(&least_image(&seq, &|t, o| self.reversed(t, o))))
    }
}

/// [`LoopCanonizer::canonical_form`] with tables built for this one call.
///
/// ```
/// use modrob_aim::{Aim, Catalog, loops::loop_canonical_form};
/// let c = Catalog::thesis();
/// // Four prisms in a ring, each joined on ports 1 and 2 of one side face ...
/// let a = Aim::homogeneous(&[vec![2, 0, 0, 1], vec![1, 2, 0, 0], vec![0, 1, 2, 0], vec![0, 0, 1, 2]], "L", "R").unwrap();
/// // ... is the same loop as the one on ports 3 and 4, walked the other way.
/// let b = Aim::homogeneous(&[vec![3, 0, 0, 4], vec![4, 3, 0, 0], vec![0, 4, 3, 0], vec![0, 0, 4, 3]], "L", "R").unwrap();
/// assert_eq!(loop_canonical_form(&a, &c).unwrap(), loop_canonical_form(&b, &c).unwrap());
/// ```
pub fn loop_canonical_form(aim: &Aim, catalog: &Catalog) -> Result<Aim, LoopError> {
    LoopCanonizer::new(catalog).canonical_form(aim)
}

/// Counts of a loop enumeration.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoopCount {
    /// Distinct loops (Burnside's lemma over `D_n`).
    pub distinct: BigUint,
    /// Labelled loops, symmetry ignored: link and joint arrangements round a cycle
    /// from a marked position, times the ordered port pairs of every link.
    pub labelled: BigUint,
}

/// The pure loops of an inventory: every link and joint on one cycle.
pub struct LoopEnumeration<'c> {
    canon: LoopCanonizer<'c>,
    /// The links' catalog indices, sorted.
    links: Vec<u32>,
    /// The joints' catalog indices, sorted.
    joints: Vec<u32>,
}

/// The number of ways to give `content` (a count per type) to `cycles` — each a
/// length and a weight per type, the cycle taking `length` of one type and
/// contributing its weight — as a sum over every assignment.
fn assignments(cycles: &[(usize, Vec<u64>)], content: &[usize]) -> BigUint {
    let mut states: HashMap<Vec<usize>, BigUint> = HashMap::from([(content.to_vec(), One::one())]);
    for (len, weights) in cycles {
        let mut next: HashMap<Vec<usize>, BigUint> = HashMap::new();
        for (left, ways) in &states {
            for (t, &w) in weights.iter().enumerate() {
                if w == 0 || left[t] < *len {
                    continue;
                }
                let mut l = left.clone();
                l[t] -= len;
                *next.entry(l).or_default() += ways * BigUint::from(w);
            }
        }
        states = next;
    }
    states
        .into_iter()
        .filter(|(l, _)| l.iter().all(|&c| c == 0))
        .map(|(_, w)| w)
        .sum()
}

/// The distinct arrangements of a sorted multiset.
fn arrangements(sorted: &[u32]) -> Vec<Vec<u32>> {
    let mut out = vec![];
    let mut a = sorted.to_vec();
    loop {
        out.push(a.clone());
        // next permutation
        let Some(i) = (1..a.len()).rev().find(|&i| a[i - 1] < a[i]) else {
            return out;
        };
        let j = (i..a.len())
            .rev()
            .find(|&j| a[j] > a[i - 1])
            .expect("a[i] > a[i−1]");
        a.swap(i - 1, j);
        a[i..].reverse();
    }
}

impl<'c> LoopEnumeration<'c> {
    /// Prepares the enumeration of the pure loops of `links` and `joints` (type
    /// names of `catalog`; as many joints as links).
    pub fn new(
        catalog: &'c Catalog,
        links: &[String],
        joints: &[String],
        base: Option<&str>,
    ) -> Result<Self, LoopError> {
        if let Some(b) = base {
            return Err(LoopError::Base(b.to_string()));
        }
        for (what, names) in [("link", links), ("joint", joints)] {
            if let Some(i) = names.iter().position(|s| s.trim().is_empty()) {
                return Err(LoopError::EmptyName {
                    what,
                    position: i + 1,
                    count: names.len(),
                });
            }
        }
        if links.len() < 2 {
            return Err(LoopError::TooFew(links.len()));
        }
        if joints.len() != links.len() {
            return Err(LoopError::JointCount {
                links: links.len(),
                joints: joints.len(),
            });
        }
        if links.len() > MAX_LOOP_LINKS {
            return Err(LoopError::TooMany(links.len()));
        }
        let mut li = Vec::with_capacity(links.len());
        for name in links {
            let l = catalog.link(name.trim())?;
            if l.port_count() < 2 {
                return Err(LoopError::Ports(l.name.clone(), l.port_count()));
            }
            li.push(
                catalog
                    .links
                    .iter()
                    .position(|x| x.name == l.name)
                    .expect("found") as u32,
            );
        }
        let mut ji = Vec::with_capacity(joints.len());
        for name in joints {
            let j = catalog.joint(name.trim())?;
            if j.kind == JointKind::LimitedRevolute {
                if let Some(l) = li
                    .iter()
                    .map(|&t| &catalog.links[t as usize])
                    .find(|l| l.orientations > 1)
                {
                    return Err(LoopError::Keyed {
                        joint: j.name.clone(),
                        link: l.name.clone(),
                    });
                }
            }
            ji.push(
                catalog
                    .joints
                    .iter()
                    .position(|x| x.name == j.name)
                    .expect("found") as u32,
            );
        }
        li.sort_unstable();
        ji.sort_unstable();
        Ok(LoopEnumeration {
            canon: LoopCanonizer::new(catalog),
            links: li,
            joints: ji,
        })
    }

    /// The number of links (and joints) on the loop.
    pub fn len(&self) -> usize {
        self.links.len()
    }

    /// Never: a loop has two links at least.
    pub fn is_empty(&self) -> bool {
        self.links.is_empty()
    }

    fn orbits(&self, t: u32) -> &PairOrbits {
        self.canon.orbits[t as usize]
            .as_ref()
            .expect("checked: two ports")
    }

    /// The distinct types of `list` and how many of each.
    fn content(list: &[u32]) -> (Vec<u32>, Vec<usize>) {
        let mut types: Vec<u32> = list.to_vec();
        types.dedup();
        let counts = types
            .iter()
            .map(|t| list.iter().filter(|x| *x == t).count())
            .collect();
        (types, counts)
    }

    /// Counts by Burnside's lemma: the mean over `D_n` of the necklaces each
    /// element fixes. A turn by `k` has `gcd(n, k)` cycles of links (and of joints)
    /// of length `n / gcd`, each one bead repeated; a reflection has pairs of links
    /// `{i, k − i}` (the second bead the first reversed) and links on its axis
    /// (`2i ≡ k`, a self-reversed pair orbit), and likewise pairs and fixed joints
    /// (`2i ≡ k − 1`).
    pub fn count(&self) -> LoopCount {
        let n = self.len();
        let (ltypes, lcontent) = Self::content(&self.links);
        let (jtypes, jcontent) = Self::content(&self.joints);
        let all: Vec<u64> = ltypes
            .iter()
            .map(|&t| self.orbits(t).len() as u64)
            .collect();
        let fixed: Vec<u64> = ltypes
            .iter()
            .map(|&t| self.orbits(t).self_reversed() as u64)
            .collect();
        let ones = vec![1u64; jtypes.len()];
        let mut total = BigUint::zero();
        for k in 0..n {
            let g = gcd(n, k);
            let lc: Vec<(usize, Vec<u64>)> = (0..g).map(|_| (n / g, all.clone())).collect();
            let jc: Vec<(usize, Vec<u64>)> = (0..g).map(|_| (n / g, ones.clone())).collect();
            total += assignments(&lc, &lcontent) * assignments(&jc, &jcontent);
            // Reflection i → k − i.
            let (mut lc, mut jc) = (vec![], vec![]);
            for i in 0..n {
                let mirror = (k + n - i) % n;
                if mirror == i {
                    lc.push((1, fixed.clone()));
                } else if i < mirror {
                    lc.push((2, all.clone()));
                }
                let jm = (k + 2 * n - i - 1) % n;
                if jm == i {
                    jc.push((1, ones.clone()));
                } else if i < jm {
                    jc.push((2, ones.clone()));
                }
            }
            total += assignments(&lc, &lcontent) * assignments(&jc, &jcontent);
        }
        let distinct = total / BigUint::from(2 * n);
        let pairs: BigUint = self
            .links
            .iter()
            .map(|&t| {
                let p = self.canon.catalog.links[t as usize].port_count() as u64;
                BigUint::from(p * (p - 1))
            })
            .product();
        let labelled = BigUint::from(arrangements(&self.links).len())
            * BigUint::from(arrangements(&self.joints).len())
            * pairs;
        LoopCount { distinct, labelled }
    }

    /// Every distinct loop, as its canonical AIM, in the order of their necklaces.
    pub fn iter(&self) -> impl Iterator<Item = Aim> + '_ {
        let link_orders = arrangements(&self.links);
        let joint_orders = arrangements(&self.joints);
        let n = self.len();
        link_orders.into_iter().flat_map(move |lo| {
            let joint_orders = joint_orders.clone();
            joint_orders.into_iter().flat_map(move |jo| {
                let lo = lo.clone();
                let sizes: Vec<u32> = lo.iter().map(|&t| self.orbits(t).len() as u32).collect();
                let mut digits: Option<Vec<u32>> = Some(vec![0; n]);
                std::iter::from_fn(move || loop {
                    let d = digits.as_mut()?;
                    let seq: Vec<Bead> = (0..n).map(|i| (lo[i], d[i], jo[i])).collect();
                    // Advance the odometer (last digit fastest).
                    let mut i = n;
                    loop {
                        if i == 0 {
                            digits = None;
                            break;
                        }
                        i -= 1;
                        d[i] += 1;
                        if d[i] < sizes[i] {
                            break;
                        }
                        d[i] = 0;
                    }
                    if least_image(&seq, &|t, o| self.canon.reversed(t, o)) == seq {
                        return Some(self.canon.aim_of(&seq));
                    }
                })
            })
        })
    }
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    /// Labelled loops joined by the generators of the equivalence (a turn and a
    /// reflection of the loop, a rotation of one link), counted by union–find:
    /// nothing of the necklace code above is used.
    fn brute_force(c: &Catalog, links: &[&str], joints: &[&str]) -> usize {
        type State = Vec<(String, usize, usize, String)>;
        let n = links.len();
        let perms = |v: &[&str]| -> Vec<Vec<String>> {
            let mut s: Vec<&str> = v.to_vec();
            s.sort();
            let mut out: HashSet<Vec<String>> = HashSet::new();
            fn rec(left: &mut Vec<&str>, cur: &mut Vec<String>, out: &mut HashSet<Vec<String>>) {
                if left.is_empty() {
                    out.insert(cur.clone());
                    return;
                }
                for i in 0..left.len() {
                    let x = left.remove(i);
                    cur.push(x.to_string());
                    rec(left, cur, out);
                    cur.pop();
                    left.insert(i, x);
                }
            }
            rec(&mut s, &mut vec![], &mut out);
            out.into_iter().collect()
        };
        let mut states: Vec<State> = vec![vec![]];
        let lps = perms(links);
        let jps = perms(joints);
        let mut all = vec![];
        for lo in &lps {
            for jo in &jps {
                states.clear();
                states.push(vec![]);
                for i in 0..n {
                    let p = c.link(&lo[i]).unwrap().port_count();
                    let mut next = vec![];
                    for s in &states {
                        for a in 0..p {
                            for b in (0..p).filter(|&b| b != a) {
                                let mut t = s.clone();
                                t.push((lo[i].clone(), a, b, jo[i].clone()));
                                next.push(t);
                            }
                        }
                    }
                    states = next;
                }
                all.append(&mut states.clone());
            }
        }
        let index: HashMap<State, usize> = all
            .iter()
            .cloned()
            .enumerate()
            .map(|(i, s)| (s, i))
            .collect();
        let mut parent: Vec<usize> = (0..all.len()).collect();
        fn find(p: &mut [usize], mut x: usize) -> usize {
            while p[x] != x {
                p[x] = p[p[x]];
                x = p[x];
            }
            x
        }
        for (i, s) in all.iter().enumerate() {
            let mut images: Vec<State> = vec![];
            images.push((0..n).map(|k| s[(k + 1) % n].clone()).collect());
            images.push(
                (0..n)
                    .map(|k| {
                        let l = &s[(n - k) % n];
                        let j = &s[(2 * n - k - 1) % n];
                        (l.0.clone(), l.2, l.1, j.3.clone())
                    })
                    .collect(),
            );
            for k in 0..n {
                for r in c.link(&s[k].0).unwrap().rotation_group().rotations() {
                    let mut t = s.clone();
                    t[k].1 = r.ports.image(s[k].1);
                    t[k].2 = r.ports.image(s[k].2);
                    images.push(t);
                }
            }
            for t in images {
                let (a, b) = (find(&mut parent, i), find(&mut parent, index[&t]));
                parent[a] = b;
            }
        }
        (0..all.len())
            .filter(|&i| find(&mut parent, i) == i)
            .count()
    }

    fn check(links: &[&str], joints: &[&str]) {
        let c = Catalog::thesis();
        let e = LoopEnumeration::new(&c, &names(links), &names(joints), None).unwrap();
        let listed: Vec<Aim> = e.iter().collect();
        let count = e.count();
        assert_eq!(
            count.distinct,
            BigUint::from(listed.len()),
            "{links:?} {joints:?}"
        );
        let canon = LoopCanonizer::new(&c);
        let forms: HashSet<Aim> = listed
            .iter()
            .map(|a| canon.canonical_form(a).unwrap())
            .collect();
        assert_eq!(forms.len(), listed.len());
        for a in &listed {
            assert_eq!(
                &canon.canonical_form(a).unwrap(),
                a,
                "listed AIMs are canonical"
            );
        }
        assert_eq!(
            listed.len(),
            brute_force(&c, links, joints),
            "{links:?} {joints:?}"
        );
    }

    #[test]
    fn counts_agree_with_brute_force() {
        check(&["L", "L"], &["R", "R"]);
        check(&["B", "B"], &["R", "P"]);
        check(&["L", "B"], &["R", "P"]);
        check(&["B", "B", "B"], &["R", "R", "P"]);
        check(&["B", "B", "B"], &["R", "R", "R"]);
    }

    #[test]
    fn pair_orbits_of_the_prism() {
        let c = Catalog::thesis();
        let l = PairOrbits::new(c.link("L").unwrap());
        // Every orbit's size divides |R| = 8, and the orbits cover the 90 pairs.
        let mut sizes = vec![0usize; l.len()];
        for p in 0..10 {
            for q in (0..10).filter(|&q| q != p) {
                sizes[l.orbit(p, q)] += 1;
            }
        }
        assert_eq!(sizes.iter().sum::<usize>(), 90);
        assert!(sizes.iter().all(|s| 8 % s == 0));
        for o in 0..l.len() {
            assert_eq!(l.reversed(l.reversed(o)), o);
        }
    }

    #[test]
    fn canonical_form_is_invariant() {
        use modrob_groups::Perm;
        let c = Catalog::thesis();
        let canon = LoopCanonizer::new(&c);
        let e = LoopEnumeration::new(&c, &names(&["L", "L", "B"]), &names(&["R", "R", "P"]), None)
            .unwrap();
        let group_l = c.link("L").unwrap().rotation_group();
        for (k, a) in e.iter().enumerate().step_by(97) {
            // Relabel rows and columns, turn every link.
            let lp = Perm::from_images(vec![2, 0, 1]).unwrap();
            let jp = Perm::from_images(vec![1, 2, 0]).unwrap();
            let mut b = a.relabelled(&lp, &jp).unwrap();
            for i in 0..3 {
                if b.link_types()[i].as_ref() == "L" {
                    let r = &group_l.rotations()[(k + i) % group_l.order()];
                    b.rotate_link(i, r).unwrap();
                }
            }
            assert_eq!(canon.canonical_form(&b).unwrap(), a);
        }
    }

    #[test]
    fn bad_inventories_are_named() {
        let c = Catalog::thesis();
        let e = |l: &[&str], j: &[&str], b| {
            LoopEnumeration::new(&c, &names(l), &names(j), b)
                .err()
                .unwrap()
                .to_string()
        };
        assert!(e(&["L", "L"], &["R"], None).contains("2 joints, 1 given"));
        assert!(e(&["L"], &["R"], None).contains("two links at least"));
        assert!(e(&["L", "X"], &["R", "R"], None).contains("X"));
        assert!(e(&["L", "L"], &["R", "R"], Some("FB")).contains("no fixed base"));
        assert!(e(&["L", "L"], &["R", "Rl"], None).contains("keyed"));
        assert!(e(&["L", ""], &["R", "R"], None).contains("empty name"));
    }

    #[test]
    fn trees_are_not_loops() {
        let c = Catalog::thesis();
        let tree = Aim::homogeneous(&[vec![1], vec![2]], "L", "R").unwrap();
        assert!(matches!(
            loop_canonical_form(&tree, &c),
            Err(LoopError::NotALoop(_))
        ));
        // A loop of three with a branch: not pure.
        let branch = Aim::homogeneous(
            &[
                vec![1, 0, 2, 3],
                vec![2, 1, 0, 0],
                vec![0, 2, 1, 0],
                vec![0, 0, 0, 1],
            ],
            "L",
            "R",
        )
        .unwrap();
        let err = loop_canonical_form(&branch, &c).unwrap_err().to_string();
        assert!(err.contains("3 joints") || err.contains("carries"), "{err}");
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        /// Random labelled loops of prisms and cubes: any relabelling of rows and
        /// columns and any rotation of every link leaves the canonical form alone,
        /// and the canonical form is equivalent to the loop (its own form).
        #[test]
        fn canonical_forms_ignore_labels_and_rotations(
            n in 2usize..6,
            seed in proptest::prelude::any::<u64>(),
        ) {
            use modrob_groups::Perm;
            let c = Catalog::thesis();
            let canon = LoopCanonizer::new(&c);
            let mut x = seed;
            let mut next = |k: usize| {
                x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((x >> 33) as usize) % k
            };
            let types: Vec<&str> = (0..n).map(|_| if next(2) == 0 { "L" } else { "B" }).collect();
            let joints: Vec<&str> = (0..n).map(|_| ["R", "P", "H"][next(3)]).collect();
            let pairs: Vec<(usize, usize)> = types
                .iter()
                .map(|t| {
                    let p = c.link(t).unwrap().port_count();
                    let a = next(p);
                    (a, (a + 1 + next(p - 1)) % p)
                })
                .collect();
            let ends = (0..n)
                .map(|i| [End::new(i, pairs[i].1), End::new((i + 1) % n, pairs[(i + 1) % n].0)])
                .collect();
            let aim = Aim::new(types.clone(), joints.clone(), ends).unwrap();
            let form = canon.canonical_form(&aim).unwrap();
            proptest::prop_assert_eq!(&canon.canonical_form(&form).unwrap(), &form);
            let mut rows: Vec<usize> = (0..n).collect();
            let mut cols: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                rows.swap(i, next(i + 1));
                cols.swap(i, next(i + 1));
            }
            let mut b = aim
                .relabelled(&Perm::from_images(rows).unwrap(), &Perm::from_images(cols).unwrap())
                .unwrap();
            for i in 0..n {
                let g = c.link(&b.link_types()[i]).unwrap().rotation_group();
                b.rotate_link(i, &g.rotations()[next(g.order())]).unwrap();
            }
            proptest::prop_assert_eq!(canon.canonical_form(&b).unwrap(), form);
        }
    }
}

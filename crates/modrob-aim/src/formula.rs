//! Counts by formula, for the two tree shapes whose symmetry is known in advance:
//! serial chains by a transfer matrix ([`serial_count`]) and stars by Pólya's
//! theorem on the centre ([`star_count`]). Both give what [`Enumeration::count`]
//! gives for [`Topology::Serial`] and [`Topology::Star`], without building a
//! specialised tree, listing a tree's automorphism group or an AIM: exact, in memory
//! that depends on the number of module types and their multiplicities, not on the
//! number of modules.
//!
//! [`Enumeration::count`]: crate::enumerate::Enumeration::count

use crate::catalog::{Catalog, JointType};
use crate::enumerate::{
    checked_inventory, link_patterns, shapes, EnumerateError, Inventory, Topology,
};
use crate::patterns::{port_cycles, JointPattern, Labelling, PatternRequest};
use crate::rules::PatternRule;
use num_bigint::BigUint;
use num_traits::{One, Zero};
use std::collections::HashMap;

/// The most states a formula's recursion may hold: the remaining content
/// (`Π (multiplicity + 1)` over the module types), times the last link and joint
/// types for [`serial_count`]'s transfer matrix. One state per leaf count for a star
/// of one link and one joint type; 40 links of 40 different types would have 2⁴⁰.
pub const MAX_FORMULA_STATES: u64 = 2_000_000;

/// Distinct configurations of one topology counted by formula.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShapeCount {
    /// Distinct configurations (as [`EnumerationCount::distinct`] with the same
    /// topology).
    ///
    /// [`EnumerationCount::distinct`]: crate::enumerate::EnumerationCount::distinct
    pub distinct: BigUint,
    /// Configurations with symmetry ignored (Remark 3), summed over the distinct
    /// type assignments as [`EnumerationCount::brute_force`] is.
    ///
    /// [`EnumerationCount::brute_force`]: crate::enumerate::EnumerationCount::brute_force
    pub brute_force: BigUint,
    /// Per tree shape (level sequence, as the enumeration reports it) that has
    /// configurations: its distinct count.
    pub by_tree: Vec<(Vec<usize>, BigUint)>,
}

/// The distinct link and joint types of an inventory, in order of first
/// appearance, and how many of each it holds.
struct Types<'i> {
    links: Vec<&'i str>,
    joints: Vec<&'i str>,
    /// Per link type.
    link_counts: Vec<usize>,
    /// Per joint type.
    joint_counts: Vec<usize>,
}

impl<'i> Types<'i> {
    fn of(inv: &'i Inventory) -> Self {
        fn distinct(names: &[String]) -> (Vec<&str>, Vec<usize>) {
            let mut types: Vec<&str> = Vec::new();
            let mut counts = Vec::new();
            for n in names {
                match types.iter().position(|t| t == n) {
                    Some(i) => counts[i] += 1,
                    None => {
                        types.push(n);
                        counts.push(1);
                    }
                }
            }
            (types, counts)
        }
        let (links, link_counts) = distinct(&inv.links);
        let (joints, joint_counts) = distinct(&inv.joints);
        Types {
            links,
            joints,
            link_counts,
            joint_counts,
        }
    }
}

/// Per (link type, incident joint types): distinct patterns (rules applied), placements
/// allowed, and for two joints of one type the patterns fixed by exchanging them.
type Weights = (BigUint, BigUint, Option<BigUint>);

/// The number of distinct serial configurations of an inventory (RobotEnumerate,
/// 4.3, restricted to paths) by a transfer matrix over the per-link pattern counts,
/// without building a specialised tree or an AIM: exact, in memory that depends on
/// the number of module types and their multiplicities, not on the length of the
/// chain (one state for a chain of one link and one joint type).
///
/// A chain is a sequence `l_0 j_0 l_1 … j_{n−2} l_{n−1}` with the inventory's content;
/// a sequence's configurations number `Π_v w(l_v; j_{v−1}, j_v)`, the distinct
/// patterns of each link with its labelled joints (4.1, Step 5a). With a fixed base
/// (`l_0`, trees rooted there) no automorphism remains and the count is the sum over
/// sequences. A free chain's automorphism is the reversal η, so by Burnside's lemma
/// over `{e, η}` the count is `(Σ_all Π w + Σ_palindromes |Fix η|)/2`; in a palindrome
/// η swaps vertex `v` with `n−1−v` (all `w_v` patterns come back) and turns the middle
/// link of an odd chain over its two joints of one type (those of its patterns that
/// exchanging the joints maps to themselves).
pub fn serial_count(
    catalog: &Catalog,
    inventory: &Inventory,
    rules: &[Box<dyn PatternRule>],
    keyed_prismatic: bool,
) -> Result<ShapeCount, EnumerateError> {
    let inv = checked_inventory(catalog, inventory)?;
    let mount = inv.mounting_port(catalog)?;
    let fixed = inv.base.is_some();
    let n = inv.links.len() + usize::from(fixed);
    let levels = shapes(&Topology::Serial, n, fixed)?.remove(0);
    // type numbering: link types, then joint types; the base is its own type
    let types = Types::of(&inv);
    let (link_names, joint_names) = (&types.links, &types.joints);
    let (a, b) = (link_names.len(), joint_names.len());
    let content: Vec<usize> = types
        .link_counts
        .iter()
        .chain(&types.joint_counts)
        .copied()
        .collect();
    // the walk's states: remaining content × last link type × last joint type
    let states = content.iter().fold(BigUint::from(a * (b + 1)), |acc, &c| {
        acc * BigUint::from(c + 1)
    });
    if states > BigUint::from(MAX_FORMULA_STATES) {
        return Err(EnumerateError::TooLarge {
            what: format!(
                "states of the serial transfer matrix ({a} link and {b} joint types, each with its multiplicity)"
            ),
            size: format!("up to {states}"),
            limit: MAX_FORMULA_STATES,
            name: "MAX_FORMULA_STATES",
            hint: "fewer distinct module types".into(),
        });
    }
    const BASE: usize = usize::MAX;
    let mut cache: HashMap<(usize, Vec<usize>), Weights> = HashMap::new();
    let mut weights = |link: usize, joints: &[usize]| -> Result<Weights, EnumerateError> {
        if let Some(w) = cache.get(&(link, joints.to_vec())) {
            return Ok(w.clone());
        }
        let w = if joints.is_empty() {
            (BigUint::one(), BigUint::one(), None)
        } else {
            let lt = if link == BASE {
                catalog.link(inv.base.as_deref().unwrap_or_default())?
            } else {
                catalog.link(link_names[link])?
            };
            let js: Vec<&JointType> = joints
                .iter()
                .map(|&j| catalog.joint(joint_names[j]))
                .collect::<Result<_, _>>()?;
            let lp = link_patterns(
                lt,
                js,
                rules,
                mount.filter(|_| link == BASE),
                keyed_prismatic,
            )?;
            let swap_fixed = if joints.len() == 2 && joints[0] == joints[1] {
                let mut fixed = 0u64;
                for (i, p) in lp.patterns.iter().enumerate() {
                    let moved = JointPattern {
                        ports: vec![p.ports[1], p.ports[0]],
                        orientations: vec![p.orientations[1], p.orientations[0]],
                    };
                    match lp.index.get(&lp.request.canonical(&moved)) {
                        Some(&c) => fixed += u64::from(c == i),
                        None => {
                            return Err(EnumerateError::RuleNotInvariant(
                                "a rule (under exchanging a link's two joints)".into(),
                            ))
                        }
                    }
                }
                Some(BigUint::from(fixed))
            } else {
                None
            };
            (
                BigUint::from(lp.patterns.len()),
                lp.allowed.clone(),
                swap_fixed,
            )
        };
        cache.insert((link, joints.to_vec()), w.clone());
        Ok(w)
    };
    // State of the walk along the chain: remaining content, the type of the last
    // link placed and of the joint before it (NONE at the start). The value is
    // (Σ Π w, Σ Π allowed) over the prefixes, the last link's factor still open.
    const NONE: usize = usize::MAX;
    type State = (Vec<usize>, usize, usize);
    let mut ways: HashMap<State, (BigUint, BigUint)> = HashMap::new();
    let one = (BigUint::one(), BigUint::one());
    if fixed {
        ways.insert((content.clone(), BASE, NONE), one.clone());
    } else {
        for l in 0..a {
            let mut rem = content.clone();
            rem[l] -= 1;
            ways.insert((rem, l, NONE), one.clone());
        }
    }
    /// The joints of a link entered by joint `j`, after `before` (NONE at a chain's end).
    fn incident(before: usize, j: usize) -> Vec<usize> {
        if before == NONE {
            vec![j]
        } else {
            vec![before, j]
        }
    }
    /// One step of a walk: every state extended by a joint and a link, `take` of
    /// each type (1 along the chain, 2 for a palindrome's mirrored pairs), the
    /// brute-force factor of the link closed to the power `take`.
    fn extend(
        ways: &HashMap<State, (BigUint, BigUint)>,
        take: usize,
        (a, b): (usize, usize),
        weights: &mut impl FnMut(usize, &[usize]) -> Result<Weights, EnumerateError>,
    ) -> Result<HashMap<State, (BigUint, BigUint)>, EnumerateError> {
        let mut next: HashMap<State, (BigUint, BigUint)> = HashMap::new();
        for ((rem, last, before), (w, al)) in ways {
            for j in 0..b {
                if rem[a + j] < take {
                    continue;
                }
                let (wl, all, _) = weights(*last, &incident(*before, j))?;
                let all = num_traits::pow(all, take);
                for l in 0..a {
                    if rem[l] < take {
                        continue;
                    }
                    let mut r = rem.clone();
                    r[a + j] -= take;
                    r[l] -= take;
                    let e = next
                        .entry((r, l, j))
                        .or_insert_with(|| (BigUint::zero(), BigUint::zero()));
                    e.0 += w * &wl;
                    e.1 += al * &all;
                }
            }
        }
        Ok(next)
    }
    for _ in 1..n {
        ways = extend(&ways, 1, (a, b), &mut weights)?;
    }
    let mut total = (BigUint::zero(), BigUint::zero());
    for ((_, last, before), (w, al)) in &ways {
        let (wl, all, _) = weights(*last, &[*before])?;
        total.0 += w * wl;
        total.1 += al * all;
    }
    if fixed {
        return Ok(ShapeCount {
            by_tree: vec![(levels, total.0.clone())],
            distinct: total.0,
            brute_force: total.1,
        });
    }
    // Palindromes, walked from an end to the middle: each paired link and joint
    // takes two of its type. Values: (Σ |Fix η|, Σ Π allowed over the whole chain).
    let m = n / 2;
    let mut pal: HashMap<State, (BigUint, BigUint)> = HashMap::new();
    for l in 0..a {
        if content[l] >= 2 {
            let mut rem = content.clone();
            rem[l] -= 2;
            pal.insert((rem, l, NONE), one.clone());
        }
    }
    // place links 1..m−1 in pairs (and their joints 0..m−2)
    for _ in 1..m {
        pal = extend(&pal, 2, (a, b), &mut weights)?;
    }
    let mut fixed_sum = BigUint::zero();
    let mut pal_brute = BigUint::zero();
    for ((rem, last, before), (w, al)) in &pal {
        for j in 0..b {
            let joints = incident(*before, j);
            if n % 2 == 0 {
                // the middle joint, its own mirror, joins link m−1 to its mirror
                if rem[a + j] != 1 || rem.iter().enumerate().any(|(t, &c)| t != a + j && c != 0) {
                    continue;
                }
                let (wl, all, _) = weights(*last, &joints)?;
                fixed_sum += w * &wl;
                pal_brute += al * &all * &all;
            } else {
                // joints m−1 and m (one type) round the middle link m
                if rem[a + j] != 2 {
                    continue;
                }
                let (wl, all, _) = weights(*last, &joints)?;
                for l in 0..a {
                    if rem[l] != 1
                        || rem
                            .iter()
                            .enumerate()
                            .any(|(t, &c)| t != a + j && t != l && c != 0)
                    {
                        continue;
                    }
                    let (_, mid_all, mid_fixed) = weights(l, &[j, j])?;
                    let mid_fixed = mid_fixed.unwrap_or_else(BigUint::zero);
                    fixed_sum += w * &wl * mid_fixed;
                    pal_brute += al * &all * &all * mid_all;
                }
            }
        }
    }
    let two = BigUint::from(2u32);
    let distinct = (total.0 + fixed_sum) / &two;
    Ok(ShapeCount {
        by_tree: vec![(levels, distinct.clone())],
        distinct,
        brute_force: (total.1 + pal_brute) / &two,
    })
}

/// The number of distinct star configurations of an inventory (RobotEnumerate, 4.3,
/// restricted to [`Topology::Star`]) by Pólya's theorem on the centre, without
/// listing the star's automorphism group (`S_k` on `k` alike leaves, 3 628 800
/// elements for ten): exact, in memory independent of the number of leaves.
/// `None` when the formula does not apply — with rules (they cut the centre's
/// patterns to a set Pólya cannot count) or fewer than three vertices (no unique
/// centre) — and [`Enumeration::count`] must be used.
///
/// A star of `n ≥ 3` vertices has one centre, adjacent to every other vertex; each
/// leaf carries one joint. A configuration fixes the centre's link type `c` and then
/// colours each port of `c` empty or with a *leaf colour* `(j, t, p)`: a joint of type
/// `j` leading to a leaf of type `t` attached by its pattern `p`, one of the
/// `m(t, j)` distinct patterns of `t` with one joint `j` (Step 5a). Two are the same
/// robot when a rotation `g` of the centre maps one colouring onto the other (the
/// leaves of one colour are interchangeable: the tree's automorphisms permute them).
/// A colouring fixed by `g` is constant on each cycle of `g`, so by Burnside's lemma
/// the count for centre `c` is the coefficient, at the inventory's content
/// `Π_t x_t^{a_t} Π_j y_j^{b_j}`, of
///
/// `(1/|G|) Σ_{g ∈ G} Π_{cycles of length ℓ} (1 + Σ_{j,t} w_{j,t} x_t^ℓ y_j^ℓ)`
///
/// — the cycle index (Def. 3.11) with leaf colours as the figures of Thm. 3.12 —
/// where `w_{j,t} = m(t, j)`, times, for a keyed joint on a link with keyed
/// orientations (ORIENT, 4.1.3), the orientations `g^ℓ` fixes on the cycle (as
/// [`PatternRequest::orient_count`]). A fixed base is a leaf of content one (its one
/// attachment on its mounting port, Example 4.18) or the centre, whose rotations it
/// keeps for patterns of several joints as Step 5a does. The count with symmetry
/// ignored sums, over the distinct type assignments (the pairings of joints with
/// leaves), the centre's placements times every leaf's.
///
/// [`Enumeration::count`]: crate::enumerate::Enumeration::count
pub fn star_count(
    catalog: &Catalog,
    inventory: &Inventory,
    rules: &[Box<dyn PatternRule>],
    keyed_prismatic: bool,
) -> Result<Option<ShapeCount>, EnumerateError> {
    let inv = checked_inventory(catalog, inventory)?;
    let fixed = inv.base.is_some();
    let n = inv.links.len() + usize::from(fixed);
    if !rules.is_empty() || n < 3 {
        return Ok(None);
    }
    let mount = inv.mounting_port(catalog)?;
    // types: link types, then the base (one more leaf type); then joint types
    let types = Types::of(&inv);
    let (link_names, joint_names) = (&types.links, &types.joints);
    let (a, b) = (link_names.len(), joint_names.len());
    let base = a; // the base's leaf type, when there is a base
    let leaf_types = a + usize::from(fixed);
    let joints: Vec<&JointType> = inv
        .joints
        .iter()
        .map(|j| catalog.joint(j))
        .collect::<Result<_, _>>()?;
    let joint_types: Vec<&JointType> = joint_names
        .iter()
        .map(|j| catalog.joint(j))
        .collect::<Result<_, _>>()?;
    let mut link_content = types.link_counts.clone();
    link_content.resize(leaf_types, 0);
    let joint_content = types.joint_counts.clone();
    // per (joint type, leaf type): distinct patterns m and placements of the leaf
    let mut leaf = vec![vec![(0u64, BigUint::zero()); leaf_types]; b];
    for (j, jt) in joint_types.iter().enumerate() {
        for (t, row) in leaf[j].iter_mut().enumerate() {
            let (lt, port) = if t == base && fixed {
                (
                    catalog.link(inv.base.as_deref().unwrap_or_default())?,
                    mount,
                )
            } else {
                (catalog.link(link_names[t])?, None)
            };
            let lp = link_patterns(lt, vec![*jt], &[], port, keyed_prismatic)?;
            *row = (lp.patterns.len() as u64, lp.allowed);
        }
    }
    let mut states = BigUint::one();
    for &c in link_content.iter().chain(&joint_content) {
        states *= BigUint::from(c + 1);
    }
    if states > BigUint::from(MAX_FORMULA_STATES) {
        return Err(EnumerateError::TooLarge {
            what: format!(
                "states of the star's Pólya recursion ({a} link and {b} joint types, each with its multiplicity)"
            ),
            size: format!("up to {states}"),
            limit: MAX_FORMULA_STATES,
            name: "MAX_FORMULA_STATES",
            hint: "fewer distinct module types".into(),
        });
    }
    let levels = shapes(&Topology::Star, n, fixed)?;
    let mut by_tree: Vec<(Vec<usize>, BigUint)> = Vec::new();
    let mut distinct = BigUint::zero();
    let mut brute_force = BigUint::zero();
    let mut add = |shape: &[usize], (d, bf): (BigUint, BigUint)| {
        if bf.is_zero() {
            return;
        }
        distinct += &d;
        brute_force += bf;
        match by_tree.iter_mut().find(|(t, _)| t == shape) {
            Some((_, x)) => *x += d,
            None => by_tree.push((shape.to_vec(), d)),
        }
    };
    let star = Star {
        joints: &joints,
        joint_types: &joint_types,
        leaf: &leaf,
        keyed_prismatic,
    };
    // a link type at the centre: the other links (and the base) are the leaves
    let centre_shape = levels.last().cloned().unwrap_or_default();
    let leaf_shape = levels.first().cloned().unwrap_or_default();
    for (c, name) in link_names.iter().enumerate() {
        let mut content = link_content.clone();
        content[c] -= 1;
        if fixed {
            content[base] = 1;
        }
        let shape = if fixed { &leaf_shape } else { &centre_shape };
        add(
            shape,
            star.count(catalog.link(name)?, &content, &joint_content)?,
        );
    }
    if let (true, Some(bname)) = (fixed, &inv.base) {
        // the base at the centre, every link a leaf
        let content = link_content.clone();
        add(
            &centre_shape,
            star.count(catalog.link(bname)?, &content, &joint_content)?,
        );
    }
    Ok(Some(ShapeCount {
        distinct,
        brute_force,
        by_tree,
    }))
}

/// The leaf colours of a star, see [`star_count`].
struct Star<'a, 'c> {
    /// Every joint of the inventory (all of them sit on the centre).
    joints: &'a [&'c JointType],
    /// The distinct joint types, indexed as the joint content.
    joint_types: &'a [&'c JointType],
    /// `leaf[j][t]`: distinct patterns and placements of leaf type `t` on joint `j`.
    leaf: &'a [Vec<(u64, BigUint)>],
    keyed_prismatic: bool,
}

impl Star<'_, '_> {
    /// Distinct configurations and placements with `centre` at the centre and the
    /// leaves of `links` (count per leaf type) on the joints of `joints` (count per
    /// joint type); (0, 0) when the centre has too few ports.
    fn count(
        &self,
        centre: &crate::catalog::LinkType,
        links: &[usize],
        joints: &[usize],
    ) -> Result<(BigUint, BigUint), EnumerateError> {
        let zero = (BigUint::zero(), BigUint::zero());
        if self.joints.len() > centre.port_count() {
            return Ok(zero);
        }
        let request = PatternRequest::with_keyed_prismatic(
            centre,
            self.joints.to_vec(),
            Labelling::Labelled,
            self.keyed_prismatic,
        )
        .map_err(|e| EnumerateError::Pattern(e.to_string()))?;
        let orient = request.uses_orientations();
        let keyed: Vec<bool> = self
            .joint_types
            .iter()
            .map(|j| orient && j.kind.is_keyed(self.keyed_prismatic))
            .collect();
        let t_count = links.len();
        let start: Vec<usize> = links.iter().chain(joints).copied().collect();
        // Σ_g of the coefficient: each cycle (length, orientations g^ℓ fixes) in turn
        let rotations = centre.rotation_group();
        let group = if orient {
            rotations.orientation_group()
        } else {
            rotations.port_group()
        };
        let k = if orient { centre.orientations } else { 1 };
        let n = centre.port_count();
        let mut fixed_sum = BigUint::zero();
        for g in group.elements() {
            let mut ways: HashMap<Vec<usize>, BigUint> = HashMap::new();
            ways.insert(start.clone(), BigUint::one());
            for (len, orientations) in port_cycles(g, n, k) {
                let orientations = orientations as u64;
                let mut next: HashMap<Vec<usize>, BigUint> = HashMap::with_capacity(ways.len());
                for (rem, w) in &ways {
                    *next.entry(rem.clone()).or_insert_with(BigUint::zero) += w;
                    for (j, row) in self.leaf.iter().enumerate() {
                        if rem[t_count + j] < len {
                            continue;
                        }
                        let ways_here = if keyed[j] { orientations } else { 1 };
                        for (t, (m, _)) in row.iter().enumerate().take(t_count) {
                            let weight = m * ways_here;
                            if weight == 0 || rem[t] < len {
                                continue;
                            }
                            let mut r = rem.clone();
                            r[t] -= len;
                            r[t_count + j] -= len;
                            *next.entry(r).or_insert_with(BigUint::zero) +=
                                w * BigUint::from(weight);
                        }
                    }
                }
                ways = next;
            }
            if let Some(w) = ways.get(&vec![0; start.len()]) {
                fixed_sum += w;
            }
        }
        let distinct = fixed_sum / BigUint::from(group.order());
        // symmetry ignored: the centre's placements times Σ over the pairings of
        // joints with leaves (each pair class taken N times) of Π placements^N
        let mut ways: HashMap<Vec<usize>, BigUint> = HashMap::new();
        ways.insert(start.clone(), BigUint::one());
        for (j, row) in self.leaf.iter().enumerate() {
            for (t, (_, placements)) in row.iter().enumerate().take(t_count) {
                let mut next: HashMap<Vec<usize>, BigUint> = HashMap::with_capacity(ways.len());
                for (rem, w) in &ways {
                    let mut r = rem.clone();
                    let mut factor = BigUint::one();
                    loop {
                        *next.entry(r.clone()).or_insert_with(BigUint::zero) += w * &factor;
                        if r[t] == 0 || r[t_count + j] == 0 {
                            break;
                        }
                        r[t] -= 1;
                        r[t_count + j] -= 1;
                        factor *= placements;
                    }
                }
                ways = next;
            }
        }
        let pairings = ways
            .get(&vec![0; start.len()])
            .cloned()
            .unwrap_or_else(BigUint::zero);
        Ok((distinct, request.placement_count() * pairings))
    }
}

//! Canonical forms and equivalence of tree-structured assembly configurations
//! (Defs. 4.10, 4.12; architecture choice 2).
//!
//! Two AIMs are equivalent (Def. 4.12) when an isomorphism of their specialised
//! kinematic graphs (Def. 3.18: links to links of the same type, joints to joints of
//! the same type) and a symmetric rotation of every link (Def. 4.9, with keyed
//! orientations following the rotation's action on ORIENT, 4.1.3) turn one into the
//! other. Instead of searching isomorphisms pair by pair, [`Aim::canonical_form`]
//! computes one representative of the equivalence class, so equivalence is equality.
//!
//! The representative comes from AHU-style tree codes:
//!
//! 1. Root the tree at the fixed base when there is exactly one link of a fixed
//!    type (a fixed-base robot, 4.3), else at its centre. A bicentral tree is rooted
//!    at its central joint: each centre's code treats the other as its parent, and
//!    the centre with the smaller code becomes `v1` (equal codes mean a symmetry
//!    swaps the halves, and either gives the same result).
//! 2. From the leaves up, give every link a code: its type and the least, over its
//!    rotation group, of the port-ordered list of `(rotated port, rotated
//!    orientation, what is attached)`, where what is attached is "the parent, by a
//!    joint of type t" or "a child of rank r, by a joint of type t". The codes of one
//!    height are sorted and numbered (ranks above those of every lower height), so a
//!    rank depends only on the equivalence class of the subtree below the link.
//! 3. Relabel: the root is `v1`; then depth first, children in the order of the
//!    ports they hang from in their parent's least list; the joint to link `v_{i+1}`
//!    is `e_i`. Every link is turned by a rotation attaining its least list.
//!
//! The result is equivalent to the input (it was obtained by relabelling and
//! rotations) and depends only on the equivalence class, since every choice above
//! is made by a comparison of invariants. Each link costs `|R| · |PORT|` steps (its
//! joints are bucketed by rotated port, and a rotation is abandoned as soon as it
//! falls behind the best), plus the sorting of each height's codes: linear in the
//! number of links for bounded degree, up to that sort. For many AIMs over one
//! catalog, build a [`Canonizer`] once.
//!
//! ```
//! use modrob_aim::{Aim, Catalog};
//! let catalog = Catalog::thesis();
//! // Example 4.7: A(G_a) of (4.6) and A(G_d) of (4.7) are equivalent ...
//! let a = Aim::homogeneous(&[vec![10, 5, 1], vec![0, 2, 0], vec![9, 0, 0], vec![0, 0, 4]], "L", "R").unwrap();
//! let d = Aim::homogeneous(&[vec![10, 1, 5], vec![0, 4, 0], vec![9, 0, 0], vec![0, 0, 2]], "L", "R").unwrap();
//! assert!(a.is_equivalent(&d, &catalog).unwrap());
//! assert_eq!(a.canonical_form(&catalog).unwrap(), d.canonical_form(&catalog).unwrap());
//! // ... but moving e3 on v1 from port 1 to port 2, which no rotation undoes, is not.
//! let e = Aim::homogeneous(&[vec![10, 5, 2], vec![0, 2, 0], vec![9, 0, 0], vec![0, 0, 4]], "L", "R").unwrap();
//! assert!(!a.is_equivalent(&e, &catalog).unwrap());
//! ```

use crate::aim::{Aim, End, Entry};
use crate::catalog::{Catalog, SymmetrySource};
use crate::error::AimError;

/// The symmetric rotations of one link type as flat tables: port images and
/// orientation images (point `p·k + s`).
struct Rotations {
    ports: Vec<Vec<u32>>,
    orientations: Vec<Vec<u32>>,
    k: usize,
    /// For every port `p`: the least port of its orbit.
    orbit_min: Vec<usize>,
    /// For every port `p`: the rotations taking `p` to `orbit_min[p]`.
    to_min: Vec<Vec<usize>>,
}

impl Rotations {
    /// The image of `entry` under rotation `g`.
    #[inline]
    fn apply(&self, g: usize, e: Entry) -> Entry {
        let q = self.ports[g][e.port] as usize;
        Entry {
            port: q,
            orientation: e
                .orientation
                .map(|s| self.orientations[g][e.port * self.k + s] as usize - q * self.k),
        }
    }
}

/// One item of a link's code: rotated port, rotated orientation (0 = none, else
/// `s + 1`), 0 for the parent or 1 for a child, joint type, child rank.
type Item = [u32; 5];

/// Canonical forms (Defs. 4.10, 4.12) of AIMs over one catalog: the rotation tables
/// of every link type, built once.
pub struct Canonizer<'c> {
    catalog: &'c Catalog,
    tables: Vec<Rotations>,
}

impl<'c> Canonizer<'c> {
    /// Prepares the rotation tables of every link type of `catalog`.
    pub fn new(catalog: &'c Catalog) -> Self {
        let tables = catalog
            .links
            .iter()
            .map(|l| {
                let g = l.rotation_group();
                let rs = g.rotations();
                let ports: Vec<Vec<u32>> = rs.iter().map(|r| r.ports.images().to_vec()).collect();
                let n = l.port_count();
                let orbit_min: Vec<usize> = (0..n)
                    .map(|p| ports.iter().map(|g| g[p] as usize).min().unwrap_or(p))
                    .collect();
                let to_min = (0..n)
                    .map(|p| {
                        (0..ports.len())
                            .filter(|&g| ports[g][p] as usize == orbit_min[p])
                            .collect()
                    })
                    .collect();
                Rotations {
                    ports,
                    orientations: rs
                        .iter()
                        .map(|r| r.orientations.images().to_vec())
                        .collect(),
                    k: g.orientations_per_port(),
                    orbit_min,
                    to_min,
                }
            })
            .collect();
        Canonizer { catalog, tables }
    }

    /// The canonical form of `aim` (module docs); validates it against the catalog
    /// first.
    pub fn canonical_form(&self, aim: &Aim) -> Result<Aim, AimError> {
        let (link_type, joint_type) = aim.validate_indexed(self.catalog)?;
        let work = Work::new(self, aim, link_type, joint_type);
        let (roots, bicentral) = work.roots(self.catalog);
        if roots.is_empty() {
            return Err(AimError::Empty);
        }
        work.canonical(&roots, bicentral)
    }

    /// Equivalence (Defs. 4.10, 4.12): whether the canonical forms are equal.
    pub fn equivalent(&self, a: &Aim, b: &Aim) -> Result<bool, AimError> {
        if a.link_count() != b.link_count() || a.joint_count() != b.joint_count() {
            a.validate(self.catalog)?;
            b.validate(self.catalog)?;
            return Ok(false);
        }
        Ok(self.canonical_form(a)? == self.canonical_form(b)?)
    }
}

/// The data of one AIM while its canonical form is computed.
struct Work<'a> {
    aim: &'a Aim,
    tables: &'a [Rotations],
    link_type: Vec<usize>,
    joint_type: Vec<usize>,
    /// Neighbours of link `v`: `adjacency[offset[v]..offset[v + 1]]`, each
    /// (joint, other link, entry on `v`).
    offset: Vec<usize>,
    adjacency: Vec<(usize, usize, Entry)>,
}

impl<'a> Work<'a> {
    /// `link_type` and `joint_type`: the catalog indices of the types, from
    /// [`Aim::validate_indexed`].
    fn new(
        c: &'a Canonizer<'_>,
        aim: &'a Aim,
        link_type: Vec<usize>,
        joint_type: Vec<usize>,
    ) -> Self {
        let m = aim.link_count();
        let mut offset = vec![0usize; m + 1];
        for pair in aim.all_ends() {
            offset[pair[0].link + 1] += 1;
            offset[pair[1].link + 1] += 1;
        }
        for v in 0..m {
            offset[v + 1] += offset[v];
        }
        let mut fill = offset.clone();
        let mut adjacency = vec![
            (
                0,
                0,
                Entry {
                    port: 0,
                    orientation: None
                }
            );
            offset[m]
        ];
        for (j, pair) in aim.all_ends().iter().enumerate() {
            for (a, b) in [(pair[0], pair[1]), (pair[1], pair[0])] {
                adjacency[fill[a.link]] = (j, b.link, a.entry);
                fill[a.link] += 1;
            }
        }
        Work {
            aim,
            tables: &c.tables,
            link_type,
            joint_type,
            offset,
            adjacency,
        }
    }

    fn neighbours(&self, v: usize) -> &[(usize, usize, Entry)] {
        &self.adjacency[self.offset[v]..self.offset[v + 1]]
    }

    fn table(&self, v: usize) -> &Rotations {
        &self.tables[self.link_type[v]]
    }

    /// The roots: the fixed base if there is exactly one, else the centre, or the
    /// two centres of a bicentral tree (then `true`).
    fn roots(&self, catalog: &Catalog) -> (Vec<usize>, bool) {
        let m = self.link_type.len();
        let mut fixed =
            (0..m).filter(|&v| catalog.links[self.link_type[v]].symmetry == SymmetrySource::Fixed);
        if let (Some(f), None) = (fixed.next(), fixed.next()) {
            return (vec![f], false);
        }
        if m <= 2 {
            return ((0..m).collect(), m == 2);
        }
        let mut degree: Vec<usize> = (0..m).map(|v| self.neighbours(v).len()).collect();
        let mut layer: Vec<usize> = (0..m).filter(|&v| degree[v] <= 1).collect();
        let mut gone = vec![false; m];
        let mut remaining = m;
        while remaining > 2 && !layer.is_empty() {
            remaining -= layer.len();
            for &v in &layer {
                gone[v] = true;
            }
            let mut next = Vec::with_capacity(layer.len());
            for &v in &layer {
                for &(_, w, _) in self.neighbours(v) {
                    if !gone[w] {
                        degree[w] -= 1;
                        if degree[w] == 1 {
                            next.push(w);
                        }
                    }
                }
            }
            layer = next;
        }
        let two = layer.len() == 2;
        (layer, two)
    }

    /// Steps 2 and 3 from `roots` (one root, or the two centres of a bicentral tree,
    /// each the other's parent).
    fn canonical(&self, roots: &[usize], bicentral: bool) -> Result<Aim, AimError> {
        let m = self.link_type.len();
        let mut parent = vec![usize::MAX; m];
        let mut order: Vec<usize> = Vec::with_capacity(m);
        if bicentral {
            parent[roots[0]] = roots[1];
            parent[roots[1]] = roots[0];
        } else {
            parent[roots[0]] = roots[0];
        }
        order.extend_from_slice(roots);
        let mut head = 0;
        while head < order.len() {
            let v = order[head];
            head += 1;
            for &(_, w, _) in self.neighbours(v) {
                if parent[w] == usize::MAX {
                    parent[w] = v;
                    order.push(w);
                }
            }
        }
        let mut height = vec![0usize; m];
        for &v in order.iter().rev() {
            let p = parent[v];
            if p != v && !(bicentral && roots.contains(&v)) {
                height[p] = height[p].max(height[v] + 1);
            }
        }
        let max_h = roots.iter().map(|&r| height[r]).max().unwrap_or(0);
        let mut level_start = vec![0usize; max_h + 2];
        for &v in &order {
            level_start[height[v] + 1] += 1;
        }
        for h in 0..=max_h {
            level_start[h + 1] += level_start[h];
        }
        let mut by_height = vec![0usize; m];
        let mut fill = level_start.clone();
        for &v in &order {
            by_height[fill[height[v]]] = v;
            fill[height[v]] += 1;
        }

        let mut rank = vec![0u32; m];
        let mut best_rotation = vec![0usize; m];
        // Every link's least list, stored flat: codes[code_at[v]..][..degree].
        let mut codes: Vec<Item> = Vec::with_capacity(self.adjacency.len());
        let mut code_at = vec![0usize; m];
        let max_degree = (0..m).map(|v| self.offset[v + 1] - self.offset[v]).max();
        let max_degree = max_degree.unwrap_or(0);
        let mut by_port: Vec<(u32, u32)> = Vec::with_capacity(max_degree);
        let mut current: Vec<Item> = Vec::with_capacity(max_degree);
        let most_rotations = self.tables.iter().map(|t| t.ports.len()).max();
        let mut candidates: Vec<usize> =
            Vec::with_capacity(max_degree * most_rotations.unwrap_or(1));
        let mut sorted: Vec<usize> = Vec::with_capacity(m);
        let mut next_rank = 0u32;
        for h in 0..=max_h {
            let level = &by_height[level_start[h]..level_start[h + 1]];
            for &v in level {
                let rot = self.table(v);
                let nb = self.neighbours(v);
                let start = codes.len();
                code_at[v] = start;
                let item = |g: usize, i: usize| -> Item {
                    let (j, w, e) = nb[i];
                    let r = rot.apply(g, e);
                    let o = r.orientation.map_or(0, |s| s as u32 + 1);
                    if w == parent[v] && parent[v] != v {
                        [r.port as u32, o, 0, self.joint_type[j] as u32, 0]
                    } else {
                        [r.port as u32, o, 1, self.joint_type[j] as u32, rank[w]]
                    }
                };
                // Only rotations that bring some joint to the least port any joint
                // can reach can attain the least list: its first item is there.
                let reach = nb
                    .iter()
                    .map(|&(_, _, e)| rot.orbit_min[e.port])
                    .min()
                    .unwrap_or(0);
                candidates.clear();
                for &(_, _, e) in nb {
                    if rot.orbit_min[e.port] == reach {
                        candidates.extend_from_slice(&rot.to_min[e.port]);
                    }
                }
                if candidates.is_empty() {
                    candidates.push(0);
                }
                let mut best_g = candidates[0];
                for (ci, &g) in candidates.iter().enumerate() {
                    // The joints in the order of their ports after rotation g.
                    by_port.clear();
                    by_port.extend(
                        nb.iter()
                            .enumerate()
                            .map(|(i, &(_, _, e))| (rot.ports[g][e.port], i as u32)),
                    );
                    by_port.sort_unstable();
                    current.clear();
                    // The first candidate is the best so far.
                    let mut state = if ci == 0 {
                        std::cmp::Ordering::Less
                    } else {
                        std::cmp::Ordering::Equal
                    };
                    for &(_, i) in &by_port {
                        let it = item(g, i as usize);
                        if state == std::cmp::Ordering::Equal {
                            state = it.cmp(&codes[start + current.len()]);
                            if state == std::cmp::Ordering::Greater {
                                break;
                            }
                        }
                        current.push(it);
                    }
                    if state == std::cmp::Ordering::Less {
                        codes.truncate(start);
                        codes.extend_from_slice(&current);
                        best_g = g;
                    }
                }
                best_rotation[v] = best_g;
            }
            // Rank this height's codes: by type, then least list.
            sorted.clear();
            sorted.extend_from_slice(level);
            let key = |v: usize| {
                let d = self.offset[v + 1] - self.offset[v];
                (self.link_type[v], &codes[code_at[v]..code_at[v] + d])
            };
            sorted.sort_unstable_by(|&a, &b| key(a).cmp(&key(b)));
            for (i, &v) in sorted.iter().enumerate() {
                if i > 0 && key(sorted[i - 1]) != key(v) {
                    next_rank += 1;
                }
                rank[v] = next_rank;
            }
            next_rank += 1;
        }
        let root = if bicentral && rank[roots[1]] < rank[roots[0]] {
            roots[1]
        } else {
            roots[0]
        };
        self.relabel(root, &best_rotation)
    }

    /// Step 3: depth-first relabelling with the chosen rotations.
    fn relabel(&self, root: usize, rotation: &[usize]) -> Result<Aim, AimError> {
        let (m, n) = (self.link_type.len(), self.joint_type.len());
        let mut links = Vec::with_capacity(m);
        let mut joints = Vec::with_capacity(n);
        let mut ends: Vec<[End; 2]> = Vec::with_capacity(n);
        // (link, joint to its parent, the parent's rotated end of that joint)
        let mut stack: Vec<(usize, usize, End)> = Vec::with_capacity(m);
        stack.push((root, usize::MAX, End::new(0, 0)));
        let mut children: Vec<(Entry, usize, usize)> = Vec::with_capacity(m);
        while let Some((v, j_up, parent_end)) = stack.pop() {
            let id = links.len();
            links.push(self.aim.link_types()[v].clone());
            let rot = self.table(v);
            children.clear();
            for &(j, w, e) in self.neighbours(v) {
                let r = rot.apply(rotation[v], e);
                if j == j_up {
                    joints.push(self.aim.joint_types()[j].clone());
                    ends.push([parent_end, End { link: id, entry: r }]);
                } else {
                    children.push((r, j, w));
                }
            }
            children.sort_unstable_by_key(|c| c.0);
            for &(r, j, w) in children.iter().rev() {
                stack.push((w, j, End { link: id, entry: r }));
            }
        }
        // Every joint's parent end is on a lower row (depth-first numbering), the
        // names and the tree are the input's: the shape `Aim::new` checks holds.
        Ok(Aim::from_checked_parts(links, joints, ends))
    }
}

impl Aim {
    /// The canonical form of this tree-structured AIM or eAIM under Defs. 4.10/4.12
    /// (module docs): an AIM equivalent to this one, equal for any two equivalent
    /// AIMs and different for inequivalent ones. Validates against `catalog` first.
    /// For many AIMs, [`Canonizer`] saves rebuilding the rotation tables.
    pub fn canonical_form(&self, catalog: &Catalog) -> Result<Aim, AimError> {
        Canonizer::new(catalog).canonical_form(self)
    }

    /// Equivalence of AIMs (Def. 4.10) and eAIMs (Def. 4.12): whether the canonical
    /// forms are equal. Both are validated against `catalog`.
    pub fn is_equivalent(&self, other: &Aim, catalog: &Catalog) -> Result<bool, AimError> {
        Canonizer::new(catalog).equivalent(self, other)
    }
}

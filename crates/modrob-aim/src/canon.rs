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
//!    type (a fixed-base robot, 4.3), else at its centre; a bicentral tree is rooted
//!    at each centre in turn and the smaller result kept.
//! 2. From the leaves up, give every link a code: its type and the least, over its
//!    rotation group, of the sorted list of `(rotated port, rotated orientation,
//!    what is attached)`, where what is attached is "the parent, by a joint of type
//!    t" or "a child of rank r, by a joint of type t". The codes of one height are
//!    sorted and numbered (ranks above those of every lower height), so a rank
//!    depends only on the equivalence class of the subtree below the link.
//! 3. Relabel: the root is `v1`; then depth first, children in the order of the
//!    ports they hang from in their parent's least list; the joint to link `v_{i+1}`
//!    is `e_i`. Every link is turned by a rotation attaining its least list.
//!
//! The result is equivalent to the input (it was obtained by relabelling and
//! rotations) and depends only on the equivalence class, since every choice above
//! is made by a comparison of invariants. Each link costs `|R|` sorts of its joint
//! list, so the whole is `O(Σ |R_i| · d_i log d_i)`, linear in the number of links
//! for bounded degree.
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

/// What is fixed for one AIM while candidate roots are tried.
struct Prepared<'a> {
    aim: &'a Aim,
    link_type: Vec<usize>,
    joint_type: Vec<u32>,
    /// The rotation tables of the link types in use, and each link's slot in it.
    rotations: Vec<Rotations>,
    slot: Vec<usize>,
    /// For every link: (joint, other link, entry on this link).
    adjacency: Vec<Vec<(usize, usize, Entry)>>,
}

impl<'a> Prepared<'a> {
    fn new(aim: &'a Aim, catalog: &Catalog) -> Result<Self, AimError> {
        aim.validate(catalog)?;
        let index_of_link = |name: &str| catalog.links.iter().position(|l| l.name == name);
        let link_type: Vec<usize> = aim
            .link_types()
            .iter()
            .map(|t| index_of_link(t).unwrap_or(0))
            .collect();
        let joint_type: Vec<u32> = aim
            .joint_types()
            .iter()
            .map(|t| {
                catalog
                    .joints
                    .iter()
                    .position(|j| j.name == *t)
                    .unwrap_or(0) as u32
            })
            .collect();
        let mut rotations: Vec<Rotations> = Vec::new();
        let mut slot_of_type: Vec<Option<usize>> = vec![None; catalog.links.len()];
        let mut slot = Vec::with_capacity(link_type.len());
        for &t in &link_type {
            let s = match slot_of_type[t] {
                Some(s) => s,
                None => {
                    let g = catalog.links[t].rotation_group();
                    let rs = g.rotations();
                    rotations.push(Rotations {
                        ports: rs.iter().map(|r| r.ports.images().to_vec()).collect(),
                        orientations: rs
                            .iter()
                            .map(|r| r.orientations.images().to_vec())
                            .collect(),
                        k: g.orientations_per_port(),
                    });
                    slot_of_type[t] = Some(rotations.len() - 1);
                    rotations.len() - 1
                }
            };
            slot.push(s);
        }
        let mut adjacency = vec![Vec::new(); aim.link_count()];
        for (j, pair) in aim.all_ends().iter().enumerate() {
            adjacency[pair[0].link].push((j, pair[1].link, pair[0].entry));
            adjacency[pair[1].link].push((j, pair[0].link, pair[1].entry));
        }
        Ok(Prepared {
            aim,
            link_type,
            joint_type,
            rotations,
            slot,
            adjacency,
        })
    }

    fn rotations_of(&self, v: usize) -> &Rotations {
        &self.rotations[self.slot[v]]
    }

    /// The roots to try: the fixed base if there is exactly one, else the centre(s).
    fn roots(&self, catalog: &Catalog) -> Vec<usize> {
        let fixed: Vec<usize> = (0..self.link_type.len())
            .filter(|&v| catalog.links[self.link_type[v]].symmetry == SymmetrySource::Fixed)
            .collect();
        if fixed.len() == 1 {
            return fixed;
        }
        let m = self.adjacency.len();
        if m <= 2 {
            return (0..m).collect();
        }
        let mut degree: Vec<usize> = self.adjacency.iter().map(Vec::len).collect();
        let mut layer: Vec<usize> = (0..m).filter(|&v| degree[v] <= 1).collect();
        let mut remaining = m;
        while remaining > 2 {
            remaining -= layer.len();
            let mut next = Vec::new();
            for &v in &layer {
                for &(_, w, _) in &self.adjacency[v] {
                    degree[w] -= 1;
                    if degree[w] == 1 {
                        next.push(w);
                    }
                }
            }
            layer = next;
        }
        layer
    }

    /// The canonical AIM when rooted at `root`, with its comparison key.
    fn rooted(&self, root: usize) -> Result<(Vec<u64>, Aim), AimError> {
        let m = self.adjacency.len();
        // BFS order, parents.
        let mut parent = vec![usize::MAX; m];
        let mut order = Vec::with_capacity(m);
        parent[root] = root;
        order.push(root);
        let mut head = 0;
        while head < order.len() {
            let v = order[head];
            head += 1;
            for &(_, w, _) in &self.adjacency[v] {
                if parent[w] == usize::MAX {
                    parent[w] = v;
                    order.push(w);
                }
            }
        }
        let mut height = vec![0usize; m];
        for &v in order.iter().rev() {
            if v != root {
                let p = parent[v];
                height[p] = height[p].max(height[v] + 1);
            }
        }
        let max_h = height[root];
        let mut by_height: Vec<Vec<usize>> = vec![Vec::new(); max_h + 1];
        for &v in &order {
            by_height[height[v]].push(v);
        }
        let mut rank = vec![0u32; m];
        let mut best_rotation = vec![0usize; m];
        let mut next_rank = 0u32;
        let mut items: Vec<Item> = Vec::new();
        let mut scratch: Vec<Item> = Vec::new();
        for level in &by_height {
            let mut keys: Vec<(u32, Vec<Item>, usize)> = Vec::with_capacity(level.len());
            for &v in level {
                let rot = self.rotations_of(v);
                let mut best: Vec<Item> = Vec::new();
                let mut best_g = 0;
                for g in 0..rot.ports.len() {
                    items.clear();
                    for &(j, w, e) in &self.adjacency[v] {
                        let r = rot.apply(g, e);
                        let o = r.orientation.map_or(0, |s| s as u32 + 1);
                        let jt = self.joint_type[j];
                        items.push(if w == parent[v] && v != root {
                            [r.port as u32, o, 0, jt, 0]
                        } else {
                            [r.port as u32, o, 1, jt, rank[w]]
                        });
                    }
                    items.sort_unstable();
                    if g == 0 || items < best {
                        std::mem::swap(&mut items, &mut scratch);
                        best.clear();
                        best.extend_from_slice(&scratch);
                        best_g = g;
                    }
                }
                best_rotation[v] = best_g;
                keys.push((self.link_type[v] as u32, best, v));
            }
            keys.sort_unstable();
            for (i, (t, list, v)) in keys.iter().enumerate() {
                if i > 0 && (keys[i - 1].0, &keys[i - 1].1) != (*t, list) {
                    next_rank += 1;
                }
                rank[*v] = next_rank;
            }
            next_rank += 1;
        }
        self.relabel(root, &parent, &best_rotation)
    }

    /// Step 3: depth-first relabelling with the chosen rotations; returns the
    /// canonical AIM and a key that orders candidates (types, then every joint's type
    /// and ends).
    fn relabel(
        &self,
        root: usize,
        parent: &[usize],
        rotation: &[usize],
    ) -> Result<(Vec<u64>, Aim), AimError> {
        let (m, n) = (self.adjacency.len(), self.joint_type.len());
        let mut links = Vec::with_capacity(m);
        let mut joints = Vec::with_capacity(n);
        let mut ends: Vec<[End; 2]> = Vec::with_capacity(n);
        let mut key: Vec<u64> = Vec::with_capacity(m + 7 * n);
        let mut joint_keys: Vec<u64> = Vec::with_capacity(n);
        // (link, joint to its parent, the parent's rotated end of that joint)
        let mut stack: Vec<(usize, usize, End)> = vec![(root, 0, End::new(0, 0))];
        let mut children: Vec<(Entry, usize, usize)> = Vec::new();
        while let Some((v, j_up, parent_end)) = stack.pop() {
            let id = links.len();
            links.push(self.aim.link_types()[v].clone());
            key.push(self.link_type[v] as u64);
            let rot = self.rotations_of(v);
            children.clear();
            for &(j, w, e) in &self.adjacency[v] {
                let r = rot.apply(rotation[v], e);
                if v != root && w == parent[v] {
                    joints.push(self.aim.joint_types()[j_up].clone());
                    joint_keys.push(u64::from(self.joint_type[j_up]));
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
        for (pair, t) in ends.iter().zip(joint_keys) {
            key.push(t);
            for e in pair {
                key.push(e.link as u64);
                key.push(e.entry.port as u64);
                key.push(e.entry.orientation.map_or(0, |s| s as u64 + 1));
            }
        }
        Ok((key, Aim::new(links, joints, ends)?))
    }
}

impl Aim {
    /// The canonical form of this tree-structured AIM or eAIM under Defs. 4.10/4.12
    /// (module docs): an AIM equivalent to this one, equal for any two equivalent
    /// AIMs and different for inequivalent ones. Validates against `catalog` first.
    pub fn canonical_form(&self, catalog: &Catalog) -> Result<Aim, AimError> {
        let prepared = Prepared::new(self, catalog)?;
        let mut best: Option<(Vec<u64>, Aim)> = None;
        for root in prepared.roots(catalog) {
            let candidate = prepared.rooted(root)?;
            if best.as_ref().map_or(true, |b| candidate.0 < b.0) {
                best = Some(candidate);
            }
        }
        best.map(|b| b.1).ok_or(AimError::Empty)
    }

    /// Equivalence of AIMs (Def. 4.10) and eAIMs (Def. 4.12): whether the canonical
    /// forms are equal. Both are validated against `catalog`.
    pub fn is_equivalent(&self, other: &Aim, catalog: &Catalog) -> Result<bool, AimError> {
        Ok(self.canonical_form(catalog)? == other.canonical_form(catalog)?)
    }
}

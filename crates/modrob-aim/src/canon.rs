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
//! is made by a comparison of invariants. Each link costs at most `|R| · |PORT|`
//! steps (only rotations bringing a joint to the least port any joint can reach are
//! tried, each abandoned at once when that joint's item is behind the best; items
//! are packed integers), plus the sorting of each height's codes: linear in the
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
use crate::catalog::{Catalog, LinkType, SymmetrySource};
use crate::error::AimError;

/// The symmetric rotations of one link type as flat tables, row `g` for rotation
/// `g` of the group's list.
struct Rotations {
    /// `|PORT|`.
    n: usize,
    /// Keyed orientations per port.
    k: usize,
    /// `port_image[g·n + p]`: the port rotation `g` takes port `p` to.
    port_image: Vec<u32>,
    /// `orientation_image[(g·n + p)·k + s]`: the orientation, on port
    /// `port_image[g·n + p]`, that rotation `g` takes orientation `s` of port `p` to.
    orientation_image: Vec<u32>,
    /// For every port `p`: the least port of its orbit.
    orbit_min: Vec<u32>,
    /// The rotations taking port `p` to `orbit_min[p]`, in list order:
    /// `to_min[to_min_start[p]..to_min_start[p + 1]]`.
    to_min_start: Vec<u32>,
    to_min: Vec<u32>,
    /// Whether the link type is a fixed base (root choice of step 1).
    fixed: bool,
}

impl Rotations {
    fn new(l: &LinkType) -> Self {
        let g = l.rotation_group();
        let rs = g.rotations();
        let (n, k) = (l.port_count(), g.orientations_per_port());
        let mut port_image = Vec::with_capacity(rs.len() * n);
        let mut orientation_image = Vec::with_capacity(rs.len() * n * k);
        for r in rs {
            let ports = r.ports.images();
            let orientations = r.orientations.images();
            port_image.extend_from_slice(&ports[..n]);
            for (p, &q) in ports[..n].iter().enumerate() {
                for s in 0..k {
                    orientation_image.push(orientations[p * k + s] - q * k as u32);
                }
            }
        }
        let image = |g: usize, p: usize| port_image[g * n + p];
        let orbit_min: Vec<u32> = (0..n)
            .map(|p| (0..rs.len()).map(|g| image(g, p)).min().unwrap_or(p as u32))
            .collect();
        let mut to_min_start = vec![0u32];
        let mut to_min = Vec::new();
        for (p, &least) in orbit_min.iter().enumerate() {
            to_min.extend((0..rs.len() as u32).filter(|&g| image(g as usize, p) == least));
            to_min_start.push(to_min.len() as u32);
        }
        Rotations {
            n,
            k,
            port_image,
            orientation_image,
            orbit_min,
            to_min_start,
            to_min,
            fixed: l.symmetry == SymmetrySource::Fixed,
        }
    }

    /// The rotated port and rotated orientation (0 for none, else `s + 1`) of
    /// `(port, orientation)` under rotation `g`; `orientation` is [`NONE`] or `s`.
    #[inline]
    fn image(&self, g: usize, port: u32, orientation: u32) -> (u32, u32) {
        let at = g * self.n + port as usize;
        let o = if orientation == NONE {
            0
        } else {
            self.orientation_image[at * self.k + orientation as usize] + 1
        };
        (self.port_image[at], o)
    }

    /// The rotations taking port `p` to the least port of its orbit.
    #[inline]
    fn to_min(&self, p: u32) -> &[u32] {
        let p = p as usize;
        &self.to_min[self.to_min_start[p] as usize..self.to_min_start[p + 1] as usize]
    }
}

/// "No keyed orientation" in [`Arm::orientation`].
const NONE: u32 = u32::MAX;

/// One item of a link's code, `(rotated port, rotated orientation (0 = none, else
/// s + 1), 0 for the parent or 1 for a child, joint type, child rank)` packed into
/// one integer whose order is the lexicographic order of that tuple: 32 bits each
/// for the port, the orientation and the rank, and 32 bits shared by the kind (top
/// bit) and the joint type (below 2³¹, checked by [`Canonizer::new`]). A link's
/// code is its type index followed by its items in port order, so comparing codes
/// as slices compares `(type, least list)`.
type Item = u128;

/// The item of a joint on rotated port `port` with rotated orientation `o`, whose
/// other end is described by `attached` (from [`attached`]).
#[inline]
fn item(port: u32, o: u32, attached: u64) -> Item {
    ((port as u128) << 96) | ((o as u128) << 64) | attached as u128
}

/// The low half of an item: the parent (`rank` unused, 0) or a child of rank
/// `rank`, by a joint of type `joint_type`.
#[inline]
fn attached(child: bool, joint_type: u32, rank: u32) -> u64 {
    ((child as u64) << 63) | ((joint_type as u64) << 32) | rank as u64
}

/// Sorts the few joints of one link by `key` (cheaper than the general sort at
/// this size).
#[inline]
fn insertion_sort<T: Copy, K: Ord>(items: &mut [T], key: impl Fn(&T) -> K) {
    for i in 1..items.len() {
        let x = items[i];
        let mut j = i;
        while j > 0 && key(&items[j - 1]) > key(&x) {
            items[j] = items[j - 1];
            j -= 1;
        }
        items[j] = x;
    }
}

/// Canonical forms (Defs. 4.10, 4.12) of AIMs over one catalog: the rotation tables
/// of every link type, built once.
pub struct Canonizer<'c> {
    catalog: &'c Catalog,
    tables: Vec<Rotations>,
}

impl<'c> Canonizer<'c> {
    /// Prepares the rotation tables of every link type of `catalog`.
    ///
    /// # Panics
    ///
    /// If the catalog has more than 2³¹ joint types (the code items have room for
    /// indices below 2³¹).
    pub fn new(catalog: &'c Catalog) -> Self {
        assert!(catalog.joints.len() <= 1 << 31, "too many joint types");
        let tables = catalog.links.iter().map(Rotations::new).collect();
        Canonizer { catalog, tables }
    }

    /// The canonical form of `aim` (module docs); validates it against the catalog
    /// first.
    pub fn canonical_form(&self, aim: &Aim) -> Result<Aim, AimError> {
        let (link_type, joint_type) = aim.validate_indexed(self.catalog)?;
        let work = Work::new(self, aim, link_type, joint_type);
        let (roots, bicentral) = work.roots();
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

/// One joint seen from one of its links.
#[derive(Clone, Copy)]
struct Arm {
    /// The joint.
    joint: u32,
    /// The link at its other end.
    other: u32,
    /// The port on this link.
    port: u32,
    /// The keyed orientation on that port, or [`NONE`].
    orientation: u32,
}

/// What the code search records about one link.
#[derive(Clone, Copy)]
struct Node {
    /// The parent (itself for the root; the other centre for a bicentral centre).
    parent: u32,
    /// Height above the leaves of the rooted tree.
    height: u32,
    /// Rank of the code among all codes (step 2).
    rank: u32,
    /// A rotation attaining the least list.
    rotation: u32,
    /// Where the code starts in the flat code list.
    code: u32,
}

/// Buffers reused across the links of one canonical form.
struct Scratch {
    /// Per joint of the current link: (port, orientation, what is attached).
    arms: Vec<(u32, u32, u64)>,
    /// A candidate list of the current link.
    current: Vec<Item>,
    /// A height's links as (code start, code end, link).
    sorted: Vec<(usize, usize, usize)>,
}

/// The links grouped by height (a counting sort, breadth-first `order` kept within a
/// height): the links of height `h` are `by_height[level_start[h]..level_start[h + 1]]`.
fn by_height(node: &[Node], order: &[usize]) -> (Vec<usize>, Vec<usize>) {
    let max_h = order.iter().map(|&v| node[v].height).max().unwrap_or(0) as usize;
    let mut level_start = vec![0usize; max_h + 2];
    for &v in order {
        level_start[node[v].height as usize + 1] += 1;
    }
    for h in 0..=max_h {
        level_start[h + 1] += level_start[h];
    }
    let mut by_height = vec![0usize; order.len()];
    let mut fill = level_start.clone();
    for &v in order {
        let h = node[v].height as usize;
        by_height[fill[h]] = v;
        fill[h] += 1;
    }
    (level_start, by_height)
}

/// The data of one AIM while its canonical form is computed.
struct Work<'a> {
    aim: &'a Aim,
    tables: &'a [Rotations],
    link_type: Vec<usize>,
    joint_type: Vec<usize>,
    /// The joints of link `v`: `adjacency[offset[v]..offset[v + 1]]`, in column
    /// order.
    offset: Vec<u32>,
    adjacency: Vec<Arm>,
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
        let mut offset = vec![0u32; m + 1];
        for pair in aim.all_ends() {
            offset[pair[0].link + 1] += 1;
            offset[pair[1].link + 1] += 1;
        }
        for v in 0..m {
            offset[v + 1] += offset[v];
        }
        let mut fill = offset.clone();
        let empty = Arm {
            joint: 0,
            other: 0,
            port: 0,
            orientation: NONE,
        };
        let mut adjacency = vec![empty; offset[m] as usize];
        for (j, pair) in aim.all_ends().iter().enumerate() {
            for (a, b) in [(pair[0], pair[1]), (pair[1], pair[0])] {
                adjacency[fill[a.link] as usize] = Arm {
                    joint: j as u32,
                    other: b.link as u32,
                    port: a.entry.port as u32,
                    orientation: a.entry.orientation.map_or(NONE, |s| s as u32),
                };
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

    #[inline]
    fn neighbours(&self, v: usize) -> &[Arm] {
        &self.adjacency[self.offset[v] as usize..self.offset[v + 1] as usize]
    }

    #[inline]
    fn table(&self, v: usize) -> &'a Rotations {
        &self.tables[self.link_type[v]]
    }

    /// The roots: the fixed base if there is exactly one, else the centre, or the
    /// two centres of a bicentral tree (then `true`).
    fn roots(&self) -> (Vec<usize>, bool) {
        let m = self.link_type.len();
        let mut fixed = (0..m).filter(|&v| self.table(v).fixed);
        if let (Some(f), None) = (fixed.next(), fixed.next()) {
            return (vec![f], false);
        }
        if m <= 2 {
            return ((0..m).collect(), m == 2);
        }
        // Peel the leaves layer by layer: `queue[layer..]` is the current layer.
        let mut degree: Vec<u32> = (0..m)
            .map(|v| self.offset[v + 1] - self.offset[v])
            .collect();
        let mut queue: Vec<usize> = Vec::with_capacity(m);
        queue.extend((0..m).filter(|&v| degree[v] <= 1));
        let mut layer = 0;
        let mut remaining = m;
        while remaining > 2 && layer < queue.len() {
            let end = queue.len();
            remaining -= end - layer;
            for &v in &queue[layer..end] {
                degree[v] = 0;
            }
            for i in layer..end {
                for a in self.neighbours(queue[i]) {
                    let w = a.other as usize;
                    // Peeled links have degree 0; a link still in the tree keeps
                    // at least one joint until it is peeled.
                    if degree[w] > 0 {
                        degree[w] -= 1;
                        if degree[w] == 1 {
                            queue.push(w);
                        }
                    }
                }
            }
            layer = end;
        }
        let last = queue.split_off(layer);
        let two = last.len() == 2;
        (last, two)
    }

    /// Steps 2 and 3 from `roots` (one root, or the two centres of a bicentral tree,
    /// each the other's parent): the links rooted and grouped by height, every
    /// link's least code height by height ([`Work::least_code`]), the codes of each
    /// height ranked ([`rank_level`]), then the relabelling from the least root.
    fn canonical(&self, roots: &[usize], bicentral: bool) -> Result<Aim, AimError> {
        let m = self.link_type.len();
        let (mut node, order) = self.rooted(roots, bicentral);
        let (level_start, by_height) = by_height(&node, &order);
        // Every link's code, stored flat: its type, then its least list.
        let mut codes: Vec<Item> = Vec::with_capacity(m + self.adjacency.len());
        let max_degree = (0..m).map(|v| self.offset[v + 1] - self.offset[v]).max();
        let max_degree = max_degree.unwrap_or(0) as usize;
        let mut scratch = Scratch {
            arms: Vec::with_capacity(max_degree),
            current: Vec::with_capacity(max_degree),
            sorted: Vec::with_capacity(m),
        };
        let mut next_rank = 0u32;
        for h in 0..level_start.len() - 1 {
            let level = &by_height[level_start[h]..level_start[h + 1]];
            for &v in level {
                node[v].code = codes.len() as u32;
                node[v].rotation = self.least_code(v, &node, &mut codes, &mut scratch);
            }
            self.rank_level(
                level,
                &mut node,
                &codes,
                &mut scratch.sorted,
                &mut next_rank,
            );
        }
        let root = if bicentral && node[roots[1]].rank < node[roots[0]].rank {
            roots[1]
        } else {
            roots[0]
        };
        self.relabel(root, &node)
    }

    /// The tree hung from `roots`: every link's parent (breadth first; a root is its
    /// own parent, bicentral centres each other's) and height above the leaves, and
    /// the links in breadth-first order.
    fn rooted(&self, roots: &[usize], bicentral: bool) -> (Vec<Node>, Vec<usize>) {
        let m = self.link_type.len();
        let unset = Node {
            parent: u32::MAX,
            height: 0,
            rank: 0,
            rotation: 0,
            code: 0,
        };
        let mut node = vec![unset; m];
        if bicentral {
            node[roots[0]].parent = roots[1] as u32;
            node[roots[1]].parent = roots[0] as u32;
        } else {
            node[roots[0]].parent = roots[0] as u32;
        }
        let mut order: Vec<usize> = Vec::with_capacity(m);
        order.extend_from_slice(roots);
        let mut head = 0;
        while head < order.len() {
            let v = order[head];
            head += 1;
            for a in self.neighbours(v) {
                let w = a.other as usize;
                if node[w].parent == u32::MAX {
                    node[w].parent = v as u32;
                    order.push(w);
                }
            }
        }
        for &v in order.iter().rev() {
            let p = node[v].parent as usize;
            if p != v && !(bicentral && roots.contains(&v)) {
                node[p].height = node[p].height.max(node[v].height + 1);
            }
        }
        (node, order)
    }

    /// Step 2 for link `v` (its children already ranked): pushes its code — its type,
    /// then the least list of its joints' items over its rotations — onto `codes`
    /// and returns the rotation attaining it.
    fn least_code(
        &self,
        v: usize,
        node: &[Node],
        codes: &mut Vec<Item>,
        scratch: &mut Scratch,
    ) -> u32 {
        let Scratch { arms, current, .. } = scratch;
        let rot = self.table(v);
        let parent = node[v].parent as usize;
        arms.clear();
        arms.extend(self.neighbours(v).iter().map(|a| {
            let w = a.other as usize;
            let jt = self.joint_type[a.joint as usize] as u32;
            let up = w == parent && parent != v;
            let rank = if up { 0 } else { node[w].rank };
            (a.port, a.orientation, attached(!up, jt, rank))
        }));
        let d = arms.len();
        codes.push(self.link_type[v] as Item);
        let best = codes.len();
        // Above every real item, so the first candidate is the best so far.
        codes.resize(best + d, Item::MAX);
        let mut best_g = 0;
        // Only rotations that bring some joint to the least port any joint can reach
        // can attain the least list, and then that joint's item comes first.
        let reach = arms.iter().map(|a| rot.orbit_min[a.0 as usize]).min();
        let reach = reach.unwrap_or(0);
        for (i, &(p, s, up)) in arms.iter().enumerate() {
            if rot.orbit_min[p as usize] != reach {
                continue;
            }
            for &g in rot.to_min(p) {
                let g = g as usize;
                let (q, o) = rot.image(g, p, s);
                if item(q, o, up) > codes[best] {
                    continue;
                }
                current.clear();
                current.extend(arms.iter().enumerate().map(|(i2, &(p, s, up))| {
                    if i2 == i {
                        item(q, o, up)
                    } else {
                        let (q, o) = rot.image(g, p, s);
                        item(q, o, up)
                    }
                }));
                // Rotated ports are distinct: ordering items orders ports.
                insertion_sort(current, |&x| x);
                if current[..] < codes[best..] {
                    codes[best..].copy_from_slice(current);
                    best_g = g;
                }
            }
        }
        best_g as u32
    }

    /// Ranks the codes of one height's links (by type, then least list; equal codes
    /// share a rank), continuing from `next_rank`.
    fn rank_level(
        &self,
        level: &[usize],
        node: &mut [Node],
        codes: &[Item],
        sorted: &mut Vec<(usize, usize, usize)>,
        next_rank: &mut u32,
    ) {
        sorted.clear();
        sorted.extend(level.iter().map(|&v| {
            let at = node[v].code as usize;
            let d = (self.offset[v + 1] - self.offset[v]) as usize;
            (at, at + 1 + d, v)
        }));
        let code = |&(at, end, _): &(usize, usize, usize)| &codes[at..end];
        sorted.sort_unstable_by(|a, b| code(a).cmp(code(b)));
        for (i, s) in sorted.iter().enumerate() {
            if i > 0 && code(&sorted[i - 1]) != code(s) {
                *next_rank += 1;
            }
            node[s.2].rank = *next_rank;
        }
        *next_rank += 1;
    }

    /// Step 3: depth-first relabelling with the chosen rotations.
    fn relabel(&self, root: usize, node: &[Node]) -> Result<Aim, AimError> {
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
            let g = node[v].rotation as usize;
            children.clear();
            for a in self.neighbours(v) {
                let (j, w) = (a.joint as usize, a.other as usize);
                let (q, o) = rot.image(g, a.port, a.orientation);
                let r = Entry {
                    port: q as usize,
                    orientation: o.checked_sub(1).map(|s| s as usize),
                };
                if j == j_up {
                    joints.push(self.aim.joint_types()[j].clone());
                    ends.push([parent_end, End { link: id, entry: r }]);
                } else {
                    children.push((r, j, w));
                }
            }
            insertion_sort(&mut children, |c| c.0);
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

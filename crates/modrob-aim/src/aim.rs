//! The assembly incidence matrix (AIM, Def. 4.4) and the extended AIM (eAIM, Def. 4.5)
//! as one type, [`Aim`], and its validation against a [`Catalog`].
//!
//! An AIM has one row per link `v_i` and one column per joint `e_j`; entry `a_ij = k`
//! says that joint `e_j` is attached to port `k` of link `v_i`, and `a_ij = 0` that it
//! is not. The eAIM adds a last column of link types and a last row of joint types
//! closed by `0`. Every [`Aim`] carries its types, so it is always an eAIM; a
//! homogeneous robot (Def. 4.4) is the special case of one link type and one joint
//! type ([`Aim::homogeneous`]).
//!
//! Conventions (architecture choice 3): ports and keyed orientations are 0-based in
//! this API and 1-based in every printout and in the text form ([`crate::text`]). A
//! joint attached to a port in one of its keyed orientations (ORIENT, 4.1.3 and the
//! Remark after Example 4.6: limited revolute joints always, prismatic joints when
//! written so) carries that orientation at that end.
//!
//! ```
//! use modrob_aim::{Aim, Catalog};
//! // The eAIM of Example 4.6, (4.6).
//! let aim = Aim::from_matrix(
//!     &[vec![10, 5, 1], vec![0, 1, 0], vec![9, 0, 0], vec![0, 0, 2]],
//!     ["L", "B", "L", "B"].map(String::from).to_vec(),
//!     ["C", "C", "R"].map(String::from).to_vec(),
//! ).unwrap();
//! aim.validate(&Catalog::thesis()).unwrap();
//! assert_eq!(aim.matrix()[0], vec![10, 5, 1]);
//! ```

use crate::catalog::{Catalog, JointKind};
use crate::error::AimError;
use crate::name::TypeName;
use crate::symmetry::SymmetricRotation;
use modrob_groups::Perm;

/// What one non-zero entry `a_ij` of an AIM says: the 0-based port of link `v_i`
/// that joint `e_j` is attached to, and the 0-based keyed orientation (ORIENT,
/// 4.1.3) when the joint is attached in one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Entry {
    /// 0-based port (printed `port + 1`).
    pub port: usize,
    /// 0-based keyed orientation on that port (printed `orientation + 1`), if any.
    pub orientation: Option<usize>,
}

/// One end of a joint: the 0-based link (row) and what its entry says.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct End {
    /// 0-based link index: row `link + 1`.
    pub link: usize,
    /// The port (and keyed orientation) on that link.
    pub entry: Entry,
}

impl End {
    /// An end on `link` at `port` with no keyed orientation (both 0-based).
    pub fn new(link: usize, port: usize) -> Self {
        End {
            link,
            entry: Entry {
                port,
                orientation: None,
            },
        }
    }

    /// An end on `link` at `port` in keyed orientation `orientation` (all 0-based).
    pub fn keyed(link: usize, port: usize, orientation: usize) -> Self {
        End {
            link,
            entry: Entry {
                port,
                orientation: Some(orientation),
            },
        }
    }
}

/// An assembly incidence matrix with its type assignments: an eAIM (Def. 4.5), or
/// an AIM (Def. 4.4) when it has one link type and one joint type.
///
/// Stored sparsely: the link types (the last column), the joint types (the last
/// row) and, for every joint, its two ends — exactly the two non-zero entries of its
/// column, the end on the lower row first. Built only through constructors that
/// check this shape; [`Aim::validate`] checks it against a catalog.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Aim {
    links: Vec<TypeName>,
    joints: Vec<TypeName>,
    ends: Vec<[End; 2]>,
}

/// Whether `name` can be printed as a type in the text form: non-empty, not starting
/// with a digit, no whitespace, no `#`.
pub(crate) fn printable_name(name: &str) -> bool {
    !name.is_empty()
        && !name.starts_with(|c: char| c.is_ascii_digit())
        && !name.contains(|c: char| c.is_whitespace() || c == '#')
}

impl Aim {
    /// An eAIM from its link types (rows), joint types (columns) and the two ends of
    /// every joint (Def. 4.5). Checks the shape only: names printable, one pair of
    /// ends per joint on two different links that exist. Ports are checked by
    /// [`Aim::validate`].
    pub fn new<L: Into<TypeName>, J: Into<TypeName>>(
        links: Vec<L>,
        joints: Vec<J>,
        ends: Vec<[End; 2]>,
    ) -> Result<Self, AimError> {
        let links: Vec<TypeName> = links.into_iter().map(Into::into).collect();
        let joints: Vec<TypeName> = joints.into_iter().map(Into::into).collect();
        if links.is_empty() {
            return Err(AimError::Empty);
        }
        for (what, names) in [("link", &links), ("joint", &joints)] {
            if let Some((i, name)) = names.iter().enumerate().find(|(_, n)| !printable_name(n)) {
                return Err(AimError::BadName {
                    what,
                    index: i + 1,
                    name: name.to_string(),
                });
            }
        }
        if ends.len() != joints.len() {
            return Err(AimError::Argument(format!(
                "{} joint types but {} pairs of joint ends",
                joints.len(),
                ends.len()
            )));
        }
        let mut ends = ends;
        for (j, pair) in ends.iter_mut().enumerate() {
            if pair[0].link > pair[1].link {
                pair.swap(0, 1);
            }
            let on_links = pair[1].link < links.len();
            if pair[0].link == pair[1].link || !on_links {
                let rows: Vec<usize> = pair
                    .iter()
                    .filter(|e| e.link < links.len())
                    .map(|e| e.link + 1)
                    .collect();
                return Err(AimError::JointEnds {
                    column: j + 1,
                    rows: if pair[0].link == pair[1].link {
                        rows[..rows.len().min(1)].to_vec()
                    } else {
                        rows
                    },
                });
            }
        }
        Ok(Aim {
            links,
            joints,
            ends,
        })
    }

    /// An eAIM from parts already known to have the shape [`Aim::new`] checks
    /// (printable names, one pair of ends per joint, the lower row first, on two
    /// different links that exist): for builders that derive them from a valid AIM.
    pub(crate) fn from_checked_parts(
        links: Vec<TypeName>,
        joints: Vec<TypeName>,
        ends: Vec<[End; 2]>,
    ) -> Aim {
        debug_assert!(
            !links.is_empty()
                && ends.len() == joints.len()
                && ends
                    .iter()
                    .all(|p| p[0].link < p[1].link && p[1].link < links.len())
        );
        Aim {
            links,
            joints,
            ends,
        }
    }

    /// An eAIM from its matrix as the thesis prints it (Def. 4.5): `rows[i][j]` is the
    /// 1-based port of link `v_{i+1}` that joint `e_{j+1}` is attached to, or 0; with
    /// the link types (last column) and joint types (last row).
    pub fn from_matrix<L: Into<TypeName>, J: Into<TypeName>>(
        rows: &[Vec<usize>],
        links: Vec<L>,
        joints: Vec<J>,
    ) -> Result<Self, AimError> {
        if rows.len() != links.len() {
            return Err(AimError::Argument(format!(
                "{} matrix rows but {} link types",
                rows.len(),
                links.len()
            )));
        }
        let n = joints.len();
        for (i, r) in rows.iter().enumerate() {
            if r.len() != n {
                return Err(AimError::Ragged {
                    row: i + 1,
                    line: 0,
                    found: r.len() + 1,
                    expected: n + 1,
                });
            }
        }
        let mut ends = Vec::with_capacity(n);
        for j in 0..n {
            let col: Vec<End> = rows
                .iter()
                .enumerate()
                .filter(|(_, r)| r[j] != 0)
                .map(|(i, r)| End::new(i, r[j] - 1))
                .collect();
            if col.len() != 2 {
                return Err(AimError::JointEnds {
                    column: j + 1,
                    rows: col.iter().map(|e| e.link + 1).collect(),
                });
            }
            ends.push([col[0], col[1]]);
        }
        Aim::new(links, joints, ends)
    }

    /// The AIM of a homogeneous robot (Def. 4.4): every link of type `link`, every
    /// joint of type `joint`; `rows` as in [`Aim::from_matrix`].
    pub fn homogeneous(rows: &[Vec<usize>], link: &str, joint: &str) -> Result<Self, AimError> {
        let n = rows.first().map_or(0, Vec::len);
        Aim::from_matrix(
            rows,
            vec![TypeName::from(link); rows.len()],
            vec![TypeName::from(joint); n],
        )
    }

    /// The hashed AIM (5.28) of Example 5.9's quadruped, as printed: five prisms
    /// `L` (the base is link 2), four `R` joints.
    pub const EXAMPLE_5_9_HASHED: [[usize; 4]; 5] = [
        [8, 0, 0, 0],
        [20, 8, 4, 24],
        [0, 20, 0, 0],
        [0, 0, 8, 0],
        [0, 0, 0, 4],
    ];

    /// Example 5.9's quadruped, decoded from [`Aim::EXAMPLE_5_9_HASHED`]. (5.28) was
    /// hashed with the printed rule `h = p·N_e + j·N_v + l` (erratum 2), not (4.9);
    /// with the numbering (4.13) (`L = 0`, `R = 0`, `N_e = 4`) that is `h = 4p`, so
    /// every entry is divided by 4 (each is a multiple of 4, as the rule requires).
    pub fn example_5_9() -> Self {
        let rows: Vec<Vec<usize>> = Self::EXAMPLE_5_9_HASHED
            .iter()
            .map(|r| r.iter().map(|&h| h / 4).collect())
            .collect();
        Aim::homogeneous(&rows, "L", "R").expect("(5.28) decodes to a tree of five links")
    }

    /// The number of links `m` (rows).
    pub fn link_count(&self) -> usize {
        self.links.len()
    }

    /// The number of joints `n` (columns).
    pub fn joint_count(&self) -> usize {
        self.joints.len()
    }

    /// The link types, row by row (the last column of the eAIM).
    pub fn link_types(&self) -> &[TypeName] {
        &self.links
    }

    /// The joint types, column by column (the last row of the eAIM).
    pub fn joint_types(&self) -> &[TypeName] {
        &self.joints
    }

    /// The two ends of joint `j` (0-based), the one on the lower row first.
    pub fn ends(&self, j: usize) -> Option<&[End; 2]> {
        self.ends.get(j)
    }

    /// Every joint's two ends, in column order.
    pub fn all_ends(&self) -> &[[End; 2]] {
        &self.ends
    }

    /// Whether this is the AIM of a homogeneous robot (Def. 4.4): one link type and
    /// at most one joint type.
    pub fn is_homogeneous(&self) -> bool {
        self.links.iter().all(|l| *l == self.links[0])
            && self.joints.iter().all(|j| *j == self.joints[0])
    }

    /// Entry `a_ij` (0-based `i`, `j`): `Some` when joint `e_j` is attached to link
    /// `v_i`, `None` for a zero entry or indices out of range.
    pub fn entry(&self, i: usize, j: usize) -> Option<Entry> {
        let pair = self.ends.get(j)?;
        pair.iter().find(|e| e.link == i).map(|e| e.entry)
    }

    /// The upper-left `m × n` matrix of 1-based ports (0 for no joint), as printed in
    /// (4.6); keyed orientations are left out (see [`crate::text`] for them).
    pub fn matrix(&self) -> Vec<Vec<usize>> {
        let mut m = vec![vec![0usize; self.joints.len()]; self.links.len()];
        for (j, pair) in self.ends.iter().enumerate() {
            for e in pair {
                m[e.link][j] = e.entry.port + 1;
            }
        }
        m
    }

    /// The joints on link `i` (0-based), as (joint, entry) pairs in column order.
    pub fn joints_at(&self, i: usize) -> Vec<(usize, Entry)> {
        self.ends
            .iter()
            .enumerate()
            .filter_map(|(j, pair)| pair.iter().find(|e| e.link == i).map(|e| (j, e.entry)))
            .collect()
    }

    /// Whether any joint end carries a keyed orientation.
    pub fn has_orientations(&self) -> bool {
        self.ends
            .iter()
            .flatten()
            .any(|e| e.entry.orientation.is_some())
    }

    /// The AIM after relabelling (the row and column permutation `A_γ` of an
    /// isomorphism γ, Defs. 3.16, 4.8): link `i` becomes link `links(i)`, joint `j`
    /// becomes joint `joints(j)`. The robot is the same.
    pub fn relabelled(&self, links: &Perm, joints: &Perm) -> Result<Aim, AimError> {
        if links.degree() != self.links.len() || joints.degree() != self.joints.len() {
            return Err(AimError::Argument(format!(
                "relabelling of degrees {} and {} for an AIM with {} links and {} joints",
                links.degree(),
                joints.degree(),
                self.links.len(),
                self.joints.len()
            )));
        }
        let mut new_links = self.links.clone();
        for (i, t) in self.links.iter().enumerate() {
            new_links[links.image(i)] = t.clone();
        }
        let mut new_joints = self.joints.clone();
        let mut new_ends = vec![[End::new(0, 0); 2]; self.joints.len()];
        for (j, pair) in self.ends.iter().enumerate() {
            let k = joints.image(j);
            new_joints[k] = self.joints[j].clone();
            new_ends[k] = pair.map(|e| End {
                link: links.image(e.link),
                entry: e.entry,
            });
        }
        Aim::new(new_links, new_joints, new_ends)
    }

    /// Turns link `i` (0-based) by one of its symmetric rotations: every entry `p` of
    /// row `i` becomes `π(p)` (Def. 4.9), and a keyed orientation follows the
    /// rotation's action on ORIENT (4.1.3). The robot looks the same.
    pub fn rotate_link(&mut self, i: usize, rotation: &SymmetricRotation) -> Result<(), AimError> {
        if i >= self.links.len() {
            return Err(AimError::Argument(format!(
                "link {} does not exist; the AIM has {}",
                i + 1,
                self.links.len()
            )));
        }
        let n = rotation.ports.degree();
        let k = rotation.orientations.degree() / n.max(1);
        for (j, pair) in self.ends.iter_mut().enumerate() {
            for e in pair.iter_mut().filter(|e| e.link == i) {
                if e.entry.port >= n {
                    return Err(AimError::NoSuchPort {
                        row: i + 1,
                        column: j + 1,
                        port: e.entry.port + 1,
                        link: self.links[i].to_string(),
                        ports: n,
                    });
                }
                let p = e.entry.port;
                e.entry.port = rotation.ports.image(p);
                if let Some(s) = e.entry.orientation {
                    if s >= k {
                        return Err(AimError::Orientation {
                            row: i + 1,
                            column: j + 1,
                            problem: format!("orientation {} beyond the {k} per port", s + 1),
                        });
                    }
                    e.entry.orientation = Some(rotation.orientations.image(p * k + s) % k);
                }
            }
        }
        Ok(())
    }

    /// Checks the AIM against `catalog` (Defs. 4.4, 4.5 and Section 4.3): every link
    /// and joint type exists; every port exists on its row's link type and carries at
    /// most one joint; keyed orientations appear only where the joint is keyed (P or
    /// R_l) and the link has them, and an R_l joint on such a link has one; the
    /// kinematic graph is connected and a tree. The first problem found is returned,
    /// naming its row and column.
    pub fn validate(&self, catalog: &Catalog) -> Result<(), AimError> {
        self.validate_indexed(catalog).map(|_| ())
    }

    /// [`Aim::validate`], returning the catalog index of every link's and every
    /// joint's type (for the canonical form, which needs them next).
    pub(crate) fn validate_indexed(
        &self,
        catalog: &Catalog,
    ) -> Result<(Vec<usize>, Vec<usize>), AimError> {
        self.validate_indexed_loops(catalog, 0)
    }

    /// [`Aim::validate_loops`], returning the catalog indices of the types.
    pub(crate) fn validate_indexed_loops(
        &self,
        catalog: &Catalog,
        loops: usize,
    ) -> Result<(Vec<usize>, Vec<usize>), AimError> {
        let (m, n) = (self.links.len(), self.joints.len());
        // Neighbouring rows and columns mostly repeat a type: one remembered lookup.
        fn lookup<T>(
            names: &[TypeName],
            known: &[T],
            name_of: impl Fn(&T) -> &str,
            error: impl Fn(usize) -> AimError,
        ) -> Result<Vec<usize>, AimError> {
            let mut last: Option<(&str, usize)> = None;
            let mut index = Vec::with_capacity(names.len());
            for (i, name) in names.iter().enumerate() {
                let t = match last {
                    Some((l, t)) if l == &**name => t,
                    _ => {
                        let t = known
                            .iter()
                            .position(|k| name_of(k) == name)
                            .ok_or_else(|| error(i))?;
                        last = Some((name, t));
                        t
                    }
                };
                index.push(t);
            }
            Ok(index)
        }
        let link_index = lookup(
            &self.links,
            &catalog.links,
            |l| &l.name,
            |i| AimError::UnknownLinkType {
                row: i + 1,
                column: n + 1,
                name: self.links[i].to_string(),
                known: catalog.links.iter().map(|l| l.name.clone()).collect(),
            },
        )?;
        let joint_index = lookup(
            &self.joints,
            &catalog.joints,
            |j| &j.name,
            |j| AimError::UnknownJointType {
                row: m + 1,
                column: j + 1,
                name: self.joints[j].to_string(),
                known: catalog.joints.iter().map(|l| l.name.clone()).collect(),
            },
        )?;
        // Ports: exist, used once per link; orientations where allowed.
        // used[base[i] + p]: the joint on port p of link i, one flat table.
        let mut base = Vec::with_capacity(m + 1);
        base.push(0usize);
        for &t in &link_index {
            base.push(base[base.len() - 1] + catalog.links[t].port_count());
        }
        const FREE: u32 = u32::MAX;
        let mut used: Vec<u32> = vec![FREE; base[m]];
        for (j, pair) in self.ends.iter().enumerate() {
            for e in pair {
                let (row, column) = (e.link + 1, j + 1);
                let lt = &catalog.links[link_index[e.link]];
                let p = e.entry.port;
                if p >= lt.port_count() {
                    return Err(AimError::NoSuchPort {
                        row,
                        column,
                        port: p + 1,
                        link: lt.name.clone(),
                        ports: lt.port_count(),
                    });
                }
                let first = used[base[e.link] + p];
                if first != FREE {
                    return Err(AimError::PortReused {
                        row,
                        port: p + 1,
                        first: first as usize + 1,
                        second: column,
                    });
                }
                used[base[e.link] + p] = j as u32;
                let jt = &catalog.joints[joint_index[j]];
                let k = lt.orientations;
                match e.entry.orientation {
                    Some(s) => {
                        let problem = if !matches!(
                            jt.kind,
                            JointKind::Prismatic | JointKind::LimitedRevolute
                        ) {
                            Some(format!("joint type `{}` ({}) takes no keyed orientation; only prismatic and limited revolute joints do (4.1.3, Remark of 4.2)", jt.name, jt.kind.as_str()))
                        } else if k < 2 {
                            Some(format!(
                                "link type `{}` has no keyed orientations on its ports",
                                lt.name
                            ))
                        } else if s >= k {
                            Some(format!(
                                "orientation {} does not exist; link type `{}` has orientations 1 to {k} on each port",
                                s + 1,
                                lt.name
                            ))
                        } else {
                            None
                        };
                        if let Some(problem) = problem {
                            return Err(AimError::Orientation {
                                row,
                                column,
                                problem,
                            });
                        }
                    }
                    None if jt.kind == JointKind::LimitedRevolute && k > 1 => {
                        return Err(AimError::Orientation {
                            row,
                            column,
                            problem: format!(
                                "the limited revolute joint `{}` needs the keyed orientation of its forbidden sector (4.1.3): write port/orientation, orientation 1 to {k}",
                                jt.name
                            ),
                        });
                    }
                    None => {}
                }
            }
        }
        self.check_graph(loops)?;
        Ok((link_index, joint_index))
    }

    /// Checks that the kinematic graph is a tree (Section 4.3): the first joint that
    /// closes a cycle, or else the first link not reached from link 1, is an error.
    pub fn check_tree(&self) -> Result<(), AimError> {
        self.check_graph(0)
    }

    /// Checks that the kinematic graph is connected with at most `loops`
    /// independent cycles: the joint that closes cycle `loops + 1` (in column
    /// order), or else the first link not reached from link 1, is an error.
    pub fn check_graph(&self, loops: usize) -> Result<(), AimError> {
        let m = self.links.len();
        let mut parent: Vec<usize> = (0..m).collect();
        let mut closed = 0;
        for (j, pair) in self.ends.iter().enumerate() {
            let (a, b) = (pair[0].link, pair[1].link);
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            if ra == rb {
                if closed < loops {
                    closed += 1;
                    continue;
                }
                let rows = self.path(a, b, j).iter().map(|v| v + 1).collect();
                return Err(if loops == 0 {
                    AimError::Cycle {
                        column: j + 1,
                        rows,
                    }
                } else {
                    AimError::TooManyLoops {
                        column: j + 1,
                        rows,
                        allowed: loops,
                    }
                });
            }
            parent[ra] = rb;
        }
        let root = find(&mut parent, 0);
        for i in 1..m {
            if find(&mut parent, i) != root {
                return Err(AimError::Disconnected { row: i + 1 });
            }
        }
        Ok(())
    }

    /// The number of independent cycles of the kinematic graph, its cycle rank
    /// `n − m + c` (`m` links, `n` joints, `c` connected parts): 0 for a tree, 1 for
    /// a single loop (4.4).
    pub fn loop_count(&self) -> usize {
        let m = self.links.len();
        let mut parent: Vec<usize> = (0..m).collect();
        let mut parts = m;
        for pair in &self.ends {
            let (a, b) = (
                find(&mut parent, pair[0].link),
                find(&mut parent, pair[1].link),
            );
            if a != b {
                parent[a] = b;
                parts -= 1;
            }
        }
        self.ends.len() + parts - m
    }

    /// [`Aim::validate`] with up to `loops` independent cycles allowed in the
    /// kinematic graph (closed-loop sub-assemblies, 4.4 and Example 4.19): every
    /// check of `validate` but the tree shape; the graph must be connected, and the
    /// joint that closes cycle `loops + 1` (in column order) is the error.
    /// `validate_loops(c, 0)` is `validate(c)`.
    pub fn validate_loops(&self, catalog: &Catalog, loops: usize) -> Result<(), AimError> {
        self.validate_indexed_loops(catalog, loops).map(|_| ())
    }

    /// Cuts every cycle of the kinematic graph: each joint that closes a cycle (in
    /// column order) has its end on the higher row moved to a new link of the same
    /// type, a copy appended after the AIM's links. The result is a tree (when the
    /// AIM is connected) with the same joints in the same columns; a loop closes
    /// when every copy is at the pose of its original (the closure of
    /// `modrob_kinematics::closure`).
    ///
    /// ```
    /// use modrob_aim::Aim;
    /// // A triangle of prisms: e3 closes the cycle v1–v2–v3.
    /// let a = Aim::homogeneous(&[vec![1, 0, 3], vec![2, 1, 0], vec![0, 2, 4]], "L", "R").unwrap();
    /// let (tree, cuts) = a.cut_loops();
    /// assert_eq!((tree.link_count(), cuts.len()), (4, 1));
    /// assert_eq!((cuts[0].joint, cuts[0].original, cuts[0].copy), (2, 2, 3));
    /// assert_eq!(tree.loop_count(), 0);
    /// ```
    pub fn cut_loops(&self) -> (Aim, Vec<LoopCut>) {
        let m = self.links.len();
        let mut parent: Vec<usize> = (0..m).collect();
        let mut links = self.links.clone();
        let mut ends = self.ends.clone();
        let mut cuts = Vec::new();
        for (j, pair) in ends.iter_mut().enumerate() {
            let (a, b) = (
                find(&mut parent, pair[0].link),
                find(&mut parent, pair[1].link),
            );
            if a == b {
                let original = pair[1].link;
                let copy = links.len();
                links.push(self.links[original].clone());
                pair[1].link = copy;
                cuts.push(LoopCut {
                    joint: j,
                    original,
                    copy,
                });
            } else {
                parent[a] = b;
            }
        }
        (
            Aim::from_checked_parts(links, self.joints.clone(), ends),
            cuts,
        )
    }

    /// A path of links from `a` to `b` using the joints before column `before`.
    fn path(&self, a: usize, b: usize, before: usize) -> Vec<usize> {
        let m = self.links.len();
        let mut prev = vec![usize::MAX; m];
        prev[a] = a;
        let mut queue = std::collections::VecDeque::from([a]);
        while let Some(v) = queue.pop_front() {
            if v == b {
                break;
            }
            for pair in &self.ends[..before] {
                for (x, y) in [(pair[0].link, pair[1].link), (pair[1].link, pair[0].link)] {
                    if x == v && prev[y] == usize::MAX {
                        prev[y] = v;
                        queue.push_back(y);
                    }
                }
            }
        }
        let mut path = vec![b];
        let mut v = b;
        while v != a && prev[v] != usize::MAX {
            v = prev[v];
            path.push(v);
        }
        path.reverse();
        path
    }
}

/// One cycle cut by [`Aim::cut_loops`]: the joint that closed it now ends on
/// `copy`, a new link of the type of `original` (0-based joint and links).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LoopCut {
    /// The joint (column) that closed the cycle.
    pub joint: usize,
    /// The link it closed on.
    pub original: usize,
    /// The copy of that link it now ends on.
    pub copy: usize,
}

/// The root of `x` in a union–find forest, halving paths.
fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    fn eaim_4_6() -> Aim {
        Aim::from_matrix(
            &[vec![10, 5, 1], vec![0, 1, 0], vec![9, 0, 0], vec![0, 0, 2]],
            names(&["L", "B", "L", "B"]),
            names(&["C", "C", "R"]),
        )
        .unwrap()
    }

    #[test]
    fn example_5_9_decodes_by_the_printed_rule() {
        assert!(Aim::EXAMPLE_5_9_HASHED
            .iter()
            .flatten()
            .all(|&h| h % 4 == 0));
        let quad = Aim::example_5_9();
        assert_eq!((quad.link_count(), quad.joint_count()), (5, 4));
        assert_eq!(
            quad.to_text().lines().nth(1).map(str::trim),
            Some("5 2 1 6 L")
        );
    }

    #[test]
    fn example_4_6_is_valid() {
        let c = Catalog::thesis();
        eaim_4_6().validate(&c).unwrap();
        let a = Aim::homogeneous(
            &[vec![10, 5, 1], vec![0, 2, 0], vec![9, 0, 0], vec![0, 0, 4]],
            "L",
            "R",
        )
        .unwrap();
        assert!(a.is_homogeneous());
        assert!(!eaim_4_6().is_homogeneous());
        a.validate(&c).unwrap();
        assert_eq!(
            a.entry(0, 1),
            Some(Entry {
                port: 4,
                orientation: None
            })
        );
        assert_eq!(a.entry(1, 0), None);
        assert_eq!(a.joints_at(0).len(), 3);
    }

    #[test]
    fn bad_columns_name_the_column() {
        let e =
            Aim::from_matrix(&[vec![1], vec![0]], names(&["L", "L"]), names(&["R"])).unwrap_err();
        assert_eq!(
            e,
            AimError::JointEnds {
                column: 1,
                rows: vec![1]
            }
        );
        let e = Aim::from_matrix(
            &[vec![1], vec![2], vec![3]],
            names(&["L", "L", "L"]),
            names(&["R"]),
        )
        .unwrap_err();
        assert_eq!(
            e,
            AimError::JointEnds {
                column: 1,
                rows: vec![1, 2, 3]
            }
        );
    }

    #[test]
    fn validation_errors_name_row_and_column() {
        let c = Catalog::thesis();
        // Port 7 does not exist on the cube.
        let a = Aim::from_matrix(&[vec![1], vec![7]], names(&["L", "B"]), names(&["R"])).unwrap();
        assert!(matches!(
            a.validate(&c),
            Err(AimError::NoSuchPort {
                row: 2,
                column: 1,
                port: 7,
                ports: 6,
                ..
            })
        ));
        // Port 1 of link 1 used twice.
        let a = Aim::from_matrix(
            &[vec![1, 1], vec![2, 0], vec![0, 3]],
            names(&["L", "L", "L"]),
            names(&["R", "R"]),
        )
        .unwrap();
        assert_eq!(
            a.validate(&c),
            Err(AimError::PortReused {
                row: 1,
                port: 1,
                first: 1,
                second: 2
            })
        );
        let a = Aim::from_matrix(&[vec![1], vec![2]], names(&["L", "X"]), names(&["R"])).unwrap();
        assert!(matches!(
            a.validate(&c),
            Err(AimError::UnknownLinkType {
                row: 2,
                column: 2,
                ..
            })
        ));
        let a = Aim::from_matrix(&[vec![1], vec![2]], names(&["L", "L"]), names(&["Q"])).unwrap();
        assert!(matches!(
            a.validate(&c),
            Err(AimError::UnknownJointType {
                row: 3,
                column: 1,
                ..
            })
        ));
    }

    #[test]
    fn cycles_and_disconnection() {
        let c = Catalog::thesis();
        let a = Aim::from_matrix(
            &[vec![1, 0, 3], vec![2, 1, 0], vec![0, 2, 4]],
            names(&["L", "L", "L"]),
            names(&["R", "R", "R"]),
        )
        .unwrap();
        assert_eq!(
            a.validate(&c),
            Err(AimError::Cycle {
                column: 3,
                rows: vec![1, 2, 3]
            })
        );
        let a = Aim::from_matrix(
            &[vec![1], vec![2], vec![0]],
            names(&["L", "L", "L"]),
            names(&["R"]),
        )
        .unwrap();
        assert_eq!(a.validate(&c), Err(AimError::Disconnected { row: 3 }));
    }

    #[test]
    fn loops_are_validated_up_to_the_number_allowed() {
        let c = Catalog::thesis();
        let triangle = Aim::from_matrix(
            &[vec![1, 0, 3], vec![2, 1, 0], vec![0, 2, 4]],
            names(&["L", "L", "L"]),
            names(&["R", "R", "R"]),
        )
        .unwrap();
        assert_eq!(triangle.loop_count(), 1);
        triangle.validate_loops(&c, 1).unwrap();
        assert!(matches!(
            triangle.validate_loops(&c, 0),
            Err(AimError::Cycle { column: 3, .. })
        ));
        // Two triangles sharing link 1: the second cycle is beyond one loop.
        let two = Aim::from_matrix(
            &[
                vec![1, 0, 3, 5, 0, 7],
                vec![2, 1, 0, 0, 0, 0],
                vec![0, 2, 4, 0, 0, 0],
                vec![0, 0, 0, 1, 2, 0],
                vec![0, 0, 0, 0, 1, 2],
            ],
            names(&["L"; 5]),
            names(&["R"; 6]),
        )
        .unwrap();
        assert_eq!(two.loop_count(), 2);
        assert_eq!(
            two.validate_loops(&c, 1),
            Err(AimError::TooManyLoops {
                column: 6,
                rows: vec![1, 4, 5],
                allowed: 1
            })
        );
        two.validate_loops(&c, 2).unwrap();
        let (tree, cuts) = two.cut_loops();
        assert_eq!(cuts.len(), 2);
        tree.validate(&c).unwrap();
        // Cycles allowed, disconnection still refused.
        let apart = Aim::from_matrix(
            &[vec![1, 3], vec![2, 4], vec![0, 0]],
            names(&["L", "L", "L"]),
            names(&["R", "R"]),
        )
        .unwrap();
        assert_eq!(
            apart.validate_loops(&c, 1),
            Err(AimError::Disconnected { row: 3 })
        );
    }

    #[test]
    fn orientations_are_checked() {
        let c = Catalog::thesis();
        let mk = |j: &str, a: End, b: End| {
            Aim::new(names(&["L", "L"]), names(&[j]), vec![[a, b]]).unwrap()
        };
        // Rl needs its orientation on a keyed link.
        let e = mk("Rl", End::new(0, 0), End::keyed(1, 0, 1))
            .validate(&c)
            .unwrap_err();
        assert!(matches!(
            e,
            AimError::Orientation {
                row: 1,
                column: 1,
                ..
            }
        ));
        mk("Rl", End::keyed(0, 0, 3), End::keyed(1, 0, 1))
            .validate(&c)
            .unwrap();
        // R takes none; orientation 5 does not exist.
        let e = mk("R", End::keyed(0, 0, 0), End::new(1, 0))
            .validate(&c)
            .unwrap_err();
        assert!(matches!(e, AimError::Orientation { row: 1, .. }));
        let e = mk("P", End::new(0, 0), End::keyed(1, 0, 4))
            .validate(&c)
            .unwrap_err();
        assert!(matches!(e, AimError::Orientation { row: 2, .. }));
        mk("P", End::new(0, 0), End::keyed(1, 0, 2))
            .validate(&c)
            .unwrap();
    }

    #[test]
    fn relabelling_and_rotation() {
        let c = Catalog::thesis();
        let a = eaim_4_6();
        let lp = Perm::from_images(vec![3, 2, 1, 0]).unwrap();
        let jp = Perm::from_images(vec![2, 0, 1]).unwrap();
        let b = a.relabelled(&lp, &jp).unwrap();
        b.validate(&c).unwrap();
        assert_eq!(b.link_types(), &names(&["B", "L", "B", "L"])[..]);
        assert_eq!(
            b.entry(3, 2),
            Some(Entry {
                port: 9,
                orientation: None
            })
        );
        assert_eq!(
            b.entry(3, 1),
            Some(Entry {
                port: 0,
                orientation: None
            })
        );
        let mut r = a.clone();
        let rot = &c.link("L").unwrap().rotation_group().rotations()[1];
        r.rotate_link(0, rot).unwrap();
        r.validate(&c).unwrap();
        assert_ne!(r, a);
        assert!(a.relabelled(&Perm::identity(3), &jp).is_err());
    }
}

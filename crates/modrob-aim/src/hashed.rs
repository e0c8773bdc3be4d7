//! The hashed AIM (Def. 4.15), the edge-vertex adjacency list (Def. 5.7) and dyad
//! vectors (5.14).
//!
//! The hashed AIM folds the type of a link, the type of a joint and the port that
//! joins them into one integer, the assembly hash function (Def. 4.13, eq. 4.9)
//! `h(l, j, p) = (p·N_e + j)·N_v + l`, where `l` and `j` number the link and joint
//! types from 0 ([`TypeNumbering`], (4.13)) and `p` is the 1-based port. It is
//! injective (Prop. 4.14), so [`HashedAim::to_aim`] gives back the eAIM.
//!
//! ```
//! use modrob_aim::{Aim, hashed::{HashedAim, TypeNumbering}};
//! let aim = Aim::parse("10 5 1 L\n0 1 0 B\n9 0 0 L\n0 0 2 B\nC C R 0").unwrap(); // (4.6)
//! let numbering = TypeNumbering::new(&["L", "B"], &["R", "C", "P", "H"]).unwrap(); // (4.13)
//! let hashed = HashedAim::from_aim(&aim, &numbering).unwrap();
//! // (4.14) as Def. 4.15 defines it (the printed (4.14) is a misprint, erratum 2).
//! assert_eq!(hashed.matrix(), &[vec![82, 42, 8], vec![0, 11, 0], vec![74, 0, 0], vec![0, 0, 17]]);
//! assert_eq!(hashed.to_aim().unwrap(), aim);
//! // Example 5.8, (5.24).
//! assert_eq!(hashed.ev_list().to_string(), "{{(1, 1), (1, 2), (1, 3)}, {(2, 2)}, {(3, 1)}, {(4, 3)}}");
//! ```

use crate::aim::{Aim, End, Entry};
use crate::catalog::Catalog;
use crate::error::AimError;
use crate::name::TypeName;
use std::fmt;

/// The numbering of link and joint types from 0, as in (4.13): link type `links[l]`
/// is Type-`l`, joint type `joints[j]` is Type-`j`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TypeNumbering {
    links: Vec<TypeName>,
    joints: Vec<TypeName>,
}

impl TypeNumbering {
    /// A numbering in the order given; the names must be distinct and each list
    /// non-empty.
    pub fn new<S: AsRef<str>>(links: &[S], joints: &[S]) -> Result<Self, AimError> {
        let own = |v: &[S]| {
            v.iter()
                .map(|s| TypeName::from(s.as_ref()))
                .collect::<Vec<_>>()
        };
        let (links, joints) = (own(links), own(joints));
        for (what, v) in [("link", &links), ("joint", &joints)] {
            if v.is_empty() {
                return Err(AimError::Numbering(format!("no {what} types given")));
            }
            for (i, a) in v.iter().enumerate() {
                if v[..i].contains(a) {
                    return Err(AimError::Numbering(format!(
                        "{what} type `{a}` is numbered twice"
                    )));
                }
            }
        }
        Ok(TypeNumbering { links, joints })
    }

    /// The catalog's types in catalog order (the thesis catalog: L, B, FB and R, P,
    /// H, C, Rl).
    pub fn from_catalog(catalog: &Catalog) -> Self {
        TypeNumbering {
            links: catalog.links.iter().map(|l| (&l.name).into()).collect(),
            joints: catalog.joints.iter().map(|j| (&j.name).into()).collect(),
        }
    }

    /// `N_v`, the number of link types.
    pub fn link_type_count(&self) -> usize {
        self.links.len()
    }

    /// `N_e`, the number of joint types.
    pub fn joint_type_count(&self) -> usize {
        self.joints.len()
    }

    /// The link type names, Type-0 first.
    pub fn link_types(&self) -> &[TypeName] {
        &self.links
    }

    /// The joint type names, Type-0 first.
    pub fn joint_types(&self) -> &[TypeName] {
        &self.joints
    }

    /// The number of link type `name`.
    pub fn link_number(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l == name)
    }

    /// The number of joint type `name`.
    pub fn joint_number(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|l| l == name)
    }

    /// The assembly hash function (Def. 4.13, eq. 4.9) `h(l, j, p) = (p·N_e + j)·N_v + l`
    /// of link type `l`, joint type `j` and 1-based port `p`; `None` on overflow.
    pub fn hash(&self, l: usize, j: usize, p: usize) -> Option<u64> {
        let (nv, ne) = (self.links.len() as u64, self.joints.len() as u64);
        (p as u64)
            .checked_mul(ne)?
            .checked_add(j as u64)?
            .checked_mul(nv)?
            .checked_add(l as u64)
    }

    /// The inverse of [`TypeNumbering::hash`] (Prop. 4.14): `(l, j, p)` with `p ≥ 1`,
    /// or `None` for a value no connection hashes to (`p = 0`).
    pub fn unhash(&self, h: u64) -> Option<(usize, usize, usize)> {
        let (nv, ne) = (self.links.len() as u64, self.joints.len() as u64);
        let l = h % nv;
        let j = (h / nv) % ne;
        let p = h / nv / ne;
        (p >= 1).then_some((l as usize, j as usize, p as usize))
    }
}

/// A hashed AIM `A*` (Def. 4.15): the `m × n` matrix of assembly hashes, with the
/// numbering that decodes it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HashedAim {
    matrix: Vec<Vec<u64>>,
    numbering: TypeNumbering,
}

impl HashedAim {
    /// Def. 4.15: `a*_ij = h(a_{i,n+1}, a_{m+1,j}, a_ij)` for every non-zero `a_ij`,
    /// 0 elsewhere. Fails when a type is not numbered, or when an end carries a keyed
    /// orientation, for which the hashed AIM has no place.
    pub fn from_aim(aim: &Aim, numbering: &TypeNumbering) -> Result<Self, AimError> {
        let (m, n) = (aim.link_count(), aim.joint_count());
        let mut matrix = vec![vec![0u64; n]; m];
        let numbered = |what: &str, name: &str| {
            AimError::Numbering(format!(
                "{what} type `{name}` has no number; the numbering has {}",
                match what {
                    "link" => numbering.links.join(", "),
                    _ => numbering.joints.join(", "),
                }
            ))
        };
        let link_numbers = aim
            .link_types()
            .iter()
            .map(|t| numbering.link_number(t).ok_or_else(|| numbered("link", t)))
            .collect::<Result<Vec<_>, _>>()?;
        for (j, pair) in aim.all_ends().iter().enumerate() {
            let jt = &aim.joint_types()[j];
            let jn = numbering
                .joint_number(jt)
                .ok_or_else(|| numbered("joint", jt))?;
            for e in pair {
                if e.entry.orientation.is_some() {
                    return Err(AimError::Orientation {
                        row: e.link + 1,
                        column: j + 1,
                        problem: "a keyed orientation cannot be stored in a hashed AIM (Def. 4.15 hashes the port only)".into(),
                    });
                }
                let h = numbering
                    .hash(link_numbers[e.link], jn, e.entry.port + 1)
                    .ok_or_else(|| AimError::Numbering("the hash overflows 64 bits".into()))?;
                matrix[e.link][j] = h;
            }
        }
        Ok(HashedAim {
            matrix,
            numbering: numbering.clone(),
        })
    }

    /// A hashed AIM from its matrix; checks that it decodes ([`HashedAim::to_aim`]).
    pub fn from_matrix(matrix: Vec<Vec<u64>>, numbering: &TypeNumbering) -> Result<Self, AimError> {
        let h = HashedAim {
            matrix,
            numbering: numbering.clone(),
        };
        h.to_aim()?;
        Ok(h)
    }

    /// The matrix, row by row.
    pub fn matrix(&self) -> &[Vec<u64>] {
        &self.matrix
    }

    /// The numbering it was made with.
    pub fn numbering(&self) -> &TypeNumbering {
        &self.numbering
    }

    /// The eAIM it encodes (the 1-to-1 correspondence after Def. 4.15). Every column
    /// needs exactly two non-zero entries with one joint type; every row at least one
    /// entry, all with one link type (a row without joints does not say its type).
    pub fn to_aim(&self) -> Result<Aim, AimError> {
        let m = self.matrix.len();
        if m == 0 {
            return Err(AimError::Empty);
        }
        let n = self.matrix[0].len();
        for (i, r) in self.matrix.iter().enumerate() {
            if r.len() != n {
                return Err(AimError::Ragged {
                    row: i + 1,
                    line: 0,
                    found: r.len(),
                    expected: n,
                });
            }
        }
        let nb = &self.numbering;
        let mut link_of: Vec<Option<(usize, usize)>> = vec![None; m]; // (type, column seen)
        let mut joints = Vec::with_capacity(n);
        let mut ends = Vec::with_capacity(n);
        for j in 0..n {
            let mut col: Vec<End> = Vec::new();
            let mut joint_type: Option<(usize, usize)> = None;
            for (i, row) in self.matrix.iter().enumerate() {
                let v = row[j];
                if v == 0 {
                    continue;
                }
                let bad = |problem: String| AimError::Hashed {
                    row: i + 1,
                    column: j + 1,
                    value: v,
                    problem,
                };
                let (l, jt, p) = nb.unhash(v).ok_or_else(|| {
                    bad(format!(
                        "decodes to port 0 (entries below N_v·N_e = {} are no hash)",
                        nb.links.len() * nb.joints.len()
                    ))
                })?;
                match link_of[i] {
                    Some((l0, c)) if l0 != l => {
                        return Err(bad(format!(
                            "says link type `{}`, but column {} says `{}`",
                            nb.links[l],
                            c + 1,
                            nb.links[l0]
                        )))
                    }
                    Some(_) => {}
                    None => link_of[i] = Some((l, j)),
                }
                match joint_type {
                    Some((j0, r)) if j0 != jt => {
                        return Err(bad(format!(
                            "says joint type `{}`, but row {} says `{}`",
                            nb.joints[jt],
                            r + 1,
                            nb.joints[j0]
                        )))
                    }
                    Some(_) => {}
                    None => joint_type = Some((jt, i)),
                }
                col.push(End {
                    link: i,
                    entry: Entry {
                        port: p - 1,
                        orientation: None,
                    },
                });
            }
            if col.len() != 2 {
                return Err(AimError::JointEnds {
                    column: j + 1,
                    rows: col.iter().map(|e| e.link + 1).collect(),
                });
            }
            joints.push(nb.joints[joint_type.map_or(0, |t| t.0)].clone());
            ends.push([col[0], col[1]]);
        }
        let mut links = Vec::with_capacity(m);
        for (i, l) in link_of.iter().enumerate() {
            match l {
                Some((l, _)) => links.push(nb.links[*l].clone()),
                None => {
                    return Err(AimError::Hashed {
                        row: i + 1,
                        column: 1,
                        value: 0,
                        problem:
                            "the row has no joint, so the hashed AIM does not say the link's type"
                                .into(),
                    })
                }
            }
        }
        Aim::new(links, joints, ends)
    }

    /// The edge-vertex adjacency list of Def. 5.7.
    pub fn ev_list(&self) -> EvList {
        EvList {
            lists: self
                .matrix
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    r.iter()
                        .enumerate()
                        .filter(|(_, v)| **v != 0)
                        .map(|(j, _)| (i, j))
                        .collect()
                })
                .collect(),
        }
    }

    /// The dyad vector of joint `joint` from link `from` in hashed form, `(a*_ik,
    /// a*_jk)` (after (5.14): the two entries suffice, the types being coded in them).
    pub fn dyad(&self, joint: usize, from: usize) -> Result<(u64, u64), AimError> {
        let col: Vec<(usize, u64)> = self
            .matrix
            .iter()
            .enumerate()
            .filter_map(|(i, r)| r.get(joint).filter(|v| **v != 0).map(|v| (i, *v)))
            .collect();
        match col.as_slice() {
            [a, b] if a.0 == from => Ok((a.1, b.1)),
            [a, b] if b.0 == from => Ok((b.1, a.1)),
            [_, _] => Err(AimError::Argument(format!(
                "joint e{} is not attached to link v{}",
                joint + 1,
                from + 1
            ))),
            _ => Err(AimError::JointEnds {
                column: joint + 1,
                rows: col.iter().map(|c| c.0 + 1).collect(),
            }),
        }
    }
}

impl fmt::Display for HashedAim {
    /// The matrix, entries right-aligned, one row per line.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let w = self
            .matrix
            .iter()
            .flatten()
            .map(|v| v.to_string().len())
            .max()
            .unwrap_or(1);
        for r in &self.matrix {
            let cells: Vec<String> = r.iter().map(|v| format!("{v:>w$}")).collect();
            writeln!(f, "{}", cells.join(" "))?;
        }
        Ok(())
    }
}

/// An edge-vertex adjacency list (Def. 5.7): for every link `v_i`, the adjacency
/// indices `(i, j)` of the non-zero entries of row `i`, in column order (0-based
/// here; printed 1-based as (5.24)).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EvList {
    /// `lists[i]` holds the 0-based `(i, j)` of row `i`.
    pub lists: Vec<Vec<(usize, usize)>>,
}

impl fmt::Display for EvList {
    /// As (5.24): `{{(1, 1), (1, 2), (1, 3)}, {(2, 2)}, …}`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let lists: Vec<String> = self
            .lists
            .iter()
            .map(|l| {
                let pairs: Vec<String> = l
                    .iter()
                    .map(|(i, j)| format!("({}, {})", i + 1, j + 1))
                    .collect();
                format!("{{{}}}", pairs.join(", "))
            })
            .collect();
        write!(f, "{{{}}}", lists.join(", "))
    }
}

/// The dyad vector of (5.14): the five entries of the eAIM that describe joint `e_k`
/// between predecessor link `v_i` and successor link `v_j`, `(a_ik, a_i,n+1, a_jk,
/// a_j,n+1, a_m+1,k)` — the two ports, the two link types and the joint type.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DyadVector {
    /// The 0-based joint `k`.
    pub joint: usize,
    /// The predecessor's end: link `i` and `a_ik`.
    pub predecessor: End,
    /// The successor's end: link `j` and `a_jk`.
    pub successor: End,
    /// `a_i,n+1`.
    pub predecessor_type: TypeName,
    /// `a_j,n+1`.
    pub successor_type: TypeName,
    /// `a_m+1,k`.
    pub joint_type: TypeName,
}

impl fmt::Display for DyadVector {
    /// As (5.14), 1-based: `(a_ik, a_in, a_jk, a_jn, a_(n+1)k)`, e.g. `(10, L, 9, L, C)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = |e: &End| match e.entry.orientation {
            None => (e.entry.port + 1).to_string(),
            Some(s) => format!("{}/{}", e.entry.port + 1, s + 1),
        };
        write!(
            f,
            "({}, {}, {}, {}, {})",
            e(&self.predecessor),
            self.predecessor_type,
            e(&self.successor),
            self.successor_type,
            self.joint_type
        )
    }
}

impl Aim {
    /// The edge-vertex adjacency list (Def. 5.7) of the AIM: the same for the AIM and
    /// its hashed AIM, since both have the same non-zero entries.
    pub fn ev_list(&self) -> EvList {
        let mut lists = vec![Vec::new(); self.link_count()];
        for (j, pair) in self.all_ends().iter().enumerate() {
            for e in pair {
                lists[e.link].push((e.link, j));
            }
        }
        EvList { lists }
    }

    /// The dyad vector (5.14) of joint `joint` with link `from` as predecessor (both
    /// 0-based).
    pub fn dyad(&self, joint: usize, from: usize) -> Result<DyadVector, AimError> {
        let pair = self.ends(joint).ok_or_else(|| {
            AimError::Argument(format!(
                "joint e{} does not exist; the AIM has {}",
                joint + 1,
                self.joint_count()
            ))
        })?;
        let (p, s) = match pair {
            [a, b] if a.link == from => (*a, *b),
            [a, b] if b.link == from => (*b, *a),
            _ => {
                return Err(AimError::Argument(format!(
                    "joint e{} is not attached to link v{}",
                    joint + 1,
                    from + 1
                )))
            }
        };
        Ok(DyadVector {
            joint,
            predecessor: p,
            successor: s,
            predecessor_type: self.link_types()[p.link].clone(),
            successor_type: self.link_types()[s.link].clone(),
            joint_type: self.joint_types()[joint].clone(),
        })
    }

    /// Every dyad vector (5.14) of a tree, directed away from `base` (0-based), in
    /// the breadth-first order of `TreeRobotKinematics` (5.1.3): the joints of the
    /// base in column order, then those of its successors.
    pub fn dyads_from(&self, base: usize) -> Result<Vec<DyadVector>, AimError> {
        if base >= self.link_count() {
            return Err(AimError::Argument(format!(
                "link v{} does not exist; the AIM has {}",
                base + 1,
                self.link_count()
            )));
        }
        self.check_tree()?;
        let ev = self.ev_list();
        let mut seen = vec![false; self.link_count()];
        seen[base] = true;
        let mut queue = std::collections::VecDeque::from([base]);
        let mut out = Vec::with_capacity(self.joint_count());
        while let Some(v) = queue.pop_front() {
            for &(_, j) in &ev.lists[v] {
                let d = self.dyad(j, v)?;
                if !seen[d.successor.link] {
                    seen[d.successor.link] = true;
                    queue.push_back(d.successor.link);
                    out.push(d);
                }
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eaim_4_6() -> Aim {
        Aim::parse("10 5 1 L\n0 1 0 B\n9 0 0 L\n0 0 2 B\nC C R 0").unwrap()
    }

    fn numbering_4_13() -> TypeNumbering {
        TypeNumbering::new(&["L", "B"], &["R", "C", "P", "H"]).unwrap()
    }

    /// (4.14) as Def. 4.15 defines it, the hashed AIM of (4.6) under (4.13), with
    /// entry (`row`, `column`) (1-based) set to `value`.
    fn hashed_4_14_with(row: usize, column: usize, value: u64) -> Vec<Vec<u64>> {
        let mut m = HashedAim::from_aim(&eaim_4_6(), &numbering_4_13())
            .unwrap()
            .matrix()
            .to_vec();
        m[row - 1][column - 1] = value;
        m
    }

    /// Example 4.16 itself is tested in `tests/aim_thesis.rs`.
    #[test]
    fn printed_4_14_is_not_the_hashed_4_6() {
        // The printed (4.14) is p·N_e + j·N_v + l (erratum 2) and does not decode as
        // the eAIM (4.6).
        let printed = vec![
            vec![42, 22, 4],
            vec![0, 7, 0],
            vec![38, 0, 0],
            vec![0, 0, 9],
        ];
        let decoded = HashedAim::from_matrix(printed, &numbering_4_13()).map(|h| h.to_aim());
        assert!(!matches!(decoded, Ok(Ok(ref a)) if *a == eaim_4_6()));
    }

    #[test]
    fn hash_is_injective_on_small_ranges() {
        let nb = numbering_4_13();
        let mut seen = std::collections::HashSet::new();
        for l in 0..2 {
            for j in 0..4 {
                for p in 1..=12 {
                    let h = nb.hash(l, j, p).unwrap();
                    assert!(seen.insert(h));
                    assert_eq!(nb.unhash(h), Some((l, j, p)));
                }
            }
        }
        assert_eq!(nb.unhash(3), None);
    }

    #[test]
    fn bad_hashed_matrices() {
        let nb = numbering_4_13();
        // 9 = (1·4 + 0)·2 + 1: link type B in row 1, but column 1 says L.
        let e = HashedAim::from_matrix(hashed_4_14_with(1, 3, 9), &nb).unwrap_err();
        assert!(matches!(
            e,
            AimError::Hashed {
                row: 1,
                column: 3,
                value: 9,
                ..
            }
        ));
        // Joint e1 keeps one end.
        let e = HashedAim::from_matrix(hashed_4_14_with(3, 1, 0), &nb).unwrap_err();
        assert_eq!(
            e,
            AimError::JointEnds {
                column: 1,
                rows: vec![1]
            }
        );
        // 40 = (5·4 + 0)·2 + 0: joint type R in row 1, but row 2 says C.
        let e = HashedAim::from_matrix(hashed_4_14_with(1, 2, 40), &nb).unwrap_err();
        assert!(matches!(
            e,
            AimError::Hashed {
                row: 2,
                column: 2,
                ..
            }
        ));
        let e = HashedAim::from_matrix(vec![vec![5]], &nb).unwrap_err();
        assert!(matches!(
            e,
            AimError::Hashed {
                row: 1,
                column: 1,
                value: 5,
                ..
            }
        ));
    }

    #[test]
    fn ev_list_and_dyads() {
        let a = eaim_4_6();
        let h = HashedAim::from_aim(&a, &numbering_4_13()).unwrap();
        assert_eq!(a.ev_list(), h.ev_list());
        assert_eq!(
            a.ev_list().to_string(),
            "{{(1, 1), (1, 2), (1, 3)}, {(2, 2)}, {(3, 1)}, {(4, 3)}}"
        );
        let d = a.dyad(0, 0).unwrap();
        assert_eq!(d.to_string(), "(10, L, 9, L, C)");
        assert_eq!(a.dyad(0, 2).unwrap().to_string(), "(9, L, 10, L, C)");
        assert!(a.dyad(0, 1).is_err());
        assert_eq!(h.dyad(0, 0).unwrap(), (82, 74));
        assert_eq!(h.dyad(2, 3).unwrap(), (17, 8));
        let ds = a.dyads_from(3).unwrap();
        let s: Vec<String> = ds.iter().map(|d| d.to_string()).collect();
        assert_eq!(
            s,
            ["(2, B, 1, L, R)", "(10, L, 9, L, C)", "(5, L, 1, B, C)"]
        );
    }
}

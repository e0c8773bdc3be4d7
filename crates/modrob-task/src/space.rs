//! The search space (6.3, 6.5.1): the structure specification (DOF, topology,
//! inventory, MAP), the distinct configurations of RobotEnumerate, and the
//! assembly strings that code them.
//!
//! A configuration is what RobotEnumerate streams: a specialised tree (the type
//! assignment of Step 3) and one distinct-pattern index per link (Step 5a). An
//! assembly string (6.5.1) codes, for each link along the chain from the base, the
//! joint type leading to it (`l₁` bits), its link type (`l₂` bits) and its
//! distinct-pattern index (`l₃` bits on intermediate links, `l₄` on the end link);
//! substrings of width 0 are left out (one joint type, one link type, the base's one
//! attachment). Codes beyond the number of types or patterns map to no AIM.

use crate::acef::Acef;
use crate::error::TaskError;
use modrob_aim::enumerate::{Enumeration, Inventory, SpecialisedTree, Topology};
use modrob_aim::{Aim, Catalog};
use num_bigint::BigUint;
use std::collections::HashMap;

/// The structure specification (6.3): inventory (which fixes the DOF), topology and
/// whether the MAP's rules also prune the enumeration.
#[derive(Clone, Debug)]
pub struct Structure {
    /// The modules: links (without the base), joints, and the fixed base.
    pub inventory: Inventory,
    /// The DOF asked for (6.3.1); checked against the joints' DOFs when given.
    pub dof: Option<usize>,
    /// When true, RobotEnumerate lists only patterns the MAP allows, so every
    /// configuration has Φ = 1 and the assembly strings are shorter; when false the
    /// space holds every distinct pattern and Φ filters (the thesis' GA, Fig. 6.8).
    pub prune: bool,
}

impl Structure {
    /// Example 6.6's structure: a fixed base FB, three prisms L, three R joints.
    pub fn example_6_6() -> Self {
        Structure::serial_r(3)
    }

    /// A fixed-base serial robot of `dof` R joints and `dof` prisms L on base FB.
    pub fn serial_r(dof: usize) -> Self {
        Structure {
            inventory: Inventory {
                links: vec!["L".into(); dof],
                joints: vec!["R".into(); dof],
                base: Some("FB".into()),
                base_port: None,
            },
            dof: Some(dof),
            prune: true,
        }
    }
}

/// One assembly configuration: specialised tree `tree` and the distinct-pattern
/// index of every vertex (the tuple of RobotEnumerate).
#[derive(
    Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct Configuration {
    /// Index of the specialised tree.
    pub tree: usize,
    /// Pattern index of each vertex (the base first).
    pub patterns: Vec<usize>,
}

/// One field of an assembly string.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Field {
    /// Joint type leading to chain position `i` (1-based position).
    Joint(usize),
    /// Link type at chain position `i`.
    Link(usize),
    /// Pattern index at chain position `i` (0 = the base).
    Pattern(usize),
}

/// A task-optimal configuration problem: the ACEF and the space it is maximised over.
pub struct Problem<'c> {
    acef: Acef<'c>,
    enumeration: Enumeration<'c>,
    trees: Vec<SpecialisedTree>,
    /// Vertices of each tree along the chain from the base.
    chains: Vec<Vec<usize>>,
    /// Edge between chain positions i−1 and i, per tree (entry 0 unused).
    chain_edges: Vec<Vec<usize>>,
    joint_names: Vec<String>,
    link_names: Vec<String>,
    by_types: HashMap<(Vec<String>, Vec<String>), usize>,
    fields: Vec<(Field, usize)>,
    known: HashMap<Configuration, f64>,
}

fn bits(n: usize) -> usize {
    if n <= 1 {
        0
    } else {
        (usize::BITS - (n - 1).leading_zeros()) as usize
    }
}

impl<'c> Problem<'c> {
    /// The problem of maximising `acef` over the configurations of `structure`.
    ///
    /// Errors: a DOF that does not match the joints, unknown module names, a robot
    /// that is not fixed-base serial (the ACEF of 6.4), an empty space.
    pub fn new(acef: Acef<'c>, structure: &Structure) -> Result<Self, TaskError> {
        let catalog: &'c Catalog = acef.catalog();
        let inv = &structure.inventory;
        let mut dof = 0;
        for j in &inv.joints {
            dof += catalog
                .joint(j)
                .map_err(modrob_aim::enumerate::EnumerateError::from)?
                .kind
                .dof();
        }
        if let Some(d) = structure.dof {
            if d != dof {
                return Err(TaskError::Dof {
                    dof: d,
                    inventory: dof,
                    joints: inv.joints.clone(),
                });
            }
        }
        if inv.base.is_none() {
            return Err(TaskError::Structure("no fixed base given".into()));
        }
        let no_rules: Vec<Box<dyn modrob_aim::rules::PatternRule>> = Vec::new();
        let rules = if structure.prune {
            acef.preference().rules()
        } else {
            &no_rules[..]
        };
        let enumeration = Enumeration::new(catalog, inv, &Topology::Serial, rules, false)?;
        let trees: Vec<SpecialisedTree> = (0..enumeration.specialised_tree_count())
            .filter_map(|k| enumeration.specialised_tree(k))
            .collect();
        if trees.is_empty() || trees.iter().all(|t| t.pattern_counts.contains(&0)) {
            return Err(TaskError::EmptySpace);
        }
        let mut chains = Vec::new();
        let mut chain_edges = Vec::new();
        for t in &trees {
            let n = t.links.len();
            let mut adj = vec![Vec::new(); n];
            for (e, &(a, b)) in t.edges.iter().enumerate() {
                adj[a].push((b, e));
                adj[b].push((a, e));
            }
            let mut chain = vec![0usize];
            let mut edges = vec![usize::MAX];
            let mut prev = usize::MAX;
            let mut v = 0;
            while let Some(&(w, e)) = adj[v].iter().find(|(w, _)| *w != prev) {
                chain.push(w);
                edges.push(e);
                prev = v;
                v = w;
            }
            if chain.len() != n {
                return Err(TaskError::Structure(
                    "a specialised tree is not a path from the base".into(),
                ));
            }
            chains.push(chain);
            chain_edges.push(edges);
        }
        let mut joint_names: Vec<String> = Vec::new();
        for j in &inv.joints {
            if !joint_names.contains(j) {
                joint_names.push(j.clone());
            }
        }
        let base = inv.base.clone().unwrap_or_default();
        let mut link_names: Vec<String> = Vec::new();
        for l in inv.links.iter().filter(|l| **l != base) {
            if !link_names.contains(l) {
                link_names.push(l.clone());
            }
        }
        let mut by_types = HashMap::new();
        for (k, t) in trees.iter().enumerate() {
            let links: Vec<String> = chains[k].iter().map(|&v| t.links[v].to_string()).collect();
            let joints: Vec<String> = chain_edges[k][1..]
                .iter()
                .map(|&e| t.joints[e].to_string())
                .collect();
            by_types.entry((links, joints)).or_insert(k);
        }
        let n = trees[0].links.len();
        let (l1, l2) = (bits(joint_names.len()), bits(link_names.len()));
        let mut fields = Vec::new();
        let base_width = bits(trees.iter().map(|t| t.pattern_counts[0]).max().unwrap_or(1));
        if base_width > 0 {
            fields.push((Field::Pattern(0), base_width));
        }
        for i in 1..n {
            if l1 > 0 {
                fields.push((Field::Joint(i), l1));
            }
            if l2 > 0 {
                fields.push((Field::Link(i), l2));
            }
            let w = bits(
                trees
                    .iter()
                    .zip(&chains)
                    .map(|(t, c)| t.pattern_counts[c[i]])
                    .max()
                    .unwrap_or(1),
            );
            if w > 0 {
                fields.push((Field::Pattern(i), w));
            }
        }
        Ok(Problem {
            acef,
            enumeration,
            trees,
            chains,
            chain_edges,
            joint_names,
            link_names,
            by_types,
            fields,
            known: HashMap::new(),
        })
    }

    /// Remembers Ψ of configurations already evaluated (e.g. by
    /// [`crate::search::exhaustive_all`]), so that repeated searches over the same
    /// problem — a GA's success rate over many seeds — do not solve the same IKs
    /// again. [`Problem::fitness`] returns a remembered value as it is; searches still
    /// count each configuration they ask for as one evaluation.
    pub fn remember(&mut self, values: impl IntoIterator<Item = (Configuration, f64)>) {
        self.known.extend(values);
    }

    /// The ACEF.
    pub fn acef(&self) -> &Acef<'c> {
        &self.acef
    }

    /// The RobotEnumerate space.
    pub fn enumeration(&self) -> &Enumeration<'c> {
        &self.enumeration
    }

    /// The number of distinct configurations (RobotEnumerate's count, Section 4.3),
    /// without listing them.
    pub fn size(&self) -> BigUint {
        self.enumeration.count().distinct
    }

    /// Every distinct configuration, in RobotEnumerate's order.
    pub fn configurations(&self) -> Vec<Configuration> {
        let mut out = Vec::new();
        self.enumeration.for_each_tuple(|k, t| {
            out.push(Configuration {
                tree: k,
                patterns: t.to_vec(),
            })
        });
        out
    }

    /// The AIM of `c`.
    pub fn aim(&self, c: &Configuration) -> Result<Aim, TaskError> {
        self.check(c)?;
        Ok(self.enumeration.aim(c.tree, &c.patterns)?)
    }

    fn check(&self, c: &Configuration) -> Result<(), TaskError> {
        let ok = self.trees.get(c.tree).is_some_and(|t| {
            t.pattern_counts.len() == c.patterns.len()
                && c.patterns.iter().zip(&t.pattern_counts).all(|(p, n)| p < n)
        });
        if ok {
            Ok(())
        } else {
            Err(TaskError::Structure(format!(
                "configuration {c:?} is not in the space"
            )))
        }
    }

    /// Ψ of configuration `c`, eq. (6.5).
    pub fn fitness(&self, c: &Configuration) -> Result<f64, TaskError> {
        if let Some(&v) = self.known.get(c) {
            return Ok(v);
        }
        self.acef.psi(&self.aim(c)?)
    }

    /// The length of an assembly string, `n·l₁ + n·l₂ + (n−1)·l₃ + l₄` (6.5.1).
    pub fn string_length(&self) -> usize {
        self.fields.iter().map(|f| f.1).sum()
    }

    /// The specialised trees of the space.
    pub fn trees(&self) -> &[SpecialisedTree] {
        &self.trees
    }

    /// The assembly string of `c` (6.5.1), most significant bit first in each field.
    pub fn encode(&self, c: &Configuration) -> Result<Vec<bool>, TaskError> {
        self.check(c)?;
        let t = &self.trees[c.tree];
        let chain = &self.chains[c.tree];
        let mut out = Vec::with_capacity(self.string_length());
        for &(f, w) in &self.fields {
            let value = match f {
                Field::Joint(i) => {
                    let name = &t.joints[self.chain_edges[c.tree][i]];
                    self.joint_names.iter().position(|x| x == name).unwrap_or(0)
                }
                Field::Link(i) => {
                    let name = &t.links[chain[i]];
                    self.link_names.iter().position(|x| x == name).unwrap_or(0)
                }
                Field::Pattern(i) => c.patterns[chain[i]],
            };
            for b in (0..w).rev() {
                out.push((value >> b) & 1 == 1);
            }
        }
        Ok(out)
    }

    /// The configuration an assembly string codes, or `None` when it maps to no AIM
    /// (a type code or pattern code beyond those that exist, 6.5.1).
    pub fn decode(&self, s: &[bool]) -> Option<Configuration> {
        if s.len() != self.string_length() {
            return None;
        }
        let n = self.trees[0].links.len();
        let base = self.trees[0].links[0].to_string();
        let mut links = vec![base];
        links.resize(n, self.link_names.first().cloned().unwrap_or_default());
        let mut joints = vec![self.joint_names.first().cloned().unwrap_or_default(); n - 1];
        let mut codes = vec![0usize; n];
        let mut pos = 0;
        for &(f, w) in &self.fields {
            let v = s[pos..pos + w]
                .iter()
                .fold(0usize, |acc, &b| (acc << 1) | usize::from(b));
            pos += w;
            match f {
                Field::Joint(i) => joints[i - 1] = self.joint_names.get(v)?.clone(),
                Field::Link(i) => links[i] = self.link_names.get(v)?.clone(),
                Field::Pattern(i) => codes[i] = v,
            }
        }
        let &k = self.by_types.get(&(links, joints))?;
        let t = &self.trees[k];
        let mut patterns = vec![0usize; n];
        for (i, &v) in self.chains[k].iter().enumerate() {
            if codes[i] >= t.pattern_counts[v] {
                return None;
            }
            patterns[v] = codes[i];
        }
        Some(Configuration { tree: k, patterns })
    }
}

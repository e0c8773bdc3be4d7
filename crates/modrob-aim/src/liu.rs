//! Liu's serial assembly rules over a module database, as Timor-python's
//! `Science2019` iterator implements them (Althoff et al., *Science Robotics* 2019):
//! a chain base → (links) → joint → links → joint → … → joint → (links) →
//! end-effector, every module attached by its female (proximal) connector to the
//! male (distal) connector of the one before; between `min_dof` and `max_dof` joints
//! (a module with two joints counts two); between `min_links_between_joints` and
//! `max_links_between_joints` links between two joint modules; at most
//! `max_links_before_first_joint` links after the base and
//! `max_links_after_last_joint` before the end-effector.
//!
//! [`LiuSpace::count`] gives `len(Science2019(db, …))` by dynamic programming over
//! (last joint module, degrees of freedom so far) instead of listing joint
//! sequences; [`LiuSpace::for_each`] lists the assemblies (as module-ID chains) in
//! Timor's order — links fastest, then joint sequences, end-effectors, bases.
//! [`LiuRules::distinct`] counts the robots that are different as hardware: the same
//! count over the database with modules that are equal in everything but their IDs
//! and header merged into one (the rules depend on connectors only, so the listing
//! maps onto the merged listing and the image's size is the merged count).
//! [`LiuSpace::distinct_robots`] counts the assemblies that are distinct robots up to
//! module symmetry by canonical forms, as [`crate::canon`] does for the thesis'
//! modules: each module of a chain replaced by its hardware class and its two
//! connectors (in, out) by the least image of the pair under the module's rotation
//! group ([`Module::rotation_group`]); the count is that of distinct forms over the
//! listing.

use crate::module::{Gender, Module, ModuleDb, Role};
use std::collections::{HashMap, HashSet};

/// The most assemblies [`LiuSpace::distinct_robots`] lists to count canonical forms;
/// past it the count is the merged database's (equal to it when every module's
/// rotation group fixes its connectors, as in every space Liu's rules accept).
pub const DISTINCT_LISTING_LIMIT: u128 = 2_000;

/// How [`LiuSpace::distinct_robots`] arrived at its count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DistinctMethod {
    /// Distinct canonical forms over the listing.
    CanonicalForms,
    /// The count over the database with identical modules merged, which equals the
    /// number of canonical forms because every module's rotation group fixes both of
    /// its connectors (checked); used above [`DISTINCT_LISTING_LIMIT`].
    MergedModules,
}

impl DistinctMethod {
    /// A name for JSON and text output.
    pub fn as_str(self) -> &'static str {
        match self {
            DistinctMethod::CanonicalForms => "canonical forms of the listed assemblies",
            DistinctMethod::MergedModules => {
                "count over the database with identical modules merged (every module's rotation group fixes its connectors)"
            }
        }
    }
}

/// One module of a chain in canonical form: its hardware class and its (in, out)
/// connectors, the least image of the pair under its rotation group (`usize::MAX`
/// for the base's in and the end-effector's out, which are not attached to a module
/// of the chain).
pub type CanonicalModule = (usize, usize, usize);

/// The most link chains between two joints that the rules set up, counted before
/// they are built as `Σ links^len` over the allowed lengths: each is held in memory
/// (Timor refuses `links^max_links_between_joints > 1e8`; modrob, which keeps a
/// vector per chain, refuses past 10⁶).
pub const MAX_LINK_COMBINATIONS: f64 = 1e6;

/// The most degrees of freedom the rules take (Timor lists `joints^max_dof` joint
/// sequences; modrob counts without listing, but a chain is a robot).
pub const MAX_DOF: usize = 64;

/// Liu's rule parameters, with Timor's defaults.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LiuRules {
    /// Fewest joints (default 0).
    pub min_dof: usize,
    /// Most joints (default 6).
    pub max_dof: usize,
    /// Fewest links between two joint modules (default 0).
    pub min_links_between_joints: usize,
    /// Most links between two joint modules (default 3).
    pub max_links_between_joints: usize,
    /// Most links between the base and the first joint (default 0).
    pub max_links_before_first_joint: usize,
    /// Most links between the last joint and the end-effector (default 0).
    pub max_links_after_last_joint: usize,
}

impl Default for LiuRules {
    fn default() -> Self {
        LiuRules {
            min_dof: 0,
            max_dof: 6,
            min_links_between_joints: 0,
            max_links_between_joints: 3,
            max_links_before_first_joint: 0,
            max_links_after_last_joint: 0,
        }
    }
}

/// One block of the listing ([`LiuSpace::blocks`]): an augmented base, an augmented
/// end-effector (indices into the space's lists of them) and the joint modules between
/// them (database indices), with every choice of links between the joints.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LiuBlock {
    /// Index of the augmented base (the base and the links after it).
    pub base: usize,
    /// Index of the augmented end-effector (the links before it and the end-effector).
    pub eef: usize,
    /// The joint modules in order.
    pub joints: Vec<usize>,
}

/// The prepared rules over one database: Timor's tables, by module index.
#[derive(Clone, Debug)]
pub struct LiuSpace<'d> {
    db: &'d ModuleDb,
    rules: LiuRules,
    joint_dof: Vec<usize>,
    joints: Vec<usize>,
    /// `connects[a]` ∋ `b`: `a`'s male connector mates `b`'s female one.
    connects: Vec<HashSet<usize>>,
    /// Per (parent joint, child joint): the link chains allowed between them.
    between: HashMap<(usize, usize), Vec<Vec<usize>>>,
    bases: Vec<Vec<usize>>,
    eefs: Vec<Vec<usize>>,
    can_attach_base: HashSet<usize>,
    can_attach_eef: HashSet<usize>,
}

fn sorted_by_id(db: &ModuleDb, role: Role) -> Vec<usize> {
    let mut v: Vec<usize> = (0..db.modules.len())
        .filter(|&i| db.modules[i].role() == role)
        .collect();
    v.sort_by(|&a, &b| db.modules[a].id().cmp(db.modules[b].id()));
    v
}

/// Why Timor's strict classification would refuse `m`, if it would.
fn classification_problem(m: &Module) -> Option<String> {
    let n_con = m.connectors().count();
    let ok = match m.role() {
        Role::Base => {
            m.bodies.len() == 1
                && m.joints.is_empty()
                && n_con == 2
                && !m.connectors().all(|(_, c)| c.mating.kind == "base")
        }
        Role::EndEffector => m.bodies.len() == 1 && m.joints.is_empty() && n_con == 2,
        Role::Joint => {
            // a chain of bodies: every body meets two joints-or-connectors
            m.bodies.len() == m.joints.len() + 1
                && m.bodies.iter().enumerate().all(|(b, body)| {
                    let joints = m
                        .joints
                        .iter()
                        .filter(|j| j.parent == b || j.child == b)
                        .count();
                    joints + body.connectors.len() == 2
                })
        }
        Role::Link => m.bodies.len() == 1,
    };
    (!ok).then(|| {
        format!(
            "module `{}` ({}) cannot be classified as a base, link, joint or end-effector module",
            m.id(),
            m.header.name
        )
    })
}

impl LiuRules {
    /// Prepares the rules over `db`, refusing what Timor refuses: a module that
    /// cannot be classified, a missing kind of module, a link or joint module
    /// without exactly one male and one female connector, hermaphroditic connectors,
    /// a database whose modules do not all connect, and too many link combinations.
    pub fn space<'d>(&self, db: &'d ModuleDb) -> Result<LiuSpace<'d>, String> {
        if self.min_dof > self.max_dof {
            return Err(format!(
                "--min-dof {} is above --max-dof {}",
                self.min_dof, self.max_dof
            ));
        }
        if self.max_dof > MAX_DOF {
            return Err(format!(
                "--max-dof {}: at most {MAX_DOF} (MAX_DOF)",
                self.max_dof
            ));
        }
        for m in &db.modules {
            if let Some(p) = classification_problem(m) {
                return Err(p);
            }
        }
        let bases = sorted_by_id(db, Role::Base);
        let links = sorted_by_id(db, Role::Link);
        let joints = sorted_by_id(db, Role::Joint);
        let eefs = sorted_by_id(db, Role::EndEffector);
        if [&bases, &links, &joints, &eefs]
            .iter()
            .any(|v| v.is_empty())
        {
            return Err(format!(
                "Liu's rules need at least one base, link, joint and end-effector module; the database has {} bases, {} links, {} joint modules and {} end-effectors",
                bases.len(),
                links.len(),
                joints.len(),
                eefs.len()
            ));
        }
        let n = db.modules.len();
        let mut connects = vec![HashSet::new(); n];
        let mut graph: Vec<Vec<usize>> = vec![Vec::new(); n];
        for a in 0..n {
            for b in 0..n {
                for (_, ca) in db.modules[a].connectors() {
                    for (_, cb) in db.modules[b].connectors() {
                        if !ca.mating.mates(&cb.mating) {
                            continue;
                        }
                        graph[a].push(b);
                        match (ca.mating.gender, cb.mating.gender) {
                            (Gender::Male, Gender::Female) => {
                                connects[a].insert(b);
                            }
                            (Gender::Female, Gender::Male) => {}
                            _ => {
                                return Err(format!(
                                    "modules `{}` and `{}` connect by hermaphroditic connectors, which Liu's serial rules do not take",
                                    db.modules[a].id(),
                                    db.modules[b].id()
                                ))
                            }
                        }
                    }
                }
            }
        }
        // every module reachable from the first through possible connections
        let mut seen = vec![false; n];
        let mut stack = vec![0];
        seen[0] = true;
        while let Some(a) = stack.pop() {
            for &b in &graph[a] {
                if !seen[b] {
                    seen[b] = true;
                    stack.push(b);
                }
            }
        }
        if let Some(i) = seen.iter().position(|s| !s) {
            return Err(format!(
                "module `{}` cannot be connected to the others; Liu's rules take databases whose modules all connect",
                db.modules[i].id()
            ));
        }
        for &i in links.iter().chain(&joints) {
            let m = &db.modules[i];
            let genders: Vec<Gender> = m.connectors().map(|(_, c)| c.mating.gender).collect();
            if genders.len() != 2
                || !genders.contains(&Gender::Male)
                || !genders.contains(&Gender::Female)
            {
                return Err(format!(
                    "module `{}` has no unique way to join a serial chain: a link or joint module needs one male and one female connector",
                    m.id()
                ));
            }
        }
        let chains: f64 = (self.min_links_between_joints..=self.max_links_between_joints)
            .map(|len| (links.len() as f64).powi(len.min(i32::MAX as usize) as i32))
            .sum();
        if chains > MAX_LINK_COMBINATIONS {
            return Err(format!(
                "{} links and up to --max-links-between-joints {} between two joints make {chains:e} link chains, over {MAX_LINK_COMBINATIONS:e} (MAX_LINK_COMBINATIONS)",
                links.len(),
                self.max_links_between_joints
            ));
        }
        // link chains of the allowed lengths whose consecutive links attach
        let valid_child = |p: usize, c: usize| {
            db.modules[p].connectors().any(|(_, pc)| {
                pc.mating.gender == Gender::Male
                    && db.modules[c].connectors().any(|(_, cc)| {
                        cc.mating.gender == Gender::Female && pc.mating.mates(&cc.mating)
                    })
            })
        };
        let mut combinations: Vec<Vec<usize>> = Vec::new();
        let mut layer: Vec<Vec<usize>> = vec![Vec::new()];
        for len in 0..=self.max_links_between_joints {
            if len >= self.min_links_between_joints {
                combinations.extend(layer.iter().cloned());
            }
            let mut next = Vec::new();
            for c in &layer {
                for &l in &links {
                    if c.last().is_none_or(|&p| valid_child(p, l)) {
                        let mut d = c.clone();
                        d.push(l);
                        next.push(d);
                    }
                }
            }
            layer = next;
        }
        let mut between: HashMap<(usize, usize), Vec<Vec<usize>>> = HashMap::new();
        for &p in &joints {
            for &c in &joints {
                let v: Vec<Vec<usize>> = combinations
                    .iter()
                    .filter(|lc| match (lc.first(), lc.last()) {
                        (None, _) | (_, None) => connects[p].contains(&c),
                        (Some(&f), Some(&l)) => {
                            connects[p].contains(&f) && connects[l].contains(&c)
                        }
                    })
                    .cloned()
                    .collect();
                if !v.is_empty() {
                    between.insert((p, c), v);
                }
            }
        }
        let can_attach = |group: &[usize]| -> HashSet<usize> {
            joints
                .iter()
                .copied()
                .filter(|&j| {
                    group
                        .iter()
                        .any(|&g| db.modules[j].can_connect(&db.modules[g]))
                })
                .collect()
        };
        let can_attach_base = can_attach(&bases);
        let can_attach_eef = can_attach(&eefs);
        let mut aug_bases = Vec::new();
        for &b in &bases {
            aug_bases.push(vec![b]);
            for lc in &combinations {
                if !lc.is_empty()
                    && lc.len() <= self.max_links_before_first_joint
                    && connects[b].contains(&lc[0])
                {
                    let mut v = vec![b];
                    v.extend(lc);
                    aug_bases.push(v);
                }
            }
        }
        let mut aug_eefs = Vec::new();
        for &e in &eefs {
            aug_eefs.push(vec![e]);
            for lc in &combinations {
                if !lc.is_empty()
                    && lc.len() <= self.max_links_after_last_joint
                    && connects[lc[lc.len() - 1]].contains(&e)
                {
                    let mut v = lc.clone();
                    v.push(e);
                    aug_eefs.push(v);
                }
            }
        }
        Ok(LiuSpace {
            db,
            rules: self.clone(),
            joint_dof: db.modules.iter().map(Module::dof).collect(),
            joints,
            connects,
            between,
            bases: aug_bases,
            eefs: aug_eefs,
            can_attach_base,
            can_attach_eef,
        })
    }
}

impl LiuSpace<'_> {
    /// Whether a joint module may follow augmented base `base` first.
    fn first_ok(&self, base: &[usize], j: usize) -> bool {
        self.can_attach_base.contains(&j) && self.connects[base[base.len() - 1]].contains(&j)
    }

    fn last_ok(&self, eef: &[usize], j: usize) -> bool {
        self.can_attach_eef.contains(&j) && self.connects[j].contains(&eef[0])
    }

    /// `len(Science2019(db, …))`: the number of assemblies, by dynamic programming
    /// over (last joint module, degrees of freedom so far) for every pair of
    /// augmented base and end-effector. Errors if the count overflows `u128`.
    pub fn count(&self) -> Result<u128, String> {
        let overflow = || "the count is larger than 2^128".to_string();
        let (min, max) = (self.rules.min_dof, self.rules.max_dof);
        let mut total: u128 = 0;
        for base in &self.bases {
            // ways[j][d]: joint sequences starting after `base`, ending in joint
            // module j, with d degrees of freedom, weighted by the link choices
            let mut ways: HashMap<usize, Vec<u128>> = HashMap::new();
            let mut frontier: Vec<(usize, usize, u128)> = Vec::new();
            for &j in &self.joints {
                let d = self.joint_dof[j];
                if d <= max && self.first_ok(base, j) {
                    frontier.push((j, d, 1));
                }
            }
            // accumulate by increasing dof: each step adds ≥ 1 dof only when every
            // joint module has a joint (Role::Joint), so the loop ends
            let mut by: Vec<HashMap<usize, u128>> = vec![HashMap::new(); max + 1];
            for (j, d, w) in frontier {
                *by[d].entry(j).or_default() += w;
            }
            for d in 0..=max {
                let here: Vec<(usize, u128)> = by[d].iter().map(|(&j, &w)| (j, w)).collect();
                for (j, w) in here {
                    ways.entry(j).or_insert_with(|| vec![0; max + 1])[d] += w;
                    for &c in &self.joints {
                        let Some(lc) = self.between.get(&(j, c)) else {
                            continue;
                        };
                        let d2 = d + self.joint_dof[c];
                        if d2 > max || d2 == d {
                            continue;
                        }
                        let add = w.checked_mul(lc.len() as u128).ok_or_else(overflow)?;
                        let slot = by[d2].entry(c).or_default();
                        *slot = slot.checked_add(add).ok_or_else(overflow)?;
                    }
                }
            }
            for eef in &self.eefs {
                for (&j, per_dof) in &ways {
                    if !self.last_ok(eef, j) {
                        continue;
                    }
                    for w in &per_dof[min.max(1)..=max] {
                        total = total.checked_add(*w).ok_or_else(overflow)?;
                    }
                }
                // the chain without joints
                if min == 0 && self.connects[base[base.len() - 1]].contains(&eef[0]) {
                    total = total.checked_add(1).ok_or_else(overflow)?;
                }
            }
        }
        Ok(total)
    }

    /// The joint-module sequences allowed between `base` and `eef`, in Timor's order
    /// (`itertools.product` by length).
    fn joint_sequences(&self, base: &[usize], eef: &[usize], out: &mut Vec<Vec<usize>>) {
        let (min, max) = (self.rules.min_dof, self.rules.max_dof);
        let mut with_empty = false;
        for len in 0..=max {
            if len == 0 {
                with_empty = min == 0 && self.connects[base[base.len() - 1]].contains(&eef[0]);
                continue;
            }
            let mut seq = Vec::with_capacity(len);
            self.sequences_of(len, &mut seq, base, eef, out);
        }
        if with_empty {
            out.push(Vec::new());
        }
    }

    fn sequences_of(
        &self,
        len: usize,
        seq: &mut Vec<usize>,
        base: &[usize],
        eef: &[usize],
        out: &mut Vec<Vec<usize>>,
    ) {
        let dof: usize = seq.iter().map(|&j| self.joint_dof[j]).sum();
        if dof > self.rules.max_dof {
            return;
        }
        if seq.len() == len {
            if dof >= self.rules.min_dof
                && self.first_ok(base, seq[0])
                && self.last_ok(eef, seq[len - 1])
            {
                out.push(seq.clone());
            }
            return;
        }
        for &j in &self.joints {
            if let Some(&p) = seq.last() {
                if !self.between.contains_key(&(p, j)) {
                    continue;
                }
            }
            seq.push(j);
            self.sequences_of(len, seq, base, eef, out);
            seq.pop();
        }
    }

    /// Calls `f` with every assembly's chain of module indices, in Timor's order;
    /// stops early when `f` returns `false`.
    pub fn for_each(&self, mut f: impl FnMut(&[usize]) -> bool) {
        for base in 0..self.bases.len() {
            for eef in 0..self.eefs.len() {
                let mut seqs = Vec::new();
                self.joint_sequences(&self.bases[base], &self.eefs[eef], &mut seqs);
                for joints in seqs {
                    if !self.for_each_in_block(&LiuBlock { base, eef, joints }, &mut f) {
                        return;
                    }
                }
            }
        }
    }

    /// The blocks of the listing in Timor's order: one per augmented base,
    /// augmented end-effector and joint-module sequence between them, each holding
    /// the assemblies that differ in their links between joints
    /// ([`LiuSpace::for_each_in_block`]). [`LiuSpace::for_each`] is the blocks'
    /// listings one after the other; a sharded listing (`modrob-dist`) ranks them.
    pub fn blocks(&self) -> Vec<LiuBlock> {
        let mut out = Vec::new();
        for base in 0..self.bases.len() {
            for eef in 0..self.eefs.len() {
                let mut seqs = Vec::new();
                self.joint_sequences(&self.bases[base], &self.eefs[eef], &mut seqs);
                out.extend(
                    seqs.into_iter()
                        .map(|joints| LiuBlock { base, eef, joints }),
                );
            }
        }
        out
    }

    /// Calls `f` with the chain of every assembly of `block`, in Timor's order (links
    /// fastest, the last gap first); returns `false` as soon as `f` does, or when the
    /// block is not one of [`LiuSpace::blocks`].
    pub fn for_each_in_block(&self, block: &LiuBlock, mut f: impl FnMut(&[usize]) -> bool) -> bool {
        let (Some(base), Some(eef)) = (self.bases.get(block.base), self.eefs.get(block.eef)) else {
            return false;
        };
        let seq = &block.joints;
        let choices: Option<Vec<&Vec<Vec<usize>>>> = seq
            .windows(2)
            .map(|w| self.between.get(&(w[0], w[1])))
            .collect();
        let Some(choices) = choices else {
            return false;
        };
        let mut idx = vec![0usize; choices.len()];
        loop {
            let mut chain = base.clone();
            for (k, &j) in seq.iter().enumerate() {
                chain.push(j);
                if k < choices.len() {
                    chain.extend(&choices[k][idx[k]]);
                }
            }
            chain.extend(eef);
            if !f(&chain) {
                return false;
            }
            // links fastest, the last gap first
            let mut done = true;
            let mut k = choices.len();
            while k > 0 {
                k -= 1;
                idx[k] += 1;
                if idx[k] < choices[k].len() {
                    done = false;
                    break;
                }
                idx[k] = 0;
            }
            if done {
                return true;
            }
        }
    }

    /// The database the space is over.
    pub fn db(&self) -> &ModuleDb {
        self.db
    }
}

/// `db` with modules equal in everything but their header and IDs merged (the first
/// of each class kept).
pub fn merge_identical(db: &ModuleDb) -> ModuleDb {
    let classes = hardware_classes(db);
    let kept = db
        .modules
        .iter()
        .zip(&classes)
        .enumerate()
        .filter(|(i, (_, c))| !classes[..*i].contains(c))
        .map(|(_, (m, _))| m.clone())
        .collect();
    ModuleDb {
        modules: kept,
        ..db.clone()
    }
}

/// A module's content without its header and IDs (body, joint and connector IDs
/// replaced by their indices).
fn hardware_key(m: &Module) -> String {
    let mut m = m.clone();
    m.header = Default::default();
    for (b, body) in m.bodies.iter_mut().enumerate() {
        body.id = b.to_string();
        for (c, con) in body.connectors.iter_mut().enumerate() {
            con.id = c.to_string();
        }
    }
    for (j, joint) in m.joints.iter_mut().enumerate() {
        joint.id = j.to_string();
    }
    format!("{m:?}")
}

impl LiuSpace<'_> {
    /// The canonical form of `chain` (module indices, as [`LiuSpace::for_each`] gives
    /// them): per module, its hardware class ([`hardware_classes`]) and its (in, out)
    /// connector indices ([`Module::connectors`] order) made least under its
    /// rotation group's permutations of its connectors, as the canonical form of a
    /// thesis link takes the least port list over the link's group (Def. 4.12,
    /// [`crate::canon`]). `classes` and `groups` are per database module.
    pub fn canonical_form(
        &self,
        chain: &[usize],
        classes: &[usize],
        groups: &[modrob_groups::PermGroup],
    ) -> Result<Vec<CanonicalModule>, String> {
        let ids: Vec<&str> = chain.iter().map(|&i| self.db.modules[i].id()).collect();
        let a = crate::cobra::Assembly::serial(self.db, &ids)?;
        let index = |m: usize, id: &str| {
            self.db.modules[chain[m]]
                .connectors()
                .position(|(_, c)| c.id == id)
                .ok_or_else(|| format!("module `{}` has no connector `{id}`", ids[m]))
        };
        let mut ends = vec![(usize::MAX, usize::MAX); chain.len()];
        for c in &a.connections {
            ends[c.module_a].0 = index(c.module_a, &c.connector_a)?;
            ends[c.module_b].1 = index(c.module_b, &c.connector_b)?;
        }
        Ok(chain
            .iter()
            .zip(ends)
            .map(|(&m, (i, o))| {
                let image = |g: &modrob_groups::Perm, k: usize| {
                    if k == usize::MAX {
                        k
                    } else {
                        g.image(k)
                    }
                };
                let (ci, co) = groups[m]
                    .elements()
                    .iter()
                    .map(|g| (image(g, i), image(g, o)))
                    .min()
                    .unwrap_or((i, o));
                (classes[m], ci, co)
            })
            .collect())
    }

    /// How many of the assemblies are distinct robots up to module symmetry: the
    /// number of distinct canonical forms ([`LiuSpace::canonical_form`]) over the
    /// listing when it has at most `limit` assemblies; past it, the count over the
    /// database with identical modules merged, which is the same number when every
    /// module's rotation group fixes its connectors (checked; `None` otherwise).
    pub fn distinct_robots(&self, limit: u128) -> Result<Option<(u128, DistinctMethod)>, String> {
        let (classes, groups) = self.symmetry()?;
        if self.count()? <= limit {
            let mut forms: HashSet<Vec<CanonicalModule>> = HashSet::new();
            let mut failure = None;
            self.for_each(
                |chain| match self.canonical_form(chain, &classes, &groups) {
                    Ok(f) => {
                        forms.insert(f);
                        true
                    }
                    Err(e) => {
                        failure = Some(e);
                        false
                    }
                },
            );
            if let Some(e) = failure {
                return Err(e);
            }
            return Ok(Some((forms.len() as u128, DistinctMethod::CanonicalForms)));
        }
        if groups.iter().all(|g| g.order() == 1) {
            let merged = merge_identical(self.db);
            let n = self.rules.space(&merged)?.count()?;
            return Ok(Some((n, DistinctMethod::MergedModules)));
        }
        Ok(None)
    }
}

impl LiuSpace<'_> {
    /// Per database module, its hardware class ([`hardware_classes`]) and its rotation
    /// group's permutations of its connectors: what [`LiuSpace::canonical_form`] reads.
    fn symmetry(&self) -> Result<(Vec<usize>, Vec<modrob_groups::PermGroup>), String> {
        let classes = hardware_classes(self.db);
        let mut groups = Vec::with_capacity(self.db.modules.len());
        for m in &self.db.modules {
            let g = m
                .rotation_group()
                .map_err(|e| format!("module `{}`: {e}", m.id()))?;
            groups.push(g.port_group().clone());
        }
        Ok((classes, groups))
    }

    /// One chain per robot distinct up to module symmetry: of the assemblies in
    /// Timor's order ([`LiuSpace::for_each`]), those whose canonical form
    /// ([`LiuSpace::canonical_form`]) no earlier one has, in that order — the first
    /// of each class, so the same representatives whatever else is asked. Refused
    /// when the space has more than `limit` assemblies.
    pub fn distinct_chains(&self, limit: u128) -> Result<Vec<Vec<usize>>, String> {
        let total = self.count()?;
        if total > limit {
            return Err(format!(
                "{total} assemblies by Liu's rules; at most {limit} are listed to find the distinct robots (narrow the rules or the modules)"
            ));
        }
        let (classes, groups) = self.symmetry()?;
        let mut forms: HashSet<Vec<CanonicalModule>> = HashSet::new();
        let mut chains = Vec::new();
        let mut failure = None;
        self.for_each(
            |chain| match self.canonical_form(chain, &classes, &groups) {
                Ok(f) => {
                    if forms.insert(f) {
                        chains.push(chain.to_vec());
                    }
                    true
                }
                Err(e) => {
                    failure = Some(e);
                    false
                }
            },
        );
        match failure {
            Some(e) => Err(e),
            None => Ok(chains),
        }
    }
}

/// Per module of `db`, the index of its hardware class: modules equal in everything
/// but their header and IDs ([`merge_identical`]) share one, numbered in file order
/// of their first member.
pub fn hardware_classes(db: &ModuleDb) -> Vec<usize> {
    let mut keys: Vec<String> = Vec::new();
    db.modules
        .iter()
        .map(|m| {
            let key = hardware_key(m);
            match keys.iter().position(|k| *k == key) {
                Some(i) => i,
                None => {
                    keys.push(key);
                    keys.len() - 1
                }
            }
        })
        .collect()
}

impl LiuRules {
    /// How many of the assemblies are different hardware: the count over the
    /// database with identical modules merged ([`merge_identical`]).
    pub fn distinct(&self, db: &ModuleDb) -> Result<u128, String> {
        self.space(&merge_identical(db))?.count()
    }
}

//! Joint assembly patterns on a link (Section 4.1).
//!
//! An assembly pattern (Def. 4.1) says which joint sits on which port. Two patterns
//! are equivalent when a symmetric rotation of the link turns one into the other
//! (Def. 4.2), so the distinct patterns are the orbits of the link's port group `S`.
//! They are counted by Pólya's theorem (4.1.1) and listed by the orbit engine of
//! `modrob-groups`, one lexicographically least representative per orbit.
//!
//! Joints of one type are either **identical** (interchangeable, as in the coefficient
//! table of (4.3)) or **labelled** (distinguishable, as on a link of a serial chain,
//! where one joint leads to the base). Limited revolute and prismatic joints on a
//! link with keyed orientations use ORIENT (4.1.3): the group acts on the `n·k`
//! orientations, only physically realisable patterns count, Pólya's theorem does not
//! apply and the thesis' `OrbitEnumerate` lists them.

use crate::catalog::{JointType, LinkType};
use crate::error::PatternError;
use modrob_groups::{
    multinomial, orbit_enumerate, weighted_cycle_colourings, Colour, Content, OrbitReps, PermGroup,
    WeightedCycle,
};
use num_bigint::BigUint;
use num_traits::{One, Zero};
use std::collections::HashSet;

/// Listing limit for ORIENT patterns, which must be materialised (4.1.3).
pub const MAX_ORIENT_PATTERNS: usize = 2_000_000;

/// Whether joints of the same type are interchangeable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Labelling {
    /// Joints of one type are identical.
    Identical,
    /// Every joint is distinct (labelled).
    Labelled,
}

/// How a count was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CountMethod {
    /// The coefficient of the pattern inventory (Thm. 3.12).
    Polya,
    /// Burnside's lemma over the realisable ORIENT patterns (4.1.3), which
    /// `OrbitEnumerate` (4.1.2) lists.
    Burnside,
}

/// The number of distinct patterns and of patterns with symmetry ignored.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PatternCount {
    /// Distinct patterns: orbits under the link's rotation group.
    pub distinct: BigUint,
    /// All patterns, symmetry ignored ("brute force" in Example 4.3).
    pub placements: BigUint,
    /// How `distinct` was computed.
    pub method: CountMethod,
}

/// The most patterns a listing (`modrob patterns --list`, the Python
/// `modrob.patterns(list=True)`) holds: ten million are already more than anyone
/// reads.
pub const MAX_LISTED_PATTERNS: u64 = 10_000_000;

/// One assembly pattern: where each joint sits, in the order the joints were given.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct JointPattern {
    /// 0-based port of each joint.
    pub ports: Vec<usize>,
    /// 0-based keyed orientation of each joint; `None` for joints not keyed (or when
    /// ORIENT is not in use).
    pub orientations: Vec<Option<usize>>,
}

/// A request for the patterns of a multiset of joints on one link type.
#[derive(Clone, Debug)]
pub struct PatternRequest<'c> {
    link: &'c LinkType,
    joints: Vec<&'c JointType>,
    labelling: Labelling,
    /// Colour class of each joint (`0..classes`); the empty port is colour `classes`.
    class_of: Vec<usize>,
    classes: usize,
    orient: bool,
    keyed_prismatic: bool,
}

/// The cycles of a rotation on a link's `n` ports, `g` acting on the `n·k` keyed
/// orientations (port `p`'s at `p·k .. p·k + k`; `k = 1`: `g` acts on the ports),
/// each as (its length `ℓ`, the orientations `g^ℓ` fixes at its first port) — what a
/// pattern fixed by `g` may put on the cycle (4.1.3).
pub(crate) fn port_cycles(g: &modrob_groups::Perm, n: usize, k: usize) -> Vec<(usize, usize)> {
    let mut seen = vec![false; n];
    let mut cycles = Vec::new();
    for p in 0..n {
        if seen[p] {
            continue;
        }
        let mut len = 0;
        let mut q = p;
        loop {
            seen[q] = true;
            len += 1;
            q = g.image(q * k) / k;
            if q == p {
                break;
            }
        }
        let fixed = (0..k)
            .filter(|&s| {
                let mut x = p * k + s;
                for _ in 0..len {
                    x = g.image(x);
                }
                x == p * k + s
            })
            .count();
        cycles.push((len, fixed));
    }
    cycles
}

impl<'c> PatternRequest<'c> {
    /// The patterns of `joints` (in the order given) on `link`. Limited revolute joints
    /// take keyed orientations (4.1.3) on links that have them; see
    /// [`PatternRequest::with_keyed_prismatic`] for P joints.
    pub fn new(
        link: &'c LinkType,
        joints: Vec<&'c JointType>,
        labelling: Labelling,
    ) -> Result<Self, PatternError> {
        Self::with_keyed_prismatic(link, joints, labelling, false)
    }

    /// As [`PatternRequest::new`]; with `keyed_prismatic`, P joints are attached in
    /// keyed orientations too (the Remark of 4.2: the relative orientation of two links
    /// joined by a P joint is fixed, Fig. 4.6).
    pub fn with_keyed_prismatic(
        link: &'c LinkType,
        joints: Vec<&'c JointType>,
        labelling: Labelling,
        keyed_prismatic: bool,
    ) -> Result<Self, PatternError> {
        if joints.is_empty() {
            return Err(PatternError::NoJoints);
        }
        if joints.len() > link.port_count() {
            return Err(PatternError::TooManyJoints {
                link: link.name.clone(),
                joints: joints.len(),
                ports: link.port_count(),
            });
        }
        let mut class_of = Vec::with_capacity(joints.len());
        let mut names: Vec<&str> = Vec::new();
        for (i, j) in joints.iter().enumerate() {
            match labelling {
                Labelling::Labelled => class_of.push(i),
                Labelling::Identical => match names.iter().position(|n| *n == j.name) {
                    Some(c) => class_of.push(c),
                    None => {
                        names.push(&j.name);
                        class_of.push(names.len() - 1);
                    }
                },
            }
        }
        let classes = class_of.iter().max().map_or(0, |m| m + 1);
        // the classes and the empty port are colours of the orbit engine
        if classes + 1 > usize::from(Colour::MAX) + 1 {
            return Err(PatternError::Group(modrob_groups::GroupError::Colours {
                colours: classes + 1,
            }));
        }
        let orient =
            link.orientations > 1 && joints.iter().any(|j| j.kind.is_keyed(keyed_prismatic));
        Ok(PatternRequest {
            link,
            joints,
            labelling,
            class_of,
            classes,
            orient,
            keyed_prismatic,
        })
    }

    /// Whether keyed orientations (ORIENT, 4.1.3) are in use.
    pub fn uses_orientations(&self) -> bool {
        self.orient
    }

    /// Identical or labelled joints.
    pub fn labelling(&self) -> Labelling {
        self.labelling
    }

    /// The joints, in the order given.
    pub fn joints(&self) -> &[&'c JointType] {
        &self.joints
    }

    /// The content `(d_1, …, d_c, n − d_s)`: joints of each class, then empty ports
    /// (Section 4.1.1 writes the empty count first; here the empty colour is the last,
    /// so that least representatives put joints on low-numbered ports).
    pub fn content(&self) -> Vec<usize> {
        let mut c = vec![0; self.classes + 1];
        for &k in &self.class_of {
            c[k] += 1;
        }
        c[self.classes] = self.link.port_count() - self.joints.len();
        c
    }

    /// The number of distinct patterns and of all placements (Example 4.3). Never
    /// lists: Pólya's coefficient (Thm. 3.12) for plain patterns, Burnside's lemma
    /// over the realisable ORIENT patterns (4.1.3) for keyed ones
    /// ([`PatternRequest::orient_count`]); exact whatever the size.
    pub fn count(&self) -> PatternCount {
        let content = self.content();
        if self.orient {
            let keyed = self
                .joints
                .iter()
                .filter(|j| self.is_keyed_joint(j))
                .count();
            let k = BigUint::from(self.link.orientations);
            return PatternCount {
                distinct: self.orient_count(),
                placements: multinomial(&content) * num_traits::pow(k, keyed),
                method: CountMethod::Burnside,
            };
        }
        let distinct = self
            .link
            .rotation_group()
            .port_group()
            .cycle_index()
            .pattern_count(&content);
        PatternCount {
            distinct,
            placements: multinomial(&content),
            method: CountMethod::Polya,
        }
    }

    /// The number of distinct realisable ORIENT patterns (4.1.3) by Burnside's lemma
    /// over the link's action on orientations, without listing them. The realisable
    /// patterns are a set the group maps onto itself, so the orbits number
    /// `(1/|G|) Σ_g |Fix(g)|`; a pattern fixed by `g` is constant on each cycle of `g`
    /// on ports, and a keyed joint can sit on a cycle of length `ℓ` from port `p` in
    /// as many orientations as `g^ℓ` fixes at `p` (an unkeyed joint fills all `k`
    /// orientations, so in one way).
    pub fn orient_count(&self) -> BigUint {
        let k = self.link.orientations;
        let n = self.link.port_count();
        let content = self.content();
        // kinds: 0 keyed joint class, 1 unkeyed joint class, 2 the empty port
        let kind: Vec<usize> = (0..=self.classes)
            .map(|c| {
                if c == self.classes {
                    2
                } else if self.class_is_keyed(c) {
                    0
                } else {
                    1
                }
            })
            .collect();
        let group = self.link.rotation_group().orientation_group();
        let mut total = BigUint::zero();
        for g in group.elements() {
            let cycles: Vec<WeightedCycle> = port_cycles(g, n, k)
                .into_iter()
                .map(|(len, fixed)| WeightedCycle {
                    len,
                    weights: vec![fixed as u64, 1, 1],
                })
                .collect();
            total += weighted_cycle_colourings(&cycles, &content, &kind);
        }
        total / BigUint::from(group.order())
    }

    /// The distinct patterns, one per equivalence class: the lexicographically least
    /// colouring of each orbit (ports 1, 2, … in turn; joints in the order given before
    /// the empty port), in increasing order. Streamed for plain patterns; ORIENT
    /// patterns are materialised first (bounded by [`MAX_ORIENT_PATTERNS`]).
    pub fn representatives(
        &self,
    ) -> Result<Box<dyn Iterator<Item = JointPattern> + '_>, PatternError> {
        if self.orient {
            let f = self.realisable_orient_patterns()?;
            let reps = orbit_enumerate(self.link.rotation_group().orientation_group(), &f)?;
            let pats: Vec<JointPattern> = reps
                .into_iter()
                .map(|i| self.decode_orient(&f[i]))
                .collect();
            return Ok(Box::new(pats.into_iter()));
        }
        let group: &PermGroup = self.link.rotation_group().port_group();
        let reps = OrbitReps::new(group, &Content::Exact(self.content()))?;
        Ok(Box::new(reps.map(move |f| self.decode_ports(&f))))
    }

    /// The colouring of PORT (or of ORIENT) that `pattern` describes.
    pub fn encode(&self, pattern: &JointPattern) -> Vec<Colour> {
        let empty = self.classes as Colour;
        let k = self.link.orientations;
        if self.orient {
            let mut f = vec![empty; self.link.port_count() * k];
            for (j, (&p, o)) in pattern.ports.iter().zip(&pattern.orientations).enumerate() {
                let c = self.class_of[j] as Colour;
                match o {
                    Some(s) => f[p * k + s] = c,
                    None => f[p * k..(p + 1) * k].fill(c),
                }
            }
            f
        } else {
            let mut f = vec![empty; self.link.port_count()];
            for (j, &p) in pattern.ports.iter().enumerate() {
                f[p] = self.class_of[j] as Colour;
            }
            f
        }
    }

    fn decode_ports(&self, f: &[Colour]) -> JointPattern {
        let mut ports = vec![0; self.joints.len()];
        let mut used = vec![false; self.joints.len()];
        for (p, &c) in f.iter().enumerate() {
            if (c as usize) < self.classes {
                // the next joint of this class, in the order given
                if let Some(j) =
                    (0..self.joints.len()).find(|&j| !used[j] && self.class_of[j] == c as usize)
                {
                    used[j] = true;
                    ports[j] = p;
                }
            }
        }
        JointPattern {
            ports,
            orientations: vec![None; self.joints.len()],
        }
    }

    fn decode_orient(&self, f: &[Colour]) -> JointPattern {
        let k = self.link.orientations;
        let n = self.joints.len();
        let mut ports = vec![0; n];
        let mut orientations = vec![None; n];
        let mut used = vec![false; n];
        for p in 0..self.link.port_count() {
            let cell = &f[p * k..(p + 1) * k];
            if let Some((s, &c)) = cell
                .iter()
                .enumerate()
                .find(|(_, &c)| (c as usize) < self.classes)
            {
                if let Some(j) = (0..n).find(|&j| !used[j] && self.class_of[j] == c as usize) {
                    used[j] = true;
                    ports[j] = p;
                    if self.keyed(j) {
                        orientations[j] = Some(s);
                    }
                }
            }
        }
        JointPattern {
            ports,
            orientations,
        }
    }

    /// Why a colouring of ORIENT is not a physically realisable pattern (as (4.5)),
    /// or `None` when it is one (as (4.4)). Orientation numbers in the message are
    /// 1-based, as in Fig. 4.4.
    pub fn orient_problem(&self, f: &[Colour]) -> Option<String> {
        let k = self.link.orientations;
        if f.len() != self.link.port_count() * k {
            return Some(format!(
                "{} orientations given, the link has {}",
                f.len(),
                self.link.port_count() * k
            ));
        }
        let mut content = vec![0; self.classes];
        for p in 0..self.link.port_count() {
            let cell = &f[p * k..(p + 1) * k];
            let occupied: Vec<usize> = (0..k)
                .filter(|&s| (cell[s] as usize) < self.classes)
                .collect();
            if let Some(&bad) = cell.iter().find(|&&c| c as usize > self.classes) {
                return Some(format!("colour {bad} is not a joint class or empty"));
            }
            match occupied.len() {
                0 => {}
                1 if self.class_is_keyed(cell[occupied[0]] as usize) => {
                    content[cell[occupied[0]] as usize] += 1
                }
                n if n == k
                    && occupied.iter().all(|&s| cell[s] == cell[0])
                    && !self.class_is_keyed(cell[0] as usize) =>
                {
                    content[cell[0] as usize] += 1
                }
                _ => {
                    let first = p * k + 1;
                    return Some(format!(
                        "port {}: orientations {}..{} hold {:?}; a keyed joint takes one orientation and any other joint all {k}",
                        p + 1,
                        first,
                        first + k - 1,
                        cell
                    ));
                }
            }
        }
        let expected = &self.content()[..self.classes];
        if content != expected {
            return Some(format!(
                "joints per class {content:?}, expected {expected:?}"
            ));
        }
        None
    }

    fn keyed(&self, j: usize) -> bool {
        self.is_keyed_joint(self.joints[j])
    }

    fn is_keyed_joint(&self, j: &JointType) -> bool {
        j.kind.is_keyed(self.keyed_prismatic)
    }

    fn class_is_keyed(&self, class: usize) -> bool {
        self.class_of
            .iter()
            .position(|&c| c == class)
            .is_some_and(|j| self.keyed(j))
    }

    /// Every realisable ORIENT pattern, sorted (4.1.3).
    fn realisable_orient_patterns(&self) -> Result<Vec<Vec<Colour>>, PatternError> {
        let n = self.link.port_count();
        let k = self.link.orientations;
        // n!/(n-d)! · k^(keyed joints) bounds the number of placements generated.
        let mut bound = BigUint::one();
        for (i, j) in self.joints.iter().enumerate() {
            bound *= BigUint::from(n - i);
            if j.kind.is_keyed(self.keyed_prismatic) {
                bound *= BigUint::from(k);
            }
        }
        if bound > BigUint::from(MAX_ORIENT_PATTERNS) {
            return Err(PatternError::TooManyOrientPatterns {
                link: self.link.name.clone(),
                count: bound.to_string(),
                limit: MAX_ORIENT_PATTERNS,
            });
        }
        let set: HashSet<Vec<Colour>> = self.placements().iter().map(|p| self.encode(p)).collect();
        let mut all: Vec<Vec<Colour>> = set.into_iter().collect();
        all.sort_unstable();
        Ok(all)
    }

    /// Every pattern with symmetry ignored, joints placed in the order given (each
    /// keyed joint in each keyed orientation): the "brute force" patterns of Remark 3.
    /// Identical joints are not merged here: swapping two of them gives two entries.
    pub fn placements(&self) -> Vec<JointPattern> {
        let mut out = Vec::new();
        let mut pattern = JointPattern {
            ports: vec![0; self.joints.len()],
            orientations: vec![None; self.joints.len()],
        };
        let mut used = vec![false; self.link.port_count()];
        self.place(0, &mut pattern, &mut used, &mut |p| out.push(p.clone()));
        out
    }

    /// The number of [`PatternRequest::placements`], without listing them:
    /// `n!/(n−d)!` ordered ports for `d` joints on `n` ports, times `k` for each keyed
    /// joint.
    pub fn placement_count(&self) -> BigUint {
        let n = self.link.port_count();
        let mut count = BigUint::one();
        for (i, j) in self.joints.iter().enumerate() {
            count *= BigUint::from(n - i);
            if self.is_keyed_joint(j) {
                count *= BigUint::from(self.link.orientations);
            }
        }
        count
    }

    /// Visits every one of [`PatternRequest::placements`] in the same order without
    /// collecting them (memory `O(d)`).
    pub fn for_each_placement(&self, visit: &mut impl FnMut(&JointPattern)) {
        let mut pattern = JointPattern {
            ports: vec![0; self.joints.len()],
            orientations: vec![None; self.joints.len()],
        };
        let mut used = vec![false; self.link.port_count()];
        self.place(0, &mut pattern, &mut used, &mut |p| visit(p));
    }

    fn place(
        &self,
        j: usize,
        pat: &mut JointPattern,
        used: &mut [bool],
        out: &mut impl FnMut(&JointPattern),
    ) {
        if j == self.joints.len() {
            out(pat);
            return;
        }
        let keyed = self.keyed(j);
        for p in 0..used.len() {
            if used[p] {
                continue;
            }
            used[p] = true;
            pat.ports[j] = p;
            if keyed {
                for s in 0..self.link.orientations {
                    pat.orientations[j] = Some(s);
                    self.place(j + 1, pat, used, out);
                }
                pat.orientations[j] = None;
            } else {
                self.place(j + 1, pat, used, out);
            }
            used[p] = false;
        }
    }

    /// The link type.
    pub fn link(&self) -> &'c LinkType {
        self.link
    }

    /// The least colouring equivalent to `pattern` (Def. 4.2): equal for two patterns
    /// iff a symmetric rotation of the link turns one into the other.
    pub fn canonical(&self, pattern: &JointPattern) -> Vec<Colour> {
        let group = if self.orient {
            self.link.rotation_group().orientation_group()
        } else {
            self.link.rotation_group().port_group()
        };
        modrob_groups::canonical_image(group, &self.encode(pattern))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Catalog;

    /// The ORIENT count by listing: `OrbitEnumerate` over every realisable pattern.
    fn listed(req: &PatternRequest) -> (usize, usize) {
        let f = req.realisable_orient_patterns().unwrap();
        let reps = orbit_enumerate(req.link.rotation_group().orientation_group(), &f).unwrap();
        (reps.len(), f.len())
    }

    #[test]
    fn burnside_over_orient_equals_orbit_enumerate() {
        let c = Catalog::thesis();
        let cases: &[(&str, &[&str], Labelling, bool)] = &[
            ("L", &["Rl"], Labelling::Labelled, false),
            ("L", &["Rl", "R"], Labelling::Labelled, false),
            ("L", &["Rl", "Rl"], Labelling::Labelled, false),
            ("L", &["Rl", "Rl"], Labelling::Identical, false),
            ("L", &["Rl", "Rl", "Rl"], Labelling::Identical, false),
            ("L", &["Rl", "R", "R"], Labelling::Identical, false),
            ("L", &["P", "R"], Labelling::Labelled, true),
            ("L", &["P", "P", "Rl"], Labelling::Identical, true),
            ("B", &["Rl", "Rl", "R"], Labelling::Identical, false),
            ("B", &["Rl", "Rl", "Rl"], Labelling::Labelled, false),
            ("FB", &["Rl", "Rl"], Labelling::Identical, false),
        ];
        for &(link, joints, labelling, keyed_p) in cases {
            let l = c.link(link).unwrap();
            let js = joints.iter().map(|j| c.joint(j).unwrap()).collect();
            let req = PatternRequest::with_keyed_prismatic(l, js, labelling, keyed_p).unwrap();
            assert!(req.uses_orientations());
            let count = req.count();
            let (d, p) = listed(&req);
            assert_eq!(
                count.distinct,
                BigUint::from(d),
                "{link} {joints:?} {labelling:?}"
            );
            assert_eq!(
                count.placements,
                BigUint::from(p),
                "{link} {joints:?} {labelling:?}"
            );
        }
    }

    #[test]
    fn placement_count_is_the_number_listed() {
        let c = Catalog::thesis();
        for (link, joints) in [
            ("L", &["Rl", "R"][..]),
            ("B", &["R", "P", "R"][..]),
            ("L", &["R"][..]),
        ] {
            let l = c.link(link).unwrap();
            let js = joints.iter().map(|j| c.joint(j).unwrap()).collect();
            let req = PatternRequest::new(l, js, Labelling::Labelled).unwrap();
            let mut streamed = Vec::new();
            req.for_each_placement(&mut |p| streamed.push(p.clone()));
            assert_eq!(streamed, req.placements());
            assert_eq!(req.placement_count(), BigUint::from(streamed.len()));
        }
    }

    #[test]
    fn keyed_counts_beyond_the_listing_limit() {
        let c = Catalog::thesis();
        let l = c.link("L").unwrap();
        let rl = c.joint("Rl").unwrap();
        let four = PatternRequest::new(l, vec![rl; 4], Labelling::Identical).unwrap();
        assert_eq!(four.count().distinct, BigUint::from(6814u32));
        assert_eq!(four.count().placements, BigUint::from(53760u32));
        // five: C(10,5)·4^5 = 258048 placements; listing would need 30 240·1024
        // ordered ones, past MAX_ORIENT_PATTERNS, and used to print 0.
        let five = PatternRequest::new(l, vec![rl; 5], Labelling::Identical).unwrap();
        let n = five.count();
        assert_eq!(n.placements, BigUint::from(258_048u32));
        // an odd number of keyed joints: no rotation fixes a pattern (the end ports
        // turn their keys, side ports move in pairs), so every orbit has 8
        assert_eq!(n.distinct, BigUint::from(258_048u32 / 8));
        assert!(matches!(
            five.representatives().err(),
            Some(PatternError::TooManyOrientPatterns { .. })
        ));
        // all ten ports keyed, labelled: every rotation moves a port, so the orbits
        // are all of size 8: 10!·4^10 / 8
        let ten = PatternRequest::new(l, vec![rl; 10], Labelling::Labelled).unwrap();
        let expected =
            BigUint::from(3_628_800u64) * BigUint::from(1u64 << 20) / BigUint::from(8u32);
        assert_eq!(ten.count().distinct, expected);
    }
}

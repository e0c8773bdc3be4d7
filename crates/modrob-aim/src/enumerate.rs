//! RobotEnumerate (thesis 4.3): every non-isomorphic tree-structured assembly
//! configuration of an inventory of modules, streamed.
//!
//! The steps follow Section 4.3.1:
//!
//! 1. trees: free trees of `n` vertices for a free-flying robot, rooted trees for a
//!    fixed-base robot (rooted at the base) — [`crate::trees`];
//! 2. each tree's automorphism group on vertices and edges;
//! 3. distinct assignments of the LINK multiset to vertices and the JOINT multiset to
//!    edges: the orbit engine of `modrob-groups`, with the tree's automorphism group in
//!    place of a link's rotation group (the sameness Step 3 notes);
//! 4. the automorphism group `H(G̃)` of each specialised tree: the stabiliser of its
//!    assignment;
//! 5. (a) the distinct patterns of every link with its incident joints labelled, from
//!    a look-up table keyed by (link type, incident joint types), restricted by the
//!    rules ([`crate::rules`]); (b, c) every tuple of per-link patterns that is least
//!    in its `H(G̃)`-orbit — no pairwise comparison, nothing remembered.
//!
//! Counting ([`Enumeration::count`]) uses the product of the per-link pattern counts
//! where `H(G̃)` is trivial and Burnside's lemma over `H(G̃)` otherwise, one fixed
//! count per conjugacy class weighted by its size, without building AIMs;
//! [`Enumeration::counting`] prepares the symmetry tables for a count alone. [`brute_force`] is the obviously correct enumerator of Remark 3,
//! kept for tests.

use crate::aim::{Aim, End, Entry};
use crate::canon::Canonizer;
use crate::catalog::{Catalog, JointType, LinkType, SymmetrySource, TYPE_NAME_RULE};
use crate::name::TypeName;
use crate::patterns::{JointPattern, Labelling, PatternRequest};
use crate::rules::PatternRule;
use crate::trees::{FreeTrees, RootedTrees, Tree};
use modrob_groups::{Colour, Content, OrbitReps, Perm, PermGroup};
use num_bigint::BigUint;
use num_traits::{One, Zero};
use rayon::prelude::*;
use std::collections::{HashMap, HashSet};
use std::sync::{Arc, OnceLock};

pub use crate::formula::{serial_count, star_count, ShapeCount, MAX_FORMULA_STATES};

/// Tree shapes to enumerate.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Topology {
    /// Every tree.
    All,
    /// Paths only (serial robots); with a fixed base, the base at one end.
    Serial,
    /// Stars only (one link adjacent to every other).
    Star,
    /// One given tree (vertex 0 is the base for a fixed-base robot).
    Given(Tree),
}

impl Topology {
    /// `all`, `serial` or `star`.
    pub fn parse(name: &str) -> Result<Self, EnumerateError> {
        match name {
            "all" => Ok(Topology::All),
            "serial" => Ok(Topology::Serial),
            "star" => Ok(Topology::Star),
            other => Err(EnumerateError::Topology(other.to_string())),
        }
    }
}

/// Why an enumeration cannot be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnumerateError {
    /// A tree of `n` links has `n − 1` joints.
    #[error("{links} links need {} joints for a tree, {joints} given", links.saturating_sub(1))]
    JointCount {
        /// Number of links (with the base).
        links: usize,
        /// Number of joints.
        joints: usize,
    },
    /// No links.
    #[error("no links given")]
    NoLinks,
    /// One link and no joint: nothing to assemble.
    #[error("one link and no joints: nothing to assemble; RobotEnumerate needs two links and a joint at least")]
    NoJoints,
    /// A name the catalog lacks.
    #[error(transparent)]
    Catalog(#[from] crate::error::CatalogError),
    /// The base appears twice, or is not a fixed link.
    #[error("base `{0}`: {1}")]
    Base(String, String),
    /// An unknown topology name.
    #[error("unknown topology `{0}`; expected all, serial or star")]
    Topology(String),
    /// An unknown rule name (see [`crate::rules::builtin_rules`]).
    #[error("unknown rule `{0}`; the rules are different-ends, no-collinear")]
    UnknownRule(String),
    /// A given tree that does not fit the inventory.
    #[error("the given tree has {found} vertices, the inventory {expected} links")]
    TreeSize {
        /// Links in the inventory.
        expected: usize,
        /// Vertices of the tree.
        found: usize,
    },
    /// A rule that is not invariant under the robot's automorphisms.
    #[error("rule `{0}` is not invariant under link rotations and joint exchanges; RobotEnumerate needs invariant rules")]
    RuleNotInvariant(String),
    /// A pattern or group computation failed.
    #[error("{0}")]
    Pattern(String),
    /// An empty name in the inventory (`--links ""`, or two commas in a row).
    #[error("{what} {position} of {count} has an empty name; name a type of the catalog")]
    EmptyName {
        /// `link` or `joint`.
        what: &'static str,
        /// 1-based position in the list given.
        position: usize,
        /// How many were given.
        count: usize,
    },
    /// A type name the AIM text form cannot print (a catalog built in code).
    #[error("type `{0}`: {TYPE_NAME_RULE}")]
    Unprintable(String),
    /// The enumeration would exceed one of the named work limits.
    #[error("{what}: {size} exceeds the limit of {limit} ({name}); {hint}")]
    TooLarge {
        /// What would be too large.
        what: String,
        /// How large it would be (a lower bound where so stated).
        size: String,
        /// The limit.
        limit: u64,
        /// The limit's constant.
        name: &'static str,
        /// What to do instead.
        hint: String,
    },
}

/// The most tree shapes (free trees of `n` vertices, OEIS A000055, or rooted trees,
/// A000081) an enumeration over every topology builds: 18 links have 123 867 free
/// trees, and their specialised trees and look-up tables grow with them.
pub const MAX_TREE_SHAPES: u64 = 100_000;

/// The most specialised trees (Step 3's distinct type assignments) an enumeration
/// prepares, each with its per-link tables.
pub const MAX_SPECIALISED_TREES: u64 = 200_000;

/// The most distinct patterns one link with its incident joints may have (Step 5a's
/// look-up table is listed): the prism with 6 labelled joints has 18 900.
pub const MAX_LINK_PATTERNS: u64 = 1_000_000;

/// The most work the canonical forms of link patterns may take, in point images
/// examined (a few nanoseconds each): a pattern's canonical form looks at `|S| · n` images
/// for a link whose group `S` acts on `n` points (ports, or keyed orientations).
/// Charged for listing each link's distinct patterns and indexing them (Step 5a:
/// `patterns × |S| · n`) and for the tables of `H(G̃)` acting on pattern tuples
/// (Step 5c: `(|H(G̃)| − 1) × Σ_v patterns(v) · |S_v| · n_v`), summed over the
/// enumeration. A star of 7 prisms round a prism needs `5039 × 75 602 × 80` —
/// 3·10¹⁰, once 221 s and 3 GB; the limit keeps the worst case under a minute.
pub const MAX_CANONICAL_WORK: u64 = 2_000_000_000;

/// The point images one canonical form of a pattern of `request` examines.
fn canonical_cost(request: &PatternRequest) -> u64 {
    let g = if request.uses_orientations() {
        request.link().rotation_group().orientation_group()
    } else {
        request.link().rotation_group().port_group()
    };
    (g.order() as u64).saturating_mul(g.degree() as u64)
}

/// The most placements of one link (symmetry ignored) tested one by one against the
/// rules for the count with symmetry ignored (Remark 3); without rules it is a
/// formula.
pub const MAX_RULE_PLACEMENTS: u64 = 20_000_000;

/// The hint of a refused enumeration.
pub(crate) const NARROW: &str = "narrow it: --topology serial or star (counted by formula), --rule different-ends or no-collinear, or fewer modules";

/// The number of free trees (`rooted = false`, OEIS A000055) or rooted trees
/// (A000081) of `n` vertices, exactly: the rooted counts by the recurrence
/// `a(n+1) = (1/n) Σ_{k=1..n} (Σ_{d|k} d·a(d)) a(n−k+1)`, the free ones by Otter's
/// formula `a(n) − (Σ_{i+j=n} a(i)a(j) − [n even] a(n/2))/2`.
pub fn tree_count(n: usize, rooted: bool) -> BigUint {
    if n == 0 {
        return BigUint::zero();
    }
    let mut a = vec![BigUint::zero(), BigUint::one()]; // a[1] = 1
    for m in 1..n {
        // a[m + 1]
        let mut sum = BigUint::zero();
        for k in 1..=m {
            let mut inner = BigUint::zero();
            for d in (1..=k).filter(|d| k % d == 0) {
                inner += &a[d] * BigUint::from(d);
            }
            sum += inner * &a[m - k + 1];
        }
        a.push(sum / BigUint::from(m));
    }
    if rooted {
        return a[n].clone();
    }
    let mut pairs = BigUint::zero();
    for i in 1..n {
        pairs += &a[i] * &a[n - i];
    }
    if n.is_multiple_of(2) {
        pairs -= &a[n / 2];
    }
    &a[n] - pairs / BigUint::from(2u32)
}

/// The level sequences of the tree shapes of `topology` on `n` vertices, in the
/// order [`FreeTrees`] (free) or [`RootedTrees`] (`fixed`, rooted at the base) lists
/// them — built directly for paths and stars, which are one or two of the many.
pub(crate) fn shapes(
    topology: &Topology,
    n: usize,
    fixed: bool,
) -> Result<Vec<Vec<usize>>, EnumerateError> {
    let path = |n: usize| -> Vec<usize> {
        if fixed {
            (0..n).collect()
        } else {
            // rooted at the centre: the longer half first
            let a = n / 2;
            let mut l: Vec<usize> = (0..=a).collect();
            l.extend(1..n - a);
            l
        }
    };
    Ok(match topology {
        Topology::Serial => vec![path(n)],
        Topology::Star => {
            let mut v = Vec::new();
            if fixed && n >= 3 {
                // the base a leaf of the star, then the base its centre
                let mut l = vec![0, 1];
                l.extend(std::iter::repeat_n(2, n - 2));
                v.push(l);
            }
            let mut l = vec![0];
            l.extend(std::iter::repeat_n(1, n - 1));
            if !v.contains(&l) {
                v.push(l);
            }
            v
        }
        Topology::All | Topology::Given(_) => {
            let count = tree_count(n, fixed);
            if count > BigUint::from(MAX_TREE_SHAPES) {
                return Err(EnumerateError::TooLarge {
                    what: format!(
                        "{} of {n} vertices",
                        if fixed { "rooted trees" } else { "free trees" }
                    ),
                    size: count.to_string(),
                    limit: MAX_TREE_SHAPES,
                    name: "MAX_TREE_SHAPES",
                    hint: NARROW.into(),
                });
            }
            if fixed {
                RootedTrees::new(n).collect()
            } else {
                FreeTrees::new(n).collect()
            }
        }
    })
}

/// An inventory of modules: LINK and JOINT (4.3.1), and an optional fixed base. The
/// base may also appear once in `links` (LINK contains the base, 4.3.1): that
/// occurrence is the base.
#[derive(Clone, Debug)]
pub struct Inventory {
    /// Link types, base excluded.
    pub links: Vec<String>,
    /// Joint types.
    pub joints: Vec<String>,
    /// The fixed base's type, for a fixed-base robot.
    pub base: Option<String>,
    /// The base's port (0-based) that the first joint is mounted on, for a base with
    /// one joint; `None` takes the base type's own mounting port
    /// ([`LinkType::base_port`], the built-in `FB`'s top face, port 5), or port 1 when
    /// the catalog declares none. "There is only one way to attach a revolute joint
    /// to the base" (Example 4.18): this is that way.
    pub base_port: Option<usize>,
}

impl Inventory {
    /// The inventory of the named link types (base excluded), joint types and
    /// fixed base.
    ///
    /// ```
    /// // Example 4.18: a fixed base, three prisms, three R joints.
    /// let inv = modrob_aim::enumerate::Inventory::new(&["L"; 3], &["R"; 3], Some("FB"));
    /// assert_eq!((inv.links.len(), inv.base.as_deref()), (3, Some("FB")));
    /// ```
    pub fn new(links: &[&str], joints: &[&str], base: Option<&str>) -> Self {
        Inventory {
            links: links.iter().map(|s| s.to_string()).collect(),
            joints: joints.iter().map(|s| s.to_string()).collect(),
            base: base.map(str::to_string),
            base_port: None,
        }
    }

    /// The base's port (0-based) the first joint is mounted on: the inventory's
    /// [`Inventory::base_port`], else the base type's [`LinkType::base_port`], else
    /// port 1; `None` without a base. Errors when the base has no such port.
    pub fn mounting_port(&self, catalog: &Catalog) -> Result<Option<usize>, EnumerateError> {
        let Some(b) = &self.base else {
            return Ok(None);
        };
        let link = catalog.link(b)?;
        let mount = self.base_port.or(link.base_port).unwrap_or(0);
        if mount >= link.port_count() {
            return Err(EnumerateError::Base(
                b.clone(),
                format!(
                    "has ports 1 to {}; there is no port {} to mount the first joint on",
                    link.port_count(),
                    mount + 1
                ),
            ));
        }
        Ok(Some(mount))
    }

    /// The same inventory with the first joint mounted on the base's port `port`
    /// (0-based); see [`Inventory::base_port`].
    pub fn on_base_port(mut self, port: usize) -> Self {
        self.base_port = Some(port);
        self
    }

    /// Example 4.17's inventory: LINK = {B, L, L}, JOINT = {R, R} and no base (a
    /// free-flying robot). Over every tree shape with no rules it has the 30 distinct
    /// configurations of Fig. 4.10.
    ///
    /// ```
    /// use modrob_aim::enumerate::{Enumeration, Inventory, Topology};
    /// let c = modrob_aim::Catalog::thesis();
    /// let e = Enumeration::new(&c, &Inventory::example_4_17(), &Topology::All, &[], false).unwrap();
    /// assert_eq!(e.count().distinct, 30u32.into());
    /// ```
    pub fn example_4_17() -> Self {
        Inventory::new(&["B", "L", "L"], &["R", "R"], None)
    }
}

/// The inventory checked against the catalog (names non-empty and known and
/// printable, the base a fixed link type, one joint fewer than links) and with the
/// base taken out of LINK if listed there (LINK contains the base, 4.3.1).
pub(crate) fn checked_inventory(
    catalog: &Catalog,
    inventory: &Inventory,
) -> Result<Inventory, EnumerateError> {
    let mut inventory = inventory.clone();
    if let Some(b) = &inventory.base {
        if let Some(i) = inventory.links.iter().position(|l| l == b) {
            inventory.links.remove(i);
        }
    }
    let inventory = &inventory;
    for (what, list) in [("link", &inventory.links), ("joint", &inventory.joints)] {
        if let Some(i) = list.iter().position(|x| x.is_empty()) {
            return Err(EnumerateError::EmptyName {
                what,
                position: i + 1,
                count: list.len(),
            });
        }
    }
    if let Some(b) = &inventory.base {
        let link = catalog.link(b)?;
        if link.symmetry != SymmetrySource::Fixed {
            return Err(EnumerateError::Base(
                b.clone(),
                "is not a fixed link type (declare it `fixed = true` in the catalog)".into(),
            ));
        }
        if inventory.links.iter().any(|l| l == b) {
            return Err(EnumerateError::Base(
                b.clone(),
                "is listed more than once among the links; a robot has one base".into(),
            ));
        }
    }
    let n = inventory.links.len() + usize::from(inventory.base.is_some());
    if n == 0 {
        return Err(EnumerateError::NoLinks);
    }
    if inventory.joints.len() + 1 != n {
        return Err(EnumerateError::JointCount {
            links: n,
            joints: inventory.joints.len(),
        });
    }
    if n == 1 {
        return Err(EnumerateError::NoJoints);
    }
    for l in &inventory.links {
        catalog.link(l)?;
    }
    for j in &inventory.joints {
        catalog.joint(j)?;
    }
    for name in inventory.links.iter().chain(&inventory.joints) {
        if !crate::catalog::valid_type_name(name) {
            return Err(EnumerateError::Unprintable(name.clone()));
        }
    }
    Ok(inventory.clone())
}

/// The distinct patterns of one link with its incident joints, and how to find the
/// class of any pattern (the look-up table of Step 5a).
pub(crate) struct LinkPatterns<'c> {
    pub(crate) request: PatternRequest<'c>,
    /// A base with one joint: its one attachment, on this port (Example 4.18).
    single_attachment: Option<usize>,
    /// How many placements the rules allow, symmetry ignored (Remark 3).
    pub(crate) allowed: BigUint,
    pub(crate) patterns: Vec<JointPattern>,
    pub(crate) index: HashMap<Vec<Colour>, usize>,
}

/// How η ∈ H(G̃) acts on tuples of pattern indices: the source vertex of each
/// target `w`, and σ maps indexed by target (`σ[w][i]` = the class at `w` of η
/// applied to pattern `i` at `η⁻¹(w)`).
type Action = (Vec<usize>, Vec<Vec<usize>>);

/// One specialised tree with its per-link patterns and `H(G̃)` acting on tuples.
struct Specialised<'c> {
    tree: Tree,
    link_types: Vec<TypeName>,
    joint_types: Vec<TypeName>,
    /// Incident edges of each vertex, sorted.
    incident: Vec<Vec<usize>>,
    per_link: Vec<Arc<LinkPatterns<'c>>>,
    /// H(G̃) itself.
    stabiliser: PermGroup,
    /// Per non-identity conjugacy class of H(G̃): its size and its representative's
    /// action (Burnside needs one fixed count per class).
    classes: Vec<(usize, Action)>,
    /// Every non-identity element's action, for listing (Step 5c): computed when the
    /// enumeration is prepared for listing, else when first needed.
    actions: OnceLock<Vec<Action>>,
}

/// A prepared enumeration: every specialised tree with its look-up tables.
pub struct Enumeration<'c> {
    catalog: &'c Catalog,
    specialised: Vec<Specialised<'c>>,
}

/// The counts of one specialised tree.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SpecialisedCount {
    /// Link type of each vertex.
    pub links: Vec<TypeName>,
    /// Joint type of each edge.
    pub joints: Vec<TypeName>,
    /// Edges of the tree (vertex pairs).
    pub edges: Vec<(usize, usize)>,
    /// Distinct configurations on it.
    pub distinct: BigUint,
    /// Upper bound `N_G`: the product of per-link distinct pattern counts (4.3.3).
    pub upper_bound: BigUint,
    /// Configurations with symmetry ignored (Remark 3).
    pub brute_force: BigUint,
}

/// The shape of one specialised tree, see [`Enumeration::specialised_tree`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SpecialisedTree {
    /// Link type of each vertex.
    pub links: Vec<TypeName>,
    /// Joint type of each edge.
    pub joints: Vec<TypeName>,
    /// Edges of the tree (vertex pairs).
    pub edges: Vec<(usize, usize)>,
    /// Distinct patterns of each vertex (rules applied): tuple entry `v` ranges over
    /// `0..pattern_counts[v]`.
    pub pattern_counts: Vec<usize>,
}

/// One block of an enumeration's space, see [`Enumeration::blocks`]: the tuples of
/// specialised tree `tree` whose entry `position` (the first with more than one
/// pattern, or the tuple's length when there is none) is `value`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TupleBlock {
    /// Index of the specialised tree.
    pub tree: usize,
    /// The tuple entry that is fixed (entries before it have one pattern each).
    pub position: usize,
    /// Its value.
    pub value: usize,
}

/// The counts of one enumeration.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EnumerationCount {
    /// Distinct configurations in all.
    pub distinct: BigUint,
    /// Per tree shape (as a level sequence, vertex 0 the root/centre): distinct count.
    pub by_tree: Vec<(Vec<usize>, BigUint)>,
    /// Per specialised tree (Step 3): its link types by vertex, joint types by edge,
    /// level sequence, distinct count and count with symmetry ignored.
    pub by_specialised: Vec<SpecialisedCount>,
    /// Configurations with symmetry ignored (Remark 3): per specialised tree, the
    /// product of every link's placements allowed by the rules.
    pub brute_force: BigUint,
}

fn level_sequence_of(tree: &Tree, root: usize) -> Vec<usize> {
    let n = tree.vertex_count();
    let mut level = vec![0usize; n];
    let mut seen = vec![false; n];
    let mut order = Vec::with_capacity(n);
    let mut stack = vec![root];
    seen[root] = true;
    while let Some(v) = stack.pop() {
        order.push(level[v]);
        for &(w, _) in tree.neighbours(v).iter().rev() {
            if !seen[w] {
                seen[w] = true;
                level[w] = level[v] + 1;
                stack.push(w);
            }
        }
    }
    order
}

/// What an enumeration is prepared for: the symmetry tables of Step 5c it builds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Purpose {
    /// Counting only: one action per conjugacy class of every `H(G̃)` (and one per
    /// generator, to check the rules are invariant).
    Count,
    /// Counting and listing: the action of every element of every `H(G̃)`.
    List,
}

/// The distinct link and joint types of an inventory as colours (Step 3): link types
/// first (the base's first, if any), then joint types, with the multiset's content.
struct Colours {
    link_names: Vec<TypeName>,
    joint_names: Vec<TypeName>,
    content: Vec<usize>,
}

impl Colours {
    fn of(inventory: &Inventory) -> Self {
        let mut link_names: Vec<TypeName> = Vec::new();
        if let Some(b) = &inventory.base {
            link_names.push(b.into());
        }
        for l in &inventory.links {
            if !link_names.iter().any(|x| x == l) {
                link_names.push(l.into());
            }
        }
        let mut joint_names: Vec<TypeName> = Vec::new();
        for j in &inventory.joints {
            if !joint_names.iter().any(|x| x == j) {
                joint_names.push(j.into());
            }
        }
        let a = link_names.len();
        let mut content = vec![0usize; a + joint_names.len()];
        if inventory.base.is_some() {
            content[0] = 1;
        }
        for l in &inventory.links {
            content[link_names.iter().position(|x| x == l).unwrap_or(0)] += 1;
        }
        for j in &inventory.joints {
            content[a + joint_names.iter().position(|x| x == j).unwrap_or(0)] += 1;
        }
        Colours {
            link_names,
            joint_names,
            content,
        }
    }

    /// The colours allowed at each of the `2n − 1` points (vertices, then edges) of a
    /// tree of `n` vertices: the base colour at vertex 0 of a fixed-base robot, link
    /// colours at the other vertices, joint colours at edges.
    fn palettes(&self, n: usize, fixed: bool) -> Vec<(usize, usize)> {
        let (a, b) = (self.link_names.len(), self.joint_names.len());
        (0..2 * n - 1)
            .map(|p| match (p < n, fixed, p) {
                (true, true, 0) => (0, 1),
                (true, true, _) => (1, a),
                (true, false, _) => (0, a),
                (false, _, _) => (a, a + b),
            })
            .collect()
    }
}

/// Step 1: the tree shapes of `n` vertices the topology asks for.
fn tree_shapes(topology: &Topology, n: usize, fixed: bool) -> Result<Vec<Tree>, EnumerateError> {
    match topology {
        Topology::Given(t) => {
            if t.vertex_count() != n {
                return Err(EnumerateError::TreeSize {
                    expected: n,
                    found: t.vertex_count(),
                });
            }
            Ok(vec![t.clone()])
        }
        _ => Ok(shapes(topology, n, fixed)?
            .iter()
            .filter_map(|l| Tree::from_level_sequence(l).ok())
            .filter(|t| match topology {
                Topology::All | Topology::Given(_) => true,
                Topology::Serial => t.is_path() && (!fixed || t.neighbours(0).len() <= 1),
                Topology::Star => t.is_star(),
            })
            .collect()),
    }
}

/// Steps 3–5a for every tree shape: the state shared across specialised trees (the
/// look-up tables of Step 5a, keyed by link type and incident joint types) and the
/// work charged against the limits.
struct Preparation<'c, 'r> {
    catalog: &'c Catalog,
    rules: &'r [Box<dyn PatternRule>],
    /// The base's mounting port (fixed-base robots).
    mount: usize,
    fixed: bool,
    keyed_prismatic: bool,
    purpose: Purpose,
    colours: Colours,
    table: HashMap<(TypeName, Vec<TypeName>), Arc<LinkPatterns<'c>>>,
    specialised_count: u64,
    work: u64,
    specialised: Vec<Specialised<'c>>,
}

impl<'c> Preparation<'c, '_> {
    /// Steps 2–4 for one tree: its automorphism group, the distinct type assignments
    /// (Step 3) and each one's stabiliser `H(G̃)`, prepared by [`Preparation::specialise`].
    fn tree(&mut self, tree: &Tree) -> Result<(), EnumerateError> {
        let n = tree.vertex_count();
        let aut = if self.fixed {
            tree.rooted_automorphisms(0)
        } else {
            tree.automorphisms()
        };
        let group = &aut.vertices_and_edges;
        let palettes = self.colours.palettes(n, self.fixed);
        let reps = OrbitReps::with_palettes(
            group,
            &Content::Exact(self.colours.content.clone()),
            palettes,
        )
        .map_err(|e| EnumerateError::Pattern(e.to_string()))?;
        for colouring in reps {
            self.specialised_count += 1;
            if self.specialised_count > MAX_SPECIALISED_TREES {
                return Err(EnumerateError::TooLarge {
                    what: "specialised trees (distinct type assignments, Step 3)".into(),
                    size: format!("more than {MAX_SPECIALISED_TREES}"),
                    limit: MAX_SPECIALISED_TREES,
                    name: "MAX_SPECIALISED_TREES",
                    hint: NARROW.into(),
                });
            }
            let stabiliser = group.colouring_stabiliser(&colouring);
            let s = self.specialise(tree, &colouring, stabiliser)?;
            self.specialised.push(s);
        }
        Ok(())
    }

    /// Step 5a for one specialised tree (the types of `colouring` on `tree`): every
    /// link's patterns from the look-up table, then `H(G̃)`'s actions on tuples —
    /// per conjugacy class for counting, per element for listing — within
    /// [`MAX_CANONICAL_WORK`].
    fn specialise(
        &mut self,
        tree: &Tree,
        colouring: &[Colour],
        stabiliser: PermGroup,
    ) -> Result<Specialised<'c>, EnumerateError> {
        let n = tree.vertex_count();
        let a = self.colours.link_names.len();
        let link_types: Vec<TypeName> = colouring[..n]
            .iter()
            .map(|&c| self.colours.link_names[c as usize].clone())
            .collect();
        let joint_types: Vec<TypeName> = colouring[n..]
            .iter()
            .map(|&c| self.colours.joint_names[c as usize - a].clone())
            .collect();
        let mut incident = vec![Vec::new(); n];
        for (e, &(x, y)) in tree.edges().iter().enumerate() {
            incident[x].push(e);
            incident[y].push(e);
        }
        for list in incident.iter_mut() {
            list.sort_unstable();
        }
        let per_link = (0..n)
            .map(|v| {
                let joints = incident[v]
                    .iter()
                    .map(|&e| joint_types[e].clone())
                    .collect();
                self.link_table(link_types[v].clone(), joints, self.fixed && v == 0)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let classes = stabiliser.conjugacy_classes();
        let generators = stabiliser.small_generators();
        let charged = match self.purpose {
            Purpose::Count => classes.len() - 1 + generators.len(),
            Purpose::List => stabiliser.order() - 1,
        };
        self.charge(tree, &per_link, stabiliser.order(), charged)?;
        let mut s = Specialised {
            tree: tree.clone(),
            link_types,
            joint_types,
            incident,
            per_link,
            stabiliser,
            classes: Vec::new(),
            actions: OnceLock::new(),
        };
        s.classes = match self.purpose {
            Purpose::List => {
                // the identity is element 0, so element i's action is all[i − 1]
                let all = s.all_actions_checked()?;
                let classes = classes
                    .iter()
                    .skip(1)
                    .map(|&(rep, size)| (size, all[rep - 1].clone()))
                    .collect();
                let _ = s.actions.set(all);
                classes
            }
            Purpose::Count => {
                // the rules are invariant under H(G̃) when they are under its generators
                for g in &generators {
                    s.action(g, n)?;
                }
                classes[1..]
                    .par_iter()
                    .map(|&(rep, size)| Ok((size, s.action(&s.stabiliser.elements()[rep], n)?)))
                    .collect::<Result<_, EnumerateError>>()?
            }
        };
        Ok(s)
    }

    /// The look-up table entry of Step 5a: the distinct patterns of `link` with the
    /// `joints` incident to it, built on first use.
    fn link_table(
        &mut self,
        link: TypeName,
        joints: Vec<TypeName>,
        is_base: bool,
    ) -> Result<Arc<LinkPatterns<'c>>, EnumerateError> {
        let key = (link, joints);
        if let Some(e) = self.table.get(&key) {
            return Ok(e.clone());
        }
        let link: &'c LinkType = self.catalog.link(&key.0)?;
        let js: Vec<&'c JointType> = key
            .1
            .iter()
            .map(|j| self.catalog.joint(j))
            .collect::<Result<_, _>>()?;
        let lp = Arc::new(link_patterns(
            link,
            js,
            self.rules,
            is_base.then_some(self.mount),
            self.keyed_prismatic,
        )?);
        self.table.insert(key, lp.clone());
        Ok(lp)
    }

    /// Charges the canonical forms of `actions` group elements acting on the patterns
    /// of `per_link` against [`MAX_CANONICAL_WORK`].
    fn charge(
        &mut self,
        tree: &Tree,
        per_link: &[Arc<LinkPatterns<'c>>],
        order: usize,
        actions: usize,
    ) -> Result<(), EnumerateError> {
        let patterns: u64 = per_link.iter().map(|p| p.patterns.len() as u64).sum();
        let cost: u64 = per_link
            .iter()
            .map(|p| (p.patterns.len() as u64).saturating_mul(canonical_cost(&p.request)))
            .fold(0, u64::saturating_add);
        self.work = self
            .work
            .saturating_add((actions as u64).saturating_mul(cost));
        if self.work > MAX_CANONICAL_WORK {
            let hint = match self.purpose {
                Purpose::List => {
                    format!("{NARROW}; a count alone (--count) needs one table per conjugacy class")
                }
                Purpose::Count => NARROW.to_string(),
            };
            return Err(EnumerateError::TooLarge {
                what: format!(
                    "the symmetry tables of Step 5c (a tree of shape {:?} with {order} automorphisms keeping its types, and {patterns} link patterns, among others)",
                    level_sequence_of(tree, 0),
                ),
                size: format!("at least {} point images", self.work),
                limit: MAX_CANONICAL_WORK,
                name: "MAX_CANONICAL_WORK",
                hint,
            });
        }
        Ok(())
    }
}

impl<'c> Enumeration<'c> {
    /// Steps 1–5a for `inventory` on `catalog`, with `rules` restricting link patterns.
    /// P joints take keyed orientations when `keyed_prismatic` (Remark of 4.2).
    pub fn new(
        catalog: &'c Catalog,
        inventory: &Inventory,
        topology: &Topology,
        rules: &[Box<dyn PatternRule>],
        keyed_prismatic: bool,
    ) -> Result<Self, EnumerateError> {
        Self::with_progress(
            catalog,
            inventory,
            topology,
            rules,
            keyed_prismatic,
            &|_, _| {},
        )
    }

    /// As [`Enumeration::new`], calling `progress(done, total)` after each tree shape
    /// is prepared (`total` tree shapes in all), for a progress bar on long work.
    pub fn with_progress(
        catalog: &'c Catalog,
        inventory: &Inventory,
        topology: &Topology,
        rules: &[Box<dyn PatternRule>],
        keyed_prismatic: bool,
        progress: &dyn Fn(usize, usize),
    ) -> Result<Self, EnumerateError> {
        Self::prepare(
            catalog,
            inventory,
            topology,
            (rules, keyed_prismatic),
            Purpose::List,
            progress,
        )
    }

    /// As [`Enumeration::with_progress`], prepared for [`Enumeration::count`]: Step
    /// 5c's symmetry tables are built for one element per conjugacy class of each
    /// `H(G̃)` instead of every element (Burnside's lemma needs no more), so a star
    /// of 7 prisms round a prism (`H(G̃) = S₇`, 5040 elements, 15 classes) is counted
    /// in a fraction of a second. Listing from it still works: the per-element tables
    /// are then built on first use, without the [`MAX_CANONICAL_WORK`] check.
    pub fn counting(
        catalog: &'c Catalog,
        inventory: &Inventory,
        topology: &Topology,
        rules: &[Box<dyn PatternRule>],
        keyed_prismatic: bool,
        progress: &dyn Fn(usize, usize),
    ) -> Result<Self, EnumerateError> {
        Self::prepare(
            catalog,
            inventory,
            topology,
            (rules, keyed_prismatic),
            Purpose::Count,
            progress,
        )
    }

    fn prepare(
        catalog: &'c Catalog,
        inventory: &Inventory,
        topology: &Topology,
        (rules, keyed_prismatic): (&[Box<dyn PatternRule>], bool),
        purpose: Purpose,
        progress: &dyn Fn(usize, usize),
    ) -> Result<Self, EnumerateError> {
        let inventory = &checked_inventory(catalog, inventory)?;
        let n = inventory.links.len() + usize::from(inventory.base.is_some());
        for j in &inventory.joints {
            catalog.joint(j)?;
        }
        let fixed = inventory.base.is_some();
        let trees = tree_shapes(topology, n, fixed)?;
        let mut prep = Preparation {
            catalog,
            rules,
            mount: inventory.mounting_port(catalog)?.unwrap_or(0),
            fixed,
            keyed_prismatic,
            purpose,
            colours: Colours::of(inventory),
            table: HashMap::new(),
            specialised_count: 0,
            work: 0,
            specialised: Vec::new(),
        };
        let total_trees = trees.len();
        for (done, tree) in trees.iter().enumerate() {
            progress(done, total_trees);
            prep.tree(tree)?;
        }
        progress(total_trees, total_trees);
        Ok(Enumeration {
            catalog,
            specialised: prep.specialised,
        })
    }

    /// The number of specialised trees (Step 3's distinct assignments, all shapes).
    pub fn specialised_tree_count(&self) -> usize {
        self.specialised.len()
    }

    /// Specialised tree `k` (Step 3): its link type by vertex, joint type by edge,
    /// edges (vertex pairs, the base vertex 0 for a fixed-base robot) and the number
    /// of distinct patterns (Step 5a, rules applied) of every vertex — the range of
    /// each entry of the tuples [`Enumeration::for_each_tuple`] visits. `None` when
    /// `k` is out of range. Used by search strategies that code configurations as
    /// per-link pattern indices (the assembly strings of thesis 6.5.1).
    pub fn specialised_tree(&self, k: usize) -> Option<SpecialisedTree> {
        let s = self.specialised.get(k)?;
        Some(SpecialisedTree {
            links: s.link_types.clone(),
            joints: s.joint_types.clone(),
            edges: s.tree.edges().to_vec(),
            pattern_counts: s.sizes(),
        })
    }

    /// The shape of specialised tree `k` as a level sequence (vertex 0 the root or
    /// the centre): its key in [`EnumerationCount::by_tree`]. `None` past the last.
    pub fn tree_shape(&self, k: usize) -> Option<Vec<usize>> {
        self.specialised
            .get(k)
            .map(|s| level_sequence_of(&s.tree, 0))
    }

    /// Counts without building AIMs: per specialised tree, the product of per-link
    /// pattern counts when `H(G̃)` is trivial, else Burnside's lemma over `H(G̃)`
    /// acting on tuples of patterns, with one fixed-tuple count per
    /// conjugacy class of `H(G̃)` times the class's size.
    pub fn count(&self) -> EnumerationCount {
        let mut distinct = BigUint::zero();
        let mut brute_force = BigUint::zero();
        let mut by_tree: Vec<(Vec<usize>, BigUint)> = Vec::new();
        let mut by_specialised = Vec::new();
        for s in &self.specialised {
            let sizes = s.sizes();
            let mut total: BigUint = sizes
                .iter()
                .fold(BigUint::one(), |acc, &x| acc * BigUint::from(x));
            for (size, (source, sigma)) in &s.classes {
                total += fixed_tuples(source, sigma, &sizes) * BigUint::from(*size);
            }
            let c = total / BigUint::from(s.stabiliser.order());
            let brute = s
                .per_link
                .iter()
                .fold(BigUint::one(), |acc, p| acc * &p.allowed);
            brute_force += &brute;
            by_specialised.push(SpecialisedCount {
                links: s.link_types.clone(),
                joints: s.joint_types.clone(),
                edges: s.tree.edges().to_vec(),
                distinct: c.clone(),
                upper_bound: sizes
                    .iter()
                    .fold(BigUint::one(), |acc, &x| acc * BigUint::from(x)),
                brute_force: brute,
            });
            let shape = level_sequence_of(&s.tree, 0);
            match by_tree.iter_mut().find(|(t, _)| *t == shape) {
                Some((_, x)) => *x += &c,
                None => by_tree.push((shape, c.clone())),
            }
            distinct += c;
        }
        EnumerationCount {
            distinct,
            by_tree,
            by_specialised,
            brute_force,
        }
    }

    /// Visits every distinct configuration as (specialised tree index, pattern index
    /// of every link), in increasing order of the tuple within each tree; returns how
    /// many. The fastest way through the space: nothing is built.
    pub fn for_each_tuple(&self, mut visit: impl FnMut(usize, &[usize])) -> u64 {
        let mut count = 0;
        for (k, s) in self.specialised.iter().enumerate() {
            let sizes = s.sizes();
            if sizes.contains(&0) {
                continue;
            }
            let mut t = vec![0usize; sizes.len()];
            count += s.visit_least(&mut t, &sizes, 0, &mut |t| visit(k, t));
        }
        count
    }

    /// As [`Enumeration::for_each_tuple`], on every core (rayon): the space of each
    /// specialised tree is split on the first link with more than one pattern. `visit`
    /// is called from several threads, in no particular order; the count is exact and
    /// the same whatever the thread count.
    pub fn par_for_each_tuple(&self, visit: impl Fn(usize, &[usize]) + Sync) -> u64 {
        self.specialised
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let sizes = s.sizes();
                if sizes.contains(&0) {
                    return 0;
                }
                let n = sizes.len();
                let Some(d) = (0..n).find(|&i| sizes[i] > 1) else {
                    // one tuple, all zeros
                    return s.visit_least(&mut vec![0; n], &sizes, n, &mut |t| visit(k, t));
                };
                (0..sizes[d])
                    .into_par_iter()
                    .map(|first| {
                        let mut t = vec![0usize; n];
                        t[d] = first;
                        s.visit_least(&mut t, &sizes, d + 1, &mut |t| visit(k, t))
                    })
                    .sum::<u64>()
            })
            .sum()
    }

    /// The space cut into blocks, for sharding it over workers or machines
    /// (`modrob-dist`): a block holds the tuples of one specialised tree whose first
    /// entry with more than one pattern (Step 5a) takes one value, the split that
    /// [`Enumeration::par_for_each_tuple`] makes. Visiting the blocks in the order
    /// returned with [`Enumeration::for_each_tuple_in_block`] visits every tuple in
    /// the order of [`Enumeration::for_each_tuple`], so a block's index is a
    /// deterministic rank for ranges of the space. A specialised tree with one tuple
    /// is one block; a tree with a link of no pattern has none.
    pub fn blocks(&self) -> Vec<TupleBlock> {
        let mut out = Vec::new();
        for (k, s) in self.specialised.iter().enumerate() {
            let sizes = s.sizes();
            if sizes.contains(&0) {
                continue;
            }
            match (0..sizes.len()).find(|&i| sizes[i] > 1) {
                Some(d) => out.extend((0..sizes[d]).map(|value| TupleBlock {
                    tree: k,
                    position: d,
                    value,
                })),
                None => out.push(TupleBlock {
                    tree: k,
                    position: sizes.len(),
                    value: 0,
                }),
            }
        }
        out
    }

    /// Visits the distinct configurations of `block` (one of [`Enumeration::blocks`])
    /// as [`Enumeration::for_each_tuple`] does, in the same order; returns how many.
    /// A block that is not one of this enumeration's visits nothing.
    pub fn for_each_tuple_in_block(
        &self,
        block: &TupleBlock,
        mut visit: impl FnMut(usize, &[usize]),
    ) -> u64 {
        let Some(s) = self.specialised.get(block.tree) else {
            return 0;
        };
        let sizes = s.sizes();
        let n = sizes.len();
        let valid = !sizes.contains(&0)
            && (0..block.position.min(n)).all(|i| sizes[i] == 1)
            && if block.position < n {
                sizes[block.position] > 1 && block.value < sizes[block.position]
            } else {
                block.position == n && block.value == 0
            };
        if !valid {
            return 0;
        }
        let mut t = vec![0usize; n];
        if block.position < n {
            t[block.position] = block.value;
        }
        let from = (block.position + 1).min(n);
        s.visit_least(&mut t, &sizes, from, &mut |t| visit(block.tree, t))
    }

    /// The AIM of specialised tree `k` with per-link pattern indices `tuple`: rows are
    /// the tree's vertices (the base first for a fixed-base robot), columns its edges.
    pub fn aim(&self, k: usize, tuple: &[usize]) -> Result<Aim, EnumerateError> {
        let s = &self.specialised[k];
        let ends: Vec<[End; 2]> = s
            .tree
            .edges()
            .iter()
            .enumerate()
            .map(|(e, &(x, y))| [s.end(x, e, tuple[x]), s.end(y, e, tuple[y])])
            .collect();
        Aim::new(s.link_types.clone(), s.joint_types.clone(), ends)
            .map_err(|e| EnumerateError::Pattern(e.to_string()))
    }

    /// Every distinct configuration as an AIM, lazily (see [`Enumeration::for_each_tuple`]).
    pub fn aims(&self) -> impl Iterator<Item = Aim> + '_ {
        self.specialised.iter().enumerate().flat_map(move |(k, s)| {
            TupleIter::new(s.sizes())
                .filter(move |t| s.is_least(t))
                .filter_map(move |t| self.aim(k, &t).ok())
        })
    }

    /// The catalog enumerated over.
    pub fn catalog(&self) -> &'c Catalog {
        self.catalog
    }
}

impl From<EnumerationCount> for ShapeCount {
    /// The totals and the per-shape counts, without the per-specialised-tree detail.
    fn from(c: EnumerationCount) -> Self {
        ShapeCount {
            distinct: c.distinct,
            brute_force: c.brute_force,
            by_tree: c.by_tree,
        }
    }
}

/// RobotEnumerate's counts of an inventory (4.3) by the cheapest exact method, the
/// one `modrob enumerate --count` and the Python `modrob.count` use: serial chains
/// of two links or more by the transfer matrix ([`serial_count`]), stars by Pólya on
/// the centre ([`star_count`], where it applies), everything else by Burnside over
/// `H(G̃)` on an enumeration prepared for counting ([`Enumeration::counting`], which
/// calls `progress(done, total)` per tree shape). All three give the same numbers.
pub fn count_configurations(
    catalog: &Catalog,
    inventory: &Inventory,
    topology: &Topology,
    rules: &[Box<dyn PatternRule>],
    keyed_prismatic: bool,
    progress: &dyn Fn(usize, usize),
) -> Result<ShapeCount, EnumerateError> {
    let n = inventory.links.len() + usize::from(inventory.base.is_some());
    let formula = match topology {
        Topology::Serial if n >= 2 => {
            Some(serial_count(catalog, inventory, rules, keyed_prismatic)?)
        }
        Topology::Star => star_count(catalog, inventory, rules, keyed_prismatic)?,
        _ => None,
    };
    match formula {
        Some(c) => Ok(c),
        None => Ok(Enumeration::counting(
            catalog,
            inventory,
            topology,
            rules,
            keyed_prismatic,
            progress,
        )?
        .count()
        .into()),
    }
}

/// Whether tuple `t` is not greater than `η·t`, given η's action (source vertex of
/// each target and σ maps by target).
fn least_against(t: &[usize], source: &[usize], sigma: &[Vec<usize>]) -> bool {
    for w in 0..t.len() {
        let b = sigma[w][t[source[w]]];
        match t[w].cmp(&b) {
            std::cmp::Ordering::Less => return true,
            std::cmp::Ordering::Greater => return false,
            std::cmp::Ordering::Equal => {}
        }
    }
    true
}

/// The number of tuples fixed by η: over each cycle of η on vertices, the patterns
/// of the cycle's first vertex that come back to themselves around the cycle.
fn fixed_tuples(source: &[usize], sigma: &[Vec<usize>], sizes: &[usize]) -> BigUint {
    let n = sizes.len();
    // target of each source: η(v)
    let mut image = vec![0usize; n];
    for w in 0..n {
        image[source[w]] = w;
    }
    let mut seen = vec![false; n];
    let mut total = BigUint::one();
    for start in 0..n {
        if seen[start] {
            continue;
        }
        let mut cycle = vec![start];
        seen[start] = true;
        let mut v = image[start];
        while v != start {
            seen[v] = true;
            cycle.push(v);
            v = image[v];
        }
        let fixed = (0..sizes[start])
            .filter(|&i| {
                let mut x = i;
                let mut v = start;
                for _ in 0..cycle.len() {
                    let w = image[v];
                    x = sigma[w][x];
                    v = w;
                }
                x == i
            })
            .count();
        total *= BigUint::from(fixed);
    }
    total
}

/// Advances `t` as an odometer over positions `from..` (the last fastest, position
/// `i` running through `0..sizes[i]`); `false` when it wraps round to all zeros.
fn advance(t: &mut [usize], sizes: &[usize], from: usize) -> bool {
    for i in (from..t.len()).rev() {
        t[i] += 1;
        if t[i] < sizes[i] {
            return true;
        }
        t[i] = 0;
    }
    false
}

struct TupleIter {
    sizes: Vec<usize>,
    next: Option<Vec<usize>>,
}

impl TupleIter {
    fn new(sizes: Vec<usize>) -> Self {
        let next = (!sizes.contains(&0)).then(|| vec![0; sizes.len()]);
        TupleIter { sizes, next }
    }
}

impl Iterator for TupleIter {
    type Item = Vec<usize>;
    fn next(&mut self) -> Option<Vec<usize>> {
        let current = self.next.take()?;
        let mut t = current.clone();
        if advance(&mut t, &self.sizes, 0) {
            self.next = Some(t);
        }
        Some(current)
    }
}

impl LinkPatterns<'_> {
    /// Every placement allowed by the rules, symmetry ignored (Remark 3); a base with
    /// one joint offers its one attachment, the least on its mounting port.
    fn allowed_placements(&self, rules: &[Box<dyn PatternRule>]) -> Vec<JointPattern> {
        let js = self.request.joints().to_vec();
        if js.is_empty() {
            return vec![JointPattern {
                ports: vec![],
                orientations: vec![],
            }];
        }
        let mut all: Vec<JointPattern> = self
            .request
            .placements()
            .into_iter()
            .filter(|p| rules.iter().all(|r| r.allows(self.request.link(), &js, p)))
            .collect();
        if let Some(port) = self.single_attachment {
            all.retain(|p| p.ports[0] == port);
            all.truncate(1);
        }
        all
    }
}

pub(crate) fn link_patterns<'c>(
    link: &'c LinkType,
    joints: Vec<&'c JointType>,
    rules: &[Box<dyn PatternRule>],
    base_port: Option<usize>,
    keyed_prismatic: bool,
) -> Result<LinkPatterns<'c>, EnumerateError> {
    let request =
        PatternRequest::with_keyed_prismatic(link, joints, Labelling::Labelled, keyed_prismatic)
            .map_err(|e| EnumerateError::Pattern(e.to_string()))?;
    let js = request.joints().to_vec();
    let distinct = request.count().distinct;
    if distinct > BigUint::from(MAX_LINK_PATTERNS) {
        let names: Vec<&str> = js.iter().map(|j| j.name.as_str()).collect();
        return Err(EnumerateError::TooLarge {
            what: format!(
                "distinct patterns of link `{}` with labelled joints {} (Step 5a)",
                link.name,
                names.join(",")
            ),
            size: distinct.to_string(),
            limit: MAX_LINK_PATTERNS,
            name: "MAX_LINK_PATTERNS",
            hint: NARROW.into(),
        });
    }
    let work = distinct.clone() * BigUint::from(canonical_cost(&request));
    if work > BigUint::from(MAX_CANONICAL_WORK) {
        let names: Vec<&str> = js.iter().map(|j| j.name.as_str()).collect();
        return Err(EnumerateError::TooLarge {
            what: format!(
                "listing and indexing the {distinct} distinct patterns of link `{}` with labelled joints {} (Step 5a)",
                link.name,
                names.join(",")
            ),
            size: format!("{work} point images"),
            limit: MAX_CANONICAL_WORK,
            name: "MAX_CANONICAL_WORK",
            hint: NARROW.into(),
        });
    }
    let allowed = |p: &JointPattern| rules.iter().all(|r| r.allows(link, &js, p));
    let mut patterns: Vec<JointPattern> = if request.joints().is_empty() {
        vec![JointPattern {
            ports: vec![],
            orientations: vec![],
        }]
    } else {
        request
            .representatives()
            .map_err(|e| EnumerateError::Pattern(e.to_string()))?
            .filter(|p| allowed(p))
            .collect()
    };
    // "only one way to attach a revolute joint to the base" (Example 4.18): a base
    // with one joint offers one attachment, the least pattern on its mounting port.
    let single_attachment = base_port.filter(|_| request.joints().len() == 1);
    if let Some(port) = single_attachment {
        patterns.retain(|p| p.ports[0] == port);
        patterns.truncate(1);
    }
    let index = patterns
        .iter()
        .enumerate()
        .map(|(i, p)| (request.canonical(p), i))
        .collect();
    let mut lp = LinkPatterns {
        request,
        single_attachment,
        allowed: BigUint::zero(),
        patterns,
        index,
    };
    // Remark 3's placements: by formula without rules, else tested one by one
    let placements = lp.request.placement_count();
    lp.allowed = if lp.request.joints().is_empty() {
        BigUint::one()
    } else if rules.is_empty() {
        placements
    } else {
        if placements > BigUint::from(MAX_RULE_PLACEMENTS) {
            return Err(EnumerateError::TooLarge {
                what: format!(
                    "placements of link `{}` to test against the rules (the count with symmetry ignored, Remark 3)",
                    link.name
                ),
                size: placements.to_string(),
                limit: MAX_RULE_PLACEMENTS,
                name: "MAX_RULE_PLACEMENTS",
                hint: NARROW.into(),
            });
        }
        let mut n = 0u64;
        lp.request.for_each_placement(&mut |p| {
            n += u64::from(rules.iter().all(|r| r.allows(link, &js, p)));
        });
        BigUint::from(n)
    };
    if lp.single_attachment.is_some() {
        // The one attachment on the mounting port, if the rules allow it there.
        lp.allowed = BigUint::from(u8::from(!lp.patterns.is_empty()));
    }
    Ok(lp)
}

impl Specialised<'_> {
    /// The number of distinct patterns of every vertex: tuple entry `v` ranges over
    /// `0..sizes[v]`.
    fn sizes(&self) -> Vec<usize> {
        self.per_link.iter().map(|p| p.patterns.len()).collect()
    }

    /// Whether tuple `t` is the least in its `H(G̃)`-orbit (Step 5c): the one kept.
    fn is_least(&self, t: &[usize]) -> bool {
        self.all_actions()
            .iter()
            .all(|(src, sigma)| least_against(t, src, sigma))
    }

    /// Every non-identity element's action, built on first use.
    fn all_actions(&self) -> &[Action] {
        // an enumeration prepared for counting checked the rules' invariance on the
        // generators, so no element's action fails; none is dropped in practice
        self.actions
            .get_or_init(|| self.all_actions_checked().unwrap_or_default())
    }

    /// Every non-identity element's action, or the first failure.
    fn all_actions_checked(&self) -> Result<Vec<Action>, EnumerateError> {
        let n = self.tree.vertex_count();
        self.stabiliser
            .elements()
            .par_iter()
            .filter(|p| !p.is_identity())
            .map(|eta| self.action(eta, n))
            .collect()
    }

    /// Visits every tuple from `t` on that is least in its orbit, running positions
    /// `from..` through all their values (see [`advance`]) and holding the others;
    /// returns how many it visited.
    fn visit_least(
        &self,
        t: &mut [usize],
        sizes: &[usize],
        from: usize,
        visit: &mut impl FnMut(&[usize]),
    ) -> u64 {
        let mut count = 0;
        loop {
            if self.is_least(t) {
                visit(t);
                count += 1;
            }
            if !advance(t, sizes, from) {
                return count;
            }
        }
    }

    fn end(&self, v: usize, e: usize, pattern: usize) -> End {
        let pos = self.incident[v].iter().position(|&x| x == e).unwrap_or(0);
        let p = &self.per_link[v].patterns[pattern];
        End {
            link: v,
            entry: Entry {
                port: p.ports[pos],
                orientation: p.orientations[pos],
            },
        }
    }

    /// η's action on tuples (see [`Specialised::actions`]).
    fn action(&self, eta: &Perm, n: usize) -> Result<Action, EnumerateError> {
        let mut source = vec![0usize; n];
        let mut sigma = vec![Vec::new(); n];
        for v in 0..n {
            let w = eta.image(v);
            source[w] = v;
            let from = &self.per_link[v];
            let to = &self.per_link[w];
            let mut map = Vec::with_capacity(from.patterns.len());
            for p in &from.patterns {
                let d = p.ports.len();
                let mut moved = JointPattern {
                    ports: vec![0; d],
                    orientations: vec![None; d],
                };
                for (k, &e) in self.incident[v].iter().enumerate() {
                    let e2 = eta.image(n + e) - n;
                    let pos = self.incident[w]
                        .iter()
                        .position(|&x| x == e2)
                        .ok_or_else(|| {
                            EnumerateError::Pattern(
                                "automorphism does not map incident edges".into(),
                            )
                        })?;
                    moved.ports[pos] = p.ports[k];
                    moved.orientations[pos] = p.orientations[k];
                }
                let class = to.index.get(&to.request.canonical(&moved)).copied();
                match class {
                    Some(c) => map.push(c),
                    None => {
                        return Err(EnumerateError::RuleNotInvariant(
                            "a rule or the base's single attachment".into(),
                        ))
                    }
                }
            }
            sigma[w] = map;
        }
        Ok((source, sigma))
    }
}

/// The brute-force enumerator of Remark 3, for tests: the same specialised trees,
/// then every combination of per-link placements (symmetry ignored, rules applied),
/// deduplicated by canonical form ([`Aim::canonical_form`]). Returns the distinct
/// canonical AIMs and the number of configurations generated.
pub fn brute_force(
    catalog: &Catalog,
    inventory: &Inventory,
    topology: &Topology,
    rules: &[Box<dyn PatternRule>],
) -> Result<(HashSet<Aim>, u64), EnumerateError> {
    let e = Enumeration::new(catalog, inventory, topology, rules, false)?;
    let canonizer = Canonizer::new(catalog);
    let mut seen = HashSet::new();
    let mut generated = 0u64;
    for s in &e.specialised {
        let placements: Vec<Vec<JointPattern>> = s
            .per_link
            .iter()
            .map(|lp| lp.allowed_placements(rules))
            .collect();
        let sizes: Vec<usize> = placements.iter().map(Vec::len).collect();
        for t in TupleIter::new(sizes) {
            generated += 1;
            let ends: Vec<[End; 2]> = s
                .tree
                .edges()
                .iter()
                .enumerate()
                .map(|(edge, &(x, y))| {
                    let end = |v: usize| {
                        let pos = s.incident[v].iter().position(|&z| z == edge).unwrap_or(0);
                        let p = &placements[v][t[v]];
                        End {
                            link: v,
                            entry: Entry {
                                port: p.ports[pos],
                                orientation: p.orientations[pos],
                            },
                        }
                    };
                    [end(x), end(y)]
                })
                .collect();
            let aim = Aim::new(s.link_types.clone(), s.joint_types.clone(), ends)
                .map_err(|e| EnumerateError::Pattern(e.to_string()))?;
            let canon = canonizer
                .canonical_form(&aim)
                .map_err(|e| EnumerateError::Pattern(e.to_string()))?;
            seen.insert(canon);
        }
    }
    Ok((seen, generated))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tree_counts_are_what_the_generators_list() {
        for n in 1..=13 {
            assert_eq!(
                tree_count(n, false),
                BigUint::from(FreeTrees::new(n).count()),
                "free {n}"
            );
            assert_eq!(
                tree_count(n, true),
                BigUint::from(RootedTrees::new(n).count()),
                "rooted {n}"
            );
        }
        // OEIS A000055(40), A000081(30)
        assert_eq!(tree_count(40, false).to_string(), "363990257783343");
        assert_eq!(tree_count(30, true).to_string(), "354426847597");
    }

    #[test]
    fn paths_and_stars_are_built_as_the_generators_list_them() {
        for n in 1..=11 {
            for fixed in [false, true] {
                let all: Vec<Vec<usize>> = if fixed {
                    RootedTrees::new(n).collect()
                } else {
                    FreeTrees::new(n).collect()
                };
                for topology in [Topology::Serial, Topology::Star] {
                    let keep = |l: &Vec<usize>| {
                        let t = Tree::from_level_sequence(l).unwrap();
                        match topology {
                            Topology::Serial => {
                                t.is_path() && (!fixed || t.neighbours(0).len() <= 1)
                            }
                            _ => t.is_star(),
                        }
                    };
                    let filtered: Vec<Vec<usize>> =
                        all.iter().filter(|l| keep(l)).cloned().collect();
                    let built: Vec<Vec<usize>> = shapes(&topology, n, fixed)
                        .unwrap()
                        .into_iter()
                        .filter(|l| keep(l))
                        .collect();
                    assert_eq!(built, filtered, "{topology:?} n = {n} fixed = {fixed}");
                }
            }
        }
    }
}

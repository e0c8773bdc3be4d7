//! Property tests of the AIM model (issue 3):
//! - random relabelling of links and joints and random rotations of every link
//!   (from its group) never change the canonical form;
//! - on small random trees, equality of canonical forms agrees with a brute-force
//!   search over every type-preserving vertex bijection × every rotation of every
//!   link (Defs. 4.10, 4.12 read literally);
//! - text and hashed AIM round trips;
//! - the parser (and validation and canonical form after it) never panics.

use modrob_aim::hashed::{HashedAim, TypeNumbering};
use modrob_aim::{Aim, Catalog, End, Entry};
use modrob_groups::Perm;
use proptest::prelude::*;

/// SplitMix64: a small deterministic generator driven by a proptest seed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[self.below(v.len())]
    }
}

/// Which types a random tree may use.
struct Kinds {
    links: &'static [&'static str],
    joints: &'static [&'static str],
    fixed_base: bool,
}

const MIXED: Kinds = Kinds {
    links: &["L", "B"],
    joints: &["R", "P", "H", "C", "Rl"],
    fixed_base: true,
};
/// Few types, so that automorphisms and symmetric patterns are common.
const PLAIN: Kinds = Kinds {
    links: &["L"],
    joints: &["R"],
    fixed_base: false,
};
const HYBRID_SMALL: Kinds = Kinds {
    links: &["L", "B"],
    joints: &["R", "Rl"],
    fixed_base: true,
};

fn ports_of(t: &str) -> usize {
    if t == "L" {
        10
    } else {
        6
    }
}

/// A random valid tree AIM with `m` links.
fn random_tree(rng: &mut Rng, m: usize, kinds: &Kinds) -> Aim {
    let mut links: Vec<String> = (0..m).map(|_| rng.pick(kinds.links).to_string()).collect();
    if kinds.fixed_base && rng.below(3) == 0 {
        links[0] = "FB".into();
    }
    let mut free: Vec<Vec<usize>> = links.iter().map(|t| (0..ports_of(t)).collect()).collect();
    let mut joints = Vec::new();
    let mut ends = Vec::new();
    for child in 1..m {
        let candidates: Vec<usize> = (0..child).filter(|&p| !free[p].is_empty()).collect();
        let parent = *rng.pick(&candidates);
        let jt = rng.pick(kinds.joints).to_string();
        let mut end = |rng: &mut Rng, link: usize| {
            let i = rng.below(free[link].len());
            let port = free[link].swap_remove(i);
            let orientation = match jt.as_str() {
                "Rl" => Some(rng.below(4)),
                "P" if rng.below(2) == 0 => Some(rng.below(4)),
                _ => None,
            };
            End {
                link,
                entry: Entry { port, orientation },
            }
        };
        let a = end(rng, parent);
        let b = end(rng, child);
        joints.push(jt);
        ends.push([a, b]);
    }
    Aim::new(links, joints, ends).expect("a random tree is well formed")
}

fn random_perm(rng: &mut Rng, n: usize) -> Perm {
    let mut v: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        v.swap(i, rng.below(i + 1));
    }
    Perm::from_images(v).expect("a shuffle is a permutation")
}

/// Random relabelling of links and joints and a random rotation of every link.
fn disguise(rng: &mut Rng, aim: &Aim, catalog: &Catalog) -> Aim {
    let mut b = aim
        .relabelled(
            &random_perm(rng, aim.link_count()),
            &random_perm(rng, aim.joint_count()),
        )
        .expect("degrees match");
    for i in 0..b.link_count() {
        let group = catalog.link(&b.link_types()[i]).unwrap().rotation_group();
        let r = rng.pick(group.rotations()).clone();
        b.rotate_link(i, &r).expect("valid");
    }
    b
}

/// Moves one joint end to another free port, or turns its keyed orientation.
fn perturb(rng: &mut Rng, aim: &Aim) -> Aim {
    if aim.joint_count() == 0 {
        return aim.clone();
    }
    let mut ends = aim.all_ends().to_vec();
    let j = rng.below(ends.len());
    let side = rng.below(2);
    let link = ends[j][side].link;
    let n = ports_of(&aim.link_types()[link]);
    let used: Vec<usize> = ends
        .iter()
        .flatten()
        .filter(|e| e.link == link)
        .map(|e| e.entry.port)
        .collect();
    let free: Vec<usize> = (0..n).filter(|p| !used.contains(p)).collect();
    let e = &mut ends[j][side].entry;
    match e.orientation {
        Some(s) if free.is_empty() || rng.below(2) == 0 => e.orientation = Some((s + 1) % 4),
        _ if !free.is_empty() => e.port = *rng.pick(&free),
        _ => {}
    }
    Aim::new(aim.link_types().to_vec(), aim.joint_types().to_vec(), ends).expect("well formed")
}

/// Whether some rotation of link type `t` maps every `from` entry to its `to` entry.
fn rotation_maps(catalog: &Catalog, t: &str, pairs: &[(Entry, Entry)]) -> bool {
    let group = catalog.link(t).unwrap().rotation_group();
    let k = group.orientations_per_port();
    group.rotations().iter().any(|r| {
        pairs.iter().all(|(a, b)| {
            let q = r.ports.image(a.port);
            q == b.port
                && match (a.orientation, b.orientation) {
                    (None, None) => true,
                    (Some(s), Some(t)) => r.orientations.image(a.port * k + s) == q * k + t,
                    _ => false,
                }
        })
    })
}

/// Defs. 4.10/4.12 by exhaustive search.
fn brute_force_equivalent(a: &Aim, b: &Aim, catalog: &Catalog) -> bool {
    let m = a.link_count();
    if m != b.link_count() || a.joint_count() != b.joint_count() {
        return false;
    }
    let mut sigma: Vec<usize> = Vec::with_capacity(m);
    let mut used = vec![false; m];
    fn search(a: &Aim, b: &Aim, c: &Catalog, sigma: &mut Vec<usize>, used: &mut [bool]) -> bool {
        let m = a.link_count();
        if sigma.len() == m {
            return check(a, b, c, sigma);
        }
        let i = sigma.len();
        for v in 0..m {
            if !used[v] && a.link_types()[i] == b.link_types()[v] {
                used[v] = true;
                sigma.push(v);
                if search(a, b, c, sigma, used) {
                    return true;
                }
                sigma.pop();
                used[v] = false;
            }
        }
        false
    }
    fn check(a: &Aim, b: &Aim, c: &Catalog, sigma: &[usize]) -> bool {
        let mut pairs: Vec<Vec<(Entry, Entry)>> = vec![Vec::new(); a.link_count()];
        for (j, pair) in a.all_ends().iter().enumerate() {
            let (u, w) = (sigma[pair[0].link], sigma[pair[1].link]);
            let Some(k) = b.all_ends().iter().position(|q| {
                (q[0].link == u && q[1].link == w) || (q[0].link == w && q[1].link == u)
            }) else {
                return false;
            };
            if a.joint_types()[j] != b.joint_types()[k] {
                return false;
            }
            for e in pair {
                let target = b.entry(sigma[e.link], k).expect("joint k is on that link");
                pairs[e.link].push((e.entry, target));
            }
        }
        (0..a.link_count()).all(|i| rotation_maps(c, &a.link_types()[i], &pairs[i]))
    }
    search(a, b, catalog, &mut sigma, &mut used)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn canonical_form_is_invariant(seed in any::<u64>(), m in 1usize..=30, plain in any::<bool>()) {
        let c = Catalog::thesis();
        let mut rng = Rng(seed);
        let a = random_tree(&mut rng, m, if plain { &PLAIN } else { &MIXED });
        a.validate(&c).unwrap();
        let ca = a.canonical_form(&c).unwrap();
        ca.validate(&c).unwrap();
        prop_assert_eq!(&ca.canonical_form(&c).unwrap(), &ca);
        for _ in 0..3 {
            let b = disguise(&mut rng, &a, &c);
            prop_assert_eq!(&b.canonical_form(&c).unwrap(), &ca);
        }
    }

    #[test]
    fn canonical_form_agrees_with_brute_force(seed in any::<u64>(), m in 1usize..=6, kind in 0usize..3) {
        let c = Catalog::thesis();
        let mut rng = Rng(seed);
        let kinds = [&PLAIN, &HYBRID_SMALL, &MIXED][kind];
        let a = random_tree(&mut rng, m, kinds);
        let mut b = disguise(&mut rng, &a, &c);
        if rng.below(2) == 0 {
            b = perturb(&mut rng, &b);
        }
        let canon_equal = a.canonical_form(&c).unwrap() == b.canonical_form(&c).unwrap();
        prop_assert_eq!(canon_equal, brute_force_equivalent(&a, &b, &c));
        // The canonical form is in the class of its AIM.
        prop_assert!(brute_force_equivalent(&a, &a.canonical_form(&c).unwrap(), &c));
    }

    #[test]
    fn independent_small_trees_agree_with_brute_force(seed in any::<u64>(), m in 2usize..=4) {
        let c = Catalog::thesis();
        let mut rng = Rng(seed);
        let a = random_tree(&mut rng, m, &PLAIN);
        let b = random_tree(&mut rng, m, &PLAIN);
        let canon_equal = a.canonical_form(&c).unwrap() == b.canonical_form(&c).unwrap();
        prop_assert_eq!(canon_equal, brute_force_equivalent(&a, &b, &c));
    }

    #[test]
    fn text_round_trip(seed in any::<u64>(), m in 1usize..=25) {
        let mut rng = Rng(seed);
        let a = random_tree(&mut rng, m, &MIXED);
        prop_assert_eq!(Aim::parse(&a.to_text()).unwrap(), a);
    }

    #[test]
    fn hashed_round_trip(seed in any::<u64>(), m in 2usize..=25) {
        let c = Catalog::thesis();
        let mut rng = Rng(seed);
        let a = random_tree(&mut rng, m, &Kinds { links: &["L", "B"], joints: &["R", "H", "C"], fixed_base: true });
        for nb in [TypeNumbering::from_catalog(&c), TypeNumbering::new(&["B", "FB", "L"], &["C", "H", "R"]).unwrap()] {
            let h = HashedAim::from_aim(&a, &nb).unwrap();
            prop_assert_eq!(&h.to_aim().unwrap(), &a);
            prop_assert_eq!(&HashedAim::from_matrix(h.matrix().to_vec(), &nb).unwrap(), &h);
            prop_assert_eq!(h.ev_list(), a.ev_list());
        }
    }

    #[test]
    fn parser_never_panics_on_strings(s in "\\PC*") {
        let c = Catalog::thesis();
        if let Ok(a) = Aim::parse(&s) {
            let _ = a.validate(&c);
            let _ = a.canonical_form(&c);
        }
    }

    #[test]
    fn parser_never_panics_on_token_soup(
        toks in prop::collection::vec(prop::sample::select(vec![
            "0", "1", "2", "9", "10", "11", "3/2", "9/5", "0/1", "1/0", "L", "B", "FB",
            "R", "P", "Rl", "C", "H", "Q", "#", "\n", "\n", "\n", " ", "x", "/",
            "99999999999999999999999", "-1", "+3",
        ]), 0..60)
    ) {
        let c = Catalog::thesis();
        let s = toks.join(" ");
        if let Ok(a) = Aim::parse(&s) {
            prop_assert_eq!(Aim::parse(&a.to_text()).unwrap(), a.clone());
            if a.validate(&c).is_ok() {
                let canon = a.canonical_form(&c).unwrap();
                prop_assert!(canon.is_equivalent(&a, &c).unwrap());
            }
        }
    }

    #[test]
    fn arbitrary_matrices_never_panic(rows in prop::collection::vec(prop::collection::vec(0usize..12, 0..5), 0..6)) {
        let c = Catalog::thesis();
        let n = rows.first().map_or(0, Vec::len);
        let links = vec!["L".to_string(); rows.len()];
        if let Ok(a) = Aim::from_matrix(&rows, links, vec!["R".to_string(); n]) {
            if a.validate(&c).is_ok() {
                let _ = a.canonical_form(&c).unwrap();
            }
        }
        let nb = TypeNumbering::from_catalog(&c);
        let hashed: Vec<Vec<u64>> = rows.iter().map(|r| r.iter().map(|&x| x as u64 * 7).collect()).collect();
        let _ = HashedAim::from_matrix(hashed, &nb);
    }
}

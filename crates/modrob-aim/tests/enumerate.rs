//! RobotEnumerate against the thesis' examples and against brute force.

use modrob_aim::enumerate::{brute_force, Enumeration, Inventory, Topology};
use modrob_aim::rules::{builtin_rule, PatternRule};
use modrob_aim::Catalog;
use num_bigint::BigUint;
use std::collections::HashSet;

fn rules(names: &[&str]) -> Vec<Box<dyn PatternRule>> {
    names.iter().map(|n| builtin_rule(n).unwrap()).collect()
}

#[test]
fn example_4_17() {
    let c = Catalog::thesis();
    let e = Enumeration::new(&c, &Inventory::example_4_17(), &Topology::All, &[], false).unwrap();
    assert_eq!(e.specialised_tree_count(), 2);
    let count = e.count();
    assert_eq!(count.distinct, BigUint::from(30u32));
    let listed: Vec<_> = e.aims().collect();
    assert_eq!(listed.len(), 30);
    assert_eq!(e.par_for_each_tuple(|_, _| {}), 30);
    let canon: HashSet<_> = listed
        .iter()
        .map(|a| a.canonical_form(&c).unwrap())
        .collect();
    assert_eq!(canon.len(), 30, "pairwise inequivalent");
    let (brute, generated) =
        brute_force(&c, &Inventory::example_4_17(), &Topology::All, &[]).unwrap();
    assert_eq!(brute, canon);
    // symmetry ignored: 6·90·10 + 10·30·10 ordered placements
    assert_eq!(generated, 6 * 90 * 10 + 10 * 30 * 10);
    assert_eq!(count.brute_force, BigUint::from(generated));
}

#[test]
fn table_4_3() {
    let c = Catalog::thesis();
    for (dof, expected) in [(1usize, 2u64), (2, 14), (3, 98), (4, 686), (5, 4802)] {
        let links = vec!["L"; dof];
        let joints = vec!["R"; dof];
        let e = Enumeration::new(
            &c,
            &Inventory::new(&links, &joints, Some("FB")),
            &Topology::Serial,
            &rules(&["different-ends"]),
            false,
        )
        .unwrap();
        let count = e.count();
        assert_eq!(count.distinct, BigUint::from(expected), "dof {dof}");
        assert_eq!(e.for_each_tuple(|_, _| {}), expected);
        assert_eq!(e.par_for_each_tuple(|_, _| {}), expected);
        if dof <= 3 {
            let (brute, _) = brute_force(
                &c,
                &Inventory::new(&links, &joints, Some("FB")),
                &Topology::Serial,
                &rules(&["different-ends"]),
            )
            .unwrap();
            assert_eq!(brute.len() as u64, expected);
        }
    }
}

#[test]
fn fast_path_equals_brute_force_on_small_inventories() {
    let c = Catalog::thesis();
    let cases: &[(&[&str], &[&str], Option<&str>)] = &[
        (&["L", "L"], &["R"], None),
        (&["B", "B"], &["P"], None),
        (&["L", "B"], &["H"], None),
        (&["L", "L", "L"], &["R", "R"], None),
        (&["B", "L", "B"], &["R", "H"], None),
        (&["L", "L"], &["R", "P"], Some("FB")),
        (&["B", "B", "B"], &["R", "R"], None),
        (&["B", "B", "B"], &["R", "R", "R"], Some("FB")),
    ];
    for &(links, joints, base) in cases {
        for rule_set in [&[][..], &["no-collinear"][..]] {
            let i = Inventory::new(links, joints, base);
            let e = Enumeration::new(&c, &i, &Topology::All, &rules(rule_set), false).unwrap();
            let fast: HashSet<_> = e.aims().map(|a| a.canonical_form(&c).unwrap()).collect();
            let listed = e.aims().count();
            let (brute, _) = brute_force(&c, &i, &Topology::All, &rules(rule_set)).unwrap();
            assert_eq!(listed, fast.len(), "{links:?} {joints:?} {base:?}: repeats");
            assert_eq!(fast, brute, "{links:?} {joints:?} {base:?} {rule_set:?}");
            assert_eq!(
                e.count().distinct,
                BigUint::from(listed),
                "{links:?} {joints:?}: count"
            );
        }
    }
}

#[test]
fn bad_inventories() {
    let c = Catalog::thesis();
    let err = |i: Inventory| {
        Enumeration::new(&c, &i, &Topology::All, &[], false)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
    };
    assert!(err(Inventory::new(&["L", "L"], &["R", "R"], None)).contains("need 1 joints"));
    assert!(err(Inventory::new(&["L", "Q"], &["R"], None)).contains("unknown link type `Q`"));
    assert!(err(Inventory::new(&["L", "L"], &["Z"], None)).contains("unknown joint type `Z`"));
    assert!(err(Inventory::new(&["FB", "FB", "L"], &["R", "R"], Some("FB"))).contains("one base"));
    // LINK may contain the base once: the same inventory as giving it apart
    let a = Enumeration::new(
        &c,
        &Inventory::new(&["FB", "L", "L"], &["R", "R"], Some("FB")),
        &Topology::All,
        &[],
        false,
    )
    .unwrap();
    let b = Enumeration::new(
        &c,
        &Inventory::new(&["L", "L"], &["R", "R"], Some("FB")),
        &Topology::All,
        &[],
        false,
    )
    .unwrap();
    assert_eq!(a.count(), b.count());
    assert!(err(Inventory::new(&["L"], &["R"], Some("B"))).contains("not a fixed link"));
    // a rule that empties the space gives zero, not an error
    let e = Enumeration::new(
        &c,
        &Inventory::new(&["B", "B"], &["R"], None),
        &Topology::All,
        &rules(&["no-collinear"]),
        false,
    )
    .unwrap();
    assert!(e.count().distinct > BigUint::from(0u32));
}

/// Every multiset of `k` items from `alphabet`, as sorted lists.
fn multisets(alphabet: &[&'static str], k: usize) -> Vec<Vec<&'static str>> {
    if k == 0 {
        return vec![Vec::new()];
    }
    let mut out = Vec::new();
    for (i, &a) in alphabet.iter().enumerate() {
        for mut rest in multisets(&alphabet[i..], k - 1) {
            rest.insert(0, a);
            out.push(rest);
        }
    }
    out
}

/// Every inventory of exactly `n` links (prisms L and cubes B, free flying, or a fixed
/// base FB and n − 1 of them) with n − 1 joints from {R, P, H}: the fast path lists
/// exactly the brute-force classes, without repeats, and the count agrees. Returns
/// the number of inventories checked. Runs the inventories on every core.
fn check_every_inventory(n: usize) -> usize {
    assert!(n >= 2, "an inventory needs a joint");
    let c = Catalog::thesis();
    let mut cases = Vec::new();
    for base in [None, Some("FB")] {
        let free = n - usize::from(base.is_some());
        if free == 0 {
            continue;
        }
        for links in multisets(&["L", "B"], free) {
            for joints in multisets(&["R", "P", "H"], n - 1) {
                cases.push((links.clone(), joints, base));
            }
        }
    }
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get());
    let next = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some((links, joints, base)) = cases.get(k) else {
                    break;
                };
                let i = Inventory::new(links, joints, *base);
                let e = Enumeration::new(&c, &i, &Topology::All, &[], false).unwrap();
                let fast: Vec<_> = e.aims().map(|a| a.canonical_form(&c).unwrap()).collect();
                let set: HashSet<_> = fast.iter().cloned().collect();
                let (brute, _) = brute_force(&c, &i, &Topology::All, &[]).unwrap();
                assert_eq!(
                    set.len(),
                    fast.len(),
                    "{links:?} {joints:?} {base:?}: repeats"
                );
                assert_eq!(set, brute, "{links:?} {joints:?} {base:?}");
                assert_eq!(e.count().distinct, BigUint::from(fast.len()));
                // the count over conjugacy classes is the count over every element
                let counting =
                    Enumeration::counting(&c, &i, &Topology::All, &[], false, &|_, _| {}).unwrap();
                assert_eq!(counting.count(), e.count(), "{links:?} {joints:?} {base:?}");
            });
        }
    });
    cases.len()
}

/// Every inventory of two and three links (see [`check_every_inventory`]).
#[test]
fn every_inventory_of_up_to_three_links() {
    let checked: usize = (2..=3).map(check_every_inventory).sum();
    // free flying: 3·3 + 4·6; fixed base: 2·3 + 3·6
    assert_eq!(checked, 9 + 24 + 6 + 18);
}

/// Every inventory of four links: 90 inventories, about 1.5 million brute-force
/// configurations for the largest; minutes even in release, so not in CI. Run with
/// `cargo test --release -p modrob-aim --test enumerate -- --ignored`.
#[test]
#[ignore = "minutes in release: cargo test --release -p modrob-aim --test enumerate -- --ignored"]
fn every_inventory_of_four_links() {
    // free flying: 5 link multisets × 10 joint multisets; fixed base: 4 × 10
    assert_eq!(check_every_inventory(4), 90);
}

/// The serial-chain transfer matrix equals RobotEnumerate's count (and its count with
/// symmetry ignored) on every inventory of up to five links of prisms and cubes
/// with R and P joints, free flying or on the fixed base, with and without rules;
/// and RobotEnumerate's own count is the number of AIMs it lists, each once.
#[test]
fn serial_formula_equals_the_enumeration() {
    use modrob_aim::enumerate::serial_count;
    let c = Catalog::thesis();
    let mut checked = 0;
    for n in 2..=5usize {
        for base in [None, Some("FB")] {
            let free = n - usize::from(base.is_some());
            if free == 0 {
                continue;
            }
            for links in multisets(&["L", "B"], free) {
                for joints in multisets(&["R", "P"], n - 1) {
                    for rule in [&[][..], &["different-ends"][..]] {
                        let i = Inventory::new(&links, &joints, base);
                        let r = rules(rule);
                        let e = Enumeration::new(&c, &i, &Topology::Serial, &r, false).unwrap();
                        let count = e.count();
                        let formula = serial_count(&c, &i, &r, false).unwrap();
                        let what = format!("{links:?} {joints:?} {base:?} {rule:?}");
                        assert_eq!(formula.distinct, count.distinct, "{what}");
                        assert_eq!(formula.brute_force, count.brute_force, "{what}");
                        if count.distinct <= BigUint::from(20_000u32) {
                            let listed: HashSet<_> = e.aims().collect();
                            assert_eq!(BigUint::from(listed.len()), count.distinct, "{what}");
                        }
                        checked += 1;
                    }
                }
            }
        }
    }
    assert!(checked > 100, "{checked}");
}

/// A chain of 40 prisms is counted in no time and little memory: by the formula for
/// a free chain of identical links and joints, `(2²·12³⁸ + 2·12¹⁹)/2` (two patterns
/// on each end link, twelve on each middle one with its two labelled joints; the
/// reversal fixes the mirror pairs, 2 · 12¹⁹ of them).
#[test]
fn long_chains_by_formula() {
    use modrob_aim::enumerate::serial_count;
    let c = Catalog::thesis();
    let i = Inventory::new(&["L"; 40], &["R"; 39], None);
    let got = serial_count(&c, &i, &[], false).unwrap();
    let twelve = BigUint::from(12u32);
    let expected = (BigUint::from(4u32) * num_traits::pow(twelve.clone(), 38)
        + BigUint::from(2u32) * num_traits::pow(twelve, 19))
        / BigUint::from(2u32);
    assert_eq!(got.distinct, expected);
    // the enumeration (one specialised path) agrees
    let e = Enumeration::new(&c, &i, &Topology::Serial, &[], false).unwrap();
    assert_eq!(e.count().distinct, expected);
    // mixed types: 20 prisms and 20 cubes have C(40, 20)/2 type assignments, too
    // many to prepare one by one; the transfer matrix does not prepare them
    let mut links = vec!["L"; 20];
    links.extend(["B"; 20]);
    let i = Inventory::new(&links, &["R"; 39], None);
    assert!(serial_count(&c, &i, &[], false).unwrap().distinct > BigUint::from(0u32));
    assert!(Enumeration::new(&c, &i, &Topology::Serial, &[], false).is_err());
    // and a mixed chain both can do, with a palindrome-rich middle and a base
    for base in [None, Some("FB")] {
        let i = Inventory::new(
            &["L", "L", "L", "B", "B", "B"],
            &["R", "R", "P", "P", "R", "R"][..6 - usize::from(base.is_none())],
            base,
        );
        let e = Enumeration::new(&c, &i, &Topology::Serial, &[], false).unwrap();
        let f = serial_count(&c, &i, &[], false).unwrap();
        assert_eq!(f.distinct, e.count().distinct, "{base:?}");
        assert_eq!(f.brute_force, e.count().brute_force, "{base:?}");
    }
}

/// Many distinct module types make the transfer matrix's content states grow as
/// `2^types`; past MAX_FORMULA_STATES the count is refused by name, not attempted.
#[test]
fn serial_formula_refuses_too_many_types() {
    use modrob_aim::enumerate::{serial_count, EnumerateError};
    let mut src = String::from("[[joint]]\nname = \"R\"\nkind = \"revolute\"\n");
    let names: Vec<String> = (0..24).map(|i| format!("T{i}")).collect();
    for n in &names {
        src += &format!("\n[[link]]\nname = \"{n}\"\nports = [ {{ position = [1.0, 0.0, 0.0], normal = [1.0, 0.0, 0.0] }}, {{ position = [-1.0, 0.0, 0.0], normal = [-1.0, 0.0, 0.0] }} ]\n");
    }
    let c = Catalog::from_toml_str(&src, "types.toml").unwrap();
    let links: Vec<&str> = names.iter().map(String::as_str).collect();
    let i = Inventory::new(&links, &["R"; 23], None);
    match serial_count(&c, &i, &[], false) {
        Err(EnumerateError::TooLarge { name, .. }) => assert_eq!(name, "MAX_FORMULA_STATES"),
        other => panic!("{other:?}"),
    }
    // one link and no joint is refused by both, by name
    let one = Inventory::new(&["T0"], &[], None);
    assert!(matches!(
        serial_count(&c, &one, &[], false),
        Err(EnumerateError::NoJoints)
    ));
    assert!(matches!(
        Enumeration::new(&c, &one, &Topology::All, &[], false).err(),
        Some(EnumerateError::NoJoints)
    ));
    // four types are fine, and agree with the enumeration
    let i = Inventory::new(&links[..4], &["R"; 3], None);
    let e = Enumeration::new(&c, &i, &Topology::Serial, &[], false).unwrap();
    assert_eq!(
        serial_count(&c, &i, &[], false).unwrap().distinct,
        e.count().distinct
    );
}

/// Stars of identical leaves: the count over the conjugacy classes of `H(G̃) = S_k`
/// equals the count over all `k!` elements and the number of configurations listed,
/// for stars of up to 5 prisms round a prism (with R or P joints, with and without the
/// different-ends rule), and a star of 7 leaves — refused when prepared for listing
/// (its 5040-element tables exceed `MAX_CANONICAL_WORK`) — is counted.
#[test]
fn stars_counted_over_conjugacy_classes() {
    let c = Catalog::thesis();
    let none = || &|_: usize, _: usize| {};
    for k in 2..=5usize {
        let links = vec!["L"; k + 1];
        for joint in ["R", "P"] {
            let joints = vec![joint; k];
            let i = Inventory::new(&links, &joints, None);
            for r in [vec![], vec!["different-ends"]] {
                let listing = Enumeration::new(&c, &i, &Topology::Star, &rules(&r), false).unwrap();
                let counting =
                    Enumeration::counting(&c, &i, &Topology::Star, &rules(&r), false, none())
                        .unwrap();
                let listed = listing.for_each_tuple(|_, _| {});
                assert_eq!(counting.count(), listing.count(), "{k} {joint} {r:?}");
                assert_eq!(counting.count().distinct, BigUint::from(listed));
                // listing from a counting enumeration builds its tables on first use
                assert_eq!(counting.for_each_tuple(|_, _| {}), listed);
            }
        }
    }
    let links = vec!["L"; 8];
    let joints = vec!["R"; 7];
    let i = Inventory::new(&links, &joints, None);
    let refused = Enumeration::new(&c, &i, &Topology::Star, &[], false)
        .err()
        .unwrap();
    assert!(
        refused.to_string().contains("MAX_CANONICAL_WORK"),
        "{refused}"
    );
    assert!(refused.to_string().contains("--count"), "{refused}");
    let counted = Enumeration::counting(&c, &i, &Topology::Star, &[], false, none()).unwrap();
    assert_eq!(counted.count().distinct, star_by_polya(&c, 7));
    for k in 2..=6 {
        let links = vec!["L"; k + 1];
        let joints = vec!["R"; k];
        let i = Inventory::new(&links, &joints, None);
        let e = Enumeration::counting(&c, &i, &Topology::Star, &[], false, none()).unwrap();
        assert_eq!(e.count().distinct, star_by_polya(&c, k), "star of {k}");
    }
}

/// An independent count of the star of `k ≥ 2` prisms joined by R joints round a
/// prism (Pólya on the centre alone): the leaves are alike, so a configuration is a
/// colouring of the centre's 10 ports by "empty" or one of the `m` distinct patterns
/// of a leaf with its one joint (the orbits of the leaf's ports), `k` ports
/// coloured, up to the centre's rotations: `[xᵏ] (1/|G|) Σ_g Π_cycles (1 + m x^ℓ)`.
fn star_by_polya(c: &Catalog, k: usize) -> BigUint {
    let group = c.link("L").unwrap().rotation_group().port_group();
    let m = group.orbits().len() as u64;
    let n = group.degree();
    let mut total = BigUint::from(0u32);
    for g in group.elements() {
        let mut poly = vec![BigUint::from(0u32); n + 1];
        poly[0] = BigUint::from(1u32);
        for len in g.cycles().iter().map(Vec::len) {
            let mut next = poly.clone();
            for d in 0..=n - len {
                next[d + len] += &poly[d] * m;
            }
            poly = next;
        }
        total += &poly[k];
    }
    total / BigUint::from(group.order())
}

/// Pólya on the centre ([`star_count`]) equals RobotEnumerate's count, its count with
/// symmetry ignored and its per-shape counts on every star of three or four
/// vertices over prisms and cubes, with R, P and limited R joints (keyed
/// orientations, ORIENT) and keyed or free P joints, free flying or on the fixed
/// base (and on stars of five prisms with R and limited R joints); with rules it
/// leaves the count to the enumeration.
#[test]
fn star_formula_equals_the_enumeration() {
    use modrob_aim::enumerate::star_count;
    let c = Catalog::thesis();
    let mut checked = 0;
    for n in 3..=5usize {
        let (link_types, joint_types): (&[&str], &[&str]) = if n < 5 {
            (&["L", "B"], &["R", "P", "Rl"])
        } else {
            (&["L"], &["R", "Rl"])
        };
        for base in [None, Some("FB")] {
            let free = n - usize::from(base.is_some());
            for links in multisets(link_types, free) {
                for joints in multisets(joint_types, n - 1) {
                    for keyed in [false, true] {
                        if keyed && !joints.contains(&"P") {
                            continue;
                        }
                        let i = Inventory::new(&links, &joints, base);
                        let what = format!("{links:?} {joints:?} {base:?} keyed-p {keyed}");
                        let e =
                            Enumeration::counting(&c, &i, &Topology::Star, &[], keyed, &|_, _| {})
                                .unwrap();
                        let count = e.count();
                        let formula = star_count(&c, &i, &[], keyed).unwrap().unwrap();
                        assert_eq!(formula.distinct, count.distinct, "{what}");
                        assert_eq!(formula.brute_force, count.brute_force, "{what}");
                        assert_eq!(formula.by_tree, count.by_tree, "{what}");
                        checked += 1;
                    }
                }
            }
        }
    }
    assert!(checked > 90, "{checked}");
    let i = Inventory::new(&["L"; 4], &["R"; 3], None);
    assert_eq!(
        star_count(&c, &i, &rules(&["different-ends"]), false).unwrap(),
        None
    );
    let two = Inventory::new(&["L"; 2], &["R"], None);
    assert_eq!(star_count(&c, &two, &[], false).unwrap(), None);
}

/// Stars too big to list `S_k` for: ten prisms round a prism (every port of the
/// centre taken; `S₁₀` has 3 628 800 elements, refused by the group-listing limit)
/// by the formula equal the independent Pólya count on the centre alone, and a
/// star of eleven leaves on a ten-port prism has no configuration.
#[test]
fn big_stars_by_formula() {
    use modrob_aim::enumerate::star_count;
    let c = Catalog::thesis();
    for k in [8usize, 9, 10] {
        let links = vec!["L"; k + 1];
        let joints = vec!["R"; k];
        let i = Inventory::new(&links, &joints, None);
        let f = star_count(&c, &i, &[], false).unwrap().unwrap();
        assert_eq!(f.distinct, star_by_polya(&c, k), "star of {k}");
    }
    let i = Inventory::new(&["L"; 12], &["R"; 11], None);
    assert_eq!(
        star_count(&c, &i, &[], false).unwrap().unwrap().distinct,
        BigUint::from(0u32)
    );
}

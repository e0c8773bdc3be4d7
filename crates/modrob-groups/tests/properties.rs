//! Property tests: Pólya = orbit listing = Burnside = brute force on random groups and
//! contents; representatives are least in their orbits and pairwise inequivalent.

use modrob_groups::{
    burnside_count, canonical_image, is_least_in_orbit, orbit_enumerate, Content, OrbitReps,
    PatternInventory, Perm, PermGroup,
};
use num_bigint::BigUint;
use proptest::prelude::*;
use std::collections::HashSet;

fn perm(n: usize) -> impl Strategy<Value = Perm> {
    Just((0..n).collect::<Vec<usize>>())
        .prop_shuffle()
        .prop_map(|v| Perm::from_images(v).expect("a shuffle is a permutation"))
}

fn group_and_content() -> impl Strategy<Value = (PermGroup, Vec<usize>)> {
    (1usize..=6).prop_flat_map(|n| {
        (
            prop::collection::vec(perm(n), 0..3),
            prop::collection::vec(0usize..=n, 1..4),
        )
            .prop_map(move |(gens, cuts)| {
                let g = PermGroup::generate(n, &gens).expect("same degree");
                // split n points into parts at random cut positions
                let mut cuts: Vec<usize> = cuts.into_iter().map(|c| c.min(n)).collect();
                cuts.sort_unstable();
                let mut content = Vec::new();
                let mut prev = 0;
                for c in cuts {
                    content.push(c - prev);
                    prev = c;
                }
                content.push(n - prev);
                (g, content)
            })
    })
}

/// Every colouring with the content, by brute force over all m^n maps.
fn all_with_content(n: usize, content: &[usize]) -> Vec<Vec<u8>> {
    let m = content.len();
    let mut out = Vec::new();
    let total = m.pow(n as u32);
    for code in 0..total {
        let mut f = vec![0u8; n];
        let mut x = code;
        for v in f.iter_mut().rev() {
            *v = (x % m) as u8;
            x /= m;
        }
        let mut c = vec![0; m];
        for &v in &f {
            c[v as usize] += 1;
        }
        if c == content {
            out.push(f);
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn polya_listing_burnside_and_brute_force_agree((g, content) in group_and_content()) {
        let n = g.degree();
        let inv = PatternInventory::new(&g.cycle_index(), content.len());
        let polya = inv.coefficient(&content).unwrap();
        let single = g.cycle_index().pattern_count(&content);
        let burnside = burnside_count(&g, &content).unwrap();
        let reps: Vec<Vec<u8>> = OrbitReps::new(&g, &Content::Exact(content.clone())).unwrap().collect();
        let brute: HashSet<Vec<u8>> = all_with_content(n, &content).iter().map(|f| canonical_image(&g, f)).collect();
        prop_assert_eq!(&polya, &single);
        prop_assert_eq!(&polya, &burnside);
        prop_assert_eq!(&polya, &BigUint::from(reps.len()));
        prop_assert_eq!(reps.len(), brute.len());
        // least in orbit, increasing, pairwise inequivalent, exactly the brute-force set
        prop_assert!(reps.windows(2).all(|w| w[0] < w[1]));
        for r in &reps {
            prop_assert!(is_least_in_orbit(&g, r));
            prop_assert!(brute.contains(r));
        }
        let all = all_with_content(n, &content);
        prop_assert_eq!(orbit_enumerate(&g, &all).unwrap().len(), reps.len());
    }

    #[test]
    fn any_content_mode_counts_every_orbit((g, content) in group_and_content()) {
        let m = content.len();
        let n = OrbitReps::new(&g, &Content::Any { colours: m }).unwrap().count();
        let inv = PatternInventory::new(&g.cycle_index(), m);
        prop_assert_eq!(BigUint::from(n), inv.total());
    }

    #[test]
    fn groups_are_closed_and_orders_divide_factorials((g, _) in group_and_content()) {
        prop_assert!(g.is_closed());
        let fact: usize = (1..=g.degree()).product();
        prop_assert_eq!(fact % g.order(), 0);
        // orbit–stabiliser
        for i in 0..g.degree() {
            prop_assert_eq!(g.orbit(i).len() * g.stabiliser(i).order(), g.order());
        }
    }
}

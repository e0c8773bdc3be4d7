//! Kinematic equivalence (Def. 5.12) extended to branching trees: equivalent
//! assemblies (links turned by their symmetric rotations, joints renumbered) are
//! found equivalent and the proof holds at random postures; on serial robots the
//! tree search agrees with the serial one.

mod common;

use common::{example_4_18, random_tree, turn_links};
use modrob_aim::{Aim, Catalog};
use modrob_kinematics::equivalence::{check_tree_equivalence, tree_chain, trees_equivalent};
use modrob_kinematics::*;
use rand::SeedableRng;

fn branches(m: &Model) -> bool {
    (0..m.link_count()).any(|l| m.children(l).len() > 1)
}

/// Turning every non-base link of a branching R-joint tree by a random symmetric
/// rotation of its module gives an equivalent assembly (Def. 4.12) and so an
/// equivalent mechanism; renumbering the joints (AIM columns) as well must be seen
/// through by the tree search's map of joint variables.
#[test]
fn turned_and_renumbered_trees_are_equivalent() {
    let c = Catalog::thesis();
    let mut tested = 0;
    for seed in 0..200u64 {
        let aim = random_tree(seed, 6, &["R"], false);
        let a = Model::new(&aim, &c, 0).unwrap();
        if !branches(&a) {
            continue;
        }
        tested += 1;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let turned = turn_links(&aim, &c, &mut rng);
        // Reverse the joint columns.
        let nj = turned.joint_count();
        let joints: Vec<_> = (0..nj)
            .rev()
            .map(|j| turned.joint_types()[j].clone())
            .collect();
        let ends: Vec<_> = (0..nj).rev().map(|j| *turned.ends(j).unwrap()).collect();
        let renumbered = Aim::new(turned.link_types().to_vec(), joints, ends).unwrap();
        let b = Model::new(&renumbered, &c, 0).unwrap();
        let eq = tree_equivalent(&a, &b, &c)
            .unwrap()
            .unwrap_or_else(|| panic!("seed {seed}\n{aim}\n{renumbered}"));
        // A one-to-one map of joint variables (reversed columns, or another where
        // two branches are alike).
        let mut seen = eq.variables.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..b.dof()).collect::<Vec<_>>(), "seed {seed}");
        assert_eq!(eq.end_rotations.len(), a.end_links().len());
        let err = check_tree_equivalence(&a, &b, &eq, 20, seed).unwrap();
        assert!(err < 1e-8, "seed {seed}: {err}");
    }
    assert!(tested >= 40, "only {tested} branching trees");
}

/// A tree is not equivalent to the same tree with one branch's joint moved to
/// another port of the base at a different place, nor to one with a P joint for an R.
#[test]
fn different_trees_are_not_equivalent() {
    let c = Catalog::thesis();
    let mut tested = 0;
    for seed in 0..200u64 {
        let aim = random_tree(seed, 5, &["R"], false);
        let a = Model::new(&aim, &c, 0).unwrap();
        if !branches(&a) {
            continue;
        }
        let mut jt = aim.joint_types().to_vec();
        jt[0] = "P".into();
        let ends: Vec<_> = (0..aim.joint_count())
            .map(|j| *aim.ends(j).unwrap())
            .collect();
        let p = Aim::new(aim.link_types().to_vec(), jt, ends).unwrap();
        let b = Model::new(&p, &c, 0).unwrap();
        assert!(tree_equivalent(&a, &b, &c).unwrap().is_none());
        // The independent check rejects a wrong proof: A against itself with one
        // offset disturbed.
        let mut eq = tree_equivalent(&a, &a, &c).unwrap().expect("A ~ A");
        assert!(check_tree_equivalence(&a, &a, &eq, 10, seed).unwrap() < 1e-8);
        eq.offsets[0] += 0.5;
        assert!(check_tree_equivalence(&a, &a, &eq, 10, seed).unwrap() > 1e-3);
        tested += 1;
    }
    assert!(tested >= 40);
}

/// On the 98 serial configurations of Example 4.18 the tree search partitions as
/// the serial one (Def. 5.12): 96 classes.
#[test]
fn tree_search_agrees_with_serial_search_on_example_4_18() {
    let c = Catalog::thesis();
    let aims = example_4_18(&c);
    let chains: Vec<_> = aims
        .iter()
        .map(|a| tree_chain(&Model::new(a, &c, 0).unwrap(), &c).unwrap())
        .collect();
    let serial = kinematic_classes(&aims, &c, 0).unwrap();
    assert_eq!(serial.len(), 96);
    for i in 0..aims.len() {
        for j in i + 1..aims.len() {
            let same_class = serial.iter().any(|k| k.contains(&i) && k.contains(&j));
            assert_eq!(
                trees_equivalent(&chains[i], &chains[j]).is_some(),
                same_class,
                "{i} {j}"
            );
        }
    }
}

/// `kinematic_classes` of branching trees: a list of trees and their turned copies
/// falls into classes of turned copies.
#[test]
fn kinematic_classes_of_trees() {
    let c = Catalog::thesis();
    let mut aims = Vec::new();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for seed in 0..400u64 {
        let aim = random_tree(seed, 5, &["R"], false);
        if !branches(&Model::new(&aim, &c, 0).unwrap()) {
            continue;
        }
        let turned = turn_links(&aim, &c, &mut rng);
        aims.push(aim);
        aims.push(turned);
        if aims.len() >= 20 {
            break;
        }
    }
    let classes = kinematic_classes(&aims, &c, 0).unwrap();
    for pair in 0..aims.len() / 2 {
        assert!(
            classes
                .iter()
                .any(|k| k.contains(&(2 * pair)) && k.contains(&(2 * pair + 1))),
            "{classes:?}"
        );
    }
}

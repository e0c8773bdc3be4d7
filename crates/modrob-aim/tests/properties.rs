//! Property tests on link geometry and the catalog reader:
//! - random links cut from a cube-like port set: the derived group is closed, its
//!   order divides 24, and Pólya = listing = Burnside for random joint multisets;
//! - rotating or translating nothing but the whole port set by a random rotation
//!   leaves the cycle index unchanged;
//! - the TOML reader never panics, whatever the text.

use modrob_aim::catalog::{Port, SymmetrySource};
use modrob_aim::patterns::{Labelling, PatternRequest};
use modrob_aim::{Catalog, JointKind, JointType, LinkType, Location};
use modrob_groups::{burnside_count, is_least_in_orbit, PatternInventory};
use nalgebra::{Rotation3, Vector3};
use num_bigint::BigUint;
use proptest::prelude::*;

/// Candidate ports of a cube-like link: face centres, edge midpoints and corners of
/// the cube [-1, 1]^3, each with the outward normal through it. Every symmetry of a
/// subset is a rotation of the cube (the octahedral group, order 24).
fn cube_like_sites() -> Vec<Vector3<f64>> {
    let mut v = Vec::new();
    for x in -1i32..=1 {
        for y in -1i32..=1 {
            for z in -1i32..=1 {
                if (x, y, z) != (0, 0, 0) {
                    v.push(Vector3::new(x as f64, y as f64, z as f64));
                }
            }
        }
    }
    v
}

fn link_from(sites: &[Vector3<f64>], rotation: &Rotation3<f64>) -> LinkType {
    let ports = sites
        .iter()
        .map(|p| {
            let q = rotation * p;
            Port {
                position: q,
                normal: q.normalize(),
                key: None,
                mating: Default::default(),
            }
        })
        .collect();
    let here = Location {
        file: "<test>".into(),
        line: 0,
    };
    LinkType::new("X", ports, 1, SymmetrySource::Derived, &here, &[]).expect("valid ports")
}

fn subset() -> impl Strategy<Value = Vec<Vector3<f64>>> {
    let sites = cube_like_sites();
    prop::sample::subsequence(sites, 1..=10)
}

fn joint(name: &str) -> JointType {
    JointType {
        name: name.into(),
        kind: JointKind::Revolute,
        length: 1.0,
        pitch: None,
        limits: modrob_aim::module::JointLimits::none(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn derived_groups_of_cube_like_links(sites in subset(), joints in prop::collection::vec(0usize..3, 1..4), labelled in any::<bool>()) {
        let link = link_from(&sites, &Rotation3::identity());
        let g = link.rotation_group().port_group();
        prop_assert!(g.is_closed());
        prop_assert_eq!(24 % g.order(), 0);
        let types = [joint("R"), joint("H"), joint("C")];
        prop_assume!(joints.len() <= link.port_count());
        let js: Vec<&JointType> = joints.iter().map(|&i| &types[i]).collect();
        let labelling = if labelled { Labelling::Labelled } else { Labelling::Identical };
        let req = PatternRequest::new(&link, js, labelling).unwrap();
        let content = req.content();
        let count = req.count();
        let reps: Vec<_> = req.representatives().unwrap().collect();
        let inv = PatternInventory::new(&g.cycle_index(), content.len());
        prop_assert_eq!(&count.distinct, &inv.coefficient(&content).unwrap());
        prop_assert_eq!(&count.distinct, &burnside_count(g, &content).unwrap());
        prop_assert_eq!(&count.distinct, &BigUint::from(reps.len()));
        for r in &reps {
            prop_assert!(is_least_in_orbit(g, &req.encode(r)));
        }
    }

    #[test]
    fn rotating_the_port_set_keeps_the_cycle_index(sites in subset(), axis in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0), angle in 0.0f64..std::f64::consts::TAU) {
        let a = Vector3::new(axis.0, axis.1, axis.2);
        prop_assume!(a.norm() > 0.1);
        let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(a), angle);
        let plain = link_from(&sites, &Rotation3::identity());
        let turned = link_from(&sites, &r);
        prop_assert_eq!(
            plain.rotation_group().port_group().cycle_index(),
            turned.rotation_group().port_group().cycle_index()
        );
    }

    #[test]
    fn catalog_reader_never_panics(text in "\\PC{0,200}") {
        let _ = Catalog::from_toml_str(&text, "fuzz.toml");
    }

    #[test]
    fn mutated_thesis_catalog_never_panics(cut in 0usize..4000, insert in "[\\[\\]{}=,.0-9a-z\"\\n -]{0,8}") {
        let mut text = Catalog::thesis().to_toml();
        let at = cut.min(text.len());
        let at = (0..=at).rev().find(|&i| text.is_char_boundary(i)).unwrap_or(0);
        text.insert_str(at, &insert);
        let _ = Catalog::from_toml_str(&text, "mutated.toml");
    }
}

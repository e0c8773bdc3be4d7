//! The thesis' AIM examples: (4.6), Example 4.7, Example 4.16 / (4.14), Example 5.8,
//! (5.22); and the bad-input cases of issue 3.

use modrob_aim::hashed::{HashedAim, TypeNumbering};
use modrob_aim::{Aim, AimError, Catalog, End};

fn prism(rows: &[Vec<usize>]) -> Aim {
    Aim::homogeneous(rows, "L", "R").unwrap()
}

/// A(G_a) = A(G) of (4.6), and A(G_b), A(G_c), A(G_d) of (4.7).
fn example_4_7() -> [Aim; 4] {
    [
        prism(&[vec![10, 5, 1], vec![0, 2, 0], vec![9, 0, 0], vec![0, 0, 4]]),
        prism(&[vec![2, 0, 0], vec![5, 10, 1], vec![0, 9, 0], vec![0, 0, 4]]),
        prism(&[vec![10, 5, 1], vec![0, 2, 0], vec![10, 0, 0], vec![0, 0, 4]]),
        prism(&[vec![10, 1, 5], vec![0, 4, 0], vec![9, 0, 0], vec![0, 0, 2]]),
    ]
}

#[test]
fn example_4_7_all_equivalent() {
    let c = Catalog::thesis();
    let aims = example_4_7();
    let canon: Vec<Aim> = aims.iter().map(|a| a.canonical_form(&c).unwrap()).collect();
    for (i, a) in aims.iter().enumerate() {
        a.validate(&c).unwrap();
        assert_eq!(
            canon[i],
            canon[0],
            "A(G_{}) differs",
            ["a", "b", "c", "d"][i]
        );
        for b in &aims {
            assert!(a.is_equivalent(b, &c).unwrap());
        }
    }
    // The canonical form is itself one of the class, and a fixed point.
    assert!(canon[0].is_equivalent(&aims[0], &c).unwrap());
    assert_eq!(canon[0].canonical_form(&c).unwrap(), canon[0]);
}

#[test]
fn example_4_7_changes_no_rotation_undoes() {
    let c = Catalog::thesis();
    let [a, ..] = example_4_7();
    // e3 on v1 from port 1 (upper +x) to port 2 (lower +x): the joints at 5 and 2 are
    // on opposite ends of the side faces, and no rotation fixing port 10 moves them
    // back to 5 and 1.
    let moved = prism(&[vec![10, 5, 2], vec![0, 2, 0], vec![9, 0, 0], vec![0, 0, 4]]);
    assert!(!a.is_equivalent(&moved, &c).unwrap());
    // e1 on v1 from the end face 10 to the side port 3.
    let moved = prism(&[vec![3, 5, 1], vec![0, 2, 0], vec![9, 0, 0], vec![0, 0, 4]]);
    assert!(!a.is_equivalent(&moved, &c).unwrap());
    // But a leaf's port on a side face can be any side port: a rotation undoes it.
    let leaf = prism(&[vec![10, 5, 1], vec![0, 7, 0], vec![9, 0, 0], vec![0, 0, 4]]);
    assert!(a.is_equivalent(&leaf, &c).unwrap());
}

#[test]
fn example_4_6_eaim_is_inequivalent_to_the_homogeneous_aim() {
    let c = Catalog::thesis();
    let e = Aim::parse("10 5 1 L\n0 1 0 B\n9 0 0 L\n0 0 2 B\nC C R 0").unwrap();
    let [a, ..] = example_4_7();
    assert!(!a.is_equivalent(&e, &c).unwrap());
    // Relabelled by γ_ba of Example 4.7 it is still itself.
    let swapped = Aim::parse("1 0 0 B\n5 10 1 L\n0 9 0 L\n0 0 2 B\nC C R 0").unwrap();
    assert!(e.is_equivalent(&swapped, &c).unwrap());
    // On the cube any port is any other for a leaf.
    let turned = Aim::parse("10 5 1 L\n0 6 0 B\n9 0 0 L\n0 0 3 B\nC C R 0").unwrap();
    assert!(e.is_equivalent(&turned, &c).unwrap());
}

#[test]
fn example_4_16_and_5_8() {
    let e = Aim::parse("10 5 1 L\n0 1 0 B\n9 0 0 L\n0 0 2 B\nC C R 0").unwrap();
    let nb = TypeNumbering::new(&["L", "B"], &["R", "C", "P", "H"]).unwrap();
    let h = HashedAim::from_aim(&e, &nb).unwrap();
    assert_eq!(
        h.matrix(),
        &[
            vec![82, 42, 8],
            vec![0, 11, 0],
            vec![74, 0, 0],
            vec![0, 0, 17]
        ]
    );
    assert_eq!(h.to_string(), "82 42  8\n 0 11  0\n74  0  0\n 0  0 17\n");
    assert_eq!(
        h.ev_list().to_string(),
        "{{(1, 1), (1, 2), (1, 3)}, {(2, 2)}, {(3, 1)}, {(4, 3)}}"
    );
    assert_eq!(h.to_aim().unwrap(), e);
}

#[test]
fn eq_5_22_is_a_fixed_base_robot() {
    let c = Catalog::thesis();
    let a = Aim::parse("1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
    a.validate(&c).unwrap();
    let canon = a.canonical_form(&c).unwrap();
    // Rooted at the base, which stays v1 with its port (FB cannot turn).
    assert_eq!(canon.link_types()[0], "FB");
    assert_eq!(canon.entry(0, 0).map(|e| e.port), Some(0));
    // The base moved to the other end of the chain (relabelling) is the same robot.
    let reversed = Aim::parse("0 0 4 L\n0 1 8 L\n1 6 0 L\n1 0 0 FB\nR R R 0").unwrap();
    assert!(a.is_equivalent(&reversed, &c).unwrap());
    // The base's port matters: it cannot turn.
    let other = Aim::parse("2 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0").unwrap();
    assert!(!a.is_equivalent(&other, &c).unwrap());
}

#[test]
fn bicentral_trees() {
    let c = Catalog::thesis();
    // A path of four prisms end to end: two centres.
    let a = prism(&[
        vec![9, 0, 0],
        vec![10, 9, 0],
        vec![0, 10, 9],
        vec![0, 0, 10],
    ]);
    let b = prism(&[
        vec![0, 0, 10],
        vec![0, 10, 9],
        vec![10, 9, 0],
        vec![9, 0, 0],
    ]);
    assert!(a.is_equivalent(&b, &c).unwrap());
    let d = prism(&[
        vec![9, 0, 0],
        vec![10, 1, 0],
        vec![0, 10, 9],
        vec![0, 0, 10],
    ]);
    assert!(!a.is_equivalent(&d, &c).unwrap());
    // The same asymmetry at the other centre is the same robot read backwards, when
    // the side port is again the one far from the link's end joint (port 2 is at
    // z = −PortSeparation/2, far from the +z end face 9) ...
    let e = prism(&[vec![9, 0, 0], vec![10, 9, 0], vec![0, 2, 9], vec![0, 0, 10]]);
    assert!(d.is_equivalent(&e, &c).unwrap());
    // ... and not when it is the near one.
    let f = prism(&[vec![9, 0, 0], vec![10, 9, 0], vec![0, 1, 9], vec![0, 0, 10]]);
    assert!(!d.is_equivalent(&f, &c).unwrap());
}

#[test]
fn keyed_orientations_are_respected() {
    let c = Catalog::thesis();
    let two = |s: usize| {
        Aim::new(
            vec!["L", "L"],
            vec!["Rl"],
            vec![[End::keyed(0, 8, 0), End::keyed(1, 8, s)]],
        )
        .unwrap()
    };
    // Alone on the end face, the orientation of an Rl joint is undone by turning the
    // link about its axis.
    assert!(two(0).is_equivalent(&two(2), &c).unwrap());
    let three = |s: usize| {
        Aim::new(
            vec!["L", "L", "L"],
            vec!["Rl", "R"],
            vec![
                [End::keyed(0, 8, 0), End::keyed(1, 8, s)],
                [End::new(1, 0), End::new(2, 8)],
            ],
        )
        .unwrap()
    };
    // With a second joint on the side of link 2, no rotation fixes both.
    for s in 1..4 {
        assert!(
            !three(0).is_equivalent(&three(s), &c).unwrap(),
            "orientation {s}"
        );
    }
    let text = three(1).to_text();
    assert_eq!(text, "9/1 0 L\n9/2 1 L\n  0 9 L\n Rl R 0\n");
}

#[test]
fn bad_input_is_an_error_naming_the_place() {
    let c = Catalog::thesis();
    let check = |text: &str| -> AimError {
        match Aim::parse(text) {
            Err(e) => e,
            Ok(a) => a.validate(&c).unwrap_err(),
        }
    };
    let cases: &[(&str, &str)] = &[
        ("", "empty"),
        (
            "1 0 FB\n1 L\nR R 0",
            "row 2 (line 2): 2 entries, but row 1 has 3",
        ),
        (
            "1 FB\n0 L\nR 0",
            "column 1 (joint e1): 1 non-zero entries (rows 1)",
        ),
        ("1 FB\n1 L\n1 L\nR 0", "3 non-zero entries (rows 1, 2, 3)"),
        (
            "1 FB\n11 L\nR 0",
            "row 2, column 1: port 11 does not exist on link type `L`",
        ),
        (
            "1 1 FB\n2 0 L\n0 3 L\nR R 0",
            "row 1: port 1 is used by the joints of columns 1 and 2",
        ),
        ("1 FB\n1 Q\nR 0", "row 2, column 2: unknown link type `Q`"),
        ("1 FB\n1 L\nZ 0", "row 3, column 1: unknown joint type `Z`"),
        (
            "1 0 FB\n1 0 L\n0 1 L\n0 2 L\nR R 0",
            "row 3: link v3 is not connected",
        ),
        (
            "1 0 3 L\n2 1 0 L\n0 2 4 L\nR R R 0",
            "column 3 (joint e3) closes a cycle through rows 1, 2, 3",
        ),
        ("1 0 FB\n1 6 L", "row 2, column 3 (line 2): expected `0`"),
        (
            "1 0\n1 6\nR 0",
            "row 1, column 2 (line 1): expected a link type name",
        ),
        (
            "1 FB\nx L\nR 0",
            "row 2, column 1 (line 2): expected a port number",
        ),
        (
            "1 FB\n1 L\n2 0",
            "row 3, column 1 (line 3): expected a joint type name",
        ),
    ];
    for (text, expected) in cases {
        let msg = check(text).to_string();
        assert!(
            msg.contains(expected),
            "{text:?}: got {msg:?}, expected {expected:?}"
        );
    }
}

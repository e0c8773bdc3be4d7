//! The optional mechanical fields of the TOML catalog: link masses, centres of mass
//! and inertias, joint limits. Read from `fixtures/catalogs/thesis-masses.toml`,
//! written back by `Catalog::to_toml` to the same numbers, refused with the field,
//! the type and the line when wrong; a catalog without them reads as before.

use modrob_aim::Catalog;
use proptest::prelude::*;
use std::path::Path;

fn fixture() -> Catalog {
    let p = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/catalogs/thesis-masses.toml"
    ));
    Catalog::from_file(p).unwrap()
}

#[test]
fn the_fixture_carries_masses_and_limits() {
    let c = fixture();
    let l = c.link("L").unwrap().inertia.clone().unwrap();
    assert_eq!(l.mass, 2.0);
    assert_eq!(l.com.as_slice(), &[0.0, 0.0, 0.1]);
    assert_eq!(l.inertia[(2, 2)], 1.0 / 3.0);
    assert_eq!(c.link("L").unwrap().module().bodies[0].inertia, l);
    let rl = &c.joint("Rl").unwrap().limits;
    assert_eq!(
        (rl.lower, rl.upper, rl.velocity, rl.torque),
        (-2.5, 2.5, 3.0, 40.0)
    );
    assert_eq!(c.joint("Rl").unwrap().module().joints[0].limits, *rl);
    assert!(c.joint("R").unwrap().limits.upper.is_infinite());
    // the thesis catalog has none of them, and writes none
    let t = Catalog::thesis();
    assert!(t.links.iter().all(|l| l.inertia.is_none()));
    let text = t.to_toml();
    for key in [
        "mass", "com", "inertia", "lower", "upper", "velocity", "torque",
    ] {
        assert!(!text.contains(&format!("\n{key} =")), "{key}");
    }
}

#[test]
fn masses_and_limits_round_trip_through_to_toml() {
    let c = fixture();
    let text = c.to_toml();
    let back = Catalog::from_toml_str(&text, "back.toml").unwrap();
    assert_eq!(back.to_toml(), text);
    for (a, b) in c.links.iter().zip(&back.links) {
        assert_eq!(a.inertia, b.inertia);
    }
    for (a, b) in c.joints.iter().zip(&back.joints) {
        assert_eq!(a, b);
    }
}

fn err(link_fields: &str, joint_fields: &str) -> String {
    let src = format!(
        "[[joint]]\nname = \"R\"\nkind = \"revolute\"\n{joint_fields}\n[[joint]]\nname = \"C\"\nkind = \"cylindrical\"\n\n[[link]]\nname = \"L\"\n{link_fields}\nports = [{{ position = [1.0, 0.0, 0.0], normal = [1.0, 0.0, 0.0] }}]\n"
    );
    match Catalog::from_toml_str(&src, "c.toml") {
        Ok(_) => String::new(),
        Err(e) => e.to_string(),
    }
}

#[test]
fn wrong_fields_are_named_with_the_type_and_line() {
    let cases = [
        (
            "mass = -1.0",
            "",
            &["c.toml:11", "L", "mass -1.0", "≥ 0"][..],
        ),
        ("mass = 1e9", "", &["mass 1000000000.0", "MAX_MASS"]),
        ("mass = nan", "", &["mass NaN"]),
        (
            "com = [0.0, 0.0, 1.0]",
            "",
            &["c.toml:11", "`com` without `mass`"],
        ),
        (
            "inertia = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]",
            "",
            &["`inertia` without `mass`"],
        ),
        (
            "mass = 1.0\ncom = [0.0, inf, 0.0]",
            "",
            &["c.toml:12", "com", "finite"],
        ),
        (
            "mass = 1.0\ninertia = [[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]",
            "",
            &["c.toml:12", "inertia", "not symmetric"],
        ),
        (
            "mass = 1.0\ninertia = [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]]",
            "",
            &["inertia", "positive semi-definite"],
        ),
        (
            "",
            "lower = 1.0\nupper = -1.0",
            &["c.toml:4", "joint `R`", "lower = 1.0 is above upper = -1.0"],
        ),
        ("", "velocity = 0.0", &["c.toml:4", "velocity = 0.0", "> 0"]),
        ("", "torque = inf", &["torque = inf"]),
    ];
    for (link, joint, words) in cases {
        let e = err(link, joint);
        for w in words {
            assert!(e.contains(w), "{link} / {joint}: `{w}` not in: {e}");
        }
    }
    let src = "[[joint]]\nname = \"C\"\nkind = \"cylindrical\"\ntorque = 3.0\n";
    let e = Catalog::from_toml_str(src, "c.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("c.toml:4") && e.contains("cylindrical joint takes no limits"),
        "{e}"
    );
    assert_eq!(
        err("mass = 0.5", "lower = -1.0\nupper = 1.0\ntorque = 2.0"),
        ""
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any valid mass, centre of mass and (A Aᵀ) inertia reads back from the TOML
    /// that `to_toml` writes to the same bits.
    #[test]
    fn random_masses_read_back(
        mass in 0.0f64..1e3,
        com in prop::array::uniform3(-10.0f64..10.0),
        a in prop::array::uniform9(-2.0f64..2.0),
        lower in -5.0f64..0.0,
        width in 0.0f64..5.0,
    ) {
        let a = nalgebra::Matrix3::from_row_slice(&a);
        let inertia = a * a.transpose();
        let mut c = Catalog::thesis();
        c.links[0].inertia = Some(modrob_aim::module::Inertia {
            mass,
            com: nalgebra::Vector3::from(com),
            inertia,
        });
        c.joints[0].limits.lower = lower;
        c.joints[0].limits.upper = lower + width;
        let back = Catalog::from_toml_str(&c.to_toml(), "r.toml").map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(&back.links[0].inertia, &c.links[0].inertia);
        prop_assert_eq!(&back.joints[0].limits, &c.joints[0].limits);
    }
}

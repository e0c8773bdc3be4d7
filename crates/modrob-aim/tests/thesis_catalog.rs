//! The built-in thesis catalog reproduces Tables 3.1, 3.2, eqs. (3.10), (3.11) and
//! the counts of Example 4.3 from its port geometry alone.

use modrob_aim::patterns::{Labelling, PatternRequest};
use modrob_aim::{Catalog, CatalogError};

fn images(catalog: &Catalog, link: &str) -> Vec<Vec<usize>> {
    let l = catalog.link(link).unwrap();
    l.rotation_group()
        .rotations()
        .iter()
        .map(|r| r.ports.one_based())
        .collect()
}

#[test]
fn table_3_1_prism_group() {
    let c = Catalog::thesis();
    let got = images(&c, "L");
    // Table 3.1 as printed (rows in any order)
    let printed = [
        [1, 2, 3, 4, 5, 6, 7, 8, 9, 10],
        [3, 4, 5, 6, 7, 8, 1, 2, 9, 10],
        [5, 6, 7, 8, 1, 2, 3, 4, 9, 10],
        [7, 8, 1, 2, 3, 4, 5, 6, 9, 10],
        [2, 1, 8, 7, 6, 5, 4, 3, 10, 9],
        [6, 5, 4, 3, 2, 1, 8, 7, 10, 9],
        [4, 3, 2, 1, 8, 7, 6, 5, 10, 9],
        [8, 7, 6, 5, 4, 3, 2, 1, 10, 9],
    ];
    assert_eq!(got.len(), 8);
    for row in printed {
        assert!(got.contains(&row.to_vec()), "{row:?} missing");
    }
    let ci = c
        .link("L")
        .unwrap()
        .rotation_group()
        .port_group()
        .cycle_index();
    assert_eq!(
        ci.to_string(),
        "1/8 (x1^10 + x1^2 x2^4 + 2 x1^2 x4^2 + 4 x2^5)"
    );
}

#[test]
fn table_3_2_cube_group() {
    let c = Catalog::thesis();
    let got = images(&c, "B");
    assert_eq!(got.len(), 24);
    for row in [
        [2, 3, 4, 1, 5, 6],
        [1, 5, 3, 6, 4, 2],
        [5, 2, 6, 4, 3, 1],
        [2, 5, 4, 6, 1, 3],
    ] {
        assert!(got.contains(&row.to_vec()));
    }
    let ci = c
        .link("B")
        .unwrap()
        .rotation_group()
        .port_group()
        .cycle_index();
    assert_eq!(
        ci.to_string(),
        "1/24 (x1^6 + 3 x1^2 x2^2 + 6 x1^2 x4 + 6 x2^3 + 8 x3^2)"
    );
    assert_eq!(c.link("FB").unwrap().rotation_group().order(), 1);
}

fn count(
    c: &Catalog,
    link: &str,
    joints: &[&str],
    labelling: Labelling,
) -> (String, String, usize) {
    let l = c.link(link).unwrap();
    let js = joints.iter().map(|j| c.joint(j).unwrap()).collect();
    let req = PatternRequest::new(l, js, labelling).unwrap();
    let n = req.count();
    let listed = req.representatives().unwrap().count();
    (n.distinct.to_string(), n.placements.to_string(), listed)
}

#[test]
fn issue_examples_and_example_4_3() {
    let c = Catalog::thesis();
    assert_eq!(
        count(&c, "L", &["R", "H"], Labelling::Identical),
        ("12".into(), "90".into(), 12)
    );
    assert_eq!(
        count(&c, "L", &["R", "R"], Labelling::Identical),
        ("9".into(), "45".into(), 9)
    );
    assert_eq!(
        count(&c, "L", &["R", "R"], Labelling::Labelled),
        ("12".into(), "90".into(), 12)
    );
    assert_eq!(
        count(&c, "L", &["R", "R", "R", "H"], Labelling::Identical),
        ("106".into(), "840".into(), 106)
    );
    assert_eq!(
        count(&c, "L", &["R", "R", "H"], Labelling::Identical).0,
        "46"
    );
    assert_eq!(
        count(&c, "L", &["C", "C", "R"], Labelling::Labelled).0,
        "90"
    );
}

#[test]
fn orient_single_limited_joint() {
    let c = Catalog::thesis();
    // 4 orientations on each of 8 side ports (free orbit) + 1 orbit for the end faces.
    let (d, p, l) = count(&c, "L", &["Rl"], Labelling::Identical);
    assert_eq!((d.as_str(), p.as_str(), l), ("5", "40", 5));
}

#[test]
fn fixture_matches_built_in() {
    let text = Catalog::thesis().to_toml();
    let back = Catalog::from_toml_str(&text, "thesis.toml").unwrap();
    assert_eq!(back.to_toml(), text);
    let committed = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/catalogs/thesis.toml"
    ))
    .unwrap();
    assert!(
        committed.ends_with(&text),
        "run `cargo xtask thesis` to refresh fixtures/catalogs/thesis.toml"
    );
    let parsed = Catalog::from_toml_str(&committed, "fixtures/catalogs/thesis.toml").unwrap();
    assert_eq!(parsed.to_toml(), text);
}

#[test]
fn hexagonal_prism_from_toml() {
    let mut ports = String::new();
    for i in 0..6 {
        let a = std::f64::consts::PI / 3.0 * i as f64;
        let (c, s) = (a.cos(), a.sin());
        for z in [1.5, -1.5] {
            ports.push_str(&format!(
                "{{ position = [{c}, {s}, {z}], normal = [{c}, {s}, 0.0] }},\n"
            ));
        }
    }
    let src = format!("[[joint]]\nname = \"R\"\nkind = \"revolute\"\nlength = 1.0\n\n[[link]]\nname = \"HEX\"\nports = [\n{ports}]\n");
    let c = Catalog::from_toml_str(&src, "hex.toml").unwrap();
    let hex = c.link("HEX").unwrap();
    // dihedral group of order 12 acting on 12 side ports
    assert_eq!(hex.rotation_group().order(), 12);
    let (d, p, _) = count(&c, "HEX", &["R", "R"], Labelling::Identical);
    assert_eq!(p, "66");
    assert_eq!(
        d,
        (hex.rotation_group()
            .port_group()
            .cycle_index()
            .pattern_count(&[2, 10]))
        .to_string()
    );
}

fn err(src: &str) -> String {
    match Catalog::from_toml_str(src, "bad.toml") {
        Err(e) => e.to_string(),
        Ok(_) => panic!("accepted: {src}"),
    }
}

#[test]
fn bad_catalogs_are_named() {
    let e = err("[[link]]\nname = \"X\"\nports = [\n { position = [1.0, 0.0, 0.0], normal = [1.0, 0.0, 0.0] },\n { position = [1.0, 0.0, 0.0], normal = [1.0, 0.0, 0.0] },\n]\n");
    assert!(
        e.contains("bad.toml:5") && e.contains("port 2") && e.contains("duplicates port 1"),
        "{e}"
    );
    let e = err("[[link]]\nname = \"X\"\nports = [\n { position = [1.0, 0.0, 0.0], normal = [0.0, 0.0, 0.0] },\n]\n");
    assert!(e.contains("bad.toml:4") && e.contains("length 0"), "{e}");
    let e = err("[[link]]\nname = \"X\"\nports = [\n { position = [1.0, 0.0, 0.0], normal = [1.0, 0.0, 0.0], key = [1.0, 0.0, 0.0] },\n]\n");
    assert!(e.contains("not perpendicular"), "{e}");
    let e = err("[[joint]]\nname = \"R\"\nkind = \"rotary\"\n");
    assert!(e.contains("bad.toml:3"), "{e}");
    let e = err("[[link]\n");
    assert!(e.contains("bad.toml:1"), "{e}");
    let c = Catalog::thesis();
    assert!(matches!(c.link("Q"), Err(CatalogError::UnknownLink { .. })));
    assert!(matches!(
        c.joint("Z"),
        Err(CatalogError::UnknownJoint { .. })
    ));
    let l = c.link("B").unwrap();
    let r = c.joint("R").unwrap();
    assert!(PatternRequest::new(l, vec![r; 7], Labelling::Identical).is_err());
}

#[test]
fn triangular_prism_and_asymmetric_link() {
    let mut ports = String::new();
    for i in 0..3 {
        let a = std::f64::consts::TAU / 3.0 * i as f64;
        let (c, s) = (a.cos(), a.sin());
        ports.push_str(&format!(
            "{{ position = [{c}, {s}, 0.0], normal = [{c}, {s}, 0.0] }},\n"
        ));
    }
    ports.push_str("{ position = [0.0, 0.0, 2.0], normal = [0.0, 0.0, 1.0] },\n{ position = [0.0, 0.0, -2.0], normal = [0.0, 0.0, -1.0] },\n");
    let src = format!("[[joint]]\nname = \"R\"\nkind = \"revolute\"\n\n[[link]]\nname = \"TRI\"\nports = [\n{ports}]\n\n[[link]]\nname = \"ODD\"\nports = [\n {{ position = [1.0, 0.0, 0.0], normal = [1.0, 0.0, 0.0] }},\n {{ position = [0.0, 2.0, 0.0], normal = [0.0, 1.0, 0.0] }},\n {{ position = [0.0, 0.0, 3.0], normal = [0.0, 0.0, 1.0] }},\n]\n");
    let c = Catalog::from_toml_str(&src, "tri.toml").unwrap();
    // D3: three turns about z and three half turns about the side normals
    assert_eq!(c.link("TRI").unwrap().rotation_group().order(), 6);
    assert_eq!(c.link("ODD").unwrap().rotation_group().order(), 1);
    // no symmetry: every labelled placement is distinct
    let (d, p, l) = count(&c, "ODD", &["R", "R"], Labelling::Identical);
    assert_eq!((d.as_str(), p.as_str(), l), ("3", "3", 3));
    let (d, _, _) = count(&c, "TRI", &["R"], Labelling::Identical);
    assert_eq!(d, "2");
}

const TWO_PORTS: &str = "ports = [ { position = [1.0, 0.0, 0.0], normal = [1.0, 0.0, 0.0] }, { position = [-1.0, 0.0, 0.0], normal = [-1.0, 0.0, 0.0] } ]\n";

#[test]
fn catalog_numbers_are_checked_at_the_boundary() {
    // every [dimensions] field: NaN, infinite, zero, negative, past MAX_LENGTH
    for field in [
        "joint_length",
        "link_width",
        "port_separation",
        "link_length",
        "link_height",
    ] {
        for value in ["nan", "inf", "-inf", "0.0", "-4.0", "1e308", "100001.0"] {
            let e = err(&format!("[dimensions]\n# a comment\n{field} = {value}\n"));
            assert!(
                e.contains("bad.toml:3") && e.contains(&format!("[dimensions] {field}")),
                "{field} = {value}: {e}"
            );
            assert!(e.contains("MAX_LENGTH"), "{e}");
        }
        // the bound itself is accepted
        let ok = format!("[dimensions]\n{field} = 100000.0\n");
        assert!(Catalog::from_toml_str(&ok, "ok.toml").is_ok(), "{field}");
    }
    // joint length and pitch name the joint and the line of the value
    let e = err("[[joint]]\nname = \"R\"\nkind = \"revolute\"\nlength = 1e308\n");
    assert!(
        e.contains("bad.toml:4") && e.contains("joint `R`") && e.contains("length"),
        "{e}"
    );
    let e = err("[[joint]]\nname = \"R\"\nkind = \"revolute\"\nlength = nan\n");
    assert!(e.contains("NaN"), "{e}");
    let e = err("[[joint]]\nname = \"H\"\nkind = \"helical\"\npitch = 1e300\n");
    assert!(e.contains("bad.toml:4") && e.contains("pitch"), "{e}");
    // a port coordinate past MAX_LENGTH
    let e = err("[[link]]\nname = \"X\"\nports = [ { position = [1e6, 0.0, 0.0], normal = [1.0, 0.0, 0.0] } ]\n");
    assert!(e.contains("port 1") && e.contains("MAX_LENGTH"), "{e}");
    // keyed orientations: 0 and past MAX_ORIENTATIONS, at the line that says so
    for k in [0, modrob_aim::catalog::MAX_ORIENTATIONS + 1, 10_000_000] {
        let e = err(&format!(
            "[[link]]\nname = \"X\"\norientations = {k}\n{TWO_PORTS}"
        ));
        assert!(
            e.contains("bad.toml:3") && e.contains("MAX_ORIENTATIONS"),
            "{k}: {e}"
        );
    }
    // too many ports
    let many: Vec<String> = (0..=modrob_aim::catalog::MAX_PORTS)
        .map(|i| format!("{{ position = [{i}.0, 0.0, 0.0], normal = [1.0, 0.0, 0.0] }}"))
        .collect();
    let e = err(&format!(
        "[[link]]\nname = \"X\"\nports = [{}]\n",
        many.join(", ")
    ));
    assert!(e.contains("257 ports") && e.contains("MAX_PORTS"), "{e}");
}

#[test]
fn names_are_what_the_aim_text_form_reads_back() {
    for bad in ["1", "2R", "", "a b", "R#", &"x".repeat(65)] {
        let e = err(&format!(
            "[[joint]]\nname = \"{bad}\"\nkind = \"revolute\"\n"
        ));
        assert!(
            e.contains("bad.toml:1") && e.contains("text form"),
            "{bad:?}: {e}"
        );
        let e = err(&format!("[[link]]\nname = \"{bad}\"\n{TWO_PORTS}"));
        assert!(
            e.contains("bad.toml:1") && e.contains("link"),
            "{bad:?}: {e}"
        );
    }
    for good in ["R", "Rl", "L2", "ü", "a-b_c"] {
        assert!(modrob_aim::catalog::valid_type_name(good), "{good}");
    }
}

#[test]
fn far_ports_do_not_make_near_ones_coincident() {
    // one port 10⁴ away used to widen the coincidence tolerance for all of them
    let src = "[[link]]\nname = \"X\"\nports = [\n { position = [0.5, 0.0, 1.5], normal = [1.0, 0.0, 0.0] },\n { position = [0.5, 0.0, -1.5], normal = [1.0, 0.0, 0.0] },\n { position = [1e4, 0.0, 1.5], normal = [1.0, 0.0, 0.0] },\n { position = [0.0, 0.5, -1.5], normal = [0.0, 1.0, 0.0] },\n]\n";
    assert!(Catalog::from_toml_str(src, "far.toml").is_ok());
    // truly coincident ports name both positions
    let e = err("[[link]]\nname = \"X\"\nports = [\n { position = [0.5, 0.0, 1.5], normal = [1.0, 0.0, 0.0] },\n { position = [0.5, 0.0, 1.5000001], normal = [0.0, 1.0, 0.0] },\n]\n");
    assert!(
        e.contains("port 2")
            && e.contains("coincident with port 1")
            && e.contains("1.5000001")
            && e.contains("[0.5, 0.0, 1.5]"),
        "{e}"
    );
}

#[test]
fn catalog_messages_stay_short() {
    // a 9 MB quoted value is cut, not echoed
    let src = format!(
        "[[joint]]\nname = \"R\"\nkind = \"{}\"\n",
        "r".repeat(9_000_000)
    );
    let e = err(&src);
    assert!(
        e.len() < 1000 && e.contains("characters cut"),
        "{}",
        e.len()
    );
    // an empty catalog says it has none
    let c = Catalog::from_toml_str("", "empty.toml").unwrap();
    let e = c.link("L").unwrap_err().to_string();
    assert!(e.ends_with("the catalog has no link types"), "{e}");
    let e = c.joint("R").unwrap_err().to_string();
    assert!(e.ends_with("the catalog has no joint types"), "{e}");
    // declared generators: 1-based, the wrong length named
    let e = err(&format!(
        "[[link]]\nname = \"X\"\ngenerators = [[2, 1], [1]]\n{TWO_PORTS}"
    ));
    assert!(e.contains("generator 2 lists 1 images"), "{e}");
}

#[test]
fn catalog_files_are_read_under_a_cap() {
    let e = Catalog::from_file(std::path::Path::new("/dev/zero"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("input limit") && e.contains("MAX_CATALOG_BYTES"),
        "{e}"
    );
}

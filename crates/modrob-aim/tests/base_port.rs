//! The fixed base's mounting port: the built-in FB stands robots on its top face
//! (port 5, the hashed AIM (5.29) of Example 5.10), an inventory may choose another,
//! and the choice moves only where joint 1 sits, not how many robots there are.

use modrob_aim::enumerate::{Enumeration, Inventory, Topology};
use modrob_aim::rules::{builtin_rule, PatternRule};
use modrob_aim::Catalog;

fn example_4_18(c: &Catalog, port: Option<usize>) -> Vec<modrob_aim::Aim> {
    let rules: Vec<Box<dyn PatternRule>> = vec![builtin_rule("different-ends").expect("built in")];
    let mut inv = Inventory::new(&["L"; 3], &["R"; 3], Some("FB"));
    inv.base_port = port;
    Enumeration::new(c, &inv, &Topology::Serial, &rules, false)
        .expect("valid inventory")
        .aims()
        .collect()
}

#[test]
fn robots_stand_on_the_mounting_port() {
    let c = Catalog::thesis();
    assert_eq!(c.link("FB").expect("FB").base_port, Some(4));
    for (port, expected) in [(None, 4), (Some(0), 0), (Some(2), 2), (Some(5), 5)] {
        let aims = example_4_18(&c, port);
        assert_eq!(aims.len(), 98, "port {port:?}: Example 4.18's count");
        for a in &aims {
            assert_eq!(
                a.entry(0, 0).map(|e| e.port),
                Some(expected),
                "{}",
                a.to_text()
            );
        }
    }
}

#[test]
fn the_catalog_reads_and_writes_the_mounting_port() {
    let c = Catalog::thesis();
    let text = c.to_toml();
    assert!(text.contains("base_port = 5"), "{text}");
    let back = Catalog::from_toml_str(&text, "thesis.toml").expect("reads back");
    assert_eq!(back.link("FB").expect("FB").base_port, Some(4));
    let bad = Enumeration::new(
        &c,
        &Inventory::new(&["L"], &["R"], Some("FB")).on_base_port(6),
        &Topology::Serial,
        &[],
        false,
    );
    let message = bad.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(
        message.contains("port 7") && message.contains("1 to 6"),
        "{message}"
    );
}

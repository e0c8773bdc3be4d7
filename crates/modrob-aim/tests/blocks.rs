//! `Enumeration::blocks`: visiting the blocks in order is RobotEnumerate's listing,
//! tuple for tuple, and a block that is not one of the enumeration's visits nothing.

use modrob_aim::enumerate::{Enumeration, Inventory, Topology, TupleBlock};
use modrob_aim::rules::builtin_rule;
use modrob_aim::Catalog;

#[test]
fn blocks_in_order_are_the_listing() {
    let c = Catalog::thesis();
    let serial = Inventory::new(&["L", "L", "L"], &["R", "R", "R"], Some("FB"));
    let rules = [builtin_rule("different-ends").unwrap()];
    for (inv, top, rules) in [
        (Inventory::example_4_17(), Topology::All, &[][..]),
        (serial.clone(), Topology::Serial, &rules[..]),
        (serial, Topology::Serial, &[][..]),
    ] {
        let e = Enumeration::new(&c, &inv, &top, rules, false).unwrap();
        let mut listing = Vec::new();
        let n = e.for_each_tuple(|k, t| listing.push((k, t.to_vec())));
        let mut by_blocks = Vec::new();
        let mut m = 0;
        for b in e.blocks() {
            m += e.for_each_tuple_in_block(&b, |k, t| by_blocks.push((k, t.to_vec())));
        }
        assert_eq!((m, &by_blocks), (n, &listing));
        assert!(e.blocks().len() > 1);
        let bogus = TupleBlock {
            tree: e.specialised_tree_count(),
            position: 0,
            value: 0,
        };
        assert_eq!(
            e.for_each_tuple_in_block(&bogus, |_, _| panic!("visited")),
            0
        );
        let b = e.blocks()[0];
        let past = TupleBlock {
            value: 1 << 20,
            ..b
        };
        assert_eq!(
            e.for_each_tuple_in_block(&past, |_, _| panic!("visited")),
            0
        );
    }
}

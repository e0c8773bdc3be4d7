//! cargo-fuzz target: the CoBRA/Timor module database reader must return, never
//! panic; what it reads writes back and reads again to the same modules.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(s) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(db) = modrob_aim::ModuleDb::from_json_str(s, "fuzz/modules.json") {
        let text = modrob_aim::cobra::to_json_text(&db.to_json());
        let again = modrob_aim::ModuleDb::from_json_str(&text, "fuzz/modules.json")
            .expect("a database modrob wrote reads back");
        assert_eq!(again.modules, db.modules);
    }
});

//! Liu's serial rules over the shipped module databases, counted in-process: the
//! rules prepared over a database already read (`LiuRules::space`, Timor's tables)
//! and the assemblies counted (`LiuSpace::count`), the work Timor-python's
//! `len(Science2019(db, ...))` does inside a running Python. The cases are
//! `benches/reference/liu_cases.json`, which `benches/reference/liu_timor.sh` times
//! Timor on; that script runs this bench and puts the two side by side.
//!
//! Run: `cargo bench -p modrob-benches --bench modules`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use modrob_aim::liu::LiuRules;
use modrob_aim::ModuleDb;
use std::hint::black_box;
use std::path::Path;

/// The rules of one case: its `args` object, by Timor's keyword names.
fn rules(args: &serde_json::Value) -> LiuRules {
    let mut r = LiuRules::default();
    for (k, v) in args.as_object().expect("a case's args are an object") {
        let v = usize::try_from(v.as_u64().expect("a rule is a count")).expect("a small count");
        match k.as_str() {
            "min_dof" => r.min_dof = v,
            "max_dof" => r.max_dof = v,
            "min_links_between_joints" => r.min_links_between_joints = v,
            "max_links_between_joints" => r.max_links_between_joints = v,
            "max_links_before_first_joint" => r.max_links_before_first_joint = v,
            "max_links_after_last_joint" => r.max_links_after_last_joint = v,
            other => panic!("liu_cases.json: unknown rule `{other}`"),
        }
    }
    r
}

fn liu_count(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("benches/reference/liu_cases.json"))
        .expect("benches/reference/liu_cases.json");
    let cases: serde_json::Value = serde_json::from_str(&text).expect("liu_cases.json is JSON");
    for case in cases.as_array().expect("a list of cases") {
        let db_name = case["db"].as_str().expect("a case names its db");
        let db =
            ModuleDb::from_file(&root.join(format!("fixtures/modules/{db_name}/modules.json")))
                .expect("a shipped database");
        let rules = rules(&case["args"]);
        let key = case["key"].as_str().expect("a case has a key");
        c.bench_function(&format!("liu_count/{key}"), |b| {
            b.iter(|| {
                let space = rules.space(black_box(&db)).expect("the rules hold");
                space.count().expect("a count")
            })
        });
    }
}

criterion_group!(benches, liu_count);
criterion_main!(benches);

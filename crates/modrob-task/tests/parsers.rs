//! The task-file reader against damaged and arbitrary input: the shipped task files
//! cut at a random place with random TOML-ish text spliced in, and free text. It must
//! answer `Ok` or a clear error naming the file, never panic.

use modrob_task::spec::TaskFile;
use modrob_task::TaskError;
use proptest::prelude::*;

const EXAMPLE_6_6: &str = include_str!("../../../fixtures/tasks/example-6.6.toml");
const EXAMPLE_6_7: &str = include_str!("../../../fixtures/tasks/example-6.7.toml");
const IMPROV_POINTS: &str = include_str!("../../../fixtures/tasks/improv-points.toml");

/// The IMPROV module database of the fixtures.
fn improv() -> modrob_aim::ModuleDb {
    let p = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/modules/IMPROV/modules.json"
    );
    modrob_aim::ModuleDb::from_file(std::path::Path::new(p)).expect("the IMPROV fixture")
}

/// IMPROV's module IDs by role: (base, joints, links, end-effectors).
const IMPROV_IDS: [&[&str]; 4] = [
    &["1"],
    &["21", "22", "23", "29"],
    &["14", "15", "4", "5", "6", "7", "8"],
    &["101", "12", "13", "16"],
];
const KEYS: [&str; 4] = ["base", "joints", "links", "end_effectors"];

/// `text` with `skip` bytes from `cut` on (on character boundaries) replaced by `insert`.
fn splice(text: &str, cut: usize, skip: usize, insert: &str) -> String {
    let mut at = cut.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let mut end = (at + skip).min(text.len());
    while !text.is_char_boundary(end) {
        end += 1;
    }
    format!("{}{}{}", &text[..at], insert, &text[end..])
}

fn check(text: &str) -> Result<(), TestCaseError> {
    match TaskFile::parse(text, "task.toml") {
        Ok(_) => Ok(()),
        Err(TaskError::File { file, message }) => {
            prop_assert_eq!(file, "task.toml");
            prop_assert!(!message.is_empty());
            Ok(())
        }
        Err(_) => Ok(()),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn damaged_example_6_6_never_panics(cut in 0usize..4000, skip in 0usize..6, insert in "[\\[\\]{}=,.0-9eE+\"a-z_\\n -]{0,10}") {
        check(&splice(EXAMPLE_6_6, cut, skip, &insert))?;
    }

    #[test]
    fn damaged_example_6_7_never_panics(cut in 0usize..1000, skip in 0usize..6, insert in "[\\[\\]{}=,.0-9eE+\"a-z_\\n -]{0,10}") {
        check(&splice(EXAMPLE_6_7, cut, skip, &insert))?;
    }

    #[test]
    fn damaged_improv_points_never_panics(cut in 0usize..3000, skip in 0usize..6, insert in "[\\[\\]{}=,.0-9eE+\"a-z_\\n -]{0,10}") {
        check(&splice(IMPROV_POINTS, cut, skip, &insert))?;
    }

    /// `[structure.liu]` reads back as the rules written; `dof` with min/max_dof is
    /// refused naming both.
    #[test]
    fn liu_keys_read_back(v in proptest::array::uniform6(0usize..9), with_dof in any::<bool>()) {
        let text = format!(
            "[structure]\n{}[structure.liu]\nmin_dof = {}\nmax_dof = {}\nmin_links_between_joints = {}\nmax_links_between_joints = {}\nmax_links_before_first_joint = {}\nmax_links_after_last_joint = {}\n",
            if with_dof { "dof = 2\n" } else { "" },
            v[0], v[1], v[2], v[3], v[4], v[5]
        );
        match TaskFile::parse(&text, "task.toml") {
            Ok(f) => {
                prop_assert!(!with_dof);
                let r = &f.modules.rules;
                prop_assert_eq!(
                    [r.min_dof, r.max_dof, r.min_links_between_joints, r.max_links_between_joints, r.max_links_before_first_joint, r.max_links_after_last_joint],
                    v
                );
            }
            Err(e) => {
                prop_assert!(with_dof);
                prop_assert!(e.to_string().contains("dof and [structure.liu] min_dof/max_dof"), "{}", e);
            }
        }
    }

    /// Module IDs of the right role select those modules; one of another role, or
    /// unknown, is an error naming the key and the ID.
    #[test]
    fn module_names_are_checked(key in 0usize..4, pick in proptest::collection::vec((0usize..4, 0usize..7), 1..4), unknown in any::<bool>()) {
        let ids: Vec<String> = pick.iter().map(|&(role, i)| {
            let list = IMPROV_IDS[role];
            list[i % list.len()].to_string()
        }).collect();
        let mut ids = ids;
        if unknown {
            ids.push("no-such-module".into());
        }
        let value = if key == 0 {
            format!("\"{}\"", ids[0])
        } else {
            format!("[{}]", ids.iter().map(|i| format!("\"{i}\"")).collect::<Vec<_>>().join(", "))
        };
        let text = format!("[structure]\n{} = {value}\n", KEYS[key]);
        let file = TaskFile::parse(&text, "task.toml").expect("parses");
        let ids = if key == 0 { vec![ids[0].clone()] } else { ids };
        let wrong = ids.iter().find(|id| !IMPROV_IDS[key].contains(&id.as_str()));
        match (file.modules.select(&improv()), wrong) {
            (Ok(db), None) => {
                for id in &ids {
                    prop_assert!(db.module(id).is_some());
                }
            }
            (Err(e), Some(id)) => {
                let m = e.to_string();
                prop_assert!(m.contains(&format!("[structure] {}:", KEYS[key])), "{}", m);
                prop_assert!(m.contains(&format!("`{id}`")), "{}", m);
            }
            (r, w) => prop_assert!(false, "{:?} for {:?}", r.map(|_| ()), w),
        }
    }

    #[test]
    fn free_text_never_panics(text in "\\PC{0,160}") {
        check(&text)?;
    }
}

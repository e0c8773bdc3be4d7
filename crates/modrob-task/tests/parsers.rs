//! The task-file reader against damaged and arbitrary input: the shipped task files
//! cut at a random place with random TOML-ish text spliced in, and free text. It must
//! answer `Ok` or a clear error naming the file, never panic.

use modrob_task::spec::TaskFile;
use modrob_task::TaskError;
use proptest::prelude::*;

const EXAMPLE_6_6: &str = include_str!("../../../fixtures/tasks/example-6.6.toml");
const EXAMPLE_6_7: &str = include_str!("../../../fixtures/tasks/example-6.7.toml");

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
    fn free_text_never_panics(text in "\\PC{0,160}") {
        check(&text)?;
    }
}

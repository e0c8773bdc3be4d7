//! The text form of an AIM: the thesis' printout of an eAIM (Def. 4.5, (4.6), (5.22)).
//!
//! Rows are links and columns joints; entries are 1-based port numbers or `0`; the
//! last column holds the link types and the last row the joint types, closed by `0`.
//! Entries are separated by whitespace and `#` starts a comment that runs to the end
//! of the line; blank lines are ignored. A joint attached in a keyed orientation
//! (ORIENT, 4.1.3) is written `port/orientation`, both 1-based (`9/2`: port 9,
//! orientation 2, the thesis' orientation number `4·9 − 4 + 2 = 34` on the prism).
//!
//! [`Aim::parse`] reads the form, checking its shape (every error names the row and
//! column and what was expected); [`Aim::to_text`] (and `Display`) prints it with
//! aligned columns, and parsing the printout gives back the same [`Aim`].
//!
//! ```
//! use modrob_aim::{Aim, Catalog};
//! // (5.22)
//! let text = "1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0\n";
//! let aim = Aim::parse(text).unwrap();
//! aim.validate(&Catalog::thesis()).unwrap();
//! assert_eq!(aim.to_text(), text);
//! assert_eq!(Aim::parse(&aim.to_text()).unwrap(), aim);
//! ```

use crate::aim::{printable_name, Aim, End, Entry};
use crate::error::AimError;
use std::fmt;
use std::str::FromStr;

const ENTRY: &str = "a port number, `port/orientation` or 0";

/// The most links (rows before the joint-type row) and joints (columns before the
/// link-type column) [`Aim::parse`] reads. The text form is dense — `m × n` entries
/// for `m` links and `n` joints — so a robot of 1000 links is already a megabyte
/// of zeros; past that the matrix, not the robot, would fill memory.
pub const MAX_AIM_LINKS: usize = 1000;

/// One entry token: `0` (`Ok(None)`), `p` or `p/s` with `p, s ≥ 1`; `Err(())` otherwise.
fn parse_entry(tok: &str) -> Result<Option<Entry>, ()> {
    let number = |t: &str| -> Result<usize, ()> {
        if t.is_empty() || !t.bytes().all(|b| b.is_ascii_digit()) {
            return Err(());
        }
        t.parse::<usize>().map_err(|_| ())
    };
    match tok.split_once('/') {
        None => {
            let p = number(tok)?;
            Ok(p.checked_sub(1).map(|port| Entry {
                port,
                orientation: None,
            }))
        }
        Some((p, s)) => {
            let (p, s) = (number(p)?, number(s)?);
            match (p.checked_sub(1), s.checked_sub(1)) {
                (Some(port), Some(s)) => Ok(Some(Entry {
                    port,
                    orientation: Some(s),
                })),
                _ => Err(()),
            }
        }
    }
}

fn entry_text(e: &Entry) -> String {
    match e.orientation {
        None => (e.port + 1).to_string(),
        Some(s) => format!("{}/{}", e.port + 1, s + 1),
    }
}

impl Aim {
    /// Reads the text form (module docs). Checks the shape: at least one link row and
    /// the joint-type row; every row as long as the first; type names where the types
    /// belong and port entries elsewhere; exactly two non-zero entries per joint
    /// column. Catalog checks are [`Aim::validate`]'s. Never panics.
    pub fn parse(text: &str) -> Result<Aim, AimError> {
        let mut rows: Vec<(usize, Vec<&str>)> = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let content = line.split('#').next().unwrap_or("");
            let mut toks: Vec<&str> = Vec::new();
            for t in content.split_whitespace() {
                if toks.len() > MAX_AIM_LINKS {
                    return Err(AimError::TooLarge {
                        what: "joints",
                        line: i + 1,
                        limit: MAX_AIM_LINKS,
                    });
                }
                toks.push(t);
            }
            if !toks.is_empty() {
                if rows.len() > MAX_AIM_LINKS {
                    return Err(AimError::TooLarge {
                        what: "links",
                        line: i + 1,
                        limit: MAX_AIM_LINKS,
                    });
                }
                rows.push((i + 1, toks));
            }
        }
        let Some((first_line, first)) = rows.first() else {
            return Err(AimError::Empty);
        };
        if rows.len() == 1 {
            return Err(AimError::MissingTypeRow { line: *first_line });
        }
        let w = first.len();
        for (r, (line, toks)) in rows.iter().enumerate() {
            if toks.len() != w {
                return Err(AimError::Ragged {
                    row: r + 1,
                    line: *line,
                    found: toks.len(),
                    expected: w,
                });
            }
        }
        let (m, n) = (rows.len() - 1, w - 1);
        let (type_line, type_row) = &rows[m];
        let err =
            |row: usize, column: usize, line: usize, expected: &str, found: &str| AimError::Entry {
                row: row + 1,
                column: column + 1,
                line,
                expected: expected.to_string(),
                found: found.to_string(),
            };
        if type_row[n] != "0" {
            return Err(err(
                m,
                n,
                *type_line,
                "`0`, which closes the last row, the joint types (is the joint-type row missing?)",
                type_row[n],
            ));
        }
        for (j, tok) in type_row[..n].iter().enumerate() {
            if !printable_name(tok) {
                return Err(err(
                    m,
                    j,
                    *type_line,
                    "a joint type name (is the joint-type row missing?)",
                    tok,
                ));
            }
        }
        let mut links = Vec::with_capacity(m);
        let mut columns: Vec<Vec<End>> = vec![Vec::new(); n];
        for (i, (line, toks)) in rows[..m].iter().enumerate() {
            if !printable_name(toks[n]) {
                return Err(err(
                    i,
                    n,
                    *line,
                    "a link type name (is the link-type column missing?)",
                    toks[n],
                ));
            }
            links.push(toks[n].to_string());
            for (j, tok) in toks[..n].iter().enumerate() {
                match parse_entry(tok) {
                    Ok(None) => {}
                    Ok(Some(entry)) => columns[j].push(End { link: i, entry }),
                    Err(()) => return Err(err(i, j, *line, ENTRY, tok)),
                }
            }
        }
        let mut ends = Vec::with_capacity(n);
        for (j, col) in columns.iter().enumerate() {
            if col.len() != 2 {
                return Err(AimError::JointEnds {
                    column: j + 1,
                    rows: col.iter().map(|e| e.link + 1).collect(),
                });
            }
            ends.push([col[0], col[1]]);
        }
        let joints = type_row[..n].iter().map(|s| s.to_string()).collect();
        Aim::new(links, joints, ends)
    }

    /// The text form (module docs): one line per link and a last line of joint types
    /// closed by `0`, entries right-aligned in their columns, the link types
    /// left-aligned; no trailing spaces; ends with a newline.
    pub fn to_text(&self) -> String {
        let (m, n) = (self.link_count(), self.joint_count());
        let mut cells = vec![vec!["0".to_string(); n + 1]; m + 1];
        for (j, pair) in self.all_ends().iter().enumerate() {
            for e in pair {
                cells[e.link][j] = entry_text(&e.entry);
            }
        }
        for (i, t) in self.link_types().iter().enumerate() {
            cells[i][n] = t.to_string();
        }
        for (j, t) in self.joint_types().iter().enumerate() {
            cells[m][j] = t.to_string();
        }
        let widths: Vec<usize> = (0..=n)
            .map(|j| {
                cells
                    .iter()
                    .map(|r| r[j].chars().count())
                    .max()
                    .unwrap_or(1)
            })
            .collect();
        let mut out = String::new();
        for row in &cells {
            let mut line = String::new();
            for (j, c) in row.iter().enumerate() {
                if j > 0 {
                    line.push(' ');
                }
                let pad = widths[j] - c.chars().count();
                if j < n {
                    line.extend(std::iter::repeat_n(' ', pad));
                    line.push_str(c);
                } else {
                    line.push_str(c);
                }
            }
            out.push_str(line.trim_end());
            out.push('\n');
        }
        out
    }
}

impl fmt::Display for Aim {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.to_text())
    }
}

impl FromStr for Aim {
    type Err = AimError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Aim::parse(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn example_4_6_prints_as_the_thesis() {
        let text = "# (4.6)\n10 5 1 L\n 0 1 0 B\n 9 0 0 L\n 0 0 2 B\n C C R 0\n";
        let a = Aim::parse(text).unwrap();
        assert_eq!(
            a.matrix(),
            vec![vec![10, 5, 1], vec![0, 1, 0], vec![9, 0, 0], vec![0, 0, 2]]
        );
        assert_eq!(a.to_text(), text.trim_start_matches("# (4.6)\n"));
        assert_eq!(Aim::parse(&a.to_text()).unwrap(), a);
    }

    #[test]
    fn orientations_and_comments() {
        let a: Aim = "9/2 L # keyed\n\n1/4 L\nRl 0".parse().unwrap();
        assert_eq!(
            a.entry(0, 0),
            Some(Entry {
                port: 8,
                orientation: Some(1)
            })
        );
        assert_eq!(a.to_string(), "9/2 L\n1/4 L\n Rl 0\n");
        assert_eq!(Aim::parse(&a.to_string()).unwrap(), a);
    }

    #[test]
    fn single_link() {
        let a = Aim::parse("FB\n0\n").unwrap();
        assert_eq!((a.link_count(), a.joint_count()), (1, 0));
        assert_eq!(Aim::parse(&a.to_text()).unwrap(), a);
    }

    fn err(text: &str) -> AimError {
        Aim::parse(text).unwrap_err()
    }

    #[test]
    fn bad_input_names_row_and_column() {
        assert_eq!(err(""), AimError::Empty);
        assert_eq!(err("  # nothing\n\n"), AimError::Empty);
        assert_eq!(err("1 0 FB"), AimError::MissingTypeRow { line: 1 });
        assert!(matches!(
            err("1 FB\n1 2 L\nR 0"),
            AimError::Ragged {
                row: 2,
                found: 3,
                expected: 2,
                ..
            }
        ));
        // Missing type row: the last row is a link row.
        assert!(matches!(
            err("1 FB\n1 L"),
            AimError::Entry {
                row: 2,
                column: 2,
                ..
            }
        ));
        // Missing type column.
        assert!(matches!(
            err("1 0\n1 6\nR R"),
            AimError::Entry {
                row: 3,
                column: 2,
                ..
            }
        ));
        assert!(matches!(
            err("1 0\n1 6\nR 0"),
            AimError::Entry {
                row: 1,
                column: 2,
                ..
            }
        ));
        assert!(matches!(
            err("x FB\n1 L\nR 0"),
            AimError::Entry {
                row: 1,
                column: 1,
                line: 1,
                ..
            }
        ));
        assert!(matches!(
            err("1/0 FB\n1 L\nRl 0"),
            AimError::Entry {
                row: 1,
                column: 1,
                ..
            }
        ));
        assert!(matches!(
            err("1 FB\n1 L\n5 0"),
            AimError::Entry {
                row: 3,
                column: 1,
                ..
            }
        ));
        assert_eq!(
            err("1 FB\n0 L\nR 0"),
            AimError::JointEnds {
                column: 1,
                rows: vec![1]
            }
        );
        assert_eq!(
            err("1 FB\n2 L\n3 L\nR 0"),
            AimError::JointEnds {
                column: 1,
                rows: vec![1, 2, 3]
            }
        );
        assert!(matches!(
            err("99999999999999999999999 FB\n1 L\nR 0"),
            AimError::Entry {
                row: 1,
                column: 1,
                ..
            }
        ));
    }
}

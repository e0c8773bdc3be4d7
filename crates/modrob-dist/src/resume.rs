//! The resume file process 0 keeps: one JSON line naming the run, then one JSON line
//! per completed range with its result (the summary of its units), appended (and
//! flushed) as each range comes back. A run started again with the same file evaluates only the ranges not
//! in it, so a run that stops loses at most the ranges that were in progress.
//!
//! ```text
//! {"modrob_resume":2,"run":"exhaustive ACEF …","range":64}
//! {"range":3,"item":{…}}
//! ```
//!
//! A last line without its newline (the process stopped while writing it) is
//! dropped; anything else that does not parse is refused with its line number.

use crate::error::DistError;
use crate::shard::RangeItem;
use crate::tolerance::{MAX_LINE, MAX_RESUME_BYTES};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The format's version, the header's `modrob_resume` (1: a list of every unit's
/// result per range; 2: one summary per range).
const VERSION: u64 = 2;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Header {
    modrob_resume: u64,
    run: String,
    range: u64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Line<I> {
    range: u64,
    item: I,
}

/// The completed ranges of a resume file, as read.
#[derive(Clone, Debug, PartialEq)]
pub struct Resumed<I> {
    /// Completed ranges with their items, by range.
    pub ranges: BTreeMap<u64, I>,
    /// Whether a last, incomplete line was dropped.
    pub dropped_partial_line: bool,
}

/// Parses a resume file's text for the run described by `run`, cut in ranges of
/// `range` units over `units` units. `file` names it in errors.
///
/// Errors (with the line): a header that is missing, of another version, of another
/// run or of another range size; a line that is not a range's JSON; a range beyond
/// the space, twice, or whose item stands for another number of units.
pub fn parse<I: DeserializeOwned + RangeItem>(
    text: &str,
    run: &str,
    range: u64,
    units: u64,
    file: &Path,
) -> Result<Resumed<I>, DistError> {
    let err = |line: usize, message: String| DistError::Resume {
        file: file.to_path_buf(),
        line,
        message,
    };
    let complete = text.ends_with('\n');
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let mut ranges = BTreeMap::new();
    let mut dropped = false;
    let ranges_in_all = units.div_ceil(range.max(1));
    for (i, raw) in lines.iter().enumerate() {
        let n = i + 1;
        let last_partial = i + 1 == lines.len() && !complete;
        if raw.len() > MAX_LINE {
            return Err(err(n, format!("longer than {MAX_LINE} bytes")));
        }
        let line = raw.trim_end_matches(['\n', '\r']);
        if i == 0 {
            let header: Header = match serde_json::from_str(line) {
                Ok(h) => h,
                Err(_) if last_partial => {
                    return Ok(Resumed {
                        ranges,
                        dropped_partial_line: true,
                    })
                }
                Err(e) => {
                    return Err(err(
                        n,
                        format!("not the header of a modrob resume file ({e})"),
                    ))
                }
            };
            if header.modrob_resume != VERSION {
                return Err(err(
                    n,
                    format!(
                        "format version {} (this modrob reads version {VERSION})",
                        header.modrob_resume
                    ),
                ));
            }
            if header.run != run {
                return Err(err(
                    n,
                    format!(
                        "it is the file of another run, `{}`; this run is `{run}` (give another --resume file or the same task)",
                        header.run
                    ),
                ));
            }
            if header.range != range {
                return Err(err(
                    n,
                    format!(
                        "it was written with --range {}, this run has --range {range}",
                        header.range
                    ),
                ));
            }
            continue;
        }
        if line.trim().is_empty() && !last_partial {
            return Err(err(n, "an empty line".into()));
        }
        let parsed: Line<I> = match serde_json::from_str(line) {
            Ok(l) => l,
            Err(_) if last_partial => {
                dropped = true;
                break;
            }
            Err(e) => return Err(err(n, format!("not a completed range ({e})"))),
        };
        if parsed.range >= ranges_in_all {
            return Err(err(
                n,
                format!(
                    "range {} is beyond the space ({ranges_in_all} ranges of {range} units)",
                    parsed.range
                ),
            ));
        }
        let start = parsed.range * range;
        let len = (start + range).min(units) - start;
        if parsed.item.units() != len {
            return Err(err(
                n,
                format!(
                    "range {} has {} results; it has {len} units",
                    parsed.range,
                    parsed.item.units()
                ),
            ));
        }
        if ranges.insert(parsed.range, parsed.item).is_some() {
            return Err(err(n, format!("range {} a second time", parsed.range)));
        }
    }
    if lines.is_empty() {
        return Ok(Resumed {
            ranges,
            dropped_partial_line: false,
        });
    }
    Ok(Resumed {
        ranges,
        dropped_partial_line: dropped,
    })
}

/// The header line of a resume file for `run` with ranges of `range` units.
pub fn header(run: &str, range: u64) -> String {
    let h = Header {
        modrob_resume: VERSION,
        run: run.to_string(),
        range,
    };
    // A struct of a number and strings always serialises.
    serde_json::to_string(&h).unwrap_or_default() + "\n"
}

/// The line of a completed range.
pub fn range_line<I: Serialize>(range: u64, item: &I) -> Result<String, String> {
    #[derive(Serialize)]
    struct Out<'a, I> {
        range: u64,
        item: &'a I,
    }
    serde_json::to_string(&Out { range, item })
        .map(|s| s + "\n")
        .map_err(|e| e.to_string())
}

/// Completed ranges with their items, by range.
pub(crate) type Completed<I> = Vec<(u64, I)>;

/// Process 0's resume file before the run knows the size of its space.
pub(crate) struct ResumeState<I> {
    path: PathBuf,
    run: String,
    range: u64,
    text: Option<String>,
    _items: std::marker::PhantomData<I>,
}

/// Process 0's resume file during the run: completed ranges are appended to it.
pub(crate) struct ResumeLog {
    path: PathBuf,
    file: File,
}

fn io(path: &Path, e: std::io::Error) -> DistError {
    DistError::Io {
        file: path.to_path_buf(),
        message: e.to_string(),
    }
}

impl<I: RangeItem> ResumeState<I> {
    /// Reads `path` if it exists (a missing file is a fresh start).
    pub(crate) fn open(path: &Path, run: &str, range: u64) -> Result<Self, DistError> {
        if let Ok(meta) = std::fs::metadata(path) {
            if meta.len() > MAX_RESUME_BYTES {
                return Err(DistError::Resume {
                    file: path.to_path_buf(),
                    line: 0,
                    message: format!(
                        "{} bytes, more than the {MAX_RESUME_BYTES} a resume file may have (MAX_RESUME_BYTES)",
                        meta.len()
                    ),
                });
            }
        }
        let text = match std::fs::read(path) {
            Ok(bytes) => Some(String::from_utf8(bytes).map_err(|_| DistError::Resume {
                file: path.to_path_buf(),
                line: 0,
                message: "not UTF-8 text".into(),
            })?),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(io(path, e)),
        };
        Ok(ResumeState {
            path: path.to_path_buf(),
            run: run.to_string(),
            range,
            text,
            _items: std::marker::PhantomData,
        })
    }

    /// Parses the file for a space of `units` units, writes it again with only its
    /// valid lines (through a temporary file and a rename) and opens it for
    /// appending; returns the log and the completed ranges.
    pub(crate) fn start(self, units: u64) -> Result<(ResumeLog, Completed<I>), DistError> {
        let resumed: Resumed<I> = match &self.text {
            Some(t) => parse(t, &self.run, self.range, units, &self.path)?,
            None => Resumed {
                ranges: BTreeMap::new(),
                dropped_partial_line: false,
            },
        };
        let mut text = header(&self.run, self.range);
        for (r, item) in &resumed.ranges {
            text += &range_line(*r, item).map_err(|message| DistError::Io {
                file: self.path.clone(),
                message,
            })?;
        }
        let tmp = self.path.with_extension("resume-tmp");
        std::fs::write(&tmp, text).map_err(|e| io(&tmp, e))?;
        std::fs::rename(&tmp, &self.path).map_err(|e| io(&self.path, e))?;
        let file = OpenOptions::new()
            .append(true)
            .open(&self.path)
            .map_err(|e| io(&self.path, e))?;
        Ok((
            ResumeLog {
                path: self.path,
                file,
            },
            resumed.ranges.into_iter().collect(),
        ))
    }
}

impl ResumeLog {
    /// Appends one completed range and flushes it to the file.
    pub(crate) fn append<I: Serialize>(&mut self, range: u64, item: &I) -> Result<(), DistError> {
        let line = range_line(range, item).map_err(|e| DistError::Io {
            file: self.path.clone(),
            message: e,
        })?;
        self.file
            .write_all(line.as_bytes())
            .and_then(|()| self.file.flush())
            .map_err(|e| io(&self.path, e))
    }
}

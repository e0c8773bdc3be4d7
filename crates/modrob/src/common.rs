//! Flags and helpers every subcommand shares.

use modrob_aim::Catalog;
use num_bigint::BigUint;
use std::path::PathBuf;

/// `--catalog FILE` and `--json`.
#[derive(clap::Args, Debug, Clone)]
pub struct CommonArgs {
    /// Module catalog (TOML); the built-in thesis catalog when omitted.
    #[arg(long, value_name = "FILE")]
    pub catalog: Option<PathBuf>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

impl CommonArgs {
    /// The catalog named by `--catalog`, or the built-in one.
    pub fn load_catalog(&self) -> Result<Catalog, String> {
        match &self.catalog {
            None => Ok(Catalog::thesis()),
            Some(p) => Catalog::from_file(p).map_err(|e| e.to_string()),
        }
    }
}

/// A big integer as a JSON number when it fits in a `u64`, else as a decimal string.
pub fn big_json(x: &BigUint) -> serde_json::Value {
    match u64::try_from(x) {
        Ok(v) => serde_json::Value::from(v),
        Err(_) => serde_json::Value::from(x.to_string()),
    }
}

/// Prints a JSON value, pretty.
pub fn print_json(v: &serde_json::Value) -> Result<(), String> {
    let s = serde_json::to_string_pretty(v).map_err(|e| e.to_string())?;
    emit(&s)
}

/// Writes `text` and a newline to stdout. A reader that closed the pipe (`| head`)
/// ends the program quietly with success instead of a panic.
pub fn emit(text: &str) -> Result<(), String> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}") {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => Err(format!("cannot write to stdout: {e}")),
    }
}

/// `println!` through [`emit`]: `out!("{x}")?`.
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::common::emit(&format!($($arg)*))
    };
}

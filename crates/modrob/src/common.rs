//! Flags and helpers every subcommand shares.

use modrob_aim::{Catalog, ModuleDb};
use modrob_draw::{Format, Picture};
use num_bigint::BigUint;
use std::path::{Path, PathBuf};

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
            Some(p) => {
                let src = read_input(p)?;
                if is_module_db(p, &src) {
                    return Err(format!(
                        "{}: a module database (JSON); this command takes a TOML catalog (module databases are read by fk, jacobian, ik and urdf with --assembly, and by enumerate --liu)",
                        p.display()
                    ));
                }
                Catalog::from_toml_str(&src, &p.display().to_string()).map_err(|e| e.to_string())
            }
        }
    }

    /// The CoBRA/Timor module database named by `--catalog` (a `.json` file, or one
    /// whose text starts with `{`), its unknown fields printed as warnings on stderr.
    pub fn load_module_db(&self) -> Result<ModuleDb, String> {
        let p = self.catalog.as_ref().ok_or(
            "--catalog modules.json is needed: the module database the assembly draws from",
        )?;
        let src = read_input(p)?;
        if !is_module_db(p, &src) {
            return Err(format!(
                "{}: not a module database (give the JSON file of a CoBRA/Timor module set)",
                p.display()
            ));
        }
        let db =
            ModuleDb::from_json_str(&src, &p.display().to_string()).map_err(|e| e.to_string())?;
        for w in &db.warnings {
            eprintln!("warning: {w}");
        }
        Ok(db)
    }
}

pub use modrob_aim::cobra::is_module_db;

/// The most bytes any input file may have: 64 MiB. Every file the CLI reads (catalogs,
/// AIMs, task files, grasps, objects) is far smaller; the cap keeps `/dev/zero` or a
/// mistyped path to a disk image from eating the machine's memory.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Reads a text input: the file at `path`, or standard input when `path` is `-`.
/// Refuses files over [`MAX_INPUT_BYTES`] and text that is not UTF-8, naming the file.
pub fn read_input(path: &Path) -> Result<String, String> {
    use std::io::Read;
    let name = if path == Path::new("-") {
        "standard input".to_string()
    } else {
        path.display().to_string()
    };
    let mut bytes = Vec::new();
    let read = if path == Path::new("-") {
        std::io::stdin()
            .lock()
            .take(MAX_INPUT_BYTES + 1)
            .read_to_end(&mut bytes)
    } else {
        std::fs::File::open(path).and_then(|f| f.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes))
    };
    read.map_err(|e| format!("cannot read {name}: {e}"))?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(format!(
            "{name}: larger than the input limit of {} MiB",
            MAX_INPUT_BYTES >> 20
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "{name}: not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        )
    })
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

/// The picture format `path`'s extension names (`.svg` or `.png`): checked before
/// any work is done, so that a wrong name fails at once.
pub fn picture_format(path: &Path) -> Result<Format, String> {
    Format::of(path).map_err(|e| e.to_string())
}

/// Writes `picture` to `path` in the format its extension names: the one way every
/// command writes a picture.
pub fn write_picture(picture: &Picture, path: &Path) -> Result<Format, String> {
    picture.write(path).map_err(|e| e.to_string())
}

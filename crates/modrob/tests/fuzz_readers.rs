//! Byte-level mutation runs over every reader, on stable, brief enough for CI:
//! seeded mutants (bit flips, byte insertions and deletions, digit runs, splices
//! of two seeds) of the checked-in corpus (`fuzz/corpus/<reader>/`, the seeds the
//! coverage-guided targets in `fuzz/` start from) go through each reader, which
//! must return — a value or an error with a message — and never panic. The
//! coverage-guided targets (cargo-fuzz, nightly) run the same readers longer.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

/// Mutants per seed file.
const MUTANTS: usize = 2000;

/// The shipped module databases the assembly seeds are built over.
static IMPROV: std::sync::LazyLock<modrob_aim::ModuleDb> =
    std::sync::LazyLock::new(|| db("IMPROV"));
static PRIMITIVES: std::sync::LazyLock<modrob_aim::ModuleDb> =
    std::sync::LazyLock::new(|| db("geometric_primitive_modules"));

fn db(name: &str) -> modrob_aim::ModuleDb {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../../fixtures/modules/{name}/modules.json"));
    let text = std::fs::read_to_string(&path).expect("the shipped module database");
    modrob_aim::ModuleDb::from_json_str(&text, name).expect("the shipped module database reads")
}

/// One reader: its corpus folder and what it does with a text.
struct Reader {
    name: &'static str,
    read: fn(&str) -> Result<(), String>,
}

fn readers() -> Vec<Reader> {
    use modrob_grasp::{planar, spatial};
    vec![
        Reader {
            name: "catalog",
            read: |s| {
                modrob_aim::Catalog::from_toml_str(s, "fuzz.toml")
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
        Reader {
            name: "aim",
            read: |s| {
                let aim = modrob_aim::Aim::parse(s).map_err(|e| e.to_string())?;
                aim.validate(&modrob_aim::Catalog::thesis())
                    .map_err(|e| e.to_string())
            },
        },
        Reader {
            name: "task",
            read: |s| {
                modrob_task::spec::TaskFile::parse(s, "fuzz.toml")
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
        Reader {
            name: "grasp",
            read: |s| {
                spatial::grasp_from_json(s)
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
        Reader {
            name: "surface",
            read: |s| {
                spatial::SphericalProduct::from_json(s)
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
        Reader {
            name: "hand",
            read: |s| {
                planar::Hand::from_toml(s)
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
        Reader {
            name: "bspline",
            read: |s| {
                planar::BSpline::from_toml(s)
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
        Reader {
            name: "modules",
            read: |s| {
                // a module database: read, and what is read writes back and reads
                // again; a serial assembly of its first modules, when it has one,
                // through the kinematic model
                let db = modrob_aim::ModuleDb::from_json_str(s, "fuzz/modules.json")
                    .map_err(|e| e.to_string())?;
                let text = modrob_aim::cobra::to_json_text(&db.to_json());
                let again = modrob_aim::ModuleDb::from_json_str(&text, "fuzz/modules.json")
                    .map_err(|e| format!("a database modrob wrote does not read back: {e}"))?;
                assert_eq!(again.modules, db.modules, "round trip");
                let ids: Vec<&str> = db.modules.iter().take(4).map(|m| m.id()).collect();
                if let Ok(a) = modrob_aim::cobra::Assembly::serial(&db, &ids) {
                    if let Ok(model) = modrob_kinematics::assembly::AssemblyModel::new(&db, &a) {
                        model
                            .forward(&vec![0.1; model.dof()])
                            .map_err(|e| e.to_string())?;
                    }
                }
                Ok(())
            },
        },
        Reader {
            name: "assembly",
            read: |s| {
                // a CoBRA assembly over IMPROV (the seeds') or the primitive
                // modules: read against the database, then its kinematic model
                for db in [&*IMPROV, &*PRIMITIVES] {
                    if let Ok(a) =
                        modrob_aim::cobra::Assembly::from_json_str(s, "fuzz/assembly.json", db)
                    {
                        if let Ok(model) = modrob_kinematics::assembly::AssemblyModel::new(db, &a) {
                            model
                                .forward(&vec![0.1; model.dof()])
                                .map_err(|e| e.to_string())?;
                        }
                        return Ok(());
                    }
                }
                modrob_aim::cobra::Assembly::from_json_str(s, "fuzz/assembly.json", &IMPROV)
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
        Reader {
            name: "hosts",
            read: |s| {
                modrob_dist::parse_hosts(s, 2, "fuzz.txt")
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
        Reader {
            name: "resume",
            read: |s| {
                let file = std::path::Path::new("fuzz.resume");
                // a resume file of either kind of range: exhaustive or enumeration
                match modrob_dist::resume::parse::<modrob_dist::RangeSummary>(
                    s, "fuzz", 4, 10, file,
                ) {
                    Ok(_) => Ok(()),
                    Err(e) => {
                        modrob_dist::resume::parse::<Vec<modrob_dist::enumerate::BlockTally>>(
                            s, "fuzz", 4, 10, file,
                        )
                        .map(|_| ())
                        .map_err(|f| format!("{e}; {f}"))
                    }
                }
            },
        },
        Reader {
            name: "object",
            read: |s| {
                // Object specs name files only through `bspline:`; leave file reads
                // to the bspline reader.
                if s.contains("bspline") {
                    return Ok(());
                }
                planar::spec::Object::parse(s)
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
    ]
}

/// A small deterministic generator (xorshift64*), so that a failure reproduces.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

fn mutate(seed: &[u8], other: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut b = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(b.len() + 1);
        match rng.below(7) {
            0 if !b.is_empty() => {
                let i = at.min(b.len() - 1);
                b[i] ^= 1 << rng.below(8);
            }
            1 => b.insert(at, rng.next() as u8),
            2 if at < b.len() => {
                let end = (at + 1 + rng.below(16)).min(b.len());
                b.drain(at..end);
            }
            3 => {
                let digits: Vec<u8> = (0..1 + rng.below(24))
                    .map(|_| b"0123456789"[rng.below(10)])
                    .collect();
                b.splice(at..at, digits);
            }
            4 => {
                let token: &[u8] = [
                    &b"nan"[..],
                    b"-1e308",
                    b"inf",
                    b"\"\"",
                    b"[]",
                    b"{}",
                    b"\n",
                    b"0",
                    b"-0",
                    b"1e-320",
                ][rng.below(10)];
                b.splice(at..at, token.iter().copied());
            }
            5 if !other.is_empty() => {
                let from = rng.below(other.len());
                let end = (from + 1 + rng.below(64)).min(other.len());
                b.splice(at..at, other[from..end].iter().copied());
            }
            _ if at < b.len() => {
                let end = (at + rng.below(32)).min(b.len());
                let copy: Vec<u8> = b[at..end].to_vec();
                b.splice(at..at, copy);
            }
            _ => {}
        }
    }
    b
}

#[test]
fn mutated_inputs_never_panic_any_reader() {
    let corpus = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus");
    let mut failures = Vec::new();
    let mut runs = 0;
    for reader in readers() {
        let dir = corpus.join(reader.name);
        let mut seeds: Vec<(PathBuf, Vec<u8>)> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter_map(|p| std::fs::read(&p).ok().map(|b| (p, b)))
            .collect();
        seeds.sort();
        assert!(!seeds.is_empty(), "no seeds in {}", dir.display());
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for (k, (path, seed)) in seeds.iter().enumerate() {
            // The seed itself is a valid input.
            let text = String::from_utf8_lossy(seed);
            if let Err(e) = (reader.read)(&text) {
                failures.push(format!("{}: the seed is refused: {e}", path.display()));
            }
            let other = &seeds[(k + 1) % seeds.len()].1;
            for m in 0..MUTANTS {
                let bytes = mutate(seed, other, &mut rng);
                let text = String::from_utf8_lossy(&bytes).into_owned();
                runs += 1;
                match catch_unwind(AssertUnwindSafe(|| (reader.read)(&text))) {
                    Ok(Err(e)) if e.trim().is_empty() => failures.push(format!(
                        "{} mutant {m} of {}: an error without a message",
                        reader.name,
                        path.display()
                    )),
                    Ok(_) => {}
                    Err(_) => failures.push(format!(
                        "{} mutant {m} of {} panicked on {:?}",
                        reader.name,
                        path.display(),
                        text.chars().take(400).collect::<String>()
                    )),
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {runs} runs failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The STL mesh reader takes bytes (binary STL is not text): the same mutations of
/// its seeds (`fuzz/corpus/stl/`, a binary tetrahedron whose header begins with
/// `solid`, as IMPROV's `L11.stl` does, and an ASCII one) must give a mesh or an
/// error naming the file, never a panic.
#[test]
fn mutated_stl_meshes_never_panic_the_mesh_reader() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/stl");
    let mut seeds: Vec<(PathBuf, Vec<u8>)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter_map(|p| std::fs::read(&p).ok().map(|b| (p, b)))
        .collect();
    seeds.sort();
    assert_eq!(seeds.len(), 2, "seeds in {}", dir.display());
    let mut rng = Rng(0x51_7cc1_b727_220a);
    let mut failures = Vec::new();
    for (k, (path, seed)) in seeds.iter().enumerate() {
        let mesh = modrob_draw::mesh::parse_stl(seed, "fuzz.stl")
            .unwrap_or_else(|e| panic!("{}: the seed is refused: {e}", path.display()));
        assert_eq!(mesh.triangles.len(), 4, "{}", path.display());
        assert!(mesh.oriented, "{}", path.display());
        let other = &seeds[(k + 1) % seeds.len()].1;
        for m in 0..MUTANTS {
            let bytes = mutate(seed, other, &mut rng);
            match catch_unwind(AssertUnwindSafe(|| {
                modrob_draw::mesh::parse_stl(&bytes, "fuzz.stl")
            })) {
                Ok(Err(e)) if !e.to_string().starts_with("fuzz.stl: ") => failures.push(format!(
                    "mutant {m} of {}: an error that does not name the file: {e}",
                    path.display()
                )),
                Ok(_) => {}
                Err(_) => failures.push(format!(
                    "mutant {m} of {} panicked on {bytes:?}",
                    path.display()
                )),
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

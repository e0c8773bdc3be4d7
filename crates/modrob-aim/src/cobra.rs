//! The CoBRA/Timor JSON formats: module databases and module assemblies.
//!
//! A module database (`modules.json`, Timor-python's `ModulesDB.from_json_file`) is
//! `{"modules": [...], "ignore_collisions": ...}`; each module has a `header`
//! (`ID`, `name`, `date`, `author`, `email`, `affiliation`, `cost`), `bodies`
//! (`ID`, `mass`, `r_com`, `inertia`, `connectors`, `visual`, `collision`) and
//! `joints` (`ID`, `type`, `parent`, `child`, `passive`, `poseParent`, `poseChild`,
//! `limits` {`positionLower`, `positionUpper`, `peakTorque`, `velocity`,
//! `acceleration`}, `gearRatio`, `motorInertia`, `frictionCoulomb`,
//! `frictionViscous`). Poses are 4 × 4 homogeneous matrices. Every number is checked
//! at the boundary; an error names the file, the JSON path and the module, body,
//! connector or joint; a field the reader does not know is kept as a warning
//! ([`ModuleDb::warnings`]). The format writes infinite limits as the bare tokens
//! `Infinity` and `-Infinity` (Python's `json`), which the reader accepts.
//!
//! An assembly (`ModuleAssembly.to_json_data()`) names its modules by ID in
//! `moduleOrder`, connects them by `moduleConnection` entries `[i, connector, j,
//! connector]`, names the base connector in `baseConnection` `[[i, connector, 0]]`
//! and places the base in the world by `basePose` (one 4 × 4 matrix in a list).

use crate::catalog::{JointKind, MAX_LENGTH};
use crate::module::{
    Body, Connector, Gender, Geometry, Inertia, JointLimits, Mating, Module, ModuleDb,
    ModuleHeader, ModuleJoint, Pose, Shape,
};
use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};
use serde_json::{Map, Value};
use std::collections::{HashMap, HashSet};
use std::fmt;
use std::path::Path;

/// The most modules a database may hold, and the most bodies, connectors, joints and
/// geometries of one module (the shipped databases have 16 modules of at most 3
/// bodies): caps that keep a generated or corrupted file from sizing work unbounded.
pub const MAX_MODULES: usize = 10_000;
/// The most bodies (and the most joints, connectors and geometries) in one module.
pub const MAX_PER_MODULE: usize = 256;
/// The most modules in one assembly.
pub const MAX_ASSEMBLY_MODULES: usize = 1_000;

/// How far a pose's rotation part may be from orthonormal (`‖RᵀR − I‖` entrywise) and
/// its last row from `[0, 0, 0, 1]`: the files print rotations to 16 digits.
pub const POSE_TOLERANCE: f64 = 1e-6;

/// A module database or assembly file that cannot be used: what is wrong and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct JsonError {
    /// The file as named by the caller.
    pub file: String,
    /// The JSON path, e.g. `modules[7].bodies[1].connectors[0].pose`.
    pub path: String,
    /// The module, body, connector or joint the path is in (`module `21`, joint
    /// `21_joint_1``), empty at the top level.
    pub context: String,
    /// What is wrong.
    pub problem: String,
}

impl fmt::Display for JsonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if !self.path.is_empty() {
            write!(f, ": {}", self.path)?;
        }
        if !self.context.is_empty() {
            write!(f, " ({})", self.context)?;
        }
        write!(f, ": {}", self.problem)
    }
}

/// Infinity tokens are replaced by these strings before the JSON parser sees the
/// text (a NUL cannot stand unescaped in a JSON string, so no file's own string is
/// ever mistaken for one).
const POS_INF: &str = "\u{0}Infinity";
const NEG_INF: &str = "\u{0}-Infinity";
const NAN: &str = "\u{0}NaN";

/// The text with Python's non-standard number tokens `Infinity`, `-Infinity` and
/// `NaN` outside strings replaced by sentinel strings the number reader knows.
fn standardise(src: &str) -> String {
    let mut out = String::with_capacity(src.len());
    let mut in_string = false;
    let mut escaped = false;
    let mut rest = src;
    while let Some(c) = rest.chars().next() {
        if in_string {
            out.push(c);
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_string = false;
            }
            rest = &rest[c.len_utf8()..];
            continue;
        }
        let token = [("-Infinity", NEG_INF), ("Infinity", POS_INF), ("NaN", NAN)]
            .into_iter()
            .find(|(t, _)| rest.starts_with(t));
        if let Some((t, sentinel)) = token {
            out.push('"');
            // the sentinel's NUL written as an escape: valid JSON, decoded back to NUL
            out.push_str(&sentinel.replace('\u{0}', "\\u0000"));
            out.push('"');
            rest = &rest[t.len()..];
            continue;
        }
        if c == '"' {
            in_string = true;
        }
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out
}

/// The walker's position: file, JSON path and the named things it is inside.
#[derive(Clone)]
struct At<'a> {
    file: &'a str,
    path: String,
    context: String,
}

impl<'a> At<'a> {
    fn err(&self, problem: impl Into<String>) -> JsonError {
        JsonError {
            file: self.file.to_string(),
            path: self.path.clone(),
            context: self.context.clone(),
            problem: problem.into(),
        }
    }

    fn key(&self, k: &str) -> At<'a> {
        let path = if self.path.is_empty() {
            k.to_string()
        } else {
            format!("{}.{k}", self.path)
        };
        At {
            path,
            ..self.clone()
        }
    }

    fn index(&self, i: usize) -> At<'a> {
        At {
            path: format!("{}[{i}]", self.path),
            ..self.clone()
        }
    }

    fn within(&self, what: &str, id: &str) -> At<'a> {
        let context = if self.context.is_empty() {
            format!("{what} `{id}`")
        } else {
            format!("{}, {what} `{id}`", self.context)
        };
        At {
            context,
            ..self.clone()
        }
    }
}

fn kind_of(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(s) if s.starts_with('\u{0}') => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "an object",
    }
}

/// An object's fields, with every field not in `known` recorded as a warning.
fn object<'v>(
    v: &'v Value,
    at: &At,
    known: &[&str],
    warnings: &mut Vec<String>,
) -> Result<&'v Map<String, Value>, JsonError> {
    let m = v
        .as_object()
        .ok_or_else(|| at.err(format!("expected an object, found {}", kind_of(v))))?;
    for k in m.keys() {
        if !known.contains(&k.as_str()) {
            let w = at.key(k);
            let ctx = if w.context.is_empty() {
                String::new()
            } else {
                format!(" ({})", w.context)
            };
            warnings.push(format!(
                "{}: {}{ctx}: unknown field, ignored (known here: {})",
                w.file,
                w.path,
                known.join(", ")
            ));
        }
    }
    Ok(m)
}

fn required<'v>(m: &'v Map<String, Value>, k: &str, at: &At) -> Result<&'v Value, JsonError> {
    m.get(k)
        .ok_or_else(|| at.err(format!("missing field `{k}`")))
}

fn string(v: &Value, at: &At) -> Result<String, JsonError> {
    match v {
        Value::String(s) if !s.starts_with('\u{0}') => Ok(s.clone()),
        // Timor casts IDs with str(): integer IDs are read as their decimal text
        Value::Number(n) if n.is_u64() || n.is_i64() => Ok(n.to_string()),
        _ => Err(at.err(format!("expected a string, found {}", kind_of(v)))),
    }
}

/// A list, or one item standing for a list of one (Timor's `possibly_nest_as_list`).
fn list<'v>(v: &'v Value, at: &At, cap: usize) -> Result<Vec<&'v Value>, JsonError> {
    let items: Vec<&Value> = match v {
        Value::Array(a) => a.iter().collect(),
        Value::Null => Vec::new(),
        other => vec![other],
    };
    if items.len() > cap {
        return Err(at.err(format!(
            "has {} entries; at most {cap} are read (see the caps in modrob_aim::cobra)",
            items.len()
        )));
    }
    Ok(items)
}

fn strings(v: &Value, at: &At) -> Result<Vec<String>, JsonError> {
    list(v, at, MAX_PER_MODULE)?
        .into_iter()
        .enumerate()
        .map(|(i, s)| string(s, &at.index(i)))
        .collect()
}

/// Any number, infinities included (NaN refused).
fn number(v: &Value, at: &At) -> Result<f64, JsonError> {
    match v {
        Value::Number(n) => n
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| at.err(format!("{n} is not representable as a finite number"))),
        Value::String(s) if s == POS_INF => Ok(f64::INFINITY),
        Value::String(s) if s == NEG_INF => Ok(f64::NEG_INFINITY),
        Value::String(s) if s == NAN => Err(at.err("NaN is not a number")),
        _ => Err(at.err(format!("expected a number, found {}", kind_of(v)))),
    }
}

fn finite(v: &Value, at: &At) -> Result<f64, JsonError> {
    let x = number(v, at)?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(at.err(format!("{x} is not finite")))
    }
}

/// A length: finite, `> 0`, at most [`MAX_LENGTH`].
fn length(v: &Value, at: &At) -> Result<f64, JsonError> {
    let x = finite(v, at)?;
    if x > 0.0 && x <= MAX_LENGTH {
        Ok(x)
    } else {
        Err(at.err(format!(
            "{x} is not a length: give a number > 0 and at most {MAX_LENGTH:e} (MAX_LENGTH)"
        )))
    }
}

/// A number `≥ 0` (infinite when `infinite_ok`).
fn non_negative(v: &Value, at: &At, infinite_ok: bool) -> Result<f64, JsonError> {
    let x = number(v, at)?;
    if x >= 0.0 && (infinite_ok || x.is_finite()) {
        Ok(x)
    } else {
        let inf = if infinite_ok { " (or Infinity)" } else { "" };
        Err(at.err(format!("{x} must be a number ≥ 0{inf}")))
    }
}

fn numbers(v: &Value, at: &At, n: usize) -> Result<Vec<f64>, JsonError> {
    let a = v.as_array().ok_or_else(|| {
        at.err(format!(
            "expected a list of {n} numbers, found {}",
            kind_of(v)
        ))
    })?;
    if a.len() != n {
        return Err(at.err(format!(
            "expected a list of {n} numbers, found {} entries",
            a.len()
        )));
    }
    a.iter()
        .enumerate()
        .map(|(i, x)| finite(x, &at.index(i)))
        .collect()
}

fn position(v: &Value, at: &At) -> Result<Vector3<f64>, JsonError> {
    let p = numbers(v, at, 3)?;
    if let Some(x) = p.iter().find(|x| x.abs() > MAX_LENGTH) {
        return Err(at.err(format!(
            "coordinate {x} is farther than {MAX_LENGTH:e} (MAX_LENGTH)"
        )));
    }
    Ok(Vector3::new(p[0], p[1], p[2]))
}

/// A 3 × 3 matrix written as three rows.
fn matrix3(v: &Value, at: &At) -> Result<Matrix3<f64>, JsonError> {
    let rows = v
        .as_array()
        .filter(|a| a.len() == 3)
        .ok_or_else(|| at.err("expected a 3 × 3 matrix: a list of three rows of three numbers"))?;
    let mut m = Matrix3::zeros();
    for (i, row) in rows.iter().enumerate() {
        let r = numbers(row, &at.index(i), 3)?;
        for j in 0..3 {
            m[(i, j)] = r[j];
        }
    }
    Ok(m)
}

/// A pose: a 4 × 4 homogeneous matrix whose rotation part is orthonormal with
/// determinant 1 and whose last row is `[0, 0, 0, 1]`, within [`POSE_TOLERANCE`]. The
/// rotation is kept as written (not re-orthonormalised), as Timor multiplies it.
fn pose(v: &Value, at: &At) -> Result<Pose, JsonError> {
    let rows = v.as_array().filter(|a| a.len() == 4).ok_or_else(|| {
        at.err("expected a pose: a 4 × 4 homogeneous matrix, four rows of four numbers")
    })?;
    let mut m = [[0.0; 4]; 4];
    for (i, row) in rows.iter().enumerate() {
        let r = numbers(row, &at.index(i), 4)?;
        m[i].copy_from_slice(&r);
    }
    let last = [0.0, 0.0, 0.0, 1.0];
    if m[3]
        .iter()
        .zip(last)
        .any(|(a, b)| (a - b).abs() > POSE_TOLERANCE)
    {
        return Err(at.err(format!(
            "the last row is {:?}; a homogeneous pose has [0, 0, 0, 1]",
            m[3]
        )));
    }
    let r = Matrix3::from_fn(|i, j| m[i][j]);
    let gram = r.transpose() * r - Matrix3::identity();
    if gram.iter().any(|x| x.abs() > POSE_TOLERANCE) || r.determinant() < 0.0 {
        return Err(at.err(format!(
            "the rotation part is not a proper rotation (orthonormal with determinant 1, within {POSE_TOLERANCE:e})"
        )));
    }
    let t = Vector3::new(m[0][3], m[1][3], m[2][3]);
    if let Some(x) = t.iter().find(|x| x.abs() > MAX_LENGTH) {
        return Err(at.err(format!(
            "translation {x} is farther than {MAX_LENGTH:e} (MAX_LENGTH)"
        )));
    }
    Ok(Pose::from_parts(
        Translation3::from(t),
        Rotation3::from_matrix_unchecked(r),
    ))
}

/// Whether a catalog file is a JSON module database rather than a TOML catalog: by
/// its extension, else by its first character (a TOML catalog cannot start with `{`).
pub fn is_module_db(path: &Path, src: &str) -> bool {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("json") => true,
        Some(e) if e.eq_ignore_ascii_case("toml") => false,
        _ => src.trim_start().starts_with('{'),
    }
}

/// The rows of a pose as the format writes them.
pub fn pose_rows(g: &Pose) -> [[f64; 4]; 4] {
    let r = g.rotation.matrix();
    let t = g.translation.vector;
    let mut m = [[0.0; 4]; 4];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = r[(i, j)];
        }
        m[i][3] = t[i];
    }
    m[3][3] = 1.0;
    m
}

fn pose_json(g: &Pose) -> Value {
    Value::from(
        pose_rows(g)
            .iter()
            .map(|r| Value::from(r.to_vec()))
            .collect::<Vec<_>>(),
    )
}

impl ModuleDb {
    /// Reads a module database from its JSON text. `file` names it in messages and
    /// mesh paths are resolved against its directory; the database's name is that
    /// directory's name (as Timor names a database).
    pub fn from_json_str(src: &str, file: &str) -> Result<ModuleDb, JsonError> {
        let top = At {
            file,
            path: String::new(),
            context: String::new(),
        };
        let v: Value = serde_json::from_str(&standardise(src))
            .map_err(|e| top.err(format!("not JSON: {e}")))?;
        let mut warnings = Vec::new();
        let m = object(&v, &top, &["modules", "ignore_collisions"], &mut warnings)?;
        let dir = Path::new(file).parent().unwrap_or(Path::new(""));
        let name = dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let ignore_collisions = match m.get("ignore_collisions") {
            None => None,
            Some(v) => {
                let at = top.key("ignore_collisions");
                let s = string(v, &at)?;
                if !["rigid", "via_joint", "rigid_via_joint"].contains(&s.as_str()) {
                    return Err(at.err(format!("`{s}`: give rigid, via_joint or rigid_via_joint")));
                }
                Some(s)
            }
        };
        let at = top.key("modules");
        let items = list(required(m, "modules", &top)?, &at, MAX_MODULES)?;
        let mut modules = Vec::with_capacity(items.len());
        let mut ids = HashSet::new();
        let mut body_ids: HashMap<String, String> = HashMap::new();
        for (i, item) in items.into_iter().enumerate() {
            let module = read_module(item, &at.index(i), dir, &mut warnings)?;
            let here = at.index(i).within("module", &module.header.id);
            if !ids.insert(module.header.id.clone()) {
                return Err(here
                    .key("header.ID")
                    .err(format!("module ID `{}` is used twice", module.header.id)));
            }
            // Timor keys bodies by ID across the database
            for b in &module.bodies {
                if let Some(other) = body_ids.insert(b.id.clone(), module.header.id.clone()) {
                    return Err(here.key("bodies").err(format!(
                        "body ID `{}` is also used in module `{other}`; body IDs are unique in a database",
                        b.id
                    )));
                }
            }
            modules.push(module);
        }
        Ok(ModuleDb {
            name,
            ignore_collisions,
            modules,
            warnings,
        })
    }

    /// Reads a module database file (at most [`crate::catalog::MAX_CATALOG_BYTES`]).
    pub fn from_file(path: &Path) -> Result<ModuleDb, JsonError> {
        let name = path.display().to_string();
        let src = crate::catalog::read_capped(path).map_err(|problem| JsonError {
            file: name.clone(),
            path: String::new(),
            context: String::new(),
            problem,
        })?;
        Self::from_json_str(&src, &name)
    }

    /// The database as JSON in the format it was read from (mesh paths as written).
    pub fn to_json(&self) -> Value {
        let mut top = Map::new();
        if let Some(s) = &self.ignore_collisions {
            top.insert("ignore_collisions".into(), Value::from(s.clone()));
        }
        top.insert(
            "modules".into(),
            Value::from(self.modules.iter().map(module_json).collect::<Vec<_>>()),
        );
        Value::Object(top)
    }
}

fn read_module(
    v: &Value,
    at: &At,
    dir: &Path,
    warnings: &mut Vec<String>,
) -> Result<Module, JsonError> {
    let m = object(v, at, &["header", "bodies", "joints"], warnings)?;
    let hat = at.key("header");
    let h = object(
        required(m, "header", at)?,
        &hat,
        &[
            "ID",
            "name",
            "date",
            "author",
            "email",
            "affiliation",
            "cost",
        ],
        warnings,
    )?;
    let id = string(required(h, "ID", &hat)?, &hat.key("ID"))?;
    let at = at.within("module", &id);
    let hat = hat.within("module", &id);
    let text = |k: &str| -> Result<String, JsonError> {
        h.get(k)
            .map_or(Ok(String::new()), |v| string(v, &hat.key(k)))
    };
    let texts = |k: &str| -> Result<Vec<String>, JsonError> {
        h.get(k).map_or(Ok(Vec::new()), |v| strings(v, &hat.key(k)))
    };
    let header = ModuleHeader {
        name: text("name")?,
        date: text("date")?,
        author: texts("author")?,
        email: texts("email")?,
        affiliation: texts("affiliation")?,
        cost: h
            .get("cost")
            .map_or(Ok(0.0), |v| finite(v, &hat.key("cost")))?,
        id,
    };
    let bat = at.key("bodies");
    let body_items = match m.get("bodies") {
        Some(v) => list(v, &bat, MAX_PER_MODULE)?,
        None => Vec::new(),
    };
    let mut bodies = Vec::with_capacity(body_items.len());
    let mut connector_ids = HashSet::new();
    let mut seen_bodies = HashSet::new();
    for (i, b) in body_items.into_iter().enumerate() {
        let body = read_body(b, &bat.index(i), dir, warnings)?;
        let bat_i = bat.index(i).within("body", &body.id);
        if !seen_bodies.insert(body.id.clone()) {
            return Err(bat_i.err(format!("body ID `{}` is used twice", body.id)));
        }
        for (c, con) in body.connectors.iter().enumerate() {
            if !connector_ids.insert(con.id.clone()) {
                return Err(bat_i.key("connectors").index(c).err(format!(
                    "connector ID `{}` is used twice in the module",
                    con.id
                )));
            }
        }
        bodies.push(body);
    }
    if bodies.is_empty() {
        return Err(at.err("has no bodies"));
    }
    let jat = at.key("joints");
    let joint_items = match m.get("joints") {
        Some(v) => list(v, &jat, MAX_PER_MODULE)?,
        None => Vec::new(),
    };
    let mut joints = Vec::with_capacity(joint_items.len());
    let mut joint_ids = HashSet::new();
    for (i, j) in joint_items.into_iter().enumerate() {
        let joint = read_joint(j, &jat.index(i), &bodies, warnings)?;
        if !joint_ids.insert(joint.id.clone()) {
            return Err(jat
                .index(i)
                .err(format!("joint ID `{}` is used twice", joint.id)));
        }
        joints.push(joint);
    }
    let module = Module {
        header,
        bodies,
        joints,
    };
    // every body must be reached from the first through joints: one rigid or
    // articulated piece, as an assembly's kinematic tree needs
    if let Some(b) = module.zero_poses().iter().position(Option::is_none) {
        return Err(at.err(format!(
            "body `{}` is not joined to body `{}` by any chain of joints",
            module.bodies[b].id, module.bodies[0].id
        )));
    }
    // a joint closing a loop inside a module is not a tree
    if module.joints.len() + 1 != module.bodies.len() {
        return Err(at.err(format!(
            "has {} bodies and {} joints; the joints of a module must join its bodies as a tree (one fewer joint than bodies)",
            module.bodies.len(),
            module.joints.len()
        )));
    }
    Ok(module)
}

fn read_body(
    v: &Value,
    at: &At,
    dir: &Path,
    warnings: &mut Vec<String>,
) -> Result<Body, JsonError> {
    let m = object(
        v,
        at,
        &[
            "ID",
            "mass",
            "r_com",
            "inertia",
            "connectors",
            "visual",
            "collision",
        ],
        warnings,
    )?;
    let id = string(required(m, "ID", at)?, &at.key("ID"))?;
    let at = at.within("body", &id);
    let mass = non_negative(required(m, "mass", &at)?, &at.key("mass"), false)?;
    let com = position(required(m, "r_com", &at)?, &at.key("r_com"))?;
    let inertia = matrix3(required(m, "inertia", &at)?, &at.key("inertia"))?;
    let iat = at.key("inertia");
    if let Some(problem) = Inertia::tensor_problem(&inertia) {
        return Err(iat.err(problem));
    }
    let cat = at.key("connectors");
    let mut connectors = Vec::new();
    if let Some(c) = m.get("connectors") {
        for (i, c) in list(c, &cat, MAX_PER_MODULE)?.into_iter().enumerate() {
            connectors.push(read_connector(c, &cat.index(i), warnings)?);
        }
    }
    let geometry = |key: &str, warnings: &mut Vec<String>| -> Result<Vec<Geometry>, JsonError> {
        let gat = at.key(key);
        let mut out = Vec::new();
        if let Some(g) = m.get(key) {
            for (i, g) in list(g, &gat, MAX_PER_MODULE)?.into_iter().enumerate() {
                if let Some(g) = read_geometry(g, &gat.index(i), dir, warnings)? {
                    out.push(g);
                }
            }
        }
        Ok(out)
    };
    let visual = geometry("visual", warnings)?;
    let collision = geometry("collision", warnings)?;
    Ok(Body {
        id,
        inertia: Inertia { mass, com, inertia },
        visual,
        collision,
        connectors,
    })
}

fn read_connector(v: &Value, at: &At, warnings: &mut Vec<String>) -> Result<Connector, JsonError> {
    let m = object(v, at, &["ID", "pose", "gender", "type", "size"], warnings)?;
    let id = string(required(m, "ID", at)?, &at.key("ID"))?;
    let at = at.within("connector", &id);
    let pose = match m.get("pose") {
        Some(p) => pose(p, &at.key("pose"))?,
        None => Pose::identity(),
    };
    let gender = match m.get("gender") {
        None => Gender::Hermaphroditic,
        Some(g) => {
            let gat = at.key("gender");
            let s = string(g, &gat)?;
            Gender::parse(&s).ok_or_else(|| {
                gat.err(format!(
                    "`{s}`: give f, m or h (female, male, hermaphroditic)"
                ))
            })?
        }
    };
    let kind = m
        .get("type")
        .map_or(Ok(String::new()), |t| string(t, &at.key("type")))?;
    let size = match m.get("size") {
        None | Some(Value::Null) => Vec::new(),
        Some(Value::Array(a)) => {
            let sat = at.key("size");
            if a.len() > 16 {
                return Err(sat.err("a connector size has at most 16 numbers"));
            }
            a.iter()
                .enumerate()
                .map(|(i, x)| finite(x, &sat.index(i)))
                .collect::<Result<_, _>>()?
        }
        Some(x) => vec![finite(x, &at.key("size"))?],
    };
    Ok(Connector {
        id,
        pose,
        mating: Mating { gender, kind, size },
        turns: 1,
    })
}

fn read_geometry(
    v: &Value,
    at: &At,
    dir: &Path,
    warnings: &mut Vec<String>,
) -> Result<Option<Geometry>, JsonError> {
    let m = object(v, at, &["type", "parameters", "pose"], warnings)?;
    let tat = at.key("type");
    let kind = string(required(m, "type", at)?, &tat)?;
    let pat = at.key("parameters");
    let empty = Value::Object(Map::new());
    let params = m.get("parameters").unwrap_or(&empty);
    let known: &[&str] = match kind.as_str() {
        "box" => &["x", "y", "z"],
        "cylinder" => &["r", "z", "radius", "length"],
        "sphere" => &["r"],
        "mesh" => &["file", "scale"],
        "empty" => &[],
        other => {
            return Err(tat.err(format!(
                "geometry type `{other}`: give box, cylinder, sphere, mesh or empty"
            )))
        }
    };
    let p = object(params, &pat, known, warnings)?;
    let pose = match m.get("pose") {
        Some(g) => pose(g, &at.key("pose"))?,
        None => Pose::identity(),
    };
    let get = |k: &str| -> Result<f64, JsonError> { length(required(p, k, &pat)?, &pat.key(k)) };
    let either = |a: &str, b: &str| -> Result<f64, JsonError> {
        if p.contains_key(a) {
            get(a)
        } else if p.contains_key(b) {
            get(b)
        } else {
            Err(pat.err(format!("missing field `{a}`")))
        }
    };
    let shape = match kind.as_str() {
        "box" => Shape::Box {
            size: Vector3::new(get("x")?, get("y")?, get("z")?),
        },
        "cylinder" => Shape::Cylinder {
            radius: either("r", "radius")?,
            length: either("z", "length")?,
        },
        "sphere" => Shape::Sphere { radius: get("r")? },
        "mesh" => {
            let fat = pat.key("file");
            let file = string(required(p, "file", &pat)?, &fat)?;
            if file.is_empty() {
                return Err(fat.err("the mesh file name is empty"));
            }
            let scale = match p.get("scale") {
                None => Vector3::repeat(1.0),
                Some(Value::Array(_)) => {
                    let s = numbers(&p["scale"], &pat.key("scale"), 3)?;
                    Vector3::new(s[0], s[1], s[2])
                }
                Some(s) => Vector3::repeat(finite(s, &pat.key("scale"))?),
            };
            if scale.iter().any(|&s| s <= 0.0 || s > MAX_LENGTH) {
                return Err(pat.key("scale").err(format!(
                    "scale {:?}: give factors > 0 and at most {MAX_LENGTH:e}",
                    scale.as_slice()
                )));
            }
            let resolved = dir.join(&file);
            if !resolved.is_file() {
                warnings.push(format!(
                    "{}: {}{}: mesh file `{}` not found",
                    fat.file,
                    fat.path,
                    if fat.context.is_empty() {
                        String::new()
                    } else {
                        format!(" ({})", fat.context)
                    },
                    resolved.display()
                ));
            }
            Shape::Mesh {
                file,
                resolved,
                scale,
            }
        }
        _ => return Ok(None),
    };
    Ok(Some(Geometry { shape, pose }))
}

fn read_joint(
    v: &Value,
    at: &At,
    bodies: &[Body],
    warnings: &mut Vec<String>,
) -> Result<ModuleJoint, JsonError> {
    let m = object(
        v,
        at,
        &[
            "ID",
            "type",
            "parent",
            "child",
            "passive",
            "poseParent",
            "poseChild",
            "limits",
            "gearRatio",
            "motorInertia",
            "frictionCoulomb",
            "frictionViscous",
        ],
        warnings,
    )?;
    let id = string(required(m, "ID", at)?, &at.key("ID"))?;
    let at = at.within("joint", &id);
    let tat = at.key("type");
    let type_name = string(required(m, "type", &at)?, &tat)?;
    let (kind, continuous) = match type_name.as_str() {
        "revolute" | "revolute_active" => (JointKind::Revolute, false),
        "continuous" => (JointKind::Revolute, true),
        "prismatic" | "prismatic_active" => (JointKind::Prismatic, false),
        other => {
            return Err(tat.err(format!(
                "joint type `{other}`: give revolute, continuous or prismatic (fixed and passive joints are not supported)"
            )))
        }
    };
    let passive = match m.get("passive") {
        None => false,
        Some(Value::Bool(b)) => *b,
        Some(Value::String(s)) if s == "true" || s == "True" => true,
        Some(Value::String(s)) if s == "false" || s == "False" => false,
        Some(x) => {
            return Err(at
                .key("passive")
                .err(format!("expected true or false, found {}", kind_of(x))))
        }
    };
    if passive {
        return Err(at.key("passive").err("passive joints are not supported"));
    }
    let body = |k: &str| -> Result<usize, JsonError> {
        let bat = at.key(k);
        let b = string(required(m, k, &at)?, &bat)?;
        bodies.iter().position(|x| x.id == b).ok_or_else(|| {
            bat.err(format!(
                "no body `{b}` in the module (it has {})",
                bodies
                    .iter()
                    .map(|x| x.id.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })
    };
    let parent = body("parent")?;
    let child = body("child")?;
    if parent == child {
        return Err(at
            .key("child")
            .err("the parent and child body are the same"));
    }
    let pose_of = |k: &str| -> Result<Pose, JsonError> {
        m.get(k)
            .map_or(Ok(Pose::identity()), |p| pose(p, &at.key(k)))
    };
    let mut limits = JointLimits::none();
    if let Some(l) = m.get("limits") {
        let lat = at.key("limits");
        let l = object(
            l,
            &lat,
            &[
                "positionLower",
                "positionUpper",
                "lower",
                "upper",
                "peakTorque",
                "velocity",
                "acceleration",
            ],
            warnings,
        )?;
        for (keys, slot) in [
            (["positionLower", "lower"], &mut limits.lower),
            (["positionUpper", "upper"], &mut limits.upper),
        ] {
            if let Some((k, v)) = keys.iter().find_map(|k| l.get(*k).map(|v| (*k, v))) {
                *slot = number(v, &lat.key(k))?;
            }
        }
        for (k, slot) in [
            ("peakTorque", &mut limits.torque),
            ("velocity", &mut limits.velocity),
            ("acceleration", &mut limits.acceleration),
        ] {
            if let Some(v) = l.get(k) {
                *slot = non_negative(v, &lat.key(k), true)?;
            }
        }
        if limits.lower > limits.upper {
            return Err(lat.err(format!(
                "positionLower {} is above positionUpper {}",
                limits.lower, limits.upper
            )));
        }
        if continuous && (limits.lower.is_finite() || limits.upper.is_finite()) {
            return Err(lat.err("a continuous joint has no position limits"));
        }
    }
    let scalar = |k: &str, default: f64, positive: bool| -> Result<f64, JsonError> {
        match m.get(k) {
            None => Ok(default),
            Some(v) => {
                let kat = at.key(k);
                let x = non_negative(v, &kat, false)?;
                if positive && x == 0.0 {
                    return Err(kat.err("must be > 0"));
                }
                Ok(x)
            }
        }
    };
    Ok(ModuleJoint {
        kind,
        parent,
        child,
        pose_parent: pose_of("poseParent")?,
        pose_child: pose_of("poseChild")?,
        limits,
        gear_ratio: scalar("gearRatio", 1.0, true)?,
        motor_inertia: scalar("motorInertia", 0.0, false)?,
        friction_coulomb: scalar("frictionCoulomb", 0.0, false)?,
        friction_viscous: scalar("frictionViscous", 0.0, false)?,
        passive,
        pitch: None,
        id,
    })
}

fn number_json(x: f64) -> Value {
    // JSON has no infinity; the format writes the bare token, which callers print
    // through `to_json_text`
    if x.is_finite() {
        Value::from(x)
    } else if x > 0.0 {
        Value::from(POS_INF)
    } else {
        Value::from(NEG_INF)
    }
}

/// JSON text of a value written by this module, with infinities as the format's bare
/// `Infinity` / `-Infinity` tokens.
pub fn to_json_text(v: &Value) -> String {
    let s = serde_json::to_string(v).unwrap_or_default();
    s.replace("\"\\u0000-Infinity\"", "-Infinity")
        .replace("\"\\u0000Infinity\"", "Infinity")
}

fn geometry_json(g: &Geometry) -> Value {
    let (kind, params) = match &g.shape {
        Shape::Box { size } => (
            "box",
            serde_json::json!({"x": size.x, "y": size.y, "z": size.z}),
        ),
        Shape::Cylinder { radius, length } => {
            ("cylinder", serde_json::json!({"r": radius, "z": length}))
        }
        Shape::Sphere { radius } => ("sphere", serde_json::json!({"r": radius})),
        Shape::Mesh { file, scale, .. } => (
            "mesh",
            serde_json::json!({"file": file, "scale": scale.as_slice()}),
        ),
    };
    serde_json::json!({"type": kind, "parameters": params, "pose": pose_json(&g.pose)})
}

fn module_json(m: &Module) -> Value {
    let h = &m.header;
    let bodies: Vec<Value> = m
        .bodies
        .iter()
        .map(|b| {
            let i = &b.inertia.inertia;
            let mut o = serde_json::json!({
                "ID": b.id,
                "mass": b.inertia.mass,
                "inertia": (0..3).map(|r| (0..3).map(|c| i[(r, c)]).collect::<Vec<_>>()).collect::<Vec<_>>(),
                "r_com": b.inertia.com.as_slice(),
                "connectors": b.connectors.iter().map(|c| serde_json::json!({
                    "ID": c.id,
                    "pose": pose_json(&c.pose),
                    "gender": c.mating.gender.as_str(),
                    "type": c.mating.kind,
                    "size": c.mating.size,
                })).collect::<Vec<_>>(),
            });
            if !b.visual.is_empty() {
                o["visual"] = b.visual.iter().map(geometry_json).collect();
            }
            if !b.collision.is_empty() {
                o["collision"] = b.collision.iter().map(geometry_json).collect();
            }
            o
        })
        .collect();
    let joints: Vec<Value> = m
        .joints
        .iter()
        .map(|j| {
            serde_json::json!({
                "ID": j.id,
                "parent": m.bodies[j.parent].id,
                "child": m.bodies[j.child].id,
                "type": match j.kind { JointKind::Prismatic => "prismatic", _ => "revolute" },
                "passive": j.passive,
                "poseParent": pose_json(&j.pose_parent),
                "poseChild": pose_json(&j.pose_child),
                "limits": {
                    "positionLower": number_json(j.limits.lower),
                    "positionUpper": number_json(j.limits.upper),
                    "peakTorque": number_json(j.limits.torque),
                    "velocity": number_json(j.limits.velocity),
                    "acceleration": number_json(j.limits.acceleration),
                },
                "gearRatio": j.gear_ratio,
                "motorInertia": j.motor_inertia,
                "frictionCoulomb": j.friction_coulomb,
                "frictionViscous": j.friction_viscous,
            })
        })
        .collect();
    serde_json::json!({
        "header": {
            "ID": h.id, "name": h.name, "date": h.date, "author": h.author,
            "email": h.email, "affiliation": h.affiliation, "cost": h.cost,
        },
        "bodies": bodies,
        "joints": joints,
    })
}

/// One connection of an assembly: connector `connector_a` of module instance
/// `module_a` mates connector `connector_b` of instance `module_b` (indices into
/// [`Assembly::modules`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Connection {
    /// The first module instance.
    pub module_a: usize,
    /// Its connector's ID.
    pub connector_a: String,
    /// The second module instance.
    pub module_b: usize,
    /// Its connector's ID.
    pub connector_b: String,
}

/// A module assembly as the CoBRA format writes it.
#[derive(Clone, Debug, PartialEq)]
pub struct Assembly {
    /// The database's name (`moduleSet`).
    pub module_set: String,
    /// The module IDs of the instances, in order (`moduleOrder`); an ID may repeat.
    pub modules: Vec<String>,
    /// How the instances are connected (`moduleConnection`).
    pub connections: Vec<Connection>,
    /// The base connector: instance index and connector ID (`baseConnection`).
    pub base: (usize, String),
    /// The placement of the base in the world (`basePose`).
    pub base_pose: Pose,
}

impl Assembly {
    /// Reads an assembly from its JSON text and checks it against `db`: every module
    /// ID exists, every connector exists on its instance and is used once, connected
    /// connectors mate, the base connector is free, and the connections join every
    /// instance to the base as a tree.
    pub fn from_json_str(src: &str, file: &str, db: &ModuleDb) -> Result<Assembly, JsonError> {
        let top = At {
            file,
            path: String::new(),
            context: String::new(),
        };
        let v: Value = serde_json::from_str(&standardise(src))
            .map_err(|e| top.err(format!("not JSON: {e}")))?;
        let mut warnings = Vec::new();
        let m = object(
            &v,
            &top,
            &[
                "moduleSet",
                "moduleOrder",
                "moduleConnection",
                "baseConnection",
                "basePose",
            ],
            &mut warnings,
        )?;
        let module_set = m
            .get("moduleSet")
            .map_or(Ok(String::new()), |s| string(s, &top.key("moduleSet")))?;
        let oat = top.key("moduleOrder");
        let order = list(
            required(m, "moduleOrder", &top)?,
            &oat,
            MAX_ASSEMBLY_MODULES,
        )?;
        let mut modules = Vec::with_capacity(order.len());
        for (i, o) in order.into_iter().enumerate() {
            let id = string(o, &oat.index(i))?;
            if db.module(&id).is_none() {
                return Err(oat.index(i).err(format!(
                    "no module `{id}` in the database{}",
                    if db.name.is_empty() {
                        String::new()
                    } else {
                        format!(" `{}`", db.name)
                    }
                )));
            }
            modules.push(id);
        }
        if modules.is_empty() {
            return Err(oat.err("the assembly has no modules"));
        }
        let index = |v: &Value, at: &At| -> Result<usize, JsonError> {
            let i = v
                .as_u64()
                .ok_or_else(|| at.err(format!("expected a module index, found {}", kind_of(v))))?
                as usize;
            if i >= modules.len() {
                return Err(at.err(format!(
                    "module index {i}: the assembly has modules 0 to {}",
                    modules.len() - 1
                )));
            }
            Ok(i)
        };
        let connector = |i: usize, v: &Value, at: &At| -> Result<String, JsonError> {
            let c = string(v, at)?;
            let module = db.module(&modules[i]).expect("checked above");
            if module.connector(&c).is_none() {
                return Err(at.err(format!(
                    "module {i} (`{}`) has no connector `{c}`",
                    modules[i]
                )));
            }
            Ok(c)
        };
        let cat = top.key("moduleConnection");
        let mut connections = Vec::new();
        let mut used: HashSet<(usize, String)> = HashSet::new();
        if let Some(cs) = m.get("moduleConnection") {
            for (k, c) in list(cs, &cat, MAX_ASSEMBLY_MODULES * MAX_PER_MODULE)?
                .into_iter()
                .enumerate()
            {
                let at = cat.index(k);
                let a = c
                    .as_array()
                    .filter(|a| a.len() == 4)
                    .ok_or_else(|| at.err("expected [module, connector, module, connector]"))?;
                let ma = index(&a[0], &at.index(0))?;
                let ca = connector(ma, &a[1], &at.index(1))?;
                let mb = index(&a[2], &at.index(2))?;
                let cb = connector(mb, &a[3], &at.index(3))?;
                for end in [(ma, ca.clone()), (mb, cb.clone())] {
                    if !used.insert(end.clone()) {
                        return Err(at.err(format!(
                            "connector `{}` of module {} is connected twice",
                            end.1, end.0
                        )));
                    }
                }
                let mating = |i: usize, c: &str| {
                    db.module(&modules[i])
                        .and_then(|m| m.connector(c))
                        .map(|(_, c)| c.mating.clone())
                };
                let (x, y) = (mating(ma, &ca), mating(mb, &cb));
                if let (Some(x), Some(y)) = (&x, &y) {
                    if !x.mates(y) {
                        return Err(at.err(format!(
                            "connectors `{ca}` ({}, `{}`, size {:?}) and `{cb}` ({}, `{}`, size {:?}) do not mate: types and sizes must be equal and genders connect",
                            x.gender.as_str(), x.kind, x.size, y.gender.as_str(), y.kind, y.size
                        )));
                    }
                }
                connections.push(Connection {
                    module_a: ma,
                    connector_a: ca,
                    module_b: mb,
                    connector_b: cb,
                });
            }
        }
        let bat = top.key("baseConnection");
        let base = match m.get("baseConnection") {
            None => None,
            Some(b) => {
                let items = list(b, &bat, 16)?;
                match items.len() {
                    0 => None,
                    1 => {
                        let at = bat.index(0);
                        let a = items[0]
                            .as_array()
                            .filter(|a| a.len() == 2 || a.len() == 3)
                            .ok_or_else(|| at.err("expected [module, connector, 0]"))?;
                        let i = index(&a[0], &at.index(0))?;
                        let c = connector(i, &a[1], &at.index(1))?;
                        Some((i, c))
                    }
                    n => return Err(bat.err(format!("{n} base connections; an assembly has one"))),
                }
            }
        };
        let base = match base {
            Some(b) => b,
            None => {
                // Timor: the one free connector of type `base`
                let free: Vec<(usize, String)> = modules
                    .iter()
                    .enumerate()
                    .flat_map(|(i, id)| {
                        db.module(id)
                            .into_iter()
                            .flat_map(|m| m.connectors())
                            .filter(|(_, c)| c.mating.kind == "base")
                            .map(move |(_, c)| (i, c.id.clone()))
                    })
                    .filter(|e| !used.contains(e))
                    .collect();
                match free.as_slice() {
                    [one] => one.clone(),
                    _ => {
                        return Err(bat.err(format!(
                        "no base connection given and {} free connectors of type `base`; name one",
                        free.len()
                    )))
                    }
                }
            }
        };
        if used.contains(&base) {
            return Err(bat.err(format!(
                "the base connector `{}` of module {} is also connected to a module",
                base.1, base.0
            )));
        }
        let base_pose = match m.get("basePose") {
            None => Pose::identity(),
            Some(p) => {
                let pat = top.key("basePose");
                let items = list(p, &pat, 16)?;
                // a list of one pose, or (as some writers do) the bare 4 × 4 matrix
                let bare = items.len() == 4
                    && items.iter().all(|r| {
                        r.as_array()
                            .is_some_and(|r| r.iter().all(|x| !x.is_array()))
                    });
                if bare {
                    pose(p, &pat)?
                } else if items.len() == 1 {
                    pose(items[0], &pat.index(0))?
                } else {
                    return Err(pat.err("expected a list of one 4 × 4 pose"));
                }
            }
        };
        let assembly = Assembly {
            module_set,
            modules,
            connections,
            base,
            base_pose,
        };
        if let Some(problem) = assembly.tree_problem() {
            return Err(cat.err(problem));
        }
        Ok(assembly)
    }

    /// Why the connections do not join every instance into one tree, if they do not.
    fn tree_problem(&self) -> Option<String> {
        let n = self.modules.len();
        let mut parent: Vec<usize> = (0..n).collect();
        fn find(p: &mut [usize], mut x: usize) -> usize {
            while p[x] != x {
                p[x] = p[p[x]];
                x = p[x];
            }
            x
        }
        for c in &self.connections {
            let (a, b) = (find(&mut parent, c.module_a), find(&mut parent, c.module_b));
            if a == b {
                return Some(format!(
                    "the connection of modules {} and {} closes a loop; an assembly is a tree",
                    c.module_a, c.module_b
                ));
            }
            parent[a] = b;
        }
        let root = find(&mut parent, 0);
        (1..n).find(|&i| find(&mut parent, i) != root).map(|i| {
            format!(
                "module {i} (`{}`) is not connected to module 0",
                self.modules[i]
            )
        })
    }

    /// The assembly as the format's JSON.
    pub fn to_json(&self) -> Value {
        serde_json::json!({
            "moduleSet": self.module_set,
            "moduleOrder": self.modules,
            "moduleConnection": self.connections.iter().map(|c| serde_json::json!([c.module_a, c.connector_a, c.module_b, c.connector_b])).collect::<Vec<_>>(),
            "baseConnection": [[self.base.0, self.base.1, 0]],
            "basePose": [pose_json(&self.base_pose)],
        })
    }

    /// A serial assembly of the modules `ids` of `db`, each attached to the one free
    /// connector of the previous that one of its connectors mates (Timor's
    /// `from_serial_modules`); the first module's `base` connector is the base.
    /// Errors when a step has no unique way to attach.
    pub fn serial(db: &ModuleDb, ids: &[&str]) -> Result<Assembly, String> {
        let module = |id: &str| db.module(id).ok_or_else(|| format!("no module `{id}`"));
        let first = module(ids.first().ok_or("no modules")?)?;
        let base = first
            .connectors()
            .find(|(_, c)| c.mating.kind == "base")
            .map(|(_, c)| c.id.clone())
            .ok_or_else(|| format!("module `{}` has no base connector", first.id()))?;
        let mut used: HashSet<(usize, String)> = HashSet::new();
        used.insert((0, base.clone()));
        let mut connections = Vec::new();
        for (i, id) in ids.iter().enumerate().skip(1) {
            let new = module(id)?;
            let mut options = Vec::new();
            for (j, prev_id) in ids[..i].iter().enumerate() {
                for (_, pc) in module(prev_id)?.connectors() {
                    if used.contains(&(j, pc.id.clone())) {
                        continue;
                    }
                    for (_, nc) in new.connectors() {
                        if nc.mating.mates(&pc.mating) {
                            options.push((j, pc.id.clone(), nc.id.clone()));
                        }
                    }
                }
            }
            match options.as_slice() {
                [(j, pc, nc)] if *j == i - 1 => {
                    used.insert((*j, pc.clone()));
                    used.insert((i, nc.clone()));
                    connections.push(Connection {
                        module_a: i,
                        connector_a: nc.clone(),
                        module_b: *j,
                        connector_b: pc.clone(),
                    });
                }
                [_] => return Err(format!("module {i} (`{id}`) attaches to an earlier module than the one before it: not a chain")),
                _ => {
                    return Err(format!(
                        "there is no unique way to attach module {i} (`{id}`): {} ways",
                        options.len()
                    ))
                }
            }
        }
        Ok(Assembly {
            module_set: db.name.clone(),
            modules: ids.iter().map(|s| s.to_string()).collect(),
            connections,
            base: (0, base),
            base_pose: Pose::identity(),
        })
    }
}

/// The type name of a row of an assembly's AIM: `M{module ID}.{body ID}`.
fn body_type_name(module: &str, body: &str) -> String {
    format!("M{module}.{body}")
}

/// The column type of a rigid connection (connector to connector) in an assembly's
/// AIM.
pub const RIGID_JOINT: &str = "F";

impl Assembly {
    /// The AIM of the assembly's bodies (Defs. 4.4, 4.5): one row per body of every
    /// module instance, in `moduleOrder` and each module's body order, typed
    /// `M{module}.{body}`; a body's ports are its connectors (1, 2, … in order) and
    /// then one port per module joint it is an end of (in joint order). Columns are
    /// the module joints (`R` or `P`), by instance, then the connections (`F`, rigid),
    /// in `moduleConnection` order. [`Assembly::from_aim`] reads it back.
    pub fn to_aim(&self, db: &ModuleDb) -> Result<crate::Aim, String> {
        use crate::aim::End;
        let mut rows: Vec<String> = Vec::new();
        let mut first_row = Vec::with_capacity(self.modules.len());
        for id in &self.modules {
            let m = db.module(id).ok_or_else(|| format!("no module `{id}`"))?;
            first_row.push(rows.len());
            for b in &m.bodies {
                rows.push(body_type_name(id, &b.id));
            }
        }
        let joint_port = |m: &Module, body: usize, joint: usize| -> usize {
            let before = m.joints[..joint]
                .iter()
                .filter(|j| j.parent == body || j.child == body)
                .count();
            m.bodies[body].connectors.len() + before
        };
        let mut types: Vec<String> = Vec::new();
        let mut ends: Vec<[End; 2]> = Vec::new();
        for (i, id) in self.modules.iter().enumerate() {
            let m = db.module(id).expect("checked above");
            for (j, joint) in m.joints.iter().enumerate() {
                types.push(
                    match joint.kind {
                        JointKind::Prismatic => "P",
                        _ => "R",
                    }
                    .into(),
                );
                ends.push([
                    End::new(first_row[i] + joint.parent, joint_port(m, joint.parent, j)),
                    End::new(first_row[i] + joint.child, joint_port(m, joint.child, j)),
                ]);
            }
        }
        let end_of = |i: usize, c: &str| -> Result<End, String> {
            let m = db.module(&self.modules[i]).expect("checked above");
            let (r, _) = m
                .connector(c)
                .ok_or_else(|| format!("module {i} has no connector `{c}`"))?;
            Ok(End::new(first_row[i] + r.body, r.connector))
        };
        for c in &self.connections {
            types.push(RIGID_JOINT.into());
            ends.push([
                end_of(c.module_a, &c.connector_a)?,
                end_of(c.module_b, &c.connector_b)?,
            ]);
        }
        crate::Aim::new(rows, types, ends).map_err(|e| e.to_string())
    }

    /// The assembly of an AIM written by [`Assembly::to_aim`], over `db`: rows are
    /// read back into module instances (each module's bodies in order), the `R`/`P`
    /// columns must be the modules' own joints, the `F` columns become the
    /// connections (each with its lower instance first, as the AIM orders ends); the base is the one free connector of type `base`, placed at
    /// `base_pose`. The assembly is then checked as a read one is (mating, tree).
    pub fn from_aim(
        db: &ModuleDb,
        aim: &crate::Aim,
        module_set: &str,
        base_pose: &Pose,
    ) -> Result<Assembly, String> {
        // rows → (instance, module, body)
        let mut instance_of_row: Vec<(usize, usize)> = Vec::new();
        let mut modules: Vec<String> = Vec::new();
        let mut expect_next: Option<(usize, usize)> = None; // (module index, next body)
        for (r, t) in aim.link_types().iter().enumerate() {
            let name = t.as_str();
            let found = db.modules.iter().enumerate().find_map(|(mi, m)| {
                m.bodies
                    .iter()
                    .position(|b| body_type_name(m.id(), &b.id) == name)
                    .map(|b| (mi, b))
            });
            let (mi, b) = found.ok_or_else(|| {
                format!("row {}: `{name}` is no body of the database (rows are typed M{{module}}.{{body}})", r + 1)
            })?;
            match expect_next {
                Some((em, eb)) if eb < db.modules[em].bodies.len() => {
                    if (mi, b) != (em, eb) {
                        return Err(format!(
                            "row {}: expected body `{}` of module `{}` (a module's bodies are consecutive rows, in order)",
                            r + 1,
                            db.modules[em].bodies[eb].id,
                            db.modules[em].id()
                        ));
                    }
                }
                _ => {
                    if b != 0 {
                        return Err(format!(
                            "row {}: body `{name}` is not its module's first body; a module's bodies are consecutive rows, in order",
                            r + 1
                        ));
                    }
                    modules.push(db.modules[mi].id().to_string());
                }
            }
            instance_of_row.push((modules.len() - 1, b));
            expect_next = Some((mi, b + 1));
        }
        if let Some((em, eb)) = expect_next {
            if eb < db.modules[em].bodies.len() {
                return Err(format!(
                    "the last module `{}` lacks its body `{}`",
                    db.modules[em].id(),
                    db.modules[em].bodies[eb].id
                ));
            }
        }
        let mut connections = Vec::new();
        let mut module_joints = 0;
        for (j, (t, pair)) in aim.joint_types().iter().zip(aim.all_ends()).enumerate() {
            let (ia, ba) = instance_of_row[pair[0].link];
            let (ib, bb) = instance_of_row[pair[1].link];
            if t.as_str() == RIGID_JOINT {
                let connector = |i: usize, b: usize, port: usize| -> Result<String, String> {
                    let m = db.module(&modules[i]).expect("found above");
                    m.bodies[b]
                        .connectors
                        .get(port)
                        .map(|c| c.id.clone())
                        .ok_or_else(|| {
                            format!(
                                "column {}: port {} of body `{}` is not a connector",
                                j + 1,
                                port + 1,
                                m.bodies[b].id
                            )
                        })
                };
                connections.push(serde_json::json!([
                    ia,
                    connector(ia, ba, pair[0].entry.port)?,
                    ib,
                    connector(ib, bb, pair[1].entry.port)?
                ]));
            } else {
                if ia != ib {
                    return Err(format!(
                        "column {} (`{t}`) joins bodies of two modules; a module joint is inside one module",
                        j + 1
                    ));
                }
                module_joints += 1;
            }
        }
        let expected: usize = modules
            .iter()
            .map(|id| db.module(id).map_or(0, |m| m.joints.len()))
            .sum();
        if module_joints != expected {
            return Err(format!(
                "{module_joints} module-joint columns; the modules have {expected} joints"
            ));
        }
        let json = serde_json::json!({
            "moduleSet": module_set,
            "moduleOrder": modules,
            "moduleConnection": connections,
            "basePose": [pose_json(base_pose)],
        });
        Assembly::from_json_str(&json.to_string(), "<aim>", db).map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn infinity_tokens_outside_strings_only() {
        let s = standardise(r#"{"a": Infinity, "b": -Infinity, "c": "Infinity", "d": NaN}"#);
        let v: Value = serde_json::from_str(&s).unwrap();
        let at = At {
            file: "x",
            path: String::new(),
            context: String::new(),
        };
        assert_eq!(number(&v["a"], &at), Ok(f64::INFINITY));
        assert_eq!(number(&v["b"], &at), Ok(f64::NEG_INFINITY));
        assert_eq!(v["c"], Value::from("Infinity"));
        assert!(number(&v["d"], &at).is_err());
    }
}

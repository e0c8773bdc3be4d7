//! Triangle meshes of module databases (drawn by modrob-draw, checked for collisions
//! by [`crate::collision`]): STL files, binary or ASCII, read with
//! `stl_io`, checked before and after (size against the binary header's triangle
//! count, finite coordinates), every error naming the file; and convex
//! decompositions in VRML 2.0 ([`read_convex_pieces`]), one point set per piece.
//!
//! A binary STL's 80-byte header is free text and some exporters begin it with
//! `solid` (IMPROV's `L11.stl` does), which `stl_io` would take for an ASCII file: a
//! file whose length is exactly `84 + 50 n` for the `n` its header gives is read as
//! binary whatever its header says, as most STL readers do.

use nalgebra::Vector3;
use std::path::Path;

/// The largest STL file read: 512 MiB (ten million triangles in binary).
pub const MAX_STL_BYTES: u64 = 512 << 20;

/// A triangle mesh: corners in the mesh file's frame and units.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Mesh {
    /// Triangles, corners in the file's order.
    pub triangles: Vec<[Vector3<f64>; 3]>,
    /// Whether the corners' order is trusted to point the winding normal out of
    /// the solid: true when the file's stored normals agree with the windings of
    /// at least 99 % of the triangles that store one. A trusted mesh is drawn with
    /// back faces culled; another with both sides of every triangle.
    pub oriented: bool,
}

/// A mesh file that cannot be read (missing, truncated, not STL).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{path}: {problem}")]
pub struct MeshError {
    /// The file, as resolved against its module database (and, where used, the
    /// module and body that use it).
    pub path: String,
    /// What is wrong.
    pub problem: String,
}

fn mesh_error(path: &str, problem: impl Into<String>) -> MeshError {
    MeshError {
        path: path.to_string(),
        problem: problem.into(),
    }
}

/// Reads the STL file at `path`.
///
/// ```
/// use modrob_kinematics::mesh::read_stl;
/// let e = read_stl(std::path::Path::new("no/such/mesh.stl")).unwrap_err();
/// assert!(e.to_string().contains("no/such/mesh.stl"));
/// ```
pub fn read_stl(path: &Path) -> Result<Mesh, MeshError> {
    let (name, bytes) = read_bounded(path, MAX_STL_BYTES, "an STL file")?;
    parse_stl(&bytes, &name)
}

/// The bytes of the file at `path` and its name, refused past `max` bytes (`what`
/// the file is names the limit); every error names the file.
fn read_bounded(path: &Path, max: u64, what: &str) -> Result<(String, Vec<u8>), MeshError> {
    let name = path.display().to_string();
    let meta = std::fs::metadata(path)
        .map_err(|e| mesh_error(&name, format!("cannot read the mesh file: {e}")))?;
    if meta.len() > max {
        return Err(mesh_error(
            &name,
            format!(
                "{} bytes is more than the {max} bytes {what} may have here",
                meta.len()
            ),
        ));
    }
    let bytes = std::fs::read(path)
        .map_err(|e| mesh_error(&name, format!("cannot read the mesh file: {e}")))?;
    Ok((name, bytes))
}

/// Reads an STL file's bytes; `name` names it in errors.
///
/// ```
/// use modrob_kinematics::mesh::parse_stl;
/// let ascii = b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
/// let mesh = parse_stl(ascii, "t.stl").unwrap();
/// assert_eq!(mesh.triangles.len(), 1);
/// assert!(mesh.oriented);
/// // A binary header that promises more triangles than the file holds.
/// let mut binary = vec![0u8; 84];
/// binary[80] = 3;
/// let e = parse_stl(&binary, "cut.stl").unwrap_err().to_string();
/// assert!(e.starts_with("cut.stl") && e.contains("truncated"), "{e}");
/// ```
pub fn parse_stl(bytes: &[u8], name: &str) -> Result<Mesh, MeshError> {
    let binary_count = (bytes.len() >= 84)
        .then(|| u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64);
    let binary_fits = binary_count.is_some_and(|n| 84 + 50 * n == bytes.len() as u64);
    let ascii = {
        let head = &bytes[..bytes.len().min(512)];
        let start = head.iter().position(|b| !b.is_ascii_whitespace());
        start.is_some_and(|s| head[s..].starts_with(b"solid"))
    };
    let triangles = if binary_fits {
        read_with_stl_io(bytes, name, true)?
    } else if ascii {
        read_ascii(bytes, name)?
    } else {
        return Err(match binary_count {
            None => mesh_error(
                name,
                format!(
                    "not an STL file: {} bytes, neither ASCII (`solid …`) nor a binary STL (at least 84 bytes)",
                    bytes.len()
                ),
            ),
            Some(n) if 84 + 50 * n > bytes.len() as u64 => mesh_error(
                name,
                format!(
                    "truncated binary STL (or not an STL file): its header gives {n} triangles ({} bytes), the file has {} bytes",
                    84 + 50 * n,
                    bytes.len()
                ),
            ),
            Some(n) => mesh_error(
                name,
                format!(
                    "not an STL file: its binary header gives {n} triangles ({} bytes) but the file has {} bytes, and it is not ASCII (`solid …`)",
                    84 + 50 * n,
                    bytes.len()
                ),
            ),
        });
    };
    let mut agree = 0usize;
    let mut stored = 0usize;
    let mut out = Vec::with_capacity(triangles.len());
    for (k, t) in triangles.iter().enumerate() {
        let corner =
            |v: &stl_io::Vertex| Vector3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]));
        let c = [
            corner(&t.vertices[0]),
            corner(&t.vertices[1]),
            corner(&t.vertices[2]),
        ];
        if c.iter().any(|v| !v.iter().all(|x| x.is_finite())) {
            return Err(mesh_error(
                name,
                format!(
                    "triangle {} has a corner that is not a finite number",
                    k + 1
                ),
            ));
        }
        let n = Vector3::new(
            f64::from(t.normal[0]),
            f64::from(t.normal[1]),
            f64::from(t.normal[2]),
        );
        let w = (c[1] - c[0]).cross(&(c[2] - c[0]));
        if n.iter().all(|x| x.is_finite()) && n.norm() > 0.5 && w.norm() > 0.0 {
            stored += 1;
            if n.dot(&w) > 0.0 {
                agree += 1;
            }
        }
        out.push(c);
    }
    Ok(Mesh {
        oriented: stored > 0 && agree * 100 >= stored * 99,
        triangles: out,
    })
}

/// An ASCII STL; a first line `solid` without a name is given one, as `stl_io`
/// wants `solid ` and a space.
fn read_ascii(bytes: &[u8], name: &str) -> Result<Vec<stl_io::Triangle>, MeshError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        mesh_error(
            name,
            format!(
                "not an STL file: it starts with `solid` but is not ASCII text (byte {}), and its length fits no binary STL",
                e.valid_up_to() + 1
            ),
        )
    })?;
    let text = text.trim_start();
    let fixed;
    let text = if text.starts_with("solid ") {
        text
    } else {
        fixed = format!("solid mesh{}", &text["solid".len()..]);
        &fixed
    };
    read_with_stl_io(text.as_bytes(), name, false)
}

fn read_with_stl_io(
    bytes: &[u8],
    name: &str,
    binary: bool,
) -> Result<Vec<stl_io::Triangle>, MeshError> {
    let mut copy;
    let bytes = if binary && bytes.starts_with(b"solid") {
        // The header is free text; keep stl_io from probing it as ASCII.
        copy = bytes.to_vec();
        copy[..5].copy_from_slice(b"     ");
        &copy[..]
    } else {
        bytes
    };
    let mut cursor = std::io::Cursor::new(bytes);
    let kind = if binary { "binary" } else { "ASCII" };
    let reader = stl_io::create_stl_reader(&mut cursor)
        .map_err(|e| mesh_error(name, format!("not a valid {kind} STL: {e}")))?;
    let mut triangles = Vec::new();
    for (k, t) in reader.enumerate() {
        triangles.push(t.map_err(|e| {
            mesh_error(
                name,
                format!("not a valid {kind} STL at triangle {}: {e}", k + 1),
            )
        })?);
    }
    Ok(triangles)
}

/// The largest VRML file read for a convex decomposition: 64 MiB.
pub const MAX_VRML_BYTES: u64 = 64 << 20;

/// Reads a convex decomposition in VRML 2.0 (`.wrl`, as boundingmesh and V-HACD
/// write them and IMPROV's `convexDecompose/` files are): the points of every
/// `Shape`'s `IndexedFaceSet`, one point set per convex piece, in the file's frame.
/// See [`parse_vrml_pieces`].
pub fn read_convex_pieces(path: &Path) -> Result<Vec<Vec<Vector3<f64>>>, MeshError> {
    let (name, bytes) = read_bounded(path, MAX_VRML_BYTES, "a VRML file")?;
    let text = String::from_utf8(bytes).map_err(|e| {
        mesh_error(
            &name,
            format!(
                "not a VRML 2.0 text file (byte {} is not UTF-8)",
                e.utf8_error().valid_up_to() + 1
            ),
        )
    })?;
    parse_vrml_pieces(&text, &name)
}

/// The convex pieces of a VRML 2.0 text (`name` names it in errors): each
/// `Coordinate { point [ x y z, … ] }` is one piece. Only the flat subset that
/// convex-decomposition tools write is read — `Shape`s side by side, no
/// `Transform`, `DEF`/`USE`, `Inline` or `PROTO` (which would move or repeat
/// pieces; refused, by name, rather than read wrong); appearance and face indices
/// are skipped (a piece is the hull of its points).
///
/// ```
/// use modrob_kinematics::mesh::parse_vrml_pieces;
/// let wrl = "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate {\n\
///            point [ 0 0 0, 1 0 0, 0 1 0, 0 0 1 ] } coordIndex [ 0, 1, 2, -1 ] } }\n";
/// let pieces = parse_vrml_pieces(wrl, "p.wrl").unwrap();
/// assert_eq!(pieces.len(), 1);
/// assert_eq!(pieces[0].len(), 4);
/// let e = parse_vrml_pieces("#VRML V2.0 utf8\nTransform { }", "t.wrl").unwrap_err();
/// assert!(e.to_string().contains("t.wrl") && e.to_string().contains("Transform"), "{e}");
/// ```
pub fn parse_vrml_pieces(text: &str, name: &str) -> Result<Vec<Vec<Vector3<f64>>>, MeshError> {
    if !text.starts_with("#VRML V2.0") {
        return Err(mesh_error(
            name,
            "not a VRML 2.0 file (its first line is not `#VRML V2.0 …`)",
        ));
    }
    // tokens with their line numbers; comments run from `#` to the end of the line
    let mut tokens: Vec<(&str, usize)> = Vec::new();
    for (l, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("");
        let mut rest = line;
        while !rest.is_empty() {
            let rest_trim = rest.trim_start_matches(|c: char| c.is_whitespace() || c == ',');
            if rest_trim.is_empty() {
                break;
            }
            let (tok, after) = match rest_trim.chars().next() {
                Some(c @ ('[' | ']' | '{' | '}')) => rest_trim.split_at(c.len_utf8()),
                _ => {
                    let end = rest_trim
                        .find(|c: char| {
                            c.is_whitespace() || matches!(c, ',' | '[' | ']' | '{' | '}')
                        })
                        .unwrap_or(rest_trim.len());
                    rest_trim.split_at(end)
                }
            };
            tokens.push((tok, l + 1));
            rest = after;
        }
    }
    let mut pieces = Vec::new();
    let mut i = 0;
    while i < tokens.len() {
        let (tok, line) = tokens[i];
        match tok {
            "Transform" | "DEF" | "USE" | "Inline" | "PROTO" | "EXTERNPROTO" => {
                return Err(mesh_error(
                    name,
                    format!(
                        "line {line}: `{tok}` is not read here (only flat convex decompositions: Shapes with IndexedFaceSet points)"
                    ),
                ));
            }
            "point" if tokens.get(i + 1).is_some_and(|t| t.0 == "[") => {
                let mut coords = Vec::new();
                i += 2;
                loop {
                    let Some(&(t, l)) = tokens.get(i) else {
                        return Err(mesh_error(
                            name,
                            format!("line {line}: the point list is not closed by `]`"),
                        ));
                    };
                    if t == "]" {
                        break;
                    }
                    let x: f64 = t.parse().map_err(|_| {
                        mesh_error(name, format!("line {l}: `{t}` is not a coordinate"))
                    })?;
                    if !x.is_finite() {
                        return Err(mesh_error(
                            name,
                            format!("line {l}: coordinate `{t}` is not a finite number"),
                        ));
                    }
                    coords.push(x);
                    i += 1;
                }
                if coords.len() % 3 != 0 {
                    return Err(mesh_error(
                        name,
                        format!(
                            "line {line}: {} coordinates do not make whole points (x y z each)",
                            coords.len()
                        ),
                    ));
                }
                pieces.push(
                    coords
                        .chunks_exact(3)
                        .map(|c| Vector3::new(c[0], c[1], c[2]))
                        .collect(),
                );
            }
            _ => {}
        }
        i += 1;
    }
    if pieces.is_empty() {
        return Err(mesh_error(
            name,
            "no convex piece: the file has no `point [ … ]` list",
        ));
    }
    Ok(pieces)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn binary(header: &[u8], triangles: &[[[f32; 3]; 4]]) -> Vec<u8> {
        let mut b = vec![b' '; 80];
        b[..header.len()].copy_from_slice(header);
        b.extend_from_slice(&(triangles.len() as u32).to_le_bytes());
        for t in triangles {
            for v in t {
                for x in v {
                    b.extend_from_slice(&x.to_le_bytes());
                }
            }
            b.extend_from_slice(&[0, 0]);
        }
        b
    }

    const T: [[f32; 3]; 4] = [
        [0.0, 0.0, 1.0],
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
    ];

    #[test]
    fn a_binary_file_whose_header_says_solid_is_binary() {
        let b = binary(b"solid L11", &[T, T]);
        let m = parse_stl(&b, "b.stl").unwrap();
        assert_eq!(m.triangles.len(), 2);
        assert_eq!(m.triangles[1][1], Vector3::new(1.0, 0.0, 0.0));
        assert!(m.oriented);
    }

    #[test]
    fn windings_against_their_normals_are_not_trusted() {
        let mut flipped = T;
        flipped[0] = [0.0, 0.0, -1.0];
        let m = parse_stl(&binary(b"x", &[T, flipped]), "b.stl").unwrap();
        assert!(!m.oriented);
    }

    #[test]
    fn bad_files_name_themselves_and_the_fault() {
        let cut = &binary(b"x", &[T, T])[..150];
        for (bytes, want) in [
            (
                cut.to_vec(),
                "truncated binary STL (or not an STL file): its header gives 2 triangles (184 bytes)",
            ),
            (b"hello".to_vec(), "not an STL file: 5 bytes"),
            (
                [binary(b"x", &[T]), vec![1, 2, 3]].concat(),
                "not an STL file: its binary header gives 1",
            ),
            (
                b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n".to_vec(),
                "not a valid ASCII STL",
            ),
        ] {
            let e = parse_stl(&bytes, "dir/m.stl").unwrap_err().to_string();
            assert!(e.starts_with("dir/m.stl: "), "{e}");
            assert!(e.contains(want), "{e} lacks {want}");
        }
        let mut nan = T;
        nan[2][1] = f32::NAN;
        let e = parse_stl(&binary(b"x", &[T, nan]), "n.stl")
            .unwrap_err()
            .to_string();
        assert!(e.contains("triangle 2"), "{e}");
    }

    #[test]
    fn an_unnamed_ascii_solid_reads() {
        let s = b"solid\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n";
        assert_eq!(parse_stl(s, "a.stl").unwrap().triangles.len(), 1);
    }
}

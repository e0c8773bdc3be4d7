//! Drawings of an assembly of real modules (a CoBRA/Timor module database) in a
//! posture: every body's visual geometry — or, for a body that has none, its
//! collision geometry — at the body's pose from
//! [`AssemblyModel::forward`]: boxes, cylinders and spheres as the convex solids of
//! [`crate::solid`], meshes as their STL triangles ([`crate::mesh`]), read once per
//! file, scaled and posed as the database says.
//!
//! Hidden surfaces: the pieces interpenetrate (a mesh's triangles, a joint's
//! cylinder inside a link's housing), so parts cannot be ordered whole as
//! [`crate::robot`] orders the thesis' convex modules. Every face is cut into
//! triangles no longer than [`tolerance::PAINTER_EDGE`] of the robot's extent and
//! the triangles are painted far to near by the depth of their centroids (the
//! painter's algorithm per triangle). Faces of the convex solids and of meshes
//! whose windings agree with their stored normals ([`crate::mesh::Mesh::oriented`])
//! are culled when they face away; other meshes are drawn two-sided. Each
//! triangle is shaded by its normal with the light of the thesis' robots.
//!
//! Colours: a base module [`colour::BASE`], a joint module its first joint's
//! kind's colour ([`colour::joint`]), links and end-effectors [`colour::LINK`].

use crate::colour::{self, Rgb};
use crate::error::DrawError;
use crate::mesh::{read_stl, Mesh};
use crate::picture::{Item, Picture};
use crate::robot::{legend, light, DrawOptions};
use crate::solid::{cylinder, sphere, Face, Solid};
use crate::tolerance;
use crate::view::Fit;
use modrob_aim::module::{Geometry, ModuleDb, Role, Shape};
use modrob_aim::JointKind;
use modrob_kinematics::assembly::{AssemblyModel, NodeKind};
use nalgebra::{Matrix3, Point3, Vector3};
use std::collections::HashMap;
use std::path::PathBuf;

/// Sides of a drawn cylinder and of a drawn sphere's bands of longitude; bands of
/// latitude of a sphere.
const CYLINDER_SIDES: usize = 32;
const SPHERE_BANDS: usize = 12;

/// One triangle to paint: corners in the world frame, its outward normal, and
/// what it belongs to.
struct Tri {
    corners: [Vector3<f64>; 3],
    normal: Vector3<f64>,
    /// Dropped when it faces away (a convex solid's face, an oriented mesh's).
    cull: bool,
    /// Index into the bodies drawn.
    body: usize,
}

/// A body drawn: its colour and its tooltip.
struct Drawn {
    colour: Rgb,
    title: String,
    class: String,
}

/// The geometry a body is drawn with: its visual geometry, or, when it has none,
/// its collision geometry less meshes in other formats than STL (the convex
/// decompositions for collision checking, such as IMPROV's VRML files).
pub fn drawn_geometry(body: &modrob_aim::module::Body) -> Vec<&Geometry> {
    if body.visual.is_empty() {
        body.collision
            .iter()
            .filter(|g| match &g.shape {
                Shape::Mesh { file, .. } => file.to_ascii_lowercase().ends_with(".stl"),
                _ => true,
            })
            .collect()
    } else {
        body.visual.iter().collect()
    }
}

/// Draws the assembly `model` (built over `db`) at joint values `q` (the order of
/// [`AssemblyModel::variables`]), seen as `options` say (`labels`, `port_labels`
/// and the joint-cylinder sizes are for AIM drawings and are not used). Mesh files
/// are read from the paths the database resolved; one that is missing, truncated
/// or not STL is an error naming the file, the module and the body.
pub fn draw_assembly(
    db: &ModuleDb,
    model: &AssemblyModel,
    q: &[f64],
    options: &DrawOptions,
) -> Result<Picture, DrawError> {
    crate::robot::check_size(options.width, options.height)?;
    let poses = model
        .forward(q)
        .map_err(|e| DrawError::Assembly(e.to_string()))?;
    let mut meshes: HashMap<PathBuf, Mesh> = HashMap::new();
    let mut drawn: Vec<Drawn> = Vec::new();
    let mut faces: Vec<(Face, usize)> = Vec::new();
    let mut kinds: Vec<JointKind> = Vec::new();
    let mut mesh_triangles: Vec<Tri> = Vec::new();
    for (node, pose) in model.nodes.iter().zip(&poses) {
        let NodeKind::Body { module, body } = node.kind else {
            continue;
        };
        let m = &db.modules[model.module_of(module)];
        let b = &m.bodies[body];
        let (colour, class) = match m.role() {
            Role::Base => (colour::BASE, "body base".to_string()),
            Role::Joint => {
                let kind = m.joints.first().map_or(JointKind::Revolute, |j| j.kind);
                if !kinds.contains(&kind) {
                    kinds.push(kind);
                }
                (colour::joint(kind), format!("body joint {}", kind.as_str()))
            }
            Role::Link | Role::EndEffector => (colour::LINK, "body".to_string()),
        };
        let name = modrob_kinematics::assembly::urdf_body_name(db, model, module, body);
        let (colour, class) = if options.colliding.contains(&name) {
            (colour::COLLIDING, class + " colliding")
        } else {
            (colour, class)
        };
        let index = drawn.len();
        drawn.push(Drawn {
            colour,
            title: format!(
                "module {} (`{}`, {}), body `{}`",
                module,
                m.id(),
                m.header.name,
                b.id
            ),
            class,
        });
        for g in drawn_geometry(b) {
            let at = pose * g.pose;
            let solid = match &g.shape {
                Shape::Box { size } => Solid::cuboid(&(size / 2.0)),
                Shape::Cylinder { radius, length } => cylinder(
                    &Vector3::new(0.0, 0.0, -length / 2.0),
                    &Vector3::z(),
                    *length,
                    *radius,
                    CYLINDER_SIDES,
                    &Vector3::x(),
                ),
                Shape::Sphere { radius } => sphere(*radius, SPHERE_BANDS, CYLINDER_SIDES),
                Shape::Mesh {
                    resolved, scale, ..
                } => {
                    if !meshes.contains_key(resolved) {
                        let mesh = read_stl(resolved).map_err(|e| DrawError::Mesh {
                            path: format!(
                                "{} (mesh of module `{}`, body `{}`)",
                                e.path,
                                m.id(),
                                b.id
                            ),
                            problem: e.problem,
                        })?;
                        meshes.insert(resolved.clone(), mesh);
                    }
                    let mesh = &meshes[resolved];
                    let s = Matrix3::from_diagonal(scale);
                    // a mirroring scale turns windings inside out
                    let mirrored = scale.x * scale.y * scale.z < 0.0;
                    for t in &mesh.triangles {
                        let mut c = t.map(|v| (at * Point3::from(s * v)).coords);
                        if mirrored {
                            c.swap(1, 2);
                        }
                        let n = (c[1] - c[0]).cross(&(c[2] - c[0]));
                        let Some(n) = n.try_normalize(0.0) else {
                            continue;
                        };
                        mesh_triangles.push(Tri {
                            corners: c,
                            normal: n,
                            cull: mesh.oriented,
                            body: index,
                        });
                    }
                    continue;
                }
            };
            for f in solid.transformed(&at).faces {
                faces.push((f, index));
            }
        }
    }
    // the robot's extent sets the longest edge painted
    let (mut lo, mut hi) = (Vector3::repeat(f64::MAX), Vector3::repeat(f64::MIN));
    for v in faces
        .iter()
        .flat_map(|f| f.0.vertices.iter())
        .chain(mesh_triangles.iter().flat_map(|t| t.corners.iter()))
    {
        lo = lo.inf(v);
        hi = hi.sup(v);
    }
    let extent = if lo.x <= hi.x { (hi - lo).norm() } else { 1.0 };
    let longest = (extent * tolerance::PAINTER_EDGE).max(f64::MIN_POSITIVE);
    let mut tris: Vec<Tri> = Vec::with_capacity(mesh_triangles.len() + 8 * faces.len());
    for (f, body) in faces {
        let v = &f.vertices;
        for k in 1..v.len().saturating_sub(1) {
            split(
                [v[0], v[k], v[k + 1]],
                &f.normal,
                true,
                body,
                longest,
                &mut tris,
            );
        }
    }
    for t in mesh_triangles {
        split(t.corners, &t.normal, t.cull, t.body, longest, &mut tris);
    }
    Ok(paint(&tris, &drawn, &kinds, options))
}

/// Cuts a triangle at the middle of its longest edge until no edge is longer than
/// `longest`, pushing the pieces.
fn split(
    c: [Vector3<f64>; 3],
    normal: &Vector3<f64>,
    cull: bool,
    body: usize,
    longest: f64,
    out: &mut Vec<Tri>,
) {
    let mut stack = vec![c];
    while let Some(c) = stack.pop() {
        let edge = |k: usize| (c[(k + 1) % 3] - c[k]).norm();
        let k = (0..3)
            .max_by(|&a, &b| edge(a).total_cmp(&edge(b)))
            .unwrap_or(0);
        // a bound on the pieces keeps a degenerate (huge) face from running away
        if edge(k) <= longest || out.len() + stack.len() > tolerance::MAX_TRIANGLES {
            out.push(Tri {
                corners: c,
                normal: *normal,
                cull,
                body,
            });
            continue;
        }
        let (a, b, o) = (c[k], c[(k + 1) % 3], c[(k + 2) % 3]);
        let m = (a + b) / 2.0;
        stack.push([a, m, o]);
        stack.push([m, b, o]);
    }
}

fn paint(tris: &[Tri], drawn: &[Drawn], kinds: &[JointKind], o: &DrawOptions) -> Picture {
    let cam = o.view.world_camera();
    let (w, h) = (f64::from(o.width), f64::from(o.height));
    let legend_kinds: Vec<(JointKind, Rgb)> = colour::legend()
        .into_iter()
        .filter(|(k, _)| kinds.contains(k))
        .collect();
    let show_legend = o.legend && !legend_kinds.is_empty();
    let bottom = o.margin
        + if o.caption.is_some() { 16.0 } else { 0.0 }
        + if show_legend { 16.0 } else { 0.0 };
    // camera-frame corners, normals facing the viewer, depth of the centroid
    // in camera coordinates, normals towards the viewer, far to near by the
    // depth of the centroid
    let mut seen: Vec<(f64, Tri)> = tris
        .iter()
        .filter_map(|t| {
            let mut n = cam * t.normal;
            if n.z <= tolerance::FACING {
                if t.cull {
                    return None;
                }
                n = -n;
            }
            let c = t.corners.map(|v| cam * v);
            let depth = (c[0].z + c[1].z + c[2].z) / 3.0;
            Some((
                depth,
                Tri {
                    corners: c,
                    normal: n,
                    cull: t.cull,
                    body: t.body,
                },
            ))
        })
        .collect();
    seen.sort_by(|a, b| a.0.total_cmp(&b.0));
    let fit = Fit::new(
        tris.iter().flat_map(|t| t.corners.iter().map(|v| cam * v)),
        w,
        h,
        o.margin,
        bottom,
    );
    let mut items = Vec::new();
    let mut run: Vec<Item> = Vec::new();
    let mut run_body = usize::MAX;
    let flush = |items: &mut Vec<Item>, run: &mut Vec<Item>, body: usize| {
        if let Some(d) = drawn.get(body) {
            items.push(Item::Group {
                class: d.class.clone(),
                title: d.title.clone(),
                items: std::mem::take(run),
            });
        }
    };
    for (_, t) in &seen {
        if t.body != run_body {
            flush(&mut items, &mut run, run_body);
            run_body = t.body;
        }
        let fill = drawn[t.body].colour.shaded(light(&t.normal));
        run.push(Item::Polygon {
            points: t.corners.iter().map(|v| fit.px(v)).collect(),
            fill,
            // in its own colour: no seams between the triangles of one surface
            stroke: fill,
            stroke_width: tolerance::SEAM,
        });
    }
    flush(&mut items, &mut run, run_body);
    let mut y = h - o.margin;
    if let Some(c) = &o.caption {
        items.push(Item::Text(crate::picture::Text::new(
            (w / 2.0, y - 6.0),
            c.clone(),
            12.0,
            colour::INK,
            crate::picture::Anchor::Middle,
        )));
        y -= 16.0;
    }
    if show_legend {
        items.push(legend(&legend_kinds, o.margin, y));
    }
    Picture {
        width: o.width,
        height: o.height,
        items,
    }
}

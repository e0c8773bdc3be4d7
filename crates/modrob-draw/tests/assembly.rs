//! Drawings of assemblies of the shipped module databases: meshes are drawn (the
//! picture covers more than the same robot without its meshes, and each mesh
//! body's group is there), the primitive database's boxes, cylinders and spheres
//! are drawn, and a mesh file that is missing or not STL is an error naming it.

use modrob_aim::cobra::Assembly;
use modrob_aim::module::Shape;
use modrob_aim::ModuleDb;
use modrob_draw::assembly::draw_assembly;
use modrob_draw::{DrawOptions, Item, Picture};
use modrob_kinematics::assembly::AssemblyModel;
use std::path::PathBuf;

fn fixture(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(rel)
}

fn db(name: &str) -> ModuleDb {
    let p = fixture(&format!("modules/{name}/modules.json"));
    ModuleDb::from_json_str(
        &std::fs::read_to_string(&p).unwrap(),
        &p.display().to_string(),
    )
    .unwrap()
}

fn model(db: &ModuleDb, assembly: &str) -> AssemblyModel {
    let p = fixture(&format!("modules/assemblies/{assembly}"));
    let a = Assembly::from_json_str(&std::fs::read_to_string(&p).unwrap(), "a.json", db).unwrap();
    AssemblyModel::new(db, &a).unwrap()
}

/// Pixels that are not the white paper.
fn coverage(p: &Picture) -> usize {
    let png = p.to_png().unwrap();
    let pixmap = tiny_skia::Pixmap::decode_png(&png).unwrap();
    pixmap
        .pixels()
        .iter()
        .filter(|c| (c.red(), c.green(), c.blue()) != (255, 255, 255))
        .count()
}

fn titles(p: &Picture) -> Vec<String> {
    p.items
        .iter()
        .filter_map(|i| match i {
            Item::Group { title, .. } => Some(title.clone()),
            _ => None,
        })
        .collect()
}

const Q: [f64; 6] = [0.6, 0.8, 1.6, 0.0, 1.2, 0.0];

#[test]
fn improv_meshes_are_drawn() {
    let improv = db("IMPROV");
    let m = model(&improv, "improv-upright.json");
    let options = DrawOptions::default();
    let with = draw_assembly(&improv, &m, &Q, &options).unwrap();
    // the same database without its meshes
    let mut bare = improv.clone();
    for module in &mut bare.modules {
        for b in &mut module.bodies {
            b.visual.retain(|g| !matches!(g.shape, Shape::Mesh { .. }));
            b.collision
                .retain(|g| !matches!(g.shape, Shape::Mesh { .. }));
        }
    }
    let without = draw_assembly(&bare, &m, &Q, &options).unwrap();
    // modules 15 (L9) and 14 (L8) are meshes, a large share of the robot: their
    // triangles alone cover a tenth of the picture, and without the meshes the
    // two bodies are not drawn at all
    let mesh_bodies = ["(`15`, L9), body `15`", "(`14`, L8), body `14`"];
    let only = |p: &Picture| {
        Picture {
        items: p
            .items
            .iter()
            .filter(|i| matches!(i, Item::Group { title, .. } if mesh_bodies.iter().any(|m| title.contains(m))))
            .cloned()
            .collect(),
        ..p.clone()
    }
    };
    let (w, h) = (options.width as usize, options.height as usize);
    let meshes = coverage(&only(&with));
    assert!(meshes > w * h / 10, "the meshes cover {meshes} pixels");
    assert_eq!(coverage(&only(&without)), 0);
    assert!(coverage(&with) > meshes);
    let t = titles(&with);
    for mesh_body in mesh_bodies {
        assert!(
            t.iter().any(|s| s.contains(mesh_body)),
            "{mesh_body} in {t:?}"
        );
    }
    // deterministic byte for byte
    assert_eq!(
        with.to_svg(),
        draw_assembly(&improv, &m, &Q, &options).unwrap().to_svg()
    );
}

#[test]
fn primitive_solids_are_drawn() {
    let prim = db("geometric_primitive_modules");
    let m = model(&prim, "primitives-3dof.json");
    let p = draw_assembly(&prim, &m, &[0.3, 0.2, -0.4], &DrawOptions::default()).unwrap();
    let n = coverage(&p);
    assert!(n > 5_000, "{n} pixels");
    // every module instance with geometry has a group
    let t = titles(&p);
    for i in 0..m.modules.len() {
        assert!(
            t.iter().any(|s| s.starts_with(&format!("module {i} "))),
            "module {i}: {t:?}"
        );
    }
}

#[test]
fn a_missing_or_broken_mesh_names_the_file_module_and_body() {
    let improv = db("IMPROV");
    let m = model(&improv, "improv-upright.json");
    let dir = std::env::temp_dir().join(format!("modrob-draw-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let broken = dir.join("L9.stl");
    std::fs::write(&broken, b"this is no mesh").unwrap();
    for (path, want) in [
        (
            dir.join("gone.stl"),
            "gone.stl (mesh of module `15`, body `15`): ",
        ),
        (
            broken.clone(),
            "L9.stl (mesh of module `15`, body `15`): not an STL file",
        ),
    ] {
        let mut db = improv.clone();
        let i = db.index_of("15").unwrap();
        for g in &mut db.modules[i].bodies[0].visual {
            if let Shape::Mesh { resolved, .. } = &mut g.shape {
                *resolved = path.clone();
            }
        }
        let e = draw_assembly(&db, &m, &Q, &DrawOptions::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains(want), "{e}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_wrong_number_of_joint_values_is_an_error() {
    let improv = db("IMPROV");
    let m = model(&improv, "improv-upright.json");
    let e = draw_assembly(&improv, &m, &[0.0], &DrawOptions::default()).unwrap_err();
    assert!(e.to_string().contains("1 joint values given"), "{e}");
}

//! `collision_free = true` (issue #22, item 5): the ACEF keeps only postures free of
//! self-collision and of the task file's obstacles.

use modrob_aim::Catalog;
use modrob_kinematics::collision::{aim_clearance, CollisionData, CollisionModel};
use modrob_kinematics::{Data, Model};
use modrob_task::space::Problem;
use modrob_task::spec::TaskFile;

/// Example 6.6's task file with `extra` appended to its `[workspace_check]`, and
/// `obstacles` (TOML tables) after it.
fn task(extra: &str, obstacles: &str) -> TaskFile {
    let points: Vec<String> = modrob_task::task::TABLE_6_2
        .iter()
        .map(|p| format!("[{:?}, {:?}, {:?}]", p[0], p[1], p[2]))
        .collect();
    let src = format!(
        "[task]\ncriterion = \"manipulability\"\npoints = [{}]\n\n[structure]\nbase = \"FB\"\nlinks = [\"L\", \"L\", \"L\"]\njoints = [\"R\", \"R\", \"R\"]\ntopology = \"serial\"\nrules = [\"no-collinear\"]\n\n[workspace_check]\n{extra}\n{obstacles}",
        points.join(", ")
    );
    TaskFile::parse(&src, "t.toml").unwrap()
}

#[test]
fn chosen_postures_are_collision_free_and_some_change() {
    let c = Catalog::thesis();
    let free = task("collision_free = true", "");
    let any = task("", "");
    let p_free = Problem::new(free.acef(&c).unwrap(), &free.structure).unwrap();
    let p_any = Problem::new(any.acef(&c).unwrap(), &any.structure).unwrap();
    let mut changed = 0;
    for conf in p_free.configurations() {
        let aim = p_free.aim(&conf).unwrap();
        let e_free = p_free.acef().evaluate(&aim).unwrap();
        let e_any = p_any.acef().evaluate(&aim).unwrap();
        let model = Model::new(&aim, &c, 0).unwrap();
        let cm = CollisionModel::from_aim(&aim, &c, &model).unwrap();
        let (mut data, mut cd) = (Data::new(&model), CollisionData::new(&cm));
        for (pf, pa) in e_free.points.iter().zip(&e_any.points) {
            if pf.reached() {
                let cl = aim_clearance(&model, &mut data, &cm, &mut cd, &pf.angles).unwrap();
                assert!(cl.collision_free, "{aim}: a chosen posture collides");
                for b in &pf.branches {
                    let cl = aim_clearance(&model, &mut data, &cm, &mut cd, &b.angles).unwrap();
                    assert!(cl.collision_free, "{aim}: a kept branch collides");
                }
            }
            if pa.reached() {
                let cl = aim_clearance(&model, &mut data, &cm, &mut cd, &pa.angles).unwrap();
                changed += usize::from(!cl.collision_free);
            }
        }
    }
    // without the requirement some chosen postures collide (the interference page
    // counts the configurations): the requirement has work to do
    assert!(changed > 0);
}

#[test]
fn obstacles_take_part_far_or_near() {
    let c = Catalog::thesis();
    let none = task("collision_free = true", "");
    let far = task(
        "collision_free = true",
        "[[obstacle]]\nshape = \"box\"\nsize = [1, 1, 1]\npose = [100, 100, 100, 0, 0, 0]\n",
    );
    let around = task(
        "collision_free = true",
        "[[obstacle]]\nshape = \"sphere\"\nradius = 50\n",
    );
    let ignored = task("", "[[obstacle]]\nshape = \"sphere\"\nradius = 50\n");
    let psi = |t: &TaskFile, aim: &modrob_aim::Aim| t.acef(&c).unwrap().evaluate(aim).unwrap();
    let p = Problem::new(none.acef(&c).unwrap(), &none.structure).unwrap();
    let mut reached = 0;
    for conf in p.configurations().iter().take(40) {
        let aim = p.aim(conf).unwrap();
        let (a, b, inside, off) = (
            psi(&none, &aim),
            psi(&far, &aim),
            psi(&around, &aim),
            psi(&ignored, &aim),
        );
        // an obstacle out of reach changes nothing
        assert_eq!(a.psi.to_bits(), b.psi.to_bits(), "{aim}");
        // a sphere around the whole robot: no posture is free, nothing is reached
        assert!(inside.points.iter().all(|q| !q.reached()), "{aim}");
        assert_eq!(inside.psi, 0.0);
        // without collision_free the obstacle is not looked at
        reached += off.points.iter().filter(|q| q.reached()).count();
    }
    assert!(reached > 0);
}

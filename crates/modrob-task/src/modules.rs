//! Task-optimal robots over a CoBRA/Timor module database (issue #20, item 6): the
//! structure specification names the database's base, joint, link and end-effector
//! modules (each may be used any number of times, as a catalog's types are) and Liu's
//! serial rules ([`LiuRules`]) arrange them; the candidates are the robots distinct up
//! to module symmetry ([`modrob_aim::liu::LiuSpace::distinct_chains`], the canonical forms of
//! `enumerate --liu`'s `distinct`), each evaluated by the one ACEF
//! ([`Acef::psi_robot`], Φ = 1) as a [`crate::robot::ModuleRobot`] whose IK keeps the joints
//! within their limits. The search is exhaustive: Ψ of every candidate, in parallel,
//! the best the first of the largest Ψ in Timor's order (within
//! [`crate::tolerance::FITNESS_EQUAL`]).

use crate::acef::{Acef, PointStatus};
use crate::error::TaskError;
use crate::search::{same_fitness, GenerationStats, Observer, Progress};
use crate::tolerance;
use modrob_aim::cobra::Assembly;
use modrob_aim::liu::LiuRules;
use modrob_aim::module::{ModuleDb, Role};
use modrob_kinematics::assembly::AssemblyModel;
use rayon::prelude::*;

/// The structure specification of a task over a module database: the modules the
/// robots may use, by ID and per role (`None`: every module of that role), and
/// Liu's rules.
#[derive(Clone, Debug, PartialEq)]
pub struct ModuleStructure {
    /// The base module (`[structure] base`).
    pub base: Option<String>,
    /// The joint modules (`[structure] joints`).
    pub joints: Option<Vec<String>>,
    /// The link modules (`[structure] links`).
    pub links: Option<Vec<String>>,
    /// The end-effector modules (`[structure] end_effectors`).
    pub end_effectors: Option<Vec<String>>,
    /// Liu's rules (`[structure.liu]`, with `[structure] dof` as `min_dof` =
    /// `max_dof`); Timor's defaults but for `min_dof` = 1 (a robot moves).
    pub rules: LiuRules,
}

impl Default for ModuleStructure {
    fn default() -> Self {
        ModuleStructure {
            base: None,
            joints: None,
            links: None,
            end_effectors: None,
            rules: LiuRules {
                min_dof: 1,
                ..LiuRules::default()
            },
        }
    }
}

/// The candidates of a task over a module database.
#[derive(Clone, Debug)]
pub struct ModuleSpace {
    /// How many assemblies Liu's rules give (Timor's `len(Science2019(…))` over the
    /// selected modules).
    pub liu: u128,
    /// One serial assembly per robot distinct up to module symmetry, in Timor's
    /// order, its base at the identity.
    pub assemblies: Vec<Assembly>,
}

impl ModuleStructure {
    /// The modules of `db` the structure names: the `base`, `joints`, `links` and
    /// `end_effectors` given (each checked to exist and to have that role), every
    /// module of a role whose key is absent. Errors name the key and the module.
    pub fn select(&self, db: &ModuleDb) -> Result<ModuleDb, TaskError> {
        let base = self.base.as_ref().map(|b| vec![b.clone()]);
        let keys: [(&str, Role, &Option<Vec<String>>); 4] = [
            ("base", Role::Base, &base),
            ("joints", Role::Joint, &self.joints),
            ("links", Role::Link, &self.links),
            ("end_effectors", Role::EndEffector, &self.end_effectors),
        ];
        let mut keep = vec![false; db.modules.len()];
        for (key, role, names) in keys {
            match names {
                None => {
                    for (i, m) in db.modules.iter().enumerate() {
                        if m.role() == role {
                            keep[i] = true;
                        }
                    }
                }
                Some(names) => {
                    if names.is_empty() {
                        return Err(TaskError::Structure(format!(
                            "[structure] {key} = []: name at least one {} module, or leave the key out for all of them",
                            role_name(role)
                        )));
                    }
                    for id in names {
                        let i = db.index_of(id).ok_or_else(|| {
                            TaskError::Structure(format!(
                                "[structure] {key}: no module `{id}` in the database `{}` (its {} modules: {})",
                                db.name,
                                role_name(role),
                                ids_of(db, role)
                            ))
                        })?;
                        let m = &db.modules[i];
                        if m.role() != role {
                            return Err(TaskError::Structure(format!(
                                "[structure] {key}: module `{id}` ({}) is a {} module, not a {} module (the database's {} modules: {})",
                                m.header.name,
                                role_name(m.role()),
                                role_name(role),
                                role_name(role),
                                ids_of(db, role)
                            )));
                        }
                        keep[i] = true;
                    }
                }
            }
        }
        Ok(ModuleDb {
            modules: db
                .modules
                .iter()
                .zip(&keep)
                .filter(|(_, &k)| k)
                .map(|(m, _)| m.clone())
                .collect(),
            ..db.clone()
        })
    }

    /// The candidates over `db`: Liu's assemblies of the selected modules
    /// ([`ModuleStructure::select`]), one per robot distinct up to module symmetry.
    /// Refused past [`tolerance::MAX_MODULE_ASSEMBLIES`] assemblies.
    pub fn candidates(&self, db: &ModuleDb) -> Result<ModuleSpace, TaskError> {
        let selected = self.select(db)?;
        let liu_err = |e: String| TaskError::Structure(format!("[structure.liu]: {e}"));
        let space = self.rules.space(&selected).map_err(liu_err)?;
        let liu = space.count().map_err(liu_err)?;
        let chains = space
            .distinct_chains(tolerance::MAX_MODULE_ASSEMBLIES)
            .map_err(liu_err)?;
        let assemblies = chains
            .iter()
            .map(|chain| {
                let ids: Vec<&str> = chain.iter().map(|&i| selected.modules[i].id()).collect();
                Assembly::serial(&selected, &ids).map_err(TaskError::Structure)
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(ModuleSpace { liu, assemblies })
    }
}

fn role_name(role: Role) -> &'static str {
    match role {
        Role::Base => "base",
        Role::Joint => "joint",
        Role::Link => "link",
        Role::EndEffector => "end-effector",
    }
}

fn ids_of(db: &ModuleDb, role: Role) -> String {
    let ids: Vec<String> = db
        .modules
        .iter()
        .filter(|m| m.role() == role)
        .map(|m| format!("`{}` ({})", m.id(), m.header.name))
        .collect();
    if ids.is_empty() {
        "none".into()
    } else {
        ids.join(", ")
    }
}

/// What the exhaustive search over a module database found.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ModuleOutcome {
    /// The candidate of largest Ψ (index into [`ModuleSpace::assemblies`]) and its Ψ;
    /// `None` when there is no candidate.
    pub best: Option<(usize, f64)>,
    /// Ψ of every candidate, in order.
    pub values: Vec<f64>,
    /// ACEF evaluations made (one per candidate).
    pub evaluations: u64,
    /// The one history entry (mean and largest Ψ), as the exhaustive search of AIMs.
    pub history: Vec<GenerationStats>,
}

/// Candidates per batch between two progress reports.
const BATCH: usize = 64;

/// The kinematic model of candidate `a` over `db`.
pub fn candidate_model(db: &ModuleDb, a: &Assembly) -> Result<AssemblyModel, TaskError> {
    AssemblyModel::new(db, a).map_err(TaskError::Structure)
}

/// Ψ of every candidate of `space` over `db` by `acef` (in parallel, in order), and
/// the best: the first of largest Ψ (within [`tolerance::FITNESS_EQUAL`]).
pub fn exhaustive(
    acef: &Acef,
    db: &ModuleDb,
    space: &ModuleSpace,
    observer: &dyn Observer,
) -> Result<ModuleOutcome, TaskError> {
    let total = space.assemblies.len() as u64;
    let mut values = Vec::with_capacity(space.assemblies.len());
    let mut best = 0.0f64;
    for chunk in space.assemblies.chunks(BATCH) {
        let psi: Vec<Result<f64, TaskError>> = chunk
            .par_iter()
            .map(|a| acef.psi_robot(&acef.module_robot(db, a)?))
            .collect();
        for v in psi {
            let v = v?;
            best = best.max(v);
            values.push(v);
        }
        observer.progress(Progress {
            done: values.len() as u64,
            total,
            unit: "assemblies",
            best,
            evaluations: values.len() as u64,
        });
    }
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let pick = values
        .iter()
        .position(|&v| same_fitness(v, max))
        .map(|i| (i, values[i]));
    let n = values.len().max(1) as f64;
    Ok(ModuleOutcome {
        best: pick,
        evaluations: values.len() as u64,
        history: vec![GenerationStats {
            generation: 0,
            average: values.iter().sum::<f64>() / n,
            maximum: values.iter().copied().fold(0.0, f64::max),
        }],
        values,
    })
}

/// Per task point, how many candidates reach it, prove it out of reach and leave it
/// undecided (the detailed ACEF of every candidate, [`Acef::evaluate_robot`]): what
/// tells a point no robot of the space reaches from one only some miss.
pub fn point_tally(
    acef: &Acef,
    db: &ModuleDb,
    space: &ModuleSpace,
) -> Result<Vec<[u64; 3]>, TaskError> {
    let evaluations: Vec<Result<Vec<PointStatus>, TaskError>> = space
        .assemblies
        .par_iter()
        .map(|a| {
            let e = acef.evaluate_robot(&acef.module_robot(db, a)?)?;
            Ok(e.points.iter().map(|p| p.status).collect())
        })
        .collect();
    let mut tally = vec![[0u64; 3]; acef.task().points().len()];
    for statuses in evaluations {
        for (t, s) in tally.iter_mut().zip(statuses?) {
            t[match s {
                PointStatus::Reached => 0,
                PointStatus::Unreachable => 1,
                PointStatus::Undecided => 2,
            }] += 1;
        }
    }
    Ok(tally)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::TaskRobot;
    use modrob_kinematics::Data;

    fn improv() -> ModuleDb {
        let p = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/modules/IMPROV/modules.json"
        );
        ModuleDb::from_file(std::path::Path::new(p)).expect("the IMPROV fixture")
    }

    /// The reach bound of an assembly never proves a point out of reach that its FK
    /// puts the TCP at (at joint values within and beyond the limits), and does prove
    /// a point 5 m away out of reach; the TCP Jacobian (5.69) is FK's derivative.
    #[test]
    fn assembly_reach_bound_is_sound_and_jacobian_is_fk_derivative() {
        let db = improv();
        let structure = ModuleStructure {
            rules: LiuRules {
                min_dof: 2,
                max_dof: 4,
                max_links_between_joints: 1,
                ..LiuRules::default()
            },
            ..ModuleStructure::default()
        };
        let space = structure.candidates(&db).unwrap();
        assert!(space.assemblies.len() > 50);
        let mut state = 7u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 8.0 - 4.0
        };
        for a in &space.assemblies {
            let robot = crate::robot::ModuleRobot::new(candidate_model(&db, a).unwrap());
            let model = robot.model();
            let bound = robot.reach_bound().expect("a revolute chain");
            let far = nalgebra::Vector3::new(5.0, 0.0, 0.0);
            assert!(bound.proves_unreachable(&far, 1e-6));
            let mut data = Data::new(model);
            for _ in 0..20 {
                let q: Vec<f64> = (0..model.dof()).map(|_| next()).collect();
                let poses = model.forward(&q).unwrap();
                let p = poses[model.tcp].translation.vector;
                assert!(!bound.proves_unreachable(&p, 1e-6), "{a:?} at {q:?}");
                let j = robot.end_jacobian_6(&mut data, &q).unwrap().clone();
                let h = 1e-6;
                for c in 0..model.dof() {
                    let mut qp = q.clone();
                    qp[c] += h;
                    let pp = model.forward(&qp).unwrap()[model.tcp].translation.vector;
                    let d = (pp - p) / h;
                    for r in 0..3 {
                        assert!((d[r] - j[(r, c)]).abs() < 1e-4, "column {c} row {r}");
                    }
                }
            }
        }
    }
}

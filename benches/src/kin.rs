//! The 6-DOF modular arm of the kinematics benches and timed examples
//! (`benches/kinematics.rs`, `examples/kin_side_by_side.rs`, `examples/kin_trac_ik.rs`),
//! and reproducible joint-value samples.

use modrob_aim::{Aim, Catalog};
use modrob_kinematics::{KinematicsError, Model};

/// The AIM of the arm: a fixed base and six prisms, axes alternating
/// (`fixtures/aims/arm-6r.aim`).
pub const ARM_6R: &str = include_str!("../../fixtures/aims/arm-6r.aim");

/// The arm's kinematic model on the built-in thesis catalog, rooted at the base.
pub fn arm_6r() -> Result<(Catalog, Model), String> {
    let catalog = Catalog::thesis();
    let aim = Aim::parse(ARM_6R).map_err(|e| format!("arm-6r.aim: {e}"))?;
    let model = Model::new(&aim, &catalog, 0).map_err(|e: KinematicsError| e.to_string())?;
    Ok((catalog, model))
}

/// A small reproducible generator (SplitMix64), so that benches need no extra
/// dependency.
#[derive(Clone, Debug)]
pub struct SplitMix(pub u64);

impl SplitMix {
    /// The next value, uniform in `[0, 1)`.
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `n` joint-value vectors uniform within `ranges` (the model's
/// [`Model::variable_ranges`]), from `seed`.
pub fn samples(ranges: &[(f64, f64)], n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut g = SplitMix(seed);
    (0..n)
        .map(|_| {
            ranges
                .iter()
                .map(|&(lo, hi)| lo + (hi - lo) * g.next_f64())
                .collect()
        })
        .collect()
}

/// CPU time of the calling thread so far, in ns (`/proc/thread-self/schedstat`,
/// Linux); `None` elsewhere. Timed examples divide it by the wall time of their
/// loop to report how much of the machine they had: on a loaded machine the wall
/// time per call overstates the cost by about the inverse of that fraction.
pub fn thread_cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// The catalog with masses (`fixtures/catalogs/thesis-masses.toml`: the thesis
/// modules with link masses and inertias) for the dynamics benches.
pub const THESIS_MASSES: &str = include_str!("../../fixtures/catalogs/thesis-masses.toml");

/// The 6-DOF arm over the catalog with masses and its dynamics model (the dynamics
/// benches, `benches/dynamics.rs`, `examples/dyn_side_by_side.rs`).
pub fn arm_6r_dynamics() -> Result<(Model, modrob_kinematics::DynamicsModel), String> {
    let catalog =
        Catalog::from_toml_str(THESIS_MASSES, "thesis-masses.toml").map_err(|e| e.to_string())?;
    let aim = Aim::parse(ARM_6R).map_err(|e| format!("arm-6r.aim: {e}"))?;
    let model = Model::new(&aim, &catalog, 0).map_err(|e| e.to_string())?;
    let dynamics = modrob_kinematics::DynamicsModel::from_model(&model, &catalog)
        .map_err(|e| e.to_string())?;
    Ok((model, dynamics))
}

/// The 6-DOF IMPROV assembly `fixtures/modules/assemblies/improv-6dof.json` and its
/// dynamics model (the module database's own masses).
pub fn improv_6dof_dynamics() -> Result<modrob_kinematics::DynamicsModel, String> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let db = modrob_aim::ModuleDb::from_file(&root.join("fixtures/modules/IMPROV/modules.json"))
        .map_err(|e| e.to_string())?;
    let path = root.join("fixtures/modules/assemblies/improv-6dof.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let assembly = modrob_aim::cobra::Assembly::from_json_str(&text, "improv-6dof.json", &db)
        .map_err(|e| e.to_string())?;
    let model = modrob_kinematics::assembly::AssemblyModel::new(&db, &assembly)?;
    modrob_kinematics::DynamicsModel::from_assembly(&model, &db).map_err(|e| e.to_string())
}

/// The median over `rounds` rounds of the mean wall time per call (ns) of `f(i)`,
/// `i` in `0..calls`: the timing of the side-by-side examples.
pub fn median_ns(rounds: usize, calls: usize, mut f: impl FnMut(usize)) -> f64 {
    let mut per_call: Vec<f64> = (0..rounds.max(1))
        .map(|_| {
            let t = std::time::Instant::now();
            for i in 0..calls {
                f(i);
            }
            t.elapsed().as_secs_f64() * 1e9 / calls.max(1) as f64
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    per_call[per_call.len() / 2]
}

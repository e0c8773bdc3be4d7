//! `modrob grasp …`: grasp planning (thesis Ch. 7; Zheng & Qian 2005).

use crate::grasp2d;
use crate::grasp3d;
use crate::manipulate;

/// Flags of `modrob grasp`.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// What to compute.
    #[command(subcommand)]
    pub command: GraspCommand,
}

/// The `grasp` subcommands.
#[derive(clap::Subcommand, Debug, Clone)]
pub enum GraspCommand {
    /// Planar force closure and FC contact modes of an n-finger grasp (thesis 7.2, 7.4).
    Planar(grasp2d::PlanarArgs),
    /// Antipodal grasps: critical points of the grasping energy (thesis 7.3.1).
    Antipodal(grasp2d::AntipodalArgs),
    /// Pictures of the FC-regions of C₂ or of a θ₃-slice of C₃ (thesis Figs. 7.6, 7.10, 7.12).
    Regions(grasp2d::RegionsArgs),
    /// Dextrous manipulation planned: rolling (7.52)–(7.53) and finger gaits with the fewest relocations (thesis 7.4.5).
    Manipulate(manipulate::ManipulateArgs),
    /// 3-D frictional force closure by ray shooting (Zheng & Qian 2005, Thm. 2).
    Fc3d(grasp3d::Fc3dArgs),
    /// Antipodal two-finger grasps of a spherical-product surface (thesis 7.3.2).
    Antipodal3d(grasp3d::Antipodal3dArgs),
}

/// Runs a `grasp` subcommand.
pub fn run(args: &Args) -> Result<(), String> {
    match &args.command {
        GraspCommand::Planar(a) => grasp2d::run_planar(a),
        GraspCommand::Antipodal(a) => grasp2d::run_antipodal(a),
        GraspCommand::Regions(a) => grasp2d::run_regions(a),
        GraspCommand::Manipulate(a) => manipulate::run(a),
        GraspCommand::Fc3d(a) => grasp3d::run_fc3d(a),
        GraspCommand::Antipodal3d(a) => grasp3d::run_antipodal3d(a),
    }
}

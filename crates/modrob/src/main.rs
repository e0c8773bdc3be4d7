//! `modrob`: a thin command line over the modrob crates.
//!
//! Every subcommand reads flags or a file, calls one library function and prints
//! text for people, or JSON with `--json`. Errors go to stderr with a non-zero exit.

mod aim;
mod collide;
mod common;
mod dist;
mod draw;
mod dynamics;
mod enumerate;
mod evaluate;
mod gallery;
mod grasp;
mod grasp2d;
mod grasp3d;
mod group;
mod kin;
mod manipulate;
mod modules;
mod optimize;
mod optimize_modules;
mod patterns;
mod progress;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Design of modular reconfigurable robots and planning of their grasps.
#[derive(Parser)]
#[command(name = "modrob", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The rotation group of a link type, as a permutation group on its ports (thesis 3.2).
    Group(group::Args),
    /// Distinct joint assembly patterns on a link (thesis 4.1): counted by Pólya, listed by orbits.
    Patterns(patterns::Args),
    /// Assembly incidence matrices (thesis 4.2): show, canonical form, equivalence.
    Aim(aim::Args),
    /// Every distinct tree-structured configuration of an inventory (RobotEnumerate, thesis 4.3), or with --loops 1 every closed single loop (4.4)
    Enumerate(enumerate::Args),
    /// Grasp planning: force closure, antipodal grasps (thesis Ch. 7; Zheng & Qian 2005).
    Grasp(grasp::Args),
    /// Forward kinematics of an AIM: every link's pose in the base frame (thesis 5.1.3).
    Fk(kin::AnglesArgs),
    /// Spatial (5.26) and end-link (5.71) Jacobians of an AIM's end link.
    Jacobian(kin::AnglesArgs),
    /// Numerical inverse kinematics for the end link's origin (thesis 5.3).
    Ik(kin::IkArgs),
    /// URDF export of an AIM.
    Urdf(kin::UrdfArgs),
    /// Inverse dynamics of an AIM (a catalog with masses) or an assembly: RNEA τ, gravity torques, mass matrix.
    Dynamics(dynamics::Args),
    /// Self-collision (and, with --task, workcell obstacles) of an AIM's robot or an assembly in a posture: colliding pairs, minimum distance.
    Collide(collide::Args),
    /// MuJoCo MJCF export of an AIM (the URDF's frames, axes, limits and boxes).
    Mjcf(kin::UrdfArgs),
    /// A drawing of an AIM's robot in a posture (SVG or PNG), or with --graph its kinematic graph.
    Draw(draw::Args),
    /// A task-optimal assembly configuration (thesis Ch. 6); Example 6.6 with no arguments.
    Optimize(optimize::Args),
    /// One configuration's ACEF in detail (Def. 6.5): Φ, μ, Ψ and every task point's status and IK branches.
    Evaluate(evaluate::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Group(args) => group::run(&args),
        Command::Patterns(args) => patterns::run(&args),
        Command::Grasp(args) => grasp::run(&args),
        Command::Enumerate(args) => enumerate::run(&args),
        Command::Aim(args) => aim::run(&args),
        Command::Fk(args) => kin::run_fk(&args),
        Command::Jacobian(args) => kin::run_jacobian(&args),
        Command::Ik(args) => kin::run_ik(&args),
        Command::Urdf(args) => kin::run_urdf(&args),
        Command::Mjcf(args) => kin::run_mjcf(&args),
        Command::Dynamics(args) => dynamics::run(&args),
        Command::Collide(args) => collide::run(&args),
        Command::Draw(args) => draw::run(&args),
        Command::Optimize(args) => optimize::run(&args),
        Command::Evaluate(args) => evaluate::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("modrob: {e}");
            ExitCode::FAILURE
        }
    }
}

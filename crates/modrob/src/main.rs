//! `modrob`: a thin command line over the modrob crates.
//!
//! Every subcommand reads flags or a file, calls one library function and prints
//! text for people, or JSON with `--json`. Errors go to stderr with a non-zero exit.

mod aim;
mod common;
mod enumerate;
mod grasp;
mod grasp2d;
mod grasp3d;
mod group;
mod patterns;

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
    /// Every distinct tree-structured configuration of an inventory (RobotEnumerate, thesis 4.3).
    Enumerate(enumerate::Args),
    /// Grasp planning: force closure, antipodal grasps (thesis Ch. 7; Zheng & Qian 2005).
    Grasp(grasp::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Group(args) => group::run(&args),
        Command::Patterns(args) => patterns::run(&args),
        Command::Grasp(args) => grasp::run(&args),
        Command::Enumerate(args) => enumerate::run(&args),
        Command::Aim(args) => aim::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("modrob: {e}");
            ExitCode::FAILURE
        }
    }
}

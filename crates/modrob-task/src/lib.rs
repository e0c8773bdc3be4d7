#![doc = include_str!("../README.md")]
//!
//! ## Overview
//!
//! Task-optimal assembly configurations of modular robots (Chen 1994, Chapter 6,
//! and the future work of Chapter 8).
//!
//! - [`task`]: task specifications (6.2): working points or poses, the task
//!   evaluation criteria of 6.2.2 (manipulability `√det(JJᵀ)`, condition number,
//!   minimum singular value, conditioning index) and the total performance μ (6.1).
//! - [`modules`]: task optimisation over a CoBRA/Timor module database: Liu's
//!   assemblies of the named modules, distinct up to module symmetry, by the ACEF.
//! - [`preference`]: module assembly preferences (Def. 6.2) as rules on joint
//!   patterns and the structural preference Φ (Def. 6.3).
//! - [`acef`]: the ACEF `Ψ = Φ·μ` (Def. 6.5) with the workspace check by NIK with an
//!   iteration cap and restarts (6.4.1).
//! - [`reach`]: a sound reach bound that rules out task points before the NIK runs.
//! - [`robot`]: what the ACEF needs of a robot ([`robot::TaskRobot`]): an AIM's
//!   serial chain or an assembly of real modules from a module database.
//! - [`space`]: the structure specification (6.3), the RobotEnumerate space and the
//!   assembly strings of 6.5.1.
//! - [`search`]: search strategies behind one trait [`search::Search`]:
//!   exhaustive (the ground truth), the thesis' GA (6.5.2), simulated annealing
//!   and NSGA-II (Chapter 8's future work); all parallel (rayon) and deterministic
//!   for a seed whatever the thread count.
//! - [`escalate`]: DOF escalation (6.3.1).
//! - [`interference`]: the MAP proxy for link interference (Example 6.4) beside
//!   the self-collision check of the robot's bodies.
//! - [`load`]: the load a task asks its robot to hold (gravity, a payload) and the
//!   torque ratio `max |τ|/τ_max` of a posture (issue #22).
//! - [`spec`]: the task file (TOML).
//! - [`tolerance`]: every tolerance and default, in one place.
//!
//! Example 6.6 end to end (exhaustive):
//! ```no_run
//! use modrob_aim::Catalog;
//! use modrob_task::{acef::{Acef, WorkspaceCheck}, preference::Preference, search::{Exhaustive, Search},
//!     space::{Problem, Structure}, task::{Criterion, TaskSpec}};
//! let catalog = Catalog::thesis();
//! let acef = Acef::new(&catalog, TaskSpec::table_6_2(), Criterion::Manipulability,
//!     Preference::example_6_4(), WorkspaceCheck::default()).unwrap();
//! let problem = Problem::new(acef, &Structure::example_6_6()).unwrap();
//! let outcome = Exhaustive.run(&problem).unwrap();
//! println!("{}", outcome.best.unwrap().fitness);
//! ```

pub mod acef;
pub mod error;
pub mod escalate;
pub mod interference;
pub mod load;
pub mod modules;
pub mod obstacle;
pub mod preference;
pub mod reach;
pub mod robot;
pub mod search;
mod selfmotion;
pub mod space;
pub mod spec;
pub mod task;
pub mod tolerance;

pub use error::TaskError;

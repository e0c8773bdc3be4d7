#![doc = include_str!("../README.md")]
//!
//! ## Overview
//!
//! The modular robot as an algebraic object (Chen 1994, Chapters 2–4).
//!
//! - [`catalog`]: joint and link module types, connecting ports and the module
//!   dimensions of Section 2.3; a built-in thesis catalog and a TOML reader whose
//!   errors name the file line, the link and the port.
//! - [`symmetry`]: each link's symmetric rotation group derived from its port
//!   geometry, as a permutation group on ports (Section 3.2) and on keyed
//!   orientations (4.1.3).
//! - [`patterns`]: joint assembly patterns on one link (4.1): counted by Pólya's
//!   theorem, listed by the orbit engine, with identical or labelled joints and with
//!   the keyed orientations of limited revolute and prismatic joints.
//! - [`aim`]: the assembly incidence matrix, AIM and eAIM as one type [`Aim`]
//!   (Defs. 4.4, 4.5), and its validation against a catalog, with errors naming the
//!   row and column ([`AimError`]).
//! - [`text`]: the thesis' printout of an eAIM as a text form, read and printed.
//! - [`hashed`]: the hashed AIM (Def. 4.15, eq. 4.9), the EV-list (Def. 5.7) and
//!   dyad vectors (5.14).
//! - [`module`]: the one module model — bodies, joints between bodies, connectors
//!   with their mating rule — of which the thesis' link and joint types are
//!   instances ([`LinkType::module`], [`JointType::module`]).
//! - [`liu`]: Liu's serial assembly rules over a module database (Timor's
//!   `Science2019`), counted, listed and counted up to identical hardware.
//! - [`cobra`]: the CoBRA/Timor module database and assembly JSON, read and written.
//! - [`name`]: [`TypeName`], the shared name of a link or joint type in an AIM.
//! - [`canon`]: canonical forms and equivalence of tree-structured AIMs
//!   (Defs. 4.10, 4.12).
//! - [`loops`]: single-loop assembly configurations (4.4, Example 4.19): their
//!   canonical forms, listed and counted (Burnside over the dihedral group); an AIM
//!   with cycles is validated by [`Aim::validate_loops`] and cut into a tree by
//!   [`Aim::cut_loops`].
//!
//! ```
//! use modrob_aim::{Catalog, patterns::{PatternRequest, Labelling}};
//! let catalog = Catalog::thesis();
//! let prism = catalog.link("L").unwrap();
//! assert_eq!(prism.rotation_group().order(), 8);
//! let r = catalog.joint("R").unwrap();
//! let h = catalog.joint("H").unwrap();
//! let request = PatternRequest::new(prism, vec![r, h], Labelling::Identical).unwrap();
//! let count = request.count();
//! assert_eq!((count.distinct.to_string(), count.placements.to_string()), ("12".into(), "90".into()));
//! ```

pub mod aim;
pub mod canon;
pub mod catalog;
pub mod cobra;
pub mod enumerate;
pub mod error;
pub mod formula;
pub mod hashed;
pub mod liu;
pub mod loops;
pub mod module;
pub mod name;
pub mod patterns;
pub mod rules;
pub mod shapes;
pub mod symmetry;
pub mod text;
pub mod tolerance;
pub mod trees;

pub use aim::{Aim, End, Entry, LoopCut};
pub use name::TypeName;

pub use catalog::{Catalog, Dimensions, JointKind, JointType, LinkType, Port, SymmetrySource};
pub use error::{AimError, CatalogError, Location, PatternError};
pub use module::{Body, Connector, Gender, Mating, Module, ModuleDb, ModuleJoint};
pub use symmetry::{RotationGroup, SymmetricRotation};

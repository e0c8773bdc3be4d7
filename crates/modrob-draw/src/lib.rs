#![doc = include_str!("../README.md")]
//!
//! ## Overview
//!
//! Every picture of modrob (Chen 1994): what a designer looks at instead of
//! reading assembly incidence matrices, force-closure tests or fitness tables.
//! Each is a [`Picture`], written by one SVG writer or rasterised to PNG by
//! tiny-skia, all text in one bundled font ([`font`]).
//!
//! - [`robot`]: [`draw_robot`] draws an assembled robot in a posture, as the
//!   thesis' Figs. 4.10, 4.12–4.15, 5.12 and 5.13: every link module as its solid
//!   (the prism and cube as boxes of the catalog's dimensions, Section 2.3; a user
//!   link as the box of its ports cut by its port faces, [`solid`]), every joint
//!   module as a cylinder along its axis coloured by joint type ([`colour`]), the
//!   base marked, optional link, joint and port labels; hidden surfaces by the
//!   painter's algorithm over convex parts. Poses come from modrob-kinematics.
//! - [`assembly`]: [`assembly::draw_assembly`] draws an assembly of real modules
//!   (a CoBRA/Timor module database) in a posture, every body's geometry —
//!   boxes, cylinders, spheres and STL meshes ([`mesh`]) — at its pose, hidden
//!   surfaces by the painter's algorithm per triangle.
//! - [`graph`]: [`graph::draw_graph`] draws a kinematic graph (Section 3.5, Figs. 3.5,
//!   3.6, 4.9).
//! - [`chart`]: charts (title, labelled axes with round ticks, legend) on which
//!   [`grasp`] draws the force-closure regions of C₂, the contact-mode maps of C₃
//!   and the antipodal grasps of an object (Figs. 7.5, 7.6, 7.10, 7.12), from the
//!   data modrob-grasp computes, and [`search`] the fitness per generation of a GA
//!   (Fig. 6.10).
//! - [`manipulation`]: a planned dextrous manipulation — snapshots of hand and
//!   object (Fig. 7.16), contact trajectories over the FC-2 regions (Fig. 7.15),
//!   and an HTML player of the snapshots.
//! - [`picture`]: the flat [`Picture`] all of them produce, written as SVG
//!   ([`Picture::to_svg`]) or PNG ([`Picture::to_png`], rasterised by tiny-skia,
//!   text from the bundled DejaVu Sans Mono's outlines: no system font or graphics
//!   library), or to a file whose extension names the format ([`Picture::write`]).
//! - [`gallery`]: static, self-contained HTML pages with one card per
//!   configuration (drawing, AIM, hashed AIM, rule verdicts, scores; made by
//!   [`gallery::CardMaker`]), sortable and filterable by a small inline script.
//! - [`view`]: the iso, front and top views, in the thesis' world frame.
//!
//! Output is deterministic byte for byte: coordinates are rounded to a tenth of a
//! pixel and nothing depends on hashing or threads.
//!
//! ```
//! use modrob_aim::{Aim, Catalog};
//! use modrob_draw::{draw_robot, DrawOptions, View};
//! // A configuration of Example 4.18 at its zero posture, seen from the front.
//! let aim = Aim::parse("1 0 0 FB\n1 2 0 L\n0 1 2 L\n0 0 1 L\nR R R 0").unwrap();
//! let options = DrawOptions { view: View::Front, labels: true, ..DrawOptions::default() };
//! let picture = draw_robot(&aim, &Catalog::thesis(), 0, &[0.0; 3], &options).unwrap();
//! assert!(picture.to_svg().starts_with("<svg"));
//! assert!(picture.to_png().unwrap().starts_with(b"\x89PNG"));
//! ```

pub mod assembly;
pub mod chart;
pub mod colour;
pub mod error;
pub mod font;
pub mod gallery;
pub mod graph;
pub mod grasp;
pub mod manipulation;
/// STL meshes (moved to modrob-kinematics, which reads them for collision checks too).
pub use modrob_kinematics::mesh;
pub mod picture;
mod raster;
pub mod robot;
pub mod search;
/// Convex solids of modules (moved to modrob-kinematics, whose collision checks use
/// the same shapes).
pub use modrob_kinematics::solid;
pub mod tolerance;
pub mod view;

pub use error::DrawError;
pub use picture::{Format, Item, Picture};
pub use robot::{draw_loop, draw_posed, draw_robot, DrawOptions};
pub use view::View;

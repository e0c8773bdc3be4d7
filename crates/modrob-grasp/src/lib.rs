#![doc = include_str!("../README.md")]
//!
//! ## Overview
//!
//! Grasp planning for multifingered hands built from modules (Chen 1994, Chapter 7)
//! and the 3-D frictional force-closure test by ray shooting (Zheng & Qian 2005).
//!
//! - [`bspline`]: the one uniform cubic B-spline evaluator (eq. 7.23) that planar
//!   boundaries and spherical-product curves share.
//! - [`planar`]: planar objects, two- and n-finger force closure, contact modes,
//!   gait transition regions, antipodal grasps (thesis 7.1–7.4).
//! - [`spatial`]: 3-D contacts, linearised and exact friction cones, the ray-shooting
//!   LP, soft fingers, spherical-product surfaces (thesis 7.2.3, 7.3.2, 7.4.6; Zheng & Qian).
//!
//! This crate knows nothing of AIMs; it depends only on geometry and LP solvers.

pub mod bspline;
pub mod planar;
pub mod spatial;

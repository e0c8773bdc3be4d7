//! Shared helpers for the criterion benchmarks (see `benches/benches/`).

pub mod kin;

//! URDF export (placeholder until written).

//! The robot model, immutable once built: the chain (DH rows or general
//! placements), the bodies and their inertias, ranges, speeds, rotor inertias,
//! the closed-form IK's geometry, the drives, and the built-in robots (`presets`).
//! The constants the fast recursions use are derived here, once per robot.

pub(crate) mod bodies;
pub mod chain;
pub mod dh;
pub mod dh_table;
pub mod drives;
pub mod inertia;
pub mod opw;
pub mod presets;
pub mod robot;
pub(crate) mod spatial;
pub(crate) mod structure;

//! Built-in robots. Each preset is one file with its numbers and their
//! sources; this registry lists them. Adding a robot means adding its file
//! and one entry to [`all`].

pub mod m16ib;

use nalgebra::{Matrix3, Vector3};

use crate::math::consts::NJ;
use crate::model::inertia::Payload;
use crate::model::robot::Robot;

/// A built-in robot and what the tools need to know about it besides its model.
#[derive(Clone, Copy, Debug)]
pub struct Preset {
    /// Its name on the command line (`--robot m16ib`); also [`crate::Names::robot`].
    pub name: &'static str,
    /// What a person calls it (figure titles, log metadata).
    pub title: &'static str,
    /// The manufacturer's rated payload (kg); `lift` warns above it.
    pub rated_payload_kg: f64,
    /// The robot carrying `payload` at its flange.
    pub robot: fn(Payload) -> Robot,
    /// The default task of `m16ib lift` for this robot: where the flange starts (m, base frame)…
    pub lift_start: Vector3<f64>,
    /// … its constant orientation Q_f (base frame)…
    pub lift_orientation: Matrix3<f64>,
    /// … and the IK start guess for the first path point (rad).
    pub lift_q0: [f64; NJ],
}

/// Every preset; the first is the default robot.
pub fn all() -> [Preset; 1] {
    [m16ib::preset()]
}

/// The default robot: the report's M-16iB.
pub fn default_preset() -> Preset {
    all()[0]
}

/// The preset called `name`.
pub fn find(name: &str) -> Option<Preset> {
    all().into_iter().find(|p| p.name == name)
}

/// The preset names, comma-separated (for messages).
pub fn names() -> String {
    all().iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
}

/// What to call `robot` in titles: its preset's title when its name is a
/// preset's, else its own name.
pub fn title(robot: &Robot) -> String {
    let name = &robot.names().robot;
    find(name).map_or_else(|| name.clone(), |p| p.title.to_string())
}

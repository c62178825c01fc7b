//! Joint limits and the verdict of a trajectory against them.
//!
//! Defaults ([`Limits::from_robot`]): the robot's joint ranges and speeds
//! (for the built-in M-16iB, the report's ranges and the FANUC manual's
//! speeds: [`crate::model::presets::m16ib`]). Acceleration and motor-torque limits
//! of this robot are not public: a user supplies them in a limits file,
//! which may also override the defaults.
//!
//! The limits file is JSON; every key is optional, units are in the key:
//!
//! ```json
//! {
//!   "comment": "any JSON value, ignored",
//!   "angle_min_deg":       [-170, -125, -230, -200, -140, -450],
//!   "angle_max_deg":       [ 170,  125,  230,  200,  140,  450],
//!   "speed_deg_s":         [ 165,  165,  175,  350,  340,  520],
//!   "acceleration_deg_s2": [null, null, null, null, null, null],
//!   "torque_nm":           [ 600, 1000,  400,   80,   60,   40]
//! }
//! ```
//!
//! A key that is present replaces its default for all six joints; each entry
//! is a number or `null` (no limit for that joint). Speeds, accelerations and
//! torques are magnitudes (> 0); an angle minimum must lie below its maximum.
//! Unknown keys, a key given twice, wrong lengths, non-numbers and out-of-domain values are
//! refused with the key, the joint and the line.
//!
//! [`check_limits`] reports, for every joint and quantity that leaves its
//! limit anywhere, the worst sample: the quantity is within its limit when
//! |x| ≤ limit (angles: min ≤ θ ≤ max), so touching a limit is no violation;
//! a NaN sample exceeds every limit.

use std::collections::BTreeMap;
use std::fmt;
use std::path::Path;

use crate::io::input::{read_bounded, MAX_SETTINGS_BYTES};
use crate::io::json_table::parse_table;
use crate::math::consts::NJ;
use crate::math::error::{Error, Result};
use crate::model::robot::Robot;
use crate::timing::trajectory::Trajectory;

/// Per-joint limits in SI units; `None` = no limit.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Limits {
    /// Lowest joint angle θ_min (rad).
    pub q_min: [Option<f64>; NJ],
    /// Highest joint angle θ_max (rad).
    pub q_max: [Option<f64>; NJ],
    /// Largest |θ̇| (rad/s).
    pub qd_max: [Option<f64>; NJ],
    /// Largest |θ̈| (rad/s²).
    pub qdd_max: [Option<f64>; NJ],
    /// Largest |τ| (N·m).
    pub tau_max: [Option<f64>; NJ],
}

impl Limits {
    /// The robot's joint ranges and speeds; no acceleration or torque limits.
    pub fn from_robot(robot: &Robot) -> Limits {
        Limits {
            q_min: robot.q_min.map(Some),
            q_max: robot.q_max.map(Some),
            qd_max: robot.qd_max.map(Some),
            ..Limits::default()
        }
    }

    /// The limit array of `quantity` (for [`Quantity::Angle`], the maxima).
    pub fn of(&self, quantity: Quantity) -> &[Option<f64>; NJ] {
        match quantity {
            Quantity::Angle => &self.q_max,
            Quantity::Speed => &self.qd_max,
            Quantity::Acceleration => &self.qdd_max,
            Quantity::Torque => &self.tau_max,
        }
    }
}

/// What a limit bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Quantity {
    /// θ (rad), bounded below and above.
    Angle,
    /// θ̇ (rad/s), bounded in magnitude.
    Speed,
    /// θ̈ (rad/s²), bounded in magnitude.
    Acceleration,
    /// τ (N·m), bounded in magnitude.
    Torque,
}

impl Quantity {
    /// All four, in report order.
    pub const ALL: [Quantity; 4] = [Quantity::Angle, Quantity::Speed, Quantity::Acceleration, Quantity::Torque];

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Angle => "angle",
            Quantity::Speed => "speed",
            Quantity::Acceleration => "acceleration",
            Quantity::Torque => "torque",
        }
    }

    /// The display unit and the factor from SI to it (angles in degrees).
    pub fn unit(self) -> (&'static str, f64) {
        match self {
            Quantity::Angle => ("°", 1f64.to_degrees()),
            Quantity::Speed => ("°/s", 1f64.to_degrees()),
            Quantity::Acceleration => ("°/s²", 1f64.to_degrees()),
            Quantity::Torque => ("N·m", 1.0),
        }
    }
}

/// What a motor figure is judged against.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MotorQuantity {
    /// Peak |τ_m| against the motor's peak torque.
    PeakTorque,
    /// RMS τ_m (over the duty cycle) against the motor's rated torque.
    RmsTorque,
    /// Peak |ω_m| against the motor's top speed.
    Speed,
}

impl MotorQuantity {
    /// Lower-case name, as the JSON summary spells it.
    pub fn name(self) -> &'static str {
        match self {
            MotorQuantity::PeakTorque => "motor_peak_torque",
            MotorQuantity::RmsTorque => "motor_rms_torque",
            MotorQuantity::Speed => "motor_speed",
        }
    }
}

/// One limit of one joint or of its motor: what a verdict names and what binds
/// a motion, in the words of the messages and the sweep's table: `joint 2
/// torque`, `motor 2 peak torque`, `motor 3 rms torque`, `motor 1 speed`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Limit {
    /// A quantity of joint 1 … 6.
    Joint(usize, Quantity),
    /// A figure of motor 1 … 6.
    Motor(usize, MotorQuantity),
}

impl Limit {
    /// The joint (or the joint's motor), 1 … 6.
    pub fn joint(self) -> usize {
        match self {
            Limit::Joint(j, _) | Limit::Motor(j, _) => j,
        }
    }
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Limit::Joint(j, q) => write!(f, "joint {j} {}", q.name()),
            Limit::Motor(j, q) => {
                let what = match q {
                    MotorQuantity::PeakTorque => "peak torque",
                    MotorQuantity::RmsTorque => "rms torque",
                    MotorQuantity::Speed => "speed",
                };
                write!(f, "motor {j} {what}")
            }
        }
    }
}

/// One exceeded limit: the worst sample of one joint and quantity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Violation {
    /// Joint 1 … 6.
    pub joint: usize,
    /// What is exceeded.
    pub quantity: Quantity,
    /// The worst value, signed (SI units).
    pub peak: f64,
    /// The limit it passes, signed like `peak` (for a magnitude limit L: ±L).
    pub limit: f64,
    /// When the worst value occurs (s).
    pub t: f64,
    /// How many samples are beyond the limit.
    pub samples: usize,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (unit, k) = self.quantity.unit();
        write!(
            f,
            "joint {} {}: {:.4} {unit} at t = {} s, limit {:.4} {unit} ({} sample{} beyond)",
            self.joint,
            self.quantity.name(),
            self.peak * k,
            self.t,
            self.limit * k,
            self.samples,
            if self.samples == 1 { "" } else { "s" }
        )
    }
}

/// Worst sample beyond a bound: `beyond(x)` is how far x lies past it (> 0 = violated).
fn worst(
    traj: &Trajectory,
    x: &[nalgebra::Vector6<f64>],
    i: usize,
    beyond: impl Fn(f64) -> f64,
) -> Option<(usize, usize)> {
    let mut found: Option<(usize, f64)> = None;
    let mut samples = 0;
    for (k, v) in x.iter().enumerate().take(traj.len()) {
        // A NaN is beyond every limit: it must never hide a violation.
        let b = if v[i].is_nan() { f64::INFINITY } else { beyond(v[i]) };
        if b > 0.0 {
            samples += 1;
            if found.is_none_or(|(_, w)| b > w) {
                found = Some((k, b));
            }
        }
    }
    found.map(|(k, _)| (k, samples))
}

/// Every exceeded limit of `traj`, by joint then [`Quantity`] order. Rates,
/// accelerations or torques the trajectory lacks (empty vectors) are not checked.
pub fn check_limits(limits: &Limits, traj: &Trajectory) -> Vec<Violation> {
    let mut out = Vec::new();
    for i in 0..NJ {
        let mut push = |quantity, x: &[nalgebra::Vector6<f64>], limit: f64, beyond: &dyn Fn(f64) -> f64| {
            if let Some((k, samples)) = worst(traj, x, i, beyond) {
                let peak = x[k][i];
                let limit = if quantity == Quantity::Angle { limit } else { limit.copysign(peak) };
                out.push(Violation { joint: i + 1, quantity, peak, limit, t: traj.t[k], samples });
            }
        };
        if let Some(lo) = limits.q_min[i] {
            push(Quantity::Angle, &traj.q, lo, &|x| lo - x);
        }
        if let Some(hi) = limits.q_max[i] {
            push(Quantity::Angle, &traj.q, hi, &|x| x - hi);
        }
        for (quantity, x) in
            [(Quantity::Speed, &traj.qd), (Quantity::Acceleration, &traj.qdd), (Quantity::Torque, &traj.tau)]
        {
            if let Some(l) = limits.of(quantity)[i] {
                push(quantity, x, l, &|x| x.abs() - l);
            }
        }
    }
    out
}

/// The keys of the limits file besides `comment`.
const KEYS: [&str; 5] = ["angle_min_deg", "angle_max_deg", "speed_deg_s", "acceleration_deg_s2", "torque_nm"];

/// Reads limits-file text (see the module header) over `defaults`.
///
/// ```
/// use m16ib_core::{jobs::limits::{parse_limits, Limits}, Robot};
/// let l = parse_limits(r#"{ "torque_nm": [600, 1000, 400, null, 60, 40] }"#, Limits::from_robot(&Robot::m16ib(2.0))).unwrap();
/// assert_eq!((l.tau_max[1], l.tau_max[3]), (Some(1000.0), None));
/// assert!(parse_limits(r#"{ "torque": [1, 2, 3, 4, 5, 6] }"#, l).is_err());
/// ```
pub fn parse_limits(text: &str, defaults: Limits) -> Result<Limits> {
    let mut out = defaults;
    let mut line_of_key = BTreeMap::new();
    // A repeated key, an unknown key, a wrong length, a non-finite number: refused by `parse_table`.
    for row in parse_table(text, "limits", &KEYS)? {
        let name = row.key;
        let magnitude = !name.starts_with("angle");
        let mut values = [None; NJ];
        for (j, v) in row.values.iter().enumerate() {
            let Some(x) = *v else { continue };
            if magnitude && x <= 0.0 {
                return Err(row.error(j, format!("{x} must be > 0 (a magnitude; use null for no limit)")));
            }
            values[j] = Some(if name == "torque_nm" { x } else { x.to_radians() });
        }
        match name {
            "angle_min_deg" => out.q_min = values,
            "angle_max_deg" => out.q_max = values,
            "speed_deg_s" => out.qd_max = values,
            "acceleration_deg_s2" => out.qdd_max = values,
            _ => out.tau_max = values,
        }
        line_of_key.insert(name, row.line);
    }
    for i in 0..NJ {
        if let (Some(lo), Some(hi)) = (out.q_min[i], out.q_max[i]) {
            if lo >= hi {
                let line = line_of_key.get("angle_min_deg").or(line_of_key.get("angle_max_deg")).copied().unwrap_or(1);
                return Err(Error::parse(
                    line,
                    format!(
                        "`angle_min_deg`/`angle_max_deg`: joint {}: the minimum {:.4}° is not below the maximum {:.4}°",
                        i + 1,
                        lo.to_degrees(),
                        hi.to_degrees()
                    ),
                ));
            }
        }
    }
    Ok(out)
}

/// Reads the limits file at `path` (at most [`MAX_SETTINGS_BYTES`], 1 MiB) over `defaults`.
pub fn read_limits(path: &Path, defaults: Limits) -> Result<Limits> {
    parse_limits(&read_bounded(path, MAX_SETTINGS_BYTES)?, defaults).map_err(|e| e.in_file(path))
}

//! The drive train of each joint: a motor behind a gearbox. All figures are
//! motor-side and SI; joint i's motor turns N_i times as fast as the joint.
//!
//! | field | symbol | unit | domain |
//! |---|---|---|---|
//! | [`gear_ratio`](Drives::gear_ratio) | N | – | > 0 (ω_m = N·θ̇) |
//! | [`efficiency`](Drives::efficiency) | η | – | (0, 1] |
//! | [`rotor_inertia`](Drives::rotor_inertia) | J_m | kg·m² | ≥ 0 |
//! | [`viscous`](Drives::viscous) | B | N·m·s/rad | ≥ 0 |
//! | [`coulomb`](Drives::coulomb) | T_c | N·m | ≥ 0 |
//! | [`rated_torque`](Drives::rated_torque) | | N·m | > 0 or none |
//! | [`peak_torque`](Drives::peak_torque) | | N·m | > 0 or none |
//! | [`max_speed`](Drives::max_speed) | | rad/s | > 0 or none |
//!
//! What the motor must deliver for a joint motion is [`crate::dynamics::motor`]'s; the
//! file format is [`crate::io::drives_file`]'s. The rotor turns with the joint, so
//! its inertia reflected to the joint, N²·J_m (Pinocchio's `armature`), adds to
//! the arm's mass matrix: [`Drives::armature`], [`crate::Robot::with_armature`].

use crate::math::consts::NJ;
use crate::math::error::{Error, Result};

/// A figure's check: the file's key, its six values, the test and the domain it states.
type Check<'a> = (&'static str, &'a [f64; NJ], fn(f64) -> bool, &'static str);

/// The six drive trains of an arm (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drives {
    /// N: motor turns per joint turn.
    pub gear_ratio: [f64; NJ],
    /// η: the gearbox's efficiency.
    pub efficiency: [f64; NJ],
    /// J_m: the rotor's inertia (kg·m², motor side).
    pub rotor_inertia: [f64; NJ],
    /// B: viscous friction (N·m·s/rad, motor side).
    pub viscous: [f64; NJ],
    /// T_c: Coulomb friction (N·m, motor side).
    pub coulomb: [f64; NJ],
    /// The motor's rated (continuous) torque (N·m), against which the RMS torque is judged.
    pub rated_torque: [Option<f64>; NJ],
    /// The motor's peak torque (N·m).
    pub peak_torque: [Option<f64>; NJ],
    /// The motor's top speed (rad/s; the file gives rpm).
    pub max_speed: [Option<f64>; NJ],
}

impl Drives {
    /// Ideal gearboxes of ratios `gear_ratio`: η = 1, no rotor inertia, no
    /// friction, no motor limits.
    pub fn ideal(gear_ratio: [f64; NJ]) -> Drives {
        Drives {
            gear_ratio,
            efficiency: [1.0; NJ],
            rotor_inertia: [0.0; NJ],
            viscous: [0.0; NJ],
            coulomb: [0.0; NJ],
            rated_torque: [None; NJ],
            peak_torque: [None; NJ],
            max_speed: [None; NJ],
        }
    }

    /// The first figure outside its domain (module doc): the drives file's key,
    /// the joint (0-based) and the domain it misses.
    pub fn first_invalid(&self) -> Option<(&'static str, usize, &'static str)> {
        let positive = |x: f64| x.is_finite() && x > 0.0;
        let plain: [Check; 5] = [
            ("gear_ratio", &self.gear_ratio, positive, "must be > 0 (and finite)"),
            ("efficiency", &self.efficiency, |x| x > 0.0 && x <= 1.0, "must lie in (0, 1]"),
            ("rotor_inertia_kgm2", &self.rotor_inertia, |x| x.is_finite() && x >= 0.0, "must be ≥ 0 (and finite)"),
            ("viscous_nms_per_rad", &self.viscous, |x| x.is_finite() && x >= 0.0, "must be ≥ 0 (and finite)"),
            ("coulomb_nm", &self.coulomb, |x| x.is_finite() && x >= 0.0, "must be ≥ 0 (and finite)"),
        ];
        for (key, v, ok, domain) in plain {
            if let Some(j) = v.iter().position(|&x| !ok(x)) {
                return Some((key, j, domain));
            }
        }
        let limits = [
            ("rated_torque_nm", &self.rated_torque),
            ("peak_torque_nm", &self.peak_torque),
            ("max_speed_rpm", &self.max_speed),
        ];
        limits.into_iter().find_map(|(key, v)| {
            v.iter().position(|x| x.is_some_and(|x| !positive(x))).map(|j| (key, j, "must be > 0 (or null: no limit)"))
        })
    }

    /// Checks every figure against its domain (module doc); the error names
    /// the field as the drives file spells it and the joint.
    pub fn validate(&self) -> Result<()> {
        let value = |key: &str, j: usize| match key {
            "gear_ratio" => Some(self.gear_ratio[j]),
            "efficiency" => Some(self.efficiency[j]),
            "rotor_inertia_kgm2" => Some(self.rotor_inertia[j]),
            "viscous_nms_per_rad" => Some(self.viscous[j]),
            "coulomb_nm" => Some(self.coulomb[j]),
            "rated_torque_nm" => self.rated_torque[j],
            "peak_torque_nm" => self.peak_torque[j],
            _ => self.max_speed[j].map(|w| w * 60.0 / std::f64::consts::TAU),
        };
        match self.first_invalid() {
            Some((key, j, domain)) => {
                let v = value(key, j).map_or("null".to_string(), |v| v.to_string());
                Err(Error::invalid(key, format!("joint {}: {v}", j + 1), domain))
            }
            None => Ok(()),
        }
    }

    /// N_i²·J_m,i (kg·m²): each rotor's inertia as the joint sees it, what
    /// Pinocchio calls `armature` and adds to the diagonal of M(θ).
    pub fn armature(&self) -> [f64; NJ] {
        std::array::from_fn(|i| self.gear_ratio[i] * self.gear_ratio[i] * self.rotor_inertia[i])
    }
}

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
//!
//! Each joint's reducer ([`Reducer`], all optional: joint side, SI) carries the
//! catalogue figures of its life and limits; its life over a motion is
//! [`crate::dynamics::reducer`]'s.
//!
//! What the motor must deliver for a joint motion is [`crate::dynamics::motor`]'s; the
//! file format is [`crate::io::drives_file`]'s. The rotor turns with the joint, so
//! its inertia reflected to the joint, N²·J_m (Pinocchio's `armature`), adds to
//! the arm's mass matrix: [`Drives::armature`], [`crate::Robot::with_armature`].

use crate::math::consts::{MAX_SPEED, MAX_TORQUE, NJ};

/// The longest rated life accepted (h): 10⁹ h, some 100 000 years.
pub const MAX_LIFE_H: f64 = 1e9;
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
    /// Each joint's reducer (no figures: [`Reducer::NONE`]).
    pub reducer: [Reducer; NJ],
}

/// The two kinds of reducer whose makers publish a life formula.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReducerKind {
    /// Cycloidal (Nabtesco RV): life ∝ N_0/N_m · (T_0/T_m)^(10/3), hours of motion.
    Rv,
    /// Strain wave (Harmonic Drive CSF, CSG, CSD): life ∝ n_N/n_in · (T_N/T_av)³, hours of operation.
    Harmonic,
}

impl ReducerKind {
    /// The drives file's word for it.
    pub fn name(self) -> &'static str {
        match self {
            ReducerKind::Rv => "rv",
            ReducerKind::Harmonic => "harmonic",
        }
    }
}

/// One joint's reducer, from its catalogue (every figure optional; torques N·m at
/// the output, speeds rad/s, the drives file giving rpm).
///
/// | field | RV (Nabtesco) | strain wave (Harmonic Drive) | drives-file key |
/// |---|---|---|---|
/// | [`kind`](Reducer::kind) | `rv` | `harmonic` | `reducer_type` |
/// | [`rated_torque`](Reducer::rated_torque) | T_0, rated torque | T_N, rated torque at n_N | `reducer_rated_torque_nm` |
/// | [`rated_speed`](Reducer::rated_speed) | N_0, rated **output** speed | n_N, rated **input** speed | `reducer_rated_speed_rpm` |
/// | [`rated_life`](Reducer::rated_life) | K, rated life (h) | L_n, rated life (h) | `reducer_rated_life_h` |
/// | [`peak_torque`](Reducer::peak_torque) | allowed start/stop torque | repeated peak torque | `reducer_peak_torque_nm` |
/// | [`momentary_torque`](Reducer::momentary_torque) | momentary maximum (emergency stop) | momentary peak | `reducer_momentary_torque_nm` |
/// | [`average_torque`](Reducer::average_torque) | allowed mean load torque | T_A, limit for average torque | `reducer_average_torque_nm` |
/// | [`max_input_speed`](Reducer::max_input_speed) | allowed maximum input speed | maximum input speed | `reducer_max_input_speed_rpm` |
/// | [`average_input_speed`](Reducer::average_input_speed) | allowed average input speed | limit for average input speed | `reducer_average_input_speed_rpm` |
///
/// A life needs the first four together ([`Reducer::life_data`]); the checks need each its own figure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reducer {
    /// RV or strain wave.
    pub kind: Option<ReducerKind>,
    /// T_0 (RV) or T_N (strain wave), N·m.
    pub rated_torque: Option<f64>,
    /// N_0 at the output (RV) or n_N at the input (strain wave), rad/s.
    pub rated_speed: Option<f64>,
    /// K (RV) or L_n (strain wave), hours.
    pub rated_life: Option<f64>,
    /// The allowed peak torque while starting and stopping (RV), the repeated peak (strain wave), N·m.
    pub peak_torque: Option<f64>,
    /// The momentary (emergency-stop) torque, N·m.
    pub momentary_torque: Option<f64>,
    /// The allowed average torque (RV: mean load torque; strain wave: T_A), N·m.
    pub average_torque: Option<f64>,
    /// The allowed maximum input speed, rad/s.
    pub max_input_speed: Option<f64>,
    /// The allowed average input speed, rad/s.
    pub average_input_speed: Option<f64>,
}

/// The figures a reducer life needs: kind, rated torque, rated speed (rad/s), rated life (h).
pub type LifeData = (ReducerKind, f64, f64, f64);

impl Reducer {
    /// A joint without reducer figures.
    pub const NONE: Reducer = Reducer {
        kind: None,
        rated_torque: None,
        rated_speed: None,
        rated_life: None,
        peak_torque: None,
        momentary_torque: None,
        average_torque: None,
        max_input_speed: None,
        average_input_speed: None,
    };

    /// Whether any figure is given.
    pub fn is_given(&self) -> bool {
        *self != Reducer::NONE
    }

    /// The four figures of the life formula, when all four are given.
    pub fn life_data(&self) -> Option<LifeData> {
        Some((self.kind?, self.rated_torque?, self.rated_speed?, self.rated_life?))
    }

    /// The drives-file keys of the life figures this reducer lacks while it has others of them
    /// (a life asked for, but not computable), in file order; empty when it has all four or none.
    pub fn missing_life_keys(&self) -> Vec<&'static str> {
        let given = [
            ("reducer_type", self.kind.is_some()),
            ("reducer_rated_torque_nm", self.rated_torque.is_some()),
            ("reducer_rated_speed_rpm", self.rated_speed.is_some()),
            ("reducer_rated_life_h", self.rated_life.is_some()),
        ];
        if given.iter().all(|(_, g)| *g) || given.iter().all(|(_, g)| !*g) {
            return Vec::new();
        }
        given.iter().filter(|(_, g)| !*g).map(|(k, _)| *k).collect()
    }

    /// The figures in drives-file key order (after `reducer_type`), with their file units
    /// (rpm for speeds).
    fn numbers(&self) -> [(&'static str, Option<f64>); 8] {
        let rpm = |w: Option<f64>| w.map(|w| w * 60.0 / std::f64::consts::TAU);
        [
            ("reducer_rated_torque_nm", self.rated_torque),
            ("reducer_rated_speed_rpm", rpm(self.rated_speed)),
            ("reducer_rated_life_h", self.rated_life),
            ("reducer_peak_torque_nm", self.peak_torque),
            ("reducer_momentary_torque_nm", self.momentary_torque),
            ("reducer_average_torque_nm", self.average_torque),
            ("reducer_max_input_speed_rpm", rpm(self.max_input_speed)),
            ("reducer_average_input_speed_rpm", rpm(self.average_input_speed)),
        ]
    }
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
            reducer: [Reducer::NONE; NJ],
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
        if let Some(bad) = limits.into_iter().find_map(|(key, v)| {
            v.iter().position(|x| x.is_some_and(|x| !positive(x))).map(|j| (key, j, "must be > 0 (or null: no limit)"))
        }) {
            return Some(bad);
        }
        // Reducer figures: each > 0 where given (a rated speed or life of zero would make the
        // life zero or infinite) and within the model's bounds, in file order, then the life's
        // four figures together.
        for key in 0..8 {
            for (j, r) in self.reducer.iter().enumerate() {
                let (name, v) = r.numbers()[key];
                let (low, high, domain) = if name.ends_with("_rpm") {
                    (
                        1e-3,
                        MAX_SPEED * 60.0 / std::f64::consts::TAU,
                        "must lie in [1e-3, 9.5e6] rpm (or null: not given)",
                    )
                } else if name.ends_with("_h") {
                    (1.0, MAX_LIFE_H, "must lie in [1, 1e9] h (or null: not given)")
                } else {
                    (1e-3, MAX_TORQUE, "must lie in [1e-3, 1e15] N·m (or null: not given)")
                };
                if v.is_some_and(|x| !(low..=high).contains(&x)) {
                    return Some((name, j, domain));
                }
            }
        }
        // The averages are the maker's (exponent 10/3 for RV, 3 for strain wave): their limits need the type.
        for (j, r) in self.reducer.iter().enumerate() {
            if r.kind.is_none() && r.average_torque.is_some() {
                return Some((
                    "reducer_average_torque_nm",
                    j,
                    "needs reducer_type: the average torque is the maker's formula",
                ));
            }
            if r.kind.is_none() && r.average_input_speed.is_some() {
                return Some((
                    "reducer_average_input_speed_rpm",
                    j,
                    "needs reducer_type: the average speed is the maker's formula",
                ));
            }
        }
        self.reducer.iter().enumerate().find_map(|(j, r)| {
            r.missing_life_keys().first().map(|&k| {
                (
                    k,
                    j,
                    "is not given, and a reducer life needs reducer_type, reducer_rated_torque_nm, \
                     reducer_rated_speed_rpm and reducer_rated_life_h together (all four, or none)",
                )
            })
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
            "max_speed_rpm" => self.max_speed[j].map(|w| w * 60.0 / std::f64::consts::TAU),
            reducer => self.reducer[j].numbers().iter().find(|(k, _)| *k == reducer).and_then(|(_, v)| *v),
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

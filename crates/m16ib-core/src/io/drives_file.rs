//! The drives file (`--drives FILE`): the six drive trains ([`Drives`]) as
//! JSON, motor-side and SI, one array of six entries (joint 1 first) per key:
//!
//! ```json
//! {
//!   "comment": "any JSON value, ignored",
//!   "gear_ratio":          [ 150,   150,   120,   80,    80,    50   ],
//!   "efficiency":          [ 0.85,  0.85,  0.85,  0.8,   0.8,   0.8  ],
//!   "rotor_inertia_kgm2":  [ 2e-3,  2e-3,  1e-3,  2e-4,  2e-4,  1e-4 ],
//!   "viscous_nms_per_rad": [ 1e-3,  1e-3,  1e-3,  5e-4,  5e-4,  5e-4 ],
//!   "coulomb_nm":          [ 0.5,   0.5,   0.3,   0.1,   0.1,   0.05 ],
//!   "rated_torque_nm":     [ 12,    20,    8,     2.5,   2.5,   1.3  ],
//!   "peak_torque_nm":      [ 36,    60,    24,    7.5,   7.5,   4    ],
//!   "max_speed_rpm":       [ 4000,  4000,  4000,  5000,  5000,  5000 ],
//!   "reducer_type":        [ "rv",  "rv",  "rv",  "harmonic", "harmonic", "harmonic" ],
//!   "reducer_rated_torque_nm": [ 1270, 1270, 588, 34, 34, 17 ],
//!   "reducer_rated_speed_rpm": [ 15, 15, 15, 2000, 2000, 2000 ],
//!   "reducer_rated_life_h":    [ 6000, 6000, 6000, 7000, 7000, 7000 ]
//! }
//! ```
//!
//! `gear_ratio` is required (> 0). The others are optional: `efficiency`
//! (in (0, 1]; default 1), `rotor_inertia_kgm2`, `viscous_nms_per_rad`,
//! `coulomb_nm` (≥ 0; default 0), and the motor's limits `rated_torque_nm`,
//! `peak_torque_nm`, `max_speed_rpm` (> 0; default and `null`: no limit).
//! The reducer's ([`crate::model::drives::Reducer`], joint side): `reducer_type`
//! (`"rv"` or `"harmonic"`), `reducer_rated_torque_nm` (T_0 or T_N),
//! `reducer_rated_speed_rpm` (N_0 at the **output** for RV, n_N at the **input**
//! for harmonic), `reducer_rated_life_h` (K or L_n) — these four go together for a
//! joint, all or none — and the limits `reducer_peak_torque_nm`,
//! `reducer_momentary_torque_nm`, `reducer_average_torque_nm`,
//! `reducer_max_input_speed_rpm`, `reducer_average_input_speed_rpm` (each > 0 or
//! `null`). Only the motor's and the reducer's figures may hold `null`. An
//! unknown or repeated key, a wrong count, a value outside its domain is refused
//! with the key, the joint and the line ([`crate::io::json_table`]).

use std::path::Path;

use crate::io::input::{read_bounded, MAX_SETTINGS_BYTES};
use crate::io::json_table::parse_table_with_words;
use crate::math::consts::NJ;
use crate::math::error::{Error, Number, Result};
use crate::model::drives::{Drives, ReducerKind};

/// The keys of the drives file besides `comment`.
pub const KEYS: [&str; 17] = [
    "gear_ratio",
    "efficiency",
    "rotor_inertia_kgm2",
    "viscous_nms_per_rad",
    "coulomb_nm",
    "rated_torque_nm",
    "peak_torque_nm",
    "max_speed_rpm",
    "reducer_type",
    "reducer_rated_torque_nm",
    "reducer_rated_speed_rpm",
    "reducer_rated_life_h",
    "reducer_peak_torque_nm",
    "reducer_momentary_torque_nm",
    "reducer_average_torque_nm",
    "reducer_max_input_speed_rpm",
    "reducer_average_input_speed_rpm",
];

/// The words of `reducer_type`, in [`ReducerKind`] order.
const REDUCER_TYPES: [&str; 2] = ["rv", "harmonic"];

/// rad/s per rpm.
pub const RAD_S_PER_RPM: f64 = std::f64::consts::TAU / 60.0;

/// Reads drives-file text (see the module header).
///
/// ```
/// use m16ib_core::io::drives_file::parse_drives;
/// let d = parse_drives(r#"{ "gear_ratio": [100, 100, 80, 50, 50, 30], "max_speed_rpm": [3000, 3000, 3000, null, 3000, 3000] }"#).unwrap();
/// assert_eq!((d.efficiency[0], d.max_speed[3]), (1.0, None));
/// assert!(parse_drives(r#"{ "gear_ratio": [100, 100, 80, 50, 50, 0] }"#).is_err());
/// ```
pub fn parse_drives(text: &str) -> Result<Drives> {
    let rows = parse_table_with_words(text, "drives", &KEYS, &[("reducer_type", &REDUCER_TYPES)])?;
    let mut d = Drives::ideal([f64::NAN; NJ]);
    if !rows.iter().any(|r| r.key == "gear_ratio") {
        return Err(Error::parse(1, "the key `gear_ratio` (six motor turns per joint turn, > 0) is missing"));
    }
    for row in &rows {
        let limit = matches!(row.key, "rated_torque_nm" | "peak_torque_nm" | "max_speed_rpm")
            || row.key.starts_with("reducer_");
        let mut values = [0.0; NJ];
        for (j, v) in row.values.iter().enumerate() {
            match v {
                Some(x) => values[j] = *x,
                None if limit => {}
                None => {
                    return Err(row.error(j, "expected a number (`null` is for the motor's and reducer's figures only)"))
                }
            }
        }
        let some = |k: f64| std::array::from_fn(|j| row.values[j].map(|x| x * k));
        match row.key {
            "gear_ratio" => d.gear_ratio = values,
            "efficiency" => d.efficiency = values,
            "rotor_inertia_kgm2" => d.rotor_inertia = values,
            "viscous_nms_per_rad" => d.viscous = values,
            "coulomb_nm" => d.coulomb = values,
            "rated_torque_nm" => d.rated_torque = some(1.0),
            "peak_torque_nm" => d.peak_torque = some(1.0),
            "max_speed_rpm" => d.max_speed = some(RAD_S_PER_RPM),
            "reducer_type" => {
                let kinds = [ReducerKind::Rv, ReducerKind::Harmonic];
                (0..NJ).for_each(|j| d.reducer[j].kind = row.values[j].map(|k| kinds[k as usize]))
            }
            key => {
                let v = some(if key.ends_with("_rpm") { RAD_S_PER_RPM } else { 1.0 });
                for (j, r) in d.reducer.iter_mut().enumerate() {
                    let field = match key {
                        "reducer_rated_torque_nm" => &mut r.rated_torque,
                        "reducer_rated_speed_rpm" => &mut r.rated_speed,
                        "reducer_rated_life_h" => &mut r.rated_life,
                        "reducer_peak_torque_nm" => &mut r.peak_torque,
                        "reducer_momentary_torque_nm" => &mut r.momentary_torque,
                        "reducer_average_torque_nm" => &mut r.average_torque,
                        "reducer_max_input_speed_rpm" => &mut r.max_input_speed,
                        _ => &mut r.average_input_speed,
                    };
                    *field = v[j];
                }
            }
        }
    }
    // The domains are the model's (Drives::first_invalid), named here by key, joint and line.
    if let Some((key, j, domain)) = d.first_invalid() {
        let row = rows.iter().find(|r| r.key == key);
        return Err(match row {
            Some(r) if r.values[j].is_none() => r.error(j, domain),
            Some(r) => r.error(j, format!("{} {domain}", r.values[j].map_or("null".into(), |x| Number(x).to_string()))),
            None => Error::parse(1, format!("`{key}`: joint {}: {domain}", j + 1)),
        });
    }
    Ok(d)
}

/// Reads the drives file at `path` with [`parse_drives`].
pub fn read_drives(path: &Path) -> Result<Drives> {
    parse_drives(&read_bounded(path, MAX_SETTINGS_BYTES)?).map_err(|e| e.in_file(path))
}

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
//!   "max_speed_rpm":       [ 4000,  4000,  4000,  5000,  5000,  5000 ]
//! }
//! ```
//!
//! `gear_ratio` is required (> 0). The others are optional: `efficiency`
//! (in (0, 1]; default 1), `rotor_inertia_kgm2`, `viscous_nms_per_rad`,
//! `coulomb_nm` (≥ 0; default 0), and the motor's limits `rated_torque_nm`,
//! `peak_torque_nm`, `max_speed_rpm` (> 0; default and `null`: no limit);
//! only the limits may hold `null`. An unknown or repeated key, a wrong
//! count, a value outside its domain is refused with the key, the joint and
//! the line ([`crate::io::json_table`]).

use std::path::Path;

use crate::io::input::{read_bounded, MAX_SETTINGS_BYTES};
use crate::io::json_table::parse_table;
use crate::math::consts::NJ;
use crate::math::error::{Error, Result};
use crate::model::drives::Drives;

/// The keys of the drives file besides `comment`.
pub const KEYS: [&str; 8] = [
    "gear_ratio",
    "efficiency",
    "rotor_inertia_kgm2",
    "viscous_nms_per_rad",
    "coulomb_nm",
    "rated_torque_nm",
    "peak_torque_nm",
    "max_speed_rpm",
];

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
    let rows = parse_table(text, "drives", &KEYS)?;
    let mut d = Drives::ideal([f64::NAN; NJ]);
    if !rows.iter().any(|r| r.key == "gear_ratio") {
        return Err(Error::parse(1, "the key `gear_ratio` (six motor turns per joint turn, > 0) is missing"));
    }
    for row in &rows {
        let limit = matches!(row.key, "rated_torque_nm" | "peak_torque_nm" | "max_speed_rpm");
        let mut values = [0.0; NJ];
        for (j, v) in row.values.iter().enumerate() {
            match v {
                Some(x) => values[j] = *x,
                None if limit => {}
                None => return Err(row.error(j, "expected a number (`null` is for the motor limits only)")),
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
            _ => d.max_speed = some(RAD_S_PER_RPM),
        }
    }
    // The domains are the model's (Drives::first_invalid), named here by key, joint and line.
    if let Some((key, j, domain)) = d.first_invalid() {
        let row = rows.iter().find(|r| r.key == key);
        return Err(match row {
            Some(r) => r.error(j, format!("{} {domain}", r.values[j].map_or("null".into(), |x| x.to_string()))),
            None => Error::parse(1, format!("`{key}`: joint {}: {domain}", j + 1)),
        });
    }
    Ok(d)
}

/// Reads the drives file at `path` with [`parse_drives`].
pub fn read_drives(path: &Path) -> Result<Drives> {
    parse_drives(&read_bounded(path, MAX_SETTINGS_BYTES)?).map_err(|e| e.in_file(path))
}

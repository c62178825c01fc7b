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

use std::collections::BTreeMap;
use std::path::Path;

use crate::io::input::{read_bounded, MAX_SETTINGS_BYTES};
use crate::io::json_table::parse_table;
use crate::jobs::limits::Limits;
use crate::math::consts::NJ;
use crate::math::error::{Error, Result};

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

//! The payload file: `identify`'s `STEM.payload.json`, or one written by hand with its
//! three keys, read as a [`Payload`] at the flange.
//!
//! ```json
//! { "mass_kg": 7.0, "com_m": [0.05, -0.02, 0.12],
//!   "inertia_kgm2": [0.08, 0.06, 0.05, 0.01, -0.005, 0.004] }
//! ```
//!
//! `mass_kg` (kg), `com_m` (the centre of mass from O_7 in F_7, m) and `inertia_kgm2`
//! (about the centre of mass, F_7 axes, kg·m², in the order IXX, IYY, IZZ, IXY, IXZ, IYZ
//! of `--payload-inertia`: the tensor's entries) are needed. The other keys `identify`
//! writes are allowed and ignored, except: `format`, when given, must be `m16ib-payload`
//! and `version` 1; a file whose `physical` is `false` (an estimate no real body has) is
//! refused with its `violations`. Any other key, and any key given twice, is an error with
//! its line, as are values outside [`Payload::new`]'s bounds.

use std::path::Path;

use nalgebra::Vector3;
use serde_json::value::RawValue;

use crate::io::input::read_bounded;
use crate::io::json_table::object_entries;
use crate::math::error::{Error, Result};
use crate::model::inertia::{inertia_of_entries, Payload};

/// Largest payload file read (bytes): `identify` writes about 3 kB.
pub const MAX_PAYLOAD_FILE_BYTES: u64 = 1 << 20;

/// The keys `identify` writes beside the three read (ignored).
const IGNORED: [&str; 11] = [
    "comment",
    "robot",
    "samples",
    "std",
    "parameters",
    "parameters_std",
    "condition_number",
    "residual_rms_nm",
    "violations",
    "friction",
    "version",
];

/// The payload of a payload file's text (see the module doc).
pub fn parse_payload_file(text: &str) -> Result<Payload> {
    let entries = object_entries(text, "payload")?;
    let mut seen: Vec<(&str, usize)> = Vec::new();
    let (mut mass, mut com, mut inertia) = (None, None, None);
    let (mut physical, mut violations) = (None, String::new());
    for (key, raw, line) in &entries {
        if let Some((_, first)) = seen.iter().find(|(k, _)| k == key) {
            return Err(Error::parse(*line, format!("the key `{key}` is given twice (first on line {first})")));
        }
        seen.push((key.as_str(), *line));
        let bad = |what: &str| Error::parse(*line, format!("`{key}`: expected {what}, found `{}`", raw.get()));
        match key.as_str() {
            "mass_kg" => mass = Some(numbers::<1>(raw).ok_or_else(|| bad("a number (kg)"))?[0]),
            "com_m" => com = Some(numbers::<3>(raw).ok_or_else(|| bad("[x, y, z] (m)"))?),
            "inertia_kgm2" => {
                inertia = Some(numbers::<6>(raw).ok_or_else(|| bad("[IXX, IYY, IZZ, IXY, IXZ, IYZ] (kg·m²)"))?)
            }
            "format" => {
                if serde_json::from_str::<String>(raw.get()).ok().as_deref() != Some("m16ib-payload") {
                    return Err(bad("\"m16ib-payload\""));
                }
            }
            "physical" => {
                physical = Some((serde_json::from_str::<bool>(raw.get()).map_err(|_| bad("true or false"))?, *line))
            }
            k if IGNORED.contains(&k) => {
                if k == "version" && raw.get() != "1" {
                    return Err(bad("1 (the only version of the payload file)"));
                }
                if k == "violations" {
                    violations = serde_json::from_str::<Vec<String>>(raw.get()).unwrap_or_default().join("; ");
                }
            }
            _ => {
                return Err(Error::parse(
                    *line,
                    format!("unknown key `{key}`; a payload file has `mass_kg`, `com_m` and `inertia_kgm2`"),
                ))
            }
        }
    }
    if let Some((false, line)) = physical {
        return Err(Error::parse(
            line,
            format!(
                "the estimate is not a physical body ({}): no real payload has it; identify again on a \
                 better log, or give --mass",
                if violations.is_empty() { "\"physical\": false" } else { &violations }
            ),
        ));
    }
    let last = entries.last().map_or(1, |e| e.2);
    let missing =
        |k: &str| Error::parse(last, format!("no key `{k}`: a payload file has `mass_kg`, `com_m` and `inertia_kgm2`"));
    let mass = mass.ok_or_else(|| missing("mass_kg"))?;
    let [x, y, z] = com.ok_or_else(|| missing("com_m"))?;
    let entries = inertia.ok_or_else(|| missing("inertia_kgm2"))?;
    let line_of = |k: &str| seen.iter().find(|(s, _)| *s == k).map_or(last, |(_, l)| *l);
    let i = inertia_of_entries(entries);
    Payload::new(mass, Vector3::new(x, y, z), i).map_err(|e| {
        let key = match &e {
            Error::InvalidParameter { name: "mass", .. } => "mass_kg",
            Error::InvalidParameter { name, .. } if name.contains("centre") => "com_m",
            _ => "inertia_kgm2",
        };
        Error::parse(line_of(key), format!("`{key}`: {e}"))
    })
}

/// N finite numbers: a bare number for N = 1, else an array of N.
fn numbers<const N: usize>(raw: &RawValue) -> Option<[f64; N]> {
    let v: Vec<f64> = if N == 1 {
        vec![serde_json::from_str::<f64>(raw.get()).ok()?]
    } else {
        serde_json::from_str(raw.get()).ok()?
    };
    let a: [f64; N] = v.try_into().ok()?;
    a.iter().all(|x| x.is_finite()).then_some(a)
}

/// [`parse_payload_file`] of the file at `path` (at most [`MAX_PAYLOAD_FILE_BYTES`]).
pub fn read_payload_file(path: &Path) -> Result<Payload> {
    parse_payload_file(&read_bounded(path, MAX_PAYLOAD_FILE_BYTES)?).map_err(|e| e.in_file(path))
}

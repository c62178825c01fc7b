//! The robot file (`--robot FILE.json`): an arm by its DH table
//! ([`crate::model::dh_table`]), as JSON: no new dependency (the limits and drives
//! files are JSON too) and every tool reads and writes it.
//!
//! ```json
//! {
//!   "comment": "any JSON value, ignored",
//!   "name": "my_arm",                  optional (default "robot")
//!   "convention": "standard",          or "modified" (Craig); optional, default standard
//!   "gravity": [0, 0, -9.81],          m/s², base frame; optional
//!   "base_link": "base_link", "tip_link": "tool0",   optional names
//!   "joints": [                        exactly six, joint 1 first
//!     { "name": "joint_1", "link": "link_1",        optional
//!       "a": 0.15, "d": 0.525, "alpha_deg": -90,    m, m, ° (the report's a_i, b_i, α_i)
//!       "offset_deg": 0,                            θ_i = q_i + offset; optional, default 0
//!       "range_deg": [-170, 170],                   q_min < q_max
//!       "speed_deg_s": 165,                         > 0; optional (or null): no limit
//!       "mass": 39,                                 kg ≥ 0
//!       "com": [-0.08, 0.265, 0],                   m, in the link frame
//!       "inertia": [3.1, 3.0, 3.0] },               kg·m² about the centre of mass, link-frame axes:
//!     … ]                                           IXX, IYY, IZZ[, IXY, IXZ, IYZ]
//! }
//! ```
//!
//! The link frame is the standard convention's frame at the link's far end
//! (F_{i+1}, Corke's), the modified convention's frame on the link's own
//! joint axis (Craig's {i}). An unknown or missing key, a count other than
//! six, a non-finite number (JSON has no NaN: the text does not parse), an
//! unknown convention, a negative mass, an empty range is refused with the
//! file, the joint and the key ([`Error::RobotFile`]).

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Vector3};
use serde_json::{Map, Value};

use crate::io::input::{read_bounded, MAX_SETTINGS_BYTES};
use crate::math::consts::{G, NJ};
use crate::math::error::{Error, Result};
use crate::model::dh_table::{DhConvention, DhJoint};
use crate::model::inertia::{Inertial, Payload};
use crate::model::robot::{Names, Robot};

const TOP_KEYS: [&str; 7] = ["comment", "name", "convention", "gravity", "base_link", "tip_link", "joints"];
const JOINT_KEYS: [&str; 12] = [
    "name",
    "link",
    "a",
    "d",
    "alpha_deg",
    "offset_deg",
    "range_deg",
    "speed_deg_s",
    "mass",
    "com",
    "inertia",
    "comment",
];

/// A parsed robot file: what [`Robot::from_dh_table`] takes.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotFile {
    /// The table's convention.
    pub convention: DhConvention,
    /// Joints 1 … 6 (SI, radians).
    pub joints: [DhJoint; NJ],
    /// Gravity in the base frame (m/s²).
    pub gravity: Vector3<f64>,
    /// The names of the robot, its frames and joints.
    pub names: Names,
}

impl RobotFile {
    /// The robot carrying `payload` at F_7.
    pub fn robot(&self, payload: Payload) -> Result<Robot> {
        Robot::from_dh_table(self.convention, &self.joints, payload, self.gravity, self.names.clone())
    }
}

struct Ctx<'a> {
    file: &'a Option<PathBuf>,
    joint: Option<usize>,
}

impl Ctx<'_> {
    fn err(&self, key: &str, problem: impl Into<String>) -> Error {
        Error::RobotFile { file: self.file.clone(), joint: self.joint, key: key.into(), problem: problem.into() }
    }

    fn check_keys(&self, obj: &Map<String, Value>, allowed: &[&str]) -> Result<()> {
        match obj.keys().find(|k| !allowed.contains(&k.as_str())) {
            Some(k) => Err(self.err(k, format!("unknown key; the keys are `{}`", allowed.join("`, `")))),
            None => Ok(()),
        }
    }

    fn number(&self, obj: &Map<String, Value>, key: &str) -> Result<f64> {
        match obj.get(key) {
            None => Err(self.err(key, "missing")),
            Some(v) => self.as_number(key, v),
        }
    }

    fn as_number(&self, key: &str, v: &Value) -> Result<f64> {
        v.as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| self.err(key, format!("expected a finite number, found {v}")))
    }

    fn numbers(&self, obj: &Map<String, Value>, key: &str, counts: &[usize]) -> Result<Vec<f64>> {
        let v = obj.get(key).ok_or_else(|| self.err(key, "missing"))?;
        let want = counts.iter().map(ToString::to_string).collect::<Vec<_>>().join(" or ");
        let items =
            v.as_array().ok_or_else(|| self.err(key, format!("expected an array of {want} numbers, found {v}")))?;
        if !counts.contains(&items.len()) {
            return Err(self.err(key, format!("expected {want} numbers, found {}", items.len())));
        }
        items.iter().map(|x| self.as_number(key, x)).collect()
    }

    fn string(&self, obj: &Map<String, Value>, key: &str) -> Result<Option<String>> {
        match obj.get(key) {
            None => Ok(None),
            Some(Value::String(s)) if !s.is_empty() => Ok(Some(s.clone())),
            Some(v) => Err(self.err(key, format!("expected a non-empty string, found {v}"))),
        }
    }
}

fn joint(ctx: &Ctx, v: &Value) -> Result<(DhJoint, Option<String>, Option<String>)> {
    let obj = v.as_object().ok_or_else(|| ctx.err("joints", format!("expected an object, found {v}")))?;
    ctx.check_keys(obj, &JOINT_KEYS)?;
    let (a, d, alpha) = (ctx.number(obj, "a")?, ctx.number(obj, "d")?, ctx.number(obj, "alpha_deg")?);
    let offset = if obj.contains_key("offset_deg") { ctx.number(obj, "offset_deg")? } else { 0.0 };
    let range = ctx.numbers(obj, "range_deg", &[2])?;
    if range[0] >= range[1] {
        return Err(ctx.err("range_deg", format!("[{}, {}] must have min < max", range[0], range[1])));
    }
    let speed = match obj.get("speed_deg_s") {
        None | Some(Value::Null) => f64::INFINITY,
        Some(v) => match ctx.as_number("speed_deg_s", v)? {
            s if s > 0.0 => s.to_radians(),
            s => return Err(ctx.err("speed_deg_s", format!("{s} must be > 0 (null or absent: no limit)"))),
        },
    };
    let mass = ctx.number(obj, "mass")?;
    if mass < 0.0 {
        return Err(ctx.err("mass", format!("{mass} kg must be ≥ 0")));
    }
    let com = ctx.numbers(obj, "com", &[3])?;
    let i = ctx.numbers(obj, "inertia", &[3, 6])?;
    let (ixy, ixz, iyz) = if i.len() == 6 { (i[3], i[4], i[5]) } else { (0.0, 0.0, 0.0) };
    let inertia = Matrix3::new(i[0], ixy, ixz, ixy, i[1], iyz, ixz, iyz, i[2]);
    let joint = DhJoint {
        a,
        d,
        alpha: alpha.to_radians(),
        offset: offset.to_radians(),
        q_min: range[0].to_radians(),
        q_max: range[1].to_radians(),
        qd_max: speed,
        link: Inertial { mass, rho: Vector3::new(com[0], com[1], com[2]), inertia },
    };
    Ok((joint, ctx.string(obj, "name")?, ctx.string(obj, "link")?))
}

/// Reads robot-file text (see the module doc); `file` names it in errors.
///
/// ```
/// use m16ib_core::io::robot_file::parse_robot_file;
/// let joint = r#"{"a": 0, "d": 0, "alpha_deg": 0, "range_deg": [-180, 180], "mass": 1, "com": [0, 0, 0], "inertia": [0.1, 0.1, 0.1]}"#;
/// let text = format!(r#"{{"joints": [{}]}}"#, [joint; 6].join(","));
/// assert_eq!(parse_robot_file(&text, None).unwrap().joints.len(), 6);
/// let bad = text.replacen(r#""mass": 1"#, r#""mass": -1"#, 1);
/// assert_eq!(parse_robot_file(&bad, None).unwrap_err().to_string(), "robot file (string): joint 1: `mass`: -1 kg must be ≥ 0");
/// ```
pub fn parse_robot_file(text: &str, file: Option<&Path>) -> Result<RobotFile> {
    let file = file.map(Path::to_path_buf);
    let mut ctx = Ctx { file: &file, joint: None };
    let doc: Value = serde_json::from_str(text).map_err(|e| {
        ctx.err("JSON", format!("not a JSON robot file: {e} (JSON has no NaN or Infinity; give finite numbers)"))
    })?;
    let obj = doc.as_object().ok_or_else(|| ctx.err("JSON", "expected an object {\"joints\": [...], …}"))?;
    ctx.check_keys(obj, &TOP_KEYS)?;
    let convention = match obj.get("convention") {
        None => DhConvention::Standard,
        Some(Value::String(s)) if s == "standard" => DhConvention::Standard,
        Some(Value::String(s)) if s == "modified" => DhConvention::Modified,
        Some(v) => {
            return Err(ctx.err("convention", format!("unknown convention {v}; use \"standard\" or \"modified\"")))
        }
    };
    let gravity = match obj.get("gravity") {
        None => Vector3::new(0.0, 0.0, -G),
        Some(_) => Vector3::from_vec(ctx.numbers(obj, "gravity", &[3])?),
    };
    let items = match obj.get("joints") {
        None => return Err(ctx.err("joints", "missing")),
        Some(Value::Array(a)) if a.len() == NJ => a.clone(),
        Some(Value::Array(a)) => {
            return Err(
                ctx.err("joints", format!("expected {NJ} joints (m16ib models six-joint arms), found {}", a.len()))
            )
        }
        Some(v) => return Err(ctx.err("joints", format!("expected an array of {NJ} joint objects, found {v}"))),
    };
    let mut names = Names::default();
    if let Some(n) = ctx.string(obj, "name")? {
        names.robot = n;
    }
    if let Some(n) = ctx.string(obj, "base_link")? {
        names.base = n;
    }
    if let Some(n) = ctx.string(obj, "tip_link")? {
        names.tip = n;
    }
    let mut joints = [DhJoint {
        a: 0.0,
        d: 0.0,
        alpha: 0.0,
        offset: 0.0,
        q_min: 0.0,
        q_max: 0.0,
        qd_max: 0.0,
        link: Inertial::zero(),
    }; NJ];
    for (i, v) in items.iter().enumerate() {
        ctx.joint = Some(i + 1);
        let (j, name, link) = joint(&ctx, v)?;
        joints[i] = j;
        if let Some(n) = name {
            names.joints[i] = n;
        }
        if let Some(n) = link {
            names.links[i] = n;
        }
    }
    Ok(RobotFile { convention, joints, gravity, names })
}

/// Reads the robot file at `path` with [`parse_robot_file`].
pub fn read_robot_file(path: &Path) -> Result<RobotFile> {
    parse_robot_file(&read_bounded(path, MAX_SETTINGS_BYTES)?, Some(path))
}

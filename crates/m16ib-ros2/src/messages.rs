//! The ROS 2 message types m16ib reads and writes, as Rust structs whose fields are the
//! messages' in order (CDR encodes a message as its fields in order, no names), their
//! `ros2msg` definitions as `ros2 bag` stores them in an MCAP schema, and the check that a
//! file's schema has the fields these structs decode.
//!
//! | type | read | written |
//! |---|---|---|
//! | `trajectory_msgs/msg/JointTrajectory` | a plan (MoveIt's) | the plan, on `/joint_trajectory` |
//! | `moveit_msgs/msg/DisplayTrajectory` | each `RobotTrajectory`'s `joint_trajectory` | — |
//! | `sensor_msgs/msg/JointState` | a recorded stream | the samples, on `/joint_states` |
//! | `std_msgs/msg/String` | — | the URDF, on `/robot_description` |
//!
//! `DisplayTrajectory` is read up to its `trajectory` field (the `trajectory_start` after it,
//! a `RobotState` with collision objects whose definition differs between ROS distributions,
//! is not needed and not decoded).

use serde::{Deserialize, Serialize};

/// `builtin_interfaces/msg/Time` and `…/Duration` (the same two fields).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Time {
    /// Seconds.
    pub sec: i32,
    /// Nanoseconds, 0 … 999 999 999.
    pub nanosec: u32,
}

impl Time {
    /// The time in nanoseconds.
    pub fn nanos(&self) -> i64 {
        i64::from(self.sec) * 1_000_000_000 + i64::from(self.nanosec)
    }

    /// The time of `ns` nanoseconds (`None` beyond the 32-bit seconds' range).
    pub fn from_nanos(ns: i64) -> Option<Time> {
        let sec = i32::try_from(ns.div_euclid(1_000_000_000)).ok()?;
        Some(Time { sec, nanosec: ns.rem_euclid(1_000_000_000) as u32 })
    }
}

/// `std_msgs/msg/Header`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// The time of the data.
    pub stamp: Time,
    /// The frame the data is in.
    pub frame_id: String,
}

/// `trajectory_msgs/msg/JointTrajectoryPoint`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JointTrajectoryPoint {
    /// Joint angles (rad), in `joint_names`' order.
    pub positions: Vec<f64>,
    /// Joint rates (rad/s), or empty.
    pub velocities: Vec<f64>,
    /// Joint accelerations (rad/s²), or empty.
    pub accelerations: Vec<f64>,
    /// Joint efforts (N·m), or empty.
    pub effort: Vec<f64>,
    /// The time of the point from the trajectory's start.
    pub time_from_start: Time,
}

/// `trajectory_msgs/msg/JointTrajectory`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JointTrajectory {
    /// Its stamp: the start time (zero: now).
    pub header: Header,
    /// The joints, in the order of each point's values.
    pub joint_names: Vec<String>,
    /// The points.
    pub points: Vec<JointTrajectoryPoint>,
}

/// `sensor_msgs/msg/JointState`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JointState {
    /// Its stamp: the time of the sample.
    pub header: Header,
    /// The joints, in the order of the values.
    pub name: Vec<String>,
    /// Joint angles (rad).
    pub position: Vec<f64>,
    /// Joint rates (rad/s), or empty.
    pub velocity: Vec<f64>,
    /// Joint efforts (N·m), or empty.
    pub effort: Vec<f64>,
}

/// `std_msgs/msg/String`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StringMessage {
    /// The text.
    pub data: String,
}

/// `geometry_msgs/msg/Vector3`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// `geometry_msgs/msg/Transform`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    /// Translation (m).
    pub translation: Vector3,
    /// Rotation (`geometry_msgs/msg/Quaternion` x, y, z, w).
    pub rotation: [f64; 4],
}

/// `geometry_msgs/msg/Twist`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Twist {
    /// Linear (m/s).
    pub linear: Vector3,
    /// Angular (rad/s).
    pub angular: Vector3,
}

/// `trajectory_msgs/msg/MultiDOFJointTrajectoryPoint`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MultiDofJointTrajectoryPoint {
    /// Poses.
    pub transforms: Vec<Transform>,
    /// Velocities.
    pub velocities: Vec<Twist>,
    /// Accelerations.
    pub accelerations: Vec<Twist>,
    /// From the start.
    pub time_from_start: Time,
}

/// `trajectory_msgs/msg/MultiDOFJointTrajectory`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MultiDofJointTrajectory {
    /// Stamp.
    pub header: Header,
    /// Joints.
    pub joint_names: Vec<String>,
    /// Points.
    pub points: Vec<MultiDofJointTrajectoryPoint>,
}

/// `moveit_msgs/msg/RobotTrajectory`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RobotTrajectory {
    /// The joints' trajectory.
    pub joint_trajectory: JointTrajectory,
    /// The multi-DOF joints' (a mobile base's), not used.
    pub multi_dof_joint_trajectory: MultiDofJointTrajectory,
}

/// `moveit_msgs/msg/DisplayTrajectory` up to its `trajectory` field.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DisplayTrajectory {
    /// The robot model's name.
    pub model_id: String,
    /// The plans, in order.
    pub trajectory: Vec<RobotTrajectory>,
}

/// The separator between the definitions of a schema (`ros2 bag`'s and rosbags').
pub const SEPARATOR: &str = "================================================================================";

const HEADER: &str = "builtin_interfaces/Time stamp\nstring frame_id";
const TIME: &str = "int32 sec\nuint32 nanosec";

/// The `ros2msg` schema of `JointTrajectory` (its definition, then each type it uses).
pub fn joint_trajectory_schema() -> String {
    schema(
        "std_msgs/Header header\nstring[] joint_names\nJointTrajectoryPoint[] points",
        &[
            ("std_msgs/Header", HEADER),
            ("builtin_interfaces/Time", TIME),
            (
                "trajectory_msgs/JointTrajectoryPoint",
                "float64[] positions\nfloat64[] velocities\nfloat64[] accelerations\nfloat64[] effort\n\
                 builtin_interfaces/Duration time_from_start",
            ),
            ("builtin_interfaces/Duration", TIME),
        ],
    )
}

/// The `ros2msg` schema of `JointState`.
pub fn joint_state_schema() -> String {
    schema(
        "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort",
        &[("std_msgs/Header", HEADER), ("builtin_interfaces/Time", TIME)],
    )
}

/// The `ros2msg` schema of `std_msgs/String`.
pub fn string_schema() -> String {
    schema("string data", &[])
}

fn schema(top: &str, uses: &[(&str, &str)]) -> String {
    let mut s = top.to_string();
    s.push('\n');
    for (name, def) in uses {
        s += &format!("{SEPARATOR}\nMSG: {name}\n{def}\n");
    }
    s
}

/// The fields (type, name) of one definition of a `ros2msg` schema: comments, blank lines
/// and constants left out, the package of a type dropped (`std_msgs/Header` → `Header`),
/// bounds of strings and arrays dropped (`float64[<=3]` → `float64[]`).
pub fn fields(definition: &str) -> Vec<(String, String)> {
    definition
        .lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .filter(|l| !l.is_empty())
        .filter_map(|l| {
            let mut parts = l.split_whitespace();
            let (ty, name) = (parts.next()?, parts.next()?);
            if name.contains('=') || parts.next().is_some_and(|p| p.starts_with('=')) {
                return None; // a constant
            }
            let base = ty.rsplit('/').next().unwrap_or(ty);
            let base = match base.find('[') {
                Some(i) => format!("{}[]", base[..i].split("<=").next().unwrap_or(&base[..i])),
                None => base.split("<=").next().unwrap_or(base).to_string(),
            };
            Some((base, name.to_string()))
        })
        .collect()
}

/// The definitions of a schema: the message's own, then each `MSG: pkg/Type` section by
/// its type's last name.
pub fn sections(schema: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for (k, part) in schema.split(SEPARATOR).enumerate() {
        let part = part.trim_start_matches(['\r', '\n']);
        if k == 0 {
            out.push((String::new(), part.to_string()));
            continue;
        }
        let (first, rest) = part.split_once('\n').unwrap_or((part, ""));
        let name = first.trim().strip_prefix("MSG:").unwrap_or("").trim();
        out.push((name.rsplit('/').next().unwrap_or(name).to_string(), rest.to_string()));
    }
    out
}

/// Whether definition `def` begins with the fields `want` (type, name), and which differs.
pub fn begins_with(def: &str, want: &[(&str, &str)]) -> Result<(), String> {
    let got = fields(def);
    for (k, (ty, name)) in want.iter().enumerate() {
        match got.get(k) {
            Some((t, n)) if t == ty && n == name => {}
            Some((t, n)) => return Err(format!("field {} is `{t} {n}`, expected `{ty} {name}`", k + 1)),
            None => return Err(format!("has {} fields, expected `{ty} {name}` as field {}", got.len(), k + 1)),
        }
    }
    Ok(())
}

//! Reading a rosbag2 MCAP file: the joint motion of one topic, matched by joint name to a
//! robot's joints.
//!
//! The file is read linearly, record by record (the mcap crate's message stream: chunks
//! decompressed, CRCs checked), so a bag whose summary is missing or damaged still reads up
//! to its damage, which is then an error. The topic is `--topic`'s, or the only one of a
//! supported type (else the candidates are listed with their types and message counts).
//! Each message's schema must be `ros2msg` with the fields m16ib decodes, its encoding
//! `cdr` (little- or big-endian plain CDR).
//!
//! - `JointTrajectory`: the `index`-th message (default the last) is the plan: each point's
//!   `time_from_start`, `positions`, and `velocities` and `accelerations` when every point
//!   has them.
//! - `DisplayTrajectory`: the `index`-th `RobotTrajectory` over the topic's messages, in
//!   order (default the last), its `joint_trajectory` as above.
//! - `JointState`: every message is a sample at its header stamp (at its log time when
//!   every stamp is zero: an unstamped stream), `position`, and `effort` (the measured
//!   torque) when the messages carry it (all of them, or none). A recorded `velocity` is checked but not used: the rates come from the
//!   positions, as from any sampled motion.
//!
//! Times start at 0 at the first sample and must increase. Joints the robot lacks are
//! ignored (and named); a robot joint missing from a message is an error naming it. Every
//! error names the topic, the message's index on it and the field.

use std::path::Path;

use byteorder::{BigEndian, LittleEndian};
use m16ib_core::math::consts::{MAX_ANGLE, MAX_DURATION, MAX_POINTS, MAX_SPEED, NJ};
use m16ib_core::{Error, Result, Trajectory};
use nalgebra::Vector6;
use serde::de::DeserializeOwned;

use crate::messages::{begins_with, sections, DisplayTrajectory, JointState, JointTrajectory};

/// Largest bag read (bytes).
pub const MAX_BAG_BYTES: u64 = 4 << 30;

/// Most joint names a message may carry.
pub const MAX_NAMES: usize = 4096;

/// The message types m16ib reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `trajectory_msgs/msg/JointTrajectory`.
    JointTrajectory,
    /// `moveit_msgs/msg/DisplayTrajectory`.
    DisplayTrajectory,
    /// `sensor_msgs/msg/JointState`.
    JointState,
}

impl Kind {
    /// Every kind.
    pub const ALL: [Kind; 3] = [Kind::JointTrajectory, Kind::DisplayTrajectory, Kind::JointState];

    /// The ROS 2 type name.
    pub fn type_name(self) -> &'static str {
        match self {
            Kind::JointTrajectory => "trajectory_msgs/msg/JointTrajectory",
            Kind::DisplayTrajectory => "moveit_msgs/msg/DisplayTrajectory",
            Kind::JointState => "sensor_msgs/msg/JointState",
        }
    }

    fn of(type_name: &str) -> Option<Kind> {
        // `ros2 bag` names types pkg/msg/Type; some writers pkg/Type.
        let short = type_name.replace("/msg/", "/");
        Kind::ALL.into_iter().find(|k| k.type_name().replace("/msg/", "/") == short)
    }

    /// Whether a schema has the fields this kind's struct decodes, in order.
    fn check_schema(self, schema: &str) -> std::result::Result<(), String> {
        let sections = sections(schema);
        let def = |name: &str| sections.iter().find(|(n, _)| n == name).map(|(_, d)| d.as_str());
        let top = sections.first().map_or("", |(_, d)| d.as_str());
        let header = [("Header", "header")];
        let point = [
            ("float64[]", "positions"),
            ("float64[]", "velocities"),
            ("float64[]", "accelerations"),
            ("float64[]", "effort"),
            ("Duration", "time_from_start"),
        ];
        let trajectory = [("Header", "header"), ("string[]", "joint_names"), ("JointTrajectoryPoint[]", "points")];
        let checks: Vec<Check<'_>> = match self {
            Kind::JointState => vec![(
                "",
                top,
                vec![
                    header[0],
                    ("string[]", "name"),
                    ("float64[]", "position"),
                    ("float64[]", "velocity"),
                    ("float64[]", "effort"),
                ],
            )],
            Kind::JointTrajectory => vec![
                ("", top, trajectory.to_vec()),
                ("JointTrajectoryPoint", def("JointTrajectoryPoint").unwrap_or(""), point.to_vec()),
            ],
            Kind::DisplayTrajectory => vec![
                ("", top, vec![("string", "model_id"), ("RobotTrajectory[]", "trajectory")]),
                (
                    "RobotTrajectory",
                    def("RobotTrajectory").unwrap_or(""),
                    vec![
                        ("JointTrajectory", "joint_trajectory"),
                        ("MultiDOFJointTrajectory", "multi_dof_joint_trajectory"),
                    ],
                ),
                ("JointTrajectory", def("JointTrajectory").unwrap_or(""), trajectory.to_vec()),
                ("JointTrajectoryPoint", def("JointTrajectoryPoint").unwrap_or(""), point.to_vec()),
                (
                    "MultiDOFJointTrajectory",
                    def("MultiDOFJointTrajectory").unwrap_or(""),
                    vec![
                        ("Header", "header"),
                        ("string[]", "joint_names"),
                        ("MultiDOFJointTrajectoryPoint[]", "points"),
                    ],
                ),
                (
                    "MultiDOFJointTrajectoryPoint",
                    def("MultiDOFJointTrajectoryPoint").unwrap_or(""),
                    vec![
                        ("Transform[]", "transforms"),
                        ("Twist[]", "velocities"),
                        ("Twist[]", "accelerations"),
                        ("Duration", "time_from_start"),
                    ],
                ),
            ],
        };
        for (name, def, want) in checks {
            begins_with(def, &want).map_err(|e| {
                let what = if name.is_empty() { self.type_name().to_string() } else { format!("its {name}") };
                format!("the schema of {what} {e}")
            })?;
        }
        Ok(())
    }
}

/// A section of a schema to check: its name (empty: the message's own), its definition and
/// the fields it must begin with.
type Check<'a> = (&'a str, &'a str, Vec<(&'a str, &'a str)>);

/// What to read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BagSpec<'a> {
    /// The topic (default: the only one of a supported type).
    pub topic: Option<&'a str>,
    /// The plan on a trajectory topic, 0-based (default: the last).
    pub index: Option<usize>,
}

/// The motion read from a bag.
#[derive(Clone, Debug, PartialEq)]
pub struct BagMotion {
    /// t (from 0 at the first sample), dt (their mean step), q, and qd, qdd when given.
    pub traj: Trajectory,
    /// The measured joint torques (a `JointState` stream's `effort`), or empty.
    pub effort: Vec<Vector6<f64>>,
    /// The topic read.
    pub topic: String,
    /// Its type.
    pub kind: Kind,
    /// The plan read and how many the topic holds (trajectory topics).
    pub plan: Option<(usize, usize)>,
    /// The time of the first sample (ns; a stream's first stamp, a plan's header stamp).
    pub start_ns: i64,
    /// Joints in the messages that the robot lacks (ignored).
    pub ignored_joints: Vec<String>,
}

/// One topic's messages as the stream gave them.
struct Topic {
    name: String,
    type_name: String,
    schema_encoding: String,
    schema: Vec<u8>,
    message_encoding: String,
    /// Log time and data of each message (the data of a topic m16ib does not read dropped).
    messages: Vec<(u64, Vec<u8>)>,
}

fn invalid(what: impl ToString, reason: impl Into<String>) -> Error {
    Error::invalid("bag", what, reason)
}

/// The motion of the file at `path` (a rosbag2 `.mcap` file, or a bag folder holding one).
pub fn read_bag(path: &Path, joints: &[String; NJ], spec: &BagSpec<'_>) -> Result<BagMotion> {
    let file = if path.is_dir() { bag_file_in(path)? } else { path.to_path_buf() };
    m16ib_core::io::input::refuse_special(&file)?;
    let bytes = std::fs::metadata(&file)
        .map_err(|source| Error::Io { action: "read", path: file.clone(), source })
        .and_then(|m| {
            if m.len() > MAX_BAG_BYTES {
                Err(invalid(file.display(), format!("is larger than {} GiB", MAX_BAG_BYTES >> 30)))
            } else {
                std::fs::read(&file).map_err(|source| Error::Io { action: "read", path: file.clone(), source })
            }
        })?;
    parse_bag(&bytes, joints, spec).map_err(|e| match e {
        Error::InvalidParameter { name: "bag", value, reason } if value == "the file" => {
            Error::InvalidParameter { name: "bag", value: file.display().to_string(), reason }
        }
        Error::InvalidParameter { name: "bag", value, reason } => {
            Error::InvalidParameter { name: "bag", value: format!("{}: {value}", file.display()), reason }
        }
        other => other,
    })
}

/// The one `.mcap` file of a bag folder.
fn bag_file_in(dir: &Path) -> Result<std::path::PathBuf> {
    let io = |source| Error::Io { action: "read", path: dir.to_path_buf(), source };
    let mut found: Vec<_> = std::fs::read_dir(dir)
        .map_err(io)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "mcap"))
        .collect();
    found.sort();
    match found.len() {
        1 => Ok(found.remove(0)),
        0 => Err(invalid(dir.display(), "is a folder without a .mcap file (a bag of another storage?)")),
        n => Err(invalid(dir.display(), format!("holds {n} .mcap files (a split bag): give one of them"))),
    }
}

/// The motion of a rosbag2 MCAP file's bytes (see the module doc).
pub fn parse_bag(bytes: &[u8], joints: &[String; NJ], spec: &BagSpec<'_>) -> Result<BagMotion> {
    if bytes.len() < 8 || &bytes[..8] != b"\x89MCAP0\r\n" {
        return Err(invalid("the file", "is not an MCAP file (a rosbag2 bag in MCAP storage, ROS 2 Iron's default)"));
    }
    // Every chunk's CRC checked (a chunk damaged in its messages is an error, not other numbers).
    let stream = mcap::MessageStream::new_with_options(bytes, mcap::read::Options::ValidateChunkCrcs.into())
        .map_err(|e| invalid("the file", format!("is not a readable MCAP file: {e}")))?;
    let mut topics: Vec<Topic> = Vec::new();
    for (k, m) in stream.enumerate() {
        let m = m.map_err(|e| match e {
            mcap::McapError::UnsupportedCompression(c) => invalid(
                "the file",
                format!(
                    "has chunks compressed with `{c}`, which m16ib does not read (zstd and uncompressed chunks \
                     are read): recompress it, e.g. `mcap compress --compression zstd`"
                ),
            ),
            e => invalid("the file", format!("is damaged after {k} messages: {e}")),
        })?;
        let ch = &m.channel;
        let type_of = ch.schema.as_ref().map_or("", |s| s.name.as_str());
        let at = match topics.iter().position(|t| t.name == ch.topic && t.type_name == type_of) {
            Some(i) => i,
            None => {
                let (type_name, schema_encoding, schema) = match &ch.schema {
                    Some(s) => (s.name.clone(), s.encoding.clone(), s.data.to_vec()),
                    None => (String::new(), String::new(), Vec::new()),
                };
                topics.push(Topic {
                    name: ch.topic.clone(),
                    type_name,
                    schema_encoding,
                    schema,
                    message_encoding: ch.message_encoding.clone(),
                    messages: Vec::new(),
                });
                topics.len() - 1
            }
        };
        let keep = Kind::of(&topics[at].type_name).is_some();
        if topics[at].messages.len() >= MAX_POINTS {
            return Err(invalid(format!("topic {}", ch.topic), format!("has more than {MAX_POINTS} messages")));
        }
        topics[at].messages.push((m.log_time, if keep { m.data.into_owned() } else { Vec::new() }));
    }
    let topic = choose(&topics, spec.topic)?;
    let kind = Kind::of(&topic.type_name).ok_or_else(|| {
        invalid(
            format!("topic {}", topic.name),
            format!(
                "is of type {}; m16ib reads {}",
                if topic.type_name.is_empty() { "(no schema)" } else { &topic.type_name },
                supported()
            ),
        )
    })?;
    let on = |k: usize| format!("topic {}, message {k}", topic.name);
    if topic.schema_encoding != "ros2msg" {
        return Err(invalid(
            format!("topic {}", topic.name),
            format!(
                "has a schema encoded as `{}`; m16ib reads `ros2msg` schemas (`ros2 bag`'s)",
                topic.schema_encoding
            ),
        ));
    }
    if topic.message_encoding != "cdr" {
        return Err(invalid(
            format!("topic {}", topic.name),
            format!("has messages encoded as `{}`; ROS 2 messages are `cdr`", topic.message_encoding),
        ));
    }
    let schema = std::str::from_utf8(&topic.schema)
        .map_err(|_| invalid(format!("topic {}", topic.name), "has a schema that is not UTF-8 text"))?;
    kind.check_schema(schema).map_err(|e| invalid(format!("topic {}", topic.name), e))?;

    let mut motion = match kind {
        Kind::JointState => {
            let states: Vec<(u64, JointState)> = topic
                .messages
                .iter()
                .enumerate()
                .map(|(k, (log, data))| decode::<JointState>(data).map(|m| (*log, m)).map_err(|e| invalid(on(k), e)))
                .collect::<Result<_>>()?;
            from_states(&topic.name, &states, joints)?
        }
        Kind::JointTrajectory | Kind::DisplayTrajectory => {
            let mut plans: Vec<(usize, JointTrajectory)> = Vec::new();
            for (k, (_, data)) in topic.messages.iter().enumerate() {
                if kind == Kind::JointTrajectory {
                    plans.push((k, decode::<JointTrajectory>(data).map_err(|e| invalid(on(k), e))?));
                } else {
                    let d = decode::<DisplayTrajectory>(data).map_err(|e| invalid(on(k), e))?;
                    plans.extend(d.trajectory.into_iter().map(|r| (k, r.joint_trajectory)));
                }
            }
            let count = plans.len();
            if count == 0 {
                return Err(invalid(
                    format!("topic {}", topic.name),
                    "holds no plan (its messages' `trajectory` arrays are empty)",
                ));
            }
            let index = spec.index.unwrap_or(count - 1);
            if index >= count {
                return Err(invalid(
                    format!("topic {}", topic.name),
                    format!("holds {count} plan(s); --index {index} is beyond them (0 … {})", count.saturating_sub(1)),
                ));
            }
            let (k, plan) = &plans[index];
            let mut m = from_plan(&on(*k), plan, joints)?;
            m.plan = Some((index, count));
            m
        }
    };
    motion.topic = topic.name.clone();
    motion.kind = kind;
    Ok(motion)
}

fn supported() -> String {
    Kind::ALL.map(Kind::type_name).join(", ")
}

/// The topic named, or the only one of a supported type.
fn choose<'t>(topics: &'t [Topic], wanted: Option<&str>) -> Result<&'t Topic> {
    let list = |ts: &[&Topic]| {
        ts.iter()
            .map(|t| {
                format!(
                    "{} ({}, {} messages)",
                    t.name,
                    if t.type_name.is_empty() { "no schema" } else { &t.type_name },
                    t.messages.len()
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    let all: Vec<&Topic> = topics.iter().collect();
    if let Some(name) = wanted {
        return topics.iter().find(|t| t.name == name).ok_or_else(|| {
            Error::invalid(
                "topic",
                name,
                format!("is not in the bag; its topics: {}", if all.is_empty() { "none".into() } else { list(&all) }),
            )
        });
    }
    let candidates: Vec<&Topic> = topics.iter().filter(|t| Kind::of(&t.type_name).is_some()).collect();
    match candidates.len() {
        1 => Ok(candidates[0]),
        0 => Err(invalid(
            "the file",
            format!(
                "has no topic of a type m16ib reads ({}); its topics: {}",
                supported(),
                if all.is_empty() { "none".into() } else { list(&all) }
            ),
        )),
        _ => Err(invalid(
            "the file",
            format!("has several topics m16ib could read: {}; choose one with --topic", list(&candidates)),
        )),
    }
}

/// A message of `data`: the 4-byte encapsulation header (plain CDR, little- or big-endian),
/// then the CDR body.
fn decode<T: DeserializeOwned>(data: &[u8]) -> std::result::Result<T, String> {
    if data.len() < 4 {
        return Err(format!("is {} bytes long, shorter than the CDR header", data.len()));
    }
    let body = &data[4..];
    let result = match (data[0], data[1]) {
        (0, 1) => cdr_encoding::from_bytes::<T, LittleEndian>(body),
        (0, 0) => cdr_encoding::from_bytes::<T, BigEndian>(body),
        (a, b) => {
            return Err(format!(
                "has the encapsulation {a:#04x} {b:#04x}; m16ib reads plain CDR (0x00 0x00 or 0x00 0x01)"
            ))
        }
    };
    result.map(|(m, _)| m).map_err(|e| format!("cannot be decoded as its type: {e}"))
}

/// The first ten names, and how many more.
pub fn short_list(names: &[String]) -> String {
    let mut s = names.iter().take(10).cloned().collect::<Vec<_>>().join(", ");
    if names.len() > 10 {
        s += &format!(" and {} more", names.len() - 10);
    }
    s
}

/// Where each robot joint is in a message's names, and the names the robot lacks.
fn match_names(names: &[String], joints: &[String; NJ], at: &str, field: &str) -> Result<([usize; NJ], Vec<String>)> {
    if names.len() > MAX_NAMES {
        return Err(invalid(at, format!("`{field}` has {} joint names; at most {MAX_NAMES} are read", names.len())));
    }
    let mut index = [0; NJ];
    for (i, j) in joints.iter().enumerate() {
        let found: Vec<usize> = names.iter().enumerate().filter(|(_, n)| *n == j).map(|(k, _)| k).collect();
        match found.as_slice() {
            [k] => index[i] = *k,
            [] => {
                return Err(invalid(
                    at,
                    format!(
                        "`{field}` lacks the robot's joint `{j}` ({})",
                        if names.is_empty() {
                            "it names no joint".to_string()
                        } else {
                            format!("it has {}", short_list(names))
                        }
                    ),
                ))
            }
            _ => return Err(invalid(at, format!("`{field}` names `{j}` {} times", found.len()))),
        }
    }
    let ignored = names.iter().filter(|n| !joints.contains(n)).cloned().collect();
    Ok((index, ignored))
}

/// The six values of `values` at `index` (`None` when the array is empty: not given).
fn pick(
    values: &[f64],
    index: &[usize; NJ],
    names: usize,
    at: &str,
    field: &str,
    bound: f64,
) -> Result<Option<Vector6<f64>>> {
    if values.is_empty() {
        return Ok(None);
    }
    if values.len() != names {
        return Err(invalid(at, format!("`{field}` has {} values for {names} joint names", values.len())));
    }
    let v = Vector6::from_fn(|i, _| values[index[i]]);
    if let Some(i) = (0..NJ).find(|&i| v[i].is_nan() || v[i].abs() > bound) {
        return Err(invalid(
            at,
            format!("`{field}[{}]` (joint {}) is {}: not a finite value within ±{bound:e}", index[i], i + 1, v[i]),
        ));
    }
    Ok(Some(v))
}

/// All of them, or none (a column given by some samples only is dropped).
fn all_or_none(v: Vec<Option<Vector6<f64>>>) -> Vec<Vector6<f64>> {
    if v.iter().all(Option::is_some) {
        v.into_iter().flatten().collect()
    } else {
        Vec::new()
    }
}

fn times_checked(t_ns: &[i64], at: impl Fn(usize) -> String, field: &str) -> Result<Vec<f64>> {
    for k in 1..t_ns.len() {
        if t_ns[k] <= t_ns[k - 1] {
            return Err(invalid(
                at(k),
                format!("`{field}` {} ns does not increase (the message before: {} ns)", t_ns[k], t_ns[k - 1]),
            ));
        }
    }
    let t0 = t_ns.first().copied().unwrap_or(0);
    let span = (t_ns.last().copied().unwrap_or(0) - t0) as f64 * 1e-9;
    if span > MAX_DURATION {
        return Err(invalid(
            at(t_ns.len() - 1),
            format!("`{field}`: the samples span {span:e} s; at most {MAX_DURATION:e} s are read"),
        ));
    }
    Ok(t_ns.iter().map(|&t| (t - t0) as f64 * 1e-9).collect())
}

fn trajectory(t: Vec<f64>, q: Vec<Vector6<f64>>, qd: Vec<Vector6<f64>>, qdd: Vec<Vector6<f64>>) -> Trajectory {
    let n = t.len();
    let dt = if n > 1 { (t[n - 1] - t[0]) / (n - 1) as f64 } else { 0.0 };
    Trajectory { dt, t, q, qd, qdd, ..Default::default() }
}

fn from_plan(at: &str, plan: &JointTrajectory, joints: &[String; NJ]) -> Result<BagMotion> {
    let (index, ignored_joints) = match_names(&plan.joint_names, joints, at, "joint_names")?;
    let names = plan.joint_names.len();
    if plan.points.len() < 2 {
        return Err(invalid(at, format!("`points` holds {} point(s); a motion needs at least 2", plan.points.len())));
    }
    let (mut q, mut qd, mut qdd, mut t_ns) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (p, point) in plan.points.iter().enumerate() {
        let f = |name: &str| format!("points[{p}].{name}");
        let pos = pick(&point.positions, &index, names, at, &f("positions"), MAX_ANGLE)?
            .ok_or_else(|| invalid(at, format!("`{}` is empty", f("positions"))))?;
        q.push(pos);
        qd.push(pick(&point.velocities, &index, names, at, &f("velocities"), MAX_SPEED)?);
        qdd.push(pick(&point.accelerations, &index, names, at, &f("accelerations"), 1e12)?);
        if point.time_from_start.nanosec >= 1_000_000_000 {
            return Err(invalid(
                at,
                format!("`{}` has {} ns", f("time_from_start.nanosec"), point.time_from_start.nanosec),
            ));
        }
        t_ns.push(point.time_from_start.nanos());
    }
    let t = times_checked(&t_ns, |p| format!("{at}, points[{p}]"), "time_from_start")?;
    let (qd, qdd) = (all_or_none(qd), all_or_none(qdd));
    let (qd, qdd) = if qd.is_empty() || qdd.is_empty() { (Vec::new(), Vec::new()) } else { (qd, qdd) };
    Ok(BagMotion {
        traj: trajectory(t, q, qd, qdd),
        effort: Vec::new(),
        topic: String::new(),
        kind: Kind::JointTrajectory,
        plan: None,
        start_ns: plan.header.stamp.nanos() + t_ns[0],
        ignored_joints,
    })
}

fn from_states(topic: &str, states: &[(u64, JointState)], joints: &[String; NJ]) -> Result<BagMotion> {
    if states.len() < 2 {
        return Err(invalid(
            format!("topic {topic}"),
            format!("holds {} message(s); a motion needs at least 2", states.len()),
        ));
    }
    let (mut q, mut effort, mut t_ns) = (Vec::new(), Vec::new(), Vec::new());
    let mut ignored_joints: Vec<String> = Vec::new();
    for (k, (_, s)) in states.iter().enumerate() {
        let at = format!("topic {topic}, message {k}");
        let (index, ignored) = match_names(&s.name, joints, &at, "name")?;
        for n in ignored {
            if !ignored_joints.contains(&n) {
                ignored_joints.push(n);
            }
        }
        let names = s.name.len();
        q.push(
            pick(&s.position, &index, names, &at, "position", MAX_ANGLE)?
                .ok_or_else(|| invalid(&at, "`position` is empty"))?,
        );
        pick(&s.velocity, &index, names, &at, "velocity", MAX_SPEED)?; // checked, not used
        effort.push(pick(&s.effort, &index, names, &at, "effort", 1e15)?);
        if s.header.stamp.nanosec >= 1_000_000_000 {
            return Err(invalid(at, format!("`header.stamp.nanosec` is {}", s.header.stamp.nanosec)));
        }
        t_ns.push(s.header.stamp.nanos());
    }
    // Unstamped streams (every stamp zero) are timed by their log times.
    let field = if t_ns.iter().all(|&t| t == 0) {
        t_ns = states.iter().map(|(log, _)| i64::try_from(*log).unwrap_or(i64::MAX)).collect();
        "log time (every header stamp is zero)"
    } else {
        "header.stamp"
    };
    if let (Some(with), Some(without)) =
        (effort.iter().position(Option::is_some), effort.iter().position(Option::is_none))
    {
        return Err(invalid(
            format!("topic {topic}, message {without}"),
            format!("`effort` is empty while message {with} carries it: a measured torque needs it in every message"),
        ));
    }
    let t = times_checked(&t_ns, |k| format!("topic {topic}, message {k}"), field)?;
    Ok(BagMotion {
        traj: trajectory(t, q, Vec::new(), Vec::new()),
        effort: all_or_none(effort),
        topic: String::new(),
        kind: Kind::JointState,
        plan: None,
        start_ns: t_ns[0],
        ignored_joints,
    })
}

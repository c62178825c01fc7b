//! Writing a trajectory as a rosbag2 MCAP file, as `ros2 bag` writes one (the `ros2`
//! profile, `ros2msg` schemas, `cdr` messages, each channel's `offered_qos_profiles`, the
//! `rosbag2` metadata record), so that `ros2 bag play`, rosbags and Foxglove read it:
//!
//! - `/joint_trajectory`: the plan as one `trajectory_msgs/msg/JointTrajectory` at t = 0 (its
//!   header stamp 0: "start when received"), a point per sample with positions, velocities,
//!   accelerations, effort = the computed joint torques, and `time_from_start` = t_k;
//! - `/joint_states`: each sample as a `sensor_msgs/msg/JointState` stamped t_k (position,
//!   velocity, effort);
//! - `/robot_description`: the URDF as a `std_msgs/msg/String` at t = 0, offered
//!   transient-local (as `robot_state_publisher` offers it) so that late subscribers get it.
//!
//! Times run from 0 (the bag's log times are nanoseconds from 0, not from the epoch); the
//! joints are the robot's names, the values SI.

use std::collections::BTreeMap;
use std::io::Cursor;

use byteorder::LittleEndian;
use m16ib_core::math::consts::NJ;
use m16ib_core::{Error, Result, Trajectory};
use serde::Serialize;

use crate::messages::{
    joint_state_schema, joint_trajectory_schema, string_schema, Header, JointState, JointTrajectory,
    JointTrajectoryPoint, StringMessage, Time,
};

/// The topics written, in order.
pub const TOPICS: [&str; 3] = ["/robot_description", "/joint_trajectory", "/joint_states"];

/// A QoS profile as rosbag2 (metadata version 9) writes it.
fn qos(depth: u32, durability: &str) -> String {
    format!(
        "- history: keep_last\n  depth: {depth}\n  reliability: reliable\n  durability: {durability}\n  deadline:\n    sec: 0\n    nsec: 0\n  lifespan:\n    sec: 0\n    nsec: 0\n  liveliness: automatic\n  liveliness_lease_duration:\n    sec: 0\n    nsec: 0\n  avoid_ros_namespace_conventions: false"
    )
}

/// CDR little-endian with its encapsulation header.
fn cdr<T: Serialize>(message: &T) -> Result<Vec<u8>> {
    let body = cdr_encoding::to_vec::<T, LittleEndian>(message)
        .map_err(|e| Error::invalid("ros2", "a message", format!("could not be encoded: {e}")))?;
    let mut out = vec![0, 1, 0, 0];
    out.extend_from_slice(&body);
    Ok(out)
}

fn time(t: f64) -> Result<Time> {
    let ns = (t * 1e9).round();
    if !(ns.is_finite() && ns.abs() < 2.1e18) {
        return Err(Error::invalid("ros2", format!("t = {t} s"), "is not a time a ROS 2 message can hold"));
    }
    Time::from_nanos(ns as i64).ok_or_else(|| Error::invalid("ros2", format!("t = {t} s"), "is beyond ±68 years"))
}

fn mcap_error(e: mcap::McapError) -> Error {
    Error::invalid("ros2", "the bag", format!("could not be written: {e}"))
}

/// The bytes of `file_name`, a rosbag2 MCAP file of `traj` (its q, qd, qdd, τ; t from 0)
/// for the robot with joint names `joints` and URDF `urdf` (see the module doc).
pub fn to_ros2_mcap(traj: &Trajectory, joints: &[String; NJ], urdf: &str, file_name: &str) -> Result<Vec<u8>> {
    let n = traj.len();
    if n == 0 || traj.q.len() != n || traj.qd.len() != n || traj.qdd.len() != n || traj.tau.len() != n {
        return Err(Error::invalid("ros2", format!("{n} samples"), "needs t, q, qd, qdd and tau at every sample"));
    }
    let names: Vec<String> = joints.to_vec();
    let t0 = traj.t[0];
    let stamps: Vec<Time> = traj.t.iter().map(|&t| time(t - t0)).collect::<Result<_>>()?;
    let row = |v: &nalgebra::Vector6<f64>| v.iter().copied().collect::<Vec<f64>>();

    let mut w = mcap::WriteOptions::new()
        .profile("ros2")
        .library(format!("m16ib {}", env!("CARGO_PKG_VERSION")))
        .compression(None)
        .create(Cursor::new(Vec::new()))
        .map_err(mcap_error)?;
    let schemas = [
        ("std_msgs/msg/String", string_schema()),
        ("trajectory_msgs/msg/JointTrajectory", joint_trajectory_schema()),
        ("sensor_msgs/msg/JointState", joint_state_schema()),
    ];
    let profiles = [qos(1, "transient_local"), qos(1, "volatile"), qos(100, "volatile")];
    let mut channels = [0u16; 3];
    for (k, ((name, schema), profile)) in schemas.iter().zip(&profiles).enumerate() {
        let id = w.add_schema(name, "ros2msg", schema.as_bytes()).map_err(mcap_error)?;
        let meta = BTreeMap::from([("offered_qos_profiles".to_string(), profile.clone())]);
        channels[k] = w.add_channel(id, TOPICS[k], "cdr", &meta).map_err(mcap_error)?;
    }
    let mut counts = [0u64; 3];
    let mut put = |w: &mut mcap::Writer<Cursor<Vec<u8>>>, c: usize, stamp: Time, data: &[u8]| -> Result<()> {
        let ns = u64::try_from(stamp.nanos()).unwrap_or(0);
        let header = mcap::records::MessageHeader {
            channel_id: channels[c],
            sequence: counts[c] as u32,
            log_time: ns,
            publish_time: ns,
        };
        counts[c] += 1;
        w.write_to_known_channel(&header, data).map_err(mcap_error)
    };
    put(&mut w, 0, Time::default(), &cdr(&StringMessage { data: urdf.to_string() })?)?;
    let plan = JointTrajectory {
        header: Header::default(),
        joint_names: names.clone(),
        points: (0..n)
            .map(|k| JointTrajectoryPoint {
                positions: row(&traj.q[k]),
                velocities: row(&traj.qd[k]),
                accelerations: row(&traj.qdd[k]),
                effort: row(&traj.tau[k]),
                time_from_start: stamps[k],
            })
            .collect(),
    };
    put(&mut w, 1, Time::default(), &cdr(&plan)?)?;
    for (k, &stamp) in stamps.iter().enumerate() {
        let state = JointState {
            header: Header { stamp, frame_id: String::new() },
            name: names.clone(),
            position: row(&traj.q[k]),
            velocity: row(&traj.qd[k]),
            effort: row(&traj.tau[k]),
        };
        put(&mut w, 2, stamp, &cdr(&state)?)?;
    }
    let end = stamps[n - 1].nanos();
    let yaml = bag_metadata(file_name, end, &counts, &schemas.map(|(s, _)| s), &profiles);
    w.write_metadata(&mcap::records::Metadata {
        name: "rosbag2".into(),
        metadata: BTreeMap::from([("serialized_metadata".to_string(), yaml)]),
    })
    .map_err(mcap_error)?;
    w.finish().map_err(mcap_error)?;
    Ok(w.into_inner().into_inner())
}

/// The `metadata.yaml` of a bag of this one file (rosbag2's version 9).
fn bag_metadata(file: &str, end_ns: i64, counts: &[u64; 3], types: &[&str; 3], profiles: &[String; 3]) -> String {
    let total: u64 = counts.iter().sum();
    let duration = end_ns + 1;
    let mut y = String::from("rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: mcap\n");
    y += &format!("  duration:\n    nanoseconds: {duration}\n  starting_time:\n    nanoseconds_since_epoch: 0\n");
    y += &format!("  message_count: {total}\n  topics_with_message_count:\n");
    for k in 0..3 {
        let indented: String = profiles[k].lines().map(|l| format!("\n        {l}")).collect();
        y += &format!(
            "    - message_count: {}\n      topic_metadata:\n        name: {}\n        type: {}\n        serialization_format: cdr\n        offered_qos_profiles:{indented}\n        type_description_hash: ''\n",
            counts[k], TOPICS[k], types[k]
        );
    }
    y += &format!(
        "  compression_format: ''\n  compression_mode: ''\n  relative_file_paths:\n    - {file:?}\n  files:\n    - path: {file:?}\n      starting_time:\n        nanoseconds_since_epoch: 0\n      duration:\n        nanoseconds: {duration}\n      message_count: {total}\n  custom_data: ~\n  ros_distro: ''\n"
    );
    y
}

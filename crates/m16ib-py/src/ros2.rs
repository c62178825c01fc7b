//! ROS 2 bags: `m16ib.read_bag` and `Trajectory.write_ros2` ([`m16ib_ros2`]).

use std::path::PathBuf;

use m16ib_core::io::output;
use m16ib_core::io::urdf_export::to_urdf_string;
use m16ib_ros2::{read_bag as core_read_bag, to_ros2_mcap, BagSpec};
use pyo3::prelude::*;

use crate::core_error;
use crate::robot::PyRobot;
use crate::trajectory::{default_robot, frozen_rows, PyTrajectory};

/// The joint motion of a ROS 2 bag (rosbag2's MCAP storage: a .mcap file or its bag folder),
/// as the CLI's `--bag` reads it: a trajectory_msgs/JointTrajectory plan (points'
/// time_from_start, positions, and velocities and accelerations when given), a
/// moveit_msgs/DisplayTrajectory's RobotTrajectory, or a sensor_msgs/JointState stream
/// (header stamps, positions, effort as the measured torque). Joints are matched to the
/// robot's by name; joints it lacks are ignored. Times start at 0.
///
/// Args:
///     path: the bag (str or os.PathLike).
///     topic: the topic; default the only one of a type m16ib reads.
///     robot: the `Robot` whose joint names are matched. Default the built-in M-16iB (2 kg).
///     index: the plan on a trajectory topic, 0-based; default the last.
///     resample: resample at this period (s) first (natural cubic spline in time).
///
/// Returns:
///     A `Trajectory`: t, q (qd, qdd when the plan gives them), `tau_measured` for a
///     stream with effort. Uneven times are kept (`dynamics` differentiates them as they are).
///
/// Raises:
///     ValueError: not an MCAP bag, a damaged chunk, no or several candidate topics, a
///         message that cannot be decoded or lacks a robot joint (the message names the
///         topic, the message and the field).
///     OSError: the file cannot be read.
#[pyfunction]
#[pyo3(signature = (path, topic = None, robot = None, index = None, resample = None))]
pub fn read_bag(
    py: Python<'_>,
    path: PathBuf,
    topic: Option<String>,
    robot: Option<PyRef<'_, PyRobot>>,
    index: Option<usize>,
    resample: Option<f64>,
) -> PyResult<PyTrajectory> {
    let robot = match &robot {
        Some(r) => r.robot.clone(),
        None => default_robot()?,
    };
    let spec = BagSpec { topic: topic.as_deref(), index };
    let joints = robot.names().joints.clone();
    let (traj, measured) = py
        .detach(|| {
            let m = core_read_bag(&path, &joints, &spec)?;
            match resample {
                Some(dt) => m16ib_core::timing::resample::resample(&m.traj, &m.effort, dt),
                None => Ok((m.traj, m.effort)),
            }
        })
        .map_err(core_error)?;
    let mut out = PyTrajectory::new(py, Some(robot), traj)?;
    if !measured.is_empty() {
        out.tau_measured = Some(frozen_rows(py, &measured)?);
    }
    Ok(out)
}

#[pymethods]
impl PyTrajectory {
    /// Writes the trajectory as a ROS 2 bag (rosbag2's MCAP storage, the CLI's
    /// STEM.ros2.mcap) atomically: the plan as a trajectory_msgs/JointTrajectory on
    /// /joint_trajectory, each sample as a sensor_msgs/JointState on /joint_states, and the
    /// robot's URDF on /robot_description; the robot's joint names, SI, times from 0.
    ///
    /// Raises:
    ///     ValueError: the trajectory has no qd, qdd or tau (`dynamics` gives them).
    ///     OSError: the file cannot be written.
    fn write_ros2(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let robot = self.robot_or_default()?;
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let traj = self.inner();
        py.detach(|| {
            let bytes = to_ros2_mcap(traj, &robot.names().joints, &to_urdf_string(&robot), &name)?;
            output::write_atomic(&path, &bytes)
        })
        .map_err(core_error)
    }
}

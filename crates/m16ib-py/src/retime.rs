//! `m16ib.retime`: the core's [`retime`] (TOPP-RA along a trajectory's path).

use m16ib_core::jobs::retime::{retime as core_retime, RetimeSpec};
use pyo3::prelude::*;

use crate::core_error;
use crate::drives::PyDrives;
use crate::options::{count, limits_arg, real};
use crate::trajectory::PyTrajectory;

/// The fastest motion along the path of `traj`, by TOPP-RA (Pham & Pham 2018),
/// as `m16ib retime`: the joint path through its samples (a natural cubic
/// spline at chord-length knots), from rest to rest, under the joint speed,
/// acceleration and torque limits and, with drives, the motors' speed and
/// peak torque. The GIL is released while it runs.
///
/// Args:
///     traj: a `Trajectory` (its q; its robot unless `robot` is given).
///     limits: None (the robot's ranges and speeds), a dict with the limits
///         file's keys (angle_min_deg, angle_max_deg, speed_deg_s,
///         acceleration_deg_s2, torque_nm) or a path to a limits file.
///     drives: a `Drives` (motor speed and peak torque limits; the result gains
///         tau_motor and speed_motor). Default None.
///     grid: TOPP-RA grid intervals (2 … 12800). Default: doubled from 100
///         until the duration changes by less than 0.1 %.
///     dt: the largest output sample period (s). Default: the input's dt.
///     robot: the `Robot`. Default the trajectory's own.
///
/// Returns:
///     A `Trajectory` sampled uniformly from 0 to its `duration`, with qd,
///     qdd and tau.
///
/// Raises:
///     ValueError: a bad argument or limits file, a path with a repeated
///         point or a cusp, limits no motion meets (named).
#[pyfunction]
#[pyo3(signature = (traj, limits = None, drives = None, grid = None, dt = None, robot = None))]
pub fn retime(
    py: Python<'_>,
    traj: PyRef<'_, PyTrajectory>,
    limits: Option<&Bound<'_, PyAny>>,
    drives: Option<PyRef<'_, PyDrives>>,
    grid: Option<&Bound<'_, PyAny>>,
    dt: Option<&Bound<'_, PyAny>>,
    robot: Option<PyRef<'_, crate::robot::PyRobot>>,
) -> PyResult<PyTrajectory> {
    let robot = match &robot {
        Some(r) => r.robot.clone(),
        None => traj.robot_or_default()?,
    };
    let limits = limits_arg(py, &robot, limits)?;
    let grid = grid.map(|g| count(g, "grid")).transpose()?;
    let input = traj.inner();
    let dt = dt.map(|d| real(d, "dt")).transpose()?.unwrap_or(input.dt);
    let drives = drives.map(|d| d.drives);
    let spec = RetimeSpec { grid, dt };
    let r = py.detach(|| core_retime(&robot, input, &limits, drives.as_ref(), &spec)).map_err(core_error)?;
    PyTrajectory::with_drives(py, robot, r.traj, drives)
}

//! `m16ib.lift` and `m16ib.Trajectory`: the core's [`lift`] and its result,
//! written by the core's own writers so the files are byte-identical to the CLI's.

use std::path::PathBuf;

use m16ib_core::lift::LiftSpec;
use m16ib_core::robot::NJ;
use m16ib_core::summary::Summary;
use m16ib_core::{csv, output, trj, Payload, Robot, Trajectory};
use nalgebra::Vector6;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{matrix3, new_array, vector3, vector6};
use crate::core_error;
use crate::options::{ik_options, rate_method, real};

/// A sampled joint trajectory with its torques, as `lift` returns it.
///
/// Arrays (read-only numpy views of the trajectory; copy them to modify):
/// t (N,) time (s) from 0; q (N, 6) joint angles θ (rad); qd (N, 6) rates θ̇
/// (rad/s); qdd (N, 6) accelerations θ̈ (rad/s²); tau (N, 6) motor torques τ
/// (N·m); ik_iterations (N,) IK iterations per sample.
#[pyclass(name = "Trajectory", module = "m16ib", frozen)]
pub struct PyTrajectory {
    traj: Trajectory,
    robot: Robot,
    /// (N,) t_k = k·dt (s).
    #[pyo3(get)]
    t: Py<PyArray1<f64>>,
    /// (N, 6) joint angles θ (rad).
    #[pyo3(get)]
    q: Py<PyArray2<f64>>,
    /// (N, 6) joint rates θ̇ (rad/s).
    #[pyo3(get)]
    qd: Py<PyArray2<f64>>,
    /// (N, 6) joint accelerations θ̈ (rad/s²).
    #[pyo3(get)]
    qdd: Py<PyArray2<f64>>,
    /// (N, 6) motor torques τ (N·m), positive about each joint's z axis.
    #[pyo3(get)]
    tau: Py<PyArray2<f64>>,
    /// (N,) IK iterations per sample.
    #[pyo3(get)]
    ik_iterations: Py<PyArray1<u64>>,
}

/// A read-only (N, 6) array of `rows`.
fn frozen_rows<'py>(py: Python<'py>, rows: &[Vector6<f64>]) -> PyResult<Py<PyArray2<f64>>> {
    let flat: Vec<f64> = rows.iter().flat_map(|r| r.iter().copied()).collect();
    let a = new_array(py, &[rows.len(), NJ], flat)?.cast_into::<PyArray2<f64>>()?;
    a.readwrite().make_nonwriteable();
    Ok(a.unbind())
}

impl PyTrajectory {
    fn new(py: Python<'_>, robot: Robot, traj: Trajectory) -> PyResult<Self> {
        let t = PyArray1::from_slice(py, &traj.t);
        t.readwrite().make_nonwriteable();
        let it = PyArray1::from_iter(py, traj.ik_iterations.iter().map(|&k| k as u64));
        it.readwrite().make_nonwriteable();
        Ok(PyTrajectory {
            t: t.unbind(),
            q: frozen_rows(py, &traj.q)?,
            qd: frozen_rows(py, &traj.qd)?,
            qdd: frozen_rows(py, &traj.qdd)?,
            tau: frozen_rows(py, &traj.tau)?,
            ik_iterations: it.unbind(),
            traj,
            robot,
        })
    }
}

#[pymethods]
impl PyTrajectory {
    /// Sample period dt (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.traj.dt
    }

    fn __len__(&self) -> usize {
        self.traj.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<m16ib.Trajectory: {} samples, dt = {} s, payload {} kg>",
            self.traj.len(),
            self.traj.dt,
            self.robot.payload().mass
        )
    }

    /// The report's `.trj` text: a header line (point count, dt) then one
    /// line per sample of the six joint angles (rad, %5.9f) and the tool command 1.
    fn to_trj_string(&self) -> String {
        trj::to_trj_string(&self.traj)
    }

    /// The CSV text: header `t,q1..q6,qd1..qd6,qdd1..qdd6,tau1..tau6`, SI
    /// units, every value the shortest decimal that reads back to the same float.
    fn to_csv_string(&self) -> String {
        csv::to_csv_string(&self.traj)
    }

    /// Writes `to_trj_string()` to `path` atomically (a temporary file beside it, then a rename).
    ///
    /// Raises:
    ///     OSError: the file cannot be written.
    fn write_trj(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let text = trj::to_trj_string(&self.traj);
        py.detach(|| output::write_atomic(&path, text.as_bytes())).map_err(core_error)
    }

    /// Writes `to_csv_string()` to `path` atomically; the same bytes as the CLI's lift.csv.
    ///
    /// Raises:
    ///     OSError: the file cannot be written.
    fn write_csv(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let text = csv::to_csv_string(&self.traj);
        py.detach(|| output::write_atomic(&path, text.as_bytes())).map_err(core_error)
    }

    /// Per joint: peak |τ| and when, peak |θ̇| against the speed limit, and the
    /// smallest margin to the joint range, as a printable table.
    fn summary(&self) -> String {
        Summary::new(&self.robot, &self.traj).to_string()
    }

    /// True when every joint speed is within its limit and every angle within its range.
    fn within_limits(&self) -> bool {
        Summary::new(&self.robot, &self.traj).within_limits()
    }
}

/// The report's job: plan the lift of a block along a straight line and compute its torques.
///
/// Samples the path p(t) = start + height·s(t)·direction, s(t) = t/T −
/// sin(2πt/T)/(2π), at constant orientation; solves each sample's IK
/// warm-started from the previous one (the first from q0); gets θ̇ and θ̈;
/// runs the Newton–Euler recursions with the block as payload.
///
/// Args:
///     mass: block mass (kg), ≥ 0. Default 2.0.
///     height: distance H travelled (m), ≥ 0. Default 0.2.
///     time: duration T (s), > 0. Default 10.0.
///     dt: sample period (s); time/dt must be whole. Default 0.04 (251 samples).
///     start: (3,) start point of O_7 in the base frame (m). Default (−0.2, 0.6, 0.38).
///     direction: (3,) unit direction of motion, base frame. Default (0, 0, 1).
///     orientation: (3, 3) constant rotation Q_f of F_7 in the base frame.
///         Default the report's [[0, −1, 0], [0, 0, 1], [−1, 0, 0]].
///     q0: (6,) IK start guess for the first sample (rad). Default REPORT_Q0.
///     rates: 'exact' (θ̇ = J⁻¹ẋ, θ̈ = J⁻¹(ẍ − J̇θ̇)), 'finite-difference' or
///         'finite-difference-filtered' (the Annex's). Default 'exact'.
///     **options: the IK options of `Robot.ik` (orientation_task, position_task,
///         step, null_space_gain, max_iterations, position_tolerance, orientation_tolerance).
///
/// Returns:
///     A `Trajectory`.
///
/// Raises:
///     ValueError: a bad argument (the message names it), a singular Jacobian
///         or an IK branch jump on the path.
///     IkError: a path point cannot be reached.
#[pyfunction]
#[pyo3(signature = (mass = None, height = None, time = None, dt = None, *, start = None, direction = None, orientation = None, q0 = None, rates = None, **options))]
#[pyo3(
    text_signature = "(mass=2.0, height=0.2, time=10.0, dt=0.04, *, start=(-0.2, 0.6, 0.38), direction=(0.0, 0.0, 1.0), orientation=None, q0=None, rates='exact', **options)"
)]
#[allow(clippy::too_many_arguments)]
pub fn lift(
    py: Python<'_>,
    mass: Option<&Bound<'_, PyAny>>,
    height: Option<&Bound<'_, PyAny>>,
    time: Option<&Bound<'_, PyAny>>,
    dt: Option<&Bound<'_, PyAny>>,
    start: Option<&Bound<'_, PyAny>>,
    direction: Option<&Bound<'_, PyAny>>,
    orientation: Option<&Bound<'_, PyAny>>,
    q0: Option<&Bound<'_, PyAny>>,
    rates: Option<&Bound<'_, PyAny>>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyTrajectory> {
    let mut spec = LiftSpec::default();
    let mass = mass.map(|m| real(m, "mass")).transpose()?.unwrap_or(2.0);
    if let Some(h) = height {
        spec.path.height = real(h, "height")?;
    }
    if let Some(t) = time {
        spec.path.duration = real(t, "time")?;
    }
    if let Some(d) = dt {
        spec.path.dt = real(d, "dt")?;
    }
    if let Some(s) = start {
        spec.path.start = vector3(s, "start")?;
    }
    if let Some(d) = direction {
        spec.path.direction = vector3(d, "direction")?;
    }
    if let Some(o) = orientation {
        spec.path.orientation = matrix3(o, "orientation")?;
    }
    if let Some(q) = q0 {
        spec.q0 = vector6(q, "q0")?;
    }
    if let Some(r) = rates {
        spec.rates = rate_method(r)?;
    }
    spec.ik = ik_options(options, "lift", &[])?;
    let robot = Robot::m16ib_with_payload(Payload::point(mass).map_err(core_error)?);
    let traj = py.detach(|| m16ib_core::lift::lift(&robot, &spec)).map_err(core_error)?;
    PyTrajectory::new(py, robot, traj)
}

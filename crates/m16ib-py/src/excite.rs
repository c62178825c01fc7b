//! `m16ib.excite`: the core's [`excite`], the motion for payload identification.

use m16ib_core::jobs::dynamics::{dynamics, SampleRates};
use m16ib_core::jobs::excite::{excite as core_excite, to_json_string, Excitation, ExciteSpec};
use nalgebra::Vector6;
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::arrays::{value_error, vector6};
use crate::core_error;
use crate::options::limits_arg;
use crate::robot::PyRobot;
use crate::trajectory::{default_robot, frozen_rows, PyTrajectory};

/// The excitation `excite` found: its trajectory, Fourier coefficients and condition numbers.
#[pyclass(name = "Excitation", module = "m16ib", frozen)]
pub struct PyExcitation {
    excitation: Excitation,
    spec: ExciteSpec,
    trajectory: Py<PyTrajectory>,
}

#[pymethods]
impl PyExcitation {
    /// The motion over one period: a `Trajectory` with t, q, qd, qdd and the robot's tau.
    #[getter]
    fn trajectory(&self, py: Python<'_>) -> Py<PyTrajectory> {
        self.trajectory.clone_ref(py)
    }

    /// √(λ_max/λ_min) of the stacked payload regressor over the samples.
    #[getter]
    fn condition_number(&self) -> f64 {
        self.excitation.condition_number
    }

    /// The same for each random coefficient set of the same basis and limits, ascending.
    #[getter]
    fn random_condition_numbers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.excitation.random_condition_numbers)
    }

    /// (N, 6) a_il (rad/s), harmonic l = 1 … N in row l − 1.
    #[getter]
    fn a(&self, py: Python<'_>) -> PyResult<Py<numpy::PyArray2<f64>>> {
        frozen_rows(py, &self.excitation.a)
    }

    /// (N, 6) b_il (rad/s).
    #[getter]
    fn b(&self, py: Python<'_>) -> PyResult<Py<numpy::PyArray2<f64>>> {
        frozen_rows(py, &self.excitation.b)
    }

    /// (6,) θ_i,0, the series' constant term (rad).
    #[getter]
    fn offset<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.excitation.offset.as_slice())
    }

    /// The limit the motion's scale reached: (joint 1 … 6, 'angle' | 'speed' | 'acceleration').
    #[getter]
    fn binding(&self) -> (usize, &'static str) {
        (self.excitation.binding.0 + 1, self.excitation.binding.1.name())
    }

    /// `m16ib excite`'s excite.fourier.json as a string.
    fn to_json(&self) -> PyResult<String> {
        to_json_string(&self.excitation, &self.spec).map_err(core_error)
    }

    fn __repr__(&self) -> String {
        format!(
            "Excitation(condition_number={:.6}, random median={:.6}, samples={})",
            self.excitation.condition_number,
            self.excitation.random_median(),
            self.excitation.traj.len()
        )
    }
}

/// The motion to run on the robot for payload identification, as `m16ib excite`: per
/// joint a finite Fourier series (Swevers et al., IEEE T-RA 1997) starting and ending at
/// rest at `q0`, within the joint ranges, speeds and the limits' accelerations, its
/// coefficients chosen to minimise the condition number of the stacked payload regressor.
/// The GIL is released while it runs.
///
/// Args:
///     robot: the `Robot` (its payload sets the trajectory's tau only). Default the
///         built-in M-16iB with 2 kg.
///     period: the period and duration (s). Default 10.
///     harmonics: harmonics per joint (2 … 20). Default 5.
///     q0: (6,) the rest pose (rad). Default zeros.
///     joints: the joints that move, 1-based. Default (4, 5, 6), the wrist.
///     limits: None (the robot's ranges and speeds), a dict with the limits file's
///         keys or a path to a limits file (acceleration_deg_s2 bounds the motion).
///     seed: seed of the random coefficients the optimiser starts from. Default 1.
///     dt: the largest sample period (s). Default 0.01.
///
/// Returns:
///     An `Excitation` (`.trajectory`, `.condition_number`, `.random_condition_numbers`).
///
/// Raises:
///     ValueError: a bad argument (named), limits that bound no moving joint.
#[pyfunction]
#[pyo3(signature = (robot = None, *, period = 10.0, harmonics = 5, q0 = None, joints = None, limits = None, seed = 1, dt = 0.01))]
#[allow(clippy::too_many_arguments, reason = "the Python keyword arguments of excite")]
pub fn excite(
    py: Python<'_>,
    robot: Option<PyRef<'_, PyRobot>>,
    period: f64,
    harmonics: usize,
    q0: Option<&Bound<'_, PyAny>>,
    joints: Option<Vec<i64>>,
    limits: Option<&Bound<'_, PyAny>>,
    seed: u64,
    dt: f64,
) -> PyResult<PyExcitation> {
    let robot = match &robot {
        Some(r) => r.robot.clone(),
        None => default_robot()?,
    };
    let limits = limits_arg(py, &robot, limits)?;
    let mut moving = [false; 6];
    for j in joints.unwrap_or_else(|| vec![4, 5, 6]) {
        match usize::try_from(j) {
            Ok(i @ 1..=6) => moving[i - 1] = true,
            _ => return Err(value_error("joints", format!("must be joints 1 … 6, got {j}"))),
        }
    }
    let spec = ExciteSpec {
        period,
        harmonics,
        q0: q0.map(|q| vector6(q, "q0")).transpose()?.unwrap_or_else(Vector6::zeros),
        joints: moving,
        dt,
        seed,
        ..Default::default()
    };
    let (excitation, traj) = py
        .detach(|| {
            let e = core_excite(&robot, &spec, &limits)?;
            let traj = dynamics(&robot, &e.traj, SampleRates::Given)?;
            Ok((e, traj))
        })
        .map_err(core_error)?;
    let trajectory = Py::new(py, PyTrajectory::with_drives(py, robot, traj, None)?)?;
    Ok(PyExcitation { excitation, spec, trajectory })
}

//! `m16ib.identify_payload`: the core's payload identification from logged torques,
//! and its result `m16ib.PayloadEstimate`.

use m16ib_core::jobs::identify::{identification_rates, identify_payload as identify, IdentifySpec, PayloadEstimate};
use m16ib_core::{Payload, NJ};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::arrays::{new_array, rows3, rows_n6, value_error};
use crate::core_error;
use crate::payload::PyPayload;
use crate::robot::PyRobot;

/// The payload identified from a log (`identify_payload`): SI units, the centre of mass and
/// the inertia in the flange frame F7, each figure with one standard deviation.
#[pyclass(name = "PayloadEstimate", module = "m16ib", frozen)]
pub struct PyPayloadEstimate {
    estimate: PayloadEstimate,
}

#[pymethods]
impl PyPayloadEstimate {
    /// Mass (kg).
    #[getter]
    fn mass(&self) -> f64 {
        self.estimate.mass
    }

    /// (3,) centre of mass from O7 (m).
    #[getter]
    fn com<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.estimate.com.as_slice())
    }

    /// (3, 3) inertia about the centre of mass (kg·m²).
    #[getter]
    fn inertia<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(new_array(py, &[3, 3], rows3(&self.estimate.inertia).to_vec())?.into_any())
    }

    /// One standard deviation of the mass (kg; 0 when it was given).
    #[getter]
    fn mass_std(&self) -> f64 {
        self.estimate.mass_std
    }

    /// (3,) one standard deviation of each coordinate of the centre of mass (m).
    #[getter]
    fn com_std<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.estimate.com_std.as_slice())
    }

    /// (6,) one standard deviation of the inertia's IXX, IYY, IZZ, IXY, IXZ, IYZ (kg·m²).
    #[getter]
    fn inertia_std<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.estimate.inertia_std)
    }

    /// (10,) the parameters π (m, m·c, I about O7 as I_xx, I_xy, I_yy, I_xz, I_yz, I_zz).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.estimate.parameters)
    }

    /// (10,) one standard deviation of each parameter.
    #[getter]
    fn parameters_std<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.estimate.parameters_std)
    }

    /// With friction=True: (6, 4) per joint viscous (N·m·s/rad), Coulomb (N·m) and their
    /// standard deviations; else None.
    #[getter]
    fn friction<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.estimate
            .friction
            .map(|f| Ok(new_array(py, &[NJ, 4], f.iter().flatten().copied().collect())?.into_any()))
            .transpose()
    }

    /// The stacked regressor's condition number.
    #[getter]
    fn condition_number(&self) -> f64 {
        self.estimate.condition_number
    }

    /// (6,) the residual's RMS per joint after the fit (N·m).
    #[getter]
    fn residual_rms<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.estimate.residual_rms)
    }

    /// Whether a real body has these parameters.
    #[getter]
    fn physical(&self) -> bool {
        self.estimate.physical
    }

    /// The inequalities of a real body the estimate breaks.
    #[getter]
    fn violations(&self) -> Vec<String> {
        self.estimate.violations.clone()
    }

    /// The samples used.
    #[getter]
    fn samples(&self) -> usize {
        self.estimate.samples
    }

    /// The estimate as a `Payload` (for `Robot.m16ib(payload=…)`); ValueError when it is no real body.
    #[getter]
    fn payload(&self) -> PyResult<PyPayload> {
        let e = &self.estimate;
        if !e.physical {
            return Err(value_error("payload", format!("the estimate is no real body: {}", e.violations.join("; "))));
        }
        Ok(PyPayload { payload: Payload::new(e.mass, e.com, e.inertia).map_err(core_error)? })
    }

    fn __repr__(&self) -> String {
        let e = &self.estimate;
        format!(
            "<m16ib.PayloadEstimate: {:.4} ± {:.4} kg at ({:.4}, {:.4}, {:.4}) m, {} samples, condition {:.3e}{}>",
            e.mass,
            e.mass_std,
            e.com.x,
            e.com.y,
            e.com.z,
            e.samples,
            e.condition_number,
            if e.physical { "" } else { ", no real body" }
        )
    }
}

/// The payload a robot carries, from logged joint angles and torques.
///
/// Args:
///     robot: the model without the payload (`Robot.m16ib(payload=0)`, or a URDF's).
///     q: (N, 6) joint angles (rad).
///     tau: (N, 6) measured joint torques (N·m, joint side, the recursion's sign).
///     t: (N,) the sample times (s), uniform; with `dt`, one of the two is enough.
///     qd, qdd: (N, 6) rates and accelerations; else derived from q (sampled at `t` or
///         every `dt`) by fourth-order central differences (noise in q is amplified).
///     dt: the sample period (s) when qd and qdd are not given and t is not.
///     friction: also each joint's viscous and Coulomb friction.
///     known_mass: the mass (kg) when it is known; the rest is estimated.
///
/// Returns:
///     A `PayloadEstimate`.
///
/// Raises:
///     ValueError: bad arrays, too few samples, or a motion that does not excite the
///         payload (the message names the parameters).
#[pyfunction]
#[pyo3(signature = (robot, q, tau, *, t = None, qd = None, qdd = None, dt = None, friction = false, known_mass = None))]
#[allow(clippy::too_many_arguments, reason = "the Python keyword arguments of identify_payload")]
pub fn identify_payload(
    py: Python<'_>,
    robot: PyRef<'_, PyRobot>,
    q: &Bound<'_, PyAny>,
    tau: &Bound<'_, PyAny>,
    t: Option<&Bound<'_, PyAny>>,
    qd: Option<&Bound<'_, PyAny>>,
    qdd: Option<&Bound<'_, PyAny>>,
    dt: Option<f64>,
    friction: bool,
    known_mass: Option<f64>,
) -> PyResult<PyPayloadEstimate> {
    let q = rows_n6(q, "q")?;
    let tau = rows_n6(tau, "tau")?;
    let dt = match (t.map(|t| uniform_period(t, q.len())).transpose()?, dt) {
        (Some(_), Some(_)) => return Err(value_error("dt", "give t or dt, not both")),
        (from_t, dt) => from_t.or(dt),
    };
    let (qd, qdd) = match (qd, qdd, dt) {
        (Some(a), Some(b), _) => (rows_n6(a, "qd")?, rows_n6(b, "qdd")?),
        (None, None, Some(dt)) => {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(value_error("dt", format!("must be a sample period > 0 (s), got {dt}")));
            }
            let t: Vec<f64> = (0..q.len()).map(|k| k as f64 * dt).collect();
            identification_rates(&q, &t).map_err(core_error)?
        }
        _ => return Err(value_error("qd", "give qd and qdd together, or t or dt to derive them from q")),
    };
    let spec = IdentifySpec { friction, known_mass };
    let model = &robot.robot;
    let estimate = py.detach(|| identify(model, &q, &qd, &qdd, &tau, &spec)).map_err(core_error)?;
    Ok(PyPayloadEstimate { estimate })
}

/// The sample period of times `t` (N,): uniform within the CSV reader's tolerance, increasing.
fn uniform_period(t: &Bound<'_, PyAny>, n: usize) -> PyResult<f64> {
    let t = crate::arrays::fixed(t, "t", &[n])?;
    if n < 2 {
        return Err(value_error("t", "needs at least 2 samples"));
    }
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(value_error("t", format!("must increase: t[0] = {}, t[-1] = {}", t[0], t[n - 1])));
    }
    for (k, tk) in t.iter().enumerate() {
        let grid = t[0] + k as f64 * dt;
        if (tk - grid).abs() > m16ib_core::io::csv::TIME_TOLERANCE * dt {
            return Err(value_error(
                "t",
                format!(
                    "t[{k}] = {tk} s is off the uniform grid t[0] + k·dt = {grid} s (dt = {dt} s); resample the log"
                ),
            ));
        }
    }
    Ok(dt)
}

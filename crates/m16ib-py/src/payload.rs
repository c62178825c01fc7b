//! `m16ib.Payload`: the core's [`Payload`], a rigid body carried at the flange.

use m16ib_core::math::consts::MAX_MASS;
use m16ib_core::Payload;
use nalgebra::{Matrix3, Vector3};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::arrays::{matrix3, new_array, rows3, value_error, vector3};
use crate::core_error;
use crate::options::real;

/// A payload: a rigid body fixed to the flange F7.
///
/// `Payload(mass, com=None, inertia=None)`: mass (kg) in [0, 1e6]; com (3,)
/// its centre of mass from O7 in F7 (m), default 0; inertia (3, 3) about that
/// centre in F7's axes (kg·m²), symmetric positive semi-definite, default 0
/// (a point mass). Use it as `Robot.m16ib(payload=Payload(...))` or
/// `robot.with_payload(Payload(...))`.
///
/// Raises:
///     ValueError: a bad mass, centre or inertia (the message names it).
#[pyclass(name = "Payload", module = "m16ib", frozen)]
#[derive(Clone, Copy)]
pub struct PyPayload {
    pub payload: Payload,
}

#[pymethods]
impl PyPayload {
    #[new]
    #[pyo3(signature = (mass, com = None, inertia = None))]
    fn py_new(
        mass: &Bound<'_, PyAny>,
        com: Option<&Bound<'_, PyAny>>,
        inertia: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let m = real(mass, "mass")?;
        if !(0.0..=MAX_MASS).contains(&m) {
            return Err(value_error("mass", format!("must be a mass in [0, {MAX_MASS:e}] kg, got {m:e}")));
        }
        let com = com.map(|c| vector3(c, "com")).transpose()?.unwrap_or_else(Vector3::zeros);
        let inertia = inertia.map(|i| matrix3(i, "inertia")).transpose()?.unwrap_or_else(Matrix3::zeros);
        Ok(PyPayload { payload: Payload::new(m, com, inertia).map_err(core_error)? })
    }

    /// Mass (kg).
    #[getter]
    fn mass(&self) -> f64 {
        self.payload.mass
    }

    /// (3,) centre of mass from O7, in F7 (m).
    #[getter]
    fn com<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.payload.com.as_slice())
    }

    /// (3, 3) inertia about the centre of mass, in F7's axes (kg·m²).
    #[getter]
    fn inertia<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(new_array(py, &[3, 3], rows3(&self.payload.inertia).to_vec())?.into_any())
    }

    fn __repr__(&self) -> String {
        let p = &self.payload;
        format!("Payload(mass={:?}, com={:?}, inertia={:?})", p.mass, p.com.as_slice(), rows3(&p.inertia))
    }
}

/// The payload of a payload file: `m16ib identify`'s STEM.payload.json (or one with its keys
/// mass_kg, com_m, inertia_kgm2), as the CLI's `--payload` reads it.
///
/// Args:
///     path: the file (str or os.PathLike).
///
/// Returns:
///     A `Payload`.
///
/// Raises:
///     ValueError: a malformed file (FILE:LINE), or an estimate no real body has.
///     OSError: the file cannot be read.
#[pyfunction]
pub fn read_payload(path: std::path::PathBuf) -> PyResult<PyPayload> {
    let payload = m16ib_core::io::payload_file::read_payload_file(&path).map_err(core_error)?;
    Ok(PyPayload { payload })
}

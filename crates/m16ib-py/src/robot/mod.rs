//! `m16ib.Robot`: the core's immutable [`Robot`] and its algorithms on numpy
//! arrays. Batches ((N, 6) inputs) run in Rust with the GIL released, across
//! the rayon pool for large N.
//!
//! The class's methods by concern: the constructors and the model's properties
//! here, kinematics and inverse kinematics in `kinematics.rs`, dynamics in
//! `dynamics.rs`; the batch engine they share, [`PyRobot::map_states`], in
//! `crate::batch`.

mod dynamics;
mod kinematics;

pub use dynamics::PyDynamics;

use m16ib_core::math::consts::MAX_MASS;
use m16ib_core::NJ;
use m16ib_core::{Payload, Robot};
use nalgebra::{Matrix3, Vector3, Vector6};
use numpy::PyArray1;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

use crate::arrays::{matrix3, new_array, rows3, shaped, value_error, vector3, vector6};
use crate::batch::BadRow;
use crate::core_error;
use crate::options::real;

/// `robot` after its inertia check: a `UserWarning` per non-physical body, or under `strict` a ValueError.
fn checked(py: Python<'_>, robot: Robot, strict: bool) -> PyResult<PyRobot> {
    let violations = robot.inertia_violations();
    if strict && !violations.is_empty() {
        let violations = violations.iter().map(ToString::to_string).collect();
        return Err(core_error(m16ib_core::Error::NonPhysicalInertia {
            robot: robot.names().robot.clone(),
            violations,
        }));
    }
    for v in &violations {
        PyErr::warn(
            py,
            &py.get_type::<pyo3::exceptions::PyUserWarning>(),
            &std::ffi::CString::new(v.to_string()).unwrap_or_default(),
            1,
        )?;
    }
    let payload = robot.payload();
    Ok(PyRobot { robot, payload })
}

/// A serial arm with a payload at the flange (the FANUC M-16iB of the report, a
/// URDF or DH arm): kinematics, IK, inverse and forward dynamics.
///
/// Build one with `Robot.m16ib(payload=2.0)`, `Robot.from_urdf(path)`,
/// `Robot.from_dh(rows, ...)` or `Robot.from_file(path)`. Units: m, kg, rad, s, N·m.
/// Arrays of joint values have shape (6,) for one state or (N, 6) for N states.
#[pyclass(name = "Robot", module = "m16ib", frozen)]
pub struct PyRobot {
    pub robot: Robot,
    pub payload: Payload,
}

pub(crate) fn internal(e: impl std::fmt::Display) -> PyErr {
    PyRuntimeError::new_err(format!("m16ib internal error: {e}"))
}

/// "`name`: row k is not finite: [...]" for a refused batch row.
pub(crate) fn bad_row_error(e: BadRow, inputs: &[(&str, &[f64])]) -> PyErr {
    if e.overflow {
        return value_error(
            e.what,
            format!("the result for row {} is not finite: the inputs of that row are too large", e.row),
        );
    }
    let values = inputs
        .iter()
        .find(|(n, _)| *n == e.what)
        .map(|(_, x)| {
            let r: Vec<String> = x[6 * e.row..6 * e.row + 6].iter().map(|v| v.to_string()).collect();
            format!(": [{}]", r.join(", "))
        })
        .unwrap_or_default();
    value_error(e.what, format!("every value must be finite (no NaN or infinity); row {} is not{values}", e.row))
}

/// A finite single state, or a `ValueError` naming it.
pub(crate) fn finite6(name: &str, v: Vector6<f64>) -> PyResult<Vector6<f64>> {
    if v.iter().all(|x| x.is_finite()) {
        return Ok(v);
    }
    let r: Vec<String> = v.iter().map(|x| x.to_string()).collect();
    Err(value_error(name, format!("every value must be finite (no NaN or infinity), got [{}]", r.join(", "))))
}

#[pymethods]
impl PyRobot {
    /// The M-16iB of the report carrying a payload at the flange (F_7).
    ///
    /// Args:
    ///     payload: payload mass (kg), in [0, 1e6], or a `Payload` (then without
    ///         payload_com and payload_inertia). The report: a 2 kg block.
    ///     payload_com: (3,) centre of mass of the payload from O_7, in F_7 (m); default 0.
    ///     payload_inertia: (3, 3) symmetric inertia about that centre, in F_7 axes (kg·m²); default 0.
    ///
    /// DH rows, joint ranges (±170°, ±125°, ±230°, ±200°, ±140°, ±450°), joint
    /// speeds and link inertias are those of the report's Annex A; gravity is
    /// 9.81 m/s² along −z of the base.
    #[staticmethod]
    #[pyo3(signature = (payload = None, payload_com = None, payload_inertia = None))]
    #[pyo3(text_signature = "(payload=2.0, payload_com=None, payload_inertia=None)")]
    fn m16ib(
        payload: Option<&Bound<'_, PyAny>>,
        payload_com: Option<&Bound<'_, PyAny>>,
        payload_inertia: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        if let Some(p) = payload.and_then(|p| p.cast::<crate::payload::PyPayload>().ok()) {
            if payload_com.is_some() || payload_inertia.is_some() {
                return Err(value_error(
                    "payload",
                    "a Payload carries its own com and inertia: give payload_com and payload_inertia to it",
                ));
            }
            let payload = p.get().payload;
            return Ok(PyRobot { robot: Robot::m16ib_with_payload(payload), payload });
        }
        let mass = match payload {
            Some(p) => real(p, "payload")?,
            None => 2.0,
        };
        if !(0.0..=MAX_MASS).contains(&mass) {
            return Err(value_error("payload", format!("must be a mass in [0, {MAX_MASS:e}] kg, got {mass:e}")));
        }
        let com = match payload_com {
            Some(c) => vector3(c, "payload_com")?,
            None => Vector3::zeros(),
        };
        let inertia = match payload_inertia {
            Some(i) => matrix3(i, "payload_inertia")?,
            None => Matrix3::zeros(),
        };
        let payload = Payload::new(mass, com, inertia).map_err(core_error)?;
        Ok(PyRobot { robot: Robot::m16ib_with_payload(payload), payload })
    }

    /// Any six-joint serial arm from a URDF file.
    ///
    /// Args:
    ///     path: the URDF file.
    ///     base_link: the chain's first link; default the file's root link.
    ///     tip_link: the chain's last link, whose frame is F_7; default the leaf
    ///         behind the most joints (`tool0` on a tie).
    ///     payload: a point mass (kg) at the tip link, added to what the file carries there.
    ///
    /// The chain from base to tip must hold exactly six revolute or continuous
    /// joints; fixed joints in it are folded in, side branches carry their mass.
    ///
    /// Raises:
    ///     ValueError: the file cannot be used (the message names the link or
    ///         joint and what is wrong).
    ///     OSError: the file cannot be read.
    ///
    /// A body whose inertia no real body has is a `UserWarning` naming the link,
    /// the inequality and the numbers (`strict=True`: a ValueError).
    ///
    /// A file without `<inertial>` data loads for `fk`, `jacobian` and `ik`;
    /// `rnea`, `inverse_dynamics` and `lift` then raise ValueError naming the
    /// links that lack it.
    #[staticmethod]
    #[pyo3(signature = (path, base_link = None, tip_link = None, payload = None, strict = false))]
    #[pyo3(text_signature = "(path, base_link=None, tip_link=None, payload=0.0, strict=False)")]
    fn from_urdf(
        py: Python<'_>,
        path: std::path::PathBuf,
        base_link: Option<String>,
        tip_link: Option<String>,
        payload: Option<&Bound<'_, PyAny>>,
        strict: bool,
    ) -> PyResult<Self> {
        let mass = payload.map(|p| real(p, "payload")).transpose()?.unwrap_or(0.0);
        let added = Payload::point(mass)
            .map_err(|_| value_error("payload", format!("must be a mass in [0, {MAX_MASS:e}] kg, got {mass:e}")))?;
        let robot = py
            .detach(|| Robot::from_urdf_file(&path, base_link.as_deref(), tip_link.as_deref(), added))
            .map_err(core_error)?;
        checked(py, robot, strict)
    }

    /// Any six-joint arm from its DH table.
    ///
    /// Args:
    ///     rows: (6, 3) or (6, 4): a, d (m), α (rad)[, θ offset (rad)] per joint; in the
    ///         report's convention T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i) (`"standard"`), or
    ///         Craig's ^{i−1}T_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i) (`"modified"`;
    ///         row i holds a_{i−1}, α_{i−1}). θ_i = q_i + offset_i.
    ///     convention: `"standard"` or `"modified"`.
    ///     inertias: six `(mass, com, inertia)`: kg, (3,) m and (3, 3) kg·m² about the
    ///         centre of mass, in the link's frame (standard: the frame at the link's far end;
    ///         modified: Craig's {i}); default: massless links (kinematics only).
    ///     q_min, q_max: (6,) joint ranges (rad); default ±π.
    ///     qd_max: (6,) top speeds (rad/s); default none (inf).
    ///     gravity: (3,) in the base frame (m/s²); default (0, 0, −9.81).
    ///     payload: a point mass (kg) at F_7.
    ///     strict: raise ValueError, instead of a warning, for an inertia no real body has.
    ///
    /// Raises:
    ///     ValueError: a bad shape, a non-finite number, an unknown convention, a negative
    ///         mass, an empty range (the message names the argument and the joint).
    #[staticmethod]
    #[pyo3(signature = (rows, convention = "standard", inertias = None, q_min = None, q_max = None, qd_max = None, gravity = None, payload = None, strict = false))]
    #[pyo3(
        text_signature = "(rows, convention='standard', inertias=None, q_min=None, q_max=None, qd_max=None, gravity=None, payload=0.0, strict=False)"
    )]
    #[allow(clippy::too_many_arguments, reason = "Python keyword arguments, each with a default")]
    fn from_dh(
        py: Python<'_>,
        rows: &Bound<'_, PyAny>,
        convention: &str,
        inertias: Option<&Bound<'_, PyAny>>,
        q_min: Option<&Bound<'_, PyAny>>,
        q_max: Option<&Bound<'_, PyAny>>,
        qd_max: Option<&Bound<'_, PyAny>>,
        gravity: Option<&Bound<'_, PyAny>>,
        payload: Option<&Bound<'_, PyAny>>,
        strict: bool,
    ) -> PyResult<Self> {
        use m16ib_core::model::dh_table::{DhConvention, DhJoint};
        let convention = match convention {
            "standard" => DhConvention::Standard,
            "modified" => DhConvention::Modified,
            other => {
                return Err(value_error(
                    "convention",
                    format!("unknown convention {other:?}; use \"standard\" or \"modified\""),
                ))
            }
        };
        let table = match shaped(rows, "rows", &[NJ, 3]) {
            Ok(t) => t.chunks(3).flat_map(|r| [r[0], r[1], r[2], 0.0]).collect(),
            Err(_) => shaped(rows, "rows", &[NJ, 4])
                .map_err(|_| value_error("rows", "must have shape (6, 3) or (6, 4): a, d, alpha[, offset]"))?,
        };
        if let Some(k) = table.iter().position(|x: &f64| !x.is_finite()) {
            return Err(value_error("rows", format!("joint {}: {} is not finite", k / 4 + 1, table[k])));
        }
        let six = |o: Option<&Bound<'_, PyAny>>, name: &str, default: f64| -> PyResult<Vector6<f64>> {
            o.map_or(Ok(Vector6::repeat(default)), |v| vector6(v, name))
        };
        let (lo, hi) = (six(q_min, "q_min", -std::f64::consts::PI)?, six(q_max, "q_max", std::f64::consts::PI)?);
        let speed = match qd_max {
            Some(v) => Vector6::from_row_slice(&shaped(v, "qd_max", &[NJ])?),
            None => Vector6::repeat(f64::INFINITY),
        };
        let mut links = [m16ib_core::Inertial::zero(); NJ];
        if let Some(list) = inertias {
            let items: Vec<Bound<'_, PyAny>> = list.try_iter()?.collect::<PyResult<_>>()?;
            if items.len() != NJ {
                return Err(value_error(
                    "inertias",
                    format!("expected six (mass, com, inertia), found {}", items.len()),
                ));
            }
            for (i, item) in items.iter().enumerate() {
                let name = format!("inertias[{i}]");
                let (m, c, inertia): (Bound<'_, PyAny>, Bound<'_, PyAny>, Bound<'_, PyAny>) =
                    item.extract().map_err(|_| value_error(&name, "expected a tuple (mass, com, inertia)"))?;
                let mass = real(&m, &name)?;
                if !(mass.is_finite() && mass >= 0.0) {
                    return Err(value_error(
                        &name,
                        format!("joint {}: mass must be finite and ≥ 0 kg, got {mass}", i + 1),
                    ));
                }
                links[i] = m16ib_core::Inertial { mass, rho: vector3(&c, &name)?, inertia: matrix3(&inertia, &name)? };
            }
        }
        let joints: [DhJoint; NJ] = std::array::from_fn(|i| DhJoint {
            a: table[4 * i],
            d: table[4 * i + 1],
            alpha: table[4 * i + 2],
            offset: table[4 * i + 3],
            q_min: lo[i],
            q_max: hi[i],
            qd_max: speed[i],
            link: links[i],
        });
        let g = gravity.map_or(Ok(Vector3::new(0.0, 0.0, -m16ib_core::math::consts::G)), |g| vector3(g, "gravity"))?;
        let mass = payload.map(|p| real(p, "payload")).transpose()?.unwrap_or(0.0);
        let point = Payload::point(mass).map_err(core_error)?;
        let robot =
            Robot::from_dh_table(convention, &joints, point, g, m16ib_core::Names::default()).map_err(core_error)?;
        checked(py, robot, strict)
    }

    /// A robot from a DH robot file (JSON; see `examples/robots/m16ib.json` and
    /// docs/robots.md): the same file `m16ib lift --robot FILE.json` reads.
    ///
    /// Args:
    ///     path: the file.
    ///     payload: a point mass (kg) at F_7.
    ///     strict: raise ValueError, instead of a warning, for an inertia no real body has.
    ///
    /// Raises:
    ///     ValueError: the file cannot be used (the message names the file, the joint and the key).
    ///     OSError: the file cannot be read.
    #[staticmethod]
    #[pyo3(signature = (path, payload = None, strict = false))]
    #[pyo3(text_signature = "(path, payload=0.0, strict=False)")]
    fn from_file(
        py: Python<'_>,
        path: std::path::PathBuf,
        payload: Option<&Bound<'_, PyAny>>,
        strict: bool,
    ) -> PyResult<Self> {
        let mass = payload.map(|p| real(p, "payload")).transpose()?.unwrap_or(0.0);
        let point = Payload::point(mass).map_err(core_error)?;
        let file = m16ib_core::io::robot_file::read_robot_file(&path).map_err(core_error)?;
        checked(py, file.robot(point).map_err(core_error)?, strict)
    }

    /// Every body whose inertia no real body has (mass ≥ 0, symmetric positive
    /// semidefinite, I_xx + I_yy ≥ I_zz and permutations, within 1e-6 · tr I):
    /// one message per violation, naming the body, the inequality and the numbers.
    fn inertia_warnings(&self) -> Vec<String> {
        self.robot.inertia_violations().iter().map(ToString::to_string).collect()
    }

    /// `Robot(...)` is `Robot.m16ib(...)`.
    #[new]
    #[pyo3(signature = (payload = None, payload_com = None, payload_inertia = None))]
    #[pyo3(text_signature = "(payload=2.0, payload_com=None, payload_inertia=None)")]
    fn new(
        payload: Option<&Bound<'_, PyAny>>,
        payload_com: Option<&Bound<'_, PyAny>>,
        payload_inertia: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        Self::m16ib(payload, payload_com, payload_inertia)
    }

    fn __repr__(&self) -> String {
        let p = &self.payload;
        if p.com == Vector3::zeros() && p.inertia == Matrix3::zeros() {
            format!("Robot.m16ib(payload={:?})", p.mass)
        } else {
            format!(
                "Robot.m16ib(payload={:?}, payload_com={:?}, payload_inertia={:?})",
                p.mass,
                p.com.as_slice(),
                rows3(&p.inertia)
            )
        }
    }

    /// Payload mass (kg).
    #[getter]
    fn payload(&self) -> f64 {
        self.payload.mass
    }

    /// (3,) payload centre of mass from O_7, in F_7 (m).
    #[getter]
    fn payload_com<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.payload.com.as_slice())
    }

    /// (3, 3) payload inertia about its centre of mass, in F_7 axes (kg·m²).
    #[getter]
    fn payload_inertia<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(new_array(py, &[3, 3], rows3(&self.payload.inertia).to_vec())?.into_any())
    }

    /// The same robot carrying `payload` (a `Payload`) instead of its own.
    fn with_payload(&self, payload: PyRef<'_, crate::payload::PyPayload>) -> PyRobot {
        let payload = payload.payload;
        PyRobot { robot: self.robot.with_payload(payload), payload }
    }

    /// The same robot with rotor inertias `armature` ((6,) kg·m², each N²·J_m of a
    /// drive reflected to its joint: `Drives.armature`), as Pinocchio's
    /// `model.armature`: τ = (M(q) + diag(armature)) q̈ + h(q, q̇) in `rnea`,
    /// `mass_matrix` and `forward_dynamics` alike.
    ///
    /// Raises:
    ///     ValueError: a negative or non-finite value (the message names the joint).
    fn with_armature(&self, armature: &Bound<'_, PyAny>) -> PyResult<PyRobot> {
        let a = shaped(armature, "armature", &[NJ])?;
        let robot = self.robot.with_armature(std::array::from_fn(|i| a[i])).map_err(core_error)?;
        Ok(PyRobot { robot, payload: self.payload })
    }

    /// (6,) rotor inertias N²·J_m (kg·m²) in the model (zero unless set by `with_armature`).
    #[getter]
    fn armature(&self) -> [f64; NJ] {
        self.robot.armature()
    }

    /// Robot plus payload mass (kg).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.robot.total_mass()
    }

    /// (6,) lower joint limits θ_min (rad).
    #[getter]
    fn q_min<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.robot.q_min())
    }

    /// (6,) upper joint limits θ_max (rad).
    #[getter]
    fn q_max<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.robot.q_max())
    }

    /// (6,) maximum joint speeds (rad/s).
    #[getter]
    fn qd_max<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.robot.qd_max())
    }

    /// (3,) gravity in the base frame (m/s²): [0, 0, −9.81].
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.robot.gravity().as_slice())
    }

    /// (6, 3) DH table, one row per member: a_i (m), b_i (m), α_i (rad).
    #[getter]
    fn dh<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let rows = self.robot.dh().ok_or_else(|| internal("the M-16iB has a DH chain"))?;
        let v = rows.iter().flat_map(|r| [r.a, r.b, r.alpha]).collect();
        Ok(new_array(py, &[NJ, 3], v)?.into_any())
    }

    /// (6,) mid-range (θ_min + θ_max)/2 of every joint (rad).
    fn q_mid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.robot.q_mid())
    }
}

//! `m16ib.Robot`: the core's immutable [`Robot`] and its algorithms on numpy
//! arrays. Batches ((N, 6) inputs) run in Rust with the GIL released, across
//! the rayon pool for large N.

use m16ib_core::math::consts::MAX_MASS;
use m16ib_core::{Payload, Robot};
use m16ib_core::{NJ, NM};
use nalgebra::{Matrix3, Vector3, Vector6};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyMemoryError, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{
    fast6, matrix3, new_array, rows3, rows4, rows6, same_shape, shaped, value_error, vector3, vector6, zeros, States,
};
use crate::batch::{checked_chunks, row, BadRow, Stop};
use crate::core_error;
use crate::options::{ik_options, real};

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

fn internal(e: impl std::fmt::Display) -> PyErr {
    PyRuntimeError::new_err(format!("m16ib internal error: {e}"))
}

/// "`name`: row k is not finite: [...]" for a refused batch row.
fn bad_row_error(e: BadRow, inputs: &[(&str, &[f64])]) -> PyErr {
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
fn finite6(name: &str, v: Vector6<f64>) -> PyResult<Vector6<f64>> {
    if v.iter().all(|x| x.is_finite()) {
        return Ok(v);
    }
    let r: Vec<String> = v.iter().map(|x| x.to_string()).collect();
    Err(value_error(name, format!("every value must be finite (no NaN or infinity), got [{}]", r.join(", "))))
}

/// Values per state of [`PyRobot::inverse_dynamics`]: τ, then per member ω, ω̇, c, ċ, c̈, F, σ.
const DYN_WIDTH: usize = NJ + NM * 7 * 3;

impl PyRobot {
    /// Runs a function of K joint arrays of one shape, (6,) or (N, 6), named
    /// `args[i].0`: `single` on one state; on a batch (the GIL released,
    /// [`checked_chunks`]) `batch` on each chunk's rows, or `single` row by
    /// row when there is none. Each state's result has `out_shape` (W values),
    /// with N in front for a batch. Every input row is checked for NaN and
    /// infinity (the lowest bad row, named after its argument), and every
    /// result for finiteness (a `ValueError` naming `out_name`).
    fn map_states<'py, const K: usize, const W: usize>(
        &self,
        py: Python<'py>,
        args: [(&'static str, &Bound<'py, PyAny>); K],
        out_name: &'static str,
        out_shape: &[usize],
        single: impl Fn(&Robot, &[Vector6<f64>; K]) -> [f64; W] + Sync,
        batch: Option<Batch<K>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let robot = &self.robot;
        let one = |v: [Vector6<f64>; K]| -> PyResult<Bound<'py, PyAny>> {
            let mut x = [Vector6::zeros(); K];
            for (i, (name, _)) in args.iter().enumerate() {
                x[i] = finite6(name, v[i])?;
            }
            let r = single(robot, &x);
            if !r.iter().all(|x| x.is_finite()) {
                let why =
                    if K == 1 { format!("{} is too large", args[0].0) } else { "the inputs are too large".into() };
                return Err(value_error(out_name, format!("the result is not finite: {why}")));
            }
            Ok(match out_shape {
                [_] => PyArray1::from_slice(py, &r).into_any(),
                _ => new_array(py, out_shape, r.to_vec())?.into_any(),
            })
        };
        let fast: [Option<Vector6<f64>>; K] = std::array::from_fn(|i| fast6(args[i].1));
        if fast.iter().all(Option::is_some) {
            return one(fast.map(|v| v.unwrap_or_default()));
        }
        let mut states = Vec::with_capacity(K);
        for (name, obj) in args {
            let s = States::new(obj, name)?;
            if let Some(first) = states.first() {
                same_shape(args[0].0, first, name, &s)?;
            }
            states.push(s);
        }
        let Some(n) = states[0].batch else {
            return one(std::array::from_fn(|i| states[i].single()));
        };
        let mut rows: [&[f64]; K] = [&[]; K];
        for (i, s) in states.iter().enumerate() {
            rows[i] = s.rows()?;
        }
        let named: [(&'static str, &[f64]); K] = std::array::from_fn(|i| (args[i].0, rows[i]));
        let shape: Vec<usize> = std::iter::once(n).chain(out_shape.iter().copied()).collect();
        let out = zeros(py, &shape)?;
        // SAFETY: `out` is new and no other reference to its data exists.
        let o = unsafe { out.as_slice_mut() }.map_err(internal)?;
        py.detach(|| {
            checked_chunks(&named, W, o, out_name, |ins, rows| match batch {
                Some(f) => f(robot, ins, rows).map_err(Stop::Core),
                None => {
                    for (k, r) in rows.chunks_exact_mut(W).enumerate() {
                        r.copy_from_slice(&single(robot, &std::array::from_fn(|i| row(ins[i], k))));
                    }
                    Ok(())
                }
            })
        })
        .map_err(|e| match e {
            Stop::Row(e) => bad_row_error(e, &named),
            Stop::Core(e) => internal(e),
        })?;
        Ok(out.into_any())
    }
}

/// A core batch function on the row-major rows of K inputs, into the output rows
/// (one thread: [`PyRobot::map_states`] splits the work).
type Batch<const K: usize> = fn(&Robot, [&[f64]; K], &mut [f64]) -> m16ib_core::Result<()>;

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

    /// Pose of the flange frame F_7 in the base frame.
    ///
    /// Args:
    ///     q: (6,) or (N, 6) joint angles θ (rad).
    ///
    /// Returns:
    ///     (4, 4) or (N, 4, 4) homogeneous transform [[Q, p], [0, 1]]: rotation Q
    ///     of F_7 and position p of its origin O_7 (m), both in the base frame.
    fn fk<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.map_states(py, [("q", q)], "fk", &[4, 4], |r, [q]| rows4(&r.fk(q).to_homogeneous()), None)
    }

    /// Geometric Jacobian of O_7: the twist [ω; v] of F_7 (base frame) is J(θ) θ̇.
    ///
    /// Args:
    ///     q: (6,) or (N, 6) joint angles θ (rad).
    ///
    /// Returns:
    ///     (6, 6) or (N, 6, 6): rows ω (rad/s per rad/s) then v (m/s per rad/s),
    ///     column i for joint i.
    fn jacobian<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.map_states(py, [("q", q)], "jacobian", &[6, 6], |r, [q]| rows6(&r.jacobian(q)), None)
    }

    /// Inverse kinematics by the projected resolved-motion-rate algorithm.
    ///
    /// Args:
    ///     pose: (4, 4) target pose of F_7 in the base frame (as `fk` returns);
    ///         its rotation must be orthonormal with determinant +1 and its last row [0, 0, 0, 1].
    ///     q0: (6,) start guess θ (rad); the solution is the branch it leads to.
    ///     orientation_task, position_task: which components the task controls,
    ///         'none', 'along-tool-axis', 'normal-to-tool-axis' or 'full'
    ///         (or the report's 0, 1, 2, 3). Default 'full'.
    ///     step: step factor λ in (0, 1] (1: a Newton step). Default 1.0.
    ///     null_space_gain: gain κ ≥ 0 of the joint-limit gradient (acts only
    ///         on components the task leaves free). Default 1.0.
    ///     max_iterations: iteration limit ≥ 1. Default 100.
    ///     position_tolerance: on the selected components (m). Default 1e-12.
    ///     orientation_tolerance: on the selected components (rad). Default 1e-12.
    ///
    /// Returns:
    ///     (6,) joint angles θ (rad) within the joint ranges.
    ///
    /// Raises:
    ///     IkError: the loop did not converge (pose out of reach or near a
    ///         singularity) or the solution lies outside a joint range.
    ///     ValueError: a bad argument (its name starts the message).
    #[pyo3(signature = (pose, q0, **options))]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        pose: &Bound<'py, PyAny>,
        q0: &Bound<'py, PyAny>,
        options: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let opts = ik_options(options, "ik", &[])?;
        let target = crate::ik_closed::pose_arg(pose, "pose")?;
        let q0 = vector6(q0, "q0")?;
        let robot = &self.robot;
        // Ctrl-C stops a long loop: the core asks every few thousand iterations, and
        // Python's signal handlers run then (KeyboardInterrupt is raised as it is).
        let mut pending: Option<PyErr> = None;
        let mut interrupt = || match Python::attach(|py| py.check_signals()) {
            Ok(()) => false,
            Err(e) => {
                pending = Some(e);
                true
            }
        };
        let sol = py.detach(|| robot.ik_interruptible(&target, &q0, &opts, &mut interrupt));
        if let Some(e) = pending {
            return Err(e);
        }
        let sol = sol.map_err(core_error)?;
        Ok(PyArray1::from_slice(py, sol.q.as_slice()))
    }

    /// Every inverse kinematics solution of a pose in closed form (up to 8), for
    /// an arm with an ortho-parallel basis and a spherical wrist.
    ///
    /// Args:
    ///     pose: (4, 4) target pose of F_7 in the base frame (as `fk` returns).
    ///
    /// Returns:
    ///     list of IkSolution: `.q` (6,) rad (wrapped to (−π, π], shifted by whole
    ///     turns into the joint range where that is possible), `.config` (FANUC's
    ///     "N U T, 0, 0, 0"), `.within_limits` (bool), `.singular` ("wrist",
    ///     "shoulder", "elbow" or None).
    ///
    /// Raises:
    ///     IkError: the pose is out of reach (the message gives the distance).
    ///     ValueError: a bad pose, or an arm of another family (the message names the condition).
    fn ik_all(&self, py: Python<'_>, pose: &Bound<'_, PyAny>) -> PyResult<Vec<crate::ik_closed::PySolution>> {
        crate::ik_closed::ik_all(py, &self.robot, pose)
    }

    /// The closed-form solution inside the joint limits nearest to q_ref, in the
    /// metric Σ ((θ_i − θ_ref,i) / (θ_max,i − θ_min,i))², every whole-turn variant
    /// inside the range considered; at a singular pose the free angle is q_ref's.
    ///
    /// Args:
    ///     pose: (4, 4) target pose of F_7 in the base frame.
    ///     q_ref: (6,) reference joint angles (rad).
    ///
    /// Returns:
    ///     IkSolution.
    ///
    /// Raises:
    ///     IkError: out of reach, or no solution inside the joint limits.
    fn ik_nearest(
        &self,
        py: Python<'_>,
        pose: &Bound<'_, PyAny>,
        q_ref: &Bound<'_, PyAny>,
    ) -> PyResult<crate::ik_closed::PySolution> {
        crate::ik_closed::ik_nearest(py, &self.robot, pose, q_ref)
    }

    /// `ik_all` over N poses, with the GIL released.
    ///
    /// Args:
    ///     poses: (N, 4, 4) target poses of F_7.
    ///
    /// Returns:
    ///     (q, valid): q (N, 8, 6) rad with one slot per configuration, in the order
    ///     N U T, F U T, N D T, F D T, N U B, F U B, N D B, F D B (turn numbers as
    ///     `ik_all` gives them), NaN where that branch has no solution (out of reach,
    ///     or merged with another at a singularity); valid (N, 8) bool, False there.
    ///     Whether a solution lies inside the joint limits is not part of `valid`.
    ///
    /// Raises:
    ///     ValueError: a bad pose (its index is named), or an arm of another family.
    fn ik_all_batch<'py>(
        &self,
        py: Python<'py>,
        poses: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        crate::ik_closed::ik_all_batch(py, &self.robot, poses)
    }

    /// Motor torques by the Newton–Euler recursions (inverse dynamics).
    ///
    /// Args:
    ///     q: (6,) or (N, 6) joint angles θ (rad).
    ///     qd: joint rates θ̇ (rad/s), same shape as q.
    ///     qdd: joint accelerations θ̈ (rad/s²), same shape as q.
    ///
    /// Returns:
    ///     τ (N·m), the torques the motors apply, positive about each joint's z
    ///     axis: (6,) for one state, (N, 6) for N states. A batch is computed in
    ///     Rust with the GIL released, several states per SIMD instruction and
    ///     split across cores for N ≥ 8192; row k equals `rnea(q[k], qd[k], qdd[k])`
    ///     bit for bit.
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.robot.check_dynamics().map_err(core_error)?;
        self.map_states(
            py,
            [("q", q), ("qd", qd), ("qdd", qdd)],
            "rnea",
            &[NJ],
            |r, [q, qd, qdd]| r.rnea(q, qd, qdd).into(),
            Some(|r, [x, xd, xdd], o| m16ib_core::dynamics::batch::rnea_batch(r, x, xd, xdd, o, 1)),
        )
    }

    /// Torques and every member's state from the Newton–Euler recursions.
    ///
    /// Args: as `rnea`: q, qd, qdd of shape (6,) or (N, 6) (rad, rad/s, rad/s²).
    ///
    /// Returns:
    ///     A `Dynamics` with tau (6,) or (N, 6) and, for the six links and the
    ///     payload (member 7), arrays of shape (7, 3) or (N, 7, 3). Member i's
    ///     ω, ω̇, c, ċ, c̈ are in F_{i+1}; F and σ (the force and moment member
    ///     i−1 exerts on member i at O_i) are in F_i.
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<PyDynamics> {
        self.robot.check_dynamics().map_err(core_error)?;
        let (q, qd, qdd) = (States::new(q, "q")?, States::new(qd, "qd")?, States::new(qdd, "qdd")?);
        same_shape("q", &q, "qd", &qd)?;
        same_shape("q", &q, "qdd", &qdd)?;
        let robot = &self.robot;
        let kernel = |a: &Vector6<f64>, b: &Vector6<f64>, c: &Vector6<f64>| {
            let d = robot.inverse_dynamics(a, b, c);
            let mut v = [0.0; DYN_WIDTH];
            v[..NJ].copy_from_slice(d.tau.as_slice());
            for (m, s) in d.members.iter().enumerate() {
                for (j, x) in [s.omega, s.omega_dot, s.c, s.c_dot, s.c_ddot, s.f, s.sigma].iter().enumerate() {
                    let at = NJ + (m * 7 + j) * 3;
                    v[at..at + 3].copy_from_slice(x.as_slice());
                }
            }
            v
        };
        let (n, flat) = match q.batch {
            None => {
                let v =
                    kernel(&finite6("q", q.single())?, &finite6("qd", qd.single())?, &finite6("qdd", qdd.single())?);
                if !v.iter().all(|x| x.is_finite()) {
                    return Err(value_error("inverse_dynamics", "the result is not finite: the inputs are too large"));
                }
                (None, v.to_vec())
            }
            Some(n) => {
                let (x, xd, xdd) = (q.rows()?, qd.rows()?, qdd.rows()?);
                let mut flat = Vec::new();
                n.checked_mul(DYN_WIDTH)
                    .and_then(|len| flat.try_reserve_exact(len).ok())
                    .ok_or_else(|| PyMemoryError::new_err(format!("no memory for {n} states' dynamics")))?;
                flat.resize(n * DYN_WIDTH, 0.0);
                let named = [("q", x), ("qd", xd), ("qdd", xdd)];
                py.detach(|| {
                    checked_chunks(&named, DYN_WIDTH, &mut flat, "inverse_dynamics", |[x, xd, xdd], rows| {
                        for (k, r) in rows.chunks_exact_mut(DYN_WIDTH).enumerate() {
                            r.copy_from_slice(&kernel(&row(x, k), &row(xd, k), &row(xdd, k)));
                        }
                        Ok(())
                    })
                })
                .map_err(|e| match e {
                    Stop::Row(e) => bad_row_error(e, &named),
                    Stop::Core(e) => internal(e),
                })?;
                (Some(n), flat)
            }
        };
        PyDynamics::from_flat(py, n, &flat)
    }

    /// Joint-space inertia matrix M(θ) (composite-rigid-body algorithm), payload included.
    ///
    /// Args:
    ///     q: (6,) or (N, 6) joint angles θ (rad).
    ///
    /// Returns:
    ///     (6, 6) or (N, 6, 6) M(θ) (kg·m², joint side: τ = M(θ) θ̈ + h(θ, θ̇)),
    ///     symmetric to the bit and positive definite. A batch is the core's
    ///     `mass_matrix_batch` with the GIL released (split across cores for
    ///     N ≥ PARALLEL_THRESHOLD); `M[k]` equals `mass_matrix(q[k])` bit for bit.
    fn mass_matrix<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.robot.check_dynamics().map_err(core_error)?;
        self.map_states(
            py,
            [("q", q)],
            "mass_matrix",
            &[NJ, NJ],
            |r, [q]| rows6(&r.mass_matrix(q)),
            Some(|r, [x], o| m16ib_core::dynamics::batch::mass_matrix_batch(r, x, o, 1)),
        )
    }

    /// The bias torques h(θ, θ̇) = C(θ, θ̇) θ̇ + g(θ): Coriolis, centrifugal and
    /// gravity torques, the torques at θ̈ = 0 (Pinocchio's `nonLinearEffects`).
    ///
    /// Args:
    ///     q: (6,) or (N, 6) joint angles θ (rad).
    ///     qd: joint rates θ̇ (rad/s), same shape as q.
    ///
    /// Returns:
    ///     h (N·m), the shape of q. A batch runs the one-state call on every
    ///     row in Rust with the GIL released (across cores for N ≥
    ///     PARALLEL_THRESHOLD): row k equals `nonlinear_effects(q[k], qd[k])`,
    ///     and `rnea(q, qd, 0)`, bit for bit.
    fn nonlinear_effects<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.robot.check_dynamics().map_err(core_error)?;
        self.map_states(
            py,
            [("q", q), ("qd", qd)],
            "nonlinear_effects",
            &[NJ],
            |r, [q, qd]| r.nonlinear_effects(q, qd).into(),
            None,
        )
    }

    /// The gravity torques g(θ): the torques that hold the arm still (θ̇ = θ̈ = 0).
    ///
    /// Args:
    ///     q: (6,) or (N, 6) joint angles θ (rad).
    ///
    /// Returns:
    ///     g (N·m), the shape of q. A batch runs the one-state call on every
    ///     row in Rust with the GIL released (across cores for N ≥
    ///     PARALLEL_THRESHOLD): row k equals `gravity_torques(q[k])`, and
    ///     `rnea(q, 0, 0)`, bit for bit.
    fn gravity_torques<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.robot.check_dynamics().map_err(core_error)?;
        self.map_states(py, [("q", q)], "gravity_torques", &[NJ], |r, [q]| r.gravity_torques(q).into(), None)
    }

    /// Forward dynamics θ̈ = M(θ)⁻¹ (τ − h(θ, θ̇)) by the articulated-body
    /// algorithm: the inverse of `rnea`.
    ///
    /// Args:
    ///     q: (6,) or (N, 6) joint angles θ (rad).
    ///     qd: joint rates θ̇ (rad/s), same shape as q.
    ///     tau: motor torques τ (N·m), same shape as q.
    ///
    /// Returns:
    ///     θ̈ (rad/s²), the shape of q. A batch is the core's
    ///     `forward_dynamics_batch` with the GIL released (split across cores
    ///     for N ≥ PARALLEL_THRESHOLD); row k equals
    ///     `forward_dynamics(q[k], qd[k], tau[k])` bit for bit.
    ///
    /// Raises:
    ///     ValueError: a bad array (named), or a result that is not finite
    ///         (inputs too large; the message starts with `forward_dynamics`).
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.robot.check_dynamics().map_err(core_error)?;
        self.map_states(
            py,
            [("q", q), ("qd", qd), ("tau", tau)],
            "forward_dynamics",
            &[NJ],
            |r, [q, qd, tau]| r.forward_dynamics(q, qd, tau).into(),
            Some(|r, [x, xd, t], o| m16ib_core::dynamics::batch::forward_dynamics_batch(r, x, xd, t, o, 1)),
        )
    }

    /// The same θ̈ as `forward_dynamics`, the second way: M(θ)⁻¹ (τ − h(θ, θ̇))
    /// with M by the composite-rigid-body algorithm, h by the recursion and
    /// the LTDL factorisation (what `m16ib.simulate` integrates; faster for
    /// six joints). Equal to `forward_dynamics` to rounding.
    ///
    /// Args:
    ///     q: (6,) or (N, 6) joint angles θ (rad).
    ///     qd: joint rates θ̇ (rad/s), same shape as q.
    ///     tau: motor torques τ (N·m), same shape as q.
    ///
    /// Returns:
    ///     θ̈ (rad/s²), the shape of q; a batch row by row with the GIL released.
    ///
    /// Raises:
    ///     ValueError: a bad array (named), or a result that is not finite
    ///         (the message starts with `forward_dynamics_cholesky`).
    fn forward_dynamics_cholesky<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.robot.check_dynamics().map_err(core_error)?;
        self.map_states(
            py,
            [("q", q), ("qd", qd), ("tau", tau)],
            "forward_dynamics_cholesky",
            &[NJ],
            |r, [q, qd, tau]| r.forward_dynamics_cholesky(q, qd, tau).into(),
            None,
        )
    }
}

/// The result of `Robot.inverse_dynamics`: torques and every member's state.
///
/// Members are the six links and the payload (index 6). With N states every
/// array has N in front.
#[pyclass(name = "Dynamics", module = "m16ib", frozen)]
pub struct PyDynamics {
    /// (6,) motor torques τ (N·m).
    #[pyo3(get)]
    tau: Py<PyAny>,
    /// (7, 3) angular velocity ω_i (rad/s), in F_{i+1}.
    #[pyo3(get)]
    omega: Py<PyAny>,
    /// (7, 3) angular acceleration ω̇_i (rad/s²), in F_{i+1}.
    #[pyo3(get)]
    omega_dot: Py<PyAny>,
    /// (7, 3) centre of mass c_i from the base origin (m), in F_{i+1} axes.
    #[pyo3(get)]
    c: Py<PyAny>,
    /// (7, 3) centre-of-mass velocity ċ_i (m/s), in F_{i+1}.
    #[pyo3(get)]
    c_dot: Py<PyAny>,
    /// (7, 3) centre-of-mass acceleration c̈_i with gravity folded in (m/s²), in F_{i+1}.
    #[pyo3(get)]
    c_ddot: Py<PyAny>,
    /// (7, 3) force F_i on member i from member i−1 (N), in F_i.
    #[pyo3(get)]
    f: Py<PyAny>,
    /// (7, 3) moment σ_i about O_i on member i from member i−1 (N·m), in F_i.
    #[pyo3(get)]
    sigma: Py<PyAny>,
}

impl PyDynamics {
    fn from_flat(py: Python<'_>, n: Option<usize>, flat: &[f64]) -> PyResult<Self> {
        let rows = n.unwrap_or(1);
        let lead: Vec<usize> = n.into_iter().collect();
        let shape = |tail: &[usize]| -> Vec<usize> { lead.iter().chain(tail).copied().collect() };
        let tau: Vec<f64> = (0..rows).flat_map(|k| flat[k * DYN_WIDTH..k * DYN_WIDTH + NJ].iter().copied()).collect();
        let field = |j: usize| -> PyResult<Py<PyAny>> {
            let v: Vec<f64> = (0..rows)
                .flat_map(|k| {
                    (0..NM).flat_map(move |m| {
                        let at = k * DYN_WIDTH + NJ + (m * 7 + j) * 3;
                        flat[at..at + 3].iter().copied()
                    })
                })
                .collect();
            Ok(new_array(py, &shape(&[NM, 3]), v)?.into_any().unbind())
        };
        Ok(PyDynamics {
            tau: new_array(py, &shape(&[NJ]), tau)?.into_any().unbind(),
            omega: field(0)?,
            omega_dot: field(1)?,
            c: field(2)?,
            c_dot: field(3)?,
            c_ddot: field(4)?,
            f: field(5)?,
            sigma: field(6)?,
        })
    }
}

#[pymethods]
impl PyDynamics {
    fn __repr__(&self, py: Python<'_>) -> String {
        format!("Dynamics(tau={})", self.tau.bind(py))
    }
}

//! `Robot`'s dynamics: the Newton–Euler recursion (torques and every member's state),
//! the mass matrix, h(θ, θ̇), g(θ), and the forward dynamics two ways.

use m16ib_core::dynamics::regressor::NP;
use m16ib_core::{NJ, NM};
use nalgebra::Vector6;
use pyo3::exceptions::PyMemoryError;
use pyo3::prelude::*;

use crate::arrays::{new_array, rows6, same_shape, value_error, States};
use crate::batch::{checked_chunks, row, Stop};
use crate::core_error;
use crate::robot::{bad_row_error, finite6, internal, PyRobot};

/// Values per state of [`PyRobot::inverse_dynamics`]: τ, then per member ω, ω̇, c, ċ, c̈, F, σ.
const DYN_WIDTH: usize = NJ + NM * 7 * 3;

#[pymethods]
impl PyRobot {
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

    /// The payload regressor Y_p(θ, θ̇, θ̈): a payload of parameters π (Pinocchio's
    /// order: m, m·c_x, m·c_y, m·c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz about the flange
    /// origin, in the flange frame) adds the torques Y_p·π, whatever payload this robot carries.
    ///
    /// Args: as `rnea`: q, qd, qdd of shape (6,) or (N, 6).
    ///
    /// Returns:
    ///     (6, 10) or (N, 6, 10) Y_p (N·m per unit of each parameter).
    fn payload_regressor<'py>(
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
            "payload_regressor",
            &[NJ, NP],
            |r, [q, qd, qdd]| {
                let y = r.payload_regressor(q, qd, qdd);
                std::array::from_fn::<f64, { NJ * NP }, _>(|k| y[(k / NP, k % NP)])
            },
            None,
        )
    }

    /// The joint-torque regressor of the six links: τ of the links is Y·(π_1, …, π_6), π_i
    /// link i's ten parameters about O_i in F_{i+1} axes (the report's frame of its ρ_i and
    /// I_i), in the order of `payload_regressor`; the payload and the rotors are not in it.
    ///
    /// Args: as `rnea`.
    ///
    /// Returns:
    ///     (6, 60) or (N, 6, 60) Y.
    fn joint_torque_regressor<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        const W: usize = NJ * NP;
        self.robot.check_dynamics().map_err(core_error)?;
        self.map_states(
            py,
            [("q", q), ("qd", qd), ("qdd", qdd)],
            "joint_torque_regressor",
            &[NJ, W],
            |r, [q, qd, qdd]| {
                let y = r.joint_torque_regressor(q, qd, qdd);
                std::array::from_fn::<f64, { NJ * W }, _>(|k| y[(k / W, k % W)])
            },
            None,
        )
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

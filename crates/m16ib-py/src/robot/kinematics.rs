//! `Robot`'s kinematics: FK, the Jacobian, the resolved-motion-rate IK and the closed form.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{rows4, rows6, vector6};
use crate::core_error;
use crate::options::ik_options;
use crate::robot::PyRobot;

#[pymethods]
impl PyRobot {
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
}

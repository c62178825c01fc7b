//! Inverse kinematics by the projected resolved-motion-rate algorithm of the
//! report (section "The twist trajectory", ref. \[2\]; Annex `reach.m`):
//!
//! Δθ = J⁺ T Δx + J⁺ (1 − T) J h
//!
//! Δx = λ [Q log(Qᵀ Q_f) ; p_f − p] is the orientation and position error of F_7
//! (base frame, rows ω then v like J) scaled by the step factor λ; T selects
//! the task: for orientation and for position independently none (0), the
//! component along the tool axis e = z_7 (L = e eᵀ), the two normal to it
//! (P = 1 − e eᵀ) or all three (1). h = −κ W (θ − θ̄) is the gradient of a
//! joint-limit cost pulling every joint toward mid-range θ̄, with
//! W = diag(1/(θ_max − θ_min)²); it moves only the task components T leaves
//! free, so it vanishes for the full 6-D task (the Annex swaps θ_min and θ_max
//! and pushes away from mid-range: docs/annex-defects.md §5). h shrinks by
//! [`NULL_SPACE_DECAY`] at every iteration so that the task converges to its
//! tolerance.
//!
//! With the geometric Jacobian (docs/annex-defects.md §1) the full step λ = 1 is a
//! Newton step and converges in a few iterations.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use std::f64::consts::TAU;

use crate::kinematics::fk::frames;
use crate::kinematics::jacobian::jacobian_from_frames;
use crate::kinematics::rates::JacobianSolver;
use crate::math::choice::Choice;
use crate::math::consts::NJ;
use crate::math::error::{Error, Result};
use crate::math::pose::{check_pose, pose_error, Pose};
use crate::model::robot::Robot;

/// Factor by which the joint-limit term h shrinks at every iteration. A
/// constant h would hold the task residual at about |Δθ_h|² (its
/// second-order effect on the task); shrinking it makes h a bounded nudge
/// toward mid-range early on and lets the last iterations converge
/// quadratically on the task.
pub const NULL_SPACE_DECAY: f64 = 0.5;

/// Which components of the orientation or position error the task controls
/// (the report's 0, 1, 2, 3 "orientation/positions" combinations).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TaskSelection {
    /// 0: none.
    None,
    /// 1: the component along the tool axis z_7 (L = e eᵀ).
    AlongToolAxis,
    /// 2: the two components normal to the tool axis (P = 1 − e eᵀ).
    NormalToToolAxis,
    /// 3: all three (the report's choice for the lift).
    #[default]
    Full,
}

impl Choice for TaskSelection {
    const ALL: &'static [TaskSelection] =
        &[TaskSelection::None, TaskSelection::AlongToolAxis, TaskSelection::NormalToToolAxis, TaskSelection::Full];

    fn name(self) -> &'static str {
        match self {
            TaskSelection::None => "none",
            TaskSelection::AlongToolAxis => "along-tool-axis",
            TaskSelection::NormalToToolAxis => "normal-to-tool-axis",
            TaskSelection::Full => "full",
        }
    }

    fn about(self) -> &'static str {
        match self {
            TaskSelection::None => "None of the three components (the report's 0)",
            TaskSelection::AlongToolAxis => "The component along the tool axis z_7 (the report's 1)",
            TaskSelection::NormalToToolAxis => "The two components normal to the tool axis (the report's 2)",
            TaskSelection::Full => "All three (the report's 3)",
        }
    }
}

impl TaskSelection {
    /// The 3×3 selection for the current tool axis `e`.
    fn matrix(self, e: &Vector3<f64>) -> Matrix3<f64> {
        let l = e * e.transpose();
        match self {
            TaskSelection::None => Matrix3::zeros(),
            TaskSelection::AlongToolAxis => l,
            TaskSelection::NormalToToolAxis => Matrix3::identity() - l,
            TaskSelection::Full => Matrix3::identity(),
        }
    }
}

/// Settings of the reach loop. The defaults solve the lift's points to
/// 1e-12 m and 1e-12 rad in two or three iterations from a warm start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkOptions {
    /// Task selection for the orientation rows.
    pub orientation: TaskSelection,
    /// Task selection for the position rows.
    pub position: TaskSelection,
    /// Step factor λ in (0, 1] (the Annex's damping `a`; 1 is a Newton step).
    pub step: f64,
    /// Gain κ of the joint-limit gradient h (≥ 0).
    pub null_space_gain: f64,
    /// Iteration limit (the Annex: 500).
    pub max_iterations: usize,
    /// Position tolerance on the selected components (m).
    pub position_tolerance: f64,
    /// Orientation tolerance on the selected components (rad).
    pub orientation_tolerance: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            orientation: TaskSelection::Full,
            position: TaskSelection::Full,
            step: 1.0,
            null_space_gain: 4.0,
            max_iterations: 100,
            position_tolerance: 1e-12,
            orientation_tolerance: 1e-12,
        }
    }
}

impl IkOptions {
    /// Checks every field's domain.
    pub fn validate(&self) -> Result<()> {
        if !(self.step > 0.0 && self.step <= 1.0) {
            return Err(Error::invalid("step", self.step, "the IK step factor must lie in (0, 1]"));
        }
        if !(self.null_space_gain.is_finite() && self.null_space_gain >= 0.0) {
            return Err(Error::invalid("null_space_gain", self.null_space_gain, "must be finite and ≥ 0"));
        }
        if self.max_iterations == 0 {
            return Err(Error::invalid("max_iterations", 0, "must be at least 1"));
        }
        for (name, tol) in
            [("position_tolerance", self.position_tolerance), ("orientation_tolerance", self.orientation_tolerance)]
        {
            if !(tol.is_finite() && tol > 0.0) {
                return Err(Error::invalid(name, tol, "must be finite and > 0"));
            }
        }
        Ok(())
    }
}

/// A converged IK solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkSolution {
    /// Joint angles θ (rad), within the joint ranges.
    pub q: Vector6<f64>,
    /// Iterations taken (0 when `q0` already solves the task).
    pub iterations: usize,
    /// |T_p (p_f − p)| at the solution (m).
    pub position_residual: f64,
    /// |T_o Q log(Qᵀ Q_f)| at the solution (rad).
    pub orientation_residual: f64,
}

/// Solves the task for `target` starting from `q0` (rad).
///
/// ```
/// use m16ib_core::{Robot, kinematics::ik::{ik, IkOptions}};
/// use nalgebra::Vector6;
/// let robot = Robot::m16ib(2.0);
/// let q = Vector6::new(1.9, -0.9, -2.2, -2.7, 1.6, -3.1);
/// let target = robot.fk(&q);
/// let start = q + Vector6::repeat(0.05);
/// let sol = ik(&robot, &target, &start, &IkOptions::default()).unwrap();
/// assert!((sol.q - q).amax() < 1e-9);
/// ```
pub fn ik(robot: &Robot, target: &Pose, q0: &Vector6<f64>, opts: &IkOptions) -> Result<IkSolution> {
    ik_interruptible(robot, target, q0, opts, &mut || false)
}

/// Iterations between two calls of the `interrupt` check of [`ik_interruptible`].
pub const CHECK_EVERY: usize = 1024;

/// [`ik`] that calls `interrupt` every [`CHECK_EVERY`] iterations and stops
/// with [`Error::Interrupted`] when it returns true (a Python binding checks
/// for Ctrl-C there; the core knows nothing of signals).
pub fn ik_interruptible(
    robot: &Robot,
    target: &Pose,
    q0: &Vector6<f64>,
    opts: &IkOptions,
    interrupt: &mut dyn FnMut() -> bool,
) -> Result<IkSolution> {
    opts.validate()?;
    check_pose(target)?;
    check_q0(q0)?;
    solve(robot, target, q0, opts, interrupt)
}

/// Checks that the start guess is finite.
pub(crate) fn check_q0(q0: &Vector6<f64>) -> Result<()> {
    if !q0.iter().all(|x| x.is_finite()) {
        return Err(Error::invalid("q0", format!("{:?}", q0.as_slice()), "must be finite"));
    }
    Ok(())
}

/// The reach loop of [`ik`] on inputs already checked (the hot loop of `lift`,
/// which checks its options, path and start guess once), asking `interrupt`
/// every [`CHECK_EVERY`] iterations whether to stop.
pub(crate) fn solve(
    robot: &Robot,
    target: &Pose,
    q0: &Vector6<f64>,
    opts: &IkOptions,
    interrupt: &mut dyn FnMut() -> bool,
) -> Result<IkSolution> {
    let q_mid = Vector6::from(robot.q_mid());
    let w = Vector6::from_fn(|i, _| 1.0 / (robot.q_max[i] - robot.q_min[i]).powi(2));

    let mut q = *q0;
    let mut iterations = 0;
    loop {
        let f = frames(robot, &q);
        let current = f[NJ];
        let e = current.rotation.matrix().column(2).into_owned();
        let (t_o, t_p) = (opts.orientation.matrix(&e), opts.position.matrix(&e));
        let (d_o, d_p) = pose_error(&current, target);
        let (res_o, res_p) = ((t_o * d_o).norm(), (t_p * d_p).norm());
        if res_p <= opts.position_tolerance && res_o <= opts.orientation_tolerance {
            let q = wrap_into_range(robot, q)?;
            return Ok(IkSolution { q, iterations, position_residual: res_p, orientation_residual: res_o });
        }
        if iterations == opts.max_iterations || !(res_o.is_finite() && res_p.is_finite()) {
            return Err(Error::IkNotConverged {
                target: target.translation.vector.into(),
                iterations,
                position_residual: res_p,
                orientation_residual: res_o,
            });
        }
        if iterations % CHECK_EVERY == CHECK_EVERY - 1 && interrupt() {
            return Err(Error::Interrupted { iterations });
        }
        iterations += 1;

        let j = jacobian_from_frames(&f);
        let mut t = Matrix6::zeros();
        t.fixed_view_mut::<3, 3>(0, 0).copy_from(&t_o);
        t.fixed_view_mut::<3, 3>(3, 3).copy_from(&t_p);
        let mut dx = Vector6::zeros();
        dx.fixed_rows_mut::<3>(0).copy_from(&(d_o * opts.step));
        dx.fixed_rows_mut::<3>(3).copy_from(&(d_p * opts.step));
        let mut rhs = t * dx;
        if opts.null_space_gain > 0.0 && t != Matrix6::identity() {
            let gain = opts.null_space_gain * NULL_SPACE_DECAY.powi(iterations as i32 - 1);
            let h = -gain * w.component_mul(&(q - q_mid));
            rhs += (Matrix6::identity() - t) * (j * h);
        }
        // Δθ = J⁺ (T Δx + (1 − T) J h): by LU where J is well conditioned, else
        // from the SVD (a pseudo-inverse near singularities).
        let dq = match JacobianSolver::new(&j).and_then(|lu| lu.solve(&rhs)) {
            Ok(dq) => dq,
            Err(_) => {
                let svd = j.svd(true, true);
                let eps = 1e-12 * svd.singular_values.max();
                svd.solve(&rhs, eps).unwrap_or_else(|_| Vector6::zeros())
            }
        };
        q += dq;
        // The Annex's overshoot correction, kept continuous: whole turns only
        // for an angle that has left its range (ranges wider than 2π stay usable).
        q = shift_into_range(robot, q);
    }
}

/// Moves each angle that lies outside its range by the whole turns that
/// bring it nearest to (ideally into) the range.
fn shift_into_range(robot: &Robot, mut q: Vector6<f64>) -> Vector6<f64> {
    for i in 0..NJ {
        let (lo, hi) = (robot.q_min[i], robot.q_max[i]);
        if q[i] > hi {
            q[i] -= TAU * ((q[i] - hi) / TAU).ceil();
        } else if q[i] < lo {
            q[i] += TAU * ((lo - q[i]) / TAU).ceil();
        }
    }
    q
}

/// [`shift_into_range`], failing (with the unshifted angle) when a joint cannot fit its range.
fn wrap_into_range(robot: &Robot, q: Vector6<f64>) -> Result<Vector6<f64>> {
    let shifted = shift_into_range(robot, q);
    robot.check_range(&shifted).map(|_| shifted).map_err(|e| match e {
        Error::JointOutOfRange { joint, min, max, .. } => {
            Error::JointOutOfRange { joint, value: q[joint - 1], min, max }
        }
        other => other,
    })
}

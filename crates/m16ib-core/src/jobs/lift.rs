//! The report's whole job (Annex `Tp3.m`): sample the path, solve each
//! point's IK warm-started from the previous one (with exact rates, from its
//! second-order Taylor prediction), get the joint rates, run the Newton–Euler
//! recursions.

use nalgebra::Vector6;

use crate::dynamics::rnea::inverse_dynamics;
use crate::kinematics::ik::{check_q0, solve, IkOptions};
use crate::kinematics::rates::{exact_rates, finite_difference_rates, RateMethod};
use crate::math::consts::NJ;
use crate::math::error::{Error, Number, Result};
use crate::model::robot::Robot;
use crate::timing::path::LinePath;
use crate::timing::trajectory::Trajectory;

/// Largest mismatch (rad) between a joint's step and the trapezoid integral of its
/// rates before consecutive IK solutions count as a branch jump.
pub const BRANCH_JUMP_TOLERANCE: f64 = 1e-2;

/// Everything `lift` needs besides the robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LiftSpec {
    /// The Cartesian path.
    pub path: LinePath,
    /// IK start guess for the first point (rad).
    pub q0: Vector6<f64>,
    /// Reach-loop settings.
    pub ik: IkOptions,
    /// How θ̇ and θ̈ are obtained.
    pub rates: RateMethod,
    /// Keep every member's ω, ω̇, c, ċ, c̈, F, σ in the result.
    pub keep_members: bool,
}

impl Default for LiftSpec {
    /// The report's lift (see [`LinePath::default`]) from its start guess
    /// (the default preset's, [`crate::model::presets::Preset::lift_q0`]), with exact rates.
    fn default() -> Self {
        LiftSpec {
            path: LinePath::default(),
            q0: Vector6::from(crate::model::presets::default_preset().lift_q0),
            ik: IkOptions::default(),
            rates: RateMethod::Exact,
            keep_members: false,
        }
    }
}

/// Plans the lift and computes its torques. Fails first, with
/// [`Error::MissingInertia`], for a robot without inertial data
/// ([`Robot::check_dynamics`]).
///
/// ```
/// use m16ib_core::{jobs::lift::{lift, LiftSpec}, Robot};
/// let traj = lift(&Robot::m16ib(2.0), &LiftSpec::default()).unwrap();
/// assert_eq!(traj.len(), 251);
/// ```
pub fn lift(robot: &Robot, spec: &LiftSpec) -> Result<Trajectory> {
    robot.check_dynamics()?;
    let path = &spec.path;
    path.validate()?;
    spec.ik.validate()?;
    check_q0(&spec.q0)?;
    let n = path.len();
    let at = |k: usize, e: Error| Error::PathPoint { index: k, count: n, t: path.time(k), source: Box::new(e) };

    // Within MAX_JOB_BYTES (checked by `validate`), and refused, not aborted, when the system has less.
    let mut traj = Trajectory::try_with_capacity(path.dt, n)?;
    let exact = spec.rates == RateMethod::Exact;
    let mut guess = spec.q0;
    for k in 0..n {
        let s = path.sample(path.time(k));
        let sol = solve(robot, &s.pose, &guess, &spec.ik, &mut || false).map_err(|e| at(k, e))?;
        let q = sol.q;
        guess = q;
        if exact {
            let (qd, qdd) = exact_rates(robot, &q, &s.xd, &s.xdd).map_err(|e| at(k, e))?;
            // Warm start of the next point from its Taylor prediction (error ≈ θ⃛ dt³/6).
            guess += (qd + qdd * (0.5 * path.dt)) * path.dt;
            traj.qd.push(qd);
            traj.qdd.push(qdd);
        }
        traj.t.push(s.t);
        traj.q.push(q);
        traj.ik_iterations.push(sol.iterations);
    }
    if exact {
        check_continuity(&traj).map_err(|(k, e)| at(k, e))?;
    } else {
        (traj.qd, traj.qdd) = finite_difference_rates(&traj.q, path.dt, spec.rates);
    }

    for k in 0..n {
        let (q, qd, qdd) = (&traj.q[k], &traj.qd[k], &traj.qdd[k]);
        // τ always from the fast recursion, so that it does not depend on `keep_members`.
        traj.tau.push(robot.rnea(q, qd, qdd));
        if spec.keep_members {
            traj.members.push(inverse_dynamics(robot, q, qd, qdd).members);
        }
    }
    traj.check_bounds("the lift", || {
        format!(
            "the path (height {} m in time {} s, dt {} s) and payload ({} kg) ask for more than the model can compute",
            Number(path.height),
            Number(path.duration),
            Number(path.dt),
            Number(robot.payload().mass)
        )
    })?;
    Ok(traj)
}

/// Each step θ_k − θ_{k−1} must match the trapezoid integral of the exact
/// rates; a larger gap means the IK jumped to another branch.
fn check_continuity(traj: &Trajectory) -> std::result::Result<(), (usize, Error)> {
    for k in 1..traj.len() {
        let step = traj.q[k] - traj.q[k - 1];
        let integral = (traj.qd[k] + traj.qd[k - 1]) * (0.5 * traj.dt);
        for i in 0..NJ {
            let mismatch = (step[i] - integral[i]).abs();
            if mismatch > BRANCH_JUMP_TOLERANCE {
                return Err((k, Error::BranchJump { joint: i + 1, jump: step[i], mismatch }));
            }
        }
    }
    Ok(())
}

//! What the writers derive from a trajectory besides θ, θ̇, θ̈ and τ: the
//! link frames of a URDF-like kinematic tree, the end-effector motion in the
//! base frame, and every joint's force and moment in the base frame.
//!
//! The tree is base → link 1 → … → link 6 → tip, under the robot's own
//! names ([`frame_names`]; for the M-16iB `base_link` → `link_1` … → `tool0`). Link i's
//! frame sits at O_i with the joint-i axis as z and turns with θ_i:
//!
//! link_i = F_i · Rz(θ_i),  F_{i+1} = link_i · D_i,  D_i = Tz(b_i) · Tx(a_i) · Rx(α_i),
//!
//! (the report's T_i = Rz(θ_i) · D_i split at the joint), so the transform of
//! link_{i+1} in link_i is D_i · Rz(θ_{i+1}), exactly what a revolute joint of
//! a URDF does, and `tool0` = link_6 · D_6 is F_7, the flange where the block sits.

use m16ib_core::dynamics::rnea::{inverse_dynamics, MemberState};
use m16ib_core::kinematics::fk::frames;
use m16ib_core::kinematics::jacobian::{jacobian, jacobian_dot_qdot};
use m16ib_core::{Error, Result, Trajectory};
use m16ib_core::{Pose, Robot, NJ, NM};
use nalgebra::{Rotation3, Translation3, Vector3, Vector6};

/// Frame names of the tree, root first, as the robot names them
/// ([`Robot::names`]): the base link, the links of joints 1 … 6, the tip link
/// (for the built-in M-16iB `base_link`, `link_1` … `link_6`, `tool0`).
pub fn frame_names(robot: &Robot) -> [&str; NJ + 2] {
    let n = robot.names();
    std::array::from_fn(|k| match k {
        0 => n.base.as_str(),
        k if k <= NJ => n.links[k - 1].as_str(),
        _ => n.tip.as_str(),
    })
}

/// M_i, F_{i+1} in link_i (i = 1 … 6): for a DH row D_i = Tz(b_i) · Tx(a_i) · Rx(α_i).
pub fn dh_fixed(robot: &Robot, i: usize) -> Pose {
    robot.kinematics().placement(i - 1)
}

fn rz(theta: f64) -> Pose {
    Pose::from_parts(Translation3::identity(), Rotation3::from_axis_angle(&Vector3::z_axis(), theta))
}

/// The transform of each frame of [`frame_names`] after the root in its
/// parent: `local[k]` places frame k + 1 in frame k.
pub fn local_transforms(robot: &Robot, q: &Vector6<f64>) -> [Pose; NJ + 1] {
    let mut local = [Pose::identity(); NJ + 1];
    local[0] = robot.kinematics().base() * rz(q[0]);
    for i in 1..NJ {
        local[i] = dh_fixed(robot, i) * rz(q[i]);
    }
    local[NJ] = dh_fixed(robot, NJ);
    local
}

/// Every frame of [`frame_names`] in the base frame (`[0]` is the identity).
pub fn tree_frames(robot: &Robot, q: &Vector6<f64>) -> [Pose; NJ + 2] {
    let f = frames(robot, q);
    let mut out = [Pose::identity(); NJ + 2];
    for i in 1..=NJ {
        out[i] = f[i - 1] * rz(q[i - 1]);
    }
    out[NJ + 1] = f[NJ];
    out
}

/// Motion of O_7 (the flange origin, where the block sits) in the base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EndEffector {
    /// Pose of F_7 in the base frame.
    pub pose: Pose,
    /// ṗ = J_v θ̇ (m/s).
    pub velocity: Vector3<f64>,
    /// p̈ = J_v θ̈ + (J̇θ̇)_v (m/s²), gravity not included.
    pub acceleration: Vector3<f64>,
    /// ω = J_ω θ̇ (rad/s).
    pub angular_velocity: Vector3<f64>,
    /// ω̇ = J_ω θ̈ + (J̇θ̇)_ω (rad/s²).
    pub angular_acceleration: Vector3<f64>,
}

/// The end effector's motion from θ, θ̇, θ̈ (Jacobian rows ω then v).
pub fn end_effector(robot: &Robot, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>) -> EndEffector {
    let j = jacobian(robot, q);
    let twist = j * qd;
    let accel = j * qdd + jacobian_dot_qdot(robot, q, qd);
    EndEffector {
        pose: m16ib_core::kinematics::fk::fk(robot, q),
        velocity: twist.fixed_rows::<3>(3).into_owned(),
        acceleration: accel.fixed_rows::<3>(3).into_owned(),
        angular_velocity: twist.fixed_rows::<3>(0).into_owned(),
        angular_acceleration: accel.fixed_rows::<3>(0).into_owned(),
    }
}

/// The force F_i and moment σ_i (about O_i) that member i−1 exerts on member
/// i, turned from F_i into base-frame axes. Index 6 is the payload (member 7,
/// at O_7, in F_7 in the recursion).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    /// Force (N), base-frame axes.
    pub force: Vector3<f64>,
    /// Moment about O_i (N·m), base-frame axes.
    pub moment: Vector3<f64>,
}

/// The wrenches of members 1 … 7 in base-frame axes.
pub fn wrenches(robot: &Robot, q: &Vector6<f64>, members: &[MemberState; NM]) -> [Wrench; NM] {
    let f = frames(robot, q);
    std::array::from_fn(|i| {
        let r = f[i].rotation; // F_{i+1} for member i+1; F_7 for the payload (member 7)
        Wrench { force: r * members[i].f, moment: r * members[i].sigma }
    })
}

/// Every member's state at sample k: the trajectory's own when it kept them
/// (`LiftSpec::keep_members`), else recomputed with the recursion.
pub fn members_at(robot: &Robot, traj: &Trajectory, k: usize) -> [MemberState; NM] {
    match traj.members.get(k) {
        Some(m) => *m,
        None => inverse_dynamics(robot, &traj.q[k], &traj.qd[k], &traj.qdd[k]).members,
    }
}

/// Checks that a trajectory can be drawn or logged: at least one sample,
/// every per-sample vector as long as `t`, times finite, ≥ 0 and increasing,
/// every value finite.
pub fn check_trajectory(traj: &Trajectory) -> Result<()> {
    let n = traj.len();
    let bad = |reason: String| Error::invalid("trajectory", format!("{n} samples"), reason);
    if n == 0 {
        return Err(bad("has no samples".into()));
    }
    for (name, len) in [("q", traj.q.len()), ("qd", traj.qd.len()), ("qdd", traj.qdd.len()), ("tau", traj.tau.len())] {
        if len != n {
            return Err(bad(format!("has {len} values of {name} for {n} times")));
        }
    }
    if !traj.members.is_empty() && traj.members.len() != n {
        return Err(bad(format!("has {} member states for {n} times", traj.members.len())));
    }
    for k in 0..n {
        let t = traj.t[k];
        if !t.is_finite() || t < 0.0 || (k > 0 && t <= traj.t[k - 1]) {
            return Err(bad(format!("time {t} s at sample {k} is not finite, ≥ 0 and increasing")));
        }
        let finite =
            [&traj.q[k], &traj.qd[k], &traj.qdd[k], &traj.tau[k]].iter().all(|v| v.iter().all(|x| x.is_finite()));
        if !finite {
            return Err(bad(format!("holds a value that is not finite at sample {k} (t = {t} s)")));
        }
    }
    Ok(())
}

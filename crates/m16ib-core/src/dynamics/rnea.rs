//! Newton–Euler inverse dynamics in the report's form (section "Recursive
//! inverse dynamics"): the outward recursion of eqs. (2)–(10) for the
//! kinematics of every member, then the inward recursion of eqs. (11)–(17)
//! for the joint forces F_i and moments σ_i. The payload is member 7, rigidly
//! fixed to link 6 (Q_7 = 1, a_7 = 0, no joint).
//!
//! Frames: ω_i, ω̇_i, c_i, ċ_i, c̈_i, ρ_i, δ_i and I_i are in F_{i+1} (the
//! frame carried by member i); F_i and σ_i, the force and moment that member
//! i−1 exerts on member i at O_i, are in F_i. τ_i = σ_i · z_i is the motor
//! torque of joint i, positive about z_i.
//!
//! Gravity enters as the base acceleration c̈_0 = −g = [0, 0, +9.81] m/s²
//! (the Annex's `cdotdot_zero = [0 0 -9.81]` flips it: docs/annex-defects.md §2), and
//! eq. (10) is applied as printed (not the Annex's version: docs/annex-defects.md §3).
//!
//! Any chain of [`crate::model::chain::Kinematics`] works: Q_i and a_i come
//! from T_i = Rz(θ_i) M_i, and where F_1 is not the base frame (a URDF
//! chain) c̈_0 = −g and δ_0 (from the base origin to O_1) are expressed in
//! F_1; F_1 and σ_1 are then in F_1 too.

use nalgebra::{Matrix3, Vector3, Vector6};

use crate::math::consts::{NJ, NM};
use crate::model::robot::Robot;

/// Per-member results of the recursion (member i = index i−1; index 6 is the payload).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MemberState {
    /// ω_i, angular velocity (rad/s), in F_{i+1}.
    pub omega: Vector3<f64>,
    /// ω̇_i, angular acceleration (rad/s²), in F_{i+1}.
    pub omega_dot: Vector3<f64>,
    /// c_i, position of the centre of mass from the base origin (m), in F_{i+1} axes.
    pub c: Vector3<f64>,
    /// ċ_i, velocity of the centre of mass (m/s), in F_{i+1}.
    pub c_dot: Vector3<f64>,
    /// c̈_i, acceleration of the centre of mass with gravity folded in (m/s²), in F_{i+1}.
    pub c_ddot: Vector3<f64>,
    /// F_i, force exerted on member i by member i−1 (N), in F_i.
    pub f: Vector3<f64>,
    /// σ_i, moment about O_i exerted on member i by member i−1 (N·m), in F_i.
    pub sigma: Vector3<f64>,
}

/// Joint torques and every member's state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dynamics {
    /// τ: motor torques (N·m), positive about each joint's z axis.
    pub tau: Vector6<f64>,
    /// Members 1…6 and the payload (member 7).
    pub members: [MemberState; NM],
}

/// Q_i and a_i of member i (1-based; member 7 is the payload: Q_7 = 1, a_7 = 0).
#[inline]
fn member_transform(robot: &Robot, q: &Vector6<f64>, i: usize) -> (Matrix3<f64>, Vector3<f64>) {
    if i <= NJ {
        robot.kin.transform(i - 1, q[i - 1])
    } else {
        (Matrix3::identity(), Vector3::zeros())
    }
}

/// Inverse dynamics with every member's state: eqs. (2)–(17).
pub fn inverse_dynamics(robot: &Robot, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>) -> Dynamics {
    let e = Vector3::z(); // eq. (2)
    let mut out = Dynamics::default();
    let mut qa = [(Matrix3::identity(), Vector3::zeros()); NM];

    // Outward recursion, i = 1 … 7. "prev" holds member i−1 (member 0 is the base).
    let (mut w, mut wd) = (Vector3::zeros(), Vector3::zeros()); // ω_0, ω̇_0
                                                                // The base frame seen from F_1 (the identity for a DH chain): B = (R_B, p_B).
    let base = robot.kin.base();
    let r_bt = base.rotation.matrix().transpose();
    let (mut c, mut cd) = (Vector3::zeros(), Vector3::zeros()); // c_0, ċ_0
    let mut cdd = r_bt * -robot.gravity; // c̈_0 = −g, in F_1
    let mut delta = r_bt * base.translation.vector; // δ_0: from the base origin to O_1, in F_1
    for i in 1..=NM {
        let (qi, ai) = member_transform(robot, q, i);
        qa[i - 1] = (qi, ai);
        let (thd, thdd) = if i <= NJ { (qd[i - 1], qdd[i - 1]) } else { (0.0, 0.0) };
        let rho = robot.members[i - 1].rho;
        let qt = qi.transpose();

        let w_i = qt * (w + e * thd); // eq. (3)
        let wd_i = qt * (wd + w.cross(&(e * thd)) + e * thdd); // eq. (4)
        let delta_i = qt * ai - rho; // eq. (5)
        let c_i = qt * (c + delta) + rho; // eq. (6)
        let u = w.cross(&delta); // eq. (7): u_{i−1}
        let v_i = w_i.cross(&rho); // eq. (8)
        let cd_i = qt * (cd + u) + v_i; // eq. (9)
        let cdd_i = qt * (cdd + wd.cross(&delta) + w.cross(&u)) + wd_i.cross(&rho) + w_i.cross(&v_i); // eq. (10)

        out.members[i - 1] =
            MemberState { omega: w_i, omega_dot: wd_i, c: c_i, c_dot: cd_i, c_ddot: cdd_i, ..Default::default() };
        (w, wd, c, cd, cdd, delta) = (w_i, wd_i, c_i, cd_i, cdd_i, delta_i);
    }

    // Inward recursion, i = 7 … 1. F_8 = 0, σ_8 = 0.
    let (mut f_next, mut sigma_next) = (Vector3::zeros(), Vector3::zeros());
    for i in (1..=NM).rev() {
        let (qi, ai) = qa[i - 1];
        let body = &robot.members[i - 1];
        let s = &mut out.members[i - 1];
        let f_i = qi * (body.mass * s.c_ddot + f_next); // eqs. (12)–(13)
        let h_dot = body.inertia * s.omega_dot + s.omega.cross(&(body.inertia * s.omega)); // eq. (17)
        let sigma_i =
            qi * (h_dot + (body.mass * body.rho).cross(&s.c_ddot) + (qi.transpose() * ai).cross(&f_next) + sigma_next); // eq. (16)
        s.f = f_i;
        s.sigma = sigma_i;
        if i <= NJ {
            // The joint's own rotor, N²·J_m θ̈_i, besides the links' moment about its axis.
            out.tau[i - 1] = sigma_i.z + robot.armature()[i - 1] * qdd[i - 1];
        }
        (f_next, sigma_next) = (f_i, sigma_i);
    }
    out
}

/// Joint torques τ only.
pub fn rnea(robot: &Robot, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>) -> Vector6<f64> {
    inverse_dynamics(robot, q, qd, qdd).tau
}

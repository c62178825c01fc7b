//! What each motor must deliver for a joint motion: the joint's torque τ_L
//! (the recursion's, link side) seen through the gearbox, plus the rotor's
//! inertia and friction ([`Drives`]). Per joint, with sign(0) = 0:
//!
//! ```text
//! ω_m = N·θ̇,   α_m = N·θ̈
//! τ_m = J_m·α_m + B·ω_m + T_c·sign(ω_m) + τ_L/(N·η)   while the motor drives the load (τ_L·θ̇ ≥ 0)
//! τ_m = J_m·α_m + B·ω_m + T_c·sign(ω_m) + τ_L·η/N     while the load drives the motor (τ_L·θ̇ < 0)
//! ```
//!
//! sign(ω_m) is 0 for |ω_m| ≤ [`STANDSTILL_RAD_S`]: a joint that does not move
//! in the plan (the report's joint 1) has rates of rounding size, ~1e-18 rad/s,
//! whose sign would otherwise switch the full Coulomb torque on and off.
//!
//! The gearbox loses (1 − η) of the power that flows through it, whichever
//! way it flows. With η = 1 the joint-side equivalent N·τ_m is Robotics
//! Toolbox's convention (`rne` with `Jm`, `G`, `B`, `Tc`): τ_L + N²J_m θ̈ +
//! N²B θ̇ + N T_c sign(θ̇); without friction it is Pinocchio's τ with
//! `model.armature` = N²·J_m.

use nalgebra::Vector6;

use crate::math::consts::NJ;
use crate::model::drives::Drives;

/// Motor speeds of at most this magnitude (rad/s, 1e-8 rpm) count as standstill for
/// the sign of the Coulomb friction.
pub const STANDSTILL_RAD_S: f64 = 1e-9;

/// sign(ω) with sign(ω) = 0 at standstill (|ω| ≤ [`STANDSTILL_RAD_S`]).
pub(crate) fn sign(w: f64) -> f64 {
    if w > STANDSTILL_RAD_S {
        1.0
    } else if w < -STANDSTILL_RAD_S {
        -1.0
    } else {
        0.0
    }
}

/// (τ_m, ω_m): the motor torques (N·m) and speeds (rad/s) for joint rates θ̇,
/// accelerations θ̈ and joint torques τ_L.
pub fn motor_torques(
    drives: &Drives,
    qd: &Vector6<f64>,
    qdd: &Vector6<f64>,
    tau_l: &Vector6<f64>,
) -> (Vector6<f64>, Vector6<f64>) {
    let mut tau_m = Vector6::zeros();
    let mut omega_m = Vector6::zeros();
    for i in 0..NJ {
        let (n, eta) = (drives.gear_ratio[i], drives.efficiency[i]);
        let (w, alpha) = (n * qd[i], n * qdd[i]);
        let load = if tau_l[i] * qd[i] >= 0.0 { tau_l[i] / (n * eta) } else { tau_l[i] * eta / n };
        tau_m[i] = drives.rotor_inertia[i] * alpha + drives.viscous[i] * w + drives.coulomb[i] * sign(w) + load;
        omega_m[i] = w;
    }
    (tau_m, omega_m)
}

/// [`motor_torques`] at every sample k of θ̇_k, θ̈_k, τ_k (as many as the shortest of the three).
pub fn motor_trajectory(
    drives: &Drives,
    qd: &[Vector6<f64>],
    qdd: &[Vector6<f64>],
    tau: &[Vector6<f64>],
) -> (Vec<Vector6<f64>>, Vec<Vector6<f64>>) {
    qd.iter().zip(qdd).zip(tau).map(|((qd, qdd), tau)| motor_torques(drives, qd, qdd, tau)).unzip()
}

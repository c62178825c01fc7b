//! The bias terms of the equation of motion τ = M(θ) θ̈ + h(θ, θ̇):
//! h(θ, θ̇) = C(θ, θ̇) θ̇ + g(θ), the Coriolis, centrifugal and gravity
//! torques, and g(θ) alone. Featherstone, *Rigid Body Dynamics Algorithms*
//! (2008), §6.1: the equation of motion τ = H q̈ + C, whose bias vector C
//! (h here; the book's H is M) is computed by inverse dynamics with q̈ = 0.
//! Pinocchio calls h `nonLinearEffects`.
//!
//! Both are the Newton–Euler recursion ([`Robot::rnea`]) with θ̈ = 0, and
//! for g also θ̇ = 0: the name, not a new algorithm, is what this file adds,
//! so that forward dynamics reads θ̈ = M⁻¹ (τ − h) in the book's terms
//! ([`crate::dynamics::crba`], [`crate::dynamics::aba`]).

use nalgebra::Vector6;

use crate::model::robot::Robot;

/// h(θ, θ̇) = C(θ, θ̇) θ̇ + g(θ) (N·m): the torques at θ̈ = 0.
pub fn nonlinear_effects(robot: &Robot, q: &Vector6<f64>, qd: &Vector6<f64>) -> Vector6<f64> {
    robot.rnea(q, qd, &Vector6::zeros())
}

/// g(θ) (N·m): the torques that hold the arm still against gravity (θ̇ = θ̈ = 0).
pub fn gravity_torques(robot: &Robot, q: &Vector6<f64>) -> Vector6<f64> {
    let z = Vector6::zeros();
    robot.rnea(q, &z, &z)
}

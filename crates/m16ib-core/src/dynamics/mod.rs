//! What the motors must deliver, and what torques do: the report's outward and
//! inward recursion (the reference), its fast form, the mass matrix, h and g,
//! forward dynamics two ways, many states on every core, the motors behind
//! their gearboxes, and the reducers' life under the load.

pub mod aba;
pub mod batch;
pub mod crba;
pub mod fd_cholesky;
pub mod motor;
pub mod nonlinear_effects;
pub mod reducer;
pub mod regressor;
pub mod rnea;
pub(crate) mod rnea_fast;

use crate::model::robot::Robot;
use nalgebra::{Matrix6, Vector6};

/// The dynamic algorithms as methods, under the same names as the free functions.
impl Robot {
    /// Motor torques τ (N·m) for θ, θ̇, θ̈: the recursion of [`rnea::rnea`] in
    /// its fast form (`rnea_fast`), equal to it within 1e-12 relative. No heap allocation.
    ///
    /// ```
    /// use m16ib_core::Robot;
    /// use nalgebra::Vector6;
    /// let robot = Robot::m16ib(2.0);
    /// let z = Vector6::zeros();
    /// let tau = robot.rnea(&z, &z, &z);
    /// assert!(tau[0].abs() < 1e-9); // gravity has no moment about the vertical axis 1
    /// ```
    #[inline]
    pub fn rnea(&self, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>) -> Vector6<f64> {
        rnea_fast::rnea(&self.bodies, q, qd, qdd)
    }

    /// True when [`Robot::rnea`] runs the code specialised for the M-16iB's links 1–5.
    pub fn rnea_is_specialised(&self) -> bool {
        rnea_fast::is_specialised(&self.bodies)
    }

    /// τ and every member's state: [`rnea::inverse_dynamics`].
    pub fn inverse_dynamics(&self, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>) -> rnea::Dynamics {
        rnea::inverse_dynamics(self, q, qd, qdd)
    }

    /// Joint-space inertia matrix M(θ) (kg·m²), payload included, exactly symmetric: [`crba::mass_matrix`].
    ///
    /// ```
    /// use m16ib_core::Robot;
    /// use nalgebra::Vector6;
    /// let robot = Robot::m16ib(2.0);
    /// let q = Vector6::new(0.3, -0.5, 0.8, 1.2, -0.7, 2.0);
    /// let m = robot.mass_matrix(&q);
    /// assert_eq!(m, m.transpose());
    /// // Column 2 is the torque of a unit θ̈_2 less the gravity torques.
    /// let e2 = Vector6::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0);
    /// let col = robot.rnea(&q, &Vector6::zeros(), &e2) - robot.gravity_torques(&q);
    /// assert!((m.column(1) - col).amax() < 1e-9 * col.amax());
    /// ```
    pub fn mass_matrix(&self, q: &Vector6<f64>) -> Matrix6<f64> {
        crba::mass_matrix(self, q)
    }

    /// h(θ, θ̇) = C(θ, θ̇) θ̇ + g(θ) (N·m), the torques at θ̈ = 0: [`nonlinear_effects::nonlinear_effects`].
    pub fn nonlinear_effects(&self, q: &Vector6<f64>, qd: &Vector6<f64>) -> Vector6<f64> {
        nonlinear_effects::nonlinear_effects(self, q, qd)
    }

    /// g(θ) (N·m), the torques that hold the arm still: [`nonlinear_effects::gravity_torques`].
    pub fn gravity_torques(&self, q: &Vector6<f64>) -> Vector6<f64> {
        nonlinear_effects::gravity_torques(self, q)
    }

    /// θ̈ (rad/s²) for the motor torques τ at θ, θ̇, the inverse of [`Robot::rnea`]: [`aba::forward_dynamics`].
    ///
    /// ```
    /// use m16ib_core::Robot;
    /// use nalgebra::Vector6;
    /// let robot = Robot::m16ib(2.0);
    /// let (q, qd) = (Vector6::new(0.1, -0.4, 0.3, 0.2, 0.5, -0.1), Vector6::repeat(0.5));
    /// let qdd = Vector6::new(1.0, -2.0, 0.5, 3.0, -1.0, 2.0);
    /// let tau = robot.rnea(&q, &qd, &qdd);
    /// assert!((robot.forward_dynamics(&q, &qd, &tau) - qdd).amax() < 1e-9);
    /// ```
    pub fn forward_dynamics(&self, q: &Vector6<f64>, qd: &Vector6<f64>, tau: &Vector6<f64>) -> Vector6<f64> {
        aba::forward_dynamics(self, q, qd, tau)
    }

    /// The same θ̈ as [`Robot::forward_dynamics`], by M(θ)⁻¹ (τ − h(θ, θ̇)) with
    /// the LTDL factorisation: [`fd_cholesky::forward_dynamics_cholesky`].
    ///
    /// ```
    /// use m16ib_core::Robot;
    /// use nalgebra::Vector6;
    /// let robot = Robot::m16ib(2.0);
    /// let (q, qd, tau) = (Vector6::new(0.1, -0.4, 0.3, 0.2, 0.5, -0.1), Vector6::repeat(0.5), Vector6::repeat(3.0));
    /// let (aba, ltdl) = (robot.forward_dynamics(&q, &qd, &tau), robot.forward_dynamics_cholesky(&q, &qd, &tau));
    /// assert!((aba - ltdl).amax() < 1e-10 * aba.amax());
    /// ```
    pub fn forward_dynamics_cholesky(&self, q: &Vector6<f64>, qd: &Vector6<f64>, tau: &Vector6<f64>) -> Vector6<f64> {
        fd_cholesky::forward_dynamics_cholesky(self, q, qd, tau)
    }
}

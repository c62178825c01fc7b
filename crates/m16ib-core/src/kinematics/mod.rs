//! Where the arm is and how it moves: forward kinematics, the geometric
//! Jacobian and J̇θ̇, exact joint rates along a path, the report's projected
//! resolved-motion-rate IK (the reach loop) and every IK branch in closed form
//! with FANUC's configuration names.

pub mod configuration;
pub mod fk;
pub mod ik;
pub mod ik_closed;
pub mod jacobian;
pub mod rates;

use crate::math::error::Result;
use crate::math::pose::Pose;
use crate::model::robot::Robot;
use nalgebra::{Matrix6, Vector6};

/// The kinematic algorithms as methods, under the same names as the free functions.
impl Robot {
    /// Pose of F_7 in the base frame: [`fk::fk`].
    pub fn fk(&self, q: &Vector6<f64>) -> Pose {
        fk::fk(self, q)
    }

    /// Geometric Jacobian of O_7, rows ω then v (base frame): [`jacobian::jacobian`].
    pub fn jacobian(&self, q: &Vector6<f64>) -> Matrix6<f64> {
        jacobian::jacobian(self, q)
    }

    /// Projected resolved-motion-rate IK: [`ik::ik`].
    pub fn ik(&self, target: &Pose, q0: &Vector6<f64>, opts: &ik::IkOptions) -> Result<ik::IkSolution> {
        ik::ik(self, target, q0, opts)
    }

    /// [`Robot::ik`] that asks `interrupt` now and then whether to stop: [`ik::ik_interruptible`].
    pub fn ik_interruptible(
        &self,
        target: &Pose,
        q0: &Vector6<f64>,
        opts: &ik::IkOptions,
        interrupt: &mut dyn FnMut() -> bool,
    ) -> Result<ik::IkSolution> {
        ik::ik_interruptible(self, target, q0, opts, interrupt)
    }

    /// Every closed-form IK solution of `target`, up to 8: [`ik_closed::ik_all`].
    pub fn ik_all(&self, target: &Pose) -> Result<Vec<ik_closed::ClosedSolution>> {
        ik_closed::ik_all(self, target)
    }

    /// The closed-form IK solution inside the limits nearest to `q_ref`: [`ik_closed::ik_nearest`].
    pub fn ik_nearest(&self, target: &Pose, q_ref: &Vector6<f64>) -> Result<ik_closed::ClosedSolution> {
        ik_closed::ik_nearest(self, target, q_ref)
    }
}

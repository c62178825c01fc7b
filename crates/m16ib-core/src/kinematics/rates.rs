//! Joint rates and accelerations along a path.
//!
//! Exact, from the path's twist (the default): differentiating ẋ = J θ̇ gives
//!
//! θ̇ = J⁻¹ ẋ,   θ̈ = J⁻¹ (ẍ − J̇ θ̇).
//!
//! For comparison, the Annex's finite differences (`Tp3.m`, docs/annex-defects.md §6):
//! backward differences θ̇_k = (θ_k − θ_{k−1})/dt with θ̇_0 = 0, optionally
//! smoothed by a causal 4-tap moving average (weights 1/4; the Annex's 1/5
//! weights also scale the rates by 0.8). Both lag the true rates.

use nalgebra::{Matrix6, Vector6};

use crate::kinematics::fk::frames;
use crate::kinematics::jacobian::{jacobian_dot_qdot_from_frames, jacobian_from_frames};
use crate::math::choice::Choice;
use crate::math::error::{Error, Result};
use crate::model::robot::Robot;

/// Smallest reciprocal condition number σ_min/σ_max of J accepted for inversion.
pub const MIN_RCOND: f64 = 1e-10;

/// How joint rates and accelerations are obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RateMethod {
    /// θ̇ = J⁻¹ẋ, θ̈ = J⁻¹(ẍ − J̇θ̇): exact on the path.
    #[default]
    Exact,
    /// Backward differences of the IK samples, as the Annex feeds the recursion.
    FiniteDifference,
    /// Backward differences smoothed by a causal 4-tap moving average, as the Annex plots them.
    FiniteDifferenceFiltered,
}

impl Choice for RateMethod {
    const ALL: &'static [RateMethod] =
        &[RateMethod::Exact, RateMethod::FiniteDifference, RateMethod::FiniteDifferenceFiltered];

    fn name(self) -> &'static str {
        match self {
            RateMethod::Exact => "exact",
            RateMethod::FiniteDifference => "finite-difference",
            RateMethod::FiniteDifferenceFiltered => "finite-difference-filtered",
        }
    }

    fn about(self) -> &'static str {
        match self {
            RateMethod::Exact => "θ̇ = J⁻¹ẋ, θ̈ = J⁻¹(ẍ − J̇θ̇), exact on the path",
            RateMethod::FiniteDifference => "Backward differences of the IK samples (the report's Annex)",
            RateMethod::FiniteDifferenceFiltered => {
                "Backward differences and a 4-tap moving average (as the report plots them)"
            }
        }
    }
}

/// J, LU-factorised once for several right-hand sides; refuses a
/// (numerically) singular J.
pub struct JacobianSolver {
    lu: nalgebra::LU<f64, nalgebra::U6, nalgebra::U6>,
}

impl JacobianSolver {
    /// Factorises J. The conditioning is estimated from the pivots of the LU
    /// factorisation with partial pivoting, min |u_ii| / max |u_ii|, which is
    /// at most a small multiple of σ_min/σ_max away for these 6×6 matrices.
    pub fn new(j: &Matrix6<f64>) -> Result<Self> {
        let lu = j.lu();
        let d = lu.u().diagonal().map(f64::abs);
        let rcond = d.min() / d.max();
        if rcond.is_nan() || rcond < MIN_RCOND {
            return Err(Error::Singular { rcond: if rcond.is_nan() { 0.0 } else { rcond } });
        }
        Ok(JacobianSolver { lu })
    }

    /// J⁻¹ b.
    pub fn solve(&self, b: &Vector6<f64>) -> Result<Vector6<f64>> {
        self.lu.solve(b).filter(|x| x.iter().all(|v| v.is_finite())).ok_or(Error::Singular { rcond: 0.0 })
    }
}

/// Exact (θ̇, θ̈) at θ for the task twist ẋ and its rate ẍ (rows ω then v, base frame).
pub fn exact_rates(
    robot: &Robot,
    q: &Vector6<f64>,
    xd: &Vector6<f64>,
    xdd: &Vector6<f64>,
) -> Result<(Vector6<f64>, Vector6<f64>)> {
    let f = frames(robot, q);
    let j = JacobianSolver::new(&jacobian_from_frames(&f))?;
    let qd = j.solve(xd)?;
    let qdd = j.solve(&(xdd - jacobian_dot_qdot_from_frames(&f, &qd)))?;
    Ok((qd, qdd))
}

/// Backward differences x'_k = (x_k − x_{k−1})/dt, x'_0 = 0.
pub fn backward_difference(x: &[Vector6<f64>], dt: f64) -> Vec<Vector6<f64>> {
    (0..x.len()).map(|k| if k == 0 { Vector6::zeros() } else { (x[k] - x[k - 1]) / dt }).collect()
}

/// Causal 4-tap moving average y_k = (x_k + x_{k−1} + x_{k−2} + x_{k−3})/4 (x_{<0} = 0, like MATLAB's `filter`).
pub fn moving_average4(x: &[Vector6<f64>]) -> Vec<Vector6<f64>> {
    (0..x.len()).map(|k| (k.saturating_sub(3)..=k).map(|m| x[m]).sum::<Vector6<f64>>() / 4.0).collect()
}

/// (θ̇, θ̈) from samples by the chosen finite-difference method (not [`RateMethod::Exact`]).
pub fn finite_difference_rates(
    q: &[Vector6<f64>],
    dt: f64,
    method: RateMethod,
) -> (Vec<Vector6<f64>>, Vec<Vector6<f64>>) {
    let qd = backward_difference(q, dt);
    let qdd = backward_difference(&qd, dt);
    match method {
        RateMethod::FiniteDifferenceFiltered => (moving_average4(&qd), moving_average4(&qdd)),
        _ => (qd, qdd),
    }
}

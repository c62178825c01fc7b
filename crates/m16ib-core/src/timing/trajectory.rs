//! A sampled joint trajectory with its torques: what `lift` produces and
//! what the writers and the summary read.

use nalgebra::Vector6;

use crate::dynamics::motor::motor_trajectory;
use crate::dynamics::rnea::MemberState;
use crate::math::consts::{MAX_ACCELERATION, MAX_ANGLE, MAX_SPEED, MAX_TORQUE, NM};
use crate::math::error::{Error, Number, Result};
use crate::model::drives::Drives;

/// Samples k = 0 … N−1 at t_k = k·dt.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trajectory {
    /// Sample period (s).
    pub dt: f64,
    /// t_k (s).
    pub t: Vec<f64>,
    /// θ (rad).
    pub q: Vec<Vector6<f64>>,
    /// θ̇ (rad/s).
    pub qd: Vec<Vector6<f64>>,
    /// θ̈ (rad/s²).
    pub qdd: Vec<Vector6<f64>>,
    /// τ (N·m).
    pub tau: Vec<Vector6<f64>>,
    /// Every member's state from the recursion (empty unless asked for).
    pub members: Vec<[MemberState; NM]>,
    /// IK iterations per sample (empty for trajectories not made by IK).
    pub ik_iterations: Vec<usize>,
    /// τ_m, each motor's torque (N·m; empty unless drives are given: [`crate::dynamics::motor`]).
    pub tau_motor: Vec<Vector6<f64>>,
    /// ω_m = N·θ̇, each motor's speed (rad/s; empty unless drives are given).
    pub speed_motor: Vec<Vector6<f64>>,
}

impl Trajectory {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The same trajectory with each motor's torque and speed behind `drives`
    /// ([`crate::dynamics::motor::motor_trajectory`]; needs θ̇, θ̈ and τ).
    pub fn with_motors(mut self, drives: &Drives) -> Trajectory {
        (self.tau_motor, self.speed_motor) = motor_trajectory(drives, &self.qd, &self.qdd, &self.tau);
        self
    }

    /// An empty trajectory of period `dt` with room for `n` samples of every
    /// vector but `members`, or [`Error::OutOfMemory`] when the system has
    /// not that much (never an abort).
    pub fn try_with_capacity(dt: f64, n: usize) -> Result<Trajectory> {
        let mut traj = Trajectory { dt, ..Default::default() };
        let per_sample = 2 * size_of::<f64>() + 4 * size_of::<Vector6<f64>>();
        let oom =
            |_| Error::OutOfMemory { what: "the trajectory", needed: (n as u64).saturating_mul(per_sample as u64) };
        traj.t.try_reserve_exact(n).map_err(oom)?;
        traj.ik_iterations.try_reserve_exact(n).map_err(oom)?;
        for v in [&mut traj.q, &mut traj.qd, &mut traj.qdd, &mut traj.tau] {
            v.try_reserve_exact(n).map_err(oom)?;
        }
        Ok(traj)
    }

    /// [`Error::Overflow`] for the first value of [`Trajectory::first_out_of_bounds`]:
    /// `what` was computed, `cause` names the inputs that made it overflow.
    pub fn check_bounds(&self, what: &'static str, cause: impl FnOnce() -> String) -> Result<()> {
        match self.first_out_of_bounds() {
            None => Ok(()),
            Some(o) => Err(Error::Overflow {
                what,
                sample: o.sample,
                t: self.t.get(o.sample).copied().unwrap_or(f64::NAN),
                detail: o.to_string(),
                cause: cause(),
            }),
        }
    }

    /// The first value that is not finite or lies beyond its bound
    /// ([`MAX_ANGLE`], [`MAX_SPEED`], [`MAX_ACCELERATION`], [`MAX_TORQUE`];
    /// t must be finite), or `None`. Checks the vectors that are present.
    pub fn first_out_of_bounds(&self) -> Option<OutOfBounds> {
        let columns: [(&'static str, &[Vector6<f64>], f64); 4] = [
            ("θ", &self.q, MAX_ANGLE),
            ("θ̇", &self.qd, MAX_SPEED),
            ("θ̈", &self.qdd, MAX_ACCELERATION),
            ("τ", &self.tau, MAX_TORQUE),
        ];
        for k in 0..self.len() {
            if !self.t[k].is_finite() {
                return Some(OutOfBounds { sample: k, quantity: "t", joint: 0, value: self.t[k], bound: f64::MAX });
            }
            for (quantity, x, bound) in columns {
                let Some(v) = x.get(k) else { continue };
                if let Some(i) = v.iter().position(|x| x.is_nan() || x.abs() > bound) {
                    return Some(OutOfBounds { sample: k, quantity, joint: i + 1, value: v[i], bound });
                }
            }
        }
        None
    }
}

/// A sample value that is not finite or beyond its bound: [`Trajectory::first_out_of_bounds`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutOfBounds {
    /// The sample, 0-based.
    pub sample: usize,
    /// "t", "θ", "θ̇", "θ̈" or "τ".
    pub quantity: &'static str,
    /// Joint 1 … 6 (0 for t).
    pub joint: usize,
    /// The value.
    pub value: f64,
    /// Its bound (in magnitude).
    pub bound: f64,
}

impl std::fmt::Display for OutOfBounds {
    /// "θ̇_2 = 1e308 is beyond ±1e6" (units follow the quantity: rad, rad/s, rad/s², N·m).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let unit = match self.quantity {
            "θ" => "rad",
            "θ̇" => "rad/s",
            "θ̈" => "rad/s²",
            "τ" => "N·m",
            _ => "s",
        };
        if self.joint == 0 {
            return write!(f, "{} = {} {unit} is not finite", self.quantity, Number(self.value));
        }
        let what = if self.value.is_finite() { "beyond" } else { "not finite; the bound is" };
        write!(
            f,
            "{}_{} = {} {unit} is {what} ±{} {unit}",
            self.quantity,
            self.joint,
            Number(self.value),
            Number(self.bound)
        )
    }
}

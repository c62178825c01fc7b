//! A trajectory's verdict: [`check_limits`] reports, for every joint and quantity that leaves its
//! limit anywhere, the worst sample: the quantity is within its limit when
//! |x| ≤ limit (angles: min ≤ θ ≤ max), so touching a limit is no violation;
//! a NaN sample exceeds every limit.

use std::fmt;

use crate::jobs::limits::{Limits, Quantity};
use crate::math::consts::NJ;
use crate::timing::trajectory::Trajectory;

/// One exceeded limit: the worst sample of one joint and quantity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Violation {
    /// Joint 1 … 6.
    pub joint: usize,
    /// What is exceeded.
    pub quantity: Quantity,
    /// The worst value, signed (SI units).
    pub peak: f64,
    /// The limit it passes, signed like `peak` (for a magnitude limit L: ±L).
    pub limit: f64,
    /// When the worst value occurs (s).
    pub t: f64,
    /// How many samples are beyond the limit.
    pub samples: usize,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (unit, k) = self.quantity.unit();
        write!(
            f,
            "joint {} {}: {:.4} {unit} at t = {} s, limit {:.4} {unit} ({} sample{} beyond)",
            self.joint,
            self.quantity.name(),
            self.peak * k,
            self.t,
            self.limit * k,
            self.samples,
            if self.samples == 1 { "" } else { "s" }
        )
    }
}

/// Worst sample beyond a bound: `beyond(x)` is how far x lies past it (> 0 = violated).
fn worst(
    traj: &Trajectory,
    x: &[nalgebra::Vector6<f64>],
    i: usize,
    beyond: impl Fn(f64) -> f64,
) -> Option<(usize, usize)> {
    let mut found: Option<(usize, f64)> = None;
    let mut samples = 0;
    for (k, v) in x.iter().enumerate().take(traj.len()) {
        // A NaN is beyond every limit: it must never hide a violation.
        let b = if v[i].is_nan() { f64::INFINITY } else { beyond(v[i]) };
        if b > 0.0 {
            samples += 1;
            if found.is_none_or(|(_, w)| b > w) {
                found = Some((k, b));
            }
        }
    }
    found.map(|(k, _)| (k, samples))
}

/// Every exceeded limit of `traj`, by joint then [`Quantity`] order. Rates,
/// accelerations or torques the trajectory lacks (empty vectors) are not checked.
pub fn check_limits(limits: &Limits, traj: &Trajectory) -> Vec<Violation> {
    let mut out = Vec::new();
    for i in 0..NJ {
        let mut push = |quantity, x: &[nalgebra::Vector6<f64>], limit: f64, beyond: &dyn Fn(f64) -> f64| {
            if let Some((k, samples)) = worst(traj, x, i, beyond) {
                let peak = x[k][i];
                let limit = if quantity == Quantity::Angle { limit } else { limit.copysign(peak) };
                out.push(Violation { joint: i + 1, quantity, peak, limit, t: traj.t[k], samples });
            }
        };
        if let Some(lo) = limits.q_min[i] {
            push(Quantity::Angle, &traj.q, lo, &|x| lo - x);
        }
        if let Some(hi) = limits.q_max[i] {
            push(Quantity::Angle, &traj.q, hi, &|x| x - hi);
        }
        for (quantity, x) in
            [(Quantity::Speed, &traj.qd), (Quantity::Acceleration, &traj.qdd), (Quantity::Torque, &traj.tau)]
        {
            if let Some(l) = limits.of(quantity)[i] {
                push(quantity, x, l, &|x| x.abs() - l);
            }
        }
    }
    out
}

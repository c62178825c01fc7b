//! `m16ib lift --time min`: the shortest duration T of the report's profile
//! s(t) = t/T − sin(2πt/T)/(2π) along the line such that every limit in force
//! holds at every sample (joint speed, acceleration, torque; with drives the
//! motors' peak and RMS torque and speed).
//!
//! The path's geometry does not depend on T: θ(s) is the same, θ̇ scales as
//! 1/T and θ̈ (and τ − g) as 1/T². So a limit that holds at some T holds at
//! every longer one, and T is found by bisection between a T that fails and
//! one that holds, to [`TOLERANCE`] relative, with the sample count fixed (dt =
//! T/count). The joint range does not depend on T: a path that leaves it has
//! no feasible duration.

use crate::jobs::lift::{lift, LiftSpec};
use crate::jobs::limits::{Limit, Limits, Quantity};
use crate::jobs::summary::Summary;
use crate::math::error::{Error, Result};
use crate::model::drives::Drives;
use crate::model::robot::Robot;
use crate::timing::trajectory::Trajectory;

/// Relative width of the final bracket of T.
pub const TOLERANCE: f64 = 1e-7;

/// The limit that stops a shorter motion: the worst excess just below the shortest T.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Binding {
    /// Which limit (`joint 2 torque`, `motor 2 peak torque`, …).
    pub limit: Limit,
    /// When, as a time of the shortest motion (s; NaN for the RMS torque, a figure of the whole cycle).
    pub t: f64,
}

/// The shortest lift.
#[derive(Clone, Debug, PartialEq)]
pub struct Shortest {
    /// T (s).
    pub duration: f64,
    /// The lift at T, sampled at T/`samples`.
    pub traj: Trajectory,
    /// What binds.
    pub binding: Binding,
}

/// The worst excess of `s` relative to its limit, as a [`Binding`] (times scaled by `scale`).
fn worst(s: &Summary, scale: f64) -> Option<Binding> {
    let mut best: Option<(f64, Binding)> = None;
    let mut consider = |excess: f64, b: Binding| {
        if best.as_ref().is_none_or(|(e, _)| excess > *e) {
            best = Some((excess, b));
        }
    };
    for v in &s.exceeded {
        let excess = (v.peak.abs() - v.limit.abs()).abs() / v.limit.abs().max(1e-300);
        consider(excess, Binding { limit: Limit::Joint(v.joint, v.quantity), t: v.t * scale });
    }
    if let Some(m) = &s.motors {
        for e in &m.exceeded {
            let t = e.t.map_or(f64::NAN, |t| t * scale);
            consider((e.value - e.limit) / e.limit, Binding { limit: Limit::Motor(e.joint, e.quantity), t });
        }
    }
    best.map(|(_, b)| b)
}

/// The shortest T of the lift `spec` (its duration the first guess) with
/// `samples` intervals, under `limits` and `drives` (with `dwell` seconds at the
/// end for the RMS torque). Fails when no duration helps (the path leaves the
/// joint range, or a limit fails at rest) and when no limit binds at all.
pub fn shortest_lift(
    robot: &Robot,
    spec: &LiftSpec,
    limits: &Limits,
    drives: Option<&Drives>,
    dwell: f64,
    samples: usize,
) -> Result<Shortest> {
    if samples == 0 {
        return Err(Error::invalid("dt", 0, "gives no samples"));
    }
    let run = |t: f64| -> Result<(Trajectory, Summary)> {
        let mut s = *spec;
        s.path.duration = t;
        s.path.dt = t / samples as f64;
        Summary::judge(robot, limits, lift(robot, &s)?, drives, dwell)
    };
    let t0 = if spec.path.duration.is_finite() && spec.path.duration > 0.0 { spec.path.duration } else { 10.0 };
    // A duration that holds: double until every limit holds.
    let mut hi = t0;
    let mut at_hi = run(hi)?;
    let mut doublings = 0;
    while !at_hi.1.within_limits() {
        if let Some(v) = at_hi.1.exceeded.iter().find(|v| v.quantity == Quantity::Angle) {
            return Err(Error::invalid(
                "time",
                "min",
                format!("no duration helps: the path leaves the range of joint {} ({v})", v.joint),
            ));
        }
        doublings += 1;
        if doublings > 40 || hi * 2.0 > crate::math::consts::MAX_DURATION {
            let b = worst(&at_hi.1, 1.0).map(|b| b.limit.to_string()).unwrap_or_default();
            return Err(Error::invalid(
                "time",
                "min",
                format!("no duration up to {hi:.3e} s meets the limits ({b} still exceeded: a limit below what holding the arm needs?)"),
            ));
        }
        hi *= 2.0;
        at_hi = run(hi)?;
    }
    // A duration that fails: halve until some limit is exceeded.
    let mut lo = hi / 2.0;
    let mut at_lo = run(lo)?;
    let mut halvings = 0;
    while at_lo.1.within_limits() {
        halvings += 1;
        if halvings > 40 {
            return Err(Error::invalid(
                "time",
                "min",
                format!("no limit binds down to T = {lo:.3e} s: give speed, acceleration or torque limits (--limits, --drives)"),
            ));
        }
        (hi, at_hi) = (lo, at_lo);
        lo /= 2.0;
        at_lo = match run(lo) {
            Ok(at) => at,
            // The lift itself refuses so short a time (its path-speed bound): no limit bound before.
            Err(e) => {
                return Err(Error::invalid(
                    "time",
                    "min",
                    format!("no limit binds down to T = {hi:.3e} s ({e}): give speed, acceleration or torque limits (--limits, --drives)"),
                ))
            }
        };
    }
    while (hi - lo) > TOLERANCE * hi {
        let mid = 0.5 * (lo + hi);
        let at = run(mid)?;
        if at.1.within_limits() {
            (hi, at_hi) = (mid, at);
        } else {
            (lo, at_lo) = (mid, at);
        }
    }
    // The motion just below T exceeds some limit (the bisection keeps it so): the worst binds.
    let binding = worst(&at_lo.1, hi / lo)
        .ok_or_else(|| Error::invalid("time", "min", "no limit binds just below the shortest duration"))?;
    Ok(Shortest { duration: hi, traj: at_hi.0, binding })
}

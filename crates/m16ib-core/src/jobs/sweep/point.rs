//! One grid point: `m16ib lift` for it alone (or the shortest lift), judged, condensed
//! into its figures and which limit binds.

use crate::jobs::lift::lift;
use crate::jobs::limits::{Limit, Limits, MotorQuantity, Quantity};
use crate::jobs::min_time::shortest_lift;
use crate::jobs::summary::{square_integral, Summary};
use crate::jobs::sweep::SweepSpec;
use crate::math::consts::NJ;
use crate::math::error::Error;
use crate::model::robot::Robot;
use crate::timing::trajectory::Trajectory;

/// rpm per rad/s.
const RPM: f64 = 60.0 / std::f64::consts::TAU;

/// The figures of one grid point (see the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Payload (kg).
    pub mass: f64,
    /// Height (m).
    pub height: f64,
    /// Duration of the row's lift (s); NaN when there is none.
    pub time: f64,
    /// The lift exists and exceeds no limit.
    pub feasible: bool,
    /// The first exceeded or the tightest limit (`joint 2 torque`); empty when none is checked.
    pub binding: String,
    /// The lift's figures, `None` when it failed.
    pub figures: Option<Figures>,
    /// With `--time min`: the shortest duration (s), NaN when there is none.
    pub min_time: f64,
    /// Why the point is not feasible; empty when it is.
    pub reason: String,
}

/// The figures of a lift that exists.
#[derive(Clone, Debug, PartialEq)]
pub struct Figures {
    /// Peak |τ_i| (N·m).
    pub peak_tau: [f64; NJ],
    /// RMS τ_i over the motion (N·m).
    pub rms_tau: [f64; NJ],
    /// 100 · peak |θ̇_i| / limit (%; NaN without a limit).
    pub speed_use: [f64; NJ],
    /// The smallest range margin (°).
    pub range_margin_deg: f64,
    /// With drives: per motor the peak |τ_m| (N·m), the RMS τ_m over the cycle (N·m) and the
    /// peak speed (rpm).
    pub motors: Option<[[f64; NJ]; 3]>,
    /// With reducer data: the shortest reducer life (h) and its joint (1 … 6); `None` when no
    /// joint has a finite life (none moves, or no joint has the four life figures).
    pub min_reducer_life: Option<(f64, usize)>,
}

impl Point {
    fn failed(mass: f64, height: f64, time: f64, e: &Error) -> Point {
        Point {
            mass,
            height,
            time,
            feasible: false,
            binding: String::new(),
            figures: None,
            min_time: f64::NAN,
            reason: e.to_string(),
        }
    }
}

/// The row of one grid point: `m16ib lift` for it alone.
pub(super) fn evaluate(robot: &Robot, spec: &SweepSpec, mass: f64, height: f64, time: Option<f64>) -> Point {
    let mut lift_spec = spec.lift;
    lift_spec.path.height = height;
    let (limits, drives) = (&spec.limits, spec.drives.as_ref());
    match time {
        Some(t) => {
            lift_spec.path.duration = t;
            let judged =
                lift(robot, &lift_spec).and_then(|traj| Summary::judge(robot, limits, traj, drives, spec.dwell));
            match judged {
                Ok((traj, summary)) => {
                    let (binding, reason) = match first_exceeded(&summary) {
                        Some(e) => e,
                        None => (tightest(limits, &traj, &summary), String::new()),
                    };
                    Point {
                        mass,
                        height,
                        time: t,
                        feasible: reason.is_empty(),
                        binding,
                        figures: Some(figures(&traj, &summary)),
                        min_time: f64::NAN,
                        reason,
                    }
                }
                Err(e) => Point::failed(mass, height, t, &e),
            }
        }
        None => {
            let samples = lift_spec.path.len() - 1;
            let shortest = shortest_lift(robot, &lift_spec, limits, drives, spec.dwell, samples)
                .and_then(|s| Ok((Summary::judge(robot, limits, s.traj, drives, spec.dwell)?, s.duration, s.binding)));
            match shortest {
                Ok(((traj, summary), duration, binding)) => Point {
                    mass,
                    height,
                    time: duration,
                    feasible: true,
                    binding: binding.limit.to_string(),
                    figures: Some(figures(&traj, &summary)),
                    min_time: duration,
                    reason: String::new(),
                },
                Err(e) => Point::failed(mass, height, f64::NAN, &e),
            }
        }
    }
}

/// The figures of a judged lift.
fn figures(traj: &Trajectory, s: &Summary) -> Figures {
    let duration = s.duration;
    let rms_tau = std::array::from_fn(|i| {
        let tau = |k: usize| traj.tau[k][i];
        // As the motors' RMS.
        if duration > 0.0 {
            (square_integral(&traj.t, tau) / duration).sqrt()
        } else {
            tau(0).abs()
        }
    });
    let speed_use =
        s.joints.map(|j| if j.speed_limit.is_finite() { 100.0 * j.speed.value / j.speed_limit } else { f64::NAN });
    let margin = s.joints.iter().map(|j| j.range_margin.value).fold(f64::INFINITY, f64::min);
    Figures {
        peak_tau: s.joints.map(|j| j.torque.value),
        rms_tau,
        speed_use,
        range_margin_deg: if margin.is_finite() { margin.to_degrees() } else { f64::NAN },
        motors: s.motors.as_ref().map(|m| {
            [m.joints.map(|j| j.torque.value), m.joints.map(|j| j.rms_cycle), m.joints.map(|j| j.speed.value * RPM)]
        }),
        min_reducer_life: s.reducers.as_ref().and_then(|r| {
            r.joints
                .iter()
                .enumerate()
                .filter_map(|(i, j)| j.life_h.map(|l| (l, i + 1)))
                .min_by(|a, b| a.0.total_cmp(&b.0))
        }),
    }
}

/// The first exceeded limit's name and description: joint limits by joint, then the motors',
/// then the reducers'.
fn first_exceeded(s: &Summary) -> Option<(String, String)> {
    if let Some(v) = s.exceeded.first() {
        return Some((Limit::Joint(v.joint, v.quantity).to_string(), format!("exceeded: {v}")));
    }
    if let Some(m) = s.motors.as_ref().and_then(|m| m.exceeded.first()) {
        return Some((Limit::Motor(m.joint, m.quantity).to_string(), format!("exceeded: {m}")));
    }
    let r = s.reducers.as_ref()?.exceeded.first()?;
    Some((Limit::Reducer(r.joint, r.check.quantity).to_string(), format!("exceeded: {r}")))
}

/// The limit used most (peak / limit) among the speed, acceleration and torque limits, the
/// motors' and the reducers'; the first of equals, in joint then quantity order. Empty when
/// none is checked.
fn tightest(limits: &Limits, traj: &Trajectory, s: &Summary) -> String {
    let mut best: Option<(f64, String)> = None;
    let mut consider = |used: f64, name: &dyn Fn() -> String| {
        if best.as_ref().is_none_or(|(u, _)| used > *u) {
            best = Some((used, name()));
        }
    };
    for i in 0..NJ {
        let peak_qdd = traj.qdd.iter().map(|x| x[i].abs()).fold(0.0, f64::max);
        let peaks = [s.joints[i].speed.value, peak_qdd, s.joints[i].torque.value];
        for (q, peak) in [Quantity::Speed, Quantity::Acceleration, Quantity::Torque].into_iter().zip(peaks) {
            if let Some(l) = limits.of(q)[i] {
                consider(peak / l, &|| Limit::Joint(i + 1, q).to_string());
            }
        }
    }
    if let Some(m) = &s.motors {
        for (i, j) in m.joints.iter().enumerate() {
            let what = [MotorQuantity::RmsTorque, MotorQuantity::PeakTorque, MotorQuantity::Speed];
            for (u, q) in j.utilisation().into_iter().zip(what) {
                if let Some(u) = u {
                    consider(u, &|| Limit::Motor(i + 1, q).to_string());
                }
            }
        }
    }
    if let Some(r) = &s.reducers {
        for (i, j) in r.joints.iter().enumerate() {
            for c in j.checks.iter().flatten() {
                consider(c.utilisation(), &|| Limit::Reducer(i + 1, c.quantity).to_string());
            }
        }
    }
    best.map(|(_, name)| name).unwrap_or_default()
}

//! How long each joint's reducer lasts under a motion, and how close it runs to
//! its limits: the reducer makers' own formulas, on the joint (output) side. Per
//! joint i, over the samples k of the motion (τ_k the joint torque, n_k = |θ̇_k|
//! the output speed, integrals by the trapezoid rule as the RMS figures of
//! [`crate::jobs::summary`]; a speed at or below standstill,
//! N·|θ̇| ≤ [`STANDSTILL_RAD_S`], counts as 0, as for the Coulomb friction):
//!
//! **RV (cycloidal) reducers** — Nabtesco, *Precision reduction gear RV, RV-N
//! series*, "Life calculation" (also the RV-E and RV-C catalogues): with p = 10/3,
//!
//! ```text
//! T_m = ( ∫ n·|τ|^p dt / ∫ n dt )^(1/p)          average load torque
//! N_m = ∫ n dt / T                                average output speed over the motion (T its duration)
//! L_h = K · (N_0 / N_m) · (T_0 / T_m)^(10/3)      rated life, hours of motion
//! ```
//!
//! with K (h), N_0 (rpm, output) and T_0 (N·m) from the catalogue (RV-N: K = 6000 h,
//! N_0 = 15 rpm). A cycle of the motion and `dwell` s at rest wears the reducer only
//! while it moves: of each hour of operation, T/(T + dwell) count.
//!
//! **Strain-wave reducers** — Harmonic Drive, *CSF/CSG cup type* catalogue and the
//! *engineering data* of its component sets, "Life of the wave generator (bearing)":
//! the rated lifetime L_n at the rated input speed n_N = 2 000 rpm and the rated
//! torque T_N (L10: 7 000 h for CSF, 10 000 h for CSG; L50: 35 000 h and 50 000 h),
//! with p = 3 and the pause included in the average speed,
//!
//! ```text
//! T_av = ( ∫ n·|τ|³ dt / ∫ n dt )^(1/3)           average output torque
//! n_av = ∫ n dt / (T + dwell)                     average output speed, the pause included
//! n_in = N · n_av                                 average input speed (N the gear ratio)
//! L    = L_n · (n_N / n_in) · (T_N / T_av)³       life, hours of operation
//! ```
//!
//! The drive's gear ratio N (motor turns per joint turn) is taken as the reducer's.
//!
//! **Checks** ([`ReducerQuantity`]), each a use = value / limit, *exceeded* above 1:
//! the peak |τ| against the allowed start/stop (repeated peak) torque and against the
//! momentary (emergency-stop) torque (a stop brakes at least as hard as the plan);
//! the average torque (T_m or T_av) against the allowed average; the peak and the
//! average input speed, N·|θ̇| and N·N_m (RV) or n_in (strain wave), against the
//! allowed maximum and average input speeds.
//!
//! A joint that does not move (∫ n dt = 0) or carries no load (T_m ≤ [`NO_LOAD_NM`],
//! rounding noise) has no finite life: `life_h` is `None` with the reason, never an infinity or a division
//! by zero.

use crate::dynamics::motor::STANDSTILL_RAD_S;
use crate::math::consts::NJ;
use crate::model::drives::{Drives, Reducer, ReducerKind};

/// An average torque at or below this (N·m) is no load: rounding noise of a joint that
/// carries nothing (the report's joint 6 under a point payload, ~1e-18 N·m).
pub const NO_LOAD_NM: f64 = 1e-9;

/// What a reducer check compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ReducerQuantity {
    /// The motion's peak |τ| against the allowed start/stop (repeated peak) torque.
    PeakTorque,
    /// The motion's peak |τ| against the momentary (emergency-stop) torque.
    MomentaryTorque,
    /// The average torque (T_m, T_av) against the allowed average torque.
    AverageTorque,
    /// The peak input speed N·|θ̇| against the allowed maximum input speed.
    PeakInputSpeed,
    /// The average input speed against the allowed average input speed.
    AverageInputSpeed,
}

impl ReducerQuantity {
    /// Every check, in report order.
    pub const ALL: [ReducerQuantity; 5] = [
        ReducerQuantity::PeakTorque,
        ReducerQuantity::MomentaryTorque,
        ReducerQuantity::AverageTorque,
        ReducerQuantity::PeakInputSpeed,
        ReducerQuantity::AverageInputSpeed,
    ];

    /// Its name in files (`reducer_peak_torque`, …).
    pub fn name(self) -> &'static str {
        match self {
            ReducerQuantity::PeakTorque => "reducer_peak_torque",
            ReducerQuantity::MomentaryTorque => "reducer_momentary_torque",
            ReducerQuantity::AverageTorque => "reducer_average_torque",
            ReducerQuantity::PeakInputSpeed => "reducer_peak_input_speed",
            ReducerQuantity::AverageInputSpeed => "reducer_average_input_speed",
        }
    }

    /// Its words in messages and figures: `peak torque`, `average input speed`, …
    pub fn words(self) -> &'static str {
        match self {
            ReducerQuantity::PeakTorque => "peak torque",
            ReducerQuantity::MomentaryTorque => "momentary torque",
            ReducerQuantity::AverageTorque => "average torque",
            ReducerQuantity::PeakInputSpeed => "peak input speed",
            ReducerQuantity::AverageInputSpeed => "average input speed",
        }
    }

    /// Whether it is a speed (rad/s) rather than a torque (N·m).
    pub fn is_speed(self) -> bool {
        matches!(self, ReducerQuantity::PeakInputSpeed | ReducerQuantity::AverageInputSpeed)
    }
}

/// One check: the motion's figure and the reducer's limit (N·m or rad/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReducerCheck {
    /// What is compared.
    pub quantity: ReducerQuantity,
    /// The motion's figure.
    pub value: f64,
    /// The reducer's allowed figure.
    pub limit: f64,
}

impl ReducerCheck {
    /// value / limit.
    pub fn utilisation(&self) -> f64 {
        self.value / self.limit
    }
}

/// One joint's reducer over a motion (torques N·m, speeds rad/s, see the module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReducerLoad {
    /// RV or strain wave (`None`: not given, so no average and no life).
    pub kind: Option<ReducerKind>,
    /// T_m (RV) or T_av (strain wave); `None` without a kind or when the joint does not move.
    pub mean_torque: Option<f64>,
    /// N_m (RV, over the motion) or n_av (strain wave, the pause included); `None` without a kind.
    pub mean_output_speed: Option<f64>,
    /// N times the mean output speed.
    pub mean_input_speed: Option<f64>,
    /// The peak |τ| over the motion.
    pub peak_torque: f64,
    /// The peak input speed N·|θ̇|.
    pub peak_input_speed: f64,
    /// The rated life (hours of operation of the duty cycle), `None` with [`ReducerLoad::life_reason`].
    pub life_h: Option<f64>,
    /// Why there is no life figure.
    pub life_reason: Option<&'static str>,
    /// The share of each hour of operation the life counts: T/(T + dwell) for RV, 1 for strain wave.
    pub counted_share: f64,
    /// The checks whose limits are given, in [`ReducerQuantity::ALL`] order.
    pub checks: [Option<ReducerCheck>; 5],
}

/// ∫ f dt over the samples t_k by the trapezoid rule.
fn integral(t: &[f64], f: impl Fn(usize) -> f64) -> f64 {
    (1..t.len()).map(|k| 0.5 * (t[k] - t[k - 1]) * (f(k) + f(k - 1))).sum()
}

/// The reducer figures of joint `i` behind `drives` over the samples `t` (s) of its
/// speeds `qd` (rad/s) and torques `tau` (N·m), followed by `dwell` s at rest.
pub fn reducer_load(drives: &Drives, i: usize, t: &[f64], qd: &[f64], tau: &[f64], dwell: f64) -> ReducerLoad {
    let r: &Reducer = &drives.reducer[i];
    let ratio = drives.gear_ratio[i];
    let n = |k: usize| if ratio * qd[k].abs() <= STANDSTILL_RAD_S { 0.0 } else { qd[k].abs() };
    let duration = t.last().copied().unwrap_or(0.0) - t.first().copied().unwrap_or(0.0);
    let peak_torque = tau.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let peak_input_speed = ratio * (0..qd.len()).map(n).fold(0.0f64, f64::max);
    let travel = integral(t, n);
    let mut load = ReducerLoad {
        kind: r.kind,
        mean_torque: None,
        mean_output_speed: None,
        mean_input_speed: None,
        peak_torque,
        peak_input_speed,
        life_h: None,
        life_reason: None,
        counted_share: 1.0,
        checks: [None; 5],
    };
    if let Some(kind) = r.kind {
        let p = match kind {
            ReducerKind::Rv => 10.0 / 3.0,
            ReducerKind::Harmonic => 3.0,
        };
        let speed = match kind {
            ReducerKind::Rv if duration > 0.0 => travel / duration,
            ReducerKind::Harmonic if duration + dwell > 0.0 => travel / (duration + dwell),
            _ => 0.0,
        };
        load.mean_output_speed = Some(speed);
        load.mean_input_speed = Some(ratio * speed);
        if travel > 0.0 {
            // |τ| scaled by its peak before the power: no overflow for torques up to f64's range.
            let scale = peak_torque.max(f64::MIN_POSITIVE);
            let weighted = integral(t, |k| n(k) * (tau[k].abs() / scale).powf(p));
            load.mean_torque = Some(scale * (weighted / travel).powf(1.0 / p));
        }
        load.counted_share = match kind {
            ReducerKind::Rv if duration + dwell > 0.0 => duration / (duration + dwell),
            _ => 1.0,
        };
    }
    (load.life_h, load.life_reason) = match (r.life_data(), load.mean_torque) {
        (None, _) => (None, Some("no life data (reducer_type, rated torque, rated speed and rated life)")),
        (Some(_), None) => (None, Some("the joint does not move")),
        (Some(_), Some(tm)) if tm <= NO_LOAD_NM => (None, Some("the joint carries no load while it moves")),
        (Some((kind, rated_torque, rated_speed, rated_life)), Some(tm)) => {
            let life = match kind {
                ReducerKind::Rv => {
                    rated_life
                        * (rated_speed / load.mean_output_speed.unwrap_or(0.0))
                        * (rated_torque / tm).powf(10.0 / 3.0)
                }
                ReducerKind::Harmonic => {
                    rated_life * (rated_speed / load.mean_input_speed.unwrap_or(0.0)) * (rated_torque / tm).powi(3)
                }
            };
            if life.is_finite() {
                (Some(life), None)
            } else {
                (None, Some("the load is too small for a finite life"))
            }
        }
    };
    let value = |q: ReducerQuantity| match q {
        ReducerQuantity::PeakTorque | ReducerQuantity::MomentaryTorque => Some(peak_torque),
        ReducerQuantity::AverageTorque => load.mean_torque,
        ReducerQuantity::PeakInputSpeed => Some(peak_input_speed),
        ReducerQuantity::AverageInputSpeed => load.mean_input_speed,
    };
    let limit = |q: ReducerQuantity| match q {
        ReducerQuantity::PeakTorque => r.peak_torque,
        ReducerQuantity::MomentaryTorque => r.momentary_torque,
        ReducerQuantity::AverageTorque => r.average_torque,
        ReducerQuantity::PeakInputSpeed => r.max_input_speed,
        ReducerQuantity::AverageInputSpeed => r.average_input_speed,
    };
    for (slot, q) in load.checks.iter_mut().zip(ReducerQuantity::ALL) {
        *slot = value(q).zip(limit(q)).map(|(value, limit)| ReducerCheck { quantity: q, value, limit });
    }
    load
}

/// [`reducer_load`] of every joint, from a trajectory's columns.
pub fn reducer_loads(
    drives: &Drives,
    t: &[f64],
    qd: &[nalgebra::Vector6<f64>],
    tau: &[nalgebra::Vector6<f64>],
    dwell: f64,
) -> [ReducerLoad; NJ] {
    std::array::from_fn(|i| {
        let (s, f): (Vec<f64>, Vec<f64>) = qd.iter().zip(tau).map(|(v, x)| (v[i], x[i])).unzip();
        reducer_load(drives, i, t, &s, &f, dwell)
    })
}

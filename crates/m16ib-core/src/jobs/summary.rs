//! What a user reads at a glance: per joint the peak |τ| and when, the peak
//! |θ̇| against the joint's speed limit, the smallest margin to the joint
//! range along the trajectory, and every exceeded limit. A missing limit
//! counts as infinite.
//!
//! With drives ([`Motors`]), per motor: the peak |τ_m| and when, the RMS τ_m
//! over the motion and over a duty cycle (the motion, then `dwell` seconds
//! holding the final pose), the peak speed, each against the motor's rated
//! torque (RMS), peak torque and top speed. RMS values integrate τ_m² by the
//! trapezoid rule over the samples; the holding torque is computed at the
//! final pose at rest (θ̇ = θ̈ = 0: the gravity torques g(θ_N) through the
//! gearbox, [`crate::dynamics::motor`]), not taken from the last sample.
//!
//! With reducer figures in the drives ([`Reducers`]), per reducer: its average
//! load, speeds, rated life (in hours, and in years of a service pattern) and its
//! checks ([`crate::dynamics::reducer`]), every check beyond its limit, and every
//! life below the target.

use std::fmt;

use nalgebra::Vector6;

use crate::dynamics::motor::motor_torques;
use crate::dynamics::reducer::{reducer_loads, ReducerCheck, ReducerLoad};
use crate::jobs::limits::{check_limits, Limits, MotorQuantity, Violation};
use crate::math::consts::NJ;
use crate::math::error::{Error, Result};
use crate::model::drives::Drives;
use crate::model::robot::Robot;
use crate::timing::trajectory::Trajectory;

/// A peak value and the time it occurs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Peak {
    /// The value (absolute for magnitudes).
    pub value: f64,
    /// When (s).
    pub t: f64,
}

/// Per-joint figures of a trajectory.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointSummary {
    /// Largest |τ_i| (N·m).
    pub torque: Peak,
    /// Largest |θ̇_i| (rad/s).
    pub speed: Peak,
    /// The joint's speed limit (rad/s; ∞ when there is none).
    pub speed_limit: f64,
    /// Smallest distance to either end of the joint range (rad); negative when outside.
    pub range_margin: Peak,
}

/// Per-joint figures of a whole trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Number of samples.
    pub points: usize,
    /// Duration (s).
    pub duration: f64,
    /// Sample period (s).
    pub dt: f64,
    /// Joints 1…6.
    pub joints: [JointSummary; NJ],
    /// Every exceeded joint limit ([`check_limits`]).
    pub exceeded: Vec<Violation>,
    /// The most IK iterations any sample took (`None` for a trajectory not made by IK).
    pub ik_iterations: Option<usize>,
    /// The motor figures, with drives ([`Summary::with_motors`]).
    pub motors: Option<Motors>,
    /// The reducer figures, with drives that have reducer data.
    pub reducers: Option<Reducers>,
    /// The measured torques beside the computed ones, for a recorded motion
    /// ([`Summary::with_measured`]).
    pub measured: Option<MeasuredTorque>,
}

/// Measured joint torques (a recorded `effort`) against the computed τ, per joint (N·m).
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredTorque {
    /// Largest |τ_measured|.
    pub peak_measured: [f64; NJ],
    /// RMS of the residual τ_measured − τ.
    pub rms_residual: [f64; NJ],
    /// Mean of the residual (a bias: friction, a payload off the model).
    pub mean_residual: [f64; NJ],
    /// Largest |τ_measured − τ| and its time (s).
    pub max_residual: [(f64, f64); NJ],
}

impl MeasuredTorque {
    /// The figures of `measured` (one per sample of `traj`) against `traj.tau`.
    pub fn of(traj: &Trajectory, measured: &[Vector6<f64>]) -> Result<MeasuredTorque> {
        let n = traj.len();
        if measured.len() != n || traj.tau.len() != n || n == 0 {
            return Err(Error::invalid(
                "measured torque",
                format!("{} samples", measured.len()),
                format!("needs one per sample of the trajectory ({n}) and its torques"),
            ));
        }
        let mut m = MeasuredTorque {
            peak_measured: [0.0; NJ],
            rms_residual: [0.0; NJ],
            mean_residual: [0.0; NJ],
            max_residual: [(0.0, traj.t[0]); NJ],
        };
        for ((meas, tau), &t) in measured.iter().zip(&traj.tau).zip(&traj.t) {
            for i in 0..NJ {
                let r = meas[i] - tau[i];
                m.peak_measured[i] = m.peak_measured[i].max(meas[i].abs());
                m.rms_residual[i] += r * r / n as f64;
                m.mean_residual[i] += r / n as f64;
                if r.abs() > m.max_residual[i].0 {
                    m.max_residual[i] = (r.abs(), t);
                }
            }
        }
        m.rms_residual = m.rms_residual.map(f64::sqrt);
        Ok(m)
    }
}

/// How the cell runs: the cycle repeats back to back for so many hours a day, days a year.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Service {
    /// Hours of operation per day, in [0.1, 24].
    pub hours_per_day: f64,
    /// Days of operation per year, in [1, 366].
    pub days_per_year: f64,
}

impl Service {
    /// The pattern, checked: hours in [0.1, 24], days in [1, 366]; the error names `--service`.
    pub fn new(hours_per_day: f64, days_per_year: f64) -> Result<Service> {
        if !(0.1..=24.0).contains(&hours_per_day) {
            return Err(Error::invalid("service", hours_per_day, "hours per day must lie in [0.1, 24]"));
        }
        if !(1.0..=366.0).contains(&days_per_year) {
            return Err(Error::invalid("service", days_per_year, "days per year must lie in [1, 366]"));
        }
        Ok(Service { hours_per_day, days_per_year })
    }
}

/// The default life target (h): 20 000 hours, a common design life of an arm's reducers.
pub const DEFAULT_LIFE_TARGET_H: f64 = 20_000.0;

/// A reducer check beyond its limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReducerExceeded {
    /// Joint 1 … 6.
    pub joint: usize,
    /// The check (value above limit).
    pub check: ReducerCheck,
}

impl fmt::Display for ReducerExceeded {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let c = &self.check;
        let (unit, k) = if c.quantity.is_speed() { ("rpm", 60.0 / std::f64::consts::TAU) } else { ("N·m", 1.0) };
        write!(
            f,
            "reducer {} {}: {:.4} {unit}, limit {:.4} {unit}",
            self.joint,
            c.quantity.words(),
            c.value * k,
            c.limit * k
        )
    }
}

/// The reducer figures of a trajectory (see the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct Reducers {
    /// The pause after each motion (s).
    pub dwell: f64,
    /// How the cell runs, for the lives in years.
    pub service: Option<Service>,
    /// The life below which a reducer is reported (h).
    pub life_target_h: f64,
    /// Reducers 1…6.
    pub joints: [ReducerLoad; NJ],
    /// Every check beyond its limit, by joint then check.
    pub exceeded: Vec<ReducerExceeded>,
}

impl Reducers {
    /// The figures of `traj` (θ̇ and τ) for `drives`' reducers, the motion then `dwell` s at
    /// rest; `None` when no joint has reducer figures.
    pub fn new(drives: &Drives, traj: &Trajectory, dwell: f64) -> Option<Reducers> {
        if !drives.reducer.iter().any(|r| r.is_given()) {
            return None;
        }
        let joints = reducer_loads(drives, &traj.t, &traj.qd, &traj.tau, dwell);
        let exceeded = joints
            .iter()
            .enumerate()
            .flat_map(|(i, j)| {
                j.checks
                    .iter()
                    .flatten()
                    .filter(|c| c.value > c.limit)
                    .map(move |&check| ReducerExceeded { joint: i + 1, check })
            })
            .collect();
        Some(Reducers { dwell, service: None, life_target_h: DEFAULT_LIFE_TARGET_H, joints, exceeded })
    }

    /// Joint `i`'s (0-based) life in years of [`Reducers::service`]: the life in hours over
    /// the hours a year of the share of operation the life counts.
    pub fn life_years(&self, i: usize) -> Option<f64> {
        let (s, j) = (self.service?, &self.joints[i]);
        Some(j.life_h? / (s.hours_per_day * s.days_per_year * j.counted_share))
    }

    /// The joints (1 … 6) whose life is below [`Reducers::life_target_h`], with that life.
    pub fn short_lives(&self) -> Vec<(usize, f64)> {
        self.joints
            .iter()
            .enumerate()
            .filter_map(|(i, j)| j.life_h.filter(|&l| l < self.life_target_h).map(|l| (i + 1, l)))
            .collect()
    }
}

/// A motor figure beyond its limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorExceeded {
    /// Joint 1 … 6.
    pub joint: usize,
    /// What is exceeded.
    pub quantity: MotorQuantity,
    /// The figure (N·m or rad/s, magnitude).
    pub value: f64,
    /// Its limit (N·m or rad/s).
    pub limit: f64,
    /// When (s; `None` for the RMS torque, a figure of the whole cycle).
    pub t: Option<f64>,
}

impl fmt::Display for MotorExceeded {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (what, unit, k) = match self.quantity {
            MotorQuantity::PeakTorque => ("peak torque", "N·m", 1.0),
            MotorQuantity::RmsTorque => ("RMS torque", "N·m", 1.0),
            MotorQuantity::Speed => ("speed", "rpm", 60.0 / std::f64::consts::TAU),
        };
        write!(f, "motor {} {what}: {:.4} {unit}", self.joint, self.value * k)?;
        if let Some(t) = self.t {
            write!(f, " at t = {t} s")?;
        }
        write!(f, ", limit {:.4} {unit}", self.limit * k)
    }
}

/// One motor's figures over a trajectory (magnitudes, N·m and rad/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotorSummary {
    /// Peak |τ_m| and when.
    pub torque: Peak,
    /// RMS τ_m over the motion.
    pub rms_motion: f64,
    /// τ_m holding the final pose at rest (signed).
    pub holding: f64,
    /// RMS τ_m over the duty cycle: the motion, then the dwell at the holding torque.
    pub rms_cycle: f64,
    /// Peak |ω_m| and when.
    pub speed: Peak,
    /// The motor's rated torque (N·m), if any.
    pub rated_torque: Option<f64>,
    /// The motor's peak torque (N·m), if any.
    pub peak_torque: Option<f64>,
    /// The motor's top speed (rad/s), if any.
    pub max_speed: Option<f64>,
}

impl MotorSummary {
    /// RMS over the cycle / rated torque, peak |τ_m| / peak torque, peak |ω_m| / top speed
    /// (fractions; `None` where the motor has no such limit).
    pub fn utilisation(&self) -> [Option<f64>; 3] {
        [
            self.rated_torque.map(|l| self.rms_cycle / l),
            self.peak_torque.map(|l| self.torque.value / l),
            self.max_speed.map(|l| self.speed.value / l),
        ]
    }
}

/// The motor figures of a trajectory (see the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct Motors {
    /// The holding time after the motion (s).
    pub dwell: f64,
    /// Motors 1…6.
    pub joints: [MotorSummary; NJ],
    /// Every motor figure beyond its limit, by joint then [`MotorQuantity`] order.
    pub exceeded: Vec<MotorExceeded>,
}

impl Motors {
    /// The figures of `traj` (with θ̇, θ̈, τ and its motor columns,
    /// [`Trajectory::with_motors`]) for `robot` behind `drives`, with `dwell`
    /// seconds (finite, ≥ 0) at the final pose.
    pub fn new(robot: &Robot, drives: &Drives, traj: &Trajectory, dwell: f64) -> Result<Motors> {
        if !(0.0..=crate::math::consts::MAX_DURATION).contains(&dwell) {
            return Err(Error::invalid(
                "dwell",
                dwell,
                format!("must be a time in [0, {:e}] s", crate::math::consts::MAX_DURATION),
            ));
        }
        let n = traj.len();
        if n == 0 || traj.tau_motor.len() != n || traj.speed_motor.len() != n {
            return Err(Error::invalid(
                "drives",
                format!("{} motor torques for {n} samples", traj.tau_motor.len()),
                "the trajectory needs its motor columns (Trajectory::with_motors)",
            ));
        }
        let z = Vector6::zeros();
        let (hold, _) = motor_torques(drives, &z, &z, &robot.gravity_torques(&traj.q[n - 1]));
        let duration = traj.t[n - 1] - traj.t[0];
        let mut exceeded = Vec::new();
        let joints = std::array::from_fn(|i| {
            let tau = |k: usize| traj.tau_motor[k][i];
            let energy = square_integral(&traj.t, tau);
            let rms_motion = if duration > 0.0 { (energy / duration).sqrt() } else { tau(0).abs() };
            let cycle = duration + dwell;
            let rms_cycle =
                if cycle > 0.0 { ((energy + dwell * hold[i] * hold[i]) / cycle).sqrt() } else { rms_motion };
            let m = MotorSummary {
                torque: peak(traj, |k| tau(k).abs(), |a, b| a > b),
                rms_motion,
                holding: hold[i],
                rms_cycle,
                speed: peak(traj, |k| traj.speed_motor[k][i].abs(), |a, b| a > b),
                rated_torque: drives.rated_torque[i],
                peak_torque: drives.peak_torque[i],
                max_speed: drives.max_speed[i],
            };
            let mut check = |quantity, value: f64, limit: Option<f64>, t| {
                if let Some(limit) = limit.filter(|&l| value > l) {
                    exceeded.push(MotorExceeded { joint: i + 1, quantity, value, limit, t });
                }
            };
            check(MotorQuantity::PeakTorque, m.torque.value, m.peak_torque, Some(m.torque.t));
            check(MotorQuantity::RmsTorque, m.rms_cycle, m.rated_torque, None);
            check(MotorQuantity::Speed, m.speed.value, m.max_speed, Some(m.speed.t));
            m
        });
        Ok(Motors { dwell, joints, exceeded })
    }
}

/// ∫ f² dt over the samples t_k (f(k) at t_k) by the trapezoid rule: the RMS of f over the
/// motion is √(∫ f² dt / (t_N − t_0)).
pub fn square_integral(t: &[f64], f: impl Fn(usize) -> f64) -> f64 {
    (1..t.len()).map(|k| 0.5 * (t[k] - t[k - 1]) * (f(k) * f(k) + f(k - 1) * f(k - 1))).sum()
}

fn peak(traj: &Trajectory, f: impl Fn(usize) -> f64, larger: impl Fn(f64, f64) -> bool) -> Peak {
    let mut best = Peak { value: f(0), t: traj.t[0] };
    for k in 1..traj.len() {
        let v = f(k);
        if larger(v, best.value) {
            best = Peak { value: v, t: traj.t[k] };
        }
    }
    best
}

impl Summary {
    /// Summarises `traj` (which must not be empty) against `robot`'s limits.
    pub fn new(robot: &Robot, traj: &Trajectory) -> Summary {
        Self::with_limits(&Limits::from_robot(robot), traj)
    }

    /// Summarises `traj` (which must not be empty) against `limits`.
    pub fn with_limits(limits: &Limits, traj: &Trajectory) -> Summary {
        let inf = f64::INFINITY;
        let joints = std::array::from_fn(|i| {
            let (lo, hi) = (limits.q_min[i].unwrap_or(-inf), limits.q_max[i].unwrap_or(inf));
            JointSummary {
                torque: peak(traj, |k| traj.tau[k][i].abs(), |a, b| a > b),
                speed: peak(traj, |k| traj.qd[k][i].abs(), |a, b| a > b),
                speed_limit: limits.qd_max[i].unwrap_or(inf),
                range_margin: peak(traj, |k| (traj.q[k][i] - lo).min(hi - traj.q[k][i]), |a, b| a < b),
            }
        });
        let duration = match (traj.t.first(), traj.t.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        };
        Summary {
            points: traj.len(),
            duration,
            dt: traj.dt,
            joints,
            exceeded: check_limits(limits, traj),
            ik_iterations: traj.ik_iterations.iter().max().copied(),
            motors: None,
            reducers: None,
            measured: None,
        }
    }

    /// The summary of `traj` against `limits` and, with `drives`, its motors'
    /// figures ([`Motors::new`], `dwell` seconds at the final pose; `traj` needs
    /// its motor columns, [`Trajectory::with_motors`]).
    pub fn of(
        robot: &Robot,
        limits: &Limits,
        traj: &Trajectory,
        drives: Option<&Drives>,
        dwell: f64,
    ) -> Result<Summary> {
        let mut summary = Summary::with_limits(limits, traj);
        if let Some(d) = drives {
            summary = summary.with_motors(Motors::new(robot, d, traj, dwell)?);
            summary.reducers = Reducers::new(d, traj, dwell);
        }
        Ok(summary)
    }

    /// `traj` with its motor columns when there are `drives` ([`Trajectory::with_motors`]), and
    /// its summary against `limits` ([`Summary::of`]): what `m16ib lift` reports for a trajectory.
    pub fn judge(
        robot: &Robot,
        limits: &Limits,
        traj: Trajectory,
        drives: Option<&Drives>,
        dwell: f64,
    ) -> Result<(Trajectory, Summary)> {
        let traj = match drives {
            Some(d) => traj.with_motors(d),
            None => traj,
        };
        let summary = Summary::of(robot, limits, &traj, drives, dwell)?;
        Ok((traj, summary))
    }

    /// The same summary with the motor figures.
    pub fn with_motors(mut self, motors: Motors) -> Summary {
        self.motors = Some(motors);
        self
    }

    /// This summary with the measured torques of a recorded motion ([`MeasuredTorque::of`]).
    pub fn with_measured(mut self, traj: &Trajectory, measured: &[Vector6<f64>]) -> Result<Summary> {
        self.measured = Some(MeasuredTorque::of(traj, measured)?);
        Ok(self)
    }

    /// The same summary with the reducers' lives judged against `service` and `life_target_h`
    /// (h, > 0: [`DEFAULT_LIFE_TARGET_H`] unless given); no change without reducer figures.
    pub fn with_reducer_duty(mut self, service: Option<Service>, life_target_h: f64) -> Result<Summary> {
        if !(life_target_h > 0.0 && life_target_h.is_finite()) {
            return Err(Error::invalid("life-target", life_target_h, "must be a number of hours > 0"));
        }
        if let Some(r) = &mut self.reducers {
            r.service = service;
            r.life_target_h = life_target_h;
        }
        Ok(self)
    }

    /// True when no limit is exceeded: no joint limit ([`Summary::exceeded`]),
    /// no motor limit, no reducer limit. A reducer life below its target is a
    /// judgement of its own ([`Reducers::short_lives`]), not a limit.
    pub fn within_limits(&self) -> bool {
        self.exceeded.is_empty()
            && self.motors.as_ref().is_none_or(|m| m.exceeded.is_empty())
            && self.reducers.as_ref().is_none_or(|r| r.exceeded.is_empty())
    }
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{} points over {} s", self.points, self.duration)?;
        writeln!(f, "joint    peak |tau|       at    peak |qd|   limit    use       at   range margin       at")?;
        writeln!(f, "          (N·m)        (s)      (°/s)    (°/s)     (%)      (s)       (°)          (s)")?;
        for (i, j) in self.joints.iter().enumerate() {
            writeln!(
                f,
                "  {}  {:12.4} {:8.2} {:11.4} {:8.1} {:6.2}% {:8.2} {:11.3} {:11.2}",
                i + 1,
                j.torque.value,
                j.torque.t,
                j.speed.value.to_degrees(),
                j.speed_limit.to_degrees(),
                100.0 * j.speed.value / j.speed_limit,
                j.speed.t,
                j.range_margin.value.to_degrees(),
                j.range_margin.t,
            )?;
        }
        if let Some(m) = &self.motors {
            write!(f, "{m}")?;
        }
        if let Some(r) = &self.reducers {
            write!(f, "{r}")?;
        }
        if let Some(m) = &self.measured {
            writeln!(
                f,
                "joint  peak |tau_measured|  residual RMS   mean   max |residual|      at   (measured − computed)"
            )?;
            writeln!(f, "               (N·m)           (N·m)      (N·m)      (N·m)         (s)")?;
            for i in 0..NJ {
                writeln!(
                    f,
                    "  {}  {:14.4} {:15.4} {:10.4} {:12.4} {:11.2}",
                    i + 1,
                    m.peak_measured[i],
                    m.rms_residual[i],
                    m.mean_residual[i],
                    m.max_residual[i].0,
                    m.max_residual[i].1
                )?;
            }
        }
        Ok(())
    }
}

impl fmt::Display for Reducers {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let rpm = 60.0 / std::f64::consts::TAU;
        let or = |x: Option<f64>, w: usize, p: usize| x.map_or(format!("{:>w$}", "-"), |v| format!("{v:w$.p$}"));
        let years = match self.service {
            Some(s) => format!("years at {} h/day, {} days/year", s.hours_per_day, s.days_per_year),
            None => "years: --service H,D".to_string(),
        };
        writeln!(f, "reducer type      mean |tau|  mean out   mean in       life      life   binding check    use   (dwell {} s, target {} h)", self.dwell, self.life_target_h)?;
        writeln!(f, "                    (N·m)     (rpm)     (rpm)        (h)     ({years})")?;
        for (i, j) in self.joints.iter().enumerate() {
            let kind = j.kind.map_or("-", |k| k.name());
            let binding = j.checks.iter().flatten().max_by(|a, b| a.utilisation().total_cmp(&b.utilisation()));
            let (check, usage) = binding.map_or(("-".to_string(), "-".to_string()), |c| {
                (c.quantity.words().replace(' ', "_"), format!("{:.1}%", 100.0 * c.utilisation()))
            });
            // Hours and years as read off a catalogue: plain up to 10⁵, else in e-notation.
            let big = |x: Option<f64>| match x {
                Some(v) if v < 1e5 => format!("{v:.1}"),
                Some(v) => format!("{v:.3e}"),
                None => "-".to_string(),
            };
            writeln!(
                f,
                "  {}   {:9} {} {} {} {:>10} {:>9} {:>20} {:>7}{}",
                i + 1,
                kind,
                or(j.mean_torque, 10, 3),
                or(j.mean_output_speed.map(|w| w * rpm), 9, 3),
                or(j.mean_input_speed.map(|w| w * rpm), 9, 1),
                big(j.life_h),
                big(self.life_years(i)),
                check,
                usage,
                j.life_reason.filter(|_| j.kind.is_some()).map_or(String::new(), |r| format!("  ({r})")),
            )?;
        }
        Ok(())
    }
}

impl fmt::Display for Motors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let rpm = 60.0 / std::f64::consts::TAU;
        let pct = |x: Option<f64>| x.map_or("      -".to_string(), |u| format!("{:6.1}%", 100.0 * u));
        let lim = |x: Option<f64>, k: f64| x.map_or("       -".to_string(), |l| format!("{:8.2}", l * k));
        writeln!(f, "motor  peak |tau_m|     at   RMS motion  RMS cycle    rated   RMS use    peak   peak use  peak speed      at      max  speed use")?;
        writeln!(
            f,
            "          (N·m)        (s)     (N·m)      (N·m)      (N·m)               (N·m)               (rpm)        (s)    (rpm)        (dwell {} s)",
            self.dwell
        )?;
        for (i, m) in self.joints.iter().enumerate() {
            let [u_rms, u_peak, u_speed] = m.utilisation();
            writeln!(
                f,
                "  {}  {:12.4} {:8.2} {:11.4} {:10.4} {} {}  {} {}  {:10.1} {:8.2} {} {}",
                i + 1,
                m.torque.value,
                m.torque.t,
                m.rms_motion,
                m.rms_cycle,
                lim(m.rated_torque, 1.0),
                pct(u_rms),
                lim(m.peak_torque, 1.0),
                pct(u_peak),
                m.speed.value * rpm,
                m.speed.t,
                lim(m.max_speed, rpm),
                pct(u_speed),
            )?;
        }
        Ok(())
    }
}

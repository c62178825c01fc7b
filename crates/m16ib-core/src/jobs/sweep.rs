//! `m16ib sweep`: the envelope of the report's lift over payload mass ×
//! height × duration. Each grid point is exactly the job of `m16ib lift` for
//! that point alone ([`lift`], or [`shortest_lift`] for `--time min`, then
//! [`Summary::judge`]), condensed into one [`Point`] of figures: the peak and
//! RMS joint torques, the speed use, the smallest range margin, with drives
//! the motors' figures, and which limit binds.
//!
//! The grid is the product of three axes ([`Axis::parse`]: a list `a,b,c` or
//! a range `start:stop:step`), in the order mass, then height, then time (time
//! varies fastest). The points are shared out one at a time among `threads`
//! scoped threads (the calling thread is one of them), and the rows come back
//! in grid order whatever the number of threads. A point the arm cannot reach
//! (an IK failure, a singular Jacobian, a branch jump) is a row with
//! `feasible` false and the reason, never an abort.
//!
//! The table ([`header`], [`Point::cells`], [`to_csv_string`]):
//! `mass,height,time,feasible,binding,peak_tau1..6,rms_tau1..6,speed_use1..6,range_margin_deg`,
//! with drives `peak_tau_motor1..6,rms_tau_motor1..6,peak_speed_motor_rpm1..6`,
//! with `--time min` `min_time`, and last `reason`:
//!
//! - `peak_tau` (N·m): the summary's peak |τ_i|; `rms_tau` (N·m): √(∫τ_i² dt / T) by the
//!   trapezoid rule over the samples, as the motors' RMS ([`crate::jobs::summary::Motors`]);
//!   `speed_use` (%): 100 · peak |θ̇_i| / its limit, as `speed_use_percent` of the summary
//!   file (empty without a limit); `range_margin_deg`: the smallest of the six range margins (°).
//! - `peak_tau_motor`, `rms_tau_motor` (over the duty cycle, with `dwell`), `peak_speed_motor_rpm`:
//!   the summary's motor figures.
//! - `binding`: the first exceeded limit (joint limits by joint, then the motors'), else the
//!   tightest: the largest use among the speed, acceleration and torque limits and the motors'
//!   (the joint range, which neither mass nor time moves, has its own column). `joint 2 torque`,
//!   `motor 2 peak torque`. With `--time min`, what stops a shorter motion ([`Limit`]).
//! - `feasible`: the lift exists and exceeds no limit; `reason`: why not (the error, or the
//!   first exceeded limit), empty when feasible.
//! - `time`: the duration of the row's lift (with `--time min` the shortest, also in `min_time`).
//!
//! A figure the row does not have (a failed point, a missing limit) is an empty CSV field and
//! NaN in Python.

use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::OnceLock;

use crate::io::csv::push_f64;
use crate::jobs::lift::{lift, LiftSpec};
use crate::jobs::limits::{Limit, Limits, MotorQuantity, Quantity};
use crate::jobs::min_time::shortest_lift;
use crate::jobs::summary::{square_integral, Summary};
use crate::math::consts::NJ;
use crate::math::error::{Error, Number, Result};
use crate::model::drives::Drives;
use crate::model::robot::Robot;
use crate::timing::trajectory::Trajectory;

/// Most grid points of one sweep (about 300 bytes of CSV each).
pub const MAX_SWEEP_POINTS: usize = 1_000_000;

/// rpm per rad/s.
const RPM: f64 = 60.0 / std::f64::consts::TAU;

/// The values of one grid axis, in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis(pub Vec<f64>);

impl Axis {
    /// Parses a SPEC for the parameter `name`: a list `a,b,c` (at least one finite number), or a
    /// range `start:stop:step` (step ≠ 0 pointing from start to stop): start + k·step for
    /// k = 0, 1, … up to stop, which is included when it falls on the grid (within 1e-9 step).
    /// Each value is computed as the decimal it stands for (`0.1:0.3:0.1` gives the f64s of
    /// 0.1, 0.2 and 0.3, as if typed), so a row's point is `m16ib lift`'s for the same text.
    ///
    /// ```
    /// use m16ib_core::jobs::sweep::Axis;
    /// assert_eq!(Axis::parse("mass", "0.1:0.3:0.1").unwrap().0, [0.1, 0.2, 0.3]);
    /// assert_eq!(Axis::parse("mass", "1,2.5").unwrap().0, [1.0, 2.5]);
    /// assert_eq!(Axis::parse("time", "10:5:-2.5").unwrap().0, [10.0, 7.5, 5.0]);
    /// assert!(Axis::parse("mass", "1:2:0").is_err());
    /// ```
    pub fn parse(name: &'static str, spec: &str) -> Result<Axis> {
        let bad = |why: String| Error::invalid(name, spec, why);
        let number = |s: &str| -> Result<f64> {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| bad(format!("'{s}' is not a finite number")))
        };
        let parts: Vec<&str> = spec.split(':').collect();
        let values = match parts.as_slice() {
            [_] => spec.split(',').map(number).collect::<Result<Vec<f64>>>()?,
            [a, b, c] => {
                let (start, stop, step) = (number(a)?, number(b)?, number(c)?);
                if step == 0.0 || (stop - start) * step < 0.0 {
                    return Err(bad("the step must be nonzero and point from start to stop".into()));
                }
                let steps = ((stop - start) / step * (1.0 + 1e-12) + 1e-9).floor();
                if steps >= MAX_SWEEP_POINTS as f64 {
                    return Err(bad(format!("gives more than {MAX_SWEEP_POINTS} values")));
                }
                let decimal = Decimal::of(&[a, c]);
                (0..=steps as usize)
                    .map(|k| decimal.map_or(start + k as f64 * step, |d| d.value(start, step, k)))
                    .collect()
            }
            _ => return Err(bad("expected a list a,b,c or a range start:stop:step".into())),
        };
        Ok(Axis(values))
    }
}

/// A range whose start and step are decimals of at most 15 places: start + k·step computed in
/// whole units of the last place, divided once (so 0.1 + 2·0.1 is the f64 of 0.3).
#[derive(Clone, Copy)]
struct Decimal {
    scale: f64,
}

impl Decimal {
    fn of(texts: &[&str]) -> Option<Decimal> {
        let mut places = 0;
        for t in texts {
            let t = t.trim();
            if t.contains(['e', 'E']) {
                return None;
            }
            places = places.max(t.split_once('.').map_or(0, |(_, f)| f.len()));
        }
        (places <= 15).then(|| Decimal { scale: 10f64.powi(places as i32) })
    }

    fn value(self, start: f64, step: f64, k: usize) -> f64 {
        let (a, s) = ((start * self.scale).round(), (step * self.scale).round());
        if (a + k as f64 * s).abs() < 2f64.powi(53) {
            (a + k as f64 * s) / self.scale
        } else {
            start + k as f64 * step
        }
    }
}

/// The time axis: durations (s), or the shortest feasible one at each point (`--time min`).
#[derive(Clone, Debug, PartialEq)]
pub enum Times {
    /// The durations T to sweep.
    Fixed(Axis),
    /// The shortest T of [`shortest_lift`], with the sample count of the lift template.
    Min,
}

impl Times {
    /// `min`, or an [`Axis`] SPEC of durations.
    pub fn parse(spec: &str) -> Result<Times> {
        if spec.trim() == "min" {
            Ok(Times::Min)
        } else {
            Axis::parse("time", spec).map(Times::Fixed)
        }
    }

    fn len(&self) -> usize {
        match self {
            Times::Fixed(a) => a.0.len(),
            Times::Min => 1,
        }
    }
}

/// Everything a sweep needs besides the robots.
#[derive(Clone, Debug)]
pub struct SweepSpec {
    /// Payload masses (kg): one robot per value carries it.
    pub mass: Axis,
    /// Heights H (m).
    pub height: Axis,
    /// Durations T (s), or `min`.
    pub time: Times,
    /// The lift of every point (start, direction, orientation, dt, q0, IK, rates); its height
    /// and duration are the grid's (with [`Times::Min`] its duration is the search's first
    /// guess and with `dt` sets the sample count, as in `m16ib lift --time min`).
    pub lift: LiftSpec,
    /// The limits every point is judged against.
    pub limits: Limits,
    /// The drives, if any.
    pub drives: Option<Drives>,
    /// Seconds holding the final pose, for the motors' RMS torque over the cycle.
    pub dwell: f64,
    /// Threads (0: every core).
    pub threads: usize,
}

impl SweepSpec {
    /// Grid points: |mass| · |height| · |time|.
    pub fn points(&self) -> usize {
        self.mass.0.len() * self.height.0.len() * self.time.len()
    }

    /// Grid point `index` as (mass index, height, duration; `None` for `min`).
    pub fn point(&self, index: usize) -> (usize, f64, Option<f64>) {
        let nt = self.time.len();
        let nh = self.height.0.len();
        let (m, h, t) = (index / (nh * nt), (index / nt) % nh, index % nt);
        let time = match &self.time {
            Times::Fixed(a) => Some(a.0[t]),
            Times::Min => None,
        };
        (m, self.height.0[h], time)
    }

    /// Refuses, naming the parameter, an empty or too large grid, and heights and durations
    /// the lift refuses at every mass ([`crate::timing::path::LinePath::validate`]).
    pub fn validate(&self) -> Result<()> {
        for (name, n) in [("mass", self.mass.0.len()), ("height", self.height.0.len()), ("time", self.time.len())] {
            if n == 0 {
                return Err(Error::invalid(name, "", "needs at least one value"));
            }
        }
        let n = self.mass.0.len().saturating_mul(self.height.0.len()).saturating_mul(self.time.len());
        if n > MAX_SWEEP_POINTS {
            return Err(Error::invalid(
                "mass",
                n,
                format!("× height × time gives more than {MAX_SWEEP_POINTS} points"),
            ));
        }
        let durations = match &self.time {
            Times::Fixed(a) => a.0.clone(),
            Times::Min => vec![self.lift.path.duration],
        };
        for &h in &self.height.0 {
            for &t in &durations {
                let mut path = self.lift.path;
                (path.height, path.duration) = (h, t);
                path.validate()?;
            }
        }
        Ok(())
    }
}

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
}

/// One field of the table.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// A number (NaN: empty).
    Num(f64),
    /// `true` or `false`.
    Bool(bool),
    /// Text (quoted in the CSV when it holds a comma, a quote or a line break).
    Text(String),
}

/// The column names, for a sweep with `drives` and/or `min` time.
pub fn header(drives: bool, min: bool) -> Vec<String> {
    let mut h: Vec<String> = ["mass", "height", "time", "feasible", "binding"].map(String::from).into();
    let six = |h: &mut Vec<String>, name: &str| h.extend((1..=NJ).map(|i| format!("{name}{i}")));
    for name in ["peak_tau", "rms_tau", "speed_use"] {
        six(&mut h, name);
    }
    h.push("range_margin_deg".into());
    if drives {
        for name in ["peak_tau_motor", "rms_tau_motor", "peak_speed_motor_rpm"] {
            six(&mut h, name);
        }
    }
    if min {
        h.push("min_time".into());
    }
    h.push("reason".into());
    h
}

impl Point {
    /// The row's fields in the order of [`header`] (`drives`, `min` as there).
    pub fn cells(&self, drives: bool, min: bool) -> Vec<Cell> {
        let nan = [f64::NAN; NJ];
        let f = self.figures.as_ref();
        let mut c = vec![
            Cell::Num(self.mass),
            Cell::Num(self.height),
            Cell::Num(self.time),
            Cell::Bool(self.feasible),
            Cell::Text(self.binding.clone()),
        ];
        let six = |c: &mut Vec<Cell>, v: &[f64; NJ]| c.extend(v.iter().map(|&x| Cell::Num(x)));
        six(&mut c, f.map_or(&nan, |f| &f.peak_tau));
        six(&mut c, f.map_or(&nan, |f| &f.rms_tau));
        six(&mut c, f.map_or(&nan, |f| &f.speed_use));
        c.push(Cell::Num(f.map_or(f64::NAN, |f| f.range_margin_deg)));
        if drives {
            let m = f.and_then(|f| f.motors);
            for k in 0..3 {
                six(&mut c, m.as_ref().map_or(&nan, |m| &m[k]));
            }
        }
        if min {
            c.push(Cell::Num(self.min_time));
        }
        c.push(Cell::Text(self.reason.clone()));
        c
    }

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

/// The CSV text of `rows` ([`header`], then one line per row; numbers as in `lift.csv`,
/// the shortest decimal that reads back to the same f64).
pub fn to_csv_string(rows: &[Point], drives: bool, min: bool) -> String {
    let mut s = header(drives, min).join(",");
    s.push('\n');
    for row in rows {
        for (k, cell) in row.cells(drives, min).into_iter().enumerate() {
            if k > 0 {
                s.push(',');
            }
            match cell {
                Cell::Num(x) if x.is_nan() => {}
                Cell::Num(x) => push_f64(&mut s, x),
                Cell::Bool(b) => s.push_str(if b { "true" } else { "false" }),
                Cell::Text(t) if t.contains([',', '"', '\n', '\r']) => {
                    s.push('"');
                    s.push_str(&t.replace('"', "\"\""));
                    s.push('"');
                }
                Cell::Text(t) => s.push_str(&t),
            }
        }
        s.push('\n');
    }
    s
}

/// Evaluates the grid points `rows` (a range of grid indices; `0..spec.points()` for the whole
/// grid) and returns their rows in grid order. `robots[m]` carries `spec.mass.0[m]`.
///
/// `monitor(done)` is called by the calling thread after each point it evaluates, with the
/// number of points done by all threads; when it returns true the sweep stops (the other
/// threads after their current point) with [`Error::SweepInterrupted`].
///
/// Fails, before any point, on a bad spec ([`SweepSpec::validate`]), a row range beyond the
/// grid, or a robot count other than the masses'.
///
/// ```
/// use m16ib_core::jobs::sweep::{sweep, Axis, SweepSpec, Times};
/// use m16ib_core::{jobs::lift::LiftSpec, jobs::limits::Limits, Robot};
/// let robots = [Robot::m16ib(2.0)];
/// let spec = SweepSpec {
///     mass: Axis(vec![2.0]),
///     height: Axis(vec![0.2, 5.0]), // 5 m is out of reach
///     time: Times::Fixed(Axis(vec![10.0])),
///     lift: LiftSpec::default(),
///     limits: Limits::from_robot(&robots[0]),
///     drives: None,
///     dwell: 0.0,
///     threads: 1,
/// };
/// let rows = sweep(&robots, &spec, 0..2, &mut |_| false).unwrap();
/// assert!(rows[0].feasible && !rows[1].feasible);
/// assert!(rows[1].reason.contains("inverse kinematics"));
/// ```
pub fn sweep(
    robots: &[Robot],
    spec: &SweepSpec,
    rows: Range<usize>,
    monitor: &mut dyn FnMut(usize) -> bool,
) -> Result<Vec<Point>> {
    spec.validate()?;
    let n = spec.points();
    if rows.start > rows.end || rows.end > n {
        return Err(Error::invalid(
            "rows",
            format!("{}..{}", rows.start, rows.end),
            format!("must lie within the grid's 0..{n}"),
        ));
    }
    if robots.len() != spec.mass.0.len() {
        return Err(Error::invalid(
            "robots",
            robots.len(),
            format!("must be one per mass ({} masses)", spec.mass.0.len()),
        ));
    }
    let total = rows.len();
    let slots: Vec<OnceLock<Point>> = (0..total).map(|_| OnceLock::new()).collect();
    let (next, done, stop) = (AtomicUsize::new(0), AtomicUsize::new(0), AtomicBool::new(false));
    // Takes the next point, evaluates it, stores its row; false when none is left or stopped.
    let work = || {
        let k = next.fetch_add(1, Ordering::Relaxed);
        if k >= total || stop.load(Ordering::Relaxed) {
            return false;
        }
        let (m, height, time) = spec.point(rows.start + k);
        let _ = slots[k].set(evaluate(&robots[m], spec, spec.mass.0[m], height, time));
        done.fetch_add(1, Ordering::Relaxed);
        true
    };
    let threads = match spec.threads {
        0 => std::thread::available_parallelism().map_or(1, |p| p.get()),
        t => t,
    }
    .min(total.max(1));
    std::thread::scope(|s| {
        for _ in 1..threads {
            s.spawn(|| while work() {});
        }
        while work() {
            if monitor(done.load(Ordering::Relaxed)) {
                stop.store(true, Ordering::Relaxed);
            }
        }
    });
    let rows: Vec<Point> = slots.into_iter().filter_map(OnceLock::into_inner).collect();
    if stop.load(Ordering::Relaxed) || rows.len() < total {
        return Err(Error::SweepInterrupted { done: rows.len(), total });
    }
    Ok(rows)
}

/// The row of one grid point: `m16ib lift` for it alone.
fn evaluate(robot: &Robot, spec: &SweepSpec, mass: f64, height: f64, time: Option<f64>) -> Point {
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
    }
}

/// The first exceeded limit's name and description: joint limits by joint, then the motors'.
fn first_exceeded(s: &Summary) -> Option<(String, String)> {
    if let Some(v) = s.exceeded.first() {
        return Some((Limit::Joint(v.joint, v.quantity).to_string(), format!("exceeded: {v}")));
    }
    let m = s.motors.as_ref()?.exceeded.first()?;
    Some((Limit::Motor(m.joint, m.quantity).to_string(), format!("exceeded: {m}")))
}

/// The limit used most (peak / limit) among the speed, acceleration and torque limits and the
/// motors'; the first of equals, in joint then quantity order. Empty when none is checked.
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
    best.map(|(_, name)| name).unwrap_or_default()
}

/// A sweep's points as text for messages: `3 masses × 2 heights × 4 times = 24 points`.
pub fn describe(spec: &SweepSpec) -> String {
    let plural = |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
    let times = match &spec.time {
        Times::Fixed(a) => plural(a.0.len(), "time", "times"),
        Times::Min => "the shortest time".to_string(),
    };
    format!(
        "{} × {} × {times} = {} (dt {} s)",
        plural(spec.mass.0.len(), "mass", "masses"),
        plural(spec.height.0.len(), "height", "heights"),
        plural(spec.points(), "point", "points"),
        Number(spec.lift.path.dt)
    )
}

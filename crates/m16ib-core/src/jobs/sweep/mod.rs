//! `m16ib sweep`: the envelope of the report's lift over payload mass ×
//! height × duration. Each grid point is exactly the job of `m16ib lift` for
//! that point alone ([`lift`](crate::jobs::lift::lift), or [`shortest_lift`](crate::jobs::min_time::shortest_lift) for `--time min`, then
//! [`Summary::judge`](crate::jobs::summary::Summary::judge)), condensed into one [`Point`] of figures: the peak and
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
//! with reducer data in the drives `min_reducer_life_h,min_reducer_life_joint`,
//! with `--time min` `min_time`, and last `reason` ([`Columns`]):
//!
//! - `peak_tau` (N·m): the summary's peak |τ_i|; `rms_tau` (N·m): √(∫τ_i² dt / T) by the
//!   trapezoid rule over the samples, as the motors' RMS ([`crate::jobs::summary::Motors`]);
//!   `speed_use` (%): 100 · peak |θ̇_i| / its limit, as `speed_use_percent` of the summary
//!   file (empty without a limit); `range_margin_deg`: the smallest of the six range margins (°).
//! - `peak_tau_motor`, `rms_tau_motor` (over the duty cycle, with `dwell`), `peak_speed_motor_rpm`:
//!   the summary's motor figures.
//! - `min_reducer_life_h`, `min_reducer_life_joint`: the shortest of the summary's reducer lives
//!   ([`crate::dynamics::reducer`], with `dwell`) and its joint; empty when no joint has one.
//! - `binding`: the first exceeded limit (joint limits by joint, then the motors', then the
//!   reducers'), else the tightest: the largest use among the speed, acceleration and torque
//!   limits, the motors' and the reducers'
//!   (the joint range, which neither mass nor time moves, has its own column). `joint 2 torque`,
//!   `motor 2 peak torque`. With `--time min`, what stops a shorter motion ([`Limit`](crate::jobs::limits::Limit)).
//! - `feasible`: the lift exists and exceeds no limit; `reason`: why not (the error, or the
//!   first exceeded limit), empty when feasible.
//! - `time`: the duration of the row's lift (with `--time min` the shortest, also in `min_time`).
//!
//! A figure the row does not have (a failed point, a missing limit) is an empty CSV field and
//! NaN in Python.
//!
//! The grid and its syntax (`spec.rs`), one point's evaluation (`point.rs`), the
//! table (`table.rs`), and here the sweep that shares the points out among threads.

mod point;
mod spec;
mod table;

use point::evaluate;

pub use point::{Figures, Point};
pub use spec::{describe, Axis, SweepSpec, Times, MAX_SWEEP_POINTS};
pub use table::{header, to_csv_string, Cell, Columns};

use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::OnceLock;

use crate::math::error::{Error, Result};
use crate::model::robot::Robot;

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

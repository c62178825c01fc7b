//! The limits verdict `lift` and `dynamics` print: the limits (defaults,
//! overridden by `--limits FILE`), every exceeded one, and the exit code
//! (3 under `--strict` when any is exceeded, else 0).

use std::process::ExitCode;

use m16ib_core::limits::{check_limits, read_limits, Limits, Quantity};
use m16ib_core::{Result, Robot, Trajectory};

use crate::args::LimitsArgs;

/// Exit code of a run whose trajectory exceeds a limit under `--strict`.
pub const LIMIT_EXCEEDED: u8 = 3;

/// The robot's limits, overridden by the `--limits` file if given.
pub fn load(args: &LimitsArgs, robot: &Robot) -> Result<Limits> {
    let defaults = Limits::from_robot(robot);
    match &args.limits {
        Some(path) => read_limits(path, defaults),
        None => Ok(defaults),
    }
}

/// Prints the verdict of `traj` against `limits` and returns the exit code.
pub fn report(args: &LimitsArgs, limits: &Limits, traj: &Trajectory) -> ExitCode {
    let violations = check_limits(limits, traj);
    let (mut checked, mut unchecked) = (Vec::new(), Vec::new());
    for q in Quantity::ALL {
        let joints = (0..6)
            .filter(|&i| limits.of(q)[i].is_some() || (q == Quantity::Angle && limits.q_min[i].is_some()))
            .count();
        if joints == 0 {
            unchecked.push(q.name());
        } else {
            checked.push(format!("{} ({joints} joints)", q.name()));
        }
    }
    let source = match &args.limits {
        Some(p) => format!("defaults and {}", p.display()),
        None => "defaults".to_string(),
    };
    let none = if unchecked.is_empty() { String::new() } else { format!("; no {} limits", unchecked.join(" or ")) };
    let exceeded = if violations.is_empty() { "none".to_string() } else { violations.len().to_string() };
    say!("limits ({source}): {exceeded} exceeded; checked {}{none}", checked.join(", "));
    for v in &violations {
        say!("  exceeded: {v}");
    }
    if args.strict && !violations.is_empty() {
        eprintln!("error: {} limit(s) exceeded (--strict)", violations.len());
        ExitCode::from(LIMIT_EXCEEDED)
    } else {
        ExitCode::SUCCESS
    }
}

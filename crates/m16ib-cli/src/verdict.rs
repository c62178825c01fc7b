//! The summary and the limits verdict `lift` and `dynamics` print: the limits
//! (defaults, overridden by `--limits FILE`), the motors behind `--drives
//! FILE`, every exceeded limit, and the exit code (3 under `--strict` when
//! any is exceeded, else 0).

use std::process::ExitCode;

use m16ib_core::io::drives_file::read_drives;
use m16ib_core::jobs::limits::{read_limits, Limits, Quantity};
use m16ib_core::jobs::summary::Summary;
use m16ib_core::model::drives::Drives;
use m16ib_core::{jobs::summary_json, Result, Robot, Trajectory};

use crate::args::{DrivesArgs, LimitsArgs};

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

/// The drives of `--drives`, if given.
pub fn load_drives(args: &DrivesArgs) -> Result<Option<Drives>> {
    args.drives.as_deref().map(read_drives).transpose()
}

/// `traj` with its motor columns when there are drives, its summary, and the
/// summary's JSON (`STEM.summary.json`) as `command` wrote it.
pub fn summarise(
    robot: &Robot,
    limits: &Limits,
    traj: Trajectory,
    drives: Option<&Drives>,
    dwell: f64,
    command: &str,
) -> Result<(Trajectory, Summary, String)> {
    let (traj, summary) = Summary::judge(robot, limits, traj, drives, dwell)?;
    let json = summary_json::to_json_string(&summary, robot, command)?;
    Ok((traj, summary, json))
}

/// Prints the verdict of `summary` against `limits` and returns the exit code.
pub fn report(args: &LimitsArgs, limits: &Limits, summary: &Summary) -> ExitCode {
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
    let motors = summary.motors.as_ref().map_or(&[][..], |m| &m.exceeded[..]);
    let count = summary.exceeded.len() + motors.len();
    let exceeded = if count == 0 { "none".to_string() } else { count.to_string() };
    let drives = if summary.motors.is_some() { ", and the motors' torque and speed limits" } else { "" };
    say!("limits ({source}): {exceeded} exceeded; checked {}{none}{drives}", checked.join(", "));
    for v in &summary.exceeded {
        say!("  exceeded: {v}");
    }
    for m in motors {
        say!("  exceeded: {m}");
    }
    if args.strict && count > 0 {
        eprintln!("error: {count} limit(s) exceeded (--strict)");
        ExitCode::from(LIMIT_EXCEEDED)
    } else {
        ExitCode::SUCCESS
    }
}

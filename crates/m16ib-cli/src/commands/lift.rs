//! `m16ib lift`: the report's job end to end.

use clap::{Args, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use m16ib_core::jobs::lift::{lift, LiftSpec};
use m16ib_core::jobs::min_time::shortest_lift;
use m16ib_core::jobs::retime::{retime_line, RetimeSpec};
use m16ib_core::kinematics::configuration::ConfigurationSpec;
use m16ib_core::kinematics::rates::RateMethod;
use m16ib_core::math::choice::Choice;
use m16ib_core::timing::path::LinePath;
use m16ib_core::{io::csv, io::trj, model::presets, Error, Result, Robot};
use nalgebra::{Vector3, Vector6};

use crate::args::{choice, finite_f64, DrivesArgs, LimitsArgs, PathArgs, RobotArgs, VisualArgs};
use crate::outputs;
use crate::robot_arg::load_robot;
use crate::verdict;

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct LiftArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Distance travelled (m).
    #[arg(long, value_name = "M", default_value_t = 0.2, value_parser = finite_f64, allow_hyphen_values = true)]
    pub height: f64,
    /// Duration of the motion (s), or `min`: the shortest for which every limit in force holds
    /// (the sample count stays --time's default over --dt: 10 s / 0.04 s = 250 intervals).
    #[arg(long, value_name = "S|min", default_value = "10", value_parser = duration, allow_hyphen_values = true)]
    pub time: Duration,
    #[command(flatten)]
    pub path: PathArgs,
    /// The first path point's branch: a FANUC configuration ("N U T", or with the J1, J4, J6
    /// turn numbers "N U T, 0, 0, 0") solved in closed form, or `nearest`: the reach loop from
    /// --q0.
    #[arg(long, value_name = "\"N U T\"|nearest", default_value = "nearest", conflicts_with = "q0")]
    pub config: String,
    /// The timing along the line: the report's cycloid s(t) = t/T − sin(2πt/T)/(2π) over
    /// --time, or `optimal`: the fastest motion the limits allow (TOPP-RA on the exact line and
    /// IK; sampled at --dt or less).
    #[arg(long, value_enum, default_value_t = Profile::Cycloid, conflicts_with = "time")]
    pub profile: Profile,
    /// How joint rates and accelerations are obtained.
    #[arg(long, value_parser = choice::<RateMethod>(), default_value = "exact")]
    pub rates: RateMethod,
    /// Output folder (created if needed).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    #[command(flatten)]
    pub limits: LimitsArgs,
    #[command(flatten)]
    pub drives: DrivesArgs,
    #[command(flatten)]
    pub visuals: VisualArgs,
}

/// `lift --profile` choices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Profile {
    /// The report's s(t) = t/T − sin(2πt/T)/(2π) over --time.
    Cycloid,
    /// The time-optimal timing under the limits (TOPP-RA along the exact line).
    Optimal,
}

/// `--time`: seconds, or the shortest feasible.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Duration {
    /// T (s).
    Fixed(f64),
    /// The shortest T the limits allow.
    Min,
}

/// A finite number of seconds, or `min`.
fn duration(s: &str) -> Result<Duration, String> {
    if s.trim() == "min" {
        Ok(Duration::Min)
    } else {
        finite_f64(s).map(Duration::Fixed).map_err(|e| format!("{e} (or `min`: the shortest feasible duration)"))
    }
}

/// The first guess of `--time min` (the report's T), which with `--dt` sets the sample count.
pub const DEFAULT_TIME: f64 = 10.0;

pub fn run(a: &LiftArgs) -> Result<ExitCode> {
    let started = Instant::now();
    let (robot, preset) = load_robot(&a.robot, a.limits.strict)?;
    let payload_kg = crate::robot_arg::payload(&a.robot)?.mass;
    let limits = verdict::load(&a.limits, &robot)?;
    let drives = verdict::load_drives(&a.drives)?;
    // The task's defaults come from the robot's preset; a URDF robot gets the default preset's
    // (the report's) unless --start and --q0 say otherwise.
    let task = preset.unwrap_or_else(presets::default_preset);
    let start = a.path.start.map_or(task.lift_start, Vector3::from);
    // --time min: the search's first guess and sample count are the defaults' (10 s, 10 s / --dt).
    let (time, shortest) = match a.time {
        Duration::Fixed(t) => (t, false),
        Duration::Min => (DEFAULT_TIME, true),
    };
    let mut spec = LiftSpec {
        path: LinePath {
            start,
            orientation: task.lift_orientation,
            direction: LinePath::unit_direction(a.path.direction)?,
            height: a.height,
            duration: time,
            dt: a.path.dt,
        },
        rates: a.rates,
        q0: Vector6::from(a.path.q0.unwrap_or(task.lift_q0)),
        ..LiftSpec::default()
    };
    if a.config != "nearest" {
        spec.q0 = start_branch(&robot, &spec.path, &a.config)?;
    }
    let traj = if shortest {
        spec.path.validate()?;
        let samples = spec.path.len() - 1;
        let found = shortest_lift(&robot, &spec, &limits, drives.as_ref(), a.drives.dwell, samples)?;
        spec.path.duration = found.duration;
        spec.path.dt = found.duration / samples as f64;
        let b = &found.binding;
        say!(
            "m16ib lift --time min: the shortest duration is {:.6} s ({samples} intervals of {:.6} s); \
             what binds: {} at t = {:.4} s",
            found.duration,
            spec.path.dt,
            b.limit,
            b.t
        );
        found.traj
    } else if a.profile == Profile::Optimal {
        let rspec = RetimeSpec { grid: None, dt: a.path.dt };
        let r = retime_line(&robot, &spec, &limits, drives.as_ref(), &rspec)?;
        let duration = r.profile.duration() * r.slowdown;
        say!(
            "m16ib lift --profile optimal: the fastest motion along the line takes {duration:.6} s \
             (TOPP-RA on {} grid intervals, {}; {} samples at dt {:.6} s); binding limits:",
            r.profile.u.len(),
            slowdown_note(r.slowdown),
            r.traj.len(),
            r.traj.dt
        );
        for b in &r.binding {
            say!("    {:<24} s {:.4} … {:.4}   t {:.4} … {:.4} s", b.limit.to_string(), b.s.0, b.s.1, b.t.0, b.t.1);
        }
        spec.path.duration = duration;
        spec.path.dt = r.traj.dt;
        r.traj
    } else {
        lift(&robot, &spec)?
    };
    let (traj, summary, json) = verdict::summarise(&robot, &limits, traj, drives.as_ref(), &a.drives, "lift")?;
    let computed = started.elapsed();

    let files = vec![
        ("lift.trj".to_string(), trj::to_trj_string(&traj).into_bytes()),
        ("lift.csv".to_string(), csv::to_csv_string(&traj).into_bytes()),
        ("lift.summary.json".to_string(), json.into_bytes()),
    ];
    let run = outputs::Run::judged(&robot, &traj, &summary, drives.as_ref(), Vec::new(), &a.visuals)?;
    let written = outputs::write_run(&a.out, "lift", files, &run, &a.visuals)?;

    let d = spec.path.direction;
    say!(
        "m16ib lift: {} kg, {} m along ({:.3}, {:.3}, {:.3}) from ({}, {}, {}) m in {} s, dt {} s, {} rates",
        payload_kg,
        a.height,
        d.x,
        d.y,
        d.z,
        start.x,
        start.y,
        start.z,
        spec.path.duration,
        spec.path.dt,
        a.rates.name()
    );
    if preset.is_none() {
        if let Some(path) = &a.robot.chain.urdf {
            say!("robot '{}' from {}", robot.names().robot, path.display());
        }
    }
    say_raw!("{summary}");
    let code = verdict::report(&a.limits, &limits, &summary);
    if let Some(p) = preset.filter(|p| payload_kg > p.rated_payload_kg) {
        say!("warning: {} kg is above the {}'s rated payload of {} kg", payload_kg, p.title, p.rated_payload_kg);
    }
    say!("IK: at most {} iterations per point", summary.ik_iterations.unwrap_or(0));
    outputs::say_written(written, &a.visuals, started, computed, "computing")?;
    Ok(code)
}

/// `--config`: the closed-form solution of the first path point with that configuration,
/// inside the joint limits.
fn start_branch(robot: &Robot, path: &LinePath, config: &str) -> Result<Vector6<f64>> {
    let wanted: ConfigurationSpec = config.parse()?;
    let first = path.sample(path.time(0)).pose;
    let sols = robot.ik_all(&first)?;
    let inside = sols.iter().filter(|s| s.within_limits());
    inside.clone().find(|s| s.configuration.matches(&wanted)).map(|s| s.q).ok_or_else(|| Error::ConfigurationNotFound {
        wanted: config.to_string(),
        available: inside.map(|s| s.configuration.to_string()).collect(),
    })
}

/// How much the retimed motion was slowed to meet the limits between grid points.
pub fn slowdown_note(lambda: f64) -> String {
    if lambda > 1.0 {
        format!("slowed by {:.3} % to meet the limits between grid points", 100.0 * (lambda - 1.0))
    } else {
        "every sample within the limits as solved".to_string()
    }
}

//! `m16ib excite`: the motion to run on the robot for payload identification
//! ([`m16ib_core::jobs::excite`]), written as `lift` writes its plan, with the Fourier
//! coefficients and the condition numbers in `DIR/excite.fourier.json`.

use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use m16ib_core::jobs::dynamics::{dynamics, SampleRates};
use m16ib_core::jobs::excite::{excite, to_json_string, ExciteSpec, MARGIN};
use m16ib_core::{io::csv, io::trj, Result};
use nalgebra::Vector6;

use crate::args::{finite_f64, vec6, DrivesArgs, LimitsArgs, RobotArgs, VisualArgs};
use crate::outputs;
use crate::robot_arg::load_robot;
use crate::verdict;

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct ExciteArgs {
    /// T_f, the period of the Fourier series and the motion's duration (s).
    #[arg(long, value_name = "S", default_value_t = 10.0, value_parser = finite_f64, allow_hyphen_values = true)]
    pub period: f64,
    /// Harmonics per joint (2 … 20).
    #[arg(long, value_name = "N", default_value_t = 5)]
    pub harmonics: usize,
    /// The pose the motion starts and ends at, at rest (deg) [default: 0,0,0,0,0,0].
    #[arg(long, value_name = "J1,…,J6", value_parser = vec6, allow_hyphen_values = true)]
    pub q0: Option<[f64; 6]>,
    /// The joints that move: a list of joints and ranges, 1-based (`4-6`, the wrist, as FANUC's
    /// payload identification moves it; `1-6` all; `5,6`).
    #[arg(long, value_name = "LIST", default_value = "4-6", value_parser = joint_set)]
    pub joints: [bool; 6],
    /// Seed of the random coefficients the optimiser starts from.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,
    /// Sample period of the output (s): the period is cut into a whole number of steps of at most this.
    #[arg(long, value_name = "S", default_value_t = 0.01, value_parser = finite_f64, allow_hyphen_values = true)]
    pub dt: f64,
    /// The robot, and the payload it is thought to carry (the torques of the outputs only:
    /// the excitation does not depend on it).
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Output folder (created if needed); receives excite.csv, .trj, .fourier.json,
    /// .summary.json, .mcap, .layout.json and plots/.
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    #[command(flatten)]
    pub limits: LimitsArgs,
    #[command(flatten)]
    pub drives: DrivesArgs,
    #[command(flatten)]
    pub visuals: VisualArgs,
}

/// A set of joints `4-6`, `1-6`, `5,6`, `2-3,5` (1-based).
fn joint_set(s: &str) -> std::result::Result<[bool; 6], String> {
    let mut set = [false; 6];
    let joint = |p: &str| match p.trim().parse::<usize>() {
        Ok(j @ 1..=6) => Ok(j),
        _ => Err(format!("'{p}' is not a joint 1 … 6 (in '{s}')")),
    };
    for part in s.split(',') {
        let (a, b) = match part.split_once('-') {
            Some((a, b)) => (joint(a)?, joint(b)?),
            None => (joint(part)?, joint(part)?),
        };
        if a > b {
            return Err(format!("'{part}' is a range from a higher joint to a lower one"));
        }
        for j in a..=b {
            set[j - 1] = true;
        }
    }
    Ok(set)
}

pub fn run(a: &ExciteArgs) -> Result<ExitCode> {
    let started = Instant::now();
    let (robot, _) = load_robot(&a.robot, a.limits.strict)?;
    let limits = verdict::load(&a.limits, &robot)?;
    let drives = verdict::load_drives(&a.drives)?;
    let q0 = Vector6::from(a.q0.unwrap_or([0.0; 6])).map(f64::to_radians);
    let spec = ExciteSpec {
        period: a.period,
        harmonics: a.harmonics,
        q0,
        joints: a.joints,
        dt: a.dt,
        seed: a.seed,
        ..Default::default()
    };
    let e = excite(&robot, &spec, &limits)?;
    let traj = dynamics(&robot, &e.traj, SampleRates::Given)?;
    let (traj, summary, json) = verdict::summarise(&robot, &limits, traj, drives.as_ref(), &a.drives, "excite")?;
    let fourier = to_json_string(&e, &spec)?;
    let computed = started.elapsed();

    let stem = "excite";
    let files = vec![
        (format!("{stem}.csv"), csv::to_csv_string(&traj).into_bytes()),
        (format!("{stem}.trj"), trj::to_trj_string(&traj).into_bytes()),
        (format!("{stem}.fourier.json"), fourier.into_bytes()),
        (format!("{stem}.summary.json"), json.into_bytes()),
    ];
    let run = outputs::Run::judged(&robot, &traj, &summary, drives.as_ref(), Vec::new(), &a.visuals)?;
    let written = outputs::write_run(&a.out, stem, files, &run, &a.visuals)?;

    let moving: Vec<String> = (0..6).filter(|&i| a.joints[i]).map(|i| (i + 1).to_string()).collect();
    say!(
        "m16ib excite: joints {} over {} s ({} harmonics, seed {}), {} samples at dt {} s, about q0 = {}°",
        moving.join(","),
        a.period,
        a.harmonics,
        a.seed,
        traj.len(),
        traj.dt,
        a.q0.unwrap_or([0.0; 6]).map(|d| d.to_string()).join(",")
    );
    let (j, q) = e.binding;
    say!(
        "  scaled to {:.0} % of the binding limit: joint {} {} ({} limits in force)",
        100.0 * (1.0 - MARGIN),
        j + 1,
        q.name(),
        if limits.qdd_max.iter().any(Option::is_some) {
            "range, speed and acceleration"
        } else {
            "range and speed; no acceleration"
        }
    );
    say!(
        "  condition number of the payload regressor: {:.4e} (optimised, {} evaluations); random coefficients \
         of the same basis and limits: median {:.4e}, best {:.4e} of {}",
        e.condition_number,
        e.evaluations,
        e.random_median(),
        e.random_condition_numbers.first().copied().unwrap_or(f64::NAN),
        e.random_condition_numbers.len()
    );
    if e.condition_number > 1e3 {
        say!(
            "  warning: a condition number above 1e3 identifies the inertia poorly: a shorter --period, more --joints \
             or wider limits excite better"
        );
    }
    say_raw!("{summary}");
    let code = verdict::report(&a.limits, &limits, &summary);
    outputs::say_written(written, &a.visuals, started, computed, "optimising")?;
    Ok(code)
}

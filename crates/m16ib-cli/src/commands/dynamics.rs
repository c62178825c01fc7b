//! `m16ib dynamics`: the joint torques of a trajectory file and its limits verdict.

use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use m16ib_core::jobs::dynamics::{dynamics, read_trajectory, SampleRates};
use m16ib_core::math::choice::Choice;
use m16ib_core::{io::csv, Result};

use crate::args::{choice, BagArgs, DrivesArgs, LimitsArgs, RobotArgs, VisualArgs};
use crate::motion_input::read_input;
use crate::outputs;
use crate::robot_arg::load_robot;
use crate::verdict;

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct DynamicsArgs {
    /// The trajectory: a .trj file (the report's format), or a .csv as `lift` writes it.
    #[arg(long, value_name = "FILE", required_unless_present = "bag", conflicts_with = "bag")]
    pub trj: Option<PathBuf>,
    #[command(flatten)]
    pub bag: BagArgs,
    #[command(flatten)]
    pub robot: RobotArgs,
    /// How joint rates and accelerations are obtained from the samples [default: `central`;
    /// with --bag, `file` when the plan gives velocities and accelerations].
    #[arg(long, value_parser = choice::<SampleRates>())]
    pub rates: Option<SampleRates>,
    /// Output folder (created if needed); receives STEM.csv, STEM.mcap, STEM.layout.json and plots/ (STEM: the input file's stem).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    #[command(flatten)]
    pub limits: LimitsArgs,
    #[command(flatten)]
    pub drives: DrivesArgs,
    #[command(flatten)]
    pub visuals: VisualArgs,
}

pub fn run(a: &DynamicsArgs) -> Result<ExitCode> {
    let started = Instant::now();
    let (robot, preset) = load_robot(&a.robot, a.limits.strict)?;
    let payload_kg = crate::robot_arg::payload(&a.robot)?.mass;
    let limits = verdict::load(&a.limits, &robot)?;
    let drives = verdict::load_drives(&a.drives)?;
    let input = read_input(a.trj.as_deref(), "trj", &a.bag, &robot, read_trajectory)?;
    let stem = input.stem.clone();
    let target_name = PathBuf::from(format!("{stem}.csv"));
    let rates = a.rates.unwrap_or(if a.bag.bag.is_some() { input.default_rates() } else { SampleRates::Central });
    let traj = dynamics(&robot, &input.traj, rates)?;
    let measured = &input.measured;
    let (traj, summary, json) =
        verdict::summarise_measured(&robot, &limits, traj, drives.as_ref(), &a.drives, "dynamics", measured)?;
    let computed = started.elapsed();

    let files = vec![
        (target_name.display().to_string(), csv::to_csv_string_with_measured(&traj, measured).into_bytes()),
        (format!("{stem}.summary.json"), json.into_bytes()),
    ];
    let extra = if measured.is_empty() || a.visuals.no_plots {
        Vec::new()
    } else {
        vec![m16ib_viz::measured_torque_figure(&robot, &traj, measured)?]
    };
    let run = outputs::Run::judged(&robot, &traj, &summary, drives.as_ref(), extra, &a.visuals)?;
    let written = outputs::write_run(&a.out, &stem, files, &run, &a.visuals)?;

    say!(
        "m16ib dynamics: {}, {} kg, dt {} s, {} rates{}",
        input.label,
        payload_kg,
        traj.dt,
        rates.name(),
        a.robot
            .chain
            .urdf
            .as_ref()
            .filter(|_| preset.is_none())
            .map(|p| format!(", robot '{}' from {}", robot.names().robot, p.display()))
            .unwrap_or_default()
    );
    say_raw!("{summary}");
    let code = verdict::report(&a.limits, &limits, &summary);
    outputs::say_written(written, &a.visuals, started, computed, "computing")?;
    Ok(code)
}

//! `m16ib identify`: the payload a robot carried along a log of joint angles and
//! measured torques ([`m16ib_core::jobs::identify`]), with error bars, as
//! `DIR/STEM.payload.json`.

use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use m16ib_core::jobs::dynamics::{dynamics, read_trajectory, SampleRates};
use m16ib_core::jobs::identify::{identification_rates, identify_payload, to_json_string, IdentifySpec};
use m16ib_core::math::choice::Choice;
use m16ib_core::model::inertia::{inertia_entries, INERTIA_ENTRIES};
use m16ib_core::{Error, Result};

use crate::args::{choice, finite_f64, BagArgs, ChainArgs, RobotArgs};
use crate::motion_input::read_input;
use crate::outputs;
use crate::robot_arg::load_robot;

#[derive(Debug, Args)]
pub struct IdentifyArgs {
    /// The log: a CSV with columns t, q1…q6 and tau1…tau6, the torques measured (N·m, joint
    /// side), sampled uniformly; qd1…qd6 and qdd1…qdd6 optional; in any order (lift.csv's names).
    #[arg(long, value_name = "FILE.csv", required_unless_present = "bag", conflicts_with = "bag")]
    pub log: Option<PathBuf>,
    /// A ROS 2 bag instead of the CSV: a sensor_msgs/JointState stream whose effort holds the
    /// measured torques (with --topic, --resample as for `dynamics --bag`).
    #[command(flatten)]
    pub bag: BagArgs,
    /// The robot, modelled without the payload.
    #[command(flatten)]
    pub chain: ChainArgs,
    /// Joint rates and accelerations: the log's own qd and qdd columns (`file`), or derived
    /// from its angles (`central`: fourth-order central differences here, on its own times,
    /// which amplify noise in q)
    /// [default: `file` when the log has qd and qdd, else `central`].
    #[arg(long, value_parser = choice::<SampleRates>())]
    pub rates: Option<SampleRates>,
    /// Also estimate each joint's viscous and Coulomb friction.
    #[arg(long)]
    pub friction: bool,
    /// The payload's mass when it is known (kg): only its centre of mass and inertia are estimated.
    #[arg(long, value_name = "KG", value_parser = finite_f64, allow_hyphen_values = true)]
    pub known_mass: Option<f64>,
    /// Also write an estimate that no real body has (STEM.payload.json with "physical": false,
    /// which --payload refuses), for inspection; without it such an estimate is an error.
    #[arg(long)]
    pub keep_unphysical: bool,
    /// Output folder (created if needed); receives STEM.payload.json.
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
}

pub fn run(a: &IdentifyArgs) -> Result<ExitCode> {
    let started = Instant::now();
    let robot_args =
        RobotArgs { chain: a.chain.clone(), mass: 0.0, payload_com: None, payload_inertia: None, payload_file: None };
    let (robot, _) = load_robot(&robot_args, false)?;
    let input = read_input(a.log.as_deref(), "log", &a.bag, &robot, read_trajectory)?;
    let stem = input.stem.clone();
    let rates = a.rates.unwrap_or(input.default_rates());
    let mut log = input.traj;
    if a.bag.bag.is_some() {
        if input.measured.len() != log.len() {
            return Err(Error::invalid(
                "bag",
                &input.label,
                "has no effort in its joint states: the measured torques are needed (a JointState stream with effort)",
            ));
        }
        log.tau = input.measured;
    } else if log.tau.len() != log.len() {
        return Err(Error::invalid(
            "log",
            input.path.display(),
            "has no tau1…tau6 columns: the measured torques are needed",
        ));
    }
    if rates != SampleRates::Given {
        eprintln!(
            "warning: the joint rates and accelerations are derived from the logged angles ({} differences): \
             noise in q is amplified by 1/dt and 1/dt²; log qd and qdd, or filter q, when the estimate scatters",
            if rates == SampleRates::Central { "fourth-order central" } else { rates.name() }
        );
    }
    if rates == SampleRates::Central {
        let (qd, qdd) = identification_rates(&log.q, &log.t)?;
        (log.qd, log.qdd) = (qd, qdd);
    }
    let rated = dynamics(&robot, &log, if rates == SampleRates::Central { SampleRates::Given } else { rates })?;
    let spec = IdentifySpec { friction: a.friction, known_mass: a.known_mass };
    let e = identify_payload(&robot, &rated.q, &rated.qd, &rated.qdd, &log.tau, &spec)?;
    let json = to_json_string(&e, &robot)?;
    let computed = started.elapsed();
    say!(
        "m16ib identify: {}, {} samples at dt {} s, {} rates, robot '{}' without payload",
        input.label,
        e.samples,
        log.dt,
        rates.name(),
        robot.names().robot
    );
    let i = &e.inertia;
    say!(
        "mass            {:12.6} ± {:.6} kg{}",
        e.mass,
        e.mass_std,
        if a.known_mass.is_some() { " (given)" } else { "" }
    );
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        say!("com {axis}           {:12.6} ± {:.6} m", e.com[k], e.com_std[k]);
    }
    for (k, (name, v)) in INERTIA_ENTRIES.iter().zip(inertia_entries(i)).enumerate() {
        say!("inertia {name}     {v:12.6} ± {:.6} kg·m² (about the centre of mass, F7 axes)", e.inertia_std[k]);
    }
    if let Some(f) = e.friction {
        for (j, v) in f.iter().enumerate() {
            say!(
                "joint {} friction: viscous {:.6} ± {:.6} N·m·s/rad, Coulomb {:.6} ± {:.6} N·m",
                j + 1,
                v[0],
                v[2],
                v[1],
                v[3]
            );
        }
    }
    say!(
        "condition number {:.4e}; residual RMS (N·m) {}",
        e.condition_number,
        e.residual_rms.iter().map(|r| format!("{r:.4}")).collect::<Vec<_>>().join(" ")
    );
    if e.physical {
        say!("a physical body: use it with --payload {}", a.out.join(format!("{stem}.payload.json")).display());
        let list = |v: &[f64]| v.iter().map(ToString::to_string).collect::<Vec<_>>().join(",");
        say!(
            "  (or as --mass {} --payload-com {} --payload-inertia {})",
            e.mass,
            list(e.com.as_slice()),
            list(&inertia_entries(i))
        );
    } else {
        say!("no real body has these parameters: {}", e.violations.join("; "));
        if !a.keep_unphysical {
            let known = if a.known_mass.is_some() { "a --known-mass that is not the payload's, " } else { "" };
            return Err(Error::invalid(
                if a.bag.bag.is_some() { "bag" } else { "log" },
                input.path.display(),
                format!(
                    "gives an estimate no real body has (above), by more than three standard deviations: {known}\
                     torques of another sign convention (the motors' side, or negated), a robot model that is not \
                     the arm's, or rates derived from noisy angles; nothing is written (--keep-unphysical writes it, \
                     with \"physical\": false)"
                ),
            ));
        }
    }
    let written = outputs::write_files(&a.out, &[(format!("{stem}.payload.json"), json.into_bytes())], &[])?;
    outputs::say_paths(&written, started, computed, "identifying");
    Ok(ExitCode::SUCCESS)
}

//! Command-line arguments.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// Plan a FANUC M-16iB motion and report every joint motor's torque.
#[derive(Debug, Parser)]
#[command(name = "m16ib", version, about, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Lift a payload along a straight line (the report's task) and compute the joint torques.
    Lift(LiftArgs),
    /// Compute the joint torques of a trajectory file (.trj, or the CSV `lift` writes) and check its limits.
    Dynamics(DynamicsArgs),
}

/// `--limits` and `--strict`, shared by `lift` and `dynamics`.
#[derive(Debug, Args)]
pub struct LimitsArgs {
    /// JSON file of joint limits (keys angle_min_deg, angle_max_deg, speed_deg_s,
    /// acceleration_deg_s2, torque_nm; six values or null each) overriding the defaults
    /// (the report's joint ranges, the FANUC joint speeds).
    #[arg(long, value_name = "FILE")]
    pub limits: Option<PathBuf>,
    /// Exit with code 3 when a limit is exceeded (the outputs are still written).
    #[arg(long)]
    pub strict: bool,
}

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct DynamicsArgs {
    /// The trajectory: a .trj file (the report's format), or a .csv as `lift` writes it.
    #[arg(long, value_name = "FILE")]
    pub trj: PathBuf,
    /// Payload mass (kg), a point mass at the flange.
    #[arg(long, value_name = "KG", default_value_t = 2.0, value_parser = finite_f64)]
    pub mass: f64,
    /// How joint rates and accelerations are obtained from the samples.
    #[arg(long, value_enum, default_value_t = SampleRatesArg::Central)]
    pub rates: SampleRatesArg,
    /// Output folder (created if needed); receives <file stem>.csv.
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    #[command(flatten)]
    pub limits: LimitsArgs,
}

/// `dynamics --rates` choices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SampleRatesArg {
    /// Second-order central differences, second-order one-sided at both ends.
    Central,
    /// Backward differences (the report's Annex), first order.
    Backward,
    /// Backward differences and a 4-tap moving average (as the report plots them).
    BackwardFiltered,
    /// The qd and qdd columns of the input CSV.
    File,
}

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct LiftArgs {
    /// Payload mass (kg), a point mass at the flange.
    #[arg(long, value_name = "KG", default_value_t = 2.0, value_parser = finite_f64)]
    pub mass: f64,
    /// Distance travelled (m).
    #[arg(long, value_name = "M", default_value_t = 0.2, value_parser = finite_f64)]
    pub height: f64,
    /// Duration of the motion (s).
    #[arg(long, value_name = "S", default_value_t = 10.0, value_parser = finite_f64)]
    pub time: f64,
    /// Sample period (s); must divide --time into whole steps.
    #[arg(long, value_name = "S", default_value_t = 0.04, value_parser = finite_f64)]
    pub dt: f64,
    /// Start point of the flange origin in the base frame (m).
    #[arg(long, value_name = "X,Y,Z", default_value = "-0.2,0.6,0.38", value_parser = vec3)]
    pub start: [f64; 3],
    /// Direction of motion in the base frame (normalised).
    #[arg(long, value_name = "X,Y,Z", default_value = "0,0,1", value_parser = vec3)]
    pub direction: [f64; 3],
    /// How joint rates and accelerations are obtained.
    #[arg(long, value_enum, default_value_t = Rates::Exact)]
    pub rates: Rates,
    /// Output folder (created if needed).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    #[command(flatten)]
    pub limits: LimitsArgs,
    /// Do not write lift.mcap and lift.layout.json (the Foxglove log and layout).
    #[arg(long)]
    pub no_mcap: bool,
    /// Do not write the PNG figures in plots/.
    #[arg(long)]
    pub no_plots: bool,
}

/// `--rates` choices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Rates {
    /// θ̇ = J⁻¹ẋ, θ̈ = J⁻¹(ẍ − J̇θ̇), exact on the path.
    Exact,
    /// Backward differences of the IK samples (the report's Annex).
    FiniteDifference,
    /// Backward differences and a 4-tap moving average (as the report plots them).
    FiniteDifferenceFiltered,
}

/// An f64 that is not NaN or infinite.
fn finite_f64(s: &str) -> Result<f64, String> {
    let x: f64 = s.trim().parse().map_err(|_| format!("'{s}' is not a number"))?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("'{s}' is not a finite number"))
    }
}

/// Three comma-separated finite numbers.
fn vec3(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(format!("'{s}' is not three comma-separated numbers X,Y,Z"));
    }
    let mut v = [0.0; 3];
    for (x, p) in v.iter_mut().zip(parts) {
        *x = finite_f64(p)?;
    }
    Ok(v)
}

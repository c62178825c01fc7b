//! Command-line arguments.

use std::net::{SocketAddr, ToSocketAddrs};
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
    /// Write the URDF of the built-in M-16iB model, or of --robot (for Pinocchio, MuJoCo, PyBullet, RViz).
    Urdf(UrdfArgs),
    /// Apply a trajectory's torques to the arm (forward dynamics, RK4) under a PD loop and
    /// report how closely it follows the plan.
    Simulate(SimulateArgs),
    /// The fastest motion along a trajectory's path under the speed, acceleration and torque
    /// limits (and the motors', with --drives): time-optimal parameterisation by TOPP-RA.
    Retime(RetimeArgs),
    /// Every inverse kinematics solution of a flange pose (closed form), named by its FANUC
    /// configuration ("N U T, 0, 0, 0").
    Ik(IkArgs),
    /// Print a robot's model as m16ib reads it (a preset, a DH robot file or a URDF): its chain,
    /// joint ranges and speeds, link masses, centres of mass and inertias, and any inertia that
    /// no real body has.
    Robot(RobotShowArgs),
    /// The lift's envelope: `lift` at every point of a payload × height × time grid (on every
    /// core), one row per point in DIR/sweep.csv, and heat maps of feasibility and peak torque.
    Sweep(SweepArgs),
}

/// `m16ib ik`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct IkArgs {
    /// The flange pose in the base frame, as on a FANUC pendant: position X,Y,Z and the angles
    /// W,P,R about the base's fixed x, y, z axes (orientation Rz(R)·Ry(P)·Rx(W)).
    #[arg(long, value_name = "X,Y,Z,W,P,R", value_parser = xyzwpr, allow_hyphen_values = true)]
    pub pose: [f64; 6],
    /// Units of --pose and of the printed angles: mm and degrees (as on the pendant), or m and rad.
    #[arg(long, value_enum, default_value_t = IkUnits::MmDeg)]
    pub units: IkUnits,
    #[command(flatten)]
    pub robot: RobotArgs,
}

/// `ik --units` choices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum IkUnits {
    /// Millimetres and degrees.
    MmDeg,
    /// Metres and radians.
    MRad,
}

#[derive(Debug, Args)]
pub struct RobotShowArgs {
    /// The robot to print: a URDF file, a DH robot file (.json) or a built-in robot's name.
    #[arg(long, value_name = "FILE|NAME")]
    pub show: PathBuf,
    /// With a URDF: the link the chain starts from.
    #[arg(long, value_name = "LINK")]
    pub base_link: Option<String>,
    /// With a URDF: the link whose frame is the flange F_7.
    #[arg(long, value_name = "LINK")]
    pub tip_link: Option<String>,
}

/// `--robot`, `--base-link`, `--tip-link` and `--mass`, shared by `lift`, `dynamics` and `simulate`.
#[derive(Debug, Args)]
pub struct RobotArgs {
    /// The robot: a URDF file with a chain of six revolute/continuous joints from its root
    /// link to its tip link, a DH robot file (.json: its DH table, standard or modified, and
    /// link inertias; see examples/robots/m16ib.json), or the name of a built-in robot (default: the report's M-16iB,
    /// `m16ib`; the others are listed in m16ib_core::presets).
    #[arg(long = "robot", value_name = "FILE.urdf|FILE.json|NAME")]
    pub urdf: Option<PathBuf>,
    /// With a URDF --robot: the link the chain starts from (default: the file's root link).
    #[arg(long, value_name = "LINK", requires = "urdf")]
    pub base_link: Option<String>,
    /// With a URDF --robot: the link whose frame is the flange F_7 (default: the leaf behind
    /// the most joints; `tool0` wins a tie).
    #[arg(long, value_name = "LINK", requires = "urdf")]
    pub tip_link: Option<String>,
    /// Payload mass (kg), at the flange (F_7; a URDF robot's tip link) or at --payload-com,
    /// added to whatever the URDF already carries there (one rigid body).
    #[arg(long, value_name = "KG", default_value_t = 2.0, value_parser = finite_f64, allow_hyphen_values = true)]
    pub mass: f64,
    /// The payload's centre of mass from the flange origin O_7, in the flange frame F_7 (m)
    /// [default: 0,0,0, a point mass at the flange].
    #[arg(long, value_name = "X,Y,Z", value_parser = vec3, allow_hyphen_values = true)]
    pub payload_com: Option<[f64; 3]>,
    /// The payload's inertia about its centre of mass, in F_7 axes (kg·m²): the diagonal, and
    /// optionally the products IXY,IXZ,IYZ (the tensor's off-diagonal entries, = −∫xy dm …)
    /// [default: 0, a point mass].
    #[arg(long, value_name = "IXX,IYY,IZZ[,IXY,IXZ,IYZ]", value_parser = inertia6, allow_hyphen_values = true)]
    pub payload_inertia: Option<[f64; 6]>,
}

/// `--no-mcap`, `--no-plots` and the live view, shared by `lift`, `dynamics`, `simulate` and `retime`.
#[derive(Debug, Args)]
pub struct VisualArgs {
    /// Do not write the Foxglove log and layout (STEM.mcap, STEM.layout.json).
    #[arg(long)]
    pub no_mcap: bool,
    /// Do not write the PNG figures in plots/.
    #[arg(long)]
    pub no_plots: bool,
    /// After writing the outputs, serve the motion live to the Foxglove app (Open connection →
    /// Foxglove WebSocket) on HOST:PORT (default 127.0.0.1:8765; port 0: any free port), played
    /// when a viewer subscribes, again and again until Ctrl-C.
    #[arg(long, value_name = "HOST:PORT", num_args = 0..=1, default_missing_value = "127.0.0.1:8765",
          value_parser = parse_live)]
    pub live: Option<SocketAddr>,
    /// With --live: play X times faster than the sample times.
    #[arg(long, value_name = "X", default_value_t = 1.0, requires = "live")]
    pub speed: f64,
    /// With --live: exit after one playback.
    #[arg(long, requires = "live")]
    pub once: bool,
}

/// `--live HOST:PORT`: the first address HOST resolves to.
fn parse_live(s: &str) -> Result<SocketAddr, String> {
    let mut addresses = s.to_socket_addrs().map_err(|e| format!("not a HOST:PORT address ({e})"))?;
    addresses.next().ok_or_else(|| format!("{s} resolves to no address"))
}

/// `--limits` and `--strict`, shared by `lift` and `dynamics`.
#[derive(Debug, Args)]
pub struct LimitsArgs {
    /// JSON file of joint limits (keys angle_min_deg, angle_max_deg, speed_deg_s,
    /// acceleration_deg_s2, torque_nm; six values or null each) overriding the defaults
    /// (the report's joint ranges, the FANUC joint speeds).
    #[arg(long, value_name = "FILE")]
    pub limits: Option<PathBuf>,
    /// Exit with code 3 when a limit is exceeded (the outputs are still written), and refuse
    /// (exit 2, before anything is written) a robot or payload whose inertia no real body has.
    #[arg(long)]
    pub strict: bool,
}

/// `--drives` and `--dwell`, shared by `lift` and `dynamics`.
#[derive(Debug, Args)]
pub struct DrivesArgs {
    /// JSON file of the six drive trains, motor side, SI (keys gear_ratio, efficiency,
    /// rotor_inertia_kgm2, viscous_nms_per_rad, coulomb_nm, rated_torque_nm, peak_torque_nm,
    /// max_speed_rpm; six values each): adds each motor's torque and speed to the outputs and
    /// sizes the motors (peak and RMS torque, speed) in the summary.
    #[arg(long, value_name = "FILE")]
    pub drives: Option<PathBuf>,
    /// With --drives: seconds spent holding the final pose after the motion, for the RMS
    /// torque of the duty cycle (the holding torque is computed at the final pose).
    #[arg(long, value_name = "S", default_value_t = 0.0, value_parser = finite_f64, allow_hyphen_values = true, requires = "drives")]
    pub dwell: f64,
}

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct DynamicsArgs {
    /// The trajectory: a .trj file (the report's format), or a .csv as `lift` writes it.
    #[arg(long, value_name = "FILE")]
    pub trj: PathBuf,
    #[command(flatten)]
    pub robot: RobotArgs,
    /// How joint rates and accelerations are obtained from the samples.
    #[arg(long, value_enum, default_value_t = SampleRatesArg::Central)]
    pub rates: SampleRatesArg,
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
pub struct SimulateArgs {
    /// The plan: a CSV with the columns `m16ib lift` or `m16ib dynamics` writes (t, q, qd, qdd, tau).
    #[arg(long, value_name = "FILE.csv")]
    pub csv: PathBuf,
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Proportional gains K_p (N·m/rad), one per joint (default: each joint critically damped
    /// at 10 Hz with its own inertia M_ii at the first sample).
    #[arg(long, value_name = "K1,…,K6", value_parser = vec6, allow_hyphen_values = true, conflicts_with = "open_loop")]
    pub kp: Option<[f64; 6]>,
    /// Derivative gains K_d (N·m·s/rad), one per joint (default: as for --kp).
    #[arg(long, value_name = "D1,…,D6", value_parser = vec6, allow_hyphen_values = true, conflicts_with = "open_loop")]
    pub kd: Option<[f64; 6]>,
    /// No feedback: the planned torques alone.
    #[arg(long)]
    pub open_loop: bool,
    /// RK4 steps per sample interval of the plan.
    #[arg(long, value_name = "N", default_value_t = 10)]
    pub substeps: usize,
    /// JSON drives file (as for `lift --drives`): each rotor's inertia N²·J_m joins the arm's
    /// mass matrix, and its torque N²·J_m·q̈ the plan's feed-forward.
    #[arg(long, value_name = "FILE")]
    pub drives: Option<PathBuf>,
    /// Output folder (created if needed); receives STEM.sim.csv, STEM.sim.mcap,
    /// STEM.sim.layout.json and plots/STEM.sim_*.png (STEM: the plan file's stem).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    #[command(flatten)]
    pub visuals: VisualArgs,
}

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct RetimeArgs {
    /// The path: a .trj file or a CSV as `lift` writes it; its joint samples, interpolated
    /// by a natural cubic spline at chord-length knots.
    #[arg(long, value_name = "FILE")]
    pub trj: PathBuf,
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Grid intervals of TOPP-RA (default: doubled from 100 until the duration changes by
    /// less than 0.1 %).
    #[arg(long, value_name = "N")]
    pub grid: Option<usize>,
    /// Largest sample period of the output (s) [default: the input's].
    #[arg(long, value_name = "S", value_parser = finite_f64, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// Output folder (created if needed); receives STEM.retimed.csv, .trj, .summary.json,
    /// .mcap, .layout.json and plots/ (STEM: the input file's stem).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    #[command(flatten)]
    pub limits: LimitsArgs,
    #[command(flatten)]
    pub drives: DrivesArgs,
    #[command(flatten)]
    pub visuals: VisualArgs,
}

#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct UrdfArgs {
    /// The robot to convert: a DH robot file (.json), a URDF or a built-in robot's name
    /// [default: the built-in M-16iB].
    #[arg(long, value_name = "FILE.json|NAME")]
    pub robot: Option<PathBuf>,
    /// Payload mass (kg), a point mass rigidly attached at tool0 (the report's F_7).
    #[arg(long, value_name = "KG", default_value_t = 0.0, value_parser = finite_f64, allow_hyphen_values = true)]
    pub mass: f64,
    /// Output file (written atomically); standard output when absent.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// The straight-line task's sampling, start, direction and IK start guess (`lift` and `sweep`).
#[derive(Debug, Args)]
pub struct PathArgs {
    /// Sample period (s); must divide --time (every --time of a sweep) into whole steps.
    #[arg(long, value_name = "S", default_value_t = 0.04, value_parser = finite_f64, allow_hyphen_values = true)]
    pub dt: f64,
    /// Start point of the flange origin in the base frame (m) [default: the robot's task; for
    /// the built-in M-16iB the report's -0.2,0.6,0.38].
    #[arg(long, value_name = "X,Y,Z", value_parser = vec3, allow_hyphen_values = true)]
    pub start: Option<[f64; 3]>,
    /// Direction of motion in the base frame (normalised).
    #[arg(long, value_name = "X,Y,Z", default_value = "0,0,1", value_parser = vec3, allow_hyphen_values = true)]
    pub direction: [f64; 3],
    /// IK start guess for the first path point (rad); the default is the report's t0, meant
    /// for the built-in model (give your own for a URDF robot).
    #[arg(long, value_name = "Q1,…,Q6", value_parser = vec6, allow_hyphen_values = true)]
    pub q0: Option<[f64; 6]>,
}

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
    #[arg(long, value_enum, default_value_t = Rates::Exact)]
    pub rates: Rates,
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

/// `m16ib sweep`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct SweepArgs {
    /// Payload masses (kg): a list `a,b,c` or a range `start:stop:step` (stop included when it
    /// falls on the grid).
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    pub mass: String,
    /// Heights (m): a list or a range, as --mass.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    pub height: String,
    /// Durations (s): a list or a range, as --mass; or `min`: the shortest duration at each
    /// payload and height (as `lift --time min`).
    #[arg(long, value_name = "SPEC|min", allow_hyphen_values = true)]
    pub time: String,
    #[command(flatten)]
    pub path: PathArgs,
    /// The robot, as for `lift --robot`.
    #[arg(long = "robot", value_name = "FILE.urdf|FILE.json|NAME")]
    pub urdf: Option<PathBuf>,
    /// With a URDF --robot: the link the chain starts from.
    #[arg(long, value_name = "LINK", requires = "urdf")]
    pub base_link: Option<String>,
    /// With a URDF --robot: the link whose frame is the flange F_7.
    #[arg(long, value_name = "LINK", requires = "urdf")]
    pub tip_link: Option<String>,
    /// The payload's centre of mass in F_7 (m), as for `lift`.
    #[arg(long, value_name = "X,Y,Z", value_parser = vec3, allow_hyphen_values = true)]
    pub payload_com: Option<[f64; 3]>,
    /// The payload's inertia about its centre of mass (kg·m²), as for `lift`.
    #[arg(long, value_name = "IXX,IYY,IZZ[,IXY,IXZ,IYZ]", value_parser = inertia6, allow_hyphen_values = true)]
    pub payload_inertia: Option<[f64; 6]>,
    /// JSON limits file, as for `lift --limits`.
    #[arg(long, value_name = "FILE")]
    pub limits: Option<PathBuf>,
    #[command(flatten)]
    pub drives: DrivesArgs,
    /// Threads [default: every core].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub jobs: Option<u32>,
    /// Output folder (created if needed); receives sweep.csv and plots/sweep_*.png.
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    /// Do not write the heat maps.
    #[arg(long)]
    pub no_plots: bool,
}

/// `lift --profile` choices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Profile {
    /// The report's s(t) = t/T − sin(2πt/T)/(2π) over --time.
    Cycloid,
    /// The time-optimal timing under the limits (TOPP-RA along the exact line).
    Optimal,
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

/// An f64 that is not NaN or infinite.
fn finite_f64(s: &str) -> Result<f64, String> {
    let x: f64 = s.trim().parse().map_err(|_| format!("'{s}' is not a number"))?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("'{s}' is not a finite number"))
    }
}

/// N comma-separated finite numbers.
fn vector<const N: usize>(s: &str, shape: &str) -> Result<[f64; N], String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != N {
        return Err(format!("'{s}' is not {N} comma-separated numbers {shape}"));
    }
    let mut v = [0.0; N];
    for (x, p) in v.iter_mut().zip(parts) {
        *x = finite_f64(p)?;
    }
    Ok(v)
}

/// Three comma-separated finite numbers.
fn vec3(s: &str) -> Result<[f64; 3], String> {
    vector(s, "X,Y,Z")
}

/// A pose: six comma-separated finite numbers.
fn xyzwpr(s: &str) -> Result<[f64; 6], String> {
    vector(s, "X,Y,Z,W,P,R")
}

/// An inertia tensor's `IXX,IYY,IZZ[,IXY,IXZ,IYZ]` (products 0 when only three are given).
fn inertia6(s: &str) -> Result<[f64; 6], String> {
    if s.split(',').count() == 3 {
        vector::<3>(s, "IXX,IYY,IZZ").map(|[a, b, c]| [a, b, c, 0.0, 0.0, 0.0])
    } else {
        vector(s, "IXX,IYY,IZZ[,IXY,IXZ,IYZ] (three or six)")
    }
}

/// Six comma-separated finite numbers.
fn vec6(s: &str) -> Result<[f64; 6], String> {
    vector(s, "Q1,Q2,Q3,Q4,Q5,Q6")
}

//! The motion a command reads: its trajectory file, or a ROS 2 bag (`--bag`, `--topic`,
//! `--index`, `--resample`; [`m16ib_ros2::read`]), with what the bag says beside it (the
//! measured torques of a recorded stream) and the stem its outputs are named after.

use std::path::Path;

use m16ib_core::jobs::dynamics::SampleRates;
use m16ib_core::timing::differentiate::is_uniform;
use m16ib_core::timing::resample::resample;
use m16ib_core::{io::csv::TIME_TOLERANCE, Error, Result, Robot, Trajectory};
use m16ib_ros2::{read_bag, BagSpec, Kind};
use nalgebra::Vector6;

use crate::args::BagArgs;
use crate::outputs;

/// What was read.
pub struct Input {
    /// The samples (t, q; qd and qdd when the source gives them).
    pub traj: Trajectory,
    /// A recorded stream's `effort`: the measured joint torques (empty without).
    pub measured: Vec<Vector6<f64>>,
    /// The outputs' stem: the file's (the bag folder's) stem.
    pub stem: String,
    /// What was read, for the first printed line.
    pub label: String,
    /// The path read.
    pub path: std::path::PathBuf,
    /// Whether the samples are uniform in time.
    pub uniform: bool,
}

impl Input {
    /// How the samples are differentiated by default where the input decides (a bag's plan,
    /// identify's log): their own rates when they have velocities and accelerations, else
    /// central differences.
    pub fn default_rates(&self) -> SampleRates {
        let n = self.traj.len();
        if self.traj.qd.len() == n && self.traj.qdd.len() == n {
            SampleRates::Given
        } else {
            SampleRates::Central
        }
    }
}

/// The input of `file` (read by `read`, named `--flag`), or of the bag of `bag`, for `robot`'s
/// joints. Notes on standard error the joints ignored, uneven samples and a resampling.
pub fn read_input(
    file: Option<&Path>,
    flag: &'static str,
    bag: &BagArgs,
    robot: &Robot,
    read: impl Fn(&Path) -> Result<Trajectory>,
) -> Result<Input> {
    let Some(path) = bag.bag.as_deref() else {
        // (clap's `requires` does not hold across the flattened group: checked here.)
        let given =
            [("topic", bag.topic.is_some()), ("index", bag.index.is_some()), ("resample", bag.resample.is_some())];
        if let Some((name, _)) = given.iter().find(|(_, g)| *g) {
            return Err(Error::invalid(name, "(given)", "is a --bag option: give the bag with --bag FILE.mcap"));
        }
        let path =
            file.ok_or_else(|| Error::invalid(flag, "(none)", "give the input file, or a ROS 2 bag with --bag"))?;
        let traj = read(path)?;
        outputs::protect_input(path);
        let uniform = true;
        return Ok(Input {
            traj,
            measured: Vec::new(),
            stem: outputs::stem_of(path, flag)?,
            label: path.display().to_string(),
            path: path.to_path_buf(),
            uniform,
        });
    };
    let spec = BagSpec { topic: bag.topic.as_deref(), index: bag.index };
    let m = read_bag(path, &robot.names().joints, &spec)?;
    outputs::protect_input(path);
    if path.is_dir() {
        for entry in std::fs::read_dir(path).into_iter().flatten().flatten() {
            outputs::protect_input(&entry.path());
        }
    }
    if let (Some(i), None) = (bag.index, m.plan) {
        return Err(Error::invalid(
            "index",
            i,
            format!("picks a plan on a trajectory topic; {} is a stream of joint states", m.topic),
        ));
    }
    if !m.ignored_joints.is_empty() {
        eprintln!(
            "warning: --bag {}: joints the robot '{}' lacks are ignored: {}",
            path.display(),
            robot.names().robot,
            m16ib_ros2::read::short_list(&m.ignored_joints)
        );
    }
    let what = match (m.kind, m.plan) {
        (Kind::JointState, _) => format!("{} joint states", m.traj.len()),
        (_, Some((i, n))) => format!("plan {i} of {n}, {} points", m.traj.len()),
        (_, None) => format!("{} points", m.traj.len()),
    };
    let mut label = format!("{}, topic {} ({}, {what})", path.display(), m.topic, m.kind.type_name());
    let (mut traj, mut measured) = (m.traj, m.effort);
    let mut uniform = is_uniform(&traj.t, traj.dt, TIME_TOLERANCE);
    if let Some(dt) = bag.resample {
        let (t, e) = resample(&traj, &measured, dt)?;
        (traj, measured) = (t, e);
        uniform = true;
        label += &format!(", resampled at dt {dt} s (natural cubic spline in time)");
    } else if !uniform {
        label += ", uneven samples (rates by the uneven-grid stencils)";
    }
    let stem = outputs::stem_of(path, "bag")?;
    Ok(Input { traj, measured, stem, label, path: path.to_path_buf(), uniform })
}

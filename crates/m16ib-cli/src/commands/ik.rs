//! `m16ib ik`: every closed-form IK solution of a flange pose, one line each,
//! named by its FANUC configuration.

use clap::{Args, ValueEnum};
use std::process::ExitCode;

use m16ib_core::kinematics::configuration::pose_from_xyzwpr;
use m16ib_core::kinematics::ik_closed::ClosedSolution;
use m16ib_core::math::consts::{MAX_ANGLE, MAX_LENGTH};
use m16ib_core::math::error::Number;
use m16ib_core::{Error, Result};

use crate::args::{xyzwpr, RobotArgs};
use crate::robot_arg::load_kinematics;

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

pub fn run(a: &IkArgs) -> Result<ExitCode> {
    let (robot, _) = load_kinematics(&a.robot)?;
    let [x, y, z, w, p, r] = a.pose;
    // Angles printed to 1e-4° or 1e-6 rad.
    let (length, angle, decimals, unit) = match a.units {
        IkUnits::MmDeg => (1e-3, 1f64.to_radians(), 4, "mm, deg"),
        IkUnits::MRad => (1.0, 1.0, 6, "m, rad"),
    };
    let (xyz, wpr) = ([x * length, y * length, z * length], [w * angle, p * angle, r * angle]);
    // Bounded as every length and angle input is (m16ib_core::math::consts).
    if xyz.iter().any(|v| v.abs() > MAX_LENGTH) || wpr.iter().any(|v| v.abs() > MAX_ANGLE) {
        return Err(Error::invalid(
            "pose",
            a.pose.map(|v| Number(v).to_string()).join(","),
            format!("each position within ±{MAX_LENGTH} m and each angle within ±{MAX_ANGLE} rad"),
        ));
    }
    let target = pose_from_xyzwpr(xyz, wpr);
    let sols = robot.ik_all(&target)?;
    say!(
        "m16ib ik: robot '{}', pose {x}, {y}, {z}, {w}, {p}, {r} ({unit}): {} solutions",
        robot.names().robot,
        sols.len()
    );
    say!(
        "{:<16}{:>11}{:>11}{:>11}{:>11}{:>11}{:>11}  {:<15}singular",
        "config",
        "J1",
        "J2",
        "J3",
        "J4",
        "J5",
        "J6",
        "limits"
    );
    for s in &sols {
        say!("{}", line(s, angle, decimals));
    }
    Ok(ExitCode::SUCCESS)
}

/// One solution: configuration, the six angles (in units of `angle` rad, to `decimals`
/// places), limits, singularity.
fn line(s: &ClosedSolution, angle: f64, decimals: i32) -> String {
    // Rounded first, so that no "-0.0000" appears.
    let scale = 10f64.powi(decimals);
    let q: Vec<String> =
        s.q.iter()
            .map(|x| format!("{:>11.*}", decimals as usize, ((x / angle) * scale).round() / scale + 0.0))
            .collect();
    let limits = s.out_of_range.map_or("within".to_string(), |j| format!("J{j} out"));
    let singular = s.singular.map_or("no", |x| x.as_str());
    format!("{:<16}{}  {limits:<15}{singular}", s.configuration.to_string(), q.concat())
}

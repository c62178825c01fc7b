//! `m16ib robot --show FILE|NAME`: the model as m16ib reads it.

use clap::Args;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use m16ib_core::model::inertia::inertia_entries;
use m16ib_core::model::inertia::{Inertial, PHYSICAL_TOLERANCE};
use m16ib_core::{Error, Kinematics, Payload, Pose, Result, Robot, NJ};

use crate::robot_arg::robot_from;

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

pub fn run(a: &RobotShowArgs) -> Result<ExitCode> {
    // The robot is named by --show here, not --robot.
    let (robot, preset) =
        robot_from(Some(&a.show), a.base_link.as_deref(), a.tip_link.as_deref(), Payload::point(0.0)?).map_err(
            |e| match e {
                Error::InvalidParameter { name: "robot", value, reason } => {
                    Error::InvalidParameter { name: "show", value, reason }
                }
                other => other,
            },
        )?;
    let from = preset.map_or_else(|| format!("from {}", a.show.display()), |p| format!("built-in: {}", p.title));
    say_raw!("{}", describe(&robot, &from));
    Ok(ExitCode::SUCCESS)
}

fn xyz_rpy(p: &Pose) -> String {
    let t = p.translation.vector;
    let (r, pi, y) = p.rotation.euler_angles();
    format!(
        "xyz ({:.6}, {:.6}, {:.6}) m, rpy ({:.4}, {:.4}, {:.4})°",
        t.x,
        t.y,
        t.z,
        r.to_degrees(),
        pi.to_degrees(),
        y.to_degrees()
    )
}

fn body(s: &mut String, label: &str, name: &str, m: &Inertial) {
    let list = |v: &[f64]| v.iter().map(|x| format!("{x:.6}")).collect::<Vec<_>>().join(", ");
    let _ = writeln!(
        s,
        "  {label:<3} {name:<14} {:>9.4}  ({})  ({})",
        m.mass,
        list(m.rho.as_slice()),
        list(&inertia_entries(&m.inertia))
    );
}

/// The printed model.
fn describe(robot: &Robot, from: &str) -> String {
    let n = robot.names();
    let g = robot.gravity();
    let mut s = String::new();
    let _ = writeln!(s, "robot '{}' ({from}): base '{}', tip '{}'", n.robot, n.base, n.tip);
    let _ = writeln!(s, "gravity ({}, {}, {}) m/s² (base frame)", g.x, g.y, g.z);
    match robot.kinematics() {
        Kinematics::Dh(rows) => {
            let _ = writeln!(s, "chain: DH rows, T_i = Rz(θ_i) Tz(b_i) Tx(a_i) Rx(α_i)");
            let _ = writeln!(s, "  joint name              a (m)      b (m)    α (°)");
            for (i, r) in rows.iter().enumerate() {
                let _ = writeln!(
                    s,
                    "  {:<5} {:<14} {:>9.6}  {:>9.6}  {:>7.3}",
                    i + 1,
                    n.joints[i],
                    r.a,
                    r.b,
                    r.alpha.to_degrees()
                );
            }
        }
        Kinematics::Placements { base, placements } => {
            let _ = writeln!(s, "chain: F_1 = B, F_(i+1) = F_i Rz(θ_i) M_i");
            let _ = writeln!(s, "  B    {}", xyz_rpy(base));
            for (i, m) in placements.iter().enumerate() {
                let _ = writeln!(s, "  M_{}  {}  ({})", i + 1, xyz_rpy(m), n.joints[i]);
            }
        }
    }
    let _ = writeln!(s, "joints: range (°), speed (°/s)");
    for i in 0..NJ {
        let _ = writeln!(
            s,
            "  {:<5} {:<14} [{:.3}, {:.3}]  {:.3}",
            i + 1,
            n.joints[i],
            robot.q_min()[i].to_degrees(),
            robot.q_max()[i].to_degrees(),
            robot.qd_max()[i].to_degrees()
        );
    }
    let _ = writeln!(
        s,
        "bodies: mass (kg), ρ (O_i → C_i in F_(i+1), m), I about C_i in F_(i+1) (xx, yy, zz, xy, xz, yz; kg·m²)"
    );
    for (i, m) in robot.members().iter().enumerate() {
        if i < NJ {
            body(&mut s, &(i + 1).to_string(), &n.links[i], m);
        } else {
            body(&mut s, "7", "payload", m);
        }
    }
    let _ = writeln!(s, "total mass {:.4} kg", robot.total_mass());
    let v = robot.inertia_violations();
    if v.is_empty() {
        let _ = writeln!(s, "inertias: every body physical (tolerance {PHYSICAL_TOLERANCE:e} · tr I)");
    }
    for w in v {
        let _ = writeln!(s, "warning: {w}");
    }
    s
}

//! `m16ib urdf`: the built-in model, or a `--robot` (a DH robot file), as a URDF, for other tools.

use clap::Args;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use m16ib_core::io::output::write_atomic;
use m16ib_core::io::payload_file::read_payload_file;
use m16ib_core::io::urdf_export::to_urdf_string;
use m16ib_core::{Error, Payload, Result};

use crate::args::finite_f64;
use crate::robot_arg::robot_from;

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
    /// The payload of a payload file (`identify`'s STEM.payload.json: mass, centre of mass and
    /// inertia) instead of --mass, rigidly attached at tool0.
    #[arg(long = "payload", value_name = "FILE.json", conflicts_with = "mass")]
    pub payload_file: Option<PathBuf>,
    /// Output file (written atomically); standard output when absent.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
}

pub fn run(a: &UrdfArgs) -> Result<ExitCode> {
    let payload = match &a.payload_file {
        Some(path) => read_payload_file(path)?,
        None => Payload::point(a.mass)?,
    };
    let (robot, _) = robot_from(a.robot.as_deref(), None, None, payload)?;
    let xml = to_urdf_string(&robot);
    match &a.output {
        Some(path) => {
            write_atomic(path, xml.as_bytes())?;
            eprintln!("wrote {} ({} kg payload at {})", path.display(), payload.mass, robot.names().tip);
        }
        None => std::io::stdout().lock().write_all(xml.as_bytes()).map_err(|source| Error::Io {
            action: "write",
            path: "standard output".into(),
            source,
        })?,
    }
    Ok(ExitCode::SUCCESS)
}

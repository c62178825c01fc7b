//! The robot a command works on: the built-in M-16iB, or a URDF file given
//! with `--robot`, carrying the `--mass` payload at its flange.

use crate::args::RobotArgs;

use m16ib_core::{Error, Payload, Result, Robot};

/// The built-in model (no `--robot`) or the URDF file (from its root link to
/// its tip link), with a point mass of `--mass` at F_7 (the tip link's
/// frame), added to any payload the URDF itself carries there.
/// The robot must carry the inertial data the dynamics need. Errors name the
/// file and what is wrong with it.
pub fn load_robot(args: &RobotArgs) -> Result<Robot> {
    let payload = Payload::point(args.mass)?;
    match args.urdf.as_deref() {
        None => Ok(Robot::m16ib_with_payload(payload)),
        Some(path) => {
            let robot = Robot::from_urdf_file(path, None, None, payload)?;
            robot.check_dynamics().map_err(|e| Error::invalid("robot", path.display(), e.to_string()))?;
            Ok(robot)
        }
    }
}

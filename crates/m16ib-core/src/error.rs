//! The one error type of m16ib. Every variant names what went wrong with
//! fields a caller can read (and a message a user can act on).

use std::path::PathBuf;

/// Result with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong in m16ib.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An input parameter is out of its domain. `name` is the parameter's
    /// name as the user typed it (`mass`, `height`, `dt`, …).
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter { name: &'static str, value: String, reason: String },

    /// The projected resolved-motion-rate loop ran out of iterations.
    #[error(
        "inverse kinematics did not converge to p = [{:.6}, {:.6}, {:.6}] m after {iterations} iterations \
         (position residual {position_residual:.3e} m, orientation residual {orientation_residual:.3e} rad): \
         the pose is out of reach or too close to a singularity",
        target[0], target[1], target[2]
    )]
    IkNotConverged { target: [f64; 3], iterations: usize, position_residual: f64, orientation_residual: f64 },

    /// An IK solution (or a joint value given by the user) lies outside a joint range.
    #[error(
        "joint {joint} at {:.3}° is outside its range [{:.1}°, {:.1}°]",
        value.to_degrees(), min.to_degrees(), max.to_degrees()
    )]
    JointOutOfRange { joint: usize, value: f64, min: f64, max: f64 },

    /// The Jacobian is (numerically) singular where it must be inverted.
    #[error(
        "the Jacobian is singular (reciprocal condition number {rcond:.2e}): \
         joint rates are undefined at this pose"
    )]
    Singular { rcond: f64 },

    /// Consecutive IK solutions are not connected by the joint rates: the
    /// solver jumped to another branch of the inverse kinematics.
    #[error(
        "joint {joint} jumps by {jump:.4} rad between consecutive path points, \
         {mismatch:.4} rad more than its rates allow: the IK changed branch (a singularity is near)"
    )]
    BranchJump { joint: usize, jump: f64, mismatch: f64 },

    /// A failure at one point of a path; `source` says what failed.
    #[error("path point {index} of {count} (t = {t:.4} s): {source}")]
    PathPoint { index: usize, count: usize, t: f64, source: Box<Error> },

    /// A file or folder could not be read, written or created; `action`
    /// says which ("write", "create the folder", …).
    #[error("cannot {action} {}: {source}", path.display())]
    Io { action: &'static str, path: PathBuf, source: std::io::Error },

    /// The content of an input file (a `.trj`, a CSV, a limits file) is
    /// malformed at line `line` (1-based). `path` is `None` when text was
    /// parsed without a file. Displayed as `FILE:LINE: reason`.
    #[error("{}:{line}: {reason}", path.as_deref().map_or("<input>".into(), |p| p.display().to_string()))]
    Parse { path: Option<PathBuf>, line: usize, reason: String },
    /// An output could not be encoded; `format` names it ("MCAP", "PNG", …)
    /// and `reason` is the encoder's own message.
    #[error("cannot encode the {format} output: {reason}")]
    Encode { format: &'static str, reason: String },

    /// A URDF robot description that m16ib cannot use. `file` is its path
    /// (`None` for a string), `element` the link or joint at fault (`joint
    /// 'joint_3'`, or `XML`, `chain` for the whole file) and `problem` what is wrong.
    #[error("URDF {}: {element}: {problem}", file.as_ref().map_or("(string)".into(), |p| p.display().to_string()))]
    Urdf { file: Option<PathBuf>, element: String, problem: String },

    /// Dynamics were asked of a robot whose moving links have no inertial data.
    #[error(
        "robot '{robot}' has no <inertial> data for {}: dynamics need the mass, centre of mass and \
         inertia of every moving link (kinematics work without them)",
        links.iter().map(|l| format!("'{l}'")).collect::<Vec<_>>().join(", ")
    )]
    MissingInertia { robot: String, links: Vec<String> },
}

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid(name: &'static str, value: impl ToString, reason: impl Into<String>) -> Self {
        Error::InvalidParameter { name, value: value.to_string(), reason: reason.into() }
    }

    /// Shorthand for [`Error::Parse`] without a file name (see [`Error::in_file`]).
    pub fn parse(line: usize, reason: impl Into<String>) -> Self {
        Error::Parse { path: None, line, reason: reason.into() }
    }

    /// Names the file of an [`Error::Parse`] that has none; other errors pass unchanged.
    pub fn in_file(self, file: &std::path::Path) -> Self {
        match self {
            Error::Parse { path: None, line, reason } => Error::Parse { path: Some(file.to_path_buf()), line, reason },
            other => other,
        }
    }

    /// The innermost error (through [`Error::PathPoint`] wrappers).
    pub fn root(&self) -> &Error {
        match self {
            Error::PathPoint { source, .. } => source.root(),
            other => other,
        }
    }
}

//! The report's `.trj` trajectory file (Annex `enregistre_trj`), byte for byte:
//!
//! ```text
//! fprintf(fid, '%10.0f ', z);        % number of points
//! fprintf(fid, '%10.5f \n', dT);     % sample period (s)
//! fprintf(fid, '%5.9f %5.9f %5.9f %5.9f %5.9f %5.9f %5.9f\n', trj(:,i));
//! ```
//!
//! Each point line holds the six joint angles (rad) and the tool command (1).

use std::fmt::Write as _;

use crate::trajectory::Trajectory;

/// The tool command written on every line (the Annex: `ones(points, 1)`).
pub const TOOL_COMMAND: f64 = 1.0;

/// The `.trj` text of `traj`.
pub fn to_trj_string(traj: &Trajectory) -> String {
    let mut s = String::with_capacity(32 + traj.len() * 96);
    // Rust's `{:W.P}` pads and rounds f64 exactly as C's `%W.Pf` does
    // (correct rounding of the binary value, "-0" kept).
    let _ = write!(s, "{:10.0} {:10.5} \n", traj.len() as f64, traj.dt);
    for q in &traj.q {
        for qi in q.iter() {
            let _ = write!(s, "{qi:5.9} ");
        }
        let _ = writeln!(s, "{TOOL_COMMAND:5.9}");
    }
    s
}

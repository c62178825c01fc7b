//! The report's `.trj` trajectory file (Annex `enregistre_trj`), byte for byte:
//!
//! ```text
//! fprintf(fid, '%10.0f ', z);        % number of points
//! fprintf(fid, '%10.5f \n', dT);     % sample period (s)
//! fprintf(fid, '%5.9f %5.9f %5.9f %5.9f %5.9f %5.9f %5.9f\n', trj(:,i));
//! ```
//!
//! Each point line holds the six joint angles (rad) and the tool command (1).
//!
//! [`parse_trj`] reads the format back strictly: line 1 holds the point count
//! N (a whole number) and dt > 0; then exactly N lines of exactly 7 finite
//! numbers. Fields may be separated by any run of spaces or tabs (and by
//! nothing else: a no-break space, a vertical tab or a form feed is refused),
//! lines may carry trailing spaces and tabs (and `\r`), and the file may end in newlines;
//! anything else (a blank line between points, a missing or extra point, a
//! sixth or eighth number, NaN, inf, text, an angle beyond ±[`MAX_ANGLE`])
//! is refused with its line number.
//! The count N is only compared with the points found, never used to
//! allocate; N above [`MAX_POINTS`] is refused outright.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::Vector6;

use crate::io::input::{content_lines, fields, finite, read_text};
use crate::math::consts::MAX_ANGLE;
pub use crate::math::consts::MAX_POINTS;
use crate::math::error::{Error, Number, Result};
use crate::timing::trajectory::Trajectory;

/// The tool command written on every line (the Annex: `ones(points, 1)`).
pub const TOOL_COMMAND: f64 = 1.0;

/// The `.trj` text of `traj`.
pub fn to_trj_string(traj: &Trajectory) -> String {
    let mut s = String::with_capacity(32 + traj.len() * 96);
    // Rust's `{:W.P}` pads and rounds f64 exactly as C's `%W.Pf` does
    // (correct rounding of the binary value, "-0" kept).
    let _ = writeln!(s, "{:10.0} {:10.5} ", traj.len() as f64, traj.dt);
    for q in &traj.q {
        for qi in q.iter() {
            let _ = write!(s, "{qi:5.9} ");
        }
        let _ = writeln!(s, "{TOOL_COMMAND:5.9}");
    }
    s
}

/// The content of a `.trj` file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrjFile {
    /// Sample period dT (s), > 0.
    pub dt: f64,
    /// Joint angles θ of each point (rad).
    pub q: Vec<Vector6<f64>>,
    /// The tool command of each point (the report writes 1).
    pub tool: Vec<f64>,
}

impl TrjFile {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.q.len()
    }

    /// True when there are no points (never for a parsed file).
    pub fn is_empty(&self) -> bool {
        self.q.is_empty()
    }

    /// The points as a [`Trajectory`] with t_k = k·dt (rates and torques empty).
    pub fn to_trajectory(&self) -> Trajectory {
        Trajectory {
            dt: self.dt,
            t: (0..self.len()).map(|k| k as f64 * self.dt).collect(),
            q: self.q.clone(),
            ..Default::default()
        }
    }
}

/// Reads `.trj` text strictly (see the module header); errors are
/// [`Error::Parse`] with the 1-based line number.
///
/// ```
/// let f = m16ib_core::io::trj::parse_trj("         1    0.04000 \n0 0 0 0 0 0 1\n").unwrap();
/// assert_eq!((f.dt, f.len(), f.tool[0]), (0.04, 1, 1.0));
/// assert!(m16ib_core::io::trj::parse_trj("2 0.04\n0 0 0 0 0 0 1\n").is_err());
/// ```
pub fn parse_trj(text: &str) -> Result<TrjFile> {
    let mut lines = content_lines(text);
    let Some((_, header)) = lines.next() else {
        return Err(Error::parse(1, "empty file: expected the header `N dT` (point count, sample period)"));
    };
    let head: Vec<&str> = fields(header).map_err(|r| Error::parse(1, r))?.collect();
    let [count, dt] = head[..] else {
        return Err(Error::parse(
            1,
            format!("the header must hold 2 numbers, the point count and dT, but holds {}", head.len()),
        ));
    };
    let count = finite(count, || "the point count".into()).map_err(|r| Error::parse(1, r))?;
    if count < 0.0 || count.fract() != 0.0 {
        return Err(Error::parse(1, format!("the point count {count} is not a whole number ≥ 0")));
    }
    if count < 1.0 {
        return Err(Error::parse(1, "the header announces 0 points; a trajectory needs at least one"));
    }
    if count > MAX_POINTS as f64 {
        return Err(Error::parse(1, format!("the header announces {count} points; at most {MAX_POINTS} are accepted")));
    }
    let count = count as usize;
    let dt = finite(dt, || "dT".into()).map_err(|r| Error::parse(1, r))?;
    if dt <= 0.0 {
        return Err(Error::parse(1, format!("dT = {dt} s must be > 0")));
    }

    let mut out = TrjFile { dt, ..Default::default() };
    let mut last_line = 1;
    for (line, l) in lines {
        let err = |r: String| Error::parse(line, r);
        last_line = line;
        if out.len() == count {
            return Err(err(format!("point {} is one more than the {count} the header (line 1) announces", count + 1)));
        }
        let mut row = [0.0; 7];
        let mut n = 0;
        for field in fields(l).map_err(err)? {
            n += 1;
            if let Some(x) = row.get_mut(n - 1) {
                *x = finite(field, || format!("field {n}")).map_err(err)?;
            }
        }
        if n != 7 {
            let what = match n {
                0 => "a blank line".to_string(),
                1 => "1 number".to_string(),
                _ => format!("{n} numbers"),
            };
            return Err(err(format!(
                "expected 7 numbers (six joint angles in rad and the tool command), found {what}"
            )));
        }
        if let Some(i) = row[..6].iter().position(|x| x.abs() > MAX_ANGLE) {
            return Err(err(format!(
                "field {}: the joint angle {} rad is beyond ±{} rad",
                i + 1,
                Number(row[i]),
                Number(MAX_ANGLE)
            )));
        }
        out.q.push(Vector6::from_column_slice(&row[..6]));
        out.tool.push(row[6]);
    }
    if out.len() < count {
        return Err(Error::parse(
            last_line + 1,
            format!("the file ends after {} points; the header (line 1) announces {count}", out.len()),
        ));
    }
    Ok(out)
}

/// Reads the `.trj` file at `path` (at most 1 GiB) with [`parse_trj`].
pub fn read_trj(path: &Path) -> Result<TrjFile> {
    parse_trj(&read_text(path)?).map_err(|e| e.in_file(path))
}

//! FANUC's names for the branches of an arm's inverse kinematics: the
//! configuration string "N U T, 0, 0, 0" of a FANUC position, as
//! [`crate::kinematics::ik_closed`] decides it for each solution.
//!
//! With x_A the arm's forward direction turned by θ_1 (x_0 of [`crate::model::opw`]:
//! from axis 1 towards axis 2), z_A its up direction (along axis 1) and C
//! the wrist centre (where axes 4, 5 and 6 meet):
//!
//! - **T / B** (top / bottom, FANUC's front / back): T when the wrist centre
//!   is in front of the J1 axis, (C − o_1)·x_A ≥ 0; B behind it.
//! - **U / D** (up / down, the elbow): in the plane of the arm, with d the
//!   vector from the J2 axis to C and e the vector from the J2 axis to the J3
//!   axis (coordinates along x_A and z_A), U when σ (d_x e_z − d_z e_x) ≥ 0,
//!   σ = +1 for T and −1 for B: the elbow lies above the line from J2 to the
//!   wrist centre, that line taken pointing away from the J1 axis (forward for
//!   T, backward for B). U or D does not change along a branch: it changes
//!   only where the arm is stretched or folded (the elbow singularity).
//! - **N / F** (no flip / flip, the wrist): N when FANUC's J5 ≥ 0, F when
//!   J5 < 0. FANUC's J5 is 0 where the flange points straight along the
//!   forearm, and counts positive about −y_A (y_A = z_A × x_A, the J2 axis's
//!   direction in which J2 tilts the arm forward) at FANUC's J4 zero, where
//!   J5's axis is parallel to J2's: a positive J5 then tilts the flange up.
//!   Of the two J4 positions that make J5's axis parallel to J2's the one
//!   nearer the robot's own J4 zero is taken as FANUC's (kinematics alone
//!   cannot tell the two apart). For ROS-Industrial's description of a
//!   FANUC arm this is its `joint_5`'s own sign.
//! - **turn numbers** of J1, J4 and J6, in the robot's own joint convention:
//!   0 for θ ∈ (−180°, 180°], 1 for (180°, 540°], −1 for (−540°, −180°], …

use std::f64::consts::{PI, TAU};
use std::fmt;

use nalgebra::{Rotation3, Vector3};

use crate::math::error::{Error, Result};
use crate::math::pose::{pose, Pose};

/// A pose as a FANUC pendant writes it: the position (x, y, z) and the angles
/// W, P, R about the base's fixed x, y and z axes, Q = Rz(R) Ry(P) Rx(W)
/// (SI units: m and rad).
pub fn pose_from_xyzwpr(xyz: [f64; 3], wpr: [f64; 3]) -> Pose {
    let [w, p, r] = wpr;
    pose(*Rotation3::from_euler_angles(w, p, r).matrix(), Vector3::from(xyz))
}

/// FANUC's configuration of one IK solution (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Configuration {
    /// F (true) or N: the sign of FANUC's J5.
    pub flip: bool,
    /// U (true) or D: the elbow.
    pub up: bool,
    /// T (true) or B: the wrist centre in front of or behind the J1 axis.
    pub top: bool,
    /// Turn numbers of J1, J4 and J6 ([`turn`]).
    pub turns: [i32; 3],
}

/// The turn number of an angle: k with θ ∈ (2πk − π, 2πk + π].
#[inline]
pub fn turn(theta: f64) -> i32 {
    if theta > -PI && theta <= PI {
        return 0;
    }
    ((theta - PI) / TAU).ceil() as i32
}

/// θ wrapped to (−π, π].
#[inline]
pub fn wrap(theta: f64) -> f64 {
    if theta > -PI && theta <= PI {
        return theta;
    }
    // One turn off (the IK's θ + π and 2φ − θ): θ ∓ 2π is exact there (Sterbenz),
    // so the one bound checked is the only one that can fail; further off, the general rule.
    let one = if theta > PI { theta - TAU } else { theta + TAU };
    if one > -PI && one <= PI {
        return one;
    }
    theta - TAU * ((theta - PI) / TAU).ceil()
}

impl Configuration {
    /// The three letters, "N U T".
    pub fn letters(&self) -> String {
        format!(
            "{} {} {}",
            if self.flip { 'F' } else { 'N' },
            if self.up { 'U' } else { 'D' },
            if self.top { 'T' } else { 'B' }
        )
    }

    /// True when the letters (and the turn numbers, when `spec` has them) match.
    pub fn matches(&self, spec: &ConfigurationSpec) -> bool {
        (self.flip, self.up, self.top) == (spec.flip, spec.up, spec.top) && spec.turns.is_none_or(|t| t == self.turns)
    }
}

impl fmt::Display for Configuration {
    /// FANUC's form: `N U T, 0, 0, 0`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [t1, t4, t6] = self.turns;
        write!(f, "{}, {t1}, {t4}, {t6}", self.letters())
    }
}

/// A configuration asked for: the three letters, the turn numbers optional.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ConfigurationSpec {
    /// F or N.
    pub flip: bool,
    /// U or D.
    pub up: bool,
    /// T or B.
    pub top: bool,
    /// J1, J4, J6 turn numbers, when given.
    pub turns: Option<[i32; 3]>,
}

impl std::str::FromStr for ConfigurationSpec {
    type Err = Error;

    /// `"N U T"`, `"NUT"` or `"N U T, 0, 0, 0"` (any case; spaces optional).
    fn from_str(s: &str) -> Result<Self> {
        let bad = |why: &str| Error::invalid("config", s, why);
        let mut parts = s.split(',');
        let letters: Vec<char> =
            parts.next().unwrap_or("").chars().filter(|c| !c.is_whitespace()).map(|c| c.to_ascii_uppercase()).collect();
        let pick = |c: char, yes: char, no: char| match c {
            c if c == yes => Ok(true),
            c if c == no => Ok(false),
            _ => Err(bad(&format!("'{c}' must be {yes} or {no}"))),
        };
        let [a, b, c] = letters[..] else {
            return Err(bad("needs three letters, F|N U|D T|B, as in \"N U T\" or \"N U T, 0, 0, 0\""));
        };
        let (flip, up, top) = (pick(a, 'F', 'N')?, pick(b, 'U', 'D')?, pick(c, 'T', 'B')?);
        let rest: Vec<&str> = parts.map(str::trim).collect();
        let turns = match rest[..] {
            [] => None,
            [t1, t4, t6] => {
                let n = |t: &str| t.parse::<i32>().map_err(|_| bad(&format!("turn number '{t}' is not an integer")));
                Some([n(t1)?, n(t4)?, n(t6)?])
            }
            _ => return Err(bad("needs no turn numbers or three (J1, J4, J6), as in \"N U T, 0, 0, 0\"")),
        };
        Ok(ConfigurationSpec { flip, up, top, turns })
    }
}

#[cfg(test)]
mod tests {
    use super::{turn, wrap};
    use std::f64::consts::{PI, TAU};

    /// wrap lands in (−π, π] a whole number of turns from θ, by its one-turn
    /// shortcut and by the general rule, at the bounds and between them.
    #[test]
    fn wrap_lands_in_the_half_open_turn() {
        let mut cases = vec![PI, -PI, 3.0 * PI, -3.0 * PI, TAU, -TAU, 0.0, -0.0, 1e-300, 5.0 * PI, -7.0 * PI];
        cases.extend([PI, -PI, 3.0 * PI, -3.0 * PI].map(|b: f64| f64::from_bits(b.to_bits() + 1)));
        cases.extend([PI, -PI, 3.0 * PI, -3.0 * PI].map(|b: f64| f64::from_bits(b.to_bits() - 1)));
        cases.extend((0..20_000).map(|k| -40.0 + 0.004_003 * k as f64));
        for theta in cases {
            let w = wrap(theta);
            assert!(w > -PI && w <= PI, "wrap({theta:e}) = {w:e}");
            let turns = (theta - w) / TAU;
            assert!((turns - turns.round()).abs() < 1e-12, "wrap({theta:e}) = {w:e}");
            assert_eq!(turns.round() as i32, turn(theta), "turn({theta:e})");
        }
    }
}

//! `lift.csv`: one row per sample, SI units, every value written with the
//! shortest decimal that reads back to the same f64 (full precision).
//!
//! Header: `t,q1..q6,qd1..qd6,qdd1..qdd6,tau1..tau6`.

use std::fmt::Write as _;

use crate::trajectory::Trajectory;

/// The CSV header line (without newline).
pub fn header() -> String {
    let mut cols = vec!["t".to_string()];
    for name in ["q", "qd", "qdd", "tau"] {
        cols.extend((1..=6).map(|i| format!("{name}{i}")));
    }
    cols.join(",")
}

/// Appends `x` as the shortest round-trip decimal, in exponent form only when
/// plain notation would be long (|x| < 1e-5 or ≥ 1e16).
pub fn push_f64(s: &mut String, x: f64) {
    let a = x.abs();
    if a == 0.0 || (1e-5..1e16).contains(&a) || !a.is_finite() {
        let _ = write!(s, "{x}");
    } else {
        let _ = write!(s, "{x:e}");
    }
}

/// The CSV text of `traj`.
pub fn to_csv_string(traj: &Trajectory) -> String {
    let mut s = header();
    s.reserve(traj.len() * 25 * 20);
    s.push('\n');
    for k in 0..traj.len() {
        push_f64(&mut s, traj.t[k]);
        for v in [&traj.q[k], &traj.qd[k], &traj.qdd[k], &traj.tau[k]] {
            for x in v.iter() {
                s.push(',');
                push_f64(&mut s, *x);
            }
        }
        s.push('\n');
    }
    s
}

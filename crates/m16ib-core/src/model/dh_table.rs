//! A robot from its DH table, in either of the two conventions arms are
//! published in, with per-link mass properties in the link's own frame:
//!
//! - **standard** (the report's, Denavit–Hartenberg, Corke's `DHRobot`):
//!   T_i = Rz(θ_i) · Tz(d_i) · Tx(a_i) · Rx(α_i); link i carries the frame at
//!   its far end, F_{i+1}. Zero offsets give the report's [`Kinematics::Dh`](crate::model::chain::Kinematics::Dh)
//!   (and its fast paths); otherwise F_{i+1} = F_i Rz(q_i) · Rz(offset_i) M_i.
//! - **modified** (Craig's): ^{i−1}T_i = Rx(α_{i−1}) · Tx(a_{i−1}) · Rz(θ_i) ·
//!   Tz(d_i), the row i holding α_{i−1}, a_{i−1}; link i carries frame {i}
//!   on its own joint's axis. In the chain form of [`Kinematics::Placements`](crate::model::chain::Kinematics::Placements),
//!   F_i = {i−1} Rx(α_{i−1}) Tx(a_{i−1}) (joint i's axis as z, fixed to link
//!   i−1): B = Rx(α_0) Tx(a_0), M_i = Rz(offset_i) Tz(d_i) Rx(α_i) Tx(a_i)
//!   (i < 6), M_6 = Rz(offset_6) Tz(d_6); the flange F_7 is {6}.
//!
//! θ_i = q_i + offset_i. A link's centre of mass c and inertia I_c (about
//! c) are given in its link frame L; the model's ρ_i runs from O_i to c in
//! F_{i+1} axes: standard L = F_{i+1}, ρ_i = c + (a_i, d_i sin α_i,
//! d_i cos α_i) (that is O_i → O_{i+1} in F_{i+1}), I_i = I_c; modified
//! L = {i} = F_i Rz(θ_i) Tz(d_i) and F_{i+1} = {i} Rx(α_i) Tx(a_i), so
//! ρ_i = Rx(α_i)ᵀ (c + d_i z), I_i = Rx(α_i)ᵀ I_c Rx(α_i).

use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};

use crate::math::consts::NJ;
use crate::math::error::Result;
use crate::math::pose::Pose;
use crate::model::dh::DhRow;
use crate::model::inertia::{Inertial, Payload};
use crate::model::robot::{JointLimits, Names, Robot};

/// Which DH convention a table is written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DhConvention {
    /// The report's: T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i).
    Standard,
    /// Craig's modified: ^{i−1}T_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i).
    Modified,
}

impl DhConvention {
    /// `standard` or `modified`.
    pub fn name(self) -> &'static str {
        match self {
            DhConvention::Standard => "standard",
            DhConvention::Modified => "modified",
        }
    }
}

/// One row of a DH table with its joint and link data (SI, radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DhJoint {
    /// a (m): a_i (standard) or a_{i−1} (modified).
    pub a: f64,
    /// d (m): the report's b_i.
    pub d: f64,
    /// α (rad): α_i (standard) or α_{i−1} (modified).
    pub alpha: f64,
    /// θ_i = q_i + offset (rad).
    pub offset: f64,
    /// The range of q_i (rad).
    pub q_min: f64,
    /// The range of q_i (rad).
    pub q_max: f64,
    /// The top speed (rad/s; +∞: no limit).
    pub qd_max: f64,
    /// The link's mass, centre of mass and inertia about it, in the link frame (see the module doc).
    pub link: Inertial,
}

/// Rx(α), exact for the twists 0 and ±90° ([`DhRow::twist_sin_cos`]).
fn rx_exact(alpha: f64) -> Matrix3<f64> {
    let (s, c) = rows_twist(alpha);
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// (sin α, cos α), exact for 0 and ±90°.
fn rows_twist(alpha: f64) -> (f64, f64) {
    DhRow { a: 0.0, b: 0.0, alpha }.twist_sin_cos()
}

fn pose(t: Vector3<f64>, r: Matrix3<f64>) -> Pose {
    Pose::from_parts(Translation3::from(t), Rotation3::from_matrix_unchecked(r))
}

impl Robot {
    /// A six-joint arm from its DH table `joints` in `convention` (see
    /// [`crate::model::dh_table`]), a payload at F_7, gravity (base frame) and names.
    /// The checks of [`Robot::from_dh`] / [`Robot::from_chain`] apply.
    pub fn from_dh_table(
        convention: DhConvention,
        joints: &[DhJoint; NJ],
        payload: Payload,
        gravity: Vector3<f64>,
        names: Names,
    ) -> Result<Robot> {
        let limits = JointLimits {
            q_min: joints.map(|j| j.q_min),
            q_max: joints.map(|j| j.q_max),
            qd_max: joints.map(|j| j.qd_max),
        };
        let rz = |t: f64| *Rotation3::from_axis_angle(&Vector3::z_axis(), t).matrix();
        let robot = match convention {
            DhConvention::Standard => {
                let rows = joints.map(|j| DhRow { a: j.a, b: j.d, alpha: j.alpha });
                let links = joints.map(|j| {
                    let (s, c) = rows_twist(j.alpha);
                    Inertial { rho: j.link.rho + Vector3::new(j.a, j.d * s, j.d * c), ..j.link }
                });
                if joints.iter().all(|j| j.offset == 0.0) {
                    Robot::from_dh(rows, limits, links, payload, gravity)?
                } else {
                    let placements = std::array::from_fn(|i| {
                        let m = rows[i].placement();
                        let r = rz(joints[i].offset);
                        pose(r * m.translation.vector, r * m.rotation.matrix())
                    });
                    Robot::from_chain(Pose::identity(), placements, limits, links, payload, gravity)?
                }
            }
            DhConvention::Modified => {
                let base =
                    pose(rx_exact(joints[0].alpha) * Vector3::new(joints[0].a, 0.0, 0.0), rx_exact(joints[0].alpha));
                let placements = std::array::from_fn(|i| {
                    let (a, alpha) = if i + 1 < NJ { (joints[i + 1].a, joints[i + 1].alpha) } else { (0.0, 0.0) };
                    // Rz(offset) Tz(d) Rx(α) Tx(a): rotation Rz Rx, translation Rz (d z + Rx (a, 0, 0)).
                    let r = rz(joints[i].offset);
                    let t = Vector3::new(0.0, 0.0, joints[i].d) + rx_exact(alpha) * Vector3::new(a, 0.0, 0.0);
                    pose(r * t, r * rx_exact(alpha))
                });
                let links = std::array::from_fn(|i| {
                    let alpha = if i + 1 < NJ { joints[i + 1].alpha } else { 0.0 };
                    let (j, r) = (&joints[i], rx_exact(alpha));
                    Inertial {
                        mass: j.link.mass,
                        rho: r.transpose() * (j.link.rho + Vector3::new(0.0, 0.0, j.d)),
                        inertia: r.transpose() * j.link.inertia * r,
                    }
                });
                Robot::from_chain(base, placements, limits, links, payload, gravity)?
            }
        };
        Ok(robot.with_names(names))
    }
}

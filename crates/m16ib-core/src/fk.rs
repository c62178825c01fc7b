//! Forward kinematics (the report's DK, Annex `mgd.m`): the frames
//! F_1 … F_7 in the base frame, F_{i+1} = F_i · T_i with F_1 the base.
//! F_7 is the flange (the tool transform is the identity).

use nalgebra::{IsometryMatrix3, Rotation3, Translation3, Vector6};

use crate::robot::{Robot, NJ};

/// A rigid transform with an exact rotation matrix (no quaternion round trip).
pub type Pose = IsometryMatrix3<f64>;

/// Builds a [`Pose`] from a rotation matrix Q and a position p, both in the base frame.
pub fn pose(q: nalgebra::Matrix3<f64>, p: nalgebra::Vector3<f64>) -> Pose {
    Pose::from_parts(Translation3::from(p), Rotation3::from_matrix_unchecked(q))
}

/// All frames F_1 … F_7 in the base frame: `frames[k]` is F_{k+1}.
pub fn frames(robot: &Robot, q: &Vector6<f64>) -> [Pose; NJ + 1] {
    let mut f = [Pose::identity(); NJ + 1];
    for i in 0..NJ {
        let (qi, ai) = robot.dh[i].transform(q[i]);
        f[i + 1] = f[i] * pose(qi, ai);
    }
    f
}

/// The flange frame F_7 in the base frame.
pub fn fk(robot: &Robot, q: &Vector6<f64>) -> Pose {
    frames(robot, q)[NJ]
}

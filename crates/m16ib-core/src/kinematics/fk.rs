//! Forward kinematics (the report's DK, Annex `mgd.m`): the frames
//! F_1 … F_7 in the base frame, F_{i+1} = F_i · T_i with F_1 the base.
//! F_7 is the flange (the tool transform is the identity). A general chain
//! ([`Kinematics::Placements`]) starts at its placement F_1 = B and composes
//! T_i = Rz(θ_i) M_i; F_7 is its tip link's frame.

use nalgebra::{Matrix3, Vector3, Vector6};

use crate::math::consts::NJ;
use crate::math::pose::{pose, Pose};
use crate::math::trig::sin_cos6;
use crate::model::chain::Kinematics;
use crate::model::robot::Robot;

/// All frames F_1 … F_7 in the base frame: `frames[k]` is F_{k+1}.
///
/// F_{i+1} = F_i T_i column by column: with X, Y, Z the axes of F_i,
/// x_{i+1} = c X + s Y, y_{i+1} = cα (−s X + c Y) + sα Z,
/// z_{i+1} = sα (s X − c Y) + cα Z and O_{i+1} = O_i + a x_{i+1} + b Z.
pub fn frames(robot: &Robot, q: &Vector6<f64>) -> [Pose; NJ + 1] {
    let (sin, cos) = sin_cos6(&[q[0], q[1], q[2], q[3], q[4], q[5]]);
    let dh = match &robot.kin {
        Kinematics::Dh(dh) => dh,
        Kinematics::Placements { base, placements } => return chain_frames(base, placements, &sin, &cos),
    };
    let mut r = Matrix3::identity();
    let mut o = Vector3::zeros();
    let mut f = [Pose::identity(); NJ + 1];
    for i in 0..NJ {
        let row = &dh[i];
        let (sa, ca) = row.twist_sin_cos();
        let (s, c) = (sin[i], cos[i]);
        let (x, y, z) = (r.column(0).into_owned(), r.column(1).into_owned(), r.column(2).into_owned());
        let xn = x * c + y * s;
        let u = y * c - x * s; // −s X + c Y
        let yn = u * ca + z * sa;
        let zn = z * ca - u * sa;
        o += xn * row.a + z * row.b;
        r = Matrix3::from_columns(&[xn, yn, zn]);
        f[i + 1] = pose(r, o);
    }
    f
}

/// F_1 = B, then F_{i+1} = F_i Rz(θ_i) M_i: with X, Y, Z the axes of F_i,
/// F_i Rz(θ_i) has the axes c X + s Y, −s X + c Y, Z.
fn chain_frames(base: &Pose, placements: &[Pose; NJ], sin: &[f64; NJ], cos: &[f64; NJ]) -> [Pose; NJ + 1] {
    let mut f = [*base; NJ + 1];
    for i in 0..NJ {
        let r = f[i].rotation.matrix();
        let (x, y, z) = (r.column(0).into_owned(), r.column(1).into_owned(), r.column(2).into_owned());
        let (s, c) = (sin[i], cos[i]);
        let r_theta = Matrix3::from_columns(&[x * c + y * s, y * c - x * s, z]);
        let m = &placements[i];
        f[i + 1] = pose(r_theta * m.rotation.matrix(), f[i].translation.vector + r_theta * m.translation.vector);
    }
    f
}

/// The tool frame F_7 in the base frame.
pub fn fk(robot: &Robot, q: &Vector6<f64>) -> Pose {
    frames(robot, q)[NJ]
}

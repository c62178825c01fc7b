//! The geometric Jacobian of the origin O_7 of F_7 and its rate term J̇θ̇.
//!
//! Column i is J_i = [e_i ; e_i × (p_7 − o_i)] with e_i the z axis and o_i
//! the origin of F_i, all in the base frame; rows ω then v. (The Annex's
//! `mgd.m` composes r_i with the wrong rotation: docs/annex-defects.md §1.)

use nalgebra::{Matrix6, Vector3, Vector6};

use crate::kinematics::fk::frames;
use crate::math::consts::NJ;
use crate::math::pose::Pose;
use crate::model::robot::Robot;

/// J(θ): twist [ω; v] of F_7 (base frame) = J θ̇.
pub fn jacobian(robot: &Robot, q: &Vector6<f64>) -> Matrix6<f64> {
    jacobian_from_frames(&frames(robot, q))
}

/// J from the frames F_1 … F_7 of [`frames`].
pub fn jacobian_from_frames(f: &[Pose; NJ + 1]) -> Matrix6<f64> {
    let p7 = f[NJ].translation.vector;
    let mut j = Matrix6::zeros();
    for (i, fi) in f.iter().take(NJ).enumerate() {
        let e = fi.rotation.matrix().column(2).into_owned();
        let o = fi.translation.vector;
        j.fixed_view_mut::<3, 1>(0, i).copy_from(&e);
        j.fixed_view_mut::<3, 1>(3, i).copy_from(&e.cross(&(p7 - o)));
    }
    j
}

/// J̇(θ, θ̇) θ̇: the acceleration [ω̇; a] of O_7 (base frame) when θ̈ = 0.
///
/// Outward over the links in the base frame: ω_i = ω_{i−1} + θ̇_i e_i,
/// ω̇_i = ω̇_{i−1} + ω_{i−1} × θ̇_i e_i, and the origins O_{i+1} = O_i + r_i
/// accelerate as a_{i+1} = a_i + ω̇_i × r_i + ω_i × (ω_i × r_i).
pub fn jacobian_dot_qdot(robot: &Robot, q: &Vector6<f64>, qd: &Vector6<f64>) -> Vector6<f64> {
    jacobian_dot_qdot_from_frames(&frames(robot, q), qd)
}

/// J̇θ̇ from the frames F_1 … F_7 of [`frames`].
pub fn jacobian_dot_qdot_from_frames(f: &[Pose; NJ + 1], qd: &Vector6<f64>) -> Vector6<f64> {
    let (mut w, mut wd, mut a) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    for i in 0..NJ {
        let e = f[i].rotation.matrix().column(2).into_owned();
        let r = f[i + 1].translation.vector - f[i].translation.vector;
        wd += w.cross(&(e * qd[i]));
        w += e * qd[i];
        a += wd.cross(&r) + w.cross(&w.cross(&r));
    }
    let mut out = Vector6::zeros();
    out.fixed_rows_mut::<3>(0).copy_from(&wd);
    out.fixed_rows_mut::<3>(3).copy_from(&a);
    out
}

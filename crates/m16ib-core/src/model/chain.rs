//! The kinematic chain of a [`Robot`](crate::Robot), in one form for every
//! arm: F_1 sits at a constant placement B in the base frame, and
//!
//! F_{i+1} = F_i · T_i(θ_i),   T_i(θ_i) = Rz(θ_i) · M_i,
//!
//! with M_i a constant rigid transform. Joint i turns about the z axis of
//! F_i; F_7 is the tool frame. The report's DH chain is the special case
//! B = 1, M_i = Tz(b_i) · Tx(a_i) · Rx(α_i) (`Transformation_matrix.m`), and
//! keeps its own fast path in [`crate::kinematics::fk::frames`].
//! A URDF chain ([`crate::io::urdf`]) is brought to this form by turning each
//! joint's frame so that its axis becomes z.

use nalgebra::{Matrix3, Vector3};

use crate::math::consts::NJ;
use crate::math::pose::Pose;
use crate::model::dh::DhRow;

/// How a robot's frames F_1 … F_7 follow from its joint angles.
#[derive(Clone, Debug, PartialEq)]
#[allow(
    clippy::large_enum_variant,
    reason = "a robot holds one; boxing the chain would add an indirection to every FK and recursion of a general chain"
)]
pub enum Kinematics {
    /// The report's DH rows: B = 1, M_i = Tz(b_i) Tx(a_i) Rx(α_i).
    Dh([DhRow; NJ]),
    /// Any serial chain of six revolute joints, as its placements (a URDF's).
    Placements {
        /// B: F_1 in the base frame.
        base: Pose,
        /// M_1 … M_6: F_{i+1} in the frame F_i · Rz(θ_i).
        placements: [Pose; NJ],
    },
}

impl Kinematics {
    /// B: F_1 in the base frame.
    pub fn base(&self) -> Pose {
        match self {
            Kinematics::Dh(_) => Pose::identity(),
            Kinematics::Placements { base, .. } => *base,
        }
    }

    /// M_{i+1} for the 0-based joint index `i`.
    pub fn placement(&self, i: usize) -> Pose {
        match self {
            Kinematics::Dh(dh) => dh[i].placement(),
            Kinematics::Placements { placements, .. } => placements[i],
        }
    }

    /// (Q_i, a_i) of T_i(θ) = Rz(θ) M_i for the 0-based joint index `i`: the
    /// orientation of F_{i+1} in F_i and the vector O_i → O_{i+1} in F_i.
    #[inline]
    pub fn transform(&self, i: usize, theta: f64) -> (Matrix3<f64>, Vector3<f64>) {
        match self {
            Kinematics::Dh(dh) => dh[i].transform(theta),
            Kinematics::Placements { placements, .. } => {
                let (s, c) = theta.sin_cos();
                let rz = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
                let m = &placements[i];
                (rz * m.rotation.matrix(), rz * m.translation.vector)
            }
        }
    }
}

//! The robot's moving bodies in the form the fast recursions use them,
//! derived once from the model when a [`Robot`](crate::Robot) is built.
//!
//! Body i is link i with everything rigidly attached to it (for link 6, the
//! payload, member 7, which sits at O_7 = O_6 + r_6 with Q_7 = 1). Its
//! constants, all in the frame F_{i+1} it carries:
//! - the rotation R_i of the constant part M_i of T_i = Rz(θ_i) M_i (for a
//!   DH row Rx(α_i), kept as a signed permutation for the twists 0 and ±90°:
//!   [`Twist`]), and r_i = R_iᵀ p_i, the vector O_i → O_{i+1};
//! - the mass m, the first moment m ρ about O_i and the inertia about O_i,
//!   I_O = I + m (|ρ|² 1 − ρ ρᵀ) ([`parallel_axis`]);
//! - its [`Code`] ([`crate::model::structure`]): which of those numbers are
//!   structurally zero, so that a recursion compiled for a known structure
//!   skips them.
//!
//! They serve any chain of [`Kinematics`], DH or general.

use nalgebra::{Matrix3, Vector3};

use crate::math::consts::{NJ, NM};
use crate::model::chain::Kinematics;
use crate::model::inertia::{parallel_axis, Inertial};
use crate::model::spatial::SpatialBodies;
use crate::model::structure::{self, placements_of, Code, Twist};

/// The constants of one body, in the frame F_{i+1} it carries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    /// R_i, the rotation of M_i.
    pub twist: Twist,
    /// r_i = R_iᵀ p_i, from O_i to O_{i+1} (m).
    pub r: [f64; 3],
    /// Mass (kg).
    pub mass: f64,
    /// m ρ, the first moment about O_i (kg·m).
    pub m_rho: [f64; 3],
    /// I_O, the inertia about O_i, row-major (kg·m²).
    pub i_o: [[f64; 3]; 3],
    /// Its structure.
    pub code: Code,
}

/// The six bodies and the base acceleration of a robot (see the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct Bodies {
    /// Bodies 1 … 6 (the payload folded into body 6).
    pub bodies: [Body; NJ],
    /// a_1 = c̈_0 = −g in F_1 (m/s²).
    pub a_base: [f64; 3],
    /// The codes of bodies 1–5, packed 11 bits each (`structure::pack`).
    pub structure: u64,
    /// The same bodies as spatial inertias in the joint frames F_i·Rz(θ_i), for
    /// the mass matrix and the forward dynamics ([`crate::dynamics::crba`], [`crate::dynamics::aba`]).
    pub(crate) spatial: SpatialBodies,
}

impl Bodies {
    /// The bodies of a chain with members 1 … 7 (member 7, the payload, at O_7 in F_7) under gravity `gravity` (base frame).
    pub fn new(kin: &Kinematics, members: &[Inertial; NM], gravity: &Vector3<f64>) -> Bodies {
        let placements = placements_of(kin);
        let bodies: [Body; NJ] = std::array::from_fn(|i| {
            let (twist, p) = placements[i + 1];
            let r = twist.tr_mul(&p);
            let link = members[i];
            let mut mass = link.mass;
            let mut m_rho = link.mass * link.rho;
            let mut i_o = parallel_axis(&link.inertia, link.mass, &link.rho);
            if i == NJ - 1 {
                // Member 7 sits at O_7 = O_6 + r_6 with Q_7 = 1.
                let p = members[NJ];
                let d = r + p.rho;
                mass += p.mass;
                m_rho += p.mass * d;
                i_o += parallel_axis(&p.inertia, p.mass, &d);
            }
            let code = structure::code(twist.bits(), p.into(), m_rho.into(), [i_o[(0, 1)], i_o[(0, 2)], i_o[(1, 2)]]);
            Body {
                twist,
                r: r.into(),
                mass,
                m_rho: m_rho.into(),
                i_o: std::array::from_fn(|r| std::array::from_fn(|c| i_o[(r, c)])),
                code,
            }
        });
        let a_base = kin.base().rotation.matrix().tr_mul(&-gravity);
        let codes = bodies.map(|b| b.code);
        let (base_twist, base_p) = placements[0];
        let base_code = structure::code(base_twist.bits(), base_p.into(), [0.0; 3], [0.0; 3]);
        let spatial = SpatialBodies::new(
            &placements,
            [base_code, codes[0], codes[1], codes[2], codes[3], codes[4]],
            &bodies.map(|b| b.mass),
            &bodies.map(|b| Vector3::from(b.m_rho)),
            &bodies.map(|b| Matrix3::from_fn(|r, c| b.i_o[r][c])),
            gravity,
        );
        let structure = structure::pack([codes[0], codes[1], codes[2], codes[3], codes[4]], 11);
        Bodies { bodies, a_base: a_base.into(), structure, spatial }
    }
}

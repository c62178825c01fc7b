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
//! - a [`Code`] recording which of those numbers are structurally zero, so
//!   that a recursion compiled for a known structure skips them.
//!
//! They serve any chain of [`Kinematics`], DH or general.

use nalgebra::{Matrix3, Rotation3, Vector3};
use std::f64::consts::FRAC_PI_2;

use crate::math::consts::{NJ, NM};
use crate::model::chain::Kinematics;
use crate::model::inertia::{parallel_axis, Inertial};
use crate::model::spatial::Chain;

/// The rotation R_i of a body's placement: the signed permutation it is for
/// the usual DH twists, or any rotation (row-major).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Twist {
    /// Rx(0) = 1.
    Zero,
    /// Rx(+90°).
    PlusHalfPi,
    /// Rx(−90°).
    MinusHalfPi,
    /// Any other rotation (a general twist, or the rotation of a chain's placement M_i), row-major.
    Matrix([[f64; 3]; 3]),
}

impl Twist {
    /// Rx(α), exact for α = 0, ±π/2.
    pub fn about_x(alpha: f64) -> Twist {
        if alpha == 0.0 {
            Twist::Zero
        } else if alpha == FRAC_PI_2 {
            Twist::PlusHalfPi
        } else if alpha == -FRAC_PI_2 {
            Twist::MinusHalfPi
        } else {
            Twist::from_matrix(&Rotation3::from_axis_angle(&Vector3::x_axis(), alpha).into_inner())
        }
    }

    /// Any rotation matrix.
    pub fn from_matrix(r: &Matrix3<f64>) -> Twist {
        Twist::Matrix(std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)])))
    }

    /// The rotation as a matrix (exact for the permutations).
    pub fn matrix(self) -> Matrix3<f64> {
        match self {
            Twist::Zero => Matrix3::identity(),
            Twist::PlusHalfPi => Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0),
            Twist::MinusHalfPi => Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0),
            Twist::Matrix(m) => Matrix3::from_fn(|i, j| m[i][j]),
        }
    }

    /// Its part of a [`Code`]: 0, 1, 2 for the permutations, 3 for any rotation.
    fn code(self) -> Code {
        match self {
            Twist::Zero => 0,
            Twist::PlusHalfPi => 1,
            Twist::MinusHalfPi => 2,
            Twist::Matrix(_) => 3,
        }
    }
}

/// A body's structure, as a compile-time constant of the fast recursion:
/// bits 0–1 the twist (0: 0, 1: +90°, 2: −90°, 3: any, read from the body),
/// bits 2–4 the non-zero components of r (x, y, z), bits 5–7 those of mρ,
/// bits 8–10 the non-zero off-diagonal products of I_O (xy, xz, yz).
pub type Code = u32;

/// The code of a body with no known structure.
pub const ANY: Code = (1 << 11) - 1;

/// The twist bits of a code.
pub const fn twist_of(c: Code) -> u32 {
    c & 3
}
/// The non-zero components of r (x: 1, y: 2, z: 4).
pub const fn r_mask(c: Code) -> u32 {
    (c >> 2) & 7
}
/// The non-zero components of mρ.
pub const fn m_rho_mask(c: Code) -> u32 {
    (c >> 5) & 7
}
/// The non-zero off-diagonal products of I_O (xy: 1, xz: 2, yz: 4).
pub const fn i_mask(c: Code) -> u32 {
    (c >> 8) & 7
}

/// The codes of bodies 1–5 packed into one number (11 bits each), so that
/// a recursion compiled for one structure is chosen by a single comparison.
pub const fn pack(codes: [Code; 5]) -> u64 {
    let mut p = 0u64;
    let mut i = 0;
    while i < 5 {
        p |= (codes[i] as u64) << (11 * i);
        i += 1;
    }
    p
}

/// The non-zero components of v as a mask (x: 1, y: 2, z: 4).
fn mask(v: &[f64; 3]) -> u32 {
    (v[0] != 0.0) as u32 | ((v[1] != 0.0) as u32) << 1 | ((v[2] != 0.0) as u32) << 2
}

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
pub struct ChainBodies {
    /// Bodies 1 … 6 (the payload folded into body 6).
    pub bodies: [Body; NJ],
    /// a_1 = c̈_0 = −g in F_1 (m/s²).
    pub a_base: [f64; 3],
    /// The structure of bodies 1–5, `pack`ed.
    pub structure: u64,
    /// The same bodies as spatial inertias in the joint frames F_i·Rz(θ_i), for
    /// the mass matrix and the forward dynamics ([`crate::dynamics::crba`], [`crate::dynamics::aba`]).
    pub(crate) spatial: Chain,
}

impl ChainBodies {
    /// The bodies of a chain with members 1 … 7 (member 7, the payload, at O_7 in F_7) under gravity `gravity` (base frame).
    pub fn new(kin: &Kinematics, members: &[Inertial; NM], gravity: &Vector3<f64>) -> ChainBodies {
        let bodies: [Body; NJ] = std::array::from_fn(|i| {
            let (twist, r) = match kin {
                Kinematics::Dh(dh) => {
                    let twist = Twist::about_x(dh[i].alpha);
                    // r = Rx(α)ᵀ (a, 0, b)
                    (twist, twist.matrix().tr_mul(&Vector3::new(dh[i].a, 0.0, dh[i].b)))
                }
                Kinematics::Chain { placements, .. } => {
                    let twist = Twist::from_matrix(placements[i].rotation.matrix());
                    (twist, placements[i].rotation.matrix().tr_mul(&placements[i].translation.vector))
                }
            };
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
            let (r, m_rho): ([f64; 3], [f64; 3]) = (r.into(), m_rho.into());
            let i_code = mask(&[i_o[(0, 1)], i_o[(0, 2)], i_o[(1, 2)]]);
            let code = twist.code() | mask(&r) << 2 | mask(&m_rho) << 5 | i_code << 8;
            Body { twist, r, mass, m_rho, i_o: std::array::from_fn(|r| std::array::from_fn(|c| i_o[(r, c)])), code }
        });
        let a_base = kin.base().rotation.matrix().tr_mul(&-gravity);
        let spatial = Chain::new(
            kin,
            &bodies.map(|b| b.mass),
            &bodies.map(|b| Vector3::from(b.m_rho)),
            &bodies.map(|b| Matrix3::from_fn(|r, c| b.i_o[r][c])),
            gravity,
        );
        let structure = pack([bodies[0].code, bodies[1].code, bodies[2].code, bodies[3].code, bodies[4].code]);
        ChainBodies { bodies, a_base: a_base.into(), structure, spatial }
    }

    /// The structure codes of bodies 1 … 6.
    pub fn codes(&self) -> [Code; NJ] {
        self.bodies.map(|b| b.code)
    }
}

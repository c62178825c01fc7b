//! The structure of a robot's constants, one code per body: which rotations
//! are the signed permutations of the DH twists 0 and ±90°, and which
//! components of the placements, first moments and inertias are exactly
//! zero. It is derived from the model once, when a [`Robot`](crate::Robot)
//! is built ([`crate::model::bodies::Bodies`]); the recursions compiled
//! for a known structure (the fast RNEA, the mass matrix, the forward
//! dynamics) take it as a compile-time constant and leave out the products
//! with those zeros. A built-in robot states its structure once
//! ([`crate::model::presets::m16ib::STRUCTURE`], derived from its tables at
//! compile time); each recursion reads the bits it needs.
//!
//! Body i's [`Code`] (i = 1 … 6), bits:
//! - 0–1, the rotation R_i of its placement M_i (T_i = Rz(θ_i) M_i, [`Twist`]):
//!   0 Rx(0), 1 Rx(+90°), 2 Rx(−90°), 3 any other;
//! - 2–4, the non-zero components of M_i's translation p_i, from O_i to
//!   O_{i+1} in G_i = F_i·Rz(θ_i) (x: 1, y: 2, z: 4; (a_i, 0, b_i) for a DH row);
//! - 5–7, those of the body's first moment mρ about O_i, in F_{i+1};
//! - 8–10, the non-zero off-diagonal products of its inertia I_O about O_i
//!   (xy: 1, xz: 2, yz: 4).
//!
//! Bits 0–4 are the placement's part ([`placement`]), all that the spatial
//! recursions read; the base's placement B = M_0 has a code of that part only.

use nalgebra::{Matrix3, Vector3};

use crate::math::consts::NJ;
use crate::model::chain::Kinematics;
use crate::model::dh::{exact_twist, DhRow};

/// A body's structure (see the module doc for its bits).
pub type Code = u32;

/// The code of a body with no known structure: any rotation, no zero known.
pub const ANY: Code = (1 << 11) - 1;

/// The code of a body: the twist bits of R_i ([`Twist::bits`]), p_i in G_i,
/// mρ in F_{i+1} and I_O's off-diagonal products (xy, xz, yz).
pub const fn code(twist: u32, p: [f64; 3], m_rho: [f64; 3], i_o_off_diagonal: [f64; 3]) -> Code {
    twist | mask(p) << 2 | mask(m_rho) << 5 | mask(i_o_off_diagonal) << 8
}

/// The non-zero components of v (x: 1, y: 2, z: 4).
const fn mask(v: [f64; 3]) -> u32 {
    (v[0] != 0.0) as u32 | ((v[1] != 0.0) as u32) << 1 | ((v[2] != 0.0) as u32) << 2
}

/// The twist bits.
pub const fn twist_of(c: Code) -> u32 {
    c & 3
}

/// The placement's part, bits 0–4: the twist and the zeros of p_i.
pub const fn placement(c: Code) -> Code {
    c & 31
}

/// The non-zero components of p_i (in G_i).
pub const fn p_mask(c: Code) -> u32 {
    (c >> 2) & 7
}

/// The non-zero components of r_i = R_iᵀ p_i, p_i in F_{i+1}: p_i's with y and
/// z exchanged for the twists ±90°, any for any other rotation.
pub const fn r_mask(c: Code) -> u32 {
    let p = p_mask(c);
    match twist_of(c) {
        0 => p,
        1 | 2 => (p & 1) | (p & 2) << 1 | (p & 4) >> 1,
        _ => 7,
    }
}

/// The non-zero components of mρ.
pub const fn m_rho_mask(c: Code) -> u32 {
    (c >> 5) & 7
}

/// The non-zero off-diagonal products of I_O (xy: 1, xz: 2, yz: 4).
pub const fn i_mask(c: Code) -> u32 {
    (c >> 8) & 7
}

/// Codes of `width` bits each packed into one number, so that a recursion
/// compiled for one structure is chosen by a single comparison.
pub const fn pack<const N: usize>(codes: [Code; N], width: u32) -> u64 {
    let mut p = 0u64;
    let mut i = 0;
    while i < N {
        p |= (codes[i] as u64) << (width * i as u32);
        i += 1;
    }
    p
}

/// The placement parts of codes ([`placement`]).
pub const fn placement_parts<const N: usize>(codes: [Code; N]) -> [Code; N] {
    let mut p = codes;
    let mut i = 0;
    while i < N {
        p[i] = placement(codes[i]);
        i += 1;
    }
    p
}

/// The rotation R_i of a placement M_i: for a DH row its twist Rx(α_i), kept
/// as the signed permutation it is for α = 0, ±90°.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Twist {
    /// Rx(0) = 1.
    Zero,
    /// Rx(+90°).
    PlusHalfPi,
    /// Rx(−90°).
    MinusHalfPi,
    /// Rx(α) for any other α, as (sin α, cos α).
    X((f64, f64)),
    /// Any rotation (a general chain's placement, [`Kinematics::Placements`]).
    Matrix(Matrix3<f64>),
}

/// Rx(0) v, Rx(+90°) v = (x, −z, y) or Rx(−90°) v = (x, z, −y) for the twist
/// bits 0, 1, 2 (any other: as 2), or the transpose: the signed permutations
/// of the DH twists, for any scalar. With constant bits it compiles to moves
/// and negations.
#[inline(always)]
pub fn permute<T: Copy + std::ops::Neg<Output = T>>(bits: u32, transpose: bool, [x, y, z]: [T; 3]) -> [T; 3] {
    // Rx(−90°) = Rx(+90°)ᵀ.
    match (bits, transpose) {
        (0, _) => [x, y, z],
        (1, false) | (2, true) => [x, -z, y],
        _ => [x, z, -y],
    }
}

impl Twist {
    /// Rx(α_i) of a DH row, exact for α = 0, ±90°.
    pub fn of_dh(row: &DhRow) -> Twist {
        match exact_twist(row.alpha) {
            0 => Twist::Zero,
            1 => Twist::PlusHalfPi,
            2 => Twist::MinusHalfPi,
            _ => Twist::X(row.twist_sin_cos()),
        }
    }

    /// Its bits in a [`Code`].
    pub fn bits(self) -> u32 {
        match self {
            Twist::Zero => 0,
            Twist::PlusHalfPi => 1,
            Twist::MinusHalfPi => 2,
            Twist::X(_) | Twist::Matrix(_) => 3,
        }
    }

    /// R v.
    #[inline(always)]
    pub fn mul(&self, v: &Vector3<f64>) -> Vector3<f64> {
        match *self {
            Twist::X((s, c)) => Vector3::new(v.x, c * v.y - s * v.z, s * v.y + c * v.z),
            Twist::Matrix(r) => r * v,
            t => permute(t.bits(), false, (*v).into()).into(),
        }
    }

    /// Rᵀ v.
    #[inline(always)]
    pub fn tr_mul(&self, v: &Vector3<f64>) -> Vector3<f64> {
        match *self {
            Twist::X((s, c)) => Vector3::new(v.x, c * v.y + s * v.z, c * v.z - s * v.y),
            Twist::Matrix(r) => r.tr_mul(v),
            t => permute(t.bits(), true, (*v).into()).into(),
        }
    }
}

/// The placements B = M_0 (F_1 in the base frame) and M_1 … M_6 of a chain as
/// (R_i, p_i): for a DH chain B = 1 and M_i = (Rx(α_i), (a_i, 0, b_i)).
pub fn placements_of(kin: &Kinematics) -> [(Twist, Vector3<f64>); NJ + 1] {
    match kin {
        Kinematics::Dh(dh) => std::array::from_fn(|i| match i {
            0 => (Twist::Zero, Vector3::zeros()),
            _ => {
                let row = &dh[i - 1];
                (Twist::of_dh(row), Vector3::new(row.a, 0.0, row.b))
            }
        }),
        Kinematics::Placements { base, placements } => std::array::from_fn(|i| {
            let m = if i == 0 { base } else { &placements[i - 1] };
            (Twist::Matrix(*m.rotation.matrix()), m.translation.vector)
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn the_permutations_are_the_rotations_about_x() {
        for (t, alpha) in [(Twist::Zero, 0.0), (Twist::PlusHalfPi, FRAC_PI_2), (Twist::MinusHalfPi, -FRAC_PI_2)] {
            let r = Rotation3::from_axis_angle(&Vector3::x_axis(), alpha).into_inner();
            let v = Vector3::new(0.3, -1.7, 2.9);
            assert!((t.mul(&v) - r * v).amax() < 1e-15);
            assert!((t.tr_mul(&v) - r.transpose() * v).amax() < 1e-15);
            assert_eq!(t.bits(), exact_twist(alpha));
        }
        let (s, c) = 0.4f64.sin_cos();
        let r = Rotation3::from_axis_angle(&Vector3::x_axis(), 0.4).into_inner();
        let v = Vector3::new(0.3, -1.7, 2.9);
        assert!((Twist::X((s, c)).mul(&v) - r * v).amax() < 1e-15);
        assert!((Twist::X((s, c)).tr_mul(&v) - r.transpose() * v).amax() < 1e-15);
    }

    #[test]
    fn r_mask_is_the_mask_of_r_in_the_next_frame() {
        // Every twist that is a permutation, every pattern of zeros in p: the mask the
        // code derives is that of the numbers R_iᵀ p_i.
        for t in [Twist::Zero, Twist::PlusHalfPi, Twist::MinusHalfPi] {
            for m in 0..8u32 {
                let p = Vector3::from_fn(|k, _| if m >> k & 1 != 0 { 0.5 + k as f64 } else { 0.0 });
                let r = t.tr_mul(&p);
                let c = code(t.bits(), p.into(), [0.0; 3], [0.0; 3]);
                assert_eq!(r_mask(c), mask(r.into()), "{t:?}, p = {p:?}");
                assert_eq!(p_mask(c), m);
            }
        }
        assert_eq!(r_mask(ANY), 7);
    }

    #[test]
    fn pack_keeps_every_code_apart() {
        let codes = [ANY, 0, 5, ANY, 1];
        let p = pack(codes, 11);
        for (i, c) in codes.iter().enumerate() {
            assert_eq!((p >> (11 * i)) as u32 & ANY, *c);
        }
        assert_ne!(pack([1, 0], 5), pack([0, 1], 5));
    }
}

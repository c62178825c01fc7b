//! The joint-space inertia matrix M(θ) by the composite-rigid-body algorithm:
//! Featherstone, *Rigid Body Dynamics Algorithms* (2008), §6.2 and Table 6.2.
//!
//! τ = M(θ) θ̈ + h(θ, θ̇) ([`crate::dynamics::nonlinear_effects`]); M is symmetric and
//! positive definite. The bodies are those of `spatial` (spatial.rs): body i
//! carries G_i = F_i·Rz(θ_i), and the payload (member 7, rigidly fixed to link
//! 6 at O_7) is folded into body 6. Symbols, as in the book:
//!
//! - ^iX_λ(i): the transform from body i−1's coordinates to body i's (`x_up`);
//! - S_i = [0, 0, 1, 0, 0, 0]: joint i's motion subspace in G_i;
//! - I_i: body i's rigid-body inertia; I^c_i: the composite inertia of
//!   bodies i…6 (all rigid-body inertias, so each is 10 numbers);
//! - F: the force I^c_i S_i of a unit acceleration of joint i, carried down
//!   the chain by ^λX*_j; H_ji = S_jᵀ F is the element (j, i) of M (the
//!   book's H is M here).
//!
//! The steps, Table 6.2:
//!
//! ```text
//! I^c_i = I_i                                    i = 1 … 6
//! for i = 6 … 1:
//!     I^c_λ(i) += ^λX*_i I^c_i ^iX_λ(i)          (if λ(i) ≠ 0)
//!     F = I^c_i S_i ;  H_ii = S_iᵀ F
//!     for j = λ(i) … 1:  F = ^jX*_{j+1} F ;  H_ji = H_ij = S_jᵀ F
//! ```
//!
//! With S_i a selection, I^c_i S_i is a column of I^c_i and S_jᵀ F the angular
//! z component of F. Only the upper triangle is computed; the lower one is its
//! mirror, so M equals Mᵀ bit for bit.
//!
//! For the structure of the built-in M-16iB (the twists and the zeros of
//! p = (a, 0, b) of its placements M_1 … M_5, `presets::m16ib::TRANSFORMS`) the
//! recursion is unrolled and compiled for it: each ^jX*_{j+1} is a planar
//! rotation, a signed permutation and a cross product with the non-zero
//! components of p only; each composite inertia is its 10 numbers (m, h,
//! the upper triangle of Ī_O), and only what M needs is kept (the compiler
//! drops the rest: of ^0X*_1 F only n_z, of I^c_1 only Ī_zz). Any other chain
//! runs the general code, which the specialised one is tested against. On x86-64 with AVX2 the same code is
//! compiled for it and chosen at run time (the same bits either way). No
//! allocation.

use nalgebra::{Matrix6, Vector6};

use crate::math::consts::NJ;
use crate::math::trig;
use crate::model::presets::m16ib::TRANSFORMS;
use crate::model::robot::Robot;
use crate::model::spatial::{Rigid, SpatialBodies};
use crate::model::structure::{pack, Code};

/// M(θ): the joint-space inertia matrix (kg·m²), payload included, exactly symmetric.
pub fn mass_matrix(robot: &Robot, q: &Vector6<f64>) -> Matrix6<f64> {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor supports AVX2, checked just above.
            return unsafe { one_avx2(robot, q) };
        }
    }
    dispatch(&robot.bodies().spatial, q)
}

/// The code compiled for the M-16iB's structure when the chain has it, else the general code.
#[inline(always)]
fn dispatch(chain: &SpatialBodies, q: &Vector6<f64>) -> Matrix6<f64> {
    // M_1 … M_5 (the base's placement does not enter M).
    const S: [Code; 5] = [TRANSFORMS[1], TRANSFORMS[2], TRANSFORMS[3], TRANSFORMS[4], TRANSFORMS[5]];
    let mut m = if chain.structure >> 5 == const { pack(S, 5) } {
        unrolled::<{ S[0] }, { S[1] }, { S[2] }, { S[3] }, { S[4] }>(chain, q)
    } else {
        crba(chain, q)
    };
    for i in 0..NJ {
        m[(i, i)] += chain.armature[i]; // the rotors, N²·J_m (Robot::with_armature)
    }
    m
}

/// M(θ) of each state (a row of the row-major N×6 `q`) into a row of the
/// row-major N×36 `m_out`, M's rows one after the other: the work of
/// [`crate::dynamics::batch::mass_matrix_batch`], with the chain's constants prepared
/// once. The same bits as [`mass_matrix`].
pub(crate) fn mass_matrix_rows(robot: &Robot, q: &[f64], m_out: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor supports AVX2, checked just above.
            return unsafe { rows_avx2(robot, q, m_out) };
        }
    }
    rows(robot, q, m_out)
}

#[inline(always)]
fn rows(robot: &Robot, q: &[f64], m_out: &mut [f64]) {
    let chain = &robot.bodies().spatial;
    for (q, out) in q.chunks_exact(NJ).zip(m_out.chunks_exact_mut(NJ * NJ)) {
        // nalgebra stores by columns: the transpose's columns are M's rows.
        out.copy_from_slice(dispatch(chain, &Vector6::from_column_slice(q)).transpose().as_slice());
    }
}

// The same code compiled for AVX2 (three-operand instructions; the same arithmetic, so the same bits).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn one_avx2(robot: &Robot, q: &Vector6<f64>) -> Matrix6<f64> {
    dispatch(&robot.bodies().spatial, q)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn rows_avx2(robot: &Robot, q: &[f64], m_out: &mut [f64]) {
    rows(robot, q, m_out)
}

/// Table 6.2.
#[inline(always)]
fn crba(chain: &SpatialBodies, q: &Vector6<f64>) -> Matrix6<f64> {
    let (sin, cos) = trig::sin_cos6(&(*q).into());
    let x_up = |i: usize| chain.xup(i, (sin[i], cos[i])); // ^iX_λ(i), packed when needed
    let mut i_c = chain.inertia; // I^c_i = I_i
    let mut m = Matrix6::zeros(); // H
    for i in (0..NJ).rev() {
        if i > 0 {
            let to_parent = x_up(i).rigid_to_parent(&i_c[i]);
            i_c[i - 1] += to_parent; // I^c_λ(i) += ^λX*_i I^c_i ^iX_λ(i)
        }
        let mut f = i_c[i].mul_s(); // F = I^c_i S_i
        m[(i, i)] = f.ang.z; // H_ii = S_iᵀ F
        for j in (0..i).rev() {
            f = x_up(j + 1).force_to_parent(&f); // F = ^jX*_{j+1} F
            m[(j, i)] = f.ang.z; // H_ji = S_jᵀ F
        }
    }
    for i in 0..NJ {
        for j in 0..i {
            m[(i, j)] = m[(j, i)];
        }
    }
    m
}

/// A rigid-body inertia as its 10 numbers: m, h and the upper triangle of Ī_O
/// (xx, yy, zz, xy, xz, yz).
#[derive(Clone, Copy)]
struct Ten {
    m: f64,
    h: [f64; 3],
    i: [f64; 6],
}

impl Ten {
    #[inline(always)]
    fn of(r: &Rigid) -> Ten {
        let a = &r.i_o;
        Ten { m: r.m, h: r.h.into(), i: [a.m11, a.m22, a.m33, a.m12, a.m13, a.m23] }
    }

    #[inline(always)]
    fn plus(&self, o: &Ten) -> Ten {
        Ten {
            m: self.m + o.m,
            h: std::array::from_fn(|k| self.h[k] + o.h[k]),
            i: std::array::from_fn(|k| self.i[k] + o.i[k]),
        }
    }

    /// I S = (Ī_O z, z × h).
    #[inline(always)]
    fn s(&self) -> Force {
        Force { n: [self.i[4], self.i[5], self.i[2]], f: [-self.h[1], self.h[0], 0.0] }
    }
}

/// A spatial force (n, f).
#[derive(Clone, Copy)]
struct Force {
    n: [f64; 3],
    f: [f64; 3],
}

/// Q v = Rx(α) Rz(θ) v for the twist of placement code `C`.
#[inline(always)]
fn q_mul<const C: u32>((s, c): (f64, f64), v: &[f64; 3]) -> [f64; 3] {
    let u = [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]];
    match C & 3 {
        0 => u,
        1 => [u[0], -u[2], u[1]],
        _ => [u[0], u[2], -u[1]],
    }
}

/// ^λX*_i f = (Q n + p × Q f, Q f) for p = (a, 0, b) with the non-zero components of code `C`.
#[inline(always)]
fn force_up<const C: u32>(sc: (f64, f64), p: &[f64; 3], f: &Force) -> Force {
    let fp = q_mul::<C>(sc, &f.f);
    let mut n = q_mul::<C>(sc, &f.n);
    if C >> 2 & 4 != 0 {
        n[0] -= p[2] * fp[1];
        n[1] += p[2] * fp[0];
    }
    if C >> 2 & 1 != 0 {
        n[1] -= p[0] * fp[2];
        n[2] += p[0] * fp[1];
    }
    Force { n, f: fp }
}

/// ^λX*_i I ^iX_λ for a rigid-body inertia (as [`crate::model::spatial::Xform::rigid_to_parent`]):
/// turned by Q, then its origin moved by −p (p = (a, 0, b), code `C`).
#[inline(always)]
fn rigid_up<const C: u32>((s, c): (f64, f64), p: &[f64; 3], b: &Ten) -> Ten {
    // Rz(θ) Ī Rz(θ)ᵀ, then the twist's signed permutation.
    let [xx, yy, zz, xy, xz, yz] = b.i;
    let (cc, ss, cs) = (c * c, s * s, c * s);
    let t = [
        cc * xx - 2.0 * cs * xy + ss * yy,
        ss * xx + 2.0 * cs * xy + cc * yy,
        zz,
        cs * (xx - yy) + (cc - ss) * xy,
        c * xz - s * yz,
        s * xz + c * yz,
    ];
    let mut i = match C & 3 {
        0 => t,
        1 => [t[0], t[2], t[1], -t[4], t[3], -t[5]],
        _ => [t[0], t[2], t[1], t[4], -t[3], -t[5]],
    };
    let h = q_mul::<C>((s, c), &b.h);
    let (on_x, on_z) = (C >> 2 & 1 != 0, C >> 2 & 4 != 0);
    let mut hp = h;
    // With h' = h + m p: Ī' = Ī + (p·(h + h'))1 − h pᵀ − p h'ᵀ, and p_y = 0.
    if on_x {
        hp[0] += b.m * p[0];
        let gx = p[0] * (h[0] + hp[0]);
        i[1] += gx;
        i[2] += gx;
        i[3] -= p[0] * hp[1];
        i[4] -= p[0] * hp[2];
    }
    if on_z {
        hp[2] += b.m * p[2];
        let gz = p[2] * (h[2] + hp[2]);
        i[0] += gz;
        i[1] += gz;
        i[4] -= p[2] * h[0];
        i[5] -= p[2] * h[1];
    }
    Ten { m: b.m, h: hp, i }
}

/// Table 6.2 unrolled for placements M_1 … M_5 of codes `C1` … `C5`.
#[inline(always)]
fn unrolled<const C1: u32, const C2: u32, const C3: u32, const C4: u32, const C5: u32>(
    chain: &SpatialBodies,
    q: &Vector6<f64>,
) -> Matrix6<f64> {
    let (sin, cos) = trig::sin_cos6(&(*q).into());
    let sc = |i: usize| (sin[i], cos[i]);
    let p: [[f64; 3]; NJ + 1] = chain.pos.map(Into::into);
    let b: [Ten; NJ] = chain.inertia.each_ref().map(Ten::of);
    // ^iX_λ(i) for i = 1 … 5, on forces and on inertias.
    let f1 = |f: &Force| force_up::<C1>(sc(1), &p[1], f);
    let f2 = |f: &Force| force_up::<C2>(sc(2), &p[2], f);
    let f3 = |f: &Force| force_up::<C3>(sc(3), &p[3], f);
    let f4 = |f: &Force| force_up::<C4>(sc(4), &p[4], f);
    let f5 = |f: &Force| force_up::<C5>(sc(5), &p[5], f);
    let ic5 = b[5];
    let ic4 = b[4].plus(&rigid_up::<C5>(sc(5), &p[5], &ic5));
    let ic3 = b[3].plus(&rigid_up::<C4>(sc(4), &p[4], &ic4));
    let ic2 = b[2].plus(&rigid_up::<C3>(sc(3), &p[3], &ic3));
    let ic1 = b[1].plus(&rigid_up::<C2>(sc(2), &p[2], &ic2));
    let ic0 = b[0].plus(&rigid_up::<C1>(sc(1), &p[1], &ic1));
    let mut u = [[0.0; NJ]; NJ]; // u[j][i] = H_ji, j ≤ i
    let f = ic5.s();
    u[5][5] = f.n[2];
    let f = f5(&f);
    u[4][5] = f.n[2];
    let f = f4(&f);
    u[3][5] = f.n[2];
    let f = f3(&f);
    u[2][5] = f.n[2];
    let f = f2(&f);
    u[1][5] = f.n[2];
    u[0][5] = f1(&f).n[2];
    let f = ic4.s();
    u[4][4] = f.n[2];
    let f = f4(&f);
    u[3][4] = f.n[2];
    let f = f3(&f);
    u[2][4] = f.n[2];
    let f = f2(&f);
    u[1][4] = f.n[2];
    u[0][4] = f1(&f).n[2];
    let f = ic3.s();
    u[3][3] = f.n[2];
    let f = f3(&f);
    u[2][3] = f.n[2];
    let f = f2(&f);
    u[1][3] = f.n[2];
    u[0][3] = f1(&f).n[2];
    let f = ic2.s();
    u[2][2] = f.n[2];
    let f = f2(&f);
    u[1][2] = f.n[2];
    u[0][2] = f1(&f).n[2];
    let f = ic1.s();
    u[1][1] = f.n[2];
    u[0][1] = f1(&f).n[2];
    u[0][0] = ic0.i[2];
    Matrix6::from_fn(|r, c| if r <= c { u[r][c] } else { u[c][r] })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unrolled code agrees with the general one on the M-16iB (any payload), to 1e-12 of M's largest element.
    #[test]
    fn unrolled_matches_the_general_code() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for payload in [0.0, 2.0, 20.0] {
            let robot = Robot::m16ib(payload);
            let chain = &robot.bodies().spatial;
            assert_eq!(chain.structure, pack(TRANSFORMS, 5), "the M-16iB runs the unrolled code");
            for _ in 0..2000 {
                let q = Vector6::from_fn(|_, _| 4.0 * next());
                let fast = dispatch(chain, &q);
                let reference = crba(chain, &q);
                assert_eq!(fast, fast.transpose());
                let err = (fast - reference).amax();
                assert!(err <= 1e-12 * reference.amax(), "payload {payload}, q {q:?}: error {err:e}");
            }
        }
    }
}

//! Forward dynamics θ̈ = M(θ)⁻¹ (τ − h(θ, θ̇)) by the articulated-body
//! algorithm, in three passes: Featherstone, *Rigid Body Dynamics Algorithms*
//! (2008), §7.3 and Table 7.1 (p. 132).
//!
//! The bodies are those of `spatial` (spatial.rs): body i carries G_i = F_i·Rz(θ_i),
//! and the payload (member 7, rigidly fixed to link 6 at O_7) is folded into
//! body 6. Gravity enters as a fictitious acceleration of the base,
//! a_0 = (0, −g), as in [`crate::dynamics::rnea`] (c̈_0 = −g). Symbols, as in the book:
//!
//! - ^iX_λ(i): the transform from body i−1's coordinates to body i's (`x_up`);
//! - S_i = [0, 0, 1, 0, 0, 0]: joint i's motion subspace in G_i;
//! - v_i: body i's spatial velocity; c_i = v_i × S_i θ̇_i its velocity-product
//!   acceleration; a_i its spatial acceleration;
//! - I^A_i, p^A_i: the articulated-body inertia and bias force of the subtree
//!   of bodies i…6, starting from the rigid-body I_i and v_i ×* I_i v_i;
//! - U_i = I^A_i S_i, D_i = S_iᵀ U_i + a_i, u_i = τ_i − S_iᵀ p^A_i, with a_i
//!   the rotor's inertia reflected to joint i, N²·J_m (Pinocchio's armature;
//!   zero unless set by [`Robot::with_armature`]);
//! - I^a_i, p^a_i: what body i's subtree passes on to its parent.
//!
//! The passes, Table 7.1:
//!
//! ```text
//! outward, i = 1 … 6:  v_i = ^iX_λ(i) v_λ(i) + S_i θ̇_i          (v_0 = 0)
//!                      c_i = v_i × S_i θ̇_i
//!                      I^A_i = I_i ;  p^A_i = v_i ×* I_i v_i
//! inward,  i = 6 … 1:  U_i = I^A_i S_i ;  D_i = S_iᵀ U_i + a_i ;  u_i = τ_i − S_iᵀ p^A_i
//!                      I^a_i = I^A_i − U_i D_i⁻¹ U_iᵀ
//!                      p^a_i = p^A_i + I^a_i c_i + U_i D_i⁻¹ u_i
//!                      I^A_λ(i) += ^λX*_i I^a_i ^iX_λ(i) ;  p^A_λ(i) += ^λX*_i p^a_i
//! outward, i = 1 … 6:  a'_i = ^iX_λ(i) a_λ(i) + c_i              (a_0 = (0, −g))
//!                      θ̈_i = (u_i − U_iᵀ a'_i) / D_i
//!                      a_i = a'_i + S_i θ̈_i
//! ```
//!
//! With S_i a selection, U_i is the third column of I^A_i, D_i its (3, 3)
//! element and S_iᵀ p the angular z component of p. The inertias are kept as
//! 3×3 blocks and the transforms as a rotation and a translation (no 6×6
//! products); I^A_i is formed on the way in, as I_i plus what body i+1
//! passes on, and the z components of c_i, which vanish, are not multiplied.
//! The passes are unrolled over the six transforms, each built once per
//! call; for the built-in M-16iB's structure (`presets::m16ib::TRANSFORMS`: twists
//! 0, ±90° as signed permutations, the zeros of r) they are compiled for it
//! (`spatial::XformK`), and I^a_i's row and column S_i, which vanish
//! (I^a_i S_i = U_i − U_i D_i⁻¹ D_i = 0 when a_i = 0), are neither formed nor turned.
//! Body 1 moves against the fixed base (v_1 = S_1 θ̇_1, c_1 = 0), and of
//! what body 2 passes on to it only the column S_1 is formed.
//! On x86-64 with AVX2 the same code is compiled for it and chosen at run
//! time (the same bits either way). No allocation.

use nalgebra::{Vector3, Vector6};

use crate::math::consts::NJ;
use crate::math::trig;
use crate::model::presets::m16ib::TRANSFORMS;
use crate::model::robot::Robot;
use crate::model::spatial::{Articulated, Rigid, SpatialBodies, Sv, Xform, XformK};
use crate::model::structure::{pack, Code};

/// θ̈ (rad/s²) for the motor torques τ (N·m) at θ, θ̇: the inverse of [`Robot::rnea`].
///
/// Needs M(θ) positive definite, as it is when every moving body has mass and
/// inertia ([`Robot::check_dynamics`]); a joint that moves no inertia at all
/// gives D_i = 0 and a non-finite θ̈.
pub fn forward_dynamics(robot: &Robot, q: &Vector6<f64>, qd: &Vector6<f64>, tau: &Vector6<f64>) -> Vector6<f64> {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor supports AVX2, checked just above.
            return unsafe { one_avx2(robot, q, qd, tau) };
        }
    }
    aba(&robot.bodies().spatial, q, qd, tau)
}

/// θ̈ of each state (rows of the row-major N×6 `q`, `qd`, `tau`) into a row
/// of `qdd_out`: the work of [`crate::dynamics::batch::forward_dynamics_batch`], with
/// the chain's constants prepared once. The same bits as [`forward_dynamics`].
pub(crate) fn forward_dynamics_rows(robot: &Robot, q: &[f64], qd: &[f64], tau: &[f64], qdd_out: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor supports AVX2, checked just above.
            return unsafe { rows_avx2(robot, q, qd, tau, qdd_out) };
        }
    }
    rows(robot, q, qd, tau, qdd_out)
}

#[inline(always)]
fn rows(robot: &Robot, q: &[f64], qd: &[f64], tau: &[f64], qdd_out: &mut [f64]) {
    let chain = &robot.bodies().spatial;
    let row = Vector6::from_column_slice;
    let states = q.chunks_exact(NJ).zip(qd.chunks_exact(NJ)).zip(tau.chunks_exact(NJ));
    for (((q, qd), tau), out) in states.zip(qdd_out.chunks_exact_mut(NJ)) {
        out.copy_from_slice(aba(chain, &row(q), &row(qd), &row(tau)).as_slice());
    }
}

// The same code compiled for AVX2 (three-operand instructions; the same arithmetic, so the same bits).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn one_avx2(robot: &Robot, q: &Vector6<f64>, qd: &Vector6<f64>, tau: &Vector6<f64>) -> Vector6<f64> {
    aba(&robot.bodies().spatial, q, qd, tau)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn rows_avx2(robot: &Robot, q: &[f64], qd: &[f64], tau: &[f64], qdd_out: &mut [f64]) {
    rows(robot, q, qd, tau, qdd_out)
}

/// A transform ^iX_λ(i), as the three passes use it: [`Xform`] decided at
/// run time, or [`XformK`] compiled for a known structure.
trait Up {
    /// Whether I^a's row and column S are taken as the zeros they are.
    const NULL_Z: bool;
    fn motion(&self, m: &Sv) -> Sv;
    fn force_to_parent(&self, f: &Sv) -> Sv;
    fn articulated_to_parent(&self, i: &Articulated) -> Articulated;
}

impl Up for Xform {
    const NULL_Z: bool = false;
    #[inline(always)]
    fn motion(&self, m: &Sv) -> Sv {
        Xform::motion(self, m)
    }
    #[inline(always)]
    fn force_to_parent(&self, f: &Sv) -> Sv {
        Xform::force_to_parent(self, f)
    }
    #[inline(always)]
    fn articulated_to_parent(&self, i: &Articulated) -> Articulated {
        Xform::articulated_to_parent(self, i)
    }
}

impl<const K: Code> Up for XformK<K> {
    const NULL_Z: bool = true;
    #[inline(always)]
    fn motion(&self, m: &Sv) -> Sv {
        XformK::motion(self, m)
    }
    #[inline(always)]
    fn force_to_parent(&self, f: &Sv) -> Sv {
        XformK::force_to_parent(self, f)
    }
    #[inline(always)]
    fn articulated_to_parent(&self, i: &Articulated) -> Articulated {
        XformK::articulated_to_parent(self, i)
    }
}

/// The three passes of Table 7.1, with the transforms compiled for the
/// built-in M-16iB's structure ([`TRANSFORMS`]) when the chain has it.
#[inline(always)]
fn aba(chain: &SpatialBodies, q: &Vector6<f64>, qd: &Vector6<f64>, tau: &Vector6<f64>) -> Vector6<f64> {
    const S: [Code; NJ] = TRANSFORMS;
    let (sin, cos) = trig::sin_cos6(&(*q).into());
    let sc = |i: usize| (sin[i], cos[i]);
    // Rotor inertias (armature) make D_i larger than S_iᵀ I^A_i S_i, so that I^a_i S_i ≠ 0:
    // the specialised passes, which take it as zero, serve only chains without them.
    if chain.structure == const { pack(TRANSFORMS, 5) } && chain.armature == [0.0; NJ] {
        let x = (
            chain.xup_k::<{ S[0] }>(0, sc(0)),
            chain.xup_k::<{ S[1] }>(1, sc(1)),
            chain.xup_k::<{ S[2] }>(2, sc(2)),
            chain.xup_k::<{ S[3] }>(3, sc(3)),
            chain.xup_k::<{ S[4] }>(4, sc(4)),
            chain.xup_k::<{ S[5] }>(5, sc(5)),
        );
        passes(chain, &x, qd, tau)
    } else {
        let x_up = |i: usize| chain.xup(i, sc(i)); // ^iX_λ(i), packed when needed
        passes(chain, &(x_up(0), x_up(1), x_up(2), x_up(3), x_up(4), x_up(5)), qd, tau)
    }
}

/// What the inward pass keeps of joint i for the last pass: U_i, 1 / D_i, u_i.
#[derive(Clone, Copy)]
struct Joint {
    u_vec: Sv,
    d_inv: f64,
    u: f64,
}

/// Outward: v_i = ^iX_λ(i) v_λ(i) + S_i θ̇_i, c_i, and the rigid bias force p_i = v_i ×* I_i v_i.
#[inline(always)]
fn outward<X: Up>(x: &X, v_parent: &Sv, qd: f64, inertia: &Rigid) -> (Sv, Sv, Sv) {
    let mut v = x.motion(v_parent);
    v.ang.z += qd;
    (v, v.cross_z(qd), v.cross_force(&inertia.mul(&v)))
}

/// Inward, joint i: I^A_i, p^A_i from I_i, p_i and what body i+1 passes on; U_i, D_i⁻¹, u_i.
#[inline(always)]
fn joint(
    i_child: &Articulated,
    p_child: &Sv,
    inertia: &Rigid,
    p: &Sv,
    tau: f64,
    armature: f64,
) -> (Articulated, Sv, Joint) {
    let i_a = i_child.plus_rigid(inertia);
    let p_a = *p + *p_child;
    let u_vec = i_a.mul_s();
    let d_inv = 1.0 / (u_vec.ang.z + armature); // D_i = S_iᵀ U_i + N²J_m
    (i_a, p_a, Joint { u_vec, d_inv, u: tau - p_a.ang.z })
}

/// Inward: I^a_i and p^a_i, what body i's subtree passes on to its parent (in body i's coordinates).
#[inline(always)]
fn small<X: Up>(i_a: &Articulated, p_a: &Sv, j: &Joint, c: &Sv) -> (Articulated, Sv) {
    if X::NULL_Z {
        let i_small = i_a.minus_rank_one_null_z(&j.u_vec, j.d_inv);
        let p_small = *p_a + i_small.mul_planar_null_z(c) + j.u_vec * (j.u * j.d_inv);
        (i_small, p_small)
    } else {
        let i_small = i_a.minus_rank_one(&j.u_vec, j.d_inv);
        let p_small = *p_a + i_small.mul_planar(c) + j.u_vec * (j.u * j.d_inv);
        (i_small, p_small)
    }
}

/// Inward: what body i's subtree passes on to its parent, ^λX*_i I^a_i ^iX_λ(i) and ^λX*_i p^a_i.
#[inline(always)]
fn pass_on<X: Up>(x: &X, i_a: &Articulated, p_a: &Sv, j: &Joint, c: &Sv) -> (Articulated, Sv) {
    let (i_small, p_small) = small::<X>(i_a, p_a, j, c);
    (x.articulated_to_parent(&i_small), x.force_to_parent(&p_small))
}

/// Inward, body 2 to body 1: of ^λX*_2 I^a_2 ^2X_λ only the column S_1, which is
/// all joint 1 needs (U_1 = I^A_1 S_1): ^λX*_2 (I^a_2 (^2X_λ S_1)); and ^λX*_2 p^a_2.
#[inline(always)]
fn pass_on_to_first<X: Up>(x: &X, i_a: &Articulated, p_a: &Sv, j: &Joint, c: &Sv) -> (Sv, Sv) {
    let (i_small, p_small) = small::<X>(i_a, p_a, j, c);
    let m = x.motion(&Sv::new(Vector3::z(), Vector3::zeros())); // ^2X_λ S_1
    let (a, b, cc) = (&i_small.a, &i_small.b, &i_small.c);
    let f = Sv::new(a * m.ang + b * m.lin, b.tr_mul(&m.ang) + cc * m.lin);
    (x.force_to_parent(&f), x.force_to_parent(&p_small))
}

/// Outward: a_i and θ̈_i from a_λ(i).
#[inline(always)]
fn accel<X: Up>(x: &X, a: &Sv, c: Option<&Sv>, j: &Joint) -> (Sv, f64) {
    let mut a_prime = x.motion(a);
    if let Some(c) = c {
        a_prime += *c;
    }
    let qdd = (j.u - j.u_vec.dot(&a_prime)) * j.d_inv;
    a_prime.ang.z += qdd; // a_i = a'_i + S_i θ̈_i
    (a_prime, qdd)
}

/// The passes over the six transforms, unrolled so that each may have a structure of its own.
/// Body 1 moves against the fixed base: v_1 = S_1 θ̇_1, c_1 = 0.
#[inline(always)]
fn passes<X1: Up, X2: Up, X3: Up, X4: Up, X5: Up, X6: Up>(
    chain: &SpatialBodies,
    x: &(X1, X2, X3, X4, X5, X6),
    qd: &Vector6<f64>,
    tau: &Vector6<f64>,
) -> Vector6<f64> {
    let (b, arm) = (&chain.inertia, &chain.armature);
    // Outward pass: velocities, velocity-product accelerations, bias forces.
    let v1 = Sv::new(Vector3::new(0.0, 0.0, qd[0]), Vector3::zeros());
    let p1 = v1.cross_force(&b[0].mul(&v1));
    let (v2, c2, p2) = outward(&x.1, &v1, qd[1], &b[1]);
    let (v3, c3, p3) = outward(&x.2, &v2, qd[2], &b[2]);
    let (v4, c4, p4) = outward(&x.3, &v3, qd[3], &b[3]);
    let (v5, c5, p5) = outward(&x.4, &v4, qd[4], &b[4]);
    let (_, c6, p6) = outward(&x.5, &v5, qd[5], &b[5]);

    // Inward pass: articulated inertias and bias forces. I^A_i and p^A_i are
    // I_i and p_i plus what body i+1 passes on, so only that is carried.
    let (i0, p0) = (Articulated::default(), Sv::default());
    let (i_a, p_a, j6) = joint(&i0, &p0, &b[5], &p6, tau[5], arm[5]);
    let (i_c, p_c) = pass_on(&x.5, &i_a, &p_a, &j6, &c6);
    let (i_a, p_a, j5) = joint(&i_c, &p_c, &b[4], &p5, tau[4], arm[4]);
    let (i_c, p_c) = pass_on(&x.4, &i_a, &p_a, &j5, &c5);
    let (i_a, p_a, j4) = joint(&i_c, &p_c, &b[3], &p4, tau[3], arm[3]);
    let (i_c, p_c) = pass_on(&x.3, &i_a, &p_a, &j4, &c4);
    let (i_a, p_a, j3) = joint(&i_c, &p_c, &b[2], &p3, tau[2], arm[2]);
    let (i_c, p_c) = pass_on(&x.2, &i_a, &p_a, &j3, &c3);
    let (i_a, p_a, j2) = joint(&i_c, &p_c, &b[1], &p2, tau[1], arm[1]);
    let (u_c, p_c) = pass_on_to_first(&x.1, &i_a, &p_a, &j2, &c2);
    let u_vec = b[0].mul_s() + u_c; // U_1 = I_1 S_1 + ^λX*_2 I^a_2 ^2X_λ S_1
    let j1 = Joint { u_vec, d_inv: 1.0 / (u_vec.ang.z + arm[0]), u: tau[0] - (p1 + p_c).ang.z };

    // Outward pass: accelerations.
    let (a, qdd1) = accel(&x.0, &chain.a_base, None, &j1);
    let (a, qdd2) = accel(&x.1, &a, Some(&c2), &j2);
    let (a, qdd3) = accel(&x.2, &a, Some(&c3), &j3);
    let (a, qdd4) = accel(&x.3, &a, Some(&c4), &j4);
    let (a, qdd5) = accel(&x.4, &a, Some(&c5), &j5);
    let (_, qdd6) = accel(&x.5, &a, Some(&c6), &j6);
    Vector6::new(qdd1, qdd2, qdd3, qdd4, qdd5, qdd6)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The forward dynamics as it was before the passes were unrolled and
    /// specialised (the three passes of Table 7.1 in loops, the transforms
    /// decided at run time): the reference the fast code is checked against.
    fn reference(chain: &SpatialBodies, q: &Vector6<f64>, qd: &Vector6<f64>, tau: &Vector6<f64>) -> Vector6<f64> {
        let (sin, cos) = trig::sin_cos6(&(*q).into());
        let x_up = |i: usize| chain.xup(i, (sin[i], cos[i])); // ^iX_λ(i), packed when needed

        // Outward pass: velocities, velocity-product accelerations, bias forces.
        let mut c = [Sv::default(); NJ];
        let mut p = [Sv::default(); NJ]; // v_i ×* I_i v_i, the rigid part of p^A_i
        let mut v = Sv::default(); // v_0
        for i in 0..NJ {
            let v_j = Sv::new(Vector3::new(0.0, 0.0, qd[i]), Vector3::zeros()); // S_i θ̇_i
            v = if i == 0 { v_j } else { x_up(i).motion(&v) + v_j };
            c[i] = v.cross_z(qd[i]);
            p[i] = v.cross_force(&chain.inertia[i].mul(&v));
        }

        // Inward pass: articulated inertias and bias forces. I^A_i and p^A_i are
        // I_i and p_i plus what body i+1 passes on, so only that is carried.
        let mut u_vec = [Sv::default(); NJ]; // U_i
        let mut d_inv = [0.0; NJ]; // 1 / D_i
        let mut u = [0.0; NJ]; // u_i
        let (mut i_child, mut p_child) = (Articulated::default(), Sv::default());
        for i in (0..NJ).rev() {
            let i_a = i_child.plus_rigid(&chain.inertia[i]); // I^A_i
            let p_a = p[i] + p_child; // p^A_i
            u_vec[i] = i_a.mul_s();
            d_inv[i] = 1.0 / (u_vec[i].ang.z + chain.armature[i]);
            u[i] = tau[i] - p_a.ang.z;
            if i > 0 {
                let i_small = i_a.minus_rank_one(&u_vec[i], d_inv[i]);
                let p_small = p_a + i_small.mul_planar(&c[i]) + u_vec[i] * (u[i] * d_inv[i]);
                i_child = x_up(i).articulated_to_parent(&i_small);
                p_child = x_up(i).force_to_parent(&p_small);
            }
        }

        // Outward pass: accelerations.
        let mut qdd = Vector6::zeros();
        let mut a = chain.a_base; // a_0
        for i in 0..NJ {
            let a_prime = x_up(i).motion(&a) + c[i];
            qdd[i] = (u[i] - u_vec[i].dot(&a_prime)) * d_inv[i];
            a = a_prime;
            a.ang.z += qdd[i]; // a_i = a'_i + S_i θ̈_i
        }
        qdd
    }

    /// A state in the joint ranges, moderate speeds and torques, from a simple generator.
    fn states(n: usize) -> impl Iterator<Item = (Vector6<f64>, Vector6<f64>, Vector6<f64>)> {
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        (0..n).map(move |_| {
            let v = |k: f64, next: &mut dyn FnMut() -> f64| Vector6::from_fn(|_, _| k * next());
            (v(3.0, &mut next), v(2.0, &mut next), v(100.0, &mut next))
        })
    }

    #[test]
    fn the_m16ib_runs_the_specialised_passes() {
        for kg in [0.0, 2.0, 20.0] {
            assert_eq!(Robot::m16ib(kg).bodies().spatial.structure, pack(TRANSFORMS, 5));
        }
    }

    #[test]
    fn equals_the_reference_within_1e_12() {
        let robots = [Robot::m16ib(0.0), Robot::m16ib(2.0), Robot::m16ib(20.0)];
        for robot in &robots {
            let chain = &robot.bodies().spatial;
            for (q, qd, tau) in states(2000) {
                let (fast, slow) = (forward_dynamics(robot, &q, &qd, &tau), reference(chain, &q, &qd, &tau));
                let rel = (fast - slow).amax() / slow.amax().max(1.0);
                assert!(rel < 1e-12, "{rel:e} at q = {q:?}");
                assert_eq!(aba(chain, &q, &qd, &tau), fast, "the AVX2 build and the plain one agree");
            }
        }
    }
}

//! Batch throughput for `Robot.rnea`: the recursion of `m16ib_core::rnea`
//! (eqs. 2–17 of the report) run on L states at once, one state per SIMD lane.
//!
//! It is a transcription of `m16ib_core::rnea::inverse_dynamics` restricted to
//! τ, and gives the same torques **bit for bit**: every lane performs the
//! core's floating-point operations in the core's order (nalgebra's 3×3 products
//! sum left to right, its cross products are (a₁b₂ − a₂b₁, …), `e·θ̇` keeps its
//! `0·θ̇` terms, sin/cos come from the same libm calls), and Rust never fuses a
//! multiply and an add. Only the work that does not change any result is
//! removed: c_i and ċ_i (τ does not depend on them) and the sin/cos of the
//! constant twists α_i (computed once). The pytest suite checks batch ==
//! per-state calls (the core's `rnea`) bit for bit; if the core's recursion
//! changes, this file must follow.
//!
//! The lane loops are plain Rust; the same generic code is compiled for
//! AVX-512 (8 lanes) and AVX2 (4 lanes) and chosen at run time.

use std::ops::{Add, Mul, Sub};

use m16ib_core::robot::{Robot, NJ, NM};
use nalgebra::Vector6;

/// L values, one per state.
#[derive(Clone, Copy)]
struct V<const L: usize>([f64; L]);

impl<const L: usize> V<L> {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        V([x; L])
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        #[allow(clippy::assign_op_pattern)]
        impl<const L: usize> $tr for V<L> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                let mut r = self.0;
                for l in 0..L {
                    r[l] = r[l] $op o.0[l];
                }
                V(r)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);

/// A constant times every lane.
impl<const L: usize> Mul<V<L>> for f64 {
    type Output = V<L>;
    #[inline(always)]
    #[allow(clippy::assign_op_pattern)]
    fn mul(self, o: V<L>) -> V<L> {
        let mut r = o.0;
        for x in r.iter_mut() {
            *x = self * *x;
        }
        V(r)
    }
}

type V3<const L: usize> = [V<L>; 3];
/// A 3×3 matrix by rows.
type M3<const L: usize> = [[V<L>; 3]; 3];

#[inline(always)]
fn add3<const L: usize>(a: V3<L>, b: V3<L>) -> V3<L> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// a × b as nalgebra computes it.
#[inline(always)]
fn cross<const L: usize>(a: V3<L>, b: V3<L>) -> V3<L> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// a × b for a constant a.
#[inline(always)]
fn cross_ca<const L: usize>(a: [f64; 3], b: V3<L>) -> V3<L> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// a × b for a constant b (each product b_j·a_i equals a_i·b_j).
#[inline(always)]
fn cross_cb<const L: usize>(a: V3<L>, b: [f64; 3]) -> V3<L> {
    [
        b[2] * a[1] - b[1] * a[2],
        b[0] * a[2] - b[2] * a[0],
        b[1] * a[0] - b[0] * a[1],
    ]
}

/// M v, each row summed left to right (nalgebra's gemv order).
#[inline(always)]
fn mv<const L: usize>(m: &M3<L>, v: V3<L>) -> V3<L> {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

/// Mᵀ v.
#[inline(always)]
fn mtv<const L: usize>(m: &M3<L>, v: V3<L>) -> V3<L> {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

/// M v for a constant M.
#[inline(always)]
fn cmv<const L: usize>(m: &[[f64; 3]; 3], v: V3<L>) -> V3<L> {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

/// The robot's constants, as the core computes them.
pub struct Consts {
    sin_alpha: [f64; NJ],
    cos_alpha: [f64; NJ],
    a: [f64; NJ],
    b: [f64; NJ],
    rho: [[f64; 3]; NM],
    mass_rho: [[f64; 3]; NM],
    mass: [f64; NM],
    inertia: [[[f64; 3]; 3]; NM],
    gravity: [f64; 3],
}

impl Consts {
    pub fn new(r: &Robot) -> Self {
        let sc: [(f64, f64); NJ] = std::array::from_fn(|i| r.dh[i].alpha.sin_cos());
        Consts {
            sin_alpha: sc.map(|x| x.0),
            cos_alpha: sc.map(|x| x.1),
            a: std::array::from_fn(|i| r.dh[i].a),
            b: std::array::from_fn(|i| r.dh[i].b),
            rho: std::array::from_fn(|i| r.members[i].rho.into()),
            mass_rho: std::array::from_fn(|i| (r.members[i].rho * r.members[i].mass).into()),
            mass: std::array::from_fn(|i| r.members[i].mass),
            inertia: std::array::from_fn(|i| {
                std::array::from_fn(|j| std::array::from_fn(|k| r.members[i].inertia[(j, k)]))
            }),
            gravity: r.gravity.into(),
        }
    }

    /// (Q_i, a_i) of `DhRow::transform` for member i (0-based) from sin θ_i, cos θ_i.
    #[inline(always)]
    fn transform<const L: usize>(&self, i: usize, s: V<L>, c: V<L>) -> (M3<L>, V3<L>) {
        let (sa, ca) = (self.sin_alpha[i], self.cos_alpha[i]);
        let q = [
            [c, (-ca) * s, sa * s],
            [s, ca * c, (-sa) * c],
            [V::splat(0.0), V::splat(sa), V::splat(ca)],
        ];
        (q, [self.a[i] * c, self.a[i] * s, V::splat(self.b[i])])
    }
}

/// τ of L states from sin θ, cos θ, θ̇, θ̈ (per joint, one lane per state).
#[inline(always)]
fn lanes<const L: usize>(
    k: &Consts,
    s: &[V<L>; NJ],
    c: &[V<L>; NJ],
    qd: &[V<L>; NJ],
    qdd: &[V<L>; NJ],
) -> [V<L>; NJ] {
    let z = V::splat(0.0);
    let one = V::splat(1.0);
    let zero3 = [z, z, z];
    let identity = [[one, z, z], [z, one, z], [z, z, one]]; // member 7: Q_7 = 1, a_7 = 0
    let member = |i: usize| {
        if i < NJ {
            k.transform(i, s[i], c[i])
        } else {
            (identity, zero3)
        }
    };

    // Outward recursion, eqs. (3)–(10), members 1 … 7 (index i = member − 1).
    let (mut w_all, mut wd_all, mut cdd_all) = ([zero3; NM], [zero3; NM], [zero3; NM]);
    let (mut w, mut wd, mut delta) = (zero3, zero3, zero3);
    let g = k.gravity;
    let mut cdd = [V::splat(-g[0]), V::splat(-g[1]), V::splat(-g[2])]; // c̈_0 = −g
    for i in 0..NM {
        let (qi, ai) = member(i);
        let (thd, thdd) = if i < NJ { (qd[i], qdd[i]) } else { (z, z) };
        let rho = k.rho[i];
        let e_thd = [0.0 * thd, 0.0 * thd, 1.0 * thd];
        let e_thdd = [0.0 * thdd, 0.0 * thdd, 1.0 * thdd];
        let w_i = mtv(&qi, add3(w, e_thd)); // eq. (3)
        let wd_i = mtv(&qi, add3(add3(wd, cross(w, e_thd)), e_thdd)); // eq. (4)
        let qa = mtv(&qi, ai);
        let delta_i = [
            qa[0] - V::splat(rho[0]),
            qa[1] - V::splat(rho[1]),
            qa[2] - V::splat(rho[2]),
        ]; // eq. (5)
        let u = cross(w, delta); // eq. (7)
        let v_i = cross_cb(w_i, rho); // eq. (8)
        let cdd_i = add3(
            add3(
                mtv(&qi, add3(add3(cdd, cross(wd, delta)), cross(w, u))),
                cross_cb(wd_i, rho),
            ),
            cross(w_i, v_i),
        ); // eq. (10)
        (w_all[i], wd_all[i], cdd_all[i]) = (w_i, wd_i, cdd_i);
        (w, wd, cdd, delta) = (w_i, wd_i, cdd_i, delta_i);
    }

    // Inward recursion, eqs. (11)–(17), members 7 … 1.
    let mut tau = [z; NJ];
    let (mut f_next, mut sigma_next) = (zero3, zero3);
    for i in (0..NM).rev() {
        let (qi, ai) = member(i);
        let (m, cdd_i) = (k.mass[i], cdd_all[i]);
        let f_i = mv(
            &qi,
            add3([m * cdd_i[0], m * cdd_i[1], m * cdd_i[2]], f_next),
        ); // eqs. (12)–(13)
        let (om, omd, inertia) = (w_all[i], wd_all[i], &k.inertia[i]);
        let h_dot = add3(cmv(inertia, omd), cross(om, cmv(inertia, om))); // eq. (17)
        let sigma_i = mv(
            &qi,
            add3(
                add3(
                    add3(h_dot, cross_ca(k.mass_rho[i], cdd_i)),
                    cross(mtv(&qi, ai), f_next),
                ),
                sigma_next,
            ),
        ); // eq. (16)
        if i < NJ {
            tau[i] = sigma_i[2];
        }
        (f_next, sigma_next) = (f_i, sigma_i);
    }
    tau
}

/// τ for row-major (n, 6) slices, L rows at a time; the last n mod L rows by the core's `rnea`.
#[inline(always)]
fn rows<const L: usize>(
    robot: &Robot,
    k: &Consts,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) {
    let n = tau.len() / NJ;
    let full = n / L * L;
    for g in (0..full).step_by(L) {
        let mut s = [V::splat(0.0); NJ];
        let (mut c, mut vd, mut vdd) = (s, s, s);
        for l in 0..L {
            for j in 0..NJ {
                let x = (g + l) * NJ + j;
                (s[j].0[l], c[j].0[l]) = q[x].sin_cos();
                vd[j].0[l] = qd[x];
                vdd[j].0[l] = qdd[x];
            }
        }
        let t = lanes::<L>(k, &s, &c, &vd, &vdd);
        for l in 0..L {
            for j in 0..NJ {
                tau[(g + l) * NJ + j] = t[j].0[l];
            }
        }
    }
    for r in full..n {
        let v = |x: &[f64]| Vector6::from_column_slice(&x[r * NJ..(r + 1) * NJ]);
        tau[r * NJ..(r + 1) * NJ].copy_from_slice(robot.rnea(&v(q), &v(qd), &v(qdd)).as_slice());
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn rows_avx512(
    robot: &Robot,
    k: &Consts,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) {
    rows::<8>(robot, k, q, qd, qdd, tau)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn rows_avx2(
    robot: &Robot,
    k: &Consts,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) {
    rows::<4>(robot, k, q, qd, qdd, tau)
}

/// τ (N·m) for row-major (n, 6) slices of finite θ, θ̇, θ̈ into `tau`, with the
/// widest lanes this CPU has.
pub fn rnea_rows(robot: &Robot, k: &Consts, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU has AVX-512F.
            return unsafe { rows_avx512(robot, k, q, qd, qdd, tau) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2.
            return unsafe { rows_avx2(robot, k, q, qd, qdd, tau) };
        }
    }
    rows::<4>(robot, k, q, qd, qdd, tau)
}

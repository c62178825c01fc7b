//! The Newton–Euler recursion of [`crate::dynamics::rnea`] rearranged for speed, on the
//! body constants of [`crate::model::bodies`] (any chain; the built-in M-16iB's
//! structure gets code of its own); [`crate::dynamics::rnea::rnea`] stays the
//! reference it is tested against. [`Robot::rnea`](crate::Robot::rnea) runs it.
//!
//! The same equations, rearranged the classic way:
//! - the payload (member 7) is folded into link 6: one composite body;
//! - each body's inertia is taken about its joint origin O_i,
//!   I_O = I + m (|ρ|² 1 − ρ ρᵀ), with its first moment m ρ; so the outward
//!   pass carries the acceleration a of the origins, not of the centres:
//!   a_{i+1} = Q_iᵀ a_i + ω̇_i × r_i + ω_i × (ω_i × r_i), with r_i = Q_iᵀ a_i
//!   constant for a DH row, and the inward pass applies
//!   F = m Q_iᵀa_i + ω̇ × mρ + ω × (ω × mρ) + F_{i+1},
//!   σ = I_O ω̇ + ω × I_O ω + mρ × Q_iᵀa_i + r_i × F_{i+1} + σ_{i+1}
//!   (eqs. 12–17 with the centre-of-mass terms expanded);
//! - Q_i = Rz(θ_i) Rx(α_i) is applied as a planar rotation and, for the
//!   twists 0 and ±90° of the M-16iB, a signed permutation; the products with
//!   the structural zeros of r_i, mρ_i and I_O are left out at compile time;
//!   for a general chain (T_i = Rz(θ_i) M_i, [`crate::model::chain`]) Rx(α_i)
//!   becomes the rotation R_i of M_i, r_i = R_iᵀ p_i, and a_1 = −g is taken
//!   into F_1;
//! - the six sines and cosines at once ([`trig::sin_cos6`]), no allocation.
//!
//! The arithmetic is generic over [`Real`]: `f64` for one state, [`Lanes`]
//! for several states at once in SIMD registers (the batch entry point).
//! Both run the same operations in the same order, so they agree bit for bit.

use nalgebra::Vector6;
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

use crate::math::consts::NJ;
use crate::math::trig;
use crate::model::bodies::{Bodies, Body};
use crate::model::presets::m16ib::{BODY6, STRUCTURE};
use crate::model::structure::{i_mask, m_rho_mask, pack, permute, r_mask, twist_of, Code, Twist, ANY};

/// The scalar arithmetic of the recursion.
pub trait Real:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self> + AddAssign + SubAssign
{
    /// The constant `x` in every lane.
    fn splat(x: f64) -> Self;
    /// sin and cos of six joint angles.
    fn sin_cos6(q: &[Self; NJ]) -> ([Self; NJ], [Self; NJ]);
    /// a·b + c: rounded once (a fused multiply–add) for a fused type, else `a * b + c`.
    fn mul_add(a: Self, b: Self, c: Self) -> Self;
    /// a·b − c, likewise.
    #[inline(always)]
    fn mul_sub(a: Self, b: Self, c: Self) -> Self {
        Self::mul_add(a, b, -c)
    }
}

impl Real for f64 {
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn sin_cos6(q: &[f64; NJ]) -> ([f64; NJ], [f64; NJ]) {
        trig::sin_cos6(q)
    }
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
    #[inline(always)]
    fn mul_sub(a: f64, b: f64, c: f64) -> f64 {
        a * b - c
    }
}

/// `N` states side by side: each operation applies lane by lane (and compiles
/// to SIMD instructions). With `FUSED`, [`Real::mul_add`] is one fused
/// multiply–add per lane: only for code compiled with the `fma` target feature
/// (elsewhere it would call the C library's `fma`, correct but slow), as
/// [`crate::dynamics::batch`] and [`Robot::rnea`](crate::Robot::rnea) do after checking the processor.
///
/// The widths in use (1, 2, 4, 8) implement [`Real`], each operation written out
/// lane by lane rather than as a loop over `N`: the same arithmetic, but a
/// recursion inlined for several states then holds no loops for the optimiser to
/// rotate, unroll and split (with loops, the batch's kernels took most of the
/// crate's compile time).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lanes<const N: usize, const FUSED: bool = false>(pub [f64; N]);

/// [`Real`] and its operators for `Lanes<$n, F>`, lane by lane: `$i` lists the lanes.
macro_rules! lanes {
    ($n:literal: $($i:literal)+) => {
        impl<const F: bool> Add for Lanes<$n, F> {
            type Output = Self;
            #[inline(always)]
            fn add(self, o: Self) -> Self {
                Lanes([$(self.0[$i] + o.0[$i]),+])
            }
        }
        impl<const F: bool> Sub for Lanes<$n, F> {
            type Output = Self;
            #[inline(always)]
            fn sub(self, o: Self) -> Self {
                Lanes([$(self.0[$i] - o.0[$i]),+])
            }
        }
        impl<const F: bool> Mul for Lanes<$n, F> {
            type Output = Self;
            #[inline(always)]
            fn mul(self, o: Self) -> Self {
                Lanes([$(self.0[$i] * o.0[$i]),+])
            }
        }
        impl<const F: bool> Neg for Lanes<$n, F> {
            type Output = Self;
            #[inline(always)]
            fn neg(self) -> Self {
                Lanes([$(-self.0[$i]),+])
            }
        }
        impl<const F: bool> AddAssign for Lanes<$n, F> {
            #[inline(always)]
            fn add_assign(&mut self, o: Self) {
                *self = *self + o;
            }
        }
        impl<const F: bool> SubAssign for Lanes<$n, F> {
            #[inline(always)]
            fn sub_assign(&mut self, o: Self) {
                *self = *self - o;
            }
        }
        impl<const F: bool> Real for Lanes<$n, F> {
            #[inline(always)]
            fn splat(x: f64) -> Self {
                Lanes([$({ let _ = $i; x }),+])
            }
            #[inline(always)]
            fn sin_cos6(q: &[Self; NJ]) -> ([Self; NJ], [Self; NJ]) {
                lanes_sin_cos6::<$n, F>(q)
            }
            #[inline(always)]
            fn mul_add(a: Self, b: Self, c: Self) -> Self {
                if F {
                    Lanes([$(a.0[$i].mul_add(b.0[$i], c.0[$i])),+])
                } else {
                    a * b + c
                }
            }
            #[inline(always)]
            fn mul_sub(a: Self, b: Self, c: Self) -> Self {
                if F {
                    Lanes([$(a.0[$i].mul_add(b.0[$i], -c.0[$i])),+])
                } else {
                    a * b - c
                }
            }
        }
    };
}
lanes!(1: 0);
lanes!(2: 0 1);
lanes!(4: 0 1 2 3);
lanes!(8: 0 1 2 3 4 5 6 7);

/// [`Real::sin_cos6`] of `N` states: per state, the same rule as [`trig::sin_cos6`].
#[inline(always)]
fn lanes_sin_cos6<const N: usize, const F: bool>(q: &[Lanes<N, F>; NJ]) -> ([Lanes<N, F>; NJ], [Lanes<N, F>; NJ]) {
    if N == 1 {
        // One state: the six joints side by side, as for `f64`.
        let q1 = q.map(|x| x.0[0]);
        let (s, c) = if F { trig::sin_cos6_fused(&q1) } else { trig::sin_cos6(&q1) };
        return (s.map(|x| Lanes([x; N])), c.map(|x| Lanes([x; N])));
    }
    let k = |j: usize| trig::kernel_n_with::<N, F>(&q[j].0);
    let sc = [k(0), k(1), k(2), k(3), k(4), k(5)];
    let (mut s, mut c) = (sc.map(|(s, _)| Lanes(s)), sc.map(|(_, c)| Lanes(c)));
    // The test runs on all lanes at once, without a branch per lane.
    let mut far = [false; N];
    for qj in q {
        for (f, x) in far.iter_mut().zip(&qj.0) {
            *f |= (x.abs() >= trig::KERNEL_LIMIT) | x.is_nan();
        }
    }
    if far.iter().fold(false, |a, &b| a | b) {
        for l in (0..N).filter(|&l| far[l]) {
            for j in 0..NJ {
                (s[j].0[l], c[j].0[l]) = q[j].0[l].sin_cos();
            }
        }
    }
    (s, c)
}

/// A 3-vector of [`Real`]s.
#[derive(Clone, Copy, Debug, PartialEq)]
struct V3<T> {
    x: T,
    y: T,
    z: T,
}

impl<T: Real> V3<T> {
    #[inline(always)]
    fn new(x: T, y: T, z: T) -> Self {
        V3 { x, y, z }
    }
    #[inline(always)]
    fn zero() -> Self {
        let z = T::splat(0.0);
        V3 { x: z, y: z, z }
    }
    #[inline(always)]
    fn splat(v: &[f64; 3]) -> Self {
        V3::new(T::splat(v[0]), T::splat(v[1]), T::splat(v[2]))
    }
    #[inline(always)]
    fn scale(self, k: T) -> Self {
        V3::new(self.x * k, self.y * k, self.z * k)
    }
    #[inline(always)]
    fn cross(self, b: Self) -> Self {
        cross_m(7, self, b)
    }
}

impl<T: Real> Add for V3<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        V3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<T: Real> AddAssign for V3<T> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<T: Real> SubAssign for V3<T> {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        *self = V3::new(self.x - o.x, self.y - o.y, self.z - o.z);
    }
}

/// R v, or Rᵀ v, deciding on the twist at run time (for a body of unknown structure).
#[inline(always)]
fn twist_mul<T: Real>(tw: Twist, v: V3<T>, transpose: bool) -> V3<T> {
    match tw {
        Twist::X((s, c)) => {
            let (s, c) = (T::splat(if transpose { -s } else { s }), T::splat(c));
            V3::new(v.x, T::mul_sub(c, v.y, s * v.z), T::mul_add(s, v.y, c * v.z))
        }
        Twist::Matrix(m) => {
            let e = |i: usize, j: usize| T::splat(if transpose { m[(j, i)] } else { m[(i, j)] });
            V3::new(
                e(0, 0) * v.x + e(0, 1) * v.y + e(0, 2) * v.z,
                e(1, 0) * v.x + e(1, 1) * v.y + e(1, 2) * v.z,
                e(2, 0) * v.x + e(2, 1) * v.y + e(2, 2) * v.z,
            )
        }
        t => permuted(t.bits(), transpose, v),
    }
}

/// [`permute`] on a [`V3`].
#[inline(always)]
fn permuted<T: Real>(bits: u32, transpose: bool, v: V3<T>) -> V3<T> {
    let [x, y, z] = permute(bits, transpose, [v.x, v.y, v.z]);
    V3::new(x, y, z)
}

/// The running sum `acc` with the term (on, x, y): x·y added by
/// [`Real::mul_add`] when the term is on (x·y alone for the first term on).
/// The flags are constants after inlining, so the structurally zero products
/// are never computed.
#[inline(always)]
fn plus_product<T: Real>(acc: Option<T>, (on, x, y): (bool, T, T)) -> Option<T> {
    match (on, acc) {
        (false, a) => a,
        (true, None) => Some(x * y),
        (true, Some(a)) => Some(T::mul_add(x, y, a)),
    }
}

/// Σ x·y over the two terms that are on, in order ([`plus_product`]).
#[inline(always)]
fn sum_of_2<T: Real>(a: (bool, T, T), b: (bool, T, T)) -> T {
    plus_product(plus_product(None, a), b).unwrap_or(T::splat(0.0))
}

/// Σ x·y over the three terms that are on, in order ([`plus_product`]).
#[inline(always)]
fn sum_of_3<T: Real>(a: (bool, T, T), b: (bool, T, T), c: (bool, T, T)) -> T {
    plus_product(plus_product(plus_product(None, a), b), c).unwrap_or(T::splat(0.0))
}

/// Six zeros.
#[inline(always)]
fn zeros<T: Real>() -> [T; NJ] {
    let z = T::splat(0.0);
    [z, z, z, z, z, z]
}

/// a × b for b with non-zero components `m` only (the others exactly zero);
/// `m` is a constant after inlining, so the zero products are never computed.
#[inline(always)]
fn cross_m<T: Real>(m: u32, a: V3<T>, b: V3<T>) -> V3<T> {
    let (bx, by, bz) = (m & 1 != 0, m & 2 != 0, m & 4 != 0);
    V3::new(
        sum_of_2((by, -a.z, b.y), (bz, a.y, b.z)),
        sum_of_2((bz, -a.x, b.z), (bx, a.z, b.x)),
        sum_of_2((bx, -a.y, b.x), (by, a.x, b.y)),
    )
}

/// Rx(α)ᵀ v for the twist of code `C`.
#[inline(always)]
fn rx_t<const C: Code, T: Real>(tw: Twist, v: V3<T>) -> V3<T> {
    match twist_of(C) {
        3 => twist_mul(tw, v, true),
        bits => permuted(bits, true, v),
    }
}

/// Rx(α) v for the twist of code `C`.
#[inline(always)]
fn rx<const C: Code, T: Real>(tw: Twist, v: V3<T>) -> V3<T> {
    match twist_of(C) {
        3 => twist_mul(tw, v, false),
        bits => permuted(bits, false, v),
    }
}

/// Q_iᵀ v = Rx(α)ᵀ Rz(θ)ᵀ v.
#[inline(always)]
fn q_t<const C: Code, T: Real>((s, c): (T, T), tw: Twist, v: V3<T>) -> V3<T> {
    rx_t::<C, T>(tw, V3::new(T::mul_add(c, v.x, s * v.y), T::mul_sub(c, v.y, s * v.x), v.z))
}

/// Q_i v = Rz(θ) Rx(α) v.
#[inline(always)]
fn q_<const C: Code, T: Real>((s, c): (T, T), tw: Twist, v: V3<T>) -> V3<T> {
    let u = rx::<C, T>(tw, v);
    V3::new(T::mul_sub(c, u.x, s * u.y), T::mul_add(s, u.x, c * u.y), u.z)
}

/// I_O v without the structurally zero off-diagonal products of code `C`.
#[inline(always)]
fn i_o_mul<const C: Code, T: Real>(b: &Body, v: V3<T>) -> V3<T> {
    let m = i_mask(C);
    let i = |r: usize, c: usize| T::splat(b.i_o[r][c]);
    let (xy, xz, yz) = (m & 1 != 0, m & 2 != 0, m & 4 != 0);
    V3::new(
        sum_of_3((xz, i(0, 2), v.z), (xy, i(0, 1), v.y), (true, i(0, 0), v.x)),
        sum_of_3((yz, i(1, 2), v.z), (xy, i(1, 0), v.x), (true, i(1, 1), v.y)),
        sum_of_3((yz, i(2, 1), v.y), (xz, i(2, 0), v.x), (true, i(2, 2), v.z)),
    )
}

/// True when the recursion runs the code compiled for the structure of the
/// built-in M-16iB: bodies 1–5 exactly ([`STRUCTURE`]), body 6 within
/// [`BODY6`] (its twist, and the zeros of p; any payload); any other chain
/// runs the general code.
#[inline(always)]
pub fn is_specialised(c: &Bodies) -> bool {
    let six = c.bodies[5].code;
    c.structure == const { pack(STRUCTURE, 11) } && twist_of(six) == twist_of(BODY6) && six & !BODY6 & !3 == 0
}

/// Motor torques τ (N·m), the rotor inertias' share N²·J_m·θ̈ included
/// ([`crate::Robot::with_armature`]): equal to [`crate::dynamics::rnea::rnea`] to
/// rounding. On a processor with AVX2 and FMA ([`fused`]) it runs code compiled for
/// them, with fused multiply–adds; [`crate::dynamics::batch`] decides the same way, so
/// that the two agree bit for bit on any one machine.
#[inline]
pub fn rnea(c: &Bodies, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>) -> Vector6<f64> {
    let arr = |v: &Vector6<f64>| -> [f64; NJ] { std::array::from_fn(|i| v[i]) };
    #[cfg(target_arch = "x86_64")]
    let tau = if fused() {
        // SAFETY: the processor has AVX2 and FMA, checked by `fused`.
        unsafe { rnea_fma(c, q, qd, qdd) }
    } else {
        Vector6::from(rnea_generic(c, &arr(q), &arr(qd), &arr(qdd)))
    };
    #[cfg(not(target_arch = "x86_64"))]
    let tau = Vector6::from(rnea_generic(c, &arr(q), &arr(qd), &arr(qdd)));
    plus_armature(c, tau, qdd)
}

/// τ + diag(armature) θ̈: the rotor inertias' share, N²·J_m·θ̈ per joint.
#[inline(always)]
fn plus_armature(c: &Bodies, mut tau: Vector6<f64>, qdd: &Vector6<f64>) -> Vector6<f64> {
    let a = &c.spatial.armature;
    if *a != [0.0; NJ] {
        for i in 0..NJ {
            tau[i] += a[i] * qdd[i];
        }
    }
    tau
}

/// True when the processor has AVX2 and FMA, so that [`rnea`] and the batch
/// run with fused multiply–adds (known at compile time under `-C target-cpu`
/// of such a processor; else detected once and cached by the standard library).
#[inline(always)]
pub fn fused() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// [`rnea_generic`] on one state with fused multiply–adds.
///
/// # Safety
/// The processor must have AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn rnea_fma(c: &Bodies, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>) -> Vector6<f64> {
    // The arguments read and the result written in place: no copies around the call.
    let one = |x: &Vector6<f64>| -> [Lanes<1, true>; NJ] { std::array::from_fn(|i| Lanes([x[i]])) };
    let tau = rnea_generic(c, &one(q), &one(qd), &one(qdd));
    Vector6::from_fn(|i, _| tau[i].0[0])
}

/// τ for one state (`T = f64`) or several side by side (`T = Lanes<N>`).
#[inline(always)]
pub fn rnea_generic<T: Real>(c: &Bodies, q: &[T; NJ], qd: &[T; NJ], qdd: &[T; NJ]) -> [T; NJ] {
    rnea_sc::<false, T>(c, &sin_cos(q), qd, qdd)
}

/// τ of the three states TOPP-RA's coefficients need at one configuration
/// ([`crate::jobs::retime`]): (q, 0, 0) and (q, 0, q′) at rest, then (q, q′, q″);
/// the three recursions share the sines and cosines of q.
#[inline(always)]
pub fn rnea_coefficients_generic<T: Real>(c: &Bodies, q: &[T; NJ], d1: &[T; NJ], d2: &[T; NJ]) -> [[T; NJ]; 3] {
    let sc = sin_cos(q);
    let zero = zeros();
    [
        rnea_sc::<true, T>(c, &sc, &zero, &zero),
        rnea_sc::<true, T>(c, &sc, &zero, d1),
        rnea_sc::<false, T>(c, &sc, d1, d2),
    ]
}

/// τ from the sines and cosines `sc` of q, the M-16iB's code where it applies;
/// with `AT_REST` for states at rest (θ̇ = 0, `qd` unread): the terms in ω left
/// out, which then vanish (the same values, up to the sign of a zero).
#[inline(always)]
fn rnea_sc<const AT_REST: bool, T: Real>(c: &Bodies, sc: &[(T, T); NJ], qd: &[T; NJ], qdd: &[T; NJ]) -> [T; NJ] {
    const S: [Code; 5] = STRUCTURE;
    if is_specialised(c) {
        // The M-16iB's links 1–5, link 6 with any payload.
        rnea_with::<{ S[0] }, { S[1] }, { S[2] }, { S[3] }, { S[4] }, BODY6, AT_REST, T>(c, sc, qd, qdd)
    } else {
        rnea_with::<ANY, ANY, ANY, ANY, ANY, ANY, AT_REST, T>(c, sc, qd, qdd)
    }
}

/// The sine and cosine of each joint angle.
#[inline(always)]
fn sin_cos<T: Real>(q: &[T; NJ]) -> [(T, T); NJ] {
    let (sin, cos) = T::sin_cos6(q);
    [(sin[0], cos[0]), (sin[1], cos[1]), (sin[2], cos[2]), (sin[3], cos[3]), (sin[4], cos[4]), (sin[5], cos[5])]
}

#[inline(always)]
fn rnea_with<
    const T1: Code,
    const T2: Code,
    const T3: Code,
    const T4: Code,
    const T5: Code,
    const T6: Code,
    const AT_REST: bool,
    T: Real,
>(
    c: &Bodies,
    sc: &[(T, T); NJ],
    qd: &[T; NJ],
    qdd: &[T; NJ],
) -> [T; NJ] {
    let b = &c.bodies;
    let o0 = Out::base(V3::splat(&c.a_base));
    let o1 = o0.next::<T1, true, AT_REST>(&b[0], sc[0], qd[0], qdd[0]);
    let o2 = o1.next::<T2, false, AT_REST>(&b[1], sc[1], qd[1], qdd[1]);
    let o3 = o2.next::<T3, false, AT_REST>(&b[2], sc[2], qd[2], qdd[2]);
    let o4 = o3.next::<T4, false, AT_REST>(&b[3], sc[3], qd[3], qdd[3]);
    let o5 = o4.next::<T5, false, AT_REST>(&b[4], sc[4], qd[4], qdd[4]);
    let o6 = o5.next::<T6, false, AT_REST>(&b[5], sc[5], qd[5], qdd[5]);
    let mut tau = zeros();
    let z = V3::zero();
    let (f, n) = o6.inward::<T6, true, AT_REST>(&b[5], sc[5], z, z, &mut tau[5]);
    let (f, n) = o5.inward::<T5, false, AT_REST>(&b[4], sc[4], f, n, &mut tau[4]);
    let (f, n) = o4.inward::<T4, false, AT_REST>(&b[3], sc[3], f, n, &mut tau[3]);
    let (f, n) = o3.inward::<T3, false, AT_REST>(&b[2], sc[2], f, n, &mut tau[2]);
    let (f, n) = o2.inward::<T2, false, AT_REST>(&b[1], sc[1], f, n, &mut tau[1]);
    o1.inward::<T1, false, AT_REST>(&b[0], sc[0], f, n, &mut tau[0]);
    tau
}

/// The outward state of one body: ω, ω̇ and the acceleration a of its origin, in
/// the frame it carries, and the acceleration of the next origin.
#[derive(Clone, Copy)]
struct Out<T> {
    w: V3<T>,
    wd: V3<T>,
    a: V3<T>,
    a_next: V3<T>,
}

impl<T: Real> Out<T> {
    #[inline(always)]
    fn base(a_base: V3<T>) -> Self {
        Out { w: V3::zero(), wd: V3::zero(), a: a_base, a_next: a_base }
    }

    /// The next body's state: eqs. (3)–(4) and the origin acceleration.
    /// `FIRST`: the parent is the base, ω_0 = ω̇_0 = 0, so ω_1 = Rx(α_1)ᵀ θ̇_1 z
    /// (Rz leaves z alone) and likewise ω̇_1. `AT_REST`: θ̇ = 0 all along, so ω = 0.
    #[inline(always)]
    fn next<const C: Code, const FIRST: bool, const AT_REST: bool>(&self, b: &Body, sc: (T, T), qd: T, qdd: T) -> Self {
        let (w, wd) = if FIRST {
            let o = T::splat(0.0);
            let w = if AT_REST { V3::zero() } else { rx_t::<C, T>(b.twist, V3::new(o, o, qd)) };
            (w, rx_t::<C, T>(b.twist, V3::new(o, o, qdd)))
        } else if AT_REST {
            let wd_p = self.wd;
            (V3::zero(), q_t::<C, T>(sc, b.twist, V3::new(wd_p.x, wd_p.y, wd_p.z + qdd)))
        } else {
            let (w_p, wd_p) = (self.w, self.wd);
            let u = V3::new(w_p.x, w_p.y, w_p.z + qd);
            let ud = V3::new(T::mul_add(qd, w_p.y, wd_p.x), T::mul_add(-qd, w_p.x, wd_p.y), wd_p.z + qdd);
            (q_t::<C, T>(sc, b.twist, u), q_t::<C, T>(sc, b.twist, ud))
        };
        let a = q_t::<C, T>(sc, b.twist, self.a_next);
        let mut a_next = a;
        if r_mask(C) != 0 {
            let r = V3::splat(&b.r);
            a_next += if AT_REST {
                cross_m(r_mask(C), wd, r)
            } else {
                cross_m(r_mask(C), wd, r) + w.cross(cross_m(r_mask(C), w, r))
            };
        }
        Out { w, wd, a, a_next }
    }

    /// Force and moment on this body from its parent, given its child's
    /// (F_{i+1}, σ_{i+1} in this body's frame); returns them in the parent's frame.
    /// `LAST`: the body has no child (F_{i+1} = σ_{i+1} = 0).
    #[inline(always)]
    fn inward<const C: Code, const LAST: bool, const AT_REST: bool>(
        &self,
        b: &Body,
        sc: (T, T),
        f_c: V3<T>,
        n_c: V3<T>,
        tau: &mut T,
    ) -> (V3<T>, V3<T>) {
        let (w, wd, a) = (self.w, self.wd, self.a);
        let mut f = a.scale(T::splat(b.mass));
        let mut n =
            if AT_REST { i_o_mul::<C, T>(b, wd) } else { i_o_mul::<C, T>(b, wd) + w.cross(i_o_mul::<C, T>(b, w)) };
        if !LAST {
            f += f_c;
            n += n_c;
        }
        if m_rho_mask(C) != 0 {
            let m_rho = V3::splat(&b.m_rho);
            f += if AT_REST {
                cross_m(m_rho_mask(C), wd, m_rho)
            } else {
                cross_m(m_rho_mask(C), wd, m_rho) + w.cross(cross_m(m_rho_mask(C), w, m_rho))
            };
            n -= cross_m(m_rho_mask(C), a, m_rho); // mρ × a
        }
        if r_mask(C) != 0 && !LAST {
            n -= cross_m(r_mask(C), f_c, V3::splat(&b.r)); // r × F_{i+1}
        }
        // τ_i = z_i · Q_i σ = (Rx(α) σ)_z.
        *tau = rx::<C, T>(b.twist, n).z;
        (q_::<C, T>(sc, b.twist, f), q_::<C, T>(sc, b.twist, n))
    }
}

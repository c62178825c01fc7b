//! The Newton–Euler recursion of [`crate::rnea`] specialised for speed on a DH
//! chain; [`crate::rnea::rnea`] stays the reference it is tested against.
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
//!   for a general chain (T_i = Rz(θ_i) M_i, [`crate::kinematics`]) Rx(α_i)
//!   becomes the rotation R_i of M_i, r_i = R_iᵀ p_i, and a_1 = −g is taken
//!   into F_1;
//! - the six sines and cosines at once ([`sin_cos6`]), no allocation.
//!
//! The arithmetic is generic over [`Real`]: `f64` for one state, [`Lanes`]
//! for several states at once in SIMD registers (the batch entry point).
//! Both run the same operations in the same order, so they agree bit for bit.

use nalgebra::{Matrix3, Vector3, Vector6};
use std::f64::consts::FRAC_PI_2;
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

use crate::kinematics::Kinematics;
use crate::robot::{Inertial, Robot, NJ, NM};
use crate::trig;

/// The scalar arithmetic of the recursion.
pub trait Real:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self> + AddAssign + SubAssign
{
    /// The constant `x` in every lane.
    fn splat(x: f64) -> Self;
    /// sin and cos of six joint angles.
    fn sin_cos6(q: &[Self; NJ]) -> ([Self; NJ], [Self; NJ]);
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
}

/// `N` states side by side: each operation applies lane by lane (and compiles
/// to SIMD instructions).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(align(32))]
pub struct Lanes<const N: usize>(pub [f64; N]);

macro_rules! lanes_op {
    ($tr:ident, $f:ident, $op:tt, $tra:ident, $fa:ident) => {
        impl<const N: usize> $tr for Lanes<N> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                Lanes(std::array::from_fn(|i| self.0[i] $op o.0[i]))
            }
        }
        impl<const N: usize> $tra for Lanes<N> {
            #[inline(always)]
            fn $fa(&mut self, o: Self) {
                *self = *self $op o;
            }
        }
    };
}
lanes_op!(Add, add, +, AddAssign, add_assign);
lanes_op!(Sub, sub, -, SubAssign, sub_assign);

impl<const N: usize> Mul for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Lanes(std::array::from_fn(|i| self.0[i] * o.0[i]))
    }
}

impl<const N: usize> Neg for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Lanes(self.0.map(|x| -x))
    }
}

impl<const N: usize> Real for Lanes<N> {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Lanes([x; N])
    }
    #[inline(always)]
    fn sin_cos6(q: &[Self; NJ]) -> ([Self; NJ], [Self; NJ]) {
        let (mut s, mut c) = ([Lanes([0.0; N]); NJ], [Lanes([0.0; N]); NJ]);
        for j in 0..NJ {
            for l in 0..N {
                (s[j].0[l], c[j].0[l]) = trig::kernel(q[j].0[l]);
            }
        }
        // Per state, the same rule as `trig::sin_cos6`.
        for l in 0..N {
            if !q.iter().all(|qj| qj.0[l].abs() < trig::KERNEL_LIMIT) {
                for j in 0..NJ {
                    (s[j].0[l], c[j].0[l]) = q[j].0[l].sin_cos();
                }
            }
        }
        (s, c)
    }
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
        V3::new(self.y * b.z - self.z * b.y, self.z * b.x - self.x * b.z, self.x * b.y - self.y * b.x)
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

/// Rx(α) as the permutation it is for the usual twists; `Matrix` is any
/// other rotation (a general twist, or the rotation of a chain's placement M_i),
/// row-major.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Twist {
    Zero,
    PlusHalfPi,
    MinusHalfPi,
    Matrix([[f64; 3]; 3]),
}

impl Twist {
    fn new(alpha: f64) -> Twist {
        if alpha == 0.0 {
            Twist::Zero
        } else if alpha == FRAC_PI_2 {
            Twist::PlusHalfPi
        } else if alpha == -FRAC_PI_2 {
            Twist::MinusHalfPi
        } else {
            Twist::from_matrix(&nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), alpha).into_inner())
        }
    }

    fn from_matrix(r: &Matrix3<f64>) -> Twist {
        Twist::Matrix(std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)])))
    }

    /// The rotation as a matrix (exact for the permutations).
    fn matrix(self) -> Matrix3<f64> {
        match self {
            Twist::Zero => Matrix3::identity(),
            Twist::PlusHalfPi => Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0),
            Twist::MinusHalfPi => Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0),
            Twist::Matrix(m) => Matrix3::from_fn(|i, j| m[i][j]),
        }
    }

    /// R v, or Rᵀ v, deciding on the twist at run time (for a body of unknown structure).
    #[inline(always)]
    fn mul<T: Real>(self, v: V3<T>, transpose: bool) -> V3<T> {
        match self {
            Twist::Zero => v,
            Twist::PlusHalfPi if transpose => V3::new(v.x, v.z, -v.y),
            Twist::PlusHalfPi => V3::new(v.x, -v.z, v.y),
            Twist::MinusHalfPi if transpose => V3::new(v.x, -v.z, v.y),
            Twist::MinusHalfPi => V3::new(v.x, v.z, -v.y),
            Twist::Matrix(m) => {
                let e = |i: usize, j: usize| T::splat(if transpose { m[j][i] } else { m[i][j] });
                V3::new(
                    e(0, 0) * v.x + e(0, 1) * v.y + e(0, 2) * v.z,
                    e(1, 0) * v.x + e(1, 1) * v.y + e(1, 2) * v.z,
                    e(2, 0) * v.x + e(2, 1) * v.y + e(2, 2) * v.z,
                )
            }
        }
    }
}

/// A body's structure as a compile-time code `C`, so that the products with
/// its structural zeros vanish from the generated code:
/// bits 0–1 the twist (0: 0, 1: +90°, 2: −90°, 3: any, read from the body),
/// bits 2–4 the non-zero components of r (x, y, z), bits 5–7 those of mρ,
/// bits 8–10 the non-zero off-diagonal products of I_O (xy, xz, yz).
type Code = u32;
/// The code of a body with no known structure.
const ANY: Code = 0b111_111_111_11;

const fn twist_of(c: Code) -> u32 {
    c & 3
}
const fn r_mask(c: Code) -> u32 {
    (c >> 2) & 7
}
const fn m_rho_mask(c: Code) -> u32 {
    (c >> 5) & 7
}
const fn i_mask(c: Code) -> u32 {
    (c >> 8) & 7
}

/// The non-zero components of v as a mask (x: 1, y: 2, z: 4).
fn mask(v: &[f64; 3]) -> u32 {
    (v[0] != 0.0) as u32 | ((v[1] != 0.0) as u32) << 1 | ((v[2] != 0.0) as u32) << 2
}

/// `on ? x·y : 0`, with `on` a constant after inlining.
#[inline(always)]
fn term<T: Real>(on: bool, x: T, y: T) -> T {
    if on {
        x * y
    } else {
        T::splat(0.0)
    }
}

/// a × b for b with non-zero components `m` only (the others exactly zero);
/// `m` is a constant after inlining, so the zero products are never computed.
#[inline(always)]
fn cross_m<T: Real>(m: u32, a: V3<T>, b: V3<T>) -> V3<T> {
    let (bx, by, bz) = (m & 1 != 0, m & 2 != 0, m & 4 != 0);
    V3::new(
        term(bz, a.y, b.z) - term(by, a.z, b.y),
        term(bx, a.z, b.x) - term(bz, a.x, b.z),
        term(by, a.x, b.y) - term(bx, a.y, b.x),
    )
}

/// Rx(α)ᵀ v for the twist of code `C`.
#[inline(always)]
fn rx_t<const C: Code, T: Real>(tw: Twist, v: V3<T>) -> V3<T> {
    match twist_of(C) {
        0 => v,
        1 => V3::new(v.x, v.z, -v.y),
        2 => V3::new(v.x, -v.z, v.y),
        _ => tw.mul(v, true),
    }
}

/// Rx(α) v for the twist of code `C`.
#[inline(always)]
fn rx<const C: Code, T: Real>(tw: Twist, v: V3<T>) -> V3<T> {
    match twist_of(C) {
        0 => v,
        1 => V3::new(v.x, -v.z, v.y),
        2 => V3::new(v.x, v.z, -v.y),
        _ => tw.mul(v, false),
    }
}

/// Q_iᵀ v = Rx(α)ᵀ Rz(θ)ᵀ v.
#[inline(always)]
fn q_t<const C: Code, T: Real>((s, c): (T, T), tw: Twist, v: V3<T>) -> V3<T> {
    rx_t::<C, T>(tw, V3::new(c * v.x + s * v.y, c * v.y - s * v.x, v.z))
}

/// Q_i v = Rz(θ) Rx(α) v.
#[inline(always)]
fn q_<const C: Code, T: Real>((s, c): (T, T), tw: Twist, v: V3<T>) -> V3<T> {
    let u = rx::<C, T>(tw, v);
    V3::new(c * u.x - s * u.y, s * u.x + c * u.y, u.z)
}

/// The constants of one body, in the frame F_{i+1} it carries.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Body {
    twist: Twist,
    /// r_i = Q_iᵀ a_i, from O_i to O_{i+1}.
    r: [f64; 3],
    mass: f64,
    /// m ρ, the first moment about O_i.
    m_rho: [f64; 3],
    /// I_O, the inertia about O_i (row-major).
    i_o: [[f64; 3]; 3],
    /// Its structure ([`Code`]).
    code: Code,
}

impl Body {
    /// I_O v without the structurally zero off-diagonal products.
    #[inline(always)]
    fn i_o_mul<const C: Code, T: Real>(&self, v: V3<T>) -> V3<T> {
        let m = i_mask(C);
        let i = |r: usize, c: usize| T::splat(self.i_o[r][c]);
        let (xy, xz, yz) = (m & 1 != 0, m & 2 != 0, m & 4 != 0);
        V3::new(
            i(0, 0) * v.x + term(xy, i(0, 1), v.y) + term(xz, i(0, 2), v.z),
            term(xy, i(1, 0), v.x) + i(1, 1) * v.y + term(yz, i(1, 2), v.z),
            term(xz, i(2, 0), v.x) + term(yz, i(2, 1), v.y) + i(2, 2) * v.z,
        )
    }
}

/// Inertia about a point at −d from the centre of mass: I + m (|d|² 1 − d dᵀ).
fn shifted(i_c: &Matrix3<f64>, m: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    i_c + m * (Matrix3::identity() * d.norm_squared() - d * d.transpose())
}

/// The codes of the M-16iB's links 1–5 (twists −90°, 0, 90°, −90°, 90°;
/// r = (a, ∓b, 0) or (a, 0, b); mρ and I_O from `Robot::m16ib`).
const M16IB_CODES: [Code; 5] = [
    2 | 0b011 << 2 | 0b011 << 5 | 0b001 << 8,
    0b001 << 2 | 0b001 << 5,
    1 | 0b001 << 2 | 0b101 << 5 | 0b010 << 8,
    2 | 0b010 << 2 | 0b010 << 5,
    1,
];

/// Precomputed constants of a DH robot for [`DhDynamics::rnea`].
#[derive(Clone, Debug, PartialEq)]
pub struct DhDynamics {
    bodies: [Body; NJ],
    /// a_1 = c̈_0 = −g in F_1.
    a_base: [f64; 3],
    /// Links 1–5 have the M-16iB's structure ([`M16IB_CODES`]).
    specialised: bool,
}

impl DhDynamics {
    /// True when the recursion runs the code specialised for the M-16iB's links 1–5.
    pub fn is_specialised(&self) -> bool {
        self.specialised
    }

    /// Folds `robot`'s constants (the payload into link 6).
    pub fn new(robot: &Robot) -> DhDynamics {
        Self::from_parts(&robot.kin, &robot.members, &robot.gravity)
    }

    /// The same from a robot's parts (for assembling a [`Robot`]).
    pub(crate) fn from_parts(kin: &Kinematics, members: &[Inertial; NM], gravity: &Vector3<f64>) -> DhDynamics {
        let bodies: [Body; NJ] = std::array::from_fn(|i| {
            let (twist, r) = match kin {
                Kinematics::Dh(dh) => {
                    let twist = Twist::new(dh[i].alpha);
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
            let mut i_o = shifted(&link.inertia, link.mass, &link.rho);
            if i == NJ - 1 {
                // Member 7 sits at O_7 = O_6 + r_6 with Q_7 = 1.
                let p = members[NJ];
                let d = r + p.rho;
                mass += p.mass;
                m_rho += p.mass * d;
                i_o += shifted(&p.inertia, p.mass, &d);
            }
            let twist_code = match twist {
                Twist::Zero => 0,
                Twist::PlusHalfPi => 1,
                Twist::MinusHalfPi => 2,
                Twist::Matrix(_) => 3,
            };
            let (r, m_rho): ([f64; 3], [f64; 3]) = (r.into(), m_rho.into());
            let i_code = mask(&[i_o[(0, 1)], i_o[(0, 2)], i_o[(1, 2)]]);
            let code = twist_code | mask(&r) << 2 | mask(&m_rho) << 5 | i_code << 8;
            Body { twist, r, mass, m_rho, i_o: std::array::from_fn(|r| std::array::from_fn(|c| i_o[(r, c)])), code }
        });
        let specialised = bodies[..5].iter().map(|b| b.code).eq(M16IB_CODES);
        let a_base = kin.base().rotation.matrix().tr_mul(&-gravity);
        DhDynamics { bodies, a_base: a_base.into(), specialised }
    }

    /// Motor torques τ (N·m): equal to [`crate::rnea::rnea`] to rounding.
    #[inline]
    pub fn rnea(&self, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>) -> Vector6<f64> {
        let arr = |v: &Vector6<f64>| -> [f64; NJ] { std::array::from_fn(|i| v[i]) };
        Vector6::from(self.rnea_generic(&arr(q), &arr(qd), &arr(qdd)))
    }

    /// τ for one state (`T = f64`) or several side by side (`T = Lanes<N>`).
    #[inline(always)]
    pub fn rnea_generic<T: Real>(&self, q: &[T; NJ], qd: &[T; NJ], qdd: &[T; NJ]) -> [T; NJ] {
        const C: [Code; 5] = M16IB_CODES;
        if self.specialised {
            // The M-16iB's links 1–5, link 6 with any payload.
            self.rnea_with::<{ C[0] }, { C[1] }, { C[2] }, { C[3] }, { C[4] }, ANY, T>(q, qd, qdd)
        } else {
            self.rnea_with::<ANY, ANY, ANY, ANY, ANY, ANY, T>(q, qd, qdd)
        }
    }

    #[inline(always)]
    fn rnea_with<
        const T1: Code,
        const T2: Code,
        const T3: Code,
        const T4: Code,
        const T5: Code,
        const T6: Code,
        T: Real,
    >(
        &self,
        q: &[T; NJ],
        qd: &[T; NJ],
        qdd: &[T; NJ],
    ) -> [T; NJ] {
        let (sin, cos) = T::sin_cos6(q);
        let sc: [(T, T); NJ] = std::array::from_fn(|i| (sin[i], cos[i]));
        let b = &self.bodies;
        let o0 = Out::base(V3::splat(&self.a_base));
        let o1 = o0.next::<T1, true>(&b[0], sc[0], qd[0], qdd[0]);
        let o2 = o1.next::<T2, false>(&b[1], sc[1], qd[1], qdd[1]);
        let o3 = o2.next::<T3, false>(&b[2], sc[2], qd[2], qdd[2]);
        let o4 = o3.next::<T4, false>(&b[3], sc[3], qd[3], qdd[3]);
        let o5 = o4.next::<T5, false>(&b[4], sc[4], qd[4], qdd[4]);
        let o6 = o5.next::<T6, false>(&b[5], sc[5], qd[5], qdd[5]);
        let mut tau = [T::splat(0.0); NJ];
        let z = V3::zero();
        let (f, n) = o6.inward::<T6, true>(&b[5], sc[5], z, z, &mut tau[5]);
        let (f, n) = o5.inward::<T5, false>(&b[4], sc[4], f, n, &mut tau[4]);
        let (f, n) = o4.inward::<T4, false>(&b[3], sc[3], f, n, &mut tau[3]);
        let (f, n) = o3.inward::<T3, false>(&b[2], sc[2], f, n, &mut tau[2]);
        let (f, n) = o2.inward::<T2, false>(&b[1], sc[1], f, n, &mut tau[1]);
        o1.inward::<T1, false>(&b[0], sc[0], f, n, &mut tau[0]);
        tau
    }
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
    /// (Rz leaves z alone) and likewise ω̇_1.
    #[inline(always)]
    fn next<const C: Code, const FIRST: bool>(&self, b: &Body, sc: (T, T), qd: T, qdd: T) -> Self {
        let (w, wd) = if FIRST {
            let o = T::splat(0.0);
            (rx_t::<C, T>(b.twist, V3::new(o, o, qd)), rx_t::<C, T>(b.twist, V3::new(o, o, qdd)))
        } else {
            let (w_p, wd_p) = (self.w, self.wd);
            let u = V3::new(w_p.x, w_p.y, w_p.z + qd);
            let ud = V3::new(wd_p.x + qd * w_p.y, wd_p.y - qd * w_p.x, wd_p.z + qdd);
            (q_t::<C, T>(sc, b.twist, u), q_t::<C, T>(sc, b.twist, ud))
        };
        let a = q_t::<C, T>(sc, b.twist, self.a_next);
        let mut a_next = a;
        if r_mask(C) != 0 {
            let r = V3::splat(&b.r);
            a_next += cross_m(r_mask(C), wd, r) + w.cross(cross_m(r_mask(C), w, r));
        }
        Out { w, wd, a, a_next }
    }

    /// Force and moment on this body from its parent, given its child's
    /// (F_{i+1}, σ_{i+1} in this body's frame); returns them in the parent's frame.
    /// `LAST`: the body has no child (F_{i+1} = σ_{i+1} = 0).
    #[inline(always)]
    fn inward<const C: Code, const LAST: bool>(
        &self,
        b: &Body,
        sc: (T, T),
        f_c: V3<T>,
        n_c: V3<T>,
        tau: &mut T,
    ) -> (V3<T>, V3<T>) {
        let (w, wd, a) = (self.w, self.wd, self.a);
        let mut f = a.scale(T::splat(b.mass));
        let mut n = b.i_o_mul::<C, T>(wd) + w.cross(b.i_o_mul::<C, T>(w));
        if !LAST {
            f += f_c;
            n += n_c;
        }
        if m_rho_mask(C) != 0 {
            let m_rho = V3::splat(&b.m_rho);
            f += cross_m(m_rho_mask(C), wd, m_rho) + w.cross(cross_m(m_rho_mask(C), w, m_rho));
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

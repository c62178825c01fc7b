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
//!   twists 0 and ±90° of the M-16iB, a signed permutation; for a general
//!   chain (T_i = Rz(θ_i) M_i, [`crate::kinematics`]) Rx(α_i) becomes the
//!   rotation R_i of M_i, r_i = R_iᵀ p_i, and a_1 = −g is taken into F_1;
//! - the six sines and cosines at once ([`sin_cos6`]), no allocation.

use nalgebra::{Matrix3, Vector3, Vector6};
use std::f64::consts::FRAC_PI_2;

use crate::kinematics::Kinematics;
use crate::robot::{Robot, NJ};
use crate::trig::sin_cos6;

/// Rx(α) as the permutation it is for the usual twists; `Matrix` is the
/// rotation of a general placement M_i.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Twist {
    Zero,
    PlusHalfPi,
    MinusHalfPi,
    General { s: f64, c: f64 },
    Matrix(Matrix3<f64>),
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
            let (s, c) = alpha.sin_cos();
            Twist::General { s, c }
        }
    }

    /// Rx(α)ᵀ v.
    #[inline(always)]
    fn rot_t(self, v: Vector3<f64>) -> Vector3<f64> {
        match self {
            Twist::Zero => v,
            Twist::PlusHalfPi => Vector3::new(v.x, v.z, -v.y),
            Twist::MinusHalfPi => Vector3::new(v.x, -v.z, v.y),
            Twist::General { s, c } => Vector3::new(v.x, c * v.y + s * v.z, -s * v.y + c * v.z),
            Twist::Matrix(r) => r.tr_mul(&v),
        }
    }

    /// Rx(α) v.
    #[inline(always)]
    fn rot(self, v: Vector3<f64>) -> Vector3<f64> {
        match self {
            Twist::Zero => v,
            Twist::PlusHalfPi => Vector3::new(v.x, -v.z, v.y),
            Twist::MinusHalfPi => Vector3::new(v.x, v.z, -v.y),
            Twist::General { s, c } => Vector3::new(v.x, c * v.y - s * v.z, s * v.y + c * v.z),
            Twist::Matrix(r) => r * v,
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
fn mask(v: &Vector3<f64>) -> u32 {
    (v.x != 0.0) as u32 | ((v.y != 0.0) as u32) << 1 | ((v.z != 0.0) as u32) << 2
}

/// a × b for b with non-zero components `m` only (the others exactly zero);
/// `m` is a constant after inlining, so the zero products are never computed.
#[inline(always)]
fn cross_m(m: u32, a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    let (bx, by, bz) = (m & 1 != 0, m & 2 != 0, m & 4 != 0);
    let t = |on: bool, x: f64, y: f64| if on { x * y } else { 0.0 };
    Vector3::new(
        t(bz, a.y, b.z) - t(by, a.z, b.y),
        t(bx, a.z, b.x) - t(bz, a.x, b.z),
        t(by, a.x, b.y) - t(bx, a.y, b.x),
    )
}

/// Rx(α)ᵀ v for the twist of code `C`.
#[inline(always)]
fn rx_t<const C: Code>(tw: Twist, v: Vector3<f64>) -> Vector3<f64> {
    match twist_of(C) {
        0 => v,
        1 => Vector3::new(v.x, v.z, -v.y),
        2 => Vector3::new(v.x, -v.z, v.y),
        _ => tw.rot_t(v),
    }
}

/// Rx(α) v for the twist of code `C`.
#[inline(always)]
fn rx<const C: Code>(tw: Twist, v: Vector3<f64>) -> Vector3<f64> {
    match twist_of(C) {
        0 => v,
        1 => Vector3::new(v.x, -v.z, v.y),
        2 => Vector3::new(v.x, v.z, -v.y),
        _ => tw.rot(v),
    }
}

/// Q_iᵀ v = Rx(α)ᵀ Rz(θ)ᵀ v.
#[inline(always)]
fn q_t<const C: Code>((s, c): (f64, f64), tw: Twist, v: Vector3<f64>) -> Vector3<f64> {
    rx_t::<C>(tw, Vector3::new(c * v.x + s * v.y, -s * v.x + c * v.y, v.z))
}

/// Q_i v = Rz(θ) Rx(α) v.
#[inline(always)]
fn q_<const C: Code>((s, c): (f64, f64), tw: Twist, v: Vector3<f64>) -> Vector3<f64> {
    let u = rx::<C>(tw, v);
    Vector3::new(c * u.x - s * u.y, s * u.x + c * u.y, u.z)
}

/// The constants of one body, in the frame F_{i+1} it carries.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Body {
    twist: Twist,
    /// r_i = Q_iᵀ a_i, from O_i to O_{i+1}.
    r: Vector3<f64>,
    mass: f64,
    /// m ρ, the first moment about O_i.
    m_rho: Vector3<f64>,
    /// I_O, the inertia about O_i.
    i_o: Matrix3<f64>,
    /// Its structure ([`Code`]).
    code: Code,
}

impl Body {
    /// I_O v without the structurally zero off-diagonal products.
    #[inline(always)]
    fn i_o_mul<const C: Code>(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let m = i_mask(C);
        let i = &self.i_o;
        let t = |on: bool, x: f64, y: f64| if on { x * y } else { 0.0 };
        let (xy, xz, yz) = (m & 1 != 0, m & 2 != 0, m & 4 != 0);
        Vector3::new(
            i[(0, 0)] * v.x + t(xy, i[(0, 1)], v.y) + t(xz, i[(0, 2)], v.z),
            t(xy, i[(1, 0)], v.x) + i[(1, 1)] * v.y + t(yz, i[(1, 2)], v.z),
            t(xz, i[(2, 0)], v.x) + t(yz, i[(2, 1)], v.y) + i[(2, 2)] * v.z,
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
    a_base: Vector3<f64>,
}

impl DhDynamics {
    /// An all-zero value, replaced as soon as the robot it belongs to is assembled.
    pub(crate) fn placeholder() -> DhDynamics {
        let body = Body {
            twist: Twist::Zero,
            r: Vector3::zeros(),
            mass: 0.0,
            m_rho: Vector3::zeros(),
            i_o: Matrix3::zeros(),
            code: ANY,
        };
        DhDynamics { bodies: [body; NJ], a_base: Vector3::zeros() }
    }

    /// True when the recursion runs the code specialised for the M-16iB's links 1–5.
    pub fn is_specialised(&self) -> bool {
        self.bodies[..5].iter().map(|b| b.code).eq(M16IB_CODES)
    }

    /// Folds `robot`'s constants (the payload into link 6).
    pub fn new(robot: &Robot) -> DhDynamics {
        let bodies = std::array::from_fn(|i| {
            let (twist, r) = match &robot.kin {
                Kinematics::Dh(dh) => {
                    let twist = Twist::new(dh[i].alpha);
                    (twist, twist.rot_t(Vector3::new(dh[i].a, 0.0, dh[i].b)))
                }
                Kinematics::Chain { placements, .. } => {
                    let twist = Twist::Matrix(*placements[i].rotation.matrix());
                    (twist, twist.rot_t(placements[i].translation.vector))
                }
            };
            let link = robot.members[i];
            let mut mass = link.mass;
            let mut m_rho = link.mass * link.rho;
            let mut i_o = shifted(&link.inertia, link.mass, &link.rho);
            if i == NJ - 1 {
                // Member 7 sits at O_7 = O_6 + r_6 with Q_7 = 1.
                let p = robot.members[NJ];
                let d = r + p.rho;
                mass += p.mass;
                m_rho += p.mass * d;
                i_o += shifted(&p.inertia, p.mass, &d);
            }
            let twist_code = match twist {
                Twist::Zero => 0,
                Twist::PlusHalfPi => 1,
                Twist::MinusHalfPi => 2,
                Twist::General { .. } | Twist::Matrix(_) => 3,
            };
            let i_code = mask(&Vector3::new(i_o[(0, 1)], i_o[(0, 2)], i_o[(1, 2)]));
            let code = twist_code | mask(&r) << 2 | mask(&m_rho) << 5 | i_code << 8;
            Body { twist, r, mass, m_rho, i_o, code }
        });
        DhDynamics { bodies, a_base: robot.kin.base().rotation.matrix().tr_mul(&-robot.gravity) }
    }

    /// Motor torques τ (N·m): equal to [`crate::rnea::rnea`] to rounding.
    #[inline]
    pub fn rnea(&self, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>) -> Vector6<f64> {
        if self.is_specialised() {
            // The M-16iB's links 1–5, link 6 with any payload.
            self.rnea_with::<{ M16IB_CODES[0] }, { M16IB_CODES[1] }, { M16IB_CODES[2] }, { M16IB_CODES[3] }, { M16IB_CODES[4] }, ANY>(
                q, qd, qdd,
            )
        } else {
            self.rnea_with::<ANY, ANY, ANY, ANY, ANY, ANY>(q, qd, qdd)
        }
    }

    #[inline(always)]
    fn rnea_with<const T1: Code, const T2: Code, const T3: Code, const T4: Code, const T5: Code, const T6: Code>(
        &self,
        q: &Vector6<f64>,
        qd: &Vector6<f64>,
        qdd: &Vector6<f64>,
    ) -> Vector6<f64> {
        let (sin, cos) = sin_cos6(&[q[0], q[1], q[2], q[3], q[4], q[5]]);
        let sc: [(f64, f64); NJ] = std::array::from_fn(|i| (sin[i], cos[i]));
        let b = &self.bodies;
        let o0 = Out::base(self.a_base);
        let o1 = o0.next::<T1>(&b[0], sc[0], qd[0], qdd[0]);
        let o2 = o1.next::<T2>(&b[1], sc[1], qd[1], qdd[1]);
        let o3 = o2.next::<T3>(&b[2], sc[2], qd[2], qdd[2]);
        let o4 = o3.next::<T4>(&b[3], sc[3], qd[3], qdd[3]);
        let o5 = o4.next::<T5>(&b[4], sc[4], qd[4], qdd[4]);
        let o6 = o5.next::<T6>(&b[5], sc[5], qd[5], qdd[5]);
        let mut tau = Vector6::zeros();
        let z = Vector3::zeros();
        let (f, n) = o6.inward::<T6>(&b[5], sc[5], z, z, &mut tau[5]);
        let (f, n) = o5.inward::<T5>(&b[4], sc[4], f, n, &mut tau[4]);
        let (f, n) = o4.inward::<T4>(&b[3], sc[3], f, n, &mut tau[3]);
        let (f, n) = o3.inward::<T3>(&b[2], sc[2], f, n, &mut tau[2]);
        let (f, n) = o2.inward::<T2>(&b[1], sc[1], f, n, &mut tau[1]);
        o1.inward::<T1>(&b[0], sc[0], f, n, &mut tau[0]);
        tau
    }
}

/// The outward state of one body: ω, ω̇ and the acceleration a of its origin, in
/// the frame it carries, and the acceleration of the next origin.
#[derive(Clone, Copy)]
struct Out {
    w: Vector3<f64>,
    wd: Vector3<f64>,
    a: Vector3<f64>,
    a_next: Vector3<f64>,
}

impl Out {
    #[inline(always)]
    fn base(a_base: Vector3<f64>) -> Out {
        Out { w: Vector3::zeros(), wd: Vector3::zeros(), a: a_base, a_next: a_base }
    }

    /// The next body's state: eqs. (3)–(4) and the origin acceleration.
    #[inline(always)]
    fn next<const C: Code>(&self, b: &Body, sc: (f64, f64), qd: f64, qdd: f64) -> Out {
        let (w_p, wd_p) = (self.w, self.wd);
        let u = Vector3::new(w_p.x, w_p.y, w_p.z + qd);
        let ud = Vector3::new(wd_p.x + qd * w_p.y, wd_p.y - qd * w_p.x, wd_p.z + qdd);
        let w = q_t::<C>(sc, b.twist, u);
        let wd = q_t::<C>(sc, b.twist, ud);
        let a = q_t::<C>(sc, b.twist, self.a_next);
        let mut a_next = a;
        if r_mask(C) != 0 {
            a_next += cross_m(r_mask(C), &wd, &b.r) + w.cross(&cross_m(r_mask(C), &w, &b.r));
        }
        Out { w, wd, a, a_next }
    }

    /// Force and moment on this body from its parent, given its child's
    /// (F_{i+1}, σ_{i+1} in this body's frame); returns them in the parent's frame.
    #[inline(always)]
    fn inward<const C: Code>(
        &self,
        b: &Body,
        sc: (f64, f64),
        f_c: Vector3<f64>,
        n_c: Vector3<f64>,
        tau: &mut f64,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let (w, wd, a) = (self.w, self.wd, self.a);
        let mut f = b.mass * a + f_c;
        let mut n = b.i_o_mul::<C>(&wd) + w.cross(&b.i_o_mul::<C>(&w)) + n_c;
        if m_rho_mask(C) != 0 {
            f += cross_m(m_rho_mask(C), &wd, &b.m_rho) + w.cross(&cross_m(m_rho_mask(C), &w, &b.m_rho));
            n -= cross_m(m_rho_mask(C), &a, &b.m_rho); // mρ × a
        }
        if r_mask(C) != 0 {
            n -= cross_m(r_mask(C), &f_c, &b.r); // r × F_{i+1}
        }
        // τ_i = z_i · Q_i σ = (Rx(α) σ)_z.
        *tau = rx::<C>(b.twist, n).z;
        (q_::<C>(sc, b.twist, f), q_::<C>(sc, b.twist, n))
    }
}

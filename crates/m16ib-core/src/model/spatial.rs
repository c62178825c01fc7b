//! Spatial (6-D) vector algebra kept as pairs of 3-D blocks, for the
//! composite-rigid-body ([`crate::dynamics::crba`]) and articulated-body
//! ([`crate::dynamics::aba`]) algorithms. Featherstone, *Rigid Body Dynamics
//! Algorithms* (2008), chapter 2, in his symbols:
//!
//! - a motion vector m = (ω, v) and a force vector f = (n, f), angular part
//!   first, both about the origin of the frame they are expressed in;
//! - the Plücker transform ^iX_λ(i) = rot(E) xlt(r) from the parent's
//!   coordinates to body i's (eq. 2.28, Table 2.2): E turns the parent's
//!   coordinates into body i's, r runs from the parent's origin to body i's,
//!   in the parent's coordinates; X m = (E ω, E (v − r × ω)), and the force
//!   transform back to the parent is ^λX*_i f = Xᵀ f = (Eᵀn + r × Eᵀf, Eᵀf);
//! - the cross products v × m and v ×* f (eqs. 2.31–2.32);
//! - a rigid-body inertia about the frame's origin from the mass m, the
//!   first moment h = m c and the rotational inertia Ī_O about the origin
//!   (§2.13), I = [Ī_O, h×; h×ᵀ, m 1], and a general (articulated) inertia
//!   [A, B; Bᵀ, C] with A, C symmetric; both move to the parent as Xᵀ I X.
//!
//! The body frames are those of [`SpatialBodies`]: body i's is F_i·Rz(θ_i), so that
//! joint i's motion subspace is S_i = [0, 0, 1, 0, 0, 0] and every product
//! with S_i is the selection of one row or column. No allocation.

use nalgebra::{Matrix3, Vector3};

use crate::math::consts::NJ;
use crate::model::structure::{self, permute, Code, Twist};

/// A spatial motion or force vector: angular part, then linear part.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Sv {
    /// ω (motion) or n (force).
    pub ang: Vector3<f64>,
    /// v (motion) or f (force).
    pub lin: Vector3<f64>,
}

impl Sv {
    pub fn new(ang: Vector3<f64>, lin: Vector3<f64>) -> Sv {
        Sv { ang, lin }
    }

    /// v × (S q̇) for S = [0, 0, 1, 0, 0, 0]: the motion cross product of eq. 2.31
    /// with a joint velocity about z, (ω × z q̇, v × z q̇).
    #[inline(always)]
    pub fn cross_z(&self, qd: f64) -> Sv {
        let z_cross = |a: &Vector3<f64>| Vector3::new(a.y * qd, -a.x * qd, 0.0);
        Sv::new(z_cross(&self.ang), z_cross(&self.lin))
    }

    /// v ×* f, the force cross product of eq. 2.32: (ω × n + v × f, ω × f).
    #[inline(always)]
    pub fn cross_force(&self, f: &Sv) -> Sv {
        Sv::new(self.ang.cross(&f.ang) + self.lin.cross(&f.lin), self.ang.cross(&f.lin))
    }

    /// The scalar product of a motion and a force vector.
    #[inline(always)]
    pub fn dot(&self, f: &Sv) -> f64 {
        self.ang.dot(&f.ang) + self.lin.dot(&f.lin)
    }
}

impl std::ops::Add for Sv {
    type Output = Sv;
    #[inline(always)]
    fn add(self, o: Sv) -> Sv {
        Sv::new(self.ang + o.ang, self.lin + o.lin)
    }
}

impl std::ops::AddAssign for Sv {
    #[inline(always)]
    fn add_assign(&mut self, o: Sv) {
        self.ang += o.ang;
        self.lin += o.lin;
    }
}

impl std::ops::Mul<f64> for Sv {
    type Output = Sv;
    #[inline(always)]
    fn mul(self, k: f64) -> Sv {
        Sv::new(self.ang * k, self.lin * k)
    }
}

/// v turned by the angle of (sin, cos) = (s, c) from axis I towards axis J
/// (Rz for I, J = 0, 1; Rx for 1, 2).
#[inline(always)]
fn turn<const I: usize, const J: usize>((s, c): (f64, f64), v: &Vector3<f64>) -> Vector3<f64> {
    let mut w = *v;
    w[I] = c * v[I] - s * v[J];
    w[J] = s * v[I] + c * v[J];
    w
}

/// R B Rᵀ for the turn R of [`turn`]: rows I and J, then columns I and J.
#[inline(always)]
fn turn_general<const I: usize, const J: usize>((s, c): (f64, f64), b: &Matrix3<f64>) -> Matrix3<f64> {
    let mut t = *b;
    for k in 0..3 {
        t[(I, k)] = c * b[(I, k)] - s * b[(J, k)];
        t[(J, k)] = s * b[(I, k)] + c * b[(J, k)];
    }
    let mut u = t;
    for k in 0..3 {
        u[(k, I)] = c * t[(k, I)] - s * t[(k, J)];
        u[(k, J)] = s * t[(k, I)] + c * t[(k, J)];
    }
    u
}

/// R A Rᵀ for the turn R of [`turn`] and a symmetric A (exactly symmetric).
#[inline(always)]
fn turn_symmetric<const I: usize, const J: usize>((s, c): (f64, f64), a: &Matrix3<f64>) -> Matrix3<f64> {
    let k = 3 - I - J;
    let (cc, ss, cs) = (c * c, s * s, c * s);
    let (a_ii, a_jj, a_ij, a_ik, a_jk) = (a[(I, I)], a[(J, J)], a[(I, J)], a[(I, k)], a[(J, k)]);
    let mut r = *a;
    r[(I, I)] = cc * a_ii - 2.0 * cs * a_ij + ss * a_jj;
    r[(J, J)] = ss * a_ii + 2.0 * cs * a_ij + cc * a_jj;
    r[(I, J)] = cs * (a_ii - a_jj) + (cc - ss) * a_ij;
    r[(J, I)] = r[(I, J)];
    r[(I, k)] = c * a_ik - s * a_jk;
    r[(k, I)] = r[(I, k)];
    r[(J, k)] = s * a_ik + c * a_jk;
    r[(k, J)] = r[(J, k)];
    r
}

/// R A Rᵀ for a symmetric A (exactly symmetric; 45 products, not 54).
#[inline(always)]
fn congruence(r: &Matrix3<f64>, a: &Matrix3<f64>) -> Matrix3<f64> {
    let t = r * a; // T = R A; (R A Rᵀ)_jk = T_j · R_k (rows)
    let e = |j: usize, k: usize| t[(j, 0)] * r[(k, 0)] + t[(j, 1)] * r[(k, 1)] + t[(j, 2)] * r[(k, 2)];
    let (xy, xz, yz) = (e(0, 1), e(0, 2), e(1, 2));
    Matrix3::new(e(0, 0), xy, xz, xy, e(1, 1), yz, xz, yz, e(2, 2))
}

/// The symmetric part of a matrix that is symmetric up to rounding: the upper triangle mirrored.
#[inline(always)]
fn symmetric(a: &Matrix3<f64>) -> Matrix3<f64> {
    Matrix3::new(a.m11, a.m12, a.m13, a.m12, a.m22, a.m23, a.m13, a.m23, a.m33)
}

/// A − w uᵀ for w ∥ u (so the result is symmetric): the upper triangle, mirrored.
#[inline(always)]
fn minus_outer_symmetric(a: &Matrix3<f64>, w: &Vector3<f64>, u: &Vector3<f64>) -> Matrix3<f64> {
    let (xy, xz, yz) = (a.m12 - w.x * u.y, a.m13 - w.x * u.z, a.m23 - w.y * u.z);
    Matrix3::new(a.m11 - w.x * u.x, xy, xz, xy, a.m22 - w.y * u.y, yz, xz, yz, a.m33 - w.z * u.z)
}

/// The sine and cosine of −θ from those of θ.
#[inline(always)]
fn back((s, c): (f64, f64)) -> (f64, f64) {
    (-s, c)
}

/// R B Rᵀ for R = Rx(±90°), a signed permutation: rows and columns y, z
/// swapped, (R v)_y = ε_y v_z, (R v)_z = ε_z v_y with (ε_y, ε_z) = (−1, 1)
/// for +90° and (1, −1) for −90°.
#[inline(always)]
fn swap_yz<const PLUS: bool>(b: &Matrix3<f64>) -> Matrix3<f64> {
    let sign = |plus: bool, x: f64| if plus { x } else { -x };
    let (ey, ez) = (!PLUS, PLUS); // true: +1
    Matrix3::new(
        b.m11,
        sign(ey, b.m13),
        sign(ez, b.m12),
        sign(ey, b.m31),
        b.m33,
        -b.m32,
        sign(ez, b.m21),
        -b.m23,
        b.m22,
    )
}

/// R A Rᵀ for the rotation R of a placement and a symmetric A (exactly symmetric).
#[inline(always)]
fn twist_symmetric(t: &Twist, a: &Matrix3<f64>) -> Matrix3<f64> {
    match *t {
        Twist::X(sc) => turn_symmetric::<1, 2>(sc, a),
        Twist::Matrix(r) => congruence(&r, a),
        _ => twist_general(t, a),
    }
}

/// R B Rᵀ for the rotation R of a placement.
#[inline(always)]
fn twist_general(t: &Twist, b: &Matrix3<f64>) -> Matrix3<f64> {
    match *t {
        Twist::Zero => *b,
        Twist::PlusHalfPi => swap_yz::<true>(b),
        Twist::MinusHalfPi => swap_yz::<false>(b),
        Twist::X(sc) => turn_general::<1, 2>(sc, b),
        Twist::Matrix(r) => r * b * r.transpose(),
    }
}

/// Q = Eᵀ, body i's axes in its parent's: Q = R_{i−1} Rz(θ_i), with R_{i−1}
/// the rotation of the placement M_{i−1}.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Rot {
    /// R_{i−1} = Rx(α) (a DH row; α = 0 for the base): Rz(θ_i) as (sin θ_i, cos θ_i), then the twist.
    Dh { theta: (f64, f64), twist: Twist },
    /// Any R_{i−1}: Q as a matrix.
    Matrix(Matrix3<f64>),
}

impl Rot {
    /// Q v.
    #[inline(always)]
    fn mul(&self, v: &Vector3<f64>) -> Vector3<f64> {
        match self {
            Rot::Dh { theta, twist } => twist.mul(&turn::<0, 1>(*theta, v)),
            Rot::Matrix(q) => q * v,
        }
    }

    /// Qᵀ v.
    #[inline(always)]
    fn tr_mul(&self, v: &Vector3<f64>) -> Vector3<f64> {
        match self {
            Rot::Dh { theta, twist } => turn::<0, 1>(back(*theta), &twist.tr_mul(v)),
            Rot::Matrix(q) => q.tr_mul(v),
        }
    }

    /// Q A Qᵀ for a symmetric A (exactly symmetric).
    #[inline(always)]
    fn symmetric(&self, a: &Matrix3<f64>) -> Matrix3<f64> {
        match self {
            Rot::Dh { theta, twist } => twist_symmetric(twist, &turn_symmetric::<0, 1>(*theta, a)),
            Rot::Matrix(q) => congruence(q, a),
        }
    }

    /// Q B Qᵀ.
    #[inline(always)]
    fn general(&self, b: &Matrix3<f64>) -> Matrix3<f64> {
        match self {
            Rot::Dh { theta, twist } => twist_general(twist, &turn_general::<0, 1>(*theta, b)),
            Rot::Matrix(q) => q * b * q.transpose(),
        }
    }
}

/// The Plücker transform ^iX_λ(i) = rot(E) xlt(r) (eq. 2.28), E = Qᵀ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Xform {
    /// Q = Eᵀ: body i's axes in the parent's.
    pub q: Rot,
    /// r: from the parent's origin to body i's, in the parent's coordinates.
    pub r: Vector3<f64>,
}

impl Xform {
    /// X m = (E ω, E (v − r × ω)).
    #[inline(always)]
    pub fn motion(&self, m: &Sv) -> Sv {
        Sv::new(self.q.tr_mul(&m.ang), self.q.tr_mul(&(m.lin - self.r.cross(&m.ang))))
    }

    /// ^λX*_i f = Xᵀ f = (Eᵀ n + r × Eᵀ f, Eᵀ f): a force on body i, in the parent's coordinates.
    #[inline(always)]
    pub fn force_to_parent(&self, f: &Sv) -> Sv {
        let f_p = self.q.mul(&f.lin);
        Sv::new(self.q.mul(&f.ang) + self.r.cross(&f_p), f_p)
    }

    /// ^λX*_i I ^iX_λ for a rigid-body inertia: the body's inertia about the parent's origin.
    #[inline(always)]
    pub fn rigid_to_parent(&self, i: &Rigid) -> Rigid {
        // Rotate into the parent's axes, then move the origin by −r:
        // c' = c + r, Ī_O' = Ī_O + (r·(h + h'))1 − h rᵀ − r h'ᵀ (the parallel-axis theorem
        // applied twice, about the centre of mass).
        let h = self.q.mul(&i.h);
        let h_p = h + self.r * i.m;
        let i_o = self.q.symmetric(&i.i_o);
        let k = self.r.dot(&(h + h_p));
        let s = h * self.r.transpose() + self.r * h_p.transpose();
        let shift = Matrix3::from_diagonal_element(k) - s;
        Rigid { m: i.m, h: h_p, i_o: symmetric(&(i_o + shift)) }
    }

    /// ^λX*_i I ^iX_λ for an articulated inertia [A, B; Bᵀ, C].
    #[inline(always)]
    pub fn articulated_to_parent(&self, i: &Articulated) -> Articulated {
        // rot(E)ᵀ I rot(E): each block Q · Qᵀ.
        let turned = Articulated { a: self.q.symmetric(&i.a), b: self.q.general(&i.b), c: self.q.symmetric(&i.c) };
        // Then xlt(r)ᵀ I xlt(r); r often lies in the x–z plane (a DH row's (a, 0, b)) or is zero.
        if self.r == Vector3::zeros() {
            turned
        } else if self.r.y == 0.0 {
            shift::<true>(&self.r, &turned)
        } else {
            shift::<false>(&self.r, &turned)
        }
    }
}

/// r × v, for an r with r_y = 0 when `FLAT`.
#[inline(always)]
fn cross<const FLAT: bool>(r: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    if FLAT {
        Vector3::new(-r.z * v.y, r.z * v.x - r.x * v.z, r.x * v.y)
    } else {
        r.cross(v)
    }
}

/// xlt(r)ᵀ I xlt(r) with xlt(r) = [1, 0; −r×, 1]: B'' = B + r× C,
/// A'' = A + r× Bᵀ − B'' r×, C'' = C; column by column and row by row as
/// cross products, (r× Bᵀ)_{·k} = r × B_{k·} and (−B'' r×)_{j·} = (r × B''_{j·})ᵀ.
#[inline(always)]
fn shift<const FLAT: bool>(r: &Vector3<f64>, i: &Articulated) -> Articulated {
    let (a, b, c) = (&i.a, &i.b, &i.c);
    let b2 = b + Matrix3::from_columns(&[
        cross::<FLAT>(r, &c.column(0).into_owned()),
        cross::<FLAT>(r, &c.column(1).into_owned()),
        cross::<FLAT>(r, &c.column(2).into_owned()),
    ]);
    let row_cross = |m: &Matrix3<f64>, j: usize| cross::<FLAT>(r, &m.row(j).transpose());
    let p = Matrix3::from_columns(&[row_cross(b, 0), row_cross(b, 1), row_cross(b, 2)]);
    let q = Matrix3::from_rows(&[
        row_cross(&b2, 0).transpose(),
        row_cross(&b2, 1).transpose(),
        row_cross(&b2, 2).transpose(),
    ]);
    Articulated { a: symmetric(&(a + p + q)), b: b2, c: *c }
}

/// A rigid-body inertia about the frame's origin (§2.13): mass m, first moment
/// h = m c, rotational inertia Ī_O = Ī_c + m (|c|² 1 − c cᵀ) about the origin.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Rigid {
    pub m: f64,
    pub h: Vector3<f64>,
    pub i_o: Matrix3<f64>,
}

impl Rigid {
    /// I m = (Ī_O ω + h × v, m v − h × ω).
    #[inline(always)]
    pub fn mul(&self, v: &Sv) -> Sv {
        Sv::new(self.i_o * v.ang + self.h.cross(&v.lin), v.lin * self.m - self.h.cross(&v.ang))
    }

    /// I S for S = [0, 0, 1, 0, 0, 0]: (Ī_O z, z × h).
    #[inline(always)]
    pub fn mul_s(&self) -> Sv {
        Sv::new(self.i_o.column(2).into_owned(), Vector3::new(-self.h.y, self.h.x, 0.0))
    }
}

impl std::ops::AddAssign for Rigid {
    #[inline(always)]
    fn add_assign(&mut self, o: Rigid) {
        self.m += o.m;
        self.h += o.h;
        self.i_o += o.i_o;
    }
}

/// A general spatial inertia [A, B; Bᵀ, C] (A, C symmetric): an articulated-body inertia.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Articulated {
    pub a: Matrix3<f64>,
    pub b: Matrix3<f64>,
    pub c: Matrix3<f64>,
}

impl Articulated {
    /// This inertia plus a rigid-body one, [Ī_O, h×; h×ᵀ, m 1].
    #[inline(always)]
    pub fn plus_rigid(&self, i: &Rigid) -> Articulated {
        let (mut b, mut c) = (self.b, self.c);
        let h = &i.h;
        (b.m12, b.m13, b.m21, b.m23, b.m31, b.m32) =
            (b.m12 - h.z, b.m13 + h.y, b.m21 + h.z, b.m23 - h.x, b.m31 - h.y, b.m32 + h.x);
        (c.m11, c.m22, c.m33) = (c.m11 + i.m, c.m22 + i.m, c.m33 + i.m);
        Articulated { a: self.a + i.i_o, b, c }
    }

    /// I S for S = [0, 0, 1, 0, 0, 0]: the third column, (A z, Bᵀ z).
    #[inline(always)]
    pub fn mul_s(&self) -> Sv {
        Sv::new(self.a.column(2).into_owned(), self.b.row(2).transpose())
    }

    /// I m for an m with no z components (such as c_i = v_i × S_i θ̇_i): four columns of I.
    #[inline(always)]
    pub fn mul_planar(&self, m: &Sv) -> Sv {
        let (a, b, c) = (&self.a, &self.b, &self.c);
        let (w, v) = (&m.ang, &m.lin);
        Sv::new(
            a.column(0) * w.x + a.column(1) * w.y + b.column(0) * v.x + b.column(1) * v.y,
            b.row(0).transpose() * w.x + b.row(1).transpose() * w.y + c.column(0) * v.x + c.column(1) * v.y,
        )
    }

    /// I − U D⁻¹ Uᵀ, given D⁻¹ and U = I S: [`Articulated::minus_rank_one`]
    /// with the row and column S, which vanish (I^a S = U − U D⁻¹ D = 0), set to zero.
    #[inline(always)]
    pub fn minus_rank_one_null_z(&self, u: &Sv, d_inv: f64) -> Articulated {
        let w = *u * d_inv;
        let (a, b) = (&self.a, &self.b);
        let (wa, ua, ul) = (&w.ang, &u.ang, &u.lin);
        let xy = a.m12 - wa.x * ua.y;
        Articulated {
            a: Matrix3::new(a.m11 - wa.x * ua.x, xy, 0.0, xy, a.m22 - wa.y * ua.y, 0.0, 0.0, 0.0, 0.0),
            b: Matrix3::new(
                b.m11 - wa.x * ul.x,
                b.m12 - wa.x * ul.y,
                b.m13 - wa.x * ul.z,
                b.m21 - wa.y * ul.x,
                b.m22 - wa.y * ul.y,
                b.m23 - wa.y * ul.z,
                0.0,
                0.0,
                0.0,
            ),
            c: minus_outer_symmetric(&self.c, &w.lin, ul),
        }
    }

    /// [`Articulated::mul_planar`] for an inertia whose row and column S are zero.
    #[inline(always)]
    pub fn mul_planar_null_z(&self, m: &Sv) -> Sv {
        let (a, b, c) = (&self.a, &self.b, &self.c);
        let (w, v) = (&m.ang, &m.lin);
        Sv::new(
            Vector3::new(
                a.m11 * w.x + a.m12 * w.y + b.m11 * v.x + b.m12 * v.y,
                a.m21 * w.x + a.m22 * w.y + b.m21 * v.x + b.m22 * v.y,
                0.0,
            ),
            b.row(0).transpose() * w.x + b.row(1).transpose() * w.y + c.column(0) * v.x + c.column(1) * v.y,
        )
    }

    /// I − U D⁻¹ Uᵀ, given D⁻¹.
    #[inline(always)]
    pub fn minus_rank_one(&self, u: &Sv, d_inv: f64) -> Articulated {
        let w = *u * d_inv;
        Articulated {
            a: minus_outer_symmetric(&self.a, &w.ang, &u.ang),
            b: self.b - w.ang * u.lin.transpose(),
            c: minus_outer_symmetric(&self.c, &w.lin, &u.lin),
        }
    }
}

/// The robot seen as Featherstone's chain of bodies 1…6: body i carries the
/// frame G_i = F_i·Rz(θ_i) (origin O_i, z the axis of joint i), so that
/// G_i = G_{i−1}·M_{i−1}·Rz(θ_i) with M_0 = B (F_1 in the base frame, G_0 the
/// base frame) and M_i the constant placement of [`crate::Kinematics`].
/// Member i's data (in F_{i+1} = G_i·M_i) is turned into G_i once, and the
/// payload (member 7, at O_7 with F_7's axes) is folded into body 6.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SpatialBodies {
    /// R_i of M_i (F_{i+1} in G_i), i = 0…6 (M_0 = B).
    turn: [Twist; NJ + 1],
    /// p_i of M_i: from O_i to O_{i+1} in G_i (for i = 0, from the base origin to O_1).
    pub pos: [Vector3<f64>; NJ + 1],
    /// I_i: body i's rigid-body inertia about O_i in G_i.
    pub inertia: [Rigid; NJ],
    /// a_0 = (0, −g): gravity as a fictitious acceleration of the base, in the base frame.
    pub a_base: Sv,
    /// The placement codes of M_0 … M_5 ([`structure::placement`]), [`structure::pack`]ed
    /// 5 bits each: the structure of the transforms ^iX_λ(i), i = 1…6, that the
    /// recursions compiled for a known structure ([`crate::dynamics::crba`],
    /// [`crate::dynamics::aba`]) check.
    pub structure: u64,
    /// Each joint's rotor inertia as the joint sees it, N²·J_m (kg·m²; Pinocchio's
    /// `armature`): added to M_ii and to D_i ([`crate::Robot::with_armature`]).
    pub armature: [f64; NJ],
}

impl SpatialBodies {
    /// The constants of a chain with placements M_0 … M_6 ([`structure::placements_of`])
    /// whose codes are `codes` (M_0's, then bodies 1–5's), body i + 1 of mass
    /// `mass[i]`, first moment `m_rho[i]` and inertia `i_o[i]` about its joint
    /// origin O_{i+1}, in the frame F_{i+2} it carries (the payload folded into
    /// body 6), under `gravity` (base frame); built once with the robot
    /// ([`crate::model::bodies::Bodies`]).
    pub fn new(
        placements: &[(Twist, Vector3<f64>); NJ + 1],
        codes: [Code; NJ],
        mass: &[f64; NJ],
        m_rho: &[Vector3<f64>; NJ],
        i_o: &[Matrix3<f64>; NJ],
        gravity: &Vector3<f64>,
    ) -> SpatialBodies {
        let turn = placements.map(|(t, _)| t);
        // Body i + 1 is given about O_{i+1} in F_{i+2} = G_{i+1}·M_{i+1}: it turns into G_{i+1} by R_{i+1}.
        let inertia = std::array::from_fn(|i| {
            let r = &turn[i + 1];
            Rigid { m: mass[i], h: r.mul(&m_rho[i]), i_o: twist_symmetric(r, &i_o[i]) }
        });
        SpatialBodies {
            turn,
            pos: placements.map(|(_, p)| p),
            inertia,
            a_base: Sv::new(Vector3::zeros(), -gravity),
            structure: structure::pack(structure::placement_parts(codes), 5),
            armature: [0.0; NJ],
        }
    }

    /// ^iX_λ(i) for the 0-based joint index `i` at (sin θ_i, cos θ_i):
    /// Q = R_{i−1} Rz(θ_i), r = p_{i−1}.
    #[inline(always)]
    pub fn xup(&self, i: usize, (s, c): (f64, f64)) -> Xform {
        let q = match self.turn[i] {
            Twist::Matrix(r) => {
                // The columns of R Rz(θ): c R₀ + s R₁, −s R₀ + c R₁, R₂.
                let (r0, r1) = (r.column(0), r.column(1));
                Rot::Matrix(Matrix3::from_columns(&[r0 * c + r1 * s, r1 * c - r0 * s, r.column(2).into_owned()]))
            }
            twist => Rot::Dh { theta: (s, c), twist },
        };
        Xform { q, r: self.pos[i] }
    }

    /// ^iX_λ(i) as an [`XformK`] of the placement code `K`, which must be that of
    /// M_{i−1} ([`SpatialBodies::structure`]).
    #[inline(always)]
    pub fn xup_k<const K: Code>(&self, i: usize, (s, c): (f64, f64)) -> XformK<K> {
        XformK { s, c, r: self.pos[i] }
    }
}

/// ^iX_λ(i) = rot(E) xlt(r) with E = Qᵀ, Q = R Rz(θ), for a twist R and the
/// zeros of r known at compile time (the placement code `K` of M_{i−1}, twist
/// bits 0–2: [`crate::model::structure`]): the same arithmetic as
/// [`Xform`], less the products with the structural zeros.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct XformK<const K: Code> {
    s: f64,
    c: f64,
    r: Vector3<f64>,
}

/// R B Rᵀ for the twist bits `t`.
#[inline(always)]
fn tw_general(t: u32, b: &Matrix3<f64>) -> Matrix3<f64> {
    match t {
        0 => *b,
        1 => swap_yz::<true>(b),
        _ => swap_yz::<false>(b),
    }
}

/// r × v for an r whose components outside the mask `m` are zero.
#[inline(always)]
fn cross_k(m: u32, r: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let t = |on: bool, a: f64, b: f64| if on { a * b } else { 0.0 };
    let (x, y, z) = (m & 1 != 0, m & 2 != 0, m & 4 != 0);
    Vector3::new(t(y, r.y, v.z) - t(z, r.z, v.y), t(z, r.z, v.x) - t(x, r.x, v.z), t(x, r.x, v.y) - t(y, r.y, v.x))
}

/// [`shift`] for an r with the zeros outside the mask `m`, the upper triangle of A'' only.
#[inline(always)]
fn shift_k(m: u32, r: &Vector3<f64>, i: &Articulated) -> Articulated {
    let (a, b, c) = (&i.a, &i.b, &i.c);
    let b2 = b + Matrix3::from_columns(&[
        cross_k(m, r, &c.column(0).into_owned()),
        cross_k(m, r, &c.column(1).into_owned()),
        cross_k(m, r, &c.column(2).into_owned()),
    ]);
    // (r× Bᵀ)_{jk} = (r × B_{k·})_j and (−B'' r×)_{jk} = (r × B''_{j·})_k.
    // Spelled out, not `[0, 1, 2].map(…)`: that one is not inlined into the passes.
    let p_k = |k: usize| cross_k(m, r, &b.row(k).transpose());
    let q_j = |j: usize| cross_k(m, r, &b2.row(j).transpose());
    let (p, q) = ([p_k(0), p_k(1), p_k(2)], [q_j(0), q_j(1), q_j(2)]);
    let e = |j: usize, k: usize| a[(j, k)] + p[k][j] + q[j][k];
    let (xy, xz, yz) = (e(0, 1), e(0, 2), e(1, 2));
    Articulated { a: Matrix3::new(e(0, 0), xy, xz, xy, e(1, 1), yz, xz, yz, e(2, 2)), b: b2, c: *c }
}

impl<const K: Code> XformK<K> {
    const TW: u32 = structure::twist_of(K);
    const R: u32 = structure::p_mask(K);

    /// Qᵀ v = Rz(−θ) Rᵀ v.
    #[inline(always)]
    fn q_tr(&self, v: &Vector3<f64>) -> Vector3<f64> {
        turn::<0, 1>((-self.s, self.c), &permute(Self::TW, true, (*v).into()).into())
    }

    /// Q v = R Rz(θ) v.
    #[inline(always)]
    fn q(&self, v: &Vector3<f64>) -> Vector3<f64> {
        permute(Self::TW, false, turn::<0, 1>((self.s, self.c), v).into()).into()
    }

    /// X m = (E ω, E (v − r × ω)).
    #[inline(always)]
    pub fn motion(&self, m: &Sv) -> Sv {
        if Self::R == 0 {
            Sv::new(self.q_tr(&m.ang), self.q_tr(&m.lin))
        } else {
            Sv::new(self.q_tr(&m.ang), self.q_tr(&(m.lin - cross_k(Self::R, &self.r, &m.ang))))
        }
    }

    /// ^λX*_i f = (Eᵀ n + r × Eᵀ f, Eᵀ f).
    #[inline(always)]
    pub fn force_to_parent(&self, f: &Sv) -> Sv {
        let f_p = self.q(&f.lin);
        if Self::R == 0 {
            Sv::new(self.q(&f.ang), f_p)
        } else {
            Sv::new(self.q(&f.ang) + cross_k(Self::R, &self.r, &f_p), f_p)
        }
    }

    /// ^λX*_i I^a ^iX_λ for an articulated inertia I^a = I^A − U D⁻¹ Uᵀ passed
    /// on by a joint, whose row and column S (angular z) are zero
    /// ([`Articulated::minus_rank_one_null_z`]): those entries are not read.
    #[inline(always)]
    pub fn articulated_to_parent(&self, i: &Articulated) -> Articulated {
        let (s, c) = (self.s, self.c);
        let (a, b) = (&i.a, &i.b);
        // Rz A Rzᵀ with A's row and column z zero: the x–y block turns.
        let (cc, ss, cs) = (c * c, s * s, c * s);
        let a2 = {
            let (xx, yy, xy) = (a.m11, a.m22, a.m12);
            let r_xx = cc * xx - 2.0 * cs * xy + ss * yy;
            let r_yy = ss * xx + 2.0 * cs * xy + cc * yy;
            let r_xy = cs * (xx - yy) + (cc - ss) * xy;
            Matrix3::new(r_xx, r_xy, 0.0, r_xy, r_yy, 0.0, 0.0, 0.0, 0.0)
        };
        // Rz B Rzᵀ with B's row z zero.
        let b2 = {
            let t0_k = |k: usize| c * b[(0, k)] - s * b[(1, k)];
            let t1_k = |k: usize| s * b[(0, k)] + c * b[(1, k)];
            let (t0, t1) = ([t0_k(0), t0_k(1), t0_k(2)], [t1_k(0), t1_k(1), t1_k(2)]);
            let col = |t: &[f64; 3]| (c * t[0] - s * t[1], s * t[0] + c * t[1], t[2]);
            let ((b00, b01, b02), (b10, b11, b12)) = (col(&t0), col(&t1));
            Matrix3::new(b00, b01, b02, b10, b11, b12, 0.0, 0.0, 0.0)
        };
        let turned = Articulated {
            a: tw_general(Self::TW, &a2),
            b: tw_general(Self::TW, &b2),
            c: tw_general(Self::TW, &turn_symmetric::<0, 1>((s, c), &i.c)),
        };
        if Self::R == 0 {
            turned
        } else {
            shift_k(Self::R, &self.r, &turned)
        }
    }
}

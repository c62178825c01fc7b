//! The joint torques of a payload are linear in its ten inertial parameters:
//! τ_payload = Y_p(θ, θ̇, θ̈) · π, with
//!
//! ```text
//! π = (m, m·c_x, m·c_y, m·c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz)
//! ```
//!
//! the mass, its first moment about the flange origin O_7 and the inertia about
//! O_7, all in the flange frame F_7 (Pinocchio's `toDynamicParameters` order). Y_p
//! is the payload regressor, 6 × 10.
//!
//! Column by column it is the report's recursion run on a wrench: the outward
//! recursion (eqs. 2–10) gives the flange's ω_7, ω̇_7 and, from the centre-of-mass
//! acceleration c̈_7, the acceleration of O_7 itself, a_O = c̈_7 − ω̇_7 × ρ_7 −
//! ω_7 × (ω_7 × ρ_7), gravity folded in (c̈_0 = −g). A body at the flange exerts
//! there, in F_7,
//!
//! ```text
//! F = m·a_O + ω̇ × (m·c) + ω × (ω × (m·c))
//! N = I_O·ω̇ + ω × (I_O·ω) + (m·c) × a_O
//! ```
//!
//! each linear in π, and the inward recursion (eqs. 11–16) with massless links
//! carries that wrench to every joint: F_i = Q_i·F_{i+1}, σ_i = Q_i·((Q_iᵀ a_i) ×
//! F_{i+1} + σ_{i+1}), τ_i = σ_i · z_i. Checked in the tests against the
//! difference of two `rnea`s (with and without the payload) for random physical
//! payloads, and against finite differences.
//!
//! The same for each link ([`joint_torque_regressor`], 6 × 60): member i's wrench about
//! O_i in F_{i+1} axes (the report's frame of its parameters ρ_i and I_i), carried in
//! from joint i; Y·(π_1 … π_6) + Y_p·π_7 + N²J_m·θ̈ is `rnea`.

use nalgebra::{Matrix3, SMatrix, Vector3, Vector6};

use crate::dynamics::rnea::{inverse_dynamics, MemberState};
use crate::math::consts::{NJ, NM};
use crate::model::inertia::{Inertial, Payload};
use crate::model::robot::Robot;

/// Parameters of one rigid body.
pub const NP: usize = 10;

/// The 6 × 10 payload regressor.
pub type PayloadRegressor = SMatrix<f64, NJ, NP>;

/// π of `payload`: (m, m·c, I about O_7 in F_7 as I_xx, I_xy, I_yy, I_xz, I_yz, I_zz).
pub fn payload_parameters(payload: &Payload) -> SMatrix<f64, NP, 1> {
    body_parameters(&Inertial { mass: payload.mass, rho: payload.com, inertia: payload.inertia })
}

/// The payload (mass, centre of mass in F_7, inertia about the centre of mass) of π,
/// unchecked; `None` for a zero or non-finite mass.
pub fn payload_of_parameters(pi: &SMatrix<f64, NP, 1>) -> Option<(f64, Vector3<f64>, Matrix3<f64>)> {
    let m = pi[0];
    if !(m.is_finite() && m != 0.0) {
        return None;
    }
    let c = Vector3::new(pi[1], pi[2], pi[3]) / m;
    let i_o = Matrix3::new(pi[4], pi[5], pi[7], pi[5], pi[6], pi[8], pi[7], pi[8], pi[9]);
    Some((m, c, i_o - m * (Matrix3::identity() * c.dot(&c) - c * c.transpose())))
}

/// The cross-product matrix of ω: `cross(ω)·x = ω × x`.
fn cross(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// L(w) with I·w = L(w)·(I_xx, I_xy, I_yy, I_xz, I_yz, I_zz).
fn inertia_map(w: &Vector3<f64>) -> SMatrix<f64, 3, 6> {
    SMatrix::<f64, 3, 6>::from_row_slice(&[
        w.x, w.y, 0.0, w.z, 0.0, 0.0, //
        0.0, w.x, w.y, 0.0, w.z, 0.0, //
        0.0, 0.0, 0.0, w.x, w.y, w.z,
    ])
}

/// The wrench regressor of a body: its wrench (force, then moment about the frame's
/// origin, both in its axes) is A·π for a frame turning at ω, ω̇ whose origin accelerates at
/// a_O (gravity folded in).
fn wrench_regressor(w: &Vector3<f64>, wd: &Vector3<f64>, a_o: &Vector3<f64>) -> SMatrix<f64, 6, NP> {
    let (wx, wdx) = (cross(w), cross(wd));
    let mut a = SMatrix::<f64, 6, NP>::zeros();
    a.fixed_view_mut::<3, 1>(0, 0).copy_from(a_o);
    a.fixed_view_mut::<3, 3>(0, 1).copy_from(&(wdx + wx * wx));
    a.fixed_view_mut::<3, 3>(3, 1).copy_from(&(-cross(a_o)));
    a.fixed_view_mut::<3, 6>(3, 4).copy_from(&(inertia_map(wd) + wx * inertia_map(w)));
    a
}

/// The joint torques of a wrench (f, σ) that member `i` (1 … 7) exerts at O_i in F_{i+1}
/// axes, carried inward through massless links: eqs. (12)–(16) without the members' own terms.
fn carried(robot: &Robot, q: &Vector6<f64>, i: usize, mut f: Vector3<f64>, mut sigma: Vector3<f64>) -> Vector6<f64> {
    let mut tau = Vector6::zeros();
    if i <= NJ {
        let (qi, _) = robot.kin.transform(i - 1, q[i - 1]);
        (f, sigma) = (qi * f, qi * sigma);
        tau[i - 1] = sigma.z;
    }
    for j in (1..i.min(NJ + 1)).rev() {
        let (qj, aj) = robot.kin.transform(j - 1, q[j - 1]);
        sigma = qj * ((qj.transpose() * aj).cross(&f) + sigma);
        f = qj * f;
        tau[j - 1] = sigma.z;
    }
    tau
}

/// The regressor of member `i` (1 … 7) in `states` (the outward recursion's): 6 × 10.
fn member_regressor(robot: &Robot, q: &Vector6<f64>, states: &[MemberState; NM], i: usize) -> PayloadRegressor {
    let (s, rho) = (&states[i - 1], robot.members()[i - 1].rho);
    let a_o = s.c_ddot - s.omega_dot.cross(&rho) - s.omega.cross(&s.omega.cross(&rho));
    let wrench = wrench_regressor(&s.omega, &s.omega_dot, &a_o);
    let mut y = PayloadRegressor::zeros();
    for k in 0..NP {
        let (f, sigma) = (wrench.fixed_view::<3, 1>(0, k).into_owned(), wrench.fixed_view::<3, 1>(3, k).into_owned());
        y.set_column(k, &carried(robot, q, i, f, sigma));
    }
    y
}

/// Y_p(θ, θ̇, θ̈) of `robot` (see the module doc): τ of a payload π at the flange is Y_p·π,
/// whatever payload `robot` itself carries.
pub fn payload_regressor(robot: &Robot, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>) -> PayloadRegressor {
    let states = inverse_dynamics(robot, q, qd, qdd).members;
    member_regressor(robot, q, &states, NM)
}

/// The 6 × 60 joint-torque regressor: τ of the six links is Y·(π_1, …, π_6), π_i member i's
/// parameters as [`body_parameters`] gives them (about O_i, in F_{i+1} axes, the report's
/// frame of member i); the payload and the rotors are not in it (add Y_p·π_7 and N²J_m θ̈).
pub fn joint_torque_regressor(
    robot: &Robot,
    q: &Vector6<f64>,
    qd: &Vector6<f64>,
    qdd: &Vector6<f64>,
) -> SMatrix<f64, NJ, { NJ * NP }> {
    let states = inverse_dynamics(robot, q, qd, qdd).members;
    let mut y = SMatrix::<f64, NJ, { NJ * NP }>::zeros();
    for i in 1..=NJ {
        y.fixed_view_mut::<NJ, NP>(0, NP * (i - 1)).copy_from(&member_regressor(robot, q, &states, i));
    }
    y
}

/// π of a member (m, m·ρ, and the inertia about O_i from its inertia about the centre of
/// mass, in F_{i+1} axes), in the order of [`payload_parameters`].
pub fn body_parameters(body: &Inertial) -> SMatrix<f64, NP, 1> {
    let (m, c) = (body.mass, body.rho);
    let i = body.inertia + m * (Matrix3::identity() * c.dot(&c) - c * c.transpose());
    SMatrix::<f64, NP, 1>::from_column_slice(&[
        m,
        m * c.x,
        m * c.y,
        m * c.z,
        i[(0, 0)],
        i[(0, 1)],
        i[(1, 1)],
        i[(0, 2)],
        i[(1, 2)],
        i[(2, 2)],
    ])
}

impl Robot {
    /// Y_p(θ, θ̇, θ̈), 6 × 10: τ of a payload of parameters π is Y_p·π ([`payload_regressor`]).
    ///
    /// ```
    /// use m16ib_core::{Payload, Robot};
    /// use m16ib_core::dynamics::regressor::payload_parameters;
    /// use nalgebra::{Matrix3, Vector3, Vector6};
    /// let bare = Robot::m16ib(0.0);
    /// let block = Payload::new(7.0, Vector3::new(0.05, -0.02, 0.12), Matrix3::from_diagonal(&Vector3::new(0.04, 0.05, 0.03))).unwrap();
    /// let (q, qd, qdd) = (Vector6::new(0.1, -0.4, 0.3, 0.2, 0.5, -0.1), Vector6::repeat(0.5), Vector6::repeat(-1.0));
    /// let tau = bare.payload_regressor(&q, &qd, &qdd) * payload_parameters(&block);
    /// let reference = bare.with_payload(block).rnea(&q, &qd, &qdd) - bare.rnea(&q, &qd, &qdd);
    /// assert!((tau - reference).amax() < 1e-10 * reference.amax());
    /// ```
    pub fn payload_regressor(&self, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>) -> PayloadRegressor {
        payload_regressor(self, q, qd, qdd)
    }

    /// The 6 × 60 regressor of the six links ([`joint_torque_regressor`]).
    pub fn joint_torque_regressor(
        &self,
        q: &Vector6<f64>,
        qd: &Vector6<f64>,
        qdd: &Vector6<f64>,
    ) -> SMatrix<f64, NJ, { NJ * NP }> {
        joint_torque_regressor(self, q, qd, qdd)
    }
}

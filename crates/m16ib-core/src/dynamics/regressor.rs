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

use nalgebra::{Matrix3, SMatrix, Vector3, Vector6};

use crate::dynamics::rnea::inverse_dynamics;
use crate::math::consts::{NJ, NM};
use crate::model::inertia::Payload;
use crate::model::robot::Robot;

/// Parameters of one rigid body.
pub const NP: usize = 10;

/// The 6 × 10 payload regressor.
pub type PayloadRegressor = SMatrix<f64, NJ, NP>;

/// π of `payload`: (m, m·c, I about O_7 in F_7 as I_xx, I_xy, I_yy, I_xz, I_yz, I_zz).
pub fn payload_parameters(payload: &Payload) -> SMatrix<f64, NP, 1> {
    let (m, c) = (payload.mass, payload.com);
    // Parallel axes: I_O = I_c + m·(cᵀc·1 − c·cᵀ).
    let i = payload.inertia + m * (Matrix3::identity() * c.dot(&c) - c * c.transpose());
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

/// Y_p(θ, θ̇, θ̈) of `robot` (see the module doc): τ of a payload π at the flange is Y_p·π,
/// whatever payload `robot` itself carries.
pub fn payload_regressor(robot: &Robot, q: &Vector6<f64>, qd: &Vector6<f64>, qdd: &Vector6<f64>) -> PayloadRegressor {
    let flange = inverse_dynamics(robot, q, qd, qdd).members[NM - 1];
    let (w, wd, rho) = (flange.omega, flange.omega_dot, robot.members()[NM - 1].rho);
    let a_o = flange.c_ddot - wd.cross(&rho) - w.cross(&w.cross(&rho));
    // The wrench at O_7 in F_7, per parameter: rows F (3) then N (3).
    let (wx, wdx) = (cross(&w), cross(&wd));
    let mut wrench = SMatrix::<f64, 6, NP>::zeros();
    wrench.fixed_view_mut::<3, 1>(0, 0).copy_from(&a_o);
    wrench.fixed_view_mut::<3, 3>(0, 1).copy_from(&(wdx + wx * wx));
    wrench.fixed_view_mut::<3, 3>(3, 1).copy_from(&(-cross(&a_o)));
    wrench.fixed_view_mut::<3, 6>(3, 4).copy_from(&(inertia_map(&wd) + wx * inertia_map(&w)));
    // Inward through the massless links 6 … 1.
    let mut y = PayloadRegressor::zeros();
    for k in 0..NP {
        let (mut f, mut sigma) =
            (wrench.fixed_view::<3, 1>(0, k).into_owned(), wrench.fixed_view::<3, 1>(3, k).into_owned());
        for i in (1..=NJ).rev() {
            let (qi, ai) = robot.kin.transform(i - 1, q[i - 1]);
            sigma = qi * ((qi.transpose() * ai).cross(&f) + sigma);
            f = qi * f;
            y[(i - 1, k)] = sigma.z;
        }
    }
    y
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
}

//! Denavit–Hartenberg transform of one member (report, "Kinematics
//! computations", step 2; Annex `Transformation_matrix.m`):
//!
//! T_i = Rz(θ_i) · Tz(b_i) · Tx(a_i) · Rx(α_i) = [ Q_i  a_i ; 0  1 ]
//!
//! Q_i is the orientation of F_{i+1} in F_i and a_i the vector from O_i to
//! O_{i+1}, both expressed in F_i.

use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};

use crate::math::pose::Pose;

/// Which of the exact twists α is: 0 for 0, 1 for +90°, 2 for −90°, 3 for any other
/// (as the twist bits of a structure code, `crate::model::structure`).
pub const fn exact_twist(alpha: f64) -> u32 {
    use std::f64::consts::FRAC_PI_2;
    if alpha == 0.0 {
        0
    } else if alpha == FRAC_PI_2 {
        1
    } else if alpha == -FRAC_PI_2 {
        2
    } else {
        3
    }
}

/// One row of the DH table: a_i, b_i (m) and the twist α_i (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DhRow {
    /// Link length a_i along x_{i+1} (m).
    pub a: f64,
    /// Link offset b_i along z_i (m).
    pub b: f64,
    /// Twist α_i about x_{i+1} (rad).
    pub alpha: f64,
}

impl DhRow {
    /// (sin α_i, cos α_i), exact for the twists 0 and ±90° (f64's cos(π/2) is 6e-17, not 0).
    #[inline]
    pub fn twist_sin_cos(&self) -> (f64, f64) {
        match exact_twist(self.alpha) {
            0 => (0.0, 1.0),
            1 => (1.0, 0.0),
            2 => (-1.0, 0.0),
            _ => self.alpha.sin_cos(),
        }
    }

    /// (Q_i, a_i) for the joint angle θ_i.
    #[inline]
    pub fn transform(&self, theta: f64) -> (Matrix3<f64>, Vector3<f64>) {
        let (s, c) = theta.sin_cos();
        let (sa, ca) = self.twist_sin_cos();
        let q = Matrix3::new(
            c,
            -ca * s,
            sa * s, //
            s,
            ca * c,
            -sa * c, //
            0.0,
            sa,
            ca,
        );
        (q, Vector3::new(self.a * c, self.a * s, self.b))
    }

    /// M_i = Tz(b_i) Tx(a_i) Rx(α_i), with the exact rotation for the twists 0 and ±90°.
    pub fn placement(&self) -> Pose {
        let (s, c) = self.twist_sin_cos();
        let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c);
        Pose::from_parts(Translation3::new(self.a, 0.0, self.b), Rotation3::from_matrix_unchecked(rx))
    }
}

//! Forward dynamics θ̈ = M(θ)⁻¹ (τ − h(θ, θ̇)) the second way: the mass matrix
//! by the composite-rigid-body algorithm ([`crate::dynamics::crba`]), the bias torques
//! by the recursion at θ̈ = 0 ([`crate::dynamics::nonlinear_effects`]), and the solve by
//! the LTDL factorisation M = Lᵀ D L (L unit lower triangular, D diagonal):
//! Featherstone, *Rigid Body Dynamics Algorithms* (2008), §6.5, which for a
//! chain (λ(i) = i − 1) is dense:
//!
//! ```text
//! factorise, k = 6 … 1:  for i = k−1 … 1:  a = H_ki / H_kk
//!                                          H_ij −= a H_kj   (j = i … 1)
//!                                          H_ki = a          (L_ki)
//!                        D_kk = H_kk
//! solve Lᵀ y = b:        k = 6 … 1:  b_i −= L_ki b_k   (i < k)
//! y = D⁻¹ y;  solve L x = y:  k = 1 … 6:  x_k = y_k − Σ_{i<k} L_ki x_i
//! ```
//!
//! This is how MuJoCo computes forward dynamics, and for six joints it is
//! faster here than the articulated-body algorithm ([`crate::dynamics::aba`]), which it
//! equals to rounding (tested): `mass_matrix` and `nonlinear_effects` are
//! the two fast recursions, and the factorisation is some 90 multiply–adds.
//! [`crate::jobs::simulate`] uses it. A D_kk that is not > 0 (M not positive
//! definite: a joint that moves no inertia) gives θ̈ all NaN. No allocation.

use nalgebra::Vector6;

use crate::math::consts::NJ;
use crate::model::robot::Robot;

/// θ̈ (rad/s²) for the motor torques τ (N·m) at θ, θ̇, by M(θ)⁻¹ (τ − h); the
/// same as [`crate::dynamics::aba::forward_dynamics`] to rounding.
pub fn forward_dynamics_cholesky(
    robot: &Robot,
    q: &Vector6<f64>,
    qd: &Vector6<f64>,
    tau: &Vector6<f64>,
) -> Vector6<f64> {
    let m = robot.mass_matrix(q);
    let b = tau - robot.nonlinear_effects(q, qd);
    let mut h: [[f64; NJ]; NJ] = std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]));
    Vector6::from(solve(&mut h, b.into()))
}

/// x = H⁻¹ b, H symmetric positive definite: the LTDL factorisation of H in
/// place (L_ki below the diagonal), with Lᵀ y = b solved along (b is carried
/// as one more column, so that it costs no pass of its own), then D⁻¹ and
/// L x = D⁻¹ y. All NaN when some D_kk is not > 0.
#[inline(always)]
fn solve(h: &mut [[f64; NJ]; NJ], mut b: [f64; NJ]) -> [f64; NJ] {
    for k in (0..NJ).rev() {
        let (above, from_k) = h.split_at_mut(k);
        let row_k = &mut from_k[0];
        let d = row_k[k];
        if d.is_nan() || d <= 0.0 {
            return [f64::NAN; NJ];
        }
        let d_inv = 1.0 / d;
        for i in (0..k).rev() {
            let a = row_k[i] * d_inv; // L_ki
            for (h_ij, h_kj) in above[i][..=i].iter_mut().zip(&row_k[..=i]) {
                *h_ij -= a * h_kj;
            }
            b[i] -= a * b[k];
            row_k[i] = a;
        }
        b[k] *= d_inv; // y_k / D_kk
    }
    for k in 0..NJ {
        for i in 0..k {
            b[k] -= h[k][i] * b[i];
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::solve;
    use nalgebra::{Matrix6, Vector6};

    /// The factors reassemble H (H = Lᵀ D L), and the solve inverts it, on a dense
    /// positive definite matrix with entries of mixed sizes.
    #[test]
    fn ltdl_factors_and_solves_a_dense_positive_definite_matrix() {
        let a = Matrix6::from_fn(|i, j| ((3 * i + 5 * j) as f64 * 0.37).sin() * (1.0 + i as f64));
        let h = a * a.transpose() + Matrix6::identity() * 0.5;
        let mut f: [[f64; 6]; 6] = std::array::from_fn(|i| std::array::from_fn(|j| h[(i, j)]));
        let b = Vector6::new(1.0, -2.0, 0.5, 3.0, -1.0, 2.0);
        let x = Vector6::from(solve(&mut f, b.into()));
        assert!((h * x - b).amax() < 1e-12 * b.amax() * h.amax(), "residual {}", h * x - b);
        let reference = h.cholesky().unwrap().solve(&b);
        assert!((x - reference).amax() < 1e-10 * reference.amax());
        // f now holds L below the diagonal; D from the pivots.
        let l = Matrix6::from_fn(|i, j| {
            if i == j {
                1.0
            } else if j < i {
                f[i][j]
            } else {
                0.0
            }
        });
        let d = Matrix6::from_fn(|i, j| if i == j { f[i][i] } else { 0.0 });
        assert!((l.transpose() * d * l - h).amax() < 1e-12 * h.amax());
    }

    /// A matrix that is not positive definite gives NaN, not a wrong finite answer.
    #[test]
    fn ltdl_refuses_an_indefinite_matrix() {
        let mut f = [[0.0; 6]; 6];
        for (i, row) in f.iter_mut().enumerate() {
            row[i] = if i == 2 { -1.0 } else { 1.0 };
        }
        assert!(solve(&mut f, [1.0; 6]).iter().all(|x| x.is_nan()));
    }
}

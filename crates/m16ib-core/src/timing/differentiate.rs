//! Joint rates θ̇ and accelerations θ̈ from uniformly sampled angles θ_k,
//! second-order accurate everywhere, ends included.
//!
//! With h = dt and θ_k = θ(t_k), Taylor expansion gives (interior, 0 < k < N−1):
//!
//! θ̇_k = (θ_{k+1} − θ_{k−1}) / (2h)            = θ̇(t_k) + h²/6 · θ⁽³⁾ + O(h⁴)
//! θ̈_k = (θ_{k+1} − 2θ_k + θ_{k−1}) / h²        = θ̈(t_k) + h²/12 · θ⁽⁴⁾ + O(h⁴)
//!
//! and at the ends the one-sided stencils of the same order (shown for k = 0;
//! k = N−1 mirrors them, with the signs of θ̇'s weights flipped):
//!
//! θ̇_0 = (−3θ_0 + 4θ_1 − θ_2) / (2h)            = θ̇(t_0) − h²/3 · θ⁽³⁾ + O(h³)
//! θ̈_0 = (2θ_0 − 5θ_1 + 4θ_2 − θ_3) / h²        = θ̈(t_0) − 11h²/12 · θ⁽⁴⁾ + O(h³)
//!
//! So |θ̇ error| ≤ h²/3 · max|θ⁽³⁾| and |θ̈ error| ≤ 11h²/12 · max|θ⁽⁴⁾| to
//! leading order, the largest at the ends. Rounding adds at most
//! (Σ|weights|)·ε_θ: for the `.trj` file's 9 decimals (ε_θ = 5·10⁻¹⁰ rad)
//! 2·10⁻⁹/h rad/s and 6·10⁻⁹/h² rad/s² (both negligible for h ≥ 1 ms).
//!
//! Needs N ≥ 4 samples (the 4-point end stencil of θ̈).

use nalgebra::Vector6;

use crate::math::error::{Error, Result};

/// θ̇_k and θ̈_k of every sample.
pub type SampledRates = (Vec<Vector6<f64>>, Vec<Vector6<f64>>);

/// Fewest samples [`central_difference_rates`] accepts.
pub const MIN_SAMPLES: usize = 4;

/// (θ̇_k, θ̈_k) for every sample by the second-order stencils of the module header.
///
/// ```
/// use nalgebra::Vector6;
/// // θ = t² is differentiated exactly (its third derivative is zero).
/// let h = 0.1;
/// let q: Vec<_> = (0..5).map(|k| Vector6::repeat((k as f64 * h).powi(2))).collect();
/// let (qd, qdd) = m16ib_core::timing::differentiate::central_difference_rates(&q, h).unwrap();
/// assert!((qd[4][0] - 0.8).abs() < 1e-12 && (qdd[0][0] - 2.0).abs() < 1e-10);
/// ```
pub fn central_difference_rates(q: &[Vector6<f64>], dt: f64) -> Result<SampledRates> {
    let n = q.len();
    if n < MIN_SAMPLES {
        return Err(Error::invalid(
            "rates",
            "central",
            format!("second-order differences need at least {MIN_SAMPLES} samples, the trajectory has {n}"),
        ));
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::invalid("dt", dt, "must be a finite sample period > 0 s"));
    }
    let h = dt;
    let (l, m) = (n - 1, n - 2);
    let qd = (0..n)
        .map(|k| match k {
            0 => (-3.0 * q[0] + 4.0 * q[1] - q[2]) / (2.0 * h),
            _ if k == l => (3.0 * q[l] - 4.0 * q[m] + q[m - 1]) / (2.0 * h),
            _ => (q[k + 1] - q[k - 1]) / (2.0 * h),
        })
        .collect();
    let qdd = (0..n)
        .map(|k| match k {
            0 => (2.0 * q[0] - 5.0 * q[1] + 4.0 * q[2] - q[3]) / (h * h),
            _ if k == l => (2.0 * q[l] - 5.0 * q[m] + 4.0 * q[m - 1] - q[m - 2]) / (h * h),
            _ => (q[k + 1] - 2.0 * q[k] + q[k - 1]) / (h * h),
        })
        .collect();
    Ok((qd, qdd))
}

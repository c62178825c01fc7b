//! Joint rates θ̇ and accelerations θ̈ from sampled angles θ_k, second-order
//! accurate everywhere, ends included: on a uniform grid by the stencils below, on an
//! uneven one (a recorded `JointState` stream) by [`rates_on_times`].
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

/// The weights w_j of the `order`-th derivative at `x0` of the polynomial through the points
/// `x` (f⁽ᵐ⁾(x0) ≈ Σ w_j f(x_j)), by Fornberg's recursion ("Generation of finite difference
/// formulas on arbitrarily spaced grids", Mathematics of Computation 51, 1988).
pub fn derivative_weights(x0: f64, x: &[f64], order: usize) -> Vec<f64> {
    let n = x.len();
    // c[j][m]: weight of point j for derivative m, over the points seen so far.
    let mut c = vec![vec![0.0; order + 1]; n];
    c[0][0] = 1.0;
    let mut c1 = 1.0;
    let mut c4 = x[0] - x0;
    for i in 1..n {
        let mn = i.min(order);
        let mut c2 = 1.0;
        let c5 = c4;
        c4 = x[i] - x0;
        for j in 0..i {
            let c3 = x[i] - x[j];
            c2 *= c3;
            if j == i - 1 {
                for m in (1..=mn).rev() {
                    c[i][m] = c1 * (m as f64 * c[i - 1][m - 1] - c5 * c[i - 1][m]) / c2;
                }
                c[i][0] = -c1 * c5 * c[i - 1][0] / c2;
            }
            for m in (1..=mn).rev() {
                c[j][m] = (c4 * c[j][m] - m as f64 * c[j][m - 1]) / c3;
            }
            c[j][0] = c4 * c[j][0] / c3;
        }
        c1 = c2;
    }
    c.iter().map(|w| w[order]).collect()
}

/// (θ̇_k, θ̈_k) of angles sampled at increasing, not necessarily uniform times `t`: θ̇ from
/// the three-point stencil around each sample (k − 1, k, k + 1; one-sided at the ends), θ̈
/// from a four-point stencil (k − 1 … k + 2, shifted inside at the ends), both second-order
/// accurate and exact for a quadratic motion (θ̈ also for a cubic), with the weights of
/// [`derivative_weights`]. On a uniform grid θ̇ is [`central_difference_rates`]' θ̇.
///
/// ```
/// use nalgebra::Vector6;
/// // θ = t² on an uneven grid is differentiated exactly.
/// let t = [0.0, 0.1, 0.25, 0.3, 0.5, 0.52];
/// let q: Vec<_> = t.iter().map(|&t| Vector6::repeat(t * t)).collect();
/// let (qd, qdd) = m16ib_core::timing::differentiate::rates_on_times(&q, &t).unwrap();
/// assert!((qd[2][0] - 0.5).abs() < 1e-12 && (qdd[5][0] - 2.0).abs() < 1e-9);
/// ```
pub fn rates_on_times(q: &[Vector6<f64>], t: &[f64]) -> Result<SampledRates> {
    rates_on_stencils(q, t, 3, 4)
}

/// (θ̇_k, θ̈_k) of angles sampled at increasing times `t` from stencils of `n1` and `n2`
/// points around each sample (shifted inside at the ends), with the weights of
/// [`derivative_weights`]: accurate to order n1 − 1 and n2 − 2. [`rates_on_times`] is
/// (3, 4); (5, 6) is fourth order in both, for identification, where the O(h²) error of
/// the second-order stencils would bias the inertia (at 100 Hz on a 0.5 Hz harmonic,
/// θ̈ is 8e-5 off relative, 1e-8 with (5, 6)).
pub fn rates_on_stencils(q: &[Vector6<f64>], t: &[f64], n1: usize, n2: usize) -> Result<SampledRates> {
    let n = q.len();
    if n < MIN_SAMPLES.max(n1).max(n2) || t.len() != n {
        return Err(Error::invalid(
            "rates",
            "central",
            format!(
                "differences need at least {} samples and one time each, the trajectory has {n}",
                MIN_SAMPLES.max(n1).max(n2)
            ),
        ));
    }
    if let Some(k) =
        (1..n).find(|&k| t[k].partial_cmp(&t[k - 1]) != Some(std::cmp::Ordering::Greater) || !t[k].is_finite())
    {
        return Err(Error::invalid(
            "t",
            format!("sample {k}"),
            format!("times must increase: t = {} s after {} s", t[k], t[k - 1]),
        ));
    }
    let stencil = |k: usize, len: usize, q: &[Vector6<f64>], order: usize| {
        let s = k.saturating_sub((len - 1) / 2).min(n - len);
        let w = derivative_weights(t[k], &t[s..s + len], order);
        w.iter().zip(&q[s..s + len]).fold(Vector6::zeros(), |acc, (w, q)| acc + *w * q)
    };
    let qd = (0..n).map(|k| stencil(k, n1, q, 1)).collect();
    let qdd = (0..n).map(|k| stencil(k, n2, q, 2)).collect();
    Ok((qd, qdd))
}

/// Whether `t` is sampled uniformly at `dt` within `tolerance`·dt (t_k = t_0 + k·dt).
pub fn is_uniform(t: &[f64], dt: f64, tolerance: f64) -> bool {
    let t0 = t.first().copied().unwrap_or(0.0);
    t.iter().enumerate().all(|(k, &tk)| (tk - (t0 + k as f64 * dt)).abs() <= tolerance * dt)
}

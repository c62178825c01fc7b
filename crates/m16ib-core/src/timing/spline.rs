//! The joint-space path through sampled joint angles: a natural cubic spline
//! q(s) of each joint in the path parameter s ∈ [0, 1], C² (q, q′ = dq/ds and
//! q″ continuous), q″ = 0 at both ends.
//!
//! The knots s_k are the normalised chord lengths: s_0 = 0, s_k − s_{k−1} ∝
//! |θ_k − θ_{k−1}| (the Euclidean distance in joint space), s_{n−1} = 1. So
//! the path speed |q′(s)| is about the same everywhere, whatever the timing of
//! the samples; two equal consecutive samples (a repeated point, zero path
//! speed) are refused. Cusps — the path turning back on itself — show as a
//! path speed near zero and are refused by [`JointSpline::new`] too.
//!
//! The same spline as SciPy's `CubicSpline(s, q, bc_type="natural")`
//! (the one toppra's `SplineInterpolator` builds with `bc_type="natural"`).

use nalgebra::Vector6;

use crate::math::error::{Error, Result};

/// Smallest path speed |q′(s)| (rad per unit s), relative to the path's mean,
/// below which the path counts as having a cusp.
pub const MIN_RELATIVE_PATH_SPEED: f64 = 1e-3;

/// A natural cubic spline of the six joint angles in s ∈ [0, 1].
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpline {
    /// Knots s_0 = 0 < s_1 < … < s_{n−1} = 1.
    pub s: Vec<f64>,
    /// q at the knots.
    pub q: Vec<Vector6<f64>>,
    /// q″ at the knots (zero at both ends).
    pub m: Vec<Vector6<f64>>,
}

impl JointSpline {
    /// The spline through `q` (at least 2 samples) at chord-length knots.
    /// Fails, naming the sample, for a repeated point or a cusp.
    pub fn new(q: &[Vector6<f64>]) -> Result<JointSpline> {
        let n = q.len();
        if n < 2 {
            return Err(Error::invalid("trajectory", format!("{n} samples"), "a path needs at least 2 samples"));
        }
        if let Some(k) = (0..n).find(|&k| !q[k].iter().all(|x| x.is_finite())) {
            return Err(Error::invalid("trajectory", format!("sample {k}"), "the joint angles must be finite"));
        }
        let mut s = vec![0.0; n];
        for k in 1..n {
            let d = (q[k] - q[k - 1]).norm();
            if d == 0.0 {
                return Err(Error::invalid(
                    "trajectory",
                    format!("samples {} and {k}", k - 1),
                    "are the same point: the path stands still there (zero path speed); remove the repeated sample",
                ));
            }
            s[k] = s[k - 1] + d;
        }
        let total = s[n - 1];
        for x in &mut s {
            *x /= total;
        }
        s[n - 1] = 1.0;
        let m = natural_second_derivatives(&s, q);
        let spline = JointSpline { s, q: q.to_vec(), m };
        // A cusp: the direction reverses between samples, the chord speed stays large but
        // q′ of the interpolant nearly vanishes in between; check the knots and midpoints.
        // |q′| averages the total chord length over s ∈ [0, 1].
        for k in 0..n - 1 {
            for f in [0.0, 0.5] {
                let x = spline.s[k] + f * (spline.s[k + 1] - spline.s[k]);
                let d1 = spline.d1_in(k, x);
                if d1.norm() < MIN_RELATIVE_PATH_SPEED * total {
                    return Err(Error::invalid(
                        "trajectory",
                        format!("near sample {k}"),
                        "the path turns back on itself (a cusp: the path speed vanishes); a time parameterisation needs a path that keeps moving",
                    ));
                }
            }
        }
        Ok(spline)
    }

    /// q(s), q′(s), q″(s) at `s` (clamped into [0, 1]).
    pub fn eval(&self, s: f64) -> (Vector6<f64>, Vector6<f64>, Vector6<f64>) {
        let n = self.s.len();
        let s = s.clamp(0.0, 1.0);
        // The interval [s_k, s_{k+1}] holding s: the last knot ≤ s (NaN gives the first).
        let k = self.s.partition_point(|&x| x <= s).saturating_sub(1).min(n - 2);
        self.eval_in(k, s)
    }

    /// [`JointSpline::eval`] for points visited in order: `k` is a guess of the
    /// interval of `s` (any index), walked from there to the one `eval` finds and
    /// left there for the next point. Points in increasing order, as a grid or a
    /// resampling visits them, cost a step or none instead of a binary search.
    pub fn eval_near(&self, s: f64, k: &mut usize) -> (Vector6<f64>, Vector6<f64>, Vector6<f64>) {
        let last = self.s.len() - 2;
        let s = s.clamp(0.0, 1.0);
        // NaN gives the first interval, as in `eval`.
        let mut i = if s.is_nan() { 0 } else { (*k).min(last) };
        while i < last && self.s[i + 1] <= s {
            i += 1;
        }
        while i > 0 && self.s[i] > s {
            i -= 1;
        }
        *k = i;
        self.eval_in(i, s)
    }

    /// q(s), q′(s), q″(s) by the cubic of interval k, [s_k, s_{k+1}].
    #[inline]
    fn eval_in(&self, k: usize, s: f64) -> (Vector6<f64>, Vector6<f64>, Vector6<f64>) {
        let w = self.weights(k, s);
        let (h, a, b) = w;
        let (q0, q1, m0, m1) = (&self.q[k], &self.q[k + 1], &self.m[k], &self.m[k + 1]);
        let q = q0 * a + q1 * b + (m0 * (a * a * a - a) + m1 * (b * b * b - b)) * (h * h / 6.0);
        let d2 = m0 * a + m1 * b;
        (q, self.d1_with(k, w), d2)
    }

    /// q′(s) alone, by the cubic of interval k.
    #[inline]
    fn d1_in(&self, k: usize, s: f64) -> Vector6<f64> {
        self.d1_with(k, self.weights(k, s))
    }

    /// q′ by the cubic of interval k from its [`JointSpline::weights`] at s.
    #[inline(always)]
    fn d1_with(&self, k: usize, (h, a, b): (f64, f64, f64)) -> Vector6<f64> {
        let (q0, q1, m0, m1) = (&self.q[k], &self.q[k + 1], &self.m[k], &self.m[k + 1]);
        (q1 - q0) * (1.0 / h) + (m1 * (3.0 * b * b - 1.0) - m0 * (3.0 * a * a - 1.0)) * (h / 6.0)
    }

    /// h = s_{k+1} − s_k and the weights a = (s_{k+1} − s)/h, b = (s − s_k)/h; divided, not
    /// multiplied by 1/h, so that b = 1 and a = 0 exactly at a knot and its q is met exactly.
    #[inline(always)]
    fn weights(&self, k: usize, s: f64) -> (f64, f64, f64) {
        let h = self.s[k + 1] - self.s[k];
        (h, (self.s[k + 1] - s) / h, (s - self.s[k]) / h)
    }
}

/// q″ at the knots of the natural cubic spline through (s_k, q_k): the
/// tridiagonal system h_{k−1} m_{k−1} + 2(h_{k−1} + h_k) m_k + h_k m_{k+1} =
/// 6 ((q_{k+1} − q_k)/h_k − (q_k − q_{k−1})/h_{k−1}), m_0 = m_{n−1} = 0, by
/// the Thomas algorithm (diagonally dominant: no pivoting needed).
fn natural_second_derivatives(s: &[f64], q: &[Vector6<f64>]) -> Vec<Vector6<f64>> {
    let n = s.len();
    let mut m = vec![Vector6::zeros(); n];
    if n < 3 {
        return m;
    }
    let h: Vec<f64> = (0..n - 1).map(|k| s[k + 1] - s[k]).collect();
    // Forward sweep over the unknowns m_1 … m_{n−2}.
    let mut c_prime = vec![0.0; n];
    let mut d_prime = vec![Vector6::zeros(); n];
    for k in 1..n - 1 {
        let (a, b, c) = (h[k - 1], 2.0 * (h[k - 1] + h[k]), h[k]);
        let d = ((q[k + 1] - q[k]) / h[k] - (q[k] - q[k - 1]) / h[k - 1]) * 6.0;
        let denom = b - a * c_prime[k - 1];
        c_prime[k] = c / denom;
        d_prime[k] = (d - d_prime[k - 1] * a) / denom;
    }
    for k in (1..n - 1).rev() {
        m[k] = d_prime[k] - m[k + 1] * c_prime[k];
    }
    m
}

#[cfg(test)]
mod tests {
    use super::JointSpline;
    use nalgebra::Vector6;

    /// The walk from a guess finds the interval the binary search finds, so that both
    /// give the same bits: from every guess, at the knots themselves, between them,
    /// outside [0, 1] and at NaN, and along increasing and decreasing sequences.
    #[test]
    fn eval_near_gives_the_bits_of_eval_from_any_guess() {
        // Uneven knots (chord lengths of growing steps).
        let q: Vec<Vector6<f64>> = (0..40)
            .map(|k| {
                let t = (k as f64).powf(1.7) * 0.01;
                Vector6::new(t, t.sin(), 0.3 * t * t, -t, t.cos(), 0.1 * t)
            })
            .collect();
        let spline = JointSpline::new(&q).unwrap();
        let n = spline.s.len();
        let mut probes: Vec<f64> = spline.s.clone();
        probes.extend(spline.s.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        probes.extend([-1.0, 0.0, 1.0, 2.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e-300]);
        let same = |a: Vector6<f64>, b: Vector6<f64>| a.iter().zip(b.iter()).all(|(x, y)| x.to_bits() == y.to_bits());
        for &s in &probes {
            let (q0, d0, dd0) = spline.eval(s);
            for guess in [0, 1, n / 2, n - 2, n - 1, n + 5] {
                let mut k = guess;
                let (q1, d1, dd1) = spline.eval_near(s, &mut k);
                assert!(same(q0, q1) && same(d0, d1) && same(dd0, dd1), "s = {s}, guess {guess}");
                assert!(k <= n - 2, "s = {s}: interval {k}");
            }
        }
        let mut sorted: Vec<f64> = (0..=997).map(|i| i as f64 / 997.0).collect();
        for _ in 0..2 {
            let mut k = 0;
            for &s in &sorted {
                let (a, b) = (spline.eval(s), spline.eval_near(s, &mut k));
                assert!(same(a.0, b.0) && same(a.1, b.1) && same(a.2, b.2), "s = {s} in sequence");
            }
            sorted.reverse();
        }
    }
}

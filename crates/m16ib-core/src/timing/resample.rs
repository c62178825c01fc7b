//! Unevenly timed samples (a recorded `JointState` stream) onto a uniform grid: each
//! joint's angle by the natural cubic spline through its samples in time (C², exact for
//! a linear motion, error O(h⁴) for a smooth one), any other per-sample values (a measured
//! torque) linearly. The grid runs from the first sample's time in steps of `dt` up to the
//! last sample's (included when it falls on the grid).

use nalgebra::Vector6;

use crate::math::consts::{MAX_POINTS, NJ};
use crate::math::error::{Error, Number, Result};
use crate::timing::trajectory::Trajectory;

/// The second derivatives at the knots of the natural cubic spline through (t_k, y_k).
fn natural_moments(t: &[f64], y: &[f64]) -> Vec<f64> {
    let n = t.len();
    let mut m = vec![0.0; n];
    if n < 3 {
        return m;
    }
    // Tridiagonal system for m_1 … m_{n−2} (m_0 = m_{n−1} = 0), by the Thomas algorithm.
    let (mut c, mut d) = (vec![0.0; n], vec![0.0; n]);
    for k in 1..n - 1 {
        let (h0, h1) = (t[k] - t[k - 1], t[k + 1] - t[k]);
        let rhs = 6.0 * ((y[k + 1] - y[k]) / h1 - (y[k] - y[k - 1]) / h0);
        let diag = 2.0 * (h0 + h1) - h0 * c[k - 1];
        c[k] = h1 / diag;
        d[k] = (rhs - h0 * d[k - 1]) / diag;
    }
    for k in (1..n - 1).rev() {
        m[k] = d[k] - c[k] * m[k + 1];
    }
    m
}

/// `traj`'s angles at t_0 + k·dt (the spline), with `extra` (one value per sample, or
/// empty) interpolated linearly. The result has t, dt and q; rates are left to be derived.
pub fn resample(traj: &Trajectory, extra: &[Vector6<f64>], dt: f64) -> Result<(Trajectory, Vec<Vector6<f64>>)> {
    let n = traj.len();
    if n < 2 || traj.q.len() != n {
        return Err(Error::invalid("resample", format!("{n} samples"), "needs at least 2 samples with angles"));
    }
    if let Some(k) = (1..n).find(|&k| traj.t[k].partial_cmp(&traj.t[k - 1]) != Some(std::cmp::Ordering::Greater)) {
        return Err(Error::invalid("resample", format!("sample {k}"), "the times must increase"));
    }
    let span = traj.t[n - 1] - traj.t[0];
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::invalid("resample", Number(dt), "must be a sample period > 0 s"));
    }
    let steps = (span / dt * (1.0 + 1e-12)).floor();
    if steps < 1.0 || steps >= MAX_POINTS as f64 {
        return Err(Error::invalid(
            "resample",
            Number(dt),
            format!("gives {steps} steps over the {} s of the samples: needs 1 … {MAX_POINTS}", Number(span)),
        ));
    }
    let steps = steps as usize;
    let moments: Vec<Vec<f64>> =
        (0..NJ).map(|i| natural_moments(&traj.t, &traj.q.iter().map(|q| q[i]).collect::<Vec<_>>())).collect();
    let mut out = Trajectory { dt, ..Default::default() };
    let mut resampled = Vec::new();
    let mut k = 0;
    for j in 0..=steps {
        let t = traj.t[0] + j as f64 * dt;
        while k + 2 < n && traj.t[k + 1] <= t {
            k += 1;
        }
        let (t0, t1) = (traj.t[k], traj.t[k + 1]);
        let h = t1 - t0;
        let (a, b) = ((t1 - t) / h, (t - t0) / h);
        let q = Vector6::from_fn(|i, _| {
            let (m0, m1) = (moments[i][k], moments[i][k + 1]);
            a * traj.q[k][i] + b * traj.q[k + 1][i] + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0
        });
        out.t.push(t);
        out.q.push(q);
        if extra.len() == n {
            resampled.push(extra[k] * a + extra[k + 1] * b);
        }
    }
    Ok((out, resampled))
}

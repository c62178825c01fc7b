//! Inverse dynamics, mass matrices and forward dynamics of many states in one
//! call: flat row-major N×6 slices (the layout of a C-contiguous numpy array),
//! split into contiguous chunks across the machine's cores with scoped
//! threads (no allocation, no thread pool kept alive; one splitting for all
//! three). Within a chunk, RNEA takes [`simd_lanes`] states at a time (eight
//! f64 lanes of AVX-512 where the processor has it, four of AVX2 otherwise,
//! picked at run time), transposed into structure-of-arrays form and run
//! through the recursion side by side in SIMD registers ([`Lanes`]); M(θ)
//! and θ̈ take one state at a time, with the robot's constants prepared once
//! per chunk. The results are bit for bit those of
//! [`Robot::rnea`], [`Robot::mass_matrix`] and [`Robot::forward_dynamics`].

use nalgebra::Vector6;

use crate::dynamics::rnea_fast::{fused, Lanes, Real};
use crate::math::consts::NJ;
use crate::math::error::{Error, Result};
use crate::model::robot::Robot;

/// Below this many states one thread does all the work (a thread costs tens of µs).
pub const PARALLEL_THRESHOLD: usize = 8192;

/// τ for every state: row k of `q`, `qd`, `qdd` (each N×6, row-major) gives row k of `tau`.
///
/// Fails, naming the argument, when a slice length is not 6·N for the N of `q`.
/// `threads` = 0 uses every available core.
///
/// ```
/// let robot = m16ib_core::Robot::m16ib(2.0);
/// let q = vec![0.1; 6 * 3];
/// let z = vec![0.0; 6 * 3];
/// let mut tau = vec![0.0; 6 * 3];
/// m16ib_core::dynamics::batch::rnea_batch(&robot, &q, &z, &z, &mut tau, 0).unwrap();
/// assert!((tau[6] - tau[0]).abs() < 1e-12);
/// ```
pub fn rnea_batch(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64], threads: usize) -> Result<()> {
    let n = states(q, &[("qd", qd.len(), NJ), ("qdd", qdd.len(), NJ), ("tau", tau.len(), NJ)])?;
    split(n, threads, tau, NJ, |k, tau| {
        let r = k.start * NJ..k.end * NJ;
        serial::<false>(robot, &q[r.clone()], &qd[r.clone()], &qdd[r], tau)
    });
    Ok(())
}

/// M(θ) for every state: row k of `q` (N×6, row-major) gives the 36 values of
/// row k of `m_out` (N×36), M's rows one after the other ([`Robot::mass_matrix`]).
///
/// Fails, naming the argument, when `q` does not hold 6·N values or `m_out` 36·N.
/// `threads` = 0 uses every available core. Bit for bit the single calls.
///
/// ```
/// let robot = m16ib_core::Robot::m16ib(2.0);
/// let q = vec![0.1; 6 * 2];
/// let mut m = vec![0.0; 36 * 2];
/// m16ib_core::dynamics::batch::mass_matrix_batch(&robot, &q, &mut m, 0).unwrap();
/// assert_eq!(m[36 + 6 * 1 + 2], m[36 + 6 * 2 + 1]); // state 1: M₂₃ = M₃₂
/// ```
pub fn mass_matrix_batch(robot: &Robot, q: &[f64], m_out: &mut [f64], threads: usize) -> Result<()> {
    let n = states(q, &[("m_out", m_out.len(), NJ * NJ)])?;
    split(n, threads, m_out, NJ * NJ, |k, m_out| {
        crate::dynamics::crba::mass_matrix_rows(robot, &q[k.start * NJ..k.end * NJ], m_out)
    });
    Ok(())
}

/// θ̈ for every state: rows k of `q`, `qd` and `tau` (each N×6, row-major)
/// give row k of `qdd_out` ([`Robot::forward_dynamics`]).
///
/// Fails, naming the argument, when a slice length is not 6·N for the N of `q`.
/// `threads` = 0 uses every available core. Bit for bit the single calls.
///
/// ```
/// let robot = m16ib_core::Robot::m16ib(2.0);
/// let (q, qd, tau) = (vec![0.1; 6 * 2], vec![0.0; 6 * 2], vec![0.0; 6 * 2]);
/// let mut qdd = vec![0.0; 6 * 2];
/// m16ib_core::dynamics::batch::forward_dynamics_batch(&robot, &q, &qd, &tau, &mut qdd, 0).unwrap();
/// assert!(qdd[1] > 0.0); // with no torque, joint 2 falls forward
/// ```
pub fn forward_dynamics_batch(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    qdd_out: &mut [f64],
    threads: usize,
) -> Result<()> {
    let n = states(q, &[("qd", qd.len(), NJ), ("tau", tau.len(), NJ), ("qdd_out", qdd_out.len(), NJ)])?;
    split(n, threads, qdd_out, NJ, |k, qdd_out| {
        let r = k.start * NJ..k.end * NJ;
        crate::dynamics::aba::forward_dynamics_rows(robot, &q[r.clone()], &qd[r.clone()], &tau[r], qdd_out)
    });
    Ok(())
}

/// Row k of a row-major N×6 slice.
#[inline(always)]
fn row(x: &[f64], k: usize) -> Vector6<f64> {
    Vector6::from_column_slice(&x[k * NJ..(k + 1) * NJ])
}

/// N, the number of states in `q`, after checking that `q` holds 6 values per
/// state and each other slice `(name, len, width)` `width` values per state.
fn states(q: &[f64], others: &[(&'static str, usize, usize)]) -> Result<usize> {
    if q.len() % NJ != 0 {
        return Err(Error::invalid("q", format!("{} values", q.len()), "must hold 6 values per state"));
    }
    let n = q.len() / NJ;
    for &(name, len, width) in others {
        if len != n * width {
            return Err(Error::invalid(
                name,
                format!("{} states", len as f64 / width as f64),
                format!("must have as many states as q ({n})"),
            ));
        }
    }
    Ok(n)
}

/// Runs `run(states, out)` over contiguous ranges of the `n` states, one per
/// thread (`threads` = 0: every core; one thread below [`PARALLEL_THRESHOLD`]
/// states), each with its rows of `out` (`width` values per state).
fn split<F>(n: usize, threads: usize, out: &mut [f64], width: usize, run: F)
where
    F: Fn(std::ops::Range<usize>, &mut [f64]) + Sync,
{
    let threads = if threads == 0 { std::thread::available_parallelism().map_or(1, |p| p.get()) } else { threads };
    if threads <= 1 || n < PARALLEL_THRESHOLD {
        run(0..n, out);
        return;
    }
    let per = n.div_ceil(threads);
    let run = &run;
    std::thread::scope(|s| {
        for (t, out) in out.chunks_mut(per * width).enumerate() {
            s.spawn(move || run(t * per..(t * per + per).min(n), out));
        }
    });
}

/// States per SIMD block on this processor: 8 (f64 lanes of AVX-512) where it
/// has AVX-512F, AVX2 and FMA; else 4 (AVX2, or two SSE2 registers).
pub fn simd_lanes() -> usize {
    #[cfg(target_arch = "x86_64")]
    if fused() && std::arch::is_x86_feature_detected!("avx512f") {
        return 8;
    }
    4
}

/// TOPP-RA's torque coefficients ([`crate::jobs::retime`]) at the path points given
/// as rows of the N×6 `q`, `d1` = q′ and `d2` = q″: rows 3k, 3k + 1, 3k + 2 of
/// `tau` (3N×6) are τ(q, 0, 0), τ(q, 0, q′) and τ(q, q′, q″) of point k. The
/// three recursions of a point share its sines and cosines, in SIMD blocks as
/// [`rnea_batch`]'s; the two at rest leave out the terms in ω, which vanish
/// there. The values of [`Robot::rnea`], up to the sign of a zero.
pub(crate) fn rnea_coefficients(robot: &Robot, q: &[f64], d1: &[f64], d2: &[f64], tau: &mut [f64]) {
    serial::<true>(robot, q, d1, d2, tau)
}

/// The states in order, whole SIMD blocks then one by one: τ(q, qd, qdd) per
/// row, or with `COEFF` the three rows of [`rnea_coefficients`] (qd = q′, qdd = q″).
fn serial<const COEFF: bool>(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
    let done = blocks::<COEFF>(robot, q, qd, qdd, tau);
    let rows = if COEFF { 3 } else { 1 };
    let a = robot.armature();
    if a != [0.0; NJ] {
        // The rotor inertias' share, added as Robot::rnea adds it: a·θ̈ of each row.
        let per_state = tau[..done * rows * NJ].chunks_exact_mut(rows * NJ);
        for (t, (x, y)) in per_state.zip(qd.chunks_exact(NJ).zip(qdd.chunks_exact(NJ))) {
            for j in 0..NJ {
                if COEFF {
                    t[NJ + j] += a[j] * x[j];
                    t[2 * NJ + j] += a[j] * y[j];
                } else {
                    t[j] += a[j] * y[j];
                }
            }
        }
    }
    let z = Vector6::zeros();
    for k in done..q.len() / NJ {
        let (qk, qd_k, qdd_k) = (row(q, k), row(qd, k), row(qdd, k));
        let out = &mut tau[k * rows * NJ..(k + 1) * rows * NJ];
        if COEFF {
            for (r, (v, w)) in [(z, z), (z, qd_k), (qd_k, qdd_k)].into_iter().enumerate() {
                out[r * NJ..(r + 1) * NJ].copy_from_slice(robot.rnea(&qk, &v, &w).as_slice());
            }
        } else {
            out.copy_from_slice(robot.rnea(&qk, &qd_k, &qdd_k).as_slice());
        }
    }
}

/// The states of whole SIMD blocks, [`simd_lanes`] at a time, with fused
/// multiply–adds exactly when [`Robot::rnea`] uses them ([`fused`]); returns
/// how many states it did.
fn blocks<const COEFF: bool>(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) -> usize {
    #[cfg(target_arch = "x86_64")]
    if fused() {
        return if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the processor has AVX-512F, AVX2 and FMA, checked just above.
            unsafe { blocks_avx512::<COEFF>(robot, q, qd, qdd, tau) }
        } else {
            // SAFETY: the processor has AVX2 and FMA (`fused`).
            unsafe { blocks_avx2::<COEFF>(robot, q, qd, qdd, tau) }
        };
    }
    blocks_simd::<4, false, COEFF>(robot, q, qd, qdd, tau)
}

/// # Safety
/// The processor must have AVX-512F, AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
unsafe fn blocks_avx512<const COEFF: bool>(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) -> usize {
    blocks_simd::<8, true, COEFF>(robot, q, qd, qdd, tau)
}

/// # Safety
/// The processor must have AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn blocks_avx2<const COEFF: bool>(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) -> usize {
    blocks_simd::<4, true, COEFF>(robot, q, qd, qdd, tau)
}

/// The first whole blocks of `N` states, a block at a time: transposed into
/// structure-of-arrays form, run through the recursion side by side, and back.
#[inline(always)]
fn blocks_simd<const N: usize, const F: bool, const COEFF: bool>(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) -> usize
where
    Lanes<N, F>: Real,
{
    // Joint j of the block's state l sits at x[l·6 + j].
    let soa =
        |x: &[f64]| -> [Lanes<N, F>; NJ] { std::array::from_fn(|j| Lanes(std::array::from_fn(|l| x[l * NJ + j]))) };
    let rows = if COEFF { 3 } else { 1 };
    let blocks = q.len() / (NJ * N);
    for ((out, x), (xd, xdd)) in tau
        .chunks_exact_mut(rows * NJ * N)
        .zip(q.chunks_exact(NJ * N))
        .zip(qd.chunks_exact(NJ * N).zip(qdd.chunks_exact(NJ * N)))
    {
        let (x, xd, xdd) = (soa(x), soa(xd), soa(xdd));
        // Row r of state l sits at out[(l·rows + r)·6 + j].
        let mut put = |r: usize, t: [Lanes<N, F>; NJ]| {
            for (j, tj) in t.iter().enumerate() {
                for l in 0..N {
                    out[(l * rows + r) * NJ + j] = tj.0[l];
                }
            }
        };
        if COEFF {
            let [c, ac, bc] = crate::dynamics::rnea_fast::rnea_coefficients_generic(&robot.bodies, &x, &xd, &xdd);
            put(0, c);
            put(1, ac);
            put(2, bc);
        } else {
            put(0, crate::dynamics::rnea_fast::rnea_generic(&robot.bodies, &x, &xd, &xdd));
        }
    }
    blocks * N
}

#[cfg(test)]
mod tests {
    use super::{rnea_batch, rnea_coefficients};
    use crate::math::consts::NJ;
    use crate::math::pose::Pose;
    use crate::model::inertia::Payload;
    use crate::model::robot::Robot;
    use nalgebra::{Rotation3, Translation3};

    /// TOPP-RA's three rows per point equal [`rnea_batch`] of their states (== treats
    /// ±0 alike), on whole SIMD blocks and the states after them, for the M-16iB's code
    /// and a general chain's, with rotor inertias; and the second row, at rest, is no
    /// copy of the full recursion: given θ̇ = q′ the full one differs.
    #[test]
    fn the_coefficient_rows_equal_the_batch_of_their_states() {
        let m16ib = Robot::m16ib(2.0).with_armature([1.0, 2.0, 0.5, 0.1, 0.1, 0.05]).unwrap();
        let placements: [Pose; NJ] = std::array::from_fn(|i| {
            let k = i as f64;
            Pose::from_parts(
                Translation3::new(0.1 + 0.05 * k, 0.03 * k - 0.05, 0.2 - 0.02 * k),
                Rotation3::from_euler_angles(0.5 - 0.2 * k, 0.3 * k - 0.6, 0.1 + 0.4 * k),
            )
        });
        let links = std::array::from_fn(|i| m16ib.members()[i]);
        let general = Robot::from_chain(
            Pose::identity(),
            placements,
            m16ib.limits(),
            links,
            Payload::point(3.0).unwrap(),
            m16ib.gravity(),
        )
        .unwrap();
        assert!(!general.rnea_is_specialised() && m16ib.rnea_is_specialised());
        for robot in [m16ib, general] {
            let n = 37; // four blocks of 8 and five states after them
            let x = |k: usize, scale: f64| ((k * 7919 % 1000) as f64 * 1e-3 - 0.5) * scale;
            let q: Vec<f64> = (0..NJ * n).map(|k| x(k, 4.0)).collect();
            let d1: Vec<f64> = (0..NJ * n).map(|k| x(k + 3, 10.0)).collect();
            let d2: Vec<f64> = (0..NJ * n).map(|k| x(k + 5, 20.0)).collect();
            let mut rows = vec![0.0; 3 * NJ * n];
            rnea_coefficients(&robot, &q, &d1, &d2, &mut rows);
            let zero = vec![0.0; NJ * n];
            for (r, (qd, qdd)) in [(&zero, &zero), (&zero, &d1), (&d1, &d2)].into_iter().enumerate() {
                let mut full = vec![0.0; NJ * n];
                rnea_batch(&robot, &q, qd, qdd, &mut full, 1).unwrap();
                for k in 0..n {
                    let (got, want) = (&rows[(3 * k + r) * NJ..(3 * k + r + 1) * NJ], &full[k * NJ..(k + 1) * NJ]);
                    assert_eq!(got, want, "point {k}, row {r}");
                }
            }
            // The second row, at rest, against the full recursion given θ̇ = q′: they differ.
            let mut moving = vec![0.0; NJ * n];
            rnea_batch(&robot, &q, &d1, &d1, &mut moving, 1).unwrap();
            assert!((0..NJ * n).any(|i| (rows[(3 * (i / NJ) + 1) * NJ + i % NJ] - moving[i]).abs() > 1e-3));
        }
    }
}

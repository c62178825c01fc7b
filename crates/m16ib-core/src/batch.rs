//! Inverse dynamics of many states in one call: flat row-major N×6 slices
//! (the layout of a C-contiguous numpy array), split into contiguous chunks
//! across the machine's cores with scoped threads (no allocation, no thread
//! pool kept alive).

use nalgebra::Vector6;

use crate::error::{Error, Result};
use crate::robot::{Robot, NJ};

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
/// m16ib_core::batch::rnea_batch(&robot, &q, &z, &z, &mut tau, 0).unwrap();
/// assert!((tau[6] - tau[0]).abs() < 1e-12);
/// ```
pub fn rnea_batch(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64], threads: usize) -> Result<()> {
    if q.len() % NJ != 0 {
        return Err(Error::invalid("q", format!("{} values", q.len()), "must hold 6 values per state"));
    }
    for (name, len) in [("qd", qd.len()), ("qdd", qdd.len()), ("tau", tau.len())] {
        if len != q.len() {
            return Err(Error::invalid(
                name,
                format!("{} states", len as f64 / NJ as f64),
                format!("must have as many states as q ({})", q.len() / NJ),
            ));
        }
    }
    let n = q.len() / NJ;
    let threads = if threads == 0 { std::thread::available_parallelism().map_or(1, |p| p.get()) } else { threads };
    if threads <= 1 || n < PARALLEL_THRESHOLD {
        serial(robot, q, qd, qdd, tau);
        return Ok(());
    }
    let chunk = n.div_ceil(threads) * NJ;
    std::thread::scope(|s| {
        for ((((q, qd), qdd), tau), _) in
            q.chunks(chunk).zip(qd.chunks(chunk)).zip(qdd.chunks(chunk)).zip(tau.chunks_mut(chunk)).zip(0..threads)
        {
            s.spawn(move || serial(robot, q, qd, qdd, tau));
        }
    });
    Ok(())
}

fn serial(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
    let row = |x: &[f64], k: usize| Vector6::from_column_slice(&x[k * NJ..(k + 1) * NJ]);
    for k in 0..q.len() / NJ {
        let t = robot.rnea(&row(q, k), &row(qd, k), &row(qdd, k));
        tau[k * NJ..(k + 1) * NJ].copy_from_slice(t.as_slice());
    }
}

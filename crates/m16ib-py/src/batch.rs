//! Running a per-state kernel over a batch of N states, in parallel (rayon)
//! for large N. The callers release the GIL around it.

use m16ib_core::Robot;
use nalgebra::Vector6;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::arrays::{fast6, new_array, same_shape, value_error, zeros, States};
use crate::robot::{bad_row_error, finite6, internal, PyRobot};

/// Batches with at least this many states are split across the rayon pool:
/// the core's threshold, one number for every batch call.
pub use m16ib_core::dynamics::batch::PARALLEL_THRESHOLD;
/// States per parallel task.
const CHUNK: usize = 1024;

/// The first state a kernel refused: its row and the argument (or output) at fault.
#[derive(Clone, Copy, Debug)]
pub struct BadRow {
    /// Row index k.
    pub row: usize,
    /// The input whose row is not finite (`q`, `qd`, `qdd`), or the output that overflowed.
    pub what: &'static str,
    /// True when the inputs are finite but the result is not (they are too large).
    pub overflow: bool,
}

impl BadRow {
    /// Row `row` of input `what` holds a NaN or an infinity.
    pub fn input(row: usize, what: &'static str) -> Self {
        BadRow { row, what, overflow: false }
    }

    /// Row `row` of output `what` overflowed.
    pub fn overflow(row: usize, what: &'static str) -> Self {
        BadRow { row, what, overflow: true }
    }
}

/// Calls `kernel(first_row, rows)` on consecutive chunks of up to 1024 rows of
/// `out` (rows of `width` values), across the rayon pool when there are at
/// least [`PARALLEL_THRESHOLD`] rows. Returns the error [`Stop::key`] puts
/// first: the lowest bad input row, else the lowest overflow. On one thread
/// the chunks after a bad input are left undone.
fn for_each_chunk<F>(width: usize, out: &mut [f64], kernel: F) -> Result<(), Stop>
where
    F: Fn(usize, &mut [f64]) -> Result<(), Stop> + Sync,
{
    let n = out.len() / width;
    let chunk = |c: usize, rows: &mut [f64]| kernel(c * CHUNK, rows).err();
    let first = if n >= PARALLEL_THRESHOLD {
        out.par_chunks_mut(width * CHUNK).enumerate().filter_map(|(c, rows)| chunk(c, rows)).min_by_key(|e| e.key())
    } else {
        // In order: the first bad input is the lowest; an overflow may still give way to
        // a bad input further on.
        let mut overflow = None;
        for (c, rows) in out.chunks_mut(width * CHUNK).enumerate() {
            match chunk(c, rows) {
                Some(e) if !e.key().0 => return Err(e),
                Some(e) if overflow.is_none() => overflow = Some(e),
                _ => {}
            }
        }
        overflow
    };
    first.map_or(Ok(()), Err)
}

/// Runs `kernel(input rows, output rows)` over the N states of `inputs`
/// (row-major (N, 6) slices, named) into `out` (`width` values per state),
/// chunk by chunk of 1024 states, across the rayon pool from
/// [`PARALLEL_THRESHOLD`] states. Each chunk's input rows are checked for NaN
/// and infinity before the kernel sees them, and its results after (an
/// overflow of `out_name`), while they are in cache. Returns, as
/// [`for_each_chunk`] orders them, the lowest bad input row (named after the
/// first input at fault on it), else the lowest overflow, or the kernel's error.
pub fn checked_chunks<const K: usize>(
    inputs: &[(&'static str, &[f64]); K],
    width: usize,
    out: &mut [f64],
    out_name: &'static str,
    kernel: impl Fn([&[f64]; K], &mut [f64]) -> Result<(), Stop> + Sync,
) -> Result<(), Stop> {
    for_each_chunk(width, out, |first, rows| {
        let n = rows.len() / width;
        let ins: [&[f64]; K] = std::array::from_fn(|i| &inputs[i].1[6 * first..6 * (first + n)]);
        // `min_by_key` keeps the first of equal rows: the first input at fault.
        let bad = (0..K).filter_map(|i| first_non_finite(ins[i], 6).map(|k| (k, i))).min_by_key(|&(k, _)| k);
        if let Some((k, i)) = bad {
            return Err(Stop::Row(BadRow::input(first + k, inputs[i].0)));
        }
        kernel(ins, rows)?;
        match first_non_finite(rows, width) {
            Some(k) => Err(Stop::Row(BadRow::overflow(first + k, out_name))),
            None => Ok(()),
        }
    })
}

/// Why a batch stopped.
#[derive(Debug)]
pub enum Stop {
    /// A row of an input, or of the result, is not finite.
    Row(BadRow),
    /// The core refused the slices (their lengths are checked before: an internal error).
    Core(m16ib_core::Error),
}

impl Stop {
    /// Which of two refused rows a batch reports: (the row overflowed, the row),
    /// the least first; a bad input comes before any overflow, which is only a
    /// fault of finite inputs.
    fn key(&self) -> (bool, usize) {
        match self {
            Stop::Row(e) => (e.overflow, e.row),
            Stop::Core(_) => (false, 0),
        }
    }
}

/// The first row (of `width` values) of `x` that holds a NaN or an infinity.
/// The whole slice is tested first without a branch per value (it vectorises).
#[inline]
pub fn first_non_finite(x: &[f64], width: usize) -> Option<usize> {
    const EXP: u64 = 0x7ff0_0000_0000_0000; // all exponent bits set: an infinity or a NaN
    if x.iter().fold(false, |bad, v| bad | (v.to_bits() & EXP == EXP)) {
        x.chunks_exact(width).position(|r| !r.iter().all(|v| v.is_finite()))
    } else {
        None
    }
}

/// Row k of a row-major (N, 6) slice, as a joint vector.
#[inline]
pub fn row(x: &[f64], k: usize) -> Vector6<f64> {
    Vector6::from_column_slice(&x[6 * k..6 * k + 6])
}

/// A core batch function on the row-major rows of K inputs, into the output rows
/// (one thread: [`PyRobot::map_states`] splits the work).
type Batch<const K: usize> = fn(&Robot, [&[f64]; K], &mut [f64]) -> m16ib_core::Result<()>;

impl PyRobot {
    /// Runs a function of K joint arrays of one shape, (6,) or (N, 6), named
    /// `args[i].0`: `single` on one state; on a batch (the GIL released,
    /// [`checked_chunks`]) `batch` on each chunk's rows, or `single` row by
    /// row when there is none. Each state's result has `out_shape` (W values),
    /// with N in front for a batch. Every input row is checked for NaN and
    /// infinity (the lowest bad row, named after its argument), and every
    /// result for finiteness (a `ValueError` naming `out_name`).
    pub(crate) fn map_states<'py, const K: usize, const W: usize>(
        &self,
        py: Python<'py>,
        args: [(&'static str, &Bound<'py, PyAny>); K],
        out_name: &'static str,
        out_shape: &[usize],
        single: impl Fn(&Robot, &[Vector6<f64>; K]) -> [f64; W] + Sync,
        batch: Option<Batch<K>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let robot = &self.robot;
        let one = |v: [Vector6<f64>; K]| -> PyResult<Bound<'py, PyAny>> {
            let mut x = [Vector6::zeros(); K];
            for (i, (name, _)) in args.iter().enumerate() {
                x[i] = finite6(name, v[i])?;
            }
            let r = single(robot, &x);
            if !r.iter().all(|x| x.is_finite()) {
                let why =
                    if K == 1 { format!("{} is too large", args[0].0) } else { "the inputs are too large".into() };
                return Err(value_error(out_name, format!("the result is not finite: {why}")));
            }
            Ok(match out_shape {
                [_] => PyArray1::from_slice(py, &r).into_any(),
                _ => new_array(py, out_shape, r.to_vec())?.into_any(),
            })
        };
        let fast: [Option<Vector6<f64>>; K] = std::array::from_fn(|i| fast6(args[i].1));
        if fast.iter().all(Option::is_some) {
            return one(fast.map(|v| v.unwrap_or_default()));
        }
        let mut states = Vec::with_capacity(K);
        for (name, obj) in args {
            let s = States::new(obj, name)?;
            if let Some(first) = states.first() {
                same_shape(args[0].0, first, name, &s)?;
            }
            states.push(s);
        }
        let Some(n) = states[0].batch else {
            return one(std::array::from_fn(|i| states[i].single()));
        };
        let mut rows: [&[f64]; K] = [&[]; K];
        for (i, s) in states.iter().enumerate() {
            rows[i] = s.rows()?;
        }
        let named: [(&'static str, &[f64]); K] = std::array::from_fn(|i| (args[i].0, rows[i]));
        let shape: Vec<usize> = std::iter::once(n).chain(out_shape.iter().copied()).collect();
        let out = zeros(py, &shape)?;
        // SAFETY: `out` is new and no other reference to its data exists.
        let o = unsafe { out.as_slice_mut() }.map_err(internal)?;
        py.detach(|| {
            checked_chunks(&named, W, o, out_name, |ins, rows| match batch {
                Some(f) => f(robot, ins, rows).map_err(Stop::Core),
                None => {
                    for (k, r) in rows.chunks_exact_mut(W).enumerate() {
                        r.copy_from_slice(&single(robot, &std::array::from_fn(|i| row(ins[i], k))));
                    }
                    Ok(())
                }
            })
        })
        .map_err(|e| match e {
            Stop::Row(e) => bad_row_error(e, &named),
            Stop::Core(e) => internal(e),
        })?;
        Ok(out.into_any())
    }
}

//! `m16ib.sweep`: the core's [`sweep`] (the lift's envelope over mass × height × time) with
//! the GIL released, its table as columns; and `sweep_grid`, the grid's axes as the sweep reads
//! them (for `m16ib.distributed`).

use m16ib_core::jobs::sweep::{self as core, Axis, Cell, SweepSpec, Times};
use m16ib_core::{model::presets, Error, Payload, Robot};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

use crate::arrays::value_error;
use crate::core_error;
use crate::drives::PyDrives;
use crate::options::{lift_spec, real};
use crate::robot::PyRobot;

/// A grid axis: a SPEC string (`"a,b,c"`, `"start:stop:step"`), one number, or a sequence of
/// numbers (each finite).
fn axis(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Axis> {
    if let Ok(s) = obj.cast::<PyString>() {
        return Axis::parse(name, &s.to_string()).map_err(core_error);
    }
    if let Ok(x) = real(obj, name) {
        return Ok(Axis(vec![x]));
    }
    let values: Vec<f64> = obj.extract().map_err(|_| {
        value_error(name, "expected a SPEC string ('a,b,c' or 'start:stop:step'), a number or a sequence of numbers")
    })?;
    if let Some(x) = values.iter().find(|x| !x.is_finite()) {
        return Err(value_error(name, format!("{x} is not a finite number")));
    }
    Ok(Axis(values))
}

/// The time axis: `"min"` or an [`axis`].
fn times(obj: &Bound<'_, PyAny>) -> PyResult<Times> {
    if obj.extract::<String>().is_ok_and(|s| s.trim() == "min") {
        return Ok(Times::Min);
    }
    axis(obj, "time").map(Times::Fixed)
}

/// The grid's axes: mass and height arrays, and the time array or the string "min".
type Grid<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyAny>);

/// The axes of a sweep's grid as `sweep` reads them: `(mass, height, time)`, each a float
/// array, `time` the string `"min"` for the shortest duration.
#[pyfunction]
pub fn sweep_grid<'py>(
    py: Python<'py>,
    mass: &Bound<'py, PyAny>,
    height: &Bound<'py, PyAny>,
    time: &Bound<'py, PyAny>,
) -> PyResult<Grid<'py>> {
    let (m, h) = (axis(mass, "mass")?, axis(height, "height")?);
    let t = match times(time)? {
        Times::Fixed(a) => PyArray1::from_vec(py, a.0).into_any(),
        Times::Min => PyString::new(py, "min").into_any(),
    };
    Ok((PyArray1::from_vec(py, m.0), PyArray1::from_vec(py, h.0), t))
}

/// The lift's envelope: `lift` at every point of the grid mass × height × time (time fastest,
/// then height, then mass), judged against the limits as `m16ib sweep` does, on `jobs` threads
/// with the GIL released. Each row is what `lift` gives for that point alone; a point the arm
/// cannot reach is a row with feasible False and the reason.
///
/// Args:
///     mass, height: payload masses (kg) and heights (m): a SPEC string ("1,2,5" or the range
///         "start:stop:step", stop included when it falls on the grid), a number, or a sequence.
///     time: durations (s) as mass, or "min": the shortest duration at each mass and height
///         (as lift(time="min"); the sample count 10 s / dt).
///     dt, start, direction, orientation, q0, rates, robot, drives: as for `lift`.
///     limits: None (the robot's ranges and speeds), a dict of the limits file's keys, or a
///         path to a limits file.
///     dwell: with drives, seconds holding the final pose (the motors' RMS over the cycle).
///     jobs: threads (None: every core).
///     rows: (start, stop): only the grid points start … stop − 1 (a chunk of the grid).
///     **options: the IK options of `Robot.ik`.
///
/// Returns:
///     A dict of the CSV's columns (float arrays; `feasible` bool; `binding` and `reason`
///     lists of str), in grid order.
///
/// Raises:
///     ValueError: a bad argument (named). KeyboardInterrupt: Ctrl-C (nothing is returned).
#[pyfunction]
#[pyo3(signature = (mass, height, time, *, dt = None, start = None, direction = None, orientation = None, q0 = None, rates = None, robot = None, drives = None, limits = None, dwell = 0.0, jobs = None, rows = None, **options))]
#[allow(clippy::too_many_arguments, reason = "the Python keyword arguments of sweep, one per option")]
pub fn sweep<'py>(
    py: Python<'py>,
    mass: &Bound<'py, PyAny>,
    height: &Bound<'py, PyAny>,
    time: &Bound<'py, PyAny>,
    dt: Option<&Bound<'py, PyAny>>,
    start: Option<&Bound<'py, PyAny>>,
    direction: Option<&Bound<'py, PyAny>>,
    orientation: Option<&Bound<'py, PyAny>>,
    q0: Option<&Bound<'py, PyAny>>,
    rates: Option<&Bound<'py, PyAny>>,
    robot: Option<PyRef<'py, PyRobot>>,
    drives: Option<PyRef<'py, PyDrives>>,
    limits: Option<&Bound<'py, PyAny>>,
    dwell: f64,
    jobs: Option<usize>,
    rows: Option<(usize, usize)>,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let lift = lift_spec(dt, start, direction, orientation, q0, rates, options, "sweep")?;
    let mass = axis(mass, "mass")?;
    // One robot per mass, as `lift(mass=…, robot=…)` builds it.
    let robots = mass
        .0
        .iter()
        .map(|&m| match &robot {
            None => Payload::point(m).map(presets::default_preset().robot),
            Some(r) => r.robot.with_point_mass(m),
        })
        .collect::<Result<Vec<Robot>, Error>>()
        .map_err(core_error)?;
    let limits = match robots.first() {
        Some(r) => crate::options::limits_arg(py, r, limits)?,
        None => return Err(value_error("mass", "needs at least one value")),
    };
    if jobs == Some(0) {
        return Err(value_error("jobs", "must be ≥ 1 (None: every core)"));
    }
    let spec = SweepSpec {
        mass,
        height: axis(height, "height")?,
        time: times(time)?,
        lift,
        limits,
        drives: drives.map(|d| d.drives),
        dwell,
        threads: jobs.unwrap_or(0),
    };
    let range = rows.map_or(0..spec.points(), |(a, b)| a..b);
    // Ctrl-C: Python's handlers run when asked between points (on the main thread).
    let mut signal: Option<PyErr> = None;
    let result = py.detach(|| {
        core::sweep(&robots, &spec, range, &mut |_| match Python::attach(|py| py.check_signals()) {
            Ok(()) => false,
            Err(e) => {
                signal = Some(e);
                true
            }
        })
    });
    if let Some(e) = signal {
        return Err(e);
    }
    let table = result.map_err(core_error)?;
    let columns = core::Columns::of(&spec);
    let names = core::header(columns);
    let cells: Vec<Vec<Cell>> = table.iter().map(|r| r.cells(columns)).collect();
    let out = PyDict::new(py);
    for (c, name) in names.iter().enumerate() {
        let column = cells.iter().map(|row| &row[c]);
        match name.as_str() {
            "feasible" => {
                let v: Vec<bool> = column.map(|x| matches!(x, Cell::Bool(true))).collect();
                out.set_item(name, PyArray1::from_vec(py, v))?;
            }
            "binding" | "reason" => {
                let v: Vec<&str> = column.map(|x| if let Cell::Text(t) = x { t.as_str() } else { "" }).collect();
                out.set_item(name, PyList::new(py, v)?)?;
            }
            _ => {
                let v: Vec<f64> = column.map(|x| if let Cell::Num(v) = x { *v } else { f64::NAN }).collect();
                out.set_item(name, PyArray1::from_vec(py, v))?;
            }
        }
    }
    Ok(out)
}

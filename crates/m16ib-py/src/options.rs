//! Keyword arguments to core settings: [`IkOptions`], [`TaskSelection`],
//! [`RateMethod`], [`SampleRates`], [`Limits`]. Every bad value is a `ValueError` naming the argument; an
//! unknown keyword is a `TypeError`, as Python's own.

use m16ib_core::jobs::dynamics::SampleRates;
use m16ib_core::jobs::lift::LiftSpec;
use m16ib_core::jobs::limits::{parse_limits, read_limits, Limits};
use m16ib_core::kinematics::ik::{IkOptions, TaskSelection};
use m16ib_core::kinematics::rates::RateMethod;
use m16ib_core::math::choice::Choice;
use m16ib_core::timing::path::LinePath;
use m16ib_core::Robot;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyString};

use crate::arrays::{matrix3, value_error, vector3, vector6};
use crate::core_error;

/// The IK keyword arguments, in the order of [`IkOptions`]'s fields.
pub const IK_OPTIONS: [&str; 7] = [
    "orientation_task",
    "position_task",
    "step",
    "null_space_gain",
    "max_iterations",
    "position_tolerance",
    "orientation_tolerance",
];

/// A real number (Python float or int, numpy scalar, anything with `__float__`).
pub fn real(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    if obj.is_instance_of::<PyString>() {
        return Err(value_error(name, format!("expected a real number, got the string {obj:?}")));
    }
    obj.extract::<f64>().map_err(|_| {
        let ty = obj.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into());
        value_error(name, format!("expected a real number, got an object of type {ty}"))
    })
}

/// A whole number ≥ 1.
pub fn count(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<usize> {
    let bad = || value_error(name, format!("expected a whole number ≥ 1, got {obj}"));
    if obj.is_instance_of::<PyBool>() {
        return Err(bad());
    }
    let n: i64 = obj.extract().map_err(|_| bad())?;
    usize::try_from(n).ok().filter(|&n| n >= 1).ok_or_else(bad)
}

/// A task selection: `"none"`, `"along-tool-axis"`, `"normal-to-tool-axis"`,
/// `"full"`, or the report's numbers 0 … 3.
pub fn task(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<TaskSelection> {
    if obj.is_instance_of::<PyString>() || obj.is_instance_of::<PyBool>() {
        return choice(obj, name).map_err(|_| bad_task(obj, name));
    }
    match obj.extract::<i64>().map_err(|_| bad_task(obj, name))? {
        0 => Ok(TaskSelection::None),
        1 => Ok(TaskSelection::AlongToolAxis),
        2 => Ok(TaskSelection::NormalToToolAxis),
        3 => Ok(TaskSelection::Full),
        _ => Err(bad_task(obj, name)),
    }
}

fn bad_task(obj: &Bound<'_, PyAny>, name: &str) -> PyErr {
    let got = obj.repr().map(|r| r.to_string()).unwrap_or_default();
    value_error(name, format!("expected {} or 0, 1, 2, 3, got {got}", TaskSelection::names()))
}

/// A setting the core names ([`Choice`]): its name as a string, underscores allowed
/// for hyphens (`"finite_difference"`); else a `ValueError` naming `name` and listing the values.
pub fn choice<T: Choice>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<T> {
    let s = if obj.is_instance_of::<PyString>() { obj.extract::<String>().unwrap_or_default() } else { String::new() };
    T::from_name(&s.replace('_', "-")).ok_or_else(|| {
        let got = obj.repr().map(|r| r.to_string()).unwrap_or_default();
        value_error(name, format!("expected {}, got {got}", T::names()))
    })
}

/// `lift`'s rates: `"exact"`, `"finite-difference"` or `"finite-difference-filtered"`.
pub fn rate_method(obj: &Bound<'_, PyAny>) -> PyResult<RateMethod> {
    choice(obj, "rates")
}

/// `dynamics`' rates, as the CLI's `m16ib dynamics --rates`: `"central"`,
/// `"backward"`, `"backward-filtered"` or `"file"`.
pub fn sample_rates(obj: &Bound<'_, PyAny>) -> PyResult<SampleRates> {
    choice(obj, "rates")
}

/// [`IkOptions`] from the IK keyword arguments in `kwargs` (defaults for the
/// others), validated. `function` names the caller in the `TypeError` for an
/// unknown keyword; `allowed` lists the caller's other keywords, which are skipped.
pub fn ik_options(kwargs: Option<&Bound<'_, PyDict>>, function: &str, allowed: &[&str]) -> PyResult<IkOptions> {
    let mut o = IkOptions::default();
    let Some(kwargs) = kwargs else {
        return Ok(o);
    };
    for (key, value) in kwargs.iter() {
        let key: String = key.extract()?;
        match key.as_str() {
            "orientation_task" => o.orientation = task(&value, &key)?,
            "position_task" => o.position = task(&value, &key)?,
            "step" => o.step = real(&value, &key)?,
            "null_space_gain" => o.null_space_gain = real(&value, &key)?,
            "max_iterations" => o.max_iterations = count(&value, &key)?,
            "position_tolerance" => o.position_tolerance = real(&value, &key)?,
            "orientation_tolerance" => o.orientation_tolerance = real(&value, &key)?,
            k if allowed.contains(&k) => {}
            k => {
                return Err(PyTypeError::new_err(format!(
                    "{function}() got an unexpected keyword argument '{k}' (the IK options are {})",
                    IK_OPTIONS.join(", ")
                )))
            }
        }
    }
    o.validate().map_err(core_error)?;
    Ok(o)
}

/// The task keyword arguments of `lift` and `sweep` (dt, start, direction, orientation, q0,
/// rates and the IK options) over [`LiftSpec::default`]; `function` names the caller in the
/// `TypeError` for an unknown keyword.
#[allow(clippy::too_many_arguments, reason = "the Python keyword arguments, one per option")]
pub fn lift_spec(
    dt: Option<&Bound<'_, PyAny>>,
    start: Option<&Bound<'_, PyAny>>,
    direction: Option<&Bound<'_, PyAny>>,
    orientation: Option<&Bound<'_, PyAny>>,
    q0: Option<&Bound<'_, PyAny>>,
    rates: Option<&Bound<'_, PyAny>>,
    options: Option<&Bound<'_, PyDict>>,
    function: &str,
) -> PyResult<LiftSpec> {
    let mut spec = LiftSpec::default();
    if let Some(d) = dt {
        spec.path.dt = real(d, "dt")?;
    }
    if let Some(s) = start {
        spec.path.start = vector3(s, "start")?;
    }
    if let Some(d) = direction {
        // Normalised, as the CLI's --direction.
        let d = vector3(d, "direction")?;
        spec.path.direction = LinePath::unit_direction(d.into()).map_err(core_error)?;
    }
    if let Some(o) = orientation {
        spec.path.orientation = matrix3(o, "orientation")?;
    }
    if let Some(q) = q0 {
        spec.q0 = vector6(q, "q0")?;
    }
    if let Some(r) = rates {
        spec.rates = rate_method(r)?;
    }
    spec.ik = ik_options(options, function, &[])?;
    Ok(spec)
}

/// `limits=`: None (the robot's ranges and speeds), a path to a limits file,
/// or a dict with the limits file's keys (docs/dynamics.md).
pub fn limits_arg(py: Python<'_>, robot: &Robot, obj: Option<&Bound<'_, PyAny>>) -> PyResult<Limits> {
    let defaults = Limits::from_robot(robot);
    let Some(obj) = obj else {
        return Ok(defaults);
    };
    if obj.is_instance_of::<PyDict>() {
        let text: String = PyModule::import(py, "json")?
            .call_method1("dumps", (obj,))
            .map_err(|e| value_error("limits", format!("cannot be written as JSON ({e})")))?
            .extract()?;
        return parse_limits(&text, defaults).map_err(|e| value_error("limits", e));
    }
    let path: std::path::PathBuf = obj.extract().map_err(|_| {
        value_error("limits", "expected None, a dict of the limits file's keys, or a path to a limits file")
    })?;
    py.detach(|| read_limits(&path, defaults)).map_err(core_error)
}

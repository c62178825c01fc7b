//! Reading numpy inputs and making numpy outputs.
//!
//! Every input goes through [`f64_array`]: a float64 ndarray is borrowed as it
//! is (no copy); anything else (lists, tuples, integer or float32 arrays) is
//! converted with `numpy.asarray` and must have a real numeric dtype. Every
//! failure is a `ValueError` whose message starts with the argument's name.

use nalgebra::{Matrix3, Matrix4, Vector3, Vector6};
use numpy::ndarray::{ArrayViewD, IxDyn};
use numpy::npyffi::{
    array::{PyArray_Check, PyArray_CheckExact},
    flags::NPY_ARRAY_ALIGNED,
    objects::PyArrayObject,
};
use numpy::PyArrayDescr;
use numpy::{
    PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;

/// A `ValueError` whose message starts with the argument's name.
pub fn value_error(name: &str, msg: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("{name}: {msg}"))
}

/// `(6,)`, `(N, 6)`, … as Python prints a shape.
pub fn shape_str(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

/// `obj` as a read-only float64 array: borrowed when it already is one, else
/// converted by `numpy.asarray` (dtype kinds f, i, u only: no bool, complex,
/// string or object arrays).
pub fn f64_array<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    refuse_masked(obj, name)?;
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        // Unaligned float64 data (np.frombuffer at an odd offset) takes the
        // converting path below, whose `astype` copy is aligned.
        if a.is_aligned() {
            return a.try_readonly().map_err(|e| value_error(name, e));
        }
    }
    let py = obj.py();
    let cannot = |e: PyErr| value_error(name, format!("cannot convert to a float64 array ({e})"));
    let a = PyModule::import(py, "numpy")?.call_method1("asarray", (obj,)).map_err(cannot)?;
    let a = a.cast_into::<PyUntypedArray>().map_err(|e| cannot(e.into()))?;
    let dtype = a.dtype();
    if !matches!(dtype.kind(), b'f' | b'i' | b'u') {
        return Err(value_error(name, format!("cannot convert an array of dtype {dtype} to float64")));
    }
    let a = a
        .call_method1("astype", ("float64",))
        .map_err(cannot)?
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|e| cannot(e.into()))?;
    a.try_readonly().map_err(|e| value_error(name, e))
}

/// A `ValueError` for a masked array (`numpy.ma`): numpy's own functions read
/// the values under its mask as numbers, which would give results for data
/// the caller marked as missing. Only subclasses of ndarray are looked at.
fn refuse_masked(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<()> {
    let py = obj.py();
    // SAFETY: a type check of a live object with the GIL held.
    let subclass = unsafe { PyArray_Check(py, obj.as_ptr()) != 0 && PyArray_CheckExact(py, obj.as_ptr()) == 0 };
    if subclass {
        let masked = PyModule::import(py, "numpy.ma")?.getattr("MaskedArray")?;
        if obj.is_instance(&masked)? {
            return Err(value_error(
                name,
                "a masked array (numpy.ma) is not accepted: its masked values would be read as numbers; \
                 pass arr.filled(value) or the rows you mean",
            ));
        }
    }
    Ok(())
}

/// `[a, b, …]` for a message.
fn list_str<'a>(x: impl Iterator<Item = &'a f64>) -> String {
    let items: Vec<String> = x.map(|v| format!("{v}")).collect();
    format!("[{}]", items.join(", "))
}

/// Checks that every value is finite.
pub fn check_finite(name: &str, view: &ArrayViewD<'_, f64>) -> PyResult<()> {
    if view.iter().all(|x| x.is_finite()) {
        return Ok(());
    }
    let msg = if view.len() <= 16 {
        format!("every value must be finite (no NaN or infinity), got {}", list_str(view.iter()))
    } else {
        let k = view.iter().position(|x| !x.is_finite()).unwrap_or(0);
        format!("every value must be finite (no NaN or infinity); flat element {k} is not")
    };
    Err(value_error(name, msg))
}

/// An array of exactly `shape`, copied into row-major order (NaN and infinities kept).
pub fn shaped(obj: &Bound<'_, PyAny>, name: &str, shape: &[usize]) -> PyResult<Vec<f64>> {
    let a = f64_array(obj, name)?;
    let view = a.as_array();
    if view.shape() != shape {
        return Err(value_error(name, format!("expected shape {}, got {}", shape_str(shape), shape_str(view.shape()))));
    }
    Ok(view.iter().copied().collect())
}

/// A finite array of exactly `shape`, copied into row-major order.
pub fn fixed(obj: &Bound<'_, PyAny>, name: &str, shape: &[usize]) -> PyResult<Vec<f64>> {
    let v = shaped(obj, name, shape)?;
    let view = numpy::ndarray::ArrayView1::from(&v[..]).into_dyn();
    check_finite(name, &view)?;
    Ok(v)
}

/// A finite (N, 6) array (N ≥ 1) as N joint vectors.
pub fn rows_n6(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<Vector6<f64>>> {
    let a = f64_array(obj, name)?;
    let view = a.as_array();
    if !matches!(view.shape(), [n, 6] if *n >= 1) {
        return Err(value_error(name, format!("expected shape (N, 6) with N ≥ 1, got {}", shape_str(view.shape()))));
    }
    check_finite(name, &view)?;
    let flat: Vec<f64> = view.iter().copied().collect();
    Ok(flat.chunks_exact(6).map(Vector6::from_row_slice).collect())
}

/// A finite (6,) array.
pub fn vector6(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector6<f64>> {
    Ok(Vector6::from_row_slice(&fixed(obj, name, &[6])?))
}

/// A finite (3,) array.
pub fn vector3(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector3<f64>> {
    Ok(Vector3::from_row_slice(&fixed(obj, name, &[3])?))
}

/// A finite (3, 3) array.
pub fn matrix3(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Matrix3<f64>> {
    Ok(Matrix3::from_row_slice(&fixed(obj, name, &[3, 3])?))
}

/// A finite (4, 4) array.
pub fn matrix4(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Matrix4<f64>> {
    Ok(Matrix4::from_row_slice(&fixed(obj, name, &[4, 4])?))
}

/// A batch of joint vectors: shape (6,) (one state, `batch = None`) or (N, 6).
pub struct States<'py> {
    array: PyReadonlyArrayDyn<'py, f64>,
    /// N for an (N, 6) input.
    pub batch: Option<usize>,
}

impl<'py> States<'py> {
    /// Reads `obj`, checking its shape (finiteness is checked per state by the kernels).
    pub fn new(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Self> {
        let array = f64_array(obj, name)?;
        let batch = match array.shape() {
            [6] => None,
            [n, 6] => Some(*n),
            s => return Err(value_error(name, format!("expected shape (6,) or (N, 6), got {}", shape_str(s)))),
        };
        // The kernels read rows in place: make other layouts C-contiguous (a
        // numpy copy, so that a copy too large to allocate is a MemoryError).
        let array = if array.is_c_contiguous() {
            array
        } else {
            let np = PyModule::import(obj.py(), "numpy")?;
            np.call_method1("ascontiguousarray", (array.as_any(),))?
                .cast_into::<PyArrayDyn<f64>>()
                .map_err(PyErr::from)?
                .try_readonly()
                .map_err(|e| value_error(name, e))?
        };
        Ok(States { array, batch })
    }

    /// The shape, for messages.
    pub fn shape(&self) -> &[usize] {
        self.array.shape()
    }

    /// The values in row-major order.
    pub fn rows(&self) -> PyResult<&[f64]> {
        self.array.as_slice().map_err(|e| PyRuntimeError::new_err(format!("m16ib internal error: {e}")))
    }

    /// The single state of a (6,) input, any strides.
    pub fn single(&self) -> Vector6<f64> {
        Vector6::from_iterator(self.array.as_array().iter().copied())
    }
}

/// Requires `other` to have the shape of `first` (named `first_name`).
pub fn same_shape(first_name: &str, first: &States<'_>, name: &str, other: &States<'_>) -> PyResult<()> {
    if first.shape() != other.shape() {
        return Err(value_error(
            name,
            format!("shape {} does not match {first_name}'s {}", shape_str(other.shape()), shape_str(first.shape())),
        ));
    }
    Ok(())
}

/// A new C-contiguous float64 array of zeros; a `MemoryError` when it cannot be allocated.
pub fn zeros<'py>(py: Python<'py>, shape: &[usize]) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if shape.iter().product::<usize>() <= 4096 {
        return Ok(PyArrayDyn::<f64>::zeros(py, IxDyn(shape), false));
    }
    // rust-numpy's `zeros` cannot report a failed allocation: let numpy raise it.
    let shape = pyo3::types::PyTuple::new(py, shape)?;
    Ok(PyModule::import(py, "numpy")?.call_method1("zeros", (shape,))?.cast_into::<PyArrayDyn<f64>>()?)
}

/// A new float64 array of `shape` holding `data` (row-major).
pub fn new_array<'py>(py: Python<'py>, shape: &[usize], data: Vec<f64>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let a = zeros(py, shape)?;
    // SAFETY: `a` is new, C-contiguous, and no other reference to its data exists.
    let out = unsafe { a.as_slice_mut() }.map_err(|e| PyRuntimeError::new_err(format!("internal error: {e}")))?;
    if out.len() != data.len() {
        return Err(PyRuntimeError::new_err("internal error: array size"));
    }
    out.copy_from_slice(&data);
    Ok(a)
}

/// The fast path for one state: the six values of a float64 ndarray of shape
/// (6,), read in place; `None` for anything else (which takes the general path).
///
/// It reads the array's fields directly: rust-numpy's typed cast compares
/// dtypes through numpy's C API and its borrow tracking takes a lock, each
/// costing more than the dynamics of one state. The dtype test is a pointer
/// comparison with numpy's float64 descriptor (a singleton for native byte
/// order); an array of another descriptor object takes the general path.
/// SAFETY: the GIL is held and the values are copied out at once, before any
/// Python code can run; this extension never creates a mutable borrow of an
/// input array.
#[inline]
pub fn fast6(obj: &Bound<'_, PyAny>) -> Option<Vector6<f64>> {
    static FLOAT64: PyOnceLock<Py<PyArrayDescr>> = PyOnceLock::new();
    let py = obj.py();
    let float64 = FLOAT64.get_or_init(py, || numpy::dtype::<f64>(py).unbind()).as_ptr();
    // SAFETY: `obj` is a live object; its fields are read only once PyArray_CheckExact says it
    // is an ndarray, and the data only within its one dimension of 6, aligned, as strided.
    unsafe {
        let ptr = obj.as_ptr();
        // Exact ndarrays only: a subclass (a masked array, say) takes the general path.
        if PyArray_CheckExact(py, ptr) == 0 {
            return None;
        }
        let a = &(*(ptr as *const PyArrayObject)).fields;
        if a.nd != 1
            || *a.dimensions != 6
            || a.descr as *mut pyo3::ffi::PyObject != float64
            || a.flags & NPY_ARRAY_ALIGNED == 0
        {
            return None;
        }
        let (data, stride) = (a.data as *const u8, *a.strides);
        Some(Vector6::from_fn(|i, _| (data.offset(i as isize * stride) as *const f64).read()))
    }
}

/// Row-major values of a 4×4 matrix.
pub fn rows4(m: &Matrix4<f64>) -> [f64; 16] {
    std::array::from_fn(|k| m[(k / 4, k % 4)])
}

/// Row-major values of a 6×6 matrix.
pub fn rows6(m: &nalgebra::Matrix6<f64>) -> [f64; 36] {
    std::array::from_fn(|k| m[(k / 6, k % 6)])
}

/// Row-major values of a 3×3 matrix.
pub fn rows3(m: &Matrix3<f64>) -> [f64; 9] {
    std::array::from_fn(|k| m[(k / 3, k % 3)])
}

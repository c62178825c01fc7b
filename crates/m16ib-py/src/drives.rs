//! `m16ib.Drives`: the core's [`Drives`], built from keyword arguments named
//! as the drives file's keys, or read from such a file.

use std::path::PathBuf;

use m16ib_core::io::drives_file::{read_drives, RAD_S_PER_RPM};
use m16ib_core::model::drives::{Drives, Reducer, ReducerKind};
use m16ib_core::NJ;
use pyo3::prelude::*;

use crate::arrays::{shaped, value_error};
use crate::core_error;

/// The drive train of each joint, motor side, SI: a motor behind a gearbox.
///
/// `Drives(gear_ratio, efficiency=None, rotor_inertia_kgm2=None,
/// viscous_nms_per_rad=None, coulomb_nm=None, rated_torque_nm=None,
/// peak_torque_nm=None, max_speed_rpm=None)`: each argument six values,
/// joint 1 first, named as the keys of the drives file (`Drives.from_json`).
/// gear_ratio N > 0 (motor speed = N·q̇); efficiency η in (0, 1] (default 1);
/// rotor_inertia_kgm2 J_m, viscous_nms_per_rad B, coulomb_nm T_c ≥ 0
/// (default 0); the motor limits rated_torque_nm, peak_torque_nm (N·m) and
/// max_speed_rpm (rpm) > 0, each entry a number or None (no limit; default
/// None for all six).
///
/// Each joint's reducer, joint side, keyword-only, each six entries or None:
/// reducer_type ("rv" or "harmonic"), reducer_rated_torque_nm (T_0 or T_N),
/// reducer_rated_speed_rpm (N_0 at the output for rv, n_N at the input for
/// harmonic), reducer_rated_life_h (K or L_n) — these four together for a
/// joint, or none — and the limits reducer_peak_torque_nm,
/// reducer_momentary_torque_nm, reducer_average_torque_nm,
/// reducer_max_input_speed_rpm, reducer_average_input_speed_rpm (docs/motor-sizing.md).
///
/// The motor torque, with ω_m = N·q̇, α_m = N·q̈ and τ_L the joint torque:
/// τ_m = J_m·α_m + B·ω_m + T_c·sign(ω_m) + τ_L/(N·η) while the motor drives
/// the load (τ_L·q̇ ≥ 0), + τ_L·η/N while the load drives the motor.
///
/// Raises:
///     ValueError: a value outside its domain (the message names the key and the joint).
#[pyclass(name = "Drives", module = "m16ib", frozen)]
#[derive(Clone)]
pub struct PyDrives {
    pub drives: Drives,
}

/// `reducer_type`: six of "rv", "harmonic" or None.
fn kinds(obj: Option<&Bound<'_, PyAny>>) -> PyResult<[Option<ReducerKind>; NJ]> {
    let name = "reducer_type";
    let Some(obj) = obj else {
        return Ok([None; NJ]);
    };
    let items: Vec<Bound<'_, PyAny>> = obj
        .try_iter()
        .map_err(|_| value_error(name, "expected 6 entries, each \"rv\", \"harmonic\" or None"))?
        .collect::<PyResult<_>>()?;
    if items.len() != NJ || obj.extract::<String>().is_ok() {
        return Err(value_error(name, format!("expected 6 entries (joints 1…6), found {}", items.len())));
    }
    let mut out = [None; NJ];
    for (j, item) in items.iter().enumerate() {
        if item.is_none() {
            continue;
        }
        out[j] = match item.extract::<String>().ok().as_deref() {
            Some("rv") => Some(ReducerKind::Rv),
            Some("harmonic") => Some(ReducerKind::Harmonic),
            _ => return Err(value_error(name, format!("joint {}: expected \"rv\", \"harmonic\" or None", j + 1))),
        };
    }
    Ok(out)
}

/// Six numbers, or six numbers-or-None when `nullable`.
fn six(obj: Option<&Bound<'_, PyAny>>, name: &str, nullable: bool) -> PyResult<Option<[Option<f64>; NJ]>> {
    let Some(obj) = obj else {
        return Ok(None);
    };
    if nullable {
        let items: Vec<Bound<'_, PyAny>> =
            obj.try_iter().map_err(|_| value_error(name, "expected 6 numbers or None"))?.collect::<PyResult<_>>()?;
        if items.len() != NJ {
            return Err(value_error(name, format!("expected 6 entries (joints 1…6), found {}", items.len())));
        }
        let mut out = [None; NJ];
        for (j, item) in items.iter().enumerate() {
            if !item.is_none() {
                let x: f64 = item
                    .extract()
                    .map_err(|_| value_error(name, format!("joint {}: expected a number or None", j + 1)))?;
                out[j] = Some(x);
            }
        }
        Ok(Some(out))
    } else {
        let v = shaped(obj, name, &[NJ])?;
        Ok(Some(std::array::from_fn(|i| Some(v[i]))))
    }
}

#[pymethods]
impl PyDrives {
    #[new]
    #[pyo3(signature = (gear_ratio, efficiency = None, rotor_inertia_kgm2 = None, viscous_nms_per_rad = None, coulomb_nm = None, rated_torque_nm = None, peak_torque_nm = None, max_speed_rpm = None, *, reducer_type = None, reducer_rated_torque_nm = None, reducer_rated_speed_rpm = None, reducer_rated_life_h = None, reducer_peak_torque_nm = None, reducer_momentary_torque_nm = None, reducer_average_torque_nm = None, reducer_max_input_speed_rpm = None, reducer_average_input_speed_rpm = None))]
    #[allow(clippy::too_many_arguments, reason = "one keyword argument per key of the drives file")]
    fn py_new(
        gear_ratio: &Bound<'_, PyAny>,
        efficiency: Option<&Bound<'_, PyAny>>,
        rotor_inertia_kgm2: Option<&Bound<'_, PyAny>>,
        viscous_nms_per_rad: Option<&Bound<'_, PyAny>>,
        coulomb_nm: Option<&Bound<'_, PyAny>>,
        rated_torque_nm: Option<&Bound<'_, PyAny>>,
        peak_torque_nm: Option<&Bound<'_, PyAny>>,
        max_speed_rpm: Option<&Bound<'_, PyAny>>,
        reducer_type: Option<&Bound<'_, PyAny>>,
        reducer_rated_torque_nm: Option<&Bound<'_, PyAny>>,
        reducer_rated_speed_rpm: Option<&Bound<'_, PyAny>>,
        reducer_rated_life_h: Option<&Bound<'_, PyAny>>,
        reducer_peak_torque_nm: Option<&Bound<'_, PyAny>>,
        reducer_momentary_torque_nm: Option<&Bound<'_, PyAny>>,
        reducer_average_torque_nm: Option<&Bound<'_, PyAny>>,
        reducer_max_input_speed_rpm: Option<&Bound<'_, PyAny>>,
        reducer_average_input_speed_rpm: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let plain = |o, name, default: f64| -> PyResult<[f64; NJ]> {
            Ok(six(o, name, false)?.map_or([default; NJ], |v| v.map(|x| x.unwrap_or(default))))
        };
        let limit = |o, name, k: f64| -> PyResult<[Option<f64>; NJ]> {
            Ok(six(o, name, true)?.map_or([None; NJ], |v| v.map(|x| x.map(|x| x * k))))
        };
        let mut d = Drives::ideal(plain(Some(gear_ratio), "gear_ratio", 0.0)?);
        d.efficiency = plain(efficiency, "efficiency", 1.0)?;
        d.rotor_inertia = plain(rotor_inertia_kgm2, "rotor_inertia_kgm2", 0.0)?;
        d.viscous = plain(viscous_nms_per_rad, "viscous_nms_per_rad", 0.0)?;
        d.coulomb = plain(coulomb_nm, "coulomb_nm", 0.0)?;
        d.rated_torque = limit(rated_torque_nm, "rated_torque_nm", 1.0)?;
        d.peak_torque = limit(peak_torque_nm, "peak_torque_nm", 1.0)?;
        d.max_speed = limit(max_speed_rpm, "max_speed_rpm", RAD_S_PER_RPM)?;
        let kinds = kinds(reducer_type)?;
        let figures: [[Option<f64>; NJ]; 8] = [
            limit(reducer_rated_torque_nm, "reducer_rated_torque_nm", 1.0)?,
            limit(reducer_rated_speed_rpm, "reducer_rated_speed_rpm", RAD_S_PER_RPM)?,
            limit(reducer_rated_life_h, "reducer_rated_life_h", 1.0)?,
            limit(reducer_peak_torque_nm, "reducer_peak_torque_nm", 1.0)?,
            limit(reducer_momentary_torque_nm, "reducer_momentary_torque_nm", 1.0)?,
            limit(reducer_average_torque_nm, "reducer_average_torque_nm", 1.0)?,
            limit(reducer_max_input_speed_rpm, "reducer_max_input_speed_rpm", RAD_S_PER_RPM)?,
            limit(reducer_average_input_speed_rpm, "reducer_average_input_speed_rpm", RAD_S_PER_RPM)?,
        ];
        d.reducer = std::array::from_fn(|j| Reducer {
            kind: kinds[j],
            rated_torque: figures[0][j],
            rated_speed: figures[1][j],
            rated_life: figures[2][j],
            peak_torque: figures[3][j],
            momentary_torque: figures[4][j],
            average_torque: figures[5][j],
            max_input_speed: figures[6][j],
            average_input_speed: figures[7][j],
        });
        d.validate().map_err(core_error)?;
        Ok(PyDrives { drives: d })
    }

    /// Reads a drives file (JSON; see docs/motor-sizing.md).
    ///
    /// Raises:
    ///     ValueError: the file is malformed (the message gives FILE:LINE, the key and the joint).
    ///     OSError: it cannot be read.
    #[staticmethod]
    fn from_json(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let drives = py.detach(|| read_drives(&path)).map_err(core_error)?;
        Ok(PyDrives { drives })
    }

    /// (6,) gear ratios N.
    #[getter]
    fn gear_ratio(&self) -> [f64; NJ] {
        self.drives.gear_ratio
    }

    /// (6,) efficiencies η.
    #[getter]
    fn efficiency(&self) -> [f64; NJ] {
        self.drives.efficiency
    }

    /// (6,) rotor inertias J_m (kg·m²).
    #[getter]
    fn rotor_inertia_kgm2(&self) -> [f64; NJ] {
        self.drives.rotor_inertia
    }

    /// (6,) viscous friction B (N·m·s/rad).
    #[getter]
    fn viscous_nms_per_rad(&self) -> [f64; NJ] {
        self.drives.viscous
    }

    /// (6,) Coulomb friction T_c (N·m).
    #[getter]
    fn coulomb_nm(&self) -> [f64; NJ] {
        self.drives.coulomb
    }

    /// Six rated torques (N·m) or None.
    #[getter]
    fn rated_torque_nm(&self) -> [Option<f64>; NJ] {
        self.drives.rated_torque
    }

    /// Six peak torques (N·m) or None.
    #[getter]
    fn peak_torque_nm(&self) -> [Option<f64>; NJ] {
        self.drives.peak_torque
    }

    /// Six top speeds (rpm) or None.
    #[getter]
    fn max_speed_rpm(&self) -> [Option<f64>; NJ] {
        self.drives.max_speed.map(|x| x.map(|v| v / RAD_S_PER_RPM))
    }

    /// Six reducer types ("rv", "harmonic") or None.
    #[getter]
    fn reducer_type(&self) -> [Option<&'static str>; NJ] {
        self.drives.reducer.map(|r| r.kind.map(ReducerKind::name))
    }

    /// Six rated torques T_0 or T_N (N·m) or None.
    #[getter]
    fn reducer_rated_torque_nm(&self) -> [Option<f64>; NJ] {
        self.drives.reducer.map(|r| r.rated_torque)
    }

    /// Six rated speeds (rpm: N_0 at the output for rv, n_N at the input for harmonic) or None.
    #[getter]
    fn reducer_rated_speed_rpm(&self) -> [Option<f64>; NJ] {
        self.drives.reducer.map(|r| r.rated_speed.map(|v| v / RAD_S_PER_RPM))
    }

    /// Six rated lives K or L_n (h) or None.
    #[getter]
    fn reducer_rated_life_h(&self) -> [Option<f64>; NJ] {
        self.drives.reducer.map(|r| r.rated_life)
    }

    /// Six allowed peak (start/stop, repeated peak) torques (N·m) or None.
    #[getter]
    fn reducer_peak_torque_nm(&self) -> [Option<f64>; NJ] {
        self.drives.reducer.map(|r| r.peak_torque)
    }

    /// Six momentary (emergency-stop) torques (N·m) or None.
    #[getter]
    fn reducer_momentary_torque_nm(&self) -> [Option<f64>; NJ] {
        self.drives.reducer.map(|r| r.momentary_torque)
    }

    /// Six allowed average torques (N·m) or None.
    #[getter]
    fn reducer_average_torque_nm(&self) -> [Option<f64>; NJ] {
        self.drives.reducer.map(|r| r.average_torque)
    }

    /// Six allowed maximum input speeds (rpm) or None.
    #[getter]
    fn reducer_max_input_speed_rpm(&self) -> [Option<f64>; NJ] {
        self.drives.reducer.map(|r| r.max_input_speed.map(|v| v / RAD_S_PER_RPM))
    }

    /// Six allowed average input speeds (rpm) or None.
    #[getter]
    fn reducer_average_input_speed_rpm(&self) -> [Option<f64>; NJ] {
        self.drives.reducer.map(|r| r.average_input_speed.map(|v| v / RAD_S_PER_RPM))
    }

    /// (6,) N²·J_m (kg·m²): each rotor's inertia as its joint sees it (Pinocchio's `armature`).
    #[getter]
    fn armature(&self) -> [f64; NJ] {
        self.drives.armature()
    }

    fn __repr__(&self) -> String {
        format!("<m16ib.Drives: gear ratios {:?}>", self.drives.gear_ratio)
    }
}

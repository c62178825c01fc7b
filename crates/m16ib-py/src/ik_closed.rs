//! The closed-form inverse kinematics on numpy arrays: `Robot.ik_all`,
//! `Robot.ik_nearest`, `Robot.ik_all_batch` (the methods in `robot.rs` call
//! these) and the `IkSolution` they return.

use m16ib_core::kinematics::ik_closed::ClosedSolution;
use m16ib_core::math::pose::{is_proper, pose as make_pose};
use m16ib_core::{Pose, Robot};
use nalgebra::Matrix4;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;

use crate::arrays::{f64_array, matrix4, new_array, shape_str, value_error, vector6};
use crate::core_error;

/// A flange pose from a (4, 4) matrix: last row [0, 0, 0, 1], a proper rotation.
pub fn pose_of(m: &Matrix4<f64>, name: &str) -> PyResult<Pose> {
    let last = [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]];
    if last.iter().zip([0.0, 0.0, 0.0, 1.0]).any(|(a, b)| (a - b).abs() > 1e-9) {
        return Err(value_error(name, format!("the last row must be [0, 0, 0, 1], got {last:?}")));
    }
    let rot = m.fixed_view::<3, 3>(0, 0).into_owned();
    let target = make_pose(rot, m.fixed_view::<3, 1>(0, 3).into_owned());
    if !is_proper(&target) {
        return Err(value_error(
            name,
            format!(
                "the rotation (upper-left 3×3 block) must be orthonormal with determinant +1, got {:?}",
                [rot.row(0), rot.row(1), rot.row(2)].map(|r| [r[0], r[1], r[2]])
            ),
        ));
    }
    Ok(target)
}

/// A (4, 4) pose argument.
pub fn pose_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Pose> {
    pose_of(&matrix4(obj, name)?, name)
}

/// One closed-form IK solution.
#[pyclass(name = "IkSolution", module = "m16ib", frozen)]
pub struct PySolution {
    q: [f64; 6],
    /// FANUC's configuration, e.g. "N U T, 0, 0, 0".
    #[pyo3(get)]
    config: String,
    /// True when every joint lies inside its range.
    #[pyo3(get)]
    within_limits: bool,
    /// "wrist", "shoulder" or "elbow" at a singularity, else None.
    #[pyo3(get)]
    singular: Option<&'static str>,
}

impl From<&ClosedSolution> for PySolution {
    fn from(s: &ClosedSolution) -> Self {
        PySolution {
            q: std::array::from_fn(|i| s.q[i]),
            config: s.configuration.to_string(),
            within_limits: s.within_limits(),
            singular: s.singular.map(|x| x.as_str()),
        }
    }
}

#[pymethods]
impl PySolution {
    /// (6,) joint angles θ (rad), in the robot's joint convention.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.q)
    }

    fn __repr__(&self) -> String {
        let q: Vec<String> = self.q.iter().map(|x| format!("{x:.6}")).collect();
        format!(
            "IkSolution(config='{}', q=[{}], within_limits={}, singular={})",
            self.config,
            q.join(", "),
            if self.within_limits { "True" } else { "False" },
            self.singular.map_or("None".to_string(), |s| format!("'{s}'"))
        )
    }
}

/// `Robot.ik_all`.
pub fn ik_all(py: Python<'_>, robot: &Robot, pose: &Bound<'_, PyAny>) -> PyResult<Vec<PySolution>> {
    let target = pose_arg(pose, "pose")?;
    let sols = py.detach(|| robot.ik_all(&target)).map_err(core_error)?;
    Ok(sols.iter().map(PySolution::from).collect())
}

/// `Robot.ik_nearest`.
pub fn ik_nearest(
    py: Python<'_>,
    robot: &Robot,
    pose: &Bound<'_, PyAny>,
    q_ref: &Bound<'_, PyAny>,
) -> PyResult<PySolution> {
    let target = pose_arg(pose, "pose")?;
    let q_ref = vector6(q_ref, "q_ref")?;
    let s = py.detach(|| robot.ik_nearest(&target, &q_ref)).map_err(core_error)?;
    Ok(PySolution::from(&s))
}

/// The slot of a configuration in `ik_all_batch`'s 8: N U T, F U T, N D T, F D T, then the same with B.
fn slot(s: &ClosedSolution) -> usize {
    let c = &s.configuration;
    usize::from(!c.top) * 4 + usize::from(!c.up) * 2 + usize::from(c.flip)
}

/// `Robot.ik_all_batch`: (N, 8, 6) angles (NaN where a branch has no solution) and the (N, 8) mask.
pub fn ik_all_batch<'py>(
    py: Python<'py>,
    robot: &Robot,
    poses: &Bound<'py, PyAny>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let a = f64_array(poses, "poses")?;
    let view = a.as_array();
    let shape = view.shape().to_vec();
    if shape.len() != 3 || shape[1..] != [4, 4] {
        return Err(value_error("poses", format!("expected shape (N, 4, 4), got {}", shape_str(&shape))));
    }
    let flat: Vec<f64> = view.iter().copied().collect();
    let n = shape[0];
    robot.opw().map_err(core_error)?;
    let matrix = |k: usize| Matrix4::from_row_slice(&flat[16 * k..16 * k + 16]);
    // Everything per pose without the GIL; a bad pose stops the loop and is named afterwards.
    let solved = py.detach(|| {
        let (mut q, mut mask) = (vec![f64::NAN; n * 48], vec![false; n * 8]);
        for k in 0..n {
            let Ok(t) = pose_of(&matrix(k), "poses") else {
                return Err(k);
            };
            // Out of reach: the row stays NaN, its mask false.
            for s in robot.ik_all(&t).unwrap_or_default() {
                let j = 8 * k + slot(&s);
                mask[j] = true;
                q[6 * j..6 * j + 6].copy_from_slice(s.q.as_slice());
            }
        }
        Ok((q, mask))
    });
    let (q, mask) = match solved {
        Ok(r) => r,
        Err(k) => {
            return Err(pose_of(&matrix(k), &format!("poses[{k}]")).err().unwrap_or_else(|| value_error("poses", k)))
        }
    };
    let q = new_array(py, &[n, 8, 6], q)?.into_any();
    let mask = PyArray1::from_vec(py, mask).reshape([n, 8])?.into_any();
    Ok((q, mask))
}

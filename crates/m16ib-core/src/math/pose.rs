//! Rigid transforms and rotations: the [`Pose`] type every module uses, its
//! validity check, and the rotation logarithm behind the IK's orientation
//! error (the report's `vect`).

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Translation3, Vector3};

use crate::math::error::{Error, Result};

/// A rigid transform with an exact rotation matrix (no quaternion round trip).
pub type Pose = IsometryMatrix3<f64>;

/// Builds a [`Pose`] from a rotation matrix Q and a position p, both in the base frame.
pub fn pose(q: Matrix3<f64>, p: Vector3<f64>) -> Pose {
    Pose::from_parts(Translation3::from(p), Rotation3::from_matrix_unchecked(q))
}

/// True when every entry is finite and the rotation is orthonormal with
/// determinant +1 (to 1e-9).
#[inline]
pub fn is_proper(p: &Pose) -> bool {
    let q = p.rotation.matrix();
    let finite = q.iter().chain(p.translation.vector.iter()).all(|x| x.is_finite());
    finite && (q.transpose() * q - Matrix3::identity()).amax() <= 1e-9 && (q.determinant() - 1.0).abs() <= 1e-9
}

/// Checks that `target` is finite and its rotation orthonormal with det +1.
#[inline]
pub fn check_pose(target: &Pose) -> Result<()> {
    if !is_proper(target) {
        return Err(Error::invalid(
            "pose",
            format!("{target}"),
            "must be finite with an orthonormal rotation of determinant +1",
        ));
    }
    Ok(())
}

/// The rotation vector φ a (angle φ ∈ [0, π], unit axis a) of a rotation
/// matrix, accurate at every angle including 0 and π.
pub fn log_rotation(r: &Matrix3<f64>) -> Vector3<f64> {
    // vect(R) = sin φ a, the report's `vect`; cos φ from the trace.
    let v = 0.5 * Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]);
    let (s, c) = (v.norm(), 0.5 * (r.trace() - 1.0));
    let phi = s.atan2(c);
    if c > -0.9 {
        // φ/sin φ is smooth here; sin φ = 0 only at φ = 0.
        return if s == 0.0 { Vector3::zeros() } else { v * (phi / s) };
    }
    // Near π: (R + Rᵀ)/2 − cos φ·1 = (1 − cos φ) a aᵀ; take its largest column.
    let b = 0.5 * (r + r.transpose()) - Matrix3::identity() * c;
    let i = (0..3).max_by(|&i, &j| b[(i, i)].total_cmp(&b[(j, j)])).unwrap_or(0);
    let mut a = b.column(i).normalize();
    if a.dot(&v) < 0.0 {
        a = -a;
    }
    a * phi
}

/// The orientation and position errors of `current` with respect to `target`
/// (base frame): (Q log(Qᵀ Q_f), p_f − p).
pub fn pose_error(current: &Pose, target: &Pose) -> (Vector3<f64>, Vector3<f64>) {
    let r = current.rotation.matrix().transpose() * target.rotation.matrix();
    let d_o = current.rotation.matrix() * log_rotation(&r);
    (d_o, target.translation.vector - current.translation.vector)
}

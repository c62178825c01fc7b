//! The geometry behind the closed-form inverse kinematics ([`crate::kinematics::ik_closed`]),
//! derived from a robot's chain, not typed in: the arm must have an
//! ortho-parallel basis and a spherical wrist (the "OPW" arms of Brandstötter,
//! Angerer and Hofbaur, "An analytical solution of the inverse kinematics
//! problem of industrial serial manipulators with an ortho-parallel basis and
//! a spherical wrist", 2014).
//!
//! With every joint at θ = 0 the chain gives each joint's axis u_i (z of F_i)
//! and a point o_i on it (O_i), in the base frame. Then, in the
//! product-of-exponentials form,
//!
//! F_7(θ) = R(u_1, θ_1) … R(u_6, θ_6) F_7(0)   (each R a rotation about the line (o_i, u_i)),
//!
//! so the model's own zero positions and axis signs are used as they are: no
//! offsets or sign corrections are needed by the solver. The conditions,
//! each checked to [`GEOMETRY_TOLERANCE`] (m or the sine of an angle):
//!
//! 1. axis 2 is perpendicular to axis 1;
//! 2. axis 3 is parallel to axis 2, and not the same line;
//! 3. axes 4 and 5 are perpendicular and meet in a point C_0, the wrist centre;
//! 4. axis 6 is perpendicular to axis 5 and passes through C_0;
//! 5. C_0 is not on axis 3.
//!
//! Rotations about axes 2 and 3 keep every point's coordinate along u_2, so the
//! wrist centre C keeps its lateral offset b = (C_0 − o_1)·u_2 from axis 1 in
//! the plane of the arm; C depends on θ_1, θ_2, θ_3 only, and the wrist's
//! three axes then give the orientation.
//!
//! For the configuration letters the arm also gets a frame of its own: up
//! z_0 = ±u_1 (the sign that points along the base's z, or +u_1 when u_1 is
//! horizontal), forward x_0 = ±u_1 × u_2 (the sign that points from axis 1
//! towards axis 2 at θ = 0; for an arm whose axes 1 and 2 meet, towards the
//! wrist centre, else +), side y_0 = z_0 × x_0. In that frame
//! [`OpwGeometry::parameters`] gives the paper's a_1, a_2, b, c_1 … c_4 and each
//! joint's offset and sign.

use nalgebra::{Matrix3, Vector3};

use crate::math::consts::NJ;
use crate::math::error::Error;
use crate::model::chain::Kinematics;

/// How far (m, or the sine of an angle) the chain may be from each OPW condition.
pub const GEOMETRY_TOLERANCE: f64 = 1e-9;

/// A point or vector in the plane of the arm: coordinates along n = u_1 × u_2 and u_1.
pub type Planar = [f64; 2];

/// The OPW geometry of a robot at θ = 0, in the base frame (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpwGeometry {
    /// u_1 … u_6: the joint axes at θ = 0 (unit).
    pub axis: [Vector3<f64>; NJ],
    /// o_1: a point on axis 1.
    pub o1: Vector3<f64>,
    /// n = u_1 × u_2 (unit): with u_1 it spans the plane of the arm at θ_1 = 0.
    pub n: Vector3<f64>,
    /// b = (C_0 − o_1)·u_2: the wrist centre's lateral offset from axis 1 (m).
    pub b: f64,
    /// Axis 2 in the arm's plane, relative to o_1.
    pub o2: Planar,
    /// Axis 3 in the arm's plane at θ = 0, relative to o_1.
    pub o3: Planar,
    /// C_0 in the arm's plane, relative to o_1.
    pub c0: Planar,
    /// σ_3 = u_3·u_2 = ±1: joint 3 turns about +u_2 or −u_2.
    pub sigma3: f64,
    /// ∠(v, w) in the arm's plane, v = C_0 − o_3, w = o_2 − o_3 (rad).
    pub v_to_w: f64,
    /// The wrist centre in F_7 (constant): C = p_7 + Q_7 c_7.
    pub wrist_in_tool: Vector3<f64>,
    /// Q_7(0): the orientation of F_7 at θ = 0.
    pub tool_rotation: Matrix3<f64>,
    /// The wrist centre C_0 at θ = 0.
    pub wrist_centre: Vector3<f64>,
    /// ±1: the arm's forward x_0 = `forward`·n.
    pub forward: f64,
    /// ±1: the arm's up z_0 = `up`·u_1.
    pub up: f64,
    /// φ: the θ_5 at which joint 6's axis lies along +u_4 (u_4·R(u_5, θ_5) u_6 = cos(θ_5 − φ)).
    pub phi: f64,
    /// θ_5* (rad): the θ_5 at which the flange points straight out along the forearm.
    pub q5_straight: f64,
    /// ±1: FANUC's J5 = `j5_sign`·(θ_5 − θ_5*) (see [`crate::kinematics::configuration`]).
    pub j5_sign: f64,
    /// A length of the arm's size (m): |o_2 − o_1| + c_2 + k.
    pub scale: f64,
}

/// The arm in Brandstötter, Angerer and Hofbaur's parameters (their Fig. 2 and
/// Table 1, as rs-opw-kinematics names them): lengths (m) and, per joint, the sign
/// and offset with θ_OPW = sign·θ − offset, their zero being the arm upright
/// (upper arm and forearm along z_0, the flange up, its frame the base's).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpwParameters {
    /// Axis 2 in front of axis 1, along x_0.
    pub a1: f64,
    /// The wrist centre's offset from the forearm's line through axis 3, along y_0 × f (f: axis 4 outward).
    pub a2: f64,
    /// The wrist centre's lateral offset along y_0.
    pub b: f64,
    /// Axis 2 above the base origin, along z_0.
    pub c1: f64,
    /// From axis 2 to axis 3.
    pub c2: f64,
    /// From axis 3 to the wrist centre along the forearm.
    pub c3: f64,
    /// From the wrist centre to the flange.
    pub c4: f64,
    /// Offsets (rad).
    pub offsets: [f64; NJ],
    /// Signs, ±1.
    pub signs: [f64; NJ],
}

/// The OPW condition a chain fails, and by how much (the fields of [`Error::NotOpw`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpwMismatch {
    /// The condition, as [`Error::NotOpw`] states it.
    pub condition: &'static str,
    /// By how much (m, or the sine of an angle).
    pub deviation: f64,
}

impl From<OpwMismatch> for Error {
    fn from(m: OpwMismatch) -> Error {
        Error::NotOpw { condition: m.condition, deviation: m.deviation }
    }
}

fn fail(condition: &'static str, deviation: f64) -> OpwMismatch {
    OpwMismatch { condition, deviation }
}

/// Coordinates of `v` along n and u_1.
fn planar(v: &Vector3<f64>, n: &Vector3<f64>, u1: &Vector3<f64>) -> Planar {
    [v.dot(n), v.dot(u1)]
}

/// The planar length |v|.
pub fn norm2(v: Planar) -> f64 {
    v[0].hypot(v[1])
}

/// Rotations about the canonical axes.
fn rot_y(t: f64) -> Matrix3<f64> {
    let (s, c) = t.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

fn rot_z(t: f64) -> Matrix3<f64> {
    let (s, c) = t.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

impl OpwGeometry {
    /// The arm's OPW parameters ([`OpwParameters`]), or `None` where they do not
    /// describe it: axis 4 not perpendicular to axis 3, axis 1 not through the base
    /// origin, the tool frame not on the flange axis with z along it.
    pub fn parameters(&self) -> Option<OpwParameters> {
        let tol = GEOMETRY_TOLERANCE;
        let [u1, u2, u3, u4, u5, u6] = self.axis;
        let (x0, z0) = (self.n * self.forward, u1 * self.up);
        let y0 = z0.cross(&x0);
        let sign = |x: f64| if x < 0.0 { -1.0 } else { 1.0 };
        let spatial = |p: Planar| self.n * p[0] + u1 * p[1];
        // Axis 1 through the base origin; axis 4 in the arm's plane, pointing out (f).
        let foot = self.o1 - u1 * self.o1.dot(&u1);
        let v = spatial([self.c0[0] - self.o3[0], self.c0[1] - self.o3[1]]);
        if foot.norm() > tol || u4.dot(&u3).abs() > tol {
            return None;
        }
        let f = u4 * sign(u4.dot(&v));
        let to_tool = -(self.tool_rotation * self.wrist_in_tool);
        let n6 = u6 * sign(u6.dot(&to_tool));
        let c4 = to_tool.dot(&n6);
        if (to_tool - n6 * c4).norm() > tol {
            return None;
        }
        let s5 = sign(u5.dot(&y0));
        let angle = |a: &Vector3<f64>, b: &Vector3<f64>, axis: &Vector3<f64>| a.cross(b).dot(axis).atan2(a.dot(b));
        // θ_OPW at the model's θ = 0: upper arm from z_0, forearm from the upper arm (about y_0),
        // J5's axis from +y_0 (about f), the flange from the forearm (about J5's axis).
        let ua = spatial([self.o3[0] - self.o2[0], self.o3[1] - self.o2[1]]).normalize();
        let q2 = angle(&z0, &ua, &y0);
        let q3 = angle(&ua, &f, &y0);
        let q4 = angle(&y0, &(u5 * s5), &f);
        let q5 = angle(&f, &n6, &(u5 * s5));
        // θ_6 turns the upright arm's frame, Rz(θ_1) Ry(θ_2 + θ_3) Rz(θ_4) Ry(θ_5), onto the tool's.
        let basis = Matrix3::from_columns(&[x0, y0, z0]);
        let m = (rot_y(q2 + q3) * rot_z(q4) * rot_y(q5)).transpose() * basis.transpose() * self.tool_rotation;
        if (m[(2, 2)] - 1.0).abs() > tol {
            return None;
        }
        let q6 = m[(1, 0)].atan2(m[(0, 0)]);
        Some(OpwParameters {
            a1: self.o2[0] * self.forward,
            a2: v.dot(&y0.cross(&f)),
            b: self.b * sign(u2.dot(&y0)),
            c1: self.o1.dot(&z0) + self.up * self.o2[1],
            c2: spatial([self.o3[0] - self.o2[0], self.o3[1] - self.o2[1]]).norm(),
            c3: v.dot(&f),
            c4,
            offsets: [0.0, -q2, -q3, -q4, -q5, -q6],
            signs: [self.up, sign(u2.dot(&y0)), sign(u3.dot(&y0)), sign(u4.dot(&f)), s5, sign(u6.dot(&n6))],
        })
    }

    /// Derives the geometry from a chain, or names the first condition that fails.
    pub fn derive(kin: &Kinematics) -> Result<OpwGeometry, OpwMismatch> {
        // F_1 … F_7 at θ = 0.
        let mut f = [kin.base(); NJ + 1];
        for i in 0..NJ {
            f[i + 1] = f[i] * kin.placement(i);
        }
        let axis: [Vector3<f64>; NJ] = std::array::from_fn(|i| f[i].rotation.matrix().column(2).normalize());
        let point: [Vector3<f64>; NJ] = std::array::from_fn(|i| f[i].translation.vector);
        let [u1, u2, u3, u4, u5, u6] = axis;
        let tol = GEOMETRY_TOLERANCE;

        let d12 = u1.dot(&u2).abs();
        if d12 > tol {
            return Err(fail("axis 2 must be perpendicular to axis 1", d12));
        }
        let p23 = u2.cross(&u3).norm();
        if p23 > tol {
            return Err(fail("axis 3 must be parallel to axis 2", p23));
        }
        let d45 = u4.dot(&u5).abs();
        if d45 > tol {
            return Err(fail("axis 5 must be perpendicular to axis 4 (spherical wrist)", d45));
        }
        let d56 = u5.dot(&u6).abs();
        if d56 > tol {
            return Err(fail("axis 6 must be perpendicular to axis 5 (spherical wrist)", d56));
        }
        // The closest points of axes 4 and 5 (perpendicular, so the system is diagonal).
        let w0 = point[3] - point[4];
        let (t, s) = (-w0.dot(&u4), w0.dot(&u5));
        let (p4, p5) = (point[3] + u4 * t, point[4] + u5 * s);
        let gap45 = (p4 - p5).norm();
        if gap45 > tol {
            return Err(fail("axes 4 and 5 must meet (spherical wrist)", gap45));
        }
        let c = (p4 + p5) * 0.5;
        let r6 = c - point[5];
        let gap6 = (r6 - u6 * r6.dot(&u6)).norm();
        if gap6 > tol {
            return Err(fail(
                "axis 6 must pass through the wrist centre, where axes 4 and 5 meet (spherical wrist)",
                gap6,
            ));
        }

        let n = u1.cross(&u2).normalize();
        let rel = |p: &Vector3<f64>| planar(&(p - point[0]), &n, &u1);
        let (o2, o3, c0) = (rel(&point[1]), rel(&point[2]), rel(&c));
        let c2 = norm2([o3[0] - o2[0], o3[1] - o2[1]]);
        if c2 <= tol {
            return Err(fail("axes 2 and 3 must not be the same line", c2));
        }
        let k = norm2([c0[0] - o3[0], c0[1] - o3[1]]);
        if k <= tol {
            return Err(fail("the wrist centre must not lie on axis 3", k));
        }

        let tool = f[NJ];
        let tool_rotation = *tool.rotation.matrix();
        let wrist_in_tool = tool_rotation.transpose() * (c - tool.translation.vector);

        let up = if u1.z < 0.0 { -1.0 } else { 1.0 };
        let sign_of = |x: f64| if x < 0.0 { -1.0 } else { 1.0 };
        let forward = if o2[0].abs() > tol {
            sign_of(o2[0])
        } else if c0[0].abs() > tol {
            sign_of(c0[0])
        } else {
            1.0
        };

        let phi = u4.dot(&u5.cross(&u6)).atan2(u4.dot(&u6));
        // The flange's outward direction n_6 = ±u_6 (towards the tool, else +u_6) and the
        // forearm's outward f = ±u_4 (from axis 3 towards the wrist centre, else +u_4).
        let along = |u: Vector3<f64>, d: Vector3<f64>| if u.dot(&d) < -tol { -u } else { u };
        let n6 = along(u6, tool.translation.vector - c);
        let e3 = point[2] + u3 * (c - point[2]).dot(&u3);
        let fwd = along(u4, c - e3);
        let q5_straight = u5.dot(&n6.cross(&fwd)).atan2(n6.dot(&fwd));
        // FANUC's J5 turns about −y_0 at the J4 zero nearest the model's own (module doc).
        let y0 = (u1 * up).cross(&(n * forward));
        let j5_sign = if u5.dot(&y0) > 0.0 { -1.0 } else { 1.0 };

        Ok(OpwGeometry {
            axis,
            o1: point[0],
            n,
            b: (c - point[0]).dot(&u2),
            o2,
            o3,
            c0,
            sigma3: u3.dot(&u2).signum(),
            v_to_w: {
                let (v, w) = ([c0[0] - o3[0], c0[1] - o3[1]], [o2[0] - o3[0], o2[1] - o3[1]]);
                (v[0] * w[1] - v[1] * w[0]).atan2(v[0] * w[0] + v[1] * w[1])
            },
            wrist_in_tool,
            tool_rotation,
            wrist_centre: c,
            forward,
            up,
            phi,
            q5_straight,
            j5_sign,
            scale: norm2(o2) + c2 + k,
        })
    }
}

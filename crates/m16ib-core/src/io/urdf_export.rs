//! The URDF of a robot, for other tools (Pinocchio, MuJoCo, PyBullet, RViz).
//!
//! Frames (see [`crate::model::chain`]): the URDF link of joint i is
//! L_i = F_i · Rz(θ_i), so every joint turns about its link's z axis. Then
//! joint 1's `<origin>` in the base link is F_1's placement B (the identity
//! for a DH chain), joint i+1's in link i is M_i (for a DH row the previous
//! row's Tz(b_i) Tx(a_i) Rx(α_i): xyz = (a_i, 0, b_i), rpy = (α_i, 0, 0)),
//! and the tip link (`tool0`, the report's F_7) hangs off link 6 by a fixed
//! joint at M_6. Each link's `<inertial>` is member i's data turned from
//! F_{i+1} into L_i = F_{i+1} M_iᵀ: centre of mass R_{M_i} ρ_i, full tensor
//! R_{M_i} I_i R_{M_i}ᵀ, with a zero rpy (the tensor is in the link's axes,
//! the form every reader handles alike). The payload is the tip link's
//! `<inertial>`, rigidly attached at F_7.
//!
//! Limits: `lower`/`upper` are the joint ranges, `velocity` the speed
//! limits (rad/s; an unlimited speed is written 0, which the reader takes
//! as no limit). The motor torque limits are not public: `effort="0"`, as
//! ROS-Industrial writes it. Continuous joints stay `continuous`.
//!
//! Geometry, the same for `<visual>` and `<collision>`: a cylinder along
//! each joint axis and a rod from each joint origin to the next.
//!
//! The XML is written directly (urdf-rs's serializer writes an empty
//! `<inertial>` into every link and has no comments); reading it back with
//! [`Robot::from_urdf_str`] gives the same robot (tested to 1e-12).

use std::fmt::Write as _;

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::math::consts::NJ;
use crate::math::pose::Pose;
use crate::model::robot::Robot;

/// Radius of the joint cylinders (m).
const JOINT_RADIUS: f64 = 0.06;
/// Radius of the rods between joints (m).
const ROD_RADIUS: f64 = 0.035;

/// A number as the shortest decimal that reads back to the same f64 (−0 as 0).
fn num(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    let a = x.abs();
    if a == 0.0 || (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A name as an XML attribute value.
fn esc(name: &str) -> String {
    name.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn nums(v: &[f64]) -> String {
    v.iter().map(|&x| num(x)).collect::<Vec<_>>().join(" ")
}

/// xyz and rpy (URDF: R = Rz(yaw) Ry(pitch) Rx(roll)) of a pose.
fn origin(p: &Pose) -> String {
    let (r, pi, y) = p.rotation.euler_angles();
    format!(r#"<origin xyz="{}" rpy="{}"/>"#, nums(p.translation.vector.as_slice()), nums(&[r, pi, y]))
}

fn inertial(s: &mut String, mass: f64, com: &Vector3<f64>, i: &Matrix3<f64>) {
    let _ = writeln!(s, "    <inertial>");
    let _ = writeln!(s, r#"      <origin xyz="{}" rpy="0 0 0"/>"#, nums(com.as_slice()));
    let _ = writeln!(s, r#"      <mass value="{}"/>"#, num(mass));
    let _ = writeln!(
        s,
        r#"      <inertia ixx="{}" ixy="{}" ixz="{}" iyy="{}" iyz="{}" izz="{}"/>"#,
        num(i[(0, 0)]),
        num(0.5 * (i[(0, 1)] + i[(1, 0)])),
        num(0.5 * (i[(0, 2)] + i[(2, 0)])),
        num(i[(1, 1)]),
        num(0.5 * (i[(1, 2)] + i[(2, 1)])),
        num(i[(2, 2)]),
    );
    let _ = writeln!(s, "    </inertial>");
}

/// A cylinder along z at the link origin and a rod from there to `next`, as visual and collision.
fn geometry(s: &mut String, next: &Vector3<f64>, joint: bool, material: &str) {
    let mut shapes = Vec::new();
    if joint {
        shapes.push((
            Pose::identity(),
            format!(r#"<cylinder radius="{JOINT_RADIUS}" length="{}"/>"#, 2.5 * JOINT_RADIUS),
        ));
    }
    let len = next.norm();
    if len > 1e-6 {
        let r = Rotation3::rotation_between(&Vector3::z(), next)
            .unwrap_or_else(|| Rotation3::from_euler_angles(std::f64::consts::PI, 0.0, 0.0));
        let p = Pose::from_parts((next * 0.5).into(), r);
        shapes.push((p, format!(r#"<cylinder radius="{ROD_RADIUS}" length="{}"/>"#, num(len))));
    }
    for (p, shape) in &shapes {
        let _ = writeln!(s, "    <visual>\n      {}\n      <geometry>{shape}</geometry>", origin(p));
        let _ = writeln!(s, r#"      <material name="{material}"/>"#);
        let _ = writeln!(s, "    </visual>");
    }
    for (p, shape) in &shapes {
        let _ =
            writeln!(s, "    <collision>\n      {}\n      <geometry>{shape}</geometry>\n    </collision>", origin(p));
    }
}

/// The URDF text of `robot` (names from [`Robot::names`]).
///
/// ```
/// let xml = m16ib_core::io::urdf_export::to_urdf_string(&m16ib_core::Robot::m16ib(2.0));
/// assert!(xml.contains(r#"<joint name="joint_6" type="revolute">"#));
/// assert!(xml.contains(r#"<link name="tool0">"#));
/// ```
pub fn to_urdf_string(robot: &Robot) -> String {
    let names = robot.names();
    let kin = robot.kinematics();
    let mut s = String::with_capacity(12_000);
    let _ = writeln!(s, r#"<?xml version="1.0"?>"#);
    let _ = writeln!(
        s,
        "<!-- Written by m16ib {}. Link i's frame is F_i Rz(theta_i) of the report (joint i turns about its z axis); \
         {} is F_7, carrying the payload. Units: m, kg, kg m^2, rad, rad/s. effort=\"0\": motor torque limits are not public. -->",
        env!("CARGO_PKG_VERSION"),
        esc(&names.tip)
    );
    let _ = writeln!(s, r#"<robot name="{}">"#, esc(&names.robot));
    let _ = writeln!(s, r#"  <material name="m16ib_yellow"><color rgba="0.96 0.76 0.13 1"/></material>"#);
    let _ = writeln!(s, r#"  <material name="m16ib_dark"><color rgba="0.15 0.15 0.15 1"/></material>"#);

    // The base link: massless (it does not move), a rod up to joint 1.
    let _ = writeln!(s, r#"  <link name="{}">"#, esc(&names.base));
    inertial(&mut s, 0.0, &Vector3::zeros(), &Matrix3::zeros());
    geometry(&mut s, &kin.base().translation.vector, false, "m16ib_dark");
    let _ = writeln!(s, "  </link>");

    let members = robot.members();
    for (i, body) in members.iter().take(NJ).enumerate() {
        let parent = esc(if i == 0 { &names.base } else { &names.links[i - 1] });
        let placement = if i == 0 { kin.base() } else { kin.placement(i - 1) };
        let kind = if robot.continuous()[i] { "continuous" } else { "revolute" };
        let v = robot.qd_max()[i];
        let speed = if v.is_finite() { num(v) } else { "0".into() };
        let _ = writeln!(s, r#"  <joint name="{}" type="{kind}">"#, esc(&names.joints[i]));
        let _ = writeln!(s, "    {}", origin(&placement));
        let _ = writeln!(s, r#"    <parent link="{parent}"/>"#);
        let _ = writeln!(s, r#"    <child link="{}"/>"#, esc(&names.links[i]));
        let _ = writeln!(s, r#"    <axis xyz="0 0 1"/>"#);
        if robot.continuous()[i] {
            let _ = writeln!(s, r#"    <limit effort="0" velocity="{speed}"/>"#);
        } else {
            let (lo, hi) = (robot.q_min()[i], robot.q_max()[i]);
            let _ =
                writeln!(s, r#"    <limit lower="{}" upper="{}" effort="0" velocity="{speed}"/>"#, num(lo), num(hi));
        }
        let _ = writeln!(s, "  </joint>");

        // Member i's data from F_{i+1} into L_i: F_{i+1} = L_i M_i.
        let m = kin.placement(i);
        let r = m.rotation.matrix();
        let _ = writeln!(s, r#"  <link name="{}">"#, esc(&names.links[i]));
        inertial(&mut s, body.mass, &(r * body.rho), &(r * body.inertia * r.transpose()));
        geometry(&mut s, &m.translation.vector, true, if i == NJ - 1 { "m16ib_dark" } else { "m16ib_yellow" });
        let _ = writeln!(s, "  </link>");
    }

    let _ = writeln!(s, r#"  <joint name="{}-{}" type="fixed">"#, esc(&names.links[NJ - 1]), esc(&names.tip));
    let _ = writeln!(s, "    {}", origin(&kin.placement(NJ - 1)));
    let _ = writeln!(s, r#"    <parent link="{}"/>"#, esc(&names.links[NJ - 1]));
    let _ = writeln!(s, r#"    <child link="{}"/>"#, esc(&names.tip));
    let _ = writeln!(s, "  </joint>");
    let p = robot.payload();
    let _ = writeln!(s, r#"  <link name="{}">"#, esc(&names.tip));
    inertial(&mut s, p.mass, &p.com, &p.inertia);
    let _ = writeln!(s, "  </link>");
    let _ = writeln!(s, "</robot>");
    s
}

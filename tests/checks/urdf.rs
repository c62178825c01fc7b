//! URDF in and out: the exported model reads back as the same robot, and
//! robots read from URDF files (the exported one, awkward ones written here,
//! ROS-Industrial's) agree with the link-by-link reference of
//! `m16ib_checks::urdf_reference`, which composes the file's transforms
//! itself and never lumps links.

use m16ib_checks::urdf_reference::UrdfReference;
use m16ib_checks::{lagrange_torque, shared_testdata, skewed_dh_parts, Rng};
use m16ib_core::io::urdf_export::to_urdf_string;
use m16ib_core::kinematics::ik::IkOptions;
use m16ib_core::math::pose::pose_error;
use m16ib_core::{kinematics::fk, Error, Payload, Robot};
use nalgebra::{Matrix3, Vector3, Vector6};

const CHAIN: [&str; 6] = ["joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6"];

fn none() -> Payload {
    Payload::point(0.0).unwrap()
}

fn rel(a: &Vector6<f64>, b: &Vector6<f64>) -> f64 {
    (a - b).amax() / (1.0 + b.amax())
}

/// The report's model with an offset payload, and a DH arm with other twists and off-axis masses.
fn dh_robots() -> Vec<Robot> {
    let payload = Payload::new(
        3.0,
        Vector3::new(0.02, -0.01, 0.05),
        Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.01),
    )
    .unwrap();
    let base = Robot::m16ib(2.0);
    let (dh, mut links) = skewed_dh_parts();
    links[2].inertia = Matrix3::new(1.1, 0.05, -0.02, 0.05, 1.0, 0.03, -0.02, 0.03, 0.9);
    let skew = Robot::from_dh(dh, base.limits(), links, payload, base.gravity()).unwrap();
    vec![base, Robot::m16ib_with_payload(payload), skew]
}

#[test]
fn the_exported_model_reads_back_as_the_same_robot() {
    let mut rng = Rng(61);
    for robot in dh_robots() {
        let xml = to_urdf_string(&robot);
        let back = Robot::from_urdf_str(&xml, None, None, none()).unwrap();
        back.check_dynamics().unwrap();
        assert!(back.dh().is_none());
        assert_eq!(back.names(), robot.names());
        assert_eq!(back.limits(), robot.limits(), "ranges and speeds are written to full precision");
        assert!((back.total_mass() - robot.total_mass()).abs() < 1e-12);
        for _ in 0..200 {
            let (q, qd, qdd) = (rng.vector6(6.0), rng.vector6(3.0), rng.vector6(10.0));
            let (fa, fb) = (fk::frames(&robot, &q), fk::frames(&back, &q));
            for k in 0..7 {
                assert!((fa[k].to_homogeneous() - fb[k].to_homogeneous()).amax() < 1e-12, "F_{}", k + 1);
            }
            assert!((robot.jacobian(&q) - back.jacobian(&q)).amax() < 1e-12);
            let tau = robot.rnea(&q, &qd, &qdd);
            assert!(rel(&back.rnea(&q, &qd, &qdd), &tau) < 1e-12, "{} vs {tau}", back.rnea(&q, &qd, &qdd));
            assert!(rel(&m16ib_core::dynamics::rnea::rnea(&back, &q, &qd, &qdd), &tau) < 1e-12);
        }
        // Members 1…5 keep their data; link 6 now carries the payload, which was tool0's <inertial>.
        for i in 0..5 {
            let (a, b) = (robot.members()[i], back.members()[i]);
            assert!((a.mass - b.mass).abs() < 1e-12 && (a.rho - b.rho).amax() < 1e-12);
            assert!((a.inertia - b.inertia).amax() < 1e-12, "link {}: {} vs {}", i + 1, a.inertia, b.inertia);
        }
    }
}

#[test]
fn the_payload_argument_and_a_payload_in_the_file_are_the_same_load() {
    let with_file_payload = Robot::from_urdf_str(&to_urdf_string(&Robot::m16ib(2.0)), None, None, none()).unwrap();
    let bare = to_urdf_string(&Robot::m16ib(0.0));
    let with_argument = Robot::from_urdf_str(&bare, None, None, Payload::point(2.0).unwrap()).unwrap();
    let mut rng = Rng(62);
    for _ in 0..50 {
        let (q, qd, qdd) = (rng.vector6(3.0), rng.vector6(2.0), rng.vector6(5.0));
        let tau = Robot::m16ib(2.0).rnea(&q, &qd, &qdd);
        assert!(rel(&with_file_payload.rnea(&q, &qd, &qdd), &tau) < 1e-12);
        assert!(rel(&with_argument.rnea(&q, &qd, &qdd), &tau) < 1e-12);
    }
}

#[test]
fn the_exported_model_agrees_with_the_link_by_link_reference() {
    // The DH → URDF mapping checked without m16ib's reader: the reference composes the
    // exported <origin>s itself and its Lagrangian sees each link on its own.
    for robot in dh_robots() {
        let xml = to_urdf_string(&robot);
        let reference = UrdfReference::new(&xml, "base_link", CHAIN);
        let mut rng = Rng(63);
        for _ in 0..10 {
            let (q, qd, qdd) = (rng.joints(&robot, 0.9), rng.vector6(2.0), rng.vector6(5.0));
            let tool0 = reference.pose(&q, "tool0");
            let f7 = robot.fk(&q);
            assert!((tool0.translation.vector - f7.translation.vector).amax() < 1e-12);
            assert!((tool0.rotation.to_rotation_matrix().matrix() - f7.rotation.matrix()).amax() < 1e-12);
            let z = Vector6::zeros();
            assert!(rel(&robot.rnea(&q, &z, &z), &reference.gravity_torque(&q)) < 1e-7);
            let m_qdd = robot.rnea(&q, &z, &qdd) - robot.rnea(&q, &z, &z);
            assert!(rel(&m_qdd, &(reference.mass_matrix(&q) * qdd)) < 1e-7);
            let tau = robot.rnea(&q, &qd, &qdd);
            let expected = reference.lagrange_torque(&q, &qd, &qdd, 1e-4);
            assert!(rel(&tau, &expected) < 1e-5, "{tau} vs {expected}");
        }
    }
}

/// A 6-joint arm with everything real files do: links and joints in shuffled
/// order, rpy origins, non-axis-aligned and unnormalised axes (one along −z), a
/// continuous joint, a fixed joint mid-chain whose link has mass, a massive
/// side branch on a fixed joint and one behind a revolute joint, rotated
/// inertial frames with full tensors, a tip frame turned like ROS-Industrial's
/// tool0, and a link without <inertial> inside a body that has one.
const AWKWARD: &str = r#"<?xml version="1.0"?>
<robot name="awkward">
  <link name="l4">
    <inertial>
      <origin xyz="0.02 -0.01 0.15" rpy="0.4 -0.3 1.1"/>
      <mass value="6.5"/>
      <inertia ixx="0.31" ixy="0.012" ixz="-0.021" iyy="0.27" iyz="0.015" izz="0.09"/>
    </inertial>
  </link>
  <joint name="j6" type="revolute">
    <origin xyz="0 0.01 0.09" rpy="0 0 0.25"/>
    <parent link="l5"/>
    <child link="l6"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-6" upper="6" effort="0" velocity="9"/>
  </joint>
  <link name="world_base"/>
  <joint name="finger_joint" type="revolute">
    <origin xyz="0.1 0.05 0.2" rpy="0 1.2 0"/>
    <parent link="l2"/>
    <child link="finger"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="0" velocity="1"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0.2 0.01 0.03" rpy="0 0.2 0"/>
      <mass value="21"/>
      <inertia ixx="0.4" ixy="0.02" ixz="0.01" iyy="2.1" iyz="-0.03" izz="2.2"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <origin xyz="0.1 -0.05 0.3" rpy="0.1 -0.2 0.3"/>
    <parent link="world_base"/>
    <child link="l1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="0" velocity="2.5"/>
  </joint>
  <link name="mid">
    <inertial>
      <origin xyz="0.03 0 0.01" rpy="0.3 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.05" ixy="0" ixz="0.004" iyy="0.06" iyz="0" izz="0.07"/>
    </inertial>
  </link>
  <joint name="fixed_mid" type="fixed">
    <origin xyz="0.45 0.02 0" rpy="0 0.3 0"/>
    <parent link="l2"/>
    <child link="mid"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0.05 -0.2 0.1" rpy="0 0 0"/>
      <mass value="30"/>
      <inertia ixx="2.5" ixy="0.1" ixz="-0.05" iyy="2.2" iyz="0.08" izz="2.4"/>
    </inertial>
  </link>
  <joint name="j3" type="continuous">
    <origin xyz="0.05 0 0.1" rpy="0.2 0.1 -0.4"/>
    <parent link="mid"/>
    <child link="l3"/>
    <axis xyz="-1 0 0"/>
    <limit effort="0" velocity="3"/>
  </joint>
  <link name="camera">
    <inertial>
      <origin xyz="0.02 0 -0.01" rpy="0.5 0.5 0.5"/>
      <mass value="0.7"/>
      <inertia ixx="0.003" ixy="0.0004" ixz="0.0002" iyy="0.002" iyz="-0.0003" izz="0.004"/>
    </inertial>
  </link>
  <link name="l3">
    <inertial>
      <origin xyz="0.1 0.02 0.05" rpy="-0.2 0.1 0.3"/>
      <mass value="18"/>
      <inertia ixx="0.9" ixy="-0.03" ixz="0.02" iyy="1.0" iyz="0.04" izz="0.8"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <origin xyz="0.15 0 0.2" rpy="1.5707963267948966 0 0.2"/>
    <parent link="l1"/>
    <child link="l2"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-2" upper="2.5" effort="0" velocity="2.5"/>
  </joint>
  <joint name="camera_mount" type="fixed">
    <origin xyz="0.1 0.1 0" rpy="0.5 -0.5 0.5"/>
    <parent link="l3"/>
    <child link="camera"/>
  </joint>
  <link name="l5">
    <inertial>
      <origin xyz="0 0.01 0.02" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="j4" type="revolute">
    <origin xyz="0.3 0.05 0.05" rpy="0 -0.7 0"/>
    <parent link="l3"/>
    <child link="l4"/>
    <axis xyz="1 2 -2"/>
    <limit lower="-3.5" upper="3.5" effort="0" velocity="6"/>
  </joint>
  <link name="finger">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="j5" type="revolute">
    <origin xyz="0.05 0 0.4" rpy="-0.3 0 0"/>
    <parent link="l4"/>
    <child link="l5"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.4" upper="2.4" effort="0" velocity="6"/>
  </joint>
  <link name="l6">
    <inertial>
      <origin xyz="0.01 0 0.03" rpy="0 0.1 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="0" iyy="0.002" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="flange"/>
  <joint name="l6-flange" type="fixed">
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <parent link="l6"/>
    <child link="flange"/>
  </joint>
  <link name="tip"/>
  <joint name="flange-tip" type="fixed">
    <origin xyz="0 0 0" rpy="3.141592653589793 -1.5707963267948966 0"/>
    <parent link="flange"/>
    <child link="tip"/>
  </joint>
</robot>
"#;
const AWKWARD_CHAIN: [&str; 6] = ["j1", "j2", "j3", "j4", "j5", "j6"];

fn awkward() -> Robot {
    Robot::from_urdf_str(AWKWARD, None, None, none()).unwrap()
}

#[test]
fn an_awkward_urdf_loads_with_its_names_and_limits() {
    let robot = awkward();
    let n = robot.names();
    assert_eq!((n.robot.as_str(), n.base.as_str(), n.tip.as_str()), ("awkward", "world_base", "tip"));
    assert_eq!(n.joints, AWKWARD_CHAIN.map(String::from));
    assert_eq!(n.links, ["l1", "l2", "l3", "l4", "l5", "l6"].map(String::from));
    assert_eq!(robot.continuous(), &[false, false, true, false, false, false]);
    let big = m16ib_core::math::consts::CONTINUOUS_RANGE;
    assert_eq!(robot.q_min(), &[-3.0, -2.0, -big, -3.5, -2.4, -6.0]);
    assert_eq!(robot.q_max(), &[3.0, 2.5, big, 3.5, 2.4, 6.0]);
    assert_eq!(robot.qd_max(), &[2.5, 2.5, 3.0, 6.0, 6.0, 9.0]);
    // Every link below the base carries its mass, side branches included.
    let total = 30.0 + 21.0 + 4.0 + 0.4 + 18.0 + 0.7 + 6.5 + 2.5 + 0.6;
    assert!((robot.total_mass() - total).abs() < 1e-12);
    // The link without <inertial> (flange) is in a body that has one: dynamics are fine.
    robot.check_dynamics().unwrap();
}

#[test]
fn awkward_fk_and_jacobian_agree_with_the_files_own_transforms() {
    let robot = awkward();
    let reference = UrdfReference::new(AWKWARD, "world_base", AWKWARD_CHAIN);
    let mut rng = Rng(64);
    for _ in 0..100 {
        let q = rng.vector6(3.0);
        let want = reference.pose(&q, "tip");
        let got = robot.fk(&q);
        assert!((want.translation.vector - got.translation.vector).amax() < 1e-12);
        assert!((want.rotation.to_rotation_matrix().matrix() - got.rotation.matrix()).amax() < 1e-12);
        // The Jacobian against finite differences of the reference's tip pose.
        let j = robot.jacobian(&q);
        let h = 1e-6;
        for k in 0..6 {
            let mut e = Vector6::zeros();
            e[k] = h;
            let (p, m) = (reference.pose(&(q + e), "tip"), reference.pose(&(q - e), "tip"));
            let v = (p.translation.vector - m.translation.vector) / (2.0 * h);
            let w = (p.rotation * m.rotation.inverse()).scaled_axis() / (2.0 * h);
            assert!((j.fixed_view::<3, 1>(0, k) - w).amax() < 1e-8, "ω column {k}");
            assert!((j.fixed_view::<3, 1>(3, k) - v).amax() < 1e-8, "v column {k}");
        }
    }
}

#[test]
fn awkward_dynamics_agree_with_the_link_by_link_lagrangian() {
    let robot = awkward();
    let reference = UrdfReference::new(AWKWARD, "world_base", AWKWARD_CHAIN);
    let mut rng = Rng(65);
    for _ in 0..10 {
        let (q, qd, qdd) = (rng.vector6(3.0), rng.vector6(2.0), rng.vector6(5.0));
        let z = Vector6::zeros();
        assert!(rel(&robot.rnea(&q, &z, &z), &reference.gravity_torque(&q)) < 1e-7);
        let m_qdd = robot.rnea(&q, &z, &qdd) - robot.rnea(&q, &z, &z);
        assert!(rel(&m_qdd, &(reference.mass_matrix(&q) * qdd)) < 1e-7);
        let tau = robot.rnea(&q, &qd, &qdd);
        let expected = reference.lagrange_torque(&q, &qd, &qdd, 1e-4);
        assert!(rel(&tau, &expected) < 1e-5, "{tau} vs {expected}");
        // The report's recursion, the fast one and the frame-based Lagrangian of m16ib_checks agree.
        assert!(rel(&m16ib_core::dynamics::rnea::rnea(&robot, &q, &qd, &qdd), &tau) < 1e-12);
        assert!(rel(&robot.inverse_dynamics(&q, &qd, &qdd).tau, &tau) < 1e-12);
        assert!(rel(&lagrange_torque(&robot, &q, &qd, &qdd), &tau) < 1e-6);
    }
}

#[test]
fn awkward_power_balances_the_rate_of_the_references_energy() {
    let robot = awkward();
    let reference = UrdfReference::new(AWKWARD, "world_base", AWKWARD_CHAIN);
    let mut rng = Rng(66);
    let (a, b, w, phi) = (rng.vector6(1.0), rng.vector6(0.5), rng.vector6(3.0), rng.vector6(3.0));
    let state = |t: f64| {
        let s = (w * t + phi).map(f64::sin);
        let c = (w * t + phi).map(f64::cos);
        (
            a + b.component_mul(&s),
            b.component_mul(&w).component_mul(&c),
            -b.component_mul(&w).component_mul(&w).component_mul(&s),
        )
    };
    let energy = |t: f64| {
        let (q, qd, _) = state(t);
        reference.kinetic_energy(&q, &qd) + reference.potential_energy(&q)
    };
    for k in 0..8 {
        let t = 0.15 * k as f64;
        let (q, qd, qdd) = state(t);
        let power = robot.rnea(&q, &qd, &qdd).dot(&qd);
        let h = 1e-3;
        let de = (energy(t - 2.0 * h) - 8.0 * energy(t - h) + 8.0 * energy(t + h) - energy(t + 2.0 * h)) / (12.0 * h);
        assert!((power - de).abs() < 1e-5 * (1.0 + power.abs()), "t = {t}: τ·θ̇ = {power}, dE/dt = {de}");
    }
}

#[test]
fn file_order_and_axis_length_do_not_matter() {
    let robot = awkward();
    // The same file with its elements in reverse order and an axis given at another length.
    let body = AWKWARD.split_once("<robot name=\"awkward\">").unwrap().1.split_once("</robot>").unwrap().0;
    let mut elements: Vec<String> = Vec::new();
    for line in body.lines() {
        let start = line.trim_start().starts_with("<link") || line.trim_start().starts_with("<joint");
        if start || elements.is_empty() {
            elements.push(String::new());
        }
        elements.last_mut().unwrap().push_str(line);
        elements.last_mut().unwrap().push('\n');
    }
    elements.reverse();
    let reversed =
        format!("<robot name=\"awkward\">\n{}</robot>\n", elements.concat()).replace("0 0.6 0.8", "0 1.2 1.6");
    assert_ne!(reversed, AWKWARD);
    let other = Robot::from_urdf_str(&reversed, None, None, none()).unwrap();
    assert_eq!(other.names(), robot.names());
    let mut rng = Rng(67);
    for _ in 0..50 {
        let (q, qd, qdd) = (rng.vector6(3.0), rng.vector6(2.0), rng.vector6(5.0));
        assert!((other.fk(&q).to_homogeneous() - robot.fk(&q).to_homogeneous()).amax() < 1e-14);
        assert!(rel(&other.rnea(&q, &qd, &qdd), &robot.rnea(&q, &qd, &qdd)) < 1e-13);
    }
}

#[test]
fn ik_round_trips_on_the_awkward_arm() {
    let robot = awkward();
    let mut rng = Rng(68);
    let mut solved = 0;
    for _ in 0..100 {
        let q = rng.joints(&robot, 0.5);
        let sv = robot.jacobian(&q).singular_values();
        if sv.min() / sv.max() < 0.02 {
            continue;
        }
        let target = robot.fk(&q);
        let sol = robot.ik(&target, &(q + rng.vector6(0.03)), &IkOptions::default()).unwrap();
        let (d_o, d_p) = pose_error(&robot.fk(&sol.q), &target);
        assert!(d_p.norm() < 1e-11 && d_o.norm() < 1e-11);
        assert!((sol.q - q).amax() < 1e-8, "{} vs {q}", sol.q);
        solved += 1;
    }
    assert!(solved > 50, "only {solved} poses tried");
}

#[test]
fn the_exported_awkward_arm_reads_back_as_the_same_robot() {
    // A loaded chain exports in m16ib's normal form (axes z, bodies lumped) and reloads identically.
    let robot = Robot::from_urdf_str(AWKWARD, None, None, Payload::point(1.5).unwrap()).unwrap();
    let back = Robot::from_urdf_str(&to_urdf_string(&robot), None, None, none()).unwrap();
    assert_eq!(back.names(), robot.names());
    assert_eq!(back.continuous(), robot.continuous());
    let mut rng = Rng(69);
    for _ in 0..50 {
        let (q, qd, qdd) = (rng.vector6(3.0), rng.vector6(2.0), rng.vector6(5.0));
        assert!((back.fk(&q).to_homogeneous() - robot.fk(&q).to_homogeneous()).amax() < 1e-12);
        assert!(rel(&back.rnea(&q, &qd, &qdd), &robot.rnea(&q, &qd, &qdd)) < 1e-12);
    }
}

/// ROS-Industrial's description, from ../shared/testdata, or None (with a message).
fn ros_industrial() -> Option<(String, Robot)> {
    let Some(path) = shared_testdata("fanuc_m16ib20.urdf") else {
        eprintln!("skipped: ../shared/testdata/fanuc_m16ib20.urdf is absent");
        return None;
    };
    let xml = std::fs::read_to_string(&path).unwrap();
    Some((xml, Robot::from_urdf_file(&path, None, None, none()).unwrap()))
}

#[test]
#[allow(clippy::approx_constant, reason = "-1.5708 is the number the ROS-Industrial file writes, not π/2")]
fn ros_industrial_fk_matches_hand_computed_poses() {
    let Some((_, robot)) = ros_industrial() else { return };
    assert_eq!(robot.names().base, "base_link");
    assert_eq!(robot.names().tip, "tool0");
    assert_eq!(robot.names().joints, CHAIN.map(String::from));
    assert_eq!(robot.q_min()[1], -1.5708);
    assert_eq!(robot.q_max()[2], 5.0615);
    assert_eq!(robot.qd_max()[5], 9.0757);
    // From the file's origins: joint_1 at z 0.525, joint_2 0.150 along x, joint_3 0.770 up,
    // joint_4 0.100 up, joint_5 0.740 along x, joint_6 0.100 along x; tool0 is the flange
    // turned by rpy (π, −π/2, 0): x_tool = up, y_tool = −y, z_tool = +x (out of the flange).
    let tool0_at_zero = Matrix3::new(0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 1.0, 0.0, 0.0);
    let h = std::f64::consts::FRAC_PI_2;
    let cases = [
        // θ = 0: the arm upright, forearm forward.
        ([0.0; 6], Vector3::new(0.99, 0.0, 1.395), tool0_at_zero),
        // θ1 = 90°: the same pose turned about z onto +y; the tool axes turn with it.
        (
            [h, 0.0, 0.0, 0.0, 0.0, 0.0],
            Vector3::new(0.0, 0.99, 1.395),
            Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0),
        ),
        // θ2 = 90° about +y: the upper arm forward (0.15 + 0.77 + 0.1), the forearm down (0.525 − 0.74 − 0.1).
        (
            [0.0, h, 0.0, 0.0, 0.0, 0.0],
            Vector3::new(1.02, 0.0, -0.315),
            Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0),
        ),
        // θ3 = 90° about −y at the elbow (0.15, 0, 1.295): the 0.1 offset turns back (−x),
        // the forearm and flange (0.74 + 0.1) point up.
        (
            [0.0, 0.0, h, 0.0, 0.0, 0.0],
            Vector3::new(0.05, 0.0, 2.135),
            Matrix3::new(-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0),
        ),
        // θ5 = 90° about −y: the flange points up from the wrist centre (0.89, 0, 1.395).
        (
            [0.0, 0.0, 0.0, 0.0, h, 0.0],
            Vector3::new(0.89, 0.0, 1.495),
            Matrix3::new(-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0),
        ),
        // θ4 = θ6 = 90° about −x: orientation only; rolls of the forearm and the flange add up.
        (
            [0.0, 0.0, 0.0, h, 0.0, h],
            Vector3::new(0.99, 0.0, 1.395),
            Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0),
        ),
    ];
    for (q, p, r) in cases {
        let f = robot.fk(&Vector6::from(q));
        assert!((f.translation.vector - p).amax() < 1e-12, "θ = {q:?}: {}", f.translation.vector);
        assert!((f.rotation.matrix() - r).amax() < 1e-12, "θ = {q:?}: {}", f.rotation.matrix());
    }
}

#[test]
fn ros_industrial_loads_for_kinematics_but_names_the_links_without_inertia() {
    let Some((xml, robot)) = ros_industrial() else { return };
    match robot.check_dynamics() {
        Err(Error::MissingInertia { robot: name, links }) => {
            assert_eq!(name, "fanuc_m16ib20");
            assert_eq!(links, ["link_1", "link_2", "link_3", "link_4", "link_5", "link_6", "flange", "tool0"]);
        }
        other => panic!("expected MissingInertia, got {other:?}"),
    }
    let message = robot.check_dynamics().unwrap_err().to_string();
    assert!(message.contains("'link_1'") && message.contains("<inertial>"), "{message}");
    // lift refuses before any IK.
    let err = m16ib_core::jobs::lift::lift(&robot, &Default::default()).unwrap_err();
    assert!(matches!(err, Error::MissingInertia { .. }), "{err:?}");
    // FK agrees with the reference, and IK round-trips.
    let reference = UrdfReference::new(&xml, "base_link", CHAIN);
    let mut rng = Rng(70);
    for _ in 0..50 {
        let q = rng.joints(&robot, 0.8);
        let (want, got) = (reference.pose(&q, "tool0"), robot.fk(&q));
        assert!((want.translation.vector - got.translation.vector).amax() < 1e-12);
        assert!((want.rotation.to_rotation_matrix().matrix() - got.rotation.matrix()).amax() < 1e-12);
        let sv = robot.jacobian(&q).singular_values();
        if sv.min() / sv.max() > 0.02 {
            let sol = robot.ik(&got, &(q + rng.vector6(0.03)), &IkOptions::default()).unwrap();
            assert!((sol.q - q).amax() < 1e-8);
        }
    }
}

/// The error of loading `xml` (from the string, default base and tip).
#[track_caller]
fn load_error(xml: &str, base: Option<&str>, tip: Option<&str>) -> (String, String) {
    match Robot::from_urdf_str(xml, base, tip, none()) {
        Err(Error::Urdf { file: None, element, problem }) => (element, problem),
        other => panic!("expected a URDF error, got {other:?}"),
    }
}

fn assert_mentions(got: (String, String), element: &str, words: &[&str]) {
    assert_eq!(got.0, element, "{got:?}");
    for w in words {
        assert!(got.1.contains(w), "{got:?} does not mention {w:?}");
    }
}

#[test]
fn bad_files_give_errors_naming_the_element_and_the_problem() {
    let good = to_urdf_string(&Robot::m16ib(0.0));
    let joint3 = r#"<joint name="joint_3" type="revolute">"#;
    assert!(good.contains(joint3));

    // Malformed XML, and XML that is no robot.
    assert_mentions(load_error("<robot name=\"x\"><link name=\"a\"></robot>", None, None), "XML", &["malformed"]);
    assert_mentions(load_error("", None, None), "XML", &["malformed"]);
    assert_mentions(load_error("<model name=\"x\"/>", None, None), "XML", &["<model>", "<robot>"]);
    assert_mentions(load_error(&good.replace("<parent link=\"link_2\"/>", ""), None, None), "XML", &["parent"]);
    // No path from base to tip; unknown links.
    assert_mentions(
        load_error(&good, Some("link_3"), Some("link_1")),
        "chain",
        &["no path", "'link_1' is not below 'link_3'"],
    );
    assert_mentions(load_error(&good, Some("link_9"), None), "base link 'link_9'", &["not found", "'link_3'"]);
    assert_mentions(load_error(&good, None, Some("tool9")), "tip link 'tool9'", &["not found"]);
    let dangling = good.replace("<child link=\"link_4\"/>", "<child link=\"link_44\"/>");
    assert_mentions(load_error(&dangling, None, None), "joint 'joint_4'", &["child link 'link_44' is not defined"]);
    // 5 or 7 joints.
    assert_mentions(load_error(&good, None, Some("link_5")), "chain", &["has 5 revolute", "'joint_5'", "exactly 6"]);
    let seven = good.replace(
        "</robot>",
        r#"<joint name="joint_7" type="continuous"><parent link="tool0"/><child link="tool1"/><axis xyz="0 0 1"/></joint>
<link name="tool1"/></robot>"#,
    );
    assert_mentions(load_error(&seven, None, None), "chain", &["has 7 revolute", "'joint_7'"]);
    // A prismatic (or other non-revolute) joint in the chain.
    let prismatic = good.replace(joint3, r#"<joint name="joint_3" type="prismatic">"#);
    assert_mentions(load_error(&prismatic, None, None), "joint 'joint_3'", &["prismatic"]);
    let floating = good.replace(joint3, r#"<joint name="joint_3" type="floating">"#);
    assert_mentions(load_error(&floating, None, None), "joint 'joint_3'", &["floating"]);
    // NaN and infinite numbers, zero axes, negative masses.
    let nan_origin = good.replace(r#"<origin xyz="0.77 0 0" rpy="0 0 0"/>"#, r#"<origin xyz="NaN 0 0" rpy="0 0 0"/>"#);
    assert!(nan_origin != good);
    assert_mentions(load_error(&nan_origin, None, None), "joint 'joint_3'", &["finite"]);
    let nan_axis = good.replacen(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 nan 1"/>"#, 2);
    assert_mentions(load_error(&nan_axis, None, None), "joint 'joint_1'", &["<axis>"]);
    let zero_axis = good.replacen(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 0"/>"#, 1);
    assert_mentions(load_error(&zero_axis, None, None), "joint 'joint_1'", &["<axis>", "non-zero"]);
    let nan_mass = good.replace(r#"<mass value="27"/>"#, r#"<mass value="nan"/>"#);
    assert!(nan_mass != good);
    assert_mentions(load_error(&nan_mass, None, None), "link 'link_2'", &["finite"]);
    let inf_inertia = good.replace(r#"ixx="3.1""#, r#"ixx="inf""#);
    assert!(inf_inertia != good);
    assert_mentions(load_error(&inf_inertia, None, None), "link 'link_1'", &["finite"]);
    let negative = good.replace(r#"<mass value="27"/>"#, r#"<mass value="-27"/>"#);
    assert!(negative != good);
    assert_mentions(load_error(&negative, None, None), "link 'link_2'", &["negative"]);
    let nan_limit = good.replacen(r#"lower="-2.181661564992912""#, r#"lower="nan""#, 1);
    assert!(nan_limit != good);
    assert_mentions(load_error(&nan_limit, None, None), "joint 'joint_2'", &["<limit>"]);
    // A revolute joint without its <limit>; a link that is the child of two joints; two roots.
    let start = good.find(joint3).unwrap();
    let limit = start + good[start..].find("<limit").unwrap();
    let end = limit + good[limit..].find("/>").unwrap() + 2;
    let no_limit = format!("{}{}", &good[..limit], &good[end..]);
    assert_mentions(load_error(&no_limit, None, None), "joint 'joint_3'", &["lower < upper", "continuous"]);
    let twice = good.replace("<child link=\"link_4\"/>", "<child link=\"link_3\"/>");
    assert_mentions(load_error(&twice, None, None), "link 'link_3'", &["two joints", "tree"]);
    let two_roots = good.replace("</robot>", "<link name=\"stray\"/></robot>");
    assert_mentions(load_error(&two_roots, None, None), "chain", &["several root links", "'stray'"]);
    assert!(Robot::from_urdf_str(&two_roots, Some("base_link"), None, none()).is_ok());
    // Two leaves behind six joints: the tip must be named.
    let two_tips = good.replace(
        "</robot>",
        r#"<joint name="camera_mount" type="fixed"><parent link="link_6"/><child link="camera"/></joint><link name="camera"/></robot>"#,
    );
    // ROS-Industrial's tool0 wins a tie; without it the tip must be named.
    assert_eq!(Robot::from_urdf_str(&two_tips, None, None, none()).unwrap().names().tip, "tool0");
    let two_tips = two_tips.replace("tool0", "flange_frame");
    assert_mentions(
        load_error(&two_tips, None, None),
        "chain",
        &["several links could be the tip", "'camera'", "'flange_frame'"],
    );
    assert_eq!(Robot::from_urdf_str(&two_tips, None, Some("camera"), none()).unwrap().names().tip, "camera");
}

#[test]
fn a_missing_file_is_an_io_error_naming_it() {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("no-such-robot.urdf");
    match Robot::from_urdf_file(&path, None, None, none()) {
        Err(e @ Error::Io { .. }) => assert!(e.to_string().contains("no-such-robot.urdf"), "{e}"),
        other => panic!("expected an Io error, got {other:?}"),
    }
    // A file's URDF errors name the file.
    let bad = path.with_file_name("bad-robot.urdf");
    std::fs::write(&bad, "<robot name=\"x\">").unwrap();
    let e = Robot::from_urdf_file(&bad, None, None, none()).unwrap_err();
    assert!(matches!(&e, Error::Urdf { file: Some(f), .. } if *f == bad), "{e:?}");
    assert!(e.to_string().contains("bad-robot.urdf"), "{e}");
}

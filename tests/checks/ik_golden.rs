//! The closed-form IK against an independent implementation, rs-opw-kinematics
//! (crates.io, a dev-dependency), called here directly.
//!
//! - ROS-Industrial's M-16iB (its URDF in ../shared/testdata, skipped with a message
//!   when absent) with its OPW parameters, in the file's own joint convention:
//!   a1 0.15, a2 −0.10, b 0, c1 0.525, c2 0.77, c3 0.74, c4 0.10, offsets
//!   [0, 0, −90°, 0, 0, 180°], signs [1, 1, −1, −1, −1, −1].
//! - The report's DH model with the same parameters but a2 = +0.10: its elbow offset
//!   lies on the other side of the forearm (the forearm leaves the 0.1 m offset at
//!   −90° about J2's axis where the real arm's leaves at +90°, a mirror image no joint
//!   offset undoes; the FK search below finds no map for a2 = −0.10). Its solutions are
//!   mapped to the DH joints by a map found here from forward kinematics alone.
//!
//! The configuration letters are checked against the rules of `configuration.rs`
//! evaluated on the FK frames, N / F against the sign of rs-opw-kinematics' J5.

use std::f64::consts::{FRAC_PI_2, PI};

use m16ib_checks::{shared_testdata, Rng};
use m16ib_core::kinematics::configuration::wrap;
use m16ib_core::kinematics::ik_closed::ClosedSolution;
use m16ib_core::math::pose::pose;
use m16ib_core::{Payload, Pose, Robot};
use nalgebra::{Matrix3, Vector3, Vector6};
use rs_opw_kinematics::kinematic_traits::Kinematics as _;
use rs_opw_kinematics::kinematics_impl::OPWKinematics;
use rs_opw_kinematics::parameters::opw_kinematics::Parameters;

/// Those OPW parameters, with the elbow offset a2 given.
fn opw_with(a2: f64) -> OPWKinematics {
    OPWKinematics::new(Parameters {
        a1: 0.15,
        a2,
        b: 0.0,
        c1: 0.525,
        c2: 0.77,
        c3: 0.74,
        c4: 0.10,
        offsets: [0.0, 0.0, -FRAC_PI_2, 0.0, 0.0, PI],
        sign_corrections: [1, 1, -1, -1, -1, -1],
        ..Parameters::new()
    })
}

/// ROS-Industrial's M-16iB.
fn opw() -> OPWKinematics {
    opw_with(-0.10)
}

/// rs-opw-kinematics' pose as ours.
fn from_opw(p: &rs_opw_kinematics::kinematic_traits::Pose) -> Pose {
    let r = rs_opw_kinematics::glam::DMat3::from_quat(p.rotation).to_cols_array();
    pose(Matrix3::from_column_slice(&r), Vector3::new(p.translation.x, p.translation.y, p.translation.z))
}

/// Ours as rs-opw-kinematics'.
fn to_opw(p: &Pose) -> rs_opw_kinematics::kinematic_traits::Pose {
    use rs_opw_kinematics::glam::{DMat3, DQuat, DVec3};
    let m = p.rotation.matrix();
    let r = DMat3::from_cols_array(&[
        m[(0, 0)],
        m[(1, 0)],
        m[(2, 0)],
        m[(0, 1)],
        m[(1, 1)],
        m[(2, 1)],
        m[(0, 2)],
        m[(1, 2)],
        m[(2, 2)],
    ]);
    let t = p.translation.vector;
    rs_opw_kinematics::kinematic_traits::Pose::from_parts(DVec3::new(t.x, t.y, t.z), DQuat::from_mat3(&r))
}

/// ROS-Industrial's joints → the report's DH joints, θ_dh = s θ_ros + o, and the
/// constant turn of the DH flange frame in tool0: Q_dh = Q_tool0 R.
struct Map {
    s: [f64; 6],
    o: [f64; 6],
    r: Matrix3<f64>,
}

impl Map {
    fn dh(&self, q: &Vector6<f64>) -> Vector6<f64> {
        Vector6::from_fn(|i, _| self.s[i] * q[i] + self.o[i])
    }

    fn pose(&self, p: &Pose) -> Pose {
        pose(p.rotation.matrix() * self.r, p.translation.vector)
    }
}

/// The map from FK alone: J1 and J2 by hand from the two chains at θ = 0 (the same J1;
/// the DH upper arm lies along x, so its J2 is the other's −90°), J3–J6 the only choice
/// among sign flips and quarter turns for which the flanges coincide and Q_oursᵀ Q_dh is
/// the same at every θ. `None` when there is none.
fn find_map(dh: &Robot, opw: &OPWKinematics) -> Option<Map> {
    let mut rng = Rng(11);
    let samples: Vec<Vector6<f64>> = (0..20).map(|_| rng.vector6(2.5)).collect();
    let quarters = [0.0, FRAC_PI_2, PI, -FRAC_PI_2];
    let mut found = vec![];
    for code in 0..1024 {
        let pick = |j: usize| {
            let c = code >> (3 * j) & 7;
            (if c & 1 == 0 { 1.0 } else { -1.0 }, quarters[c >> 1])
        };
        // J6's offset turns the flange frame only: R takes it.
        let ((s3, o3), (s4, o4), (s5, o5), (s6, o6)) = (pick(0), pick(1), pick(2), (pick(3).0, 0.0));
        let map = Map { s: [1.0, 1.0, s3, s4, s5, s6], o: [0.0, -FRAC_PI_2, o3, o4, o5, o6], r: Matrix3::identity() };
        let rel = |q: &Vector6<f64>| {
            let (a, b) = (from_opw(&opw.forward(&(*q).into())), dh.fk(&map.dh(q)));
            (
                (a.translation.vector - b.translation.vector).amax(),
                a.rotation.matrix().transpose() * b.rotation.matrix(),
            )
        };
        let (_, r0) = rel(&samples[0]);
        if samples.iter().all(|q| {
            let (dp, r) = rel(q);
            dp < 1e-12 && (r - r0).amax() < 1e-12
        }) {
            found.push(Map { r: r0, ..map });
        }
    }
    // FK cannot tell J4 from J4 + π with J5 negated (and J6 turned by π, which R takes): the
    // documented choice is the J4 zero nearer the model's own.
    let least = found.iter().map(|m| m.o[3].abs()).fold(f64::INFINITY, f64::min);
    found.retain(|m| m.o[3].abs() == least);
    assert!(found.len() <= 1, "the joint map is not unique among the quarter turns");
    found.pop()
}

#[test]
fn the_report_model_is_the_mirror_of_the_real_elbow_offset() {
    let robot = Robot::m16ib(0.0);
    assert!(find_map(&robot, &opw()).is_none(), "a2 = -0.10 maps onto the report's DH model");
    assert!(find_map(&robot, &opw_with(0.10)).is_some());
}

/// The smallest per-joint gap (modulo whole turns) between `q` and one of `sols`.
fn nearest(sols: &[ClosedSolution], q: &Vector6<f64>) -> f64 {
    sols.iter().map(|s| (0..6).map(|i| wrap(s.q[i] - q[i]).abs()).fold(0.0, f64::max)).fold(f64::INFINITY, f64::min)
}

#[test]
fn every_rs_opw_kinematics_solution_is_found_in_the_report_convention() {
    let (robot, opw) = (Robot::m16ib(0.0), opw_with(0.10));
    let map = find_map(&robot, &opw).unwrap();
    let mut rng = Rng(12);
    let (mut poses, mut solutions) = (0, 0);
    for _ in 0..500 {
        let target = opw.forward(&rng.vector6(PI).into());
        let golden = opw.inverse(&target);
        let ours = robot.ik_all(&map.pose(&from_opw(&target))).unwrap();
        assert_eq!(ours.len(), golden.len(), "{target:?}");
        for g in &golden {
            let q = map.dh(&Vector6::from(*g));
            assert!(nearest(&ours, &q) < 1e-9, "rs-opw-kinematics' {g:?} (DH {q}) not among {ours:?}");
            let twin = ours.iter().find(|s| nearest(&[**s], &q) < 1e-9).unwrap();
            // N / F is the sign of J5 in the FANUC convention of rs-opw-kinematics' parameters.
            assert_eq!(twin.configuration.flip, g[4] < 0.0, "{g:?}: {twin:?}");
            assert_eq!((twin.configuration.up, twin.configuration.top), letters_from_frames(&robot, &twin.q));
        }
        poses += 1;
        solutions += golden.len();
    }
    assert!(solutions > 7 * poses, "{solutions} solutions for {poses} poses");
}

#[test]
fn the_ros_industrial_urdf_is_solved_in_its_own_convention() {
    let Some(path) = shared_testdata("fanuc_m16ib20.urdf") else {
        eprintln!("skipped: ../shared/testdata/fanuc_m16ib20.urdf is absent");
        return;
    };
    let urdf = Robot::from_urdf_file(&path, None, None, Payload::point(0.0).unwrap()).unwrap();
    let opw = opw();
    let mut rng = Rng(13);
    for _ in 0..2000 {
        let q = rng.vector6(2.4);
        let target = urdf.fk(&q);
        // rs-opw-kinematics' FK is the file's: the parameters describe this file.
        assert!((from_opw(&opw.forward(&q.into())).to_homogeneous() - target.to_homogeneous()).amax() < 1e-12);
        let ours = urdf.ik_all(&target).unwrap();
        let golden = opw.inverse(&to_opw(&target));
        assert_eq!(ours.len(), golden.len());
        for g in &golden {
            assert!(nearest(&ours, &Vector6::from(*g)) < 1e-9, "{g:?} not among {ours:?}");
        }
        for s in &ours {
            assert!((urdf.fk(&s.q).to_homogeneous() - target.to_homogeneous()).amax() < 1e-10);
            // N / F is the sign of the file's joint_5 (FANUC's J5).
            assert_eq!(s.configuration.flip, s.q[4] < 0.0, "{s:?}");
            assert_eq!((s.configuration.up, s.configuration.top), letters_from_frames(&urdf, &s.q), "{s:?}");
        }
    }
}

/// U / D and T / B by the rules of configuration.rs, from the FK frames: the J1, J2 and J3
/// axes' origins O_1, O_2, O_3 and the wrist centre O_5 (where axes 4, 5 and 6 meet) of
/// either chain, up along the base's z.
fn letters_from_frames(robot: &Robot, q: &Vector6<f64>) -> (bool, bool) {
    let f = m16ib_core::kinematics::fk::frames(robot, q);
    let o = |i: usize| f[i].translation.vector;
    let mut x_a = o(1) - o(0);
    x_a.z = 0.0;
    let x_a = x_a.normalize();
    let top = (o(4) - o(0)).dot(&x_a) >= 0.0;
    let planar = |v: Vector3<f64>| (v.dot(&x_a), v.z);
    let (d, e) = (planar(o(4) - o(1)), planar(o(2) - o(1)));
    let sigma = if top { 1.0 } else { -1.0 };
    (sigma * (d.0 * e.1 - d.1 * e.0) >= 0.0, top)
}

#[test]
fn the_opw_parameters_derived_from_the_models() {
    let check = |robot: &Robot, a2: f64| {
        let p = robot.opw().unwrap().parameters().unwrap();
        let lengths = [p.a1, p.a2, p.b, p.c1, p.c2, p.c3, p.c4];
        let want = [0.15, a2, 0.0, 0.525, 0.77, 0.74, 0.10];
        assert!(lengths.iter().zip(want).all(|(x, y)| (x - y).abs() < 1e-12), "{p:?}");
        p
    };
    // The report's DH model: the mirrored elbow (a2 = +0.10); its offsets and signs make
    // rs-opw-kinematics' FK equal to the model's.
    let dh = Robot::m16ib(0.0);
    let p = check(&dh, 0.10);
    let theirs = OPWKinematics::new(Parameters {
        a1: p.a1,
        a2: p.a2,
        b: p.b,
        c1: p.c1,
        c2: p.c2,
        c3: p.c3,
        c4: p.c4,
        offsets: p.offsets,
        sign_corrections: p.signs.map(|s| s as i8),
        ..Parameters::new()
    });
    let mut rng = Rng(14);
    for _ in 0..200 {
        let q = rng.vector6(3.0);
        let (a, b) = (from_opw(&theirs.forward(&q.into())), dh.fk(&q));
        assert!((a.to_homogeneous() - b.to_homogeneous()).amax() < 1e-12, "{q}");
    }
    let Some(path) = shared_testdata("fanuc_m16ib20.urdf") else {
        eprintln!("skipped the URDF: ../shared/testdata/fanuc_m16ib20.urdf is absent");
        return;
    };
    let urdf = Robot::from_urdf_file(&path, None, None, Payload::point(0.0).unwrap()).unwrap();
    let p = check(&urdf, -0.10);
    // The joint offsets and signs of ROS-Industrial's file.
    let offsets = [0.0, 0.0, -FRAC_PI_2, 0.0, 0.0, PI];
    assert!(p.offsets.iter().zip(offsets).all(|(x, y)| wrap(x - y).abs() < 1e-12), "{p:?}");
    assert_eq!(p.signs, [1.0, 1.0, -1.0, -1.0, -1.0, -1.0]);
}

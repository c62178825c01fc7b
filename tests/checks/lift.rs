//! The report's job end to end: the path, the joint branch, the exact rates.

use m16ib_core::jobs::lift::{lift, LiftSpec};
use m16ib_core::kinematics::ik::IkOptions;
use m16ib_core::kinematics::rates::RateMethod;
use m16ib_core::math::pose::pose_error;
use m16ib_core::timing::path::LinePath;
use m16ib_core::{Error, Robot};
use nalgebra::{Vector3, Vector6};

fn report() -> (Robot, LiftSpec, m16ib_core::Trajectory) {
    let robot = Robot::m16ib(2.0);
    let spec = LiftSpec::default();
    let traj = lift(&robot, &spec).unwrap();
    (robot, spec, traj)
}

#[test]
fn the_report_path_has_251_points_at_k_dt() {
    let (_, _, traj) = report();
    assert_eq!(traj.len(), 251);
    for (k, t) in traj.t.iter().enumerate() {
        assert_eq!(*t, k as f64 * 0.04);
    }
    assert!((traj.t[250] - 10.0).abs() < 1e-12);
}

#[test]
fn every_sample_lies_on_the_path() {
    let (robot, spec, traj) = report();
    for k in 0..traj.len() {
        let want = spec.path.sample(traj.t[k]).pose;
        let (d_o, d_p) = pose_error(&robot.fk(&traj.q[k]), &want);
        assert!(d_p.norm() < 1e-9 && d_o.norm() < 1e-9, "k = {k}: {} m, {} rad", d_p.norm(), d_o.norm());
    }
    // The path itself: x, y fixed, z from 0.38 m to 0.58 m.
    let p_end = robot.fk(&traj.q[250]).translation.vector;
    assert!((p_end - Vector3::new(-0.2, 0.6, 0.58)).norm() < 1e-9);
}

#[test]
fn the_first_point_is_on_the_report_joint_branch() {
    // docs/annex-defects.md §7: the IK from the Annex's t0 converges here.
    let (_, _, traj) = report();
    let expected = [1.951303, -0.883050, -2.258168, -2.761086, 1.571145, -3.141453];
    for (i, e) in expected.iter().enumerate() {
        assert!((traj.q[0][i] - e).abs() < 1e-6, "q{} = {}", i + 1, traj.q[0][i]);
    }
}

#[test]
fn warm_started_points_take_few_iterations() {
    let (_, _, traj) = report();
    assert!(traj.ik_iterations.iter().all(|&n| n <= 4), "{:?}", traj.ik_iterations);
}

#[test]
fn exact_rates_match_differences_of_independent_ik_solutions() {
    let (robot, spec, traj) = report();
    let opts = IkOptions::default();
    let solve = |t: f64, q0: &Vector6<f64>| robot.ik(&spec.path.sample(t).pose, q0, &opts).unwrap().q;
    let h = 1e-3;
    for k in (5..traj.len() - 5).step_by(7) {
        let t = traj.t[k];
        let (qm, q0, qp) = (solve(t - h, &traj.q[k]), solve(t, &traj.q[k]), solve(t + h, &traj.q[k]));
        let qd = (qp - qm) / (2.0 * h);
        let qdd = (qp - 2.0 * q0 + qm) / (h * h);
        assert!((traj.qd[k] - qd).amax() < 1e-8, "k = {k}: {} vs {}", traj.qd[k], qd);
        assert!((traj.qdd[k] - qdd).amax() < 1e-5, "k = {k}: {} vs {}", traj.qdd[k], qdd);
    }
    // At rest at both ends.
    for k in [0, traj.len() - 1] {
        assert!(traj.qd[k].amax() < 1e-12 && traj.qdd[k].amax() < 1e-12);
    }
}

#[test]
fn exact_rates_reproduce_the_task_twist() {
    let (robot, spec, traj) = report();
    for k in 0..traj.len() {
        let s = spec.path.sample(traj.t[k]);
        let twist = robot.jacobian(&traj.q[k]) * traj.qd[k];
        assert!((twist - s.xd).amax() < 1e-12);
    }
}

#[test]
fn finite_difference_rates_lag_the_exact_ones() {
    let robot = Robot::m16ib(2.0);
    let exact = lift(&robot, &LiftSpec::default()).unwrap();
    let fd = lift(&robot, &LiftSpec { rates: RateMethod::FiniteDifference, ..Default::default() }).unwrap();
    let filtered =
        lift(&robot, &LiftSpec { rates: RateMethod::FiniteDifferenceFiltered, ..Default::default() }).unwrap();
    // The same IK solutions (the warm starts differ, so to the IK tolerance).
    assert!(fd.q.iter().zip(&exact.q).all(|(a, b)| (a - b).amax() < 1e-11));
    for k in 1..exact.len() {
        // A backward difference is the central difference at t_k − dt/2.
        let mid = (exact.qd[k] + exact.qd[k - 1]) / 2.0;
        assert!((fd.qd[k] - mid).amax() < 1e-5, "k = {k}");
    }
    // The 4-tap moving average of backward differences is (θ_k − θ_{k−4})/(4 dt):
    // the rate two samples earlier.
    let k = 100;
    let lagged = exact.qd[k - 2];
    assert!((filtered.qd[k] - lagged).amax() < 1e-4 * (1.0 + lagged.amax()));
    assert!((filtered.qd[k] - exact.qd[k]).amax() > 1e-4);
}

#[test]
fn a_zero_height_holds_the_start_pose_statically() {
    let robot = Robot::m16ib(2.0);
    let spec = LiftSpec { path: LinePath { height: 0.0, ..Default::default() }, ..Default::default() };
    let traj = lift(&robot, &spec).unwrap();
    let z = Vector6::zeros();
    let tau0 = robot.rnea(&traj.q[0], &z, &z);
    for k in 0..traj.len() {
        assert!(traj.qd[k].amax() < 1e-15 && traj.qdd[k].amax() < 1e-15);
        assert!((traj.tau[k] - tau0).amax() < 1e-9);
    }
}

#[test]
fn other_directions_follow_their_lines() {
    let robot = Robot::m16ib(2.0);
    let path = LinePath {
        direction: Vector3::new(1.0, -1.0, 0.5).normalize(),
        height: 0.15,
        duration: 4.0,
        dt: 0.01,
        ..Default::default()
    };
    let traj = lift(&robot, &LiftSpec { path, ..Default::default() }).unwrap();
    assert_eq!(traj.len(), 401);
    for k in (0..traj.len()).step_by(10) {
        let (d_o, d_p) = pose_error(&robot.fk(&traj.q[k]), &path.sample(traj.t[k]).pose);
        assert!(d_p.norm() < 1e-9 && d_o.norm() < 1e-9);
    }
}

#[test]
fn an_unreachable_height_names_the_failing_point() {
    let robot = Robot::m16ib(2.0);
    let spec = LiftSpec { path: LinePath { height: 5.0, ..Default::default() }, ..Default::default() };
    match lift(&robot, &spec) {
        Err(Error::PathPoint { index, count, t, source }) => {
            assert_eq!(count, 251);
            assert!(index > 0 && (t - index as f64 * 0.04).abs() < 1e-12);
            assert!(matches!(*source, Error::IkNotConverged { .. }), "{source:?}");
            // The point before it was reachable: z of the failing point exceeds the arm's reach.
            let z = spec.path.sample(t).pose.translation.z;
            assert!(z > 1.5, "{z}");
        }
        other => panic!("expected a PathPoint error, got {other:?}"),
    }
}

#[test]
fn bad_path_parameters_are_named() {
    let robot = Robot::m16ib(2.0);
    let name = |path: LinePath| match lift(&robot, &LiftSpec { path, ..Default::default() }) {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    };
    let d = LinePath::default();
    assert_eq!(name(LinePath { height: -0.1, ..d }), "height");
    assert_eq!(name(LinePath { height: f64::NAN, ..d }), "height");
    assert_eq!(name(LinePath { duration: 0.0, ..d }), "time");
    assert_eq!(name(LinePath { duration: f64::INFINITY, ..d }), "time");
    assert_eq!(name(LinePath { dt: 0.0, ..d }), "dt");
    assert_eq!(name(LinePath { dt: 10.0, ..d }), "dt");
    assert_eq!(name(LinePath { dt: 0.03, ..d }), "dt");
    assert_eq!(name(LinePath { dt: 1e-7, ..d }), "dt");
    assert_eq!(name(LinePath { direction: Vector3::new(0.0, 0.0, 2.0), ..d }), "direction");
    assert_eq!(name(LinePath { start: Vector3::new(f64::NAN, 0.0, 0.0), ..d }), "start");
}

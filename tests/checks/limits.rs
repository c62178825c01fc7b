//! Limits: the defaults, the limits file (values, units, refusals by key and
//! line), and the verdict on hand-built and real trajectories.

use m16ib_core::jobs::lift::{lift, LiftSpec};
use m16ib_core::jobs::limits::{check_limits, parse_limits, Limits, Quantity, Violation};
use m16ib_core::jobs::summary::Summary;
use m16ib_core::{Error, Robot, Trajectory};
use nalgebra::Vector6;

fn defaults() -> Limits {
    Limits::from_robot(&Robot::m16ib(2.0))
}

#[test]
fn the_defaults_are_the_reports_ranges_and_the_manuals_speeds() {
    let l = defaults();
    let range = [170.0, 125.0, 230.0, 200.0, 140.0, 450.0];
    let speed = [165.0, 165.0, 175.0, 350.0, 340.0, 520.0];
    for i in 0..6 {
        assert!((l.q_max[i].unwrap().to_degrees() - range[i]).abs() < 1e-12);
        assert!((l.q_min[i].unwrap().to_degrees() + range[i]).abs() < 1e-12);
        assert!((l.qd_max[i].unwrap().to_degrees() - speed[i]).abs() < 1e-12);
    }
    assert_eq!((l.qdd_max, l.tau_max), ([None; 6], [None; 6]));
}

#[test]
fn a_limits_file_overrides_key_by_key_in_the_units_of_its_keys() {
    let text = r#"{
        "comment": ["torques from the motor data sheet", 2024],
        "speed_deg_s": [90, 90, 90, 180, 180, 360],
        "acceleration_deg_s2": [null, 500, null, null, null, null],
        "torque_nm": [600, 1000.5, 400, null, 60, 4e1],
        "angle_max_deg": [170, 125, 230, 200, 140, 90]
    }"#;
    let l = parse_limits(text, defaults()).unwrap();
    assert_eq!(l.qd_max[3], Some(180f64.to_radians()));
    assert_eq!(l.qdd_max, [None, Some(500f64.to_radians()), None, None, None, None]);
    assert_eq!(l.tau_max, [Some(600.0), Some(1000.5), Some(400.0), None, Some(60.0), Some(40.0)]);
    assert_eq!(l.q_max[5], Some(90f64.to_radians()));
    assert_eq!(l.q_min, defaults().q_min, "an absent key keeps its default");
    assert_eq!(parse_limits("{}", defaults()).unwrap(), defaults());
    // null removes a default limit.
    let l = parse_limits(r#"{"angle_min_deg": [null, null, null, null, null, null]}"#, defaults()).unwrap();
    assert_eq!(l.q_min, [None; 6]);
}

#[track_caller]
fn refused(text: &str, line: usize, mention: &[&str]) {
    match parse_limits(text, defaults()) {
        Err(Error::Parse { path: None, line: l, reason }) => {
            assert_eq!(l, line, "{text}: {reason}");
            for m in mention {
                assert!(reason.contains(m), "{text}: {reason:?} does not mention {m:?}");
            }
        }
        other => panic!("{text}: expected a parse error, got {other:?}"),
    }
}

#[test]
fn bad_limits_files_are_refused_by_key_and_line() {
    refused(
        "{\n  \"speed_deg_s\": [1, 2, 3, 4, 5, 6],\n  \"torque\": [1, 2, 3, 4, 5, 6]\n}",
        3,
        &["unknown key `torque`", "torque_nm"],
    );
    refused("{\n  \"torque_nm\": [1, 2, 3, 4, 5]\n}", 2, &["`torque_nm`", "6 entries", "found 5"]);
    refused("{\n  \"torque_nm\": [1, 2, 3, 4, 5, 6, 7]\n}", 2, &["`torque_nm`", "found 7"]);
    refused("{\n  \"torque_nm\": 100\n}", 2, &["`torque_nm`", "an array of 6"]);
    refused("{\n  \"speed_deg_s\": [1, 2,\n 3, \"fast\", 5, 6]\n}", 3, &["`speed_deg_s`", "joint 4", "`\"fast\"`"]);
    refused("{\n  \"speed_deg_s\": [1, 2, 3, -4, 5, 6]\n}", 2, &["`speed_deg_s`", "joint 4", "must be > 0"]);
    refused("{\n  \"torque_nm\": [1, 0, 3, 4, 5, 6]\n}", 2, &["`torque_nm`", "joint 2", "must be > 0"]);
    refused(
        "{\n  \"acceleration_deg_s2\": [1, 2, 3, 4, 5, 1e999]\n}",
        2,
        &["`acceleration_deg_s2`", "joint 6", "finite"],
    );
    refused(
        "{\n  \"angle_max_deg\": [170, -130, 230, 200, 140, 450]\n}",
        2,
        &["angle_min_deg", "joint 2", "not below"],
    );
    // Not JSON, or not an object: serde_json's line and column.
    refused("{\n  \"torque_nm\": [1, 2, 3, 4, 5, 6],\n}", 3, &["not a limits file", "trailing comma", "column"]);
    refused("[1, 2]", 1, &["not a limits file", "expected a JSON object"]);
    refused("", 1, &["not a limits file"]);
    refused("speed_deg_s = [1, 2, 3, 4, 5, 6]", 1, &["not a limits file"]);
}

fn traj(q: Vec<[f64; 6]>, qd: Vec<[f64; 6]>, tau: Vec<[f64; 6]>) -> Trajectory {
    let n = q.len();
    let v = |x: Vec<[f64; 6]>| x.into_iter().map(Vector6::from).collect();
    Trajectory {
        dt: 0.5,
        t: (0..n).map(|k| 0.5 * k as f64).collect(),
        q: v(q),
        qd: v(qd),
        qdd: vec![Vector6::zeros(); n],
        tau: v(tau),
        ..Default::default()
    }
}

#[test]
fn the_verdict_lists_the_worst_sample_of_every_exceeded_limit() {
    let mut limits = Limits::default();
    limits.q_min[0] = Some(-1.0);
    limits.q_max[0] = Some(1.0);
    limits.qd_max[1] = Some(2.0);
    limits.tau_max[5] = Some(100.0);
    let z = [0.0; 6];
    let q = vec![
        [0.5, 0., 0., 0., 0., 0.],
        [1.2, 0., 0., 0., 0., 0.],
        [1.5, 0., 0., 0., 0., 0.],
        [-1.1, 0., 0., 0., 0., 0.],
    ];
    let qd = vec![z, [0., -3.0, 0., 0., 0., 0.], [0., 2.0, 0., 0., 0., 0.], [0., 2.5, 0., 0., 0., 0.]];
    let tau = vec![[0., 0., 0., 0., 0., 100.0], [0., 0., 0., 0., 0., -100.0], z, z];
    let v = check_limits(&limits, &traj(q, qd, tau));
    let expect = [
        Violation { joint: 1, quantity: Quantity::Angle, peak: -1.1, limit: -1.0, t: 1.5, samples: 1 },
        Violation { joint: 1, quantity: Quantity::Angle, peak: 1.5, limit: 1.0, t: 1.0, samples: 2 },
        Violation { joint: 2, quantity: Quantity::Speed, peak: -3.0, limit: -2.0, t: 0.5, samples: 2 },
    ];
    // Joint 6's torque touches ±100 N·m but never exceeds it: no violation.
    assert_eq!(v, expect);
    // −3 rad/s = −171.8873 °/s, −2 rad/s = −114.5916 °/s.
    assert_eq!(v[2].to_string(), "joint 2 speed: -171.8873 °/s at t = 0.5 s, limit -114.5916 °/s (2 samples beyond)");
    assert_eq!(v[0].to_string(), "joint 1 angle: -63.0254 ° at t = 1.5 s, limit -57.2958 ° (1 sample beyond)");
}

#[test]
fn the_report_lift_is_within_the_defaults_and_torque_limits_catch_joint_2() {
    let robot = Robot::m16ib(2.0);
    let traj = lift(&robot, &LiftSpec::default()).unwrap();
    assert_eq!(check_limits(&defaults(), &traj), []);
    let summary = Summary::new(&robot, &traj);
    let peak2 = summary.joints[1].torque;
    let l = parse_limits(r#"{"torque_nm": [1000, 200, 1000, 1000, 1000, 1000]}"#, defaults()).unwrap();
    let v = check_limits(&l, &traj);
    assert_eq!(v.len(), 1, "{v:?}");
    assert_eq!((v[0].joint, v[0].quantity, v[0].t), (2, Quantity::Torque, peak2.t));
    assert_eq!((v[0].peak.abs(), v[0].limit), (peak2.value, 200f64.copysign(v[0].peak)));
    assert_eq!(v[0].samples, traj.tau.iter().filter(|t| t[1].abs() > 200.0).count());
    // A speed limit below the lift's peak joint-2 speed (5.96 °/s).
    let l = parse_limits(r#"{"speed_deg_s": [165, 5, 175, 350, 340, 520]}"#, defaults()).unwrap();
    let v = check_limits(&l, &traj);
    assert_eq!((v.len(), v[0].joint, v[0].quantity), (1, 2, Quantity::Speed));
    assert!((v[0].peak.abs() - summary.joints[1].speed.value).abs() < 1e-15);
}

//! Drives and motor sizing, checked against formulas written here
//! independently of the implementation: Robotics Toolbox for Python's motor
//! convention (`rne` with `Jm`, `G`, `B`, `Tc`), Pinocchio's `armature`
//! (τ = (M + diag(N²J_m)) q̈ + h, with M from the members' Jacobians, not
//! the CRBA), the power balance of a gearbox of efficiency η, and RMS torques
//! of profiles whose integral is known in closed form.

use m16ib_checks::{lagrange_torque, mass_matrix as jacobian_mass_matrix, Rng};
use m16ib_core::dynamics::motor::motor_torques;
use m16ib_core::io::drives_file::{parse_drives, read_drives, RAD_S_PER_RPM};
use m16ib_core::jobs::lift::{lift, LiftSpec};
use m16ib_core::jobs::limits::Limits;
use m16ib_core::jobs::limits::MotorQuantity;
use m16ib_core::jobs::summary::{Motors, Summary};
use m16ib_core::model::drives::Drives;
use m16ib_core::{dynamics::batch, io::csv, jobs::summary_json, Error, Robot, Trajectory, NJ};
use nalgebra::{Matrix6, Vector6};

const EXAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/drives-m16ib-illustrative.json");

fn example() -> Drives {
    read_drives(std::path::Path::new(EXAMPLE)).unwrap()
}

/// Drives with every term non-zero and different per joint.
fn busy(eta: f64) -> Drives {
    let mut d = Drives::ideal([120.0, 100.0, 90.0, 60.0, 50.0, 40.0]);
    d.efficiency = [eta; NJ];
    d.rotor_inertia = [2e-3, 1.5e-3, 1e-3, 4e-4, 3e-4, 2e-4];
    d.viscous = [1e-3, 2e-3, 1.5e-3, 5e-4, 4e-4, 3e-4];
    d.coulomb = [0.4, 0.3, 0.2, 0.1, 0.08, 0.05];
    d
}

/// Robotics Toolbox for Python's joint torque with motor dynamics (its `rne`:
/// τ = τ_rigid + G²·Jm·q̈ − friction(q̇), friction(q̇) = −|G|·(B·|G|·q̇ + Tc),
/// Tc = Tc⁺ for q̇ > 0, Tc⁻ for q̇ < 0, 0 at rest), written from its documentation.
fn rtb_joint_torque(g: f64, jm: f64, b: f64, tc: (f64, f64), qd: f64, qdd: f64, tau_rigid: f64) -> f64 {
    let tc = if qd > 0.0 {
        tc.0
    } else if qd < 0.0 {
        tc.1
    } else {
        0.0
    };
    let friction = -g.abs() * (b * g.abs() * qd + tc);
    tau_rigid + g * g * jm * qdd - friction
}

#[test]
fn with_unit_efficiency_n_times_the_motor_torque_is_robotics_toolbox_s_joint_torque() {
    let robot = Robot::m16ib(2.0);
    let d = busy(1.0);
    let mut rng = Rng(7);
    for _ in 0..500 {
        let (q, qd, qdd) = (rng.joints(&robot, 0.9), rng.vector6(2.0), rng.vector6(5.0));
        let tau_l = robot.rnea(&q, &qd, &qdd);
        let (tau_m, w) = motor_torques(&d, &qd, &qdd, &tau_l);
        for i in 0..NJ {
            let n = d.gear_ratio[i];
            let rtb = rtb_joint_torque(
                n,
                d.rotor_inertia[i],
                d.viscous[i],
                (d.coulomb[i], -d.coulomb[i]),
                qd[i],
                qdd[i],
                tau_l[i],
            );
            assert!(
                (n * tau_m[i] - rtb).abs() <= 1e-12 * rtb.abs().max(1.0),
                "joint {}: {} vs {rtb}",
                i + 1,
                n * tau_m[i]
            );
            assert_eq!(w[i], n * qd[i]);
        }
    }
}

#[test]
fn coulomb_friction_is_off_at_standstill_and_full_just_above_it() {
    let d = busy(1.0);
    let z = Vector6::zeros();
    for (w, expected) in [(0.0, 0.0), (1e-18, 0.0), (-0.9e-9, 0.0), (2e-9, 1.0), (-2e-9, -1.0)] {
        let qd = Vector6::repeat(w / 120.0); // ω_m of joint 1 (N = 120) is w
        let (tau_m, _) = motor_torques(&d, &qd, &z, &z);
        let friction = tau_m[0] - d.viscous[0] * w;
        assert!((friction - expected * d.coulomb[0]).abs() < 1e-15, "ω_m = {w}: {friction}");
    }
}

#[test]
fn without_friction_n_times_the_motor_torque_is_pinocchio_s_torque_with_armature() {
    let robot = Robot::m16ib(2.0);
    let mut d = Drives::ideal([120.0, 100.0, 90.0, 60.0, 50.0, 40.0]);
    d.rotor_inertia = [2e-3, 1.5e-3, 1e-3, 4e-4, 3e-4, 2e-4];
    let armature = d.armature();
    let geared = robot.with_armature(armature).unwrap();
    let mut rng = Rng(11);
    for _ in 0..300 {
        let (q, qd, qdd) = (rng.joints(&robot, 0.9), rng.vector6(2.0), rng.vector6(5.0));
        // Pinocchio: rnea with model.armature = N²·J_m adds armature·q̈ to the rigid-body torque,
        // here from Lagrange's equations on the members' Jacobians (m16ib_checks), not the recursion.
        let pinocchio = lagrange_torque(&robot, &q, &qd, &qdd) + Vector6::from(armature).component_mul(&qdd);
        let (tau_m, _) = motor_torques(&d, &qd, &qdd, &robot.rnea(&q, &qd, &qdd));
        let n = Vector6::from(d.gear_ratio);
        let joint_side = n.component_mul(&tau_m);
        let scale = pinocchio.amax().max(1.0);
        assert!((joint_side - pinocchio).amax() < 1e-6 * scale, "{joint_side} vs {pinocchio}");
        // The model with armature gives the same through its own recursion (both forms).
        let fast = geared.rnea(&q, &qd, &qdd);
        assert!((fast - joint_side).amax() < 1e-12 * scale);
        assert!((geared.inverse_dynamics(&q, &qd, &qdd).tau - fast).amax() < 1e-12 * scale);
    }
}

#[test]
fn the_armature_enters_the_mass_matrix_the_forward_dynamics_and_the_batches() {
    let robot = Robot::m16ib(2.0);
    let armature = [0.9, 1.4, 0.5, 0.06, 0.05, 0.02];
    let geared = robot.with_armature(armature).unwrap();
    let mut rng = Rng(3);
    let (mut qs, mut qds, mut qdds) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..203 {
        let (q, qd, qdd) = (rng.joints(&robot, 0.9), rng.vector6(2.0), rng.vector6(5.0));
        // M + diag(armature), M from the members' Jacobians (independent of the CRBA).
        let m_ref = jacobian_mass_matrix(&robot, &q) + Matrix6::from_diagonal(&Vector6::from(armature));
        let m = geared.mass_matrix(&q);
        assert_eq!(m, m.transpose());
        assert!((m - m_ref).amax() < 1e-9 * m_ref.amax());
        // ABA inverts the recursion with armature, and agrees with (M + A)⁻¹ (τ − h) by Cholesky.
        let tau = geared.rnea(&q, &qd, &qdd);
        let fd = geared.forward_dynamics(&q, &qd, &tau);
        assert!((fd - qdd).amax() < 1e-8 * qdd.amax().max(1.0), "{fd} vs {qdd}");
        let chol = m.cholesky().unwrap().solve(&(tau - geared.nonlinear_effects(&q, &qd)));
        assert!((fd - chol).amax() < 1e-8 * qdd.amax().max(1.0));
        // The plain robot's forward dynamics of the same torques differ (the armature matters).
        assert!((robot.forward_dynamics(&q, &qd, &tau) - qdd).amax() > 1e-6);
        qs.extend(q.iter());
        qds.extend(qd.iter());
        qdds.extend(qdd.iter());
    }
    let n = qs.len() / NJ;
    let mut tau = vec![0.0; n * NJ];
    batch::rnea_batch(&geared, &qs, &qds, &qdds, &mut tau, 1).unwrap();
    let mut mm = vec![0.0; n * 36];
    batch::mass_matrix_batch(&geared, &qs, &mut mm, 1).unwrap();
    let mut fd = vec![0.0; n * NJ];
    batch::forward_dynamics_batch(&geared, &qs, &qds, &tau, &mut fd, 1).unwrap();
    let row = |x: &[f64], k: usize| Vector6::from_column_slice(&x[k * NJ..(k + 1) * NJ]);
    for k in 0..n {
        let (q, qd, qdd) = (row(&qs, k), row(&qds, k), row(&qdds, k));
        assert_eq!(row(&tau, k), geared.rnea(&q, &qd, &qdd), "rnea_batch, state {k}: the single call's bits");
        assert_eq!(row(&fd, k), geared.forward_dynamics(&q, &qd, &row(&tau, k)), "forward_dynamics_batch, state {k}");
        assert_eq!(mm[k * 36 + 7], geared.mass_matrix(&q)[(1, 1)], "mass_matrix_batch, state {k}");
    }
    assert!(robot.with_armature([0.0, -1.0, 0.0, 0.0, 0.0, 0.0]).unwrap_err().to_string().contains("joint 2"));
    // A new payload keeps the armature.
    assert_eq!(geared.with_point_mass(3.0).unwrap().armature(), armature);
}

#[test]
fn the_gearbox_loses_one_minus_eta_of_the_power_that_flows_through_it_either_way() {
    let robot = Robot::m16ib(2.0);
    let eta = 0.8;
    let mut d = Drives::ideal([100.0; NJ]);
    d.efficiency = [eta; NJ];
    let mut rng = Rng(5);
    let (mut driving, mut braking) = (0, 0);
    for _ in 0..400 {
        let (q, qd, qdd) = (rng.joints(&robot, 0.9), rng.vector6(2.0), rng.vector6(5.0));
        let tau_l = robot.rnea(&q, &qd, &qdd);
        let (tau_m, w) = motor_torques(&d, &qd, &qdd, &tau_l);
        for i in 0..NJ {
            let (p_motor, p_load) = (tau_m[i] * w[i], tau_l[i] * qd[i]);
            if p_load > 0.0 {
                // The motor drives: it delivers the load's power over η.
                assert!((p_motor * eta - p_load).abs() < 1e-9 * p_load.abs().max(1e-9));
                driving += 1;
            } else if p_load < 0.0 {
                // The load drives: the motor takes back only η of it.
                assert!((p_motor - eta * p_load).abs() < 1e-9 * p_load.abs().max(1e-9));
                braking += 1;
            }
        }
    }
    assert!(driving > 100 && braking > 100, "{driving} driving, {braking} braking samples");
}

#[test]
fn rms_torques_and_the_duty_cycle_match_closed_forms() {
    // τ_L = A sin(2πt/T) on every joint at rest except for q̇ > 0 (the motor drives),
    // N = 10, η = 1: τ_m = τ_L / 10, whose RMS over a period is A / (10 √2).
    let robot = Robot::m16ib(0.0);
    let (period, n) = (2.0, 20_001);
    let dt = period / (n - 1) as f64;
    let amp = 50.0;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    let q0 = Vector6::new(0.1, -0.3, 0.2, 0.4, 0.5, 0.6);
    let traj = Trajectory {
        dt,
        t: t.clone(),
        q: vec![q0; n],
        qd: vec![Vector6::repeat(1e-3); n],
        qdd: vec![Vector6::zeros(); n],
        tau: t.iter().map(|&t| Vector6::repeat(amp * (std::f64::consts::TAU * t / period).sin())).collect(),
        ..Default::default()
    };
    let mut d = Drives::ideal([10.0; NJ]);
    d.rated_torque = [Some(2.0); NJ];
    let traj = traj.with_motors(&d);
    let dwell = 3.0;
    let m = Motors::new(&robot, &d, &traj, dwell).unwrap();
    let hold = robot.gravity_torques(&q0) / 10.0;
    for i in 0..NJ {
        let j = &m.joints[i];
        let rms = amp / 10.0 / 2f64.sqrt();
        assert!((j.rms_motion - rms).abs() < 1e-6 * rms, "{} vs {rms}", j.rms_motion);
        // Motion then dwell at the holding torque g(q_N)/(N η).
        let cycle = ((rms * rms * period + hold[i] * hold[i] * dwell) / (period + dwell)).sqrt();
        assert!((j.rms_cycle - cycle).abs() < 1e-6 * cycle);
        assert!((j.holding - hold[i]).abs() < 1e-12 * hold[i].abs().max(1.0));
        assert!((j.torque.value - amp / 10.0).abs() < 1e-6 && (j.torque.t - 0.5).abs() < 1e-3);
    }
    // Rated 2 N·m against an RMS of 3.5 N·m: every motor's RMS is listed as exceeded.
    assert_eq!(m.exceeded.len(), NJ);
    assert!(m.exceeded.iter().all(|e| e.quantity == MotorQuantity::RmsTorque && e.t.is_none()));
    assert!(Motors::new(&robot, &d, &traj, -1.0).unwrap_err().to_string().contains("dwell"));
    assert!(Motors::new(&robot, &d, &traj, 1e308).unwrap_err().to_string().contains("dwell"));
}

#[test]
fn the_lift_behind_the_example_drives_reports_motors_in_the_csv_and_the_json_summary() {
    let robot = Robot::m16ib(2.0);
    let d = example();
    let traj = lift(&robot, &LiftSpec::default()).unwrap().with_motors(&d);
    assert_eq!(traj.tau_motor.len(), traj.len());
    // The CSV carries the motor columns after the others, and reads back.
    let text = csv::to_csv_string(&traj);
    let header = text.lines().next().unwrap();
    assert!(header.ends_with(",tau_motor1,tau_motor2,tau_motor3,tau_motor4,tau_motor5,tau_motor6,speed_motor1,speed_motor2,speed_motor3,speed_motor4,speed_motor5,speed_motor6"));
    let back = csv::parse_csv(&text).unwrap();
    assert_eq!((back.tau_motor.clone(), back.speed_motor.clone()), (traj.tau_motor.clone(), traj.speed_motor.clone()));

    let summary = Summary::with_limits(&Limits::from_robot(&robot), &traj)
        .with_motors(Motors::new(&robot, &d, &traj, 5.0).unwrap());
    let json: serde_json::Value =
        serde_json::from_str(&summary_json::to_json_string(&summary, &robot, "lift").unwrap()).unwrap();
    assert_eq!(json["format"], "m16ib-summary");
    assert_eq!(json["points"], 251);
    assert_eq!(json["within_limits"], true);
    for i in 0..NJ {
        let (j, m) = (&json["joints"][i], &json["motors"]["joints"][i]);
        // Independent of the summary code: the peaks straight from the trajectory.
        let peak_tau = traj.tau.iter().map(|t| t[i].abs()).fold(0.0, f64::max);
        assert_eq!(j["peak_torque_nm"].as_f64().unwrap(), peak_tau);
        let peak_tm = traj.tau_motor.iter().map(|t| t[i].abs()).fold(0.0, f64::max);
        assert_eq!(m["peak_torque_nm"].as_f64().unwrap(), peak_tm);
        let rpm = traj.speed_motor.iter().map(|w| w[i].abs()).fold(0.0, f64::max) / RAD_S_PER_RPM;
        assert!((m["peak_speed_rpm"].as_f64().unwrap() - rpm).abs() < 1e-9 * rpm.max(1.0));
        let rated = d.rated_torque[i].unwrap();
        let rms = m["rms_torque_cycle_nm"].as_f64().unwrap();
        assert!((m["rms_use_percent"].as_f64().unwrap() - 100.0 * rms / rated).abs() < 1e-9);
        assert_eq!(m["rated_torque_nm"].as_f64().unwrap(), rated);
    }
    // Without drives there are no motor figures; a missing limit is null.
    let plain = Summary::with_limits(&Limits::default(), &traj);
    let json: serde_json::Value =
        serde_json::from_str(&summary_json::to_json_string(&plain, &robot, "lift").unwrap()).unwrap();
    assert!(json["motors"].is_null() && json["joints"][0]["speed_limit_rad_s"].is_null());
}

fn parse_err(text: &str) -> String {
    match parse_drives(text) {
        Err(e @ Error::Parse { .. }) => e.to_string(),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn the_drives_file_is_read_strictly_naming_key_joint_and_line() {
    let d = example();
    assert_eq!(d.gear_ratio[0], 145.0);
    assert!((d.max_speed[3].unwrap() - 5000.0 * RAD_S_PER_RPM).abs() < 1e-12);
    let ok = "\"gear_ratio\": [100, 100, 80, 50, 50, 30]";
    for (text, needles) in [
        (format!("{{{ok}, \"gear\": [1, 2, 3, 4, 5, 6]}}"), vec!["<input>:1:", "unknown key `gear`"]),
        (
            format!("{{{ok},\n \"efficiency\": [1, 1, 1, 1, 1]}}"),
            vec!["<input>:2:", "`efficiency`", "expected 6 entries", "found 5"],
        ),
        (
            "{\"gear_ratio\": [100, 100, 80,\n 0, 50, 30]}".into(),
            vec!["<input>:2:", "`gear_ratio`: joint 4", "must be > 0"],
        ),
        ("{\"gear_ratio\": [100, 100, 80, -3, 50, 30]}".into(), vec!["joint 4", "must be > 0"]),
        (format!("{{{ok}, \"efficiency\": [1, 1, 1, 1, 1.2, 1]}}"), vec!["`efficiency`: joint 5", "(0, 1]"]),
        (format!("{{{ok}, \"efficiency\": [1, 1, 0, 1, 1, 1]}}"), vec!["`efficiency`: joint 3", "(0, 1]"]),
        (
            format!("{{{ok}, \"rotor_inertia_kgm2\": [1, 1, 1, 1, 1, -1e-4]}}"),
            vec!["`rotor_inertia_kgm2`: joint 6", "≥ 0"],
        ),
        (format!("{{{ok}, \"coulomb_nm\": [-1, 1, 1, 1, 1, 1]}}"), vec!["`coulomb_nm`: joint 1", "≥ 0"]),
        (
            format!("{{{ok}, \"viscous_nms_per_rad\": [0, null, 0, 0, 0, 0]}}"),
            vec!["joint 2", "reducer's figures only"],
        ),
        (format!("{{{ok}, \"peak_torque_nm\": [1, 1, 1, 0, 1, 1]}}"), vec!["`peak_torque_nm`: joint 4", "> 0"]),
        (format!("{{{ok}, \"max_speed_rpm\": [1, 1, 1, 1, \"fast\", 1]}}"), vec!["joint 5", "found `\"fast\"`"]),
        (format!("{{{ok},\n{ok}}}"), vec!["<input>:2:", "given twice", "first on line 1"]),
        ("{\"efficiency\": [1, 1, 1, 1, 1, 1]}".into(), vec!["`gear_ratio`", "missing"]),
        ("[1, 2, 3]".into(), vec!["not a drives file"]),
        (format!("{{{ok}}} trailing"), vec!["not a drives file", "trailing"]),
    ] {
        let msg = parse_err(&text);
        for n in needles {
            assert!(msg.contains(n), "{msg:?} lacks {n:?} (file {text:?})");
        }
    }
    // Nulls are no limits; `comment` holds anything.
    let d = parse_drives(&format!("{{\"comment\": {{\"a\": [1]}}, {ok}, \"rated_torque_nm\": [null, 1, 1, 1, 1, 1]}}"))
        .unwrap();
    assert_eq!((d.rated_torque[0], d.rated_torque[1]), (None, Some(1.0)));
}

//! Newton–Euler (the report's recursions) against physics and against the
//! independent Lagrangian reference of `m16ib_checks`.

use m16ib_checks::{gravity_torque, kinetic_energy, lagrange_torque, mass_matrix, potential_energy, Rng};
use m16ib_core::model::presets::m16ib::REPORT_Q0;
use m16ib_core::{jobs::lift, kinematics::ik, Payload, Robot};
use nalgebra::{Matrix3, Vector3, Vector6};

/// The report's start pose (the IK solution of the first path point).
fn start_pose(robot: &Robot) -> Vector6<f64> {
    let p = lift::LiftSpec::default().path.sample(0.0).pose;
    robot.ik(&p, &Vector6::from(REPORT_Q0), &ik::IkOptions::default()).unwrap().q
}

fn close(a: &Vector6<f64>, b: &Vector6<f64>, tol: f64) -> bool {
    (a - b).amax() <= tol * (1.0 + b.amax())
}

#[test]
fn at_rest_the_base_carries_the_whole_weight() {
    let robot = Robot::m16ib(2.0);
    let mut rng = Rng(1);
    let z = Vector6::zeros();
    for _ in 0..20 {
        let q = rng.joints(&robot, 0.9);
        let d = robot.inverse_dynamics(&q, &z, &z);
        // F_1 is expressed in F_1, the base frame: 111 kg · 9.81 m/s² up.
        assert!((d.members[0].f - Vector3::new(0.0, 0.0, 1088.91)).amax() < 1e-9, "{}", d.members[0].f);
    }
}

#[test]
fn at_rest_the_flange_accelerates_one_g_up() {
    let robot = Robot::m16ib(2.0);
    let mut rng = Rng(2);
    let z = Vector6::zeros();
    for _ in 0..20 {
        let q = rng.joints(&robot, 0.9);
        let d = robot.inverse_dynamics(&q, &z, &z);
        let r7 = robot.fk(&q).rotation;
        let cdd7 = r7 * d.members[6].c_ddot; // F_7 → base
        assert!((cdd7 - Vector3::new(0.0, 0.0, 9.81)).amax() < 1e-12, "{cdd7}");
    }
}

#[test]
fn static_torques_at_the_report_start_pose() {
    // docs/annex-defects.md §2 and "Physical checks": independently computed values.
    let robot = Robot::m16ib(2.0);
    let q = start_pose(&robot);
    let z = Vector6::zeros();
    let tau = robot.rnea(&q, &z, &z);
    let expected = [0.0, -244.76, 29.87, 0.0003, 2.207, 0.0];
    let tol = [1e-9, 0.005, 0.005, 0.00005, 0.0005, 1e-9];
    for i in 0..6 {
        assert!((tau[i] - expected[i]).abs() <= tol[i], "tau{} = {} (expected {})", i + 1, tau[i], expected[i]);
    }
    // Joint 5 by hand: block 2·9.81·0.10 plus link 6 0.5·9.81·0.05, the axis ⟂ gravity to 1e-4.
    assert!((tau[4] - (2.0 * 9.81 * 0.10 + 0.5 * 9.81 * 0.05)).abs() < 1e-3);
}

#[test]
fn static_torques_equal_the_gradient_of_potential_energy() {
    let robot = Robot::m16ib(5.0);
    let mut rng = Rng(3);
    let z = Vector6::zeros();
    for _ in 0..10 {
        let q = rng.joints(&robot, 0.9);
        let tau = robot.rnea(&q, &z, &z);
        let h = 1e-6;
        let grad = Vector6::from_fn(|k, _| {
            let mut e = Vector6::zeros();
            e[k] = h;
            (potential_energy(&robot, &(q + e)) - potential_energy(&robot, &(q - e))) / (2.0 * h)
        });
        assert!(close(&tau, &grad, 1e-7), "{tau} vs {grad}");
        assert!(close(&tau, &gravity_torque(&robot, &q), 1e-12));
    }
}

#[test]
fn rnea_is_m_qdd_plus_bias() {
    // τ(θ, θ̇, θ̈) − τ(θ, θ̇, 0) = M(θ) θ̈ with M from the member Jacobians.
    let robot = Robot::m16ib(2.0);
    let mut rng = Rng(4);
    for _ in 0..20 {
        let (q, qd, qdd) = (rng.joints(&robot, 0.9), rng.vector6(2.0), rng.vector6(5.0));
        let lhs = robot.rnea(&q, &qd, &qdd) - robot.rnea(&q, &qd, &Vector6::zeros());
        assert!(close(&lhs, &(mass_matrix(&robot, &q) * qdd), 1e-12), "{lhs}");
    }
}

#[test]
fn rnea_agrees_with_the_lagrangian_reference() {
    let payload = Payload::new(
        3.0,
        Vector3::new(0.02, -0.01, 0.05),
        Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.01),
    )
    .unwrap();
    for robot in [Robot::m16ib(2.0), Robot::m16ib_with_payload(payload)] {
        let mut rng = Rng(5);
        for _ in 0..20 {
            let (q, qd, qdd) = (rng.joints(&robot, 0.9), rng.vector6(2.0), rng.vector6(5.0));
            let tau = robot.rnea(&q, &qd, &qdd);
            let reference = lagrange_torque(&robot, &q, &qd, &qdd);
            assert!(close(&tau, &reference, 1e-7), "{tau} vs {reference}");
        }
    }
}

#[test]
fn power_balances_the_rate_of_energy() {
    // θ(t) = a + b sin(ω t + φ), exact θ̇, θ̈; τ·θ̇ = d(KE + PE)/dt.
    let robot = Robot::m16ib(2.0);
    let mut rng = Rng(6);
    let (a, b, w, phi) = (rng.joints(&robot, 0.5), rng.vector6(0.5), rng.vector6(3.0), rng.vector6(3.0));
    let state = |t: f64| {
        let q = a + b.component_mul(&(w * t + phi).map(f64::sin));
        let qd = b.component_mul(&w).component_mul(&(w * t + phi).map(f64::cos));
        let qdd = -b.component_mul(&w).component_mul(&w).component_mul(&(w * t + phi).map(f64::sin));
        (q, qd, qdd)
    };
    let energy = |t: f64| {
        let (q, qd, _) = state(t);
        kinetic_energy(&robot, &q, &qd) + potential_energy(&robot, &q)
    };
    for k in 0..20 {
        let t = 0.1 * k as f64;
        let (q, qd, qdd) = state(t);
        let power = robot.rnea(&q, &qd, &qdd).dot(&qd);
        let h = 1e-3; // fourth-order central difference
        let de = (energy(t - 2.0 * h) - 8.0 * energy(t - h) + 8.0 * energy(t + h) - energy(t + 2.0 * h)) / (12.0 * h);
        assert!((power - de).abs() < 1e-6 * (1.0 + power.abs()), "t = {t}: τ·θ̇ = {power}, dE/dt = {de}");
    }
}

#[test]
fn power_balances_along_the_lift() {
    let robot = Robot::m16ib(2.0);
    let traj = lift::lift(&robot, &lift::LiftSpec::default()).unwrap();
    let e: Vec<f64> = (0..traj.len())
        .map(|k| kinetic_energy(&robot, &traj.q[k], &traj.qd[k]) + potential_energy(&robot, &traj.q[k]))
        .collect();
    // The block rises 0.2 m: ΔPE of 2 kg plus the arm's own rise; KE starts and ends at 0.
    for k in 1..traj.len() - 1 {
        let de = (e[k + 1] - e[k - 1]) / (2.0 * traj.dt);
        let power = traj.tau[k].dot(&traj.qd[k]);
        // Second-order differences over dt = 0.04 s: error ≈ dt²/6·E⃛.
        assert!((power - de).abs() < 2e-3 * (1.0 + power.abs()), "k = {k}: {power} vs {de}");
    }
    let work: f64 = (1..traj.len())
        .map(|k| 0.5 * traj.dt * (traj.tau[k].dot(&traj.qd[k]) + traj.tau[k - 1].dot(&traj.qd[k - 1])))
        .sum();
    let de = e[e.len() - 1] - e[0];
    assert!((work - de).abs() < 1e-3 * de.abs(), "work {work} J vs ΔE {de} J");
}

#[test]
fn the_payload_mass_adds_its_weight_at_the_flange() {
    // τ(m) − τ(0) = m · J_vᵀ (−g) of O_7 at rest, for a point mass.
    let mut rng = Rng(7);
    let z = Vector6::zeros();
    for _ in 0..10 {
        let q = rng.joints(&Robot::m16ib(0.0), 0.9);
        let d = Robot::m16ib(7.5).rnea(&q, &z, &z) - Robot::m16ib(0.0).rnea(&q, &z, &z);
        let jv = Robot::m16ib(0.0).jacobian(&q).fixed_rows::<3>(3).into_owned();
        let expected = 7.5 * jv.transpose() * Vector3::new(0.0, 0.0, 9.81);
        assert!(close(&d, &expected, 1e-12), "{d} vs {expected}");
    }
}

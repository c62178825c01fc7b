//! FK, the Jacobian and the reach loop, cross-checked against each other.

use m16ib_checks::Rng;
use m16ib_core::kinematics::ik::{IkOptions, TaskSelection};
use m16ib_core::kinematics::jacobian::jacobian_dot_qdot;
use m16ib_core::math::pose::{log_rotation, pose_error};
use m16ib_core::{kinematics::fk, Error, Robot};
use nalgebra::{Matrix3, Rotation3, Vector3, Vector6};

#[test]
fn dh_chain_matches_the_report_geometry_at_zero() {
    // θ = 0, worked by hand from T_i = Rz(θ_i) Tz(b_i) Tx(a_i) Rx(α_i):
    // O_2 = (a1, 0, b1); α1 = −90° turns z_2 to +y_0; a2 and a3 run along x_0;
    // α2 + α3 = 90° brings z_4 back to +z_0, so b4 = 0.74 rises vertically; the
    // wrist (α4 = −90°, α5 = +90°) leaves z_6 = +z_0 and b6 = 0.10 on top.
    let robot = Robot::m16ib(0.0);
    let f = fk::frames(&robot, &Vector6::zeros());
    let o = |k: usize| f[k].translation.vector;
    let z = |k: usize| f[k].rotation * Vector3::z();
    let expect = [
        (Vector3::new(0.0, 0.0, 0.0), Vector3::z()),
        (Vector3::new(0.15, 0.0, 0.525), Vector3::y()),
        (Vector3::new(0.92, 0.0, 0.525), Vector3::y()),
        (Vector3::new(1.02, 0.0, 0.525), Vector3::z()),
        (Vector3::new(1.02, 0.0, 1.265), Vector3::y()),
        (Vector3::new(1.02, 0.0, 1.265), Vector3::z()),
        (Vector3::new(1.02, 0.0, 1.365), Vector3::z()),
    ];
    for (k, (p, axis)) in expect.iter().enumerate() {
        assert!((o(k) - p).norm() < 1e-15, "O_{}: {}", k + 1, o(k));
        assert!((z(k) - axis).norm() < 1e-15, "z_{}: {}", k + 1, z(k));
    }
}

#[test]
fn jacobian_matches_finite_differences_of_fk() {
    let robot = Robot::m16ib(2.0);
    let mut rng = Rng(11);
    for _ in 0..50 {
        let q = rng.joints(&robot, 0.95);
        let j = robot.jacobian(&q);
        let h = 1e-6;
        for k in 0..6 {
            let mut e = Vector6::zeros();
            e[k] = h;
            let (fp, fm) = (robot.fk(&(q + e)), robot.fk(&(q - e)));
            let v = (fp.translation.vector - fm.translation.vector) / (2.0 * h);
            // ω from the relative rotation R(q+h) R(q−h)ᵀ = exp(2h ω×).
            let w = log_rotation(&(fp.rotation.matrix() * fm.rotation.matrix().transpose())) / (2.0 * h);
            assert!((j.fixed_view::<3, 1>(0, k) - w).amax() < 1e-8, "ω column {k}");
            assert!((j.fixed_view::<3, 1>(3, k) - v).amax() < 1e-8, "v column {k}");
        }
    }
}

#[test]
fn jacobian_rate_matches_finite_differences() {
    let robot = Robot::m16ib(2.0);
    let mut rng = Rng(12);
    for _ in 0..50 {
        let (q, qd) = (rng.joints(&robot, 0.95), rng.vector6(2.0));
        let h = 1e-6;
        let jd = (robot.jacobian(&(q + qd * h)) - robot.jacobian(&(q - qd * h))) / (2.0 * h);
        let expected = jd * qd;
        let got = jacobian_dot_qdot(&robot, &q, &qd);
        assert!((got - expected).amax() < 1e-6 * (1.0 + expected.amax()), "{got} vs {expected}");
    }
}

#[test]
fn log_rotation_inverts_the_exponential_at_every_angle() {
    let mut rng = Rng(13);
    for k in 0..200 {
        let axis = Vector3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)).normalize();
        let angle = match k {
            0 => 0.0,
            1 => std::f64::consts::PI,
            2 => std::f64::consts::PI - 1e-9,
            3 => 1e-12,
            _ => rng.range(0.0, std::f64::consts::PI),
        };
        let r = Rotation3::from_scaled_axis(axis * angle);
        let phi = log_rotation(r.matrix());
        let back = Rotation3::from_scaled_axis(phi);
        assert!((back.matrix() - r.matrix()).amax() < 1e-9, "angle {angle}");
        assert!((phi.norm() - angle).abs() < 1e-7, "angle {angle}: |φ| = {}", phi.norm());
    }
}

#[test]
fn ik_round_trips_from_perturbed_starts() {
    let robot = Robot::m16ib(2.0);
    let mut rng = Rng(14);
    let opts = IkOptions::default();
    let mut solved = 0;
    for _ in 0..200 {
        let q = rng.joints(&robot, 0.8);
        // Stay away from the wrist and elbow singularities, where the branch is ambiguous.
        let sv = robot.jacobian(&q).singular_values();
        if sv.min() / sv.max() < 0.02 {
            continue;
        }
        let target = robot.fk(&q);
        let start = q + rng.vector6(0.05);
        let sol = robot.ik(&target, &start, &opts).unwrap();
        assert!((sol.q - q).amax() < 1e-9, "{} vs {}", sol.q, q);
        let (d_o, d_p) = pose_error(&robot.fk(&sol.q), &target);
        assert!(d_p.norm() < 1e-11 && d_o.norm() < 1e-11);
        assert!(sol.iterations <= 6, "{} iterations", sol.iterations);
        solved += 1;
    }
    assert!(solved > 100, "only {solved} poses tried");
}

#[test]
fn ik_with_a_small_step_factor_still_converges() {
    let robot = Robot::m16ib(2.0);
    let q = Vector6::new(1.9, -0.9, -2.2, -2.7, 1.6, -3.1);
    let target = robot.fk(&q);
    let opts = IkOptions {
        step: 0.1,
        max_iterations: 500,
        position_tolerance: 1e-10,
        orientation_tolerance: 1e-9,
        ..Default::default()
    };
    let sol = robot.ik(&target, &(q + Vector6::repeat(0.03)), &opts).unwrap();
    assert!((sol.q - q).amax() < 1e-7);
    assert!(sol.iterations > 100, "λ = 0.1 converges linearly: {} iterations", sol.iterations);
}

#[test]
fn ik_position_only_task_reaches_the_point_and_uses_the_null_space() {
    let robot = Robot::m16ib(2.0);
    let q = Vector6::new(1.9, -0.9, -2.2, -2.7, 1.6, -3.1);
    let target = robot.fk(&q);
    let start = q + Vector6::new(0.1, -0.1, 0.1, 0.3, -0.2, 0.4);
    // The joint-limit cost Σ ((θ − θ̄)/(θ_max − θ_min))² that h descends.
    let mid = Vector6::from(robot.q_mid());
    let cost = |q: &Vector6<f64>| {
        (0..6).map(|i| ((q[i] - mid[i]) / (robot.q_max()[i] - robot.q_min()[i])).powi(2)).sum::<f64>()
    };
    let mut costs = vec![];
    for gain in [0.0, 4.0, 16.0] {
        let opts = IkOptions { orientation: TaskSelection::None, null_space_gain: gain, ..Default::default() };
        let sol = robot.ik(&target, &start, &opts).unwrap();
        let (_, d_p) = pose_error(&robot.fk(&sol.q), &target);
        assert!(d_p.norm() < 1e-11);
        costs.push(cost(&sol.q));
    }
    assert!(costs[0] > costs[1] && costs[1] > costs[2], "h must pull toward mid-range: {costs:?}");
    // The tool-axis task: only the component of the error along z_7 counts.
    let opts = IkOptions {
        orientation: TaskSelection::NormalToToolAxis,
        position: TaskSelection::AlongToolAxis,
        ..Default::default()
    };
    let sol = robot.ik(&target, &start, &opts).unwrap();
    let cur = robot.fk(&sol.q);
    let e = cur.rotation * Vector3::z();
    let (d_o, d_p) = pose_error(&cur, &target);
    assert!(e.dot(&d_p).abs() < 1e-11);
    assert!((d_o - e * e.dot(&d_o)).norm() < 1e-11);
}

#[test]
fn ik_reports_an_unreachable_target() {
    let robot = Robot::m16ib(2.0);
    let q = Vector6::new(1.9, -0.9, -2.2, -2.7, 1.6, -3.1);
    let mut target = robot.fk(&q);
    target.translation.vector = Vector3::new(3.0, 0.0, 0.5);
    match robot.ik(&target, &q, &IkOptions::default()) {
        Err(Error::IkNotConverged { target, iterations, position_residual, .. }) => {
            assert_eq!(target, [3.0, 0.0, 0.5]);
            assert_eq!(iterations, 100);
            assert!(position_residual > 0.5);
        }
        other => panic!("expected IkNotConverged, got {other:?}"),
    }
}

#[test]
fn ik_refuses_a_solution_outside_the_joint_ranges() {
    let robot = Robot::m16ib(2.0);
    // Joint 2 at 2.5 rad lies beyond its ±125° (±2.18 rad) range, and 2.5 − 2π is too.
    let q = Vector6::new(0.3, 2.5, -1.0, 0.5, 1.0, 0.2);
    let target = robot.fk(&q);
    match robot.ik(&target, &(q + Vector6::repeat(0.01)), &IkOptions::default()) {
        Err(Error::JointOutOfRange { joint: 2, value, .. }) => {
            let turns = (value - 2.5) / std::f64::consts::TAU;
            assert!((turns - turns.round()).abs() < 1e-9, "{value} is not 2.5 rad plus whole turns")
        }
        other => panic!("expected JointOutOfRange for joint 2, got {other:?}"),
    }
}

#[test]
fn ik_wraps_whole_turns_into_the_range() {
    let robot = Robot::m16ib(2.0);
    // Joint 1 at 3.5 rad is outside ±170°, but 3.5 − 2π = −2.78 rad is inside.
    let q = Vector6::new(3.5, -0.9, -2.2, -2.7, 1.6, -3.1);
    let sol = robot.ik(&robot.fk(&q), &(q + Vector6::repeat(0.01)), &IkOptions::default()).unwrap();
    assert!((sol.q[0] - (3.5 - std::f64::consts::TAU)).abs() < 1e-9);
}

#[test]
fn ik_rejects_bad_inputs_by_name() {
    let robot = Robot::m16ib(2.0);
    let q = Vector6::new(1.9, -0.9, -2.2, -2.7, 1.6, -3.1);
    let good = robot.fk(&q);
    let mut skewed = good;
    skewed.rotation = Rotation3::from_matrix_unchecked(Matrix3::new(1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0));
    let name = |r: Result<_, Error>| match r {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    };
    assert_eq!(name(robot.ik(&skewed, &q, &IkOptions::default())), "pose");
    assert_eq!(name(robot.ik(&good, &Vector6::repeat(f64::NAN), &IkOptions::default())), "q0");
    assert_eq!(name(robot.ik(&good, &q, &IkOptions { step: 0.0, ..Default::default() })), "step");
    assert_eq!(name(robot.ik(&good, &q, &IkOptions { max_iterations: 0, ..Default::default() })), "max_iterations");
    assert_eq!(
        name(robot.ik(&good, &q, &IkOptions { position_tolerance: -1.0, ..Default::default() })),
        "position_tolerance"
    );
}

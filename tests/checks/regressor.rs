//! The payload regressor Y_p against a second formulation: the report's recursion
//! (`dynamics::rnea::rnea`) and the fast `Robot::rnea`, run with and without the
//! payload, whose difference is the payload's torque; its columns against finite
//! differences of `rnea` in each parameter; the parameters' round trip.

use m16ib_checks::Rng;
use m16ib_core::dynamics::regressor::{payload_of_parameters, payload_parameters, NP};
use m16ib_core::dynamics::rnea::rnea;
use m16ib_core::{io::urdf_export::to_urdf_string, Payload, Robot};
use nalgebra::{Matrix3, SMatrix, Vector3};

/// A physical payload: mass, centre of mass and a full, positive-definite inertia.
fn random_payload(rng: &mut Rng) -> Payload {
    let mass = rng.range(0.5, 20.0);
    let com = Vector3::new(rng.range(-0.2, 0.2), rng.range(-0.2, 0.2), rng.range(0.0, 0.3));
    let a = Matrix3::from_fn(|_, _| rng.range(-0.3, 0.3));
    let inertia = a * a.transpose() * mass * 0.05 + Matrix3::identity() * 1e-3;
    Payload::new(mass, com, inertia).unwrap()
}

#[test]
fn the_regressor_times_the_parameters_is_the_payload_s_torque() {
    let mut rng = Rng(20_261_222);
    let bare = Robot::m16ib(0.0);
    let urdf = Robot::from_urdf_str(&to_urdf_string(&bare), None, None, Payload::point(0.0).unwrap()).unwrap();
    for robot in [&bare, &urdf] {
        for _ in 0..200 {
            let (q, qd, qdd) = (rng.joints(robot, 0.9), rng.vector6(2.0), rng.vector6(8.0));
            let payload = random_payload(&mut rng);
            let tau = robot.payload_regressor(&q, &qd, &qdd) * payload_parameters(&payload);
            let loaded = robot.with_payload(payload);
            // Two formulations of the recursion: the report's as printed, and the fast one.
            for reference in [
                rnea(&loaded, &q, &qd, &qdd) - rnea(robot, &q, &qd, &qdd),
                loaded.rnea(&q, &qd, &qdd) - robot.rnea(&q, &qd, &qdd),
            ] {
                let scale = reference.amax().max(1.0);
                assert!((tau - reference).amax() < 1e-11 * scale, "{tau} vs {reference}");
            }
        }
    }
}

#[test]
fn the_regressor_does_not_depend_on_the_payload_the_robot_carries() {
    let mut rng = Rng(7);
    let bare = Robot::m16ib(0.0);
    for _ in 0..20 {
        let (q, qd, qdd) = (rng.joints(&bare, 0.9), rng.vector6(2.0), rng.vector6(8.0));
        let carrying = bare.with_payload(random_payload(&mut rng));
        let (a, b) = (bare.payload_regressor(&q, &qd, &qdd), carrying.payload_regressor(&q, &qd, &qdd));
        assert!((a - b).amax() < 1e-11 * a.amax(), "{a} vs {b}");
    }
}

#[test]
fn each_column_is_the_derivative_of_rnea_in_its_parameter() {
    // Central differences of rnea in each parameter of a payload whose inertia is large enough
    // that every step stays a physical body; the torques are linear in π, so the
    // difference is exact up to rounding.
    let mut rng = Rng(11);
    let bare = Robot::m16ib(0.0);
    let base = Payload::new(5.0, Vector3::new(0.05, -0.02, 0.12), Matrix3::from_diagonal(&Vector3::new(0.4, 0.5, 0.3)))
        .unwrap();
    let pi = payload_parameters(&base);
    for _ in 0..10 {
        let (q, qd, qdd) = (rng.joints(&bare, 0.9), rng.vector6(2.0), rng.vector6(8.0));
        let y = bare.payload_regressor(&q, &qd, &qdd);
        for k in 0..NP {
            let h = 1e-3 * pi[k].abs().max(1e-2);
            let at = |s: f64| {
                let mut p = pi;
                p[k] += s * h;
                let (m, c, i) = payload_of_parameters(&p).unwrap();
                rnea(&bare.with_payload(Payload::new(m, c, i).unwrap()), &q, &qd, &qdd)
            };
            let fd = (at(1.0) - at(-1.0)) / (2.0 * h);
            let col = y.column(k).into_owned();
            assert!((fd - col).amax() < 1e-7 * col.amax().max(1.0), "parameter {k}: {fd} vs {col}");
        }
    }
}

#[test]
fn the_parameters_round_trip() {
    let mut rng = Rng(3);
    for _ in 0..50 {
        let p = random_payload(&mut rng);
        let (m, c, i) = payload_of_parameters(&payload_parameters(&p)).unwrap();
        assert!((m - p.mass).abs() < 1e-15 * p.mass);
        assert!((c - p.com).amax() < 1e-14);
        assert!((i - p.inertia).amax() < 1e-13 * p.inertia.amax());
    }
    // By hand: a point mass of 2 kg at (0, 0, 0.5) m has I_O = diag(0.5, 0.5, 0).
    let pi = payload_parameters(&Payload::new(2.0, Vector3::new(0.0, 0.0, 0.5), Matrix3::zeros()).unwrap());
    let expected = SMatrix::<f64, NP, 1>::from_column_slice(&[2.0, 0.0, 0.0, 1.0, 0.5, 0.0, 0.5, 0.0, 0.0, 0.0]);
    assert!((pi - expected).amax() < 1e-15, "{pi}");
    assert!(payload_of_parameters(&SMatrix::zeros()).is_none());
}

#[test]
fn the_joint_torque_regressor_times_every_body_s_parameters_is_rnea() {
    // Y·(π_1 … π_6) for the links, plus the payload's Y_p·π_7: the whole τ of the report's
    // recursion, on the DH arm and on the same arm read from its URDF (other frames).
    use m16ib_core::dynamics::regressor::body_parameters;
    let mut rng = Rng(99);
    let dh = Robot::m16ib(0.0).with_payload(random_payload(&mut rng));
    let urdf = Robot::from_urdf_str(&to_urdf_string(&Robot::m16ib(0.0)), None, None, random_payload(&mut rng)).unwrap();
    for robot in [&dh, &urdf] {
        let pi = SMatrix::<f64, 60, 1>::from_fn(|r, _| body_parameters(&robot.members()[r / NP])[r % NP]);
        let payload = body_parameters(&robot.members()[6]);
        for _ in 0..100 {
            let (q, qd, qdd) = (rng.joints(robot, 0.9), rng.vector6(2.0), rng.vector6(8.0));
            let tau =
                robot.joint_torque_regressor(&q, &qd, &qdd) * pi + robot.payload_regressor(&q, &qd, &qdd) * payload;
            let reference = rnea(robot, &q, &qd, &qdd);
            assert!((tau - reference).amax() < 1e-10 * reference.amax().max(1.0), "{tau} vs {reference}");
        }
        // Column blocks act on their own joint and those before it only.
        let (q, qd, qdd) = (rng.joints(robot, 0.9), rng.vector6(2.0), rng.vector6(8.0));
        let y = robot.joint_torque_regressor(&q, &qd, &qdd);
        for i in 0..6 {
            for j in (i + 1)..6 {
                assert!(y.fixed_view::<1, NP>(j, NP * i).amax() == 0.0, "body {} moves joint {}", i + 1, j + 1);
            }
        }
    }
}

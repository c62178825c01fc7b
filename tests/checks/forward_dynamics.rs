//! Forward dynamics cross-checked against inverse dynamics and physics:
//! the composite-rigid-body M(θ) ([`m16ib_core::dynamics::crba`]) against the
//! Newton–Euler recursion, the Jacobian form and the kinetic energy of the
//! members' velocities; the articulated-body θ̈ ([`m16ib_core::dynamics::aba`])
//! against the recursion it inverts and against M⁻¹ (τ − h); the batch
//! versions against single calls. On the DH M-16iB, the same arm read from
//! its URDF (a general chain), a DH arm with full inertias and an offset
//! payload, and a general chain with a turned base and tilted gravity.

use m16ib_checks::{skewed_dh_parts, Rng};
use m16ib_core::io::urdf_export::to_urdf_string;
use m16ib_core::Pose;
use m16ib_core::NJ;
use m16ib_core::{Inertial, Payload, Robot};
use nalgebra::{Matrix3, Matrix6, Rotation3, Translation3, Vector3, Vector6};

/// Random states per robot.
const STATES: usize = 300;

fn rel(a: &Vector6<f64>, b: &Vector6<f64>) -> f64 {
    (a - b).amax() / b.amax().max(1e-300)
}

/// A symmetric positive-definite inertia from its principal moments, turned by `rpy`.
fn full_inertia(moments: [f64; 3], rpy: [f64; 3]) -> Matrix3<f64> {
    let r = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).into_inner();
    let i = r * Matrix3::from_diagonal(&Vector3::from(moments)) * r.transpose();
    0.5 * (i + i.transpose())
}

fn offset_payload() -> Payload {
    Payload::new(4.0, Vector3::new(0.03, -0.02, 0.08), full_inertia([0.05, 0.04, 0.02], [0.3, -0.2, 0.5])).unwrap()
}

/// Links with full (non-diagonal) inertias and centres of mass off every axis.
fn full_links() -> [Inertial; NJ] {
    let (_, links) = skewed_dh_parts();
    std::array::from_fn(|i| {
        let k = i as f64;
        let l = links[i];
        let d = l.inertia.diagonal();
        Inertial {
            mass: l.mass,
            rho: l.rho + Vector3::new(0.01 * (k + 1.0), -0.02, 0.015 * k),
            inertia: full_inertia([d.x, d.y, d.z], [0.2 + 0.3 * k, -0.4 + 0.1 * k, 0.7 - 0.2 * k]),
        }
    })
}

/// The test robots, each with its name.
fn robots() -> Vec<(&'static str, Robot)> {
    let m16ib = Robot::m16ib(2.0);
    let urdf =
        Robot::from_urdf_str(&to_urdf_string(&Robot::m16ib(2.0)), None, None, Payload::point(0.0).unwrap()).unwrap();
    assert!(urdf.dh().is_none(), "the URDF robot is a general chain");
    let (dh, _) = skewed_dh_parts();
    let full = Robot::from_dh(dh, m16ib.limits(), full_links(), offset_payload(), m16ib.gravity()).unwrap();
    // A general chain whose F_1 is turned and moved in the base frame, under tilted gravity.
    let base = Pose::from_parts(Translation3::new(0.2, -0.1, 0.4), Rotation3::from_euler_angles(0.4, -0.3, 1.1));
    let placements: [Pose; NJ] = std::array::from_fn(|i| {
        let k = i as f64;
        Pose::from_parts(
            Translation3::new(0.1 + 0.05 * k, 0.03 * k - 0.05, 0.2 - 0.02 * k),
            Rotation3::from_euler_angles(0.5 - 0.2 * k, 0.3 * k - 0.6, 0.1 + 0.4 * k),
        )
    });
    let gravity = Vector3::new(1.5, -2.0, -9.5);
    let chain = Robot::from_chain(base, placements, m16ib.limits(), full_links(), offset_payload(), gravity).unwrap();
    vec![("M-16iB", m16ib), ("URDF chain", urdf), ("full inertias", full), ("turned base", chain)]
}

/// A state: θ within the joint ranges, θ̇ up to 3 rad/s, θ̈ up to 10 rad/s².
fn state(rng: &mut Rng, robot: &Robot) -> (Vector6<f64>, Vector6<f64>, Vector6<f64>) {
    (rng.joints(robot, 1.0), rng.vector6(3.0), rng.vector6(10.0))
}

fn unit(i: usize) -> Vector6<f64> {
    let mut e = Vector6::zeros();
    e[i] = 1.0;
    e
}

#[test]
fn mass_matrix_columns_are_the_recursion_with_a_unit_acceleration() {
    let mut rng = Rng(101);
    for (name, robot) in robots() {
        for _ in 0..STATES {
            let (q, _, _) = state(&mut rng, &robot);
            let m = robot.mass_matrix(&q);
            let g = robot.gravity_torques(&q);
            for i in 0..NJ {
                // The report-form recursion, independent of both fast paths.
                let col = m16ib_core::dynamics::rnea::rnea(&robot, &q, &Vector6::zeros(), &unit(i)) - g;
                let got: Vector6<f64> = m.column(i).into_owned();
                assert!(rel(&got, &col) < 1e-10, "{name}, column {i}: {got} vs {col}");
            }
        }
    }
}

#[test]
fn mass_matrix_is_symmetric_bit_for_bit_and_positive_definite() {
    let mut rng = Rng(102);
    for (name, robot) in robots() {
        for _ in 0..STATES {
            let (q, _, _) = state(&mut rng, &robot);
            let m = robot.mass_matrix(&q);
            assert_eq!(m, m.transpose(), "{name}: M not symmetric at {q}");
            assert!(m.cholesky().is_some(), "{name}: no Cholesky factor at {q}");
            let smallest = m.symmetric_eigenvalues().min();
            assert!(smallest > 0.0, "{name}: smallest eigenvalue {smallest} at {q}");
        }
    }
}

#[test]
fn mass_matrix_equals_the_jacobian_form() {
    // Σ m Jvᵀ Jv + Jωᵀ R I Rᵀ Jω from forward kinematics (m16ib_checks), no recursion shared.
    let mut rng = Rng(103);
    for (name, robot) in robots() {
        for _ in 0..50 {
            let (q, _, _) = state(&mut rng, &robot);
            let (m, reference) = (robot.mass_matrix(&q), m16ib_checks::mass_matrix(&robot, &q));
            assert!((m - reference).amax() < 1e-10 * reference.amax(), "{name}: {m} vs {reference}");
        }
    }
}

#[test]
fn kinetic_energy_of_the_mass_matrix_equals_that_of_the_members() {
    // ½ θ̇ᵀ M θ̇ against Σ ½ (m |ċ|² + ωᵀ I ω) over the seven members, with ω and ċ
    // from the report-form outward recursion (in F_{i+1}, as I and ρ are).
    let mut rng = Rng(104);
    for (name, robot) in robots() {
        for _ in 0..STATES {
            let (q, qd, _) = state(&mut rng, &robot);
            let from_m = 0.5 * qd.dot(&(robot.mass_matrix(&q) * qd));
            let states = m16ib_core::dynamics::rnea::inverse_dynamics(&robot, &q, &qd, &Vector6::zeros()).members;
            let from_members: f64 = robot
                .members()
                .iter()
                .zip(&states)
                .map(|(body, s)| 0.5 * (body.mass * s.c_dot.norm_squared() + s.omega.dot(&(body.inertia * s.omega))))
                .sum();
            assert!(
                (from_m - from_members).abs() < 1e-10 * from_members,
                "{name}: {from_m} J vs {from_members} J at {q}, {qd}"
            );
        }
    }
}

#[test]
fn forward_dynamics_inverts_the_recursion() {
    let mut rng = Rng(105);
    for (name, robot) in robots() {
        for _ in 0..STATES {
            let (q, qd, qdd) = state(&mut rng, &robot);
            let tau = m16ib_core::dynamics::rnea::rnea(&robot, &q, &qd, &qdd);
            let back = robot.forward_dynamics(&q, &qd, &tau);
            assert!(rel(&back, &qdd) < 1e-10, "{name}: {back} vs {qdd} at {q}, {qd}");
        }
    }
}

#[test]
fn forward_dynamics_equals_the_mass_matrix_solve() {
    // θ̈ = M⁻¹ (τ − h) by Cholesky, for torques of the size of the motors'.
    let mut rng = Rng(106);
    for (name, robot) in robots() {
        for _ in 0..STATES {
            let (q, qd, _) = state(&mut rng, &robot);
            let tau = rng.vector6(300.0);
            let h = robot.nonlinear_effects(&q, &qd);
            let reference = robot.mass_matrix(&q).cholesky().unwrap().solve(&(tau - h));
            let qdd = robot.forward_dynamics(&q, &qd, &tau);
            assert!(rel(&qdd, &reference) < 1e-10, "{name}: {qdd} vs {reference} at {q}, {qd}");
        }
    }
}

#[test]
fn the_ltdl_solve_equals_the_articulated_body_algorithm() {
    // Two formulations of θ̈: M⁻¹ (τ − h) by the LTDL factorisation, and ABA; both
    // must also invert the reference recursion. With rotor inertias too, which enter
    // ABA through D_i and the LTDL solve through M's diagonal.
    let mut rng = Rng(108);
    let mut cases = robots();
    cases.push(("M-16iB with rotors", Robot::m16ib(2.0).with_armature([1.2, 2.5, 0.8, 0.1, 0.12, 0.05]).unwrap()));
    for (name, robot) in cases {
        for _ in 0..STATES {
            let (q, qd, qdd) = state(&mut rng, &robot);
            let tau = m16ib_core::dynamics::rnea::rnea(&robot, &q, &qd, &qdd);
            let (ltdl, aba) = (robot.forward_dynamics_cholesky(&q, &qd, &tau), robot.forward_dynamics(&q, &qd, &tau));
            assert!(rel(&ltdl, &qdd) < 1e-10, "{name}: {ltdl} vs {qdd} at {q}, {qd}");
            assert!(rel(&ltdl, &aba) < 1e-10, "{name}: {ltdl} vs ABA {aba} at {q}, {qd}");
        }
    }
}

#[test]
fn nonlinear_effects_and_gravity_torques_are_the_recursion_at_rest() {
    let mut rng = Rng(107);
    for (name, robot) in robots() {
        for _ in 0..STATES {
            let (q, qd, _) = state(&mut rng, &robot);
            let z = Vector6::zeros();
            let h = robot.nonlinear_effects(&q, &qd);
            assert!(rel(&h, &m16ib_core::dynamics::rnea::rnea(&robot, &q, &qd, &z)) < 1e-12, "{name}: h at {q}, {qd}");
            let g = robot.gravity_torques(&q);
            assert!(rel(&g, &m16ib_checks::gravity_torque(&robot, &q)) < 1e-10, "{name}: g at {q}");
            // With no torque but gravity compensation, a robot at rest stays at rest.
            let still = robot.forward_dynamics(&q, &z, &g);
            assert!(still.amax() < 1e-10 * (1.0 + robot.forward_dynamics(&q, &z, &z).amax()), "{name}: {still}");
        }
    }
}

#[test]
fn batch_versions_equal_single_calls_bit_for_bit() {
    use m16ib_core::dynamics::batch::{forward_dynamics_batch, mass_matrix_batch, PARALLEL_THRESHOLD};
    let mut rng = Rng(108);
    for (name, robot) in robots() {
        for n in [0, 1, 7, PARALLEL_THRESHOLD + 13] {
            let mut draw = |a: f64| (0..6 * n).map(|_| rng.range(-a, a)).collect::<Vec<f64>>();
            let (q, qd, tau) = (draw(3.0), draw(2.0), draw(300.0));
            let row = |x: &[f64], k: usize| Vector6::from_column_slice(&x[6 * k..6 * k + 6]);
            for threads in [1, 2, 0] {
                let mut m = vec![f64::NAN; 36 * n];
                let mut qdd = vec![f64::NAN; 6 * n];
                mass_matrix_batch(&robot, &q, &mut m, threads).unwrap();
                forward_dynamics_batch(&robot, &q, &qd, &tau, &mut qdd, threads).unwrap();
                for k in 0..n {
                    // Row-major: element (r, c) of state k at 36 k + 6 r + c.
                    let got = Matrix6::from_row_slice(&m[36 * k..36 * k + 36]);
                    assert_eq!(got, robot.mass_matrix(&row(&q, k)), "{name}: M, state {k} of {n}, {threads} threads");
                    let single = robot.forward_dynamics(&row(&q, k), &row(&qd, k), &row(&tau, k));
                    assert_eq!(row(&qdd, k), single, "{name}: θ̈, state {k} of {n}, {threads} threads");
                }
            }
        }
    }
}

#[test]
fn batch_versions_name_the_argument_of_the_wrong_length() {
    use m16ib_core::dynamics::batch::{forward_dynamics_batch, mass_matrix_batch};
    let robot = Robot::m16ib(2.0);
    let (q, short) = (vec![0.0; 12], vec![0.0; 6]);
    let message = |r: m16ib_core::Result<()>| r.unwrap_err().to_string();
    let mut m = vec![0.0; 36];
    assert!(message(mass_matrix_batch(&robot, &q, &mut m, 1)).contains("m_out"));
    assert!(message(mass_matrix_batch(&robot, &q[..7], &mut m, 1)).contains("q"));
    let mut qdd = vec![0.0; 12];
    assert!(message(forward_dynamics_batch(&robot, &q, &short, &q, &mut qdd, 1)).contains("qd"));
    assert!(message(forward_dynamics_batch(&robot, &q, &q, &short, &mut qdd, 1)).contains("tau"));
    assert!(message(forward_dynamics_batch(&robot, &q, &q, &q, &mut qdd[..6], 1)).contains("qdd_out"));
}
